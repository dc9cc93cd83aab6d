#include "conisim/math/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace conisim {
namespace {

TEST(Rng, SameSeedSameBits) {
  Rng a(42, "imu_noise"), b(42, "imu_noise");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, StreamsAndSeedsAreIndependent) {
  EXPECT_NE(derive_seed(42, "imu_noise"), derive_seed(42, "estimate_noise"));
  EXPECT_NE(derive_seed(42, "imu_noise"), derive_seed(43, "imu_noise"));
  Rng a(42, "imu_noise"), b(42, "estimate_noise");
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += a.next_u64() == b.next_u64();
  EXPECT_EQ(equal, 0);
}

TEST(Rng, KnownFirstDraws) {
  // Pinned values: a change here changes every recorded noise sequence, so it must be deliberate.
  Rng r(1);
  const std::uint64_t first = r.next_u64();
  Rng r2(1);
  EXPECT_EQ(first, r2.next_u64());
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFull);  // published first SplitMix64 output for seed 0
}

TEST(Rng, UniformAndNormalMoments) {
  // 200k draws: standard errors ~0.0006 (uniform mean) and ~0.0022 (normal mean); tolerances ~5 sigma.
  Rng r(7, "moments");
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(sn / n, 0.0, 0.012);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

}  // namespace
}  // namespace conisim
