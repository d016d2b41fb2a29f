/*
 * neweul.c - the NEWEUL-note linearisation oracle (see neweul.h).
 *
 * Every kinematic quantity is a truncated Taylor polynomial in a path parameter tau,
 * f(tau) = v + d tau + dd tau^2 / 2, with complex coefficients. One pass of the explicit
 * kinematics r_i(y, t), S_i(y, t) along (y + y' tau, t + tau) gives the velocities (d) and
 * the local accelerations at y'' = 0 (dd); one pass along (y + e_j tau, t) per coordinate
 * gives the Jacobian columns J_Ti, J_Ri. All of it is analytic in y, y' and u, so the
 * linearisation is taken by complex steps (imaginary parts of y, y', u of size 1e-20).
 * Inertial components throughout; the base frame at time t is R_ref(t) exp(phi^).
 */
#include "neweul.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#define NB (ORC_MAX + 1)

typedef double _Complex cplx;

/* f(tau) = v + d tau + dd tau^2 / 2 */
typedef struct {
    cplx v, d, dd;
} tn;

typedef struct {
    tn e[3][3];
} tm;

/* ---- Taylor arithmetic ---- */

static tn tn_c(cplx x)
{
    tn r = {x, 0.0, 0.0};
    return r;
}

static tn tn_add(tn a, tn b)
{
    tn r = {a.v + b.v, a.d + b.d, a.dd + b.dd};
    return r;
}

static tn tn_sub(tn a, tn b)
{
    tn r = {a.v - b.v, a.d - b.d, a.dd - b.dd};
    return r;
}

static tn tn_scale(tn a, cplx s)
{
    tn r = {a.v * s, a.d * s, a.dd * s};
    return r;
}

static tn tn_mul(tn a, tn b)
{
    tn r = {a.v * b.v, a.v * b.d + a.d * b.v, a.v * b.dd + 2.0 * a.d * b.d + a.dd * b.v};
    return r;
}

static tn tn_sin(tn a)
{
    cplx s = csin(a.v), c = ccos(a.v);
    tn r = {s, c * a.d, c * a.dd - s * a.d * a.d};
    return r;
}

static tn tn_cos(tn a)
{
    cplx s = csin(a.v), c = ccos(a.v);
    tn r = {c, -s * a.d, -s * a.dd - c * a.d * a.d};
    return r;
}

static tm tm_identity(void)
{
    tm r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.e[i][j] = tn_c(i == j ? 1.0 : 0.0);
    return r;
}

static tm tm_mul(const tm *A, const tm *B)
{
    tm r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            tn s = tn_mul(A->e[i][0], B->e[0][j]);
            s = tn_add(s, tn_mul(A->e[i][1], B->e[1][j]));
            r.e[i][j] = tn_add(s, tn_mul(A->e[i][2], B->e[2][j]));
        }
    return r;
}

/* A x for a constant real x */
static void tm_vec_real(const tm *A, const double x[3], tn y[3])
{
    for (int i = 0; i < 3; i++) {
        tn s = tn_scale(A->e[i][0], x[0]);
        s = tn_add(s, tn_scale(A->e[i][1], x[1]));
        y[i] = tn_add(s, tn_scale(A->e[i][2], x[2]));
    }
}

static void tm_vec(const tm *A, const tn x[3], tn y[3])
{
    tn t[3];
    for (int i = 0; i < 3; i++) {
        tn s = tn_mul(A->e[i][0], x[0]);
        s = tn_add(s, tn_mul(A->e[i][1], x[1]));
        t[i] = tn_add(s, tn_mul(A->e[i][2], x[2]));
    }
    memcpy(y, t, sizeof t);
}

/* ---- real and complex 3-vector helpers ---- */

static void r_cross(const double a[3], const double b[3], double c[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof t);
}

static void c_cross(const cplx a[3], const cplx b[3], cplx c[3])
{
    cplx t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof t);
}

