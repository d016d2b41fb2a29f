/* test_gravity.h - what the gravity suites share (unit/test_gravity_*.c): references computed
 * in the widest float the compiler has (__float128 with gcc and clang on x86-64, else long
 * double) by a direct sum -mu m_k r_k / |r_k|^3 that needs no care at that precision; exact
 * sums over mass points stand for rigid bodies; the closed form 3 mu/r^3 u x J u; the bodies
 * and orbits the suites use. Test code only. */
#ifndef MSD_TEST_GRAVITY_H
#define MSD_TEST_GRAVITY_H

#include "msd_gravity.h"
#include "test_util.h"

#include <float.h>

#if defined(__SIZEOF_FLOAT128__)

__extension__ typedef __float128 hp;

#define HP_NAME "__float128"
#else
typedef long double hp;

#define HP_NAME "long double"
#endif

#define PI 3.14159265358979323846
#define R_LEO 7.0e6

static TU_UNUSED msd_work work;

/* ---- high-precision helpers (test code only) ---- */

static inline hp hp_sqrt(hp a)
{
    if (a <= 0) {
        return 0;
    }
    hp x = (hp)sqrt((double)a);
    for (int i = 0; i < 3; ++i) {
        x = (x + a / x) / 2;
    }
    return x;
}

static inline hp hv_dot(const hp a[3], const hp b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void hv_cross(const hp a[3], const hp b[3], hp out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out = M x or M^T x */
static inline void hm_mul(hp M[3][3], const hp x[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = M[i][0] * x[0] + M[i][1] * x[1] + M[i][2] * x[2];
    }
}

static inline void hm_tmul(hp M[3][3], const hp x[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = M[0][i] * x[0] + M[1][i] * x[1] + M[2][i] * x[2];
    }
}

static inline void hv_from(const double a[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = (hp)a[i];
    }
}

static inline double hv_dist(const hp a[3], const double b[3])
{
    double d = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double e = (double)(a[i] - (hp)b[i]);
        d += e * e;
    }
    return sqrt(d);
}

static inline double hv_norm(const hp a[3])
{
    return (double)hp_sqrt(hv_dot(a, a));
}

static inline double v_norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static inline double v_dist(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return v_norm(d);
}

/* The exact field in high precision: point mass plus J2 (pole = inertial z, components in any
 * frame where the pole is e). */
static inline void ref_accel(const msd_gravity *g, const hp r[3], const hp e[3], hp a[3])
{
    const hp r2 = hv_dot(r, r), rn = hp_sqrt(r2), mu = (hp)g->mu;
    for (int i = 0; i < 3; ++i) {
        a[i] = -mu * r[i] / (r2 * rn);
    }
    if (g->use_j2) {
        const hp z = hv_dot(r, e), Re = (hp)g->radius, J2 = (hp)g->j2;
        const hp k = -(hp)1.5 * mu * J2 * Re * Re / (r2 * r2 * rn);
        for (int i = 0; i < 3; ++i) {
            a[i] += k * ((1 - 5 * z * z / r2) * r[i] + 2 * z * e[i]);
        }
    }
}

/* The J2 potential -mu J2 Re^2 P2(z/r) / r^3, for finite differences. */
static inline hp ref_j2_potential(const msd_gravity *g, const hp r[3])
{
    const hp r2 = hv_dot(r, r), rn = hp_sqrt(r2), s2 = r[2] * r[2] / r2;
    const hp Re = (hp)g->radius;
    return -(hp)g->mu * (hp)g->j2 * Re * Re * (3 * s2 - 1) / (2 * r2 * rn);
}

/* The gradient couple of inertia J at x (body frame), pole e, in high precision: the same
 * closed form as the library (MacCullagh, point mass + J2), written independently. */
static inline void ref_couple(const msd_gravity *g, const msd_body *body, const hp x[3],
                       const hp e[3], hp T[3])
{
    hp J[3][3], Jx[3], Je[3], a[3], b[3], c[3], d[3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            J[i][j] = (hp)body->inertia[i][j];
        }
    }
    const hp r2 = hv_dot(x, x), rn = hp_sqrt(r2), mu = (hp)g->mu;
    hm_mul(J, x, Jx);
    hm_mul(J, e, Je);
    hv_cross(x, Jx, a);
    for (int i = 0; i < 3; ++i) {
        T[i] = 3 * mu / (r2 * r2 * rn) * a[i];
    }
    if (g->use_j2) {
        /* the Hessian of the J2 potential c (3 z^2 r^-5 - r^-3), c = -mu J2 Re^2 / 2 */
        const hp cc = -mu * (hp)g->j2 * (hp)g->radius * (hp)g->radius / 2;
        const hp z = hv_dot(x, e), r5 = r2 * r2 * rn, r7 = r5 * r2, r9 = r7 * r2;
        hv_cross(e, Je, b);
        hv_cross(e, Jx, c);
        hv_cross(x, Je, d);
        for (int i = 0; i < 3; ++i) {
            T[i] += cc * (6 / r5 * b[i] - 30 * z / r7 * (c[i] + d[i]) +
                          (105 * z * z / r9 - 15 / r7) * a[i]);
        }
    }
}

