/* fuzz_numeric.c - the libFuzzer targets of the numeric API (msd.h). The input bytes become a
 * model (masses, centres of mass, inertias, offsets b, fixed rotations q, axes, springs and
 * dampers, n, reaction wheels), a state (by msd_state_set or written directly: momenta, wheel
 * momenta, position, attitude, angles, form), loads (forces, couples, joint and wheel motor
 * torques, a state-dependent callback that may fail or add a NaN) and step options, through
 * fz_real and the readers of fuzz_common.h: raw doubles mixed with physical ranges, so that NaN,
 * Inf, subnormals, huge and tiny values and near-singular mass distributions all occur.
 *
 * Targets (each an entry point below, linked by fuzz_entry.c; tests/fuzz/README.md):
 *   fuzz_numeric      every entry point, both rate methods, one scenario per input (slow: the
 *                     replay path of the seeds and findings written for it);
 *   fuzz_model        msd_model_build (and a rebuild from its own fields), msd_model_add_wheel,
 *                     msd_model_set_rates_method / _set_form, msd_model_mass,
 *                     msd_joint_rotation, msd_link_vector, msd_loads_zero / _add_force /
 *                     _add_couple;
 *   fuzz_state        msd_state_set, msd_base_position, msd_state_convert, msd_rates_get;
 *   fuzz_diagnostics  msd_kinetic_energy, msd_momentum_inertial, msd_center_of_mass,
 *                     msd_axial_inertias, msd_mass_matrix;
 *   fuzz_derivatives  msd_derivatives with loads and the callback;
 *   fuzz_step         msd_step (RK4, RK45, adaptive RK45 with its sub-step cap), then
 *                     msd_rates_get of the stepped state.
 * Every target but fuzz_numeric reads n biased small (fz_n_small) and runs one rate method per
 * input (selector bit 1), fuzz_numeric both on the same bytes.
 *
 * Invariants (abort on violation):
 *  - every call returns a status in [0, MSD_STATUS_COUNT);
 *  - on a non-OK status the outputs (and the model, state, loads it may write) are
 *    unchanged, byte for byte (msd_step's info excepted: written once it has evaluated);
 *  - const inputs (model, state, loads, options) are never written;
 *  - on MSD_OK the outputs are finite (rates, derivatives, the stepped state and its unit
 *    attitude, energy, momenta, centre of mass, axial inertias, mass matrix, rotations);
 *  - structure: the mass matrix is exactly symmetric and its joint diagonal is exactly the
 *    axial inertias; joint rotations are orthonormal; msd_step's t + t_lo advances by dt
 *    (compensated: t = fl(t + dt), t_lo its error, from t_lo = 0) and its info is consistent with the method (RK4: 4 evaluations; RK45: 7; adaptive:
 *    at most 1 + 6 attempts <= 1 + 6 cap, err_norm <= 1 unless the cap was hit); a step
 *    that fails after evaluating reports what it spent within the same cap;
 *  - determinism: the work contents never matter (a garbage-filled and a zeroed workspace,
 *    and work = NULL, give the same bits);
 *  - a failing callback always turns into MSD_ERR_CALLBACK, and MSD_ERR_CALLBACK only comes
 *    from a failing callback;
 *  - a model rebuilt from its own fields builds;
 *  - and no sanitizer report (ASan + UBSan), no timeout (bounded work per call).
 */
#include "fuzz_common.h"
#include "fuzz_targets.h"

/* fz_n_small: the fast targets' n is 0..SMALL_N-1 for most bytes */
#define SMALL_N 5

/* ---- checks of the outputs ---- */

static int rates_finite(const msd_model *m, const msd_rates *v)
{
    return fz_finite(v->v_base, 3) && fz_finite(v->w_base, 3) && fz_finite(v->thetadot, m->n) &&
           fz_finite(v->wheel_rate, m->n_wheels);
}

/* two states field by field, bit for bit (msd_state has padding after form: no memcmp of
 * states the library wrote) */
static int state_same(const msd_state *a, const msd_state *b)
{
    return memcmp(&a->t, &b->t, sizeof(a->t)) == 0 && a->form == b->form &&
           memcmp(a->P0, b->P0, sizeof(a->P0)) == 0 && memcmp(a->H0, b->H0, sizeof(a->H0)) == 0 &&
           memcmp(a->Ha, b->Ha, sizeof(a->Ha)) == 0 &&
           memcmp(a->r_inertial, b->r_inertial, sizeof(a->r_inertial)) == 0 &&
           memcmp(a->q_base, b->q_base, sizeof(a->q_base)) == 0 &&
           memcmp(a->theta, b->theta, sizeof(a->theta)) == 0 &&
           memcmp(a->hw, b->hw, sizeof(a->hw)) == 0;
}

