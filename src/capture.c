/* capture.c - mass changes between steps: commanded changes, capture of a free target and
 * release of a part. The generalised momenta of a rigid body attached to body k are its
 * momentum projected through the chain (J^T h): linear momentum and moment about O_0 for the
 * base rows, the moment about each joint axis j <= k for the joint rows. An impulsive force
 * between two bodies that become one rigid body does no generalised impulse in the combined
 * system, so capture adds the target's projections to the momenta (and release subtracts the
 * part's). Computed in the PAPER form; ORBIT states are converted there and back. */
#include "msd_internal.h"

#include <string.h>

/* Rotation base <- body k and position of O_k (from O_0), base frame, user frames. */
static void body_pose(const msd_model *m, const double *theta, int k, double R[3][3],
                      double o[3])
{
    const msd_mat3 one = {{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    const double zero[3] = {0.0, 0.0, 0.0};
    msd_mat3 Rk[MSD_MAX_LINKS + 1];
    double ok[MSD_MAX_LINKS + 1][3];
    (void)msd_chain_pose(m, theta, k, &one, zero, Rk, ok); /* model and state checked */
    memcpy(R, Rk[k].m, sizeof(Rk[k].m));
    v3_copy(o, ok[k]);
}

/* Generalised momenta (paper form) of a rigid body attached to body k: its centre of mass at
 * rho from O_k (frame k), linear momentum Pb and angular momentum about its centre of mass hb,
 * both in base components; added to p with sign sg. */
static void add_projection(const msd_model *m, const double *theta, int k, const double rho[3],
                           const double Pb[3], const double hb[3], double sg, double *p)
{
    double R[3][3], o[3], r[3];
    body_pose(m, theta, k, R, o);
    for (int i = 0; i < 3; ++i) {
        r[i] = o[i] + R[i][0] * rho[0] + R[i][1] * rho[1] + R[i][2] * rho[2];
    }
    double H[3];
    v3_cross(H, r, Pb);
    for (int i = 0; i < 3; ++i) {
        H[i] += hb[i];
        p[i] += sg * Pb[i];
        p[3 + i] += sg * H[i];
    }
    /* the joints j from k to the base: a_j . (moment about O_j) (revolute) or a_j . Pb
     * (prismatic), in base components */
    for (int j = k; j >= 1; j = m->parent[j]) {
        double Rj[3][3], oj[3], aj[3], d[3], Hj[3];
        body_pose(m, theta, j, Rj, oj);
        const double *a = m->axis[j];
        for (int i = 0; i < 3; ++i) {
            aj[i] = Rj[i][0] * a[0] + Rj[i][1] * a[1] + Rj[i][2] * a[2];
            d[i] = r[i] - oj[i];
        }
        v3_cross(Hj, d, Pb);
        for (int i = 0; i < 3; ++i) {
            Hj[i] += hb[i];
        }
        p[5 + j] += sg * v3_dot(aj, m->type[j] == MSD_JOINT_PRISMATIC ? Pb : Hj);
    }
}

/* Mass properties of two bodies in one frame, merged: mass, centre of mass, inertia about it. */
static void merge(const msd_body *a, const msd_body *b, double sign, msd_body *out)
{
    /* sign -1: remove b from a (release) */
    const double m = a->mass + sign * b->mass;
    msd_body r = *a;
    r.mass = m;
    double J[3][3];
    for (int i = 0; i < 3; ++i) {
        r.com[i] = (a->mass * a->com[i] + sign * b->mass * b->com[i]) / m;
    }
    /* second moments about the origin, summed, then moved to the new centre of mass */
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double da = a->mass * ((i == j ? v3_dot(a->com, a->com) : 0.0) - a->com[i] * a->com[j]);
            const double db = b->mass * ((i == j ? v3_dot(b->com, b->com) : 0.0) - b->com[i] * b->com[j]);
            J[i][j] = a->inertia[i][j] + da + sign * (b->inertia[i][j] + db);
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const double dc = m * ((i == j ? v3_dot(r.com, r.com) : 0.0) - r.com[i] * r.com[j]);
            r.inertia[i][j] = J[i][j] - dc;
        }
    }
    for (int i = 0; i < 3; ++i) { /* exact symmetry */
        for (int j = i + 1; j < 3; ++j) {
            const double avg = 0.5 * (r.inertia[i][j] + r.inertia[j][i]);
            r.inertia[i][j] = r.inertia[j][i] = avg;
        }
    }
    *out = r;
}

