// Entry point of rb-snapshot (the command lives in snapshot.cpp, where the tests can reach it).
#include "command_line.hpp"
#include "snapshot.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(argc, argv, "rb-snapshot", snapshot::kHelp,
                                       snapshot::build_info, snapshot::run_command);
}
