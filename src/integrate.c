/* integrate.c - msd_step: classic RK4 and the Dormand-Prince RK5(4) pair with an optional
 * adaptive sub-stepping inside dt under a hard cap (bounded cost per call). */
#include "msd_internal.h"

#include <stddef.h>
#include <string.h>

/* The integrated fields of msd_state; Ha and theta have n entries each. */
typedef struct field {
    size_t offset;
    int fixed_len; /* > 0: fixed length; 0: n entries; -1: one per wheel */
} field;

static const field FIELDS[] = {
    {offsetof(msd_state, t), 1},          {offsetof(msd_state, P0), 3},
    {offsetof(msd_state, H0), 3},         {offsetof(msd_state, Ha), 0},
    {offsetof(msd_state, r_inertial), 3}, {offsetof(msd_state, q_base), 4},
    {offsetof(msd_state, theta), 0},      {offsetof(msd_state, hw), -1},
};
#define FIELD_COUNT ((int)(sizeof(FIELDS) / sizeof(FIELDS[0])))

static double *field_ptr(msd_state *s, int f)
{
    return (double *)(void *)((char *)s + FIELDS[f].offset);
}

static const double *field_cptr(const msd_state *s, int f)
{
    return (const double *)(const void *)((const char *)s + FIELDS[f].offset);
}

static int field_len(int f, int n, int wheels)
{
    return FIELDS[f].fixed_len > 0 ? FIELDS[f].fixed_len : (FIELDS[f].fixed_len == 0 ? n : wheels);
}

/* out = y + h sum_j c[j] k[j] over every integrated field (out may alias y), but the time:
 * out.t = t + (t_lo + node h) with the stage's exact node (the rounded sum of the c[j] can be
 * an ulp or two off it: Dormand-Prince's b sum to 1 - 2u), rounded once, and out.t_lo = 0 (a
 * stage state's t is its time). Returns whether every field written is finite (a trial stage
 * that overflowed is not evaluated: the load callback never sees a state that is not
 * finite). */
static int state_combine(const msd_model *m, msd_state *out, const msd_state *y, double h,
                         const double *c, const msd_state *k, int count, double node)
{
    out->t = y->t + (y->t_lo + h * node);
    out->t_lo = 0.0;
    int finite = isfinite(out->t) != 0;
    for (int f = 1; f < FIELD_COUNT; ++f) { /* FIELDS[0] is the time */
        const int len = field_len(f, m->n, m->n_wheels);
        const double *yf = field_cptr(y, f);
        double *of = field_ptr(out, f);
        for (int i = 0; i < len; ++i) {
            double acc = 0.0;
            for (int j = 0; j < count; ++j) {
                if (c[j] != 0.0) {
                    acc = acc + c[j] * field_cptr(&k[j], f)[i];
                }
            }
            of[i] = yf[i] + h * acc;
            finite &= isfinite(of[i]) != 0;
        }
    }
    return finite;
}

/* The time after a step, t + t_lo + dt, as a rounded sum and its remainder (Knuth's TwoSum of
 * t and dt, the old remainder added to the new, then renormalised; Higham, "Accuracy and
 * Stability of Numerical Algorithms", 4.3). */
static void clock_advance(const msd_state *s, double dt, double *t, double *t_lo)
{
    const double sum = s->t + dt;
    const double bt = sum - s->t;
    const double err = (s->t - (sum - bt)) + (dt - bt);
    const double lo = err + s->t_lo;
    *t = sum + lo;
    *t_lo = lo - (*t - sum);
}

/* One evaluation at a stage state: MSD_ERR_NONFINITE without evaluating when the stage state
 * is not finite (as state_combine found); *evals counts the evaluations made. */
static msd_status stage_eval(const msd_model *m, const msd_state *ys, int finite,
                             const msd_loads *loads, msd_work *w, msd_state *k, int *evals)
{
    if (!finite) {
        return MSD_ERR_NONFINITE;
    }
    *evals += 1;
    return msd_eval(m, ys, loads, w, k);
}

/* The stage states of a step, kept for its Jacobians (msd_step_jacobians): trace[s] = the
 * state stage s is evaluated at; NULL in msd_step. */
