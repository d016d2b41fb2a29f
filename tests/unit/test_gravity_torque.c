/* test_gravity_torque.c - the gravity-gradient torque (msd_gravity.h, src/gravity.c): on one
 * rigid body against the closed form 3 mu/r^3 u x J u (and the closed form against the exact
 * sum over an equivalent set of mass points), on an offset body through the loads and the
 * diagnostic, on a locked chain against the closed form of its composite inertia, on random
 * chains against the exact model, the tidal precision on the prototype (Battin against
 * the naive form); the loads and the callback, and bad input. References: support/test_gravity.h.
 * Measured figures are printed to stdout. */
#include "test_gravity.h"

/* ---- one rigid body: the closed form ---- */

/* Sizes: sigma up to 0.04 m^2 (mass points 0.35 m from the centre of mass) at 7000 km. The
 * closed form is the quadrupole term of the exact torque; with the odd moments zero (central
 * symmetry) the first neglected term is the hexadecapole one, relative (d/r)^2 times a
 * coefficient of order 10: about 3e-14 here, below the 1e-12 of the check. The check of the
 * closed form against the exact sum is then meaningful to 1e-12 (and the next test shows the
 * exact sum does resolve the neglected terms when the body is made larger). */
static void single_body_torque_equals_closed_form(void)
{
    tu_rng rng = {11};
    const msd_gravity g = earth(0);
    double worst_lib = 0.0, worst_exact = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {tu_uniform(&rng, 0.005, 0.04), tu_uniform(&rng, 0.005, 0.04),
                                 tu_uniform(&rng, 0.005, 0.04)};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(tu_uniform(&rng, 50.0, 2000.0), sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        const double rn = tu_uniform(&rng, 6.6e6, 4.2e7);
        for (int i = 0; i < 3; ++i) {
            r[i] = rn * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        /* the centre of mass is the body origin: the stored moment is the torque about it */
        double Tc[3];
        closed_form_torque(g.mu, pb.J, R0, r, Tc);
        hp R0h[3][3], Te[3];
        ref_quat_matrix(s.q_base, R0h);
        point_body_torque(&g, &pb, R0h, r, Te);
        const double scale = v_norm(Tc);
        worst_lib = fmax(worst_lib, v_dist(ld.moment[0], Tc) / scale);
        worst_exact = fmax(worst_exact, hv_dist(Te, Tc) / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(ld.moment[0][i], Tc[i], 1e-12, scale);
            CHECK_CLOSE((double)Te[i], Tc[i], 1e-12, scale);
        }
        /* the field at the centre of mass is the point-mass field: here all of it is the
         * uniform part (a single body has no tidal force) */
        double a[3];
        CHECK_STATUS(msd_gravity_acceleration(&g, r, a), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(ld.accel_inertial[i], a[i], 1e-14, v_norm(a));
            CHECK(fabs(ld.force[0][i]) <= 1e-14 * pb.mass * v_norm(a));
        }
    }
    printf("  single body: |loads - closed form| / |T| = %.2e, |exact (%s, 6 mass points) - "
           "closed form| / |T| = %.2e\n",
           worst_lib, HP_NAME, worst_exact);
}

/* The exact sum is not trivially equal to the closed form: made 1e3 times larger (mass points
 * 350 m out) the body shows the neglected (d/r)^2 terms, 1e6 times larger than above. */
static void exact_reference_resolves_the_neglected_terms(void)
{
    tu_rng rng = {12};
    const msd_gravity g = earth(0);
    double ratio_small = 0.0, ratio_large = 0.0;
    for (int trial = 0; trial < 5; ++trial) {
        double sigma[3] = {0.04, 0.02, 0.01}, qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        hp R0h[3][3];
        ref_quat_matrix(q, R0h);
        for (int size = 0; size < 2; ++size) {
            point_body pb;
            point_body_make(100.0, sigma, Rp, &pb);
            double Tc[3];
            hp Te[3];
            closed_form_torque(g.mu, pb.J, R0, r, Tc);
            point_body_torque(&g, &pb, R0h, r, Te);
            const double d = sqrt(3.0 * sigma[0]);
            const double rel = hv_dist(Te, Tc) / v_norm(Tc) / ((d / R_LEO) * (d / R_LEO));
            if (size == 0) {
                ratio_small = fmax(ratio_small, rel);
            } else {
                ratio_large = fmax(ratio_large, rel);
                /* the neglected terms are of order (d/r)^2: coefficient between 0.01 and 100 */
                CHECK(rel > 1e-2 && rel < 1e2);
            }
            for (int i = 0; i < 3; ++i) {
                sigma[i] *= 1e6;
            }
        }
    }
    printf("  (exact - closed form) / |T| / (d/r)^2: %.2f at d = 0.35 m, %.2f at d = 350 m\n",
           ratio_small, ratio_large);
}

/* A body whose centre of mass is away from its origin: the torque about the centre of mass
 * seen through the loads is moment - com x force, and the stored moment holds com x m g
 * (1e3 N m) rounded, 1e-13..1e-12 N m, up to 1e-7 of a gradient torque of 1e-5 N m: the
 * representation's floor (loads_rounding_bound), checked as such. The diagnostic gives the
 * torque from the couple itself, checked against the closed form to 1e-12. */
static void offset_body_torque_through_loads_and_diagnostic(void)
{
    tu_rng rng = {13};
    const msd_gravity g = earth(0);
    double worst_loads = 0.0, worst_diag = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {0.04, 0.02, 0.01};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r_cm[3], r_o[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(200.0, sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        for (int i = 0; i < 3; ++i) {
            base.com[i] = tu_uniform(&rng, -1.0, 1.0);
        }
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r_cm[i] = R_LEO * u[i];
        }
        for (int i = 0; i < 3; ++i) {
            r_o[i] = r_cm[i] - (R0[i][0] * base.com[0] + R0[i][1] * base.com[1] +
                                R0[i][2] * base.com[2]);
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r_o, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tl[3];
        loads_torque(&geo, &ld, Tl);
        double Td[3], Rcm[3], Tc[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, Td, Rcm), MSD_OK);
        closed_form_torque(g.mu, pb.J, R0, Rcm, Tc);
        const double scale = v_norm(Tc), bound = loads_rounding_bound(&geo, &m, &ld);
        worst_loads = fmax(worst_loads, hv_dist(Tl, Tc) / bound);
        worst_diag = fmax(worst_diag, v_dist(Td, Tc) / scale);
        CHECK(v_dist(Rcm, r_cm) < 1e-8);
        /* the loads' rounding, plus the closed form's own (size/r)^2 truncation */
        CHECK(hv_dist(Tl, Tc) <= bound + 1e-13 * scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(Td[i], Tc[i], 1e-12, scale);
        }
    }
    printf("  offset body (|com| <= 1.7 m, |T| ~ 1e-5 N m): diagnostic vs closed form %.2e "
           "relative; through the loads %.2f of the rounding bound of the loads (~1e-12 N m)\n",
           worst_diag, worst_loads);
}

/* ---- a locked chain: the closed form of the composite inertia ---- */

/* A 20 kg base and six 30 kg links whose centres of mass sit at +-d_i along the base axes
 * (joints at O_0, all angles 0): a rigid, centrally symmetric system, so the torque that the
 * tidal forces between the bodies and the bodies' couples make together is the closed form of
 * the composite inertia J_sys about the system centre of mass, up to (d/r)^2 (2e-14). */
static void locked_chain_torque_equals_closed_form_of_composite_inertia(void)
{
    tu_rng rng = {21};
    const msd_gravity g = earth(0);
    const double d[3] = {0.8, 0.5, 0.3};
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 20.0;
    base.inertia[0][0] = 0.3;
    base.inertia[1][1] = 0.4;
    base.inertia[2][2] = 0.5;
    msd_link links[6];
    memset(links, 0, sizeof(links));
    double Jsys[3][3];
    memcpy(Jsys, base.inertia, sizeof(Jsys));
    for (int k = 0; k < 6; ++k) {
        msd_link *l = &links[k];
        l->q[0] = 1.0;
        l->axis[k % 3] = 1.0;
        l->body.mass = 30.0;
        l->body.com[k / 2] = (k % 2 ? -1.0 : 1.0) * d[k / 2];
        l->body.inertia[0][0] = 0.03 + 0.003 * (k / 2); /* the same in each pair */
        l->body.inertia[1][1] = 0.03;
        l->body.inertia[2][2] = 0.04;
        l->body.inertia[0][1] = l->body.inertia[1][0] = 0.001;
        const double *c = l->body.com, c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                Jsys[i][j] += l->body.inertia[i][j] +
                              l->body.mass * ((i == j ? c2 : 0.0) - c[i] * c[j]);
            }
        }
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 6), MSD_OK);
    double worst_closed = 0.0, worst_ref = 0.0, worst_loads = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        double q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        double T[3], Rcm[3], Tc[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, Rcm), MSD_OK);
        closed_form_torque(g.mu, Jsys, R0, Rcm, Tc);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3], Tl[3];
        ref_torque(&g, &m, &geo, Tr);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        loads_torque(&geo, &ld, Tl);
        const double scale = v_norm(Tc), bound = loads_rounding_bound(&geo, &m, &ld);
        worst_closed = fmax(worst_closed, v_dist(T, Tc) / scale);
        worst_ref = fmax(worst_ref, hv_dist(Tr, T) / scale);
        worst_loads = fmax(worst_loads, hv_dist(Tl, Tc) / scale);
        CHECK(hv_dist(Tl, Tc) <= bound + 1e-13 * scale); /* + the closed form's truncation */
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(T[i], Tc[i], 1e-12, scale);
            CHECK_CLOSE((double)Tr[i], T[i], 1e-14, scale);
        }
    }
    printf("  locked chain (7 bodies): diagnostic vs closed form %.2e, vs exact model %.2e; "
           "through the loads %.2e (relative, within the loads' rounding bound)\n",
           worst_closed, worst_ref, worst_loads);
}

