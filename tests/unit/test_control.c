/* test_control.c - the joint controller (msd_control.h, paper Eqs. 44-45): the law against a
 * hand computation with J^a from the mass matrix, the closed-form references (limits,
 * continuity, ends), and closed-loop runs on a 6-link random arm on a 1000 kg base:
 * regulation, saturation at every stage, individual moves, scripts, tracking, conservation of
 * the inertial momenta; and bad input. Measured figures are printed to stdout. */
#include "msd_control.h"
#include "test_util.h"

#include <stdlib.h>

#define ARM_N 6
#define ARM_SEED 7

/* Controllers are large (tens of kB): static storage, as a user would. */
static msd_control ctrl;
static msd_control snap;

/* ---- fixtures ---- */

/* A 6-link random arm (random axes) on a 1000 kg base (the random base scaled, inertia with
 * it), at rest at random angles in [-1.5, 1.5], identity attitude; base drift optional. */
static void arm_system(uint64_t seed, int n, const msd_rates *drift, msd_model *m, msd_state *s)
{
    tu_rng r = {seed};
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    tu_random_model(&r, n, TU_AXES_RANDOM, &base, links);
    const double f = 1000.0 / base.mass;
    base.mass = 1000.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            base.inertia[i][j] *= f;
        }
    }
    CHECK_STATUS(msd_model_build(m, &base, links, n), MSD_OK);
    double theta[MSD_MAX_LINKS];
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(&r, -1.5, 1.5);
    }
    const double pos[3] = {0.0, 0.0, 0.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
    CHECK_STATUS(msd_state_set(m, pos, q, theta, drift, 0.0, s), MSD_OK);
}

static msd_loads control_loads(msd_control *c)
{
    msd_loads l;
    CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
    l.callback = msd_control_load_callback;
    l.user = c;
    return l;
}

static double max_abs_error(const msd_state *s, const double *target, int n)
{
    double e = 0.0;
    for (int k = 0; k < n; ++k) {
        e = fmax(e, fabs(s->theta[k] - target[k]));
    }
    return e;
}

/* A step-response envelope for the designed error dynamics e'' + 2 zeta wn e' + wn^2 e = 0
 * scaled by J^a. On a free base the effective inertia of a joint is below J^a, so each mode's
 * gains are scaled up by lambda >= 1 (stiffer, more damped); for zeta > 1/sqrt 2 the slowest
 * pole over lambda >= 1 is then the overdamped limit K_theta / K_w = wn / (2 zeta). Settling
 * from e0 to tol: T_s = (2 zeta / wn) (1 + ln(e0 / tol)), one time constant more than the
 * single-mode figure for the mixing of modes between joints. */
static double settling_time(double wn, double zeta, double e0, double tol)
{
    return (2.0 * zeta / wn) * (1.0 + log(e0 / tol));
}

/* The law through the load callback, which records the *_last diagnostics (msd_control_torques
 * does not): its torques must be msd_control_torques' u, bit for bit. */
static void record_via_callback(msd_control *c, const msd_model *m, const msd_state *s,
                                const msd_rates *v, const double *u)
{
    msd_loads ld;
    msd_loads_zero(&ld); /* Ja NULL: the callback computes J^a itself */
    CHECK(msd_control_load_callback(m, s, v, NULL, &ld, c) == 0);
    for (int k = 0; k < m->n; ++k) {
        CHECK(ld.u[k] == u[k]);
    }
}

/* ---- the law ---- */

/* At a random state with random rates, mid-move (the reference in its acceleration phase,
 * known in closed form), msd_control_torques equals J^a (thetaddot_d - K_theta (theta -
 * theta_d) - K_w (thetadot - thetadot_d)) with J^a = M(6+k, 6+k) from msd_mass_matrix. */
static void law_matches_hand_computation_with_mass_matrix_diagonal(void)
{
    tu_rng r = {4242};
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 1 + trial % ARM_N;
        msd_model m;
        msd_state s0, s;
        CHECK(tu_random_system(&r, n, trial % 4, 0.4, &m, &s0));
        CHECK_STATUS(msd_control_init(&ctrl, &m, &s0), MSD_OK);
        double K[MSD_MAX_LINKS], Kw[MSD_MAX_LINKS], acc[MSD_MAX_LINKS], dir[MSD_MAX_LINKS];
        for (int k = 0; k < n; ++k) {
            K[k] = tu_uniform(&r, 0.01, 2.0);
            Kw[k] = tu_uniform(&r, 0.01, 3.0);
            acc[k] = tu_uniform(&r, 0.1, 1.0);
            dir[k] = (tu_next(&r) & 1) ? 1.0 : -1.0;
            CHECK_STATUS(msd_control_set_gains(&ctrl, k + 1, K[k], Kw[k]), MSD_OK);
            CHECK_STATUS(msd_control_set_limits(&ctrl, k + 1, INFINITY, INFINITY, acc[k]),
                         MSD_OK);
            /* 2 rad away: the triangle profile accelerates for sqrt(2 / acc) > 1.4 s */
            CHECK_STATUS(msd_control_set_point(&ctrl, k + 1, s0.theta[k] + 2.0 * dir[k], 0.0,
                                               MSD_CONTROL_MOVE),
                         MSD_OK);
        }
        /* another state (angles, rates) at t = 0.7 s */
        double theta[MSD_MAX_LINKS], pos[3] = {1.0, 2.0, 3.0}, q[4];
        msd_rates v;
        tu_random_quat(&r, q);
        for (int k = 0; k < n; ++k) {
            theta[k] = tu_uniform(&r, -3.0, 3.0);
        }
        tu_random_rates(&r, n, 0.3, &v);
        const double t = 0.7;
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, &v, t, &s), MSD_OK);
        double M[MSD_MAX_DOF * MSD_MAX_DOF], u[MSD_MAX_LINKS];
        CHECK_STATUS(msd_mass_matrix(&m, &s, NULL, M), MSD_OK);
        CHECK_STATUS(msd_control_torques(&ctrl, &m, &s, &v, u), MSD_OK);
        record_via_callback(&ctrl, &m, &s, &v, u);
        const int dof = 6 + n;
        for (int k = 0; k < n; ++k) {
            const double Ja = M[(6 + k) * dof + (6 + k)];
            const double th_d = s0.theta[k] + dir[k] * 0.5 * acc[k] * t * t;
            const double w_d = dir[k] * acc[k] * t, a_d = dir[k] * acc[k];
            const double hand =
                Ja * (a_d - K[k] * (theta[k] - th_d) - Kw[k] * (v.thetadot[k] - w_d));
            CHECK_CLOSE(u[k], hand, 1e-12, 1e-300);
            CHECK_CLOSE(ctrl.Ja_last[k], Ja, 1e-12, 0.0);
            CHECK_CLOSE(ctrl.theta_d_last[k], th_d, 1e-14, 1.0);
            CHECK(ctrl.u_last[k] == u[k]);
            CHECK(ctrl.flags_last[k] == 0);
        }
        CHECK(ctrl.has_last == 1 && ctrl.t_last == t);
    }
}

/* Beyond the limits: the commanded rate w_c = thetadot_d - (K_theta / K_w) e is clipped to
 * +-rate_max and u = J^a (thetaddot_d + K_w (w_c - thetadot)); then |u| <= u_max. A reference
 * rate above a rate_max lowered during a move is clipped too. */
