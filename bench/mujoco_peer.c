/* mujoco_peer.c - msd_derivatives against MuJoCo's mj_forward on the same model and state, in
 * the same run (built only when MuJoCo is found at configure time; never a dependency of the
 * library). The model is written as MJCF: a free joint on the base, hinges down the chain,
 * full inertias; contacts, constraints, passive forces and gravity disabled. The mass matrices
 * of the two are compared first (after mapping MuJoCo's free-joint velocity, world-frame
 * linear and body-frame angular, onto msd's base-frame V), so the timing is of one system.
 *
 *   msd_vs_mujoco [--csv] [--calls K]
 */
#define _POSIX_C_SOURCE 199309L
#include "msd.h"
#include "test_models.h"
#include "bench_util.h"

#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void write_inertial(FILE *f, const msd_body *b, int indent)
{
    fprintf(f, "%*s<inertial pos=\"%.17g %.17g %.17g\" mass=\"%.17g\" "
               "fullinertia=\"%.17g %.17g %.17g %.17g %.17g %.17g\"/>\n",
            indent, "", b->com[0], b->com[1], b->com[2], b->mass, b->inertia[0][0],
            b->inertia[1][1], b->inertia[2][2], b->inertia[0][1], b->inertia[0][2],
            b->inertia[1][2]);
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
    for (int k = 0; k < m->n; ++k) {
        const msd_link *l = &m->link[k];
        const int ind = 6 + 2 * k;
        fprintf(f, "%*s<body name=\"b%d\" pos=\"%.17g %.17g %.17g\" quat=\"%.17g %.17g %.17g %.17g\">\n",
                ind, "", k + 1, l->b[0], l->b[1], l->b[2], l->q[0], l->q[1], l->q[2], l->q[3]);
        fprintf(f, "%*s<joint type=\"hinge\" axis=\"%.17g %.17g %.17g\"/>\n", ind + 2, "",
                l->axis[0], l->axis[1], l->axis[2]);
        write_inertial(f, &l->body, ind + 2);
    }
    for (int k = m->n - 1; k >= 0; --k) {
        fprintf(f, "%*s</body>\n", 6 + 2 * k, "");
    }
    fprintf(f, "    </body>\n  </worldbody>\n</mujoco>\n");
    return fclose(f) == 0;
}

/* Max relative difference of the mass matrices, MuJoCo's mapped to msd's coordinates:
 * qvel = T V with qvel_lin = R v_base, so M_msd = T^T M_mj T. */
static double compare_mass_matrix(const msd_model *m, const msd_state *s, const mjModel *mm,
                                  mjData *d)
{
    const int nv = mm->nv;
    double *Mj = malloc(sizeof(double) * (size_t)(nv * nv));
    double *Mm = malloc(sizeof(double) * (size_t)(nv * nv));
    double *T = calloc((size_t)(nv * nv), sizeof(double));
    mj_fullM(mm, Mj, d->qM);
    msd_mass_matrix(m, s, NULL, Mm);
    double R[3][3];
    tu_quat_matrix(s->q_base, R);
    for (int i = 0; i < nv; ++i) {
        T[i * nv + i] = 1.0;
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            T[i * nv + j] = R[i][j];
        }
    }
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < nv * nv; ++i) {
        scale = fmax(scale, fabs(Mm[i]));
    }
    for (int i = 0; i < nv; ++i) {
        for (int j = 0; j < nv; ++j) {
            double acc = 0.0;
            for (int a = 0; a < nv; ++a) {
                for (int b = 0; b < nv; ++b) {
                    acc += T[a * nv + i] * Mj[a * nv + b] * T[b * nv + j];
                }
            }
            worst = fmax(worst, fabs(acc - Mm[i * nv + j]) / scale);
        }
    }
    free(Mj);
    free(Mm);
    free(T);
    return worst;
}

typedef struct pair {
    double msd, mj, ratio;
} pair;

/* Alternate blocks of msd and MuJoCo calls so both see the same machine state; medians of the
 * per-call times and the median of the per-block ratios. */
