/* test_gravity_tangent.c - the derivatives of the gravity loads (msd_gravity_load_tangent,
 * msd_gravity.h) along msd_linearize's state x = [P0; H0; Ha; r_inertial; q_base; theta; hw]
 * against an independent oracle: the loads msd_gravity_loads adds, written here from the
 * physics of include/msd_gravity.h and include/msd.h alone (no code or derivation shared with
 * src/), from the model's PUBLIC build inputs (this file keeps its own copy of the base, the
 * links, the parents and the wheels), in long double _Complex arithmetic, differentiated by
 * complex step (h = 1e-30: derivative = Im(loads(x + i h e_j)) / h, no cancellation).
 *
 * The oracle's kinematics (user frames, base frame = body 0): for link k with parent p,
 * R_f = R(q_k), a = axis_k / |axis_k|; revolute C_k = C_p R_f Rot(a, theta_k) (Rodrigues),
 * O_k = O_p + C_p b_k; prismatic C_k = C_p R_f, O_k = O_p + C_p (b_k + R_f a theta_k). The
 * centre of mass c_k = O_k + C_k com_k, r_cm = sum m_k c_k / M, rho_k = c_k - r_cm. The
 * attitude q / sqrt(q.q) (q.q without conjugation, so the complex step goes through it),
 * R0 = R(q) base -> inertial; R_I = r_inertial + R0 r_cm (PAPER) or r_inertial (ORBIT);
 * R_b = R0^T R_I, pole e_b = R0^T e_z. The loads added: accel_inertial += a(R_I); on every
 * body the tidal force m_k (a(R_b + rho_k) - a(R_b)) (the naive difference, in long double)
 * in its frame at its centre of mass, and the gradient couple (point mass + J2) of
 * its inertia less its isotropic part (the base's with its wheels' axial inertias).
 *
 * A precise variant forms the tidal difference (and R_b + rho_k) in the widest float of
 * test_gravity.h (__float128 where there is one), complex too: the naive long double
 * difference's cancellation limits it to about 2e-11 of the largest force (values) and 3e-11
 * of a column's largest entry (r and q derivatives), the precise one to round-off.
 *
 * Checked: (1) the oracle's real part against msd_gravity_loads; (2) its complex-step
 * derivatives against central differences of msd_gravity_loads (doubles) - together the
 * oracle's own sanity; (3) msd_gravity_load_tangent along every r_inertial, q_base and theta
 * column of random chains (N = 1, 2, 5, 16) and trees with prismatic joints, 7000 km from the
 * Earth's centre, point mass and J2, PAPER and ORBIT forms, one model with a wheel, against
 * the oracle entry by entry (a column it does not give, returning 1, fails); (4) the columns
 * gravity does not see (momenta, wheel momenta, inputs) return 0 with dloads left zero.
 * Measured figures are printed to stdout. */
#include "msd_linearize.h"
#include "test_gravity.h"

#include <complex.h>

typedef long double _Complex cx;

#ifndef CMPLXL /* (glibc defines it for gcc only; exact for the finite parts used here) */
#define CMPLXL(x, y) ((cx)(long double)(x) + (cx)_Complex_I * (long double)(y))
#endif

/* complex in test_gravity.h's widest float hp (__float128 where the compiler has it) */
#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef _Complex float __attribute__((mode(TC))) hpc;
#define HP_IS_WIDER 1
#else
typedef long double _Complex hpc;
#define HP_IS_WIDER 0
#endif

/* ---- the model as given (public build inputs), kept here ---- */

typedef struct omodel {
    int n;
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];      /* parent body of link k at index k-1 */
    int n_wheels;
    double wheel_axis[MSD_MAX_WHEELS][3];
    double wheel_inertia[MSD_MAX_WHEELS];
} omodel;

/* a state's positions, complex */
typedef struct ostate {
    msd_form form;
    cx r[3];
    cx q[4];
    cx theta[MSD_MAX_LINKS];
} ostate;

/* what the gravity adds to zeroed loads, complex */
typedef struct oloads {
    cx force[MSD_MAX_LINKS + 1][3];
    cx moment[MSD_MAX_LINKS + 1][3];
    cx accel[3];
} oloads;

/* ---- complex 3-vector helpers ---- */

static cx c_dot(const cx a[3], const cx b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void c_cross(const cx a[3], const cx b[3], cx out[3])
{
    const cx t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]};
    out[0] = t[0];
    out[1] = t[1];
    out[2] = t[2];
}

static void c_mul(cx M[3][3], const cx x[3], cx out[3])
{
    cx t[3];
    for (int i = 0; i < 3; ++i) {
        t[i] = M[i][0] * x[0] + M[i][1] * x[1] + M[i][2] * x[2];
    }
    out[0] = t[0];
    out[1] = t[1];
    out[2] = t[2];
}

static void c_tmul(cx M[3][3], const cx x[3], cx out[3])
{
    cx t[3];
    for (int i = 0; i < 3; ++i) {
        t[i] = M[0][i] * x[0] + M[1][i] * x[1] + M[2][i] * x[2];
    }
    out[0] = t[0];
    out[1] = t[1];
    out[2] = t[2];
}

static void c_matmul(cx A[3][3], cx B[3][3], cx out[3][3])
{
    cx t[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
        }
    }
    memcpy(out, t, sizeof(t));
}

