/* model.c - model validation and the constants precomputed once per model. */
#include "msd_internal.h"

#include <float.h>
#include <string.h>

/* Tolerances of validation. */
#define QUAT_NORM_TOL 1e-6     /* |1 - |q|| above this is an error, below it q is normalised */
#define AXIS_MIN_NORM 1e-9     /* shorter axes are treated as zero */
#define INERTIA_SYM_TOL 1e-9   /* relative asymmetry allowed in an inertia matrix */
#define TRIANGLE_TOL 1e-9      /* relative slack in I_a + I_b >= I_c (a lamina has equality) */
#define UNIT_ULPS 8.9e-16      /* 4 ulps of 1: norms this close to 1 are left as they are */

/* Eigenvalues of a symmetric 3x3 matrix, ascending, by cyclic Jacobi rotations (accurate to
 * the last digits even for nearly equal eigenvalues, where the trigonometric closed form loses
 * half of them: a slender rod's tiny axial moment). At most 32 sweeps; 6 or so are typical. */
static void sym3_eigenvalues(const double S[3][3], double ev[3])
{
    double a[3][3];
    memcpy(a, S, sizeof(a));
    for (int i = 0; i < 3; ++i) { /* symmetric part */
        for (int j = i + 1; j < 3; ++j) {
            a[i][j] = a[j][i] = 0.5 * (S[i][j] + S[j][i]);
        }
    }
    for (int sweep = 0; sweep < 32; ++sweep) {
        const double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        if (off == 0.0) {
            break;
        }
        for (int p = 0; p < 2; ++p) {
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0.0) {
                    continue;
                }
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; ++k) { /* A <- A J */
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) { /* A <- J^T A */
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                a[p][q] = a[q][p] = 0.0;
            }
        }
    }
    double x = a[0][0], y = a[1][1], z = a[2][2], t;
    if (x > y) { t = x; x = y; y = t; }
    if (y > z) { t = y; y = z; z = t; }
    if (x > y) { t = x; x = y; y = t; }
    ev[0] = x;
    ev[1] = y;
    ev[2] = z;
}

/* |a| without overflow or underflow for any finite a (scaled by the largest component). */
static double norm3(const double a[3])
{
    const double s = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
    if (s == 0.0) {
        return 0.0;
    }
    const double x = a[0] / s, y = a[1] / s, z = a[2] / s;
    return s * sqrt(x * x + y * y + z * z);
}

/* A link body of zero mass and zero inertia (a gimbal's inner frame): every entry exactly 0. */
static int is_zero_body(const msd_body *b)
{
    int zero = b->mass == 0.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            zero &= b->inertia[i][j] == 0.0;
        }
    }
    return zero && msd_all_finite(b->com, 3);
}

msd_status msd_check_body(const msd_body *b)
{
    if (!isfinite(b->mass) || !msd_all_finite(b->com, 3) || !msd_all_finite(&b->inertia[0][0], 9)) {
        return MSD_ERR_NONFINITE;
    }
    if (!(b->mass > 0.0)) {
        return MSD_ERR_MASS;
    }
    double scale = 0.0;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            scale = fmax(scale, fabs(b->inertia[i][j]));
        }
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            if (fabs(b->inertia[i][j] - b->inertia[j][i]) > INERTIA_SYM_TOL * scale) {
                return MSD_ERR_INERTIA;
            }
        }
    }
    double ev[3];
    sym3_eigenvalues(b->inertia, ev);
    if (!(ev[0] > 0.0)) {
        return MSD_ERR_INERTIA; /* not positive definite */
    }
    if (ev[0] + ev[1] < ev[2] * (1.0 - TRIANGLE_TOL)) {
        return MSD_ERR_INERTIA; /* no mass distribution has these principal moments */
    }
    return MSD_OK;
}

