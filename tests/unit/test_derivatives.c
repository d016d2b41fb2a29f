/* test_derivatives.c - the derivatives room (src/derivatives.c): the state derivative of a
 * free rigid body is Euler's (dH/dt = H x w in the body frame, dP/dt = P x w, the attitude
 * kinematics dq/dt = q (0, w) / 2, dr/dt = R(q) v), and a link on a base too heavy to move
 * is a pendulum: dHa/dt = u - k (theta - theta0) - c thetadot + (moment of the weight about
 * the joint), dtheta/dt = Ha / (I_zz + m l^2), dP0/dt = the weight. */
#include "test_chains.h"

static msd_work work;

static void free_rigid_body_follows_eulers_equations(void)
{
    tu_rng r = {70};
    for (int t = 0; t < 40; ++t) {
        msd_body b;
        memset(&b, 0, sizeof(b));
        tu_random_body(&r, 1.0, 100.0, &b);
        b.com[0] = b.com[1] = b.com[2] = 0.0;
        msd_model m;
        CHECK_STATUS(msd_model_build(&m, &b, NULL, 0), MSD_OK);
        double q[4], pos[3], R[3][3];
        tu_random_quat(&r, q);
        for (int i = 0; i < 3; ++i) {
            pos[i] = tu_uniform(&r, -100.0, 100.0);
        }
        msd_rates v;
        tu_random_rates(&r, 0, 2.0, &v);
        msd_state s, d;
        CHECK_STATUS(msd_state_set(&m, pos, q, NULL, &v, 0.0, &s), MSD_OK);
        CHECK_STATUS(msd_derivatives(&m, &s, NULL, &work, &d), MSD_OK);
        const double *w = v.w_base;
        double P[3], H[3], dP[3], dH[3], dr[3];
        for (int i = 0; i < 3; ++i) {
            P[i] = b.mass * v.v_base[i];
        }
        mat_vec(b.inertia, w, H);
        cross(P, w, dP);
        cross(H, w, dH);
        quat_by_rodrigues(s.q_base, R);
        mat_vec(R, v.v_base, dr);
        const double dq[4] = {0.5 * (-s.q_base[1] * w[0] - s.q_base[2] * w[1] - s.q_base[3] * w[2]),
                              0.5 * (s.q_base[0] * w[0] + s.q_base[2] * w[2] - s.q_base[3] * w[1]),
                              0.5 * (s.q_base[0] * w[1] + s.q_base[3] * w[0] - s.q_base[1] * w[2]),
                              0.5 * (s.q_base[0] * w[2] + s.q_base[1] * w[1] - s.q_base[2] * w[0])};
        const double sp = norm(P) * norm(w) + 1e-300, sh = norm(H) * norm(w) + 1e-300;
        for (int i = 0; i < 3; ++i) {
            CHECK_CLOSE(d.P0[i], dP[i], 1e-13, sp);
            CHECK_CLOSE(d.H0[i], dH[i], 1e-13, sh);
            CHECK_CLOSE(d.r_inertial[i], dr[i], 1e-14, norm(v.v_base));
        }
        for (int i = 0; i < 4; ++i) {
            CHECK_CLOSE(d.q_base[i], dq[i], 1e-14, norm(w));
        }
    }
}

/* A base of 1e15 kg (at rest: it stays an inertial frame to 1e-15) and one link on a z joint
 * at O_1 = (0.5, 0, 0), its centre of mass at (l, 0, 0), under its weight m g along -y (a
 * force at the centre of mass, given in the link frame: R(theta)^T (0, -m g, 0)), a motor
 * torque, a spring and a damper: the moment of the weight about the joint is -m g l cos(theta). */
static void link_on_a_fixed_base_is_a_pendulum(void)
{
    const double mass = 2.0, l = 0.7, Izz = 0.05, g = 9.81, k = 3.0, th0 = 0.2, c = 0.4;
    msd_body base;
    msd_link link;
    memset(&base, 0, sizeof(base));
    memset(&link, 0, sizeof(link));
    base.mass = 1e15;
    diag(base.inertia, 1e15, 1e15, 1e15);
    link.body.mass = mass;
    link.body.com[0] = l;
    diag(link.body.inertia, 0.03, 0.04, Izz);
    link.b[0] = 0.5;
    link.q[0] = 1.0;
    link.axis[2] = 1.0;
    link.spring_k = k;
    link.spring_theta0 = th0;
    link.damper_c = c;
    msd_model m;
    CHECK_STATUS(msd_model_build(&m, &base, &link, 1), MSD_OK);
    const double r0[3] = {0.0, 0.0, 0.0}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    for (int t = 0; t < 12; ++t) {
        const double th = -3.0 + 0.5 * t, thdot = 1.5 - 0.25 * t, u = 0.1 * t - 0.4;
        msd_rates v;
        memset(&v, 0, sizeof(v));
        v.thetadot[0] = thdot;
        msd_state s, d;
        CHECK_STATUS(msd_state_set(&m, r0, q0, &th, &v, 0.0, &s), MSD_OK);
        CHECK_CLOSE(s.Ha[0], (Izz + mass * l * l) * thdot, 1e-12, 1.0);
        msd_loads ld;
        CHECK_STATUS(msd_loads_zero(&ld), MSD_OK);
        const double pt[3] = {l, 0.0, 0.0};
        const double f[3] = {-mass * g * sin(th), -mass * g * cos(th), 0.0};
        CHECK_STATUS(msd_loads_add_force(&ld, &m, 1, pt, f), MSD_OK);
        ld.u[0] = u;
        CHECK_STATUS(msd_derivatives(&m, &s, &ld, &work, &d), MSD_OK);
        const double torque = u - k * (th - th0) - c * thdot - mass * g * l * cos(th);
        CHECK_CLOSE(d.Ha[0], torque, 1e-12, 20.0);
        CHECK_CLOSE(d.theta[0], thdot, 1e-12, 1.0);
        CHECK_CLOSE(d.P0[0], 0.0, 1e-12, 20.0);
        CHECK_CLOSE(d.P0[1], -mass * g, 1e-12, 20.0);
        CHECK(d.P0[2] == 0.0);
    }
}

int main(void)
{
    RUN(free_rigid_body_follows_eulers_equations);
    RUN(link_on_a_fixed_base_is_a_pendulum);
    return TU_RESULT();
}
