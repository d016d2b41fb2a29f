/* tree_peer.c - msd_derivatives against MuJoCo's mj_forward on trees, in the same run (built
 * only when MuJoCo is found at configure time, as msd_vs_mujoco). The 16-body trees of
 * bench/tree_models.h (3 branches; the spacecraft of issue 14, 5 branches), random or aligned
 * axes, are written as MJCF: a free joint on the base, nested bodies with hinge and slide
 * joints, full inertias (the massless gimbal frame: zero mass and inertia in msd, 1e-12 in
 * MuJoCo, which rejects a moving body without mass: write_inertial); contact,
 * constraints, passive forces and gravity disabled. Before timing, the two are checked to be
 * one system: the mass matrices (MuJoCo's free-joint velocity, world-frame linear and
 * body-frame angular, mapped onto msd's base-frame V) and the accelerations (MuJoCo's qacc
 * against msd's dV/dt, the central difference of msd_rates_get along msd_derivatives' state
 * derivative, Richardson-extrapolated: exact to ~1e-12, for each rate method). Then both rate
 * methods and mj_forward are timed in interleaved blocks.
 *
 *   msd_vs_mujoco_tree [--csv] [--calls K]
 */
#define _POSIX_C_SOURCE 199309L
#include "msd.h"
#include "test_models.h"
#include "tree_models.h"
#include "bench_util.h"

#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the MJCF of an msd tree ---- */

static void write_inertial(FILE *f, const msd_body *b, int indent)
{
    if (b->mass == 0.0) {
        /* A massless gimbal frame (msd: mass and inertia exactly zero). MuJoCo 2.2.2 rejects a
         * moving body whose mass or inertia is below mjMINVAL = 1e-15 ("mass and inertia of
         * moving bodies must be larger than mjMINVAL"), so it gets 1e-12 kg and 1e-12 kg m^2:
         * 1e-12 of the lightest body of these models, far below the comparison's tolerances. */
        fprintf(f, "%*s<inertial pos=\"0 0 0\" mass=\"1e-12\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n",
                indent, "");
        return;
    }
    fprintf(f, "%*s<inertial pos=\"%.17g %.17g %.17g\" mass=\"%.17g\" "
               "fullinertia=\"%.17g %.17g %.17g %.17g %.17g %.17g\"/>\n",
            indent, "", b->com[0], b->com[1], b->com[2], b->mass, b->inertia[0][0],
            b->inertia[1][1], b->inertia[2][2], b->inertia[0][1], b->inertia[0][2],
            b->inertia[1][2]);
}

/* Body k (1..n) and its subtree, nested (benchmark code: recursion is fine here). */
static void write_subtree(FILE *f, const msd_model *m, int k, int indent)
{
    const msd_link *l = &m->link[k - 1];
    fprintf(f, "%*s<body name=\"b%d\" pos=\"%.17g %.17g %.17g\" quat=\"%.17g %.17g %.17g %.17g\">\n",
            indent, "", k, l->b[0], l->b[1], l->b[2], l->q[0], l->q[1], l->q[2], l->q[3]);
    fprintf(f, "%*s<joint name=\"j%d\" type=\"%s\" axis=\"%.17g %.17g %.17g\"/>\n", indent + 2,
            "", k, l->type == MSD_JOINT_PRISMATIC ? "slide" : "hinge", l->axis[0], l->axis[1],
            l->axis[2]);
    write_inertial(f, &l->body, indent + 2);
    for (int c = k + 1; c <= m->n; ++c) {
        if (m->parent[c] == k) {
            write_subtree(f, m, c, indent + 2);
        }
    }
    fprintf(f, "%*s</body>\n", indent, "");
}

static int write_mjcf(const msd_model *m, const char *path)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return 0;
    }
    fprintf(f, "<mujoco>\n  <option gravity=\"0 0 0\" timestep=\"0.001\"/>\n  <worldbody>\n"
               "    <body name=\"b0\">\n      <freejoint/>\n");
    write_inertial(f, &m->base, 6);
    for (int c = 1; c <= m->n; ++c) {
        if (m->parent[c] == 0) {
            write_subtree(f, m, c, 6);
        }
    }
    fprintf(f, "    </body>\n  </worldbody>\n</mujoco>\n");
    return fclose(f) == 0;
}

