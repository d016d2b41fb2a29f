/* repro_findings.c - the library bugs found by fuzz_numeric, now fixed, as checks that fail if
 * one comes back (the ctest fuzz_findings_stay_fixed). Build and run it with any C compiler:
 *     cc -std=c11 -Iinclude -Isrc -Itests -Itests/support -Imodels tests/fuzz/repro_findings.c src/[a-z]*.c src/urdf/[a-z]*.c -lm && ./a.out
 * (also built by tests/fuzz/CMakeLists.txt as repro_findings, with the sanitizers).
 *
 * 1. msd_model_build accepts finite inputs whose precomputed constants overflow (model.c
 *    msd_model_build -> build, frames.c msd_build_frames, model.c inertia_scales): a centre of
 *    mass at 1.8e308 m gives c_int = m r = -Inf and j_int = NaN; an offset b of 1e154 m gives
 *    inertia_scale = m reach^2 = Inf; two masses of 1e308 kg give mass_composite = Inf
 *    (msd_model_mass returns Inf). The build returns MSD_OK; every state then fails with
 *    MSD_ERR_SINGULAR and the diagnostics below return garbage with MSD_OK. Expected:
 *    MSD_ERR_NONFINITE ("NaN or Inf ... produced by the evaluation"), model untouched.
 * 2. msd_mass_matrix and msd_axial_inertias (diagnostics.c) return MSD_OK with Inf or NaN
 *    entries: they have no finiteness check, while msd.h says of the diagnostics "Results that
 *    overflow give MSD_ERR_NONFINITE" (msd_kinetic_energy, msd_center_of_mass and
 *    msd_momentum_inertial do check).
 * 3. msd_base_position (state.c), ORBIT form: MSD_OK with NaN (reached through 1).
 * 4. msd_link_vector (user_frames.c) returns MSD_OK for a NaN x_internal and writes NaN: no input
 *    check, unlike every other entry point (NaN or Inf in an input -> MSD_ERR_NONFINITE).
 * Found while writing the former tests/test_coverage_core.c (its cases are now in tests/unit/):
 * 5. msd_model_build refuses valid slender rods in most orientations (model.c
 *    sym3_eigenvalues + check_body): principal moments (0.3, 0.3, 3e-10) kg m^2 rotated by a
 *    random quaternion give MSD_ERR_INERTIA in ~40 % of orientations (ratio below ~1e-8; the
 *    same rod with diagonal inertia is accepted). The trigonometric closed form loses half the
 *    digits near a repeated eigenvalue (acos at r = +-1): the smallest eigenvalue is off by
 *    ~1e-8 |I| and comes out <= 0, or the triangle test fails. A positive-definiteness test by
 *    an LDL^T of the 3 x 3 (exact sign up to rounding) or a Jacobi sweep would not.
 * 6. MSD_RATES_ARTICULATED misses a singular base block that MSD_RATES_CHOLESKY reports
 *    (articulated.c solve6): a 1e-300 kg base with its joint at O_0 and a 10 kg link. The link's
 *    downdated inertia is exactly 0 about the joint axis, so the base pivot for w_z is the base's
 *    own 1e-300 against a diagonal of 1e-300: the relative test passes and msd_rates_get
 *    returns MSD_OK with w_base z = 5e299 rad/s, while the Cholesky path (and msd_state_set)
 *    return MSD_ERR_SINGULAR. docs/bad_input.md says the articulated pivots are compared with a
 *    configuration-independent bound on the subtree's inertia (inertia_scale); solve6 compares
 *    with the articulated diagonal instead. (With the joint 0.54 m from O_0 both report it.)
 * Test code only. */
#include "test_util.h"

static void unit_body(msd_body *b, double mass)
{
    memset(b, 0, sizeof(*b));
    b->mass = mass;
    for (int i = 0; i < 3; ++i) {
        b->inertia[i][i] = mass;
    }
}

