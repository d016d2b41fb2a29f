/* test_linearize.c - A = df/dx and B = df/du of the momentum-state dynamics: B has the exact
 * structure the loads enter with (unit coefficients), the kinematic block of A is the inverse
 * mass matrix (dtheta_dot/dp = M^-1), and A predicts independent directional differences. */
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "test_util.h"

#include <stdlib.h>

static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];

/* Dense inverse by Gauss-Jordan (test side). */
static void invert(int n, const double *M, double *Minv)
{
    double a[MSD_MAX_DOF][2 * MSD_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
            a[i][j] = j < n ? M[i * n + j] : (j - n == i ? 1.0 : 0.0);
        }
    }
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r) {
            if (fabs(a[r][c]) > fabs(a[p][c])) {
                p = r;
            }
        }
        for (int j = 0; j < 2 * n; ++j) {
            const double t = a[c][j];
            a[c][j] = a[p][j];
            a[p][j] = t;
        }
        const double d = a[c][c];
        for (int j = 0; j < 2 * n; ++j) {
            a[c][j] /= d;
        }
        for (int r = 0; r < n; ++r) {
            if (r != c) {
                const double f = a[r][c];
                for (int j = 0; j < 2 * n; ++j) {
                    a[r][j] -= f * a[c][j];
                }
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            Minv[i * n + j] = a[i][n + j];
        }
    }
}

