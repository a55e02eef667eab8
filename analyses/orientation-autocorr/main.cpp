// Entry point of rb-orientation-autocorr (the command lives in orientation_autocorr.cpp).
#include "command_line.hpp"
#include "orientation_autocorr.hpp"

int main(int argc, char** argv) {
  using namespace rodbead::analyses;
  return rodbead::reader::run_analysis(
      argc, argv, "rb-orientation-autocorr", orientation_autocorr::kHelp,
      orientation_autocorr::build_info, orientation_autocorr::run_command);
}
