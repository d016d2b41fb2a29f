/* test_xp_oracle.c - the library against an extended-precision reference (tests/oracle_xp/:
 * long double, the model as given, no decomposition of any rotation; it shares no code with
 * src/) on adversarial geometries (issue 15). Usage: system_xp_oracle [cases per category]
 * (default XP_DEFAULT_PER_CAT, small for valgrind; ctest passes XP_CTEST_PER_CAT).
 *
 * Categories (a deterministic generator, seed XP_SEED):
 *   ordinary       random chains (the baseline)
 *   parallel       consecutive axes nearly parallel: a general first axis a, the next joint on
 *                  the same axis a after a fixed rotation of eps about a perpendicular axis,
 *                  eps = 3e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-6 (the issue's) and 1e-16..1e-6
 *   antiparallel   the same with the second axis -a
 *   perpendicular  the fixed rotation pi/2 + eps
 *   angle90        fixed rotations within 1e-16..1e-6 of multiples of 90 degrees and the CAD
 *                  values 3.1415926535, 1.5707963, 3.14159265359 (about coordinate and general
 *                  axes, and their products)
 *   axis_ulp       joint axes within a few ulp of coordinate axes
 *   inertia        symmetric tops (moments equal to 1e-14 relative), slender rods, products of
 *                  inertia 1e-12 of the diagonal and as large as positive definiteness allows
 *   urdf           the public URDF loader (from a string): joint and inertial rpy at pitch +-90
 *                  degrees and near pi; the reference builds R = Rz(yaw) Ry(pitch) Rx(roll)
 *                  from the rpy numbers itself
 *   scale          a 420 t station with a 10 kg payload on a 17 m arm; a 1 kg link 100 m from
 *                  the base; offsets of 1e-9 m
 *   tree           trees with prismatic joints
 *   large_angle    joint angles |theta| from 1e3 to 1e9 rad
 * Quantities, each as a relative error of the vector's (matrix's) 2-norm (Frobenius) unless said:
 *   M        msd_mass_matrix                                   XP_TOL_M (scale: XP_TOL_SCALE)
 *   p        the momenta of msd_state_set for the given rates  XP_TOL_P
 *   rates    msd_rates_get on a state holding the reference momenta (rounded): against the
 *            exact rates of those doubles (M^-1 p in long double)   XP_TOL_ACC
 *   pdot     msd_derivatives' dp/dt against the balance laws at the exact rates   XP_TOL_ACC
 *   acc      the accelerations msd's dp/dt implies, M^-1 (dp/dt - Mdot V), against the
 *            reference's (the difference is M^-1 (dp/dt_msd - dp/dt_ref))       XP_TOL_ACC
 *   invdyn   msd_inverse_dynamics at the reference's accelerations (those the loads give): the
 *            extra generalised force it returns (zero but for errors), relative to |M Vdot|
 *                                                                    XP_TOL_ACC
 *   joint    msd_joint_rotation vs R(q) Rot(axis, theta), max abs entry       XP_TOL_KIN
 *   attitude msd_kinematics_compute's body attitudes, max abs entry, XP_TOL_KIN per rotation
 *            composed (depth + 1)
 *   position its body origins, relative to the path length, XP_TOL_KIN per rotation composed
 * rates, pdot and acc are solved through M: where kappa eps is above the target they are held
 * to XP_KAPPA_ALLOW kappa eps, kappa the condition number of M scaled to a unit diagonal
 * (printed with every worst case).
 * Self-checks of the reference first (selfcheck_*): against tests/oracle (double) on ordinary
 * models, M symmetric and positive definite, p = M V, closed forms, libm's sinl of large
 * arguments against 40-digit values. Extended precision is required: where long double has
 * fewer than 64 bits at run time (valgrind emulates x87 in double) the errors are printed and
 * the accuracy targets not enforced (the statuses still are). */
#include "oracle.h"
#include "test_util.h"
#include "xp_mp_cases.h"
#include "xp_ref.h"

#include "msd_kinematics.h"
#include "msd_urdf.h"

#include <float.h>
#include <stdlib.h>

/* ---- targets (issue 15) ---- */
static const double XP_TOL_M = 1e-14;      /* M, relative to its norm */
static const double XP_TOL_P = 1e-14;      /* momenta */
static const double XP_TOL_ACC = 1e-12;    /* rates, dp/dt, accelerations */
static const double XP_TOL_SCALE = 1e-13;  /* M, p and accelerations at extreme scales */
static const double XP_TOL_KIN = 1.2e-15;  /* a joint rotation (5.4 ulp of 1); per rotation
                                              composed */
static const double XP_KAPPA_ALLOW = 8.0;  /* solves through M: XP_KAPPA_ALLOW kappa eps */
static const double XP_TOL_SELF = 1e-13;   /* the reference vs tests/oracle in double */

#define XP_SEED 0x15c0ffee15ull
#define XP_DEFAULT_PER_CAT 3
#define XP_CTEST_PER_CAT 40 /* what tests/CMakeLists.txt gives: 11 categories, 440 cases */
#define XP_MESSAGES 3       /* failures printed per category and quantity */

static const double PI = 3.14159265358979323846;

enum {
    C_ORDINARY,
    C_PARALLEL,
    C_ANTIPARALLEL,
    C_PERPENDICULAR,
    C_ANGLE90,
    C_AXIS_ULP,
    C_INERTIA,
    C_URDF,
    C_SCALE,
    C_TREE,
    C_LARGE_ANGLE,
    NCAT
};
static const char *const cat_name[NCAT] = {"ordinary", "parallel",    "antiparallel",
                                           "perpendicular", "angle90", "axis_ulp",
                                           "inertia",  "urdf",        "scale",
                                           "tree",     "large_angle"};

enum { Q_M, Q_P, Q_RATES, Q_PDOT, Q_ACC, Q_INV, Q_JOINT, Q_ATT, Q_POS, NQ };
static const char *const q_name[NQ] = {"M", "p", "rates", "pdot", "acc", "invdyn", "joint",
                                       "attitude", "position"};

typedef struct worst {
    double err;      /* worst error */
    double ratio;    /* worst error / its tolerance */
    int cases;       /* cases measured */
    int failed;      /* cases above tolerance */
    char where[96];  /* the case of the worst error */
} worst;

static worst table[NCAT][NQ];
static const double ISSUE_EPS[] = {3e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-6};
#define N_ISSUE_EPS ((int)(sizeof(ISSUE_EPS) / sizeof(ISSUE_EPS[0])))
static double issue_eps_err[N_ISSUE_EPS]; /* M of the parallel cases at the issue's eps */
static int extended = 1; /* long double has 64 bits at run time */
/* an accuracy check of the reference itself: enforced only in extended precision */
#define XCHECK(cond)                                                                           \
    do {                                                                                       \
        if (extended) {                                                                        \
            CHECK(cond);                                                                       \
        }                                                                                      \
    } while (0)

/* ---- one case: the user's inputs ---- */

typedef struct xcase {
    int cat;
    int index; /* case number in its category (-1: a fixed case) */
    char label[96];
    int n;
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    int tree;
    double theta[MSD_MAX_LINKS];
    msd_rates rates;
    msd_loads loads;
    double r0[3], q0[4];
    int use_urdf;
    char xml[16384];
    xp_model ref; /* filled from the inputs (or, urdf, from the rpy numbers) */
} xcase;

static xcase cs;
static msd_model model;
static msd_work work;
static msd_urdf_parser parser;

/* ---- small helpers in double (the user's inputs) ---- */

static void quat_axis_angle(const double a[3], double angle, double q[4])
{
    const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double s = sin(angle / 2) / n;
    q[0] = cos(angle / 2);
    q[1] = a[0] * s;
    q[2] = a[1] * s;
    q[3] = a[2] * s;
}

