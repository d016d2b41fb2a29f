"""The tutorial example runs and writes its two plots (PNG) into the directory it is given."""
import os
import subprocess
import sys


def test_tutorial_writes_plots(tmp_path, repo, pydir):
    env = dict(os.environ, PYTHONPATH=pydir, PYTHONDONTWRITEBYTECODE="1", MPLBACKEND="Agg",
               MPLCONFIGDIR=str(tmp_path / "mpl"))
    out = subprocess.run([sys.executable, os.path.join(repo, "python", "examples", "tutorial.py"),
                          "--out", str(tmp_path / "plots")], check=True, capture_output=True,
                         text=True, env=env).stdout
    for name in ("attitude.png", "torques.png"):
        with open(tmp_path / "plots" / name, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "mode 1.1810 rad/s, damping ratio +0.0515, decays in 16.42 s" in out
    assert "minor-axis spinner (IZ1 = 60 kg m^2): largest real part +2.191e-04" in out
