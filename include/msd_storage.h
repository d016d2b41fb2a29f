/*
 * msd_storage.h - STORAGE, NOT API.
 *
 * The layouts of msd_model and msd_work (and the types they are made of), so that you can
 * allocate them: statically if you like, sizes from MSD_MAX_LINKS and MSD_MAX_WHEELS.
 * Allocate these; read nothing in them; fields change between versions. What a program may
 * read is in msd.h: the fields of msd_model listed there ("READING A MODEL") and the
 * msd_work_* functions, which return the workspace's results in user frames.
 *
 * Included by msd.h (after the types it needs); do not include it on its own.
 */
#ifndef MSD_STORAGE_H
#define MSD_STORAGE_H

#ifndef MSD_H
#error "include msd.h, not msd_storage.h"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Axis classification, decided once by msd_model_build so kernels skip multiplications by
 * zero: a joint axis exactly along +-x, +-y or +-z, or general. */
typedef enum msd_axis_kind {
    MSD_AXIS_GENERAL = 0,
    MSD_AXIS_X = 1,
    MSD_AXIS_Y = 2,
    MSD_AXIS_Z = 3
} msd_axis_kind;

/* Kinds of msd_turn: angles of 0, +90, -90 and 180 deg are exact signed permutations and cost
 * no multiplications. */
typedef enum msd_turn_kind {
    MSD_TURN_0 = 0,
    MSD_TURN_90 = 1,
    MSD_TURN_M90 = 2,
    MSD_TURN_180 = 3,
    MSD_TURN_GENERAL = 4
} msd_turn_kind;

/* A turn by a fixed angle about a coordinate axis (the axis is implied by its use), one factor
 * of an internal joint rotation (see msd_model). */
typedef struct msd_turn {
    msd_turn_kind kind;
    double c, s;       /* cosine and sine of the angle */
    double c2, s2;     /* cosine and sine of twice the angle (symmetric-tensor turns) */
} msd_turn;

/* An articulated (spatial) inertia about a body origin: momentum (p, h) of velocity (v, w) is
 * p = Ml v + Mc^T w, h = Mc v + Ma w (for one rigid body: Ml = m 1, Mc = c^, Ma = j). */
typedef struct msd_articulated {
    msd_mat3 Ml;   /* symmetric */
    msd_mat3 Mc;
    msd_mat3 Ma;   /* symmetric */
} msd_articulated;

/* msd_model: a validated model (msd.h says what it is and which fields may be read).
 * Indices of the per-body arrays: 0 = base, k = link k.
 *
 * The checks msd_check_model makes at every call, field by field (MSD_ERR_MODEL otherwise; O(N)
 * comparisons, about 1 % of an evaluation): the magic number msd_model_build sets;
 * 0 <= n <= MSD_MAX_LINKS and 0 <= n_wheels <= MSD_MAX_WHEELS; rates_method is CHOLESKY or
 * ARTICULATED and form PAPER or ORBIT; for every joint, axis_kind, U_identity and the kinds of
 * turn_gamma and turn_alpha are in range; parent[k] is in 0..k-1, type[k] in range and chain
 * and n_prismatic agree with them; unless the model is a chain of revolute joints (whose
 * kernels never read them), the child lists (child_first, child_next) are ascending, in range,
 * name children of their body and every link once (so that every pass over them ends and
 * none leaves a subtree out); mass_composite[k] is exactly the sum, inward, of the body masses
 * of the subtree of k (as built: a body mass changed without a rebuild is caught) and
 * positive and finite; inertia_scale[k] is positive and finite; every wheel's inertia is
 * positive and finite and its friction finite and >= 0. Nothing else is checked at each call: the precomputed
 * vectors and matrices (R_fixed, axis, U, turns' cosines, b_int, c_int, j_int),
 * the bodies' com and inertia, the joints' b, q, axis, springs and dampers, the wheel axes. A
 * NaN or Inf there makes an evaluation return MSD_ERR_NONFINITE or MSD_ERR_SINGULAR (every
 * result is checked finite); a finite wrong value is not detected.
 *
 * Internal joint frames: the kernels work in a frame k' fixed in link k, with origin O_k,
 * turned (x_link = U_k x_internal) so that joint k's axis is z' and the joint rotation is
 *     A'_k = Rz(gamma_k) Rx(alpha_k) Rz(theta_k + theta_offset_k)
 * (a Denavit-Hartenberg-like normal form, gamma_k = 0 for k >= 2). A joint axis then costs
 * no multiplications, a joint rotation 8 (4 when alpha_k is a multiple of 90 deg) instead of 9,
 * and a rotated inertia 20 instead of 45. The base frame is not changed (U_0 = 1), so P0, H0
 * and the base rates are in the user's base frame; Ha and the joint angles are invariant. */
