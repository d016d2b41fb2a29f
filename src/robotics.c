/* robotics.c - kinematics and Jacobians of points of the chain, the generalised Jacobian of
 * the free-floating robot (Umetani and Yoshida), Newton-Euler inverse dynamics, and the
 * analytic dM/dtheta and Coriolis matrix with Mdot - 2C skew-symmetric (Ploen et al.).
 * Uses only the public API of msd.h (the model's link data and msd_joint_rotation). */
#include "msd_robotics.h"

#include <math.h>
#include <string.h>

#define JACOBI_MAX_SWEEPS 60

/* a 6x6 matrix (spatial operators, the base block of M) */
typedef struct mat6 {
    double m[6][6];
} mat6;

/* ---- small vector helpers ---- */

static void v3_cross(double out[3], const double a[3], const double b[3])
{
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    out[0] = c[0];
    out[1] = c[1];
    out[2] = c[2];
}

static double v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = R x */
static void m3_mul_v(double out[3], const msd_mat3 *R, const double x[3])
{
    const double y[3] = {v3_dot(R->m[0], x), v3_dot(R->m[1], x), v3_dot(R->m[2], x)};
    out[0] = y[0];
    out[1] = y[1];
    out[2] = y[2];
}

/* out = R^T x */
static void m3t_mul_v(double out[3], const msd_mat3 *R, const double x[3])
{
    double y[3];
    for (int i = 0; i < 3; ++i) {
        y[i] = R->m[0][i] * x[0] + R->m[1][i] * x[1] + R->m[2][i] * x[2];
    }
    out[0] = y[0];
    out[1] = y[1];
    out[2] = y[2];
}

static void m3_mul(msd_mat3 *out, const msd_mat3 *A, const msd_mat3 *B)
{
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            out->m[i][j] = A->m[i][0] * B->m[0][j] + A->m[i][1] * B->m[1][j] +
                           A->m[i][2] * B->m[2][j];
        }
    }
}

/* R (inertial <- base) of a unit quaternion, scalar first (normalised here) */
static void quat_matrix(const double q_in[4], msd_mat3 *M)
{
    const double n = sqrt(q_in[0] * q_in[0] + q_in[1] * q_in[1] + q_in[2] * q_in[2] +
                          q_in[3] * q_in[3]);
    const double w = q_in[0] / n, x = q_in[1] / n, y = q_in[2] / n, z = q_in[3] / n;
    double(*R)[3] = M->m;
    R[0][0] = 1.0 - 2.0 * (y * y + z * z);
    R[0][1] = 2.0 * (x * y - w * z);
    R[0][2] = 2.0 * (x * z + w * y);
    R[1][0] = 2.0 * (x * y + w * z);
    R[1][1] = 1.0 - 2.0 * (x * x + z * z);
    R[1][2] = 2.0 * (y * z - w * x);
    R[2][0] = 2.0 * (x * z - w * y);
    R[2][1] = 2.0 * (y * z + w * x);
    R[2][2] = 1.0 - 2.0 * (x * x + y * y);
}

