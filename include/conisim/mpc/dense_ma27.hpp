#pragma once
// A dense symmetric indefinite solver behind HSL MA27's calling convention, so that Ipopt's own
// MA27 interface (linear_solver = ma27) drives it. Ipopt 3.11 resolves MA27 at run time; its
// HSL loader (libipopt's LSL_setMA27) also accepts functions compiled into the program, which
// register_dense_ma27() hands it. No shared library, no file, no HSL code.
//
// The convention, as HSL's MA27 specification documents it and Ipopt's Ma27TSolverInterface
// calls it: MA27ID fills ICNTL(30)/CNTL(5) with defaults; MA27AD analyses the pattern (IRN, ICN:
// 1-based, either triangle, duplicates summed) and recommends LA (INFO(5)) and LIW (INFO(6));
// MA27BD factorizes the values in A(1:NZ), in place in A and IW, reporting IFLAG = INFO(1) (0,
// 3 = rank deficient with the rank in INFO(2), -3 / -4 = IW / A too small with the size needed
// in INFO(2)), the number of 2x2 pivots in INFO(14) and of negative eigenvalues in INFO(15);
// MA27CD solves with the factors, the right-hand side overwritten by the solution.
//
// Here the pattern is not used beyond its size: A is factored dense with Bunch-Kaufman pivoting
// (conisim/math/bunch_kaufman.hpp), n^2 doubles after the NZ input values, the pivot record in
// IW. For the NMPC's KKT matrices (order 80-120, a dense Gauss-Newton Hessian) that is less work
// than any sparse analysis. Every call works only on the arrays passed in: no global or static
// mutable state, so two solvers in two threads do not meet (MUMPS aborts in that case).
//
// What is not MA27: CNTL(1), the threshold pivoting tolerance u, is not used (Bunch-Kaufman's
// alpha is fixed), so Ipopt should be told ma27_pivtolmax = ma27_pivtol (raising the tolerance
// would only refactor the same matrix); a pivot column no larger than max(CNTL(3),
// n eps max|a_ij|) is a zero pivot (MA27: CNTL(3) only); ICNTL(1..2) (Fortran units for
// messages) are ignored: nothing is printed.
#include <coin/HSLLoader.h>

namespace conisim::dense_ma27 {

/// The order of the matrix stored in IW(1), where MA27CD finds it back, and the layout after it.
inline constexpr int kIwHeader = 3;  // IW(1) = n, IW(2) = offset of the factor in A, IW(3) = rank

/// Size of A that MA27BD needs for order n with nz entries: the values, then the dense factor.
long long required_la(int n, int nz);
/// Size of IW that MA27BD needs for order n: the header and the pivot record.
long long required_liw(int n);

}  // namespace conisim::dense_ma27

// The four routines, with C linkage (the loader's function pointer types) under names of their
// own, so that they never meet an HSL library's ma27ad_ and the like.
extern "C" {
void conisim_ma27id(ipfint* icntl, double* cntl);
void conisim_ma27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* iw, ipfint* liw, ipfint* ikeep,
                    ipfint* iw1, ipfint* nsteps, ipfint* iflag, ipfint* icntl, double* cntl, ipfint* info, double* ops);
void conisim_ma27bd(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, double* a, ipfint* la, ipfint* iw,
                    ipfint* liw, ipfint* ikeep, ipfint* nsteps, ipfint* maxfrt, ipfint* iw1, ipfint* icntl,
                    double* cntl, ipfint* info);
void conisim_ma27cd(ipfint* n, double* a, ipfint* la, ipfint* iw, ipfint* liw, double* w, ipfint* maxfrt, double* rhs,
                    ipfint* iw1, ipfint* nsteps, ipfint* icntl, double* cntl);
}

namespace conisim::dense_ma27 {

/// Hands the four routines to libipopt's HSL loader (idempotent; safe from several threads).
/// After it, linear_solver = ma27 uses them in every IpoptApplication of the process.
void register_with_ipopt();

}  // namespace conisim::dense_ma27
