/* test_second_order_oracle.c - msd_second_order_form against the independent NEWEUL-note oracle
 * (tests/oracle/neweul.c: explicit kinematics r_i(y, t), S_i(y, t), Jacobians and local
 * accelerations by forward-mode differentiation, the reduced equations (15)-(18) with the
 * translation eliminated through the total linear momentum, linearised by complex steps; no
 * code shared with src/).
 *
 * Every comparison is at a TRUE steady motion, built here: a random chain at random joint
 * angles, Omega along a principal axis of the locked system's inertia about its centre of
 * mass, the base velocity that keeps the centre of mass fixed (or drifting uniformly), and
 * joint springs whose neutral angles balance the centrifugal (and follower-load) joint torques
 * (computed with the oracle and confirmed by the Kane forward dynamics of oracle.c: the
 * accelerations vanish). Errors are relative to the largest entry of each oracle matrix;
 * a matrix that is structurally zero (D without dampers, G at rest, N for conservative
 * loads) is measured against its companion: sqrt(max|M| max|K + N|) (or max|D + G|,
 * max|M| |Omega|) for D, G, and max|K + N| (or max|M| Omega^2) for K, N.
 *
 * Cases: the oracle's own checks (Schur complement of the Kane mass matrix, the textbook
 * Euler linearisation, the nonlinear reduced equations against Kane's forward dynamics away
 * from equilibrium, complex steps against central differences, independence of the time);
 * (1) Omega = 0, springs and dampers; (2) steady spin, springs; (3) dampers and a PD joint
 * controller as a load callback; (4) body-fixed (follower) loads: circulatory N; (5) the
 * structure of M, D, G, K, N; (6) the ORBIT form and a drifting centre of mass. */
#include "msd_robotics.h"
#include "neweul.h"
#include "oracle.h"
#include "test_util.h"

#include <stdlib.h>

/* msd's D, G, K, N, H come from the closed form of msd_linearize and the tangents of
 * the reference (documented: 3e-12 for n <= 5), a load callback's part from
 * fourth-order differences of that part alone; its M is documented as the Schur complement of
 * its mass matrix and h0 as exact to round-off */
static double TOL = 1e-10;
#define TOL_M 1e-12
#define TOL_H0 1e-11
/* chain lengths and tolerance of a pass: N <= 5 to 1e-10, then (long_chains) N <= 16 to 1e-8 */
static int NMAX_TEST = MSD_MAX_LINKS < 5 ? MSD_MAX_LINKS : 5;

/* ---- small helpers ---- */

static double max_abs_m(const double *A, int rows, int cols, int ld)
{
    double m = 0.0;
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            m = fmax(m, fabs(A[i * ld + j]));
        }
    }
    return m;
}

static double max_diff_m(const double *A, int lda, const double *B, int ldb, int rows, int cols)
{
    double m = 0.0;
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            m = fmax(m, fabs(A[i * lda + j] - B[i * ldb + j]));
        }
    }
    return m;
}

/* max |A - s A^T| (s = +1: symmetry defect, s = -1: skew defect) */
static double sym_defect(const double *A, int f, int ld, double s)
{
    double m = 0.0;
    for (int i = 0; i < f; ++i) {
        for (int j = 0; j < f; ++j) {
            m = fmax(m, fabs(A[i * ld + j] - s * A[j * ld + i]));
        }
    }
    return m;
}

/* 1 if the symmetric f x f matrix is numerically positive definite (Cholesky) */
static int is_spd(const double *A, int f, int ld)
{
    double L[NW_MAX][NW_MAX];
    for (int i = 0; i < f; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = A[i * ld + j];
            for (int k = 0; k < j; ++k) {
                s -= L[i][k] * L[j][k];
            }
            if (i == j) {
                if (!(s > 0.0)) {
                    return 0;
                }
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    }
    return 1;
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    const double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof(t));
}

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi: A = V diag(lam) V^T,
 * eigenvectors in the columns of V. */