static void linearisation_matches_structure_and_differences(void)
{
    tu_rng r = {314};
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 1 + trial * 2;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, trial % 4, 0.4, &m, &s));
        msd_loads ld;
        msd_loads_zero(&ld);
        for (int k = 0; k < n; ++k) {
            ld.u[k] = tu_uniform(&r, -1.0, 1.0);
        }
        const double pt[3] = {0.2, 0.1, -0.3}, fo[3] = {1.0, -2.0, 0.5};
        CHECK_STATUS(msd_loads_add_force(&ld, &m, n, pt, fo), MSD_OK);
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        double f[MSD_LIN_MAX_X];
        CHECK_STATUS(msd_linearize(&m, &s, &ld, A, B, f), MSD_OK);
        /* B: joint torques enter dHa with unit coefficients, F_0 dP_0 and G_0 dH_0 */
        double bworst = 0.0;
        for (int i = 0; i < nx; ++i) {
            for (int j = 0; j < nu; ++j) {
                double expect = 0.0;
                if (j < n && i == 6 + j) {
                    expect = 1.0;
                } else if (j >= n && j < n + 3 && i == j - n) {
                    expect = 1.0;
                } else if (j >= n + 3 && j < n + 6 && i == 3 + (j - n - 3)) {
                    expect = 1.0;
                }
                if (i < 6 + n) { /* the momentum rows; kinematic rows do not see the loads */
                    bworst = fmax(bworst, fabs(B[i * nu + j] - expect));
                } else {
                    bworst = fmax(bworst, fabs(B[i * nu + j]));
                }
            }
        }
        CHECK_MSG(bworst < 1e-9, "B structure off by %.3g", bworst);
        /* kinematic block: d(thetadot)/d(Ha) = (M^-1) joint block */
        const int dof = 6 + n;
        double M[MSD_MAX_DOF * MSD_MAX_DOF], Mi[MSD_MAX_DOF * MSD_MAX_DOF];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        invert(dof, M, Mi);
        double kworst = 0.0, kscale = 0.0;
        const int theta_row = 13 + n;
        for (int a = 0; a < n; ++a) {
            for (int b = 0; b < n; ++b) {
                const double got = A[(theta_row + a) * nx + (6 + b)], exp = Mi[(6 + a) * dof + 6 + b];
                kworst = fmax(kworst, fabs(got - exp));
                kscale = fmax(kscale, fabs(exp));
            }
        }
        CHECK_MSG(kworst < 1e-8 * kscale, "kinematic block off by %.3g (scale %.3g)", kworst, kscale);
        /* A delta against an independent central difference along a random direction */
        double delta[MSD_LIN_MAX_X];
        for (int i = 0; i < nx; ++i) {
            delta[i] = tu_uniform(&r, -1.0, 1.0);
        }
        /* the fourth-order central difference (f(x - 2e) - 8 f(x - e) + 8 f(x + e) -
         * f(x + 2e)) / (12 e) at e = 1e-7 (|q_base| stays within 1e-6 of 1): truncation ~e^4,
         * rounding ~u / e, both far below the 1e-6 checked (a second-order one at 1e-8 has
         * ~u / 1e-8 of |f| of noise itself) */
        const double eps = 1e-7;
        static const double STEP[4] = {-2.0, -1.0, 1.0, 2.0}, WEIGHT[4] = {1.0, -8.0, 8.0, -1.0};
        double diff[MSD_LIN_MAX_X];
        for (int i = 0; i < nx; ++i) {
            diff[i] = 0.0;
        }
        for (int q = 0; q < 4; ++q) {
            msd_state sp = s;
            const double h = STEP[q] * eps;
            int k = 0;
            for (int i = 0; i < 3; ++i) {
                sp.P0[i] += h * delta[k++];
            }
            for (int i = 0; i < 3; ++i) {
                sp.H0[i] += h * delta[k++];
            }
            for (int i = 0; i < n; ++i) {
                sp.Ha[i] += h * delta[k++];
            }
            for (int i = 0; i < 3; ++i) {
                sp.r_inertial[i] += h * delta[k++];
            }
            for (int i = 0; i < 4; ++i) {
                sp.q_base[i] += h * delta[k++];
            }
            for (int i = 0; i < n; ++i) {
                sp.theta[i] += h * delta[k++];
            }
            msd_state dp;
            msd_work w;
            CHECK_STATUS(msd_derivatives(&m, &sp, &ld, &w, &dp), MSD_OK);
            const double c = WEIGHT[q] / (12.0 * eps);
            k = 0;
            for (int i = 0; i < 3; ++i) {
                diff[k++] += c * dp.P0[i];
            }
            for (int i = 0; i < 3; ++i) {
                diff[k++] += c * dp.H0[i];
            }
            for (int i = 0; i < n; ++i) {
                diff[k++] += c * dp.Ha[i];
            }
            for (int i = 0; i < 3; ++i) {
                diff[k++] += c * dp.r_inertial[i];
            }
            for (int i = 0; i < 4; ++i) {
                diff[k++] += c * dp.q_base[i];
            }
            for (int i = 0; i < n; ++i) {
                diff[k++] += c * dp.theta[i];
            }
        }
        double worst = 0.0, scale = 1e-300;
        for (int i = 0; i < nx; ++i) {
            double ad = 0.0;
            for (int j = 0; j < nx; ++j) {
                ad += A[i * nx + j] * delta[j];
            }
            worst = fmax(worst, fabs(ad - diff[i]));
            scale = fmax(scale, fabs(diff[i]));
        }
        CHECK_MSG(worst < 1e-6 * scale, "n=%d: A delta vs difference %.3g (scale %.3g)", n, worst,
                  scale);
        if (trial == 5) {
            printf("  n = %d: B structure %.1e, kinematic block %.1e relative, A delta %.1e relative\n",
                   n, bworst, kworst / kscale, worst / scale);
        }
    }
}

static int quiet_callback(const msd_model *model, const msd_state *state, const msd_rates *rates,
                          const double *Ja, msd_loads *loads, void *user)
{
    (void)model, (void)state, (void)rates, (void)Ja, (void)loads, (void)user;
    return 0;
}

