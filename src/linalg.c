/* linalg.c - the dense linear algebra of the analysis (msd_linalg.h): eigenvalues of a real
 * matrix (balancing, Householder reduction to Hessenberg form, Francis double-shift QR with
 * deflation), singular values (one-sided Jacobi), and the Cholesky factor of a 6 x 6 block.
 * Fixed capacities, no heap, every loop bounded. */
#include "analysis.h"

#include <float.h>
#include <string.h>

#define JACOBI_MAX_SWEEPS 60

typedef double eig_mat[MSD_EIG_MAX][MSD_EIG_MAX];

/* Diagonal similarity by powers of two so rows and columns have comparable norms (Parlett and
 * Reinsch): exact in floating point, and it keeps the QR's round-off relative to small entries. */
static void balance(eig_mat A, int n)
{
    for (int sweep = 0; sweep < 64; ++sweep) {
        int changed = 0;
        for (int i = 0; i < n; ++i) {
            double c = 0.0, r = 0.0;
            for (int j = 0; j < n; ++j) {
                if (j != i) {
                    c += fabs(A[j][i]);
                    r += fabs(A[i][j]);
                }
            }
            if (c == 0.0 || r == 0.0) {
                continue;
            }
            const double s = c + r;
            double f = 1.0, g = r / 2.0;
            for (int it = 0; it < 1100 && c < g; ++it) {
                f *= 2.0;
                c *= 4.0;
            }
            g = r * 2.0;
            for (int it = 0; it < 1100 && c > g; ++it) {
                f /= 2.0;
                c /= 4.0;
            }
            if ((c + r) / f < 0.95 * s) {
                changed = 1;
                /* not the diagonal entry: a diagonal similarity leaves it unchanged, and
                 * a_ii / f * f would lose it where the quotient underflows (f reaches 2^540) */
                for (int j = 0; j < n; ++j) {
                    if (j != i) {
                        A[i][j] /= f;
                        A[j][i] *= f;
                    }
                }
            }
        }
        if (!changed) {
            break;
        }
    }
}

/* A <- Q^T A Q upper Hessenberg, Q a product of Householder reflectors. */
static void hessenberg(eig_mat A, int n)
{
    for (int k = 0; k + 2 < n; ++k) {
        double v[MSD_EIG_MAX], norm = 0.0;
        for (int i = k + 1; i < n; ++i) {
            v[i] = A[i][k];
            norm += v[i] * v[i];
        }
        norm = sqrt(norm);
        if (norm == 0.0) {
            continue;
        }
        const double alpha = v[k + 1] > 0.0 ? -norm : norm;
        v[k + 1] -= alpha;
        double vv = 0.0;
        for (int i = k + 1; i < n; ++i) {
            vv += v[i] * v[i];
        }
        const double beta = 2.0 / vv;
        /* from the left: rows k+1.., then from the right: columns k+1.. */
        for (int j = k; j < n; ++j) {
            double s = 0.0;
            for (int i = k + 1; i < n; ++i) {
                s += v[i] * A[i][j];
            }
            s *= beta;
            for (int i = k + 1; i < n; ++i) {
                A[i][j] -= s * v[i];
            }
        }
        for (int i = 0; i < n; ++i) {
            double s = 0.0;
            for (int j = k + 1; j < n; ++j) {
                s += A[i][j] * v[j];
            }
            s *= beta;
            for (int j = k + 1; j < n; ++j) {
                A[i][j] -= s * v[j];
            }
        }
        A[k + 1][k] = alpha;
        for (int i = k + 2; i < n; ++i) {
            A[i][k] = 0.0;
        }
    }
}

/* Householder reflector P = I - beta v v^T with P x = (alpha, 0, ...) for x of length m (2, 3);
 * returns 0 when x = 0 (nothing to do). */
static int reflector(const double *x, int m, double *v, double *beta)
{
    double norm = 0.0;
    for (int i = 0; i < m; ++i) {
        norm += x[i] * x[i];
    }
    norm = sqrt(norm);
    if (norm == 0.0) {
        return 0;
    }
    const double alpha = x[0] > 0.0 ? -norm : norm;
    double vv = 0.0;
    for (int i = 0; i < m; ++i) {
        v[i] = x[i];
    }
    v[0] -= alpha;
    for (int i = 0; i < m; ++i) {
        vv += v[i] * v[i];
    }
    *beta = 2.0 / vv;
    return 1;
}

