/* linearize.c - the state-space matrices A = df/dx and B = df/du of the momentum-state
 * dynamics about a state and input: in closed form (linearize_exact.c), with a load callback's
 * part alone differenced, or by fourth-order central differences of the derivative evaluation
 * (Richardson extrapolation of two central differences), the test oracle. The evaluation used
 * is the unchecked one of the integrator's stages: perturbed attitude quaternions are slightly
 * off unit norm, which the public checks would refuse. */
#include "analysis.h"
#include "msd_control.h"
#include "msd_gravity.h"

#include <string.h>

/* Pointers to the scalar entries of x within a state, in the documented order. */
int msd_linear_state_entries(const msd_model *m, msd_state *s, double **e)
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
    const int nx = msd_linear_state_entries(m, d, e);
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
    const int nx = msd_linear_state_entries(model, &s, xe);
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

/* ---- the joint controller's part alone differenced ---- */

/* The joint controller as the only load callback (none chained): its torques are a function of
 * the state's t and theta and the rates' thetadot alone (msd_control.h, msd_control_torques),
 * added to the joint torques u. */
const msd_control *msd_controller_alone(const msd_loads *loads)
{
    if (loads == NULL || loads->callback != msd_control_load_callback || loads->user == NULL) {
        return NULL;
    }
    const msd_control *c = loads->user;
    return c->chain == NULL ? c : NULL;
}

msd_status msd_controller_partials(const msd_model *m, const msd_control *ctl,
                                   const msd_state *state, const msd_rates *rates,
                                   double (*Tth)[MSD_MAX_LINKS], double (*Trt)[MSD_MAX_LINKS])
{
    const int n = m->n;
    /* the controller sees the state as a callback does: its quaternion normalised (a stage
     * state's is off unit norm, which msd_control_torques's checks would refuse) */
    msd_state s = *state;
    q4_normalise(s.q_base, s.q_base);
    msd_control_slopes sl;
    msd_status st = msd_control_law_slopes(ctl, m, &s, rates, &sl);
    /* tau_i = J^a_i acc_i: d tau_i / d theta_l = (dJ^a_i / d theta_l) acc_i [+ J^a_i d acc_i /
     * d theta_i], J^a_i = M_ii (the composite axial inertia, msd_axial_inertia_derivatives);
     * d tau_i / d thetadot_i = J^a_i d acc_i / d thetadot_i */
    double dJ[MSD_MAX_LINKS][MSD_MAX_LINKS];
    if (st == MSD_OK) {
        st = msd_axial_inertia_derivatives(m, s.theta, dJ);
    }
    for (int i = 0; i < n && st == MSD_OK; ++i) {
        /* a slide's J^a is its subtree's mass, constant */
        const double acc = sl.live[i] && !joint_slides(m, 0, i + 1) ? sl.acc[i] : 0.0;
        for (int l = 0; l < n; ++l) {
            Tth[i][l] = dJ[i][l] * acc;
            Trt[i][l] = 0.0;
        }
    }
    for (int i = 0; i < n && st == MSD_OK; ++i) {
        Tth[i][i] += sl.d_theta[i];
        Trt[i][i] = sl.d_rate[i];
    }
    return st;
}

/* A += B_u dtau/dx, dtau/dx = tau_theta E_theta + tau_thetadot dthetadot/dx: the partials of
 * the controller's torques in closed form (msd_controller_partials), the rates' derivative
 * dthetadot/dx from A's own theta rows (exact), B_u the joint-torque columns of B (their
 * non-zero entries only). */
static msd_status add_controller(const msd_model *m, const msd_control *ctl,
                                 const msd_state *state, const msd_rates *rates, double *A,
                                 const double *B)
{
    const int n = m->n, nx = 13 + 2 * n + m->n_wheels, nu = 6 + n + m->n_wheels;
    const int it = 13 + n; /* the theta rows and columns of x */
    double Tth[MSD_MAX_LINKS][MSD_MAX_LINKS], Trt[MSD_MAX_LINKS][MSD_MAX_LINKS];
    const msd_status st = msd_controller_partials(m, ctl, state, rates, Tth, Trt);
    if (st != MSD_OK) {
        return st;
    }
    /* B_u's non-zero entries (the joint torques enter the joint rows alone), row by row */
    int rows[MSD_LIN_MAX_X], first[MSD_LIN_MAX_X + 1], cols[MSD_LIN_MAX_X * MSD_MAX_LINKS];
    int nr = 0, nz = 0;
    for (int r = 0; r < nx; ++r) {
        const int start = nz;
        for (int i = 0; i < n; ++i) {
            if (B[r * nu + i] != 0.0) {
                cols[nz++] = i;
            }
        }
        if (nz > start) {
            rows[nr] = r;
            first[nr++] = start;
        }
    }
    first[nr] = nz;
    for (int j = 0; j < nx; ++j) {
        double d[MSD_MAX_LINKS] = {0.0}; /* column j of dtau/dx (Trt is diagonal) */
        for (int i = 0; i < n; ++i) {
            const double th = j >= it && j < it + n ? Tth[i][j - it] : 0.0;
            d[i] = th + Trt[i][i] * A[(it + i) * nx + j];
        }
        for (int q = 0; q < nr; ++q) {
            const int r = rows[q];
            double acc = 0.0;
            for (int z = first[q]; z < first[q + 1]; ++z) {
                acc += B[r * nu + cols[z]] * d[cols[z]];
            }
            A[r * nx + j] += acc;
        }
    }
    return msd_all_finite(A, nx * nx) ? MSD_OK : MSD_ERR_NONFINITE;
}

