# rb-number-fluctuations: Delta N versus <N> over centred sub-boxes, with the fitted exponent.
add_library(rba_number_fluctuations STATIC number_fluctuations.cpp)
target_include_directories(rba_number_fluctuations PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_number_fluctuations PUBLIC rba_reader rba_common rodbead_buildinfo)
add_executable(rb-number-fluctuations main.cpp)
target_link_libraries(rb-number-fluctuations PRIVATE rba_number_fluctuations)