static void law_clips_commanded_rate_and_torque(void)
{
    tu_rng r = {99};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 3, TU_AXES_MIXED, 0.2, &m, &s));
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
    double Ja[MSD_MAX_LINKS], u[MSD_MAX_LINKS];
    CHECK_STATUS(msd_axial_inertias(&m, &s, NULL, Ja), MSD_OK);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_gains(&ctrl, MSD_CONTROL_ALL, 0.25, 0.9), MSD_OK);
    const double rate_max = 0.05;
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, INFINITY, rate_max, INFINITY),
                 MSD_OK);
    /* joint 1: 1 rad step (w_c = -0.28 clipped); joint 2: 1e-3 rad (inside); joint 3: -1 rad */
    const double step[3] = {1.0, 1e-3, -1.0};
    double target[3];
    for (int k = 0; k < 3; ++k) {
        target[k] = s.theta[k] + step[k];
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, s.t, MSD_CONTROL_STEP), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s, &v, u), MSD_OK);
    record_via_callback(&ctrl, &m, &s, &v, u);
    for (int k = 0; k < 3; ++k) {
        const double e = s.theta[k] - target[k];
        const double wc = -(0.25 / 0.9) * e;
        const double hand = fabs(wc) > rate_max
                                ? Ja[k] * 0.9 * (copysign(rate_max, wc) - v.thetadot[k])
                                : Ja[k] * (-0.25 * e - 0.9 * v.thetadot[k]);
        CHECK_CLOSE(u[k], hand, 1e-13, 0.0);
        CHECK(fabs(ctrl.rate_cmd_last[k]) <= rate_max);
        CHECK((ctrl.flags_last[k] & MSD_CONTROL_RATE_LIMITED) == (k != 1 ? 2 : 0));
    }
    /* torque limit below the demand of joint 1 */
    const double u_max = 0.5 * fabs(u[0]);
    CHECK_STATUS(msd_control_set_limits(&ctrl, 1, u_max, rate_max, INFINITY), MSD_OK);
    double u2[MSD_MAX_LINKS];
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s, &v, u2), MSD_OK);
    record_via_callback(&ctrl, &m, &s, &v, u2);
    CHECK(u2[0] == copysign(u_max, u[0]));
    CHECK(ctrl.flags_last[0] == (MSD_CONTROL_TORQUE_SATURATED | MSD_CONTROL_RATE_LIMITED));
    CHECK(u2[1] == u[1] && u2[2] == u[2]);
    /* a move at 0.2 rad/s, then rate_max lowered to 0.05 mid-cruise: thetadot_d is clipped */
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_gains(&ctrl, MSD_CONTROL_ALL, 0.25, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, 1, INFINITY, 0.2, INFINITY), MSD_OK);
    CHECK_STATUS(msd_control_set_point(&ctrl, 1, s.theta[0] + 2.0, s.t, MSD_CONTROL_MOVE),
                 MSD_OK);
    msd_state s5 = s;
    s5.t = s.t + 5.0;
    s5.theta[0] = s.theta[0] + 1.0; /* exactly on the reference */
    CHECK_STATUS(msd_control_set_limits(&ctrl, 1, INFINITY, rate_max, INFINITY), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s5, &v, u2), MSD_OK);
    record_via_callback(&ctrl, &m, &s5, &v, u2);
    CHECK(ctrl.thetadot_d_last[0] == rate_max);
    CHECK(ctrl.rate_cmd_last[0] == rate_max);
    CHECK_CLOSE(u2[0], ctrl.Ja_last[0] * (-0.9 * (v.thetadot[0] - rate_max)), 1e-13, 0.0);
}

/* ---- references ---- */

typedef struct ref_stats {
    double max_rate, max_accel, max_pos_jump, max_rate_jump_nonaccel;
    double t_end, p_end;
} ref_stats;

/* Samples joint k's reference on [t0, t1] at step h: largest |rate|, |accel|, the largest
 * position mismatch against the rate integral (continuity: ~h^2 accel), and rate increments
 * not explained by the accel limit (rate continuity). */
static ref_stats sample_reference(const msd_control *c, int k, double t0, double t1, double h)
{
    ref_stats st;
    memset(&st, 0, sizeof(st));
    double p[MSD_MAX_LINKS], v[MSD_MAX_LINKS], a[MSD_MAX_LINKS];
    double pp = 0.0, vp = 0.0;
    const int steps = (int)((t1 - t0) / h + 0.5);
    for (int i = 0; i <= steps; ++i) {
        const double t = t0 + h * i;
        CHECK_STATUS(msd_control_reference(c, t, p, v, a), MSD_OK);
        st.max_rate = fmax(st.max_rate, fabs(v[k]));
        st.max_accel = fmax(st.max_accel, fabs(a[k]));
        if (i > 0) {
            /* trapezoid rule of the rate vs the change of angle */
            st.max_pos_jump = fmax(st.max_pos_jump, fabs((p[k] - pp) - 0.5 * h * (v[k] + vp)));
            st.max_rate_jump_nonaccel = fmax(st.max_rate_jump_nonaccel, fabs(v[k] - vp));
        }
        pp = p[k];
        vp = v[k];
    }
    st.p_end = pp;
    st.t_end = t1;
    return st;
}

/* Trapezoids and triangles, both directions, from rest and from a running move (retargeted,
 * reversed): |thetadot_d| <= rate_max, |thetaddot_d| <= accel_max, angle and rate continuous,
 * the move ends exactly on the target at msd_control_end_time and stays there. */
