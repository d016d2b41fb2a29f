/* test_work_access.c - the msd_work_* functions (src/work_access.c): what a workspace holds of
 * its last evaluation, in the user's frames. Expected values come from forward kinematics
 * written here on msd_joint_rotation (velocities by central differences, axial inertias by
 * summing the bodies' inertias about each joint), from the rates and loads the test itself
 * gave, or from what the load callback received. */
#include "test_util.h"

/* ---- a system with known positions and rates ---- */

typedef struct sys {
    msd_model m;
    msd_state s;
    msd_rates v;                 /* the rates the state was set from */
    double q[4];                 /* attitude, inertial <- base */
    double theta[MSD_MAX_LINKS];
} sys;

static int make_sys(uint64_t seed, int n, int axes, msd_form form, msd_rates_method method,
                    sys *x)
{
    tu_rng r = {seed};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, n, axes, &base, links);
    if (msd_model_build(&x->m, &base, links, n) != MSD_OK ||
        msd_model_set_form(&x->m, form) != MSD_OK ||
        msd_model_set_rates_method(&x->m, method) != MSD_OK) {
        return 0;
    }
    double pos[3];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(&r, -10.0, 10.0);
    }
    tu_random_quat(&r, x->q);
    memset(x->theta, 0, sizeof(x->theta));
    for (int k = 0; k < n; ++k) {
        x->theta[k] = tu_uniform(&r, -3.0, 3.0);
    }
    tu_random_rates(&r, n, 0.7, &x->v);
    if (form == MSD_FORM_ORBIT) { /* an orbital speed: the relative motion must not hide it */
        x->v.v_base[0] += 7500.0;
    }
    return msd_state_set(&x->m, pos, x->q, x->theta, &x->v, 0.0, &x->s) == MSD_OK;
}

/* ---- forward kinematics on msd_joint_rotation (user frames) ---- */

static void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    double t[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
        }
    }
    memcpy(C, t, sizeof(t));
}

static void mat_vec(double A[3][3], const double x[3], double y[3])
{
    double t[3];
    for (int i = 0; i < 3; ++i) {
        t[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    }
    memcpy(y, t, sizeof(t));
}

static void mat_t_vec(double A[3][3], const double x[3], double y[3])
{
    double t[3];
    for (int i = 0; i < 3; ++i) {
        t[i] = A[0][i] * x[0] + A[1][i] * x[1] + A[2][i] * x[2];
    }
    memcpy(y, t, sizeof(t));
}

/* R_0k (body k -> base) and the position of O_k from O_0, base frame, at angles theta. */
static void pose(const msd_model *m, const double *theta, int body, double R[3][3], double p[3])
{
    memset(R, 0, 9 * sizeof(double));
    R[0][0] = R[1][1] = R[2][2] = 1.0;
    p[0] = p[1] = p[2] = 0.0;
    for (int k = 1; k <= body; ++k) {
        double b[3], A[3][3];
        mat_vec(R, m->link[k - 1].b, b);
        for (int i = 0; i < 3; ++i) {
            p[i] += b[i];
        }
        CHECK_STATUS(msd_joint_rotation(m, k, theta[k - 1], A), MSD_OK);
        mat_mul(R, A, R);
    }
}

/* Rotation by the angle |w| h about w (Rodrigues). */
static void rotation_of(const double w[3], double h, double E[3][3])
{
    const double nw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), a = nw * h;
    const double u[3] = {w[0] / nw, w[1] / nw, w[2] / nw};
    const double c = cos(a), s = sin(a), t = 1.0 - c;
    const double X[3][3] = {{0.0, -u[2], u[1]}, {u[2], 0.0, -u[0]}, {-u[1], u[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            E[i][j] = (i == j ? c : 0.0) + s * X[i][j] + t * u[i] * u[j];
        }
    }
}

/* Inertial attitude (body k -> inertial) and position of O_k (from O_0's position at time 0)
 * at time h along the motion with the rates x->v held constant. */
static void motion(const sys *x, int body, double h, double RI[3][3], double r[3])
{
    double R0[3][3], E[3][3], Rk[3][3], p[3], theta[MSD_MAX_LINKS];
    tu_quat_matrix(x->q, R0);
    rotation_of(x->v.w_base, h, E); /* w_base in base components: R0(h) = R0 E(h) */
    mat_mul(R0, E, R0);
    for (int k = 0; k < x->m.n; ++k) {
        theta[k] = x->theta[k] + h * x->v.thetadot[k];
    }
    pose(&x->m, theta, body, Rk, p);
    mat_mul(R0, Rk, RI);
    double v0[3], pi[3];
    tu_quat_matrix(x->q, E);
    mat_vec(E, x->v.v_base, v0); /* O_0 moves at R0(0) v_base (constant over the difference) */
    mat_vec(R0, p, pi);
    for (int i = 0; i < 3; ++i) {
        r[i] = h * v0[i] + pi[i];
    }
}

/* w (inertial angular velocity) and v (inertial velocity of O_k), body-k frame, by central
 * differences of the motion. The linear part of O_0's motion is exact; the rest O(h^2). */
static void velocity_by_differences(const sys *x, int body, double w[3], double v[3])
{
    const double h = 1e-5;
    double Rp[3][3], Rm[3][3], R[3][3], rp[3], rm[3], r[3];
    motion(x, body, h, Rp, rp);
    motion(x, body, -h, Rm, rm);
    motion(x, body, 0.0, R, r);
    double W[3][3], dR[3][3], dv[3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            dR[i][j] = (Rp[i][j] - Rm[i][j]) / (2.0 * h);
        }
        dv[i] = (rp[i] - rm[i]) / (2.0 * h);
    }
    double Rt[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Rt[i][j] = R[j][i];
        }
    }
    mat_mul(Rt, dR, W); /* R^T dR/dt = w^ in body components */
    w[0] = 0.5 * (W[2][1] - W[1][2]);
    w[1] = 0.5 * (W[0][2] - W[2][0]);
    w[2] = 0.5 * (W[1][0] - W[0][1]);
    mat_t_vec(R, dv, v);
}

