/* resolved_rate.h - the resolved-rate case shared by examples/resolved_rate.c and
 * tests/system/test_resolved_rate.c: the end effector of the 7-joint arm of free_floating_7dof.urdf
 * follows a straight line in inertial space while the 1000 kg base floats (no base actuation,
 * zero momentum, ORBIT form).
 *
 * THE LAW. Once per control period (100 Hz), from the measured state:
 *     xdot_ref    = [ v_d + K_p (x_d - x) ;  K_p e_o ] - drift                         (1)
 *     thetadot_c  = A^T (A A^T + lambda^2 1)^-1 xdot_ref                                 (2)
 * with A = J_g (the generalised Jacobian, msd_generalized_jacobian) or, for comparison,
 * A = J (the fixed-base Jacobian, msd_point_jacobian; then drift = 0). The task is 6-D: the
 * tip's inertial position follows the line and its inertial orientation holds the initial one
 * (e_o = the rotation vector of R_d R^T, small), so a grasped tool or payload neither drifts
 * nor turns while the base rotates under it; the arm's seventh joint is the redundancy, left to
 * the minimum-norm solution. The drift J_b M_b^-1 p_b is zero at zero momentum and is kept so
 * the law stays right for a system that has some. (2) is damped least squares: lambda = 0 while
 * the smallest singular value of A is above RR_SIGMA_EPS, and grows to RR_LAMBDA_MAX as it goes
 * to zero (Nakamura and Hanafusa; Maciejewski and Klein); rows mix m and rad: 1 m = 1 rad.
 * Along this line the smallest singular value of J_g stays near 0.24, so the damping never
 * acts; it is there for lines that pass near a singularity.
 *
 * THE SERVO. The joints get torques, not rates: at every RK stage the load callback applies
 *     u_k = J^a_k K_w (thetadot_c,k - thetadot_k) + c_k thetadot_c,k                       (3)
 * (J^a_k the composite axial inertia of the stage, K_w the servo bandwidth, c_k the joint's
 * known viscous damper cancelled by feed-forward), and msd's dynamics give the motion of the
 * joints and the reaction of the base. The commanded rates are held over the control period
 * (a sampled outer loop round a fast inner rate loop, as on a real arm). msd_control.h does not
 * fit: its reference is a timeline of joint-angle moves, not a rate that changes every period.
 * Scaling by J^a alone ignores the coupling of the joints and with the free base: the rate
 * loop's modes, the eigenvalues of K_w (M^-1)_mm diag(J^a) ((M^-1)_mm the joint block of
 * M^-1, the inverse of the free-floating arm's inertia), lie between 0.49 K_w and 26 K_w at the
 * start (the wrist is the fast end), which sets the 2 ms step of RK4. Their finite bandwidth
 * is what remains of the path error with J_g (it halves when K_w doubles); with J the error is
 * the base's reaction, which no servo gain removes.
 *
 * THE PATH. From the tip's initial position x_0 along the unit vector u for RR_LINE_LENGTH,
 * with the quintic time law s = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / RR_T_MOVE (rest to
 * rest, zero acceleration at both ends), then a hold until RR_T_END. The path error is the
 * distance of the tip from the segment [x_0, x_0 + L u] (so an overshoot past its end counts). */
#ifndef MSD_RESOLVED_RATE_H
#define MSD_RESOLVED_RATE_H

#include "example_util.h"
#include "msd_robotics.h"

#include <string.h>

#define RR_N 7               /* joints */
#define RR_LINE_LENGTH 0.8   /* m */
#define RR_T_MOVE 20.0       /* s */
#define RR_T_END 30.0        /* s */
#define RR_DT 0.002          /* integration step, s */
#define RR_CONTROL_EVERY 5   /* control period: 5 steps (100 Hz) */
#define RR_K_W 20.0          /* servo bandwidth, 1/s */
#define RR_SIGMA_EPS 0.05    /* damping starts below this smallest singular value */
#define RR_LAMBDA_MAX 0.05   /* damping at a singular value of zero */
#define RR_SAMPLE_EVERY 50   /* CSV row every 50 steps (0.1 s) */

