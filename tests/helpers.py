"""Plain helpers shared by the test files (hypothesis strategies are in strategies.py).

Imported by name from any folder under tests/ (``pythonpath = ["tests"]`` in
pyproject.toml).
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
import pytest
from reference import oscillator as osc_ref
from reference import parallel_drive as arm_ref

import casing

#: A small grid of the default workspace (3 x 5 x 4 x 7 poses), shared by the
#: grid's tests.
SMALL_GRID = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.linspace(-10, 10, 5) * np.pi / 180,
    "pitch": np.linspace(-10, 10, 4) * np.pi / 180,
    "yaw": np.linspace(-15, 15, 7) * np.pi / 180,
}

#: 6 x 5 poses of the default workspace, shared by the batch functions'
#: out= tests.
BATCH_POSES = np.random.default_rng(7).uniform(
    [0.6, -0.15, -0.15, -0.25], [1.0, 0.15, 0.15, 0.25], size=(6, 5, 4)
)

# ------------------------------------------------------------ comparisons and calls


def assert_close_normwise(actual, desired, rtol, what=""):
    """max|actual - desired| <= rtol * max|desired| for each trailing matrix.

    An elementwise relative tolerance is meaningless for entries that vanish
    by symmetry (about 1e-17 in one implementation and exactly 0 in the
    other), so each matrix is compared against its own largest entry.
    """
    actual = np.asarray(actual)
    desired = np.asarray(desired)
    assert actual.shape == desired.shape, (what, actual.shape, desired.shape)
    scale = np.max(np.abs(desired), axis=(-2, -1))
    err = np.max(np.abs(actual - desired), axis=(-2, -1))
    worst = float(np.max(err / scale)) if err.size else 0.0
    assert np.all(err <= rtol * scale), f"{what}: relative error {worst:.3e} > {rtol}"


def call(fn, *args, **kwargs):
    """Calls fn, turning a Rust panic into a test failure."""
    try:
        return fn(*args, **kwargs)
    except BaseException as exc:
        if type(exc).__name__ == "PanicException":
            pytest.fail(f"Rust panic reached Python: {exc}")
        raise


# ------------------------------------------------------------ the oscillator


def well_conditioned(geo, p, constraint="exact", limit=1e6):
    """Whether the reference's J_omega is finite with cond < ``limit`` at every pose.

    ``p`` may have any batch shape (a grid's poses too). The package is
    compared with the reference only there: J_v agrees to ~1e-10 relative
    where cond(J_omega) < 1e6 (test_kinematics).
    """
    j = osc_ref.jacobians(geo.base, geo.platform, p, constraint)["J_omega"]
    return bool(np.all(np.isfinite(j)) and np.all(np.linalg.cond(j) < limit))


def workspace_poses(n: int, seed: int) -> np.ndarray:
    """``n`` random poses (n, 4) over the default workspace: z in [0.6, 1.0] m,
    roll and pitch within ±0.17 rad (about 10°), yaw within ±0.26 rad (15°)."""
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [rng.uniform(0.6, 1.0, n), rng.uniform(-0.17, 0.17, (n, 2)), rng.uniform(-0.26, 0.26, n)]
    )


def rodrigues(axis_angle):
    """exp([w]x) for rotation vectors (..., 3)."""
    theta = np.linalg.norm(axis_angle, axis=-1)[..., None, None]
    k = osc_ref.skew(axis_angle / np.where(theta[..., 0] == 0, 1, theta[..., 0]))
    return np.eye(3) + np.sin(theta) * k + (1 - np.cos(theta)) * (k @ k)


def rpy_from_rotation(r):
    """(roll, pitch, yaw) of rotation matrices R = Rz(yaw) Ry(pitch) Rx(roll)."""
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    pitch = np.arctan2(-r[..., 2, 0], np.hypot(r[..., 0, 0], r[..., 1, 0]))
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    return roll, pitch, yaw


def coincident_actuators() -> casing.Geometry:
    """The default geometry with actuator 4 on actuator 1 (its base and platform points).

    Two identical rows of J_b, so J_omega is singular at every pose.
    """
    g = casing.Geometry.default()
    base, platform = g.base.copy(), g.platform.copy()
    base[3], platform[3] = base[0], platform[0]
    return casing.Geometry(base, platform, g.stroke, g.max_rate)


def one_singular_pose() -> tuple[casing.Geometry, dict[str, np.ndarray]]:
    """A geometry and a small grid (3 x 3 x 3 x 5 poses) with exactly one
    singular pose, and that pose reachable: (z, roll, pitch, yaw) = (0.3, 0, 0, 0),
    index (0, 1, 1, 2).

    Platform points b1 = (1.5, 0.6, 0) and b4 = (1.5, -0.6, 0) share the joint
    B1 = B4 = (1.5, 0, 0.3); at that pose both legs lie on one line through
    it, so two rows of J_b are proportional. Every other pose of the grid has
    cond(J_omega) < 1e3, and the strokes (0.2 to 1.6 m) reach 117 of 135 poses.
    """
    g = casing.Geometry.default().without_l5()
    platform = g.platform.copy()
    platform[[0, 3], 0] = 1.5
    stroke = np.array([[0.2, 1.6]] * 4)
    axes = {
        "z": np.array([0.3, 0.45, 0.6]),
        "roll": np.deg2rad([-8.0, 0.0, 8.0]),
        "pitch": np.deg2rad([-10.0, 0.0, 10.0]),
        "yaw": np.deg2rad([-12.0, -4.0, 0.0, 4.0, 12.0]),
    }
    return casing.Geometry(g.base, platform, stroke, g.max_rate), axes


# ------------------------------------------------------------ the parallel-drive arms

Arm = TypeVar("Arm", casing.ParallelDriveArm, casing.SixAxisArm)


def random_arm(
    seed: int, arm: type[Arm] = casing.ParallelDriveArm
) -> tuple[Arm, np.ndarray, float]:
    """A random physical ``arm`` (no warning), its link table and I1a."""
    rng = np.random.default_rng(seed)
    table = arm_ref.random_table(rng, arm.LINKS)
    i1a = float(rng.uniform(0.1, 3.0))
    return arm.from_table(table, I1a=i1a), table, i1a


def states(seed: int, n: int = 64, dof: int = 3) -> tuple[np.ndarray, ...]:
    """``n`` random joint states (q, q̇, q̈) of a ``dof``-joint arm."""
    rng = np.random.default_rng(seed + 1)
    q = rng.uniform(-np.pi, np.pi, (n, dof))
    qd = rng.uniform(-3.0, 3.0, (n, dof))
    qdd = rng.uniform(-10.0, 10.0, (n, dof))
    return q, qd, qdd


def paper_eq7(table: np.ndarray, g: float, q2: np.ndarray, theta3: np.ndarray) -> np.ndarray:
    """Eq. (7) as printed, in the paper's θ3: the potential energy of links 2 to 5.

    ``table`` rows 0 to 3 are links 2 to 5 (a six-axis table's first four rows).
    """
    (_, _, _, m2, rho2, a2), (_, _, _, m3, rho3, a3) = table[0], table[1]
    (_, _, _, m4, rho4, _), (_, _, _, m5, rho5, _) = table[2], table[3]
    c2, s3 = np.cos(q2), np.sin(theta3)
    return (
        m2 * g * rho2 * c2
        + m3 * g * rho3 * s3
        + m4 * g * (a3 * s3 + rho4 * c2)
        + m5 * g * (a2 * c2 - rho5 * s3)
    )