/* H <- P H P on the active block lo..hi, P acting on rows/columns k..k+m-1. */
static void apply_reflector(eig_mat H, int lo, int hi, int k, int m, const double *v, double beta)
{
    const int c0 = k > lo ? k - 1 : lo;
    for (int j = c0; j <= hi; ++j) {
        double s = 0.0;
        for (int i = 0; i < m; ++i) {
            s += v[i] * H[k + i][j];
        }
        s *= beta;
        for (int i = 0; i < m; ++i) {
            H[k + i][j] -= s * v[i];
        }
    }
    const int r1 = k + m < hi ? k + m : hi;
    for (int i = lo; i <= r1; ++i) {
        double s = 0.0;
        for (int j = 0; j < m; ++j) {
            s += H[i][k + j] * v[j];
        }
        s *= beta;
        for (int j = 0; j < m; ++j) {
            H[i][k + j] -= s * v[j];
        }
    }
}

/* One Francis double-shift step on the unreduced block lo..hi (hi - lo >= 2), shifts the
 * eigenvalues of the trailing 2 x 2 (sum s, product t): the bulge of (H - s1)(H - s2) e_1 is
 * chased down the subdiagonal by 3-element reflectors and a last 2-element one. */
static void francis_step(eig_mat H, int lo, int hi, double s, double t)
{
    double x[3];
    x[0] = H[lo][lo] * H[lo][lo] + H[lo][lo + 1] * H[lo + 1][lo] - s * H[lo][lo] + t;
    x[1] = H[lo + 1][lo] * (H[lo][lo] + H[lo + 1][lo + 1] - s);
    x[2] = H[lo + 1][lo] * H[lo + 2][lo + 1];
    for (int k = lo; k + 2 <= hi; ++k) {
        double v[3], beta;
        if (reflector(x, 3, v, &beta)) {
            apply_reflector(H, lo, hi, k, 3, v, beta);
        }
        x[0] = H[k + 1][k];
        x[1] = H[k + 2][k];
        x[2] = k + 3 <= hi ? H[k + 3][k] : 0.0;
    }
    double v[2], beta;
    if (reflector(x, 2, v, &beta)) {
        apply_reflector(H, lo, hi, hi - 1, 2, v, beta);
    }
    /* the reflectors leave round-off below the subdiagonal: it is zero by construction */
    for (int i = lo + 2; i <= hi; ++i) {
        for (int j = lo; j < i - 1; ++j) {
            H[i][j] = 0.0;
        }
    }
}

/* Eigenvalues of the 2 x 2 [a b; c d]: d + p +- sqrt(p^2 + b c), p = (a - d) / 2. Real roots
 * without cancellation (as LAPACK's dlanv2): z = p + sign(p) r, then d + z and d - b c / z.
 * The discriminant is formed divided by s^2 = 4^k, 1 <= m / s^2 < 4 for m = max(|p|, |b|, |c|)
 * (dlanv2 divides it by m): (p / s^2) p + (max(|b|, |c|) / s^2) (+-min(|b|, |c|)). Both scalings
 * are exact, so where nothing underflows the bits are those of p p + b c. Unscaled, p^2 and b c
 * of a graded block (a = 2^-1062, b = 2^-858, c = -2^-244, d = 0) both underflowed to 0, and the
 * real branch's d - (b / z) c with z = p came out of the order of c (2^-39 against the block's
 * trace 2^-1062); scaled, b c / s^2 = -2^-858 keeps the sign and the size that matter. */
