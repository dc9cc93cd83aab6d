#include "conisim/math/bunch_kaufman.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace conisim {

namespace {

/// Swaps rows and columns kk < kp of the trailing lower triangle (columns >= k), as the
/// symmetric permutation P_k of step k; for a 2x2 step (kk = k + 1) also the two entries of
/// column k. The columns of L before k keep their rows: solve() applies P_k in step order.
CONISIM_SIMD_INLINE void swap_symmetric(double* a, int n, int lda, int k, int kk, int kp, int kstep) {
  double* col_kk = a + static_cast<std::ptrdiff_t>(kk) * lda;
  double* col_kp = a + static_cast<std::ptrdiff_t>(kp) * lda;
  for (int i = kp + 1; i < n; ++i) std::swap(col_kk[i], col_kp[i]);
  for (int j = kk + 1; j < kp; ++j) std::swap(col_kk[j], a[kp + static_cast<std::ptrdiff_t>(j) * lda]);
  std::swap(col_kk[kk], col_kp[kp]);
  if (kstep == 2) {
    double* col_k = a + static_cast<std::ptrdiff_t>(k) * lda;
    std::swap(col_k[kk], col_k[kp]);
  }
}

/// target[i] += f_t * source_t[i] for i in [from, n), t in order: the rank-1 updates of a run of
/// 1x1 pivots, applied to one column with the additions in the order the column-by-column
/// algorithm makes them (each element's sum runs over t ascending; vectorised across i).
CONISIM_SIMD_INLINE void apply_run(double* target, int from, int n, const double* const* source, const double* f,
                                   int m) {
  int t = 0;
  for (; t + 4 <= m; t += 4) {
    const double *c0 = source[t], *c1 = source[t + 1], *c2 = source[t + 2], *c3 = source[t + 3];
    const double f0 = f[t], f1 = f[t + 1], f2 = f[t + 2], f3 = f[t + 3];
#pragma omp simd
    for (int i = from; i < n; ++i) {
      double v = target[i];
      v += f0 * c0[i];
      v += f1 * c1[i];
      v += f2 * c2[i];
      v += f3 * c3[i];
      target[i] = v;
    }
  }
  for (; t < m; ++t) {
    const double* c = source[t];
    const double ft = f[t];
#pragma omp simd
    for (int i = from; i < n; ++i) target[i] += ft * c[i];
  }
}

/// The updates of the run's columns p0 .. p0 + len - 1 (unscaled, with reciprocal pivots r) that
/// column j receives, rows j' >= from: f_t = -r_t a(j, t), skipping f_t = 0 as the
/// column-by-column update does.
CONISIM_SIMD_INLINE void update_from_run(double* a, int n, int lda, int p0, int len, const double* r, int j, int from) {
  const double* source[BunchKaufmanOptions::kMaxPanelColumns];
  double f[BunchKaufmanOptions::kMaxPanelColumns];
  int m = 0;
  for (int t = 0; t < len; ++t) {
    const double* ct = a + static_cast<std::ptrdiff_t>(p0 + t) * lda;
    const double ft = -r[t] * ct[j];
    if (ft == 0.0) continue;
    source[m] = ct;
    f[m] = ft;
    ++m;
  }
  apply_run(a + static_cast<std::ptrdiff_t>(j) * lda, from, n, source, f, m);
}

}  // namespace

void BunchKaufmanOptions::validate() const {
  if (!(panel_columns >= 1 && panel_columns <= kMaxPanelColumns))
    throw std::invalid_argument("BunchKaufmanOptions::panel_columns must be in [1, " +
                                std::to_string(kMaxPanelColumns) + "]");
}

