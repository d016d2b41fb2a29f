/* test_wheels.c - reaction wheels on the base: spinning a wheel up turns the base by what the
 * angular momentum dictates; a three-wheel eigen-axis slew matches the closed-form
 * rigid-body-plus-wheels solution; friction moves momentum from wheel to base but never
 * changes the total; both momentum forms agree; bad wheel parameters are rejected (each with
 * its status) and the wheel rates come back from the momenta. */
#include "test_chains.h"

static msd_work work;

static void base_body(msd_body *b, double jx, double jy, double jz)
{
    memset(b, 0, sizeof(*b));
    b->mass = 500.0;
    b->inertia[0][0] = jx;
    b->inertia[1][1] = jy;
    b->inertia[2][2] = jz;
}

/* Base at rest, one wheel along z, motor torque u for T seconds: h = u T, the base turns at
 * w = -h / J_z (J_z without the wheel's axial inertia) by phi = -u T^2 / (2 J_z); the wheel
 * spins at Omega = h / J_w - w. */
static void spinning_a_wheel_up_turns_the_base(void)
{
    msd_body b;
    base_body(&b, 300.0, 350.0, 400.0);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    const double axis[3] = {0.0, 0.0, 2.0}, Jw = 0.05, u = 0.2, T = 20.0;
    CHECK_STATUS(msd_model_add_wheel(&m, axis, Jw, 0.0), MSD_OK);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    msd_state s;
    msd_work w;
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.u_wheel[0] = u;
    for (int i = 0; i < 2000; ++i) {
        CHECK_STATUS(msd_step(&m, &s, &ld, T / 2000, NULL, &w, NULL), MSD_OK);
    }
    msd_rates r;
    CHECK_STATUS(msd_rates_get(&m, &s, &w, &r), MSD_OK);
    const double h = u * T, wz = -h / 400.0, phi = -u * T * T / (2.0 * 400.0);
    CHECK_CLOSE(s.hw[0], h, 1e-13, 1.0);
    CHECK_CLOSE(r.w_base[2], wz, 1e-12, 1e-3);
    CHECK_CLOSE(r.wheel_rate[0], h / Jw - wz, 1e-12, 1.0);
    CHECK_CLOSE(s.q_base[0], cos(phi / 2), 1e-12, 1.0);
    CHECK_CLOSE(s.q_base[3], sin(phi / 2), 1e-12, 1.0);
    double p[3], hi[3];
    CHECK_STATUS(msd_momentum_inertial(&m, &s, p, hi), MSD_OK);
    CHECK(fabs(hi[0]) < 1e-13 && fabs(hi[1]) < 1e-13 && fabs(hi[2]) < 1e-13);
    printf("  spin-up: base turned %.6f rad (closed form %.6f)\n", 2 * atan2(s.q_base[3], s.q_base[0]), phi);
}

/* Wheels along x, y, z; the wheel torques u = -J_b e thetaddot(t) keep the total momentum zero,
 * so the base turns about the fixed axis e by theta(t). Rest-to-rest: thetaddot is a half sine
 * acc sin(pi t / t1) on [0, t1], zero to t2, and the mirrored half sine to t2 + t1 (smooth, so
 * RK4 keeps its order): theta = 2 acc t1 t2 / pi. */
typedef struct slew {
    double J[3], e[3], acc, t1, t2;
} slew;

static double slew_acc(const slew *sl, double t)
{
    const double pi = 3.14159265358979323846;
    if (t < sl->t1) {
        return sl->acc * sin(pi * t / sl->t1);
    }
    if (t < sl->t2) {
        return 0.0;
    }
    return t < sl->t2 + sl->t1 ? -sl->acc * sin(pi * (t - sl->t2) / sl->t1) : 0.0;
}

static int slew_wheels(const msd_model *m, const msd_state *s, const msd_rates *v,
                       const double *Ja, msd_loads *ld, void *user)
{
    (void)Ja;
    (void)m;
    (void)v;
    const slew *sl = user;
    const double a = slew_acc(sl, s->t);
    for (int i = 0; i < 3; ++i) {
        ld->u_wheel[i] = -sl->J[i] * sl->e[i] * a;
    }
    return 0;
}

