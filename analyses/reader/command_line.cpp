// Implementation of the shared analysis command line (see command_line.hpp).
#include "command_line.hpp"

#include <cstdlib>
#include <iostream>
#include <stdexcept>

namespace rodbead::reader {

CommandLine::CommandLine(int argc, const char* const* argv, const std::vector<OptionSpec>& specs) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == arg)
        spec = &s;
    if (spec == nullptr)
      throw std::invalid_argument("unknown argument '" + arg + "' (see --help)");
    if (values_.count(arg) && !spec->repeatable)
      throw std::invalid_argument("option " + arg + " given more than once");
    if (spec->flag) {
      values_[arg].push_back("");
      continue;
    }
    if (i + 1 >= argc)
      throw std::invalid_argument("option " + arg + " needs a value");
    values_[arg].push_back(argv[++i]);
  }
}

const std::vector<std::string>& CommandLine::all(const std::string& name) const {
  static const std::vector<std::string> none;
  const auto it = values_.find(name);
  return it == values_.end() ? none : it->second;
}

std::string CommandLine::text(const std::string& name) const {
  if (!has(name))
    throw std::invalid_argument("option " + name + " is required (see --help)");
  return all(name).front();
}

std::string CommandLine::text(const std::string& name, const std::string& fallback) const {
  return has(name) ? all(name).front() : fallback;
}

double CommandLine::number(const std::string& name, double fallback) const {
  if (!has(name))
    return fallback;
  const std::string& value = all(name).front();
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0')
    throw std::invalid_argument("option " + name + ": '" + value + "' is not a number");
  return parsed;
}

long CommandLine::integer(const std::string& name, long fallback) const {
  if (!has(name))
    return fallback;
  const std::string& value = all(name).front();
  char* end = nullptr;
  const long parsed = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0')
    throw std::invalid_argument("option " + name + ": '" + value + "' is not an integer");
  return parsed;
}

int run_analysis(int argc, const char* const* argv, const std::string& executable,
                 const std::string& help, const std::function<std::string()>& build_info,
                 const std::function<void(int, const char* const*)>& body) {
  if (argc == 2 && std::string(argv[1]) == "--help") {
    std::cout << help;
    return 0;
  }
  if (argc == 2 && std::string(argv[1]) == "--build-info") {
    std::cout << build_info() << "\n";
    return 0;
  }
  try {
    body(argc, argv);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << executable << ": error: " << e.what() << "\n";
    return 1;
  }
}

} // namespace rodbead::reader
