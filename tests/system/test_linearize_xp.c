/* test_linearize_xp.c - A = df/dx and B = df/du of msd_linearize_by, in closed form and by
 * differences, against an independent
 * evaluation: the extended-precision reference of tests/oracle_xp/ (long double, the model as
 * given, no code shared with src/) gives f(x, u) from the balance laws, and eighth-order
 * central differences of it in long double give its Jacobians to about 1e-16 (truncation
 * h^8, round-off 1e-19 / h). Chains and trees with prismatic joints, springs and dampers,
 * joint torques and external loads on several bodies, in the PAPER form without wheels or a
 * uniform field (what the reference models). The worst differences are printed; the test
 * holds the closed form to 1e-12 of each matrix's largest entry (measured 2e-14) and the
 * differences to their round-off (measured: up to 1.1e-9 of B's largest entry, the unit
 * coefficients of the joint torques differenced against momentum rates of 1e4 and more; 3.2e-11
 * of A's).
 * Where long double has fewer than 64 bits at run time (valgrind), the differences are printed
 * and not enforced. */
#include "msd_linearize.h"
#include "test_util.h"
#include "xp_ref.h"

#include <float.h>
#include <string.h>

#define TOL_EXACT 1e-12     /* the closed form, relative to each matrix's largest entry */
#define TOL_DIFFERENCE 1e-8 /* the differences */
#define TOL_DIFFERENCE_A 3e-10 /* the differences' A (measured 3.2e-11) */

/* long double has 64 bits at run time (valgrind emulates the x87 in double precision) */
static int extended_precision(void)
{
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    return LDBL_MANT_DIG >= 64 && one + tiny != one;
}

/* A state of the reference: x in msd_linearize.h's order, theta separately as doubles (the
 * reference takes its angles as doubles; they move by exact multiples of a power of two). */
typedef struct ref_point {
    xl x[MSD_LIN_MAX_X];
    double theta[MSD_MAX_LINKS];
    msd_loads loads;
} ref_point;

/* f at a stage: the angles theta0 (doubles) + dth (long double; the reference's springs read
 * the double angles, so the step cases have none), the rest in x as ref_f's. */
static void ref_f_stage(const xp_model *m, const double *theta0, const xl *dth, const xl *x,
                        const msd_loads *loads, xl *f)
{
    const int n = m->n, dof = 6 + n;
    static xp_frames fr;
    xp_frames_compute(m, theta0, 1.0L, dth, &fr);
    xl M[XP_MAX_DOF * XP_MAX_DOF], V[XP_MAX_DOF], pdot[XP_MAX_DOF];
    xp_mass_matrix(m, &fr, M);
    CHECK(xp_cholesky(M, dof) == 0);
    for (int i = 0; i < dof; ++i) {
        V[i] = x[i];
    }
    xp_chol_solve(M, dof, V);
    xp_momentum_rate(m, &fr, theta0, V, loads, pdot);
    for (int i = 0; i < dof; ++i) {
        f[i] = pdot[i];
    }
    const xl *q = &x[9 + n];
    xl R[3][3];
    xp_quat_matrix(q, R);
    for (int i = 0; i < 3; ++i) {
        f[6 + n + i] = R[i][0] * V[0] + R[i][1] * V[1] + R[i][2] * V[2];
    }
    const xl *w = &V[3];
    f[9 + n] = -0.5L * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
    f[10 + n] = 0.5L * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
    f[11 + n] = 0.5L * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
    f[12 + n] = 0.5L * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
    for (int k = 0; k < n; ++k) {
        f[13 + n + k] = V[6 + k];
    }
}

/* f(x, u) of the reference in msd_linearize.h's order: V = M^-1 p, dp/dt from the balance
 * laws, dr/dt = R(q / |q|) v_0, dq/dt = 1/2 q (x) [0; w_0], dtheta/dt = thetadot (the stage
 * function at the point's own angles). */