static void three_wheel_slew_matches_closed_form(void)
{
    slew sl = {{300.0, 350.0, 400.0}, {0.48, -0.6, 0.64}, 0.002, 10.0, 30.0};
    msd_body b;
    base_body(&b, sl.J[0], sl.J[1], sl.J[2]);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        const double ax[3] = {i == 0, i == 1, i == 2};
        CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.04, 0.0), MSD_OK);
    }
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    msd_state s;
    msd_work w;
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.callback = slew_wheels;
    ld.user = &sl;
    for (int i = 0; i < 5000; ++i) {
        CHECK_STATUS(msd_step(&m, &s, &ld, 0.01, NULL, &w, NULL), MSD_OK);
    }
    const double theta = 2.0 * sl.acc * sl.t1 * sl.t2 / 3.14159265358979323846;
    const double q[4] = {cos(theta / 2), sin(theta / 2) * sl.e[0], sin(theta / 2) * sl.e[1],
                         sin(theta / 2) * sl.e[2]};
    double err = 0.0;
    for (int i = 0; i < 4; ++i) {
        err = fmax(err, fabs(s.q_base[i] - q[i]));
    }
    msd_rates r;
    CHECK_STATUS(msd_rates_get(&m, &s, &w, &r), MSD_OK);
    printf("  eigen-axis slew of %.4f rad: attitude error %.2e, final rate %.2e rad/s\n", theta,
           err, fabs(r.w_base[0]) + fabs(r.w_base[1]) + fabs(r.w_base[2]));
    CHECK_MSG(err < 1e-10, "attitude error %.3g", err);
    CHECK(fabs(r.w_base[0]) + fabs(r.w_base[1]) + fabs(r.w_base[2]) < 1e-10);
}

/* A spinning wheel with friction slows down; the base takes its momentum; the total stays. */
static void wheel_friction_conserves_total_momentum(void)
{
    tu_rng rng = {12};
    msd_body b;
    msd_link links[3];
    tu_random_model(&rng, 3, TU_AXES_RANDOM, &b, links);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, links, 3), MSD_OK);
    const double ax[3] = {1.0, 1.0, 0.0};
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.1, 0.02), MSD_OK);
    for (int form = 0; form < 2; ++form) {
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        const double r0[3] = {1, 2, 3}, q0[4] = {1, 0, 0, 0}, th[3] = {0.2, 0.4, -0.3};
        msd_rates v;
        tu_random_rates(&rng, 3, 0.05, &v);
        v.wheel_rate[0] = 300.0;
        msd_state s;
        msd_work w;
        CHECK_STATUS(msd_state_set(&m, r0, q0, th, &v, 0.0, &s), MSD_OK);
        double p0[3], h0[3], T0;
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p0, h0), MSD_OK);
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T0), MSD_OK);
        CHECK_CLOSE(T0, 0.5 * 0.1 * 300.0 * 300.0, 0.01, 1.0); /* dominated by the wheel */
        for (int i = 0; i < 3000; ++i) {
            CHECK_STATUS(msd_step(&m, &s, NULL, 0.01, NULL, &w, NULL), MSD_OK);
        }
        double p1[3], h1[3], T1;
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p1, h1), MSD_OK);
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T1), MSD_OK);
        msd_rates r;
        CHECK_STATUS(msd_rates_get(&m, &s, &w, &r), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(h1[i], h0[i], 1e-10, 1.0);
            CHECK_CLOSE(p1[i], p0[i], 1e-10, 1.0);
        }
        CHECK(r.wheel_rate[0] < 0.9 * 300.0); /* friction slowed it */
        CHECK(T1 < T0);
    }
}

