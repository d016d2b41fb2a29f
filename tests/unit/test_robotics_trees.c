/* test_robotics_trees.c - the robotics toolkit and the joint controller on trees with revolute
 * and prismatic joints (src/kinematics.c, src/inverse_dynamics.c, src/coriolis.c,
 * src/linearize.c, src/second_order.c, src/control.c, src/gravity.c): every expected value
 * comes from differences of the pose or of msd_mass_matrix, from msd's forward dynamics, or
 * from closed-form physics, never from the function under test. */
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"

#include "test_dynamics.h"

static const int AXES[4] = {TU_AXES_RANDOM, TU_AXES_COORDINATE, TU_AXES_MIXED, TU_AXES_ALIGNED};

/* ---- random trees ---- */

/* A random tree of n links: tu_random_model's bodies and joints, parent[k-1] drawn in 0..k-1
 * by one of three shapes (uniform, mostly a chain: deep, mostly on the base: wide), about a
 * third of the joints prismatic, and some inner bodies massless (gimbal frames). */
static void random_tree_model(tu_rng *r, int n, int axes, int shape, msd_body *base,
                              msd_link *links, int *parent)
{
    tu_random_model(r, n, axes, base, links);
    for (int k = 1; k <= n; ++k) {
        const uint64_t u = tu_next(r) % 10u;
        if (shape == 1) {
            parent[k - 1] = u < 7u ? k - 1 : (int)(tu_next(r) % (uint64_t)k);
        } else if (shape == 2) {
            parent[k - 1] = u < 6u ? 0 : (int)(tu_next(r) % (uint64_t)k);
        } else {
            parent[k - 1] = (int)(tu_next(r) % (uint64_t)k);
        }
        links[k - 1].type = tu_next(r) % 3u == 0u ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
    }
    for (int k = 1; k <= n; ++k) {
        int has_child = 0;
        for (int j = k + 1; j <= n; ++j) {
            has_child |= parent[j - 1] == k;
        }
        if (has_child && tu_next(r) % 5u == 0u) {
            msd_body *b = &links[k - 1].body;
            b->mass = 0.0;
            memset(b->com, 0, sizeof(b->com));
            memset(b->inertia, 0, sizeof(b->inertia));
        }
    }
}

/* A random tree built and a random state set on it (joint angles +-3 rad, displacements
 * +-0.5 m); redrawn when the build refuses it (a singular mass matrix). */
static void random_tree(tu_rng *r, int n, int axes, int shape, double rate_scale, msd_model *m,
                        msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    msd_status st = MSD_ERR_SINGULAR;
    for (int tries = 0; tries < 20 && st != MSD_OK; ++tries) {
        random_tree_model(r, n, axes, shape, &base, links, parent);
        st = msd_model_build_tree(m, &base, links, parent, n);
    }
    CHECK_STATUS(st, MSD_OK);
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -10.0, 10.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = links[k].type == MSD_JOINT_PRISMATIC ? tu_uniform(r, -0.5, 0.5)
                                                        : tu_uniform(r, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(r, n, rate_scale, &v);
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
}

static int count_prismatic(const msd_model *m)
{
    int c = 0;
    for (int k = 1; k <= m->n; ++k) {
        c += m->link[k - 1].type == MSD_JOINT_PRISMATIC;
    }
    return c;
}

/* 1 if body i is body j or one of its ancestors (the test's own walk over model->parent) */
static int is_on_path(const msd_model *m, int i, int j)
{
    while (j > i) {
        j = m->parent[j];
    }
    return j == i;
}

static void random_springs(tu_rng *r, msd_model *m)
{
    for (int k = 0; k < m->n; ++k) {
        m->link[k].spring_k = tu_uniform(r, 0.0, 50.0);
        m->link[k].spring_theta0 = tu_uniform(r, -0.5, 0.5);
        m->link[k].damper_c = tu_uniform(r, 0.0, 5.0);
    }
}

/* ---- Jacobians ---- */

static void tree_jacobians_match_finite_differences_of_the_pose(void)
{
    tu_rng r = {1401};
    double worst = 0.0;
    int prismatic = 0;
    for (int trial = 0; trial < 30; ++trial) {
        const int n = 1 + trial % MSD_MAX_LINKS;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.5, &m, &s);
        prismatic += count_prismatic(&m);
        const int body = (int)(tu_next(&r) % (uint64_t)(n + 1));
        double pt[3], Jb[6][6], J[6][MSD_MAX_LINKS];
        random_point(&r, pt);
        CHECK_STATUS(msd_point_jacobian(&m, &s, body, pt, Jb, J), MSD_OK);
        const double zero[MSD_MAX_LINKS] = {0};
        for (int j = 0; j < n; ++j) {
            double td[MSD_MAX_LINKS] = {0}, fd[6];
            td[j] = 1.0;
            pose_rate(&m, &s, body, pt, td, zero, zero, fd);
            for (int i = 0; i < 6; ++i) {
                CHECK_CLOSE(J[i][j], fd[i], 1e-8, 1.0);
                worst = fmax(worst, fabs(J[i][j] - fd[i]));
            }
            /* a joint off the body's path to the base moves nothing of it */
            if (!is_on_path(&m, j + 1, body)) {
                for (int i = 0; i < 6; ++i) {
                    CHECK(J[i][j] == 0.0 && fd[i] == 0.0);
                }
            }
        }
        for (int j = 0; j < 6; ++j) {
            double e[3] = {0.0, 0.0, 0.0}, fd[6];
            e[j % 3] = 1.0;
            pose_rate(&m, &s, body, pt, zero, j < 3 ? e : zero, j < 3 ? zero : e, fd);
            for (int i = 0; i < 6; ++i) {
                CHECK_CLOSE(Jb[i][j], fd[i], 1e-8, 1.0);
            }
        }
        /* along the motion, in either form: the velocity of the point */
        msd_state so = s;
        if (trial % 2 == 1) {
            CHECK_STATUS(msd_state_convert(&m, &so, MSD_FORM_ORBIT), MSD_OK);
        }
        msd_rates V;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &V), MSD_OK);
        double v[3], w[3], fd[6];
        CHECK_STATUS(msd_point_velocity(&m, &so, body, pt, v, w), MSD_OK);
        pose_rate(&m, &s, body, pt, V.thetadot, V.v_base, V.w_base, fd);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(v[i], fd[i], 1e-8, 1.0);
            CHECK_CLOSE(w[i], fd[3 + i], 1e-8, 1.0);
        }
    }
    CHECK(prismatic > 20);
    printf("  30 random trees n = 1..%d (%d prismatic joints): |J - differences| <= %.1e\n",
           MSD_MAX_LINKS, prismatic, worst);
}

