/* test_bad_input_step.c - bad input to msd_step, the loads and the evaluation: time steps
 * and options out of range (and the extremes in range), end times that overflow, failing
 * callbacks, non-finite loads, load body indices and vectors, moments that overflow, singular
 * mass matrices (and a tiny end link that is not singular); each with its status, the state
 * and loads untouched and what the call spent reported.  Outputs are
 * pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and compared with memcmp. At
 * the end a markdown table of every class tried and the status it got is printed to stdout
 * (support/test_bad_input.h). */
#include "test_bad_input.h"

/* ---- time step and options ---- */

/* msd_step on a copy of *s that fails (or not) after evaluating: the state, model, loads and
 * options untouched on error, the info written with what was spent (returned in *spent). */
static void try_step_spent(const char *cls, const msd_model *m, const msd_state *s,
                           const msd_loads *ld, double dt, const msd_step_options *o,
                           msd_status want, msd_step_info *spent)
{
    msd_state st;
    memcpy(&st, s, sizeof(st));
    static msd_work w;
    msd_step_info info;
    fill(&info, sizeof(info));
    guards g = {0};
    g_add(&g, &st, sizeof(st), "the state");
    g_add(&g, m, sizeof(*m), "the model");
    g_add(&g, ld, sizeof(*ld), "the loads (const input)");
    g_add(&g, o, sizeof(*o), "the options (const input)");
    const msd_status got = msd_step(m, &st, ld, dt, o, &w, &info);
    EXPECT(cls, "msd_step", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_step");
    check_spent(cls, &info, o);
    *spent = info;
}

/* msd_step on a copy of *s that fails in its argument checks: nothing is touched, the info
 * included (no evaluation was made). */
static void try_step(const char *cls, const msd_model *m, const msd_state *s,
                     const msd_loads *ld, double dt, const msd_step_options *o, msd_status want)
{
    msd_state st;
    memcpy(&st, s, sizeof(st));
    static msd_work w;
    msd_step_info info;
    fill(&info, sizeof(info));
    guards g = {0};
    g_add(&g, &st, sizeof(st), "the state");
    g_add(&g, &info, sizeof(info), "the step info");
    g_add(&g, m, sizeof(*m), "the model");
    g_add(&g, ld, sizeof(*ld), "the loads (const input)");
    g_add(&g, o, sizeof(*o), "the options (const input)");
    const msd_status got = msd_step(m, &st, ld, dt, o, &w, &info);
    EXPECT(cls, "msd_step", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_step");
}

static void bad_time_step_is_rejected_and_state_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    const double bad[] = {0.0, -0.0, -1e-3, -DBL_MIN, NAN, -NAN, INFINITY, -INFINITY};
    msd_step_options o4 = msd_step_options_default(), o45 = rk45_adaptive(), o45f = o45;
    o45f.adaptive = 0;
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        const char *cls = "dt = 0, -0.0, negative, NaN, Inf";
        try_step(cls, &m, &s, NULL, bad[i], &o4, MSD_ERR_DT);
        try_step(cls, &m, &s, NULL, bad[i], NULL, MSD_ERR_DT);
        try_step(cls, &m, &s, NULL, bad[i], &o45, MSD_ERR_DT);
        try_step(cls, &m, &s, NULL, bad[i], &o45f, MSD_ERR_DT);
    }
    try_step("dt = DBL_TRUE_MIN or 1e-300 (valid)", &m, &s, NULL, DBL_TRUE_MIN, &o4, MSD_OK);
    try_step("dt = DBL_TRUE_MIN or 1e-300 (valid)", &m, &s, NULL, 1e-300, &o45, MSD_OK);
}

