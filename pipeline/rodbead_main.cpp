// rodbead: the one command users type. Each verb is one source file (LAMMPS's rule): the engine's
// in core/cli, the pipeline's in pipeline/cmd_<verb>.cpp.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "pipeline_commands.hpp"

namespace {

constexpr const char* kHelp = R"(usage: rodbead <command> [options]

Engine:
  simulate SCENE.json -o OUT.h5 [--set key=value]...   run one scene, write an H5MD trajectory
  bench [--scene NAME] [--steps N]                      fixed reference scenes, one JSON line each

Pipeline (docs/pipeline.md, docs/provenance.md):
  run WORKFLOW.json [--preset P] [-j N] [--dry-run] [--only|--from|--force STAGE]
                                                        run a workflow, reusing cached outputs
  status WORKFLOW.json [--preset P]                     what is cached, what is stale and why
  audit TARGET | --all                                  lineage and hash verification of outputs
  log [--stage S] [--since T] [--kind K]                the event log
  gc WORKFLOW.json... [--yes]                           remove outputs no workflow refers to

Run `rodbead <command> --help` for the options of one command.
)";

} // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kHelp, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  namespace pipeline = rodbead::pipeline;
  if (verb == "simulate")
    return rodbead::cli::simulate_main(argc - 1, argv + 1);
  if (verb == "bench")
    return rodbead::cli::bench_main(argc - 1, argv + 1);
  if (verb == "run")
    return pipeline::run_main(argc - 1, argv + 1);
  if (verb == "status")
    return pipeline::status_main(argc - 1, argv + 1);
  if (verb == "audit")
    return pipeline::audit_main(argc - 1, argv + 1);
  if (verb == "log")
    return pipeline::log_main(argc - 1, argv + 1);
  if (verb == "gc")
    return pipeline::gc_main(argc - 1, argv + 1);
  std::fprintf(stderr, "rodbead: unknown command '%s'\n\n%s", verb.c_str(), kHelp);
  return 2;
}