/* J^a_k = a_k . J_k a_k, J_k = sum over bodies j >= k of their inertia about O_k (frame k). */
static void axial_inertias_by_sum(const msd_model *m, const double *theta, double *Ja)
{
    for (int k = 1; k <= m->n; ++k) {
        double Rk[3][3], pk[3], J[3][3] = {{0.0}};
        pose(m, theta, k, Rk, pk);
        for (int j = k; j <= m->n; ++j) {
            const msd_body *b = &m->link[j - 1].body;
            double Rj[3][3], pj[3], c0[3], d[3], Rkj[3][3], Rkt[3][3], I[3][3], T[3][3];
            pose(m, theta, j, Rj, pj);
            mat_vec(Rj, b->com, c0);
            for (int i = 0; i < 3; ++i) {
                c0[i] += pj[i] - pk[i];
            }
            mat_t_vec(Rk, c0, d); /* centre of mass of j from O_k, frame k */
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    Rkt[r][c] = Rk[c][r];
                }
            }
            mat_mul(Rkt, Rj, Rkj);
            double Ic[3][3];
            memcpy(Ic, b->inertia, sizeof(Ic));
            mat_mul(Rkj, Ic, T);
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    I[r][c] = T[r][0] * Rkj[c][0] + T[r][1] * Rkj[c][1] + T[r][2] * Rkj[c][2];
                }
            }
            const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    J[r][c] += I[r][c] + b->mass * ((r == c ? dd : 0.0) - d[r] * d[c]);
                }
            }
        }
        const double *a = m->link[k - 1].axis;
        double Ja_k = 0.0;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                Ja_k += a[r] * J[r][c] * a[c];
            }
        }
        Ja[k - 1] = Ja_k;
    }
}

/* ---- a callback that adds known loads and records what it was given ---- */

typedef struct recorder {
    int calls;
    msd_rates rates;                 /* the last call's */
    double Ja[MSD_MAX_LINKS];
    int had_ja;
    int fail;                        /* 1: return failure */
} recorder;

static const double ADDED_FORCE[3] = {0.5, -1.25, 2.0};

static int record(const msd_model *m, const msd_state *s, const msd_rates *v, const double *Ja,
                  msd_loads *ld, void *user)
{
    (void)s;
    recorder *r = user;
    r->calls++;
    r->rates = *v;
    r->had_ja = Ja != NULL;
    if (Ja != NULL) {
        memcpy(r->Ja, Ja, (size_t)m->n * sizeof(double));
    }
    for (int i = 0; i < 3; ++i) {
        ld->force[m->n][i] += ADDED_FORCE[i];
    }
    for (int k = 0; k < m->n; ++k) {
        ld->u[k] += 0.125 * (k + 1);
    }
    return r->fail;
}

