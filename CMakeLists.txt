cmake_minimum_required(VERSION 3.25)
project(conisim VERSION 0.1.0 DESCRIPTION "Closed-loop simulation testbed for quadrotor obstacle avoidance in UAV-UGV cooperation"
        LANGUAGES C CXX)

include(CTest)  # provides BUILD_TESTING (ON by default)
option(CONISIM_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(CONISIM_NATIVE "Compile for this machine's CPU (-march=native): faster, but the binary may not run on another node" OFF)
set(CONISIM_ARCH "x86-64-v2" CACHE STRING "-march baseline when CONISIM_NATIVE is OFF: the binary runs on any x86-64 node of that level")
# The level recorded in every output file (build_info().arch): results are comparable bit for bit
# only between builds of one level.
if(CONISIM_NATIVE)
  set(CONISIM_BUILD_ARCH "native")
elseif(CONISIM_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(CONISIM_BUILD_ARCH "${CONISIM_ARCH}")
else()
  set(CONISIM_BUILD_ARCH "compiler-default")
endif()
option(CONISIM_WERROR "Treat warnings in conisim's own code as errors (CI)" OFF)
option(CONISIM_UNITY_BUILD "Compile each library as a few unity sources: a fresh build in about half the CPU time (docs/building.md); OFF for quicker incremental rebuilds" ON)
option(CONISIM_SANITIZE "Instrument every target with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(CONISIM_PYTHON "Build the conisim Python module (pybind11, Debian's /usr/bin/python3) into build/python (docs/python.md)" ON)
option(CONISIM_FUZZ "Link the tests/fuzz harnesses with libFuzzer (needs clang; scripts/sanitize.sh)" OFF)
set(CONISIM_ALLOCATOR "jemalloc" CACHE STRING "malloc of the conisim executable: jemalloc (Debian's libjemalloc-dev; Ipopt's per-solve allocations cost ~8 % fewer instructions, docs/mpc.md) or system (glibc); never changes a result")
set_property(CACHE CONISIM_ALLOCATOR PROPERTY STRINGS jemalloc system)
if(NOT CONISIM_ALLOCATOR MATCHES "^(jemalloc|system)$")
  message(FATAL_ERROR "CONISIM_ALLOCATOR must be jemalloc or system, not '${CONISIM_ALLOCATOR}'")
endif()
if(CONISIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONISIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

# C++20 is a requirement of every conisim target (target_compile_features in cmake/ConisimTarget.cmake),
# which links pass on to whatever uses them, installed or not; no global standard.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(ConisimTarget)

add_subdirectory(src)
if(CONISIM_PYTHON)
  add_subdirectory(python)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(CONISIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# ---------------------------------------------------------------------------------------------
# Install (docs/extending.md): `cmake --install build --prefix P` puts the executable, the
# component libraries, the public headers and the CMake package (find_package(conisim)) under P;
# `cpack -G DEB` in the build directory makes a Debian package of the same files.
include(CMakePackageConfigHelpers)
get_property(CONISIM_EXPORTED GLOBAL PROPERTY CONISIM_COMPONENTS)
# The Python bridge is the executable's and the module's (an embedded interpreter), not a library
# to build on; deps only backs `conisim version`.
list(REMOVE_ITEM CONISIM_EXPORTED conisim_pybridge conisim_deps)
install(TARGETS conisim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${CONISIM_EXPORTED} EXPORT conisimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/conisim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/conisim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/conisim)
install(DIRECTORY configs scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/conisim)
set(CONISIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/conisim)
install(EXPORT conisimTargets NAMESPACE conisim:: DESTINATION ${CONISIM_CMAKE_DIR})
file(STRINGS include/conisim/core/plugin_library.hpp abi_line REGEX "kPluginAbiVersion = [0-9]+")
string(REGEX REPLACE ".*= ([0-9]+).*" "\\1" CONISIM_PLUGIN_ABI "${abi_line}")
configure_package_config_file(cmake/conisimConfig.cmake.in ${PROJECT_BINARY_DIR}/conisimConfig.cmake
                              INSTALL_DESTINATION ${CONISIM_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
# Exact: a plugin runs only in the conisim it was compiled against (C++ has no stable ABI).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/conisimConfigVersion.cmake COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/conisimConfig.cmake ${PROJECT_BINARY_DIR}/conisimConfigVersion.cmake
        DESTINATION ${CONISIM_CMAKE_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME conisim)
set(CPACK_PACKAGE_VENDOR "conisim")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "conisim developers")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The executable's shared libraries, as dpkg-shlibdeps finds them (libc, libstdc++, Ipopt, HDF5,
# OctoMap, FCL, yaml-cpp, zstd, jemalloc, Python), plus the -dev packages that the installed
# static libraries and conisimConfig.cmake need to link a plugin or a program against conisim.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libfcl-dev, libccd-dev, liboctomap-dev, coinor-libipopt-dev, libyaml-cpp-dev, libhdf5-dev, liblbfgs-dev, libzstd-dev, zlib1g-dev, pkg-config")
include(CPack)