static void step_options_out_of_range_are_rejected_and_state_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    msd_step_options o;

    o = msd_step_options_default();
    o.method = (msd_method)7;
    try_step("method 7 or -1", &m, &s, NULL, 0.01, &o, MSD_ERR_OPTION);
    o.method = (msd_method)-1;
    try_step("method 7 or -1", &m, &s, NULL, 0.01, &o, MSD_ERR_OPTION);

    o = rk45_adaptive();
    o.adaptive = 2;
    try_step("adaptive 2 or -1", &m, &s, NULL, 0.01, &o, MSD_ERR_OPTION);
    o.adaptive = -1;
    try_step("adaptive 2 or -1", &m, &s, NULL, 0.01, &o, MSD_ERR_OPTION);

    const double bad_tol[] = {-1e-9, -1.0, NAN, 1.0, 2.0, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof(bad_tol) / sizeof(bad_tol[0]); ++i) {
        o = rk45_adaptive();
        o.tol = bad_tol[i];
        try_step("tol negative, NaN, Inf or >= 1 (RK45 adaptive)", &m, &s, NULL, 0.01, &o,
                 MSD_ERR_OPTION);
    }
    o = rk45_adaptive();
    o.tol = 0.0;
    try_step("tol 0 with adaptive RK45", &m, &s, NULL, 0.01, &o, MSD_ERR_OPTION);

    o = rk45_adaptive();
    o.max_substeps = -1;
    try_step("max_substeps -1 or MSD_MAX_SUBSTEPS_LIMIT+1", &m, &s, NULL, 0.01, &o,
             MSD_ERR_OPTION);
    o.max_substeps = MSD_MAX_SUBSTEPS_LIMIT + 1;
    try_step("max_substeps -1 or MSD_MAX_SUBSTEPS_LIMIT+1", &m, &s, NULL, 0.01, &o,
             MSD_ERR_OPTION);
    o.max_substeps = INT_MIN;
    try_step("max_substeps -1 or MSD_MAX_SUBSTEPS_LIMIT+1", &m, &s, NULL, 0.01, &o,
             MSD_ERR_OPTION);
}

static void step_options_in_range_are_accepted(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    msd_step_options o;
    const char *cls = "options in range (valid)";

    memset(&o, 0, sizeof(o)); /* zero-initialised: RK4 */
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o.method = MSD_RK45; /* fixed-step RK45 ignores tol = 0 */
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o = rk45_adaptive();
    o.max_substeps = 0;
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o.max_substeps = 1;
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o.max_substeps = MSD_MAX_SUBSTEPS_LIMIT;
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o.tol = 0.999;
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
    o.tol = 1e-14;
    o.max_substeps = 3;
    try_step(cls, &m, &s, NULL, 0.01, &o, MSD_OK);
}

/* tol is valid anywhere in (0, 1), and "the last allowed attempt ... is accepted whatever its
 * error": a tolerance so tight that the scaled error norm is huge must still give MSD_OK at
 * the cap, with cap_hit set, not an overflow to MSD_ERR_NONFINITE. */
static void adaptive_rk45_with_tiny_tolerance_is_accepted_at_the_cap(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    const double tols[] = {1e-20, 1e-100, 1e-200, 1e-300, DBL_MIN};
    for (size_t i = 0; i < sizeof(tols) / sizeof(tols[0]); ++i) {
        msd_step_options o = rk45_adaptive();
        o.tol = tols[i];
        o.max_substeps = 3;
        msd_state st = s;
        static msd_work w;
        msd_step_info info;
        memset(&info, 0, sizeof(info));
        char cls[96];
        snprintf(cls, sizeof(cls), "adaptive RK45 tol %.3g, max_substeps 3 (valid, cap hit)",
                 tols[i]);
        EXPECT(cls, "msd_step", msd_step(&m, &st, NULL, 0.01, &o, &w, &info), MSD_OK);
        CHECK(info.cap_hit == 1);
        CHECK(st.t == s.t + 0.01);
    }
}

static void step_whose_time_overflows_is_rejected_and_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    s.t = DBL_MAX;
    try_step("t + dt overflows (t = DBL_MAX, dt = DBL_MAX)", &m, &s, NULL, DBL_MAX, NULL,
             MSD_ERR_NONFINITE);
}

/* ---- callbacks and loads ---- */

typedef struct cb_ctl {
    int calls;
    int fail_at;   /* fail on this call (1-based), 0 = never */
    int nan_at;    /* add a NaN force on this call, 0 = never */
    int ret;       /* value returned on failure */
} cb_ctl;

static int cb_ctl_fn(const msd_model *model, const msd_state *state, const msd_rates *rates,
                     const double *Ja, msd_loads *loads, void *user)
{
    (void)Ja;
    (void)model;
    (void)state;
    (void)rates;
    cb_ctl *c = (cb_ctl *)user;
    ++c->calls;
    if (c->nan_at > 0 && c->calls >= c->nan_at) {
        loads->force[0][1] += NAN;
    }
    loads->u[0] += 0.1;
    return c->fail_at > 0 && c->calls >= c->fail_at ? c->ret : 0;
}

