/*
 * oracle.c - independent test oracle (see oracle.h).
 *
 * Every quantity is computed in the base frame frozen at the current instant, which is a
 * valid inertial frame for velocities and accelerations at that instant (no gravity, so the
 * dynamics do not depend on the base pose). Kinematics over the tree, parent p before child
 * k: C_k = C_p A_k (base <- k); revolute p_k = p_p + C_p b_k, prismatic
 * p_k = p_p + C_p (b_k + R(q_k) a_k theta_k). Dynamics: Kane's equations with partial
 * velocities from the same kinematics (joint j moves exactly the bodies of its subtree).
 * The mass-matrix derivative uses complex-step differentiation.
 */
#include "oracle.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#define NB (ORC_MAX + 1)
#define NY (3 + 4 + ORC_MAX + ORC_MAX_DOF + 1)

typedef double _Complex cplx;
typedef struct { double e[3][3]; } mat3;
typedef struct { cplx e[3][3]; } cmat3;

/* ---- real vector and matrix helpers ---- */

static double v_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void v_cross(const double a[3], const double b[3], double c[3])
{
    double t[3];
    t[0] = a[1] * b[2] - a[2] * b[1];
    t[1] = a[2] * b[0] - a[0] * b[2];
    t[2] = a[0] * b[1] - a[1] * b[0];
    memcpy(c, t, sizeof t);
}

static void v_add(const double a[3], const double b[3], double c[3])
{
    for (int i = 0; i < 3; i++) c[i] = a[i] + b[i];
}

static void v_sub(const double a[3], const double b[3], double c[3])
{
    for (int i = 0; i < 3; i++) c[i] = a[i] - b[i];
}

/* y = A x */
static void m_vec(const mat3 *A, const double x[3], double y[3])
{
    double t[3];
    for (int i = 0; i < 3; i++) t[i] = A->e[i][0] * x[0] + A->e[i][1] * x[1] + A->e[i][2] * x[2];
    memcpy(y, t, sizeof t);
}

/* A B */
static mat3 m_mul(const mat3 *A, const mat3 *B)
{
    mat3 t;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t.e[i][j] = A->e[i][0] * B->e[0][j] + A->e[i][1] * B->e[1][j] + A->e[i][2] * B->e[2][j];
    return t;
}

/* Inertia rotated into another frame: C J C^T. */
static mat3 m_congruence(const mat3 *C, const mat3 *J)
{
    mat3 CJ = m_mul(C, J), out;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out.e[i][j] = CJ.e[i][0] * C->e[j][0] + CJ.e[i][1] * C->e[j][1] + CJ.e[i][2] * C->e[j][2];
    return out;
}

static mat3 m_from(const double A[3][3])
{
    mat3 t;
    memcpy(t.e, A, sizeof t.e);
    return t;
}

static void unit_axis(const double a[3], double u[3])
{
    double s = sqrt(v_dot(a, a));
    for (int i = 0; i < 3; i++) u[i] = a[i] / s;
}

/* Rotation of the normalised quaternion (w, x, y, z), Hamilton convention. */
static mat3 quat_mat(const double q[4])
{
    double s = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double w = q[0] / s, x = q[1] / s, y = q[2] / s, z = q[3] / s;
    mat3 R;
    R.e[0][0] = 1.0 - 2.0 * (y * y + z * z);
    R.e[0][1] = 2.0 * (x * y - w * z);
    R.e[0][2] = 2.0 * (x * z + w * y);
    R.e[1][0] = 2.0 * (x * y + w * z);
    R.e[1][1] = 1.0 - 2.0 * (x * x + z * z);
    R.e[1][2] = 2.0 * (y * z - w * x);
    R.e[2][0] = 2.0 * (x * z - w * y);
    R.e[2][1] = 2.0 * (y * z + w * x);
    R.e[2][2] = 1.0 - 2.0 * (x * x + y * y);
    return R;
}

void orc_quat_to_matrix(const double q[4], double R[3][3])
{
    mat3 t = quat_mat(q);
    memcpy(R, t.e, sizeof t.e);
}

int orc_dof(const orc_model *model)
{
    return 6 + model->n;
}

int orc_parent(const orc_model *model, int k)
{
    return model->tree ? model->parent[k] : k - 1;
}

/* Parents come before their children, so walking up from k meets j iff k is in j's subtree. */
int orc_in_subtree(const orc_model *model, int j, int k)
{
    while (k > j) k = orc_parent(model, k);
    return k == j;
}

int orc_model_valid(const orc_model *model)
{
    if (model->n < 0 || model->n > ORC_MAX) return 0;
    for (int k = 1; k <= model->n; k++) {
        int p = orc_parent(model, k);
        if (p < 0 || p >= k) return 0;
        if (model->type[k] != ORC_REVOLUTE && model->type[k] != ORC_PRISMATIC) return 0;
    }
    return 1;
}