static int all_finite(const double *x, int n)
{
    for (int i = 0; i < n; ++i) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

/* ---- argument checks ---- */

/* Model and state valid (msd_base_position checks both), r0 = inertial position of O_0. */
static msd_status check_state(const msd_model *model, const msd_state *state, double r0[3])
{
    if (model == NULL || state == NULL) {
        return MSD_ERR_NULL;
    }
    return msd_base_position(model, state, NULL, r0);
}

static msd_status check_body_point(const msd_model *model, int body, const double point[3])
{
    if (body < 0 || body > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    if (point != NULL && !all_finite(point, 3)) {
        return MSD_ERR_NONFINITE;
    }
    return MSD_OK;
}

/* ---- position kinematics: outward pass R_k = R_{k-1} A_k, r_k = r_{k-1} + R_{k-1} b_k ---- */

static msd_status chain_positions(const msd_model *model, const double *theta,
                                  const msd_mat3 *R_root, const double r_root[3],
                                  msd_kinematics *K)
{
    K->n = model->n;
    K->R[0] = *R_root;
    memcpy(K->r[0], r_root, sizeof(K->r[0]));
    memset(K->axis[0], 0, sizeof(K->axis[0]));
    for (int k = 1; k <= model->n; ++k) {
        msd_mat3 A;
        const msd_status st = msd_joint_rotation(model, k, theta[k - 1], A.m);
        if (st != MSD_OK) {
            return st;
        }
        double b[3];
        m3_mul_v(b, &K->R[k - 1], model->link[k - 1].b);
        for (int i = 0; i < 3; ++i) {
            K->r[k][i] = K->r[k - 1][i] + b[i];
        }
        if (!isfinite(K->r[k][0] + K->r[k][1] + K->r[k][2])) {
            return MSD_ERR_NONFINITE; /* finite offsets whose sum overflows */
        }
        m3_mul(&K->R[k], &K->R[k - 1], &A);
        m3_mul_v(K->axis[k], &K->R[k], model->axis[k]);
    }
    return MSD_OK;
}

msd_status msd_kinematics_compute(const msd_model *model, const msd_state *state,
                                  msd_kinematics *kin)
{
    double r0[3];
    msd_status st = check_state(model, state, r0);
    if (st != MSD_OK) {
        return st;
    }
    if (kin == NULL) {
        return MSD_ERR_NULL;
    }
    msd_mat3 R0;
    quat_matrix(state->q_base, &R0);
    msd_kinematics K;
    st = chain_positions(model, state->theta, &R0, r0, &K);
    if (st != MSD_OK) {
        return st;
    }
    *kin = K;
    return MSD_OK;
}

/* inertial position of a point of body k */
static void point_position(const msd_kinematics *K, int body, const double point[3],
                           double r[3])
{
    double d[3] = {0.0, 0.0, 0.0};
    if (point != NULL) {
        m3_mul_v(d, &K->R[body], point);
    }
    for (int i = 0; i < 3; ++i) {
        r[i] = K->r[body][i] + d[i];
    }
}

msd_status msd_point_pose(const msd_model *model, const msd_state *state, int body,
                          const double point[3], double r_inertial[3], double R[3][3])
{
    msd_kinematics K;
    msd_status st = msd_kinematics_compute(model, state, &K);
    if (st != MSD_OK) {
        return st;
    }
    st = check_body_point(model, body, point);
    if (st != MSD_OK) {
        return st;
    }
    double rp[3];
    point_position(&K, body, point, rp);
    if (!all_finite(rp, 3)) {
        return MSD_ERR_NONFINITE; /* a finite point so far out that its position overflows */
    }
    if (r_inertial != NULL) {
        memcpy(r_inertial, rp, sizeof(rp));
    }
    if (R != NULL) {
        memcpy(R, K.R[body].m, sizeof(K.R[body].m));
    }
    return MSD_OK;
}

/* ---- Jacobians (msd_robotics.h Eq. 1) ---- */

static void jacobians(const msd_kinematics *K, int body, const double point[3], double Jb[6][6],
                      double J[6][MSD_MAX_LINKS])
{
    double rp[3];
    point_position(K, body, point, rp);
    memset(Jb, 0, sizeof(double[6][6]));
    memset(J, 0, sizeof(double[6][MSD_MAX_LINKS]));
    const double d0[3] = {rp[0] - K->r[0][0], rp[1] - K->r[0][1], rp[2] - K->r[0][2]};
    /* v_p = R_0 v_0 + (R_0 w_0) x d0 = R_0 v_0 - d0^ R_0 w_0;  w = R_0 w_0 */
    for (int j = 0; j < 3; ++j) {
        const double col[3] = {K->R[0].m[0][j], K->R[0].m[1][j], K->R[0].m[2][j]};
        double c[3];
        v3_cross(c, col, d0);
        for (int i = 0; i < 3; ++i) {
            Jb[i][j] = col[i];
            Jb[i][3 + j] = c[i];
            Jb[3 + i][3 + j] = col[i];
        }
    }
    /* joint j <= body: v_p += a_j x (r_p - r_j) thetadot_j, w += a_j thetadot_j */
    for (int j = 1; j <= body; ++j) {
        const double d[3] = {rp[0] - K->r[j][0], rp[1] - K->r[j][1], rp[2] - K->r[j][2]};
        double c[3];
        v3_cross(c, K->axis[j], d);
        for (int i = 0; i < 3; ++i) {
            J[i][j - 1] = c[i];
            J[3 + i][j - 1] = K->axis[j][i];
        }
    }
}

msd_status msd_point_jacobian(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double Jb[6][6], double J[6][MSD_MAX_LINKS])
{
    msd_kinematics K;
    msd_status st = msd_kinematics_compute(model, state, &K);
    if (st != MSD_OK) {
        return st;
    }
    st = check_body_point(model, body, point);
    if (st != MSD_OK) {
        return st;
    }
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    jacobians(&K, body, point, jb, jm);
    for (int i = 0; i < 6; ++i) {
        if (!all_finite(jb[i], 6) || !all_finite(jm[i], model->n)) {
            return MSD_ERR_NONFINITE; /* offsets so large that r_p - r_j overflows */
        }
    }
    if (Jb != NULL) {
        memcpy(Jb, jb, sizeof(jb));
    }
    if (J != NULL) {
        memcpy(J, jm, sizeof(jm));
    }
    return MSD_OK;
}

msd_status msd_point_velocity(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double v_inertial[3], double w_inertial[3])
{
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    msd_status st = msd_point_jacobian(model, state, body, point, jb, jm);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates V;
    st = msd_rates_get(model, state, NULL, &V);
    if (st != MSD_OK) {
        return st;
    }
    double out[6];
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) {
            s += jb[i][j] * V.v_base[j] + jb[i][3 + j] * V.w_base[j];
        }
        for (int j = 0; j < model->n; ++j) {
            s += jm[i][j] * V.thetadot[j];
        }
        out[i] = s;
    }
    if (!all_finite(out, 6)) {
        return MSD_ERR_NONFINITE;
    }
    if (v_inertial != NULL) {
        memcpy(v_inertial, out, 3 * sizeof(double));
    }
    if (w_inertial != NULL) {
        memcpy(w_inertial, out + 3, 3 * sizeof(double));
    }
    return MSD_OK;
}