/* Initial joint angles (rad): the elbow and the wrist bent, away from the arm's singularities. */
static const double rr_theta0[RR_N] = {0.0, 0.6, 0.0, 1.2, 0.0, 0.6, 0.0};
/* The end effector: 0.1 m beyond link 7's origin along its z axis (as in leo_grapple). */
static const double rr_tip[3] = {0.0, 0.0, 0.1};
/* Direction of the line, inertial (normalised in rr_run): sideways and towards the base. */
static const double rr_direction[3] = {-0.3, 0.8, 0.5};

typedef struct rr_options {
    int use_jg;      /* 1: A = J_g (the law for a free-floating base); 0: A = J (fixed base) */
    double k_p;      /* task-space position and orientation gain K_p, 1/s (0: open loop) */
    double fault_rate; /* tests only: rad/s added to joint 1's angle after every step,
                          outside the dynamics (a kinematics fault the momentum check must
                          see); 0 for the real runs */
} rr_options;

typedef struct rr_result {
    double max_path_err;       /* largest distance of the tip from the segment, m */
    double max_track_err;      /* largest |x_d - x|, m */
    double final_pos_err;      /* |x_d - x| at T_END, m */
    double max_orient_err;     /* largest tip orientation error, rad */
    double base_angle_max;     /* largest base rotation from the start, deg */
    double base_angle_final;   /* base rotation from the start at T_END, deg */
    double base_shift;         /* displacement of O_0 at T_END, m */
    double sigma_min;          /* smallest singular value of J_g along the way */
    double lambda_max_used;    /* largest DLS damping applied */
    double p_max, h_max;       /* largest |total linear| (N s) and |angular| (N m s) momentum,
                                  summed over the bodies from their motion (rr_momentum) */
    double p_scale, h_scale;   /* largest sum over the bodies of |m v| and of |r x m v| + |I w|
                                  (about the centre of mass): the momenta the parts exchange */
    double h_state_max;        /* largest |H| of the momentum states (msd_momentum_inertial):
                                  zero by construction in the ORBIT form, whatever the motion */
    double rate_max;           /* largest commanded joint rate, rad/s */
} rr_result;

/* The servo's data, seen by its load callback. */
typedef struct rr_servo {
    double thetadot_c[RR_N];   /* commanded joint rates, rad/s, held over the step */
    double damper[RR_N];       /* the joints' viscous dampers c_k, N m s */
} rr_servo;

/* Eq. (3) at every RK stage. */
static int rr_servo_loads(const msd_model *m, const msd_state *s, const msd_rates *r,
                          const double *Ja_given, msd_loads *ld, void *user)
{
    const rr_servo *sv = user;
    double ja[MSD_MAX_LINKS];
    const double *Ja = Ja_given;
    if (Ja == NULL) { /* the articulated path forms no J^a: compute it */
        if (msd_axial_inertias(m, s, NULL, ja) != MSD_OK) {
            return 1;
        }
        Ja = ja;
    }
    for (int k = 0; k < RR_N; ++k) {
        ld->u[k] += Ja[k] * RR_K_W * (sv->thetadot_c[k] - r->thetadot[k]) +
                    sv->damper[k] * sv->thetadot_c[k];
    }
    return 0;
}

/* Quintic rest-to-rest time law: s(t) in [0, 1] and ds/dt. */
static void rr_time_law(double t, double *s, double *sdot)
{
    const double tau = t <= 0.0 ? 0.0 : (t >= RR_T_MOVE ? 1.0 : t / RR_T_MOVE);
    *s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    *sdot = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / RR_T_MOVE;
}

static double rr_norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* Rotation vector of R_d R^T (inertial) for small angles: vee of its skew part. */
static void rr_orientation_error(double Rd[3][3], double R[3][3], double e[3])
{
    double E[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            E[i][j] = Rd[i][0] * R[j][0] + Rd[i][1] * R[j][1] + Rd[i][2] * R[j][2];
        }
    }
    e[0] = 0.5 * (E[2][1] - E[1][2]);
    e[1] = 0.5 * (E[0][2] - E[2][0]);
    e[2] = 0.5 * (E[1][0] - E[0][1]);
}

/* Eq. (2): thetadot = A^T (A A^T + lambda^2 1)^-1 b, by Cholesky of the 6 x 6 matrix.
 * Returns 0, or 1 if that matrix is not positive definite (A rank-deficient at lambda 0). */
