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
 * Found by fuzz_robotics and fuzz_kinematics (tests/fuzz/findings/README.md 1 and 2, fixed in
 * 51e07f6; their inputs are the corpora's regress_joint_angle_offset, regress_near_parallel_axes
 * and regress_near_parallel_axes_3e-5), each model below decoded from the saved input
 * (MSD_FUZZ_DUMP=1; the springs and dampers left out: M does not depend on them):
 * 7. The dynamics turned a joint by fl(theta_k + theta_offset_k) (rotation.c), the kinematics
 *    by theta_k: off by u |theta_k|, the offset lost beyond 2^53 rad. 3 links, theta_1 =
 *    2.5e290 rad, joint 2 behind a 120-degree turn (its z turn absorbed into joint 1's offset):
 *    M(5,5) = 3574.5 against 1673.0 from the point Jacobians (1-based); M was not 2 pi-periodic
 *    in theta_1 (0.53 of max |M| from M at atan2(sin theta_1, cos theta_1)); at theta_1 =
 *    1e6 + 0.3 rad 2.3e-11 of it, at 1e9 + 0.3 2.1e-8, at 1e16 + 0.3 0.31.
 * 8. The frame normal form Rz(g1) Rx(alpha) Rz(g2) of nearly parallel consecutive axes
 *    (frames.c decompose_zxz) took g1 and g2 each from entries of size sin(alpha): the joint's
 *    z turn off by u / sin(alpha). Joint 1 1e-12 rad off the base z axis: M(5,7) = -12.821
 *    against -12.856 from the point Jacobians (7.0e-5 of the largest entry, 499), and 7e-5 of
 *    max |M| from the same model with the axis exactly on z (a tilt of 1e-12 rad moves M by
 *    about 1e-12 of it); tilted towards x by 1e-11..1e-6 rad: 7e-6..4e-11 (by 1e-15..1e-12 it
 *    took the parallel branch, exact); two joints at sin(alpha) = 3.2e-5 with a 1e6 kg link
 *    1e6 m out: M off by 4.6e-12 of its largest entry.
 * Test code only. */
#include "msd_kinematics.h"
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

/* ---- 7, 8: msd_mass_matrix against the kinematics ---- */

static void body_of(msd_body *b, double mass, double cx, double cy, double cz, double ixx,
                    double iyy, double izz, double ixz)
{
    memset(b, 0, sizeof(*b));
    b->mass = mass;
    b->com[0] = cx;
    b->com[1] = cy;
    b->com[2] = cz;
    b->inertia[0][0] = ixx;
    b->inertia[1][1] = iyy;
    b->inertia[2][2] = izz;
    b->inertia[0][2] = b->inertia[2][0] = ixz;
}

static void link_of(msd_link *l, const double b[3], const double q[4], const double axis[3])
{
    for (int i = 0; i < 3; ++i) {
        l->b[i] = b[i];
        l->axis[i] = axis[i];
    }
    for (int i = 0; i < 4; ++i) {
        l->q[i] = q[i];
    }
}

static double mj_M[MSD_MAX_DOF * MSD_MAX_DOF], mj_mag[MSD_MAX_DOF * MSD_MAX_DOF];

/* M = sum_k J_k^T diag(m_k 1, R_k I_k R_k^T) J_k, J_k = [J_b J] the point Jacobian at body k's
 * centre of mass (msd_kinematics.h: user frames, inertial components, absolute positions; no
 * internal joint frame), and the sums of the terms' magnitudes in mj_mag */
static int mass_from_jacobians(const msd_model *m, const msd_state *s)
{
    const int n = m->n, dof = 6 + n;
    static msd_kinematics kin;
    if (msd_kinematics_compute(m, s, &kin) != MSD_OK) {
        return 0;
    }
    memset(mj_M, 0, sizeof(mj_M));
    memset(mj_mag, 0, sizeof(mj_mag));
    for (int k = 0; k <= n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        static double Jb[6][6], J[6][MSD_MAX_LINKS];
        if (msd_point_jacobian(m, s, k, b->com, Jb, J) != MSD_OK) {
            return 0;
        }
        double I[3][3];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                double x = 0.0;
                for (int a = 0; a < 3; ++a) {
                    for (int c = 0; c < 3; ++c) {
                        x += kin.R[k].m[i][a] * b->inertia[a][c] * kin.R[k].m[j][c];
                    }
                }
                I[i][j] = x;
            }
        }
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                double x = 0.0, xm = 0.0;
                for (int r = 0; r < 3; ++r) {
                    const double ci = i < 6 ? Jb[r][i] : J[r][i - 6];
                    const double cj = j < 6 ? Jb[r][j] : J[r][j - 6];
                    x += b->mass * ci * cj;
                    xm += fabs(b->mass * ci * cj);
                    for (int c = 0; c < 3; ++c) {
                        const double wi = i < 6 ? Jb[3 + r][i] : J[3 + r][i - 6];
                        const double wj = j < 6 ? Jb[3 + c][j] : J[3 + c][j - 6];
                        x += wi * I[r][c] * wj;
                        xm += fabs(wi * I[r][c] * wj);
                    }
                }
                mj_M[i * dof + j] += x;
                mj_mag[i * dof + j] += xm;
            }
        }
    }
    return 1;
}

