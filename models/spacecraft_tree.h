/* spacecraft_tree.h - what the tree examples share (examples/spacecraft_arrays_arm.c,
 * examples/two_arm_manipulator.c): bodies of simple shapes, a 7-joint arm and a 6-joint grapple
 * arm appended to a tree at any body, rotation helpers, and the angular momentum of a system
 * summed over its bodies from their motion (msd_point_pose, msd_work_body_velocity), which does
 * not read the momentum states.
 *
 * THE 7-JOINT ARM (the arm of models/free_floating_7dof.urdf): joint axes z, y, z, y, z, y, z of
 * the link frames; every link extends along its own z axis to the next joint (0.3, 0.3, 0.7,
 * 0.3, 0.7, 0.2 m; reach 2.65 m with the 0.15 m end effector), uniform cylinders, 66 kg.
 * THE GRAPPLE ARM (the first six joints of models/grapple_13.urdf): axes z, y, x, x, x, y, two
 * 5.6 m booms, 1040 kg, and its 80 kg tool plate merged into the last link. */
#ifndef MSD_SPACECRAFT_TREE_H
#define MSD_SPACECRAFT_TREE_H

#include "example_util.h"
#include "msd_kinematics.h"

#include <string.h>

#define ST_ARM_JOINTS 7
#define ST_GRAPPLE_JOINTS 6
/* the end effector of the 7-joint arm: 0.15 m beyond link 7's origin along its z axis */
static const double st_arm_tip[3] = {0.0, 0.0, 0.15};

