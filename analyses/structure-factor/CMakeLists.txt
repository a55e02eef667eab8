# rba_structure_factor (delta p_perp modes, S0, S(q, omega), peaks, exponents on arrays) and the
# executable rb-structure-factor.
add_library(rba_structure_factor STATIC structure_factor.cpp)
target_include_directories(rba_structure_factor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_structure_factor PUBLIC rba_common)
add_executable(rb-structure-factor main.cpp)
target_link_libraries(rb-structure-factor PRIVATE rba_structure_factor rba_reader rodbead_buildinfo)