/* R(q) of a quaternion (scalar first) taken as it is */
static void c_quat_matrix(const cx q[4], cx R[3][3])
{
    const cx w = q[0], x = q[1], y = q[2], z = q[3];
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

/* q / sqrt(q.q), q.q without conjugation */
static void c_quat_normalise(const cx q[4], cx out[4])
{
    const cx nrm = csqrtl(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) {
        out[i] = q[i] / nrm;
    }
}

/* ---- the field ---- */

/* a(r) = -mu r/|r|^3 + [J2] -3/2 mu J2 Re^2/|r|^4 [(1 - 5 s^2) u + 2 s e], u = r/|r|,
 * s = u.e, e the pole in the frame of r */
static void o_accel(const msd_gravity *g, const cx r[3], const cx e[3], cx a[3])
{
    const cx r2 = c_dot(r, r), rn = csqrtl(r2);
    const long double mu = (long double)g->mu;
    for (int i = 0; i < 3; ++i) {
        a[i] = -mu * r[i] / (r2 * rn);
    }
    if (g->use_j2) {
        const long double Re = (long double)g->radius, J2 = (long double)g->j2;
        cx u[3];
        for (int i = 0; i < 3; ++i) {
            u[i] = r[i] / rn;
        }
        const cx s = c_dot(u, e);
        const cx k = -1.5L * mu * J2 * Re * Re / (r2 * r2);
        for (int i = 0; i < 3; ++i) {
            a[i] += k * ((1 - 5 * s * s) * u[i] + 2 * s * e[i]);
        }
    }
}

/* the gradient couple of the (trace-free) inertia J at x (body frame), pole e (body frame):
 * T = 3 mu/|r|^3 u x (J u) - mu J2 Re^2/(2|r|^5) [6 e x Je - 30 s (e x Ju + u x Je)
 *     + (105 s^2 - 15) u x Ju] */
static void o_couple(const msd_gravity *g, cx J[3][3], const cx x[3], const cx e[3], cx T[3])
{
    const cx r2 = c_dot(x, x), rn = csqrtl(r2);
    const long double mu = (long double)g->mu;
    cx u[3], Ju[3], uJu[3];
    for (int i = 0; i < 3; ++i) {
        u[i] = x[i] / rn;
    }
    c_mul(J, u, Ju);
    c_cross(u, Ju, uJu);
    const cx k3 = 3 * mu / (r2 * rn);
    for (int i = 0; i < 3; ++i) {
        T[i] = k3 * uJu[i];
    }
    if (g->use_j2) {
        const long double Re = (long double)g->radius, J2 = (long double)g->j2;
        cx Je[3], eJe[3], eJu[3], uJe[3];
        c_mul(J, e, Je);
        c_cross(e, Je, eJe);
        c_cross(e, Ju, eJu);
        c_cross(u, Je, uJe);
        const cx s = c_dot(u, e);
        const cx k5 = -mu * J2 * Re * Re / (2 * r2 * r2 * rn);
        for (int i = 0; i < 3; ++i) {
            T[i] += k5 * (6 * eJe[i] - 30 * s * (eJu[i] + uJe[i]) + (105 * s * s - 15) * uJu[i]);
        }
    }
}

/* the same field in hpc, for the tidal difference of the precise oracle. Its square root
 * is that of a complex step, x + i y with |y| infinitesimal: sqrt(x) + i y / (2 sqrt(x)) (the
 * next terms are of order y^2). */
static hpc h_sqrt(hpc z)
{
    __extension__ const hp x = __real__ z, y = __imag__ z;
    const hp s = hp_sqrt(x);
    return s + y / (2 * s) * (hpc)I;
}

static void h_accel(const msd_gravity *g, const hpc r[3], const hpc e[3], hpc a[3])
{
    const hpc r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], rn = h_sqrt(r2);
    const hp mu = (hp)g->mu;
    for (int i = 0; i < 3; ++i) {
        a[i] = -mu * r[i] / (r2 * rn);
    }
    if (g->use_j2) {
        const hp Re = (hp)g->radius, J2 = (hp)g->j2;
        hpc u[3];
        for (int i = 0; i < 3; ++i) {
            u[i] = r[i] / rn;
        }
        const hpc s = u[0] * e[0] + u[1] * e[1] + u[2] * e[2];
        const hpc k = -(hp)1.5 * mu * J2 * Re * Re / (r2 * r2);
        for (int i = 0; i < 3; ++i) {
            a[i] += k * ((1 - 5 * s * s) * u[i] + 2 * s * e[i]);
        }
    }
}

static hpc to_hpc(cx z)
{
    return (hp)creall(z) + (hp)cimagl(z) * (hpc)I;
}

static cx of_hpc(hpc z)
{
    __extension__ const hp x = __real__ z, y = __imag__ z;
    return CMPLXL((long double)x, (long double)y);
}

/* ---- the oracle ---- */

static const msd_body *o_body(const omodel *om, int k)
{
    return k == 0 ? &om->base : &om->links[k - 1].body;
}

/* the loads msd_gravity_loads adds to zeroed loads, at the positions st. With precise != 0
 * the tidal difference a(R_b + rho_k) - a(R_b) is formed in hpc (R_b + rho_k too, from the
 * long double R_b and rho_k): in long double alone its cancellation costs about
 * eps_ld m_k |g|, 2e-11 of the largest tidal force of these models (measured), and about as
 * much of its derivatives along r and q. */
