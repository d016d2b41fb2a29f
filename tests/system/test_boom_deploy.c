/* test_boom_deploy.c - the boom_deploy example's closed forms (models/boom_deploy.h): a
 * spinner deploying a balanced pair of booms on prismatic joints keeps its angular momentum, so
 * its spin rate is H / I(theta) with I from the booms' positions (Eq. 1 of the header), on both
 * rate paths and in both momentum forms; booms released free fly out with the rate that energy
 * conservation gives (Eq. 3), to RK4's error, which falls with the fourth power of the step.
 *
 * Tolerances. Eq. 2 holds at every state the integrator produces: the spin momentum H is a
 * state (constant to the bit without external loads) and theta(t) is the simulation's, so the
 * difference is the round-off of recovering the rates from the momenta (measured 3e-16 to
 * 6e-16 of w_0); 1e-13 leaves room for other compilers and paths, and a wrong composite inertia
 * of a prismatic child would break it at the size of its error. Eq. 3 holds only as well as the
 * integrator keeps the energy: RK4's global error C h^4, measured 1.2e-11 of the largest rate
 * at h = 10 ms over 2 s (1.9e-10 at 20 ms, 7.3e-13 at 5 ms); the bound is 4 times the measured
 * error, and the ratio of the errors at h and h/2 must be 16 (fourth order) within 12..20. */
#include "boom_deploy.h"
#include "test_util.h"

static bd_result run(msd_form form, msd_rates_method rates, int deployer, double dt)
{
    const double t_end = deployer ? 100.0 : 2.0;
    const bd_options o = {form, rates, deployer, dt, t_end, deployer ? 20 : 1};
    bd_result r;
    CHECK_STATUS(bd_run(&o, NULL, &r), MSD_OK);
    return r;
}

static void spin_rate_is_momentum_over_closed_form_inertia_during_deployment(void)
{
    const msd_form forms[2] = {MSD_FORM_ORBIT, MSD_FORM_PAPER};
    const msd_rates_method paths[2] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED};
    for (int f = 0; f < 2; ++f) {
        for (int p = 0; p < 2; ++p) {
            const bd_result r = run(forms[f], paths[p], 1, 0.01);
            CHECK_MSG(r.spin_err < 1e-13, "form %d path %d: %g", f, p, r.spin_err);
            /* deployed to 3 m, the spin down to I(0) / I(3 m) of w_0 */
            CHECK_CLOSE(r.theta_end, BD_DEPLOY, 1e-6, 1.0);
            CHECK_CLOSE(r.I_end, bd_spin_inertia(BD_DEPLOY, BD_DEPLOY), 1e-6, 1.0);
            CHECK_CLOSE(r.w_end, BD_W0 * r.I_start / r.I_end, 1e-13, 1.0);
            CHECK(r.transverse < 1e-15); /* the spin axis does not move */
            if (f == 0 && p == 0) {
                printf("  deployed %.6f m: w %.9f rad/s (closed form %.9f), spin error %.2e of "
                       "w_0, deployer lag %.2e m, force up to %.1f N\n",
                       r.theta_end, r.w_end, BD_W0 * r.I_start / r.I_end, r.spin_err, r.lag_max,
                       r.u_max);
            }
        }
    }
}

static void closed_form_inertia_matches_the_model_at_rest(void)
{
    /* H / w of a state set at rest in the joints: the model's inertia, both booms out, one out */
    const double th[3][2] = {{0.0, 0.0}, {2.5, 2.5}, {3.0, 0.5}};
    for (int c = 0; c < 3; ++c) {
        static msd_model m;
        static msd_state s;
        const bd_options o = {MSD_FORM_ORBIT, MSD_RATES_AUTO, 0, 0.01, 1.0, 1};
        CHECK_STATUS(bd_build(&m, &o), MSD_OK);
        msd_rates v;
        memset(&v, 0, sizeof(v));
        v.w_base[2] = 1.0;
        const double r0[3] = {0, 0, 0}, q0[4] = {1, 0, 0, 0};
        CHECK_STATUS(msd_state_set(&m, r0, q0, th[c], &v, 0.0, &s), MSD_OK);
        /* ORBIT H0: about the centre of mass (the one-sided case moves it off the axis) */
        CHECK_CLOSE(s.H0[2], bd_spin_inertia(th[c][0], th[c][1]), 1e-14, 1.0);
    }
}

static void free_booms_follow_energy_conservation_to_rk4_order(void)
{
    const bd_result a = run(MSD_FORM_ORBIT, MSD_RATES_CHOLESKY, 0, 0.01);
    const bd_result b = run(MSD_FORM_ORBIT, MSD_RATES_CHOLESKY, 0, 0.005);
    const bd_result c = run(MSD_FORM_PAPER, MSD_RATES_ARTICULATED, 0, 0.01);
    CHECK_MSG(a.rate_err < 5e-11, "%g", a.rate_err);
    CHECK_MSG(c.rate_err < 5e-11, "%g", c.rate_err);
    const double ratio = a.rate_err / b.rate_err;
    CHECK_MSG(ratio > 12.0 && ratio < 20.0, "error ratio h / (h/2) %g", ratio);
    CHECK(a.spin_err < 1e-13 && c.spin_err < 1e-13);
    CHECK(a.theta_end > 4.0); /* they flew out past 4 m in 2 s */
    printf("  free booms at %.4f m after 2 s: rate error %.2e (h 10 ms), %.2e (5 ms), ratio %.1f\n",
           a.theta_end, a.rate_err, b.rate_err, ratio);
}

int main(void)
{
    RUN(closed_form_inertia_matches_the_model_at_rest);
    RUN(spin_rate_is_momentum_over_closed_form_inertia_during_deployment);
    RUN(free_booms_follow_energy_conservation_to_rk4_order);
    return TU_RESULT();
}