/* MuJoCo's dof of msd's joint k (1..n): its joint named "j<k>" (MuJoCo numbers bodies depth
 * first, msd in the order given; the two agree for these trees, but look it up). */
static int mj_dof_of(const mjModel *mm, int k)
{
    char name[16];
    snprintf(name, sizeof(name), "j%d", k);
    const int j = mj_name2id(mm, mjOBJ_JOINT, name);
    return j < 0 ? -1 : mm->jnt_dofadr[j];
}

/* ---- one system: mass matrices and accelerations ---- */

typedef struct agreement {
    double mass_matrix;      /* max |M_msd - T^T M_mj T| / max |M_msd| */
    double qacc[2];          /* max |qacc_msd - qacc_mj| / max |qacc_mj|, Cholesky, articulated */
    double methods;          /* max |Vdot_chol - Vdot_artic| / max |Vdot| */
} agreement;

/* msd's generalised coordinates (V order: v_0, w_0, thetadot) to MuJoCo's dof index. */
static void dof_map(const msd_model *m, const mjModel *mm, int *map)
{
    for (int i = 0; i < 6; ++i) {
        map[i] = i;
    }
    for (int k = 1; k <= m->n; ++k) {
        map[5 + k] = mj_dof_of(mm, k);
    }
}

static double compare_mass_matrix(const msd_model *m, const msd_state *s, const mjModel *mm,
                                  mjData *d, const int *map)
{
    const int nv = mm->nv;
    double *Mj = malloc(sizeof(double) * (size_t)(nv * nv));
    double *Mm = malloc(sizeof(double) * (size_t)(nv * nv));
    mj_fullM(mm, Mj, d->qM);
    msd_mass_matrix(m, s, NULL, Mm);
    double R[3][3];
    tu_quat_matrix(s->q_base, R);
    /* qvel = T V: qvel[map[i]] = sum_j T_ij V_j with T = diag(R, 1, ..., 1) */
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < nv * nv; ++i) {
        scale = fmax(scale, fabs(Mm[i]));
    }
    for (int i = 0; i < nv; ++i) {
        for (int j = 0; j < nv; ++j) {
            double acc = 0.0;
            for (int a = 0; a < nv; ++a) {
                const double Tai = (i < 3 && a < 3) ? R[a][i] : (a == i ? 1.0 : 0.0);
                if (Tai == 0.0) {
                    continue;
                }
                for (int b = 0; b < nv; ++b) {
                    const double Tbj = (j < 3 && b < 3) ? R[b][j] : (b == j ? 1.0 : 0.0);
                    acc += Tai * Mj[map[a] * nv + map[b]] * Tbj;
                }
            }
            worst = fmax(worst, fabs(acc - Mm[i * nv + j]) / scale);
        }
    }
    free(Mj);
    free(Mm);
    return worst;
}

/* V of the state s + h ds (PAPER form: every field's rate is the derivative of its
 * components; the attitude moves off unit norm by O(h^2 |w|^2) only). */
static void rates_along(const msd_model *m, const msd_state *s, const msd_state *ds, double h,
                        double *V)
{
    msd_state x = *s;
    for (int i = 0; i < 3; ++i) {
        x.P0[i] += h * ds->P0[i];
        x.H0[i] += h * ds->H0[i];
        x.r_inertial[i] += h * ds->r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        x.q_base[i] += h * ds->q_base[i];
    }
    for (int k = 0; k < m->n; ++k) {
        x.Ha[k] += h * ds->Ha[k];
        x.theta[k] += h * ds->theta[k];
    }
    msd_rates v;
    static msd_work w;
    if (msd_rates_get(m, &x, &w, &v) != MSD_OK) {
        fprintf(stderr, "msd_vs_mujoco_tree: msd_rates_get failed\n");
        exit(1);
    }
    memcpy(&V[0], v.v_base, sizeof(double) * 3);
    memcpy(&V[3], v.w_base, sizeof(double) * 3);
    memcpy(&V[6], v.thetadot, sizeof(double) * (size_t)m->n);
}

/* dV/dt = the directional derivative of V(state) along the state derivative: central
 * differences at h and h/2, Richardson-extrapolated (error O(h^4)). */