/* The step options of the callback tests, and the evaluations a clean step makes with each. */
#define CB_OPTS 4
static void cb_options(msd_step_options o[CB_OPTS], double dt[CB_OPTS])
{
    o[0] = msd_step_options_default();
    dt[0] = 0.01;
    o[1] = rk45_adaptive();
    o[1].adaptive = 0;
    dt[1] = 0.01;
    o[2] = rk45_adaptive();
    dt[2] = 0.01;
    o[3] = rk45_adaptive(); /* several accepted (and rejected) sub-steps */
    o[3].tol = 1e-12;
    o[3].max_substeps = 100;
    dt[3] = 0.5;
}

static int clean_evaluations(const msd_model *m, const msd_state *s, const msd_step_options *o,
                             double dt, int *substeps)
{
    cb_ctl c = {0, 0, 0, 0};
    msd_loads ld;
    std_loads(m, &ld);
    ld.callback = cb_ctl_fn;
    ld.user = &c;
    msd_state st = *s;
    static msd_work w;
    msd_step_info info;
    memset(&info, 0, sizeof(info));
    CHECK_STATUS(msd_step(m, &st, &ld, dt, o, &w, &info), MSD_OK);
    CHECK(c.calls == info.evaluations);
    *substeps = info.substeps;
    return info.evaluations;
}

/* After a failed step, the info's evaluations are the load callback's calls (every
 * evaluation of these steps reaches the callback): recorded in the table. */
static void record_spent(int calls, const msd_step_info *spent)
{
    const int ok = calls == spent->evaluations;
    CHECK_MSG(ok, "%d callback calls, info says %d evaluations", calls, spent->evaluations);
    record_text("the step info after a failed evaluation (callback fails or adds a NaN)",
                "msd_step", "evaluations = callback calls", ok ? "as expected" : "NO", ok);
}

static void failing_load_callback_aborts_with_callback_status_and_state_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    msd_step_options o[CB_OPTS];
    double dt[CB_OPTS];
    cb_options(o, dt);
    const char *cls = "load callback returns nonzero (at the first, a middle or the last stage)";
    const int rets[] = {1, -1, 42, INT_MIN};
    for (int i = 0; i < CB_OPTS; ++i) {
        int substeps = 0;
        const int evals = clean_evaluations(&m, &s, &o[i], dt[i], &substeps);
        if (i == 3) {
            CHECK(substeps >= 2);
        }
        const int fail_at[4] = {1, 2, (evals + 1) / 2, evals};
        for (int f = 0; f < 4; ++f) {
            for (size_t j = 0; j < sizeof(rets) / sizeof(rets[0]); ++j) {
                cb_ctl c = {0, fail_at[f], 0, rets[j]};
                msd_loads ld;
                std_loads(&m, &ld);
                ld.callback = cb_ctl_fn;
                ld.user = &c;
                msd_step_info spent;
                try_step_spent(cls, &m, &s, &ld, dt[i], &o[i], MSD_ERR_CALLBACK, &spent);
                record_spent(c.calls, &spent);
                if (i == 0 && fail_at[f] == 1) {
                    c.calls = 0;
                    try_state_fn(F_DERIV, cls, &m, &s, &ld, MSD_ERR_CALLBACK);
                }
            }
        }
    }
}

