"""Fuzzing of the binding's argument conversion: random shapes, dtypes, memory layouts,
NaN/Inf, wrong Python types and out-of-range integers for every array and index argument.
Every call must return or raise TypeError, ValueError, OverflowError or msd.Error: never
crash the interpreter (a crash fails the whole pytest run), never raise anything else; and a
sim poisoned by NaN must give msd.Error from the library, not garbage."""
import os

import numpy as np
import pytest

import msd

ALLOWED = (TypeError, ValueError, OverflowError, msd.Error)
SEED = 20261224
CASES = int(os.environ.get("MSD_FUZZ_CASES", "4000"))


def tree_model():
    """3 links: a revolute on the base, a prismatic on it, a revolute branch on the base."""
    I = np.diag([1.0, 1.2, 1.4])
    return msd.Model(mass=[100.0, 5.0, 3.0, 4.0], com=[[0, 0, 0], [0.3, 0, 0], [0.2, 0, 0],
                                                       [0, 0.3, 0]],
                     inertia=[50 * I, I, 0.5 * I, I], b=[[1, 0, 0], [0.6, 0, 0], [0, 1, 0]],
                     axis=[[0, 0, 1], [1, 0, 0], [0, 1, 0]], joint_type=[0, 1, 0],
                     parent=[0, 1, 0], damper_c=[0.1, 0.2, 0.0])


class Gen:
    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def array(self, shape):
        """A random candidate for an argument whose valid value is a float array of shape."""
        r = self.rng
        shape = tuple(shape)
        kind = int(r.integers(0, 16))
        good = r.normal(size=shape)
        if kind == 0:
            return good
        if kind == 1:
            x = good.copy()
            if x.size:
                x.flat[int(r.integers(0, x.size))] = r.choice([np.nan, np.inf, -np.inf, 1e308])
            return x
        if kind == 2:
            nd = int(r.integers(0, 4))
            return r.normal(size=tuple(int(d) for d in r.integers(0, 6, size=nd)))
        if kind == 3:      # non-contiguous view of the right shape
            big = r.normal(size=tuple(2 * d + 1 for d in shape) or (1,))
            return big[tuple(slice(None, None, 2) for _ in shape)][tuple(slice(0, d) for d in shape)]
        if kind == 4:
            return np.asfortranarray(good)
        if kind == 5:
            return good.astype(r.choice([np.float32, np.int64, np.bool_, np.uint8, np.float16]))
        if kind == 6:
            return good.astype(np.complex128)
        if kind == 7:
            return np.full(shape, None, dtype=object) if shape else [None]
        if kind == 8:
            return r.choice([1.5, 7, 10**30, -10**30, float("nan"), True])
        if kind == 9:
            return None
        if kind == 10:
            return r.choice(["abc", "", b"\x00\x01"])
        if kind == 11:
            return r.choice([{}, object(), (), [[]], {"a": 1}])
        if kind == 12:
            return good.tolist()
        if kind == 13:
            return np.zeros(()) if r.integers(2) else np.zeros((0,) + shape[1:])
        if kind == 14:
            return np.full(shape, "x")
        return good.astype(">f8")    # big-endian

    def index(self, n):
        r = self.rng
        return r.choice([0, 1, n, n + 1, -1, 2**31, -2**31 - 1, 2**70, 0.5, None, "1",
                         int(r.integers(-3, n + 3))])

    def scalar(self):
        r = self.rng
        return r.choice([0.01, 0.0, -0.01, float("nan"), float("inf"), 1e300, 5, None, "0.1",
                         10**400, [0.01], np.float32(0.01)])