/* y = A x, A complex, x complex */
static void c_mat_vec(cplx A[3][3], const cplx x[3], cplx y[3])
{
    cplx t[3];
    for (int i = 0; i < 3; i++) t[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    memcpy(y, t, sizeof t);
}

static void c_mat_vec_real(cplx A[3][3], const double x[3], cplx y[3])
{
    for (int i = 0; i < 3; i++) y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
}

/* vee of the skew part of X Y^T (X, Y complex 3x3): for X = dS, Y = S this is the angular
 * velocity (or partial angular velocity) of dS S^T = w^. */
static void vee_skew_xyt(cplx X[3][3], cplx Y[3][3], cplx w[3])
{
    cplx P[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[i][j] = X[i][0] * Y[j][0] + X[i][1] * Y[j][1] + X[i][2] * Y[j][2];
    w[0] = 0.5 * (P[2][1] - P[1][2]);
    w[1] = 0.5 * (P[0][2] - P[2][0]);
    w[2] = 0.5 * (P[1][0] - P[0][1]);
}

/* ---- real rotations ---- */

static void r_mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    double t[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    memcpy(C, t, sizeof t);
}

/* exp(v^) for a real rotation vector (Rodrigues) */
static void r_expmap(const double v[3], double R[3][3])
{
    double a = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = i == j ? 1.0 : 0.0;
    if (!(a > 0.0)) return;
    double u[3] = {v[0] / a, v[1] / a, v[2] / a}, c = cos(a), s = sin(a);
    double X[3][3] = {{0.0, -u[2], u[1]}, {u[2], 0.0, -u[0]}, {-u[1], u[0], 0.0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = (i == j ? c : 0.0) + s * X[i][j] + (1.0 - c) * u[i] * u[j];
}

/* ---- explicit kinematics along a path ---- */

/* S[k] inertial <- body k, r[k] = C_k from y_b (inertial), as Taylor polynomials in tau along
 * y(tau) = y + dy tau, t(tau) = ref->t + dt tau. */
typedef struct {
    tm S[NB];
    tn r[NB][3];
} tkin;

/* exp(phi^) = 1 + A(s) phi^ + B(s) phi^2, s = phi . phi, A = sin a / a, B = (1 - cos a) / a^2
 * as power series in s (entire; no square root, so analytic at phi = 0). */
static tm t_expmap(const tn phi[3])
{
    enum { TERMS = 20 };
    double ca[TERMS], cb[TERMS], fact = 1.0;
    /* ca[k] = (-1)^k / (2k+1)!, cb[k] = (-1)^k / (2k+2)! */
    for (int k = 0; k < TERMS; k++) {
        double sign = (k % 2) ? -1.0 : 1.0;
        fact *= (double)(2 * k + 1) * (k > 0 ? (double)(2 * k) : 1.0);
        ca[k] = sign / fact;
        cb[k] = sign / (fact * (double)(2 * k + 2));
    }
    tn s = tn_add(tn_add(tn_mul(phi[0], phi[0]), tn_mul(phi[1], phi[1])), tn_mul(phi[2], phi[2]));
    tn A = tn_c(ca[TERMS - 1]), B = tn_c(cb[TERMS - 1]);
    for (int k = TERMS - 2; k >= 0; k--) {
        A = tn_add(tn_c(ca[k]), tn_mul(s, A));
        B = tn_add(tn_c(cb[k]), tn_mul(s, B));
    }
    tm X, X2, E = tm_identity();
    tn z = tn_c(0.0);
    X.e[0][0] = z;
    X.e[0][1] = tn_scale(phi[2], -1.0);
    X.e[0][2] = phi[1];
    X.e[1][0] = phi[2];
    X.e[1][1] = z;
    X.e[1][2] = tn_scale(phi[0], -1.0);
    X.e[2][0] = tn_scale(phi[1], -1.0);
    X.e[2][1] = phi[0];
    X.e[2][2] = z;
    X2 = tm_mul(&X, &X);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            E.e[i][j] = tn_add(E.e[i][j], tn_add(tn_mul(A, X.e[i][j]), tn_mul(B, X2.e[i][j])));
    return E;
}

/* Rot(a, theta) = cos 1 + sin a^ + (1 - cos) a a^T, a unit */
static tm t_rodrigues(const double a[3], tn th)
{
    tn c = tn_cos(th), s = tn_sin(th), v = tn_sub(tn_c(1.0), c);
    double X[3][3] = {{0.0, -a[2], a[1]}, {a[2], 0.0, -a[0]}, {-a[1], a[0], 0.0}};
    tm R;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            tn e = tn_add(tn_scale(s, X[i][j]), tn_scale(v, a[i] * a[j]));
            R.e[i][j] = i == j ? tn_add(e, c) : e;
        }
    return R;
}

static void unit(const double a[3], double u[3])
{
    double s = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int i = 0; i < 3; i++) u[i] = a[i] / s;
}

static void t_kinematics(const orc_model *m, const nw_reference *ref, const cplx *y, const cplx *dy,
                         double dt, tkin *K)
{
    const int n = m->n;
    tn phi[3];
    for (int i = 0; i < 3; i++) {
        phi[i].v = y[i];
        phi[i].d = dy[i];
        phi[i].dd = 0.0;
    }
    /* R_ref(t + dt tau) = R_0ref exp(t Omega^) exp(dt tau Omega^) */
    double Rq[3][3], Rt[3][3], wt[3];
    for (int i = 0; i < 3; i++) wt[i] = ref->omega[i] * ref->t;
    orc_quat_to_matrix(ref->q0, Rq);
    r_expmap(wt, Rt);
    r_mat_mul(Rq, Rt, Rt);
    const double *w = ref->omega;
    double W[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}}, W2[3][3];
    r_mat_mul(W, W, W2);
    tm Rtau, Rc, Rref, E, R0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            Rtau.e[i][j].v = i == j ? 1.0 : 0.0;
            Rtau.e[i][j].d = dt * W[i][j];
            Rtau.e[i][j].dd = dt * dt * W2[i][j];
            Rc.e[i][j] = tn_c(Rt[i][j]);
        }
    Rref = tm_mul(&Rc, &Rtau);
    E = t_expmap(phi);
    R0 = tm_mul(&Rref, &E);

    /* chain in base components: C_k base <- k, p_k = O_k from O_0, c_k = C_k from O_0 */
    tm C = tm_identity();
    tn p[3] = {tn_c(0.0), tn_c(0.0), tn_c(0.0)}, c[3];
    for (int k = 0; k <= n; k++) {
        if (k > 0) {
            double Rk[3][3], a[3];
            tm Rqk, Rot, A;
            tn d[3], th;
            orc_quat_to_matrix(m->q[k], Rk);
            unit(m->axis[k], a);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) Rqk.e[i][j] = tn_c(Rk[i][j]);
            th.v = ref->theta[k - 1] + y[2 + k];
            th.d = dy[2 + k];
            th.dd = 0.0;
            Rot = t_rodrigues(a, th);
            A = tm_mul(&Rqk, &Rot);
            tm_vec_real(&C, m->b[k], d);
            for (int i = 0; i < 3; i++) p[i] = tn_add(p[i], d[i]);
            C = tm_mul(&C, &A);
        }
        tm_vec_real(&C, m->com[k], c);
        for (int i = 0; i < 3; i++) c[i] = tn_add(c[i], p[i]);
        K->S[k] = tm_mul(&R0, &C);
        tm_vec(&R0, c, K->r[k]);
    }
}

