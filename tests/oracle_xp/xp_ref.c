/* xp_ref.c - the extended-precision reference of xp_ref.h (read it first). */
#include "xp_ref.h"

#include <math.h>
#include <string.h>

static void cross(const xl a[3], const xl b[3], xl c[3])
{
    const xl x = a[1] * b[2] - a[2] * b[1];
    const xl y = a[2] * b[0] - a[0] * b[2];
    const xl z = a[0] * b[1] - a[1] * b[0];
    c[0] = x;
    c[1] = y;
    c[2] = z;
}

static xl dot(const xl a[3], const xl b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* 3x3 matrices passed as their first element (row-major) */
static void matmul_(const xl *A, const xl *B, xl *C)
{
    xl T[9];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
    memcpy(C, T, sizeof(T));
}
#define matmul(A, B, C) matmul_(&(A)[0][0], &(B)[0][0], &(C)[0][0])

static void matvec_(const xl *A, const xl x[3], xl y[3])
{
    xl t[3];
    for (int i = 0; i < 3; ++i) {
        t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    }
    memcpy(y, t, sizeof(t));
}
#define matvec(A, x, y) matvec_(&(A)[0][0], x, y)

void xp_quat_matrix(const xl qin[4], xl R[3][3])
{
    const xl nq = sqrtl(qin[0] * qin[0] + qin[1] * qin[1] + qin[2] * qin[2] + qin[3] * qin[3]);
    const xl w = qin[0] / nq, x = qin[1] / nq, y = qin[2] / nq, z = qin[3] / nq;
    R[0][0] = 1 - 2 * (y * y + z * z);
    R[0][1] = 2 * (x * y - w * z);
    R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z);
    R[1][1] = 1 - 2 * (x * x + z * z);
    R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y);
    R[2][1] = 2 * (y * z + w * x);
    R[2][2] = 1 - 2 * (x * x + y * y);
}

void xp_rpy_matrix(xl roll, xl pitch, xl yaw, xl R[3][3])
{
    const xl cr = cosl(roll), sr = sinl(roll);
    const xl cp = cosl(pitch), sp = sinl(pitch);
    const xl cy = cosl(yaw), sy = sinl(yaw);
    const xl Rx[3][3] = {{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}};
    const xl Ry[3][3] = {{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}};
    const xl Rz[3][3] = {{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}};
    xl T[3][3];
    matmul(Ry, Rx, T);
    matmul(Rz, T, R);
}

void xp_axis_angle(const xl a[3], double theta, xl dtheta, xl R[3][3])
{
    /* half angles: theta / 2 of a double is exact; sin((theta + d) / 2) by the angle sum */
    const xl h = (xl)(theta * 0.5), hd = dtheta / 2;
    const xl sh0 = sinl(h), ch0 = cosl(h);
    xl sh = sh0, ch = ch0;
    if (dtheta != 0) {
        const xl sd = sinl(hd), cd = cosl(hd);
        sh = sh0 * cd + ch0 * sd;
        ch = ch0 * cd - sh0 * sd;
    }
    const xl vers = 2 * sh * sh; /* 1 - cos */
    const xl s = 2 * sh * ch;
    const xl c = 1 - vers;
    R[0][0] = c + vers * a[0] * a[0];
    R[0][1] = vers * a[0] * a[1] - s * a[2];
    R[0][2] = vers * a[0] * a[2] + s * a[1];
    R[1][0] = vers * a[1] * a[0] + s * a[2];
    R[1][1] = c + vers * a[1] * a[1];
    R[1][2] = vers * a[1] * a[2] - s * a[0];
    R[2][0] = vers * a[2] * a[0] - s * a[1];
    R[2][1] = vers * a[2] * a[1] + s * a[0];
    R[2][2] = c + vers * a[2] * a[2];
}

static void body_from_msd(const msd_body *b, xp_model *m, int k)
{
    m->mass[k] = b->mass;
    for (int i = 0; i < 3; ++i) {
        m->com[k][i] = b->com[i];
        for (int j = 0; j < 3; ++j) {
            m->inertia[k][i][j] = b->inertia[i][j];
        }
    }
}

