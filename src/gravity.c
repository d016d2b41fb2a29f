/* gravity.c - central-body gravity (msd_gravity.h): the positions of every body's centre of
 * mass from the body-fixed geometry, the point-mass (and J2) acceleration at each of them with
 * the tidal part in Battin's form, the gravity-gradient couple of each body's own inertia, and
 * the loads they make. */
#include "msd_gravity.h"
#include "msd_internal.h"

/* Where every body is, from the state: rotations and centres of mass, base frame. */
typedef struct gravity_geometry {
    int n;
    double mass[MSD_MAX_LINKS + 1];
    msd_mat3 C[MSD_MAX_LINKS + 1];      /* base <- body k (user frames; C[0] = 1) */
    double c[MSD_MAX_LINKS + 1][3];     /* centre of mass of body k from O_0, base frame */
    double rho[MSD_MAX_LINKS + 1][3];   /* centre of mass of body k from the system's, base */
    double R[3];                        /* system centre of mass, inertial position, base frame */
    double R_inertial[3];               /* the same, inertial frame */
    double pole[3];                     /* inertial z (polar axis), base frame */
} gravity_geometry;

/* What gravity does to every body: force (base frame) and couple (body frame). */
typedef struct gravity_loads {
    double force[MSD_MAX_LINKS + 1][3];  /* m_k a(r_k), base frame, N */
    double tidal[MSD_MAX_LINKS + 1][3];  /* m_k (a(r_k) - a(R)), base frame, N */
    double couple[MSD_MAX_LINKS + 1][3]; /* gradient couple about the centre of mass, body k, N m */
} gravity_loads;

/* ---- small helpers ---- */

/* J x with the isotropic part of J removed (J' = J - tr(J)/3 1: it has no moment u x J u, and
 * dropping it keeps the couple of a nearly isotropic body accurate). */
static void deviatoric_mul(const msd_mat3 *J, const double x[3], double out[3])
{
    const double iso = (J->m[0][0] + J->m[1][1] + J->m[2][2]) / 3.0;
    for (int i = 0; i < 3; ++i) {
        out[i] = (J->m[i][0] * x[0] + J->m[i][1] * x[1] + J->m[i][2] * x[2]) - iso * x[i];
    }
}

static msd_status check_gravity(const msd_gravity *g)
{
    if (g == NULL) {
        return MSD_ERR_NULL;
    }
    if (!isfinite(g->mu)) {
        return MSD_ERR_NONFINITE;
    }
    if (!(g->mu > 0.0)) {
        return MSD_ERR_OPTION;
    }
    if (g->use_j2) {
        if (!isfinite(g->radius) || !isfinite(g->j2)) {
            return MSD_ERR_NONFINITE;
        }
        if (!(g->radius > 0.0)) {
            return MSD_ERR_OPTION;
        }
    }
    return MSD_OK;
}

msd_status msd_gravity_earth(msd_gravity *g)
{
    if (g == NULL) {
        return MSD_ERR_NULL;
    }
    g->mu = MSD_EARTH_MU;
    g->radius = MSD_EARTH_RADIUS;
    g->j2 = MSD_EARTH_J2;
    g->use_j2 = 0;
    return MSD_OK;
}

/* ---- the field ---- */

/* out += the J2 acceleration at r = |r| u, pole e (unit vectors in any one frame):
 * a_J2 = -3/2 mu J2 Re^2 / r^4 [(1 - 5 s^2) u + 2 s e], s = u.e (gradient of the J2 potential
 * -mu J2 Re^2 P2(s) / r^3). */
static void add_j2_acceleration(const msd_gravity *g, const double u[3], double r,
                                const double e[3], double out[3])
{
    const double s = v3_dot(u, e), ratio = g->radius / r;
    const double k = -1.5 * (g->mu / (r * r)) * g->j2 * ratio * ratio;
    for (int i = 0; i < 3; ++i) {
        out[i] += k * ((1.0 - 5.0 * s * s) * u[i] + 2.0 * s * e[i]);
    }
}

/* The gradient couple about the centre of mass of a body of inertia J (about its centre of
 * mass) at r = |r| u from the central body, pole e, all in the body's frame (MacCullagh):
 *   T = 3 mu / r^3 u x J u
 *     - mu J2 Re^2 / (2 r^5) [6 e x Je - 30 s (e x Ju + u x Je) + (105 s^2 - 15) u x Ju],
 * the moment of the field's gradient (the Hessian of the potential) on the body's second
 * moment: T_i = -eps_ijk (G J)_kj. */
