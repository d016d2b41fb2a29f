/* test_rates.c - the rates room (src/rates.c, src/articulated.c; src/state.c): the momenta msd_state_set
 * computes are p = M V with M from msd_mass_matrix, and msd_rates_get solves M V = p back, by
 * Cholesky and by the articulated path alike; singular pivots and overflows are reported; the
 * base position and the form conversion check their arguments and round-trip. (Agreement of
 * the two paths along trajectories: test_rates_methods.c.) */
#include "test_chains.h"

#include <float.h>

static msd_work work;

static void vec_of_rates(const msd_rates *v, int n, double *x)
{
    for (int i = 0; i < 3; ++i) {
        x[i] = v->v_base[i];
        x[3 + i] = v->w_base[i];
    }
    for (int k = 0; k < n; ++k) {
        x[6 + k] = v->thetadot[k];
    }
}

/* PAPER form: (P0, H0, Ha) = M V; msd_rates_get returns V to round-off by both methods. */
static void momenta_are_m_v_and_rates_come_back_from_them(void)
{
    const int axes[3] = {TU_AXES_RANDOM, TU_AXES_ALIGNED, TU_AXES_MIXED};
    for (int a = 0; a < 3; ++a) {
        for (int n = 0; n <= MSD_MAX_LINKS; n += 2) {
            msd_model m;
            msd_state s;
            random_system(3000 + 100 * (uint64_t)a + (uint64_t)n, n, axes[a], &m, &s);
            msd_rates v;
            CHECK_STATUS(msd_rates_get(&m, &s, &work, &v), MSD_OK);
            tu_rng r = {5000 + (uint64_t)n};
            tu_random_rates(&r, n, 1.0, &v); /* new rates at the same positions */
            CHECK_STATUS(msd_state_set(&m, s.r_inertial, s.q_base, s.theta, &v, 0.0, &s), MSD_OK);
            const int dof = 6 + n;
            static double M[MSD_MAX_DOF * MSD_MAX_DOF];
            double V[MSD_MAX_DOF], p[MSD_MAX_DOF], scale = 0.0;
            CHECK_STATUS(msd_mass_matrix(&m, &s, &work, M), MSD_OK);
            vec_of_rates(&v, n, V);
            for (int i = 0; i < dof; ++i) {
                p[i] = 0.0;
                for (int j = 0; j < dof; ++j) {
                    p[i] += M[i * dof + j] * V[j];
                }
                scale = fmax(scale, fabs(p[i]));
            }
            for (int i = 0; i < 3; ++i) {
                CHECK_CLOSE(s.P0[i], p[i], 1e-12, scale);
                CHECK_CLOSE(s.H0[i], p[3 + i], 1e-12, scale);
            }
            for (int k = 0; k < n; ++k) {
                CHECK_CLOSE(s.Ha[k], p[6 + k], 1e-12, scale);
            }
            for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
                CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
                msd_rates back;
                double B[MSD_MAX_DOF];
                CHECK_STATUS(msd_rates_get(&m, &s, &work, &back), MSD_OK);
                vec_of_rates(&back, n, B);
                for (int i = 0; i < dof; ++i) {
                    CHECK_CLOSE(B[i], V[i], 1e-11, 1.0);
                }
            }
        }
    }
}

/* A free rigid body with its centre of mass c off O_0 (inertia I_c about it): p = m v_c and
 * h = I_c w + c x p about O_0, with v_c = v + w x c; so w = I_c^-1 (h - c x p) and
 * v = p / m - w x c. */
static void rates_of_one_body_off_its_centre_of_mass_in_closed_form(void)
{
    msd_body b;
    memset(&b, 0, sizeof(b));
    b.mass = 8.0;
    b.com[0] = 0.3;
    b.com[1] = -0.2;
    b.com[2] = 0.5;
    diag(b.inertia, 2.0, 3.0, 4.0);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    msd_state s;
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    const double P[3] = {1.0, -2.0, 0.5}, H[3] = {0.3, 0.8, -1.1};
    memcpy(s.P0, P, sizeof(P));
    memcpy(s.H0, H, sizeof(H));
    double cxp[3], w[3], wxc[3];
    cross(b.com, P, cxp);
    w[0] = (H[0] - cxp[0]) / 2.0;
    w[1] = (H[1] - cxp[1]) / 3.0;
    w[2] = (H[2] - cxp[2]) / 4.0;
    cross(w, b.com, wxc);
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(v.w_base[i], w[i], 1e-15, 1.0);
        CHECK_CLOSE(v.v_base[i], P[i] / 8.0 - wxc[i], 1e-15, 1.0);
    }
}

