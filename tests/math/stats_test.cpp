#include "conisim/math/stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace conisim {
namespace {

TEST(Stats, WilsonIntervalMatchesNewcombesPublishedExamples) {
  // Newcombe (1998), Table I, method 3 (score interval without continuity correction), to the
  // four decimals printed there.
  struct Case {
    std::int64_t x, n;
    double low, high;
  };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = wilson_interval(c.x, c.n);
    EXPECT_NEAR(w.low, c.low, 5e-5) << c.x << "/" << c.n;
    EXPECT_NEAR(w.high, c.high, 5e-5) << c.x << "/" << c.n;
  }
}

TEST(Stats, WilsonIntervalIsSymmetricAndExactAtTheEnds) {
  const Interval a = wilson_interval(30, 100), b = wilson_interval(70, 100);
  EXPECT_NEAR(a.low, 1.0 - b.high, 1e-12);
  EXPECT_NEAR(a.high, 1.0 - b.low, 1e-12);
  EXPECT_EQ(wilson_interval(0, 10).low, 0.0);
  EXPECT_EQ(wilson_interval(10, 10).high, 1.0);
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_EQ(none.high, 1.0);
}

TEST(Stats, ExactMcNemarIsTheTwoSidedBinomialTestOnDiscordantPairs) {
  // Sums in logs: within 1e-12 of the exact fractions.
  EXPECT_NEAR(mcnemar_exact_p(1, 6), 2.0 * (1.0 + 7.0) / 128.0, 1e-12);  // 0.125
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 2.0 / 32.0, 1e-12);                 // 0.0625
  EXPECT_EQ(mcnemar_exact_p(6, 1), mcnemar_exact_p(1, 6));               // symmetric
  EXPECT_EQ(mcnemar_exact_p(4, 4), 1.0);                                 // capped at 1
  EXPECT_EQ(mcnemar_exact_p(0, 0), 1.0);                                 // no discordant pairs
  // References from exact integer arithmetic, 2 sum_k C(n, k) / 2^n: 0.00222143377 for b = 10,
  // c = 30, and 2.72846416e-10 for b = 400, c = 600 (large n stays finite and accurate).
  EXPECT_NEAR(mcnemar_exact_p(10, 30), 0.00222143377, 1e-10);
  EXPECT_NEAR(mcnemar_exact_p(400, 600) / 2.72846416e-10, 1.0, 1e-6);
}

TEST(Stats, PercentileIsTheNearestRankSampleWithoutInterpolation) {
  const std::vector<double> v{5.0, 1.0, 4.0, 2.0, 3.0};  // unsorted on purpose: percentile sorts a copy
  EXPECT_EQ(percentile(v, 0.5), 3.0);                    // v[5 / 2]
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 0.95), 5.0);  // floor(4.75) = 4
  EXPECT_EQ(percentile(v, 0.39), 2.0);  // floor(1.95) = 1
  EXPECT_EQ(percentile(v, 1.0), 5.0);   // clamped to the last sample
  EXPECT_EQ(percentile(v, 7.0), 5.0);
  EXPECT_EQ(percentile(v, -1.0), 1.0);
  EXPECT_EQ(v.front(), 5.0);  // the caller's vector is left as it was
  // Even counts: the upper median, not the mean of the middle two.
  EXPECT_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 0.5), 3.0);
  EXPECT_EQ(percentile({7.5}, 0.99), 7.5);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(Stats, PercentileExpressesTheMedianAndP99OfTheSimulationMetrics) {
  // The simulation's nearest-rank definition: the median v[n / 2], the p99 v[min(n - 1, floor(0.99 n))].
  for (std::size_t n : {1u, 2u, 99u, 100u, 101u, 1000u, 2001u}) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(static_cast<double>(i) * 1.7) * 100.0;
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(percentile(v, 0.5), sorted[n / 2]) << n;
    const std::size_t p99 = std::min(n - 1, static_cast<std::size_t>(0.99 * static_cast<double>(n)));
    EXPECT_EQ(percentile(v, 0.99), sorted[p99]) << n;
    EXPECT_EQ(percentile(v, 1.0), sorted.back()) << n;
  }
}

}  // namespace
}  // namespace conisim
