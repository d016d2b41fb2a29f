/* test_second_order.c - the second-order form M y'' + (D + G) y' + (K + N) y = h about a steady
 * motion and the eigenvalue solver: known spectra, the textbook linearisation of a rigid
 * spinner (Euler's equations), independence of where O_0 is (translation separated, the note's
 * Eq. 16), the NEWEUL note's nutation-damper listing (seed 002, Fig. 3), its eigenvalues
 * against a fit (Prony) of the nonlinear simulation, and hostile input. The independent
 * Lagrangian (NEWEUL-method) comparison on random chains is test_second_order_oracle.c. */
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "nutation_damper_model.h"
#include "test_util.h"

#include <complex.h>

static msd_second_order so;

static void v3_cross_test(double out[3], const double a[3], const double b[3])
{
    const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2],
                 z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static int failing_callback(const msd_model *model, const msd_state *state,
                            const msd_rates *rates, const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    (void)model;
    (void)state;
    (void)rates;
    (void)loads;
    (void)user;
    return 1;
}

/* ---- eigenvalues ---- */

/* Index of the computed eigenvalue nearest to (r, i); its distance in *d. */
static int nearest(const double *re, const double *im, int n, double r, double i, double *d)
{
    int best = 0;
    *d = INFINITY;
    for (int k = 0; k < n; ++k) {
        const double e = hypot(re[k] - r, im[k] - i);
        if (e < *d) {
            *d = e;
            best = k;
        }
    }
    return best;
}

/* Dense inverse by Gauss-Jordan with partial pivoting (test side). */
static void invert(int n, double a[MSD_EIG_MAX][2 * MSD_EIG_MAX])
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r) {
            if (fabs(a[r][c]) > fabs(a[p][c])) {
                p = r;
            }
        }
        for (int j = 0; j < 2 * n; ++j) {
            const double t = a[c][j];
            a[c][j] = a[p][j];
            a[p][j] = t;
        }
        const double d = a[c][c];
        for (int j = 0; j < 2 * n; ++j) {
            a[c][j] /= d;
        }
        for (int r = 0; r < n; ++r) {
            if (r != c) {
                const double f = a[r][c];
                for (int j = 0; j < 2 * n; ++j) {
                    a[r][j] -= f * a[c][j];
                }
            }
        }
    }
}

/* A = T B T^-1 with B block diagonal holding the given eigenvalues (complex ones as 2 x 2
 * rotation-scaling blocks [a b; -b a]), T random with unit diagonal dominance. */
static void similar_matrix(tu_rng *r, int n, const double *lre, const double *lim, double *A)
{
    double B[MSD_EIG_MAX][MSD_EIG_MAX] = {{0.0}};
    for (int k = 0; k < n; ++k) {
        if (lim[k] != 0.0 && k + 1 < n) {
            B[k][k] = B[k + 1][k + 1] = lre[k];
            B[k][k + 1] = lim[k];
            B[k + 1][k] = -lim[k];
            ++k;
        } else {
            B[k][k] = lre[k];
        }
    }
    static double T[MSD_EIG_MAX][2 * MSD_EIG_MAX];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            T[i][j] = (i == j ? 2.0 : 0.0) + tu_uniform(r, -0.5, 0.5);
            T[i][n + j] = T[i][j];
        }
    }
    /* T[:, 0..n) keeps T, T[:, n..2n) becomes T^-1 by the Gauss-Jordan sweep on a copy */
    static double Ti[MSD_EIG_MAX][2 * MSD_EIG_MAX];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
            Ti[i][j] = j < n ? T[i][j] : (j - n == i ? 1.0 : 0.0);
        }
    }
    invert(n, Ti);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            double s = 0.0;
            for (int a = 0; a < n; ++a) {
                for (int b = 0; b < n; ++b) {
                    s += T[i][a] * B[a][b] * Ti[b][n + j];
                }
            }
            A[i * n + j] = s;
        }
    }
}

