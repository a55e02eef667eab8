# rba_density_autocorr (C_sigma(t) from cell series and its model fits) and rb-density-autocorr.
add_library(rba_density_autocorr STATIC density_autocorr.cpp)
target_include_directories(rba_density_autocorr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_density_autocorr PUBLIC rba_common)
add_executable(rb-density-autocorr main.cpp)
target_link_libraries(rb-density-autocorr PRIVATE rba_density_autocorr rba_reader rodbead_buildinfo)
