/* kinematics.c - kinematics of points of the tree (msd_kinematics.h Eqs. 1-2): body poses,
 * the pose, velocity and Jacobians of a point, and the generalised Jacobian of the
 * free-floating robot (Umetani and Yoshida) with the base-block factor it shares with the
 * inverse dynamics. Reads the model's link data through the public API of msd.h (argument
 * checks, msd_mass_matrix, msd_state_convert) and the one pose routine (src/pose.c). */
#include "analysis.h"

#include <math.h>
#include <string.h>

/* ---- argument checks ---- */

/* Model and state valid (msd_base_position checks both), r0 = inertial position of O_0. */
msd_status msd_analysis_check_state(const msd_model *model, const msd_state *state, double r0[3])
{
    if (model == NULL || state == NULL) {
        return MSD_ERR_NULL;
    }
    return msd_base_position(model, state, NULL, r0);
}

static msd_status check_body_point(const msd_model *model, int body, const double point[3])
{
    if (body < 0 || body > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    if (point != NULL && !msd_all_finite(point, 3)) {
        return MSD_ERR_NONFINITE;
    }
    return MSD_OK;
}

/* ---- position kinematics: outward from each parent p, R_k = R_p A_k, r_k = r_p + R_p b_k
 *      (a prismatic joint's b_k holds its displacement; src/pose.c) ---- */

msd_status msd_chain_kinematics(const msd_model *model, const double *theta,
                                const msd_mat3 *R_root, const double r_root[3], msd_kinematics *K)
{
    K->n = model->n;
    memset(K->axis[0], 0, sizeof(K->axis[0]));
    const msd_status st = msd_chain_pose(model, theta, model->n, R_root, r_root, K->R, K->r);
    if (st != MSD_OK) {
        return st;
    }
    for (int k = 1; k <= model->n; ++k) {
        if (!isfinite(K->r[k][0] + K->r[k][1] + K->r[k][2])) {
            return MSD_ERR_NONFINITE; /* finite offsets whose sum overflows */
        }
        m3_mul_v(K->axis[k], &K->R[k], model->axis[k]);
    }
    return MSD_OK;
}

msd_status msd_kinematics_compute(const msd_model *model, const msd_state *state,
                                  msd_kinematics *kin)
{
    double r0[3];
    msd_status st = msd_analysis_check_state(model, state, r0);
    if (st != MSD_OK) {
        return st;
    }
    if (kin == NULL) {
        return MSD_ERR_NULL;
    }
    msd_mat3 R0;
    msd_quat_to_matrix_normalised(state->q_base, &R0); /* inertial <- base */
    msd_kinematics K;
    st = msd_chain_kinematics(model, state->theta, &R0, r0, &K);
    if (st != MSD_OK) {
        return st;
    }
    *kin = K;
    return MSD_OK;
}

/* inertial position of a point of body k */
static void point_position(const msd_kinematics *K, int body, const double point[3],
                           double r[3])
{
    double d[3] = {0.0, 0.0, 0.0};
    if (point != NULL) {
        m3_mul_v(d, &K->R[body], point);
    }
    for (int i = 0; i < 3; ++i) {
        r[i] = K->r[body][i] + d[i];
    }
}

/* The kinematics of a checked state, then body and point checked (msd_point_pose and
 * msd_point_jacobian check in this order). */
static msd_status body_point_kinematics(const msd_model *model, const msd_state *state,
                                        int body, const double point[3], msd_kinematics *K)
{
    const msd_status st = msd_kinematics_compute(model, state, K);
    if (st != MSD_OK) {
        return st;
    }
    return check_body_point(model, body, point);
}

msd_status msd_point_pose(const msd_model *model, const msd_state *state, int body,
                          const double point[3], double r_inertial[3], double R[3][3])
{
    msd_kinematics K;
    msd_status st = body_point_kinematics(model, state, body, point, &K);
    if (st != MSD_OK) {
        return st;
    }
    double rp[3];
    point_position(&K, body, point, rp);
    if (!msd_all_finite(rp, 3)) {
        return MSD_ERR_NONFINITE; /* a finite point so far out that its position overflows */
    }
    if (r_inertial != NULL) {
        memcpy(r_inertial, rp, sizeof(rp));
    }
    if (R != NULL) {
        memcpy(R, K.R[body].m, sizeof(K.R[body].m));
    }
    return MSD_OK;
}

/* ---- Jacobians (msd_kinematics.h Eq. 1) ---- */

static void jacobians(const msd_model *model, const msd_kinematics *K, int body,
                      const double point[3], double Jb[6][6], double J[6][MSD_MAX_LINKS])
{
    double rp[3];
    point_position(K, body, point, rp);
    memset(Jb, 0, sizeof(double[6][6]));
    memset(J, 0, sizeof(double[6][MSD_MAX_LINKS]));
    const double d0[3] = {rp[0] - K->r[0][0], rp[1] - K->r[0][1], rp[2] - K->r[0][2]};
    /* v_p = R_0 v_0 + (R_0 w_0) x d0 = R_0 v_0 - d0^ R_0 w_0;  w = R_0 w_0 */
    for (int j = 0; j < 3; ++j) {
        const double col[3] = {K->R[0].m[0][j], K->R[0].m[1][j], K->R[0].m[2][j]};
        double c[3];
        v3_cross(c, col, d0);
        for (int i = 0; i < 3; ++i) {
            Jb[i][j] = col[i];
            Jb[i][3 + j] = c[i];
            Jb[3 + i][3 + j] = col[i];
        }
    }
    /* the joints j on the path from the body to the base (its ancestors and its own joint;
     * the other columns are zero): revolute v_p += a_j x (r_p - r_j) thetadot_j,
     * w += a_j thetadot_j; prismatic v_p += a_j thetadot_j */
    for (int j = body, hops = 0; j >= 1 && hops < MSD_MAX_LINKS; j = model->parent[j], ++hops) {
        if (model->type[j] == MSD_JOINT_PRISMATIC) {
            for (int i = 0; i < 3; ++i) {
                J[i][j - 1] = K->axis[j][i];
                J[3 + i][j - 1] = 0.0;
            }
            continue;
        }
        const double d[3] = {rp[0] - K->r[j][0], rp[1] - K->r[j][1], rp[2] - K->r[j][2]};
        double c[3];
        v3_cross(c, K->axis[j], d);
        for (int i = 0; i < 3; ++i) {
            J[i][j - 1] = c[i];
            J[3 + i][j - 1] = K->axis[j][i];
        }
    }
}

msd_status msd_point_jacobian(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double Jb[6][6], double J[6][MSD_MAX_LINKS])
{
    msd_kinematics K;
    msd_status st = body_point_kinematics(model, state, body, point, &K);
    if (st != MSD_OK) {
        return st;
    }
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    jacobians(model, &K, body, point, jb, jm);
    for (int i = 0; i < 6; ++i) {
        if (!msd_all_finite(jb[i], 6) || !msd_all_finite(jm[i], model->n)) {
            return MSD_ERR_NONFINITE; /* offsets so large that r_p - r_j overflows */
        }
    }
    if (Jb != NULL) {
        memcpy(Jb, jb, sizeof(jb));
    }
    if (J != NULL) {
        memcpy(J, jm, sizeof(jm));
    }
    return MSD_OK;
}

msd_status msd_point_velocity(const msd_model *model, const msd_state *state, int body,
                              const double point[3], double v_inertial[3], double w_inertial[3])
{
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    msd_status st = msd_point_jacobian(model, state, body, point, jb, jm);
    if (st != MSD_OK) {
        return st;
    }
    msd_rates V;
    st = msd_rates_get(model, state, NULL, &V);
    if (st != MSD_OK) {
        return st;
    }
    double out[6];
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) {
            s += jb[i][j] * V.v_base[j] + jb[i][3 + j] * V.w_base[j];
        }
        for (int j = 0; j < model->n; ++j) {
            s += jm[i][j] * V.thetadot[j];
        }
        out[i] = s;
    }
    if (!msd_all_finite(out, 6)) {
        return MSD_ERR_NONFINITE;
    }
    if (v_inertial != NULL) {
        memcpy(v_inertial, out, 3 * sizeof(double));
    }
    if (w_inertial != NULL) {
        memcpy(w_inertial, out + 3, 3 * sizeof(double));
    }
    return MSD_OK;
}

