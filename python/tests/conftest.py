"""pytest set-up: the msd package is imported from the build tree (MSD_PYTHON_DIR, default
<repo>/build/python, where `cmake --build build --target msd_python` lays it out), never from
site-packages."""
import os
import sys

import pytest

sys.dont_write_bytecode = True
os.environ.setdefault("MPLBACKEND", "Agg")

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYDIR = os.environ.get("MSD_PYTHON_DIR", os.path.join(REPO, "build", "python"))
if not os.path.isfile(os.path.join(PYDIR, "msd", "__init__.py")):
    raise pytest.UsageError(
        f"no msd package in {PYDIR}: build it first (README, 'Python'), or set MSD_PYTHON_DIR")
sys.path.insert(0, PYDIR)


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def pydir():
    return PYDIR


@pytest.fixture(scope="session")
def build_dir():
    return os.path.dirname(PYDIR)
