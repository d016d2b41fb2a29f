/* scenario.h - the msd-sim scenario file: a small line-oriented text format. This comment is
 * its reference; msd-sim --help-scenario prints the same text (scenario_help, scenario.c).
 *
 *   # a comment; blank lines are ignored; keywords are case-sensitive; numbers are decimal
 *   # (no hexadecimal, no nan; "inf" only where said)
 *   position X Y Z                    initial base-origin position, inertial, m
 *   attitude W X Y Z                  initial attitude, inertial <- base (normalised at its
 *                                     line, without overflow; all zero: an error there)
 *   velocity VX VY VZ                 initial base-origin velocity, base frame, m/s
 *   angular_velocity WX WY WZ         initial base angular velocity, base frame, rad/s
 *   theta T1 .. Tn                    initial joint positions (n values): rad for a revolute
 *                                     joint, m for a prismatic one
 *   thetadot D1 .. Dn                 initial joint rates, rad/s (prismatic: m/s)
 *   form paper|orbit                  momentum states (msd_form); default paper
 *   rates auto|cholesky|articulated   rate recovery (msd_rates_method); default auto
 *   control natural WN ZETA [JOINT]   joint controller gains (all joints, or one joint)
 *   control limits UMAX RATEMAX ACCELMAX [JOINT]   limits (inf allowed: no limit); UMAX N m,
 *                                     RATEMAX rad/s, ACCELMAX rad/s^2 (prismatic: N, m/s,
 *                                     m/s^2)
 *   control point T step|move A1 .. An             a scripted set point from time T (n joint
 *                                     positions, rad or m)
 *   force BODY T0 T1 PX PY PZ FX FY FZ  a force on a body at point P (body frame, from the
 *                                     body origin) with components F (body frame), N,
 *                                     applied for T0 <= t < T1 (T0 may be -inf, T1 inf)
 *   couple BODY T0 T1 CX CY CZ        a couple on a body (body frame), N m, T0 <= t < T1
 *
 * Orbit and gravity (msd_gravity.h; the central body's centre is the inertial origin, its
 * pole the inertial z axis):
 *   gravity point|j2 [MU [RADIUS [J2]]]  a central gravity field on every body (force at its
 *                                     centre of mass and gravity-gradient couple): a point
 *                                     mass, or with the J2 term; MU m^3/s^2, RADIUS m (default
 *                                     the Earth's: 3.986004418e14, 6378137, J2 1.08262668e-3)
 *   orbit sma|altitude A E I NODE ARG NU  the base origin's initial inertial position and
 *                                     velocity on a Kepler orbit of the field's MU (default
 *                                     the Earth's): semi-major axis A, m (altitude: A is
 *                                     RADIUS + the altitude); eccentricity 0 <= E < 1 (0:
 *                                     circular); inclination, node (right ascension of the
 *                                     ascending node), argument of periapsis and true anomaly,
 *                                     deg. "position" and "velocity" are then added to the
 *                                     orbit's (inertial position; base-frame velocity)
 *   attitude_lvlh W X Y Z             initial attitude in the local-vertical frame, LVLH <-
 *                                     base (needs orbit): LVLH z to the centre (nadir), y
 *                                     along -(r x v) (minus the orbit normal), x completing
 *                                     (along v on a circular orbit); angular_velocity is then
 *                                     relative to the LVLH frame (zero: turning with it at
 *                                     |r x v| / r^2)
 * Reaction wheels (msd_model_add_wheel; at most MSD_MAX_WHEELS, numbered 1.. in order):
 *   wheel AX AY AZ INERTIA FRICTION [SPEED]  a wheel on the base: spin axis (base frame,
 *                                     normalised), axial inertia kg m^2 (> 0; the base's own
 *                                     inertia must already hold its transverse part), viscous
 *                                     friction N m s (>= 0), initial speed relative to the
 *                                     base rad/s (default 0)
 *   wheel_torque WHEEL T0 T1 U        a motor torque U (N m) on a wheel for T0 <= t < T1
 *                                     (the base feels -U about the axis)
 *   wheel_hold KP KD                  the wheels hold the initial inertial attitude q0 (also
 *                                     after attitude_lvlh: it does not follow the local
 *                                     vertical): base torque tau = -KP e - KD w (e = 2
 *                                     sign(qw) vec(q0* q), w the base rate, base frame), each
 *                                     wheel's motor torque -a_i . tau added (N m/rad, N m s)
 * Timed events (applied between steps, at the first step boundary t >= T - 1e-6 dt, in the
 * order of their times, lines in order for equal times):
 *   capture T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ PX PY PZ VX VY VZ WX WY WZ
 *                                     a free rigid body is attached to BODY (msd_capture): mass
 *                                     M kg, centre of mass C (BODY's frame, from its origin, m),
 *                                     inertia J about its centre of mass in BODY's axes
 *                                     (kg m^2; JXY JXZ JYZ the matrix's off-diagonal entries,
 *                                     as URDF's ixy ixz iyz); its centre of mass moves with the
 *                                     velocity of BODY's point P (body frame) plus V, its
 *                                     angular velocity is BODY's plus W (V, W inertial
 *                                     components, m/s, rad/s)
 *   release T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ  the part of BODY with these mass
 *                                     properties (as capture's) separates with its own velocity
 *                                     and leaves the simulation (msd_release); BODY keeps the
 *                                     rest (mass, first and second moments subtracted)
 *   mass_change T DURATION BODY RATE [keep_rates|keep_momenta]  fuel use: BODY's mass falls
 *                                     by RATE kg/s from T for DURATION s (msd_change_body at
 *                                     each step boundary, to the mass of that time; centre of
 *                                     mass kept, inertia scaled with the mass); keep_rates
 *                                     (default): the fuel leaves with the body's velocity,
 *                                     the momenta drop by its own; keep_momenta: the momentum
 *                                     states are kept (an impulse-free internal change)
 * An event that the library refuses when it happens (a merged or remaining body that is not
 * physical, a mass used up) stops the run: exit 1, one line naming the event's line.
 *
 * BODY and JOINT: an index or a name. Bodies are 0 (the base) .. n, joints (and the links they
 * move) 1 .. n, in the model's order (a tree: every link after its parent body; the URDF
 * loader's LINK ORDER, msd_urdf.h); the n values of theta, thetadot and control point are in
 * that order. A token [+-]digits is an index (out of range: an error); any other token is a
 * name, resolved against the loaded model: a BODY is a link name (msd_body.name: the URDF
 * <link name> of the base or of a moving link; a link fixed to another by a fixed joint is
 * merged into it and has no name of its own), a JOINT a joint name (msd_link.joint_name: the
 * URDF <joint name> of a moving joint). A name that no body (joint) has, or that two have, is
 * an error at its line.
 *
 * The controller is active when any "control" line is given; it holds the initial positions
 * until the first point. Loads are evaluated at every RK stage at the stage's time, in this
 * order: gravity, forces and couples, wheel torques (scripted, then wheel_hold), the joint
 * controller. Capacities: lines up to 1023 characters; 64 force and couple lines
 * (SCENARIO_MAX_LOADS); 32 control points (MSD_CONTROL_MAX_POINTS); 64 wheel_torque lines;
 * 16 events (SCENARIO_MAX_EVENTS).
 */