/* A force F at a point of body k: the generalised force it makes is [J_b J]^T [F; 0]
 * (virtual work). msd_derivatives' momentum rates change by exactly that (PAPER form: P_0,
 * H_0 about O_0 in base components, Ha: a moment about the joint axis or a force along the
 * slide), and the inverse dynamics' q by minus that. */
static void tree_jacobian_transpose_gives_the_generalised_force_of_a_point_force(void)
{
    tu_rng r = {1402};
    double worst = 0.0;
    for (int trial = 0; trial < 24; ++trial) {
        const int n = 1 + trial % 12;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.8, &m, &s);
        const int dof = 6 + n;
        const int body = 1 + (int)(tu_next(&r) % (uint64_t)n);
        double pt[3], f_body[3], Jb[6][6], J[6][MSD_MAX_LINKS], R[3][3];
        random_point(&r, pt);
        random_point(&r, f_body);
        CHECK_STATUS(msd_point_jacobian(&m, &s, body, pt, Jb, J), MSD_OK);
        CHECK_STATUS(msd_point_pose(&m, &s, body, NULL, NULL, R), MSD_OK);
        double F[3];
        for (int i = 0; i < 3; ++i) {
            F[i] = R[i][0] * f_body[0] + R[i][1] * f_body[1] + R[i][2] * f_body[2];
        }
        double Q[DOFMAX];
        for (int c = 0; c < dof; ++c) {
            double x = 0.0;
            for (int i = 0; i < 3; ++i) {
                x += (c < 6 ? Jb[i][c] : J[i][c - 6]) * F[i];
            }
            Q[c] = x;
        }
        msd_loads ext;
        CHECK_STATUS(msd_loads_zero(&ext), MSD_OK);
        CHECK_STATUS(msd_loads_add_force(&ext, &m, body, pt, f_body), MSD_OK);
        static msd_work w;
        msd_state d0, d1;
        CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d0), MSD_OK);
        CHECK_STATUS(msd_derivatives(&m, &s, &ext, &w, &d1), MSD_OK);
        msd_rates A;
        tu_random_rates(&r, n, 1.0, &A);
        double q0[DOFMAX], q1[DOFMAX];
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, NULL, q0), MSD_OK);
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, &ext, q1), MSD_OK);
        const double scale = fmax(max_abs(Q, dof), 1.0);
        for (int c = 0; c < dof; ++c) {
            const double dp = c < 3 ? d1.P0[c] - d0.P0[c]
                              : c < 6 ? d1.H0[c - 3] - d0.H0[c - 3]
                                      : d1.Ha[c - 6] - d0.Ha[c - 6];
            CHECK_CLOSE(dp, Q[c], 1e-11, scale);
            CHECK_CLOSE(q0[c] - q1[c], Q[c], 1e-11, fmax(scale, max_abs(q0, dof)));
            worst = fmax(worst, fabs(dp - Q[c]) / scale);
        }
    }
    printf("  24 random trees: momentum rates of a point force vs J^T F: %.1e relative\n", worst);
}

/* ---- inverse dynamics ---- */

static void tree_inverse_dynamics_round_trips_through_forward_dynamics(void)
{
    tu_rng r = {1403};
    double worst = 0.0;
    for (int trial = 0; trial < 30; ++trial) {
        const int n = trial % (MSD_MAX_LINKS + 1);
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 1.0, &m, &s);
        random_springs(&r, &m);
        const int dof = 6 + n;
        msd_rates A;
        tu_random_rates(&r, n, 2.0, &A);
        msd_loads ext;
        CHECK_STATUS(msd_loads_zero(&ext), MSD_OK);
        double pt[3], f[3];
        random_point(&r, pt);
        random_point(&r, f);
        CHECK_STATUS(msd_loads_add_force(&ext, &m, n, pt, f), MSD_OK);
        CHECK_STATUS(msd_loads_add_force(&ext, &m, 0, pt, f), MSD_OK);
        for (int k = 0; k < n; ++k) {
            ext.u[k] = tu_uniform(&r, -5.0, 5.0);
        }
        double q[DOFMAX];
        CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, &ext, q), MSD_OK);
        /* apply q: forward dynamics must give back the accelerations A */
        msd_loads L = ext;
        for (int i = 0; i < 3; ++i) {
            L.force[0][i] += q[i];
            L.moment[0][i] += q[3 + i];
        }
        for (int k = 0; k < n; ++k) {
            L.u[k] += q[6 + k];
        }
        static msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], mdv[DOFMAX];
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        vec_of(&A, n, Vd);
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        mdot_v_fd(&m, &s, V, mdv);
        /* p = M V: dp/dt = M Vdot + Mdot V, Mdot V by differences of msd_mass_matrix */
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double lhs = mdv[i];
            for (int j = 0; j < dof; ++j) {
                lhs += M[i * dof + j] * Vd[j];
            }
            CHECK_CLOSE(pdot[i], lhs, 1e-9, scale);
            worst = fmax(worst, fabs(pdot[i] - lhs) / scale);
        }
    }
    printf("  30 random trees n = 0..%d: M Vdot + Mdot V vs msd_derivatives: %.1e relative\n",
           MSD_MAX_LINKS, worst);
}

static void tree_free_floating_inverse_dynamics_needs_no_base_wrench(void)
{
    tu_rng r = {1404};
    for (int trial = 0; trial < 16; ++trial) {
        const int n = 1 + trial % 10;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 1.0, &m, &s);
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
        static msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], mdv[DOFMAX];
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        memcpy(Vd, ab, sizeof(ab));
        memcpy(Vd + 6, thdd, (size_t)n * sizeof(double));
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        mdot_v_fd(&m, &s, V, mdv);
        const double scale = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double rhs = mdv[i];
            for (int j = 0; j < dof; ++j) {
                rhs += M[i * dof + j] * Vd[j];
            }
            CHECK_CLOSE(pdot[i], rhs, 1e-9, scale);
        }
    }
}

