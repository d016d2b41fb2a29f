/* sim_core.c - the simulation shared by msd-sim and msd-mc (sim_core.h). */
#include "sim_core.h"

#include "msd_kinematics.h"
#include "msd_urdf.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* The wheel motor torques of the scenario at time t and base attitude q, rate w (base frame):
 * the scripted ones, then the attitude hold (base torque tau = -kp sg vec(q0* q) - kd w,
 * sg = 2 sign(scalar); each wheel -a_i . tau). */
static void wheel_torques(const sim_core *x, const msd_model *m, double t, const double q[4],
                          const double w[3], double *u)
{
    scenario_add_wheel_torques(&x->sc, t, u);
    if (!x->sc.wheel_hold) {
        return;
    }
    const double *a = x->q_hold;
    /* q_err = conj(q0) q */
    const double e0 = a[0] * q[0] + a[1] * q[1] + a[2] * q[2] + a[3] * q[3];
    const double e[3] = {a[0] * q[1] - q[0] * a[1] - (a[2] * q[3] - a[3] * q[2]),
                         a[0] * q[2] - q[0] * a[2] - (a[3] * q[1] - a[1] * q[3]),
                         a[0] * q[3] - q[0] * a[3] - (a[1] * q[2] - a[2] * q[1])};
    const double sg = e0 >= 0.0 ? 2.0 : -2.0;
    double tau[3];
    for (int i = 0; i < 3; ++i) {
        tau[i] = -x->sc.hold_kp * sg * e[i] - x->sc.hold_kd * w[i];
    }
    for (int k = 0; k < m->n_wheels; ++k) {
        const double *ax = m->wheel_axis[k];
        u[k] += -(ax[0] * tau[0] + ax[1] * tau[1] + ax[2] * tau[2]);
    }
}

int sim_core_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                   const double *Ja, msd_loads *ld, void *user)
{
    sim_core *x = user;
    if (x->sc.gravity && msd_gravity_loads(&x->gravity, m, s, ld) != MSD_OK) {
        return 1;
    }
    if (scenario_add_loads(&x->sc, m, s->t, ld) != MSD_OK) {
        return 1;
    }
    if (m->n_wheels > 0) {
        wheel_torques(x, m, s->t, s->q_base, r->w_base, ld->u_wheel);
    }
    return x->control ? msd_control_load_callback(m, s, r, Ja, ld, &x->ctrl) : 0;
}

static const double DEG_RAD = 0.017453292519943295; /* pi / 180 */

void sim_core_orbit_state(double mu, double a, double e, double inc, double node, double arg,
                          double nu, double r[3], double v[3])
{
    const double p = a * (1.0 - e * e);
    const double cn = cos(nu * DEG_RAD), sn = sin(nu * DEG_RAD);
    const double rr = p / (1.0 + e * cn);
    const double rp[2] = {rr * cn, rr * sn};
    const double vs = sqrt(mu / p);
    const double vp[2] = {vs * -sn, vs * (e + cn)};
    const double cO = cos(node * DEG_RAD), sO = sin(node * DEG_RAD);
    const double ci = cos(inc * DEG_RAD), si = sin(inc * DEG_RAD);
    const double cw = cos(arg * DEG_RAD), sw = sin(arg * DEG_RAD);
    /* perifocal -> inertial: Rz(node) Rx(inc) Rz(arg), first two columns */
    const double P[3] = {cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si};
    const double Q[3] = {-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si};
    for (int i = 0; i < 3; ++i) {
        r[i] = P[i] * rp[0] + Q[i] * rp[1];
        v[i] = P[i] * vp[0] + Q[i] * vp[1];
    }
}

static void quat_mul(const double a[4], const double b[4], double out[4])
{
    const double o[4] = {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                         a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                         a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                         a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
    memcpy(out, o, sizeof(o));
}

/* R(q), inertial <- body: x_a = R x_b. */
static void quat_matrix(const double q[4], double R[3][3])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0][0] = 1.0 - 2.0 * (y * y + z * z);
    R[0][1] = 2.0 * (x * y - w * z);
    R[0][2] = 2.0 * (x * z + w * y);
    R[1][0] = 2.0 * (x * y + w * z);
    R[1][1] = 1.0 - 2.0 * (x * x + z * z);
    R[1][2] = 2.0 * (y * z - w * x);
    R[2][0] = 2.0 * (x * z - w * y);
    R[2][1] = 2.0 * (y * z + w * x);
    R[2][2] = 1.0 - 2.0 * (x * x + y * y);
}

