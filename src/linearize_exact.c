/* linearize_exact.c - A = df/dx and B = df/du of the momentum-state dynamics in closed form
 * (docs/equations.md section 15): the tangent-linear form of the velocity, momentum and load
 * passes of one evaluation, with V = M^-1 p solved by the evaluation's factor. Both forms
 * (PAPER with or without the uniform field), no load callback: a callback's loads may depend
 * on anything, so it is MSD_ERR_UNSUPPORTED, for the caller to fall back to differences
 * (linearize.c). */
#include "analysis.h"

#include <string.h>

/* The tangents of the passes along a unit change of one joint angle theta_j at fixed rates V,
 * every body in its internal frame k' as the primal quantities of msd_work. */
typedef struct lin_tangent {
    double w[MSD_MAX_LINKS + 1][3]; /* d w_k */
    double v[MSD_MAX_LINKS + 1][3]; /* d v_k */
    double Q[MSD_MAX_LINKS + 1][3]; /* d Q_k */
    double H[MSD_MAX_LINKS + 1][3]; /* d H_k (k = 0 too: the rows of d(M V)) */
    double F[MSD_MAX_LINKS + 1][3]; /* d F_k */
    double G[MSD_MAX_LINKS + 1][3]; /* d G_k */
} lin_tangent;

/* What every direction reuses of the primal passes, per link c (parent p): the outboard
 * momenta and loads turned into frame p, and their rates of change with theta_c
 * (d(A_c x)/dtheta_c = A_c (e_z x x), revolute c). */
typedef struct lin_primal {
    double AQ[MSD_MAX_LINKS + 1][3];  /* A_c Q_c */
    double AP[MSD_MAX_LINKS + 1][3];  /* A_c P_c = A_c Q_c + M_c (v_p + u_c) */
    double AzQ[MSD_MAX_LINKS + 1][3]; /* A_c (z x Q_c) */
    double AzH[MSD_MAX_LINKS + 1][3]; /* A_c (z x H_c) */
    double AF[MSD_MAX_LINKS + 1][3];  /* A_c F_c */
    double AzF[MSD_MAX_LINKS + 1][3]; /* A_c (z x F_c) */
    double AzG[MSD_MAX_LINKS + 1][3]; /* A_c (z x G_c) */
    double a[MSD_MAX_LINKS + 1][3];   /* the field in frame k (body k; zero if none): PAPER
                                         the uniform field, ORBIT -a_cm (the fictitious one) */
    int field; /* a is not zero: the uniform field or ORBIT */
    /* ORBIT form: the attitude, the composite external forces before the centre-of-mass
     * frame's share, and their turn A_c (z x F_c) */
    int orbit;
    const msd_attitude *att;
    double Fu[MSD_MAX_LINKS + 1][3];
    double AzFu[MSD_MAX_LINKS + 1][3];
} lin_primal;

/* y = A_c (z x x) */
static void turned_z_cross(const msd_model *m, const msd_work *w, int c, const double x[3],
                           double y[3])
{
    double zx[3];
    z_cross(x, zx);
    joint_apply(m, w, c, zx, y);
}

/* The products every angle direction reuses (lin_primal) and the field a_0 in every frame. */
static void primal_products(const msd_model *m, const msd_work *w, int plain, int loaded,
                            const double a_base[3], lin_primal *q)
{
    v3_copy(q->a[0], a_base);
    for (int c = 1; c <= m->n; ++c) {
        joint_apply_t(m, w, c, q->a[tree_parent(m, plain, c)], q->a[c]);
    }
    for (int c = 1; c <= m->n; ++c) {
        const int p = tree_parent(m, plain, c);
        const double Mc = m->mass_composite[c];
        double u[3];
        joint_apply(m, w, c, w->Q[c], q->AQ[c]);
        v3_cross(u, w->w[p], joint_b(m, w, plain, c));
        if (joint_slides(m, plain, c)) {
            v3_add_scaled(u, w->rates.thetadot[c - 1], m->slide_int[c]);
        }
        for (int i = 0; i < 3; ++i) {
            q->AP[c][i] = q->AQ[c][i] + Mc * (w->v[p][i] + u[i]);
        }
        turned_z_cross(m, w, c, w->Q[c], q->AzQ[c]);
        turned_z_cross(m, w, c, w->H[c], q->AzH[c]);
        if (loaded) {
            joint_apply(m, w, c, w->F[c], q->AF[c]);
            turned_z_cross(m, w, c, w->F[c], q->AzF[c]);
            turned_z_cross(m, w, c, w->G[c], q->AzG[c]);
        }
    }
}

/* Section 15, outward (Eq. 35 differentiated) along theta_j at fixed V: zero before j (which
 * precedes its subtree); with d(A^T y)/dtheta_j = -z x (A^T y), revolute dw_j = -z x w_j,
 * dv_j = -z x v_j, prismatic dw_j = 0, dv_j = A^T (w_p x s_j); beyond j
 *   dw_k = A^T dw_p,  dv_k = A^T (dv_p + dw_p x b'_k). */
MSD_KERNEL void tangent_velocities(const msd_model *m, const msd_work *w, const int plain, int j,
                                   lin_tangent *t)
{
    for (int k = 0; k < j; ++k) {
        v3_zero(t->w[k]);
        v3_zero(t->v[k]);
    }
    for (int k = j; k <= m->n; ++k) {
        const int p = tree_parent(m, plain, k), slides = joint_slides(m, plain, k);
        double y[3];
        joint_apply_t(m, w, k, t->w[p], t->w[k]);
        v3_copy(y, t->v[p]);
        v3_add_cross(y, t->w[p], joint_b(m, w, plain, k));
        if (k == j && slides) {
            v3_add_cross(y, w->w[p], m->slide_int[k]);
        }
        joint_apply_t(m, w, k, y, t->v[k]);
        if (k == j && !slides) {
            double zw[3], zv[3];
            z_cross(w->w[k], zw);
            z_cross(w->v[k], zv);
            for (int i = 0; i < 3; ++i) {
                t->w[k][i] -= zw[i];
                t->v[k][i] -= zv[i];
            }
        }
    }
}

