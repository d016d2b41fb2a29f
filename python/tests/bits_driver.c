/* bits_driver.c - the C side of python/tests/test_bits.py: runs fixed scenarios through the
 * library's C API and prints every result as "name v1 v2 ...", each double in C99 %a (exact).
 * The test runs the same scenarios through the Python binding and compares bit for bit.
 *   msd_py_bits urdf MODEL.urdf   controller + J2 gravity, ORBIT form, RK4 then adaptive RK45;
 *                                 diagnostics, Jacobians, inverse dynamics, linearisation
 *   msd_py_bits nutation          the nutation-damper satellite from arrays: second-order form
 *                                 and its eigenvalues */
#include "msd_control.h"
#include "msd_gravity.h"
#include "msd_robotics.h"
#include "msd_urdf.h"

#include "../../models/nutation_damper_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void check(msd_status st, const char *what)
{
    if (st != MSD_OK) {
        fprintf(stderr, "msd_py_bits: %s: %s\n", what, msd_status_str(st));
        exit(1);
    }
}

static void put(const char *name, const double *x, int count)
{
    printf("%s", name);
    for (int i = 0; i < count; ++i) {
        printf(" %a", x[i]);
    }
    printf("\n");
}

static void put_state(const char *tag, const msd_model *m, const msd_state *s)
{
    char name[64];
    snprintf(name, sizeof(name), "%s.t", tag);
    put(name, &s->t, 1);
    snprintf(name, sizeof(name), "%s.P0", tag);
    put(name, s->P0, 3);
    snprintf(name, sizeof(name), "%s.H0", tag);
    put(name, s->H0, 3);
    snprintf(name, sizeof(name), "%s.Ha", tag);
    put(name, s->Ha, m->n);
    snprintf(name, sizeof(name), "%s.r_inertial", tag);
    put(name, s->r_inertial, 3);
    snprintf(name, sizeof(name), "%s.q_base", tag);
    put(name, s->q_base, 4);
    snprintf(name, sizeof(name), "%s.theta", tag);
    put(name, s->theta, m->n);
}

