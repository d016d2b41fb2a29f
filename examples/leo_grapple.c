/* leo_grapple.c - a spacecraft in a 500 km circular orbit (point-mass gravity with its
 * gravity-gradient torques, ORBIT form), with three reaction wheels holding the base attitude
 * and a 7-joint arm, captures a target tumbling at 4 deg/s with its end effector and brings it
 * to rest relative to the base: the joint controller holds the arm's pose, the wheels absorb the
 * target's angular momentum.
 * CSV on stdout: t, base attitude error (deg), wheel speeds (rpm), joint angles, the target's
 * rate relative to the base (deg/s), angular momentum about the centre of mass (inertial), and
 * the orbit radius. Plot: examples/plots/leo_grapple.gp.
 * The same run from a scenario file: examples/leo_grapple.scn (msd-sim). Compiled with
 * -DLEO_GRAPPLE_EXACT (the test build leo_grapple_exact) it prints instead msd-sim's columns
 * t, x .. wz, theta_k, thetadot_k, wheel_rate_i with 17 digits (what msd-sim --exact
 * writes), so that tests/tools/test_msd_sim.c can compare the two trajectories bit for bit. */
#include "example_util.h"
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"

#include <string.h>

#define N 7

typedef struct mission {
    msd_gravity gravity;
    msd_control ctrl;
    double kp, kd; /* wheel attitude law: base torque -kp theta_err - kd w, N m/rad, N m s */
} mission;

/* Gravity, the wheels' attitude hold, then the joint controller. */
static int mission_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                         const double *Ja, msd_loads *ld, void *user)
{
    mission *x = user;
    if (msd_gravity_loads(&x->gravity, m, s, ld) != MSD_OK) {
        return 1;
    }
    /* attitude error: the rotation vector of q (inertial <- base, target identity) */
    const double sg = s->q_base[0] >= 0.0 ? 2.0 : -2.0;
    for (int i = 0; i < 3; ++i) {
        const double tau = -x->kp * sg * s->q_base[1 + i] - x->kd * r->w_base[i];
        ld->u_wheel[i] += -tau; /* the base feels minus the wheel motor torque */
    }
    return msd_control_load_callback(m, s, r, Ja, ld, &x->ctrl);
}

