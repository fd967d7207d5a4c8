"""Smoke test of an installed wheel, run by .ci/run in a fresh venv.

Only numpy is installed beside casing: no extras, no test dependencies.
"""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np

import casing
from casing import _casing

native = Path(_casing.__file__).name
assert ".abi3." in native, f"expected the abi3 extension, got {native}"

geo = casing.Geometry.default()
lengths = casing.inverse_kinematics(geo, casing.NEUTRAL_POSE)
assert lengths.shape == (4,) and np.all(np.isfinite(lengths)), lengths
grid = casing.manipulability_grid(geo, fields=["trans.index", "reachable"])
assert grid.trans.index is not None and grid.trans.index.shape == grid.shape
with warnings.catch_warnings():
    warnings.simplefilter("ignore", casing.parallel_drive.NonPhysicalInertiaWarning)
    arm = casing.ParallelDriveArm.table1()
tau = arm.inverse_dynamics(np.zeros((5, 3)), 0.0, 1.0)
assert tau.shape == (5, 3) and np.all(np.isfinite(tau)), tau
scripts = Path(sys.executable).parent
out = subprocess.run(
    [str(scripts / "casing"), "info"], check=True, capture_output=True, text=True
).stdout
assert "actuator lengths" in out, out
print(f"casing {casing.__version__} from {native}: smoke test passed")