/* Reaction wheels on the base of a tree: the inverse dynamics holds their momentum rates and
 * the Coriolis matrix their gyroscopic term: p' = M Vdot + Mdot V + [0; sum h_i' a_i; 0]. */
static void tree_with_wheels_inverse_dynamics_and_coriolis_match_forward_dynamics(void)
{
    tu_rng r = {1411};
    double worst = 0.0;
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 1 + trial % 9, nw = 1 + trial % MSD_MAX_WHEELS;
        static msd_model m;
        msd_state s0, s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 1.0, &m, &s0);
        for (int i = 0; i < nw; ++i) {
            double a[3];
            random_point(&r, a);
            CHECK_STATUS(msd_model_add_wheel(&m, a, tu_uniform(&r, 0.05, 0.5),
                                             0.01 * (double)(trial % 2)),
                         MSD_OK);
        }
        msd_rates V0;
        tu_random_rates(&r, n, 1.0, &V0);
        for (int i = 0; i < nw; ++i) {
            V0.wheel_rate[i] = tu_uniform(&r, -50.0, 50.0);
        }
        CHECK_STATUS(msd_state_set(&m, s0.r_inertial, s0.q_base, s0.theta, &V0, 0.0, &s), MSD_OK);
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
        static msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &s, &L, &w, &d), MSD_OK);
        double pdot[DOFMAX], Vd[DOFMAX], V[DOFMAX], M[DOFMAX * DOFMAX], mdv[DOFMAX];
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        vec_of(&A, n, Vd);
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        mdot_v_fd(&m, &s, V, mdv);
        double hw[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < nw; ++i) {
            const double hdot = ext.u_wheel[i] - m.wheel_friction[i] * Vr.wheel_rate[i];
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
            CHECK_CLOSE(pdot[i], lhs, 1e-9, scale);
            worst = fmax(worst, fabs(pdot[i] - lhs) / scale);
        }
        /* no loads: M Vdot + C V + [0; sum h_i' a_i; 0] = 0 and p' = M Vdot + Mdot V +
         * [0; sum h_i' a_i; 0] (H_0 holds the wheels' momenta), so p' - Mdot V + C V = 0 */
        double C[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX];
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        CHECK_STATUS(msd_derivatives(&m, &s, NULL, &w, &d), MSD_OK);
        memcpy(pdot, d.P0, 3 * sizeof(double));
        memcpy(pdot + 3, d.H0, 3 * sizeof(double));
        memcpy(pdot + 6, d.Ha, (size_t)n * sizeof(double));
        const double s2 = max_abs(pdot, dof);
        for (int i = 0; i < dof; ++i) {
            double cv = 0.0;
            for (int j = 0; j < dof; ++j) {
                cv += C[i * dof + j] * V[j];
            }
            const double e = pdot[i] - mdv[i] + cv;
            CHECK(fabs(e) <= 1e-9 * s2);
            worst = fmax(worst, fabs(e) / s2);
        }
    }
    printf("  10 random trees with 1-%d wheels: inverse dynamics, C V vs forward: %.1e\n",
           MSD_MAX_WHEELS, worst);
}

/* A slider on a spinning base, in closed form: base (mass M0, com at O_0) turning at w about
 * z, a point mass m sliding along the base's x axis at r, rate rd and slide acceleration
 * rdd, nothing else moving (v_0 = 0, base accelerations 0). The base must be held by
 * F_0 = m a_slider (a_slider = (rdd - w^2 r, 2 w rd, 0)) and G_0 = r x F_slider about O_0,
 * and the slide needs the force m (rdd - w^2 r) (Newton in the turning frame). */
static void slider_on_a_spinning_base_matches_newton(void)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 100.0;
    for (int i = 0; i < 3; ++i) {
        base.inertia[i][i] = 20.0 + 5.0 * (double)i;
    }
    msd_link l;
    memset(&l, 0, sizeof(l));
    l.body.mass = 3.0;
    for (int i = 0; i < 3; ++i) { /* principal axes along the base's: w x I w = 0 */
        l.body.inertia[i][i] = 0.1 + 0.1 * (double)i;
    }
    l.q[0] = 1.0;
    l.axis[0] = 1.0;
    l.type = MSD_JOINT_PRISMATIC;
    static msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &l, 1), MSD_OK);
    const double r0 = 0.7, rd = 0.4, wz = 0.9, rdd = -0.3;
    const double q[4] = {1.0, 0.0, 0.0, 0.0}, pos[3] = {0.0, 0.0, 0.0}, theta[1] = {r0};
    msd_rates V;
    memset(&V, 0, sizeof(V));
    V.w_base[2] = wz;
    V.thetadot[0] = rd;
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, pos, q, theta, &V, 0.0, &s), MSD_OK);
    msd_rates A;
    memset(&A, 0, sizeof(A));
    A.thetadot[0] = rdd;
    double out[7];
    CHECK_STATUS(msd_inverse_dynamics(&m, &s, &A, NULL, out), MSD_OK);
    const double mm = 3.0, ax = rdd - wz * wz * r0, ay = 2.0 * wz * rd;
    const double expect[7] = {mm * ax, mm * ay, 0.0, 0.0, 0.0, r0 * mm * ay, mm * ax};
    for (int i = 0; i < 7; ++i) {
        CHECK_CLOSE(out[i], expect[i], 1e-14, 1.0);
    }
    /* the Jacobian of the slider: linear part the axis, angular part 0 */
    double J[6][MSD_MAX_LINKS];
    CHECK_STATUS(msd_point_jacobian(&m, &s, 1, NULL, NULL, J), MSD_OK);
    const double col[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < 6; ++i) {
        CHECK(J[i][0] == col[i]);
    }
}

/* ---- dM/dtheta and the Coriolis matrix ---- */

static void tree_mass_matrix_derivative_matches_finite_differences(void)
{
    tu_rng r = {1405};
    double worst = 0.0;
    for (int trial = 0; trial < 16; ++trial) {
        const int n = 1 + trial % 10;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 1.0, &m, &s);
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
                worst = fmax(worst, fabs(dM[i] - fd[i]) / scale);
            }
        }
    }
    printf("  16 random trees: dM/dtheta vs differences of msd_mass_matrix: %.1e relative\n",
           worst);
}

