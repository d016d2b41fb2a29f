/* test_robotics_wheels.c - the dynamics functions of msd_robotics.h on models with reaction
 * wheels: the generalised Jacobian against a free-floating simulation with spinning wheels,
 * inverse dynamics round trips through the forward dynamics with wheel torques and friction,
 * the Coriolis matrix (passivity and consistency), and the second-order form of a dual-spin
 * body against the closed form of Euler's equations with a constant internal momentum. */
#include "msd_robotics.h"
#include "test_dynamics.h"

static const int AXES[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};

/* A random chain with nw random wheels (axial inertia 0.05..0.2 kg m^2, friction as given)
 * spinning at 50..200 rad/s relative to the base, and random rates (scale rate_scale). */
static int random_system_with_wheels(tu_rng *r, int n, int axes, int nw, double friction,
                                     double rate_scale, msd_model *m, msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(r, n, axes, &base, links);
    if (msd_model_build(m, &base, links, n) != MSD_OK) {
        return 0;
    }
    for (int i = 0; i < nw; ++i) {
        double a[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = tu_uniform(r, -1.0, 1.0);
        }
        if (msd_model_add_wheel(m, a, tu_uniform(r, 0.05, 0.2), friction) != MSD_OK) {
            return 0;
        }
    }
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, n, rate_scale, &v);
    for (int i = 0; i < nw; ++i) {
        v.wheel_rate[i] = tu_uniform(r, 50.0, 200.0);
    }
    return msd_state_set(m, pos, q, theta, &v, 0.0, s) == MSD_OK;
}

static void generalized_jacobian_with_wheels_predicts_free_floating_motion(void)
{
    tu_rng r = {777};
    double worst = 0.0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 2 + trial % 6;
        msd_model m;
        msd_state s[5];
        CHECK(random_system_with_wheels(&r, n, AXES[trial % 4], 1 + trial % 3, 0.0, 0.3, &m,
                                        &s[0]));
        msd_loads L;
        CHECK_STATUS(msd_loads_zero(&L), MSD_OK);
        L.callback = smooth_torques;
        const double h = 1e-3;
        msd_work w;
        for (int i = 1; i < 5; ++i) {
            s[i] = s[i - 1];
            CHECK_STATUS(msd_step(&m, &s[i], &L, h, NULL, &w, NULL), MSD_OK);
        }
        const double pt[3] = {0.1, -0.2, 0.3};
        double rp[5][3];
        for (int i = 0; i < 5; ++i) {
            CHECK_STATUS(msd_point_pose(&m, &s[i], n, pt, rp[i], NULL), MSD_OK);
        }
        msd_free_floating ff;
        CHECK_STATUS(msd_generalized_jacobian(&m, &s[2], n, pt, &ff), MSD_OK);
        msd_rates V;
        CHECK_STATUS(msd_rates_get(&m, &s[2], NULL, &V), MSD_OK);
        double pred[3], base[6];
        for (int i = 0; i < 6; ++i) {
            base[i] = ff.base_drift[i];
            for (int j = 0; j < n; ++j) {
                base[i] += ff.base_map[i][j] * V.thetadot[j];
            }
        }
        for (int i = 0; i < 3; ++i) {
            pred[i] = ff.drift[i];
            for (int j = 0; j < n; ++j) {
                pred[i] += ff.Jg[i][j] * V.thetadot[j];
            }
            /* the base rates from the momenta with the wheels' momenta held */
            CHECK_CLOSE(base[i], V.v_base[i], 1e-12, 1.0);
            CHECK_CLOSE(base[3 + i], V.w_base[i], 1e-12, 1.0);
        }
        double scale = 0.0;
        for (int i = 0; i < 3; ++i) {
            scale = fmax(scale, fabs(pred[i]));
        }
        for (int i = 0; i < 3; ++i) {
            const double d1 = (rp[3][i] - rp[1][i]) / (2.0 * h);
            const double d2 = (rp[4][i] - rp[0][i]) / (4.0 * h);
            const double fd = (4.0 * d1 - d2) / 3.0;
            worst = fmax(worst, fabs(pred[i] - fd) / scale);
            CHECK_CLOSE(pred[i], fd, 1e-8, scale);
        }
    }
    printf("  J_g thetadot + drift vs differences of a simulated pose (1-3 wheels): %.2e\n", worst);
}