static void reference_respects_limits_and_ends_on_target(void)
{
    msd_model m;
    msd_state s;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    const double rate_max = 0.05, accel_max = 0.01, h = 1e-3;
    struct {
        double dist;      /* first target from the start angle, rad */
        double t_re;      /* retarget time (0: none), s */
        double dist2;     /* second target from the start angle, rad */
    } cases[] = {{1.0, 0.0, 0.0},   /* trapezoid: cruise at rate_max */
                 {-0.1, 0.0, 0.0},  /* triangle: peak sqrt(0.1 * 0.01) = 0.032 */
                 {1.0, 20.0, 1.2},  /* retarget further while cruising */
                 {1.0, 3.0, -0.5},  /* reverse while accelerating away */
                 {1.0, 18.0, 0.71}, /* retarget behind while cruising: brake, come back */
                 {1.0, 10.0, 0.425}, /* 0.05 ahead, inside the braking distance: overshoot */
                 {0.0, 0.0, 0.0}};  /* no move */
    /* time-optimal end times worked by hand (ramps of 5 s and 0.125 rad to 0.05 rad/s) */
    const double t_end_hand[] = {
        25.0,                         /* 20 s at 0.05 plus two half ramps */
        2.0 * sqrt(0.1 / accel_max),  /* triangle */
        20.0 + 4.0 + 5.0,             /* at 0.875 rad: 0.2 rad more cruise, 5 s brake */
        3.0 + 3.0 + 5.0 + 6.8 + 5.0,  /* at 0.045 rad, 0.03 rad/s: brake 3 s to 0.09, then
                                         0.59 rad back: ramp, 0.34 rad cruise, ramp */
        18.0 + 5.0 + 2.0 * sqrt(19.0), /* at 0.775: brake to 0.9, triangle of 0.19 rad back */
        10.0 + 5.0 + 2.0 * sqrt(7.5), /* at 0.375: brake to 0.5, triangle of 0.075 rad back */
        0.0};
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); ++c) {
        CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, INFINITY, rate_max,
                                            accel_max),
                     MSD_OK);
        const int k = 2;
        const double p0 = s.theta[k];
        CHECK_STATUS(msd_control_set_point(&ctrl, k + 1, p0 + cases[c].dist, 0.0,
                                           MSD_CONTROL_MOVE),
                     MSD_OK);
        double target = p0 + cases[c].dist;
        if (cases[c].t_re > 0.0) {
            target = p0 + cases[c].dist2;
            CHECK_STATUS(msd_control_set_point(&ctrl, k + 1, target, cases[c].t_re,
                                               MSD_CONTROL_MOVE),
                         MSD_OK);
        }
        double t_end = 0.0;
        CHECK_STATUS(msd_control_end_time(&ctrl, k + 1, &t_end), MSD_OK);
        const ref_stats st = sample_reference(&ctrl, k, 0.0, t_end + 5.0, h);
        CHECK_MSG(st.max_rate <= rate_max * (1.0 + 1e-12), "case %zu rate %.17g", c,
                  st.max_rate);
        CHECK_MSG(st.max_accel <= accel_max, "case %zu accel %.17g", c, st.max_accel);
        /* continuity: a jump would show as an error of order the jump, not h^2 accel */
        CHECK_MSG(st.max_pos_jump <= 2.0 * accel_max * h * h + 1e-13, "case %zu pos %.3g", c,
                  st.max_pos_jump);
        CHECK_MSG(st.max_rate_jump_nonaccel <= accel_max * h * (1.0 + 1e-9) + 1e-15,
                  "case %zu rate jump %.3g", c, st.max_rate_jump_nonaccel);
        double p[MSD_MAX_LINKS], v[MSD_MAX_LINKS], a[MSD_MAX_LINKS];
        CHECK_STATUS(msd_control_reference(&ctrl, t_end, p, v, a), MSD_OK);
        CHECK(p[k] == target && v[k] == 0.0 && a[k] == 0.0);
        CHECK(st.p_end == target);
        /* the other joints hold their angles */
        for (int j = 0; j < ARM_N; ++j) {
            if (j != k) {
                CHECK(p[j] == s.theta[j] && v[j] == 0.0);
            }
        }
        CHECK_CLOSE(t_end, t_end_hand[c], 1e-12, 1.0);
        if (c == 0) {
            CHECK_CLOSE(st.max_rate, rate_max, 1e-12, 0.0);
        }
        if (c == 1) {
            CHECK_CLOSE(st.max_rate, sqrt(0.1 * accel_max), 1e-3, 0.0);
        }
    }
    /* accel_max = infinity: a ramp at rate_max; both infinite: a step */
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, 1, INFINITY, 0.1, INFINITY), MSD_OK);
    CHECK_STATUS(msd_control_set_point(&ctrl, 1, s.theta[0] - 1.0, 2.0, MSD_CONTROL_MOVE),
                 MSD_OK);
    CHECK_STATUS(msd_control_set_point(&ctrl, 2, s.theta[1] + 1.0, 2.0, MSD_CONTROL_MOVE),
                 MSD_OK);
    double p[MSD_MAX_LINKS], v[MSD_MAX_LINKS], a[MSD_MAX_LINKS];
    CHECK_STATUS(msd_control_reference(&ctrl, 7.0, p, v, a), MSD_OK);
    CHECK_CLOSE(p[0], s.theta[0] - 0.5, 1e-14, 1.0);
    CHECK(v[0] == -0.1 && a[0] == 0.0);
    CHECK(p[1] == s.theta[1] + 1.0 && v[1] == 0.0);
    CHECK_STATUS(msd_control_reference(&ctrl, 1.999, p, v, a), MSD_OK);
    CHECK(p[0] == s.theta[0] && p[1] == s.theta[1]); /* before the command: unchanged */
    CHECK_STATUS(msd_control_reference(&ctrl, 2.0, p, v, a), MSD_OK);
    CHECK(p[0] == s.theta[0] && v[0] == -0.1);       /* from the command's time on */
    CHECK(p[1] == s.theta[1] + 1.0 && v[1] == 0.0);
}

/* The reference is a function of t alone: evaluating torques at t2, t1, t2 again gives the
 * same bits at t2, and a script evaluated in scrambled time order equals the sequential one. */
static void reference_depends_only_on_time(void)
{
    msd_model m;
    msd_state s;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 50.0, 0.05, 0.01), MSD_OK);
    msd_control_point pts[3];
    memset(pts, 0, sizeof(pts));
    for (int i = 0; i < 3; ++i) {
        pts[i].t = 10.0 * i;
        pts[i].transition = MSD_CONTROL_MOVE;
        for (int k = 0; k < ARM_N; ++k) {
            pts[i].theta[k] = s.theta[k] + 0.3 * (i + 1) * ((k & 1) ? -1.0 : 1.0);
        }
    }
    CHECK_STATUS(msd_control_set_script(&ctrl, pts, 3), MSD_OK);
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
    msd_state s1 = s, s2 = s;
    s1.t = 3.25;
    s2.t = 17.5;
    double u_a[MSD_MAX_LINKS], u_b[MSD_MAX_LINKS], u_c[MSD_MAX_LINKS];
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s2, &v, u_a), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s1, &v, u_b), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s2, &v, u_c), MSD_OK);
    CHECK(memcmp(u_a, u_c, ARM_N * sizeof(double)) == 0);
    CHECK(memcmp(u_a, u_b, ARM_N * sizeof(double)) != 0);
    double seq[200][MSD_MAX_LINKS], p[MSD_MAX_LINKS];
    for (int i = 0; i < 200; ++i) {
        CHECK_STATUS(msd_control_reference(&ctrl, 0.3 * i, seq[i], NULL, NULL), MSD_OK);
    }
    tu_rng r = {5};
    for (int n = 0; n < 400; ++n) {
        const int i = (int)(tu_next(&r) % 200);
        CHECK_STATUS(msd_control_reference(&ctrl, 0.3 * i, p, NULL, NULL), MSD_OK);
        CHECK(memcmp(p, seq[i], ARM_N * sizeof(double)) == 0);
    }
}

/* ---- closed loop ---- */

/* Regulator: every joint steps by +-0.2 rad; wn = 0.5 rad/s, zeta = 0.9. All joints within
 * 1e-3 rad by T_s (settling_time: 22.7 s), overshoot below 10 % of the step (coupling: the
 * law ignores the off-diagonal inertia; a single joint alone overshoots < 1 %, designed
 * 0.15 %), and the error stays below 1e-3 rad for the next 30 s, decaying. */
