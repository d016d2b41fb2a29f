/* test_chains.h - what the room suites of the core share (unit/test_rotation.c, test_frames.c,
 * test_mass_properties.c, test_mass_matrix.c, test_loads.c, test_rates.c, test_derivatives.c):
 * byte fills that show an output untouched, 3x3 helpers, and two chains of the user's frames:
 * chain_of from msd_joint_rotation alone, and ref_chain_of from the model's inputs alone
 * (Rodrigues' formula and the quaternion matrix written here), which with the mass properties
 * gives every reference of the mass matrix, the momenta and the loads without the library.
 * Test code only. 3x3 arguments are not const: C11 does not convert double (*)[3] to
 * const double (*)[3]. */
#ifndef MSD_TEST_CHAINS_H
#define MSD_TEST_CHAINS_H

#include "test_util.h"

/* ---- outputs untouched: pre-filled with 0xa5 bytes ---- */

static inline void fill(void *p, size_t n)
{
    memset(p, 0xa5, n);
}

static inline int untouched(const void *p, size_t n)
{
    const unsigned char *c = (const unsigned char *)p;
    for (size_t i = 0; i < n; ++i) {
        if (c[i] != 0xa5) {
            return 0;
        }
    }
    return 1;
}

/* ---- 3-vectors and 3x3 matrices ---- */

static inline void mat_vec(double A[3][3], const double x[3], double y[3])
{
    for (int i = 0; i < 3; ++i) {
        y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
    }
}

static inline void mat_t_vec(double A[3][3], const double x[3], double y[3])
{
    for (int i = 0; i < 3; ++i) {
        y[i] = A[0][i] * x[0] + A[1][i] * x[1] + A[2][i] * x[2];
    }
}

static inline void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    double t[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
        }
    }
    memcpy(C, t, sizeof(t));
}

static inline void cross(const double a[3], const double b[3], double c[3])
{
    const double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof(t));
}

static inline double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static inline void diag(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

/* Rodrigues: the rotation by phi about the unit axis n, R = 1 + sin(phi) n^ + (1 - cos(phi)) n^ n^ */
static inline void rodrigues(const double n[3], double phi, double R[3][3])
{
    const double s = sin(phi), c1 = 1.0 - cos(phi);
    const double K[3][3] = {{0.0, -n[2], n[1]}, {n[2], 0.0, -n[0]}, {-n[1], n[0], 0.0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double K2 = K[i][0] * K[0][j] + K[i][1] * K[1][j] + K[i][2] * K[2][j];
            R[i][j] = (i == j ? 1.0 : 0.0) + s * K[i][j] + c1 * K2;
        }
    }
}

/* the rotation of a unit quaternion (scalar first) through its axis and angle:
 * q = (cos(phi/2), sin(phi/2) n) */
static inline void quat_by_rodrigues(const double q[4], double R[3][3])
{
    const double sn = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (sn == 0.0) {
        rodrigues((const double[3]){1.0, 0.0, 0.0}, 0.0, R);
        return;
    }
    const double n[3] = {q[1] / sn, q[2] / sn, q[3] / sn};
    rodrigues(n, 2.0 * atan2(sn, q[0]), R);
}

/* ---- the chain of the user's frames ---- */

/* R[k] = base <- link k, p[k] = O_k from O_0 in the base frame. */
typedef struct chain {
    double R[MSD_MAX_LINKS + 1][3][3];
    double p[MSD_MAX_LINKS + 1][3];
} chain;

/* from msd_joint_rotation alone */
static inline void chain_of(const msd_model *m, const double *theta, chain *c)
{
    memset(c, 0, sizeof(*c));
    for (int i = 0; i < 3; ++i) {
        c->R[0][i][i] = 1.0;
    }
    for (int k = 1; k <= m->n; ++k) {
        double A[3][3], d[3];
        CHECK_STATUS(msd_joint_rotation(m, k, theta[k - 1], A), MSD_OK);
        mat_vec(c->R[k - 1], m->link[k - 1].b, d);
        for (int i = 0; i < 3; ++i) {
            c->p[k][i] = c->p[k - 1][i] + d[i];
        }
        mat_mul(c->R[k - 1], A, c->R[k]);
    }
}

static inline const msd_body *body_of(const msd_model *m, int k)
{
    return k == 0 ? &m->base : &m->link[k - 1].body;
}

/* a random system: model with the given axes, random angles, random rates */
static inline void random_system(uint64_t seed, int n, int axes, msd_model *m, msd_state *s)
{
    tu_rng r = {seed};
    CHECK(tu_random_system(&r, n, axes, 0.5, m, s));
}

/* The chain from the inputs of msd_model_build alone, everything in the base frame:
 * A_k = R(q_k) Rot(axis_k, theta_k) by Rodrigues, O_k = O_{k-1} + R_{k-1} b_k, and per body
 * its mass, centre of mass rc, inertia about the centre of mass I and (links) unit axis a. */
typedef struct ref_chain {
    int n;
    double R[MSD_MAX_LINKS + 1][3][3];
    double p[MSD_MAX_LINKS + 1][3];
    double a[MSD_MAX_LINKS + 1][3];
    double mass[MSD_MAX_LINKS + 1];
    double rc[MSD_MAX_LINKS + 1][3];
    double I[MSD_MAX_LINKS + 1][3][3];
} ref_chain;

static inline void ref_chain_of(const msd_body *base, const msd_link *links, int n,
                                const double *theta, ref_chain *c)
{
    memset(c, 0, sizeof(*c));
    c->n = n;
    for (int k = 0; k <= n; ++k) {
        const msd_body *b = k == 0 ? base : &links[k - 1].body;
        if (k == 0) {
            diag(c->R[0], 1.0, 1.0, 1.0);
        } else {
            const msd_link *l = &links[k - 1];
            const double na = norm(l->axis);
            const double a_link[3] = {l->axis[0] / na, l->axis[1] / na, l->axis[2] / na};
            double Rq[3][3], Rt[3][3], A[3][3], d[3];
            quat_by_rodrigues(l->q, Rq);
            rodrigues(a_link, theta[k - 1], Rt);
            mat_mul(Rq, Rt, A);
            mat_vec(c->R[k - 1], l->b, d);
            for (int i = 0; i < 3; ++i) {
                c->p[k][i] = c->p[k - 1][i] + d[i];
            }
            mat_mul(c->R[k - 1], A, c->R[k]);
            mat_vec(c->R[k], a_link, c->a[k]);
        }
        double r[3], RI[3][3];
        mat_vec(c->R[k], b->com, r);
        for (int i = 0; i < 3; ++i) {
            c->rc[k][i] = c->p[k][i] + r[i];
        }
        c->mass[k] = b->mass;
        double I[3][3];
        memcpy(I, b->inertia, sizeof(I));
        mat_mul(c->R[k], I, RI);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                c->I[k][i][j] = RI[i][0] * c->R[k][j][0] + RI[i][1] * c->R[k][j][1] +
                                RI[i][2] * c->R[k][j][2];
            }
        }
    }
}

