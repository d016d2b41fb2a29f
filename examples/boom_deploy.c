/* boom_deploy.c - a spinning spacecraft (600 kg, 1 rad/s about its major axis) deploys a
 * balanced pair of 20 kg booms on prismatic joints by 3 m each (models/boom_deploy.h: the
 * model, the deployer, and the closed form w(t) = H / I(theta(t)) with I from the booms'
 * positions). The spin rate falls as the inertia grows, as conservation of angular momentum
 * requires: from 1 rad/s to I(0) / I(3 m) of it. tests/system/test_boom_deploy.c checks the
 * closed form, and the energy of booms released free (no deployer) against theirs.
 * CSV on stdout: t, boom lengths (m), boom 1 rate (m/s), the deployer's reference (m), spin
 * rate and its closed form (rad/s), their difference over w_0, spin (rpm), deployer force on
 * boom 1 (N). Summary on stderr. Plot: examples/plots/boom_deploy.gp. */
#include "boom_deploy.h"

#include <stdlib.h>

int main(void)
{
    const bd_options o = {MSD_FORM_ORBIT, MSD_RATES_AUTO, 1, 0.01, 100.0, 20};
    bd_result r;
    const msd_status st = bd_run(&o, stdout, &r);
    if (st != MSD_OK) {
        fprintf(stderr, "boom_deploy failed: %s\n", msd_status_str(st));
        return EXIT_FAILURE;
    }
    fprintf(stderr, "spin inertia %.4f -> %.4f kg m^2 (booms at %.6f m), spin rate %.6f -> %.6f "
                    "rad/s (closed form I(0)/I(end) w_0 = %.6f)\n",
            r.I_start, r.I_end, r.theta_end, BD_W0, r.w_end, r.I_start / r.I_end * BD_W0);
    fprintf(stderr, "spin rate against the closed form H / I(theta): largest difference %.2e of "
                    "w_0; transverse base rates below %.1e rad/s\n",
            r.spin_err, r.transverse);
    fprintf(stderr, "deployer: largest lag behind the reference %.2e m, largest force %.2f N\n",
            r.lag_max, r.u_max);
    return 0;
}
