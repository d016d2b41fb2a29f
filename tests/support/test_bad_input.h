/* test_bad_input.h - what the bad-input suites share (system/test_bad_input_*.c): each call
 * must return the specific status code AND leave the caller's outputs, model, state and loads
 * bit for bit unchanged (msd.h: "on any error, outputs and the caller's model and state are
 * left untouched"). The table of classes tried and the status each got (EXPECT, print_table),
 * snapshots of memory a call must not change (guards), the standard model, state and loads,
 * and the tries shared by several suites. Test code only. */
#ifndef MSD_TEST_BAD_INPUT_H
#define MSD_TEST_BAD_INPUT_H

#include "test_util.h"
#include "msd_urdf.h"

#include <float.h>
#include <limits.h>
#include <stddef.h>
#include <stdlib.h>

#define PATTERN 0xA5

/* ---- the table of classes tried ---- */

static TU_UNUSED const char *const STATUS_NAME[] = {
    "MSD_OK",           "MSD_ERR_NULL",     "MSD_ERR_LINK_COUNT", "MSD_ERR_MASS",
    "MSD_ERR_INERTIA",  "MSD_ERR_AXIS",     "MSD_ERR_QUATERNION", "MSD_ERR_NONFINITE",
    "MSD_ERR_SINGULAR", "MSD_ERR_DT",       "MSD_ERR_OPTION",     "MSD_ERR_MODEL",
    "MSD_ERR_CALLBACK", "MSD_ERR_IO",       "MSD_ERR_PARSE",      "MSD_ERR_UNSUPPORTED",
    "MSD_ERR_TOPOLOGY", "MSD_ERR_MISSING",  "MSD_ERR_CAPACITY", "MSD_ERR_NOT_STEADY",
    "MSD_ERR_CONVERGENCE", "MSD_ERR_ALIAS", "MSD_ERR_SIZE", "MSD_ERR_NO_EVALUATION",
};

#define STATUS_NAMES ((int)(sizeof(STATUS_NAME) / sizeof(STATUS_NAME[0])))

static inline const char *status_name(msd_status s)
{
    const int i = (int)s;
    return i >= 0 && i < STATUS_NAMES ? STATUS_NAME[i] : "(out of range)";
}

typedef struct table_row {
    char cls[112];
    char fns[400];
    char want[40];
    char got[40];
    int ok;
} table_row;

static TU_UNUSED table_row table[400];

static int table_rows = 0;

static inline void record_text(const char *cls, const char *fn, const char *want, const char *got,
                        int ok)
{
    table_row *r = NULL;
    for (int i = 0; i < table_rows; ++i) {
        if (strcmp(table[i].cls, cls) == 0 && strcmp(table[i].want, want) == 0 &&
            strcmp(table[i].got, got) == 0) {
            r = &table[i];
            break;
        }
    }
    if (r == NULL) {
        if (table_rows == (int)(sizeof(table) / sizeof(table[0]))) {
            return;
        }
        r = &table[table_rows++];
        snprintf(r->cls, sizeof(r->cls), "%s", cls);
        snprintf(r->want, sizeof(r->want), "%s", want);
        snprintf(r->got, sizeof(r->got), "%s", got);
        r->ok = ok;
        r->fns[0] = '\0';
    }
    /* add fn to the list unless it is there already */
    const size_t len = strlen(fn);
    for (const char *p = r->fns; (p = strstr(p, fn)) != NULL; p += len) {
        if ((p == r->fns || p[-1] == ' ') && (p[len] == ',' || p[len] == '\0')) {
            return;
        }
    }
    const size_t used = strlen(r->fns);
    snprintf(r->fns + used, sizeof(r->fns) - used, "%s%s", used > 0 ? ", " : "", fn);
}

static inline void expect_(const char *cls, const char *fn, msd_status got, msd_status want,
                    const char *expr, int line)
{
    ++tu_checks;
    record_text(cls, fn, status_name(want), status_name(got), got == want);
    if (got != want) {
        ++tu_failures;
        fprintf(stderr, "%s:%d: [%s] %s: %s returned %s, expected %s\n", __FILE__, line,
                tu_current, cls, expr, msd_status_str(got), msd_status_str(want));
    }
}

