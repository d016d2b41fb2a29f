/* test_capture.c - mass changes between steps: an inelastic capture of a free tumbling target by
 * the end effector conserves the combined inertial momentum; a release returns the part's
 * momentum; a commanded change keeps the rates, an impulse-free change keeps the momenta; in both
 * forms; capture and release on any body of a tree with prismatic joints. */
#include "test_util.h"

static void total(const msd_model *m, const msd_state *s, double p[3], double h[3])
{
    CHECK_STATUS(msd_momentum_inertial(m, s, p, h), MSD_OK);
}

/* The free target's inertial momenta: m v and, about the inertial origin, r x m v + I_in w. */
static void target_momentum(const msd_model *m, const msd_state *s, int body, const msd_body *t,
                            const double v[3], const double w[3], double p[3], double h[3])
{
    /* inertial pose of body k from the chain (user frames) */
    double R[3][3], Rq[3][3], o[3];
    msd_state paper = *s;
    CHECK_STATUS(msd_state_convert(m, &paper, MSD_FORM_PAPER), MSD_OK);
    tu_quat_matrix(paper.q_base, Rq);
    memcpy(R, Rq, sizeof(R));
    memcpy(o, paper.r_inertial, sizeof(o));
    for (int j = 1; j <= body; ++j) {
        double A[3][3], Rn[3][3];
        CHECK_STATUS(msd_joint_rotation(m, j, paper.theta[j - 1], A), MSD_OK);
        const double *b = m->link[j - 1].b;
        for (int r = 0; r < 3; ++r) {
            o[r] += R[r][0] * b[0] + R[r][1] * b[1] + R[r][2] * b[2];
            for (int c = 0; c < 3; ++c) {
                Rn[r][c] = R[r][0] * A[0][c] + R[r][1] * A[1][c] + R[r][2] * A[2][c];
            }
        }
        memcpy(R, Rn, sizeof(R));
    }
    double rc[3], Iw[3], wk[3];
    for (int i = 0; i < 3; ++i) {
        rc[i] = o[i] + R[i][0] * t->com[0] + R[i][1] * t->com[1] + R[i][2] * t->com[2];
        p[i] = t->mass * v[i];
        wk[i] = R[0][i] * w[0] + R[1][i] * w[1] + R[2][i] * w[2];
    }
    for (int i = 0; i < 3; ++i) {
        const double x = t->inertia[i][0] * wk[0] + t->inertia[i][1] * wk[1] + t->inertia[i][2] * wk[2];
        Iw[i] = x;
    }
    for (int i = 0; i < 3; ++i) {
        h[i] = R[i][0] * Iw[0] + R[i][1] * Iw[1] + R[i][2] * Iw[2];
    }
    h[0] += rc[1] * p[2] - rc[2] * p[1];
    h[1] += rc[2] * p[0] - rc[0] * p[2];
    h[2] += rc[0] * p[1] - rc[1] * p[0];
}