static void jacobi3(double A_in[3][3], double lam[3], double V[3][3])
{
    double A[3][3];
    memcpy(A, A_in, sizeof(A));
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            V[i][j] = i == j ? 1.0 : 0.0;
        }
    }
    for (int sweep = 0; sweep < 50; ++sweep) {
        const double off = fabs(A[0][1]) + fabs(A[0][2]) + fabs(A[1][2]);
        if (off <= 1e-300) {
            break;
        }
        for (int p = 0; p < 2; ++p) {
            for (int q = p + 1; q < 3; ++q) {
                if (A[p][q] == 0.0) {
                    continue;
                }
                const double th = 0.5 * (A[q][q] - A[p][p]) / A[p][q];
                const double t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; ++k) {
                    const double akp = A[k][p], akq = A[k][q];
                    A[k][p] = c * akp - s * akq;
                    A[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    const double apk = A[p][k], aqk = A[q][k];
                    A[p][k] = c * apk - s * aqk;
                    A[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    const double vkp = V[k][p], vkq = V[k][q];
                    V[k][p] = c * vkp - s * vkq;
                    V[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    for (int i = 0; i < 3; ++i) {
        lam[i] = A[i][i];
    }
}

/* The oracle's model from the same user inputs (not from msd_model's precomputed data). */
static void to_oracle(const msd_body *base, const msd_link *links, int n, orc_model *o)
{
    memset(o, 0, sizeof(*o));
    o->n = n;
    for (int k = 0; k <= n; ++k) {
        const msd_body *b = k == 0 ? base : &links[k - 1].body;
        o->mass[k] = b->mass;
        memcpy(o->com[k], b->com, sizeof(b->com));
        memcpy(o->inertia[k], b->inertia, sizeof(b->inertia));
        if (k > 0) {
            memcpy(o->b[k], links[k - 1].b, sizeof(o->b[k]));
            memcpy(o->q[k], links[k - 1].q, sizeof(o->q[k]));
            memcpy(o->axis[k], links[k - 1].axis, sizeof(o->axis[k]));
        }
    }
}

/* ---- the PD joint controller, as an msd load callback ---- */

typedef struct pd_ctrl {
    int n;
    double Kp[MSD_MAX_LINKS][MSD_MAX_LINKS];
    double Kd[MSD_MAX_LINKS][MSD_MAX_LINKS];
    double theta_d[MSD_MAX_LINKS];
} pd_ctrl;

static int pd_callback(const msd_model *model, const msd_state *state, const msd_rates *rates,
                       const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    const pd_ctrl *c = (const pd_ctrl *)user;
    (void)model;
    for (int k = 0; k < c->n; ++k) {
        double u = 0.0;
        for (int j = 0; j < c->n; ++j) {
            u -= c->Kp[k][j] * (state->theta[j] - c->theta_d[j]) + c->Kd[k][j] * rates->thetadot[j];
        }
        loads->u[k] += u;
    }
    return 0;
}

/* ---- a steady motion, built for both sides ---- */

typedef struct case_opts {
    uint64_t seed;
    int n;
    int axes;      /* TU_AXES_* */
    double omega;  /* |Omega|, rad/s (0: at rest) */
    int principal; /* 0, 1, 2: the smallest, intermediate, largest principal moment */
    int springs;   /* joint springs (their neutral angles balance the reference) */
    int dampers;   /* joint dampers */
    int pd;        /* 0: none; 1: diagonal gains; 2: full, non-symmetric gain matrices */
    int follower;  /* body-fixed force and couple pairs between the base and link n */
    int orbit;     /* the model in the ORBIT form */
    double drift;  /* speed of the centre of mass, m/s */
} case_opts;

typedef struct sys {
    int n, f;
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    orc_model om;
    nw_reference ref;
    nw_loads nl;
    msd_model model;
    msd_state state;
    msd_loads loads;
    pd_ctrl pd;
    double omega[3];
    double h_scale;   /* largest generalised force of the reference (centrifugal, follower) */
    double eq_oracle; /* oracle max |h0| / h_scale after balancing */
    double eq_kane;   /* Kane: max |Vdot - expected| / max |Vdot without the springs| */
} sys;

/* The Kane accelerations of oracle.c at the reference (V = [v0; Omega; 0]), with the
 * oracle's loads; with_springs = 0 leaves the springs out. */
static void kane_reference(const sys *s, const double v0[3], int with_springs, double *Vdot)
{
    const int n = s->n;
    orc_loads L;
    nw_loads nl = s->nl;
    double zero[ORC_MAX] = {0.0}, tau[ORC_MAX] = {0.0}, V[ORC_MAX_DOF] = {0.0};
    if (!with_springs) {
        memset(nl.spring_k, 0, sizeof(nl.spring_k));
    }
    nw_joint_torques(&s->om, &nl, s->ref.theta, zero, tau);
    L = nl.body;
    for (int k = 1; k <= n; ++k) {
        L.u[k] = tau[k - 1];
    }
    memcpy(V, v0, 3 * sizeof(double));
    memcpy(V + 3, s->omega, 3 * sizeof(double));
    if (orc_forward_dynamics(&s->om, s->ref.theta, V, &L, Vdot) != 0) {
        for (int i = 0; i < 6 + n; ++i) {
            Vdot[i] = NAN;
        }
    }
}

static int setup(const case_opts *o, sys *s)
{
    tu_rng r = {o->seed};
    const int n = o->n;
    memset(s, 0, sizeof(*s));
    s->n = n;
    s->f = 3 + n;
    tu_random_model(&r, n, o->axes, &s->base, s->links);
    to_oracle(&s->base, s->links, n, &s->om);
    double theta[MSD_MAX_LINKS] = {0.0}, q0[4], r0[3];
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(&r, -3.0, 3.0);
    }
    tu_random_quat(&r, q0);
    for (int i = 0; i < 3; ++i) {
        r0[i] = tu_uniform(&r, -10.0, 10.0);
    }
    const double t_state = tu_uniform(&r, 0.0, 100.0);

    /* locked inertia about the centre of mass (Schur complement of the Kane mass matrix) */
    const int dof = 6 + n;
    double Mo[ORC_MAX_DOF * ORC_MAX_DOF], J[3][3], lam[3], E[3][3];
    orc_mass_matrix(&s->om, theta, Mo);
    const double mtot = Mo[0];
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            double v = Mo[(3 + a) * dof + 3 + b];
            for (int c = 0; c < 3; ++c) {
                v -= Mo[(3 + a) * dof + c] * Mo[c * dof + 3 + b] / mtot;
            }
            J[a][b] = v;
        }
    }
    jacobi3(J, lam, E);
    int idx[3] = {0, 1, 2};
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            if (lam[idx[j]] < lam[idx[i]]) {
                const int t = idx[i];
                idx[i] = idx[j];
                idx[j] = t;
            }
        }
    }
    const double sgn = (tu_next(&r) & 1) ? 1.0 : -1.0;
    for (int i = 0; i < 3; ++i) {
        s->omega[i] = sgn * o->omega * E[i][idx[o->principal]];
    }

    /* centre of mass from O_0 (base frame); base velocity keeping it fixed (or drifting) */
    double pos[ORC_MAX + 1][3], rot[ORC_MAX + 1][3][3], c[3] = {0.0, 0.0, 0.0};
    const double zero3[3] = {0.0, 0.0, 0.0}, qid[4] = {1.0, 0.0, 0.0, 0.0};
    orc_forward_kinematics(&s->om, zero3, qid, theta, pos, rot);
    for (int k = 0; k <= n; ++k) {
        for (int i = 0; i < 3; ++i) {
            double x = pos[k][i];
            for (int j = 0; j < 3; ++j) {
                x += rot[k][i][j] * s->om.com[k][j];
            }
            c[i] += s->om.mass[k] * x / mtot;
        }
    }
    double v0[3], wc[3], drift[3], dn = 0.0;
    for (int i = 0; i < 3; ++i) {
        drift[i] = tu_uniform(&r, -1.0, 1.0);
        dn += drift[i] * drift[i];
    }
    dn = sqrt(dn);
    cross3(s->omega, c, wc);
    for (int i = 0; i < 3; ++i) {
        drift[i] *= o->drift / dn;
        v0[i] = drift[i] - wc[i];
    }

    /* loads */
    nw_loads_zero(&s->nl);
    for (int k = 1; k <= n; ++k) {
        if (o->springs) {
            s->links[k - 1].spring_k = s->nl.spring_k[k] = tu_uniform(&r, 50.0, 500.0);
        }
        if (o->dampers) {
            s->links[k - 1].damper_c = s->nl.damper_c[k] = tu_uniform(&r, 1.0, 30.0);
        }
    }
    if (o->pd) {
        s->pd.n = n;
        s->nl.pd = 1;
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                const int diag = i == j;
                s->pd.Kp[i][j] = diag ? tu_uniform(&r, 20.0, 200.0)
                                      : (o->pd == 2 ? tu_uniform(&r, -40.0, 40.0) : 0.0);
                s->pd.Kd[i][j] = diag ? tu_uniform(&r, 2.0, 20.0)
                                      : (o->pd == 2 ? tu_uniform(&r, -4.0, 4.0) : 0.0);
                s->nl.Kp[i][j] = s->pd.Kp[i][j];
                s->nl.Kd[i][j] = s->pd.Kd[i][j];
            }
            s->pd.theta_d[i] = s->nl.theta_d[i] = theta[i];
        }
    }
    int fa = 0, fb = n;
    double rho[2][3], fbody[2][3], tbody[2][3];
    if (o->follower && n >= 1) {
        /* F on body a at P_a and -F on body b at P_b along P_a - P_b; couples T and -T: they
         * cancel (zero net force and moment) in the reference configuration only */
        double P[2][3], F[3], T[3], d[3], dl = 0.0;
        const double mag = tu_uniform(&r, 20.0, 100.0) * ((tu_next(&r) & 1) ? 1.0 : -1.0);
        const int body[2] = {fa, fb};
        for (int s_ = 0; s_ < 2; ++s_) {
            for (int i = 0; i < 3; ++i) {
                rho[s_][i] = tu_uniform(&r, -1.0, 1.0);
            }
            for (int i = 0; i < 3; ++i) {
                P[s_][i] = pos[body[s_]][i];
                for (int j = 0; j < 3; ++j) {
                    P[s_][i] += rot[body[s_]][i][j] * rho[s_][j];
                }
            }
        }
        for (int i = 0; i < 3; ++i) {
            d[i] = P[0][i] - P[1][i];
            dl += d[i] * d[i];
            T[i] = tu_uniform(&r, -20.0, 20.0);
        }
        dl = sqrt(dl);
        for (int i = 0; i < 3; ++i) {
            F[i] = mag * d[i] / dl;
        }
        for (int s_ = 0; s_ < 2; ++s_) {
            const double sg = s_ == 0 ? 1.0 : -1.0;
            for (int i = 0; i < 3; ++i) {
                fbody[s_][i] = tbody[s_][i] = 0.0;
                for (int j = 0; j < 3; ++j) {
                    fbody[s_][i] += sg * rot[body[s_]][j][i] * F[j];
                    tbody[s_][i] += sg * rot[body[s_]][j][i] * T[j];
                }
            }
            memcpy(s->nl.body.f[body[s_]], fbody[s_], sizeof(fbody[s_]));
            memcpy(s->nl.body.rho[body[s_]], rho[s_], sizeof(rho[s_]));
            memcpy(s->nl.body.tau[body[s_]], tbody[s_], sizeof(tbody[s_]));
        }
    }

    /* reference */
    memcpy(s->ref.q0, q0, sizeof(q0));
    memcpy(s->ref.theta, theta, sizeof(double) * (size_t)n);
    memcpy(s->ref.omega, s->omega, sizeof(s->omega));
    s->ref.t = 0.0;

    /* balance: neutral angles so that the joint rows of h0 vanish */
    const int f = s->f;
    double y[NW_MAX] = {0.0}, yd[NW_MAX] = {0.0}, kk[NW_MAX], qq[NW_MAX];
    for (int k = 1; k <= n; ++k) {
        s->nl.spring_theta0[k] = theta[k - 1];
    }
    nw_reduced_equations(&s->om, &s->ref, &s->nl, y, yd, NULL, NULL, kk, qq);
    /* scale: the reference's generalised forces, at least max|J_c| Omega^2 (N = 0 has none) */
    s->h_scale = fmax(fmax(lam[0], lam[1]), lam[2]) * o->omega * o->omega;
    for (int i = 0; i < f; ++i) {
        s->h_scale = fmax(s->h_scale, fmax(fabs(kk[i]), fabs(qq[i])));
    }
    for (int k = 1; k <= n; ++k) {
        const double h0k = qq[2 + k] - kk[2 + k];
        if (s->nl.spring_k[k] > 0.0) {
            s->nl.spring_theta0[k] = theta[k - 1] - h0k / s->nl.spring_k[k];
        }
        s->links[k - 1].spring_theta0 = s->nl.spring_theta0[k];
    }
    nw_reduced_equations(&s->om, &s->ref, &s->nl, y, yd, NULL, NULL, kk, qq);
    s->eq_oracle = 0.0;
    for (int i = 0; i < f; ++i) {
        s->eq_oracle = fmax(s->eq_oracle, fabs(qq[i] - kk[i]));
    }
    s->eq_oracle /= s->h_scale > 0.0 ? s->h_scale : 1.0;

    /* Kane: at the balanced reference the accelerations vanish, except that the base-frame
     * components of a drifting centre-of-mass velocity turn: dv0/dt = -Omega x drift */
    double Vd[ORC_MAX_DOF], Vfree[ORC_MAX_DOF], expect[3];
    kane_reference(s, v0, 1, Vd);
    kane_reference(s, v0, 0, Vfree);
    cross3(s->omega, drift, expect);
    double acc_scale = 0.0, acc_err = 0.0;
    for (int i = 0; i < dof; ++i) {
        const double e = i < 3 ? -expect[i] : 0.0;
        acc_scale = fmax(acc_scale, fabs(Vfree[i] - e));
        acc_err = fmax(acc_err, fabs(Vd[i] - e));
    }
    acc_scale = fmax(acc_scale, o->omega * o->omega);
    s->eq_kane = acc_err / (acc_scale > 0.0 ? acc_scale : 1.0);
    if (!(s->eq_kane < 1e-9) || !(s->eq_oracle < 1e-11)) {
        fprintf(stderr, "seed %llu: reference not balanced: Kane %.3g, oracle %.3g\n",
                (unsigned long long)o->seed, s->eq_kane, s->eq_oracle);
        return 0;
    }

    /* msd side */
    if (msd_model_build(&s->model, &s->base, s->links, n) != MSD_OK) {
        return 0;
    }
    if (o->orbit && msd_model_set_form(&s->model, MSD_FORM_ORBIT) != MSD_OK) {
        return 0;
    }
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    memcpy(rates.v_base, v0, sizeof(v0));
    memcpy(rates.w_base, s->omega, sizeof(s->omega));
    if (msd_state_set(&s->model, r0, q0, theta, &rates, t_state, &s->state) != MSD_OK) {
        return 0;
    }
    msd_loads_zero(&s->loads);
    if (o->follower && n >= 1) {
        const int body[2] = {fa, fb};
        for (int s_ = 0; s_ < 2; ++s_) {
            if (msd_loads_add_force(&s->loads, &s->model, body[s_], rho[s_], fbody[s_]) != MSD_OK ||
                msd_loads_add_couple(&s->loads, &s->model, body[s_], tbody[s_]) != MSD_OK) {
                return 0;
            }
        }
    }
    if (o->pd) {
        s->loads.callback = pd_callback;
        s->loads.user = &s->pd;
    }
    return 1;
}