void xp_model_from_msd(const msd_body *base, const msd_link *links, const int *parent, int n,
                       xp_model *m)
{
    memset(m, 0, sizeof(*m));
    m->n = n;
    body_from_msd(base, m, 0);
    m->parent[0] = -1;
    for (int k = 1; k <= n; ++k) {
        const msd_link *l = &links[k - 1];
        body_from_msd(&l->body, m, k);
        const xl q[4] = {l->q[0], l->q[1], l->q[2], l->q[3]};
        xp_quat_matrix(q, m->Rq[k]);
        const xl na = sqrtl((xl)l->axis[0] * l->axis[0] + (xl)l->axis[1] * l->axis[1] +
                            (xl)l->axis[2] * l->axis[2]);
        for (int i = 0; i < 3; ++i) {
            m->b[k][i] = l->b[i];
            m->axis[k][i] = l->axis[i] / na;
        }
        m->parent[k] = parent != NULL ? parent[k - 1] : k - 1;
        m->type[k] = l->type == MSD_JOINT_PRISMATIC ? 1 : 0;
        m->spring_k[k] = l->spring_k;
        m->spring_theta0[k] = l->spring_theta0;
        m->damper_c[k] = l->damper_c;
    }
}

void xp_joint_rotation(const xp_model *m, int k, double theta, xl dtheta, xl A[3][3])
{
    if (m->type[k] == 1) {
        memcpy(A, m->Rq[k], sizeof(m->Rq[k]));
        return;
    }
    xl Rt[3][3];
    xp_axis_angle(m->axis[k], theta, dtheta, Rt);
    matmul(m->Rq[k], Rt, A);
}

int xp_dof(const xp_model *m)
{
    return 6 + m->n;
}

int xp_in_subtree(const xp_model *m, int j, int k)
{
    while (k > j) {
        k = m->parent[k];
    }
    return k == j;
}

int xp_depth(const xp_model *m, int k)
{
    int d = 0;
    while (k > 0) {
        k = m->parent[k];
        ++d;
    }
    return d;
}

void xp_frames_compute(const xp_model *m, const double *theta, xl s, const xl *dir,
                       xp_frames *f)
{
    memset(f, 0, sizeof(*f));
    for (int i = 0; i < 3; ++i) {
        f->C[0][i][i] = 1;
    }
    for (int k = 1; k <= m->n; ++k) {
        const int p = m->parent[k];
        const xl d = dir != NULL ? s * dir[k - 1] : 0;
        xl A[3][3], bk[3];
        xp_joint_rotation(m, k, theta[k - 1], d, A);
        memcpy(bk, m->b[k], sizeof(bk));
        if (m->type[k] == 1) {
            xl ra[3];
            matvec(m->Rq[k], m->axis[k], ra);
            const xl x = (xl)theta[k - 1] + d;
            for (int i = 0; i < 3; ++i) {
                bk[i] += ra[i] * x;
            }
        }
        matmul(f->C[p], A, f->C[k]);
        xl cb[3];
        matvec(f->C[p], bk, cb);
        for (int i = 0; i < 3; ++i) {
            f->p[k][i] = f->p[p][i] + cb[i];
        }
    }
    for (int k = 0; k <= m->n; ++k) {
        xl cc[3];
        matvec(f->C[k], m->com[k], cc);
        for (int i = 0; i < 3; ++i) {
            f->cm[k][i] = f->p[k][i] + cc[i];
        }
        xl T[3][3];
        matmul(f->C[k], m->inertia[k], T);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                f->I[k][i][j] = T[i][0] * f->C[k][j][0] + T[i][1] * f->C[k][j][1] +
                                T[i][2] * f->C[k][j][2];
            }
        }
        if (k > 0) {
            matvec(f->C[k], m->axis[k], f->ax[k]);
        }
    }
}

/* Jacobian of body k: columns jv[c], jw[c] of v(c_k) and w_k. */
static void body_jacobian(const xp_model *m, const xp_frames *f, int k, xl jv[][3], xl jw[][3])
{
    const int dof = xp_dof(m);
    memset(jv, 0, sizeof(xl) * 3 * (size_t)dof);
    memset(jw, 0, sizeof(xl) * 3 * (size_t)dof);
    for (int i = 0; i < 3; ++i) {
        xl e[3] = {0, 0, 0};
        e[i] = 1;
        jv[i][i] = 1;
        cross(e, f->cm[k], jv[3 + i]);
        jw[3 + i][i] = 1;
    }
    for (int j = k; j > 0; j = m->parent[j]) {
        if (m->type[j] == 1) {
            memcpy(jv[5 + j], f->ax[j], sizeof(f->ax[j]));
        } else {
            xl r[3];
            for (int i = 0; i < 3; ++i) {
                r[i] = f->cm[k][i] - f->p[j][i];
            }
            cross(f->ax[j], r, jv[5 + j]);
            memcpy(jw[5 + j], f->ax[j], sizeof(f->ax[j]));
        }
    }
}