static void gradient_couple(const msd_gravity *g, const msd_mat3 *J, const double u[3],
                            double r, const double e[3], double T[3])
{
    double Ju[3], uJu[3];
    deviatoric_mul(J, u, Ju);
    v3_cross(uJu, u, Ju);
    const double k3 = 3.0 * (g->mu / (r * r * r));
    for (int i = 0; i < 3; ++i) {
        T[i] = k3 * uJu[i];
    }
    if (!g->use_j2) {
        return;
    }
    double Je[3], eJe[3], eJu[3], uJe[3];
    deviatoric_mul(J, e, Je);
    v3_cross(eJe, e, Je);
    v3_cross(eJu, e, Ju);
    v3_cross(uJe, u, Je);
    const double s = v3_dot(u, e), ratio = g->radius / r;
    const double k5 = -0.5 * (g->mu / (r * r * r)) * g->j2 * ratio * ratio;
    for (int i = 0; i < 3; ++i) {
        T[i] += k5 * (6.0 * eJe[i] - 30.0 * s * (eJu[i] + uJe[i]) +
                      (105.0 * s * s - 15.0) * uJu[i]);
    }
}

/* ---- where the bodies are ---- */

/* Forward kinematics of the tree from the state (user frames, msd_chain_pose), from each
 * body's parent p: C_k = C_p A_k, O_k = O_p + C_p b_k, c_k = O_k + C_k com_k; the system
 * centre of mass r_cm = sum m_k c_k / M and the offsets rho_k = c_k - r_cm, all relative
 * vectors in the base frame, so no offset is the difference of two large inertial positions.
 * Then the system centre of mass R_inertial, and R = R(q0)^T R_inertial in the base frame,
 * from the state's position (msd_form_centre_of_mass: PAPER r_inertial is O_0, ORBIT the
 * centre of mass). */
static msd_status gravity_geometry_make(const msd_model *m, const msd_state *s,
                                        gravity_geometry *geo)
{
    const int n = m->n;
    double first[3] = {0.0, 0.0, 0.0}, mass = 0.0;
    geo->n = n;
    const msd_mat3 one = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    const double zero[3] = {0.0, 0.0, 0.0};
    double o[MSD_MAX_LINKS + 1][3]; /* O_k from O_0, base frame */
    const msd_status st = msd_chain_pose(m, s->theta, n, &one, zero, geo->C, o);
    if (st != MSD_OK) {
        return st;
    }
    for (int k = 0; k <= n && k <= MSD_MAX_LINKS; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        double Cc[3];
        m3_mul_v(Cc, &geo->C[k], b->com);
        for (int i = 0; i < 3; ++i) {
            geo->c[k][i] = o[k][i] + Cc[i];
            first[i] += b->mass * geo->c[k][i];
        }
        geo->mass[k] = b->mass;
        mass += b->mass;
    }
    double r_cm[3];
    for (int i = 0; i < 3; ++i) {
        r_cm[i] = first[i] / mass;
    }
    for (int k = 0; k <= n && k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            geo->rho[k][i] = geo->c[k][i] - r_cm[i];
        }
    }
    /* the attitude normalised: the stages of a step leave q slightly off unit norm */
    msd_mat3 R0;
    msd_quat_to_matrix_normalised(s->q_base, &R0);
    msd_form_centre_of_mass(s, &R0, r_cm, geo->R, geo->R_inertial);
    for (int i = 0; i < 3; ++i) {
        geo->pole[i] = R0.m[2][i]; /* R(q0)^T e_z */
    }
    if (!v3_finite(geo->R) || !v3_finite(geo->R_inertial)) {
        return MSD_ERR_NONFINITE;
    }
    return MSD_OK;
}

/* ---- the forces and couples ---- */

/* Battin's form of the tidal acceleration at R + rho:
 *   dg = -mu / |r|^3 (rho - f(q) R),  q = rho.(2R + rho) / |R|^2,
 *   f(q) = (1 + q)^(3/2) - 1 = q (3 + 3q + q^2) / (1 + (1 + q)^(3/2)),
 *   |r|^3 = |R|^3 (1 + q)^(3/2),
 * exactly -mu r/|r|^3 + mu R/|R|^3 without the cancellation. mu_R3 = mu / |R|^3. */
