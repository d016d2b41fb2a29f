/* test_eigen.c - the linear-algebra room (src/linalg.c): msd_eigenvalues on matrices whose
 * spectra are known in closed form (companion matrices of polynomials with chosen roots, plane
 * rotations, symmetric Q diag Q^T, a defective Jordan block, triangular), in the documented
 * order; msd_singular_values against U diag(sigma) V^T built here and against a rank-deficient
 * matrix; bad arguments. */
#include "msd_robotics.h"
#include "test_chains.h"

#include <float.h>

/* Householder Q = 1 - 2 u u^T / u^T u, n x n row-major */
static void householder(const double *u, int n, double *Q)
{
    double uu = 0.0;
    for (int i = 0; i < n; ++i) {
        uu += u[i] * u[i];
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            Q[i * n + j] = (i == j ? 1.0 : 0.0) - 2.0 * u[i] * u[j] / uu;
        }
    }
}

/* x^5 - 15 x^4 + 85 x^3 - 225 x^2 + 274 x - 120 = (x-1)(x-2)(x-3)(x-4)(x-5), and
 * (x^2 + 1)(x^2 + 4) = x^4 + 5 x^2 + 4 (roots +-i, +-2i): their companion matrices. */
static void companion_matrices_have_the_roots_of_their_polynomials(void)
{
    const double c5[5] = {-15.0, 85.0, -225.0, 274.0, -120.0};
    double A[25] = {0.0}, re[5], im[5];
    for (int j = 0; j < 5; ++j) {
        A[j] = -c5[j];
    }
    for (int i = 1; i < 5; ++i) {
        A[i * 5 + i - 1] = 1.0;
    }
    CHECK_STATUS(msd_eigenvalues(A, 5, 5, re, im), MSD_OK);
    for (int i = 0; i < 5; ++i) {
        CHECK_CLOSE(re[i], (double)(i + 1), 1e-10, 1.0);
        CHECK(fabs(im[i]) <= 1e-10);
    }
    const double c4[4] = {0.0, 5.0, 0.0, 4.0};
    double B[16] = {0.0}, r4[4], i4[4];
    for (int j = 0; j < 4; ++j) {
        B[j] = -c4[j];
    }
    for (int i = 1; i < 4; ++i) {
        B[i * 4 + i - 1] = 1.0;
    }
    CHECK_STATUS(msd_eigenvalues(B, 4, 4, r4, i4), MSD_OK);
    /* increasing modulus, the positive imaginary part first */
    const double want_im[4] = {1.0, -1.0, 2.0, -2.0};
    for (int i = 0; i < 4; ++i) {
        CHECK_CLOSE(r4[i], 0.0, 1e-13, 1.0);
        CHECK_CLOSE(i4[i], want_im[i], 1e-13, 1.0);
    }
}

/* A plane rotation by phi has eigenvalues cos(phi) +- i sin(phi); a 3-D rotation about an
 * axis adds 1. */
static void rotations_have_eigenvalues_on_the_unit_circle(void)
{
    for (int t = 1; t < 12; ++t) {
        const double phi = 0.25 * t;
        const double A[4] = {cos(phi), -sin(phi), sin(phi), cos(phi)};
        double re[2], im[2];
        CHECK_STATUS(msd_eigenvalues(A, 2, 2, re, im), MSD_OK);
        CHECK_CLOSE(re[0], cos(phi), 1e-15, 1.0);
        CHECK_CLOSE(re[1], cos(phi), 1e-15, 1.0);
        CHECK_CLOSE(im[0], sin(phi), 1e-15, 1.0);
        CHECK_CLOSE(im[1], -sin(phi), 1e-15, 1.0);
        const double n[3] = {0.48, 0.6, 0.64};
        double R[3][3], r3[3], i3[3];
        rodrigues(n, phi, R);
        CHECK_STATUS(msd_eigenvalues(&R[0][0], 3, 3, r3, i3), MSD_OK);
        int real_one = 0, pair = 0;
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(r3[i] * r3[i] + i3[i] * i3[i], 1.0, 1e-14, 1.0);
            real_one += fabs(r3[i] - 1.0) < 1e-14 && i3[i] == 0.0;
            pair += fabs(r3[i] - cos(phi)) < 1e-14 && fabs(fabs(i3[i]) - fabs(sin(phi))) < 1e-14;
        }
        CHECK_MSG(real_one == 1 && pair == 2, "phi %g: %d real ones, %d of the pair", phi,
                  real_one, pair);
    }
}

