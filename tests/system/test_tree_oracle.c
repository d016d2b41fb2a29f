/* test_tree_oracle.c - the library against the independent oracle (tests/oracle/: Kane's
 * equations and Newton-Euler over the tree, no code shared with src/) on trees of revolute
 * and prismatic joints, and against closed forms and conservation laws.
 *
 * Random trees for N = 0..MSD_MAX_LINKS: random parent arrays (chains, stars, uniform random
 * parents, deep branches, binary trees), a random mix of revolute and prismatic joints,
 * zero-mass zero-inertia gimbal frames (two or three revolute joints in a row through one
 * point), random rates, joint springs and dampers, joint torques and forces, forces at
 * random points of random bodies (msd_loads_add_force) and couples. For both rate methods
 * (CHOLESKY, ARTICULATED) and both forms (PAPER; ORBIT set before msd_state_set or by
 * msd_state_convert):
 *   msd_mass_matrix vs the oracle's M                        1e-13 relative to max |M|
 *   momenta of msd_state_set vs the oracle's                 1e-13 relative to max |p|
 *   msd_kinetic_energy, msd_momentum_inertial                1e-13 relative
 *   msd_rates_get (from msd's and from the oracle's momenta) 1e-11 relative to max |V|
 *   msd_derivatives: dp/dt vs M Vdot + dM/dt V (Kane)        1e-11 relative to max |dp/dt|
 *     dtheta/dt vs the rates, and (PAPER) the accelerations
 *     M^-1 (dp/dt - dM/dt V) vs Kane's Vdot                   1e-11 relative to max |Vdot|
 * The ORBIT form's states and derivatives are formed here from the oracle (docs/orbit_form.md:
 * R_cm, P_I, L_I about the centre of mass, Ha' of the motion relative to the centre of mass).
 * (The implied accelerations carry the conditioning of M, kappa up to 2e4 here: beyond
 * kappa 1e3 they are held to 1e-11 kappa / 1e3; dp/dt itself, msd's output, to 1e-11.)
 * Then, on a 10-link tree (three branches' worth: a branch off the base, one off body 2, a
 * 3-axis gimbal, three prismatic joints): momentum and energy over 5 s of RK4 at 2 ms
 * (PAPER 1e-11 relative; ORBIT's total momenta 1e-13); msd's RK4 trajectory against the
 * oracle's (1e-11 at 0.5 ms, and converging at order 4); the RK4 order (error ratio 16 per
 * halving, 2^(4 +- 0.3)); a prismatic closed form (a mass sliding radially on a spinning
 * base: slide and spin to 1e-12, attitude to 1e-10, w = H / (Iz + mu r^2) along msd's own
 * r(t) with a spring and a damper to 1e-12); bad tree input, each with the model untouched.
 * The worst error of every comparison is printed. */
#include "oracle.h"
#include "test_util.h"

static const double PI = 3.14159265358979323846;

/* ---- a test case: user inputs of a tree ---- */

enum { SHAPE_CHAIN, SHAPE_STAR, SHAPE_RANDOM, SHAPE_DEEP, SHAPE_BINARY, NSHAPES };
static const char *const shape_name[NSHAPES] = {"chain", "star", "random", "deep", "binary"};

typedef struct tcase {
    int n;
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];      /* parent[k-1] = parent body of link k */
    double lo[MSD_MAX_LINKS], hi[MSD_MAX_LINKS]; /* coordinate ranges */
    int gimbals, prismatic, depth;
} tcase;

/* The gimbal of joints k .. k+len-1 (index k-1 ..): revolute, axes x, y (, z) of frames with
 * no fixed rotation through one point, the inner bodies of zero mass and zero inertia. */
static void make_gimbal(tcase *c, int k, int len)
{
    for (int g = 0; g < len; ++g) {
        msd_link *l = &c->links[k - 1 + g];
        l->type = MSD_JOINT_REVOLUTE;
        memset(l->axis, 0, sizeof(l->axis));
        l->axis[g] = 1.0;
        c->lo[k - 1 + g] = -PI;
        c->hi[k - 1 + g] = PI;
        if (g > 0) {
            c->parent[k - 1 + g] = k - 1 + g;
            memset(l->b, 0, sizeof(l->b));
            l->q[0] = 1.0;
            l->q[1] = l->q[2] = l->q[3] = 0.0;
        }
        if (g < len - 1) {
            memset(&l->body, 0, sizeof(l->body));
        }
    }
    /* the middle joint away from gimbal lock */
    c->lo[k] = -1.0;
    c->hi[k] = 1.0;
}

/* A random tree: base and bodies of tu_random_model (mixed axes), parents by shape, about one
 * joint in three prismatic (mixed), a gimbal with probability 1/4 where it fits (gimbals),
 * springs and dampers on about half the joints (springs). */
static void random_case(tu_rng *r, int n, int shape, int mixed, int gimbals, int springs,
                        tcase *c)
{
    memset(c, 0, sizeof(*c));
    c->n = n;
    tu_random_model(r, n, TU_AXES_MIXED, &c->base, c->links);
    for (int k = 1; k <= n; ++k) {
        int p;
        switch (shape) {
        case SHAPE_CHAIN: p = k - 1; break;
        case SHAPE_STAR: p = 0; break;
        case SHAPE_RANDOM: p = (int)(tu_next(r) % (uint64_t)k); break;
        case SHAPE_DEEP:
            p = tu_uniform(r, 0.0, 1.0) < 0.75 ? k - 1 : (int)(tu_next(r) % (uint64_t)k);
            break;
        default: p = k / 2; break;
        }
        c->parent[k - 1] = p;
        msd_link *l = &c->links[k - 1];
        l->type = mixed && tu_uniform(r, 0.0, 1.0) < 0.35 ? MSD_JOINT_PRISMATIC
                                                          : MSD_JOINT_REVOLUTE;
        c->lo[k - 1] = l->type == MSD_JOINT_PRISMATIC ? -1.0 : -PI;
        c->hi[k - 1] = -c->lo[k - 1];
        if (springs && (tu_next(r) & 1) != 0) {
            l->spring_k = tu_uniform(r, 0.0, 30.0);
            l->spring_theta0 = tu_uniform(r, -0.5, 0.5);
            l->damper_c = tu_uniform(r, 0.0, 5.0);
        }
    }
    for (int k = 1; gimbals && k <= n; ++k) {
        const int len = tu_uniform(r, 0.0, 1.0) < 0.5 ? 2 : 3;
        if (k + len - 1 > n || tu_uniform(r, 0.0, 1.0) >= 0.25) {
            continue;
        }
        make_gimbal(c, k, len);
        c->gimbals++;
        k += len - 1;
    }
    int depth[MSD_MAX_LINKS + 1] = {0};
    for (int k = 1; k <= n; ++k) {
        c->prismatic += c->links[k - 1].type == MSD_JOINT_PRISMATIC;
        depth[k] = depth[c->parent[k - 1]] + 1;
        c->depth = depth[k] > c->depth ? depth[k] : c->depth;
    }
}

/* The oracle's model from the same user inputs (not from msd_model's precomputed data). */
static void to_oracle(const tcase *c, orc_model *o)
{
    memset(o, 0, sizeof(*o));
    o->n = c->n;
    o->tree = 1;
    for (int k = 0; k <= c->n; ++k) {
        const msd_body *b = k == 0 ? &c->base : &c->links[k - 1].body;
        o->mass[k] = b->mass;
        memcpy(o->com[k], b->com, sizeof(b->com));
        memcpy(o->inertia[k], b->inertia, sizeof(b->inertia));
        if (k > 0) {
            const msd_link *l = &c->links[k - 1];
            memcpy(o->b[k], l->b, sizeof(o->b[k]));
            memcpy(o->q[k], l->q, sizeof(o->q[k]));
            memcpy(o->axis[k], l->axis, sizeof(o->axis[k]));
            o->parent[k] = c->parent[k - 1];
            o->type[k] = l->type == MSD_JOINT_PRISMATIC ? ORC_PRISMATIC : ORC_REVOLUTE;
        }
    }
}

/* ---- small helpers ---- */