static void capture_conserves_combined_momentum(void)
{
    tu_rng r = {606};
    for (int form = 0; form < 2; ++form) {
        msd_body base;
        msd_link links[7];
        tu_random_model(&r, 7, TU_AXES_ALIGNED, &base, links);
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &base, links, 7), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
        const double pos[3] = {100, -50, 20}, q[4] = {0.9, 0.1, -0.3, 0.3};
        double th[7];
        for (int k = 0; k < 7; ++k) {
            th[k] = tu_uniform(&r, -1.0, 1.0);
        }
        msd_rates v;
        tu_random_rates(&r, 7, 0.05, &v);
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &s), MSD_OK);
        /* a 400 kg target tumbling at 4 deg/s, drifting at 5 cm/s, grasped 0.5 m off the tip */
        msd_body t;
        memset(&t, 0, sizeof(t));
        t.mass = 400.0;
        t.com[0] = 0.5;
        tu_random_inertia(&r, 400.0, t.inertia);
        const double vt[3] = {0.05, -0.02, 0.01}, wt[3] = {0.0, 0.0698, 0.01};
        double p0[3], h0[3], pt[3], ht[3];
        total(&m, &s, p0, h0);
        target_momentum(&m, &s, 7, &t, vt, wt, pt, ht);
        const double mass0 = msd_model_mass(&m);
        CHECK_STATUS(msd_capture(&m, &s, 7, &t, vt, wt), MSD_OK);
        CHECK((int)s.form == form);
        CHECK_CLOSE(msd_model_mass(&m), mass0 + 400.0, 1e-15, 1.0);
        double p1[3], h1[3];
        total(&m, &s, p1, h1);
        double err = 0.0;
        for (int i = 0; i < 3; ++i) {
            err = fmax(err, fabs(p1[i] - (p0[i] + pt[i])) / fmax(1.0, fabs(p0[i] + pt[i])));
            err = fmax(err, fabs(h1[i] - (h0[i] + ht[i])) / fmax(1.0, fabs(h0[i] + ht[i])));
        }
        printf("  capture (form %d): combined momentum error %.2e relative\n", form, err);
        CHECK_MSG(err < 1e-12, "momentum error %.3g", err);
        /* and the combined system integrates on, conserving it */
        msd_work w;
        for (int i = 0; i < 500; ++i) {
            CHECK_STATUS(msd_step(&m, &s, NULL, 0.01, NULL, &w, NULL), MSD_OK);
        }
        double p2[3], h2[3];
        total(&m, &s, p2, h2);
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(p2[i], p1[i], 1e-10, 1.0);
            CHECK_CLOSE(h2[i], h1[i], 1e-10, 1.0);
        }
        /* release the same target again: the momenta split back */
        msd_body remaining = m.link[6].body;
        memcpy(&remaining, &links[6].body, sizeof(remaining));
        double vr[3], wr[3], pr[3], hr[3];
        total(&m, &s, p2, h2);
        msd_body tt = t;
        CHECK_STATUS(msd_release(&m, &s, 7, &remaining, &tt, vr, wr), MSD_OK);
        double p3[3], h3[3];
        total(&m, &s, p3, h3);
        target_momentum(&m, &s, 7, &t, vr, wr, pr, hr);
        double err2 = 0.0;
        for (int i = 0; i < 3; ++i) {
            err2 = fmax(err2, fabs(p3[i] + pr[i] - p2[i]) / fmax(1.0, fabs(p2[i])));
            err2 = fmax(err2, fabs(h3[i] + hr[i] - h2[i]) / fmax(1.0, fabs(h2[i])));
        }
        CHECK_MSG(err2 < 1e-11, "release momentum error %.3g", err2);
        CHECK_CLOSE(msd_model_mass(&m), mass0, 1e-13, 1.0);
    }
}

/* The free target's inertial momenta on a tree: the pose of body k over its ancestors, written
 * here on msd_joint_rotation (O_k = O_p + C_p (b_k + R(q_k) a_k theta_k) for a slide). */
static void target_momentum_tree(const msd_model *m, const msd_state *s, int body,
                                 const msd_body *t, const double v[3], const double w[3],
                                 double p[3], double h[3])
{
    msd_state paper = *s;
    CHECK_STATUS(msd_state_convert(m, &paper, MSD_FORM_PAPER), MSD_OK);
    double R[MSD_MAX_LINKS + 1][3][3], o[MSD_MAX_LINKS + 1][3];
    tu_quat_matrix(paper.q_base, R[0]);
    memcpy(o[0], paper.r_inertial, sizeof(o[0]));
    for (int k = 1; k <= body; ++k) {
        const int par = m->parent[k];
        double A[3][3], b[3], Rq[3][3];
        CHECK_STATUS(msd_joint_rotation(m, k, paper.theta[k - 1], A), MSD_OK);
        memcpy(b, m->link[k - 1].b, sizeof(b));
        if (m->link[k - 1].type == MSD_JOINT_PRISMATIC) {
            tu_quat_matrix(m->link[k - 1].q, Rq);
            for (int r = 0; r < 3; ++r) {
                b[r] += (Rq[r][0] * m->link[k - 1].axis[0] + Rq[r][1] * m->link[k - 1].axis[1] +
                         Rq[r][2] * m->link[k - 1].axis[2]) *
                        paper.theta[k - 1];
            }
        }
        for (int r = 0; r < 3; ++r) {
            o[k][r] = o[par][r] + R[par][r][0] * b[0] + R[par][r][1] * b[1] + R[par][r][2] * b[2];
            for (int c = 0; c < 3; ++c) {
                R[k][r][c] = R[par][r][0] * A[0][c] + R[par][r][1] * A[1][c] +
                             R[par][r][2] * A[2][c];
            }
        }
    }
    double(*Rk)[3] = R[body];
    double rc[3], Iw[3], wk[3];
    for (int i = 0; i < 3; ++i) {
        rc[i] = o[body][i] + Rk[i][0] * t->com[0] + Rk[i][1] * t->com[1] + Rk[i][2] * t->com[2];
        p[i] = t->mass * v[i];
        wk[i] = Rk[0][i] * w[0] + Rk[1][i] * w[1] + Rk[2][i] * w[2];
    }
    for (int i = 0; i < 3; ++i) {
        Iw[i] = t->inertia[i][0] * wk[0] + t->inertia[i][1] * wk[1] + t->inertia[i][2] * wk[2];
    }
    for (int i = 0; i < 3; ++i) {
        h[i] = Rk[i][0] * Iw[0] + Rk[i][1] * Iw[1] + Rk[i][2] * Iw[2];
    }
    h[0] += rc[1] * p[2] - rc[2] * p[1];
    h[1] += rc[2] * p[0] - rc[0] * p[2];
    h[2] += rc[0] * p[1] - rc[1] * p[0];
}