static msd_status tidal_acceleration(double mu_R3, const double R[3], double R2,
                                     const double rho[3], double dg[3], double *q_out)
{
    const double q = (2.0 * v3_dot(R, rho) + v3_dot(rho, rho)) / R2;
    *q_out = q;
    const double p = 1.0 + q; /* |r|^2 / |R|^2 */
    if (!(p > 0.0)) {
        return MSD_ERR_NONFINITE; /* the body's centre of mass is at the central body's */
    }
    const double p32 = p * sqrt(p);
    const double f = q * (3.0 + 3.0 * q + q * q) / (1.0 + p32);
    const double k = -mu_R3 / p32;
    for (int i = 0; i < 3; ++i) {
        dg[i] = k * (rho[i] - f * R[i]);
    }
    return MSD_OK;
}

/* The J2 part of the tidal acceleration, a_J2(R + rho) - a_J2(R), without cancellation.
 * In units of |R| (u = R/|R|, rho' = rho/|R|, Z = u.e, zeta = Z + rho'.e, p = 1 + q):
 *   a_J2 = K [A (u + rho') + B e],  A = p^(-5/2) - 5 zeta^2 p^(-7/2),  B = 2 zeta p^(-5/2),
 *   K = -3/2 mu J2 Re^2 / |R|^4, and at R itself A_R = 1 - 5 Z^2, B_R = 2 Z; the differences
 *   A - A_R = d5 - 5 [delta (2Z + delta) p^(-7/2) + Z^2 d7],  B - B_R = 2 [delta p^(-5/2) + Z d5]
 * with delta = rho'.e and d_n = p^(-n/2) - 1 = expm1(-n/2 log1p(q)), so
 *   da = K [(A - A_R) u + A rho' + (B - B_R) e]. */
static void j2_tidal_acceleration(const msd_gravity *g, const double u[3], double Rn,
                                  const double e[3], const double rho[3], double q,
                                  double da[3])
{
    const double ratio = g->radius / Rn;
    const double K = -1.5 * (g->mu / (Rn * Rn)) * g->j2 * ratio * ratio;
    const double lp = log1p(q);
    const double d5 = expm1(-2.5 * lp), d7 = expm1(-3.5 * lp);
    const double Z = v3_dot(u, e), delta = v3_dot(rho, e) / Rn, zeta = Z + delta;
    const double p52 = 1.0 + d5, p72 = 1.0 + d7;
    const double dA = d5 - 5.0 * (delta * (2.0 * Z + delta) * p72 + Z * Z * d7);
    const double dB = 2.0 * (delta * p52 + Z * d5);
    const double A = p52 - 5.0 * zeta * zeta * p72;
    for (int i = 0; i < 3; ++i) {
        da[i] = K * (dA * u[i] + A * (rho[i] / Rn) + dB * e[i]);
    }
}

/* The whole inertia of body k about its centre of mass, own frame. For the base: its own
 * (which holds the wheels' transverse inertia) plus the axial inertia of every reaction wheel,
 * J_i a_i a_i^T: the rotors' mass feels the gradient whatever their spin, and its torque on
 * a rotor reaches the base through the bearings. */
static void body_inertia(const msd_model *m, int k, msd_mat3 *J)
{
    const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            J->m[i][j] = b->inertia[i][j];
        }
    }
    for (int w = 0; k == 0 && w < m->n_wheels && w < MSD_MAX_WHEELS; ++w) {
        const double *a = m->wheel_axis[w];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                J->m[i][j] += m->wheel_inertia[w] * a[i] * a[j];
            }
        }
    }
}

/* Force (base frame) and couple (body frame) of every body:
 *   F_k = m_k (g(R) + [a_J2(R)] + dg_k + [da_J2,k]), tidal part m_k (dg_k + [da_J2,k]),
 *   T_k = gradient couple of J_k at r_k = R + rho_k (no cancellation there: computed at r_k). */