/* Q diag(d) Q^T (Q a Householder reflection) has the spectrum d, to round-off of the norm. */
static void symmetric_matrices_have_their_chosen_spectrum(void)
{
    enum { N = 8 };
    const double d[N] = {-7.0, -2.5, -0.5, 0.25, 1.0, 3.0, 4.5, 9.0};
    const double u[N] = {1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 2.0, -0.75};
    double Q[N * N], A[N * N], re[N], im[N];
    householder(u, N, Q);
    for (int i = 0; i < N; ++i) {
        for (int j = 0; j < N; ++j) {
            double s = 0.0;
            for (int k = 0; k < N; ++k) {
                s += Q[i * N + k] * d[k] * Q[j * N + k];
            }
            A[i * N + j] = s;
        }
    }
    CHECK_STATUS(msd_eigenvalues(A, N, N, re, im), MSD_OK);
    /* increasing modulus */
    const double want[N] = {0.25, -0.5, 1.0, -2.5, 3.0, 4.5, -7.0, 9.0};
    for (int i = 0; i < N; ++i) {
        CHECK_CLOSE(re[i], want[i], 1e-13, 9.0);
        CHECK(fabs(im[i]) <= 1e-13 * 9.0);
    }
}

/* A 3 x 3 Jordan block of 2 (defective): the eigenvalue only to the cube root of round-off;
 * an upper triangular matrix: its diagonal. */
static void defective_and_triangular_matrices(void)
{
    const double J[9] = {2.0, 1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 2.0};
    double re[4], im[4];
    CHECK_STATUS(msd_eigenvalues(J, 3, 3, re, im), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_MSG(fabs(re[i] - 2.0) < 1e-4 && fabs(im[i]) < 1e-4, "%g%+gi", re[i], im[i]);
    }
    const double T[16] = {4.0, 1.0, -3.0, 2.0, 0.0, -1.0, 5.0, 7.0,
                          0.0, 0.0, 0.5, -2.0, 0.0, 0.0, 0.0, 3.0};
    CHECK_STATUS(msd_eigenvalues(T, 4, 4, re, im), MSD_OK);
    const double want[4] = {0.5, -1.0, 3.0, 4.0};
    for (int i = 0; i < 4; ++i) {
        CHECK_CLOSE(re[i], want[i], 1e-14, 4.0);
        CHECK(im[i] == 0.0);
    }
}

/* A triangular matrix's eigenvalues are its diagonal entries, exactly, however far below the
 * largest entry they are: balancing is a diagonal similarity, which leaves the diagonal as it is
 * (fuzz finding 3: balance() divided a_ii by its scale factor, a large power of two, and
 * multiplied it back, so beside 1e300 the 0.25 underflowed and came back 0). The second matrix
 * is the fuzzer's input (tests/fuzz/corpus_matrix/regress_eig_balance_diagonal), its entries as
 * the target's dump prints them (%.17g, so the same doubles). */
static void triangular_diagonal_far_below_the_largest_entry_is_exact(void)
{
    double re[5], im[5];
    for (int e = 0; e <= 1020; e += 60) {
        const double T[9] = {0.5, 0.1, 0.2, 0.0, 0.25, ldexp(1.0, e), 0.0, 0.0, -0.75};
        CHECK_STATUS(msd_eigenvalues(T, 3, 3, re, im), MSD_OK);
        const double want[3] = {0.25, 0.5, -0.75}; /* increasing modulus */
        for (int i = 0; i < 3; ++i) {
            CHECK_MSG(re[i] == want[i] && im[i] == 0.0, "a_12 = 2^%d: %.17g%+gi, want %g", e,
                      re[i], im[i], want[i]);
        }
    }
    const double T3[9] = {0.5, 0.1, 0.2, 0.0, 0.25, 1e300, 0.0, 0.0, -0.75};
    CHECK_STATUS(msd_eigenvalues(T3, 3, 3, re, im), MSD_OK);
    CHECK_MSG(re[0] == 0.25 && re[1] == 0.5 && re[2] == -0.75, "%g %g %g", re[0], re[1], re[2]);
    const double d[5] = {0.28494697489890886, -1.2488899061570153, 0.21622034027618842,
                         -0.68723582818341344, -1.2488899061570153};
    const double T5[25] = {d[0], 0.65679872573492726, -0.75022682746090319,
                           -0.64795013182872752, -0.21621118692234487,
                           0.0, d[1], 0.71561035759674718, 0.10633313461724914,
                           0.65811629351427148,
                           0.0, 0.0, d[2], 9.4699015793087668e+289, -0.35123216174751803,
                           0.0, 0.0, 0.0, d[3], 0.93690403258917376,
                           0.0, 0.0, 0.0, 0.0, d[4]};
    CHECK_STATUS(msd_eigenvalues(T5, 5, 5, re, im), MSD_OK);
    const double want5[5] = {d[2], d[0], d[3], d[1], d[4]}; /* increasing modulus */
    for (int i = 0; i < 5; ++i) {
        CHECK_MSG(re[i] == want5[i] && im[i] == 0.0, "%d: %.17g%+gi, want %.17g", i, re[i], im[i],
                  want5[i]);
    }
}