static int prismatic(const orc_model *m, int k)
{
    return m->type[k] == ORC_PRISMATIC;
}

/* ---- complex kinematics and mass matrix (real use: zero imaginary parts) ---- */

/* Rodrigues: Rot(a, th) = cos th 1 + sin th [a x] + (1 - cos th) a a^T, a unit. */
static cmat3 c_rodrigues(const double a[3], cplx th)
{
    cplx c = ccos(th), s = csin(th), v = 1.0 - c;
    cmat3 t;
    cplx(*R)[3] = t.e;
    R[0][0] = c + v * a[0] * a[0];
    R[0][1] = v * a[0] * a[1] - s * a[2];
    R[0][2] = v * a[0] * a[2] + s * a[1];
    R[1][0] = v * a[1] * a[0] + s * a[2];
    R[1][1] = c + v * a[1] * a[1];
    R[1][2] = v * a[1] * a[2] - s * a[0];
    R[2][0] = v * a[2] * a[0] - s * a[1];
    R[2][1] = v * a[2] * a[1] + s * a[0];
    R[2][2] = c + v * a[2] * a[2];
    return t;
}

static cmat3 c_mul(const cmat3 *A, const cmat3 *B)
{
    cmat3 t;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t.e[i][j] = A->e[i][0] * B->e[0][j] + A->e[i][1] * B->e[1][j] + A->e[i][2] * B->e[2][j];
    return t;
}

static void c_cross(const cplx a[3], const cplx b[3], cplx c[3])
{
    cplx t[3];
    t[0] = a[1] * b[2] - a[2] * b[1];
    t[1] = a[2] * b[0] - a[0] * b[2];
    t[2] = a[0] * b[1] - a[1] * b[0];
    memcpy(c, t, sizeof t);
}

/* Base-frame kinematics: C[k] base <- k, p[k] = O_k from O_0, c[k] = centre of mass from
 * O_0, n[k] = joint axis k in base components (revolute: rotation axis; prismatic: slide
 * direction). */
typedef struct {
    cmat3 C[NB];
    cplx p[NB][3];
    cplx c[NB][3];
    cplx n[NB][3];
} ckin;

static void c_kinematics(const orc_model *m, const cplx *theta, ckin *K)
{
    memset(K, 0, sizeof *K);
    for (int i = 0; i < 3; i++) K->C[0].e[i][i] = 1.0;
    for (int k = 0; k <= m->n; k++) {
        if (k > 0) {
            const int p = orc_parent(m, k);
            mat3 Rq = quat_mat(m->q[k]);
            double a[3];
            cmat3 Rc, Rot, A;
            cplx off[3] = {0.0, 0.0, 0.0};
            unit_axis(m->axis[k], a);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) Rc.e[i][j] = Rq.e[i][j];
            if (prismatic(m, k)) {
                /* A = R(q), offset b + R(q) a theta in the parent frame */
                A = Rc;
                for (int i = 0; i < 3; i++)
                    off[i] = m->b[k][i] + (Rq.e[i][0] * a[0] + Rq.e[i][1] * a[1] + Rq.e[i][2] * a[2]) * theta[k - 1];
            } else {
                Rot = c_rodrigues(a, theta[k - 1]);
                A = c_mul(&Rc, &Rot);
            }
            K->C[k] = c_mul(&K->C[p], &A);
            for (int i = 0; i < 3; i++) {
                K->p[k][i] = K->p[p][i];
                if (prismatic(m, k))
                    for (int j = 0; j < 3; j++) K->p[k][i] += K->C[p].e[i][j] * off[j];
                else
                    for (int j = 0; j < 3; j++) K->p[k][i] += K->C[p].e[i][j] * m->b[k][j];
                K->n[k][i] = K->C[k].e[i][0] * a[0] + K->C[k].e[i][1] * a[1] + K->C[k].e[i][2] * a[2];
            }
        }
        for (int i = 0; i < 3; i++) {
            K->c[k][i] = K->p[k][i];
            for (int j = 0; j < 3; j++) K->c[k][i] += K->C[k].e[i][j] * m->com[k][j];
        }
    }
}

/* Analytic Jacobian of body k: v_cm = Jv V, w = Jw V (base components).
 * v_0 columns: v = e_i; w_0 columns: w = e_i, v = e_i x c_k;
 * joint j on the path from the base to k (k in the subtree of j): revolute w = n_j,
 * v = n_j x (c_k - p_j); prismatic w = 0, v = n_j. Other joints: zero columns. */