static void eigenvalues_of_matrices_with_known_spectra(void)
{
    tu_rng r = {2718};
    double A[MSD_EIG_MAX * MSD_EIG_MAX], re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    double worst = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 1 + trial % MSD_EIG_MAX;
        double lre[MSD_EIG_MAX], lim[MSD_EIG_MAX];
        for (int k = 0; k < n; ++k) {
            lre[k] = tu_uniform(&r, -3.0, 3.0);
            lim[k] = 0.0;
            if (k + 1 < n && tu_uniform(&r, 0.0, 1.0) < 0.5) {
                lim[k] = tu_uniform(&r, 0.1, 4.0);
                lre[k + 1] = lre[k];
                lim[k + 1] = -lim[k];
                ++k;
            }
        }
        similar_matrix(&r, n, lre, lim, A);
        CHECK_STATUS(msd_eigenvalues(A, n, n, re, im), MSD_OK);
        for (int k = 0; k < n; ++k) {
            double d;
            (void)nearest(re, im, n, lre[k], lim[k], &d);
            worst = fmax(worst, d / 4.0);
        }
        for (int k = 1; k < n; ++k) {
            CHECK(hypot(re[k - 1], im[k - 1]) <= hypot(re[k], im[k]) * (1.0 + 1e-15));
        }
        for (int k = 0; k + 1 < n; ++k) {
            if (im[k] > 0.0) {
                CHECK(im[k + 1] == -im[k] && re[k + 1] == re[k]);
                ++k;
            }
        }
    }
    printf("  40 matrices n = 1..%d, T diag(blocks) T^-1: eigenvalue error %.2e (relative)\n",
           MSD_EIG_MAX, worst);
    CHECK(worst < 1e-11);

    /* companion matrix of (x - 1)(x + 2)(x^2 + 2x + 5) = x^4 + 3x^3 + 5x^2 + x - 10 */
    const double C[16] = {-3.0, -5.0, -1.0, 10.0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    CHECK_STATUS(msd_eigenvalues(C, 4, 4, re, im), MSD_OK);
    const double cre[4] = {1.0, -2.0, -1.0, -1.0}, cim[4] = {0.0, 0.0, 2.0, -2.0};
    for (int k = 0; k < 4; ++k) {
        double d;
        (void)nearest(re, im, 4, cre[k], cim[k], &d);
        CHECK(d < 1e-13);
    }
    /* power sums of random non-symmetric matrices: sum lambda^p = trace(A^p), p = 1..3 */
    double worst_trace = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 2 + trial;
        static double P[MSD_EIG_MAX * MSD_EIG_MAX], Q[MSD_EIG_MAX * MSD_EIG_MAX];
        for (int i = 0; i < n * n; ++i) {
            A[i] = tu_uniform(&r, -1.0, 1.0) * (trial % 3 == 0 ? pow(10.0, (i % 7) - 3) : 1.0);
            P[i] = A[i];
        }
        CHECK_STATUS(msd_eigenvalues(A, n, n, re, im), MSD_OK);
        double norm = 0.0;
        for (int i = 0; i < n * n; ++i) {
            norm = fmax(norm, fabs(A[i]) * n);
        }
        for (int p = 1; p <= 3; ++p) {
            double tr = 0.0;
            for (int i = 0; i < n; ++i) {
                tr += P[i * n + i];
            }
            double complex s = 0.0;
            for (int k = 0; k < n; ++k) {
                s += cpow(re[k] + I * im[k], p);
            }
            const double e = cabs(s - tr) / pow(norm, p);
            worst_trace = fmax(worst_trace, e);
            CHECK_MSG(e < 1e-12, "n %d p %d: |sum lambda^p - trace A^p| = %.3g", n, p, e);
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) {
                    double t = 0.0;
                    for (int k = 0; k < n; ++k) {
                        t += P[i * n + k] * A[k * n + j];
                    }
                    Q[i * n + j] = t;
                }
            }
            memcpy(P, Q, sizeof(double) * (size_t)(n * n));
        }
    }
    printf("  20 random matrices n = 2..21 (some badly scaled): power sums %.2e\n", worst_trace);

    /* cyclic permutations (the roots of unity; standard shifts stall on them, the exceptional
     * ones must break the cycle), the zero matrix, a Jordan block (defective: n-th root) */
    double worst_cyc = 0.0;
    for (int n = 2; n <= 12; ++n) {
        memset(A, 0, sizeof(double) * (size_t)(n * n));
        for (int i = 0; i < n; ++i) {
            A[((i + 1) % n) * n + i] = 1.0;
        }
        CHECK_STATUS(msd_eigenvalues(A, n, n, re, im), MSD_OK);
        for (int k = 0; k < n; ++k) {
            double d;
            const double ang = 2.0 * 3.14159265358979323846 * k / n;
            (void)nearest(re, im, n, cos(ang), sin(ang), &d);
            worst_cyc = fmax(worst_cyc, d);
        }
    }
    printf("  cyclic permutations n = 2..12 (roots of unity): %.2e\n", worst_cyc);
    /* a real 2 x 2 block whose roots have opposite-sign mean and spread (found in review: the
     * small root came out of a cancellation): eigenvalue -1 of this integer matrix exactly */
    const double R5[25] = {-1, 0, 0, 1, 0, 1, -1, 0, -1, -1, 0, 0, -1, -1, 0,
                           0, -1, -1, -1, -1, 1, -1, -1, -1, 1};
    CHECK_STATUS(msd_eigenvalues(R5, 5, 5, re, im), MSD_OK);
    {
        double d;
        (void)nearest(re, im, 5, -1.0, 0.0, &d);
        CHECK_MSG(d < 1e-12, "eigenvalue -1 off by %.3g", d);
    }
    /* equal moduli: conjugate pairs stay adjacent, positive imaginary part first */
    const double B4[16] = {1, 1, 0, 0, -1, 1, 0, 0, 0, 0, -1, 1, 0, 0, -1, -1};
    CHECK_STATUS(msd_eigenvalues(B4, 4, 4, re, im), MSD_OK);
    CHECK(re[0] == re[1] && im[0] == -im[1] && im[0] > 0.0);
    CHECK(re[2] == re[3] && im[2] == -im[3] && im[2] > 0.0);
    CHECK(fabs(fabs(re[0]) - 1.0) < 1e-14 && fabs(im[0] - 1.0) < 1e-14 && re[0] != re[2]);
    /* a repeated pair diag(R, R), R = [1 -2; 2 1], and two quarter turns: pairs adjacent
     * (fuzz finding) */
    const double RR[16] = {1, -2, 0, 0, 2, 1, 0, 0, 0, 0, 1, -2, 0, 0, 2, 1};
    CHECK_STATUS(msd_eigenvalues(RR, 4, 4, re, im), MSD_OK);
    for (int k = 0; k < 4; k += 2) {
        CHECK(re[k] == re[k + 1] && im[k] == -im[k + 1] && im[k] > 0.0);
        CHECK(fabs(re[k] - 1.0) < 1e-7 && fabs(im[k] - 2.0) < 1e-7);
    }
    /* a nilpotent matrix (a Jordan block of size 3 at 0 hidden in zeros; found by a random
     * search): either eigenvalues near 0 (ill-conditioned: eps^(1/3)) or the specific status
     * with the outputs untouched */
    const double Z4[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -0.47901619896673253,
                           0.66974552839953905, 0.66996837034395629, 0, 0};
    for (int k = 0; k < 4; ++k) {
        re[k] = im[k] = 7.0;
    }
    const msd_status zs = msd_eigenvalues(Z4, 4, 4, re, im);
    CHECK(zs == MSD_OK || zs == MSD_ERR_CONVERGENCE);
    for (int k = 0; k < 4; ++k) {
        CHECK(zs == MSD_OK ? hypot(re[k], im[k]) < 1e-4 : (re[k] == 7.0 && im[k] == 7.0));
    }
    /* the companion matrix scaled by 1e300 and by 1e-300: eigenvalues scale exactly */
    for (int sc = 0; sc < 2; ++sc) {
        const double f = sc == 0 ? 1e300 : 1e-300;
        double Cs[16];
        for (int i = 0; i < 16; ++i) {
            Cs[i] = C[i] * f;
        }
        CHECK_STATUS(msd_eigenvalues(Cs, 4, 4, re, im), MSD_OK);
        for (int k = 0; k < 4; ++k) {
            double d;
            (void)nearest(re, im, 4, cre[k] * f, cim[k] * f, &d);
            CHECK_MSG(d < 1e-13 * f, "scale %g: eigenvalue %d off by %g", f, k, d / f);
        }
    }
    CHECK(worst_cyc < 1e-12);
    memset(A, 0, sizeof(double) * 25);
    CHECK_STATUS(msd_eigenvalues(A, 5, 5, re, im), MSD_OK);
    for (int k = 0; k < 5; ++k) {
        CHECK(re[k] == 0.0 && im[k] == 0.0);
    }
    for (int i = 0; i < 16; ++i) {
        A[i] = (i % 5 == 0) ? 2.0 : (i % 5 == 1 ? 1.0 : 0.0); /* 4 x 4 Jordan block at 2 */
    }
    CHECK_STATUS(msd_eigenvalues(A, 4, 4, re, im), MSD_OK);
    for (int k = 0; k < 4; ++k) {
        CHECK(hypot(re[k] - 2.0, im[k]) < 1e-3); /* eps^(1/4) */
    }
}