/* A model with body k's properties replaced (validated by msd_model_build), keeping the model's
 * choices (form, rate method, wheels): msd_model_rebuild. */
static msd_status rebuilt(const msd_model *m, int k, const msd_body *props, msd_model *out)
{
    msd_body base = m->base;
    msd_link links[MSD_MAX_LINKS];
    memcpy(links, m->link, sizeof(links));
    if (k == 0) {
        base = *props;
    } else {
        links[k - 1].body = *props;
    }
    *out = *m;
    return msd_model_rebuild(out, &base, links, m->n);
}

/* Relative tolerance of "remaining + part is the body" (msd_release). */
#define BALANCE_TOL 1e-9

/* Second moment of a body about its frame origin: I + m ((c.c) 1 - c c^T). */
static void second_moment(const msd_body *b, double J[3][3])
{
    const double cc = b->com[0] * b->com[0] + b->com[1] * b->com[1] + b->com[2] * b->com[2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            J[i][j] = b->inertia[i][j] + b->mass * ((i == j ? cc : 0.0) - b->com[i] * b->com[j]);
        }
    }
}

/* remaining + part is the body, to BALANCE_TOL of the scale of each quantity: the masses
 * (MSD_ERR_MASS: a part heavier than the body would create mass), the first moments m c and
 * the second moments about the frame origin (MSD_ERR_INERTIA). Both parts are valid bodies
 * (checked before). */
static msd_status check_balance(const msd_body *body, const msd_body *rem, const msd_body *part)
{
    if (!(fabs(rem->mass + part->mass - body->mass) <= BALANCE_TOL * body->mass)) {
        return MSD_ERR_MASS;
    }
    const msd_body *b3[3] = {rem, part, body};
    double J[3][3][3], s1 = 0.0, s2 = 0.0;
    for (int p = 0; p < 3; ++p) {
        second_moment(b3[p], J[p]);
        for (int i = 0; i < 3; ++i) {
            s1 += b3[p]->mass * fabs(b3[p]->com[i]);
            s2 += J[p][i][i]; /* the traces: J is positive definite */
        }
    }
    /* and the length scale of the inertias (radius of gyration), so that centres of mass at
     * the origin to round-off compare as equal */
    s1 += sqrt(s2) * sqrt(rem->mass + part->mass + body->mass);
    if (!isfinite(s1)) {
        return MSD_ERR_NONFINITE; /* s1 holds sqrt(s2): an overflow of either */
    }
    for (int i = 0; i < 3; ++i) {
        const double d1 = rem->mass * rem->com[i] + part->mass * part->com[i] -
                          body->mass * body->com[i];
        if (!(fabs(d1) <= BALANCE_TOL * s1)) {
            return MSD_ERR_INERTIA;
        }
        for (int j = 0; j < 3; ++j) {
            if (!(fabs(J[0][i][j] + J[1][i][j] - J[2][i][j]) <= BALANCE_TOL * s2)) {
                return MSD_ERR_INERTIA;
            }
        }
    }
    return MSD_OK;
}

static msd_status check(const msd_model *m, const msd_state *s, int body, const void *props)
{
    msd_status st = msd_check_model(m);
    if (st == MSD_OK) {
        st = msd_check_state(m, s);
    }
    if (st == MSD_OK && props == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK && (body < 0 || body > m->n)) {
        st = MSD_ERR_LINK_COUNT;
    }
    return st;
}