static void bad_input_is_rejected(void)
{
    tu_rng r = {2};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 2, TU_AXES_RANDOM, 0.1, &m, &s));
    memset(A, 0xa5, sizeof(A));
    const unsigned char before = ((unsigned char *)A)[0];
    CHECK_STATUS(msd_linearize(&m, &s, NULL, NULL, B, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_linearize(NULL, &s, NULL, A, B, NULL), MSD_ERR_NULL);
    msd_state bad = s;
    bad.theta[0] = NAN;
    CHECK_STATUS(msd_linearize(&m, &bad, NULL, A, B, NULL), MSD_ERR_NONFINITE);
    CHECK(((unsigned char *)A)[0] == before);
    int nx, nu;
    CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
    CHECK(nx == 13 + 4 && nu == 6 + 2);
    /* the method: out of range; the closed form alone with a callback; every method refuses
     * the same bad arguments; nothing written on error */
    CHECK_STATUS(msd_linearize_by(&m, &s, NULL, (msd_linearize_method)3, A, B, NULL),
                 MSD_ERR_OPTION);
    CHECK_STATUS(msd_linearize_by(&m, &s, NULL, (msd_linearize_method)-1, A, B, NULL),
                 MSD_ERR_OPTION);
    msd_loads with_cb;
    msd_loads_zero(&with_cb);
    with_cb.callback = quiet_callback;
    CHECK_STATUS(msd_linearize_by(&m, &s, &with_cb, MSD_LINEARIZE_EXACT, A, B, NULL),
                 MSD_ERR_UNSUPPORTED);
    static const msd_linearize_method all[3] = {MSD_LINEARIZE_AUTO, MSD_LINEARIZE_EXACT,
                                                MSD_LINEARIZE_DIFFERENCE};
    double f[MSD_LIN_MAX_X];
    memset(B, 0xa5, sizeof(B));
    memset(f, 0xa5, sizeof(f));
    for (int k = 0; k < 3; ++k) {
        CHECK_STATUS(msd_linearize_by(&m, &s, NULL, all[k], NULL, B, f), MSD_ERR_NULL);
        CHECK_STATUS(msd_linearize_by(&m, &s, NULL, all[k], A, NULL, f), MSD_ERR_NULL);
        CHECK_STATUS(msd_linearize_by(&m, &bad, NULL, all[k], A, B, f), MSD_ERR_NONFINITE);
    }
    CHECK_STATUS(msd_linearize_by(&m, &s, &with_cb, MSD_LINEARIZE_EXACT, A, B, f),
                 MSD_ERR_UNSUPPORTED);
    const unsigned char *bytes[3] = {(const unsigned char *)A, (const unsigned char *)B,
                                     (const unsigned char *)f};
    const size_t sizes[3] = {sizeof(A), sizeof(B), sizeof(f)};
    for (int b = 0; b < 3; ++b) {
        int clean = 1;
        for (size_t i = 0; i < sizes[b]; ++i) {
            clean &= bytes[b][i] == 0xa5;
        }
        CHECK_MSG(clean, "output %d written on error", b);
    }
    CHECK(((unsigned char *)A)[0] == before);
    /* with a callback that adds nothing AUTO is the closed form (its part is zero), and so is
     * it without a callback, bit for bit */
    static double A2[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    CHECK_STATUS(msd_linearize_by(&m, &s, &with_cb, MSD_LINEARIZE_AUTO, A, B, NULL), MSD_OK);
    CHECK_STATUS(msd_linearize_by(&m, &s, NULL, MSD_LINEARIZE_EXACT, A2, B2, NULL), MSD_OK);
    CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) == 0);
    CHECK(memcmp(B, B2, sizeof(double) * (size_t)(nx * nu)) == 0);
    CHECK_STATUS(msd_linearize(&m, &s, NULL, A, B, NULL), MSD_OK);
    CHECK_STATUS(msd_linearize_by(&m, &s, NULL, MSD_LINEARIZE_EXACT, A2, B2, NULL), MSD_OK);
    CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) == 0);
    CHECK(memcmp(B, B2, sizeof(double) * (size_t)(nx * nu)) == 0);
}

/* The joint controller as the only callback: MSD_LINEARIZE_AUTO takes the closed form with the
 * controller's part alone differenced (msd_linearize.h); against the differences of the whole
 * f, both forms, with torque and rate limits; with a chained callback the general path (the
 * callbacks' loads differenced), against the same differences. */
