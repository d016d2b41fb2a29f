/* control.c - the joint controller of paper Eqs. 44-45 (docs/equations.md section 11):
 * closed-form trapezoidal references per joint (a timeline of segments), the PD +
 * feed-forward law scaled by the composite axial inertia J^a_n (a prismatic joint's: the mass
 * of its subtree, so the law gives a force), its commanded-rate and torque limits, and the
 * load callback that adds the torques to the joint motors. Nothing here depends on the
 * topology or the joint type: J^a carries both. */
#include "msd_control.h"
#include "msd_internal.h"

#include <string.h>

#define CONTROL_MAGIC 0x6d736443u /* "msdC" */

/* ---- argument checks ---- */

static msd_status check_ctrl(const msd_control *c)
{
    if (c == NULL) {
        return MSD_ERR_NULL;
    }
    if (c->magic != CONTROL_MAGIC || c->n < 0 || c->n > MSD_MAX_LINKS) {
        return MSD_ERR_MODEL;
    }
    return MSD_OK;
}

/* Joints [*lo, *hi) (0-based) named by joint: 1..n, or MSD_CONTROL_ALL when allowed. */
static msd_status joint_range(const msd_control *c, int joint, int allow_all, int *lo, int *hi)
{
    if (allow_all && joint == MSD_CONTROL_ALL) {
        *lo = 0;
        *hi = c->n;
        return MSD_OK;
    }
    if (joint < 1 || joint > c->n) {
        return MSD_ERR_LINK_COUNT;
    }
    *lo = joint - 1;
    *hi = joint;
    return MSD_OK;
}

/* A gain: finite and >= 0. */
static msd_status check_gain(double g)
{
    if (!isfinite(g)) {
        return MSD_ERR_NONFINITE;
    }
    return g >= 0.0 ? MSD_OK : MSD_ERR_OPTION;
}

/* A limit: > 0, +infinity meaning none. */
static msd_status check_limit(double x)
{
    if (isnan(x)) {
        return MSD_ERR_NONFINITE;
    }
    return x > 0.0 ? MSD_OK : MSD_ERR_OPTION;
}

static int valid_transition(int tr)
{
    return tr == MSD_CONTROL_STEP || tr == MSD_CONTROL_MOVE;
}

/* ---- reference: one segment, closed form in t ---- */

/* A segment from (p0, v0) at t0 to rest at p1: a step, or the time-optimal trapezoid under
 * vmax and amax. The direction is that of the target seen from the point where a full stop
 * at amax would end, so a start rate away from (or past) the target is first braked. */
static void segment_make(msd_control_segment *s, double t0, double p0, double v0, double p1,
                         int transition, double vmax, double amax)
{
    memset(s, 0, sizeof(*s));
    s->t0 = t0;
    s->p0 = p0;
    s->v0 = v0;
    s->p1 = p1;
    s->dir = 1.0;
    if (transition == MSD_CONTROL_STEP || (isinf(vmax) && isinf(amax))) {
        return; /* t1 = t2 = t3 = 0: at p1 from t0 */
    }
    const double d = p1 - p0;
    if (isinf(amax)) {
        /* rate steps: a ramp at vmax */
        s->dir = d >= 0.0 ? 1.0 : -1.0;
        s->v_start = s->dir * v0;
        s->v_peak = vmax;
        s->t2 = s->dir * d / vmax;
        return;
    }
    const double stop = v0 * fabs(v0) / (2.0 * amax); /* signed distance of a full stop */
    const double ahead = d - stop;
    s->dir = ahead > 0.0 ? 1.0 : (ahead < 0.0 ? -1.0 : (v0 >= 0.0 ? 1.0 : -1.0));
    const double D = s->dir * d, V0 = s->dir * v0;
    /* peak rate of the triangle (accelerate then brake), capped by the cruise rate */
    const double vp = fmin(sqrt(fmax(0.0, amax * D + 0.5 * V0 * V0)), vmax);
    s->v_start = V0;
    s->v_peak = vp;
    s->accel = amax;
    s->a1 = vp >= V0 ? amax : -amax;
    s->t1 = fabs(vp - V0) / amax;
    s->d1 = 0.5 * (V0 + vp) * s->t1;
    s->t3 = vp / amax;
    const double d2 = D - s->d1 - 0.5 * vp * s->t3;
    s->t2 = vp > 0.0 && d2 > 0.0 ? d2 / vp : 0.0;
}