/* check the status of expr and record it in the table under class cls */
#define EXPECT(cls, fn, expr, want) expect_((cls), (fn), (expr), (want), #expr, __LINE__)

static inline void print_table(void)
{
    printf("\n| Bad-input class | Functions | Expected | Got |\n");
    printf("|---|---|---|---|\n");
    for (int i = 0; i < table_rows; ++i) {
        const table_row *r = &table[i];
        printf("| %s | %s | %s | %s%s |\n", r->cls, r->fns, r->want, r->got,
               r->ok ? "" : " **(FAILS)**");
    }
    printf("\n");
}

/* ---- untouched checks ---- */

/* A set of snapshots of memory the call must not change (on error), compared with memcmp. */
typedef struct guards {
    int count;
    const void *ptr[10];
    void *copy[10];
    size_t size[10];
    const char *what[10];
} guards;

static inline void g_add(guards *g, const void *p, size_t size, const char *what)
{
    if (p == NULL || g->count == 10) {
        return;
    }
    void *c = malloc(size);
    if (c == NULL) {
        return;
    }
    memcpy(c, p, size);
    g->ptr[g->count] = p;
    g->copy[g->count] = c;
    g->size[g->count] = size;
    g->what[g->count] = what;
    ++g->count;
}

/* compare (when check) and release */
static inline void g_done_(guards *g, int check, const char *cls, const char *fn, int line)
{
    for (int i = 0; i < g->count; ++i) {
        if (check && memcmp(g->ptr[i], g->copy[i], g->size[i]) != 0) {
            ++tu_failures;
            fprintf(stderr, "%s:%d: [%s] %s: %s changed %s on error\n", __FILE__, line,
                    tu_current, cls, fn, g->what[i]);
            record_text(cls, fn, "untouched", "MODIFIED", 0);
        }
        free(g->copy[i]);
    }
    g->count = 0;
}

#define G_DONE(g, check, cls, fn) g_done_((g), (check), (cls), (fn), __LINE__)

static inline void fill(void *p, size_t size)
{
    memset(p, PATTERN, size);
}

/* ---- fixtures ---- */

#define NL 3 /* links of the standard test model */

