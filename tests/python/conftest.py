"""Fixtures of the Python package's tests.  ctest runs them with PYTHONPATH
at build/python and WTIM_BIN_DIR at build/bin (tests/python/CMakeLists.txt)."""
import os
import pathlib
import subprocess

import numpy as np
import pandas as pd
import pytest

import wtim

REPO = pathlib.Path(__file__).resolve().parents[2]
WHEEL_A = REPO / "data" / "paper" / "table4_fjs1_wheel_a.toml"


@pytest.fixture(scope="session")
def bin_dir():
    d = os.environ.get("WTIM_BIN_DIR")
    if not d:
        pytest.skip("WTIM_BIN_DIR is not set (ctest sets it): no command-line tools to compare with")
    return pathlib.Path(d)


@pytest.fixture(scope="session")
def shared_data():
    d = REPO.parent / "shared" / "data"
    if not d.is_dir():
        if os.environ.get("WTIM_REQUIRE_SHARED_DATA") == "1":
            pytest.fail(f"{d} is required (WTIM_REQUIRE_SHARED_DATA=1)")
        pytest.skip(f"{d} is absent: a user's clone has no ../shared (CI requires it)")
    return d


@pytest.fixture(scope="session")
def wheel_a():
    return wtim.Model.from_toml(WHEEL_A)


def run(cmd, **kw):
    """A command's (exit code, stdout, stderr)."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=300, **kw)
    return p.returncode, p.stdout, p.stderr


def synthetic_run(model, seed, drawbar_sigma_N=0.6, torque_sigma_Nm=0.07):
    """The README's synthetic run: 3 loads x 16 slips of `model`, drawbar and
    torque with stated Gaussian noise."""
    loads = np.repeat([50.0, 64.68, 80.0], 16)
    slips = np.tile(np.arange(0.05, 0.81, 0.05), 3)
    truth = model.solve(loads, slips)
    assert (truth["status"] == "ok").all()
    rng = np.random.default_rng(seed)
    return pd.DataFrame({
        "slip": slips,
        "slip_angle_deg": 0.0,
        "load_N": loads,
        "drawbar_N": truth["Fx_N"] + rng.normal(0.0, drawbar_sigma_N, len(loads)),
        "torque_Nm": truth["torque_Nm"] + rng.normal(0.0, torque_sigma_Nm, len(loads)),
        "drawbar_std_N": drawbar_sigma_N,
        "torque_std_Nm": torque_sigma_Nm,
    })