static void nonfinite_loads_make_evaluation_nonfinite_and_state_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    msd_step_options o4 = msd_step_options_default(), o45 = rk45_adaptive();
    for (int v = 0; v < 3; ++v) {
        for (int body = 0; body <= NL; ++body) {
            msd_loads ld;
            std_loads(&m, &ld);
            ld.force[body][body % 3] = NONFINITE[v];
            const char *cls = "NaN/Inf in loads (force, moment or u)";
            msd_step_info spent;
            try_state_fn(F_DERIV, cls, &m, &s, &ld, MSD_ERR_NONFINITE);
            try_step_spent(cls, &m, &s, &ld, 0.01, &o4, MSD_ERR_NONFINITE, &spent);
            CHECK(spent.evaluations == 1); /* the derivative at the state itself */
            try_step_spent(cls, &m, &s, &ld, 0.01, &o45, MSD_ERR_NONFINITE, &spent);
            CHECK(spent.evaluations == 1);
            std_loads(&m, &ld);
            ld.moment[body][(body + 1) % 3] = NONFINITE[v];
            try_state_fn(F_DERIV, cls, &m, &s, &ld, MSD_ERR_NONFINITE);
            try_step_spent(cls, &m, &s, &ld, 0.01, &o4, MSD_ERR_NONFINITE, &spent);
            try_step_spent(cls, &m, &s, &ld, 0.01, &o45, MSD_ERR_NONFINITE, &spent);
            if (body < NL) {
                std_loads(&m, &ld);
                ld.u[body] = NONFINITE[v];
                try_state_fn(F_DERIV, cls, &m, &s, &ld, MSD_ERR_NONFINITE);
                try_step_spent(cls, &m, &s, &ld, 0.01, &o4, MSD_ERR_NONFINITE, &spent);
                try_step_spent(cls, &m, &s, &ld, 0.01, &o45, MSD_ERR_NONFINITE, &spent);
            }
        }
    }
    /* a callback that adds a NaN force, from the first, a middle or the last stage on */
    msd_step_options o[CB_OPTS];
    double dt[CB_OPTS];
    cb_options(o, dt);
    const char *cls = "load callback adds a NaN force (at the first, a middle or the last stage)";
    for (int i = 0; i < CB_OPTS; ++i) {
        int substeps = 0;
        const int evals = clean_evaluations(&m, &s, &o[i], dt[i], &substeps);
        const int nan_at[4] = {1, 2, (evals + 1) / 2, evals};
        for (int f = 0; f < 4; ++f) {
            cb_ctl c = {0, 0, nan_at[f], 0};
            msd_loads ld;
            std_loads(&m, &ld);
            ld.callback = cb_ctl_fn;
            ld.user = &c;
            msd_step_info spent;
            try_step_spent(cls, &m, &s, &ld, dt[i], &o[i], MSD_ERR_NONFINITE, &spent);
            record_spent(c.calls, &spent);
            if (i == 0 && nan_at[f] == 1) {
                c.calls = 0;
                try_state_fn(F_DERIV, cls, &m, &s, &ld, MSD_ERR_NONFINITE);
            }
        }
    }
    /* loads past n are not used */
    msd_loads ld;
    std_loads(&m, &ld);
    ld.force[NL + 1][0] = NAN;
    ld.u[NL] = NAN;
    try_state_fn(F_DERIV, "NaN in loads past n (valid)", &m, &s, &ld, MSD_OK);
    try_step("NaN in loads past n (valid)", &m, &s, &ld, 0.01, &o4, MSD_OK);
}

static void try_add(const char *cls, const char *fn, msd_loads *ld, const msd_model *m, int body,
                    const double *pt, const double *f, msd_status want)
{
    guards g = {0};
    g_add(&g, ld, sizeof(*ld), "the loads");
    g_add(&g, m, sizeof(*m), "the model");
    const msd_status got = pt != NULL ? msd_loads_add_force(ld, m, body, pt, f)
                                      : msd_loads_add_couple(ld, m, body, f);
    EXPECT(cls, fn, got, want);
    G_DONE(&g, got != MSD_OK, cls, fn);
}

static void load_body_index_out_of_range_is_rejected_and_loads_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_loads ld;
    std_loads(&m, &ld);
    const double pt[3] = {0.1, 0.2, 0.3}, f[3] = {1.0, 2.0, 3.0};
    const int bad[] = {-1, NL + 1, MSD_MAX_LINKS + 1, INT_MIN, INT_MAX};
    const char *cls = "load body index -1, n+1, MSD_MAX_LINKS+1, INT_MIN, INT_MAX";
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        try_add(cls, "msd_loads_add_force", &ld, &m, bad[i], pt, f, MSD_ERR_LINK_COUNT);
        try_add(cls, "msd_loads_add_couple", &ld, &m, bad[i], NULL, f, MSD_ERR_LINK_COUNT);
    }
    const char *cls_ok = "load body index 0 and n (valid)";
    try_add(cls_ok, "msd_loads_add_force", &ld, &m, 0, pt, f, MSD_OK);
    try_add(cls_ok, "msd_loads_add_force", &ld, &m, NL, pt, f, MSD_OK);
    try_add(cls_ok, "msd_loads_add_couple", &ld, &m, 0, NULL, f, MSD_OK);
    try_add(cls_ok, "msd_loads_add_couple", &ld, &m, NL, NULL, f, MSD_OK);
}