static void constant_loads(const msd_model *m, msd_loads *ld)
{
    CHECK_STATUS(msd_loads_zero(ld), MSD_OK);
    for (int k = 0; k <= m->n; ++k) {
        for (int i = 0; i < 3; ++i) {
            ld->force[k][i] = 0.1 * (k + 1) + i;
            ld->moment[k][i] = -0.2 * (k + 1) + 0.5 * i;
        }
    }
    for (int k = 0; k < m->n; ++k) {
        ld->u[k] = -0.3 * (k + 1);
    }
    ld->u_wheel[0] = 0.75; /* a model without wheels ignores it */
    ld->accel_inertial[2] = -9.81;
}

/* n links, within the build's capacity */
#define N_OF(n) ((n) < MSD_MAX_LINKS ? (n) : MSD_MAX_LINKS)

static const msd_form FORMS[2] = {MSD_FORM_PAPER, MSD_FORM_ORBIT};
static const msd_rates_method METHODS[2] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED};

/* ---- tests ---- */

static void body_velocities_match_differences_of_forward_kinematics(void)
{
    for (int f = 0; f < 2; ++f) {
        for (int me = 0; me < 2; ++me) {
            sys x;
            CHECK(make_sys(11u + (uint64_t)(2 * f + me), N_OF(6), TU_AXES_MIXED, FORMS[f],
                           METHODS[me], &x));
            msd_work w;
            msd_state d;
            CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
            for (int k = 0; k <= x.m.n; ++k) {
                double wk[3], vk[3], we[3], ve[3];
                CHECK_STATUS(msd_work_body_velocity(&x.m, &w, k, wk, vk), MSD_OK);
                velocity_by_differences(&x, k, we, ve);
                for (int i = 0; i < 3; ++i) {
                    CHECK_CLOSE(wk[i], we[i], 1e-8, 1.0);
                    CHECK_CLOSE(vk[i], ve[i], 1e-8, 1.0);
                }
                double only_w[3], only_v[3]; /* either output alone: the same bits */
                CHECK_STATUS(msd_work_body_velocity(&x.m, &w, k, only_w, NULL), MSD_OK);
                CHECK_STATUS(msd_work_body_velocity(&x.m, &w, k, NULL, only_v), MSD_OK);
                CHECK(memcmp(only_w, wk, sizeof(wk)) == 0 && memcmp(only_v, vk, sizeof(vk)) == 0);
            }
        }
    }
}

/* Base rotating at W about z, one link on a z axis at b = (L, 0, 0) turning at wd: the link
 * turns at W + wd and its origin moves at W x b. */
static void two_body_velocities_are_the_closed_form(void)
{
    msd_body base = {100.0, {0.0, 0.0, 0.0}, {{10.0, 0.0, 0.0}, {0.0, 12.0, 0.0}, {0.0, 0.0, 14.0}},
                     ""};
    msd_link l;
    memset(&l, 0, sizeof(l));
    l.body.mass = 5.0;
    l.body.com[0] = 0.5;
    l.body.inertia[0][0] = l.body.inertia[1][1] = l.body.inertia[2][2] = 0.4;
    l.b[0] = 2.0;
    l.q[0] = 1.0;
    l.axis[2] = 1.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &l, 1), MSD_OK);
    const double W = 0.3, wd = -0.7, q[4] = {1.0, 0.0, 0.0, 0.0}, r0[3] = {0.0, 0.0, 0.0};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = W;
    v.thetadot[0] = wd;
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, r0, q, NULL, &v, 0.0, &s), MSD_OK);
    msd_work w;
    msd_state d;
    CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
    double w1[3], v1[3], w0[3], v0[3];
    CHECK_STATUS(msd_work_body_velocity(&m, &w, 1, w1, v1), MSD_OK);
    CHECK_STATUS(msd_work_body_velocity(&m, &w, 0, w0, v0), MSD_OK);
    CHECK_CLOSE(w1[0], 0.0, 1e-14, 1.0);
    CHECK_CLOSE(w1[1], 0.0, 1e-14, 1.0);
    CHECK_CLOSE(w1[2], W + wd, 1e-14, 1.0);
    CHECK_CLOSE(v1[0], 0.0, 1e-14, 1.0);
    CHECK_CLOSE(v1[1], W * 2.0, 1e-14, 1.0);
    CHECK_CLOSE(v1[2], 0.0, 1e-14, 1.0);
    CHECK_CLOSE(w0[2], W, 1e-14, 1.0);
    CHECK_CLOSE(v0[0], 0.0, 1e-14, 1.0);
    CHECK_CLOSE(v0[1], 0.0, 1e-14, 1.0);
}