int main(void)
{
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static mission x;
    example_load("free_floating_7dof.urdf", &model);
    const double axes[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 3; ++i) {
        example_check(msd_model_add_wheel(&model, axes[i], 0.1, 1e-4), "wheel", 0.0);
    }
    example_check(msd_model_set_form(&model, MSD_FORM_ORBIT), "form", 0.0);
    example_check(msd_gravity_earth(&x.gravity), "gravity", 0.0);
    const double r_orbit = MSD_EARTH_RADIUS + 500e3;
    const double v_orbit = sqrt(MSD_EARTH_MU / r_orbit);
    const double r0[3] = {r_orbit, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    const double theta0[N] = {0.0, 0.6, 0.0, 1.2, 0.0, 0.6, 0.0};
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.v_base[1] = v_orbit;
    example_check(msd_state_set(&model, r0, q0, theta0, &v, 0.0, &state), "state", 0.0);
    example_check(msd_control_init(&x.ctrl, &model, &state), "controller", 0.0);
    example_check(msd_control_set_natural(&x.ctrl, MSD_CONTROL_ALL, 0.6, 1.0), "gains", 0.0);
    example_check(msd_control_set_limits(&x.ctrl, MSD_CONTROL_ALL, 50.0, 0.2, 0.1), "limits", 0.0);
    x.kp = 20.0;
    x.kd = 300.0;
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = mission_loads;
    loads.user = &x;

#ifdef LEO_GRAPPLE_EXACT
    printf("t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz");
    for (int k = 1; k <= N; ++k) {
        printf(",theta_%d", k);
    }
    for (int k = 1; k <= N; ++k) {
        printf(",thetadot_%d", k);
    }
    printf(",wheel_rate_1,wheel_rate_2,wheel_rate_3\n");
#else
    printf("t,attitude_deg,wheel1_rpm,wheel2_rpm,wheel3_rpm");
    for (int k = 1; k <= N; ++k) {
        printf(",theta_%d", k);
    }
    printf(",target_rel_rate_deg_s,Lx,Ly,Lz,radius_km\n");
#endif
    const double dt = 0.005, t_capture = 10.0, t_end = 300.0;
    const long steps = (long)(t_end / dt + 0.5), capture_step = (long)(t_capture / dt + 0.5);
    for (long i = 0; i <= steps; ++i) {
        if (i == capture_step) {
            /* a 150 kg target tumbling at 4 deg/s, met by the end effector 0.3 m beyond it,
             * closing at 2 cm/s */
            msd_body target;
            memset(&target, 0, sizeof(target));
            target.mass = 150.0;
            target.com[2] = 0.4;
            target.inertia[0][0] = 20.0;
            target.inertia[1][1] = 25.0;
            target.inertia[2][2] = 15.0;
            /* the end effector: 0.1 m beyond link 7's origin along its z */
            const double tip[3] = {0.0, 0.0, 0.1};
            double vt[3], wt[3];
            example_check(msd_point_velocity(&model, &state, N, tip, vt, wt), "tip", state.t);
            const double tumble = 4.0 / 57.29577951308232;
            wt[0] += 0.6 * tumble;
            wt[2] += 0.8 * tumble;
            vt[0] -= 0.02;
            example_check(msd_capture(&model, &state, N, &target, vt, wt), "capture", state.t);
        }
#ifdef LEO_GRAPPLE_EXACT
        if (i % 200 == 0) {
            msd_rates r;
            double o0[3];
            example_check(msd_rates_get(&model, &state, &work, &r), "rates", state.t);
            example_check(msd_base_position(&model, &state, &work, o0), "position", state.t);
            printf("%.17g,%.17g,%.17g,%.17g", state.t, o0[0], o0[1], o0[2]);
            for (int a = 0; a < 4; ++a) {
                printf(",%.17g", state.q_base[a]);
            }
            for (int a = 0; a < 3; ++a) {
                printf(",%.17g", r.v_base[a]);
            }
            for (int a = 0; a < 3; ++a) {
                printf(",%.17g", r.w_base[a]);
            }
            for (int k = 0; k < N; ++k) {
                printf(",%.17g", state.theta[k]);
            }
            for (int k = 0; k < N; ++k) {
                printf(",%.17g", r.thetadot[k]);
            }
            for (int k = 0; k < 3; ++k) {
                printf(",%.17g", r.wheel_rate[k]);
            }
            printf("\n");
        }
#else
        if (i % 200 == 0) {
            msd_rates r;
            example_check(msd_rates_get(&model, &state, &work, &r), "rates", state.t);
            /* the target's rate relative to the base: link N's angular velocity minus the base's */
            double wN[3], w0[3], wrel = 0.0;
            example_check(msd_point_velocity(&model, &state, N, NULL, NULL, wN), "w", state.t);
            example_check(msd_point_velocity(&model, &state, 0, NULL, NULL, w0), "w", state.t);
            for (int a = 0; a < 3; ++a) {
                wrel += (wN[a] - w0[a]) * (wN[a] - w0[a]);
            }
            printf("%.2f,%.6f", state.t, example_angle_deg(q0, state.q_base));
            for (int k = 0; k < 3; ++k) {
                printf(",%.4f", r.wheel_rate[k] * 9.549296585513721);
            }
            for (int k = 0; k < N; ++k) {
                printf(",%.6f", state.theta[k]);
            }
            const double *L = state.H0;
            printf(",%.6f,%.9e,%.9e,%.9e,%.6f\n", 57.29577951308232 * sqrt(wrel), L[0], L[1], L[2],
                   sqrt(state.r_inertial[0] * state.r_inertial[0] +
                        state.r_inertial[1] * state.r_inertial[1] +
                        state.r_inertial[2] * state.r_inertial[2]) / 1e3);
        }
#endif
        if (i < steps) {
            example_check(msd_step(&model, &state, &loads, dt, NULL, &work, NULL), "step", state.t);
        }
    }
    return 0;
}
