/* test_gravity.c - central-body gravity (msd_gravity.h, src/gravity.c).
 *
 * References are computed here, in the widest float the compiler has (__float128 with gcc and
 * clang on x86-64, else long double), by a direct sum -mu m_k r_k / |r_k|^3 that needs no care
 * at that precision; exact sums over mass points stand for rigid bodies. Checks: the torque on
 * one rigid body against the closed form 3 mu/r^3 u x J u (and the closed form against the
 * exact sum over an equivalent set of mass points), the torque of a locked chain against the
 * closed form of its composite inertia, the tidal precision on the prototype (Battin
 * against the naive form), J2 (acceleration and couple), a circular orbit, the pitch
 * libration of an Earth-pointing body and of a link about its joint, the loads and the
 * callback, and bad input. Measured figures are printed to stdout. */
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

static msd_work work;

/* ---- high-precision helpers (test code only) ---- */

static hp hp_sqrt(hp a)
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

static hp hv_dot(const hp a[3], const hp b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void hv_cross(const hp a[3], const hp b[3], hp out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out = M x or M^T x */
static void hm_mul(hp M[3][3], const hp x[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = M[i][0] * x[0] + M[i][1] * x[1] + M[i][2] * x[2];
    }
}

static void hm_tmul(hp M[3][3], const hp x[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = M[0][i] * x[0] + M[1][i] * x[1] + M[2][i] * x[2];
    }
}

static void hv_from(const double a[3], hp out[3])
{
    for (int i = 0; i < 3; ++i) {
        out[i] = (hp)a[i];
    }
}

static double hv_dist(const hp a[3], const double b[3])
{
    double d = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double e = (double)(a[i] - (hp)b[i]);
        d += e * e;
    }
    return sqrt(d);
}

static double hv_norm(const hp a[3])
{
    return (double)hp_sqrt(hv_dot(a, a));
}

static double v_norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static double v_dist(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return v_norm(d);
}

/* The exact field in high precision: point mass plus J2 (pole = inertial z, components in any
 * frame where the pole is e). */
static void ref_accel(const msd_gravity *g, const hp r[3], const hp e[3], hp a[3])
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
static hp ref_j2_potential(const msd_gravity *g, const hp r[3])
{
    const hp r2 = hv_dot(r, r), rn = hp_sqrt(r2), s2 = r[2] * r[2] / r2;
    const hp Re = (hp)g->radius;
    return -(hp)g->mu * (hp)g->j2 * Re * Re * (3 * s2 - 1) / (2 * r2 * rn);
}

/* The gradient couple of inertia J at x (body frame), pole e, in high precision: the same
 * closed form as the library (MacCullagh, point mass + J2), written independently. */
static void ref_couple(const msd_gravity *g, const msd_body *body, const hp x[3],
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

static const msd_body *body_of(const msd_model *m, int k)
{
    return k == 0 ? &m->base : &m->link[k - 1].body;
}

static void ref_quat_matrix(const double qd[4], hp R[3][3])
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

static void ref_geometry(const msd_model *m, const msd_state *s, ref_geo *g)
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
static void ref_torque(const msd_gravity *gr, const msd_model *m, ref_geo *g, hp T[3])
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
static void loads_torque(ref_geo *g, const msd_loads *ld, hp T[3])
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
static double loads_rounding_bound(ref_geo *g, const msd_model *m, const msd_loads *ld)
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
static void naive_torque(const msd_gravity *gr, const msd_model *m, const msd_state *s,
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

static msd_gravity earth(int use_j2)
{
    msd_gravity g;
    CHECK_STATUS(msd_gravity_earth(&g), MSD_OK);
    g.use_j2 = use_j2;
    return g;
}

static void random_unit(tu_rng *r, double u[3])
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

static void point_body_make(double mass, const double sigma[3], double Rp[3][3],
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
static void point_body_torque(const msd_gravity *g, const point_body *pb, hp R0[3][3],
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
static void closed_form_torque(double mu, double J[3][3], double R0[3][3],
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

static void rotation_matrix_of(tu_rng *r, double q[4], double R[3][3])
{
    tu_random_quat(r, q);
    tu_quat_matrix(q, R);
}

/* ---- one rigid body: the closed form ---- */

/* Sizes: sigma up to 0.04 m^2 (mass points 0.35 m from the centre of mass) at 7000 km. The
 * closed form is the quadrupole term of the exact torque; with the odd moments zero (central
 * symmetry) the first neglected term is the hexadecapole one, relative (d/r)^2 times a
 * coefficient of order 10: about 3e-14 here, below the 1e-12 of the check. The check of the
 * closed form against the exact sum is then meaningful to 1e-12 (and the next test shows the
 * exact sum does resolve the neglected terms when the body is made larger). */
static void single_body_torque_equals_closed_form(void)
{
    tu_rng rng = {11};
    const msd_gravity g = earth(0);
    double worst_lib = 0.0, worst_exact = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {tu_uniform(&rng, 0.005, 0.04), tu_uniform(&rng, 0.005, 0.04),
                                 tu_uniform(&rng, 0.005, 0.04)};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(tu_uniform(&rng, 50.0, 2000.0), sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        const double rn = tu_uniform(&rng, 6.6e6, 4.2e7);
        for (int i = 0; i < 3; ++i) {
            r[i] = rn * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        /* the centre of mass is the body origin: the stored moment is the torque about it */
        double Tc[3];
        closed_form_torque(g.mu, pb.J, R0, r, Tc);
        hp R0h[3][3], Te[3];
        ref_quat_matrix(s.q_base, R0h);
        point_body_torque(&g, &pb, R0h, r, Te);
        const double scale = v_norm(Tc);
        worst_lib = fmax(worst_lib, v_dist(ld.moment[0], Tc) / scale);
        worst_exact = fmax(worst_exact, hv_dist(Te, Tc) / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(ld.moment[0][i], Tc[i], 1e-12, scale);
            CHECK_CLOSE((double)Te[i], Tc[i], 1e-12, scale);
        }
        /* the field at the centre of mass is the point-mass field: here all of it is the
         * uniform part (a single body has no tidal force) */
        double a[3];
        CHECK_STATUS(msd_gravity_acceleration(&g, r, a), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(ld.accel_inertial[i], a[i], 1e-14, v_norm(a));
            CHECK(fabs(ld.force[0][i]) <= 1e-14 * pb.mass * v_norm(a));
        }
    }
    printf("  single body: |loads - closed form| / |T| = %.2e, |exact (%s, 6 mass points) - "
           "closed form| / |T| = %.2e\n",
           worst_lib, HP_NAME, worst_exact);
}

/* The exact sum is not trivially equal to the closed form: made 1e3 times larger (mass points
 * 350 m out) the body shows the neglected (d/r)^2 terms, 1e6 times larger than above. */
static void exact_reference_resolves_the_neglected_terms(void)
{
    tu_rng rng = {12};
    const msd_gravity g = earth(0);
    double ratio_small = 0.0, ratio_large = 0.0;
    for (int trial = 0; trial < 5; ++trial) {
        double sigma[3] = {0.04, 0.02, 0.01}, qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        hp R0h[3][3];
        ref_quat_matrix(q, R0h);
        for (int size = 0; size < 2; ++size) {
            point_body pb;
            point_body_make(100.0, sigma, Rp, &pb);
            double Tc[3];
            hp Te[3];
            closed_form_torque(g.mu, pb.J, R0, r, Tc);
            point_body_torque(&g, &pb, R0h, r, Te);
            const double d = sqrt(3.0 * sigma[0]);
            const double rel = hv_dist(Te, Tc) / v_norm(Tc) / ((d / R_LEO) * (d / R_LEO));
            if (size == 0) {
                ratio_small = fmax(ratio_small, rel);
            } else {
                ratio_large = fmax(ratio_large, rel);
                /* the neglected terms are of order (d/r)^2: coefficient between 0.01 and 100 */
                CHECK(rel > 1e-2 && rel < 1e2);
            }
            for (int i = 0; i < 3; ++i) {
                sigma[i] *= 1e6;
            }
        }
    }
    printf("  (exact - closed form) / |T| / (d/r)^2: %.2f at d = 0.35 m, %.2f at d = 350 m\n",
           ratio_small, ratio_large);
}

/* A body whose centre of mass is away from its origin: the torque about the centre of mass
 * seen through the loads is moment - com x force, and the stored moment holds com x m g
 * (1e3 N m) rounded, 1e-13..1e-12 N m, up to 1e-7 of a gradient torque of 1e-5 N m: the
 * representation's floor (loads_rounding_bound), checked as such. The diagnostic gives the
 * torque from the couple itself, checked against the closed form to 1e-12. */
static void offset_body_torque_through_loads_and_diagnostic(void)
{
    tu_rng rng = {13};
    const msd_gravity g = earth(0);
    double worst_loads = 0.0, worst_diag = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {0.04, 0.02, 0.01};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r_cm[3], r_o[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(200.0, sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        for (int i = 0; i < 3; ++i) {
            base.com[i] = tu_uniform(&rng, -1.0, 1.0);
        }
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r_cm[i] = R_LEO * u[i];
        }
        for (int i = 0; i < 3; ++i) {
            r_o[i] = r_cm[i] - (R0[i][0] * base.com[0] + R0[i][1] * base.com[1] +
                                R0[i][2] * base.com[2]);
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r_o, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tl[3];
        loads_torque(&geo, &ld, Tl);
        double Td[3], Rcm[3], Tc[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, Td, Rcm), MSD_OK);
        closed_form_torque(g.mu, pb.J, R0, Rcm, Tc);
        const double scale = v_norm(Tc), bound = loads_rounding_bound(&geo, &m, &ld);
        worst_loads = fmax(worst_loads, hv_dist(Tl, Tc) / bound);
        worst_diag = fmax(worst_diag, v_dist(Td, Tc) / scale);
        CHECK(v_dist(Rcm, r_cm) < 1e-8);
        /* the loads' rounding, plus the closed form's own (size/r)^2 truncation */
        CHECK(hv_dist(Tl, Tc) <= bound + 1e-13 * scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(Td[i], Tc[i], 1e-12, scale);
        }
    }
    printf("  offset body (|com| <= 1.7 m, |T| ~ 1e-5 N m): diagnostic vs closed form %.2e "
           "relative; through the loads %.2f of the rounding bound of the loads (~1e-12 N m)\n",
           worst_diag, worst_loads);
}

/* ---- a locked chain: the closed form of the composite inertia ---- */

/* A 20 kg base and six 30 kg links whose centres of mass sit at +-d_i along the base axes
 * (joints at O_0, all angles 0): a rigid, centrally symmetric system, so the torque that the
 * tidal forces between the bodies and the bodies' couples make together is the closed form of
 * the composite inertia J_sys about the system centre of mass, up to (d/r)^2 (2e-14). */
static void locked_chain_torque_equals_closed_form_of_composite_inertia(void)
{
    tu_rng rng = {21};
    const msd_gravity g = earth(0);
    const double d[3] = {0.8, 0.5, 0.3};
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 20.0;
    base.inertia[0][0] = 0.3;
    base.inertia[1][1] = 0.4;
    base.inertia[2][2] = 0.5;
    msd_link links[6];
    memset(links, 0, sizeof(links));
    double Jsys[3][3];
    memcpy(Jsys, base.inertia, sizeof(Jsys));
    for (int k = 0; k < 6; ++k) {
        msd_link *l = &links[k];
        l->q[0] = 1.0;
        l->axis[k % 3] = 1.0;
        l->body.mass = 30.0;
        l->body.com[k / 2] = (k % 2 ? -1.0 : 1.0) * d[k / 2];
        l->body.inertia[0][0] = 0.03 + 0.003 * (k / 2); /* the same in each pair */
        l->body.inertia[1][1] = 0.03;
        l->body.inertia[2][2] = 0.04;
        l->body.inertia[0][1] = l->body.inertia[1][0] = 0.001;
        const double *c = l->body.com, c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                Jsys[i][j] += l->body.inertia[i][j] +
                              l->body.mass * ((i == j ? c2 : 0.0) - c[i] * c[j]);
            }
        }
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 6), MSD_OK);
    double worst_closed = 0.0, worst_ref = 0.0, worst_loads = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        double q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        double T[3], Rcm[3], Tc[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, Rcm), MSD_OK);
        closed_form_torque(g.mu, Jsys, R0, Rcm, Tc);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3], Tl[3];
        ref_torque(&g, &m, &geo, Tr);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        loads_torque(&geo, &ld, Tl);
        const double scale = v_norm(Tc), bound = loads_rounding_bound(&geo, &m, &ld);
        worst_closed = fmax(worst_closed, v_dist(T, Tc) / scale);
        worst_ref = fmax(worst_ref, hv_dist(Tr, T) / scale);
        worst_loads = fmax(worst_loads, hv_dist(Tl, Tc) / scale);
        CHECK(hv_dist(Tl, Tc) <= bound + 1e-13 * scale); /* + the closed form's truncation */
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(T[i], Tc[i], 1e-12, scale);
            CHECK_CLOSE((double)Tr[i], T[i], 1e-14, scale);
        }
    }
    printf("  locked chain (7 bodies): diagnostic vs closed form %.2e, vs exact model %.2e; "
           "through the loads %.2e (relative, within the loads' rounding bound)\n",
           worst_closed, worst_ref, worst_loads);
}

