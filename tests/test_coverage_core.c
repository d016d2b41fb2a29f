/* test_coverage_core.c - behaviours of the core that the other suites did not reach (found with
 * .ci/coverage.sh): joint rotations and internal-frame vectors against an independent chain of
 * the user's frames; loads on one component at a time checked against the momentum balance;
 * the articulated path's singular pivots; overflows of rates and diagnostics; the adaptive
 * step's recovery after a rejection (with an error estimate of exactly zero); steps whose end
 * time overflows; each step option out of range; axisymmetric inertias in any orientation;
 * argument checks of the form functions. Every error also leaves its outputs untouched. */
#include "test_util.h"

#include <float.h>

static msd_work work;

/* ---- helpers (3x3 arguments are not const: C11 does not convert double (*)[3] to
 * const double (*)[3]) ---- */

static void fill(void *p, size_t n)
{
    memset(p, 0xa5, n);
}

static int untouched(const void *p, size_t n)
{
    const unsigned char *c = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) {
        if (c[i] != 0xa5) {
            return 0;
        }
    }
    return 1;
}

static void mat_vec(double A[3][3], const double x[3], double y[3])
{
    for (int i = 0; i < 3; ++i) {
        y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    }
}

static void mat_t_vec(double A[3][3], const double x[3], double y[3])
{
    for (int i = 0; i < 3; ++i) {
        y[i] = A[0][i] * x[0] + A[1][i] * x[1] + A[2][i] * x[2];
    }
}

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

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* The user-frame kinematics of the chain from msd_joint_rotation alone: R[k] = base <- link k,
 * p[k] = O_k from O_0 in the base frame. */
typedef struct chain {
    double R[MSD_MAX_LINKS + 1][3][3];
    double p[MSD_MAX_LINKS + 1][3];
} chain;

static void chain_of(const msd_model *m, const double *theta, chain *c)
{
    memset(c, 0, sizeof(*c));
    for (int i = 0; i < 3; ++i) {
        c->R[0][i][i] = 1.0;
    }
    for (int k = 1; k <= m->n; ++k) {
        double A[3][3], d[3];
        CHECK_STATUS(msd_joint_rotation(m, k, theta[k - 1], A), MSD_OK);
        mat_vec(c->R[k - 1], m->link[k - 1].b, d);
        for (int i = 0; i < 3; ++i) {
            c->p[k][i] = c->p[k - 1][i] + d[i];
        }
        mat_mul(c->R[k - 1], A, c->R[k]);
    }
}

static const msd_body *body_of(const msd_model *m, int k)
{
    return k == 0 ? &m->base : &m->link[k - 1].body;
}

/* a random system: model with the given axes, random angles, random rates */
static void random_system(uint64_t seed, int n, int axes, msd_model *m, msd_state *s)
{
    tu_rng r = {seed};
    CHECK(tu_random_system(&r, n, axes, 0.5, m, s));
}

/* ---- joint rotations and internal-frame vectors ---- */

/* A_k(theta) = R(q_k) Rot(axis_k, theta): A(0) = R(q), the axis is fixed by the joint turn,
 * A is orthonormal, and turns compose: A(t1 + t2) = A(t1) R(q)^T A(t2). */
static void joint_rotation_is_the_fixed_rotation_times_the_axis_turn(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        msd_model m;
        msd_state s;
        random_system(100 + (uint64_t)a, 6, axes[a], &m, &s);
        for (int k = 1; k <= m.n; ++k) {
            double A0[3][3], A1[3][3], A2[3][3], A12[3][3], Rq[3][3], t[3][3];
            tu_quat_matrix(m.link[k - 1].q, Rq);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.0, A0), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.7, A1), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, -2.1, A2), MSD_OK);
            CHECK_STATUS(msd_joint_rotation(&m, k, 0.7 - 2.1, A12), MSD_OK);
            double RtA2[3][3];
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    RtA2[i][j] = Rq[0][i] * A2[0][j] + Rq[1][i] * A2[1][j] + Rq[2][i] * A2[2][j];
                }
            }
            mat_mul(A1, RtA2, t);
            double ax0[3], ax1[3];
            mat_vec(A1, m.axis[k], ax1);
            mat_vec(Rq, m.axis[k], ax0);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(ax1[i], ax0[i], 1e-15, 1.0);
                for (int j = 0; j < 3; ++j) {
                    CHECK_CLOSE(A0[i][j], Rq[i][j], 1e-15, 1.0);
                    CHECK_CLOSE(A12[i][j], t[i][j], 1e-14, 1.0);
                    const double d =
                        A1[i][0] * A1[j][0] + A1[i][1] * A1[j][1] + A1[i][2] * A1[j][2];
                    CHECK_CLOSE(d, i == j ? 1.0 : 0.0, 4e-15, 1.0);
                }
            }
        }
    }
}