static msd_status check_link(const msd_link *l)
{
    msd_status s = is_zero_body(&l->body) ? MSD_OK : msd_check_body(&l->body);
    if (s != MSD_OK) {
        return s;
    }
    if (!msd_all_finite(l->b, 3) || !msd_all_finite(l->q, 4) || !msd_all_finite(l->axis, 3) ||
        !isfinite(l->spring_k) || !isfinite(l->spring_theta0) || !isfinite(l->damper_c)) {
        return MSD_ERR_NONFINITE;
    }
    const double qn = q4_norm(l->q);
    if (fabs(qn - 1.0) > QUAT_NORM_TOL) {
        return MSD_ERR_QUATERNION;
    }
    if (!(norm3(l->axis) > AXIS_MIN_NORM)) {
        return MSD_ERR_AXIS;
    }
    if (l->type != MSD_JOINT_REVOLUTE && l->type != MSD_JOINT_PRISMATIC) {
        return MSD_ERR_OPTION;
    }
    return MSD_OK;
}

/* Which coordinate axis (with sign) a unit axis is exactly, or general. */
static int classify_axis(const double a[3], double *sign)
{
    for (int i = 0; i < 3; ++i) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
        if (a[i1] == 0.0 && a[i2] == 0.0) {
            *sign = a[i] > 0.0 ? 1.0 : -1.0;
            return MSD_AXIS_X + i;
        }
    }
    *sign = 1.0;
    return MSD_AXIS_GENERAL;
}

static msd_status build(msd_model *model, const msd_body *base, const msd_link *links,
                        const int *parent, int n);

/* Every precomputed constant is finite (finite inputs can still overflow in m r r^T, sums of
 * masses or the inertia scales). */
static int derived_finite(const msd_model *m)
{
    for (int k = 0; k <= m->n; ++k) {
        if (!isfinite(m->mass_composite[k]) || !isfinite(m->inertia_scale[k]) ||
            !msd_all_finite(m->c_int[k], 3) || !msd_all_finite(&m->j_int[k].m[0][0], 9) ||
            !msd_all_finite(m->b_int[k], 3) || !isfinite(m->turn_offset[k].c) ||
            !isfinite(m->turn_offset[k].s)) {
            return 0;
        }
    }
    return 1;
}

/* A bound on the inertia of the subtree of k about any axis through O_k:
 * sum_i tr(I_i) + m_i reach_i^2, reach_i = |r_i| + the sum of |b_j| on the path from k to i
 * (triangle inequality; configuration-independent for revolute joints, at zero displacement
 * for prismatic ones). Pivots of the articulated path are compared with it. In a chain the
 * path from k to i is k+1..i and the sums run in that order. */
static void inertia_scales(msd_model *m)
{
    for (int k = 0; k <= m->n; ++k) {
        double scale = 0.0;
        double reach[MSD_MAX_LINKS + 1];
        reach[k] = 0.0;
        for (int i = k; i <= m->n; ++i) {
            if (i > k) {
                const int p = m->parent[i];
                if (p < k || (p > k && reach[p] < 0.0)) { /* not in the subtree of k */
                    reach[i] = -1.0;
                    continue;
                }
                reach[i] = reach[p] + norm3(m->link[i - 1].b);
            }
            const msd_body *b = i == 0 ? &m->base : &m->link[i - 1].body;
            const double r = reach[i] + norm3(b->com);
            scale += b->inertia[0][0] + b->inertia[1][1] + b->inertia[2][2] + b->mass * r * r;
        }
        m->inertia_scale[k] = scale;
    }
}

/* With a body of zero mass, the mass matrix at zero joint angles must factor (a joint that
 * moves only massless bodies, or only mass on its own axis, has no inertia). */
static msd_status check_pivots(const msd_model *m, int *body)
{
    int zero = 0;
    for (int k = 1; k <= m->n; ++k) {
        zero |= m->link[k - 1].body.mass == 0.0;
    }
    if (!zero) {
        return MSD_OK;
    }
    msd_work w;
    const double theta[MSD_MAX_LINKS] = {0.0};
    const msd_status st = msd_factor_mass_matrix(m, theta, &w);
    if (st != MSD_OK) { /* the pivot's dof: the base's, or joint dof - 5 */
        *body = w.singular_dof < 6 ? 0 : w.singular_dof - 5;
    }
    return st;
}

msd_status msd_model_build(msd_model *model, const msd_body *base, const msd_link *links, int n)
{
    return msd_model_build_tree(model, base, links, NULL, n);
}