static void ref_f(const xp_model *m, const ref_point *pt, xl *f)
{
    static const xl none[MSD_MAX_LINKS] = {0.0L};
    ref_f_stage(m, pt->theta, none, pt->x, &pt->loads, f);
}

/* Move variable j of z = (x, u) by s h: x entries in long double, theta and u as doubles (the
 * offsets are exact: theta and u are multiples of 2^-30, h a power of two). */
static void move(const xp_model *m, ref_point *pt, int j, xl offset)
{
    const int n = m->n, nx = 13 + 2 * n;
    if (j < 13 + n) {
        pt->x[j] += offset;
    } else if (j < nx) {
        pt->theta[j - 13 - n] += (double)offset;
    } else {
        const int i = j - nx;
        double *u = i < n       ? &pt->loads.u[i]
                    : i < n + 3 ? &pt->loads.force[0][i - n]
                                : &pt->loads.moment[0][i - n - 3];
        *u += (double)offset;
    }
}

/* Column j of the reference's [A B] by eighth-order central differences. */
static void ref_column_h(const xp_model *m, const ref_point *p0, int j, xl h, xl *col)
{
    static const xl c[4] = {672.0L, -168.0L, 32.0L, -3.0L};
    const int nx = 13 + 2 * m->n;
    xl fp[MSD_LIN_MAX_X], fm[MSD_LIN_MAX_X];
    for (int i = 0; i < nx; ++i) {
        col[i] = 0.0L;
    }
    for (int k = 1; k <= 4; ++k) {
        ref_point a = *p0, b = *p0;
        move(m, &a, j, k * h);
        move(m, &b, j, -k * h);
        ref_f(m, &a, fp);
        ref_f(m, &b, fm);
        for (int i = 0; i < nx; ++i) {
            col[i] += c[k - 1] * (fp[i] - fm[i]);
        }
    }
    for (int i = 0; i < nx; ++i) {
        col[i] /= 840.0L * h;
    }
}

/* The reference's step, 2^-8: its truncation error (h^8) and round-off (1e-19 / h) are both
 * below 1e-15 of the column (the self-check compares it with the step 2^-9). */
static void ref_column(const xp_model *m, const ref_point *p0, int j, xl *col)
{
    ref_column_h(m, p0, j, 0x1p-8L, col);
}

static double round_to(double v, double unit)
{
    return nearbyint(v / unit) * unit;
}

/* A random system: a chain (parents NULL) or a tree with prismatic joints; springs, dampers. */
static void random_case(tu_rng *r, int n, int tree, int springs, double far, msd_model *m,
                        xp_model *xm, ref_point *pt, msd_state *s)
{
    msd_body base;
    msd_link links[MSD_MAX_LINKS];
    int parent[MSD_MAX_LINKS];
    tu_random_model(r, n, TU_AXES_RANDOM, &base, links);
    links[n / 2].b[0] *= far; /* ill-scaled: one link far out */
    for (int k = 1; k <= n; ++k) {
        parent[k - 1] = tree ? (int)(tu_next(r) % (unsigned)k) : k - 1;
        if (tree && tu_next(r) % 3 == 0) {
            links[k - 1].type = MSD_JOINT_PRISMATIC;
        }
        links[k - 1].spring_k = springs ? tu_uniform(r, 0.0, 3.0) : 0.0;
        links[k - 1].spring_theta0 = tu_uniform(r, -0.3, 0.3);
        links[k - 1].damper_c = tu_uniform(r, 0.0, 0.5);
    }
    CHECK_STATUS(msd_model_build_tree(m, &base, links, parent, n), MSD_OK);
    xp_model_from_msd(&base, links, parent, n, xm);
    double pos[3], q[4], theta[MSD_MAX_LINKS];
    for (int i = 0; i < 3; ++i) {
        pos[i] = tu_uniform(r, -5.0, 5.0);
    }
    tu_random_quat(r, q);
    for (int k = 0; k < n; ++k) {
        theta[k] = round_to(tu_uniform(r, -1.5, 1.5), 0x1p-30);
    }
    msd_rates v;
    tu_random_rates(r, n, 0.5, &v);
    CHECK_STATUS(msd_state_set(m, pos, q, theta, &v, 0.0, s), MSD_OK);
    memset(pt, 0, sizeof(*pt));
    msd_loads_zero(&pt->loads);
    for (int k = 0; k < n; ++k) {
        pt->loads.u[k] = round_to(tu_uniform(r, -1.0, 1.0), 0x1p-30);
        pt->theta[k] = s->theta[k];
    }
    for (int i = 0; i < 3; ++i) {
        pt->loads.force[0][i] = round_to(tu_uniform(r, -2.0, 2.0), 0x1p-30);
        pt->loads.moment[0][i] = round_to(tu_uniform(r, -1.0, 1.0), 0x1p-30);
        pt->loads.force[n][i] += tu_uniform(r, -1.0, 1.0);
        pt->loads.moment[n / 2][i] += tu_uniform(r, -0.5, 0.5);
    }
    const double *fields[5] = {s->P0, s->H0, s->Ha, s->r_inertial, s->q_base};
    const int len[5] = {3, 3, n, 3, 4};
    int j = 0;
    for (int f = 0; f < 5; ++f) {
        for (int i = 0; i < len[f]; ++i) {
            pt->x[j++] = fields[f][i];
        }
    }
}

