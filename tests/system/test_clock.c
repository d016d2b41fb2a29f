/* test_clock.c - the clock of msd_step (msd.h, THE CLOCK): after any number of steps the time
 * t is within an ulp of the exact sum of the dt's, t + t_lo holds that sum to a fraction of an
 * ulp, and every evaluation inside a step sees its stage time rounded once. The reference is
 * exact integer arithmetic: a double dt is m 2^e with an integer m < 2^53, so k steps of it are
 * k m 2^e, an i128 for any k below 2^70.
 *
 * Usage: system_clock [steps]: ctest gives 10^7 RK4 steps (6250 s of 0.000625 s, about 6 s);
 * without an argument (valgrind runs every system_ suite that way) 2 10^5. */
#include "test_util.h"

#include <stdlib.h>

__extension__ typedef __int128 i128; /* gcc and clang */

static long steps_rk4 = 200000;

/* dt = mant 2^(ex), mant an integer */
typedef struct exact_dt {
    long long mant;
    int ex;
} exact_dt;

static exact_dt split(double dt)
{
    int e;
    const double f = frexp(dt, &e);
    exact_dt r = {(long long)ldexp(f, 53), e - 53};
    return r;
}

/* the double nearest to units 2^ex (units exact): the conversion rounds to nearest */
static double to_double(i128 units, int ex)
{
    return ldexp((double)units, ex);
}

/* ulp of x > 0 */
static double ulp(double x)
{
    return nextafter(x, INFINITY) - x;
}

/* The callback's record: the step under way, its stage count, the worst stage-time error. */
typedef struct clock_probe {
    exact_dt dt;
    long step;          /* steps done before the current one */
    int stage;          /* evaluations seen in the current step */
    double worst_ulps;  /* largest |stage time - exact| in ulps of the exact time */
    long stages_checked;
    double amplitude, omega; /* the couple about the base z axis: amplitude sin(omega t) */
} clock_probe;

/* RK4 stage times: the step's start plus 0, h/2, h/2, h; in units of dt / 2 that is
 * 2k, 2k + 1, 2k + 1, 2k + 2. */
static int probe_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                       const double *Ja, msd_loads *l, void *user)
{
    (void)m;
    (void)r;
    (void)Ja;
    clock_probe *p = (clock_probe *)user;
    static const int HALVES[4] = {0, 1, 1, 2};
    if (p->stage < 4) {
        const i128 units = (i128)p->dt.mant * (2 * p->step + HALVES[p->stage]);
        const double exact = to_double(units, p->dt.ex - 1);
        const double err = exact > 0.0 ? fabs(s->t - exact) / ulp(exact) : fabs(s->t);
        p->worst_ulps = fmax(p->worst_ulps, err);
        p->stages_checked += 1;
    }
    p->stage += 1;
    l->moment[0][2] += p->amplitude * sin(p->omega * s->t);
    return 0;
}

static void base_only(msd_model *m, msd_state *s)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 100.0;
    base.inertia[0][0] = base.inertia[1][1] = base.inertia[2][2] = 10.0;
    CHECK_STATUS(msd_model_build(m, &base, NULL, 0), MSD_OK);
    const double q[4] = {1.0, 0.0, 0.0, 0.0}, r0[3] = {0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(m, r0, q, NULL, NULL, 0.0, s), MSD_OK);
}

/* 0.000625 s RK4 steps with a couple sin(omega t) about the base z axis (the base spins about
 * z, so H0 stays along z): the clock after every step against the exact sum; every stage time
 * within an ulp; the spin momentum against the exact integral (A / omega)(1 - cos omega T)
 * (RK4 on a function of time alone is Simpson's rule: its truncation error here is ~1e-17 s).
 * A clock advanced by repeated addition is 1.9e-8 s off after 1.6e6 steps and shifts the
 * momentum by amplitude * that. */