static void rates_are_those_the_state_was_set_from(void)
{
    for (int f = 0; f < 2; ++f) {
        for (int me = 0; me < 2; ++me) {
            sys x;
            CHECK(make_sys(31u + (uint64_t)(2 * f + me), N_OF(7), TU_AXES_RANDOM, FORMS[f],
                           METHODS[me], &x));
            msd_work w;
            msd_state d;
            CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
            msd_rates got;
            memset(&got, 0xA5, sizeof(got));
            CHECK_STATUS(msd_work_rates(&x.m, &w, &got), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(got.v_base[i], x.v.v_base[i], 1e-10, 1.0);
                CHECK_CLOSE(got.w_base[i], x.v.w_base[i], 1e-10, 1.0);
            }
            for (int k = 0; k < MSD_MAX_LINKS; ++k) {
                if (k < x.m.n) {
                    CHECK_CLOSE(got.thetadot[k], x.v.thetadot[k], 1e-10, 1.0);
                } else {
                    CHECK(got.thetadot[k] == 0.0); /* entries past n are zero */
                }
            }
        }
    }
}

static void axial_inertias_match_a_sum_over_the_bodies(void)
{
    for (int me = 0; me < 2; ++me) {
        sys x;
        CHECK(make_sys(51u + (uint64_t)me, N_OF(9), TU_AXES_RANDOM, MSD_FORM_PAPER, METHODS[me],
                       &x));
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
        double Ja[MSD_MAX_LINKS], expect[MSD_MAX_LINKS], direct[MSD_MAX_LINKS];
        CHECK_STATUS(msd_work_axial_inertias(&x.m, &w, Ja), MSD_OK);
        axial_inertias_by_sum(&x.m, x.theta, expect);
        for (int k = 0; k < x.m.n; ++k) {
            CHECK_CLOSE(Ja[k], expect[k], 1e-12, 1.0);
        }
        /* documented: the same bits as msd_axial_inertias at the evaluation's angles */
        CHECK_STATUS(msd_axial_inertias(&x.m, &x.s, NULL, direct), MSD_OK);
        CHECK(memcmp(direct, Ja, (size_t)x.m.n * sizeof(double)) == 0);
    }
}

/* Fills the stack below the caller with garbage, so that a local workspace that is read
 * before it is written shows it. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
static double scribble_stack(unsigned char byte)
{
    volatile unsigned char junk[3 * sizeof(msd_work)];
    for (size_t i = 0; i < sizeof(junk); ++i) {
        junk[i] = byte;
    }
    return (double)junk[sizeof(junk) / 2];
}

/* On a tree with prismatic joints (the fuzzers' finding: the joint offsets at the
 * displacements were not carried into the local workspace, and stack garbage came out). */
static void axial_inertias_on_trees_with_slides_are_msd_axial_inertias(void)
{
    tu_rng r = {4242};
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 1 + (int)(tu_next(&r) % MSD_MAX_LINKS);
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        int parent[MSD_MAX_LINKS];
        double theta[MSD_MAX_LINKS];
        tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
        for (int k = 1; k <= n; ++k) {
            parent[k - 1] = (int)(tu_next(&r) % (unsigned)k);
            links[k - 1].type = (tu_next(&r) % 2) ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
            theta[k - 1] = tu_uniform(&r, -1.0, 1.0);
        }
        static msd_model m;
        static msd_work w;
        msd_state s, d;
        const double pos[3] = {1.0, 2.0, 3.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
        CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, NULL, 0.0, &s), MSD_OK);
        CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
        double Ja[MSD_MAX_LINKS], direct[MSD_MAX_LINKS];
        CHECK(scribble_stack((unsigned char)(0x5A + trial)) >= 0.0);
        CHECK_STATUS(msd_work_axial_inertias(&m, &w, Ja), MSD_OK);
        CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, direct), MSD_OK);
        CHECK_MSG(memcmp(direct, Ja, (size_t)n * sizeof(double)) == 0, "trial %d (n %d)", trial,
                  n);
        for (int k = 1; k <= n; ++k) { /* a slide's is its subtree's mass */
            if (links[k - 1].type == MSD_JOINT_PRISMATIC) {
                CHECK(Ja[k - 1] > 0.0);
            }
        }
    }
}

