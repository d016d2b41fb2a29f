/* test_robotics.c - kinematics, Jacobians, generalised Jacobian, inverse dynamics and the
 * Coriolis matrix (src/kinematics.c, src/inverse_dynamics.c, src/coriolis.c) against finite
 * differences, simulation and msd's forward dynamics. */
#include "msd_robotics.h"

#include <float.h>

#include <float.h>
#include "test_dynamics.h"

static const int AXES[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};

/* ---- priority 1: kinematics and Jacobians ---- */

static void jacobians_match_finite_differences_of_the_pose(void)
{
    tu_rng r = {101};
    for (int trial = 0; trial < 24; ++trial) {
        const int n = 1 + trial % 7;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 0.5, &m, &s));
        const int body = (int)(tu_next(&r) % (uint64_t)(n + 1));
        double pt[3], Jb[6][6], J[6][MSD_MAX_LINKS];
        random_point(&r, pt);
        CHECK_STATUS(msd_point_jacobian(&m, &s, body, pt, Jb, J), MSD_OK);
        const double zero[MSD_MAX_LINKS] = {0};
        /* joint columns */
        for (int j = 0; j < n; ++j) {
            double td[MSD_MAX_LINKS] = {0}, fd[6];
            td[j] = 1.0;
            pose_rate(&m, &s, body, pt, td, zero, zero, fd);
            for (int i = 0; i < 6; ++i) {
                CHECK_CLOSE(J[i][j], fd[i], 1e-8, 1.0);
            }
        }
        /* base columns */
        for (int j = 0; j < 6; ++j) {
            double e[3] = {0.0, 0.0, 0.0}, fd[6];
            e[j % 3] = 1.0;
            pose_rate(&m, &s, body, pt, zero, j < 3 ? e : zero, j < 3 ? zero : e, fd);
            for (int i = 0; i < 6; ++i) {
                CHECK_CLOSE(Jb[i][j], fd[i], 1e-8, 1.0);
            }
        }
        /* along the motion: the velocity of the point */
        msd_rates V;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &V), MSD_OK);
        double v[3], w[3], fd[6];
        CHECK_STATUS(msd_point_velocity(&m, &s, body, pt, v, w), MSD_OK);
        pose_rate(&m, &s, body, pt, V.thetadot, V.v_base, V.w_base, fd);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(v[i], fd[i], 1e-8, 1.0);
            CHECK_CLOSE(w[i], fd[3 + i], 1e-8, 1.0);
        }
    }
}

static void pose_is_the_same_in_both_state_forms(void)
{
    tu_rng r = {7};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 5, TU_AXES_RANDOM, 0.5, &m, &s));
    msd_state o = s;
    CHECK_STATUS(msd_state_convert(&m, &o, MSD_FORM_ORBIT), MSD_OK);
    const double pt[3] = {0.1, -0.2, 0.3};
    double ra[3], rb[3], va[3], vb[3];
    CHECK_STATUS(msd_point_pose(&m, &s, 5, pt, ra, NULL), MSD_OK);
    CHECK_STATUS(msd_point_pose(&m, &o, 5, pt, rb, NULL), MSD_OK);
    CHECK_STATUS(msd_point_velocity(&m, &s, 5, pt, va, NULL), MSD_OK);
    CHECK_STATUS(msd_point_velocity(&m, &o, 5, pt, vb, NULL), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(ra[i], rb[i], 1e-12, 1.0);
        CHECK_CLOSE(va[i], vb[i], 1e-12, 1.0);
    }
}

