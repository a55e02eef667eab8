# rba_common: statistics, the result writer and whatever else the analyses share (every .cpp in
# this folder, so files added here join the library without editing this list).
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rba_common STATIC ${COMMON_SOURCES})
target_include_directories(rba_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rba_common PUBLIC rba_reader Eigen3::Eigen PkgConfig::FFTW3)
