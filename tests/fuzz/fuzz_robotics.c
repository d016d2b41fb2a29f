/* fuzz_robotics.c - the libFuzzer targets of msd_robotics.h. Each is an entry point below,
 * linked by fuzz_entry.c (tests/fuzz/README.md has the table of functions and targets):
 *   fuzz_robotics        both paths below, every function (slow: the second-order form and
 *                        the linearisation evaluate the dynamics hundreds of times; the replay
 *                        path of the seeds and findings written for it);
 *   fuzz_kinematics      kinematics, point pose, velocity and Jacobian, the mass matrix from
 *                        the point Jacobians;
 *   fuzz_jacobian        the generalised Jacobian and the singular values of J_g;
 *   fuzz_mass_derivative dM/dtheta_k;
 *   fuzz_coriolis        the Coriolis matrix (and dM/dtheta_k for each joint);
 *   fuzz_inverse_dynamics both inverse dynamics;
 *   fuzz_linearize       msd_linearize, msd_step_jacobians (RK4, fixed-step RK45);
 *   fuzz_second_order    the second-order form and its eigenvalues;
 *   fuzz_matrix          the matrix path: msd_eigenvalues, msd_singular_values,
 *                        msd_second_order_eigenvalues of raw input.
 * The fast targets read the same header and model path as fuzz_robotics (byte 0 is then unused
 * but by fuzz_matrix), with n and the matrix sizes biased small (SMALL_N, SMALL_SIZE), and
 * every one of them checks msd_linear_sizes, msd_state_convert's wheel momenta and the refusal
 * of a model that was not built, a refused state and NULL arguments by every function.
 *
 * Two kinds of input, chosen by the low two bits of the first byte (a header of four bytes,
 * then the data read through fz_real and the structured readers of fuzz_common.h):
 *
 *  MODEL PATH (bits 0, 1, 2): a model (n, masses, centres of mass, inertias, b, q, axes,
 *  springs, dampers; 0..MSD_MAX_WHEELS reaction wheels with or without friction; PAPER or ORBIT
 *  form; Cholesky, articulated or automatic rates), a state by msd_state_set (at rest, spinning
 *  with the joints still: a steady motion, joint rates near the 1e-9 (1 + |Omega|) steadiness
 *  threshold, or moving) and sometimes written directly (momenta, position, attitude, angles,
 *  NaN past n, a bad form), loads (forces, couples, joint and wheel torques, a state-dependent
 *  callback that may fail, add a NaN or a wheel torque), then every function of
 *  msd_robotics.h: kinematics, point pose, velocity and Jacobian, the generalised Jacobian and
 *  the singular values of J_g, both inverse dynamics, dM/dtheta_k, the Coriolis matrix, the
 *  linear sizes, msd_linearize, the second-order form and its eigenvalues; and every one of
 *  them with a model that was not built and with NULL arguments.
 *
 *  MATRIX PATH (bits 3): a raw matrix for msd_eigenvalues (n 1..MSD_EIG_MAX, ld >= n) or
 *  msd_singular_values (rows, cols 1..MSD_MAX_DOF), or a raw msd_second_order for
 *  msd_second_order_eigenvalues: dense entries from fz_real (any double: NaN, Inf, subnormal,
 *  DBL_MAX), or structured (graded, symmetric, skew, triangular, companion, permutations and
 *  rotations, Jordan blocks, diagonal, sparse), scaled by 2^-1074 .. 2^1023, with a few
 *  entries overwritten by anything; also invalid n, rows, cols and ld.
 *
 * Invariants (abort on violation; FZ_KNOWN: a reported, not yet fixed library bug, see
 * tests/fuzz/README.md and tests/fuzz/findings/):
 *  - every status is in [0, MSD_STATUS_COUNT);
 *  - on a non-OK status every output is unchanged byte for byte (pre-filled with 0x5a), and
 *    const inputs (model, state, loads, point, accelerations, matrices, the form) are never
 *    written; an output array is never written past its documented length;
 *  - on MSD_OK the outputs are finite, and:
 *      kinematics: rotations orthonormal, R_k = R_{k-1} A_k and r_k = r_{k-1} + R_{k-1} b_k
 *        with A_k from msd_joint_rotation, r_0 from msd_base_position, unit axes;
 *      point pose, Jacobian and velocity agree with the kinematics (the Jacobian's blocks R_0,
 *        0, the axes exactly; J zero past the body and past n) and v = J_b [v_0; w_0] + J
 *        thetadot with the rates of msd_rates_get;
 *      generalised Jacobian: J_g = J + J_b base_map, drift = J_b base_drift, and base_map,
 *        base_drift solve M_b x = -M_bm, M_b x = p_b - h_w to the residual bound of Cholesky;
 *      singular values: descending, non-negative, max|a_ij| <= sigma_1 <= |A|_F,
 *        sum sigma^2 = |A|_F^2 and sum sigma^4 = |A^T A|_F^2 to the round-off of the Jacobi
 *        rotations; exact for matrices with at most one non-zero per row and column;
 *      mass matrix: msd_mass_matrix = sum_k J_k^T diag(m_k, I_k) J_k from the point Jacobians
 *        at the centres of mass;
 *      inverse dynamics: q(a) - q(0) = M a, q(0) = C V - Q_spring + wheel friction (msd_rates,
 *        msd_mass_matrix, msd_coriolis_matrix); free floating: the full inverse dynamics of its
 *        result has a zero base wrench and its joint torques;
 *      dM/dtheta_k: exactly symmetric; equal to the derivative of the trigonometric
 *        interpolant of M at five angles (M is a trigonometric polynomial of degree 2 in each
 *        joint angle, so five samples determine it: no truncation error);
 *      Coriolis: Mdot exactly symmetric, C + C^T = Mdot to the round-off of its construction
 *        (see check_coriolis), Mdot = sum_k dM/dtheta_k thetadot_k, C the same with Mdot NULL;
 *      linear sizes 13 + 2 n + wheels, 6 + n + wheels; linearize's f = msd_derivatives;
 *      second-order form: f = 3 + n, nu = 6 + n, M, D, K exactly symmetric, G, N exactly skew,
 *        M the Schur complement of msd_mass_matrix, omega the state's w_0; MSD_ERR_NOT_STEADY
 *        exactly when a joint rate exceeds 1e-9 (1 + |Omega|); MSD_ERR_UNSUPPORTED only with
 *        wheels;
 *      eigenvalues: complex values come in exact conjugate pairs, adjacent with the positive
 *        imaginary part first, sorted by increasing modulus, then real part; the sum equals the
 *        trace (bound in check_trace); triangular matrices give their diagonal exactly; the
 *        padding of ld is never read;
 *      state conversion (which the robotics functions make): the wheel momenta kept;
 *  - a failing callback always gives MSD_ERR_CALLBACK, and MSD_ERR_CALLBACK only comes from one;
 *  - no sanitizer report (ASan + UBSan), no timeout.
 * Environment: MSD_FUZZ_TOLERATE_KNOWN=1 (fuzz_common.h), MSD_FUZZ_STRICT_ID=<text> (only the
 * known bug whose id contains <text> aborts: one finding at a time), MSD_FUZZ_DUMP=1 (print the
 * model, state, raw matrix and the status of each call). */
#include "fuzz_common.h"
#include "fuzz_targets.h"
#include "msd_gravity.h"
#include "msd_robotics.h"

#include <limits.h>

/* unit round-off and Higham's gamma_k = k u / (1 - k u) */
/* the fast targets: n is 0..SMALL_N-1 for most bytes (fz_n_small), 0..SLOW_N-1 where a call
 * evaluates the dynamics many times (msd_linearize, msd_second_order_form), a matrix size
 * 1..SMALL_SIZE (read_size) */
#define SMALL_N 5
#define SLOW_N 3
#define SMALL_SIZE 8

#define FZ_U (DBL_EPSILON / 2.0)
static double gam(int k)
{
    return (double)k * FZ_U / (1.0 - (double)k * FZ_U);
}

/* FZ_KNOWN, and MSD_FUZZ_STRICT_ID=<text>: only the known bug whose id contains <text> aborts
 * (the others pass silently), to collect and minimise the inputs of one finding at a time.
 * (No check of this file is a known bug today: kept for the next finding.) */
__attribute__((unused)) static void rb_known(int ok, const char *id, const char *file, int line)
{
    static const char *only = NULL;
    static int read = 0;
    if (!read) {
        only = getenv("MSD_FUZZ_STRICT_ID");
        read = 1;
    }
    if (only != NULL && only[0] != '\0') {
        if (!ok && strstr(id, only) != NULL) {
            fz_fail(file, line, id);
        }
        return;
    }
    fz_known(ok, id, file, line);
}
#undef FZ_KNOWN
#define FZ_KNOWN(cond, id) rb_known((cond) != 0, (id), __FILE__, __LINE__)

/* MSD_FUZZ_DUMP=1: the status of each call */
static msd_status note(const char *fn, msd_status st)
{
    if (fz_dump_on()) {
        fprintf(stderr, "  %s: %s\n", fn, msd_status_str(st));
    }
    return st;
}

static double absmax(const double *x, int count)
{
    double m = 0.0;
    for (int i = 0; i < count; ++i) {
        m = fmax(m, fabs(x[i]));
    }
    return m;
}

/* ---- snapshots of the const inputs ---- */

static msd_model snap_m;
static msd_state snap_s;
static msd_loads snap_l;

static void snap_take(const msd_model *m, const msd_state *s, const msd_loads *l)
{
    memcpy(&snap_m, m, sizeof(snap_m));
    memcpy(&snap_s, s, sizeof(snap_s));
    if (l != NULL) {
        memcpy(&snap_l, l, sizeof(snap_l));
    }
}

static void snap_check(const msd_model *m, const msd_state *s, const msd_loads *l)
{
    FZ_SAME(m, &snap_m, sizeof(snap_m));
    FZ_SAME(s, &snap_s, sizeof(snap_s));
    if (l != NULL) {
        FZ_SAME(l, &snap_l, sizeof(snap_l));
    }
}

/* ---- shared context of one model-path input ---- */

typedef struct ctx {
    const msd_model *m;
    const msd_state *s;
    int n, dof;
    msd_status kin_st;                     /* msd_kinematics_compute */
    msd_kinematics kin;
    msd_status rates_st;                   /* msd_rates_get(m, s, NULL) */
    msd_rates V;
    msd_status mass_st;                    /* msd_mass_matrix(m, s, NULL) */
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    double r0[3];                          /* msd_base_position */
    int near_origin;                       /* |r_0| <= 1e3: Newton-Euler cross-checks apply */
    int moderate;                          /* every slide's |theta_k| <= 1e3 m */
    int hw_kept;                           /* the PAPER form of the state has its wheel momenta */
    int consistent;                        /* msd_mass_matrix = M from the point Jacobians */
} ctx;

static ctx cx;

/* ---- the PAPER form of the state (the robotics functions convert ORBIT states) ---- */

/* The wheel momenta h_i are the same in both forms (msd.h): msd_state_convert keeps them bit
 * for bit (since d86958d; through the rates, Omega_i = h_i / J_i - a_i . w_0 and back, they
 * were lost when J_i |a_i . w_0| >> |h_i|). */
static void check_wheel_momenta_kept(void)
{
    const msd_model *m = cx.m;
    cx.hw_kept = 1;
    if (cx.s->form != MSD_FORM_ORBIT || m->n_wheels == 0) {
        return;
    }
    static msd_state paper;
    memcpy(&paper, cx.s, sizeof(paper));
    if (FZ_STATUS(msd_state_convert(m, &paper, MSD_FORM_PAPER)) != MSD_OK) {
        return;
    }
    cx.hw_kept = memcmp(paper.hw, cx.s->hw, sizeof(double) * (size_t)m->n_wheels) == 0;
    FZ_REQUIRE(cx.hw_kept);
}

/* ---- kinematics ---- */

static void check_kinematics(void)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    fz_pat_fill(&cx.kin, sizeof(cx.kin));
    snap_take(m, s, NULL);
    cx.kin_st = note("kinematics", FZ_STATUS(msd_kinematics_compute(m, s, &cx.kin)));
    snap_check(m, s, NULL);
    if (cx.kin_st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(&cx.kin, sizeof(cx.kin)));
        return;
    }
    const msd_kinematics *K = &cx.kin;
    FZ_REQUIRE(K->n == m->n);
    FZ_REQUIRE(memcmp(K->r[0], cx.r0, sizeof(cx.r0)) == 0);
    FZ_REQUIRE(K->axis[0][0] == 0.0 && K->axis[0][1] == 0.0 && K->axis[0][2] == 0.0);
    for (int k = 0; k <= m->n; ++k) {
        FZ_REQUIRE(fz_finite(&K->R[k].m[0][0], 9) && fz_finite(K->r[k], 3) &&
                   fz_finite(K->axis[k], 3));
        for (int i = 0; i < 3; ++i) { /* orthonormal */
            for (int j = 0; j < 3; ++j) {
                const double d = K->R[k].m[i][0] * K->R[k].m[j][0] +
                                 K->R[k].m[i][1] * K->R[k].m[j][1] +
                                 K->R[k].m[i][2] * K->R[k].m[j][2];
                FZ_NEAR(d, (i == j ? 1.0 : 0.0), 1e-12);
            }
        }
        if (k == 0) {
            continue;
        }
        const double *a = K->axis[k];
        FZ_REQUIRE(fabs(sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) - 1.0) <= 1e-12);
        double A[3][3];
        FZ_REQUIRE(FZ_STATUS(msd_joint_rotation(m, k, s->theta[k - 1], A)) == MSD_OK);
        const int p = m->parent[k];
        FZ_REQUIRE(p >= 0 && p < k);
        const msd_mat3 *P = &K->R[p];
        /* the joint offset b_k, and for a prismatic joint the slide R(q_k) axis_k theta_k
         * (A_k = R(q_k) then): O_k = O_p + R_p (b_k + A_k axis_k theta_k) */
        double b[3];
        const int slide = m->link[k - 1].type == MSD_JOINT_PRISMATIC;
        for (int i = 0; i < 3; ++i) {
            b[i] = m->link[k - 1].b[i];
            if (slide) {
                b[i] += (A[i][0] * m->axis[k][0] + A[i][1] * m->axis[k][1] +
                         A[i][2] * m->axis[k][2]) * s->theta[k - 1];
            }
        }
        double bmag = absmax(m->link[k - 1].b, 3);
        if (slide) {
            bmag += fabs(s->theta[k - 1]); /* |A_k axis_k| = 1 */
        }
        for (int i = 0; i < 3; ++i) {
            /* R_k = R_p A_k: each entry a 3-term dot product, |error| <= gamma_3 sum|.|
             * in either computation */
            for (int j = 0; j < 3; ++j) {
                double x = 0.0, mag = 0.0;
                for (int l = 0; l < 3; ++l) {
                    x += P->m[i][l] * A[l][j];
                    mag += fabs(P->m[i][l] * A[l][j]);
                }
                FZ_NEAR(K->R[k].m[i][j], x, 2.0 * gam(3) * mag + 1e-300);
            }
            /* r_k = r_p + R_p b_k (a slide: b_k + A_k axis_k theta_k, each term with its own
             * rounding: gamma_8 of the magnitudes, 3 |b| + |theta| of them at most) */
            double x = cx.kin.r[p][i], mag = fabs(x);
            for (int l = 0; l < 3; ++l) {
                x += P->m[i][l] * b[l];
                mag += fabs(P->m[i][l] * b[l]);
            }
            const double tol = slide ? 2.0 * gam(8) * (mag + 3.0 * bmag) : 2.0 * gam(4) * mag;
            FZ_NEAR(K->r[k][i], x, tol + 1e-300);
            /* axis_k = R_k axis (link frame) */
            double y = 0.0, ymag = 0.0;
            for (int l = 0; l < 3; ++l) {
                y += K->R[k].m[i][l] * m->axis[k][l];
                ymag += fabs(K->R[k].m[i][l] * m->axis[k][l]);
            }
            FZ_NEAR(K->axis[k][i], y, 2.0 * gam(3) * ymag + 1e-300);
        }
    }
}