/* Capture and release on every body of random trees with prismatic joints: the combined
 * momentum is conserved, both forms, both rate methods. */
static void capture_and_release_on_any_body_of_a_tree(void)
{
    tu_rng r = {909};
    double worst = 0.0;
    for (int trial = 0; trial < 24; ++trial) {
        const int n = 2 + (int)(tu_next(&r) % (MSD_MAX_LINKS - 1));
        msd_body base;
        msd_link links[MSD_MAX_LINKS];
        int parent[MSD_MAX_LINKS];
        double th[MSD_MAX_LINKS];
        tu_random_model(&r, n, TU_AXES_MIXED, &base, links);
        for (int k = 1; k <= n; ++k) {
            parent[k - 1] = (int)(tu_next(&r) % (unsigned)k);
            links[k - 1].type = (tu_next(&r) % 3) == 0 ? MSD_JOINT_PRISMATIC : MSD_JOINT_REVOLUTE;
            th[k - 1] = tu_uniform(&r, -0.8, 0.8);
        }
        static msd_model m;
        CHECK_STATUS(msd_model_build_tree(&m, &base, links, parent, n), MSD_OK);
        CHECK_STATUS(msd_model_set_form(&m, (msd_form)(trial % 2)), MSD_OK);
        CHECK_STATUS(msd_model_set_rates_method(&m, trial % 4 < 2 ? MSD_RATES_CHOLESKY
                                                                  : MSD_RATES_ARTICULATED),
                     MSD_OK);
        const double pos[3] = {7.0e6, -50, 20}, q[4] = {0.9, 0.1, -0.3, 0.3};
        msd_rates v;
        tu_random_rates(&r, n, 0.05, &v);
        msd_state s;
        CHECK_STATUS(msd_state_set(&m, pos, q, th, &v, 0.0, &s), MSD_OK);
        const int body = (int)(tu_next(&r) % (unsigned)(n + 1));
        msd_body t;
        memset(&t, 0, sizeof(t));
        t.mass = 40.0;
        t.com[1] = 0.3;
        tu_random_inertia(&r, 40.0, t.inertia);
        const double vt[3] = {0.05, -0.02, 0.01}, wt[3] = {0.0, 0.07, 0.01};
        double p0[3], h0[3], pt[3], ht[3], p1[3], h1[3];
        total(&m, &s, p0, h0);
        target_momentum_tree(&m, &s, body, &t, vt, wt, pt, ht);
        const msd_body before = body == 0 ? m.base : m.link[body - 1].body;
        CHECK_STATUS(msd_capture(&m, &s, body, &t, vt, wt), MSD_OK);
        for (int k = 1; k <= n; ++k) {
            CHECK(m.parent[k] == parent[k - 1]);
        }
        total(&m, &s, p1, h1);
        double err = 0.0;
        for (int i = 0; i < 3; ++i) {
            err = fmax(err, fabs(p1[i] - (p0[i] + pt[i])) / fmax(1.0, fabs(p0[i] + pt[i])));
            err = fmax(err, fabs(h1[i] - (h0[i] + ht[i])) / fmax(1.0, fabs(h0[i] + ht[i])));
        }
        /* the release of the same target gives it back */
        double vr[3], wr[3], pr[3], hr[3], p2[3], h2[3];
        msd_body tt = t;
        CHECK_STATUS(msd_release(&m, &s, body, &before, &tt, vr, wr), MSD_OK);
        total(&m, &s, p2, h2);
        target_momentum_tree(&m, &s, body, &t, vr, wr, pr, hr);
        for (int i = 0; i < 3; ++i) {
            err = fmax(err, fabs(p2[i] + pr[i] - p1[i]) / fmax(1.0, fabs(p1[i])));
            err = fmax(err, fabs(h2[i] + hr[i] - h1[i]) / fmax(1.0, fabs(h1[i])));
        }
        CHECK_MSG(err < 1e-11, "trial %d body %d: momentum error %.3g", trial, body, err);
        worst = fmax(worst, err);
    }
    printf("  capture and release on trees: worst combined momentum error %.2e relative\n", worst);
}