static void bad_arguments_are_rejected_and_outputs_untouched(void)
{
    tu_rng r = {9};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_RANDOM, 0.5, &m, &s));
    double rp[3] = {42.0, 42.0, 42.0};
    CHECK_STATUS(msd_point_pose(&m, &s, 4, NULL, rp, NULL), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_point_pose(&m, &s, -1, NULL, rp, NULL), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_point_pose(NULL, &s, 0, NULL, rp, NULL), MSD_ERR_NULL);
    const double nanpt[3] = {NAN, 0.0, 0.0};
    CHECK_STATUS(msd_point_pose(&m, &s, 1, nanpt, rp, NULL), MSD_ERR_NONFINITE);
    /* a finite point whose inertial position overflows (fuzz finding) */
    const double farpt[3] = {DBL_MAX, DBL_MAX, DBL_MAX};
    CHECK_STATUS(msd_point_pose(&m, &s, 1, farpt, rp, NULL), MSD_ERR_NONFINITE);
    double jbf[6][6], jmf[6][MSD_MAX_LINKS];
    jbf[0][0] = 42.0;
    CHECK_STATUS(msd_point_jacobian(&m, &s, 1, farpt, jbf, jmf), MSD_ERR_NONFINITE);
    CHECK(jbf[0][0] == 42.0);
    msd_state bad = s;
    bad.q_base[0] = 3.0;
    CHECK_STATUS(msd_point_pose(&m, &bad, 1, NULL, rp, NULL), MSD_ERR_QUATERNION);
    msd_model broken = m;
    broken.magic = 0u;
    CHECK_STATUS(msd_point_pose(&broken, &s, 1, NULL, rp, NULL), MSD_ERR_MODEL);
    CHECK(rp[0] == 42.0 && rp[1] == 42.0 && rp[2] == 42.0);
    double q[DOFMAX];
    CHECK_STATUS(msd_inverse_dynamics(&m, &s, NULL, NULL, q), MSD_ERR_NULL);
    double C[DOFMAX * DOFMAX];
    CHECK_STATUS(msd_mass_matrix_derivative(&m, &s, 0, C), MSD_ERR_LINK_COUNT);
    const double axis[3] = {0.0, 0.0, 1.0};
    msd_model wheels = m;
    CHECK_STATUS(msd_model_add_wheel(&wheels, axis, 0.1, 0.0), MSD_OK);
    msd_state sw;
    CHECK_STATUS(msd_state_set(&wheels, s.r_inertial, s.q_base, s.theta, NULL, 0.0, &sw),
                 MSD_OK);
    /* wheels are supported (tests/unit/test_robotics_wheels.c) */
    CHECK_STATUS(msd_coriolis_matrix(&wheels, &sw, C, NULL), MSD_OK);
    double sigma[6];
    CHECK_STATUS(msd_singular_values(C, 6, 3, 2, sigma), MSD_ERR_SIZE);
    CHECK_STATUS(msd_singular_values(C, 0, 3, 3, sigma), MSD_ERR_SIZE);
    CHECK_STATUS(msd_singular_values(C, 6, MSD_MAX_DOF + 1, MSD_MAX_DOF + 1, sigma), MSD_ERR_SIZE);
}

/* ---- priority 2: generalised Jacobian ---- */