/* Random chains (test_models.h) anywhere at 7000 km: the diagnostic torque against the exact
 * torque of the same model. Without central symmetry the closed form of J_sys is only good to
 * O(size/r) (about 1e-7 here): printed, to show why the test above needs the symmetry. */
static void random_chain_torque_matches_exact_model(void)
{
    tu_rng rng = {22};
    double worst_ref = 0.0, worst_closed = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
        const msd_gravity g = earth(trial % 2);
        msd_model m;
        msd_state s;
        const int n = 1 + trial % 8;
        CHECK(tu_random_system(&rng, n, trial % 4, 0.1, &m, &s));
        if ((trial / 2) % 2) { /* both forms: r_inertial is then the centre of mass */
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        double u[3];
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            s.r_inertial[i] = R_LEO * u[i];
        }
        double T[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, NULL), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3];
        ref_torque(&g, &m, &geo, Tr);
        const double scale = hv_norm(Tr);
        worst_ref = fmax(worst_ref, hv_dist(Tr, T) / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(T[i], (double)Tr[i], 1e-13, scale);
        }
        if (!g.use_j2) {
            /* composite inertia about the system centre of mass, base frame, from geo */
            double J[3][3], Rcm[3], Tc[3];
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    hp sum = 0;
                    for (int k = 0; k <= n; ++k) {
                        const msd_body *b = body_of(&m, k);
                        hp Jk = 0;
                        for (int a = 0; a < 3; ++a) {
                            for (int c = 0; c < 3; ++c) {
                                Jk += geo.C[k][i][a] * (hp)b->inertia[a][c] * geo.C[k][j][c];
                            }
                        }
                        const hp *p = geo.rho[k];
                        sum += Jk + geo.mass[k] * ((i == j ? hv_dot(p, p) : 0) - p[i] * p[j]);
                    }
                    J[i][j] = (double)sum;
                }
            }
            for (int i = 0; i < 3; ++i) {
                Rcm[i] = (double)geo.R[i];
            }
            /* the closed form in the base frame (attitude 1, position R in base frame) */
            double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
            closed_form_torque(g.mu, J, I3, Rcm, Tc);
            worst_closed = fmax(worst_closed, v_dist(Tc, T) / v_norm(Tc));
        }
    }
    printf("  random chains: diagnostic vs exact model %.2e; closed form of J_sys off by %.2e "
           "(size/r terms)\n",
           worst_ref, worst_closed);
}