static int chained(const msd_model *model, const msd_state *state, const msd_rates *rates,
                   const double *Ja, msd_loads *loads, void *user)
{
    (void)model, (void)state, (void)rates, (void)Ja, (void)user;
    loads->moment[0][2] += 0.01;
    return 0;
}

static void controller_part_alone_differenced(void)
{
    tu_rng r = {4141};
    static double A2[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double worst = 0.0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 1 + 2 * trial;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, trial % 4, 0.3, &m, &s));
        if (trial % 2 == 1) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        static msd_control c;
        CHECK_STATUS(msd_control_init(&c, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&c, MSD_CONTROL_ALL, 0.5, 0.7), MSD_OK);
        if (trial % 3 == 2) { /* trial 5: some torques saturate */
            CHECK_STATUS(msd_control_set_limits(&c, MSD_CONTROL_ALL, trial == 2 ? 50.0 : 20.0,
                                                0.5, INFINITY),
                         MSD_OK);
        }
        double target[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            target[k] = s.theta[k] + tu_uniform(&r, -0.3, 0.3);
        }
        CHECK_STATUS(msd_control_set_points(&c, target, s.t, MSD_CONTROL_MOVE), MSD_OK);
        /* 0.3 s into the moves: at their start the commanded rate sits exactly on its limit
         * (e = 0, the reference at rate_max), a kink, where the differences average the two
         * sides and the closed form takes msd_control_torques's branch */
        s.t += 0.3;
        msd_loads l;
        msd_loads_zero(&l);
        l.callback = msd_control_load_callback;
        l.user = &c;
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_linearize(&m, &s, &l, A, B, NULL), MSD_OK);
        if (trial % 3 == 2) { /* the branches: rate limited (both), saturated (trial 5) */
            int limited = 0, saturated = 0;
            for (int k = 0; k < n; ++k) {
                limited += (c.flags_last[k] & MSD_CONTROL_RATE_LIMITED) != 0;
                saturated += (c.flags_last[k] & MSD_CONTROL_TORQUE_SATURATED) != 0;
            }
            printf("  trial %d: %d of %d joints rate limited, %d saturated\n", trial, limited, n,
                   saturated);
            CHECK(limited > 0 && (trial == 2 || saturated > 0));
        }
        CHECK_STATUS(msd_linearize_by(&m, &s, &l, MSD_LINEARIZE_DIFFERENCE, A2, B2, NULL), MSD_OK);
        double ea = 0.0, sa = 0.0, eb = 0.0, sb = 0.0;
        for (int i = 0; i < nx * nx; ++i) {
            ea = fmax(ea, fabs(A[i] - A2[i]));
            sa = fmax(sa, fabs(A2[i]));
        }
        for (int i = 0; i < nx * nu; ++i) {
            eb = fmax(eb, fabs(B[i] - B2[i]));
            sb = fmax(sb, fabs(B2[i]));
        }
        CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) != 0); /* not the differences */
        worst = fmax(worst, fmax(ea / sa, eb / sb));
        /* a chained callback: the closed form with the callbacks' part differenced (the
         * general path), again within the differences' round-off */
        CHECK_STATUS(msd_control_set_chain(&c, chained, NULL), MSD_OK);
        CHECK_STATUS(msd_linearize(&m, &s, &l, A, B, NULL), MSD_OK);
        CHECK_STATUS(msd_linearize_by(&m, &s, &l, MSD_LINEARIZE_DIFFERENCE, A2, B2, NULL), MSD_OK);
        CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) != 0);
        for (int i = 0; i < nx * nx; ++i) {
            worst = fmax(worst, fabs(A[i] - A2[i]) / sa);
        }
    }
    printf("  controller: closed form with its part differenced, %.2e from the differences\n",
           worst);
    CHECK_MSG(worst < 1e-8, "%.3e from the differences", worst);
}

/* ---- any other callback: its part alone differenced ---- */