static void eigenvalues_reject_bad_input(void)
{
    double A[4] = {1.0, 2.0, 3.0, 4.0}, re[2] = {7.0, 7.0}, im[2] = {7.0, 7.0};
    CHECK_STATUS(msd_eigenvalues(NULL, 2, 2, re, im), MSD_ERR_NULL);
    CHECK_STATUS(msd_eigenvalues(A, 2, 2, NULL, im), MSD_ERR_NULL);
    CHECK_STATUS(msd_eigenvalues(A, 2, 2, re, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_eigenvalues(A, 0, 2, re, im), MSD_ERR_SIZE);
    CHECK_STATUS(msd_eigenvalues(A, MSD_EIG_MAX + 1, MSD_EIG_MAX + 1, re, im), MSD_ERR_SIZE);
    CHECK_STATUS(msd_eigenvalues(A, 2, 1, re, im), MSD_ERR_SIZE);
    A[3] = NAN;
    CHECK_STATUS(msd_eigenvalues(A, 2, 2, re, im), MSD_ERR_NONFINITE);
    A[3] = INFINITY;
    CHECK_STATUS(msd_eigenvalues(A, 2, 2, re, im), MSD_ERR_NONFINITE);
    CHECK(re[0] == 7.0 && re[1] == 7.0 && im[0] == 7.0 && im[1] == 7.0);
    CHECK_STATUS(msd_second_order_eigenvalues(NULL, re, im), MSD_ERR_NULL);
    msd_second_order bad;
    memset(&bad, 0, sizeof(bad));
    CHECK_STATUS(msd_second_order_eigenvalues(&bad, re, im), MSD_ERR_SIZE);
    bad.f = 1;
    CHECK_STATUS(msd_second_order_eigenvalues(&bad, re, im), MSD_ERR_SINGULAR);
    bad.M[0][0] = NAN;
    CHECK_STATUS(msd_second_order_eigenvalues(&bad, re, im), MSD_ERR_SINGULAR);
    bad.f = MSD_SO_MAX + 1;
    CHECK_STATUS(msd_second_order_eigenvalues(&bad, re, im), MSD_ERR_SIZE);
    CHECK(re[0] == 7.0 && im[0] == 7.0);
}

/* ---- a rigid spinner: Euler's equations linearised about a steady spin ---- */

static msd_status spinner(const double I3[3], const double com[3], double Om, int axis,
                          msd_model *m, msd_state *s)
{
    msd_body b;
    memset(&b, 0, sizeof(b));
    b.mass = 50.0;
    for (int i = 0; i < 3; ++i) {
        b.inertia[i][i] = I3[i];
        b.com[i] = com[i];
    }
    msd_status st = msd_model_build(m, &b, NULL, 0);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[axis] = Om;
    /* the centre of mass at rest: v_0 = -w x c */
    v3_cross_test(v.v_base, com, v.w_base);
    const double r0[3] = {1.0, -2.0, 3.0}, q0[4] = {0.5, 0.5, -0.5, 0.5};
    return msd_state_set(m, r0, q0, NULL, &v, 0.0, s);
}

static void rigid_spinner_has_euler_linearisation(void)
{
    const double I3[3] = {80.0, 100.0, 150.0}, zero[3] = {0.0, 0.0, 0.0};
    const double Om = 2.0;
    msd_model m;
    msd_state s;
    CHECK_STATUS(spinner(I3, zero, Om, 2, &m, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    CHECK(so.f == 3 && so.nu == 6);
    /* Ix phi_x'' - Om (Ix + Iy - Iz) phi_y' + (Iz - Iy) Om^2 phi_x = 0 and the y twin */
    const double Gxy = -Om * (I3[0] + I3[1] - I3[2]);
    const double Kx = (I3[2] - I3[1]) * Om * Om, Ky = (I3[2] - I3[0]) * Om * Om;
    const double Mx[3][3] = {{I3[0], 0, 0}, {0, I3[1], 0}, {0, 0, I3[2]}};
    const double Gx[3][3] = {{0, Gxy, 0}, {-Gxy, 0, 0}, {0, 0, 0}};
    const double Kk[3][3] = {{Kx, 0, 0}, {0, Ky, 0}, {0, 0, 0}};
    double e = 0.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            e = fmax(e, fabs(so.M[i][j] - Mx[i][j]) / 150.0);
            e = fmax(e, fabs(so.G[i][j] - Gx[i][j]) / fabs(Gxy));
            e = fmax(e, fabs(so.K[i][j] - Kk[i][j]) / Ky);
            e = fmax(e, fabs(so.D[i][j]) / fabs(Gxy));
            e = fmax(e, fabs(so.N[i][j]) / Ky);
        }
        e = fmax(e, fabs(so.h0[i]) / Ky);
    }
    printf("  major-axis spinner vs Euler's equations: %.2e relative\n", e);
    CHECK(e < 1e-10);
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX], d;
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    const double wn = Om * sqrt((I3[2] - I3[0]) * (I3[2] - I3[1]) / (I3[0] * I3[1]));
    (void)nearest(re, im, 6, 0.0, wn, &d);
    CHECK_MSG(d < 1e-9 * wn, "nutation eigenvalue off by %.3g", d);
    (void)nearest(re, im, 6, 0.0, Om, &d);
    CHECK_MSG(d < 1e-9 * Om, "spin-tilt eigenvalue off by %.3g", d);
    CHECK(hypot(re[0], im[0]) < 1e-7 && hypot(re[1], im[1]) < 1e-7);

    /* spin about the intermediate axis: divergence at Om sqrt((Iy - Iz)(Iz - Ix) / (Ix Iy)) */
    const double Imid[3] = {80.0, 150.0, 100.0};
    CHECK_STATUS(spinner(Imid, zero, Om, 2, &m, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    const double grow = Om * sqrt((Imid[1] - Imid[2]) * (Imid[2] - Imid[0]) / (Imid[0] * Imid[1]));
    (void)nearest(re, im, 6, grow, 0.0, &d);
    CHECK_MSG(d < 1e-9 * grow, "divergence rate off by %.3g", d);

    /* the centre of mass away from O_0 changes nothing: translation is separated (Eq. 16) */
    const double com[3] = {0.3, -0.2, 0.5};
    msd_second_order at_cm = so;
    CHECK_STATUS(spinner(I3, zero, Om, 2, &m, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &at_cm), MSD_OK);
    CHECK_STATUS(spinner(I3, com, Om, 2, &m, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    e = 0.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            e = fmax(e, fabs(so.M[i][j] - at_cm.M[i][j]) / 150.0);
            e = fmax(e, fabs(so.G[i][j] - at_cm.G[i][j]) / fabs(Gxy));
            e = fmax(e, fabs(so.K[i][j] - at_cm.K[i][j]) / Ky);
        }
    }
    printf("  centre of mass 0.62 m from O_0: differs from at O_0 by %.2e relative\n", e);
    CHECK(e < 1e-9);

    /* off a principal axis the spin is no steady motion: h0 = -Om x I Om (Euler torque) */
    msd_body b;
    memset(&b, 0, sizeof(b));
    b.mass = 50.0;
    b.inertia[0][0] = 80.0;
    b.inertia[1][1] = 100.0;
    b.inertia[2][2] = 150.0;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[0] = 0.3;
    v.w_base[2] = 2.0;
    const double q0[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(&m, zero, q0, NULL, &v, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    const double Iw[3] = {80.0 * 0.3, 0.0, 150.0 * 2.0};
    double h0[3];
    v3_cross_test(h0, v.w_base, Iw);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(so.h0[i], -h0[i], 1e-9, 1.0);
    }
}

/* ---- the NEWEUL note's spin-stabilised satellite with a nutation damper ---- */

/* The note's Fig. 3 entries with the particles' mass M3 = 0, in msd's coordinates
 * y = [PHI, TET, (spin angle), DEL]: row/column 1, 2, 4 of the note are 0, 1, 3 here. */
static void note_listing(const nutation_satellite *p, double M[4][4], double D[4][4],
                         double G[4][4], double K[4][4])
{
    memset(M, 0, sizeof(double) * 16);
    memset(D, 0, sizeof(double) * 16);
    memset(G, 0, sizeof(double) * 16);
    memset(K, 0, sizeof(double) * 16);
    const double OM = p->OM, IX1 = p->IX1, IY1 = p->IY1, IZ1 = p->IZ1, IX2 = p->IX2;
    M[0][0] = IX1 + IX2;
    M[0][3] = M[3][0] = IX2;
    M[1][1] = IY1 + IX2;
    M[3][3] = IX2;
    D[3][3] = p->D1;
    G[0][1] = -OM * IX1 - OM * IY1 + IZ1 * OM - 2.0 * OM * IX2;
    G[1][0] = OM * IY1 + OM * IX1 - IZ1 * OM + 2.0 * OM * IX2;
    G[1][3] = 2.0 * OM * IX2;
    G[3][1] = -2.0 * OM * IX2;
    K[0][0] = -OM * OM * IY1 + IZ1 * OM * OM - OM * OM * IX2;
    K[0][3] = K[3][0] = -OM * OM * IX2;
    K[1][1] = -OM * OM * IX1 + IZ1 * OM * OM - OM * OM * IX2;
    K[3][3] = -OM * OM * IX2 + p->C1;
    /* the spin angle (not a coordinate of the note: its spin is prescribed) */
    M[2][2] = IZ1;
}

static void nutation_damper_matches_the_note_listing(void)
{
    const nutation_satellite *p = &nutation_default;
    msd_model m;
    msd_state s;
    CHECK_STATUS(nutation_build(p, &m), MSD_OK);
    CHECK_STATUS(nutation_state(p, &m, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    CHECK(so.f == 4);
    double M[4][4], D[4][4], G[4][4], K[4][4];
    note_listing(p, M, D, G, K);
    double em = 0.0, ed = 0.0, eg = 0.0, ek = 0.0, en = 0.0, eh = 0.0;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            em = fmax(em, fabs(so.M[i][j] - M[i][j]) / M[2][2]);
            ed = fmax(ed, fabs(so.D[i][j] - D[i][j]) / p->D1);
            eg = fmax(eg, fabs(so.G[i][j] - G[i][j]) / fabs(G[0][1]));
            ek = fmax(ek, fabs(so.K[i][j] - K[i][j]) / K[1][1]);
            en = fmax(en, fabs(so.N[i][j]) / K[1][1]);
        }
        eh = fmax(eh, fabs(so.h0[i]) / K[1][1]);
    }
    printf("  vs the note's Fig. 3 (M3 = 0): M %.1e D %.1e G %.1e K %.1e; N %.1e h0 %.1e\n", em,
           ed, eg, ek, en, eh);
    CHECK(em < 1e-8 && ed < 1e-8 && eg < 1e-8 && ek < 1e-8 && en < 1e-8 && eh < 1e-12);
    /* inputs: the hinge torque drives DEL only (it is internal), the base moment phi */
    for (int i = 0; i < 4; ++i) {
        CHECK_CLOSE(so.H[i][0], i == 3 ? 1.0 : 0.0, 1e-9, 1.0);
        for (int a = 0; a < 3; ++a) {
            CHECK_CLOSE(so.H[i][1 + a], 0.0, 1e-9, 1.0);       /* force at O_0 = C1 */
            CHECK_CLOSE(so.H[i][4 + a], i == a ? 1.0 : 0.0, 1e-9, 1.0);
        }
    }
}

/* Least squares by modified Gram-Schmidt: rows x cols (cols <= 8), test side. */
static void least_squares(double (*A)[8], double *b, int rows, int cols, double *x)
{
    double R[8][8] = {{0.0}}, qb[8] = {0.0};
    for (int j = 0; j < cols; ++j) {
        for (int k = 0; k < j; ++k) {
            double s = 0.0;
            for (int i = 0; i < rows; ++i) {
                s += A[i][k] * A[i][j];
            }
            R[k][j] = s;
            for (int i = 0; i < rows; ++i) {
                A[i][j] -= s * A[i][k];
            }
        }
        double s = 0.0;
        for (int i = 0; i < rows; ++i) {
            s += A[i][j] * A[i][j];
        }
        R[j][j] = sqrt(s);
        for (int i = 0; i < rows; ++i) {
            A[i][j] /= R[j][j];
        }
        double t = 0.0;
        for (int i = 0; i < rows; ++i) {
            t += A[i][j] * b[i];
        }
        qb[j] = t;
        for (int i = 0; i < rows; ++i) {
            b[i] -= t * A[i][j];
        }
    }
    for (int j = cols - 1; j >= 0; --j) {
        double s = qb[j];
        for (int k = j + 1; k < cols; ++k) {
            s -= R[j][k] * x[k];
        }
        x[j] = s / R[j][j];
    }
}

#define PRONY_SAMPLES 1200
static double wx[PRONY_SAMPLES], prony_A[PRONY_SAMPLES][8], prony_b[PRONY_SAMPLES];

/* Roots of z^4 - a0 z^3 - a1 z^2 - a2 z - a3 by Durand-Kerner (Weierstrass) iteration, then
 * Newton polishing: the test's own root finder, so the fit does not use msd_eigenvalues. */
static void quartic_roots(const double *a, double *zr, double *zi)
{
    double complex z[4];
    for (int k = 0; k < 4; ++k) {
        z[k] = cpow(0.4 + 0.9 * I, k);
    }
    for (int it = 0; it < 500; ++it) {
        for (int k = 0; k < 4; ++k) {
            const double complex x = z[k];
            double complex p = (((x - a[0]) * x - a[1]) * x - a[2]) * x - a[3], q = 1.0;
            for (int j = 0; j < 4; ++j) {
                if (j != k) {
                    q *= x - z[j];
                }
            }
            z[k] = x - p / q;
        }
    }
    for (int k = 0; k < 4; ++k) {
        for (int it = 0; it < 3; ++it) {
            const double complex x = z[k];
            const double complex p = (((x - a[0]) * x - a[1]) * x - a[2]) * x - a[3];
            const double complex dp = ((4.0 * x - 3.0 * a[0]) * x - 2.0 * a[1]) * x - a[2];
            if (cabs(dp) > 0.0) {
                z[k] = x - p / dp;
            }
        }
        zr[k] = creal(z[k]);
        zi[k] = cimag(z[k]);
    }
}

/* Simulate from a transverse rate dwx (RK4, sample / 5), sample w_x 1200 times and fit
 * four exponentials (Prony): w_x[i] = sum_j a_j w_x[i - j], j = 1..4, the roots z of
 * z^4 - a_1 z^3 - ... - a_4 are exp(s sample). sfit[k] = (Re, Im) of the root nearest the
 * linearisation's mode modes[k]. */
static void prony_fit(const nutation_satellite *p, const msd_model *m, double dwx,
                      double sample, const double *re, const double *im, const int *modes,
                      double sfit[2][2])
{
    const double dt = sample / 5.0;
    msd_state s;
    CHECK_STATUS(nutation_state(p, m, dwx, &s), MSD_OK);
    msd_work w;
    msd_rates v;
    for (int i = 0; i < PRONY_SAMPLES; ++i) {
        CHECK_STATUS(msd_rates_get(m, &s, &w, &v), MSD_OK);
        wx[i] = v.w_base[0];
        for (int j = 0; j < 5; ++j) {
            CHECK_STATUS(msd_step(m, &s, NULL, dt, NULL, &w, NULL), MSD_OK);
        }
    }
    const int order = 4, rows = PRONY_SAMPLES - order;
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < order; ++j) {
            prony_A[i][j] = wx[i + order - 1 - j];
        }
        prony_b[i] = wx[i + order];
    }
    double a[8];
    least_squares(prony_A, prony_b, rows, order, a);
    double zr[4], zi[4];
    quartic_roots(a, zr, zi);
    for (int k = 0; k < 2; ++k) {
        const double complex zpred = cexp((re[modes[k]] + I * im[modes[k]]) * sample);
        double d;
        const int j = nearest(zr, zi, 4, creal(zpred), cimag(zpred), &d);
        const double complex sf = clog(zr[j] + I * zi[j]) / sample;
        sfit[k][0] = creal(sf);
        sfit[k][1] = cimag(sf);
    }
}

static void nutation_damper_eigenvalues_match_the_nonlinear_response(void)
{
    const nutation_satellite *p = &nutation_default;
    msd_model m;
    msd_state s;
    CHECK_STATUS(nutation_build(p, &m), MSD_OK);
    CHECK_STATUS(nutation_state(p, &m, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    /* the two damped modes (nutation and pendulum), positive frequency */
    int modes[2], nm = 0;
    for (int k = 0; k < 8 && nm < 2; ++k) {
        if (im[k] > 0.0 && re[k] < -1e-6) {
            modes[nm++] = k;
        }
    }
    CHECK(nm == 2);
    if (nm != 2) {
        return;
    }
    /* nonlinear response to a small transverse rate: w_x(t) in the base frame holds the
     * two damped modes only (the spin-tilt mode is a pure spin about another axis); the fit
     * differs from the linearisation by the nonlinearity, so by the amplitude squared */
    const double amplitude[2] = {2e-4, 2e-5}, tol_f[2] = {1e-6, 1e-8}, tol_d[2] = {1e-5, 1e-7};
    for (int run = 0; run < 2; ++run) {
        double sfit[2][2];
        prony_fit(p, &m, amplitude[run], 0.05, re, im, modes, sfit);
        for (int k = 0; k < 2; ++k) {
            const double sr = re[modes[k]], si = im[modes[k]];
            const double ef = fabs(sfit[k][1] - si) / si, ed = fabs(sfit[k][0] - sr) / fabs(sr);
            printf("  dw_x %.0e rad/s, mode %d: linearisation %.10f %+.10f i, nonlinear fit "
                   "%.10f %+.10f i (frequency %.1e, decay rate %.1e relative)\n",
                   amplitude[run], k, sr, si, sfit[k][0], sfit[k][1], ef, ed);
            CHECK(ef < tol_f[run] && ed < tol_d[run]);
        }
    }
}

/* The same damper on a minor-axis spinner (IZ1 = 60 kg m^2): the energy sink destabilises the
 * nutation; the linearisation's growth rate is what the nonlinear response shows. */
static void nutation_damper_destabilises_a_minor_axis_spinner(void)
{
    nutation_satellite p = nutation_default;
    msd_model m;
    msd_state s;
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    /* the major-axis spinner: no mode grows (the spin-tilt pair is at +-i OM, Re = round-off) */
    CHECK_STATUS(nutation_build(&p, &m), MSD_OK);
    CHECK_STATUS(nutation_state(&p, &m, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    double grow_major = -INFINITY;
    for (int k = 0; k < 2 * so.f; ++k) {
        grow_major = fmax(grow_major, re[k]);
    }
    CHECK_MSG(grow_major < 1e-9, "major axis: largest real part %.3g", grow_major);
    p.IZ1 = 60.0;
    CHECK_STATUS(nutation_build(&p, &m), MSD_OK);
    CHECK_STATUS(nutation_state(&p, &m, 0.0, &s), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    /* the two oscillatory modes other than the spin-tilt pair at i OM */
    int modes[2], nm = 0, growing = -1;
    for (int k = 0; k < 2 * so.f && nm < 2; ++k) {
        if (im[k] > 0.0 && fabs(im[k] - p.OM) > 1e-6) {
            if (re[k] > 0.0) {
                growing = nm;
            }
            modes[nm++] = k;
        }
    }
    CHECK(nm == 2 && growing >= 0);
    if (nm != 2 || growing < 0) {
        return;
    }
    const double sr = re[modes[growing]], si = im[modes[growing]];
    CHECK_MSG(sr > 1e-5, "minor axis: growth rate %.3g", sr);
    double sfit[2][2];
    prony_fit(&p, &m, 2e-5, 0.5, re, im, modes, sfit);
    const double eg = fabs(sfit[growing][0] - sr) / sr, ef = fabs(sfit[growing][1] - si) / si;
    printf("  minor-axis spinner: growing mode %.4e %+.6f i, nonlinear fit %.4e %+.6f i (growth "
           "%.1e, frequency %.1e relative); major axis: largest real part %.1e\n",
           sr, si, sfit[growing][0], sfit[growing][1], eg, ef, grow_major);
    CHECK(eg < 2e-4 && ef < 1e-6);
}

/* ---- in orbit: gravity gradient, and either rate method ---- */

/* A body in a 7000 km circular orbit held in the local-vertical frame (x radial, y along track,
 * z orbit normal, turning at the orbit rate n about z) under point-mass gravity with its
 * gravity-gradient couple: the classical linearisation (Hughes, ch. 9) is
 *     K = diag(n^2 (Iz - Iy), 4 n^2 (Iz - Ix), 3 n^2 (Iy - Ix)),  G_xy = -n (Ix + Iy - Iz),
 * the rotating-frame terms plus 3 n^2 (I_zz-ish differences) from the torque 3 n^2 r x I r. */
static void gravity_gradient_in_the_local_vertical_frame(void)
{
    const double Ix = 300.0, Iy = 500.0, Iz = 400.0, R = 7000e3;
    msd_body b;
    memset(&b, 0, sizeof(b));
    b.mass = 500.0;
    b.inertia[0][0] = Ix;
    b.inertia[1][1] = Iy;
    b.inertia[2][2] = Iz;
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    const double n = sqrt(MSD_EARTH_MU / (R * R * R));
    const double Kx[3] = {n * n * (Iz - Iy), 4.0 * n * n * (Iz - Ix), 3.0 * n * n * (Iy - Ix)};
    for (int form = 0; form < 2; ++form) {
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, form == 0 ? MSD_FORM_PAPER : MSD_FORM_ORBIT), MSD_OK);
        msd_rates v;
        memset(&v, 0, sizeof(v));
        v.w_base[2] = n;
        v.v_base[1] = n * R;
        const double r0[3] = {R, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, &v, 0.0, &s), MSD_OK);
        msd_loads l;
        CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
        l.callback = msd_gravity_load_callback;
        l.user = &g;
        for (int tangent = 0; tangent < 2; ++tangent) {
        l.tangent = tangent ? msd_gravity_load_tangent : NULL;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &so), MSD_OK);
        const double scale = fmax(Kx[1], n * (Ix + Iy - Iz));
        double e = 0.0;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                e = fmax(e, fabs(so.K[i][j] - (i == j ? Kx[i] : 0.0)) / scale);
                e = fmax(e, fabs(so.N[i][j]) / scale);
                e = fmax(e, fabs(so.D[i][j]) / scale);
            }
            e = fmax(e, fabs(so.h0[i]) / scale);
        }
        e = fmax(e, fabs(so.G[0][1] + n * (Ix + Iy - Iz)) / scale);
        printf("  %s form, local-vertical frame, gravity gradient%s: K, G vs the classical "
               "form %.1e (of max |K|, n |G|)\n",
               form == 0 ? "PAPER" : "ORBIT", tangent ? " (its tangent)" : "", e);
        CHECK(e < (tangent ? 1e-10 : 1e-8));
        }
    }
}

