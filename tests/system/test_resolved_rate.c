/* test_resolved_rate.c - the resolved_rate example's claims (models/resolved_rate.h): with
 * the generalised Jacobian the tip stays on the line while the free-floating base turns by
 * degrees; with the fixed-base Jacobian the path error is many times larger; the momentum of
 * the bodies' motion stays zero, and that check sees a fault the momentum states cannot; the
 * damped least-squares solve is the minimum-norm solution and stays bounded at a
 * singularity. */
#define MSD_MODELS_DIR MSD_TEST_DATA_DIR "/../models"
#include "resolved_rate.h"
#include "test_util.h"

/* the four runs: closed loop (K_p 1 1/s) and open loop (K_p 0), with J_g and with J */
static rr_result closed_jg, closed_j, open_jg, open_j;

static void run_all(void)
{
    const rr_options a = {1, 1.0, 0.0}, b = {0, 1.0, 0.0}, c = {1, 0.0, 0.0}, d = {0, 0.0, 0.0};
    rr_run(&a, NULL, &closed_jg);
    rr_run(&b, NULL, &closed_j);
    rr_run(&c, NULL, &open_jg);
    rr_run(&d, NULL, &open_j);
    const rr_result *r[4] = {&closed_jg, &closed_j, &open_jg, &open_j};
    const char *name[4] = {"J_g, K_p 1", "J, K_p 1", "J_g, K_p 0", "J, K_p 0"};
    for (int i = 0; i < 4; ++i) {
        printf("  %-10s path %.4g mm, track %.4g mm, final %.4g mm, orientation %.4g deg, base "
               "%.4g deg %.4g mm, sigma_min %.4g, |P| %.2g (%.2g), |H| %.2g (%.2g)\n",
               name[i], r[i]->max_path_err * 1e3, r[i]->max_track_err * 1e3,
               r[i]->final_pos_err * 1e3, r[i]->max_orient_err * 57.29577951308232,
               r[i]->base_angle_final, r[i]->base_shift * 1e3, r[i]->sigma_min, r[i]->p_max,
               r[i]->p_max / r[i]->p_scale, r[i]->h_max, r[i]->h_max / r[i]->h_scale);
    }
}

static void tip_follows_the_line_with_the_generalized_jacobian(void)
{
    CHECK_MSG(closed_jg.max_path_err < 1.5e-3, "%g m", closed_jg.max_path_err);
    CHECK_MSG(closed_jg.max_track_err < 2.5e-3, "%g m", closed_jg.max_track_err);
    CHECK_MSG(closed_jg.final_pos_err < 1e-6, "%g m", closed_jg.final_pos_err);
    CHECK_MSG(closed_jg.max_orient_err < 0.5 / 57.29577951308232, "%g rad",
              closed_jg.max_orient_err);
    /* well away from singularities: the damping never acted */
    CHECK_MSG(closed_jg.sigma_min > 0.2, "%g", closed_jg.sigma_min);
    CHECK(closed_jg.lambda_max_used == 0.0);
}

static void fixed_base_jacobian_leaves_a_path_error_many_times_larger(void)
{
    CHECK_MSG(closed_j.max_path_err > 5e-3, "%g m", closed_j.max_path_err);
    CHECK_MSG(closed_j.max_path_err > 5.0 * closed_jg.max_path_err, "%g vs %g m",
              closed_j.max_path_err, closed_jg.max_path_err);
    /* open loop, the integral of J_g^+ xdot ends on the target, that of J^+ xdot does not */
    CHECK_MSG(open_jg.final_pos_err < 3e-3, "%g m", open_jg.final_pos_err);
    CHECK_MSG(open_j.final_pos_err > 0.05, "%g m", open_j.final_pos_err);
    CHECK_MSG(open_j.final_pos_err > 20.0 * open_jg.final_pos_err, "%g vs %g m",
              open_j.final_pos_err, open_jg.final_pos_err);
}

static void base_floats_and_turns_under_the_arm(void)
{
    CHECK_MSG(closed_jg.base_angle_final > 3.0 && closed_jg.base_angle_final < 10.0, "%g deg",
              closed_jg.base_angle_final);
    CHECK_MSG(closed_jg.base_shift > 0.01, "%g m", closed_jg.base_shift);
}

/* The momenta summed from the bodies' motion (finite differences of their poses, error
 * ~(w h)^2: measured 2e-11 of the parts' linear and 6e-10 of their angular momenta) */