/* Joint springs and dampers through the callback, u_k += -k_k (theta_k - theta0_k) - c_k
 * thetadot_k, and (scale != 0) u_1 += scale u_1: the callback reads the torque it is given. */
typedef struct spring_cb {
    int n;
    double k[MSD_MAX_LINKS], theta0[MSD_MAX_LINKS], c[MSD_MAX_LINKS];
    double scale;
} spring_cb;

static int springs_by_callback(const msd_model *model, const msd_state *state,
                               const msd_rates *rates, const double *Ja, msd_loads *loads,
                               void *user)
{
    (void)model, (void)Ja;
    const spring_cb *sc = user;
    const double u1 = loads->u[0];
    for (int k = 0; k < sc->n; ++k) {
        loads->u[k] -= sc->k[k] * (state->theta[k] - sc->theta0[k]) + sc->c[k] * rates->thetadot[k];
    }
    loads->u[0] += sc->scale * u1;
    return 0;
}

static double rel_apart(const double *X, const double *Y, int count)
{
    double e = 0.0, s = 0.0;
    for (int i = 0; i < count; ++i) {
        e = fmax(e, fabs(X[i] - Y[i]));
        s = fmax(s, fabs(Y[i]));
    }
    return s > 0.0 ? e / s : e;
}

/* The same springs and dampers in the model (closed form, no callback) and through a callback
 * (MSD_LINEARIZE_AUTO: the closed form without them, their loads differenced) give the same A,
 * B to round-off, where the differences of the whole f are 100 times less accurate; a
 * callback that scales the torque it is given scales B's column; both forms. */
static void callback_part_alone_differenced(void)
{
    tu_rng r = {5151};
    static double A2[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    static double A3[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B3[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double worst_auto = 0.0, worst_diff = 0.0, worst_scale = 0.0;
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 1 + (trial * 5) % 16;
        msd_body base;
        msd_link links[MSD_MAX_LINKS], bare[MSD_MAX_LINKS];
        tu_random_model(&r, n, trial % 4, &base, links);
        spring_cb sc = {n, {0.0}, {0.0}, {0.0}, 0.0};
        for (int k = 0; k < n; ++k) {
            links[k].spring_k = sc.k[k] = tu_uniform(&r, 0.0, 80.0);
            links[k].spring_theta0 = sc.theta0[k] = tu_uniform(&r, -0.5, 0.5);
            links[k].damper_c = sc.c[k] = tu_uniform(&r, 0.0, 6.0);
            bare[k] = links[k];
            bare[k].spring_k = 0.0;
            bare[k].spring_theta0 = 0.0;
            bare[k].damper_c = 0.0;
        }
        static msd_model ms, m0;
        static msd_state ss, s0;
        CHECK_STATUS(msd_model_build(&ms, &base, links, n), MSD_OK);
        CHECK_STATUS(msd_model_build(&m0, &base, bare, n), MSD_OK);
        double pos[3], q[4], theta[MSD_MAX_LINKS];
        for (int i = 0; i < 3; ++i) {
            pos[i] = tu_uniform(&r, -10.0, 10.0);
        }
        tu_random_quat(&r, q);
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -3.0, 3.0);
        }
        msd_rates v;
        tu_random_rates(&r, n, 0.4, &v);
        CHECK_STATUS(msd_state_set(&ms, pos, q, theta, &v, 0.0, &ss), MSD_OK);
        CHECK_STATUS(msd_state_set(&m0, pos, q, theta, &v, 0.0, &s0), MSD_OK);
        if (trial % 2 == 1) {
            CHECK_STATUS(msd_state_convert(&ms, &ss, MSD_FORM_ORBIT), MSD_OK);
            CHECK_STATUS(msd_state_convert(&m0, &s0, MSD_FORM_ORBIT), MSD_OK);
        }
        msd_loads constant, cb;
        msd_loads_zero(&constant);
        for (int i = 0; i < 3; ++i) {
            constant.force[n][i] = tu_uniform(&r, -5.0, 5.0);
            constant.moment[0][i] = tu_uniform(&r, -5.0, 5.0);
        }
        constant.u[0] = tu_uniform(&r, -3.0, 3.0);
        cb = constant;
        cb.callback = springs_by_callback;
        cb.user = &sc;
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m0, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_linearize_by(&ms, &ss, &constant, MSD_LINEARIZE_EXACT, A, B, NULL),
                     MSD_OK);
        CHECK_STATUS(msd_linearize(&m0, &s0, &cb, A2, B2, NULL), MSD_OK);
        CHECK_STATUS(msd_linearize_by(&m0, &s0, &cb, MSD_LINEARIZE_DIFFERENCE, A3, B3, NULL),
                     MSD_OK);
        const double ea = fmax(rel_apart(A2, A, nx * nx), rel_apart(B2, B, nx * nu));
        const double ed = fmax(rel_apart(A3, A, nx * nx), rel_apart(B3, B, nx * nu));
        worst_auto = fmax(worst_auto, ea);
        worst_diff = fmax(worst_diff, ed);
        /* the callback scales the torque it is given: B's first column by 1 + scale */
        sc.scale = 0.5;
        CHECK_STATUS(msd_linearize(&m0, &s0, &cb, A2, B2, NULL), MSD_OK);
        double e = 0.0, scale = 0.0;
        for (int i = 0; i < nx; ++i) {
            e = fmax(e, fabs(B2[i * nu] - 1.5 * B[i * nu]));
            scale = fmax(scale, fabs(B[i * nu]));
        }
        worst_scale = fmax(worst_scale, e / scale);
    }
    printf("  springs and dampers by a callback against the model's (closed form): AUTO %.2e,\n"
           "  differences of the whole f %.2e; a callback scaling its torque: B %.2e\n",
           worst_auto, worst_diff, worst_scale);
    CHECK_MSG(worst_auto < 1e-11, "AUTO %.3e from the closed form", worst_auto);
    CHECK(worst_auto < 1e-2 * worst_diff);
    /* the callback's torque, 240 N m of springs beside the 1e-4 step, rounds to 5e-14 N m: the
     * quotient is good to about 1e-10 */
    CHECK_MSG(worst_scale < 1e-9, "scaled torque %.3e", worst_scale);
}

