/* test_orbit_form.c - the momentum-exact, orbit-separated form (MSD_FORM_ORBIT) against the
 * paper's: the same physics on random models (rates, trajectories, diagnostics); total momenta
 * constant to the bit under any step with no external loads; Galilean invariance at orbital
 * speed (a 13-link arm at rest and with 7.5 km/s added to the base); conversions. */
#include "test_util.h"

static void set_both(tu_rng *r, int n, int axes, double rate, msd_model *m, msd_state *paper,
                     msd_state *orbit)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(r, n, axes, &base, links);
    CHECK_STATUS(msd_model_build(m, &base, links, n), MSD_OK);
    double pos[3], q[4], th[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        th[k] = tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, n, rate, &v);
    CHECK_STATUS(msd_state_set(m, pos, q, th, &v, 0.0, paper), MSD_OK);
    CHECK_STATUS(msd_model_set_form(m, MSD_FORM_ORBIT), MSD_OK);
    CHECK_STATUS(msd_state_set(m, pos, q, th, &v, 0.0, orbit), MSD_OK);
    CHECK(paper->form == MSD_FORM_PAPER && orbit->form == MSD_FORM_ORBIT);
}

static double rates_diff(const msd_rates *a, const msd_rates *b, int n)
{
    double d = 0.0, s = 1e-300;
    for (int i = 0; i < 3; ++i) {
        d = fmax(d, fmax(fabs(a->v_base[i] - b->v_base[i]), fabs(a->w_base[i] - b->w_base[i])));
        s = fmax(s, fmax(fabs(a->v_base[i]), fabs(a->w_base[i])));
    }
    for (int k = 0; k < n; ++k) {
        d = fmax(d, fabs(a->thetadot[k] - b->thetadot[k]));
        s = fmax(s, fabs(a->thetadot[k]));
    }
    return d / s;
}

/* Random models with joint torques, forces at points and couples: the two forms give the same
 * rates, energy, momenta, and the same trajectory (1 s of RK4 at 1 ms). */
static void both_forms_describe_the_same_motion(void)
{
    tu_rng r = {8080};
    double worst_rates = 0.0, worst_traj = 0.0;
    for (int n = 0; n <= MSD_MAX_LINKS; n += (n < 3 ? 1 : 3)) {
        for (int axes = 0; axes < 4; axes += 3) {
            msd_model m;
            msd_state a, b;
            set_both(&r, n, axes, 0.5, &m, &a, &b);
            msd_work w;
            msd_rates ra, rb;
            CHECK_STATUS(msd_rates_get(&m, &a, &w, &ra), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &b, &w, &rb), MSD_OK);
            worst_rates = fmax(worst_rates, rates_diff(&ra, &rb, n));
            double Ta, Tb, pa[3], ha[3], pb[3], hb[3];
            CHECK_STATUS(msd_kinetic_energy(&m, &a, &w, &Ta), MSD_OK);
            CHECK_STATUS(msd_kinetic_energy(&m, &b, &w, &Tb), MSD_OK);
            CHECK_STATUS(msd_momentum_inertial(&m, &a, pa, ha), MSD_OK);
            CHECK_STATUS(msd_momentum_inertial(&m, &b, pb, hb), MSD_OK);
            CHECK_CLOSE(Ta, Tb, 1e-12, 1e-300);
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(pa[i], pb[i], 1e-12, fabs(pa[0]) + fabs(pa[1]) + fabs(pa[2]));
                CHECK_CLOSE(ha[i], hb[i], 1e-12, fabs(ha[0]) + fabs(ha[1]) + fabs(ha[2]));
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int k = 0; k < n; ++k) {
                ld.u[k] = tu_uniform(&r, -2.0, 2.0);
            }
            const double pt[3] = {0.3, -0.2, 0.1}, f[3] = {5.0, -3.0, 2.0}, c[3] = {0.5, 1.0, -1.0};
            CHECK_STATUS(msd_loads_add_force(&ld, &m, n, pt, f), MSD_OK);
            CHECK_STATUS(msd_loads_add_force(&ld, &m, 0, pt, f), MSD_OK);
            CHECK_STATUS(msd_loads_add_couple(&ld, &m, n / 2, c), MSD_OK);
            for (int i = 0; i < 1000; ++i) {
                CHECK_STATUS(msd_step(&m, &a, &ld, 1e-3, NULL, &w, NULL), MSD_OK);
                CHECK_STATUS(msd_step(&m, &b, &ld, 1e-3, NULL, &w, NULL), MSD_OK);
            }
            CHECK_STATUS(msd_rates_get(&m, &a, &w, &ra), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &b, &w, &rb), MSD_OK);
            double d = rates_diff(&ra, &rb, n), r0a[3], r0b[3];
            for (int k = 0; k < n; ++k) {
                d = fmax(d, fabs(a.theta[k] - b.theta[k]));
            }
            for (int i = 0; i < 4; ++i) {
                d = fmax(d, fabs(a.q_base[i] - b.q_base[i]));
            }
            CHECK_STATUS(msd_base_position(&m, &a, &w, r0a), MSD_OK);
            CHECK_STATUS(msd_base_position(&m, &b, &w, r0b), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                d = fmax(d, fabs(r0a[i] - r0b[i]) / 10.0);
            }
            worst_traj = fmax(worst_traj, d);
            /* the two forms integrate different variables: their RK4 truncation errors
             * (about 1e-10 here) differ, not their physics */
            CHECK_MSG(d < 2e-9, "n=%d axes=%d: forms differ by %.3g after 1 s", n, axes, d);
        }
    }
    printf("  paper vs orbit form: rates %.2e at t = 0, trajectories %.2e after 1 s\n",
           worst_rates, worst_traj);
    CHECK(worst_rates < 1e-12);
}

