#pragma once
// The identity of a rodbead executable, as one JSON object: version, git SHA, compiler, flags,
// HDF5 version and the source hashes of the components it is built from (see
// cmake/WriteBuildInfo.cmake). Every executable prints it for `--build-info`; the pipeline keys its
// cache on it and the engine stamps it into every output file.
#include <initializer_list>
#include <string>
#include <string_view>

namespace rodbead {

// components: e.g. {"core"} for the engine, {"analyses/reader", "analyses/order"} for rb-order.
// The `build` component (CMake files, flags) is always included. The JSON has a field
// "identity": SHA-256 over the listed components' hashes, the compiler and the flags.
std::string build_info_json(std::string_view executable,
                            std::initializer_list<std::string_view> components);

} // namespace rodbead