static int rr_damped_solve(double A[6][MSD_MAX_LINKS], double lambda, const double b[6],
                           double thetadot[RR_N])
{
    double G[6][6], y[6];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j <= i; ++j) {
            double g = i == j ? lambda * lambda : 0.0;
            for (int k = 0; k < RR_N; ++k) {
                g += A[i][k] * A[j][k];
            }
            G[i][j] = g;
        }
    }
    /* G = L L^T in place (lower triangle), then L L^T y = b */
    for (int j = 0; j < 6; ++j) {
        double d = G[j][j];
        for (int k = 0; k < j; ++k) {
            d -= G[j][k] * G[j][k];
        }
        if (!(d > 0.0)) {
            return 1;
        }
        G[j][j] = sqrt(d);
        for (int i = j + 1; i < 6; ++i) {
            double g = G[i][j];
            for (int k = 0; k < j; ++k) {
                g -= G[i][k] * G[j][k];
            }
            G[i][j] = g / G[j][j];
        }
    }
    for (int i = 0; i < 6; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) {
            v -= G[i][k] * y[k];
        }
        y[i] = v / G[i][i];
    }
    for (int i = 5; i >= 0; --i) {
        double v = y[i];
        for (int k = i + 1; k < 6; ++k) {
            v -= G[k][i] * y[k];
        }
        y[i] = v / G[i][i];
    }
    for (int k = 0; k < RR_N; ++k) {
        double v = 0.0;
        for (int i = 0; i < 6; ++i) {
            v += A[i][k] * y[i];
        }
        thetadot[k] = v;
    }
    return 0;
}

/* One step of the run: msd_step, then the injected fault (opt->fault_rate; tests only). */
static void rr_advance(const msd_model *m, msd_state *s, const msd_loads *ld, msd_work *w,
                       const rr_options *opt)
{
    example_check(msd_step(m, s, ld, RR_DT, NULL, w, NULL), "step", s->t);
    s->theta[0] += opt->fault_rate * RR_DT;
}

/* Inertial positions of the bodies' centres of mass and their attitudes (inertial <- body). */
typedef struct rr_poses {
    double rc[MSD_MAX_LINKS + 1][3];
    double R[MSD_MAX_LINKS + 1][3][3];
} rr_poses;

static void rr_poses_at(const msd_model *m, const msd_state *s, rr_poses *p)
{
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        example_check(msd_point_pose(m, s, k, b->com, p->rc[k], p->R[k]), "pose", s->t);
    }
}

/* Total momentum from the motion of the bodies, not from the momentum states. In the ORBIT
 * form the momenta are states: momenta summed from the rates those states give (V = M^-1 p)
 * return the states whatever the motion did. Here the poses at t, t + h and t + 2 h (two more
 * steps of the run, on a copy of the state, inside the control period that starts at t, where
 * the motion is smooth) give each body's velocity and angular velocity by the one-sided
 * difference f'(t) = (-3 f(t) + 4 f(t + h) - f(t + 2 h)) / (2 h) (error h^2 / 3 times the
 * third derivative), w from the skew part of Rdot R^T. Then |P| = |sum m v| and |H| about the
 * system's centre of mass, and the scales sum |m v| and sum |r x m v| + |I w|. A body that
 * moves without the reaction the dynamics would give (opt->fault_rate) shows in |H|. (|P|
 * checks less: the poses place the bodies about the state's centre of mass.) */
