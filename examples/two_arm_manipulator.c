/* two_arm_manipulator.c - the paper's HRSDM as a tree (msd_model_build_tree, 21 links): the
 * 10 t module of grapple_13 with its 6-joint grapple arm (bodies 1-6, models/spacecraft_tree.h),
 * a 400 kg body on a roll joint at the grapple arm's tool plate (body 7), and on that body two
 * 7-joint arms side by side: arm A (bodies 8-14) holds a 150 kg payload, captured at t = 0
 * (msd_capture on body 14), while arm B (bodies 15-21) runs a scripted manoeuvre. The joint
 * controller (msd_control) holds the grapple arm, the body and arm A where they are and moves
 * arm B; no external loads. The tree is 14 joints deep from the base to arm B's end.
 * CAPACITY: 21 links need MSD_MAX_LINKS >= 21. examples/CMakeLists.txt builds this program
 * against a second build of the core's sources with MSD_MAX_LINKS = MSD_TWO_ARM_MAX_LINKS
 * (default 24) when the main build's MSD_MAX_LINKS is smaller (the default 16 is kept for
 * everything else); MSD_CAPACITY_OK() below checks that the program and the library agree.
 * CSV on stdout: t, base attitude disturbance (deg), base rates (deg/s), the joint angles of
 * arm B (rad), the control torques of every joint (N m), arm A's largest joint error (rad).
 * Summary on stderr. Plot: examples/plots/two_arm_manipulator.gp. */
#include "msd_control.h"
#include "spacecraft_tree.h"

#define N 21
#define DEG 57.29577951308232
#define FIRST_A 7  /* index of arm A's joint 1 (joint 8) */
#define FIRST_B 14 /* index of arm B's joint 1 (joint 15) */

/* The closed loop is stiff (msd_control.h: a joint's effective inertia under the free base is
 * far below the J^a the gains are scaled by; here the grapple arm's shoulder joints carry the
 * whole two-armed body): RK4 at 5 ms chatters the shoulder torques between the limits; 2.5 ms
 * resolves it (the torques agree with a 1 ms run to 1e-4 N m). */
static const double T_END = 350.0, DT = 0.0025;
#define SAMPLE_EVERY 400 /* a CSV row every 1 s */
static const double GRAPPLE0[ST_GRAPPLE_JOINTS] = {0.0, 0.3, -0.6, 0.3, 0.0, 0.0};
static const double ARM0[ST_ARM_JOINTS] = {0.0, 0.6, 0.0, 1.2, 0.0, 0.6, 0.0};
/* arm B's manoeuvre: two poses and back */
static const double ARM_B1[ST_ARM_JOINTS] = {0.8, 1.0, -0.5, 0.4, 0.6, 0.9, -0.7};
static const double ARM_B2[ST_ARM_JOINTS] = {-0.6, 1.3, 0.5, 0.9, -0.4, 0.3, 0.8};
static const double SCRIPT_T[3] = {10.0, 120.0, 230.0};

