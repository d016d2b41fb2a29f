/* test_loads.c - the loads room (src/loads.c, src/loads_input.c): a force F at a point r of body k is stored as
 * the force F and the moment r x F about O_k; forces and couples accumulate; msd_loads_zero
 * clears everything; a force at a point enters the momentum balance as the force and its
 * moment; and each component alone, on any body, changes the momentum derivatives by exactly
 * the external force and moment. */
#include "test_chains.h"

static msd_work work;

static void force_at_a_point_is_the_force_and_its_moment_about_the_body_origin(void)
{
    msd_model m;
    msd_state s;
    random_system(60, 4, TU_AXES_RANDOM, &m, &s);
    tu_rng r = {61};
    for (int body = 0; body <= m.n; ++body) {
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        double F[3] = {0.0, 0.0, 0.0}, G[3] = {0.0, 0.0, 0.0}, Cp[3] = {0.0, 0.0, 0.0};
        for (int t = 0; t < 5; ++t) {
            double p[3], f[3], c[3], rxf[3];
            for (int i = 0; i < 3; ++i) {
                p[i] = tu_uniform(&r, -2.0, 2.0);
                f[i] = tu_uniform(&r, -50.0, 50.0);
                c[i] = tu_uniform(&r, -5.0, 5.0);
            }
            CHECK_STATUS(msd_loads_add_force(&ld, &m, body, p, f), MSD_OK);
            CHECK_STATUS(msd_loads_add_couple(&ld, &m, body, c), MSD_OK);
            cross(p, f, rxf);
            for (int i = 0; i < 3; ++i) {
                F[i] += f[i];
                G[i] += rxf[i];
                Cp[i] += c[i];
            }
        }
        for (int k = 0; k <= m.n; ++k) {
            for (int i = 0; i < 3; ++i) {
                if (k == body) {
                    CHECK_CLOSE(ld.force[k][i], F[i], 1e-14, 250.0);
                    CHECK_CLOSE(ld.moment[k][i], G[i] + Cp[i], 1e-13, 500.0);
                } else {
                    CHECK(ld.force[k][i] == 0.0 && ld.moment[k][i] == 0.0);
                }
            }
        }
        for (int k = 0; k < m.n; ++k) {
            CHECK(ld.u[k] == 0.0);
        }
        CHECK(ld.callback == NULL);
    }
    msd_loads ld;
    fill(&ld, sizeof(ld));
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    CHECK(ld.callback == NULL && ld.user == NULL);
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK(ld.force[k][i] == 0.0 && ld.moment[k][i] == 0.0);
        }
    }
    for (int i = 0; i < 3; ++i) {
        CHECK(ld.accel_inertial[i] == 0.0);
    }
}

/* A free body at rest (PAPER form, O_0 at its centre of mass): a force f at the point r
 * gives dP0/dt = f and dH0/dt = r x f (the moment about O_0), nothing else moves yet. */
static void force_at_a_point_enters_the_momentum_balance_as_force_and_moment(void)
{
    msd_body b;
    memset(&b, 0, sizeof(b));
    b.mass = 5.0;
    diag(b.inertia, 1.0, 2.0, 2.5);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
    const double r0[3] = {1.0, -2.0, 3.0}, q0[4] = {0.5, 0.5, -0.5, 0.5};
    msd_state s, d;
    CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, NULL, 0.0, &s), MSD_OK);
    const double p[3] = {0.3, -0.4, 1.2}, f[3] = {2.0, 7.0, -3.0};
    double rxf[3];
    cross(p, f, rxf);
    msd_loads ld;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    CHECK_STATUS(msd_loads_add_force(&ld, &m, 0, p, f), MSD_OK);
    CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(d.P0[i], f[i], 1e-15, 1.0);
        CHECK_CLOSE(d.H0[i], rxf[i], 1e-15, 1.0);
        CHECK(d.r_inertial[i] == 0.0);
    }
    for (int i = 0; i < 4; ++i) {
        CHECK(d.q_base[i] == 0.0);
    }
}