static void linearisation_matches_the_extended_precision_reference(void)
{
    const int extended = extended_precision();
    tu_rng r = {16016};
    static msd_model m;
    static xp_model xm;
    static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double worst[2][2] = {{0.0, 0.0}, {0.0, 0.0}}; /* [method][A, B] */
    static const msd_linearize_method methods[2] = {MSD_LINEARIZE_EXACT, MSD_LINEARIZE_DIFFERENCE};
    static const char *names[2] = {"closed form", "differences"};
    static const double tol[2][2] = {{TOL_EXACT, TOL_EXACT}, {TOL_DIFFERENCE_A, TOL_DIFFERENCE}};
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 1 + (trial * 7) % 16, tree = trial % 2;
        ref_point pt;
        msd_state s;
        random_case(&r, n, tree, 1, 1.0, &m, &xm, &pt, &s);
        int nx, nu;
        CHECK_STATUS(msd_linear_sizes(&m, &nx, &nu), MSD_OK);
        static xl ref[MSD_LIN_MAX_X + MSD_LIN_MAX_U][MSD_LIN_MAX_X];
        xl col2[MSD_LIN_MAX_X];
        double self = 0.0, scale = 0.0;
        for (int j = 0; j < nx + nu; ++j) {
            ref_column(&xm, &pt, j, ref[j]);
            ref_column_h(&xm, &pt, j, 0x1p-9L, col2);
            for (int i = 0; i < nx; ++i) {
                self = fmax(self, (double)fabsl(col2[i] - ref[j][i]));
                scale = fmax(scale, (double)fabsl(ref[j][i]));
            }
        }
        printf("  %s n = %2d (the reference's steps 2^-8 and 2^-9 agree to %.1e of its largest "
               "entry)\n",
               tree ? "tree " : "chain", n, self / scale);
        if (extended) {
            CHECK_MSG(self < 1e-14 * scale, "the reference's differences %.3e apart",
                      self / scale);
        }
        for (int k = 0; k < 2; ++k) {
            CHECK_STATUS(msd_linearize_by(&m, &s, &pt.loads, methods[k], A, B, NULL), MSD_OK);
            double ea = 0.0, sa = 0.0, eb = 0.0, sb = 0.0;
            for (int j = 0; j < nx + nu; ++j) {
                const xl *col = ref[j];
                for (int i = 0; i < nx; ++i) {
                    const double got = j < nx ? A[i * nx + j] : B[i * nu + (j - nx)];
                    const double e = (double)fabsl((xl)got - col[i]);
                    if (j < nx) {
                        ea = fmax(ea, e);
                        sa = fmax(sa, (double)fabsl(col[i]));
                    } else {
                        eb = fmax(eb, e);
                        sb = fmax(sb, (double)fabsl(col[i]));
                    }
                }
            }
            printf("    %-11s A %.2e of %.2e, B %.2e of %.2e\n", names[k], ea, sa, eb, sb);
            worst[k][0] = fmax(worst[k][0], ea / sa);
            worst[k][1] = fmax(worst[k][1], eb / sb);
        }
    }
    for (int k = 0; k < 2; ++k) {
        printf("  %s: worst A %.2e, B %.2e of each matrix's largest entry (held to %.0e, "
               "%.0e)%s\n",
               names[k], worst[k][0], worst[k][1], tol[k][0], tol[k][1],
               extended ? "" : "; not enforced: long double is not extended here");
        if (extended) {
            CHECK_MSG(worst[k][0] < tol[k][0], "%s: A %.3e from the reference", names[k],
                      worst[k][0]);
            CHECK_MSG(worst[k][1] < tol[k][1], "%s: B %.3e from the reference", names[k],
                      worst[k][1]);
        }
    }
}