/* ---- comparison ---- */

typedef struct errs {
    double M, D, G, K, N, H, h0_msd, h0_orc, kane;
} errs;

static void errs_max(errs *w, const errs *e)
{
    w->M = fmax(w->M, e->M);
    w->D = fmax(w->D, e->D);
    w->G = fmax(w->G, e->G);
    w->K = fmax(w->K, e->K);
    w->N = fmax(w->N, e->N);
    w->H = fmax(w->H, e->H);
    w->h0_msd = fmax(w->h0_msd, e->h0_msd);
    w->h0_orc = fmax(w->h0_orc, e->h0_orc);
    w->kane = fmax(w->kane, e->kane);
}

static void errs_print(const char *name, const errs *w)
{
    printf("  %s: max rel err M %.2e D %.2e G %.2e K %.2e N %.2e H %.2e; |h0| msd %.2e oracle "
           "%.2e; Kane residual %.2e\n",
           name, w->M, w->D, w->G, w->K, w->N, w->H, w->h0_msd, w->h0_orc, w->kane);
}

/* Scales of an oracle result (see the file comment). */
typedef struct scales {
    double M, C, S, D, G, K, N, H;
} scales;

static scales oracle_scales(const nw_second_order *o, const double omega[3])
{
    const int f = o->f;
    const double w = sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
    scales s;
    s.M = max_abs_m(&o->M[0][0], f, f, NW_MAX);
    s.S = fmax(max_abs_m(&o->S[0][0], f, f, NW_MAX), s.M * w * w);
    s.C = fmax(fmax(max_abs_m(&o->C[0][0], f, f, NW_MAX), s.M * w), sqrt(s.M * s.S));
    const double d = max_abs_m(&o->D[0][0], f, f, NW_MAX), g = max_abs_m(&o->G[0][0], f, f, NW_MAX);
    const double k = max_abs_m(&o->K[0][0], f, f, NW_MAX),
                 nn = max_abs_m(&o->N[0][0], f, f, NW_MAX);
    s.D = d > 1e-6 * s.C ? d : s.C;
    s.G = g > 1e-6 * s.C ? g : s.C;
    s.K = k > 1e-6 * s.S ? k : s.S;
    s.N = nn > 1e-6 * s.S ? nn : s.S;
    s.H = max_abs_m(&o->H[0][0], f, o->nu, NW_MAX_U);
    return s;
}