/* body in -1..n+1, a point (NULL, physical, or anything) */
static int read_body_index(fz_reader *r, int n)
{
    return (int)(fz_u8(r) % (uint8_t)(n + 3)) - 1;
}

static const double *read_point(fz_reader *r, double p[3])
{
    const uint8_t sel = fz_u8(r);
    if (sel < 64) {
        return NULL;
    }
    for (int i = 0; i < 3; ++i) {
        p[i] = sel < 240 ? fz_real(r, -2.0, 2.0) : fz_special(r);
    }
    return p;
}

/* the inertial position of the point as the kinematics give it, and a bound on its size */
static void point_inertial(int body, const double *point, double rp[3], double *mag)
{
    const msd_kinematics *K = &cx.kin;
    *mag = 0.0;
    for (int i = 0; i < 3; ++i) {
        double x = 0.0, xm = 0.0;
        if (point != NULL) {
            for (int l = 0; l < 3; ++l) {
                x += K->R[body].m[i][l] * point[l];
                xm += fabs(K->R[body].m[i][l] * point[l]);
            }
        }
        rp[i] = K->r[body][i] + x;
        *mag = fmax(*mag, fabs(K->r[body][i]) + xm);
    }
}

static void check_point_pose(fz_reader *r)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int body = read_body_index(r, m->n);
    double pbuf[3];
    const double *point = read_point(r, pbuf);
    const uint8_t outs = fz_u8(r);
    double rp[4], R[3][3];
    fz_pat_fill(rp, sizeof(rp));
    fz_pat_fill(R, sizeof(R));
    double p0[3];
    if (point != NULL) {
        memcpy(p0, point, sizeof(p0));
    }
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_point_pose(m, s, body, point, (outs & 1) ? NULL : rp,
                                                   (outs & 2) ? NULL : R));
    snap_check(m, s, NULL);
    (void)note("point_pose", st);
    if (point != NULL) {
        FZ_SAME(point, p0, sizeof(p0));
    }
    FZ_REQUIRE(fz_pat_is(&rp[3], sizeof(double)));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(rp, sizeof(rp)) && fz_pat_is(R, sizeof(R)));
        return;
    }
    FZ_REQUIRE(body >= 0 && body <= m->n && cx.kin_st == MSD_OK);
    FZ_REQUIRE(point == NULL || fz_finite(point, 3));
    if (outs & 1) {
        FZ_REQUIRE(fz_pat_is(rp, sizeof(rp)));
    } else {
        double x[3], mag;
        point_inertial(body, point, x, &mag);
        FZ_REQUIRE(fz_finite(rp, 3));
        for (int i = 0; i < 3 && isfinite(mag); ++i) {
            FZ_NEAR(rp[i], x[i], 2.0 * gam(4) * mag + 1e-300);
        }
    }
    if (outs & 2) {
        FZ_REQUIRE(fz_pat_is(R, sizeof(R)));
    } else {
        FZ_REQUIRE(memcmp(R, cx.kin.R[body].m, sizeof(R)) == 0);
    }
}

static double jb_buf[6][6], jm_buf[6][MSD_MAX_LINKS];

/* msd_point_jacobian into jb_buf, jm_buf (both requested); returns the status */
static msd_status check_point_jacobian(int body, const double *point, uint8_t outs)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    static double Jb[6][6], J[6][MSD_MAX_LINKS];
    fz_pat_fill(Jb, sizeof(Jb));
    fz_pat_fill(J, sizeof(J));
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_point_jacobian(m, s, body, point, (outs & 1) ? NULL : Jb,
                                                       (outs & 2) ? NULL : J));
    snap_check(m, s, NULL);
    (void)note("point_jacobian", st);
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(Jb, sizeof(Jb)) && fz_pat_is(J, sizeof(J)));
        return st;
    }
    FZ_REQUIRE(body >= 0 && body <= m->n && cx.kin_st == MSD_OK);
    if ((outs & 3) != 0) {
        /* one output NULL: the other is what both give (checked below with both) */
        const msd_status s2 = FZ_STATUS(msd_point_jacobian(m, s, body, point, jb_buf, jm_buf));
        FZ_REQUIRE(s2 == MSD_OK);
        FZ_REQUIRE((outs & 1) ? fz_pat_is(Jb, sizeof(Jb)) : memcmp(Jb, jb_buf, sizeof(Jb)) == 0);
        FZ_REQUIRE((outs & 2) ? fz_pat_is(J, sizeof(J)) : memcmp(J, jm_buf, sizeof(J)) == 0);
    } else {
        memcpy(jb_buf, Jb, sizeof(Jb));
        memcpy(jm_buf, J, sizeof(J));
    }
    const msd_kinematics *K = &cx.kin;
    double rp[3], mag;
    point_inertial(body, point, rp, &mag);
    FZ_REQUIRE(fz_finite(&jb_buf[0][0], 36) && fz_finite(&jm_buf[0][0], 6 * MSD_MAX_LINKS));
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            FZ_REQUIRE(jb_buf[i][j] == K->R[0].m[i][j]);
            FZ_REQUIRE(jb_buf[3 + i][j] == 0.0);
            FZ_REQUIRE(jb_buf[3 + i][3 + j] == K->R[0].m[i][j]);
        }
    }
    /* joint j moves the point when it is on the path from the base to the body (the body or
     * one of its ancestors): the others, and the columns past n, are zero; a revolute joint
     * turns it (angular part: its axis, exactly), a prismatic one slides it (linear part: its
     * axis, to the rounding of the axis' two products; angular part zero) */
    int on_path[MSD_MAX_LINKS + 1] = {0};
    for (int j = body; j > 0; j = m->parent[j]) {
        on_path[j] = 1;
    }
    for (int j = 0; j < MSD_MAX_LINKS; ++j) {
        const int moves = j < m->n && on_path[j + 1];
        for (int i = 0; i < 6; ++i) {
            if (!moves) { /* joints off the path to the body, and past n */
                FZ_REQUIRE(jm_buf[i][j] == 0.0);
            }
        }
        if (moves && m->link[j].type == MSD_JOINT_PRISMATIC) {
            for (int i = 0; i < 3; ++i) {
                FZ_REQUIRE(jm_buf[3 + i][j] == 0.0);
                FZ_NEAR(jm_buf[i][j], K->axis[j + 1][i], 4.0 * FZ_U);
            }
        } else if (moves) {
            for (int i = 0; i < 3; ++i) {
                FZ_REQUIRE(jm_buf[3 + i][j] == K->axis[j + 1][i]);
            }
        }
    }
    if (!isfinite(mag)) {
        return st;
    }
    /* the moment arms: columns of R_0 (and the axes of the revolute joints on the path)
     * crossed with r_p - r_j; the differences carry u (|r_p| + |r_j|) from either computation */
    for (int j = 0; j <= body; ++j) {
        if (j > 0 && (!on_path[j] || m->link[j - 1].type == MSD_JOINT_PRISMATIC)) {
            continue;
        }
        const double *a = j == 0 ? NULL : K->axis[j];
        const double d[3] = {rp[0] - K->r[j][0], rp[1] - K->r[j][1], rp[2] - K->r[j][2]};
        const double scale = mag + absmax(K->r[j], 3) + absmax(d, 3);
        for (int c = 0; c < (j == 0 ? 3 : 1); ++c) {
            double col[3];
            for (int i = 0; i < 3; ++i) {
                col[i] = a != NULL ? a[i] : K->R[0].m[i][c];
            }
            const double x[3] = {col[1] * d[2] - col[2] * d[1], col[2] * d[0] - col[0] * d[2],
                                 col[0] * d[1] - col[1] * d[0]};
            for (int i = 0; i < 3; ++i) {
                const double got = a != NULL ? jm_buf[i][j - 1] : jb_buf[i][3 + c];
                FZ_NEAR(got, x[i], 16.0 * FZ_U * scale + 1e-300);
            }
        }
    }
    return st;
}

static void check_point_velocity_and_jacobian(fz_reader *r)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n;
    const int body = read_body_index(r, n);
    double pbuf[3];
    const double *point = read_point(r, pbuf);
    const uint8_t outs = fz_u8(r);
    const msd_status sj = check_point_jacobian(body, point, outs);

    double v[4], w[4];
    fz_pat_fill(v, sizeof(v));
    fz_pat_fill(w, sizeof(w));
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_point_velocity(m, s, body, point,
                                                       (outs & 4) ? NULL : v,
                                                       (outs & 8) ? NULL : w));
    snap_check(m, s, NULL);
    (void)note("point_velocity", st);
    FZ_REQUIRE(fz_pat_is(&v[3], sizeof(double)) && fz_pat_is(&w[3], sizeof(double)));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(v, sizeof(v)) && fz_pat_is(w, sizeof(w)));
        return;
    }
    FZ_REQUIRE(sj == MSD_OK && cx.rates_st == MSD_OK);
    FZ_REQUIRE((outs & 4) ? fz_pat_is(v, sizeof(v)) : fz_finite(v, 3));
    FZ_REQUIRE((outs & 8) ? fz_pat_is(w, sizeof(w)) : fz_finite(w, 3));
    /* v = J_b [v_0; w_0] + J thetadot: dot products of 6 + n terms, |error| <= gamma_{6+n}
     * sum |terms| in either order */
    for (int i = 0; i < 6; ++i) {
        double x = 0.0, mag = 0.0;
        for (int j = 0; j < 3; ++j) {
            x += jb_buf[i][j] * cx.V.v_base[j] + jb_buf[i][3 + j] * cx.V.w_base[j];
            mag += fabs(jb_buf[i][j] * cx.V.v_base[j]) + fabs(jb_buf[i][3 + j] * cx.V.w_base[j]);
        }
        for (int j = 0; j < n; ++j) {
            x += jm_buf[i][j] * cx.V.thetadot[j];
            mag += fabs(jm_buf[i][j] * cx.V.thetadot[j]);
        }
        const double got = i < 3 ? v[i] : w[i - 3];
        if ((i < 3 && !(outs & 4)) || (i >= 3 && !(outs & 8))) {
            FZ_NEAR(got, x, 2.0 * gam(6 + n + 1) * mag + 1e-300);
        }
    }
}

/* ---- singular values (J_g and raw matrices) ---- */