/* What both callback paths start from: one evaluation with the callback, then A_c, B_c in
 * closed form at the loads it applied (the callback's additions of this state frozen in them,
 * msd_work_loads) and f; the rates the callback saw in *rates. */
static msd_status linearize_frozen(const msd_model *model, const msd_state *state,
                                   const msd_loads *loads, msd_work *w, double *A, double *B,
                                   double *f, msd_loads *frozen, msd_rates *rates)
{
    msd_state d;
    memset(&d, 0, sizeof(d));
    msd_status st = msd_eval(model, state, loads, w, &d);
    if (st == MSD_OK) {
        st = msd_work_loads(model, w, frozen);
        *rates = w->rates;
    }
    if (st == MSD_OK) {
        st = msd_linearize_exact_at(model, state, frozen, w, A, B, &d);
    }
    if (st == MSD_OK) {
        derivative_vector(model, &d, f);
    }
    return st;
}

/* AUTO with the controller alone: the closed form at the frozen loads, then the controller's
 * part. */
static msd_status linearize_with_controller(const msd_model *model, const msd_state *state,
                                            const msd_loads *loads, const msd_control *ctl,
                                            msd_work *w, double *A, double *B, double *f)
{
    msd_loads frozen;
    msd_rates rates;
    msd_status st = linearize_frozen(model, state, loads, w, A, B, f, &frozen, &rates);
    if (st == MSD_OK) {
        st = add_controller(model, ctl, state, &rates, A, B);
    }
    return st;
}

/* ---- any other load callback: its part alone differenced ---- */

int msd_load_vector(const msd_model *m, msd_loads *l, double **e)
{
    int k = 0;
    for (int b = 0; b <= m->n; ++b) {
        for (int i = 0; i < 3; ++i) {
            e[k++] = &l->force[b][i];
            e[k++] = &l->moment[b][i];
        }
    }
    for (int i = 0; i < 3; ++i) {
        e[k++] = &l->accel_inertial[i];
    }
    for (int i = 0; i < m->n; ++i) {
        e[k++] = &l->u[i];
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        e[k++] = &l->u_wheel[i];
    }
    return k;
}

/* The callback's additions (the loads an evaluation applied less the loads it was given) with
 * the scalar *p of the state or of the given loads at x0 + offset: the function of one column
 * (its context a lin_column, as lin_eval's). */
static msd_status cb_eval(void *ctx, double offset, double *add)
{
    lin_column *c = ctx;
    *c->p = c->x0 + offset;
    msd_state d;
    msd_loads applied;
    msd_status st = msd_eval(c->m, c->s, c->l, c->w, &d);
    if (st == MSD_OK) {
        st = msd_work_loads(c->m, c->w, &applied);
    }
    if (st != MSD_OK) {
        return st;
    }
    double *ea[MSD_LOAD_VECTOR_MAX], *eg[MSD_LOAD_VECTOR_MAX];
    const int count = msd_load_vector(c->m, &applied, ea);
    (void)msd_load_vector(c->m, c->l, eg);
    for (int i = 0; i < count; ++i) {
        add[i] = *ea[i] - *eg[i];
    }
    return MSD_OK;
}

