/* second_order.c - the second-order form M y'' + (D + G) y' + (K + N) y = h of the motion
 * about a steady motion (NEWEUL Eqs. 6 and 19; msd_second_order.h Eq. 4; docs/equations.md
 * section 13): the generalised accelerations y'' = F(y, y', u) of the rotational and internal
 * motion, with the translation separated, differenced at (0, 0, 0) and premultiplied by the
 * reduced mass matrix (NEWEUL Eq. 16), then split into symmetric and skew parts. */
#include "analysis.h"

#include <string.h>

/* The reference motion (msd_second_order.h Eq. 4): attitude, joint angles, Omega, and the
 * inertial total linear momentum and centre of mass that the separated translation keeps. */
typedef struct so_reference {
    const msd_model *m;
    const msd_loads *loads;
    double t;
    double q0[4];
    double theta0[MSD_MAX_LINKS];
    double omega[3];
    double P_inertial[3];
    double r_cm[3];
    double hw[MSD_MAX_WHEELS];
} so_reference;

/* q0 exp(phi^) as a quaternion (scalar first). */
static void quat_times_exp(const double q0[4], const double phi[3], double q[4])
{
    const double a = sqrt(v3_dot(phi, phi));
    const double c = cos(0.5 * a);
    const double s = a > 0.0 ? sin(0.5 * a) / a : 0.5;
    const double e[4] = {c, s * phi[0], s * phi[1], s * phi[2]};
    q4_mul(q, q0, e);
}

/* The PAPER state of (y, y') (the kinematics of msd_second_order.h Eq. 4: w_0 = Omega + Omega x
 * phi + phi') with the reference's total linear momentum (v_0 from P_0 = R^T P_I, the first
 * rows of M V), centre of mass and wheel momenta; w holds the factorised mass matrix at its
 * joint angles and V its generalised velocity. */
static msd_status so_state(const so_reference *ref, const double *y, const double *yd,
                           msd_work *w, double *V, msd_state *s)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n;
    double q[4], theta[MSD_MAX_LINKS] = {0.0};
    quat_times_exp(ref->q0, y, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = ref->theta0[k] + y[3 + k];
    }
    msd_status st = msd_factor_mass_matrix(m, theta, w);
    if (st != MSD_OK) {
        return st;
    }
    v3_cross(&V[3], ref->omega, y);
    for (int i = 0; i < 3; ++i) {
        V[3 + i] += ref->omega[i] + yd[i];
    }
    for (int k = 0; k < n; ++k) {
        V[6 + k] = yd[3 + k];
    }
    msd_mat3 R;
    msd_quat_to_matrix_any(q, &R);
    const double mass = m->mass_composite[0];
    double P0[3];
    m3t_mul_v(P0, &R, ref->P_inertial);
    for (int i = 0; i < 3; ++i) {
        double sum = P0[i];
        for (int j = 3; j < dof; ++j) {
            sum -= w->M[i][j] * V[j];
        }
        V[i] = sum / mass;
    }
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    memcpy(rates.v_base, &V[0], sizeof(rates.v_base));
    memcpy(rates.w_base, &V[3], sizeof(rates.w_base));
    for (int k = 0; k < n; ++k) {
        rates.thetadot[k] = V[6 + k];
    }
    /* the wheels keep their axial momenta: Omega_i = h_i / J_i - a_i . w_0 */
    for (int i = 0; i < m->n_wheels; ++i) {
        rates.wheel_rate[i] = ref->hw[i] / m->wheel_inertia[i] - v3_dot(m->wheel_axis[i], &V[3]);
    }
    /* O_0 such that the centre of mass is the reference's: r_0 = r_cm - R C_0 / m */
    double r0[3];
    m3_mul_v(r0, &R, w->C[0]);
    for (int i = 0; i < 3; ++i) {
        r0[i] = ref->r_cm[i] - r0[i] / mass;
    }
    st = msd_state_set(m, r0, q, theta, &rates, ref->t, s);
    if (st == MSD_OK) {
        st = msd_state_convert(m, s, MSD_FORM_PAPER);
    }
    return st;
}

/* y'' = F(y, y', u) of the separated rotational and internal motion (f = 3 + n): the state of
 * (y, y'), its momentum derivative p' under the loads changed by du (msd_linearize's inputs,
 * n + 6), Vdot = M^-1 (p' - Mdot V), and phi'' = dw_0/dt - Omega x phi'. */
