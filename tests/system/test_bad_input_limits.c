/* test_bad_input_limits.c - arguments overlapping the workspace (every function, its status and
 * nothing touched), the status strings distinct and named, huge and tiny valid values
 * accepted, diagnostics whose result overflows reporting MSD_ERR_NONFINITE.  Outputs are
 * pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and compared with memcmp. At
 * the end a markdown table of every class tried and the status it got is printed to stdout
 * (support/test_bad_input.h). */
#include "test_bad_input.h"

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
    /* the URDF parser is the loaders' workspace: the model, err or text elsewhere in it. Only
     * what msd_urdf.h documents is used: p.text, and the parser's bytes after it (its last 40
     * bytes lie outside text; a model or an error record laid over the parser overlaps it). */
    static union {
        msd_urdf_parser p;
        msd_model model;
        msd_urdf_error err;
    } pu;
    msd_urdf_parser *const pp = &pu.p;
    char *const p_tail = (char *)(void *)pp + sizeof(*pp) - 40;
    static msd_model um;
    msd_urdf_error err;
    const char *xml = "<robot name=\"r\"><link name=\"b\"><inertial><mass value=\"1\"/>"
                      "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" "
                      "iyz=\"0\"/></inertial></link></robot>";
    const size_t len = strlen(xml);
    CHECK(sizeof(*pp) - 40 >= sizeof(pp->text));
    memcpy(pp->text, xml, len);
    EXPECT("URDF text in the parser's own text buffer (valid)", "msd_urdf_load_string",
           msd_urdf_load_string(pp, pp->text, len, &um, &err), MSD_OK);
    memcpy(p_tail, xml, 40);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string", msd_urdf_load_string(pp, p_tail, 40, &um, &err),
           MSD_ERR_ALIAS);
    CHECK(err.status == MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string",
           msd_urdf_load_string(pp, xml, len, &pu.model, &err), MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_string", msd_urdf_load_string(pp, xml, len, &um, &pu.err),
           MSD_ERR_ALIAS);
    EXPECT(ALIAS_CLS, "msd_urdf_load_file", msd_urdf_load_file(pp, "x.urdf", &pu.model, NULL),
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
    RUN(arguments_overlapping_the_workspace_are_rejected_and_untouched);
    RUN(status_strings_are_distinct_and_named);
    RUN(huge_and_tiny_valid_values_are_accepted);
    RUN(diagnostics_whose_result_overflows_report_nonfinite);
    print_table();
    return TU_RESULT();
}
