// Entry point of rb-number-fluctuations (the command lives in number_fluctuations.cpp).
#include "command_line.hpp"
#include "number_fluctuations.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(argc, argv, "rb-number-fluctuations",
                                       number_fluctuations::kHelp, number_fluctuations::build_info,
                                       number_fluctuations::run_command);
}
