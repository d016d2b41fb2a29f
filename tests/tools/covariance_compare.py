#!/usr/bin/python3
"""covariance_compare.py - the linear covariance of examples/covariance_propagation.c against
the sample covariance of an msd-mc campaign of the same scenario and dispersions.

    covariance_compare.py LIN.txt MC.csv [NOMINAL.csv]

LIN.txt is covariance_propagation's --out file, MC.csv msd-mc's summary; NOMINAL.csv, when
given, msd-mc's summary of one run with every draw zero, whose final attitude, angles, rates
and base rate must be LIN.txt's nominal ones bit for bit (the example runs msd-mc's run). From each run's final
state the script forms y = [r; theta_k; thetadot_k; wx wy wz], r the rotation vector of
q_nom^* q (q_nom the nominal final attitude of LIN.txt, base frame, rad), and compares with
P_end at the campaign's own sampling error (N runs, normal draws):
  - each standard deviation: |s_MC / s_lin - 1| < 5 sqrt(1 / (2 N)) (5 standard errors of a
    sample standard deviation, relative);
  - each correlation: |rho_MC - rho_lin| < 5 / sqrt(N) (its standard error is
    (1 - rho^2) / sqrt(N) or less);
  - each mean: |mean_MC - y_nom| < 5 s_lin / sqrt(N) (the nominal run is the centre of the
    cloud to first order).
It also requires the covariance to have changed: some standard deviation of P_end at least
twice or at most half its value in P0, or grown from 0 (a test in which P_end ~ P0 could not
tell Phi from the identity). Prints a table; exit 0 when everything holds, 1 otherwise.
"""
import math
import sys

import numpy as np


def read_linear(path):
    names, q_end, y_end, p0, p_end = None, None, None, [], []
    with open(path) as f:
        for line in f:
            tok = line.split()
            if not tok or tok[0].startswith("#"):
                continue
            key, vals = tok[0], tok[1:]
            if key == "names":
                names = vals
            elif key == "q_end":
                q_end = np.array([float(v) for v in vals])
            elif key == "y_end":
                y_end = np.array([float(v) for v in vals])
            elif key == "P0":
                p0.append([float(v) for v in vals])
            elif key == "P_end":
                p_end.append([float(v) for v in vals])
    if names is None or q_end is None or y_end is None:
        raise SystemExit(f"{path}: names, q_end or y_end missing")
    m = len(names)
    p0, p_end = np.array(p0), np.array(p_end)
    if p0.shape != (m, m) or p_end.shape != (m, m) or y_end.shape != (m,) or q_end.shape != (4,):
        raise SystemExit(f"{path}: sizes do not match {m} names")
    return names, q_end, y_end, p0, p_end


def quat_mul(a, b):
    """Rows of quaternions (scalar first), a * b."""
    w1, x1, y1, z1 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    w2, x2, y2, z2 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def rotation_vectors(q_ref, q):
    """The rotation vectors of q_ref^* q (rows of q)."""
    c = np.array([q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3]])
    d = quat_mul(np.broadcast_to(c, q.shape), q)
    v = np.linalg.norm(d[:, 1:], axis=1)
    sg = np.where(d[:, 0] < 0.0, -1.0, 1.0)
    f = np.where(v > 0.0, sg * 2.0 * np.arctan2(v, np.abs(d[:, 0])) / np.where(v > 0, v, 1.0), 2.0)
    return d[:, 1:] * f[:, None]


def read_mc(path, names):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    col = {h: i for i, h in enumerate(header)}
    bad = [r[col["run"]] for r in rows if r[col["status"]] != "ok"]
    if bad:
        raise SystemExit(f"{path}: runs not ok: {' '.join(bad[:10])}")
    q = np.array([[float(r[col[k]]) for k in ("qw", "qx", "qy", "qz")] for r in rows])
    rest = [n for n in names[3:]]
    other = np.array([[float(r[col[k]]) for k in rest] for r in rows])
    return q, other


