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
 * until the first point. Loads are evaluated at every RK stage at the stage's time.
 * Capacities: lines up to 1023 characters; 64 force and couple lines (SCENARIO_MAX_LOADS);
 * 32 control points (MSD_CONTROL_MAX_POINTS).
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
} scenario;

/* Defaults: at the origin, identity attitude, at rest, paper form, auto rates, no control. */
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

/* The format's reference (the comment above, as msd-sim --help-scenario prints it). */
extern const char scenario_help[];

/* Adds the loads active at time t to loads (body frames). */
msd_status scenario_add_loads(const scenario *sc, const msd_model *m, double t, msd_loads *loads);

#endif /* MSD_SIM_SCENARIO_H */