/* ---- one RK4 step of the reference, for the step Jacobians ---- */

/* x_{k+1} of one RK4 step of dt from z = (x, u) (x's angles as offsets from theta0), its
 * quaternion normalised */
static void ref_step(const xp_model *m, const double *theta0, const xl *z, const msd_loads *l0,
                     double dt, xl *out)
{
    const int n = m->n, nx = 13 + 2 * n;
    msd_loads l = *l0;
    for (int k = 0; k < n; ++k) {
        l.u[k] = (double)z[nx + k];
    }
    for (int i = 0; i < 3; ++i) {
        l.force[0][i] = (double)z[nx + n + i];
        l.moment[0][i] = (double)z[nx + n + 3 + i];
    }
    static const xl c[4] = {0.0L, 0.5L, 0.5L, 1.0L}, b[4] = {1.0L / 6, 1.0L / 3, 1.0L / 3, 1.0L / 6};
    xl k[4][MSD_LIN_MAX_X], y[MSD_LIN_MAX_X];
    for (int s = 0; s < 4; ++s) {
        for (int i = 0; i < nx; ++i) {
            y[i] = z[i] + (s > 0 ? (xl)dt * c[s] * k[s - 1][i] : 0.0L);
        }
        ref_f_stage(m, theta0, &y[13 + n], y, &l, k[s]);
    }
    for (int i = 0; i < nx; ++i) {
        out[i] = z[i] + (xl)dt * (b[0] * k[0][i] + b[1] * k[1][i] + b[2] * k[2][i] +
                                   b[3] * k[3][i]);
    }
    xl *q = &out[9 + n];
    const xl nq = sqrtl(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) {
        q[i] /= nq;
    }
}

/* Phi and Gamma of msd_step_jacobians (RK4), both methods, against eighth-order differences of
 * the reference's RK4 step (the same map, in long double: the chain rule through the stages, the
 * stage Jacobians at stage states off unit norm and the normalisation checked at once). */