/* the larger of a and b, NaN if either is (fmax drops a NaN: a NaN result must fail) */
static double worse(double a, double b)
{
    return (b > a || isnan(b) || isnan(a)) ? (isnan(a) ? a : b) : a;
}

static double max_abs(const double *x, int count)
{
    double m = 0.0;
    for (int i = 0; i < count; ++i) {
        m = worse(m, fabs(x[i]));
    }
    return m;
}

static double max_diff(const double *a, const double *b, int count)
{
    double m = 0.0;
    for (int i = 0; i < count; ++i) {
        m = worse(m, fabs(a[i] - b[i]));
    }
    return m;
}

/* |a - b| / max |b| over count entries (b the reference); 0 when both are zero */
static double rel_diff(const double *a, const double *b, int count)
{
    const double s = max_abs(b, count), d = max_diff(a, b, count);
    return d == 0.0 ? 0.0 : d / worse(s, 1e-300);
}

static void mat_vec(int n, const double *M, const double *x, double *y)
{
    for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int j = 0; j < n; ++j) {
            s += M[i * n + j] * x[j];
        }
        y[i] = s;
    }
}

static void rot3(double R[3][3], const double x[3], double y[3])
{
    for (int i = 0; i < 3; ++i) {
        y[i] = R[i][0] * x[0] + R[i][1] * x[1] + R[i][2] * x[2];
    }
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    const double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]};
    memcpy(c, t, sizeof(t));
}

static void pack_momenta(const msd_state *s, int n, double *p)
{
    memcpy(p, s->P0, sizeof(s->P0));
    memcpy(p + 3, s->H0, sizeof(s->H0));
    memcpy(p + 6, s->Ha, sizeof(double) * (size_t)n);
}

static void unpack_momenta(const double *p, int n, msd_state *s)
{
    memcpy(s->P0, p, sizeof(s->P0));
    memcpy(s->H0, p + 3, sizeof(s->H0));
    memcpy(s->Ha, p + 6, sizeof(double) * (size_t)n);
}

static void pack_rates(const msd_rates *r, int n, double *V)
{
    memcpy(V, r->v_base, sizeof(r->v_base));
    memcpy(V + 3, r->w_base, sizeof(r->w_base));
    memcpy(V + 6, r->thetadot, sizeof(double) * (size_t)n);
}

/* Dense Cholesky solve (test side) for the implied accelerations. */
static int spd_solve(int n, const double *A, const double *b, double *x)
{
    double L[ORC_MAX_DOF * ORC_MAX_DOF], y[ORC_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = A[i * n + j];
            for (int k = 0; k < j; ++k) {
                s -= L[i * n + k] * L[j * n + k];
            }
            if (i == j) {
                if (!(s > 0)) {
                    return 0;
                }
                L[i * n + i] = sqrt(s);
            } else {
                L[i * n + j] = s / L[j * n + j];
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) {
            s -= L[i * n + k] * y[k];
        }
        y[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < n; ++k) {
            s -= L[k * n + i] * x[k];
        }
        x[i] = s / L[i * n + i];
    }
    return 1;
}

/* Condition number of the SPD matrix M (largest over smallest eigenvalue), by power iteration
 * on M and on M^-1 (an estimate from below, good to a few per cent). */
static double condition_number(int n, const double *M)
{
    double x[ORC_MAX_DOF], y[ORC_MAX_DOF], lmax = 0.0, lmin = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
        for (int i = 0; i < n; ++i) {
            x[i] = 1.0 + 0.1 * i;
        }
        for (int it = 0; it < 300; ++it) {
            if (pass == 0) {
                mat_vec(n, M, x, y);
            } else if (!spd_solve(n, M, x, y)) {
                return INFINITY;
            }
            double nn = 0.0;
            for (int i = 0; i < n; ++i) {
                nn += y[i] * y[i];
            }
            nn = sqrt(nn);
            for (int i = 0; i < n; ++i) {
                x[i] = y[i] / nn;
            }
            if (pass == 0) {
                lmax = nn;
            } else {
                lmin = 1.0 / nn;
            }
        }
    }
    return lmax / lmin;
}

/* ---- the ORBIT form from the oracle (docs/orbit_form.md, formed here from the physics) ---- */

typedef struct orbit_ref {
    double r_cm[3], P_I[3], L_I[3], Ha[MSD_MAX_LINKS]; /* states */
    double dr[3], dP[3], dL[3], dHa[MSD_MAX_LINKS];    /* their derivatives */
} orbit_ref;

/* Mt total mass, c system centre of mass from O_0 (base frame). With v_c = P_0 / Mt (base
 * frame) and V' = V - [v_c; 0; 0] (velocities relative to the translating centre of mass),
 * p' = M V' = [0; H about the centre of mass; Ha']. R_cm = R_0 + R c, P_I = R P_0,
 * L_I = R p'_H. Derivatives (frozen base frame, component rates): dv_c/dt = (dP_0/dt) / Mt
 * with dP_0/dt the PAPER rate; V'dot = Vdot - [dv_c/dt; 0; 0]; dp'/dt = M V'dot + dM/dt V';
 * dR_cm/dt = P_I / Mt, dP_I/dt = R (dP_0/dt + w_0 x P_0), dL_I/dt = R (dp'_H/dt + w_0 x p'_H),
 * dHa'/dt = dp'_a/dt. */
static void orbit_reference(const orc_model *o, const double R0[3], const double q0[4],
                            const double *theta, const double *V, const double *Vdot,
                            const double *p, const double *pdot, orbit_ref *out)
{
    const int n = o->n, dof = 6 + n;
    const double zero[3] = {0, 0, 0}, one[4] = {1, 0, 0, 0};
    double pos[ORC_MAX + 1][3], rot[ORC_MAX + 1][3][3], R[3][3], c[3] = {0, 0, 0}, Mt = 0.0;
    orc_forward_kinematics(o, zero, one, theta, pos, rot);
    for (int k = 0; k <= n; ++k) {
        double s[3];
        rot3(rot[k], o->com[k], s);
        for (int i = 0; i < 3; ++i) {
            c[i] += o->mass[k] * (pos[k][i] + s[i]);
        }
        Mt += o->mass[k];
    }
    for (int i = 0; i < 3; ++i) {
        c[i] /= Mt;
    }
    orc_quat_to_matrix(q0, R);
    double Vp[ORC_MAX_DOF], Vpd[ORC_MAX_DOF], pp[ORC_MAX_DOF], ppd[ORC_MAX_DOF];
    double M[ORC_MAX_DOF * ORC_MAX_DOF], Md[ORC_MAX_DOF * ORC_MAX_DOF];
    memcpy(Vp, V, sizeof(double) * (size_t)dof);
    memcpy(Vpd, Vdot, sizeof(double) * (size_t)dof);
    for (int i = 0; i < 3; ++i) {
        Vp[i] -= p[i] / Mt;
        Vpd[i] -= pdot[i] / Mt;
    }
    orc_mass_matrix(o, theta, M);
    orc_mass_matrix_rate(o, theta, V + 6, Md);
    mat_vec(dof, M, Vp, pp);
    for (int i = 0; i < dof; ++i) {
        double s = 0.0;
        for (int j = 0; j < dof; ++j) {
            s += M[i * dof + j] * Vpd[j] + Md[i * dof + j] * Vp[j];
        }
        ppd[i] = s;
    }
    double x[3], wP[3], wH[3], a[3], b[3];
    rot3(R, c, x);
    rot3(R, p, out->P_I);
    rot3(R, pp + 3, out->L_I);
    cross3(V + 3, p, wP);
    cross3(V + 3, pp + 3, wH);
    for (int i = 0; i < 3; ++i) {
        out->r_cm[i] = R0[i] + x[i];
        out->dr[i] = out->P_I[i] / Mt;
        a[i] = pdot[i] + wP[i];
        b[i] = ppd[3 + i] + wH[i];
    }
    rot3(R, a, out->dP);
    rot3(R, b, out->dL);
    for (int k = 0; k < n; ++k) {
        out->Ha[k] = pp[6 + k];
        out->dHa[k] = ppd[6 + k];
    }
}