/* ---- free floating (msd_robotics.h Eq. 2) ---- */

/* Cholesky of the SPD 6x6 base block in place (lower triangle); 0 if not positive definite */
static int chol6(mat6 *A)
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
static void chol6_solve(const mat6 *F, double x[6])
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

/* M (row-major dof x dof) and the Cholesky factor of its base block */
static msd_status mass_and_base_factor(const msd_model *model, const msd_state *state,
                                       double *M, mat6 *L)
{
    const msd_status st = msd_mass_matrix(model, state, NULL, M);
    if (st != MSD_OK) {
        return st;
    }
    const int dof = 6 + model->n;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            L->m[i][j] = M[i * dof + j];
        }
    }
    return chol6(L) ? MSD_OK : MSD_ERR_SINGULAR;
}

msd_status msd_generalized_jacobian(const msd_model *model, const msd_state *state, int body,
                                    const double point[3], msd_free_floating *ff)
{
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    msd_status st = msd_point_jacobian(model, state, body, point, jb, jm);
    if (st != MSD_OK) {
        return st;
    }
    if (ff == NULL) {
        return MSD_ERR_NULL;
    }
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    mat6 L;
    st = mass_and_base_factor(model, state, M, &L);
    if (st != MSD_OK) {
        return st;
    }
    /* p_b = [P_0; H_0] in the base frame: the PAPER form's states */
    msd_state paper = *state;
    st = msd_state_convert(model, &paper, MSD_FORM_PAPER);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, dof = 6 + n;
    msd_free_floating out;
    memset(&out, 0, sizeof(out));
    out.n = n;
    /* the wheels' axial momenta are part of H_0 but not of M V: held, like stored momentum */
    double y[6] = {paper.P0[0], paper.P0[1], paper.P0[2], paper.H0[0], paper.H0[1], paper.H0[2]};
    for (int i = 0; i < model->n_wheels; ++i) {
        for (int c = 0; c < 3; ++c) {
            y[3 + c] -= paper.hw[i] * model->wheel_axis[i][c];
        }
    }
    chol6_solve(&L, y);
    memcpy(out.base_drift, y, sizeof(y));
    for (int j = 0; j < n; ++j) {
        double x[6];
        for (int i = 0; i < 6; ++i) {
            x[i] = M[i * dof + 6 + j];
        }
        chol6_solve(&L, x);
        for (int i = 0; i < 6; ++i) {
            out.base_map[i][j] = -x[i];
        }
    }
    /* J_g = J + J_b base_map, drift = J_b base_drift */
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int c = 0; c < 6; ++c) {
            s += jb[i][c] * out.base_drift[c];
        }
        out.drift[i] = s;
        for (int j = 0; j < n; ++j) {
            double g = jm[i][j];
            for (int c = 0; c < 6; ++c) {
                g += jb[i][c] * out.base_map[c][j];
            }
            out.Jg[i][j] = g;
        }
    }
    if (!all_finite(out.drift, 6) || !all_finite(&out.Jg[0][0], 6 * MSD_MAX_LINKS)) {
        return MSD_ERR_NONFINITE;
    }
    *ff = out;
    return MSD_OK;
}