/* ---- loads ---- */

static void joint_torques_c(const orc_model *m, const nw_loads *L, const cplx *theta,
                            const cplx *thetadot, cplx *tau)
{
    const int n = m->n;
    for (int k = 1; k <= n; k++) {
        cplx t = L->body.u[k] - L->spring_k[k] * (theta[k - 1] - L->spring_theta0[k]) -
                 L->damper_c[k] * thetadot[k - 1];
        if (L->pd)
            for (int j = 0; j < n; j++)
                t -= L->Kp[k - 1][j] * (theta[j] - L->theta_d[j]) + L->Kd[k - 1][j] * thetadot[j];
        tau[k - 1] = t;
    }
}

void nw_loads_zero(nw_loads *loads)
{
    memset(loads, 0, sizeof *loads);
}

void nw_joint_torques(const orc_model *model, const nw_loads *loads, const double *theta,
                      const double *thetadot, double *tau)
{
    cplx th[ORC_MAX] = {0.0}, thd[ORC_MAX] = {0.0}, t[ORC_MAX] = {0.0};
    for (int k = 0; k < model->n; k++) {
        th[k] = theta[k];
        thd[k] = thetadot[k];
    }
    joint_torques_c(model, loads, th, thd, t);
    for (int k = 0; k < model->n; k++) tau[k] = creal(t[k]);
}