static void check_svd(const double *A, size_t a_size, int rows, int cols, int ld)
{
    static double A0[MSD_EIG_MAX * (MSD_EIG_MAX + 4)];
    double sigma[MSD_MAX_DOF + 1];
    fz_pat_fill(sigma, sizeof(sigma));
    memcpy(A0, A, a_size);
    const msd_status st =
        note("singular_values", FZ_STATUS(msd_singular_values(A, rows, cols, ld, sigma)));
    FZ_SAME(A, A0, a_size);
    const int valid = rows >= 1 && rows <= MSD_MAX_DOF && cols >= 1 && cols <= MSD_MAX_DOF &&
                      ld >= cols;
    if (!valid) {
        FZ_REQUIRE(st != MSD_OK);
    }
    int finite = 1;
    double amax = 0.0, tiny = INFINITY;
    for (int i = 0; valid && i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            const double a = A[(size_t)i * (size_t)ld + (size_t)j];
            finite &= isfinite(a);
            amax = fmax(amax, fabs(a));
            if (a != 0.0) {
                tiny = fmin(tiny, fabs(a));
            }
        }
    }
    if (valid && !finite) {
        FZ_REQUIRE(st != MSD_OK);
    }
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(sigma, sizeof(sigma)));
        return;
    }
    const int c = rows < cols ? rows : cols, len = rows < cols ? cols : rows;
    FZ_REQUIRE(fz_pat_is(&sigma[c], sizeof(double) * (size_t)(MSD_MAX_DOF + 1 - c)));
    FZ_REQUIRE(fz_finite(sigma, c));
    for (int i = 0; i < c; ++i) {
        FZ_REQUIRE(sigma[i] >= 0.0);
        FZ_REQUIRE(i == 0 || sigma[i] <= sigma[i - 1]);
    }
    if (amax == 0.0) {
        for (int i = 0; i < c; ++i) {
            FZ_REQUIRE(sigma[i] == 0.0);
        }
        return;
    }
    /* In units of 2^e, e the exponent of max|a_ij| (no overflow or underflow in the checks;
     * the library scales the same way since d86958d: before, entries beyond 1e77 gave the
     * column norms, beyond 1.3e154 Inf, below 1e-162 zero):
     *  - |a_ij| = |e_i^T A e_j| <= sigma_1 <= |A|_F;
     *  - the rotations keep the Frobenius norm: sum sigma^2 = |A|_F^2. A rotation of columns
     *    p, q changes |w_p|^2 + |w_q|^2 by at most about 8 u (|w_p|^2 + |w_q|^2): a sweep by
     *    8 u (c - 1) |W|_F^2, 60 sweeps at most; the final norms add gamma_{len + c};
     *  - and sum sigma^4 = |A^T A|_F^2 (column norms alone fall short by 2 sum_{p<q} (a_p.a_q)^2
     *    unless the columns are orthogonal): four times that bound, plus gamma_len for A^T A;
     *  - one non-zero per row and column: orthogonal columns, no rotation, and
     *    sigma = sqrt(fl(a^2)) = |a| exactly, sorted, while no scaled square is subnormal
     *    (every non-zero |a_ij| >= 2^-500 max|a_ij|). */
    int e = 0;
    (void)frexp(amax, &e);
    static double x[MSD_MAX_DOF][MSD_MAX_DOF];
    double fro2 = 0.0, sig2 = 0.0, sig4 = 0.0, fro4 = 0.0;
    int per_line = 1;
    int row_nz[MSD_MAX_DOF] = {0}, col_nz[MSD_MAX_DOF] = {0};
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            const double a = A[(size_t)i * (size_t)ld + (size_t)j];
            x[i][j] = ldexp(a, -e);
            fro2 += x[i][j] * x[i][j];
            if (a != 0.0) {
                row_nz[i] += 1;
                col_nz[j] += 1;
                per_line &= row_nz[i] == 1 && col_nz[j] == 1;
            }
        }
    }
    for (int p = 0; p < cols; ++p) {
        for (int q = 0; q < cols; ++q) {
            double g = 0.0;
            for (int i = 0; i < rows; ++i) {
                g += x[i][p] * x[i][q];
            }
            fro4 += g * g;
        }
    }
    /* sigma scaled back to a subnormal value is rounded to the subnormal grid: |error| <= d,
     * d = 2^-1075 (2^(-1075 - e) here); it adds (y + d)^k - y^k to the k-th power sums */
    const double d = ldexp(1.0, -1075 - e);
    double grid2 = 0.0, grid4 = 0.0;
    for (int i = 0; i < c; ++i) {
        const double y = ldexp(sigma[i], -e), yd = y + d;
        sig2 += y * y;
        sig4 += y * y * y * y;
        grid2 += yd * yd - y * y;
        grid4 += yd * yd * yd * yd - y * y * y * y;
    }
    const double fro = sqrt(fro2), s1 = ldexp(sigma[0], -e), a1 = ldexp(amax, -e);
    const double rel = 8.0 * FZ_U * (double)(c - 1) * 60.0 + 2.0 * gam(len + c);
    int ok[5];
    ok[0] = s1 >= a1 * (1.0 - 1e-12) - d;
    ok[1] = s1 <= fro * (1.0 + 1e-12) + d;
    ok[2] = fabs(sig2 - fro2) <= rel * fro2 + grid2;
    ok[3] = fabs(sig4 - fro4) <= (4.0 * rel + 4.0 * gam(len + 2)) * fro2 * fro2 + grid4;
    ok[4] = 1;
    if (per_line) {
        double want[MSD_MAX_DOF];
        int count = 0;
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j < cols; ++j) {
                const double a = A[(size_t)i * (size_t)ld + (size_t)j];
                if (a != 0.0) {
                    want[count++] = fabs(a);
                }
            }
        }
        while (count < c) {
            want[count++] = 0.0;
        }
        for (int i = 1; i < count; ++i) { /* insertion sort, descending */
            const double w = want[i];
            int j = i - 1;
            while (j >= 0 && want[j] < w) {
                want[j + 1] = want[j];
                --j;
            }
            want[j + 1] = w;
        }
        for (int i = 0; i < c; ++i) {
            ok[4] &= sigma[i] == want[i];
        }
    }
    FZ_REQUIRE(ok[0]);
    FZ_REQUIRE(ok[1]);
    FZ_REQUIRE(ok[2]);
    FZ_REQUIRE(ok[3]);
    FZ_REQUIRE(ok[4] || tiny < ldexp(amax, -500));
}

/* ---- eigenvalues: structure of a spectrum ---- */

/* re, im (count entries) as documented: finite, exact conjugate pairs, adjacent with the
 * positive imaginary part first, increasing modulus. */
static void check_spectrum(const double *re, const double *im, int count)
{
    FZ_REQUIRE(fz_finite(re, count) && fz_finite(im, count));
    for (int i = 0; i + 1 < count; ++i) {
        const double a = hypot(re[i], im[i]), b = hypot(re[i + 1], im[i + 1]);
        FZ_REQUIRE(a <= b);
        FZ_REQUIRE(a < b || re[i] <= re[i + 1]);
    }
    /* every complex value has its exact conjugate, as many times */
    for (int i = 0; i < count; ++i) {
        if (im[i] == 0.0) {
            continue;
        }
        int same = 0, conj = 0;
        for (int j = 0; j < count; ++j) {
            same += re[j] == re[i] && im[j] == im[i];
            conj += re[j] == re[i] && im[j] == -im[i];
        }
        FZ_REQUIRE(same == conj);
    }
    int adjacent = 1;
    for (int i = 0; i < count; ++i) {
        if (im[i] == 0.0) {
            continue;
        }
        if (im[i] > 0.0 && i + 1 < count && re[i + 1] == re[i] && im[i + 1] == -im[i]) {
            ++i;
            continue;
        }
        adjacent = 0;
    }
    FZ_REQUIRE(adjacent);
}

/* The eigenvalues of a raw matrix sum to its trace, to round-off, however non-normal it is:
 * the scaling and balancing are exact (powers of two), the Hessenberg reduction and the QR
 * steps are orthogonal similarities, deflation only zeroes subdiagonal entries, and a 1 x 1 or
 * 2 x 2 block's eigenvalues sum to its trace (the dlanv2-style step); so the computed values
 * are the eigenvalues of A + E with |E|_2 <= p u |A|_2 (backward stability, p a modest
 * constant: Golub and Van Loan 7.5.6), and however ill-conditioned each eigenvalue is, their
 * sum is tr(A + E) = tr A + tr E, |tr E| <= n |E|_2 <= p u n |A|_2 <= p u n (n max|a_ij|):
 *     |sum lambda - tr A| <= 64 n u (n max|a_ij|)
 * (p = 64; measured with the library's 2 x 2 step: at most 8 in 2 10^5 random dense, graded
 * (2^+-60 row and column scales), companion, perturbed Jordan and sparse matrices of n 1..38).
 * The check is done in units of 2^e with e the exponent of max|a_ij| (no overflow), plus the
 * rounding of the two sums, and n 2^-1075 (in units of 2^e: n 2^(-1075 - e)) for eigenvalues
 * that are subnormal once scaled back (rounded to the subnormal grid). */
static void check_trace(const double *A, int n, int ld, const double *re, double amax)
{
    int e = 0;
    (void)frexp(amax, &e);
    double tr = 0.0, sum = 0.0, trm = 0.0, summ = 0.0;
    for (int i = 0; i < n; ++i) {
        const double a = ldexp(A[(size_t)i * (size_t)ld + (size_t)i], -e);
        const double l = ldexp(re[i], -e);
        tr += a;
        sum += l;
        trm += fabs(a);
        summ += fabs(l);
    }
    const double scaled_max = ldexp(amax, -e);
    const double bound = 64.0 * (double)n * (double)n * FZ_U * scaled_max +
                         gam(n) * (trm + summ) + (double)n * ldexp(1.0, -1075 - e);
    const double err = fabs(sum - tr);
    if (fz_dump_on()) {
        fprintf(stderr, "trace: n %d err/(n^2 u max) %.3g\n", n,
                err / ((double)n * (double)n * FZ_U * scaled_max));
    }
    /* with entries subnormal once scaled (below 2^-1021 of the largest) too: a finding, fixed
     * (regress_eig_subnormal_trace: eig2's discriminant underflowed in a graded 2 x 2 block) */
    FZ_NEAR(sum, tr, bound);
}

static double eig_A[MSD_EIG_MAX * (MSD_EIG_MAX + 4)];
static double eig_A0[MSD_EIG_MAX * (MSD_EIG_MAX + 4)];

static void check_eigenvalues(fz_reader *r, int n, int ld)
{
    double re[MSD_EIG_MAX + 1], im[MSD_EIG_MAX + 1];
    fz_pat_fill(re, sizeof(re));
    fz_pat_fill(im, sizeof(im));
    memcpy(eig_A0, eig_A, sizeof(eig_A));
    const msd_status st = note("eigenvalues", FZ_STATUS(msd_eigenvalues(eig_A, n, ld, re, im)));
    FZ_SAME(eig_A, eig_A0, sizeof(eig_A));
    const int valid = n >= 1 && n <= MSD_EIG_MAX && ld >= n;
    if (!valid) {
        FZ_REQUIRE(st != MSD_OK);
        FZ_REQUIRE(fz_pat_is(re, sizeof(re)) && fz_pat_is(im, sizeof(im)));
        return;
    }
    int finite = 1, upper = 1, normal_diag = 1;
    double amax = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const double a = eig_A[(size_t)i * (size_t)ld + (size_t)j];
            finite &= isfinite(a);
            amax = fmax(amax, fabs(a));
            upper &= j >= i || a == 0.0;
        }
    }
    if (!finite) {
        FZ_REQUIRE(st != MSD_OK);
    }
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(re, sizeof(re)) && fz_pat_is(im, sizeof(im)));
        return;
    }
    FZ_REQUIRE(fz_pat_is(&re[n], sizeof(double) * (size_t)(MSD_EIG_MAX + 1 - n)));
    FZ_REQUIRE(fz_pat_is(&im[n], sizeof(double) * (size_t)(MSD_EIG_MAX + 1 - n)));
    check_spectrum(re, im, n);
    check_trace(eig_A, n, ld, re, amax);
    if (upper) {
        /* triangular: balancing keeps it so, the Hessenberg and QR steps find nothing to do
         * and the eigenvalues are the diagonal entries, exactly (when none is subnormal after
         * the library's scaling to a largest entry near 1), however far below the largest
         * entry (a finding, fixed: balance() divided a diagonal entry by its scale factor and
         * multiplied it back, which lost it where the quotient underflowed;
         * regress_eig_balance_diagonal). */
        int e = 0;
        (void)frexp(amax, &e);
        int used[MSD_EIG_MAX] = {0}, all = 1;
        for (int i = 0; i < n; ++i) {
            const double d = eig_A[(size_t)i * (size_t)ld + (size_t)i];
            /* compared unscaled: ldexp(d, -e) itself rounds, and 2 - 2^-52 scaled by
             * 2^-1023 rounds up to DBL_MIN although the library's scaled value is subnormal */
            normal_diag &= d == 0.0 || fabs(d) >= ldexp(DBL_MIN, e);
        }
        for (int i = 0; i < n && normal_diag; ++i) {
            all &= im[i] == 0.0;
            int found = 0;
            for (int j = 0; j < n && !found; ++j) {
                if (!used[j] && eig_A[(size_t)j * (size_t)ld + (size_t)j] == re[i]) {
                    used[j] = found = 1;
                }
            }
            all &= found;
        }
        FZ_REQUIRE(all);
    }
    if (ld > n && (fz_u8(r) & 1)) {
        /* the padding of each row is never read: NaN there changes nothing */
        for (int i = 0; i < n; ++i) {
            for (int j = n; j < ld; ++j) {
                eig_A[(size_t)i * (size_t)ld + (size_t)j] = NAN;
            }
        }
        double re2[MSD_EIG_MAX], im2[MSD_EIG_MAX];
        FZ_REQUIRE(FZ_STATUS(msd_eigenvalues(eig_A, n, ld, re2, im2)) == MSD_OK);
        FZ_REQUIRE(memcmp(re, re2, sizeof(double) * (size_t)n) == 0);
        FZ_REQUIRE(memcmp(im, im2, sizeof(double) * (size_t)n) == 0);
    }
}

/* ---- the second-order form's eigenvalues (from msd_second_order_form or raw) ---- */

static msd_second_order so_in, so_snap;

static void check_so_eigenvalues(const msd_second_order *so)
{
    double re[2 * MSD_SO_MAX + 1], im[2 * MSD_SO_MAX + 1];
    fz_pat_fill(re, sizeof(re));
    fz_pat_fill(im, sizeof(im));
    memcpy(&so_snap, so, sizeof(so_snap));
    const msd_status st = note("second_order_eigenvalues",
                               FZ_STATUS(msd_second_order_eigenvalues(so, re, im)));
    FZ_SAME(so, &so_snap, sizeof(so_snap));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(re, sizeof(re)) && fz_pat_is(im, sizeof(im)));
        return;
    }
    const int f = so->f;
    FZ_REQUIRE(f >= 1 && f <= MSD_SO_MAX);
    FZ_REQUIRE(fz_pat_is(&re[2 * f], sizeof(double) * (size_t)(2 * MSD_SO_MAX + 1 - 2 * f)));
    FZ_REQUIRE(fz_pat_is(&im[2 * f], sizeof(double) * (size_t)(2 * MSD_SO_MAX + 1 - 2 * f)));
    check_spectrum(re, im, 2 * f);
}

/* ---- generalised Jacobian ---- */

/* The residual of a Cholesky solve M_b x = y (M_b the base block of cx.M): with the factor of
 * a positive definite 6 x 6 computed to completion, (M_b + dM) x = y with
 * |dM| <= gamma_19 |R^T| |R| and (|R^T| |R|)_ij <= sqrt(m_ii m_jj) (Higham, Thm 10.4), so
 * |M_b x - y|_i <= gamma_19 sum_j sqrt(m_ii m_jj) |x_j|, plus gamma_7 (sum_j |m_ij x_j| + |y_i|)
 * for computing the residual here. (No underflow: checked by the caller.) */
static void check_base_solve(const double x[6], const double y[6], double y_err)
{
    const int dof = cx.dof;
    for (int i = 0; i < 6; ++i) {
        double res = -y[i], mag = fabs(y[i]), chol = 0.0;
        for (int j = 0; j < 6; ++j) {
            const double mij = cx.M[i * dof + j];
            res += mij * x[j];
            mag += fabs(mij * x[j]);
            chol += sqrt(cx.M[i * dof + i] * cx.M[j * dof + j]) * fabs(x[j]);
        }
        FZ_NEAR(res, 0.0, 2.0 * gam(19) * chol + gam(7) * mag + y_err + 1e-300);
    }
}

