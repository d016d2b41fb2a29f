/* test_bad_input_model.c - bad input to msd_model_build (and msd_model_rebuild): every class
 * of bad mass, non-finite value, inertia (asymmetric, not positive definite, triangle
 * inequality), axis, link quaternion and link count gets its specific status and leaves the
 * model untouched; the valid extremes nearby are accepted (last-bit asymmetry, laminae, axes of
 * any length, quaternions within 1e-6 of unit norm, unterminated names).  Outputs are
 * pre-filled with 0xA5 bytes; inputs are snapshotted with memcpy and compared with memcmp. At
 * the end a markdown table of every class tried and the status it got is printed to stdout
 * (support/test_bad_input.h). */
#include "test_bad_input.h"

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
    print_table();
    return TU_RESULT();
}