/* The time the segment comes to rest on p1 (the same sum as the phase boundaries below). */
static double segment_end(const msd_control_segment *s)
{
    return s->t0 + s->t1 + s->t2 + s->t3;
}

static int segment_finite(const msd_control_segment *s)
{
    return isfinite(s->t0) && isfinite(s->p0) && isfinite(s->v0) && isfinite(s->p1) &&
           isfinite(s->v_start) && isfinite(s->v_peak) && isfinite(s->a1) &&
           isfinite(s->accel) && isfinite(s->t1) && isfinite(s->t2) && isfinite(s->t3) &&
           isfinite(s->d1) && isfinite(segment_end(s));
}

/* Angle, rate, acceleration of a segment at t (times before t0 give the values at t0). The
 * phase boundaries are absolute times, so from segment_end on the reference is exactly p1 at
 * rest; the braking phase is written from the end so it lands on p1. */
static void segment_eval(const msd_control_segment *s, double t, double *p, double *v,
                         double *a)
{
    const double tb1 = s->t0 + s->t1, tb2 = tb1 + s->t2, tb3 = tb2 + s->t3;
    if (t >= tb3) {
        *p = s->p1;
        *v = 0.0;
        *a = 0.0;
    } else if (t >= tb2) {
        const double r = tb3 - t;
        *p = s->p1 - s->dir * (0.5 * s->accel * r * r);
        *v = s->dir * s->accel * r;
        *a = -s->dir * s->accel;
    } else if (t >= tb1) {
        *p = s->p0 + s->dir * (s->d1 + s->v_peak * (t - tb1));
        *v = s->dir * s->v_peak;
        *a = 0.0;
    } else {
        const double tau = t > s->t0 ? t - s->t0 : 0.0;
        *p = s->p0 + s->dir * (s->v_start * tau + 0.5 * s->a1 * tau * tau);
        *v = s->dir * (s->v_start + s->a1 * tau);
        *a = s->dir * s->a1;
    }
}

/* ---- reference: a joint's timeline ---- */

/* The segment active at t: the last one started by t (the first one before any start). */
static int timeline_active(const msd_control_joint *j, double t)
{
    for (int i = j->segments - 1; i > 0; --i) {
        if (j->seg[i].t0 <= t) {
            return i;
        }
    }
    return 0;
}

static void timeline_eval(const msd_control_joint *j, double t, double *p, double *v, double *a)
{
    segment_eval(&j->seg[timeline_active(j, t)], t, p, v, a);
}

/* The new timeline of joint k after points (count >= 1, times increasing) into *out (its
 * segments only): the segment active at the first point's time is kept when it started
 * earlier, and each point starts a segment from the reference of the previous one. Returns 0
 * if a segment is not finite. */
static int timeline_build(const msd_control_joint *old, int k, const msd_control_point *points,
                          int count, msd_control_joint *out)
{
    const int keep = timeline_active(old, points[0].t);
    int m = 0;
    if (old->seg[keep].t0 < points[0].t) {
        out->seg[m++] = old->seg[keep];
    }
    const msd_control_segment *prev = &old->seg[keep];
    for (int i = 0; i < count && i < MSD_CONTROL_MAX_POINTS; ++i) {
        double p, v, a;
        segment_eval(prev, points[i].t, &p, &v, &a);
        segment_make(&out->seg[m], points[i].t, p, v, points[i].theta[k],
                     (int)points[i].transition, old->rate_max, old->accel_max);
        if (!segment_finite(&out->seg[m])) {
            return 0;
        }
        prev = &out->seg[m];
        ++m;
    }
    out->segments = m;
    return 1;
}

/* Replace the timelines of joints [lo, hi) by the points, all or nothing: a first pass
 * checks that every segment is finite, the second writes. */
