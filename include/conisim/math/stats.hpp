#pragma once
// Statistics for success rates: the Wilson score interval of a binomial proportion (Wilson 1927;
// Newcombe, Stat. Med. 17, 1998, method 3) and the exact McNemar test of two paired binary
// outcomes (the binomial test on the discordant pairs).
#include <cstdint>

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

}  // namespace conisim