static void check_generalized_jacobian(fz_reader *r)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    const int body = read_body_index(r, n);
    double pbuf[3];
    const double *point = read_point(r, pbuf);
    static msd_free_floating ff;
    fz_pat_fill(&ff, sizeof(ff));
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_generalized_jacobian(m, s, body, point, &ff));
    snap_check(m, s, NULL);
    (void)note("generalized_jacobian", st);
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(&ff, sizeof(ff)));
        return;
    }
    FZ_REQUIRE(body >= 0 && body <= n && cx.kin_st == MSD_OK && cx.mass_st == MSD_OK);
    FZ_REQUIRE(ff.n == n);
    FZ_REQUIRE(fz_finite(&ff.Jg[0][0], 6 * MSD_MAX_LINKS) && fz_finite(ff.drift, 6) &&
               fz_finite(&ff.base_map[0][0], 6 * MSD_MAX_LINKS) && fz_finite(ff.base_drift, 6));
    for (int i = 0; i < 6; ++i) {
        for (int j = n; j < MSD_MAX_LINKS; ++j) {
            FZ_REQUIRE(ff.Jg[i][j] == 0.0 && ff.base_map[i][j] == 0.0);
        }
    }
    /* the point Jacobians it was built from */
    FZ_REQUIRE(FZ_STATUS(msd_point_jacobian(m, s, body, point, jb_buf, jm_buf)) == MSD_OK);
    if (fz_finite(&jb_buf[0][0], 36)) {
        for (int i = 0; i < 6; ++i) {
            double x = 0.0, mag = 0.0;
            for (int c = 0; c < 6; ++c) {
                x += jb_buf[i][c] * ff.base_drift[c];
                mag += fabs(jb_buf[i][c] * ff.base_drift[c]);
            }
            FZ_NEAR(ff.drift[i], x, 2.0 * gam(6) * mag + 1e-300);
            for (int j = 0; j < n; ++j) {
                double g = jm_buf[i][j], gm = fabs(g);
                for (int c = 0; c < 6; ++c) {
                    g += jb_buf[i][c] * ff.base_map[c][j];
                    gm += fabs(jb_buf[i][c] * ff.base_map[c][j]);
                }
                FZ_NEAR(ff.Jg[i][j], g, 2.0 * gam(7) * gm + 1e-300);
            }
        }
    }
    /* base_drift and base_map solve M_b x = p_b - h_w and M_b x = -M_bm */
    int ranged = 1;
    for (int i = 0; i < 6; ++i) {
        const double d = cx.M[i * dof + i];
        ranged &= d >= 1e-150 && d <= 1e150;
        ranged &= fabs(ff.base_drift[i]) <= 1e150;
        for (int j = 0; j < n; ++j) {
            ranged &= fabs(ff.base_map[i][j]) <= 1e150;
        }
    }
    for (int j = 0; j < dof && ranged; ++j) {
        for (int i = 0; i < 6; ++i) {
            const double a = fabs(cx.M[i * dof + j]);
            ranged &= a == 0.0 || (a >= 1e-150 && a <= 1e150);
        }
    }
    msd_state paper;
    memcpy(&paper, s, sizeof(paper));
    if (!ranged || FZ_STATUS(msd_state_convert(m, &paper, MSD_FORM_PAPER)) != MSD_OK) {
        return;
    }
    double y[6] = {paper.P0[0], paper.P0[1], paper.P0[2], paper.H0[0], paper.H0[1], paper.H0[2]};
    double yerr = 0.0;
    for (int i = 0; i < m->n_wheels; ++i) {
        for (int c = 0; c < 3; ++c) {
            y[3 + c] -= paper.hw[i] * m->wheel_axis[i][c];
            yerr += fabs(paper.hw[i] * m->wheel_axis[i][c]);
        }
    }
    yerr = 2.0 * gam(m->n_wheels + 1) * (yerr + absmax(paper.H0, 3));
    check_base_solve(ff.base_drift, y, yerr);
    for (int j = 0; j < n; ++j) {
        double x[6], b[6];
        for (int i = 0; i < 6; ++i) {
            x[i] = ff.base_map[i][j];
            b[i] = -cx.M[i * dof + 6 + j];
        }
        check_base_solve(x, b, 0.0);
    }
    if (n > 0 && (fz_u8(r) & 1)) {
        check_svd(&ff.Jg[0][0], sizeof(ff.Jg), 6, n, MSD_MAX_LINKS);
    }
}

/* ---- mass matrix derivative and Coriolis matrix ---- */

static double dM_buf[MSD_MAX_DOF * MSD_MAX_DOF + 1];
static double dM_all[MSD_MAX_LINKS][MSD_MAX_DOF * MSD_MAX_DOF];

/* msd_mass_matrix at the state with theta_k turned by phi (0 on failure) */
static int mass_at(int k, double phi, double *M, double *applied)
{
    static msd_state s2;
    memcpy(&s2, cx.s, sizeof(s2));
    s2.theta[k - 1] = cx.s->theta[k - 1] + phi;
    *applied = s2.theta[k - 1] - cx.s->theta[k - 1];
    return FZ_STATUS(msd_mass_matrix(cx.m, &s2, NULL, M)) == MSD_OK;
}

static void check_mass_matrix_derivative(fz_reader *r)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    const int k = read_body_index(r, n);
    fz_pat_fill(dM_buf, sizeof(dM_buf));
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_mass_matrix_derivative(m, s, k, dM_buf));
    snap_check(m, s, NULL);
    (void)note("mass_matrix_derivative", st);
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(dM_buf, sizeof(dM_buf)));
        return;
    }
    FZ_REQUIRE(k >= 1 && k <= n);
    FZ_REQUIRE(fz_pat_is(&dM_buf[dof * dof],
                         sizeof(double) * (size_t)(MSD_MAX_DOF * MSD_MAX_DOF + 1 - dof * dof)));
    FZ_REQUIRE(fz_finite(dM_buf, dof * dof));
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j < i; ++j) {
            FZ_REQUIRE(memcmp(&dM_buf[i * dof + j], &dM_buf[j * dof + i], sizeof(double)) == 0);
        }
    }
    /* M is a trigonometric polynomial of degree 2 in theta_k (inertias of the bodies past joint
     * k turn as R I R^T, first moments and positions as R x): five equally spaced samples
     * M(theta_k + 2 pi j / 5) determine it, and dM/dtheta_k = b1 + 2 b2 with
     * b_m = 2/5 sum_j M_j sin(m phi_j), exactly but for round-off: the samples' errors (a few
     * u of the largest entry F) times sum |coefficients| <= 6, and the applied angles off by
     * u |theta| (|theta| <= 100: below 1e-13 F). Bound: 1e-10 F. */
    const double theta = s->theta[k - 1];
    if (!(fabs(theta) <= 100.0) || !cx.moderate || !cx.consistent) {
        return;
    }
    static double Ms[5][MSD_MAX_DOF * MSD_MAX_DOF];
    if (m->link[k - 1].type == MSD_JOINT_PRISMATIC) {
        /* a slide moves the bodies past joint k along a fixed direction of its parent: M is a
         * polynomial of degree 2 in theta_k (the first moments linear, the second quadratic),
         * and three samples at -h1, 0, h2 (the applied displacements) determine dM/dtheta_k:
         * (h1^2 M(h2) - h2^2 M(-h1) + (h2^2 - h1^2) M(0)) / (h1 h2 (h1 + h2)), exactly but for
         * the samples' round-off (a few u of F) times sum |coefficients| / (h1 + h2), <= 4 at
         * h = 1 m. Bound: 1e-10 F. */
        double h[3];
        if (!mass_at(k, -1.0, Ms[0], &h[0]) || !mass_at(k, 0.0, Ms[1], &h[1]) ||
            !mass_at(k, 1.0, Ms[2], &h[2])) {
            return;
        }
        const double h1 = -h[0], h2 = h[2];
        double F = 0.0;
        for (int j = 0; j < 3; ++j) {
            F = fmax(F, absmax(Ms[j], dof * dof));
        }
        if (!(F >= 1e-250 && F <= 1e250) || !(h1 > 0.5 && h2 > 0.5)) {
            return;
        }
        for (int e = 0; e < dof * dof; ++e) {
            const double d = (h1 * h1 * Ms[2][e] - h2 * h2 * Ms[0][e] +
                              (h2 * h2 - h1 * h1) * Ms[1][e]) /
                             (h1 * h2 * (h1 + h2));
            FZ_NEAR(dM_buf[e], d, 1e-10 * F);
        }
        return;
    }
    double phi[5];
    for (int j = 0; j < 5; ++j) {
        if (!mass_at(k, 2.0 * 3.14159265358979323846 * j / 5.0, Ms[j], &phi[j])) {
            return;
        }
    }
    double F = 0.0;
    for (int j = 0; j < 5; ++j) {
        F = fmax(F, absmax(Ms[j], dof * dof));
    }
    if (!(F >= 1e-250 && F <= 1e250)) {
        return;
    }
    for (int e = 0; e < dof * dof; ++e) {
        double b1 = 0.0, b2 = 0.0;
        for (int j = 0; j < 5; ++j) {
            b1 += Ms[j][e] * sin(phi[j]);
            b2 += Ms[j][e] * sin(2.0 * phi[j]);
        }
        const double d = 0.4 * (b1 + 2.0 * b2);
        FZ_NEAR(dM_buf[e], d, 1e-10 * F);
    }
}

static double C_buf[MSD_MAX_DOF * MSD_MAX_DOF + 1], Md_buf[MSD_MAX_DOF * MSD_MAX_DOF + 1];
static double C2_buf[MSD_MAX_DOF * MSD_MAX_DOF + 1];
static int coriolis_ok;

static void check_coriolis(fz_reader *r)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    const uint8_t sel = fz_u8(r);
    fz_pat_fill(C_buf, sizeof(C_buf));
    fz_pat_fill(Md_buf, sizeof(Md_buf));
    snap_take(m, s, NULL);
    const msd_status st = FZ_STATUS(msd_coriolis_matrix(m, s, C_buf, Md_buf));
    snap_check(m, s, NULL);
    (void)note("coriolis_matrix", st);
    coriolis_ok = st == MSD_OK;
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(C_buf, sizeof(C_buf)) && fz_pat_is(Md_buf, sizeof(Md_buf)));
        return;
    }
    FZ_REQUIRE(cx.rates_st == MSD_OK);
    const size_t rest = sizeof(double) * (size_t)(MSD_MAX_DOF * MSD_MAX_DOF + 1 - dof * dof);
    FZ_REQUIRE(fz_pat_is(&C_buf[dof * dof], rest) && fz_pat_is(&Md_buf[dof * dof], rest));
    FZ_REQUIRE(fz_finite(C_buf, dof * dof) && fz_finite(Md_buf, dof * dof));
    /* C + C^T = Mdot. C = 1/2 Mdot + 1/2 (Y - Y^T) + S is formed entry by entry: C_ij =
     * fl(a + x), C_ji = fl(a - x) with a = 1/2 Mdot_ij exact (Mdot symmetric) and x the skew part
     * (1/2 (Y_ij - Y_ji) off the base block, -S_ij on it, never both; its mirror is -x
     * exactly). So C_ij + C_ji - Mdot_ij = d1 (a + x) + d2 (a - x) with |d| <= u: at most
     * u (|C_ij| + |C_ji|) (1 + u), plus u of the sum formed here, plus 2^-1074 where 1/2 Mdot_ij
     * is subnormal. A real invariant of the construction, entry by entry; a wrong S or Y (not
     * skew) breaks it by the size of the entry. */
    for (int i = 0; i < dof; ++i) {
        for (int j = 0; j <= i; ++j) {
            FZ_REQUIRE(memcmp(&Md_buf[i * dof + j], &Md_buf[j * dof + i], sizeof(double)) == 0);
            const double cij = C_buf[i * dof + j], cji = C_buf[j * dof + i];
            const double err = fabs((cij + cji) - Md_buf[i * dof + j]);
            FZ_REQUIRE(err <= 3.0 * FZ_U * (fabs(cij) + fabs(cji)) + 2.0 * 0x1p-1074);
        }
    }
    /* Mdot = sum_k dM/dtheta_k thetadot_k: each entry a sum of n products, gamma_n sum|.| in
     * either computation */
    for (int k = 1; k <= n; ++k) {
        FZ_REQUIRE(FZ_STATUS(msd_mass_matrix_derivative(m, s, k, dM_all[k - 1])) == MSD_OK);
    }
    for (int e = 0; e < dof * dof; ++e) {
        double x = 0.0, mag = 0.0;
        for (int k = 0; k < n; ++k) {
            x += dM_all[k][e] * cx.V.thetadot[k];
            mag += fabs(dM_all[k][e] * cx.V.thetadot[k]);
        }
        FZ_NEAR(Md_buf[e], x, 2.0 * gam(n) * mag + (double)n * 0x1p-1074);
    }
    if (sel & 1) { /* Mdot NULL: the same C */
        fz_pat_fill(C2_buf, sizeof(C2_buf));
        FZ_REQUIRE(FZ_STATUS(msd_coriolis_matrix(m, s, C2_buf, NULL)) == MSD_OK);
        FZ_REQUIRE(memcmp(C2_buf, C_buf, sizeof(C_buf)) == 0);
    }
}

/* ---- the mass matrix from the point Jacobians ---- */

/* M = sum_k J_k^T diag(m_k 1, R_k I_k R_k^T) J_k with J_k = [J_b J] (msd_point_jacobian) at the
 * centre of mass of body k: an independent construction (inertial components, absolute
 * positions) of msd_mass_matrix (internal joint frames, composite inertias). The terms carry
 * the Jacobians' round-off, u of the positions (|r_0| <= 1e3 m, every slide's |theta_k| <= 1e3
 * m: cx.moderate); allowed: 1e-9 of the sum of the terms' magnitudes, entry by entry, plus
 * 1e-12 of the largest such sum.
 * Held at any revolute angle and any angle between consecutive joint axes (two findings, fixed
 * in 51e07f6, tests/fuzz/findings/README.md: the dynamics turned joint k by the rounded sum
 * fl(theta_k + theta_offset_k), off by u |theta_k| and without the offset beyond 2^53 rad; the
 * frame normal form of nearly parallel axes was off by u / sin(angle), M by 7e-5 of its largest
 * entry at sin 1e-12; now the offset turns by angle sums and the z turn comes from the in-plane
 * block). The checks that compare the dynamics with the kinematics (here, the inverse dynamics
 * and dM/dtheta against M) run where this one held (cx.consistent). */
