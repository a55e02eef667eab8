# rba_phase (phase observables and classification rules on arrays) and rb-phase.
add_library(rba_phase STATIC phase.cpp)
target_include_directories(rba_phase PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_phase PUBLIC rba_common)
add_executable(rb-phase main.cpp)
target_link_libraries(rb-phase PRIVATE rba_phase rba_reader rodbead_buildinfo)
