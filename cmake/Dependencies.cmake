# Every third-party library comes from a Debian package and is found here, once, for all targets.
# Facts about the Debian 12 packages (target names, quirks) are in docs/building.md.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)          # Eigen3::Eigen
find_package(ccd REQUIRED)                           # ccd (its config reports 2.0 for the 2.1 package)
find_package(fcl REQUIRED)                           # fcl (built with OctoMap support)
find_package(octomap REQUIRED)                       # octomap octomath (plain names)
find_package(yaml-cpp REQUIRED)                      # yaml-cpp (no namespace in 0.7)
find_package(HDF5 REQUIRED COMPONENTS C CXX)         # hdf5::hdf5 hdf5::hdf5_cpp
find_package(CLI11 REQUIRED)                         # CLI11::CLI11
find_package(ZLIB REQUIRED)                          # ZLIB::ZLIB (the journal's line checksums, crc32)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)  # PkgConfig::ZSTD (MCAP chunks)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # PkgConfig::IPOPT, carries -DHAVE_CSTDDEF

# liblbfgs ships neither a CMake config nor a pkg-config file.
find_path(LBFGS_INCLUDE_DIR lbfgs.h REQUIRED)
find_library(LBFGS_LIBRARY lbfgs REQUIRED)
# No version macro either: take the Debian package version, for `conisim version` only.
execute_process(COMMAND dpkg-query -W "-f=\${Version}" liblbfgs-dev OUTPUT_VARIABLE CONISIM_LBFGS_PKG_VERSION ERROR_QUIET)
if(NOT CONISIM_LBFGS_PKG_VERSION)
  set(CONISIM_LBFGS_PKG_VERSION "unknown")
endif()
if(NOT TARGET lbfgs::lbfgs)
  add_library(lbfgs::lbfgs UNKNOWN IMPORTED)
  set_target_properties(lbfgs::lbfgs PROPERTIES IMPORTED_LOCATION "${LBFGS_LIBRARY}"
                                                INTERFACE_INCLUDE_DIRECTORIES "${LBFGS_INCLUDE_DIR}")
endif()

if(BUILD_TESTING)
  find_package(GTest REQUIRED)                       # GTest::gtest GTest::gtest_main
endif()
if(CONISIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                   # benchmark::benchmark
endif()

# The executable's allocator (CONISIM_ALLOCATOR). The sanitizers bring their own malloc.
set(CONISIM_ALLOCATOR_USED "system")
if(CONISIM_ALLOCATOR STREQUAL "jemalloc" AND NOT CONISIM_SANITIZE AND NOT CONISIM_FUZZ)
  find_library(JEMALLOC_LIBRARY jemalloc)
  if(NOT JEMALLOC_LIBRARY)
    message(FATAL_ERROR "CONISIM_ALLOCATOR=jemalloc needs Debian's libjemalloc-dev (scripts/install-deps.sh installs it), "
                        "or configure with -DCONISIM_ALLOCATOR=system")
  endif()
  set(CONISIM_ALLOCATOR_USED "jemalloc")
endif()

if(CONISIM_PYTHON)
  # Debian's interpreter, whatever python3 comes first on PATH (python3-dev, pybind11-dev).
  if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module Development.Embed REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)              # pybind11::module (Debian's pybind11-dev)
endif()