static msd_second_order so_msd;
static nw_second_order so_orc;

/* Both sides at the steady motion of s; errors into e. */
static void compare_sys(const sys *s, errs *e)
{
    const int f = s->f;
    memset(e, 0, sizeof(*e));
    CHECK(nw_second_order_form(&s->om, &s->ref, &s->nl, &so_orc) == 0);
    CHECK_STATUS(msd_second_order_form(&s->model, &s->state, &s->loads, &so_msd), MSD_OK);
    CHECK(so_msd.f == f);
    CHECK(so_msd.nu == s->n + 6);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(so_msd.omega[i], s->omega[i], 1e-12, 1.0);
    }
    const scales sc = oracle_scales(&so_orc, s->omega);
    e->M = max_diff_m(&so_msd.M[0][0], MSD_SO_MAX, &so_orc.M[0][0], NW_MAX, f, f) / sc.M;
    e->D = max_diff_m(&so_msd.D[0][0], MSD_SO_MAX, &so_orc.D[0][0], NW_MAX, f, f) / sc.D;
    e->G = max_diff_m(&so_msd.G[0][0], MSD_SO_MAX, &so_orc.G[0][0], NW_MAX, f, f) / sc.G;
    e->K = max_diff_m(&so_msd.K[0][0], MSD_SO_MAX, &so_orc.K[0][0], NW_MAX, f, f) / sc.K;
    e->N = max_diff_m(&so_msd.N[0][0], MSD_SO_MAX, &so_orc.N[0][0], NW_MAX, f, f) / sc.N;
    e->H = max_diff_m(&so_msd.H[0][0], 6 + MSD_MAX_LINKS, &so_orc.H[0][0], NW_MAX_U, f, s->n + 6) /
           sc.H;
    const double hs = s->h_scale > 0.0 ? s->h_scale : sc.S;
    e->h0_msd = max_abs_m(so_msd.h0, 1, f, f) / hs;
    e->h0_orc = max_abs_m(so_orc.h0, 1, f, f) / hs;
    e->kane = s->eq_kane;
    CHECK_MSG(e->M <= TOL_M && e->D <= TOL && e->G <= TOL && e->K <= TOL && e->N <= TOL &&
                  e->H <= TOL,
              "n = %d: rel err M %.3g D %.3g G %.3g K %.3g N %.3g H %.3g", s->n, e->M, e->D, e->G,
              e->K, e->N, e->H);
    CHECK_MSG(e->h0_msd <= TOL_H0 && e->h0_orc <= TOL_H0, "n = %d: h0 msd %.3g oracle %.3g", s->n,
              e->h0_msd, e->h0_orc);
    if (e->M > TOL_M || e->D > TOL || e->G > TOL || e->K > TOL || e->N > TOL || e->H > TOL ||
        getenv("SO_ORACLE_VERBOSE") != NULL) {
        fprintf(
            stderr, "  n = %d, |Omega| %.3g: rel err M %.3g D %.3g G %.3g K %.3g N %.3g H %.3g\n",
            s->n,
            sqrt(s->omega[0] * s->omega[0] + s->omega[1] * s->omega[1] + s->omega[2] * s->omega[2]),
            e->M, e->D, e->G, e->K, e->N, e->H);
        /* the largest disagreement of each matrix, for the record */
        const char *names[6] = {"M", "D", "G", "K", "N", "H"};
        const double *A[6] = {&so_msd.M[0][0], &so_msd.D[0][0], &so_msd.G[0][0],
                              &so_msd.K[0][0], &so_msd.N[0][0], &so_msd.H[0][0]};
        const double *B[6] = {&so_orc.M[0][0], &so_orc.D[0][0], &so_orc.G[0][0],
                              &so_orc.K[0][0], &so_orc.N[0][0], &so_orc.H[0][0]};
        for (int m = 0; m < 6; ++m) {
            const int cols = m == 5 ? s->n + 6 : f;
            const int la = m == 5 ? 6 + MSD_MAX_LINKS : MSD_SO_MAX, lb = m == 5 ? NW_MAX_U : NW_MAX;
            double worst = -1.0;
            int wi = 0, wj = 0;
            for (int i = 0; i < f; ++i) {
                for (int j = 0; j < cols; ++j) {
                    const double d = fabs(A[m][i * la + j] - B[m][i * lb + j]);
                    if (d > worst) {
                        worst = d;
                        wi = i;
                        wj = j;
                    }
                }
            }
            fprintf(stderr, "    %s[%d][%d]: msd %.15g oracle %.15g\n", names[m], wi, wj,
                    A[m][wi * la + wj], B[m][wi * lb + wj]);
        }
    }
}

/* ---- the oracle's own checks ---- */

