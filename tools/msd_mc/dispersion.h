/* dispersion.h - the msd-mc dispersion file, its counter-based generator and the sampled
 * models and scenarios. This comment is the manual of the format.
 *
 * FORMAT. Line-oriented text like the msd-sim scenario: '#' starts a comment, blank lines are
 * ignored, tokens are separated by spaces or tabs, keywords are case-sensitive, numbers are
 * decimal, [+-]digits[.digits][(e|E)[+-]digits] (no hexadecimal floats, no nan; "inf" and
 * "-inf" only where a bound may be infinite).
 *
 *   seed S                        the campaign seed: an unsigned 64-bit integer (decimal or
 *                                 0x hex); required (msd-mc --seed overrides it)
 *   runs N                        optional: the campaign's size, runs 0..N-1 (the default of
 *                                 msd-mc --runs)
 *   PARAMETER MODE DISTRIBUTION ARGS...
 *
 * MODE says how the random variable X of the distribution changes the nominal value v0 (the
 * model's or the base scenario's):
 *   add   v = v0 + X              (X in the parameter's unit: m, kg, rad, rad/s, ...)
 *   rel   v = v0 (1 + X)          (X relative: "rel uniform -0.05 0.05" is +-5 %)
 *   set   v = X                   (the nominal is ignored)
 * DISTRIBUTION of X:
 *   uniform LO HI                 uniform on [LO, HI], LO < HI
 *   normal MEAN SIGMA             Gaussian, SIGMA >= 0
 *   truncnormal MEAN SIGMA LO HI  Gaussian of MEAN and SIGMA > 0 restricted to [LO, HI],
 *                                 LO < HI; a bound may be -inf or inf (one-sided)
 * Every sampled value is finite: a line whose draws could overflow is refused at its line
 * (uniform with HI - LO beyond the double range; any distribution whose range, X within
 * [LO, HI], MEAN +- 12 SIGMA, or a one-sided tail's bound + 37 SIGMA, gives an infinite v
 * through the mode), before any run.
 *
 * PARAMETERS. B is a body (0 = base, 1..n links), J a joint/link 1..n, C a component x, y or z,
 * I the I-th "control point" line (1-based), L the L-th "force"/"couple" line (1-based), W
 * the W-th "wheel" line, E the E-th event (capture, release, mass_change) line. An
 * index '*' stands for all of them (for B: the links 1..n, not the base), and each gets its
 * own independent draw. B and J may also be names, as in the scenario (scenario.h): B a link
 * name (msd_body.name), J a joint name (msd_link.joint_name), resolved against the model; an
 * unknown or ambiguous name is an error at its line; digits are always an index, and a name
 * holding a '.' cannot be given (use its index). A name stands for its index: the parameter's
 * canonical name, its column and its draws are those of the index ("theta.left_elbow" of
 * joint 3 is "theta.3"). Units: a revolute joint's angle, rate, torque, spring and damper in
 * rad, rad/s, N m, N m/rad, N m s/rad; a prismatic joint's in m, m/s, N, N/m, N s/m. Model
 * (from the URDF):
 *   mass.B                        body mass, kg
 *   com.B.C                       centre of mass, body frame, m
 *   inertia.B.scale               factor on the whole inertia tensor (nominal 1)
 *   inertia.B.p1 .p2 .p3          principal moments, ascending (kg m^2), about the same axes
 *   inertia.B.rx .ry .rz          rotation vector (rad, body axes) turning the inertia's
 *                                 principal axes: I' = R I R^T (nominal 0)
 *   b.J.C                         joint J's location in its parent's frame, m
 *   damping.J  spring_k.J  spring_theta0.J   joint damper and spring (the units above)
 * Initial state and scenario (from the base scenario):
 *   position.C  velocity.C  angular_velocity.C    initial base position, velocity, rate
 *   attitude.C                    rotation vector r (rad, base axes) applied to the initial
 *                                 attitude: q = q0 * q(r), q(r) the turn by |r| about r
 *                                 (nominal 0)
 *   theta.J  thetadot.J           initial joint positions and rates (rad, rad/s; m, m/s)
 *   control.wn.J  control.zeta.J  joint-controller natural frequency and damping ratio
 *   control.u_max.J  control.rate_max.J  control.accel_max.J   controller limits (a nominal
 *                                 of inf, "no limit", can only be 'set')
 *   point.I.t                     time of control point I, s
 *   point.I.J                     set point of joint J in control point I, rad (m)
 *   load.L.t0 .t1                 time window of load L
 *   load.L.x .y .z                its force (N) or couple (N m) components
 *   load.L.px .py .pz             a force's point of application
 *   orbit.a .e .i .node .arg .nu  the elements of the scenario's "orbit" line (a: its A, the
 *                                 semi-major axis or the altitude as that line gives it, m;
 *                                 angles deg); a sampled eccentricity outside [0, 1) or a
 *                                 periapsis at or below the centre makes the run invalid_state
 *   wheel.W.inertia .friction .speed   wheel W's axial inertia (kg m^2), friction (N m s) and
 *                                 initial speed (rad/s); W the W-th "wheel" line
 *   event.E.t                     time of event E (the E-th capture, release or mass_change
 *                                 line), s; events are applied in the order of their sampled
 *                                 times
 *   event.E.mass                  a capture's target mass or a release's part mass, kg (its
 *                                 inertia and centre of mass as given)
 *   event.E.vx .vy .vz .wx .wy .wz   a capture's relative velocity V and angular velocity W
 *   event.E.w                     a capture's tumble rate |W| (rad/s), W's direction kept
 *                                 (applied after the components; the nominal |W| must be > 0)
 *   event.E.rate .duration        a mass_change's rate (kg/s) and duration (s)
 *                                 With E = '*', the events of the kinds that have the field.
 * A parameter is dispersed at most once. The nominal of a per-joint controller value is the
 * value the scenario gives that joint ("control natural" for it, else for all joints, else 0;
 * limits: inf when not given).
 *
 * PHYSICAL INERTIAS. inertia.B.scale > 0 and inertia.B.r* always give a physical inertia
 * (positive definite, triangle inequality). Principal moments p1..p3 are dispersed about the
 * nominal principal axes and may break the triangle inequality (or a scale factor or a mass
 * may come out <= 0): such a sampled model is not corrected; msd_model_build rejects it and
 * the run's row says status "invalid_model" with the library's status (e.g. MSD_ERR_INERTIA),
 * while the rest of the campaign runs. With equal nominal moments the principal axes in that
 * plane are the (deterministic) ones the Jacobi iteration returns. Order of the operations on
 * one inertia: principal moments, then rotation, then scale.
 *
 * THE GENERATOR. Run k of a campaign is a pure function of (seed, k): parameter P's variable X
 * is drawn from the 64-bit words
 *     w(j) = mix(mix(mix(mix(seed) ^ k) ^ id(P)) ^ j),   j = 0, 1, 2, ...
 * where mix is the splitmix64 output function (add 0x9E3779B97F4A7C15, then xor-shift-multiply
 * by 0xBF58476D1CE4E5B9 and 0x94D049BB133111EB) and id(P) the 64-bit FNV-1a hash of the
 * parameter's canonical name ("mass.3", "control.wn.2": wildcards expanded). So runs do not
 * depend on each other, on sharding or on the order of the lines, and adding or removing a
 * parameter leaves the others' values unchanged. Uniforms are u = ((w >> 12) + 0.5) 2^-52 in
 * (0, 1); normals come from Marsaglia's polar method; truncated normals from rejection
 * (Robert 1995: the normal itself, a uniform or a translated exponential proposal, whichever
 * accepts at least about 37 % of the draws for the bounds). The sampler uses only +, -, *, /,
 * sqrt and its own logarithm (no libm transcendental), so the sampled values are bit-identical
 * on every IEEE-754 machine; the simulated results are bit-identical wherever the library's
 * are (same libm sin/cos). A rejection loop stops after MC_MAX_ATTEMPTS (probability below
 * 1e-100) and then returns the mean clipped to the bounds.
 */
