"""msd: momentum-state dynamics of a free-flying spacecraft carrying a tree of links.

The Python binding of the msd C library (include/msd.h is the manual; the docstrings here
repeat its frames and units). Conventions (msd.h):

- SI units: m, kg, s, rad, N, N m, kg m^2. A prismatic joint's angle is a displacement (m),
  its rate m/s, its torque a force (N).
- Body 0 is the free-flying base, links 1..n follow; per-link arrays hold joint k at index
  k - 1, per-body arrays body k at index k (0 = base).
- Quaternions are scalar first (w, x, y, z); "a <- b" maps frame-b components to frame a.
- V = [v_0; w_0; thetadot]: the inertial velocity of the base origin O_0 and the base's
  inertial angular velocity, both in base-frame components, then the joint rates.

Objects: Model (from arrays or Model.from_urdf), Sim (a state of a model with its loads,
joint controller, gravity and integrator; step, run, diagnostics, Jacobians, inverse
dynamics, linearisation, second-order form), Error (every library status other than MSD_OK).
Functions: eigenvalues, singular_values, second_order_eigenvalues, modes, load_urdf,
read_campaign (msd-mc's output).
"""
from ._msd import (CONTROL_MAX_POINTS, EARTH_J2, EARTH_MU, EARTH_RADIUS, MAX_LINKS,
                   MAX_WHEELS, PRISMATIC, REVOLUTE, Error, Model, Sim, eigenvalues,
                   second_order_eigenvalues, singular_values, status_name)
from .analysis import modes
from .campaign import read_campaign, read_csv

__all__ = ["Model", "Sim", "Error", "eigenvalues", "singular_values",
           "second_order_eigenvalues", "status_name", "modes", "load_urdf", "read_campaign",
           "read_csv", "MAX_LINKS", "MAX_WHEELS", "CONTROL_MAX_POINTS", "REVOLUTE",
           "PRISMATIC", "EARTH_MU", "EARTH_RADIUS", "EARTH_J2"]


def load_urdf(path, mimic_error=False):
    """Model.from_urdf(path): a URDF file as a Model (msd_urdf.h)."""
    return Model.from_urdf(path, mimic_error=mimic_error)
