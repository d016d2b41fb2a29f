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
    double o[MSD_MAX_LINKS + 1][3];     /* origin O_k of body k from O_0, base frame */
    double c[MSD_MAX_LINKS + 1][3];     /* centre of mass of body k from O_0, base frame */
    double r_cm[3];                     /* system centre of mass from O_0, base frame */
    msd_mat3 R0;                        /* inertial <- base, the attitude normalised */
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
    double(*o)[3] = geo->o;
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
    double *r_cm = geo->r_cm;
    for (int i = 0; i < 3; ++i) {
        r_cm[i] = first[i] / mass;
    }
    for (int k = 0; k <= n && k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            geo->rho[k][i] = geo->c[k][i] - r_cm[i];
        }
    }
    /* the attitude normalised: the stages of a step leave q slightly off unit norm */
    msd_quat_to_matrix_normalised(s->q_base, &geo->R0);
    msd_form_centre_of_mass(s, &geo->R0, r_cm, geo->R, geo->R_inertial);
    for (int i = 0; i < 3; ++i) {
        geo->pole[i] = geo->R0.m[2][i]; /* R(q0)^T e_z */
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

/* ---- the derivatives of the loads (msd_gravity_load_tangent) ---- */

/* The tangent of the geometry along one column of msd_linearize's x (r_inertial, q_base or
 * theta_j), base frame: the bodies' turn om_k (dC_k = [om_k x] C_k), the moves of the centres
 * of mass about the system's (drho_k), of the system centre of mass (dR, base; dR_I,
 * inertial) and of the pole (de). */
typedef struct gravity_direction {
    double om[MSD_MAX_LINKS + 1][3];
    double drho[MSD_MAX_LINKS + 1][3];
    double dR[3], dR_inertial[3], de[3];
} gravity_direction;

/* Along r_inertial_i: dR_I = e_i. Along q_i (the raw component, at a unit q, through the
 * normalisation): dq = e_i - q_i q turns the base by db = 2 vec(q* (x) dq) (dR0 = R0 [db x]).
 * Along theta_j: the subtree of j turns about s_j = C_j a_j through O_j (revolute:
 * dc_k = s_j x (c_k - O_j), om_k = s_j) or slides along it (dc_k = s_j). Then
 *   dr_cm = sum m_k dc_k / M,  drho_k = dc_k - dr_cm,
 *   PAPER dR_I = dr + R0 (db x r_cm + dr_cm),  ORBIT dR_I = dr  (R_I = r_inertial),
 *   dR = R0^T dR_I - db x R,  de = -db x e. */
static void gravity_direction_make(const msd_model *m, const msd_state *s,
                                   const gravity_geometry *geo, int column,
                                   gravity_direction *d)
{
    const int n = m->n, col_r = 6 + n, col_q = 9 + n, col_theta = 13 + n;
    double dr[3] = {0.0, 0.0, 0.0}, db[3] = {0.0, 0.0, 0.0}, dc[MSD_MAX_LINKS + 1][3];
    for (int k = 0; k <= n; ++k) {
        v3_zero(d->om[k]);
        v3_zero(dc[k]);
    }
    if (column < col_q) {
        dr[column - col_r] = 1.0;
    } else if (column < col_theta) {
        double q[4], dq[4], qc[4], p[4];
        q4_normalise(q, s->q_base);
        const int i = column - col_q;
        for (int c = 0; c < 4; ++c) {
            dq[c] = (c == i ? 1.0 : 0.0) - q[i] * q[c];
        }
        qc[0] = q[0];
        qc[1] = -q[1];
        qc[2] = -q[2];
        qc[3] = -q[3];
        q4_mul(p, qc, dq);
        for (int c = 0; c < 3; ++c) {
            db[c] = 2.0 * p[1 + c];
        }
    } else {
        const int j = column - col_theta + 1;
        int moves[MSD_MAX_LINKS + 1] = {0};
        double sj[3];
        m3_mul_v(sj, &geo->C[j], m->axis[j]);
        const int slides = m->type[j] == MSD_JOINT_PRISMATIC;
        for (int k = j; k <= n; ++k) {
            moves[k] = k == j || (m->parent[k] >= j && moves[m->parent[k]]);
            if (!moves[k]) {
                continue;
            }
            if (slides) {
                v3_copy(dc[k], sj);
                continue;
            }
            double lever[3];
            for (int i = 0; i < 3; ++i) {
                lever[i] = geo->c[k][i] - geo->o[j][i];
            }
            v3_cross(dc[k], sj, lever);
            v3_copy(d->om[k], sj);
        }
    }
    double dcm[3] = {0.0, 0.0, 0.0}, mass = 0.0;
    for (int k = 0; k <= n; ++k) {
        v3_add_scaled(dcm, geo->mass[k], dc[k]);
        mass += geo->mass[k];
    }
    for (int i = 0; i < 3; ++i) {
        dcm[i] /= mass;
    }
    for (int k = 0; k <= n; ++k) {
        for (int i = 0; i < 3; ++i) {
            d->drho[k][i] = dc[k][i] - dcm[i];
        }
    }
    v3_copy(d->dR_inertial, dr);
    if (s->form != MSD_FORM_ORBIT) {
        double t[3], Rt[3];
        v3_cross(t, db, geo->r_cm);
        for (int i = 0; i < 3; ++i) {
            t[i] += dcm[i];
        }
        m3_mul_v(Rt, &geo->R0, t);
        for (int i = 0; i < 3; ++i) {
            d->dR_inertial[i] += Rt[i];
        }
    }
    m3t_mul_v(d->dR, &geo->R0, d->dR_inertial);
    v3_sub_cross(d->dR, db, geo->R);
    v3_cross(d->de, geo->pole, db); /* -db x e */
}

/* d a(r) along dr (and the pole along de), point mass and J2 (add_j2_acceleration):
 *   d(-mu r / |r|^3) = -mu / |r|^3 (dr - 3 u (u.dr)),
 *   a_J2 = K w,  K = -3/2 mu J2 Re^2 / |r|^4,  w = (1 - 5 s^2) u + 2 s e:
 *   dK = -4 K (u.dr) / |r|,  du = (dr - u (u.dr)) / |r|,  ds = du.e + u.de,
 *   dw = -10 s ds u + (1 - 5 s^2) du + 2 ds e + 2 s de. */
static void acceleration_tangent(const msd_gravity *g, const double r[3], const double dr[3],
                                 const double e[3], const double de[3], double da[3])
{
    const double rn = sqrt(v3_dot(r, r));
    double u[3];
    for (int i = 0; i < 3; ++i) {
        u[i] = r[i] / rn;
    }
    const double ud = v3_dot(u, dr), k = -(g->mu / (rn * rn * rn));
    for (int i = 0; i < 3; ++i) {
        da[i] = k * (dr[i] - 3.0 * u[i] * ud);
    }
    if (!g->use_j2) {
        return;
    }
    double du[3];
    for (int i = 0; i < 3; ++i) {
        du[i] = (dr[i] - u[i] * ud) / rn;
    }
    const double ratio = g->radius / rn, s = v3_dot(u, e);
    const double K = -1.5 * (g->mu / (rn * rn)) * g->j2 * ratio * ratio;
    const double dK = -4.0 * K * ud / rn, ds = v3_dot(du, e) + v3_dot(u, de);
    for (int i = 0; i < 3; ++i) {
        const double w = (1.0 - 5.0 * s * s) * u[i] + 2.0 * s * e[i];
        const double dw = -10.0 * s * ds * u[i] + (1.0 - 5.0 * s * s) * du[i] + 2.0 * ds * e[i] +
                          2.0 * s * de[i];
        da[i] += dK * w + K * dw;
    }
}

/* d dg_k of Battin's form (tidal_acceleration) along dR, drho: with f = (1 + q)^(3/2) - 1,
 *   dq = (2 dR.rho + 2 (R + rho).drho - q dR2) / |R|^2,  dR2 = 2 R.dR,
 *   df = 3/2 (1 + q)^(1/2) dq,  dk = k (-3 d|R| / |R| - 3/2 dq / (1 + q)),
 *   d dg = dk (rho - f R) + k (drho - df R - f dR)
 * (no difference of large terms: each is of the tidal part's own size). *dq_out: dq. */
static void tidal_tangent(double mu, const double R[3], const double rho[3], const double dR[3],
                          const double drho[3], double ddg[3], double *dq_out)
{
    const double R2 = v3_dot(R, R), Rn = sqrt(R2);
    const double q = (2.0 * v3_dot(R, rho) + v3_dot(rho, rho)) / R2, p = 1.0 + q;
    double r[3];
    for (int i = 0; i < 3; ++i) {
        r[i] = R[i] + rho[i];
    }
    const double dR2 = 2.0 * v3_dot(R, dR), dRn = v3_dot(R, dR) / Rn;
    const double dq = (2.0 * v3_dot(dR, rho) + 2.0 * v3_dot(r, drho) - q * dR2) / R2;
    const double sp = sqrt(p), p32 = p * sp;
    const double f = q * (3.0 + 3.0 * q + q * q) / (1.0 + p32), df = 1.5 * sp * dq;
    const double k = -(mu / (R2 * Rn)) / p32, dk = k * (-3.0 * dRn / Rn - 1.5 * dq / p);
    for (int i = 0; i < 3; ++i) {
        ddg[i] = dk * (rho[i] - f * R[i]) + k * (drho[i] - df * R[i] - f * dR[i]);
    }
    *dq_out = dq;
}

/* d of the J2 tidal part (j2_tidal_acceleration) along dR, drho, de, dq (u = R / |R|):
 *   d d5 = -5/2 (1 + d7) dq,  d d7 = -7/2 (1 + d7) dq / (1 + q),  dK = -4 K d|R| / |R|,
 *   du = (dR - u (u.dR)) / |R|,  dZ = du.e + u.de,  d delta = (drho.e + rho.de) / |R| - delta
 *   d|R| / |R|, and the products of da = K [(A - A_R) u + A rho' + (B - B_R) e] differentiated. */
static void j2_tidal_tangent(const msd_gravity *g, const double R[3], const double e[3],
                             const double rho[3], double q, const double dR[3],
                             const double de[3], const double drho[3], double dq, double dda[3])
{
    const double Rn = sqrt(v3_dot(R, R)), ratio = g->radius / Rn;
    const double K = -1.5 * (g->mu / (Rn * Rn)) * g->j2 * ratio * ratio;
    double u[3], du[3], rp[3], drp[3];
    for (int i = 0; i < 3; ++i) {
        u[i] = R[i] / Rn;
    }
    const double dRn = v3_dot(u, dR), dK = -4.0 * K * dRn / Rn;
    for (int i = 0; i < 3; ++i) {
        du[i] = (dR[i] - u[i] * dRn) / Rn;
        rp[i] = rho[i] / Rn;
        drp[i] = drho[i] / Rn - rp[i] * dRn / Rn;
    }
    const double lp = log1p(q);
    const double d5 = expm1(-2.5 * lp), d7 = expm1(-3.5 * lp);
    const double p52 = 1.0 + d5, p72 = 1.0 + d7;
    const double dd5 = -2.5 * p72 * dq, dd7 = -3.5 * p72 * dq / (1.0 + q);
    const double Z = v3_dot(u, e), delta = v3_dot(rho, e) / Rn, zeta = Z + delta;
    const double dZ = v3_dot(du, e) + v3_dot(u, de);
    const double ddelta = (v3_dot(drho, e) + v3_dot(rho, de)) / Rn - delta * dRn / Rn;
    const double dzeta = dZ + ddelta;
    const double dA = d5 - 5.0 * (delta * (2.0 * Z + delta) * p72 + Z * Z * d7);
    const double dB = 2.0 * (delta * p52 + Z * d5);
    const double A = p52 - 5.0 * zeta * zeta * p72;
    const double ddA = dd5 - 5.0 * (ddelta * (2.0 * Z + delta) * p72 +
                                    delta * (2.0 * dZ + ddelta) * p72 +
                                    delta * (2.0 * Z + delta) * dd7 + 2.0 * Z * dZ * d7 +
                                    Z * Z * dd7);
    const double ddB = 2.0 * (ddelta * p52 + delta * dd5 + dZ * d5 + Z * dd5);
    const double dAA = dd5 - 10.0 * zeta * dzeta * p72 - 5.0 * zeta * zeta * dd7;
    for (int i = 0; i < 3; ++i) {
        const double a = dA * u[i] + A * rp[i] + dB * e[i];
        const double da = ddA * u[i] + dA * du[i] + dAA * rp[i] + A * drp[i] + ddB * e[i] +
                          dB * de[i];
        dda[i] = dK * a + K * da;
    }
}

/* d T of gradient_couple along du, dr (= d|r|) and de, the body's frame:
 *   d(x x J'y) = dx x J'y + x x J'dy,  dk3 = -3 k3 dr / r,  dk5 = -5 k5 dr / r,  ds = du.e + u.de. */
static void couple_tangent(const msd_gravity *g, const msd_mat3 *J, const double u[3], double r,
                           const double e[3], const double du[3], double dr,
                           const double de[3], double dT[3])
{
    double Ju[3], Jdu[3], uJu[3], duJu[3], uJdu[3];
    deviatoric_mul(J, u, Ju);
    deviatoric_mul(J, du, Jdu);
    v3_cross(uJu, u, Ju);
    v3_cross(duJu, du, Ju);
    v3_cross(uJdu, u, Jdu);
    const double k3 = 3.0 * (g->mu / (r * r * r)), dk3 = -3.0 * k3 * dr / r;
    for (int i = 0; i < 3; ++i) {
        dT[i] = dk3 * uJu[i] + k3 * (duJu[i] + uJdu[i]);
    }
    if (!g->use_j2) {
        return;
    }
    double Je[3], Jde[3], eJe[3], eJu[3], uJe[3], d_eJe[3], d_eJu[3], d_uJe[3], t[3];
    deviatoric_mul(J, e, Je);
    deviatoric_mul(J, de, Jde);
    v3_cross(eJe, e, Je);
    v3_cross(eJu, e, Ju);
    v3_cross(uJe, u, Je);
    v3_cross(d_eJe, de, Je);
    v3_add_cross(d_eJe, e, Jde);
    v3_cross(d_eJu, de, Ju);
    v3_add_cross(d_eJu, e, Jdu);
    v3_cross(d_uJe, du, Je);
    v3_add_cross(d_uJe, u, Jde);
    const double s = v3_dot(u, e), ds = v3_dot(du, e) + v3_dot(u, de), ratio = g->radius / r;
    const double k5 = -0.5 * (g->mu / (r * r * r)) * g->j2 * ratio * ratio;
    const double dk5 = -5.0 * k5 * dr / r;
    for (int i = 0; i < 3; ++i) {
        const double b = 6.0 * eJe[i] - 30.0 * s * (eJu[i] + uJe[i]) +
                         (105.0 * s * s - 15.0) * uJu[i];
        t[i] = 6.0 * d_eJe[i] - 30.0 * ds * (eJu[i] + uJe[i]) -
               30.0 * s * (d_eJu[i] + d_uJe[i]) + 210.0 * s * ds * uJu[i] +
               (105.0 * s * s - 15.0) * (duJu[i] + uJdu[i]);
        dT[i] += dk5 * b + k5 * t[i];
    }
}

/* The derivative of msd_gravity_loads' additions along one column (r_inertial, q_base or
 * theta), added to *dl: accel_inertial by d a(R_I) (inertial pole), every body's tidal force
 * d(C_k^T f_k) = C_k^T (d f_k - om_k x f_k) at its centre of mass and its couple's tangent at
 * u_k = C_k^T u, e_k = C_k^T e (du_k = C_k^T (du - om_k x u), the same for e). */
static msd_status gravity_loads_tangent(const msd_gravity *g, const msd_model *m,
                                        const gravity_geometry *geo, const gravity_loads *gl,
                                        const gravity_direction *d, msd_loads *dl)
{
    static const double z[3] = {0.0, 0.0, 1.0}, none[3] = {0.0, 0.0, 0.0};
    double da[3];
    acceleration_tangent(g, geo->R_inertial, d->dR_inertial, z, none, da);
    for (int i = 0; i < 3; ++i) {
        dl->accel_inertial[i] += da[i];
    }
    const double R2 = v3_dot(geo->R, geo->R);
    msd_status st = MSD_OK;
    for (int k = 0; k <= geo->n && k <= MSD_MAX_LINKS && st == MSD_OK; ++k) {
        const double *rho = geo->rho[k], *om = d->om[k];
        double ddg[3], dq = 0.0, dt[3], r[3], dr[3], u[3], du[3], de[3];
        tidal_tangent(g->mu, geo->R, rho, d->dR, d->drho[k], ddg, &dq);
        if (g->use_j2) {
            const double q = (2.0 * v3_dot(geo->R, rho) + v3_dot(rho, rho)) / R2;
            double dda[3];
            j2_tidal_tangent(g, geo->R, geo->pole, rho, q, d->dR, d->de, d->drho[k], dq, dda);
            for (int i = 0; i < 3; ++i) {
                ddg[i] += dda[i];
            }
        }
        for (int i = 0; i < 3; ++i) {
            dt[i] = geo->mass[k] * ddg[i];
        }
        v3_sub_cross(dt, om, gl->tidal[k]);
        double dF[3];
        m3t_mul_v(dF, &geo->C[k], dt);
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        st = msd_loads_add_force(dl, m, k, b->com, dF);
        for (int i = 0; i < 3; ++i) {
            r[i] = geo->R[i] + rho[i];
            dr[i] = d->dR[i] + d->drho[k][i];
        }
        const double rn = sqrt(v3_dot(r, r));
        for (int i = 0; i < 3; ++i) {
            u[i] = r[i] / rn;
        }
        const double drn = v3_dot(u, dr);
        for (int i = 0; i < 3; ++i) {
            du[i] = (dr[i] - u[i] * drn) / rn;
            de[i] = d->de[i];
        }
        v3_sub_cross(du, om, u);
        v3_sub_cross(de, om, geo->pole);
        double u_k[3], e_k[3], du_k[3], de_k[3], dT[3];
        m3t_mul_v(u_k, &geo->C[k], u);
        m3t_mul_v(e_k, &geo->C[k], geo->pole);
        m3t_mul_v(du_k, &geo->C[k], du);
        m3t_mul_v(de_k, &geo->C[k], de);
        msd_mat3 J;
        body_inertia(m, k, &J);
        couple_tangent(g, &J, u_k, rn, e_k, du_k, drn, de_k, dT);
        if (st == MSD_OK) {
            st = msd_loads_add_couple(dl, m, k, dT);
        }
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

/* One column's derivative of the loads at the evaluated geometry, added to *dl (the tangent of
 * the geometry along it, then of the loads); MSD_ERR_NONFINITE where it overflows. */
static msd_status gravity_column(const msd_gravity *g, const msd_model *m, const msd_state *s,
                                 const gravity_geometry *geo, const gravity_loads *gl,
                                 int column, msd_loads *dl)
{
    gravity_direction d;
    gravity_direction_make(m, s, geo, column, &d);
    msd_status st = gravity_loads_tangent(g, m, geo, gl, &d, dl);
    if (st == MSD_OK && !v3_finite(dl->accel_inertial)) {
        st = MSD_ERR_NONFINITE;
    }
    return st;
}

msd_status msd_gravity_tangent_columns(const void *gravity, const msd_model *model,
                                       const msd_state *state, msd_gravity_column_fn fn,
                                       void *ctx)
{
    const msd_gravity *g = gravity;
    gravity_geometry geo;
    gravity_loads gl;
    msd_status st = gravity_evaluate(g, model, state, state, &geo, &gl);
    for (int c = 6 + model->n; c < 13 + 2 * model->n && st == MSD_OK; ++c) {
        msd_loads dl;
        msd_loads_zero(&dl);
        st = gravity_column(g, model, state, &geo, &gl, c, &dl);
        if (st == MSD_OK) {
            st = fn(ctx, c, &dl);
        }
    }
    return st;
}

int msd_gravity_load_tangent(const msd_model *model, const msd_state *state,
                             const msd_rates *rates, int column, msd_loads *dloads, void *user)
{
    (void)rates;
    /* x = [P0; H0; Ha; r_inertial; q_base; theta; hw] (msd_linearize.h), then u: gravity sees
     * r_inertial, q_base and theta alone */
    if (model == NULL || state == NULL || dloads == NULL || user == NULL) {
        return (int)MSD_ERR_CALLBACK;
    }
    const int first = 6 + model->n, last = 13 + 2 * model->n;
    if (column < first || column >= last) {
        return 0;
    }
    const msd_gravity *g = user;
    gravity_geometry geo;
    gravity_loads gl;
    msd_loads sum = *dloads;
    msd_status st = gravity_evaluate(g, model, state, dloads, &geo, &gl);
    if (st == MSD_OK) {
        st = gravity_column(g, model, state, &geo, &gl, column, &sum);
    }
    if (st != MSD_OK) {
        return st == MSD_ERR_NULL ? (int)MSD_ERR_CALLBACK : (int)st; /* never 1: an error */
    }
    *dloads = sum;
    return 0;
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
