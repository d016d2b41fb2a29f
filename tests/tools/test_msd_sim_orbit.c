/* test_msd_sim_orbit.c - msd-sim in orbit (issue 18): examples/leo_grapple.scn run by msd-sim
 * is the C example's trajectory bit for bit (leo_grapple_exact: the example printing msd-sim's
 * columns with 17 digits); a circular orbit without other loads closes after one period within
 * the sum of the RK45 tolerances of its steps; J2 regresses the node at the theory's secular
 * rate; the local-vertical attitude and its rate; a
 * scripted wheel torque moves momentum between the wheel and the base and none out of the
 * system; a fuel-use event conserves the momenta (keep_momenta) or removes the fuel's own
 * (keep_rates), as msd_change_body says; capture and release keep the system's momentum;
 * bad input in each new key is one located line, exit 2, no output; msd-mc disperses the
 * capture. Runs the built programs (MSD_SIM_EXE, MSD_MC_EXE, LEO_EXACT_EXE) in a directory of
 * its own (msd_sim_orbit_work). Oracles: the two-body problem (period 2 pi sqrt(a^3 / mu),
 * LVLH rate |r x v| / r^2), the J2 node regression, and momentum bookkeeping, never the
 * tool's own numbers. */
#define _POSIX_C_SOURCE 200809L
#include "test_files.h"

#include <stdlib.h>

#ifndef MSD_SIM_EXE
#error "MSD_SIM_EXE must name the msd-sim executable"
#endif
#ifndef MSD_MC_EXE
#error "MSD_MC_EXE must name the msd-mc executable"
#endif
#ifndef LEO_EXACT_EXE
#error "LEO_EXACT_EXE must name the leo_grapple_exact executable"
#endif
#define MODELS MSD_TEST_DATA_DIR "/../models"
#define EXAMPLES MSD_TEST_DATA_DIR "/../examples"

static const double MU = 3.986004418e14;

static int run(const char *args, char *err, size_t size)
{
    char cmd[4096];
    snprintf(cmd, sizeof(cmd), "%s %s", MSD_SIM_EXE, args);
    return tu_run_tool(cmd, "orbit_stdout.txt", "orbit_stderr.txt", err, size);
}

/* ---- a CSV held as text cells ---- */

#define CSV_ROWS 400
#define CSV_COLS 96
#define CELL 40

typedef struct csv {
    int rows, cols;
    char head[CSV_COLS][CELL];
    char cell[CSV_ROWS][CSV_COLS][CELL];
} csv;

static int split(char *line, char out[][CELL], int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        char *nl = strchr(p, '\n');
        if (nl != NULL && (c == NULL || nl < c)) {
            *nl = '\0';
            c = NULL;
        }
        if (c != NULL) {
            *c = '\0';
        }
        if (n < max) {
            const size_t len = strlen(p) < CELL - 1 ? strlen(p) : CELL - 1;
            memcpy(out[n], p, len);
            out[n][len] = '\0';
        }
        ++n;
        if (c == NULL) {
            break;
        }
        p = c + 1;
    }
    return n;
}

static int csv_load(const char *path, csv *t)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return 0;
    }
    static char line[16384];
    t->rows = 0;
    t->cols = 0;
    if (fgets(line, sizeof(line), f) != NULL) {
        t->cols = split(line, t->head, CSV_COLS);
    }
    while (t->rows < CSV_ROWS && fgets(line, sizeof(line), f) != NULL) {
        split(line, t->cell[t->rows], CSV_COLS);
        t->rows++;
    }
    fclose(f);
    return t->cols > 0 && t->cols <= CSV_COLS;
}

static int col(const csv *t, const char *name)
{
    for (int c = 0; c < t->cols; ++c) {
        if (strcmp(t->head[c], name) == 0) {
            return c;
        }
    }
    return -1;
}

static double val(const csv *t, int row, const char *name)
{
    const int c = col(t, name);
    CHECK_MSG(c >= 0, "no column %s", name);
    return c >= 0 ? strtod(t->cell[row][c], NULL) : NAN;
}