/* the rates of one recovery, compared over the model's entries */
static int rates_equal(const msd_model *m, const msd_rates *a, const msd_rates *b)
{
    return memcmp(a->v_base, b->v_base, sizeof(a->v_base)) == 0 &&
           memcmp(a->w_base, b->w_base, sizeof(a->w_base)) == 0 &&
           memcmp(a->thetadot, b->thetadot, sizeof(double) * (size_t)m->n) == 0 &&
           memcmp(a->wheel_rate, b->wheel_rate, sizeof(double) * (size_t)m->n_wheels) == 0;
}

/* Storage of one scenario (large: static, one fuzzing thread). */
static msd_work work, work2;
static double mass_matrix[MSD_MAX_DOF * MSD_MAX_DOF + 1]; /* + 1: a guard entry */

/* ---- the calls ---- */

static void check_rates(const msd_model *m, const msd_state *s)
{
    msd_model m0 = *m;
    msd_state s0 = *s;
    msd_rates v, v2, pat;
    memset(&pat, 0x5a, sizeof(pat));
    v = pat;
    v2 = pat;
    const msd_status st = FZ_STATUS(msd_rates_get(m, s, &work, &v));
    FZ_SAME(m, &m0, sizeof(m0));
    FZ_SAME(s, &s0, sizeof(s0));
    if (st != MSD_OK) {
        FZ_SAME(&v, &pat, sizeof(v));
    } else {
        FZ_REQUIRE(rates_finite(m, &v));
    }
    /* work = NULL (a local workspace) gives the same status and bits */
    const msd_status st2 = FZ_STATUS(msd_rates_get(m, s, NULL, &v2));
    FZ_REQUIRE(st2 == st);
    if (st == MSD_OK) {
        FZ_REQUIRE(rates_equal(m, &v, &v2));
    } else {
        FZ_SAME(&v2, &pat, sizeof(v2));
    }
}

/* What a workspace holds after a successful evaluation (msd.h, msd_work_*): the rates
 * msd_rates_get recovers from the same state, the axial inertias msd_axial_inertias forms at
 * its angles (the same bits, msd.h), every body's velocities, the loads without callback;
 * results that overflow are MSD_ERR_NONFINITE. */
static void check_work_access(const msd_model *m, const msd_state *s, const msd_work *w)
{
    /* rates that overflow (an ORBIT state whose v_0 = v' + v_cm is not finite, while the
     * dynamics, which use v', are) give MSD_ERR_NONFINITE, as msd_rates_get does */
    msd_rates v, v2;
    const msd_status sr = FZ_STATUS(msd_work_rates(m, w, &v));
    FZ_REQUIRE(sr == FZ_STATUS(msd_rates_get(m, s, NULL, &v2)));
    FZ_REQUIRE(sr == MSD_OK || sr == MSD_ERR_NONFINITE);
    if (sr == MSD_OK) {
        FZ_REQUIRE(rates_equal(m, &v, &v2));
    }
    double Ja[MSD_MAX_LINKS], Ja2[MSD_MAX_LINKS];
    const msd_status sa = FZ_STATUS(msd_work_axial_inertias(m, w, Ja));
    FZ_REQUIRE(sa == MSD_OK || sa == MSD_ERR_NONFINITE);
    if (FZ_STATUS(msd_axial_inertias(m, s, NULL, Ja2)) == MSD_OK) {
        /* a finding, fixed (tests/fuzz/findings/README.md 5): with a prismatic joint the
         * joint offsets at the displacements were not carried into the local workspace */
        FZ_REQUIRE(sa == MSD_OK);
        FZ_SAME(Ja, Ja2, sizeof(double) * (size_t)m->n);
    }
    for (int k = 0; k <= m->n; ++k) {
        double wk[3], vk[3];
        const msd_status sb = FZ_STATUS(msd_work_body_velocity(m, w, k, wk, vk));
        FZ_REQUIRE(sb == MSD_OK || sb == MSD_ERR_NONFINITE);
        if (sb == MSD_OK) {
            FZ_REQUIRE(fz_finite(wk, 3) && fz_finite(vk, 3));
        }
    }
    msd_loads l;
    FZ_REQUIRE(FZ_STATUS(msd_work_loads(m, w, &l)) == MSD_OK);
    FZ_REQUIRE(l.callback == NULL && l.user == NULL);
}