/* ---- the geometry of a state, in high precision ---- */

/* Every body's frame and centre of mass, base frame, from O_0 (the joint rotations of the
 * library, msd_joint_rotation, define the geometry; everything else is computed here). */
typedef struct ref_geo {
    int n;
    hp mass[MSD_MAX_LINKS + 1];
    hp C[MSD_MAX_LINKS + 1][3][3];   /* base <- body k */
    hp o[MSD_MAX_LINKS + 1][3];      /* O_k from O_0 */
    hp c[MSD_MAX_LINKS + 1][3];      /* centre of mass of body k from O_0 */
    hp rcm[3];                       /* system centre of mass from O_0 */
    hp rho[MSD_MAX_LINKS + 1][3];    /* c_k - rcm */
    hp R0[3][3];                     /* inertial <- base */
    hp R[3];                         /* system centre of mass, inertial position, base frame */
    hp pole[3];                      /* inertial z, base frame */
} ref_geo;

static inline const msd_body *body_of(const msd_model *m, int k)
{
    return k == 0 ? &m->base : &m->link[k - 1].body;
}

static inline void ref_quat_matrix(const double qd[4], hp R[3][3])
{
    const hp w = (hp)qd[0], x = (hp)qd[1], y = (hp)qd[2], z = (hp)qd[3];
    R[0][0] = 1 - 2 * (y * y + z * z);
    R[0][1] = 2 * (x * y - w * z);
    R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z);
    R[1][1] = 1 - 2 * (x * x + z * z);
    R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y);
    R[2][1] = 2 * (y * z + w * x);
    R[2][2] = 1 - 2 * (x * x + y * y);
}

static inline void ref_geometry(const msd_model *m, const msd_state *s, ref_geo *g)
{
    memset(g, 0, sizeof(*g));
    g->n = m->n;
    hp first[3] = {0, 0, 0}, M = 0;
    for (int i = 0; i < 3; ++i) {
        g->C[0][i][i] = 1;
    }
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = body_of(m, k);
        if (k > 0) {
            double A[3][3];
            CHECK_STATUS(msd_joint_rotation(m, k, s->theta[k - 1], A), MSD_OK);
            hp bk[3], Cb[3];
            hv_from(m->link[k - 1].b, bk);
            hm_mul(g->C[k - 1], bk, Cb);
            for (int i = 0; i < 3; ++i) {
                g->o[k][i] = g->o[k - 1][i] + Cb[i];
                for (int j = 0; j < 3; ++j) {
                    g->C[k][i][j] = g->C[k - 1][i][0] * (hp)A[0][j] +
                                    g->C[k - 1][i][1] * (hp)A[1][j] +
                                    g->C[k - 1][i][2] * (hp)A[2][j];
                }
            }
        }
        hp com[3], Cc[3];
        hv_from(b->com, com);
        hm_mul(g->C[k], com, Cc);
        g->mass[k] = (hp)b->mass;
        M += g->mass[k];
        for (int i = 0; i < 3; ++i) {
            g->c[k][i] = g->o[k][i] + Cc[i];
            first[i] += g->mass[k] * g->c[k][i];
        }
    }
    for (int i = 0; i < 3; ++i) {
        g->rcm[i] = first[i] / M;
    }
    for (int k = 0; k <= m->n; ++k) {
        for (int i = 0; i < 3; ++i) {
            g->rho[k][i] = g->c[k][i] - g->rcm[i];
        }
    }
    ref_quat_matrix(s->q_base, g->R0);
    hp r[3], rb[3];
    hv_from(s->r_inertial, r);
    hm_tmul(g->R0, r, rb);
    for (int i = 0; i < 3; ++i) {
        /* r_inertial: O_0 (PAPER form) or the system centre of mass (ORBIT form) */
        g->R[i] = s->form == MSD_FORM_ORBIT ? rb[i] : rb[i] + g->rcm[i];
        g->pole[i] = g->R0[2][i];
    }
}

