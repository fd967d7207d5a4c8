"""Thread counts: bounded, parsed once, and the pools kept between calls bounded."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest
from helpers import call

import casing

GEO = casing.Geometry.default()
POSES = np.array([[0.8, 0.0, 0.0, 0.0], [0.7, 0.05, -0.03, 0.1]])
with warnings.catch_warnings():
    warnings.simplefilter("ignore", casing.parallel_drive.NonPhysicalInertiaWarning)
    ARM = casing.ParallelDriveArm.table1()
Q = np.zeros((2, 3))

#: Every public function that takes ``threads=``.
WITH_THREADS = {
    "inverse_kinematics": lambda t: casing.inverse_kinematics(GEO, POSES, threads=t),
    "jacobians": lambda t: casing.jacobians(GEO, POSES, threads=t),
    "manipulability": lambda t: casing.manipulability(GEO, POSES, threads=t),
    "manipulability_grid": lambda t: casing.manipulability_grid(
        GEO, z=0.8, roll=0.0, pitch=0.0, yaw=[0.0, 0.1], threads=t
    ),
    "mass_matrix": lambda t: ARM.mass_matrix(Q, threads=t),
    "coriolis": lambda t: ARM.coriolis(Q, Q, threads=t),
    "gravity": lambda t: ARM.gravity(Q, threads=t),
    "potential_energy": lambda t: ARM.potential_energy(Q, threads=t),
    "inverse_dynamics": lambda t: ARM.inverse_dynamics(Q, Q, Q, threads=t),
}

BAD_COUNTS = [0, -1, casing.MAX_THREADS + 1, 10**4, 2**64, 2**200, True, 1.0, "2", np.float64(2)]


@pytest.mark.parametrize("fn", WITH_THREADS)
@pytest.mark.parametrize("bad", BAD_COUNTS, ids=repr)
def test_bad_thread_counts_are_value_errors_naming_threads(fn, bad):
    with pytest.raises(
        ValueError, match=rf"threads must be a positive integer \(at most {casing.MAX_THREADS}\)"
    ):
        call(WITH_THREADS[fn], bad)


@pytest.mark.parametrize("fn", WITH_THREADS)
def test_numpy_integers_are_thread_counts(fn):
    np.testing.assert_equal(
        _values(call(WITH_THREADS[fn], np.int8(2))), _values(call(WITH_THREADS[fn], 1))
    )


def _values(result: object) -> object:
    return result if isinstance(result, np.ndarray) else repr(result)


def test_max_threads_is_the_cores():
    assert casing.MAX_THREADS == casing._casing.MAX_THREADS == 1024


def test_chunk_is_bounded_like_threads():
    for bad in (0, 2**64, True, "1"):
        with pytest.raises(ValueError, match="chunk must be a positive integer"):
            call(casing.manipulability_grid, GEO, chunk=bad, fields=["lengths"])


def test_the_pool_cache_is_bounded():
    # Calls with threads 1..64 keep at most four pools (the four sizes used
    # last); the threads of the others end. Before, every size was kept:
    # about 2,000 threads stayed alive.
    code = textwrap.dedent(
        """
        import os, time, numpy as np, casing
        geo, p = casing.Geometry.default(), np.zeros((64, 4)) + [0.8, 0, 0, 0]
        casing.inverse_kinematics(geo, p)  # the default pool
        base = len(os.listdir("/proc/self/task"))
        for t in range(1, 65):
            casing.inverse_kinematics(geo, p, threads=t)
        for _ in range(100):  # dropped pools end their threads asynchronously
            extra = len(os.listdir("/proc/self/task")) - base
            if extra <= 61 + 62 + 63 + 64:
                break
            time.sleep(0.05)
        print(extra)
        """
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    extra = int(proc.stdout)
    assert extra <= 61 + 62 + 63 + 64, extra


def test_rayon_num_threads_sizes_the_default_pool():
    code = (
        "import os, numpy as np, casing\n"
        "n = len(os.listdir('/proc/self/task'))\n"
        "casing.inverse_kinematics(casing.Geometry.default(), [[0.8, 0, 0, 0]])\n"
        "print(len(os.listdir('/proc/self/task')) - n)"
    )
    env = {"RAYON_NUM_THREADS": "3", "PATH": "/usr/bin:/bin", "OPENBLAS_NUM_THREADS": "1"}
    proc = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
        env=env,
    )
    assert int(proc.stdout) == 3, proc.stdout