/* No external loads (joint torques, springs and dampers are internal): P_I and L_I do not
 * change by a single bit at any step, even at a coarse step, while the paper form drifts. */
static void total_momenta_are_exact_without_external_loads(void)
{
    tu_rng r = {9090};
    msd_body base;
    msd_link links[7];
    tu_random_model(&r, 7, TU_AXES_RANDOM, &base, links);
    for (int k = 0; k < 7; ++k) {
        links[k].spring_k = 5.0;
        links[k].damper_c = 0.5;
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 7), MSD_OK);
    const double pos[3] = {1, 2, 3}, q[4] = {1, 0, 0, 0}, th[7] = {0.5, -0.3, 0.2, 0.9, -1.0, 0.4, 0.1};
    msd_rates v;
    tu_random_rates(&r, 7, 0.5, &v);
    msd_state paper, orbit;
    CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &paper), MSD_OK);
    CHECK_STATUS(msd_model_set_form(&m, MSD_FORM_ORBIT), MSD_OK);
    CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &orbit), MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    for (int k = 0; k < 7; ++k) {
        ld.u[k] = 1.0 - 0.3 * k;
    }
    const msd_state o0 = orbit;
    double p0[3], h0[3], drift_p = 0.0, drift_h = 0.0;
    CHECK_STATUS(msd_momentum_inertial(&m, &paper, p0, h0), MSD_OK);
    msd_work w;
    int exact = 1;
    for (int i = 0; i < 400; ++i) { /* 20 s at dt = 0.05 s */
        CHECK_STATUS(msd_step(&m, &paper, &ld, 0.05, NULL, &w, NULL), MSD_OK);
        CHECK_STATUS(msd_step(&m, &orbit, &ld, 0.05, NULL, &w, NULL), MSD_OK);
        exact &= memcmp(orbit.P0, o0.P0, sizeof(o0.P0)) == 0;
        exact &= memcmp(orbit.H0, o0.H0, sizeof(o0.H0)) == 0;
        double p[3], h[3];
        CHECK_STATUS(msd_momentum_inertial(&m, &paper, p, h), MSD_OK);
        for (int j = 0; j < 3; ++j) {
            drift_p = fmax(drift_p, fabs(p[j] - p0[j]));
            drift_h = fmax(drift_h, fabs(h[j] - h0[j]));
        }
    }
    printf("  20 s at dt = 0.05 s: orbit form P_I, L_I bit-identical: %s; paper form drift "
           "%.2e N s, %.2e N m s\n", exact ? "yes" : "NO", drift_p, drift_h);
    CHECK(exact);
    CHECK(drift_p > 0.0 || drift_h > 0.0); /* the comparison is not vacuous */
    double travel = 0.0;
    for (int k = 0; k < 7; ++k) {
        travel = fmax(travel, fabs(orbit.theta[k] - o0.theta[k]));
    }
    CHECK(travel > 0.1);
}

/* The same 13-link spacecraft at rest and with 7.5 km/s added to its base velocity (no
 * gravity): in the orbit form the internal motion is the same to the bit; the paper form's
 * differences are reported (they are round-off and stiffness, and grow). */