namespace {

CONISIM_SIMD_INLINE BunchKaufmanInertia factor(double* a, int n, int lda, int* pivots,
                                               const BunchKaufmanOptions& options) {
  options.validate();
  const double alpha = (1.0 + std::sqrt(17.0)) / 8.0;  // minimises the growth bound (Bunch & Kaufman 1977)
  double amax = 0.0;
  for (int j = 0; j < n; ++j) {
    const double* col = a + static_cast<std::ptrdiff_t>(j) * lda;
    for (int i = j; i < n; ++i) amax = std::max(amax, std::abs(col[i]));
  }
  const double tol = std::max(options.absolute_zero_tolerance,
                              options.relative_zero_tolerance * n * std::numeric_limits<double>::epsilon() * amax);
  BunchKaufmanInertia inertia;
  const int panel = options.panel_columns;
  double r_run[BunchKaufmanOptions::kMaxPanelColumns];
  int k = 0;
  while (k < n) {
    if (panel > 1) {
      // A run of 1x1 pivots without interchange, each column brought up to date left-looking.
      // Bunch-Kaufman keeps a_kk without interchange when |a_kk| >= alpha max_i>k |a_ik|.
      const int p0 = k;
      bool stopped = false;  // column k is up to date but needs the general step
      while (k < n && k - p0 < panel) {
        double* ck = a + static_cast<std::ptrdiff_t>(k) * lda;
        update_from_run(a, n, lda, p0, k - p0, r_run, k, k);
        const double absakk = std::abs(ck[k]);
        double colmax = 0.0;
        for (int i = k + 1; i < n; ++i) colmax = std::max(colmax, std::abs(ck[i]));
        if (!(std::max(absakk, colmax) > tol) || !(absakk >= alpha * colmax)) {
          stopped = true;
          break;
        }
        (ck[k] > 0.0 ? inertia.positive : inertia.negative) += 1;
        r_run[k - p0] = 1.0 / ck[k];
        pivots[k] = k;
        ++k;
      }
      const int len = k - p0;
      if (len > 0) {
        for (int j = stopped ? k + 1 : k; j < n; ++j) update_from_run(a, n, lda, p0, len, r_run, j, j);
        for (int t = 0; t < len; ++t) {
          double* ct = a + static_cast<std::ptrdiff_t>(p0 + t) * lda;
          for (int i = p0 + t + 1; i < n; ++i) ct[i] *= r_run[t];
        }
      }
      if (!stopped) continue;
    }
    double* ck = a + static_cast<std::ptrdiff_t>(k) * lda;
    const double absakk = std::abs(ck[k]);
    int imax = k;
    double colmax = 0.0;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(ck[i]) > colmax) colmax = std::abs(ck[i]), imax = i;
    if (!(std::max(absakk, colmax) > tol)) {  // also a NaN column: no pivot can be trusted
      std::fill(ck + k, ck + n, 0.0);
      pivots[k] = k;
      ++inertia.zero;
      ++k;
      continue;
    }
    int kp = k, kstep = 1;
    if (absakk < alpha * colmax) {
      double rowmax = 0.0;  // largest off-diagonal entry of row/column imax in the trailing matrix
      for (int j = k; j < imax; ++j)
        rowmax = std::max(rowmax, std::abs(a[imax + static_cast<std::ptrdiff_t>(j) * lda]));
      const double* cimax = a + static_cast<std::ptrdiff_t>(imax) * lda;
      for (int i = imax + 1; i < n; ++i) rowmax = std::max(rowmax, std::abs(cimax[i]));
      if (absakk >= alpha * colmax * (colmax / rowmax)) {
        kp = k;
      } else if (std::abs(cimax[imax]) >= alpha * rowmax) {
        kp = imax;
      } else {
        kp = imax;
        kstep = 2;
      }
    }
    const int kk = k + kstep - 1;
    if (kp != kk) swap_symmetric(a, n, lda, k, kk, kp, kstep);
    if (kstep == 1) {
      const double d = ck[k];
      (d > 0.0 ? inertia.positive : inertia.negative) += 1;
      const double r = 1.0 / d;
      // A22 -= c c^T / d on the lower triangle, column by column (contiguous, vectorised).
      for (int j = k + 1; j < n; ++j) {
        const double f = -r * ck[j];
        if (f == 0.0) continue;
        double* cj = a + static_cast<std::ptrdiff_t>(j) * lda;
        for (int i = j; i < n; ++i) cj[i] += f * ck[i];
      }
      for (int i = k + 1; i < n; ++i) ck[i] *= r;
      pivots[k] = kp;
    } else {
      double* c2 = ck + lda;  // column k + 1
      const double d11 = ck[k], d21 = ck[k + 1], d22 = c2[k + 1];
      const double det = d11 * d22 - d21 * d21;  // |det| >= (1 - alpha^2) d21^2 > 0 by the pivot choice
      if (det < 0.0) {
        ++inertia.positive, ++inertia.negative;
      } else {
        (d11 + d22 > 0.0 ? inertia.positive : inertia.negative) += 2;
      }
      ++inertia.two_by_two;
      const double e11 = d22 / det, e22 = d11 / det, e21 = -d21 / det;  // D^{-1}
      // A22 -= C D^{-1} C^T with C = [c1 c2]; row j of L = C_j D^{-1} overwrites C_j once
      // column j is updated (later columns read only rows below j).
      for (int j = k + 2; j < n; ++j) {
        const double w1 = ck[j] * e11 + c2[j] * e21, w2 = ck[j] * e21 + c2[j] * e22;
        double* cj = a + static_cast<std::ptrdiff_t>(j) * lda;
        for (int i = j; i < n; ++i) cj[i] -= ck[i] * w1 + c2[i] * w2;
        ck[j] = w1;
        c2[j] = w2;
      }
      pivots[k] = pivots[k + 1] = -(kp + 1);
    }
    k += kstep;
  }
  return inertia;
}