void xp_mass_matrix(const xp_model *m, const xp_frames *f, xl *M)
{
    const int dof = xp_dof(m);
    memset(M, 0, sizeof(xl) * (size_t)dof * (size_t)dof);
    xl jv[XP_MAX_DOF][3], jw[XP_MAX_DOF][3], Iw[XP_MAX_DOF][3];
    for (int k = 0; k <= m->n; ++k) {
        body_jacobian(m, f, k, jv, jw);
        for (int c = 0; c < dof; ++c) {
            matvec(f->I[k], jw[c], Iw[c]);
        }
        for (int a = 0; a < dof; ++a) {
            for (int c = 0; c < dof; ++c) {
                M[a * dof + c] += m->mass[k] * dot(jv[a], jv[c]) + dot(jw[a], Iw[c]);
            }
        }
    }
}

void xp_velocities(const xp_model *m, const xp_frames *f, const xl *V, xl w[][3], xl vo[][3],
                   xl vc[][3])
{
    for (int i = 0; i < 3; ++i) {
        vo[0][i] = V[i];
        w[0][i] = V[3 + i];
    }
    for (int k = 1; k <= m->n; ++k) {
        const int p = m->parent[k];
        xl d[3], wd[3];
        for (int i = 0; i < 3; ++i) {
            d[i] = f->p[k][i] - f->p[p][i];
        }
        cross(w[p], d, wd);
        for (int i = 0; i < 3; ++i) {
            vo[k][i] = vo[p][i] + wd[i];
            w[k][i] = w[p][i];
            if (m->type[k] == 1) {
                vo[k][i] += V[5 + k] * f->ax[k][i];
            } else {
                w[k][i] += V[5 + k] * f->ax[k][i];
            }
        }
    }
    for (int k = 0; k <= m->n; ++k) {
        xl r[3], wr[3];
        for (int i = 0; i < 3; ++i) {
            r[i] = f->cm[k][i] - f->p[k][i];
        }
        cross(w[k], r, wr);
        for (int i = 0; i < 3; ++i) {
            vc[k][i] = vo[k][i] + wr[i];
        }
    }
}

/* Linear momentum P and angular momentum H about point o of the subtree of j. */
static void subtree_momentum(const xp_model *m, const xp_frames *f, xl w[][3], xl vc[][3],
                             int j, const xl o[3], xl P[3], xl H[3])
{
    P[0] = P[1] = P[2] = 0;
    H[0] = H[1] = H[2] = 0;
    for (int k = j; k <= m->n; ++k) {
        if (!xp_in_subtree(m, j, k)) {
            continue;
        }
        xl mv[3], r[3], rmv[3], Iw[3];
        for (int i = 0; i < 3; ++i) {
            mv[i] = m->mass[k] * vc[k][i];
            r[i] = f->cm[k][i] - o[i];
        }
        cross(r, mv, rmv);
        matvec(f->I[k], w[k], Iw);
        for (int i = 0; i < 3; ++i) {
            P[i] += mv[i];
            H[i] += rmv[i] + Iw[i];
        }
    }
}

void xp_momenta(const xp_model *m, const xp_frames *f, const xl *V, xl *p)
{
    xl w[XP_MAX + 1][3], vo[XP_MAX + 1][3], vc[XP_MAX + 1][3];
    xp_velocities(m, f, V, w, vo, vc);
    xl P[3], H[3];
    subtree_momentum(m, f, w, vc, 0, f->p[0], P, H);
    for (int i = 0; i < 3; ++i) {
        p[i] = P[i];
        p[3 + i] = H[i];
    }
    for (int k = 1; k <= m->n; ++k) {
        subtree_momentum(m, f, w, vc, k, f->p[k], P, H);
        p[5 + k] = dot(f->ax[k], m->type[k] == 1 ? P : H);
    }
}