static void rr_momentum(const msd_model *m, const msd_state *s, const msd_loads *ld,
                        const rr_options *opt, double *p_abs, double *h_abs, double *p_scale,
                        double *h_scale)
{
    static rr_poses ps[3];
    static msd_work w;
    msd_state a = *s;
    rr_poses_at(m, &a, &ps[0]);
    for (int j = 1; j < 3; ++j) {
        rr_advance(m, &a, ld, &w, opt);
        rr_poses_at(m, &a, &ps[j]);
    }
    const double c0 = -3.0 / (2.0 * RR_DT), c1 = 4.0 / (2.0 * RR_DT), c2 = -1.0 / (2.0 * RR_DT);
    double r_cm[3] = {0, 0, 0}, P[3] = {0, 0, 0}, H[3] = {0, 0, 0}, mtot = 0.0;
    double vc[MSD_MAX_LINKS + 1][3], Iw[MSD_MAX_LINKS + 1][3];
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        double(*R)[3] = ps[0].R[k];
        double Rd[3][3], W[3][3], wv[3], wb[3], iw[3];
        for (int i = 0; i < 3; ++i) {
            vc[k][i] = c0 * ps[0].rc[k][i] + c1 * ps[1].rc[k][i] + c2 * ps[2].rc[k][i];
            for (int j = 0; j < 3; ++j) {
                Rd[i][j] = c0 * R[i][j] + c1 * ps[1].R[k][i][j] + c2 * ps[2].R[k][i][j];
            }
        }
        for (int i = 0; i < 3; ++i) { /* W = Rdot R^T, skew for the true motion */
            for (int j = 0; j < 3; ++j) {
                W[i][j] = Rd[i][0] * R[j][0] + Rd[i][1] * R[j][1] + Rd[i][2] * R[j][2];
            }
        }
        wv[0] = 0.5 * (W[2][1] - W[1][2]);
        wv[1] = 0.5 * (W[0][2] - W[2][0]);
        wv[2] = 0.5 * (W[1][0] - W[0][1]);
        /* I w in inertial components: R I R^T w */
        for (int i = 0; i < 3; ++i) {
            wb[i] = R[0][i] * wv[0] + R[1][i] * wv[1] + R[2][i] * wv[2];
        }
        for (int i = 0; i < 3; ++i) {
            iw[i] = b->inertia[i][0] * wb[0] + b->inertia[i][1] * wb[1] + b->inertia[i][2] * wb[2];
        }
        for (int i = 0; i < 3; ++i) {
            Iw[k][i] = R[i][0] * iw[0] + R[i][1] * iw[1] + R[i][2] * iw[2];
            r_cm[i] += b->mass * ps[0].rc[k][i];
        }
        mtot += b->mass;
    }
    for (int i = 0; i < 3; ++i) {
        r_cm[i] /= mtot;
    }
    *p_scale = 0.0;
    *h_scale = 0.0;
    for (int k = 0; k <= m->n; ++k) {
        const double mass = k == 0 ? m->base.mass : m->link[k - 1].body.mass;
        double mv[3], d[3], h[3];
        for (int i = 0; i < 3; ++i) {
            mv[i] = mass * vc[k][i];
            d[i] = ps[0].rc[k][i] - r_cm[i];
        }
        h[0] = d[1] * mv[2] - d[2] * mv[1];
        h[1] = d[2] * mv[0] - d[0] * mv[2];
        h[2] = d[0] * mv[1] - d[1] * mv[0];
        for (int i = 0; i < 3; ++i) {
            P[i] += mv[i];
            H[i] += h[i] + Iw[k][i];
        }
        *p_scale += rr_norm3(mv);
        *h_scale += rr_norm3(h) + rr_norm3(Iw[k]);
    }
    *p_abs = rr_norm3(P);
    *h_abs = rr_norm3(H);
}

/* Rotation vector (deg, inertial components) of the base attitude q (its start is the
 * identity). */
static void rr_base_rotation(const double q[4], double phi_deg[3])
{
    const double sv = rr_norm3(q + 1);
    const double sg = q[0] >= 0.0 ? 1.0 : -1.0;
    const double f = sv > 0.0 ? 2.0 * atan2(sv, fabs(q[0])) / sv * sg * 57.29577951308232 : 0.0;
    for (int i = 0; i < 3; ++i) {
        phi_deg[i] = f * q[1 + i];
    }
}

/* The path and the orientation to hold, fixed at the start. */
typedef struct rr_line {
    double x0[3];      /* tip's initial position, inertial, m */
    double u[3];       /* unit direction, inertial */
    double Rd[3][3];   /* orientation to hold, inertial <- link 7 */
} rr_line;

/* Desired and measured tip motion at one instant. */
typedef struct rr_sample {
    double xd[3], vd[3];   /* desired position (m) and velocity (m/s), inertial */
    double x[3];           /* measured position, inertial, m */
    double e[3], eo[3];    /* position error x_d - x (m), orientation error (rad), inertial */
    double path_err;       /* distance from the segment, m */
    double track_err;      /* |x_d - x|, m */
} rr_sample;