#ifndef MSD_MC_DISPERSION_H
#define MSD_MC_DISPERSION_H

#include "msd.h"
#include "scenario.h"

#include <stddef.h>
#include <stdint.h>

#define MC_MAX_PARAMS 512   /* scalar parameters after wildcard expansion */
#define MC_NAME_MAX 40      /* canonical name, NUL included */
#define MC_MAX_ATTEMPTS 1000
#define MC_MAX_RUN 1000000000000000LL /* run indices are below 10^15 */

typedef enum mc_mode { MC_ADD = 0, MC_REL = 1, MC_SET = 2 } mc_mode;
typedef enum mc_dist_kind { MC_UNIFORM = 0, MC_NORMAL = 1, MC_TRUNCNORMAL = 2 } mc_dist_kind;

/* A distribution; mc_dist_init fills the derived fields. */
typedef struct mc_dist {
    int kind;            /* mc_dist_kind */
    double a, b;         /* uniform: LO, HI; normal, truncnormal: MEAN, SIGMA */
    double lo, hi;       /* truncnormal bounds of X */
    /* truncnormal, derived: standardised bounds (mirrored so that alpha >= 0 for the one-sided
     * methods), the method and the exponential rate */
    double alpha, beta, lambda;
    int method, mirror;
} mc_dist;

