/* scenario.c - the msd-sim scenario parser (format in scenario.h). No heap; every loop is
 * bounded by the input length or a fixed capacity. */
#include "scenario.h"

#include "line_tokens.h"
#include "msd_gravity.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TOKENS 64

/* The comment of scenario.h from its third line, without the comment marks (tests/tools/
 * test_msd_sim.c checks that the two agree), in parts (C's portable string length), NULL
 * after the last. */
const char *const scenario_help[] = {
    "  # a comment; blank lines are ignored; keywords are case-sensitive; numbers are decimal\n"
    "  # (no hexadecimal, no nan; \"inf\" only where said)\n"
    "  position X Y Z                    initial base-origin position, inertial, m\n"
    "  attitude W X Y Z                  initial attitude, inertial <- base (normalised at its\n"
    "                                    line, without overflow; all zero: an error there)\n"
    "  velocity VX VY VZ                 initial base-origin velocity, base frame, m/s\n"
    "  angular_velocity WX WY WZ         initial base angular velocity, base frame, rad/s\n"
    "  theta T1 .. Tn                    initial joint positions (n values): rad for a revolute\n"
    "                                    joint, m for a prismatic one\n"
    "  thetadot D1 .. Dn                 initial joint rates, rad/s (prismatic: m/s)\n"
    "  form paper|orbit                  momentum states (msd_form); default paper\n"
    "  rates auto|cholesky|articulated   rate recovery (msd_rates_method); default auto\n"
    "  control natural WN ZETA [JOINT]   joint controller gains (all joints, or one joint)\n"
    "  control limits UMAX RATEMAX ACCELMAX [JOINT]   limits (inf allowed: no limit); UMAX N m,\n"
    "                                    RATEMAX rad/s, ACCELMAX rad/s^2 (prismatic: N, m/s,\n"
    "                                    m/s^2)\n"
    "  control point T step|move A1 .. An             a scripted set point from time T (n joint\n"
    "                                    positions, rad or m)\n"
    "  force BODY T0 T1 PX PY PZ FX FY FZ  a force on a body at point P (body frame, from the\n"
    "                                    body origin) with components F (body frame), N,\n"
    "                                    applied for T0 <= t < T1 (T0 may be -inf, T1 inf)\n"
    "  couple BODY T0 T1 CX CY CZ        a couple on a body (body frame), N m, T0 <= t < T1\n"
    "\n",
    "Orbit and gravity (msd_gravity.h; the central body's centre is the inertial origin, its\n"
    "pole the inertial z axis):\n"
    "  gravity point|j2 [MU [RADIUS [J2]]]  a central gravity field on every body (force at its\n"
    "                                    centre of mass and gravity-gradient couple): a point\n"
    "                                    mass, or with the J2 term; MU m^3/s^2, RADIUS m (default\n"
    "                                    the Earth's: 3.986004418e14, 6378137, J2 1.08262668e-3)\n"
    "  orbit sma|altitude A E I NODE ARG NU  the base origin's initial inertial position and\n"
    "                                    velocity on a Kepler orbit of the field's MU (default\n"
    "                                    the Earth's): semi-major axis A, m (altitude: A is\n"
    "                                    RADIUS + the altitude); eccentricity 0 <= E < 1 (0:\n"
    "                                    circular); inclination, node (right ascension of the\n"
    "                                    ascending node), argument of periapsis and true anomaly,\n"
    "                                    deg. \"position\" and \"velocity\" are then added to the\n"
    "                                    orbit's (inertial position; base-frame velocity)\n"
    "  attitude_lvlh W X Y Z             initial attitude in the local-vertical frame, LVLH <-\n"
    "                                    base (needs orbit): LVLH z to the centre (nadir), y\n"
    "                                    along -(r x v) (minus the orbit normal), x completing\n"
    "                                    (along v on a circular orbit); angular_velocity is then\n"
    "                                    relative to the LVLH frame (zero: turning with it at\n"
    "                                    |r x v| / r^2)\n",
    "Reaction wheels (msd_model_add_wheel; at most MSD_MAX_WHEELS, numbered 1.. in order):\n"
    "  wheel AX AY AZ INERTIA FRICTION [SPEED]  a wheel on the base: spin axis (base frame,\n"
    "                                    normalised), axial inertia kg m^2 (> 0; the base's own\n"
    "                                    inertia must already hold its transverse part), viscous\n"
    "                                    friction N m s (>= 0), initial speed relative to the\n"
    "                                    base rad/s (default 0)\n"
    "  wheel_torque WHEEL T0 T1 U        a motor torque U (N m) on a wheel for T0 <= t < T1\n"
    "                                    (the base feels -U about the axis)\n"
    "  wheel_hold KP KD                  the wheels hold the initial inertial attitude q0 (also\n"
    "                                    after attitude_lvlh: it does not follow the local\n"
    "                                    vertical): base torque tau = -KP e - KD w (e = 2\n"
    "                                    sign(qw) vec(q0* q), w the base rate, base frame), each\n"
    "                                    wheel's motor torque -a_i . tau added (N m/rad, N m s)\n",
    "Timed events (applied between steps, at the first step boundary t >= T - 1e-6 dt, in the\n"
    "order of their times, lines in order for equal times):\n"
    "  capture T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ PX PY PZ VX VY VZ WX WY WZ\n"
    "                                    a free rigid body is attached to BODY (msd_capture): mass\n"
    "                                    M kg, centre of mass C (BODY's frame, from its origin, m),\n"
    "                                    inertia J about its centre of mass in BODY's axes\n"
    "                                    (kg m^2; JXY JXZ JYZ the matrix's off-diagonal entries,\n"
    "                                    as URDF's ixy ixz iyz); its centre of mass moves with the\n"
    "                                    velocity of BODY's point P (body frame) plus V, its\n"
    "                                    angular velocity is BODY's plus W (V, W inertial\n"
    "                                    components, m/s, rad/s)\n"
    "  release T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ  the part of BODY with these mass\n"
    "                                    properties (as capture's) separates with its own velocity\n"
    "                                    and leaves the simulation (msd_release); BODY keeps the\n"
    "                                    rest (mass, first and second moments subtracted)\n"
    "  mass_change T DURATION BODY RATE [keep_rates|keep_momenta]  fuel use: BODY's mass falls\n"
    "                                    by RATE kg/s from T for DURATION s (msd_change_body at\n"
    "                                    each step boundary, to the mass of that time; centre of\n"
    "                                    mass kept, inertia scaled with the mass); keep_rates\n"
    "                                    (default): the fuel leaves with the body's velocity,\n"
    "                                    the momenta drop by its own; keep_momenta: the momentum\n"
    "                                    states are kept (an impulse-free internal change)\n"
    "An event that the library refuses when it happens (a merged or remaining body that is not\n"
    "physical, a mass used up) stops the run: exit 1, one line naming the event's line.\n"
    "\n",
    "BODY and JOINT: an index or a name. Bodies are 0 (the base) .. n, joints (and the links they\n"
    "move) 1 .. n, in the model's order (a tree: every link after its parent body; the URDF\n"
    "loader's LINK ORDER, msd_urdf.h); the n values of theta, thetadot and control point are in\n"
    "that order. A token [+-]digits is an index (out of range: an error); any other token is a\n"
    "name, resolved against the loaded model: a BODY is a link name (msd_body.name: the URDF\n"
    "<link name> of the base or of a moving link; a link fixed to another by a fixed joint is\n"
    "merged into it and has no name of its own), a JOINT a joint name (msd_link.joint_name: the\n"
    "URDF <joint name> of a moving joint). A name that no body (joint) has, or that two have, is\n"
    "an error at its line.\n"
    "\n"
    "The controller is active when any \"control\" line is given; it holds the initial positions\n"
    "until the first point. Loads are evaluated at every RK stage at the stage's time, in this\n"
    "order: gravity, forces and couples, wheel torques (scripted, then wheel_hold), the joint\n"
    "controller. Capacities: lines up to 1023 characters; 64 force and couple lines\n"
    "(SCENARIO_MAX_LOADS); 32 control points (MSD_CONTROL_MAX_POINTS); 64 wheel_torque lines;\n"
    "16 events (SCENARIO_MAX_EVENTS).\n",
    NULL
};

