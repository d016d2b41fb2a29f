"""The binding's behaviour: errors (status, message, URDF file and line), URDF loading and
writing, run() against step(), the controller, gravity, the toolkit's identities, the
linearisation's ordering, the nutation damper's modes and msd-mc's files."""
import os
import subprocess

import numpy as np
import pytest

import msd

MODELS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "models")
ARM7 = os.path.join(MODELS, "free_floating_7dof.urdf")


def bits_equal(a, b):
    return np.array_equal(np.asarray(a).view(np.uint64), np.asarray(b).view(np.uint64))


def test_urdf_error_names_file_and_line(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text('<robot name="r">\n  <link name="base">\n    <inertial>\n'
                    '      <mass value="-3"/>\n    </inertial>\n  </link>\n</robot>\n')
    with pytest.raises(msd.Error) as e:
        msd.Model.from_urdf(str(path))
    assert e.value.line == 4
    # the library shows a path longer than 63 bytes as "..." and its end (msd_urdf.h)
    assert "bad.urdf:4: link 'base': negative mass" in str(e.value)
    assert e.value.status.startswith("MSD_ERR_") and e.value.function == "from_urdf"
    with pytest.raises(msd.Error) as e:
        msd.Model.from_urdf(str(tmp_path / "missing.urdf"))
    assert e.value.status == "MSD_ERR_IO" and e.value.line is None
    assert "missing.urdf" in str(e.value)
    with pytest.raises(msd.Error) as e:
        msd.Model.from_urdf(text='<robot>\n<link name="a">\n<inertial><mass value="1e999"/>')
    assert e.value.status == "MSD_ERR_PARSE" and e.value.line == 3
    assert str(e.value).startswith("line 3: ")
    with pytest.raises(TypeError):
        msd.Model.from_urdf()
    with pytest.raises(TypeError):
        msd.Model.from_urdf(ARM7, text="<robot/>")


def test_mimic_warning_and_error():
    path = os.path.join(MODELS, "arm7_gripper.urdf")
    m = msd.load_urdf(path)
    assert len(m.warnings) == 1 and "mimics joint 'finger_joint1'" in m.warnings[0]
    assert m.warnings[0].startswith(f"{path}:207: ")
    with pytest.raises(msd.Error) as e:
        msd.load_urdf(path, mimic_error=True)
    assert e.value.status == "MSD_ERR_UNSUPPORTED" and e.value.line == 207


def test_model_errors_name_the_body():
    I = np.eye(3)
    args = dict(mass=[10.0, 1.0, 1.0], com=np.zeros((3, 3)), inertia=[I, I, I])
    msd.Model(**args)
    with pytest.raises(msd.Error) as e:
        msd.Model(**{**args, "mass": [10.0, 1.0, -1.0]})
    assert e.value.status == "MSD_ERR_MASS" and e.value.body == 2
    with pytest.raises(msd.Error) as e:
        msd.Model(**{**args, "inertia": [I, np.diag([1.0, 1.0, 3.0]), I]})
    assert e.value.status == "MSD_ERR_INERTIA" and e.value.body == 1
    with pytest.raises(msd.Error) as e:
        msd.Model(**args, parent=[0, 2])
    assert e.value.status == "MSD_ERR_TOPOLOGY"
    with pytest.raises(msd.Error) as e:
        msd.Model(**args, joint_type=[0, 7])
    assert e.value.status == "MSD_ERR_OPTION"
    with pytest.raises(msd.Error) as e:
        msd.Model(mass=np.ones(msd.MAX_LINKS + 2), com=np.zeros((msd.MAX_LINKS + 2, 3)),
                  inertia=np.tile(I, (msd.MAX_LINKS + 2, 1, 1)))
    assert e.value.status == "MSD_ERR_LINK_COUNT"
    with pytest.raises(ValueError, match=r"com: expected shape \(3, 3\), got \(2, 3\)"):
        msd.Model(**{**args, "com": np.zeros((2, 3))})
    with pytest.raises(TypeError, match="inertia"):
        msd.Model(**{**args, "inertia": np.zeros((3, 3, 3), dtype=complex)})
    with pytest.raises(ValueError, match="names"):
        msd.Model(**args, names=["a", "b"])


def test_urdf_round_trip_and_arrays(tmp_path):
    m = msd.load_urdf(os.path.join(MODELS, "two_arm_spacecraft.urdf"))
    m2 = msd.Model.from_urdf(text=m.to_urdf("copy"))
    a, a2 = m.arrays(), m2.arrays()
    for k in ("mass", "com", "inertia", "b", "q", "axis", "joint_type", "parent"):
        assert bits_equal(a[k], a2[k]), k
    assert a["names"][0] and a["joint_names"] == a2["joint_names"]
    out = tmp_path / "copy.urdf"
    m.write_urdf(str(out), robot_name="copy")
    assert out.read_text() == m.to_urdf("copy")
    with pytest.raises(msd.Error) as e:
        m.write_urdf(str(tmp_path / "no_dir" / "x.urdf"))
    assert e.value.status == "MSD_ERR_IO"
    m3 = msd.Model(**a)
    assert m3.n == m.n == 12 and np.array_equal(m3.arrays()["parent"], a["parent"])
    theta = np.linspace(-1, 1, m.n)
    M = msd.Sim(m, theta=theta).mass_matrix()
    M3 = msd.Sim(m3, theta=theta).mass_matrix()
    assert np.allclose(M, M3, rtol=0, atol=1e-13 * np.abs(M).max())


def test_run_is_step_bit_for_bit_and_failure_keeps_rows():
    m = msd.load_urdf(ARM7)
    a = msd.Sim(m, w_base=[0.01, 0, 0], thetadot=np.full(7, 0.02))
    a.control_natural(0.5, 0.9)
    a.control_set_points(np.full(7, 0.2), move=True)
    b = a.copy()
    tr = a.run(0.02, 30, every=3)
    assert tr["t"].shape == (11,) and tr["theta"].shape == (11, 7)
    for i in range(30):
        b.step(0.02)
        if (i + 1) % 3 == 0:
            row = (i + 1) // 3
            assert bits_equal(tr["theta"][row], b.theta) and bits_equal(tr["H0"][row], b.H0)
            assert bits_equal(tr["u"][row], b.control_torques())
            assert bits_equal(tr["w_base"][row], b.rates()["w_base"])
    assert bits_equal(a.get_state()["Ha"], b.Ha)
    before = a.state_vector()
    with pytest.raises(msd.Error) as e:
        a.run(float("nan"), 10)
    assert e.value.status == "MSD_ERR_DT"
    assert e.value.trajectory["t"].shape == (1,)
    assert bits_equal(a.state_vector(), before)
    with pytest.raises(ValueError):
        a.run(0.01, -1)


def test_controller_move_reaches_target():
    m = msd.load_urdf(ARM7)
    sim = msd.Sim(m)
    target = np.array([0.4, -0.3, 0.2, 0.5, -0.2, 0.1, 0.3])
    sim.control_natural(2.0, 1.0)
    sim.control_limits(u_max=100.0, rate_max=0.2, accel_max=0.2)
    sim.control_set_points(target, t=0.0, move=True)
    t_end = sim.control_end_time()
    th, thd, thdd = sim.control_reference(t_end)
    np.testing.assert_array_equal(th, target)
    np.testing.assert_array_equal(thd, 0.0)
    tr = sim.run(0.01, int((t_end + 15.0) / 0.01), every=10)
    assert np.max(np.abs(tr["theta"][-1] - target)) < 1e-3
    assert np.max(np.abs(tr["thetadot"])) < 0.2 * 1.5     # the rate limit shapes the move
    assert np.max(np.abs(tr["u"])) <= 100.0
    last = sim.control_last
    assert last["has_last"] and last["u"].shape == (7,)
    with pytest.raises(msd.Error) as e:
        sim.control_gains(-1.0, 1.0)
    assert e.value.status == "MSD_ERR_OPTION"
    with pytest.raises(msd.Error) as e:
        sim.control_set_point(8, 0.1)
    assert e.value.status == "MSD_ERR_LINK_COUNT"


def test_gravity_point_mass_closed_form():
    sim = msd.Sim(msd.load_urdf(ARM7), r=[7.0e6, 0, 0], v_base=[0, 7546.0, 0])
    sim.set_gravity()
    r = np.array([4.0e6, -5.0e6, 2.0e6])
    a = sim.gravity_acceleration(r)
    assert np.allclose(a, -msd.EARTH_MU * r / np.linalg.norm(r) ** 3, rtol=1e-15, atol=0)
    assert sim.gravity_on and not sim.control_on
    sim.set_gravity(use_j2=True)
    aj = sim.gravity_acceleration(r)
    assert 1e-4 < np.linalg.norm(aj - a) / np.linalg.norm(a) < 1e-2  # J2 is a 1e-3 effect
    with pytest.raises(msd.Error) as e:
        sim.set_gravity(mu=-1.0)
    assert e.value.status == "MSD_ERR_OPTION"
    g = sim.gravity_loads()
    assert g["force"].shape == (8, 3) and np.all(np.isfinite(g["force"]))


def test_jacobians_give_point_velocities():
    m = msd.load_urdf(ARM7)
    V = np.concatenate([[0.1, -0.2, 0.05], [0.01, 0.03, -0.02], np.linspace(-0.3, 0.3, 7)])
    sim = msd.Sim(m, q=[0.5, 0.5, 0.5, 0.5], theta=np.linspace(0.2, 1.0, 7),
                  v_base=V[:3], w_base=V[3:6], thetadot=V[6:])
    point = [0.05, 0.02, 0.1]
    Jb, J = sim.point_jacobian(7, point)
    v, w = sim.point_velocity(7, point)
    assert np.allclose(Jb @ V[:6] + J @ V[6:], np.concatenate([v, w]), rtol=0, atol=1e-13)
    ff = sim.generalized_jacobian(7, point)   # free floating: the momenta fix the base motion
    assert np.allclose(ff["Jg"] @ V[6:] + ff["drift"], np.concatenate([v, w]), rtol=0,
                       atol=1e-13)
    assert np.allclose(ff["base_map"] @ V[6:] + ff["base_drift"], V[:6], rtol=0, atol=1e-13)
    sv = msd.singular_values(ff["Jg"])
    assert sv.shape == (6,) and np.all(np.diff(sv) <= 0)
    kin = sim.kinematics()
    r, R = sim.point_pose(7, point)
    assert np.allclose(r, kin["r"][7] + kin["R"][7] @ point, atol=1e-12)
    C, Mdot = sim.coriolis_matrix()
    assert np.allclose(C + C.T, Mdot, atol=1e-12)
    dM = sum(sim.mass_matrix_derivative(k + 1) * V[6 + k] for k in range(7))
    assert np.allclose(dM, Mdot, atol=1e-12)


def test_inverse_dynamics_reproduces_the_acceleration():
    """The generalised force from inverse_dynamics, applied as loads (force[0], moment[0], u),
    makes the rates change at the requested acceleration (a difference of the rates over two
    short RK4 steps)."""
    m = msd.load_urdf(ARM7)
    sim = msd.Sim(m, theta=np.linspace(0.1, 0.7, 7), thetadot=np.full(7, 0.05))
    accel = np.concatenate([[0.01, 0.0, -0.02], [0.003, -0.001, 0.002], np.linspace(-0.1, 0.1, 7)])
    q = sim.inverse_dynamics(accel, loads=False)
    sim.force = np.vstack([q[:3], np.zeros((7, 3))])
    sim.moment = np.vstack([q[3:6], np.zeros((7, 3))])
    sim.u = q[6:]
    V0 = sim.rates()["V"]
    h = 1e-4
    full, half = sim.copy(), sim.copy()
    full.step(h)
    half.step(h / 2)
    Vf = full.rates()["V"]
    Vh = half.rates()["V"]
    acc_num = (4 * Vh - 3 * V0 - Vf) / h     # second-order one-sided difference of the rates
    assert np.allclose(acc_num, accel, rtol=0, atol=1e-6)
    base, u = sim.inverse_dynamics_free_floating(np.zeros(7), loads=False)
    assert base.shape == (6,) and u.shape == (7,)


def test_linearize_orders_as_state_vector():
    m = msd.load_urdf(ARM7)
    sim = msd.Sim(m, w_base=[0.0, 0.0, 0.01], thetadot=np.full(7, 0.01))
    A, B, f = sim.linearize()
    nx = 13 + 2 * 7
    assert A.shape == (nx, nx) and B.shape == (nx, 7 + 6) and f.shape == (nx,)
    d = sim.derivatives()
    fd = np.concatenate([d["P0"], d["H0"], d["Ha"], d["r_inertial"], d["q_base"], d["theta"]])
    assert bits_equal(f, fd)
    x = sim.state_vector()
    sim2 = sim.copy()
    sim2.set_state_vector(x)
    assert bits_equal(sim2.state_vector(), x)


def test_linearize_methods():
    m = msd.load_urdf(ARM7)
    sim = msd.Sim(m, w_base=[0.0, 0.02, 0.01], thetadot=np.full(7, 0.05))
    Ae, Be, fe = sim.linearize(method="exact")
    Ad, Bd, fd = sim.linearize(method="difference")
    Aa, Ba, fa = sim.linearize()
    assert bits_equal(Aa, Ae) and bits_equal(Ba, Be)  # auto: the closed form, no callback here
    assert bits_equal(fe, fd)
    assert np.max(np.abs(Ae - Ad)) < 1e-8 * np.max(np.abs(Ae))
    assert np.max(np.abs(Be - Bd)) < 1e-8 * np.max(np.abs(Be))
    with pytest.raises(ValueError):
        sim.linearize(method="complex-step")


def test_step_jacobians_match_differences_of_step():
    m = msd.load_urdf(ARM7)
    for method in ("rk4", "rk45"):
        sim = msd.Sim(m, w_base=[0.01, -0.02, 0.03], thetadot=np.linspace(-0.1, 0.1, 7))
        sim.set_integrator(method=method)
        dt = 0.02
        Phi, Gamma, x_next = sim.step_jacobians(dt)
        x0 = sim.state_vector()
        stepped = sim.copy()
        stepped.step(dt)
        assert bits_equal(x_next, stepped.state_vector())
        assert bits_equal(sim.state_vector(), x0)  # the sim is not stepped
        nx = x0.size
        iq = 9 + 7  # P0, H0, Ha (7), r: then q
        D = np.zeros((nx, nx))
        for j in range(nx):
            h = 1e-4 * (1.0 + abs(x0[j]))
            cols = []
            for hh in (h, h / 2):
                f = []
                for sgn in (1.0, -1.0):
                    x = x0.copy()
                    x[j] += sgn * hh
                    # a step does not depend on |q| (msd_linearize.h): normalise the moved q
                    x[iq:iq + 4] /= np.linalg.norm(x[iq:iq + 4])
                    s2 = sim.copy()
                    s2.set_state_vector(x)
                    s2.step(dt)
                    f.append(s2.state_vector())
                cols.append((f[0] - f[1]) / (2 * hh))
            D[:, j] = (4 * cols[1] - cols[0]) / 3
        assert np.max(np.abs(Phi - D)) < 1e-9 * np.max(np.abs(D))
        # Gamma: the joint torques and the base force and moment, through set_loads' u
        assert Gamma.shape == (nx, 7 + 6)
        G = np.zeros_like(Gamma)
        for j in range(7):
            f = []
            for sgn in (1.0, -1.0):
                s2 = sim.copy()
                u = np.zeros(7)
                u[j] = sgn * 1.0  # the step is affine in u but for the stages' nonlinearity
                s2.u = u
                s2.step(dt)
                f.append(s2.state_vector())
            G[:, j] = (f[0] - f[1]) / 2.0
        assert np.max(np.abs(Gamma[:, :7] - G[:, :7])) < 1e-6 * np.max(np.abs(Gamma[:, :7]))
        Phi_d, Gamma_d, x_d = sim.step_jacobians(dt, method="difference", loads=False)
        assert bits_equal(x_d, x_next)
        assert np.max(np.abs(Phi_d - Phi)) < 1e-8 * np.max(np.abs(Phi))
        assert np.max(np.abs(Gamma_d - Gamma)) < 1e-8 * np.max(np.abs(Gamma))
    sim.set_integrator(method="rk45", adaptive=True, tol=1e-9)
    with pytest.raises(msd.Error) as e:
        sim.step_jacobians(0.01)
    assert e.value.status == "MSD_ERR_OPTION"


def nutation(iz):
    return msd.Model(mass=[400.0, 2.0], com=np.zeros((2, 3)),
                     inertia=[np.diag([80.0, 100.0, iz]), np.diag([0.5, 0.5, 0.5e-9])],
                     axis=[[1.0, 0.0, 0.0]], spring_k=[3.0], damper_c=[0.2])


def test_nutation_damper_modes():
    """A major-axis spinner with a damped pendulum: every oscillatory mode decays; the same
    damper on a minor-axis spinner grows (energy-sink instability)."""
    major = msd.modes(msd.Sim(nutation(150.0), w_base=[0, 0, 2.0]))
    assert np.all(major["form"]["h0"] == 0) or np.max(np.abs(major["form"]["h0"])) < 1e-9
    s = major["eigenvalues"]
    scale = np.abs(s).max()
    damped = s[(s.imag > 0) & (s.real < -1e-9 * scale)]
    assert len(damped) >= 2                      # nutation and pendulum modes, both decaying
    assert np.max(s.real) < 1e-9 * scale         # none grows (the spin-tilt pair sits at 0)
    assert np.all(major["damping"][major["frequency"] > 0] > -1e-9)
    minor = msd.modes(msd.Sim(nutation(60.0), w_base=[0, 0, 2.0]))
    assert np.max(minor["eigenvalues"].real) > 1e-6
    with pytest.raises(msd.Error) as e:
        msd.Sim(nutation(150.0), w_base=[0, 0, 2.0], thetadot=[0.1]).second_order()
    assert e.value.status == "MSD_ERR_NOT_STEADY"


def test_read_campaign(tmp_path, repo, build_dir):
    mc = os.path.join(build_dir, "tools", "msd-mc")
    if not os.path.exists(mc):
        pytest.skip("msd-mc not built (MSD_BUILD_TOOLS=OFF)")
    disp = tmp_path / "d.disp"
    disp.write_text("seed 7\nruns 3\nmass.* rel uniform -0.05 0.05\n"
                    "angular_velocity.* add normal 0 1e-3\n")
    traj = tmp_path / "traj"
    traj.mkdir()
    out = tmp_path / "rows.csv"
    subprocess.run([mc, ARM7, "--dispersions", str(disp), "--dt", "0.05", "--t-end", "1",
                    "--out", str(out), "--traj", str(traj), "--quiet"], check=True)
    rows, trajs = msd.read_campaign(str(out), traj=str(traj), pandas=False)
    assert list(rows["run"]) == [0, 1, 2] and list(rows["status"]) == ["ok"] * 3
    assert rows["seed"].dtype == np.int64 and rows["theta_7"].dtype == np.float64
    assert sorted(trajs) == [0, 1, 2]
    last = {k: v[-1] for k, v in trajs[2].items()}
    assert last["t"] == rows["t_end"][2] == 1.0
    for c in ("qw", "wx", "theta_3", "thetadot_7"):   # msd-sim's CSV has fewer digits
        assert np.isclose(last[c], rows[c][2], rtol=1e-12, atol=1e-15), c
    jl = tmp_path / "rows.jsonl"
    subprocess.run([mc, ARM7, "--dispersions", str(disp), "--dt", "0.05", "--t-end", "1",
                    "--out", str(jl), "--quiet"], check=True)
    rj, _ = msd.read_campaign(str(jl), pandas=False)
    assert bits_equal(rj["att_max_deg"], rows["att_max_deg"])
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n3\n")
    with pytest.raises(ValueError, match="bad.csv:3"):
        msd.read_csv(str(bad))


def test_read_campaign_pandas(tmp_path, build_dir):
    """With pandas installed (python3-pandas), the default gives DataFrames of the same values."""
    pd = pytest.importorskip("pandas")
    mc = os.path.join(build_dir, "tools", "msd-mc")
    if not os.path.exists(mc):
        pytest.skip("msd-mc not built (MSD_BUILD_TOOLS=OFF)")
    disp = tmp_path / "d.disp"
    disp.write_text("seed 3\nruns 2\nmass.* rel uniform -0.05 0.05\n")
    (tmp_path / "traj").mkdir()
    out = tmp_path / "rows.csv"
    subprocess.run([mc, ARM7, "--dispersions", str(disp), "--dt", "0.05", "--t-end", "0.5",
                    "--out", str(out), "--traj", str(tmp_path / "traj"), "--quiet"], check=True)
    rows, trajs = msd.read_campaign(str(out), traj=str(tmp_path / "traj"))
    plain, _ = msd.read_campaign(str(out), pandas=False)
    assert isinstance(rows, pd.DataFrame) and isinstance(trajs[1], pd.DataFrame)
    assert list(rows.columns) == list(plain)
    assert bits_equal(rows["att_max_deg"].to_numpy(), plain["att_max_deg"])
    assert list(rows["status"]) == ["ok", "ok"] and len(trajs[1]) == 11


def test_run_in_threads_is_bit_for_bit():
    """run releases the GIL: two sims stepped in two threads at once give the bits of the
    same runs made one after the other (the library is re-entrant)."""
    import threading
    m = msd.load_urdf(ARM7)

    def make(k):
        s = msd.Sim(m, w_base=[0.01 * k, 0, 0.02], thetadot=np.full(7, 0.01 * k))
        s.control_natural(0.8, 0.9)
        s.control_set_points(np.full(7, 0.1 * k), move=True)
        return s

    serial = [make(k).run(0.01, 20000, every=1000) for k in (1, 2)]
    sims = [make(k) for k in (1, 2)]
    out = [None, None]
    threads = [threading.Thread(target=lambda i=i: out.__setitem__(i, sims[i].run(0.01, 20000, every=1000)))
               for i in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, out):
        for key in a:
            assert bits_equal(a[key], b[key]), key


def test_a_running_sim_refuses_step_and_run():
    import threading
    import time
    sim = msd.Sim(msd.load_urdf(ARM7), w_base=[0, 0, 0.01])
    t = threading.Thread(target=lambda: sim.run(0.01, 200000, every=100000, rates=False))
    t.start()
    refused = 0
    while t.is_alive() and refused < 2:
        for f in (lambda: sim.step(0.01), lambda: sim.run(0.01, 1)):
            try:
                f()
            except RuntimeError as e:
                assert "running" in str(e)
                refused += 1
        time.sleep(0.01)
    t.join()
    assert refused == 2
    sim.step(0.01)                  # usable again once the run is over


def test_mass_matrix_condition_against_numpy():
    """msd_mass_matrix_condition through the binding: kappa_1 of M and of its unit-diagonal
    scaling against NumPy's inverse (np.linalg.cond with p=1), and the model's frame_snap."""
    m = msd.Model.from_urdf(os.path.join(MODELS, "free_floating_7dof.urdf"))
    assert 0.0 <= m.frame_snap <= 8.9e-16
    sim = msd.Sim(m, theta=np.linspace(-0.5, 0.7, m.n))
    c = sim.mass_matrix_condition()
    M = sim.mass_matrix()
    d = 1.0 / np.sqrt(np.diag(M))
    S = M * d[:, None] * d[None, :]
    assert abs(c["unscaled"] - np.linalg.cond(M, 1)) <= 1e-10 * c["unscaled"]
    assert abs(c["scaled"] - np.linalg.cond(S, 1)) <= 1e-10 * c["scaled"]


def test_byte_order_and_float32_inputs_are_the_same_values():
    """README, Python: any byte order is accepted (same values, same bits), float32 is cast
    safely (the float32 values themselves, widened)."""
    m = msd.Model.from_urdf(os.path.join(MODELS, "free_floating_7dof.urdf"))
    th = np.linspace(-0.5, 0.5, m.n)
    a = msd.Sim(m, theta=th).mass_matrix()
    b = msd.Sim(m, theta=th.astype(">f8")).mass_matrix()
    assert np.array_equal(a, b)
    t32 = th.astype(np.float32)
    c = msd.Sim(m, theta=t32).mass_matrix()
    d = msd.Sim(m, theta=t32.astype(np.float64)).mass_matrix()
    assert np.array_equal(c, d)