/* Subtree masses, inward (Eq. 36): M_k = m_k + the M_c of its children, added in decreasing
 * child index (in a chain M_k = M_{k+1} + m_k, bit for bit). 0 when the subtree of some link
 * has no mass (a massless leaf). */
static int subtree_masses(const msd_body *base, const msd_link *links, const int *parent, int n,
                          double *M)
{
    int massive = 1;
    for (int k = 0; k <= n; ++k) {
        M[k] = 0.0;
    }
    for (int k = n; k >= 1; --k) {
        M[k] += links[k - 1].body.mass;
        massive &= M[k] > 0.0;
        M[parent == NULL ? k - 1 : parent[k - 1]] += M[k];
    }
    M[0] += base->mass;
    return massive;
}

/* msd_model_build_tree into *model (written only on success), and the body the inputs fail on
 * (msd_model_diagnose): 1..n a link (its joint), 0 the base, -1 none in particular. */
static msd_status build_checked(msd_model *model, const msd_body *base, const msd_link *links,
                                const int *parent, int n, int *body)
{
    *body = -1;
    if (base == NULL || (n > 0 && links == NULL)) {
        return MSD_ERR_NULL;
    }
    if (n < 0 || n > MSD_MAX_LINKS) {
        return MSD_ERR_LINK_COUNT;
    }
    /* validate everything before writing anything */
    for (int k = 1; k <= n && parent != NULL; ++k) {
        if (parent[k - 1] < 0 || parent[k - 1] >= k) {
            *body = k;
            return MSD_ERR_TOPOLOGY;
        }
    }
    msd_status s = msd_check_body(base);
    *body = 0;
    for (int i = 0; i < n && s == MSD_OK; ++i) {
        s = check_link(&links[i]);
        *body = i + 1;
    }
    if (s != MSD_OK) {
        return s;
    }
    double M[MSD_MAX_LINKS + 1];
    if (!subtree_masses(base, links, parent, n, M)) {
        for (int k = n; k >= 1; --k) { /* the innermost link whose subtree has no mass */
            if (!(M[k] > 0.0)) {
                *body = k;
            }
        }
        return MSD_ERR_MASS; /* a subtree without mass: its joint would move nothing */
    }
    *body = -1;

    /* build into a local model, so that the inputs may alias *model (rebuilding a model from
     * its own fields) and *model is written only on success */
    msd_model local;
    memset(&local, 0, sizeof(local));
    msd_status built = build(&local, base, links, parent, n);
    if (built == MSD_OK && !derived_finite(&local)) {
        built = MSD_ERR_NONFINITE; /* finite inputs whose moments or scales overflow */
    }
    if (built == MSD_OK) {
        built = check_pivots(&local, body);
    }
    if (built == MSD_OK) {
        *model = local;
    }
    return built;
}

msd_status msd_model_build_tree(msd_model *model, const msd_body *base, const msd_link *links,
                                const int *parent, int n)
{
    if (model == NULL) {
        return MSD_ERR_NULL;
    }
    int body;
    return build_checked(model, base, links, parent, n, &body);
}

msd_status msd_model_diagnose(const msd_body *base, const msd_link *links, const int *parent,
                              int n, int *body)
{
    if (body == NULL) {
        return MSD_ERR_NULL;
    }
    msd_model scratch;
    int b;
    const msd_status st = build_checked(&scratch, base, links, parent, n, &b);
    *body = st == MSD_OK ? -1 : b;
    return st;
}

/* MSD_RATES_AUTO's choice (msd.h): by the number of links and the depth of the tree. */
static msd_rates_method auto_method(const msd_model *m)
{
    int depth[MSD_MAX_LINKS + 1], deepest = 0;
    depth[0] = 0;
    for (int k = 1; k <= m->n; ++k) {
        depth[k] = depth[m->parent[k]] + 1;
        deepest = depth[k] > deepest ? depth[k] : deepest;
    }
    return m->n >= MSD_ARTICULATED_FROM_N && deepest >= MSD_ARTICULATED_FROM_DEPTH
               ? MSD_RATES_ARTICULATED
               : MSD_RATES_CHOLESKY;
}