/* ---- free floating (msd_kinematics.h Eq. 2) ---- */

/* M (row-major dof x dof) and the Cholesky factor of its base block */
msd_status msd_mass_and_base_factor(const msd_model *model, const msd_state *state, double *M,
                                    msd_mat6 *L)
{
    const msd_status st = msd_mass_matrix(model, state, NULL, M);
    if (st != MSD_OK) {
        return st;
    }
    const int dof = 6 + model->n;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            L->m[i][j] = M[i * dof + j];
        }
    }
    return msd_chol6(L) ? MSD_OK : MSD_ERR_SINGULAR;
}

msd_status msd_generalized_jacobian(const msd_model *model, const msd_state *state, int body,
                                    const double point[3], msd_free_floating *ff)
{
    double jb[6][6], jm[6][MSD_MAX_LINKS];
    msd_status st = msd_point_jacobian(model, state, body, point, jb, jm);
    if (st != MSD_OK) {
        return st;
    }
    if (ff == NULL) {
        return MSD_ERR_NULL;
    }
    double M[MSD_MAX_DOF * MSD_MAX_DOF];
    msd_mat6 L;
    st = msd_mass_and_base_factor(model, state, M, &L);
    if (st != MSD_OK) {
        return st;
    }
    /* p_b = [P_0; H_0] in the base frame: the PAPER form's states */
    msd_state paper = *state;
    st = msd_state_convert(model, &paper, MSD_FORM_PAPER);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n, dof = 6 + n;
    msd_free_floating out;
    memset(&out, 0, sizeof(out));
    out.n = n;
    /* the wheels' axial momenta are part of H_0 but not of M V: held, like stored momentum */
    double y[6] = {paper.P0[0], paper.P0[1], paper.P0[2], paper.H0[0], paper.H0[1], paper.H0[2]};
    for (int i = 0; i < model->n_wheels; ++i) {
        for (int c = 0; c < 3; ++c) {
            y[3 + c] -= paper.hw[i] * model->wheel_axis[i][c];
        }
    }
    msd_chol6_solve(&L, y);
    memcpy(out.base_drift, y, sizeof(y));
    for (int j = 0; j < n; ++j) {
        double x[6];
        for (int i = 0; i < 6; ++i) {
            x[i] = M[i * dof + 6 + j];
        }
        msd_chol6_solve(&L, x);
        for (int i = 0; i < 6; ++i) {
            out.base_map[i][j] = -x[i];
        }
    }
    /* J_g = J + J_b base_map, drift = J_b base_drift */
    for (int i = 0; i < 6; ++i) {
        double s = 0.0;
        for (int c = 0; c < 6; ++c) {
            s += jb[i][c] * out.base_drift[c];
        }
        out.drift[i] = s;
        for (int j = 0; j < n; ++j) {
            double g = jm[i][j];
            for (int c = 0; c < 6; ++c) {
                g += jb[i][c] * out.base_map[c][j];
            }
            out.Jg[i][j] = g;
        }
    }
    if (!msd_all_finite(out.drift, 6) || !msd_all_finite(&out.Jg[0][0], 6 * MSD_MAX_LINKS)) {
        return MSD_ERR_NONFINITE;
    }
    *ff = out;
    return MSD_OK;
}