/* The inertial velocity of O_0 of a row: R(q) v_base. */
static void v_inertial(const csv *t, int row, double v[3])
{
    const double w = val(t, row, "qw"), x = val(t, row, "qx"), y = val(t, row, "qy"),
                 z = val(t, row, "qz");
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    const double vb[3] = {val(t, row, "vx"), val(t, row, "vy"), val(t, row, "vz")};
    for (int i = 0; i < 3; ++i) {
        v[i] = R[i][0] * vb[0] + R[i][1] * vb[1] + R[i][2] * vb[2];
    }
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* A single rigid body (n = 0), its centre of mass at its origin. */
static void write_body_urdf(void)
{
    tu_write_text("body.urdf",
                  "<robot name=\"body\">\n"
                  "  <link name=\"bus\"><inertial><mass value=\"1000\"/><inertia ixx=\"300\" "
                  "ixy=\"0\" ixz=\"0\" iyy=\"400\" iyz=\"0\" izz=\"500\"/></inertial></link>\n"
                  "</robot>\n");
}

/* ---- the proofs ---- */

/* examples/leo_grapple.c and examples/leo_grapple.scn + free_floating_7dof.urdf: every row
 * (one a second, 301) of every shared column is the same text with 17 digits, i.e. the same
 * doubles, the last one included: the example's 60000 steps of 0.005 s end at 300 s (the
 * clock is compensated, msd.h THE CLOCK) and msd-sim's last step is dt itself, t_end being a
 * whole number of steps (sim_core_step_length). */
static void leo_grapple_scenario_is_the_c_example_bit_for_bit(void)
{
    static csv ex, sim;
    char err[512];
    CHECK_MSG(tu_run_tool(LEO_EXACT_EXE, "leo_exact.csv", "leo_exact_err.txt", err, sizeof(err)) == 0,
              "leo_grapple_exact: %s", err);
    CHECK(csv_load("leo_exact.csv", &ex));
    CHECK_MSG(ex.rows == 301, "%d example rows", ex.rows);
    if (ex.rows != 301) {
        return;
    }
    remove("leo_sim.csv");
    const int rc = run(MODELS "/free_floating_7dof.urdf --scenario " EXAMPLES "/leo_grapple.scn "
                              "--dt 0.005 --t-end 300 --print-every 1 --exact --out leo_sim.csv",
                       err, sizeof(err));
    CHECK_MSG(rc == 0, "exit %d: %s", rc, err);
    CHECK(csv_load("leo_sim.csv", &sim));
    CHECK_MSG(sim.rows == 301, "%d msd-sim rows", sim.rows);
    if (sim.rows != 301) {
        return;
    }
    int differing = 0, compared = 0;
    for (int c = 0; c < ex.cols; ++c) {
        const int sc = col(&sim, ex.head[c]);
        CHECK_MSG(sc >= 0, "msd-sim has no column %s", ex.head[c]);
        if (sc < 0) {
            continue;
        }
        for (int r = 0; r < 301; ++r) {
            ++compared;
            if (strcmp(ex.cell[r][c], sim.cell[r][sc]) != 0) {
                if (++differing < 4) {
                    fprintf(stderr, "row %d %s: example %s, msd-sim %s\n", r, ex.head[c],
                            ex.cell[r][c], sim.cell[r][sc]);
                }
            }
        }
    }
    CHECK_MSG(compared == 301 * 31 && differing == 0, "%d of %d cells differ", differing,
              compared);
    CHECK(val(&sim, 300, "t") == 300.0);
    /* the capture happened once, at t = 10 s, and the events column says so */
    CHECK(val(&sim, 9, "events") == 0.0 && val(&sim, 10, "events") == 1.0 &&
          val(&sim, 300, "events") == 1.0);
}

/* A rigid body on a circular orbit (a = 7000 km, inclined, point-mass gravity, ORBIT form, no
 * other load) returns to its initial position and inertial velocity after one period
 * 2 pi sqrt(a^3 / mu). Adaptive RK45 with 300 s steps: each step's error is held below
 * tol (1 + |y|) per component, and one period of a Kepler orbit does not amplify the errors
 * beyond their sum, so the closure error is at most steps x tol x |r| (m; |v| for the
 * velocity). Measured (tol 1e-8, 1e-10, 1e-12): 0.17, 3.3e-3, 4.4e-5 m against bounds of 1.4,
 * 1.4e-2, 1.4e-4 m; and it falls with the tolerance. */
static void circular_orbit_closes_after_one_period(void)
{
    write_body_urdf();
    tu_write_text("circular.scn", "form orbit\ngravity point\norbit sma 7000e3 0 51.6 40 0 30\n");
    const double a = 7000e3, period = 2.0 * 3.14159265358979323846 * sqrt(a * a * a / MU);
    const double v_circ = sqrt(MU / a);
    const double tols[3] = {1e-8, 1e-10, 1e-12};
    double prev = INFINITY;
    static csv t;
    for (int i = 0; i < 3; ++i) {
        char args[1024], err[512];
        snprintf(args, sizeof(args),
                 "body.urdf --scenario circular.scn --integrator rk45 --tol %g --max-substeps "
                 "1000 --dt 300 --t-end %.17g --exact --out circular.csv",
                 tols[i], period);
        remove("circular.csv");
        CHECK_MSG(run(args, err, sizeof(err)) == 0, "%s", err);
        CHECK(csv_load("circular.csv", &t));
        const int last = t.rows - 1;
        CHECK_MSG(last == 20, "%d steps", last);
        if (last < 1) {
            return;
        }
        CHECK_CLOSE(val(&t, last, "t"), period, 1e-15, 1.0);
        /* the start is on the orbit the elements say */
        const double r0[3] = {val(&t, 0, "x"), val(&t, 0, "y"), val(&t, 0, "z")};
        double v0[3], v1[3];
        v_inertial(&t, 0, v0);
        v_inertial(&t, last, v1);
        CHECK_CLOSE(norm3(r0), a, 1e-15, 1.0);
        CHECK_CLOSE(norm3(v0), v_circ, 1e-15, 1.0);
        CHECK_CLOSE(val(&t, 0, "radius"), a, 1e-15, 1.0);
        const double dr[3] = {val(&t, last, "x") - r0[0], val(&t, last, "y") - r0[1],
                              val(&t, last, "z") - r0[2]};
        const double dv[3] = {v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]};
        const double bound_r = last * tols[i] * (1.0 + a), bound_v = last * tols[i] * (1.0 + v_circ);
        CHECK_MSG(norm3(dr) <= bound_r, "tol %g: closure %g m > %g m", tols[i], norm3(dr), bound_r);
        CHECK_MSG(norm3(dv) <= bound_v, "tol %g: closure %g m/s > %g m/s", tols[i], norm3(dv),
                  bound_v);
        CHECK_MSG(norm3(dr) < 0.1 * prev, "tol %g: %g m, not below a tenth of %g m", tols[i],
                  norm3(dr), prev);
        printf("  tol %g: closure after one period %.3g m (bound %.3g m), %.3g m/s\n", tols[i],
               norm3(dr), bound_r, norm3(dv));
        prev = norm3(dr);
        /* half a period: opposite the start (the row at 10 x 300 s is not half; check the
         * radius all along instead: a circle) */
        for (int r = 0; r <= last; ++r) {
            CHECK_CLOSE(val(&t, r, "radius"), a, 50.0 * tols[i], 1.0);
        }
    }
}