msd_status msd_loads_response(const msd_model *m, const msd_state *s, const msd_loads *frozen,
                              const double *dL, const double *f0, msd_work *w, double *df)
{
    msd_loads moved = *frozen;
    double *em[MSD_LOAD_VECTOR_MAX];
    const int count = msd_load_vector(m, &moved, em);
    /* f is affine in the loads: f(L0 + lambda dL) - f(L0) = lambda T dL for any lambda. A
     * power of two that brings dL up to the size of L0 (at most 2^60) leaves the difference's
     * rounding, eps |f|, lambda times smaller against T dL */
    double big = 0.0, dbig = 0.0;
    for (int i = 0; i < count; ++i) {
        big = fmax(big, fabs(*em[i]));
        dbig = fmax(dbig, fabs(dL[i]));
    }
    int e = 0, eb = 0, ed = 0;
    if (big > dbig) { /* the exponents apart (big / dbig could overflow) */
        (void)frexp(big, &eb);
        (void)frexp(dbig, &ed);
        e = eb - ed - 1 > 60 ? 60 : (eb - ed - 1 < 0 ? 0 : eb - ed - 1);
    }
    for (int i = 0; i < count; ++i) {
        *em[i] += ldexp(dL[i], e);
    }
    double fm[MSD_LIN_MAX_X];
    const msd_status st = eval_vector(m, s, &moved, w, fm);
    const int nx = 13 + 2 * m->n + m->n_wheels;
    for (int i = 0; i < nx && st == MSD_OK; ++i) {
        df[i] = ldexp(fm[i] - f0[i], -e);
    }
    return st;
}

/* The gravity fast path's adapter: msd_loads -> load vector, to the sink, given. */
typedef struct tangent_relay {
    const msd_model *m;
    msd_tangent_sink sink;
    void *ctx;
    msd_status sink_status; /* the sink's own failure, told apart from gravity's */
} tangent_relay;

/* dL = the load vector of l (msd_load_vector's entries; the rest of dL untouched) */
static void load_vector_of(const msd_model *m, const msd_loads *l, double *dL)
{
    msd_loads copy = *l;
    double *e[MSD_LOAD_VECTOR_MAX];
    const int count = msd_load_vector(m, &copy, e);
    for (int i = 0; i < count; ++i) {
        dL[i] = *e[i];
    }
}

static msd_status relay_gravity(void *ctx, int column, const msd_loads *dloads)
{
    tangent_relay *r = ctx;
    double dL[MSD_LOAD_VECTOR_MAX] = {0.0};
    load_vector_of(r->m, dloads, dL);
    r->sink_status = r->sink(r->ctx, column, dL, 1);
    return r->sink_status;
}

msd_status msd_callback_tangents(const msd_model *m, const msd_state *seen,
                                 const msd_rates *rates, const msd_loads *loads, int count,
                                 msd_tangent_sink sink, void *ctx)
{
    static const double zero[MSD_LOAD_VECTOR_MAX] = {0.0};
    msd_status st = MSD_OK;
    if (loads->tangent == msd_gravity_load_tangent && loads->user != NULL) {
        /* gravity's own: zero outside r_inertial, q_base, theta; there its geometry once */
        const int first = 6 + m->n, last = 13 + 2 * m->n;
        for (int c = 0; c < first && c < count && st == MSD_OK; ++c) {
            st = sink(ctx, c, zero, 1);
        }
        if (st == MSD_OK && count > first) {
            tangent_relay r = {m, sink, ctx, MSD_OK};
            st = msd_gravity_tangent_columns(loads->user, m, seen, relay_gravity, &r);
            if (st != MSD_OK && r.sink_status == MSD_OK) {
                st = MSD_ERR_CALLBACK; /* gravity's failure: as from the tangent itself */
            }
        }
        for (int c = last; c < count && st == MSD_OK; ++c) {
            st = sink(ctx, c, zero, 1);
        }
        return st;
    }
    for (int c = 0; c < count && st == MSD_OK; ++c) {
        double dL[MSD_LOAD_VECTOR_MAX] = {0.0};
        st = msd_callback_tangent(m, seen, rates, loads, c, dL);
        if (st == MSD_OK || st == MSD_ERR_UNSUPPORTED) {
            st = sink(ctx, c, dL, st == MSD_OK);
        }
    }
    return st;
}

msd_status msd_callback_tangent(const msd_model *m, const msd_state *seen,
                                const msd_rates *rates, const msd_loads *loads, int j,
                                double *dL)
{
    if (loads->tangent == NULL) {
        return MSD_ERR_UNSUPPORTED;
    }
    msd_loads dl;
    msd_loads_zero(&dl);
    const int rc = loads->tangent(m, seen, rates, j, &dl, loads->user);
    if (rc == 1) {
        return MSD_ERR_UNSUPPORTED;
    }
    if (rc != 0) {
        return MSD_ERR_CALLBACK;
    }
    load_vector_of(m, &dl, dL);
    return MSD_OK;
}

/* What linearize_with_callback's columns share (callback_column). */
typedef struct cb_columns {
    const msd_model *m;
    const msd_state *state; /* the point of linearisation */
    msd_state s;            /* its copy, whose entries the differences move */
    msd_loads l;
    double *xe[MSD_LIN_MAX_X], *ue[MSD_LIN_MAX_U];
    int nx, nu;
    msd_work *w;
    const msd_loads *frozen;
    const double *f;
    double *A, *B;
} cb_columns;