static msd_status apply_points(msd_control *c, int lo, int hi, const msd_control_point *points,
                               int count)
{
    msd_control_joint tmp;
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        if (!timeline_build(&c->joint[k], k, points, count, &tmp)) {
            return MSD_ERR_NONFINITE;
        }
    }
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        (void)timeline_build(&c->joint[k], k, points, count, &tmp);
        memcpy(c->joint[k].seg, tmp.seg, (size_t)tmp.segments * sizeof(tmp.seg[0]));
        c->joint[k].segments = tmp.segments;
    }
    return MSD_OK;
}

/* ---- set-up ---- */

msd_status msd_control_init(msd_control *ctrl, const msd_model *model, const msd_state *state)
{
    if (ctrl == NULL) {
        return MSD_ERR_NULL;
    }
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (state != NULL) {
        st = msd_check_state(model, state);
        if (st != MSD_OK) {
            return st;
        }
    }
    memset(ctrl, 0, sizeof(*ctrl));
    ctrl->magic = CONTROL_MAGIC;
    ctrl->n = model->n;
    const double t = state != NULL ? state->t : 0.0;
    for (int k = 0; k < model->n; ++k) {
        msd_control_joint *j = &ctrl->joint[k];
        j->u_max = INFINITY;
        j->rate_max = INFINITY;
        j->accel_max = INFINITY;
        j->enabled = 1;
        j->segments = 1;
        const double theta = state != NULL ? state->theta[k] : 0.0;
        segment_make(&j->seg[0], t, theta, 0.0, theta, MSD_CONTROL_STEP, INFINITY, INFINITY);
    }
    return MSD_OK;
}

msd_status msd_control_set_gains(msd_control *ctrl, int joint, double k_theta, double k_w)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 1, &lo, &hi);
    }
    if (st == MSD_OK) {
        st = check_gain(k_theta);
    }
    if (st == MSD_OK) {
        st = check_gain(k_w);
    }
    if (st != MSD_OK) {
        return st;
    }
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        ctrl->joint[k].k_theta = k_theta;
        ctrl->joint[k].k_w = k_w;
    }
    return MSD_OK;
}

/* Error dynamics e'' + 2 zeta wn e' + wn^2 e = 0 for an isolated joint of inertia J^a. */
msd_status msd_control_set_natural(msd_control *ctrl, int joint, double wn, double zeta)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 1, &lo, &hi);
    }
    if (st == MSD_OK) {
        st = check_gain(wn);
    }
    if (st == MSD_OK) {
        st = check_gain(zeta);
    }
    if (st != MSD_OK) {
        return st;
    }
    const double k_theta = wn * wn, k_w = 2.0 * zeta * wn;
    if (!isfinite(k_theta) || !isfinite(k_w)) {
        return MSD_ERR_NONFINITE;
    }
    return msd_control_set_gains(ctrl, joint, k_theta, k_w);
}

msd_status msd_control_set_limits(msd_control *ctrl, int joint, double u_max, double rate_max,
                                  double accel_max)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 1, &lo, &hi);
    }
    if (st == MSD_OK) {
        st = check_limit(u_max);
    }
    if (st == MSD_OK) {
        st = check_limit(rate_max);
    }
    if (st == MSD_OK) {
        st = check_limit(accel_max);
    }
    if (st != MSD_OK) {
        return st;
    }
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        ctrl->joint[k].u_max = u_max;
        ctrl->joint[k].rate_max = rate_max;
        ctrl->joint[k].accel_max = accel_max;
    }
    return MSD_OK;
}

msd_status msd_control_enable(msd_control *ctrl, int joint, int enabled)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 1, &lo, &hi);
    }
    if (st == MSD_OK && enabled != 0 && enabled != 1) {
        st = MSD_ERR_OPTION;
    }
    if (st != MSD_OK) {
        return st;
    }
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        ctrl->joint[k].enabled = enabled;
    }
    return MSD_OK;
}

msd_status msd_control_set_chain(msd_control *ctrl, msd_load_fn fn, void *user)
{
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return st;
    }
    ctrl->chain = fn;
    ctrl->chain_user = fn != NULL ? user : NULL;
    return MSD_OK;
}