static void tree_coriolis_matrix_is_passive_and_matches_forward_dynamics(void)
{
    tu_rng r = {1406};
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const int n = trial % 12;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 1.5, &m, &s);
        if (trial % 3 == 2) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        const int dof = 6 + n;
        double C[DOFMAX * DOFMAX], Md[DOFMAX * DOFMAX], V[DOFMAX];
        CHECK_STATUS(msd_coriolis_matrix(&m, &s, C, Md), MSD_OK);
        const double cs = fmax(max_abs(C, dof * dof), max_abs(Md, dof * dof));
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                const double a = Md[i * dof + j] - 2.0 * C[i * dof + j];
                const double b = Md[j * dof + i] - 2.0 * C[j * dof + i];
                CHECK(fabs(a + b) <= 1e-12 * cs);
            }
        }
        /* with no loads M Vdot + C V = 0 and dp/dt = M Vdot + Mdot V: C V = Mdot V - dp/dt,
         * Mdot V by differences of msd_mass_matrix */
        msd_state sp = s;
        CHECK_STATUS(msd_state_convert(&m, &sp, MSD_FORM_PAPER), MSD_OK);
        static msd_work w;
        msd_state d;
        CHECK_STATUS(msd_derivatives(&m, &sp, NULL, &w, &d), MSD_OK);
        double f0[DOFMAX], mdv[DOFMAX];
        memcpy(f0, d.P0, 3 * sizeof(double));
        memcpy(f0 + 3, d.H0, 3 * sizeof(double));
        memcpy(f0 + 6, d.Ha, (size_t)n * sizeof(double));
        msd_rates Vr;
        CHECK_STATUS(msd_rates_get(&m, &sp, NULL, &Vr), MSD_OK);
        vec_of(&Vr, n, V);
        mdot_v_fd(&m, &sp, V, mdv);
        double cv[DOFMAX], ref[DOFMAX];
        for (int i = 0; i < dof; ++i) {
            cv[i] = 0.0;
            ref[i] = mdv[i] - f0[i];
            for (int j = 0; j < dof; ++j) {
                cv[i] += C[i * dof + j] * V[j];
            }
        }
        const double scale = fmax(max_abs(ref, dof), max_abs(f0, dof));
        for (int i = 0; i < dof; ++i) {
            CHECK_CLOSE(cv[i], ref[i], 1e-9, scale);
            worst = fmax(worst, fabs(cv[i] - ref[i]) / scale);
        }
    }
    printf("  20 random trees: C V vs Mdot V - dp/dt: %.1e relative\n", worst);
}

/* ---- the generalised Jacobian ---- */

static void tree_generalized_jacobian_predicts_free_floating_motion(void)
{
    tu_rng r = {1407};
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 2 + trial % 9;
        static msd_model m;
        msd_state s[5];
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.3, &m, &s[0]);
        msd_loads L;
        CHECK_STATUS(msd_loads_zero(&L), MSD_OK);
        L.callback = smooth_torques;
        const double h = 1e-3;
        static msd_work w;
        for (int i = 1; i < 5; ++i) {
            s[i] = s[i - 1];
            CHECK_STATUS(msd_step(&m, &s[i], &L, h, NULL, &w, NULL), MSD_OK);
        }
        const int body = 1 + (int)(tu_next(&r) % (uint64_t)n);
        double pt[3], rp[5][3], Rp[5][3][3];
        random_point(&r, pt);
        for (int i = 0; i < 5; ++i) {
            CHECK_STATUS(msd_point_pose(&m, &s[i], body, pt, rp[i], Rp[i]), MSD_OK);
        }
        msd_free_floating ff;
        CHECK_STATUS(msd_generalized_jacobian(&m, &s[2], body, pt, &ff), MSD_OK);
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
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(base[i], V.v_base[i], 1e-12, 1.0);
            CHECK_CLOSE(base[3 + i], V.w_base[i], 1e-12, 1.0);
        }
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

/* ---- linearisation ---- */

/* x = [P0; H0; Ha; r; q; theta]: at fixed positions the joint rates are linear in the
 * momenta, thetadot = (M^-1 p)_joints, so the theta rows of A in the momentum columns are
 * rows 6.. of M^-1; an input torque or force goes straight into its Ha (B = 1) and the base
 * wrench into P0, H0 (PAPER form). */
static void tree_linearisation_has_the_inverse_mass_matrix_and_unit_inputs(void)
{
    tu_rng r = {1408};
    double worst = 0.0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 1 + trial % 6;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.5, &m, &s);
        random_springs(&r, &m);
        const int dof = 6 + n;
        int nx = 0, nu = 0;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK(nx == 13 + 2 * n && nu == 6 + n);
        static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
        CHECK_STATUS(msd_linearize(&m, &s, NULL, A, B, NULL), MSD_OK);
        /* M^-1 by Gauss-Jordan (test side) */
        double M[DOFMAX * DOFMAX], Mi[DOFMAX][DOFMAX], G[DOFMAX][2 * DOFMAX];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                G[i][j] = M[i * dof + j];
                G[i][dof + j] = i == j ? 1.0 : 0.0;
            }
        }
        for (int c = 0; c < dof; ++c) {
            int p = c;
            for (int i = c + 1; i < dof; ++i) {
                if (fabs(G[i][c]) > fabs(G[p][c])) {
                    p = i;
                }
            }
            for (int j = 0; j < 2 * dof; ++j) {
                const double t = G[c][j];
                G[c][j] = G[p][j];
                G[p][j] = t;
            }
            const double piv = G[c][c];
            for (int j = 0; j < 2 * dof; ++j) {
                G[c][j] /= piv;
            }
            for (int i = 0; i < dof; ++i) {
                if (i != c) {
                    const double f = G[i][c];
                    for (int j = 0; j < 2 * dof; ++j) {
                        G[i][j] -= f * G[c][j];
                    }
                }
            }
        }
        double mis = 0.0;
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                Mi[i][j] = G[i][dof + j];
                mis = fmax(mis, fabs(Mi[i][j]));
            }
        }
        const int theta_row = 6 + n + 3 + 4;
        for (int k = 0; k < n; ++k) {
            for (int j = 0; j < dof; ++j) {
                const double a = A[(theta_row + k) * nx + j];
                CHECK_CLOSE(a, Mi[6 + k][j], 1e-8, mis);
                worst = fmax(worst, fabs(a - Mi[6 + k][j]) / mis);
            }
        }
        for (int k = 0; k < n; ++k) {
            for (int j = 0; j < n; ++j) {
                CHECK_CLOSE(B[(6 + k) * nu + j], k == j ? 1.0 : 0.0, 1e-9, 1.0);
            }
        }
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                CHECK_CLOSE(B[i * nu + n + j], i == j ? 1.0 : 0.0, 1e-9, 1.0);
            }
        }
    }
    printf("  8 random trees: A's dtheta/dp block vs M^-1: %.1e relative\n", worst);
}

