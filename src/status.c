/* status.c - names of the status codes. */
#include "msd.h"

const char *msd_status_str(msd_status s)
{
    switch (s) {
    case MSD_OK: return "MSD_OK: success";
    case MSD_ERR_NULL: return "MSD_ERR_NULL: a required pointer is NULL";
    case MSD_ERR_LINK_COUNT: return "MSD_ERR_LINK_COUNT: link count or body index out of range";
    case MSD_ERR_MASS: return "MSD_ERR_MASS: a body mass is not positive";
    case MSD_ERR_INERTIA: return "MSD_ERR_INERTIA: an inertia is not symmetric positive definite or breaks the triangle inequality";
    case MSD_ERR_AXIS: return "MSD_ERR_AXIS: a joint axis is zero";
    case MSD_ERR_QUATERNION: return "MSD_ERR_QUATERNION: a quaternion is far from unit norm";
    case MSD_ERR_NONFINITE: return "MSD_ERR_NONFINITE: NaN or Inf in an input or a result";
    case MSD_ERR_SINGULAR: return "MSD_ERR_SINGULAR: the mass matrix is not numerically positive definite";
    case MSD_ERR_DT: return "MSD_ERR_DT: the time step is not finite and positive";
    case MSD_ERR_OPTION: return "MSD_ERR_OPTION: an integrator option is out of range";
    case MSD_ERR_MODEL: return "MSD_ERR_MODEL: the model was not built by msd_model_build or fails the checks of every call (counts, enums, composite masses: msd_model)";
    case MSD_ERR_CALLBACK: return "MSD_ERR_CALLBACK: the load callback reported failure";
    case MSD_ERR_IO: return "MSD_ERR_IO: a file could not be opened, read or written";
    case MSD_ERR_PARSE: return "MSD_ERR_PARSE: malformed input text";
    case MSD_ERR_UNSUPPORTED: return "MSD_ERR_UNSUPPORTED: a construct msd does not support";
    case MSD_ERR_TOPOLOGY: return "MSD_ERR_TOPOLOGY: not a serial chain";
    case MSD_ERR_MISSING: return "MSD_ERR_MISSING: a required element or attribute is missing";
    case MSD_ERR_CAPACITY: return "MSD_ERR_CAPACITY: input exceeds a fixed capacity";
    case MSD_ERR_NOT_STEADY: return "MSD_ERR_NOT_STEADY: not a steady motion (joint rates)";
    case MSD_ERR_CONVERGENCE: return "MSD_ERR_CONVERGENCE: an iteration did not converge within its bound";
    case MSD_ERR_ALIAS: return "MSD_ERR_ALIAS: an argument overlaps the workspace";
    case MSD_ERR_SIZE: return "MSD_ERR_SIZE: a matrix or array dimension out of range";
    case MSD_ERR_NO_EVALUATION: return "MSD_ERR_NO_EVALUATION: the workspace holds no evaluation of this model";
    case MSD_STATUS_COUNT: break;
    }
    return "unknown msd_status";
}

const char *msd_status_name(msd_status s)
{
    switch (s) {
    case MSD_OK: return "MSD_OK";
    case MSD_ERR_NULL: return "MSD_ERR_NULL";
    case MSD_ERR_LINK_COUNT: return "MSD_ERR_LINK_COUNT";
    case MSD_ERR_MASS: return "MSD_ERR_MASS";
    case MSD_ERR_INERTIA: return "MSD_ERR_INERTIA";
    case MSD_ERR_AXIS: return "MSD_ERR_AXIS";
    case MSD_ERR_QUATERNION: return "MSD_ERR_QUATERNION";
    case MSD_ERR_NONFINITE: return "MSD_ERR_NONFINITE";
    case MSD_ERR_SINGULAR: return "MSD_ERR_SINGULAR";
    case MSD_ERR_DT: return "MSD_ERR_DT";
    case MSD_ERR_OPTION: return "MSD_ERR_OPTION";
    case MSD_ERR_MODEL: return "MSD_ERR_MODEL";
    case MSD_ERR_CALLBACK: return "MSD_ERR_CALLBACK";
    case MSD_ERR_IO: return "MSD_ERR_IO";
    case MSD_ERR_PARSE: return "MSD_ERR_PARSE";
    case MSD_ERR_UNSUPPORTED: return "MSD_ERR_UNSUPPORTED";
    case MSD_ERR_TOPOLOGY: return "MSD_ERR_TOPOLOGY";
    case MSD_ERR_MISSING: return "MSD_ERR_MISSING";
    case MSD_ERR_CAPACITY: return "MSD_ERR_CAPACITY";
    case MSD_ERR_NOT_STEADY: return "MSD_ERR_NOT_STEADY";
    case MSD_ERR_CONVERGENCE: return "MSD_ERR_CONVERGENCE";
    case MSD_ERR_ALIAS: return "MSD_ERR_ALIAS";
    case MSD_ERR_SIZE: return "MSD_ERR_SIZE";
    case MSD_ERR_NO_EVALUATION: return "MSD_ERR_NO_EVALUATION";
    case MSD_STATUS_COUNT: break;
    }
    return "MSD_STATUS_UNKNOWN";
}

int msd_capacity(void)
{
    return MSD_MAX_LINKS;
}