static void check_derivatives(const msd_model *m, const msd_state *s, const msd_loads *ld,
                              fz_cb *cb)
{
    msd_model m0 = *m;
    msd_state s0 = *s, d, pat;
    msd_loads l0;
    memset(&l0, 0, sizeof(l0));
    if (ld != NULL) {
        l0 = *ld;
    }
    memset(&pat, 0x5a, sizeof(pat));
    d = pat;
    fz_cb_reset(cb);
    const msd_status st = FZ_STATUS(msd_derivatives(m, s, ld, &work, &d));
    FZ_SAME(m, &m0, sizeof(m0));
    FZ_SAME(s, &s0, sizeof(s0));
    if (ld != NULL) {
        FZ_SAME(ld, &l0, sizeof(l0));
    }
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (cb->failed != 0));
    if (st != MSD_OK) {
        FZ_SAME(&d, &pat, sizeof(d));
        return;
    }
    FZ_REQUIRE(fz_finite(d.P0, 3) && fz_finite(d.H0, 3) && fz_finite(d.Ha, m->n) &&
               fz_finite(d.r_inertial, 3) && fz_finite(d.q_base, 4) && fz_finite(d.theta, m->n) &&
               fz_finite(d.hw, m->n_wheels));
    FZ_REQUIRE(d.t == 1.0);
    /* the workspace's previous contents do not matter */
    msd_state d2;
    memset(&work2, 0xa5, sizeof(work2));
    fz_cb_reset(cb);
    FZ_REQUIRE(FZ_STATUS(msd_derivatives(m, s, ld, &work2, &d2)) == MSD_OK);
    FZ_REQUIRE(state_same(&d, &d2));
    FZ_REQUIRE(d.form == s->form);
    check_work_access(m, s, &work2);
}

/* msd_base_position and msd_state_convert (on a copy; the scenario keeps its state) */
static void check_forms(fz_reader *r, const msd_model *m, const msd_state *s)
{
    const msd_model m0 = *m;
    const msd_state s0 = *s;
    const uint64_t pat64 = 0x5a5a5a5a5a5a5a5aull;
    double pat;
    memcpy(&pat, &pat64, sizeof(pat));
    double r0[3] = {pat, pat, pat};
    const msd_status sb = FZ_STATUS(msd_base_position(m, s, (fz_u8(r) & 1) ? &work : NULL, r0));
    if (sb == MSD_OK) {
        FZ_REQUIRE(fz_finite(r0, 3));
        if (s->form == MSD_FORM_PAPER) {
            FZ_REQUIRE(memcmp(r0, s->r_inertial, sizeof(r0)) == 0);
        }
    } else {
        for (int i = 0; i < 3; ++i) {
            FZ_REQUIRE(memcmp(&r0[i], &pat, sizeof(pat)) == 0);
        }
    }
    FZ_SAME(m, &m0, sizeof(m0));
    FZ_SAME(s, &s0, sizeof(s0));

    static const int TARGETS[4] = {MSD_FORM_PAPER, MSD_FORM_ORBIT, 2, -1};
    const int target = TARGETS[fz_u8(r) & 3];
    msd_state c = *s;
    const msd_status sc = FZ_STATUS(msd_state_convert(m, &c, (msd_form)target));
    FZ_SAME(m, &m0, sizeof(m0));
    if (sc != MSD_OK) {
        FZ_SAME(&c, s, sizeof(c));
        return;
    }
    FZ_REQUIRE(target == MSD_FORM_PAPER || target == MSD_FORM_ORBIT);
    FZ_REQUIRE((int)c.form == target && fz_state_finite(m, &c));
    FZ_REQUIRE(c.t == s->t);
    if (target == (int)s->form) {
        FZ_SAME(&c, s, sizeof(c)); /* nothing to convert */
    }
}