/* Twelve links (MSD_RATES_AUTO takes the articulated path there) on springs, with a load that
 * depends on the position (gravity): the two rate methods give the same form (the articulated
 * path once left the position of O_0 used by the perturbed states uninitialised: valgrind in
 * .ci/run reports such a read). */
static void second_order_form_is_the_same_with_either_rate_method(void)
{
    tu_rng r = {1212};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 12, TU_AXES_RANDOM, 0.0, &m, &s));
    for (int k = 0; k < m.n; ++k) {
        m.link[k].spring_k = tu_uniform(&r, 10.0, 100.0);
        m.link[k].spring_theta0 = s.theta[k] + tu_uniform(&r, -0.1, 0.1);
    }
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    s.r_inertial[0] = 7e6; /* at rest 7000 km from the centre: not steady, h0 != 0 */
    msd_loads l;
    CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
    l.callback = msd_gravity_load_callback;
    l.user = &g;
    static msd_second_order a, c;
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, &l, &c), MSD_OK);
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &s, &l, &a), MSD_OK);
    double e = 0.0, km = 0.0;
    for (int i = 0; i < a.f; ++i) {
        for (int j = 0; j < a.f; ++j) {
            km = fmax(km, fabs(c.K[i][j]));
        }
    }
    for (int i = 0; i < a.f; ++i) {
        for (int j = 0; j < a.f; ++j) {
            e = fmax(e, fabs(a.K[i][j] - c.K[i][j]) / km);
            e = fmax(e, fabs(a.M[i][j] - c.M[i][j]) / fabs(c.M[0][0]));
        }
        e = fmax(e, fabs(a.h0[i] - c.h0[i]) / km);
    }
    printf("  12 links under gravity: articulated vs Cholesky rate path %.1e\n", e);
    CHECK(e < 1e-9);
}