/* ---- the second-order form ---- */

/* At rest on a tree whose springs hold it (theta = theta0, no spin, no loads): M is the
 * reduced mass matrix (the Schur complement of the translation block of msd_mass_matrix), the
 * stiffness and damping are the joints' springs and dampers (N/m and N s/m on slides), there
 * is no gyroscopic or circulatory part, no residual, and a joint input enters its own row. */
static void tree_second_order_form_at_rest_is_the_springs_and_dampers(void)
{
    tu_rng r = {1409};
    double worst = 0.0;
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 2 + trial % 4;
        static msd_model m;
        msd_state s0;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.5, &m, &s0);
        random_springs(&r, &m);
        for (int k = 0; k < n; ++k) {
            m.link[k].spring_k = tu_uniform(&r, 5.0, 50.0);
            m.link[k].spring_theta0 = s0.theta[k];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, s0.r_inertial, s0.q_base, s0.theta, NULL, 0.0, &s),
                     MSD_OK);
        static msd_second_order so;
        CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
        CHECK(so.f == 3 + n);
        const int dof = 6 + n;
        double M[DOFMAX * DOFMAX];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        const double mass = M[0];
        for (int i = 0; i < so.f; ++i) {
            for (int j = 0; j < so.f; ++j) {
                double x = M[(3 + i) * dof + 3 + j];
                for (int a = 0; a < 3; ++a) {
                    x -= M[(3 + i) * dof + a] * M[a * dof + 3 + j] / mass;
                }
                CHECK_CLOSE(so.M[i][j], x, 1e-12, fabs(M[(3 + i) * dof + 3 + i]));
            }
        }
        double ks = 0.0;
        for (int k = 0; k < n; ++k) {
            ks = fmax(ks, m.link[k].spring_k);
        }
        for (int i = 0; i < so.f; ++i) {
            for (int j = 0; j < so.f; ++j) {
                const int joint = i >= 3 && i == j;
                const double k = joint ? m.link[i - 3].spring_k : 0.0;
                const double c = joint ? m.link[i - 3].damper_c : 0.0;
                CHECK_CLOSE(so.K[i][j], k, 1e-7, ks);
                CHECK_CLOSE(so.D[i][j], c, 1e-7, ks);
                CHECK(fabs(so.G[i][j]) <= 1e-7 * ks && fabs(so.N[i][j]) <= 1e-7 * ks);
                worst = fmax(worst, fabs(so.K[i][j] - k) / ks);
            }
            CHECK(fabs(so.h0[i]) <= 1e-9 * ks);
            for (int j = 0; j < n; ++j) {
                CHECK_CLOSE(so.H[i][j], i == 3 + j ? 1.0 : 0.0, 1e-8, 1.0);
            }
        }
    }
    printf("  6 random trees at rest: K vs the springs %.1e relative\n", worst);
}

/* x = A^-1 b by Gauss-Jordan with partial pivoting (test side; dof <= MSD_MAX_DOF) */
static void solve_dense(const double *A, int dof, const double *b, double *x)
{
    double G[DOFMAX][DOFMAX + 1];
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < dof; ++j) {
            G[i][j] = A[i * dof + j];
        }
        G[i][dof] = b[i];
    }
    for (int c = 0; c < dof; ++c) {
        int p = c;
        for (int i = c + 1; i < dof; ++i) {
            if (fabs(G[i][c]) > fabs(G[p][c])) {
                p = i;
            }
        }
        for (int j = 0; j <= dof; ++j) {
            const double t = G[c][j];
            G[c][j] = G[p][j];
            G[p][j] = t;
        }
        for (int i = 0; i < dof; ++i) {
            if (i != c) {
                const double f = G[i][c] / G[c][c];
                for (int j = c; j <= dof; ++j) {
                    G[i][j] -= f * G[c][j];
                }
            }
        }
    }
    for (int i = 0; i < dof; ++i) {
        x[i] = G[i][dof] / G[i][i];
    }
}

/* The reference of msd_second_order.h Eq. (4) rebuilt from the public API: y = [phi; dtheta],
 * y' the rates; the base turns to q0 exp(phi^), w_0 = Omega + Omega x phi + phi', v_0 keeps the
 * total linear momentum (inertial) P_I, and y'' = [dw_0/dt - Omega x phi'; thetaddot] with
 * Vdot = M^-1 (p' - Mdot V), Mdot V by differences of msd_mass_matrix (not
 * msd_mass_matrix_derivative). */
typedef struct so_check_ref {
    const msd_model *m;
    double r0[3], q0[4], theta0[MSD_MAX_LINKS], omega[3], P_inertial[3];
} so_check_ref;