/* A rotation matrix to a quaternion (Shepperd: the largest of the four squares first). */
static void matrix_quat(double R[3][3], double q[4])
{
    const double tr = R[0][0] + R[1][1] + R[2][2];
    if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[2][1] - R[1][2]) / s;
        q[2] = (R[0][2] - R[2][0]) / s;
        q[3] = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[0][1] + R[1][0]) / s;
        q[3] = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / s;
        q[1] = (R[0][1] + R[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[1][2] + R[2][1]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        q[0] = (R[1][0] - R[0][1]) / s;
        q[1] = (R[0][2] + R[2][0]) / s;
        q[2] = (R[1][2] + R[2][1]) / s;
        q[3] = 0.25 * s;
    }
    if (q[0] < 0.0) {
        for (int i = 0; i < 4; ++i) {
            q[i] = -q[i];
        }
    }
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    const double o[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    memcpy(c, o, sizeof(o));
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

int sim_core_lvlh(const double r[3], const double v[3], double q_il[4])
{
    double h[3];
    cross3(r, v, h);
    const double rn = norm3(r), hn = norm3(h);
    if (!(rn > 0.0) || !(hn > 0.0) || !isfinite(rn) || !isfinite(hn)) {
        return 0;
    }
    double z[3], y[3], xa[3], R[3][3];
    for (int i = 0; i < 3; ++i) {
        z[i] = -r[i] / rn;
        y[i] = -h[i] / hn;
    }
    cross3(y, z, xa);
    for (int i = 0; i < 3; ++i) {
        R[i][0] = xa[i];
        R[i][1] = y[i];
        R[i][2] = z[i];
    }
    matrix_quat(R, q_il);
    return 1;
}

/* x = R^T a (inertial to body components). */
static void rotate_t(double R[3][3], const double a[3], double x[3])
{
    for (int i = 0; i < 3; ++i) {
        x[i] = R[0][i] * a[0] + R[1][i] * a[1] + R[2][i] * a[2];
    }
}

/* Controller from the scenario: gains and limits (all joints, then per joint), points. */
static msd_status setup_control(sim_core *x)
{
    msd_status st = msd_control_init(&x->ctrl, &x->model, &x->state);
    for (int j = 0; j <= x->model.n && st == MSD_OK; ++j) {
        if (x->sc.natural_set[j]) {
            st = msd_control_set_natural(&x->ctrl, j == 0 ? MSD_CONTROL_ALL : j, x->sc.wn[j],
                                         x->sc.zeta[j]);
        }
        if (st == MSD_OK && x->sc.limits_set[j]) {
            st = msd_control_set_limits(&x->ctrl, j == 0 ? MSD_CONTROL_ALL : j, x->sc.u_max[j],
                                        x->sc.rate_max[j], x->sc.accel_max[j]);
        }
    }
    if (st == MSD_OK && x->sc.points > 0) {
        st = msd_control_set_script(&x->ctrl, x->sc.point, x->sc.points);
    }
    return st;
}

msd_status sim_core_setup(sim_core *x, const char **stage)
{
    const scenario *sc = &x->sc;
    *stage = "wheels";
    msd_status st = MSD_OK;
    for (int i = 0; i < sc->wheels && st == MSD_OK; ++i) {
        st = msd_model_add_wheel(&x->model, sc->wheel_axis[i], sc->wheel_inertia[i],
                                 sc->wheel_friction[i]);
    }
    if (st != MSD_OK) {
        return st;
    }
    *stage = "initial state";
    st = msd_model_set_form(&x->model, (msd_form)sc->form);
    if (st == MSD_OK) {
        st = msd_model_set_rates_method(&x->model, (msd_rates_method)sc->rates_method);
    }
    msd_gravity_earth(&x->gravity);
    x->gravity.mu = sc->mu;
    x->gravity.radius = sc->radius;
    x->gravity.j2 = sc->j2;
    x->gravity.use_j2 = sc->gravity == 2;
    msd_rates v0;
    memset(&v0, 0, sizeof(v0));
    memcpy(v0.v_base, sc->velocity, sizeof(v0.v_base));
    memcpy(v0.w_base, sc->angular_velocity, sizeof(v0.w_base));
    memcpy(v0.thetadot, sc->thetadot, sizeof(v0.thetadot));
    memcpy(v0.wheel_rate, sc->wheel_speed, sizeof(v0.wheel_rate));
    double r0[3], q0[4];
    memcpy(r0, sc->position, sizeof(r0));
    memcpy(q0, sc->attitude, sizeof(q0));
    if (sc->orbit) {
        const double a = sc->orbit == 2 ? sc->radius + sc->orbit_a : sc->orbit_a;
        if (!(sc->orbit_e >= 0.0 && sc->orbit_e < 1.0) || !(a * (1.0 - sc->orbit_e) > 0.0) ||
            !isfinite(a)) {
            return MSD_ERR_OPTION; /* (a sampled orbit: msd-mc) */
        }
        double ro[3], vo[3], R[3][3], vb[3];
        sim_core_orbit_state(sc->mu, a, sc->orbit_e, sc->orbit_i, sc->orbit_node, sc->orbit_arg,
                             sc->orbit_nu, ro, vo);
        double w_l[3] = {0.0, 0.0, 0.0};
        if (sc->attitude_lvlh) {
            double q_il[4], h[3];
            if (!sim_core_lvlh(ro, vo, q_il)) {
                return MSD_ERR_NONFINITE;
            }
            quat_mul(q_il, sc->attitude, q0);
            cross3(ro, vo, h);
            const double r2 = ro[0] * ro[0] + ro[1] * ro[1] + ro[2] * ro[2];
            for (int i = 0; i < 3; ++i) {
                w_l[i] = h[i] / r2;
            }
        }
        quat_matrix(q0, R);
        rotate_t(R, vo, vb);
        for (int i = 0; i < 3; ++i) {
            r0[i] = ro[i] + sc->position[i];
            v0.v_base[i] = vb[i] + sc->velocity[i];
        }
        if (sc->attitude_lvlh) {
            double wb[3];
            rotate_t(R, w_l, wb);
            for (int i = 0; i < 3; ++i) {
                v0.w_base[i] = wb[i] + sc->angular_velocity[i];
            }
        }
    }
    if (st == MSD_OK) {
        st = msd_state_set(&x->model, r0, q0, sc->theta, &v0, 0.0, &x->state);
    }
    if (st != MSD_OK) {
        return st;
    }
    memcpy(x->q_hold, x->state.q_base, sizeof(x->q_hold));
    x->control = sc->control;
    if (x->control) {
        *stage = "controller";
        st = setup_control(x);
        if (st != MSD_OK) {
            return st;
        }
    }
    /* the events by time, lines in order for equal times (insertion sort: stable) */
    for (int i = 0; i < sc->events; ++i) {
        int j = i;
        while (j > 0 && sc->event[x->event_order[j - 1]].t > sc->event[i].t) {
            x->event_order[j] = x->event_order[j - 1];
            --j;
        }
        x->event_order[j] = i;
        x->event_removed[i] = 0.0;
    }
    x->events_done = 0;
    msd_loads_zero(&x->loads);
    x->loads.callback = sim_core_loads;
    x->loads.user = x;
    return MSD_OK;
}

static const msd_body *body_props(const msd_model *m, int k)
{
    return k == 0 ? &m->base : &m->link[k - 1].body;
}

/* The second moments about the body origin of a body (its inertia about its own centre of
 * mass, parallel axes). */
static void inertia_about_origin(const msd_body *b, double J[3][3])
{
    const double *c = b->com;
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            J[i][j] = b->inertia[i][j] + b->mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
        }
    }
}