/* base 1 kg, one 10 kg link on a z joint at O_0 */
static void one_link(msd_body *base, msd_link *l)
{
    unit_body(base, 1.0);
    memset(l, 0, sizeof(*l));
    unit_body(&l->body, 10.0);
    l->q[0] = 1.0;
    l->axis[2] = 1.0;
}

static int model_constants_finite(const msd_model *m)
{
    int ok = 1;
    for (int k = 0; k <= m->n; ++k) {
        ok &= isfinite(m->mass_composite[k]) && isfinite(m->inertia_scale[k]);
        for (int i = 0; i < 3; ++i) {
            ok &= isfinite(m->c_int[k][i]) && isfinite(m->b_int[k][i]);
            for (int j = 0; j < 3; ++j) {
                ok &= isfinite(m->j_int[k].m[i][j]);
            }
        }
    }
    return ok;
}

static msd_model model, pattern;
static msd_work work;

/* msd_model_build on a body/link that overflows: must fail and leave the model untouched */
static void expect_build_refused(const msd_body *base, const msd_link *l, const char *what)
{
    memset(&pattern, 0x5a, sizeof(pattern));
    model = pattern;
    const msd_status st = msd_model_build(&model, base, l, 1);
    CHECK_MSG(st == MSD_ERR_NONFINITE, "%s: msd_model_build returned %s (constants %s)", what,
              msd_status_str(st), model_constants_finite(&model) ? "finite" : "NOT finite");
    CHECK_MSG(st == MSD_OK || memcmp(&model, &pattern, sizeof(model)) == 0,
              "%s: model written on error", what);
}

static void build_refuses_overflowing_constants(void)
{
    msd_body base;
    msd_link l;
    one_link(&base, &l);
    l.body.com[0] = -1.7976931348623157e308; /* m r overflows */
    expect_build_refused(&base, &l, "com -DBL_MAX");
    one_link(&base, &l);
    l.b[1] = 1e154; /* m |b|^2 overflows */
    expect_build_refused(&base, &l, "b 1e154");
    one_link(&base, &l);
    unit_body(&base, 1e308);
    unit_body(&l.body, 1e308); /* the total mass overflows */
    expect_build_refused(&base, &l, "masses 1e308 + 1e308");
    if (msd_model_build(&model, &base, &l, 1) == MSD_OK) {
        CHECK_MSG(isfinite(msd_model_mass(&model)), "msd_model_mass = %g", msd_model_mass(&model));
    }
}

static void zero_state(int form, msd_state *s)
{
    memset(s, 0, sizeof(*s));
    s->q_base[0] = 1.0;
    s->form = (msd_form)form;
}

static void diagnostics_report_overflow(void)
{
    msd_body base;
    msd_link l;
    one_link(&base, &l);
    l.b[1] = 1e154; /* the base block of M: m b^2 = 1e309 */
    if (msd_model_build(&model, &base, &l, 1) != MSD_OK) {
        return; /* fixed by refusing the model (1) */
    }
    msd_state s;
    zero_state(MSD_FORM_PAPER, &s);
    double M[7 * 7];
    const msd_status st = msd_mass_matrix(&model, &s, &work, M);
    CHECK_MSG(st != MSD_OK || (isfinite(M[3 * 7 + 3]) && isfinite(M[5 * 7 + 5])),
              "msd_mass_matrix: %s with M[3][3] = %g", msd_status_str(st), M[3 * 7 + 3]);

    one_link(&base, &l);
    l.body.com[0] = -1.7976931348623157e308;
    if (msd_model_build(&model, &base, &l, 1) != MSD_OK) {
        return;
    }
    double Ja[1] = {0.0};
    const msd_status sj = msd_axial_inertias(&model, &s, &work, Ja);
    CHECK_MSG(sj != MSD_OK || isfinite(Ja[0]), "msd_axial_inertias: %s with Ja = %g",
              msd_status_str(sj), Ja[0]);
    double r0[3] = {0.0, 0.0, 0.0};
    zero_state(MSD_FORM_ORBIT, &s);
    const msd_status sb = msd_base_position(&model, &s, &work, r0);
    CHECK_MSG(sb != MSD_OK || (isfinite(r0[0]) && isfinite(r0[1]) && isfinite(r0[2])),
              "msd_base_position: %s with r0 = (%g, %g, %g)", msd_status_str(sb), r0[0], r0[1],
              r0[2]);
}