static void quat_mul(const double a[4], const double b[4], double r[4])
{
    const double t[4] = {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                         a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                         a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                         a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
    memcpy(r, t, sizeof(t));
}

static void random_unit(tu_rng *r, double a[3])
{
    double n = 0;
    do {
        n = 0;
        for (int i = 0; i < 3; ++i) {
            a[i] = tu_uniform(r, -1, 1);
            n += a[i] * a[i];
        }
    } while (n < 0.05 || n > 1);
    n = sqrt(n);
    for (int i = 0; i < 3; ++i) {
        a[i] /= n;
    }
}

/* a unit vector perpendicular to a */
static void perpendicular(tu_rng *r, const double a[3], double p[3])
{
    double t[3];
    random_unit(r, t);
    const double d = t[0] * a[0] + t[1] * a[1] + t[2] * a[2];
    double n = 0;
    for (int i = 0; i < 3; ++i) {
        p[i] = t[i] - d * a[i];
        n += p[i] * p[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 3; ++i) {
        p[i] /= n;
    }
}

/* log-uniform in [lo, hi] */
static double log_uniform(tu_rng *r, double lo, double hi)
{
    return exp(tu_uniform(r, log(lo), log(hi)));
}

static void identity_q(double q[4])
{
    q[0] = 1;
    q[1] = q[2] = q[3] = 0;
}

/* R diag(p) R^T of a random rotation (rot = 0: none), symmetrised */
static void inertia_of(tu_rng *r, const double p[3], int rot, double I[3][3])
{
    double q[4], R[3][3];
    if (rot) {
        tu_random_quat(r, q);
    } else {
        identity_q(q);
    }
    tu_quat_matrix(q, R);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) {
                s += R[i][k] * p[k] * R[j][k];
            }
            I[i][j] = s;
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            I[j][i] = I[i][j];
        }
    }
}

/* random rates, loads, base pose and (unless set) joint angles in (-pi, pi) */
static void random_motion(tu_rng *r, xcase *c, double rate, int angles)
{
    tu_random_rates(r, c->n, rate, &c->rates);
    msd_loads_zero(&c->loads);
    for (int k = 0; k <= c->n; ++k) {
        const double m = k == 0 ? c->base.mass : c->links[k - 1].body.mass;
        for (int i = 0; i < 3; ++i) {
            c->loads.force[k][i] = tu_uniform(r, -1, 1) * (m > 0 ? m : 1);
            c->loads.moment[k][i] = tu_uniform(r, -1, 1) * (m > 0 ? m : 1);
        }
    }
    for (int k = 0; k < c->n; ++k) {
        c->loads.u[k] = tu_uniform(r, -5, 5);
        if (angles) {
            c->theta[k] = c->links[k].type == MSD_JOINT_PRISMATIC ? tu_uniform(r, -0.5, 0.5)
                                                                   : tu_uniform(r, -PI, PI);
        }
    }
    for (int i = 0; i < 3; ++i) {
        c->r0[i] = tu_uniform(r, -10, 10);
    }
    tu_random_quat(r, c->q0);
}

static void base_chain(tu_rng *r, xcase *c, int n, int axes)
{
    memset(c->links, 0, sizeof(c->links));
    tu_random_model(r, n, axes, &c->base, c->links);
    c->n = n;
    c->tree = 0;
    for (int k = 0; k < n; ++k) {
        c->parent[k] = k;
    }
}

/* ---- the generator ---- */

/* eps of case i: the issue's list first, then log-uniform in 1e-16..1e-6 */
static double case_eps(tu_rng *r, int i)
{
    return i < N_ISSUE_EPS ? ISSUE_EPS[i] : log_uniform(r, 1e-16, 1e-6);
}

/* parallel family: link j+1 after link j on the same axis a (sign), the fixed rotation
 * base_angle + eps about a perpendicular axis (and a random turn about a) */
static void near_pair(tu_rng *r, xcase *c, int j, double sign, double base_angle, double eps,
                      int spin)
{
    msd_link *l1 = &c->links[j], *l2 = &c->links[j + 1];
    double a[3], p[3], q[4];
    random_unit(r, a);
    memcpy(l1->axis, a, sizeof(a));
    perpendicular(r, a, p);
    quat_axis_angle(p, base_angle + eps, q);
    if (spin) {
        double qa[4];
        quat_axis_angle(a, tu_uniform(r, -PI, PI), qa);
        quat_mul(qa, q, q);
    }
    memcpy(l2->q, q, sizeof(q));
    for (int i = 0; i < 3; ++i) {
        l2->axis[i] = sign * a[i];
    }
}

static const double CAD_ANGLES[] = {3.1415926535, 1.5707963, 3.14159265359, -1.5707963,
                                    4.712388980, 6.2831853};
#define N_CAD ((int)(sizeof(CAD_ANGLES) / sizeof(CAD_ANGLES[0])))

/* an angle near a multiple of 90 degrees */
static double angle90(tu_rng *r)
{
    if ((tu_next(r) % 3) == 0) {
        return CAD_ANGLES[tu_next(r) % (unsigned)N_CAD];
    }
    const double eps = log_uniform(r, 1e-16, 1e-6) * ((tu_next(r) & 1) ? 1 : -1);
    return (double)(int)(tu_next(r) % 5) * (PI / 2) + eps;
}

static void gen_angle90(tu_rng *r, xcase *c)
{
    for (int k = 0; k < c->n; ++k) {
        msd_link *l = &c->links[k];
        const int kind = (int)(tu_next(r) % 3);
        double e[3] = {0, 0, 0}, q[4];
        if (kind == 0) { /* about a coordinate axis */
            e[tu_next(r) % 3] = 1;
            quat_axis_angle(e, angle90(r), q);
        } else if (kind == 1) { /* about a general axis */
            random_unit(r, e);
            quat_axis_angle(e, angle90(r), q);
        } else { /* a product of three such turns (an rpy of CAD angles) */
            identity_q(q);
            for (int t = 0; t < 3; ++t) {
                double et[3] = {0, 0, 0}, qt[4];
                et[t] = 1;
                quat_axis_angle(et, angle90(r), qt);
                quat_mul(qt, q, q);
            }
        }
        memcpy(l->q, q, sizeof(q));
        memset(l->axis, 0, sizeof(l->axis));
        l->axis[tu_next(r) % 3] = (tu_next(r) & 1) ? 1 : -1;
    }
}

static void gen_axis_ulp(tu_rng *r, xcase *c)
{
    for (int k = 0; k < c->n; ++k) {
        msd_link *l = &c->links[k];
        const int i = (int)(tu_next(r) % 3);
        const double s = (tu_next(r) & 1) ? 1 : -1;
        memset(l->axis, 0, sizeof(l->axis));
        const int kind = (int)(tu_next(r) % 3);
        l->axis[i] = s;
        if (kind == 0) { /* the unit component a few ulp short */
            l->axis[i] = s * (1 - (double)(1 + tu_next(r) % 4) * DBL_EPSILON / 2);
        }
        /* the others a few ulp (of 1) off zero */
        for (int j = 1; j < 3; ++j) {
            if (kind != 0 || j == 1) {
                l->axis[(i + j) % 3] =
                    (double)((int)(tu_next(r) % 9) - 4) * DBL_EPSILON / 2 * (kind == 2 ? 1e-3 : 1);
            }
        }
        if ((tu_next(r) % 2) == 0) { /* fixed rotations of quarter turns */
            identity_q(l->q);
            const int turns = (int)(tu_next(r) % 3);
            for (int t = 0; t < turns; ++t) {
                tu_quat_turn90(l->q, (int)(tu_next(r) % 3));
            }
        }
    }
}