static void momentum_stays_zero(void)
{
    const rr_result *r[4] = {&closed_jg, &closed_j, &open_jg, &open_j};
    for (int i = 0; i < 4; ++i) {
        CHECK(r[i]->p_scale > 1.0 && r[i]->h_scale > 1.0); /* the parts did move */
        CHECK_MSG(r[i]->p_max <= 1e-9 * r[i]->p_scale, "run %d: %g N s", i, r[i]->p_max);
        CHECK_MSG(r[i]->h_max <= 1e-8 * r[i]->h_scale, "run %d: %g N m s", i, r[i]->h_max);
    }
}

/* The check can fail: joint 1 turned 1e-4 rad/s faster than the dynamics move it (a kinematics
 * fault, with no reaction of the base). The momentum states never see it (ORBIT form: they are
 * constant, and momenta recomputed from the rates they give return them); the momentum of the
 * motion does, far above the threshold of momentum_stays_zero. */
static void momentum_check_sees_an_injected_fault(void)
{
    const rr_options faulty = {1, 1.0, 1e-4};
    rr_result f;
    rr_run(&faulty, NULL, &f);
    printf("  fault 1e-4 rad/s on joint 1: |H| of the motion %.3g (%.3g of the parts'), of the "
           "states %.3g\n", f.h_max, f.h_max / f.h_scale, f.h_state_max);
    CHECK_MSG(f.h_state_max <= 1e-10 * f.h_scale, "%g", f.h_state_max); /* blind */
    CHECK_MSG(f.h_max > 1e-6 * f.h_scale, "%g vs %g", f.h_max, f.h_scale);
    CHECK(closed_jg.h_state_max <= 1e-10 * closed_jg.h_scale);
}

static void damped_least_squares_is_minimum_norm_and_bounded(void)
{
    /* a full-rank 6 x 7 matrix: at lambda 0, A thetadot = b and thetadot is in the row space */
    double A[6][MSD_MAX_LINKS], b[6], td[RR_N];
    memset(A, 0, sizeof(A));
    for (int i = 0; i < 6; ++i) {
        for (int k = 0; k < RR_N; ++k) {
            A[i][k] = sin(1.0 + 3.0 * i + 7.0 * k) + (i == k ? 2.0 : 0.0);
        }
        b[i] = cos(2.0 * i);
    }
    CHECK(rr_damped_solve(A, 0.0, b, td) == 0);
    for (int i = 0; i < 6; ++i) {
        double r = -b[i];
        for (int k = 0; k < RR_N; ++k) {
            r += A[i][k] * td[k];
        }
        CHECK_MSG(fabs(r) < 1e-12, "row %d residual %g", i, r);
    }
    /* a null-space vector n = e_7 - A^+ A e_7 (A n = 0): thetadot . n = 0 */
    double nvec[RR_N] = {0, 0, 0, 0, 0, 0, 1}, col[6], y[RR_N];
    for (int i = 0; i < 6; ++i) {
        col[i] = A[i][6];
    }
    CHECK(rr_damped_solve(A, 0.0, col, y) == 0);
    for (int k = 0; k < RR_N; ++k) {
        nvec[k] -= y[k];
    }
    double dot = 0.0, nn = 0.0;
    for (int k = 0; k < RR_N; ++k) {
        dot += td[k] * nvec[k];
        nn += nvec[k] * nvec[k];
    }
    CHECK(nn > 1e-3);
    CHECK_MSG(fabs(dot) < 1e-12 * sqrt(nn), "%g", dot);
    /* two equal rows (singular): damped, |thetadot| <= |b| / (2 lambda) since
     * sigma / (sigma^2 + lambda^2) <= 1 / (2 lambda) */
    for (int k = 0; k < RR_N; ++k) {
        A[5][k] = A[4][k];
    }
    const double lambda = 0.05;
    CHECK(rr_damped_solve(A, lambda, b, td) == 0);
    double tn = 0.0, bn = 0.0;
    for (int k = 0; k < RR_N; ++k) {
        tn += td[k] * td[k];
    }
    for (int i = 0; i < 6; ++i) {
        bn += b[i] * b[i];
    }
    CHECK_MSG(sqrt(tn) <= sqrt(bn) / (2.0 * lambda), "%g > %g", sqrt(tn),
              sqrt(bn) / (2.0 * lambda));
}

int main(void)
{
    if (!MSD_CAPACITY_OK()) {
        fprintf(stderr, "MSD_MAX_LINKS mismatch\n");
        return 1;
    }
    run_all();
    RUN(tip_follows_the_line_with_the_generalized_jacobian);
    RUN(fixed_base_jacobian_leaves_a_path_error_many_times_larger);
    RUN(base_floats_and_turns_under_the_arm);
    RUN(momentum_stays_zero);
    RUN(momentum_check_sees_an_injected_fault);
    RUN(damped_least_squares_is_minimum_norm_and_bounded);
    return TU_RESULT();
}