static msd_status apply_event(sim_core *x, const scenario_event *e)
{
    msd_model *m = &x->model;
    if (e->kind == SCENARIO_CAPTURE) {
        double vt[3], wt[3];
        msd_status st = msd_point_velocity(m, &x->state, e->body, e->point, vt, wt);
        if (st != MSD_OK) {
            return st;
        }
        for (int i = 0; i < 3; ++i) {
            vt[i] += e->v[i];
            wt[i] += e->w[i];
        }
        return msd_capture(m, &x->state, e->body, &e->props, vt, wt);
    }
    /* release: the remaining body is the body minus the part (mass, first and second moments
     * about the body origin) */
    const msd_body *b = body_props(m, e->body), *p = &e->props;
    msd_body rem = *b;
    rem.mass = b->mass - p->mass;
    if (!(rem.mass > 0.0)) {
        return MSD_ERR_MASS;
    }
    double Jb[3][3], Jp[3][3], Jr[3][3];
    inertia_about_origin(b, Jb);
    inertia_about_origin(p, Jp);
    for (int i = 0; i < 3; ++i) {
        rem.com[i] = (b->mass * b->com[i] - p->mass * p->com[i]) / rem.mass;
    }
    const double *c = rem.com;
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Jr[i][j] = Jb[i][j] - Jp[i][j];
            rem.inertia[i][j] = Jr[i][j] - rem.mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
        }
    }
    return msd_release(m, &x->state, e->body, &rem, p, NULL, NULL);
}

/* A mass change under way: the body to the mass of time t (centre of mass kept, inertia
 * scaled with the mass). */