static void regulator_reaches_and_holds_set_point(void)
{
    const double wn = 0.5, zeta = 0.9, e0 = 0.2, tol = 1e-3, dt = 0.02;
    const double t_s = settling_time(wn, zeta, e0, tol);
    for (int single = 0; single < 2; ++single) {
        msd_model m;
        msd_state s;
        msd_work w;
        arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
        CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
        CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, wn, zeta), MSD_OK);
        tu_rng r = {11};
        double target[MSD_MAX_LINKS], sign[MSD_MAX_LINKS];
        for (int k = 0; k < ARM_N; ++k) {
            sign[k] = (tu_next(&r) & 1) ? 1.0 : -1.0;
            if (single && k != 3) {
                sign[k] = 0.0; /* only joint 4 steps; the others regulate */
            }
            target[k] = s.theta[k] + e0 * sign[k];
        }
        CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_STEP), MSD_OK);
        msd_loads loads = control_loads(&ctrl);
        double overshoot = 0.0, t_settled = -1.0, hold = 0.0;
        const int steps = (int)((t_s + 30.0) / dt + 0.5);
        for (int i = 1; i <= steps; ++i) {
            CHECK_STATUS(msd_step(&m, &s, &loads, dt, NULL, &w, NULL), MSD_OK);
            for (int k = 0; k < ARM_N; ++k) {
                if (sign[k] != 0.0) {
                    overshoot = fmax(overshoot, sign[k] * (s.theta[k] - target[k]) / e0);
                }
            }
            const double err = max_abs_error(&s, target, ARM_N);
            if (err > tol) {
                t_settled = -1.0;
            } else if (t_settled < 0.0) {
                t_settled = s.t;
            }
            if (s.t >= t_s - 1e-9) {
                hold = fmax(hold, err);
            }
        }
        const double final_err = max_abs_error(&s, target, ARM_N);
        printf("  %s: T_s bound %.2f s, settled (1e-3 rad) at %.2f s, overshoot %.3f %%, "
               "max error over [T_s, T_s + 30 s] %.3g rad, final %.3g rad\n",
               single ? "joint 4 alone" : "all joints", t_s, t_settled, 100.0 * overshoot,
               hold, final_err);
        CHECK(t_settled >= 0.0 && t_settled <= t_s);
        CHECK(overshoot < (single ? 0.01 : 0.10));
        CHECK(hold <= tol);
        CHECK(final_err < 1e-5);
    }
}

/* A probe around the controller's callback: at every stage, the torques it added and the
 * commanded rates are within the limits. */
typedef struct probe {
    msd_control *c;
    double max_u, max_rate_cmd, max_rate_d;
    int stages, torque_saturated, rate_limited, added_ok;
} probe;

static int probe_callback(const msd_model *m, const msd_state *s, const msd_rates *r,
                          const double *Ja, msd_loads *loads, void *user)
{
    probe *p = (probe *)user;
    double before[MSD_MAX_LINKS];
    memcpy(before, loads->u, sizeof(before));
    const int rc = msd_control_load_callback(m, s, r, Ja, loads, p->c);
    if (rc != 0) {
        return rc;
    }
    ++p->stages;
    for (int k = 0; k < m->n; ++k) {
        p->max_u = fmax(p->max_u, fabs(p->c->u_last[k]));
        p->max_rate_cmd = fmax(p->max_rate_cmd, fabs(p->c->rate_cmd_last[k]));
        p->max_rate_d = fmax(p->max_rate_d, fabs(p->c->thetadot_d_last[k]));
        p->torque_saturated |= (p->c->flags_last[k] & MSD_CONTROL_TORQUE_SATURATED) != 0;
        p->rate_limited |= (p->c->flags_last[k] & MSD_CONTROL_RATE_LIMITED) != 0;
        if (loads->u[k] != before[k] + p->c->u_last[k] || s->t != p->c->t_last) {
            p->added_ok = 0;
        }
    }
    return 0;
}

/* Tight torque (0.5 N m) and rate (0.02 rad/s) limits, steps of 0.3 rad, adaptive RK45 (the
 * saturated torque has kinks: rejected sub-steps, stages at many times): at every stage
 * |u| <= u_max and |w_c|, |thetadot_d| <= rate_max; both limits are really active; the joint
 * rates stay near rate_max (coupling pushes them a little beyond); the set points are still
 * reached (1e-3 rad by 90 s). */
static void torque_and_rate_limits_hold_at_every_stage(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    const double u_max = 0.5, rate_max = 0.02;
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, u_max, rate_max, INFINITY),
                 MSD_OK);
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < ARM_N; ++k) {
        target[k] = s.theta[k] + ((k % 3) == 0 ? -0.3 : 0.3);
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_STEP), MSD_OK);
    probe p;
    memset(&p, 0, sizeof(p));
    p.c = &ctrl;
    p.added_ok = 1;
    msd_loads loads;
    CHECK_STATUS(msd_loads_zero(&loads), MSD_OK);
    loads.callback = probe_callback;
    loads.user = &p;
    msd_step_options o = msd_step_options_default();
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-9;
    o.max_substeps = 64;
    int rejected = 0;
    double max_joint_rate = 0.0;
    for (int i = 0; i < 900; ++i) {
        msd_step_info info;
        CHECK_STATUS(msd_step(&m, &s, &loads, 0.1, &o, &w, &info), MSD_OK);
        rejected += info.rejected;
        msd_rates v;
        CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
        for (int k = 0; k < ARM_N; ++k) {
            max_joint_rate = fmax(max_joint_rate, fabs(v.thetadot[k]));
        }
    }
    const double err = max_abs_error(&s, target, ARM_N);
    printf("  %d stages (%d rejected sub-steps): max |u| %.6g N m (limit %.3g), max |w_c| "
           "%.6g rad/s, max joint rate %.4g rad/s (limit %.3g), error at 90 s %.3g rad\n",
           p.stages, rejected, p.max_u, u_max, p.max_rate_cmd, max_joint_rate, rate_max, err);
    CHECK(p.stages > 900 * 6);
    CHECK(p.added_ok);
    CHECK(p.max_u <= u_max);
    CHECK(p.max_rate_cmd <= rate_max);
    CHECK(p.max_rate_d <= rate_max);
    CHECK(p.torque_saturated && p.rate_limited);
    CHECK(max_joint_rate <= 1.5 * rate_max);
    CHECK(err < 1e-3);
}

/* Individual move: joint 3 moves 0.5 rad (rate 0.05 rad/s, accel 0.01 rad/s^2) while the
 * others regulate (wn = 0.5 rad/s, zeta = 0.9): the moved joint tracks its reference within
 * 1e-2 rad and ends on the target; the others stay within 0.03 rad (6 % of the move): the law
 * ignores the coupling through the free base and the chain, so the moved joint's reaction
 * acts on them as a disturbance of order (coupling) accel_max / wn^2. */