static void rk4_clock_is_exact_over_many_steps(void)
{
    static msd_model m;
    static msd_work w;
    msd_state s;
    base_only(&m, &s);
    const double dt = 0.000625;
    clock_probe p;
    memset(&p, 0, sizeof(p));
    p.dt = split(dt);
    p.amplitude = 1.0;
    p.omega = 0.1;
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = probe_loads;
    loads.user = &p;
    long off_t = 0, off_lo = 0;
    double naive = 0.0;
    for (long k = 0; k < steps_rk4; ++k) {
        p.step = k;
        p.stage = 0;
        const msd_status st = msd_step(&m, &s, &loads, dt, NULL, &w, NULL);
        if (st != MSD_OK) {
            CHECK_STATUS(st, MSD_OK);
            return;
        }
        naive += dt;
        /* t is the exact sum rounded (within half an ulp; a tie may go either way: 1 ulp) */
        const i128 units = (i128)p.dt.mant * (k + 1);
        const double exact = to_double(units, p.dt.ex);
        off_t += fabs(s.t - exact) > 0.5 * ulp(exact);
        /* t + t_lo is the exact sum: in units of 2^ex, t is an integer (t >= dt) */
        const i128 t_units = (i128)ldexp(s.t, -p.dt.ex);
        const double rest = (double)(units - t_units);
        off_lo += !(fabs(ldexp(s.t_lo, -p.dt.ex) - rest) <= 1.0);
    }
    const double T = s.t;
    const long double exact_h =
        (long double)p.amplitude / p.omega * (1.0L - cosl((long double)p.omega * T));
    const double h_err = fabs((double)((long double)s.H0[2] - exact_h));
    printf("  %ld RK4 steps of %g s to t = %.17g: t off the rounded exact sum in %ld steps, "
           "t + t_lo off it in %ld; worst stage time %.2g ulp (%ld stages); spin momentum "
           "error %.3g N m s (repeated addition's clock: %.3g s off)\n",
           steps_rk4, dt, T, off_t, off_lo, p.worst_ulps, p.stages_checked, h_err,
           naive - T);
    CHECK(off_t == 0);
    CHECK(off_lo == 0);
    CHECK(p.stages_checked == 4 * steps_rk4);
    CHECK(p.worst_ulps <= 1.0);
    CHECK(h_err <= 2e-11);
}

/* RK45 (fixed and adaptive sub-steps): the time at the end of every step is the exact sum
 * rounded, whatever the sub-steps summed to; varying dt too. */
static void rk45_clock_is_exact(void)
{
    static msd_model m;
    static msd_work w;
    msd_state s;
    base_only(&m, &s);
    for (int adaptive = 0; adaptive <= 1; ++adaptive) {
        msd_state y = s;
        const msd_step_options o = tu_rk45(adaptive, 1e-10, 64);
        const double dts[3] = {0.001, 0.0035, 0.0001};
        exact_dt e[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = split(dts[i]);
        }
        /* a common exponent: every dt is an integer number of 2^ex0 */
        const int ex0 = e[2].ex < e[0].ex ? (e[2].ex < e[1].ex ? e[2].ex : e[1].ex)
                                          : (e[0].ex < e[1].ex ? e[0].ex : e[1].ex);
        i128 units = 0;
        long off = 0;
        for (int k = 0; k < 30000; ++k) {
            const int i = k % 3;
            CHECK_STATUS(msd_step(&m, &y, NULL, dts[i], &o, &w, NULL), MSD_OK);
            units += (i128)e[i].mant << (e[i].ex - ex0);
            const double exact = to_double(units, ex0);
            off += fabs(y.t - exact) > 0.5 * ulp(exact);
        }
        printf("  RK45 %s: 30000 steps of 1, 3.5 and 0.1 ms to t = %.17g: t off the rounded "
               "exact sum in %ld steps\n",
               adaptive ? "adaptive" : "fixed", y.t, off);
        CHECK(off == 0);
    }
}