/* The internal motion does not depend on a uniform velocity of the whole system (Galilei: the
 * loads, gravity included, depend on the positions only), so the form at a state in a 7000 km
 * circular orbit must equal the form at the same positions, attitude and angular rates with
 * the total linear momentum taken out. A chain without springs: K, N and h0 are the gravity
 * gradient's and the orbit-rate terms (about 1e-4), so round-off that scales with the orbital
 * momentum (P_0 about 1e6 N s in the PAPER form) would show in them. (Reviewer's test.) */
static void second_order_form_is_galilean_invariant_in_orbit(void)
{
    tu_rng r = {2412};
    const double R = 7000e3, n = sqrt(MSD_EARTH_MU / (R * R * R));
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    double worst = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        const int nl = 1 + trial;
        tu_random_model(&r, nl, TU_AXES_RANDOM, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, nl), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, trial % 2 ? MSD_FORM_ORBIT : MSD_FORM_PAPER), MSD_OK);
        double q[4], theta[MSD_MAX_LINKS], Rq[3][3];
        tu_random_quat(&r, q);
        tu_quat_matrix(q, Rq);
        for (int k = 0; k < nl; ++k) {
            theta[k] = tu_uniform(&r, -3.0, 3.0);
        }
        msd_rates v;
        memset(&v, 0, sizeof(v));
        for (int i = 0; i < 3; ++i) { /* the orbit rate about inertial z, along-track speed */
            v.w_base[i] = Rq[2][i] * n;
            v.v_base[i] = Rq[1][i] * n * R;
        }
        const double r0[3] = {R, 0.0, 0.0};
        msd_state orbit, rest, paper;
        CHECK_STATUS(msd_state_set(&m, r0, q, theta, &v, 0.0, &orbit), MSD_OK);
        paper = orbit;
        CHECK_STATUS(msd_state_convert(&m, &paper, MSD_FORM_PAPER), MSD_OK);
        for (int i = 0; i < 3; ++i) { /* P_0 = 0: the centre of mass at rest */
            v.v_base[i] -= paper.P0[i] / msd_model_mass(&m);
        }
        CHECK_STATUS(msd_state_set(&m, r0, q, theta, &v, 0.0, &rest), MSD_OK);
        msd_loads l;
        CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
        l.callback = msd_gravity_load_callback;
        l.user = &g;
        static msd_second_order a, b;
        CHECK_STATUS(msd_second_order_form(&m, &orbit, &l, &a), MSD_OK);
        CHECK_STATUS(msd_second_order_form(&m, &rest, &l, &b), MSD_OK);
        double scale = 0.0, e = 0.0;
        for (int i = 0; i < b.f; ++i) {
            for (int j = 0; j < b.f; ++j) {
                scale = fmax(scale, fmax(fabs(b.K[i][j]), fabs(b.N[i][j])));
            }
        }
        for (int i = 0; i < b.f; ++i) {
            for (int j = 0; j < b.f; ++j) {
                e = fmax(e, fabs(a.K[i][j] - b.K[i][j]) / scale);
                e = fmax(e, fabs(a.N[i][j] - b.N[i][j]) / scale);
            }
            e = fmax(e, fabs(a.h0[i] - b.h0[i]) / scale);
        }
        double dw = 0.0;
        for (int i = 0; i < 3; ++i) {
            dw = fmax(dw, fabs(a.omega[i] - b.omega[i]));
        }
        printf("  %d links in orbit (%s): K, N, h0 at orbital speed vs at rest %.2e of max |K|, "
               "|N| (%.2e); the states' Omega %.1e of n apart\n",
               nl, trial % 2 ? "ORBIT" : "PAPER", e, scale, dw / n);
        worst = fmax(worst, e);
    }
    /* what is left is the states' own: a PAPER state's P_0 of 1e6 N s holds w_0 to about
     * 1e-11 rad/s, 1e-8 of the orbit rate (printed); before the form was taken about the
     * reference without that momentum, 1.3e-4 to 1.4e-3 */
    CHECK(worst < 1e-7);
}