/* Random chains (test_models.h) anywhere at 7000 km: the diagnostic torque against the exact
 * torque of the same model. Without central symmetry the closed form of J_sys is only good to
 * O(size/r) (about 1e-7 here): printed, to show why the test above needs the symmetry. */
static void random_chain_torque_matches_exact_model(void)
{
    tu_rng rng = {22};
    double worst_ref = 0.0, worst_closed = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
        const msd_gravity g = earth(trial % 2);
        msd_model m;
        msd_state s;
        const int n = 1 + trial % 8;
        CHECK(tu_random_system(&rng, n, trial % 4, 0.1, &m, &s));
        if ((trial / 2) % 2) { /* both forms: r_inertial is then the centre of mass */
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        double u[3];
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            s.r_inertial[i] = R_LEO * u[i];
        }
        double T[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, T, NULL), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3];
        ref_torque(&g, &m, &geo, Tr);
        const double scale = hv_norm(Tr);
        worst_ref = fmax(worst_ref, hv_dist(Tr, T) / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(T[i], (double)Tr[i], 1e-13, scale);
        }
        if (!g.use_j2) {
            /* composite inertia about the system centre of mass, base frame, from geo */
            double J[3][3], Rcm[3], Tc[3];
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    hp sum = 0;
                    for (int k = 0; k <= n; ++k) {
                        const msd_body *b = body_of(&m, k);
                        hp Jk = 0;
                        for (int a = 0; a < 3; ++a) {
                            for (int c = 0; c < 3; ++c) {
                                Jk += geo.C[k][i][a] * (hp)b->inertia[a][c] * geo.C[k][j][c];
                            }
                        }
                        const hp *p = geo.rho[k];
                        sum += Jk + geo.mass[k] * ((i == j ? hv_dot(p, p) : 0) - p[i] * p[j]);
                    }
                    J[i][j] = (double)sum;
                }
            }
            for (int i = 0; i < 3; ++i) {
                Rcm[i] = (double)geo.R[i];
            }
            /* the closed form in the base frame (attitude 1, position R in base frame) */
            double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
            closed_form_torque(g.mu, J, I3, Rcm, Tc);
            worst_closed = fmax(worst_closed, v_dist(Tc, T) / v_norm(Tc));
        }
    }
    printf("  random chains: diagnostic vs exact model %.2e; closed form of J_sys off by %.2e "
           "(size/r terms)\n",
           worst_ref, worst_closed);
}