static double mj_sum[MSD_MAX_DOF * MSD_MAX_DOF], mj_mag[MSD_MAX_DOF * MSD_MAX_DOF];
static int mj_ok; /* mj_mag holds the magnitudes (the inverse dynamics' checks scale by them) */

static void check_mass_from_jacobians(void)
{
    const msd_model *m = cx.m;
    const int n = m->n, dof = cx.dof;
    mj_ok = 0;
    cx.consistent = 0; /* until measured below */
    if (!cx.moderate) {
        return;
    }
    if (cx.kin_st != MSD_OK || cx.mass_st != MSD_OK || !cx.near_origin) {
        return;
    }
    memset(mj_sum, 0, sizeof(mj_sum));
    memset(mj_mag, 0, sizeof(mj_mag));
    for (int k = 0; k <= n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        static double Jb[6][6], J[6][MSD_MAX_LINKS];
        if (FZ_STATUS(msd_point_jacobian(m, cx.s, k, b->com, Jb, J)) != MSD_OK ||
            !fz_finite(&Jb[0][0], 36) || !fz_finite(&J[0][0], 6 * MSD_MAX_LINKS)) {
            return;
        }
        double col[6][MSD_MAX_DOF];
        for (int rr = 0; rr < 6; ++rr) {
            for (int j = 0; j < dof; ++j) {
                col[rr][j] = j < 6 ? Jb[rr][j] : J[rr][j - 6];
            }
        }
        /* R I R^T of the symmetric part of the inertia, as the model uses it (msd_model_build
         * accepts an asymmetry of 1e-9 of the largest entry: 1 kg m^2 beside 1e9) */
        double I[3][3];
        const msd_mat3 *R = &cx.kin.R[k];
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                double x = 0.0;
                for (int a = 0; a < 3; ++a) {
                    for (int c = 0; c < 3; ++c) {
                        const double sym = 0.5 * (b->inertia[a][c] + b->inertia[c][a]);
                        x += R->m[i][a] * sym * R->m[j][c];
                    }
                }
                I[i][j] = x;
            }
        }
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < dof; ++j) {
                double x = 0.0, xm = 0.0;
                for (int rr = 0; rr < 3; ++rr) {
                    const double t = b->mass * col[rr][i] * col[rr][j];
                    x += t;
                    xm += fabs(t);
                    for (int c = 0; c < 3; ++c) {
                        const double w = col[3 + rr][i] * I[rr][c] * col[3 + c][j];
                        x += w;
                        xm += fabs(w);
                    }
                }
                mj_sum[i * dof + j] += x;
                mj_mag[i * dof + j] += xm;
            }
        }
    }
    const double big = absmax(mj_mag, dof * dof);
    /* msd_mass_matrix forms each body's inertia about its joint (parallel axis theorem), so
     * an entry carries u m |c|^2 of a body whose centre of mass is |c| from the joint, however
     * small the entry: a 1e9 kg link 1.7e9 m out on its own axis loses its 1e9 kg m^2 axial
     * inertia in 3e27 (the model's inertia_scale bounds these inertias about the joints) */
    const double iscale = absmax(m->inertia_scale, n + 1);
    for (int e = 0; e < dof * dof; ++e) {
        const double tol = 1e-9 * mj_mag[e] + 1e-12 * big + 32.0 * FZ_U * iscale + 1e-300;
        FZ_NEAR(cx.M[e], mj_sum[e], tol);
    }
    cx.consistent = 1;
    mj_ok = isfinite(big);
}

/* ---- inverse dynamics ---- */

/* Newton-Euler works body by body in inertial components with absolute positions (near the
 * origin, |r_0| <= 1e3 m, they carry 1e-13 m); M works with composite inertias in internal
 * frames. Both are accurate to round-off in norm, not entry by entry: an entry far below the
 * largest one (a base centre of mass 4e43 m from O_0: inertia 3e87 about O_0, products of
 * inertia 6e43) comes out of the rotations into inertial components as u 3e87 noise. So the
 * bound is norm-wise: 1e-9 (|M|_terms sum_j |a_j| + max |q|), |M|_terms the largest of M's terms
 * before they cancel (mj_mag, check_mass_from_jacobians); for the velocity part the same with
 * |V| times the largest angular rate (|w_0| + sum |thetadot_k|), plus max |C| sum |V_j|. */
static double ne_tol(const double *rows_mag, int count)
{
    return 1e-9 * absmax(rows_mag, count) + 1e-290;
}

/* the largest of M's terms times sum_j |x_j| */
static double mj_norm(const double *x)
{
    double s = 0.0;
    for (int j = 0; j < cx.dof; ++j) {
        s += fabs(x[j]);
    }
    return absmax(mj_mag, cx.dof * cx.dof) * s;
}

/* Row i of M times dof 2^-1074: where accelerations or rates are subnormal (or come out so, as a
 * free-floating base's under a 1e214 kg m^2 inertia), Newton-Euler's intermediate products are
 * rounded to the subnormal grid, an absolute error of 2^-1075 each, which the masses and
 * inertias multiply (a relative bound cannot cover it: 1e-109 where the terms are 1e-108). */
static double subnormal_terms(int i)
{
    double s = 0.0;
    for (int j = 0; j < cx.dof; ++j) {
        s += fabs(cx.M[i * cx.dof + j]);
    }
    return (double)cx.dof * s * 0x1p-1074;
}

/* V = [v_0; w_0; thetadot] of the state, and the bound on the velocity terms of the inverse
 * dynamics: |M|_terms |V| times the largest angular rate (|w_0| + sum |thetadot_k|), plus
 * max |C| sum |V_j| (C holds the gyroscopic terms of the bodies and the wheels, which
 * Newton-Euler forms and cancels: with wheel momenta of 1e144 and rates of 1e146 they are
 * 1e290 where the result is 1e279), plus 3 |w_0| sum_i |h_i|: each wheel's w_0 x h_i a_i, of
 * which an evaluation may sum some with the bodies' terms before the wheels' cancel (two wheels
 * on -x and +x with h = -1.8e304 N m s each: one of q(0) and C V lost the base's own
 * I w = 0.80 kg m^2 x 282 rad/s = 227 N m s about x beside them, 471 N m in q(0) where 0.95 was
 * allowed; corpus_inverse_dynamics/regress_cancelling_wheel_momenta) */
static double velocity_terms(double V[MSD_MAX_DOF])
{
    for (int i = 0; i < 3; ++i) {
        V[i] = cx.V.v_base[i];
        V[3 + i] = cx.V.w_base[i];
    }
    double rate = absmax(cx.V.w_base, 3) * 3.0;
    for (int k = 0; k < cx.n; ++k) {
        V[6 + k] = cx.V.thetadot[k];
        rate += fabs(cx.V.thetadot[k]);
    }
    double vsum = 0.0;
    for (int j = 0; j < cx.dof; ++j) {
        vsum += fabs(V[j]);
    }
    double hsum = 0.0;
    for (int i = 0; i < cx.m->n_wheels; ++i) {
        hsum += fabs(cx.s->hw[i]); /* the same in both forms (check_wheel_momenta_kept) */
    }
    const double wmax = absmax(cx.V.w_base, 3);
    /* rate 0 with a base velocity so large that M's terms times it overflow: the first term is
     * 0, not 0 * Inf = NaN (a NaN bound made every comparison's tolerance 1e-290); likewise
     * the wheels' */
    return (rate > 0.0 ? rate * mj_norm(V) : 0.0) + absmax(C_buf, cx.dof * cx.dof) * vsum +
           (wmax > 0.0 && hsum > 0.0 ? 3.0 * wmax * hsum : 0.0);
}

static void read_accel(fz_reader *r, int n, msd_rates *a)
{
    memset(a, 0, sizeof(*a));
    const uint8_t sel = fz_u8(r);
    if (sel < 32) {
        return; /* zero */
    }
    for (int i = 0; i < 3; ++i) {
        a->v_base[i] = fz_real(r, -10.0, 10.0);
        a->w_base[i] = fz_real(r, -10.0, 10.0);
    }
    for (int k = 0; k < n; ++k) {
        a->thetadot[k] = fz_real(r, -10.0, 10.0);
    }
    for (int k = n; k < MSD_MAX_LINKS; ++k) {
        a->thetadot[k] = NAN; /* never read */
    }
}

static void check_inverse_dynamics(fz_reader *r, const msd_loads *ld, fz_cb *cb)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    msd_rates acc, acc0;
    read_accel(r, n, &acc);
    memcpy(&acc0, &acc, sizeof(acc0));
    double q[MSD_MAX_DOF + 1];
    fz_pat_fill(q, sizeof(q));
    snap_take(m, s, ld);
    fz_cb_reset(cb);
    const msd_status st = FZ_STATUS(msd_inverse_dynamics(m, s, &acc, ld, q));
    snap_check(m, s, ld);
    (void)note("inverse_dynamics", st);
    FZ_SAME(&acc, &acc0, sizeof(acc));
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (ld != NULL && cb->failed));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(q, sizeof(q)));
        return;
    }
    FZ_REQUIRE(cx.kin_st == MSD_OK && cx.rates_st == MSD_OK);
    FZ_REQUIRE(fz_pat_is(&q[dof], sizeof(double) * (size_t)(MSD_MAX_DOF + 1 - dof)));
    FZ_REQUIRE(fz_finite(q, dof));
    if (!cx.near_origin || !cx.consistent || cx.mass_st != MSD_OK || !coriolis_ok || !mj_ok ||
        !cx.hw_kept) {
        return;
    }
    /* without loads: q(a) = M a + C V - Q_spring + [0; sum_i -c_i Omega_i a_i; 0] (the wheels'
     * momentum rate; their gyroscopic term is in C V) */
    double qa[MSD_MAX_DOF], q0[MSD_MAX_DOF];
    msd_rates zero;
    memset(&zero, 0, sizeof(zero));
    if (FZ_STATUS(msd_inverse_dynamics(m, s, &acc, NULL, qa)) != MSD_OK ||
        FZ_STATUS(msd_inverse_dynamics(m, s, &zero, NULL, q0)) != MSD_OK) {
        return;
    }
    double a[MSD_MAX_DOF], V[MSD_MAX_DOF];
    for (int i = 0; i < 3; ++i) {
        a[i] = acc.v_base[i];
        a[3 + i] = acc.w_base[i];
    }
    for (int k = 0; k < n; ++k) {
        a[6 + k] = acc.thetadot[k];
    }
    double want1[MSD_MAX_DOF], want0[MSD_MAX_DOF], mag1[MSD_MAX_DOF], mag0[MSD_MAX_DOF];
    const double ma = mj_norm(a), vel = velocity_terms(V);
    for (int i = 0; i < dof; ++i) {
        double x = 0.0, xm = 0.0, y = 0.0, ym = 0.0;
        for (int j = 0; j < dof; ++j) {
            x += cx.M[i * dof + j] * a[j];
            xm += fabs(cx.M[i * dof + j] * a[j]);
            y += C_buf[i * dof + j] * V[j];
            ym += fabs(C_buf[i * dof + j] * V[j]);
        }
        if (i >= 6) {
            const msd_link *l = &m->link[i - 6];
            const double spring = -l->spring_k * (s->theta[i - 6] - l->spring_theta0) -
                                  l->damper_c * V[i];
            y -= spring;
            ym += fabs(spring);
        } else if (i >= 3) {
            for (int w = 0; w < m->n_wheels; ++w) {
                const double t = -m->wheel_friction[w] * cx.V.wheel_rate[w] *
                                 m->wheel_axis[w][i - 3];
                y += t;
                ym += fabs(t);
            }
        }
        want1[i] = x;
        mag1[i] = xm + ma + fabs(qa[i]) + fabs(q0[i]);
        want0[i] = y;
        mag0[i] = ym + vel + fabs(q0[i]);
    }
    const double t1 = ne_tol(mag1, dof) + ne_tol(mag0, dof), t0 = ne_tol(mag0, dof);
    for (int i = 0; i < dof; ++i) {
        const double sub = subnormal_terms(i);
        FZ_NEAR(qa[i] - q0[i], want1[i], t1 + 2.0 * sub);
        FZ_NEAR(q0[i], want0[i], t0 + sub);
    }
}

static void check_inverse_dynamics_ff(fz_reader *r, const msd_loads *ld, fz_cb *cb)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    double thdd[MSD_MAX_LINKS], thdd0[MSD_MAX_LINKS];
    for (int k = 0; k < MSD_MAX_LINKS; ++k) {
        thdd[k] = k < n ? fz_real(r, -10.0, 10.0) : NAN;
    }
    memcpy(thdd0, thdd, sizeof(thdd));
    const uint8_t nulls = fz_u8(r);
    double ab[7], u[MSD_MAX_LINKS + 1];
    fz_pat_fill(ab, sizeof(ab));
    fz_pat_fill(u, sizeof(u));
    /* rarely NULL outputs or accelerations (allowed for thetaddot and u when n = 0) */
    const double *tp = (nulls & 0xe0) == 0xe0 ? NULL : thdd;
    double *up = (nulls & 0xd0) == 0xd0 ? NULL : u;
    double *abp = (nulls & 0xb0) == 0xb0 ? NULL : ab;
    snap_take(m, s, ld);
    fz_cb_reset(cb);
    const msd_status st =
        FZ_STATUS(msd_inverse_dynamics_free_floating(m, s, tp, ld, abp, up));
    snap_check(m, s, ld);
    (void)note("inverse_dynamics_free_floating", st);
    FZ_SAME(thdd, thdd0, sizeof(thdd));
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (ld != NULL && cb->failed));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(ab, sizeof(ab)) && fz_pat_is(u, sizeof(u)));
        return;
    }
    FZ_REQUIRE(abp != NULL && (n == 0 || (tp != NULL && up != NULL)));
    FZ_REQUIRE(cx.kin_st == MSD_OK && cx.rates_st == MSD_OK && cx.mass_st == MSD_OK);
    FZ_REQUIRE(fz_pat_is(&ab[6], sizeof(double)) &&
               fz_pat_is(&u[n], sizeof(double) * (size_t)(MSD_MAX_LINKS + 1 - n)));
    FZ_REQUIRE(fz_finite(ab, 6) && (up == NULL || fz_finite(u, n)));
    if (up == NULL || !cx.near_origin || !cx.consistent || !mj_ok || !coriolis_ok) {
        return;
    }
    /* the full inverse dynamics of [base_accel; thetaddot] with the same loads: no base wrench,
     * the joint torques u (to round-off in the terms of M a and in the velocity terms) */
    msd_rates acc;
    memset(&acc, 0, sizeof(acc));
    memcpy(acc.v_base, ab, sizeof(acc.v_base));
    memcpy(acc.w_base, ab + 3, sizeof(acc.w_base));
    memcpy(acc.thetadot, thdd, sizeof(double) * (size_t)n);
    msd_rates zero;
    memset(&zero, 0, sizeof(zero));
    double q[MSD_MAX_DOF], q0[MSD_MAX_DOF];
    fz_cb_reset(cb);
    const msd_status s1 = FZ_STATUS(msd_inverse_dynamics(m, s, &acc, ld, q));
    fz_cb_reset(cb);
    const msd_status s0 = FZ_STATUS(msd_inverse_dynamics(m, s, &zero, ld, q0));
    if (s1 != MSD_OK || s0 != MSD_OK) {
        return;
    }
    double mag[MSD_MAX_DOF], a[MSD_MAX_DOF];
    for (int j = 0; j < dof; ++j) {
        a[j] = j < 6 ? ab[j] : thdd[j - 6];
    }
    double V[MSD_MAX_DOF];
    const double ma = mj_norm(a), vel = velocity_terms(V);
    for (int i = 0; i < dof; ++i) {
        double x = fabs(q[i]) + fabs(q0[i]) + (i >= 6 ? fabs(u[i - 6]) : 0.0) + ma + vel;
        for (int j = 0; j < dof; ++j) {
            x += fabs(cx.M[i * dof + j] * a[j]);
        }
        mag[i] = x;
    }
    const double tol = ne_tol(mag, dof);
    for (int i = 0; i < dof; ++i) {
        FZ_NEAR(q[i], i < 6 ? 0.0 : u[i - 6], tol + 2.0 * subnormal_terms(i));
    }
}