/* The joint controller as the only callback: its part is B_u (tau_theta dtheta + tau_thetadot
 * dthetadot) from the partials of its torque law; the same controller behind a chained
 * callback that adds nothing takes the general path (its loads differenced at perturbed
 * states); the two agree, in either form, and the gains show: D and K move when they do. */
static int adds_nothing(const msd_model *model, const msd_state *state, const msd_rates *rates,
                        const double *Ja, msd_loads *loads, void *user)
{
    (void)model, (void)state, (void)rates, (void)Ja, (void)loads, (void)user;
    return 0;
}

static double form_apart(const msd_second_order *a, const msd_second_order *b)
{
    double e = 0.0, sc = 0.0;
    for (int i = 0; i < b->f; ++i) {
        for (int j = 0; j < b->f; ++j) {
            const double x[5] = {b->D[i][j], b->G[i][j], b->K[i][j], b->N[i][j], b->M[i][j]};
            const double y[5] = {a->D[i][j], a->G[i][j], a->K[i][j], a->N[i][j], a->M[i][j]};
            for (int k = 0; k < 5; ++k) {
                e = fmax(e, fabs(x[k] - y[k]));
                sc = fmax(sc, fabs(x[k]));
            }
        }
        for (int j = 0; j < b->nu; ++j) {
            e = fmax(e, fabs(a->H[i][j] - b->H[i][j]));
        }
    }
    return e / sc;
}