/* ---- the prototype: tidal precision, Battin against naive ---- */

/* A 1e4 kg base carrying a 10 m, 300 kg arm of three links at 7000 km, random angles and
 * attitudes; the error of the gravity-gradient torque about the system centre of mass against
 * the exact torque of the same model, for: the library's diagnostic (Battin), the naive double
 * form, and the torque implied by the stored loads (library and naive), summed exactly. */
static void prototype_tidal_precision_battin_vs_naive(void)
{
    msd_body base;
    memset(&base, 0, sizeof(base));
    base.mass = 1.0e4;
    base.com[0] = 0.1;
    base.com[1] = -0.05;
    base.com[2] = 0.2;
    base.inertia[0][0] = 6000.0;
    base.inertia[1][1] = 8000.0;
    base.inertia[2][2] = 7000.0;
    msd_link links[3];
    memset(links, 0, sizeof(links));
    const double L = 10.0 / 3.0;
    for (int k = 0; k < 3; ++k) {
        msd_link *l = &links[k];
        l->q[0] = 1.0;
        l->b[0] = k == 0 ? 1.0 : L;
        l->b[2] = k == 0 ? 0.8 : 0.0;
        l->axis[k == 0 ? 2 : 1] = 1.0;
        l->body.mass = 100.0;
        l->body.com[0] = L / 2.0;
        l->body.inertia[0][0] = 0.5;
        l->body.inertia[1][1] = 100.0 * L * L / 12.0;
        l->body.inertia[2][2] = 100.0 * L * L / 12.0;
    }
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, links, 3), MSD_OK);
    const msd_gravity g = earth(0);
    tu_rng rng = {31};
    double e_battin = 0.0, e_naive = 0.0, e_loads = 0.0, e_naive_loads = 0.0, t_max = 0.0;
    double bound_max = 0.0, e_dyn = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
        double q[4], u[3], r[3], theta[3];
        tu_random_quat(&rng, q);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
            theta[i] = tu_uniform(&rng, -PI, PI);
        }
        msd_state s;
        CHECK_STATUS(msd_model_set_form(&m, trial % 2 ? MSD_FORM_ORBIT : MSD_FORM_PAPER), MSD_OK);
        CHECK_STATUS(msd_state_set(&m, r, q, theta, NULL, 0.0, &s), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        hp Tr[3], Tl[3], Tnl[3];
        ref_torque(&g, &m, &geo, Tr);
        double Tb[3], Tn[3];
        CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, Tb, NULL), MSD_OK);
        msd_loads ld, nl;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        loads_torque(&geo, &ld, Tl);
        naive_torque(&g, &m, &s, Tn, &nl);
        loads_torque(&geo, &nl, Tnl);
        t_max = fmax(t_max, hv_norm(Tr));
        e_battin = fmax(e_battin, hv_dist(Tr, Tb));
        e_naive = fmax(e_naive, hv_dist(Tr, Tn));
        double Tld[3], Tnld[3];
        for (int i = 0; i < 3; ++i) {
            Tld[i] = (double)Tl[i];
            Tnld[i] = (double)Tnl[i];
        }
        e_loads = fmax(e_loads, hv_dist(Tr, Tld));
        e_naive_loads = fmax(e_naive_loads, hv_dist(Tr, Tnld));
        const double bound = loads_rounding_bound(&geo, &m, &ld);
        bound_max = fmax(bound_max, bound);
        CHECK(hv_dist(Tr, Tld) <= bound);
        if (s.form == MSD_FORM_ORBIT) {
            /* what the dynamics sees: dL/dt, the moment about the centre of mass (inertial) */
            msd_state d;
            CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d), MSD_OK);
            hp Ti[3];
            hm_mul(geo.R0, Tr, Ti);
            e_dyn = fmax(e_dyn, hv_dist(Ti, d.H0));
        }
    }
    printf("  prototype (1e4 kg + 3 x 100 kg, 10 m arm, 7000 km; |T| up to %.3g N m), worst of "
           "100 states, reference %s:\n"
           "    gravity-gradient torque: Battin (msd_gravity_torque_about_com) %.2e N m, "
           "naive double %.2e N m\n"
           "    implied by the stored loads (double forces, summed exactly): library %.2e N m, "
           "naive forces %.2e N m (rounding bound of the loads up to %.2e N m)\n"
           "    as the dynamics sees it (ORBIT form dL/dt from these loads): %.2e N m\n",
           t_max, HP_NAME, e_battin, e_naive, e_loads, e_naive_loads, bound_max, e_dyn);
    CHECK(e_battin < 1e-15);
    CHECK(e_battin * 100.0 < e_naive);
}

