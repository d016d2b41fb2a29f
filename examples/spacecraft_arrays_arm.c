/* spacecraft_arrays_arm.c - a whole spacecraft as one tree (msd_model_build_tree, 11 links): a
 * 1200 kg nadir-pointing bus in a 500 km circular equatorial orbit with two solar-array drives
 * (bodies 1, 2) turning the wings to the sun at orbit rate, a two-axis antenna gimbal (bodies
 * 3, 4: revolute joints in a row, the inner frame a body of zero mass and zero inertia) holding
 * a ground station at 5 deg north through its pass, and a 7-joint arm (bodies 5-11) on the
 * zenith face. Two runs side by side: the arm doing a scripted manoeuvre, and the arm held
 * still; the bus has no attitude control, so its attitude error is what the drives and the arm
 * disturb.
 *
 * THE GEOMETRY (inertial frame: Earth-centred, z the orbit normal and the Earth's axis). The
 * orbit r(t) = r_o (cos u, sin u, 0), u = n t, n = sqrt(mu / r_o^3); the bus's ideal attitude
 * is the local-vertical frame: x along the velocity (-sin u, cos u, 0), z to nadir
 * (-cos u, -sin u, 0), y = z x x = (0, 0, -1); it turns at n about the orbit normal, w_base =
 * (0, -n, 0). The sun is along inertial x (in the orbit plane): in bus axes (-sin u, 0, -cos u),
 * so a wing whose sun-side normal is -z of its frame at zero angle (axis y) faces the sun at
 * theta = u: both drives turn at +n relative to the bus and the wings stay inertially fixed. The
 * ground point g(t) turns with the Earth (7.292e-5 rad/s); the gimbal (outer axis x, inner y,
 * boresight z of the dish) points along the line of sight d = R_ideal^T (g - r) / |g - r| (bus
 * axes; from the centre of mass: the dish's 1 m offset moves it by 2e-6 rad) when
 * theta_3 = atan2(-d_y, d_z), theta_4 = asin(d_x); the pass is centred on t = 250 s.
 *
 * THE DYNAMICS are free-floating (ORBIT form, no external loads): the orbit enters only the
 * pointing geometry. The gravity-gradient torque is left out (zero at the ideal attitude, whose
 * axes are nearly the principal ones; about 2e-4 N m at the 2 deg errors seen here, enough to
 * add a fraction of a degree over the run), so what moves the bus is the appendages alone and
 * the total angular momentum is constant. The
 * arm is driven by msd_control (joint controller, a scripted manoeuvre of trapezoidal moves; it
 * regulates the stowed pose in the still run); the four pointing joints track their
 * time-varying references with the same law in a chained callback (pointing_loads below:
 * msd_control's references are set points and moves, not a tracked trajectory).
 * Conservation check: the angular momentum summed over the bodies from their motion
 * (st_momentum_of_bodies, which does not read the momentum states) against its initial value.
 * CSV on stdout: t, bus attitude error (deg) arm moving / arm still, antenna pointing error
 * (deg) moving / still, wing angle and the gimbal angles and their commands (deg), the arm's
 * joint angles (rad), the momentum drift |L(t) - L(0)| / |L(0)| moving / still.
 * Summary on stderr. Plot: examples/plots/spacecraft_arrays_arm.gp. */
#include "msd_control.h"
#include "msd_gravity.h"
#include "spacecraft_tree.h"

#define N 11
#define DEG 57.29577951308232

static const double T_END = 500.0, DT = 0.01, T_PASS = 250.0;
static const double W_EARTH = 7.2921159e-5;  /* Earth rotation, rad/s */
static const double LAT = 5.0 / DEG;         /* ground station latitude */
/* stowed arm, and the manoeuvre: two poses and back (the script of msd_control) */
static const double ARM_STOW[ST_ARM_JOINTS] = {0.0, 0.6, 0.0, 1.2, 0.0, 0.6, 0.0};
static const double ARM_A[ST_ARM_JOINTS] = {0.9, 1.3, -0.6, 0.3, 0.7, -0.4, 0.5};
static const double ARM_B[ST_ARM_JOINTS] = {-0.7, 0.9, 0.5, 1.6, -0.6, 0.9, -0.8};
static const double SCRIPT_T[3] = {20.0, 170.0, 320.0};

typedef struct orbit {
    double r, n; /* radius (m), orbit rate (rad/s) */
    double lon0; /* ground station longitude at t = 0 (inertial), rad */
} orbit;

