"""cmake --install --component python puts the package under
<prefix>/lib/python3/dist-packages/msd, and it imports and runs from there (into a scratch
prefix in the test's temporary directory)."""
import os
import subprocess
import sys


def test_cmake_install_package(tmp_path, build_dir):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build_dir, "--prefix", str(prefix), "--component",
                    "python"], check=True, capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "msd" / "__init__.py").is_file()
    env = dict(os.environ, PYTHONPATH=str(site), PYTHONDONTWRITEBYTECODE="1")
    code = ("import msd, numpy as np; s = msd.Sim(msd.Model([1.0], np.zeros((1, 3)), "
            "[np.eye(3)]), w_base=[0, 0, 1]); s.step(0.1); print(msd.__file__, s.kinetic_energy())")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True, env=env, cwd=str(tmp_path)).stdout
    path, energy = out.split()
    assert path.startswith(str(site)) and abs(float(energy) - 0.5) < 1e-12
