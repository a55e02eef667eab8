#pragma once
// The engine's command-line verbs. Each lives in its own file (cmd_<verb>.cpp), takes the
// arguments after the verb, prints its own --help, and returns the process exit code
// (0 only on success). The `rodbead` executable (pipeline/rodbead_main.cpp) dispatches to them.
namespace rodbead::cli {

int simulate_main(int argc, char** argv); // rodbead simulate SCENE.json -o OUT.h5 [--set k=v]...
int bench_main(int argc, char** argv);    // rodbead bench [--scene NAME] [--steps N]

} // namespace rodbead::cli