/* The state derivative's momentum rates p' = [P0'; H0'; Ha'] (PAPER form). */
static void pdot_of(const msd_state *d, int n, double *pdot)
{
    memcpy(pdot, d->P0, 3 * sizeof(double));
    memcpy(pdot + 3, d->H0, 3 * sizeof(double));
    memcpy(pdot + 6, d->Ha, (size_t)n * sizeof(double));
}

static void inverse_dynamics_with_wheels_round_trips(void)
{
    tu_rng r = {4711};
    double worst = 0.0;
    for (int trial = 0; trial < 16; ++trial) {
        const int n = trial % 8, nw = 1 + trial % MSD_MAX_WHEELS;
        msd_model m;
        msd_state s;
        CHECK(random_system_with_wheels(&r, n, AXES[trial % 4], nw, 0.01 * (trial % 2), 1.0, &m,
                                        &s));
        const int dof = 6 + n;
        msd_rates A;
        tu_random_rates(&r, n, 2.0, &A);
        msd_loads ext;
        CHECK_STATUS(msd_loads_zero(&ext), MSD_OK);
        for (int i = 0; i < nw; ++i) {
            ext.u_wheel[i] = tu_uniform(&r, -0.5, 0.5);
        }
        double q[DOFMAX];
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, &ext, q), MSD_OK);
        msd_loads L = ext;
        for (int i = 0; i < 3; ++i) {
            L.force[0][i] += q[i];
            L.moment[0][i] += q[3 + i];
        }
        for (int k = 0; k < n; ++k) {
            L.u[k] += q[6 + k];
        }
        /* the forward dynamics with these loads must give the acceleration asked for:
         * p' = M Vdot + Mdot V + [0; sum h_i' a_i; 0] (the wheels' momenta are in H0) */
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], mdv[DOFMAX];
        pdot_of(&d, n, pdot);
        vec_of(&A, n, Vd);
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        mdot_v_fd(&m, &s, V, mdv);
        double hw[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < nw; ++i) {
            const double hdot = ext.u_wheel[i] - m.wheel_friction[i] * Vr.wheel_rate[i];
            CHECK_CLOSE(d.hw[i], hdot, 1e-14, 1.0);
            for (int c = 0; c < 3; ++c) {
                hw[c] += hdot * m.wheel_axis[i][c];
            }
        }
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double lhs = mdv[i] + (i >= 3 && i < 6 ? hw[i - 3] : 0.0);
            for (int j = 0; j < dof; ++j) {
                lhs += M[i * dof + j] * Vd[j];
            }
            worst = fmax(worst, fabs(pdot[i] - lhs) / scale);
            CHECK_CLOSE(pdot[i], lhs, 1e-9, scale);
        }
        /* free floating: zero base wrench, the joint accelerations of A: the base acceleration
         * and joint torques then reproduce A's joint part through the forward dynamics */
        double base_accel[6], u[MSD_MAX_LINKS];
        CHECK_STATUS(msd_inverse_dynamics_free_floating(&m, &s, A.thetadot, &ext, base_accel, u),
                     MSD_OK);
        msd_loads F = ext;
        for (int k = 0; k < n; ++k) {
            F.u[k] += u[k];
        }
        CHECK_STATUS(msd_derivatives(&m, &s, &F, &w, &d), MSD_OK);
        pdot_of(&d, n, pdot);
        for (int i = 0; i < 6; ++i) {
            Vd[i] = base_accel[i];
        }
        const double sc2 = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double lhs = mdv[i] + (i >= 3 && i < 6 ? hw[i - 3] : 0.0);
            for (int j = 0; j < dof; ++j) {
                lhs += M[i * dof + j] * Vd[j];
            }
            CHECK_CLOSE(pdot[i], lhs, 1e-9, sc2);
        }
    }
    printf("  inverse dynamics with 1-4 wheels (torques, friction) vs forward: %.2e\n", worst);
}

