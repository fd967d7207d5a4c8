"""``casing info``: actuator lengths and J_v of a geometry at the neutral pose."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from casing.cli.geometry import GEOMETRY_HELP, load_geometry
from casing.geometry import NEUTRAL_POSE
from casing.kinematics import inverse_kinematics, jacobians


def add_parser(sub: Any) -> None:
    """Adds ``info`` to the ``casing`` subcommands."""
    p = sub.add_parser("info", help="lengths and J_v at the neutral pose")
    p.add_argument("--geometry", metavar="FILE.toml", help=GEOMETRY_HELP)


def run(args: argparse.Namespace) -> int:
    """Runs ``casing info``."""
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
