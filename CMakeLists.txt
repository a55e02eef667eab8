cmake_minimum_required(VERSION 3.22)
project(rodbead VERSION 0.1.0 LANGUAGES C CXX)

option(RODBEAD_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(RODBEAD_WITH_ANALYSES "Build the analysis executables (analyses/)" ON)
option(RODBEAD_VALIDATE "Keep internal invariant checks in Release builds" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -ffp-contract=off: no fused multiply-add contraction, so that the same source gives the same
# bits whatever the compiler decides to fuse; reproducibility is worth the few per cent.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Build information stamped into every output file (HOOMD's build_info): version, git SHA,
# a hash of the source tree, compiler and flags.
include(cmake/BuildInfo.cmake)

add_subdirectory(core)
if(RODBEAD_WITH_ANALYSES)
  add_subdirectory(analyses)
endif()
add_subdirectory(pipeline)

if(RODBEAD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