def main():
    if len(sys.argv) not in (3, 4):
        raise SystemExit("usage: covariance_compare.py LIN.txt MC.csv [NOMINAL.csv]")
    names, q_end, y_end, p0, p_end = read_linear(sys.argv[1])
    q, other = read_mc(sys.argv[2], names)
    ok = True
    if len(sys.argv) == 4:
        qn, on = read_mc(sys.argv[3], names)
        same = qn.shape[0] == 1 and np.array_equal(qn[0], q_end) and np.array_equal(on[0], y_end[3:])
        print("the nominal run is msd-mc's undispersed run bit for bit" if same else
              "FAILED: the nominal run differs from msd-mc's undispersed run")
        ok = ok and same
    n_runs = q.shape[0]
    y = np.hstack([rotation_vectors(q_end, q), other])
    m = len(names)
    mean = y.mean(axis=0)
    cov = np.cov(y, rowvar=False, ddof=1)
    s_mc, s_lin, s_0 = np.sqrt(np.diag(cov)), np.sqrt(np.diag(p_end)), np.sqrt(np.clip(np.diag(p0), 0, None))
    bound_s = 5.0 * math.sqrt(1.0 / (2.0 * n_runs))
    bound_r = 5.0 / math.sqrt(n_runs)
    print(f"{n_runs} runs; bounds: std dev ratio within {bound_s:.4f} of 1, correlations within "
          f"{bound_r:.4f}, means within 5 s_lin / sqrt(N)")
    print(f"{'':12s} {'s_0':>11s} {'s_lin(end)':>11s} {'s_MC(end)':>11s} {'ratio-1':>9s} "
          f"{'mean err/SE':>11s}")
    worst_s = 0.0
    for i in range(m):
        ratio = s_mc[i] / s_lin[i] if s_lin[i] > 0 else math.inf
        se_mean = s_lin[i] / math.sqrt(n_runs)
        mean_err = (mean[i] - y_end[i]) / se_mean if se_mean > 0 else math.inf
        flag = ""
        if not abs(ratio - 1.0) < bound_s:
            flag += " STD"
            ok = False
        if not abs(mean_err) < 5.0:
            flag += " MEAN"
            ok = False
        worst_s = max(worst_s, abs(ratio - 1.0))
        print(f"{names[i]:12s} {s_0[i]:11.4g} {s_lin[i]:11.4g} {s_mc[i]:11.4g} {ratio - 1.0:9.4f} "
              f"{mean_err:11.2f}{flag}")
    rho_mc = cov / np.outer(s_mc, s_mc)
    rho_lin = p_end / np.outer(s_lin, s_lin)
    worst_r, worst_pair = 0.0, ""
    for i in range(m):
        for j in range(i):
            d = rho_mc[i, j] - rho_lin[i, j]
            if abs(d) > worst_r:
                worst_r, worst_pair = abs(d), f"{names[i]}/{names[j]}"
            if not abs(d) < bound_r:
                print(f"correlation {names[i]}/{names[j]}: MC {rho_mc[i, j]:.4f}, linear "
                      f"{rho_lin[i, j]:.4f}: off by {d:.4f} CORR")
                ok = False
    print(f"worst |s_MC / s_lin - 1| {worst_s:.4f} (bound {bound_s:.4f}); worst correlation "
          f"difference {worst_r:.4f} ({worst_pair}; bound {bound_r:.4f})")
    changed = [names[i] for i in range(m)
               if (s_0[i] == 0.0 and s_lin[i] > 0.0) or
               (s_0[i] > 0.0 and not 0.5 < s_lin[i] / s_0[i] < 2.0)]
    if not changed:
        print("P_end's standard deviations are all within a factor 2 of P0's: not a test of Phi")
        ok = False
    else:
        print(f"changed from P0 by more than a factor 2 (or from 0): {' '.join(changed)}")
    print("linear covariance and Monte Carlo agree" if ok else "FAILED: they disagree")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
