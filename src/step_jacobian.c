/* step_jacobian.c - Phi = d x_{k+1} / d x_k and Gamma = d x_{k+1} / d u of one fixed msd_step
 * (RK4, fixed-step RK45), by the chain rule through the integrator's stages
 * (include/msd_linearize.h; docs/equations.md section 12, "Step Jacobians"). The tangent of
 * every stage is a matrix over z = (x, u): T_s = d y_s / d z, dk_s = A_s T_s + [0 B_s]. */
#include "analysis.h"

#include <string.h>

/* T = [1 0] + h sum_{j < count} c[j] dk_j (nx x nz) */
static void combine(int nx, int nz, double h, const double *c, int count,
                    double (*dk)[MSD_LIN_MAX_X * (MSD_LIN_MAX_X + MSD_LIN_MAX_U)], double *T)
{
    memset(T, 0, sizeof(double) * (size_t)(nx * nz));
    for (int i = 0; i < nx; ++i) {
        T[i * nz + i] = 1.0;
    }
    for (int j = 0; j < count; ++j) {
        if (c[j] == 0.0) {
            continue;
        }
        const double w = h * c[j];
        const double *K = dk[j];
        for (int i = 0; i < nx * nz; ++i) {
            T[i] += w * K[i];
        }
    }
}

/* Columns j0 .. j0 + len - 1 (len <= 8) of row i of dk = A T + [0 B], summed in registers
 * over k (k ascending, A's zero entries skipped: exact). */
static void tangent_block(int nx, int nu, const double *a, const double *Brow, const double *T,
                          int j0, int len, double *out)
{
    const int nz = nx + nu;
    double acc[8] = {0.0};
    for (int c = 0; c < len; ++c) {
        acc[c] = j0 + c < nx ? 0.0 : Brow[j0 + c - nx];
    }
    for (int k = 0; k < nx; ++k) {
        if (a[k] != 0.0) {
            const double *t = &T[(size_t)k * (size_t)nz + (size_t)j0];
            for (int c = 0; c < len; ++c) {
                acc[c] += a[k] * t[c];
            }
        }
    }
    memcpy(out, acc, sizeof(double) * (size_t)len);
}

/* dk = A T + [0 B]: A is nx x nx, T nx x nz, eight columns at a time */
static void stage_tangent(int nx, int nu, const double *A, const double *B, const double *T,
                          double *dk)
{
    const int nz = nx + nu;
    for (int i = 0; i < nx; ++i) {
        const size_t row = (size_t)i * (size_t)nz;
        for (int j0 = 0; j0 < nz; j0 += 8) {
            const int len = nz - j0 < 8 ? nz - j0 : 8;
            tangent_block(nx, nu, &A[(size_t)i * (size_t)nx], &B[(size_t)i * (size_t)nu], T, j0,
                          len, &dk[row + (size_t)j0]);
        }
    }
}

/* The rows of q (at index iq) of the tangent Y times the derivative of q / |q|:
 * (1 - qn qn^T) / |q|. */
static void normalisation_rows(const double q[4], int iq, int nz, double *Y)
{
    const double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double qn[4] = {q[0] / nq, q[1] / nq, q[2] / nq, q[3] / nq};
    for (int j = 0; j < nz; ++j) {
        double dot = 0.0;
        for (int i = 0; i < 4; ++i) {
            dot += qn[i] * Y[(iq + i) * nz + j];
        }
        for (int i = 0; i < 4; ++i) {
            double *y = &Y[(iq + i) * nz + j];
            *y = (*y - qn[i] * dot) / nq;
        }
    }
}

/* The checks before the step: msd_step's of model, state and dt, the outputs, aliasing, the
 * method (the closed form alone refuses a callback before any evaluation) and a fixed step. */