/* (a) M~ is the Schur complement of the translational block of the Kane mass matrix */
static void test_oracle_mass_is_schur_complement(void)
{
    double worst = 0.0;
    for (int n = 0; n <= NMAX_TEST; ++n) {
        for (int rep = 0; rep < 3; ++rep) {
            tu_rng r = {1000u + 17u * (uint64_t)n + (uint64_t)rep};
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            orc_model om;
            nw_reference ref;
            tu_random_model(&r, n, rep % 2 ? TU_AXES_MIXED : TU_AXES_RANDOM, &base, links);
            to_oracle(&base, links, n, &om);
            memset(&ref, 0, sizeof(ref));
            tu_random_quat(&r, ref.q0);
            for (int k = 0; k < n; ++k) {
                ref.theta[k] = tu_uniform(&r, -3.0, 3.0);
            }
            for (int i = 0; i < 3; ++i) {
                ref.omega[i] = tu_uniform(&r, -2.0, 2.0);
            }
            const int dof = 6 + n, f = 3 + n;
            double Mo[ORC_MAX_DOF * ORC_MAX_DOF], Mr[NW_MAX * NW_MAX];
            double y[NW_MAX] = {0.0}, yd[NW_MAX] = {0.0};
            orc_mass_matrix(&om, ref.theta, Mo);
            nw_reduced_equations(&om, &ref, NULL, y, yd, NULL, Mr, NULL, NULL);
            double err = 0.0, scale = 0.0;
            for (int i = 0; i < f; ++i) {
                for (int j = 0; j < f; ++j) {
                    double sch = Mo[(3 + i) * dof + 3 + j];
                    for (int c = 0; c < 3; ++c) {
                        sch -= Mo[(3 + i) * dof + c] * Mo[c * dof + 3 + j] / Mo[0];
                    }
                    err = fmax(err, fabs(sch - Mr[i * f + j]));
                    scale = fmax(scale, fabs(sch));
                }
            }
            worst = fmax(worst, err / scale);
        }
    }
    printf("  M~ vs Schur complement of the Kane mass matrix: max rel err %.2e\n", worst);
    CHECK(worst <= 1e-13);
}

/* (b) a single rigid body spinning about a principal axis: Euler's linearisation
 *     I_a phi_a'' - Omega (I_a + I_b - I_s) phi_b' + (I_s - I_b) Omega^2 phi_a = 0,
 *     I_b phi_b'' + Omega (I_a + I_b - I_s) phi_a' + (I_s - I_a) Omega^2 phi_b = 0,
 *     I_s phi_s'' = 0   ((a, b, s) cyclic), whatever the centre-of-mass offset. */
static void test_oracle_euler_rigid_body(void)
{
    double worst = 0.0;
    const double Ip[3] = {30.0, 45.0, 60.0};
    for (int s_ = 0; s_ < 3; ++s_) {
        for (int sg = -1; sg <= 1; sg += 2) {
            orc_model om;
            nw_reference ref;
            nw_second_order o;
            memset(&om, 0, sizeof(om));
            memset(&ref, 0, sizeof(ref));
            om.n = 0;
            om.mass[0] = 100.0;
            om.com[0][0] = 0.3;
            om.com[0][1] = -0.2;
            om.com[0][2] = 0.5;
            for (int i = 0; i < 3; ++i) {
                om.inertia[0][i][i] = Ip[i];
            }
            ref.q0[0] = 0.5;
            ref.q0[1] = 0.5;
            ref.q0[2] = -0.5;
            ref.q0[3] = 0.5;
            const double W = 1.7 * sg;
            ref.omega[s_] = W;
            CHECK(nw_second_order_form(&om, &ref, NULL, &o) == 0);
            const int a = (s_ + 1) % 3, b = (s_ + 2) % 3;
            double M[3][3] = {{0.0}}, G[3][3] = {{0.0}}, K[3][3] = {{0.0}};
            for (int i = 0; i < 3; ++i) {
                M[i][i] = Ip[i];
            }
            G[a][b] = -W * (Ip[a] + Ip[b] - Ip[s_]);
            G[b][a] = -G[a][b];
            K[a][a] = (Ip[s_] - Ip[b]) * W * W;
            K[b][b] = (Ip[s_] - Ip[a]) * W * W;
            double err = 0.0;
            for (int i = 0; i < 3; ++i) {
                err = fmax(err, fabs(o.h0[i]));
                for (int j = 0; j < 3; ++j) {
                    err = fmax(err, fabs(o.M[i][j] - M[i][j]));
                    err = fmax(err, fabs(o.G[i][j] - G[i][j]));
                    err = fmax(err, fabs(o.K[i][j] - K[i][j]));
                    err = fmax(err, fabs(o.D[i][j]) + fabs(o.N[i][j]));
                }
            }
            worst = fmax(worst, err / (Ip[2] * W * W));
        }
    }
    printf("  single body vs Euler's equations linearised: max rel err %.2e\n", worst);
    CHECK(worst <= 1e-13);
}

/* Loads for the nonlinear checks: springs, dampers, a full PD controller, body-fixed forces and
 * couples on every body (nothing balanced). */
static void random_loads(tu_rng *r, int n, nw_loads *L)
{
    nw_loads_zero(L);
    for (int k = 0; k <= n; ++k) {
        for (int i = 0; i < 3; ++i) {
            L->body.f[k][i] = tu_uniform(r, -20.0, 20.0);
            L->body.rho[k][i] = tu_uniform(r, -1.0, 1.0);
            L->body.tau[k][i] = tu_uniform(r, -5.0, 5.0);
        }
        if (k > 0) {
            L->body.u[k] = tu_uniform(r, -3.0, 3.0);
            L->spring_k[k] = tu_uniform(r, 10.0, 100.0);
            L->spring_theta0[k] = tu_uniform(r, -1.0, 1.0);
            L->damper_c[k] = tu_uniform(r, 0.0, 10.0);
        }
    }
    L->pd = 1;
    for (int i = 0; i < n; ++i) {
        L->theta_d[i] = tu_uniform(r, -1.0, 1.0);
        for (int j = 0; j < n; ++j) {
            L->Kp[i][j] = tu_uniform(r, -10.0, 10.0) + (i == j ? 30.0 : 0.0);
            L->Kd[i][j] = tu_uniform(r, -1.0, 1.0) + (i == j ? 3.0 : 0.0);
        }
    }
}

/* (c) away from equilibrium, the nonlinear reduced equations (15) hold for the accelerations
 *     of Kane's forward dynamics (oracle.c): M~ y'' + k~ - q~ = 0. */