struct msd_model {
    /* ---- readable (documented in msd.h, "READING A MODEL"): n, base, link, rates_method,
     *      form, n_wheels, wheel_axis, wheel_inertia, wheel_friction, as in msd.h ---- */
    int n;                                   /* number of links, 0..MSD_MAX_LINKS */
    msd_body base;                           /* the base body, as given */
    msd_link link[MSD_MAX_LINKS];            /* links 1..n at indices 0..n-1, as given
                                                (axis and q normalised) */
    int parent[MSD_MAX_LINKS + 1];              /* parent body of body k (parent[0] = -1) */
    double mass_composite[MSD_MAX_LINKS + 1];   /* M_k: mass of the subtree of k, kg (Eq. 36) */
    msd_mat3 R_fixed[MSD_MAX_LINKS + 1];        /* R(q_k), parent <- link at theta 0, user frames */
    double axis[MSD_MAX_LINKS + 1][3];          /* unit joint axes, link frame (index 0 unused) */
    msd_axis_kind axis_kind[MSD_MAX_LINKS + 1]; /* kind of the user's axis (index 0 unused) */
    double axis_sign[MSD_MAX_LINKS + 1];        /* +1 or -1 for coordinate axes (index 0 unused) */
    /* internal joint frames (see above) */
    msd_mat3 U[MSD_MAX_LINKS + 1];              /* link frame <- internal frame (U_0 = 1) */
    int U_identity[MSD_MAX_LINKS + 1];          /* 1 when U_k is exactly the identity */
    msd_turn turn_gamma[MSD_MAX_LINKS + 1];     /* Rz(gamma_k) (identity for k >= 2) */
    msd_turn turn_alpha[MSD_MAX_LINKS + 1];     /* Rx(alpha_k) */
    msd_turn turn_offset[MSD_MAX_LINKS + 1];    /* Rz(theta_offset_k), snapped like the other
                                                   turns: the kernels turn theta_k's cosine and
                                                   sine by it (angle sums; a multiple of 90 deg
                                                   swaps and negates), never rounding the sum */
    double frame_snap;                          /* largest change snapping made to a turn's
                                                   cosine or sine, <= MSD_SNAP_TOL (msd.h) */
    double b_int[MSD_MAX_LINKS + 1][3];         /* b_k in internal frame (k-1)', m */
    double c_int[MSD_MAX_LINKS + 1][3];         /* first moment m_k r_k, internal frame, kg m */
    msd_mat3 j_int[MSD_MAX_LINKS + 1];          /* second moment about O_k, I - m r^ r^,
                                                   internal frame, kg m^2 */
    double inertia_scale[MSD_MAX_LINKS + 1];    /* bound on the axial inertia of the subtree of k
                                                   about joint k (singularity threshold; slides
                                                   at zero displacement), kg m^2 */
    /* topology and joint types */
    int chain;                                  /* 1: parent[k] = k - 1 for every link */
    int n_prismatic;                            /* number of prismatic joints */
    int child_first[MSD_MAX_LINKS + 1];         /* lowest-index child of body k (0: none) */
    int child_next[MSD_MAX_LINKS + 1];          /* next child of the same parent (0: none) */
    msd_joint_type type[MSD_MAX_LINKS + 1];     /* joint type of link k (index 0 unused) */
    double slide_int[MSD_MAX_LINKS + 1][3];     /* prismatic: A'_k e_z, the axis in the parent's
                                                   internal frame (b_k' = b_int + theta slide_int) */
    msd_rates_method rates_method;              /* as chosen (never AUTO) */
    msd_form form;                              /* given to new states (msd_state_set) */
    /* reaction wheels on the base (msd_model_add_wheel): balanced rotors about fixed base
     * axes; their transverse inertia is part of the base's, their axial inertia is not */
    int n_wheels;
    double wheel_axis[MSD_MAX_WHEELS][3];       /* unit spin axis, base frame */
    double wheel_inertia[MSD_MAX_WHEELS];       /* axial inertia, kg m^2 */
    double wheel_friction[MSD_MAX_WHEELS];      /* viscous friction on the wheel rate, N m s */
    unsigned int magic;                         /* set by msd_model_build */
};

/* msd_work: the workspace of one derivative evaluation (msd.h: what it is for; the msd_work_*
 * functions return what users need of it, in user frames). Vectors of body k are in its
 * internal frame k' (see msd_model above). */