/* Diagonal inertia. */
static inline void st_diag(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

/* A body with its centre of mass on the frame's z axis at z and inertia diag(ixy, ixy, iz). */
static inline void st_axial_body(msd_body *b, double mass, double z, double ixy, double iz)
{
    memset(b, 0, sizeof(*b));
    b->mass = mass;
    b->com[2] = z;
    st_diag(b->inertia, ixy, ixy, iz);
}

/* Quaternion (scalar first) of a rotation by angle about a unit axis. */
static inline void st_quat_axis_angle(const double axis[3], double angle, double q[4])
{
    const double s = sin(0.5 * angle);
    q[0] = cos(0.5 * angle);
    q[1] = s * axis[0];
    q[2] = s * axis[1];
    q[3] = s * axis[2];
}

/* Quaternion (scalar first) of a rotation matrix (Shepperd: the largest of the four first). */
static inline void st_quat_from_matrix(double R[3][3], double q[4])
{
    const double tr = R[0][0] + R[1][1] + R[2][2];
    if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[2][1] - R[1][2]) / s;
        q[2] = (R[0][2] - R[2][0]) / s;
        q[3] = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[0][1] + R[1][0]) / s;
        q[3] = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] >= R[2][2]) {
        const double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / s;
        q[1] = (R[0][1] + R[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[1][2] + R[2][1]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        q[0] = (R[1][0] - R[0][1]) / s;
        q[1] = (R[0][2] + R[2][0]) / s;
        q[2] = (R[1][2] + R[2][1]) / s;
        q[3] = 0.25 * s;
    }
}

static inline void st_cross(const double a[3], const double b[3], double c[3])
{
    const double c0 = a[1] * b[2] - a[2] * b[1];
    const double c1 = a[2] * b[0] - a[0] * b[2];
    const double c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
}

static inline double st_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double st_norm(const double a[3])
{
    return sqrt(st_dot(a, a));
}

/* Appends one link at index n with the given parent body, joint location b (parent frame),
 * fixed rotation q, joint axis (link frame) and body; returns n + 1. */
static inline int st_add_link(msd_link *links, int *parent, int n, int parent_body,
                              const double b[3], const double q[4], const double axis[3],
                              const msd_body *body)
{
    msd_link *l = &links[n];
    memset(l, 0, sizeof(*l));
    l->body = *body;
    memcpy(l->b, b, sizeof(l->b));
    memcpy(l->q, q, sizeof(l->q));
    memcpy(l->axis, axis, sizeof(l->axis));
    l->type = MSD_JOINT_REVOLUTE;
    parent[n] = parent_body;
    return n + 1;
}

/* Appends the 7-joint arm on body mount (joint 1 at b, its frame turned by q from the mount's)
 * at link index n (body n + 1); returns the new number of links. No joint dampers: a damper
 * would hold the wrist, whose axial inertia (0.005 kg m^2) scales msd_control's torque, against
 * the law (a 1 N m s/rad damper lets it follow at 1e-4 rad/s). */
static inline int st_add_arm7(msd_link *links, int *parent, int n, int mount, const double b[3],
                              const double q[4])
{
    static const double len[ST_ARM_JOINTS] = {0.3, 0.3, 0.7, 0.3, 0.7, 0.2, 0.15};
    static const double mass[ST_ARM_JOINTS] = {12, 10, 15, 8, 12, 5, 4};
    static const double ixy[ST_ARM_JOINTS] = {0.1092, 0.091, 0.630875, 0.0698, 0.5008, 0.0197917,
                                              0.01};
    static const double iz[ST_ARM_JOINTS] = {0.0384, 0.032, 0.03675, 0.0196, 0.0216, 0.00625,
                                             0.005};
    const double id[4] = {1, 0, 0, 0}, z[3] = {0, 0, 1}, y[3] = {0, 1, 0};
    for (int j = 0; j < ST_ARM_JOINTS; ++j) {
        msd_body body;
        st_axial_body(&body, mass[j], 0.5 * len[j], ixy[j], iz[j]);
        const double bj[3] = {0.0, 0.0, j == 0 ? 0.0 : len[j - 1]};
        const int p = j == 0 ? mount : n; /* body n is the previous link (index n - 1) */
        n = st_add_link(links, parent, n, p, j == 0 ? b : bj, j == 0 ? q : id,
                        j % 2 == 0 ? z : y, &body);
    }
    return n;
}

/* Appends the 6-joint grapple arm of grapple_13.urdf on body mount (joint 1 at b, frame turned
 * by q) at link index n; returns the new number of links. The last link holds the tool plate
 * (80 kg at 0.75 m, merged: 190 kg, centre of mass at 0.5526 m). */
static inline int st_add_grapple6(msd_link *links, int *parent, int n, int mount,
                                  const double b[3], const double q[4])
{
    static const double len[ST_GRAPPLE_JOINTS] = {0.6, 0.6, 5.6, 5.6, 0.6, 0.6};
    static const double mass[ST_GRAPPLE_JOINTS] = {120, 120, 300, 280, 110, 110};
    static const double ixy[ST_GRAPPLE_JOINTS] = {5.475, 5.475, 790, 737.333, 5.01875, 5.01875};
    static const double iz[ST_GRAPPLE_JOINTS] = {3.75, 3.75, 12, 11.2, 3.4375, 3.4375};
    static const double axis[ST_GRAPPLE_JOINTS][3] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0},
                                                      {1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const double id[4] = {1, 0, 0, 0};
    for (int j = 0; j < ST_GRAPPLE_JOINTS; ++j) {
        msd_body body;
        st_axial_body(&body, mass[j], 0.5 * len[j], ixy[j], iz[j]);
        if (j == ST_GRAPPLE_JOINTS - 1) {
            /* merge the tool plate (80 kg, 0.15 m beyond the link's end, ixy 3.8, iz 6.4) */
            const double m1 = mass[j], z1 = 0.3, m2 = 80.0, z2 = 0.75, m = m1 + m2;
            const double zc = (m1 * z1 + m2 * z2) / m;
            const double ixy_c =
                ixy[j] + m1 * (z1 - zc) * (z1 - zc) + 3.8 + m2 * (z2 - zc) * (z2 - zc);
            st_axial_body(&body, m, zc, ixy_c, iz[j] + 6.4);
        }
        const double bj[3] = {0.0, 0.0, j == 0 ? 0.0 : len[j - 1]};
        n = st_add_link(links, parent, n, j == 0 ? mount : n, j == 0 ? b : bj, j == 0 ? q : id,
                        axis[j], &body);
    }
    return n;
}

/* Angular momentum about the inertial origin (inertial components, N m s) summed over the
 * bodies from their motion: sum_k m_k r_k x v_k + R_k I_k R_k^T w_k, with r_k the position of
 * body k's centre of mass (msd_point_pose) and v_k, w_k its velocity and angular velocity
 * (msd_work_body_velocity after an evaluation in work, a scratch workspace). It reads the
 * state's positions and the velocities msd recovers from the momenta, not the momentum states:
 * a wrong mass matrix, wrong rates or wrong outward velocities would show here. */
static inline void st_momentum_of_bodies(const msd_model *m, const msd_state *s, msd_work *work,
                                         double L[3])
{
    msd_state deriv; /* not read */
    example_check(msd_derivatives(m, s, NULL, work, &deriv), "evaluation", s->t);
    L[0] = L[1] = L[2] = 0.0;
    for (int k = 0; k <= m->n; ++k) {
        const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
        if (b->mass == 0.0) {
            continue; /* a gimbal's inner frame */
        }
        double r[3], R[3][3], v[3], w[3], wc[3], vc[3], Iw[3], h[3];
        example_check(msd_point_pose(m, s, k, b->com, r, R), "pose", s->t);
        example_check(msd_work_body_velocity(m, work, k, w, v), "velocity", s->t);
        st_cross(w, b->com, wc); /* body frame: v_c = v_O + w x c */
        for (int i = 0; i < 3; ++i) {
            vc[i] = v[i] + wc[i];
            Iw[i] = b->inertia[i][0] * w[0] + b->inertia[i][1] * w[1] + b->inertia[i][2] * w[2];
        }
        double vi[3];
        for (int i = 0; i < 3; ++i) {
            vi[i] = R[i][0] * vc[0] + R[i][1] * vc[1] + R[i][2] * vc[2];
        }
        st_cross(r, vi, h);
        for (int i = 0; i < 3; ++i) {
            L[i] += b->mass * h[i] + R[i][0] * Iw[0] + R[i][1] * Iw[1] + R[i][2] * Iw[2];
        }
    }
}

#endif /* MSD_SPACECRAFT_TREE_H */