/* ---- singular values: one-sided Jacobi (Hestenes) on the columns of A or A^T ---- */

msd_status msd_singular_values(const double *A, int rows, int cols, int ld, double *sigma)
{
    if (A == NULL || sigma == NULL) {
        return MSD_ERR_NULL;
    }
    if (rows < 1 || rows > MSD_MAX_DOF || cols < 1 || cols > MSD_MAX_DOF || ld < cols) {
        return MSD_ERR_OPTION;
    }
    /* W holds c = min(rows, cols) columns of length len: those of A or of A^T */
    double W[MSD_MAX_DOF][MSD_MAX_DOF];
    const int transpose = cols > rows;
    const int c = transpose ? rows : cols, len = transpose ? cols : rows;
    for (int j = 0; j < c; ++j) {
        for (int i = 0; i < len; ++i) {
            W[j][i] = transpose ? A[j * ld + i] : A[i * ld + j];
        }
        if (!all_finite(W[j], len)) {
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
    if (!all_finite(s, c)) {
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

/* ---- Newton-Euler inverse dynamics (inertial components) ---- */

/* The loads acting at the state: ext (may be NULL) with its callback evaluated. */
static msd_status loads_at_state(const msd_model *model, const msd_state *state,
                                 const msd_rates *V, const msd_loads *ext, msd_loads *out)
{
    if (ext == NULL) {
        return msd_loads_zero(out);
    }
    *out = *ext;
    if (ext->callback != NULL) {
        out->callback = NULL;
        if (ext->callback(model, state, V, NULL, out, ext->user) != 0) {
            return MSD_ERR_CALLBACK;
        }
    }
    return MSD_OK;
}

/* Generalised force q (6 + n) needed beyond the loads L and the joint springs/dampers for
 * the acceleration A at the rates V. Outward: accelerations of O_k and of body k; inward:
 * composite force and moment about O_k; projection on the base (base frame) and axes. */
static void newton_euler(const msd_model *model, const msd_kinematics *K, const double *theta,
                         const msd_rates *V, const msd_rates *A, const msd_loads *L,
                         const double wheel_moment[3], double *q)
{
    const int n = model->n;
    double w[MSD_MAX_LINKS + 1][3], al[MSD_MAX_LINKS + 1][3], acc[MSD_MAX_LINKS + 1][3];
    double f[MSD_MAX_LINKS + 1][3], g[MSD_MAX_LINKS + 1][3];
    const msd_mat3 *R0 = &K->R[0];
    double v0[3], tmp[3];
    m3_mul_v(w[0], R0, V->w_base);
    m3_mul_v(al[0], R0, A->w_base); /* d/dt (R_0 w_0) = R_0 dw_0/dt (w x w = 0) */
    m3_mul_v(v0, R0, V->v_base);
    m3_mul_v(acc[0], R0, A->v_base); /* d/dt (R_0 v_0) = R_0 dv_0/dt + w_0 x (R_0 v_0) */
    v3_cross(tmp, w[0], v0);
    for (int i = 0; i < 3; ++i) {
        acc[0][i] += tmp[i];
    }
    /* outward: w_k = w_{k-1} + a_k thd, alpha_k = alpha_{k-1} + a_k thdd + w_{k-1} x a_k thd,
     * a_Ok = a_O(k-1) + alpha_{k-1} x b + w_{k-1} x (w_{k-1} x b) */
    for (int k = 1; k <= n; ++k) {
        const double *a = K->axis[k];
        const double td = V->thetadot[k - 1], tdd = A->thetadot[k - 1];
        const double b[3] = {K->r[k][0] - K->r[k - 1][0], K->r[k][1] - K->r[k - 1][1],
                             K->r[k][2] - K->r[k - 1][2]};
        double wa[3], ab[3], wb[3], wwb[3];
        v3_cross(wa, w[k - 1], a);
        v3_cross(ab, al[k - 1], b);
        v3_cross(wb, w[k - 1], b);
        v3_cross(wwb, w[k - 1], wb);
        for (int i = 0; i < 3; ++i) {
            w[k][i] = w[k - 1][i] + a[i] * td;
            al[k][i] = al[k - 1][i] + a[i] * tdd + wa[i] * td;
            acc[k][i] = acc[k - 1][i] + ab[i] + wwb[i];
        }
    }
    /* per body: f = m a_c - F_ext, g (about O_k) = I_c alpha + w x I_c w + c x m a_c - G_ext */
    for (int k = 0; k <= n; ++k) {
        const msd_body *bd = k == 0 ? &model->base : &model->link[k - 1].body;
        const msd_mat3 *Rk = &K->R[k];
        msd_mat3 In;
        memcpy(In.m, bd->inertia, sizeof(In.m));
        double c[3], ac[3], t1[3], t2[3];
        m3_mul_v(c, Rk, bd->com);
        v3_cross(t1, w[k], c);
        v3_cross(t2, w[k], t1);
        v3_cross(t1, al[k], c);
        for (int i = 0; i < 3; ++i) {
            ac[i] = acc[k][i] + t1[i] + t2[i];
        }
        /* I_c in inertial components applied to x: R I R^T x */
        double wl[3], alpha_l[3], Iw[3], Ia[3];
        m3t_mul_v(wl, Rk, w[k]);
        m3t_mul_v(alpha_l, Rk, al[k]);
        m3_mul_v(Iw, &In, wl);
        m3_mul_v(Ia, &In, alpha_l);
        double hl[3], gl[3];
        v3_cross(hl, wl, Iw);
        for (int i = 0; i < 3; ++i) {
            gl[i] = Ia[i] + hl[i] - L->moment[k][i];
        }
        double gi[3], fe[3], cf[3];
        m3_mul_v(gi, Rk, gl);
        m3_mul_v(fe, Rk, L->force[k]);
        for (int i = 0; i < 3; ++i) {
            f[k][i] = bd->mass * ac[i];
        }
        v3_cross(cf, c, f[k]);
        for (int i = 0; i < 3; ++i) {
            g[k][i] = gi[i] + cf[i];
            f[k][i] -= fe[i];
        }
    }
    /* inward: F_k = f_k + F_{k+1}, G_k = g_k + G_{k+1} + b_{k+1} x F_{k+1} */
    for (int k = n; k >= 1; --k) {
        const double b[3] = {K->r[k][0] - K->r[k - 1][0], K->r[k][1] - K->r[k - 1][1],
                             K->r[k][2] - K->r[k - 1][2]};
        double bf[3];
        v3_cross(bf, b, f[k]);
        for (int i = 0; i < 3; ++i) {
            f[k - 1][i] += f[k][i];
            g[k - 1][i] += g[k][i] + bf[i];
        }
        const msd_link *lk = &model->link[k - 1];
        const double spring = -lk->spring_k * (theta[k - 1] - lk->spring_theta0) -
                              lk->damper_c * V->thetadot[k - 1];
        q[5 + k] = v3_dot(K->axis[k], g[k]) - L->u[k - 1] - spring;
    }
    m3t_mul_v(q, R0, f[0]);
    m3t_mul_v(q + 3, R0, g[0]);
    for (int i = 0; i < 3; ++i) {
        q[3 + i] += wheel_moment[i];
    }
}

/* What the wheels add to the base's moment equation (base frame): the rate of their axial
 * momenta, sum (u_i - c_i Omega_i) a_i, and the gyroscopic term w_0 x h_w, h_w = sum h_i a_i. */
static void wheel_moment(const msd_model *model, const msd_state *state, const msd_rates *V,
                         const msd_loads *L, double out[3])
{
    double hw[3] = {0.0, 0.0, 0.0};
    out[0] = out[1] = out[2] = 0.0;
    for (int i = 0; i < model->n_wheels; ++i) {
        const double *a = model->wheel_axis[i];
        const double hdot = L->u_wheel[i] - model->wheel_friction[i] * V->wheel_rate[i];
        for (int c = 0; c < 3; ++c) {
            hw[c] += state->hw[i] * a[c];
            out[c] += hdot * a[c];
        }
    }
    double g[3];
    v3_cross(g, V->w_base, hw);
    for (int c = 0; c < 3; ++c) {
        out[c] += g[c];
    }
}

/* Shared set-up of the inverse dynamics: checks, kinematics, rates and loads at the state. */
static msd_status dynamics_setup(const msd_model *model, const msd_state *state,
                                 const msd_loads *ext, msd_kinematics *K, msd_rates *V,
                                 msd_loads *L)
{
    msd_status st = msd_kinematics_compute(model, state, K);
    if (st != MSD_OK) {
        return st;
    }
    st = msd_rates_get(model, state, NULL, V);
    if (st != MSD_OK) {
        return st;
    }
    return loads_at_state(model, state, V, ext, L);
}

static int loads_finite(const msd_loads *L, int n, int wheels)
{
    return all_finite(&L->force[0][0], 3 * (n + 1)) && all_finite(&L->moment[0][0], 3 * (n + 1)) &&
           all_finite(L->u, n) && all_finite(L->u_wheel, wheels);
}

msd_status msd_inverse_dynamics(const msd_model *model, const msd_state *state,
                                const msd_rates *accel, const msd_loads *ext, double *q)
{
    msd_kinematics K;
    msd_rates V;
    msd_loads L;
    msd_status st = dynamics_setup(model, state, ext, &K, &V, &L);
    if (st != MSD_OK) {
        return st;
    }
    if (accel == NULL || q == NULL) {
        return MSD_ERR_NULL;
    }
    const int n = model->n;
    if (!all_finite(accel->v_base, 3) || !all_finite(accel->w_base, 3) ||
        !all_finite(accel->thetadot, n) || !loads_finite(&L, n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    double out[MSD_MAX_DOF], wm[3];
    wheel_moment(model, state, &V, &L, wm);
    newton_euler(model, &K, state->theta, &V, accel, &L, wm, out);
    if (!all_finite(out, 6 + n)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(q, out, (size_t)(6 + n) * sizeof(double));
    return MSD_OK;
}

/* q = M Vdot + b is affine in Vdot: with zero base wrench, M_b Vdot_b = -(b_b + M_bm thdd) */
msd_status msd_inverse_dynamics_free_floating(const msd_model *model, const msd_state *state,
                                              const double *thetaddot, const msd_loads *ext,
                                              double base_accel[6], double *u)
{
    msd_kinematics K;
    msd_rates V;
    msd_loads L;
    msd_status st = dynamics_setup(model, state, ext, &K, &V, &L);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, dof = 6 + n;
    if ((thetaddot == NULL && n > 0) || base_accel == NULL || (u == NULL && n > 0)) {
        return MSD_ERR_NULL;
    }
    if ((n > 0 && !all_finite(thetaddot, n)) || !loads_finite(&L, n, model->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    mat6 Lb;
    st = mass_and_base_factor(model, state, M, &Lb);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates A;
    memset(&A, 0, sizeof(A));
    double b[MSD_MAX_DOF], wm[3];
    wheel_moment(model, state, &V, &L, wm);
    newton_euler(model, &K, state->theta, &V, &A, &L, wm, b);
    double ab[6];
    for (int i = 0; i < 6; ++i) {
        double s = b[i];
        for (int j = 0; j < n; ++j) {
            s += M[i * dof + 6 + j] * thetaddot[j];
        }
        ab[i] = -s;
    }
    chol6_solve(&Lb, ab);
    double tau[MSD_MAX_LINKS];
    for (int i = 0; i < n; ++i) {
        double s = b[6 + i];
        for (int j = 0; j < 6; ++j) {
            s += M[(6 + i) * dof + j] * ab[j];
        }
        for (int j = 0; j < n; ++j) {
            s += M[(6 + i) * dof + 6 + j] * thetaddot[j];
        }
        tau[i] = s;
    }
    if (!all_finite(ab, 6) || !all_finite(tau, n)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(base_accel, ab, sizeof(ab));
    if (n > 0) {
        memcpy(u, tau, (size_t)n * sizeof(double));
    }
    return MSD_OK;
}

/* ---- analytic dM/dtheta_k: spatial vectors about O_0 in base components ----
 * Motion vectors s = [w; v] (v: velocity of the body point at O_0), forces [n; f]. Columns
 * of V: v_0 -> [0; e_j], w_0 -> [e_j; 0], joint j -> [a_j; r_j x a_j]. With the composite
 * spatial inertia Ic_m of bodies m..n, M_ab = s_a . Ic_max(b(a), b(b)) s_b (b() = body of a
 * column). Joint k turns the joint columns j > k and bodies i >= k:
 *     ds_a = s_k x s_a (j > k),   dIc_m = (s_k x*) Ic_m' - Ic_m' (s_k x),  m' = max(m, k). */


/* crm(s) = [w^ 0; v^ w^] */
static void spatial_crm(const double s[6], mat6 *Xm)
{
    memset(Xm, 0, sizeof(*Xm));
    double(*X)[6] = Xm->m;
    const double *w = s, *v = s + 3;
    const double wx[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}};
    const double vx[3][3] = {{0.0, -v[2], v[1]}, {v[2], 0.0, -v[0]}, {-v[1], v[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            X[i][j] = wx[i][j];
            X[3 + i][3 + j] = wx[i][j];
            X[3 + i][j] = vx[i][j];
        }
    }
}

static void sp_mul_v(double out[6], const mat6 *A, const double x[6])
{
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int j = 0; j < 6; ++j) {
            s += A->m[i][j] * x[j];
        }
        out[i] = s;
    }
}

static double sp_dot(const double a[6], const double b[6])
{
    double s = 0.0;
    for (int i = 0; i < 6; ++i) {
        s += a[i] * b[i];
    }
    return s;
}

typedef struct spatial_model {
    int n, dof;
    double S[MSD_MAX_DOF][6];     /* columns of V as spatial motion vectors */
    mat6 Ic[MSD_MAX_LINKS + 1];    /* composite spatial inertia of bodies m..n about O_0 */
} spatial_model;

static int column_body(int a)
{
    return a < 6 ? 0 : a - 5;
}

static msd_status spatial_setup(const msd_model *model, const double *theta, spatial_model *sm)
{
    const msd_mat3 I3 = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    const double zero[3] = {0.0, 0.0, 0.0};
    msd_kinematics K; /* base-relative: R_0 = 1, r_0 = 0 */
    const msd_status st = chain_positions(model, theta, &I3, zero, &K);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n;
    sm->n = n;
    sm->dof = 6 + n;
    memset(sm->S, 0, sizeof(sm->S));
    for (int j = 0; j < 3; ++j) {
        sm->S[j][3 + j] = 1.0;
        sm->S[3 + j][j] = 1.0;
    }
    for (int k = 1; k <= n; ++k) {
        double m[3];
        v3_cross(m, K.r[k], K.axis[k]);
        for (int i = 0; i < 3; ++i) {
            sm->S[5 + k][i] = K.axis[k][i];
            sm->S[5 + k][3 + i] = m[i];
        }
    }
    /* body inertias about O_0: [[I_c - m c^ c^, m c^], [-m c^, m 1]], inward sums */
    for (int k = n; k >= 0; --k) {
        const msd_body *bd = k == 0 ? &model->base : &model->link[k - 1].body;
        double c[3], Ic[3][3];
        msd_mat3 RI, In;
        memcpy(In.m, bd->inertia, sizeof(In.m));
        m3_mul_v(c, &K.R[k], bd->com);
        for (int i = 0; i < 3; ++i) {
            c[i] += K.r[k][i];
        }
        m3_mul(&RI, &K.R[k], &In);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                Ic[i][j] = RI.m[i][0] * K.R[k].m[j][0] + RI.m[i][1] * K.R[k].m[j][1] +
                           RI.m[i][2] * K.R[k].m[j][2];
            }
        }
        const double m = bd->mass;
        const double cx[3][3] = {{0.0, -c[2], c[1]}, {c[2], 0.0, -c[0]}, {-c[1], c[0], 0.0}};
        double B[6][6];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                const double cc = cx[i][0] * cx[0][j] + cx[i][1] * cx[1][j] + cx[i][2] * cx[2][j];
                B[i][j] = Ic[i][j] - m * cc;
                B[i][3 + j] = m * cx[i][j];
                B[3 + i][j] = -m * cx[i][j];
                B[3 + i][3 + j] = i == j ? m : 0.0;
            }
        }
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                sm->Ic[k].m[i][j] = B[i][j] + (k < n ? sm->Ic[k + 1].m[i][j] : 0.0);
            }
        }
    }
    return MSD_OK;
}

/* dM/dtheta_k into dM (row-major dof x dof) */
static void spatial_dM(const spatial_model *sm, int k, double *dM)
{
    const int dof = sm->dof, n = sm->n;
    mat6 X, D[MSD_MAX_LINKS + 1];
    spatial_crm(sm->S[5 + k], &X);
    /* D_m = -X^T Ic_m' - Ic_m' X (s x* = -(s x)^T) */
    for (int m = 0; m <= n; ++m) {
        const int mm = m > k ? m : k;
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                double s = 0.0;
                for (int l = 0; l < 6; ++l) {
                    s -= X.m[l][i] * sm->Ic[mm].m[l][j] + sm->Ic[mm].m[i][l] * X.m[l][j];
                }
                D[m].m[i][j] = s;
            }
        }
    }
    double dS[MSD_MAX_DOF][6];
    for (int a = 0; a < dof; ++a) {
        if (column_body(a) > k) {
            sp_mul_v(dS[a], &X, sm->S[a]);
        } else {
            memset(dS[a], 0, sizeof(dS[a]));
        }
    }
    for (int a = 0; a < dof; ++a) {
        for (int b = a; b < dof; ++b) {
            const int ba = column_body(a), bb = column_body(b);
            const int m = ba > bb ? ba : bb;
            double IS[6], DS[6], IdS[6];
            sp_mul_v(IS, &sm->Ic[m], sm->S[b]);
            sp_mul_v(DS, &D[m], sm->S[b]);
            sp_mul_v(IdS, &sm->Ic[m], dS[b]);
            const double v = sp_dot(dS[a], IS) + sp_dot(sm->S[a], DS) + sp_dot(sm->S[a], IdS);
            dM[a * dof + b] = v;
            dM[b * dof + a] = v;
        }
    }
}

