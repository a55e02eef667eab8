# rba_band_profile (band direction, speed and co-moving profiles on arrays) and rb-band-profile.
add_library(rba_band_profile STATIC band_profile.cpp)
target_include_directories(rba_band_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_band_profile PUBLIC rba_common)
add_executable(rb-band-profile main.cpp)
target_link_libraries(rb-band-profile PRIVATE rba_band_profile rba_reader rodbead_buildinfo)
