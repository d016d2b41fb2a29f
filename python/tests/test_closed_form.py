"""A single revolute link on a free base against its closed form, written here in NumPy from
the kinetic energy (not from the library): the mass matrix, the momentum states, and the
conservation of the inertial momenta and of the energy under internal torques."""
import numpy as np
import pytest

import msd


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = skew(a)
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def quat_matrix(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


BASE = dict(m=500.0, c=np.array([0.05, -0.02, 0.1]),
            I=np.array([[120.0, 3.0, -2.0], [3.0, 150.0, 1.0], [-2.0, 1.0, 90.0]]))
LINK = dict(m=20.0, c=np.array([0.8, 0.1, -0.05]),
            I=np.array([[0.5, 0.02, 0.0], [0.02, 4.0, 0.01], [0.0, 0.01, 4.2]]),
            b=np.array([1.0, 0.5, -0.3]), q=np.array([0.9, 0.1, -0.3, 0.2]),
            axis=np.array([0.2, 0.3, 1.0]))


def model():
    return msd.Model(mass=[BASE["m"], LINK["m"]], com=[BASE["c"], LINK["c"]],
                     inertia=[BASE["I"], LINK["I"]], b=[LINK["b"]],
                     q=[LINK["q"] / np.linalg.norm(LINK["q"])], axis=[LINK["axis"]])


def mass_matrix(theta):
    """M(theta) from T = 1/2 sum (m |v_cm|^2 + w^T I w), base-frame components."""
    a = LINK["axis"] / np.linalg.norm(LINK["axis"])
    A = quat_matrix(LINK["q"]) @ rot(a, theta)         # link -> base
    ab = A @ a                                           # joint axis, base frame
    c1 = A @ LINK["c"]                                   # link com from O_1, base frame
    rho = LINK["b"] + c1                                 # link com from O_0
    Jv0 = np.hstack([np.eye(3), -skew(BASE["c"]), np.zeros((3, 1))])
    Jw0 = np.hstack([np.zeros((3, 3)), np.eye(3), np.zeros((3, 1))])
    Jv1 = np.hstack([np.eye(3), -skew(rho), np.cross(ab, c1)[:, None]])
    Jw1 = np.hstack([np.zeros((3, 3)), np.eye(3), ab[:, None]])
    I1 = A @ LINK["I"] @ A.T
    return (BASE["m"] * Jv0.T @ Jv0 + Jw0.T @ BASE["I"] @ Jw0
            + LINK["m"] * Jv1.T @ Jv1 + Jw1.T @ I1 @ Jw1)


def test_mass_matrix_and_momenta_closed_form():
    m = model()
    for theta in (0.0, 0.7, -2.1, 3.0):
        V = np.array([0.1, -0.2, 0.05, 0.01, 0.03, -0.02, 0.4])
        sim = msd.Sim(m, theta=[theta], v_base=V[:3], w_base=V[3:6], thetadot=V[6:])
        M = mass_matrix(theta)
        assert np.allclose(sim.mass_matrix(), M, rtol=0, atol=1e-12 * np.abs(M).max())
        p = M @ V                                        # p = [P0; H0; Ha] = M V
        scale = np.abs(p).max()
        assert np.allclose(sim.P0, p[:3], rtol=0, atol=1e-13 * scale)
        assert np.allclose(sim.H0, p[3:6], rtol=0, atol=1e-13 * scale)
        assert np.allclose(sim.Ha, p[6:], rtol=0, atol=1e-13 * scale)
        assert np.isclose(sim.kinetic_energy(), 0.5 * V @ M @ V, rtol=1e-13)
        assert np.allclose(sim.rates()["V"], V, rtol=0, atol=1e-13)
        assert np.isclose(sim.axial_inertias()[0], M[6, 6], rtol=1e-13)


@pytest.mark.parametrize("form,tol", [("orbit", 1e-13), ("paper", 1e-8)])
def test_internal_torque_conserves_inertial_momenta(form, tol):
    """ORBIT form: the momenta are constant to round-off under any step (docs/orbit_form.md);
    PAPER form: to the integrator's error (P0 and H0 turn with the base)."""
    m = model()
    m.form = form
    sim = msd.Sim(m, w_base=[0.01, 0.02, -0.03], thetadot=[0.2], v_base=[0.1, 0, 0])
    assert sim.form == form
    p0, h0 = sim.momentum_inertial()
    sim.u = [5.0]                                        # a joint motor torque: internal
    tr = sim.run(0.01, 2000, every=100)
    p1, h1 = sim.momentum_inertial()
    assert np.allclose(p1, p0, rtol=0, atol=tol * np.abs(p0).max())
    assert np.allclose(h1, h0, rtol=0, atol=tol * np.abs(h0).max())
    assert abs(tr["theta"][-1, 0] - tr["theta"][0, 0]) > 1.0  # the torque did move the joint
    np.testing.assert_array_equal(tr["u"][:, 0], 5.0)        # no controller: u is loads.u


def test_spring_joint_conserves_energy():
    m = msd.Model(mass=[BASE["m"], LINK["m"]], com=[BASE["c"], LINK["c"]],
                  inertia=[BASE["I"], LINK["I"]], b=[LINK["b"]],
                  q=[LINK["q"] / np.linalg.norm(LINK["q"])], axis=[LINK["axis"]],
                  spring_k=[30.0], spring_theta0=[0.0])
    sim = msd.Sim(m, theta=[0.5], w_base=[0.0, 0.0, 0.02])
    e0 = sim.kinetic_energy() + 0.5 * 30.0 * 0.5 ** 2
    tr = sim.run(0.002, 5000, every=50)
    e = []
    for theta, qb, P0, H0, Ha in zip(tr["theta"], tr["q_base"], tr["P0"], tr["H0"], tr["Ha"]):
        s = sim.copy()
        s.theta, s.q_base, s.P0, s.H0, s.Ha = theta, qb, P0, H0, Ha
        e.append(s.kinetic_energy() + 0.5 * 30.0 * theta[0] ** 2)
    assert np.max(np.abs(np.array(e) - e0)) < 1e-8 * e0
    assert np.ptp(tr["theta"][:, 0]) > 0.5                   # it oscillated
