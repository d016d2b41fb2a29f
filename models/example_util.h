/* example_util.h - what the examples share: loading a URDF from models/, the base
 * attitude as an angle, and a failure exit that names the step. */
#ifndef MSD_EXAMPLE_UTIL_H
#define MSD_EXAMPLE_UTIL_H

#include "msd.h"
#include "msd_urdf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef MSD_MODELS_DIR
#define MSD_MODELS_DIR "models"
#endif

/* Loads MSD_MODELS_DIR/name into *m or exits with the parser's one-line message. */
static inline void example_load(const char *name, msd_model *m)
{
    static msd_urdf_parser parser; /* 0.3 MB: static storage */
    char path[1024];
    snprintf(path, sizeof(path), "%s/%s", MSD_MODELS_DIR, name);
    msd_urdf_error err;
    if (msd_urdf_load_file(&parser, path, m, &err) != MSD_OK) {
        fprintf(stderr, "%s\n", err.message);
        exit(2);
    }
}

static inline void example_check(msd_status st, const char *what, double t)
{
    if (st != MSD_OK) {
        fprintf(stderr, "%s failed at t = %g s: %s\n", what, t, msd_status_str(st));
        exit(1);
    }
}

/* Rotation angle (deg) of the attitude q relative to q0: 2 acos |q0* q|. */
static inline double example_angle_deg(const double q0[4], const double q[4])
{
    const double d = fabs(q0[0] * q[0] + q0[1] * q[1] + q0[2] * q[2] + q0[3] * q[3]);
    return 2.0 * acos(d > 1.0 ? 1.0 : d) * 57.29577951308232;
}

#endif /* MSD_EXAMPLE_UTIL_H */
