# One folder per analysis (analyses/<name>/: <name>.hpp/.cpp as library rba_<name>, main.cpp as
# the executable rb-<name>), plus the shared reader and common libraries. Each folder has its own
# CMakeLists.txt; this file only collects them, so adding an analysis touches nothing here.
add_subdirectory(reader)
add_subdirectory(common)
file(GLOB ANALYSIS_DIRS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT ANALYSIS_DIRS)
foreach(dir ${ANALYSIS_DIRS})
  if(NOT dir STREQUAL "reader" AND NOT dir STREQUAL "common"
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
