// A stand-in for `rodbead simulate` with the same command-line contract (SCENE.json -o OUT.h5
// [--set dotted.key=value]..., --build-info, --help), built as tests/pipeline/bin/rodbead. It
// writes scene["n"] values derived from scene["value"] and the seed, so that every parameter
// visibly reaches the output. Environment knobs (not part of any cache key, on purpose):
//   RB_TEST_ENGINE_IDENTITY  suffix of the identity (simulates a rebuilt engine)
//   RB_TEST_FAIL_SEED=N      exit 3 with a message on stderr when the seed is N
//   RB_TEST_DIE_SEED=N       write half the file, then SIGKILL itself, when the seed is N
//   RB_TEST_SLEEP_MS=N       sleep before writing
//   RB_TEST_COUNT_FILE=PATH  append "simulate seed=N" per execution
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "h5_values.hpp"

using nlohmann::json;
using namespace rodbead::stand_in;

namespace {

constexpr const char* kHelp =
    "usage: rodbead simulate SCENE.json -o OUT.h5 [--set dotted.key=value]...\n"
    "  --set KEY=VALUE   override a scene key (VALUE is JSON, else a string)\n";

void set_dotted(json& scene, const std::string& assignment) {
  const auto equals = assignment.find('=');
  const std::string key = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  json value = json::parse(text, nullptr, false);
  if (value.is_discarded())
    value = text;
  json* node = &scene;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1)
    node = &(*node)[key.substr(start, dot - start)];
  (*node)[key.substr(start)] = value;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "simulate") != 0) {
    std::fprintf(stderr, "stand-in engine: only 'simulate'\n");
    return 2;
  }
  const std::string identity = "engine-v1" + env_or("RB_TEST_ENGINE_IDENTITY", "");
  if (argc == 3 && !std::strcmp(argv[2], "--build-info")) {
    std::puts(build_info("rodbead", identity).c_str());
    return 0;
  }
  if (argc == 3 && !std::strcmp(argv[2], "--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::string scene_path, out;
  std::vector<std::string> sets;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-o" && i + 1 < argc)
      out = argv[++i];
    else if (arg == "--set" && i + 1 < argc)
      sets.push_back(argv[++i]);
    else
      scene_path = arg;
  }
  std::ifstream in(scene_path);
  if (!in || out.empty()) {
    std::fprintf(stderr, "stand-in engine: cannot read scene '%s' or no -o\n", scene_path.c_str());
    return 2;
  }
  json scene = json::parse(in);
  for (const auto& assignment : sets)
    set_dotted(scene, assignment);
  const long seed = scene.value("seed", 0L);
  count_execution("simulate seed=" + std::to_string(seed));
  sleep_ms(std::stol(env_or("RB_TEST_SLEEP_MS", "0")));
  if (env_or("RB_TEST_FAIL_SEED", "") == std::to_string(seed)) {
    std::fprintf(stderr, "stand-in engine: asked to fail for seed %ld\n", seed);
    return 3;
  }
  std::vector<double> values(scene.value("n", 4));
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = scene.value("value", 1.0) + 0.001 * seed * static_cast<double>(i);
  write_values(out, values, scene.dump(), env_or("RB_TEST_DIE_SEED", "") == std::to_string(seed));
  return 0;
}
