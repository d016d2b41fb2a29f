/* sim_core.h - what msd-sim and msd-mc share: the simulation set up from a scenario (form,
 * rate method, reaction wheels, gravity, initial state or orbit, joint controller), the load
 * callback (gravity, the scenario's forces and couples, wheel torques, then the controller),
 * the timed events, the step schedule, and the msd-sim CSV trajectory format.
 * No heap: a sim_core is large (~0.2 MB); put it in static storage. */
#ifndef MSD_SIM_CORE_H
#define MSD_SIM_CORE_H

#include "msd.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "scenario.h"

#include <stddef.h>
#include <stdio.h>

typedef struct sim_core {
    msd_model model;   /* built by the caller (URDF loader, msd_model_build) */
    scenario sc;       /* parsed by the caller */
    msd_state state;   /* set by sim_core_setup, advanced by msd_step */
    msd_work work;
    msd_control ctrl;
    int control;       /* 1 when the scenario has a joint controller */
    msd_loads loads;   /* zero constant loads, callback sim_core_loads (sim_core_setup) */
    msd_gravity gravity;           /* used when sc.gravity != 0 */
    double q_hold[4];              /* wheel_hold: the initial attitude */
    int exact;                     /* CSV values with %.17g (round-trip) instead of %.15g/%.9g */
    int event_order[SCENARIO_MAX_EVENTS]; /* sc.event indices by time (stable) */
    int events_done;               /* events started (capture, release: applied) */
    double event_removed[SCENARIO_MAX_EVENTS]; /* mass_change: mass removed so far, kg */
} sim_core;

/* From c->sc on c->model (as loaded or built: without wheels): the model's form and rate
 * method, its reaction wheels, the gravity field, the initial state at t = 0 (from the orbit
 * and the local-vertical attitude when given), the controller (gains and limits for all
 * joints, then per joint, then the script) and the loads. On failure returns the status and
 * sets *stage to "wheels", "initial state" or "controller". */
msd_status sim_core_setup(sim_core *c, const char **stage);

/* Applies the events due at the current step boundary (state.t >= T - 1e-6 dt) in time order,
 * and the mass changes under way (to the mass of the current time). On failure returns the
 * library's status and sets *line to the event's line in the scenario. */
msd_status sim_core_events(sim_core *c, double dt, int *line);

/* The initial inertial position and velocity of an orbit (scenario "orbit": semi-major axis a,
 * m; eccentricity e; inclination, node, argument of periapsis, true anomaly in deg) about mu. */
void sim_core_orbit_state(double mu, double a, double e, double inc, double node, double arg,
                          double nu, double r[3], double v[3]);

/* The local-vertical frame of position r and velocity v (inertial): q_il = inertial <- LVLH
 * (z to the centre, y along -(r x v), x = y x z). 0 when r or r x v is zero. */
int sim_core_lvlh(const double r[3], const double v[3], double q_il[4]);

/* The msd_load_fn (user = the sim_core): the scenario's loads active at the stage time, then
 * the joint controller. */
int sim_core_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                   const double *Ja, msd_loads *ld, void *user);

/* Step options: RK4, or RK45 (adaptive when tol > 0, with max_substeps). */
msd_step_options sim_core_options(int rk45, double tol, int max_substeps);

/* The largest number of steps of one run (msd-sim, msd-mc): 10^9 (about 3 h of CPU for a
 * 7-joint arm with RK4; fits a 32-bit long). */
#define SIM_MAX_STEPS 1000000000L

/* The step schedule: the number of steps to reach t_end with steps of dt (the last one ends
 * on t_end): ceil(t_end / dt - 1e-9), at least 1; 0 when t_end / dt is not finite or the count
 * exceeds SIM_MAX_STEPS (checked before any conversion to an integer). And the length of step
 * i (1..steps) from the current time t + t_lo (msd.h, THE CLOCK): dt, and for the last step
 * the rest t_end - (t + t_lo), unless that rest is dt to within 4 ulp of t_end (t_end a whole
 * number of steps: then dt itself, so the run takes the same steps as a C loop of msd_step
 * with dt and ends within an ulp of t_end). */
long sim_core_steps(double t_end, double dt);
double sim_core_step_length(long i, long steps, const msd_state *s, double t_end, double dt);

/* Steps between two output rows for a row every `every` seconds (every <= 0: every step):
 * round(every / dt), at least 1 and at most steps (then only the rows at t = 0 and t_end). */
long sim_core_row_stride(double every, double dt, long steps);

/* The msd-sim CSV: header line, and one row of the current state (rk45: with the error norm
 * of info, 0 when info is NULL). Columns added only when the scenario uses them, after hz
 * (before rk45_err): with gravity or an orbit, radius (|O_0|, m) and lvlh_qw .. lvlh_qz (the
 * attitude LVLH <- base); with wheels, wheel_rate_i (rad/s, relative to the base) and
 * wheel_u_i (motor torque at the row's state, N m); with events, events (how many have
 * started by the row's time). */
void sim_core_write_header(const sim_core *c, FILE *out, int rk45);
msd_status sim_core_write_row(sim_core *c, FILE *out, const msd_step_info *info, int rk45);

/* Loads the URDF model at path into *model with the parser p (mimic_error: the
 * msd_urdf_options field, 0 or 1). On failure prints the loader's one-line message to stderr
 * and returns 0. On success prints each warning of the load as one line
 * "<prog>: warning: <message>" (and, beyond the MSD_URDF_MAX_WARNINGS kept, one line with the
 * count of the others) and returns 1. */
struct msd_urdf_parser;
int sim_load_urdf(struct msd_urdf_parser *p, const char *prog, const char *path, int mimic_error,
                  msd_model *model);

/* Reads a whole file (at most cap bytes) into buf, which holds cap + 1 bytes; on failure
 * prints "path: why" to stderr and returns 0. */
int sim_read_file(const char *path, char *buf, size_t cap, size_t *len);

#endif /* MSD_SIM_CORE_H */