static void test_oracle_reduced_equations_vs_kane(void)
{
    double worst = 0.0;
    for (int n = 0; n <= NMAX_TEST; ++n) {
        for (int rep = 0; rep < 4; ++rep) {
            tu_rng r = {5000u + 31u * (uint64_t)n + (uint64_t)rep};
            msd_body base;
            msd_link links[MSD_MAX_LINKS];
            orc_model om;
            nw_reference ref;
            nw_loads L;
            tu_random_model(&r, n, rep % 2 ? TU_AXES_MIXED : TU_AXES_RANDOM, &base, links);
            to_oracle(&base, links, n, &om);
            random_loads(&r, n, &L);
            memset(&ref, 0, sizeof(ref));
            tu_random_quat(&r, ref.q0);
            for (int k = 0; k < n; ++k) {
                ref.theta[k] = tu_uniform(&r, -3.0, 3.0);
            }
            for (int i = 0; i < 3; ++i) {
                ref.omega[i] = tu_uniform(&r, -2.0, 2.0);
            }
            ref.t = tu_uniform(&r, -2.0, 2.0);
            const int f = 3 + n, nu = 6 + n;
            double y[NW_MAX], yd[NW_MAX], u[NW_MAX_U];
            for (int i = 0; i < f; ++i) {
                y[i] = tu_uniform(&r, -0.5, 0.5);
                yd[i] = tu_uniform(&r, -1.0, 1.0);
            }
            for (int i = 0; i < nu; ++i) {
                u[i] = tu_uniform(&r, -10.0, 10.0);
            }
            double Mr[NW_MAX * NW_MAX], kr[NW_MAX], qr[NW_MAX];
            nw_reduced_equations(&om, &ref, &L, y, yd, u, Mr, kr, qr);

            /* the same state for Kane: base velocity of O_0 zero (y_b' = 0) */
            double R0[3][3], w0[3], wdb[3], Jp[3][3], theta[ORC_MAX], thd[ORC_MAX], tau[ORC_MAX];
            nw_base_kinematics(&om, &ref, y, yd, R0, w0, wdb, Jp);
            for (int k = 0; k < n; ++k) {
                theta[k] = ref.theta[k] + y[3 + k];
                thd[k] = yd[3 + k];
            }
            nw_joint_torques(&om, &L, theta, thd, tau);
            orc_loads ol;
            memset(&ol, 0, sizeof(ol));
            for (int k = 0; k <= n; ++k) {
                /* all at O_k: force f, couple tau + rho x f (and F_0, G_0 on the base) */
                double mo[3];
                cross3(L.body.rho[k], L.body.f[k], mo);
                for (int i = 0; i < 3; ++i) {
                    ol.f[k][i] = L.body.f[k][i] + (k == 0 ? u[n + i] : 0.0);
                    ol.tau[k][i] = L.body.tau[k][i] + mo[i] + (k == 0 ? u[n + 3 + i] : 0.0);
                }
                if (k > 0) {
                    ol.u[k] = tau[k - 1] + u[k - 1];
                }
            }
            double V[ORC_MAX_DOF] = {0.0}, Vdot[ORC_MAX_DOF];
            memcpy(V + 3, w0, sizeof(w0));
            memcpy(V + 6, thd, sizeof(double) * (size_t)n);
            CHECK(orc_forward_dynamics(&om, theta, V, &ol, Vdot) == 0);
            /* phi'' from dw0/dt = wdot_bar + Jphi phi'' (Cramer) */
            double rhs[3], ydd[NW_MAX];
            for (int i = 0; i < 3; ++i) {
                rhs[i] = Vdot[3 + i] - wdb[i];
            }
            const double det = Jp[0][0] * (Jp[1][1] * Jp[2][2] - Jp[1][2] * Jp[2][1]) -
                               Jp[0][1] * (Jp[1][0] * Jp[2][2] - Jp[1][2] * Jp[2][0]) +
                               Jp[0][2] * (Jp[1][0] * Jp[2][1] - Jp[1][1] * Jp[2][0]);
            for (int c = 0; c < 3; ++c) {
                double A[3][3];
                memcpy(A, Jp, sizeof(A));
                for (int i = 0; i < 3; ++i) {
                    A[i][c] = rhs[i];
                }
                ydd[c] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                          A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                          A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) /
                         det;
            }
            for (int k = 0; k < n; ++k) {
                ydd[3 + k] = Vdot[6 + k];
            }
            double err = 0.0, scale = 0.0;
            for (int i = 0; i < f; ++i) {
                double my = 0.0;
                for (int j = 0; j < f; ++j) {
                    my += Mr[i * f + j] * ydd[j];
                }
                err = fmax(err, fabs(my + kr[i] - qr[i]));
                scale = fmax(scale, fmax(fabs(my), fmax(fabs(kr[i]), fabs(qr[i]))));
            }
            worst = fmax(worst, err / scale);
        }
    }
    printf("  reduced equations (15) vs Kane forward dynamics, off equilibrium: max rel "
           "residual %.2e\n",
           worst);
    CHECK(worst <= 1e-12);
}

/* (d) complex steps against fourth-order central differences of the nonlinear equations,
 * (e) the result does not depend on the time at which it is formed. */
static void test_oracle_complex_step_and_time(void)
{
    double worst_fd = 0.0, worst_t = 0.0;
    static sys s;
    for (int n = 1; n <= NMAX_TEST; n += 2) {
        const case_opts o = {7000u + (uint64_t)n, n, TU_AXES_RANDOM, 1.5, 2, 1, 1, 2, 1, 0, 0.0};
        CHECK(setup(&o, &s));
        nw_second_order a, b;
        CHECK(nw_second_order_form(&s.om, &s.ref, &s.nl, &a) == 0);
        const int f = s.f;
        const double hstep = 1e-3;
        const scales sc = oracle_scales(&a, s.omega);
        for (int pass = 0; pass < 2; ++pass) {
            for (int j = 0; j < f; ++j) {
                double col[NW_MAX] = {0.0};
                const double off[4] = {1.0, -1.0, 2.0, -2.0}, wt[4] = {8.0, -8.0, -1.0, 1.0};
                for (int st = 0; st < 4; ++st) {
                    double y[NW_MAX] = {0.0}, yd[NW_MAX] = {0.0}, kk[NW_MAX], qq[NW_MAX];
                    (pass == 0 ? y : yd)[j] = off[st] * hstep;
                    nw_reduced_equations(&s.om, &s.ref, &s.nl, y, yd, NULL, NULL, kk, qq);
                    for (int i = 0; i < f; ++i) {
                        col[i] += wt[st] * (kk[i] - qq[i]) / (12.0 * hstep);
                    }
                }
                for (int i = 0; i < f; ++i) {
                    const double ref = pass == 0 ? a.S[i][j] : a.C[i][j];
                    worst_fd = fmax(worst_fd, fabs(col[i] - ref) / (pass == 0 ? sc.S : sc.C));
                }
            }
        }
        nw_reference later = s.ref;
        later.t = 1.7;
        CHECK(nw_second_order_form(&s.om, &later, &s.nl, &b) == 0);
        const double e[5] = {max_diff_m(&a.M[0][0], NW_MAX, &b.M[0][0], NW_MAX, f, f) / sc.M,
                             max_diff_m(&a.C[0][0], NW_MAX, &b.C[0][0], NW_MAX, f, f) / sc.C,
                             max_diff_m(&a.S[0][0], NW_MAX, &b.S[0][0], NW_MAX, f, f) / sc.S,
                             max_diff_m(&a.H[0][0], NW_MAX_U, &b.H[0][0], NW_MAX_U, f, n + 6) /
                                 sc.H,
                             max_diff_m(a.h0, NW_MAX, b.h0, NW_MAX, 1, f) / s.h_scale};
        for (int i = 0; i < 5; ++i) {
            worst_t = fmax(worst_t, e[i]);
        }
    }
    printf("  complex steps vs 4th-order central differences (h = 1e-3): max rel diff %.2e\n",
           worst_fd);
    printf("  formed at t = 1.7 vs t = 0: max rel diff %.2e\n", worst_t);
    CHECK(worst_fd <= 1e-9);
    CHECK(worst_t <= 1e-12);
}

