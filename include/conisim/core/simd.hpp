#pragma once
// Run-time choice of vector instructions for a few hot kernels whose results provably do not
// depend on the vector width: every operation is element-wise IEEE arithmetic (+, -, *, /, sqrt,
// compare-and-select) in the same order for every element, and the only reductions are min and
// max, which are exact in any order. Such a kernel compiled for AVX2 or AVX-512 returns the same
// bits as the portable build's SSE code, so one binary (the x86-64-v2 default, docs/building.md)
// runs them at the CPU's full width and its results still do not depend on the node it ran on.
// A sum qualifies only in a fixed number of partial sums that the code itself names (CoNi-OA's
// field: 16 float lanes, lane j taking elements j, j + 16, ..., then one fixed tree): a sum the
// compiler vectorises as a reduction takes the vector width's order, and so its rounding.
//
// FMA is never enabled for these variants (a fused multiply-add rounds once where the portable
// code rounds twice), and every target compiles with -ffp-contract=off (cmake/ConisimTarget.cmake).
// Each kernel's variants are checked bit for bit against its portable one by its unit test.
#include <string_view>

namespace conisim {

enum class SimdLevel : int {
  baseline = 0,  // what the build's -march gives (SSE4.2 for x86-64-v2)
  avx2 = 1,      // AVX2, 256-bit vectors
  avx512 = 2,    // AVX-512 F/VL/DQ/BW, 512-bit vectors
};

std::string_view to_string(SimdLevel level);

/// What this CPU and its operating system can run (x86-64: CPUID and the OS-enabled register
/// state, via the compiler's cpu-supports check); baseline elsewhere.
SimdLevel cpu_simd_level();

/// The level the kernels use: cpu_simd_level(), capped by the environment variable CONISIM_SIMD
/// (baseline, avx2 or avx512) when it is set. Decided once per process, at the first call, and
/// recorded in every output file. A value other than those three throws std::invalid_argument.
/// A cap changes no result, only the speed: it exists to show exactly that (tests, benchmarks).
SimdLevel simd_level();

/// Parses "baseline", "avx2" or "avx512"; throws std::invalid_argument with the accepted names.
SimdLevel parse_simd_level(std::string_view text);

/// fn_at(level) for the function-pointer table of one kernel: the widest variant not above level.
template <class Fn> Fn simd_variant(SimdLevel level, Fn baseline, Fn avx2, Fn avx512) {
  switch (level) {
    case SimdLevel::avx512:
      return avx512;
    case SimdLevel::avx2:
      return avx2;
    case SimdLevel::baseline:
      break;
  }
  return baseline;
}

}  // namespace conisim

// CONISIM_TARGET_AVX2 / CONISIM_TARGET_AVX512 mark a variant's entry point; the kernel's body is a
// CONISIM_SIMD_INLINE function that each entry point inlines, so the body is written once. Where
// the compiler or the CPU family has no such targets, all three entry points are the portable code.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CONISIM_TARGET_AVX2 __attribute__((target("avx2")))
#define CONISIM_TARGET_AVX512 __attribute__((target("avx2,avx512f,avx512vl,avx512dq,avx512bw")))
#define CONISIM_SIMD_INLINE inline __attribute__((always_inline))
#else
#define CONISIM_TARGET_AVX2
#define CONISIM_TARGET_AVX512
#define CONISIM_SIMD_INLINE inline
#endif