/* The wheel's energy and momentum as set from rates, and both forms' rates agree. */
static void wheel_states_are_consistent_in_both_forms(void)
{
    tu_rng rng = {13};
    msd_body b;
    msd_link links[4];
    tu_random_model(&rng, 4, TU_AXES_MIXED, &b, links);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, links, 4), MSD_OK);
    const double a1[3] = {0.0, 1.0, 0.0}, a2[3] = {0.3, -0.2, 0.9};
    CHECK_STATUS(msd_model_add_wheel(&m, a1, 0.05, 0.0), MSD_OK);
    CHECK_STATUS(msd_model_add_wheel(&m, a2, 0.08, 0.0), MSD_OK);
    const double r0[3] = {7e6, 0, 0}, q0[4] = {0.5, 0.5, 0.5, 0.5}, th[4] = {0.1, 0.2, 0.3, 0.4};
    msd_rates v;
    tu_random_rates(&rng, 4, 0.1, &v);
    v.wheel_rate[0] = 100.0;
    v.wheel_rate[1] = -250.0;
    msd_rates got[2];
    double T[2];
    for (int form = 0; form < 2; ++form) {
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        msd_state s;
        msd_work w;
        CHECK_STATUS(msd_state_set(&m, r0, q0, th, &v, 0.0, &s), MSD_OK);
        CHECK_STATUS(msd_rates_get(&m, &s, &w, &got[form]), MSD_OK);
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &T[form]), MSD_OK);
        CHECK_CLOSE(got[form].wheel_rate[0], 100.0, 1e-12, 1.0);
        CHECK_CLOSE(got[form].wheel_rate[1], -250.0, 1e-12, 1.0);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(got[form].w_base[i], v.w_base[i], 1e-11, 1.0);
        }
    }
    CHECK_CLOSE(T[0], T[1], 1e-12, 1.0);
    /* converting keeps the wheel momenta bit for bit, even where the base turns so fast that
     * J |a . w_0| dwarfs them (fuzz finding: they came back 0) */
    msd_rates fast = v;
    fast.w_base[1] = 3e24;
    fast.wheel_rate[0] = -3e24; /* h_1 = J (a_1 . w_0 + Omega_1) = 0 */
    for (int form = 0; form < 2; ++form) {
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q0, th, &v, 0.0, &s), MSD_OK);
        const msd_state before = s;
        CHECK_STATUS(msd_state_convert(&m, &s, (msd_form)(1 - form)), MSD_OK);
        CHECK(s.hw[0] == before.hw[0] && s.hw[1] == before.hw[1]);
        CHECK_STATUS(msd_state_convert(&m, &s, (msd_form)form), MSD_OK);
        CHECK(s.hw[0] == before.hw[0] && s.hw[1] == before.hw[1]);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(s.H0[i], before.H0[i], 1e-12, 1.0);
        }
    }
    /* a PAPER state whose wheel 1 holds 1 N m s more than the rates say (a1 is the base y axis) */
    CHECK_STATUS(msd_model_set_form(&m, MSD_FORM_PAPER), MSD_OK);
    msd_state sf;
    CHECK_STATUS(msd_state_set(&m, r0, q0, th, &fast, 0.0, &sf), MSD_OK);
    sf.hw[0] += 1.0;
    sf.H0[1] += 1.0;
    const double h0 = sf.hw[0];
    CHECK_STATUS(msd_state_convert(&m, &sf, MSD_FORM_ORBIT), MSD_OK);
    CHECK_MSG(sf.hw[0] == h0, "h_1 %.17g, was %.17g", sf.hw[0], h0);
    CHECK_STATUS(msd_state_convert(&m, &sf, MSD_FORM_PAPER), MSD_OK);
    CHECK_MSG(sf.hw[0] == h0, "h_1 %.17g, was %.17g", sf.hw[0], h0);
}

static void bad_wheels_are_rejected_and_the_model_untouched(void)
{
    msd_body b;
    base_body(&b, 1, 1, 1);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    const msd_model before = m;
    const double zero[3] = {0, 0, 0}, nanax[3] = {NAN, 0, 1}, ax[3] = {0, 0, 1};
    CHECK_STATUS(msd_model_add_wheel(&m, NULL, 1.0, 0.0), MSD_ERR_NULL);
    CHECK_STATUS(msd_model_add_wheel(&m, zero, 1.0, 0.0), MSD_ERR_AXIS);
    CHECK_STATUS(msd_model_add_wheel(&m, nanax, 1.0, 0.0), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 0.0, 0.0), MSD_ERR_INERTIA);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, -1.0, 0.0), MSD_ERR_INERTIA);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 1.0, -0.1), MSD_ERR_OPTION);
    CHECK_STATUS(msd_model_add_wheel(&m, ax, INFINITY, 0.0), MSD_ERR_NONFINITE);
    CHECK(memcmp(&before, &m, sizeof(m)) == 0);
    for (int i = 0; i < MSD_MAX_WHEELS; ++i) {
        CHECK_STATUS(msd_model_add_wheel(&m, ax, 1.0, 0.0), MSD_OK);
    }
    const msd_model full = m;
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 1.0, 0.0), MSD_ERR_CAPACITY);
    CHECK(memcmp(&full, &m, sizeof(m)) == 0);
}