static void oracle_loads_by(const msd_gravity *g, const omodel *om, const ostate *st,
                            int precise, oloads *out)
{
    const int n = om->n;
    cx C[MSD_MAX_LINKS + 1][3][3], O[MSD_MAX_LINKS + 1][3], c[MSD_MAX_LINKS + 1][3];
    memset(out, 0, sizeof(*out));
    memset(C, 0, sizeof(C));
    memset(O, 0, sizeof(O));
    for (int i = 0; i < 3; ++i) {
        C[0][i][i] = 1;
    }
    for (int k = 1; k <= n; ++k) {
        const msd_link *l = &om->links[k - 1];
        const int p = om->parent[k - 1];
        /* fixed rotation (q normalised, as msd_model_build does) and unit axis */
        cx qf[4], qfn[4], Rf[3][3], a[3], b[3], Cb[3];
        for (int i = 0; i < 4; ++i) {
            qf[i] = (long double)l->q[i];
        }
        c_quat_normalise(qf, qfn);
        c_quat_matrix(qfn, Rf);
        const long double an = sqrtl((long double)l->axis[0] * l->axis[0] +
                                     (long double)l->axis[1] * l->axis[1] +
                                     (long double)l->axis[2] * l->axis[2]);
        for (int i = 0; i < 3; ++i) {
            a[i] = (long double)l->axis[i] / an;
            b[i] = (long double)l->b[i];
        }
        const cx th = st->theta[k - 1];
        if (l->type == MSD_JOINT_PRISMATIC) {
            cx Ra[3];
            c_mul(Rf, a, Ra);
            for (int i = 0; i < 3; ++i) {
                b[i] += Ra[i] * th;
            }
            c_matmul(C[p], Rf, C[k]);
        } else {
            const cx cs = ccosl(th), sn = csinl(th);
            cx Rot[3][3], A[3][3];
            const cx ax[3][3] = {{0, -a[2], a[1]}, {a[2], 0, -a[0]}, {-a[1], a[0], 0}};
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    Rot[i][j] = (1 - cs) * a[i] * a[j] + sn * ax[i][j] + (i == j ? cs : 0);
                }
            }
            c_matmul(Rf, Rot, A);
            c_matmul(C[p], A, C[k]);
        }
        c_mul(C[p], b, Cb);
        for (int i = 0; i < 3; ++i) {
            O[k][i] = O[p][i] + Cb[i];
        }
    }
    cx first[3] = {0, 0, 0};
    long double M = 0;
    for (int k = 0; k <= n; ++k) {
        const msd_body *bd = o_body(om, k);
        cx com[3], Cc[3];
        for (int i = 0; i < 3; ++i) {
            com[i] = (long double)bd->com[i];
        }
        c_mul(C[k], com, Cc);
        for (int i = 0; i < 3; ++i) {
            c[k][i] = O[k][i] + Cc[i];
            first[i] += (long double)bd->mass * c[k][i];
        }
        M += (long double)bd->mass;
    }
    cx rcm[3];
    for (int i = 0; i < 3; ++i) {
        rcm[i] = first[i] / M;
    }
    /* attitude, system centre of mass, pole */
    cx qn[4], R0[3][3], RI[3], Rb[3], eb[3], R0rcm[3];
    c_quat_normalise(st->q, qn);
    c_quat_matrix(qn, R0);
    c_mul(R0, rcm, R0rcm);
    for (int i = 0; i < 3; ++i) {
        RI[i] = st->form == MSD_FORM_ORBIT ? st->r[i] : st->r[i] + R0rcm[i];
        eb[i] = R0[2][i];
    }
    c_tmul(R0, RI, Rb);
    const cx ez[3] = {0, 0, 1};
    o_accel(g, RI, ez, out->accel);
    cx aR[3];
    o_accel(g, Rb, eb, aR);
    for (int k = 0; k <= n; ++k) {
        const msd_body *bd = o_body(om, k);
        const long double m = (long double)bd->mass;
        cx rk[3], ak[3], f[3], F[3], com[3], mF[3], x[3], e[3], T[3], J[3][3];
        for (int i = 0; i < 3; ++i) {
            rk[i] = Rb[i] + (c[k][i] - rcm[i]);
            com[i] = (long double)bd->com[i];
        }
        o_accel(g, rk, eb, ak);
        for (int i = 0; i < 3; ++i) {
            f[i] = m * (ak[i] - aR[i]);
        }
        if (precise) {
            hpc Rh[3], rh[3], eh[3], a1[3], a0[3];
            for (int i = 0; i < 3; ++i) {
                Rh[i] = to_hpc(Rb[i]);
                rh[i] = Rh[i] + to_hpc(c[k][i] - rcm[i]);
                eh[i] = to_hpc(eb[i]);
            }
            h_accel(g, rh, eh, a1);
            h_accel(g, Rh, eh, a0);
            for (int i = 0; i < 3; ++i) {
                f[i] = of_hpc((hp)m * (a1[i] - a0[i]));
            }
        }
        c_tmul(C[k], f, F);
        c_cross(com, F, mF);
        /* inertia about the centre of mass (+ the wheels' axial inertias on the base), less
         * its isotropic part */
        long double Jr[3][3];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                Jr[i][j] = (long double)bd->inertia[i][j];
            }
        }
        if (k == 0) {
            for (int w = 0; w < om->n_wheels; ++w) {
                const double *ax = om->wheel_axis[w];
                const long double an = sqrtl((long double)ax[0] * ax[0] +
                                             (long double)ax[1] * ax[1] +
                                             (long double)ax[2] * ax[2]);
                for (int i = 0; i < 3; ++i) {
                    for (int j = 0; j < 3; ++j) {
                        Jr[i][j] += (long double)om->wheel_inertia[w] * (ax[i] / an) *
                                    (ax[j] / an);
                    }
                }
            }
        }
        const long double tr3 = (Jr[0][0] + Jr[1][1] + Jr[2][2]) / 3;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                J[i][j] = Jr[i][j] - (i == j ? tr3 : 0);
            }
        }
        c_tmul(C[k], rk, x);
        c_tmul(C[k], eb, e);
        o_couple(g, J, x, e, T);
        for (int i = 0; i < 3; ++i) {
            out->force[k][i] += F[i];
            out->moment[k][i] += mF[i] + T[i];
        }
    }
}

