#include "conisim/core/simd.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace conisim {

std::string_view to_string(SimdLevel level) {
  switch (level) {
    case SimdLevel::baseline:
      return "baseline";
    case SimdLevel::avx2:
      return "avx2";
    case SimdLevel::avx512:
      return "avx512";
  }
  return "baseline";
}

SimdLevel parse_simd_level(std::string_view text) {
  for (SimdLevel l : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512})
    if (text == to_string(l)) return l;
  throw std::invalid_argument("CONISIM_SIMD: '" + std::string(text) + "' is not one of baseline, avx2, avx512");
}

SimdLevel cpu_simd_level() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw"))
    return SimdLevel::avx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::avx2;
#endif
  return SimdLevel::baseline;
}

SimdLevel simd_level() {
  // Function-local: initialised once, thread-safe, and read-only afterwards.
  static const SimdLevel level = [] {
    const SimdLevel cpu = cpu_simd_level();
    const char* cap = std::getenv("CONISIM_SIMD");
    if (cap == nullptr || *cap == '\0') return cpu;
    const SimdLevel wanted = parse_simd_level(cap);
    return static_cast<int>(wanted) < static_cast<int>(cpu) ? wanted : cpu;
  }();
  return level;
}

}  // namespace conisim