/* The system centre of mass from the chain of msd_joint_rotation agrees with the library's
 * composites (msd_center_of_mass), for every kind of axes and fixed rotation (aligned joints
 * with 90- and 180-degree turns, a gamma turn on joint 1), in both state forms. */
static void joint_rotations_chain_to_the_libraries_centre_of_mass(void)
{
    const int axes[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};
    for (int a = 0; a < 4; ++a) {
        for (int n = 1; n <= 9; n += 4) {
            msd_model m;
            msd_state s;
            random_system(200 + 10 * (uint64_t)a + (uint64_t)n, n, axes[a], &m, &s);
            chain c;
            chain_of(&m, s.theta, &c);
            double first[3] = {0.0, 0.0, 0.0}, reach = 0.0;
            for (int k = 0; k <= n; ++k) {
                double rc[3];
                mat_vec(c.R[k], body_of(&m, k)->com, rc);
                for (int i = 0; i < 3; ++i) {
                    first[i] += body_of(&m, k)->mass * (c.p[k][i] + rc[i]);
                }
                reach = fmax(reach, norm(c.p[k]) + norm(body_of(&m, k)->com));
            }
            const double M = msd_model_mass(&m);
            double r_cm[3], v_cm[3], r_cm2[3], v_cm2[3];
            CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r_cm, v_cm), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(r_cm[i], first[i] / M, 1e-13, reach);
                CHECK(v_cm[i] == s.P0[i] / M);
            }
            /* the same physical state in the ORBIT form: same centre of mass and velocity */
            msd_state o = s;
            CHECK_STATUS(msd_state_convert(&m, &o, MSD_FORM_ORBIT), MSD_OK);
            CHECK(o.form == MSD_FORM_ORBIT);
            CHECK_STATUS(msd_center_of_mass(&m, &o, NULL, r_cm2, v_cm2), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(r_cm2[i], r_cm[i], 1e-12, reach);
                CHECK_CLOSE(v_cm2[i], v_cm[i], 1e-12, norm(v_cm) + 1e-3);
            }
        }
    }
}

/* msd_link_vector turns internal-frame vectors into link frames: the internal z axis is the
 * joint axis, the base frame is not turned, and the composite first moment C_k of the
 * workspace (bodies k..N about O_k) is the chain's, seen from link k. */
static void link_vector_turns_internal_vectors_into_link_frames(void)
{
    const int axes[3] = {TU_AXES_RANDOM, TU_AXES_ALIGNED, TU_AXES_MIXED};
    for (int a = 0; a < 3; ++a) {
        msd_model m;
        msd_state s;
        random_system(300 + (uint64_t)a, 7, axes[a], &m, &s);
        const double ez[3] = {0.0, 0.0, 1.0}, x[3] = {0.3, -1.2, 2.5};
        double y[3];
        CHECK_STATUS(msd_link_vector(&m, 0, x, y), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK(y[i] == x[i]);
        }
        double r[3], v[3];
        CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r, v), MSD_OK); /* fills work.C */
        chain c;
        chain_of(&m, s.theta, &c);
        for (int k = 1; k <= m.n; ++k) {
            CHECK_STATUS(msd_link_vector(&m, k, ez, y), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(y[i], m.axis[k][i], 1e-15, 1.0);
            }
            double expect[3] = {0.0, 0.0, 0.0}, scale = 0.0;
            for (int i = k; i <= m.n; ++i) {
                double d[3], rc[3], w[3];
                for (int j = 0; j < 3; ++j) {
                    d[j] = c.p[i][j] - c.p[k][j];
                }
                mat_vec(c.R[i], body_of(&m, i)->com, rc);
                for (int j = 0; j < 3; ++j) {
                    d[j] += rc[j];
                }
                mat_t_vec(c.R[k], d, w); /* base frame -> link k */
                for (int j = 0; j < 3; ++j) {
                    expect[j] += body_of(&m, i)->mass * w[j];
                }
                scale += body_of(&m, i)->mass * (norm(d) + 1.0);
            }
            CHECK_STATUS(msd_link_vector(&m, k, work.C[k], y), MSD_OK);
            for (int j = 0; j < 3; ++j) {
                CHECK_CLOSE(y[j], expect[j], 1e-13, scale);
            }
        }
    }
}