static void so_check_accel(const so_check_ref *ref, const double *y, const double *yd,
                           double *ydd)
{
    const msd_model *m = ref->m;
    const int n = m->n, dof = 6 + n;
    double q[4], theta[MSD_MAX_LINKS];
    memcpy(q, ref->q0, sizeof(q));
    quat_turn(q, y, 1.0);
    for (int k = 0; k < n; ++k) {
        theta[k] = ref->theta0[k] + y[3 + k];
    }
    msd_state s;
    CHECK_STATUS(msd_state_set(m, ref->r0, q, theta, NULL, 0.0, &s), MSD_OK);
    double M[DOFMAX * DOFMAX], V[DOFMAX], R[3][3], P0[3];
    CHECK_STATUS(msd_mass_matrix(m, &s, NULL, M), MSD_OK);
    const double *w = ref->omega;
    V[3] = w[0] + (w[1] * y[2] - w[2] * y[1]) + yd[0];
    V[4] = w[1] + (w[2] * y[0] - w[0] * y[2]) + yd[1];
    V[5] = w[2] + (w[0] * y[1] - w[1] * y[0]) + yd[2];
    for (int k = 0; k < n; ++k) {
        V[6 + k] = yd[3 + k];
    }
    tu_quat_matrix(q, R);
    for (int i = 0; i < 3; ++i) {
        P0[i] = R[0][i] * ref->P_inertial[0] + R[1][i] * ref->P_inertial[1] +
                R[2][i] * ref->P_inertial[2];
    }
    for (int i = 0; i < 3; ++i) {
        double x = P0[i];
        for (int j = 3; j < dof; ++j) {
            x -= M[i * dof + j] * V[j];
        }
        V[i] = x / M[0];
    }
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    memcpy(rates.v_base, V, 3 * sizeof(double));
    memcpy(rates.w_base, V + 3, 3 * sizeof(double));
    memcpy(rates.thetadot, V + 6, (size_t)n * sizeof(double));
    CHECK_STATUS(msd_state_set(m, ref->r0, q, theta, &rates, 0.0, &s), MSD_OK);
    static msd_work work;
    msd_state d;
    CHECK_STATUS(msd_derivatives(m, &s, NULL, &work, &d), MSD_OK);
    double b[DOFMAX], mdv[DOFMAX], Vd[DOFMAX];
    mdot_v_fd(m, &s, V, mdv);
    for (int i = 0; i < 3; ++i) {
        b[i] = d.P0[i] - mdv[i];
        b[3 + i] = d.H0[i] - mdv[3 + i];
    }
    for (int k = 0; k < n; ++k) {
        b[6 + k] = d.Ha[k] - mdv[6 + k];
    }
    solve_dense(M, dof, b, Vd);
    ydd[0] = Vd[3] - (w[1] * yd[2] - w[2] * yd[1]);
    ydd[1] = Vd[4] - (w[2] * yd[0] - w[0] * yd[2]);
    ydd[2] = Vd[5] - (w[0] * yd[1] - w[1] * yd[0]);
    for (int k = 0; k < n; ++k) {
        ydd[3 + k] = Vd[6 + k];
    }
}

/* On a spinning random tree with springs and dampers the form's D + G and K + N are -M F_y'
 * and -M F_y of the rebuilt reference, differenced here (Richardson, steps 1e-3). */
static void tree_second_order_form_of_a_spinning_tree_matches_its_rebuilt_reference(void)
{
    tu_rng r = {1412};
    double worst = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        const int n = 2 + trial;
        static msd_model m;
        msd_state s0;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.5, &m, &s0);
        random_springs(&r, &m);
        msd_rates V0;
        tu_random_rates(&r, n, 0.6, &V0);
        memset(V0.thetadot, 0, sizeof(V0.thetadot));
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, s0.r_inertial, s0.q_base, s0.theta, &V0, 0.0, &s),
                     MSD_OK);
        static msd_second_order so;
        CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
        so_check_ref ref;
        ref.m = &m;
        memcpy(ref.r0, s.r_inertial, sizeof(ref.r0));
        memcpy(ref.q0, s.q_base, sizeof(ref.q0));
        memcpy(ref.theta0, s.theta, sizeof(ref.theta0));
        memcpy(ref.omega, V0.w_base, sizeof(ref.omega));
        double R[3][3];
        tu_quat_matrix(s.q_base, R);
        for (int i = 0; i < 3; ++i) {
            ref.P_inertial[i] = R[i][0] * s.P0[0] + R[i][1] * s.P0[1] + R[i][2] * s.P0[2];
        }
        const int f = 3 + n;
        double C[MSD_SO_MAX][MSD_SO_MAX], K[MSD_SO_MAX][MSD_SO_MAX];
        for (int j = 0; j < 2 * f; ++j) {
            double col[MSD_SO_MAX] = {0.0};
            const double h = 1e-3;
            const double step[2] = {h, 0.5 * h}, wt[2] = {-1.0 / 3.0, 4.0 / 3.0};
            for (int l = 0; l < 2; ++l) {
                double yp[2 * MSD_SO_MAX] = {0.0}, ym[2 * MSD_SO_MAX] = {0.0};
                yp[j] = step[l];
                ym[j] = -step[l];
                double Fp[MSD_SO_MAX], Fm[MSD_SO_MAX];
                so_check_accel(&ref, yp, yp + f, Fp);
                so_check_accel(&ref, ym, ym + f, Fm);
                for (int i = 0; i < f; ++i) {
                    col[i] += wt[l] * (Fp[i] - Fm[i]) / (2.0 * step[l]);
                }
            }
            for (int i = 0; i < f; ++i) {
                double x = 0.0;
                for (int a = 0; a < f; ++a) {
                    x -= so.M[i][a] * col[a];
                }
                if (j < f) {
                    K[i][j] = x;
                } else {
                    C[i][j - f] = x;
                }
            }
        }
        double cs = 0.0, ks = 0.0;
        for (int i = 0; i < f; ++i) {
            for (int j = 0; j < f; ++j) {
                cs = fmax(cs, fabs(C[i][j]));
                ks = fmax(ks, fabs(K[i][j]));
            }
        }
        for (int i = 0; i < f; ++i) {
            for (int j = 0; j < f; ++j) {
                CHECK_CLOSE(so.D[i][j] + so.G[i][j], C[i][j], 1e-7, cs);
                CHECK_CLOSE(so.K[i][j] + so.N[i][j], K[i][j], 1e-7, ks);
                worst = fmax(worst, fabs(so.D[i][j] + so.G[i][j] - C[i][j]) / cs);
                worst = fmax(worst, fabs(so.K[i][j] + so.N[i][j] - K[i][j]) / ks);
            }
        }
    }
    printf("  4 spinning random trees: D + G, K + N vs the rebuilt reference: %.1e\n", worst);
}

/* A spinning base (inertia Iz about its centre of mass O_0) with a mass m (its own inertia
 * about z added to Iz below) on a slide along its x axis at r0 (spring k, neutral point where
 * k (r0 - r_s) = mu r0 W^2): with the translation separated (reduced mass
 * mu = m M0 / (M0 + m)) the planar motion has T = 1/2 mu r'^2 + 1/2 (Iz + mu r^2) (W + phi')^2,
 * so in y = (phi_z, r)
 *     M = diag(Iz + mu r0^2, mu), G(phi_z, r) = 2 mu r0 W = -G(r, phi_z), K(r, r) = k - mu W^2,
 * and with phi_z eliminated (angular momentum kept) the slide oscillates at
 *     w^2 = (k - mu W^2 + 4 mu^2 r0^2 W^2 / (Iz + mu r0^2)) / mu. */