/* Section 15, inward (section 6 differentiated) along theta_j, k = N..0, every child c with
 * A = A_c, b = b'_c:
 *   dQ_k = dw_k x c_k + sum_c (d(A Q_c) + M_c du),  du = dw_k x b [+ w_k x s_j]
 *   dH_k = c_k x dv_k + j_k dw_k + sum_c (d(A H_c) + b x dAP) [+ s_j x A P_j],
 *   d(A x_c) = A dx_c [+ A (z x x_j)],  dAP = d(A Q_c) + M_c (dv_k + du)
 * (bracketed: the child c = j, prismatic or revolute). */
MSD_KERNEL void tangent_momenta(const msd_model *m, const msd_work *w, const int plain, int j,
                                const lin_primal *q, lin_tangent *t)
{
    for (int k = m->n; k >= 0; --k) {
        const double *c = m->c_int[k];
        const int moving = k >= j; /* dw_k = dv_k = 0 before j (tangent_velocities) */
        double *dQ = t->Q[k], *dH = t->H[k];
        if (moving) {
            double jw[3];
            v3_cross(dQ, t->w[k], c);
            v3_cross(dH, c, t->v[k]);
            m3_mul_v(jw, &m->j_int[k], t->w[k]);
            for (int i = 0; i < 3; ++i) {
                dH[i] += jw[i];
            }
        } else {
            v3_zero(dQ);
            v3_zero(dH);
        }
        for (int ch = tree_first_child(m, plain, k); ch != 0; ch = tree_next_child(m, plain, ch)) {
            const double *b = joint_b(m, w, plain, ch);
            const double Mo = m->mass_composite[ch];
            double dAQ[3], dAH[3], du[3] = {0.0, 0.0, 0.0};
            joint_apply(m, w, ch, t->Q[ch], dAQ);
            joint_apply(m, w, ch, t->H[ch], dAH);
            if (moving) {
                v3_cross(du, t->w[k], b);
            }
            if (ch == j && joint_slides(m, plain, ch)) {
                v3_add_cross(du, w->w[k], m->slide_int[ch]);
                v3_add_cross(dH, m->slide_int[ch], q->AP[ch]);
            } else if (ch == j) {
                for (int i = 0; i < 3; ++i) {
                    dAQ[i] += q->AzQ[ch][i];
                    dAH[i] += q->AzH[ch][i];
                }
            }
            double dAP[3];
            for (int i = 0; i < 3; ++i) {
                dQ[i] += dAQ[i] + Mo * du[i];
                dAP[i] = dAQ[i] + Mo * (t->v[k][i] + du[i]);
                dH[i] += dAH[i];
            }
            v3_add_cross(dH, b, dAP);
        }
    }
}

/* Section 15, the composite loads (section 7 differentiated), of an angle direction j >= 1
 * or, j = 0, of a change da_0 of the uniform field in the base frame (an attitude direction).
 * The field acts as the per-body loads m_k a_k at the centres of mass (f_k += m_k a_k,
 * g_k += c_k x a_k: the composites are msd_form_loads' M_k a_k and C_k x a_k), so with
 * da_k = A^T da_p outward (angle j: da_j = -z x a_j revolute, 0 prismatic, zero before j):
 *   dF_k = m_k da_k + sum_c d(A F_c),  dG_k = c_k x da_k + sum_c (d(A G_c) + b x d(A F_c))
 *   [+ s_j x A F_j for the prismatic child j; d(A x_c) = A dx_c + A (z x x_j) for c = j]. */
static void tangent_loads(const msd_model *m, const msd_work *w, int plain, int j,
                          const double da0[3], const lin_primal *q, lin_tangent *t)
{
    double da[MSD_MAX_LINKS + 1][3] = {{0.0}}; /* zero before first */
    const int seeded = da0[0] != 0.0 || da0[1] != 0.0 || da0[2] != 0.0;
    const int first = j > 0 && !seeded ? j : 1;
    v3_copy(da[0], da0);
    for (int k = first; k <= m->n; ++k) {
        joint_apply_t(m, w, k, da[tree_parent(m, plain, k)], da[k]);
        if (k == j && !joint_slides(m, plain, k)) {
            double za[3];
            z_cross(q->a[k], za);
            for (int i = 0; i < 3; ++i) {
                da[k][i] -= za[i];
            }
        }
    }
    const double mass0 = m->base.mass;
    for (int k = m->n; k >= 0; --k) {
        double *dF = t->F[k], *dG = t->G[k];
        const double mk = k == 0 ? mass0 : m->link[k - 1].body.mass;
        for (int i = 0; i < 3; ++i) {
            dF[i] = mk * da[k][i];
        }
        v3_cross(dG, m->c_int[k], da[k]);
        for (int ch = tree_first_child(m, plain, k); ch != 0; ch = tree_next_child(m, plain, ch)) {
            double dAF[3], dAG[3];
            joint_apply(m, w, ch, t->F[ch], dAF);
            joint_apply(m, w, ch, t->G[ch], dAG);
            if (ch == j && joint_slides(m, plain, ch)) {
                v3_add_cross(dG, m->slide_int[ch], q->AF[ch]);
            } else if (ch == j) {
                for (int i = 0; i < 3; ++i) {
                    dAF[i] += q->AzF[ch][i];
                    dAG[i] += q->AzG[ch][i];
                }
            }
            for (int i = 0; i < 3; ++i) {
                dF[i] += dAF[i];
                dG[i] += dAG[i];
            }
            v3_add_cross(dG, joint_b(m, w, plain, ch), dAF);
        }
    }
}