static void c_jacobian(const orc_model *m, const ckin *K, int k, cplx Jv[3][ORC_MAX_DOF],
                       cplx Jw[3][ORC_MAX_DOF])
{
    int dof = 6 + m->n;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < dof; j++) Jv[i][j] = Jw[i][j] = 0.0;
    for (int i = 0; i < 3; i++) {
        cplx e[3] = {0.0, 0.0, 0.0}, col[3];
        e[i] = 1.0;
        Jv[i][i] = 1.0;
        Jw[i][3 + i] = 1.0;
        c_cross(e, K->c[k], col);
        for (int r = 0; r < 3; r++) Jv[r][3 + i] = col[r];
    }
    for (int j = 1; j <= k; j++) {
        cplx d[3], col[3];
        if (!orc_in_subtree(m, j, k)) continue;
        if (prismatic(m, j)) {
            for (int r = 0; r < 3; r++) Jv[r][5 + j] = K->n[j][r];
            continue;
        }
        for (int r = 0; r < 3; r++) d[r] = K->c[k][r] - K->p[j][r];
        c_cross(K->n[j], d, col);
        for (int r = 0; r < 3; r++) {
            Jv[r][5 + j] = col[r];
            Jw[r][5 + j] = K->n[j][r];
        }
    }
}

/* M = sum_k m_k Jv^T Jv + G^T I_k G with G = C_k^T Jw (body-frame partial angular velocities). */
static void c_mass_matrix(const orc_model *m, const cplx *theta, cplx *M)
{
    int dof = 6 + m->n;
    ckin K;
    c_kinematics(m, theta, &K);
    for (int i = 0; i < dof * dof; i++) M[i] = 0.0;
    for (int k = 0; k <= m->n; k++) {
        cplx Jv[3][ORC_MAX_DOF], Jw[3][ORC_MAX_DOF], G[3][ORC_MAX_DOF], IG[3][ORC_MAX_DOF];
        c_jacobian(m, &K, k, Jv, Jw);
        for (int r = 0; r < 3; r++)
            for (int j = 0; j < dof; j++)
                G[r][j] = K.C[k].e[0][r] * Jw[0][j] + K.C[k].e[1][r] * Jw[1][j] + K.C[k].e[2][r] * Jw[2][j];
        for (int r = 0; r < 3; r++)
            for (int j = 0; j < dof; j++)
                IG[r][j] = m->inertia[k][r][0] * G[0][j] + m->inertia[k][r][1] * G[1][j] +
                           m->inertia[k][r][2] * G[2][j];
        for (int i = 0; i < dof; i++)
            for (int j = 0; j < dof; j++) {
                cplx s = 0.0;
                for (int r = 0; r < 3; r++) s += m->mass[k] * Jv[r][i] * Jv[r][j] + G[r][i] * IG[r][j];
                M[i * dof + j] += s;
            }
    }
}

void orc_mass_matrix(const orc_model *model, const double *theta, double *M)
{
    int dof = orc_dof(model);
    cplx th[ORC_MAX] = {0.0}, Mc[ORC_MAX_DOF * ORC_MAX_DOF];
    for (int k = 0; k < model->n; k++) th[k] = theta[k];
    c_mass_matrix(model, th, Mc);
    for (int i = 0; i < dof * dof; i++) M[i] = creal(Mc[i]);
}

/* Complex step: dM/dt = Im M(theta + i h thetadot) / h, no subtraction error. */
void orc_mass_matrix_rate(const orc_model *model, const double *theta, const double *thetadot,
                          double *Mdot)
{
    const double h = 1e-20;
    int dof = orc_dof(model);
    cplx th[ORC_MAX] = {0.0}, Mc[ORC_MAX_DOF * ORC_MAX_DOF];
    for (int k = 0; k < model->n; k++) th[k] = theta[k] + h * thetadot[k] * (cplx)_Complex_I;
    c_mass_matrix(model, th, Mc);
    for (int i = 0; i < dof * dof; i++) Mdot[i] = cimag(Mc[i]) / h;
}

/* ---- real kinematics (same definitions as ckin, plus inertias in base components) ---- */

typedef struct {
    mat3 C[NB];
    double p[NB][3];
    double s[NB][3];   /* C_k r_k: centre of mass from O_k */
    double c[NB][3];
    double n[NB][3];
    mat3 Ib[NB];
} kin;

static void kinematics(const orc_model *m, const double *theta, kin *K)
{
    memset(K, 0, sizeof *K);
    for (int i = 0; i < 3; i++) K->C[0].e[i][i] = 1.0;
    for (int k = 0; k <= m->n; k++) {
        mat3 Jk = m_from(m->inertia[k]);
        if (k > 0) {
            const int p = orc_parent(m, k);
            mat3 Rq = quat_mat(m->q[k]), Rot, A;
            double a[3], d[3], off[3];
            cmat3 Rc;
            unit_axis(m->axis[k], a);
            if (prismatic(m, k)) {
                double ra[3];
                A = Rq;
                m_vec(&Rq, a, ra);
                for (int i = 0; i < 3; i++) off[i] = m->b[k][i] + ra[i] * theta[k - 1];
            } else {
                Rc = c_rodrigues(a, theta[k - 1]);
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) Rot.e[i][j] = creal(Rc.e[i][j]);
                A = m_mul(&Rq, &Rot);
                memcpy(off, m->b[k], sizeof off);
            }
            K->C[k] = m_mul(&K->C[p], &A);
            m_vec(&K->C[p], off, d);
            v_add(K->p[p], d, K->p[k]);
            m_vec(&K->C[k], a, K->n[k]);
        }
        m_vec(&K->C[k], m->com[k], K->s[k]);
        v_add(K->p[k], K->s[k], K->c[k]);
        K->Ib[k] = m_congruence(&K->C[k], &Jk);
    }
}

