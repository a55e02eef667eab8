# The engine: library rodbead_core (core/src, public headers in core/include/rodbead), the engine's
# command-line verbs as library rodbead_cli (core/cli: one file per command), and the build-info
# library every executable links for `--build-info`.
add_library(rodbead_buildinfo STATIC buildinfo/build_info_json.cpp)
add_dependencies(rodbead_buildinfo rodbead_build_info)
target_include_directories(rodbead_buildinfo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/buildinfo
                                             ${RODBEAD_BUILD_INFO_DIR})
target_link_libraries(rodbead_buildinfo PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)

file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rodbead_core STATIC ${CORE_SOURCES})
target_include_directories(rodbead_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(rodbead_core SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(rodbead_core PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
                                          rodbead_buildinfo ${HDF5_C_LIBRARIES})
if(RODBEAD_VALIDATE)
  target_compile_definitions(rodbead_core PUBLIC RODBEAD_VALIDATE=1)
endif()

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_library(rodbead_cli STATIC ${CLI_SOURCES})
target_include_directories(rodbead_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(rodbead_cli PUBLIC rodbead_core)