/* The callback's own derivatives (msd_loads.tangent): the springs' d u_k / d theta_k = -k_k
 * given, every other column not (1: differenced); a tangent that gives zero everywhere is
 * used as given (AUTO is then the closed form at the frozen loads, bit for bit); one that fails
 * is MSD_ERR_CALLBACK with the outputs untouched; gravity's (analytic) agrees with its loads
 * differenced; an attitude-dependent couple's tangent, given at the unit quaternion the
 * callback sees, is scaled by 1 / |q| at a state whose |q| is 1 + 9e-7. */
static int springs_tangent(const msd_model *model, const msd_state *state,
                           const msd_rates *rates, int column, msd_loads *dloads, void *user)
{
    (void)model, (void)state, (void)rates;
    const spring_cb *sc = user;
    const int th = 13 + sc->n; /* x's theta entries (no wheels here) */
    if (column >= th && column < th + sc->n) {
        dloads->u[column - th] = -sc->k[column - th];
        return 0;
    }
    return 1;
}

static int zero_tangent(const msd_model *model, const msd_state *state, const msd_rates *rates,
                        int column, msd_loads *dloads, void *user)
{
    (void)model, (void)state, (void)rates, (void)column, (void)dloads, (void)user;
    return 0;
}

static int failing_tangent(const msd_model *model, const msd_state *state,
                           const msd_rates *rates, int column, msd_loads *dloads, void *user)
{
    (void)model, (void)state, (void)rates, (void)dloads, (void)user;
    return column == 5 ? 9 : 1;
}

/* A couple on the base of C times the vector part of the attitude the callback sees (q / |q|),
 * and its tangent at that unit quaternion: d(q/|q|)/dq_i = e_i - q_i q there. */
static const double couple_c = 500.0;

