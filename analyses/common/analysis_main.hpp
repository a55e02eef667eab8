#pragma once
// What every rb-<name> analysis (analyses/<name>/) shares beyond reader::run_analysis: its build
// info, as --build-info prints it and its results record it (the identity over the reader, the
// common library and the analysis's own folder), and its main function. Header-only: every
// rb-<name> links rodbead_buildinfo, rba_common does not.
#include <build_info_json.hpp>
#include <string>

#include "command_line.hpp"

namespace rodbead::analyses {

inline std::string analysis_build_info(const std::string& name) {
  const std::string folder = "analyses/" + name;
  return build_info_json("rb-" + name, {"analyses/reader", "analyses/common", folder});
}

// The main function of rb-<name>: reader::run_analysis with analysis_build_info(name).
inline int analysis_main(int argc, const char* const* argv, const std::string& name,
                         const std::string& help,
                         const std::function<void(int, const char* const*)>& body) {
  return reader::run_analysis(
      argc, argv, "rb-" + name, help, [&name] { return analysis_build_info(name); }, body);
}

} // namespace rodbead::analyses