/* ---- msd_linearize's columns ---- */

enum { COL_R = 0, COL_Q = 1, COL_THETA = 2 };

static int col_of(int n, int kind, int i)
{
    return kind == COL_R ? 6 + n + i : kind == COL_Q ? 9 + n + i : 13 + n + i;
}

/* the state's positions with x_column stepped by i h (h = 0: none) */
static void ostate_at(const msd_state *s, int n, int column, long double h, ostate *o)
{
    o->form = s->form;
    for (int i = 0; i < 3; ++i) {
        o->r[i] = (long double)s->r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        o->q[i] = (long double)s->q_base[i];
    }
    for (int k = 0; k < MSD_MAX_LINKS; ++k) {
        o->theta[k] = (long double)s->theta[k];
    }
    const cx step = CMPLXL(0.0L, h);
    if (column >= 6 + n && column < 9 + n) {
        o->r[column - 6 - n] += step;
    } else if (column >= 9 + n && column < 13 + n) {
        o->q[column - 9 - n] += step;
    } else if (column >= 13 + n && column < 13 + 2 * n) {
        o->theta[column - 13 - n] += step;
    }
}

/* the oracle's derivative along x_column: real loads out as doubles */
typedef struct dl {
    double force[MSD_MAX_LINKS + 1][3], moment[MSD_MAX_LINKS + 1][3], accel[3];
} dl;

static const long double H_CS = 1e-30L;

static void oracle_column_by(const msd_gravity *g, const omodel *om, const msd_state *s,
                             int column, int precise, dl *d)
{
    ostate o;
    oloads L;
    ostate_at(s, om->n, column, H_CS, &o);
    oracle_loads_by(g, om, &o, precise, &L);
    memset(d, 0, sizeof(*d));
    for (int k = 0; k <= om->n; ++k) {
        for (int i = 0; i < 3; ++i) {
            d->force[k][i] = (double)(cimagl(L.force[k][i]) / H_CS);
            d->moment[k][i] = (double)(cimagl(L.moment[k][i]) / H_CS);
        }
    }
    for (int i = 0; i < 3; ++i) {
        d->accel[i] = (double)(cimagl(L.accel[i]) / H_CS);
    }
}

static void oracle_column(const msd_gravity *g, const omodel *om, const msd_state *s,
                          int column, dl *d)
{
    oracle_column_by(g, om, s, column, 0, d);
}

static void dl_of_loads(const msd_loads *l, dl *d)
{
    memcpy(d->force, l->force, sizeof(d->force));
    memcpy(d->moment, l->moment, sizeof(d->moment));
    memcpy(d->accel, l->accel_inertial, sizeof(d->accel));
}

/* the worst of |a - b| / (max |ref entry| of the group + floor) over the three groups
 * (force of all bodies, moment of all bodies, accel) */
static double dl_rel_error(const dl *a, const dl *ref, int n, double floor_abs)
{
    double fmx = 0.0, mmx = 0.0, amx = 0.0, fe = 0.0, me = 0.0, ae = 0.0;
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            if (k <= n) {
                fmx = fmax(fmx, fabs(ref->force[k][i]));
                mmx = fmax(mmx, fabs(ref->moment[k][i]));
            }
            fe = fmax(fe, fabs(a->force[k][i] - ref->force[k][i]));
            me = fmax(me, fabs(a->moment[k][i] - ref->moment[k][i]));
        }
    }
    for (int i = 0; i < 3; ++i) {
        amx = fmax(amx, fabs(ref->accel[i]));
        ae = fmax(ae, fabs(a->accel[i] - ref->accel[i]));
    }
    const double rf = fe / (fmx + floor_abs), rm = me / (mmx + floor_abs),
                 ra = ae / (amx + floor_abs);
    double r = fmax(rf, fmax(rm, ra));
    if (r != r) {
        r = INFINITY;
    }
    return r;
}

/* ---- the cases ---- */

typedef struct gcase {
    omodel om;
    msd_model m;
    msd_state s;
    msd_rates v;
    const char *label;
} gcase;

static gcase gc; /* large: static */

/* A random chain (tree = 0) or tree with every third joint prismatic (tree = 1) of n links,
 * optionally with a reaction wheel, 7000 km from the Earth's centre in a random direction, a
 * random attitude, random angles (prismatic: displacements of up to 1 m) and rates. */
