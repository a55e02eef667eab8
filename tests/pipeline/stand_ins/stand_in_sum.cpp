// rb-test-sum: a stand-in analysis with the analyses' contract (--in A.h5 [--in B.h5]... --out
// R.h5 [--option value]..., --build-info, --help). It writes scale * (elementwise sum of the
// inputs' /values) + offset. Environment knobs (not part of any cache key, on purpose):
//   RB_TEST_SUM_IDENTITY     suffix of the identity (simulates a changed analysis)
//   RB_TEST_SUM_FAIL=1       exit 4 with a message on stderr
//   RB_TEST_SUM_NO_OUTPUT=1  exit 0 without writing the output
//   RB_TEST_SLEEP_MS=N, RB_TEST_COUNT_FILE=PATH (appends "sum")
#include <cstdio>
#include <string>
#include <vector>

#include "h5_values.hpp"

using namespace rodbead::stand_in;

namespace {

constexpr const char* kHelp = "usage: rb-test-sum --in A.h5 [--in B.h5]... --out R.h5 [options]\n"
                              "  --scale X    multiply the sum by X (default 1)\n"
                              "  --offset X   add X (default 0)\n"
                              "  --label S    a free-text label stored in the output\n"
                              "  --verbose    a flag\n";

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string out, label;
  double scale = 1, offset = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--build-info") {
      std::puts(build_info("rb-test-sum", "sum-v1" + env_or("RB_TEST_SUM_IDENTITY", "")).c_str());
      return 0;
    } else if (arg == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (arg == "--in" && has_value) {
      inputs.push_back(argv[++i]);
    } else if (arg == "--out" && has_value) {
      out = argv[++i];
    } else if (arg == "--scale" && has_value) {
      scale = std::stod(argv[++i]);
    } else if (arg == "--offset" && has_value) {
      offset = std::stod(argv[++i]);
    } else if (arg == "--label" && has_value) {
      label = argv[++i];
    } else if (arg != "--verbose") {
      std::fprintf(stderr, "rb-test-sum: unknown argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  count_execution("sum");
  sleep_ms(std::stol(env_or("RB_TEST_SLEEP_MS", "0")));
  if (env_or("RB_TEST_SUM_FAIL", "") == "1") {
    std::fprintf(stderr, "rb-test-sum: asked to fail\n");
    return 4;
  }
  if (inputs.empty() || out.empty()) {
    std::fprintf(stderr, "rb-test-sum: needs --in and --out\n");
    return 2;
  }
  if (env_or("RB_TEST_SUM_NO_OUTPUT", "") == "1")
    return 0;
  std::vector<double> sum;
  for (const auto& input : inputs) {
    const auto values = read_values(input);
    sum.resize(std::max(sum.size(), values.size()), 0.0);
    for (std::size_t i = 0; i < values.size(); ++i)
      sum[i] += values[i];
  }
  for (double& value : sum)
    value = scale * value + offset;
  write_values(out, sum, "{\"label\":\"" + label + "\"}");
  return 0;
}
