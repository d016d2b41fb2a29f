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

/* ---- trees and prismatic joints (msd_model_build_tree) ---- */

#define NT 5 /* links of the test trees */

/* NT random links (mixed axes) and the tree 0, 1, 1, 0, 4: two branches from link 1 and a
 * second branch from the base */
static void tree_bodies(msd_body *base, msd_link links[NT], int parent[NT])
{
    tu_rng r = {314};
    tu_random_model(&r, NT, TU_AXES_MIXED, base, links);
    static const int P[NT] = {0, 1, 1, 0, 4};
    memcpy(parent, P, sizeof(P));
    links[2].type = MSD_JOINT_PRISMATIC;
}

static void tree_with_a_parent_at_or_after_its_child_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    try_build_tree("tree (valid): parents 0, 1, 1, 0, 4, a prismatic joint", &base, links, parent,
                   NT, MSD_OK);
    const char *cls = "tree: a parent at or after its child (a cycle): link 2's parent 2 or 3, "
                      "link 3's 5";
    int p[NT];
    memcpy(p, parent, sizeof(p));
    p[1] = 2; /* link 2 its own parent */
    try_build_tree(cls, &base, links, p, NT, MSD_ERR_TOPOLOGY);
    memcpy(p, parent, sizeof(p));
    p[2] = 5; /* link 3 after link 5 */
    try_build_tree(cls, &base, links, p, NT, MSD_ERR_TOPOLOGY);
    memcpy(p, parent, sizeof(p));
    p[1] = 3; /* 2 -> 3 -> 2 */
    p[2] = 2;
    try_build_tree(cls, &base, links, p, NT, MSD_ERR_TOPOLOGY);
    memcpy(p, parent, sizeof(p));
    p[0] = 1; /* link 1 its own parent: only the base comes before it */
    try_build_tree(cls, &base, links, p, NT, MSD_ERR_TOPOLOGY);
}

static void tree_with_a_parent_out_of_range_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    const char *cls = "tree: a parent out of range: -1, -7, INT_MIN, n, n + 1, INT_MAX";
    static const int BAD[] = {-1, -7, INT_MIN, NT, NT + 1, INT_MAX};
    for (size_t i = 0; i < sizeof(BAD) / sizeof(BAD[0]); ++i) {
        for (int k = 0; k < NT; ++k) {
            int p[NT];
            memcpy(p, parent, sizeof(p));
            p[k] = BAD[i];
            try_build_tree(cls, &base, links, p, NT, MSD_ERR_TOPOLOGY);
        }
    }
    /* the topology is checked first: a bad parent and a bad body is MSD_ERR_TOPOLOGY */
    int p[NT];
    memcpy(p, parent, sizeof(p));
    p[3] = -1;
    links[0].body.mass = -1.0;
    try_build_tree("tree: a bad parent and a negative mass (the topology first)", &base, links,
                   p, NT, MSD_ERR_TOPOLOGY);
    /* a bad n comes before the parents */
    try_build_tree("tree: n = -1 or MSD_MAX_LINKS + 1 with parents", &base, links, p, -1,
                   MSD_ERR_LINK_COUNT);
    static msd_link many[MSD_MAX_LINKS + 1];
    static int pmany[MSD_MAX_LINKS + 1];
    try_build_tree("tree: n = -1 or MSD_MAX_LINKS + 1 with parents", &base, many, pmany,
                   MSD_MAX_LINKS + 1, MSD_ERR_LINK_COUNT);
    /* parents past n are not looked at */
    tree_bodies(&base, links, parent);
    memcpy(p, parent, sizeof(p));
    p[4] = INT_MIN;
    try_build_tree("tree: a bad parent past n is ignored (valid)", &base, links, p, NT - 1,
                   MSD_OK);
    try_build_tree("tree: parents of a model of 0 links, links NULL (valid)", &base, NULL, p, 0,
                   MSD_OK);
}