static void second_order_form_under_the_joint_controller(void)
{
    tu_rng r = {2512};
    double worst = 0.0, moved = 1.0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 1 + trial;
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, trial % 2 ? MSD_FORM_ORBIT : MSD_FORM_PAPER), MSD_OK);
        double q[4], theta[MSD_MAX_LINKS];
        tu_random_quat(&r, q);
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -2.0, 2.0);
        }
        msd_rates v;
        memset(&v, 0, sizeof(v));
        for (int i = 0; i < 3; ++i) {
            v.w_base[i] = tu_uniform(&r, -0.3, 0.3);
        }
        const double r0[3] = {1.0, 2.0, -3.0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q, theta, &v, 0.0, &s), MSD_OK);
        static msd_control c;
        CHECK_STATUS(msd_control_init(&c, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&c, MSD_CONTROL_ALL, 0.6, 0.7), MSD_OK);
        CHECK_STATUS(msd_control_set_points(&c, theta, 0.0, MSD_CONTROL_STEP), MSD_OK);
        msd_loads l;
        CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
        l.callback = msd_control_load_callback;
        l.user = &c;
        static msd_second_order fast, general, stiffer;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &fast), MSD_OK);
        CHECK_STATUS(msd_control_set_chain(&c, adds_nothing, NULL), MSD_OK);
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &general), MSD_OK);
        worst = fmax(worst, form_apart(&fast, &general));
        CHECK_STATUS(msd_control_set_chain(&c, NULL, NULL), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&c, MSD_CONTROL_ALL, 1.2, 0.7), MSD_OK);
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &stiffer), MSD_OK);
        moved = fmin(moved, form_apart(&stiffer, &fast));
    }
    printf("  joint controller alone against its general path: %.2e; doubled wn moves the form "
           "by at least %.2e\n",
           worst, moved);
    CHECK_MSG(worst < 1e-8, "%.3e", worst);
    CHECK(moved > 1e-2);
}

/* A callback's own derivatives (loads->tangent) against its part differenced: a load linear
 * in every entry of the state the tangent sees (the base momenta and position, the attitude,
 * the joint momenta and angles) and in the joint torque input, so every term of the true
 * state's tangent along z shows, at a state moving at 7.5 km/s (P_I large: the true state's
 * base momentum turns with phi), in either form; and gravity with msd_gravity_load_tangent
 * against the classical form in the local-vertical frame (gravity_gradient_..., above). */
static const double lin_coef[6] = {0.3, 0.2, 0.7, 0.05, 0.9, 4.0};

static int linear_load_calls;

static int linear_load(const msd_model *model, const msd_state *state, const msd_rates *rates,
                       const double *Ja, msd_loads *loads, void *user)
{
    (void)rates, (void)Ja, (void)user;
    ++linear_load_calls;
    const double *c = lin_coef;
    for (int i = 0; i < 3; ++i) {
        loads->force[0][i] += -c[0] * state->P0[i] * 1e-4 + c[1] * state->r_inertial[i];
        loads->moment[0][i] += -c[2] * state->H0[i] + c[3] * state->q_base[1 + i];
    }
    for (int k = 0; k < model->n; ++k) {
        loads->u[k] += -c[4] * state->Ha[k] + c[5] * state->theta[k] - 0.1 * loads->u[k];
    }
    return 0;
}

static int linear_load_tangent(const msd_model *model, const msd_state *state,
                               const msd_rates *rates, int column, msd_loads *d, void *user)
{
    (void)state, (void)rates, (void)user;
    const int n = model->n, nx = 13 + 2 * n + model->n_wheels;
    const double *c = lin_coef;
    if (column < 3) {
        d->force[0][column] = -c[0] * 1e-4;
    } else if (column < 6) {
        d->moment[0][column - 3] = -c[2];
    } else if (column < 6 + n) {
        d->u[column - 6] = -c[4];
    } else if (column < 9 + n) {
        d->force[0][column - 6 - n] = c[1];
    } else if (column < 13 + n) {
        if (column > 9 + n) {
            d->moment[0][column - 10 - n] = c[3];
        }
    } else if (column < 13 + 2 * n) {
        d->u[column - 13 - n] = c[5];
    } else if (column >= nx && column < nx + n) {
        d->u[column - nx] = -0.1;
    }
    return 0;
}

static int gravity_tangent_wrapped(const msd_model *model, const msd_state *state,
                                   const msd_rates *rates, int column, msd_loads *dloads,
                                   void *user)
{
    return msd_gravity_load_tangent(model, state, rates, column, dloads, user);
}