/* ---- the reduced equations (15)-(18) ---- */

static void reduced_c(const orc_model *m, const nw_reference *ref, const nw_loads *L,
                      const cplx *y, const cplx *yd, const cplx *u, cplx *Mred, cplx *kred,
                      cplx *qred)
{
    const int n = m->n, f = 3 + n;
    static const nw_loads none; /* zero loads (read-only) */
    if (!L) L = &none;
    tkin Kf, Kj;
    cplx JT[NB][3][NW_MAX], JR[NB][3][NW_MAX];

    t_kinematics(m, ref, y, yd, 1.0, &Kf);
    for (int j = 0; j < f; j++) {
        cplx e[NW_MAX] = {0.0};
        e[j] = 1.0;
        t_kinematics(m, ref, y, e, 0.0, &Kj);
        for (int k = 0; k <= n; k++) {
            cplx dS[3][3], Sv[3][3], col[3];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    dS[a][b] = Kj.S[k].e[a][b].d;
                    Sv[a][b] = Kj.S[k].e[a][b].v;
                }
            vee_skew_xyt(dS, Sv, col);
            for (int a = 0; a < 3; a++) {
                JT[k][a][j] = Kj.r[k][a].d;
                JR[k][a][j] = col[a];
            }
        }
    }

    double mtot = 0.0;
    for (int k = 0; k <= n; k++) mtot += m->mass[k];

    /* body quantities of the motion: S, w, alpha, a (inertial), I in inertial components */
    cplx S[NB][3][3], Iin[NB][3][3], kF[NB][3], kT[NB][3], ac[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k <= n; k++) {
        cplx dS[3][3], ddS[3][3], w[3], al[3], Iw[3], Ia[3], g[3];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                S[k][a][b] = Kf.S[k].e[a][b].v;
                dS[a][b] = Kf.S[k].e[a][b].d;
                ddS[a][b] = Kf.S[k].e[a][b].dd;
            }
        vee_skew_xyt(dS, S[k], w);
        vee_skew_xyt(ddS, S[k], al);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                cplx s = 0.0;
                for (int c = 0; c < 3; c++)
                    for (int d = 0; d < 3; d++) s += S[k][a][c] * m->inertia[k][c][d] * S[k][b][d];
                Iin[k][a][b] = s;
            }
        c_mat_vec(Iin[k], w, Iw);
        c_mat_vec(Iin[k], al, Ia);
        c_cross(w, Iw, g);
        for (int a = 0; a < 3; a++) {
            kF[k][a] = m->mass[k] * Kf.r[k][a].dd;
            kT[k][a] = Ia[a] + g[a];
            ac[a] += kF[k][a] / mtot;
        }
    }

    /* applied forces f_k at C_k and moments l_k about C_k, inertial */
    cplx fk[NB][3], lk[NB][3], Ftot[3] = {0.0, 0.0, 0.0};
    memset(fk, 0, sizeof fk);
    memset(lk, 0, sizeof lk);
    for (int k = 0; k <= n; k++) {
        double arm[3], mo[3];
        cplx F[3], Mo[3], T[3];
        for (int a = 0; a < 3; a++) arm[a] = L->body.rho[k][a] - m->com[k][a];
        r_cross(arm, L->body.f[k], mo);
        c_mat_vec_real(S[k], L->body.f[k], F);
        c_mat_vec_real(S[k], mo, Mo);
        c_mat_vec_real(S[k], L->body.tau[k], T);
        for (int a = 0; a < 3; a++) {
            fk[k][a] += F[a];
            lk[k][a] += Mo[a] + T[a];
        }
    }
    if (u) {
        /* base force F_0 at O_0 and moment G_0, base frame */
        cplx F0[3], G0[3], F[3], arm[3], mo[3], G[3];
        for (int a = 0; a < 3; a++) {
            F0[a] = u[n + a];
            G0[a] = u[n + 3 + a];
        }
        c_mat_vec(S[0], F0, F);
        c_mat_vec(S[0], G0, G);
        for (int a = 0; a < 3; a++) {
            cplx s = 0.0;
            for (int b = 0; b < 3; b++) s += S[0][a][b] * m->com[0][b];
            arm[a] = -s; /* O_0 from C_0 */
        }
        c_cross(arm, F, mo);
        for (int a = 0; a < 3; a++) {
            fk[0][a] += F[a];
            lk[0][a] += mo[a] + G[a];
        }
    }
    {
        cplx th[ORC_MAX], thd[ORC_MAX], tau[ORC_MAX];
        for (int k = 0; k < n; k++) {
            th[k] = ref->theta[k] + y[3 + k];
            thd[k] = yd[3 + k];
        }
        joint_torques_c(m, L, th, thd, tau);
        for (int k = 1; k <= n; k++) {
            double ax[3];
            cplx aI[3], t = tau[k - 1] + (u ? u[k - 1] : 0.0);
            unit(m->axis[k], ax);
            c_mat_vec_real(S[k], ax, aI);
            for (int a = 0; a < 3; a++) {
                lk[k][a] += t * aI[a];
                lk[k - 1][a] -= t * aI[a];
            }
        }
    }
    for (int k = 0; k <= n; k++)
        for (int a = 0; a < 3; a++) Ftot[a] += fk[k][a];

    /* projections (17), (18) */
    for (int j = 0; j < f; j++) {
        cplx ks = 0.0, qs = 0.0;
        for (int k = 0; k <= n; k++)
            for (int a = 0; a < 3; a++) {
                ks += (kF[k][a] - m->mass[k] * ac[a]) * JT[k][a][j] + kT[k][a] * JR[k][a][j];
                qs += (fk[k][a] - m->mass[k] / mtot * Ftot[a]) * JT[k][a][j] + lk[k][a] * JR[k][a][j];
            }
        if (kred) kred[j] = ks;
        if (qred) qred[j] = qs;
    }

    /* (16) */
    if (Mred) {
        cplx P[3][NW_MAX];
        for (int a = 0; a < 3; a++)
            for (int j = 0; j < f; j++) {
                cplx s = 0.0;
                for (int k = 0; k <= n; k++) s += m->mass[k] * JT[k][a][j];
                P[a][j] = s;
            }
        for (int i = 0; i < f; i++)
            for (int j = 0; j < f; j++) {
                cplx s = 0.0;
                for (int k = 0; k <= n; k++) {
                    cplx Ij[3], col[3];
                    for (int a = 0; a < 3; a++) {
                        s += m->mass[k] * JT[k][a][i] * JT[k][a][j];
                        col[a] = JR[k][a][j];
                    }
                    c_mat_vec(Iin[k], col, Ij);
                    for (int a = 0; a < 3; a++) s += JR[k][a][i] * Ij[a];
                }
                for (int a = 0; a < 3; a++) s -= P[a][i] * P[a][j] / mtot;
                Mred[i * f + j] = s;
            }
    }
}