/* Body velocities (base components), parent p of k: revolute w_k = w_p + thetadot_k n_k,
 * v(O_k) = v(O_p) + w_p x (p_k - p_p); prismatic w_k = w_p,
 * v(O_k) = v(O_p) + w_p x (p_k - p_p) + thetadot_k n_k; v_cm = v(O_k) + w_k x s_k. */
typedef struct {
    double w[NB][3];
    double vo[NB][3];
    double vc[NB][3];
    double rate[NB];   /* thetadot_k (rate[0] unused) */
} vel;

static void velocities(const orc_model *m, const kin *K, const double *V, vel *W)
{
    for (int i = 0; i < 3; i++) {
        W->vo[0][i] = V[i];
        W->w[0][i] = V[3 + i];
    }
    W->rate[0] = 0.0;
    for (int k = 1; k <= m->n; k++) W->rate[k] = V[5 + k];
    for (int k = 1; k <= m->n; k++) {
        const int p = orc_parent(m, k);
        double d[3], t[3];
        if (prismatic(m, k)) {
            for (int i = 0; i < 3; i++) W->w[k][i] = W->w[p][i];
        } else {
            for (int i = 0; i < 3; i++) W->w[k][i] = W->w[p][i] + V[5 + k] * K->n[k][i];
        }
        v_sub(K->p[k], K->p[p], d);
        v_cross(W->w[p], d, t);
        v_add(W->vo[p], t, W->vo[k]);
        if (prismatic(m, k))
            for (int i = 0; i < 3; i++) W->vo[k][i] += V[5 + k] * K->n[k][i];
    }
    for (int k = 0; k <= m->n; k++) {
        double t[3];
        v_cross(W->w[k], K->s[k], t);
        v_add(W->vo[k], t, W->vc[k]);
    }
}

void orc_body_velocities(const orc_model *model, const double *theta, const double *V,
                         double w[][3], double vcm[][3])
{
    kin K;
    vel W;
    kinematics(model, theta, &K);
    velocities(model, &K, V, &W);
    for (int k = 0; k <= model->n; k++)
        for (int i = 0; i < 3; i++) {
            w[k][i] = W.w[k][i];
            vcm[k][i] = W.vc[k][i];
        }
}

void orc_forward_kinematics(const orc_model *model, const double R0[3], const double q0[4],
                            const double *theta, double pos[][3], double rot[][3][3])
{
    mat3 Rb = quat_mat(q0);
    kin K;
    kinematics(model, theta, &K);
    for (int k = 0; k <= model->n; k++) {
        double x[3];
        mat3 Ck = m_mul(&Rb, &K.C[k]);
        m_vec(&Rb, K.p[k], x);
        v_add(R0, x, pos[k]);
        memcpy(rot[k], Ck.e, sizeof Ck.e);
    }
}

/* Transpose-Jacobian projection of per-body wrenches (force F_k through the centre of mass,
 * moment T_k; base components) onto the generalised speeds:
 * Q_v0 = sum F_k, Q_w0 = sum (c_k x F_k + T_k), sums over the subtree of j:
 * revolute Q_j = n_j . sum ((c_k - p_j) x F_k + T_k), prismatic Q_j = n_j . sum F_k. */
typedef struct {
    double F[NB][3];
    double T[NB][3];
} wrenches;

static void project(const orc_model *m, const kin *K, const wrenches *X, double *Q)
{
    const double(*F)[3] = X->F, (*T)[3] = X->T;
    for (int i = 0; i < 6 + m->n; i++) Q[i] = 0.0;
    for (int k = 0; k <= m->n; k++) {
        double mo[3];
        v_cross(K->c[k], F[k], mo);
        for (int i = 0; i < 3; i++) {
            Q[i] += F[k][i];
            Q[3 + i] += mo[i] + T[k][i];
        }
    }
    for (int j = 1; j <= m->n; j++) {
        double sum[3] = {0.0, 0.0, 0.0};
        for (int k = j; k <= m->n; k++) {
            double d[3], mo[3];
            if (!orc_in_subtree(m, j, k)) continue;
            if (prismatic(m, j)) {
                for (int i = 0; i < 3; i++) sum[i] += F[k][i];
                continue;
            }
            v_sub(K->c[k], K->p[j], d);
            v_cross(d, F[k], mo);
            for (int i = 0; i < 3; i++) sum[i] += mo[i] + T[k][i];
        }
        Q[5 + j] = v_dot(K->n[j], sum);
    }
}

