/* free_floating_7dof.c - a 7-joint arm on a free-floating 1000 kg base, no external loads
 * (the lecture's free-floating robot). The joint controller makes a point-to-point move, then
 * a closed loop in joint space that brings the arm back to its start: the arm returns, the base
 * attitude does not (the non-holonomic drift of free-floating robots), and the inertial momenta
 * stay constant (the momentum-exact ORBIT form keeps them to the bit).
 * CSV on stdout: t, base attitude angle from the start (deg), base quaternion, joint angles,
 * inertial linear and angular momentum. Plot: examples/plots/free_floating_7dof.gp. */
#include "example_util.h"
#include "msd_control.h"

#include <string.h>

#define N 7

int main(void)
{
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static msd_control ctrl;
    example_load("free_floating_7dof.urdf", &model);
    if (model.n != N) {
        fprintf(stderr, "free_floating_7dof: expected %d joints, got %d\n", N, model.n);
        return 1;
    }
    example_check(msd_model_set_form(&model, MSD_FORM_ORBIT), "form", 0.0);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0}, theta0[N] = {0};
    example_check(msd_state_set(&model, r0, q0, theta0, NULL, 0.0, &state), "state", 0.0);

    /* point-to-point move, then around a loop in joint space and back to the start */
    static const double A[N] = {0.8, -0.6, 0.5, 1.0, -0.4, 0.6, 0.3};
    static const double B[N] = {-0.5, 0.4, -0.6, 0.4, 0.5, -0.3, -0.4};
    msd_control_point script[3];
    memset(script, 0, sizeof(script));
    script[0].t = 0.0;
    script[1].t = 40.0;
    script[2].t = 80.0;
    for (int k = 0; k < N; ++k) {
        script[0].theta[k] = A[k];
        script[1].theta[k] = B[k];
        script[2].theta[k] = theta0[k];
    }
    for (int i = 0; i < 3; ++i) {
        script[i].transition = MSD_CONTROL_MOVE;
    }
    example_check(msd_control_init(&ctrl, &model, &state), "controller", 0.0);
    example_check(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 1.0, 1.0), "gains", 0.0);
    example_check(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 20.0, 0.1, 0.02), "limits", 0.0);
    example_check(msd_control_set_script(&ctrl, script, 3), "script", 0.0);
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = msd_control_load_callback;
    loads.user = &ctrl;

    printf("t,attitude_deg,qw,qx,qy,qz");
    for (int k = 1; k <= N; ++k) {
        printf(",theta_%d", k);
    }
    printf(",px,py,pz,hx,hy,hz\n");
    const double dt = 0.01;
    for (int i = 0; i <= 14000; ++i) {
        if (i % 50 == 0) {
            double p[3], h[3];
            example_check(msd_momentum_inertial(&model, &state, p, h), "momentum", state.t);
            printf("%.2f,%.9f,%.12f,%.12f,%.12f,%.12f", state.t,
                   example_angle_deg(q0, state.q_base), state.q_base[0], state.q_base[1],
                   state.q_base[2], state.q_base[3]);
            for (int k = 0; k < N; ++k) {
                printf(",%.9f", state.theta[k]);
            }
            printf(",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p[0], p[1], p[2], h[0], h[1], h[2]);
        }
        if (i < 14000) {
            example_check(msd_step(&model, &state, &loads, dt, NULL, &work, NULL), "step", state.t);
        }
    }
    return 0;
}
