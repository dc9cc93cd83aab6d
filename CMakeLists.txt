cmake_minimum_required(VERSION 3.25)
project(conisim VERSION 0.1.0 DESCRIPTION "Closed-loop simulation testbed for quadrotor obstacle avoidance in UAV-UGV cooperation"
        LANGUAGES C CXX)

include(CTest)  # provides BUILD_TESTING (ON by default)
option(CONISIM_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(CONISIM_NATIVE "Compile with -march=native" ON)
option(CONISIM_SANITIZE "Instrument every target with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(CONISIM_FUZZ "Link the tests/fuzz harnesses with libFuzzer (needs clang; scripts/sanitize.sh)" OFF)
if(CONISIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONISIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(ConisimTarget)

add_subdirectory(src)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(CONISIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