static void generalized_jacobian_predicts_free_floating_motion(void)
{
    tu_rng r = {2024};
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 2 + trial % 6;
        msd_model m;
        msd_state s[5];
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 0.3, &m, &s[0]));
        if (trial % 2 == 1) { /* zero total momentum: no drift */
            msd_rates V;
            CHECK_STATUS(msd_rates_get(&m, &s[0], NULL, &V), MSD_OK);
            msd_state z;
            CHECK_STATUS(msd_state_set(&m, s[0].r_inertial, s[0].q_base, s[0].theta, NULL, 0.0,
                                       &z),
                         MSD_OK);
            memcpy(z.Ha, s[0].Ha, sizeof(z.Ha));
            s[0] = z;
        }
        msd_loads L;
        CHECK_STATUS(msd_loads_zero(&L), MSD_OK);
        L.callback = smooth_torques;
        const double h = 1e-3;
        msd_work w;
        for (int i = 1; i < 5; ++i) {
            s[i] = s[i - 1];
            CHECK_STATUS(msd_step(&m, &s[i], &L, h, NULL, &w, NULL), MSD_OK);
        }
        double pt[3], rp[5][3], Rp[5][3][3];
        random_point(&r, pt);
        for (int i = 0; i < 5; ++i) {
            CHECK_STATUS(msd_point_pose(&m, &s[i], n, pt, rp[i], Rp[i]), MSD_OK);
        }
        msd_free_floating ff;
        CHECK_STATUS(msd_generalized_jacobian(&m, &s[2], n, pt, &ff), MSD_OK);
        msd_rates V;
        CHECK_STATUS(msd_rates_get(&m, &s[2], NULL, &V), MSD_OK);
        double pred[6], base[6];
        for (int i = 0; i < 6; ++i) {
            pred[i] = ff.drift[i];
            base[i] = ff.base_drift[i];
            for (int j = 0; j < n; ++j) {
                pred[i] += ff.Jg[i][j] * V.thetadot[j];
                base[i] += ff.base_map[i][j] * V.thetadot[j];
            }
        }
        /* base motion from momentum conservation equals the state's rates */
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(base[i], V.v_base[i], 1e-12, 1.0);
            CHECK_CLOSE(base[3 + i], V.w_base[i], 1e-12, 1.0);
            if (trial % 2 == 1) {
                CHECK(fabs(ff.drift[i]) < 1e-12);
            }
        }
        /* Richardson-extrapolated central differences (O(h^4)) of the inertial pose */
        double fd[6], W[3][3];
        for (int i = 0; i < 3; ++i) {
            const double d1 = (rp[3][i] - rp[1][i]) / (2.0 * h);
            const double d2 = (rp[4][i] - rp[0][i]) / (4.0 * h);
            fd[i] = (4.0 * d1 - d2) / 3.0;
            for (int j = 0; j < 3; ++j) {
                double x = 0.0;
                for (int l = 0; l < 3; ++l) {
                    const double e1 = (Rp[3][i][l] - Rp[1][i][l]) / (2.0 * h);
                    const double e2 = (Rp[4][i][l] - Rp[0][i][l]) / (4.0 * h);
                    x += (4.0 * e1 - e2) / 3.0 * Rp[2][j][l];
                }
                W[i][j] = x;
            }
        }
        fd[3] = 0.5 * (W[2][1] - W[1][2]);
        fd[4] = 0.5 * (W[0][2] - W[2][0]);
        fd[5] = 0.5 * (W[1][0] - W[0][1]);
        double scale = 0.0;
        for (int i = 0; i < 6; ++i) {
            scale = fmax(scale, fabs(pred[i]));
        }
        for (int i = 0; i < 6; ++i) {
            CHECK_CLOSE(pred[i], fd[i], 1e-8, scale);
        }
    }
}

static void singular_values_of_a_known_matrix(void)
{
    /* A = G1 diag(5, 3, 2, 1, 0.5, 0) G2 with plane rotations G1 (rows) and G2 (columns) */
    const double sv[6] = {5.0, 3.0, 2.0, 1.0, 0.5, 0.0};
    double A[6][MSD_MAX_LINKS];
    memset(A, 0, sizeof(A));
    for (int i = 0; i < 6; ++i) {
        A[i][(i + 2) % 6] = sv[i];
    }
    tu_rng r = {5};
    for (int rot = 0; rot < 30; ++rot) {
        const int p = (int)(tu_next(&r) % 6), q = (p + 1 + (int)(tu_next(&r) % 5)) % 6;
        const double t = tu_uniform(&r, -3.0, 3.0), c = cos(t), s = sin(t);
        for (int j = 0; j < 6; ++j) { /* rows p, q */
            const double a = A[p][j], b = A[q][j];
            A[p][j] = c * a - s * b;
            A[q][j] = s * a + c * b;
        }
        for (int i = 0; i < 6; ++i) { /* columns p, q */
            const double a = A[i][p], b = A[i][q];
            A[i][p] = c * a - s * b;
            A[i][q] = s * a + c * b;
        }
    }
    double sigma[6];
    CHECK_STATUS(msd_singular_values(&A[0][0], 6, 6, MSD_MAX_LINKS, sigma), MSD_OK);
    for (int i = 0; i < 6; ++i) {
        CHECK_CLOSE(sigma[i], sv[i], 1e-13, 5.0);
    }
    /* 3 x 6 (wide) and 6 x 3 (tall) parts: Frobenius norm is preserved */
    double s3[6], f = 0.0, g = 0.0;
    CHECK_STATUS(msd_singular_values(&A[0][0], 3, 6, MSD_MAX_LINKS, s3), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 6; ++j) {
            f += A[i][j] * A[i][j];
        }
        g += s3[i] * s3[i];
        CHECK(i == 0 || s3[i] <= s3[i - 1]);
    }
    CHECK_CLOSE(f, g, 1e-13, 1.0);
    /* far from 1: scaled exactly (fuzz finding: the squares overflowed or underflowed, or no
     * rotation was made, with MSD_OK); [1 1; 0 1] has singular values phi and 1 / phi */
    const double golden = 0.5 * (1.0 + sqrt(5.0));
    const double scales[4] = {1e80, 1e-160, 1e200, 1e-200};
    for (int k = 0; k < 4; ++k) {
        const double B[4] = {scales[k], scales[k], 0.0, scales[k]};
        double sb[2];
        CHECK_STATUS(msd_singular_values(B, 2, 2, 2, sb), MSD_OK);
        CHECK_CLOSE(sb[0], golden * scales[k], 1e-14, 0.0);
        CHECK_CLOSE(sb[1], scales[k] / golden, 1e-14, 0.0);
    }
    const double big[4] = {DBL_MAX, DBL_MAX, DBL_MAX, DBL_MAX};
    double sbig[2] = {7.0, 7.0};
    CHECK_STATUS(msd_singular_values(big, 2, 2, 2, sbig), MSD_ERR_NONFINITE); /* 2 DBL_MAX */
    CHECK(sbig[0] == 7.0 && sbig[1] == 7.0);
}