static void pack_orbit_states(const orbit_ref *o, int n, double *y)
{
    memcpy(y, o->P_I, sizeof(o->P_I));
    memcpy(y + 3, o->L_I, sizeof(o->L_I));
    memcpy(y + 6, o->Ha, sizeof(double) * (size_t)n);
    memcpy(y + 6 + n, o->r_cm, sizeof(o->r_cm));
}

static void pack_orbit_rates(const orbit_ref *o, int n, double *y)
{
    memcpy(y, o->dP, sizeof(o->dP));
    memcpy(y + 3, o->dL, sizeof(o->dL));
    memcpy(y + 6, o->dHa, sizeof(double) * (size_t)n);
    memcpy(y + 6 + n, o->dr, sizeof(o->dr));
}

static void pack_msd_orbit(const msd_state *s, int n, double *y)
{
    pack_momenta(s, n, y);
    memcpy(y + 6 + n, s->r_inertial, sizeof(s->r_inertial));
}

/* ---- one comparison ---- */

typedef struct worst {
    double M, p, T, mom, V, Vo, pdot, thd, acc, kin;
    double acc_raw, kappa; /* implied accelerations before scaling by the conditioning */
} worst;

static void worst_max(worst *a, const worst *b)
{
    a->M = worse(a->M, b->M);
    a->p = worse(a->p, b->p);
    a->T = worse(a->T, b->T);
    a->mom = worse(a->mom, b->mom);
    a->V = worse(a->V, b->V);
    a->Vo = worse(a->Vo, b->Vo);
    a->pdot = worse(a->pdot, b->pdot);
    a->thd = worse(a->thd, b->thd);
    a->acc = worse(a->acc, b->acc);
    a->kin = worse(a->kin, b->kin);
    a->acc_raw = worse(a->acc_raw, b->acc_raw);
    a->kappa = worse(a->kappa, b->kappa);
}

#define TOL_STATIC 1e-13 /* M, momenta, energy, inertial momenta */
#define TOL_DYN 1e-11    /* rates, momentum rates, accelerations */

static int worst_ok(const worst *w)
{
    return w->M <= TOL_STATIC && w->p <= TOL_STATIC && w->T <= TOL_STATIC &&
           w->mom <= TOL_STATIC && w->V <= TOL_DYN && w->Vo <= TOL_DYN && w->pdot <= TOL_DYN &&
           w->thd <= TOL_DYN && w->acc <= TOL_DYN && w->kin <= TOL_DYN;
}

static void print_worst(const char *what, int cases, const worst *w)
{
    printf("  %s: %d comparisons, worst relative differences from the oracle:\n"
           "    mass matrix %.2e, momenta %.2e, kinetic energy %.2e, inertial momenta %.2e\n"
           "    rates from msd's momenta %.2e, from the oracle's %.2e, momentum rates %.2e,\n"
           "    dtheta/dt %.2e, attitude/position rates %.2e, implied accelerations %.2e\n"
           "    (%.2e before dividing by kappa(M) / 1e3 where kappa > 1e3; largest kappa so "
           "scaled %.2e)\n",
           what, cases, w->M, w->p, w->T, w->mom, w->V, w->Vo, w->pdot, w->thd, w->kin, w->acc,
           w->acc_raw, w->kappa);
}

/* comparisons outside the tolerances in the current group, and how many were shown */
static int group_failed = 0;
#define SHOW_FAILED 12

static int group_status_failed;
static int build_failures_shown;

static void group_start(void)
{
    group_failed = 0;
    group_status_failed = 0;
    build_failures_shown = 0;
}

static void group_end(int count)
{
    if (group_failed > SHOW_FAILED) {
        fprintf(stderr, "  ... %d more comparisons outside the tolerances\n",
                group_failed - SHOW_FAILED);
    }
    if (group_failed > 0) {
        printf("  %d of %d comparisons outside the tolerances (%d calls failed)\n",
               group_failed, count, group_status_failed);
    }
}

/* A status that must be MSD_OK, counted as a check; the first SHOW_FAILED failures of a group
 * are shown (a kernel that is wrong everywhere would print thousands). */
#define EXPECT_OK(expr) expect_ok((expr), #expr, __LINE__)

static int expect_ok(msd_status st, const char *what, int line)
{
    ++tu_checks;
    if (st == MSD_OK) {
        return 1;
    }
    ++tu_failures;
    if (++group_status_failed <= SHOW_FAILED) {
        fprintf(stderr, "%s:%d: [%s] %s returned %s\n", __FILE__, line, tu_current, what,
                msd_status_name(st));
    }
    return 0;
}

/* A model the oracle finds regular that msd_model_build_tree rejects: say how regular (the
 * condition number of the oracle's M at zero joint angles, what the build checks). */

static void report_build_failure(const tcase *c, msd_status st)
{
    orc_model o;
    double M[ORC_MAX_DOF * ORC_MAX_DOF];
    const double zero[MSD_MAX_LINKS] = {0};
    if (build_failures_shown++ >= SHOW_FAILED) {
        return;
    }
    to_oracle(c, &o);
    orc_mass_matrix(&o, zero, M);
    fprintf(stderr, "  msd_model_build_tree: %s for n=%d depth=%d prismatic=%d gimbals=%d; the "
                    "oracle's M at zero angles has condition number %.2e\n",
            msd_status_name(st), c->n, c->depth, c->prismatic, c->gimbals,
            condition_number(6 + c->n, M));
}

/* form_mode: 0 PAPER; 1 ORBIT set on the model before msd_state_set; 2 PAPER state converted
 * by msd_state_convert. build_null: build a chain with parent NULL. */