/* The composite loads' tangent along theta_j without a field: only the ancestors of j change.
 * At p = p(j): revolute dF_p = A (z x F_j), dG_p = A (z x G_j) + b x dF_p; prismatic
 * dF_p = 0, dG_p = s_j x A F_j; then from each k to its parent p: dF_p = A_k dF_k,
 * dG_p = A_k dG_k + b_k x A_k dF_k. */
static void tangent_loads_path(const msd_model *m, const msd_work *w, int plain, int j,
                               const lin_primal *q, lin_tangent *t)
{
    memset(t->F, 0, sizeof(double) * 3 * (size_t)(m->n + 1));
    memset(t->G, 0, sizeof(double) * 3 * (size_t)(m->n + 1));
    int p = tree_parent(m, plain, j);
    if (joint_slides(m, plain, j)) {
        v3_cross(t->G[p], m->slide_int[j], q->AF[j]);
    } else {
        v3_copy(t->F[p], q->AzF[j]);
        v3_copy(t->G[p], q->AzG[j]);
        v3_add_cross(t->G[p], joint_b(m, w, plain, j), q->AzF[j]);
    }
    while (p > 0) {
        const int k = p;
        double AF[3];
        p = tree_parent(m, plain, k);
        joint_apply(m, w, k, t->F[k], AF);
        joint_apply(m, w, k, t->G[k], t->G[p]);
        v3_copy(t->F[p], AF);
        v3_add_cross(t->G[p], joint_b(m, w, plain, k), AF);
    }
}

/* The tangent along theta_j at fixed V of d(M V) (dp = M_,j V, dof entries) and of the
 * momentum rows of f (dfm: dP_0, dH_0, dHa; 6 + n entries) at fixed states P_0, H_0:
 *   PAPER d dP_0 = dF_0 - dw_0 x P_0,   d dH_0 = dG_0 - dw_0 x H_0 - dv_0 x Q_0 - v_0 x dQ_0
 *   ORBIT d dP_I = R dF_0,  d dL_I = R dG'_0  (dF_0 = A_0,p(j) A_j (z x F_j) moves a_cm)
 *   revolute  d dHa_k = (dG_k - dw_k x H_k - w_k x dH_k - dv_k x Q_k - v_k x dQ_k)_z
 *   prismatic d dPa_k = (dF_k - dw_k x P_k - w_k x dP_k)_z,  dP_k = dQ_k + M_k dv_k
 *   and the spring, -spring_j in row j.  loaded: whether there are loads to turn. */
MSD_KERNEL void tangent(const msd_model *m, const msd_state *s, const msd_work *w,
                        const int plain, int loaded, int j, const lin_primal *q, lin_tangent *t,
                        double *dp, double *dfm)
{
    tangent_velocities(m, w, plain, j, t);
    tangent_momenta(m, w, plain, j, q, t);
    const double M0 = m->mass_composite[0];
    double dFu0[3] = {0.0, 0.0, 0.0}, da0[3] = {0.0, 0.0, 0.0};
    if (loaded && q->orbit && !joint_slides(m, plain, j)) {
        /* ORBIT: the external force turned to the base, dF_0 = A_0,p(j) A_j (z x F_j), moves
         * a_cm = F_0 / M_0: the field -a_cm changes by -dF_0 / M_0 */
        v3_copy(dFu0, q->AzFu[j]);
        for (int k = tree_parent(m, plain, j); k > 0; k = tree_parent(m, plain, k)) {
            double y[3];
            joint_apply(m, w, k, dFu0, y);
            v3_copy(dFu0, y);
        }
        for (int i = 0; i < 3; ++i) {
            da0[i] = -dFu0[i] / M0;
        }
    }
    if (loaded && !q->field) {
        tangent_loads_path(m, w, plain, j, q, t);
    } else if (loaded) {
        tangent_loads(m, w, plain, j, da0, q, t);
    } else {
        memset(t->F, 0, sizeof(double) * 3 * (size_t)(m->n + 1));
        memset(t->G, 0, sizeof(double) * 3 * (size_t)(m->n + 1));
    }
    for (int i = 0; i < 3; ++i) {
        dp[i] = t->Q[0][i] + M0 * t->v[0][i];
        dp[3 + i] = t->H[0][i];
    }
    double *dP0 = &dfm[0], *dH0 = &dfm[3];
    if (q->orbit) { /* dP_I/dt = R F_0, dL_I/dt = R G'_0: the loads only */
        m3_mul_v_scaled(dP0, &q->att->Rh, q->att->inv, dFu0); /* R x, as form.c */
        m3_mul_v_scaled(dH0, &q->att->Rh, q->att->inv, t->G[0]);
    } else {
        v3_copy(dP0, t->F[0]);
        v3_sub_cross(dP0, t->w[0], s->P0);
        v3_copy(dH0, t->G[0]);
        v3_sub_cross(dH0, t->w[0], s->H0);
        v3_sub_cross(dH0, t->v[0], w->Q[0]);
        v3_sub_cross(dH0, w->v[0], t->Q[0]);
    }
    for (int k = 1; k <= m->n; ++k) {
        const double *wk = w->w[k], *vk = w->v[k], *dw = t->w[k], *dv = t->v[k];
        const double du = k == j ? -m->link[k - 1].spring_k : 0.0;
        if (joint_slides(m, plain, k)) {
            const double Mk = m->mass_composite[k];
            const double P[2] = {w->Q[k][0] + Mk * vk[0], w->Q[k][1] + Mk * vk[1]};
            const double dP[3] = {t->Q[k][0] + Mk * dv[0], t->Q[k][1] + Mk * dv[1],
                                  t->Q[k][2] + Mk * dv[2]};
            dp[5 + k] = dP[2];
            dfm[5 + k] = t->F[k][2] - (dw[0] * P[1] - dw[1] * P[0]) -
                         (wk[0] * dP[1] - wk[1] * dP[0]) + du;
            continue;
        }
        const double *H = w->H[k], *Q = w->Q[k], *dH = t->H[k], *dQ = t->Q[k];
        dp[5 + k] = dH[2];
        dfm[5 + k] = t->G[k][2] - (dw[0] * H[1] - dw[1] * H[0]) - (wk[0] * dH[1] - wk[1] * dH[0]) -
                     (dv[0] * Q[1] - dv[1] * Q[0]) - (vk[0] * dQ[1] - vk[1] * dQ[0]) + du;
    }
}

