# Generates build_info.hpp at configure time and refreshes the git SHA and source hash at every
# build (a custom target), so a stale header never claims the wrong source.
set(RODBEAD_BUILD_INFO_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(rodbead_build_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUT=${RODBEAD_BUILD_INFO_DIR}/rodbead/build_info.hpp
    -DVERSION=${PROJECT_VERSION}
    -DCOMPILER=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}
    "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} -ffp-contract=off"
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DHDF5_VERSION=${HDF5_VERSION}
    -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${RODBEAD_BUILD_INFO_DIR}/rodbead/build_info.hpp
  COMMENT "Stamping build information")