/* The orbit normal's node, atan2(h_x, -h_y), h = r x v inertial. */
static double node_of(const csv *t, int row, double *inc)
{
    const double r[3] = {val(t, row, "x"), val(t, row, "y"), val(t, row, "z")};
    double v[3];
    v_inertial(t, row, v);
    const double h[3] = {r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2],
                         r[0] * v[1] - r[1] * v[0]};
    *inc = acos(h[2] / norm3(h));
    return atan2(h[0], -h[1]);
}

/* gravity j2: over three periods of a 7000 km orbit inclined 51.6 deg the node regresses at
 * the secular rate of the J2 theory, -3/2 n J2 (R/a)^2 cos i (first order in J2: measured
 * -0.9063 deg against -0.9044, 0.2 %; the short-period terms and the osculating start make
 * the rest), the inclination stays (its short-period terms: 5e-5 deg); with gravity point the
 * node does not move (round-off). */
static void j2_regresses_the_node(void)
{
    write_body_urdf();
    const double a = 7000e3, inc = 51.6 * 3.14159265358979323846 / 180.0;
    const double R = 6378137.0, J2 = 1.08262668e-3, n = sqrt(MU / (a * a * a));
    const double t_end = 3.0 * 2.0 * 3.14159265358979323846 / n;
    for (int j2 = 0; j2 < 2; ++j2) {
        tu_write_text("j2.scn", j2 ? "form orbit\ngravity j2\norbit sma 7000e3 0 51.6 40 0 0\n"
                                   : "form orbit\ngravity point\norbit sma 7000e3 0 51.6 40 0 0\n");
        char args[1024], err[512];
        snprintf(args, sizeof(args),
                 "body.urdf --scenario j2.scn --integrator rk45 --tol 1e-11 --max-substeps 1000 "
                 "--dt 60 --t-end %.17g --exact --out j2.csv",
                 t_end);
        CHECK_MSG(run(args, err, sizeof(err)) == 0, "%s", err);
        static csv t;
        CHECK(csv_load("j2.csv", &t) && t.rows > 2);
        if (t.rows <= 2) {
            return;
        }
        double i0, i1;
        const double n0 = node_of(&t, 0, &i0), n1 = node_of(&t, t.rows - 1, &i1);
        CHECK_CLOSE(n0, 40.0 * 3.14159265358979323846 / 180.0, 1e-14, 1.0);
        CHECK_CLOSE(i0, inc, 1e-14, 1.0);
        const double secular = -1.5 * n * J2 * (R / a) * (R / a) * cos(inc) * t_end;
        if (j2) {
            printf("  J2: the node moved %.4f deg in three orbits, the secular theory %.4f deg\n",
                   (n1 - n0) * 180.0 / 3.14159265358979323846,
                   secular * 180.0 / 3.14159265358979323846);
            CHECK_MSG(fabs((n1 - n0) / secular - 1.0) < 0.01, "node moved %g rad, theory %g rad",
                      n1 - n0, secular);
            CHECK_MSG(fabs(i1 - i0) < 1e-5, "inclination moved %g rad", i1 - i0);
        } else {
            CHECK_MSG(fabs(n1 - n0) < 1e-12 && fabs(i1 - i0) < 1e-12, "node %g, inclination %g",
                      n1 - n0, i1 - i0);
        }
    }
}

/* attitude_lvlh 1 0 0 0 on an elliptic orbit: at t = 0 the CSV's LVLH attitude is the
 * identity and the base turns with the LVLH frame, |r x v| / r^2 = sqrt(mu p) / r^2 about
 * LVLH -y; a turned LVLH attitude (90 deg about LVLH z) reads back as given. */