static void rates_derivative(const msd_model *m, const msd_state *s, const msd_state *ds,
                             double *Vdot)
{
    const double h = 1e-3;
    double a[MSD_MAX_DOF], b[MSD_MAX_DOF], c[MSD_MAX_DOF], e[MSD_MAX_DOF];
    rates_along(m, s, ds, h, a);
    rates_along(m, s, ds, -h, b);
    rates_along(m, s, ds, h / 2, c);
    rates_along(m, s, ds, -h / 2, e);
    for (int i = 0; i < 6 + m->n; ++i) {
        const double d1 = (a[i] - b[i]) / (2 * h), d2 = (c[i] - e[i]) / h;
        Vdot[i] = (4 * d2 - d1) / 3;
    }
}

static agreement check_one_system(msd_model *m, const msd_state *s, const msd_loads *ld,
                                  const mjModel *mm, mjData *d)
{
    agreement g = {0};
    int map[MSD_MAX_DOF];
    dof_map(m, mm, map);
    g.mass_matrix = compare_mass_matrix(m, s, mm, d, map);
    msd_rates v;
    static msd_work w;
    msd_rates_get(m, s, &w, &v);
    double R[3][3];
    tu_quat_matrix(s->q_base, R);
    double Vdot[2][MSD_MAX_DOF];
    const msd_rates_method methods[2] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED};
    const msd_rates_method kept = m->rates_method;
    double scale = 0.0;
    for (int i = 0; i < mm->nv; ++i) {
        scale = fmax(scale, fabs(d->qacc[i]));
    }
    for (int meth = 0; meth < 2; ++meth) {
        msd_model_set_rates_method(m, methods[meth]);
        msd_state ds;
        if (msd_derivatives(m, s, ld, &w, &ds) != MSD_OK) {
            fprintf(stderr, "msd_vs_mujoco_tree: msd_derivatives failed\n");
            exit(1);
        }
        rates_derivative(m, s, &ds, Vdot[meth]);
        /* MuJoCo's free-joint linear velocity is R v_0 (inertial components): its rate is
         * R (dv_0/dt + w_0 x v_0); the angular one is w_0 itself (body frame). */
        const double *vd = Vdot[meth], *v0 = v.v_base, *w0 = v.w_base;
        const double a_lin[3] = {vd[0] + w0[1] * v0[2] - w0[2] * v0[1],
                                 vd[1] + w0[2] * v0[0] - w0[0] * v0[2],
                                 vd[2] + w0[0] * v0[1] - w0[1] * v0[0]};
        double qacc[MSD_MAX_DOF];
        for (int i = 0; i < 3; ++i) {
            qacc[i] = R[i][0] * a_lin[0] + R[i][1] * a_lin[1] + R[i][2] * a_lin[2];
            qacc[3 + i] = vd[3 + i];
        }
        for (int i = 6; i < mm->nv; ++i) {
            qacc[i] = vd[i];
        }
        for (int i = 0; i < mm->nv; ++i) {
            g.qacc[meth] = fmax(g.qacc[meth], fabs(qacc[i] - d->qacc[map[i]]) / scale);
        }
    }
    double vscale = 0.0;
    for (int i = 0; i < mm->nv; ++i) {
        vscale = fmax(vscale, fabs(Vdot[0][i]));
    }
    for (int i = 0; i < mm->nv; ++i) {
        g.methods = fmax(g.methods, fabs(Vdot[0][i] - Vdot[1][i]) / vscale);
    }
    msd_model_set_rates_method(m, kept);
    return g;
}

/* ---- timing ---- */

typedef struct timing {
    double chol, artic, mj;        /* medians of the per-block means, ns per call */
    double chol_ratio, artic_ratio; /* medians of the per-block ratios to mj_forward */
} timing;

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof(double), cmp_double);
    return x[n / 2];
}

/* Blocks of Cholesky, articulated and MuJoCo calls in turn, so all three see the same
 * machine state. */
