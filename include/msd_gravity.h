/*
 * msd_gravity.h - central-body gravity for msd (optional; include after or instead of msd.h).
 *
 * This header is the manual of the gravity part. Conventions are those of msd.h (SI units,
 * quaternions scalar first "a <- b", body 0 = base, link k at array index k-1). The central
 * body's centre is the inertial origin and its polar (J2) axis is the inertial z axis.
 *
 * THE MODEL. Every body k is a rigid body in the field of a point mass mu, optionally with the
 * zonal J2 term. Its loads are, to second order in its own size over its distance r_k:
 *  - the force m_k a(r_k) at its centre of mass, r_k the inertial position of that centre;
 *  - the gravity-gradient couple of its own inertia J_k (about its centre of mass, MacCullagh):
 *        T_k = 3 mu / r_k^3  u x (J_k u),  u = r_k / |r_k|          (point mass)
 *    plus the J2 part of the gradient couple (see J2 below). The base's J includes the axial
 *    inertia of its reaction wheels (msd_model_add_wheel), which its own inertia leaves out.
 * The forces at the centres of mass alone carry the torques of the mass distribution BETWEEN
 * the bodies; the couples carry each body's own; together they give the gravity-gradient
 * torque of the whole system, 3 mu / R^3 U x (J_sys U) about its centre of mass, and its
 * effect on every joint, through the composite loads. (The second-order force on each body,
 * of relative size (size/r)^2, about 1e-13 in low orbit, is not applied.)
 *
 * THE TIDAL PART KEPT EXACTLY. With R the system centre of mass (inertial) and rho_k the
 * offset of body k's centre of mass from it, computed from the body-fixed geometry (relative
 * vectors only, never the difference of two large inertial positions), the acceleration at
 * body k is written (Battin)
 *     a(r_k) = g(R) + dg_k,            g(R) = -mu R / |R|^3,
 *     dg_k   = -mu / |r_k|^3 (rho_k - f(q_k) R),   q_k = rho_k.(2 R + rho_k) / |R|^2,
 *     f(q)   = (1 + q)^(3/2) - 1 = q (3 + 3q + q^2) / (1 + (1 + q)^(3/2)),
 * an exact rewriting of -mu r_k/|r_k|^3 + mu R/|R|^3 (|r_k|^2 = |R|^2 (1 + q_k), and
 * ((1+q)^(3/2) - 1)((1+q)^(3/2) + 1) = (1+q)^3 - 1) that forms the small difference of two
 * large accelerations without cancellation: dg_k has full relative precision.
 * R is O_0 + R(q0) r_cm in the PAPER form, r_inertial itself in the ORBIT form.
 *
 * WHERE THE LOADS GO. msd_gravity_loads adds the field at the system centre of mass, g(R) (with
 * J2, a_J2(R)), to loads->accel_inertial, the uniform field the library applies analytically,
 * and only each body's tidal part m_k (dg_k [+ a_J2(r_k) - a_J2(R)]) to force[k] at its centre
 * of mass (with its moment about O_k), beside the couple in moment[k]: so nothing large
 * cancels in the composite moments.
 *
 * PRECISION, AND WHAT SURVIVES IT (measured in tests/unit/test_gravity_torque.c on a 1e4 kg base
 * with a 10 m, 300 kg arm at 7000 km, gradient torque 0.02 N m, worst of 100 states, against a
 * __float128 reference):
 *  - msd_gravity_torque_about_com, built from the dg_k and the couples: 9e-18 N m (the naive
 *    -mu r_k/|r_k|^3 form: 8e-12 N m);
 *  - the torque the stored loads imply: 9e-18 N m (naive forces: 5e-12 N m), and as the
 *    dynamics sees it (ORBIT form dL/dt from these loads): 1.3e-17 N m.
 *
 * J2 (use_j2 != 0). The zonal acceleration (pole e = inertial z)
 *     a_J2(r) = -3/2 mu J2 Re^2 / |r|^4 [ (1 - 5 s^2) u + 2 s e ],  u = r/|r|, s = u.e,
 * the gradient of the J2 potential -mu J2 Re^2 P2(s) / |r|^3, acts on every body at its own
 * centre of mass, split like the point-mass part into a_J2(R) and a tidal part
 * a_J2(r_k) - a_J2(R) computed without cancellation (powers of 1 + q by expm1/log1p); and
 * each body's gradient couple gets the J2 part of the Hessian,
 *     T_J2 = -mu J2 Re^2 / (2 |r|^5) [ 6 e x Je - 30 s (e x Ju + u x Je) + (105 s^2 - 15) u x Ju ]
 * (tested against the exact torque of mass points in the J2 field).
 *
 * THE ATTITUDE of the state is normalised here (any finite non-zero q_base is accepted): the
 * callback sees the stages of a step, whose quaternions are off unit norm.
 *
 * USE IN A SIMULATION
 *     msd_gravity g;
 *     msd_gravity_earth(&g);                     point-mass Earth; g.use_j2 = 1 adds J2
 *     msd_loads_zero(&loads);
 *     loads.callback = msd_gravity_load_callback; loads.user = &g;
 *     loads.tangent = msd_gravity_load_tangent;  (optional: faster msd_linearize)
 *     msd_step(&model, &state, &loads, dt, &opts, &work, NULL);
 * A callback that adds other loads as well calls msd_gravity_loads(&g, model, state, loads)
 * itself (it ADDS to the loads). In orbit use the ORBIT form (msd_model_set_form): the PAPER
 * form's states carry the orbital momentum, and adaptive RK45 on a chain at orbital speed
 * hits its sub-step cap there even without gravity (docs/orbit_form.md).
 *
 * THE LIBRARY RULES HOLD: libc and libm only, no heap, no global mutable state, no recursion,
 * every loop bounded by MSD_MAX_LINKS. Every function returns an msd_status and, on error,
 * leaves its outputs (and the loads) untouched. Status codes: MSD_ERR_NULL (a NULL pointer),
 * MSD_ERR_MODEL (model not built), MSD_ERR_OPTION (mu not positive; with J2, radius not
 * positive; a state of unknown form), MSD_ERR_NONFINITE (NaN/Inf in the configuration or the
 * state, a centre of mass at the centre of the central body, or a non-finite load or running
 * sum), MSD_ERR_QUATERNION (a zero base attitude quaternion).
 */