#ifndef MSD_SIM_SCENARIO_H
#define MSD_SIM_SCENARIO_H

#include "msd.h"
#include "msd_control.h"

#include <stddef.h>

#define SCENARIO_MAX_LOADS 64

/* A force (couple == 0) or couple (couple == 1) on a body during [t0, t1). */
typedef struct scenario_load {
    int body;
    int couple;
    double t0, t1;
    double point[3];
    double vec[3];
} scenario_load;

#define SCENARIO_MAX_WHEEL_TORQUES 64
#define SCENARIO_MAX_EVENTS 16

/* A scripted wheel motor torque on wheel `wheel` (0-based) during [t0, t1). */
typedef struct scenario_wheel_torque {
    int wheel;
    double t0, t1, u;
} scenario_wheel_torque;

typedef enum scenario_event_kind {
    SCENARIO_CAPTURE = 1,
    SCENARIO_RELEASE = 2,
    SCENARIO_MASS_CHANGE = 3
} scenario_event_kind;

/* A timed event (its line in the scenario file for messages). */
typedef struct scenario_event {
    int kind;                /* scenario_event_kind */
    int line;
    int body;
    double t;                /* s */
    msd_body props;          /* capture: the target; release: the part */
    double point[3];         /* capture: BODY's point whose velocity V is relative to */
    double v[3], w[3];       /* capture: relative velocities, inertial */
    double duration, rate;   /* mass_change */
    int keep_momenta;        /* mass_change: 1 keep_momenta, 0 keep_rates */
} scenario_event;