static timing time_three(msd_model *m, const msd_state *s, const msd_loads *ld, msd_work *w,
                         const mjModel *mm, mjData *d, int blocks)
{
    enum { PER_BLOCK = 64 };
    double *tc = malloc(sizeof(double) * (size_t)blocks * 5);
    double *ta = tc + blocks, *tm = ta + blocks, *rc = tm + blocks, *ra = rc + blocks;
    msd_state ds;
    for (int i = 0; i < blocks; ++i) {
        msd_model_set_rates_method(m, MSD_RATES_CHOLESKY);
        const double t0 = now_ns();
        for (int k = 0; k < PER_BLOCK; ++k) {
            msd_derivatives(m, s, ld, w, &ds);
        }
        const double t1 = now_ns();
        msd_model_set_rates_method(m, MSD_RATES_ARTICULATED);
        const double t2 = now_ns();
        for (int k = 0; k < PER_BLOCK; ++k) {
            msd_derivatives(m, s, ld, w, &ds);
        }
        const double t3 = now_ns();
        for (int k = 0; k < PER_BLOCK; ++k) {
            mj_forward(mm, d);
        }
        const double t4 = now_ns();
        tc[i] = (t1 - t0) / PER_BLOCK;
        ta[i] = (t3 - t2) / PER_BLOCK;
        tm[i] = (t4 - t3) / PER_BLOCK;
        rc[i] = tc[i] / tm[i];
        ra[i] = ta[i] / tm[i];
    }
    timing t = {median(tc, blocks), median(ta, blocks), median(tm, blocks), median(rc, blocks),
                median(ra, blocks)};
    free(tc);
    return t;
}

/* MuJoCo's model of the msd model and its data at the msd state, with msd's joint loads
 * (0.1 k on joint k) as applied generalised forces; mj_forward done. NULL on failure. */
static mjModel *mujoco_twin(const msd_model *m, const msd_state *s, msd_loads *ld, mjData **dp)
{
    const char *path = "/tmp/msd_vs_mujoco_tree.xml";
    if (!write_mjcf(m, path)) {
        return NULL;
    }
    char err[1000] = "";
    mjModel *mm = mj_loadXML(path, NULL, err, (int)sizeof(err));
    remove(path);
    if (mm == NULL) {
        fprintf(stderr, "msd_vs_mujoco_tree: MuJoCo: %s\n", err);
        return NULL;
    }
    mm->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_GRAVITY |
                            mjDSBL_EQUALITY | mjDSBL_LIMIT | mjDSBL_FRICTIONLOSS;
    mjData *d = mj_makeData(mm);
    msd_rates v;
    msd_rates_get(m, s, NULL, &v);
    double R[3][3];
    tu_quat_matrix(s->q_base, R);
    for (int i = 0; i < 3; ++i) {
        d->qpos[i] = s->r_inertial[i];
        d->qvel[i] = R[i][0] * v.v_base[0] + R[i][1] * v.v_base[1] + R[i][2] * v.v_base[2];
        d->qvel[3 + i] = v.w_base[i];
    }
    for (int i = 0; i < 4; ++i) {
        d->qpos[3 + i] = s->q_base[i];
    }
    msd_loads_zero(ld);
    for (int k = 1; k <= m->n; ++k) {
        char name[16];
        snprintf(name, sizeof(name), "j%d", k);
        const int j = mj_name2id(mm, mjOBJ_JOINT, name);
        d->qpos[mm->jnt_qposadr[j]] = s->theta[k - 1];
        d->qvel[mm->jnt_dofadr[j]] = v.thetadot[k - 1];
        ld->u[k - 1] = 0.1 * k;
        d->qfrc_applied[mm->jnt_dofadr[j]] = ld->u[k - 1];
    }
    mj_forward(mm, d);
    *dp = d;
    return mm;
}

/* The check again on the same tree and state with every inertia made diagonal (its diagonal
 * kept: still physical): MuJoCo then has no principal axes to find, so what remains of the
 * difference is round-off (and the 1e-12 gimbal frame). */
static agreement check_diagonal(const msd_model *m, const msd_state *s)
{
    static msd_model m2;
    static msd_state s2;
    msd_body base = m->base;
    msd_link links[MSD_MAX_LINKS];
    memcpy(links, m->link, sizeof(msd_link) * (size_t)m->n);
    for (int b = 0; b <= m->n; ++b) {
        msd_body *x = b == 0 ? &base : &links[b - 1].body;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                x->inertia[i][j] = i == j ? x->inertia[i][j] : 0.0;
            }
        }
    }
    msd_rates v;
    msd_rates_get(m, s, NULL, &v);
    agreement g = {-1.0, {-1.0, -1.0}, -1.0}; /* -1: the check could not be made */
    if (msd_model_build_tree(&m2, &base, links, &m->parent[1], m->n) != MSD_OK ||
        msd_state_set(&m2, s->r_inertial, s->q_base, s->theta, &v, 0.0, &s2) != MSD_OK) {
        return g;
    }
    msd_loads ld;
    mjData *d = NULL;
    mjModel *mm = mujoco_twin(&m2, &s2, &ld, &d);
    if (mm == NULL) {
        return g;
    }
    g = check_one_system(&m2, &s2, &ld, mm, d);
    mj_deleteData(d);
    mj_deleteModel(mm);
    return g;
}

