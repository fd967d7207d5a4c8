"""``casing info``: actuator lengths and J_v of a geometry at one pose."""

from __future__ import annotations

import argparse
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing._arrays import UnitWarning
from casing.cli.geometry import GEOMETRY_HELP, load_geometry
from casing.cli.usage import UsageError
from casing.geometry import NEUTRAL_POSE, Geometry
from casing.kinematics import inverse_kinematics, jacobians

#: Decimals printed.
PRECISION = 6


def add_parser(sub: Any) -> None:
    """Adds ``info`` to the ``casing`` subcommands."""
    p = sub.add_parser("info", help="lengths and J_v at a pose (default the neutral pose)")
    p.add_argument("--geometry", metavar="FILE.toml", help=GEOMETRY_HELP)
    p.add_argument(
        "--pose",
        metavar="Z,ROLL,PITCH,YAW",
        help="the pose: z in metres, roll, pitch and yaw in degrees "
        "(default the neutral pose 0.8,0,0,0)",
    )


def parse_pose(text: str) -> NDArray[np.float64]:
    """``z,roll,pitch,yaw`` (m, degrees) as a pose in metres and radians."""
    parts = text.split(",")
    if len(parts) != 4:
        raise UsageError(f"--pose: expected Z,ROLL,PITCH,YAW (4 numbers), got {text!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise UsageError(f"--pose: expected 4 numbers, got {text!r}") from None
    if not all(np.isfinite(values)):
        raise UsageError(f"--pose: the numbers must be finite, got {text!r}")
    return np.array([values[0], *np.deg2rad(values[1:])])


def tidy(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """``a`` rounded to the printed decimals, with no negative zeros."""
    out: NDArray[np.float64] = np.round(a, PRECISION) + 0.0
    return out


def within_stroke(geo: Geometry, lengths: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Each actuator's length within its stroke (inclusive)."""
    ok: NDArray[np.bool_] = (lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1])
    return ok


def run(args: argparse.Namespace) -> int:
    """Runs ``casing info``."""
    geo = load_geometry(args.geometry)
    pose = np.array(NEUTRAL_POSE) if args.pose is None else parse_pose(args.pose)
    with warnings.catch_warnings():
        # --pose takes degrees: a warning that radians were meant would mislead.
        warnings.filterwarnings("ignore", "^pose.*angles are in radians", UnitWarning)
        try:
            lengths = inverse_kinematics(geo, pose)
        except ValueError as exc:
            raise UsageError(f"--pose: {exc}") from None
        jac = jacobians(geo, pose)
    degrees = tuple(float(x) for x in tidy(np.rad2deg(pose[1:])))
    with np.printoptions(precision=PRECISION, suppress=True):
        name = "neutral pose" if args.pose is None else "pose"
        print(f"{name} z = {float(pose[0])} m, (roll, pitch, yaw) = {degrees} deg")
        print(f"actuator lengths {', '.join(geo.names)} (m): {tidy(lengths)}")
        outside = [
            n for n, ok in zip(geo.names, within_stroke(geo, lengths), strict=True) if not ok
        ]
        if outside:
            print(
                f"unreachable: {', '.join(outside)} outside the stroke limits "
                f"(a pose only the model, not the machine, takes)"
            )
        if bool(jac.singular):
            print("J_v: singular at this pose (J_omega is not invertible)")
        else:
            print("J_v (E = J_v · L̇, E = [ż, ωx, ωy, ωz]):")
            print(tidy(jac.J_v))
    return 0