static void build(msd_model *m)
{
    msd_body module;
    memset(&module, 0, sizeof(module));
    module.mass = 10000.0; /* the station module of grapple_13.urdf */
    module.com[0] = 0.1;
    module.com[1] = -0.05;
    const double I[3][3] = {
        {15000.0, 120.0, -80.0}, {120.0, 20833.3, 45.0}, {-80.0, 45.0, 20833.3}};
    memcpy(module.inertia, I, sizeof(I));
    msd_link links[N];
    int parent[N];
    const double id[4] = {1, 0, 0, 0}, ax[3] = {1, 0, 0}, az[3] = {0, 0, 1};
    const double bg[3] = {1.5, 0.0, 1.5};
    int n = st_add_grapple6(links, parent, 0, 0, bg, id);
    /* the body: 400 kg, 1 x 1 x 1.6 m, on a roll joint 0.9 m up the tool plate */
    msd_body torso;
    memset(&torso, 0, sizeof(torso));
    torso.mass = 400.0;
    torso.com[2] = 0.8;
    st_diag(torso.inertia, 400.0 / 12.0 * 3.56, 400.0 / 12.0 * 3.56, 400.0 / 12.0 * 2.0);
    const double bt[3] = {0.0, 0.0, 0.9};
    n = st_add_link(links, parent, n, n, bt, id, az, &torso);
    const int body = n; /* the body's index */
    /* the arms on its sides, their z axes turned onto the body's +y (A) and -y (B) */
    double qa[4], qb[4];
    st_quat_axis_angle(ax, -0.5 * 3.141592653589793, qa);
    st_quat_axis_angle(ax, 0.5 * 3.141592653589793, qb);
    const double ba[3] = {0.0, 0.6, 1.2}, bb[3] = {0.0, -0.6, 1.2};
    n = st_add_arm7(links, parent, n, body, ba, qa);
    n = st_add_arm7(links, parent, n, body, bb, qb);
    example_check(msd_model_build_tree(m, &module, links, parent, n), "model", 0.0);
    example_check(msd_model_set_form(m, MSD_FORM_ORBIT), "form", 0.0);
}

/* Depth of body k: joints between it and the base. */
static int depth(const msd_model *m, int k)
{
    int d = 0;
    for (int i = 0; i < MSD_MAX_LINKS && k > 0; ++i) {
        k = m->parent[k];
        ++d;
    }
    return d;
}