CONISIM_SIMD_INLINE void solve(const double* a, int n, int lda, const int* pivots, double* b) {
  // L D y = P b, step by step in the order of factorization (LAPACK's dsytrs, lower).
  int k = 0;
  while (k < n) {
    const double* ck = a + static_cast<std::ptrdiff_t>(k) * lda;
    if (pivots[k] >= 0) {
      if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
      const double bk = b[k];
      for (int i = k + 1; i < n; ++i) b[i] -= ck[i] * bk;
      b[k] = ck[k] != 0.0 ? bk / ck[k] : 0.0;  // a zero pivot: that component is 0
      k += 1;
    } else {
      const int kp = -pivots[k] - 1;
      if (kp != k + 1) std::swap(b[k + 1], b[kp]);
      const double* c2 = ck + lda;
      const double b1 = b[k], b2 = b[k + 1];
      for (int i = k + 2; i < n; ++i) b[i] -= ck[i] * b1 + c2[i] * b2;
      const double d11 = ck[k], d21 = ck[k + 1], d22 = c2[k + 1];
      const double det = d11 * d22 - d21 * d21;
      b[k] = (d22 * b1 - d21 * b2) / det;
      b[k + 1] = (d11 * b2 - d21 * b1) / det;
      k += 2;
    }
  }
  // L^T x = y, then the interchanges in reverse.
  k = n - 1;
  while (k >= 0) {
    const double* ck = a + static_cast<std::ptrdiff_t>(k) * lda;
    double s = 0.0;
    for (int i = k + 1; i < n; ++i) s += ck[i] * b[i];
    b[k] -= s;
    if (pivots[k] >= 0) {
      if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
      k -= 1;
    } else {
      const double* c1 = ck - lda;  // column k - 1: the block is (k - 1, k)
      double s1 = 0.0;
      for (int i = k + 1; i < n; ++i) s1 += c1[i] * b[i];
      b[k - 1] -= s1;
      const int kp = -pivots[k] - 1;
      if (kp != k) std::swap(b[k], b[kp]);
      k -= 2;
    }
  }
}

BunchKaufmanInertia factor_baseline(double* a, int n, int lda, int* pivots, const BunchKaufmanOptions& options) {
  return factor(a, n, lda, pivots, options);
}
CONISIM_TARGET_AVX2 BunchKaufmanInertia factor_avx2(double* a, int n, int lda, int* pivots,
                                                    const BunchKaufmanOptions& options) {
  return factor(a, n, lda, pivots, options);
}
CONISIM_TARGET_AVX512 BunchKaufmanInertia factor_avx512(double* a, int n, int lda, int* pivots,
                                                        const BunchKaufmanOptions& options) {
  return factor(a, n, lda, pivots, options);
}
void solve_baseline(const double* a, int n, int lda, const int* pivots, double* b) { solve(a, n, lda, pivots, b); }
CONISIM_TARGET_AVX2 void solve_avx2(const double* a, int n, int lda, const int* pivots, double* b) {
  solve(a, n, lda, pivots, b);
}
CONISIM_TARGET_AVX512 void solve_avx512(const double* a, int n, int lda, const int* pivots, double* b) {
  solve(a, n, lda, pivots, b);
}

}  // namespace

BunchKaufmanFactorKernel bunch_kaufman_factor_kernel(SimdLevel level) {
  return simd_variant<BunchKaufmanFactorKernel>(level, factor_baseline, factor_avx2, factor_avx512);
}
BunchKaufmanSolveKernel bunch_kaufman_solve_kernel(SimdLevel level) {
  return simd_variant<BunchKaufmanSolveKernel>(level, solve_baseline, solve_avx2, solve_avx512);
}

BunchKaufmanInertia bunch_kaufman_factor(double* a, int n, int lda, int* pivots, const BunchKaufmanOptions& options) {
  static const BunchKaufmanFactorKernel kernel = bunch_kaufman_factor_kernel(simd_level());
  return kernel(a, n, lda, pivots, options);
}

void bunch_kaufman_solve(const double* a, int n, int lda, const int* pivots, double* b) {
  static const BunchKaufmanSolveKernel kernel = bunch_kaufman_solve_kernel(simd_level());
  kernel(a, n, lda, pivots, b);
}

}  // namespace conisim
