#include "conisim/math/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conisim {

Interval wilson_interval(std::int64_t successes, std::int64_t trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials), p = static_cast<double>(successes) / n, z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  // At p = 0 (1) the bound is exactly 0 (1); clamp the rounding of centre - half.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

double mcnemar_exact_p(std::int64_t b, std::int64_t c) {
  const std::int64_t n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  // P[X <= k] for X ~ Bin(n, 1/2): terms C(n, i) / 2^n by the ratio (n - i) / (i + 1), summed in
  // logs (log-sum-exp) so that n in the thousands neither overflows nor underflows.
  double log_term = -static_cast<double>(n) * std::log(2.0), log_sum = log_term;
  for (std::int64_t i = 0; i < k; ++i) {
    log_term += std::log(static_cast<double>(n - i)) - std::log(static_cast<double>(i + 1));
    const double hi = std::max(log_sum, log_term), lo = std::min(log_sum, log_term);
    log_sum = hi + std::log1p(std::exp(lo - hi));
  }
  const double tail = std::exp(log_sum);
  return std::min(1.0, 2.0 * tail);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double rank = std::max(0.0, q * static_cast<double>(v.size()));  // floor by the conversion below
  return v[std::min(v.size() - 1, static_cast<std::size_t>(rank))];
}

std::vector<double> holm_adjusted(const std::vector<double>& p) {
  // Sort ascending; the i-th smallest (from 0) is multiplied by (m - i), kept non-decreasing.
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size(), 1.0);
  double running = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(order.size() - i) * p[order[i]]));
    out[order[i]] = running;
  }
  return out;
}

}  // namespace conisim