static int attitude_couple(const msd_model *model, const msd_state *state,
                           const msd_rates *rates, const double *Ja, msd_loads *loads,
                           void *user)
{
    (void)model, (void)rates, (void)Ja, (void)user;
    for (int i = 0; i < 3; ++i) {
        loads->moment[0][i] += couple_c * state->q_base[1 + i];
    }
    return 0;
}

static int attitude_couple_tangent(const msd_model *model, const msd_state *state,
                                   const msd_rates *rates, int column, msd_loads *dloads,
                                   void *user)
{
    (void)rates, (void)user;
    const int q0 = 9 + model->n;
    if (column < q0 || column >= q0 + 4) {
        return 0;
    }
    const int i = column - q0;
    for (int k = 0; k < 3; ++k) {
        dloads->moment[0][k] = couple_c * ((i == 1 + k ? 1.0 : 0.0) - state->q_base[i] *
                                                                          state->q_base[1 + k]);
    }
    return 0;
}

/* gravity's tangent behind another pointer: msd_linearize calls it column by column, where it
 * forms gravity's geometry once for msd_gravity_load_tangent itself */
static int gravity_tangent_wrapped(const msd_model *model, const msd_state *state,
                                   const msd_rates *rates, int column, msd_loads *dloads,
                                   void *user)
{
    return msd_gravity_load_tangent(model, state, rates, column, dloads, user);
}

