/*
 * msd_control.h - joint-space controller for msd (optional; include after or instead of msd.h).
 *
 * This header is the manual of the control part. Conventions are those of msd.h (SI units,
 * rad, joint k = 1..n is at array index k-1).
 *
 * THE LAW (paper Eqs. 44-45, docs/equations.md section 11). At every derivative evaluation
 * (every RK stage) the controller adds to the motor torque of each enabled joint n
 *     u_n = J^a_n [ thetaddot_d - K_theta,n (theta_n - theta_d) - K_w,n (thetadot_n - thetadot_d) ]
 * where J^a_n = a_n^T J_n a_n is the composite axial inertia of the bodies the joint moves
 * (its subtree: link n and its descendants) about joint n at the stage's joint angles
 * (msd_axial_inertias; time-varying), and theta_d, thetadot_d,
 * thetaddot_d are the joint's reference at the stage's time (see REFERENCE). Two limits apply:
 *  - commanded rate: the law is the rate form u = J^a [thetaddot_d + K_w (w_c - thetadot)]
 *    of the same expression, with the commanded rate w_c = thetadot_d - (K_theta/K_w) e,
 *    e = theta - theta_d. When |w_c| > rate_max, w_c is clipped to +-rate_max (velocity
 *    saturation, Khatib 1987): a large error then drives the joint at rate_max instead of a
 *    rate that grows with the error. thetadot_d itself is clipped to +-rate_max first. Inside
 *    the limit the paper's expression is evaluated as written (bit for bit). With K_w = 0
 *    there is no rate term and w_c = thetadot_d (clipped).
 *  - torque (force): u_n is clipped to +-u_max.
 * Angles are not wrapped: joints are unlimited and a set point 2 pi away is a full turn.
 * PRISMATIC JOINTS are force-controlled with their effective mass: J^a_n is then the mass of
 * the subtree (kg), u_n a force (N) along the slide, and theta, rates, set points and the
 * limits rate_max, accel_max are in m, m/s, m/s^2 (u_max in N) wherever this header says
 * rad, rad/s, rad/s^2 (N m); the gains K_theta (1/s^2), K_w (1/s) are the same.
 * LIMITS OF THE LAW (as in the paper): the scaling by J^a alone neglects the coupling between
 * joints and with the free base (off-diagonal terms of the mass matrix), the gyroscopic terms
 * of Eq. 44 (second order in the rates) and external disturbances. It relies on low joint
 * rates. With a free base the effective inertia of a joint is below J^a, so the closed loop is
 * stiffer than designed and, for zeta > 0.7, over-damped: for a joint weakly coupled to the
 * others the slowest error pole tends to K_theta/K_w = wn/(2 zeta), and an error e0 settles to
 * tol in about (2 zeta/wn) ln(e0/tol). Strong coupling can leave much slower modes: the
 * 7-joint models/free_floating_7dof.urdf at rest, wn = 0.8 rad/s, zeta = 0.9, has closed-loop
 * poles at -0.046, -0.051, -0.086 and -0.12 1/s against K_theta/K_w = 0.44 1/s (msd_linearize
 * with the controller as the load callback, its A's eigenvalues): check a design that way.
 * Measured on a 6-link random arm on a 1000 kg base (tests/unit/test_control.c), wn = 0.5 rad/s,
 * zeta = 0.9: every joint stepping at once overshoots 8 % (one joint alone: 0.003 %); a move
 * disturbs the other joints, and moves are tracked, to about 5 accel_max / wn^2; a tumbling
 * base leaves a steady error of about |w_base|^2 / K_theta (no integral action). A joint that
 * lags while its reference cruises at rate_max catches up only once the reference slows
 * (the commanded-rate clip). Joint torques are internal: they never change the system's
 * inertial momenta.
 *
 * REFERENCE. Each joint has a timeline of up to MSD_CONTROL_MAX_SEGMENTS segments, each
 * starting at a time t0 from the reference angle and rate the previous segment has at t0, and
 * ending at a target angle at rest. The reference is a closed-form function of the time (and
 * of the segments), never of the order of the evaluations, so every RK stage, rejected
 * adaptive sub-step or repeated call sees the same reference at the same t. A segment is
 *  - MSD_CONTROL_STEP: theta_d jumps to the target at t0, thetadot_d = thetaddot_d = 0
 *    (regulator: hold a set point);
 *  - MSD_CONTROL_MOVE: the time-optimal trapezoidal profile from the start angle and rate to
 *    the target at rest under the joint's rate_max and accel_max at the time the segment was
 *    made: accelerate at +-accel_max, cruise at rate_max (if reached), decelerate at
 *    accel_max to rest exactly on the target. thetadot_d is continuous and within
 *    +-rate_max (if the start rate is within it), thetaddot_d is piecewise constant within
 *    +-accel_max. accel_max = infinity gives a ramp at rate_max (rate steps), and with
 *    rate_max = infinity too the move is a step.
 * A command issued at time t (set point, move, script) replaces the joint's reference from t
 * on; before t the reference continues the segment that was active at t, so a command issued
 * at the current state time never changes the reference of the past. Changing gains or
 * limits affects the law at once and only the segments made afterwards.
 *
 * MODES. Per joint: enabled (the law applies) or disabled (no torque). What the joint does
 * follows from its timeline:
 *  - regulator: msd_control_set_points(..., MSD_CONTROL_STEP) holds every joint at a set
 *    point (msd_control_init holds the initial angles);
 *  - individual-joint move: msd_control_set_point(ctrl, k, target, t, MSD_CONTROL_MOVE) moves
 *    joint k while the other joints keep their own references (they regulate);
 *  - scripted sequence: msd_control_set_script: points (t_i, set point vector) applied in
 *    order, each a step or a move starting at t_i;
 *  - rate-limited trajectory: any MSD_CONTROL_MOVE segment (one joint, all, or scripted).
 *
 * USE IN A SIMULATION
 *     static msd_control ctrl;                    (about 80 kB with MSD_MAX_LINKS 16)
 *     msd_control_init(&ctrl, &model, &state);    holds the current angles, gains 0
 *     msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 0.9);
 *     msd_control_set_points(&ctrl, theta_d, state.t, MSD_CONTROL_MOVE);
 *     loads.callback = msd_control_load_callback; loads.user = &ctrl;
 *     msd_step(&model, &state, &loads, dt, NULL, &work, NULL);   ... ctrl.u_last for logs
 * A second user callback may be chained (msd_control_set_chain).
 *
 * THE LIBRARY RULES HOLD: no heap, no global mutable state, no recursion; every loop is
 * bounded by MSD_MAX_LINKS or MSD_CONTROL_MAX_SEGMENTS, so each call takes bounded time.
 * Every function returns an msd_status and, on error, leaves the controller and every output
 * untouched. A controller is used by one thread at a time while a step runs its callback (the
 * callback writes into it); msd_control_torques only reads it.
 * Status codes: MSD_ERR_NULL (a NULL pointer), MSD_ERR_MODEL (model not built, or controller
 * not initialised or initialised for a model with another n), MSD_ERR_LINK_COUNT (joint index
 * out of range), MSD_ERR_NONFINITE (NaN/Inf where a finite value is needed, or a non-finite
 * torque), MSD_ERR_OPTION (negative gain, limit not positive, unknown transition, script times
 * not strictly increasing), MSD_ERR_CAPACITY (more than MSD_CONTROL_MAX_POINTS script points),
 * MSD_ERR_ALIAS (the state given lies in the controller's own workspace ctrl->work,
 * which the callback uses when the evaluation in progress gives no J^a; see msd.h ALIASING).
 */
