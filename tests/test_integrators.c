/* test_integrators.c - msd_step: RK4 and Dormand-Prince RK5(4): order, error estimate, adaptive
 * sub-stepping to a tolerance, the sub-step cap, the callback at every stage, exact end time,
 * quaternion renormalisation. */
#include "test_util.h"

static msd_step_options rk45(int adaptive, double tol, int cap)
{
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = adaptive;
    o.tol = tol;
    o.max_substeps = cap;
    return o;
}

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

static void run(const msd_model *m, msd_state *s, double h, int steps, const msd_step_options *o)
{
    msd_work w;
    for (int i = 0; i < steps; ++i) {
        CHECK_STATUS(msd_step(m, s, NULL, h, o, &w, NULL), MSD_OK);
    }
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
    const msd_step_options o = rk45(0, 0.0, 0);
    msd_state ref = s0;
    run(&m, &ref, 0.0025, 1600, &o); /* T = 4 s */
    const double hs[3] = {0.16, 0.08, 0.04};
    double e[3], est[3];
    for (int i = 0; i < 3; ++i) {
        msd_state s = s0;
        run(&m, &s, hs[i], (int)lround(4.0 / hs[i]), &o);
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
    const msd_step_options fine = rk45(0, 0.0, 0);
    run(&m, &ref, 0.001, 2000, &fine); /* 2 s */
    const double tols[3] = {1e-6, 1e-8, 1e-10};
    double err[3];
    for (int i = 0; i < 3; ++i) {
        msd_state s = s0;
        msd_work w;
        msd_step_info info;
        const msd_step_options o = rk45(1, tols[i], 1000);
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
    const msd_step_options o = rk45(1, 1e-12, 3);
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
    const msd_step_options od = rk45(1, 1e-14, 0);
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
    const msd_step_options o = rk45(0, 0.0, 0);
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
    run(&m, &a, 0.002, 1000, NULL);
    const msd_step_options o = rk45(0, 0.0, 0);
    run(&m, &b, 0.002, 1000, &o);
    const double d = state_diff(&a, &b, m.n);
    CHECK_MSG(d < 1e-8, "RK4 vs RK45: %.3g", d); /* RK4 error at h = 2 ms */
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
    return TU_RESULT();
}