static void local_vertical_attitude_and_rate(void)
{
    write_body_urdf();
    const double a = 7000e3, e = 0.01, nu = 30.0 * 3.14159265358979323846 / 180.0;
    const double p = a * (1.0 - e * e), r = p / (1.0 + e * cos(nu));
    tu_write_text("lvlh.scn", "form orbit\ngravity point\norbit sma 7000e3 0.01 51.6 40 10 30\n"
                              "attitude_lvlh 1 0 0 0\n");
    char err[512];
    static csv t;
    CHECK_MSG(run("body.urdf --scenario lvlh.scn --dt 1 --t-end 1 --exact --out lvlh.csv", err,
                  sizeof(err)) == 0, "%s", err);
    CHECK(csv_load("lvlh.csv", &t) && t.rows == 2);
    CHECK_CLOSE(val(&t, 0, "radius"), r, 1e-15, 1.0);
    CHECK_CLOSE(val(&t, 0, "lvlh_qw"), 1.0, 1e-15, 1.0);
    CHECK(fabs(val(&t, 0, "lvlh_qx")) < 1e-15 && fabs(val(&t, 0, "lvlh_qy")) < 1e-15 &&
          fabs(val(&t, 0, "lvlh_qz")) < 1e-15);
    CHECK_CLOSE(val(&t, 0, "wy"), -sqrt(MU * p) / (r * r), 1e-14, 1.0);
    CHECK(fabs(val(&t, 0, "wx")) < 1e-18 && fabs(val(&t, 0, "wz")) < 1e-18);
    tu_write_text("lvlh.scn", "form orbit\ngravity point\norbit altitude 600e3 0 97 0 0 0\n"
                              "attitude_lvlh 0.7071067811865476 0 0 0.7071067811865476\n"
                              "angular_velocity 0 0 0.01\n");
    CHECK_MSG(run("body.urdf --scenario lvlh.scn --dt 1 --t-end 1 --exact --out lvlh.csv", err,
                  sizeof(err)) == 0, "%s", err);
    CHECK(csv_load("lvlh.csv", &t) && t.rows == 2);
    CHECK_CLOSE(val(&t, 0, "radius"), 6378137.0 + 600e3, 1e-15, 1.0);
    CHECK_CLOSE(val(&t, 0, "lvlh_qw"), sqrt(0.5), 1e-15, 1.0);
    CHECK_CLOSE(val(&t, 0, "lvlh_qz"), sqrt(0.5), 1e-15, 1.0);
    /* base frame = LVLH turned 90 deg about z: LVLH -y (the orbit rate's axis) is base +x;
     * plus the relative rate 0.01 about base z */
    const double n = sqrt(MU / pow(6378137.0 + 600e3, 3));
    CHECK_CLOSE(val(&t, 0, "wx"), -n, 1e-14, 1.0);
    CHECK(fabs(val(&t, 0, "wy")) < 1e-17);
    CHECK_CLOSE(val(&t, 0, "wz"), 0.01, 1e-15, 1.0);
}

/* A wheel (axis z, 0.2 kg m^2) driven with 0.3 N m for 1 s on the free body (Izz 500): the
 * wheel's absolute axial momentum 0.2 (w_z + Omega) becomes 0.3 N m s, the base turns the
 * other way at -0.3 / 500 rad/s, and the system's momentum stays zero. */
static void scripted_wheel_torque_exchanges_momentum(void)
{
    write_body_urdf();
    tu_write_text("wheel.scn", "form orbit\nwheel 0 0 2 0.2 0\nwheel_torque 1 0.5 1.5 0.3\n");
    char err[512];
    static csv t;
    CHECK_MSG(run("body.urdf --scenario wheel.scn --dt 0.01 --t-end 2 --exact --print-every 0.5 "
                  "--out wheel.csv", err, sizeof(err)) == 0, "%s", err);
    CHECK(csv_load("wheel.csv", &t) && t.rows == 5);
    const int last = t.rows - 1;
    CHECK_CLOSE(0.2 * (val(&t, last, "wz") + val(&t, last, "wheel_rate_1")), 0.3, 1e-12, 1.0);
    CHECK_CLOSE(val(&t, last, "wz"), -0.3 / 500.0, 1e-12, 1.0);
    CHECK(val(&t, 1, "wheel_u_1") == 0.3 && val(&t, last, "wheel_u_1") == 0.0);
    CHECK(fabs(val(&t, last, "hz")) < 1e-15);
    CHECK(col(&t, "radius") < 0 && col(&t, "events") < 0); /* columns only when used */
    /* an initial speed of 10 rad/s and friction 0.01 N m s: the system's momentum is the
     * wheel's 0.2 x 10 N m s and stays; the relative speed decays as
     * exp(-c (1/J_w + 1/I_zz) t) (the friction torque acts on both) */
    tu_write_text("wheel.scn", "form orbit\nwheel 0 0 1 0.2 0.01 10\n");
    CHECK_MSG(run("body.urdf --scenario wheel.scn --dt 0.01 --t-end 2 --exact --print-every 1 "
                  "--out wheel.csv", err, sizeof(err)) == 0, "%s", err);
    CHECK(csv_load("wheel.csv", &t) && t.rows == 3);
    CHECK(val(&t, 0, "wheel_rate_1") == 10.0 && val(&t, 0, "hz") == 2.0);
    CHECK_CLOSE(val(&t, 2, "hz"), 2.0, 1e-14, 1.0);
    CHECK_CLOSE(val(&t, 2, "wheel_rate_1"), 10.0 * exp(-0.01 * (1.0 / 0.2 + 1.0 / 500.0) * 2.0),
                1e-10, 1.0);
    CHECK_CLOSE(0.2 * (val(&t, 2, "wz") + val(&t, 2, "wheel_rate_1")) + 500.0 * val(&t, 2, "wz"),
                2.0, 1e-13, 1.0);
}