void nw_reduced_equations(const orc_model *model, const nw_reference *ref, const nw_loads *loads,
                          const double *y, const double *yd, const double *u, double *M,
                          double *k, double *q)
{
    const int f = 3 + model->n;
    cplx yc[NW_MAX], ydc[NW_MAX], uc[NW_MAX_U], Mc[NW_MAX * NW_MAX], kc[NW_MAX], qc[NW_MAX];
    for (int i = 0; i < f; i++) {
        yc[i] = y[i];
        ydc[i] = yd[i];
    }
    for (int i = 0; i < model->n + 6; i++) uc[i] = u ? u[i] : 0.0;
    reduced_c(model, ref, loads, yc, ydc, uc, M ? Mc : NULL, kc, qc);
    for (int i = 0; i < f; i++) {
        if (k) k[i] = creal(kc[i]);
        if (q) q[i] = creal(qc[i]);
        if (M)
            for (int j = 0; j < f; j++) M[i * f + j] = creal(Mc[i * f + j]);
    }
}

void nw_base_kinematics(const orc_model *model, const nw_reference *ref, const double *y,
                        const double *yd, double R0[3][3], double w0[3], double wdot_bar[3],
                        double Jphi[3][3])
{
    const int f = 3 + model->n;
    cplx yc[NW_MAX], ydc[NW_MAX], S[3][3], dS[3][3], ddS[3][3], w[3], al[3];
    tkin K;
    for (int i = 0; i < f; i++) {
        yc[i] = y[i];
        ydc[i] = yd[i];
    }
    t_kinematics(model, ref, yc, ydc, 1.0, &K);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            S[a][b] = K.S[0].e[a][b].v;
            dS[a][b] = K.S[0].e[a][b].d;
            ddS[a][b] = K.S[0].e[a][b].dd;
            R0[a][b] = creal(S[a][b]);
        }
    vee_skew_xyt(dS, S, w);
    vee_skew_xyt(ddS, S, al);
    for (int a = 0; a < 3; a++) {
        w0[a] = creal(S[0][a] * w[0] + S[1][a] * w[1] + S[2][a] * w[2]);
        wdot_bar[a] = creal(S[0][a] * al[0] + S[1][a] * al[1] + S[2][a] * al[2]);
    }
    for (int j = 0; j < 3; j++) {
        cplx e[NW_MAX] = {0.0}, Sv[3][3], col[3];
        e[j] = 1.0;
        t_kinematics(model, ref, yc, e, 0.0, &K);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                dS[a][b] = K.S[0].e[a][b].d;
                Sv[a][b] = K.S[0].e[a][b].v;
            }
        vee_skew_xyt(dS, Sv, col);
        for (int a = 0; a < 3; a++)
            Jphi[a][j] = creal(Sv[0][a] * col[0] + Sv[1][a] * col[1] + Sv[2][a] * col[2]);
    }
}