static void joint_rotation_and_link_vector_refuse_bad_arguments(void)
{
    msd_model m, zero;
    msd_state s;
    random_system(400, 3, TU_AXES_RANDOM, &m, &s);
    memset(&zero, 0, sizeof(zero));
    double A[3][3], y[3];
    const double x[3] = {1.0, 2.0, 3.0};
    const int bad_k[4] = {0, -1, 4, MSD_MAX_LINKS + 1};
    fill(A, sizeof(A));
    CHECK_STATUS(msd_joint_rotation(&zero, 1, 0.0, A), MSD_ERR_MODEL);
    CHECK_STATUS(msd_joint_rotation(NULL, 1, 0.0, A), MSD_ERR_NULL);
    CHECK_STATUS(msd_joint_rotation(&m, 1, 0.0, NULL), MSD_ERR_NULL);
    for (int i = 0; i < 4; ++i) {
        CHECK_STATUS(msd_joint_rotation(&m, bad_k[i], 0.0, A), MSD_ERR_LINK_COUNT);
    }
    CHECK_STATUS(msd_joint_rotation(&m, 1, NAN, A), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_joint_rotation(&m, 2, INFINITY, A), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_joint_rotation(&m, 3, -INFINITY, A), MSD_ERR_NONFINITE);
    CHECK(untouched(A, sizeof(A)));

    fill(y, sizeof(y));
    CHECK_STATUS(msd_link_vector(&zero, 0, x, y), MSD_ERR_MODEL);
    CHECK_STATUS(msd_link_vector(NULL, 0, x, y), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, 0, NULL, y), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, 0, x, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_link_vector(&m, -1, x, y), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_link_vector(&m, 4, x, y), MSD_ERR_LINK_COUNT);
    CHECK(untouched(y, sizeof(y)));
    /* the model itself is never written */
    msd_model copy = m;
    CHECK_STATUS(msd_joint_rotation(&m, 3, 1.0, A), MSD_OK);
    CHECK_STATUS(msd_link_vector(&m, 3, x, y), MSD_OK);
    CHECK(memcmp(&copy, &m, sizeof(m)) == 0);
}

/* ---- loads, one component at a time, against the momentum balance ---- */

/* A force f at O_b and a couple g on body b change the momentum derivatives by exactly the
 * external force and moment: PAPER  dP0 += R_b f,  dH0 += p_b x R_b f + R_b g (base frame);
 * ORBIT  dP_I += R0 R_b f,  dL_I += R0 ((p_b - r_cm) x R_b f + R_b g) (inertial, about the
 * centre of mass). Each of the six components alone, on the outermost body and on a middle
 * one, with both rate methods. */
static void single_component_loads_enter_the_momentum_balance(void)
{
    for (int form = MSD_FORM_PAPER; form <= MSD_FORM_ORBIT; ++form) {
        for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
            msd_model m;
            msd_state s;
            random_system(500 + 2 * (uint64_t)form + (uint64_t)meth, 5,
                          meth == MSD_RATES_CHOLESKY ? TU_AXES_ALIGNED : TU_AXES_RANDOM, &m, &s);
            CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
            if (form == MSD_FORM_ORBIT) {
                CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
            }
            chain c;
            chain_of(&m, s.theta, &c);
            double R0[3][3], r_cm[3], v_cm[3];
            tu_quat_matrix(s.q_base, R0);
            CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r_cm, v_cm), MSD_OK);
            msd_state d0, d1;
            CHECK_STATUS(msd_derivatives(&m, &s, NULL, &work, &d0), MSD_OK);
            const int bodies[2] = {m.n, 2};
            for (int bi = 0; bi < 2; ++bi) {
                const int b = bodies[bi];
                for (int comp = 0; comp < 6; ++comp) {
                    msd_loads ld;
                    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
                    double f[3] = {0.0, 0.0, 0.0}, g[3] = {0.0, 0.0, 0.0};
                    const double o[3] = {0.0, 0.0, 0.0};
                    if (comp < 3) {
                        f[comp] = 3.0;
                        CHECK_STATUS(msd_loads_add_force(&ld, &m, b, o, f), MSD_OK);
                    } else {
                        g[comp - 3] = -2.0;
                        CHECK_STATUS(msd_loads_add_couple(&ld, &m, b, g), MSD_OK);
                    }
                    CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d1), MSD_OK);
                    double F[3], G[3], lever[3], mo[3], dP[3], dH[3];
                    mat_vec(c.R[b], f, F);
                    mat_vec(c.R[b], g, G);
                    for (int i = 0; i < 3; ++i) {
                        lever[i] = c.p[b][i] - (form == MSD_FORM_ORBIT ? r_cm[i] : 0.0);
                    }
                    cross(lever, F, mo);
                    for (int i = 0; i < 3; ++i) {
                        mo[i] += G[i];
                    }
                    if (form == MSD_FORM_ORBIT) {
                        mat_vec(R0, F, dP);
                        mat_vec(R0, mo, dH);
                    } else {
                        memcpy(dP, F, sizeof(dP));
                        memcpy(dH, mo, sizeof(dH));
                    }
                    const double scale = 3.0 * (norm(lever) + 1.0);
                    for (int i = 0; i < 3; ++i) {
                        CHECK_CLOSE(d1.P0[i] - d0.P0[i], dP[i], 1e-12, scale);
                        CHECK_CLOSE(d1.H0[i] - d0.H0[i], dH[i], 1e-12, scale);
                    }
                }
            }
        }
    }
}

