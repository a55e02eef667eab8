# Test suites mirror the source tree: tests/core for the engine, tests/analyses, tests/pipeline.
# Long physics validations carry the ctest label `long` (run by `make test-long`, not `make test`).
foreach(suite core analyses pipeline)
  if(suite STREQUAL "analyses" AND NOT RODBEAD_WITH_ANALYSES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
add_subdirectory(bench/accuracy)