static void second_order_form_with_a_callbacks_tangent(void)
{
    tu_rng r = {2612};
    double worst = 0.0;
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 1 + 2 * trial;
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, n), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, trial % 2 ? MSD_FORM_ORBIT : MSD_FORM_PAPER), MSD_OK);
        double q[4], theta[MSD_MAX_LINKS];
        tu_random_quat(&r, q);
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -2.0, 2.0);
        }
        msd_rates v;
        memset(&v, 0, sizeof(v));
        for (int i = 0; i < 3; ++i) {
            v.w_base[i] = tu_uniform(&r, -0.3, 0.3);
        }
        v.v_base[1] = 7.5e3;
        const double r0[3] = {7.0e6, 2.0, -3.0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q, theta, &v, 0.0, &s), MSD_OK);
        msd_loads l;
        CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
        l.callback = linear_load;
        static msd_second_order given, differenced;
        linear_load_calls = 0;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &differenced), MSD_OK);
        const int calls_differenced = linear_load_calls;
        l.tangent = linear_load_tangent;
        linear_load_calls = 0;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &given), MSD_OK);
        /* every column from the tangent: the callback is called once, at the reference */
        CHECK_MSG(linear_load_calls == 1, "%d calls (differenced: %d)", linear_load_calls,
                  calls_differenced);
        const double e = form_apart(&given, &differenced);
        CHECK(e > 0.0);
        worst = fmax(worst, e);
    }
    printf("  a callback's tangent against its part differenced: %.2e of the form's largest "
           "entry\n",
           worst);
    CHECK_MSG(worst < 1e-10, "%.3e", worst); /* without the tangent's dr: 1.1e-7 */
    /* gravity (J2) on chains 7000 km out, centres of mass off the joints: its tangent against
     * its part differenced, K and N of their own size; and the same bits through a wrapper
     * (column by column) as through msd_gravity_load_tangent (its geometry once) */
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = 1;
    double gworst = 0.0;
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 1 + 3 * trial;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, TU_AXES_RANDOM, 0.0, &m, &s));
        if (trial % 2) {
            CHECK_STATUS(msd_model_set_form(&m, MSD_FORM_ORBIT), MSD_OK);
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        s.r_inertial[0] += 6.0e6;
        s.r_inertial[1] += 3.0e6;
        s.r_inertial[2] += 1.5e6;
        msd_loads l;
        CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
        l.callback = msd_gravity_load_callback;
        l.user = &g;
        static msd_second_order dif, tan, wrap;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &dif), MSD_OK);
        l.tangent = msd_gravity_load_tangent;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &tan), MSD_OK);
        l.tangent = gravity_tangent_wrapped;
        CHECK_STATUS(msd_second_order_form(&m, &s, &l, &wrap), MSD_OK);
        CHECK(memcmp(&tan, &wrap, sizeof(tan)) == 0);
        double scale = 0.0, e = 0.0;
        for (int i = 0; i < tan.f; ++i) {
            for (int j = 0; j < tan.f; ++j) {
                scale = fmax(scale, fmax(fabs(dif.K[i][j]), fabs(dif.N[i][j])));
            }
        }
        for (int i = 0; i < tan.f; ++i) {
            for (int j = 0; j < tan.f; ++j) {
                e = fmax(e, fabs(tan.K[i][j] - dif.K[i][j]) / scale);
                e = fmax(e, fabs(tan.N[i][j] - dif.N[i][j]) / scale);
            }
            e = fmax(e, fabs(tan.h0[i] - dif.h0[i]) / scale);
        }
        CHECK(e > 0.0);
        gworst = fmax(gworst, e);
    }
    printf("  gravity's tangent against its part differenced: K, N, h0 %.2e of max |K|, |N|\n",
           gworst);
    /* the differenced part's own error: 4e-11 to 2e-9 absolute in K and N (1e-3 rad steps on
     * loads that hold g(R), 8 m/s^2), against max |K| of 1e-4 to 8e-3 */
    CHECK_MSG(gworst < 1e-6, "%.3e", gworst);
}

/* ---- hostile input ---- */

static void second_order_form_rejects_bad_input(void)
{
    const nutation_satellite *p = &nutation_default;
    msd_model m;
    msd_state s;
    CHECK_STATUS(nutation_build(p, &m), MSD_OK);
    CHECK_STATUS(nutation_state(p, &m, 0.0, &s), MSD_OK);
    static msd_second_order out, untouched;
    memset(&out, 0x5a, sizeof(out));
    untouched = out;
    CHECK_STATUS(msd_second_order_form(NULL, &s, NULL, &out), MSD_ERR_NULL);
    CHECK_STATUS(msd_second_order_form(&m, NULL, NULL, &out), MSD_ERR_NULL);
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, NULL), MSD_ERR_NULL);
    msd_model bad = m;
    bad.magic = 0;
    CHECK_STATUS(msd_second_order_form(&bad, &s, NULL, &out), MSD_ERR_MODEL);
    msd_state sb = s;
    sb.H0[1] = NAN;
    CHECK_STATUS(msd_second_order_form(&m, &sb, NULL, &out), MSD_ERR_NONFINITE);
    /* a moving hinge is no steady motion */
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = p->OM;
    v.thetadot[0] = 1e-6;
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, &v, 0.0, &sb), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&m, &sb, NULL, &out), MSD_ERR_NOT_STEADY);
    /* a wheel with friction: its momentum is no constant of the motion */
    msd_model mw = m;
    const double ax[3] = {0.0, 0.0, 1.0};
    CHECK_STATUS(msd_model_add_wheel(&mw, ax, 0.1, 0.01), MSD_OK);
    CHECK_STATUS(nutation_state(p, &mw, 0.0, &sb), MSD_OK);
    CHECK_STATUS(msd_second_order_form(&mw, &sb, NULL, &out), MSD_ERR_UNSUPPORTED);
    /* a wheel without friction but with a motor torque: its momentum changes */
    msd_model mt = m;
    CHECK_STATUS(msd_model_add_wheel(&mt, ax, 0.1, 0.0), MSD_OK);
    CHECK_STATUS(nutation_state(p, &mt, 0.0, &sb), MSD_OK);
    msd_loads lw;
    CHECK_STATUS(msd_loads_zero(&lw), MSD_OK);
    lw.u_wheel[0] = 0.01;
    CHECK_STATUS(msd_second_order_form(&mt, &sb, &lw, &out), MSD_ERR_UNSUPPORTED);
    /* a failing load callback */
    msd_loads l;
    CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
    l.callback = failing_callback;
    CHECK_STATUS(msd_second_order_form(&m, &s, &l, &out), MSD_ERR_CALLBACK);
    /* loads so large the accelerations overflow */
    CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
    l.u[0] = 1e308;
    CHECK_STATUS(msd_second_order_form(&m, &s, &l, &out), MSD_ERR_NONFINITE);
    CHECK(memcmp(&out, &untouched, sizeof(out)) == 0);
}

int main(void)
{
    RUN(eigenvalues_of_matrices_with_known_spectra);
    RUN(eigenvalues_reject_bad_input);
    RUN(rigid_spinner_has_euler_linearisation);
    RUN(nutation_damper_matches_the_note_listing);
    RUN(nutation_damper_eigenvalues_match_the_nonlinear_response);
    RUN(nutation_damper_destabilises_a_minor_axis_spinner);
    RUN(gravity_gradient_in_the_local_vertical_frame);
    RUN(second_order_form_is_the_same_with_either_rate_method);
    RUN(second_order_form_is_galilean_invariant_in_orbit);
    RUN(second_order_form_under_the_joint_controller);
    RUN(second_order_form_with_a_callbacks_tangent);
    RUN(second_order_form_rejects_bad_input);
    return TU_RESULT();
}
