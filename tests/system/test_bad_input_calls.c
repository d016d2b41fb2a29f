/* test_bad_input_calls.c - bad input to every public function at once: NULL pointers, a model
 * that was not built or whose checked fields are corrupted, NaN in an unchecked constant
 * (MSD_ERR_NONFINITE or MSD_ERR_SINGULAR from the evaluation), each with nothing touched.  Outputs are
 * pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and compared with memcmp. At
 * the end a markdown table of every class tried and the status it got is printed to stdout
 * (support/test_bad_input.h). */
#include "test_bad_input.h"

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

static void e_offset_nan(msd_model *m) { m->turn_offset[1].s = NAN; }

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
    const model_edit edits[] = {e_j_int_nan, e_c_int_nan, e_b_int_inf, e_offset_nan,
                                e_turn_c_nan, e_spring_nan};
    const char *cls = "NaN/Inf in j_int, c_int, b_int, an offset turn, a turn cosine or a spring "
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

int main(void)
{
    RUN(null_pointers_are_rejected_and_nothing_is_touched);
    RUN(unbuilt_or_corrupted_model_is_rejected_by_every_function);
    RUN(model_with_a_corrupted_checked_field_is_rejected_by_every_function);
    RUN(nan_in_an_unchecked_constant_fails_the_evaluation);
    print_table();
    return TU_RESULT();
}