/* Applied loads as wrenches at the centres of mass: F = C f, T = C tau + (C rho - s) x F;
 * joint torques and forces act only on their own generalised speed (equal and opposite on
 * the parent and the child: their power is u_k thetadot_k). */
static void applied_force(const orc_model *m, const kin *K, const orc_loads *L, double *Q)
{
    wrenches X = {{{0.0}}, {{0.0}}};
    double(*F)[3] = X.F, (*T)[3] = X.T;
    if (!L) {
        for (int i = 0; i < 6 + m->n; i++) Q[i] = 0.0;
        return;
    }
    for (int k = 0; k <= m->n; k++) {
        double x[3], arm[3], mo[3];
        m_vec(&K->C[k], L->f[k], F[k]);
        m_vec(&K->C[k], L->tau[k], T[k]);
        m_vec(&K->C[k], L->rho[k], x);
        v_sub(x, K->s[k], arm);
        v_cross(arm, F[k], mo);
        v_add(T[k], mo, T[k]);
    }
    project(m, K, &X, Q);
    for (int k = 1; k <= m->n; k++) Q[5 + k] += L->u[k];
}

void orc_generalized_force(const orc_model *model, const double *theta, const orc_loads *loads,
                           double *Q)
{
    kin K;
    kinematics(model, theta, &K);
    applied_force(model, &K, loads, Q);
}

/* Velocity-dependent inertia forces b = sum_k J_k^T [m a_k; I alpha_k + w_k x I w_k] with the
 * accelerations at Vdot = 0, parent p of k, d = p_k - p_p: a(O_0) = w_0 x v_0, alpha_0 = 0;
 * revolute: alpha_k = alpha_p + thetadot_k w_p x n_k = alpha_p + w_p x w_k,
 *   a(O_k) = a(O_p) + alpha_p x d + w_p x (w_p x d);
 * prismatic (d' = w_p x d + thetadot n_k, n_k' = w_p x n_k): alpha_k = alpha_p,
 *   a(O_k) = a(O_p) + alpha_p x d + w_p x (w_p x d) + 2 thetadot_k w_p x n_k;
 * a_cm = a(O_k) + alpha_k x s_k + w_k x (w_k x s_k). */
static void bias_force(const orc_model *m, const kin *K, const vel *W, double *b)
{
    double al[NB][3], ao[NB][3];
    wrenches X = {{{0.0}}, {{0.0}}};
    double(*F)[3] = X.F, (*T)[3] = X.T;
    v_cross(W->w[0], W->vo[0], ao[0]);
    for (int i = 0; i < 3; i++) al[0][i] = 0.0;
    for (int k = 1; k <= m->n; k++) {
        const int p = orc_parent(m, k);
        double d[3], t1[3], t2[3], ww[3];
        v_cross(W->w[p], W->w[k], ww);
        v_add(al[p], ww, al[k]);
        v_sub(K->p[k], K->p[p], d);
        v_cross(al[p], d, t1);
        v_cross(W->w[p], d, t2);
        v_cross(W->w[p], t2, t2);
        for (int i = 0; i < 3; i++) ao[k][i] = ao[p][i] + t1[i] + t2[i];
        if (prismatic(m, k)) {
            double wn[3];
            v_cross(W->w[p], K->n[k], wn);
            for (int i = 0; i < 3; i++) ao[k][i] += 2.0 * W->rate[k] * wn[i];
        }
    }
    for (int k = 0; k <= m->n; k++) {
        double t1[3], t2[3], Iw[3], Ia[3], gyro[3];
        v_cross(al[k], K->s[k], t1);
        v_cross(W->w[k], K->s[k], t2);
        v_cross(W->w[k], t2, t2);
        for (int i = 0; i < 3; i++) F[k][i] = m->mass[k] * (ao[k][i] + t1[i] + t2[i]);
        m_vec(&K->Ib[k], W->w[k], Iw);
        m_vec(&K->Ib[k], al[k], Ia);
        v_cross(W->w[k], Iw, gyro);
        v_add(Ia, gyro, T[k]);
    }
    project(m, K, &X, b);
}

/* Cholesky solve of M x = r in place (M destroyed); 1 if not positive definite. */
static int cholesky_solve(int n, double *M, double *x)
{
    for (int j = 0; j < n; j++) {
        double d = M[j * n + j];
        for (int k = 0; k < j; k++) d -= M[j * n + k] * M[j * n + k];
        if (!(d > 0.0)) return 1;
        d = sqrt(d);
        M[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double s = M[i * n + j];
            for (int k = 0; k < j; k++) s -= M[i * n + k] * M[j * n + k];
            M[i * n + j] = s / d;
        }
    }
    for (int i = 0; i < n; i++) {
        double s = x[i];
        for (int k = 0; k < i; k++) s -= M[i * n + k] * x[k];
        x[i] = s / M[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (int k = i + 1; k < n; k++) s -= M[k * n + i] * x[k];
        x[i] = s / M[i * n + i];
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i])) return 1;
    return 0;
}