static void commanded_change_keeps_rates_and_free_change_keeps_momenta(void)
{
    tu_rng r = {707};
    msd_model m;
    msd_state s;
    CHECK(tu_random_system(&r, 5, TU_AXES_RANDOM, 0.2, &m, &s));
    msd_body tank = m.base;
    tank.mass *= 0.8; /* fuel used */
    msd_work w;
    msd_rates before, after;
    CHECK_STATUS(msd_rates_get(&m, &s, &w, &before), MSD_OK);
    msd_model m1 = m;
    msd_state s1 = s;
    CHECK_STATUS(msd_change_body(&m1, &s1, 0, &tank, MSD_CHANGE_KEEP_RATES), MSD_OK);
    CHECK_STATUS(msd_rates_get(&m1, &s1, &w, &after), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK_CLOSE(after.w_base[i], before.w_base[i], 1e-12, 1e-3);
        CHECK_CLOSE(after.v_base[i], before.v_base[i], 1e-12, 1e-3);
    }
    CHECK_CLOSE(m1.base.mass, tank.mass, 1e-15, 1.0);
    msd_model m2 = m;
    msd_state s2 = s;
    CHECK_STATUS(msd_change_body(&m2, &s2, 0, &tank, MSD_CHANGE_KEEP_MOMENTA), MSD_OK);
    for (int i = 0; i < 3; ++i) {
        CHECK(s2.P0[i] == s.P0[i] && s2.H0[i] == s.H0[i]);
    }
    /* bad input leaves everything alone */
    const msd_model mb = m;
    const msd_state sb = s;
    msd_body bad = tank;
    bad.mass = -1.0;
    CHECK_STATUS(msd_change_body(&m, &s, 0, &bad, MSD_CHANGE_KEEP_RATES), MSD_ERR_MASS);
    CHECK_STATUS(msd_change_body(&m, &s, 9, &tank, MSD_CHANGE_KEEP_RATES), MSD_ERR_LINK_COUNT);
    CHECK_STATUS(msd_change_body(&m, &s, 0, &tank, (msd_change_mode)5), MSD_ERR_OPTION);
    const double nanv[3] = {NAN, 0, 0}, zero[3] = {0, 0, 0};
    CHECK_STATUS(msd_capture(&m, &s, 1, &tank, nanv, zero), MSD_ERR_NONFINITE);
    CHECK_STATUS(msd_capture(&m, &s, 1, NULL, zero, zero), MSD_ERR_NULL);
    CHECK(memcmp(&mb, &m, sizeof(m)) == 0 && memcmp(&sb, &s, sizeof(s)) == 0);
}

/* remaining = body - part, computed here (masses, first moments, second moments about O_k) */
static void split(const msd_body *b, const msd_body *part, msd_body *rem)
{
    *rem = *b;
    rem->mass = b->mass - part->mass;
    double Jb[3][3], Jp[3][3];
    for (int i = 0; i < 3; ++i) {
        rem->com[i] = (b->mass * b->com[i] - part->mass * part->com[i]) / rem->mass;
    }
    const msd_body *bp[2] = {b, part};
    double(*J[2])[3] = {Jb, Jp};
    for (int p = 0; p < 2; ++p) {
        const double *c = bp[p]->com;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
                J[p][i][j] =
                    bp[p]->inertia[i][j] + bp[p]->mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
            }
        }
    }
    const double *c = rem->com, cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            rem->inertia[i][j] =
                Jb[i][j] - Jp[i][j] - rem->mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            const double avg = 0.5 * (rem->inertia[i][j] + rem->inertia[j][i]);
            rem->inertia[i][j] = rem->inertia[j][i] = avg;
        }
    }
}

