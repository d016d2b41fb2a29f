/* frames.c - the internal joint frames, chosen once per model (msd.h, msd_model): frame k'
 * is fixed in link k, has its origin at joint k and its z axis along the joint axis, and the
 * fixed part of each joint rotation is reduced to Rz(gamma) Rx(alpha) with gamma = 0 for the
 * first child of every link (the left-over z turn of a joint is absorbed by its parent's
 * angle offset: Rz(theta) Rz(g) = Rz(theta + g)); the base's children and the further
 * children of a link keep their gamma. This is the Denavit-Hartenberg normal form of the
 * rotations (the offsets b stay general vectors). A prismatic joint's rotation is constant,
 * Rz(gamma) Rx(alpha) Rz(offset), and its link slides along z' of its frame: along
 * slide_int = Rz(gamma) Rx(alpha) e_z in the parent's frame. */
#include "msd_internal.h"

#include <string.h>

/* Snapping: a turn whose cosine or sine is within MSD_SNAP_TOL (a few ulp) of 0 is made exact,
 * so that angles of 0, +-90 and 180 deg that are such turns to the last digits of a double
 * (pi/2 in double has cos 6.1e-17) take the exact-turn paths; the largest change made is kept
 * in model->frame_snap (msd.h, READING A MODEL). A CAD angle such as 1.5707963 (cos 2.7e-8) is
 * a general turn, simulated as given. */
static void m3_identity(msd_mat3 *R)
{
    memset(R, 0, sizeof(*R));
    R->m[0][0] = R->m[1][1] = R->m[2][2] = 1.0;
}

/* Rotation about coordinate axis i by (c, s), as a matrix. */
static void axis_matrix(int i, double c, double s, msd_mat3 *R)
{
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    memset(R, 0, sizeof(*R));
    R->m[i][i] = 1.0;
    R->m[i1][i1] = c;
    R->m[i2][i2] = c;
    R->m[i2][i1] = s;
    R->m[i1][i2] = -s;
}

/* A plane turn as its cosine and sine (no angle: a turn given exactly stays exact). */
typedef struct turn_cs {
    double c, s;
} turn_cs;

/* The turn of the direction (x, y), normalised; (1, 0) for the zero vector. Tiny directions
 * (entries of size sin(alpha) for all but exactly parallel axes, down to subnormals) are first
 * scaled by a power of two (exact), so that the length and the quotients keep every bit the
 * entries have: a subnormal length would make (c, s) far from unit. */
static turn_cs turn_of(double y, double x)
{
    const double big = fmax(fabs(x), fabs(y));
    if (big > 0.0 && big < 0x1p-900) {
        int e;
        (void)frexp(big, &e);
        x = ldexp(x, -e);
        y = ldexp(y, -e);
    }
    const double r = hypot(x, y);
    const turn_cs t = {r > 0.0 ? x / r : 1.0, r > 0.0 ? y / r : 0.0};
    return t;
}

/* The turn a - b (angle difference by the angle sums). */
static turn_cs turn_minus(turn_cs a, turn_cs b)
{
    const turn_cs t = {a.c * b.c + a.s * b.s, a.s * b.c - a.c * b.s};
    return t;
}

static turn_cs turn_inverse(turn_cs a)
{
    const turn_cs t = {a.c, -a.s};
    return t;
}

/* A turn (an exact permutation where its cosine or sine is within MSD_SNAP_TOL of 0: the
 * other is then +-1 exactly; otherwise as given, a rotation to an ulp); *moved is raised to
 * the change snapping made. */
static msd_turn make_turn(turn_cs g, double *moved)
{
    msd_turn t;
    memset(&t, 0, sizeof(t));
    t.c = fabs(g.c) <= MSD_SNAP_TOL ? 0.0 : g.c;
    t.s = fabs(g.s) <= MSD_SNAP_TOL ? 0.0 : g.s;
    if (t.c == 0.0) {
        t.s = t.s > 0.0 ? 1.0 : -1.0;
        t.kind = t.s > 0.0 ? MSD_TURN_90 : MSD_TURN_M90;
    } else if (t.s == 0.0) {
        t.c = t.c > 0.0 ? 1.0 : -1.0;
        t.kind = t.c > 0.0 ? MSD_TURN_0 : MSD_TURN_180;
    } else {
        t.kind = MSD_TURN_GENERAL;
    }
    *moved = fmax(*moved, fmax(fabs(t.c - g.c), fabs(t.s - g.s)));
    t.c2 = t.c * t.c - t.s * t.s;
    t.s2 = 2.0 * t.c * t.s;
    return t;
}

