/* sim_core.c - the simulation shared by msd-sim and msd-mc (sim_core.h). */
#include "sim_core.h"

#include "msd_urdf.h"

#include <errno.h>
#include <math.h>
#include <string.h>

int sim_core_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                   const double *Ja, msd_loads *ld, void *user)
{
    sim_core *x = user;
    if (scenario_add_loads(&x->sc, m, s->t, ld) != MSD_OK) {
        return 1;
    }
    return x->control ? msd_control_load_callback(m, s, r, Ja, ld, &x->ctrl) : 0;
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
    *stage = "initial state";
    msd_status st = msd_model_set_form(&x->model, (msd_form)x->sc.form);
    if (st == MSD_OK) {
        st = msd_model_set_rates_method(&x->model, (msd_rates_method)x->sc.rates_method);
    }
    msd_rates v0;
    memset(&v0, 0, sizeof(v0));
    memcpy(v0.v_base, x->sc.velocity, sizeof(v0.v_base));
    memcpy(v0.w_base, x->sc.angular_velocity, sizeof(v0.w_base));
    memcpy(v0.thetadot, x->sc.thetadot, sizeof(v0.thetadot));
    if (st == MSD_OK) {
        st = msd_state_set(&x->model, x->sc.position, x->sc.attitude, x->sc.theta, &v0, 0.0,
                           &x->state);
    }
    if (st != MSD_OK) {
        return st;
    }
    x->control = x->sc.control;
    if (x->control) {
        *stage = "controller";
        st = setup_control(x);
        if (st != MSD_OK) {
            return st;
        }
    }
    msd_loads_zero(&x->loads);
    x->loads.callback = sim_core_loads;
    x->loads.user = x;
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

double sim_core_step_length(long i, long steps, double t, double t_end, double dt)
{
    const double h = i == steps ? t_end - t : dt;
    return h > 0.0 ? h : dt;
}

void sim_core_write_header(FILE *out, int n, int rk45)
{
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
    fprintf(out, ",energy,px,py,pz,hx,hy,hz%s\n", rk45 ? ",rk45_err" : "");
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
    if (st != MSD_OK) {
        return st;
    }
    const msd_state *s = &x->state;
    fprintf(out, "%.9g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", s->t, r0[0], r0[1], r0[2],
            s->q_base[0], s->q_base[1], s->q_base[2], s->q_base[3]);
    fprintf(out, ",%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", r.v_base[0], r.v_base[1], r.v_base[2],
            r.w_base[0], r.w_base[1], r.w_base[2]);
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.15g", s->theta[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.15g", r.thetadot[k]);
    }
    for (int k = 0; k < n; ++k) {
        fprintf(out, ",%.9g", x->control && x->ctrl.has_last ? x->ctrl.u_last[k] : 0.0);
    }
    fprintf(out, ",%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g", T, p[0], p[1], p[2], h[0], h[1],
            h[2]);
    if (rk45) {
        fprintf(out, ",%.6g", info != NULL ? info->err_norm : 0.0);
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