/* The body of msd_model_build, on validated inputs. */
static msd_status build(msd_model *model, const msd_body *base, const msd_link *links,
                        const int *parent, int n)
{
    model->n = n;
    model->parent[0] = -1;
    model->chain = 1;
    model->n_prismatic = 0;
    for (int k = 1; k <= n; ++k) {
        model->parent[k] = parent == NULL ? k - 1 : parent[k - 1];
        model->chain &= model->parent[k] == k - 1;
        model->type[k] = links[k - 1].type;
        model->n_prismatic += links[k - 1].type == MSD_JOINT_PRISMATIC;
    }
    for (int k = n; k >= 1; --k) { /* child lists, ascending: prepend in decreasing order */
        const int p = model->parent[k];
        model->child_next[k] = model->child_first[p];
        model->child_first[p] = k;
    }
    model->base = *base;
    model->base.name[MSD_NAME_MAX - 1] = '\0'; /* names are always terminated */
    for (int k = 1; k <= n; ++k) {
        msd_link *l = &model->link[k - 1];
        *l = links[k - 1];
        l->body.name[MSD_NAME_MAX - 1] = '\0';
        l->joint_name[MSD_NAME_MAX - 1] = '\0';
        const double qn = q4_norm(l->q);
        /* Normalise, but leave what is unit to a few ulps as it is: rebuilding a model from
         * its own fields must give the same model, bit for bit (normalising twice is not
         * idempotent in floating point). */
        if (fabs(qn - 1.0) > UNIT_ULPS) {
            for (int i = 0; i < 4; ++i) {
                l->q[i] /= qn;
            }
        }
        if (fabs(norm3(l->axis) - 1.0) > UNIT_ULPS) {
            /* the largest component first, so that huge axes do not overflow */
            const double big = fmax(fabs(l->axis[0]), fmax(fabs(l->axis[1]), fabs(l->axis[2])));
            for (int i = 0; i < 3; ++i) {
                l->axis[i] /= big;
            }
            const double an = norm3(l->axis);
            for (int i = 0; i < 3; ++i) {
                l->axis[i] /= an;
            }
        }
        /* the axis the kernels use is unit to an ulp whatever the given one's last bits (a
         * few ulp short of unit would make Rot(axis, theta) a few ulp off a rotation); a
         * rebuild gives the same, since l->axis is kept */
        const double an = norm3(l->axis);
        for (int i = 0; i < 3; ++i) {
            model->axis[k][i] = an == 1.0 ? l->axis[i] : l->axis[i] / an;
        }
        msd_quat_to_matrix(l->q, &model->R_fixed[k]);
        model->axis_kind[k] = (msd_axis_kind)classify_axis(l->axis, &model->axis_sign[k]);
        if (model->axis_kind[k] != MSD_AXIS_GENERAL) {
            /* make the stored axis exactly the coordinate axis */
            v3_zero(model->axis[k]);
            model->axis[k][model->axis_kind[k] - 1] = model->axis_sign[k];
            v3_copy(l->axis, model->axis[k]);
        }
    }
    msd_build_frames(model);
    /* composite masses, inward (Eq. 36): constant for fixed-mass systems */
    (void)subtree_masses(base, links, model->parent + 1, n, model->mass_composite);
    inertia_scales(model);
    model->rates_method = auto_method(model);
    model->magic = MSD_MODEL_MAGIC;
    return MSD_OK;
}

msd_status msd_model_rebuild(msd_model *model, const msd_body *base, const msd_link *links,
                             int n)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (!model->chain && n != model->n) {
        return MSD_ERR_TOPOLOGY; /* a tree keeps its parents: rebuild it with msd_model_build_tree */
    }
    msd_model local;
    st = msd_model_build_tree(&local, base, links, model->chain ? NULL : model->parent + 1,
                              n); /* inputs may alias *model */
    if (st != MSD_OK) {
        return st;
    }
    local.form = model->form;
    local.rates_method = model->rates_method;
    local.n_wheels = model->n_wheels;
    memcpy(local.wheel_axis, model->wheel_axis, sizeof(local.wheel_axis));
    memcpy(local.wheel_inertia, model->wheel_inertia, sizeof(local.wheel_inertia));
    memcpy(local.wheel_friction, model->wheel_friction, sizeof(local.wheel_friction));
    *model = local;
    return MSD_OK;
}

