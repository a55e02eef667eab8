#pragma once
// SHA-256 (OpenSSL's libcrypto) of a string or a whole file, as lowercase hex. The cache key and
// the file checksums in the provenance index are both SHA-256, so one helper serves both.
#include <string>
#include <string_view>

namespace rodbead::pipeline {

std::string sha256_hex(std::string_view text);

// Streams the file in blocks; throws std::runtime_error naming the file if it cannot be read.
std::string sha256_file_hex(const std::string& path);

} // namespace rodbead::pipeline
