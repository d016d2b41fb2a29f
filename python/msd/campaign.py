"""msd-mc's output in NumPy (or pandas): docs/monte_carlo.md describes the files."""
import csv
import glob
import json
import os
import re

import numpy as np


def _column(values):
    """One column: int64 for integers, float64 for numbers (nan/inf included), else str."""
    try:
        ints = [int(v) for v in values]
        if all(-2**63 <= i < 2**63 for i in ints):
            return np.array(ints, dtype=np.int64)
        if all(0 <= i < 2**64 for i in ints):
            return np.array(ints, dtype=np.uint64)
    except ValueError:
        pass
    try:
        return np.array([float(v) for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def _table(names, rows, pandas):
    cols = {}
    for i, name in enumerate(names):
        cols[name] = _column([r[i] for r in rows])
    if pandas:
        import pandas as pd
        return pd.DataFrame(cols)
    return cols


def _want_pandas(pandas):
    if pandas is None:
        try:
            import pandas  # noqa: F401
            return True
        except ImportError:
            return False
    return bool(pandas)


def read_csv(path, pandas=False):
    """A CSV with a header line (msd-mc's summary, msd-sim's trajectory) as a dict of column
    name -> array (int64, float64 or str per column), or a pandas DataFrame."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        try:
            names = next(reader)
        except StopIteration:
            raise ValueError(f"{path}: empty file (no header line)") from None
        rows = []
        for line, r in enumerate(reader, start=2):
            if len(r) != len(names):
                raise ValueError(f"{path}:{line}: {len(r)} fields, the header has {len(names)}")
            rows.append(r)
    return _table(names, rows, _want_pandas(pandas))


def _read_jsonl(path, pandas):
    names, rows = None, []
    with open(path, encoding="utf-8") as f:
        for line, text in enumerate(f, start=1):
            if not text.strip():
                continue
            try:
                obj = json.loads(text)
            except json.JSONDecodeError as e:
                raise ValueError(f"{path}:{line}: {e.msg}") from None
            if names is None:
                names = list(obj)
            if list(obj) != names:
                raise ValueError(f"{path}:{line}: keys differ from the first row's")
            rows.append(["" if v is None else str(v) for v in obj.values()])
    if names is None:
        raise ValueError(f"{path}: no rows")
    return _table(names, rows, pandas)


def read_campaign(summary, traj=None, pandas=None):
    """Load an msd-mc campaign: the summary (msd-mc --out, CSV or JSON lines, or msd-mc-merge
    -o) and, when traj names the --traj directory, every run's trajectory.

    Returns (rows, trajectories): rows is a dict of column -> array, one entry per run
    (columns of docs/monte_carlo.md: run, seed, status, error, the sampled parameters,
    t_end, x..z, qw..qz, vx..vz, wx..wz, theta_k, thetadot_k, att_max_deg, w_base_max,
    torque_max, theta_err, ee_err, energy_err, p_err, h_err); trajectories maps a run index
    to msd-sim's CSV columns (t, x, y, z, qw, ..., theta_k, thetadot_k, u_k, ...), {} without
    traj. pandas=None uses pandas when it is installed (DataFrames instead of dicts);
    True/False force it.
    """
    pandas = _want_pandas(pandas)
    if str(summary).endswith((".jsonl", ".json")):
        rows = _read_jsonl(summary, pandas)
    else:
        rows = read_csv(summary, pandas)
    trajectories = {}
    if traj is not None:
        for path in sorted(glob.glob(os.path.join(traj, "run_*.csv"))):
            m = re.fullmatch(r"run_(\d+)\.csv", os.path.basename(path))
            if m:
                trajectories[int(m.group(1))] = read_csv(path, pandas)
    return rows, trajectories