static inline void diag_inertia(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

/* A fixed valid base and NL links (mixed axes). */
static inline void std_bodies(msd_body *base, msd_link links[NL])
{
    tu_rng r = {2024};
    tu_random_model(&r, NL, TU_AXES_MIXED, base, links);
    links[1].spring_k = 3.0;
    links[1].spring_theta0 = 0.2;
    links[2].damper_c = 0.5;
}

static inline void std_model(msd_model *m)
{
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    if (msd_model_build(m, &base, links, NL) != MSD_OK) {
        ++tu_failures;
        fprintf(stderr, "standard model failed to build\n");
    }
}

static TU_UNUSED const double POS[3] = {1.0, -2.0, 3.0};

static TU_UNUSED const double QB[4] = {0.5, 0.5, -0.5, 0.5};

static TU_UNUSED const double THETA[NL] = {0.3, -0.7, 1.1};

static inline msd_rates std_rates(void)
{
    msd_rates v;
    tu_rng r = {77};
    tu_random_rates(&r, NL, 0.3, &v);
    return v;
}

static inline void std_state(const msd_model *m, msd_state *s)
{
    const msd_rates v = std_rates();
    if (msd_state_set(m, POS, QB, THETA, &v, 0.5, s) != MSD_OK) {
        ++tu_failures;
        fprintf(stderr, "standard state failed to set\n");
    }
}

static inline void std_loads(const msd_model *m, msd_loads *ld)
{
    const double pt[3] = {0.1, 0.2, -0.3}, f[3] = {1.0, -2.0, 0.5}, c[3] = {0.01, 0.0, -0.02};
    msd_loads_zero(ld);
    msd_loads_add_force(ld, m, 0, pt, f);
    msd_loads_add_force(ld, m, 2, pt, f);
    msd_loads_add_couple(ld, m, NL, c);
    ld->u[0] = 0.25;
}

static inline msd_step_options rk45_adaptive(void)
{
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-9;
    o.max_substeps = 0;
    return o;
}

/* ---- helpers: one call with its untouched checks ---- */

static inline void try_build(const char *cls, const msd_body *base, const msd_link *links, int n,
                      msd_status want)
{
    msd_model m;
    fill(&m, sizeof(m));
    guards g = {0};
    g_add(&g, &m, sizeof(m), "the model");
    g_add(&g, base, sizeof(*base), "the base body (const input)");
    if (links != NULL && n > 0 && n <= MSD_MAX_LINKS) {
        g_add(&g, links, (size_t)n * sizeof(*links), "the links (const input)");
    }
    const msd_status got = msd_model_build(&m, base, links, n);
    EXPECT(cls, "msd_model_build", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_model_build");
}

/* msd_model_build_tree with its untouched checks: the model (pre-filled) on error, and the
 * base, links and parents (const inputs) always */
static inline void try_build_tree(const char *cls, const msd_body *base, const msd_link *links,
                                  const int *parent, int n, msd_status want)
{
    msd_model m;
    fill(&m, sizeof(m));
    guards g = {0};
    g_add(&g, &m, sizeof(m), "the model");
    guards in = {0};
    g_add(&in, base, sizeof(*base), "the base body (const input)");
    if (links != NULL && n > 0 && n <= MSD_MAX_LINKS) {
        g_add(&in, links, (size_t)n * sizeof(*links), "the links (const input)");
    }
    if (parent != NULL && n > 0 && n <= MSD_MAX_LINKS) {
        g_add(&in, parent, (size_t)n * sizeof(*parent), "the parents (const input)");
    }
    const msd_status got = msd_model_build_tree(&m, base, links, parent, n);
    EXPECT(cls, "msd_model_build_tree", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_model_build_tree");
    G_DONE(&in, 1, cls, "msd_model_build_tree");
}

/* the standard bodies with one link (index k, or the base for k < 0) modified by f */
typedef void (*body_edit)(msd_body *b, double v);

static inline void try_body_value(const char *cls, int k, body_edit edit, double v, msd_status want)
{
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    edit(k < 0 ? &base : &links[k].body, v);
    try_build(cls, &base, links, NL, want);
}

static inline void try_state_set(const char *cls, const msd_model *m, const double *r, const double *q,
                          const double *theta, const msd_rates *rates, double t, msd_status want)
{
    msd_state out;
    fill(&out, sizeof(out));
    guards g = {0};
    g_add(&g, &out, sizeof(out), "the output state");
    g_add(&g, m, sizeof(*m), "the model");
    g_add(&g, r, 3 * sizeof(double), "r_inertial (const input)");
    g_add(&g, q, 4 * sizeof(double), "q_base (const input)");
    g_add(&g, theta, NL * sizeof(double), "theta (const input)");
    g_add(&g, rates, sizeof(*rates), "rates (const input)");
    const msd_status got = msd_state_set(m, r, q, theta, rates, t, &out);
    EXPECT(cls, "msd_state_set", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_state_set");
}

enum {
    F_RATES,
    F_DERIV,
    F_STEP_RK4,
    F_STEP_RK45,
    F_KE,
    F_MOM,
    F_COM,
    F_MM,
    F_COUNT
};

static const char *const FN_NAME[F_COUNT] = {
    "msd_rates_get",      "msd_derivatives",       "msd_step (RK4)",     "msd_step (RK45 adaptive)",
    "msd_kinetic_energy", "msd_momentum_inertial", "msd_center_of_mass", "msd_mass_matrix",
};

/* A step that failed once it had evaluated says in its info what it spent (msd.h, msd_step):
 * at least one evaluation, within the cap of the options. */
static inline void check_spent(const char *cls, const msd_step_info *info, const msd_step_options *o)
{
    const msd_step_options e = o != NULL ? *o : msd_step_options_default();
    const int cap = e.method == MSD_RK4 || !e.adaptive
                        ? 1
                        : (e.max_substeps > 0 ? e.max_substeps : MSD_DEFAULT_MAX_SUBSTEPS);
    const int most = e.method == MSD_RK4 ? 4 : 1 + 6 * cap;
    CHECK_MSG(info->evaluations >= 1 && info->evaluations <= most && info->substeps >= 0 &&
                  info->rejected >= 0 && info->substeps + info->rejected <= cap &&
                  (info->cap_hit == 0 || info->cap_hit == 1),
              "%s: info after the failure: %d evaluations (at most %d), %d sub-steps, %d "
              "rejected, cap_hit %d",
              cls, info->evaluations, most, info->substeps, info->rejected, info->cap_hit);
}

/* One state-taking function on a copy of *state; outputs pre-filled; on error the state copy,
 * outputs, model and loads must be unchanged. */
static inline void try_state_fn(int fn, const char *cls, const msd_model *m, const msd_state *state,
                         const msd_loads *ld, msd_status want)
{
    msd_state st;
    memcpy(&st, state, sizeof(st));
    static msd_work work;
    msd_rates rates;
    msd_state deriv;
    msd_step_info info;
    double energy, p[3], h[3], rc[3], vc[3], mm[MSD_MAX_DOF * MSD_MAX_DOF];
    fill(&rates, sizeof(rates));
    fill(&deriv, sizeof(deriv));
    fill(&info, sizeof(info));
    fill(&energy, sizeof(energy));
    fill(p, sizeof(p));
    fill(h, sizeof(h));
    fill(rc, sizeof(rc));
    fill(vc, sizeof(vc));
    fill(mm, sizeof(mm));
    guards g = {0};
    g_add(&g, &st, sizeof(st), "the state");
    g_add(&g, m, sizeof(*m), "the model");
    g_add(&g, ld, sizeof(*ld), "the loads (const input)");
    const msd_step_options o45 = rk45_adaptive();
    msd_status got = MSD_OK;
    switch (fn) {
    case F_RATES:
        g_add(&g, &rates, sizeof(rates), "the output rates");
        got = msd_rates_get(m, &st, &work, &rates);
        break;
    case F_DERIV:
        g_add(&g, &deriv, sizeof(deriv), "the output derivative");
        got = msd_derivatives(m, &st, ld, &work, &deriv);
        break;
    case F_STEP_RK4:
    case F_STEP_RK45:
        /* the info says what was spent once the step evaluated (a singular mass matrix);
         * after an argument error it is untouched */
        if (want != MSD_ERR_SINGULAR) {
            g_add(&g, &info, sizeof(info), "the step info");
        }
        got = msd_step(m, &st, ld, 0.01, fn == F_STEP_RK4 ? NULL : &o45, &work, &info);
        if (want == MSD_ERR_SINGULAR) {
            check_spent(cls, &info, fn == F_STEP_RK4 ? NULL : &o45);
        }
        break;
    case F_KE:
        g_add(&g, &energy, sizeof(energy), "the output energy");
        got = msd_kinetic_energy(m, &st, &work, &energy);
        break;
    case F_MOM:
        g_add(&g, p, sizeof(p), "the output p_inertial");
        g_add(&g, h, sizeof(h), "the output h_inertial");
        got = msd_momentum_inertial(m, &st, p, h);
        break;
    case F_COM:
        g_add(&g, rc, sizeof(rc), "the output r_cm");
        g_add(&g, vc, sizeof(vc), "the output v_cm");
        got = msd_center_of_mass(m, &st, &work, rc, vc);
        break;
    default:
        g_add(&g, mm, sizeof(mm), "the output mass matrix");
        got = msd_mass_matrix(m, &st, &work, mm);
        break;
    }
    EXPECT(cls, FN_NAME[fn], got, want);
    G_DONE(&g, got != MSD_OK, cls, FN_NAME[fn]);
}

static inline void try_all_state_fns(const char *cls, const msd_model *m, const msd_state *state,
                              const msd_loads *ld, msd_status want)
{
    for (int fn = 0; fn < F_COUNT; ++fn) {
        try_state_fn(fn, cls, m, state, ld, want);
    }
}

/* ---- model: non-finite values anywhere ---- */

static TU_UNUSED const double NONFINITE[3] = {NAN, INFINITY, -INFINITY};

/* R diag(a, b, c) R^T for a fixed rotation, symmetrised exactly */
static inline void rotated_inertia(double I[3][3], double a, double b, double c)
{
    const double q[4] = {0.8, 0.2, -0.4, 0.4}; /* norm 1: 0.64+0.04+0.16+0.16 */
    double R[3][3];
    tu_quat_matrix(q, R);
    const double p[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0.0;
            for (int k = 0; k < 3; ++k) {
                s += R[i][k] * p[k] * R[j][k];
            }
            I[i][j] = s;
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            I[j][i] = I[i][j];
        }
    }
}

#endif /* MSD_TEST_BAD_INPUT_H */