static msd_status apply_mass_change(sim_core *x, int idx, const scenario_event *e)
{
    const double since = x->state.t - e->t;
    const double target = e->rate * (since < 0.0 ? 0.0 : since < e->duration ? since : e->duration);
    const double delta = target - x->event_removed[idx];
    if (!(delta > 0.0)) {
        return MSD_OK;
    }
    msd_body nb = *body_props(&x->model, e->body);
    const double f = (nb.mass - delta) / nb.mass;
    nb.mass -= delta;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            nb.inertia[i][j] *= f;
        }
    }
    const msd_status st = msd_change_body(&x->model, &x->state, e->body, &nb,
                                          e->keep_momenta ? MSD_CHANGE_KEEP_MOMENTA
                                                          : MSD_CHANGE_KEEP_RATES);
    if (st == MSD_OK) {
        x->event_removed[idx] = target;
    }
    return st;
}

msd_status sim_core_events(sim_core *x, double dt, int *line)
{
    const scenario *sc = &x->sc;
    const double t = x->state.t + 1e-6 * dt;
    /* events started before, in order: the mass changes under way */
    for (int k = 0; k < x->events_done; ++k) {
        const int i = x->event_order[k];
        if (sc->event[i].kind == SCENARIO_MASS_CHANGE) {
            const msd_status st = apply_mass_change(x, i, &sc->event[i]);
            if (st != MSD_OK) {
                *line = sc->event[i].line;
                return st;
            }
        }
    }
    while (x->events_done < sc->events && sc->event[x->event_order[x->events_done]].t <= t) {
        const int i = x->event_order[x->events_done];
        const scenario_event *e = &sc->event[i];
        const msd_status st = e->kind == SCENARIO_MASS_CHANGE ? apply_mass_change(x, i, e)
                                                              : apply_event(x, e);
        if (st != MSD_OK) {
            *line = e->line;
            return st;
        }
        x->events_done++;
    }
    return MSD_OK;
}

msd_step_options sim_core_options(int rk45, double tol, int max_substeps)
{
    msd_step_options opt = msd_step_options_default();
    if (rk45) {
        opt.method = MSD_RK45;
        opt.adaptive = tol > 0.0;
        opt.tol = tol;
        opt.max_substeps = max_substeps;
    }
    return opt;
}

long sim_core_steps(double t_end, double dt)
{
    const double q = t_end / dt - 1e-9;
    if (!(q <= (double)SIM_MAX_STEPS)) {
        return 0; /* too many, or not a number */
    }
    const double c = ceil(q);
    return c < 1.0 ? 1 : (long)c;
}

long sim_core_row_stride(double every, double dt, long steps)
{
    if (!(every > 0.0)) {
        return 1;
    }
    const double r = floor(every / dt + 0.5);
    if (!(r <= (double)steps)) {
        return steps > 0 ? steps : 1;
    }
    return r < 1.0 ? 1 : (long)r;
}

double sim_core_step_length(long i, long steps, const msd_state *s, double t_end, double dt)
{
    if (i != steps) {
        return dt;
    }
    const double h = (t_end - s->t) - s->t_lo;
    const double slack = 4.0 * (nextafter(fabs(t_end), INFINITY) - fabs(t_end));
    return h > 0.0 && fabs(h - dt) > slack ? h : dt;
}

void sim_core_write_header(const sim_core *x, FILE *out, int rk45)
{
    const int n = x->model.n;
    fprintf(out, "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz");
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",theta_%d", k);
    }
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",thetadot_%d", k);
    }
    for (int k = 1; k <= n; ++k) {
        fprintf(out, ",u_%d", k);
    }
    fprintf(out, ",energy,px,py,pz,hx,hy,hz");
    if (x->sc.gravity || x->sc.orbit) {
        fprintf(out, ",radius,lvlh_qw,lvlh_qx,lvlh_qy,lvlh_qz");
    }
    for (int k = 1; k <= x->model.n_wheels; ++k) {
        fprintf(out, ",wheel_rate_%d", k);
    }
    for (int k = 1; k <= x->model.n_wheels; ++k) {
        fprintf(out, ",wheel_u_%d", k);
    }
    if (x->sc.events > 0) {
        fprintf(out, ",events");
    }
    fprintf(out, "%s\n", rk45 ? ",rk45_err" : "");
}