static void gen_inertia(tu_rng *r, xcase *c, int i)
{
    for (int k = 0; k <= c->n; ++k) {
        msd_body *b = k == 0 ? &c->base : &c->links[k - 1].body;
        const double A = b->mass * tu_uniform(r, 0.1, 1);
        double p[3];
        const int kind = (i + k) % 4;
        if (kind == 0) { /* symmetric top, moments equal to 1e-14 relative */
            p[0] = A;
            p[1] = A * (1 + 1e-14 * tu_uniform(r, 0.5, 2));
            p[2] = A * tu_uniform(r, 0.3, 1.9);
            inertia_of(r, p, 1, b->inertia);
        } else if (kind == 1) { /* slender rod */
            p[0] = A * log_uniform(r, 1e-12, 1e-6);
            p[1] = A;
            p[2] = A * (1 + 1e-12 * tu_uniform(r, 0, 1));
            inertia_of(r, p, (tu_next(r) & 1) != 0, b->inertia);
        } else if (kind == 2) { /* products of inertia 1e-12 of the diagonal */
            p[0] = A;
            p[1] = A * tu_uniform(r, 0.5, 1.5);
            p[2] = A * tu_uniform(r, 0.5, 1.5);
            inertia_of(r, p, 0, b->inertia);
            b->inertia[0][1] = b->inertia[1][0] = A * 1e-12 * tu_uniform(r, -1, 1);
            b->inertia[0][2] = b->inertia[2][0] = A * 1e-13 * tu_uniform(r, -1, 1);
            b->inertia[1][2] = b->inertia[2][1] = A * 1e-12 * tu_uniform(r, -1, 1);
        } else { /* a thin disc or rod off the axes: products as large as the diagonal */
            p[0] = A * log_uniform(r, 1e-9, 1e-3);
            p[1] = A;
            p[2] = A * (1 + p[0] / A);
            double q[4], R[3][3];
            const double e[3] = {1, 1, 1};
            quat_axis_angle(e, 0.9553166181245093, q); /* x to (1,1,1)/sqrt 3 roughly */
            tu_quat_matrix(q, R);
            for (int a = 0; a < 3; ++a) {
                for (int bb = 0; bb < 3; ++bb) {
                    double s = 0;
                    for (int m = 0; m < 3; ++m) {
                        s += R[a][m] * p[m] * R[bb][m];
                    }
                    b->inertia[a][bb] = s;
                }
            }
            for (int a = 0; a < 3; ++a) {
                for (int bb = a + 1; bb < 3; ++bb) {
                    b->inertia[bb][a] = b->inertia[a][bb];
                }
            }
        }
    }
}

/* a 420 t station, a 17 m arm of two 8.5 m booms and wrist joints, a 10 kg payload */
static void gen_station(tu_rng *r, xcase *c)
{
    memset(&c->base, 0, sizeof(c->base));
    memset(c->links, 0, sizeof(c->links));
    c->base.mass = 420000;
    const double p0[3] = {1.3e8, 1.0e8, 2.1e8};
    inertia_of(r, p0, 1, c->base.inertia);
    for (int i = 0; i < 3; ++i) {
        c->base.com[i] = tu_uniform(r, -3, 3);
    }
    /* SSRMS-like: roll, yaw, pitch at the shoulder, boom, elbow pitch, boom, wrist pitch, yaw,
     * roll, the payload on the last */
    static const int ax[7] = {2, 1, 0, 0, 0, 1, 2};
    static const double len[7] = {0.4, 0.4, 8.5, 8.5, 0.4, 0.4, 1.0};
    static const double mass[7] = {80, 80, 300, 300, 60, 60, 10};
    c->n = 7;
    for (int k = 0; k < 7; ++k) {
        msd_link *l = &c->links[k];
        l->axis[ax[k]] = 1;
        identity_q(l->q);
        if (k == 0) {
            for (int i = 0; i < 3; ++i) {
                l->b[i] = tu_uniform(r, -20, 20);
            }
            tu_random_quat(r, l->q);
        } else {
            l->b[1] = len[k - 1];
        }
        l->body.mass = mass[k];
        l->body.com[1] = len[k] / 2;
        const double rr = 0.15, L = len[k];
        const double pr[3] = {mass[k] * (3 * rr * rr + L * L) / 12, mass[k] * rr * rr / 2,
                              mass[k] * (3 * rr * rr + L * L) / 12};
        inertia_of(r, pr, 0, l->body.inertia);
        c->parent[k] = k;
    }
}

static void gen_scale(tu_rng *r, xcase *c, int i)
{
    const int kind = i % 3;
    if (kind == 0) {
        gen_station(r, c);
        snprintf(c->label, sizeof(c->label), "station 420 t, 10 kg payload, 17 m arm");
    } else if (kind == 1) { /* a 1 kg link 100 m from the base */
        base_chain(r, c, 2, TU_AXES_MIXED);
        c->base.mass = 1000;
        const double pb[3] = {800, 900, 1000};
        inertia_of(r, pb, 1, c->base.inertia);
        double d[3];
        random_unit(r, d);
        for (int j = 0; j < 3; ++j) {
            c->links[0].b[j] = 100 * d[j];
        }
        msd_body *b = &c->links[1].body;
        b->mass = 1;
        const double pl[3] = {0.01, 0.012, 0.015};
        inertia_of(r, pl, 1, b->inertia);
        snprintf(c->label, sizeof(c->label), "1 kg link 100 m from the base");
    } else { /* offsets of 1e-9 m */
        base_chain(r, c, 3 + (int)(tu_next(r) % 3), TU_AXES_RANDOM);
        for (int k = 0; k < c->n; ++k) {
            for (int j = 0; j < 3; ++j) {
                c->links[k].b[j] = 1e-9 * tu_uniform(r, -1, 1);
                c->links[k].body.com[j] = (k % 2 ? 1e-9 : 1) * c->links[k].body.com[j];
            }
        }
        snprintf(c->label, sizeof(c->label), "offsets 1e-9 m, n %d", c->n);
    }
}

static void gen_tree(tu_rng *r, xcase *c)
{
    const int n = 3 + (int)(tu_next(r) % (MSD_MAX_LINKS - 2));
    base_chain(r, c, n, TU_AXES_MIXED);
    c->tree = 1;
    int prism = 0;
    for (int k = 1; k <= n; ++k) {
        c->parent[k - 1] = (int)(tu_next(r) % (unsigned)k);
        if ((tu_next(r) % 3) == 0) {
            c->links[k - 1].type = MSD_JOINT_PRISMATIC;
            ++prism;
        }
    }
    snprintf(c->label, sizeof(c->label), "tree n %d, %d prismatic", n, prism);
}

/* ---- URDF ---- */

static const double RPY_SET[][3] = {
    {0, 1.5707963267948966, 0.3}, {0.2, -1.5707963267948966, 1},
    {3.14159265359, 0, 0},       {3.1415926535, 1.5707963, -3.1415926535},
    {3.141592653589793 - 1e-9, 1e-10, 3.141592653589793},
    {3.141592653589793, 1.5707963267948966, 3.141592653589793},
    {-3.141592653589793, -1.5707963267948966 + 1e-12, 0.5},
    {1.5707963, 3.14159265359, -1.5707963},
};
#define N_RPY ((int)(sizeof(RPY_SET) / sizeof(RPY_SET[0])))

