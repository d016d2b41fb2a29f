/* test_bad_input.c - every class of bad input to every public function: each call must return
 * the specific status code AND leave the caller's outputs, model, state and loads bit for bit
 * unchanged (msd.h: "on any error, outputs and the caller's model and state are left
 * untouched"). Outputs are pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and
 * compared with memcmp. A few extreme but valid inputs must be accepted. At the end a markdown
 * table of every class tried and the status it got is printed to stdout. */
#include "test_util.h"
#include "msd_urdf.h"

#include <float.h>
#include <limits.h>
#include <stddef.h>
#include <stdlib.h>

#define PATTERN 0xA5

/* ---- the table of classes tried ---- */

static const char *const STATUS_NAME[] = {
    "MSD_OK",           "MSD_ERR_NULL",     "MSD_ERR_LINK_COUNT", "MSD_ERR_MASS",
    "MSD_ERR_INERTIA",  "MSD_ERR_AXIS",     "MSD_ERR_QUATERNION", "MSD_ERR_NONFINITE",
    "MSD_ERR_SINGULAR", "MSD_ERR_DT",       "MSD_ERR_OPTION",     "MSD_ERR_MODEL",
    "MSD_ERR_CALLBACK", "MSD_ERR_IO",       "MSD_ERR_PARSE",      "MSD_ERR_UNSUPPORTED",
    "MSD_ERR_TOPOLOGY", "MSD_ERR_MISSING",  "MSD_ERR_CAPACITY", "MSD_ERR_NOT_STEADY",
    "MSD_ERR_CONVERGENCE", "MSD_ERR_ALIAS", "MSD_ERR_NO_EVALUATION",
};
#define STATUS_NAMES ((int)(sizeof(STATUS_NAME) / sizeof(STATUS_NAME[0])))

static const char *status_name(msd_status s)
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

static table_row table[400];
static int table_rows = 0;

