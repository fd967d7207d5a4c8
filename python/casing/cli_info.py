"""``casing info``: actuator lengths and J_v of a geometry at the neutral pose."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from casing.geometry import NEUTRAL_POSE, Geometry
from casing.kinematics import inverse_kinematics, jacobians


def add_parser(sub: Any) -> None:
    p = sub.add_parser("info", help="lengths and J_v at the neutral pose")
    p.add_argument("--geometry", metavar="FILE.toml", help="geometry file (default: SPEC's)")


def load_geometry(path: str | None) -> Geometry:
    """The geometry of ``--geometry``, or the default; bad files are usage errors."""
    from casing.cli import UsageError

    if path is None:
        return Geometry.default()
    try:
        return Geometry.from_file(path)
    except (OSError, ValueError, TypeError) as exc:
        raise UsageError(f"--geometry: {exc}") from None


def run(args: argparse.Namespace) -> int:
    geo = load_geometry(args.geometry)
    pose = np.array(NEUTRAL_POSE)
    lengths = inverse_kinematics(geo, pose)
    jac = jacobians(geo, pose)
    with np.printoptions(precision=6, suppress=True):
        print(f"neutral pose (z, roll, pitch, yaw) = {tuple(float(x) for x in pose)}")
        print(f"actuator lengths L1..L4 (m): {lengths}")
        print("J_v (E = J_v · L̇, E = [ż, ωx, ωy, ωz]):")
        print(jac.J_v)
    return 0
