# rb-figure: the paper's figures from analysis results (gnuplot pngcairo; Cairo for snapshots).
add_library(rba_figure STATIC figure.cpp recipes.cpp)
target_include_directories(rba_figure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_figure PUBLIC rba_snapshot rba_reader rba_common rodbead_buildinfo)
add_executable(rb-figure main.cpp)
target_link_libraries(rb-figure PRIVATE rba_figure)