/* Fuzz finding 4: a 2 x 2 block [a b; c d] whose entries are far apart (a graded matrix, and
 * what balancing makes of one) had its discriminant p^2 + b c, p = (a - d) / 2, underflow to 0
 * with b c << p^2 no longer true: then d - b c / z with z = p returned c b / p, of the order
 * of c, not a root. The block diag([a b; c 0], 1) with a = 2^-1062, b = 2^-858, c = -2^-244
 * has the roots of x^2 - a x - b c = x^2 - 2^-1062 x + 2^-1102: a / 2 +- i sqrt(2^-1102 -
 * 2^-2126) = 2^-1063 +- i 2^-551 (to 2^-1025 relative), and 1; the sum of the eigenvalues is
 * the trace, 1 + 2^-1062, to the backward error of the QR (64 n^2 u |A|; it came out 1 + 2^-39).
 * The 5 x 5 is the fuzzer's input (tests/fuzz/corpus_matrix/regress_eig_subnormal_trace): first
 * row 2^-457 (all five), subdiagonal s = 2^565, a_22 = L = 10^12 2^565 = 1.2076679759428932e182;
 * characteristic polynomial (from the eigenvector recurrence, x_4 = 1) x^5 - (a + L) x^4 +
 * a (L - s) x^3 + a s (L - s) x^2 - a s^3 x - a s^4, whose roots by mpmath (polyroots and eig at
 * 800 digits, both) are L (1 - 2.2e-344) and the quartet +-1.0429624198832569e90 +-
 * 1.0429624198832569e90 i summing to a. The quartet is ill-conditioned (with the first row 0,
 * a change of 2^-457 beside |A| = 1.2e182, it is 0, 0, 0, 0): only L and the trace are checked
 * to round-off; the computed sum was off by 2.4e170 = 720 n^2 u L. */
static void graded_two_by_two_blocks_keep_their_trace(void)
{
    const double a = ldexp(1.0, -1062), b = ldexp(1.0, -858), c = -ldexp(1.0, -244);
    const double A[9] = {a, b, 0.0, c, 0.0, 0.0, 0.0, 0.0, 1.0};
    double re[5], im[5];
    CHECK_STATUS(msd_eigenvalues(A, 3, 3, re, im), MSD_OK);
    const double u = DBL_EPSILON / 2.0;
    CHECK_MSG(fabs(re[0] + re[1] + re[2] - 1.0) <= 64.0 * 9.0 * u, "sum - trace = %g",
              re[0] + re[1] + re[2] - 1.0);
    CHECK_MSG(re[2] == 1.0 && im[2] == 0.0, "%.17g%+gi", re[2], im[2]);
    for (int i = 0; i < 2; ++i) {
        CHECK_MSG(fabs(re[i] - ldexp(1.0, -1063)) <= ldexp(1.0, -1072), "%d: re %a", i, re[i]);
        CHECK_CLOSE(im[i], i == 0 ? ldexp(1.0, -551) : -ldexp(1.0, -551), 4.0 * u, 0.0);
    }
    const double f = ldexp(1.0, -457), s = ldexp(1.0, 565), L = 1e12 * s;
    const double B[25] = {f, f, f, f, f,
                          s, 0.0, 0.0, 0.0, 0.0,
                          0.0, s, L, 0.0, 0.0,
                          0.0, 0.0, s, 0.0, 0.0,
                          0.0, 0.0, 0.0, s, 0.0};
    CHECK(L == 1.2076679759428932e182);
    CHECK_STATUS(msd_eigenvalues(B, 5, 5, re, im), MSD_OK);
    CHECK_CLOSE(re[4], 1.2076679759428932e182, 4.0 * u, 0.0);
    CHECK(im[4] == 0.0);
    double sum = 0.0;
    for (int i = 0; i < 5; ++i) {
        sum += re[i];
        CHECK_MSG(i == 4 || hypot(re[i], im[i]) < 1e-6 * L, "%d: %g%+gi", i, re[i], im[i]);
    }
    CHECK_MSG(fabs(sum - (f + L)) <= 64.0 * 25.0 * u * L, "sum - trace = %g (bound %g)",
              sum - (f + L), 64.0 * 25.0 * u * L);
}