static void check_diagnostics(fz_reader *r, const msd_model *m, const msd_state *s)
{
    msd_model m0 = *m;
    msd_state s0 = *s;
    const uint64_t pat64 = 0x5a5a5a5a5a5a5a5aull;
    double pat;
    memcpy(&pat, &pat64, sizeof(pat));

    double e = pat;
    msd_status st = FZ_STATUS(msd_kinetic_energy(m, s, (fz_u8(r) & 1) ? &work : NULL, &e));
    FZ_REQUIRE(st == MSD_OK ? isfinite(e) : memcmp(&e, &pat, sizeof(e)) == 0);

    double p[3] = {pat, pat, pat}, h[3] = {pat, pat, pat};
    const uint8_t which = fz_u8(r) % 3;
    st = FZ_STATUS(msd_momentum_inertial(m, s, which == 1 ? NULL : p, which == 2 ? NULL : h));
    for (int i = 0; i < 3; ++i) {
        if (st == MSD_OK) {
            FZ_REQUIRE(which == 1 || isfinite(p[i]));
            FZ_REQUIRE(which == 2 || isfinite(h[i]));
        } else {
            FZ_REQUIRE(memcmp(&p[i], &pat, sizeof(pat)) == 0);
            FZ_REQUIRE(memcmp(&h[i], &pat, sizeof(pat)) == 0);
        }
    }

    double rc[3] = {pat, pat, pat}, vc[3] = {pat, pat, pat};
    st = FZ_STATUS(msd_center_of_mass(m, s, (fz_u8(r) & 1) ? &work : NULL, rc, vc));
    for (int i = 0; i < 3; ++i) {
        if (st == MSD_OK) {
            FZ_REQUIRE(isfinite(rc[i]) && isfinite(vc[i]));
        } else {
            FZ_REQUIRE(memcmp(&rc[i], &pat, sizeof(pat)) == 0);
            FZ_REQUIRE(memcmp(&vc[i], &pat, sizeof(pat)) == 0);
        }
    }

    double Ja[MSD_MAX_LINKS + 1];
    for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
        Ja[k] = pat;
    }
    const msd_status sj = FZ_STATUS(msd_axial_inertias(m, s, (fz_u8(r) & 1) ? &work : NULL, Ja));
    FZ_REQUIRE(memcmp(&Ja[m->n >= 0 && m->n <= MSD_MAX_LINKS ? m->n : MSD_MAX_LINKS], &pat,
                      sizeof(pat)) == 0); /* nothing written past n */
    if (sj == MSD_OK) {
        FZ_REQUIRE(fz_finite(Ja, m->n)); /* a finding, fixed: repro_findings.c 2 */
    } else {
        for (int k = 0; k <= MSD_MAX_LINKS; ++k) {
            FZ_REQUIRE(memcmp(&Ja[k], &pat, sizeof(pat)) == 0);
        }
    }

    const int dof = 6 + m->n;
    for (int i = 0; i <= MSD_MAX_DOF * MSD_MAX_DOF; ++i) {
        mass_matrix[i] = pat;
    }
    const msd_status sm = FZ_STATUS(msd_mass_matrix(m, s, (fz_u8(r) & 1) ? &work : NULL,
                                                    mass_matrix));
    if (sm == MSD_OK) {
        FZ_REQUIRE(fz_finite(mass_matrix, dof * dof)); /* fixed: repro_findings.c 2 */
        for (int i = 0; i < dof; ++i) {
            for (int j = 0; j < i; ++j) {
                FZ_REQUIRE(memcmp(&mass_matrix[i * dof + j], &mass_matrix[j * dof + i],
                                  sizeof(double)) == 0);
            }
        }
        FZ_REQUIRE(memcmp(&mass_matrix[dof * dof], &pat, sizeof(pat)) == 0);
        if (sj == MSD_OK) { /* J^a_k is the joint diagonal of M, bit for bit */
            for (int k = 0; k < m->n; ++k) {
                FZ_REQUIRE(memcmp(&Ja[k], &mass_matrix[(6 + k) * dof + 6 + k], sizeof(double)) ==
                           0);
            }
        }
    } else {
        FZ_REQUIRE(memcmp(&mass_matrix[0], &pat, sizeof(pat)) == 0);
    }
    /* same checks, same evaluation; but M has entries beside its joint diagonal, which may
     * overflow alone (a centre of mass 1e154 m out: m |c|^2 in the base block) */
    FZ_REQUIRE(sj == sm || (sj == MSD_OK && sm == MSD_ERR_NONFINITE));

    FZ_SAME(m, &m0, sizeof(m0));
    FZ_SAME(s, &s0, sizeof(s0));
}

static void check_model_queries(fz_reader *r, const msd_model *m)
{
    msd_model m0 = *m;
    const double mass = msd_model_mass(m);
    FZ_REQUIRE(isfinite(mass) && mass > 0.0);

    const uint64_t pat64 = 0x5a5a5a5a5a5a5a5aull;
    double pat;
    memcpy(&pat, &pat64, sizeof(pat));
    double A[3][3];
    for (int i = 0; i < 9; ++i) {
        A[i / 3][i % 3] = pat;
    }
    const int k = (int)(fz_u8(r) % (MSD_MAX_LINKS + 3)) - 1;
    const double theta = fz_real(r, -10.0, 10.0);
    msd_status st = FZ_STATUS(msd_joint_rotation(m, k, theta, A));
    if (st == MSD_OK) {
        FZ_REQUIRE(k >= 1 && k <= m->n && isfinite(theta));
        FZ_REQUIRE(fz_finite(&A[0][0], 9));
        for (int i = 0; i < 3; ++i) { /* orthonormal */
            for (int j = 0; j < 3; ++j) {
                const double d = A[i][0] * A[j][0] + A[i][1] * A[j][1] + A[i][2] * A[j][2];
                FZ_REQUIRE(fabs(d - (i == j ? 1.0 : 0.0)) < 1e-9);
            }
        }
    } else {
        for (int i = 0; i < 9; ++i) {
            FZ_REQUIRE(memcmp(&A[i / 3][i % 3], &pat, sizeof(pat)) == 0);
        }
    }

    const int body = (int)(fz_u8(r) % (MSD_MAX_LINKS + 3)) - 1;
    double x[3], y[3] = {pat, pat, pat};
    for (int i = 0; i < 3; ++i) {
        x[i] = fz_real(r, -10.0, 10.0);
    }
    st = FZ_STATUS(msd_link_vector(m, body, x, y));
    if (st == MSD_OK) {
        FZ_REQUIRE(body >= 0 && body <= m->n);
        /* a rotation keeps the length (finite in, finite out unless it was at the edge) */
        if (fz_finite(x, 3) && fabs(x[0]) + fabs(x[1]) + fabs(x[2]) < 1e300) {
            FZ_REQUIRE(fz_finite(y, 3));
            const double nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            const double ny = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
            FZ_REQUIRE(fabs(nx - ny) <= 1e-12 * nx || !isfinite(nx));
        }
    } else {
        for (int i = 0; i < 3; ++i) {
            FZ_REQUIRE(memcmp(&y[i], &pat, sizeof(pat)) == 0);
        }
    }
    FZ_SAME(m, &m0, sizeof(m0));
}