static size_t put(char *buf, size_t at, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#include <stdarg.h>
static size_t put(char *buf, size_t at, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int w = vsnprintf(buf + at, size - at, fmt, ap);
    va_end(ap);
    return at + (size_t)(w > 0 ? w : 0);
}

/* the body of link k's inertial (com, rpy, principal-ish inertia with products) in the text and
 * in the reference: com = xyz, inertia R(rpy) I R(rpy)^T */
static size_t urdf_link(tu_rng *r, xcase *c, int k, size_t at)
{
    const double m = k == 0 ? tu_uniform(r, 100, 500) : tu_uniform(r, 1, 30);
    double xyz[3], I[3][3];
    for (int i = 0; i < 3; ++i) {
        xyz[i] = tu_uniform(r, -0.5, 0.5);
    }
    tu_random_inertia(r, m, I);
    const double *rpy = RPY_SET[tu_next(r) % (unsigned)N_RPY];
    char *x = c->xml;
    const size_t sz = sizeof(c->xml);
    at = put(x, at, sz, "<link name=\"l%d\"><inertial><origin xyz=\"%.17g %.17g %.17g\" "
                        "rpy=\"%.17g %.17g %.17g\"/><mass value=\"%.17g\"/>",
             k, xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], m);
    at = put(x, at, sz,
             "<inertia ixx=\"%.17g\" ixy=\"%.17g\" ixz=\"%.17g\" iyy=\"%.17g\" iyz=\"%.17g\" "
             "izz=\"%.17g\"/></inertial></link>\n",
             I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]);
    xp_model *ref = &c->ref;
    xl R[3][3];
    xp_rpy_matrix(rpy[0], rpy[1], rpy[2], R);
    ref->mass[k] = m;
    for (int i = 0; i < 3; ++i) {
        ref->com[k][i] = xyz[i];
        for (int j = 0; j < 3; ++j) {
            xl s = 0;
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) {
                    s += R[i][a] * (xl)I[a][b] * R[j][b];
                }
            }
            ref->inertia[k][i][j] = s;
        }
    }
    /* for msd_body-based bookkeeping (masses in random_motion) */
    if (k == 0) {
        c->base.mass = m;
    } else {
        c->links[k - 1].body.mass = m;
    }
    return at;
}

static void gen_urdf(tu_rng *r, xcase *c)
{
    const int n = 2 + (int)(tu_next(r) % 4);
    memset(&c->base, 0, sizeof(c->base));
    memset(c->links, 0, sizeof(c->links));
    memset(&c->ref, 0, sizeof(c->ref));
    c->n = n;
    c->ref.n = n;
    c->ref.parent[0] = -1;
    c->use_urdf = 1;
    char sets[MSD_MAX_LINKS + 1] = {0}; /* the joints' rpy (RPY_SET index) */
    size_t at = put(c->xml, 0, sizeof(c->xml), "<?xml version=\"1.0\"?>\n<robot name=\"xp\">\n");
    for (int k = 0; k <= n; ++k) {
        at = urdf_link(r, c, k, at);
    }
    for (int k = 1; k <= n; ++k) {
        const unsigned set = (unsigned)(tu_next(r) % (unsigned)N_RPY);
        const double *rpy = RPY_SET[set];
        sets[k - 1] = (char)('0' + set);
        double xyz[3], axis[3] = {0, 0, 0};
        for (int i = 0; i < 3; ++i) {
            xyz[i] = tu_uniform(r, -1, 1);
        }
        if (tu_next(r) & 1) {
            axis[tu_next(r) % 3] = (tu_next(r) & 1) ? 1 : -1;
        } else {
            random_unit(r, axis);
        }
        const int prismatic = (tu_next(r) % 4) == 0;
        at = put(c->xml, at, sizeof(c->xml),
                 "<joint name=\"j%d\" type=\"%s\"><parent link=\"l%d\"/><child "
                 "link=\"l%d\"/><origin xyz=\"%.17g %.17g %.17g\" rpy=\"%.17g %.17g %.17g\"/>"
                 "<axis xyz=\"%.17g %.17g %.17g\"/></joint>\n",
                 k, prismatic ? "prismatic" : "continuous", k - 1, k, xyz[0], xyz[1], xyz[2],
                 rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2]);
        if (prismatic) {
            c->links[k - 1].type = MSD_JOINT_PRISMATIC; /* random_motion's displacements */
        }
        xp_model *ref = &c->ref;
        xp_rpy_matrix(rpy[0], rpy[1], rpy[2], ref->Rq[k]);
        const xl na = sqrtl((xl)axis[0] * axis[0] + (xl)axis[1] * axis[1] + (xl)axis[2] * axis[2]);
        for (int i = 0; i < 3; ++i) {
            ref->b[k][i] = xyz[i];
            ref->axis[k][i] = axis[i] / na;
        }
        ref->parent[k] = k - 1;
        ref->type[k] = prismatic;
        c->parent[k - 1] = k - 1;
    }
    at = put(c->xml, at, sizeof(c->xml), "</robot>\n");
    (void)at;
    snprintf(c->label, sizeof(c->label), "urdf n %d, joint rpy of RPY_SET %s", n, sets);
}

/* case i of category cat */
static void generate(tu_rng *r, int cat, int i, xcase *c)
{
    memset(c->label, 0, sizeof(c->label));
    c->cat = cat;
    c->index = i;
    c->use_urdf = 0;
    c->tree = 0;
    int angles = 1;
    double rate = 1;
    switch (cat) {
    case C_ORDINARY:
        base_chain(r, c, 1 + i % MSD_MAX_LINKS, (int)(tu_next(r) % 4));
        snprintf(c->label, sizeof(c->label), "random chain n %d", c->n);
        break;
    case C_PARALLEL:
    case C_ANTIPARALLEL:
    case C_PERPENDICULAR: {
        const int n = 2 + (int)(tu_next(r) % 5);
        base_chain(r, c, n, TU_AXES_RANDOM);
        const double eps = case_eps(r, i) * ((cat != C_PARALLEL && (tu_next(r) & 1)) ? -1 : 1);
        const int j = (int)(tu_next(r) % (unsigned)(n - 1));
        const int spin = i >= N_ISSUE_EPS && (tu_next(r) & 1);
        near_pair(r, c, j, cat == C_ANTIPARALLEL ? -1 : 1, cat == C_PERPENDICULAR ? PI / 2 : 0,
                  eps, spin);
        if (i >= N_ISSUE_EPS && n > 3 && (tu_next(r) & 1) && j + 2 < n - 1) {
            near_pair(r, c, j + 2, cat == C_ANTIPARALLEL ? -1 : 1,
                      cat == C_PERPENDICULAR ? PI / 2 : 0, eps, spin);
        }
        snprintf(c->label, sizeof(c->label), "n %d, joints %d-%d, eps %.3g%s", n, j + 1, j + 2,
                 eps, spin ? ", turned about a" : "");
        break;
    }
    case C_ANGLE90:
        base_chain(r, c, 2 + (int)(tu_next(r) % 6), TU_AXES_RANDOM);
        gen_angle90(r, c);
        snprintf(c->label, sizeof(c->label), "n %d, fixed rotations near 90 deg turns", c->n);
        angles = 0; /* the joint angles too, on every other joint */
        for (int k = 0; k < c->n; ++k) {
            c->theta[k] = (k % 2) ? angle90(r) : tu_uniform(r, -PI, PI);
        }
        break;
    case C_AXIS_ULP:
        base_chain(r, c, 2 + (int)(tu_next(r) % 6), TU_AXES_RANDOM);
        gen_axis_ulp(r, c);
        snprintf(c->label, sizeof(c->label), "n %d, axes a few ulp off coordinate axes", c->n);
        break;
    case C_INERTIA:
        base_chain(r, c, 2 + (int)(tu_next(r) % 5), (int)(tu_next(r) % 4));
        gen_inertia(r, c, i);
        snprintf(c->label, sizeof(c->label), "n %d, kinds from %d", c->n, i % 4);
        break;
    case C_URDF:
        gen_urdf(r, c);
        break;
    case C_SCALE:
        gen_scale(r, c, i);
        rate = 0.1;
        break;
    case C_TREE:
        gen_tree(r, c);
        break;
    case C_LARGE_ANGLE:
        base_chain(r, c, 1 + (int)(tu_next(r) % 6), (int)(tu_next(r) % 4));
        angles = 0;
        for (int k = 0; k < c->n; ++k) {
            const double mag = i == 0 ? 1e9 : i == 1 ? 1e6 : log_uniform(r, 1e3, 1e9);
            c->theta[k] = ((tu_next(r) & 1) ? mag : -mag) + tu_uniform(r, -PI, PI);
        }
        snprintf(c->label, sizeof(c->label), "n %d, |theta| up to %.3g", c->n,
                 fabs(c->theta[0]));
        break;
    default:
        break;
    }
    if (cat == C_ORDINARY || cat == C_PARALLEL || cat == C_TREE) {
        for (int k = 0; k < c->n; ++k) { /* springs and dampers on some joints */
            if ((tu_next(r) % 3) == 0) {
                c->links[k].spring_k = tu_uniform(r, 0, 20);
                c->links[k].spring_theta0 = tu_uniform(r, -1, 1);
                c->links[k].damper_c = tu_uniform(r, 0, 2);
            }
        }
    }
    random_motion(r, c, rate, angles);
    if (!c->use_urdf) {
        xp_model_from_msd(&c->base, c->links, c->tree ? c->parent : NULL, c->n, &c->ref);
    }
}