static void slider_on_a_spinning_base_has_the_closed_form_second_order_form(void)
{
    const double M0 = 80.0, mm = 5.0, Iz = 30.0, r0 = 1.2, W = 0.6, ks = 40.0;
    const double mu = mm * M0 / (M0 + mm);
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = M0;
    base.inertia[0][0] = 20.0;
    base.inertia[1][1] = 25.0;
    base.inertia[2][2] = Iz;
    msd_link l;
    memset(&l, 0, sizeof(l));
    l.body.mass = mm;
    for (int i = 0; i < 3; ++i) {
        l.body.inertia[i][i] = 0.3 + 0.1 * (double)i;
    }
    l.q[0] = 1.0;
    l.axis[0] = 1.0;
    l.type = MSD_JOINT_PRISMATIC;
    l.spring_k = ks;
    l.spring_theta0 = r0 - mu * r0 * W * W / ks;
    static msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &l, 1), MSD_OK);
    const double q[4] = {1.0, 0.0, 0.0, 0.0}, pos[3] = {7.0, -3.0, 1.0}, theta[1] = {r0};
    msd_rates V;
    memset(&V, 0, sizeof(V));
    V.w_base[2] = W;
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, pos, q, theta, &V, 0.0, &s), MSD_OK);
    static msd_second_order so;
    CHECK_STATUS(msd_second_order_form(&m, &s, NULL, &so), MSD_OK);
    const double Jz = Iz + 0.5 + mu * r0 * r0; /* base, slider (0.5 about z), orbit */
    CHECK_CLOSE(so.M[2][2], Jz, 1e-13, Jz);
    CHECK_CLOSE(so.M[3][3], mu, 1e-13, mu);
    CHECK(fabs(so.M[2][3]) <= 1e-13 * Jz);
    CHECK_CLOSE(so.G[2][3], 2.0 * mu * r0 * W, 1e-8, Jz);
    CHECK_CLOSE(so.G[3][2], -2.0 * mu * r0 * W, 1e-8, Jz);
    CHECK_CLOSE(so.K[3][3], ks - mu * W * W, 1e-8, ks);
    CHECK(fabs(so.h0[3]) <= 1e-9 * ks);
    double re[2 * MSD_SO_MAX], im[2 * MSD_SO_MAX];
    CHECK_STATUS(msd_second_order_eigenvalues(&so, re, im), MSD_OK);
    const double w2 = (ks - mu * W * W + 4.0 * mu * mu * r0 * r0 * W * W / Jz) / mu;
    double best = INFINITY;
    for (int i = 0; i < 2 * so.f; ++i) {
        best = fmin(best, fabs(fabs(im[i]) - sqrt(w2)) + fabs(re[i]));
    }
    CHECK(best <= 1e-7 * sqrt(w2));
    printf("  slider on a spinner: G %.1e, K %.1e, slide frequency %.1e relative\n",
           fabs(so.G[2][3] - 2.0 * mu * r0 * W) / (2.0 * mu * r0 * W),
           fabs(so.K[3][3] - (ks - mu * W * W)) / ks, best / sqrt(w2));
}

/* ---- the joint controller ---- */

/* A slide is force-controlled with its effective mass: J^a of a prismatic joint is the mass of
 * its subtree (kg), the law's u a force (N). On a base far heavier than the slider the error
 * follows the designed e'' + 2 zeta wn e' + wn^2 e = 0 exactly; on a tree with a revolute
 * branch and a light base every joint still reaches its set point. */
static void controller_drives_a_prismatic_joint_to_its_set_point(void)
{
    for (int heavy = 1; heavy >= 0; --heavy) {
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = heavy ? 1e9 : 300.0;
        for (int i = 0; i < 3; ++i) {
            base.inertia[i][i] = heavy ? 1e10 : 80.0 + 10.0 * (double)i;
        }
        msd_link l[3];
        memset(l, 0, sizeof(l));
        for (int k = 0; k < 3; ++k) {
            l[k].q[0] = 1.0;
            l[k].body.mass = 10.0 + 5.0 * (double)k;
            for (int i = 0; i < 3; ++i) {
                l[k].body.inertia[i][i] = 1.0 + 0.2 * (double)i;
            }
        }
        l[0].type = MSD_JOINT_PRISMATIC; /* a slide along x; its child turns about z */
        l[0].axis[0] = 1.0;
        l[1].axis[2] = 1.0;
        l[1].b[0] = 0.5;
        l[1].body.com[0] = 0.4;
        l[2].axis[1] = 1.0; /* a branch on the base */
        l[2].b[1] = 1.0;
        l[2].body.com[1] = 0.5;
        const int parent[3] = {0, 1, 0};
        const int n = heavy ? 1 : 3;
        static msd_model m;
        CHECK_STATUS(msd_model_build_tree(&m, &base, l, parent, n), MSD_OK);
        msd_state s;
        const double pos[3] = {0.0, 0.0, 0.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
        const double theta0[3] = {0.0, 0.0, 0.0};
        CHECK_STATUS(msd_state_set(&m, pos, q, theta0, NULL, 0.0, &s), MSD_OK);
        static msd_control ctrl;
        const double wn = 0.8, zeta = 0.7;
        CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, wn, zeta), MSD_OK);
        const double target[3] = {0.4, 0.3, -0.2};
        CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_STEP), MSD_OK);
        msd_loads L;
        CHECK_STATUS(msd_loads_zero(&L), MSD_OK);
        L.callback = msd_control_load_callback;
        L.user = &ctrl;
        static msd_work w;
        const double h = 0.01;
        double worst = 0.0;
        for (int i = 1; i <= 2000; ++i) {
            CHECK_STATUS(msd_step(&m, &s, &L, h, NULL, &w, NULL), MSD_OK);
            if (i == 1) { /* the subtree mass scales the slide's law */
                const double sub = n == 1 ? l[0].body.mass : l[0].body.mass + l[1].body.mass;
                CHECK_CLOSE(ctrl.Ja_last[0], sub, 1e-14, sub);
            }
            if (heavy) {
                /* e(t) = -e0 from rest: under-damped second-order response */
                const double t = h * (double)i, wd = wn * sqrt(1.0 - zeta * zeta);
                const double e = -target[0] * exp(-zeta * wn * t) *
                                 (cos(wd * t) + zeta * wn / wd * sin(wd * t));
                worst = fmax(worst, fabs((s.theta[0] - target[0]) - e));
            }
        }
        if (heavy) {
            CHECK(worst <= 1e-7);
            printf("  slide on a 1e9 kg base vs e'' + 2 zeta wn e' + wn^2 e = 0: %.1e m\n",
                   worst);
        }
        for (int k = 0; k < n; ++k) {
            CHECK(fabs(s.theta[k] - target[k]) <= 1e-4);
        }
    }
}

