/* test_gravity_orbit.c - motion under central-body gravity (msd_gravity.h): a circular orbit
 * stays circular, the pitch libration of an Earth-pointing body has the period of the formula,
 * and a link librates about its joint with the pivot inertia. Measured figures are printed to
 * stdout. */
#include "test_gravity.h"

/* ---- dynamics ---- */

typedef struct run_result {
    double max_radius_error;  /* max | |R_cm| - r0 | over the run, m */
    double end_radius_error;  /* at the end */
    int steps, evaluations;
} run_result;

static msd_step_options rk45(double tol)
{
    msd_step_options o;
    memset(&o, 0, sizeof(o));
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = tol;
    o.max_substeps = 100;
    return o;
}

/* One orbit of a circular 7000 km orbit (equatorial when J2 is on: v^2 = mu/r (1 + 3/2 J2
 * (Re/r)^2) keeps it circular) of a 1000 kg base with a 2-link arm, tumbling freely. */
static run_result circular_orbit(int use_j2, msd_form form, double tol, double dt)
{
    const msd_gravity g = earth(use_j2);
    tu_rng rng = {51};
    msd_body base;
    msd_link links[2];
    tu_random_model(&rng, 2, TU_AXES_RANDOM, &base, links);
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 2), MSD_OK);
    CHECK_STATUS(msd_model_set_form(&m, form), MSD_OK);
    double q[4], R0[3][3];
    tu_random_quat(&rng, q);
    tu_quat_matrix(q, R0);
    const double theta[2] = {0.4, -1.1};
    msd_state s;
    CHECK_STATUS(msd_state_set(&m, (const double[3]){0, 0, 0}, q, theta, NULL, 0.0, &s),
                 MSD_OK);
    double rcm_b[3];
    CHECK_STATUS(msd_center_of_mass(&m, &s, NULL, rcm_b, NULL), MSD_OK);
    const double r0 = R_LEO, ratio = g.radius / r0;
    const double v = sqrt(g.mu / r0 * (1.0 + (use_j2 ? 1.5 * g.j2 * ratio * ratio : 0.0)));
    const double v_in[3] = {0.0, v, 0.0};
    double r_o[3];
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    for (int i = 0; i < 3; ++i) {
        r_o[i] = (i == 0 ? r0 : 0.0) -
                 (R0[i][0] * rcm_b[0] + R0[i][1] * rcm_b[1] + R0[i][2] * rcm_b[2]);
        rates.v_base[i] = R0[0][i] * v_in[0] + R0[1][i] * v_in[1] + R0[2][i] * v_in[2];
    }
    /* a slow tumble; O_0 moves so that the centre of mass has exactly v: v_0 = v - w x r_cm */
    rates.w_base[0] = 1e-3;
    rates.w_base[2] = -2e-3;
    const double *w = rates.w_base;
    rates.v_base[0] -= w[1] * rcm_b[2] - w[2] * rcm_b[1];
    rates.v_base[1] -= w[2] * rcm_b[0] - w[0] * rcm_b[2];
    rates.v_base[2] -= w[0] * rcm_b[1] - w[1] * rcm_b[0];
    CHECK_STATUS(msd_state_set(&m, r_o, q, theta, &rates, 0.0, &s), MSD_OK);
    double v_cm[3];
    CHECK_STATUS(msd_center_of_mass(&m, &s, NULL, NULL, v_cm), MSD_OK);
    CHECK(v_dist(v_cm, (const double[3]){R0[0][0] * v_in[0] + R0[1][0] * v_in[1],
                                          R0[0][1] * v_in[0] + R0[1][1] * v_in[1],
                                          R0[0][2] * v_in[0] + R0[1][2] * v_in[1]}) < 1e-9);
    msd_loads ld;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    ld.callback = msd_gravity_load_callback;
    ld.user = (void *)&g;
    const msd_step_options o = rk45(tol);
    const double period = 2.0 * PI * r0 / v;
    run_result res = {0.0, 0.0, 0, 0};
    while (s.t < period - 1e-9) {
        msd_step_info info;
        const double h = fmin(dt, period - s.t);
        const msd_status st = msd_step(&m, &s, &ld, h, &o, &work, &info);
        CHECK_STATUS(st, MSD_OK);
        if (st != MSD_OK) {
            break;
        }
        res.steps++;
        res.evaluations += info.evaluations;
        double T[3], R[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, R), MSD_OK);
        res.end_radius_error = v_norm(R) - r0;
        res.max_radius_error = fmax(res.max_radius_error, fabs(res.end_radius_error));
    }
    return res;
}

