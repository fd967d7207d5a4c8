"""``casing dynamics``: the Table 1 check of the parallel-drive arm, its
joint torques along a trajectory, and how well independent-joint control
tracks that trajectory on balanced and unbalanced arms.

The check prints the design residuals of (9), (11), (12), (14), (15), D at
a few poses, the constants of eq. (18) and how far D and the gravity torque
stray from them over random poses. The torque plot (``DIR/torques.png``)
follows one trajectory with Table 1's arm and with the same links without
their counterweights (every centre of mass at mid-link).

The tracking comparison simulates Table 1's arm, its realisable design
(``ParallelDriveArm.realisable``) and the unbalanced arm under each
controller, with gains from one natural frequency and damping ratio on each
arm's constant inertias, and prints the largest and the RMS error per joint;
``DIR/tracking.png`` plots the errors over time.
"""

from __future__ import annotations

import argparse
import math
import warnings
from pathlib import Path
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from casing.cli.size import check_dynamics
from casing.cli.usage import UsageError
from casing.parallel_drive import (
    CONTROLLERS,
    RESIDUAL_UNITS,
    TABLE1_I1A,
    Controller,
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    Simulation,
)

_F64 = NDArray[np.float64]

#: Poses (degrees) at which D is printed.
POSES_DEG: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 0.0),
    (30.0, 45.0, -20.0),
    (-90.0, 90.0, 60.0),
)

#: Duration (s) of the trajectories.
DURATION = 2.0

#: Sampling step (s) of the trajectories, and the RK4 step.
STEP = 1e-3

#: Random poses of the Table 1 check.
CHECK_POSES = 100_000

#: Errors below this (deg) are drawn at it on the tracking plot's log scale.
FLOOR_DEG = 1e-12

#: Default natural frequency (rad/s) and damping ratio of the joint loops.
OMEGA = 20.0
ZETA = 1.0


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
    p.add_argument("--no-plot", action="store_true", help="skip the plots")
    p.add_argument(
        "--trajectory",
        choices=tuple(TRAJECTORIES),
        default="sine",
        help="the desired trajectory of the tracking comparison (default: sine)",
    )
    p.add_argument(
        "--controller",
        action="append",
        choices=CONTROLLERS,
        metavar="NAME",
        help=f"a controller to compare ({', '.join(CONTROLLERS)}); repeat for several "
        "(default: all)",
    )
    p.add_argument(
        "--omega",
        type=float,
        default=OMEGA,
        metavar="RAD_S",
        help=f"natural frequency of every joint loop (default {OMEGA:g} rad/s)",
    )
    p.add_argument(
        "--zeta",
        type=float,
        default=ZETA,
        metavar="RATIO",
        help=f"damping ratio of every joint loop (default {ZETA:g})",
    )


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


#: The sine trajectory's centres and amplitudes (degrees) and cycles per
#: ``DURATION``, per joint.
SINE_C_DEG = (0.0, 20.0, 10.0)
SINE_A_DEG = (90.0, 40.0, 50.0)
SINE_CYCLES = (1.0, 1.0, 2.0)


def sine_omega() -> _F64:
    """The sine trajectory's angular frequencies ω_i (rad/s)."""
    out: _F64 = 2 * np.pi * np.array(SINE_CYCLES) / DURATION
    return out


def trajectory(t: _F64) -> tuple[_F64, _F64, _F64]:
    """A smooth joint trajectory over ``[0, DURATION]``: q, q̇, q̈ of shape (len(t), 3).

    ``q_i = c_i + A_i sin(2π k_i t / DURATION)`` with amplitudes 90°, 40°, 50°.
    """
    c = np.radians(SINE_C_DEG)
    amp = np.radians(SINE_A_DEG)
    w = sine_omega()
    phase = np.outer(t, w)
    q = c + amp * np.sin(phase)
    qd = amp * w * np.cos(phase)
    qdd = -amp * w**2 * np.sin(phase)
    return q, qd, qdd


