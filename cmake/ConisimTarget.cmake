# Common compile settings for every conisim target.
function(conisim_settings target)
  # -Wno-array-bounds: GCC 12 false positives inside Eigen's AVX-512 loads of 3-vectors.
  # -Wno-restrict (GCC 12): false positives in libstdc++'s operator+(const char*, std::string&&)
  # (GCC bug 105329), reported inside <bits/char_traits.h> for any "text" + std::string.
  # -fno-math-errno and -fno-trapping-math let branch-free SIMD loops (sqrt, compare-and-select)
  # vectorise; neither changes a computed value (floating-point traps are never enabled).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-array-bounds
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                         -fopenmp-simd -fno-math-errno -fno-trapping-math -ffp-contract=off)
  if(CONISIM_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  elseif(CONISIM_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(${target} PRIVATE -march=${CONISIM_ARCH})
  endif()
  if(CONISIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CONISIM_SANITIZE)
    # Any finding aborts (no recovery), so ctest and the fuzzers see it as a failure.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  # CONISIM_FUZZ: libFuzzer's coverage feedback is not set here for every target but per source
  # file, on the readers the harnesses fuzz (src/CMakeLists.txt, CONISIM_FUZZ_READERS) and on the
  # harnesses: in the closed loop it made the instrumented suite about a third slower
  # (docs/robustness.md, "Measured").
endfunction()

# CONISIM_UNITY_BUILD: a library's sources compiled in batches of 8 per translation unit, so
# Eigen, CLI11 and the shared headers are parsed and instantiated once per batch. Numerics do not
# move: the code is ISO C++ (no -ffp-contract=fast), so inlining across what were separate files
# changes no floating-point result (checked with scripts/reference_sample.sh, docs/building.md).
function(conisim_unity target)
  if(CONISIM_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# conisim_component(NAME SOURCES ... DEPENDS ...): one library target per component,
# headers under include/conisim/<NAME>/, sources under src/<NAME>/.
function(conisim_component name)
  cmake_parse_arguments(C "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(conisim_${name} STATIC ${C_SOURCES})
  add_library(conisim::${name} ALIAS conisim_${name})
  target_include_directories(conisim_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(conisim_${name} PUBLIC ${C_DEPENDS} PRIVATE ${C_PRIVATE_DEPENDS})
  conisim_settings(conisim_${name})
  conisim_unity(conisim_${name})
endfunction()