/* The exact gravity-gradient torque of the model (point masses at the centres of mass plus
 * each body's couple) about the system centre of mass, base frame. */
static inline void ref_torque(const msd_gravity *gr, const msd_model *m, ref_geo *g, hp T[3])
{
    T[0] = T[1] = T[2] = 0;
    for (int k = 0; k <= m->n; ++k) {
        hp r[3], a[3], f[3], t[3], x[3], e[3], Tk[3], Tb[3];
        for (int i = 0; i < 3; ++i) {
            r[i] = g->R[i] + g->rho[k][i];
        }
        ref_accel(gr, r, g->pole, a);
        for (int i = 0; i < 3; ++i) {
            f[i] = g->mass[k] * a[i];
        }
        hv_cross(g->rho[k], f, t);
        hm_tmul(g->C[k], r, x);
        hm_tmul(g->C[k], g->pole, e);
        ref_couple(gr, body_of(m, k), x, e, Tk);
        hm_mul(g->C[k], Tk, Tb);
        for (int i = 0; i < 3; ++i) {
            T[i] += t[i] + Tb[i];
        }
    }
}

/* The torque about the system centre of mass of the loads as stored (doubles), summed in
 * high precision: sum_k (O_k - r_cm) x C_k F_k + C_k G_k, G_k about O_k. */
static inline void loads_torque(ref_geo *g, const msd_loads *ld, hp T[3])
{
    T[0] = T[1] = T[2] = 0;
    for (int k = 0; k <= g->n; ++k) {
        hp F[3], G[3], Fb[3], Gb[3], arm[3], t[3];
        hv_from(ld->force[k], F);
        hv_from(ld->moment[k], G);
        hm_mul(g->C[k], F, Fb);
        hm_mul(g->C[k], G, Gb);
        for (int i = 0; i < 3; ++i) {
            arm[i] = g->o[k][i] - g->rcm[i];
        }
        hv_cross(arm, Fb, t);
        for (int i = 0; i < 3; ++i) {
            T[i] += t[i] + Gb[i];
        }
    }
}

/* What the representation of the loads allows: each stored force and moment is a double,
 * rounded to half an ulp, and the moment about O_k holds com_k x F_k: the torque about the
 * system centre of mass implied by the loads is uncertain by about
 *   eps sum_k (|O_k - r_cm| + |com_k|) |F_k|,
 * whatever the gravity computation (4 times that is the bound checked). */
static inline double loads_rounding_bound(ref_geo *g, const msd_model *m, const msd_loads *ld)
{
    double b = 0.0;
    for (int k = 0; k <= g->n; ++k) {
        hp arm[3];
        for (int i = 0; i < 3; ++i) {
            arm[i] = g->o[k][i] - g->rcm[i];
        }
        b += (hv_norm(arm) + v_norm(body_of(m, k)->com)) * v_norm(ld->force[k]) +
             v_norm(ld->moment[k]);
    }
    return 4.0 * DBL_EPSILON * b;
}

/* ---- the naive double computation (for comparison only) ---- */

/* The same model in plain doubles with a_k = -mu r_k / |r_k|^3 at r_k = R + rho_k (rho_k from
 * the geometry, as in the library: only the acceleration differs). Returns the torque about
 * the system centre of mass (base frame) and, if ld != NULL, the loads this form gives. */