static int make_case(uint64_t seed, int n, int tree, int wheel, msd_form form, gcase *c)
{
    tu_rng rng = {seed};
    memset(&c->om, 0, sizeof(c->om));
    c->om.n = n;
    tu_random_model(&rng, n, TU_AXES_MIXED, &c->om.base, c->om.links);
    for (int k = 1; k <= n; ++k) {
        c->om.parent[k - 1] = tree ? (int)(tu_next(&rng) % (unsigned)k) : k - 1;
        if (tree && k % 3 == 0) {
            c->om.links[k - 1].type = MSD_JOINT_PRISMATIC;
        }
    }
    msd_status st = tree ? msd_model_build_tree(&c->m, &c->om.base, c->om.links, c->om.parent, n)
                         : msd_model_build(&c->m, &c->om.base, c->om.links, n);
    CHECK_STATUS(st, MSD_OK);
    if (st != MSD_OK) {
        return 0;
    }
    if (wheel) {
        double ax[3];
        random_unit(&rng, ax);
        ax[0] *= 1.7; /* any length: normalised by the library (and here) */
        c->om.n_wheels = 1;
        memcpy(c->om.wheel_axis[0], ax, sizeof(ax));
        c->om.wheel_inertia[0] = 3.0;
        CHECK_STATUS(msd_model_add_wheel(&c->m, ax, 3.0, 0.01), MSD_OK);
    }
    CHECK_STATUS(msd_model_set_form(&c->m, form), MSD_OK);
    double u[3], r[3], q[4], theta[MSD_MAX_LINKS];
    random_unit(&rng, u);
    for (int i = 0; i < 3; ++i) {
        r[i] = R_LEO * u[i];
    }
    tu_random_quat(&rng, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = c->om.links[k].type == MSD_JOINT_PRISMATIC ? tu_uniform(&rng, -1.0, 1.0)
                                                               : tu_uniform(&rng, -3.0, 3.0);
    }
    msd_rates v;
    tu_random_rates(&rng, n, 0.05, &v);
    st = msd_state_set(&c->m, r, q, theta, &v, 0.0, &c->s);
    CHECK_STATUS(st, MSD_OK);
    if (wheel) {
        c->s.hw[0] = 0.7;
    }
    CHECK_STATUS(msd_rates_get(&c->m, &c->s, NULL, &c->v), MSD_OK);
    return st == MSD_OK;
}

/* every case the suite runs: index i = 0..CASE_COUNT-1 */
typedef struct case_spec {
    int n, tree, wheel;
} case_spec;

static const case_spec SPECS[] = {{1, 0, 0}, {2, 0, 0}, {5, 0, 0}, {16, 0, 0},
                                  {4, 1, 0}, {9, 1, 0}, {16, 1, 0}, {5, 0, 1}};
#define SPEC_COUNT ((int)(sizeof(SPECS) / sizeof(SPECS[0])))
#define CASE_COUNT (SPEC_COUNT * 4) /* x {PAPER, ORBIT} x {point mass, J2} */

static int case_at(int i, msd_gravity *g, gcase *c)
{
    const case_spec *sp = &SPECS[i / 4];
    const msd_form form = (i % 2) ? MSD_FORM_ORBIT : MSD_FORM_PAPER;
    const int j2 = (i / 2) % 2;
    *g = earth(j2);
    return make_case(1000u + (uint64_t)i, sp->n, sp->tree, sp->wheel, form, c);
}

static void case_name(int i, char *buf, size_t len)
{
    const case_spec *sp = &SPECS[i / 4];
    snprintf(buf, len, "%s N=%d%s, %s, %s", sp->tree ? "tree" : "chain", sp->n,
             sp->wheel ? " +wheel" : "", (i % 2) ? "ORBIT" : "PAPER",
             ((i / 2) % 2) ? "J2" : "point mass");
}

/* ---- 1. the oracle's real part is msd_gravity_loads ---- */

/* long double has 64 bits at run time (valgrind emulates the x87 in double precision: the naive
 * long double oracle then holds only double's digits, and its checks only print) */
static int extended_precision(void)
{
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    return LDBL_MANT_DIG >= 64 && one + tiny != one;
}

static void oracle_values_match_gravity_loads(void)
{
    /* [precise][force, moment, accel] */
    double worst[2][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    for (int ci = 0; ci < CASE_COUNT; ++ci) {
        msd_gravity g;
        if (!case_at(ci, &g, &gc)) {
            continue;
        }
        msd_loads lib;
        CHECK_STATUS(msd_loads_zero(&lib), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &gc.m, &gc.s, &lib), MSD_OK);
        char name[96];
        case_name(ci, name, sizeof(name));
        for (int precise = 0; precise < 2; ++precise) {
            ostate o;
            oloads L;
            ostate_at(&gc.s, gc.om.n, -1, 0.0L, &o);
            oracle_loads_by(&g, &gc.om, &o, precise, &L);
            double mx[3] = {0.0, 0.0, 0.0}, err[3] = {0.0, 0.0, 0.0};
            for (int k = 0; k <= gc.om.n; ++k) {
                for (int i = 0; i < 3; ++i) {
                    mx[0] = fmax(mx[0], fabs(lib.force[k][i]));
                    mx[1] = fmax(mx[1], fabs(lib.moment[k][i]));
                    err[0] = fmax(err[0], fabs((double)(creall(L.force[k][i]) - lib.force[k][i])));
                    err[1] =
                        fmax(err[1], fabs((double)(creall(L.moment[k][i]) - lib.moment[k][i])));
                }
            }
            for (int i = 0; i < 3; ++i) {
                mx[2] = fmax(mx[2], fabs(lib.accel_inertial[i]));
                err[2] = fmax(err[2], fabs((double)(creall(L.accel[i]) - lib.accel_inertial[i])));
            }
            for (int a = 0; a < 3; ++a) {
                const double rel = err[a] / mx[a];
                worst[precise][a] = fmax(worst[precise][a], rel == rel ? rel : INFINITY);
                /* the naive long double difference: its own cancellation, about 2e-11 */
                const double tol = precise ? 1e-12 : 1e-10;
                CHECK_MSG(rel <= tol || (!precise && !extended_precision()),
                          "%s (%s tidal difference): %s %.3e of its largest entry "
                          "%.3e", name, precise ? HP_NAME : "long double",
                          a == 0 ? "force" : a == 1 ? "moment" : "accel", rel, mx[a]);
            }
        }
    }
    /* the check sees the wheel: without its axial inertia the base's couple is off */
    double wheelless = INFINITY;
    for (int ci = 0; ci < CASE_COUNT; ++ci) {
        msd_gravity g;
        if (SPECS[ci / 4].wheel == 0 || !case_at(ci, &g, &gc)) {
            continue;
        }
        msd_loads lib;
        CHECK_STATUS(msd_loads_zero(&lib), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &gc.m, &gc.s, &lib), MSD_OK);
        omodel bare = gc.om;
        bare.n_wheels = 0;
        ostate o;
        oloads L;
        ostate_at(&gc.s, gc.om.n, -1, 0.0L, &o);
        oracle_loads_by(&g, &bare, &o, 1, &L);
        double mx = 0.0, err = 0.0;
        for (int k = 0; k <= gc.om.n; ++k) {
            for (int i = 0; i < 3; ++i) {
                mx = fmax(mx, fabs(lib.moment[k][i]));
                err = fmax(err, fabs((double)(creall(L.moment[k][i]) - lib.moment[k][i])));
            }
        }
        wheelless = fmin(wheelless, err / mx);
    }
    CHECK(wheelless > 1e-6 && wheelless < INFINITY);
    for (int precise = 0; precise < 2; ++precise) {
        printf("  oracle (real part, tidal difference in %s) vs msd_gravity_loads over %d "
               "cases: force %.2e, moment %.2e, accel %.2e of the array's largest entry\n",
               precise ? HP_NAME : "long double", CASE_COUNT, worst[precise][0],
               worst[precise][1], worst[precise][2]);
    }
    printf("  (the oracle without the wheel's axial inertia: moments %.2e off)\n", wheelless);
}