/* ---- J2 ---- */

/* The J2 acceleration is the gradient of the J2 potential (central differences in high
 * precision, h = 1 m: truncation (h/r)^2), the point-mass part is -mu r/|r|^3. */
static void j2_acceleration_is_gradient_of_potential(void)
{
    tu_rng rng = {41};
    const msd_gravity g1 = earth(1), g0 = earth(0);
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        double u[3], r[3], a1[3], a0[3];
        random_unit(&rng, u);
        const double rn = tu_uniform(&rng, 6.5e6, 4.2e7);
        for (int i = 0; i < 3; ++i) {
            r[i] = rn * u[i];
        }
        CHECK_STATUS(msd_gravity_acceleration(&g1, r, a1), MSD_OK);
        CHECK_STATUS(msd_gravity_acceleration(&g0, r, a0), MSD_OK);
        const double k = g0.mu / (rn * rn * rn);
        double grad[3];
        for (int i = 0; i < 3; ++i) {
            hp rp[3], rm[3];
            hv_from(r, rp);
            hv_from(r, rm);
            rp[i] += 1;
            rm[i] -= 1;
            grad[i] = (double)((ref_j2_potential(&g1, rp) - ref_j2_potential(&g1, rm)) / 2);
        }
        const double scale = v_norm(grad);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(a0[i], -k * r[i], 1e-15, k * rn);
            CHECK_CLOSE(a1[i] - a0[i], grad[i], 1e-11, scale);
            worst = fmax(worst, fabs(a1[i] - a0[i] - grad[i]) / scale);
        }
    }
    printf("  J2 acceleration vs gradient of the J2 potential: %.2e relative\n", worst);
}