/* ---- commands ---- */

msd_status msd_control_set_point(msd_control *ctrl, int joint, double theta_d, double t,
                                 int transition)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 0, &lo, &hi);
    }
    if (st == MSD_OK && (!isfinite(theta_d) || !isfinite(t))) {
        st = MSD_ERR_NONFINITE;
    }
    if (st == MSD_OK && !valid_transition(transition)) {
        st = MSD_ERR_OPTION;
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_control_point pt;
    memset(&pt, 0, sizeof(pt));
    pt.t = t;
    pt.theta[lo] = theta_d;
    pt.transition = (msd_control_transition)transition;
    return apply_points(ctrl, lo, hi, &pt, 1);
}

msd_status msd_control_set_points(msd_control *ctrl, const double *theta_d, double t,
                                  int transition)
{
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return st;
    }
    if (theta_d == NULL && ctrl->n > 0) {
        return MSD_ERR_NULL;
    }
    if (!isfinite(t)) {
        return MSD_ERR_NONFINITE;
    }
    msd_control_point pt;
    memset(&pt, 0, sizeof(pt));
    for (int k = 0; k < ctrl->n && k < MSD_MAX_LINKS; ++k) {
        if (!isfinite(theta_d[k])) {
            return MSD_ERR_NONFINITE;
        }
        pt.theta[k] = theta_d[k];
    }
    if (!valid_transition(transition)) {
        return MSD_ERR_OPTION;
    }
    pt.t = t;
    pt.transition = (msd_control_transition)transition;
    return apply_points(ctrl, 0, ctrl->n, &pt, 1);
}

msd_status msd_control_set_script(msd_control *ctrl, const msd_control_point *points,
                                  int count)
{
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return st;
    }
    if (points == NULL) {
        return MSD_ERR_NULL;
    }
    if (count > MSD_CONTROL_MAX_POINTS) {
        return MSD_ERR_CAPACITY;
    }
    if (count < 1) {
        return MSD_ERR_OPTION;
    }
    for (int i = 0; i < count && i < MSD_CONTROL_MAX_POINTS; ++i) {
        const msd_control_point *p = &points[i];
        if (!isfinite(p->t)) {
            return MSD_ERR_NONFINITE;
        }
        for (int k = 0; k < ctrl->n && k < MSD_MAX_LINKS; ++k) {
            if (!isfinite(p->theta[k])) {
                return MSD_ERR_NONFINITE;
            }
        }
        if (!valid_transition((int)p->transition) || (i > 0 && !(p->t > points[i - 1].t))) {
            return MSD_ERR_OPTION;
        }
    }
    return apply_points(ctrl, 0, ctrl->n, points, count);
}

/* ---- queries ---- */

msd_status msd_control_reference(const msd_control *ctrl, double t, double *theta_d,
                                 double *thetadot_d, double *thetaddot_d)
{
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return st;
    }
    if (!isfinite(t)) {
        return MSD_ERR_NONFINITE;
    }
    for (int k = 0; k < ctrl->n && k < MSD_MAX_LINKS; ++k) {
        double p, v, a;
        timeline_eval(&ctrl->joint[k], t, &p, &v, &a);
        if (theta_d != NULL) {
            theta_d[k] = p;
        }
        if (thetadot_d != NULL) {
            thetadot_d[k] = v;
        }
        if (thetaddot_d != NULL) {
            thetaddot_d[k] = a;
        }
    }
    return MSD_OK;
}

msd_status msd_control_end_time(const msd_control *ctrl, int joint, double *t_end)
{
    msd_status st = check_ctrl(ctrl);
    int lo = 0, hi = 0;
    if (st == MSD_OK) {
        st = joint_range(ctrl, joint, 1, &lo, &hi);
    }
    if (st == MSD_OK && t_end == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st != MSD_OK) {
        return st;
    }
    double end = -INFINITY;
    for (int k = lo; k < hi && k < MSD_MAX_LINKS; ++k) {
        const msd_control_joint *j = &ctrl->joint[k];
        end = fmax(end, segment_end(&j->seg[j->segments - 1]));
    }
    *t_end = end;
    return MSD_OK;
}

