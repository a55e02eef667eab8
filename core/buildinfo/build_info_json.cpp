#include "build_info_json.hpp"

#include <openssl/evp.h>

#include <nlohmann/json.hpp>
#include <rodbead/build_info.hpp>

namespace rodbead {
namespace {

std::string sha256_hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(text.data(), text.size(), digest, &length, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string_view component_hash(std::string_view component) {
  for (const auto& entry : build_info::component_hashes)
    if (entry.component == component)
      return entry.sha256;
  return "missing";
}

} // namespace

std::string build_info_json(std::string_view executable,
                            std::initializer_list<std::string_view> components) {
  nlohmann::ordered_json info;
  info["executable"] = executable;
  info["version"] = build_info::version;
  info["git_sha"] = build_info::git_sha;
  info["compiler"] = build_info::compiler;
  info["flags"] = build_info::flags;
  info["build_type"] = build_info::build_type;
  info["hdf5_version"] = build_info::hdf5_version;
  nlohmann::ordered_json hashes;
  std::string identity_text = std::string(executable) + "\n" + build_info::compiler + "\n" +
                              build_info::flags + "\nbuild:" + std::string(component_hash("build"));
  hashes["build"] = component_hash("build");
  for (auto component : components) {
    hashes[std::string(component)] = component_hash(component);
    // appended piece by piece: "\n" + std::string(...) trips GCC 12's false -Wrestrict (PR 105329)
    identity_text.append("\n").append(component).append(":").append(component_hash(component));
  }
  info["source_hashes"] = hashes;
  info["identity"] = sha256_hex(identity_text);
  return info.dump();
}

} // namespace rodbead