/* The base rows' share of a change dV of the rates, dMV = (M dV)_v (its linear rows; theta and
 * the states fixed; section 15): PAPER -dw_0 x P_0 and -dw_0 x H_0 - dv_0 x Q_0 - v_0 x dQ_0,
 * dQ_0 = dMV - M_0 dv_0 (Q_0 = (M V)_v - M_0 v_0 as the momenta stage forms it); ORBIT none.
 * (The joint rows' share is Lagrange's (M_,k V) . dV - d_k dthd_k: state_columns.) */
static void base_rates_rows(const msd_model *m, const msd_state *s, const msd_work *w,
                            const double *dV, const double dMV[3], double *col)
{
    if (s->form == MSD_FORM_ORBIT) {
        for (int i = 0; i < 6; ++i) {
            col[i] = 0.0;
        }
        return;
    }
    double dQ0[3];
    for (int i = 0; i < 3; ++i) {
        dQ0[i] = dMV[i] - m->mass_composite[0] * dV[i];
    }
    v3_cross(&col[0], s->P0, &dV[3]);
    v3_cross(&col[3], s->H0, &dV[3]);
    v3_add_cross(&col[3], w->Q[0], &dV[0]);
    v3_sub_cross(&col[3], w->v[0], dQ0);
}

/* The kinematic and wheel rows of a column whose rates move by dV (section 15):
 *   d dR_0 = R(q_0) dv_0 (as R_h / |q|^2),  d dq_0 = 1/2 q_0 (x) [0; dw_0],  d dtheta = dthd,
 *   d dh_i = beta_i a_i . dw_0 */
static void kinematic_rows(const msd_model *m, const msd_state *s, const msd_attitude *a,
                           const double *dV, double *col)
{
    const int n = m->n;
    double r[3];
    m3_mul_v(r, &a->Rh, &dV[0]);
    for (int i = 0; i < 3; ++i) { /* ORBIT: dR_cm/dt = P_I / M does not see the rates */
        col[6 + n + i] = s->form == MSD_FORM_ORBIT ? 0.0 : r[i] * a->inv;
    }
    const double hw[3] = {0.5 * dV[3], 0.5 * dV[4], 0.5 * dV[5]};
    q4_mul_pure(&col[9 + n], s->q_base, hw);
    for (int k = 0; k < n; ++k) {
        col[13 + n + k] = dV[6 + k];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        col[13 + 2 * n + i] = m->wheel_friction[i] * v3_dot(m->wheel_axis[i], &dV[3]);
    }
}

/* What the closed form supports: either form, no callback. */
static msd_status supported(const msd_loads *loads)
{
    if (loads != NULL && loads->callback != NULL) {
        return MSD_ERR_UNSUPPORTED;
    }
    return MSD_OK;
}

/* The uniform field's share of the attitude columns: a_0 = R_h^T a / |q|^2 moves by
 * da_0 = 2 vec(q* (x) [0; a] (x) e_i) / |q|^2 - 2 q_i a_0 / |q|^2, and with it the composite
 * loads (tangent_loads, j = 0) in the momentum rows. */
static void field_attitude_terms(const msd_model *m, const msd_state *s, const msd_attitude *a,
                                 const double au[3], const msd_work *w, int plain,
                                 const lin_primal *q, int nx, double *Al)
{
    const int n = m->n;
    const double *qb = s->q_base;
    const double qc[4] = {qb[0], -qb[1], -qb[2], -qb[3]};
    const double ap[4] = {0.0, au[0], au[1], au[2]};
    double qa[4];
    q4_mul(qa, qc, ap);
    lin_tangent t; /* (n >= 0 always: tangent_loads sets it; the analyser cannot know) */
    memset(&t, 0, sizeof(t));
    for (int j = 0; j < 4; ++j) {
        double ej[4] = {0.0, 0.0, 0.0, 0.0}, prod[4], da0[3];
        ej[j] = 1.0;
        q4_mul(prod, qa, ej);
        for (int i = 0; i < 3; ++i) {
            da0[i] = 2.0 * prod[1 + i] * a->inv - 2.0 * qb[j] * a->inv * q->a[0][i];
        }
        tangent_loads(m, w, plain, 0, da0, q, &t);
        const int cj = 9 + n + j;
        for (int i = 0; i < 3; ++i) {
            Al[i * nx + cj] += t.F[0][i];
            Al[(3 + i) * nx + cj] += t.G[0][i];
        }
        for (int k = 1; k <= n; ++k) {
            Al[(5 + k) * nx + cj] += joint_slides(m, plain, k) ? t.F[k][2] : t.G[k][2];
        }
    }
}

/* B: the inputs enter with constant coefficients (joint torques dHa, F_0 dP_0, G_0 dH_0 in the
 * base's internal frame U_0^T, wheel torques dh). */
