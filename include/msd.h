/*
 * msd.h - momentum-state dynamics of a free-flying spacecraft carrying a tree of links on
 * revolute and prismatic joints (Hughes; Queen, London and Gonzalez, NASA GSFC).
 *
 * This header is the manual. Read it top to bottom.
 *
 * CONVENTIONS (one place for all of them)
 *  - Units: SI throughout: m, kg, s, rad, N, N m, kg m^2.
 *  - Bodies: body 0 is the free-flying base; links 1..N follow, each after its parent body
 *    (the parent of link k is body k-1 in a serial chain, msd_model_build; any body 0..k-1 in
 *    a tree, msd_model_build_tree). In C arrays that hold one entry per link, link k is at
 *    index k-1 (theta[0] is joint 1). Arrays that hold one entry per body use index k
 *    (0 = base). "The subtree of k" is body k and every body beyond it (its descendants).
 *  - Joints: joint k connects link k to its parent p. Revolute (msd_link.type 0, the
 *    default): theta_k is an angle (rad), its rate rad/s, its load a torque (N m). Prismatic:
 *    theta_k is a displacement along axis_k (m), its rate m/s, its load a force (N). Below,
 *    "joint angle" and "joint torque" mean the displacement and the force for a prismatic
 *    joint.
 *  - Frames: every body has a frame fixed in it. The frame of link k has its origin O_k at
 *    joint k. Vectors "in body k" are components in that frame; positions "from O_k".
 *  - Quaternions: scalar first, (w, x, y, z), Hamilton product, unit norm. A quaternion
 *    "a <- b" maps components in frame b to components in frame a: x_a = R(q) x_b.
 *  - Link k at joint angle theta maps link-k components to parent components by
 *    A_k = R(q_k) Rot(axis_k, theta_k); Rot is a right-handed rotation about the axis. Its
 *    origin is O_k = O_p + b_k (parent frame). A prismatic link keeps A_k = R(q_k) and slides:
 *    O_k = O_p + b_k + R(q_k) axis_k theta_k.
 *  - Generalised velocity V = [v_0; w_0; thetadot_1..N] where v_0 is the inertial velocity
 *    of O_0 and w_0 the inertial angular velocity of the base, both in base-frame components.
 *  - Momentum states p = [P_0; H_0; Ha_1..N] = M(theta) V: total linear momentum and total
 *    angular momentum about O_0 (base frame), and for every joint k the partial of the kinetic
 *    energy with respect to its rate: revolute, the angular momentum of the subtree of k about
 *    O_k projected on axis_k (N m s); prismatic, the subtree's linear momentum projected on
 *    axis_k (N s). Their time derivatives are derivatives of
 *    these components in the moving frames: dp/dt = M Vdot + (dM/dt) V, and the base force
 *    F_0 and moment G_0 (about O_0) and the joint torques enter dp/dt with unit coefficients.
 *    With reaction wheels, H_0 also holds the wheels' axial momenta sum h_i a_i, which are
 *    not part of M V (M is the (6 + N) matrix of the bodies; the wheels add their own states).
 *
 * THE LIBRARY: C11, libc and libm only; no heap, no global mutable state, no recursion.
 * All storage is in the structs below, sized by MSD_MAX_LINKS at compile time; users may put
 * every struct in static storage. Functions are re-entrant: distinct models/states/workspaces
 * may be used from distinct threads at once. Every function returns an msd_status, except
 * five that cannot fail (msd_capacity, msd_status_str, msd_status_name, msd_model_mass,
 * msd_step_options_default) and the load callbacks (int, 0 for success); on any error,
 * outputs and the caller's model and state are left untouched (one exception: msd_step's info
 * reports what a failed step spent, see there).
 *
 * STORAGE: msd_model and msd_work are laid out in msd_storage.h (included below) so that you
 * can allocate them; their fields are not API (read only what "READING A MODEL" lists, and
 * the workspace through the msd_work_* functions).
 *
 * ALIASING: which arguments may share memory.
 *  - A workspace belongs to the call: no other argument may share a byte with it. That is the
 *    msd_work of the functions that take one (msd_derivatives, msd_step, msd_rates_get,
 *    msd_base_position and the diagnostics) and the msd_urdf_parser of the URDF loaders. An
 *    input there would change while in use (loads = &work->loads would make the load
 *    callback's additions pile up in the caller's constant loads); an output there would
 *    overwrite what the workspace keeps (rates = &work->rates). Checked before anything is read
 *    or written: the byte range of every pointer argument (its type's size; n, 3 or (6 + n)^2
 *    doubles for arrays) is compared with [work, work + 1) as unsigned integers (uintptr_t);
 *    any overlap gives MSD_ERR_ALIAS. One exception: a loader's text may lie in the parser's
 *    own p->text (msd_urdf_load_file reads it there).
 *  - Apart from that, the functions of msd.h, msd_robotics.h and msd_gravity.h read all their
 *    inputs before they write an output (results are formed apart and copied out on success),
 *    so inputs and outputs may overlap in any way: in-place updates work, e.g.
 *    msd_derivatives(&m, &s, &l, &w, &s) (deriv = state), msd_state_set(&m, s.r_inertial,
 *    s.q_base, s.theta, &v, t, &s), msd_loads_add_force(&l, &m, k, p, l.force[k]).
 *    msd_model_build and msd_change_body may be given the model's own bodies.
 *    Not supported (not checked; the result is unspecified): outputs that overlap each other,
 *    and outputs inside a model passed as a const input (its fields are read-only).
 *  - The load callback receives &work->loads, &work->rates and the axial inertias of the
 *    evaluation in progress (all inside the workspace): it may pass them to any function that
 *    is not given that same workspace.
 *  - The msd_work_* functions read a const workspace: their outputs may not lie in it
 *    (MSD_ERR_ALIAS), nor the model.
 */