/* ---- errors ---- */

static double rel_vec(const double *a, const xl *ref, int len)
{
    xl d = 0, s = 0;
    for (int i = 0; i < len; ++i) {
        const xl e = (xl)a[i] - ref[i];
        d += e * e;
        s += ref[i] * ref[i];
    }
    return s > 0 ? (double)sqrtl(d / s) : (double)sqrtl(d);
}

static void record(const xcase *c, int q, double err, double tol, double kappa)
{
    worst *w = &table[c->cat][q];
    const double ratio = err / tol;
    ++w->cases;
    if (!(ratio <= 1)) {
        ++w->failed;
    }
    if (!(ratio <= w->ratio) || w->cases == 1) {
        if (w->cases == 1 || !(ratio <= w->ratio)) {
            w->ratio = ratio;
            w->err = err;
            snprintf(w->where, sizeof(w->where), "%.60s, kappa_s %.2g", c->label, kappa);
        }
    }
    if (extended) { /* a failed check; the first XP_MESSAGES of each kind are printed */
        ++tu_checks;
        if (!(ratio <= 1)) {
            ++tu_failures;
            if (w->failed <= XP_MESSAGES) {
                fprintf(stderr, "%s:%d: %s %s: %.3g > %.3g (%s, kappa_s %.3g)%s\n", __FILE__,
                        __LINE__, cat_name[c->cat], q_name[q], err, tol, c->label, kappa,
                        w->failed == XP_MESSAGES ? "; further ones of this kind not shown" : "");
            }
        }
    }
    if (c->cat == C_PARALLEL && q == Q_M && c->index >= 0 && c->index < N_ISSUE_EPS) {
        issue_eps_err[c->index] = err;
    }
}

static void vec_of_rates(const msd_rates *v, int n, xl *x)
{
    for (int i = 0; i < 3; ++i) {
        x[i] = v->v_base[i];
        x[3 + i] = v->w_base[i];
    }
    for (int k = 0; k < n; ++k) {
        x[6 + k] = v->thetadot[k];
    }
}

static void p_of_state(const msd_state *s, int n, double *p)
{
    for (int i = 0; i < 3; ++i) {
        p[i] = s->P0[i];
        p[3 + i] = s->H0[i];
    }
    for (int k = 0; k < n; ++k) {
        p[6 + k] = s->Ha[k];
    }
}

static int build(xcase *c)
{
    if (c->use_urdf) {
        msd_urdf_error err;
        const msd_status st = msd_urdf_load_string(&parser, c->xml, strlen(c->xml), &model, &err);
        CHECK_MSG(st == MSD_OK, "urdf: %s", err.message);
        return st == MSD_OK;
    }
    const msd_status st =
        msd_model_build_tree(&model, &c->base, c->links, c->tree ? c->parent : NULL, c->n);
    CHECK_MSG(st == MSD_OK, "build %s: %s", c->label, msd_status_str(st));
    return st == MSD_OK;
}

/* ---- the comparison of one case ---- */