/* Kane: M Vdot = Q - b. Also returns Q (for the power of the loads) when Q is not NULL. */
static int dynamics(const orc_model *m, const double *theta, const double *V, const orc_loads *L,
                    double *Vdot, double *Qout)
{
    int dof = orc_dof(m);
    double M[ORC_MAX_DOF * ORC_MAX_DOF], Q[ORC_MAX_DOF], b[ORC_MAX_DOF];
    kin K;
    vel W;
    kinematics(m, theta, &K);
    velocities(m, &K, V, &W);
    bias_force(m, &K, &W, b);
    applied_force(m, &K, L, Q);
    orc_mass_matrix(m, theta, M);
    if (Qout) memcpy(Qout, Q, sizeof(double) * (size_t)dof);
    for (int i = 0; i < dof; i++) Q[i] -= b[i];
    if (cholesky_solve(dof, M, Q)) return 1;
    memcpy(Vdot, Q, sizeof(double) * (size_t)dof);
    return 0;
}

int orc_forward_dynamics(const orc_model *model, const double *theta, const double *V,
                         const orc_loads *loads, double *Vdot)
{
    return dynamics(model, theta, V, loads, Vdot, NULL);
}

void orc_momentum_rate(const orc_model *model, const double *theta, const double *V,
                       const double *Vdot, double *pdot)
{
    int dof = orc_dof(model);
    double M[ORC_MAX_DOF * ORC_MAX_DOF], Md[ORC_MAX_DOF * ORC_MAX_DOF];
    orc_mass_matrix(model, theta, M);
    orc_mass_matrix_rate(model, theta, V + 6, Md);
    for (int i = 0; i < dof; i++) {
        double s = 0.0;
        for (int j = 0; j < dof; j++) s += M[i * dof + j] * Vdot[j] + Md[i * dof + j] * V[j];
        pdot[i] = s;
    }
}

/* ---- finite-difference mass matrix ---- */

/* Partial velocity of the centre of mass and partial angular velocity (from dC/dtheta C^T,
 * a skew matrix) of every body with respect to joint j, by the 4th-order central stencil
 * f' = (8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / (12 h). */
static void fd_joint_partials(const orc_model *m, const double *theta, const kin *K0, int j,
                              double dv[][3], double dw[][3])
{
    const double h = 1e-3;
    static const double off[4] = {1.0, -1.0, 2.0, -2.0};
    static const double wt[4] = {8.0, -8.0, -1.0, 1.0};
    double dC[NB][3][3];
    memset(dC, 0, sizeof dC);
    for (int k = 0; k <= m->n; k++)
        for (int i = 0; i < 3; i++) dv[k][i] = 0.0;
    for (int s = 0; s < 4; s++) {
        double th[ORC_MAX];
        kin K;
        memcpy(th, theta, sizeof(double) * (size_t)m->n);
        th[j - 1] += off[s] * h;
        kinematics(m, th, &K);
        for (int k = 0; k <= m->n; k++)
            for (int i = 0; i < 3; i++) {
                dv[k][i] += wt[s] * K.c[k][i] / (12.0 * h);
                for (int l = 0; l < 3; l++) dC[k][i][l] += wt[s] * K.C[k].e[i][l] / (12.0 * h);
            }
    }
    for (int k = 0; k <= m->n; k++) {
        double Wm[3][3];
        for (int i = 0; i < 3; i++)
            for (int l = 0; l < 3; l++)
                Wm[i][l] = dC[k][i][0] * K0->C[k].e[l][0] + dC[k][i][1] * K0->C[k].e[l][1] +
                           dC[k][i][2] * K0->C[k].e[l][2];
        dw[k][0] = 0.5 * (Wm[2][1] - Wm[1][2]);
        dw[k][1] = 0.5 * (Wm[0][2] - Wm[2][0]);
        dw[k][2] = 0.5 * (Wm[1][0] - Wm[0][1]);
    }
}

