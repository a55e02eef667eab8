# rba_fields (the coarse-grained fields on arrays) and rb-fields (the executable).
add_library(rba_fields STATIC fields.cpp)
target_include_directories(rba_fields PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_fields PUBLIC rba_common)
add_executable(rb-fields main.cpp)
target_link_libraries(rb-fields PRIVATE rba_fields rba_reader rodbead_buildinfo)