static void compare_case(tu_rng *r, const tcase *c, msd_rates_method method, int form_mode,
                         int build_null, worst *wst)
{
    const int n = c->n, dof = 6 + n;
    msd_model m;
    memset(wst, 0, sizeof(*wst));
    msd_status st = msd_model_build_tree(&m, &c->base, c->links, build_null ? NULL : c->parent, n);
    EXPECT_OK(st);
    if (st != MSD_OK) {
        report_build_failure(c, st);
        wst->M = 1.0;
        return;
    }
    CHECK(m.parent[0] == -1);
    for (int k = 1; k <= n; ++k) {
        CHECK(m.parent[k] == c->parent[k - 1]);
    }
    EXPECT_OK(msd_model_set_rates_method(&m, method));
    if (form_mode == 1) {
        EXPECT_OK(msd_model_set_form(&m, MSD_FORM_ORBIT));
    }
    orc_model o;
    to_oracle(c, &o);

    double pos[3], q[4], theta[MSD_MAX_LINKS] = {0};
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -5.0, 5.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = tu_uniform(r, c->lo[k], c->hi[k]);
    }
    msd_rates rates;
    tu_random_rates(r, n, 1.0, &rates);
    double V[ORC_MAX_DOF];
    pack_rates(&rates, n, V);

    msd_state s;
    static msd_work w;
    st = msd_state_set(&m, pos, q, theta, &rates, 0.0, &s);
    EXPECT_OK(st);
    if (form_mode == 2 && st == MSD_OK) {
        st = msd_state_convert(&m, &s, MSD_FORM_ORBIT);
        EXPECT_OK(st);
    }
    if (st != MSD_OK) {
        wst->p = 1.0;
        return;
    }
    const int orbit = form_mode != 0;
    CHECK(s.form == (orbit ? MSD_FORM_ORBIT : MSD_FORM_PAPER));

    /* mass matrix */
    double Mm[ORC_MAX_DOF * ORC_MAX_DOF], Mo[ORC_MAX_DOF * ORC_MAX_DOF];
    EXPECT_OK(msd_mass_matrix(&m, &s, &w, Mm));
    orc_mass_matrix(&o, theta, Mo);
    wst->M = rel_diff(Mm, Mo, dof * dof);

    /* loads: joint torques/forces, a force at a random point (in two halves) and a couple
     * on random bodies; springs and dampers join the oracle's joint loads */
    msd_loads ld;
    msd_loads_zero(&ld);
    orc_loads ol;
    memset(&ol, 0, sizeof(ol));
    for (int k = 1; k <= n; ++k) {
        const msd_link *l = &c->links[k - 1];
        ld.u[k - 1] = tu_uniform(r, -5.0, 5.0);
        ol.u[k] = ld.u[k - 1] - l->spring_k * (theta[k - 1] - l->spring_theta0) -
                  l->damper_c * V[5 + k];
    }
    for (int body = 0; body <= n; ++body) {
        if (body != n && (tu_next(r) & 1) != 0) {
            continue;
        }
        double f[3], rho[3], tau[3], half[3];
        for (int i = 0; i < 3; ++i) {
            f[i] = tu_uniform(r, -10.0, 10.0);
            rho[i] = tu_uniform(r, -1.0, 1.0);
            tau[i] = tu_uniform(r, -3.0, 3.0);
            half[i] = 0.5 * f[i];
        }
        EXPECT_OK(msd_loads_add_force(&ld, &m, body, rho, half));
        EXPECT_OK(msd_loads_add_force(&ld, &m, body, rho, half));
        EXPECT_OK(msd_loads_add_couple(&ld, &m, body, tau));
        memcpy(ol.f[body], f, sizeof(f));
        memcpy(ol.rho[body], rho, sizeof(rho));
        memcpy(ol.tau[body], tau, sizeof(tau));
    }

    /* the oracle: momenta, Kane's accelerations, momentum rates */
    double po[ORC_MAX_DOF], Vdot[ORC_MAX_DOF], pdo[ORC_MAX_DOF];
    orc_momentum(&o, theta, V, po);
    const int dyn_ok = orc_forward_dynamics(&o, theta, V, &ol, Vdot) == 0;
    CHECK(dyn_ok);
    if (!dyn_ok) {
        wst->acc = 1.0;
        return;
    }
    orc_momentum_rate(&o, theta, V, Vdot, pdo);
    orbit_ref orf;
    orbit_reference(&o, pos, q, theta, V, Vdot, po, pdo, &orf);

    /* momenta of the state set from rates */
    double pm[ORC_MAX_DOF + 3], pref[ORC_MAX_DOF + 3];
    if (orbit) {
        pack_msd_orbit(&s, n, pm);
        pack_orbit_states(&orf, n, pref);
        /* momenta and the centre of mass apart: different units */
        wst->p = worse(rel_diff(pm, pref, dof), rel_diff(pm + dof, pref + dof, 3));
    } else {
        pack_momenta(&s, n, pm);
        wst->p = rel_diff(pm, po, dof);
    }

    /* kinetic energy, inertial momenta */
    double T = 0.0, pin[3], hin[3], poi[3], hoi[3];
    EXPECT_OK(msd_kinetic_energy(&m, &s, &w, &T));
    const double To = orc_kinetic_energy(&o, theta, V);
    wst->T = fabs(T - To) / To;
    EXPECT_OK(msd_momentum_inertial(&m, &s, pin, hin));
    orc_inertial_momentum(&o, pos, q, theta, V, poi, hoi);
    wst->mom = worse(rel_diff(pin, poi, 3), rel_diff(hin, hoi, 3));

    /* rates back from msd's momenta and from the oracle's */
    msd_rates rr;
    double Vr[ORC_MAX_DOF];
    EXPECT_OK(msd_rates_get(&m, &s, &w, &rr));
    pack_rates(&rr, n, Vr);
    wst->V = rel_diff(Vr, V, dof);
    msd_state so = s;
    if (orbit) {
        unpack_momenta(pref, n, &so);
        memcpy(so.r_inertial, orf.r_cm, sizeof(so.r_inertial));
    } else {
        unpack_momenta(po, n, &so);
    }
    EXPECT_OK(msd_rates_get(&m, &so, &w, &rr));
    pack_rates(&rr, n, Vr);
    wst->Vo = rel_diff(Vr, V, dof);

    /* derivatives */
    msd_state d;
    EXPECT_OK(msd_derivatives(&m, &s, &ld, &w, &d));
    double dm[ORC_MAX_DOF + 3], dref[ORC_MAX_DOF + 3];
    if (orbit) {
        pack_msd_orbit(&d, n, dm);
        pack_orbit_rates(&orf, n, dref);
        wst->pdot = worse(rel_diff(dm, dref, dof), rel_diff(dm + dof, dref + dof, 3));
    } else {
        pack_momenta(&d, n, dm);
        wst->pdot = rel_diff(dm, pdo, dof);
        /* the accelerations msd's momentum rates imply: M acc = dp/dt - dM/dt V */
        double Md[ORC_MAX_DOF * ORC_MAX_DOF], rhs[ORC_MAX_DOF] = {0}, acc[ORC_MAX_DOF];
        orc_mass_matrix_rate(&o, theta, V + 6, Md);
        for (int i = 0; i < dof; ++i) {
            double sum = dm[i];
            for (int j = 0; j < dof; ++j) {
                sum -= Md[i * dof + j] * V[j];
            }
            rhs[i] = sum;
        }
        CHECK(spd_solve(dof, Mo, rhs, acc));
        wst->acc_raw = rel_diff(acc, Vdot, dof);
        /* this solve (and Kane's in the oracle) amplifies round-off in dp/dt by up to the
         * condition number of M: measured against 1e-11 for condition numbers up to 1e3 and
         * against 1e-11 kappa / 1e3 beyond (the chains here reach kappa 2e4) */
        wst->acc = wst->acc_raw;
        if (wst->acc > TOL_DYN) {
            wst->kappa = condition_number(dof, Mo);
            if (isfinite(wst->kappa)) {
                wst->acc = wst->acc_raw / worse(1.0, wst->kappa / 1e3);
            }
        }
        /* dR_0/dt = R(q) v_0 */
        double R[3][3], dr[3];
        orc_quat_to_matrix(q, R);
        rot3(R, V, dr);
        wst->kin = max_diff(d.r_inertial, dr, 3) / max_abs(V, dof);
    }
    wst->thd = n > 0 ? rel_diff(d.theta, V + 6, n) * max_abs(V + 6, n) / max_abs(V, dof) : 0.0;
    /* dq/dt = 1/2 q (x) [0; w_0] */
    const double *qq = s.q_base, *ww = V + 3;
    const double dq[4] = {-0.5 * (qq[1] * ww[0] + qq[2] * ww[1] + qq[3] * ww[2]),
                          0.5 * (qq[0] * ww[0] + qq[2] * ww[2] - qq[3] * ww[1]),
                          0.5 * (qq[0] * ww[1] + qq[3] * ww[0] - qq[1] * ww[2]),
                          0.5 * (qq[0] * ww[2] + qq[1] * ww[1] - qq[2] * ww[0])};
    wst->kin = worse(wst->kin, max_diff(d.q_base, dq, 4) / max_abs(V, dof));
}

static const msd_rates_method METHODS[2] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED};

/* a step that fails ends the run (one message, not one per step) */
static int step_ok(msd_status st)
{
    CHECK_STATUS(st, MSD_OK);
    return st == MSD_OK;
}

/* Every case with both rate methods and the three ways to a form; returns the case's worst. */
static void compare_all_ways(tu_rng *r, const tcase *c, int build_null, const char *label,
                             worst *all, int *count)
{
    for (int mi = 0; mi < 2; ++mi) {
        for (int form_mode = 0; form_mode < 3; ++form_mode) {
            worst wc;
            compare_case(r, c, METHODS[mi], form_mode, build_null, &wc);
            ++tu_checks;
            if (!worst_ok(&wc)) {
                ++tu_failures;
                ++group_failed;
                if (group_failed <= SHOW_FAILED) {
                    fprintf(stderr,
                            "%s:%d: [%s] outside the tolerances: %s n=%d depth=%d prismatic=%d "
                            "gimbals=%d method=%s form=%s: M %.2e p %.2e T %.2e mom %.2e V %.2e "
                            "Vo %.2e pdot %.2e thd %.2e acc %.2e kin %.2e\n",
                            __FILE__, __LINE__, tu_current, label, c->n, c->depth, c->prismatic,
                            c->gimbals, mi ? "articulated" : "cholesky",
                            form_mode == 0   ? "paper"
                            : form_mode == 1 ? "orbit"
                                             : "converted",
                            wc.M, wc.p, wc.T, wc.mom, wc.V, wc.Vo, wc.pdot, wc.thd, wc.acc,
                            wc.kin);
                }
            }
            worst_max(all, &wc);
            ++*count;
        }
    }
}

