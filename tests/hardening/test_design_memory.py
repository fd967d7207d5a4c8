"""A design sweep streams its reductions: under an address-space limit that
the full grid's arrays would not fit in, the sweep still runs."""

from __future__ import annotations

import subprocess
import sys
import textwrap

CODE = """
import resource
import numpy as np
import casing
from casing.design import Family, design_sweep

G = casing.Geometry.default()
deg = np.pi / 180
axes = dict(
    z=np.linspace(0.6, 1.0, 12),
    roll=np.linspace(-10, 10, 21) * deg,
    pitch=np.linspace(-10, 10, 21) * deg,
    yaw=np.linspace(-15, 15, 401) * deg,
)
poses = 12 * 21 * 21 * 401
family = Family(G, ["E.x"])
design_sweep(family, [[1.5]], yaw=0.0)  # warm up: pools and imports
vm = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
limit = vm + 256 * 2**20
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
assert casing.grid_bytes_per_pose() * poses > 300 * 2**20
try:
    casing.manipulability_grid(G, **axes)
    print("grid fitted")
except MemoryError:
    print("grid refused")
s = design_sweep(family, [[1.5], [1.6]], **axes)
print("sweep", s.reductions.shape, bool(np.isfinite(s["rot.gci"]).all()))
"""


def test_a_sweep_runs_where_its_grid_would_not_fit():
    proc = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(CODE)], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.split("\n")[:2] == ["grid refused", "sweep (2, 11) True"], proc.stdout
