# rb-order: polar order parameter P(t), steady-state mean and P versus Phi_b.
add_library(rba_order STATIC order.cpp)
target_include_directories(rba_order PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_order PUBLIC rba_reader rba_common rodbead_buildinfo)
add_executable(rb-order main.cpp)
target_link_libraries(rb-order PRIVATE rba_order)
