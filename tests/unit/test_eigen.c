/* test_eigen.c - the linear-algebra room (src/linalg.c): msd_eigenvalues on matrices whose
 * spectra are known in closed form (companion matrices of polynomials with chosen roots, plane
 * rotations, symmetric Q diag Q^T, a defective Jordan block, triangular), in the documented
 * order; msd_singular_values against U diag(sigma) V^T built here and against a rank-deficient
 * matrix; bad arguments. */
#include "msd_robotics.h"
#include "test_chains.h"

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
    RUN(singular_values_are_those_the_matrix_was_built_with);
    RUN(linear_algebra_refuses_bad_arguments);
    return TU_RESULT();
}