/* msd_release and msd_capture validate their bodies as msd_model_build does, and a release
 * must split the body (remaining + part = body): a part heavier than the body, of mass -1, 0
 * or 1e308, or with a non-positive-definite inertia, and a target of mass -1 or 0, are errors
 * that leave the model, the state and the outputs untouched. In both forms, at the base and at
 * the end link. */
static void release_and_capture_reject_bodies_that_are_not_and_do_not_split(void)
{
    tu_rng r = {808};
    for (int form = 0; form < 2; ++form) {
        for (int body = 0; body <= 7; body += 7) {
            msd_body base;
            msd_link links[7];
            tu_random_model(&r, 7, TU_AXES_RANDOM, &base, links);
            static msd_model m;
            CHECK_STATUS(msd_model_build(&m, &base, links, 7), MSD_OK);
            CHECK_STATUS(msd_model_set_form(&m, (msd_form)form), MSD_OK);
            msd_rates v;
            tu_random_rates(&r, 7, 0.05, &v);
            const double pos[3] = {1, 2, 3}, q[4] = {1, 0, 0, 0};
            msd_state s;
            CHECK_STATUS(msd_state_set(&m, pos, q, NULL, &v, 0.0, &s), MSD_OK);
            const msd_body *own = body == 0 ? &m.base : &m.link[body - 1].body;
            msd_body part, rem;
            memset(&part, 0, sizeof(part));
            part.mass = 0.25 * own->mass;
            /* near the body's centre of mass, with a scaled copy of its inertia: a real split */
            memcpy(part.com, own->com, sizeof(part.com));
            part.com[0] += 0.01;
            part.com[2] -= 0.005;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    part.inertia[i][j] = 0.05 * own->inertia[i][j];
                }
            }
            split(own, &part, &rem);

            static msd_model m0;
            m0 = m;
            const msd_state s0 = s;
            double vo[3] = {7, 7, 7}, wo[3] = {7, 7, 7};
            const double v0[3] = {0.1, 0, 0}, w0[3] = {0, 0.01, 0};
            /* each bad case on its own: status, then everything compared with the bytes before */
            msd_body x;
#define REJECT(call, want)                                                                         \
    do {                                                                                           \
        CHECK_STATUS(call, want);                                                                  \
        CHECK(memcmp(&m0, &m, sizeof(m)) == 0 && memcmp(&s0, &s, sizeof(s)) == 0);                \
        CHECK(vo[0] == 7 && vo[1] == 7 && vo[2] == 7 && wo[0] == 7 && wo[1] == 7 && wo[2] == 7);   \
    } while (0)
            x = part;
            x.mass = -1.0;
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_MASS);
            x.mass = 0.0;
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_MASS);
            x.mass = 1e308;
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_MASS);
            x.mass = 1.5 * own->mass; /* heavier than the body: would create mass */
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_MASS);
            x = part;
            x.inertia[2][2] = -x.inertia[2][2]; /* not positive definite */
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_INERTIA);
            x = rem;
            x.mass = -rem.mass; /* a remaining body of negative mass (the masses still sum) */
            REJECT(msd_release(&m, &s, body, &x, &part, vo, wo), MSD_ERR_MASS);
            x = part;
            x.com[1] += 0.01; /* the first moments do not sum */
            REJECT(msd_release(&m, &s, body, &rem, &x, vo, wo), MSD_ERR_INERTIA);
            x = part;
            x.mass = -1.0;
            REJECT(msd_capture(&m, &s, body, &x, v0, w0), MSD_ERR_MASS);
            x.mass = 0.0;
            REJECT(msd_capture(&m, &s, body, &x, v0, w0), MSD_ERR_MASS);
#undef REJECT
            /* the split made here is accepted, and body k becomes remaining exactly */
            CHECK_STATUS(msd_release(&m, &s, body, &rem, &part, vo, wo), MSD_OK);
            const msd_body *now = body == 0 ? &m.base : &m.link[body - 1].body;
            CHECK(now->mass == rem.mass);
            CHECK(memcmp(now->inertia, rem.inertia, sizeof(rem.inertia)) == 0);
            CHECK_CLOSE(msd_model_mass(&m), msd_model_mass(&m0) - part.mass, 1e-15, 1.0);
        }
    }
}

int main(void)
{
    RUN(capture_and_release_on_any_body_of_a_tree);
    RUN(capture_conserves_combined_momentum);
    RUN(commanded_change_keeps_rates_and_free_change_keeps_momenta);
    RUN(release_and_capture_reject_bodies_that_are_not_and_do_not_split);
    return TU_RESULT();
}
