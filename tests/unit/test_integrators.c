/* test_integrators.c - msd_step: RK4 and Dormand-Prince RK5(4): order, error estimate, adaptive
 * sub-stepping to a tolerance, the sub-step cap, the callback at every stage, exact end time,
 * quaternion renormalisation; the adaptive step's recovery after a rejection (an error
 * estimate of exactly zero), an end time that overflows, each option out of range. */
#include "test_chains.h"

#include <float.h>

static msd_work work;

static double state_diff(const msd_state *a, const msd_state *b, int n)
{
    double e = 0.0;
    for (int i = 0; i < 3; ++i) {
        e = fmax(e, fabs(a->P0[i] - b->P0[i]));
        e = fmax(e, fabs(a->H0[i] - b->H0[i]));
        e = fmax(e, fabs(a->r_inertial[i] - b->r_inertial[i]));
    }
    for (int i = 0; i < 4; ++i) {
        e = fmax(e, fabs(a->q_base[i] - b->q_base[i]));
    }
    for (int k = 0; k < n; ++k) {
        e = fmax(e, fabs(a->Ha[k] - b->Ha[k]));
        e = fmax(e, fabs(a->theta[k] - b->theta[k]));
    }
    return e;
}

static double slope(const double *h, const double *e, int count)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < count; ++i) {
        const double x = log(h[i]), y = log(e[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (count * sxy - sx * sy) / (count * sxx - sx * sx);
}

/* Fixed-step RK45 converges at fifth order and its error estimate at one step scales as h^5. */
static void rk45_is_fifth_order_and_estimates_its_error(void)
{
    tu_rng r = {11};
    msd_model m;
    msd_state s0;
    CHECK(tu_random_system(&r, 4, TU_AXES_MIXED, 0.6, &m, &s0));
    const msd_step_options o = tu_rk45(0, 0.0, 0);
    msd_state ref = s0;
    tu_run(&m, &ref, 0.0025, 1600, &o); /* T = 4 s */
    const double hs[3] = {0.16, 0.08, 0.04};
    double e[3], est[3];
    for (int i = 0; i < 3; ++i) {
        msd_state s = s0;
        tu_run(&m, &s, hs[i], (int)lround(4.0 / hs[i]), &o);
        e[i] = state_diff(&s, &ref, m.n);
        msd_state one = s0;
        msd_work w;
        msd_step_info info;
        CHECK_STATUS(msd_step(&m, &one, NULL, hs[i], &o, &w, &info), MSD_OK);
        CHECK(info.evaluations == 7 && info.substeps == 1 && info.cap_hit == 0);
        est[i] = info.err_max;
    }
    const double p = slope(hs, e, 3), pe = slope(hs, est, 3);
    printf("  RK45 global errors %.3g %.3g %.3g slope %.2f; local estimates %.3g %.3g %.3g slope %.2f\n",
           e[0], e[1], e[2], p, est[0], est[1], est[2], pe);
    CHECK_MSG(p > 4.6 && p < 5.6, "global slope %.2f", p);
    CHECK_MSG(pe > 4.5 && pe < 6.5, "estimate slope %.2f", pe);
}

/* Adaptive RK45 sub-steps inside dt: tighter tolerances give smaller errors, the step ends
 * exactly at t + dt, and the information counts add up. */
static void adaptive_rk45_meets_tolerance_inside_dt(void)
{
    tu_rng r = {12};
    msd_model m;
    msd_state s0;
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 1.0, &m, &s0));
    msd_state ref = s0;
    const msd_step_options fine = tu_rk45(0, 0.0, 0);
    tu_run(&m, &ref, 0.001, 2000, &fine); /* 2 s */
    const double tols[3] = {1e-6, 1e-8, 1e-10};
    double err[3];
    for (int i = 0; i < 3; ++i) {
        msd_state s = s0;
        msd_work w;
        msd_step_info info;
        const msd_step_options o = tu_rk45(1, tols[i], 1000);
        CHECK_STATUS(msd_step(&m, &s, NULL, 1.0, &o, &w, &info), MSD_OK);
        CHECK(info.cap_hit == 0);
        CHECK(info.substeps >= 2);
        CHECK(info.err_norm <= 1.0);
        CHECK(info.evaluations == 1 + 6 * (info.substeps + info.rejected));
        CHECK(s.t == 1.0);
        CHECK_STATUS(msd_step(&m, &s, NULL, 1.0, &o, &w, &info), MSD_OK);
        CHECK(s.t == 2.0);
        err[i] = state_diff(&s, &ref, m.n);
        printf("  tol %.0e: error %.3g, %d sub-steps, %d rejected\n", tols[i], err[i],
               info.substeps, info.rejected);
    }
    CHECK(err[1] < err[0] && err[2] < err[1]);
    CHECK(err[2] < 1e-7);
}

/* With a cap of 3 sub-steps and a tolerance that needs more, the call costs at most
 * 1 + 6 * 3 evaluations, ends at t + dt anyway, and says the cap was hit. (A forced step so
 * large that it diverges returns MSD_ERR_NONFINITE and leaves the state alone; see
 * test_bad_input.) */
