"""The machines and workspaces the mechanism benchmarks time, defined once
so that the scripts that compare them (``mechanism_grid.py``: the general
kernel beside the oscillator's; ``numba_hexapod.py``: casing against Numba)
time the same grids: a Stewart–Gough hexapod of two radial joint circles,
a 3-RPS and the oscillator's default workspace, each axis of ``n`` values
(a grid of about ``n`` to the task's DOF poses; m and rad).

Imported by the scripts as ``workloads`` (they run from this folder).
"""

from __future__ import annotations

import numpy as np

import casing

DEG = np.pi / 180


def hexapod() -> casing.Mechanism:
    """Base and platform radii 1.0 m and 0.6 m, joint-pair gaps 20° and 15°."""
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.8, 1.6), max_rate=0.15
    )


def hexapod_axes(n: int) -> dict[str, np.ndarray]:
    return {
        "x": np.linspace(-0.1, 0.1, n),
        "y": np.linspace(-0.1, 0.1, n),
        "z": np.linspace(1.0, 1.4, n),
        "roll": np.linspace(-5, 5, n) * DEG,
        "pitch": np.linspace(-5, 5, n) * DEG,
        "yaw": np.linspace(-10, 10, n) * DEG,
    }


def tripod() -> casing.Mechanism:
    return casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)


def tripod_axes(n: int) -> dict[str, np.ndarray]:
    return {
        "z": np.linspace(0.6, 1.0, n),
        "roll": np.linspace(-15, 15, n) * DEG,
        "pitch": np.linspace(-15, 15, n) * DEG,
    }


def oscillator_axes(n: int) -> dict[str, np.ndarray]:
    """The default workspace's ranges (docs/model.md), ``n`` values each."""
    return {
        "z": np.linspace(0.6, 1.0, n),
        "roll": np.linspace(-10, 10, n) * DEG,
        "pitch": np.linspace(-10, 10, n) * DEG,
        "yaw": np.linspace(-15, 15, n) * DEG,
    }