/* The J2 part of the gradient couple against the exact torque of six mass points in the J2
 * field (the J2 part of the exact torque is exact_on - exact_off, of the library's
 * lib_on - lib_off). */
static void j2_couple_matches_exact_mass_points(void)
{
    tu_rng rng = {42};
    const msd_gravity g1 = earth(1), g0 = earth(0);
    double worst_total = 0.0, worst_j2 = 0.0, j2_share = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const double sigma[3] = {0.04, 0.02, 0.01};
        double qp[4], Rp[3][3], q[4], R0[3][3], u[3], r[3];
        rotation_matrix_of(&rng, qp, Rp);
        point_body pb;
        point_body_make(500.0, sigma, Rp, &pb);
        msd_body base;
        memset(&base, 0, sizeof(base));
        base.mass = pb.mass;
        memcpy(base.inertia, pb.J, sizeof(base.inertia));
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, NULL, 0), MSD_OK);
        rotation_matrix_of(&rng, q, R0);
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            r[i] = R_LEO * u[i];
        }
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, r, q, NULL, NULL, 0.0, &s), MSD_OK);
        msd_loads l1, l0;
        CHECK_STATUS(msd_loads_zero(&l1), MSD_OK);
        CHECK_STATUS(msd_loads_zero(&l0), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g1, &m, &s, &l1), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g0, &m, &s, &l0), MSD_OK);
        hp R0h[3][3], T1[3], T0[3];
        ref_quat_matrix(s.q_base, R0h);
        point_body_torque(&g1, &pb, R0h, r, T1);
        point_body_torque(&g0, &pb, R0h, r, T0);
        hp dT[3];
        double dl[3];
        for (int i = 0; i < 3; ++i) {
            dT[i] = T1[i] - T0[i];
            dl[i] = l1.moment[0][i] - l0.moment[0][i];
        }
        const double scale = hv_norm(T1), scale_j2 = hv_norm(dT);
        worst_total = fmax(worst_total, hv_dist(T1, l1.moment[0]) / scale);
        worst_j2 = fmax(worst_j2, hv_dist(dT, dl) / scale_j2);
        j2_share = fmax(j2_share, scale_j2 / scale);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l1.moment[0][i], (double)T1[i], 1e-12, scale);
            CHECK_CLOSE(dl[i], (double)dT[i], 1e-9, scale_j2);
        }
        /* and the J2 field at the centre of mass (the uniform part) */
        double a[3];
        CHECK_STATUS(msd_gravity_acceleration(&g1, r, a), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l1.accel_inertial[i], a[i], 1e-14, v_norm(a));
        }
    }
    printf("  J2 couple: total vs exact mass points %.2e, J2 part %.2e relative (J2 part up to "
           "%.1e of the torque)\n",
           worst_total, worst_j2, j2_share);
}