/* ---- singular pivots of the articulated path ---- */

static void diag(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

static void expect_singular_everywhere(const msd_model *m, const msd_state *s)
{
    msd_rates v;
    msd_state d, st = *s;
    double T;
    fill(&v, sizeof(v));
    fill(&d, sizeof(d));
    CHECK_STATUS(msd_rates_get(m, s, &work, &v), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_rates_get(m, s, NULL, &v), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_derivatives(m, s, NULL, &work, &d), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_kinetic_energy(m, s, NULL, &T), MSD_ERR_SINGULAR);
    msd_step_options o = msd_step_options_default();
    CHECK_STATUS(msd_step(m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_SINGULAR);
    o.method = MSD_RK45;
    o.adaptive = 1;
    CHECK_STATUS(msd_step(m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_SINGULAR);
    CHECK(untouched(&v, sizeof(v)) && untouched(&d, sizeof(d)));
    CHECK(memcmp(&st, s, sizeof(st)) == 0);
    msd_state c = *s;
    CHECK_STATUS(msd_state_convert(m, &c, s->form == MSD_FORM_PAPER ? MSD_FORM_ORBIT
                                                                       : MSD_FORM_PAPER),
                 MSD_ERR_SINGULAR);
    CHECK(memcmp(&c, s, sizeof(c)) == 0);
}

/* A 1e-300 kg link between two coincident parallel joints: the joint pivot of the articulated
 * factorisation is ~1e-300 against the subtree's inertia scale (the joint-pivot test); a base
 * of 1e-300 kg under a normal link jointed 0.54 m from O_0: the 6 x 6 base block is singular
 * (the base solve's pivot test). Both paths, both forms. (With the joint AT O_0 the
 * articulated path does not see the singularity: tests/fuzz/repro_findings.c.) */
static void articulated_path_reports_singular_pivots(void)
{
    msd_body base;
    msd_link links[2];
    memset(&base, 0, sizeof(base));
    memset(links, 0, sizeof(links));
    base.mass = 100.0;
    base.com[0] = 0.1;
    diag(base.inertia, 10.0, 12.0, 14.0);
    links[0].body.mass = 1e-300;
    diag(links[0].body.inertia, 1e-300, 1e-300, 1e-300);
    links[0].b[0] = 0.5;
    links[0].q[0] = 1.0;
    links[0].axis[2] = 1.0;
    links[1].body.mass = 10.0;
    links[1].body.com[0] = 0.5;
    diag(links[1].body.inertia, 1.0, 1.0, 1.5);
    links[1].q[0] = 1.0;
    links[1].axis[2] = 1.0;

    msd_body light;
    memset(&light, 0, sizeof(light));
    light.mass = 1e-300;
    diag(light.inertia, 1e-300, 1e-300, 1e-300);

    for (int form = MSD_FORM_PAPER; form <= MSD_FORM_ORBIT; ++form) {
        for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
            for (int which = 0; which < 2; ++which) {
                msd_model m;
                if (which == 0) {
                    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
                } else {
                    msd_link l1 = links[1];
                    l1.b[0] = 0.5;
                    l1.b[1] = -0.2;
                    CHECK_STATUS(msd_model_build(&m, &light, &l1, 1), MSD_OK);
                }
                CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
                CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
                msd_state s, out;
                fill(&out, sizeof(out));
                const double r0[3] = {1.0, 2.0, 3.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
                CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &out), MSD_ERR_SINGULAR);
                CHECK(untouched(&out, sizeof(out)));
                memset(&s, 0, sizeof(s));
                s.form = (msd_form)form;
                s.q_base[0] = 1.0;
                s.theta[0] = 0.3;
                s.H0[2] = 1.0;
                s.Ha[0] = 0.5;
                expect_singular_everywhere(&m, &s);
            }
        }
    }
}

/* ---- overflows ---- */

/* A 1 g system with finite but enormous momenta: rates and the centre-of-mass velocity
 * overflow (MSD_ERR_NONFINITE, outputs untouched), on both paths; a position of 1e300 m
 * with a moderate momentum overflows only the angular momentum about the inertial origin. */
static void overflowing_rates_and_diagnostics_are_reported(void)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 1e-3;
    diag(base.inertia, 1e-4, 1e-4, 1e-4);
    link.body.mass = 1e-3;
    link.body.com[0] = 0.1;
    diag(link.body.inertia, 1e-5, 1e-5, 1e-5);
    link.b[0] = 0.1;
    link.q[0] = 1.0;
    link.axis[1] = 1.0;
    for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
        msd_state s;
        const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
        CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
        s.P0[0] = 1e306; /* v = P / M = 5e308 */
        msd_rates v;
        double rc[3], vc[3], T;
        fill(&v, sizeof(v));
        fill(rc, sizeof(rc));
        fill(vc, sizeof(vc));
        CHECK_STATUS(msd_rates_get(&m, &s, &work, &v), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_center_of_mass(&m, &s, &work, rc, vc), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &work, &T), MSD_ERR_NONFINITE);
        CHECK(untouched(&v, sizeof(v)) && untouched(rc, sizeof(rc)) && untouched(vc, sizeof(vc)));

        s.P0[0] = 1e10;
        s.r_inertial[1] = 1e300; /* r x p = 1e310 */
        double p[3], h[3];
        fill(p, sizeof(p));
        fill(h, sizeof(h));
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p, h), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p, NULL), MSD_ERR_NONFINITE);
        CHECK(untouched(p, sizeof(p)) && untouched(h, sizeof(h)));
    }
}