static void expect_singular_everywhere(const msd_model *m, const msd_state *s)
{
    msd_rates v;
    msd_state d, st = *s;
    double T;
    fill(&v, sizeof(v));
    fill(&d, sizeof(d));
    CHECK_STATUS(msd_rates_get(m, s, &work, &v), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_rates_get(m, s, NULL, &v), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_derivatives(m, s, NULL, &work, &d), MSD_ERR_SINGULAR);
    CHECK_STATUS(msd_kinetic_energy(m, s, NULL, &T), MSD_ERR_SINGULAR);
    msd_step_options o = msd_step_options_default();
    CHECK_STATUS(msd_step(m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_SINGULAR);
    o.method = MSD_RK45;
    o.adaptive = 1;
    CHECK_STATUS(msd_step(m, &st, NULL, 0.01, &o, &work, NULL), MSD_ERR_SINGULAR);
    CHECK(untouched(&v, sizeof(v)) && untouched(&d, sizeof(d)));
    CHECK(memcmp(&st, s, sizeof(st)) == 0);
    msd_state c = *s;
    CHECK_STATUS(msd_state_convert(m, &c, s->form == MSD_FORM_PAPER ? MSD_FORM_ORBIT
                                                                       : MSD_FORM_PAPER),
                 MSD_ERR_SINGULAR);
    CHECK(memcmp(&c, s, sizeof(c)) == 0);
}

/* A 1e-300 kg link between two coincident parallel joints: the joint pivot of the articulated
 * factorisation is ~1e-300 against the subtree's inertia scale (the joint-pivot test); a base
 * of 1e-300 kg under a normal link jointed 0.54 m from O_0: the 6 x 6 base block is singular
 * (the base solve's pivot test). Both paths, both forms. (With the joint AT O_0 the
 * articulated path does not see the singularity: tests/fuzz/repro_findings.c.) */
static void articulated_path_reports_singular_pivots(void)
{
    msd_body base;
    msd_link links[2];
    memset(&base, 0, sizeof(base));
    memset(links, 0, sizeof(links));
    base.mass = 100.0;
    base.com[0] = 0.1;
    diag(base.inertia, 10.0, 12.0, 14.0);
    links[0].body.mass = 1e-300;
    diag(links[0].body.inertia, 1e-300, 1e-300, 1e-300);
    links[0].b[0] = 0.5;
    links[0].q[0] = 1.0;
    links[0].axis[2] = 1.0;
    links[1].body.mass = 10.0;
    links[1].body.com[0] = 0.5;
    diag(links[1].body.inertia, 1.0, 1.0, 1.5);
    links[1].q[0] = 1.0;
    links[1].axis[2] = 1.0;

    msd_body light;
    memset(&light, 0, sizeof(light));
    light.mass = 1e-300;
    diag(light.inertia, 1e-300, 1e-300, 1e-300);

    for (int form = MSD_FORM_PAPER; form <= MSD_FORM_ORBIT; ++form) {
        for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
            for (int which = 0; which < 2; ++which) {
                msd_model m;
                if (which == 0) {
                    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
                } else {
                    msd_link l1 = links[1];
                    l1.b[0] = 0.5;
                    l1.b[1] = -0.2;
                    CHECK_STATUS(msd_model_build(&m, &light, &l1, 1), MSD_OK);
                }
                CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
                CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
                msd_state s, out;
                fill(&out, sizeof(out));
                const double r0[3] = {1.0, 2.0, 3.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
                CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &out), MSD_ERR_SINGULAR);
                CHECK(untouched(&out, sizeof(out)));
                memset(&s, 0, sizeof(s));
                s.form = (msd_form)form;
                s.q_base[0] = 1.0;
                s.theta[0] = 0.3;
                s.H0[2] = 1.0;
                s.Ha[0] = 0.5;
                expect_singular_everywhere(&m, &s);
            }
        }
    }
}

/* ---- overflows ---- */

/* A 1 g system with finite but enormous momenta: rates and the centre-of-mass velocity
 * overflow (MSD_ERR_NONFINITE, outputs untouched), on both paths; a position of 1e300 m
 * with a moderate momentum overflows only the angular momentum about the inertial origin. */
static void overflowing_rates_and_diagnostics_are_reported(void)
{
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 1e-3;
    diag(base.inertia, 1e-4, 1e-4, 1e-4);
    link.body.mass = 1e-3;
    link.body.com[0] = 0.1;
    diag(link.body.inertia, 1e-5, 1e-5, 1e-5);
    link.b[0] = 0.1;
    link.q[0] = 1.0;
    link.axis[1] = 1.0;
    for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
        msd_state s;
        const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
        CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
        s.P0[0] = 1e306; /* v = P / M = 5e308 */
        msd_rates v;
        double rc[3], vc[3], T;
        fill(&v, sizeof(v));
        fill(rc, sizeof(rc));
        fill(vc, sizeof(vc));
        CHECK_STATUS(msd_rates_get(&m, &s, &work, &v), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_center_of_mass(&m, &s, &work, rc, vc), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_kinetic_energy(&m, &s, &work, &T), MSD_ERR_NONFINITE);
        CHECK(untouched(&v, sizeof(v)) && untouched(rc, sizeof(rc)) && untouched(vc, sizeof(vc)));

        s.P0[0] = 1e10;
        s.r_inertial[1] = 1e300; /* r x p = 1e310 */
        double p[3], h[3];
        fill(p, sizeof(p));
        fill(h, sizeof(h));
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p, h), MSD_ERR_NONFINITE);
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p, NULL), MSD_ERR_NONFINITE);
        CHECK(untouched(p, sizeof(p)) && untouched(h, sizeof(h)));
    }
}