static void coriolis_with_wheels_is_passive_and_consistent(void)
{
    tu_rng r = {9001};
    double worst_skew = 0.0, worst = 0.0;
    for (int trial = 0; trial < 12; ++trial) {
        const int n = trial % 7, nw = 1 + trial % 3;
        msd_model m;
        msd_state s;
        CHECK(random_system_with_wheels(&r, n, AXES[trial % 4], nw, 0.0, 1.0, &m, &s));
        const int dof = 6 + n;
        double C[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX], M[DOFMAX * DOFMAX];
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        double cs = max_abs(C, dof * dof);
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                const double e = fabs(Md[i * dof + j] - C[i * dof + j] - C[j * dof + i]) / cs;
                worst_skew = fmax(worst_skew, e);
                CHECK(e < 1e-12);
            }
        }
        /* no loads, no friction: M Vdot + C V = 0 with Vdot from the forward dynamics,
         * Vdot = M^-1 (p' - Mdot V) (wheels' momenta constant) */
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
        double pdot[DOFMAX], V[DOFMAX], mdv[DOFMAX];
        pdot_of(&d, n, pdot);
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        mdot_v_fd(&m, &s, V, mdv);
        /* M Vdot = p' - Mdot V, so the check is p' - Mdot V + C V = 0 */
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double cv = 0.0;
            for (int j = 0; j < dof; ++j) {
                cv += C[i * dof + j] * V[j];
            }
            const double e = fabs(pdot[i] - mdv[i] + cv) / scale;
            worst = fmax(worst, e);
            CHECK_MSG(e < 1e-9, "row %d: %.3g", i, e);
        }
    }
    printf("  with wheels: Mdot - C - C^T %.2e, M Vdot + C V = 0 %.2e\n", worst_skew, worst);
}

/* A rigid body with a constant internal momentum h along z spinning at Om about z (Euler:
 * I w' + w x (I w + h) = 0): nutation at sqrt(((Iz - Iy) Om + h) ((Iz - Ix) Om + h) / (Ix Iy)). */
static void dual_spin_second_order_matches_euler(void)
{
    const double Ix = 100.0, Iy = 120.0, Om = 1.0, Jw = 0.2;
    const double Iz_cases[2] = {150.0, 60.0}; /* major and minor axis */
    for (int c = 0; c < 2; ++c) {
        const double Iz = Iz_cases[c];
        msd_body b;
        memset(&b, 0, sizeof(b));
        b.mass = 300.0;
        b.inertia[0][0] = Ix;
        b.inertia[1][1] = Iy;
        b.inertia[2][2] = Iz;
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
        const double ax[3] = {0.0, 0.0, 1.0};
        CHECK_STATUS(msd_model_add_wheel(&m, ax, Jw, 0.0), MSD_OK);
        msd_rates v;
        memset(&v, 0, sizeof(v));
        v.w_base[2] = Om;
        v.wheel_rate[0] = 400.0;
        const double h = Jw * (Om + 400.0);
        const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r0, q0, NULL, &v, 0.0, &s), MSD_OK);
        static msd_second_order so;
        CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
        double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
        CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
        const double wn = sqrt(((Iz - Iy) * Om + h) * ((Iz - Ix) * Om + h) / (Ix * Iy));
        double best = INFINITY;
        for (int k = 0; k < 6; ++k) {
            best = fmin(best, hypot(re[k], im[k] - wn));
        }
        printf("  dual spin (Iz %.0f, h %.1f N m s): nutation %.9f rad/s, closed form %.9f\n", Iz,
               h, wn + best, wn);
        CHECK(best < 1e-9 * wn);
        for (int k = 0; k < 6; ++k) {
            CHECK(re[k] < 1e-9); /* the wheel stabilises the minor-axis spin */
        }
        /* the wheel in G and K: G_xy = h - Om (Ix + Iy - Iz), K_xx = Om ((Iz - Iy) Om + h) */
        CHECK_CLOSE(so.G[0][1], h - Om * (Ix + Iy - Iz), 1e-9, 1.0);
        CHECK_CLOSE(so.K[0][0], Om * ((Iz - Iy) * Om + h), 1e-9, 1.0);
    }
}

int main(void)
{
    RUN(generalized_jacobian_with_wheels_predicts_free_floating_motion);
    RUN(inverse_dynamics_with_wheels_round_trips);
    RUN(coriolis_with_wheels_is_passive_and_consistent);
    RUN(dual_spin_second_order_matches_euler);
    return TU_RESULT();
}