static void turn_matrix(int axis, const msd_turn *t, msd_mat3 *R)
{
    axis_matrix(axis, t->c, t->s, R);
}

/* A rotation U with U e_z = a (a unit): exact for coordinate axes. */
static void frame_with_z(const double a[3], msd_mat3 *U)
{
    if (a[0] == 0.0 && a[1] == 0.0) {
        m3_identity(U);
        if (a[2] < 0.0) { /* Rx(180): y -> -y, z -> -z */
            U->m[1][1] = -1.0;
            U->m[2][2] = -1.0;
        }
        return;
    }
    /* x' perpendicular to a, from the coordinate axis least aligned with it */
    int e = 0;
    for (int i = 1; i < 3; ++i) {
        if (fabs(a[i]) < fabs(a[e])) {
            e = i;
        }
    }
    double ex[3] = {0.0, 0.0, 0.0}, x[3], y[3];
    ex[e] = 1.0;
    const double d = ex[0] * a[0] + ex[1] * a[1] + ex[2] * a[2];
    for (int i = 0; i < 3; ++i) {
        x[i] = ex[i] - d * a[i];
    }
    const double nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int i = 0; i < 3; ++i) {
        x[i] /= nx;
    }
    y[0] = a[1] * x[2] - a[2] * x[1];
    y[1] = a[2] * x[0] - a[0] * x[2];
    y[2] = a[0] * x[1] - a[1] * x[0];
    for (int i = 0; i < 3; ++i) {
        U->m[i][0] = x[i];
        U->m[i][1] = y[i];
        U->m[i][2] = a[i];
    }
}

/* D = Rz(g1) Rx(alpha) Rz(g2), alpha in [0, pi]: D e_z = (s_a sin g1, -s_a cos g1, c_a),
 * e_z^T D = (s_a sin g2, s_a cos g2, c_a), and the in-plane block gives the sum and the
 * difference: D00 + D11 = (1 + c_a) cos(g1 + g2), D10 - D01 = (1 + c_a) sin(g1 + g2),
 * D00 - D11 = (1 - c_a) cos(g1 - g2), D10 + D01 = (1 - c_a) sin(g1 - g2).
 * Near parallel axes (s_a small) g1 and g2 are each determined only to u / s_a, their sum
 * (c_a > 0) or difference (c_a < 0) to u: g1 is taken from the small entries and g2 from the
 * well-determined sum or difference (as cosines and sines throughout, no angles), so an error
 * e in g1 tilts the rebuilt axis by s_a e = u and the rebuilt D is within a few ulp of D at
 * every alpha (docs/equations.md, "Internal frames"). */
static void decompose_zxz(const msd_mat3 *D, turn_cs *g1, turn_cs *alpha, turn_cs *g2)
{
    const double ca = D->m[2][2];
    const double sa = hypot(D->m[0][2], D->m[1][2]);
    *alpha = turn_of(sa, ca);
    /* g1 + g2 (c_a >= 0) or g1 - g2: all of the z turn when the axes are parallel (s_a = 0) */
    const turn_cs in_plane = ca >= 0.0
                                 ? turn_of(D->m[1][0] - D->m[0][1], D->m[0][0] + D->m[1][1])
                                 : turn_of(D->m[1][0] + D->m[0][1], D->m[0][0] - D->m[1][1]);
    *g1 = sa > 0.0 ? turn_of(D->m[0][2], -D->m[1][2]) : in_plane;
    *g2 = ca >= 0.0 ? turn_minus(in_plane, *g1) : turn_minus(*g1, in_plane);
}

/* The constants of body k in its internal frame (U_k fixed): c_int, j_int, b_int (in the
 * parent's frame), a slide's direction and turn. */
