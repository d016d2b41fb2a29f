/* second_order.c - the second-order form M y'' + (D + G) y' + (K + N) y = h of the motion
 * about a steady motion (NEWEUL Eqs. 6 and 19; msd_second_order.h Eq. 4; docs/equations.md
 * section 13): the generalised accelerations y'' = F(y, y', u) of the rotational and internal
 * motion, with the translation separated, differentiated at (0, 0, 0) through msd_linearize's
 * A and B at the reference state (a load callback's part alone differenced), premultiplied by
 * the reduced mass matrix (NEWEUL Eq. 16), then split into symmetric and skew parts. */
#include "analysis.h"

#include <float.h>
#include <string.h>

/* The reference motion (msd_second_order.h Eq. 4): attitude, joint angles, Omega, and the
 * inertial total linear momentum and centre of mass that the separated translation keeps.
 * The form does not depend on that momentum (Galilei: constant loads and the uniform field do
 * not see velocities), so the closed form is taken about the reference with none, where no
 * rate is recovered beside an orbital momentum (10^6 N s would cost 3 to 4 digits of K and N);
 * a load callback, which may see velocities, is evaluated at the true states. */
typedef struct so_reference {
    const msd_model *m;
    const msd_loads *loads;
    double t;
    double q0[4];
    double theta0[MSD_MAX_LINKS];
    double omega[3];
    double P_inertial[3]; /* the state's: what a load callback sees */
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
 * joint angles (factored: already there, y = 0) and V its generalised velocity. */
static msd_status so_state(const so_reference *ref, const double *y, const double *yd,
                           const double P_I[3], int factored, msd_work *w, double *V,
                           msd_state *s)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n;
    double q[4], theta[MSD_MAX_LINKS] = {0.0};
    quat_times_exp(ref->q0, y, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = ref->theta0[k] + y[3 + k];
    }
    msd_status st = factored ? MSD_OK : msd_factor_mass_matrix(m, theta, w);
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
    m3t_mul_v(P0, &R, P_I);
    for (int i = 0; i < 3; ++i) {
        double sum = P0[i];
        for (int j = 3; j < dof; ++j) {
            sum -= w->M[i][j] * V[j];
        }
        V[i] = sum / mass;
    }
    /* O_0 such that the centre of mass is the reference's: r_0 = r_cm - R C_0 / m */
    double r0[3];
    m3_mul_v(r0, &R, w->C[0]);
    for (int i = 0; i < 3; ++i) {
        r0[i] = ref->r_cm[i] - r0[i] / mass;
    }
    /* the PAPER state (msd_state_set's, with M already factored): p = M V, the wheels keeping
     * their axial momenta h_i in H_0 */
    msd_state x;
    memset(&x, 0, sizeof(x));
    x.t = ref->t;
    x.form = MSD_FORM_PAPER;
    v3_copy(x.r_inertial, r0);
    q4_normalise(x.q_base, q);
    memcpy(x.theta, theta, sizeof(double) * (size_t)n);
    double hsum[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < m->n_wheels; ++i) {
        x.hw[i] = ref->hw[i];
        v3_add_scaled(hsum, x.hw[i], m->wheel_axis[i]);
    }
    msd_form_state_momenta(m, w, V, hsum, &x);
    if (!msd_all_finite(x.P0, 3) || !msd_all_finite(x.H0, 3) || !msd_all_finite(x.Ha, n) ||
        !msd_all_finite(x.r_inertial, 3)) {
        return MSD_ERR_NONFINITE;
    }
    *s = x;
    return MSD_OK;
}

/* The reference state x0 = x(0, 0) and what the columns need at it: the closed form's
 * momentum rows in the rates' coordinates (msd_linearize_exact_rates, at the loads the
 * callback applies at x0 when there is one), the derivative f0, V and Vdot = M^-1 p' of the
 * reference (M is constant along it: thetadot = 0) and DPd[l] = M_,l Vdot. */