static void individual_move_leaves_other_joints_regulating(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    const double theta0[ARM_N] = {s.theta[0], s.theta[1], s.theta[2],
                                  s.theta[3], s.theta[4], s.theta[5]};
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, INFINITY, 0.05, 0.01), MSD_OK);
    const int j = 2;
    const double target = theta0[j] + 0.5;
    CHECK_STATUS(msd_control_set_point(&ctrl, j + 1, target, 1.0, MSD_CONTROL_MOVE), MSD_OK);
    double t_end = 0.0;
    CHECK_STATUS(msd_control_end_time(&ctrl, MSD_CONTROL_ALL, &t_end), MSD_OK);
    CHECK_CLOSE(t_end, 1.0 + 15.0, 1e-12, 1.0); /* 0.5 rad: 5 s ramp, 5 s cruise, 5 s ramp */
    msd_loads loads = control_loads(&ctrl);
    double others = 0.0, track = 0.0;
    const double dt = 0.02;
    for (int i = 0; i < (int)((t_end + 20.0) / dt); ++i) {
        CHECK_STATUS(msd_step(&m, &s, &loads, dt, NULL, &w, NULL), MSD_OK);
        double p[MSD_MAX_LINKS];
        CHECK_STATUS(msd_control_reference(&ctrl, s.t, p, NULL, NULL), MSD_OK);
        track = fmax(track, fabs(s.theta[j] - p[j]));
        for (int k = 0; k < ARM_N; ++k) {
            if (k != j) {
                others = fmax(others, fabs(s.theta[k] - theta0[k]));
            }
        }
    }
    printf("  moved joint: max tracking error %.3g rad over a 0.5 rad move; other joints: max "
           "deviation %.3g rad; moved joint's error 20 s after the move %.3g rad\n",
           track, others, fabs(s.theta[j] - target));
    CHECK(track < 1e-2);
    CHECK(others < 0.03);
    CHECK(fabs(s.theta[j] - target) < 1e-3);
}

/* Script: three points (move, step, move) at 0, 60 and 120 s. Before each point's time the
 * reference is still on the previous set point; the joints reach each set point (1e-3 rad)
 * before the next point takes effect and hold it until then. */
static void script_reaches_set_points_in_order_at_their_times(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, INFINITY, 0.05, 0.02), MSD_OK);
    double theta0[MSD_MAX_LINKS];
    memcpy(theta0, s.theta, sizeof(theta0));
    msd_control_point pts[3];
    memset(pts, 0, sizeof(pts));
    const int kind[3] = {MSD_CONTROL_MOVE, MSD_CONTROL_STEP, MSD_CONTROL_MOVE};
    tu_rng r = {31};
    for (int i = 0; i < 3; ++i) {
        pts[i].t = 60.0 * i;
        pts[i].transition = (msd_control_transition)kind[i];
        for (int k = 0; k < ARM_N; ++k) {
            pts[i].theta[k] = s.theta[k] + tu_uniform(&r, -0.4, 0.4);
        }
    }
    CHECK_STATUS(msd_control_set_script(&ctrl, pts, 3), MSD_OK);
    double t_end = 0.0;
    CHECK_STATUS(msd_control_end_time(&ctrl, MSD_CONTROL_ALL, &t_end), MSD_OK);
    CHECK(t_end > 120.0 && t_end < 140.0);
    msd_loads loads = control_loads(&ctrl);
    const double dt = 0.05;
    /* reached[seg]: the first time from which the error stays within 1e-3 rad to the end of
     * the segment (a joint that only passes through the band on an overshoot has not reached
     * it); held[seg]: the error at the end of the segment */
    double reached[3] = {-1.0, -1.0, -1.0}, held[3] = {0.0, 0.0, 0.0};
    int order_ok = 1;
    for (int i = 0; i < (int)(180.0 / dt + 0.5); ++i) {
        CHECK_STATUS(msd_step(&m, &s, &loads, dt, NULL, &w, NULL), MSD_OK);
        const int seg = s.t < 60.0 - 1e-9 ? 0 : (s.t < 120.0 - 1e-9 ? 1 : 2);
        const double err = max_abs_error(&s, pts[seg].theta, ARM_N);
        if (err > 1e-3) {
            reached[seg] = -1.0;
        } else if (reached[seg] < 0.0) {
            reached[seg] = s.t;
        }
        held[seg] = err;
        /* the reference lies between the previous and the current set point: it never runs
         * ahead to a later point */
        double p[MSD_MAX_LINKS];
        CHECK_STATUS(msd_control_reference(&ctrl, s.t, p, NULL, NULL), MSD_OK);
        for (int k = 0; k < ARM_N; ++k) {
            const double prev = seg > 0 ? pts[seg - 1].theta[k] : theta0[k];
            if (p[k] < fmin(prev, pts[seg].theta[k]) - 1e-12 ||
                p[k] > fmax(prev, pts[seg].theta[k]) + 1e-12) {
                order_ok = 0;
            }
        }
        if (fabs(s.t - 59.95) < 1e-6 || fabs(s.t - 119.95) < 1e-6 ||
            fabs(s.t - 179.95) < 1e-6) {
            /* just before the next point: the reference rests on this point's set point */
            for (int k = 0; k < ARM_N; ++k) {
                CHECK(p[k] == pts[seg].theta[k]);
            }
        }
    }
    printf("  set points reached (1e-3 rad, to stay) at %.2f s, %.2f s, %.2f s (points at 0, 60, "
           "120 s; moves end by %.2f s); errors at the ends of the segments %.3g, %.3g, %.3g rad\n",
           reached[0], reached[1], reached[2], t_end, held[0], held[1], held[2]);
    CHECK(order_ok);
    for (int i = 0; i < 3; ++i) {
        CHECK(reached[i] > pts[i].t && reached[i] < pts[i].t + 60.0);
        CHECK(held[i] <= 1e-3);
    }
}

/* Rate-limited trajectory: all joints move 0.6 rad (alternating signs) at 0.05 rad/s, 0.005
 * rad/s^2 with wn = 2 rad/s, zeta = 0.9; the reference obeys the limits and ends on the
 * targets; the joints follow it within 1e-2 rad. The error is set by the coupling the law
 * ignores: each joint feels the others' accelerations, about c accel_max / wn^2 with c ~ 5 on
 * this arm (measured: 0.124 rad at wn = 0.5 and 0.01 rad/s^2, 6.2e-3 rad here). */
static void trajectory_is_tracked_within_bound(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    const double rate_max = 0.05, accel_max = 0.005;
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 2.0, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, INFINITY, rate_max, accel_max),
                 MSD_OK);
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < ARM_N; ++k) {
        target[k] = s.theta[k] + ((k & 1) ? -0.6 : 0.6);
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_MOVE), MSD_OK);
    double t_end = 0.0;
    CHECK_STATUS(msd_control_end_time(&ctrl, MSD_CONTROL_ALL, &t_end), MSD_OK);
    CHECK_CLOSE(t_end, 22.0, 1e-12, 1.0); /* 10 s ramps (0.25 rad each), 2 s cruise */
    msd_loads loads = control_loads(&ctrl);
    double track = 0.0, max_v = 0.0, max_a = 0.0;
    const double dt = 0.02;
    for (int i = 0; i < (int)((t_end + 10.0) / dt + 0.5); ++i) {
        CHECK_STATUS(msd_step(&m, &s, &loads, dt, NULL, &w, NULL), MSD_OK);
        double p[MSD_MAX_LINKS], v[MSD_MAX_LINKS], a[MSD_MAX_LINKS];
        CHECK_STATUS(msd_control_reference(&ctrl, s.t, p, v, a), MSD_OK);
        for (int k = 0; k < ARM_N; ++k) {
            track = fmax(track, fabs(s.theta[k] - p[k]));
            max_v = fmax(max_v, fabs(v[k]));
            max_a = fmax(max_a, fabs(a[k]));
        }
    }
    printf("  0.6 rad moves of 6 joints in %.1f s: max |thetadot_d| %.4g, max |thetaddot_d| "
           "%.4g, max tracking error %.3g rad, error 10 s after %.3g rad\n",
           t_end, max_v, max_a, track, max_abs_error(&s, target, ARM_N));
    CHECK(max_v <= rate_max * (1.0 + 1e-12));
    CHECK(max_a <= accel_max);
    CHECK(track < 1e-2);
    CHECK(max_abs_error(&s, target, ARM_N) < 1e-4);
}