/* With J2 on a chain: every body's force is m_k a(r_k) (msd_gravity_acceleration at its
 * centre of mass), and the diagnostic matches the exact model (random_chain test). */
static void forces_are_the_field_at_each_centre_of_mass(void)
{
    tu_rng rng = {43};
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        const msd_gravity g = earth(trial % 2);
        msd_model m;
        msd_state s;
        const int n = 1 + trial % 6;
        CHECK(tu_random_system(&rng, n, trial % 4, 0.1, &m, &s));
        if ((trial / 2) % 2) {
            CHECK_STATUS(msd_state_convert(&m, &s, MSD_FORM_ORBIT), MSD_OK);
        }
        double u[3];
        random_unit(&rng, u);
        for (int i = 0; i < 3; ++i) {
            s.r_inertial[i] = R_LEO * u[i];
        }
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &ld), MSD_OK);
        ref_geo geo;
        ref_geometry(&m, &s, &geo);
        for (int k = 0; k <= n; ++k) {
            double rk[3], a[3];
            hp rb[3], ri[3];
            for (int i = 0; i < 3; ++i) {
                rb[i] = geo.R[i] + geo.rho[k][i];
            }
            hm_mul(geo.R0, rb, ri);
            for (int i = 0; i < 3; ++i) {
                rk[i] = (double)ri[i];
            }
            CHECK_STATUS(msd_gravity_acceleration(&g, rk, a), MSD_OK);
            hp ah[3], ab[3], ak[3];
            hv_from(a, ah);
            hm_tmul(geo.R0, ah, ab);
            hm_tmul(geo.C[k], ab, ak);
            /* the stored force is the tidal part; the field at the system's centre of mass is
             * the loads' uniform acceleration: together the field at r_k */
            hp au[3], aub[3], auk[3];
            hv_from(ld.accel_inertial, au);
            hm_tmul(geo.R0, au, aub);
            hm_tmul(geo.C[k], aub, auk);
            const double mk = body_of(&m, k)->mass, scale = mk * v_norm(a);
            for (int i = 0; i < 3; ++i) {
                const double f = mk * (double)ak[i];
                const double stored = (double)((hp)ld.force[k][i] + (hp)mk * auk[i]);
                CHECK_CLOSE(stored, f, 1e-14, scale);
                worst = fmax(worst, fabs(stored - f) / scale);
            }
        }
    }
    printf("  forces vs m_k a(r_k): %.2e relative\n", worst);
}

/* Reaction wheels: the base's inertia excludes the rotors' axial inertia (msd.h), but their
 * mass feels the gradient; the base's couple is that of the base with the rotors' axial
 * inertia added, as for the same base without wheels holding it. */
static void wheel_rotors_feel_the_gradient(void)
{
    tu_rng rng = {44};
    const msd_gravity g = earth(1);
    msd_model m, mw;
    msd_state s;
    CHECK(tu_random_system(&rng, 2, TU_AXES_RANDOM, 0.1, &m, &s));
    const double axes[2][3] = {{1.0, 0.0, 0.0}, {0.3, -0.5, 0.8}};
    const double Jw[2] = {0.7, 1.3};
    msd_body base = m.base;
    msd_link links[2] = {m.link[0], m.link[1]};
    mw = m;
    for (int w = 0; w < 2; ++w) {
        CHECK_STATUS(msd_model_add_wheel(&mw, axes[w], Jw[w], 0.0), MSD_OK);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                base.inertia[i][j] += Jw[w] * mw.wheel_axis[w][i] * mw.wheel_axis[w][j];
            }
        }
    }
    msd_model mj;
    CHECK_STATUS(msd_model_build(&mj, &base, links, 2), MSD_OK);
    s.r_inertial[0] = 5e6;
    s.r_inertial[1] = 4e6;
    s.r_inertial[2] = 2e6;
    msd_loads lw, lj, l0;
    CHECK_STATUS(msd_loads_zero(&lw), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&lj), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&l0), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &mw, &s, &lw), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &mj, &s, &lj), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &l0), MSD_OK);
    double diff = 0.0;
    for (int k = 0; k <= 2; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(lw.moment[k][i], lj.moment[k][i], 1e-13, v_norm(lj.moment[k]));
            CHECK(lw.force[k][i] == lj.force[k][i]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        diff = fmax(diff, fabs(lw.moment[0][i] - l0.moment[0][i]));
    }
    CHECK(diff > 1e-9); /* the wheels do change the base's couple */
}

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