static pair time_pair(const msd_model *m, const msd_state *s, const msd_loads *ld,
                      msd_work *w, const mjModel *mm, mjData *d, int blocks)
{
    enum { PER_BLOCK = 64 };
    double *a = malloc(sizeof(double) * (size_t)blocks);
    double *b = malloc(sizeof(double) * (size_t)blocks);
    double *r = malloc(sizeof(double) * (size_t)blocks);
    msd_state ds;
    for (int i = 0; i < blocks; ++i) {
        double t0 = now_ns();
        for (int k = 0; k < PER_BLOCK; ++k) {
            msd_derivatives(m, s, ld, w, &ds);
        }
        double t1 = now_ns();
        for (int k = 0; k < PER_BLOCK; ++k) {
            mj_forward(mm, d);
        }
        double t2 = now_ns();
        a[i] = (t1 - t0) / PER_BLOCK;
        b[i] = (t2 - t1) / PER_BLOCK;
        r[i] = a[i] / b[i];
    }
    qsort(a, (size_t)blocks, sizeof(double), cmp_double);
    qsort(b, (size_t)blocks, sizeof(double), cmp_double);
    qsort(r, (size_t)blocks, sizeof(double), cmp_double);
    pair p = {a[blocks / 2], b[blocks / 2], r[blocks / 2]};
    free(a);
    free(b);
    free(r);
    return p;
}

int main(int argc, char **argv)
{
    int csv = 0, blocks = 200;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--csv") == 0) {
            csv = 1;
        } else if (strcmp(argv[i], "--calls") == 0 && i + 1 < argc) {
            blocks = atoi(argv[++i]) / 64;
        } else {
            fprintf(stderr, "usage: msd_vs_mujoco [--csv] [--calls K]\n");
            return 2;
        }
    }
    if (blocks < 5) {
        blocks = 5;
    }
    printf(csv ? "n,axes,msd_ns,mujoco_ns,ratio,mass_matrix_rel_diff\n"
               : "msd_derivatives vs MuJoCo %s mj_forward, median ns per call, same run\n"
                 "  N axes       msd   mujoco  msd/mujoco  |M_msd - M_mujoco|/|M|\n",
           csv ? "" : mj_versionString());
    const char *path = "/tmp/msd_vs_mujoco.xml";
    static msd_model m;
    static msd_state s;
    static msd_work w;
    for (int n = 1; n <= MSD_MAX_LINKS; ++n) {
        for (int axes = 0; axes < 2; ++axes) {
            tu_rng r = {(uint64_t)(1000 + 37 * n + axes)};
            const int kind = axes == 0 ? TU_AXES_RANDOM : TU_AXES_ALIGNED;
            if (!tu_random_system(&r, n, kind, 0.3, &m, &s) || !write_mjcf(&m, path)) {
                fprintf(stderr, "msd_vs_mujoco: cannot build model n = %d\n", n);
                return 1;
            }
            char err[1000] = "";
            mjModel *mm = mj_loadXML(path, NULL, err, (int)sizeof(err));
            if (mm == NULL) {
                fprintf(stderr, "msd_vs_mujoco: MuJoCo: %s\n", err);
                return 1;
            }
            mm->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_PASSIVE |
                                    mjDSBL_GRAVITY | mjDSBL_EQUALITY | mjDSBL_LIMIT |
                                    mjDSBL_FRICTIONLOSS;
            mjData *d = mj_makeData(mm);
            msd_rates v;
            msd_rates_get(&m, &s, &w, &v);
            double R[3][3];
            tu_quat_matrix(s.q_base, R);
            for (int i = 0; i < 3; ++i) {
                d->qpos[i] = s.r_inertial[i];
                d->qvel[i] = R[i][0] * v.v_base[0] + R[i][1] * v.v_base[1] + R[i][2] * v.v_base[2];
                d->qvel[3 + i] = v.w_base[i];
            }
            for (int i = 0; i < 4; ++i) {
                d->qpos[3 + i] = s.q_base[i];
            }
            msd_loads ld;
            msd_loads_zero(&ld);
            for (int k = 0; k < n; ++k) {
                d->qpos[7 + k] = s.theta[k];
                d->qvel[6 + k] = v.thetadot[k];
                ld.u[k] = 0.1 * (k + 1);
                d->qfrc_applied[6 + k] = ld.u[k];
            }
            mj_forward(mm, d);
            const double dM = compare_mass_matrix(&m, &s, mm, d);
            time_pair(&m, &s, &ld, &w, mm, d, blocks / 4 + 1); /* warm up */
            const pair p = time_pair(&m, &s, &ld, &w, mm, d, blocks);
            const char *name = axes == 0 ? "random" : "aligned";
            if (csv) {
                printf("%d,%s,%.1f,%.1f,%.3f,%.2e\n", n, name, p.msd, p.mj, p.ratio, dM);
            } else {
                printf("%3d %-6s %7.0f %8.0f %10.3f   %.1e\n", n, name, p.msd, p.mj, p.ratio, dM);
            }
            fflush(stdout);
            mj_deleteData(d);
            mj_deleteModel(mm);
        }
    }
    remove(path);
    return 0;
}
