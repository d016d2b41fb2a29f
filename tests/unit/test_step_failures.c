/* test_step_failures.c - msd_step when a sub-step overflows: adaptive RK45 rejects a trial
 * that is not finite and retries shorter within the cap; a failure is reported only when no
 * sub-step the cap allows can do better, with the state untouched and the info saying what
 * the call spent (equal to the load callback's calls); the cost cap 1 + 6 max_substeps holds
 * on the retry path. */
#include "test_util.h"

#include <float.h>

/* A benign chain: a 200 kg asymmetric base and one light link, tumbling slowly (rates about
 * scale rad/s). Its motion is regular, not chaotic: integrations with steps of 0.5 s and 1 s
 * agree to 1e-8 relative after 1e4 s (checked below), so a reference can be trusted there. */
static void benign_chain(double scale, msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 200.0;
    base.inertia[0][0] = 20.0;
    base.inertia[1][1] = 30.0;
    base.inertia[2][2] = 40.0;
    link.body.mass = 1.0;
    link.body.inertia[0][0] = 0.1;
    link.body.inertia[1][1] = 0.12;
    link.body.inertia[2][2] = 0.15;
    link.body.com[0] = 0.2;
    link.b[0] = 0.5;
    link.q[0] = 1.0;
    link.axis[0] = 1.0;
    CHECK_STATUS(msd_model_build(m, &base, &link, 1), MSD_OK);
    const double pos[3] = {1.0, 2.0, 3.0}, theta[1] = {0.3};
    const double q[4] = {0.8, 0.2, -0.4, 0.4}; /* unit norm */
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.v_base[0] = 0.1 * scale;
    v.w_base[0] = scale;
    v.w_base[1] = 0.3 * scale;
    v.w_base[2] = -0.5 * scale;
    v.thetadot[0] = 0.7 * scale;
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
}

/* Loads whose callback counts its calls and, on call number huge_at (0: never), adds a
 * huge but finite force on the base at O_0. */
typedef struct counter {
    int calls;
    int huge_at;
} counter;

static int count_calls(const msd_model *m, const msd_state *s, const msd_rates *v, const double *Ja,
                       msd_loads *ld, void *user)
{
    (void)Ja;
    (void)s;
    (void)v;
    counter *c = (counter *)user;
    c->calls++;
    if (c->calls == c->huge_at) {
        const double o[3] = {0.0, 0.0, 0.0}, f[3] = {1e307, 0.0, 0.0};
        return msd_loads_add_force(ld, m, 0, o, f) == MSD_OK ? 0 : 1;
    }
    return 0;
}

static msd_loads counting_loads(counter *c)
{
    msd_loads ld;
    msd_loads_zero(&ld);
    ld.callback = count_calls;
    ld.user = c;
    return ld;
}

/* Largest absolute difference of the integrated fields (n = 1, no wheels), and the largest
 * absolute value of a state's fields, for each field. */
#define NFIELDS 15
static void fields(const msd_state *s, double f[NFIELDS])
{
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        f[k++] = s->P0[i];
        f[k++] = s->H0[i];
        f[k++] = s->r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        f[k++] = s->q_base[i];
    }
    f[k++] = s->Ha[0];
    f[k++] = s->theta[0];
}

static double max_diff(const msd_state *a, const msd_state *b)
{
    double fa[NFIELDS], fb[NFIELDS], e = 0.0;
    fields(a, fa);
    fields(b, fb);
    for (int i = 0; i < NFIELDS; ++i) {
        e = fmax(e, fabs(fa[i] - fb[i]));
    }
    return e;
}