/* ---- loads, callback, bad input ---- */

static void loads_are_added_and_callback_equals_direct_call(void)
{
    tu_rng rng = {61};
    const msd_gravity g = earth(1);
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&rng, 5, TU_AXES_MIXED, 0.1, &m, &s));
    s.r_inertial[0] = 4e6;
    s.r_inertial[1] = -3e6;
    s.r_inertial[2] = 5e6;
    msd_loads once, twice;
    CHECK_STATUS(msd_loads_zero(&once), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &once), MSD_OK);
    twice = once;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &twice), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK(twice.force[k][i] == 2.0 * once.force[k][i]);
            CHECK_CLOSE(twice.moment[k][i], 2.0 * once.moment[k][i], 1e-15,
                        v_norm(once.moment[k]));
        }
    }
    /* the motor torques, callback and user pointer are left alone */
    msd_loads other = once;
    other.u[2] = 3.5;
    other.user = &rng;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &other), MSD_OK);
    CHECK(other.u[2] == 3.5 && other.user == &rng && other.callback == NULL);
    /* the callback gives the same derivative as the same loads held constant */
    msd_loads cb;
    CHECK_STATUS(msd_loads_zero(&cb), MSD_OK);
    cb.callback = msd_gravity_load_callback;
    cb.user = (void *)&g;
    msd_state d1, d2;
    CHECK_STATUS(msd_derivatives(&m, &s, &cb, &work, &d1), MSD_OK);
    CHECK_STATUS(msd_derivatives(&m, &s, &once, &work, &d2), MSD_OK);
    CHECK(memcmp(&d1, &d2, sizeof(d1)) == 0);
}