static void circular_orbit_stays_circular(void)
{
    /* ORBIT form only: the PAPER form's states carry the orbital momentum and, with links, its
     * adaptive RK45 at this tolerance hits the sub-step cap at orbital speed even without
     * gravity (docs/orbit_form.md); the single body below runs in both forms */
    const double tol = 1e-12, dt = 10.0;
    for (int form = 1; form < 2; ++form) {
        for (int j2 = 0; j2 < 2; ++j2) {
            const run_result r = circular_orbit(j2, (msd_form)form, tol, dt);
            printf("  circular 7000 km orbit%s, %s form, RK45 tol %.0e, dt %.0f s: |R| - r0 "
                   "after one orbit %.3e m, max %.3e m (%d steps, %d evaluations)\n",
                   j2 ? " with J2 (equatorial)" : "", form ? "ORBIT" : "PAPER", tol, dt,
                   r.end_radius_error, r.max_radius_error, r.steps, r.evaluations);
            CHECK(r.max_radius_error < 1.0);
            CHECK(fabs(r.end_radius_error) < 1.0);
        }
    }
}

/* Shepperd: the quaternion of a rotation matrix. */
static void matrix_to_quat(double R[3][3], double q[4])
{
    const double tr = R[0][0] + R[1][1] + R[2][2];
    if (tr > 0.0) {
        const double s = 2.0 * sqrt(tr + 1.0);
        q[0] = s / 4.0;
        q[1] = (R[2][1] - R[1][2]) / s;
        q[2] = (R[0][2] - R[2][0]) / s;
        q[3] = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] > R[1][1] && R[0][0] > R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / s;
        q[1] = s / 4.0;
        q[2] = (R[0][1] + R[1][0]) / s;
        q[3] = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] > R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / s;
        q[1] = (R[0][1] + R[1][0]) / s;
        q[2] = s / 4.0;
        q[3] = (R[1][2] + R[2][1]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        q[0] = (R[1][0] - R[0][1]) / s;
        q[1] = (R[0][2] + R[2][0]) / s;
        q[2] = (R[1][2] + R[2][1]) / s;
        q[3] = s / 4.0;
    }
}

/* An Earth-pointing start on a circular orbit in the inertial xy plane (orbit normal +z):
 * body x along track, body z to nadir, body y = z x x = -orbit normal (the pitch axis), then
 * pitched by theta0 about body y; angular velocity the orbit rate n about the orbit normal. */
static void earth_pointing_state(const msd_model *m, double theta0, const double *theta,
                                 double n, msd_state *s)
{
    const double c = cos(theta0), sn = sin(theta0);
    const double L[3][3] = {{0.0, 0.0, -1.0}, {1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}};
    const double Ry[3][3] = {{c, 0.0, sn}, {0.0, 1.0, 0.0}, {-sn, 0.0, c}};
    double R0[3][3], q[4], Rq[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            R0[i][j] = L[i][0] * Ry[0][j] + L[i][1] * Ry[1][j] + L[i][2] * Ry[2][j];
        }
    }
    matrix_to_quat(R0, q);
    tu_quat_matrix(q, Rq);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            CHECK(fabs(Rq[i][j] - R0[i][j]) < 1e-15);
        }
    }
    const double r[3] = {R_LEO, 0.0, 0.0}, v_in[3] = {0.0, n * R_LEO, 0.0}, w_in[3] = {0, 0, n};
    msd_rates rates;
    memset(&rates, 0, sizeof(rates));
    for (int i = 0; i < 3; ++i) {
        rates.v_base[i] = R0[0][i] * v_in[0] + R0[1][i] * v_in[1] + R0[2][i] * v_in[2];
        rates.w_base[i] = R0[0][i] * w_in[0] + R0[1][i] * w_in[1] + R0[2][i] * w_in[2];
    }
    CHECK_STATUS(msd_state_set(m, r, q, theta, &rates, 0.0, s), MSD_OK);
}

