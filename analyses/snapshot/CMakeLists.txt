# rb-snapshot: top-view PNG of a frame (Cairo), and a movie via ffmpeg when asked.
add_library(rba_snapshot STATIC snapshot.cpp)
target_include_directories(rba_snapshot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_snapshot PUBLIC rba_reader rba_common rodbead_buildinfo
                                   PkgConfig::CAIRO)
add_executable(rb-snapshot main.cpp)
target_link_libraries(rb-snapshot PRIVATE rba_snapshot)
