#pragma once
// Statistics for success rates: the Wilson score interval of a binomial proportion (Wilson 1927;
// Newcombe, Stat. Med. 17, 1998, method 3) and the exact McNemar test of two paired binary
// outcomes (the binomial test on the discordant pairs); nearest-rank percentiles of samples.
#include <cstdint>
#include <vector>

namespace conisim {

struct Interval {
  double low = 0.0, high = 1.0;
};

/// Wilson score interval for `successes` of `trials` at normal quantile z (1.959964: 95 %).
/// trials == 0 gives [0, 1]: nothing is known.
Interval wilson_interval(std::int64_t successes, std::int64_t trials, double z = 1.959963984540054);

/// Two-sided exact McNemar p-value for paired trials: b pairs where only the first method
/// succeeded, c where only the second did. p = min(1, 2 P[X <= min(b, c)]), X ~ Bin(b + c, 1/2);
/// 1 when there are no discordant pairs.
double mcnemar_exact_p(std::int64_t b, std::int64_t c);
/// Holm's step-down adjustment of a family of p-values (same order as given; each at most 1).
std::vector<double> holm_adjusted(const std::vector<double>& p);

/// The q-quantile of the samples v by nearest rank, with no interpolation: v sorted ascending,
/// then v[min(n - 1, floor(q n))] for n = v.size(). So q = 0.5 is v[n / 2] (the upper median for
/// even n), q = 0.99 is v[min(n - 1, floor(0.99 n))] and q >= 1 the maximum. The result is always
/// one of the samples (a measured time, not a blend of two). NaN for no samples; q < 0 counts as 0.
/// Takes v by value: it sorts its own copy.
double percentile(std::vector<double> v, double q);

}  // namespace conisim