static double max_abs(const double *x, int count)
{
    double y = 0.0;
    for (int i = 0; i < count; ++i) {
        y = fmax(y, fabs(x[i]));
    }
    return y;
}

/* msd_mass_matrix = M from the point Jacobians, entry by entry to the fuzz check's bound:
 * 1e-9 of the sum of the terms' magnitudes plus 1e-12 of the largest such sum (the round-off
 * of the two constructions is about 1e-15 of it); returns the largest error over the largest
 * sum */
static double check_mass_against_kinematics(const msd_model *m, const msd_state *s,
                                            const char *what)
{
    const int dof = 6 + m->n;
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    CHECK_STATUS(msd_mass_matrix(m, s, &work, M), MSD_OK);
    CHECK(mass_from_jacobians(m, s));
    const double big = max_abs(mj_mag, dof * dof);
    double worst = 0.0;
    int at = 0;
    for (int e = 0; e < dof * dof; ++e) {
        const double d = fabs(M[e] - mj_M[e]) - 1e-9 * mj_mag[e];
        if (!(d <= worst)) {
            worst = d;
            at = e;
        }
    }
    CHECK_MSG(worst <= 1e-12 * big, "%s: M(%d,%d) = %.17g, from the point Jacobians %.17g "
              "(%.3g of the largest term sum %.6g)", what, at / dof + 1, at % dof + 1, M[at],
              mj_M[at], worst / big, big);
    return worst / big;
}

/* the largest difference of the mass matrices of two states, over max |M| of the first */
static double mass_difference(const msd_model *m1, const msd_state *s1, const msd_model *m2,
                              const msd_state *s2)
{
    const int dof = 6 + m1->n;
    double M1[MSD_MAX_DOF * MSD_MAX_DOF], M2[MSD_MAX_DOF * MSD_MAX_DOF];
    CHECK_STATUS(msd_mass_matrix(m1, s1, &work, M1), MSD_OK);
    CHECK_STATUS(msd_mass_matrix(m2, s2, &work, M2), MSD_OK);
    double d = 0.0;
    for (int e = 0; e < dof * dof; ++e) {
        d = fmax(d, fabs(M1[e] - M2[e]));
    }
    return d / max_abs(M1, dof * dof);
}

static const double Q1[4] = {1.0, 0.0, 0.0, 0.0};
static const double Q120[4] = {0.50000000000000011, 0.50000000000000011, 0.50000000000000011,
                               0.50000000000000011}; /* 120 deg about (1, 1, 1) */
static const double R0[3] = {0.0, 0.0, 0.0};