/* ---- gravity on a tree ---- */

/* The gravity-gradient torque about the system's centre of mass from the bodies' positions
 * (msd_point_pose of each centre of mass and msd_gravity_acceleration there): the tidal
 * forces' moments sum rho_k x m_k (g(r_k) - g(R)) plus each body's own couple
 * 3 mu / r^5 r x (R I R^T) r (MacCullagh). */
static void tree_gravity_torque_matches_the_bodies_positions(void)
{
    tu_rng r = {1410};
    double worst = 0.0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 2 + trial % 8;
        static msd_model m;
        msd_state s;
        random_tree(&r, n, AXES[trial % 4], trial % 3, 0.5, &m, &s);
        s.r_inertial[0] += 7.0e6;
        msd_gravity g;
        CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
        double T[3], rcm[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, rcm), MSD_OK);
        double c[MSD_MAX_LINKS + 1][3], R[MSD_MAX_LINKS + 1][3][3], first[3] = {0.0, 0.0, 0.0};
        double mass = 0.0;
        for (int k = 0; k <= n; ++k) {
            const msd_body *b = k == 0 ? &m.base : &m.link[k - 1].body;
            CHECK_STATUS(msd_point_pose(&m, &s, k, b->com, c[k], R[k]), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                first[i] += b->mass * (c[k][i] - c[0][i]);
            }
            mass += b->mass;
        }
        double Rc[3], gR[3], Ti[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < 3; ++i) {
            Rc[i] = c[0][i] + first[i] / mass;
        }
        CHECK_STATUS(msd_gravity_acceleration(&g, Rc, gR), MSD_OK);
        for (int k = 0; k <= n; ++k) {
            const msd_body *b = k == 0 ? &m.base : &m.link[k - 1].body;
            double gk[3], rho[3], f[3], t[3];
            CHECK_STATUS(msd_gravity_acceleration(&g, c[k], gk), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                rho[i] = (c[k][i] - c[0][i]) - first[i] / mass;
                f[i] = b->mass * (gk[i] - gR[i]);
            }
            t[0] = rho[1] * f[2] - rho[2] * f[1];
            t[1] = rho[2] * f[0] - rho[0] * f[2];
            t[2] = rho[0] * f[1] - rho[1] * f[0];
            /* R I R^T c, the couple 3 mu / |c|^5 c x (R I R^T) c */
            double RI[3][3], Ic[3];
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    double x = 0.0;
                    for (int a = 0; a < 3; ++a) {
                        for (int bb = 0; bb < 3; ++bb) {
                            x += R[k][i][a] * b->inertia[a][bb] * R[k][j][bb];
                        }
                    }
                    RI[i][j] = x;
                }
            }
            for (int i = 0; i < 3; ++i) {
                Ic[i] = RI[i][0] * c[k][0] + RI[i][1] * c[k][1] + RI[i][2] * c[k][2];
            }
            const double rn = sqrt(c[k][0] * c[k][0] + c[k][1] * c[k][1] + c[k][2] * c[k][2]);
            const double kk = 3.0 * g.mu / (rn * rn * rn * rn * rn);
            t[0] += kk * (c[k][1] * Ic[2] - c[k][2] * Ic[1]);
            t[1] += kk * (c[k][2] * Ic[0] - c[k][0] * Ic[2]);
            t[2] += kk * (c[k][0] * Ic[1] - c[k][1] * Ic[0]);
            for (int i = 0; i < 3; ++i) {
                Ti[i] += t[i];
            }
        }
        /* the expected torque in base components */
        double Tb[3], ts = 0.0;
        for (int i = 0; i < 3; ++i) {
            Tb[i] = R[0][0][i] * Ti[0] + R[0][1][i] * Ti[1] + R[0][2][i] * Ti[2];
            ts = fmax(ts, fabs(Tb[i]));
        }
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(T[i], Tb[i], 1e-6, ts);
            worst = fmax(worst, fabs(T[i] - Tb[i]) / ts);
            CHECK_CLOSE(rcm[i], Rc[i], 1e-12, 1.0);
        }
    }
    printf("  8 random trees in orbit: gravity-gradient torque vs positions: %.1e relative\n",
           worst);
}

int main(void)
{
    RUN(tree_jacobians_match_finite_differences_of_the_pose);
    RUN(tree_jacobian_transpose_gives_the_generalised_force_of_a_point_force);
    RUN(slider_on_a_spinning_base_matches_newton);
    RUN(tree_inverse_dynamics_round_trips_through_forward_dynamics);
    RUN(tree_free_floating_inverse_dynamics_needs_no_base_wrench);
    RUN(tree_with_wheels_inverse_dynamics_and_coriolis_match_forward_dynamics);
    RUN(tree_mass_matrix_derivative_matches_finite_differences);
    RUN(tree_coriolis_matrix_is_passive_and_matches_forward_dynamics);
    RUN(tree_generalized_jacobian_predicts_free_floating_motion);
    RUN(tree_linearisation_has_the_inverse_mass_matrix_and_unit_inputs);
    RUN(tree_second_order_form_at_rest_is_the_springs_and_dampers);
    RUN(tree_second_order_form_of_a_spinning_tree_matches_its_rebuilt_reference);
    RUN(slider_on_a_spinning_base_has_the_closed_form_second_order_form);
    RUN(controller_drives_a_prismatic_joint_to_its_set_point);
    RUN(tree_gravity_torque_matches_the_bodies_positions);
    return TU_RESULT();
}