/* ---- the law (Eq. 45) ---- */

typedef struct law_out {
    double u, thetadot_d, rate_cmd;
    /* u = J^a acc while live (enabled is the caller's; not saturated), and the slopes of acc
     * with the joint's angle and rate on the branch taken */
    double acc, d_theta, d_rate;
    int live;
    int flags;
} law_out;

/* u = J^a [thetaddot_d - K_theta e - K_w (thetadot - thetadot_d)], e = theta - theta_d, as
 * written while the commanded rate w_c = thetadot_d - (K_theta / K_w) e is inside rate_max;
 * beyond it the equivalent rate form J^a [thetaddot_d + K_w (w_c - thetadot)] with w_c
 * clipped. Then |u| <= u_max. */
static law_out joint_law(const msd_control_joint *j, double Ja, double theta, double thetadot,
                         double theta_d, double thetadot_d, double thetaddot_d)
{
    law_out o;
    o.flags = 0;
    o.thetadot_d = thetadot_d;
    if (fabs(thetadot_d) > j->rate_max) {
        o.thetadot_d = copysign(j->rate_max, thetadot_d);
        o.flags |= MSD_CONTROL_RATE_LIMITED;
    }
    const double e = theta - theta_d;
    double acc = thetaddot_d - j->k_theta * e - j->k_w * (thetadot - o.thetadot_d);
    o.d_theta = -j->k_theta;
    o.d_rate = -j->k_w;
    o.rate_cmd = o.thetadot_d;
    if (j->k_w > 0.0) {
        o.rate_cmd = o.thetadot_d - (j->k_theta / j->k_w) * e;
        if (fabs(o.rate_cmd) > j->rate_max) {
            o.rate_cmd = copysign(j->rate_max, o.rate_cmd);
            acc = thetaddot_d + j->k_w * (o.rate_cmd - thetadot);
            o.d_theta = 0.0;
            o.flags |= MSD_CONTROL_RATE_LIMITED;
        }
    }
    o.acc = acc;
    o.live = 1;
    o.u = Ja * acc;
    if (fabs(o.u) > j->u_max) {
        o.u = copysign(j->u_max, o.u);
        o.live = 0;
        o.flags |= MSD_CONTROL_TORQUE_SATURATED;
    }
    return o;
}

/* What one evaluation of the law gives, per joint (n entries). */
typedef struct law_eval {
    double u[MSD_MAX_LINKS];          /* torques */
    double theta_d[MSD_MAX_LINKS];    /* reference angle */
    double thetadot_d[MSD_MAX_LINKS]; /* reference rate after the clip */
    double thetaddot_d[MSD_MAX_LINKS];
    double rate_cmd[MSD_MAX_LINKS];   /* commanded rate after the clip */
    double Ja[MSD_MAX_LINKS];         /* composite axial inertias used */
    int flags[MSD_MAX_LINKS];
    msd_control_slopes slopes;        /* the law's slopes (msd_control_law_slopes) */
} law_eval;

/* The law at a state, with J^a given (Ja_given, n entries) or computed here in *work (work
 * may be NULL: a local workspace). Writes nothing but *work and *e. */