/* What a parameter changes (see the format above). */
typedef enum mc_target {
    MC_T_MASS = 1, MC_T_COM, MC_T_INERTIA_SCALE, MC_T_INERTIA_P, MC_T_INERTIA_ROT,
    MC_T_B, MC_T_DAMPING, MC_T_SPRING_K, MC_T_SPRING_THETA0,
    MC_T_POSITION, MC_T_VELOCITY, MC_T_ANGVEL, MC_T_ATTITUDE, MC_T_THETA, MC_T_THETADOT,
    MC_T_WN, MC_T_ZETA, MC_T_UMAX, MC_T_RATEMAX, MC_T_ACCELMAX,
    MC_T_POINT_T, MC_T_POINT_THETA, MC_T_LOAD_T0, MC_T_LOAD_T1, MC_T_LOAD_P, MC_T_LOAD_V,
    MC_T_ORBIT, MC_T_WHEEL, MC_T_EVENT
} mc_target;

typedef struct mc_param {
    char name[MC_NAME_MAX]; /* canonical name, the column name of the summary */
    int target;             /* mc_target */
    int index;              /* body, joint, point or load (as in the name) */
    int comp;               /* component 0..2, joint (MC_T_POINT_THETA) or principal moment */
    int mode;               /* mc_mode */
    mc_dist dist;
    uint64_t id;            /* FNV-1a of name */
    double nominal;         /* v0 */
    int line;               /* line of the dispersion file */
} mc_param;

typedef struct mc_campaign {
    uint64_t seed;
    int has_seed;
    long long runs;         /* 'runs N', 0 when absent */
    int count;
    mc_param param[MC_MAX_PARAMS];
} mc_campaign;

/* ---- the generator ---- */

/* splitmix64's output function of x (a bijection of the 64-bit words). */
uint64_t mc_mix64(uint64_t x);
/* 64-bit FNV-1a hash of a NUL-terminated string. */
uint64_t mc_fnv1a(const char *s);
/* Word j of the stream of parameter id in run k of the campaign seed. */
uint64_t mc_word(uint64_t seed, uint64_t run, uint64_t id, uint64_t j);
/* A word as a uniform number in (0, 1) (never 0, never 1). */
double mc_unit(uint64_t w);
/* Natural logarithm of x > 0 (finite, normal) from +, -, *, / and frexp only: the same bits on
 * every IEEE-754 machine; within 1 ulp of the exact value (tested against glibc). */
double mc_log(double x);

/* ---- distributions ---- */

/* Checks a distribution's arguments and fills its derived fields; NULL on success, else a
 * message. */
const char *mc_dist_init(mc_dist *d);
/* One draw of X for stream (seed, run, id). */
double mc_dist_sample(const mc_dist *d, uint64_t seed, uint64_t run, uint64_t id);
/* Bounds [*lo, *hi] of every draw of d (after mc_dist_init; conservative for the normals). */
void mc_dist_range(const mc_dist *d, double *lo, double *hi);

/* ---- campaigns ---- */

/* Parses a dispersion file for a model and a base scenario into *c. On error: a status,
 * *line the offending line (1-based; the last line for a missing 'seed') and a one-line
 * message in msg. */
msd_status mc_parse(const char *text, size_t len, const msd_model *model, const scenario *sc,
                    mc_campaign *c, int *line, char *msg, size_t size);

/* The values v of every parameter of run k (c->count entries). */
void mc_sample_run(const mc_campaign *c, uint64_t run, double *values);

/* The sampled model inputs and scenario of a run: copies of the nominal model's bodies
 * (base, links[0..n-1]) and of the base scenario with the values applied. The model must then
 * be built with msd_model_build_tree and the nominal's parents (which rejects unphysical
 * samples). */
void mc_apply(const mc_campaign *c, const double *values, const msd_model *nominal,
              const scenario *sc_nominal, msd_body *base, msd_link *links, scenario *sc);

/* Effective per-joint controller values of a scenario (joint 1..n): what "control natural"
 * and "control limits" give that joint. */
void mc_control_nominal(const scenario *sc, int joint, double *wn, double *zeta, double *u_max,
                        double *rate_max, double *accel_max);

#endif /* MSD_MC_DISPERSION_H */