/* ---- the form functions ---- */

static void base_position_and_conversion_check_their_arguments(void)
{
    msd_model m, zero;
    msd_state s;
    random_system(1000, 4, TU_AXES_MIXED, &m, &s);
    memset(&zero, 0, sizeof(zero));
    double r0[3];
    fill(r0, sizeof(r0));
    CHECK_STATUS(msd_base_position(&zero, &s, NULL, r0), MSD_ERR_MODEL);
    CHECK_STATUS(msd_base_position(&m, NULL, NULL, r0), MSD_ERR_NULL);
    CHECK_STATUS(msd_base_position(&m, &s, NULL, NULL), MSD_ERR_NULL);
    msd_state bad = s;
    bad.theta[1] = NAN;
    CHECK_STATUS(msd_base_position(&m, &bad, NULL, r0), MSD_ERR_NONFINITE);
    bad = s;
    bad.form = 7;
    CHECK_STATUS(msd_base_position(&m, &bad, NULL, r0), MSD_ERR_OPTION);
    CHECK(untouched(r0, sizeof(r0)));

    /* PAPER: the state's own position; ORBIT: the same point, with or without a workspace */
    double rp[3], ro[3], ro2[3];
    CHECK_STATUS(msd_base_position(&m, &s, NULL, rp), MSD_OK);
    CHECK(memcmp(rp, s.r_inertial, sizeof(rp)) == 0);
    msd_state o = s;
    CHECK_STATUS(msd_state_convert(&m, &o, MSD_FORM_ORBIT), MSD_OK);
    CHECK_STATUS(msd_base_position(&m, &o, NULL, ro), MSD_OK);
    CHECK_STATUS(msd_base_position(&m, &o, &work, ro2), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK(ro[i] == ro2[i]);
        CHECK_CLOSE(ro[i], s.r_inertial[i], 1e-13, 10.0);
    }

    /* conversion: to the same form changes nothing; errors leave the state */
    msd_state same = o;
    CHECK_STATUS(msd_state_convert(&m, &same, MSD_FORM_ORBIT), MSD_OK);
    CHECK(memcmp(&same, &o, sizeof(same)) == 0);
    msd_state c = s;
    CHECK_STATUS(msd_state_convert(&zero, &c, MSD_FORM_ORBIT), MSD_ERR_MODEL);
    CHECK_STATUS(msd_state_convert(&m, NULL, MSD_FORM_ORBIT), MSD_ERR_NULL);
    CHECK_STATUS(msd_state_convert(&m, &c, (msd_form)2), MSD_ERR_OPTION);
    CHECK_STATUS(msd_state_convert(&m, &c, (msd_form)-1), MSD_ERR_OPTION);
    c.q_base[0] *= 1.01;
    const msd_state before = c;
    CHECK_STATUS(msd_state_convert(&m, &c, MSD_FORM_ORBIT), MSD_ERR_QUATERNION);
    CHECK(memcmp(&c, &before, sizeof(c)) == 0);
    /* and back: the round trip is the identity to round-off */
    msd_state back = o;
    CHECK_STATUS(msd_state_convert(&m, &back, MSD_FORM_PAPER), MSD_OK);
    CHECK(back.form == MSD_FORM_PAPER);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(back.P0[i], s.P0[i], 1e-12, 1.0);
        CHECK_CLOSE(back.H0[i], s.H0[i], 1e-12, 1.0);
        CHECK_CLOSE(back.r_inertial[i], s.r_inertial[i], 1e-13, 10.0);
    }
    for (int k = 0; k < m.n; ++k) {
        CHECK_CLOSE(back.Ha[k], s.Ha[k], 1e-12, 1.0);
        CHECK(back.theta[k] == s.theta[k]);
    }
}

int main(void)
{
    RUN(momenta_are_m_v_and_rates_come_back_from_them);
    RUN(rates_of_one_body_off_its_centre_of_mass_in_closed_form);
    RUN(articulated_path_reports_singular_pivots);
    RUN(overflowing_rates_and_diagnostics_are_reported);
    RUN(base_position_and_conversion_check_their_arguments);
    return TU_RESULT();
}