static void callback_tangents(void)
{
    tu_rng r = {6161};
    static double A2[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double worst = 0.0;
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 1 + 3 * trial;
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, n, trial % 4, 0.4, &m, &s));
        spring_cb sc = {n, {0.0}, {0.0}, {0.0}, 0.0};
        for (int k = 0; k < n; ++k) { /* springs alone: a damper's thetadot moves with theta */
            sc.k[k] = tu_uniform(&r, 0.0, 80.0);
            sc.theta0[k] = tu_uniform(&r, -0.5, 0.5);
        }
        msd_loads l;
        msd_loads_zero(&l);
        l.callback = springs_by_callback;
        l.user = &sc;
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_linearize(&m, &s, &l, A, B, NULL), MSD_OK);
        l.tangent = springs_tangent;
        CHECK_STATUS(msd_linearize(&m, &s, &l, A2, B2, NULL), MSD_OK);
        worst = fmax(worst, fmax(rel_apart(A2, A, nx * nx), rel_apart(B2, B, nx * nu)));
        CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) != 0); /* the tangent is used */
        /* zero everywhere: the closed form at the frozen loads */
        l.tangent = zero_tangent;
        CHECK_STATUS(msd_linearize(&m, &s, &l, A2, B2, NULL), MSD_OK);
        static msd_work w;
        msd_state d;
        msd_loads frozen;
        CHECK_STATUS(msd_derivatives(&m, &s, &l, &w, &d), MSD_OK);
        CHECK_STATUS(msd_work_loads(&m, &w, &frozen), MSD_OK);
        CHECK_STATUS(msd_linearize_by(&m, &s, &frozen, MSD_LINEARIZE_EXACT, A, B, NULL), MSD_OK);
        CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) == 0);
        CHECK(memcmp(B, B2, sizeof(double) * (size_t)(nx * nu)) == 0);
        /* a failing tangent */
        l.tangent = failing_tangent;
        memset(A2, 0x5a, sizeof(A2));
        CHECK_STATUS(msd_linearize(&m, &s, &l, A2, B2, NULL), MSD_ERR_CALLBACK);
        CHECK(((const unsigned char *)A2)[0] == 0x5a && ((const unsigned char *)A2)[8] == 0x5a);
    }
    printf("  the springs' tangent given against differenced: %.2e\n", worst);
    CHECK_MSG(worst < 1e-10, "%.3e", worst);
    /* gravity's tangent (analytic: tests/unit/test_gravity_tangent.c holds it against a
     * complex-step oracle) against its loads differenced: every column within the differences'
     * own error, and used (A moves) */
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = 1;
    double gworst = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, 1 + 4 * trial, TU_AXES_RANDOM, 0.3, &m, &s));
        s.r_inertial[0] += 7.0e6;
        s.r_inertial[1] += 2.0e6; /* no coordinate near 0: its difference step would be 1e-4 m */
        s.r_inertial[2] += 1.0e6;
        if (trial % 2 == 1) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        msd_loads l;
        msd_loads_zero(&l);
        l.callback = msd_gravity_load_callback;
        l.user = &g;
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_linearize(&m, &s, &l, A, B, NULL), MSD_OK);
        l.tangent = gravity_tangent_wrapped; /* column by column */
        CHECK_STATUS(msd_linearize(&m, &s, &l, A2, B2, NULL), MSD_OK);
        l.tangent = msd_gravity_load_tangent; /* the geometry once: the same bits */
        static double A3[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B3[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
        CHECK_STATUS(msd_linearize(&m, &s, &l, A3, B3, NULL), MSD_OK);
        CHECK(memcmp(A3, A2, sizeof(double) * (size_t)(nx * nx)) == 0);
        CHECK(memcmp(B3, B2, sizeof(double) * (size_t)(nx * nu)) == 0);
        CHECK(memcmp(A, A2, sizeof(double) * (size_t)(nx * nx)) != 0);
        for (int c = 0; c < nx; ++c) {
            double big = 0.0, off = 0.0;
            for (int i = 0; i < nx; ++i) {
                big = fmax(big, fabs(A[i * nx + c]));
                off = fmax(off, fabs(A2[i * nx + c] - A[i * nx + c]));
            }
            gworst = fmax(gworst, big > 0.0 ? off / big : off);
        }
        /* B: without the tangent the base force and moment columns difference gravity's own
         * load on the base against the input's step, (g + h) - h, which rounds */
        gworst = fmax(gworst, rel_apart(B2, B, nx * nu));
    }
    printf("  gravity with its tangent against its loads differenced: %.1e of a column\n", gworst);
    /* the attitude columns at |q| = 1 + 9e-7 (msd_check_state allows 1e-6) */
    double qworst = 0.0;
    for (int trial = 0; trial < 3; ++trial) {
        msd_model m;
        msd_state s;
        CHECK(tu_random_system(&r, 1 + 3 * trial, TU_AXES_RANDOM, 0.3, &m, &s));
        for (int i = 0; i < 4; ++i) {
            s.q_base[i] *= 1.0 + 9e-7;
        }
        msd_loads l;
        msd_loads_zero(&l);
        l.callback = attitude_couple;
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        CHECK_STATUS(msd_linearize(&m, &s, &l, A, B, NULL), MSD_OK);
        l.tangent = attitude_couple_tangent;
        CHECK_STATUS(msd_linearize(&m, &s, &l, A2, B2, NULL), MSD_OK);
        for (int c = 9 + m.n; c < 13 + m.n; ++c) {
            double big = 0.0, off = 0.0;
            for (int i = 0; i < nx; ++i) {
                big = fmax(big, fabs(A[i * nx + c]));
                off = fmax(off, fabs(A2[i * nx + c] - A[i * nx + c]));
            }
            qworst = fmax(qworst, off / big);
        }
    }
    printf("  an attitude couple's tangent at |q| = 1 + 9e-7 against differenced: %.1e of a "
           "column\n",
           qworst);
    CHECK_MSG(qworst < 1e-8, "%.3e", qworst); /* without the 1 / |q|: about 9e-7 */
    /* the callback's part mapped as f(L0 + 2^e dL) - f(L0): unscaled (e = 0), 1.1e-9 */
    CHECK_MSG(gworst < 1e-10, "%.3e", gworst);
}

int main(void)
{
    RUN(linearisation_matches_structure_and_differences);
    RUN(bad_input_is_rejected);
    RUN(controller_part_alone_differenced);
    RUN(callback_part_alone_differenced);
    RUN(callback_tangents);
    return TU_RESULT();
}