/* ---- the library against the oracle ---- */

static sys S1;

/* (1) Omega = 0: springs and dampers only, at rest */
static void test_at_rest_springs_dampers(void)
{
    errs w = {0};
    for (int n = 1; n <= NMAX_TEST; ++n) {
        for (int rep = 0; rep < 2; ++rep) {
            const case_opts o = {100u + 10u * (uint64_t)n + (uint64_t)rep,
                                 n,
                                 rep ? TU_AXES_MIXED : TU_AXES_RANDOM,
                                 0.0,
                                 0,
                                 1,
                                 1,
                                 0,
                                 0,
                                 0,
                                 0.0};
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            errs_max(&w, &e);
            /* D is the damper matrix, G = 0 */
            double dd = 0.0;
            const scales sc = oracle_scales(&so_orc, S1.omega);
            for (int i = 0; i < S1.f; ++i) {
                for (int j = 0; j < S1.f; ++j) {
                    const double c = (i == j && i >= 3) ? S1.nl.damper_c[i - 2] : 0.0;
                    dd = fmax(dd, fabs(so_msd.D[i][j] - c) / sc.C);
                    dd = fmax(dd, fabs(so_msd.G[i][j]) / sc.C);
                }
            }
            CHECK_MSG(dd <= TOL, "n = %d: D - diag(c), G: %.3g", n, dd);
        }
    }
    errs_print("Omega = 0, springs + dampers, N = 1..NMAX", &w);
}

/* (2) steady spin about each principal axis, random chains, springs */
static void test_steady_spin_springs(void)
{
    errs w = {0};
    for (int n = 0; n <= NMAX_TEST; ++n) {
        for (int axis = 0; axis < 3; ++axis) {
            const double om = 0.5 + 1.25 * axis;
            const case_opts o = {200u + 10u * (uint64_t)n + (uint64_t)axis,
                                 n,
                                 axis == 1 ? TU_AXES_ALIGNED : TU_AXES_RANDOM,
                                 om,
                                 axis,
                                 1,
                                 0,
                                 0,
                                 0,
                                 0,
                                 0.0};
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            errs_max(&w, &e);
        }
    }
    errs_print("steady spin 0.5..3 rad/s about each principal axis, springs, N = 0..NMAX", &w);
}

/* (3) dampers, and a PD joint controller as an msd load callback: D = diag(c) + sym(Kd) in the
 * joint block exactly; the gains show in K (and, for non-symmetric gains, in G and N) */
static void test_dampers_and_pd_callback(void)
{
    errs w = {0};
    double dmax = 0.0, dmax_orc = 0.0;
    for (int n = 1; n <= NMAX_TEST; ++n) {
        for (int pd = 0; pd <= 2; ++pd) {
            const case_opts o = {300u + 10u * (uint64_t)n + (uint64_t)pd,
                                 n,
                                 TU_AXES_MIXED,
                                 2.0,
                                 (n + pd) % 3,
                                 1,
                                 1,
                                 pd,
                                 0,
                                 0,
                                 0.0};
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            errs_max(&w, &e);
            const scales sc = oracle_scales(&so_orc, S1.omega);
            for (int i = 0; i < S1.f; ++i) {
                for (int j = 0; j < S1.f; ++j) {
                    double c = 0.0;
                    if (i >= 3 && j >= 3) {
                        c = (i == j ? S1.nl.damper_c[i - 2] : 0.0) +
                            (pd ? 0.5 * (S1.pd.Kd[i - 3][j - 3] + S1.pd.Kd[j - 3][i - 3]) : 0.0);
                    }
                    dmax = fmax(dmax, fabs(so_msd.D[i][j] - c) / sc.D);
                    dmax_orc = fmax(dmax_orc, fabs(so_orc.D[i][j] - c) / sc.D);
                }
            }
        }
    }
    errs_print("dampers, PD controller (none / diagonal / full gains), Omega = 2", &w);
    printf("  D vs diag(c) + sym(Kd): max rel err msd %.2e, oracle %.2e\n", dmax, dmax_orc);
    CHECK(dmax <= TOL);
    CHECK(dmax_orc <= 1e-12); /* the oracle's own complex steps: 2e-13 at N = 16 */
}

/* (4) body-fixed (follower) force and couple pairs that cancel only in the reference
 * configuration: a circulatory N */
static void test_follower_loads_circulatory(void)
{
    errs w = {0};
    double nrel_min = INFINITY;
    for (int n = 1; n <= NMAX_TEST; ++n) {
        for (int rep = 0; rep < 2; ++rep) {
            const double om = rep ? 1.0 : 0.0;
            const case_opts o = {400u + 10u * (uint64_t)n + (uint64_t)rep,
                                 n,
                                 TU_AXES_RANDOM,
                                 om,
                                 2,
                                 1,
                                 rep,
                                 0,
                                 1,
                                 0,
                                 0.0};
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            errs_max(&w, &e);
            const int f = S1.f;
            const double nrel =
                max_abs_m(&so_orc.N[0][0], f, f, NW_MAX) / max_abs_m(&so_orc.S[0][0], f, f, NW_MAX);
            nrel_min = fmin(nrel_min, nrel);
        }
    }
    errs_print("follower force and couple pairs (Omega = 0 and 1), N = 1..NMAX", &w);
    printf("  smallest max|N| / max|K + N| of these cases: %.2e (N is not trivially zero)\n",
           nrel_min);
    CHECK(nrel_min > 1e-3);
}