static void step_jacobians_match_the_extended_precision_reference(void)
{
    const int extended = extended_precision();
    tu_rng r = {2412};
    static msd_model m;
    static xp_model xm;
    static msd_step_jacobian_work jw;
    static double Phi[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Gam[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    const msd_step_options rk4 = msd_step_options_default();
    double worst[2] = {0.0, 0.0}, noise = 0.0;
    static const msd_linearize_method methods[2] = {MSD_LINEARIZE_EXACT, MSD_LINEARIZE_DIFFERENCE};
    static const char *names[2] = {"closed form", "differences"};
    static const double tol[2] = {TOL_EXACT, TOL_DIFFERENCE};
    for (int trial = 0; trial < 6; ++trial) {
        const int n = 1 + (trial * 5) % 12, tree = trial % 2;
        ref_point pt;
        msd_state s;
        /* no springs: the reference reads them at the double angles, not at a stage's */
        random_case(&r, n, tree, 0, 1.0, &m, &xm, &pt, &s);
        const double dt = 0.05;
        const int nx = 13 + 2 * n, nu = 6 + n;
        xl z[MSD_LIN_MAX_X + MSD_LIN_MAX_U];
        for (int i = 0; i < 13 + n; ++i) {
            z[i] = pt.x[i];
        }
        for (int k = 0; k < n; ++k) {
            z[13 + n + k] = 0.0L;
            z[nx + k] = pt.loads.u[k];
        }
        for (int i = 0; i < 3; ++i) {
            z[nx + n + i] = pt.loads.force[0][i];
            z[nx + n + 3 + i] = pt.loads.moment[0][i];
        }
        static xl ref[2][MSD_LIN_MAX_X + MSD_LIN_MAX_U][MSD_LIN_MAX_X];
        static const xl c[4] = {672.0L, -168.0L, 32.0L, -3.0L};
        for (int pass = 0; pass < 2; ++pass) { /* steps 2^-8, then 2^-9 for the self-check */
            const xl h = pass == 0 ? 0x1p-8L : 0x1p-9L;
            for (int j = 0; j < nx + nu; ++j) {
                xl *col = ref[pass][j];
                for (int i = 0; i < nx; ++i) {
                    col[i] = 0.0L;
                }
                for (int kk = 1; kk <= 4; ++kk) {
                    xl zp[MSD_LIN_MAX_X + MSD_LIN_MAX_U], zm[MSD_LIN_MAX_X + MSD_LIN_MAX_U];
                    xl fp[MSD_LIN_MAX_X], fm[MSD_LIN_MAX_X];
                    memcpy(zp, z, sizeof(zp));
                    memcpy(zm, z, sizeof(zm));
                    zp[j] += kk * h; /* u entries: multiples of 2^-30 plus this, exact */
                    zm[j] -= kk * h;
                    ref_step(&xm, pt.theta, zp, &pt.loads, dt, fp);
                    ref_step(&xm, pt.theta, zm, &pt.loads, dt, fm);
                    for (int i = 0; i < nx; ++i) {
                        col[i] += c[kk - 1] * (fp[i] - fm[i]);
                    }
                }
                for (int i = 0; i < nx; ++i) {
                    col[i] /= 840.0L * h;
                }
            }
        }
        /* the reference's own noise: its two steps' disagreement, per matrix */
        double na = 0.0, nsa = 0.0, nb = 0.0, nsb = 0.0;
        for (int j = 0; j < nx + nu; ++j) {
            for (int i = 0; i < nx; ++i) {
                const double d = (double)fabsl(ref[0][j][i] - ref[1][j][i]);
                const double v = (double)fabsl(ref[0][j][i]);
                if (j < nx) {
                    na = fmax(na, d);
                    nsa = fmax(nsa, v);
                } else {
                    nb = fmax(nb, d);
                    nsb = fmax(nsb, v);
                }
            }
        }
        noise = fmax(noise, fmax(na / nsa, nb / nsb));
        for (int k = 0; k < 2; ++k) {
            CHECK_STATUS(msd_step_jacobians(&m, &s, &pt.loads, dt, &rk4, methods[k], &jw, Phi,
                                            Gam, NULL),
                         MSD_OK);
            double ea = 0.0, sa = 0.0, eb = 0.0, sb = 0.0;
            for (int j = 0; j < nx + nu; ++j) {
                for (int i = 0; i < nx; ++i) {
                    const double got = j < nx ? Phi[i * nx + j] : Gam[i * nu + (j - nx)];
                    const double e = (double)fabsl((xl)got - ref[0][j][i]);
                    if (j < nx) {
                        ea = fmax(ea, e);
                        sa = fmax(sa, (double)fabsl(ref[0][j][i]));
                    } else {
                        eb = fmax(eb, e);
                        sb = fmax(sb, (double)fabsl(ref[0][j][i]));
                    }
                }
            }
            printf("  %s n = %2d, %-11s: Phi %.2e of %.2e, Gamma %.2e of %.2e\n",
                   tree ? "tree " : "chain", n, names[k], ea, sa, eb, sb);
            worst[k] = fmax(worst[k], fmax(ea / sa, eb / sb));
        }
    }
    printf("  the step reference's own noise (its steps 2^-8 and 2^-9): %.2e of the largest "
           "entry\n",
           noise);
    if (extended) {
        CHECK_MSG(noise < TOL_EXACT, "the step reference's steps %.3e apart", noise);
    }
    for (int k = 0; k < 2; ++k) {
        printf("  step Jacobians, %s: worst %.2e of the largest entry (held to %.0e)%s\n",
               names[k], worst[k], tol[k],
               extended ? "" : "; not enforced: long double is not extended here");
        if (extended) {
            CHECK_MSG(worst[k] < tol[k], "%s %.3e from the reference", names[k], worst[k]);
        }
    }
}

/* Ill-scaled chains: one link's offset 1e3 or 1e4 times the others' (a 1 km boom). Both
 * methods lose digits alike (measured: closed form 1.1e-9 and 3.0e-8 of A's largest entry,
 * differences 2.1e-10 and 3.0e-8); the closed form is held to 1e-8 and 1e-6, with the
 * reference's own steps 2^-8 and 2^-9 checked to agree to 1e-10. */
static void linearisation_of_ill_scaled_chains(void)
{
    const int extended = extended_precision();
    tu_rng r = {16017};
    static msd_model m;
    static xp_model xm;
    static double A[MSD_LIN_MAX_X * MSD_LIN_MAX_X], B[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    static const double far[2] = {1e3, 1e4}, tol[2] = {1e-8, 1e-6};
    for (int f = 0; f < 2; ++f) {
        double worst[2] = {0.0, 0.0};
        for (int trial = 0; trial < 4; ++trial) {
            const int n = 3 + 3 * trial;
            ref_point pt;
            msd_state s;
            random_case(&r, n, 0, 1, far[f], &m, &xm, &pt, &s);
            const int nx = 13 + 2 * n, nu = 6 + n;
            static xl ref[MSD_LIN_MAX_X + MSD_LIN_MAX_U][MSD_LIN_MAX_X];
            xl col2[MSD_LIN_MAX_X];
            double self = 0.0, scale = 0.0;
            for (int j = 0; j < nx + nu; ++j) {
                ref_column(&xm, &pt, j, ref[j]);
                ref_column_h(&xm, &pt, j, 0x1p-9L, col2);
                for (int i = 0; i < nx; ++i) {
                    self = fmax(self, (double)fabsl(col2[i] - ref[j][i]));
                    scale = fmax(scale, (double)fabsl(ref[j][i]));
                }
            }
            if (extended) {
                CHECK_MSG(self < 1e-10 * scale, "the reference's differences %.3e apart",
                          self / scale);
            }
            const msd_linearize_method how[2] = {MSD_LINEARIZE_EXACT, MSD_LINEARIZE_DIFFERENCE};
            for (int k = 0; k < 2; ++k) {
                CHECK_STATUS(msd_linearize_by(&m, &s, &pt.loads, how[k], A, B, NULL), MSD_OK);
                double e = 0.0, sc = 0.0;
                for (int j = 0; j < nx; ++j) {
                    for (int i = 0; i < nx; ++i) {
                        e = fmax(e, (double)fabsl((xl)A[i * nx + j] - ref[j][i]));
                        sc = fmax(sc, (double)fabsl(ref[j][i]));
                    }
                }
                worst[k] = fmax(worst[k], e / sc);
            }
        }
        printf("  one link %.0e times further out: A within %.2e (closed form), %.2e "
               "(differences) of its largest entry\n",
               far[f], worst[0], worst[1]);
        if (extended) {
            CHECK_MSG(worst[0] < tol[f], "closed form %.3e", worst[0]);
        }
    }
}

int main(void)
{
    RUN(linearisation_matches_the_extended_precision_reference);
    RUN(step_jacobians_match_the_extended_precision_reference);
    RUN(linearisation_of_ill_scaled_chains);
    return tu_result();
}