/* ---- the integrator ---- */

/* A force that switches on half-way through the step (a function of the stage time). */
static int late_push(const msd_model *model, const msd_state *state, const msd_rates *rates,
                     const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    (void)model;
    (void)rates;
    const double t_on = *(const double *)user;
    if (state->t >= t_on) {
        loads->force[0][0] += 2.0;
    }
    return 0;
}

/* A body at rest whose push starts at t = 0.5: the first attempt over [0, 1] straddles the
 * switch and is rejected; an attempt inside [0, 0.5) sees no force at all, so its error
 * estimate is exactly zero and the next attempt may grow by the largest factor. The step still
 * ends at t = 1 exactly with the impulse of the push (2 N over 0.5 s). */
static void adaptive_step_recovers_after_a_rejection(void)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 4.0;
    diag(base.inertia, 1.0, 2.0, 2.5);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
    msd_state s;
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    double t_on = 0.5;
    msd_loads ld;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    ld.callback = late_push;
    ld.user = &t_on;
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-8;
    o.max_substeps = MSD_MAX_SUBSTEPS_LIMIT;
    msd_step_info info;
    CHECK_STATUS(msd_step(&m, &s, &ld, 1.0, &o, &work, &info), MSD_OK);
    CHECK(s.t == 1.0);
    CHECK(info.rejected >= 1);
    CHECK(info.substeps >= 2);
    CHECK(info.evaluations == 1 + 6 * (info.substeps + info.rejected));
    CHECK(info.substeps + info.rejected <= o.max_substeps);
    CHECK(info.cap_hit == 0 && info.err_norm <= 1.0);
    /* the embedded error estimate is not made for a discontinuous force: 1e-4, not tol */
    CHECK_MSG(fabs(s.P0[0] - 1.0) < 1e-4, "P0 = %.17g (impulse 1)", s.P0[0]);
    CHECK(s.P0[1] == 0.0 && s.P0[2] == 0.0);
    printf("  late push: %d sub-steps, %d rejected, %d evaluations, P0 %.12f (impulse 1)\n",
           info.substeps, info.rejected, info.evaluations, s.P0[0]);
}

/* At rest (every derivative zero) from t = DBL_MAX: the stages are harmless but the end time
 * t + dt overflows; every method refuses the step and leaves the state untouched. */
static void step_whose_end_time_overflows_at_rest_is_refused(void)
{
    msd_model m;
    msd_state s;
    random_system(700, 3, TU_AXES_RANDOM, &m, &s);
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(&m, r0, q0, s.theta, NULL, DBL_MAX, &s), MSD_OK);
    msd_step_options o[3];
    o[0] = msd_step_options_default();
    o[1] = o[0];
    o[1].method = MSD_RK45;
    o[2] = o[1];
    o[2].adaptive = 1;
    for (int i = 0; i < 3; ++i) {
        msd_state st = s;
        msd_step_info info;
        fill(&info, sizeof(info));
        CHECK_STATUS(msd_step(&m, &st, NULL, 1e300, &o[i], &work, &info), MSD_ERR_NONFINITE);
        CHECK(memcmp(&st, &s, sizeof(st)) == 0);
        CHECK(untouched(&info, sizeof(info)));
        /* a step that does not reach the overflow is fine: t + dt rounds to t */
        CHECK_STATUS(msd_step(&m, &st, NULL, 1.0, &o[i], &work, &info), MSD_OK);
        CHECK(st.t == DBL_MAX);
    }
}