/* RK45 stage times (Dormand-Prince nodes 0, 1/5, 3/10, 4/5, 8/9, 1, 1) of fixed steps: each
 * rounded once from the exact start time plus c dt (c dt itself rounded), so within an ulp of
 * the exact k dt + c dt; the reference in 128-bit integers and long double. */
static const double DP_C[7] = {0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0};

typedef struct rk45_probe {
    exact_dt dt;
    long step;
    int stage;
    double worst_ulps;
    long checked;
} rk45_probe;

static int rk45_probe_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                            const double *Ja, msd_loads *l, void *user)
{
    (void)m;
    (void)r;
    (void)Ja;
    (void)l;
    rk45_probe *p = (rk45_probe *)user;
    const int node = p->stage; /* every msd_step evaluates its 7 stages */
    if (node < 7) {
        const i128 units = (i128)p->dt.mant * p->step;
        const long double start = ldexpl((long double)units, p->dt.ex);
        const long double exact = start + (long double)DP_C[node] * ldexpl((long double)p->dt.mant, p->dt.ex);
        const double e = (double)exact;
        const double err = e > 0.0 ? (double)fabsl((long double)s->t - exact) / ulp(e) : 0.0;
        p->worst_ulps = fmax(p->worst_ulps, err);
        p->checked += 1;
    }
    p->stage += 1;
    return 0;
}

static void rk45_stage_times_are_rounded_once(void)
{
    static msd_model m;
    static msd_work w;
    msd_state s;
    base_only(&m, &s);
    rk45_probe p;
    memset(&p, 0, sizeof(p));
    const double dt = 0.0035;
    p.dt = split(dt);
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = rk45_probe_loads;
    loads.user = &p;
    const msd_step_options o = tu_rk45(0, 0.0, 1);
    for (long k = 0; k < 20000; ++k) {
        p.step = k;
        p.stage = 0;
        CHECK_STATUS(msd_step(&m, &s, &loads, dt, &o, &w, NULL), MSD_OK);
    }
    printf("  RK45 fixed, 20000 steps of 3.5 ms: %ld stage times, worst %.2f ulp from the exact "
           "time\n",
           p.checked, p.worst_ulps);
    CHECK(p.checked == 7 * 20000);
    CHECK(p.worst_ulps <= 1.0);
}

/* t_lo is kept by the functions that return a changed state, zeroed by msd_state_set,
 * and a non-finite t_lo is rejected with the state untouched. */