def point_to_point(t: _F64) -> tuple[_F64, _F64, _F64]:
    """Rest-to-rest moves over ``[0, DURATION]``: q, q̇, q̈ of shape (len(t), 3).

    From ``(0°, 20°, 10°)`` to ``(90°, 60°, −30°)`` in the first half and back
    in the second, each along the quintic ``s(u) = 10u³ − 15u⁴ + 6u⁵``
    (zero rate and acceleration at both ends).
    """
    a = np.radians([0.0, 20.0, 10.0])
    b = np.radians([90.0, 60.0, -30.0])
    half = DURATION / 2
    back = t >= half
    u = np.where(back, t - half, t) / half
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / half
    dds = (60 * u - 180 * u**2 + 120 * u**3) / half**2
    sign = np.where(back, -1.0, 1.0)[:, None]
    origin = np.where(back[:, None], b, a)
    q = origin + sign * s[:, None] * (b - a)
    qd = sign * ds[:, None] * (b - a)
    qdd = sign * dds[:, None] * (b - a)
    return q, qd, qdd


#: The trajectories of ``--trajectory``.
TRAJECTORIES: dict[str, Any] = {"sine": trajectory, "point-to-point": point_to_point}


def tracking(
    arms: dict[str, ParallelDriveArm],
    controllers: list[str],
    desired: Any,
    omega: float,
    zeta: float,
) -> dict[tuple[str, str], Simulation]:
    """Each arm under each controller along ``desired``, with gains from
    ``omega`` and ``zeta`` on its own constant inertias."""
    if not (math.isfinite(omega) and omega > 0):
        raise UsageError(f"--omega must be a positive natural frequency, got {omega}")
    if not (math.isfinite(zeta) and zeta >= 0):
        raise UsageError(f"--zeta must be a non-negative damping ratio, got {zeta}")
    t = np.linspace(0.0, DURATION, round(DURATION / STEP) + 1)
    q, qd, qdd = desired(t)
    out = {}
    for name, arm in arms.items():
        kp, kd = arm.pd_gains(omega, zeta)
        for controller in controllers:
            out[name, controller] = arm.simulate(
                t, q, qd, qdd, kp=kp, kd=kd, controller=cast(Controller, controller)
            )
    return out


def _tracking_table(runs: dict[tuple[str, str], Simulation]) -> list[str]:
    lines = [
        f"  {'arm':<12} {'controller':<16} {'max |error| (deg)':>29}   {'RMS error (deg)':>29}",
        f"  {'':<12} {'':<16} {'q1':>9} {'q2':>9} {'q3':>9}   {'q1':>9} {'q2':>9} {'q3':>9}",
    ]
    for (arm, controller), run in runs.items():
        worst = np.degrees(run.max_error)
        rms = np.degrees(run.rms_error)
        cells = " ".join(f"{x:9.3g}" for x in worst) + "   " + " ".join(f"{x:9.3g}" for x in rms)
        note = "  (failed)" if run.failed else ""
        lines.append(f"  {arm:<12} {controller:<16} {cells}{note}")
    return lines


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
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (CHECK_POSES, 3))
    d = arm.mass_matrix(q)
    dev = np.abs(d - np.diag(lin)).max()
    g = np.abs(arm.gravity(q)).max()
    lines.append(
        f"over {CHECK_POSES} random poses: max |D - diag(eq. 18)| = {dev:.4f} kg*m^2, "
        f"max |gravity torque| = {g:.4f} N*m"
    )
    return lines


def _triple(values: Any, fmt: str) -> str:
    return "(" + ", ".join(format(float(v), fmt) for v in values) + ")"