static msd_status check_arguments(const msd_model *model, const msd_state *state,
                                  const msd_loads *loads, double dt,
                                  const msd_step_options *opts, msd_linearize_method method,
                                  const msd_step_jacobian_work *work, const double *Phi,
                                  const double *Gamma, const msd_state *next)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && (work == NULL || Phi == NULL || Gamma == NULL)) {
        st = MSD_ERR_NULL;
    }
    if (st != MSD_OK) {
        return st;
    }
    const int nxi = 13 + 2 * model->n + model->n_wheels, nui = 6 + model->n + model->n_wheels;
    const size_t nx = (size_t)nxi, nu = (size_t)nui;
    const size_t phi_size = sizeof(double) * nx * nx, gamma_size = sizeof(double) * nx * nu;
    const size_t ws = sizeof(*work);
    if (msd_overlaps(work, ws, model, sizeof(*model)) ||
        msd_overlaps(work, ws, state, sizeof(*state)) ||
        msd_overlaps(work, ws, loads, sizeof(*loads)) ||
        msd_overlaps(work, ws, opts, sizeof(*opts)) || msd_overlaps(work, ws, Phi, phi_size) ||
        msd_overlaps(work, ws, Gamma, gamma_size) ||
        msd_overlaps(work, ws, next, sizeof(*next)) ||
        msd_overlaps(Phi, phi_size, Gamma, gamma_size) ||
        msd_overlaps(next, sizeof(*next), Phi, phi_size) ||
        msd_overlaps(next, sizeof(*next), Gamma, gamma_size)) {
        return MSD_ERR_ALIAS;
    }
    if (!isfinite(dt) || !(dt > 0.0)) {
        return MSD_ERR_DT;
    }
    if (!msd_linearize_method_valid(method)) {
        return MSD_ERR_OPTION;
    }
    if (method == MSD_LINEARIZE_EXACT && loads != NULL && loads->callback != NULL) {
        return MSD_ERR_UNSUPPORTED; /* as every stage would be */
    }
    if (opts != NULL && opts->method == MSD_RK45 && opts->adaptive != 0) {
        return MSD_ERR_OPTION; /* the sub-steps an adaptive step chooses: not differentiable */
    }
    return MSD_OK;
}

/* T_0 = [1 0], so dk_0 = [A_0 B_0] */
static void first_stage(int nx, int nu, const double *A, const double *B, double *dk)
{
    const size_t x = (size_t)nx, u = (size_t)nu;
    for (size_t i = 0; i < x; ++i) {
        memcpy(&dk[i * (x + u)], &A[i * x], sizeof(double) * x);
        memcpy(&dk[i * (x + u) + x], &B[i * u], sizeof(double) * u);
    }
}

/* Phi and Gamma, the two column blocks of T, if every entry is finite */
static msd_status split_out(int nx, int nu, const double *T, double *Phi, double *Gamma)
{
    const size_t x = (size_t)nx, u = (size_t)nu;
    for (size_t i = 0; i < x * (x + u); ++i) {
        if (!isfinite(T[i])) {
            return MSD_ERR_NONFINITE;
        }
    }
    for (size_t i = 0; i < x; ++i) {
        memcpy(&Phi[i * x], &T[i * (x + u)], sizeof(double) * x);
        memcpy(&Gamma[i * u], &T[i * (x + u) + x], sizeof(double) * u);
    }
    return MSD_OK;
}

msd_status msd_step_jacobians(const msd_model *model, const msd_state *state,
                              const msd_loads *loads, double dt, const msd_step_options *opts,
                              msd_linearize_method method, msd_step_jacobian_work *work,
                              double *Phi, double *Gamma, msd_state *next)
{
    msd_status st =
        check_arguments(model, state, loads, dt, opts, method, work, Phi, Gamma, next);
    if (st != MSD_OK) {
        return st;
    }
    const int nx = 13 + 2 * model->n + model->n_wheels, nu = 6 + model->n + model->n_wheels;
    const int nz = nx + nu;
    const msd_step_options o = opts != NULL ? *opts : msd_step_options_default();
    /* the step itself, keeping its stage states (msd_step's own checks of dt and opts) */
    msd_state trace[7], out = *state;
    st = msd_step_traced(model, &out, loads, dt, &o, &work->work, NULL, trace);
    double a[7][6], b[7];
    const int stages = msd_step_tableau(o.method, a, b);
    for (int s = 0; s < stages && st == MSD_OK; ++s) {
        st = msd_linearize_at(model, &trace[s], loads, method, &work->work, work->A, work->B,
                              work->f);
        if (st == MSD_OK && s == 0) {
            first_stage(nx, nu, work->A, work->B, work->dk[0]);
        } else if (st == MSD_OK) {
            combine(nx, nz, dt, a[s], s, work->dk, work->T);
            stage_tangent(nx, nu, work->A, work->B, work->T, work->dk[s]);
        }
    }
    if (st != MSD_OK) {
        return st;
    }
    /* the new state, y + h sum b_j k_j, then q / |q| (the state before it: trace[4] for RK4,
     * trace[6] for RK45) */
    combine(nx, nz, dt, b, stages, work->dk, work->T);
    const double *q = trace[o.method == MSD_RK4 ? 4 : 6].q_base;
    normalisation_rows(q, 9 + model->n, nz, work->T); /* x: P0, H0, Ha, r, q, ... */
    st = split_out(nx, nu, work->T, Phi, Gamma);
    if (st == MSD_OK && next != NULL) {
        *next = out;
    }
    return st;
}