/* ---- 2. the oracle's complex step against central differences of msd_gravity_loads ---- */

static void lib_loads_at(const msd_gravity *g, const msd_model *m, const msd_state *s, int n,
                         int column, double step, dl *d)
{
    msd_state t = *s;
    if (column >= 6 + n && column < 9 + n) {
        t.r_inertial[column - 6 - n] += step;
    } else if (column >= 9 + n && column < 13 + n) {
        t.q_base[column - 9 - n] += step; /* msd_gravity_loads normalises it */
    } else {
        t.theta[column - 13 - n] += step;
    }
    msd_loads l;
    CHECK_STATUS(msd_loads_zero(&l), MSD_OK);
    CHECK_STATUS(msd_gravity_loads(g, m, &t, &l), MSD_OK);
    dl_of_loads(&l, d);
}

/* the largest |entry| of each group: force, moment (bodies 0..n), accel */
static void dl_group_max(const dl *d, int n, double mx[3])
{
    mx[0] = mx[1] = mx[2] = 0.0;
    for (int k = 0; k <= n; ++k) {
        for (int i = 0; i < 3; ++i) {
            mx[0] = fmax(mx[0], fabs(d->force[k][i]));
            mx[1] = fmax(mx[1], fabs(d->moment[k][i]));
        }
    }
    for (int i = 0; i < 3; ++i) {
        mx[2] = fmax(mx[2], fabs(d->accel[i]));
    }
}

/* |a - b| per group, over every entry (bodies past n included) */
static void dl_group_err(const dl *a, const dl *b, double er[3])
{
    er[0] = er[1] = er[2] = 0.0;
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            er[0] = fmax(er[0], fabs(a->force[k][i] - b->force[k][i]));
            er[1] = fmax(er[1], fabs(a->moment[k][i] - b->moment[k][i]));
        }
    }
    for (int i = 0; i < 3; ++i) {
        er[2] = fmax(er[2], fabs(a->accel[i] - b->accel[i]));
    }
    for (int g = 0; g < 3; ++g) {
        if (er[g] != er[g]) {
            er[g] = INFINITY;
        }
    }
}

/* Fourth-order (Richardson) central differences of msd_gravity_loads, steps h and 2h:
 * truncation O(h^4); round-off about 1.5 / h times that of a value. The tolerance of a group is
 * 1e-6 of its largest derivative plus that round-off, taken as 12 eps |largest value| / h (8
 * ulp a value): the PAPER form's accel_inertial along q and theta moves only by the turn of
 * r_cm (|a| 8 m/s^2, derivative 1.2e-6 |dr_cm|), which doubles resolve to 1e-5 at best. */