static void evaluate(xcase *c)
{
    if (!build(c)) {
        return;
    }
    const xp_model *ref = &c->ref;
    const int n = c->n, dof = 6 + n;
    const int scale = c->cat == C_SCALE;
    static xp_frames f;
    static xl M[XP_MAX_DOF * XP_MAX_DOF], L[XP_MAX_DOF * XP_MAX_DOF];
    static double Mm[XP_MAX_DOF * XP_MAX_DOF];
    xp_frames_compute(ref, c->theta, 0, NULL, &f);
    xp_mass_matrix(ref, &f, M);
    memcpy(L, M, sizeof(M));
    CHECK_MSG(xp_cholesky(L, dof) == 0, "reference M not positive definite: %s", c->label);
    /* the condition number of M scaled to a unit diagonal (what a Cholesky solve's error
     * follows; unit choices such as a 420 t station's do not count) for the solves' allowance */
    static xl S[XP_MAX_DOF * XP_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < dof; ++j) {
            S[i * dof + j] = M[i * dof + j] / sqrtl(M[i * dof + i] * M[j * dof + j]);
        }
    }
    const double kap = (double)xp_condition(S, dof);
    const double keps = kap * DBL_EPSILON * XP_KAPPA_ALLOW;

    /* M and momenta at the given rates */
    msd_state s;
    CHECK_STATUS(msd_state_set(&model, c->r0, c->q0, c->theta, &c->rates, 0, &s), MSD_OK);
    CHECK_STATUS(msd_mass_matrix(&model, &s, &work, Mm), MSD_OK);
    record(c, Q_M, rel_vec(Mm, M, dof * dof), scale ? XP_TOL_SCALE : XP_TOL_M, kap);
    xl V[XP_MAX_DOF], p[XP_MAX_DOF];
    vec_of_rates(&c->rates, n, V);
    xp_momenta(ref, &f, V, p);
    double pm[XP_MAX_DOF];
    p_of_state(&s, n, pm);
    record(c, Q_P, rel_vec(pm, p, dof), scale ? XP_TOL_SCALE : XP_TOL_P, kap);

    /* a state holding the reference momenta: its exact rates, msd's rates and dp/dt */
    msd_state s2 = s;
    double pr[XP_MAX_DOF];
    xl Vx[XP_MAX_DOF];
    for (int i = 0; i < dof; ++i) {
        pr[i] = (double)p[i];
        Vx[i] = pr[i];
    }
    for (int i = 0; i < 3; ++i) {
        s2.P0[i] = pr[i];
        s2.H0[i] = pr[3 + i];
    }
    for (int k = 0; k < n; ++k) {
        s2.Ha[k] = pr[6 + k];
    }
    xp_chol_solve(L, dof, Vx);
    msd_rates vm;
    CHECK_STATUS(msd_rates_get(&model, &s2, &work, &vm), MSD_OK);
    double vmv[XP_MAX_DOF];
    for (int i = 0; i < 3; ++i) {
        vmv[i] = vm.v_base[i];
        vmv[3 + i] = vm.w_base[i];
    }
    for (int k = 0; k < n; ++k) {
        vmv[6 + k] = vm.thetadot[k];
    }
    const double tol_acc = scale ? XP_TOL_SCALE : XP_TOL_ACC;
    record(c, Q_RATES, rel_vec(vmv, Vx, dof), fmax(tol_acc, keps), kap);

    msd_state d;
    CHECK_STATUS(msd_derivatives(&model, &s2, &c->loads, &work, &d), MSD_OK);
    xl pdot[XP_MAX_DOF];
    xp_momentum_rate(ref, &f, c->theta, Vx, &c->loads, pdot);
    double pdm[XP_MAX_DOF];
    p_of_state(&d, n, pdm);
    record(c, Q_PDOT, rel_vec(pdm, pdot, dof), fmax(tol_acc, keps), kap);
    /* accelerations: Vdot = M^-1 (dp/dt - Mdot V); msd's minus the reference's is
     * M^-1 (dp/dt_msd - dp/dt_ref) */
    xl mdv[XP_MAX_DOF], acc[XP_MAX_DOF], dacc[XP_MAX_DOF];
    xp_mdot_v(ref, c->theta, Vx, mdv);
    for (int i = 0; i < dof; ++i) {
        acc[i] = pdot[i] - mdv[i];
        dacc[i] = (xl)pdm[i] - pdot[i];
    }
    xp_chol_solve(L, dof, acc);
    xp_chol_solve(L, dof, dacc);
    {
        xl e = 0, sn = 0;
        for (int i = 0; i < dof; ++i) {
            e += dacc[i] * dacc[i];
            sn += acc[i] * acc[i];
        }
        record(c, Q_ACC, (double)sqrtl(e / sn), fmax(tol_acc, keps), kap);
    }

    /* msd_inverse_dynamics at the reference's accelerations (those of the loads): the extra
     * generalised force it returns is zero but for its error, relative to |M Vdot| */
    {
        msd_rates a;
        memset(&a, 0, sizeof(a));
        for (int i = 0; i < 3; ++i) {
            a.v_base[i] = (double)acc[i];
            a.w_base[i] = (double)acc[3 + i];
        }
        for (int k = 0; k < n; ++k) {
            a.thetadot[k] = (double)acc[6 + k];
        }
        double qe[XP_MAX_DOF];
        CHECK_STATUS(msd_inverse_dynamics(&model, &s2, &a, &c->loads, qe), MSD_OK);
        xl e = 0, sn = 0;
        for (int i = 0; i < dof; ++i) {
            xl mi = 0;
            for (int j = 0; j < dof; ++j) {
                mi += M[i * dof + j] * acc[j];
            }
            e += (xl)qe[i] * qe[i];
            sn += mi * mi;
        }
        record(c, Q_INV, (double)sqrtl(e / sn), fmax(tol_acc, keps), kap);
    }

    /* kinematics: the joint rotations, body attitudes and origins */
    double jerr = 0;
    for (int k = 1; k <= n; ++k) {
        double A[3][3];
        xl Ar[3][3];
        CHECK_STATUS(msd_joint_rotation(&model, k, c->theta[k - 1], A), MSD_OK);
        xp_joint_rotation(ref, k, c->theta[k - 1], 0, Ar);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                jerr = fmax(jerr, (double)fabsl((xl)A[i][j] - Ar[i][j]));
            }
        }
    }
    if (n > 0) {
        record(c, Q_JOINT, jerr, XP_TOL_KIN, kap);
    }
    static msd_kinematics kin;
    static xl Rr[XP_MAX + 1][3][3], rr[XP_MAX + 1][3];
    CHECK_STATUS(msd_kinematics_compute(&model, &s, &kin), MSD_OK);
    xp_kinematics(ref, &f, c->r0, c->q0, Rr, rr);
    double aworst = 0, pworst = 0;
    for (int k = 0; k <= n; ++k) {
        const int rots = xp_depth(ref, k) + 1;
        double e = 0;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                e = fmax(e, (double)fabsl((xl)kin.R[k].m[i][j] - Rr[k][i][j]));
            }
        }
        aworst = fmax(aworst, e / rots);
        /* the path length: |r0| and every offset and slide on the way */
        xl len = sqrtl((xl)c->r0[0] * c->r0[0] + (xl)c->r0[1] * c->r0[1] +
                       (xl)c->r0[2] * c->r0[2]);
        for (int j = k; j > 0; j = ref->parent[j]) {
            const int pp = ref->parent[j];
            xl dd = 0;
            for (int i = 0; i < 3; ++i) {
                dd += (f.p[j][i] - f.p[pp][i]) * (f.p[j][i] - f.p[pp][i]);
            }
            len += sqrtl(dd);
        }
        double ep = 0;
        for (int i = 0; i < 3; ++i) {
            ep = fmax(ep, (double)fabsl((xl)kin.r[k][i] - rr[k][i]));
        }
        pworst = fmax(pworst, ep / (double)len / rots);
    }
    record(c, Q_ATT, aworst, XP_TOL_KIN, kap);
    record(c, Q_POS, pworst, XP_TOL_KIN, kap);
}

/* ---- self-checks of the reference ---- */

static void orc_of(const xcase *c, orc_model *o)
{
    memset(o, 0, sizeof(*o));
    o->n = c->n;
    o->tree = c->tree;
    for (int k = 0; k <= c->n; ++k) {
        const msd_body *b = k == 0 ? &c->base : &c->links[k - 1].body;
        o->mass[k] = b->mass;
        memcpy(o->com[k], b->com, sizeof(b->com));
        memcpy(o->inertia[k], b->inertia, sizeof(b->inertia));
        if (k > 0) {
            const msd_link *l = &c->links[k - 1];
            memcpy(o->b[k], l->b, sizeof(l->b));
            memcpy(o->q[k], l->q, sizeof(l->q));
            memcpy(o->axis[k], l->axis, sizeof(l->axis));
            o->parent[k] = c->tree ? c->parent[k - 1] : k - 1;
            o->type[k] = l->type == MSD_JOINT_PRISMATIC ? ORC_PRISMATIC : ORC_REVOLUTE;
        }
    }
}

static double self_worst[7];
static const char *const self_name[7] = {"M vs tests/oracle",     "p vs tests/oracle",
                                         "dp/dt vs tests/oracle", "Vdot vs tests/oracle",
                                         "Mdot V vs tests/oracle", "p vs M V",
                                         "M symmetry"};

