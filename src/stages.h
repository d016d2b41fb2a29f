/* stages.h - the stages of one derivative evaluation, each in its room (file), listed by
 * msd_eval (src/evaluate.c) in the order of docs/equations.md. Stage functions take checked
 * arguments, make no argument checks and never call a public msd_* function; they read the
 * model and write the workspace. Not installed. */
#ifndef MSD_STAGES_H
#define MSD_STAGES_H

#include "msd.h"

/* ---- the evaluation (src/evaluate.c) ---- */

/* One derivative evaluation, the list of stages, without argument checks (the integrator's
 * stages, the linearisation). */
msd_status msd_eval(const msd_model *m, const msd_state *s, const msd_loads *loads, msd_work *w,
                    msd_state *d);
/* The position stage of the Cholesky path whatever the model's rates method (msd_state_set,
 * the second-order form): rotations, composites, mass matrix, L D L^T. */
msd_status msd_factor_mass_matrix(const msd_model *m, const double *theta, msd_work *w);

/* ---- position ---- */

/* rotations: cos and sin of the internal joint angles (and of twice them), k = 1..n, and the
 * joint offsets at the displacements of prismatic joints (src/rotation.c) */
void msd_stage_rotations(const msd_model *m, const double *theta, msd_work *w);
/* mass properties: composite C_k and J_k about O_k, inward (Eqs. 37-38; src/mass_properties.c) */
void msd_stage_composites(const msd_model *m, msd_work *w);
/* composite first moments C_k only (the articulated path does not form the J_k) */
void msd_stage_first_moments(const msd_model *m, msd_work *w);
/* mass matrix M from the composites (base block, joint columns Eqs. 39, 46-47; src/mass_matrix.c) */
void msd_stage_mass_matrix(const msd_model *m, msd_work *w);
/* Cholesky factorisation M = L D L^T (a tree: L^T D L leaves first, the joint rows packed);
 * MSD_ERR_SINGULAR if M is not numerically positive definite (w->singular_dof the pivot) */
msd_status msd_stage_cholesky(const msd_model *m, msd_work *w);
/* solve M x = b with the factor of msd_stage_cholesky (dof entries) */
void msd_stage_solve(const msd_model *m, const msd_work *w, const double *b, double *x);
/* M^-1 (dof x dof, symmetric) from the factor of msd_stage_cholesky (the analytic
 * linearisation, src/linearize_exact.c) */
void msd_stage_inverse(const msd_model *m, const msd_work *w, double (*Minv)[MSD_MAX_DOF]);
/* the O(N) path's inward pass (rotations done): articulated inertias, M factorised without
 * forming it, and in the same pass the momenta p carried inward; MSD_ERR_SINGULAR for a joint
 * pivot (src/articulated.c) */
msd_status msd_stage_articulated(const msd_model *m, const double *p, msd_work *w);

/* ---- rates ---- */

/* V = M^-1 p from the L D L^T factor into w->rates (base and joint rates; src/rates.c) */
void msd_stage_rates(const msd_model *m, const double *p, msd_work *w);
/* V = M^-1 p on the O(N) path (msd_stage_articulated done): the base, then outward the joint
 * rates and on the way the body velocities w->w, w->v; MSD_ERR_SINGULAR for the base's pivots
 * (src/articulated.c) */
msd_status msd_stage_rates_articulated(const msd_model *m, const double *p, msd_work *w);
/* outward pass from the base velocity v0 (base frame) and the rates' w_base and thetadot */
void msd_stage_velocities_from(const msd_model *m, const double v0[3], msd_work *w);
/* wheel rates relative to the base from the wheel momenta hw and the base rate */
void msd_stage_wheel_rates(const msd_model *m, const double *hw, msd_work *w);
/* Every rate finite (each checked, no early exit: no branch on the data). */
int msd_rates_finite(const msd_model *m, const msd_rates *r);

/* ---- loads ---- */

/* The constant loads, kept in the workspace (loads.c). */
void msd_stage_keep_loads(const msd_model *m, const msd_loads *loads, msd_work *w);
/* what the callback adds to w->loads (the kept constant loads) (called with
 * finite rates only; MSD_ERR_NONFINITE otherwise, MSD_ERR_CALLBACK when it fails; src/loads.c) */
msd_status msd_stage_callback(const msd_model *m, const msd_state *s, const msd_loads *loads,
                              msd_work *w);
/* inward pass: composite external loads F_k, G_k; joint torques from motors, springs, dampers */
void msd_stage_loads(const msd_model *m, const msd_loads *ld, const double *theta, msd_work *w);

/* ---- momenta ---- */