/* Fuel use, 5 kg/s for 2 s from the 1000 kg body moving at (1, 0.5, -0.2) m/s and turning:
 * keep_momenta keeps P and H (to round-off of 200 changes) and raises the kinetic energy by
 * 1000 / 990 (the same momenta on less mass); keep_rates keeps the velocities, so P, H (about
 * the inertial origin: r x m v and the spin, both in proportion to the mass) and the kinetic
 * energy all fall to 990 / 1000 of their values. */
static void fuel_use_conserves_momentum_as_msd_change_body_says(void)
{
    write_body_urdf();
    const char *names[7] = {"px", "py", "pz", "hx", "hy", "hz", "energy"};
    for (int mode = 0; mode < 2; ++mode) {
        char text[512];
        snprintf(text, sizeof(text),
                 "form orbit\nposition 3 -2 1\nvelocity 1 0.5 -0.2\nangular_velocity 0.1 0.2 0.3\n"
                 "mass_change 1 2 bus 5 %s\n",
                 mode == 0 ? "keep_momenta" : "keep_rates");
        tu_write_text("fuel.scn", text);
        char err[512];
        static csv t;
        CHECK_MSG(run("body.urdf --scenario fuel.scn --dt 0.01 --t-end 4 --exact --print-every 1 "
                      "--out fuel.csv", err, sizeof(err)) == 0, "%s", err);
        CHECK(csv_load("fuel.csv", &t) && t.rows == 5);
        const int last = t.rows - 1;
        CHECK(val(&t, 0, "events") == 0.0 && val(&t, 1, "events") == 1.0);
        for (int k = 0; k < 7; ++k) {
            const double f = k == 6 ? (mode == 0 ? 1000.0 / 990.0 : 0.99) : (mode == 0 ? 1.0 : 0.99);
            CHECK_CLOSE(val(&t, last, names[k]), f * val(&t, 0, names[k]), 1e-13, 1.0);
        }
        /* before the event nothing changed */
        CHECK_CLOSE(val(&t, 1, "energy"), val(&t, 0, "energy"), 1e-15, 1.0);
    }
}

/* Capture on the 7-joint arm at rest in free space (ORBIT form): the system's momentum after
 * the capture is the target's, 10 kg x 0.05 m/s along inertial x, and stays. Then the capture
 * and at once the release of the same part: the remaining body (body minus part, computed by
 * msd-sim) is the link as it was, which msd_release accepts (the sums to 1e-9), and the arm is
 * at rest again. */
static void capture_adds_the_targets_momentum(void)
{
    tu_write_text("capture.scn", "form orbit\n"
                                 "capture 0.5 7 10 0 0 0.2 0.1 0.1 0.1 0 0 0 0 0 0.2 0.05 0 0 0 0 0\n");
    char err[512];
    static csv t;
    CHECK_MSG(run(MODELS "/free_floating_7dof.urdf --scenario capture.scn --dt 0.01 --t-end 1 "
                         "--exact --print-every 0.25 --out capture.csv", err, sizeof(err)) == 0,
              "%s", err);
    CHECK(csv_load("capture.csv", &t) && t.rows == 5);
    /* at rest before: the target moves at 0.05 m/s along inertial x relative to the
     * (resting) point: P = 10 x 0.05 */
    CHECK(fabs(val(&t, 1, "px")) < 1e-15);
    CHECK_CLOSE(val(&t, 2, "px"), 0.5, 1e-12, 1.0);
    CHECK_CLOSE(val(&t, 4, "px"), 0.5, 1e-12, 1.0);
    CHECK(fabs(val(&t, 4, "py")) < 1e-12 && fabs(val(&t, 4, "pz")) < 1e-12);
    /* the release of the same part at once: the arm alone again, its momentum what the part
     * did not take */
    tu_write_text("capture.scn", "form orbit\n"
                                 "capture 0.5 7 10 0 0 0.2 0.1 0.1 0.1 0 0 0 0 0 0.2 0 0 0 0 0 0\n"
                                 "release 0.5 7 10 0 0 0.2 0.1 0.1 0.1 0 0 0\n");
    CHECK_MSG(run(MODELS "/free_floating_7dof.urdf --scenario capture.scn --dt 0.01 --t-end 1 "
                         "--exact --print-every 0.25 --out capture.csv", err, sizeof(err)) == 0,
              "%s", err);
    CHECK(csv_load("capture.csv", &t) && t.rows == 5);
    CHECK(val(&t, 4, "events") == 2.0);
    CHECK(fabs(val(&t, 4, "px")) < 1e-12 && fabs(val(&t, 4, "energy")) < 1e-20);
}

