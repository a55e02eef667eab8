# The accuracy study (docs/ACCURACY.md): a measurement program, not a test. Run it through
# tests/bench/accuracy/run_study.sh, which writes the tables and docs/figures/accuracy*.png.
add_executable(accuracy_study accuracy_study.cpp)
target_link_libraries(accuracy_study PRIVATE rodbead_core)
target_include_directories(accuracy_study PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)  # bouncing_bead.hpp
set_target_properties(accuracy_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