/* The velocity Jacobian of body k's centre of mass and of its angular velocity, in the base
 * frame, for V = (v_base, w_base, thetadot): v_ck = v + w x rc_k + sum_{j<=k} a_j x (rc_k -
 * O_j) thetadot_j, w_k = w + sum_{j<=k} a_j thetadot_j. Jv, Jw: 3 x (6 + n), row-major. */
static inline void ref_body_jacobian(const ref_chain *c, int k, double *Jv, double *Jw)
{
    const int dof = 6 + c->n;
    memset(Jv, 0, sizeof(double) * 3 * (size_t)dof);
    memset(Jw, 0, sizeof(double) * 3 * (size_t)dof);
    for (int i = 0; i < 3; ++i) {
        Jv[i * dof + i] = 1.0;
        Jw[i * dof + 3 + i] = 1.0;
    }
    /* w x rc = -rc^ w */
    const double *r = c->rc[k];
    Jv[0 * dof + 4] = r[2];
    Jv[0 * dof + 5] = -r[1];
    Jv[1 * dof + 3] = -r[2];
    Jv[1 * dof + 5] = r[0];
    Jv[2 * dof + 3] = r[1];
    Jv[2 * dof + 4] = -r[0];
    for (int j = 1; j <= k; ++j) {
        double d[3], t[3];
        for (int i = 0; i < 3; ++i) {
            d[i] = c->rc[k][i] - c->p[j][i];
        }
        cross(c->a[j], d, t);
        for (int i = 0; i < 3; ++i) {
            Jv[i * dof + 5 + j] = t[i];
            Jw[i * dof + 5 + j] = c->a[j][i];
        }
    }
}

/* The mass matrix as the sum over bodies of J_v^T m J_v + J_w^T I J_w (kinetic energy
 * 1/2 V^T M V of rigid bodies), dof x dof row-major. */
static inline void ref_mass_matrix(const ref_chain *c, double *M)
{
    const int dof = 6 + c->n;
    double Jv[3 * MSD_MAX_DOF], Jw[3 * MSD_MAX_DOF];
    memset(M, 0, sizeof(double) * (size_t)(dof * dof));
    for (int k = 0; k <= c->n; ++k) {
        ref_body_jacobian(c, k, Jv, Jw);
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                double s = 0.0;
                for (int r = 0; r < 3; ++r) {
                    s += c->mass[k] * Jv[r * dof + i] * Jv[r * dof + j];
                    for (int q = 0; q < 3; ++q) {
                        s += Jw[r * dof + i] * c->I[k][r][q] * Jw[q * dof + j];
                    }
                }
                M[i * dof + j] += s;
            }
        }
    }
}

#endif /* MSD_TEST_CHAINS_H */