typedef struct bad_case {
    const char *scenario;
    const char *model; /* NULL: free_floating_7dof */
    const char *expect;
    int rc;
} bad_case;

/* Every new key: a malformed or out-of-range line is exit 2 with one line "file:line: ..."
 * and no output; an event the library refuses when it happens is exit 1 naming its line. */
static void bad_input_in_each_new_key(void)
{
    const bad_case cases[] = {
        {"gravity\n", NULL, "orb_bad.txt:1: 'gravity' takes point|j2", 2},
        {"gravity moon\n", NULL, "orb_bad.txt:1: 'gravity': the field must be point or j2", 2},
        {"gravity point -1\n", NULL, "orb_bad.txt:1: 'gravity': MU and RADIUS must be > 0", 2},
        {"gravity j2 3.9e14 0\n", NULL, "MU and RADIUS must be > 0", 2},
        {"gravity j2 3.9e14 6.4e6 nan\n", NULL, "orb_bad.txt:1: malformed number", 2},
        {"gravity point inf\n", NULL, "'gravity': values must be finite", 2},
        {"orbit sma 7e6 0 0 0 0\n", NULL, "orb_bad.txt:1: 'orbit' takes sma|altitude A E I NODE ARG NU", 2},
        {"orbit radius 7e6 0 0 0 0 0\n", NULL, "'orbit' takes sma|altitude", 2},
        {"orbit sma 7e6 1 0 0 0 0\n", NULL, "orb_bad.txt:1: 'orbit': the eccentricity must be in [0, 1)", 2},
        {"orbit sma 7e6 -0.1 0 0 0 0\n", NULL, "eccentricity", 2},
        {"# a\norbit sma -7e6 0 0 0 0 0\n", NULL, "orb_bad.txt:2: 'orbit': the periapsis radius", 2},
        {"orbit altitude -7e6 0 0 0 0 0\n", NULL, "orb_bad.txt:1: 'orbit': the periapsis radius", 2},
        {"orbit sma 7e6 0 x 0 0 0\n", NULL, "orb_bad.txt:1: malformed number", 2},
        {"orbit sma 7e6 0 0 0 0 inf\n", NULL, "'orbit': values must be finite", 2},
        {"\nattitude_lvlh 1 0 0 0\n", NULL, "orb_bad.txt:2: 'attitude_lvlh' needs an 'orbit' line", 2},
        {"orbit sma 7e6 0 0 0 0 0\nattitude_lvlh 0 0 0 0\n", NULL,
         "orb_bad.txt:2: attitude quaternion is zero", 2},
        {"attitude_lvlh 1 0 0\n", NULL, "'attitude_lvlh' takes 4 values, got 3", 2},
        {"wheel 1 0 0 0.1\n", NULL, "orb_bad.txt:1: 'wheel' takes AX AY AZ INERTIA FRICTION [SPEED]", 2},
        {"wheel 0 0 0 0.1 0\n", NULL, "orb_bad.txt:1: 'wheel': the axis is zero", 2},
        {"wheel 1 0 0 0 0\n", NULL, "'wheel': INERTIA must be > 0 and FRICTION >= 0", 2},
        {"wheel 1 0 0 0.1 -1\n", NULL, "'wheel': INERTIA must be > 0 and FRICTION >= 0", 2},
        {"wheel 1 0 0 0.1 0 inf\n", NULL, "'wheel': values must be finite", 2},
        {"wheel 1 0 0 1 0\nwheel 0 1 0 1 0\nwheel 0 0 1 1 0\nwheel 1 1 1 1 0\nwheel 1 -1 1 1 0\n",
         NULL, "orb_bad.txt:5: too many wheels (at most 4", 2},
        {"wheel_torque 1 0 1 0.1\n", NULL,
         "orb_bad.txt:1: 'wheel_torque': wheel must be 1..0 (the wheel lines above it)", 2},
        {"wheel 1 0 0 1 0\nwheel_torque 2 0 1 0.1\n", NULL, "orb_bad.txt:2: 'wheel_torque': wheel must be 1..1", 2},
        {"wheel 1 0 0 1 0\nwheel_torque 1 1 0 0.1\n", NULL, "orb_bad.txt:2: time window must have T1 > T0", 2},
        {"wheel 1 0 0 1 0\nwheel_torque 1 0 1 inf\n", NULL, "'wheel_torque': values must be finite", 2},
        {"wheel 1 0 0 1 0\nwheel_torque 1 0 1\n", NULL, "'wheel_torque' takes WHEEL T0 T1 U", 2},
        {"wheel_hold 1 1\n", NULL, "orb_bad.txt:1: 'wheel_hold' needs a 'wheel' line", 2},
        {"wheel 1 0 0 1 0\nwheel_hold -1 1\n", NULL, "orb_bad.txt:2: 'wheel_hold': KP and KD must be finite, >= 0", 2},
        {"wheel 1 0 0 1 0\nwheel_hold 1\n", NULL, "'wheel_hold' takes KP KD", 2},
        {"capture 1 7 10 0 0 0 1 1 1 0 0 0\n", NULL, "orb_bad.txt:1: 'capture' takes T BODY M", 2},
        {"capture -1 7 10 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL,
         "orb_bad.txt:1: 'capture': the time must be a finite number >= 0", 2},
        {"capture 1 8 10 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL, "orb_bad.txt:1: body must be 0 (base) .. n (n = 7)", 2},
        {"capture 1 no_link 10 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL,
         "orb_bad.txt:1: 'capture': no body named 'no_link'", 2},
        {"capture 1 7 0 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL, "'capture': the mass must be > 0", 2},
        {"capture 1 7 10 0 0 0 1 0 1 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL,
         "'capture': the inertia's diagonal JXX JYY JZZ must be > 0", 2},
        {"capture 1 7 10 0 0 0 1 1 1 0 0 0 0 0 0 0 inf 0 0 0 0\n", NULL, "'capture': values must be finite", 2},
        {"release 1 7 10 0 0 0 1 1 1 0 0\n", NULL, "orb_bad.txt:1: 'release' takes T BODY M", 2},
        {"release 1 7 10 0 0 0 1 1 1 0 0 x\n", NULL, "orb_bad.txt:1: malformed number", 2},
        {"mass_change 1 2 0\n", NULL, "orb_bad.txt:1: 'mass_change' takes T DURATION BODY RATE", 2},
        {"mass_change 1 0 0 1\n", NULL, "'mass_change': DURATION and RATE must be finite, > 0", 2},
        {"mass_change 1 2 0 1 keep_mass\n", NULL, "'mass_change': the mode must be keep_rates or keep_momenta", 2},
        {"mass_change 1 1e6 0 1\n", NULL, "orb_bad.txt:1: 'mass_change': RATE * DURATION = 1e+06 kg uses up", 2},
        {"mass_change inf 1 0 1\n", NULL, "'mass_change': the time must be a finite number >= 0", 2},
        {"capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "capture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\ncapture 0 0 1 0 0 0 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0\n"
         "mass_change 0 1 0 1\n", NULL, "orb_bad.txt:17: too many events", 2},
        /* refused when it happens: the run stops, exit 1, the event's line named */
        {"# the part is heavier than link 7\nrelease 0.05 7 100 0 0 0 1 1 1 0 0 0\n", NULL,
         "orb_bad.txt:2: the event at t = 0.05 s failed: MSD_ERR_MASS", 1},
        {"capture 0.05 7 1 0 0 0 10 10 100 0 0 0 0 0 0 0 0 0 0 0 0\n", NULL,
         "orb_bad.txt:1: the event at t = 0.05 s failed: MSD_ERR_INERTIA", 1},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i) {
        const bad_case *c = &cases[i];
        char args[2048], err[512];
        tu_write_text("orb_bad.txt", c->scenario);
        snprintf(args, sizeof(args), "%s/%s.urdf --scenario orb_bad.txt --t-end 0.1 --out orb_bad.csv",
                 MODELS, c->model != NULL ? c->model : "free_floating_7dof");
        remove("orb_bad.csv");
        const int rc = run(args, err, sizeof(err));
        CHECK_MSG(rc == c->rc, "case %zu: exit %d (%s)", i, rc, err);
        CHECK_MSG(strncmp(err, "orb_bad.txt:", 12) == 0 && strstr(err, c->expect) != NULL,
                  "case %zu: message '%s' lacks 'orb_bad.txt:...%s'", i, err, c->expect);
        char all[2048];
        CHECK(tu_read_all("orbit_stderr.txt", all, sizeof(all)) >= 0);
        CHECK_MSG(strchr(all, '\n') != NULL && strchr(all, '\n')[1] == '\0', "case %zu: not one line", i);
        CHECK_MSG(!tu_file_exists("orb_bad.csv") && !tu_file_exists("orb_bad.csv.tmp"),
                  "case %zu: an output file was left", i);
    }
}

/* msd-mc on the new keys: the LEO capture with its dispersed tumble rate and capture time
 * (examples/campaign_leo/leo.disp), 15 s: every run ok, the sampled values within their
 * ranges, each run's trajectory with the event's row; and the nominal campaign (no
 * dispersion) ends in msd-sim's final state, to the bit. */
static void msd_mc_disperses_the_capture(void)
{
    char cmd[4096], err[512];
    static csv t, s;
    CHECK(system("rm -rf leo_traj && mkdir leo_traj") == 0);
    snprintf(cmd, sizeof(cmd),
             "%s " MODELS "/free_floating_7dof.urdf --scenario " EXAMPLES "/leo_grapple.scn "
             "--dispersions " EXAMPLES "/campaign_leo/leo.disp --dt 0.005 --t-end 15 --runs 0:4 "
             "--traj leo_traj --traj-every 1 --quiet --out leo_mc.csv",
             MSD_MC_EXE);
    CHECK_MSG(tu_run_tool(cmd, "orbit_stdout.txt", "orbit_stderr.txt", err, sizeof(err)) == 0,
              "%s", err);
    CHECK(csv_load("leo_mc.csv", &t) && t.rows == 4);
    for (int r = 0; r < t.rows; ++r) {
        CHECK_MSG(strcmp(t.cell[r][col(&t, "status")], "ok") == 0, "run %d: %s", r,
                  t.cell[r][col(&t, "error")]);
        const double w = val(&t, r, "event.1.w"), tc = val(&t, r, "event.1.t");
        const double w0 = 0.069813170079773182; /* 4 deg/s */
        CHECK_MSG(w >= 0.5 * w0 && w <= 1.5 * w0 && tc >= 5.0 && tc <= 15.0, "run %d: %g %g", r, w, tc);
        char path[64];
        snprintf(path, sizeof(path), "leo_traj/run_%06d.csv", r);
        CHECK(csv_load(path, &s) && s.rows == 16);
        /* the capture's row: the first whole second after the sampled time */
        const int first = (int)ceil(tc - 1e-9);
        CHECK_MSG(val(&s, first - 1, "events") == 0.0 && val(&s, first, "events") == 1.0,
                  "run %d: capture at %g s", r, tc);
    }
    /* bad input in a new dispersion: one located line, exit 2, no output */
    const char *bad_disp[][2] = {
        {"seed 1\nevent.1.duration add normal 0 1\n",
         "leo_bad.disp:2: 'event.1.duration': event 1 is a capture: it has no such value"},
        {"seed 1\nwheel.4.inertia rel uniform -0.1 0.1\n",
         "leo_bad.disp:2: 'wheel.4.inertia': wheel must be 1..3 (the scenario's) or *"},
        {"seed 1\n\norbit.q add normal 0 1\n", "leo_bad.disp:3: 'orbit.q': expected orbit.a|e|i|node|arg|nu"},
    };
    for (size_t k = 0; k < sizeof(bad_disp) / sizeof(bad_disp[0]); ++k) {
        tu_write_text("leo_bad.disp", bad_disp[k][0]);
        remove("leo_bad.csv");
        snprintf(cmd, sizeof(cmd),
                 "%s " MODELS "/free_floating_7dof.urdf --scenario " EXAMPLES "/leo_grapple.scn "
                 "--dispersions leo_bad.disp --runs 0:2 --quiet --out leo_bad.csv",
                 MSD_MC_EXE);
        CHECK_MSG(tu_run_tool(cmd, "orbit_stdout.txt", "orbit_stderr.txt", err, sizeof(err)) == 2,
                  "case %zu: %s", k, err);
        CHECK_MSG(strstr(err, bad_disp[k][1]) == err, "case %zu: '%s'", k, err);
        char all[2048];
        CHECK(tu_read_all("orbit_stderr.txt", all, sizeof(all)) > 0 && strchr(all, '\n')[1] == '\0');
        CHECK(!tu_file_exists("leo_bad.csv") && !tu_file_exists("leo_bad.csv.tmp"));
    }
    tu_write_text("nominal.disp", "seed 0\nruns 1\n");
    snprintf(cmd, sizeof(cmd),
             "%s " MODELS "/free_floating_7dof.urdf --scenario " EXAMPLES "/leo_grapple.scn "
             "--dispersions nominal.disp --dt 0.005 --t-end 15 --quiet --out leo_nominal.csv",
             MSD_MC_EXE);
    CHECK_MSG(tu_run_tool(cmd, "orbit_stdout.txt", "orbit_stderr.txt", err, sizeof(err)) == 0,
              "%s", err);
    CHECK_MSG(run(MODELS "/free_floating_7dof.urdf --scenario " EXAMPLES "/leo_grapple.scn --dt 0.005 "
                         "--t-end 15 --print-every 15 --exact --out leo_nominal_sim.csv",
                  err, sizeof(err)) == 0, "%s", err);
    CHECK(csv_load("leo_nominal.csv", &t) && t.rows == 1);
    CHECK(csv_load("leo_nominal_sim.csv", &s) && s.rows == 2);
    const char *cols[] = {"x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz",
                          "theta_1", "theta_7", "thetadot_4"};
    for (size_t k = 0; k < sizeof(cols) / sizeof(cols[0]); ++k) {
        CHECK_MSG(val(&t, 0, cols[k]) == val(&s, 1, cols[k]), "%s: msd-mc %.17g, msd-sim %.17g",
                  cols[k], val(&t, 0, cols[k]), val(&s, 1, cols[k]));
    }
}

int main(void)
{
    if (tu_enter_work_dir("msd_sim_orbit_work", 1) != 0) {
        return 1;
    }
    RUN(leo_grapple_scenario_is_the_c_example_bit_for_bit);
    RUN(circular_orbit_closes_after_one_period);
    RUN(j2_regresses_the_node);
    RUN(local_vertical_attitude_and_rate);
    RUN(scripted_wheel_torque_exchanges_momentum);
    RUN(fuel_use_conserves_momentum_as_msd_change_body_says);
    RUN(capture_adds_the_targets_momentum);
    RUN(bad_input_in_each_new_key);
    RUN(msd_mc_disperses_the_capture);
    return TU_RESULT();
}