/* (5) the structure of msd's (and the oracle's) matrices */
static void test_structure(void)
{
    double sym = 0.0, nd_cons = 0.0, g_rest = 0.0, orc_struct = 0.0;
    int spd_ok = 1;
    for (int n = 0; n <= NMAX_TEST; ++n) {
        for (int kind = 0; kind < 4; ++kind) {
            /* 0: conservative spin; 1: conservative at rest; 2: damped + PD; 3: follower */
            const case_opts o = {500u + 10u * (uint64_t)n + (uint64_t)kind,
                                 n,
                                 TU_AXES_MIXED,
                                 (kind == 1) ? 0.0 : 1.3,
                                 kind % 3,
                                 1,
                                 kind == 2,
                                 kind == 2 ? 2 : 0,
                                 kind == 3,
                                 0,
                                 0.0};
            if (kind == 3 && n == 0) {
                continue;
            }
            if (kind == 1 && n == 0) {
                continue; /* a free body at rest: all of K, C vanish */
            }
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            const int f = S1.f;
            const scales sc = oracle_scales(&so_orc, S1.omega);
            spd_ok &= is_spd(&so_msd.M[0][0], f, MSD_SO_MAX);
            CHECK(is_spd(&so_orc.M[0][0], f, NW_MAX));
            sym = fmax(sym, sym_defect(&so_msd.M[0][0], f, MSD_SO_MAX, 1.0) / sc.M);
            sym = fmax(sym, sym_defect(&so_msd.D[0][0], f, MSD_SO_MAX, 1.0) / sc.C);
            sym = fmax(sym, sym_defect(&so_msd.K[0][0], f, MSD_SO_MAX, 1.0) / sc.S);
            sym = fmax(sym, sym_defect(&so_msd.G[0][0], f, MSD_SO_MAX, -1.0) / sc.C);
            sym = fmax(sym, sym_defect(&so_msd.N[0][0], f, MSD_SO_MAX, -1.0) / sc.S);
            orc_struct = fmax(orc_struct, sym_defect(&so_orc.M[0][0], f, NW_MAX, 1.0) / sc.M);
            if (kind <= 1) {
                /* conservative, undamped: D = 0, N = 0 (both sides) */
                nd_cons = fmax(nd_cons, max_abs_m(&so_msd.D[0][0], f, f, MSD_SO_MAX) / sc.C);
                nd_cons = fmax(nd_cons, max_abs_m(&so_msd.N[0][0], f, f, MSD_SO_MAX) / sc.S);
                orc_struct = fmax(orc_struct, max_abs_m(&so_orc.D[0][0], f, f, NW_MAX) / sc.C);
                orc_struct = fmax(orc_struct, max_abs_m(&so_orc.N[0][0], f, f, NW_MAX) / sc.S);
            }
            if (kind == 1) {
                g_rest = fmax(g_rest, max_abs_m(&so_msd.G[0][0], f, f, MSD_SO_MAX) / sc.C);
                orc_struct = fmax(orc_struct, max_abs_m(&so_orc.G[0][0], f, f, NW_MAX) / sc.C);
            }
        }
    }
    printf("  msd: M SPD %s; symmetry of M, D, K / skewness of G, N: max defect %.2e\n",
           spd_ok ? "yes" : "NO", sym);
    printf("  msd: conservative undamped |D|, |N|: %.2e; at rest |G|: %.2e; oracle's "
           "structural defects %.2e\n",
           nd_cons, g_rest, orc_struct);
    CHECK(spd_ok);
    CHECK(sym <= 1e-13);
    CHECK(nd_cons <= TOL);
    CHECK(g_rest <= TOL);
    CHECK(orc_struct <= 1e-12);
}

/* (6) the ORBIT form, and a drifting centre of mass, give the same result */
static void test_orbit_form_and_drift(void)
{
    errs w = {0};
    double paper_vs_orbit = 0.0;
    static msd_second_order paper;
    for (int n = 0; n <= NMAX_TEST; ++n) {
        for (int rep = 0; rep < 2; ++rep) {
            case_opts o = {600u + 10u * (uint64_t)n + (uint64_t)rep,
                           n,
                           TU_AXES_RANDOM,
                           2.5,
                           rep ? 0 : 2,
                           1,
                           rep,
                           rep ? 1 : 0,
                           n >= 1,
                           0,
                           rep ? 3.0 : 0.0};
            errs e;
            if (!setup(&o, &S1)) {
                CHECK_MSG(0, "setup failed, seed %llu", (unsigned long long)o.seed);
                continue;
            }
            compare_sys(&S1, &e);
            errs_max(&w, &e);
            paper = so_msd;
            o.orbit = 1;
            CHECK(setup(&o, &S1));
            CHECK(S1.state.form == MSD_FORM_ORBIT);
            compare_sys(&S1, &e);
            errs_max(&w, &e);
            const scales sc = oracle_scales(&so_orc, S1.omega);
            const int f = S1.f;
            paper_vs_orbit = fmax(
                paper_vs_orbit,
                max_diff_m(&paper.M[0][0], MSD_SO_MAX, &so_msd.M[0][0], MSD_SO_MAX, f, f) / sc.M);
            paper_vs_orbit = fmax(
                paper_vs_orbit,
                max_diff_m(&paper.D[0][0], MSD_SO_MAX, &so_msd.D[0][0], MSD_SO_MAX, f, f) / sc.D);
            paper_vs_orbit = fmax(
                paper_vs_orbit,
                max_diff_m(&paper.G[0][0], MSD_SO_MAX, &so_msd.G[0][0], MSD_SO_MAX, f, f) / sc.G);
            paper_vs_orbit = fmax(
                paper_vs_orbit,
                max_diff_m(&paper.K[0][0], MSD_SO_MAX, &so_msd.K[0][0], MSD_SO_MAX, f, f) / sc.K);
            paper_vs_orbit = fmax(
                paper_vs_orbit,
                max_diff_m(&paper.N[0][0], MSD_SO_MAX, &so_msd.N[0][0], MSD_SO_MAX, f, f) / sc.N);
            paper_vs_orbit =
                fmax(paper_vs_orbit, max_diff_m(&paper.H[0][0], 6 + MSD_MAX_LINKS, &so_msd.H[0][0],
                                                6 + MSD_MAX_LINKS, f, n + 6) /
                                         sc.H);
        }
    }
    errs_print("PAPER and ORBIT forms, centre of mass fixed and drifting at 3 m/s", &w);
    printf("  msd PAPER vs ORBIT: max rel diff %.2e\n", paper_vs_orbit);
    CHECK(paper_vs_orbit <= TOL);
}

/* The same cases on chains up to 16 links: round-off grows with N (measured at N = 16: 9.2e-10
 * of N's scale in the drifting ORBIT case, 1.5e-10 with the PD callback, 3.3e-12 elsewhere),
 * so the tolerance is 1e-8 here. */
static void test_long_chains(void)
{
    NMAX_TEST = MSD_MAX_LINKS < 16 ? MSD_MAX_LINKS : 16;
    TOL = 1e-8;
    printf("  (N up to %d, tolerance %.0e)\n", NMAX_TEST, TOL);
    test_steady_spin_springs();
    test_dampers_and_pd_callback();
    test_follower_loads_circulatory();
    test_structure();
    test_orbit_form_and_drift();
    NMAX_TEST = MSD_MAX_LINKS < 5 ? MSD_MAX_LINKS : 5;
    TOL = 1e-10;
}

int main(void)
{
    RUN(test_oracle_mass_is_schur_complement);
    RUN(test_oracle_euler_rigid_body);
    RUN(test_oracle_reduced_equations_vs_kane);
    RUN(test_oracle_complex_step_and_time);
    RUN(test_at_rest_springs_dampers);
    RUN(test_steady_spin_springs);
    RUN(test_dampers_and_pd_callback);
    RUN(test_follower_loads_circulatory);
    RUN(test_structure);
    RUN(test_orbit_form_and_drift);
    RUN(test_long_chains);
    return TU_RESULT();
}
