/* four_body.c - the paper's validation case: a 500 kg base carrying three links, each joint
 * driven by a smooth servo (computed inside the step by a load callback), for 1000 s.
 * Prints a CSV on stdout: time, base angular velocity (base frame), base-origin velocity (base
 * frame), joint rates, kinetic energy, and the inertial momentum magnitudes (constant: the
 * servo torques are internal).
 *
 *   four_body [t_end_s] [dt_s] [print_every_s]      (defaults 1000 0.01 10)
 */
#include "four_body_model.h"
#include "msd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    const double t_end = argc > 1 ? atof(argv[1]) : FOUR_BODY_T_END;
    const double dt = argc > 2 ? atof(argv[2]) : 0.01;
    const double every = argc > 3 ? atof(argv[3]) : FOUR_BODY_T_SAMPLE;
    if (!(t_end > 0.0) || !(dt > 0.0) || !(every >= dt)) {
        fprintf(stderr, "usage: four_body [t_end_s > 0] [dt_s > 0] [print_every_s >= dt]\n");
        return 2;
    }
    static msd_model model; /* static storage: nothing is allocated */
    static msd_state state;
    static msd_work work;
    msd_status st = four_body_build(&model, &state);
    if (st != MSD_OK) {
        fprintf(stderr, "four_body: %s\n", msd_status_str(st));
        return 1;
    }
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = four_body_servo_loads;

    printf("t,wx,wy,wz,vx,vy,vz,thetadot1,thetadot2,thetadot3,energy,p_inertial,h_inertial\n");
    const long steps = lround(t_end / dt), per_row = lround(every / dt);
    for (long i = 0; i <= steps; ++i) {
        if (i % per_row == 0) {
            msd_rates r;
            double T, p[3], h[3];
            if (msd_rates_get(&model, &state, &work, &r) != MSD_OK ||
                msd_kinetic_energy(&model, &state, &work, &T) != MSD_OK ||
                msd_momentum_inertial(&model, &state, p, h) != MSD_OK) {
                fprintf(stderr, "four_body: diagnostics failed at t = %g\n", state.t);
                return 1;
            }
            printf("%.6f,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.12e,%.12e,%.12e\n",
                   (double)i * dt, r.w_base[0], r.w_base[1], r.w_base[2], r.v_base[0],
                   r.v_base[1], r.v_base[2], r.thetadot[0], r.thetadot[1], r.thetadot[2], T,
                   sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]),
                   sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]));
        }
        if (i < steps) {
            st = msd_step(&model, &state, &loads, dt, NULL, &work, NULL);
            if (st != MSD_OK) {
                fprintf(stderr, "four_body: step failed at t = %g: %s\n", state.t,
                        msd_status_str(st));
                return 1;
            }
        }
    }
    return 0;
}