#ifndef MSD_CONTROL_H
#define MSD_CONTROL_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest number of points of a script (compile-time capacity; fixed, since it sizes the
 * structs below that the library and its users share). */
#define MSD_CONTROL_MAX_POINTS 32
/* Segments per joint timeline: the script's points plus the segment active before them. */
#define MSD_CONTROL_MAX_SEGMENTS (MSD_CONTROL_MAX_POINTS + 1)

/* Joint argument meaning "every joint" for the setters that accept it. */
#define MSD_CONTROL_ALL 0

/* How a new set point is reached (a segment's kind). */
typedef enum msd_control_transition {
    MSD_CONTROL_STEP = 0,  /* theta_d jumps to the set point (regulator) */
    MSD_CONTROL_MOVE = 1   /* trapezoidal profile under rate_max and accel_max */
} msd_control_transition;

/* Flags of msd_control.flags_last. */
#define MSD_CONTROL_TORQUE_SATURATED 1  /* |u| was clipped to u_max */
#define MSD_CONTROL_RATE_LIMITED 2      /* the commanded rate (or thetadot_d) hit rate_max */

/* One segment of a joint's reference (filled by the library; read-only). The move starts at
 * t0 from (p0, v0); along dir it accelerates at a1 for t1, cruises at v_peak for t2 and
 * decelerates at accel for t3 to rest on p1. */