static msd_status evaluate(const msd_control *ctrl, const msd_model *model,
                           const msd_state *state, const msd_rates *rates, const double *Ja_given,
                           msd_work *work, int out_missing, law_eval *e)
{
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return st;
    }
    st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (state == NULL || rates == NULL || (out_missing && model->n > 0)) {
        return MSD_ERR_NULL;
    }
    if (model->n != ctrl->n) {
        return MSD_ERR_MODEL;
    }
    st = msd_check_state(model, state);
    if (st != MSD_OK) {
        return st;
    }
    const int n = model->n;
    for (int k = 0; k < n; ++k) {
        if (!isfinite(rates->thetadot[k])) {
            return MSD_ERR_NONFINITE;
        }
    }
    /* J^a_n at the state's angles (time-varying): from the evaluation in progress when it
     * formed them, else computed */
    if (Ja_given != NULL) {
        memcpy(e->Ja, Ja_given, sizeof(double) * (size_t)n);
    } else {
        st = msd_axial_inertias(model, state, work, e->Ja);
        if (st != MSD_OK) {
            return st;
        }
    }
    for (int k = 0; k < n; ++k) {
        const msd_control_joint *j = &ctrl->joint[k];
        double p, v, a;
        timeline_eval(j, state->t, &p, &v, &a);
        const law_out o = joint_law(j, e->Ja[k], state->theta[k], rates->thetadot[k], p, v, a);
        e->u[k] = j->enabled ? o.u : 0.0;
        e->theta_d[k] = p;
        e->thetadot_d[k] = o.thetadot_d;
        e->thetaddot_d[k] = a;
        e->rate_cmd[k] = o.rate_cmd;
        e->flags[k] = j->enabled ? o.flags : 0;
        const int live = j->enabled && o.live;
        e->slopes.live[k] = live;
        e->slopes.acc[k] = live ? o.acc : 0.0;
        e->slopes.d_theta[k] = live ? e->Ja[k] * o.d_theta : 0.0;
        e->slopes.d_rate[k] = live ? e->Ja[k] * o.d_rate : 0.0;
        if (!isfinite(e->u[k])) {
            return MSD_ERR_NONFINITE;
        }
    }
    return MSD_OK;
}

msd_status msd_control_torques(const msd_control *ctrl, const msd_model *model,
                               const msd_state *state, const msd_rates *rates, double *u_out)
{
    law_eval e;
    const msd_status st = evaluate(ctrl, model, state, rates, NULL, NULL, u_out == NULL, &e);
    if (st != MSD_OK || u_out == NULL) {
        return st; /* u_out may be NULL only when there are no joints */
    }
    memcpy(u_out, e.u, sizeof(double) * (size_t)model->n);
    return MSD_OK;
}

msd_status msd_control_law_slopes(const msd_control *ctrl, const msd_model *model,
                                  const msd_state *state, const msd_rates *rates,
                                  msd_control_slopes *out)
{
    law_eval e;
    const msd_status st = evaluate(ctrl, model, state, rates, NULL, NULL, 0, &e);
    if (st == MSD_OK) {
        *out = e.slopes;
    }
    return st;
}

/* ---- the load callback ---- */

int msd_control_load_callback(const msd_model *model, const msd_state *state,
                              const msd_rates *rates, const double *Ja, msd_loads *loads,
                              void *user)
{
    msd_control *ctrl = (msd_control *)user;
    msd_status st = check_ctrl(ctrl);
    if (st != MSD_OK) {
        return (int)st;
    }
    law_eval e;
    st = loads == NULL ? MSD_ERR_NULL
                       : evaluate(ctrl, model, state, rates, Ja, &ctrl->work, 0, &e);
    ctrl->callback_status = st;
    if (st != MSD_OK) {
        return (int)st;
    }
    /* the diagnostics of the last successful evaluation */
    const int n = model->n;
    const size_t bytes = (size_t)n * sizeof(double);
    memcpy(ctrl->u_last, e.u, bytes);
    memcpy(ctrl->theta_d_last, e.theta_d, bytes);
    memcpy(ctrl->thetadot_d_last, e.thetadot_d, bytes);
    memcpy(ctrl->thetaddot_d_last, e.thetaddot_d, bytes);
    memcpy(ctrl->rate_cmd_last, e.rate_cmd, bytes);
    memcpy(ctrl->Ja_last, e.Ja, bytes);
    memcpy(ctrl->flags_last, e.flags, (size_t)n * sizeof(int));
    ctrl->t_last = state->t;
    ctrl->has_last = 1;
    for (int k = 0; k < n; ++k) {
        loads->u[k] += e.u[k];
    }
    if (ctrl->chain != NULL) {
        const int r = ctrl->chain(model, state, rates, Ja, loads, ctrl->chain_user);
        if (r != 0) {
            ctrl->callback_status = MSD_ERR_CALLBACK;
            return r;
        }
    }
    return 0;
}