static void eig2(double a, double b, double c, double d, double *re, double *im)
{
    const double p = 0.5 * (a - d);
    const double bmax = fmax(fabs(b), fabs(c));
    const double bmis = ((b < 0.0) != (c < 0.0) ? -1.0 : 1.0) * fmin(fabs(b), fabs(c));
    int k = 0;
    (void)frexp(fmax(fabs(p), bmax), &k); /* m in [2^(k-1), 2^k) */
    const int h = (k - 1) >= 0 ? (k - 1) / 2 : -((2 - k) / 2); /* floor((k - 1) / 2) */
    const double s2 = ldexp(1.0, 2 * h), s = ldexp(1.0, h);
    const double disc = (p / s2) * p + (bmax / s2) * bmis; /* (p^2 + b c) / s^2 */
    if (disc >= 0.0) {
        const double r = s * sqrt(disc);
        const double z = p + (p >= 0.0 ? r : -r);
        if (z == 0.0) {
            re[0] = re[1] = d;
        } else {
            re[0] = d + z;
            re[1] = d - (b / z) * c;
        }
        im[0] = im[1] = 0.0;
    } else {
        const double r = s * sqrt(-disc);
        re[0] = re[1] = d + p;
        im[0] = r;
        im[1] = -r;
    }
}

/* Eigenvalues of the Hessenberg H (n x n) into re, im; 0 on success, -1 if an eigenvalue
 * needs more than ITS_MAX = 30 max(10, n) iterations (LAPACK dlahqr's bound). Every 10
 * iterations without a deflation an exceptional shift (alternately from the bottom and from the
 * top of the active block, as dlahqr) breaks the cycles the standard shifts can fall into; slow
 * cases are nilpotent-like blocks, whose eigenvalues are ill-conditioned anyway. */
static int hessenberg_qr(eig_mat H, int n, double *re, double *im)
{
    double norm = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = i > 0 ? i - 1 : 0; j < n; ++j) {
            norm += fabs(H[i][j]);
        }
    }
    const int its_max = 30 * (n > 10 ? n : 10);
    int hi = n - 1, its = 0;
    for (int guard = 0; guard < its_max * n + n && hi >= 0; ++guard) {
        /* deflate: the lowest negligible subdiagonal entry in the active block */
        int lo = hi;
        while (lo > 0) {
            double s = fabs(H[lo - 1][lo - 1]) + fabs(H[lo][lo]);
            if (s == 0.0) {
                s = norm;
            }
            if (fabs(H[lo][lo - 1]) <= DBL_EPSILON * s) {
                H[lo][lo - 1] = 0.0;
                break;
            }
            --lo;
        }
        if (lo == hi) {
            re[hi] = H[hi][hi];
            im[hi] = 0.0;
            --hi;
            its = 0;
        } else if (lo == hi - 1) {
            eig2(H[hi - 1][hi - 1], H[hi - 1][hi], H[hi][hi - 1], H[hi][hi], &re[hi - 1],
                 &im[hi - 1]);
            hi -= 2;
            its = 0;
        } else {
            if (its >= its_max) {
                return -1;
            }
            double s = H[hi - 1][hi - 1] + H[hi][hi];
            double t = H[hi - 1][hi - 1] * H[hi][hi] - H[hi - 1][hi] * H[hi][hi - 1];
            if (its > 0 && its % 10 == 0) {
                /* exceptional shift: roots of x^2 - (2 h + 1.5 w) x + h^2 + 1.5 w h + w^2 */
                const int top = its % 20 == 0;
                const double w = top ? fabs(H[lo + 1][lo]) + fabs(H[lo + 2][lo + 1])
                                     : fabs(H[hi][hi - 1]) + fabs(H[hi - 1][hi - 2]);
                const double h = top ? H[lo][lo] : H[hi][hi];
                s = 2.0 * h + 1.5 * w;
                t = h * h + 1.5 * w * h + w * w;
            }
            francis_step(H, lo, hi, s, t);
            ++its;
        }
    }
    return hi < 0 ? 0 : -1;
}

/* Whether (r1, i1) goes before (r2, i2): increasing modulus, then increasing real part, then
 * decreasing imaginary part. */
static int eig_before(double r1, double i1, double r2, double i2)
{
    const double a1 = hypot(r1, i1), a2 = hypot(r2, i2);
    if (a1 != a2) {
        return a1 < a2;
    }
    if (r1 != r2) {
        return r1 < r2;
    }
    return i1 > i2;
}