/* Column j of the callback's part: its derivative dL given (the attitude columns times 1 / |q|:
 * the callback sees q / |q|) or differenced, then mapped through f (none where dL = 0). */
static msd_status callback_column(void *ctx, int j, const double *given_dL, int given)
{
    cb_columns *c = ctx;
    const msd_model *model = c->m;
    const int nx = c->nx, nu = c->nu;
    double dL[MSD_LOAD_VECTOR_MAX], fm[MSD_LIN_MAX_X] = {0.0};
    msd_status st = MSD_OK;
    if (given) {
        const double inv = j >= 9 + model->n && j < 13 + model->n
                               ? 1.0 / q4_norm(c->state->q_base)
                               : 1.0;
        for (int i = 0; i < MSD_LOAD_VECTOR_MAX; ++i) {
            dL[i] = inv == 1.0 ? given_dL[i] : given_dL[i] * inv;
        }
    } else { /* not given: differenced */
        static const double REL_STEP = 1e-4;
        lin_column lc = {model, &c->s, &c->l, c->w, j < nx ? c->xe[j] : c->ue[j - nx], 0.0};
        lc.x0 = *lc.p;
        st = msd_difference_column(cb_eval, &lc, REL_STEP * (1.0 + fabs(lc.x0)),
                                   MSD_LOAD_VECTOR_MAX, dL);
        *lc.p = lc.x0;
    }
    int zero = 1;
    for (int i = 0; i < MSD_LOAD_VECTOR_MAX; ++i) {
        zero &= dL[i] == 0.0;
    }
    if (st != MSD_OK || zero) {
        return st;
    }
    st = msd_loads_response(model, c->state, c->frozen, dL, c->f, c->w, fm);
    for (int i = 0; i < nx && st == MSD_OK; ++i) {
        if (j < nx) {
            c->A[i * nx + j] += fm[i];
        } else {
            c->B[i * nu + (j - nx)] += fm[i];
        }
    }
    return st;
}

/* AUTO with any other callback (msd_linearize.h): A_c, B_c in closed form at the loads the
 * evaluation applied (the callback's additions of this state frozen in them), then for every
 * column of x and u the derivative of the additions alone, dL, from the callback's tangent
 * where it gives one, else by fourth-order differences (steps as the differences', 1e-4 (1 +
 * |x_j|)), and its share of f, which is affine in the loads (msd_loads_response), one
 * evaluation, none where dL = 0. */
static msd_status linearize_with_callback(const msd_model *model, const msd_state *state,
                                          const msd_loads *loads, msd_work *w, double *A,
                                          double *B, double *f)
{
    msd_loads frozen;
    msd_rates rates;
    msd_status st = linearize_frozen(model, state, loads, w, A, B, f, &frozen, &rates);
    if (st != MSD_OK) {
        return st;
    }
    /* what the callback saw, for its tangent: the rates, the quaternion normalised */
    msd_state seen = *state;
    q4_normalise(seen.q_base, seen.q_base);
    cb_columns c;
    c.m = model;
    c.state = state;
    c.s = *state;
    c.l = *loads;
    c.nx = msd_linear_state_entries(model, &c.s, c.xe);
    c.nu = input_entries(model, &c.l, c.ue);
    c.w = w;
    c.frozen = &frozen;
    c.f = f;
    c.A = A;
    c.B = B;
    st = msd_callback_tangents(model, &seen, &rates, loads, c.nx + c.nu, callback_column, &c);
    const int nx = c.nx, nu = c.nu;
    if (st == MSD_OK && (!msd_all_finite(A, nx * nx) || !msd_all_finite(B, nx * nu))) {
        st = MSD_ERR_NONFINITE;
    }
    return st;
}

msd_status msd_linearize_at(const msd_model *model, const msd_state *state,
                            const msd_loads *loads, msd_linearize_method method, msd_work *w,
                            double *A, double *B, double *f)
{
    const msd_control *ctl = msd_controller_alone(loads);
    if (method == MSD_LINEARIZE_AUTO && ctl != NULL) {
        return linearize_with_controller(model, state, loads, ctl, w, A, B, f);
    }
    if (method == MSD_LINEARIZE_AUTO && loads != NULL && loads->callback != NULL) {
        return linearize_with_callback(model, state, loads, w, A, B, f);
    }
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
    double Al[MSD_LIN_MAX_X * MSD_LIN_MAX_X], Bl[MSD_LIN_MAX_X * MSD_LIN_MAX_U];
    double f0[MSD_LIN_MAX_X] = {0.0};
    memset(Al, 0, sizeof(double) * (size_t)(nx * nx)); /* the model's share, not the capacity */
    memset(Bl, 0, sizeof(double) * (size_t)(nx * nu));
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
