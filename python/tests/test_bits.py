"""The binding against the C library bit for bit: the same scenarios run through the C API by
msd_py_bits (python/tests/bits_driver.c, built with the package, printing C99 %a) and through
msd here; every double must be equal to the bit."""
import math
import os
import subprocess

import numpy as np
import pytest

import msd


def c_results(build_dir, *args):
    exe = os.path.join(build_dir, "python", "msd_py_bits")
    out = subprocess.run([exe, *args], check=True, capture_output=True, text=True).stdout
    rows = {}
    for line in out.splitlines():
        name, *vals = line.split(" ")
        rows.setdefault(name, []).append(np.array([float.fromhex(v) for v in vals]))
    return {k: (v[0] if len(v) == 1 else np.array(v)) for k, v in rows.items()}


def same_bits(a, b):
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def check(c, name, value):
    assert same_bits(np.ravel(c[name]), np.ravel(value)), (name, c[name], value)


def check_state(c, tag, sim):
    check(c, tag + ".t", [sim.t])
    for f in ("P0", "H0", "Ha", "r_inertial", "q_base", "theta"):
        check(c, tag + "." + f, getattr(sim, f))


@pytest.mark.parametrize("model", ["free_floating_7dof.urdf", "two_arm_spacecraft.urdf"])
def test_urdf_scenario_bit_for_bit(repo, build_dir, model):
    path = os.path.join(repo, "models", model)
    c = c_results(build_dir, "urdf", path)
    m = msd.Model.from_urdf(path)
    n = m.n
    m.form = "orbit"
    k = np.arange(n)
    qn = math.sqrt(0.9 * 0.9 + 0.1 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3)
    sim = msd.Sim(m, r=[7.0e6, 1.0e3, -2.0e3], q=[0.9 / qn, 0.1 / qn, 0.2 / qn, 0.3 / qn], theta=0.1 * (k + 1),
                  v_base=[0.0, 7500.0, 0.0], w_base=[0.01, -0.02, 0.005],
                  thetadot=0.01 * (k - 3), t=0.0)
    check_state(c, "initial", sim)
    sim.set_gravity(use_j2=True)
    sim.control_natural(0.8, 0.9)
    sim.control_limits(50.0, 0.2, 0.1)
    sim.control_set_points(np.where(k % 2 == 0, 0.3, -0.3), t=0.0, move=True)
    sim.add_force(n, [0.1, 0.0, 0.0], [0.0, 0.5, 0.0])
    # half with step(), half with run(): both must be msd_step exactly
    for _ in range(100):
        sim.step(0.05)
    sim.run(0.05, 100, every=7)
    check_state(c, "rk4", sim)
    sim.set_integrator("rk45", adaptive=True, tol=1e-10)
    for _ in range(20):
        sim.step(0.1)
    check_state(c, "rk45", sim)
    r = sim.rates()
    check(c, "rates.v_base", r["v_base"])
    check(c, "rates.w_base", r["w_base"])
    check(c, "rates.thetadot", r["thetadot"])
    check(c, "control_torques", sim.control_torques())
    check(c, "kinetic_energy", [sim.kinetic_energy()])
    p, h = sim.momentum_inertial()
    check(c, "momentum.p", p)
    check(c, "momentum.h", h)
    rc, vc = sim.center_of_mass()
    check(c, "com.r", rc)
    check(c, "com.v", vc)
    check(c, "axial_inertias", sim.axial_inertias())
    check(c, "mass_matrix", sim.mass_matrix())
    check(c, "gravity_torque", sim.gravity_torque()[0])
    ff = sim.generalized_jacobian(n, [0.1, 0.0, 0.0])
    check(c, "Jg.row", ff["Jg"])
    check(c, "Jg.drift", ff["drift"])
    accel = np.concatenate([0.01 * np.arange(1, 4), -0.002 * np.arange(1, 4), 0.05 * (k % 3)])
    check(c, "inverse_dynamics", sim.inverse_dynamics(accel))
    A, B, _ = sim.linearize()
    check(c, "linearize.A", A)
    check(c, "linearize.B", B)


def nutation_model():
    """examples/nutation_damper_model.h's satellite, from arrays."""
    return msd.Model(mass=[400.0, 2.0], com=np.zeros((2, 3)),
                     inertia=[np.diag([80.0, 100.0, 150.0]), np.diag([0.5, 0.5, 0.5 * 1e-9])],
                     axis=[[1.0, 0.0, 0.0]], spring_k=[3.0], damper_c=[0.2])


def test_nutation_second_order_bit_for_bit(build_dir):
    c = c_results(build_dir, "nutation")
    sim = msd.Sim(nutation_model(), w_base=[0.0, 0.0, 2.0])
    so = sim.second_order()
    for key in "MDGK":
        check(c, "so." + key, so[key])
    md = msd.modes(sim)
    check(c, "eig.re", md["eigenvalues"].real)
    check(c, "eig.im", md["eigenvalues"].imag)