static void selfcheck_against_double_oracle(void)
{
    tu_rng r = {XP_SEED ^ 0x5e1fu};
    for (int i = 0; i < 60; ++i) {
        xcase *c = &cs;
        generate(&r, (i % 3) == 2 ? C_TREE : C_ORDINARY, i, c);
        for (int k = 0; k < c->n; ++k) { /* the double oracle has no springs */
            c->links[k].spring_k = c->links[k].damper_c = 0;
        }
        xp_model_from_msd(&c->base, c->links, c->tree ? c->parent : NULL, c->n, &c->ref);
        const int n = c->n, dof = 6 + n;
        orc_model o;
        orc_of(c, &o);
        orc_loads ol;
        memset(&ol, 0, sizeof(ol));
        for (int k = 0; k <= n; ++k) {
            memcpy(ol.f[k], c->loads.force[k], sizeof(ol.f[k]));
            memcpy(ol.tau[k], c->loads.moment[k], sizeof(ol.tau[k]));
            if (k > 0) {
                ol.u[k] = c->loads.u[k - 1];
            }
        }
        static double Mo[XP_MAX_DOF * XP_MAX_DOF];
        static xl M[XP_MAX_DOF * XP_MAX_DOF], L[XP_MAX_DOF * XP_MAX_DOF];
        double V[XP_MAX_DOF], po[XP_MAX_DOF], Vdo[XP_MAX_DOF], pdo[XP_MAX_DOF];
        xl Vx[XP_MAX_DOF], p[XP_MAX_DOF], pdot[XP_MAX_DOF], mdv[XP_MAX_DOF], acc[XP_MAX_DOF];
        vec_of_rates(&c->rates, n, Vx);
        for (int j = 0; j < dof; ++j) {
            V[j] = (double)Vx[j];
        }
        static xp_frames f;
        xp_frames_compute(&c->ref, c->theta, 0, NULL, &f);
        xp_mass_matrix(&c->ref, &f, M);
        orc_mass_matrix(&o, c->theta, Mo);
        self_worst[0] = fmax(self_worst[0], rel_vec(Mo, M, dof * dof));
        xp_momenta(&c->ref, &f, Vx, p);
        orc_momentum(&o, c->theta, V, po);
        self_worst[1] = fmax(self_worst[1], rel_vec(po, p, dof));
        CHECK(orc_forward_dynamics(&o, c->theta, V, &ol, Vdo) == 0);
        orc_momentum_rate(&o, c->theta, V, Vdo, pdo);
        xp_momentum_rate(&c->ref, &f, c->theta, Vx, &c->loads, pdot);
        self_worst[2] = fmax(self_worst[2], rel_vec(pdo, pdot, dof));
        memcpy(L, M, sizeof(M));
        CHECK(xp_cholesky(L, dof) == 0);
        xp_mdot_v(&c->ref, c->theta, Vx, mdv);
        for (int j = 0; j < dof; ++j) {
            acc[j] = pdot[j] - mdv[j];
        }
        xp_chol_solve(L, dof, acc);
        self_worst[3] = fmax(self_worst[3], rel_vec(Vdo, acc, dof));
        {   /* the differences against the double oracle's complex-step dM/dt */
            static double Mdot[XP_MAX_DOF * XP_MAX_DOF];
            double td[XP_MAX], mdvo[XP_MAX_DOF];
            for (int k = 0; k < n; ++k) {
                td[k] = V[6 + k];
            }
            orc_mass_matrix_rate(&o, c->theta, td, Mdot);
            for (int a = 0; a < dof; ++a) {
                double acc2 = 0;
                for (int b = 0; b < dof; ++b) {
                    acc2 += Mdot[a * dof + b] * V[b];
                }
                mdvo[a] = acc2;
            }
            self_worst[4] = fmax(self_worst[4], rel_vec(mdvo, mdv, dof));
        }
        /* p = M V (two derivations in long double) and the symmetry of M */
        xl sym = 0, big = 0, e = 0, s = 0;
        for (int a = 0; a < dof; ++a) {
            xl mv = 0;
            for (int b = 0; b < dof; ++b) {
                mv += M[a * dof + b] * Vx[b];
                sym = fmaxl(sym, fabsl(M[a * dof + b] - M[b * dof + a]));
                big = fmaxl(big, fabsl(M[a * dof + b]));
            }
            e += (mv - p[a]) * (mv - p[a]);
            s += p[a] * p[a];
        }
        self_worst[5] = fmax(self_worst[5], (double)sqrtl(e / s));
        self_worst[6] = fmax(self_worst[6], (double)(sym / big));
    }
    for (int i = 0; i < 5; ++i) {
        printf("  self-check %-26s %.3g (tolerance %.3g)\n", self_name[i], self_worst[i],
               i < 2 ? XP_TOL_SELF : 10 * XP_TOL_SELF);
        XCHECK(self_worst[i] <= (i < 2 ? XP_TOL_SELF : 10 * XP_TOL_SELF));
    }
    for (int i = 5; i < 7; ++i) {
        printf("  self-check %-26s %.3g (tolerance %.3g)\n", self_name[i], self_worst[i], 1e-17);
        XCHECK(self_worst[i] <= 1e-17);
    }
}

/* closed forms: a single body; a base and one link on z through a joint on the x axis */
static void selfcheck_closed_forms(void)
{
    /* one link: base m0 at O_0 (com 0), link of mass m1 and inertia J about its centre of mass
     * at L along x of the joint at (d, 0, 0), axis z, theta = 0 */
    const double m0 = 7, m1 = 3, L = 0.75, d = 1.25, J = 0.4;
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = m0;
    base.inertia[0][0] = 2;
    base.inertia[1][1] = 3;
    base.inertia[2][2] = 4;
    link.body.mass = m1;
    link.body.com[0] = L;
    link.body.inertia[0][0] = 0.1;
    link.body.inertia[1][1] = J;
    link.body.inertia[2][2] = J;
    link.b[0] = d;
    link.q[0] = 1;
    link.axis[2] = 1;
    xp_model m;
    xp_model_from_msd(&base, &link, NULL, 1, &m);
    static xp_frames f;
    const double th = 0;
    xp_frames_compute(&m, &th, 0, NULL, &f);
    xl M[49];
    xp_mass_matrix(&m, &f, M);
    const xl c1 = (xl)d + L;
    const xl expect[][3] = {
        {6, 6, (xl)m1 * L * L + J},        /* joint */
        {5, 6, (xl)m1 * L * c1 + J},       /* w0_z, joint */
        {1, 6, (xl)m1 * L},                /* v0_y, joint */
        {0, 0, (xl)m0 + m1},               /* total mass */
        {5, 5, (xl)4 + J + (xl)m1 * c1 * c1},  /* w0_z about O_0 */
        {1, 5, (xl)m1 * c1},               /* v0_y, w0_z: first moment */
        {0, 6, 0},
    };
    xl e = 0;
    for (size_t i = 0; i < sizeof(expect) / sizeof(expect[0]); ++i) {
        const int a = (int)expect[i][0], b = (int)expect[i][1];
        e = fmaxl(e, fabsl(M[a * 7 + b] - expect[i][2]) / (1 + fabsl(expect[i][2])));
        e = fmaxl(e, fabsl(M[b * 7 + a] - expect[i][2]) / (1 + fabsl(expect[i][2])));
    }
    printf("  self-check %-26s %.3g\n", "closed-form one link", (double)e);
    XCHECK(e <= 1e-18);
    /* a right-handed Rot and R(q), and the rpy convention: Rz(pi/2) maps x to y; Ry(pi/2)
     * maps z to x; rpy (0, pi/2, 0) maps x to -z */
    xl R[3][3];
    const xl z[3] = {0, 0, 1};
    xp_axis_angle(z, PI / 2, 0, R);
    CHECK(fabsl(R[1][0] - 1) < 1e-15L && fabsl(R[0][1] + 1) < 1e-15L);
    xp_rpy_matrix(0, (xl)PI / 2, 0, R);
    CHECK(fabsl(R[2][0] + 1) < 1e-15L && fabsl(R[0][2] - 1) < 1e-15L);
    const xl q[4] = {0.7071067811865475244L, 0, 0, 0.7071067811865475244L};
    xp_quat_matrix(q, R);
    XCHECK(fabsl(R[1][0] - 1) < 1e-18L && fabsl(R[0][1] + 1) < 1e-18L);
    /* the angle-sum form: Rot(theta, d) = Rot(theta) Rot(d) */
    xl A[3][3], B[3][3], Cc[3][3];
    const xl ax[3] = {0.6L, -0.48L, 0.64L};
    xp_axis_angle(ax, 1e6 + 0.25, 0.125L, A);
    xp_axis_angle(ax, 1e6 + 0.25, 0, B);
    xp_axis_angle(ax, 0.125, 0, Cc);
    xl ea = 0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            xl s = 0;
            for (int k = 0; k < 3; ++k) {
                s += B[i][k] * Cc[k][j];
            }
            ea = fmaxl(ea, fabsl(s - A[i][j]));
        }
    }
    printf("  self-check %-26s %.3g\n", "angle-sum rotation", (double)ea);
    XCHECK(ea <= 1e-18L);
}

