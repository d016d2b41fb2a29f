/* mc_columns.h - the metric columns of an msd-mc summary row, shared by msd-mc and
 * msd-mc-merge (which prints their statistics). Every metric is >= 0 and larger is worse. */
#ifndef MSD_MC_COLUMNS_H
#define MSD_MC_COLUMNS_H

#define MC_METRIC_COUNT 8

/* name, unit, meaning */
static const char *const MC_METRIC[MC_METRIC_COUNT][3] = {
    {"att_max_deg", "deg", "largest base attitude excursion from the initial attitude"},
    {"w_base_max", "rad/s", "largest base angular rate |w_base|"},
    {"torque_max", "N m",
     "largest control torque |u_k| of any joint, a prismatic joint's force in N (0 without a "
     "controller)"},
    {"theta_err", "rad",
     "final max_k |theta_k - theta_d,k(t_end)|, a prismatic joint's in m (nan without a "
     "controller)"},
    {"ee_err", "m", "final end-effector error in the base frame (nan without a controller)"},
    {"energy_err", "J", "|T(t_end) - T(0)| (a conservation error when no torque or load acts)"},
    {"p_err", "N s", "|P(t_end) - P(0)| (a conservation error when no external load acts)"},
    {"h_err", "N m s", "|H(t_end) - H(0)| (a conservation error when no external load acts)"},
};

#endif /* MSD_MC_COLUMNS_H */