/* ---- the prototype: tidal precision, Battin against naive ---- */

/* A 1e4 kg base carrying a 10 m, 300 kg arm of three links at 7000 km, random angles and
 * attitudes; the error of the gravity-gradient torque about the system centre of mass against
 * the exact torque of the same model, for: the library's diagnostic (Battin), the naive double
 * form, and the torque implied by the stored loads (library and naive), summed exactly. */
static void prototype_tidal_precision_battin_vs_naive(void)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 1.0e4;
    base.com[0] = 0.1;
    base.com[1] = -0.05;
    base.com[2] = 0.2;
    base.inertia[0][0] = 6000.0;
    base.inertia[1][1] = 8000.0;
    base.inertia[2][2] = 7000.0;
    msd_link links[3];
    memset(links, 0, sizeof(links));
    const double L = 10.0 / 3.0;
    for (int k = 0; k < 3; ++k) {
        msd_link *l = &links[k];
        l->q[0] = 1.0;
        l->b[0] = k == 0 ? 1.0 : L;
        l->b[2] = k == 0 ? 0.8 : 0.0;
        l->axis[k == 0 ? 2 : 1] = 1.0;
        l->body.mass = 100.0;
        l->body.com[0] = L / 2.0;
        l->body.inertia[0][0] = 0.5;
        l->body.inertia[1][1] = 100.0 * L * L / 12.0;
        l->body.inertia[2][2] = 100.0 * L * L / 12.0;
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 3), MSD_OK);
    const msd_gravity g = earth(0);
    tu_rng rng = {31};
    double e_battin = 0.0, e_naive = 0.0, e_loads = 0.0, e_naive_loads = 0.0, t_max = 0.0;
    double bound_max = 0.0, e_dyn = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
        double q[4], u[3], r[3], theta[3];
        tu_random_quat(&rng, q);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
            theta[i] = tu_uniform(&rng, -PI, PI);
        }
        msd_state s;
        CHECK_STATUS(msd_model_set_form(&m, trial % 2 ? MSD_FORM_ORBIT : MSD_FORM_PAPER), MSD_OK);
        CHECK_STATUS(msd_state_set(&m, r, q, theta, NULL, 0.0, &s), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3], Tl[3], Tnl[3];
        ref_torque(&g, &m, &geo, Tr);
        double Tb[3], Tn[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, Tb, NULL), MSD_OK);
        msd_loads ld, nl;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        loads_torque(&geo, &ld, Tl);
        naive_torque(&g, &m, &s, Tn, &nl);
        loads_torque(&geo, &nl, Tnl);
        t_max = fmax(t_max, hv_norm(Tr));
        e_battin = fmax(e_battin, hv_dist(Tr, Tb));
        e_naive = fmax(e_naive, hv_dist(Tr, Tn));
        double Tld[3], Tnld[3];
        for (int i = 0; i < 3; ++i) {
            Tld[i] = (double)Tl[i];
            Tnld[i] = (double)Tnl[i];
        }
        e_loads = fmax(e_loads, hv_dist(Tr, Tld));
        e_naive_loads = fmax(e_naive_loads, hv_dist(Tr, Tnld));
        const double bound = loads_rounding_bound(&geo, &m, &ld);
        bound_max = fmax(bound_max, bound);
        CHECK(hv_dist(Tr, Tld) <= bound);
        if (s.form == MSD_FORM_ORBIT) {
            /* what the dynamics sees: dL/dt, the moment about the centre of mass (inertial) */
            msd_state d;
            CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d), MSD_OK);
            hp Ti[3];
            hm_mul(geo.R0, Tr, Ti);
            e_dyn = fmax(e_dyn, hv_dist(Ti, d.H0));
        }
    }
    printf("  prototype (1e4 kg + 3 x 100 kg, 10 m arm, 7000 km; |T| up to %.3g N m), worst of "
           "100 states, reference %s:\n"
           "    gravity-gradient torque: Battin (msd_gravity_torque_about_com) %.2e N m, "
           "naive double %.2e N m\n"
           "    implied by the stored loads (double forces, summed exactly): library %.2e N m, "
           "naive forces %.2e N m (rounding bound of the loads up to %.2e N m)\n"
           "    as the dynamics sees it (ORBIT form dL/dt from these loads): %.2e N m\n",
           t_max, HP_NAME, e_battin, e_naive, e_loads, e_naive_loads, bound_max, e_dyn);
    CHECK(e_battin < 1e-15);
    CHECK(e_battin * 100.0 < e_naive);
}