void xp_momentum_rate(const xp_model *m, const xp_frames *f, const double *theta, const xl *V,
                      const msd_loads *loads, xl *pdot)
{
    const int n = m->n;
    xl w[XP_MAX + 1][3], vo[XP_MAX + 1][3], vc[XP_MAX + 1][3];
    xl fb[XP_MAX + 1][3], gb[XP_MAX + 1][3], u[XP_MAX + 1];
    xp_velocities(m, f, V, w, vo, vc);
    for (int k = 0; k <= n; ++k) {
        xl F[3] = {0, 0, 0}, G[3] = {0, 0, 0};
        if (loads != NULL) {
            for (int i = 0; i < 3; ++i) {
                F[i] = loads->force[k][i];
                G[i] = loads->moment[k][i];
            }
        }
        matvec(f->C[k], F, fb[k]);
        matvec(f->C[k], G, gb[k]);
        if (k > 0) {
            u[k] = (loads != NULL ? (xl)loads->u[k - 1] : 0) -
                   m->spring_k[k] * ((xl)theta[k - 1] - m->spring_theta0[k]) -
                   m->damper_c[k] * V[5 + k];
        }
    }
    /* the whole system: dP/dt = F - w0 x P, dH_O0/dt = G(O_0) - v0 x P - w0 x H */
    {
        xl P[3], H[3], Fs[3] = {0, 0, 0}, Gs[3] = {0, 0, 0};
        subtree_momentum(m, f, w, vc, 0, f->p[0], P, H);
        for (int k = 0; k <= n; ++k) {
            xl pf[3];
            cross(f->p[k], fb[k], pf);
            for (int i = 0; i < 3; ++i) {
                Fs[i] += fb[k][i];
                Gs[i] += pf[i] + gb[k][i];
            }
        }
        xl wP[3], vP[3], wH[3];
        cross(w[0], P, wP);
        cross(vo[0], P, vP);
        cross(w[0], H, wH);
        for (int i = 0; i < 3; ++i) {
            pdot[i] = Fs[i] - wP[i];
            pdot[3 + i] = Gs[i] - vP[i] - wH[i];
        }
    }
    /* joint k: revolute d(a . H_k)/dt = a . (G_k(O_k) - v(O_k) x P_k) + u_k + (w_p x a) . H_k;
     * prismatic d(a . P_k)/dt = a . F_k + u_k + (w_k x a) . P_k (w_k = w_p) */
    for (int k = 1; k <= n; ++k) {
        xl P[3], H[3], Fs[3] = {0, 0, 0}, Gs[3] = {0, 0, 0};
        subtree_momentum(m, f, w, vc, k, f->p[k], P, H);
        for (int j = k; j <= n; ++j) {
            if (!xp_in_subtree(m, k, j)) {
                continue;
            }
            xl r[3], rf[3];
            for (int i = 0; i < 3; ++i) {
                r[i] = f->p[j][i] - f->p[k][i];
            }
            cross(r, fb[j], rf);
            for (int i = 0; i < 3; ++i) {
                Fs[i] += fb[j][i];
                Gs[i] += rf[i] + gb[j][i];
            }
        }
        xl wa[3];
        cross(w[m->parent[k]], f->ax[k], wa);
        if (m->type[k] == 1) {
            pdot[5 + k] = dot(f->ax[k], Fs) + u[k] + dot(wa, P);
        } else {
            xl vP[3], g[3];
            cross(vo[k], P, vP);
            for (int i = 0; i < 3; ++i) {
                g[i] = Gs[i] - vP[i];
            }
            pdot[5 + k] = dot(f->ax[k], g) + u[k] + dot(wa, H);
        }
    }
}

static void mv_at(const xp_model *m, const double *theta, xl s, const xl *dir, const xl *V,
                  xl *out)
{
    static xp_frames f; /* test code: single-threaded */
    static xl M[XP_MAX_DOF * XP_MAX_DOF];
    const int dof = xp_dof(m);
    xp_frames_compute(m, theta, s, dir, &f);
    xp_mass_matrix(m, &f, M);
    for (int i = 0; i < dof; ++i) {
        xl acc = 0;
        for (int j = 0; j < dof; ++j) {
            acc += M[i * dof + j] * V[j];
        }
        out[i] = acc;
    }
}