/* Ideal bus attitude at t: the local-vertical frame, R = inertial <- bus. */
static void lvlh(const orbit *o, double t, double R[3][3])
{
    const double u = o->n * t, c = cos(u), s = sin(u);
    const double x[3] = {-s, c, 0.0}, y[3] = {0.0, 0.0, -1.0}, z[3] = {-c, -s, 0.0};
    for (int i = 0; i < 3; ++i) {
        R[i][0] = x[i];
        R[i][1] = y[i];
        R[i][2] = z[i];
    }
}

/* Line of sight to the ground station from the spacecraft at t (unit, inertial). */
static void line_of_sight(const orbit *o, double t, double d[3])
{
    const double u = o->n * t, lon = o->lon0 + W_EARTH * t;
    const double g[3] = {MSD_EARTH_RADIUS * cos(LAT) * cos(lon),
                         MSD_EARTH_RADIUS * cos(LAT) * sin(lon), MSD_EARTH_RADIUS * sin(LAT)};
    const double r[3] = {o->r * cos(u), o->r * sin(u), 0.0};
    for (int i = 0; i < 3; ++i) {
        d[i] = g[i] - r[i];
    }
    const double l = st_norm(d);
    for (int i = 0; i < 3; ++i) {
        d[i] /= l;
    }
}

/* Reference angles of the pointing joints 1-4 at t: the wings at u, the gimbal on the line of
 * sight in the ideal bus axes. */
static void pointing_angles(const orbit *o, double t, double th[4])
{
    double R[3][3], d[3], db[3];
    lvlh(o, t, R);
    line_of_sight(o, t, d);
    for (int i = 0; i < 3; ++i) {
        db[i] = R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2];
    }
    th[0] = th[1] = o->n * t;
    th[2] = atan2(-db[1], db[2]);
    th[3] = asin(db[0]);
}

/* The references with their rates and accelerations (central differences, h = 0.5 s: the
 * angles are smooth on the scale of the pass; the rates' truncation error h^2/6 |theta'''| is
 * about 1e-7 rad/s against rates up to 1e-2 rad/s). */
static void pointing_reference(const orbit *o, double t, double th[4], double thd[4],
                               double thdd[4])
{
    const double h = 0.5;
    double a[4], b[4];
    pointing_angles(o, t, th);
    pointing_angles(o, t - h, a);
    pointing_angles(o, t + h, b);
    for (int i = 0; i < 4; ++i) {
        thd[i] = (b[i] - a[i]) / (2.0 * h);
        thdd[i] = (b[i] - 2.0 * th[i] + a[i]) / (h * h);
    }
}

typedef struct mission {
    orbit o;
    double k_theta, k_w; /* pointing law gains, 1/s^2 and 1/s */
} mission;

/* The pointing joints: u = J^a [thetaddot_d - K_theta (theta - theta_d) - K_w (thetadot -
 * thetadot_d)], the law of msd_control.h, on references that move. Chained after the
 * arm's controller (msd_control_set_chain), which is disabled on these joints. */
static int pointing_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                          const double *Ja, msd_loads *ld, void *user)
{
    const mission *x = user;
    double th[4], thd[4], thdd[4], J[MSD_MAX_LINKS];
    pointing_reference(&x->o, s->t, th, thd, thdd);
    if (Ja == NULL) { /* the articulated path forms no J^a */
        if (msd_axial_inertias(m, s, NULL, J) != MSD_OK) {
            return 1;
        }
        Ja = J;
    }
    for (int k = 0; k < 4; ++k) {
        ld->u[k] += Ja[k] * (thdd[k] - x->k_theta * (s->theta[k] - th[k]) -
                             x->k_w * (r->thetadot[k] - thd[k]));
    }
    return 0;
}

