/* test_gravity_field.c - the gravity field (msd_gravity.h, src/gravity.c): the J2 acceleration
 * is the gradient of its potential, the J2 couple matches exact mass points, the forces are the
 * field at each centre of mass, and wheel rotors feel the gradient. References:
 * support/test_gravity.h. */
#include "test_gravity.h"

/* ---- J2 ---- */

/* The J2 acceleration is the gradient of the J2 potential (central differences in high
 * precision, h = 1 m: truncation (h/r)^2), the point-mass part is -mu r/|r|^3. */
static void j2_acceleration_is_gradient_of_potential(void)
{
    tu_rng rng = {41};
    const msd_gravity g1 = earth(1), g0 = earth(0);
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        double u[3], r[3], a1[3], a0[3];
        random_unit(&rng, u);
        const double rn = tu_uniform(&rng, 6.5e6, 4.2e7);
        for (int i = 0; i < 3; ++i) {
            r[i] = rn * u[i];
        }
        CHECK_STATUS(msd_gravity_acceleration(&g1, r, a1), MSD_OK);
        CHECK_STATUS(msd_gravity_acceleration(&g0, r, a0), MSD_OK);
        const double k = g0.mu / (rn * rn * rn);
        double grad[3];
        for (int i = 0; i < 3; ++i) {
            hp rp[3], rm[3];
            hv_from(r, rp);
            hv_from(r, rm);
            rp[i] += 1;
            rm[i] -= 1;
            grad[i] = (double)((ref_j2_potential(&g1, rp) - ref_j2_potential(&g1, rm)) / 2);
        }
        const double scale = v_norm(grad);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(a0[i], -k * r[i], 1e-15, k * rn);
            CHECK_CLOSE(a1[i] - a0[i], grad[i], 1e-11, scale);
            worst = fmax(worst, fabs(a1[i] - a0[i] - grad[i]) / scale);
        }
    }
    printf("  J2 acceleration vs gradient of the J2 potential: %.2e relative\n", worst);
}

/* The J2 part of the gradient couple against the exact torque of six mass points in the J2
 * field (the J2 part of the exact torque is exact_on - exact_off, of the library's
 * lib_on - lib_off). */
static void j2_couple_matches_exact_mass_points(void)
{
    tu_rng rng = {42};
    const msd_gravity g1 = earth(1), g0 = earth(0);
    double worst_total = 0.0, worst_j2 = 0.0, j2_share = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {0.04, 0.02, 0.01};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(500.0, sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads l1, l0;
        CHECK_STATUS(msd_loads_zero(&l1), MSD_OK);
        CHECK_STATUS(msd_loads_zero(&l0), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g1, &m, &s, &l1), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g0, &m, &s, &l0), MSD_OK);
        hp R0h[3][3], T1[3], T0[3];
        ref_quat_matrix(s.q_base, R0h);
        point_body_torque(&g1, &pb, R0h, r, T1);
        point_body_torque(&g0, &pb, R0h, r, T0);
        hp dT[3];
        double dl[3];
        for (int i = 0; i < 3; ++i) {
            dT[i] = T1[i] - T0[i];
            dl[i] = l1.moment[0][i] - l0.moment[0][i];
        }
        const double scale = hv_norm(T1), scale_j2 = hv_norm(dT);
        worst_total = fmax(worst_total, hv_dist(T1, l1.moment[0]) / scale);
        worst_j2 = fmax(worst_j2, hv_dist(dT, dl) / scale_j2);
        j2_share = fmax(j2_share, scale_j2 / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l1.moment[0][i], (double)T1[i], 1e-12, scale);
            CHECK_CLOSE(dl[i], (double)dT[i], 1e-9, scale_j2);
        }
        /* and the J2 field at the centre of mass (the uniform part) */
        double a[3];
        CHECK_STATUS(msd_gravity_acceleration(&g1, r, a), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l1.accel_inertial[i], a[i], 1e-14, v_norm(a));
        }
    }
    printf("  J2 couple: total vs exact mass points %.2e, J2 part %.2e relative (J2 part up to "
           "%.1e of the torque)\n",
           worst_total, worst_j2, j2_share);
}

/* With J2 on a chain: every body's force is m_k a(r_k) (msd_gravity_acceleration at its
 * centre of mass), and the diagnostic matches the exact model (random_chain test). */