static void read_options(fz_reader *r, msd_step_options *o, double *dt)
{
    *o = msd_step_options_default();
    const uint8_t sel = fz_u8(r);
    switch (sel % 4) {
    case 0: break; /* RK4 */
    case 1: o->method = MSD_RK45; break;
    case 2:
    case 3:
        o->method = MSD_RK45;
        o->adaptive = 1;
        o->tol = fz_real(r, 1e-12, 1e-3);
        o->max_substeps = fz_u8(r) % 9; /* small caps: 0 = default 16 */
        break;
    }
    if (sel >= 248) { /* out of range */
        switch (sel % 4) {
        case 0: o->method = (msd_method)(int)(fz_u8(r) % 5 + 2); break;
        case 1: o->adaptive = (int)fz_u8(r) - 128; break;
        case 2: o->tol = fz_special(r); break;
        default: o->max_substeps = (fz_u8(r) & 1) ? -1 : MSD_MAX_SUBSTEPS_LIMIT + 1; break;
        }
    }
    *dt = fz_real(r, 1e-4, 0.5);
}

static void check_step(const msd_model *m, msd_state *s, const msd_loads *ld, fz_cb *cb,
                       double dt, const msd_step_options *o, int use_opts)
{
    msd_model m0 = *m;
    msd_state before = *s;
    msd_loads l0;
    memset(&l0, 0, sizeof(l0));
    if (ld != NULL) {
        l0 = *ld;
    }
    const msd_step_options o0 = *o;
    msd_step_info info, pat;
    memset(&pat, 0x5a, sizeof(pat));
    info = pat;
    fz_cb_reset(cb);
    const msd_status st =
        FZ_STATUS(msd_step(m, s, ld, dt, use_opts ? o : NULL, &work, &info));
    FZ_SAME(m, &m0, sizeof(m0));
    FZ_SAME(o, &o0, sizeof(o0));
    if (ld != NULL) {
        FZ_SAME(ld, &l0, sizeof(l0));
    }
    FZ_REQUIRE((st == MSD_ERR_CALLBACK) == (cb->failed != 0));
    const msd_step_options eo = use_opts ? *o : msd_step_options_default();
    const int cap = eo.method == MSD_RK4 || !eo.adaptive
                        ? 1
                        : (eo.max_substeps > 0 ? eo.max_substeps : MSD_DEFAULT_MAX_SUBSTEPS);
    if (st != MSD_OK) {
        FZ_SAME(s, &before, sizeof(before));
        if (memcmp(&info, &pat, sizeof(info)) == 0) {
            FZ_REQUIRE(cb->calls == 0); /* refused before any evaluation */
        } else {
            /* it failed after evaluating: the info says what the call spent, within the cap */
            FZ_REQUIRE(info.evaluations >= 1 && cb->calls <= info.evaluations);
            FZ_REQUIRE(info.evaluations <= (eo.method == MSD_RK4 ? 4 : 1 + 6 * cap));
            FZ_REQUIRE(info.substeps >= 0 && info.rejected >= 0);
            FZ_REQUIRE(info.substeps + info.rejected <= cap);
        }
        return;
    }
    FZ_REQUIRE(fz_state_finite(m, s));
    FZ_REQUIRE(s->form == before.form);
    /* the clock (msd.h, THE CLOCK): t + t_lo is t_0 + t_lo_0 + dt by compensated summation, t
     * the rounded sum, |t_lo| <= ulp(t) / 2. t_0 + dt = t_sum + e exactly (Knuth's TwoSum):
     * from t_lo_0 = 0, t = t_sum and t_lo = e; otherwise the total is kept to the round-off of
     * the small terms, (t - t_sum) + t_lo = e + t_lo_0 (t - t_sum exact: a few ulps apart; t
     * may be several ulps of t_sum away where |t| falls into a lower binade) */
    const double t_sum = before.t + dt;
    const double bv = t_sum - before.t;
    const double two_sum_err = (before.t - (t_sum - bv)) + (dt - bv);
    const double t_lo_bound = 0.5 * (nextafter(fabs(s->t), INFINITY) - fabs(s->t));
    FZ_REQUIRE(isfinite(s->t_lo) && fabs(s->t_lo) <= t_lo_bound);
    if (before.t_lo == 0.0) {
        FZ_REQUIRE(s->t == t_sum && s->t_lo == two_sum_err);
    } else {
        const double moved = s->t - t_sum;
        const double left = (moved + s->t_lo) - (two_sum_err + before.t_lo);
        FZ_REQUIRE(fabs(left) <= 4.0 * DBL_EPSILON *
                                     (fabs(moved) + fabs(s->t_lo) + fabs(two_sum_err) +
                                      fabs(before.t_lo)) +
                                 4.0 * 0x1p-1074);
    }
    const double qn = sqrt(s->q_base[0] * s->q_base[0] + s->q_base[1] * s->q_base[1] +
                           s->q_base[2] * s->q_base[2] + s->q_base[3] * s->q_base[3]);
    FZ_REQUIRE(fabs(qn - 1.0) < 1e-12);
    /* entries past n are carried over untouched */
    for (int k = m->n; k < MSD_MAX_LINKS; ++k) {
        FZ_REQUIRE(memcmp(&s->Ha[k], &before.Ha[k], sizeof(double)) == 0);
        FZ_REQUIRE(memcmp(&s->theta[k], &before.theta[k], sizeof(double)) == 0);
    }
    for (int i = m->n_wheels; i < MSD_MAX_WHEELS; ++i) {
        FZ_REQUIRE(memcmp(&s->hw[i], &before.hw[i], sizeof(double)) == 0);
    }
    if (eo.method == MSD_RK4) {
        FZ_REQUIRE(info.evaluations == 4 && info.substeps == 1 && info.rejected == 0);
        FZ_REQUIRE(info.cap_hit == 0 && info.err_norm == 0.0 && info.err_max == 0.0);
    } else if (!eo.adaptive) {
        FZ_REQUIRE(info.evaluations == 7 && info.substeps == 1 && info.rejected == 0);
        FZ_REQUIRE(info.cap_hit == 0);
        FZ_REQUIRE(isfinite(info.err_norm) && info.err_norm >= 0.0);
        FZ_REQUIRE(isfinite(info.err_max) && info.err_max >= 0.0);
    } else {
        FZ_REQUIRE(info.substeps >= 1 && info.rejected >= 0);
        FZ_REQUIRE(info.substeps + info.rejected <= cap);
        /* a rejected trial that overflowed stops at its first stage that is not finite */
        FZ_REQUIRE(info.evaluations >= 1 + 6 * info.substeps);
        FZ_REQUIRE(info.evaluations <= 1 + 6 * (info.substeps + info.rejected));
        FZ_REQUIRE(info.cap_hit == 0 || info.cap_hit == 1);
        FZ_REQUIRE(isfinite(info.err_norm) && info.err_norm >= 0.0);
        FZ_REQUIRE(isfinite(info.err_max) && info.err_max >= 0.0);
        FZ_REQUIRE(info.cap_hit || info.err_norm <= 1.0);
    }
    /* the same step from a garbage-filled workspace: the same bits */
    msd_state again = before;
    msd_step_info info2;
    memset(&work2, 0xa5, sizeof(work2));
    fz_cb_reset(cb);
    FZ_REQUIRE(FZ_STATUS(msd_step(m, &again, ld, dt, use_opts ? o : NULL, &work2, &info2)) ==
               MSD_OK);
    FZ_REQUIRE(state_same(&again, s));
    FZ_SAME(&info2, &info, sizeof(info));
}