/* The paper-form state of s (a copy converted if needed). */
static msd_status as_paper(const msd_model *m, const msd_state *s, msd_state *paper)
{
    *paper = *s;
    return msd_state_convert(m, paper, MSD_FORM_PAPER);
}

/* p of the new model := p (paper form), then back to the state's own form. */
static msd_status finish(msd_model *model, msd_state *state, const msd_model *nm,
                         const msd_state *paper_new)
{
    msd_state out = *paper_new;
    msd_status st = msd_check_state(nm, &out);
    if (st == MSD_OK) {
        msd_work w;
        msd_rates r;
        st = msd_rates_get(nm, &out, &w, &r); /* the new mass matrix must be usable */
    }
    if (st == MSD_OK) {
        st = msd_state_convert(nm, &out, state->form); /* nothing to do in the PAPER form */
    }
    if (st != MSD_OK) {
        return st;
    }
    *model = *nm;
    *state = out;
    return MSD_OK;
}

msd_status msd_change_body(msd_model *model, msd_state *state, int body, const msd_body *props,
                           msd_change_mode mode)
{
    msd_status st = check(model, state, body, props);
    if (st != MSD_OK) {
        return st;
    }
    if (mode != MSD_CHANGE_KEEP_RATES && mode != MSD_CHANGE_KEEP_MOMENTA) {
        return MSD_ERR_OPTION;
    }
    msd_model nm;
    st = rebuilt(model, body, props, &nm);
    msd_state paper;
    if (st == MSD_OK) {
        st = as_paper(model, state, &paper);
    }
    if (st != MSD_OK) {
        return st;
    }
    if (mode == MSD_CHANGE_KEEP_RATES) {
        msd_work w;
        msd_rates r;
        msd_model pm = nm;
        pm.form = MSD_FORM_PAPER;
        st = msd_rates_get(model, state, &w, &r);
        if (st == MSD_OK) {
            const double t_lo = paper.t_lo;
            st = msd_state_set(&pm, paper.r_inertial, paper.q_base, paper.theta, &r, paper.t,
                               &paper);
            paper.t_lo = t_lo;
        }
        if (st != MSD_OK) {
            return st;
        }
    }
    return finish(model, state, &nm, &paper);
}

msd_status msd_capture(msd_model *model, msd_state *state, int body, const msd_body *target,
                       const double v_inertial[3], const double w_inertial[3])
{
    msd_status st = check(model, state, body, target);
    if (st != MSD_OK) {
        return st;
    }
    if (v_inertial == NULL || w_inertial == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(v_inertial) || !v3_finite(w_inertial)) {
        return MSD_ERR_NONFINITE;
    }
    st = msd_check_body(target); /* msd_model_build's rules */
    if (st != MSD_OK) {
        return st;
    }
    const msd_body *own = body == 0 ? &model->base : &model->link[body - 1].body;
    msd_body merged;
    merge(own, target, 1.0, &merged);
    msd_model nm;
    st = rebuilt(model, body, &merged, &nm);
    msd_state paper;
    if (st == MSD_OK) {
        st = as_paper(model, state, &paper);
    }
    if (st != MSD_OK) {
        return st;
    }
    /* the target's momenta in base components: P = m v, h = R_k I R_k^T w (about its c.m.) */
    msd_mat3 Rq;
    msd_quat_to_matrix_any(paper.q_base, &Rq);
    double R[3][3], o[3], vb[3], wb[3], wk[3], hk[3], Pb[3], hb[3];
    body_pose(model, paper.theta, body, R, o);
    m3t_mul_v(vb, &Rq, v_inertial);
    m3t_mul_v(wb, &Rq, w_inertial);
    for (int i = 0; i < 3; ++i) {
        wk[i] = R[0][i] * wb[0] + R[1][i] * wb[1] + R[2][i] * wb[2];
        Pb[i] = target->mass * vb[i];
    }
    for (int i = 0; i < 3; ++i) {
        hk[i] = target->inertia[i][0] * wk[0] + target->inertia[i][1] * wk[1] +
                target->inertia[i][2] * wk[2];
    }
    for (int i = 0; i < 3; ++i) {
        hb[i] = R[i][0] * hk[0] + R[i][1] * hk[1] + R[i][2] * hk[2];
    }
    double p[MSD_MAX_DOF] = {0};
    add_projection(model, paper.theta, body, target->com, Pb, hb, 1.0, p);
    for (int i = 0; i < 3; ++i) {
        paper.P0[i] += p[i];
        paper.H0[i] += p[3 + i];
    }
    for (int k = 0; k < model->n; ++k) {
        paper.Ha[k] += p[6 + k];
    }
    return finish(model, state, &nm, &paper);
}