/* ---- linearisation ---- */

static double lin_A[MSD_LIN_MAX_X * MSD_LIN_MAX_X + 1];
static double lin_B[MSD_LIN_MAX_X * MSD_LIN_MAX_U + 1];
static double lin_f[MSD_LIN_MAX_X + 1];
static msd_work lin_work;

static void check_linear_sizes(const msd_model *m, int built)
{
    int nx, nu;
    fz_pat_fill(&nx, sizeof(nx));
    fz_pat_fill(&nu, sizeof(nu));
    const msd_status st = FZ_STATUS(msd_linear_sizes(m, &nx, &nu));
    if (!built) {
        FZ_REQUIRE(st != MSD_OK && fz_pat_is(&nx, sizeof(nx)) && fz_pat_is(&nu, sizeof(nu)));
        return;
    }
    FZ_REQUIRE(st == MSD_OK);
    FZ_REQUIRE(nx == 13 + 2 * m->n + m->n_wheels && nu == 6 + m->n + m->n_wheels);
    FZ_REQUIRE(nx <= MSD_LIN_MAX_X && nu <= MSD_LIN_MAX_U);
    int x = 0;
    fz_pat_fill(&x, sizeof(x));
    FZ_REQUIRE(FZ_STATUS(msd_linear_sizes(m, &x, NULL)) == MSD_ERR_NULL);
    FZ_REQUIRE(FZ_STATUS(msd_linear_sizes(m, NULL, &x)) == MSD_ERR_NULL);
    FZ_REQUIRE(fz_pat_is(&x, sizeof(x)));
}

/* msd_step_jacobians with the fuzzed loads, RK4 or fixed-step RK45: it fails where msd_step
 * fails, with its status; on success next is msd_step's state bit for bit and Phi, Gamma are
 * finite and written only in their nx x nx and nx x nu entries; on failure nothing is written
 * (the stage linearisations may fail where the step did not: a stage derivative that is not
 * finite when a column moves, a callback that fails later). */
static msd_step_jacobian_work jac_work;
static msd_work jac_step_work;

static void check_step_jacobians(fz_reader *r, const msd_loads *ld, fz_cb *cb)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int nx = 13 + 2 * m->n + m->n_wheels, nu = 6 + m->n + m->n_wheels;
    msd_step_options o = msd_step_options_default();
    o.method = (fz_u8(r) & 1) ? MSD_RK45 : MSD_RK4;
    const double dt = fz_real(r, 1e-4, 0.1);
    static msd_state next;
    fz_pat_fill(lin_A, sizeof(lin_A));
    fz_pat_fill(lin_B, sizeof(lin_B));
    fz_pat_fill(&next, sizeof(next));
    snap_take(m, s, ld);
    fz_cb_reset(cb);
    const msd_status st =
        FZ_STATUS(msd_step_jacobians(m, s, ld, dt, &o, MSD_LINEARIZE_AUTO, &jac_work, lin_A,
                                     lin_B, &next));
    snap_check(m, s, ld);
    (void)note("step_jacobians", st);
    msd_state stepped = *s;
    fz_cb_reset(cb);
    const msd_status st_step = FZ_STATUS(msd_step(m, &stepped, ld, dt, &o, &jac_step_work, NULL));
    FZ_REQUIRE(st_step == MSD_OK || st == st_step);
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(lin_A, sizeof(lin_A)) && fz_pat_is(lin_B, sizeof(lin_B)) &&
                   fz_pat_is(&next, sizeof(next)));
        return;
    }
    FZ_REQUIRE(st_step == MSD_OK && memcmp(&next, &stepped, sizeof(next)) == 0);
    FZ_REQUIRE(fz_pat_is(&lin_A[nx * nx], sizeof(lin_A) - sizeof(double) * (size_t)(nx * nx)));
    FZ_REQUIRE(fz_pat_is(&lin_B[nx * nu], sizeof(lin_B) - sizeof(double) * (size_t)(nx * nu)));
    FZ_REQUIRE(fz_finite(lin_A, nx * nx) && fz_finite(lin_B, nx * nu));
}

/* msd_gravity_load_tangent at the fuzzed (possibly hostile) state, one column and the J2 flag
 * taken from bits of the state already read (the input format is unchanged): 0 with finite
 * derivatives and nothing past body n, or a status (never 1, "not given") with dloads as
 * given; the columns gravity does not see give 0 and leave dloads as given; where the loads
 * themselves fail, so does the tangent. */
static void check_gravity_tangent(void)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    uint64_t bits;
    memcpy(&bits, &s->r_inertial[0], sizeof(bits));
    const int column = (int)((bits >> 3) % (uint64_t)(nx + nu));
    msd_gravity g;
    FZ_REQUIRE(msd_gravity_earth(&g) == MSD_OK);
    g.use_j2 = (int)((bits >> 11) & 1u);
    msd_state seen = *s; /* the tangent sees the state as a callback does */
    const double qq = seen.q_base[0] * seen.q_base[0] + seen.q_base[1] * seen.q_base[1] +
                      seen.q_base[2] * seen.q_base[2] + seen.q_base[3] * seen.q_base[3];
    if (qq > 0.0 && isfinite(qq)) {
        for (int i = 0; i < 4; ++i) {
            seen.q_base[i] /= sqrt(qq);
        }
    }
    msd_loads dl, given, loads;
    FZ_REQUIRE(msd_loads_zero(&dl) == MSD_OK);
    given = dl;
    msd_rates none;
    memset(&none, 0, sizeof(none));
    const int rc = msd_gravity_load_tangent(m, &seen, &none, column, &dl, &g);
    FZ_REQUIRE(rc != 1);
    const int sees = column >= 6 + n && column < 13 + 2 * n;
    if (!sees || rc != 0) {
        FZ_REQUIRE(rc == 0 || sees);
        FZ_SAME(&dl, &given, sizeof(dl));
        return;
    }
    FZ_REQUIRE(fz_finite(dl.accel_inertial, 3));
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        FZ_REQUIRE(k <= n ? fz_finite(dl.force[k], 3) && fz_finite(dl.moment[k], 3)
                          : memcmp(dl.force[k], given.force[k], sizeof(dl.force[k])) == 0 &&
                                memcmp(dl.moment[k], given.moment[k], sizeof(dl.moment[k])) == 0);
    }
    FZ_REQUIRE(msd_loads_zero(&loads) == MSD_OK);
    FZ_REQUIRE(FZ_STATUS(msd_gravity_loads(&g, m, &seen, &loads)) == MSD_OK);
}

static void check_linearize(fz_reader *r, const msd_loads *ld, fz_cb *cb)
{
    check_gravity_tangent();
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n;
    const int nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    const int with_f = fz_u8(r) & 1;
    fz_pat_fill(lin_A, sizeof(lin_A));
    fz_pat_fill(lin_B, sizeof(lin_B));
    fz_pat_fill(lin_f, sizeof(lin_f));
    snap_take(m, s, ld);
    fz_cb_reset(cb);
    const msd_status st =
        FZ_STATUS(msd_linearize(m, s, ld, lin_A, lin_B, with_f ? lin_f : NULL));
    snap_check(m, s, ld);
    (void)note("linearize", st);
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (ld != NULL && cb->failed));
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(lin_A, sizeof(lin_A)) && fz_pat_is(lin_B, sizeof(lin_B)) &&
                   fz_pat_is(lin_f, sizeof(lin_f)));
        return;
    }
    FZ_REQUIRE(fz_pat_is(&lin_A[nx * nx], sizeof(lin_A) - sizeof(double) * (size_t)(nx * nx)));
    FZ_REQUIRE(fz_pat_is(&lin_B[nx * nu], sizeof(lin_B) - sizeof(double) * (size_t)(nx * nu)));
    FZ_REQUIRE(fz_finite(lin_A, nx * nx) && fz_finite(lin_B, nx * nu));
    if (!with_f) {
        FZ_REQUIRE(fz_pat_is(lin_f, sizeof(lin_f)));
        return;
    }
    FZ_REQUIRE(fz_pat_is(&lin_f[nx], sizeof(lin_f) - sizeof(double) * (size_t)nx));
    FZ_REQUIRE(fz_finite(lin_f, nx));
    /* f is the derivative of msd_derivatives, in the documented order, bit for bit */
    msd_state d;
    fz_cb_reset(cb);
    FZ_REQUIRE(FZ_STATUS(msd_derivatives(m, s, ld, &lin_work, &d)) == MSD_OK);
    double want[MSD_LIN_MAX_X];
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        want[k++] = d.P0[i];
    }
    for (int i = 0; i < 3; ++i) {
        want[k++] = d.H0[i];
    }
    for (int i = 0; i < n; ++i) {
        want[k++] = d.Ha[i];
    }
    for (int i = 0; i < 3; ++i) {
        want[k++] = d.r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        want[k++] = d.q_base[i];
    }
    for (int i = 0; i < n; ++i) {
        want[k++] = d.theta[i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        want[k++] = d.hw[i];
    }
    FZ_REQUIRE(k == nx && memcmp(want, lin_f, sizeof(double) * (size_t)nx) == 0);
    check_step_jacobians(r, ld, cb);
}

/* ---- second-order form ---- */

static msd_second_order so_out;

static void check_second_order(fz_reader *r, const msd_loads *ld, fz_cb *cb)
{
    const msd_model *m = cx.m;
    const msd_state *s = cx.s;
    const int n = m->n, dof = cx.dof;
    fz_pat_fill(&so_out, sizeof(so_out));
    snap_take(m, s, ld);
    fz_cb_reset(cb);
    const msd_status st = FZ_STATUS(msd_second_order_form(m, s, ld, &so_out));
    snap_check(m, s, ld);
    (void)note("second_order_form", st);
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (ld != NULL && cb->failed));
    /* the rates of the reference (the PAPER form of the state) */
    msd_state paper;
    memcpy(&paper, s, sizeof(paper));
    msd_rates V;
    msd_status sr = FZ_STATUS(msd_state_convert(m, &paper, MSD_FORM_PAPER));
    if (sr == MSD_OK) {
        sr = FZ_STATUS(msd_rates_get(m, &paper, NULL, &V));
    }
    int steady = 1;
    if (sr == MSD_OK) {
        const double wn = sqrt(V.w_base[0] * V.w_base[0] + V.w_base[1] * V.w_base[1] +
                               V.w_base[2] * V.w_base[2]);
        for (int k = 0; k < n; ++k) {
            steady &= fabs(V.thetadot[k]) <= 1e-9 * (1.0 + wn);
        }
    }
    if (st == MSD_ERR_NOT_STEADY) {
        FZ_REQUIRE(sr == MSD_OK && !steady);
    }
    if (st == MSD_ERR_UNSUPPORTED) {
        FZ_REQUIRE(m->n_wheels > 0);
    }
    if (st != MSD_OK) {
        FZ_REQUIRE(fz_pat_is(&so_out, sizeof(so_out)));
        return;
    }
    FZ_REQUIRE(sr == MSD_OK && steady && cx.mass_st == MSD_OK);
    const int f = so_out.f;
    FZ_REQUIRE(f == 3 + n && so_out.nu == 6 + n);
    FZ_REQUIRE(memcmp(so_out.omega, V.w_base, sizeof(so_out.omega)) == 0);
    const double mass = m->mass_composite[0];
    for (int i = 0; i < f; ++i) {
        FZ_REQUIRE(isfinite(so_out.h0[i]) && fz_finite(so_out.H[i], so_out.nu));
        for (int j = 0; j < f; ++j) {
            FZ_REQUIRE(isfinite(so_out.M[i][j]) && isfinite(so_out.D[i][j]) &&
                       isfinite(so_out.G[i][j]) && isfinite(so_out.K[i][j]) &&
                       isfinite(so_out.N[i][j]));
            FZ_REQUIRE(so_out.M[i][j] == so_out.M[j][i]);
            FZ_REQUIRE(so_out.D[i][j] == so_out.D[j][i]);
            FZ_REQUIRE(so_out.K[i][j] == so_out.K[j][i]);
            FZ_REQUIRE(so_out.G[i][j] == -so_out.G[j][i]);
            FZ_REQUIRE(so_out.N[i][j] == -so_out.N[j][i]);
            /* the Schur complement of the translational block of M, its products in long
             * double (x87: their exponent range holds m_ia m_aj, which underflows in double
             * for a tiny mass, where the library divides first) */
            long double x = cx.M[(3 + i) * dof + 3 + j], mag = fabsl(x);
            for (int a = 0; a < 3; ++a) {
                const long double t =
                    (long double)cx.M[(3 + i) * dof + a] * cx.M[a * dof + 3 + j] / mass;
                x -= t;
                mag += fabsl(t);
            }
            FZ_NEAR(so_out.M[i][j], (double)x, 2.0 * gam(6) * (double)mag + 1e-300);
        }
    }
    check_so_eigenvalues(&so_out);
    /* and broken copies: a bad f, a matrix that is not positive definite, a NaN */
    memcpy(&so_in, &so_out, sizeof(so_in));
    const uint8_t how = fz_u8(r);
    switch (how % 4) {
    case 0: so_in.f = (how & 4) ? 0 : ((how & 8) ? -1 : MSD_SO_MAX + 1); break;
    case 1: so_in.M[f - 1][f - 1] = -so_in.M[f - 1][f - 1]; break;
    case 2: so_in.K[how % (unsigned)f][0] = (how & 4) ? NAN : INFINITY; break;
    default: return;
    }
    double re[2 * MSD_SO_MAX], im[2 * MSD_SO_MAX];
    fz_pat_fill(re, sizeof(re));
    fz_pat_fill(im, sizeof(im));
    const msd_status sb = FZ_STATUS(msd_second_order_eigenvalues(&so_in, re, im));
    FZ_REQUIRE(sb != MSD_OK && fz_pat_is(re, sizeof(re)) && fz_pat_is(im, sizeof(im)));
}