/* dt = 1e4 s in one adaptive call: its first trial (the whole 1e4 s) overflows, which used to
 * fail the call with MSD_ERR_NONFINITE although 1000 RK4 or RK45 steps of 10 s succeed. Now
 * the trial is rejected, the call succeeds within the cap, and its result is right:
 *  - against a converged reference R (2e4 RK45 steps of 0.5 s, which agree with 1e4 steps of
 *    1 s to 1.2e-8 relative: that difference is 31 times R's own error, h^5), each field's error
 *    is within the error budget of the call: every accepted sub-step keeps its local error
 *    near tol (1 + |y|) (RMS over the 15 fields, so at most sqrt(15) times that in a field),
 *    and on a regular motion errors add up at most linearly over the N sub-steps:
 *    |A_i - R_i| <= sqrt(15) N tol (1 + max |R_i|), a loose bound that catches a wrong
 *    result (the garbage of a forced step, a lost sub-step), not a slightly inaccurate one;
 *  - the sharper check: the call is more accurate than the 1000 RK4 steps of dt/1000 (fifth
 *    against fourth order, at a similar cost: 4783 evaluations against 4000).
 * Measured: 792 sub-steps, |A - R| = 2.3 (theta, which grows to 490 rad: a phase error), the
 * budget 150 for theta; 1000 RK4 steps: 19; 1000 RK45 steps: 0.66. */
static void adaptive_rk45_retries_a_trial_that_overflows(void)
{
    msd_model m;
    msd_state s0;
    benign_chain(0.06, &m, &s0);
    static msd_work w;
    msd_step_info info;
    /* the whole 1e4 s in one trial overflows */
    msd_state one = s0;
    const msd_step_options fixed = tu_rk45(0, 0.0, 0);
    CHECK_STATUS(msd_step(&m, &one, NULL, 1e4, &fixed, &w, &info), MSD_ERR_NONFINITE);
    CHECK(memcmp(&one, &s0, sizeof(one)) == 0);
    /* one adaptive call */
    const double tol = 1e-4;
    const int cap = MSD_MAX_SUBSTEPS_LIMIT;
    const msd_step_options o = tu_rk45(1, tol, cap);
    counter c = {0, 0};
    const msd_loads ld = counting_loads(&c);
    msd_state a = s0;
    CHECK_STATUS(msd_step(&m, &a, &ld, 1e4, &o, &w, &info), MSD_OK);
    CHECK(a.t == 1e4);
    CHECK(info.cap_hit == 0 && info.err_norm <= 1.0);
    CHECK(info.rejected >= 1 && info.substeps + info.rejected <= cap);
    CHECK(info.evaluations == c.calls && info.evaluations <= 1 + 6 * cap);
    /* the reference, and its convergence */
    msd_state ref = s0, coarse = s0, f4 = s0, f5 = s0;
    tu_run(&m, &ref, 0.5, 20000, &fixed);
    tu_run(&m, &coarse, 1.0, 10000, &fixed);
    double fr[NFIELDS], fa[NFIELDS];
    fields(&ref, fr);
    fields(&a, fa);
    double scale = 0.0;
    for (int i = 0; i < NFIELDS; ++i) {
        scale = fmax(scale, fabs(fr[i]));
    }
    CHECK_MSG(max_diff(&ref, &coarse) <= 1e-7 * scale, "reference not converged: %.3g",
              max_diff(&ref, &coarse));
    /* 1000 steps of dt/1000 */
    tu_run(&m, &f4, 10.0, 1000, NULL);
    tu_run(&m, &f5, 10.0, 1000, &fixed);
    const double e_a = max_diff(&a, &ref), e_4 = max_diff(&f4, &ref), e_5 = max_diff(&f5, &ref);
    const double budget = sqrt((double)NFIELDS) * info.substeps * tol;
    for (int i = 0; i < NFIELDS; ++i) {
        CHECK_MSG(fabs(fa[i] - fr[i]) <= budget * (1.0 + fabs(fr[i])),
                  "field %d: error %.3g, budget %.3g", i, fabs(fa[i] - fr[i]),
                  budget * (1.0 + fabs(fr[i])));
    }
    CHECK_MSG(e_a < e_4, "adaptive error %.3g, 1000 RK4 steps %.3g", e_a, e_4);
    printf("  dt 1e4 in one call: %d sub-steps, %d rejected, %d evaluations; error against "
           "the reference %.3g (|y| up to %.3g); 1000 RK4 steps %.3g, 1000 RK45 steps %.3g; "
           "adaptive - RK4 %.3g, adaptive - RK45 %.3g\n",
           info.substeps, info.rejected, info.evaluations, e_a, scale, e_4, e_5,
           max_diff(&a, &f4), max_diff(&a, &f5));
}