static void input_matrix(const msd_model *m, int nx, int nu, double *B)
{
    const int n = m->n;
    memset(B, 0, sizeof(double) * (size_t)(nx * nu));
    for (int k = 0; k < n; ++k) {
        B[(6 + k) * nu + k] = 1.0;
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double u = m->U_identity[0] ? (i == j ? 1.0 : 0.0) : m->U[0].m[j][i];
            B[i * nu + n + j] = u;
            B[(3 + i) * nu + n + 3 + j] = u;
        }
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        B[(13 + 2 * n + i) * nu + n + 6 + i] = 1.0;
    }
}

/* a . b over count >= 6 entries, in two sums (even and odd entries) */
static double dot(const double *a, const double *b, int count)
{
    double s0 = 0.0, s1 = 0.0;
    int i = 0;
    for (; i + 1 < count; i += 2) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
    }
    if (i < count) {
        s0 += a[i] * b[i];
    }
    return s0 + s1;
}

/* The angle tangents of every joint (row j - 1 of DP: dp_j = M_,j V; of dyn: the momentum
 * rows at fixed V). */
MSD_KERNEL void angle_tangents(const msd_model *m, const msd_state *s, const msd_work *w,
                               const int plain, int loaded, const lin_primal *q,
                               double (*DP)[MSD_MAX_DOF], double (*dyn)[MSD_MAX_DOF])
{
    lin_tangent t;
    for (int j = 1; j <= m->n; ++j) {
        tangent(m, s, w, plain, loaded, j, q, &t, DP[j - 1], dyn[j - 1]);
    }
}

/* Columns of the momentum states and the joint angles (section 15). Minv = M^-1 from the
 * evaluation's factor (msd_stage_inverse); X_j = M^-1 M_,j V (the angle's rates change is -X_j) and
 * S = (M_,k V) . X_j (symmetric: M_,k V^T M^-1 M_,j V). The joint rows' rates part along dV
 * is (M_,k V) . dV - d_k dthd_k: for the momentum column c, (X_k)_c (M^-1 symmetric); for the
 * angle column j, -S_kj. The momentum columns hold the rates part only (the direct terms of
 * P_0 and H_0 are direct_terms'). */
static void state_columns(const msd_model *m, const msd_state *s, const msd_attitude *a,
                          const msd_work *w, int plain, int loaded, const lin_primal *q, int nx,
                          double *Al)
{
    const int n = m->n, dof = 6 + n;
    double Minv[MSD_MAX_DOF][MSD_MAX_DOF], DP[MSD_MAX_LINKS][MSD_MAX_DOF];
    double X[MSD_MAX_LINKS][MSD_MAX_DOF], S[MSD_MAX_LINKS][MSD_MAX_LINKS];
    double dyn[MSD_MAX_LINKS][MSD_MAX_DOF];
    double col[MSD_LIN_MAX_X] = {0.0};
    if (plain) { /* the kernel compiled for the chain of revolute joints and for any tree */
        angle_tangents(m, s, w, 1, loaded, q, DP, dyn);
    } else {
        angle_tangents(m, s, w, 0, loaded, q, DP, dyn);
    }
    msd_stage_inverse(m, w, Minv);
    for (int j = 0; j < n; ++j) {
        for (int r = 0; r < dof; ++r) {
            X[j][r] = dot(Minv[r], DP[j], dof);
        }
        for (int k = 0; k <= j; ++k) {
            S[k][j] = S[j][k] = dot(DP[k], X[j], dof);
        }
    }
    for (int c = 0; c < dof; ++c) {
        const double e[3] = {c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0};
        base_rates_rows(m, s, w, Minv[c], e, col);
        for (int k = 0; k < n; ++k) {
            col[6 + k] = X[k][c] - m->link[k].damper_c * Minv[c][6 + k];
        }
        kinematic_rows(m, s, a, Minv[c], col);
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + c] = col[i];
        }
    }
    for (int j = 0; j < n; ++j) {
        double dV[MSD_MAX_DOF];
        const double dMV[3] = {-DP[j][0], -DP[j][1], -DP[j][2]};
        for (int r = 0; r < dof; ++r) {
            dV[r] = -X[j][r];
        }
        base_rates_rows(m, s, w, dV, dMV, col);
        for (int k = 0; k < n; ++k) {
            col[6 + k] = -S[k][j] - m->link[k].damper_c * dV[6 + k];
        }
        kinematic_rows(m, s, a, dV, col);
        const int cj = 13 + n + j;
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + cj] = (i < dof ? dyn[j][i] : 0.0) + col[i];
        }
    }
}

/* Wheel momenta enter p = [P_0; H_0 - sum_i h_i a_i; Ha] like -a_i in H_0 (a combination of
 * the H_0 columns' rates part), and the wheel's own friction: d dh_i / dh_i = -beta_i / J_i. */
static void wheel_columns(const msd_model *m, int nx, double *Al)
{
    const int n = m->n;
    for (int q = 0; q < m->n_wheels; ++q) {
        const int cq = 13 + 2 * n + q;
        const double *ax = m->wheel_axis[q];
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + cq] = -(ax[0] * Al[i * nx + 3] + ax[1] * Al[i * nx + 4] +
                                ax[2] * Al[i * nx + 5]);
        }
        Al[cq * nx + cq] -= m->wheel_friction[q] / m->wheel_inertia[q];
    }
}

/* What the states change directly (not through V): -w_0 x dP_0 in dP_0/dt and -w_0 x dH_0 in
 * dH_0/dt, and the attitude's columns: d(R_h v_0 / |q|^2)/dq_i = 2 vec(e_i (x) [0; v_0] (x)
 * q*) / |q|^2 - 2 q_i R_h v_0 / |q|^4 and d dq_0/dq_i = 1/2 e_i (x) [0; w_0]. */
