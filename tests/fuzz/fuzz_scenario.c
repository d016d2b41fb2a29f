/* fuzz_scenario.c - bytes as an msd-sim scenario file (tools/msd_sim/scenario.h) for a model
 * with n joints (n from the first byte). Invariants: the status is in range; on error the
 * message is NUL-terminated, one line, and names a line within the text (0 for the whole file);
 * on success every value is finite where the format requires it, the attitude has unit norm,
 * the control points' times increase, and the loads' windows are non-empty; the gravity field,
 * orbit, wheels, wheel torques and events are within the ranges the format states. */
#include "fuzz_common.h"
#include "scenario.h"

#include <math.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) {
        return 0;
    }
    const int n = data[0] % (MSD_MAX_LINKS + 1);
    const char *text = (const char *)data + 1;
    const size_t len = size - 1;
    static scenario sc;
    scenario_defaults(&sc);
    int line = -1;
    char msg[200];
    memset(msg, 0x5a, sizeof(msg));
    const msd_status st = scenario_parse(text, len, n, &sc, &line, msg, sizeof(msg));
    FZ_REQUIRE((int)st >= 0 && (int)st < MSD_STATUS_COUNT);
    if (st != MSD_OK) {
        FZ_REQUIRE(memchr(msg, '\0', sizeof(msg)) != NULL);
        FZ_REQUIRE(strchr(msg, '\n') == NULL);
        size_t lines = 1;
        for (size_t i = 0; i < len; ++i) {
            lines += text[i] == '\n';
        }
        FZ_REQUIRE(line >= 0 && (size_t)line <= lines);
        return 0;
    }
    const double *q = sc.attitude;
    FZ_REQUIRE(fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0) < 1e-12);
    for (int i = 0; i < 3; ++i) {
        FZ_REQUIRE(isfinite(sc.position[i]) && isfinite(sc.velocity[i]) &&
                   isfinite(sc.angular_velocity[i]));
    }
    for (int k = 0; k < n; ++k) {
        FZ_REQUIRE(isfinite(sc.theta[k]) && isfinite(sc.thetadot[k]));
    }
    FZ_REQUIRE(sc.points >= 0 && sc.points <= MSD_CONTROL_MAX_POINTS);
    for (int i = 1; i < sc.points; ++i) {
        FZ_REQUIRE(sc.point[i].t > sc.point[i - 1].t);
    }
    FZ_REQUIRE(sc.loads >= 0 && sc.loads <= SCENARIO_MAX_LOADS);
    for (int i = 0; i < sc.loads; ++i) {
        FZ_REQUIRE(sc.load[i].t1 > sc.load[i].t0);
        FZ_REQUIRE(sc.load[i].body >= 0 && sc.load[i].body <= n);
    }
    FZ_REQUIRE(sc.gravity >= 0 && sc.gravity <= 2 && sc.mu > 0.0 && isfinite(sc.mu) &&
               sc.radius > 0.0 && isfinite(sc.radius) && isfinite(sc.j2));
    if (sc.orbit) {
        const double a = sc.orbit == 2 ? sc.radius + sc.orbit_a : sc.orbit_a;
        FZ_REQUIRE(sc.orbit_e >= 0.0 && sc.orbit_e < 1.0 && a * (1.0 - sc.orbit_e) > 0.0);
        FZ_REQUIRE(isfinite(sc.orbit_i) && isfinite(sc.orbit_node) && isfinite(sc.orbit_arg) &&
                   isfinite(sc.orbit_nu));
    }
    FZ_REQUIRE(!sc.attitude_lvlh || sc.orbit);
    FZ_REQUIRE(sc.wheels >= 0 && sc.wheels <= MSD_MAX_WHEELS);
    FZ_REQUIRE(!sc.wheel_hold || sc.wheels > 0);
    for (int i = 0; i < sc.wheels; ++i) {
        FZ_REQUIRE(sc.wheel_inertia[i] > 0.0 && isfinite(sc.wheel_inertia[i]) &&
                   sc.wheel_friction[i] >= 0.0 && isfinite(sc.wheel_friction[i]) &&
                   isfinite(sc.wheel_speed[i]));
    }
    FZ_REQUIRE(sc.wheel_torques >= 0 && sc.wheel_torques <= SCENARIO_MAX_WHEEL_TORQUES);
    for (int i = 0; i < sc.wheel_torques; ++i) {
        const scenario_wheel_torque *wt = &sc.wheel_torque[i];
        FZ_REQUIRE(wt->wheel >= 0 && wt->wheel < sc.wheels && wt->t1 > wt->t0 && isfinite(wt->u));
    }
    FZ_REQUIRE(sc.events >= 0 && sc.events <= SCENARIO_MAX_EVENTS);
    for (int i = 0; i < sc.events; ++i) {
        const scenario_event *e = &sc.event[i];
        FZ_REQUIRE(e->kind >= SCENARIO_CAPTURE && e->kind <= SCENARIO_MASS_CHANGE);
        FZ_REQUIRE(e->t >= 0.0 && isfinite(e->t) && e->body >= 0 && e->body <= n);
        if (e->kind == SCENARIO_MASS_CHANGE) {
            FZ_REQUIRE(e->rate > 0.0 && isfinite(e->rate) && e->duration > 0.0 &&
                       isfinite(e->duration));
        } else {
            FZ_REQUIRE(e->props.mass > 0.0 && isfinite(e->props.mass));
        }
    }
    return 0;
}