/* A call fails only when a trial overflows at the shortest sub-step the cap allows; it then
 * leaves the state untouched and says in its info what it spent: the evaluations (equal to
 * the callback's calls), the sub-steps, the rejections, cap_hit. */
static void overflow_at_the_shortest_allowed_sub_step_fails_with_its_cost(void)
{
    msd_model m;
    msd_state s0;
    benign_chain(0.06, &m, &s0);
    static msd_work w;
    struct {
        double dt;
        msd_step_options o;
        int cap_hit, huge_at;
    } cases[4] = {
        /* 1e7 s in 1000 sub-steps needs one of 1e4 s at least, which overflows */
        {1e7, tu_rk45(1, 1e-4, MSD_MAX_SUBSTEPS_LIMIT), 1, 0},
        /* a single attempt must cover dt */
        {1e4, tu_rk45(1, 1e-4, 1), 1, 0},
        /* fixed-step RK45 and RK4 make no retry (RK4's 4 stages do not overflow at 1e4 s by
         * themselves: a huge force at the third makes the fourth stage state overflow, which
         * is not evaluated) */
        {1e4, tu_rk45(0, 0.0, 0), 0, 0},
        {1e4, msd_step_options_default(), 0, 3},
    };
    for (int i = 0; i < 4; ++i) {
        counter c = {0, cases[i].huge_at};
        const msd_loads ld = counting_loads(&c);
        msd_state s = s0;
        msd_step_info info;
        memset(&info, 0x5a, sizeof(info));
        CHECK_STATUS(msd_step(&m, &s, &ld, cases[i].dt, &cases[i].o, &w, &info),
                     MSD_ERR_NONFINITE);
        CHECK(memcmp(&s, &s0, sizeof(s)) == 0);
        CHECK_MSG(info.evaluations == c.calls && c.calls >= 1, "case %d: %d evaluations, %d calls",
                  i, info.evaluations, c.calls);
        CHECK(info.cap_hit == cases[i].cap_hit);
        CHECK(info.substeps == 0);
        const int cap = cases[i].o.method == MSD_RK4 || !cases[i].o.adaptive
                            ? 1
                            : cases[i].o.max_substeps;
        CHECK(info.rejected >= 0 && info.rejected < cap);
        CHECK(info.evaluations <= (cases[i].o.method == MSD_RK4 ? 4 : 1 + 6 * cap));
        if (i == 0) {
            /* 1e7, 2e6, 4e5, 8e4, 1.6e4 rejected, then 1e7 / 995 fails: far below the cap */
            CHECK(info.rejected == 5 && info.evaluations < 1 + 6 * 6);
        }
        if (i == 3) {
            CHECK(info.evaluations == 3);
        }
    }
}

/* The cost cap holds exactly on the retry path, for every cap and for steps that succeed or
 * fail: never more than 1 + 6 max_substeps evaluations, each one a callback call. */