static void oracle_derivatives_match_central_differences(void)
{
    double worst[3] = {0.0, 0.0, 0.0}, worst_rounding = 0.0;
    int columns = 0, rounding_groups = 0;
    for (int ci = 0; ci < CASE_COUNT; ++ci) {
        msd_gravity g;
        if (!case_at(ci, &g, &gc)) {
            continue;
        }
        const int n = gc.om.n;
        char name[96];
        case_name(ci, name, sizeof(name));
        msd_loads l0;
        CHECK_STATUS(msd_loads_zero(&l0), MSD_OK);
        CHECK_STATUS(msd_gravity_loads(&g, &gc.m, &gc.s, &l0), MSD_OK);
        dl v0;
        dl_of_loads(&l0, &v0);
        double vmax[3];
        dl_group_max(&v0, n, vmax);
        for (int kind = 0; kind < 3; ++kind) {
            const int count = kind == COL_R ? 3 : kind == COL_Q ? 4 : n;
            const double h = kind == COL_R ? 1e-4 * R_LEO : 1e-3;
            for (int i = 0; i < count; ++i) {
                const int col = col_of(n, kind, i);
                dl p1, m1, p2, m2, cd, o;
                lib_loads_at(&g, &gc.m, &gc.s, n, col, h, &p1);
                lib_loads_at(&g, &gc.m, &gc.s, n, col, -h, &m1);
                lib_loads_at(&g, &gc.m, &gc.s, n, col, 2.0 * h, &p2);
                lib_loads_at(&g, &gc.m, &gc.s, n, col, -2.0 * h, &m2);
#define RICH(f) ((8.0 * (p1.f - m1.f) - (p2.f - m2.f)) / (12.0 * h))
                for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
                    for (int a = 0; a < 3; ++a) {
                        cd.force[k][a] = RICH(force[k][a]);
                        cd.moment[k][a] = RICH(moment[k][a]);
                    }
                }
                for (int a = 0; a < 3; ++a) {
                    cd.accel[a] = RICH(accel[a]);
                }
#undef RICH
                oracle_column(&g, &gc.om, &gc.s, col, &o);
                double omax[3], er[3];
                dl_group_max(&o, n, omax);
                dl_group_err(&cd, &o, er);
                ++columns;
                for (int gi = 0; gi < 3; ++gi) {
                    const double rounding = 12.0 * DBL_EPSILON * vmax[gi] / h;
                    const double tol = 1e-6 * omax[gi] + rounding + 1e-30;
                    if (rounding <= 1e-8 * omax[gi] || omax[gi] == 0.0) {
                        worst[kind] = fmax(worst[kind], er[gi] / (omax[gi] + 1e-30));
                    } else {
                        ++rounding_groups;
                        worst_rounding = fmax(worst_rounding, er[gi] / tol);
                    }
                    CHECK_MSG(er[gi] <= tol, "%s, column %d, %s: %.3e of %.3e (tolerance %.3e)",
                              name, col, gi == 0 ? "force" : gi == 1 ? "moment" : "accel",
                              er[gi], omax[gi], tol);
                }
            }
        }
    }
    printf("  oracle (complex step) vs 4th-order central differences of msd_gravity_loads, "
           "%d columns: r %.2e, q %.2e, theta %.2e of the group's largest entry; %d groups "
           "dominated by the doubles' round-off (PAPER accel along q, theta) within %.2f of "
           "1e-6 + round-off\n",
           columns, worst[0], worst[1], worst[2], rounding_groups, worst_rounding);
}

/* ---- 3. the tangent along r, q, theta ---- */

static void tangent_matches_oracle_along_positions_attitude_angles(void)
{
    double worst[2][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}; /* [precise][r, q, theta] */
    int columns = 0, not_given = 0, errors = 0;
    for (int ci = 0; ci < CASE_COUNT; ++ci) {
        msd_gravity g;
        if (!case_at(ci, &g, &gc)) {
            continue;
        }
        const int n = gc.om.n;
        char name[96];
        case_name(ci, name, sizeof(name));
        for (int kind = 0; kind < 3; ++kind) {
            const int count = kind == COL_R ? 3 : kind == COL_Q ? 4 : n;
            for (int i = 0; i < count; ++i) {
                const int col = col_of(n, kind, i);
                msd_loads dloads;
                CHECK_STATUS(msd_loads_zero(&dloads), MSD_OK);
                const int ret = msd_gravity_load_tangent(&gc.m, &gc.s, &gc.v, col, &dloads,
                                                         (void *)&g);
                ++columns;
                if (ret != 0) {
                    ret == 1 ? ++not_given : ++errors;
                    CHECK_MSG(ret == 0, "%s, column %d: the tangent returned %d", name, col,
                              ret);
                    continue;
                }
                dl t, o;
                dl_of_loads(&dloads, &t);
                for (int precise = 0; precise < 2; ++precise) {
                    oracle_column_by(&g, &gc.om, &gc.s, col, precise, &o);
                    const double rel = dl_rel_error(&t, &o, n, 1e-30);
                    worst[precise][kind] = fmax(worst[precise][kind], rel);
                    /* the brief's 1e-10 for the naive oracle (its own limit: 3e-11), 1e-12
                     * for the precise one (the tangent was within 1.5e-14 of it) */
                    const double tol = precise && HP_IS_WIDER ? 1e-12 : 1e-10;
                    CHECK_MSG(rel <= tol || (!precise && !extended_precision()),
                              "%s, column %d (%s oracle): %.3e", name, col,
                              precise ? "precise" : "naive", rel);
                }
                int rest_zero = 1;
                for (int k = 0; k < MSD_MAX_WHEELS; ++k) {
                    rest_zero &= dloads.u_wheel[k] == 0.0;
                }
                for (int k = 0; k < MSD_MAX_LINKS; ++k) {
                    rest_zero &= dloads.u[k] == 0.0;
                }
                rest_zero &= dloads.callback == NULL && dloads.user == NULL &&
                             dloads.tangent == NULL;
                CHECK_MSG(rest_zero, "%s, column %d: motor torques or pointers written", name,
                          col);
            }
        }
    }
    printf("  tangent vs oracle over %d cases, %d columns (%d not given, %d errors), worst of "
           "the column's group largest entry:\n", CASE_COUNT, columns, not_given, errors);
    for (int precise = 0; precise < 2; ++precise) {
        printf("    tidal difference in %-11s r %.2e, q %.2e, theta %.2e\n",
               precise ? HP_NAME ":" : "long double:", worst[precise][0], worst[precise][1],
               worst[precise][2]);
    }
}

/* ---- 4. the columns gravity does not see ---- */

static int loads_all_zero(const msd_loads *l)
{
    int z = 1;
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        for (int i = 0; i < 3; ++i) {
            z &= l->force[k][i] == 0.0 && l->moment[k][i] == 0.0;
        }
    }
    for (int i = 0; i < 3; ++i) {
        z &= l->accel_inertial[i] == 0.0;
    }
    for (int k = 0; k < MSD_MAX_WHEELS; ++k) {
        z &= l->u_wheel[k] == 0.0;
    }
    for (int k = 0; k < MSD_MAX_LINKS; ++k) {
        z &= l->u[k] == 0.0;
    }
    return z && l->callback == NULL && l->user == NULL && l->tangent == NULL;
}