static void substep_cap_bounds_cost_and_is_reported(void)
{
    tu_rng r = {13};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 1.0, &m, &s));
    const msd_step_options o = tu_rk45(1, 1e-12, 3);
    msd_work w;
    msd_step_info info;
    CHECK_STATUS(msd_step(&m, &s, NULL, 2.0, &o, &w, &info), MSD_OK);
    CHECK(info.cap_hit == 1);
    CHECK(info.evaluations <= 1 + 6 * 3);
    CHECK(info.substeps + info.rejected == 3);
    CHECK(info.err_norm > 1.0);
    CHECK(s.t == 2.0);
    /* the default cap applies when max_substeps is 0 */
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 1.0, &m, &s));
    const msd_step_options od = tu_rk45(1, 1e-14, 0);
    CHECK_STATUS(msd_step(&m, &s, NULL, 0.5, &od, &w, &info), MSD_OK);
    CHECK(info.substeps + info.rejected == MSD_DEFAULT_MAX_SUBSTEPS);
}

typedef struct stage_log {
    int calls;
    double t[64];
} stage_log;

static int log_stage(const msd_model *m, const msd_state *s, const msd_rates *v,
                     const double *Ja, msd_loads *ld, void *user)
{
    (void)Ja;
    (void)m;
    (void)v;
    (void)ld;
    stage_log *lg = user;
    if (lg->calls < 64) {
        lg->t[lg->calls] = s->t;
    }
    lg->calls++;
    return 0;
}

/* The load callback runs at every derivative evaluation, at the stage times. */
static void callback_runs_at_every_stage(void)
{
    tu_rng r = {14};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_MIXED, 0.3, &m, &s));
    msd_loads ld;
    msd_loads_zero(&ld);
    stage_log lg;
    memset(&lg, 0, sizeof(lg));
    ld.callback = log_stage;
    ld.user = &lg;
    msd_work w;
    msd_step_info info;
    CHECK_STATUS(msd_step(&m, &s, &ld, 0.1, NULL, &w, &info), MSD_OK);
    CHECK(lg.calls == 4 && info.evaluations == 4);
    CHECK(lg.t[0] == 0.0 && lg.t[1] == 0.05 && lg.t[2] == 0.05 && fabs(lg.t[3] - 0.1) < 1e-16);
    lg.calls = 0;
    const msd_step_options o = tu_rk45(0, 0.0, 0);
    CHECK_STATUS(msd_step(&m, &s, &ld, 0.1, &o, &w, &info), MSD_OK);
    CHECK(lg.calls == 7 && info.evaluations == 7);
    const double c[7] = {0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0};
    for (int i = 0; i < 7; ++i) {
        CHECK_CLOSE(lg.t[i], 0.1 + 0.1 * c[i], 1e-15, 1.0);
    }
}

/* A state-dependent load through the callback equals the same load given as a constant when
 * the state does not change it: one derivative evaluation agrees to the bit. */
static int constant_push(const msd_model *m, const msd_state *s, const msd_rates *v,
                         const double *Ja, msd_loads *ld, void *user)
{
    (void)Ja;
    (void)s;
    (void)v;
    const double *f = user;
    const double p[3] = {0.1, 0.2, 0.3};
    return msd_loads_add_force(ld, m, m->n, p, f) == MSD_OK ? 0 : 1;
}

static void callback_loads_add_to_constant_loads(void)
{
    tu_rng r = {15};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 5, TU_AXES_MIXED, 0.3, &m, &s));
    double f[3] = {1.0, -2.0, 0.5};
    msd_loads a, b;
    msd_loads_zero(&a);
    msd_loads_zero(&b);
    a.u[2] = 0.7;
    b.u[2] = 0.7;
    const double p[3] = {0.1, 0.2, 0.3};
    CHECK_STATUS(msd_loads_add_force(&a, &m, m.n, p, f), MSD_OK);
    b.callback = constant_push;
    b.user = f;
    msd_work w;
    msd_state da, db;
    CHECK_STATUS(msd_derivatives(&m, &s, &a, &w, &da), MSD_OK);
    CHECK_STATUS(msd_derivatives(&m, &s, &b, &w, &db), MSD_OK);
    CHECK(memcmp(&da, &db, sizeof(da)) == 0);
}

/* The attitude quaternion leaves every step with unit norm. */
static void quaternion_is_renormalised(void)
{
    tu_rng r = {16};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 2, TU_AXES_RANDOM, 3.0, &m, &s));
    msd_work w;
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
        CHECK_STATUS(msd_step(&m, &s, NULL, 0.05, NULL, &w, NULL), MSD_OK);
        const double *q = s.q_base;
        worst = fmax(worst, fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1));
    }
    CHECK_MSG(worst < 4e-16, "worst |q| - 1 = %.3g", worst);
}

/* RK4 and RK45 follow the same trajectory. */
static void rk4_and_rk45_agree(void)
{
    tu_rng r = {17};
    msd_model m;
    msd_state a, b;
    CHECK(tu_random_system(&r, 8, TU_AXES_MIXED, 0.5, &m, &a));
    b = a;
    tu_run(&m, &a, 0.002, 1000, NULL);
    const msd_step_options o = tu_rk45(0, 0.0, 0);
    tu_run(&m, &b, 0.002, 1000, &o);
    const double d = state_diff(&a, &b, m.n);
    CHECK_MSG(d < 1e-8, "RK4 vs RK45: %.3g", d); /* RK4 error at h = 2 ms */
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

int main(void)
{
    RUN(rk45_is_fifth_order_and_estimates_its_error);
    RUN(adaptive_rk45_meets_tolerance_inside_dt);
    RUN(substep_cap_bounds_cost_and_is_reported);
    RUN(callback_runs_at_every_stage);
    RUN(callback_loads_add_to_constant_loads);
    RUN(quaternion_is_renormalised);
    RUN(rk4_and_rk45_agree);
    RUN(adaptive_step_recovers_after_a_rejection);
    RUN(step_whose_end_time_overflows_at_rest_is_refused);
    RUN(each_step_option_out_of_range_is_refused);
    return TU_RESULT();
}