static void cost_cap_holds_when_trials_overflow(void)
{
    msd_model m;
    msd_state s0;
    benign_chain(0.06, &m, &s0);
    static msd_work w;
    const int caps[] = {1, 2, 3, 4, 5, 6, 8, 12, 16, 40, 200};
    const double dts[] = {3e3, 1e4, 3e4, 1e6};
    int failed = 0, succeeded = 0;
    for (size_t i = 0; i < sizeof(caps) / sizeof(caps[0]); ++i) {
        for (size_t j = 0; j < sizeof(dts) / sizeof(dts[0]); ++j) {
            counter c = {0, 0};
            const msd_loads ld = counting_loads(&c);
            const msd_step_options o = tu_rk45(1, 1e-3, caps[i]);
            msd_state s = s0;
            msd_step_info info;
            const msd_status st = msd_step(&m, &s, &ld, dts[j], &o, &w, &info);
            CHECK(st == MSD_OK || st == MSD_ERR_NONFINITE);
            CHECK(info.evaluations == c.calls);
            CHECK_MSG(info.evaluations <= 1 + 6 * caps[i], "cap %d, dt %g: %d evaluations",
                      caps[i], dts[j], info.evaluations);
            CHECK(info.substeps + info.rejected <= caps[i]);
            if (st == MSD_OK) {
                ++succeeded;
                CHECK(s.t == dts[j]);
            } else {
                ++failed;
                CHECK(memcmp(&s, &s0, sizeof(s)) == 0);
            }
        }
    }
    CHECK(failed > 0 && succeeded > 0);
}

/* An error estimate that overflows (the last stage, f(y_new), which y_new does not use, made
 * huge by the callback at its 7th call) is a rejected trial like any other that overflows:
 * retried when the cap allows, an error on the only attempt (it used to be accepted there,
 * with err_max = Inf). */
static void overflowing_error_estimate_is_a_rejected_trial(void)
{
    msd_model m;
    msd_state s0;
    benign_chain(0.001, &m, &s0);
    static msd_work w;
    for (int cap = 1; cap <= 16; cap += 15) {
        counter c = {0, 7};
        const msd_loads ld = counting_loads(&c);
        const msd_step_options o = tu_rk45(1, 1e-6, cap);
        msd_state s = s0;
        msd_step_info info;
        const msd_status st = msd_step(&m, &s, &ld, 1000.0, &o, &w, &info);
        CHECK(info.evaluations == c.calls);
        if (cap == 1) {
            CHECK_STATUS(st, MSD_ERR_NONFINITE);
            CHECK(info.evaluations == 7 && info.cap_hit == 1 && info.substeps == 0);
            CHECK(memcmp(&s, &s0, sizeof(s)) == 0);
        } else {
            CHECK_STATUS(st, MSD_OK);
            CHECK(info.rejected >= 1 && isfinite(info.err_max) && info.err_norm <= 1.0);
        }
    }
}

/* Not a trial: a state that is not finite is refused before any evaluation (info untouched,
 * no callback call), and a finite state whose own derivative overflows fails at once, after
 * that one evaluation, even with retries allowed. */
static void bad_state_or_its_derivative_fails_without_retry(void)
{
    msd_model m;
    msd_state s0;
    benign_chain(0.06, &m, &s0);
    static msd_work w;
    const msd_step_options o = tu_rk45(1, 1e-6, MSD_MAX_SUBSTEPS_LIMIT);
    counter c = {0, 0};
    msd_loads ld = counting_loads(&c);
    msd_state s = s0;
    s.Ha[0] = INFINITY;
    const msd_state bad = s;
    msd_step_info info;
    memset(&info, 0x5a, sizeof(info));
    const msd_step_info info0 = info;
    CHECK_STATUS(msd_step(&m, &s, &ld, 1.0, &o, &w, &info), MSD_ERR_NONFINITE);
    CHECK(memcmp(&s, &bad, sizeof(s)) == 0 && memcmp(&info, &info0, sizeof(info)) == 0);
    CHECK(c.calls == 0);
    /* finite loads whose composite overflows: the derivative at the state is not finite */
    const double o3[3] = {0.0, 0.0, 0.0}, f[3] = {DBL_MAX, 0.0, 0.0};
    CHECK_STATUS(msd_loads_add_force(&ld, &m, 0, o3, f), MSD_OK);
    CHECK_STATUS(msd_loads_add_force(&ld, &m, 1, o3, f), MSD_OK);
    s = s0;
    CHECK_STATUS(msd_step(&m, &s, &ld, 1.0, &o, &w, &info), MSD_ERR_NONFINITE);
    CHECK(memcmp(&s, &s0, sizeof(s)) == 0);
    CHECK(info.evaluations == 1 && c.calls == 1 && info.rejected == 0 && info.cap_hit == 0);
}

