/*
 * msd_linearize.h - the linearised state-space matrices A = df/dx, B = df/du of the momentum-state
 * dynamics about a state (optional; part of the design-time analysis, also included by
 * msd_robotics.h). Conventions are those of msd.h. Re-entrant, no heap; outputs untouched on
 * error.
 */
#ifndef MSD_LINEARIZE_H
#define MSD_LINEARIZE_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sizes of the linearised system: the state x = [P0 (3); H0 (3); Ha (n); r_inertial (3);
 * q_base (4); theta (n); hw (wheels)] (the integrated fields of msd_state, in that order) and the
 * input u = [joint torques or forces (n; N m, prismatic N); base force F_0 (3, base frame,
 * at O_0); base moment G_0 (3, about O_0, base frame); wheel torques (wheels)]. */
#define MSD_LIN_MAX_X (17 + 2 * MSD_MAX_LINKS + MSD_MAX_WHEELS)
#define MSD_LIN_MAX_U (6 + MSD_MAX_LINKS + MSD_MAX_WHEELS)
msd_status msd_linear_sizes(const msd_model *model, int *nx, int *nu);

/* A = df/dx (nx x nx) and B = df/du (nx x nu), row-major, of the state derivative f(x, u) of
 * msd_derivatives at the state and loads (loads may be NULL; its callback, e.g. a controller,
 * is part of f, so A includes its feedback), and f itself (nx; may be NULL). By fourth-order
 * (Richardson) central differences with steps 1e-4 (1 + |x_i|): truncation O(1e-16), round-off
 * about 1e-11 relative (tested to 1e-8 against independent differences). In either form. */
msd_status msd_linearize(const msd_model *model, const msd_state *state, const msd_loads *loads,
                         double *A, double *B, double *f);

#ifdef __cplusplus
}
#endif
#endif /* MSD_LINEARIZE_H */
