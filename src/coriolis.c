/* coriolis.c - the analytic dM/dtheta_k (spatial-vector recursion about O_0) and the Coriolis
 * matrix C of msd_kinematics.h Eq. 3, with Mdot - 2C skew-symmetric (Ploen et al.). */
#include "analysis.h"

#include <string.h>

/* ---- analytic dM/dtheta_k: spatial vectors about O_0 in base components ----
 * Motion vectors s = [w; v] (v: velocity of the body point at O_0), forces [n; f]. Columns
 * of V: v_0 -> [0; e_j], w_0 -> [e_j; 0], revolute joint j -> [a_j; r_j x a_j], prismatic
 * joint j -> [0; a_j]. With the composite spatial inertia Ic_m of the subtree of body m,
 * M_ab = s_a . Ic_c s_b when one of the columns' bodies b(a), b(b) is on the other's path to
 * the base, c the deeper of the two (chain: c = max(b(a), b(b))), and M_ab = 0 otherwise.
 * Joint k moves the columns of the bodies below k and the bodies of its subtree:
 *     ds_a = s_k x s_a (b(a) below k),   dIc_m = (s_k x*) Ic_m' - Ic_m' (s_k x),
 * Ic_m' the composite of subtree(m) and subtree(k) together: Ic_m when k is on m's path,
 * Ic_k when m is on k's, 0 otherwise (chain: m' = max(m, k)). */

/* crm(s) = [w^ 0; v^ w^] */
static void spatial_crm(const double s[6], msd_mat6 *Xm)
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

static void sp_mul_v(double out[6], const msd_mat6 *A, const double x[6])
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
    const msd_model *model;       /* its parent[] (the tree) */
    int n, dof;
    double S[MSD_MAX_DOF][6];     /* columns of V as spatial motion vectors */
    msd_mat6 Ic[MSD_MAX_LINKS + 1]; /* composite spatial inertia of subtree m about O_0 */
} spatial_model;

static int column_body(int a)
{
    return a < 6 ? 0 : a - 5;
}

/* 1 if body i is body j or one of its ancestors (parents come before their children) */
static int on_path(const msd_model *model, int i, int j)
{
    if (model->chain) {
        return i <= j;
    }
    for (int hops = 0; j > i && hops < MSD_MAX_LINKS; ++hops) {
        j = model->parent[j];
    }
    return j == i;
}

/* The motion vectors S of the dofs about O_0: the base's, a revolute joint's [a_k; r_k x a_k],
 * a slide's [0; a_k]. */
static void motion_vectors(const msd_model *model, const msd_kinematics *K, spatial_model *sm)
{
    memset(sm->S, 0, sizeof(sm->S));
    for (int j = 0; j < 3; ++j) {
        sm->S[j][3 + j] = 1.0;
        sm->S[3 + j][j] = 1.0;
    }
    for (int k = 1; k <= model->n; ++k) {
        if (model->type[k] == MSD_JOINT_PRISMATIC) { /* a slide: [0; a_k] */
            for (int i = 0; i < 3; ++i) {
                sm->S[5 + k][i] = 0.0;
                sm->S[5 + k][3 + i] = K->axis[k][i];
            }
            continue;
        }
        double m[3];
        v3_cross(m, K->r[k], K->axis[k]);
        for (int i = 0; i < 3; ++i) {
            sm->S[5 + k][i] = K->axis[k][i];
            sm->S[5 + k][3 + i] = m[i];
        }
    }
}

/* Body k's spatial inertia about O_0: [[I_c - m c^ c^, m c^], [-m c^, m 1]]. */
static void body_inertia_about_origin(const msd_model *model, const msd_kinematics *K, int k,
                                      double B[6][6])
{
    const msd_body *bd = k == 0 ? &model->base : &model->link[k - 1].body;
    double c[3], Ic[3][3];
    msd_mat3 RI, In;
    memcpy(In.m, bd->inertia, sizeof(In.m));
    m3_mul_v(c, &K->R[k], bd->com);
    for (int i = 0; i < 3; ++i) {
        c[i] += K->r[k][i];
    }
    m3_mul(&RI, &K->R[k], &In);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Ic[i][j] = RI.m[i][0] * K->R[k].m[j][0] + RI.m[i][1] * K->R[k].m[j][1] +
                       RI.m[i][2] * K->R[k].m[j][2];
        }
    }
    const double m = bd->mass;
    const double cx[3][3] = {{0.0, -c[2], c[1]}, {c[2], 0.0, -c[0]}, {-c[1], c[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double cc = cx[i][0] * cx[0][j] + cx[i][1] * cx[1][j] + cx[i][2] * cx[2][j];
            B[i][j] = Ic[i][j] - m * cc;
            B[i][3 + j] = m * cx[i][j];
            B[3 + i][j] = -m * cx[i][j];
            B[3 + i][3 + j] = i == j ? m : 0.0;
        }
    }
}

