# The pipeline suite (label `pipeline`): one test executable per test_*.cpp, linked with the
# runner library, plus the stand-in stage executables the tests run. The stand-ins live in their
# own bin/ folder (the engine stand-in is named `rodbead` there, as the contract requires), which
# the tests pass to the runner with --bin.
set(PIPELINE_TEST_BIN ${PROJECT_BINARY_DIR}/tests/pipeline/bin)

foreach(stand_in engine sum)
  add_executable(rb_stand_in_${stand_in} stand_ins/stand_in_${stand_in}.cpp)
  target_include_directories(rb_stand_in_${stand_in} SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(rb_stand_in_${stand_in} PRIVATE nlohmann_json::nlohmann_json
                                                        ${HDF5_C_LIBRARIES})
  set_target_properties(rb_stand_in_${stand_in} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                           ${PIPELINE_TEST_BIN})
endforeach()
set_target_properties(rb_stand_in_engine PROPERTIES OUTPUT_NAME rodbead)
set_target_properties(rb_stand_in_sum PROPERTIES OUTPUT_NAME rb-test-sum)

add_library(rb_pipeline_test_support STATIC pipeline_test_support.cpp)
target_include_directories(rb_pipeline_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rb_pipeline_test_support SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(rb_pipeline_test_support PUBLIC rodbead_pipeline GTest::gtest
                                               SQLite::SQLite3 PRIVATE ${HDF5_C_LIBRARIES})
target_compile_definitions(rb_pipeline_test_support PUBLIC
  RB_TEST_BIN_DIR="${PIPELINE_TEST_BIN}" RB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(rb_pipeline_test_support rb_stand_in_engine rb_stand_in_sum)

file(GLOB TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(SORT TEST_SOURCES)
foreach(src ${TEST_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(pipeline_${stem} ${src})
  target_link_libraries(pipeline_${stem} PRIVATE rb_pipeline_test_support GTest::gtest_main)
  set_target_properties(pipeline_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(pipeline_${stem} PROPERTIES LABELS pipeline DISCOVERY_TIMEOUT 60)
endforeach()

# The end-to-end test runs the real engine and rb-order from this build when both exist.
if(TARGET rodbead_cli AND TARGET rb-order AND TARGET pipeline_test_end_to_end)
  target_compile_definitions(pipeline_test_end_to_end PRIVATE
    RB_REAL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(pipeline_test_end_to_end rodbead rb-order)
endif()

# The runner-overhead benchmark behind docs/BENCHMARKS.md's "Pipeline" section (not a test).
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE rb_pipeline_test_support)
set_target_properties(bench_pipeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