/* The spacecraft: bus, two wings, the gimbal's inner frame and the dish, the arm. */
static void build(msd_model *m)
{
    msd_body bus;
    memset(&bus, 0, sizeof(bus));
    bus.mass = 1200.0;
    st_diag(bus.inertia, 800.0, 700.0, 900.0); /* a 2 x 2 x 2 m box with its equipment */
    msd_link links[N];
    int parent[N], n = 0;
    const double id[4] = {1, 0, 0, 0}, ax[3] = {1, 0, 0}, ay[3] = {0, 1, 0};
    /* the wings: 40 kg, a 0.5 m yoke and a 5 x 2 m panel along +-y, centre of mass 3 m out */
    for (int side = 0; side < 2; ++side) {
        const double sg = side == 0 ? 1.0 : -1.0;
        msd_body wing;
        memset(&wing, 0, sizeof(wing));
        wing.mass = 40.0;
        wing.com[1] = 3.0 * sg;
        st_diag(wing.inertia, 40.0 / 12.0 * 25.0, 40.0 / 12.0 * 4.0, 40.0 / 12.0 * 29.0);
        const double b[3] = {0.0, 1.0 * sg, 0.0};
        n = st_add_link(links, parent, n, 0, b, id, ay, &wing);
    }
    /* the gimbal on the nadir face: outer axis x, a massless inner frame, inner axis y; the
     * dish (25 kg, 1.2 m) 0.4 m out along the boresight z */
    msd_body none, dish;
    memset(&none, 0, sizeof(none));
    st_axial_body(&dish, 25.0, 0.4, 2.25, 4.5);
    const double bg[3] = {0.6, 0.0, 1.0}, zero[3] = {0, 0, 0};
    n = st_add_link(links, parent, n, 0, bg, id, ax, &none);
    n = st_add_link(links, parent, n, n, zero, id, ay, &dish);
    /* the arm on the zenith face, its z axis turned onto the bus's -z */
    double qa[4];
    st_quat_axis_angle(ax, 3.141592653589793, qa);
    const double ba[3] = {-0.4, 0.0, -1.0};
    n = st_add_arm7(links, parent, n, 0, ba, qa);
    example_check(msd_model_build_tree(m, &bus, links, parent, n), "model", 0.0);
    example_check(msd_model_set_form(m, MSD_FORM_ORBIT), "form", 0.0);
}

/* One run: its state, workspace, controller and the extremes it reached. */
typedef struct run {
    msd_state s;
    msd_work w;
    msd_control ctrl;
    msd_loads loads;
    double L0[3], L0_norm;
    double att_max, point_max, drift_max; /* deg, deg, relative */
} run;

static void run_start(const msd_model *m, mission *x, int moving, run *rn)
{
    double R[3][3], q0[4], th[4], thd[4], thdd[4];
    lvlh(&x->o, 0.0, R);
    st_quat_from_matrix(R, q0);
    pointing_reference(&x->o, 0.0, th, thd, thdd);
    double theta[N];
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.w_base[1] = -x->o.n;
    for (int k = 0; k < 4; ++k) {
        theta[k] = th[k];
        v.thetadot[k] = thd[k];
    }
    for (int j = 0; j < ST_ARM_JOINTS; ++j) {
        theta[4 + j] = ARM_STOW[j];
    }
    const double r0[3] = {0, 0, 0};
    example_check(msd_state_set(m, r0, q0, theta, &v, 0.0, &rn->s), "state", 0.0);
    example_check(msd_control_init(&rn->ctrl, m, &rn->s), "controller", 0.0);
    for (int k = 1; k <= 4; ++k) {
        example_check(msd_control_enable(&rn->ctrl, k, 0), "enable", 0.0);
    }
    example_check(msd_control_set_natural(&rn->ctrl, MSD_CONTROL_ALL, 0.5, 1.0), "gains", 0.0);
    example_check(msd_control_set_limits(&rn->ctrl, MSD_CONTROL_ALL, 50.0, 0.03, 0.003),
                  "limits", 0.0);
    if (moving) {
        msd_control_point script[3];
        memset(script, 0, sizeof(script));
        const double *pose[3] = {ARM_A, ARM_B, ARM_STOW};
        for (int i = 0; i < 3; ++i) {
            script[i].t = SCRIPT_T[i];
            script[i].transition = MSD_CONTROL_MOVE;
            for (int k = 0; k < N; ++k) {
                script[i].theta[k] = k < 4 ? 0.0 : pose[i][k - 4];
            }
        }
        example_check(msd_control_set_script(&rn->ctrl, script, 3), "script", 0.0);
    }
    example_check(msd_control_set_chain(&rn->ctrl, pointing_loads, x), "chain", 0.0);
    msd_loads_zero(&rn->loads);
    rn->loads.callback = msd_control_load_callback;
    rn->loads.user = &rn->ctrl;
    st_momentum_of_bodies(m, &rn->s, &rn->w, rn->L0);
    rn->L0_norm = st_norm(rn->L0);
    rn->att_max = rn->point_max = rn->drift_max = 0.0;
}

/* Bus attitude error (deg) from the ideal attitude, antenna pointing error (deg), momentum
 * drift (relative); the extremes are kept. */