/* After msd_step the workspace holds the last RK stage: its rates and J^a are what the
 * callback was given last (the same bits). */
static void after_a_step_the_workspace_holds_the_last_stage(void)
{
    for (int me = 0; me < 2; ++me) {
        sys x;
        CHECK(make_sys(61u + (uint64_t)me, N_OF(5), TU_AXES_MIXED, MSD_FORM_PAPER, METHODS[me],
                       &x));
        recorder rec;
        memset(&rec, 0, sizeof(rec));
        msd_loads ld;
        constant_loads(&x.m, &ld);
        ld.callback = record;
        ld.user = &rec;
        msd_work w;
        CHECK_STATUS(msd_step(&x.m, &x.s, &ld, 0.01, NULL, &w, NULL), MSD_OK);
        CHECK(rec.calls == 4);
        CHECK(rec.had_ja == (METHODS[me] == MSD_RATES_CHOLESKY)); /* NULL on the articulated path */
        msd_rates got;
        CHECK_STATUS(msd_work_rates(&x.m, &w, &got), MSD_OK);
        CHECK(memcmp(got.v_base, rec.rates.v_base, sizeof(got.v_base)) == 0);
        CHECK(memcmp(got.w_base, rec.rates.w_base, sizeof(got.w_base)) == 0);
        CHECK(memcmp(got.thetadot, rec.rates.thetadot, (size_t)x.m.n * sizeof(double)) == 0);
        if (rec.had_ja) {
            double Ja[MSD_MAX_LINKS];
            CHECK_STATUS(msd_work_axial_inertias(&x.m, &w, Ja), MSD_OK);
            CHECK(memcmp(Ja, rec.Ja, (size_t)x.m.n * sizeof(double)) == 0);
        }
    }
}

static void loads_are_the_constant_ones_plus_the_callbacks(void)
{
    for (int f = 0; f < 2; ++f) {
        for (int me = 0; me < 2; ++me) {
            sys x;
            CHECK(make_sys(71u + (uint64_t)(2 * f + me), N_OF(4), TU_AXES_RANDOM, FORMS[f],
                           METHODS[me], &x));
            const int n = x.m.n;
            recorder rec;
            memset(&rec, 0, sizeof(rec));
            msd_loads ld, given;
            constant_loads(&x.m, &ld);
            given = ld;
            ld.callback = record;
            ld.user = &rec;
            msd_work w;
            msd_state d_cb, d_again;
            CHECK_STATUS(msd_derivatives(&x.m, &x.s, &ld, &w, &d_cb), MSD_OK);
            msd_loads got;
            memset(&got, 0xA5, sizeof(got));
            CHECK_STATUS(msd_work_loads(&x.m, &w, &got), MSD_OK);
            CHECK(got.callback == NULL && got.user == NULL);
            for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
                for (int i = 0; i < 3; ++i) {
                    const double add = k == n ? ADDED_FORCE[i] : 0.0;
                    const double fe = k > n ? 0.0 : given.force[k][i] + add;
                    const double me_ = k > n ? 0.0 : given.moment[k][i];
                    CHECK(got.force[k][i] == fe);
                    CHECK(got.moment[k][i] == me_);
                }
            }
            for (int k = 0; k < MSD_MAX_LINKS; ++k) {
                CHECK(got.u[k] == (k < n ? given.u[k] + 0.125 * (k + 1) : 0.0));
            }
            CHECK(got.u_wheel[0] == 0.0); /* no wheels: entries past n_wheels are zero */
            CHECK(got.accel_inertial[0] == 0.0 && got.accel_inertial[2] == -9.81);
            /* given back as constant loads, they reproduce the evaluation without a callback */
            msd_work w2;
            CHECK_STATUS(msd_derivatives(&x.m, &x.s, &got, &w2, &d_again), MSD_OK);
            CHECK(memcmp(&d_cb, &d_again, sizeof(d_cb)) == 0);
            CHECK(rec.calls == 1);
        }
    }
}