static void direct_terms(const msd_model *m, const msd_state *s, const msd_attitude *a,
                         const msd_work *w, int nx, double *Al)
{
    const int n = m->n;
    const double *w0 = w->rates.w_base, *v0 = w->rates.v_base;
    for (int j = 0; j < 3; ++j) {
        double e[3] = {0.0, 0.0, 0.0}, c[3];
        e[j] = 1.0;
        v3_cross(c, w0, e);
        for (int i = 0; i < 3; ++i) {
            Al[i * nx + j] -= c[i];
            Al[(3 + i) * nx + 3 + j] -= c[i];
        }
    }
    const double *q = s->q_base;
    const double qc[4] = {q[0], -q[1], -q[2], -q[3]};
    const double vq[4] = {0.0, v0[0], v0[1], v0[2]};
    const double hw[3] = {0.5 * w0[0], 0.5 * w0[1], 0.5 * w0[2]};
    double Rv[3], vqc[4];
    m3_mul_v(Rv, &a->Rh, v0);
    q4_mul(vqc, vq, qc);
    for (int j = 0; j < 4; ++j) {
        double ej[4] = {0.0, 0.0, 0.0, 0.0}, prod[4], dq[4];
        ej[j] = 1.0;
        q4_mul(prod, ej, vqc);
        const int cj = 9 + n + j;
        for (int i = 0; i < 3; ++i) {
            Al[(6 + n + i) * nx + cj] =
                2.0 * prod[1 + i] * a->inv - 2.0 * q[j] * a->inv * a->inv * Rv[i];
        }
        q4_mul_pure(dq, ej, hw);
        for (int i = 0; i < 4; ++i) {
            Al[(9 + n + i) * nx + cj] = dq[i];
        }
    }
}

/* ---- the ORBIT form (docs/orbit_form.md): p = [0; R^T L_I - sum_i h_i a_i; Ha'], relative
 * velocities, loads of the frame that translates with the centre of mass ---- */

/* The composite external forces before the centre-of-mass frame's share (section 7's
 * recursion on the forces alone; F_0 / M_0 = a_cm) and their turns A_c (z x F_c). */
static void orbit_forces(const msd_model *m, const msd_loads *ld, const msd_work *w, int plain,
                         lin_primal *q)
{
    v3_zero(q->Fu[0]); /* (n >= 0 always: the loop sets it; the analyser cannot know) */
    for (int k = m->n; k >= 0; --k) {
        double *F = q->Fu[k];
        if (ld == NULL) {
            v3_zero(F);
        } else if (m->U_identity[k]) {
            v3_copy(F, ld->force[k]);
        } else {
            m3t_mul_v(F, &m->U[k], ld->force[k]);
        }
        for (int c = tree_first_child(m, plain, k); c != 0; c = tree_next_child(m, plain, c)) {
            double AF[3];
            joint_apply(m, w, c, q->Fu[c], AF);
            for (int i = 0; i < 3; ++i) {
                F[i] += AF[i];
            }
        }
    }
    for (int c = 1; c <= m->n; ++c) {
        turned_z_cross(m, w, c, q->Fu[c], q->AzFu[c]);
    }
}

/* d(R_h x / |q|^2)/dq_j = 2 vec(e_j (x) [0; x] (x) q*) / |q|^2 - 2 q_j R_h x / |q|^4 */
static void rotate_out_derivative(const msd_attitude *a, const double *q, const double x[3],
                                  int j, double out[3])
{
    const double qc[4] = {q[0], -q[1], -q[2], -q[3]};
    const double xq[4] = {0.0, x[0], x[1], x[2]};
    double xqc[4], prod[4], Rx[3];
    double ej[4] = {0.0, 0.0, 0.0, 0.0};
    ej[j] = 1.0;
    q4_mul(xqc, xq, qc);
    q4_mul(prod, ej, xqc);
    m3_mul_v(Rx, &a->Rh, x);
    for (int i = 0; i < 3; ++i) {
        out[i] = 2.0 * prod[1 + i] * a->inv - 2.0 * q[j] * a->inv * a->inv * Rx[i];
    }
}

/* ORBIT columns, from the rates' parts of the momentum columns (which must not be used after):
 * the attitude moves p_w = R^T L_I by d(R_h^T L_I / |q|^2)/dq_j = 2 vec(q* (x) [0; L_I] (x)
 * e_j) / |q|^2 - 2 q_j p_w / |q|^2 (carried by the H_0 columns) and rotates dP_I/dt = R F_0,
 * dL_I/dt = R G'_0 out; L_I enters as p_w = R^T L_I (column i: sum_c R_ic (H_0 column c));
 * P_I only in dR_cm/dt = P_I / M. */