/* Sort by eig_before with each complex pair moved as a unit: hessenberg_qr leaves a pair
 * adjacent with the positive imaginary part first, and so does the result, also when the same
 * pair is repeated (insertion sort of the units, stable). */
static void sort_eigenvalues(double *re, double *im, int n)
{
    int first[MSD_EIG_MAX], size[MSD_EIG_MAX], units = 0;
    for (int i = 0; i < n; ++i) {
        first[units] = i;
        size[units] = (im[i] > 0.0 && i + 1 < n && im[i + 1] == -im[i]) ? 2 : 1;
        i += size[units] - 1;
        ++units;
    }
    for (int u = 1; u < units; ++u) {
        const int f = first[u], z = size[u];
        int v = u - 1;
        while (v >= 0 && eig_before(re[f], im[f], re[first[v]], im[first[v]])) {
            --v;
        }
        /* unit u goes after unit v: rotate the values of units v+1..u */
        if (v + 1 < u) {
            const double r0 = re[f], i0 = im[f], r1 = z == 2 ? re[f + 1] : 0.0,
                         i1 = z == 2 ? im[f + 1] : 0.0;
            const int dst = first[v + 1];
            for (int k = f - 1; k >= dst; --k) {
                re[k + z] = re[k];
                im[k + z] = im[k];
            }
            re[dst] = r0;
            im[dst] = i0;
            if (z == 2) {
                re[dst + 1] = r1;
                im[dst + 1] = i1;
            }
            for (int w = u; w > v + 1; --w) {
                size[w] = size[w - 1];
            }
            size[v + 1] = z;
            for (int w = v + 2; w <= u; ++w) {
                first[w] = first[w - 1] + size[w - 1];
            }
        }
    }
}

msd_status msd_eigenvalues(const double *A, int n, int ld, double *re, double *im)
{
    if (A == NULL || re == NULL || im == NULL) {
        return MSD_ERR_NULL;
    }
    if (n < 1 || n > MSD_EIG_MAX || ld < n) {
        return MSD_ERR_SIZE;
    }
    eig_mat H;
    double amax = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            H[i][j] = A[(size_t)i * (size_t)ld + (size_t)j];
            if (!isfinite(H[i][j])) {
                return MSD_ERR_NONFINITE;
            }
            amax = fmax(amax, fabs(H[i][j]));
        }
    }
    /* scale by a power of two (exact) to a largest entry near 1: no overflow or underflow in
     * the norms and products below for any finite input */
    int e = 0;
    if (amax > 0.0) {
        (void)frexp(amax, &e);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                H[i][j] = ldexp(H[i][j], -e);
            }
        }
    }
    balance(H, n);
    hessenberg(H, n);
    double r[MSD_EIG_MAX], m[MSD_EIG_MAX];
    if (hessenberg_qr(H, n, r, m) != 0) {
        return MSD_ERR_CONVERGENCE;
    }
    for (int i = 0; i < n; ++i) {
        r[i] = ldexp(r[i], e);
        m[i] = ldexp(m[i], e);
        if (!isfinite(r[i]) || !isfinite(m[i])) {
            return MSD_ERR_NONFINITE;
        }
    }
    sort_eigenvalues(r, m, n);
    memcpy(re, r, sizeof(double) * (size_t)n);
    memcpy(im, m, sizeof(double) * (size_t)n);
    return MSD_OK;
}

/* ---- singular values: one-sided Jacobi (Hestenes) on the columns of A or A^T ---- */