typedef struct scenario {
    double position[3], attitude[4], velocity[3], angular_velocity[3];
    double theta[MSD_MAX_LINKS], thetadot[MSD_MAX_LINKS];
    int form;                          /* msd_form */
    int rates_method;                  /* msd_rates_method */
    int control;                       /* 1 when any control line was given */
    int natural_set[MSD_MAX_LINKS + 1]; /* per joint (index 0: all) */
    double wn[MSD_MAX_LINKS + 1], zeta[MSD_MAX_LINKS + 1];
    int limits_set[MSD_MAX_LINKS + 1];
    double u_max[MSD_MAX_LINKS + 1], rate_max[MSD_MAX_LINKS + 1], accel_max[MSD_MAX_LINKS + 1];
    int points;
    msd_control_point point[MSD_CONTROL_MAX_POINTS];
    int loads;
    scenario_load load[SCENARIO_MAX_LOADS];
    /* gravity, orbit, reaction wheels, events (0 counts / flags when not given) */
    int gravity;                       /* 0 none, 1 point mass, 2 with J2 */
    double mu, radius, j2;             /* the field (Earth defaults) */
    int orbit;                         /* 1 when an orbit line was given */
    double orbit_a, orbit_e, orbit_i, orbit_node, orbit_arg, orbit_nu; /* m; deg */
    int attitude_lvlh;                 /* 1: attitude is LVLH <- base (attitude_lvlh) */
    int wheels;
    double wheel_axis[MSD_MAX_WHEELS][3], wheel_inertia[MSD_MAX_WHEELS];
    double wheel_friction[MSD_MAX_WHEELS], wheel_speed[MSD_MAX_WHEELS];
    int wheel_torques;
    scenario_wheel_torque wheel_torque[SCENARIO_MAX_WHEEL_TORQUES];
    int wheel_hold;                    /* 1 when wheel_hold was given */
    double hold_kp, hold_kd;
    int events;
    scenario_event event[SCENARIO_MAX_EVENTS];
} scenario;

/* Defaults: at the origin, identity attitude, at rest, paper form, auto rates, no control,
 * no gravity, orbit, wheels or events (the field's constants set to the Earth's). */
void scenario_defaults(scenario *sc);

/* A number as the tools read them (scenario, dispersion file, command line): decimal,
 * [+-]digits[.digits][(e|E)[+-]digits] with a digit on at least one side of the point, the
 * whole token; no hexadecimal, no "nan", no "infinity". allow_inf: also "inf", "+inf", "-inf"
 * (and an overflow such as 1e999 reads as inf); else the value must be finite. 1 on success. */
int scenario_number(const char *tok, int allow_inf, double *out);

/* Parse text (len bytes, need not be NUL-terminated) for a model with n joints into *sc (which
 * holds the defaults on entry). On error: a status, *line the offending line (1-based) and a
 * one-line message in msg (size bytes); *sc is then unspecified. Bodies and joints by index
 * only (a name is "no body named ..."): scenario_parse_model resolves names. */
msd_status scenario_parse(const char *text, size_t len, int n, scenario *sc, int *line,
                          char *msg, size_t size);

/* The same for a loaded model (n = model->n), BODY and JOINT also by name (format above):
 * an unknown name is MSD_ERR_MISSING, an ambiguous one MSD_ERR_OPTION, an index out of range
 * MSD_ERR_LINK_COUNT, each with its line and message. model NULL: MSD_ERR_NULL. */
msd_status scenario_parse_model(const char *text, size_t len, const msd_model *model,
                                scenario *sc, int *line, char *msg, size_t size);

/* The lookup of a BODY (joint = 0: 0..n, by link name) or JOINT (joint = 1: 1..n, by joint
 * name) token, shared with the msd-mc dispersion file. model may be NULL (indices only; its
 * n must otherwise be n). Returns SCENARIO_FOUND with *out; SCENARIO_BAD_INDEX for an index
 * token out of range; SCENARIO_NO_NAME; SCENARIO_AMBIGUOUS with the first two matches in
 * *out and *other. */
enum { SCENARIO_FOUND = 0, SCENARIO_BAD_INDEX = 1, SCENARIO_NO_NAME = 2, SCENARIO_AMBIGUOUS = 3 };
int scenario_lookup(const msd_model *model, int n, int joint, const char *tok, int *out,
                    int *other);
/* The one-line message of a failed lookup ("'KEY': no joint named 'x' in the model ..."). */
void scenario_lookup_message(int result, int joint, const char *key, const char *tok, int n,
                             int first, int second, char *msg, size_t size);

/* The format's reference (the comment above, as msd-sim --help-scenario prints it): its
 * parts in order, NULL after the last. */
extern const char *const scenario_help[];

/* Adds the loads active at time t to loads (body frames). */
msd_status scenario_add_loads(const scenario *sc, const msd_model *m, double t, msd_loads *loads);

/* The scripted wheel torques active at time t added to u[0..wheels). */
void scenario_add_wheel_torques(const scenario *sc, double t, double *u);

#endif /* MSD_SIM_SCENARIO_H */