static void orbit_columns(const msd_model *m, const msd_state *s, const msd_attitude *a,
                          const msd_work *w, const lin_primal *q, int nx, double *Al)
{
    const int n = m->n;
    const double *qb = s->q_base, *w0 = w->rates.w_base;
    const double qc[4] = {qb[0], -qb[1], -qb[2], -qb[3]};
    const double Lq[4] = {0.0, s->H0[0], s->H0[1], s->H0[2]};
    const double hw[3] = {0.5 * w0[0], 0.5 * w0[1], 0.5 * w0[2]};
    double qL[4], pw[3];
    q4_mul(qL, qc, Lq);
    m3t_mul_v(pw, &a->Rh, s->H0);
    for (int j = 0; j < 4; ++j) {
        double ej[4] = {0.0, 0.0, 0.0, 0.0}, prod[4], dp[3], dq[4], r[3];
        ej[j] = 1.0;
        q4_mul(prod, qL, ej);
        for (int i = 0; i < 3; ++i) {
            dp[i] = 2.0 * prod[1 + i] * a->inv - 2.0 * qb[j] * a->inv * (pw[i] * a->inv);
        }
        const int cj = 9 + n + j;
        for (int i = 0; i < nx; ++i) {
            Al[i * nx + cj] =
                dp[0] * Al[i * nx + 3] + dp[1] * Al[i * nx + 4] + dp[2] * Al[i * nx + 5];
        }
        rotate_out_derivative(a, qb, q->Fu[0], j, r);
        for (int i = 0; i < 3; ++i) {
            Al[i * nx + cj] += r[i];
        }
        rotate_out_derivative(a, qb, w->G[0], j, r);
        for (int i = 0; i < 3; ++i) {
            Al[(3 + i) * nx + cj] += r[i];
        }
        q4_mul_pure(dq, ej, hw);
        for (int i = 0; i < 4; ++i) {
            Al[(9 + n + i) * nx + cj] += dq[i];
        }
    }
    for (int i = 0; i < nx; ++i) {
        const double h[3] = {Al[i * nx + 3], Al[i * nx + 4], Al[i * nx + 5]};
        for (int c = 0; c < 3; ++c) { /* R_ic = (R_h)_ic / |q|^2 */
            Al[i * nx + 3 + c] = (a->Rh.m[c][0] * h[0] + a->Rh.m[c][1] * h[1] +
                                  a->Rh.m[c][2] * h[2]) * a->inv;
        }
        for (int c = 0; c < 3; ++c) {
            Al[i * nx + c] = 0.0;
        }
    }
    for (int i = 0; i < 3; ++i) {
        Al[(6 + n + i) * nx + i] = 1.0 / m->mass_composite[0];
    }
}

/* ORBIT inputs: F_0 enters dP_I/dt = R F_0 and, through a_cm = F_0 / M_0, the loads of the
 * centre-of-mass frame (the field -a_cm: tangent_loads with da_0 = -dF_0 / M_0); G_0 enters
 * dL_I/dt = R G_0. */
static void orbit_inputs(const msd_model *m, const msd_work *w, int plain, const lin_primal *q,
                         int nx, int nu, double *B)
{
    const int n = m->n;
    lin_tangent t; /* (n >= 0 always: tangent_loads sets it; the analyser cannot know) */
    memset(&t, 0, sizeof(t));
    for (int j = 0; j < 3; ++j) {
        double e[3], da0[3], r[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = m->U_identity[0] ? (i == j ? 1.0 : 0.0) : m->U[0].m[j][i];
            da0[i] = -e[i] / m->mass_composite[0];
        }
        for (int i = 0; i < nx; ++i) {
            B[i * nu + n + j] = 0.0;
            B[i * nu + n + 3 + j] = 0.0;
        }
        tangent_loads(m, w, plain, 0, da0, q, &t);
        m3_mul_v_scaled(r, &q->att->Rh, q->att->inv, e);
        for (int i = 0; i < 3; ++i) {
            B[i * nu + n + j] = r[i];
            B[(3 + i) * nu + n + 3 + j] = r[i];
        }
        m3_mul_v_scaled(r, &q->att->Rh, q->att->inv, t.G[0]);
        for (int i = 0; i < 3; ++i) {
            B[(3 + i) * nu + n + j] = r[i];
        }
        for (int k = 1; k <= n; ++k) {
            B[(5 + k) * nu + n + j] = joint_slides(m, plain, k) ? t.F[k][2] : t.G[k][2];
        }
    }
}

msd_status msd_linearize_exact(const msd_model *model, const msd_state *state,
                               const msd_loads *loads, msd_work *work, double *A, double *B)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && (A == NULL || B == NULL || work == NULL)) {
        st = MSD_ERR_NULL;
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_state d;
    return msd_linearize_exact_at(model, state, loads, work, A, B, &d);
}

/* What both entry points form after the evaluation: the attitude, the field in the base frame
 * (PAPER: the uniform field, as msd_form_loads forms it; ORBIT: -a_cm), whether any load is
 * to be turned, and the primal products. q.att points into *p. */
typedef struct lin_setup {
    msd_attitude att;
    lin_primal q;
    int plain, uniform, loaded;
} lin_setup;

static void lin_prepare(const msd_model *m, const msd_state *state, const msd_loads *loads,
                        const msd_work *work, lin_setup *p)
{
    const int n = m->n;
    p->plain = model_plain(m);
    msd_quat_to_matrix_homogeneous(state->q_base, &p->att.Rh, &p->att.inv);
    const int orbit = state->form == MSD_FORM_ORBIT;
    const double *au = loads != NULL ? loads->accel_inertial : NULL;
    p->uniform = !orbit && au != NULL && (au[0] != 0.0 || au[1] != 0.0 || au[2] != 0.0);
    double a_base[3] = {0.0, 0.0, 0.0};
    lin_primal *q = &p->q;
    q->orbit = orbit;
    q->field = orbit || p->uniform;
    q->att = &p->att;
    if (p->uniform) {
        m3t_mul_v(a_base, &p->att.Rh, au);
        for (int i = 0; i < 3; ++i) {
            a_base[i] *= p->att.inv;
        }
    }
    int loaded = p->uniform;
    if (orbit) { /* the field of the centre-of-mass frame, -a_cm */
        orbit_forces(m, loads, work, p->plain, q);
        for (int i = 0; i < 3; ++i) {
            a_base[i] = -q->Fu[0][i] / m->mass_composite[0];
        }
        for (int k = 0; k <= n; ++k) {
            loaded |= v3_dot(q->Fu[k], q->Fu[k]) != 0.0;
        }
    }
    for (int k = 0; k <= n; ++k) {
        loaded |= v3_dot(work->F[k], work->F[k]) != 0.0 || v3_dot(work->G[k], work->G[k]) != 0.0;
    }
    p->loaded = loaded;
    primal_products(m, work, p->plain, loaded, a_base, q);
}