/* Each option out of range on its own, for every method (the options are checked whatever
 * the method), and the zero tolerance accepted where it is not used. */
static void each_step_option_out_of_range_is_refused(void)
{
    msd_model m;
    msd_state s;
    random_system(800, 2, TU_AXES_COORDINATE, &m, &s);
    for (int meth = 0; meth < 3; ++meth) {
        msd_step_options base = msd_step_options_default();
        if (meth > 0) {
            base.method = MSD_RK45;
            base.adaptive = meth == 2;
        }
        const double bad_tol[6] = {1.0, 2.0, -DBL_TRUE_MIN, NAN, INFINITY, -INFINITY};
        for (int i = 0; i < 6; ++i) {
            msd_step_options o = base;
            o.tol = bad_tol[i];
            msd_state st = s;
            CHECK_STATUS(msd_step(&m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_OPTION);
            CHECK(memcmp(&st, &s, sizeof(st)) == 0);
        }
        const int bad_cap[3] = {-1, MSD_MAX_SUBSTEPS_LIMIT + 1, -1000000};
        for (int i = 0; i < 3; ++i) {
            msd_step_options o = base;
            o.max_substeps = bad_cap[i];
            msd_state st = s;
            CHECK_STATUS(msd_step(&m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_OPTION);
            CHECK(memcmp(&st, &s, sizeof(st)) == 0);
        }
        msd_step_options o = base;
        o.tol = 0.0;
        o.max_substeps = MSD_MAX_SUBSTEPS_LIMIT;
        msd_state st = s;
        CHECK_STATUS(msd_step(&m, &st, NULL, 0.01, &o, &work, NULL),
                     meth == 2 ? MSD_ERR_OPTION : MSD_OK);
    }
}

/* ---- model validation ---- */

/* Axisymmetric bodies (two equal principal moments: cylinders, discs, a slender rod) and
 * laminae in any orientation are valid: the closed-form eigenvalues meet the edge of acos's
 * domain there. (A rod more slender than about 1e-8 is wrongly refused in most orientations:
 * tests/fuzz/repro_findings.c.) */
static void axisymmetric_inertias_in_any_orientation_are_accepted(void)
{
    const double principal[4][3] = {
        {1.0, 1.0, 1.5}, {1.5, 1.0, 1.0}, {1.0, 1.0, 2.0}, {0.3, 0.3, 3e-7}};
    tu_rng r = {900};
    int accepted = 0, tried = 0;
    for (int p = 0; p < 4; ++p) {
        for (int t = 0; t < 50; ++t) {
            double q[4], R[3][3];
            tu_random_quat(&r, q);
            tu_quat_matrix(q, R);
            msd_body b;
            memset(&b, 0, sizeof(b));
            b.mass = 2.0;
            for (int i = 0; i < 3; ++i) {
                for (int j = i; j < 3; ++j) {
                    double acc = 0.0;
                    for (int k = 0; k < 3; ++k) {
                        acc += R[i][k] * principal[p][k] * R[j][k];
                    }
                    b.inertia[i][j] = b.inertia[j][i] = acc;
                }
            }
            msd_model m;
            ++tried;
            accepted += msd_model_build(&m, &b, NULL, 0) == MSD_OK;
        }
    }
    CHECK_MSG(accepted == tried, "%d of %d rotated axisymmetric inertias accepted", accepted,
              tried);
}

static void setters_refuse_a_model_that_was_not_built(void)
{
    msd_model m;
    fill(&m, sizeof(m));
    CHECK_STATUS(msd_model_set_form(&m, MSD_FORM_ORBIT), MSD_ERR_MODEL);
    CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_ERR_MODEL);
    CHECK_STATUS(msd_model_set_form(NULL, MSD_FORM_ORBIT), MSD_ERR_NULL);
    CHECK(untouched(&m, sizeof(m)));
}

/* ---- reaction wheels ---- */

/* msd_model_add_wheel refuses each bad argument with its status and leaves the model; a wheel
 * rate that is not finite is refused by msd_state_set; a good one comes back from the
 * momenta: h_i = J_i (a_i . w_0 + Omega_i). */
static void wheels_refuse_bad_arguments_and_return_their_rates(void)
{
    msd_model m, zero, before;
    msd_state s;
    random_system(1200, 3, TU_AXES_RANDOM, &m, &s);
    memset(&zero, 0, sizeof(zero));
    const double ax[3] = {0.0, 2.0, 0.0}, nan_ax[3] = {NAN, 0.0, 1.0}, tiny[3] = {1e-12, 0.0, 0.0};
    CHECK_STATUS(msd_model_add_wheel(&zero, ax, 0.1, 0.0), MSD_ERR_MODEL);
    before = m;
    CHECK_STATUS(msd_model_add_wheel(&m, NULL, 0.1, 0.0), MSD_ERR_NULL);
    CHECK_STATUS(msd_model_add_wheel(&m, nan_ax, 0.1, 0.0), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, INFINITY, 0.0), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.1, NAN), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_model_add_wheel(&m, tiny, 0.1, 0.0), MSD_ERR_AXIS);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.0, 0.0), MSD_ERR_INERTIA);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, -1.0, 0.0), MSD_ERR_INERTIA);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.1, -1e-9), MSD_ERR_OPTION);
    CHECK(memcmp(&m, &before, sizeof(m)) == 0);
    for (int i = 0; i < MSD_MAX_WHEELS; ++i) {
        const double a[3] = {i % 3 == 0 ? 1.0 : 0.0, i % 3 == 1 ? 3.0 : 0.0,
                             i % 3 == 2 ? 1e-3 : 0.5};
        CHECK_STATUS(msd_model_add_wheel(&m, a, 0.05 * (i + 1), 0.01), MSD_OK);
    }
    before = m;
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.1, 0.0), MSD_ERR_CAPACITY);
    CHECK(memcmp(&m, &before, sizeof(m)) == 0);

    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[0] = 0.02;
    v.w_base[2] = -0.01;
    v.thetadot[1] = 0.1;
    for (int i = 0; i < MSD_MAX_WHEELS; ++i) {
        v.wheel_rate[i] = 10.0 * (i + 1);
    }
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    msd_state out;
    fill(&out, sizeof(out));
    msd_rates bad = v;
    bad.wheel_rate[MSD_MAX_WHEELS - 1] = NAN;
    CHECK_STATUS(msd_state_set(&m, r0, q0, s.theta, &bad, 0.0, &out), MSD_ERR_NONFINITE);
    CHECK(untouched(&out, sizeof(out)));
    CHECK_STATUS(msd_state_set(&m, r0, q0, s.theta, &v, 0.0, &out), MSD_OK);
    msd_rates back;
    CHECK_STATUS(msd_rates_get(&m, &out, &work, &back), MSD_OK);
    for (int i = 0; i < MSD_MAX_WHEELS; ++i) {
        const double *a = m.wheel_axis[i];
        const double aw = a[0] * v.w_base[0] + a[1] * v.w_base[1] + a[2] * v.w_base[2];
        const double h = m.wheel_inertia[i] * (aw + v.wheel_rate[i]);
        CHECK_CLOSE(out.hw[i], h, 1e-14, 1.0);
        CHECK_CLOSE(back.wheel_rate[i], v.wheel_rate[i], 1e-12, 1.0);
    }
}