typedef struct so_linear {
    msd_work w; /* M factored at theta0 (so_setup) */
    msd_state s, deriv;
    msd_loads loads; /* the loads at x0: a callback's additions frozen in them */
    double V[MSD_MAX_DOF], Vd[MSD_MAX_DOF];
    double pd[MSD_MAX_DOF]; /* p' = [P_0'; H_0'; Ha'] (the wheels' h_i' are zero) */
    double DPd[1][MSD_MAX_LINKS][MSD_MAX_DOF];
    msd_rate_partials R;
    /* the joint controller as the only callback: its torques' partials at the true reference
     * (its part is B_u (tau_theta dtheta + tau_thetadot dthetadot), no evaluation per column) */
    const struct msd_control *ctl;
    double Tth[MSD_MAX_LINKS][MSD_MAX_LINKS], Trt[MSD_MAX_LINKS][MSD_MAX_LINKS];
    /* any other callback with its tangent (loads->tangent): the response of the momentum and
     * wheel rates at x0 to its loads' derivative along each column c of msd_linearize's x and u
     * at the true reference (Gx[c], x order; given[c] = 0 where the tangent gives none), and
     * what the true state adds to the tangent of x(z): its base momentum P0 = R^T P_I and
     * DPP[l] = M_,l [P0 / m; 0] */
    int tangents;
    int given[MSD_LIN_MAX_X + MSD_LIN_MAX_U];
    double Gx[MSD_LIN_MAX_X + MSD_LIN_MAX_U][MSD_MAX_DOF + MSD_MAX_WHEELS]; /* p', h' rows */
    double P0[3];
    double DPP[1][MSD_MAX_LINKS][MSD_MAX_DOF];
} so_linear;

/* What so_tangent_sink needs: the linearisation, the derivative at x0 and a workspace. */
typedef struct so_sink {
    const msd_model *m;
    so_linear *L;
    const double *f0;
    msd_work *w;
} so_sink;

/* Column c's derivative of the callback's loads (msd_callback_tangents), mapped once through
 * the momentum and wheel rates at x0 (Gx[c]; zero where dL is). */
static msd_status so_tangent_sink(void *ctx, int c, const double *dL, int given)
{
    so_sink *k = ctx;
    const int n = k->m->n;
    so_linear *L = k->L;
    memset(L->Gx[c], 0, sizeof(L->Gx[c]));
    L->given[c] = given;
    int zero = 1;
    for (int i = 0; i < MSD_LOAD_VECTOR_MAX; ++i) {
        zero &= dL[i] == 0.0;
    }
    if (!given || zero) {
        return MSD_OK;
    }
    double df[MSD_LIN_MAX_X];
    const msd_status st = msd_loads_response(k->m, &L->s, &L->loads, dL, k->f0, k->w, df);
    for (int r = 0; r < 6 + n && st == MSD_OK; ++r) { /* P_0, H_0, Ha */
        L->Gx[c][r] = df[r];
    }
    for (int i = 0; i < k->m->n_wheels && st == MSD_OK; ++i) {
        L->Gx[c][6 + n + i] = df[13 + 2 * n + i];
    }
    return st;
}

/* The callback's tangents at the true reference (truth, its rates), each mapped through the
 * momentum rates at x0 with the frozen loads (so_tangent_sink; zero derivatives cost nothing),
 * and the true state's base momentum and M_,l [P0 / m; 0] for so_tangent_column. */
static msd_status so_tangents(const so_reference *ref, const msd_state *truth,
                              const msd_rates *rates, so_linear *L, msd_work *w)
{
    const msd_model *m = ref->m;
    const int n = m->n, nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    double f0[MSD_LIN_MAX_X];
    double *e[MSD_LIN_MAX_X];
    msd_state d0 = L->deriv;
    const int count = msd_linear_state_entries(m, &d0, e);
    for (int i = 0; i < count; ++i) {
        f0[i] = *e[i];
    }
    so_sink k = {m, L, f0, w};
    msd_status st = msd_callback_tangents(m, truth, rates, ref->loads, nx + nu, so_tangent_sink,
                                          &k);
    v3_copy(L->P0, truth->P0);
    double uP[1][MSD_MAX_DOF] = {{0.0}};
    for (int i = 0; i < 3; ++i) {
        uP[0][i] = truth->P0[i] / m->mass_composite[0];
    }
    if (st == MSD_OK) {
        st = msd_mass_derivative_products(m, ref->theta0, 1, (const double(*)[MSD_MAX_DOF])uP,
                                          L->DPP);
    }
    return st;
}