static int urdf_case(const char *path)
{
    static msd_urdf_parser p;
    static msd_model m;
    static msd_state s;
    static msd_work w;
    static msd_control c;
    static msd_loads l;
    static msd_gravity g;
    msd_urdf_error err;
    if (msd_urdf_load_file(&p, path, &m, &err) != MSD_OK) {
        fprintf(stderr, "msd_py_bits: %s\n", err.message);
        return 1;
    }
    const int n = m.n;
    check(msd_model_set_form(&m, MSD_FORM_ORBIT), "form");
    const double r0[3] = {7.0e6, 1.0e3, -2.0e3};
    const double qn = sqrt(0.9 * 0.9 + 0.1 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3);
    const double q0[4] = {0.9 / qn, 0.1 / qn, 0.2 / qn, 0.3 / qn};
    double theta[MSD_MAX_LINKS], target[MSD_MAX_LINKS];
    msd_rates v;
    memset(&v, 0, sizeof(v));
    v.v_base[1] = 7500.0;
    v.w_base[0] = 0.01;
    v.w_base[1] = -0.02;
    v.w_base[2] = 0.005;
    for (int k = 0; k < n; ++k) {
        theta[k] = 0.1 * (k + 1);
        v.thetadot[k] = 0.01 * (k - 3);
        target[k] = (k % 2 == 0 ? 0.3 : -0.3);
    }
    check(msd_state_set(&m, r0, q0, theta, &v, 0.0, &s), "state");
    put_state("initial", &m, &s);
    check(msd_gravity_earth(&g), "gravity");
    g.use_j2 = 1;
    check(msd_control_init(&c, &m, &s), "control");
    check(msd_control_set_natural(&c, MSD_CONTROL_ALL, 0.8, 0.9), "natural");
    check(msd_control_set_limits(&c, MSD_CONTROL_ALL, 50.0, 0.2, 0.1), "limits");
    check(msd_control_set_points(&c, target, 0.0, MSD_CONTROL_MOVE), "points");
    check(msd_control_set_chain(&c, msd_gravity_load_callback, &g), "chain");
    check(msd_loads_zero(&l), "loads");
    const double point[3] = {0.1, 0.0, 0.0}, force[3] = {0.0, 0.5, 0.0};
    check(msd_loads_add_force(&l, &m, n, point, force), "force");
    l.callback = msd_control_load_callback;
    l.user = &c;
    for (int i = 0; i < 200; ++i) {
        check(msd_step(&m, &s, &l, 0.05, NULL, &w, NULL), "step");
    }
    put_state("rk4", &m, &s);
    msd_step_options o;
    memset(&o, 0, sizeof(o));
    o.method = MSD_RK45;
    o.adaptive = 1;
    o.tol = 1e-10;
    for (int i = 0; i < 20; ++i) {
        check(msd_step(&m, &s, &l, 0.1, &o, &w, NULL), "rk45 step");
    }
    put_state("rk45", &m, &s);
    check(msd_rates_get(&m, &s, &w, &v), "rates");
    put("rates.v_base", v.v_base, 3);
    put("rates.w_base", v.w_base, 3);
    put("rates.thetadot", v.thetadot, n);
    double u[MSD_MAX_LINKS];
    check(msd_control_torques(&c, &m, &s, &v, u), "torques");
    put("control_torques", u, n);
    double e, pi[3], hi[3], rc[3], vc[3], Ja[MSD_MAX_LINKS];
    check(msd_kinetic_energy(&m, &s, &w, &e), "energy");
    put("kinetic_energy", &e, 1);
    check(msd_momentum_inertial(&m, &s, pi, hi), "momentum");
    put("momentum.p", pi, 3);
    put("momentum.h", hi, 3);
    check(msd_center_of_mass(&m, &s, &w, rc, vc), "com");
    put("com.r", rc, 3);
    put("com.v", vc, 3);
    check(msd_axial_inertias(&m, &s, &w, Ja), "Ja");
    put("axial_inertias", Ja, n);
    static double M[MSD_MAX_DOF * MSD_MAX_DOF];
    check(msd_mass_matrix(&m, &s, &w, M), "mass matrix");
    put("mass_matrix", M, (6 + n) * (6 + n));
    double t3[3], rcm[3];
    check(msd_gravity_torque_about_com(&g, &m, &s, t3, rcm), "gravity torque");
    put("gravity_torque", t3, 3);
    static msd_free_floating ff;
    check(msd_generalized_jacobian(&m, &s, n, point, &ff), "Jg");
    for (int i = 0; i < 6; ++i) {
        put("Jg.row", ff.Jg[i], n);
    }
    put("Jg.drift", ff.drift, 6);
    msd_rates a;
    memset(&a, 0, sizeof(a));
    for (int k = 0; k < 3; ++k) {
        a.v_base[k] = 0.01 * (k + 1);
        a.w_base[k] = -0.002 * (k + 1);
    }
    for (int k = 0; k < n; ++k) {
        a.thetadot[k] = 0.05 * (k % 3);
    }
    double q[MSD_MAX_DOF];
    check(msd_inverse_dynamics(&m, &s, &a, &l, q), "inverse dynamics");
    put("inverse_dynamics", q, 6 + n);
    int nx, nu;
    check(msd_linear_sizes(&m, &nx, &nu), "sizes");
    static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    check(msd_linearize(&m, &s, &l, A, B, NULL), "linearize");
    put("linearize.A", A, nx * nx);
    put("linearize.B", B, nx * nu);
    return 0;
}

static int nutation_case(void)
{
    static msd_model m;
    static msd_state s;
    static msd_second_order so;
    const nutation_satellite *p = &nutation_default;
    check(nutation_build(p, &m), "model");
    check(nutation_state(p, &m, 0.0, &s), "state");
    check(msd_second_order_form(&m, &s, NULL, &so), "second-order form");
    for (int i = 0; i < so.f; ++i) {
        put("so.M", so.M[i], so.f);
        put("so.D", so.D[i], so.f);
        put("so.G", so.G[i], so.f);
        put("so.K", so.K[i], so.f);
    }
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    check(msd_second_order_eigenvalues(&so, re, im), "eigenvalues");
    put("eig.re", re, 2 * so.f);
    put("eig.im", im, 2 * so.f);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "urdf") == 0) {
        return urdf_case(argv[2]);
    }
    if (argc == 2 && strcmp(argv[1], "nutation") == 0) {
        return nutation_case();
    }
    fprintf(stderr, "usage: msd_py_bits urdf MODEL.urdf | msd_py_bits nutation\n");
    return 2;
}