/* Serial chains of revolute joints (built with parent NULL and with parent[k-1] = k-1):
 * what the library handled before trees; springs, dampers and every load kind. */
static void chains_of_revolute_joints_agree_with_oracle(void)
{
    tu_rng r = {20261224};
    worst all;
    memset(&all, 0, sizeof(all));
    int count = 0;
    group_start();
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int rep = 0; rep < 2; ++rep) {
            tcase c;
            random_case(&r, n, SHAPE_CHAIN, 0, 0, 1, &c);
            compare_all_ways(&r, &c, rep == 0, "chain", &all, &count);
        }
    }
    print_worst("revolute chains", count, &all);
    group_end(count);
}

/* Chains of revolute joints with zero-mass gimbal frames. */
static void chains_with_gimbal_frames_agree_with_oracle(void)
{
    tu_rng r = {777};
    worst all;
    memset(&all, 0, sizeof(all));
    int count = 0, gimbals = 0;
    group_start();
    for (int n = 2; n <= MSD_MAX_LINKS; ++n) {
        for (int rep = 0; rep < 2; ++rep) {
            tcase c;
            random_case(&r, n, SHAPE_CHAIN, 0, 0, 1, &c);
            /* a 2-axis gimbal at joints k, k+1 and (n >= 6) a 3-axis one at n-2 .. n, apart
             * (a shared joint would put two joints on one line) */
            const int span = n >= 6 ? n - 5 : n - 1;
            make_gimbal(&c, 1 + (int)(tu_next(&r) % (uint64_t)span), 2);
            c.gimbals = 1;
            if (n >= 6) {
                make_gimbal(&c, n - 2, 3);
                c.gimbals = 2;
            }
            gimbals += c.gimbals;
            compare_all_ways(&r, &c, 0, "gimbal chain", &all, &count);
        }
    }
    printf("  (%d gimbals)\n", gimbals);
    print_worst("revolute chains with gimbal frames", count, &all);
    group_end(count);
}

/* Random trees, every shape, mixed joint types, gimbals, N = 0..MSD_MAX_LINKS. */
static void trees_and_prismatic_joints_agree_with_oracle(void)
{
    tu_rng r = {141414};
    worst all, by_shape[NSHAPES];
    memset(&all, 0, sizeof(all));
    memset(by_shape, 0, sizeof(by_shape));
    int count = 0, prism = 0, gimbals = 0, depth_seen[MSD_MAX_LINKS + 1] = {0}, depths = 0;
    group_start();
    for (int n = 0; n <= MSD_MAX_LINKS; ++n) {
        for (int shape = 0; shape < NSHAPES; ++shape) {
            for (int rep = 0; rep < 2; ++rep) {
                tcase c;
                random_case(&r, n, shape, 1, 1, 1, &c);
                prism += c.prismatic;
                gimbals += c.gimbals;
                depths += depth_seen[c.depth] == 0;
                depth_seen[c.depth] = 1;
                compare_all_ways(&r, &c, 0, shape_name[shape], &by_shape[shape], &count);
            }
        }
    }
    printf("  %d prismatic joints, %d gimbals, %d distinct depths\n", prism, gimbals, depths);
    for (int shape = 0; shape < NSHAPES; ++shape) {
        worst_max(&all, &by_shape[shape]);
        printf("    %-7s M %.1e p %.1e T %.1e mom %.1e V %.1e Vo %.1e pdot %.1e thd %.1e acc "
               "%.1e kin %.1e\n",
               shape_name[shape], by_shape[shape].M, by_shape[shape].p, by_shape[shape].T,
               by_shape[shape].mom, by_shape[shape].V, by_shape[shape].Vo, by_shape[shape].pdot,
               by_shape[shape].thd, by_shape[shape].acc, by_shape[shape].kin);
    }
    print_worst("trees, mixed revolute/prismatic, gimbals", count, &all);
    group_end(count);
}

/* Prismatic-only trees (every joint a slide) and revolute-only trees: the two kinds apart. */
static void single_kind_trees_agree_with_oracle(void)
{
    tu_rng r = {4242};
    worst all_p, all_r;
    memset(&all_p, 0, sizeof(all_p));
    memset(&all_r, 0, sizeof(all_r));
    int count_p = 0, count_r = 0;
    group_start();
    for (int n = 1; n <= MSD_MAX_LINKS; n += 3) {
        for (int shape = 0; shape < NSHAPES; ++shape) {
            tcase c;
            random_case(&r, n, shape, 0, 0, 1, &c);
            compare_all_ways(&r, &c, 0, "revolute tree", &all_r, &count_r);
            for (int k = 0; k < n; ++k) {
                c.links[k].type = MSD_JOINT_PRISMATIC;
                c.lo[k] = -1.0;
                c.hi[k] = 1.0;
            }
            c.prismatic = n;
            compare_all_ways(&r, &c, 0, "prismatic tree", &all_p, &count_p);
        }
    }
    print_worst("revolute-only trees", count_r, &all_r);
    print_worst("prismatic-only trees", count_p, &all_p);
    group_end(count_p + count_r);
}

/* ---- runs ---- */

/* A fixed 10-link tree: two branches off the base, a 3-axis gimbal (joints 5-7, bodies 5 and
 * 6 massless), prismatic joints 2, 8, 9, a branch off body 2. */
static void sample_tree(tu_rng *r, int springs, tcase *c)
{
    static const int par[10] = {0, 1, 2, 3, 0, 5, 6, 7, 2, 9};
    static const int typ[10] = {0, 1, 0, 0, 0, 0, 0, 1, 1, 0};
    random_case(r, 10, SHAPE_CHAIN, 0, 0, springs, c);
    for (int k = 0; k < 10; ++k) {
        c->parent[k] = par[k];
        c->links[k].type = typ[k] ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
        c->lo[k] = typ[k] ? -0.5 : -PI;
        c->hi[k] = -c->lo[k];
    }
    make_gimbal(c, 5, 3);
    c->gimbals = 1;
    c->prismatic = 3;
    c->depth = 5;
}

static int build_case(const tcase *c, msd_form form, msd_rates_method method, msd_model *m)
{
    const msd_status st = msd_model_build_tree(m, &c->base, c->links, c->parent, c->n);
    if (st != MSD_OK) {
        report_build_failure(c, st);
        return 0;
    }
    if (
        msd_model_set_rates_method(m, method) != MSD_OK || msd_model_set_form(m, form) != MSD_OK) {
        return 0;
    }
    return 1;
}

static void random_start(tu_rng *r, const tcase *c, double rate, double pos[3], double q[4],
                         double *theta, msd_rates *v)
{
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -2.0, 2.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < c->n; ++k) {
        theta[k] = tu_uniform(r, c->lo[k], c->hi[k]);
    }
    tu_random_rates(r, c->n, rate, v);
}

/* Torque-free, no springs or dampers: inertial momenta and kinetic energy over 5 s of RK4 at
 * 2 ms, both forms and methods, from one random start. ORBIT's total momenta are constant to round-off; the energy
 * and the PAPER form's momenta drift by the truncation error only. */