/* The load callback is never asked to handle rates that overflowed: a finite state whose
 * recovered rates are not finite (each of v_0, w_0, thetadot, a wheel rate in turn) is
 * MSD_ERR_NONFINITE without a callback call (it used to be called with them, and a
 * controller would then fail the evaluation as MSD_ERR_CALLBACK, which no retry helps). A
 * 1e-10 kg base of 1e-10 kg m^2 with its centre of mass at O_0, a 1e-300 kg link on a joint at
 * its own centre of mass and a 1e-300 kg m^2 wheel make each rate overflow in turn. */
static void callback_never_sees_rates_that_are_not_finite(void)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 1e-10;
    base.inertia[0][0] = 1e-10;
    base.inertia[1][1] = 2e-10;
    base.inertia[2][2] = 2.5e-10;
    link.body.mass = 1e-300;
    link.body.inertia[0][0] = 1e-300;
    link.body.inertia[1][1] = 1e-300;
    link.body.inertia[2][2] = 1.5e-300;
    link.q[0] = 1.0;
    link.axis[2] = 1.0;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    const double ax[3] = {1.0, 0.0, 0.0};
    CHECK_STATUS(msd_model_add_wheel(&m, ax, 1e-300, 0.0), MSD_OK);
    const double pos[3] = {0.0, 0.0, 0.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
    msd_state s0;
    CHECK_STATUS(msd_state_set(&m, pos, q, NULL, NULL, 0.0, &s0), MSD_OK);
    static msd_work w;
    for (int which = 0; which < 4; ++which) {
        /* the Cholesky solve spreads an infinite joint rate into the base rates (through a
         * tiny coupling), the articulated one does not */
        CHECK_STATUS(msd_model_set_rates_method(&m, which == 2 ? MSD_RATES_ARTICULATED
                                                               : MSD_RATES_CHOLESKY),
                     MSD_OK);
        msd_state s = s0;
        switch (which) {
        case 0: s.P0[0] = 1e300; break;                    /* v_0 = P_0 / m */
        case 1: s.H0[0] = 1e300; break;                    /* w_0 = J^-1 H_0 */
        case 2: s.Ha[0] = s.H0[2] = 1e10; break;           /* thetadot = Ha / J_link */
        default: s.hw[0] = s.H0[0] = 1e10; break;          /* Omega = h / J_wheel */
        }
        msd_rates v;
        CHECK_STATUS(msd_rates_get(&m, &s, &w, &v), MSD_ERR_NONFINITE);
        const double r[4] = {w.rates.v_base[0], w.rates.w_base[0], w.rates.thetadot[0],
                             w.rates.wheel_rate[0]};
        CHECK_MSG(!isfinite(r[which]), "case %d: the rate is %g", which, r[which]);
        if (which >= 2) { /* the base rates stay finite: only that one is not */
            CHECK(isfinite(r[0]) && isfinite(r[1]));
        }
        counter c = {0, 0};
        const msd_loads ld = counting_loads(&c);
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &ld, &w, &d), MSD_ERR_NONFINITE);
        CHECK_MSG(c.calls == 0, "case %d: the callback was called", which);
    }
}

int main(void)
{
    RUN(adaptive_rk45_retries_a_trial_that_overflows);
    RUN(overflow_at_the_shortest_allowed_sub_step_fails_with_its_cost);
    RUN(cost_cap_holds_when_trials_overflow);
    RUN(overflowing_error_estimate_is_a_rejected_trial);
    RUN(bad_state_or_its_derivative_fails_without_retry);
    RUN(callback_never_sees_rates_that_are_not_finite);
    return TU_RESULT();
}