static void generalized_jacobian_singular_values_are_consistent(void)
{
    tu_rng r = {77};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 6, TU_AXES_RANDOM, 0.3, &m, &s));
    msd_free_floating ff;
    CHECK_STATUS(msd_generalized_jacobian(&m, &s, 6, NULL, &ff), MSD_OK);
    double sigma[6], fro = 0.0, ss = 0.0;
    CHECK_STATUS(msd_singular_values(&ff.Jg[0][0], 6, 6, MSD_MAX_LINKS, sigma), MSD_OK);
    for (int i = 0; i < 6; ++i) {
        ss += sigma[i] * sigma[i];
        for (int j = 0; j < 6; ++j) {
            fro += ff.Jg[i][j] * ff.Jg[i][j];
        }
    }
    CHECK_CLOSE(fro, ss, 1e-12, 1.0);
    CHECK(sigma[5] > 0.0);
}

/* ---- priority 3: inverse dynamics ---- */

static void random_springs(tu_rng *r, msd_model *m)
{
    for (int k = 0; k < m->n; ++k) {
        m->link[k].spring_k = tu_uniform(r, 0.0, 50.0);
        m->link[k].spring_theta0 = tu_uniform(r, -1.0, 1.0);
        m->link[k].damper_c = tu_uniform(r, 0.0, 5.0);
    }
}

static void inverse_dynamics_round_trips_through_forward_dynamics(void)
{
    tu_rng r = {31337};
    for (int trial = 0; trial < 20; ++trial) {
        const int n = trial % 9;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 1.0, &m, &s));
        random_springs(&r, &m);
        const int dof = 6 + n;
        msd_rates A;
        tu_random_rates(&r, n, 2.0, &A);
        /* an end-effector wrench and a base force as the other loads */
        msd_loads ext;
        CHECK_STATUS(msd_loads_zero(&ext), MSD_OK);
        double pt[3], f[3];
        random_point(&r, pt);
        random_point(&r, f);
        CHECK_STATUS(msd_loads_add_force(&ext, &m, n, pt, f), MSD_OK);
        CHECK_STATUS(msd_loads_add_force(&ext, &m, 0, pt, f), MSD_OK);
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
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX],
            C[DOFMAX * DOFMAX], mdv[DOFMAX];
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        vec_of(&A, n, Vd);
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        mdot_v_fd(&m, &s, V, mdv);
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double lhs = 0.0, mdotv = 0.0;
            for (int j = 0; j < dof; ++j) {
                lhs += M[i * dof + j] * Vd[j];
                mdotv += Md[i * dof + j] * V[j];
            }
            /* dp/dt = M Vdot + Mdot V: the analytic Mdot (exact) and the FD oracle */
            CHECK_CLOSE(pdot[i], lhs + mdotv, 1e-10, scale);
            CHECK_CLOSE(mdotv, mdv[i], 1e-9, scale);
        }
    }
}