/* the options, dt and 1..3 steps from the bytes, each checked */
static void check_steps(fz_reader *r, const msd_model *m, msd_state *s, const msd_loads *ld,
                        fz_cb *cb)
{
    msd_step_options o;
    double dt;
    read_options(r, &o, &dt);
    const int use_opts = fz_u8(r) != 255;
    const int steps = 1 + fz_u8(r) % 3;
    for (int i = 0; i < steps; ++i) {
        check_step(m, s, ld, cb, dt, &o, use_opts);
    }
}

/* The parts of a scenario, in the order they read their bytes; a target runs some of them. */
enum {
    QUERIES = 1,      /* msd_model_mass, msd_joint_rotation, msd_link_vector */
    FORMS = 2,        /* a state; msd_base_position, msd_state_convert, msd_rates_get */
    DIAGNOSTICS = 4,  /* a state; the diagnostics */
    LOADS = 8,        /* loads (msd_loads_zero, _add_force, _add_couple) */
    DERIVATIVES = 16, /* a state, loads; msd_derivatives */
    STEPS = 32,       /* a state, loads; msd_step 1..3 times, then msd_rates_get */
    EVERYTHING = 63
};

/* One scenario on a built model: the parts in `parts`, each call checked. */
static void scenario(fz_reader *r, const msd_model *m, int parts)
{
    if (parts & QUERIES) {
        check_model_queries(r, m);
    }
    msd_state s;
    if (parts & (FORMS | DIAGNOSTICS | DERIVATIVES | STEPS)) {
        fz_read_state(r, &FZ_NUMERIC, m, FZ_ANY, &s);
    }
    if (parts & FORMS) {
        check_forms(r, m, &s);
        check_rates(m, &s);
    }
    if (parts & DIAGNOSTICS) {
        check_diagnostics(r, m, &s);
    }
    if (!(parts & (LOADS | DERIVATIVES | STEPS))) {
        return;
    }
    msd_loads ld;
    fz_cb cb;
    fz_read_loads(r, &FZ_NUMERIC, m, &ld, &cb);
    const msd_loads *lp = (fz_u8(r) & 3) != 0 ? &ld : NULL; /* used or not */
    if (parts & DERIVATIVES) {
        check_derivatives(m, &s, lp, &cb);
    }
    if (parts & STEPS) {
        check_steps(r, m, &s, lp, &cb);
        check_rates(m, &s);
    }
}