/* ---- the form functions ---- */

static void base_position_and_conversion_check_their_arguments(void)
{
    msd_model m, zero;
    msd_state s;
    random_system(1000, 4, TU_AXES_MIXED, &m, &s);
    memset(&zero, 0, sizeof(zero));
    double r0[3];
    fill(r0, sizeof(r0));
    CHECK_STATUS(msd_base_position(&zero, &s, NULL, r0), MSD_ERR_MODEL);
    CHECK_STATUS(msd_base_position(&m, NULL, NULL, r0), MSD_ERR_NULL);
    CHECK_STATUS(msd_base_position(&m, &s, NULL, NULL), MSD_ERR_NULL);
    msd_state bad = s;
    bad.theta[1] = NAN;
    CHECK_STATUS(msd_base_position(&m, &bad, NULL, r0), MSD_ERR_NONFINITE);
    bad = s;
    bad.form = 7;
    CHECK_STATUS(msd_base_position(&m, &bad, NULL, r0), MSD_ERR_OPTION);
    CHECK(untouched(r0, sizeof(r0)));

    /* PAPER: the state's own position; ORBIT: the same point, with or without a workspace */
    double rp[3], ro[3], ro2[3];
    CHECK_STATUS(msd_base_position(&m, &s, NULL, rp), MSD_OK);
    CHECK(memcmp(rp, s.r_inertial, sizeof(rp)) == 0);
    msd_state o = s;
    CHECK_STATUS(msd_state_convert(&m, &o, MSD_FORM_ORBIT), MSD_OK);
    CHECK_STATUS(msd_base_position(&m, &o, NULL, ro), MSD_OK);
    CHECK_STATUS(msd_base_position(&m, &o, &work, ro2), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK(ro[i] == ro2[i]);
        CHECK_CLOSE(ro[i], s.r_inertial[i], 1e-13, 10.0);
    }

    /* conversion: to the same form changes nothing; errors leave the state */
    msd_state same = o;
    CHECK_STATUS(msd_state_convert(&m, &same, MSD_FORM_ORBIT), MSD_OK);
    CHECK(memcmp(&same, &o, sizeof(same)) == 0);
    msd_state c = s;
    CHECK_STATUS(msd_state_convert(&zero, &c, MSD_FORM_ORBIT), MSD_ERR_MODEL);
    CHECK_STATUS(msd_state_convert(&m, NULL, MSD_FORM_ORBIT), MSD_ERR_NULL);
    CHECK_STATUS(msd_state_convert(&m, &c, (msd_form)2), MSD_ERR_OPTION);
    CHECK_STATUS(msd_state_convert(&m, &c, (msd_form)-1), MSD_ERR_OPTION);
    c.q_base[0] *= 1.01;
    const msd_state before = c;
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_ORBIT), MSD_ERR_QUATERNION);
    CHECK(memcmp(&c, &before, sizeof(c)) == 0);
    /* and back: the round trip is the identity to round-off */
    msd_state back = o;
    CHECK_STATUS(msd_state_convert(&m, &back, MSD_FORM_PAPER), MSD_OK);
    CHECK(back.form == MSD_FORM_PAPER);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(back.P0[i], s.P0[i], 1e-12, 1.0);
        CHECK_CLOSE(back.H0[i], s.H0[i], 1e-12, 1.0);
        CHECK_CLOSE(back.r_inertial[i], s.r_inertial[i], 1e-13, 10.0);
    }
    for (int k = 0; k < m.n; ++k) {
        CHECK_CLOSE(back.Ha[k], s.Ha[k], 1e-12, 1.0);
        CHECK(back.theta[k] == s.theta[k]);
    }
}

