#!/usr/bin/env python3
"""The msd Python tutorial (README, "Python"): load a URDF, run a manoeuvre with the joint
controller, plot the base attitude and the joint torques, and compute the modes of the
nutation-damper satellite (examples/nutation_damper.c in C).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/tutorial.py --out plots/

writes DIR/attitude.png and DIR/torques.png and prints a summary."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import msd  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def euler_deg(q):
    """Roll, pitch, yaw (deg) of attitudes q (k, 4), inertial <- base, scalar first
    (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    w, x, y, z = q.T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1, 1))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.degrees(np.stack([roll, pitch, yaw], axis=1))


def manoeuvre(out):
    # 1. a model from URDF: a 7-joint arm on a free-flying base
    model = msd.Model.from_urdf(os.path.join(REPO, "models", "free_floating_7dof.urdf"))
    n = model.n
    print(f"model: {n} joints, {model.total_mass:.1f} kg")

    # 2. a state (at rest, identity attitude) and the joint controller: gains from a natural
    #    frequency and damping ratio, rate and acceleration limits, a scripted pair of moves
    sim = msd.Sim(model)
    sim.control_natural(0.8, 0.9)
    sim.control_limits(u_max=50.0, rate_max=0.1, accel_max=0.05)
    target = np.array([0.6, -0.5, 0.4, 0.8, -0.3, 0.5, 0.2])
    sim.control_script([0.0, 40.0], [target, np.zeros(n)], move=True)

    # 3. 80 s of RK4 steps in C, recorded every 0.1 s
    tr = sim.run(dt=0.01, steps=8000, every=10)
    t, att = tr["t"], euler_deg(tr["q_base"])
    print(f"largest base attitude excursion {np.abs(att).max():.3f} deg, "
          f"largest joint torque {np.abs(tr['u']).max():.2f} N m, "
          f"final joint error {np.abs(tr['theta'][-1]).max():.2e} rad")
    p, h = sim.momentum_inertial()
    print(f"inertial momenta at the end (internal torques only: still zero): "
          f"|p| {np.linalg.norm(p):.1e} N s, |h| {np.linalg.norm(h):.1e} N m s")

    # 4. plots
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, name in enumerate(("roll", "pitch", "yaw")):
        ax.plot(t, att[:, i], label=name)
    ax.set(xlabel="t (s)", ylabel="base attitude (deg)",
           title="Base attitude during the arm's manoeuvre")
    ax.legend()
    ax.grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "attitude.png"), dpi=100)
    fig, ax = plt.subplots(figsize=(7, 4))
    for k in range(n):
        ax.plot(t, tr["u"][:, k], label=f"joint {k + 1}")
    ax.set(xlabel="t (s)", ylabel="joint torque (N m)", title="Joint-controller torques")
    ax.legend(ncol=4, fontsize="small")
    ax.grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "torques.png"), dpi=100)
    plt.close("all")


def nutation_modes():
    # the NEWEUL note's satellite (examples/nutation_damper_model.h) from arrays: a base
    # spinning at 2 rad/s about its major axis, a pendulum on a spring and damper hinge
    def satellite(iz):
        return msd.Model(mass=[400.0, 2.0], com=np.zeros((2, 3)),
                         inertia=[np.diag([80.0, 100.0, iz]), np.diag([0.5, 0.5, 0.5e-9])],
                         axis=[[1.0, 0.0, 0.0]], spring_k=[3.0], damper_c=[0.2])

    for iz, label in ((150.0, "major-axis spinner"), (60.0, "minor-axis spinner")):
        md = msd.modes(msd.Sim(satellite(iz), w_base=[0.0, 0.0, 2.0]))
        print(f"{label} (IZ1 = {iz:.0f} kg m^2): largest real part "
              f"{md['eigenvalues'].real.max():+.3e} 1/s")
        for f, z, tc in zip(md["frequency"], md["damping"], md["time_constant"]):
            if abs(z) < 1e-9:    # the spin's own pair: a real part within round-off of 0
                print(f"  mode {f:.4f} rad/s, undamped (the rigid spin)")
            else:
                kind = "decays in" if tc > 0 else "GROWS in"
                print(f"  mode {f:.4f} rad/s, damping ratio {z:+.4f}, {kind} {abs(tc):.2f} s")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=".", help="directory for the PNG files")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    manoeuvre(a.out)
    nutation_modes()


if __name__ == "__main__":
    main()