/* libm's sinl and cosl of large doubles against 40-digit values (mpmath, 50 digits) */
static void selfcheck_sinl(void)
{
    static const struct {
        double x;
        const char *s, *c;
    } v[] = {
        {1e9, "0.545843449448699564244387270897514528995",
         "0.8378871813639023343897756435515723560596"},
        {5e8, "-0.2847040732375440265455651097705470487465",
         "-0.9586154550610746163022990866652119231"},
        {1e6, "-0.3499935021712929521176524867807714690614",
         "0.9367521275331447869385325350749187757081"},
        {3.1415926535, "8.979318433952317547419570979123682100488e-11",
         "-0.9999999999999999999959685920230842049747"},
    };
    xl e = 0;
    for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); ++i) {
        e = fmaxl(e, fabsl(sinl(v[i].x) - strtold(v[i].s, NULL)));
        e = fmaxl(e, fabsl(cosl(v[i].x) - strtold(v[i].c, NULL)));
    }
    printf("  self-check %-26s %.3g\n", "sinl/cosl of 1e9, 1e6, CAD pi", (double)e);
    XCHECK(e <= 2e-19L);
}

/* the reference and the library against 40-digit mass matrices (mp_reference.py: mpmath, from
 * the kinetic energy) of the issue's geometries; the library's errors go to their categories */
static void selfcheck_mp_cases(void)
{
    static const int cat_of[] = {C_PARALLEL, C_ANTIPARALLEL, C_PERPENDICULAR, C_ANGLE90,
                                 C_LARGE_ANGLE};
    const int ncase = (int)(sizeof(xp_mp_cases) / sizeof(xp_mp_cases[0]));
    double worst_ref = 0;
    for (int i = 0; i < ncase; ++i) {
        const xp_mp_case *mc = &xp_mp_cases[i];
        xcase *c = &cs;
        memset(c, 0, sizeof(*c));
        c->index = -1;
        c->n = 2;
        c->cat = i < (int)(sizeof(cat_of) / sizeof(cat_of[0])) ? cat_of[i] : C_ORDINARY;
        snprintf(c->label, sizeof(c->label), "40 digits: %s", mc->name);
        for (int k = 0; k <= 2; ++k) {
            const xp_mp_body *src = k == 0 ? &mc->base : &mc->body[k - 1];
            msd_body *b = k == 0 ? &c->base : &c->links[k - 1].body;
            b->mass = src->mass;
            memcpy(b->com, src->com, sizeof(b->com));
            memcpy(b->inertia, src->I, sizeof(b->inertia));
            if (k > 0) {
                msd_link *l = &c->links[k - 1];
                memcpy(l->b, mc->b[k - 1], sizeof(l->b));
                memcpy(l->q, mc->q[k - 1], sizeof(l->q));
                memcpy(l->axis, mc->axis[k - 1], sizeof(l->axis));
                c->theta[k - 1] = mc->theta[k - 1];
            }
        }
        xl Mt[64], M[64];
        for (int j = 0; j < 64; ++j) {
            Mt[j] = strtold(mc->M[j], NULL);
        }
        xp_model_from_msd(&c->base, c->links, NULL, 2, &c->ref);
        static xp_frames f;
        xp_frames_compute(&c->ref, c->theta, 0, NULL, &f);
        xp_mass_matrix(&c->ref, &f, M);
        double Md[64];
        for (int j = 0; j < 64; ++j) {
            Md[j] = (double)M[j];
        }
        xl d = 0, sn = 0;
        for (int j = 0; j < 64; ++j) {
            d += (M[j] - Mt[j]) * (M[j] - Mt[j]);
            sn += Mt[j] * Mt[j];
        }
        worst_ref = fmax(worst_ref, (double)sqrtl(d / sn));
        /* the library on the same inputs */
        msd_state s;
        double Mm[64];
        if (build(c)) {
            static const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
            CHECK_STATUS(msd_state_set(&model, r0, q0, c->theta, NULL, 0, &s), MSD_OK);
            CHECK_STATUS(msd_mass_matrix(&model, &s, &work, Mm), MSD_OK);
            const double e = rel_vec(Mm, Mt, 64);
            printf("  40-digit case %-36s library M %.3g (the reference rounded: %.3g)\n",
                   mc->name, e, rel_vec(Md, Mt, 64));
            record(c, Q_M, e, XP_TOL_M, 0);
        }
    }
    printf("  self-check %-26s %.3g (tolerance 1e-18)\n", "M vs 40 digits", worst_ref);
    XCHECK(worst_ref <= 1e-18);
}

/* ---- the report ---- */

static void report(void)
{
    printf("\nworst error per category and quantity (tolerance; cases above it / cases)\n");
    worst all[NQ];
    int allcat[NQ];
    memset(all, 0, sizeof(all));
    for (int q = 0; q < NQ; ++q) {
        allcat[q] = -1;
    }
    for (int cat = 0; cat < NCAT; ++cat) {
        printf("%s:\n", cat_name[cat]);
        for (int q = 0; q < NQ; ++q) {
            const worst *w = &table[cat][q];
            if (w->cases == 0) {
                continue;
            }
            printf("  %-9s %9.3g  (x%.2g of tol; %d/%d over)  %s\n", q_name[q], w->err,
                   w->ratio, w->failed, w->cases, w->where);
            if (allcat[q] < 0 || w->err > all[q].err) {
                all[q] = *w;
                allcat[q] = cat;
            }
        }
    }
    printf("parallel, the issue's eps (second joint on the first one's axis after a fixed "
           "rotation of eps):\n ");
    for (int i = 0; i < N_ISSUE_EPS; ++i) {
        printf(" eps %.0e: M %.2g;", ISSUE_EPS[i], issue_eps_err[i]);
    }
    printf("\n");
    printf("overall:\n");
    for (int q = 0; q < NQ; ++q) {
        if (allcat[q] >= 0) {
            printf("  %-9s %9.3g  in %s: %s\n", q_name[q], all[q].err, cat_name[allcat[q]],
                   all[q].where);
        }
    }
}

int main(int argc, char **argv)
{
    int per_cat = XP_DEFAULT_PER_CAT;
    if (argc > 1) {
        per_cat = atoi(argv[1]);
        if (per_cat < 1 || per_cat > 100000) {
            fprintf(stderr, "usage: %s [cases per category, 1..100000]\n", argv[0]);
            return 2;
        }
    }
    {
        volatile long double one = 1, tiny = LDBL_EPSILON;
        extended = LDBL_MANT_DIG >= 64 && (one + tiny) != one;
    }
    if (!extended) {
        printf("long double has fewer than 64 bits at run time (valgrind?): errors are printed, "
               "the accuracy targets are not enforced\n");
    }
    tu_current = "selfcheck";
    selfcheck_sinl();
    selfcheck_closed_forms();
    selfcheck_against_double_oracle();
    selfcheck_mp_cases();
    tu_current = "cases";
    tu_rng r = {XP_SEED};
    int total = 0;
    for (int cat = 0; cat < NCAT; ++cat) {
        for (int i = 0; i < per_cat; ++i) {
            generate(&r, cat, i, &cs);
            evaluate(&cs);
            ++total;
        }
    }
    printf("%d cases (%d per category)\n", total, per_cat);
    report();
    return TU_RESULT();
}
