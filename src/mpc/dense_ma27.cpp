#include "conisim/mpc/dense_ma27.hpp"

#include <algorithm>
#include <limits>
#include <mutex>

#include "conisim/math/bunch_kaufman.hpp"

namespace conisim::dense_ma27 {

long long required_la(int n, int nz) { return static_cast<long long>(nz) + static_cast<long long>(n) * n; }
long long required_liw(int n) { return static_cast<long long>(kIwHeader) + n; }

namespace {

constexpr int kInfoSize = 20;  // INFO(20)

/// MA27's order and entry-count checks, shared by MA27AD and MA27BD: IFLAG -1 for N (also an
/// order whose dense factor the Fortran integer cannot address), -2 for NZ, the value in INFO(2).
bool sizes_valid(ipfint n, ipfint nz, ipfint* info) {
  if (n < 1 || required_la(n, std::max<ipfint>(nz, 0)) > std::numeric_limits<ipfint>::max()) {
    info[0] = -1, info[1] = n;
    return false;
  }
  if (nz < 0) {
    info[0] = -2, info[1] = nz;
    return false;
  }
  return true;
}

}  // namespace

void register_with_ipopt() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&conisim_ma27ad, &conisim_ma27bd, &conisim_ma27cd, &conisim_ma27id); });
}

}  // namespace conisim::dense_ma27

using conisim::dense_ma27::kInfoSize;
using conisim::dense_ma27::kIwHeader;

extern "C" {

void conisim_ma27id(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  icntl[0] = 6;  // ICNTL(1): unit for error messages (none are printed)
  icntl[1] = 6;  // ICNTL(2): unit for diagnostics
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;  // CNTL(1): MA27's threshold u (unused by Bunch-Kaufman)
  cntl[1] = 1.0;  // CNTL(2): MA27's fratio (unused: no analysis)
  cntl[2] = 0.0;  // CNTL(3): pivots no larger than this are zero
}

void conisim_ma27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* /*iw*/, ipfint* /*liw*/,
                    ipfint* ikeep, ipfint* /*iw1*/, ipfint* nsteps, ipfint* iflag, ipfint* /*icntl*/, double* /*cntl*/,
                    ipfint* info, double* ops) {
  using namespace conisim::dense_ma27;
  std::fill(info, info + kInfoSize, 0);
  *nsteps = 1;
  *ops = 0.0;
  // IFLAG = 0 asks for a pivot order; any other value supplies one in IKEEP. Both are fine:
  // the dense factorization chooses its pivots by value, at MA27BD.
  (void)iflag;
  if (!sizes_valid(*n, *nz, info)) return;
  ipfint out_of_range = 0;  // MA27 ignores such entries with a warning (IFLAG = 1)
  for (ipfint e = 0; e < *nz; ++e)
    if (irn[e] < 1 || irn[e] > *n || icn[e] < 1 || icn[e] > *n) ++out_of_range;
  if (out_of_range > 0) info[0] = 1, info[1] = out_of_range;
  for (ipfint i = 0; i < *n; ++i) ikeep[i] = i + 1;     // the pivot order it would keep: the identity
  info[4] = static_cast<ipfint>(required_la(*n, *nz));  // INFO(5): LA needed by MA27BD
  info[5] = static_cast<ipfint>(required_liw(*n));      // INFO(6): LIW needed by MA27BD
  *ops = static_cast<double>(*n) * *n * *n / 3.0;       // multiply-adds of the factorization
}

void conisim_ma27bd(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, double* a, ipfint* la, ipfint* iw,
                    ipfint* liw, ipfint* /*ikeep*/, ipfint* /*nsteps*/, ipfint* maxfrt, ipfint* /*iw1*/,
                    ipfint* /*icntl*/, double* cntl, ipfint* info) {
  using namespace conisim::dense_ma27;
  std::fill(info, info + kInfoSize, 0);
  const ipfint N = *n, NZ = *nz;
  if (!sizes_valid(N, NZ, info)) return;
  if (*liw < required_liw(N)) {
    info[0] = -3;  // LIW too small; INFO(2): the size needed
    info[1] = static_cast<ipfint>(required_liw(N));
    return;
  }
  if (*la < required_la(N, NZ)) {
    info[0] = -4;  // LA too small; INFO(2): the size needed
    info[1] = static_cast<ipfint>(required_la(N, NZ));
    return;
  }
  double* f = a + NZ;             // the dense n x n matrix, column-major, lower triangle used
  for (ipfint j = 0; j < N; ++j)  // the lower triangle only: the factorization never reads the upper
    std::fill(f + static_cast<std::ptrdiff_t>(j) * N + j, f + static_cast<std::ptrdiff_t>(j + 1) * N, 0.0);
  for (ipfint e = 0; e < NZ; ++e) {
    const ipfint i = irn[e] - 1, j = icn[e] - 1;
    if (i < 0 || i >= N || j < 0 || j >= N) continue;                             // reported by MA27AD
    f[std::max(i, j) + static_cast<std::ptrdiff_t>(std::min(i, j)) * N] += a[e];  // (i, j) and (j, i) are one entry
  }
  conisim::BunchKaufmanOptions options;
  options.absolute_zero_tolerance = cntl[2];
  const conisim::BunchKaufmanInertia inertia = conisim::bunch_kaufman_factor(f, N, N, iw + kIwHeader, options);
  iw[0] = N;
  iw[1] = NZ;
  iw[2] = inertia.rank();
  *maxfrt = N;                                                  // the "front" is the whole matrix: W in MA27CD needs N
  info[8] = static_cast<ipfint>(N) * N;                         // INFO(9): reals holding the factors
  info[9] = N + kIwHeader;                                      // INFO(10): integers holding the factors
  info[13] = inertia.two_by_two;                                // INFO(14): 2x2 pivots
  info[14] = inertia.negative;                                  // INFO(15): negative eigenvalues
  if (inertia.zero > 0) info[0] = 3, info[1] = inertia.rank();  // rank deficient: a warning, the rank in INFO(2)
}

void conisim_ma27cd(ipfint* n, double* a, ipfint* la, ipfint* iw, ipfint* liw, double* /*w*/, ipfint* /*maxfrt*/,
                    double* rhs, ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/, double* /*cntl*/) {
  const ipfint N = *n;
  // MA27CD has no error return: factors that do not match make the solution NaN, which Ipopt
  // treats as a failed step, rather than a read outside the arrays.
  const bool valid = *liw >= kIwHeader + N && iw[0] == N && iw[1] >= 0 &&
                     static_cast<long long>(iw[1]) + static_cast<long long>(N) * N <= *la;
  if (!valid) {
    std::fill(rhs, rhs + N, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  conisim::bunch_kaufman_solve(a + iw[1], N, N, iw + kIwHeader, rhs);
}

}  // extern "C"