void xp_mdot_v(const xp_model *m, const double *theta, const xl *V, xl *out)
{
    const int dof = xp_dof(m), n = m->n;
    xl dir[XP_MAX], big = 0;
    for (int k = 0; k < n; ++k) {
        dir[k] = V[6 + k];
        if (fabsl(dir[k]) > big) {
            big = fabsl(dir[k]);
        }
    }
    if (big == 0) {
        memset(out, 0, sizeof(xl) * (size_t)dof);
        return;
    }
    const xl h = 2e-4L / big;
    xl f1[XP_MAX_DOF], f2[XP_MAX_DOF], g1[XP_MAX_DOF], g2[XP_MAX_DOF];
    mv_at(m, theta, h, dir, V, f1);
    mv_at(m, theta, 2 * h, dir, V, f2);
    mv_at(m, theta, -h, dir, V, g1);
    mv_at(m, theta, -2 * h, dir, V, g2);
    for (int i = 0; i < dof; ++i) {
        out[i] = (8 * (f1[i] - g1[i]) - (f2[i] - g2[i])) / (12 * h);
    }
}

int xp_cholesky(xl *A, int n)
{
    for (int j = 0; j < n; ++j) {
        xl d = A[j * n + j];
        for (int k = 0; k < j; ++k) {
            d -= A[j * n + k] * A[j * n + k];
        }
        if (!(d > 0)) {
            return 1;
        }
        const xl l = sqrtl(d);
        A[j * n + j] = l;
        for (int i = j + 1; i < n; ++i) {
            xl s = A[i * n + j];
            for (int k = 0; k < j; ++k) {
                s -= A[i * n + k] * A[j * n + k];
            }
            A[i * n + j] = s / l;
        }
    }
    return 0;
}

void xp_chol_solve(const xl *L, int n, xl *x)
{
    for (int i = 0; i < n; ++i) {
        xl s = x[i];
        for (int k = 0; k < i; ++k) {
            s -= L[i * n + k] * x[k];
        }
        x[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        xl s = x[i];
        for (int k = i + 1; k < n; ++k) {
            s -= L[k * n + i] * x[k];
        }
        x[i] = s / L[i * n + i];
    }
}

static xl normalise(xl *x, int n)
{
    xl s = 0;
    for (int i = 0; i < n; ++i) {
        s += x[i] * x[i];
    }
    s = sqrtl(s);
    for (int i = 0; i < n; ++i) {
        x[i] /= s;
    }
    return s;
}

xl xp_condition(const xl *M, int n)
{
    static xl L[XP_MAX_DOF * XP_MAX_DOF];
    memcpy(L, M, sizeof(xl) * (size_t)n * (size_t)n);
    if (xp_cholesky(L, n) != 0) {
        return -1;
    }
    xl x[XP_MAX_DOF], y[XP_MAX_DOF];
    for (int i = 0; i < n; ++i) {
        x[i] = 1 + 0.1L * i;
        y[i] = 1 - 0.07L * i;
    }
    normalise(x, n);
    normalise(y, n);
    xl lmax = 0, linv = 0;
    for (int it = 0; it < 200; ++it) {
        xl t[XP_MAX_DOF];
        for (int i = 0; i < n; ++i) {
            xl acc = 0;
            for (int j = 0; j < n; ++j) {
                acc += M[i * n + j] * x[j];
            }
            t[i] = acc;
        }
        memcpy(x, t, sizeof(xl) * (size_t)n);
        lmax = normalise(x, n);
        xp_chol_solve(L, n, y);
        linv = normalise(y, n);
    }
    return lmax * linv;
}

void xp_kinematics(const xp_model *m, const xp_frames *f, const double r0[3],
                   const double q0[4], xl R[][3][3], xl r[][3])
{
    const xl q[4] = {q0[0], q0[1], q0[2], q0[3]};
    xl R0[3][3];
    xp_quat_matrix(q, R0);
    for (int k = 0; k <= m->n; ++k) {
        matmul(R0, f->C[k], R[k]);
        xl rp[3];
        matvec(R0, f->p[k], rp);
        for (int i = 0; i < 3; ++i) {
            r[k][i] = (xl)r0[i] + rp[i];
        }
    }
}