/* A = U diag(sigma) V^T with Householder U (6 x 6) and V (4 x 4): singular values sigma,
 * descending; the row stride may exceed the columns; a rank-2 matrix has two zeros. */
static void singular_values_are_those_the_matrix_was_built_with(void)
{
    const double sigma[4] = {7.5, 3.0, 0.4, 1e-3};
    const double u[6] = {1.0, 2.0, -1.0, 0.5, 0.0, 3.0}, v[4] = {2.0, -1.0, 1.0, 0.25};
    double U[36], V[16], A[6 * 5], s[4];
    householder(u, 6, U);
    householder(v, 4, V);
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 4; ++j) {
            double x = 0.0;
            for (int k = 0; k < 4; ++k) {
                x += U[i * 6 + k] * sigma[k] * V[j * 4 + k];
            }
            A[i * 5 + j] = x;
        }
        A[i * 5 + 4] = NAN; /* beyond the columns: never read */
    }
    CHECK_STATUS(msd_singular_values(A, 6, 4, 5, s), MSD_OK);
    for (int i = 0; i < 4; ++i) {
        CHECK_CLOSE(s[i], sigma[i], 1e-14, 7.5);
    }
    /* rank 2: the outer product sum of two orthogonal pairs, 3 x 4 */
    const double R[12] = {1.0, 1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_singular_values(R, 3, 4, 4, s), MSD_OK);
    CHECK_CLOSE(s[0], sqrt(2.0), 1e-15, 1.0);
    CHECK_CLOSE(s[1], sqrt(2.0), 1e-15, 1.0);
    CHECK(fabs(s[2]) <= 1e-15);
}

static void linear_algebra_refuses_bad_arguments(void)
{
    const double A[4] = {1.0, 2.0, 3.0, 4.0};
    double re[2], im[2], s[2];
    fill(re, sizeof(re));
    fill(im, sizeof(im));
    fill(s, sizeof(s));
    CHECK_STATUS(msd_eigenvalues(NULL, 2, 2, re, im), MSD_ERR_NULL);
    CHECK_STATUS(msd_eigenvalues(A, 2, 2, NULL, im), MSD_ERR_NULL);
    CHECK_STATUS(msd_eigenvalues(A, 0, 2, re, im), MSD_ERR_SIZE);
    CHECK_STATUS(msd_eigenvalues(A, 2, 1, re, im), MSD_ERR_SIZE);
    CHECK_STATUS(msd_eigenvalues(A, MSD_EIG_MAX + 1, MSD_EIG_MAX + 1, re, im), MSD_ERR_SIZE);
    const double B[4] = {1.0, NAN, 0.0, 1.0};
    CHECK_STATUS(msd_eigenvalues(B, 2, 2, re, im), MSD_ERR_NONFINITE);
    CHECK(untouched(re, sizeof(re)) && untouched(im, sizeof(im)));
    CHECK_STATUS(msd_singular_values(NULL, 2, 2, 2, s), MSD_ERR_NULL);
    CHECK_STATUS(msd_singular_values(A, 2, 2, 1, s), MSD_ERR_SIZE);
    CHECK_STATUS(msd_singular_values(A, 0, 2, 2, s), MSD_ERR_SIZE);
    CHECK_STATUS(msd_singular_values(B, 2, 2, 2, s), MSD_ERR_NONFINITE);
    CHECK(untouched(s, sizeof(s)));
}

int main(void)
{
    RUN(companion_matrices_have_the_roots_of_their_polynomials);
    RUN(rotations_have_eigenvalues_on_the_unit_circle);
    RUN(symmetric_matrices_have_their_chosen_spectrum);
    RUN(defective_and_triangular_matrices);
    RUN(triangular_diagonal_far_below_the_largest_entry_is_exact);
    RUN(graded_two_by_two_blocks_keep_their_trace);
    RUN(singular_values_are_those_the_matrix_was_built_with);
    RUN(linear_algebra_refuses_bad_arguments);
    return TU_RESULT();
}
