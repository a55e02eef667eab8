// rodbead simulate: one scene file to one H5MD trajectory.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "build_info_json.hpp"
#include "commands.hpp"
#include "rodbead/run.hpp"
#include "rodbead/scene.hpp"
#include "rodbead/simulator.hpp"

namespace rodbead::cli {
namespace {

constexpr const char* kHelp = R"(usage: rodbead simulate SCENE.json -o OUT.h5 [options]

Runs the scene (docs/scene.md) and writes an H5MD trajectory (docs/h5md.md) to OUT.h5.
While running, frames go to OUT.h5.partial and checkpoints to OUT.h5.ckpt; OUT.h5 appears only
when the run is complete.

options:
  -o, --output OUT.h5        output file (required)
  --set dotted.key=value     override a scene key, e.g. --set plates.amplitude=0.05 (repeatable)
  --resume                   continue an interrupted run from OUT.h5.ckpt
  --checkpoint-every N       frames between checkpoints (default 10)
  --stop-after N             stop after N frames, resumable (for testing restarts)
  --check                    validate the scene, print the derived numbers, write nothing
  --quiet                    no progress line (it is shown only on a terminal anyway)
  --build-info               print this executable's identity as JSON
  --print-schema             print the scene schema as a Markdown table (docs/scene.md)
  -h, --help                 this text
exit status: 0 success, 1 run failure, 2 bad usage or bad scene
)";

struct Args {
  std::string scene, output;
  std::vector<std::string> overrides;
  RunOptions run;
  bool check = false, quiet = false;
};

int usage_error(const std::string& message) {
  std::fprintf(stderr, "rodbead simulate: %s\n(see rodbead simulate --help)\n", message.c_str());
  return 2;
}

// A whole non-negative integer, or -1.
long parse_count(const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  return (end == text || *end || value < 0) ? -1 : value;
}

// Parses argv; returns -1 to go on, else the exit code.
int parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "-h" || arg == "--help")
      return std::fputs(kHelp, stdout), 0;
    if (arg == "--build-info")
      return std::puts(build_info_json("rodbead simulate", {"core"}).c_str()), 0;
    if (arg == "--print-schema")
      return std::fputs(scene_schema_markdown().c_str(), stdout), 0;
    if (arg == "-o" || arg == "--output" || arg == "--set" || arg == "--checkpoint-every" ||
        arg == "--stop-after") {
      const char* v = value();
      if (!v)
        return usage_error(arg + " needs a value");
      const long count = parse_count(v);
      const bool counted = arg == "--checkpoint-every" || arg == "--stop-after";
      if (counted && count < (arg == "--checkpoint-every" ? 1 : 0))
        return usage_error(arg + " needs a whole number" +
                           (arg == "--checkpoint-every" ? " >= 1" : " >= 0") + ", got '" + v + "'");
      if (arg == "--set")
        a.overrides.push_back(v);
      else if (arg == "--checkpoint-every")
        a.run.checkpoint_every = count;
      else if (arg == "--stop-after")
        a.run.stop_after = count;
      else
        a.output = v;
    } else if (arg == "--resume")
      a.run.resume = true;
    else if (arg == "--check")
      a.check = true;
    else if (arg == "--quiet")
      a.quiet = true;
    else if (!arg.empty() && arg[0] == '-')
      return usage_error("unknown option " + arg);
    else if (a.scene.empty())
      a.scene = arg;
    else
      return usage_error("more than one scene file: " + a.scene + ", " + arg);
  }
  if (a.scene.empty())
    return usage_error("no scene file");
  if (a.output.empty() && !a.check)
    return usage_error("no output file (-o OUT.h5)");
  return -1;
}

void print_model(const Model& m) {
  std::printf(
      "rods %zu, beads %zu, box %.4g mm, Gamma %.4g, dt %.3g s, %lld frames of %lld steps,\n"
      "rod mass %.5g mg, I_axis %.5g, I_perp %.5g mg mm^2, projected area %.5g mm^2,\n"
      "restitution threshold %.4g mm/s\n",
      m.rod_count, m.bead_count, m.box_length, m.gamma(), m.dt, (long long)m.total_frames,
      (long long)m.steps_per_frame, m.rod.mass, m.rod.inertia_axis, m.rod.inertia_perp,
      m.rod.projected_area, m.restitution_threshold);
}

} // namespace

int simulate_main(int argc, char** argv) {
  Args a;
  if (const int code = parse(argc, argv, a); code >= 0)
    return code;
  Model model;
  try {
    model = load_scene(a.scene, a.overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rodbead simulate: %s\n", e.what());
    return 2;
  }
  if (const std::string caveat = time_step_caveat(model); !caveat.empty())
    std::fprintf(stderr, "rodbead simulate: note: %s\n", caveat.c_str());
  if (a.check)
    return print_model(model), 0;
  a.run.output = a.output;
  a.run.progress = !a.quiet && isatty(STDERR_FILENO);
  try {
    if (a.run.resume && !std::filesystem::exists(a.output + ".ckpt"))
      throw std::runtime_error("no checkpoint " + a.output + ".ckpt to resume from");
    const RunSummary summary = run_simulation(model, a.run);
    if (!summary.complete)
      std::fprintf(stderr, "rodbead simulate: stopped after %lld frames; resume with --resume\n",
                   (long long)summary.frames);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rodbead simulate: %s: %s\n", a.scene.c_str(), e.what());
    return 1;
  }
}

} // namespace rodbead::cli