static void bad_input_is_rejected_and_leaves_outputs_untouched(void)
{
    tu_rng rng = {71};
    msd_gravity g = earth(1);
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&rng, 3, TU_AXES_RANDOM, 0.1, &m, &s));
    s.r_inertial[0] = R_LEO;
    msd_loads ld, keep;
    CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        ld.force[k][0] = 1.0 + k;
        ld.moment[k][2] = -2.0 * k;
    }
    keep = ld;
    double T[3] = {7, 7, 7}, a[3] = {7, 7, 7}, r[3] = {R_LEO, 0, 0};
    const double T7[3] = {7, 7, 7};

    CHECK_STATUS(msd_gravity_earth(NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(NULL, r, a), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(&g, NULL, a), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_acceleration(&g, r, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(NULL, &m, &s, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, NULL, &s, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, &m, NULL, &ld), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_torque_about_com(&g, &m, &s, NULL, NULL), MSD_ERR_NULL);
    CHECK_STATUS(msd_gravity_torque_about_com(NULL, &m, &s, T, NULL), MSD_ERR_NULL);

    msd_gravity bad = g;
    bad.mu = 0.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    CHECK_STATUS(msd_gravity_acceleration(&bad, r, a), MSD_ERR_OPTION);
    bad.mu = -1.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    bad.mu = NAN;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_NONFINITE);
    bad = g;
    bad.radius = 0.0;
    CHECK_STATUS(msd_gravity_loads(&bad, &m, &s, &ld), MSD_ERR_OPTION);
    bad.use_j2 = 0; /* radius and J2 are not used without J2 */
    CHECK_STATUS(msd_gravity_acceleration(&bad, r, a), MSD_OK);
    a[0] = a[1] = a[2] = 7.0;
    bad = g;
    bad.j2 = INFINITY;
    CHECK_STATUS(msd_gravity_torque_about_com(&bad, &m, &s, T, NULL), MSD_ERR_NONFINITE);

    /* at the centre of the central body: the field is not finite */
    const double zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 0};
    CHECK_STATUS(msd_gravity_acceleration(&g, zero, a), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_gravity_acceleration(&g, nan3, a), MSD_ERR_NONFINITE);
    msd_body pt;
    memset(&pt, 0, sizeof(pt));
    pt.mass = 1.0;
    pt.inertia[0][0] = pt.inertia[1][1] = pt.inertia[2][2] = 1.0;
    msd_model m1;
    CHECK_STATUS(msd_model_build(&m1, &pt, NULL, 0), MSD_OK);
    msd_state s1;
    CHECK_STATUS(msd_state_set(&m1, (const double[3]){1e-160, 0, 0},
                               (const double[4]){1, 0, 0, 0}, NULL, NULL, 0.0, &s1),
                 MSD_OK);
    msd_loads ld1, keep1;
    CHECK_STATUS(msd_loads_zero(&ld1), MSD_OK);
    ld1.force[0][1] = 5.0;
    keep1 = ld1;
    CHECK_STATUS(msd_gravity_loads(&g, &m1, &s1, &ld1), MSD_ERR_NONFINITE);
    CHECK(memcmp(&ld1, &keep1, sizeof(ld1)) == 0);
    CHECK_STATUS(msd_gravity_torque_about_com(&g, &m1, &s1, T, NULL), MSD_ERR_NONFINITE);
    s1.r_inertial[0] = 0.0;
    CHECK_STATUS(msd_gravity_loads(&g, &m1, &s1, &ld1), MSD_ERR_NONFINITE);
    CHECK(memcmp(&ld1, &keep1, sizeof(ld1)) == 0);

    /* a bad state or model */
    msd_state bs = s;
    bs.theta[1] = NAN;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_NONFINITE);
    bs = s;
    bs.r_inertial[2] = INFINITY;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_NONFINITE);
    bs = s;
    bs.q_base[0] = bs.q_base[1] = bs.q_base[2] = bs.q_base[3] = 0.0;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_QUATERNION);
    bs = s;
    bs.form = 7;
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &ld), MSD_ERR_OPTION);
    msd_model bm = m;
    bm.magic = 0;
    CHECK_STATUS(msd_gravity_loads(&g, &bm, &s, &ld), MSD_ERR_MODEL);
    CHECK(memcmp(&ld, &keep, sizeof(ld)) == 0);
    CHECK(memcmp(T, T7, sizeof(T)) == 0);
    CHECK(a[0] == 7.0 && a[1] == 7.0 && a[2] == 7.0);

    /* a quaternion off unit norm (the stages of a step) is normalised, not rejected */
    bs = s;
    for (int i = 0; i < 4; ++i) {
        bs.q_base[i] *= 1.01;
    }
    msd_loads l_unit, l_off;
    CHECK_STATUS(msd_loads_zero(&l_unit), MSD_OK);
    CHECK_STATUS(msd_loads_zero(&l_off), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &s, &l_unit), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(&g, &m, &bs, &l_off), MSD_OK);
    for (int k = 0; k <= m.n; ++k) {
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(l_off.force[k][i], l_unit.force[k][i], 1e-14, v_norm(l_unit.force[k]));
            CHECK_CLOSE(l_off.moment[k][i], l_unit.moment[k][i], 1e-12,
                        v_norm(l_unit.moment[k]));
        }
    }

    /* the callback: its status as int; msd_step reports MSD_ERR_CALLBACK, state untouched */
    CHECK(msd_gravity_load_callback(&m, &s, NULL, NULL, &ld, NULL) == (int)MSD_ERR_NULL);
    msd_gravity neg = g;
    neg.mu = -1.0;
    CHECK(msd_gravity_load_callback(&m, &s, NULL, NULL, &ld, &neg) == (int)MSD_ERR_OPTION);
    msd_loads cb;
    CHECK_STATUS(msd_loads_zero(&cb), MSD_OK);
    cb.callback = msd_gravity_load_callback;
    cb.user = &neg;
    msd_state before = s;
    CHECK_STATUS(msd_step(&m, &s, &cb, 1.0, NULL, &work, NULL), MSD_ERR_CALLBACK);
    CHECK(memcmp(&before, &s, sizeof(s)) == 0);
    CHECK(memcmp(&ld, &keep, sizeof(ld)) == 0);
}

int main(void)
{
    printf("test_gravity: high-precision reference in %s\n", HP_NAME);
    RUN(single_body_torque_equals_closed_form);
    RUN(exact_reference_resolves_the_neglected_terms);
    RUN(offset_body_torque_through_loads_and_diagnostic);
    RUN(locked_chain_torque_equals_closed_form_of_composite_inertia);
    RUN(random_chain_torque_matches_exact_model);
    RUN(prototype_tidal_precision_battin_vs_naive);
    RUN(j2_acceleration_is_gradient_of_potential);
    RUN(j2_couple_matches_exact_mass_points);
    RUN(forces_are_the_field_at_each_centre_of_mass);
    RUN(wheel_rotors_feel_the_gradient);
    RUN(circular_orbit_stays_circular);
    RUN(pitch_libration_period_matches_formula);
    RUN(link_libration_about_joint_matches_pivot_inertia);
    RUN(loads_are_added_and_callback_equals_direct_call);
    RUN(bad_input_is_rejected_and_leaves_outputs_untouched);
    return TU_RESULT();
}