static msd_status spatial_setup(const msd_model *model, const double *theta, spatial_model *sm)
{
    const msd_mat3 I3 = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    const double zero[3] = {0.0, 0.0, 0.0};
    msd_kinematics K; /* base-relative: R_0 = 1, r_0 = 0 */
    const msd_status st = msd_chain_kinematics(model, theta, &I3, zero, &K);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n;
    sm->model = model;
    sm->n = n;
    sm->dof = 6 + n;
    motion_vectors(model, &K, sm);
    /* body inertias about O_0 summed inward over the subtree: Ic_k = B_k + the Ic_c of its
     * children c (k = N..1 adds the complete Ic_k into its parent's: only parent[], which every
     * call checks, is read; a chain's sums are B_{k-1} + Ic_k as before) */
    for (int k = n; k >= 0; --k) {
        double B[6][6];
        body_inertia_about_origin(model, &K, k, B);
        memcpy(sm->Ic[k].m, B, sizeof(B));
    }
    for (int k = n; k >= 1; --k) {
        const int p = model->parent[k];
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                sm->Ic[p].m[i][j] = sm->Ic[p].m[i][j] + sm->Ic[k].m[i][j];
            }
        }
    }
    return MSD_OK;
}

/* The bodies of subtree(m) that joint k moves, as the composite that holds them: subtree(m)
 * when k is m or above it, subtree(k) when m is above k, none (-1) otherwise. */
static int moved_composite(const msd_model *model, int m, int k)
{
    if (on_path(model, k, m)) {
        return m;
    }
    return on_path(model, m, k) ? k : -1;
}

/* dM/dtheta_k into dM (row-major dof x dof). In a tree M_ab = s_a . Ic_c s_b with c the
 * deeper of the two columns' bodies when one is on the other's path to the base, else 0; s_a
 * turns with joint k when its body is below k. */
