// Entry point of rb-order (the command itself lives in order.cpp, where the tests can reach it).
#include "command_line.hpp"
#include "order.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(argc, argv, "rb-order", order::kHelp, order::build_info,
                                       order::run_command);
}