static void forces_are_the_field_at_each_centre_of_mass(void)
{
    tu_rng rng = {43};
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const msd_gravity g = earth(trial % 2);
        msd_model m;
        msd_state s;
        const int n = 1 + trial % 6;
        CHECK(tu_random_system(&rng, n, trial % 4, 0.1, &m, &s));
        if ((trial / 2) % 2) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        double u[3];
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            s.r_inertial[i] = R_LEO * u[i];
        }
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        for (int k = 0; k <= n; ++k) {
            double rk[3], a[3];
            hp rb[3], ri[3];
            for (int i = 0; i < 3; ++i) {
                rb[i] = geo.R[i] + geo.rho[k][i];
            }
            hm_mul(geo.R0, rb, ri);
            for (int i = 0; i < 3; ++i) {
                rk[i] = (double)ri[i];
            }
            CHECK_STATUS(msd_gravity_acceleration(&g, rk, a), MSD_OK);
            hp ah[3], ab[3], ak[3];
            hv_from(a, ah);
            hm_tmul(geo.R0, ah, ab);
            hm_tmul(geo.C[k], ab, ak);
            /* the stored force is the tidal part; the field at the system's centre of mass is
             * the loads' uniform acceleration: together the field at r_k */
            hp au[3], aub[3], auk[3];
            hv_from(ld.accel_inertial, au);
            hm_tmul(geo.R0, au, aub);
            hm_tmul(geo.C[k], aub, auk);
            const double mk = body_of(&m, k)->mass, scale = mk * v_norm(a);
            for (int i = 0; i < 3; ++i) {
                const double f = mk * (double)ak[i];
                const double stored = (double)((hp)ld.force[k][i] + (hp)mk * auk[i]);
                CHECK_CLOSE(stored, f, 1e-14, scale);
                worst = fmax(worst, fabs(stored - f) / scale);
            }
        }
    }
    printf("  forces vs m_k a(r_k): %.2e relative\n", worst);
}

/* Reaction wheels: the base's inertia excludes the rotors' axial inertia (msd.h), but their
 * mass feels the gradient; the base's couple is that of the base with the rotors' axial
 * inertia added, as for the same base without wheels holding it. */
static void wheel_rotors_feel_the_gradient(void)
{
    tu_rng rng = {44};
    const msd_gravity g = earth(1);
    msd_model m, mw;
    msd_state s;
    CHECK(tu_random_system(&rng, 2, TU_AXES_RANDOM, 0.1, &m, &s));
    const double axes[2][3] = {{1.0, 0.0, 0.0}, {0.3, -0.5, 0.8}};
    const double Jw[2] = {0.7, 1.3};
    msd_body base = m.base;
    msd_link links[2] = {m.link[0], m.link[1]};
    mw = m;
    for (int w = 0; w < 2; ++w) {
        CHECK_STATUS(msd_model_add_wheel(&mw, axes[w], Jw[w], 0.0), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                base.inertia[i][j] += Jw[w] * mw.wheel_axis[w][i] * mw.wheel_axis[w][j];
            }
        }
    }
    msd_model mj;
    CHECK_STATUS(msd_model_build(&mj, &base, links, 2), MSD_OK);
    s.r_inertial[0] = 5e6;
    s.r_inertial[1] = 4e6;
    s.r_inertial[2] = 2e6;
    msd_loads lw, lj, l0;
    CHECK_STATUS(msd_loads_zero(&lw), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&lj), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&l0), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &mw, &s, &lw), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &mj, &s, &lj), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &l0), MSD_OK);
    double diff = 0.0;
    for (int k = 0; k <= 2; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(lw.moment[k][i], lj.moment[k][i], 1e-13, v_norm(lj.moment[k]));
            CHECK(lw.force[k][i] == lj.force[k][i]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        diff = fmax(diff, fabs(lw.moment[0][i] - l0.moment[0][i]));
    }
    CHECK(diff > 1e-9); /* the wheels do change the base's couple */
}

int main(void)
{
    printf("test_gravity_field: high-precision reference in %s\n", HP_NAME);
    RUN(j2_acceleration_is_gradient_of_potential);
    RUN(j2_couple_matches_exact_mass_points);
    RUN(forces_are_the_field_at_each_centre_of_mass);
    RUN(wheel_rotors_feel_the_gradient);
    return TU_RESULT();
}