static void spatial_dM(const spatial_model *sm, int k, double *dM)
{
    const msd_model *model = sm->model;
    const int dof = sm->dof, n = sm->n;
    msd_mat6 X, D[MSD_MAX_LINKS + 1];
    spatial_crm(sm->S[5 + k], &X);
    /* D_m = -X^T Ic_m' - Ic_m' X (s x* = -(s x)^T), Ic_m' the part of Ic_m that k moves */
    for (int m = 0; m <= n; ++m) {
        const int mm = moved_composite(model, m, k);
        if (mm < 0) {
            memset(&D[m], 0, sizeof(D[m]));
            continue;
        }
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
        const int ba = column_body(a);
        if (ba != k && on_path(model, k, ba)) {
            sp_mul_v(dS[a], &X, sm->S[a]);
        } else {
            memset(dS[a], 0, sizeof(dS[a]));
        }
    }
    for (int a = 0; a < dof; ++a) {
        for (int b = a; b < dof; ++b) {
            const int ba = column_body(a), bb = column_body(b);
            const int m = on_path(model, ba, bb) ? bb : (on_path(model, bb, ba) ? ba : -1);
            if (m < 0) { /* neither body on the other's path: M_ab = 0 at every angle */
                dM[a * dof + b] = 0.0;
                dM[b * dof + a] = 0.0;
                continue;
            }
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
    msd_status st = msd_analysis_check_state(model, state, r0);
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
    if (!msd_all_finite(out, dof * dof)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(dM, out, (size_t)(dof * dof) * sizeof(double));
    return MSD_OK;
}

/* C = 1/2 Mdot + 1/2 (Y - Y^T) + S (msd_kinematics.h Eq. 3): Y(:, 5+j) = dM/dtheta_j V. */
msd_status msd_coriolis_matrix(const msd_model *model, const msd_state *state, double *C,
                               double *Mdot)
{
    double r0[3];
    msd_status st = msd_analysis_check_state(model, state, r0);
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
    if (!msd_all_finite(out, dof * dof) || !msd_all_finite(md, dof * dof)) {
        return MSD_ERR_NONFINITE;
    }
    memcpy(C, out, (size_t)(dof * dof) * sizeof(double));
    if (Mdot != NULL) {
        memcpy(Mdot, md, (size_t)(dof * dof) * sizeof(double));
    }
    return MSD_OK;
}


/* ---- dM/dtheta_l u for every joint at once (the second-order form, section 13) ----
 * With the body velocities v_i = sum of S_a u_a over the columns on i's path, the subtree
 * momenta H_m = sum over subtree(m) of B_i v_i and (M u)_a = S_a . H_b(a): joint l turns the
 * bodies of its subtree, dS_a = s_l x S_a (b(a) below l), dv_i = s_l x (v_i - v_p) (p the
 * parent of l), so dH_m = (s_l x*) H_m - Ic_m (s_l x v_p) for m in subtree(l) and dH_l for
 * m above l. Below l the turning of S_a and of H_b(a) cancel, (s_l x S_a) . H + S_a .
 * (s_l x* H) = 0, which leaves
 *     d(M u)_a = -(Ic_b(a) S_a) . (s_l x v_p)            b(a) in subtree(l),
 *     d(M u)_a = S_a . ((s_l x*) H_l - Ic_l (s_l x v_p))  b(a) above l,
 * and 0 elsewhere: O(n dof) per vector instead of O(n dof^2) for the matrices. */
static void derivative_products(const spatial_model *sm, const double *u,
                                double (*out)[MSD_MAX_DOF])
{
    const msd_model *model = sm->model;
    const int n = sm->n, dof = sm->dof;
    double v[MSD_MAX_LINKS + 1][6], H[MSD_MAX_LINKS + 1][6], F[MSD_MAX_DOF][6];
    double below[MSD_MAX_LINKS + 1][6]; /* sum of F_j u_j over the joints j below body m */
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int a = 0; a < 6; ++a) {
            s += sm->S[a][i] * u[a];
        }
        v[0][i] = s;
    }
    for (int k = 1; k <= n; ++k) {
        const int p = model->parent[k];
        for (int i = 0; i < 6; ++i) {
            v[k][i] = v[p][i] + sm->S[5 + k][i] * u[5 + k];
        }
    }
    for (int a = 0; a < dof; ++a) {
        sp_mul_v(F[a], &sm->Ic[column_body(a)], sm->S[a]);
    }
    memset(below, 0, sizeof(below));
    for (int k = n; k >= 1; --k) { /* children after their parents: leaves first */
        const int p = model->parent[k];
        for (int i = 0; i < 6; ++i) {
            below[p][i] += below[k][i] + F[5 + k][i] * u[5 + k];
        }
    }
    for (int m = 0; m <= n; ++m) {
        sp_mul_v(H[m], &sm->Ic[m], v[m]);
        for (int i = 0; i < 6; ++i) {
            H[m][i] += below[m][i];
        }
    }
    for (int l = 1; l <= n; ++l) {
        msd_mat6 X;
        spatial_crm(sm->S[5 + l], &X);
        double w[6], g[6];
        sp_mul_v(w, &X, v[model->parent[l]]);
        sp_mul_v(g, &sm->Ic[l], w);
        for (int i = 0; i < 6; ++i) { /* g = (s_l x*) H_l - Ic_l w, s x* = -(s x)^T */
            double s = 0.0;
            for (int j = 0; j < 6; ++j) {
                s -= X.m[j][i] * H[l][j];
            }
            g[i] = s - g[i];
        }
        for (int a = 0; a < dof; ++a) {
            const int b = column_body(a);
            if (on_path(model, l, b)) {
                out[l - 1][a] = -sp_dot(F[a], w);
            } else if (on_path(model, b, l)) {
                out[l - 1][a] = sp_dot(sm->S[a], g);
            } else {
                out[l - 1][a] = 0.0;
            }
        }
    }
}

msd_status msd_mass_derivative_products(const msd_model *model, const double *theta, int count,
                                        const double (*u)[MSD_MAX_DOF],
                                        double (*out)[MSD_MAX_LINKS][MSD_MAX_DOF])
{
    spatial_model sm;
    const msd_status st = spatial_setup(model, theta, &sm);
    if (st != MSD_OK) {
        return st;
    }
    for (int c = 0; c < count; ++c) {
        derivative_products(&sm, u[c], out[c]);
    }
    return MSD_OK;
}

/* dJ[i - 1][l - 1] = d J^a_i / d theta_l of every joint's composite axial inertia J^a_i = M_ii
 * (msd_axial_inertias), i, l = 1..n, from derivative_products with u = e_i: the bodies of
 * subtree(i) move with V = S_i, the rest are at rest, so for l strictly below i, H_l = Ic_l S_i
 * and v_p(l) = S_i give d(M e_i)_i = S_i . ((s_l x*) Ic_l S_i - Ic_l (s_l x S_i))
 *     = -2 (s_l x S_i) . (Ic_l S_i)   (Ic_l symmetric, (s x*) = -(s x)^T),
 * and 0 for every other l (above i or beside it v_p(l) = 0 and nothing below l moves; l = i:
 * s_i x S_i = 0); a slide's J^a is its subtree's mass: 0. O(n^2) products of 6-vectors. */
msd_status msd_axial_inertia_derivatives(const msd_model *model, const double *theta,
                                         double (*dJ)[MSD_MAX_LINKS])
{
    spatial_model sm;
    const msd_status st = spatial_setup(model, theta, &sm);
    if (st != MSD_OK) {
        return st;
    }
    const int n = sm.n;
    for (int i = 1; i <= n; ++i) {
        const double *Si = sm.S[5 + i];
        for (int l = 1; l <= n; ++l) {
            dJ[i - 1][l - 1] = 0.0;
            if (l == i || !on_path(model, i, l) || model->type[i] == MSD_JOINT_PRISMATIC) {
                continue; /* a slide's J^a is its subtree's mass */
            }
            msd_mat6 X;
            spatial_crm(sm.S[5 + l], &X);
            double w[6], g[6];
            sp_mul_v(w, &X, Si);
            sp_mul_v(g, &sm.Ic[l], Si);
            dJ[i - 1][l - 1] = -2.0 * sp_dot(w, g);
        }
    }
    return MSD_OK;
}