static void link_vector_refuses_nan(void)
{
    msd_body base;
    msd_link l;
    one_link(&base, &l);
    CHECK_STATUS(msd_model_build(&model, &base, &l, 1), MSD_OK);
    const double x[3] = {NAN, 0.0, 0.0};
    double y[3] = {1.0, 2.0, 3.0};
    const msd_status st = msd_link_vector(&model, 1, x, y);
    CHECK_MSG(st == MSD_ERR_NONFINITE, "msd_link_vector(NaN): %s, y = (%g, %g, %g)",
              msd_status_str(st), y[0], y[1], y[2]);
    CHECK(st == MSD_OK || (y[0] == 1.0 && y[1] == 2.0 && y[2] == 3.0));
}

static void slender_rod_in_any_orientation_is_valid(void)
{
    tu_rng r = {900};
    int refused = 0;
    msd_status last = MSD_OK;
    for (int t = 0; t < 200; ++t) {
        double q[4], R[3][3];
        tu_random_quat(&r, q);
        tu_quat_matrix(q, R);
        const double p[3] = {0.3, 0.3, 3e-10}; /* positive definite, triangle inequality holds */
        msd_body b;
        memset(&b, 0, sizeof(b));
        b.mass = 2.0;
        for (int i = 0; i < 3; ++i) {
            for (int j = i; j < 3; ++j) {
                double acc = 0.0;
                for (int k = 0; k < 3; ++k) {
                    acc += R[i][k] * p[k] * R[j][k];
                }
                b.inertia[i][j] = b.inertia[j][i] = acc;
            }
        }
        const msd_status st = msd_model_build(&model, &b, NULL, 0);
        if (st != MSD_OK) {
            ++refused;
            last = st;
        }
    }
    CHECK_MSG(refused == 0, "%d of 200 orientations of a valid rod refused (%s)", refused,
              msd_status_str(last));
}

static void articulated_path_sees_a_massless_base(void)
{
    msd_body light;
    msd_link l;
    one_link(&light, &l);
    light.mass = 1e-300;
    for (int i = 0; i < 3; ++i) {
        light.inertia[i][i] = 1e-300;
    }
    l.body.com[0] = 0.5;
    CHECK_STATUS(msd_model_build(&model, &light, &l, 1), MSD_OK);
    msd_state s;
    zero_state(MSD_FORM_PAPER, &s);
    s.theta[0] = 0.3;
    s.H0[2] = 1.0;
    s.Ha[0] = 0.5;
    msd_rates vc, va;
    CHECK_STATUS(msd_model_set_rates_method(&model, MSD_RATES_CHOLESKY), MSD_OK);
    const msd_status sc = msd_rates_get(&model, &s, &work, &vc);
    CHECK_STATUS(msd_model_set_rates_method(&model, MSD_RATES_ARTICULATED), MSD_OK);
    const msd_status sa = msd_rates_get(&model, &s, &work, &va);
    CHECK_MSG(sc == sa, "Cholesky: %s, articulated: %s (w_base z = %g rad/s)",
              msd_status_str(sc), msd_status_str(sa), sa == MSD_OK ? va.w_base[2] : 0.0);
}

int main(void)
{
    RUN(build_refuses_overflowing_constants);
    RUN(diagnostics_report_overflow);
    RUN(link_vector_refuses_nan);
    RUN(slender_rod_in_any_orientation_is_valid);
    RUN(articulated_path_sees_a_massless_base);
    return TU_RESULT();
}