msd_status msd_model_add_wheel(msd_model *model, const double axis[3], double inertia,
                               double friction)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (axis == NULL) {
        return MSD_ERR_NULL;
    }
    if (!msd_all_finite(axis, 3) || !isfinite(inertia) || !isfinite(friction)) {
        return MSD_ERR_NONFINITE;
    }
    const double an = norm3(axis);
    if (!(an > AXIS_MIN_NORM)) {
        return MSD_ERR_AXIS;
    }
    if (!(inertia > 0.0)) {
        return MSD_ERR_INERTIA;
    }
    if (friction < 0.0) {
        return MSD_ERR_OPTION;
    }
    if (model->n_wheels >= MSD_MAX_WHEELS) {
        return MSD_ERR_CAPACITY;
    }
    const int i = model->n_wheels;
    const double big = fmax(fabs(axis[0]), fmax(fabs(axis[1]), fabs(axis[2])));
    double a[3] = {axis[0] / big, axis[1] / big, axis[2] / big};
    const double n2 = norm3(a);
    for (int k = 0; k < 3; ++k) {
        model->wheel_axis[i][k] = a[k] / n2;
    }
    model->wheel_inertia[i] = inertia;
    model->wheel_friction[i] = friction;
    model->n_wheels = i + 1;
    return MSD_OK;
}

msd_status msd_model_set_form(msd_model *model, msd_form form)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (form != MSD_FORM_PAPER && form != MSD_FORM_ORBIT) {
        return MSD_ERR_OPTION;
    }
    model->form = form;
    return MSD_OK;
}

msd_status msd_model_set_rates_method(msd_model *model, msd_rates_method method)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    switch (method) {
    case MSD_RATES_AUTO:
        model->rates_method = auto_method(model);
        return MSD_OK;
    case MSD_RATES_CHOLESKY:
    case MSD_RATES_ARTICULATED:
        model->rates_method = method;
        return MSD_OK;
    }
    return MSD_ERR_OPTION;
}

double msd_model_mass(const msd_model *model)
{
    if (msd_check_model(model) != MSD_OK) {
        return 0.0;
    }
    return model->mass_composite[0];
}

static int positive_finite(double x)
{
    return x > 0.0 && x <= DBL_MAX;
}

/* The invariants of a built model checked at every entry point (msd.h, msd_model): O(N)
 * comparisons and one addition per body, about 1 % of an evaluation (3 ns at N = 1, 23 ns at
 * N = 16, measured). The precomputed vectors and matrices (48 doubles per body) are not
 * scanned: even vectorised that measured 3 to 6 % of an evaluation, and a NaN in them comes out
 * of an evaluation as MSD_ERR_NONFINITE or MSD_ERR_SINGULAR anyway (every result is checked). */
/* The child lists, where a kernel reads them (not a plain chain's: model_plain, whose kernels
 * never read them): ascending, in range, children of their body, so that every pass over them
 * ends, and complete (every link named once), so that no pass leaves a subtree out. */
static int child_lists_ok(const msd_model *m)
{
    int seen[MSD_MAX_LINKS + 1] = {0}; /* every link named once: no child left out */
    for (int k = 0; k <= m->n; ++k) {
        const int next = k > 0 ? m->child_next[k] : 0, first = m->child_first[k];
        if ((next != 0 && (next <= k || next > m->n || m->parent[next] != m->parent[k])) ||
            (first != 0 && (first <= k || first > m->n || m->parent[first] != k))) {
            return 0;
        }
        seen[next] += next != 0;
        seen[first] += first != 0;
    }
    for (int k = 1; k <= m->n; ++k) {
        if (seen[k] != 1) {
            return 0;
        }
    }
    return 1;
}