typedef struct msd_control_segment {
    double t0;        /* start time, s */
    double p0, v0;    /* reference angle (rad) and rate (rad/s) at t0 */
    double p1;        /* target angle, rad */
    double dir;       /* +1 or -1: direction of the move */
    double v_start;   /* start rate along dir (dir v0), rad/s */
    double v_peak;    /* cruise rate along dir, >= 0, rad/s */
    double a1;        /* acceleration along dir during phase 1, rad/s^2 */
    double accel;     /* deceleration magnitude during phase 3, rad/s^2 */
    double t1, t2, t3; /* durations of the three phases, s (all 0 for a step) */
    double d1;        /* distance along dir covered in phase 1, rad */
} msd_control_segment;

/* Gains, limits and reference of one joint. */
typedef struct msd_control_joint {
    double k_theta;    /* proportional gain K_theta, 1/s^2 (>= 0) */
    double k_w;        /* rate gain K_w, 1/s (>= 0) */
    double u_max;      /* torque limit, N m (prismatic N) (> 0; INFINITY = none, default) */
    double rate_max;   /* commanded-rate and profile rate limit, rad/s (> 0; INFINITY default) */
    double accel_max;  /* profile acceleration limit, rad/s^2 (> 0; INFINITY default) */
    int enabled;       /* 1: the law applies (default); 0: no control torque */
    int segments;      /* segments in use, 1..MSD_CONTROL_MAX_SEGMENTS */
    msd_control_segment seg[MSD_CONTROL_MAX_SEGMENTS]; /* timeline, t0 non-decreasing */
} msd_control_joint;

/* One point of a script: from time t, every joint goes to theta[k-1]. */
typedef struct msd_control_point {
    double t;                      /* time the point takes effect, s */
    double theta[MSD_MAX_LINKS];   /* set point of joint k at index k-1 (n entries), rad */
    msd_control_transition transition; /* how the joints go there */
} msd_control_point;

/* The controller. User-allocated (static storage is fine); set up with msd_control_init,
 * change only with the functions below; the *_last fields may be read for logging. */
typedef struct msd_control {
    unsigned int magic;                 /* set by msd_control_init */
    int n;                              /* number of joints of the model it was made for */
    msd_control_joint joint[MSD_MAX_LINKS]; /* joint k at index k-1 */
    msd_load_fn chain;                  /* optional second callback (msd_control_set_chain) */
    void *chain_user;                   /* passed to chain */
    msd_status callback_status;         /* status of the last msd_control_load_callback
                                           (MSD_OK, or why it made the step fail) */
    /* the last successful msd_control_load_callback evaluation (msd_control_torques does not
     * write them) */
    int has_last;                       /* 0 until the first evaluation */
    double t_last;                      /* its state time, s */
    double u_last[MSD_MAX_LINKS];       /* control torques, N m (prismatic: forces, N) */
    double theta_d_last[MSD_MAX_LINKS]; /* reference angle, rad */
    double thetadot_d_last[MSD_MAX_LINKS];  /* reference rate (after the clip), rad/s */
    double thetaddot_d_last[MSD_MAX_LINKS]; /* reference acceleration, rad/s^2 */
    double rate_cmd_last[MSD_MAX_LINKS];    /* commanded rate w_c (after the clip), rad/s */
    double Ja_last[MSD_MAX_LINKS];      /* composite axial inertias used, kg m^2 (prismatic:
                                           subtree masses, kg) */
    int flags_last[MSD_MAX_LINKS];      /* MSD_CONTROL_TORQUE_SATURATED | _RATE_LIMITED */
    msd_work work;                      /* the callback's scratch for msd_axial_inertias (contents
                                           unspecified) */
} msd_control;