#ifndef MSD_H
#define MSD_H

#ifdef __cplusplus
extern "C" {
#endif

/* Capacity: the largest number of links a model may have. Override at build time with
 * -DMSD_MAX_LINKS=n (CMake option MSD_MAX_LINKS). The library and every user of the header
 * must agree on it: the CMake target and the pkg-config file pass the library's value on, and
 * msd_capacity() returns it so a program can check (MSD_CAPACITY_OK). */
#ifndef MSD_MAX_LINKS
#define MSD_MAX_LINKS 16
#endif
#if MSD_MAX_LINKS < 1
#error "MSD_MAX_LINKS must be at least 1"
#endif
/* Largest number of reaction wheels on the base (-DMSD_MAX_WHEELS=n). */
#ifndef MSD_MAX_WHEELS
#define MSD_MAX_WHEELS 4
#endif
#if MSD_MAX_WHEELS < 1
#error "MSD_MAX_WHEELS must be at least 1"
#endif

/* Largest number of degrees of freedom: 6 for the base plus one per link. */
#define MSD_MAX_DOF (6 + MSD_MAX_LINKS)
/* Default and largest sub-step cap of the adaptive RK45 step. */
#define MSD_DEFAULT_MAX_SUBSTEPS 16
#define MSD_MAX_SUBSTEPS_LIMIT 1000

/* Status codes. MSD_OK is 0; every other value is a specific failure. */
typedef enum msd_status {
    MSD_OK = 0,
    MSD_ERR_NULL,            /* a required pointer argument is NULL */
    MSD_ERR_LINK_COUNT,      /* number of links < 0 or > MSD_MAX_LINKS, or index out of range */
    MSD_ERR_MASS,            /* a body mass is not positive (msd_release: or the masses of the
                                remaining body and the part do not sum to the body's) */
    MSD_ERR_INERTIA,         /* an inertia is not symmetric, not positive definite, or breaks
                                the triangle inequality of its principal moments (msd_release:
                                or the first or second moments of the remaining body and the
                                part do not sum to the body's) */
    MSD_ERR_AXIS,            /* a joint axis is zero or far from unit length */
    MSD_ERR_QUATERNION,      /* a quaternion is far from unit norm (|1 - |q|| > 1e-6) */
    MSD_ERR_NONFINITE,       /* NaN or Inf in an input, or produced by the evaluation */
    MSD_ERR_SINGULAR,        /* the generalised mass matrix is not numerically positive definite */
    MSD_ERR_DT,              /* a time step that is not finite and positive, or a state's
                                clock remainder t_lo above |t| 2^-53 (THE CLOCK) */
    MSD_ERR_OPTION,          /* an option out of range (integrator method, tolerance, cap;
                                rate method; state form) */
    MSD_ERR_MODEL,           /* the model fails the checks made at every call (msd_model):
                                not built by msd_model_build, or a checked field changed */
    MSD_ERR_CALLBACK,        /* the user load callback returned a non-zero status */
    MSD_ERR_IO,              /* a file could not be opened, read or written */
    MSD_ERR_PARSE,           /* malformed input text (XML, scenario): see the error's line */
    MSD_ERR_UNSUPPORTED,     /* a valid construct msd does not support (e.g. a floating joint) */
    MSD_ERR_TOPOLOGY,        /* not a tree rooted at the base: a parent index out of range or
                                not before its child (msd_model_build_tree); URDF: a cycle, a
                                dangling or missing parent, two roots */
    MSD_ERR_MISSING,         /* a required element or attribute is missing */
    MSD_ERR_CAPACITY,        /* input larger than a documented fixed capacity (file size, names) */
    MSD_ERR_NOT_STEADY,      /* not a steady motion where one is required (second-order form:
                                joint rates not zero) */
    MSD_ERR_CONVERGENCE,     /* an iteration did not converge within its fixed bound (eigenvalues
                                of a defective, nilpotent-like matrix) */
    MSD_ERR_ALIAS,           /* an argument shares memory with a workspace (see ALIASING) */
    MSD_ERR_SIZE,            /* a matrix or array dimension out of range (msd_linalg.h: rows,
                                columns, row stride; a second-order form's f) */
    MSD_ERR_NO_EVALUATION,   /* msd_work_*: the workspace holds no complete evaluation of this
                                model (see "the last evaluation") */
    MSD_STATUS_COUNT         /* number of codes (not a status) */
} msd_status;

/* MSD_MAX_LINKS as the library was compiled. */
int msd_capacity(void);
/* True when this translation unit and the library agree on MSD_MAX_LINKS. */
#define MSD_CAPACITY_OK() (msd_capacity() == MSD_MAX_LINKS)

/* A short fixed English name of a status, e.g. "MSD_ERR_MASS: body mass is not positive".
 * Never NULL; unknown values give "unknown msd_status". */
const char *msd_status_str(msd_status s);
/* The enum identifier of a status, e.g. "MSD_ERR_MASS" (for logs and CSV). Never NULL; unknown
 * values give "MSD_STATUS_UNKNOWN". */
const char *msd_status_name(msd_status s);

/* A 3x3 matrix, row-major: m[row][col]. */
typedef struct msd_mat3 {
    double m[3][3];
} msd_mat3;

/* Longest body or joint name kept, including the terminating NUL. */
#define MSD_NAME_MAX 48

/* Mass properties of one rigid body, in its own frame. */
typedef struct msd_body {
    double mass;           /* kg, > 0 */
    double com[3];         /* centre of mass from the body-frame origin, m */
    double inertia[3][3];  /* inertia about the centre of mass, body axes, kg m^2; symmetric,
                              positive definite, principal moments obey the triangle inequality */
    char name[MSD_NAME_MAX]; /* optional name (URDF link name), NUL-terminated; "" if none */
} msd_body;

/* Kinds of joint. */
typedef enum msd_joint_type {
    MSD_JOINT_REVOLUTE = 0,  /* rotation about axis_k (the default of a zeroed msd_link) */
    MSD_JOINT_PRISMATIC = 1  /* translation along axis_k (link frame), no rotation */
} msd_joint_type;

/* One link: its body and the joint that connects it to its parent. A link body may have zero
 * mass and zero inertia (every entry exactly 0: the inner frame of a gimbal or a universal
 * joint built as joints in a row) when bodies beyond it carry mass: msd_model_build rejects a
 * subtree without mass (MSD_ERR_MASS) and a model whose mass matrix is singular at zero joint
 * angles (MSD_ERR_SINGULAR: a joint that moves nothing with inertia). */
typedef struct msd_link {
    msd_body body;         /* mass properties, link frame (origin at the joint) */
    double b[3];           /* joint location O_k from the parent's origin O_p, parent frame, m
                              (prismatic: at zero displacement) */
    double q[4];           /* fixed rotation parent <- link at theta = 0, scalar first */
    double axis[3];        /* joint axis in the link frame (normalised by msd_model_build) */
    double spring_k;       /* joint spring stiffness, N m/rad (prismatic N/m; 0 = none);
                              torque (force) -k (theta - theta0) */
    double spring_theta0;  /* spring neutral angle, rad (prismatic: displacement, m) */
    double damper_c;       /* joint viscous damping, N m s/rad (prismatic N s/m; 0 = none);
                              torque (force) -c thetadot */
    char joint_name[MSD_NAME_MAX]; /* optional joint name (URDF), NUL-terminated; "" if none */
    msd_joint_type type;   /* revolute (0, the default) or prismatic */
} msd_link;

/* How the rates are recovered from the momenta (msd_model_set_rates_method). */
typedef enum msd_rates_method {
    MSD_RATES_AUTO = 0,        /* the faster of the two for the model's N and depth (the
                                  default; see MSD_ARTICULATED_FROM_N) */
    MSD_RATES_CHOLESKY = 1,    /* the paper's: form M (O(N^2)), factor it (O(N^3)), solve */
    MSD_RATES_ARTICULATED = 2  /* articulated-body factorisation, O(N): M V = p solved in one
                                  inward and one outward pass without forming M */
} msd_rates_method;

/* MSD_RATES_AUTO uses the articulated path for a model of at least MSD_ARTICULATED_FROM_N
 * links whose depth (the most joints between the base and a body) is at least
 * MSD_ARTICULATED_FROM_DEPTH, the Cholesky path otherwise (measured crossovers,
 * bench/RESULTS.md: the tree factorisation's cost follows the depth). A chain's depth is its
 * N: chains switch at N = 11. */
#define MSD_ARTICULATED_FROM_N 11
#define MSD_ARTICULATED_FROM_DEPTH 8

/* The snapping tolerance of the internal frames (READING A MODEL, "THE MODEL AS GIVEN"):
 * 4 ulp of 1 (4 DBL_EPSILON). */
#define MSD_SNAP_TOL 8.8817841970012523e-16

/* The two choices of momentum states (msd_model_set_form; docs/orbit_form.md).
 *  PAPER: the paper's states: P0, H0 about O_0 in the base frame, Ha_k, O_0's position.
 *  ORBIT: momentum-exact and orbit-separated: the system centre of mass and the total momenta
 *         in inertial components, and axial momenta of the motion relative to the centre of mass.
 *         With no external loads the total momenta are constant to the bit under any step, and
 *         a uniform velocity of the whole system (orbital speed) does not enter the internal
 *         motion at all. Use it for anything in orbit and for long free-floating runs. */
typedef enum msd_form {
    MSD_FORM_PAPER = 0,
    MSD_FORM_ORBIT = 1
} msd_form;

/* The state of the system at one time. Also used to hold a state derivative (each field then
 * holds the time derivative of that field; t holds 1). The meaning of P0, H0, Ha, r_inertial
 * depends on form:                 PAPER                                ORBIT
 *   P0          total linear momentum, base frame        same, inertial frame (P_I)
 *   H0          angular momentum about O_0, base frame   about the centre of mass, inertial (L_I)
 *   Ha[k-1]     a_k . H_k (about O_k)                    the same for velocities relative to
 *                                                        the centre of mass (Ha'_k)
 *   r_inertial  position of O_0, inertial                position of the centre of mass, inertial */
typedef struct msd_state {
    double t;                        /* time, s */
    msd_form form;                   /* form of the fields below */
    double P0[3];                    /* N s (see above) */
    double H0[3];                    /* N m s (see above) */
    double Ha[MSD_MAX_LINKS];        /* N m s (index k-1; see above) */
    double r_inertial[3];            /* m (see above) */
    double q_base[4];                /* attitude, inertial <- base, scalar first */
    double theta[MSD_MAX_LINKS];     /* joint angles, rad (index k-1) */
    double hw[MSD_MAX_WHEELS];       /* wheel axial angular momenta J_i (a_i . w_0 + Omega_i),
                                        N m s (both forms; they are included in H0) */
    double t_lo;                     /* the clock's remainder, s: the time is t + t_lo exactly
                                        (|t_lo| <= ulp(t) / 2; see THE CLOCK) */
} msd_state;

/* THE CLOCK. msd_step advances the time by compensated summation: t and t_lo together hold
 * the sum of the initial time and every dt taken, to about u^2 relative (u = 2^-53), and t is
 * that sum rounded to a double, so that after any number of steps t is within an ulp of the
 * exact sum of the dt's (10^7 steps of 0.000625 s: repeated addition is 8.6e-7 s off). The
 * time of an evaluation inside a step (what a load callback or the joint controller sees) is
 * t + (t_lo + c dt) rounded once. msd_state_set sets t_lo = 0, and every function that
 * returns a changed state keeps t_lo; a program that writes t itself must write t_lo = 0
 * (the time is then t exactly). Every function taking a state checks t_lo: NaN or Inf is
 * MSD_ERR_NONFINITE, |t_lo| > |t| 2^-53 is MSD_ERR_DT (a stale remainder, or an
 * uninitialised one in a program that fills the fields one by one; a remainder msd_step made
 * is at most half an ulp of t, never above that bound, which is half an ulp to one ulp). A state derivative has
 * t = 1 and t_lo = 0. */

/* Generalised velocity V. */
typedef struct msd_rates {
    double v_base[3];                /* inertial velocity of O_0, base frame, m/s */
    double w_base[3];                /* inertial angular velocity of the base, base frame, rad/s */
    double thetadot[MSD_MAX_LINKS];  /* joint rates, rad/s (index k-1) */
    double wheel_rate[MSD_MAX_WHEELS]; /* wheel spin rates relative to the base, rad/s */
} msd_rates;

/* ---- the model and the workspace ---- */

/* A validated model. Its layout is in msd_storage.h (storage you allocate, statically if you
 * like). Fill it only with msd_model_build and the functions below that take a msd_model *;
 * never write a field.
 *
 * READING A MODEL: these fields are API (stable; read-only; per-link arrays as in CONVENTIONS):
 *   int n                              number of links, 0..MSD_MAX_LINKS
 *   msd_body base                      the base body, as given
 *   msd_link link[MSD_MAX_LINKS]       links 1..n at indices 0..n-1, as given (axis and q
 *                                      normalised)
 *   int parent[MSD_MAX_LINKS + 1]      parent body of body k (index k = 1..n; parent[0] = -1)
 *   msd_rates_method rates_method      the rate method in use: CHOLESKY or ARTICULATED (never AUTO)
 *   msd_form form                      the form msd_state_set gives to new states
 *   int n_wheels                       number of reaction wheels, 0..MSD_MAX_WHEELS
 *   double wheel_axis[MSD_MAX_WHEELS][3]   unit spin axis of wheel i, base frame
 *   double wheel_inertia[MSD_MAX_WHEELS]   its axial inertia, kg m^2
 *   double wheel_friction[MSD_MAX_WHEELS]  its viscous friction, N m s
 *   double frame_snap                  the largest change, at most MSD_SNAP_TOL, that snapping
 *                                      made to one cosine or sine of the internal frames (0
 *                                      when nothing was snapped; see below)
 * The total mass is msd_model_mass(model). Every other field is storage.
 *
 * THE MODEL AS GIVEN. msd_model_build rewrites each joint's fixed rotation R(q_k) in an
 * internal normal form (msd_storage.h) that reproduces R(q_k) Rot(axis_k, theta) to a few ulp
 * for every theta and every geometry, nearly parallel or antiparallel consecutive axes
 * included. One change is made on purpose: a turn of the normal form whose cosine or sine is
 * within MSD_SNAP_TOL (4 ulp of 1) of 0 is made exact (that one 0, the other +-1), so that
 * rotations of 0, +-90 and 180 deg written in doubles (pi/2 has cos 6.1e-17) take the
 * exact-turn paths; the largest such change is model->frame_snap. A rotation further from an
 * exact turn (a CAD export's 1.5707963, whose cosine is 2.7e-8) is simulated as given. Joint axes are never snapped: an
 * axis is a coordinate axis only when its other two components are exactly 0.
 *
 * What every function checks of a model at each call (MSD_ERR_MODEL otherwise; O(N), about
 * 1 % of an evaluation): that msd_model_build made it; n, n_wheels, rates_method and form in
 * range; the body masses as built (a body mass changed without a rebuild is caught); every
 * wheel's inertia positive and finite and its friction finite and >= 0; the kinds and scales
 * of the precomputed constants in range (msd_storage.h lists them). Nothing else is checked at
 * each call (the bodies' com and inertia, the joints' b, q, axis, springs and dampers, the
 * wheel axes, the other precomputed constants): a NaN or Inf there makes an evaluation return
 * MSD_ERR_NONFINITE or MSD_ERR_SINGULAR (every result is checked finite); a finite wrong value
 * is not detected. */
typedef struct msd_model msd_model;

/* The workspace of derivative evaluations (msd_derivatives, msd_step, the diagnostics). Its
 * layout is in msd_storage.h (storage). One per thread; no need to initialise it. What a
 * program needs of the last evaluation is returned by the msd_work_* functions below, in user
 * frames; nothing in it is read directly. */
typedef struct msd_work msd_work;

struct msd_loads;

/* A user load callback, called at every derivative evaluation (every RK stage) with the
 * stage's state (finite; its attitude quaternion normalised: the stages of a step leave it
 * slightly off unit norm), the rates recovered from it (finite) and Ja: the n composite axial
 * inertias J^a_k of the evaluation in progress (kg m^2, index k-1; what msd_axial_inertias
 * gives at the stage's angles), or NULL when they were not formed (the articulated path, and
 * the msd_robotics.h functions, which call the callback at the states they are given). It
 * ADDS loads into *loads, which holds a copy of the constant loads given to the step. Return 0
 * for success; any other value aborts the evaluation with MSD_ERR_CALLBACK.
 * It must not modify the model or the state. In the ORBIT form the state's r_inertial is the
 * centre of mass (msd_base_position gives O_0). */
typedef int (*msd_load_fn)(const msd_model *model, const msd_state *state,
                           const msd_rates *rates, const double *Ja, struct msd_loads *loads,
                           void *user);

/* The derivative of a load callback's additions, for msd_linearize and msd_step_jacobians
 * (optional; msd_linearize.h, "A CALLBACK'S DERIVATIVES"): into *dloads (zeroed by the caller)
 * the derivative of what the callback adds with respect to one entry, column, of msd_linearize's
 * state x (0..nx-1) or input u (nx..nx+nu-1), at the state and rates the callback saw. Return 0
 * when given, 1 when not (that column is then differenced), any other value for an error
 * (MSD_ERR_CALLBACK). msd_step and msd_derivatives never call it. */
typedef int (*msd_load_tangent_fn)(const msd_model *model, const msd_state *state,
                                   const msd_rates *rates, int column,
                                   struct msd_loads *dloads, void *user);

/* Loads on the system. Zero them with msd_loads_zero, then add to them. All external loads
 * are kept per body as a force and a moment about the body origin (paper G_k^ext), so any
 * number of forces at any points may be accumulated with msd_loads_add_force. */
typedef struct msd_loads {
    double force[MSD_MAX_LINKS + 1][3];  /* external force on body k, body-k frame, N */
    double moment[MSD_MAX_LINKS + 1][3]; /* external moment on body k about O_k, body-k frame, N m */
    double accel_inertial[3];            /* a uniform acceleration field acting on every body at
                                            its centre of mass (e.g. gravity at the system's
                                            centre of mass), inertial components, m/s^2: applied
                                            analytically, so it never cancels against the tidal
                                            forces in force[] (and in the ORBIT form it moves
                                            only the centre of mass) */
    double u_wheel[MSD_MAX_WHEELS];      /* wheel motor torques about the wheel axes, N m (the
                                            base feels the reaction) */
    double u[MSD_MAX_LINKS];             /* joint motor torque on link k about axis_k, applied
                                            by its parent (which feels the reaction), N m
                                            (prismatic: a force along axis_k, N) (index k-1) */
    msd_load_fn callback;                /* optional, may be NULL */
    void *user;                          /* passed to callback (and to tangent) */
    msd_load_tangent_fn tangent;         /* optional, may be NULL: the callback's derivatives */
} msd_loads;

/* The storage layouts of msd_model and msd_work (STORAGE, NOT API: allocate, do not read). */
#include "msd_storage.h"

/* Integrators of msd_step. */
typedef enum msd_method {
    MSD_RK4 = 0,     /* classic 4th-order Runge-Kutta, 4 evaluations per step */
    MSD_RK45 = 1     /* Dormand-Prince 5(4) pair, 7 evaluations per (sub-)step, error estimate */
} msd_method;

/* Options of msd_step. Zero-initialise, then set; msd_step_options_default gives RK4. */
typedef struct msd_step_options {
    msd_method method;
    int adaptive;        /* RK45 only: 0 = one step of exactly dt; 1 = sub-step inside dt to
                            meet tol */
    double tol;          /* RK45 adaptive: error tolerance, relative and absolute, per
                            component: |err_i| <= tol (1 + |y_i|) in RMS; (0, 1) */
    int max_substeps;    /* RK45 adaptive: cap on sub-step attempts per call, 1..MSD_MAX_SUBSTEPS_LIMIT
                            (0 means MSD_DEFAULT_MAX_SUBSTEPS). The last allowed attempt covers the
                            rest of dt and is accepted whatever its error (unless it overflows,
                            see msd_step): cost is bounded, a call makes at most
                            1 + 6 max_substeps derivative evaluations, success or failure. */
} msd_step_options;

/* What one msd_step did, or spent before it failed (msd_step says when it is written). */
typedef struct msd_step_info {
    int evaluations;     /* derivative evaluations made (started: a failed one counts) */
    int substeps;        /* sub-steps accepted (1 for RK4 and non-adaptive RK45; on failure,
                            those accepted before it, whose results are discarded) */
    int rejected;        /* sub-steps rejected (adaptive RK45: above tolerance or overflowed) */
    int cap_hit;         /* 1 if the sub-step cap forced acceptance of a step above tolerance,
                            or (failure) left no shorter sub-step to retry one that overflowed */
    double err_norm;     /* RK45: largest scaled RMS error norm of the accepted sub-steps
                            (<= 1 means within tol); RK4: 0 */
    double err_max;      /* RK45: largest absolute component of the error estimate; RK4: 0 */
} msd_step_info;

/* ---- model ---- */

/* Validate and build a model of a serial chain from a base body and n links (links[0] is link
 * 1, the parent of link k is body k-1; links may be NULL when n = 0). Each axis may have any
 * finite length above 1e-9 and is normalised; each q must be within 1e-6 of unit norm and is
 * normalised; a joint type out of range is MSD_ERR_OPTION. Precomputes the constants.
 * On error *model is untouched. */
msd_status msd_model_build(msd_model *model, const msd_body *base, const msd_link *links, int n);

/* The same for a tree: parent[k-1] is the parent body of link k, 0 (the base) .. k-1
 * (MSD_ERR_TOPOLOGY otherwise: every parent comes before its children, so there is no
 * cycle). parent may be NULL: the serial chain, as msd_model_build (the same model, bit for
 * bit, as for parent[k-1] = k-1). */
msd_status msd_model_build_tree(msd_model *model, const msd_body *base, const msd_link *links,
                                const int *parent, int n);

/* Which body the inputs of msd_model_build_tree fail on, for a message that names it (a joint,
 * a link): returns what msd_model_build_tree would return and sets *body to the link k = 1..n
 * (its joint: MSD_ERR_TOPOLOGY, MSD_ERR_AXIS, MSD_ERR_OPTION, MSD_ERR_QUATERNION; its body:
 * MSD_ERR_MASS for a massless subtree (the innermost such link), MSD_ERR_INERTIA; either:
 * MSD_ERR_NONFINITE for a NaN or Inf in it; MSD_ERR_SINGULAR: the joint whose pivot failed in
 * the factorisation at zero angles, one of the joints that move the same inertia), 0 for the
 * base, -1 on success or when the error is about no one body (MSD_ERR_NULL,
 * MSD_ERR_LINK_COUNT, MSD_ERR_NONFINITE of constants that overflow). body may not be NULL (MSD_ERR_NULL). Builds
 * nothing (a model on the stack). */
msd_status msd_model_diagnose(const msd_body *base, const msd_link *links, const int *parent,
                              int n, int *body);

/* Add a reaction wheel to a built model (before states are set): spin axis in the base frame
 * (any finite non-zero length; normalised), axial inertia > 0 (kg m^2; the base's inertia must
 * already hold the wheel's transverse inertia and not its axial one), viscous friction >= 0
 * (N m s). MSD_ERR_CAPACITY beyond MSD_MAX_WHEELS. */
msd_status msd_model_add_wheel(msd_model *model, const double axis[3], double inertia,
                               double friction);

/* Rebuild a built model from a base and n links (msd_model_build's rules; they may be the
 * model's own fields, e.g. &model->base and model->link with one body edited), keeping its
 * topology (a tree keeps its parents: n must then be the model's n, MSD_ERR_TOPOLOGY
 * otherwise; a chain stays a chain of any n) and what was
 * set on the model after msd_model_build: its wheels (axes, inertias, frictions, bit for bit),
 * its form and its rate method (as chosen: after a change of n, msd_model_set_rates_method
 * with MSD_RATES_AUTO chooses again). msd_model_build itself starts a model afresh: no wheels,
 * PAPER form, AUTO rates. On error *model is untouched. */
msd_status msd_model_rebuild(msd_model *model, const msd_body *base, const msd_link *links,
                             int n);

/* ---- mass changes: capture, release, fuel use ---- */

/* How msd_change_body treats the motion. */
typedef enum msd_change_mode {
    MSD_CHANGE_KEEP_RATES = 0,   /* a commanded change: positions and rates kept, momenta follow */
    MSD_CHANGE_KEEP_MOMENTA = 1  /* an impulse-free internal change: the momentum states (of the
                                    paper form) kept, rates follow */
} msd_change_mode;

/* Replace the mass properties of body k (0 = base) between steps (e.g. a fuel tank draining,
 * a payload stowed). props must pass msd_model_build's rules (MSD_ERR_NONFINITE, MSD_ERR_MASS,
 * MSD_ERR_INERTIA). The model is rebuilt as by msd_model_rebuild (wheels, form and rate method
 * kept) and the state updated (the wheels' momenta kept: exactly with KEEP_MOMENTA, to
 * round-off with KEEP_RATES); on error both are untouched. */
msd_status msd_change_body(msd_model *model, msd_state *state, int body, const msd_body *props,
                           msd_change_mode mode);

/* Inelastic capture: a free rigid target (mass properties in body k's frame: centre of mass from
 * O_k, inertia about its centre of mass in body-k axes, at the instant of capture) moving with
 * inertial velocity v (its centre of mass) and angular velocity w (both inertial components) is
 * rigidly attached to body k. The target must pass msd_model_build's rules for a body
 * (MSD_ERR_NONFINITE, MSD_ERR_MASS, MSD_ERR_INERTIA), and so must the merged body. The combined
 * system's inertial linear and angular momentum equal the sum before; body k's properties
 * become the merged ones. On error the model and state are untouched. */
msd_status msd_capture(msd_model *model, msd_state *state, int body, const msd_body *target,
                       const double v_inertial[3], const double w_inertial[3]);

/* Release: the part of body k with mass properties part (body-k frame) separates with the
 * velocity it has as part of body k (returned: its centre of mass velocity and its angular
 * velocity, inertial components; may be NULL); body k keeps remaining. Both must pass
 * msd_model_build's rules for a body (MSD_ERR_NONFINITE, MSD_ERR_MASS, MSD_ERR_INERTIA), and
 * remaining + part must be body k: the masses to 1e-9 of the body's (MSD_ERR_MASS, e.g. a part
 * heavier than the body), the first moments m c and the second moments about O_k to 1e-9 of
 * the sums of their magnitudes (MSD_ERR_INERTIA; MSD_ERR_NONFINITE if they overflow). The
 * momenta of the system and the part sum to those before. On error the model, state and
 * outputs are untouched. */
msd_status msd_release(msd_model *model, msd_state *state, int body, const msd_body *remaining,
                       const msd_body *part, double v_inertial[3], double w_inertial[3]);

/* Total mass of the system, kg. */
double msd_model_mass(const msd_model *model);

/* Choose how rates are recovered from momenta (see msd_rates_method); both give the same
 * rates to round-off (tested to 1e-12). AUTO picks by N and depth (MSD_ARTICULATED_FROM_N). */
msd_status msd_model_set_rates_method(msd_model *model, msd_rates_method method);

/* A_k = R(q_k) Rot(axis_k, theta) in the user's frames (link k -> parent), k = 1..n. */
msd_status msd_joint_rotation(const msd_model *model, int k, double theta, double A[3][3]);

/* ---- state and rates ---- */

/* The form msd_state_set gives to new states (MSD_FORM_PAPER by default). */
msd_status msd_model_set_form(msd_model *model, msd_form form);

/* Set a state from positions and rates: position of O_0 (inertial), attitude (inertial <-
 * base; its norm must be 1 within 1e-6, MSD_ERR_QUATERNION otherwise, and it is normalised
 * here), joint angles (n entries, may be NULL for all zero), rates (may be NULL for rest),
 * time t (t_lo is set to 0: THE CLOCK). Computes the momentum states of the model's form. The inputs may be fields
 * of *state itself (new rates at the same positions: msd_state_set(&m, s.r_inertial,
 * s.q_base, s.theta, &v, s.t, &s)). */
msd_status msd_state_set(const msd_model *model, const double r_inertial[3],
                         const double q_base[4], const double *theta, const msd_rates *rates,
                         double t, msd_state *state);

/* Convert a state to the other form (same physical state; exact to round-off), in place. */
msd_status msd_state_convert(const msd_model *model, msd_state *state, msd_form form);

/* Inertial position of the base origin O_0, for a state of either form. work may be NULL;
 * when given, no other argument may lie in it (MSD_ERR_ALIAS). r0_inertial may be
 * state->r_inertial. */
msd_status msd_base_position(const msd_model *model, const msd_state *state, msd_work *work,
                             double r0_inertial[3]);

/* Recover the rates from a state: V = M^{-1} p (Cholesky or articulated). work may be NULL
 * (a local workspace is used, on the stack); when given, no other argument may lie in it:
 * rates = &work->rates gives MSD_ERR_ALIAS (work->rates holds the result anyway). */
msd_status msd_rates_get(const msd_model *model, const msd_state *state, msd_work *work,
                         msd_rates *rates);

/* ---- loads ---- */

/* Zero all loads and clear the callback. */
msd_status msd_loads_zero(msd_loads *loads);
/* Add a force on body k (0 = base) applied at a point of it; both in body-k frame, the
 * point from O_k. point and force may lie in *loads (e.g. force = loads->force[k] doubles
 * it). */
msd_status msd_loads_add_force(msd_loads *loads, const msd_model *model, int body,
                               const double point[3], const double force[3]);
/* Add a couple (free moment) on body k, body-k frame. */
msd_status msd_loads_add_couple(msd_loads *loads, const msd_model *model, int body,
                                const double couple[3]);

/* ---- dynamics ---- */

/* State derivative (docs/equations.md): rotations, composite mass properties, mass matrix,
 * Cholesky rate recovery, outward velocities, inward momenta and loads, momentum and
 * kinematic derivatives. loads may be NULL (no loads). The workspace then holds the
 * evaluation (msd_work_*). deriv may be state (the derivative replaces the state). No other
 * argument may lie in *work: loads = &work->loads (storage: where the workspace keeps the
 * evaluation's loads) gives MSD_ERR_ALIAS; msd_work_loads gives a copy. */
msd_status msd_derivatives(const msd_model *model, const msd_state *state,
                           const msd_loads *loads, msd_work *work, msd_state *deriv);

/* Default options: RK4. */
msd_step_options msd_step_options_default(void);

/* Advance *state by exactly dt with the chosen integrator and renormalise the attitude
 * quaternion. loads may be NULL; opts may be NULL (RK4); info may be NULL. The constant loads
 * are held over the step; the callback is evaluated at every stage (never at a stage state
 * that is not finite, nor with rates that are not). *state is updated in place; no argument
 * may lie in *work (MSD_ERR_ALIAS: loads = &work->loads would make the callback's additions
 * pile up in the constant loads).
 * Adaptive RK45: a trial sub-step that overflows (a stage state, a stage derivative or the
 * error estimate not finite) is rejected like one above tolerance and retried 5 times
 * shorter, but not shorter than the sub-step that still reaches dt within the cap (the rest
 * of dt over the attempts left). Only a trial that overflows at or below that sub-step fails
 * the call (MSD_ERR_NONFINITE, cap_hit 1): so does the last attempt, which must cover the
 * rest of dt. A derivative at *state itself that is not finite, a singular mass matrix or a
 * failing callback fail the call at once; RK4 and fixed-step RK45 make no retry.
 * On error *state is untouched. Errors found before any evaluation (MSD_ERR_NULL, _MODEL,
 * _ALIAS, a bad state, _DT, _OPTION, and MSD_ERR_NONFINITE for an end time t + dt that
 * overflows) leave *info untouched too. Once the step has evaluated, *info is written on
 * success and on failure with what the call spent (a real-time loop knows the cost of a failed
 * call): the evaluations started (each calls the load callback once, unless its mass matrix
 * was singular or its rates not finite), the sub-steps accepted and rejected, cap_hit. */
msd_status msd_step(const msd_model *model, msd_state *state, const msd_loads *loads, double dt,
                    const msd_step_options *opts, msd_work *work, msd_step_info *info);

/* ---- diagnostics ---- */

/* In the diagnostics below, work may be NULL (a local workspace is used, on the stack); when
 * given, no other argument may lie in it (MSD_ERR_ALIAS). Results that overflow give
 * MSD_ERR_NONFINITE. */

/* Kinetic energy 1/2 V^T M V, J. */
msd_status msd_kinetic_energy(const msd_model *model, const msd_state *state, msd_work *work,
                              double *energy);
/* Total linear momentum (N s) and angular momentum about the inertial origin (N m s), both in
 * inertial components. Either output may be NULL. */
msd_status msd_momentum_inertial(const msd_model *model, const msd_state *state,
                                 double p_inertial[3], double h_inertial[3]);
/* System centre of mass from O_0 in base frame (m) and its inertial velocity in base frame
 * (m/s) (paper Eq. 43). Either output may be NULL. */
msd_status msd_center_of_mass(const msd_model *model, const msd_state *state, msd_work *work,
                              double r_cm_base[3], double v_cm_base[3]);
/* Composite axial inertias J^a_k = a_k^T J_k a_k (the subtree of k about joint k's axis,
 * kg m^2; for a prismatic joint the subtree's mass M_k, kg), n entries, at the state's joint
 * angles: the diagonal of the joint block of M, what the joint controller scales by (paper
 * Eqs. 44-45). O(N). */
msd_status msd_axial_inertias(const msd_model *model, const msd_state *state, msd_work *work,
                              double *Ja);

/* The generalised mass matrix at the state's joint angles, row-major into m (dof*dof doubles,
 * dof = 6 + n, ld = dof). */
msd_status msd_mass_matrix(const msd_model *model, const msd_state *state, msd_work *work,
                           double *m);

/* How well posed the model is at the state's joint angles: the 1-norm condition number of M,
 * kappa_1 = ||M||_1 ||M^-1||_1, from one factorisation of M and one triangular solve per
 * column of M^-1, which give both outputs (O(dof^3) in all: 2.3 to 5.1 times an evaluation for
 * N = 1..16, `msd_bench --condition`, bench/RESULTS.md "Condition numbers"); computed in doubles,
 * so it is accurate to about kappa_1 * 1e-16 relative (the exact value is meaningless beyond
 * 1e16 anyway).
 *   cond_scaled  of D^-1/2 M D^-1/2 (D = diag(M)): independent of the units, and what limits
 *                the accuracy of the rates: expect relative errors of about
 *                cond_scaled * 1e-16 in the rates and accelerations. A light body at the tip
 *                does not raise it; two joints that move the bodies alike (one axis through
 *                one point with a light body between them) do, as 1 / that body's mass.
 *                Random arms of 1..16 links: 10 to 1e5. Above 1e10 the rates keep few digits.
 *   cond         of M itself, in SI units (its rows mix kg, kg m and kg m^2: it changes with
 *                the length unit).
 * Either output may be NULL, not both (MSD_ERR_NULL). MSD_ERR_SINGULAR when M is not
 * numerically positive definite (the factorisation's test, as msd_state_set's). */
msd_status msd_mass_matrix_condition(const msd_model *model, const msd_state *state,
                                     msd_work *work, double *cond_scaled, double *cond);

/* ---- the last evaluation: what a workspace holds, in user frames ---- */

/* A workspace holds an evaluation of a model from the moment msd_derivatives or msd_step
 * completes a derivative evaluation of that model (the same object: the address is checked)
 * until the next call that writes the workspace. In msd_step the last evaluation is that of
 * its last RK stage, whose state is not the step's end state. Without one (a workspace never
 * evaluated, last given to msd_rates_get, to a diagnostic or (ORBIT form) to msd_base_position,
 * or whose last evaluation failed; another model, even a copy; a model whose number of links
 * or wheels has changed since (a rebuild, msd_model_add_wheel); a zeroed or garbage workspace)
 * these functions return MSD_ERR_NO_EVALUATION. Other changes of a model in place since
 * (msd_change_body, msd_capture, msd_release, a rebuild with the same n) are not detected:
 * read before changing it. The checks,
 * in order: the model (MSD_ERR_NULL, MSD_ERR_MODEL), a NULL workspace or output
 * (MSD_ERR_NULL), an output or the model inside the workspace (MSD_ERR_ALIAS), the body index
 * (MSD_ERR_LINK_COUNT), then the evaluation; a result that is not finite (rates or velocities
 * that overflow, e.g. ORBIT-form v_0 = v' + v_cm, which the dynamics do not use) is
 * MSD_ERR_NONFINITE, as msd_rates_get gives for the same state; nothing is written on error. Both forms give the
 * same physical quantities (inertial velocities, also in the ORBIT form). Entries past n (and
 * past n_wheels) are zero. */

/* The rates of the evaluated state (what the load callback received). */
msd_status msd_work_rates(const msd_model *model, const msd_work *work, msd_rates *rates);

/* The n composite axial inertias J^a_k at the evaluated state's joint angles (kg m^2, index
 * k-1): the same bits as msd_axial_inertias at those angles and as the callback's Ja. Formed
 * here from the evaluation's joint rotations, on both rate paths (O(N); a workspace copy on
 * the stack: sizeof(msd_work), about 26 KB at MSD_MAX_LINKS 16). */
msd_status msd_work_axial_inertias(const msd_model *model, const msd_work *work, double *Ja);

/* Velocities of body k (0 = base, 1..n): w_link, its inertial angular velocity, and v_link, the
 * inertial velocity of its origin O_k, both in body-k frame components (rad/s, m/s). Either
 * output may be NULL. MSD_ERR_LINK_COUNT for k outside 0..n. */
msd_status msd_work_body_velocity(const msd_model *model, const msd_work *work, int body,
                                  double w_link[3], double v_link[3]);

/* The loads the evaluation applied: the constant loads it was given plus what the callback
 * added, with callback, user and tangent set to NULL (given back as constant loads at the
 * same state, they reproduce the evaluation without calling the callback); all zero when it
 * was given no loads. Joint springs and dampers are not loads (msd_link). */
msd_status msd_work_loads(const msd_model *model, const msd_work *work, msd_loads *loads);

#ifdef __cplusplus
}
#endif
#endif /* MSD_H */
