# rb-orientation-autocorr: single-rod C(t), its relaxation time tau, and tau versus eps.
add_library(rba_orientation_autocorr STATIC orientation_autocorr.cpp)
target_include_directories(rba_orientation_autocorr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_orientation_autocorr PUBLIC rba_reader rba_common rodbead_buildinfo)
add_executable(rb-orientation-autocorr main.cpp)
target_link_libraries(rb-orientation-autocorr PRIVATE rba_orientation_autocorr)