static void null_parents_are_the_chain_not_an_error(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    const char *cls = "tree: parent NULL, n > 0: the chain (valid; bit for bit msd_model_build's)";
    try_build_tree(cls, &base, links, NULL, NT, MSD_OK);
    static msd_model a, b, c;
    memset(&a, 0x11, sizeof(a));
    memset(&b, 0x22, sizeof(b));
    memset(&c, 0x33, sizeof(c));
    const int chain[NT] = {0, 1, 2, 3, 4};
    EXPECT(cls, "msd_model_build_tree", msd_model_build_tree(&a, &base, links, NULL, NT), MSD_OK);
    EXPECT(cls, "msd_model_build", msd_model_build(&b, &base, links, NT), MSD_OK);
    EXPECT(cls, "msd_model_build_tree", msd_model_build_tree(&c, &base, links, chain, NT),
           MSD_OK);
    CHECK(memcmp(&a, &b, sizeof(a)) == 0);
    CHECK(memcmp(&a, &c, sizeof(a)) == 0);
    CHECK(a.parent[0] == -1);
    for (int k = 1; k <= NT; ++k) {
        CHECK(a.parent[k] == k - 1);
    }
}

static void zero_length_prismatic_axis_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    const char *cls = "tree: prismatic axis zero or shorter than 1e-9, e.g. (1e-12, 0, 0)";
    const double AX[3][3] = {{0.0, 0.0, 0.0}, {1e-12, 0.0, 0.0}, {0.0, -5e-10, 5e-10}};
    for (int i = 0; i < 3; ++i) {
        memcpy(links[2].axis, AX[i], sizeof(AX[i]));
        try_build_tree(cls, &base, links, parent, NT, MSD_ERR_AXIS);
        try_build(cls, &base, links, NT, MSD_ERR_AXIS);
    }
    memcpy(links[2].axis, (const double[3]){0.0, 3.0, 4.0}, sizeof(links[2].axis));
    try_build_tree("tree: prismatic axis of length 5 (valid, normalised)", &base, links, parent,
                   NT, MSD_OK);
}

static void joint_type_out_of_range_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    const char *cls = "joint type out of range: 2, 7, -1";
    static const int BAD[] = {2, 7, -1};
    for (size_t i = 0; i < sizeof(BAD) / sizeof(BAD[0]); ++i) {
        for (int k = 0; k < NT; k += 2) {
            msd_link l[NT];
            memcpy(l, links, sizeof(l));
            l[k].type = (msd_joint_type)BAD[i];
            try_build_tree(cls, &base, l, parent, NT, MSD_ERR_OPTION);
            try_build(cls, &base, l, NT, MSD_ERR_OPTION);
        }
    }
}

/* a body of mass 0 and inertia exactly zero */
static void make_massless(msd_body *b)
{
    b->mass = 0.0;
    memset(b->inertia, 0, sizeof(b->inertia));
}

static void massless_leaf_or_subtree_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    const char *cls = "tree: a massless leaf or subtree (mass 0, inertia 0)";
    msd_link l[NT];
    memcpy(l, links, sizeof(l));
    make_massless(&l[2].body); /* leaf 3 (prismatic) */
    try_build_tree(cls, &base, l, parent, NT, MSD_ERR_MASS);
    memcpy(l, links, sizeof(l));
    make_massless(&l[4].body); /* leaf 5 */
    try_build_tree(cls, &base, l, parent, NT, MSD_ERR_MASS);
    make_massless(&l[3].body); /* and its parent 4: the subtree of 4 */
    try_build_tree(cls, &base, l, parent, NT, MSD_ERR_MASS);
    memcpy(l, links, sizeof(l));
    make_massless(&l[NT - 1].body); /* the last link of a chain */
    try_build(cls, &base, l, NT, MSD_ERR_MASS);
    memcpy(l, links, sizeof(l));
    l[4].body.mass = 0.0; /* mass 0 with inertia */
    try_build_tree("tree: a link of mass 0 with a non-zero inertia", &base, l, parent, NT,
                   MSD_ERR_MASS);
    memcpy(l, links, sizeof(l));
    make_massless(&l[0].body);
    l[0].body.com[1] = NAN;
    try_build_tree("tree: a massless body with a NaN centre of mass", &base, l, parent, NT,
                   MSD_ERR_NONFINITE);
    memcpy(l, links, sizeof(l));
    make_massless(&l[0].body); /* inner: the subtree of 1 carries mass */
    make_massless(&l[3].body);
    try_build_tree("tree: massless inner bodies with mass beyond them (valid)", &base, l, parent,
                   NT, MSD_OK);
}

