// Entry point of rb-polar-correlation (the command lives in polar_correlation.cpp, for the tests).
#include "command_line.hpp"
#include "polar_correlation.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(argc, argv, "rb-polar-correlation", polar_correlation::kHelp,
                                       polar_correlation::build_info,
                                       polar_correlation::run_command);
}