static void tree_conserves_momentum_and_energy(void)
{
    tu_rng r = {55};
    tcase c;
    sample_tree(&r, 0, &c);
    double worst_P = 0.0, worst_H = 0.0, worst_E = 0.0, worst_Po = 0.0, worst_Ho = 0.0;
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    msd_rates v;
    random_start(&r, &c, 0.3, pos, q, theta, &v);
    for (int mi = 0; mi < 2; ++mi) {
        for (int fi = 0; fi < 2; ++fi) {
            msd_model m;
            if (!build_case(&c, fi ? MSD_FORM_ORBIT : MSD_FORM_PAPER, METHODS[mi], &m)) {
                CHECK(0 /* build */);
                continue;
            }
            msd_state s;
            static msd_work w;
            CHECK_STATUS(msd_state_set(&m, pos, q, theta, &v, 0.0, &s), MSD_OK);
            double P0[3], H0[3], E0 = 0.0;
            CHECK_STATUS(msd_momentum_inertial(&m, &s, P0, H0), MSD_OK);
            CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &E0), MSD_OK);
            const double Ps = sqrt(P0[0] * P0[0] + P0[1] * P0[1] + P0[2] * P0[2]);
            const double Hs = sqrt(H0[0] * H0[0] + H0[1] * H0[1] + H0[2] * H0[2]);
            for (int step = 0; step < 2500; ++step) {
                if (!step_ok(msd_step(&m, &s, NULL, 0.002, NULL, &w, NULL))) {
                    break;
                }
                if (step % 250 != 249) {
                    continue;
                }
                double P[3], H[3], E = 0.0;
                CHECK_STATUS(msd_momentum_inertial(&m, &s, P, H), MSD_OK);
                CHECK_STATUS(msd_kinetic_energy(&m, &s, &w, &E), MSD_OK);
                if (fi) {
                    worst_Po = worse(worst_Po, max_diff(P, P0, 3) / Ps);
                    worst_Ho = worse(worst_Ho, max_diff(H, H0, 3) / Hs);
                } else {
                    worst_P = worse(worst_P, max_diff(P, P0, 3) / Ps);
                    worst_H = worse(worst_H, max_diff(H, H0, 3) / Hs);
                }
                worst_E = worse(worst_E, fabs(E - E0) / E0);
            }
        }
    }
    printf("  10-link tree (3 prismatic, 3-axis gimbal), 5 s RK4 at 2 ms, relative drift:\n"
           "    PAPER: P %.2e, H about origin %.2e; ORBIT: P %.2e, H %.2e; energy %.2e\n",
           worst_P, worst_H, worst_Po, worst_Ho, worst_E);
    CHECK(worst_P < 1e-11 && worst_H < 1e-11);
    CHECK(worst_Po < 1e-13 && worst_Ho < 1e-13);
    CHECK(worst_E < 1e-11);
}

/* The oracle's joint springs and dampers (user: the tcase). */
static void spring_damper(double t, const double *theta, const double *thetadot, double *u,
                          void *user)
{
    const tcase *c = user;
    (void)t;
    for (int k = 0; k < c->n; ++k) {
        const msd_link *l = &c->links[k];
        u[k] += -l->spring_k * (theta[k] - l->spring_theta0) - l->damper_c * thetadot[k];
    }
}

/* Largest difference of msd's physical state (rates, angles, attitude, base position) from
 * the oracle's. */
static double state_vs_oracle(const msd_model *m, const msd_state *s, const orc_state *os)
{
    const int n = m->n;
    msd_rates v;
    double V[ORC_MAX_DOF], r0[3];
    CHECK_STATUS(msd_rates_get(m, s, NULL, &v), MSD_OK);
    CHECK_STATUS(msd_base_position(m, s, NULL, r0), MSD_OK);
    pack_rates(&v, n, V);
    double d = worse(max_diff(V, os->V, 6 + n), max_diff(s->theta, os->theta, n));
    double dq = 0.0, dqm = 0.0;
    for (int i = 0; i < 4; ++i) {
        dq = worse(dq, fabs(s->q_base[i] - os->q0[i]));
        dqm = worse(dqm, fabs(s->q_base[i] + os->q0[i]));
    }
    return worse(worse(d, fmin(dq, dqm)), max_diff(r0, os->R0, 3));
}

/* msd's RK4 trajectory against the oracle's (different state variables: momenta against
 * velocities; both converge to the same motion) over 2 s, with springs, dampers and constant
 * joint and body loads, from one random start: the oracle at 0.25 ms, msd at 4, 2 and
 * 0.5 ms. At 0.5 ms msd must agree with the oracle; from 4 to 2 ms (where msd's truncation
 * error is far above the oracle's and round-off) the difference must fall by about 16: msd
 * converges to the oracle's motion at order 4. */
static void tree_trajectory_matches_oracle(void)
{
    tu_rng r = {909};
    tcase c;
    sample_tree(&r, 1, &c);
    orc_model o;
    to_oracle(&c, &o);
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    msd_rates v;
    random_start(&r, &c, 0.5, pos, q, theta, &v);
    orc_state os;
    memset(&os, 0, sizeof(os));
    memcpy(os.R0, pos, sizeof(pos));
    memcpy(os.q0, q, sizeof(q));
    memcpy(os.theta, theta, sizeof(double) * (size_t)c.n);
    pack_rates(&v, c.n, os.V);
    /* body loads constant in the body frames, joint loads constant */
    orc_loads ol;
    memset(&ol, 0, sizeof(ol));
    for (int body = 0; body <= c.n; ++body) {
        for (int i = 0; i < 3; ++i) {
            ol.f[body][i] = tu_uniform(&r, -2.0, 2.0);
            ol.rho[body][i] = tu_uniform(&r, -0.5, 0.5);
            ol.tau[body][i] = tu_uniform(&r, -0.5, 0.5);
        }
    }
    for (int k = 1; k <= c.n; ++k) {
        ol.u[k] = tu_uniform(&r, -1.0, 1.0);
    }
    CHECK(orc_integrate(&o, &os, &ol, spring_damper, &c, 2.0, 0.00025) == 0);
    double worst_fine = 0.0, worst_ratio = 1e300;
    for (int mi = 0; mi < 2; ++mi) {
        for (int fi = 0; fi < 2; ++fi) {
            msd_model m;
            if (!build_case(&c, fi ? MSD_FORM_ORBIT : MSD_FORM_PAPER, METHODS[mi], &m)) {
                CHECK(0 /* build */);
                continue;
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int body = 0; body <= c.n; ++body) {
                CHECK_STATUS(msd_loads_add_force(&ld, &m, body, ol.rho[body], ol.f[body]), MSD_OK);
                CHECK_STATUS(msd_loads_add_couple(&ld, &m, body, ol.tau[body]), MSD_OK);
            }
            for (int k = 1; k <= c.n; ++k) {
                ld.u[k - 1] = ol.u[k];
            }
            double e[3];
            for (int hi = 0; hi < 3; ++hi) {
                msd_state s;
                static msd_work w;
                CHECK_STATUS(msd_state_set(&m, pos, q, theta, &v, 0.0, &s), MSD_OK);
                const int steps = hi == 0 ? 500 : hi == 1 ? 1000 : 4000;
                for (int step = 0; step < steps; ++step) {
                    if (!step_ok(msd_step(&m, &s, &ld, 2.0 / steps, NULL, &w, NULL))) {
                        break;
                    }
                }
                e[hi] = state_vs_oracle(&m, &s, &os);
            }
            printf("  method %s, form %s: state after 2 s vs the oracle's, msd at 4 ms %.2e, "
                   "at 2 ms %.2e (ratio %.1f), at 0.5 ms %.2e\n",
                   mi ? "articulated" : "cholesky", fi ? "orbit" : "paper", e[0], e[1],
                   e[0] / e[1], e[2]);
            worst_fine = worse(worst_fine, e[2]);
            worst_ratio = isnan(e[0] / e[1]) ? 0.0 : fmin(worst_ratio, e[0] / e[1]);
        }
    }
    CHECK(worst_fine < 1e-11);
    CHECK(worst_ratio > 8.0);
}

/* RK4 order on a tree: errors of steps 0.05, 0.025, 0.0125 s over 2 s against 0.003125 s; each
 * halving divides the error by about 16. */
