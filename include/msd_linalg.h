/*
 * msd_linalg.h - dense linear algebra: singular values and eigenvalues of a real matrix (in
 * the flight core, libmsd_core; optional; also included by msd_robotics.h). Fixed capacities,
 * no heap, every iteration bounded; outputs untouched on error.
 */
#ifndef MSD_LINALG_H
#define MSD_LINALG_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Singular values of a rows x cols matrix A (row-major, row stride ld >= cols; rows and cols
 * 1..MSD_MAX_DOF), descending, into sigma (min(rows, cols) entries). One-sided Jacobi
 * (Hestenes), at most 60 sweeps; accurate to round-off relative to the largest. For J_g:
 * msd_singular_values(&ff.Jg[0][0], 6, n, MSD_MAX_LINKS, sigma). sigma may overlap A.
 * MSD_ERR_NULL, MSD_ERR_SIZE (rows, cols or ld out of range), MSD_ERR_NONFINITE (NaN or Inf
 * in A, or a singular value beyond DBL_MAX); sigma is written only on success. */
msd_status msd_singular_values(const double *A, int rows, int cols, int ld, double *sigma);

/* Eigenvalues of a real n x n matrix A (row-major, row stride ld >= n; n 1..MSD_EIG_MAX):
 * scaling by a power of two, balancing, Hessenberg reduction and Francis double-shift QR, at
 * most 30 max(10, n) iterations per eigenvalue (LAPACK dlahqr's bound); backward stable, so
 * a well-conditioned eigenvalue is accurate to round-off relative to the norm of A (defective
 * ones, e.g. of a Jordan block, only to its root). Order: increasing modulus, then increasing
 * real part; a complex pair adjacent with the positive imaginary part first. A is not
 * modified. MSD_ERR_NULL, MSD_ERR_SIZE (n or ld out of range), MSD_ERR_NONFINITE (NaN or
 * Inf in A), MSD_ERR_CONVERGENCE (the iteration bound reached: on matrices whose entries are
 * of one scale about once in 4 million random sparse ones, on nilpotent blocks, and none in
 * 2 million at n 2..6 with one entry in three non-zero; far more often on such sparse
 * matrices whose entries spread widely, measured with magnitudes 2^-e, e uniform in 0..S: none
 * in 200,000 for S <= 100, 0.005 % at S = 150, 0.12 % at 300, 7 % at 700, 14 % at 1100, rising
 * with n: 30 % at n = 6, S = 1100; scaling rows and columns to a narrower range first, or
 * handling this status, is then the caller's); re and im are written only on success, and
 * either may overlap A. */
/* 2 MSD_SO_MAX (msd_second_order.h): the first-order system of the largest second-order form */
#define MSD_EIG_MAX (6 + 2 * MSD_MAX_LINKS)
msd_status msd_eigenvalues(const double *A, int n, int ld, double *re, double *im);

#ifdef __cplusplus
}
#endif
#endif /* MSD_LINALG_H */