static msd_status so_accel(const so_reference *ref, const double *y, const double *yd,
                           const double *du, double *ydd)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n;
    msd_work w;
    msd_state s;
    double V[MSD_MAX_DOF] = {0.0};
    msd_status st = so_state(ref, y, yd, &w, V, &s);
    if (st != MSD_OK) {
        return st;
    }
    msd_loads l = *ref->loads;
    for (int k = 0; k < n; ++k) {
        l.u[k] += du[k];
    }
    for (int i = 0; i < 3; ++i) {
        l.force[0][i] += du[n + i];
        l.moment[0][i] += du[n + 3 + i];
    }
    msd_work we;
    msd_state d;
    memset(&d, 0, sizeof(d));
    st = msd_eval(m, &s, &l, &we, &d);
    for (int i = 0; i < m->n_wheels && st == MSD_OK; ++i) {
        if (d.hw[i] != 0.0) {
            st = MSD_ERR_UNSUPPORTED; /* wheel friction or torque: h_i is no constant */
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    double b[MSD_MAX_DOF], Vd[MSD_MAX_DOF];
    for (int i = 0; i < 3; ++i) {
        b[i] = d.P0[i];
        b[3 + i] = d.H0[i];
    }
    for (int k = 0; k < n; ++k) {
        b[6 + k] = d.Ha[k];
    }
    /* b = p' - Mdot V, Mdot = sum_k dM/dtheta_k thetadot_k over the joints that move (in most
     * columns none, in the joint-rate ones one) */
    for (int k = 0; k < n && st == MSD_OK; ++k) {
        if (V[6 + k] == 0.0) {
            continue;
        }
        double dM[MSD_MAX_DOF * MSD_MAX_DOF];
        st = msd_mass_matrix_derivative(m, &s, k + 1, dM);
        for (int i = 0; i < dof && st == MSD_OK; ++i) {
            double x = 0.0;
            for (int j = 0; j < dof; ++j) {
                x += dM[i * dof + j] * V[j];
            }
            b[i] -= V[6 + k] * x;
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_stage_solve(m, &w, b, Vd);
    double oxd[3];
    v3_cross(oxd, ref->omega, yd);
    for (int i = 0; i < 3; ++i) {
        ydd[i] = Vd[3 + i] - oxd[i];
    }
    for (int k = 0; k < n; ++k) {
        ydd[3 + k] = Vd[6 + k];
    }
    return MSD_OK;
}

/* F at z = offset e_j (z = [y; y'; du]): the function of one column */
typedef struct so_column_fn {
    const so_reference *ref;
    int f, j;
    double z[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS];
} so_column_fn;

static msd_status so_column_eval(void *ctx, double offset, double *F)
{
    so_column_fn *c = ctx;
    const double *zd = c->z + c->f, *zu = zd + c->f; /* y' and du within z */
    c->z[c->j] = offset;
    return so_accel(c->ref, c->z, zd, zu, F);
}

/* d F / d z_j at z = 0 for one of the 2 f + nu scalars z = [y; y'; du] (src/difference.c). */
static msd_status so_column(const so_reference *ref, int f, int j, double h, double *col)
{
    so_column_fn c;
    memset(&c, 0, sizeof(c));
    c.ref = ref;
    c.f = f;
    c.j = j;
    return msd_difference_column(so_column_eval, &c, h, f, col);
}

/* F0 = F(0) and the columns J[j] = dF/dz_j of F_y, F_y' and F_u (z = [y; y'; du]). Steps:
 * 1e-3 rad for y and 3e-3 (1 + |Omega|) rad/s for y' (where fourth-order truncation and
 * round-off balance, measured against the independent oracle of
 * tests/system/test_second_order_oracle.c), 1 + |u0| for the inputs (the accelerations are affine in
 * them: no truncation error at any step). */
static msd_status so_jacobian(const so_reference *ref,
                              double J[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS][MSD_SO_MAX],
                              double F0[MSD_SO_MAX])
{
    const msd_loads *l = ref->loads;
    static const double STEP = 1e-3;
    const int n = ref->m->n, f = 3 + n, nu = 6 + n;
    const double wn = sqrt(v3_dot(ref->omega, ref->omega));
    const double z0[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS] = {0.0};
    const double *zd = z0 + f, *zu = zd + f;
    memset(J, 0, sizeof(double) * (size_t)(2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS) * MSD_SO_MAX);
    msd_status st = so_accel(ref, z0, zd, zu, F0);
    for (int j = 0; j < 2 * f + nu && st == MSD_OK; ++j) {
        double h = STEP;
        if (j >= f && j < 2 * f) {
            h = 3.0 * STEP * (1.0 + wn);
        } else if (j >= 2 * f) {
            const int i = j - 2 * f;
            const double u0 = i < n       ? l->u[i]
                              : i < n + 3 ? l->force[0][i - n]
                                          : l->moment[0][i - n - 3];
            h = 1.0 + fabs(u0);
        }
        st = so_column(ref, f, j, h, J[j]);
    }
    return st;
}

/* Every entry of the form finite. */
static int so_finite(const msd_second_order *so)
{
    for (int i = 0; i < so->f; ++i) {
        if (!isfinite(so->h0[i])) {
            return 0;
        }
        for (int j = 0; j < so->f; ++j) {
            if (!isfinite(so->M[i][j]) || !isfinite(so->D[i][j]) || !isfinite(so->G[i][j]) ||
                !isfinite(so->K[i][j]) || !isfinite(so->N[i][j])) {
                return 0;
            }
        }
        for (int j = 0; j < so->nu; ++j) {
            if (!isfinite(so->H[i][j])) {
                return 0;
            }
        }
    }
    return 1;
}

/* The reference motion of a state; MSD_ERR_NOT_STEADY when its joints move. */
static msd_status so_setup(const msd_model *model, const msd_state *state,
                           const msd_loads *loads, so_reference *ref)
{
    msd_state paper = *state;
    msd_status st = msd_state_convert(model, &paper, MSD_FORM_PAPER);
    msd_rates rates;
    msd_work w;
    if (st == MSD_OK) {
        st = msd_rates_get(model, &paper, &w, &rates);
    }
    /* the composite first moment C_0 below: formed by the factorisation (the articulated rate
     * path of msd_rates_get does not form it) */
    if (st == MSD_OK) {
        st = msd_factor_mass_matrix(model, paper.theta, &w);
    }
    if (st != MSD_OK) {
        return st;
    }
    const double wn = sqrt(v3_dot(rates.w_base, rates.w_base));
    for (int k = 0; k < model->n; ++k) {
        if (!(fabs(rates.thetadot[k]) <= 1e-9 * (1.0 + wn))) {
            return MSD_ERR_NOT_STEADY;
        }
    }
    memset(ref, 0, sizeof(*ref));
    ref->m = model;
    ref->loads = loads;
    ref->t = paper.t;
    memcpy(ref->q0, paper.q_base, sizeof(ref->q0));
    memcpy(ref->theta0, paper.theta, sizeof(double) * (size_t)model->n);
    memcpy(ref->hw, paper.hw, sizeof(ref->hw));
    v3_copy(ref->omega, rates.w_base);
    msd_mat3 R;
    msd_quat_to_matrix_any(paper.q_base, &R);
    m3_mul_v(ref->P_inertial, &R, paper.P0);
    m3_mul_v(ref->r_cm, &R, w.C[0]);
    for (int i = 0; i < 3; ++i) {
        ref->r_cm[i] = paper.r_inertial[i] + ref->r_cm[i] / model->mass_composite[0];
    }
    return MSD_OK;
}

/* The form from the mass matrix at the reference (w) and F's columns: the reduced M, then
 * C = -M F_y', K = -M F_y, H = M F_u, h0 = M F0 split into symmetric and skew parts. */
static void so_assemble(const msd_model *model, const msd_work *w,
                        const double (*J)[MSD_SO_MAX], const double *F0, msd_second_order *out)
{
    const int n = model->n, f = 3 + n, nu = 6 + n;
    msd_second_order so;
    memset(&so, 0, sizeof(so));
    so.f = f;
    so.nu = nu;
    /* reduced mass matrix (NEWEUL Eq. 16): the Schur complement of the translational block m 1 */
    const double mass = model->mass_composite[0];
    for (int i = 0; i < f; ++i) {
        for (int j = 0; j < f; ++j) {
            double s = w->M[3 + i][3 + j];
            for (int a = 0; a < 3; ++a) {
                s -= w->M[3 + i][a] * w->M[a][3 + j] / mass;
            }
            so.M[i][j] = s;
        }
    }
    /* M y'' = M (F0 + F_y y + F_y' y' + F_u u): C = -M F_y', K = -M F_y, H = M F_u, h0 = M F0 */
    double C[MSD_SO_MAX][MSD_SO_MAX], K[MSD_SO_MAX][MSD_SO_MAX];
    for (int i = 0; i < f; ++i) {
        double h0 = 0.0;
        for (int j = 0; j < f; ++j) {
            double c = 0.0, k = 0.0;
            for (int a = 0; a < f; ++a) {
                k -= so.M[i][a] * J[j][a];
                c -= so.M[i][a] * J[f + j][a];
            }
            C[i][j] = c;
            K[i][j] = k;
            h0 += so.M[i][j] * F0[j];
        }
        so.h0[i] = h0;
        for (int j = 0; j < nu; ++j) {
            double s = 0.0;
            for (int a = 0; a < f; ++a) {
                s += so.M[i][a] * J[2 * f + j][a];
            }
            so.H[i][j] = s;
        }
    }
    /* symmetric and skew parts (NEWEUL Eq. 6) */
    for (int i = 0; i < f; ++i) {
        for (int j = 0; j < f; ++j) {
            so.D[i][j] = 0.5 * (C[i][j] + C[j][i]);
            so.G[i][j] = 0.5 * (C[i][j] - C[j][i]);
            so.K[i][j] = 0.5 * (K[i][j] + K[j][i]);
            so.N[i][j] = 0.5 * (K[i][j] - K[j][i]);
        }
    }
    *out = so;
}

msd_status msd_second_order_form(const msd_model *model, const msd_state *state,
                                 const msd_loads *loads, msd_second_order *out)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && out == NULL) {
        st = MSD_ERR_NULL;
    }
    msd_loads l;
    if (loads != NULL) {
        l = *loads;
    } else {
        msd_loads_zero(&l);
    }
    so_reference ref;
    if (st == MSD_OK) {
        st = so_setup(model, state, &l, &ref);
    }
    if (st != MSD_OK) {
        return st;
    }
    double J[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS][MSD_SO_MAX];
    double F0[MSD_SO_MAX] = {0.0};
    st = so_jacobian(&ref, J, F0);
    msd_work w;
    if (st == MSD_OK) {
        st = msd_factor_mass_matrix(model, ref.theta0, &w);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_second_order so;
    so_assemble(model, &w, (const double(*)[MSD_SO_MAX])J, F0, &so);
    v3_copy(so.omega, ref.omega);
    if (!so_finite(&so)) {
        return MSD_ERR_NONFINITE;
    }
    *out = so;
    return MSD_OK;
}

/* A = [0 1; -M^-1 (K + N), -M^-1 (D + G)] of x = [y; y'], by a Cholesky factor of M. */
msd_status msd_second_order_eigenvalues(const msd_second_order *so, double *re, double *im)
{
    if (so == NULL || re == NULL || im == NULL) {
        return MSD_ERR_NULL;
    }
    const int f = so->f;
    if (f < 1 || f > MSD_SO_MAX) {
        return MSD_ERR_SIZE;
    }
    double L[MSD_SO_MAX][MSD_SO_MAX];
    memset(L, 0, sizeof(L));
    for (int j = 0; j < f; ++j) {
        double d = so->M[j][j];
        for (int k = 0; k < j; ++k) {
            d -= L[j][k] * L[j][k];
        }
        if (!(d > 0.0)) {
            return MSD_ERR_SINGULAR;
        }
        L[j][j] = sqrt(d);
        for (int i = j + 1; i < f; ++i) {
            double s = so->M[i][j];
            for (int k = 0; k < j; ++k) {
                s -= L[i][k] * L[j][k];
            }
            L[i][j] = s / L[j][j];
        }
    }
    double A[MSD_EIG_MAX * MSD_EIG_MAX];
    const int n = 2 * f;
    memset(A, 0, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < f; ++i) {
        A[i * n + f + i] = 1.0;
    }
    for (int col = 0; col < 2 * f; ++col) {
        /* column col of -M^-1 [K + N, D + G] by forward and back substitution */
        double x[MSD_SO_MAX];
        for (int i = 0; i < f; ++i) {
            x[i] = col < f ? -(so->K[i][col] + so->N[i][col])
                           : -(so->D[i][col - f] + so->G[i][col - f]);
        }
        for (int i = 0; i < f; ++i) {
            for (int k = 0; k < i; ++k) {
                x[i] -= L[i][k] * x[k];
            }
            x[i] /= L[i][i];
        }
        for (int i = f - 1; i >= 0; --i) {
            for (int k = i + 1; k < f; ++k) {
                x[i] -= L[k][i] * x[k];
            }
            x[i] /= L[i][i];
        }
        for (int i = 0; i < f; ++i) {
            A[(f + i) * n + col] = x[i];
        }
    }
    return msd_eigenvalues(A, n, n, re, im);
}