static void free_floating_inverse_dynamics_needs_no_base_wrench(void)
{
    tu_rng r = {4242};
    for (int trial = 0; trial < 12; ++trial) {
        const int n = 1 + trial % 8;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 1.0, &m, &s));
        random_springs(&r, &m);
        const int dof = 6 + n;
        double thdd[MSD_MAX_LINKS], ab[6], u[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            thdd[k] = tu_uniform(&r, -2.0, 2.0);
        }
        CHECK_STATUS(msd_inverse_dynamics_free_floating(&m, &s, thdd, NULL, ab, u), MSD_OK);
        msd_loads L;
        CHECK_STATUS(msd_loads_zero(&L), MSD_OK);
        memcpy(L.u, u, (size_t)n * sizeof(double));
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX],
            C[DOFMAX * DOFMAX];
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        memcpy(Vd, ab, sizeof(ab));
        memcpy(Vd + 6, thdd, (size_t)n * sizeof(double));
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double rhs = 0.0;
            for (int j = 0; j < dof; ++j) {
                rhs += M[i * dof + j] * Vd[j] + Md[i * dof + j] * V[j];
            }
            CHECK_CLOSE(pdot[i], rhs, 1e-10, scale);
        }
        /* same as the free-flying inverse dynamics at that acceleration: zero base wrench */
        msd_rates A;
        memset(&A, 0, sizeof(A));
        memcpy(A.v_base, ab, 3 * sizeof(double));
        memcpy(A.w_base, ab + 3, 3 * sizeof(double));
        memcpy(A.thetadot, thdd, (size_t)n * sizeof(double));
        double q[DOFMAX];
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, NULL, q), MSD_OK);
        const double qs = max_abs(q, dof);
        for (int i = 0; i < 6; ++i) {
            CHECK(fabs(q[i]) <= 1e-11 * qs);
        }
        for (int k = 0; k < n; ++k) {
            CHECK_CLOSE(q[6 + k], u[k], 1e-11, qs);
        }
    }
}

/* ---- priority 4: dM/dtheta and the Coriolis matrix ---- */

static void mass_matrix_derivative_matches_finite_differences(void)
{
    tu_rng r = {555};
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 1 + trial % 8;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 1.0, &m, &s));
        const int dof = 6 + n;
        double M[DOFMAX * DOFMAX], dM[DOFMAX * DOFMAX], fd[DOFMAX * DOFMAX];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        const double scale = max_abs(M, dof * dof);
        for (int k = 1; k <= n; ++k) {
            CHECK_STATUS(msd_mass_matrix_derivative(&m, &s, k, dM), MSD_OK);
            const double h = 1e-3;
            const double c[2] = {8.0 / 12.0, -1.0 / 12.0};
            memset(fd, 0, sizeof(fd));
            for (int l = 1; l <= 2; ++l) {
                for (int sg = -1; sg <= 1; sg += 2) {
                    msd_state p = s;
                    p.theta[k - 1] += (double)(sg * l) * h;
                    CHECK_STATUS(msd_mass_matrix(&m, &p, NULL, M), MSD_OK);
                    for (int i = 0; i < dof * dof; ++i) {
                        fd[i] += (double)sg * c[l - 1] * M[i] / h;
                    }
                }
            }
            for (int i = 0; i < dof * dof; ++i) {
                CHECK_CLOSE(dM[i], fd[i], 1e-9, scale);
            }
        }
    }
}