/* Joint torques are internal: with the base drifting and tumbling, a 60 s manoeuvre keeps the
 * inertial linear and angular momentum to integration accuracy while the joints move. (The
 * joints end within 1e-2 rad, not closer: the tumbling base, |w| = 0.024 rad/s, loads them
 * with centrifugal terms the law does not model, and a PD law keeps a steady error of about
 * |w|^2 / K_theta = 2.3e-3 rad against them.) */
static void control_torques_keep_inertial_momentum(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    msd_rates drift;
    memset(&drift, 0, sizeof(drift));
    const double vb[3] = {0.1, -0.05, 0.02}, wb[3] = {0.01, 0.02, -0.01};
    memcpy(drift.v_base, vb, sizeof(vb));
    memcpy(drift.w_base, wb, sizeof(wb));
    arm_system(ARM_SEED, ARM_N, &drift, &m, &s);
    const msd_state s0 = s;
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 20.0, 0.05, 0.02), MSD_OK);
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < ARM_N; ++k) {
        target[k] = s.theta[k] + ((k % 3) - 1) * 0.5 + 0.2;
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_MOVE), MSD_OK);
    double p0[3], h0[3], p1[3], h1[3];
    CHECK_STATUS(msd_momentum_inertial(&m, &s, p0, h0), MSD_OK);
    msd_loads loads = control_loads(&ctrl);
    double dmax = 0.0, scale = 0.0;
    for (int i = 0; i < 3; ++i) {
        scale = fmax(scale, fmax(fabs(p0[i]), fabs(h0[i])));
    }
    for (int i = 0; i < 3000; ++i) {
        CHECK_STATUS(msd_step(&m, &s, &loads, 0.02, NULL, &w, NULL), MSD_OK);
        CHECK_STATUS(msd_momentum_inertial(&m, &s, p1, h1), MSD_OK);
        for (int j = 0; j < 3; ++j) {
            dmax = fmax(dmax, fmax(fabs(p1[j] - p0[j]), fabs(h1[j] - h0[j])));
        }
    }
    double travel = 0.0;
    for (int k = 0; k < ARM_N; ++k) {
        travel = fmax(travel, fabs(s.theta[k] - s0.theta[k]));
    }
    printf("  60 s manoeuvre (joints moved up to %.3g rad): max momentum change %.3g "
           "(|p|, |h| up to %.3g), joint error at the end %.3g rad\n",
           travel, dmax, scale, max_abs_error(&s, target, ARM_N));
    CHECK(dmax <= 1e-10 * scale);
    CHECK(travel > 0.6);
    CHECK(max_abs_error(&s, target, ARM_N) < 1e-2);
}

/* ---- modes and chaining ---- */

typedef struct chain_data {
    int calls;
    int fail;
} chain_data;

static int chained(const msd_model *m, const msd_state *s, const msd_rates *r,
                   const double *Ja, msd_loads *l, void *user)
{
    (void)Ja;
    (void)s;
    (void)r;
    chain_data *c = (chain_data *)user;
    ++c->calls;
    l->u[m->n - 1] += 1.0; /* a constant extra motor torque */
    return c->fail;
}

/* A chained callback runs after the controller at every stage and its loads count; its
 * failure aborts the step (MSD_ERR_CALLBACK, state untouched); a disabled joint gets no
 * torque while its reference runs; a controller failure inside a step is recorded. */
static void chained_callback_and_disabled_joints(void)
{
    msd_model m;
    msd_state s;
    msd_work w;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < ARM_N; ++k) {
        target[k] = s.theta[k] + 0.1;
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, 0.0, MSD_CONTROL_STEP), MSD_OK);
    CHECK_STATUS(msd_control_enable(&ctrl, 2, 0), MSD_OK);
    chain_data cd = {0, 0};
    CHECK_STATUS(msd_control_set_chain(&ctrl, chained, &cd), MSD_OK);
    msd_loads loads = control_loads(&ctrl);
    loads.u[0] = 0.25; /* a constant motor torque: the controller adds to it */
    CHECK_STATUS(msd_step(&m, &s, &loads, 0.05, NULL, &w, NULL), MSD_OK);
    CHECK(cd.calls == 4);
    CHECK(ctrl.u_last[1] == 0.0 && ctrl.u_last[0] != 0.0);
    msd_loads applied;
    CHECK_STATUS(msd_work_loads(&m, &w, &applied), MSD_OK);
    CHECK(applied.u[1] == 0.0);
    CHECK(applied.u[0] == 0.25 + ctrl.u_last[0]);
    CHECK(applied.u[ARM_N - 1] == ctrl.u_last[ARM_N - 1] + 1.0);
    CHECK(ctrl.theta_d_last[1] == target[1]);
    CHECK(ctrl.callback_status == MSD_OK);
    cd.fail = 7;
    const msd_state before = s;
    CHECK_STATUS(msd_step(&m, &s, &loads, 0.05, NULL, &w, NULL), MSD_ERR_CALLBACK);
    CHECK(memcmp(&before, &s, sizeof(s)) == 0);
    CHECK(ctrl.callback_status == MSD_ERR_CALLBACK);
    CHECK_STATUS(msd_control_set_chain(&ctrl, NULL, &cd), MSD_OK);
    CHECK(ctrl.chain == NULL && ctrl.chain_user == NULL);
    /* a controller made for another model: the step fails and says why */
    msd_model m2;
    msd_state s2;
    arm_system(ARM_SEED, ARM_N - 1, NULL, &m2, &s2);
    CHECK_STATUS(msd_step(&m2, &s2, &loads, 0.05, NULL, &w, NULL), MSD_ERR_CALLBACK);
    CHECK(ctrl.callback_status == MSD_ERR_MODEL);
    /* re-enabled: torque again */
    CHECK_STATUS(msd_control_enable(&ctrl, MSD_CONTROL_ALL, 1), MSD_OK);
    CHECK_STATUS(msd_step(&m, &s, &loads, 0.05, NULL, &w, NULL), MSD_OK);
    CHECK(ctrl.u_last[1] != 0.0);
    /* a model without links: the controller is valid and does nothing */
    msd_model m0;
    msd_state s0;
    arm_system(ARM_SEED, 0, NULL, &m0, &s0);
    CHECK_STATUS(msd_control_init(&ctrl, &m0, NULL), MSD_OK);
    msd_loads l0 = control_loads(&ctrl);
    CHECK_STATUS(msd_step(&m0, &s0, &l0, 0.05, NULL, &w, NULL), MSD_OK);
    CHECK(ctrl.has_last == 1);
    msd_rates v0;
    CHECK_STATUS(msd_rates_get(&m0, &s0, NULL, &v0), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m0, &s0, &v0, NULL), MSD_OK); /* no joints, no u */
}