int main(int argc, char **argv)
{
    int csv = 0, blocks = 300;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            blocks = atoi(argv[++i]) / 64;
        } else {
            fprintf(stderr, "usage: msd_vs_mujoco_tree [--csv] [--calls K]\n");
            return 2;
        }
    }
    if (blocks < 5) {
        blocks = 5;
    }
    if (csv) {
        printf("tree,axes,bodies,depth,cholesky_ns,articulated_ns,mujoco_ns,cholesky_ratio,"
               "articulated_ratio,mass_matrix_rel_diff,qacc_rel_diff_cholesky,"
               "qacc_rel_diff_articulated,methods_rel_diff,diag_mass_matrix_rel_diff,"
               "diag_qacc_rel_diff_cholesky,diag_qacc_rel_diff_articulated\n");
    } else {
        printf("msd_derivatives (both rate methods) vs MuJoCo %s mj_forward on trees, median ns "
               "per call, same run;\n"
               "dM = |M_msd - M_mj|/|M|, dqacc = |qacc_msd - qacc_mj|/|qacc| (Cholesky, "
               "articulated), c-a = |Vdot_chol - Vdot_artic|/|Vdot|;\n"
               "the same with every inertia diagonal (no principal axes for MuJoCo to find)\n"
               "tree       axes    bodies depth   chol  artic mujoco  chol/mj artic/mj | "
               "dM      dqacc(c) dqacc(a) c-a     | diagonal: dM dqacc(c) dqacc(a)\n",
               mj_versionString());
    }
    static msd_model m;
    static msd_state s;
    static msd_work w;
    const bt_tree *trees[2] = {&BT_TREE3, &BT_SPACECRAFT};
    for (int t = 0; t < 2; ++t) {
        for (int axes = 0; axes < 2; ++axes) {
            const bt_tree *tr = trees[t];
            tu_rng r = {(uint64_t)(7000 + 101 * t + axes)};
            const int kind = axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED;
            msd_loads ld;
            mjData *d = NULL;
            mjModel *mm = NULL;
            if (!bt_random_system(&r, tr, kind, 0.3, &m, &s) ||
                (mm = mujoco_twin(&m, &s, &ld, &d)) == NULL) {
                fprintf(stderr, "msd_vs_mujoco_tree: cannot build the %s tree\n", tr->name);
                return 1;
            }
            const agreement g = check_one_system(&m, &s, &ld, mm, d);
            const agreement gd = check_diagonal(&m, &s);
            time_three(&m, &s, &ld, &w, mm, d, blocks / 4 + 1); /* warm up */
            const timing p = time_three(&m, &s, &ld, &w, mm, d, blocks);
            const char *name = axes == 0 ? "random" : "aligned";
            if (csv) {
                printf("%s,%s,%d,%d,%.1f,%.1f,%.1f,%.3f,%.3f,%.2e,%.2e,%.2e,%.2e,%.2e,%.2e,%.2e\n",
                       tr->name, name, tr->n + 1, bt_depth(tr), p.chol, p.artic, p.mj,
                       p.chol_ratio, p.artic_ratio, g.mass_matrix, g.qacc[0], g.qacc[1],
                       g.methods, gd.mass_matrix, gd.qacc[0], gd.qacc[1]);
            } else {
                printf("%-10s %-7s %6d %5d %6.0f %6.0f %6.0f %8.3f %8.3f | %.1e %.1e  %.1e  "
                       "%.1e | %.1e %.1e %.1e\n",
                       tr->name, name, tr->n + 1, bt_depth(tr), p.chol, p.artic, p.mj,
                       p.chol_ratio, p.artic_ratio, g.mass_matrix, g.qacc[0], g.qacc[1],
                       g.methods, gd.mass_matrix, gd.qacc[0], gd.qacc[1]);
            }
            fflush(stdout);
            mj_deleteData(d);
            mj_deleteModel(mm);
        }
    }
    return 0;
}