/* ---- the model of an input ---- */

static msd_model model;

/* n links, the bodies, msd_model_build (on error the model untouched and refused by
 * msd_state_set; on success n, a terminated base name and finite derived constants);
 * rebuild: the model rebuilt from its own fields builds. Returns 0 when there is no model. */
static int build_model(fz_reader *r, int n, int rebuild)
{
    static msd_model pattern, again;
    static msd_link links[MSD_MAX_LINKS];
    static fz_topo topo;
    FZ_REQUIRE(msd_capacity() == MSD_MAX_LINKS);
    msd_body base;
    fz_topo_split(r, &topo); /* a tree: the tail of the input (fuzz_common.h) */
    fz_read_tree_bodies(r, &FZ_NUMERIC, n, &base, links, &topo);
    memset(&pattern, 0x5a, sizeof(pattern));
    model = pattern;
    const msd_body base0 = base;
    fz_dump_model(&base, links, n);
    const msd_status st = fz_build(&model, &base, links, &topo, n);
    FZ_SAME(&base, &base0, sizeof(base));
    if (st != MSD_OK) {
        FZ_SAME(&model, &pattern, sizeof(model));
        /* a model that was not built is refused by everything */
        msd_state s;
        const double z[3] = {0.0, 0.0, 0.0}, q1[4] = {1.0, 0.0, 0.0, 0.0};
        FZ_REQUIRE(FZ_STATUS(msd_state_set(&model, z, q1, NULL, NULL, 0.0, &s)) ==
                   MSD_ERR_MODEL);
        FZ_REQUIRE(msd_model_mass(&model) == 0.0);
        return 0;
    }
    FZ_REQUIRE(n >= 0 && n <= MSD_MAX_LINKS && model.n == n);
    FZ_REQUIRE(model.base.name[MSD_NAME_MAX - 1] == '\0');

    /* the constants precomputed from finite inputs are finite (a com of 1e308 m, or a mass of
     * 1e200 kg at 1e200 m, overflows them: then everything after fails or overflows) */
    int sane = 1;
    for (int k = 0; k <= n; ++k) {
        sane &= isfinite(model.mass_composite[k]) && isfinite(model.inertia_scale[k]) &&
                fz_finite(model.c_int[k], 3) && fz_finite(model.b_int[k], 3) &&
                fz_finite(&model.j_int[k].m[0][0], 9);
    }
    FZ_REQUIRE(sane); /* a finding, fixed: repro_findings.c 1 */
    if (!sane) {
        return 0;
    }
    if (rebuild) { /* rebuilt from its own fields (aliased inputs): still a model */
        again = model;
        FZ_REQUIRE(FZ_STATUS(msd_model_build_tree(&again, &again.base, again.link,
                                                  again.parent + 1, again.n)) == MSD_OK);
        FZ_REQUIRE(again.n == n && memcmp(again.parent, model.parent, sizeof(model.parent)) == 0);
        again = model;
        FZ_REQUIRE(FZ_STATUS(msd_model_rebuild(&again, &again.base, again.link, again.n)) ==
                   MSD_OK);
        FZ_REQUIRE(again.n == n && memcmp(again.parent, model.parent, sizeof(model.parent)) == 0);
        int tree = 0;
        for (int k = 1; k <= n; ++k) {
            tree |= model.parent[k] != k - 1;
        }
        if (tree) { /* a tree keeps its parents: another n is MSD_ERR_TOPOLOGY, untouched */
            again = model;
            FZ_REQUIRE(FZ_STATUS(msd_model_rebuild(&again, &model.base, model.link, n - 1)) ==
                       MSD_ERR_TOPOLOGY);
            FZ_SAME(&again, &model, sizeof(model));
        }
        again = model;
        FZ_REQUIRE(FZ_STATUS(msd_model_build(&again, &again.base, again.link, again.n)) ==
                       MSD_OK ||
                   tree);
    }
    return 1;
}