static void tangent_is_zero_along_momenta_wheels_inputs(void)
{
    int columns = 0;
    for (int ci = 0; ci < CASE_COUNT; ++ci) {
        msd_gravity g;
        if (!case_at(ci, &g, &gc)) {
            continue;
        }
        const int n = gc.om.n;
        int nx = 0, nu = 0;
        CHECK_STATUS(msd_linear_sizes(&gc.m, &nx, &nu), MSD_OK);
        CHECK(nx == 13 + 2 * n + gc.om.n_wheels);
        char name[96];
        case_name(ci, name, sizeof(name));
        for (int col = 0; col < nx + nu; ++col) {
            const int gravity_sees = col >= 6 + n && col < 13 + 2 * n;
            if (gravity_sees) {
                continue;
            }
            msd_loads dloads;
            CHECK_STATUS(msd_loads_zero(&dloads), MSD_OK);
            const int ret = msd_gravity_load_tangent(&gc.m, &gc.s, &gc.v, col, &dloads,
                                                     (void *)&g);
            ++columns;
            CHECK_MSG(ret == 0, "%s, column %d: returned %d", name, col, ret);
            CHECK_MSG(loads_all_zero(&dloads), "%s, column %d: dloads written", name, col);
        }
    }
    printf("  momentum, wheel and input columns: %d, each 0 with dloads left zero\n", columns);
}

/* Bad input: a NULL argument is MSD_ERR_CALLBACK (never 1, "not given"); a state with its centre
 * of mass at the central body's centre, a non-finite angle, a zero quaternion and a non-positive
 * mu give their statuses; every time dloads stays as given (here a pattern, not zeros). */
static void tangent_rejects_bad_input(void)
{
    msd_gravity g;
    int ci = 0; /* an ORBIT-form case: its r_inertial is the centre of mass */
    while (ci < CASE_COUNT && !(case_at(ci, &g, &gc) && gc.s.form == MSD_FORM_ORBIT)) {
        ++ci;
    }
    CHECK(ci < CASE_COUNT);
    const int n = gc.om.n, col = 6 + n; /* r_inertial_x: a column gravity sees */
    msd_loads given;
    memset(&given, 0x5a, sizeof(given));
    given.callback = NULL;
    given.user = NULL;
    given.tangent = NULL;
    msd_loads d = given;
    CHECK(msd_gravity_load_tangent(NULL, &gc.s, &gc.v, col, &d, &g) == (int)MSD_ERR_CALLBACK);
    CHECK(msd_gravity_load_tangent(&gc.m, NULL, &gc.v, col, &d, &g) == (int)MSD_ERR_CALLBACK);
    CHECK(msd_gravity_load_tangent(&gc.m, &gc.s, &gc.v, col, NULL, &g) == (int)MSD_ERR_CALLBACK);
    CHECK(msd_gravity_load_tangent(&gc.m, &gc.s, &gc.v, col, &d, NULL) == (int)MSD_ERR_CALLBACK);
    CHECK(memcmp(&d, &given, sizeof(d)) == 0);
    msd_state s = gc.s;
    msd_state at_centre = s;
    at_centre.r_inertial[0] = at_centre.r_inertial[1] = at_centre.r_inertial[2] = 0.0;
    int rc = msd_gravity_load_tangent(&gc.m, &at_centre, &gc.v, col, &d, &g);
    CHECK_MSG(rc == (int)MSD_ERR_NONFINITE, "at the centre: %d", rc);
    msd_state bad = s;
    if (n > 0) {
        bad.theta[0] = NAN;
        rc = msd_gravity_load_tangent(&gc.m, &bad, &gc.v, col, &d, &g);
        CHECK_MSG(rc == (int)MSD_ERR_NONFINITE, "NaN angle: %d", rc);
    }
    bad = s;
    bad.q_base[0] = bad.q_base[1] = bad.q_base[2] = bad.q_base[3] = 0.0;
    rc = msd_gravity_load_tangent(&gc.m, &bad, &gc.v, col, &d, &g);
    CHECK_MSG(rc == (int)MSD_ERR_QUATERNION, "zero quaternion: %d", rc);
    msd_gravity nog = g;
    nog.mu = -1.0;
    rc = msd_gravity_load_tangent(&gc.m, &s, &gc.v, col, &d, &nog);
    CHECK_MSG(rc == (int)MSD_ERR_OPTION, "negative mu: %d", rc);
    CHECK(memcmp(&d, &given, sizeof(d)) == 0);
    /* and a column it does not see, at a bad state: 0, dloads as given */
    CHECK(msd_gravity_load_tangent(&gc.m, &bad, &gc.v, 0, &d, &g) == 0);
    CHECK(memcmp(&d, &given, sizeof(d)) == 0);
    printf("  bad input: NULLs MSD_ERR_CALLBACK; centre, NaN, zero quaternion, mu < 0 their "
           "statuses; dloads as given\n");
}

int main(void)
{
    printf("test_gravity_tangent: complex-step oracle in long double (%d-bit mantissa)\n",
           LDBL_MANT_DIG);
    if (!extended_precision()) {
        printf("  long double has fewer than 64 bits at run time (valgrind?): the naive "
               "oracle's checks print only; the %s one's hold\n", HP_NAME);
    }
    RUN(oracle_values_match_gravity_loads);
    RUN(oracle_derivatives_match_central_differences);
    RUN(tangent_is_zero_along_momenta_wheels_inputs);
    RUN(tangent_matches_oracle_along_positions_attitude_angles);
    RUN(tangent_rejects_bad_input);
    return TU_RESULT();
}
