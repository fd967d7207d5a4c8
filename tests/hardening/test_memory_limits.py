"""Every public entry point under an address-space limit: MemoryError, never an abort.

Each case runs in a subprocess that sets ``RLIMIT_AS`` (``ulimit -v``) a
little above what the interpreter has mapped after its imports, then calls
one function. The process must end normally (an allocator abort is SIGABRT,
a Rust panic a PanicException) with the call either done or a MemoryError.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from casing._memory import cgroup_headroom

SETUP = """
import resource, sys, warnings
import numpy as np
import casing
warnings.simplefilter("ignore")
G = casing.Geometry.default()
ARM = casing.ParallelDriveArm.table1()
SIX = casing.SixAxisArm(*[np.ones(7)] * 6, I1a=1.0)
POSE = np.array([0.8, 0.0, 0.0, 0.0])
HUGE = 10**11  # rows of a broadcast view: TBs to copy

def huge(k):
    return np.broadcast_to(np.zeros(k) + POSE[:k], (HUGE, k))

vm = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
limit = vm + {margin_mb} * 2**20
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
try:
    {call}
    print("done")
except MemoryError as exc:
    print("MemoryError", exc)
"""


def run(call: str, margin_mb: int) -> str:
    code = textwrap.dedent(SETUP).format(call=call, margin_mb=margin_mb)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"status {proc.returncode}: {proc.stderr[-2000:]}"
    assert proc.stdout.startswith(("done", "MemoryError")), proc.stdout + proc.stderr[-2000:]
    return proc.stdout.strip()


#: Calls whose input is a broadcast view of 10^11 rows: the copy cannot be made.
TOO_LARGE = {
    "inverse_kinematics": "casing.inverse_kinematics(G, huge(4))",
    "jacobians": "casing.jacobians(G, huge(4))",
    "manipulability": "casing.manipulability(G, huge(4), 'paper')",
    "rotation": "casing.rotation(np.broadcast_to(0.1, (HUGE,)), 0.0, 0.0)",
    "manipulability_grid axis": "casing.manipulability_grid(G, yaw=np.broadcast_to(0.0, (HUGE,)))",
    "manipulability_grid 1e12": (
        "casing.manipulability_grid(G, z=np.linspace(0.6, 1, 10**3), roll=np.zeros(10**3),"
        " pitch=np.zeros(10**3), yaw=np.zeros(10**3), max_bytes=None)"
    ),
    "mass_matrix": "ARM.mass_matrix(huge(3))",
    "coriolis": "ARM.coriolis(huge(3), huge(3))",
    "gravity": "SIX.gravity(np.broadcast_to(np.zeros(6), (HUGE, 6)))",
    "potential_energy": "ARM.potential_energy(huge(3))",
    "inverse_dynamics": "ARM.inverse_dynamics(huge(3), huge(3), huge(3), threads=1)",
}


@pytest.mark.parametrize("name", TOO_LARGE)
def test_inputs_too_large_to_copy_are_memory_errors(name):
    assert run(TOO_LARGE[name], margin_mb=512).startswith("MemoryError")


#: Calls on real arrays of 3·10⁶ poses (96 MB) under a 512 MB margin: some
#: outputs fit, some do not; either way no abort.
NEAR_THE_LIMIT = {
    "inverse_kinematics": "casing.inverse_kinematics(G, P)",
    "jacobians": "casing.jacobians(G, P)",
    "manipulability": "casing.manipulability(G, P)",
    "rotation": "casing.rotation(P[:, 1], P[:, 2], P[:, 3])",
    "inverse_dynamics": "SIX.inverse_dynamics(Q, Q, Q)",
    "coriolis": "SIX.coriolis(Q, Q)",
}


@pytest.mark.parametrize("name", NEAR_THE_LIMIT)
def test_outputs_near_the_limit_never_abort(name):
    args = "P = np.tile(POSE, (3 * 10**6, 1)); Q = np.zeros((2 * 10**6, 6))"
    run(f"{args}\n    {NEAR_THE_LIMIT[name]}", margin_mb=512)


@pytest.mark.parametrize(
    "call",
    [
        "casing.inverse_kinematics(G, [POSE])",
        "casing.rotation(0.1, 0.2, 0.3)",
        "casing.manipulability_grid(G, max_bytes=None, fields=['lengths'])",
        "ARM.mass_matrix([0.1, 0.2, 0.3], threads=3)",
    ],
)
def test_threads_that_cannot_start_are_a_memory_error(call):
    # No room for the workers' stacks: a MemoryError, not a PanicException
    # (rayon's global pool panics there, and stays broken afterwards).
    out = run(call, margin_mb=0)
    assert out.startswith("MemoryError") and "worker threads" in out, out


def test_the_default_grid_limit_is_the_address_space_left():
    # max_bytes="available" counts RLIMIT_AS: the grid is refused by the size
    # check, before any allocation, not by a failed allocation.
    call = (
        "assert casing.available_memory() <= 256 * 2**20\n"
        "    casing.manipulability_grid(G, z=np.linspace(0.6, 1, 100), roll=np.zeros(100),"
        " pitch=np.zeros(100), yaw=np.zeros(10))"
    )
    out = run(call, margin_mb=256)
    assert out.startswith("MemoryError") and "more than the limit" in out, out


def test_ellipsoid_and_geometry_need_no_threads():
    call = "casing.ellipsoid(G, POSE, 'rot'); casing.Geometry(*G.arrays())"
    assert run(call, margin_mb=0) == "done"


# ------------------------------------------------------------ cgroup limits


def cgroup_tree(tmp_path: Path, files: dict[str, str], proc: str) -> tuple[Path, Path]:
    root = tmp_path / "cgroup"
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    proc_file = tmp_path / "proc-self-cgroup"
    proc_file.write_text(proc)
    return proc_file, root


def test_cgroup_v2_headroom_is_the_tightest_ancestor(tmp_path):
    proc, root = cgroup_tree(
        tmp_path,
        {
            "memory.max": "max\n",
            "a/memory.max": "1000000\n",
            "a/memory.current": "400000\n",
            "a/memory.stat": "anon 1\ninactive_file 100000\n",
            "a/b/memory.max": "max\n",
            "a/b/memory.current": "300000\n",
        },
        "0::/a/b\n",
    )
    assert cgroup_headroom(proc, root) == 1000000 - 400000 + 100000


def test_cgroup_v1_headroom_and_no_limit(tmp_path):
    proc, root = cgroup_tree(
        tmp_path,
        {
            "memory/job/memory.limit_in_bytes": "2000000\n",
            "memory/job/memory.usage_in_bytes": "1500000\n",
            "memory/memory.limit_in_bytes": "9223372036854771712\n",
            "memory/memory.usage_in_bytes": "5\n",
        },
        "4:memory:/job\n3:cpuset:/\n",
    )
    assert cgroup_headroom(proc, root) == 500000
    proc.write_text("4:memory:/\n")
    assert cgroup_headroom(proc, root) is None  # "no limit" is a huge number
    assert cgroup_headroom(tmp_path / "missing", root) is None