/* ---- loads, one component at a time, against the momentum balance ---- */

/* A force f at O_b and a couple g on body b change the momentum derivatives by exactly the
 * external force and moment: PAPER  dP0 += R_b f,  dH0 += p_b x R_b f + R_b g (base frame);
 * ORBIT  dP_I += R0 R_b f,  dL_I += R0 ((p_b - r_cm) x R_b f + R_b g) (inertial, about the
 * centre of mass). Each of the six components alone, on the outermost body and on a middle
 * one, with both rate methods. */
static void single_component_loads_enter_the_momentum_balance(void)
{
    for (int form = MSD_FORM_PAPER; form <= MSD_FORM_ORBIT; ++form) {
        for (int meth = MSD_RATES_CHOLESKY; meth <= MSD_RATES_ARTICULATED; ++meth) {
            msd_model m;
            msd_state s;
            random_system(500 + 2 * (uint64_t)form + (uint64_t)meth, 5,
                          meth == MSD_RATES_CHOLESKY ? TU_AXES_ALIGNED : TU_AXES_RANDOM, &m, &s);
            CHECK_STATUS(msd_model_set_rates_method(&m, (msd_rates_method)meth), MSD_OK);
            if (form == MSD_FORM_ORBIT) {
                CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
            }
            chain c;
            chain_of(&m, s.theta, &c);
            double R0[3][3], r_cm[3], v_cm[3];
            tu_quat_matrix(s.q_base, R0);
            CHECK_STATUS(msd_center_of_mass(&m, &s, &work, r_cm, v_cm), MSD_OK);
            msd_state d0, d1;
            CHECK_STATUS(msd_derivatives(&m, &s, NULL, &work, &d0), MSD_OK);
            const int bodies[2] = {m.n, 2};
            for (int bi = 0; bi < 2; ++bi) {
                const int b = bodies[bi];
                for (int comp = 0; comp < 6; ++comp) {
                    msd_loads ld;
                    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
                    double f[3] = {0.0, 0.0, 0.0}, g[3] = {0.0, 0.0, 0.0};
                    const double o[3] = {0.0, 0.0, 0.0};
                    if (comp < 3) {
                        f[comp] = 3.0;
                        CHECK_STATUS(msd_loads_add_force(&ld, &m, b, o, f), MSD_OK);
                    } else {
                        g[comp - 3] = -2.0;
                        CHECK_STATUS(msd_loads_add_couple(&ld, &m, b, g), MSD_OK);
                    }
                    CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d1), MSD_OK);
                    double F[3], G[3], lever[3], mo[3], dP[3], dH[3];
                    mat_vec(c.R[b], f, F);
                    mat_vec(c.R[b], g, G);
                    for (int i = 0; i < 3; ++i) {
                        lever[i] = c.p[b][i] - (form == MSD_FORM_ORBIT ? r_cm[i] : 0.0);
                    }
                    cross(lever, F, mo);
                    for (int i = 0; i < 3; ++i) {
                        mo[i] += G[i];
                    }
                    if (form == MSD_FORM_ORBIT) {
                        mat_vec(R0, F, dP);
                        mat_vec(R0, mo, dH);
                    } else {
                        memcpy(dP, F, sizeof(dP));
                        memcpy(dH, mo, sizeof(dH));
                    }
                    const double scale = 3.0 * (norm(lever) + 1.0);
                    for (int i = 0; i < 3; ++i) {
                        CHECK_CLOSE(d1.P0[i] - d0.P0[i], dP[i], 1e-12, scale);
                        CHECK_CLOSE(d1.H0[i] - d0.H0[i], dH[i], 1e-12, scale);
                    }
                }
            }
        }
    }
}

int main(void)
{
    RUN(force_at_a_point_is_the_force_and_its_moment_about_the_body_origin);
    RUN(force_at_a_point_enters_the_momentum_balance_as_force_and_moment);
    RUN(single_component_loads_enter_the_momentum_balance);
    return TU_RESULT();
}
