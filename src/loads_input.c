/* loads_input.c - the public functions that fill an msd_loads: zeroing it, and adding a force
 * at a point or a couple to a body (docs/equations.md section 7). Argument checks, then the
 * sums; the loads stages of an evaluation are in loads.c. */
#include "msd_internal.h"

#include <string.h>

msd_status msd_loads_zero(msd_loads *loads)
{
    if (loads == NULL) {
        return MSD_ERR_NULL;
    }
    memset(loads, 0, sizeof(*loads));
    loads->callback = NULL;
    loads->user = NULL;
    loads->tangent = NULL;
    return MSD_OK;
}

static msd_status check_body_index(const msd_loads *loads, const msd_model *model, int body)
{
    msd_status st = msd_check_model(model);
    if (st != MSD_OK) {
        return st;
    }
    if (loads == NULL) {
        return MSD_ERR_NULL;
    }
    if (body < 0 || body > model->n) {
        return MSD_ERR_LINK_COUNT;
    }
    return MSD_OK;
}

/* The force's moment about O_k is rho x f (paper: g = tau + rho x f). */
msd_status msd_loads_add_force(msd_loads *loads, const msd_model *model, int body,
                               const double point[3], const double force[3])
{
    msd_status st = check_body_index(loads, model, body);
    if (st != MSD_OK) {
        return st;
    }
    if (point == NULL || force == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(point) || !v3_finite(force)) {
        return MSD_ERR_NONFINITE;
    }
    double mo[3], f_new[3], g_new[3];
    v3_cross(mo, point, force);
    for (int i = 0; i < 3; ++i) {
        f_new[i] = loads->force[body][i] + force[i];
        g_new[i] = loads->moment[body][i] + mo[i];
    }
    if (!v3_finite(f_new) || !v3_finite(g_new)) {
        return MSD_ERR_NONFINITE; /* the moment or a running sum overflowed */
    }
    v3_copy(loads->force[body], f_new);
    v3_copy(loads->moment[body], g_new);
    return MSD_OK;
}

msd_status msd_loads_add_couple(msd_loads *loads, const msd_model *model, int body,
                                const double couple[3])
{
    msd_status st = check_body_index(loads, model, body);
    if (st != MSD_OK) {
        return st;
    }
    if (couple == NULL) {
        return MSD_ERR_NULL;
    }
    if (!v3_finite(couple)) {
        return MSD_ERR_NONFINITE;
    }
    double g_new[3];
    for (int i = 0; i < 3; ++i) {
        g_new[i] = loads->moment[body][i] + couple[i];
    }
    if (!v3_finite(g_new)) {
        return MSD_ERR_NONFINITE;
    }
    v3_copy(loads->moment[body], g_new);
    return MSD_OK;
}