/* Wheels added with msd_model_add_wheel survive a mass change (msd_change_body) and a rebuild
 * from the model's own fields (msd_model_rebuild): axes, inertias and frictions bit for bit,
 * the wheels' momenta kept, and the dynamics those of a model built fresh with the same bodies
 * and wheels, bit for bit. msd_model_build itself starts afresh (no wheels), as documented. */
static void wheels_survive_a_mass_change_and_a_rebuild(void)
{
    static msd_model m, m1, fresh, m2;
    for (int form = 0; form < 2; ++form) {
        tu_rng rng = {919};
        msd_body b;
        msd_link links[4];
        tu_random_model(&rng, 4, TU_AXES_RANDOM, &b, links);
        const double ax[2][3] = {{1.0, 2.0, -2.0}, {0.0, 0.3, 0.4}}, Jw[2] = {0.05, 0.08};
        const double cw[2] = {0.002, 0.0};
        CHECK_STATUS(msd_model_build(&m, &b, links, 4), MSD_OK);
        for (int i = 0; i < 2; ++i) {
            CHECK_STATUS(msd_model_add_wheel(&m, ax[i], Jw[i], cw[i]), MSD_OK);
        }
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        /* not what AUTO chooses for n = 4 */
        CHECK_STATUS(msd_model_set_rates_method(&m, MSD_RATES_ARTICULATED), MSD_OK);
        const double r0[3] = {1, 2, 3}, q0[4] = {1, 0, 0, 0};
        msd_rates v;
        tu_random_rates(&rng, 4, 0.1, &v);
        v.wheel_rate[0] = 120.0;
        v.wheel_rate[1] = -80.0;
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, &v, 0.0, &s), MSD_OK);
        msd_loads ld;
        msd_loads_zero(&ld);
        ld.u_wheel[0] = 0.1;
        ld.u_wheel[1] = -0.05;
        msd_work w;
        for (int i = 0; i < 20; ++i) {
            CHECK_STATUS(msd_step(&m, &s, &ld, 0.05, NULL, &w, NULL), MSD_OK);
        }
        /* fuel used from the base: a commanded change and an impulse-free one */
        msd_body fuel = m.base;
        fuel.mass *= 0.9;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                fuel.inertia[i][j] *= 0.95;
            }
        }
        for (int mode = MSD_CHANGE_KEEP_RATES; mode <= MSD_CHANGE_KEEP_MOMENTA; ++mode) {
            m1 = m;
            msd_state s1 = s;
            CHECK_STATUS(msd_change_body(&m1, &s1, 0, &fuel, (msd_change_mode)mode), MSD_OK);
            CHECK(m1.n_wheels == 2 && (int)m1.form == form && m1.rates_method == MSD_RATES_ARTICULATED);
            CHECK(memcmp(m1.wheel_axis, m.wheel_axis, sizeof(m.wheel_axis)) == 0);
            CHECK(memcmp(m1.wheel_inertia, m.wheel_inertia, sizeof(m.wheel_inertia)) == 0);
            CHECK(memcmp(m1.wheel_friction, m.wheel_friction, sizeof(m.wheel_friction)) == 0);
            msd_rates before, after;
            CHECK_STATUS(msd_rates_get(&m, &s, &w, &before), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m1, &s1, &w, &after), MSD_OK);
            for (int i = 0; i < 2; ++i) {
                if (mode == MSD_CHANGE_KEEP_MOMENTA) {
                    CHECK(s1.hw[i] == s.hw[i]);
                } else { /* the rates are kept, so the wheels' momenta J (a . w0 + Omega) */
                    CHECK_CLOSE(s1.hw[i], s.hw[i], 1e-14, 1.0);
                    CHECK_CLOSE(after.wheel_rate[i], before.wheel_rate[i], 1e-13, 1.0);
                }
            }
            /* a model built fresh: the changed bodies, the same wheels, form and method */
            CHECK_STATUS(msd_model_build(&fresh, &fuel, links, 4), MSD_OK);
            for (int i = 0; i < 2; ++i) {
                CHECK_STATUS(msd_model_add_wheel(&fresh, ax[i], Jw[i], cw[i]), MSD_OK);
            }
            CHECK_STATUS(msd_model_set_form(&fresh, (msd_form)form), MSD_OK);
            CHECK_STATUS(msd_model_set_rates_method(&fresh, MSD_RATES_ARTICULATED), MSD_OK);
            msd_state d1, d2, a1 = s1, a2 = s1;
            CHECK_STATUS(msd_derivatives(&m1, &s1, &ld, &w, &d1), MSD_OK);
            CHECK_STATUS(msd_derivatives(&fresh, &s1, &ld, &w, &d2), MSD_OK);
            CHECK(memcmp(&d1, &d2, sizeof(d1)) == 0);
            for (int i = 0; i < 20; ++i) {
                CHECK_STATUS(msd_step(&m1, &a1, &ld, 0.05, NULL, &w, NULL), MSD_OK);
                CHECK_STATUS(msd_step(&fresh, &a2, &ld, 0.05, NULL, &w, NULL), MSD_OK);
            }
            CHECK(memcmp(&a1, &a2, sizeof(a1)) == 0);
            CHECK(a1.hw[0] != s1.hw[0]); /* the wheel torque acted */
        }
        /* a user's rebuild from the model's own fields keeps the wheels (msd_model_build: not) */
        m2 = m;
        CHECK_STATUS(msd_model_rebuild(&m2, &m2.base, m2.link, m2.n), MSD_OK);
        CHECK(m2.n_wheels == 2 && (int)m2.form == form && m2.rates_method == MSD_RATES_ARTICULATED);
        CHECK(memcmp(m2.wheel_axis, m.wheel_axis, sizeof(m.wheel_axis)) == 0);
        msd_state d1, d2;
        CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w, &d1), MSD_OK);
        CHECK_STATUS(msd_derivatives(&m2, &s, &ld, &w, &d2), MSD_OK);
        CHECK(memcmp(&d1, &d2, sizeof(d1)) == 0);
        m2 = m;
        CHECK_STATUS(msd_model_build(&m2, &m2.base, m2.link, m2.n), MSD_OK);
        CHECK(m2.n_wheels == 0 && m2.form == MSD_FORM_PAPER);
        /* a rebuild with a bad body, or of a model never built: an error, the model untouched */
        m2 = m;
        msd_body bad = m.base;
        bad.mass = -1.0;
        CHECK_STATUS(msd_model_rebuild(&m2, &bad, m2.link, m2.n), MSD_ERR_MASS);
        CHECK_STATUS(msd_model_rebuild(&m2, &m2.base, m2.link, MSD_MAX_LINKS + 1),
                     MSD_ERR_LINK_COUNT);
        CHECK_STATUS(msd_model_rebuild(&m2, NULL, m2.link, m2.n), MSD_ERR_NULL);
        CHECK(memcmp(&m2, &m, sizeof(m)) == 0);
        memset(&m2, 0, sizeof(m2));
        CHECK_STATUS(msd_model_rebuild(&m2, &b, links, 4), MSD_ERR_MODEL);
        CHECK_STATUS(msd_model_rebuild(NULL, &b, links, 4), MSD_ERR_NULL);
    }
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

int main(void)
{
    RUN(spinning_a_wheel_up_turns_the_base);
    RUN(three_wheel_slew_matches_closed_form);
    RUN(wheel_friction_conserves_total_momentum);
    RUN(wheel_states_are_consistent_in_both_forms);
    RUN(bad_wheels_are_rejected_and_the_model_untouched);
    RUN(wheels_survive_a_mass_change_and_a_rebuild);
    RUN(wheels_refuse_bad_arguments_and_return_their_rates);
    return TU_RESULT();
}
