# rba_reader: the trajectory reader (docs/h5md.md), the HDF5 helpers and the shared analysis
# command line. rba_synthetic: the synthetic-trajectory writer of the analysis tests and
# benchmarks (tests/analyses/synthetic_h5md.cpp), built here so its target exists before the tests.
add_library(rba_reader STATIC trajectory.cpp hdf5_handle.cpp command_line.cpp)
target_include_directories(rba_reader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rba_reader SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(rba_reader PUBLIC nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})

add_library(rba_synthetic STATIC ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/analyses/synthetic_h5md.cpp)
target_include_directories(rba_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/analyses)
target_link_libraries(rba_synthetic PUBLIC rba_reader)