static void remainder_is_kept_and_checked(void)
{
    static msd_model m;
    static msd_work w;
    msd_state s;
    base_only(&m, &s);
    CHECK(s.t_lo == 0.0);
    for (int k = 0; k < 10; ++k) {
        CHECK_STATUS(msd_step(&m, &s, NULL, 0.1, NULL, &w, NULL), MSD_OK);
    }
    CHECK(s.t_lo != 0.0); /* ten steps of 0.1 do not sum to 1 in doubles */
    const double lo = s.t_lo, t = s.t;
    msd_state c = s;
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_ORBIT), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_PAPER), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    msd_body more = m.base;
    more.mass *= 1.5;
    CHECK_STATUS(msd_change_body(&m, &c, 0, &more, MSD_CHANGE_KEEP_RATES), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    CHECK_STATUS(msd_change_body(&m, &c, 0, &more, MSD_CHANGE_KEEP_MOMENTA), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    msd_body part;
    memset(&part, 0, sizeof(part));
    part.mass = 10.0;
    part.com[0] = 1.0;
    part.inertia[0][0] = part.inertia[1][1] = part.inertia[2][2] = 1.0;
    const double v[3] = {0.1, 0.0, 0.0}, wv[3] = {0.0, 0.0, 0.01};
    CHECK_STATUS(msd_capture(&m, &c, 0, &part, v, wv), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    msd_body remaining = more; /* the body before the capture, the part leaving again */
    CHECK_STATUS(msd_release(&m, &c, 0, &remaining, &part, NULL, NULL), MSD_OK);
    CHECK(c.t == t && c.t_lo == lo);
    msd_state d;
    CHECK_STATUS(msd_derivatives(&m, &c, NULL, &w, &d), MSD_OK);
    CHECK(d.t == 1.0 && d.t_lo == 0.0);
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    for (int i = 0; i < 3; ++i) {
        msd_state b = c;
        b.t_lo = bad[i];
        const msd_state before = b;
        CHECK_STATUS(msd_step(&m, &b, NULL, 0.1, NULL, &w, NULL), MSD_ERR_NONFINITE);
        CHECK(memcmp(&b, &before, sizeof(b)) == 0);
        CHECK_STATUS(msd_derivatives(&m, &b, NULL, &w, &d), MSD_ERR_NONFINITE);
    }
}

/* A remainder above |t| 2^-53 (stale, or uninitialised in a program that fills the fields one
 * by one) is MSD_ERR_DT from every function taking a state, the state untouched; exactly half
 * an ulp, the most msd_step makes, is a valid remainder. An end time that overflows only once the
 * remainder is added is refused before any evaluation (*info untouched). */
static void remainder_out_of_range_is_refused(void)
{
    static msd_model m;
    static msd_work w;
    msd_state s;
    base_only(&m, &s);
    const double ts[4] = {100.0, 0.0, -3.5, 1e-300};
    for (int i = 0; i < 4; ++i) {
        const double t = ts[i], half = 0.5 * (nextafter(fabs(t), INFINITY) - fabs(t));
        msd_state b = s;
        b.t = t;
        b.t_lo = t == 0.0 ? 1e-300 : nextafter(fabs(t) * 0x1p-53, INFINITY);
        const msd_state before = b;
        msd_state d;
        msd_rates r;
        CHECK_STATUS(msd_step(&m, &b, NULL, 0.1, NULL, &w, NULL), MSD_ERR_DT);
        CHECK_STATUS(msd_derivatives(&m, &b, NULL, &w, &d), MSD_ERR_DT);
        CHECK_STATUS(msd_rates_get(&m, &b, &w, &r), MSD_ERR_DT);
        CHECK_STATUS(msd_state_convert(&m, &b, MSD_FORM_ORBIT), MSD_ERR_DT);
        CHECK(memcmp(&b, &before, sizeof(b)) == 0);
        if (t != 0.0) {
            b.t_lo = -half; /* exactly half an ulp: valid */
            CHECK_STATUS(msd_step(&m, &b, NULL, 0.1, NULL, &w, NULL), MSD_OK);
        }
    }
    /* the reviewer's case: t = DBL_MAX - 1 ulp, dt = 2^971 + 2^970 - 2^919, t_lo = 2^920 */
    msd_state b = s;
    b.t = nextafter(INFINITY, 0.0);
    b.t = nextafter(b.t, 0.0);
    b.t_lo = ldexp(1.0, 920);
    const double dt = ldexp(1.0, 971) + ldexp(1.0, 970) - ldexp(1.0, 919);
    const msd_state before = b;
    msd_step_info info;
    memset(&info, 0x5a, sizeof(info));
    const msd_step_info info_before = info;
    CHECK_STATUS(msd_step(&m, &b, NULL, dt, NULL, &w, &info), MSD_ERR_NONFINITE);
    CHECK(memcmp(&b, &before, sizeof(b)) == 0);
    CHECK(memcmp(&info, &info_before, sizeof(info)) == 0);
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        steps_rk4 = strtol(argv[1], NULL, 10);
        if (steps_rk4 < 1 || steps_rk4 > 100000000L) {
            fprintf(stderr, "system_clock: steps must be 1..1e8, got %s\n", argv[1]);
            return 2;
        }
    }
    RUN(rk4_clock_is_exact_over_many_steps);
    RUN(rk45_clock_is_exact);
    RUN(rk45_stage_times_are_rounded_once);
    RUN(remainder_is_kept_and_checked);
    RUN(remainder_out_of_range_is_refused);
    return TU_RESULT();
}