/* ---- loads, callback, bad input ---- */

static void loads_are_added_and_callback_equals_direct_call(void)
{
    tu_rng rng = {61};
    const msd_gravity g = earth(1);
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&rng, 5, TU_AXES_MIXED, 0.1, &m, &s));
    s.r_inertial[0] = 4e6;
    s.r_inertial[1] = -3e6;
    s.r_inertial[2] = 5e6;
    msd_loads once, twice;
    CHECK_STATUS(msd_loads_zero(&once), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &once), MSD_OK);
    twice = once;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &twice), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK(twice.force[k][i] == 2.0 * once.force[k][i]);
            CHECK_CLOSE(twice.moment[k][i], 2.0 * once.moment[k][i], 1e-15,
                        v_norm(once.moment[k]));
        }
    }
    /* the motor torques, callback and user pointer are left alone */
    msd_loads other = once;
    other.u[2] = 3.5;
    other.user = &rng;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &other), MSD_OK);
    CHECK(other.u[2] == 3.5 && other.user == &rng && other.callback == NULL);
    /* the callback gives the same derivative as the same loads held constant */
    msd_loads cb;
    CHECK_STATUS(msd_loads_zero(&cb), MSD_OK);
    cb.callback = msd_gravity_load_callback;
    cb.user = (void *)&g;
    msd_state d1, d2;
    CHECK_STATUS(msd_derivatives(&m, &s, &cb, &work, &d1), MSD_OK);
    CHECK_STATUS(msd_derivatives(&m, &s, &once, &work, &d2), MSD_OK);
    CHECK(memcmp(&d1, &d2, sizeof(d1)) == 0);
}

