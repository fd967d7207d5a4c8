"""``casing dynamics``: the Table 1 check of the parallel-drive arm, and a plot
of joint torques along a trajectory for the balanced arm against an
unbalanced one.

The check prints the design residuals of (9), (11), (12), (14), (15), D at
a few poses, the constants of eq. (18) and how far D and the gravity torque
stray from them over random poses. The plot (``DIR/torques.png``) follows
one trajectory with Table 1's arm and with the same links without their
counterweights (every centre of mass at mid-link).
"""

from __future__ import annotations

import argparse
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.cli.usage import UsageError
from casing.parallel_drive import (
    RESIDUAL_UNITS,
    TABLE1_I1A,
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
)

#: Poses (degrees) at which D is printed.
POSES_DEG: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 0.0),
    (30.0, 45.0, -20.0),
    (-90.0, 90.0, 60.0),
)

#: Duration (s) of the plotted trajectory.
DURATION = 2.0


def add_parser(sub: Any) -> None:
    """Adds ``dynamics`` to the ``casing`` subcommands."""
    p = sub.add_parser(
        "dynamics",
        help="Table 1 check of the parallel-drive arm and a torque plot",
        description=(
            "Check the paper's Table 1 arm against its linearising design conditions and "
            "plot joint torques along a trajectory, balanced against unbalanced."
        ),
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        default="casing-dynamics",
        help="directory for torques.png (default: ./casing-dynamics)",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument(
        "--i1a",
        type=float,
        default=TABLE1_I1A,
        metavar="KG_M2",
        help=f"joint-1 inertia, which Table 1 lacks (default {TABLE1_I1A})",
    )
    p.add_argument("--no-plot", action="store_true", help="skip the torque plot")


def _built(make: Any) -> tuple[ParallelDriveArm, list[str]]:
    """``make()``, with its non-physical-inertia warnings as one note per link."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NonPhysicalInertiaWarning)
        arm: ParallelDriveArm = make()
    notes = [
        note
        for w in caught
        if issubclass(w.category, NonPhysicalInertiaWarning)
        for note in str(w.message).split("; ")
    ]
    return arm, notes


def _arms(i1a: float) -> tuple[ParallelDriveArm, ParallelDriveArm, list[str]]:
    """Table 1's arm and the unbalanced one, and notes on their inertias."""
    if not math.isfinite(i1a) or i1a < 0:
        raise UsageError(f"--i1a must be a finite non-negative inertia, got {i1a}")
    balanced, notes = _built(lambda: ParallelDriveArm.table1(I1a=i1a))
    b = balanced
    unbalanced, _ = _built(
        lambda: ParallelDriveArm(b.I_a, b.I_t1, b.I_t2, b.m, b.a / 2, b.a, I1a=i1a)
    )
    return balanced, unbalanced, [f"Table 1's {n}" for n in notes]


def trajectory(t: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """A smooth joint trajectory over ``[0, DURATION]``: q, q̇, q̈ of shape (len(t), 3).

    ``q_i = c_i + A_i sin(2π k_i t / DURATION)`` with amplitudes 90°, 40°, 50°.
    """
    c = np.radians([0.0, 20.0, 10.0])
    amp = np.radians([90.0, 40.0, 50.0])
    w = 2 * np.pi * np.array([1.0, 1.0, 2.0]) / DURATION
    phase = np.outer(t, w)
    q = c + amp * np.sin(phase)
    qd = amp * w * np.cos(phase)
    qdd = -amp * w**2 * np.sin(phase)
    return q, qd, qdd


def _check(arm: ParallelDriveArm) -> list[str]:
    lines = ["design residuals (left - right):"]
    for name, value in arm.design_residuals().items():
        lines.append(f"  ({name[2:]:>2})  {value:+.6f} {RESIDUAL_UNITS[name]}")
    lines.append("mass matrix D(q) (kg*m^2):")
    for pose in POSES_DEG:
        d = arm.mass_matrix(np.radians(pose))
        lines.append(f"  q = ({pose[0]:g}, {pose[1]:g}, {pose[2]:g}) deg:")
        lines += [f"    [{row[0]:9.4f} {row[1]:9.4f} {row[2]:9.4f}]" for row in d]
    lin = arm.linearized_inertias()
    lines.append("eq. (18): tau = ({:.4f} qdd1, {:.4f} qdd2, {:.4f} qdd3) N*m".format(*lin))
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (100_000, 3))
    d = arm.mass_matrix(q)
    dev = np.abs(d - np.diag(lin)).max()
    g = np.abs(arm.gravity(q)).max()
    lines.append(
        f"over 100000 random poses: max |D - diag(eq. 18)| = {dev:.4f} kg*m^2, "
        f"max |gravity torque| = {g:.4f} N*m"
    )
    return lines


def _plot(balanced: ParallelDriveArm, unbalanced: ParallelDriveArm, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.linspace(0.0, DURATION, 801)
    q, qd, qdd = trajectory(t)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for arm, label, style in (
        (balanced, "Table 1 (balanced)", "-"),
        (unbalanced, "no counterweights (centres of mass at mid-link)", "--"),
    ):
        tau = arm.inverse_dynamics(q, qd, qdd)
        for k, ax in enumerate(axes):
            ax.plot(t, tau[:, k], style, label=label)
    for k, ax in enumerate(axes):
        ax.set_ylabel(f"tau{k + 1} (N*m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title("Joint torques along q = c + A sin(wt)")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    path = out / "torques.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def run(args: argparse.Namespace) -> int:
    """Runs ``casing dynamics``."""
    balanced, unbalanced, notes = _arms(args.i1a)
    lines = [
        f"Table 1 arm of the paper, I1a = {balanced.I1a:g} kg*m^2 (the table gives none), "
        f"g = {balanced.g} m/s^2"
    ]
    lines += [f"note: {n}" for n in notes]
    lines += _check(balanced)
    if not args.no_plot:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"--out: cannot create {out}: {exc.strerror or exc}") from None
        lines.append(f"torque plot: {_plot(balanced, unbalanced, out)}")
    if not args.quiet:
        print("\n".join(lines))
    return 0