static void galilean_boost_does_not_change_the_internal_motion(void)
{
    tu_rng r = {7500};
    msd_body base;
    msd_link links[13];
    tu_random_model(&r, 13, TU_AXES_RANDOM, &base, links);
    base.mass = 1e4;
    tu_random_inertia(&r, 1e4, base.inertia);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 13), MSD_OK);
    const double pos[3] = {7e6, 0, 0}, q[4] = {1, 0, 0, 0};
    double th[13];
    for (int k = 0; k < 13; ++k) {
        th[k] = tu_uniform(&r, -1.0, 1.0);
    }
    msd_rates rest;
    tu_random_rates(&r, 13, 0.1, &rest);
    msd_rates boosted = rest;
    /* +7.5 km/s in inertial x: v_base is in base components and q is the identity */
    boosted.v_base[1] += 7500.0;
    msd_loads ld;
    msd_loads_zero(&ld);
    for (int k = 0; k < 13; ++k) {
        ld.u[k] = 0.2 * (k % 3 - 1);
    }
    double worst[2][2] = {{0, 0}, {0, 0}}; /* [form][t = 0, t = 10 s] */
    for (int form = 0; form < 2; ++form) {
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        msd_state a, b;
        CHECK_STATUS(msd_state_set(&m, pos, q, th, &rest, 0.0, &a), MSD_OK);
        CHECK_STATUS(msd_state_set(&m, pos, q, th, &boosted, 0.0, &b), MSD_OK);
        msd_work w;
        for (int phase = 0; phase < 2; ++phase) {
            if (phase == 1) {
                for (int i = 0; i < 1000; ++i) {
                    CHECK_STATUS(msd_step(&m, &a, &ld, 0.01, NULL, &w, NULL), MSD_OK);
                    CHECK_STATUS(msd_step(&m, &b, &ld, 0.01, NULL, &w, NULL), MSD_OK);
                }
            }
            msd_rates ra, rb;
            CHECK_STATUS(msd_rates_get(&m, &a, &w, &ra), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &b, &w, &rb), MSD_OK);
            double d = 0.0;
            for (int i = 0; i < 3; ++i) {
                d = fmax(d, fabs(ra.w_base[i] - rb.w_base[i]));
            }
            for (int k = 0; k < 13; ++k) {
                d = fmax(d, fabs(ra.thetadot[k] - rb.thetadot[k]));
                d = fmax(d, fabs(a.theta[k] - b.theta[k]));
            }
            for (int i = 0; i < 4; ++i) {
                d = fmax(d, fabs(a.q_base[i] - b.q_base[i]));
            }
            worst[form][phase] = d;
        }
    }
    printf("  7.5 km/s boost, 13 links: paper form differs by %.2e at t = 0 and %.2e after 10 s;\n"
           "  orbit form by %.2e and %.2e\n",
           worst[0][0], worst[0][1], worst[1][0], worst[1][1]);
    CHECK(worst[1][0] <= 1e-13 && worst[1][1] <= 1e-13);
}

static void conversion_round_trips_and_bad_forms_are_rejected(void)
{
    tu_rng r = {5};
    msd_model m;
    msd_state a, b;
    set_both(&r, 5, TU_AXES_RANDOM, 0.4, &m, &a, &b);
    msd_state c = a;
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_ORBIT), MSD_OK);
    CHECK(c.form == MSD_FORM_ORBIT);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(c.P0[i], b.P0[i], 1e-12, 1.0);
        CHECK_CLOSE(c.H0[i], b.H0[i], 1e-12, 1.0);
        CHECK_CLOSE(c.r_inertial[i], b.r_inertial[i], 1e-13, 1.0);
    }
    for (int k = 0; k < 5; ++k) {
        CHECK_CLOSE(c.Ha[k], b.Ha[k], 1e-12, 1.0);
    }
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_PAPER), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(c.P0[i], a.P0[i], 1e-12, 1.0);
        CHECK_CLOSE(c.r_inertial[i], a.r_inertial[i], 1e-13, 1.0);
    }
    const msd_state before = c;
    CHECK_STATUS(msd_state_convert(&m, &c, (msd_form)3), MSD_ERR_OPTION);
    CHECK(memcmp(&before, &c, sizeof(c)) == 0);
    const msd_model mb = m;
    CHECK_STATUS(msd_model_set_form(&m, (msd_form)-1), MSD_ERR_OPTION);
    CHECK(memcmp(&mb, &m, sizeof(m)) == 0);
    msd_state bad = a;
    bad.form = 2;
    msd_work w;
    msd_state d;
    CHECK_STATUS(msd_derivatives(&m, &bad, NULL, &w, &d), MSD_ERR_OPTION);
    CHECK_STATUS(msd_step(&m, &bad, NULL, 0.01, NULL, &w, NULL), MSD_ERR_OPTION);
}

int main(void)
{
    RUN(both_forms_describe_the_same_motion);
    RUN(total_momenta_are_exact_without_external_loads);
    RUN(galilean_boost_does_not_change_the_internal_motion);
    RUN(conversion_round_trips_and_bad_forms_are_rejected);
    return TU_RESULT();
}