static void internal_constants(msd_model *m, int k)
{
    const msd_mat3 *U = &m->U[k];
    int identity = 1;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            identity &= U->m[i][j] == (i == j ? 1.0 : 0.0);
        }
    }
    m->U_identity[k] = identity;
    const msd_body *b = k == 0 ? &m->base : &m->link[k - 1].body;
    const double *r = b->com;
    const double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    double c[3];
    msd_mat3 j, t;
    for (int i = 0; i < 3; ++i) {
        c[i] = b->mass * r[i];
        for (int q = 0; q < 3; ++q) {
            /* parallel axis: j = I - m r^ r^ = I + m ((r.r) 1 - r r^T) */
            j.m[i][q] = b->inertia[i][q] + b->mass * ((i == q ? rr : 0.0) - r[i] * r[q]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        m->c_int[k][i] = U->m[0][i] * c[0] + U->m[1][i] * c[1] + U->m[2][i] * c[2];
    }
    m3t_mul(&t, U, &j);
    m3_mul(&m->j_int[k], &t, U); /* U^T j U */
    for (int i = 0; i < 3; ++i) { /* exact symmetry */
        for (int q = i + 1; q < 3; ++q) {
            const double avg = 0.5 * (m->j_int[k].m[i][q] + m->j_int[k].m[q][i]);
            m->j_int[k].m[i][q] = avg;
            m->j_int[k].m[q][i] = avg;
        }
    }
    if (k >= 1 && k <= MSD_MAX_LINKS) {
        const double *bk = m->link[k - 1].b;
        const msd_mat3 *Up = &m->U[m->parent[k]];
        for (int i = 0; i < 3; ++i) {
            m->b_int[k][i] = Up->m[0][i] * bk[0] + Up->m[1][i] * bk[1] + Up->m[2][i] * bk[2];
        }
        /* slide direction of a prismatic joint: A'_k e_z = Rz(gamma) Rx(alpha) e_z */
        const msd_turn *ta = &m->turn_alpha[k], *tg = &m->turn_gamma[k];
        const double e[3] = {0.0, -ta->s, ta->c};
        v3_zero(m->slide_int[k]);
        if (m->type[k] == MSD_JOINT_PRISMATIC) {
            m->slide_int[k][0] = tg->c * e[0] - tg->s * e[1];
            m->slide_int[k][1] = tg->s * e[0] + tg->c * e[1];
            m->slide_int[k][2] = e[2];
        }
    }
}

void msd_build_frames(msd_model *m)
{
    const int n = m->n;
    int absorbed[MSD_MAX_LINKS + 1] = {0}; /* 1: link k's z turn has absorbed a child's */
    double moved = 0.0;
    const turn_cs none = {1.0, 0.0};
    m3_identity(&m->U[0]);
    m->turn_gamma[0] = make_turn(none, &moved);
    m->turn_alpha[0] = make_turn(none, &moved);
    for (int k = 0; k <= n; ++k) {
        m->turn_offset[k] = make_turn(none, &moved);
    }
    for (int k = 1; k <= n; ++k) {
        msd_mat3 U0, D, t;
        frame_with_z(m->axis[k], &U0);
        const int p = m->parent[k];
        m3t_mul(&t, &m->U[p], &m->R_fixed[k]);
        m3_mul(&D, &t, &U0); /* D = U_p^T R_k U0 */
        turn_cs g1, alpha, g2;
        decompose_zxz(&D, &g1, &alpha, &g2);
        msd_mat3 Rz2;
        const msd_turn tz2 = make_turn(turn_inverse(g2), &moved);
        turn_matrix(2, &tz2, &Rz2);
        m3_mul(&m->U[k], &U0, &Rz2); /* U_k = U0 Rz(-g2) */
        m->turn_alpha[k] = make_turn(alpha, &moved);
        if (p == 0 || absorbed[p]) {
            m->turn_gamma[k] = make_turn(g1, &moved); /* the base frame is the user's: keep it */
        } else {
            /* absorb Rz(g1) into joint p: frame p' turns by g1 about its z axis, and joint p's
             * rotation by the same turn (its cosine and sine, combined with theta_p's by the
             * angle sums: the sum theta_p + g1 is never rounded) */
            const msd_turn tz1 = make_turn(g1, &moved);
            msd_mat3 Rz1;
            turn_matrix(2, &tz1, &Rz1);
            m3_mul(&m->U[p], &m->U[p], &Rz1);
            m->turn_offset[p] = tz1;
            m->turn_gamma[k] = make_turn(none, &moved);
            absorbed[p] = 1;
        }
    }
    m->frame_snap = moved;
    /* constants in the internal frames */
    for (int k = 0; k <= n; ++k) {
        internal_constants(m, k);
    }
}
