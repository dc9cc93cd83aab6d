#pragma once
// Dense symmetric indefinite factorization P A P^T = L D L^T with Bunch-Kaufman pivoting
// (Bunch & Kaufman, "Some stable methods for calculating inertia and solving symmetric linear
// systems", Math. Comp. 31, 1977; the partial-pivoting variant of Golub & Van Loan, Matrix
// Computations, 4th ed., Alg. 4.4.4): D is block diagonal with 1x1 and 2x2 blocks, L unit lower
// triangular, and the element growth is bounded with alpha = (1 + sqrt 17) / 8. By Sylvester's
// law of inertia the signs of D's eigenvalues are A's: this is what an interior-point method
// needs to know whether its KKT matrix has the right inertia.
//
// Storage: column-major, the lower triangle of A overwritten by L (below the diagonal, unit
// diagonal implied) and D (its diagonal and, for a 2x2 block at k, k+1, the entry (k+1, k)).
// The upper triangle is neither read nor written. No allocation: the caller owns every array,
// so one workspace serves any number of factorizations (the NMPC's per-iteration solves).
#include <cstdint>
#include <span>

#include "conisim/core/simd.hpp"

namespace conisim {

/// Pivot record, as LAPACK's dsytrf keeps it (0-based here): pivots[k] = p >= 0 is a 1x1 block
/// at k after rows/columns k and p were swapped; pivots[k] = pivots[k+1] = -(p + 1) is a 2x2
/// block at k, k+1 after k+1 and p were swapped.
struct BunchKaufmanInertia {
  int positive = 0;    // eigenvalues of D (so of A) > 0
  int negative = 0;    // < 0
  int zero = 0;        // pivots treated as zero (a column no larger than the zero tolerance)
  int two_by_two = 0;  // number of 2x2 blocks
  int rank() const { return positive + negative; }
};

struct BunchKaufmanOptions {
  /// A pivot column whose largest entry (diagonal included) is no larger than this, after the
  /// updates of the steps before, is a zero pivot: the matrix is rank deficient there. In units
  /// of the largest |a_ij| of the input matrix, times its order n: rounding of an exactly
  /// singular matrix leaves about n eps max|a_ij| (Higham, Accuracy and Stability of Numerical
  /// Algorithms, 2nd ed., Sec. 11.1). 0 treats only exact zeros as zero.
  double relative_zero_tolerance = 1.0;  // (multiples of n eps max|a_ij|)
  /// Absolute floor of the same test, as MA27's CNTL(3).
  double absolute_zero_tolerance = 0.0;
  /// Runs of 1x1 pivots that need no interchange (most steps of a positive definite matrix) are
  /// taken up to this many columns at a time: each column is brought up to date from the run
  /// before it (left-looking), and the rest of the matrix receives the run's updates in one pass
  /// instead of one pass per column. The pivot decisions, and every floating-point operation and
  /// its order, are those of the column-by-column (right-looking) algorithm, so the factors are
  /// bit-identical for any value (test BunchKaufman.ThePanelWidthChangesNoBit); only the memory
  /// traffic changes. 1: column by column. Measured: docs/mpc.md.
  int panel_columns = 16;
  static constexpr int kMaxPanelColumns = 32;
  void validate() const;
};

/// Factors the n x n matrix in `a` (leading dimension lda >= n) in place; `pivots` has n entries.
/// A zero pivot is recorded as a 1x1 block of value 0 and skipped: the factorization continues,
/// and solve() sets that component of the solution to 0.
BunchKaufmanInertia bunch_kaufman_factor(double* a, int n, int lda, int* pivots,
                                         const BunchKaufmanOptions& options = {});

/// Solves A x = b with the factors of bunch_kaufman_factor, overwriting b with x.
void bunch_kaufman_solve(const double* a, int n, int lda, const int* pivots, double* b);

/// The variants the two functions above run (those of simd_level(), chosen once): every update is
/// element-wise and every reduction a max or an in-order sum, so each variant's factors and
/// solutions are bit-identical to the baseline's (conisim/core/simd.hpp; tested).
using BunchKaufmanFactorKernel = BunchKaufmanInertia (*)(double* a, int n, int lda, int* pivots,
                                                         const BunchKaufmanOptions& options);
using BunchKaufmanSolveKernel = void (*)(const double* a, int n, int lda, const int* pivots, double* b);
BunchKaufmanFactorKernel bunch_kaufman_factor_kernel(SimdLevel level);
BunchKaufmanSolveKernel bunch_kaufman_solve_kernel(SimdLevel level);

}  // namespace conisim