static void bad_input_is_rejected_and_leaves_outputs_untouched(void)
{
    tu_rng rng = {71};
    msd_gravity g = earth(1);
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&rng, 3, TU_AXES_RANDOM, 0.1, &m, &s));
    s.r_inertial[0] = R_LEO;
    msd_loads ld, keep;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        ld.force[k][0] = 1.0 + k;
        ld.moment[k][2] = -2.0 * k;
    }
    keep = ld;
    double T[3] = {7, 7, 7}, a[3] = {7, 7, 7}, r[3] = {R_LEO, 0, 0};
    const double T7[3] = {7, 7, 7};

    CHECK_STATUS(msd_gravity_earth(NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(NULL, r, a), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(&g, NULL, a), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(&g, r, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(NULL, &m, &s, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, NULL, &s, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, &m, NULL, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_torque_about_com(NULL, &m, &s, T, NULL), MSD_ERR_NULL);

    msd_gravity bad = g;
    bad.mu = 0.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    CHECK_STATUS(msd_gravity_acceleration(&bad, r, a), MSD_ERR_OPTION);
    bad.mu = -1.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    bad.mu = NAN;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_NONFINITE);
    bad = g;
    bad.radius = 0.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    bad.use_j2 = 0; /* radius and J2 are not used without J2 */
    CHECK_STATUS(msd_gravity_acceleration(&bad, r, a), MSD_OK);
    a[0] = a[1] = a[2] = 7.0;
    bad = g;
    bad.j2 = INFINITY;
    CHECK_STATUS(msd_gravity_torque_about_com(&bad, &m, &s, T, NULL), MSD_ERR_NONFINITE);

    /* at the centre of the central body: the field is not finite */
    const double zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 0};
    CHECK_STATUS(msd_gravity_acceleration(&g, zero, a), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_gravity_acceleration(&g, nan3, a), MSD_ERR_NONFINITE);
    msd_body pt;
    memset(&pt, 0, sizeof(pt));
    pt.mass = 1.0;
    pt.inertia[0][0] = pt.inertia[1][1] = pt.inertia[2][2] = 1.0;
    msd_model m1;
    CHECK_STATUS(msd_model_build(&m1, &pt, NULL, 0), MSD_OK);
    msd_state s1;
    CHECK_STATUS(msd_state_set(&m1, (const double[3]){1e-160, 0, 0},
                               (const double[4]){1, 0, 0, 0}, NULL, NULL, 0.0, &s1),
                 MSD_OK);
    msd_loads ld1, keep1;
    CHECK_STATUS(msd_loads_zero(&ld1), MSD_OK);
    ld1.force[0][1] = 5.0;
    keep1 = ld1;
    CHECK_STATUS(msd_gravity_loads(&g, &m1, &s1, &ld1), MSD_ERR_NONFINITE);
    CHECK(memcmp(&ld1, &keep1, sizeof(ld1)) == 0);
    CHECK_STATUS(msd_gravity_torque_about_com(&g, &m1, &s1, T, NULL), MSD_ERR_NONFINITE);
    s1.r_inertial[0] = 0.0;
    CHECK_STATUS(msd_gravity_loads(&g, &m1, &s1, &ld1), MSD_ERR_NONFINITE);
    CHECK(memcmp(&ld1, &keep1, sizeof(ld1)) == 0);

    /* a bad state or model */
    msd_state bs = s;
    bs.theta[1] = NAN;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_NONFINITE);
    bs = s;
    bs.r_inertial[2] = INFINITY;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_NONFINITE);
    bs = s;
    bs.q_base[0] = bs.q_base[1] = bs.q_base[2] = bs.q_base[3] = 0.0;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_QUATERNION);
    bs = s;
    bs.form = 7;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_OPTION);
    msd_model bm = m;
    bm.magic = 0;
    CHECK_STATUS(msd_gravity_loads(&g, &bm, &s, &ld), MSD_ERR_MODEL);
    CHECK(memcmp(&ld, &keep, sizeof(ld)) == 0);
    CHECK(memcmp(T, T7, sizeof(T)) == 0);
    CHECK(a[0] == 7.0 && a[1] == 7.0 && a[2] == 7.0);

    /* a quaternion off unit norm (the stages of a step) is normalised, not rejected */
    bs = s;
    for (int i = 0; i < 4; ++i) {
        bs.q_base[i] *= 1.01;
    }
    msd_loads l_unit, l_off;
    CHECK_STATUS(msd_loads_zero(&l_unit), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&l_off), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &l_unit), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &l_off), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l_off.force[k][i], l_unit.force[k][i], 1e-14, v_norm(l_unit.force[k]));
            CHECK_CLOSE(l_off.moment[k][i], l_unit.moment[k][i], 1e-12,
                        v_norm(l_unit.moment[k]));
        }
    }

    /* the callback: its status as int; msd_step reports MSD_ERR_CALLBACK, state untouched */
    CHECK(msd_gravity_load_callback(&m, &s, NULL, NULL, &ld, NULL) == (int)MSD_ERR_NULL);
    msd_gravity neg = g;
    neg.mu = -1.0;
    CHECK(msd_gravity_load_callback(&m, &s, NULL, NULL, &ld, &neg) == (int)MSD_ERR_OPTION);
    msd_loads cb;
    CHECK_STATUS(msd_loads_zero(&cb), MSD_OK);
    cb.callback = msd_gravity_load_callback;
    cb.user = &neg;
    msd_state before = s;
    CHECK_STATUS(msd_step(&m, &s, &cb, 1.0, NULL, &work, NULL), MSD_ERR_CALLBACK);
    CHECK(memcmp(&before, &s, sizeof(s)) == 0);
    CHECK(memcmp(&ld, &keep, sizeof(ld)) == 0);
}

int main(void)
{
    printf("test_gravity_torque: high-precision reference in %s\n", HP_NAME);
    RUN(single_body_torque_equals_closed_form);
    RUN(exact_reference_resolves_the_neglected_terms);
    RUN(offset_body_torque_through_loads_and_diagnostic);
    RUN(locked_chain_torque_equals_closed_form_of_composite_inertia);
    RUN(random_chain_torque_matches_exact_model);
    RUN(prototype_tidal_precision_battin_vs_naive);
    RUN(loads_are_added_and_callback_equals_direct_call);
    RUN(bad_input_is_rejected_and_leaves_outputs_untouched);
    return TU_RESULT();
}
