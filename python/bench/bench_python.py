#!/usr/bin/env python3
"""Benchmark of the Python binding against the C API (README, "Python"; never run by ctest).

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [--steps 100000] [--repeats 5]

The set-up of python/bench/bench_c.c, the same in both: models/free_floating_7dof.urdf (N = 7),
ORBIT form at 7000 km, J2 gravity, the joint controller moving every joint, RK4, dt 0.01 s.
Measured, each as the median of the repeats:
  - a STEPS-step Sim.run (rates=True: states, rates and joint torques recorded at every step;
    rates=False: states only) against a C loop that records the same into a buffer it
    allocates, as Sim.run allocates its arrays (targets: within 1.2x);
  - Sim.step in a Python loop against msd_step in a C loop, per step; the difference is the
    binding's per-step overhead (target: under 1 us at N = 7).
  - the floor of that overhead: the same Python loop calling a builtin of one argument;
  - the same overhead in one process: Sim.step in a Python loop against Sim.run(rates=False,
    every=CHUNK), which is the loop of msd_step in C, alternating in chunks of CHUNK steps
    (the median of the per-chunk differences).
Times are CPU times (time.process_time; CLOCK_PROCESS_CPUTIME_ID in C): the machine is
shared, and CPU time leaves out the waits for a core. The C and Python measurements
alternate within each repeat, so a slow phase of the machine hits both."""
import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def setup(msd, model):
    n = model.n
    sim = msd.Sim(model, r=[7.0e6, 0.0, 0.0], v_base=[0.0, 7546.0, 0.0], w_base=[0, 0, 0.001])
    sim.set_gravity(use_j2=True)
    sim.control_natural(0.8, 0.9)
    sim.control_limits(50.0, 0.2, 0.1)
    sim.control_set_points(np.where(np.arange(n) % 2 == 0, 0.5, -0.5), t=0.0, move=True)
    return sim


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=100000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--build", default=os.path.join(REPO, "build"))
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import msd

    urdf = os.path.join(REPO, "models", "free_floating_7dof.urdf")
    model = msd.Model.from_urdf(urdf)
    model.form = "orbit"
    exe = os.path.join(a.build, "python", "msd_py_bench_c")
    c = {"run_rates": [], "run_states": [], "step_ns": []}
    py = {"run_rates": [], "run_states": [], "step_ns": []}
    for _ in range(a.repeats):
        out = subprocess.run([exe, urdf, str(a.steps), "1"], check=True, capture_output=True,
                             text=True).stdout
        for line in out.splitlines():
            k, v = line.split()
            c[k].append(float(v))
        for rates, key in ((True, "run_rates"), (False, "run_states")):
            sim = setup(msd, model)
            t0 = time.process_time()
            tr = sim.run(0.01, a.steps, rates=rates)
            py[key].append(time.process_time() - t0)
            assert tr["t"].shape == (a.steps + 1,)
        sim = setup(msd, model)
        step = sim.step
        rng = range(a.steps)
        t0 = time.process_time()
        for _ in rng:
            step(0.01)
        py["step_ns"].append(1e9 * (time.process_time() - t0) / a.steps)
    # the floor of a Python-level call: the same loop calling a builtin of one argument
    # (METH_O, as Sim.step), whose own work is negligible
    floor = []
    f = abs
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        for _ in rng:
            f(0.01)
        floor.append(1e9 * (time.perf_counter() - t0) / a.steps)
    # in-process: Python loop of Sim.step against the C loop of Sim.run, in alternating chunks
    chunk, diffs, c_in, py_in = 2000, [], [], []
    sim = setup(msd, model)
    step = sim.step
    for _ in range(max(1, a.repeats * a.steps // (2 * chunk))):
        t0 = time.process_time()
        sim.run(0.01, chunk, every=chunk, rates=False)
        t1 = time.process_time()
        for _ in range(chunk):
            step(0.01)
        t2 = time.process_time()
        c_in.append((t1 - t0) / chunk)
        py_in.append((t2 - t1) / chunk)
        diffs.append((t2 - t1 - (t1 - t0)) / chunk)
    med = {k: (statistics.median(c[k]), statistics.median(py[k])) for k in c}
    print(f"msd Python binding vs C, N = {model.n}, {a.steps} RK4 steps, "
          f"median of {a.repeats} repeats")
    for k in ("run_rates", "run_states"):
        cm, pm = med[k]
        print(f"  Sim.run({'rates=True' if k == 'run_rates' else 'rates=False'}): "
              f"C {cm:.3f} s, Python {pm:.3f} s, ratio {pm / cm:.3f} (target <= 1.2)")
    cm, pm = med["step_ns"]
    print(f"  per step: C msd_step {cm / 1000:.3f} us, Python Sim.step {pm / 1000:.3f} us, "
          f"overhead {(pm - cm) / 1000:.3f} us (target < 1 us)")
    print(f"  in one process, {len(diffs)} alternating chunks of {chunk} steps: C loop "
          f"(Sim.run) {1e6 * statistics.median(c_in):.3f} us, Python loop (Sim.step) "
          f"{1e6 * statistics.median(py_in):.3f} us per step, overhead (median of the "
          f"differences) {1e6 * statistics.median(diffs):.3f} us")
    print(f"  a Python loop calling a one-argument builtin (abs): "
          f"{statistics.median(floor):.1f} ns per call (the floor of the per-step overhead)")
    print("  all repeats: " + ", ".join(f"{k} C {c[k]} Py {[round(x, 4) for x in py[k]]}"
                                        for k in c))


if __name__ == "__main__":
    main()