/* msd_control_torques is a pure function of its arguments: after a step has recorded its
 * diagnostics (*_last) through the callback, torques at another state and time leave every byte
 * of the controller as it was (the diagnostics of the run, the callback's workspace), and are
 * the torques the callback computes at that state. */
static void torques_leave_the_controller_untouched(void)
{
    msd_model m;
    msd_state s;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    double target[MSD_MAX_LINKS];
    for (int k = 0; k < ARM_N; ++k) {
        target[k] = s.theta[k] + 0.4;
    }
    CHECK_STATUS(msd_control_set_points(&ctrl, target, s.t, MSD_CONTROL_MOVE), MSD_OK);
    msd_loads loads = control_loads(&ctrl);
    msd_work w;
    for (int i = 0; i < 10; ++i) {
        CHECK_STATUS(msd_step(&m, &s, &loads, 0.1, NULL, &w, NULL), MSD_OK);
    }
    CHECK(ctrl.has_last == 1 && ctrl.u_last[0] != 0.0);
    /* another state: 3 s later, other angles and rates */
    msd_state s2 = s;
    s2.t += 3.0;
    for (int k = 0; k < ARM_N; ++k) {
        s2.theta[k] += 0.05 * (k + 1);
    }
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s2, NULL, &v), MSD_OK);
    v.thetadot[1] += 0.02;
    double u[MSD_MAX_LINKS];
    memcpy(&snap, &ctrl, sizeof(ctrl));
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s2, &v, u), MSD_OK);
    CHECK_MSG(memcmp(&snap, &ctrl, sizeof(ctrl)) == 0, "msd_control_torques changed it");
    CHECK(ctrl.t_last == s.t); /* still the step's last stage time, not s2's */
    record_via_callback(&ctrl, &m, &s2, &v, u);
    CHECK(ctrl.t_last == s2.t && memcmp(ctrl.u_last, u, ARM_N * sizeof(double)) == 0);
    /* a const controller is accepted */
    const msd_control *cc = &ctrl;
    double u2[MSD_MAX_LINKS];
    CHECK_STATUS(msd_control_torques(cc, &m, &s2, &v, u2), MSD_OK);
    CHECK(memcmp(u, u2, ARM_N * sizeof(double)) == 0);
}

/* ---- bad input ---- */