/* inward pass: relative linear momenta Q_k and angular momenta H_k (about O_k), k = N..1, and
 * Q_0 (src/momenta.c; H_0 is the form's, msd_form_loads) */
void msd_stage_momenta(const msd_model *m, msd_work *w);

/* ---- derivatives ---- */

/* joint momenta, wheel momenta, attitude and joint angles (src/derivatives.c; the base
 * momenta and position are the form's, msd_form_derivatives) */
void msd_stage_derivatives(const msd_model *m, const msd_state *s, const msd_loads *ld,
                           const msd_work *w, msd_state *d);

/* ---- the form (src/form.c): every difference between MSD_FORM_PAPER and MSD_FORM_ORBIT ---- */

/* The base attitude as one evaluation uses it. */
typedef struct msd_attitude {
    msd_mat3 R;  /* R(q_0 / |q_0|): ORBIT form only (its momenta and v_cm; msd_form_momenta) */
    msd_mat3 Rh; /* |q_0|^2 R(q_0 / |q_0|) (msd_quat_to_matrix_homogeneous) */
    double inv;  /* 1 / |q_0|^2 */
} msd_attitude;

/* before the stages: the momenta p that M V = p is solved for (PAPER [P_0; H_0; Ha], ORBIT
 * those of the motion relative to the centre of mass), less the wheels'; a->R (ORBIT) */
void msd_form_momenta(const msd_model *m, const msd_state *s, msd_attitude *a, double *p);
/* after the rates: ORBIT v_0 = v_0' + v_cm (the body velocities stay relative) */
void msd_form_rates(const msd_model *m, const msd_state *s, const msd_attitude *a, msd_work *w);
/* after the loads and momenta stages (a->Rh, a->inv set): w->H[0]; PAPER the uniform field's
 * composite loads; ORBIT the centre-of-mass frame's loads and dP_I/dt, dL_I/dt */
void msd_form_loads(const msd_model *m, const msd_state *s, const msd_loads *ld,
                    const msd_attitude *a, msd_work *w, msd_state *d);
/* after the derivatives stage: PAPER dP_0/dt, dH_0/dt, dR_0/dt; ORBIT dR_cm/dt */
void msd_form_derivatives(const msd_model *m, const msd_state *s, const msd_attitude *a,
                          const msd_work *w, msd_state *d);
/* msd_state_set: the momenta of the physical rates V (w holds M, factorised), with the wheels'
 * hsum (base frame) added to H_0; r_inertial moved to the centre of mass in the ORBIT form */
void msd_form_state_momenta(const msd_model *m, const msd_work *w, const double *V,
                            const double hsum[3], msd_state *s);
/* msd_base_position: R_0 (inertial) of a checked state; w is used in the ORBIT form */
void msd_form_base_position(const msd_model *m, const msd_state *s, msd_work *w, double r0[3]);
/* msd_state_convert: a change dh of the base-frame wheel momenta in H_0's components for form
 * (ORBIT: inertial, R(q) dh) */
void msd_form_h0_components(msd_form form, const double q[4], double dh[3]);

/* msd_gravity_*: the system centre of mass from the state's position, R_inertial (inertial)
 * and R_base = R^T R_inertial, with R = R(q_0) and r_cm the centre of mass from O_0 (base
 * frame); PAPER R_I = r_inertial + R r_cm, ORBIT R_I = r_inertial */
void msd_form_centre_of_mass(const msd_state *s, const msd_mat3 *R, const double r_cm[3],
                             double R_base[3], double R_inertial[3]);
/* msd_work_body_velocity: v_k (internal frame k') of the last evaluation of w, in its form
 * (ORBIT: the relative v'_k plus the centre of mass's velocity v_cm) */
void msd_form_body_velocity(const msd_model *m, const msd_work *w, int body, double v[3]);
/* diagnostics: twice the base's share of the kinetic energy, V_0 . p_0 (PAPER v_0 . P_0 +
 * w_0 . H_0; ORBIT w_0 . R^T L_I + |P_I|^2 / M_0), from the state and its rates */
double msd_form_base_energy(const msd_model *m, const msd_state *s, const msd_rates *r);
/* diagnostics: the linear momentum and the base's angular momentum (PAPER about O_0, ORBIT
 * about the centre of mass) in inertial components */
void msd_form_inertial_momenta(const msd_state *s, double p[3], double h[3]);
/* diagnostics: the linear momentum in base-frame components */
void msd_form_base_P(const msd_state *s, double Pb[3]);

/* ---- model build (src/frames.c) ---- */

/* The internal joint frames and the constants in them. */
void msd_build_frames(msd_model *m);

#endif /* MSD_STAGES_H */