static msd_status gravity_loads_make(const msd_gravity *g, const msd_model *m,
                                     const gravity_geometry *geo, gravity_loads *out)
{
    const double R2 = v3_dot(geo->R, geo->R), Rn = sqrt(R2);
    if (!(Rn > 0.0) || !isfinite(R2)) {
        return MSD_ERR_NONFINITE;
    }
    const double mu_R3 = g->mu / (R2 * Rn);
    double uR[3], aJ2_R[3] = {0.0, 0.0, 0.0}, gR[3];
    for (int i = 0; i < 3; ++i) {
        uR[i] = geo->R[i] / Rn;
        gR[i] = -mu_R3 * geo->R[i];
    }
    if (g->use_j2) {
        add_j2_acceleration(g, uR, Rn, geo->pole, aJ2_R);
    }
    for (int k = 0; k <= geo->n && k <= MSD_MAX_LINKS; ++k) {
        double dg[3], r[3], u[3], q = 0.0;
        const msd_status st = tidal_acceleration(mu_R3, geo->R, R2, geo->rho[k], dg, &q);
        if (st != MSD_OK) {
            return st;
        }
        for (int i = 0; i < 3; ++i) {
            r[i] = geo->R[i] + geo->rho[k][i];
        }
        const double rn = sqrt(v3_dot(r, r));
        if (!(rn > 0.0)) {
            return MSD_ERR_NONFINITE;
        }
        for (int i = 0; i < 3; ++i) {
            u[i] = r[i] / rn;
        }
        double daJ2[3] = {0.0, 0.0, 0.0};
        if (g->use_j2) {
            j2_tidal_acceleration(g, uR, Rn, geo->pole, geo->rho[k], q, daJ2);
        }
        for (int i = 0; i < 3; ++i) {
            out->tidal[k][i] = geo->mass[k] * (dg[i] + daJ2[i]);
            out->force[k][i] = geo->mass[k] * (gR[i] + (aJ2_R[i] + (dg[i] + daJ2[i])));
        }
        /* the couple, in body k's frame */
        double u_k[3], e_k[3];
        m3t_mul_v(u_k, &geo->C[k], u);
        m3t_mul_v(e_k, &geo->C[k], geo->pole);
        msd_mat3 J;
        body_inertia(m, k, &J);
        gradient_couple(g, &J, u_k, rn, e_k, out->couple[k]);
        if (!v3_finite(out->force[k]) || !v3_finite(out->tidal[k]) ||
            !v3_finite(out->couple[k])) {
            return MSD_ERR_NONFINITE;
        }
    }
    return MSD_OK;
}

/* The common checks of the entry points that take a model and a state. The attitude need
 * not be of unit norm (it is normalised): the load callback sees the stages of a step, whose
 * quaternions are off unit norm by about (w dt)^2 / 32, more than msd_check_state accepts. */
static msd_status check_inputs(const msd_gravity *g, const msd_model *m, const msd_state *s)
{
    msd_status st = check_gravity(g);
    if (st == MSD_OK) {
        st = msd_check_model(m);
    }
    if (st == MSD_OK) {
        st = msd_check_state(m, s); /* finite first, then the quaternion's norm */
        if (st == MSD_ERR_QUATERNION) {
            const double *q = s->q_base;
            const double qq = q4_norm2(q);
            st = qq > 0.0 && isfinite(qq) ? MSD_OK : MSD_ERR_QUATERNION;
        }
    }
    return st;
}

/* The checks of an entry point that takes a model and a state (out: its required output),
 * then where every body is and what gravity does to it. */
static msd_status gravity_evaluate(const msd_gravity *g, const msd_model *m, const msd_state *s,
                                   const void *out, gravity_geometry *geo, gravity_loads *gl)
{
    msd_status st = check_inputs(g, m, s);
    if (st != MSD_OK) {
        return st;
    }
    if (out == NULL) {
        return MSD_ERR_NULL;
    }
    st = gravity_geometry_make(m, s, geo);
    if (st == MSD_OK) {
        st = gravity_loads_make(g, m, geo, gl);
    }
    return st;
}

/* ---- public ---- */

msd_status msd_gravity_acceleration(const msd_gravity *g, const double r_inertial[3],
                                    double a_inertial[3])
{
    msd_status st = check_gravity(g);
    if (st != MSD_OK) {
        return st;
    }
    if (r_inertial == NULL || a_inertial == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(r_inertial)) {
        return MSD_ERR_NONFINITE;
    }
    const double r2 = v3_dot(r_inertial, r_inertial), rn = sqrt(r2);
    if (!(rn > 0.0) || !isfinite(r2)) {
        return MSD_ERR_NONFINITE;
    }
    const double pole[3] = {0.0, 0.0, 1.0};
    double u[3], a[3];
    for (int i = 0; i < 3; ++i) {
        u[i] = r_inertial[i] / rn;
        a[i] = -(g->mu / r2) * u[i];
    }
    if (g->use_j2) {
        add_j2_acceleration(g, u, rn, pole, a);
    }
    if (!v3_finite(a)) {
        return MSD_ERR_NONFINITE;
    }
    v3_copy(a_inertial, a);
    return MSD_OK;
}