void orc_mass_matrix_fd(const orc_model *model, const double *theta, double *M)
{
    int dof = orc_dof(model);
    double Jv[NB][3][ORC_MAX_DOF], Jw[NB][3][ORC_MAX_DOF];
    kin K;
    kinematics(model, theta, &K);
    memset(Jv, 0, sizeof Jv);
    memset(Jw, 0, sizeof Jw);
    for (int k = 0; k <= model->n; k++)
        for (int i = 0; i < 3; i++) {
            double e[3] = {0.0, 0.0, 0.0}, col[3];
            e[i] = 1.0;
            v_cross(e, K.c[k], col);
            Jv[k][i][i] = 1.0;
            Jw[k][i][3 + i] = 1.0;
            for (int r = 0; r < 3; r++) Jv[k][r][3 + i] = col[r];
        }
    for (int j = 1; j <= model->n; j++) {
        double dv[NB][3], dw[NB][3];
        fd_joint_partials(model, theta, &K, j, dv, dw);
        for (int k = 0; k <= model->n; k++)
            for (int r = 0; r < 3; r++) {
                Jv[k][r][5 + j] = dv[k][r];
                Jw[k][r][5 + j] = dw[k][r];
            }
    }
    for (int i = 0; i < dof * dof; i++) M[i] = 0.0;
    for (int k = 0; k <= model->n; k++)
        for (int i = 0; i < dof; i++)
            for (int j = 0; j < dof; j++) {
                double s = 0.0;
                for (int r = 0; r < 3; r++) {
                    s += model->mass[k] * Jv[k][r][i] * Jv[k][r][j];
                    for (int l = 0; l < 3; l++) s += Jw[k][r][i] * K.Ib[k].e[r][l] * Jw[k][l][j];
                }
                M[i * dof + j] += s;
            }
}

/* ---- momenta and energy from body velocities ---- */

/* Angular momentum about point o of the subtree of k0: sum (c_k - o) x m_k v_k + I_k w_k. */
static void angular_momentum(const orc_model *m, const kin *K, const vel *W, int k0,
                             const double o[3], double H[3])
{
    H[0] = H[1] = H[2] = 0.0;
    for (int k = k0; k <= m->n; k++) {
        double d[3], mv[3], t[3], Iw[3];
        if (!orc_in_subtree(m, k0, k)) continue;
        v_sub(K->c[k], o, d);
        for (int i = 0; i < 3; i++) mv[i] = m->mass[k] * W->vc[k][i];
        v_cross(d, mv, t);
        m_vec(&K->Ib[k], W->w[k], Iw);
        for (int i = 0; i < 3; i++) H[i] += t[i] + Iw[i];
    }
}

void orc_momentum(const orc_model *model, const double *theta, const double *V, double *p)
{
    kin K;
    vel W;
    kinematics(model, theta, &K);
    velocities(model, &K, V, &W);
    p[0] = p[1] = p[2] = 0.0;
    for (int k = 0; k <= model->n; k++)
        for (int i = 0; i < 3; i++) p[i] += model->mass[k] * W.vc[k][i];
    angular_momentum(model, &K, &W, 0, K.p[0], p + 3);
    for (int j = 1; j <= model->n; j++) {
        double H[3] = {0.0, 0.0, 0.0};
        if (prismatic(model, j)) {
            /* linear momentum of the subtree of j along the slide direction */
            for (int k = j; k <= model->n; k++)
                if (orc_in_subtree(model, j, k))
                    for (int i = 0; i < 3; i++) H[i] += model->mass[k] * W.vc[k][i];
        } else {
            angular_momentum(model, &K, &W, j, K.p[j], H);
        }
        p[5 + j] = v_dot(K.n[j], H);
    }
}

/* T = sum 1/2 m |v_cm|^2 + 1/2 w . I w */
double orc_kinetic_energy(const orc_model *model, const double *theta, const double *V)
{
    double T = 0.0;
    kin K;
    vel W;
    kinematics(model, theta, &K);
    velocities(model, &K, V, &W);
    for (int k = 0; k <= model->n; k++) {
        double Iw[3];
        m_vec(&K.Ib[k], W.w[k], Iw);
        T += 0.5 * model->mass[k] * v_dot(W.vc[k], W.vc[k]) + 0.5 * v_dot(W.w[k], Iw);
    }
    return T;
}

/* Per body in inertial components: P += m v, H += x_cm x m v + (R I_b R^T)(R w). */
void orc_inertial_momentum(const orc_model *model, const double R0[3], const double q0[4],
                           const double *theta, const double *V, double P_inertial[3],
                           double H_inertial[3])
{
    mat3 Rb = quat_mat(q0);
    kin K;
    vel W;
    kinematics(model, theta, &K);
    velocities(model, &K, V, &W);
    for (int i = 0; i < 3; i++) P_inertial[i] = H_inertial[i] = 0.0;
    for (int k = 0; k <= model->n; k++) {
        double x[3], v[3], w[3], Iw[3], mv[3], t[3];
        mat3 Ib = m_congruence(&Rb, &K.Ib[k]);
        m_vec(&Rb, K.c[k], x);
        v_add(R0, x, x);
        m_vec(&Rb, W.vc[k], v);
        m_vec(&Rb, W.w[k], w);
        m_vec(&Ib, w, Iw);
        for (int i = 0; i < 3; i++) mv[i] = model->mass[k] * v[i];
        v_cross(x, mv, t);
        for (int i = 0; i < 3; i++) {
            P_inertial[i] += mv[i];
            H_inertial[i] += t[i] + Iw[i];
        }
    }
}