static void nonfinite_load_vectors_are_rejected_and_loads_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_loads ld;
    std_loads(&m, &ld);
    const char *cls = "NaN/Inf load point, force or couple";
    for (int v = 0; v < 3; ++v) {
        for (int i = 0; i < 3; ++i) {
            double pt[3] = {0.1, 0.2, 0.3}, f[3] = {1.0, 2.0, 3.0};
            pt[i] = NONFINITE[v];
            try_add(cls, "msd_loads_add_force", &ld, &m, 1, pt, f, MSD_ERR_NONFINITE);
            pt[i] = 0.5;
            f[i] = NONFINITE[v];
            try_add(cls, "msd_loads_add_force", &ld, &m, 1, pt, f, MSD_ERR_NONFINITE);
            try_add(cls, "msd_loads_add_couple", &ld, &m, 1, NULL, f, MSD_ERR_NONFINITE);
        }
    }
}

/* MSD_ERR_NONFINITE covers NaN or Inf "produced by the evaluation"; on error the outputs are
 * untouched. Finite point and force whose moment overflows must not store Inf in the loads. */
static void load_force_whose_moment_overflows_is_rejected_and_loads_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_loads ld;
    std_loads(&m, &ld);
    const char *cls = "finite load whose moment or running sum overflows";
    const double pt[3] = {1e200, 0.0, 0.0}, f[3] = {0.0, 1e200, 0.0};
    try_add(cls, "msd_loads_add_force", &ld, &m, 1, pt, f, MSD_ERR_NONFINITE);
    CHECK(isfinite(ld.moment[1][2]));
    /* each addition finite, their sum not */
    const double o[3] = {0.0, 0.0, 0.0}, big[3] = {DBL_MAX, 0.0, 0.0};
    std_loads(&m, &ld);
    const char *cls_ok = "a first DBL_MAX force or couple (valid)";
    try_add(cls_ok, "msd_loads_add_force", &ld, &m, 2, o, big, MSD_OK);
    try_add(cls, "msd_loads_add_force", &ld, &m, 2, o, big, MSD_ERR_NONFINITE);
    CHECK(ld.force[2][0] == DBL_MAX);
    try_add(cls_ok, "msd_loads_add_couple", &ld, &m, 2, NULL, big, MSD_OK);
    try_add(cls, "msd_loads_add_couple", &ld, &m, 2, NULL, big, MSD_ERR_NONFINITE);
    CHECK(isfinite(ld.moment[2][0]));
}

/* ---- singular mass matrix ---- */

/* Base, a link of mass 1e-300 kg and inertia 1e-300 kg m^2, and a normal link attached at the
 * same joint point with the same axis: rotating joint 1 by +w and joint 2 by -w moves only
 * the tiny link, so M has an eigenvalue ~1e-300 against entries ~1: singular to working
 * precision. */
static void singular_bodies(msd_body *base, msd_link links[2])
{
    memset(base, 0, sizeof(*base));
    memset(links, 0, 2 * sizeof(*links));
    base->mass = 100.0;
    base->com[0] = 0.1;
    diag_inertia(base->inertia, 10.0, 12.0, 14.0);
    msd_link *a = &links[0], *b = &links[1];
    a->body.mass = 1e-300;
    diag_inertia(a->body.inertia, 1e-300, 1e-300, 1e-300);
    a->b[0] = 0.5;
    a->q[0] = 1.0;
    a->axis[2] = 1.0;
    b->body.mass = 10.0;
    b->body.com[0] = 0.5;
    diag_inertia(b->body.inertia, 1.0, 1.0, 1.5);
    b->q[0] = 1.0;
    b->axis[2] = 1.0;
}

