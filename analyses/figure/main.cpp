// Entry point of rb-figure (the command lives in figure.cpp, the recipes in recipes.cpp).
#include "command_line.hpp"
#include "figure.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(argc, argv, "rb-figure", figure::kHelp,
                                       figure::build_info, figure::run_command);
}