static void dynamics_turn_a_joint_by_its_angle_at_any_size(void)
{
    msd_body base;
    msd_link l[3];
    memset(l, 0, sizeof(l));
    body_of(&base, 301.28336156252385, -0.89672693980315865, 0.17665369649805451,
            0.19206530861371784, 38.393887164113465, 75.706159413343627, 41.639329249947572,
            0.0);
    body_of(&l[0].body, 237.20828717479208, -0.46773479819943542, -0.52956435492484932,
            -0.87392996108949417, 22.847135965638952, 0.59302071793698019, 23.440156683575932,
            0.0);
    body_of(&l[1].body, 182.05795529106581, 0.22337682154573901, -0.065110246433203622,
            -0.50337987335011825, 29.114994768836819, 31.18111742462801, 9.3601669609251079,
            -1.9754827807911712e-13);
    body_of(&l[2].body, 331.07827115281913, -0.30302891584649427, -0.26283665217059582,
            -0.42806134126802475, 11.939352258173921, 5.7467406777270398, 8.2106481835081393,
            0.0);
    link_of(&l[0], (const double[3]){0.4411764705882355, -0.28731975280384514,
                                     -0.67560082398718235},
            Q1, (const double[3]){0.0, -1.0, 0.0});
    link_of(&l[1], (const double[3]){-0.015861753261615874, -1.2140306706340125,
                                     -0.69990844586861978},
            Q120, (const double[3]){-1.0, 0.0, 0.0});
    link_of(&l[2], (const double[3]){0.087502861066605764, 0.54197756923781171,
                                     -1.3684367132066835},
            (const double[4]){0.70710678118654757, 0.0, 0.0, 0.70710678118654757},
            (const double[3]){0.0, 1.0, 0.0});
    CHECK_STATUS(msd_model_build(&model, &base, l, 3), MSD_OK);
    msd_state s, s_red;
    double theta[3] = {2.5165911345082784e290, -3.2000000000000002, -3.2000000000000002};
    CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s), MSD_OK);
    (void)check_mass_against_kinematics(&model, &s, "theta_1 = 2.5e290 rad");
    /* revolute: M is 2 pi-periodic in theta_1; atan2(sin, cos) is the same angle to u */
    theta[0] = atan2(sin(theta[0]), cos(theta[0]));
    CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s_red), MSD_OK);
    const double d = mass_difference(&model, &s, &model, &s_red);
    CHECK_MSG(d <= 1e-13, "M at theta_1 = 2.5e290 and at %.17g rad (the same angle): %.3g of "
              "max |M| apart", theta[0], d);
    /* and at the sizes of a joint that spins for a long time */
    for (double t = 1e3; t <= 1e16; t *= 10.0) {
        theta[0] = t + 0.3;
        CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s), MSD_OK);
        (void)check_mass_against_kinematics(&model, &s, "theta_1 large");
        theta[0] = atan2(sin(theta[0]), cos(theta[0]));
        CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s_red), MSD_OK);
        const double dt = mass_difference(&model, &s, &model, &s_red);
        CHECK_MSG(dt <= 1e-13, "M at theta_1 = %g + 0.3 rad and at %.17g rad: %.3g of max |M| "
                  "apart", t, theta[0], dt);
    }
}

static msd_model model2;