static void singular_mass_matrix_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[2];
    singular_bodies(&base, links);
    msd_model m;
    const char *cls =
        "singular mass matrix (a 1e-300 kg link between coincident parallel joints)";
    EXPECT("model with a 1e-300 kg link (valid model)", "msd_model_build",
           msd_model_build(&m, &base, links, 2), MSD_OK);
    const double th[2] = {0.3, -0.2};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = 0.1;
    v.thetadot[0] = 0.2;
    /* msd_state_set copies theta[n] entries only: a 2-entry theta array is enough */
    {
        msd_state out;
        fill(&out, sizeof(out));
        guards g = {0};
        g_add(&g, &out, sizeof(out), "the output state");
        g_add(&g, &m, sizeof(m), "the model");
        EXPECT(cls, "msd_state_set", msd_state_set(&m, POS, QB, th, &v, 0.0, &out),
               MSD_ERR_SINGULAR);
        EXPECT(cls, "msd_state_set", msd_state_set(&m, POS, QB, NULL, NULL, 0.0, &out),
               MSD_ERR_SINGULAR);
        G_DONE(&g, 1, cls, "msd_state_set");
    }
    /* a state written by hand: finite, unit attitude */
    msd_state s;
    memset(&s, 0, sizeof(s));
    memcpy(s.r_inertial, POS, sizeof(POS));
    memcpy(s.q_base, QB, sizeof(QB));
    s.theta[0] = th[0];
    s.theta[1] = th[1];
    s.H0[2] = 1.0;
    s.Ha[0] = 0.5;
    s.Ha[1] = 0.25;
    try_state_fn(F_RATES, cls, &m, &s, NULL, MSD_ERR_SINGULAR);
    try_state_fn(F_DERIV, cls, &m, &s, NULL, MSD_ERR_SINGULAR);
    try_state_fn(F_STEP_RK4, cls, &m, &s, NULL, MSD_ERR_SINGULAR);
    try_state_fn(F_STEP_RK45, cls, &m, &s, NULL, MSD_ERR_SINGULAR);
    try_state_fn(F_KE, cls, &m, &s, NULL, MSD_ERR_SINGULAR);
    /* these need no factorisation */
    try_state_fn(F_MOM, "singular mass matrix: diagnostics without Cholesky (valid)", &m, &s,
                 NULL, MSD_OK);
    try_state_fn(F_COM, "singular mass matrix: diagnostics without Cholesky (valid)", &m, &s,
                 NULL, MSD_OK);
    try_state_fn(F_MM, "singular mass matrix: diagnostics without Cholesky (valid)", &m, &s,
                 NULL, MSD_OK);
    msd_loads ld;
    msd_loads_zero(&ld);
    msd_step_options o45f = rk45_adaptive();
    o45f.adaptive = 0;
    msd_step_info spent;
    try_step_spent(cls, &m, &s, &ld, 0.01, &o45f, MSD_ERR_SINGULAR, &spent);
    CHECK(spent.evaluations == 1);
}

/* A tiny link at the END of the chain (nothing beyond it) is not singular: its Schur
 * complement is its own tiny axial inertia, which the relative pivot test accepts. Recorded
 * in the table; the expected status is MSD_OK (a scale-invariant test). */
static void tiny_end_link_is_not_singular(void)
{
    msd_body base;
    msd_link links[2];
    singular_bodies(&base, links);
    msd_model m;
    const char *cls = "a 1e-300 kg end link on a normal base (valid)";
    EXPECT(cls, "msd_model_build", msd_model_build(&m, &base, links, 1), MSD_OK);
    msd_state s;
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[2] = 0.1;
    v.thetadot[0] = 0.2;
    EXPECT(cls, "msd_state_set", msd_state_set(&m, POS, QB, NULL, &v, 0.0, &s), MSD_OK);
    try_state_fn(F_RATES, cls, &m, &s, NULL, MSD_OK);
    try_state_fn(F_DERIV, cls, &m, &s, NULL, MSD_OK);
    try_state_fn(F_STEP_RK4, cls, &m, &s, NULL, MSD_OK);
}

int main(void)
{
    RUN(bad_time_step_is_rejected_and_state_untouched);
    RUN(step_options_out_of_range_are_rejected_and_state_untouched);
    RUN(step_options_in_range_are_accepted);
    RUN(adaptive_rk45_with_tiny_tolerance_is_accepted_at_the_cap);
    RUN(step_whose_time_overflows_is_rejected_and_untouched);
    RUN(failing_load_callback_aborts_with_callback_status_and_state_untouched);
    RUN(nonfinite_loads_make_evaluation_nonfinite_and_state_untouched);
    RUN(load_body_index_out_of_range_is_rejected_and_loads_untouched);
    RUN(nonfinite_load_vectors_are_rejected_and_loads_untouched);
    RUN(load_force_whose_moment_overflows_is_rejected_and_loads_untouched);
    RUN(singular_mass_matrix_is_rejected_and_untouched);
    RUN(tiny_end_link_is_not_singular);
    print_table();
    return TU_RESULT();
}