static void loads_without_callback_or_without_loads(void)
{
    sys x;
    CHECK(make_sys(81u, N_OF(3), TU_AXES_COORDINATE, MSD_FORM_PAPER, MSD_RATES_CHOLESKY, &x));
    msd_loads ld, got;
    constant_loads(&x.m, &ld);
    msd_work w;
    msd_state d;
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, &ld, &w, &d), MSD_OK);
    CHECK_STATUS(msd_work_loads(&x.m, &w, &got), MSD_OK);
    CHECK(memcmp(got.force, ld.force, (size_t)(x.m.n + 1) * sizeof(ld.force[0])) == 0);
    CHECK(memcmp(got.u, ld.u, (size_t)x.m.n * sizeof(double)) == 0);
    CHECK(got.accel_inertial[2] == -9.81);
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    memset(&got, 0xA5, sizeof(got));
    CHECK_STATUS(msd_work_loads(&x.m, &w, &got), MSD_OK);
    msd_loads zero;
    memset(&zero, 0, sizeof(zero));
    zero.callback = NULL;
    zero.user = NULL;
    CHECK(memcmp(&got, &zero, sizeof(got)) == 0);
}

/* Every accessor with the same workspace, model and a valid output: status s expected. */
static void expect_all(const msd_model *m, const msd_work *w, msd_status s)
{
    msd_rates r;
    double Ja[MSD_MAX_LINKS], wk[3], vk[3];
    msd_loads l;
    memset(&r, 0x5A, sizeof(r));
    memset(Ja, 0x5A, sizeof(Ja));
    memset(wk, 0x5A, sizeof(wk));
    memset(vk, 0x5A, sizeof(vk));
    memset(&l, 0x5A, sizeof(l));
    CHECK_STATUS(msd_work_rates(m, w, &r), s);
    CHECK_STATUS(msd_work_axial_inertias(m, w, Ja), s);
    CHECK_STATUS(msd_work_body_velocity(m, w, 0, wk, vk), s);
    CHECK_STATUS(msd_work_loads(m, w, &l), s);
    if (s != MSD_OK) { /* outputs untouched */
        unsigned char pat[sizeof(l)];
        memset(pat, 0x5A, sizeof(pat));
        CHECK(memcmp(&r, pat, sizeof(r)) == 0 && memcmp(Ja, pat, sizeof(Ja)) == 0);
        CHECK(memcmp(wk, pat, sizeof(wk)) == 0 && memcmp(vk, pat, sizeof(vk)) == 0);
        CHECK(memcmp(&l, pat, sizeof(l)) == 0);
    }
}

static void a_workspace_without_an_evaluation_of_this_model_is_refused(void)
{
    sys x;
    CHECK(make_sys(91u, N_OF(4), TU_AXES_RANDOM, MSD_FORM_PAPER, MSD_RATES_CHOLESKY, &x));
    static msd_work w; /* static: zeroed */
    msd_state d;
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION); /* zeroed */
    memset(&w, 0xA5, sizeof(w));
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION); /* garbage */
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    expect_all(&x.m, &w, MSD_OK);
    msd_model copy = x.m; /* the same model at another address is another model */
    expect_all(&copy, &w, MSD_ERR_NO_EVALUATION);
    /* a call that writes the workspace without evaluating ends the evaluation held */
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&x.m, &x.s, &w, &v), MSD_OK);
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    double e;
    CHECK_STATUS(msd_kinetic_energy(&x.m, &x.s, &w, &e), MSD_OK);
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    double Ja[MSD_MAX_LINKS];
    CHECK_STATUS(msd_axial_inertias(&x.m, &x.s, &w, Ja), MSD_OK);
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    /* a failed evaluation holds nothing */
    recorder rec;
    memset(&rec, 0, sizeof(rec));
    rec.fail = 1;
    msd_loads ld;
    constant_loads(&x.m, &ld);
    ld.callback = record;
    ld.user = &rec;
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, &ld, &w, &d), MSD_ERR_CALLBACK);
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    /* a call refused before it writes leaves the evaluation held */
    CHECK_STATUS(msd_step(&x.m, &x.s, NULL, 0.01, NULL, &w, NULL), MSD_OK);
    expect_all(&x.m, &w, MSD_OK);
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, NULL), MSD_ERR_NULL);
    expect_all(&x.m, &w, MSD_OK);
    /* the same model object given a wheel, or rebuilt with another number of links: the
     * evaluation held has no entries for the new wheel or link (reading them returned stale or
     * never-written memory before this check) */
    const double axis[3] = {0.0, 0.0, 1.0};
    CHECK_STATUS(msd_model_add_wheel(&x.m, axis, 0.01, 0.0), MSD_OK);
    expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    msd_state s2;
    CHECK_STATUS(msd_state_set(&x.m, x.s.r_inertial, x.s.q_base, x.s.theta, NULL, 0.0, &s2),
                 MSD_OK);
    CHECK_STATUS(msd_derivatives(&x.m, &s2, NULL, &w, &d), MSD_OK);
    expect_all(&x.m, &w, MSD_OK);
    const int n = x.m.n;
    if (n < MSD_MAX_LINKS) {
        msd_link more[MSD_MAX_LINKS];
        memcpy(more, x.m.link, (size_t)n * sizeof(more[0]));
        more[n] = more[n - 1];
        CHECK_STATUS(msd_model_rebuild(&x.m, &x.m.base, more, n + 1), MSD_OK);
        expect_all(&x.m, &w, MSD_ERR_NO_EVALUATION);
    }
}

