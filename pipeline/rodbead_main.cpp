// rodbead: the one command users type. Each verb is one source file (LAMMPS's rule).
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"

namespace {

constexpr const char* kHelp = R"(usage: rodbead <command> [options]

Engine:
  simulate SCENE.json -o OUT.h5 [--set key=value]...   run one scene, write an H5MD trajectory
  bench [--scene NAME] [--steps N]                      fixed reference scenes, one JSON line each

Run `rodbead <command> --help` for the options of one command.
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kHelp, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  if (verb == "simulate") return rodbead::cli::simulate_main(argc - 1, argv + 1);
  if (verb == "bench") return rodbead::cli::bench_main(argc - 1, argv + 1);
  std::fprintf(stderr, "rodbead: unknown command '%s'\n\n%s", verb.c_str(), kHelp);
  return 2;
}