/* The pitch angle of body z from nadir, positive toward the along-track direction. */
static double pitch_angle(const msd_state *s)
{
    double R0[3][3];
    tu_quat_matrix(s->q_base, R0);
    const double rn = v_norm(s->r_inertial);
    const double u[3] = {s->r_inertial[0] / rn, s->r_inertial[1] / rn, s->r_inertial[2] / rn};
    const double along[3] = {-u[1], u[0], 0.0}; /* z x u */
    const double zb[3] = {R0[0][2], R0[1][2], R0[2][2]};
    const double za = zb[0] * along[0] + zb[1] * along[1] + zb[2] * along[2];
    const double zn = -(zb[0] * u[0] + zb[1] * u[1] + zb[2] * u[2]);
    return atan2(za, zn);
}

/* Period from the zero crossings (linear interpolation) of an angle sampled every step. */
typedef struct crossings {
    int count;
    double first, last, prev_t, prev_x;
} crossings;

static void crossings_add(crossings *c, double t, double x, int started)
{
    if (started && ((c->prev_x < 0.0) != (x < 0.0))) {
        const double tc = c->prev_t + (t - c->prev_t) * c->prev_x / (c->prev_x - x);
        if (c->count == 0) {
            c->first = tc;
        }
        c->last = tc;
        c->count++;
    }
    c->prev_t = t;
    c->prev_x = x;
}

static double crossings_period(const crossings *c)
{
    return c->count > 1 ? 2.0 * (c->last - c->first) / (double)(c->count - 1) : 0.0;
}

/* Pitch libration of an Earth-pointing body. With x along track (roll), y the orbit normal
 * (pitch) and z radial (yaw), a pitch angle theta turns the radial direction in the body to
 * (sin theta, 0, cos theta): the gradient torque about y is 3 n^2 (u x J u)_y =
 * -3 n^2 (Ix - Iz) sin theta cos theta, so Iy theta'' = -3 n^2 (Ix - Iz) theta and
 * omega = n sqrt(3 (Ix - Iz) / Iy): the roll-minus-yaw difference over the pitch inertia.
 * Iy > Ix > Iz (Lagrange region) keeps roll and yaw at rest; amplitude 0.01 rad (the
 * nonlinear correction to the period, (theta0/2)^2, is 2.5e-5). */
static void pitch_libration(msd_form form)
{
    const msd_gravity g = earth(0);
    const double Ix = 800.0, Iy = 1000.0, Iz = 400.0;
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 500.0;
    base.inertia[0][0] = Ix;
    base.inertia[1][1] = Iy;
    base.inertia[2][2] = Iz;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
    CHECK_STATUS(msd_model_set_form(&m, form), MSD_OK);
    const double n = sqrt(g.mu / (R_LEO * R_LEO * R_LEO));
    const double expected = 2.0 * PI / (n * sqrt(3.0 * (Ix - Iz) / Iy));
    msd_state s;
    earth_pointing_state(&m, 0.01, NULL, n, &s);
    msd_loads ld;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    ld.callback = msd_gravity_load_callback;
    ld.user = (void *)&g;
    const msd_step_options o = rk45(1e-12);
    crossings c;
    memset(&c, 0, sizeof(c));
    crossings_add(&c, s.t, pitch_angle(&s), 0);
    double roll_yaw = 0.0;
    while (s.t < 3.3 * expected) {
        const msd_status st = msd_step(&m, &s, &ld, 10.0, &o, &work, NULL);
        CHECK_STATUS(st, MSD_OK);
        if (st != MSD_OK) {
            break;
        }
        crossings_add(&c, s.t, pitch_angle(&s), 1);
        double R0[3][3];
        tu_quat_matrix(s.q_base, R0);
        roll_yaw = fmax(roll_yaw, fabs(R0[2][1] + 1.0)); /* body y stays -orbit normal */
    }
    const double period = crossings_period(&c);
    printf("  pitch libration, %s form: period %.3f s, formula %.3f s, error %.2e (%d "
           "crossings); 1 - |y_b . z| %.1e\n",
           form ? "ORBIT" : "PAPER", period, expected, period / expected - 1.0, c.count,
           roll_yaw);
    CHECK(c.count >= 6);
    CHECK(fabs(period / expected - 1.0) < 1e-3);
    CHECK(roll_yaw < 1e-6);
}