int main(void)
{
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static msd_control ctrl;
    if (!MSD_CAPACITY_OK() || MSD_MAX_LINKS < N) {
        fprintf(stderr, "two_arm_manipulator: needs MSD_MAX_LINKS >= %d in the program and the "
                        "library (program %d, library %d)\n", N, MSD_MAX_LINKS, msd_capacity());
        return 1;
    }
    build(&model);
    double theta0[N];
    for (int k = 0; k < N; ++k) {
        theta0[k] = k < ST_GRAPPLE_JOINTS ? GRAPPLE0[k] : k == 6 ? 0.0 : ARM0[(k - 7) % 7];
    }
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    example_check(msd_state_set(&model, r0, q0, theta0, NULL, 0.0, &state), "state", 0.0);
    /* arm A grasps the payload: 150 kg, 0.4 m beyond its end effector, at rest */
    msd_body payload;
    memset(&payload, 0, sizeof(payload));
    payload.mass = 150.0;
    payload.com[2] = st_arm_tip[2] + 0.4;
    st_diag(payload.inertia, 12.0, 12.0, 8.0);
    const double zero[3] = {0, 0, 0};
    example_check(msd_capture(&model, &state, FIRST_A + 7, &payload, zero, zero), "capture", 0.0);

    example_check(msd_control_init(&ctrl, &model, &state), "controller", 0.0);
    example_check(msd_control_set_natural(&ctrl, MSD_CONTROL_ALL, 0.5, 1.0), "gains", 0.0);
    example_check(msd_control_set_limits(&ctrl, MSD_CONTROL_ALL, 200.0, 0.03, 0.003), "limits",
                  0.0);
    msd_control_point script[3];
    memset(script, 0, sizeof(script));
    const double *pose[3] = {ARM_B1, ARM_B2, ARM0};
    for (int i = 0; i < 3; ++i) {
        script[i].t = SCRIPT_T[i];
        script[i].transition = MSD_CONTROL_MOVE;
        for (int k = 0; k < N; ++k) {
            script[i].theta[k] = k < FIRST_B ? theta0[k] : pose[i][k - FIRST_B];
        }
    }
    example_check(msd_control_set_script(&ctrl, script, 3), "script", 0.0);
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = msd_control_load_callback;
    loads.user = &ctrl;
    double L0[3];
    st_momentum_of_bodies(&model, &state, &work, L0);

    printf("t,attitude_deg,wx_deg_s,wy_deg_s,wz_deg_s");
    for (int k = FIRST_B + 1; k <= N; ++k) {
        printf(",theta_%d", k);
    }
    for (int k = 1; k <= N; ++k) {
        printf(",u_%d", k);
    }
    printf(",arm_a_error_rad\n");
    double att_max = 0.0, hold_err_max = 0.0, grapple_err_max = 0.0, drift_max = 0.0, hb_max = 0.0;
    double u_max[3] = {0.0, 0.0, 0.0}; /* grapple arm and body, arm A, arm B */
    const long steps = (long)(T_END / DT + 0.5);
    for (long i = 0; i <= steps; ++i) {
        if (ctrl.has_last) {
            for (int k = 0; k < N; ++k) {
                const int g = k < FIRST_A ? 0 : k < FIRST_B ? 1 : 2;
                u_max[g] = fmax(u_max[g], fabs(ctrl.u_last[k]));
            }
        }
        if (i % SAMPLE_EVERY == 0) {
            msd_rates r;
            example_check(msd_rates_get(&model, &state, &work, &r), "rates", state.t);
            const double att = example_angle_deg(q0, state.q_base);
            double err_a = 0.0;
            for (int k = 0; k < FIRST_B; ++k) {
                const double e = fabs(state.theta[k] - theta0[k]);
                if (k >= FIRST_A) {
                    err_a = fmax(err_a, e);
                } else {
                    grapple_err_max = fmax(grapple_err_max, e);
                }
            }
            double L[3], dL[3];
            st_momentum_of_bodies(&model, &state, &work, L);
            for (int a = 0; a < 3; ++a) {
                dL[a] = L[a] - L0[a];
            }
            drift_max = fmax(drift_max, st_norm(dL));
            double hb[3]; /* the base's own angular momentum about its centre of mass */
            for (int a = 0; a < 3; ++a) {
                const double *Ia = model.base.inertia[a];
                hb[a] = Ia[0] * r.w_base[0] + Ia[1] * r.w_base[1] + Ia[2] * r.w_base[2];
            }
            hb_max = fmax(hb_max, st_norm(hb));
            att_max = fmax(att_max, att);
            hold_err_max = fmax(hold_err_max, err_a);
            printf("%.2f,%.6f,%.6e,%.6e,%.6e", state.t, att, r.w_base[0] * DEG, r.w_base[1] * DEG,
                   r.w_base[2] * DEG);
            for (int k = FIRST_B; k < N; ++k) {
                printf(",%.6f", state.theta[k]);
            }
            for (int k = 0; k < N; ++k) {
                printf(",%.6f", ctrl.has_last ? ctrl.u_last[k] : 0.0);
            }
            printf(",%.6e\n", err_a);
        }
        if (i < steps) {
            example_check(msd_step(&model, &state, &loads, DT, NULL, &work, NULL), "step", state.t);
        }
    }
    double att_end = example_angle_deg(q0, state.q_base);
    fprintf(stderr, "%d links (MSD_MAX_LINKS %d), depth %d to arm B's end, %s rates; total mass "
                    "%.1f kg with the payload\n", model.n, MSD_MAX_LINKS, depth(&model, N),
            model.rates_method == MSD_RATES_ARTICULATED ? "articulated" : "Cholesky",
            msd_model_mass(&model));
    fprintf(stderr, "base attitude disturbance up to %.4f deg, %.4f deg at the end (%.0f s)\n",
            att_max, att_end, T_END);
    fprintf(stderr, "holding joints: arm A (payload) within %.2e rad, grapple arm and body within "
                    "%.2e rad of their set points\n", hold_err_max, grapple_err_max);
    fprintf(stderr, "largest control torques: grapple arm and body %.2f N m, arm A %.2f N m, "
                    "arm B %.2f N m\n", u_max[0], u_max[1], u_max[2]);
    fprintf(stderr, "angular momentum of the bodies' motion (total zero): drift up to %.2e N m s, "
                    "%.1e of the base's own angular momentum at its largest (%.4f N m s)\n",
            drift_max, drift_max / hb_max, hb_max);
    return 0;
}