msd_status sim_core_write_row(sim_core *x, FILE *out, const msd_step_info *info, int rk45)
{
    const int n = x->model.n;
    msd_rates r;
    double r0[3], T, p[3], h[3];
    msd_status st = msd_rates_get(&x->model, &x->state, &x->work, &r);
    if (st == MSD_OK) {
        st = msd_base_position(&x->model, &x->state, &x->work, r0);
    }
    if (st == MSD_OK) {
        st = msd_kinetic_energy(&x->model, &x->state, &x->work, &T);
    }
    if (st == MSD_OK) {
        st = msd_momentum_inertial(&x->model, &x->state, p, h);
    }
    double q_lb[4] = {0.0, 0.0, 0.0, 0.0};
    const int orbit_cols = x->sc.gravity || x->sc.orbit;
    if (st == MSD_OK && orbit_cols) {
        double R[3][3], v[3], q_il[4];
        quat_matrix(x->state.q_base, R);
        for (int i = 0; i < 3; ++i) {
            v[i] = R[i][0] * r.v_base[0] + R[i][1] * r.v_base[1] + R[i][2] * r.v_base[2];
        }
        if (sim_core_lvlh(r0, v, q_il)) {
            const double conj[4] = {q_il[0], -q_il[1], -q_il[2], -q_il[3]};
            quat_mul(conj, x->state.q_base, q_lb);
        } else {
            st = MSD_ERR_NONFINITE;
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    const msd_state *s = &x->state;
    const int g = x->exact ? 17 : 15, gt = x->exact ? 17 : 9;
    fprintf(out, "%.*g,%.*g,%.*g,%.*g,%.*g,%.*g,%.*g,%.*g", gt, s->t, g, r0[0], g, r0[1], g,
            r0[2], g, s->q_base[0], g, s->q_base[1], g, s->q_base[2], g, s->q_base[3]);
    fprintf(out, ",%.*g,%.*g,%.*g,%.*g,%.*g,%.*g", g, r.v_base[0], g, r.v_base[1], g,
            r.v_base[2], g, r.w_base[0], g, r.w_base[1], g, r.w_base[2]);
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.*g", g, s->theta[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.*g", g, r.thetadot[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.*g", gt, x->control && x->ctrl.has_last ? x->ctrl.u_last[k] : 0.0);
    }
    fprintf(out, ",%.*g,%.*g,%.*g,%.*g,%.*g,%.*g,%.*g", g, T, g, p[0], g, p[1], g, p[2], g,
            h[0], g, h[1], g, h[2]);
    if (orbit_cols) {
        fprintf(out, ",%.*g,%.*g,%.*g,%.*g,%.*g", g, norm3(r0), g, q_lb[0], g, q_lb[1], g,
                q_lb[2], g, q_lb[3]);
    }
    const int nw = x->model.n_wheels;
    if (nw > 0) {
        double u[MSD_MAX_WHEELS] = {0.0};
        wheel_torques(x, &x->model, s->t, s->q_base, r.w_base, u);
        for (int k = 0; k < nw; ++k) {
            fprintf(out, ",%.*g", g, r.wheel_rate[k]);
        }
        for (int k = 0; k < nw; ++k) {
            fprintf(out, ",%.*g", gt, u[k]);
        }
    }
    if (x->sc.events > 0) {
        fprintf(out, ",%d", x->events_done);
    }
    if (rk45) {
        fprintf(out, ",%.*g", x->exact ? 17 : 6, info != NULL ? info->err_norm : 0.0);
    }
    fputc('\n', out);
    return MSD_OK;
}

int sim_read_file(const char *path, char *buf, size_t cap, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return 0;
    }
    const size_t got = fread(buf, 1, cap + 1, f);
    const int err = ferror(f);
    fclose(f);
    if (err) {
        fprintf(stderr, "%s: read error\n", path);
        return 0;
    }
    if (got > cap) {
        fprintf(stderr, "%s: larger than %zu bytes\n", path, cap);
        return 0;
    }
    *len = got;
    return 1;
}

int sim_load_urdf(msd_urdf_parser *p, const char *prog, const char *path, int mimic_error,
                  msd_model *model)
{
    msd_urdf_options uopt;
    memset(&uopt, 0, sizeof(uopt));
    uopt.mimic_error = mimic_error;
    msd_urdf_error uerr;
    if (msd_urdf_load_file_opt(p, path, &uopt, model, &uerr) != MSD_OK) {
        fprintf(stderr, "%s\n", uerr.message);
        return 0;
    }
    const int count = msd_urdf_warning_count(p);
    int shown = 0;
    for (int i = 0; i < count; ++i) {
        const char *w = msd_urdf_warning(p, i);
        if (w != NULL) {
            fprintf(stderr, "%s: warning: %s\n", prog, w);
            ++shown;
        }
    }
    if (count > shown) {
        fprintf(stderr, "%s: warning: %s: %d more warnings not shown\n", prog, path, count - shown);
    }
    return 1;
}
