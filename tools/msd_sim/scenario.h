/* scenario.h - the msd-sim scenario file: a small line-oriented text format.
 *
 *   # a comment; blank lines are ignored; keywords are case-sensitive; numbers are decimal
 *   # (scenario_number below: no hexadecimal, no nan; "inf" only where said)
 *   position X Y Z                    initial base-origin position, inertial, m
 *   attitude W X Y Z                  initial attitude, inertial <- base (normalised at its
 *                                     line, without overflow; all zero: an error there)
 *   velocity VX VY VZ                 initial base-origin velocity, base frame, m/s
 *   angular_velocity WX WY WZ         initial base angular velocity, base frame, rad/s
 *   theta T1 .. Tn                    initial joint angles, rad (n values)
 *   thetadot D1 .. Dn                 initial joint rates, rad/s (n values)
 *   form paper|orbit                  momentum states (msd_form); default paper
 *   rates auto|cholesky|articulated   rate recovery (msd_rates_method); default auto
 *   control natural WN ZETA [JOINT]   joint controller gains (all joints, or joint 1..n)
 *   control limits UMAX RATEMAX ACCELMAX [JOINT]   limits (inf allowed: no limit)
 *   control point T step|move A1 .. An             a scripted set point from time T
 *   force BODY T0 T1 PX PY PZ FX FY FZ  a force on body 0..n at point P (body frame, from
 *                                     the body origin) with components F (body frame), N,
 *                                     applied for T0 <= t < T1 (T0 may be -inf, T1 inf)
 *   couple BODY T0 T1 CX CY CZ        a couple on body 0..n (body frame), N m, T0 <= t < T1
 *
 * The controller is active when any "control" line is given; it holds the initial angles
 * until the first point. Loads are evaluated at every RK stage at the stage's time.
 * Capacities: lines up to 1023 characters; SCENARIO_MAX_LOADS force/couple lines;
 * MSD_CONTROL_MAX_POINTS control points. */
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
 * one-line message in msg (size bytes); *sc is then unspecified. */
msd_status scenario_parse(const char *text, size_t len, int n, scenario *sc, int *line,
                          char *msg, size_t size);

/* Adds the loads active at time t to loads (body frames). */
msd_status scenario_add_loads(const scenario *sc, const msd_model *m, double t, msd_loads *loads);

#endif /* MSD_SIM_SCENARIO_H */