static void axial_inertias_check_their_arguments(void)
{
    msd_model m;
    msd_state s;
    random_system(1100, 5, TU_AXES_RANDOM, &m, &s);
    double Ja[MSD_MAX_LINKS], Ja2[MSD_MAX_LINKS];
    fill(Ja, sizeof(Ja));
    msd_state bad = s;
    bad.Ha[4] = INFINITY;
    CHECK_STATUS(msd_axial_inertias(&m, &bad, &work, Ja), MSD_ERR_NONFINITE);
    bad = s;
    bad.q_base[0] += 0.5;
    CHECK_STATUS(msd_axial_inertias(&m, &bad, &work, Ja), MSD_ERR_QUATERNION);
    CHECK_STATUS(msd_axial_inertias(&m, &s, &work, NULL), MSD_ERR_NULL);
    CHECK(untouched(Ja, sizeof(Ja)));
    CHECK_STATUS(msd_axial_inertias(&m, &s, &work, Ja), MSD_OK);
    CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, Ja2), MSD_OK);
    CHECK(memcmp(Ja, Ja2, sizeof(double) * (size_t)m.n) == 0);
    CHECK(untouched(&Ja[m.n], sizeof(double) * (size_t)(MSD_MAX_LINKS - m.n)));
    for (int k = 0; k < m.n; ++k) {
        CHECK(Ja[k] > 0.0);
    }
}

int main(void)
{
    RUN(joint_rotation_is_the_fixed_rotation_times_the_axis_turn);
    RUN(joint_rotations_chain_to_the_libraries_centre_of_mass);
    RUN(link_vector_turns_internal_vectors_into_link_frames);
    RUN(joint_rotation_and_link_vector_refuse_bad_arguments);
    RUN(single_component_loads_enter_the_momentum_balance);
    RUN(articulated_path_reports_singular_pivots);
    RUN(overflowing_rates_and_diagnostics_are_reported);
    RUN(adaptive_step_recovers_after_a_rejection);
    RUN(step_whose_end_time_overflows_at_rest_is_refused);
    RUN(each_step_option_out_of_range_is_refused);
    RUN(axisymmetric_inertias_in_any_orientation_are_accepted);
    RUN(setters_refuse_a_model_that_was_not_built);
    RUN(wheels_refuse_bad_arguments_and_return_their_rates);
    RUN(base_position_and_conversion_check_their_arguments);
    RUN(axial_inertias_check_their_arguments);
    return TU_RESULT();
}