/* Initialise for a model: every joint enabled, gains 0 (no torque until set), no limits,
 * holding the state's joint angles from state->t (state may be NULL: hold 0 rad from t = 0).
 * No chained callback. */
msd_status msd_control_init(msd_control *ctrl, const msd_model *model, const msd_state *state);

/* Gains of joint k (1..n, or MSD_CONTROL_ALL): K_theta (1/s^2) and K_w (1/s), both >= 0. */
msd_status msd_control_set_gains(msd_control *ctrl, int joint, double k_theta, double k_w);
/* Gains from a natural frequency wn (rad/s, >= 0) and damping ratio zeta (>= 0) of the
 * designed error dynamics: K_theta = wn^2, K_w = 2 zeta wn. */
msd_status msd_control_set_natural(msd_control *ctrl, int joint, double wn, double zeta);
/* Limits of joint k (1..n, or MSD_CONTROL_ALL): torque u_max (N m), rate_max (rad/s),
 * accel_max (rad/s^2); each > 0, INFINITY for none. */
msd_status msd_control_set_limits(msd_control *ctrl, int joint, double u_max, double rate_max,
                                  double accel_max);
/* Enable (1) or disable (0) the law on joint k (1..n, or MSD_CONTROL_ALL). A disabled joint's
 * reference still runs; it gets no torque. */
msd_status msd_control_enable(msd_control *ctrl, int joint, int enabled);
/* Chain a second load callback, called after the controller's with the same arguments and
 * its own user pointer (fn NULL: none). Its non-zero return aborts the evaluation. */
msd_status msd_control_set_chain(msd_control *ctrl, msd_load_fn fn, void *user);

/* Joint k (1..n) goes to theta_d (rad) from time t (s), by a step or a move; the other joints
 * are not affected. */
msd_status msd_control_set_point(msd_control *ctrl, int joint, double theta_d, double t,
                                 int transition);
/* Every joint goes to theta_d[k-1] (n entries, rad) from time t (s), by a step or a move. */
msd_status msd_control_set_points(msd_control *ctrl, const double *theta_d, double t,
                                  int transition);
/* A scripted sequence for every joint: count points (1..MSD_CONTROL_MAX_POINTS, else
 * MSD_ERR_CAPACITY) with finite, strictly increasing times. Point i takes effect at its t from
 * the reference of point i-1 at that time (a move not finished by then is retargeted). */
msd_status msd_control_set_script(msd_control *ctrl, const msd_control_point *points,
                                  int count);

/* The reference of every joint at time t: angle (rad), rate (rad/s) and acceleration
 * (rad/s^2), n entries each, before the law's rate clip. Any output may be NULL. */
msd_status msd_control_reference(const msd_control *ctrl, double t, double *theta_d,
                                 double *thetadot_d, double *thetaddot_d);
/* The time (s) from which joint k (1..n, or MSD_CONTROL_ALL for the latest over all joints)
 * is at rest on its final set point: the end of the last segment. */
msd_status msd_control_end_time(const msd_control *ctrl, int joint, double *t_end);

/* The control torques at a state and its rates (from msd_rates_get, or those given to a load
 * callback): n entries into u_out (N m, prismatic N; 0 for disabled joints). Uses the
 * state's t and theta
 * (J^a from them, in a local workspace on the stack) and the rates' thetadot only. A pure
 * function of its arguments: the controller is not written (its *_last fields keep what the
 * last msd_control_load_callback recorded), so it may be called for any state, e.g. to log or
 * to predict, without disturbing the diagnostics of the run. */
msd_status msd_control_torques(const msd_control *ctrl, const msd_model *model,
                               const msd_state *state, const msd_rates *rates, double *u_out);

/* An msd_load_fn (user = the msd_control): adds msd_control_torques to loads->u (scaled by the
 * evaluation's Ja when given, else by J^a formed from the state), then calls the chained
 * callback if any (with the same Ja). Returns 0, the chained callback's non-zero value, or the
 * msd_status of a failure (any of which makes the step return MSD_ERR_CALLBACK). */
int msd_control_load_callback(const msd_model *model, const msd_state *state,
                              const msd_rates *rates, const double *Ja, msd_loads *loads,
                              void *user);

#ifdef __cplusplus
}
#endif
#endif /* MSD_CONTROL_H */