static void tree_rk4_order_is_four(void)
{
    tu_rng r = {31337};
    tcase c;
    sample_tree(&r, 1, &c);
    for (int mi = 0; mi < 2; ++mi) {
        msd_model m;
        if (!build_case(&c, MSD_FORM_PAPER, METHODS[mi], &m)) {
            CHECK(0 /* build */);
            continue;
        }
        double pos[3], q[4], theta[MSD_MAX_LINKS];
        msd_rates v;
        random_start(&r, &c, 0.5, pos, q, theta, &v);
        msd_state s0, s[4];
        static msd_work w;
        CHECK_STATUS(msd_state_set(&m, pos, q, theta, &v, 0.0, &s0), MSD_OK);
        const double h[4] = {0.05, 0.025, 0.0125, 0.003125};
        for (int i = 0; i < 4; ++i) {
            s[i] = s0;
            const int steps = (int)lround(2.0 / h[i]);
            for (int j = 0; j < steps; ++j) {
                if (!step_ok(msd_step(&m, &s[i], NULL, h[i], NULL, &w, NULL))) {
                    break;
                }
            }
        }
        double e[3];
        for (int i = 0; i < 3; ++i) {
            double a[ORC_MAX_DOF], b[ORC_MAX_DOF];
            msd_rates va, vb;
            CHECK_STATUS(msd_rates_get(&m, &s[i], NULL, &va), MSD_OK);
            CHECK_STATUS(msd_rates_get(&m, &s[3], NULL, &vb), MSD_OK);
            pack_rates(&va, c.n, a);
            pack_rates(&vb, c.n, b);
            e[i] = worse(max_diff(a, b, 6 + c.n), max_diff(s[i].theta, s[3].theta, c.n));
            e[i] = worse(e[i], max_diff(s[i].q_base, s[3].q_base, 4));
        }
        const double r1 = e[0] / e[1], r2 = e[1] / e[2];
        printf("  method %s: errors %.3e %.3e %.3e, ratios %.2f %.2f (16 for order 4)\n",
               mi ? "articulated" : "cholesky", e[0], e[1], e[2], r1, r2);
        CHECK(fabs(log2(r1) - 4.0) < 0.3 && fabs(log2(r2) - 4.0) < 0.3);
    }
}

/* ---- a prismatic closed form ---- */

/* Base of mass m0, centre of mass at O_0, principal inertia diag(I0x, I0y, I0z); one prismatic
 * link sliding along the base x axis through O_0 (b = 0, q = 1, axis x), a small body of mass
 * m1 with its centre of mass at O_1 and inertia diag(J, J, J). Spin w about z, slide rate v,
 * total momentum zero. Every centre of mass stays on the rotating x axis and the motion in the
 * x-y plane (symmetry about that plane). With rho = r e_x the vector between the two centres
 * of mass (r = theta) and mu = m0 m1 / (m0 + m1), the angular momentum about the system
 * centre of mass is H = (Iz + mu r^2) w, Iz = I0z + J (rho x rho' = r^2 w e_z); joint loads,
 * springs and dampers are internal, so H is conserved and w = H / (Iz + mu r^2) along any
 * slide r(t). The relative motion along the slide: mu (r'' - w^2 r) = f, f the joint force on
 * the link. With the central force f(r) = -mu r H^2 / (Iz + mu r^2)^2, r'' = 0, so
 *   r(t) = r0 + v t,  w(t) = H / (Iz + mu r(t)^2),
 *   phi(t) = int w dt = H / (v sqrt(Iz mu)) (atan(sqrt(mu / Iz) r(t)) - atan(sqrt(mu / Iz) r0)),
 * the base turning about the inertial z axis: q_base = (cos phi/2, 0, 0, sin phi/2). */
typedef struct slider {
    double m0, m1, I0[3], J, mu, Iz, H;
} slider;

static int slider_force(const msd_model *model, const msd_state *state, const msd_rates *rates,
                        const double *Ja, msd_loads *loads, void *user)
{
    const slider *sl = user;
    const double r = state->theta[0], d = sl->Iz + sl->mu * r * r;
    (void)model;
    (void)rates;
    (void)Ja;
    loads->u[0] += -sl->mu * r * sl->H * sl->H / (d * d);
    return 0;
}

static void slider_model(const slider *sl, double spring_k, double damper_c, msd_body *base,
                         msd_link *link)
{
    memset(base, 0, sizeof(*base));
    memset(link, 0, sizeof(*link));
    base->mass = sl->m0;
    link->body.mass = sl->m1;
    for (int i = 0; i < 3; ++i) {
        base->inertia[i][i] = sl->I0[i];
        link->body.inertia[i][i] = sl->J;
    }
    link->q[0] = 1.0;
    link->axis[0] = 1.0;
    link->type = MSD_JOINT_PRISMATIC;
    link->spring_k = spring_k;
    link->spring_theta0 = 1.5;
    link->damper_c = damper_c;
}

static void prismatic_slider_on_spinning_base_closed_form(void)
{
    slider sl = {100.0, 5.0, {30.0, 40.0, 50.0}, 0.01, 0.0, 0.0, 0.0};
    const double r0 = 0.5, v = 0.2, w0 = 1.0, h = 0.01, T_end = 10.0;
    sl.mu = sl.m0 * sl.m1 / (sl.m0 + sl.m1);
    sl.Iz = sl.I0[2] + sl.J;
    sl.H = (sl.Iz + sl.mu * r0 * r0) * w0;
    const int parent[1] = {0};
    double e_r = 0.0, e_w = 0.0, e_phi = 0.0, e_H = 0.0, e_rel = 0.0, r_min = 1e9, r_max = 0.0;
    for (int mi = 0; mi < 2; ++mi) {
        for (int fi = 0; fi < 2; ++fi) {
            for (int variant = 0; variant < 2; ++variant) {
                /* variant 0: the central force, the full closed form; variant 1: a spring and
                 * a damper on the slide, no force: only w = H / (Iz + mu r^2) along r(t) */
                msd_body base;
                msd_link link;
                slider_model(&sl, variant ? 40.0 : 0.0, variant ? 3.0 : 0.0, &base, &link);
                msd_model m;
                CHECK_STATUS(msd_model_build_tree(&m, &base, &link, parent, 1), MSD_OK);
                CHECK_STATUS(msd_model_set_rates_method(&m, METHODS[mi]), MSD_OK);
                CHECK_STATUS(msd_model_set_form(&m, fi ? MSD_FORM_ORBIT : MSD_FORM_PAPER),
                             MSD_OK);
                msd_rates rates;
                memset(&rates, 0, sizeof(rates));
                rates.v_base[0] = -sl.m1 * v / (sl.m0 + sl.m1);
                rates.v_base[1] = -sl.m1 * w0 * r0 / (sl.m0 + sl.m1);
                rates.w_base[2] = w0;
                rates.thetadot[0] = v;
                const double zero[3] = {0, 0, 0}, q1[4] = {1, 0, 0, 0}, th0[1] = {r0};
                msd_state s;
                static msd_work w;
                CHECK_STATUS(msd_state_set(&m, zero, q1, th0, &rates, 0.0, &s), MSD_OK);
                msd_loads ld;
                msd_loads_zero(&ld);
                if (variant == 0) {
                    ld.callback = slider_force;
                    ld.user = &sl;
                }
                const int steps = (int)lround(T_end / h);
                for (int i = 1; i <= steps; ++i) {
                    if (!step_ok(msd_step(&m, &s, &ld, h, NULL, &w, NULL))) {
                        e_r = NAN;
                        break;
                    }
                    if (i % 50 != 0) {
                        continue;
                    }
                    const double t = h * i, r = s.theta[0];
                    msd_rates vr;
                    double P[3], H[3];
                    CHECK_STATUS(msd_rates_get(&m, &s, &w, &vr), MSD_OK);
                    CHECK_STATUS(msd_momentum_inertial(&m, &s, P, H), MSD_OK);
                    e_H = worse(e_H, worse(fabs(H[2] - sl.H), worse(fabs(H[0]), fabs(H[1]))) / sl.H);
                    /* w = H / (Iz + mu r^2) along msd's own r(t); planar */
                    const double wr = sl.H / (sl.Iz + sl.mu * r * r);
                    e_rel = worse(e_rel, worse(fabs(vr.w_base[2] - wr),
                                             worse(fabs(vr.w_base[0]), fabs(vr.w_base[1]))) / w0);
                    if (variant) {
                        r_min = fmin(r_min, r);
                        r_max = worse(r_max, r);
                        continue;
                    }
                    const double re = r0 + v * t, a = sqrt(sl.mu / sl.Iz);
                    const double we = sl.H / (sl.Iz + sl.mu * re * re);
                    const double phi = sl.H / (v * sqrt(sl.Iz * sl.mu)) * (atan(a * re) - atan(a * r0));
                    const double qe[4] = {cos(0.5 * phi), 0.0, 0.0, sin(0.5 * phi)};
                    e_r = worse(e_r, worse(fabs(r - re), fabs(vr.thetadot[0] - v)) / re);
                    e_w = worse(e_w, worse(fabs(vr.w_base[2] - we),
                                         worse(fabs(vr.w_base[0]), fabs(vr.w_base[1]))) / w0);
                    double dq = 0.0, dqm = 0.0;
                    for (int j = 0; j < 4; ++j) {
                        dq = worse(dq, fabs(s.q_base[j] - qe[j]));
                        dqm = worse(dqm, fabs(s.q_base[j] + qe[j]));
                    }
                    e_phi = worse(e_phi, fmin(dq, dqm));
                }
            }
        }
    }
    const double rf = r0 + v * T_end;
    printf("  slider (m0 %.0f kg, m1 %.0f kg, Iz %.2f kg m^2): r 0.5 -> %.1f m at 0.2 m/s, spin "
           "%.2f -> %.4f rad/s; RK4 h = %.2f s, 10 s, both methods and forms:\n"
           "    r, rdot vs r0 + v t %.2e; w vs H / (Iz + mu r(t)^2) %.2e; q_base vs phi(t) %.2e\n"
           "    spring-damper slide (r %.2f .. %.2f m): w vs H / (Iz + mu r^2) along msd's r(t), "
           "either variant %.2e; inertial H vs H e_z %.2e\n",
           sl.m0, sl.m1, sl.Iz, rf, w0, sl.H / (sl.Iz + sl.mu * rf * rf), h, e_r, e_w, e_phi,
           r_min, r_max, e_rel, e_H);
    CHECK(e_r < 1e-12);
    CHECK(e_w < 1e-12);
    CHECK(e_phi < 1e-10);
    CHECK(e_rel < 1e-12);
    CHECK(e_H < 1e-12);
}

