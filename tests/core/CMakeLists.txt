# Engine tests, one file per engine concept (tests/core/test_<concept>.cpp). Files named
# test_long_*.cpp hold long physics validations: labelled `long`, run by `make test-long` only.
file(GLOB TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(SORT TEST_SOURCES)
foreach(src ${TEST_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE rodbead_core GTest::gtest_main)
  target_include_directories(${stem} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(${stem} PRIVATE RODBEAD_BIN="${PROJECT_BINARY_DIR}/bin"
                                             RODBEAD_SOURCE="${PROJECT_SOURCE_DIR}")
  set_target_properties(${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(stem MATCHES "^test_long_")
    # One label only: a list value would be split into separate PROPERTIES arguments.
    gtest_discover_tests(${stem} PROPERTIES LABELS long DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${stem} PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