static void trace_stage(msd_state *trace, int stage, const msd_state *ys)
{
    if (trace != NULL) {
        trace[stage] = *ys;
    }
}

/* ---- RK4 ---- */

static const double RK4_FINAL[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};

static msd_status step_rk4(const msd_model *m, const msd_state *y, const msd_loads *loads,
                           double h, msd_work *w, msd_state *out, int *evals, msd_state *trace)
{
    static const double HALF[1] = {0.5}, ONE[1] = {1.0};
    msd_state k[4], ys = *y; /* entries past n stay as in y */
    msd_status st = stage_eval(m, y, 1, loads, w, &k[0], evals); /* y is checked finite */
    if (st == MSD_OK) {
        const int finite = state_combine(m, &ys, y, h, HALF, &k[0], 1, 0.5);
        trace_stage(trace, 1, &ys);
        st = stage_eval(m, &ys, finite, loads, w, &k[1], evals);
    }
    if (st == MSD_OK) {
        const int finite = state_combine(m, &ys, y, h, HALF, &k[1], 1, 0.5);
        trace_stage(trace, 2, &ys);
        st = stage_eval(m, &ys, finite, loads, w, &k[2], evals);
    }
    if (st == MSD_OK) {
        const int finite = state_combine(m, &ys, y, h, ONE, &k[2], 1, 1.0);
        trace_stage(trace, 3, &ys);
        st = stage_eval(m, &ys, finite, loads, w, &k[3], evals);
    }
    if (st == MSD_OK) {
        *out = *y;
        (void)state_combine(m, out, y, h, RK4_FINAL, k, 4, 1.0); /* checked by the caller */
    }
    return st;
}

/* ---- Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett, Wanner, table 5.2) ---- */