/* ---- linearisation by complex steps ---- */

int nw_second_order_form(const orc_model *model, const nw_reference *ref, const nw_loads *loads,
                         nw_second_order *out)
{
    const double h = 1e-20;
    const int n = model->n, f = 3 + n, nu = n + 6;
    cplx y[NW_MAX] = {0.0}, yd[NW_MAX] = {0.0}, u[NW_MAX_U] = {0.0};
    cplx Mc[NW_MAX * NW_MAX], kc[NW_MAX], qc[NW_MAX];
    if (n < 0 || n > ORC_MAX) return 1;
    /* serial chains of revolute joints only */
    if (model->tree)
        for (int k = 1; k <= n; k++)
            if (model->parent[k] != k - 1) return 1;
    for (int k = 1; k <= n; k++)
        if (model->type[k] != ORC_REVOLUTE) return 1;
    memset(out, 0, sizeof *out);
    out->f = f;
    out->nu = nu;
    reduced_c(model, ref, loads, y, yd, u, Mc, kc, qc);
    for (int i = 0; i < f; i++) {
        out->h0[i] = creal(qc[i] - kc[i]);
        for (int j = 0; j < f; j++) out->M[i][j] = creal(Mc[i * f + j]);
    }
    for (int j = 0; j < f; j++) {
        y[j] = h * _Complex_I;
        reduced_c(model, ref, loads, y, yd, u, NULL, kc, qc);
        for (int i = 0; i < f; i++) out->S[i][j] = cimag(kc[i] - qc[i]) / h;
        y[j] = 0.0;
        yd[j] = h * _Complex_I;
        reduced_c(model, ref, loads, y, yd, u, NULL, kc, qc);
        for (int i = 0; i < f; i++) out->C[i][j] = cimag(kc[i] - qc[i]) / h;
        yd[j] = 0.0;
    }
    for (int j = 0; j < nu; j++) {
        u[j] = h * _Complex_I;
        reduced_c(model, ref, loads, y, yd, u, NULL, kc, qc);
        for (int i = 0; i < f; i++) out->H[i][j] = cimag(qc[i]) / h;
        u[j] = 0.0;
    }
    for (int i = 0; i < f; i++)
        for (int j = 0; j < f; j++) {
            out->D[i][j] = 0.5 * (out->C[i][j] + out->C[j][i]);
            out->G[i][j] = 0.5 * (out->C[i][j] - out->C[j][i]);
            out->K[i][j] = 0.5 * (out->S[i][j] + out->S[j][i]);
            out->N[i][j] = 0.5 * (out->S[i][j] - out->S[j][i]);
        }
    for (int i = 0; i < f; i++)
        for (int j = 0; j < f; j++)
            if (!isfinite(out->M[i][j]) || !isfinite(out->C[i][j]) || !isfinite(out->S[i][j]))
                return 1;
    return 0;
}