static inline void naive_torque(const msd_gravity *gr, const msd_model *m, const msd_state *s,
                         double T[3], msd_loads *ld)
{
    double C[MSD_MAX_LINKS + 1][3][3], o[3] = {0, 0, 0}, c[MSD_MAX_LINKS + 1][3];
    double first[3] = {0, 0, 0}, M = 0.0;
    memset(C, 0, sizeof(C));
    C[0][0][0] = C[0][1][1] = C[0][2][2] = 1.0;
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = body_of(m, k);
        if (k > 0) {
            double A[3][3];
            CHECK_STATUS(msd_joint_rotation(m, k, s->theta[k - 1], A), MSD_OK);
            for (int i = 0; i < 3; ++i) {
                const double *bk = m->link[k - 1].b;
                o[i] += C[k - 1][i][0] * bk[0] + C[k - 1][i][1] * bk[1] + C[k - 1][i][2] * bk[2];
                for (int j = 0; j < 3; ++j) {
                    C[k][i][j] = C[k - 1][i][0] * A[0][j] + C[k - 1][i][1] * A[1][j] +
                                 C[k - 1][i][2] * A[2][j];
                }
            }
        }
        for (int i = 0; i < 3; ++i) {
            c[k][i] = o[i] + C[k][i][0] * b->com[0] + C[k][i][1] * b->com[1] +
                      C[k][i][2] * b->com[2];
            first[i] += b->mass * c[k][i];
        }
        M += b->mass;
    }
    double R0[3][3], R[3];
    tu_quat_matrix(s->q_base, R0);
    for (int i = 0; i < 3; ++i) {
        R[i] = R0[0][i] * s->r_inertial[0] + R0[1][i] * s->r_inertial[1] +
               R0[2][i] * s->r_inertial[2] + (s->form == MSD_FORM_ORBIT ? 0.0 : first[i] / M);
    }
    if (ld != NULL) {
        CHECK_STATUS(msd_loads_zero(ld), MSD_OK);
    }
    T[0] = T[1] = T[2] = 0.0;
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = body_of(m, k);
        double rho[3], r[3], f[3];
        for (int i = 0; i < 3; ++i) {
            rho[i] = c[k][i] - first[i] / M;
            r[i] = R[i] + rho[i];
        }
        const double rn = v_norm(r), k3 = gr->mu / (rn * rn * rn);
        for (int i = 0; i < 3; ++i) {
            f[i] = -b->mass * k3 * r[i];
        }
        T[0] += rho[1] * f[2] - rho[2] * f[1];
        T[1] += rho[2] * f[0] - rho[0] * f[2];
        T[2] += rho[0] * f[1] - rho[1] * f[0];
        /* the couple: 3 mu / r^5 x x J x, body frame */
        double x[3], Jx[3], tb[3];
        for (int i = 0; i < 3; ++i) {
            x[i] = C[k][0][i] * r[0] + C[k][1][i] * r[1] + C[k][2][i] * r[2];
        }
        for (int i = 0; i < 3; ++i) {
            Jx[i] = b->inertia[i][0] * x[0] + b->inertia[i][1] * x[1] + b->inertia[i][2] * x[2];
        }
        const double k5 = 3.0 * k3 / (rn * rn);
        tb[0] = k5 * (x[1] * Jx[2] - x[2] * Jx[1]);
        tb[1] = k5 * (x[2] * Jx[0] - x[0] * Jx[2]);
        tb[2] = k5 * (x[0] * Jx[1] - x[1] * Jx[0]);
        for (int i = 0; i < 3; ++i) {
            T[i] += C[k][i][0] * tb[0] + C[k][i][1] * tb[1] + C[k][i][2] * tb[2];
        }
        if (ld != NULL) {
            double fb[3];
            for (int i = 0; i < 3; ++i) {
                fb[i] = C[k][0][i] * f[0] + C[k][1][i] * f[1] + C[k][2][i] * f[2];
            }
            CHECK_STATUS(msd_loads_add_force(ld, m, k, b->com, fb), MSD_OK);
            CHECK_STATUS(msd_loads_add_couple(ld, m, k, tb), MSD_OK);
        }
    }
}

/* ---- fixtures ---- */

static inline msd_gravity earth(int use_j2)
{
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = use_j2;
    return g;
}

static inline void random_unit(tu_rng *r, double u[3])
{
    double q[4], R[3][3];
    tu_random_quat(r, q);
    tu_quat_matrix(q, R);
    u[0] = R[0][0];
    u[1] = R[1][0];
    u[2] = R[2][0];
}