static void coriolis_matrix_is_passive_and_matches_forward_dynamics(void)
{
    tu_rng r = {8080};
    for (int trial = 0; trial < 16; ++trial) {
        const int n = trial % 10;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, AXES[trial % 4], 1.5, &m, &s));
        if (trial % 3 == 2) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        const int dof = 6 + n;
        double C[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX], V[DOFMAX];
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        const double cs = fmax(max_abs(C, dof * dof), max_abs(Md, dof * dof));
        /* Mdot - 2 C skew-symmetric */
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                const double a = Md[i * dof + j] - 2.0 * C[i * dof + j];
                const double b = Md[j * dof + i] - 2.0 * C[j * dof + i];
                CHECK(fabs(a + b) <= 1e-12 * cs);
            }
        }
        /* M Vdot + C V = Q: with no loads, C V = Mdot V - dp/dt (msd_derivatives) */
        msd_state sp = s;
        CHECK_STATUS(msd_state_convert(&m, &sp, MSD_FORM_PAPER), MSD_OK);
        msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &sp, NULL, &w, &d), MSD_OK);
        double f0[DOFMAX];
        memcpy(f0, d.P0, 3 * sizeof(double));
        memcpy(f0 + 3, d.H0, 3 * sizeof(double));
        memcpy(f0 + 6, d.Ha, (size_t)n * sizeof(double));
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &sp, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        double cv[DOFMAX], ref[DOFMAX];
        for (int i = 0; i < dof; ++i) {
            cv[i] = 0.0;
            ref[i] = -f0[i];
            for (int j = 0; j < dof; ++j) {
                cv[i] += C[i * dof + j] * V[j];
                ref[i] += Md[i * dof + j] * V[j];
            }
        }
        /* and C V equals the Newton-Euler bias (inverse dynamics at Vdot = 0) */
        msd_rates A;
        memset(&A, 0, sizeof(A));
        double b[DOFMAX];
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, NULL, b), MSD_OK);
        const double scale = fmax(max_abs(ref, dof), max_abs(f0, dof));
        for (int i = 0; i < dof; ++i) {
            CHECK_CLOSE(cv[i], ref[i], 1e-10, scale);
            CHECK_CLOSE(cv[i], b[i], 1e-10, scale);
        }
    }
}

/* Finite link offsets whose sum overflows (a base at z = -1e308, a link offset of -DBL_MAX on a
 * 1e-310 kg end link, as fuzz_mass_derivative found): the kinematics fail with
 * MSD_ERR_NONFINITE and leave their output untouched (they returned MSD_OK with -Inf). */
static void kinematics_whose_positions_overflow_fail(void)
{
    tu_rng r = {7};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, 2, TU_AXES_MIXED, &base, links);
    links[1].body.mass = 1e-310;
    memset(links[1].body.com, 0, sizeof(links[1].body.com));
    memset(links[1].body.inertia, 0, sizeof(links[1].body.inertia));
    for (int i = 0; i < 3; ++i) {
        links[1].body.inertia[i][i] = 1e-311;
    }
    links[1].b[2] = -DBL_MAX;
    static msd_model m;
    static msd_state s;
    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
    /* the kinematics need only the pose (the mass matrix of this model is singular) */
    memset(&s, 0, sizeof(s));
    s.q_base[0] = 1.0;
    s.r_inertial[2] = -1e308;
    static msd_kinematics k, pat;
    memset(&pat, 0x5a, sizeof(pat));
    k = pat;
    CHECK_STATUS(msd_kinematics_compute(&m, &s, &k), MSD_ERR_NONFINITE);
    CHECK(memcmp(&k, &pat, sizeof(k)) == 0);
}

int main(void)
{
    RUN(jacobians_match_finite_differences_of_the_pose);
    RUN(kinematics_whose_positions_overflow_fail);
    RUN(pose_is_the_same_in_both_state_forms);
    RUN(bad_arguments_are_rejected_and_outputs_untouched);
    RUN(generalized_jacobian_predicts_free_floating_motion);
    RUN(singular_values_of_a_known_matrix);
    RUN(generalized_jacobian_singular_values_are_consistent);
    RUN(inverse_dynamics_round_trips_through_forward_dynamics);
    RUN(free_floating_inverse_dynamics_needs_no_base_wrench);
    RUN(mass_matrix_derivative_matches_finite_differences);
    RUN(coriolis_matrix_is_passive_and_matches_forward_dynamics);
    return TU_RESULT();
}