msd_status msd_check_model(const msd_model *m)
{
    if (m == NULL) {
        return MSD_ERR_NULL;
    }
    if (m->magic != MSD_MODEL_MAGIC || m->n < 0 || m->n > MSD_MAX_LINKS || m->n_wheels < 0 ||
        m->n_wheels > MSD_MAX_WHEELS) {
        return MSD_ERR_MODEL;
    }
    if ((m->rates_method != MSD_RATES_CHOLESKY && m->rates_method != MSD_RATES_ARTICULATED) ||
        (m->form != MSD_FORM_PAPER && m->form != MSD_FORM_ORBIT)) {
        return MSD_ERR_MODEL;
    }
    /* per joint: the parent before it, the type and kinds in range, the subtree mass and the
     * inertia scale positive and finite, and, inward, a chain's subtree masses as
     * msd_model_build sums them, bit for bit (M_k = M_{k+1} + m_k; a tree's are summed below);
     * then the topology flags as they follow from the parents and types */
    int chain = 1, n_prismatic = 0;
    double mass = 0.0;
    for (int k = m->n; k >= 1; --k) {
        const int p = m->parent[k];
        const unsigned type = (unsigned)m->type[k];
        mass += m->link[k - 1].body.mass;
        if ((unsigned)p >= (unsigned)k || type > (unsigned)MSD_JOINT_PRISMATIC ||
            (m->chain && m->mass_composite[k] != mass) || !positive_finite(m->mass_composite[k]) ||
            !positive_finite(m->inertia_scale[k]) ||
            (unsigned)m->axis_kind[k] > (unsigned)MSD_AXIS_Z || (unsigned)m->U_identity[k] > 1u ||
            (unsigned)m->turn_gamma[k].kind > (unsigned)MSD_TURN_GENERAL ||
            (unsigned)m->turn_alpha[k].kind > (unsigned)MSD_TURN_GENERAL) {
            return MSD_ERR_MODEL;
        }
        chain &= p == k - 1;
        n_prismatic += (int)type; /* MSD_JOINT_PRISMATIC is 1 */
    }
    if (chain != m->chain || n_prismatic != m->n_prismatic || m->parent[0] != -1) {
        return MSD_ERR_MODEL;
    }
    if (!chain) { /* M_k = m_k + the M_c of its children */
        double acc[MSD_MAX_LINKS + 1] = {0.0};
        for (int k = m->n; k >= 1; --k) {
            acc[k] += m->link[k - 1].body.mass;
            acc[m->parent[k]] += acc[k];
            if (m->mass_composite[k] != acc[k]) {
                return MSD_ERR_MODEL;
            }
        }
        mass = acc[0];
    }
    if ((!chain || n_prismatic > 0) && !child_lists_ok(m)) {
        return MSD_ERR_MODEL;
    }
    mass += m->base.mass;
    if (m->mass_composite[0] != mass || !positive_finite(mass) ||
        !positive_finite(m->inertia_scale[0])) {
        return MSD_ERR_MODEL;
    }
    for (int i = 0; i < m->n_wheels; ++i) {
        if (!positive_finite(m->wheel_inertia[i]) || !(m->wheel_friction[i] >= 0.0) ||
            !isfinite(m->wheel_friction[i])) {
            return MSD_ERR_MODEL;
        }
    }
    return MSD_OK;
}

/* A state is usable when it is finite and its attitude quaternion is near unit norm. */
msd_status msd_check_state(const msd_model *m, const msd_state *s)
{
    if (s == NULL) {
        return MSD_ERR_NULL;
    }
    if (s->form != MSD_FORM_PAPER && s->form != MSD_FORM_ORBIT) {
        return MSD_ERR_OPTION;
    }
    if (!isfinite(s->t) || !isfinite(s->t_lo) || !msd_all_finite(s->P0, 3) ||
        !msd_all_finite(s->H0, 3) ||
        !msd_all_finite(s->r_inertial, 3) || !msd_all_finite(s->q_base, 4) ||
        !msd_all_finite(s->Ha, m->n) || !msd_all_finite(s->theta, m->n) ||
        !msd_all_finite(s->hw, m->n_wheels)) {
        return MSD_ERR_NONFINITE;
    }
    const double qn = q4_norm(s->q_base);
    if (fabs(qn - 1.0) > QUAT_NORM_TOL) {
        return MSD_ERR_QUATERNION;
    }
    /* the clock's remainder is at most half an ulp of t, which is at most |t| 2^-53 (msd.h,
     * THE CLOCK): a stale or uninitialised t_lo would shift the time silently */
    if (fabs(s->t_lo) > fabs(s->t) * 0x1p-53) {
        return MSD_ERR_DT;
    }
    return MSD_OK;
}
