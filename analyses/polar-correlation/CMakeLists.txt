# rb-polar-correlation: G(r) = <n_i . n_j>_r by cell lists under periodic images.
add_library(rba_polar_correlation STATIC polar_correlation.cpp)
target_include_directories(rba_polar_correlation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_polar_correlation PUBLIC rba_reader rba_common rodbead_buildinfo)
add_executable(rb-polar-correlation main.cpp)
target_link_libraries(rb-polar-correlation PRIVATE rba_polar_correlation)