/* ---- calls that must fail: a model that was not built, NULL arguments, a bad state ---- */

static void check_refused(const msd_model *m, const msd_state *s, const char *why)
{
    static msd_kinematics kin;
    static msd_free_floating ff;
    static double big[MSD_LIN_MAX_X * MSD_LIN_MAX_X];
    static double big2[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    static msd_second_order so;
    double v[3], w[3], R[3][3], Jb[6][6], J[6][MSD_MAX_LINKS], q[MSD_MAX_DOF], u[MSD_MAX_LINKS];
    double ab[6];
    const double th[MSD_MAX_LINKS] = {0.0};
    msd_rates acc;
    memset(&acc, 0, sizeof(acc));
    fz_pat_fill(&kin, sizeof(kin));
    fz_pat_fill(&ff, sizeof(ff));
    fz_pat_fill(big, sizeof(big));
    fz_pat_fill(big2, sizeof(big2));
    fz_pat_fill(&so, sizeof(so));
    fz_pat_fill(v, sizeof(v));
    fz_pat_fill(w, sizeof(w));
    fz_pat_fill(R, sizeof(R));
    fz_pat_fill(Jb, sizeof(Jb));
    fz_pat_fill(J, sizeof(J));
    fz_pat_fill(q, sizeof(q));
    fz_pat_fill(u, sizeof(u));
    fz_pat_fill(ab, sizeof(ab));
    int bad = 0;
    bad |= FZ_STATUS(msd_kinematics_compute(m, s, &kin)) == MSD_OK;
    bad |= FZ_STATUS(msd_point_pose(m, s, 0, NULL, v, R)) == MSD_OK;
    bad |= FZ_STATUS(msd_point_velocity(m, s, 0, NULL, v, w)) == MSD_OK;
    bad |= FZ_STATUS(msd_point_jacobian(m, s, 0, NULL, Jb, J)) == MSD_OK;
    bad |= FZ_STATUS(msd_generalized_jacobian(m, s, 0, NULL, &ff)) == MSD_OK;
    bad |= FZ_STATUS(msd_inverse_dynamics(m, s, &acc, NULL, q)) == MSD_OK;
    bad |= FZ_STATUS(msd_inverse_dynamics_free_floating(m, s, th, NULL, ab, u)) == MSD_OK;
    bad |= FZ_STATUS(msd_mass_matrix_derivative(m, s, 1, big)) == MSD_OK;
    bad |= FZ_STATUS(msd_coriolis_matrix(m, s, big, big2)) == MSD_OK;
    bad |= FZ_STATUS(msd_linearize(m, s, NULL, big, big2, big2)) == MSD_OK;
    bad |= FZ_STATUS(msd_step_jacobians(m, s, NULL, 0.01, NULL, MSD_LINEARIZE_AUTO, &jac_work,
                                        big, big2, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_second_order_form(m, s, NULL, &so)) == MSD_OK;
    if (bad) {
        fz_fail(__FILE__, __LINE__, why);
    }
    FZ_REQUIRE(fz_pat_is(&kin, sizeof(kin)) && fz_pat_is(&ff, sizeof(ff)));
    FZ_REQUIRE(fz_pat_is(&so, sizeof(so)));
    FZ_REQUIRE(fz_pat_is(big, sizeof(big)) && fz_pat_is(big2, sizeof(big2)));
    FZ_REQUIRE(fz_pat_is(v, sizeof(v)) && fz_pat_is(w, sizeof(w)) && fz_pat_is(R, sizeof(R)));
    FZ_REQUIRE(fz_pat_is(Jb, sizeof(Jb)) && fz_pat_is(J, sizeof(J)) && fz_pat_is(q, sizeof(q)));
    FZ_REQUIRE(fz_pat_is(u, sizeof(u)) && fz_pat_is(ab, sizeof(ab)));
}

/* NULL for each required pointer of a valid call */
static void check_nulls(const msd_model *m, const msd_state *s)
{
    double x[MSD_MAX_DOF * MSD_MAX_DOF];
    double big[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    msd_rates acc;
    memset(&acc, 0, sizeof(acc));
    fz_pat_fill(x, sizeof(x));
    fz_pat_fill(big, sizeof(big));
    int bad = 0;
    bad |= FZ_STATUS(msd_kinematics_compute(m, s, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_kinematics_compute(NULL, s, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_point_pose(m, NULL, 0, NULL, x, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_generalized_jacobian(m, s, 0, NULL, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_inverse_dynamics(m, s, NULL, NULL, x)) == MSD_OK;
    bad |= FZ_STATUS(msd_inverse_dynamics(m, s, &acc, NULL, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_inverse_dynamics_free_floating(m, s, x, NULL, NULL, x + 8)) == MSD_OK;
    bad |= FZ_STATUS(msd_mass_matrix_derivative(m, s, 1, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_coriolis_matrix(m, s, NULL, x)) == MSD_OK;
    bad |= FZ_STATUS(msd_linearize(m, s, NULL, NULL, big, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_linearize(m, s, NULL, big, NULL, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_step_jacobians(m, s, NULL, 0.01, NULL, MSD_LINEARIZE_AUTO, NULL, big,
                                        x, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_step_jacobians(m, s, NULL, 0.01, NULL, MSD_LINEARIZE_AUTO, &jac_work,
                                        NULL, x, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_step_jacobians(m, s, NULL, 0.01, NULL, MSD_LINEARIZE_AUTO, &jac_work,
                                        big, NULL, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_second_order_form(m, s, NULL, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_singular_values(NULL, 1, 1, 1, x)) == MSD_OK;
    bad |= FZ_STATUS(msd_singular_values(x, 1, 1, 1, NULL)) == MSD_OK;
    bad |= FZ_STATUS(msd_eigenvalues(NULL, 1, 1, x, x + 1)) == MSD_OK;
    bad |= FZ_STATUS(msd_eigenvalues(big, 1, 1, NULL, x)) == MSD_OK;
    bad |= FZ_STATUS(msd_second_order_eigenvalues(NULL, x, x + 1)) == MSD_OK;
    if (bad) {
        fz_fail(__FILE__, __LINE__, "a NULL argument accepted");
    }
    FZ_REQUIRE(fz_pat_is(x, sizeof(x)) && fz_pat_is(big, sizeof(big)));
}

/* ---- the model path ---- */

static msd_model rb_model;
static msd_state rb_state;
static msd_loads rb_loads;
static fz_cb rb_cb;

/* The model of n links, its wheels, form and rate method (header bytes 2 and 3), the state and
 * the loads of a model-path input, and the context of the checks (cx). A model that was not
 * built, or a state msd_base_position refuses, is checked to be refused by every function;
 * then there is nothing more to check (0). Otherwise 1, and *ld: the loads to use or NULL. */
static int setup(fz_reader *r, int n, const uint8_t hdr[4], const msd_loads **ld)
{
    static msd_model pattern;
    static msd_link links[MSD_MAX_LINKS];
    static fz_topo topo;
    msd_body base;
    fz_topo_split(r, &topo); /* a tree: the tail of the input (fuzz_common.h) */
    fz_read_tree_bodies(r, &FZ_ROBOTICS, n, &base, links, &topo);
    fz_pat_fill(&pattern, sizeof(pattern));
    memcpy(&rb_model, &pattern, sizeof(rb_model));
    if (fz_dump_on()) {
        fprintf(stderr, "model path: n = %d, header %02x %02x %02x %02x\n", n, hdr[0], hdr[1],
                hdr[2], hdr[3]);
    }
    fz_dump_model(&base, links, n);
    if (fz_build(&rb_model, &base, links, &topo, n) != MSD_OK) {
        memset(&rb_state, 0, sizeof(rb_state));
        rb_state.q_base[0] = 1.0;
        check_refused(&rb_model, &rb_state, "a model that was not built accepted");
        check_linear_sizes(&rb_model, 0);
        return 0;
    }
    const int wheels = hdr[2] % (MSD_MAX_WHEELS + 1);
    for (int i = 0; i < wheels; ++i) {
        double axis[3];
        fz_axis(r, axis);
        const double inertia = fz_real(r, 1e-4, 10.0);
        const double friction = (hdr[2] & 0x80) && (fz_u8(r) & 1) ? fz_real(r, 0.0, 1.0) : 0.0;
        (void)FZ_STATUS(msd_model_add_wheel(&rb_model, axis, inertia, friction));
    }
    const uint8_t flags = hdr[3];
    FZ_REQUIRE(FZ_STATUS(msd_model_set_form(&rb_model, (flags & 1) ? MSD_FORM_ORBIT
                                                                   : MSD_FORM_PAPER)) == MSD_OK);
    static const msd_rates_method METHODS[4] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED,
                                                MSD_RATES_AUTO, MSD_RATES_CHOLESKY};
    FZ_REQUIRE(FZ_STATUS(msd_model_set_rates_method(&rb_model, METHODS[(flags >> 1) & 3])) ==
               MSD_OK);
    fz_read_state(r, &FZ_ROBOTICS, &rb_model, (flags >> 3) & 3, &rb_state);
    if (fz_dump_on()) {
        fprintf(stderr, "state: form %d q %.17g %.17g %.17g %.17g\n  theta", rb_state.form,
                rb_state.q_base[0], rb_state.q_base[1], rb_state.q_base[2], rb_state.q_base[3]);
        for (int k = 0; k < rb_model.n; ++k) {
            fprintf(stderr, " %.17g", rb_state.theta[k]);
        }
        fputc('\n', stderr);
    }
    fz_read_loads(r, &FZ_ROBOTICS, &rb_model, &rb_loads, &rb_cb);
    *ld = (flags & 0x20) ? &rb_loads : NULL;

    check_linear_sizes(&rb_model, 1);
    memset(&cx, 0, sizeof(cx));
    mj_ok = 0; /* until the checks that set them run on this input */
    coriolis_ok = 0;
    cx.m = &rb_model;
    cx.s = &rb_state;
    cx.n = rb_model.n;
    cx.dof = 6 + rb_model.n;
    cx.rates_st = FZ_STATUS(msd_rates_get(&rb_model, &rb_state, NULL, &cx.V));
    cx.mass_st = FZ_STATUS(msd_mass_matrix(&rb_model, &rb_state, NULL, cx.M));
    const msd_status sb = FZ_STATUS(msd_base_position(&rb_model, &rb_state, NULL, cx.r0));
    cx.near_origin = sb == MSD_OK && absmax(cx.r0, 3) <= 1e3;
    cx.moderate = 1; /* the slides keep the bodies near the origin; revolute angles: any */
    for (int k = 1; k <= rb_model.n; ++k) {
        cx.moderate &= rb_model.link[k - 1].type != MSD_JOINT_PRISMATIC ||
                       fabs(rb_state.theta[k - 1]) <= 1e3;
    }
    check_wheel_momenta_kept();
    if (sb != MSD_OK) {
        check_refused(&rb_model, &rb_state, "a state that msd_base_position refuses accepted");
        return 0;
    }
    return 1;
}

/* the four header bytes (byte 0: the path of fuzz_robotics, the matrix target's function) */
static void read_header(fz_reader *r, uint8_t hdr[4])
{
    FZ_REQUIRE(msd_capacity() == MSD_MAX_LINKS);
    for (int i = 0; i < 4; ++i) {
        hdr[i] = fz_u8(r);
    }
}

/* The checks of the model path, in the order they read their bytes; a target runs some. */
enum {
    KINEMATICS = 1,          /* msd_kinematics_compute */
    MASS_FROM_JACOBIANS = 2, /* msd_mass_matrix = sum J^T diag(m, I) J (sets cx.consistent) */
    POINT = 4,               /* msd_point_pose, msd_point_velocity, msd_point_jacobian */
    GENERALIZED = 8,         /* msd_generalized_jacobian, msd_singular_values of J_g */
    MASS_DERIVATIVE = 16,    /* msd_mass_matrix_derivative */
    CORIOLIS = 32,           /* msd_coriolis_matrix */
    INVERSE_DYNAMICS = 64,   /* msd_inverse_dynamics, msd_inverse_dynamics_free_floating */
    LINEARIZE = 128,         /* msd_linearize */
    SECOND_ORDER = 256       /* msd_second_order_form, msd_second_order_eigenvalues */
};

static void model_checks(fz_reader *r, int checks, const msd_loads *ld)
{
    if (checks & KINEMATICS) {
        check_kinematics();
    }
    if (checks & MASS_FROM_JACOBIANS) {
        check_mass_from_jacobians();
    }
    if (checks & POINT) {
        check_point_pose(r);
        check_point_velocity_and_jacobian(r);
    }
    if (checks & GENERALIZED) {
        check_generalized_jacobian(r);
    }
    if (checks & MASS_DERIVATIVE) {
        check_mass_matrix_derivative(r);
    }
    if (checks & CORIOLIS) {
        check_coriolis(r);
    }
    if (checks & INVERSE_DYNAMICS) {
        check_inverse_dynamics(r, ld, &rb_cb);
        check_inverse_dynamics_ff(r, ld, &rb_cb);
    }
    if (checks & LINEARIZE) {
        check_linearize(r, ld, &rb_cb);
    }
    if (checks & SECOND_ORDER) {
        check_second_order(r, ld, &rb_cb);
    }
    check_nulls(&rb_model, &rb_state);
}

/* A fast model-path target: n biased small (fz_n_small(byte, top, small)), header byte 0
 * and flag bits 6, 7 unused, the checks in `checks` (with those they build on). */
static int fast_target(const uint8_t *data, size_t size, int top, int small, int checks)
{
    fz_reader r = {data, size, 0};
    uint8_t hdr[4];
    read_header(&r, hdr);
    const msd_loads *ld = NULL;
    if (setup(&r, fz_n_small(hdr[1], top, small), hdr, &ld)) {
        model_checks(&r, checks, ld);
    }
    return 0;
}

/* ---- the matrix path ---- */

static uint64_t mix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* uniform in [-1, 1) */
static double rnd(uint64_t *s)
{
    return (double)(mix(s) >> 11) * 0x1p-52 - 1.0;
}

/* rows x cols into a (row stride ld): a structure chosen by mode, then a few entries
 * overwritten by anything and everything scaled by a power of two */
static void read_matrix(fz_reader *r, uint8_t mode, int rows, int cols, int ld, double *a)
{
    uint64_t seed = 0;
    for (int i = 0; i < 4; ++i) {
        seed = (seed << 8) | fz_u8(r);
    }
#define AT(i, j) a[(size_t)(i) * (size_t)ld + (size_t)(j)]
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < ld; ++j) {
            AT(i, j) = j < cols ? 0.0 : -7.0; /* padding: must not matter */
        }
    }
    const int nmin = rows < cols ? rows : cols;
    switch (mode % 10) {
    case 0: /* dense, every entry from the bytes */
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j < cols; ++j) {
                AT(i, j) = fz_real(r, -1.0, 1.0);
            }
        }
        break;
    case 1: { /* graded: D1 X D2 with row and column scales 2^(-60..60): far from normal */
        int rs[MSD_EIG_MAX], cs[MSD_EIG_MAX];
        for (int i = 0; i < rows; ++i) {
            rs[i] = (int)(fz_u8(r) % 121) - 60;
        }
        for (int j = 0; j < cols; ++j) {
            cs[j] = (int)(fz_u8(r) % 121) - 60;
        }
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j < cols; ++j) {
                AT(i, j) = ldexp(rnd(&seed), rs[i] + cs[j]);
            }
        }
        break;
    }
    case 2: /* symmetric */
    case 3: /* skew-symmetric plus a diagonal */
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j <= i && j < cols; ++j) {
                const double x = rnd(&seed);
                AT(i, j) = x;
                if (j < rows && i < cols) {
                    AT(j, i) = (mode % 10 == 2 || i == j) ? x : -x;
                }
            }
        }
        break;
    case 4: /* upper triangular */
        for (int i = 0; i < rows; ++i) {
            for (int j = i; j < cols; ++j) {
                AT(i, j) = i == j ? fz_real(r, -2.0, 2.0) : rnd(&seed);
            }
        }
        break;
    case 5: /* companion matrix of a polynomial from the bytes */
        for (int j = 0; j < cols; ++j) {
            AT(0, j) = fz_real(r, -3.0, 3.0);
        }
        for (int i = 1; i < rows && i - 1 < cols; ++i) {
            AT(i, i - 1) = 1.0;
        }
        break;
    case 6: { /* signed permutations and plane rotations: moduli all equal (ties) */
        const int shift = 1 + fz_u8(r) % (uint8_t)(cols > 1 ? cols - 1 : 1);
        for (int i = 0; i < rows; ++i) {
            if (i < cols) {
                AT(i, (i + shift) % cols) = (fz_u8(r) & 1) ? -1.0 : 1.0;
            }
        }
        const uint8_t rot = fz_u8(r);
        if (rot & 1) { /* 2 x 2 rotation blocks; the same angle in all of them (bit 1): repeated
                        * conjugate pairs */
            const double t0 = 3.0 * rnd(&seed);
            for (int i = 0; i + 1 < nmin; i += 2) {
                const double t = (rot & 2) ? t0 : 3.0 * rnd(&seed);
                memset(&AT(i, 0), 0, sizeof(double) * (size_t)cols);
                memset(&AT(i + 1, 0), 0, sizeof(double) * (size_t)cols);
                AT(i, i) = cos(t);
                AT(i, i + 1) = -sin(t);
                AT(i + 1, i) = sin(t);
                AT(i + 1, i + 1) = cos(t);
            }
        }
        break;
    }
    case 7: { /* Jordan blocks of sizes from the bytes, perturbed by 2^-(0..60) */
        const double eps = ldexp(1.0, -(int)(fz_u8(r) % 61));
        for (int i = 0; i < nmin; ++i) {
            AT(i, i) = fz_real(r, -2.0, 2.0);
            if (i + 1 < cols && (fz_u8(r) & 3)) {
                AT(i, i + 1) = 1.0;
                if (i + 1 < nmin) {
                    AT(i + 1, i + 1) = AT(i, i);
                }
            }
        }
        AT(rows - 1, 0) += eps * rnd(&seed);
        break;
    }
    case 8: /* diagonal */
        for (int i = 0; i < nmin; ++i) {
            AT(i, i) = fz_real(r, -2.0, 2.0);
        }
        break;
    default: { /* sparse: a few entries from the bytes */
        const int k = 1 + fz_u8(r) % 16;
        for (int t = 0; t < k; ++t) {
            const int i = fz_u8(r) % (uint8_t)rows, j = fz_u8(r) % (uint8_t)cols;
            AT(i, j) = fz_real(r, -1.0, 1.0);
        }
        break;
    }
    }
    const uint8_t over = fz_u8(r);
    for (int t = 0; t < over % 4; ++t) { /* a few entries: anything */
        const int i = fz_u8(r) % (uint8_t)rows, j = fz_u8(r) % (uint8_t)cols;
        AT(i, j) = fz_real(r, -1.0, 1.0);
    }
    if (over & 0x80) { /* the whole matrix times 2^e, e in -1074..1023 */
        const int e = (int)(fz_u16(r) % 2098) - 1074;
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j < cols; ++j) {
                AT(i, j) = ldexp(AT(i, j), e);
            }
        }
    }
#undef AT
}

static void dump_matrix(const char *what, const double *a, int rows, int cols, int ld)
{
    if (!fz_dump_on()) {
        return;
    }
    fprintf(stderr, "%s: %d x %d, ld %d\n", what, rows, cols, ld);
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            fprintf(stderr, " %.17g", a[(size_t)i * (size_t)ld + (size_t)j]);
        }
        fputc('\n', stderr);
    }
}

/* A size 1..max from a byte: 250..255 invalid (0, -1, INT_MIN, INT_MAX, max + 1); small = 0:
 * 1 + byte % max; small > 0 (fuzz_matrix): bytes below small as before (1 + byte, so that the
 * seeds of fuzz_robotics at those sizes replay), 246..249 max, 3/4, 1/2 and 1/3 of it (rarely:
 * an eigenvalue problem of size 38 costs a hundred of size 8), the others 1..small */
static int read_size(uint8_t b, int max, int small)
{
    if (b >= 250) {
        static const int BAD[] = {0, -1, INT_MIN, INT_MAX};
        return b < 254 ? BAD[b - 250] : max + 1;
    }
    if (small == 0 || b < small) {
        return 1 + b % max;
    }
    if (b >= 246) {
        const int large[4] = {max, 3 * max / 4, max / 2, max / 3};
        return large[b - 246];
    }
    return 1 + (b - small) % small;
}

static void matrix_path(fz_reader *r, const uint8_t hdr[4], int small)
{
    const int target = (hdr[0] >> 2) % 3;
    if (target == 0) { /* msd_eigenvalues */
        const int n = read_size(hdr[1], MSD_EIG_MAX, small);
        const int ok = n >= 1 && n <= MSD_EIG_MAX;
        int ld = ok ? n + (int)(hdr[2] % 4) : ((hdr[2] & 1) ? 1 : MSD_EIG_MAX);
        if (ok && hdr[2] >= 252) {
            ld = n - 1; /* too small */
        }
        if (ok && ld >= n) {
            read_matrix(r, hdr[3], n, n, ld, eig_A);
            dump_matrix("eigenvalues", eig_A, n, n, ld);
        }
        if (!ok || ld < n) {
            double re[2], im[2];
            fz_pat_fill(re, sizeof(re));
            fz_pat_fill(im, sizeof(im));
            FZ_REQUIRE(FZ_STATUS(msd_eigenvalues(eig_A, n, ld, re, im)) != MSD_OK);
            FZ_REQUIRE(fz_pat_is(re, sizeof(re)) && fz_pat_is(im, sizeof(im)));
            return;
        }
        check_eigenvalues(r, n, ld);
        if (n <= MSD_MAX_DOF) {
            check_svd(eig_A, sizeof(eig_A), n, n, ld);
        }
    } else if (target == 1) { /* msd_singular_values */
        const int rows = read_size(hdr[1], MSD_MAX_DOF, small),
                  cols = read_size(hdr[2], MSD_MAX_DOF, small);
        if (rows < 1 || rows > MSD_MAX_DOF || cols < 1 || cols > MSD_MAX_DOF) {
            double sigma[2];
            fz_pat_fill(sigma, sizeof(sigma));
            FZ_REQUIRE(FZ_STATUS(msd_singular_values(eig_A, rows, cols, MSD_MAX_DOF, sigma)) !=
                       MSD_OK);
            FZ_REQUIRE(fz_pat_is(sigma, sizeof(sigma)));
            return;
        }
        const int ld = cols + (int)(fz_u8(r) % 3);
        read_matrix(r, hdr[3], rows, cols, ld, eig_A);
        dump_matrix("singular values", eig_A, rows, cols, ld);
        check_svd(eig_A, sizeof(eig_A), rows, cols, (fz_u8(r) & 7) == 7 ? cols - 1 : ld);
    } else { /* msd_second_order_eigenvalues of a raw form */
        memset(&so_in, 0, sizeof(so_in));
        const int f = read_size(hdr[1], MSD_SO_MAX, small);
        so_in.f = f;
        const int fm = f >= 1 && f <= MSD_SO_MAX ? f : MSD_SO_MAX;
        so_in.nu = 6 + fm;
        /* M: B B^T + d 1 (positive definite), or raw */
        static double B[MSD_EIG_MAX * (MSD_EIG_MAX + 4)];
        read_matrix(r, hdr[3], fm, fm, fm, B);
        const int raw = fz_u8(r) >= 224;
        const double d = fz_real(r, 0.0, 1.0);
        for (int i = 0; i < fm; ++i) {
            for (int j = 0; j < fm; ++j) {
                double x = 0.0;
                for (int k = 0; k < fm; ++k) {
                    x += B[i * fm + k] * B[j * fm + k];
                }
                so_in.M[i][j] = raw ? B[i * fm + j] : x + (i == j ? d : 0.0);
            }
        }
        /* D, K symmetric, G, N skew (or not: the function does not need it) */
        for (int i = 0; i < fm; ++i) {
            for (int j = 0; j <= i; ++j) {
                so_in.D[i][j] = so_in.D[j][i] = fz_real(r, -1.0, 1.0);
                so_in.K[i][j] = so_in.K[j][i] = fz_real(r, -10.0, 10.0);
                so_in.G[i][j] = fz_real(r, -1.0, 1.0);
                so_in.G[j][i] = i == j ? 0.0 : -so_in.G[i][j];
                if (i == j) {
                    so_in.G[i][j] = 0.0;
                }
                so_in.N[j][i] = i == j ? 0.0 : fz_real(r, -1.0, 1.0);
                so_in.N[i][j] = -so_in.N[j][i];
            }
        }
        check_so_eigenvalues(&so_in);
    }
}

/* ---- the entry points (fuzz_targets.h, fuzz_entry.c) ---- */

/* fuzz_robotics: the model path with every function (flags bits 6, 7: msd_linearize, the
 * second-order form), or the matrix path (header byte 0 & 3 == 3) */
int fz_robotics(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    uint8_t hdr[4];
    read_header(&r, hdr);
    if ((hdr[0] & 3) == 3) {
        matrix_path(&r, hdr, 0);
        return 0;
    }
    const msd_loads *ld = NULL;
    if (setup(&r, fz_n(hdr[1]), hdr, &ld)) {
        const int slow = ((hdr[3] & 0x40) ? LINEARIZE : 0) | ((hdr[3] & 0x80) ? SECOND_ORDER : 0);
        model_checks(&r, KINEMATICS | MASS_FROM_JACOBIANS | POINT | GENERALIZED |
                             MASS_DERIVATIVE | CORIOLIS | INVERSE_DYNAMICS | slow,
                     ld);
    }
    return 0;
}

/* (the bytes after the loads as in fuzz_robotics: its model-path inputs replay here) */
int fz_kinematics(const uint8_t *data, size_t size)
{
    return fast_target(data, size, MSD_MAX_LINKS, SMALL_N,
                       KINEMATICS | MASS_FROM_JACOBIANS | POINT);
}

int fz_jacobian(const uint8_t *data, size_t size)
{
    return fast_target(data, size, MSD_MAX_LINKS, SMALL_N, KINEMATICS | GENERALIZED);
}

/* (the derivative is compared with M where M is consistent with the kinematics) */
int fz_mass_derivative(const uint8_t *data, size_t size)
{
    return fast_target(data, size, MSD_MAX_LINKS, SMALL_N,
                       KINEMATICS | MASS_FROM_JACOBIANS | MASS_DERIVATIVE);
}

int fz_coriolis(const uint8_t *data, size_t size)
{
    return fast_target(data, size, MSD_MAX_LINKS, SMALL_N, CORIOLIS);
}

/* (the references of its checks: M from the point Jacobians and the Coriolis matrix) */
int fz_inverse_dynamics(const uint8_t *data, size_t size)
{
    return fast_target(data, size, MSD_MAX_LINKS, SMALL_N,
                       KINEMATICS | MASS_FROM_JACOBIANS | CORIOLIS | INVERSE_DYNAMICS);
}

/* (n from 0..SLOW_N-1 but for the rare bytes of fz_n_small's large n) */
int fz_linearize(const uint8_t *data, size_t size)
{
    return fast_target(data, size, SLOW_N - 1, SLOW_N, LINEARIZE);
}

int fz_second_order(const uint8_t *data, size_t size)
{
    return fast_target(data, size, SLOW_N - 1, SLOW_N, SECOND_ORDER);
}

/* the matrix path of fuzz_robotics (header byte 0: the function), sizes biased small */
int fz_matrix(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    uint8_t hdr[4];
    read_header(&r, hdr);
    matrix_path(&r, hdr, SMALL_SIZE);
    return 0;
}