static void rr_measure(const msd_model *m, const msd_state *st, const rr_line *ln, rr_sample *sm)
{
    double R[3][3], s, sdot, along = 0.0;
    example_check(msd_point_pose(m, st, RR_N, rr_tip, sm->x, R), "pose", st->t);
    rr_time_law(st->t, &s, &sdot);
    for (int a = 0; a < 3; ++a) {
        sm->xd[a] = ln->x0[a] + s * RR_LINE_LENGTH * ln->u[a];
        sm->vd[a] = sdot * RR_LINE_LENGTH * ln->u[a];
        sm->e[a] = sm->xd[a] - sm->x[a];
        along += (sm->x[a] - ln->x0[a]) * ln->u[a];
    }
    double Rd[3][3];
    memcpy(Rd, ln->Rd, sizeof(Rd));
    rr_orientation_error(Rd, R, sm->eo);
    /* distance from the segment: the along-line coordinate clamped to [0, L] */
    const double ac = along < 0.0 ? 0.0 : (along > RR_LINE_LENGTH ? RR_LINE_LENGTH : along);
    double off[3];
    for (int a = 0; a < 3; ++a) {
        off[a] = sm->x[a] - ln->x0[a] - ac * ln->u[a];
    }
    sm->path_err = rr_norm3(off);
    sm->track_err = rr_norm3(sm->e);
}

/* Eqs. (1) and (2): the commanded joint rates into servo->thetadot_c; the smallest singular
 * value of J_g and the damping used into *sigma_jg, *lambda. */
static void rr_control(const msd_model *m, const msd_state *st, const rr_options *opt,
                       const rr_sample *sm, rr_servo *servo, double *sigma_jg, double *lambda)
{
    double Jb[6][6], J[6][MSD_MAX_LINKS], sg[6], sa[6];
    msd_free_floating ff;
    example_check(msd_generalized_jacobian(m, st, RR_N, rr_tip, &ff), "J_g", st->t);
    example_check(msd_point_jacobian(m, st, RR_N, rr_tip, Jb, J), "J", st->t);
    example_check(msd_singular_values(&ff.Jg[0][0], 6, RR_N, MSD_MAX_LINKS, sg), "svd", st->t);
    example_check(msd_singular_values(&J[0][0], 6, RR_N, MSD_MAX_LINKS, sa), "svd", st->t);
    double(*A)[MSD_MAX_LINKS] = opt->use_jg ? ff.Jg : J;
    const double smin = opt->use_jg ? sg[5] : sa[5], r = smin / RR_SIGMA_EPS;
    *sigma_jg = sg[5];
    *lambda = r >= 1.0 ? 0.0 : RR_LAMBDA_MAX * sqrt(1.0 - r * r);
    double b[6];
    for (int a = 0; a < 3; ++a) {
        b[a] = sm->vd[a] + opt->k_p * sm->e[a];
        b[3 + a] = opt->k_p * sm->eo[a];
    }
    for (int a = 0; a < 6 && opt->use_jg; ++a) {
        b[a] -= ff.drift[a];
    }
    if (rr_damped_solve(A, *lambda, b, servo->thetadot_c) != 0) {
        fprintf(stderr, "resolved_rate: singular Jacobian at t = %g s\n", st->t);
        exit(1);
    }
}

static void rr_csv_row(FILE *csv, const msd_model *m, const msd_state *st, msd_work *work,
                       const rr_options *opt, const rr_sample *sm, const rr_servo *servo,
                       double sigma_jg, double lambda, double p_abs, double h_abs)
{
    msd_rates r;
    double phi[3];
    const double q0[4] = {1, 0, 0, 0};
    example_check(msd_rates_get(m, st, work, &r), "rates", st->t);
    rr_base_rotation(st->q_base, phi);
    fprintf(csv, "%s,%.3f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.6e,%.6e,%.6e,%.6f,%.6f,%.6f,%.6f",
            opt->use_jg ? "Jg" : "J", st->t, sm->xd[0], sm->xd[1], sm->xd[2], sm->x[0],
            sm->x[1], sm->x[2], sm->path_err * 1e3, sm->track_err * 1e3,
            rr_norm3(sm->eo) * 57.29577951308232, example_angle_deg(q0, st->q_base), phi[0],
            phi[1], phi[2]);
    fprintf(csv, ",%.12f,%.12f,%.12f,%.12f,%.6f,%.6f", st->q_base[0], st->q_base[1],
            st->q_base[2], st->q_base[3], sigma_jg, lambda);
    for (int k = 0; k < RR_N; ++k) {
        fprintf(csv, ",%.6f", servo->thetadot_c[k]);
    }
    for (int k = 0; k < RR_N; ++k) {
        fprintf(csv, ",%.6f", r.thetadot[k]);
    }
    fprintf(csv, ",%.3e,%.3e\n", p_abs, h_abs);
}