struct msd_work {
    /* Vectors of body k are in its internal frame k' (msd_model; msd_link_vector converts). */
    int dof;                                       /* 6 + n of the last evaluation */
    double cos_theta[MSD_MAX_LINKS + 1];           /* cos, sin of the internal joint angles and */
    double sin_theta[MSD_MAX_LINKS + 1];           /* of twice them (index 0 unused) */
    double cos_2theta[MSD_MAX_LINKS + 1];
    double sin_2theta[MSD_MAX_LINKS + 1];
    double b[MSD_MAX_LINKS + 1][3];                /* models with prismatic joints: b_int[k] +
                                                      theta_k slide_int[k] (every joint) */
    double C[MSD_MAX_LINKS + 1][3];                /* composite first moment about O_k */
    msd_mat3 J[MSD_MAX_LINKS + 1];                 /* composite second moment about O_k */
    double M[MSD_MAX_DOF][MSD_MAX_DOF];            /* generalised mass matrix (full, symmetric) */
    double L[MSD_MAX_DOF][MSD_MAX_DOF];            /* M = L D L^T: L unit lower triangular
                                                      (trees: L^T D L, the joint rows packed) */
    double E[MSD_MAX_DOF][MSD_MAX_DOF];            /* E = L D (lower triangle; chains only) */
    double D_inv[MSD_MAX_DOF];                     /* 1 / D_jj */
    int singular_dof;                              /* the pivot that failed (MSD_ERR_SINGULAR) */
    int tree_anc[MSD_MAX_DOF][MSD_MAX_LINKS];      /* trees: the joint dofs before joint dof i
                                                      in the factorisation's order, nearest
                                                      first (the base's 5..0 follow) */
    int tree_anc_count[MSD_MAX_DOF];
    double Ja[MSD_MAX_LINKS];                      /* composite axial inertia J^a_k = M(k,k), kg m^2
                                                      (set by the Cholesky path) */
    msd_rates rates;                               /* rates recovered from the state */
    /* articulated-body path (MSD_RATES_ARTICULATED) */
    msd_articulated IA[MSD_MAX_LINKS + 1];         /* articulated inertia of body k about O_k */
    double U_art[MSD_MAX_LINKS + 1][6];            /* IA_k S_k, and its (1 / D_k) scaled copy */
    double U_scaled[MSD_MAX_LINKS + 1][6];
    double u_art[MSD_MAX_LINKS + 1];               /* Ha_k - S_k . z_k */
    double D_art_inv[MSD_MAX_LINKS + 1];           /* 1 / D_k, D_k = S_k . U_k */
    double z_art[MSD_MAX_LINKS + 1][6];            /* articulated momentum bias (p, h) */
    double w[MSD_MAX_LINKS + 1][3];                /* inertial angular velocity of body k */
    double v[MSD_MAX_LINKS + 1][3];                /* inertial velocity of O_k */
    double Q[MSD_MAX_LINKS + 1][3];                /* relative linear momentum P_k - M_k v_k */
    double H[MSD_MAX_LINKS + 1][3];                /* composite angular momentum about O_k
                                                      (H[0] = the state's H0) */
    double F[MSD_MAX_LINKS + 1][3];                /* composite external force */
    double G[MSD_MAX_LINKS + 1][3];                /* composite external moment about O_k */
    double u_joint[MSD_MAX_LINKS];                 /* total joint torque used (motor+spring+damper) */
    msd_loads loads;                               /* the loads of the last evaluation, callback's
                                                      included (msd_work_loads) */
    double v_cm[3];                                /* ORBIT form: centre-of-mass velocity, base frame */
    /* the evaluation held (msd_work_* accessors): set by a complete evaluation, cleared by
     * the rotation stage every workspace writer starts with */
    unsigned int eval_magic;         /* MSD_WORK_EVAL_MAGIC when the fields below hold */
    const msd_model *eval_model;     /* the model evaluated */
    msd_form eval_form;              /* form of the state evaluated */
    int eval_loads;                  /* 1: loads holds its loads; 0: it had none */
    int eval_n, eval_n_wheels;       /* the model's n and n_wheels when it was evaluated */
};

/* A vector of body k (0..n) from its internal frame (the msd_work fields) to the link frame.
 * x_link may be x_internal (in place). A tool for code that reads this storage (white-box
 * tests); the msd_work_* functions of msd.h already return user frames. */
msd_status msd_link_vector(const msd_model *model, int body, const double x_internal[3],
                           double x_link[3]);

#ifdef __cplusplus
}
#endif
#endif /* MSD_STORAGE_H */