def torques_figure(balanced: ParallelDriveArm, unbalanced: ParallelDriveArm) -> Any:
    """The joint torques of both arms along the sine trajectory, its
    constants c, A and ω in the title."""
    from matplotlib.figure import Figure

    t = np.linspace(0.0, DURATION, 801)
    q, qd, qdd = trajectory(t)
    fig = Figure(figsize=(8, 8.3), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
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
    axes[0].set_title(
        "Joint torques along q = c + A sin(ωt): "
        f"c = {_triple(SINE_C_DEG, 'g')}°, A = {_triple(SINE_A_DEG, 'g')}°,\n"
        f"ω = {_triple(sine_omega(), '.3g')} rad/s (joints 1, 2, 3)"
    )
    axes[-1].set_xlabel("t (s)")
    return fig


def _plot(balanced: ParallelDriveArm, unbalanced: ParallelDriveArm, out: Path) -> Path:
    path = out / "torques.png"
    torques_figure(balanced, unbalanced).savefig(path, dpi=120)
    return path


#: Curves within this relative difference of each other are said to coincide.
COINCIDE = 0.01
_STYLES = ("-", "--", ":")


def tracking_figure(
    runs: dict[tuple[str, str], Simulation], controllers: list[str], title: str
) -> Any:
    """|error| per joint (rows) and controller (columns), one line style per
    arm; a panel whose arms' curves coincide (within ``COINCIDE``) says so,
    as only the top curve would show."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4 * len(controllers) + 1, 8), layout="constrained")
    axes = fig.subplots(3, len(controllers), sharex=True, squeeze=False)
    arms = list(dict.fromkeys(arm for arm, _ in runs))
    for (arm, controller), run in runs.items():
        col = controllers.index(controller)
        i = arms.index(arm)
        for k in range(3):
            # |e| on a log scale: the arms' errors differ by orders of magnitude.
            error = np.maximum(np.abs(np.degrees(run.error[:, k])), FLOOR_DEG)
            axes[k, col].semilogy(
                run.t, error, _STYLES[i % len(_STYLES)], linewidth=2.2 - 0.6 * i, label=arm
            )
    for col, controller in enumerate(controllers):
        axes[0, col].set_title(controller)
        axes[-1, col].set_xlabel("t (s)")
        for k in range(3):
            axes[k, col].grid(True, alpha=0.3)
            curves = [
                np.maximum(np.abs(np.degrees(runs[a, controller].error[:, k])), FLOOR_DEG)
                for a in arms
                if (a, controller) in runs
            ]
            if len(curves) > 1 and all(
                np.allclose(c, curves[0], rtol=COINCIDE, atol=0.0) for c in curves[1:]
            ):
                axes[k, col].text(
                    0.02,
                    0.04,
                    f"the {len(curves)} arms' curves coincide (within {COINCIDE:.0%})",
                    transform=axes[k, col].transAxes,
                    fontsize="small",
                )
    for k in range(3):
        axes[k, 0].set_ylabel(f"|q{k + 1},d - q{k + 1}| (deg)")
    axes[0, 0].legend(loc="upper right", fontsize="small")
    fig.suptitle(f"Tracking error along the {title} trajectory")
    return fig


def _plot_tracking(
    runs: dict[tuple[str, str], Simulation], controllers: list[str], title: str, out: Path
) -> Path:
    path = out / "tracking.png"
    tracking_figure(runs, controllers, title).savefig(path, dpi=120)
    return path


def run(args: argparse.Namespace) -> int:
    """Runs ``casing dynamics``: exit status 0, or 2 on a bad flag or a run
    that would not fit in the memory available (computed from the flags
    before anything is allocated; see ``casing.cli.size``)."""
    controllers = list(dict.fromkeys(args.controller or CONTROLLERS))
    check_dynamics(
        runs=3 * len(controllers),
        samples=round(DURATION / STEP) + 1,
        joints=3,
        check_poses=CHECK_POSES,
        plot=not args.no_plot,
        controllers=len(controllers),
    )
    balanced, unbalanced, notes = _arms(args.i1a)
    lines = [
        f"Table 1 arm of the paper, I1a = {balanced.I1a:g} kg*m^2 (the table gives none), "
        f"g = {balanced.g} m/s^2"
    ]
    lines += [f"note: {n}" for n in notes]
    lines += _check(balanced)
    arms = {
        "Table 1": balanced,
        "realisable": ParallelDriveArm.realisable(I1a=args.i1a),
        "unbalanced": unbalanced,
    }
    runs = tracking(arms, controllers, TRAJECTORIES[args.trajectory], args.omega, args.zeta)
    lines.append(
        f"tracking along the {args.trajectory} trajectory ({DURATION:g} s, RK4 step "
        f"{STEP * 1e3:g} ms; gains from omega = {args.omega:g} rad/s, zeta = {args.zeta:g} "
        "on each arm's constant inertias; unbalanced: Table 1's links, centres of mass "
        "at mid-link):"
    )
    lines += _tracking_table(runs)
    if not args.no_plot:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"--out: cannot create {out}: {exc.strerror or exc}") from None
        lines.append(f"torque plot: {_plot(balanced, unbalanced, out)}")
        lines.append(f"tracking plot: {_plot_tracking(runs, controllers, args.trajectory, out)}")
    if not args.quiet:
        print("\n".join(lines))
    return 0