static void record_text(const char *cls, const char *fn, const char *want, const char *got,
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

static void expect_(const char *cls, const char *fn, msd_status got, msd_status want,
                    const char *expr, int line)
{
    record_text(cls, fn, status_name(want), status_name(got), got == want);
    if (got != want) {
        ++tu_failures;
        fprintf(stderr, "%s:%d: [%s] %s: %s returned %s, expected %s\n", __FILE__, line,
                tu_current, cls, expr, msd_status_str(got), msd_status_str(want));
    }
}

/* check the status of expr and record it in the table under class cls */
#define EXPECT(cls, fn, expr, want) expect_((cls), (fn), (expr), (want), #expr, __LINE__)

static void print_table(void)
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

static void g_add(guards *g, const void *p, size_t size, const char *what)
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
static void g_done_(guards *g, int check, const char *cls, const char *fn, int line)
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

static void fill(void *p, size_t size)
{
    memset(p, PATTERN, size);
}

/* ---- fixtures ---- */

#define NL 3 /* links of the standard test model */

static void diag_inertia(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

/* A fixed valid base and NL links (mixed axes). */
static void std_bodies(msd_body *base, msd_link links[NL])
{
    tu_rng r = {2024};
    tu_random_model(&r, NL, TU_AXES_MIXED, base, links);
    links[1].spring_k = 3.0;
    links[1].spring_theta0 = 0.2;
    links[2].damper_c = 0.5;
}

static void std_model(msd_model *m)
{
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    if (msd_model_build(m, &base, links, NL) != MSD_OK) {
        ++tu_failures;
        fprintf(stderr, "standard model failed to build\n");
    }
}

static const double POS[3] = {1.0, -2.0, 3.0};
static const double QB[4] = {0.5, 0.5, -0.5, 0.5};
static const double THETA[NL] = {0.3, -0.7, 1.1};

static msd_rates std_rates(void)
{
    msd_rates v;
    tu_rng r = {77};
    tu_random_rates(&r, NL, 0.3, &v);
    return v;
}

static void std_state(const msd_model *m, msd_state *s)
{
    const msd_rates v = std_rates();
    if (msd_state_set(m, POS, QB, THETA, &v, 0.5, s) != MSD_OK) {
        ++tu_failures;
        fprintf(stderr, "standard state failed to set\n");
    }
}

static void std_loads(const msd_model *m, msd_loads *ld)
{
    const double pt[3] = {0.1, 0.2, -0.3}, f[3] = {1.0, -2.0, 0.5}, c[3] = {0.01, 0.0, -0.02};
    msd_loads_zero(ld);
    msd_loads_add_force(ld, m, 0, pt, f);
    msd_loads_add_force(ld, m, 2, pt, f);
    msd_loads_add_couple(ld, m, NL, c);
    ld->u[0] = 0.25;
}

static msd_step_options rk45_adaptive(void)
{
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-9;
    o.max_substeps = 0;
    return o;
}

/* ---- helpers: one call with its untouched checks ---- */

static void try_build(const char *cls, const msd_body *base, const msd_link *links, int n,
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

/* the standard bodies with one link (index k, or the base for k < 0) modified by f */
typedef void (*body_edit)(msd_body *b, double v);

static void try_body_value(const char *cls, int k, body_edit edit, double v, msd_status want)
{
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    edit(k < 0 ? &base : &links[k].body, v);
    try_build(cls, &base, links, NL, want);
}

static void try_state_set(const char *cls, const msd_model *m, const double *r, const double *q,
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
static void check_spent(const char *cls, const msd_step_info *info, const msd_step_options *o)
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
static void try_state_fn(int fn, const char *cls, const msd_model *m, const msd_state *state,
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

static void try_all_state_fns(const char *cls, const msd_model *m, const msd_state *state,
                              const msd_loads *ld, msd_status want)
{
    for (int fn = 0; fn < F_COUNT; ++fn) {
        try_state_fn(fn, cls, m, state, ld, want);
    }
}

/* ---- model: mass ---- */

static void set_mass(msd_body *b, double v) { b->mass = v; }

static void model_with_nonpositive_mass_is_rejected_and_untouched(void)
{
    const double bad[] = {0.0, -0.0, -1.0, -DBL_MIN, -1e300, -DBL_TRUE_MIN};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); ++i) {
        for (int k = -1; k < NL; ++k) {
            try_body_value("mass 0, -0.0 or negative (base or any link)", k, set_mass, bad[i],
                           MSD_ERR_MASS);
        }
    }
}

/* ---- model: non-finite values anywhere ---- */

static const double NONFINITE[3] = {NAN, INFINITY, -INFINITY};

static void model_with_nonfinite_values_is_rejected_and_untouched(void)
{
    for (int v = 0; v < 3; ++v) {
        const double x = NONFINITE[v];
        for (int k = -1; k < NL; ++k) {
            msd_body base;
            msd_link links[NL];
            /* body fields */
            for (int f = 0; f < 13; ++f) {
                std_bodies(&base, links);
                msd_body *b = k < 0 ? &base : &links[k].body;
                const char *cls = "NaN/Inf mass";
                if (f == 0) {
                    b->mass = x;
                } else if (f < 4) {
                    b->com[f - 1] = x;
                    cls = "NaN/Inf com";
                } else {
                    b->inertia[(f - 4) / 3][(f - 4) % 3] = x;
                    cls = "NaN/Inf inertia (any element)";
                }
                try_build(cls, &base, links, NL, MSD_ERR_NONFINITE);
            }
            if (k < 0) {
                continue;
            }
            /* joint fields of link k */
            for (int f = 0; f < 13; ++f) {
                std_bodies(&base, links);
                msd_link *l = &links[k];
                const char *cls = "";
                if (f < 3) {
                    l->b[f] = x;
                    cls = "NaN/Inf b";
                } else if (f < 7) {
                    l->q[f - 3] = x;
                    cls = "NaN/Inf link q";
                } else if (f < 10) {
                    l->axis[f - 7] = x;
                    cls = "NaN/Inf axis";
                } else if (f == 10) {
                    l->spring_k = x;
                    cls = "NaN/Inf spring_k";
                } else if (f == 11) {
                    l->spring_theta0 = x;
                    cls = "NaN/Inf spring_theta0";
                } else {
                    l->damper_c = x;
                    cls = "NaN/Inf damper_c";
                }
                try_build(cls, &base, links, NL, MSD_ERR_NONFINITE);
            }
        }
    }
}

/* ---- model: inertia ---- */

static double g_I[3][3];
static void set_inertia(msd_body *b, double v)
{
    (void)v;
    memcpy(b->inertia, g_I, sizeof(g_I));
}

/* R diag(a, b, c) R^T for a fixed rotation, symmetrised exactly */
static void rotated_inertia(double I[3][3], double a, double b, double c)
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

static void try_inertia(const char *cls, msd_status want)
{
    for (int k = -1; k < NL; ++k) {
        try_body_value(cls, k, set_inertia, 0.0, want);
    }
}

static void model_with_asymmetric_inertia_is_rejected_and_untouched(void)
{
    diag_inertia(g_I, 1.0, 1.2, 1.5);
    g_I[0][1] = 0.1;
    g_I[1][0] = 0.2;
    try_inertia("inertia not symmetric", MSD_ERR_INERTIA);
    diag_inertia(g_I, 1.0, 1.2, 1.5);
    g_I[2][1] = 0.05; /* only the lower triangle */
    try_inertia("inertia not symmetric", MSD_ERR_INERTIA);
    diag_inertia(g_I, 1.0, 1.2, 1.5);
    g_I[0][2] = -1e-6;
    try_inertia("inertia not symmetric", MSD_ERR_INERTIA);
}

static void inertia_with_last_bit_asymmetry_is_accepted(void)
{
    rotated_inertia(g_I, 1.0, 1.5, 2.0);
    g_I[0][1] = nextafter(g_I[0][1], 10.0);
    g_I[2][0] = nextafter(g_I[2][0], -10.0);
    try_inertia("inertia asymmetric in the last bit only (valid)", MSD_OK);
}

static void model_with_non_positive_definite_inertia_is_rejected_and_untouched(void)
{
    const char *cls = "inertia not positive definite (zero or negative principal moment)";
    diag_inertia(g_I, 0.0, 1.0, 1.0); /* a rod: zero moment, triangle holds */
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, 1.0, 0.0, 1.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, -0.1, 1.0, 1.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, -1.0, -1.0, -1.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, 0.0, 0.0, 0.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    rotated_inertia(g_I, 0.0, 1.0, 1.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    rotated_inertia(g_I, -0.5, 2.0, 2.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    /* indefinite with a positive diagonal: eigenvalues -1, 1, 3 */
    diag_inertia(g_I, 1.0, 1.0, 1.0);
    g_I[0][1] = g_I[1][0] = 2.0;
    try_inertia(cls, MSD_ERR_INERTIA);
}

static void model_with_inertia_breaking_triangle_inequality_is_rejected_and_untouched(void)
{
    const char *cls = "inertia breaks the triangle inequality, e.g. diag(1,1,3)";
    diag_inertia(g_I, 1.0, 1.0, 3.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, 3.0, 1.0, 1.0);
    try_inertia(cls, MSD_ERR_INERTIA);
    diag_inertia(g_I, 1.0, 1.0, 2.001);
    try_inertia(cls, MSD_ERR_INERTIA);
    rotated_inertia(g_I, 1.0, 2.0, 3.5);
    try_inertia(cls, MSD_ERR_INERTIA);
}

static void lamina_inertia_on_the_triangle_equality_is_accepted(void)
{
    const char *cls = "lamina: triangle equality, e.g. diag(1,1,2) (valid)";
    diag_inertia(g_I, 1.0, 1.0, 2.0);
    try_inertia(cls, MSD_OK);
    diag_inertia(g_I, 2.0, 1.0, 1.0);
    try_inertia(cls, MSD_OK);
    diag_inertia(g_I, 1.0, 2.0, 3.0);
    try_inertia(cls, MSD_OK);
    rotated_inertia(g_I, 1.0, 2.0, 3.0);
    try_inertia(cls, MSD_OK);
    rotated_inertia(g_I, 0.25, 0.25, 0.5);
    try_inertia(cls, MSD_OK);
}

/* ---- model: axes ---- */

static void try_axis(const char *cls, double x, double y, double z, msd_status want)
{
    for (int k = 0; k < NL; ++k) {
        msd_body base;
        msd_link links[NL];
        std_bodies(&base, links);
        links[k].axis[0] = x;
        links[k].axis[1] = y;
        links[k].axis[2] = z;
        try_build(cls, &base, links, NL, want);
    }
}

static void model_with_zero_or_tiny_axis_is_rejected_and_untouched(void)
{
    const char *cls = "axis zero or shorter than 1e-9, e.g. (1e-12,0,0)";
    try_axis(cls, 0.0, 0.0, 0.0, MSD_ERR_AXIS);
    try_axis(cls, -0.0, 0.0, -0.0, MSD_ERR_AXIS);
    try_axis(cls, 1e-12, 0.0, 0.0, MSD_ERR_AXIS);
    try_axis(cls, 0.0, -1e-12, 0.0, MSD_ERR_AXIS);
    try_axis(cls, 5e-10, 5e-10, 5e-10, MSD_ERR_AXIS);
    try_axis(cls, DBL_TRUE_MIN, 0.0, 0.0, MSD_ERR_AXIS);
}

/* Build with link k's axis set to a, then check the stored unit axis and its kind. */
static void check_axis_normalised(const char *cls, const double a[3], const double unit[3],
                                  int kind)
{
    for (int k = 0; k < NL; ++k) {
        msd_body base;
        msd_link links[NL];
        msd_model m;
        std_bodies(&base, links);
        memcpy(links[k].axis, a, 3 * sizeof(double));
        const msd_status got = msd_model_build(&m, &base, links, NL);
        EXPECT(cls, "msd_model_build", got, MSD_OK);
        if (got != MSD_OK) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(m.link[k].axis[i], unit[i], 4e-16, 1.0);
            CHECK_CLOSE(m.axis[k + 1][i], unit[i], 4e-16, 1.0);
        }
        CHECK((int)m.axis_kind[k + 1] == kind);
        if (kind != MSD_AXIS_GENERAL) {
            CHECK(m.axis_sign[k + 1] == unit[kind - 1]);
        }
    }
}

static void axis_of_any_finite_length_above_1e9_is_accepted_and_normalised(void)
{
    const char *cls = "axis of length 2, 3, 1e-8 or 1e100 (valid, normalised)";
    const double x2[3] = {2.0, 0.0, 0.0}, ux[3] = {1.0, 0.0, 0.0};
    check_axis_normalised(cls, x2, ux, MSD_AXIS_X);
    const double mz2[3] = {0.0, 0.0, -2.0}, umz[3] = {0.0, 0.0, -1.0};
    check_axis_normalised(cls, mz2, umz, MSD_AXIS_Z);
    const double g3[3] = {1.0, 2.0, 2.0}, ug[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
    check_axis_normalised(cls, g3, ug, MSD_AXIS_GENERAL);
    const double small[3] = {0.0, 1e-8, 0.0}, uy[3] = {0.0, 1.0, 0.0};
    check_axis_normalised(cls, small, uy, MSD_AXIS_Y);
    const double big[3] = {-1e100, 0.0, 0.0}, umx[3] = {-1.0, 0.0, 0.0};
    check_axis_normalised(cls, big, umx, MSD_AXIS_X);
}

/* msd.h: "Each axis may have any finite length above 1e-9 and is normalised". An axis whose
 * squared length overflows (|a| > ~1.3e154) must still be normalised, not collapsed. */
static void axis_of_huge_finite_length_is_normalised_not_collapsed(void)
{
    const char *cls = "axis of huge finite length, e.g. (1e200,0,0) (valid, normalised)";
    const double big[3] = {1e200, 0.0, 0.0}, ux[3] = {1.0, 0.0, 0.0};
    check_axis_normalised(cls, big, ux, MSD_AXIS_X);
    const double gen[3] = {1e300, 2e300, 2e300}, ug[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
    check_axis_normalised(cls, gen, ug, MSD_AXIS_GENERAL);
}

/* ---- model: link quaternions ---- */

static void try_link_q(const char *cls, const double q[4], msd_status want)
{
    for (int k = 0; k < NL; ++k) {
        msd_body base;
        msd_link links[NL];
        std_bodies(&base, links);
        memcpy(links[k].q, q, 4 * sizeof(double));
        try_build(cls, &base, links, NL, want);
        if (want == MSD_OK) {
            msd_model m;
            if (msd_model_build(&m, &base, links, NL) == MSD_OK) {
                const double *u = m.link[k].q;
                const double nrm = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
                CHECK_CLOSE(nrm, 1.0, 4e-16, 1.0);
                /* direction kept */
                const double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                for (int i = 0; i < 4; ++i) {
                    CHECK_CLOSE(u[i], q[i] / qn, 4e-16, 1.0);
                }
            }
        }
    }
}

static void link_quaternion_far_from_unit_is_rejected_and_untouched(void)
{
    const char *cls = "link q far from unit norm: 1.1, 0.9, 0, 1+2e-6";
    const double s11 = 1.1 / sqrt(2.0), s09 = 0.9 / 2.0, s12 = (1.0 + 2e-6) / 2.0;
    const double q11[4] = {s11, 0.0, s11, 0.0};
    const double q09[4] = {s09, s09, s09, s09};
    const double q0[4] = {0.0, 0.0, 0.0, 0.0};
    const double q12[4] = {s12, -s12, s12, -s12};
    const double q11b[4] = {1.1, 0.0, 0.0, 0.0};
    try_link_q(cls, q11, MSD_ERR_QUATERNION);
    try_link_q(cls, q11b, MSD_ERR_QUATERNION);
    try_link_q(cls, q09, MSD_ERR_QUATERNION);
    try_link_q(cls, q0, MSD_ERR_QUATERNION);
    try_link_q(cls, q12, MSD_ERR_QUATERNION);
}

static void link_quaternion_within_1e6_of_unit_is_accepted_and_normalised(void)
{
    const char *cls = "link q of norm 1+1e-9, 1-1e-9, 1+5e-7 (valid, normalised)";
    const double a = 1.0 + 1e-9, b = (1.0 - 1e-9) / 2.0, c = (1.0 + 5e-7) / sqrt(2.0);
    const double qa[4] = {0.0, 0.0, 0.0, a};
    const double qb[4] = {b, b, -b, b};
    const double qc[4] = {c, 0.0, 0.0, -c};
    try_link_q(cls, qa, MSD_OK);
    try_link_q(cls, qb, MSD_OK);
    try_link_q(cls, qc, MSD_OK);
}

/* ---- model: link count ---- */

static void model_with_bad_link_count_is_rejected_and_untouched(void)
{
    static msd_link links[MSD_MAX_LINKS + 1];
    msd_body base;
    tu_rng r = {5};
    tu_random_model(&r, MSD_MAX_LINKS + 1, TU_AXES_MIXED, &base, links);
    const char *cls = "n = -1, MSD_MAX_LINKS+1, INT_MIN, INT_MAX";
    try_build(cls, &base, links, -1, MSD_ERR_LINK_COUNT);
    try_build(cls, &base, links, MSD_MAX_LINKS + 1, MSD_ERR_LINK_COUNT);
    try_build(cls, &base, links, INT_MIN, MSD_ERR_LINK_COUNT);
    try_build(cls, &base, links, INT_MAX, MSD_ERR_LINK_COUNT);
    try_build("n = MSD_MAX_LINKS (valid)", &base, links, MSD_MAX_LINKS, MSD_OK);
    try_build("n = 0 with links NULL (valid)", &base, NULL, 0, MSD_OK);
    /* a link past n is not looked at */
    links[1].body.mass = -1.0;
    try_build("invalid link past n is ignored (valid)", &base, links, 1, MSD_OK);
}

/* The inputs of msd_model_build are const pointers with no restrict: rebuilding a model from
 * its own stored base and links (e.g. after editing a spring constant in a copy) is a valid
 * call and must give the same, valid model. */
static void model_rebuilt_from_its_own_fields_is_valid_and_unchanged(void)
{
    msd_model m;
    std_model(&m);
    static msd_model again;
    memcpy(&again, &m, sizeof(again));
    const char *cls = "model rebuilt from its own base and links (aliased inputs, valid)";
    EXPECT(cls, "msd_model_build", msd_model_build(&again, &again.base, again.link, again.n),
           MSD_OK);
    CHECK(again.n == NL);
    CHECK(again.base.mass == m.base.mass);
    CHECK(msd_model_mass(&again) == msd_model_mass(&m));
    for (int k = 0; k < NL; ++k) {
        CHECK(again.link[k].body.mass == m.link[k].body.mass);
        CHECK(memcmp(again.link[k].b, m.link[k].b, sizeof(m.link[k].b)) == 0);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(again.axis[k + 1][i], m.axis[k + 1][i], 4e-16, 1.0);
        }
    }
    /* and it still simulates like the original */
    msd_state s1, s2;
    std_state(&m, &s1);
    const msd_rates v = std_rates();
    const msd_status st = msd_state_set(&again, POS, QB, THETA, &v, 0.5, &s2);
    EXPECT(cls, "msd_state_set", st, MSD_OK);
    for (int i = 0; i < 3 && st == MSD_OK; ++i) {
        CHECK_CLOSE(s2.P0[i], s1.P0[i], 1e-13, 1.0);
        CHECK_CLOSE(s2.H0[i], s1.H0[i], 1e-13, 1.0);
    }
    /* an invalid edit is still rejected with the model untouched */
    memcpy(&again, &m, sizeof(again));
    again.link[1].body.mass = -1.0;
    static msd_model before;
    memcpy(&before, &again, sizeof(before));
    EXPECT("model rebuilt from its own fields with a negative link mass", "msd_model_build",
           msd_model_build(&again, &again.base, again.link, again.n), MSD_ERR_MASS);
    CHECK(memcmp(&before, &again, sizeof(before)) == 0);
}

/* Names are optional text: one without a terminating NUL is kept, truncated and terminated. */
static void unterminated_names_are_accepted_and_terminated(void)
{
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    memset(base.name, 'b', sizeof(base.name));
    memset(links[0].body.name, 'l', sizeof(links[0].body.name));
    memset(links[NL - 1].joint_name, 'j', sizeof(links[NL - 1].joint_name));
    try_build("body or joint name without a terminating NUL (valid)", &base, links, NL, MSD_OK);
    static msd_model m;
    if (msd_model_build(&m, &base, links, NL) == MSD_OK) {
        CHECK(strlen(m.base.name) == MSD_NAME_MAX - 1 && m.base.name[0] == 'b');
        CHECK(strlen(m.link[0].body.name) == MSD_NAME_MAX - 1);
        CHECK(strlen(m.link[NL - 1].joint_name) == MSD_NAME_MAX - 1);
    }
}

/* ---- NULL pointers ---- */

static void null_pointers_are_rejected_and_nothing_is_touched(void)
{
    const char *cls = "NULL required pointer";
    const char *cls_ok = "NULL optional pointer (valid)";
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    msd_loads ld;
    std_loads(&m, &ld);
    const msd_rates v = std_rates();
    static msd_work w;
    guards g = {0};

    /* msd_model_build */
    {
        msd_model out;
        fill(&out, sizeof(out));
        g_add(&g, &out, sizeof(out), "the model");
        EXPECT(cls, "msd_model_build", msd_model_build(NULL, &base, links, NL), MSD_ERR_NULL);
        EXPECT(cls, "msd_model_build", msd_model_build(&out, NULL, links, NL), MSD_ERR_NULL);
        EXPECT(cls, "msd_model_build", msd_model_build(&out, &base, NULL, NL), MSD_ERR_NULL);
        EXPECT(cls, "msd_model_build", msd_model_build(&out, &base, NULL, 1), MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_model_build");
        EXPECT(cls_ok, "msd_model_build", msd_model_build(&out, &base, NULL, 0), MSD_OK);
        CHECK(out.n == 0);
    }
    /* msd_model_mass: returns a double; NULL must not give a plausible mass */
    {
        const double mass = msd_model_mass(NULL);
        CHECK(!(mass > 0.0));
        char got[40];
        snprintf(got, sizeof(got), "returns %g", mass);
        record_text(cls, "msd_model_mass", "no positive mass", got, !(mass > 0.0));
    }
    /* msd_state_set */
    {
        msd_state out;
        fill(&out, sizeof(out));
        g_add(&g, &out, sizeof(out), "the output state");
        g_add(&g, &m, sizeof(m), "the model");
        EXPECT(cls, "msd_state_set", msd_state_set(NULL, POS, QB, THETA, &v, 0.0, &out),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_state_set", msd_state_set(&m, NULL, QB, THETA, &v, 0.0, &out),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_state_set", msd_state_set(&m, POS, NULL, THETA, &v, 0.0, &out),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_state_set", msd_state_set(&m, POS, QB, THETA, &v, 0.0, NULL),
               MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_state_set");
        EXPECT(cls_ok, "msd_state_set", msd_state_set(&m, POS, QB, NULL, &v, 0.0, &out),
               MSD_OK);
        EXPECT(cls_ok, "msd_state_set", msd_state_set(&m, POS, QB, THETA, NULL, 0.0, &out),
               MSD_OK);
    }
    /* msd_rates_get */
    {
        msd_rates out;
        fill(&out, sizeof(out));
        g_add(&g, &out, sizeof(out), "the output rates");
        g_add(&g, &s, sizeof(s), "the state");
        g_add(&g, &m, sizeof(m), "the model");
        EXPECT(cls, "msd_rates_get", msd_rates_get(NULL, &s, &w, &out), MSD_ERR_NULL);
        EXPECT(cls, "msd_rates_get", msd_rates_get(&m, NULL, &w, &out), MSD_ERR_NULL);
        EXPECT(cls, "msd_rates_get", msd_rates_get(&m, &s, &w, NULL), MSD_ERR_NULL);
        EXPECT(cls, "msd_rates_get", msd_rates_get(&m, &s, NULL, NULL), MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_rates_get");
        EXPECT(cls_ok, "msd_rates_get", msd_rates_get(&m, &s, NULL, &out), MSD_OK);
    }
    /* msd_loads_zero, add_force, add_couple */
    {
        const double pt[3] = {0.1, 0.0, 0.0}, f[3] = {0.0, 1.0, 0.0};
        EXPECT(cls, "msd_loads_zero", msd_loads_zero(NULL), MSD_ERR_NULL);
        g_add(&g, &ld, sizeof(ld), "the loads");
        g_add(&g, &m, sizeof(m), "the model");
        EXPECT(cls, "msd_loads_add_force", msd_loads_add_force(NULL, &m, 1, pt, f),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_force", msd_loads_add_force(&ld, NULL, 1, pt, f),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_force", msd_loads_add_force(&ld, &m, 1, NULL, f),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_force", msd_loads_add_force(&ld, &m, 1, pt, NULL),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_couple", msd_loads_add_couple(NULL, &m, 1, f), MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_couple", msd_loads_add_couple(&ld, NULL, 1, f), MSD_ERR_NULL);
        EXPECT(cls, "msd_loads_add_couple", msd_loads_add_couple(&ld, &m, 1, NULL),
               MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_loads_add_force/couple");
    }
    /* msd_derivatives */
    {
        msd_state d;
        fill(&d, sizeof(d));
        g_add(&g, &d, sizeof(d), "the output derivative");
        g_add(&g, &s, sizeof(s), "the state");
        g_add(&g, &m, sizeof(m), "the model");
        g_add(&g, &ld, sizeof(ld), "the loads");
        EXPECT(cls, "msd_derivatives", msd_derivatives(NULL, &s, &ld, &w, &d), MSD_ERR_NULL);
        EXPECT(cls, "msd_derivatives", msd_derivatives(&m, NULL, &ld, &w, &d), MSD_ERR_NULL);
        EXPECT(cls, "msd_derivatives", msd_derivatives(&m, &s, &ld, NULL, &d), MSD_ERR_NULL);
        EXPECT(cls, "msd_derivatives", msd_derivatives(&m, &s, &ld, &w, NULL), MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_derivatives");
        EXPECT(cls_ok, "msd_derivatives", msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
    }
    /* msd_step */
    {
        msd_step_info info;
        fill(&info, sizeof(info));
        const msd_step_options o = msd_step_options_default();
        g_add(&g, &info, sizeof(info), "the step info");
        g_add(&g, &s, sizeof(s), "the state");
        g_add(&g, &m, sizeof(m), "the model");
        g_add(&g, &ld, sizeof(ld), "the loads");
        EXPECT(cls, "msd_step", msd_step(NULL, &s, &ld, 0.01, &o, &w, &info), MSD_ERR_NULL);
        EXPECT(cls, "msd_step", msd_step(&m, NULL, &ld, 0.01, &o, &w, &info), MSD_ERR_NULL);
        EXPECT(cls, "msd_step", msd_step(&m, &s, &ld, 0.01, &o, NULL, &info), MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "msd_step");
        msd_state s2 = s;
        EXPECT(cls_ok, "msd_step", msd_step(&m, &s2, NULL, 0.01, NULL, &w, NULL), MSD_OK);
    }
    /* diagnostics */
    {
        double e, p[3], h[3], rc[3], vc[3], mm[MSD_MAX_DOF * MSD_MAX_DOF];
        fill(&e, sizeof(e));
        fill(p, sizeof(p));
        fill(h, sizeof(h));
        fill(rc, sizeof(rc));
        fill(vc, sizeof(vc));
        fill(mm, sizeof(mm));
        g_add(&g, &e, sizeof(e), "the output energy");
        g_add(&g, p, sizeof(p), "the output p");
        g_add(&g, h, sizeof(h), "the output h");
        g_add(&g, rc, sizeof(rc), "the output r_cm");
        g_add(&g, vc, sizeof(vc), "the output v_cm");
        g_add(&g, mm, sizeof(mm), "the output mass matrix");
        g_add(&g, &s, sizeof(s), "the state");
        g_add(&g, &m, sizeof(m), "the model");
        EXPECT(cls, "msd_kinetic_energy", msd_kinetic_energy(NULL, &s, &w, &e), MSD_ERR_NULL);
        EXPECT(cls, "msd_kinetic_energy", msd_kinetic_energy(&m, NULL, &w, &e), MSD_ERR_NULL);
        EXPECT(cls, "msd_kinetic_energy", msd_kinetic_energy(&m, &s, &w, NULL), MSD_ERR_NULL);
        EXPECT(cls, "msd_momentum_inertial", msd_momentum_inertial(NULL, &s, p, h),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_momentum_inertial", msd_momentum_inertial(&m, NULL, p, h),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_center_of_mass", msd_center_of_mass(NULL, &s, &w, rc, vc),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_center_of_mass", msd_center_of_mass(&m, NULL, &w, rc, vc),
               MSD_ERR_NULL);
        EXPECT(cls, "msd_mass_matrix", msd_mass_matrix(NULL, &s, &w, mm), MSD_ERR_NULL);
        EXPECT(cls, "msd_mass_matrix", msd_mass_matrix(&m, NULL, &w, mm), MSD_ERR_NULL);
        EXPECT(cls, "msd_mass_matrix", msd_mass_matrix(&m, &s, &w, NULL), MSD_ERR_NULL);
        G_DONE(&g, 1, cls, "diagnostics");
        EXPECT(cls_ok, "msd_momentum_inertial", msd_momentum_inertial(&m, &s, NULL, NULL),
               MSD_OK);
        EXPECT(cls_ok, "msd_center_of_mass", msd_center_of_mass(&m, &s, &w, NULL, NULL),
               MSD_OK);
    }
}

/* ---- unbuilt and corrupted models ---- */

static void every_function_rejects(const char *cls, const msd_model *bad, const msd_model *good,
                                   const msd_state *s)
{
    const msd_rates v = std_rates();
    try_state_set(cls, bad, POS, QB, THETA, &v, 0.0, MSD_ERR_MODEL);
    try_all_state_fns(cls, bad, s, NULL, MSD_ERR_MODEL);
    msd_loads ld;
    std_loads(good, &ld);
    const double pt[3] = {0.1, 0.0, 0.0}, f[3] = {0.0, 1.0, 0.0};
    guards g = {0};
    g_add(&g, &ld, sizeof(ld), "the loads");
    g_add(&g, bad, sizeof(*bad), "the model");
    EXPECT(cls, "msd_loads_add_force", msd_loads_add_force(&ld, bad, 0, pt, f), MSD_ERR_MODEL);
    EXPECT(cls, "msd_loads_add_couple", msd_loads_add_couple(&ld, bad, 0, f), MSD_ERR_MODEL);
    G_DONE(&g, 1, cls, "msd_loads_add_force/couple");
    const double mass = msd_model_mass(bad);
    CHECK(!(mass > 0.0));
    char got[40];
    snprintf(got, sizeof(got), "returns %g", mass);
    record_text(cls, "msd_model_mass", "no positive mass", got, !(mass > 0.0));
}

static void unbuilt_or_corrupted_model_is_rejected_by_every_function(void)
{
    msd_model good;
    std_model(&good);
    msd_state s;
    std_state(&good, &s);

    msd_model zero;
    memset(&zero, 0, sizeof(zero));
    every_function_rejects("zeroed (never built) model", &zero, &good, &s);

    msd_model junk;
    fill(&junk, sizeof(junk));
    every_function_rejects("garbage (0xA5 bytes) model", &junk, &good, &s);

    msd_model bad;
    memcpy(&bad, &good, sizeof(bad));
    bad.magic ^= 1u;
    every_function_rejects("corrupted model: magic changed", &bad, &good, &s);
    memcpy(&bad, &good, sizeof(bad));
    bad.n = MSD_MAX_LINKS + 1;
    every_function_rejects("corrupted model: n > MSD_MAX_LINKS or n < 0", &bad, &good, &s);
    bad.n = -1;
    every_function_rejects("corrupted model: n > MSD_MAX_LINKS or n < 0", &bad, &good, &s);
}

/* ---- corrupted models: every field msd_check_model checks ---- */

/* A built model with one checked field corrupted, rejected by every entry point. */
typedef void (*model_edit)(msd_model *m);

static void e_method_99(msd_model *m) { m->rates_method = 99; }
static void e_method_auto(msd_model *m) { m->rates_method = MSD_RATES_AUTO; }
static void e_form_99(msd_model *m) { m->form = 99; }
static void e_form_neg(msd_model *m) { m->form = (msd_form)-1; }
static void e_total_mass_0(msd_model *m) { m->mass_composite[0] = 0.0; }
static void e_composite_0(msd_model *m) { memset(m->mass_composite, 0, sizeof(m->mass_composite)); }
static void e_composite_nan(msd_model *m) { m->mass_composite[NL] = NAN; }
static void e_composite_ulp(msd_model *m)
{
    m->mass_composite[1] = nextafter(m->mass_composite[1], 0.0);
}
static void e_link_mass(msd_model *m) { m->link[1].body.mass *= 2.0; }
static void e_base_mass_inf(msd_model *m)
{
    m->base.mass = INFINITY;
    m->mass_composite[0] = INFINITY;
}
/* the composite masses summed consistently with an edited body mass */
static void resum(msd_model *m)
{
    double mass = 0.0;
    for (int k = m->n; k >= 0; --k) {
        mass += k == 0 ? m->base.mass : m->link[k - 1].body.mass;
        m->mass_composite[k] = mass;
    }
}
static void e_link_mass_neg_summed(msd_model *m)
{
    m->link[NL - 1].body.mass = -1.0;
    resum(m);
}
static void e_link_mass_inf_summed(msd_model *m)
{
    m->link[0].body.mass = INFINITY;
    resum(m);
}
static void e_total_zero_summed(msd_model *m)
{
    m->base.mass = -m->mass_composite[1];
    resum(m);
}
static void e_scale_nan(msd_model *m) { m->inertia_scale[2] = NAN; }
static void e_scale_inf(msd_model *m) { m->inertia_scale[1] = INFINITY; }
static void e_scale_0(msd_model *m) { m->inertia_scale[0] = 0.0; }
static void e_axis_kind(msd_model *m) { m->axis_kind[1] = 7; }
static void e_u_identity(msd_model *m) { m->U_identity[NL] = 2; }
static void e_turn_alpha(msd_model *m) { m->turn_alpha[2].kind = 99; }
static void e_turn_gamma(msd_model *m) { m->turn_gamma[1].kind = (msd_turn_kind)-1; }
static void e_n_wheels(msd_model *m) { m->n_wheels = MSD_MAX_WHEELS + 1; }
static void e_n_wheels_neg(msd_model *m) { m->n_wheels = -1; }
static void e_wheel_inertia_0(msd_model *m) { m->wheel_inertia[0] = 0.0; }
static void e_wheel_inertia_nan(msd_model *m) { m->wheel_inertia[0] = NAN; }
static void e_wheel_inertia_inf(msd_model *m) { m->wheel_inertia[0] = INFINITY; }
static void e_wheel_friction_neg(msd_model *m) { m->wheel_friction[0] = -1.0; }
static void e_wheel_friction_inf(msd_model *m) { m->wheel_friction[0] = INFINITY; }

typedef struct model_corruption {
    const char *cls;
    model_edit edit;
} model_corruption;

static const model_corruption CORRUPTIONS[] = {
    {"corrupted model: rates_method 99 or AUTO (never stored)", e_method_99},
    {"corrupted model: rates_method 99 or AUTO (never stored)", e_method_auto},
    {"corrupted model: form 99 or -1", e_form_99},
    {"corrupted model: form 99 or -1", e_form_neg},
    {"corrupted model: total mass (mass_composite[0]) 0", e_total_mass_0},
    {"corrupted model: mass_composite zeroed, NaN or 1 ulp off", e_composite_0},
    {"corrupted model: mass_composite zeroed, NaN or 1 ulp off", e_composite_nan},
    {"corrupted model: mass_composite zeroed, NaN or 1 ulp off", e_composite_ulp},
    {"corrupted model: a link mass changed without a rebuild", e_link_mass},
    {"corrupted model: base mass and total mass Inf", e_base_mass_inf},
    {"corrupted model: a body mass -1, Inf, or making the total 0, composites summed with it",
     e_link_mass_neg_summed},
    {"corrupted model: a body mass -1, Inf, or making the total 0, composites summed with it",
     e_link_mass_inf_summed},
    {"corrupted model: a body mass -1, Inf, or making the total 0, composites summed with it",
     e_total_zero_summed},
    {"corrupted model: inertia_scale NaN, Inf or 0", e_scale_nan},
    {"corrupted model: inertia_scale NaN, Inf or 0", e_scale_inf},
    {"corrupted model: inertia_scale NaN, Inf or 0", e_scale_0},
    {"corrupted model: axis_kind 7, U_identity 2, turn kind 99 or -1", e_axis_kind},
    {"corrupted model: axis_kind 7, U_identity 2, turn kind 99 or -1", e_u_identity},
    {"corrupted model: axis_kind 7, U_identity 2, turn kind 99 or -1", e_turn_alpha},
    {"corrupted model: axis_kind 7, U_identity 2, turn kind 99 or -1", e_turn_gamma},
    {"corrupted model: n_wheels > MSD_MAX_WHEELS or < 0", e_n_wheels},
    {"corrupted model: n_wheels > MSD_MAX_WHEELS or < 0", e_n_wheels_neg},
    {"corrupted model: wheel inertia 0, NaN or Inf, friction -1 or Inf", e_wheel_inertia_0},
    {"corrupted model: wheel inertia 0, NaN or Inf, friction -1 or Inf", e_wheel_inertia_nan},
    {"corrupted model: wheel inertia 0, NaN or Inf, friction -1 or Inf", e_wheel_inertia_inf},
    {"corrupted model: wheel inertia 0, NaN or Inf, friction -1 or Inf", e_wheel_friction_neg},
    {"corrupted model: wheel inertia 0, NaN or Inf, friction -1 or Inf", e_wheel_friction_inf},
};

/* The functions that change a model, given a corrupted one (a copy, compared after). */
static void model_changers_reject(const char *cls, const msd_model *bad, const msd_state *good_s)
{
    static msd_model m;
    msd_state s;
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    const double axis[3] = {0.0, 0.0, 1.0}, zero[3] = {0.0, 0.0, 0.0};
    double v[3], w[3];
    fill(v, sizeof(v));
    fill(w, sizeof(w));
    memcpy(&m, bad, sizeof(m));
    memcpy(&s, good_s, sizeof(s));
    guards g = {0};
    g_add(&g, &m, sizeof(m), "the model");
    g_add(&g, &s, sizeof(s), "the state");
    g_add(&g, v, sizeof(v), "the output v");
    g_add(&g, w, sizeof(w), "the output w");
    EXPECT(cls, "msd_model_rebuild", msd_model_rebuild(&m, &base, links, NL), MSD_ERR_MODEL);
    EXPECT(cls, "msd_model_add_wheel", msd_model_add_wheel(&m, axis, 0.1, 0.0), MSD_ERR_MODEL);
    EXPECT(cls, "msd_model_set_form", msd_model_set_form(&m, MSD_FORM_ORBIT), MSD_ERR_MODEL);
    EXPECT(cls, "msd_model_set_rates_method",
           msd_model_set_rates_method(&m, MSD_RATES_CHOLESKY), MSD_ERR_MODEL);
    EXPECT(cls, "msd_change_body",
           msd_change_body(&m, &s, 1, &links[0].body, MSD_CHANGE_KEEP_RATES), MSD_ERR_MODEL);
    EXPECT(cls, "msd_capture", msd_capture(&m, &s, 1, &links[0].body, zero, zero),
           MSD_ERR_MODEL);
    EXPECT(cls, "msd_release", msd_release(&m, &s, 1, &links[0].body, &links[1].body, v, w),
           MSD_ERR_MODEL);
    G_DONE(&g, 1, cls, "model changers");
}

static void model_with_a_corrupted_checked_field_is_rejected_by_every_function(void)
{
    static msd_model good, bad;
    std_model(&good);
    const double axis[3] = {1.0, 2.0, 2.0};
    CHECK_STATUS(msd_model_add_wheel(&good, axis, 0.05, 0.01), MSD_OK);
    msd_state s;
    std_state(&good, &s);
    const int count = (int)(sizeof(CORRUPTIONS) / sizeof(CORRUPTIONS[0]));
    for (int i = 0; i < count; ++i) {
        memcpy(&bad, &good, sizeof(bad));
        CORRUPTIONS[i].edit(&bad);
        every_function_rejects(CORRUPTIONS[i].cls, &bad, &good, &s);
        model_changers_reject(CORRUPTIONS[i].cls, &bad, &s);
    }
    /* and the same functions accept the good model (the corruption is what they reject) */
    const char *cls_ok = "model with a wheel, every checked field as built (valid)";
    try_all_state_fns(cls_ok, &good, &s, NULL, MSD_OK);
}

/* What the per-call check does not cover (msd.h, msd_model): a NaN in a precomputed matrix.
 * An evaluation must still fail rather than pass it on. */
static void e_j_int_nan(msd_model *m) { m->j_int[2].m[0][1] = NAN; }
static void e_c_int_nan(msd_model *m) { m->c_int[1][2] = NAN; }
static void e_b_int_inf(msd_model *m) { m->b_int[2][0] = INFINITY; }
static void e_theta_offset_nan(msd_model *m) { m->theta_offset[1] = NAN; }
static void e_turn_c_nan(msd_model *m)
{
    m->turn_alpha[2].kind = MSD_TURN_GENERAL;
    m->turn_alpha[2].c = NAN;
}
static void e_spring_nan(msd_model *m) { m->link[1].spring_k = NAN; }

static void nan_in_an_unchecked_constant_fails_the_evaluation(void)
{
    static msd_model good, bad;
    std_model(&good);
    msd_state s;
    std_state(&good, &s);
    const model_edit edits[] = {e_j_int_nan, e_c_int_nan, e_b_int_inf, e_theta_offset_nan,
                                e_turn_c_nan, e_spring_nan};
    const char *cls = "NaN/Inf in j_int, c_int, b_int, theta_offset, a turn cosine or a spring "
                      "(not checked per call)";
    for (size_t i = 0; i < sizeof(edits) / sizeof(edits[0]); ++i) {
        for (int method = MSD_RATES_CHOLESKY; method <= MSD_RATES_ARTICULATED; ++method) {
            memcpy(&bad, &good, sizeof(bad));
            CHECK_STATUS(msd_model_set_rates_method(&bad, (msd_rates_method)method), MSD_OK);
            edits[i](&bad);
            CHECK(msd_model_mass(&bad) > 0.0); /* passes the per-call check */
            for (int fn = F_DERIV; fn <= F_STEP_RK4; ++fn) {
                static msd_work work;
                msd_state st = s, deriv;
                fill(&deriv, sizeof(deriv));
                guards g = {0};
                g_add(&g, &st, sizeof(st), "the state");
                g_add(&g, &bad, sizeof(bad), "the model");
                g_add(&g, &deriv, sizeof(deriv), "the output derivative");
                const msd_status got = fn == F_DERIV
                                           ? msd_derivatives(&bad, &st, NULL, &work, &deriv)
                                           : msd_step(&bad, &st, NULL, 0.01, NULL, &work, NULL);
                const int ok = got == MSD_ERR_NONFINITE || got == MSD_ERR_SINGULAR;
                record_text(cls, FN_NAME[fn], "MSD_ERR_NONFINITE or MSD_ERR_SINGULAR",
                            ok ? "as expected" : status_name(got), ok);
                CHECK_MSG(ok, "edit %d, method %d: %s", (int)i, method, msd_status_str(got));
                G_DONE(&g, 1, cls, FN_NAME[fn]);
            }
        }
    }
}

/* ---- mass changes: the bodies given to msd_change_body, msd_capture, msd_release ---- */

/* The split of link 2 of the standard model used below: a part and the remaining body, both
 * computed here from the body (independently of the library's merge). */
static void std_split(const msd_body *b, msd_body *rem, msd_body *part)
{
    memset(part, 0, sizeof(*part));
    part->mass = 0.3 * b->mass;
    const double dc[3] = {0.05, -0.02, 0.01};
    for (int i = 0; i < 3; ++i) {
        part->com[i] = b->com[i] + dc[i];
    }
    diag_inertia(part->inertia, 0.02 * b->inertia[0][0], 0.025 * b->inertia[1][1],
                 0.03 * b->inertia[2][2]);
    *rem = *b;
    rem->mass = b->mass - part->mass;
    for (int i = 0; i < 3; ++i) {
        rem->com[i] = (b->mass * b->com[i] - part->mass * part->com[i]) / rem->mass;
    }
    /* second moments about the origin subtract: I_r = J_b - J_p - m_r ((c.c) 1 - c c^T)_r */
    const msd_body *bs[3] = {b, part, rem};
    double J[3][3][3];
    for (int p = 0; p < 3; ++p) {
        const double *c = bs[p]->com;
        const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                J[p][i][j] = bs[p]->mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
            }
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            rem->inertia[i][j] = (b->inertia[i][j] + J[0][i][j]) -
                                 (part->inertia[i][j] + J[1][i][j]) - J[2][i][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            rem->inertia[i][j] = rem->inertia[j][i] =
                0.5 * (rem->inertia[i][j] + rem->inertia[j][i]);
        }
    }
}

#define SPLIT_BODY 2

static void try_release(const char *cls, const msd_body *rem, const msd_body *part,
                        msd_status want)
{
    static msd_model m;
    msd_state s;
    std_model(&m);
    std_state(&m, &s);
    double v[3], w[3];
    fill(v, sizeof(v));
    fill(w, sizeof(w));
    guards g = {0};
    g_add(&g, &m, sizeof(m), "the model");
    g_add(&g, &s, sizeof(s), "the state");
    g_add(&g, v, sizeof(v), "the output v");
    g_add(&g, w, sizeof(w), "the output w");
    g_add(&g, rem, sizeof(*rem), "remaining (const input)");
    g_add(&g, part, sizeof(*part), "part (const input)");
    const msd_status got = msd_release(&m, &s, SPLIT_BODY, rem, part, v, w);
    EXPECT(cls, "msd_release", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_release");
}

static void try_capture(const char *cls, const msd_body *target, msd_status want)
{
    static msd_model m;
    msd_state s;
    std_model(&m);
    std_state(&m, &s);
    const double v[3] = {0.01, -0.02, 0.03}, w[3] = {0.0, 0.05, -0.01};
    guards g = {0};
    g_add(&g, &m, sizeof(m), "the model");
    g_add(&g, &s, sizeof(s), "the state");
    g_add(&g, target, sizeof(*target), "target (const input)");
    const msd_status got = msd_capture(&m, &s, SPLIT_BODY, target, v, w);
    EXPECT(cls, "msd_capture", got, want);
    G_DONE(&g, got != MSD_OK, cls, "msd_capture");
}

static void try_change(const char *cls, const msd_body *props, msd_status want)
{
    for (int mode = MSD_CHANGE_KEEP_RATES; mode <= MSD_CHANGE_KEEP_MOMENTA; ++mode) {
        static msd_model m;
        msd_state s;
        std_model(&m);
        std_state(&m, &s);
        guards g = {0};
        g_add(&g, &m, sizeof(m), "the model");
        g_add(&g, &s, sizeof(s), "the state");
        g_add(&g, props, sizeof(*props), "props (const input)");
        const msd_status got = msd_change_body(&m, &s, SPLIT_BODY, props, (msd_change_mode)mode);
        EXPECT(cls, "msd_change_body", got, want);
        G_DONE(&g, got != MSD_OK, cls, "msd_change_body");
    }
}

/* b edited by each bad-body class, given to every mass-change function in each role */
static void try_bad_body(const char *cls, void (*edit)(msd_body *b), msd_status want)
{
    static msd_model m;
    std_model(&m);
    const msd_body *b = &m.link[SPLIT_BODY - 1].body;
    msd_body rem, part, x;
    std_split(b, &rem, &part);
    x = part;
    edit(&x);
    try_release(cls, &rem, &x, want); /* as the part */
    try_capture(cls, &x, want);      /* as the target */
    x = rem;
    edit(&x);
    try_release(cls, &x, &part, want); /* as the remaining body */
    x = *b;
    edit(&x);
    try_change(cls, &x, want); /* as the new properties */
}

static void b_mass_0(msd_body *b) { b->mass = 0.0; }
static void b_mass_neg(msd_body *b) { b->mass = -1.0; }
static void b_mass_negzero(msd_body *b) { b->mass = -0.0; }
static void b_mass_nan(msd_body *b) { b->mass = NAN; }
static void b_com_inf(msd_body *b) { b->com[1] = INFINITY; }
static void b_inertia_nan(msd_body *b) { b->inertia[2][0] = NAN; }
static void b_not_pd(msd_body *b) { diag_inertia(b->inertia, 1.0, 1.0, -1.0); }
static void b_zero_moment(msd_body *b) { diag_inertia(b->inertia, 0.0, 1.0, 1.0); }
static void b_triangle(msd_body *b) { diag_inertia(b->inertia, 1.0, 1.0, 3.0); }
static void b_asym(msd_body *b)
{
    diag_inertia(b->inertia, 1.0, 1.2, 1.5);
    b->inertia[0][1] = 0.1;
}

static void mass_change_with_an_invalid_body_is_rejected_and_untouched(void)
{
    try_bad_body("mass-change body of mass 0, -0.0 or -1 (part, target, remaining, new props)",
                 b_mass_0, MSD_ERR_MASS);
    try_bad_body("mass-change body of mass 0, -0.0 or -1 (part, target, remaining, new props)",
                 b_mass_negzero, MSD_ERR_MASS);
    try_bad_body("mass-change body of mass 0, -0.0 or -1 (part, target, remaining, new props)",
                 b_mass_neg, MSD_ERR_MASS);
    try_bad_body("mass-change body with NaN/Inf mass, com or inertia", b_mass_nan,
                 MSD_ERR_NONFINITE);
    try_bad_body("mass-change body with NaN/Inf mass, com or inertia", b_com_inf,
                 MSD_ERR_NONFINITE);
    try_bad_body("mass-change body with NaN/Inf mass, com or inertia", b_inertia_nan,
                 MSD_ERR_NONFINITE);
    try_bad_body("mass-change body inertia not positive definite, asymmetric or breaking the "
                 "triangle inequality", b_not_pd, MSD_ERR_INERTIA);
    try_bad_body("mass-change body inertia not positive definite, asymmetric or breaking the "
                 "triangle inequality", b_zero_moment, MSD_ERR_INERTIA);
    try_bad_body("mass-change body inertia not positive definite, asymmetric or breaking the "
                 "triangle inequality", b_triangle, MSD_ERR_INERTIA);
    try_bad_body("mass-change body inertia not positive definite, asymmetric or breaking the "
                 "triangle inequality", b_asym, MSD_ERR_INERTIA);
}

static void release_whose_parts_do_not_make_the_body_is_rejected_and_untouched(void)
{
    static msd_model m;
    std_model(&m);
    const msd_body *b = &m.link[SPLIT_BODY - 1].body;
    msd_body rem, part, x;
    std_split(b, &rem, &part);
    try_release("release: remaining + part is the body (valid)", &rem, &part, MSD_OK);
    /* a part of 1e308 kg, or twice the body's mass, with a valid remaining body: mass created */
    x = part;
    x.mass = 1e308;
    try_release("release: part of 1e308 kg or heavier than the body (mass created)", &rem, &x,
                MSD_ERR_MASS);
    x.mass = 2.0 * b->mass;
    try_release("release: part of 1e308 kg or heavier than the body (mass created)", &rem, &x,
                MSD_ERR_MASS);
    /* the masses sum to 1e-9 relative, no more */
    x = part;
    x.mass *= 1.0 + 1e-8;
    try_release("release: masses of remaining + part off by 1e-8 of the part", &rem, &x,
                MSD_ERR_MASS);
    /* masses sum, centre of mass off by 1 mm */
    x = part;
    x.com[0] += 1e-3;
    try_release("release: first or second moments of remaining + part not the body's", &rem, &x,
                MSD_ERR_INERTIA);
    /* masses and centres of mass sum, inertia off by 1e-6 */
    x = part;
    x.inertia[1][1] *= 1.0 + 1e-6;
    try_release("release: first or second moments of remaining + part not the body's", &rem, &x,
                MSD_ERR_INERTIA);
    /* the whole body as the part, and a remaining body of positive mass: mass created */
    try_release("release: part of 1e308 kg or heavier than the body (mass created)", &rem, b,
                MSD_ERR_MASS);
    /* a part 1e200 m away: its second moment overflows */
    x = part;
    x.com[2] = 1e200;
    try_release("release: part whose second moment overflows (com 1e200 m)", &rem, &x,
                MSD_ERR_NONFINITE);
    /* a part whose inertia exceeds the body's: the exact difference body - part (the same
     * masses and centres of mass, I_r lowered by what the part's inertia grew) is no body */
    msd_body big = part, rb = rem;
    diag_inertia(big.inertia, 2.0 * b->inertia[0][0], 2.0 * b->inertia[1][1],
                 2.0 * b->inertia[2][2]);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            rb.inertia[i][j] = rem.inertia[i][j] - (big.inertia[i][j] - part.inertia[i][j]);
        }
    }
    try_release("release: remaining = body - part is no body (inertia not positive definite)",
                &rb, &big, MSD_ERR_INERTIA);
}

/* ---- states ---- */

typedef struct state_field {
    const char *name;
    size_t offset;
    int len; /* 0: n entries */
} state_field;

static const state_field STATE_FIELDS[] = {
    {"P0", offsetof(msd_state, P0), 3},
    {"H0", offsetof(msd_state, H0), 3},
    {"Ha", offsetof(msd_state, Ha), 0},
    {"r_inertial", offsetof(msd_state, r_inertial), 3},
    {"q_base", offsetof(msd_state, q_base), 4},
    {"theta", offsetof(msd_state, theta), 0},
    {"t", offsetof(msd_state, t), 1},
};

static void nonfinite_state_is_rejected_by_every_function_and_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state good;
    std_state(&m, &good);
    msd_loads ld;
    std_loads(&m, &ld);
    for (size_t f = 0; f < sizeof(STATE_FIELDS) / sizeof(STATE_FIELDS[0]); ++f) {
        const state_field *sf = &STATE_FIELDS[f];
        const int len = sf->len > 0 ? sf->len : NL;
        char cls[96];
        snprintf(cls, sizeof(cls), "NaN/Inf in state.%s", sf->name);
        for (int i = 0; i < len; ++i) {
            for (int v = 0; v < 3; ++v) {
                msd_state bad;
                memcpy(&bad, &good, sizeof(bad));
                double *p = (double *)(void *)((char *)&bad + sf->offset);
                p[i] = NONFINITE[v];
                try_all_state_fns(cls, &m, &bad, &ld, MSD_ERR_NONFINITE);
            }
        }
    }
    /* entries past n are not part of the state */
    msd_state past;
    memcpy(&past, &good, sizeof(past));
    past.Ha[NL] = NAN;
    past.theta[NL] = INFINITY;
    try_all_state_fns("NaN in state.Ha/theta past n (valid)", &m, &past, &ld, MSD_OK);
}

static void state_set_with_nonfinite_input_is_rejected_and_untouched(void)
{
    msd_model m;
    std_model(&m);
    const msd_rates v = std_rates();
    for (int k = 0; k < 3; ++k) {
        const double x = NONFINITE[k];
        for (int i = 0; i < 3; ++i) {
            double r[3] = {POS[0], POS[1], POS[2]};
            r[i] = x;
            try_state_set("NaN/Inf r_inertial", &m, r, QB, THETA, &v, 0.0, MSD_ERR_NONFINITE);
        }
        for (int i = 0; i < 4; ++i) {
            double q[4] = {QB[0], QB[1], QB[2], QB[3]};
            q[i] = x;
            try_state_set("NaN/Inf q_base", &m, POS, q, THETA, &v, 0.0, MSD_ERR_NONFINITE);
        }
        for (int i = 0; i < NL; ++i) {
            double th[NL] = {THETA[0], THETA[1], THETA[2]};
            th[i] = x;
            try_state_set("NaN/Inf theta", &m, POS, QB, th, &v, 0.0, MSD_ERR_NONFINITE);
        }
        for (int i = 0; i < 6 + NL; ++i) {
            msd_rates bad = v;
            if (i < 3) {
                bad.v_base[i] = x;
            } else if (i < 6) {
                bad.w_base[i - 3] = x;
            } else {
                bad.thetadot[i - 6] = x;
            }
            try_state_set("NaN/Inf rates", &m, POS, QB, THETA, &bad, 0.0, MSD_ERR_NONFINITE);
        }
        try_state_set("NaN/Inf t", &m, POS, QB, THETA, &v, x, MSD_ERR_NONFINITE);
    }
    /* finite rates whose momenta p = M V overflow */
    msd_rates huge = v;
    for (int i = 0; i < 3; ++i) {
        huge.v_base[i] = 1e307;
        huge.w_base[i] = -1e307;
    }
    try_state_set("finite rates whose momenta overflow (1e307)", &m, POS, QB, THETA, &huge, 0.0,
                  MSD_ERR_NONFINITE);
}

static void state_quaternion_far_from_unit_is_rejected_and_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state good;
    std_state(&m, &good);
    msd_loads ld;
    std_loads(&m, &ld);
    const msd_rates v = std_rates();
    const double scales[] = {1.01, 0.99, 1.0 + 2e-6, 0.0};
    for (size_t i = 0; i < sizeof(scales) / sizeof(scales[0]); ++i) {
        const char *cls = "state q_base far from unit norm: 1.01, 0.99, 1+2e-6, 0";
        msd_state bad;
        memcpy(&bad, &good, sizeof(bad));
        double q[4];
        for (int j = 0; j < 4; ++j) {
            bad.q_base[j] *= scales[i];
            q[j] = QB[j] * scales[i];
        }
        try_all_state_fns(cls, &m, &bad, &ld, MSD_ERR_QUATERNION);
        try_state_set(cls, &m, POS, q, THETA, &v, 0.0, MSD_ERR_QUATERNION);
    }
    /* within 1e-6: accepted */
    msd_state near;
    memcpy(&near, &good, sizeof(near));
    double q[4];
    for (int j = 0; j < 4; ++j) {
        near.q_base[j] *= 1.0 + 5e-7;
        q[j] = QB[j] * (1.0 - 5e-7);
    }
    const char *cls_ok = "state q_base of norm 1 +- 5e-7 (valid)";
    try_all_state_fns(cls_ok, &m, &near, &ld, MSD_OK);
    try_state_set(cls_ok, &m, POS, q, THETA, &v, 0.0, MSD_OK);
}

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

/* ---- aliasing (msd.h, ALIASING) ---- */

/* Calls with an argument that shares bytes with the workspace: MSD_ERR_ALIAS, with the
 * workspace (which holds the argument) and the state untouched. */
#define ALIAS_CLS "an argument overlapping the workspace (e.g. loads = &work->loads)"

static void arguments_overlapping_the_workspace_are_rejected_and_untouched(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    static msd_work w, w0;
    std_loads(&m, &w.loads);
    w0 = w;
    const msd_state s0 = s;
    msd_state d;
    msd_step_options o45 = rk45_adaptive();
    double rc[3];
    const char *fns[12] = {"msd_derivatives", "msd_step", "msd_step", "msd_rates_get",
                           "msd_base_position", "msd_kinetic_energy", "msd_center_of_mass",
                           "msd_center_of_mass", "msd_axial_inertias", "msd_mass_matrix",
                           "msd_derivatives", "msd_step"};
    for (int i = 0; i < 12; ++i) {
        msd_status got = MSD_OK;
        switch (i) {
        case 0: got = msd_derivatives(&m, &s, &w.loads, &w, &d); break;
        case 10: got = msd_derivatives(&m, &s, NULL, &w, (msd_state *)(void *)w.M); break;
        case 11:
            got = msd_step(&m, &s, NULL, 0.01, (const msd_step_options *)(const void *)w.E, &w,
                           NULL);
            break;
        case 1: got = msd_step(&m, &s, &w.loads, 0.01, NULL, &w, NULL); break;
        case 2:
            got = msd_step(&m, &s, NULL, 0.01, &o45, &w, (msd_step_info *)(void *)w.D_inv);
            break;
        case 3: got = msd_rates_get(&m, &s, &w, &w.rates); break;
        case 4: got = msd_base_position(&m, &s, &w, w.v_cm); break;
        case 5: got = msd_kinetic_energy(&m, &s, &w, &w.D_inv[0]); break;
        case 6: got = msd_center_of_mass(&m, &s, &w, rc, w.v_cm); break;
        case 7: got = msd_center_of_mass(&m, &s, &w, w.v_cm, NULL); break;
        case 8: got = msd_axial_inertias(&m, &s, &w, w.Ja); break;
        default: got = msd_mass_matrix(&m, &s, &w, &w.M[0][0]); break;
        }
        EXPECT(ALIAS_CLS, fns[i], got, MSD_ERR_ALIAS);
        CHECK_MSG(memcmp(&w, &w0, sizeof(w)) == 0 && memcmp(&s, &s0, sizeof(s)) == 0,
                  "%s touched the workspace or the state", fns[i]);
    }
    /* a model (a state) sharing one double with the start (the end) of the workspace, in
     * allocated storage; then the same objects just apart, which is valid */
    const size_t ms = sizeof(msd_model), ws = sizeof(msd_work), ss = sizeof(msd_state);
    unsigned char *buf = malloc(ms + ws + ss);
    CHECK(buf != NULL);
    for (int apart = 0; apart < 2 && buf != NULL; ++apart) {
        const size_t back = apart ? 0 : sizeof(double);
        msd_model *mb = (msd_model *)(void *)(buf + back);
        msd_work *wb = (msd_work *)(void *)(buf + ms);
        msd_state *sb = (msd_state *)(void *)(buf + ms + ws - back);
        memset(wb, 0, ws);
        memcpy(sb, &s, ss);
        memcpy(mb, &m, ms);
        const char *cls = apart ? "a model and a state just apart from the workspace (valid)"
                                : "a model or a state sharing 8 bytes with the workspace";
        const msd_status want = apart ? MSD_OK : MSD_ERR_ALIAS;
        EXPECT(cls, "msd_derivatives", msd_derivatives(&m, sb, NULL, wb, &d), want);
        EXPECT(cls, "msd_derivatives", msd_derivatives(mb, &s, NULL, wb, &d), want);
        msd_rates r;
        EXPECT(cls, "msd_rates_get", msd_rates_get(&m, sb, wb, &r), want);
        EXPECT(cls, "msd_step", msd_step(mb, &s, NULL, 0.01, NULL, wb, NULL), want);
        EXPECT(cls, "msd_step", msd_step(&m, sb, NULL, 0.01, NULL, wb, NULL), want);
        s = s0;
        *sb = s0;
        double x[MSD_MAX_DOF * MSD_MAX_DOF];
        for (int k = 0; k < 2; ++k) {
            const msd_model *mk = k == 0 ? mb : &m;
            const msd_state *sk = k == 0 ? &s : sb;
            EXPECT(cls, "msd_rates_get", msd_rates_get(mk, sk, wb, &r), want);
            EXPECT(cls, "msd_base_position", msd_base_position(mk, sk, wb, x), want);
            EXPECT(cls, "msd_kinetic_energy", msd_kinetic_energy(mk, sk, wb, x), want);
            EXPECT(cls, "msd_center_of_mass", msd_center_of_mass(mk, sk, wb, x, NULL), want);
            EXPECT(cls, "msd_axial_inertias", msd_axial_inertias(mk, sk, wb, x), want);
            EXPECT(cls, "msd_mass_matrix", msd_mass_matrix(mk, sk, wb, x), want);
        }
        if (!apart) {
            CHECK(memcmp(sb, &s0, ss) == 0 && memcmp(mb, &m, ms) == 0);
        }
        s = s0;
    }
    free(buf);
    double x[MSD_MAX_LINKS];
    EXPECT("NULL required pointer", "msd_axial_inertias", msd_axial_inertias(NULL, &s, NULL, x),
           MSD_ERR_NULL);
    /* the URDF parser is the loaders' workspace: the model, err or text elsewhere in it */
    static msd_urdf_parser p;
    static msd_model um;
    msd_urdf_error err;
    const char *xml = "<robot name=\"r\"><link name=\"b\"><inertial><mass value=\"1\"/>"
                      "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" "
                      "iyz=\"0\"/></inertial></link></robot>";
    const size_t len = strlen(xml);
    memcpy(p.text, xml, len);
    EXPECT("URDF text in the parser's own text buffer (valid)", "msd_urdf_load_string",
           msd_urdf_load_string(&p, p.text, len, &um, &err), MSD_OK);
    memcpy(p.context, xml, 40);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string", msd_urdf_load_string(&p, p.context, 40, &um, &err),
           MSD_ERR_ALIAS);
    CHECK(err.status == MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string",
           msd_urdf_load_string(&p, xml, len, &p.scratch, &err), MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string", msd_urdf_load_string(&p, xml, len, &um, &p.err),
           MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_file", msd_urdf_load_file(&p, "x.urdf", &p.scratch, NULL),
           MSD_ERR_ALIAS);
    char name[600] = "arm";
    EXPECT("URDF text written over its own robot name or model", "msd_urdf_write_string",
           msd_urdf_write_string(&um, name, name, sizeof(name), NULL), MSD_ERR_ALIAS);
    CHECK(strcmp(name, "arm") == 0);
    const msd_model um0 = um;
    EXPECT("URDF text written over its own robot name or model", "msd_urdf_write_string",
           msd_urdf_write_string(&um, NULL, (char *)(void *)&um, sizeof(um), NULL),
           MSD_ERR_ALIAS);
    CHECK(memcmp(&um, &um0, sizeof(um)) == 0);
    EXPECT("URDF output buffer of size 0 at its robot name (too small, not aliased)",
           "msd_urdf_write_string", msd_urdf_write_string(&um, name, name, 0, NULL),
           MSD_ERR_CAPACITY);
}

/* ---- status strings ---- */

static void status_strings_are_distinct_and_named(void)
{
    const int before = tu_failures;
    CHECK_MSG(MSD_STATUS_COUNT == STATUS_NAMES,
              "msd.h has %d status codes, this test names %d: update STATUS_NAME",
              (int)MSD_STATUS_COUNT, STATUS_NAMES);
    for (int i = 0; i < (int)MSD_STATUS_COUNT && i < STATUS_NAMES; ++i) {
        const char *s = msd_status_str((msd_status)i);
        CHECK(s != NULL);
        if (s == NULL) {
            continue;
        }
        const size_t len = strlen(STATUS_NAME[i]);
        CHECK_MSG(strncmp(s, STATUS_NAME[i], len) == 0 && (s[len] == ':' || s[len] == '\0'),
                  "msd_status_str(%d) = \"%s\" does not start with %s", i, s, STATUS_NAME[i]);
        CHECK_MSG(strcmp(s, "unknown msd_status") != 0, "code %d is unknown", i);
        for (int j = 0; j < i; ++j) {
            const char *t = msd_status_str((msd_status)j);
            CHECK_MSG(t != NULL && strcmp(s, t) != 0, "codes %d and %d share \"%s\"", i, j, s);
        }
    }
    for (int i = 0; i < (int)MSD_STATUS_COUNT && i < STATUS_NAMES; ++i) {
        CHECK_MSG(strcmp(msd_status_name((msd_status)i), STATUS_NAME[i]) == 0,
                  "msd_status_name(%d) = \"%s\", expected %s", i,
                  msd_status_name((msd_status)i), STATUS_NAME[i]);
    }
    CHECK(strcmp(msd_status_name(MSD_STATUS_COUNT), "MSD_STATUS_UNKNOWN") == 0);
    CHECK(strcmp(msd_status_name((msd_status)-1), "MSD_STATUS_UNKNOWN") == 0);
    record_text("msd_status_str of each code 0..MSD_STATUS_COUNT-1", "msd_status_str",
                "distinct, \"<enum name>: ...\"", before == tu_failures ? "as expected" : "NO",
                before == tu_failures);
    const msd_status unknown[] = {MSD_STATUS_COUNT, (msd_status)-1, (msd_status)1000};
    for (size_t i = 0; i < sizeof(unknown) / sizeof(unknown[0]); ++i) {
        const char *s = msd_status_str(unknown[i]);
        const int ok = s != NULL && strcmp(s, "unknown msd_status") == 0;
        CHECK(ok);
        record_text("msd_status_str of MSD_STATUS_COUNT, -1, 1000", "msd_status_str",
                    "\"unknown msd_status\"", s != NULL ? s : "NULL", ok);
    }
}

/* ---- extreme but valid values ---- */

static void make_scaled(double base_mass, double link_mass, msd_body *base, msd_link links[NL])
{
    std_bodies(base, links);
    base->mass = base_mass;
    rotated_inertia(base->inertia, 0.4 * base_mass, 0.5 * base_mass, 0.6 * base_mass);
    for (int k = 0; k < NL; ++k) {
        links[k].body.mass = link_mass;
        rotated_inertia(links[k].body.inertia, 0.02 * link_mass, 0.03 * link_mass,
                        0.04 * link_mass);
    }
}

static void huge_and_tiny_valid_values_are_accepted(void)
{
    /* (a 1e-6 kg base under 1e6 kg links is not here: that mass ratio of 1e12 makes the
     * base-only mode singular to working precision) */
    const double masses[][2] = {{1e-6, 1e-6}, {1e6, 1e6}, {1e6, 1e-6}, {1e-6, 1.0}, {1.0, 1e6}};
    for (size_t i = 0; i < sizeof(masses) / sizeof(masses[0]); ++i) {
        const char *cls = "masses 1e-6 and 1e6 kg, inertia to scale (valid)";
        msd_body base;
        msd_link links[NL];
        make_scaled(masses[i][0], masses[i][1], &base, links);
        try_build(cls, &base, links, NL, MSD_OK);
        msd_model m;
        if (msd_model_build(&m, &base, links, NL) != MSD_OK) {
            continue;
        }
        CHECK_CLOSE(msd_model_mass(&m), masses[i][0] + NL * masses[i][1], 1e-15, 0.0);
        msd_rates v = std_rates();
        try_state_set(cls, &m, POS, QB, THETA, &v, 0.0, MSD_OK);
        msd_state s;
        if (msd_state_set(&m, POS, QB, THETA, &v, 0.0, &s) != MSD_OK) {
            continue;
        }
        msd_loads ld;
        std_loads(&m, &ld);
        try_all_state_fns(cls, &m, &s, &ld, MSD_OK);
    }
    /* large and small lengths, positions and times */
    msd_body base;
    msd_link links[NL];
    std_bodies(&base, links);
    links[0].b[0] = 1e3;
    links[1].b[1] = -1e-6;
    links[2].body.com[2] = 1e-9;
    const char *cls = "offsets 1e3 and 1e-6 m, position 1e9 m, t = 1e9 s (valid)";
    try_build(cls, &base, links, NL, MSD_OK);
    msd_model m;
    msd_state s;
    if (msd_model_build(&m, &base, links, NL) == MSD_OK) {
        const double far[3] = {1e9, -1e9, 4e8};
        msd_rates v = std_rates();
        try_state_set(cls, &m, far, QB, THETA, &v, 1e9, MSD_OK);
        if (msd_state_set(&m, far, QB, THETA, &v, 1e9, &s) == MSD_OK) {
            try_all_state_fns(cls, &m, &s, NULL, MSD_OK);
        }
    }
}

/* MSD_ERR_NONFINITE also covers Inf "produced by the evaluation": a finite but extreme state
 * whose diagnostics overflow must not report MSD_OK with an infinite result. */
static void diagnostics_whose_result_overflows_report_nonfinite(void)
{
    msd_model m;
    std_model(&m);
    msd_state s;
    std_state(&m, &s);
    s.P0[0] = 1e300;
    s.P0[1] = -1e300;
    s.r_inertial[2] = 1e300;
    const char *cls = "finite state whose result overflows (P0 = 1e300, r = 1e300)";
    try_state_fn(F_KE, cls, &m, &s, NULL, MSD_ERR_NONFINITE);
    try_state_fn(F_MOM, cls, &m, &s, NULL, MSD_ERR_NONFINITE);
}

int main(void)
{
    RUN(model_with_nonpositive_mass_is_rejected_and_untouched);
    RUN(model_with_nonfinite_values_is_rejected_and_untouched);
    RUN(model_with_asymmetric_inertia_is_rejected_and_untouched);
    RUN(inertia_with_last_bit_asymmetry_is_accepted);
    RUN(model_with_non_positive_definite_inertia_is_rejected_and_untouched);
    RUN(model_with_inertia_breaking_triangle_inequality_is_rejected_and_untouched);
    RUN(lamina_inertia_on_the_triangle_equality_is_accepted);
    RUN(model_with_zero_or_tiny_axis_is_rejected_and_untouched);
    RUN(axis_of_any_finite_length_above_1e9_is_accepted_and_normalised);
    RUN(axis_of_huge_finite_length_is_normalised_not_collapsed);
    RUN(link_quaternion_far_from_unit_is_rejected_and_untouched);
    RUN(link_quaternion_within_1e6_of_unit_is_accepted_and_normalised);
    RUN(model_with_bad_link_count_is_rejected_and_untouched);
    RUN(model_rebuilt_from_its_own_fields_is_valid_and_unchanged);
    RUN(unterminated_names_are_accepted_and_terminated);
    RUN(null_pointers_are_rejected_and_nothing_is_touched);
    RUN(unbuilt_or_corrupted_model_is_rejected_by_every_function);
    RUN(model_with_a_corrupted_checked_field_is_rejected_by_every_function);
    RUN(nan_in_an_unchecked_constant_fails_the_evaluation);
    RUN(mass_change_with_an_invalid_body_is_rejected_and_untouched);
    RUN(release_whose_parts_do_not_make_the_body_is_rejected_and_untouched);
    RUN(nonfinite_state_is_rejected_by_every_function_and_untouched);
    RUN(state_set_with_nonfinite_input_is_rejected_and_untouched);
    RUN(state_quaternion_far_from_unit_is_rejected_and_untouched);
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
    RUN(arguments_overlapping_the_workspace_are_rejected_and_untouched);
    RUN(status_strings_are_distinct_and_named);
    RUN(huge_and_tiny_valid_values_are_accepted);
    RUN(diagnostics_whose_result_overflows_report_nonfinite);
    print_table();
    return TU_RESULT();
}