static void run_measure(const msd_model *m, const mission *x, run *rn, double out[3])
{
    double R[3][3], q[4], Rd[3][3], d[3];
    lvlh(&x->o, rn->s.t, R);
    st_quat_from_matrix(R, q);
    out[0] = example_angle_deg(q, rn->s.q_base);
    example_check(msd_point_pose(m, &rn->s, 4, NULL, NULL, Rd), "dish", rn->s.t);
    line_of_sight(&x->o, rn->s.t, d);
    const double bore[3] = {Rd[0][2], Rd[1][2], Rd[2][2]}, c = st_dot(bore, d);
    out[1] = acos(c > 1.0 ? 1.0 : c) * DEG;
    double L[3];
    st_momentum_of_bodies(m, &rn->s, &rn->w, L);
    const double dL[3] = {L[0] - rn->L0[0], L[1] - rn->L0[1], L[2] - rn->L0[2]};
    out[2] = st_norm(dL) / rn->L0_norm;
    rn->att_max = fmax(rn->att_max, out[0]);
    rn->point_max = fmax(rn->point_max, out[1]);
    rn->drift_max = fmax(rn->drift_max, out[2]);
}

int main(void)
{
    static msd_model model;
    static run moving, still;
    static mission x;
    if (!MSD_CAPACITY_OK()) {
        fprintf(stderr, "MSD_MAX_LINKS differs from the library's\n");
        return 1;
    }
    build(&model);
    x.o.r = MSD_EARTH_RADIUS + 500e3;
    x.o.n = sqrt(MSD_EARTH_MU / (x.o.r * x.o.r * x.o.r));
    x.o.lon0 = (x.o.n - W_EARTH) * T_PASS; /* overhead in longitude at T_PASS */
    x.k_theta = 0.25;                      /* wn 0.5 rad/s, zeta 1, as the arm */
    x.k_w = 1.0;
    run_start(&model, &x, 1, &moving);
    run_start(&model, &x, 0, &still);

    printf("t,attitude_moving_deg,attitude_still_deg,pointing_moving_deg,pointing_still_deg,"
           "wing_deg,gimbal_outer_deg,gimbal_inner_deg,gimbal_outer_cmd_deg,gimbal_inner_cmd_deg");
    for (int j = 1; j <= ST_ARM_JOINTS; ++j) {
        printf(",arm_theta_%d", j);
    }
    printf(",drift_moving,drift_still\n");
    const long steps = (long)(T_END / DT + 0.5);
    for (long i = 0; i <= steps; ++i) {
        if (i % 100 == 0) {
            double a[3], b[3], th[4], thd[4], thdd[4];
            run_measure(&model, &x, &moving, a);
            run_measure(&model, &x, &still, b);
            pointing_reference(&x.o, moving.s.t, th, thd, thdd);
            const double *q = moving.s.theta;
            printf("%.1f,%.6e,%.6e,%.6e,%.6e,%.4f,%.4f,%.4f,%.4f,%.4f", moving.s.t, a[0], b[0],
                   a[1], b[1], q[0] * DEG, q[2] * DEG, q[3] * DEG, th[2] * DEG, th[3] * DEG);
            for (int j = 0; j < ST_ARM_JOINTS; ++j) {
                printf(",%.6f", q[4 + j]);
            }
            printf(",%.3e,%.3e\n", a[2], b[2]);
        }
        if (i < steps) {
            example_check(msd_step(&model, &moving.s, &moving.loads, DT, NULL, &moving.w, NULL),
                          "step", moving.s.t);
            example_check(msd_step(&model, &still.s, &still.loads, DT, NULL, &still.w, NULL),
                          "step", still.s.t);
        }
    }
    fprintf(stderr, "orbit 500 km, n = %.4e rad/s; %d links, %s rates; |L| = %.6f N m s\n",
            x.o.n, model.n,
            model.rates_method == MSD_RATES_ARTICULATED ? "articulated" : "Cholesky",
            moving.L0_norm);
    fprintf(stderr, "arm moving: bus attitude error up to %.4f deg, antenna pointing error up to "
                    "%.4f deg\n", moving.att_max, moving.point_max);
    fprintf(stderr, "arm still:  bus attitude error up to %.4f deg, antenna pointing error up to "
                    "%.4f deg\n", still.att_max, still.point_max);
    /* the momentum states against the bodies' motion: msd_momentum_inertial (about the inertial
     * origin, from P and L_I of the ORBIT form, constant to the bit without external loads) */
    double h[3], dh[3];
    example_check(msd_momentum_inertial(&model, &moving.s, NULL, h), "momentum", T_END);
    for (int i = 0; i < 3; ++i) {
        dh[i] = h[i] - moving.L0[i];
    }
    fprintf(stderr, "angular momentum of the bodies' motion, drift |L(t) - L(0)| / |L(0)| over "
                    "%.0f s (%ld RK4 steps of %.0f ms): %.2e arm moving, %.2e arm still; the "
                    "momentum states at the end minus the bodies' L(0): %.2e relative\n",
            T_END, steps, DT * 1e3, moving.drift_max, still.drift_max,
            st_norm(dh) / moving.L0_norm);
    return 0;
}