static void bad_arguments_get_their_status(void)
{
    sys x;
    CHECK(make_sys(101u, N_OF(3), TU_AXES_RANDOM, MSD_FORM_ORBIT, MSD_RATES_ARTICULATED, &x));
    msd_work w;
    msd_state d;
    CHECK_STATUS(msd_derivatives(&x.m, &x.s, NULL, &w, &d), MSD_OK);
    msd_rates r;
    double Ja[MSD_MAX_LINKS], wk[3], vk[3];
    msd_loads l;
    /* model */
    expect_all(NULL, &w, MSD_ERR_NULL);
    msd_model broken = x.m;
    broken.n = MSD_MAX_LINKS + 1;
    expect_all(&broken, &w, MSD_ERR_MODEL);
    /* workspace and outputs */
    expect_all(&x.m, NULL, MSD_ERR_NULL);
    CHECK_STATUS(msd_work_rates(&x.m, &w, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_work_axial_inertias(&x.m, &w, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, 1, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_work_loads(&x.m, &w, NULL), MSD_ERR_NULL);
    /* body index */
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, -1, wk, vk), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, x.m.n + 1, wk, vk), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, x.m.n, wk, vk), MSD_OK);
    /* an output or the model inside the workspace (storage fields used as targets) */
    CHECK_STATUS(msd_work_rates(&x.m, &w, &w.rates), MSD_ERR_ALIAS);
    CHECK_STATUS(msd_work_axial_inertias(&x.m, &w, w.Ja), MSD_ERR_ALIAS);
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, 1, w.v_cm, vk), MSD_ERR_ALIAS);
    CHECK_STATUS(msd_work_body_velocity(&x.m, &w, 1, wk, w.v_cm), MSD_ERR_ALIAS);
    CHECK_STATUS(msd_work_loads(&x.m, &w, &w.loads), MSD_ERR_ALIAS);
    (void)r;
    (void)Ja;
    (void)l;
    /* the new status has its strings */
    CHECK(strcmp(msd_status_name(MSD_ERR_NO_EVALUATION), "MSD_ERR_NO_EVALUATION") == 0);
    CHECK(strncmp(msd_status_str(MSD_ERR_NO_EVALUATION), "MSD_ERR_NO_EVALUATION: ", 23) == 0);
}

int main(void)
{
    RUN(body_velocities_match_differences_of_forward_kinematics);
    RUN(two_body_velocities_are_the_closed_form);
    RUN(rates_are_those_the_state_was_set_from);
    RUN(axial_inertias_match_a_sum_over_the_bodies);
    RUN(axial_inertias_on_trees_with_slides_are_msd_axial_inertias);
    RUN(after_a_step_the_workspace_holds_the_last_stage);
    RUN(loads_are_the_constant_ones_plus_the_callbacks);
    RUN(loads_without_callback_or_without_loads);
    RUN(a_workspace_without_an_evaluation_of_this_model_is_refused);
    RUN(bad_arguments_get_their_status);
    return TU_RESULT();
}