void scenario_defaults(scenario *sc)
{
    memset(sc, 0, sizeof(*sc));
    sc->attitude[0] = 1.0;
    sc->form = MSD_FORM_PAPER;
    sc->rates_method = MSD_RATES_AUTO;
    sc->mu = MSD_EARTH_MU;
    sc->radius = MSD_EARTH_RADIUS;
    sc->j2 = MSD_EARTH_J2;
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

int scenario_number(const char *tok, int allow_inf, double *out)
{
    const char *p = tok + (tok[0] == '+' || tok[0] == '-');
    if (allow_inf && strcmp(p, "inf") == 0) {
        *out = tok[0] == '-' ? -INFINITY : INFINITY;
        return 1;
    }
    int digits = 0;
    for (; is_digit(*p); ++p) {
        ++digits;
    }
    if (*p == '.') {
        for (++p; is_digit(*p); ++p) {
            ++digits;
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (*p == 'e' || *p == 'E') {
        p += 1 + (p[1] == '+' || p[1] == '-');
        int exp_digits = 0;
        for (; is_digit(*p); ++p) {
            ++exp_digits;
        }
        if (exp_digits == 0) {
            return 0;
        }
    }
    if (*p != '\0') {
        return 0;
    }
    char *end = NULL;
    const double v = strtod(tok, &end); /* an overflow (1e999) gives inf */
    if (end != p || (!allow_inf && !isfinite(v))) {
        return 0;
    }
    *out = v;
    return 1;
}

/* A number of the scenario: decimal, or inf / -inf (refused later where it must be finite). */
static int parse_number(const char *tok, double *out)
{
    return scenario_number(tok, 1, out);
}

static int parse_numbers(char **tok, int count, double *out)
{
    for (int i = 0; i < count; ++i) {
        if (!parse_number(tok[i], &out[i])) {
            return 0;
        }
    }
    return 1;
}

static int parse_int(const char *tok, int lo, int hi, int *out)
{
    char *end = NULL;
    const long v = strtol(tok, &end, 10);
    if (end == tok || *end != '\0' || v < lo || v > hi) {
        return 0;
    }
    *out = (int)v;
    return 1;
}

typedef struct ctx {
    int n;
    const msd_model *model; /* for names; NULL: indices only */
    char *msg;
    size_t size;
} ctx;

/* A token of the form [+-]digits: an index (whatever its range), never a name. */
static int looks_like_index(const char *tok)
{
    const char *p = tok + (tok[0] == '+' || tok[0] == '-');
    if (!is_digit(*p)) {
        return 0;
    }
    for (; is_digit(*p); ++p) {
    }
    return *p == '\0';
}

int scenario_lookup(const msd_model *model, int n, int joint, const char *tok, int *out,
                    int *other)
{
    const int lo = joint ? 1 : 0;
    if (looks_like_index(tok)) {
        return parse_int(tok, lo, n, out) ? SCENARIO_FOUND : SCENARIO_BAD_INDEX;
    }
    if (model == NULL || model->n != n) {
        return SCENARIO_NO_NAME;
    }
    int found = 0;
    for (int k = lo; k <= n; ++k) {
        const char *name = joint ? model->link[k - 1].joint_name
                           : k == 0 ? model->base.name
                                    : model->link[k - 1].body.name;
        if (strncmp(name, tok, MSD_NAME_MAX) == 0) {
            if (found++ == 0) {
                *out = k;
            } else {
                *other = k;
                return SCENARIO_AMBIGUOUS;
            }
        }
    }
    return found ? SCENARIO_FOUND : SCENARIO_NO_NAME;
}

void scenario_lookup_message(int result, int joint, const char *key, const char *tok, int n,
                             int first, int second, char *msg, size_t size)
{
    const char *what = joint ? "joint" : "body";
    if (result == SCENARIO_AMBIGUOUS) {
        snprintf(msg, size,
                 "'%s': %s name '%.47s' is ambiguous: %s %d and %d have it (give the index)", key,
                 what, tok, joint ? "joints" : "bodies", first, second);
    } else if (result == SCENARIO_NO_NAME) {
        snprintf(msg, size, "'%s': no %s named '%.47s' in the model (%s %d..%d or a %s name%s)",
                 key, what, tok, joint ? "joints" : "bodies", joint ? 1 : 0, n,
                 joint ? "joint" : "link",
                 joint ? "" : "; a link on a fixed joint is merged into its parent");
    } else {
        snprintf(msg, size, "'%s': %s must be %d..%d or a %s name", key, what, joint ? 1 : 0, n,
                 joint ? "joint" : "link");
    }
}

/* A body or joint of the scenario: the status, with the message of the lookup's failure
 * (range: range_msg, the format's own words). */
static msd_status lookup(const ctx *c, int joint, const char *key, const char *tok,
                         const char *range_msg, int *out)
{
    int other = 0;
    const int r = scenario_lookup(c->model, c->n, joint, tok, out, &other);
    if (r == SCENARIO_FOUND) {
        return MSD_OK;
    }
    if (r == SCENARIO_BAD_INDEX) {
        snprintf(c->msg, c->size, "%s (n = %d) or a %s name", range_msg, c->n,
                 joint ? "joint" : "link");
        return MSD_ERR_LINK_COUNT;
    }
    scenario_lookup_message(r, joint, key, tok, c->n, *out, other, c->msg, c->size);
    return r == SCENARIO_NO_NAME ? MSD_ERR_MISSING : MSD_ERR_OPTION;
}

static msd_status fail(const ctx *c, msd_status s, const char *what)
{
    snprintf(c->msg, c->size, "%s", what);
    return s;
}

static msd_status need(const ctx *c, int have, int want, const char *key)
{
    if (have != want) {
        char buf[160];
        snprintf(buf, sizeof(buf), "'%s' takes %d values, got %d", key, want, have);
        return fail(c, MSD_ERR_PARSE, buf);
    }
    return MSD_OK;
}

static msd_status finite_or_fail(const ctx *c, const double *x, int count, const char *key)
{
    for (int i = 0; i < count; ++i) {
        if (!isfinite(x[i])) {
            char buf[160];
            snprintf(buf, sizeof(buf), "'%s': values must be finite", key);
            return fail(c, MSD_ERR_NONFINITE, buf);
        }
    }
    return MSD_OK;
}

static msd_status parse_control(const ctx *c, char **tok, int nt, scenario *sc)
{
    const int n = c->n;
    if (nt < 2) {
        return fail(c, MSD_ERR_PARSE, "'control' needs natural, limits or point");
    }
    sc->control = 1;
    if (strcmp(tok[1], "natural") == 0 || strcmp(tok[1], "limits") == 0) {
        const int lim = tok[1][0] == 'l';
        const int vals = lim ? 3 : 2;
        if (nt != 2 + vals && nt != 3 + vals) {
            return fail(c, MSD_ERR_PARSE, lim ? "'control limits' takes UMAX RATEMAX ACCELMAX [JOINT]"
                                              : "'control natural' takes WN ZETA [JOINT]");
        }
        double v[3];
        int joint = 0;
        if (!parse_numbers(&tok[2], vals, v)) {
            return fail(c, MSD_ERR_PARSE, "'control': malformed number");
        }
        if (nt == 3 + vals) {
            const msd_status st = lookup(c, 1, lim ? "control limits" : "control natural",
                                         tok[2 + vals], "'control': joint must be 1..n", &joint);
            if (st != MSD_OK) {
                return st;
            }
        }
        for (int i = 0; i < vals; ++i) {
            if (!(v[i] >= 0.0) || (!lim && !isfinite(v[i])) || (lim && !(v[i] > 0.0))) {
                return fail(c, MSD_ERR_OPTION, lim ? "'control limits': limits must be > 0"
                                                   : "'control natural': values must be finite, >= 0");
            }
        }
        if (lim) {
            sc->limits_set[joint] = 1;
            sc->u_max[joint] = v[0];
            sc->rate_max[joint] = v[1];
            sc->accel_max[joint] = v[2];
        } else {
            sc->natural_set[joint] = 1;
            sc->wn[joint] = v[0];
            sc->zeta[joint] = v[1];
        }
        return MSD_OK;
    }
    if (strcmp(tok[1], "point") == 0) {
        if (nt != 4 + n) {
            char buf[160];
            snprintf(buf, sizeof(buf), "'control point' takes T step|move and %d angles", n);
            return fail(c, MSD_ERR_PARSE, buf);
        }
        if (sc->points >= MSD_CONTROL_MAX_POINTS) {
            return fail(c, MSD_ERR_CAPACITY, "too many control points");
        }
        msd_control_point *p = &sc->point[sc->points];
        memset(p, 0, sizeof(*p));
        if (!parse_number(tok[2], &p->t) || !isfinite(p->t)) {
            return fail(c, MSD_ERR_PARSE, "'control point': malformed time");
        }
        if (sc->points > 0 && !(p->t > sc->point[sc->points - 1].t)) {
            return fail(c, MSD_ERR_OPTION, "'control point': times must increase");
        }
        if (strcmp(tok[3], "step") == 0) {
            p->transition = MSD_CONTROL_STEP;
        } else if (strcmp(tok[3], "move") == 0) {
            p->transition = MSD_CONTROL_MOVE;
        } else {
            return fail(c, MSD_ERR_PARSE, "'control point': transition must be step or move");
        }
        if (!parse_numbers(&tok[4], n, p->theta)) {
            return fail(c, MSD_ERR_PARSE, "'control point': malformed angle");
        }
        msd_status st = finite_or_fail(c, p->theta, n, "control point");
        if (st == MSD_OK) {
            sc->points++;
        }
        return st;
    }
    return fail(c, MSD_ERR_PARSE, "'control' needs natural, limits or point");
}

static msd_status parse_load(const ctx *c, char **tok, int nt, scenario *sc, int couple)
{
    const int vals = couple ? 5 : 8;
    if (nt != 2 + vals) {
        return fail(c, MSD_ERR_PARSE, couple ? "'couple' takes BODY T0 T1 CX CY CZ"
                                             : "'force' takes BODY T0 T1 PX PY PZ FX FY FZ");
    }
    if (sc->loads >= SCENARIO_MAX_LOADS) {
        return fail(c, MSD_ERR_CAPACITY, "too many force and couple lines");
    }
    scenario_load *l = &sc->load[sc->loads];
    memset(l, 0, sizeof(*l));
    l->couple = couple;
    const msd_status sl = lookup(c, 0, couple ? "couple" : "force", tok[1],
                                 "body must be 0 (base) .. n", &l->body);
    if (sl != MSD_OK) {
        return sl;
    }
    double v[8];
    if (!parse_numbers(&tok[2], vals, v)) {
        return fail(c, MSD_ERR_PARSE, "malformed number");
    }
    l->t0 = v[0];
    l->t1 = v[1];
    if (isnan(l->t0) || isnan(l->t1) || !(l->t1 > l->t0)) {
        return fail(c, MSD_ERR_OPTION, "time window must have T1 > T0");
    }
    msd_status st = finite_or_fail(c, &v[2], vals - 2, couple ? "couple" : "force");
    if (st != MSD_OK) {
        return st;
    }
    if (couple) {
        memcpy(l->vec, &v[2], sizeof(l->vec));
    } else {
        memcpy(l->point, &v[2], sizeof(l->point));
        memcpy(l->vec, &v[5], sizeof(l->vec));
    }
    sc->loads++;
    return MSD_OK;
}

/* q <- q / |q|; 0 when q is zero. Where the sum of squares is a normal number the plain
 * formula (the bits of earlier versions); else (1e300, 1e-300) q is first scaled by its
 * largest component, so that nothing overflows or underflows. */
static int normalise_quat(double q[4])
{
    const double ss = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (isfinite(ss) && ss >= DBL_MIN) {
        const double qn = sqrt(ss);
        for (int i = 0; i < 4; ++i) {
            q[i] /= qn;
        }
        return 1;
    }
    const double m = fmax(fmax(fabs(q[0]), fabs(q[1])), fmax(fabs(q[2]), fabs(q[3])));
    if (!(m > 0.0)) {
        return 0;
    }
    double u[4];
    for (int i = 0; i < 4; ++i) {
        u[i] = q[i] / m;
    }
    const double un = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
    for (int i = 0; i < 4; ++i) {
        q[i] = u[i] / un;
    }
    return 1;
}

/* M CX CY CZ JXX JYY JZZ JXY JXZ JYZ (10 numbers at tok[0..9]) into a body: finite, M > 0,
 * positive diagonal (the library checks the rest when the event happens). */
static msd_status parse_props(const ctx *c, char **tok, const char *key, msd_body *b)
{
    double v[10];
    if (!parse_numbers(tok, 10, v)) {
        return fail(c, MSD_ERR_PARSE, "malformed number");
    }
    msd_status st = finite_or_fail(c, v, 10, key);
    if (st != MSD_OK) {
        return st;
    }
    char buf[160];
    if (!(v[0] > 0.0)) {
        snprintf(buf, sizeof(buf), "'%s': the mass must be > 0", key);
        return fail(c, MSD_ERR_MASS, buf);
    }
    if (!(v[4] > 0.0 && v[5] > 0.0 && v[6] > 0.0)) {
        snprintf(buf, sizeof(buf), "'%s': the inertia's diagonal JXX JYY JZZ must be > 0", key);
        return fail(c, MSD_ERR_INERTIA, buf);
    }
    memset(b, 0, sizeof(*b));
    b->mass = v[0];
    memcpy(b->com, &v[1], sizeof(b->com));
    b->inertia[0][0] = v[4];
    b->inertia[1][1] = v[5];
    b->inertia[2][2] = v[6];
    b->inertia[0][1] = b->inertia[1][0] = v[7];
    b->inertia[0][2] = b->inertia[2][0] = v[8];
    b->inertia[1][2] = b->inertia[2][1] = v[9];
    return MSD_OK;
}

/* A finite time T >= 0 of an event or of a window. */
static int parse_time(const char *tok, double *t)
{
    return parse_number(tok, t) && isfinite(*t) && *t >= 0.0;
}

static msd_status parse_event(const ctx *c, char **tok, int nt, scenario *sc, int line)
{
    const char *key = tok[0];
    const int kind = strcmp(key, "capture") == 0   ? SCENARIO_CAPTURE
                     : strcmp(key, "release") == 0 ? SCENARIO_RELEASE
                                                   : SCENARIO_MASS_CHANGE;
    if (kind == SCENARIO_CAPTURE && nt != 22) {
        return fail(c, MSD_ERR_PARSE, "'capture' takes T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ "
                                      "PX PY PZ VX VY VZ WX WY WZ");
    }
    if (kind == SCENARIO_RELEASE && nt != 13) {
        return fail(c, MSD_ERR_PARSE, "'release' takes T BODY M CX CY CZ JXX JYY JZZ JXY JXZ JYZ");
    }
    if (kind == SCENARIO_MASS_CHANGE && nt != 5 && nt != 6) {
        return fail(c, MSD_ERR_PARSE,
                    "'mass_change' takes T DURATION BODY RATE [keep_rates|keep_momenta]");
    }
    if (sc->events >= SCENARIO_MAX_EVENTS) {
        return fail(c, MSD_ERR_CAPACITY, "too many events (capture, release, mass_change lines)");
    }
    scenario_event *e = &sc->event[sc->events];
    memset(e, 0, sizeof(*e));
    e->kind = kind;
    e->line = line;
    char buf[160];
    if (!parse_time(tok[1], &e->t)) {
        snprintf(buf, sizeof(buf), "'%s': the time must be a finite number >= 0", key);
        return fail(c, MSD_ERR_PARSE, buf);
    }
    const int at_body = kind == SCENARIO_MASS_CHANGE ? 3 : 2;
    msd_status st = lookup(c, 0, key, tok[at_body], "body must be 0 (base) .. n", &e->body);
    if (st != MSD_OK) {
        return st;
    }
    if (kind == SCENARIO_MASS_CHANGE) {
        double v[2];
        if (!parse_number(tok[2], &v[0]) || !parse_number(tok[4], &v[1])) {
            return fail(c, MSD_ERR_PARSE, "malformed number");
        }
        if (!isfinite(v[0]) || !(v[0] > 0.0) || !isfinite(v[1]) || !(v[1] > 0.0)) {
            return fail(c, MSD_ERR_OPTION, "'mass_change': DURATION and RATE must be finite, > 0");
        }
        e->duration = v[0];
        e->rate = v[1];
        if (nt == 6) {
            if (strcmp(tok[5], "keep_momenta") == 0) {
                e->keep_momenta = 1;
            } else if (strcmp(tok[5], "keep_rates") != 0) {
                return fail(c, MSD_ERR_PARSE, "'mass_change': the mode must be keep_rates or "
                                              "keep_momenta");
            }
        }
        const msd_body *b = c->model == NULL ? NULL
                            : e->body == 0   ? &c->model->base
                                             : &c->model->link[e->body - 1].body;
        if (b != NULL && !(e->rate * e->duration < b->mass)) {
            snprintf(buf, sizeof(buf),
                     "'mass_change': RATE * DURATION = %g kg uses up the body's %g kg",
                     e->rate * e->duration, b->mass);
            return fail(c, MSD_ERR_MASS, buf);
        }
    } else {
        st = parse_props(c, &tok[3], key, &e->props);
        if (st != MSD_OK) {
            return st;
        }
        if (kind == SCENARIO_CAPTURE) {
            double v[9];
            if (!parse_numbers(&tok[13], 9, v)) {
                return fail(c, MSD_ERR_PARSE, "malformed number");
            }
            st = finite_or_fail(c, v, 9, key);
            if (st != MSD_OK) {
                return st;
            }
            memcpy(e->point, &v[0], sizeof(e->point));
            memcpy(e->v, &v[3], sizeof(e->v));
            memcpy(e->w, &v[6], sizeof(e->w));
        }
    }
    sc->events++;
    return MSD_OK;
}

static msd_status parse_gravity(const ctx *c, char **tok, int nt, scenario *sc)
{
    if (nt < 2 || nt > 5) {
        return fail(c, MSD_ERR_PARSE, "'gravity' takes point|j2 [MU [RADIUS [J2]]]");
    }
    if (strcmp(tok[1], "point") == 0) {
        sc->gravity = 1;
    } else if (strcmp(tok[1], "j2") == 0) {
        sc->gravity = 2;
    } else {
        return fail(c, MSD_ERR_PARSE, "'gravity': the field must be point or j2");
    }
    double v[3] = {sc->mu, sc->radius, sc->j2};
    if (!parse_numbers(&tok[2], nt - 2, v)) {
        return fail(c, MSD_ERR_PARSE, "malformed number");
    }
    msd_status st = finite_or_fail(c, v, 3, "gravity");
    if (st != MSD_OK) {
        return st;
    }
    if (!(v[0] > 0.0) || !(v[1] > 0.0)) {
        return fail(c, MSD_ERR_OPTION, "'gravity': MU and RADIUS must be > 0");
    }
    sc->mu = v[0];
    sc->radius = v[1];
    sc->j2 = v[2];
    return MSD_OK;
}

static msd_status parse_orbit(const ctx *c, char **tok, int nt, scenario *sc)
{
    if (nt != 8 || (strcmp(tok[1], "sma") != 0 && strcmp(tok[1], "altitude") != 0)) {
        return fail(c, MSD_ERR_PARSE, "'orbit' takes sma|altitude A E I NODE ARG NU");
    }
    double v[6];
    if (!parse_numbers(&tok[2], 6, v)) {
        return fail(c, MSD_ERR_PARSE, "malformed number");
    }
    msd_status st = finite_or_fail(c, v, 6, "orbit");
    if (st != MSD_OK) {
        return st;
    }
    if (!(v[1] >= 0.0 && v[1] < 1.0)) {
        return fail(c, MSD_ERR_OPTION, "'orbit': the eccentricity must be in [0, 1)");
    }
    sc->orbit = tok[1][0] == 's' ? 1 : 2;
    sc->orbit_a = v[0];
    sc->orbit_e = v[1];
    sc->orbit_i = v[2];
    sc->orbit_node = v[3];
    sc->orbit_arg = v[4];
    sc->orbit_nu = v[5];
    return MSD_OK;
}

static msd_status parse_wheel(const ctx *c, char **tok, int nt, scenario *sc)
{
    const char *key = tok[0];
    if (strcmp(key, "wheel") == 0) {
        if (nt != 6 && nt != 7) {
            return fail(c, MSD_ERR_PARSE, "'wheel' takes AX AY AZ INERTIA FRICTION [SPEED]");
        }
        if (sc->wheels >= MSD_MAX_WHEELS) {
            char buf[160];
            snprintf(buf, sizeof(buf), "too many wheels (at most %d, MSD_MAX_WHEELS)",
                     MSD_MAX_WHEELS);
            return fail(c, MSD_ERR_CAPACITY, buf);
        }
        double v[6] = {0, 0, 0, 0, 0, 0};
        if (!parse_numbers(&tok[1], nt - 1, v)) {
            return fail(c, MSD_ERR_PARSE, "malformed number");
        }
        msd_status st = finite_or_fail(c, v, 6, key);
        if (st != MSD_OK) {
            return st;
        }
        const double an = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(an > 1e-9) || !isfinite(an)) {
            return fail(c, MSD_ERR_AXIS, "'wheel': the axis is zero");
        }
        if (!(v[3] > 0.0) || !(v[4] >= 0.0)) {
            return fail(c, MSD_ERR_OPTION, "'wheel': INERTIA must be > 0 and FRICTION >= 0");
        }
        const int w = sc->wheels++;
        memcpy(sc->wheel_axis[w], v, sizeof(sc->wheel_axis[w]));
        sc->wheel_inertia[w] = v[3];
        sc->wheel_friction[w] = v[4];
        sc->wheel_speed[w] = v[5];
        return MSD_OK;
    }
    if (strcmp(key, "wheel_torque") == 0) {
        if (nt != 5) {
            return fail(c, MSD_ERR_PARSE, "'wheel_torque' takes WHEEL T0 T1 U");
        }
        if (sc->wheel_torques >= SCENARIO_MAX_WHEEL_TORQUES) {
            return fail(c, MSD_ERR_CAPACITY, "too many wheel_torque lines");
        }
        scenario_wheel_torque *q = &sc->wheel_torque[sc->wheel_torques];
        int w = 0;
        if (!parse_int(tok[1], 1, sc->wheels, &w)) {
            char buf[160];
            snprintf(buf, sizeof(buf),
                     "'wheel_torque': wheel must be 1..%d (the wheel lines above it)", sc->wheels);
            return fail(c, MSD_ERR_LINK_COUNT, buf);
        }
        double v[3];
        if (!parse_numbers(&tok[2], 3, v)) {
            return fail(c, MSD_ERR_PARSE, "malformed number");
        }
        if (isnan(v[0]) || isnan(v[1]) || !(v[1] > v[0])) {
            return fail(c, MSD_ERR_OPTION, "time window must have T1 > T0");
        }
        msd_status st = finite_or_fail(c, &v[2], 1, key);
        if (st != MSD_OK) {
            return st;
        }
        q->wheel = w - 1;
        q->t0 = v[0];
        q->t1 = v[1];
        q->u = v[2];
        sc->wheel_torques++;
        return MSD_OK;
    }
    /* wheel_hold */
    if (nt != 3) {
        return fail(c, MSD_ERR_PARSE, "'wheel_hold' takes KP KD");
    }
    double v[2];
    if (!parse_numbers(&tok[1], 2, v)) {
        return fail(c, MSD_ERR_PARSE, "malformed number");
    }
    if (!isfinite(v[0]) || !isfinite(v[1]) || !(v[0] >= 0.0) || !(v[1] >= 0.0)) {
        return fail(c, MSD_ERR_OPTION, "'wheel_hold': KP and KD must be finite, >= 0");
    }
    sc->wheel_hold = 1;
    sc->hold_kp = v[0];
    sc->hold_kd = v[1];
    return MSD_OK;
}

static msd_status parse_line(const ctx *c, char **tok, int nt, scenario *sc, int line)
{
    const char *key = tok[0];
    const int n = c->n;
    struct {
        const char *key;
        double *dst;
        int count;
    } vectors[] = {{"position", sc->position, 3},
                   {"attitude", sc->attitude, 4},
                   {"attitude_lvlh", sc->attitude, 4},
                   {"velocity", sc->velocity, 3},
                   {"angular_velocity", sc->angular_velocity, 3},
                   {"theta", sc->theta, n},
                   {"thetadot", sc->thetadot, n}};
    for (size_t i = 0; i < sizeof(vectors) / sizeof(vectors[0]); ++i) {
        if (strcmp(key, vectors[i].key) == 0) {
            msd_status st = need(c, nt - 1, vectors[i].count, key);
            if (st != MSD_OK) {
                return st;
            }
            double v[MSD_MAX_LINKS + 4];
            if (!parse_numbers(&tok[1], vectors[i].count, v)) {
                return fail(c, MSD_ERR_PARSE, "malformed number");
            }
            st = finite_or_fail(c, v, vectors[i].count, key);
            if (st == MSD_OK && vectors[i].dst == sc->attitude && !normalise_quat(v)) {
                st = fail(c, MSD_ERR_QUATERNION, "attitude quaternion is zero");
            }
            if (st == MSD_OK && vectors[i].dst == sc->attitude) {
                sc->attitude_lvlh = key[8] == '_';
            }
            if (st == MSD_OK) {
                memcpy(vectors[i].dst, v, sizeof(double) * (size_t)vectors[i].count);
            }
            return st;
        }
    }
    if (strcmp(key, "form") == 0 || strcmp(key, "rates") == 0) {
        msd_status st = need(c, nt - 1, 1, key);
        if (st != MSD_OK) {
            return st;
        }
        if (key[0] == 'f') {
            if (strcmp(tok[1], "paper") == 0) {
                sc->form = MSD_FORM_PAPER;
            } else if (strcmp(tok[1], "orbit") == 0) {
                sc->form = MSD_FORM_ORBIT;
            } else {
                return fail(c, MSD_ERR_PARSE, "'form' must be paper or orbit");
            }
        } else if (strcmp(tok[1], "auto") == 0) {
            sc->rates_method = MSD_RATES_AUTO;
        } else if (strcmp(tok[1], "cholesky") == 0) {
            sc->rates_method = MSD_RATES_CHOLESKY;
        } else if (strcmp(tok[1], "articulated") == 0) {
            sc->rates_method = MSD_RATES_ARTICULATED;
        } else {
            return fail(c, MSD_ERR_PARSE, "'rates' must be auto, cholesky or articulated");
        }
        return MSD_OK;
    }
    if (strcmp(key, "control") == 0) {
        return parse_control(c, tok, nt, sc);
    }
    if (strcmp(key, "force") == 0 || strcmp(key, "couple") == 0) {
        return parse_load(c, tok, nt, sc, key[0] == 'c');
    }
    if (strcmp(key, "gravity") == 0) {
        return parse_gravity(c, tok, nt, sc);
    }
    if (strcmp(key, "orbit") == 0) {
        return parse_orbit(c, tok, nt, sc);
    }
    if (strcmp(key, "wheel") == 0 || strcmp(key, "wheel_torque") == 0 ||
        strcmp(key, "wheel_hold") == 0) {
        return parse_wheel(c, tok, nt, sc);
    }
    if (strcmp(key, "capture") == 0 || strcmp(key, "release") == 0 ||
        strcmp(key, "mass_change") == 0) {
        return parse_event(c, tok, nt, sc, line);
    }
    char buf[160];
    snprintf(buf, sizeof(buf), "unknown keyword '%.40s'", key);
    return fail(c, MSD_ERR_PARSE, buf);
}

static msd_status parse_text(const char *text, size_t len, int n, const msd_model *model,
                             scenario *sc, int *line, char *msg, size_t size)
{
    if (text == NULL || sc == NULL || line == NULL || msg == NULL || size == 0) {
        return MSD_ERR_NULL;
    }
    if (n < 0 || n > MSD_MAX_LINKS) {
        return MSD_ERR_LINK_COUNT;
    }
    const ctx c = {n, model, msg, size};
    msg[0] = '\0';
    tool_line_reader r = {text, len, MAX_TOKENS, "values", 0, 0};
    int orbit_line = 0, lvlh_line = 0, hold_line = 0;
    while (r.pos < r.len) { /* each call reads at least one line */
        char buf[TOOL_LINE_MAX];
        char *tok[MAX_TOKENS];
        int nt = 0;
        msd_status st = tool_line_next(&r, buf, tok, &nt, msg, size);
        if (st == MSD_OK && nt > 0) {
            st = parse_line(&c, tok, nt, sc, r.line);
            if (st == MSD_OK && strcmp(tok[0], "orbit") == 0) {
                orbit_line = r.line;
            }
            if (st == MSD_OK && strcmp(tok[0], "attitude_lvlh") == 0) {
                lvlh_line = r.line;
            }
            if (st == MSD_OK && strcmp(tok[0], "wheel_hold") == 0) {
                hold_line = r.line;
            }
        }
        if (st != MSD_OK) {
            *line = r.line;
            return st;
        }
    }
    /* what depends on other lines, at the line that needs them */
    if (sc->attitude_lvlh && !sc->orbit) {
        *line = lvlh_line;
        return fail(&c, MSD_ERR_MISSING, "'attitude_lvlh' needs an 'orbit' line");
    }
    if (sc->wheel_hold && sc->wheels == 0) {
        *line = hold_line;
        return fail(&c, MSD_ERR_MISSING, "'wheel_hold' needs a 'wheel' line");
    }
    if (sc->orbit) {
        const double a = sc->orbit == 2 ? sc->radius + sc->orbit_a : sc->orbit_a;
        if (!(a * (1.0 - sc->orbit_e) > 0.0) || !isfinite(a)) {
            *line = orbit_line;
            return fail(&c, MSD_ERR_OPTION, "'orbit': the periapsis radius A (1 - E) must be > 0");
        }
    }
    return MSD_OK;
}

msd_status scenario_parse(const char *text, size_t len, int n, scenario *sc, int *line,
                          char *msg, size_t size)
{
    return parse_text(text, len, n, NULL, sc, line, msg, size);
}

msd_status scenario_parse_model(const char *text, size_t len, const msd_model *model,
                                scenario *sc, int *line, char *msg, size_t size)
{
    if (model == NULL) {
        return MSD_ERR_NULL;
    }
    return parse_text(text, len, model->n, model, sc, line, msg, size);
}

msd_status scenario_add_loads(const scenario *sc, const msd_model *m, double t, msd_loads *loads)
{
    for (int i = 0; i < sc->loads; ++i) {
        const scenario_load *l = &sc->load[i];
        if (!(t >= l->t0 && t < l->t1)) {
            continue;
        }
        const msd_status st = l->couple ? msd_loads_add_couple(loads, m, l->body, l->vec)
                                        : msd_loads_add_force(loads, m, l->body, l->point, l->vec);
        if (st != MSD_OK) {
            return st;
        }
    }
    return MSD_OK;
}

void scenario_add_wheel_torques(const scenario *sc, double t, double *u)
{
    for (int i = 0; i < sc->wheel_torques; ++i) {
        const scenario_wheel_torque *q = &sc->wheel_torque[i];
        if (t >= q->t0 && t < q->t1) {
            u[q->wheel] += q->u;
        }
    }
}