msd_status msd_mass_matrix_derivative(const msd_model *model, const msd_state *state, int k,
                                      double *dM)
{
    double r0[3];
    msd_status st = check_state(model, state, r0);
    if (st != MSD_OK) {
        return st;
    }
    if (dM == NULL) {
        return MSD_ERR_NULL;
    }
    if (k < 1 || k > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    spatial_model sm;
    st = spatial_setup(model, state->theta, &sm);
    if (st != MSD_OK) {
        return st;
    }
    double out[MSD_MAX_DOF * MSD_MAX_DOF];
    spatial_dM(&sm, k, out);
    const int dof = sm.dof;
    if (!all_finite(out, dof * dof)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(dM, out, (size_t)(dof * dof) * sizeof(double));
    return MSD_OK;
}

/* C = 1/2 Mdot + 1/2 (Y - Y^T) + S (msd_robotics.h Eq. 3): Y(:, 5+j) = dM/dtheta_j V. */
msd_status msd_coriolis_matrix(const msd_model *model, const msd_state *state, double *C,
                               double *Mdot)
{
    double r0[3];
    msd_status st = check_state(model, state, r0);
    if (st != MSD_OK) {
        return st;
    }
    if (C == NULL) {
        return MSD_ERR_NULL;
    }
    msd_rates R;
    st = msd_rates_get(model, state, NULL, &R);
    if (st != MSD_OK) {
        return st;
    }
    msd_state paper = *state;
    st = msd_state_convert(model, &paper, MSD_FORM_PAPER);
    if (st != MSD_OK) {
        return st;
    }
    spatial_model sm;
    st = spatial_setup(model, state->theta, &sm);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, dof = sm.dof;
    double V[MSD_MAX_DOF];
    for (int i = 0; i < 3; ++i) {
        V[i] = R.v_base[i];
        V[3 + i] = R.w_base[i];
    }
    for (int j = 0; j < n; ++j) {
        V[6 + j] = R.thetadot[j];
    }
    double md[MSD_MAX_DOF * MSD_MAX_DOF], dM[MSD_MAX_DOF * MSD_MAX_DOF];
    double Y[MSD_MAX_DOF][MSD_MAX_DOF];
    memset(md, 0, sizeof(md));
    memset(Y, 0, sizeof(Y));
    for (int k = 1; k <= n; ++k) {
        spatial_dM(&sm, k, dM);
        for (int i = 0; i < dof; ++i) {
            double s = 0.0;
            for (int j = 0; j < dof; ++j) {
                md[i * dof + j] += dM[i * dof + j] * V[5 + k];
                s += dM[i * dof + j] * V[j];
            }
            Y[i][5 + k] = s;
        }
    }
    double out[MSD_MAX_DOF * MSD_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < dof; ++j) {
            out[i * dof + j] = 0.5 * md[i * dof + j] + 0.5 * (Y[i][j] - Y[j][i]);
        }
    }
    /* moving-frame terms: S = [0 -P^; -P^ -H^] on the base block; H_0 is the state's, which
     * holds the wheels' axial momenta, so S V has their gyroscopic term w_0 x h_w */
    const double *P = paper.P0, *H = paper.H0;
    const double Px[3][3] = {{0.0, -P[2], P[1]}, {P[2], 0.0, -P[0]}, {-P[1], P[0], 0.0}};
    const double Hx[3][3] = {{0.0, -H[2], H[1]}, {H[2], 0.0, -H[0]}, {-H[1], H[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            out[i * dof + 3 + j] -= Px[i][j];
            out[(3 + i) * dof + j] -= Px[i][j];
            out[(3 + i) * dof + 3 + j] -= Hx[i][j];
        }
    }
    if (!all_finite(out, dof * dof) || !all_finite(md, dof * dof)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(C, out, (size_t)(dof * dof) * sizeof(double));
    if (Mdot != NULL) {
        memcpy(Mdot, md, (size_t)(dof * dof) * sizeof(double));
    }
    return MSD_OK;
}
