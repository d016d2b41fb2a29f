/* grapple_13.c - the seed paper's application: a 6-joint grapple arm carrying a 7-joint
 * dexterous arm (13 links, grapple_13.urdf) on a 10 t spacecraft, running a scripted
 * joint-space manoeuvre under the joint controller (paper Eqs. 44-45: gains scaled by the
 * composite axial inertia, torque and rate saturation). No external loads.
 * CSV on stdout: t, joint angles, control torques, base attitude disturbance (deg) and base
 * angular rate (deg/s). Plot: examples/plots/grapple_13.gp. */
#include "example_util.h"
#include "msd_control.h"

#include <string.h>

#define N 13

int main(void)
{
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static msd_control ctrl;
    example_load("grapple_13.urdf", &model);
    if (model.n != N) {
        fprintf(stderr, "grapple_13: expected %d joints, got %d\n", N, model.n);
        return 1;
    }
    example_check(msd_model_set_form(&model, MSD_FORM_ORBIT), "form", 0.0);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    const double theta0[N] = {0.0, 0.3, -0.6, 0.3, 0.0, 0.0, 0.0, 0.5, 0.0, -0.8, 0.0, 0.4, 0.0};
    example_check(msd_state_set(&model, r0, q0, theta0, NULL, 0.0, &state), "state", 0.0);
    /* grapple arm first (joints 1-6), then the dexterous arm (7-13), then both home */
    msd_control_point script[3];
    memset(script, 0, sizeof(script));
    const double s1[N] = {0.6, 0.6, -1.0, 0.5, 0.3, -0.2, 0.0, 0.5, 0.0, -0.8, 0.0, 0.4, 0.0};
    const double s2[N] = {0.6, 0.6, -1.0, 0.5, 0.3, -0.2, 0.8, 1.0, -0.5, -1.4, 0.6, 0.9, -0.7};
    script[0].t = 10.0;
    script[1].t = 120.0;
    script[2].t = 240.0;
    for (int k = 0; k < N; ++k) {
        script[0].theta[k] = s1[k];
        script[1].theta[k] = s2[k];
        script[2].theta[k] = theta0[k];
    }
    for (int i = 0; i < 3; ++i) {
        script[i].transition = MSD_CONTROL_MOVE;
    }
    example_check(msd_control_init(&ctrl, &model, &state), "controller", 0.0);
    example_check(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 1.0), "gains", 0.0);
    example_check(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 200.0, 0.02, 0.002), "limits", 0.0);
    example_check(msd_control_set_script(&ctrl, script, 3), "script", 0.0);
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = msd_control_load_callback;
    loads.user = &ctrl;

    printf("t");
    for (int k = 1; k <= N; ++k) {
        printf(",theta_%d", k);
    }
    for (int k = 1; k <= N; ++k) {
        printf(",u_%d", k);
    }
    printf(",attitude_deg,wx_deg_s,wy_deg_s,wz_deg_s\n");
    /* the closed loop is stiff (a joint's effective inertia under the free base can be far
     * below the J^a the gains are scaled by), so the step must resolve it: RK4 is stable for
     * h |lambda| < 2.8, and 5 ms is comfortably inside for this arm (50 ms is not) */
    const double dt = 0.005;
    for (int i = 0; i <= 80000; ++i) {
        if (i % 200 == 0) {
            msd_rates r;
            example_check(msd_rates_get(&model, &state, &work, &r), "rates", state.t);
            printf("%.2f", state.t);
            for (int k = 0; k < N; ++k) {
                printf(",%.6f", state.theta[k]);
            }
            for (int k = 0; k < N; ++k) {
                printf(",%.6f", ctrl.has_last ? ctrl.u_last[k] : 0.0);
            }
            printf(",%.6f,%.6e,%.6e,%.6e\n", example_angle_deg(q0, state.q_base),
                   r.w_base[0] * 57.29577951308232, r.w_base[1] * 57.29577951308232,
                   r.w_base[2] * 57.29577951308232);
        }
        if (i < 80000) {
            example_check(msd_step(&model, &state, &loads, dt, NULL, &work, NULL), "step", state.t);
        }
    }
    return 0;
}