/* ---- integration ---- */

/* y = [R0 (3), q0 (4), theta (n), V (6+n), work (1)]. */
typedef struct {
    const orc_model *m;
    const orc_loads *loads;
    orc_torque_fn torque;
    void *user;
} ode;

static int y_size(const orc_model *m)
{
    return 3 + 4 + m->n + 6 + m->n + 1;
}

static void pack(const orc_model *m, const orc_state *s, double *y)
{
    int n = m->n;
    memcpy(y, s->R0, sizeof s->R0);
    memcpy(y + 3, s->q0, sizeof s->q0);
    memcpy(y + 7, s->theta, sizeof(double) * (size_t)n);
    memcpy(y + 7 + n, s->V, sizeof(double) * (size_t)(6 + n));
    y[13 + 2 * n] = s->work;
}

static void unpack(const orc_model *m, const double *y, double t, orc_state *s)
{
    int n = m->n;
    s->t = t;
    memcpy(s->R0, y, sizeof s->R0);
    memcpy(s->q0, y + 3, sizeof s->q0);
    memcpy(s->theta, y + 7, sizeof(double) * (size_t)n);
    memcpy(s->V, y + 7 + n, sizeof(double) * (size_t)(6 + n));
    s->work = y[13 + 2 * n];
}

/* dR0/dt = R(q0) v0, dq0/dt = 1/2 q0 (x) (0, w0), dtheta/dt = thetadot, dV/dt from Kane,
 * dwork/dt = Q . V (power of all loads). */
static int ode_rhs(const ode *o, double t, const double *y, double *dy)
{
    const orc_model *m = o->m;
    int n = m->n, dof = 6 + n;
    const double *q = y + 3, *th = y + 7, *V = y + 7 + n;
    double Q[ORC_MAX_DOF];
    mat3 Rb = quat_mat(q);
    orc_loads L;
    if (o->loads)
        L = *o->loads;
    else
        memset(&L, 0, sizeof L);
    if (o->torque) {
        double u[ORC_MAX] = {0.0};
        o->torque(t, th, V + 6, u, o->user);
        for (int k = 1; k <= n; k++) L.u[k] += u[k - 1];
    }
    m_vec(&Rb, V, dy);
    dy[3] = 0.5 * (-q[1] * V[3] - q[2] * V[4] - q[3] * V[5]);
    dy[4] = 0.5 * (q[0] * V[3] + q[2] * V[5] - q[3] * V[4]);
    dy[5] = 0.5 * (q[0] * V[4] + q[3] * V[3] - q[1] * V[5]);
    dy[6] = 0.5 * (q[0] * V[5] + q[1] * V[4] - q[2] * V[3]);
    memcpy(dy + 7, V + 6, sizeof(double) * (size_t)n);
    if (dynamics(m, th, V, &L, dy + 7 + n, Q)) return 1;
    dy[7 + n + dof] = 0.0;
    for (int i = 0; i < dof; i++) dy[7 + n + dof] += Q[i] * V[i];
    return 0;
}

/* One classical RK4 step, then renormalise the quaternion. */
static int rk4_step(const ode *o, double t, double h, double *y)
{
    int ny = y_size(o->m);
    double k1[NY], k2[NY], k3[NY], k4[NY], yt[NY], s;
    if (ode_rhs(o, t, y, k1)) return 1;
    for (int i = 0; i < ny; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    if (ode_rhs(o, t + 0.5 * h, yt, k2)) return 1;
    for (int i = 0; i < ny; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    if (ode_rhs(o, t + 0.5 * h, yt, k3)) return 1;
    for (int i = 0; i < ny; i++) yt[i] = y[i] + h * k3[i];
    if (ode_rhs(o, t + h, yt, k4)) return 1;
    for (int i = 0; i < ny; i++) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    s = sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]);
    for (int i = 3; i < 7; i++) y[i] /= s;
    return 0;
}

int orc_integrate(const orc_model *model, orc_state *state, const orc_loads *loads,
                  orc_torque_fn torque, void *user, double t_end, double h)
{
    ode o;
    double y[NY], t0 = state->t, span = t_end - state->t, hh;
    long steps;
    if (!orc_model_valid(model) || !(h > 0.0) || !(span >= 0.0)) return 1;
    if (!(span > 0.0)) return 0;
    o.m = model;
    o.loads = loads;
    o.torque = torque;
    o.user = user;
    steps = (long)ceil(span / h - 1e-9);
    if (steps < 1) steps = 1;
    hh = span / (double)steps;
    pack(model, state, y);
    for (long i = 0; i < steps; i++) {
        double t = t0 + hh * (double)i;
        if (rk4_step(&o, t, hh, y)) return 1;
        unpack(model, y, t0 + hh * (double)(i + 1), state);
    }
    state->t = t_end;
    return 0;
}
