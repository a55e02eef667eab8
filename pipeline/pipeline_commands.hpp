#pragma once
// The pipeline's command-line verbs, one source file each (cmd_<verb>.cpp). Each takes the
// arguments after the verb, prints its own --help and returns the exit code: 0 only on success,
// 1 when the work itself failed (a stage, a verification), 2 for bad usage or an invalid workflow.
namespace rodbead::pipeline {

int run_main(int argc, char** argv);    // rodbead run WORKFLOW.json [--preset P] [-j N] ...
int status_main(int argc, char** argv); // rodbead status WORKFLOW.json [--preset P]
int audit_main(int argc, char** argv);  // rodbead audit TARGET | --all
int log_main(int argc, char** argv);    // rodbead log [--stage S] [--since T] ...
int gc_main(int argc, char** argv);     // rodbead gc WORKFLOW.json... [--yes]

} // namespace rodbead::pipeline