/* One run: the line with A = J_g or J. CSV rows to csv (may be NULL; no header), the numbers
 * into *res. Exits with a message on any library failure. */
static void rr_run(const rr_options *opt, FILE *csv, rr_result *res)
{
    static msd_model model;
    static msd_state state;
    static msd_work work;
    static rr_servo servo;
    example_load("free_floating_7dof.urdf", &model);
    if (model.n != RR_N) {
        fprintf(stderr, "resolved_rate: expected %d joints, got %d\n", RR_N, model.n);
        exit(1);
    }
    example_check(msd_model_set_form(&model, MSD_FORM_ORBIT), "form", 0.0);
    const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
    example_check(msd_state_set(&model, r0, q0, rr_theta0, NULL, 0.0, &state), "state", 0.0);
    memset(&servo, 0, sizeof(servo));
    for (int k = 0; k < RR_N; ++k) {
        servo.damper[k] = model.link[k].damper_c;
    }
    msd_loads loads;
    msd_loads_zero(&loads);
    loads.callback = rr_servo_loads;
    loads.user = &servo;

    rr_line line;
    example_check(msd_point_pose(&model, &state, RR_N, rr_tip, line.x0, line.Rd), "pose", 0.0);
    const double un = rr_norm3(rr_direction);
    for (int a = 0; a < 3; ++a) {
        line.u[a] = rr_direction[a] / un;
    }
    double base0[3], base[3], d[3];
    example_check(msd_base_position(&model, &state, &work, base0), "base", 0.0);

    memset(res, 0, sizeof(*res));
    res->sigma_min = INFINITY;
    double sigma_jg = 0.0, lambda = 0.0;
    const long steps = (long)(RR_T_END / RR_DT + 0.5);
    for (long i = 0; i <= steps; ++i) {
        rr_sample sm;
        rr_measure(&model, &state, &line, &sm);
        if (i % RR_CONTROL_EVERY == 0) {
            rr_control(&model, &state, opt, &sm, &servo, &sigma_jg, &lambda);
            res->sigma_min = fmin(res->sigma_min, sigma_jg);
            res->lambda_max_used = fmax(res->lambda_max_used, lambda);
            for (int k = 0; k < RR_N; ++k) {
                res->rate_max = fmax(res->rate_max, fabs(servo.thetadot_c[k]));
            }
        }
        const double base_angle = example_angle_deg(q0, state.q_base);
        res->max_path_err = fmax(res->max_path_err, sm.path_err);
        res->max_track_err = fmax(res->max_track_err, sm.track_err);
        res->max_orient_err = fmax(res->max_orient_err, rr_norm3(sm.eo));
        res->base_angle_max = fmax(res->base_angle_max, base_angle);
        if (i % RR_SAMPLE_EVERY == 0) {
            double p_abs, h_abs, p_scale, h_scale;
            rr_momentum(&model, &state, &loads, opt, &p_abs, &h_abs, &p_scale, &h_scale);
            res->p_max = fmax(res->p_max, p_abs);
            res->h_max = fmax(res->h_max, h_abs);
            res->p_scale = fmax(res->p_scale, p_scale);
            res->h_scale = fmax(res->h_scale, h_scale);
            double hs[3];
            example_check(msd_momentum_inertial(&model, &state, NULL, hs), "momentum", state.t);
            res->h_state_max = fmax(res->h_state_max, rr_norm3(hs));
            if (csv != NULL) {
                rr_csv_row(csv, &model, &state, &work, opt, &sm, &servo, sigma_jg, lambda, p_abs,
                           h_abs);
            }
        }
        if (i == steps) {
            res->final_pos_err = sm.track_err;
            res->base_angle_final = base_angle;
        } else {
            rr_advance(&model, &state, &loads, &work, opt);
        }
    }
    example_check(msd_base_position(&model, &state, &work, base), "base", state.t);
    for (int a = 0; a < 3; ++a) {
        d[a] = base[a] - base0[a];
    }
    res->base_shift = rr_norm3(d);
}

#endif /* MSD_RESOLVED_RATE_H */