/* A two-axis gimbal built as two revolute joints in a row with a massless inner frame: valid
 * with crossed axes; with the same axis at the same point its two joints move the same
 * inertia (the mass matrix singular at zero angles). */
static void gimbal_with_coincident_axes_is_singular_and_untouched(void)
{
    msd_body base;
    msd_link links[2];
    memset(links, 0, sizeof(links));
    memset(&base, 0, sizeof(base)); /* every byte: the guards compare the inputs whole */
    base.mass = 100.0;
    diag_inertia(base.inertia, 10.0, 12.0, 14.0);
    for (int k = 0; k < 2; ++k) {
        links[k].q[0] = 1.0;
        links[k].axis[2] = 1.0;
    }
    links[0].b[0] = 1.0;
    links[1].body.mass = 5.0;
    links[1].body.com[0] = 0.5;
    diag_inertia(links[1].body.inertia, 0.1, 0.2, 0.25);
    const int parent[2] = {0, 1};
    try_build_tree("gimbal: massless inner frame, the same axis at the same point",
                   &base, links, parent, 2, MSD_ERR_SINGULAR);
    links[1].axis[2] = 0.0;
    links[1].axis[0] = 1.0;
    try_build_tree("gimbal: massless inner frame, crossed axes (valid)", &base, links, parent, 2,
                   MSD_OK);
}

/* msd_model_rebuild keeps a tree's parents: another n is MSD_ERR_TOPOLOGY */
static void tree_rebuilt_with_another_n_is_rejected_and_untouched(void)
{
    msd_body base;
    msd_link links[NT];
    int parent[NT];
    tree_bodies(&base, links, parent);
    static msd_model m, before;
    if (msd_model_build_tree(&m, &base, links, parent, NT) != MSD_OK) {
        CHECK(0);
        return;
    }
    memcpy(&before, &m, sizeof(m));
    const char *cls = "tree rebuilt with another n (a tree keeps its parents)";
    EXPECT(cls, "msd_model_rebuild", msd_model_rebuild(&m, &base, links, NT - 1),
           MSD_ERR_TOPOLOGY);
    CHECK(memcmp(&before, &m, sizeof(m)) == 0);
    EXPECT("tree rebuilt with its n (valid, parents kept)", "msd_model_rebuild",
           msd_model_rebuild(&m, &base, links, NT), MSD_OK);
    CHECK(memcmp(m.parent, before.parent, sizeof(m.parent)) == 0);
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
    RUN(tree_with_a_parent_at_or_after_its_child_is_rejected_and_untouched);
    RUN(tree_with_a_parent_out_of_range_is_rejected_and_untouched);
    RUN(null_parents_are_the_chain_not_an_error);
    RUN(zero_length_prismatic_axis_is_rejected_and_untouched);
    RUN(joint_type_out_of_range_is_rejected_and_untouched);
    RUN(massless_leaf_or_subtree_is_rejected_and_untouched);
    RUN(gimbal_with_coincident_axes_is_singular_and_untouched);
    RUN(tree_rebuilt_with_another_n_is_rejected_and_untouched);
    print_table();
    return TU_RESULT();
}
