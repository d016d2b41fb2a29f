/* linearize.c - the state-space matrices A = df/dx and B = df/du of the momentum-state
 * dynamics about a state and input: in closed form (linearize_exact.c) or by fourth-order
 * central differences of the derivative evaluation (Richardson extrapolation of two central
 * differences), the test oracle and the fallback where the closed form does not reach (a load
 * callback). The evaluation used is the unchecked one of the integrator's stages: perturbed
 * attitude quaternions are slightly off unit norm, which the public checks would refuse. */
#include "analysis.h"

#include <string.h>

/* Pointers to the scalar entries of x within a state, in the documented order. */
static int state_entries(const msd_model *m, msd_state *s, double **e)
{
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        e[k++] = &s->P0[i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &s->H0[i];
    }
    for (int i = 0; i < m->n; ++i) {
        e[k++] = &s->Ha[i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &s->r_inertial[i];
    }
    for (int i = 0; i < 4; ++i) {
        e[k++] = &s->q_base[i];
    }
    for (int i = 0; i < m->n; ++i) {
        e[k++] = &s->theta[i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        e[k++] = &s->hw[i];
    }
    return k;
}

static int input_entries(const msd_model *m, msd_loads *l, double **e)
{
    int k = 0;
    for (int i = 0; i < m->n; ++i) {
        e[k++] = &l->u[i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &l->force[0][i];
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &l->moment[0][i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        e[k++] = &l->u_wheel[i];
    }
    return k;
}

msd_status msd_linear_sizes(const msd_model *model, int *nx, int *nu)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (nx == NULL || nu == NULL) {
        return MSD_ERR_NULL;
    }
    *nx = 13 + 2 * model->n + model->n_wheels;
    *nu = 6 + model->n + model->n_wheels;
    return MSD_OK;
}

/* The derivative d as the vector f, in the documented order. */
static void derivative_vector(const msd_model *m, msd_state *d, double *f)
{
    double *e[MSD_LIN_MAX_X];
    const int nx = state_entries(m, d, e);
    for (int i = 0; i < nx; ++i) {
        f[i] = *e[i];
    }
}

/* f(x) as a vector, from one evaluation. */
static msd_status eval_vector(const msd_model *m, const msd_state *s, const msd_loads *l,
                              msd_work *w, double *f)
{
    msd_state d;
    memset(&d, 0, sizeof(d));
    msd_status st = msd_eval(m, s, l, w, &d);
    if (st == MSD_OK) {
        derivative_vector(m, &d, f);
    }
    return st;
}

/* f with the scalar *p (part of s or l) at x0 + offset: the function of one column */
typedef struct lin_column {
    const msd_model *m;
    msd_state *s;
    msd_loads *l;
    msd_work *w;
    double *p;
    double x0;
} lin_column;

static msd_status lin_eval(void *ctx, double offset, double *f)
{
    lin_column *c = ctx;
    *c->p = c->x0 + offset; /* x0 - h for offset -h: the same operation */
    return eval_vector(c->m, c->s, c->l, c->w, f);
}

/* Column of the Jacobian of f with respect to the scalar *p (src/difference.c); *p restored. */
static msd_status column(const msd_model *m, msd_state *s, msd_loads *l, double *p, double h,
                         msd_work *w, int nx, double *col)
{
    lin_column c = {m, s, l, w, p, *p};
    const msd_status st = msd_difference_column(lin_eval, &c, h, nx, col);
    *p = c.x0;
    return st;
}

/* A, B and f by fourth-order differences (the oracle and the fallback of the closed form) */
static msd_status linearize_difference(const msd_model *model, const msd_state *state,
                                       const msd_loads *loads, msd_work *w, double *A, double *B,
                                       double *f)
{
    msd_state s = *state;
    msd_loads l;
    if (loads != NULL) {
        l = *loads;
    } else {
        msd_loads_zero(&l);
    }
    double *xe[MSD_LIN_MAX_X], *ue[MSD_LIN_MAX_U];
    const int nx = state_entries(model, &s, xe);
    const int nu = input_entries(model, &l, ue);
    double col[MSD_LIN_MAX_X] = {0.0};
    static const double REL_STEP = 1e-4;
    msd_status st = eval_vector(model, &s, &l, w, f);
    for (int j = 0; j < nx && st == MSD_OK; ++j) {
        st = column(model, &s, &l, xe[j], REL_STEP * (1.0 + fabs(*xe[j])), w, nx, col);
        for (int i = 0; i < nx; ++i) {
            A[i * nx + j] = col[i];
        }
    }
    for (int j = 0; j < nu && st == MSD_OK; ++j) {
        st = column(model, &s, &l, ue[j], REL_STEP * (1.0 + fabs(*ue[j])), w, nx, col);
        for (int i = 0; i < nx; ++i) {
            B[i * nu + j] = col[i];
        }
    }
    for (int i = 0; i < nx * nx && st == MSD_OK; ++i) {
        if (!isfinite(A[i])) {
            st = MSD_ERR_NONFINITE;
        }
    }
    for (int i = 0; i < nx * nu && st == MSD_OK; ++i) {
        if (!isfinite(B[i])) {
            st = MSD_ERR_NONFINITE;
        }
    }
    return st;
}

msd_status msd_linearize_at(const msd_model *model, const msd_state *state,
                            const msd_loads *loads, msd_linearize_method method, msd_work *w,
                            double *A, double *B, double *f)
{
    if (method != MSD_LINEARIZE_DIFFERENCE) {
        msd_state d;
        const msd_status st = msd_linearize_exact_at(model, state, loads, w, A, B, &d);
        if (st == MSD_OK) {
            derivative_vector(model, &d, f);
        }
        if (st != MSD_ERR_UNSUPPORTED || method == MSD_LINEARIZE_EXACT) {
            return st;
        }
    }
    return linearize_difference(model, state, loads, w, A, B, f);
}

msd_status msd_linearize_by(const msd_model *model, const msd_state *state,
                            const msd_loads *loads, msd_linearize_method method, double *A,
                            double *B, double *f)
{
    msd_status st = msd_check_model(model);
    if (st == MSD_OK) {
        st = msd_check_state(model, state);
    }
    if (st == MSD_OK && (A == NULL || B == NULL)) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && !msd_linearize_method_valid(method)) {
        st = MSD_ERR_OPTION;
    }
    if (st != MSD_OK) {
        return st;
    }
    const int nx = 13 + 2 * model->n + model->n_wheels, nu = 6 + model->n + model->n_wheels;
    msd_work w;
    /* A and B are assembled locally and written only when every column succeeded */
    double Al[MSD_LIN_MAX_X * MSD_LIN_MAX_X] = {0.0}, Bl[MSD_LIN_MAX_X * MSD_LIN_MAX_U] = {0.0};
    double f0[MSD_LIN_MAX_X] = {0.0};
    st = msd_linearize_at(model, state, loads, method, &w, Al, Bl, f0);
    if (st != MSD_OK) {
        return st;
    }
    memcpy(A, Al, sizeof(double) * (size_t)(nx * nx));
    memcpy(B, Bl, sizeof(double) * (size_t)(nx * nu));
    if (f != NULL) {
        memcpy(f, f0, sizeof(double) * (size_t)nx);
    }
    return MSD_OK;
}

msd_status msd_linearize(const msd_model *model, const msd_state *state, const msd_loads *loads,
                         double *A, double *B, double *f)
{
    return msd_linearize_by(model, state, loads, MSD_LINEARIZE_AUTO, A, B, f);
}
