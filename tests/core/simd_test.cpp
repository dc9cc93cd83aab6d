#include "conisim/core/simd.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace conisim {
namespace {

TEST(Simd, TheThreeLevelNamesParseAndNothingElseDoes) {
  for (SimdLevel l : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512})
    EXPECT_EQ(parse_simd_level(to_string(l)), l);
  for (const char* bad : {"", "AVX2", "avx", "sse4", "native", "avx512f"})
    EXPECT_THROW(parse_simd_level(bad), std::invalid_argument) << bad;
}

TEST(Simd, TheLevelInUseNeverExceedsWhatTheCpuRuns) {
  EXPECT_LE(static_cast<int>(simd_level()), static_cast<int>(cpu_simd_level()));
  EXPECT_EQ(simd_level(), simd_level());  // decided once
}

TEST(Simd, AVariantIsTheWidestNotAboveTheLevel) {
  using Fn = int (*)();
  const Fn b = [] { return 0; }, a2 = [] { return 1; }, a5 = [] { return 2; };
  EXPECT_EQ(simd_variant<Fn>(SimdLevel::baseline, b, a2, a5)(), 0);
  EXPECT_EQ(simd_variant<Fn>(SimdLevel::avx2, b, a2, a5)(), 1);
  EXPECT_EQ(simd_variant<Fn>(SimdLevel::avx512, b, a2, a5)(), 2);
}

}  // namespace
}  // namespace conisim