msd_status msd_release(msd_model *model, msd_state *state, int body, const msd_body *remaining,
                       const msd_body *part, double v_inertial[3], double w_inertial[3])
{
    msd_status st = check(model, state, body, part);
    if (st == MSD_OK && remaining == NULL) {
        st = MSD_ERR_NULL;
    }
    if (st == MSD_OK) {
        st = msd_check_body(remaining); /* msd_model_build's rules, for both */
    }
    if (st == MSD_OK) {
        st = msd_check_body(part);
    }
    if (st == MSD_OK) {
        st = check_balance(body == 0 ? &model->base : &model->link[body - 1].body, remaining,
                           part);
    }
    if (st != MSD_OK) {
        return st;
    }
    msd_model nm;
    st = rebuilt(model, body, remaining, &nm);
    msd_state paper;
    if (st == MSD_OK) {
        st = as_paper(model, state, &paper);
    }
    msd_work w;
    msd_rates r;
    if (st == MSD_OK) {
        st = msd_rates_get(model, &paper, &w, &r);
    }
    if (st != MSD_OK) {
        return st;
    }
    /* the part moves with body k: angular velocity w_k and the velocity of its centre of mass */
    double R[3][3], o[3], wk[3], vk[3], vpart_k[3];
    body_pose(model, paper.theta, body, R, o);
    msd_stage_velocities_from(model, r.v_base, &w); /* w->w, w->v of every body (internal frames) */
    (void)msd_link_vector(model, body, w.w[body], wk);
    (void)msd_link_vector(model, body, w.v[body], vk);
    v3_copy(vpart_k, vk);
    v3_add_cross(vpart_k, wk, part->com);
    double vb[3], wb[3], Pb[3], hk[3], hb[3];
    for (int i = 0; i < 3; ++i) {
        vb[i] = R[i][0] * vpart_k[0] + R[i][1] * vpart_k[1] + R[i][2] * vpart_k[2];
        wb[i] = R[i][0] * wk[0] + R[i][1] * wk[1] + R[i][2] * wk[2];
        Pb[i] = part->mass * vb[i];
    }
    for (int i = 0; i < 3; ++i) {
        hk[i] = part->inertia[i][0] * wk[0] + part->inertia[i][1] * wk[1] +
                part->inertia[i][2] * wk[2];
    }
    for (int i = 0; i < 3; ++i) {
        hb[i] = R[i][0] * hk[0] + R[i][1] * hk[1] + R[i][2] * hk[2];
    }
    double p[MSD_MAX_DOF] = {0};
    add_projection(model, paper.theta, body, part->com, Pb, hb, -1.0, p);
    for (int i = 0; i < 3; ++i) {
        paper.P0[i] += p[i];
        paper.H0[i] += p[3 + i];
    }
    for (int k = 0; k < model->n; ++k) {
        paper.Ha[k] += p[6 + k];
    }
    msd_mat3 Rq;
    msd_quat_to_matrix_any(paper.q_base, &Rq);
    double vi[3], wi[3];
    m3_mul_v(vi, &Rq, vb);
    m3_mul_v(wi, &Rq, wb);
    st = finish(model, state, &nm, &paper);
    if (st == MSD_OK) {
        if (v_inertial != NULL) {
            v3_copy(v_inertial, vi);
        }
        if (w_inertial != NULL) {
            v3_copy(w_inertial, wi);
        }
    }
    return st;
}