def calls(g, sim, n):
    """(name, thunk) of one random call with random arguments."""
    nb = n + 1
    a = g.array
    choices = [
        ("Model", lambda: msd.Model(a((nb,)), a((nb, 3)), a((nb, 3, 3)), a((n, 3)), a((n, 4)),
                                     a((n, 3)), g.rng.choice([None, [0, 1, 0], [0, 2, 0], a((n,))]),
                                     g.rng.choice([None, [0, 1, 0], [0, 0, 3], [0, -1, 1], a((n,))]),
                                     a((n,)), a((n,)), a((n,)))),
        ("Sim", lambda: msd.Sim(sim.model, a((3,)), a((4,)), a((n,)), a((3,)), a((3,)), a((n,)))),
        ("set_state", lambda: sim.set_state(r=a((3,)), q=a((4,)), theta=a((n,)),
                                            v_base=a((3,)), w_base=a((3,)), thetadot=a((n,)),
                                            t=g.scalar())),
        ("field", lambda: setattr(sim, str(g.rng.choice(["P0", "H0", "r_inertial", "accel_inertial"])), a((3,)))),
        ("field_n", lambda: setattr(sim, str(g.rng.choice(["Ha", "theta", "u"])), a((n,)))),
        ("field_q", lambda: setattr(sim, "q_base", a((4,)))),
        ("field_loads", lambda: setattr(sim, str(g.rng.choice(["force", "moment"])), a((nb, 3)))),
        ("t", lambda: setattr(sim, "t", g.scalar())),
        ("form", lambda: setattr(sim, "form", g.rng.choice(["orbit", "paper", "x", 1, None]))),
        ("add_force", lambda: sim.add_force(g.index(n), a((3,)), a((3,)))),
        ("add_couple", lambda: sim.add_couple(g.index(n), a((3,)))),
        ("step", lambda: sim.step(g.scalar())),
        ("run", lambda: sim.run(g.scalar(), g.rng.choice([0, 1, 3, -1, None]),
                                every=g.rng.choice([1, 2, 0, -5]))),
        ("integrator", lambda: sim.set_integrator(g.rng.choice(["rk4", "rk45", "euler", 3]),
                                                  adaptive=g.rng.choice([True, False, 2, None]),
                                                  tol=g.scalar(), max_substeps=g.index(2000))),
        ("gains", lambda: sim.control_gains(g.scalar(), g.scalar(), joint=g.index(n))),
        ("natural", lambda: sim.control_natural(g.scalar(), g.scalar(), joint=g.index(n))),
        ("limits", lambda: sim.control_limits(g.scalar(), g.scalar(), g.scalar(), joint=g.index(n))),
        ("set_point", lambda: sim.control_set_point(g.index(n), g.scalar(), t=g.scalar(),
                                                    move=g.rng.choice([True, False]))),
        ("set_points", lambda: sim.control_set_points(a((n,)), t=g.scalar(), move=True)),
        ("script", lambda: sim.control_script(a((int(g.rng.integers(0, 40)),)),
                                              a((int(g.rng.integers(0, 4)), n)),
                                              move=g.rng.choice([True, [1, 0], a((2,))]))),
        ("reference", lambda: sim.control_reference(g.scalar())),
        ("end_time", lambda: sim.control_end_time(g.index(n))),
        ("gravity", lambda: sim.set_gravity(mu=g.scalar(), radius=g.scalar(), j2=g.scalar(),
                                            use_j2=g.rng.choice([True, False]))),
        ("gravity_acceleration", lambda: sim.gravity_acceleration(a((3,)))),
        ("point_pose", lambda: sim.point_pose(g.index(n), a((3,)))),
        ("point_velocity", lambda: sim.point_velocity(g.index(n), a((3,)))),
        ("point_jacobian", lambda: sim.point_jacobian(g.index(n), a((3,)))),
        ("generalized_jacobian", lambda: sim.generalized_jacobian(g.index(n), a((3,)))),
        ("inverse_dynamics", lambda: sim.inverse_dynamics(a((6 + n,)))),
        ("inverse_ff", lambda: sim.inverse_dynamics_free_floating(a((n,)))),
        ("dM", lambda: sim.mass_matrix_derivative(g.index(n))),
        ("state_vector", lambda: sim.set_state_vector(a((13 + 2 * n,)))),
        ("eigenvalues", lambda: msd.eigenvalues(a((int(g.rng.integers(0, 40)),) * 2))),
        ("singular_values", lambda: msd.singular_values(a((6, int(g.rng.integers(0, 25)))))),
        ("so_eig", lambda: msd.second_order_eigenvalues(*[a((3 + n, 3 + n)) for _ in range(5)])),
        ("urdf", lambda: msd.Model.from_urdf(text=g.rng.choice(
            ["", "<robot>", "<robot><link name='a'><inertial><mass value='nan'/></inertial></link></robot>",
             "\x00", "<robot>" + "<link name='x'/>" * 100 + "</robot>"]))),
        ("joint_rotation", lambda: sim.model.joint_rotation(g.index(n), g.scalar())),
        ("add_wheel", lambda: msd.Model.from_urdf(text=sim.model.to_urdf()).add_wheel(
            a((3,)), g.scalar(), g.scalar())),
    ]
    return choices[int(g.rng.integers(0, len(choices)))]


def evaluate(sim):
    """What a user does next: every result is finite or the library refuses with msd.Error."""
    for f in (sim.mass_matrix, sim.rates, sim.kinetic_energy, lambda: sim.step(0.01),
              sim.axial_inertias, sim.coriolis_matrix):
        try:
            out = f()
        except msd.Error:
            continue
        if out is not None:
            vals = out.values() if isinstance(out, dict) else out if isinstance(out, tuple) else [out]
            for v in vals:
                assert np.all(np.isfinite(np.asarray(v, dtype=float)))


def test_fuzz_argument_conversion():
    g = Gen(SEED)
    base = msd.Sim(tree_model(), w_base=[0.01, 0, 0.02], thetadot=[0.1, 0.01, -0.1])
    n = base.model.n
    outcome = {"ok": 0, "msd.Error": 0, "TypeError": 0, "ValueError": 0, "OverflowError": 0}
    for case in range(CASES):
        sim = base.copy()
        name, thunk = calls(g, sim, n)
        try:
            thunk()
            outcome["ok"] += 1
        except ALLOWED as e:
            outcome["msd.Error" if isinstance(e, msd.Error) else type(e).__name__] += 1
            if isinstance(e, msd.Error):
                assert e.status.startswith("MSD_ERR_") and e.code > 0 and str(e), (case, name)
        except Exception as e:  # noqa: BLE001 - anything else is a defect of the binding
            pytest.fail(f"case {case} ({name}): {type(e).__name__}: {e}")
        evaluate(sim)
    print(outcome)
    # the fuzz reached every outcome: successes and each kind of refusal
    assert all(v > CASES // 80 for k, v in outcome.items() if k != "OverflowError"), outcome


def test_non_contiguous_and_cast_inputs_are_the_same_values():
    sim = msd.Sim(tree_model())
    big = np.zeros((3, 8))
    big[1, ::2] = [0.3, 0.2, -0.1, 0.0]
    sim.set_state(theta=big[1, ::2][:3], w_base=np.array([0, 0, 1], dtype=np.int64))
    ref = msd.Sim(tree_model(), theta=[0.3, 0.2, -0.1], w_base=[0.0, 0.0, 1.0])
    np.testing.assert_array_equal(sim.mass_matrix(), ref.mass_matrix())
    np.testing.assert_array_equal(sim.H0, ref.H0)