/* reaction wheels: up to two more than fit (MSD_ERR_CAPACITY), any axis, inertia, friction */
static void add_wheels(fz_reader *r)
{
    const int wheels = fz_u8(r) % (MSD_MAX_WHEELS + 3);
    for (int i = 0; i < wheels; ++i) {
        double axis[3];
        fz_axis(r, axis);
        const double inertia = fz_real(r, 1e-4, 10.0);
        const double friction = (fz_u8(r) & 1) ? fz_real(r, 0.0, 1.0) : 0.0;
        const msd_model m0 = model;
        const msd_status sw = FZ_STATUS(msd_model_add_wheel(&model, axis, inertia, friction));
        if (sw != MSD_OK) {
            FZ_SAME(&model, &m0, sizeof(model));
            FZ_REQUIRE(sw != MSD_ERR_CAPACITY || m0.n_wheels == MSD_MAX_WHEELS);
        } else {
            FZ_REQUIRE(model.n_wheels == m0.n_wheels + 1 && m0.n_wheels < MSD_MAX_WHEELS);
            const double *a = model.wheel_axis[m0.n_wheels];
            FZ_REQUIRE(fz_finite(a, 3) && fabs(sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) -
                                               1.0) < 1e-12);
        }
    }
}

/* The selector byte: an unknown rate method and an unknown form are refused and change
 * nothing; then the form of the scenario (bit 2). Returns the byte (bit 1: the rate method
 * first used). */
static uint8_t set_form(fz_reader *r)
{
    const uint8_t msel = fz_u8(r);
    const msd_model before = model;
    const int bad = (msel & 1) ? 3 : -1;
    FZ_REQUIRE(FZ_STATUS(msd_model_set_rates_method(&model, (msd_rates_method)bad)) ==
               MSD_ERR_OPTION);
    FZ_SAME(&model, &before, sizeof(model));
    FZ_REQUIRE(model.form == MSD_FORM_PAPER);
    FZ_REQUIRE(FZ_STATUS(msd_model_set_form(&model, (msd_form)((msel & 8) ? 2 : -1))) ==
               MSD_ERR_OPTION);
    FZ_SAME(&model, &before, sizeof(model));
    const msd_form form = (msel & 4) ? MSD_FORM_ORBIT : MSD_FORM_PAPER;
    FZ_REQUIRE(FZ_STATUS(msd_model_set_form(&model, form)) == MSD_OK);
    FZ_REQUIRE(model.form == form);
    return msel;
}

/* the rate method i of the two (after the selector's bit 1) */
static void set_method(uint8_t msel, int i)
{
    static const msd_rates_method METHODS[2] = {MSD_RATES_CHOLESKY, MSD_RATES_ARTICULATED};
    const msd_rates_method meth = METHODS[(i + (msel >> 1)) & 1];
    FZ_REQUIRE(FZ_STATUS(msd_model_set_rates_method(&model, meth)) == MSD_OK);
    FZ_REQUIRE(model.rates_method == meth);
}

static void check_auto_method(void)
{
    FZ_REQUIRE(FZ_STATUS(msd_model_set_rates_method(&model, MSD_RATES_AUTO)) == MSD_OK);
    int depth[MSD_MAX_LINKS + 1] = {0}, deepest = 0;
    for (int k = 1; k <= model.n; ++k) {
        depth[k] = depth[model.parent[k]] + 1;
        deepest = depth[k] > deepest ? depth[k] : deepest;
    }
    const int articulated =
        model.n >= MSD_ARTICULATED_FROM_N && deepest >= MSD_ARTICULATED_FROM_DEPTH;
    FZ_REQUIRE(model.rates_method ==
               (articulated ? MSD_RATES_ARTICULATED : MSD_RATES_CHOLESKY));
}

/* A fast target: n biased small, one rate method (selector bit 1), the scenario's parts in
 * `parts`; the model rebuilt from its own fields only for fuzz_model (a second build). */
static int fast_target(const uint8_t *data, size_t size, int parts)
{
    fz_reader r = {data, size, 0};
    if (build_model(&r, fz_n_small(fz_u8(&r), MSD_MAX_LINKS, SMALL_N), parts & QUERIES)) {
        add_wheels(&r);
        set_method(set_form(&r), 0);
        scenario(&r, &model, parts);
        if (parts & QUERIES) {
            check_auto_method();
        }
    }
    return 0;
}

/* ---- the entry points (fuzz_targets.h, fuzz_entry.c) ---- */

/* fuzz_numeric: every call, the same scenario (same bytes) with both rate methods */
int fz_numeric(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    if (!build_model(&r, fz_n(fz_u8(&r)), 1)) {
        return 0;
    }
    add_wheels(&r);
    const uint8_t msel = set_form(&r);
    const size_t start = r.pos;
    for (int i = 0; i < 2; ++i) {
        set_method(msel, i);
        r.pos = start;
        scenario(&r, &model, EVERYTHING);
    }
    check_auto_method();
    return 0;
}

int fz_model(const uint8_t *data, size_t size)
{
    return fast_target(data, size, QUERIES | LOADS);
}

int fz_state(const uint8_t *data, size_t size)
{
    return fast_target(data, size, FORMS);
}

int fz_diagnostics(const uint8_t *data, size_t size)
{
    return fast_target(data, size, DIAGNOSTICS);
}

int fz_derivatives(const uint8_t *data, size_t size)
{
    return fast_target(data, size, DERIVATIVES);
}

int fz_step(const uint8_t *data, size_t size)
{
    return fast_target(data, size, STEPS);
}