static const double DP_A[7][6] = {
    {0.0},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
};
/* the nodes c_s: the stage times' fractions of the step (the row sums of DP_A, exactly) */
static const double DP_NODE[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
/* error weights b5 - b4 (b5 is the last row of A: first same as last) */
static const double DP_E[7] = {71.0 / 57600.0,      0.0,         -71.0 / 16695.0, 71.0 / 1920.0,
                               -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};

/* The tableau of a fixed step (msd_internal.h) */
int msd_step_tableau(msd_method method, double a[7][6], double b[7])
{
    memset(a, 0, sizeof(double) * 7 * 6);
    memset(b, 0, sizeof(double) * 7);
    if (method == MSD_RK4) {
        a[1][0] = 0.5;
        a[2][1] = 0.5;
        a[3][2] = 1.0;
        memcpy(b, RK4_FINAL, sizeof(RK4_FINAL));
        return 4;
    }
    memcpy(a, DP_A, sizeof(double) * 6 * 6);
    memcpy(b, DP_A[6], sizeof(double) * 6);
    return 6;
}

/* One DP trial of size h from y with k[0] = f(y) given. Fills k[1..6] (k[6] = f(y_new)),
 * *out = y_new (5th order) and *err = local error estimate (4th vs 5th order); *evals counts
 * the evaluations made. MSD_ERR_NONFINITE when the trial overflowed (a stage state, a stage
 * derivative or the error estimate not finite): it stops at the first such stage. */
static msd_status step_dp(const msd_model *m, const msd_state *y, const msd_loads *loads,
                          double h, msd_work *w, msd_state k[7], msd_state *out, msd_state *err,
                          int *evals, msd_state *trace)
{
    msd_state ys = *y; /* entries past n stay as in y */
    msd_status st = MSD_OK;
    for (int s = 1; s < 7 && st == MSD_OK; ++s) {
        const int finite = state_combine(m, &ys, y, h, DP_A[s], k, s, DP_NODE[s]);
        trace_stage(trace, s, &ys);
        st = stage_eval(m, &ys, finite, loads, w, &k[s], evals);
    }
    if (st == MSD_OK) {
        *out = ys;
        /* err = h sum e_j k_j: the combination with a zero base state */
        msd_state zero;
        memset(&zero, 0, sizeof(zero));
        *err = zero;
        if (!state_combine(m, err, &zero, h, DP_E, k, 7, 0.0)) {
            st = MSD_ERR_NONFINITE;
        }
    }
    return st;
}

/* RMS norm of err scaled by tol (1 + max(|y|, |y_new|)), and the largest |err| component.
 * The time field is not part of it. */
static double error_norm(const msd_model *m, const msd_state *y, const msd_state *yn, const msd_state *err,
                         double tol, double *err_max)
{
    double sum = 0.0, emax = 0.0;
    int count = 0;
    for (int f = 1; f < FIELD_COUNT; ++f) {
        const int len = field_len(f, m->n, m->n_wheels);
        for (int i = 0; i < len; ++i) {
            const double e = fabs(field_cptr(err, f)[i]);
            const double scale = tol * (1.0 + fmax(fabs(field_cptr(y, f)[i]),
                                                   fabs(field_cptr(yn, f)[i])));
            /* capped so that a tiny tol cannot overflow the sum: the norm is just "huge" */
            const double ratio = fmin(e / scale, 1e100);
            sum += ratio * ratio;
            emax = fmax(emax, e);
            ++count;
        }
    }
    *err_max = emax;
    return sqrt(sum / count);
}

/* Step-size factor from a scaled error norm (order 5 error of the 4th-order estimate). */
static double step_factor(double e)
{
    if (e <= 0.0) {
        return 5.0;
    }
    const double fac = 0.9 * pow(e, -0.2);
    return fmin(5.0, fmax(0.2, fac));
}

/* Adaptive sub-stepping inside dt under the cap (bounded cost: every attempt is one trial of at
 * most 6 evaluations). A trial above tolerance is rejected and retried smaller; so is a trial
 * that overflowed (MSD_ERR_NONFINITE from step_dp), shrunk by the smallest factor (0.2) but
 * never below remaining / (attempts left): the step that still reaches dt within the cap. A
 * trial that overflows at or below that step (the last attempt, which must reach dt, included)
 * fails the call: no step the cap allows can do better. Any other failure (the evaluation at
 * y0, a singular mass matrix, a failing callback) fails the call at once. */
static msd_status step_rk45(const msd_model *m, const msd_state *y0, const msd_loads *loads,
                            double dt, const msd_step_options *o, msd_work *w, msd_state *out,
                            msd_step_info *info, msd_state *trace)
{
    msd_state k[7], y = *y0, yn, err;
    const double tol = o->tol > 0.0 ? o->tol : 1.0;
    const int cap = o->adaptive ? (o->max_substeps > 0 ? o->max_substeps
                                                        : MSD_DEFAULT_MAX_SUBSTEPS)
                                : 1;
    msd_status st = stage_eval(m, &y, 1, loads, w, &k[0], &info->evaluations); /* checked */
    double done = 0.0, h = dt;
    for (int attempt = 0; attempt < cap && st == MSD_OK; ++attempt) {
        const double remaining = dt - done;
        const int last = attempt == cap - 1;
        /* the last allowed attempt, or a step that nearly reaches the end, ends exactly at dt */
        if (last || h >= remaining * (1.0 - 1e-12)) {
            h = remaining;
        }
        st = step_dp(m, &y, loads, h, w, k, &yn, &err, &info->evaluations, trace);
        if (st == MSD_ERR_NONFINITE && o->adaptive) {
            if (h <= remaining / (double)(cap - attempt)) {
                info->cap_hit = 1; /* no smaller step can reach dt within the cap */
                break;
            }
            st = MSD_OK;
            info->rejected += 1;
            h = fmax(0.2 * h, remaining / (double)(cap - attempt - 1));
            continue;
        }
        if (st != MSD_OK) {
            break;
        }
        double emax;
        const double e = error_norm(m, &y, &yn, &err, tol, &emax);
        if (e <= 1.0 || last || !o->adaptive) {
            info->cap_hit = o->adaptive && e > 1.0;
            info->err_norm = fmax(info->err_norm, e);
            info->err_max = fmax(info->err_max, emax);
            info->substeps += 1;
            y = yn;
            k[0] = k[6]; /* first same as last */
            done += h;
            if (h == remaining) {
                break;
            }
        } else {
            info->rejected += 1;
        }
        h *= step_factor(e);
    }
    *out = y;
    return st;
}

msd_step_options msd_step_options_default(void)
{
    msd_step_options o;
    memset(&o, 0, sizeof(o));
    o.method = MSD_RK4;
    o.adaptive = 0;
    o.tol = 1e-9;
    o.max_substeps = MSD_DEFAULT_MAX_SUBSTEPS;
    return o;
}

static msd_status check_options(const msd_step_options *o)
{
    if (o->method != MSD_RK4 && o->method != MSD_RK45) {
        return MSD_ERR_OPTION;
    }
    if (o->adaptive != 0 && o->adaptive != 1) {
        return MSD_ERR_OPTION;
    }
    if (!isfinite(o->tol) || o->tol < 0.0 || o->tol >= 1.0) {
        return MSD_ERR_OPTION;
    }
    if (o->method == MSD_RK45 && o->adaptive && !(o->tol > 0.0)) {
        return MSD_ERR_OPTION;
    }
    if (o->max_substeps < 0 || o->max_substeps > MSD_MAX_SUBSTEPS_LIMIT) {
        return MSD_ERR_OPTION;
    }
    return MSD_OK;
}

/* msd_step with its stage states kept (src/msd_internal.h) */
msd_status msd_step_traced(const msd_model *model, msd_state *state, const msd_loads *loads,
                           double dt, const msd_step_options *opts, msd_work *work,
                           msd_step_info *info, msd_state *trace)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (work == NULL) {
        return MSD_ERR_NULL;
    }
    if (msd_overlaps_work(work, model, sizeof(*model)) ||
        msd_overlaps_work(work, state, sizeof(*state)) ||
        msd_overlaps_work(work, loads, sizeof(*loads)) ||
        msd_overlaps_work(work, opts, sizeof(*opts)) ||
        msd_overlaps_work(work, info, sizeof(*info))) {
        return MSD_ERR_ALIAS;
    }
    st = msd_check_state(model, state);
    if (st != MSD_OK) {
        return st;
    }
    if (!isfinite(dt) || !(dt > 0.0)) {
        return MSD_ERR_DT;
    }
    double t_end, t_end_lo; /* formed once, before any evaluation */
    clock_advance(state, dt, &t_end, &t_end_lo);
    if (!isfinite(t_end) || !isfinite(t_end_lo)) {
        return MSD_ERR_NONFINITE; /* the end time overflows: no evaluation spent on it */
    }
    const msd_step_options o = opts != NULL ? *opts : msd_step_options_default();
    st = check_options(&o);
    if (st != MSD_OK) {
        return st;
    }
    /* from here on *info says what the call spent, whether it succeeds or fails */
    msd_step_info inf;
    memset(&inf, 0, sizeof(inf));
    msd_state out;
    if (trace != NULL) {
        trace[0] = *state;
    }
    if (o.method == MSD_RK4) {
        st = step_rk4(model, state, loads, dt, work, &out, &inf.evaluations, trace);
        inf.substeps = st == MSD_OK ? 1 : 0;
        if (st == MSD_OK && trace != NULL) {
            trace[4] = out;
        }
    } else {
        st = step_rk45(model, state, loads, dt, &o, work, &out, &inf, o.adaptive ? NULL : trace);
    }
    if (st == MSD_OK) {
        q4_normalise(out.q_base, out.q_base);
        out.t = t_end; /* exactly, whatever the sub-steps summed to */
        out.t_lo = t_end_lo;
        st = msd_check_state(model, &out);
    }
    if (info != NULL) {
        *info = inf;
    }
    if (st != MSD_OK) {
        return st;
    }
    *state = out;
    return MSD_OK;
}

msd_status msd_step(const msd_model *model, msd_state *state, const msd_loads *loads, double dt,
                    const msd_step_options *opts, msd_work *work, msd_step_info *info)
{
    return msd_step_traced(model, state, loads, dt, opts, work, info, NULL);
}