/* A rigid body of principal second moments per unit mass sigma (m^2) about its centre of mass,
 * principal axes turned by Rp (body <- principal): inertia J = m Rp diag(sy+sz, sx+sz, sx+sy)
 * Rp^T, and the six mass points m/6 at +-sqrt(3 sigma_i) along the principal axes that have
 * exactly this mass, centre of mass and inertia (their odd moments vanish too). */
typedef struct point_body {
    double mass;
    double J[3][3];
    double p[6][3];   /* mass points from the centre of mass, body frame */
} point_body;

static inline void point_body_make(double mass, const double sigma[3], double Rp[3][3],
                            point_body *pb)
{
    const double I[3] = {mass * (sigma[1] + sigma[2]), mass * (sigma[0] + sigma[2]),
                         mass * (sigma[0] + sigma[1])};
    pb->mass = mass;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            pb->J[i][j] = Rp[i][0] * I[0] * Rp[j][0] + Rp[i][1] * I[1] * Rp[j][1] +
                          Rp[i][2] * I[2] * Rp[j][2];
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            pb->J[j][i] = pb->J[i][j];
        }
    }
    for (int a = 0; a < 3; ++a) {
        const double d = sqrt(3.0 * sigma[a]);
        for (int i = 0; i < 3; ++i) {
            pb->p[2 * a][i] = d * Rp[i][a];
            pb->p[2 * a + 1][i] = -d * Rp[i][a];
        }
    }
}

/* The exact torque about the centre of mass of the mass points, body frame: body attitude
 * R0 (inertial <- body), centre of mass at r (inertial). */
static inline void point_body_torque(const msd_gravity *g, const point_body *pb, hp R0[3][3],
                              const double r[3], hp T[3])
{
    const hp pole[3] = {0, 0, 1};
    hp rc[3];
    hv_from(r, rc);
    T[0] = T[1] = T[2] = 0;
    for (int j = 0; j < 6; ++j) {
        hp pbody[3], p[3], x[3], a[3], f[3], t[3];
        hv_from(pb->p[j], pbody);
        hm_mul(R0, pbody, p);
        for (int i = 0; i < 3; ++i) {
            x[i] = rc[i] + p[i];
        }
        ref_accel(g, x, pole, a);
        for (int i = 0; i < 3; ++i) {
            f[i] = (hp)pb->mass / 6 * a[i];
        }
        hv_cross(p, f, t);
        for (int i = 0; i < 3; ++i) {
            T[i] += t[i];
        }
    }
    hp Tb[3];
    hm_tmul(R0, T, Tb);
    T[0] = Tb[0];
    T[1] = Tb[1];
    T[2] = Tb[2];
}

/* The closed form 3 mu / r^3 u x (J u), u = r/|r|, computed in the inertial frame in double
 * (J turned there), returned in the body frame. */
static inline void closed_form_torque(double mu, double J[3][3], double R0[3][3],
                               const double r[3], double T[3])
{
    double Ji[3][3], u[3], Ju[3], t[3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0.0;
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) {
                    s += R0[i][a] * J[a][b] * R0[j][b];
                }
            }
            Ji[i][j] = s;
        }
    }
    const double rn = v_norm(r);
    for (int i = 0; i < 3; ++i) {
        u[i] = r[i] / rn;
    }
    for (int i = 0; i < 3; ++i) {
        Ju[i] = Ji[i][0] * u[0] + Ji[i][1] * u[1] + Ji[i][2] * u[2];
    }
    const double k = 3.0 * mu / (rn * rn * rn);
    t[0] = k * (u[1] * Ju[2] - u[2] * Ju[1]);
    t[1] = k * (u[2] * Ju[0] - u[0] * Ju[2]);
    t[2] = k * (u[0] * Ju[1] - u[1] * Ju[0]);
    for (int i = 0; i < 3; ++i) {
        T[i] = R0[0][i] * t[0] + R0[1][i] * t[1] + R0[2][i] * t[2];
    }
}

static inline void rotation_matrix_of(tu_rng *r, double q[4], double R[3][3])
{
    tu_random_quat(r, q);
    tu_quat_matrix(q, R);
}

#endif /* MSD_TEST_GRAVITY_H */