static msd_status so_linearise(const so_reference *ref, so_linear *L)
{
    const msd_model *m = ref->m;
    const int n = m->n;
    const double zero[MSD_SO_MAX] = {0.0};
    memset(L->V, 0, sizeof(L->V));
    L->ctl = NULL;
    const double none[3] = {0.0, 0.0, 0.0};
    msd_status st = so_state(ref, zero, zero, none, 1, &L->w, L->V, &L->s);
    msd_work we;
    L->loads = *ref->loads;
    msd_state truth = L->s;
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    if (st == MSD_OK && ref->loads->callback != NULL) { /* its loads at the true reference */
        double Vt[MSD_MAX_DOF] = {0.0};
        st = so_state(ref, zero, zero, ref->P_inertial, 1, &L->w, Vt, &truth);
        if (st == MSD_OK) {
            st = msd_eval(m, &truth, ref->loads, &we, &L->deriv);
        }
        if (st == MSD_OK) {
            st = msd_work_loads(m, &we, &L->loads);
            rates = we.rates;
        }
        L->ctl = msd_controller_alone(ref->loads);
        if (st == MSD_OK && L->ctl != NULL) {
            st = msd_controller_partials(m, L->ctl, &truth, &rates, L->Tth, L->Trt);
        }
    }
    if (st == MSD_OK) {
        st = msd_linearize_exact_rates(m, &L->s, &L->loads, (const double(*)[MSD_MAX_DOF])L->w.M,
                                       &we, &L->R, &L->deriv);
    }
    L->tangents = st == MSD_OK && L->ctl == NULL && ref->loads->callback != NULL &&
                  ref->loads->tangent != NULL;
    if (L->tangents) {
        st = so_tangents(ref, &truth, &rates, L, &we); /* we: no longer needed */
    }
    for (int i = 0; i < m->n_wheels && st == MSD_OK; ++i) {
        if (L->deriv.hw[i] != 0.0 || m->wheel_friction[i] != 0.0) {
            st = MSD_ERR_UNSUPPORTED; /* wheel friction or torque: h_i is no constant */
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    double *pd = L->pd;
    memcpy(pd, L->deriv.P0, sizeof(L->deriv.P0));
    memcpy(pd + 3, L->deriv.H0, sizeof(L->deriv.H0));
    memcpy(pd + 6, L->deriv.Ha, sizeof(double) * (size_t)n);
    memset(L->Vd, 0, sizeof(L->Vd));
    msd_stage_solve(m, &L->w, pd, L->Vd);
    return msd_mass_derivative_products(m, ref->theta0, 1,
                                        (const double(*)[MSD_MAX_DOF])L->Vd, L->DPd);
}

/* One column of z = [y; y'; du]: the change of the generalised velocity dV and of q_base
 * (attitude columns only: turns), the angle moved (theta, -1 for none) and the input (in, -1
 * for none). r_inertial's change does not enter: without a callback the momentum rates do not
 * depend on it (PAPER form). */
typedef struct so_tangent {
    double dV[MSD_MAX_DOF];
    int nz[6], count; /* the entries of dV that may not be zero (at most 6) */
    double dq[4];
    int turns; /* dq is not zero */
    int theta, in;
} so_tangent;

/* The momentum rows of dx'/dz_j for one column: Gv dV + Gth_l + Gq dq + the input's unit. */
static void so_rates(const msd_model *m, const so_linear *L, const so_tangent *t, double *out)
{
    const int n = m->n, dof = 6 + n;
    const msd_rate_partials *R = &L->R;
    /* u_k in row 6 + k, F_0 in the P_0 rows, G_0 in the H_0 rows */
    const int in_row = t->in < 0 ? -1 : (t->in < n ? 6 + t->in : t->in - n);
    for (int r = 0; r < dof; ++r) {
        double x = 0.0;
        for (int i = 0; i < t->count; ++i) {
            x += R->Gv[t->nz[i]][r] * t->dV[t->nz[i]];
        }
        if (t->theta >= 0) {
            x += R->Gth[t->theta][r];
        }
        for (int i = 0; t->turns && i < 4; ++i) {
            x += R->Gq[i][r] * t->dq[i];
        }
        out[r] = x;
    }
    if (in_row >= 0) {
        out[in_row] += 1.0;
    }
    for (int i = 0; i < m->n_wheels; ++i) { /* h_i' stays zero (so_linearise) */
        out[dof + i] = 0.0;
    }
}

/* The tangent of column j of z = [phi (3); dtheta (n); phi' (3); dtheta' (n); du (n + 6)]
 * (docs/equations.md section 13): x(z) of so_state with the reference's inertial linear
 * momentum, centre of mass and wheel momenta, so
 *     dq = q0 (x) [0; dphi / 2],  dV_w = Omega x dphi + dphi',  dV_theta = dtheta',
 *     m dV_v = -dphi x P_0 - M_vw dV_w - M_vtheta dV_theta - (M_,l V)_v dtheta_l,
 * and the momenta change by M dV + M_,l V dtheta_l (in msd_linearize_exact_rates' Gv, Gth). */
static void so_column_tangent(const so_reference *ref, const so_linear *L, int j,
                              so_tangent *t)
{
    const msd_model *m = ref->m;
    const int f = 3 + m->n;
    const double mass = m->mass_composite[0];
    const msd_work *w = &L->w;
    memset(t, 0, sizeof(*t));
    t->theta = -1;
    t->in = -1;
    if (j >= 2 * f) {
        t->in = j - 2 * f;
        return;
    }
    static const int base[6] = {0, 1, 2, 3, 4, 5};
    memcpy(t->nz, base, sizeof(base));
    t->count = 3; /* dV_v; and dV_w (phi), or the one rate (phi', dtheta') */
    if (j < 3) { /* phi_j */
        t->count = 6;
        const double e[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
        const double half[3] = {0.5 * e[0], 0.5 * e[1], 0.5 * e[2]};
        double ow[3], eP[3];
        v3_cross(ow, ref->omega, e);
        v3_cross(eP, e, L->s.P0);
        for (int i = 0; i < 3; ++i) {
            t->dV[3 + i] = ow[i];
        }
        for (int i = 0; i < 3; ++i) {
            double x = -eP[i];
            for (int a = 0; a < 3; ++a) {
                x -= w->M[i][3 + a] * ow[a];
            }
            t->dV[i] = x / mass;
        }
        q4_mul_pure(t->dq, ref->q0, half);
        t->turns = 1;
        return;
    }
    if (j < f) { /* dtheta_l */
        const int l = j - 3;
        for (int i = 0; i < 3; ++i) {
            t->dV[i] = -L->R.DP[l][i] / mass;
        }
        t->theta = l;
        return;
    }
    const int c = 3 + (j - f); /* phi'_i (column 3 + i of V) or dtheta'_k (column 6 + k) */
    t->dV[c] = 1.0;
    t->nz[t->count++] = c;
    for (int i = 0; i < 3; ++i) {
        t->dV[i] = -w->M[i][c] / mass;
    }
}

/* A load callback's part of the momentum rates (and wheel momenta) at z = offset e_j: its
 * loads at x(z) (the true states, with the state's linear momentum), given the inputs u + du,
 * with du taken out again, applied at the reference state x0 (without it: the rates are
 * affine in the loads, with coefficients of the configuration alone). So its derivative is the
 * callback's part of dx'/dz_j: the rest is the closed form's at the loads frozen at x0. */
typedef struct so_callback_fn {
    const so_reference *ref;
    const so_linear *L;
    int j;
} so_callback_fn;

static void so_add_inputs(int n, const double *du, double sign, msd_loads *l)
{
    for (int k = 0; k < n; ++k) {
        l->u[k] += sign * du[k];
    }
    for (int i = 0; i < 3; ++i) {
        l->force[0][i] += sign * du[n + i];
        l->moment[0][i] += sign * du[n + 3 + i];
    }
}

static msd_status so_callback_eval(void *ctx, double offset, double *out)
{
    const so_callback_fn *c = ctx;
    const so_reference *ref = c->ref;
    const msd_model *m = ref->m;
    const int n = m->n, f = 3 + n;
    double z[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS] = {0.0};
    z[c->j] = offset;
    msd_work w;
    msd_state s, d;
    double V[MSD_MAX_DOF] = {0.0};
    const int zu = 2 * f; /* du within z */
    msd_status st = so_state(ref, z, &z[f], ref->P_inertial, 0, &w, V, &s);
    msd_loads l = *ref->loads, applied;
    so_add_inputs(n, &z[zu], 1.0, &l);
    if (st == MSD_OK) {
        st = msd_eval(m, &s, &l, &w, &d);
    }
    if (st == MSD_OK) {
        st = msd_work_loads(m, &w, &applied);
    }
    if (st == MSD_OK) {
        so_add_inputs(n, &z[zu], -1.0, &applied);
        st = msd_eval(m, &c->L->s, &applied, &w, &d);
    }
    if (st != MSD_OK) {
        return st;
    }
    memcpy(out, d.P0, sizeof(d.P0));
    memcpy(out + 3, d.H0, sizeof(d.H0));
    memcpy(out + 6, d.Ha, sizeof(double) * (size_t)n);
    memcpy(out + 6 + n, d.hw, sizeof(double) * (size_t)m->n_wheels);
    return MSD_OK;
}

/* The callback's part of column j by fourth-order differences (src/difference.c), steps
 * 1e-3 rad for y and 3e-3 (1 + |Omega|) rad/s for y' (where truncation and round-off of the
 * part balance, measured against tests/system/test_second_order_oracle.c), 1 + |u0| for the
 * inputs. */
static msd_status so_callback_column(const so_reference *ref, const so_linear *L, int j,
                                     double *col)
{
    const msd_loads *l = ref->loads;
    const int n = ref->m->n, f = 3 + n;
    double h = 1e-3;
    if (j >= f && j < 2 * f) {
        h = 3e-3 * (1.0 + sqrt(v3_dot(ref->omega, ref->omega)));
    } else if (j >= 2 * f) {
        const int i = j - 2 * f;
        const double u0 = i < n       ? l->u[i]
                          : i < n + 3 ? l->force[0][i - n]
                                      : l->moment[0][i - n - 3];
        h = 1.0 + fabs(u0);
    }
    const so_callback_fn c = {ref, L, j};
    return msd_difference_column(so_callback_eval, (void *)&c, h, 6 + n + ref->m->n_wheels,
                                 col);
}

/* The callback's part of column j from its tangents (so_tangents): with dx the tangent of the
 * true state x(z) along z_j (so_state with the state's P_I: the reference's dV and dq, and
 *     dp = M dV + (M_,l V + DPP_l) dtheta_l + M[:, v] dP_0 / m,  dP_0 = -dphi x P_0,
 *     dr = -R (dphi x C_0 + M_v,theta_l dtheta_l) / m   (O_0 keeping the centre of mass),
 * dtheta = e_l), g = sum_c Gx[c] dx_c (+ the input's own column). MSD_ERR_UNSUPPORTED when a
 * column with dx_c != 0 has no tangent (then the whole column is differenced). */
static msd_status so_tangent_column(const so_reference *ref, const so_linear *L, int j,
                                    const so_tangent *t, double *g)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n, nx = 13 + 2 * n + m->n_wheels, f = 3 + n;
    const double mass = m->mass_composite[0];
    const msd_work *w = &L->w;
    double dx[MSD_LIN_MAX_X + MSD_LIN_MAX_U] = {0.0};
    double dP0[3] = {0.0, 0.0, 0.0}, dC[3] = {0.0, 0.0, 0.0};
    if (j < 3) { /* phi_j */
        const double e3[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
        v3_cross(dP0, L->P0, e3); /* -e x P_0 */
        v3_cross(dC, e3, w->C[0]);
    }
    v3_copy(dx, dP0); /* P_0 = R^T P_I exactly (so_state): its change, with no residue */
    for (int r = 3; r < dof && j < 2 * f; ++r) { /* dH_0, dHa */
        double x = 0.0;
        for (int i = 0; i < t->count; ++i) {
            x += w->M[r][t->nz[i]] * t->dV[t->nz[i]];
        }
        for (int i = 0; i < 3; ++i) {
            x += w->M[r][i] * dP0[i] / mass;
        }
        if (t->theta >= 0) {
            x += L->R.DP[t->theta][r] + L->DPP[0][t->theta][r];
        }
        dx[r] = x;
    }
    if (t->theta >= 0) {
        for (int i = 0; i < 3; ++i) {
            dC[i] = w->M[i][6 + t->theta];
        }
        dx[13 + n + t->theta] = 1.0;
    }
    double Rq[3];
    msd_mat3 R;
    msd_quat_to_matrix_any(ref->q0, &R);
    m3_mul_v(Rq, &R, dC);
    for (int i = 0; i < 3; ++i) {
        dx[6 + n + i] = -Rq[i] / mass;
    }
    for (int i = 0; t->turns && i < 4; ++i) {
        dx[9 + n + i] = t->dq[i];
    }
    if (t->in >= 0) {
        dx[nx + t->in] = 1.0;
    }
    for (int r = 0; r < dof + m->n_wheels; ++r) {
        g[r] = 0.0;
    }
    for (int c = 0; c < nx + 6 + n + m->n_wheels; ++c) {
        if (dx[c] == 0.0) {
            continue;
        }
        if (!L->given[c]) {
            return MSD_ERR_UNSUPPORTED;
        }
        const double *G = L->Gx[c];
        for (int r = 0; r < dof + m->n_wheels; ++r) { /* P_0, H_0, Ha, then h' */
            g[r] += G[r] * dx[c];
        }
    }
    return MSD_OK;
}

/* b of column j (dof entries, then the wheels'): dp' (the closed form's, and a callback's
 * part), less the change of Mdot V; MSD_ERR_UNSUPPORTED when a wheel momentum would change. */
MSD_KERNEL msd_status so_column_b(const so_reference *ref, const so_linear *L, int j, double *b)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n, f = 3 + n;
    so_tangent t;
    so_column_tangent(ref, L, j, &t);
    so_rates(m, L, &t, b);
    if (L->ctl != NULL) { /* the joint torques' rows: tau_theta dtheta + tau_thetadot dV_theta */
        for (int i = 0; i < n; ++i) {
            double x = t.theta >= 0 ? L->Tth[i][t.theta] : 0.0;
            for (int k = 0; k < n; ++k) {
                x += L->Trt[i][k] * t.dV[6 + k];
            }
            b[6 + i] += x;
        }
    } else if (ref->loads->callback != NULL) {
        double g[MSD_DIFF_MAX];
        msd_status st = L->tangents ? so_tangent_column(ref, L, j, &t, g) : MSD_ERR_UNSUPPORTED;
        if (st == MSD_ERR_UNSUPPORTED) {
            st = so_callback_column(ref, L, j, g);
        }
        if (st != MSD_OK) {
            return st;
        }
        for (int r = 0; r < dof + m->n_wheels; ++r) {
            b[r] += g[r];
        }
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        if (b[dof + i] != 0.0) {
            return MSD_ERR_UNSUPPORTED; /* a wheel momentum that the motion would change */
        }
    }
    const double *dMV = j >= 3 && j < f           ? L->DPd[0][j - 3]   /* M_,l Vdot */
                        : j >= f + 3 && j < 2 * f ? L->R.DP[j - f - 3] /* M_,k V */
                                                  : NULL;
    for (int a = 0; dMV != NULL && a < dof; ++a) {
        b[a] -= dMV[a];
    }
    return MSD_OK;
}

/* The columns MF[j] = M_r dF/dz_j of F(y, y', u) = y'' (z = [y; y'; du]; M_r the reduced mass
 * matrix) and h0 = M_r F(0), from the closed form's partials at the reference state
 * (docs/equations.md section 13): with b = dp' - M_,l Vdot dtheta_l - M_,k V dtheta'_k (the
 * change of p' - Mdot V), the rows of M^-1 b below the translation times M_r are b_r - M_rv
 * b_v / m, and phi'' = dw_0/dt - Omega x phi' adds -M_r[:, phi] (Omega x dphi').
 * MSD_ERR_UNSUPPORTED when a wheel momentum would change. */
static msd_status so_form_columns(const so_reference *ref, const so_linear *L,
                                  const double (*Mr)[MSD_SO_MAX],
                                  double (*MF)[MSD_SO_MAX], double *h0)
{
    const msd_model *m = ref->m;
    const int n = m->n, f = 3 + n, nu = 6 + n;
    const double mass = m->mass_composite[0];
    const msd_work *w = &L->w;
    const double pm[3] = {L->pd[0] / mass, L->pd[1] / mass, L->pd[2] / mass};
    for (int i = 0; i < f; ++i) {
        double x = L->pd[3 + i];
        for (int a = 0; a < 3; ++a) {
            x -= w->M[3 + i][a] * pm[a];
        }
        h0[i] = x;
    }
    for (int j = 0; j < 2 * f + nu; ++j) {
        double b[MSD_MAX_DOF + MSD_MAX_WHEELS];
        const msd_status st = so_column_b(ref, L, j, b); /* sets dof + wheels entries */
        if (st != MSD_OK) {
            return st;
        }
        const double bm[3] = {b[0] / mass, b[1] / mass, b[2] / mass};
        for (int i = 0; i < f; ++i) {
            MF[j][i] = b[3 + i] - (w->M[3 + i][0] * bm[0] + w->M[3 + i][1] * bm[1] +
                                   w->M[3 + i][2] * bm[2]);
        }
        if (j >= f && j < f + 3) { /* phi' */
            const double e[3] = {j == f ? 1.0 : 0.0, j == f + 1 ? 1.0 : 0.0,
                                 j == f + 2 ? 1.0 : 0.0};
            double ow[3];
            v3_cross(ow, ref->omega, e);
            for (int i = 0; i < f; ++i) {
                MF[j][i] -= Mr[i][0] * ow[0] + Mr[i][1] * ow[1] + Mr[i][2] * ow[2];
            }
        }
    }
    return MSD_OK;
}

/* Every number the form is made of finite: M_r, the columns M_r F_z and h0 (the form's
 * entries are then finite too: 0.5 a + 0.5 b cannot overflow). */
static int so_finite(int n, const double (*Mr)[MSD_SO_MAX], const double (*MF)[MSD_SO_MAX],
                     const double *h0)
{
    const int f = 3 + n, cols = 2 * f + 6 + n;
    int ok = msd_all_finite(h0, f);
    for (int i = 0; i < f && ok; ++i) {
        ok = msd_all_finite(Mr[i], f);
    }
    for (int j = 0; j < cols && ok; ++j) {
        ok = msd_all_finite(MF[j], f);
    }
    return ok;
}

/* The reference motion of a state, and in w the mass matrix factored at its angles;
 * MSD_ERR_NOT_STEADY when its joints move. */
static msd_status so_setup(const msd_model *model, const msd_state *state,
                           const msd_loads *loads, so_reference *ref, msd_work *wf)
{
    msd_state paper = *state;
    msd_status st = msd_state_convert(model, &paper, MSD_FORM_PAPER);
    msd_rates rates;
    msd_work *w = wf;
    if (st == MSD_OK) { /* Omega: the bits of msd_rates_get */
        st = msd_rates_get(model, &paper, w, &rates);
    }
    /* M factored for the tangents and C_0 below: the Cholesky rate path leaves it so */
    if (st == MSD_OK && model->rates_method == MSD_RATES_ARTICULATED) {
        st = msd_factor_mass_matrix(model, paper.theta, w);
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
    m3_mul_v(ref->r_cm, &R, w->C[0]);
    for (int i = 0; i < 3; ++i) {
        ref->r_cm[i] = paper.r_inertial[i] + ref->r_cm[i] / model->mass_composite[0];
    }
    return MSD_OK;
}

/* The reduced mass matrix (NEWEUL Eq. 16): the Schur complement of the translational block
 * m 1 of M at the reference, symmetric bit for bit. */
static void so_reduced_mass(const msd_model *model, const msd_work *w,
                            double (*Mr)[MSD_SO_MAX])
{
    const int f = 3 + model->n;
    const double mass = model->mass_composite[0];
    double Mm[3][MSD_SO_MAX]; /* the translational rows over the mass */
    int normal = 1;           /* no quotient underflowed (else the product is divided) */
    for (int a = 0; a < 3; ++a) {
        for (int j = 0; j < f; ++j) {
            const double x = w->M[a][3 + j];
            Mm[a][j] = x / mass;
            normal &= x == 0.0 || fabs(Mm[a][j]) >= DBL_MIN;
        }
    }
    for (int i = 0; i < f; ++i) { /* the upper triangle, mirrored: exactly symmetric */
        for (int j = i; j < f; ++j) {
            double s = w->M[3 + i][3 + j];
            for (int a = 0; a < 3; ++a) {
                s -= normal ? w->M[3 + i][a] * Mm[a][j]
                            : w->M[3 + i][a] * w->M[a][3 + j] / mass;
            }
            Mr[i][j] = s;
            Mr[j][i] = s;
        }
    }
}

/* The form from M_r F's columns (so_form_columns): K = -M_r F_y, C = -M_r F_y', H = M_r F_u,
 * D, G and K, N the symmetric and skew parts of C and K (NEWEUL Eq. 6), exactly symmetric
 * and skew (0.5 a + 0.5 b: a sum in either order is the same double). */
static void so_assemble(int n, const double (*MF)[MSD_SO_MAX], msd_second_order *so)
{
    const int f = 3 + n, nu = 6 + n;
    for (int i = 0; i < f; ++i) {
        for (int j = 0; j < nu; ++j) {
            so->H[i][j] = MF[2 * f + j][i];
        }
        for (int j = 0; j < f; ++j) {
            const double cij = -MF[f + j][i], cji = -MF[f + i][j];
            const double kij = -MF[j][i], kji = -MF[i][j];
            so->D[i][j] = 0.5 * cij + 0.5 * cji;
            so->G[i][j] = 0.5 * cij - 0.5 * cji;
            so->K[i][j] = 0.5 * kij + 0.5 * kji;
            so->N[i][j] = 0.5 * kij - 0.5 * kji;
        }
    }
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
    so_linear L;
    if (st == MSD_OK) {
        st = so_setup(model, state, &l, &ref, &L.w);
    }
    if (st == MSD_OK) {
        st = so_linearise(&ref, &L);
    }
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, f = 3 + n;
    double Mr[MSD_SO_MAX][MSD_SO_MAX] = {{0.0}}, h0[MSD_SO_MAX];
    double MF[2 * MSD_SO_MAX + 6 + MSD_MAX_LINKS][MSD_SO_MAX];
    so_reduced_mass(model, &L.w, Mr);
    st = so_form_columns(&ref, &L, (const double(*)[MSD_SO_MAX])Mr, MF, h0);
    if (st == MSD_OK && !so_finite(n, (const double(*)[MSD_SO_MAX])Mr,
                                   (const double(*)[MSD_SO_MAX])MF, h0)) {
        st = MSD_ERR_NONFINITE;
    }
    if (st != MSD_OK) {
        return st;
    }
    memset(out, 0, sizeof(*out)); /* nothing fails from here: out written on success only */
    out->f = f;
    out->nu = 6 + n;
    v3_copy(out->omega, ref.omega);
    for (int i = 0; i < f; ++i) {
        memcpy(out->M[i], Mr[i], sizeof(double) * (size_t)f);
    }
    memcpy(out->h0, h0, sizeof(double) * (size_t)f);
    so_assemble(n, (const double(*)[MSD_SO_MAX])MF, out);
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
