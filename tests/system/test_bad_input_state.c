/* test_bad_input_state.c - bad input to the mass changes (msd_change_body, msd_capture,
 * msd_release) and to the state: invalid bodies and parts, non-finite states to every
 * function, msd_state_set with non-finite input, quaternions far from unit norm; each with
 * its status and nothing touched.  Outputs are
 * pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and compared with memcmp. At
 * the end a markdown table of every class tried and the status it got is printed to stdout
 * (support/test_bad_input.h). */
#include "test_bad_input.h"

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
    {"t_lo", offsetof(msd_state, t_lo), 1},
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
    /* the clock's remainder above |t| 2^-53 (msd.h, THE CLOCK): MSD_ERR_DT */
    {
        msd_state bad;
        memcpy(&bad, &good, sizeof(bad));
        bad.t = 100.0;
        bad.t_lo = 1e-13; /* ulp(100) = 1.4e-14 */
        try_all_state_fns("state t_lo above |t| 2^-53 (t 100 s, t_lo 1e-13 s)", &m, &bad, &ld,
                          MSD_ERR_DT);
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

int main(void)
{
    RUN(mass_change_with_an_invalid_body_is_rejected_and_untouched);
    RUN(release_whose_parts_do_not_make_the_body_is_rejected_and_untouched);
    RUN(nonfinite_state_is_rejected_by_every_function_and_untouched);
    RUN(state_set_with_nonfinite_input_is_rejected_and_untouched);
    RUN(state_quaternion_far_from_unit_is_rejected_and_untouched);
    print_table();
    return TU_RESULT();
}