msd_status msd_singular_values(const double *A, int rows, int cols, int ld, double *sigma)
{
    if (A == NULL || sigma == NULL) {
        return MSD_ERR_NULL;
    }
    if (rows < 1 || rows > MSD_MAX_DOF || cols < 1 || cols > MSD_MAX_DOF || ld < cols) {
        return MSD_ERR_SIZE;
    }
    /* W holds c = min(rows, cols) columns of length len: those of A or of A^T */
    double W[MSD_MAX_DOF][MSD_MAX_DOF];
    const int transpose = cols > rows;
    const int c = transpose ? rows : cols, len = transpose ? cols : rows;
    for (int j = 0; j < c; ++j) {
        for (int i = 0; i < len; ++i) {
            W[j][i] = transpose ? A[j * ld + i] : A[i * ld + j];
        }
        if (!msd_all_finite(W[j], len)) {
            return MSD_ERR_NONFINITE;
        }
    }
    /* scale by a power of two (exact) to a largest entry near 1: the squares below neither
     * overflow nor underflow for any finite input; sigma is scaled back at the end */
    double amax = 0.0;
    for (int j = 0; j < c; ++j) {
        for (int i = 0; i < len; ++i) {
            amax = fmax(amax, fabs(W[j][i]));
        }
    }
    int e = 0;
    if (amax > 0.0) {
        (void)frexp(amax, &e);
        for (int j = 0; j < c; ++j) {
            for (int i = 0; i < len; ++i) {
                W[j][i] = ldexp(W[j][i], -e);
            }
        }
    }
    for (int sweep = 0; sweep < JACOBI_MAX_SWEEPS; ++sweep) {
        int rotated = 0;
        for (int p = 0; p < c - 1; ++p) {
            for (int q = p + 1; q < c; ++q) {
                double alpha = 0.0, beta = 0.0, gamma = 0.0;
                for (int i = 0; i < len; ++i) {
                    alpha += W[p][i] * W[p][i];
                    beta += W[q][i] * W[q][i];
                    gamma += W[p][i] * W[q][i];
                }
                if (fabs(gamma) <= 1e-15 * sqrt(alpha * beta)) {
                    continue;
                }
                rotated = 1;
                /* plane rotation that makes columns p and q orthogonal */
                const double zeta = (beta - alpha) / (2.0 * gamma);
                const double t =
                    (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                const double cs = 1.0 / sqrt(1.0 + t * t), sn = cs * t;
                for (int i = 0; i < len; ++i) {
                    const double wp = W[p][i], wq = W[q][i];
                    W[p][i] = cs * wp - sn * wq;
                    W[q][i] = sn * wp + cs * wq;
                }
            }
        }
        if (!rotated) {
            break;
        }
    }
    double s[MSD_MAX_DOF];
    for (int j = 0; j < c; ++j) {
        double acc = 0.0;
        for (int i = 0; i < len; ++i) {
            acc += W[j][i] * W[j][i];
        }
        s[j] = ldexp(sqrt(acc), e);
    }
    if (!msd_all_finite(s, c)) {
        return MSD_ERR_NONFINITE; /* a singular value beyond DBL_MAX */
    }
    /* insertion sort, descending */
    for (int i = 1; i < c; ++i) {
        const double x = s[i];
        int j = i - 1;
        while (j >= 0 && s[j] < x) {
            s[j + 1] = s[j];
            --j;
        }
        s[j + 1] = x;
    }
    memcpy(sigma, s, (size_t)c * sizeof(double));
    return MSD_OK;
}

/* ---- Cholesky factor of a symmetric positive definite 6 x 6 block ---- */

/* Cholesky of the SPD 6x6 base block in place (lower triangle); 0 if not positive definite */
int msd_chol6(msd_mat6 *A)
{
    double(*L)[6] = A->m;
    for (int j = 0; j < 6; ++j) {
        double d = L[j][j];
        for (int k = 0; k < j; ++k) {
            d -= L[j][k] * L[j][k];
        }
        if (!(d > 0.0)) {
            return 0;
        }
        L[j][j] = sqrt(d);
        for (int i = j + 1; i < 6; ++i) {
            double s = L[i][j];
            for (int k = 0; k < j; ++k) {
                s -= L[i][k] * L[j][k];
            }
            L[i][j] = s / L[j][j];
        }
    }
    return 1;
}

/* x = (L L^T)^{-1} x */
void msd_chol6_solve(const msd_mat6 *F, double x[6])
{
    const double(*L)[6] = F->m;
    for (int i = 0; i < 6; ++i) {
        double s = x[i];
        for (int k = 0; k < i; ++k) {
            s -= L[i][k] * x[k];
        }
        x[i] = s / L[i][i];
    }
    for (int i = 5; i >= 0; --i) {
        double s = x[i];
        for (int k = i + 1; k < 6; ++k) {
            s -= L[k][i] * x[k];
        }
        x[i] = s / L[i][i];
    }
}