msd_status msd_gravity_loads(const msd_gravity *g, const msd_model *model,
                             const msd_state *state, msd_loads *loads)
{
    gravity_geometry geo;
    gravity_loads gl;
    msd_status st = gravity_evaluate(g, model, state, loads, &geo, &gl);
    if (st != MSD_OK) {
        return st;
    }
    /* added to a copy, so that an overflowing running sum leaves *loads untouched. The field
     * at the system's centre of mass goes into the uniform acceleration, which the library
     * applies analytically; only the tidal forces m_k dg_k go into the per-body forces, so
     * nothing large cancels in the composite moments. */
    msd_loads sum = *loads;
    {
        /* the field at the centre of mass, inertial components (the pole is inertial z) */
        const double *Ri = geo.R_inertial;
        const double R2 = v3_dot(Ri, Ri), Rn = sqrt(R2), mu_R3 = g->mu / (R2 * Rn);
        double a_cm[3] = {0.0, 0.0, 0.0};
        if (g->use_j2) {
            const double uR[3] = {Ri[0] / Rn, Ri[1] / Rn, Ri[2] / Rn}, pole[3] = {0.0, 0.0, 1.0};
            add_j2_acceleration(g, uR, Rn, pole, a_cm);
        }
        for (int i = 0; i < 3; ++i) {
            sum.accel_inertial[i] += -mu_R3 * Ri[i] + a_cm[i];
        }
        if (!v3_finite(sum.accel_inertial)) {
            return MSD_ERR_NONFINITE;
        }
    }
    for (int k = 0; k <= geo.n && k <= MSD_MAX_LINKS && st == MSD_OK; ++k) {
        const msd_body *b = k == 0 ? &model->base : &model->link[k - 1].body;
        double f_body[3];
        m3t_mul_v(f_body, &geo.C[k], gl.tidal[k]);
        st = msd_loads_add_force(&sum, model, k, b->com, f_body);
        if (st == MSD_OK) {
            st = msd_loads_add_couple(&sum, model, k, gl.couple[k]);
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    *loads = sum;
    return MSD_OK;
}

int msd_gravity_load_callback(const msd_model *model, const msd_state *state,
                              const msd_rates *rates, const double *Ja, msd_loads *loads,
                              void *user)
{
    (void)rates;
    (void)Ja;
    const msd_status st = msd_gravity_loads((const msd_gravity *)user, model, state, loads);
    return (int)st;
}

int msd_gravity_load_tangent(const msd_model *model, const msd_state *state,
                             const msd_rates *rates, int column, msd_loads *dloads, void *user)
{
    (void)state;
    (void)rates;
    (void)dloads;
    (void)user;
    /* x = [P0; H0; Ha; r_inertial; q_base; theta; hw] (msd_linearize.h), then u */
    const int first = 6 + model->n, last = 13 + 2 * model->n;
    return column >= first && column < last ? 1 : 0;
}

msd_status msd_gravity_torque_about_com(const msd_gravity *g, const msd_model *model,
                                        const msd_state *state, double torque_base[3],
                                        double r_cm_inertial[3])
{
    gravity_geometry geo;
    gravity_loads gl;
    msd_status st = gravity_evaluate(g, model, state, torque_base, &geo, &gl);
    if (st != MSD_OK) {
        return st;
    }
    /* the uniform part M g(R) has no moment about the centre of mass (sum m_k rho_k = 0) */
    double T[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k <= geo.n && k <= MSD_MAX_LINKS; ++k) {
        double Tk[3];
        m3_mul_v(Tk, &geo.C[k], gl.couple[k]);
        v3_add_cross(Tk, geo.rho[k], gl.tidal[k]);
        for (int i = 0; i < 3; ++i) {
            T[i] += Tk[i];
        }
    }
    if (!v3_finite(T)) {
        return MSD_ERR_NONFINITE;
    }
    v3_copy(torque_base, T);
    if (r_cm_inertial != NULL) {
        v3_copy(r_cm_inertial, geo.R_inertial);
    }
    return MSD_OK;
}