static void nearly_parallel_axes_keep_the_dynamics(void)
{
    msd_body base;
    msd_link l[2];
    memset(l, 0, sizeof(l));
    body_of(&base, 30.604312199588005, -0.26268406195162886, 0.82403295948729682,
            1.0000000000000016, 3.9363205611264607, 9.659635521837501, 11.346391512641629, 0.0);
    body_of(&l[0].body, 37.919549858854047, 0.093064774547951368, -0.99630731670099948,
            -0.84869153887235826, 16.735100745077144, 14.710419927985946, 23.255019088811579,
            0.0);
    body_of(&l[1].body, 0.10000000000000001, -1.0, -1.0, -1.0, 0.00016666666666666672,
            0.00016666666666666672, 0.00016666666666666672, 0.0);
    const double b1[3] = {1.4999999999999987, -0.94367132066834514, -1.4711146715495538};
    link_of(&l[0], b1, Q120, (const double[3]){0.0, 1.0, -9.9999999999999998e-13});
    link_of(&l[1], (const double[3]){-1.5, -1.5, -1.5}, Q1, (const double[3]){1.0, 0.0, 0.0});
    CHECK_STATUS(msd_model_build(&model, &base, l, 2), MSD_OK);
    msd_state s, s2;
    const double theta[2] = {-3.2000000000000002, -3.2000000000000002};
    CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s), MSD_OK);
    (void)check_mass_against_kinematics(&model, &s, "joint 1 1e-12 rad off the base z axis");
    /* the same model with joint 1 exactly on the base z axis (after the 120-degree turn: y of
     * the link frame): a tilt of 1e-12 rad moves M by about 1e-12 of max |M| */
    link_of(&l[0], b1, Q120, (const double[3]){0.0, 1.0, 0.0});
    CHECK_STATUS(msd_model_build(&model2, &base, l, 2), MSD_OK);
    CHECK_STATUS(msd_state_set(&model2, R0, Q1, theta, NULL, 0.0, &s2), MSD_OK);
    const double d = mass_difference(&model, &s, &model2, &s2);
    CHECK_MSG(d <= 1e-10, "joint 1 tilted by 1e-12 rad moves M by %.3g of max |M|", d);
    /* tilts 1e-15..1e-3 rad, towards x and towards -x past antiparallel (axis -y): M against
     * the kinematics */
    for (double e = 1e-15; e <= 1e-3; e *= 10.0) {
        for (int sign = -1; sign <= 1; sign += 2) {
            link_of(&l[0], b1, Q120, (const double[3]){sign * e, sign * 1.0, 0.0});
            CHECK_STATUS(msd_model_build(&model, &base, l, 2), MSD_OK);
            CHECK_STATUS(msd_state_set(&model, R0, Q1, theta, NULL, 0.0, &s), MSD_OK);
            (void)check_mass_against_kinematics(&model, &s, "joint 1 tilted");
        }
    }

    /* two links at sin(alpha) = 3.2e-5 with a 1e6 kg link 1e6 m out (fuzz_kinematics) */
    body_of(&base, 0.10000000000000001, -1.0, -1.0, -0.99996948195620661, 0.034394775086505187,
            0.034394775086505187, 0.068789550173010375, 0.0);
    body_of(&l[0].body, 0.3059555962462806, -0.99218738078889146, -1.0, -0.49996185244525826,
            0.00025496299687190058, 0.00025496299687190058, 0.00050992599374380116, 0.0);
    body_of(&l[1].body, 1000000.0, 1000000.0, -2.2250738585072014e-308, -1.0,
            666666.66666666872, 666666.66666666872, 666666.66666666872, 0.0);
    link_of(&l[0], (const double[3]){0.19411764705882351, 0.19411764705882351,
                                     0.19411764705882351},
            (const double[4]){0.70710678118654402, 0.0, 0.70710678118655101, 0.0},
            (const double[3]){0.4509803921568627, 0.4509803921568627, 0.4509498741130693});
    link_of(&l[1], (const double[3]){-0.12352941176470589, -0.12352941176470589,
                                     -0.12352941176470589},
            (const double[4]){-0.5, -0.5, -0.5, -0.5}, (const double[3]){-1.0, -1.0, -1.0});
    CHECK_STATUS(msd_model_build(&model, &base, l, 2), MSD_OK);
    /* (M of this model is too ill-conditioned for msd_state_set, MSD_ERR_SINGULAR: the state
     * at rest written directly, as the fuzzer's was) */
    zero_state(MSD_FORM_PAPER, &s);
    (void)check_mass_against_kinematics(&model, &s, "sin(alpha) = 3.2e-5, 1e6 kg 1e6 m out");
}

int main(void)
{
    RUN(build_refuses_overflowing_constants);
    RUN(diagnostics_report_overflow);
    RUN(link_vector_refuses_nan);
    RUN(slender_rod_in_any_orientation_is_valid);
    RUN(articulated_path_sees_a_massless_base);
    RUN(dynamics_turn_a_joint_by_its_angle_at_any_size);
    RUN(nearly_parallel_axes_keep_the_dynamics);
    return TU_RESULT();
}
