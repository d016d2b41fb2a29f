/* sim_core.h - what msd-sim and msd-mc share: the simulation set up from a scenario (form,
 * rate method, initial state, joint controller), the load callback (the scenario's forces and
 * couples, then the controller), the step schedule, and the msd-sim CSV trajectory format.
 * No heap: a sim_core is large (~0.2 MB); put it in static storage. */
#ifndef MSD_SIM_CORE_H
#define MSD_SIM_CORE_H

#include "msd.h"
#include "msd_control.h"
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
} sim_core;

/* From c->sc on c->model: the model's form and rate method, the initial state at t = 0, the
 * controller (gains and limits for all joints, then per joint, then the script) and the loads.
 * On failure returns the status and sets *stage to "initial state" or "controller". */
msd_status sim_core_setup(sim_core *c, const char **stage);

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
 * exactly on t_end): ceil(t_end / dt - 1e-9), at least 1; 0 when t_end / dt is not finite or
 * the count exceeds SIM_MAX_STEPS (checked before any conversion to an integer). And the
 * length of step i (1..steps) from the current time t. */
long sim_core_steps(double t_end, double dt);
double sim_core_step_length(long i, long steps, double t, double t_end, double dt);

/* Steps between two output rows for a row every `every` seconds (every <= 0: every step):
 * round(every / dt), at least 1 and at most steps (then only the rows at t = 0 and t_end). */
long sim_core_row_stride(double every, double dt, long steps);

/* The msd-sim CSV: header line, and one row of the current state (rk45: with the error norm
 * of info, 0 when info is NULL). */
void sim_core_write_header(FILE *out, int n, int rk45);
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