/* The effect on a joint: a 10 m, 10 kg rod hanging to nadir from a pin at the centre of mass
 * of a 1e7 kg Earth-pointing base, pin along the orbit normal. In the pin's free fall the
 * tidal field is linear from the pin, so the rod librates like a body of inertia J_p about
 * the pin: omega = n sqrt(3 (J_p,x - J_p,z) / J_p,y) with J_p = J_c + m (|c|^2 1 - c c^T).
 * That comes out of the point-mass force at the rod's centre of mass (the tidal force through
 * the lever arm) plus its couple, through the joint's composite loads. */
static void link_libration(msd_form form)
{
    const msd_gravity g = earth(0);
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 1e7;
    base.inertia[0][0] = 8e9;
    base.inertia[1][1] = 1e10;
    base.inertia[2][2] = 4e9;
    msd_link link;
    memset(&link, 0, sizeof(link));
    link.q[0] = 1.0;
    link.axis[1] = 1.0;
    const double mr = 10.0, len = 10.0;
    link.body.mass = mr;
    link.body.com[2] = len / 2.0;
    link.body.inertia[0][0] = mr * len * len / 12.0;
    link.body.inertia[1][1] = mr * len * len / 12.0;
    link.body.inertia[2][2] = 0.1;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    CHECK_STATUS(msd_model_set_form(&m, form), MSD_OK);
    const double c2 = (len / 2.0) * (len / 2.0);
    const double Jpx = link.body.inertia[0][0] + mr * c2, Jpy = link.body.inertia[1][1] + mr * c2;
    const double Jpz = link.body.inertia[2][2];
    const double n = sqrt(g.mu / (R_LEO * R_LEO * R_LEO));
    const double expected = 2.0 * PI / (n * sqrt(3.0 * (Jpx - Jpz) / Jpy));
    const double theta0[1] = {0.01};
    msd_state s;
    earth_pointing_state(&m, 0.0, theta0, n, &s);
    msd_loads ld;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    ld.callback = msd_gravity_load_callback;
    ld.user = (void *)&g;
    const msd_step_options o = rk45(1e-12);
    crossings c;
    memset(&c, 0, sizeof(c));
    crossings_add(&c, s.t, s.theta[0], 0);
    double base_pitch = 0.0;
    while (s.t < 3.3 * expected) {
        const msd_status st = msd_step(&m, &s, &ld, 10.0, &o, &work, NULL);
        CHECK_STATUS(st, MSD_OK);
        if (st != MSD_OK) {
            break;
        }
        crossings_add(&c, s.t, s.theta[0], 1);
        base_pitch = fmax(base_pitch, fabs(pitch_angle(&s)));
    }
    const double period = crossings_period(&c);
    printf("  link libration about its joint, %s form: period %.3f s, pivot-inertia formula "
           "%.3f s, error %.2e; base pitch stays below %.1e rad\n",
           form ? "ORBIT" : "PAPER", period, expected, period / expected - 1.0, base_pitch);
    CHECK(c.count >= 6);
    CHECK(fabs(period / expected - 1.0) < 1e-3);
}

static void pitch_libration_period_matches_formula(void)
{
    pitch_libration(MSD_FORM_PAPER);
    pitch_libration(MSD_FORM_ORBIT);
}

static void link_libration_about_joint_matches_pivot_inertia(void)
{
    link_libration(MSD_FORM_ORBIT); /* a chain in orbit: the ORBIT form (see above) */
}

int main(void)
{
    printf("test_gravity_orbit: high-precision reference in %s\n", HP_NAME);
    RUN(circular_orbit_stays_circular);
    RUN(pitch_libration_period_matches_formula);
    RUN(link_libration_about_joint_matches_pivot_inertia);
    return TU_RESULT();
}