#ifndef MSD_GRAVITY_H
#define MSD_GRAVITY_H

#include "msd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Earth (EGM2008 / WGS 84): gravitational parameter m^3/s^2, equatorial radius m, J2. */
#define MSD_EARTH_MU 3.986004418e14
#define MSD_EARTH_RADIUS 6378137.0
#define MSD_EARTH_J2 1.08262668e-3

/* A central body: its centre at the inertial origin, its polar axis along inertial z. */
typedef struct msd_gravity {
    double mu;       /* gravitational parameter G M, m^3/s^2, > 0 */
    double radius;   /* equatorial radius of the J2 term, m, > 0 (used only with J2) */
    double j2;       /* zonal coefficient J2 (dimensionless, finite; used only with J2) */
    int use_j2;      /* 0: point mass only; non-zero: add the J2 term */
} msd_gravity;

/* The Earth constants above, J2 off (use_j2 = 0). */
msd_status msd_gravity_earth(msd_gravity *g);

/* The gravitational acceleration at a point, both inertial (m, m/s^2): point mass, plus J2
 * when enabled. MSD_ERR_NONFINITE at the centre (r = 0). a_inertial may be r_inertial. */
msd_status msd_gravity_acceleration(const msd_gravity *g, const double r_inertial[3],
                                    double a_inertial[3]);

/* ADD the gravity loads of every body (force at its centre of mass and gradient couple, in its
 * own frame, see THE MODEL) to *loads, for the state's position, attitude and joint angles.
 * The loads' callback, user pointer and motor torques are not changed. */
msd_status msd_gravity_loads(const msd_gravity *g, const msd_model *model,
                             const msd_state *state, msd_loads *loads);

/* A load callback (msd_load_fn) that calls msd_gravity_loads with user = the msd_gravity
 * (const msd_gravity *). Returns 0 or the failing msd_status (as int, never 0). */
int msd_gravity_load_callback(const msd_model *model, const msd_state *state,
                              const msd_rates *rates, const double *Ja, msd_loads *loads,
                              void *user);

/* Its derivatives for msd_linearize, msd_step_jacobians and msd_second_order_form
 * (msd_load_tangent_fn; set loads.tangent = msd_gravity_load_tangent beside the callback), in
 * closed form: the derivative of what msd_gravity_loads adds along one column of msd_linearize's
 * x, at the state given (its quaternion of unit norm; along q_base the derivative with respect
 * to the raw component through the normalisation, e_i - q_i q). Along r_inertial, q_base and
 * theta: the tangent of the geometry (every body's turn and the move of its centre of mass
 * about the system's, of the system centre of mass and of the pole in the base frame), then of
 * g(R_I) in accel_inertial (the gravity gradient, with J2's), of Battin's tidal form and its J2
 * part (no difference of large terms) and of every couple (docs/equations.md section 16);
 * against an independent complex-step oracle in __float128 (tests/unit/test_gravity_tangent.c)
 * within 6e-15 (r), 4e-15 (q) and 2e-14 (theta) of a column's largest entry. Along the momenta,
 * the wheel momenta and the inputs, which gravity does not see: 0 with dloads untouched. Returns
 * 0, or the failing msd_status (never 1; MSD_ERR_CALLBACK for a NULL argument) with dloads
 * untouched. Cost: one geometry per call; msd_linearize and msd_second_order_form, given this
 * function itself as loads.tangent, form the geometry once for all its columns (the same bits
 * as column by column). With it msd_linearize takes 11 us at N = 1 and 157 us at N = 16, 6.4
 * to 8.6 times less than without it, and msd_second_order_form 14 and 206 us, 5.0 to 10.9
 * times less (bench/RESULTS.md "Derivatives": msd_derivative_cost `--gravity-tangent`,
 * msd_design). */
int msd_gravity_load_tangent(const msd_model *model, const msd_state *state,
                             const msd_rates *rates, int column, msd_loads *dloads, void *user);

/* Diagnostics: the gravity-gradient torque on the whole system about its centre of mass, base
 * frame (N m): sum_k rho_k x m_k (dg_k + a_J2(r_k) - a_J2(R)) + sum_k (couples), with the
 * exact tidal parts (the uniform part has no moment about the centre of mass). r_cm_inertial
 * (may be NULL) receives the system centre of mass R, inertial (m). */
msd_status msd_gravity_torque_about_com(const msd_gravity *g, const msd_model *model,
                                        const msd_state *state, double torque_base[3],
                                        double r_cm_inertial[3]);

#ifdef __cplusplus
}
#endif
#endif /* MSD_GRAVITY_H */