msd_status msd_linearize_exact_at(const msd_model *model, const msd_state *state,
                                  const msd_loads *loads, msd_work *work, double *A, double *B,
                                  msd_state *deriv)
{
    msd_status st = supported(loads);
    msd_state d;
    memset(&d, 0, sizeof(d));
    if (st == MSD_OK) {
        st = msd_eval(model, state, loads, work, &d); /* the primal passes, into work */
    }
    if (st == MSD_OK && model->rates_method == MSD_RATES_ARTICULATED) {
        st = msd_factor_mass_matrix(model, state->theta, work); /* M's factor for the solves */
    }
    if (st != MSD_OK) {
        return st;
    }
    const msd_model *m = model;
    const int n = m->n, nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    lin_setup p;
    lin_prepare(m, state, loads, work, &p);
    const int orbit = state->form == MSD_FORM_ORBIT;
    /* A is assembled in local storage and written only when every entry is finite */
    double Al[MSD_LIN_MAX_X * MSD_LIN_MAX_X];
    memset(Al, 0, sizeof(double) * (size_t)(nx * nx));
    state_columns(m, state, &p.att, work, p.plain, p.loaded, &p.q, nx, Al);
    wheel_columns(m, nx, Al);
    if (orbit) {
        orbit_columns(m, state, &p.att, work, &p.q, nx, Al);
    } else {
        direct_terms(m, state, &p.att, work, nx, Al);
    }
    if (p.uniform) {
        field_attitude_terms(m, state, &p.att, loads->accel_inertial, work, p.plain, &p.q, nx,
                             Al);
    }
    if (!msd_all_finite(Al, nx * nx)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(A, Al, sizeof(double) * (size_t)(nx * nx));
    input_matrix(m, nx, nu, B);
    if (orbit) {
        orbit_inputs(m, work, p.plain, &p.q, nx, nu, B);
    }
    *deriv = d;
    return MSD_OK;
}

/* The momentum rows in the rates' coordinates (the second-order form, docs/equations.md
 * section 13): with p = M V following the rates, A's momentum rows times dx/d(V, theta) are
 *   d p'/d V_c     = rates part of (dV = e_c, dMV = (M e_c)_v) - w_0 x (M e_c) in the base
 *                    rows, (M_,k V)_c - d_k [c = 6 + k] in joint row k,
 *   d p'/d theta_j = the angle tangent at fixed V and fixed momenta (dyn) - w_0 x (M_,j V)
 *                    in the base rows
 * (the rates parts of -M^-1 M_,j V and of M^-1 M_,j V cancel, and so do the joint rows'
 * S_kj), and d p'/d q_i the uniform field's. PAPER form only. */
msd_status msd_linearize_exact_rates(const msd_model *model, const msd_state *state,
                                     const msd_loads *loads, const double (*M)[MSD_MAX_DOF],
                                     msd_work *work, msd_rate_partials *out, msd_state *deriv)
{
    msd_status st = supported(loads);
    if (st == MSD_OK && state->form != MSD_FORM_PAPER) {
        st = MSD_ERR_UNSUPPORTED;
    }
    msd_state d;
    memset(&d, 0, sizeof(d));
    if (st == MSD_OK) {
        st = msd_eval(model, state, loads, work, &d);
    }
    if (st != MSD_OK) {
        return st;
    }
    const msd_model *m = model;
    const int n = m->n, dof = 6 + n, nx = 13 + 2 * n + m->n_wheels;
    lin_setup p;
    lin_prepare(m, state, loads, work, &p);
    if (p.plain) {
        angle_tangents(m, state, work, 1, p.loaded, &p.q, out->DP, out->Gth);
    } else {
        angle_tangents(m, state, work, 0, p.loaded, &p.q, out->DP, out->Gth);
    }
    const double *w0 = work->rates.w_base;
    for (int j = 0; j < n; ++j) {
        v3_sub_cross(&out->Gth[j][0], w0, &out->DP[j][0]);
        v3_sub_cross(&out->Gth[j][3], w0, &out->DP[j][3]);
    }
    for (int c = 0; c < dof; ++c) {
        double dV[MSD_MAX_DOF] = {0.0}, col[MSD_LIN_MAX_X];
        dV[c] = 1.0;
        const double dMV[3] = {M[0][c], M[1][c], M[2][c]};
        double *g = out->Gv[c];
        base_rates_rows(m, state, work, dV, dMV, col);
        for (int i = 0; i < 6; ++i) {
            g[i] = col[i];
        }
        const double dH[3] = {M[3][c], M[4][c], M[5][c]};
        v3_sub_cross(&g[0], w0, dMV);
        v3_sub_cross(&g[3], w0, dH);
        for (int k = 0; k < n; ++k) {
            g[6 + k] = out->DP[k][c] - (c == 6 + k ? m->link[k].damper_c : 0.0);
        }
    }
    memset(out->Gq, 0, sizeof(out->Gq));
    if (p.uniform) {
        double Al[MSD_MAX_DOF * MSD_LIN_MAX_X];
        memset(Al, 0, sizeof(double) * (size_t)(dof * nx));
        field_attitude_terms(m, state, &p.att, loads->accel_inertial, work, p.plain, &p.q, nx,
                             Al);
        for (int i = 0; i < 4; ++i) {
            for (int r = 0; r < dof; ++r) {
                out->Gq[i][r] = Al[r * nx + 9 + n + i];
            }
        }
    }
    *deriv = d;
    return MSD_OK;
}