/* ---- bad tree input: a specific status, the model untouched ---- */

static void good_tree(msd_body *base, msd_link *links, int *parent)
{
    tu_rng r = {8};
    tcase c;
    random_case(&r, 4, SHAPE_CHAIN, 0, 0, 0, &c);
    static const int par[4] = {0, 0, 1, 2};
    *base = c.base;
    for (int k = 0; k < 4; ++k) {
        links[k] = c.links[k];
        parent[k] = par[k];
    }
    links[1].type = MSD_JOINT_PRISMATIC;
}

static int bad_cases = 0;

static void expect_build(const char *what, const msd_body *base, const msd_link *links,
                         const int *parent, int n, msd_status want)
{
    msd_body gb;
    msd_link gl[MSD_MAX_LINKS];
    int gp[MSD_MAX_LINKS];
    good_tree(&gb, gl, gp);
    static msd_model m, copy;
    CHECK_STATUS(msd_model_build_tree(&m, &gb, gl, gp, 4), MSD_OK);
    copy = m;
    const msd_status got = msd_model_build_tree(&m, base, links, parent, n);
    CHECK_MSG(got == want, "%s: got %s, want %s", what, msd_status_name(got),
              msd_status_name(want));
    CHECK_MSG(memcmp(&m, &copy, sizeof(m)) == 0, "%s: model changed", what);
    printf("    %-58s %s\n", what, msd_status_name(got));
    ++bad_cases;
}

static void bad_tree_input_is_rejected_and_model_untouched(void)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];

    good_tree(&base, links, parent);
    expect_build("the good tree itself", &base, links, parent, 4, MSD_OK);
    bad_cases = 0;
    parent[2] = 3;
    expect_build("parent of link 3 is body 3 (itself)", &base, links, parent, 4,
                 MSD_ERR_TOPOLOGY);
    good_tree(&base, links, parent);
    parent[1] = 3;
    expect_build("parent of link 2 is body 3 (after it)", &base, links, parent, 4,
                 MSD_ERR_TOPOLOGY);
    good_tree(&base, links, parent);
    parent[0] = 1;
    expect_build("parent of link 1 is body 1", &base, links, parent, 4, MSD_ERR_TOPOLOGY);
    good_tree(&base, links, parent);
    parent[3] = -1;
    expect_build("parent of link 4 is -1", &base, links, parent, 4, MSD_ERR_TOPOLOGY);
    good_tree(&base, links, parent);
    parent[3] = 5;
    expect_build("parent of link 4 is 5 > n", &base, links, parent, 4, MSD_ERR_TOPOLOGY);
    good_tree(&base, links, parent);
    parent[2] = 1000;
    expect_build("parent of link 3 is 1000", &base, links, parent, 4, MSD_ERR_TOPOLOGY);

    good_tree(&base, links, parent);
    memset(links[1].axis, 0, sizeof(links[1].axis));
    expect_build("prismatic joint 2 with a zero axis", &base, links, parent, 4, MSD_ERR_AXIS);
    good_tree(&base, links, parent);
    links[1].axis[0] = 1e-12;
    links[1].axis[1] = links[1].axis[2] = 0.0;
    expect_build("prismatic joint 2 with an axis of length 1e-12", &base, links, parent, 4,
                 MSD_ERR_AXIS);

    good_tree(&base, links, parent);
    memset(&links[3].body, 0, sizeof(links[3].body));
    expect_build("massless leaf (link 4: zero mass, zero inertia)", &base, links, parent, 4,
                 MSD_ERR_MASS);
    good_tree(&base, links, parent);
    memset(&links[1].body, 0, sizeof(links[1].body)); /* body 2: parent of body 4 */
    memset(&links[3].body, 0, sizeof(links[3].body));
    expect_build("massless subtree (bodies 2 and 4)", &base, links, parent, 4, MSD_ERR_MASS);

    good_tree(&base, links, parent);
    links[2].type = (msd_joint_type)2;
    expect_build("joint type 2", &base, links, parent, 4, MSD_ERR_OPTION);
    good_tree(&base, links, parent);
    links[0].type = (msd_joint_type)-1;
    expect_build("joint type -1", &base, links, parent, 4, MSD_ERR_OPTION);

    /* joint 1 (massless body) and joint 3 on the same line: joint 1 moves body 3 exactly as
     * joint 3 does, and nothing else: two equal columns of M */
    good_tree(&base, links, parent);
    parent[2] = 1;
    memset(&links[0].body, 0, sizeof(links[0].body));
    for (int k = 0; k < 3; k += 2) {
        memset(links[k].axis, 0, sizeof(links[k].axis));
        links[k].axis[2] = 1.0;
        links[k].type = MSD_JOINT_REVOLUTE;
    }
    memset(links[2].b, 0, sizeof(links[2].b));
    links[2].q[0] = 1.0;
    links[2].q[1] = links[2].q[2] = links[2].q[3] = 0.0;
    parent[1] = 0;
    parent[3] = 0;
    expect_build("massless body 1, revolute 1 and 3 coaxial at one point", &base, links, parent,
                 4, MSD_ERR_SINGULAR);
    /* the same with two parallel slides */
    links[0].type = MSD_JOINT_PRISMATIC;
    links[2].type = MSD_JOINT_PRISMATIC;
    expect_build("massless body 1, prismatic 1 and 3 parallel", &base, links, parent, 4,
                 MSD_ERR_SINGULAR);

    /* a tree keeps its topology on rebuild: another n is MSD_ERR_TOPOLOGY */
    good_tree(&base, links, parent);
    static msd_model m, copy;
    CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, 4), MSD_OK);
    copy = m;
    const msd_status got = msd_model_rebuild(&m, &base, links, 3);
    CHECK_STATUS(got, MSD_ERR_TOPOLOGY);
    CHECK(memcmp(&m, &copy, sizeof(m)) == 0);
    printf("    %-58s %s\n", "msd_model_rebuild of the tree with n = 3", msd_status_name(got));
    printf("  %d bad-input cases (and the good tree), each against a model left bit for bit "
           "untouched\n",
           bad_cases);
}

int main(void)
{
    RUN(chains_of_revolute_joints_agree_with_oracle);
    RUN(chains_with_gimbal_frames_agree_with_oracle);
    RUN(trees_and_prismatic_joints_agree_with_oracle);
    RUN(single_kind_trees_agree_with_oracle);
    RUN(tree_conserves_momentum_and_energy);
    RUN(tree_trajectory_matches_oracle);
    RUN(tree_rk4_order_is_four);
    RUN(prismatic_slider_on_spinning_base_closed_form);
    RUN(bad_tree_input_is_rejected_and_model_untouched);
    return TU_RESULT();
}