/* every call leaves the controller bit for bit as it was, and the output untouched */
#define EXPECT_UNCHANGED(expr, want)                                                           \
    do {                                                                                       \
        memcpy(&snap, &ctrl, sizeof(ctrl));                                                    \
        CHECK_STATUS((expr), (want));                                                          \
        CHECK_MSG(memcmp(&snap, &ctrl, sizeof(ctrl)) == 0, "%s changed the controller", #expr); \
    } while (0)

static void bad_input_gives_specific_status_and_changes_nothing(void)
{
    msd_model m;
    msd_state s;
    arm_system(ARM_SEED, ARM_N, NULL, &m, &s);
    msd_rates v;
    CHECK_STATUS(msd_rates_get(&m, &s, NULL, &v), MSD_OK);
    CHECK_STATUS(msd_control_init(&ctrl, &m, &s), MSD_OK);
    CHECK_STATUS(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9), MSD_OK);
    double u[MSD_MAX_LINKS] = {0.0}, u_copy[MSD_MAX_LINKS];
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s, &v, u), MSD_OK);
    const double nan = NAN, inf = INFINITY;
    double th[MSD_MAX_LINKS];
    memcpy(th, s.theta, sizeof(th));

    /* NULL pointers */
    CHECK_STATUS(msd_control_init(NULL, &m, &s), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_init(&ctrl, NULL, &s), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_gains(NULL, 1, 1.0, 1.0), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_natural(NULL, 1, 1.0, 1.0), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_limits(NULL, 1, 1.0, 1.0, 1.0), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_enable(NULL, 1, 1), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_chain(NULL, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_point(NULL, 1, 0.0, 0.0, MSD_CONTROL_STEP), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_set_points(NULL, th, 0.0, MSD_CONTROL_STEP), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_set_points(&ctrl, NULL, 0.0, MSD_CONTROL_STEP), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, NULL, 1), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_reference(NULL, 0.0, th, NULL, NULL), MSD_ERR_NULL);
    double t_end = 123.0;
    EXPECT_UNCHANGED(msd_control_end_time(&ctrl, 1, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_control_end_time(NULL, 1, &t_end), MSD_ERR_NULL);
    CHECK(t_end == 123.0);
    memcpy(u_copy, u, sizeof(u));
    CHECK_STATUS(msd_control_torques(NULL, &m, &s, &v, u), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, NULL, &s, &v, u), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, NULL, &v, u), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, &s, NULL, u), MSD_ERR_NULL);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, &s, &v, NULL), MSD_ERR_NULL);
    CHECK(memcmp(u, u_copy, sizeof(u)) == 0);
    msd_loads loads = control_loads(&ctrl);
    CHECK(msd_control_load_callback(&m, &s, &v, NULL, &loads, NULL) == (int)MSD_ERR_NULL);
    CHECK(msd_control_load_callback(&m, &s, &v, NULL, NULL, &ctrl) == (int)MSD_ERR_NULL);

    /* uninitialised controller, model not built, model of another size */
    static msd_control blank;
    memset(&blank, 0, sizeof(blank));
    CHECK_STATUS(msd_control_set_gains(&blank, 1, 1.0, 1.0), MSD_ERR_MODEL);
    CHECK_STATUS(msd_control_torques(&blank, &m, &s, &v, u), MSD_ERR_MODEL);
    msd_model bad_model = m;
    bad_model.magic = 0;
    EXPECT_UNCHANGED(msd_control_init(&ctrl, &bad_model, &s), MSD_ERR_MODEL);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &bad_model, &s, &v, u), MSD_ERR_MODEL);
    msd_model m5;
    msd_state s5;
    arm_system(ARM_SEED, ARM_N - 1, NULL, &m5, &s5);
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m5, &s5, &v, u), MSD_ERR_MODEL);
    CHECK(memcmp(u, u_copy, sizeof(u)) == 0);

    /* joint index out of range */
    const int bad_joints[4] = {-1, ARM_N + 1, MSD_MAX_LINKS + 1, -1000};
    for (int i = 0; i < 4; ++i) {
        const int j = bad_joints[i];
        EXPECT_UNCHANGED(msd_control_set_gains(&ctrl, j, 1.0, 1.0), MSD_ERR_LINK_COUNT);
        EXPECT_UNCHANGED(msd_control_set_natural(&ctrl, j, 1.0, 1.0), MSD_ERR_LINK_COUNT);
        EXPECT_UNCHANGED(msd_control_set_limits(&ctrl, j, 1.0, 1.0, 1.0), MSD_ERR_LINK_COUNT);
        EXPECT_UNCHANGED(msd_control_enable(&ctrl, j, 0), MSD_ERR_LINK_COUNT);
        EXPECT_UNCHANGED(msd_control_set_point(&ctrl, j, 0.0, 0.0, MSD_CONTROL_STEP),
                         MSD_ERR_LINK_COUNT);
        EXPECT_UNCHANGED(msd_control_end_time(&ctrl, j, &t_end), MSD_ERR_LINK_COUNT);
    }
    /* MSD_CONTROL_ALL is not a joint for a single set point */
    EXPECT_UNCHANGED(msd_control_set_point(&ctrl, MSD_CONTROL_ALL, 0.0, 0.0, MSD_CONTROL_STEP),
                     MSD_ERR_LINK_COUNT);
    CHECK(t_end == 123.0);

    /* negative gains and limits, zero limits, unknown options */
    EXPECT_UNCHANGED(msd_control_set_gains(&ctrl, 1, -1.0, 1.0), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_gains(&ctrl, MSD_CONTROL_ALL, 1.0, -1e-300),
                     MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_natural(&ctrl, 2, -0.5, 0.9), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_natural(&ctrl, 2, 0.5, -0.9), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_limits(&ctrl, 3, -1.0, 1.0, 1.0), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_limits(&ctrl, 3, 1.0, 0.0, 1.0), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_limits(&ctrl, 3, 1.0, 1.0, -inf), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_enable(&ctrl, 1, 2), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_point(&ctrl, 1, 0.0, 0.0, 2), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_points(&ctrl, th, 0.0, -1), MSD_ERR_OPTION);

    /* NaN and infinity */
    EXPECT_UNCHANGED(msd_control_set_gains(&ctrl, 1, nan, 1.0), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_gains(&ctrl, 1, 1.0, inf), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_natural(&ctrl, 1, nan, 0.9), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_natural(&ctrl, 1, 1e200, 0.9), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_limits(&ctrl, 1, nan, 1.0, 1.0), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_point(&ctrl, 1, nan, 0.0, MSD_CONTROL_MOVE),
                     MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_set_point(&ctrl, 1, 0.0, inf, MSD_CONTROL_MOVE),
                     MSD_ERR_NONFINITE);
    th[4] = nan;
    EXPECT_UNCHANGED(msd_control_set_points(&ctrl, th, 0.0, MSD_CONTROL_MOVE),
                     MSD_ERR_NONFINITE);
    th[4] = s.theta[4];
    EXPECT_UNCHANGED(msd_control_set_points(&ctrl, th, nan, MSD_CONTROL_MOVE),
                     MSD_ERR_NONFINITE);
    double ref[MSD_MAX_LINKS];
    memcpy(ref, th, sizeof(ref));
    EXPECT_UNCHANGED(msd_control_reference(&ctrl, nan, ref, NULL, NULL), MSD_ERR_NONFINITE);
    CHECK(memcmp(ref, th, sizeof(ref)) == 0);
    msd_state sn = s;
    sn.theta[2] = nan;
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, &sn, &v, u), MSD_ERR_NONFINITE);
    EXPECT_UNCHANGED(msd_control_init(&ctrl, &m, &sn), MSD_ERR_NONFINITE);
    msd_rates vn = v;
    vn.thetadot[5] = inf;
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, &s, &vn, u), MSD_ERR_NONFINITE);
    CHECK(memcmp(u, u_copy, sizeof(u)) == 0);
    /* a finite but absurd move whose duration overflows */
    CHECK_STATUS(msd_control_set_limits(&ctrl, 1, 1.0, 1e-10, inf), MSD_OK);
    EXPECT_UNCHANGED(msd_control_set_point(&ctrl, 1, 1e300, 0.0, MSD_CONTROL_MOVE),
                     MSD_ERR_NONFINITE);

    /* scripts: too many points, none, times not increasing, NaN in a point */
    static msd_control_point pts[MSD_CONTROL_MAX_POINTS + 1];
    memset(pts, 0, sizeof(pts));
    for (int i = 0; i <= MSD_CONTROL_MAX_POINTS; ++i) {
        pts[i].t = 1.0 + i;
        pts[i].transition = MSD_CONTROL_MOVE;
    }
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, MSD_CONTROL_MAX_POINTS + 1),
                     MSD_ERR_CAPACITY);
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 0), MSD_ERR_OPTION);
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, -3), MSD_ERR_OPTION);
    pts[7].t = pts[6].t;
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 10), MSD_ERR_OPTION);
    pts[7].t = 3.0;
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 10), MSD_ERR_OPTION);
    pts[7].t = 8.0;
    pts[9].transition = 5;
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 10), MSD_ERR_OPTION);
    pts[9].transition = MSD_CONTROL_STEP;
    pts[8].theta[ARM_N - 1] = nan;
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 10), MSD_ERR_NONFINITE);
    pts[8].theta[ARM_N - 1] = 0.0;
    pts[3].t = -inf;
    EXPECT_UNCHANGED(msd_control_set_script(&ctrl, pts, 10), MSD_ERR_NONFINITE);
    pts[3].t = 4.0;
    /* entries past n are not read */
    pts[2].theta[ARM_N] = nan;
    CHECK_STATUS(msd_control_set_script(&ctrl, pts, MSD_CONTROL_MAX_POINTS), MSD_OK);
    CHECK(ctrl.joint[0].segments == MSD_CONTROL_MAX_SEGMENTS);

    /* finite gains whose torque overflows (no torque limit): an error, nothing written */
    CHECK_STATUS(msd_control_set_gains(&ctrl, MSD_CONTROL_ALL, 1e308, 0.0), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, inf, inf, inf), MSD_OK);
    msd_state s_off = s;
    for (int k = 0; k < ARM_N; ++k) {
        s_off.theta[k] += 10.0; /* 10 rad from the set point */
    }
    memcpy(u_copy, u, sizeof(u));
    EXPECT_UNCHANGED(msd_control_torques(&ctrl, &m, &s_off, &v, u), MSD_ERR_NONFINITE);
    CHECK(memcmp(u, u_copy, sizeof(u)) == 0);
    msd_loads lo = control_loads(&ctrl);
    CHECK(msd_control_load_callback(&m, &s_off, &v, NULL, &lo, &ctrl) == (int)MSD_ERR_NONFINITE);
    CHECK(ctrl.callback_status == MSD_ERR_NONFINITE);
    /* valid extremes are accepted: zero gains, infinite limits */
    CHECK_STATUS(msd_control_set_gains(&ctrl, MSD_CONTROL_ALL, 0.0, 0.0), MSD_OK);
    CHECK_STATUS(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, inf, inf, inf), MSD_OK);
    CHECK_STATUS(msd_control_torques(&ctrl, &m, &s, &v, u), MSD_OK);
}

int main(void)
{
    RUN(law_matches_hand_computation_with_mass_matrix_diagonal);
    RUN(law_clips_commanded_rate_and_torque);
    RUN(reference_respects_limits_and_ends_on_target);
    RUN(reference_depends_only_on_time);
    RUN(regulator_reaches_and_holds_set_point);
    RUN(torque_and_rate_limits_hold_at_every_stage);
    RUN(individual_move_leaves_other_joints_regulating);
    RUN(script_reaches_set_points_in_order_at_their_times);
    RUN(trajectory_is_tracked_within_bound);
    RUN(control_torques_keep_inertial_momentum);
    RUN(chained_callback_and_disabled_joints);
    RUN(torques_leave_the_controller_untouched);
    RUN(bad_input_gives_specific_status_and_changes_nothing);
    return TU_RESULT();
}
