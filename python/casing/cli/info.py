"""``casing info``: actuator lengths and J_v of a geometry at one pose.

With ``--geometry`` a machine file of another kind (a hexapod, a 3-RPS),
``--pose`` gives the machine's task coordinates in its order (m, and degrees
for the angles: ``X,Y,Z,ROLL,PITCH,YAW`` for a hexapod, ``Z,ROLL,PITCH`` for
a 3-RPS), by default the level pose at mid-stroke (0 on every coordinate but
z, and z where the legs' mean length is their mean mid-stroke); the
platform's full pose is printed too (a 3-RPS's parasitic x, y and yaw).
"""

from __future__ import annotations

import argparse
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing._arrays import UnitWarning
from casing.cli.geometry import GEOMETRY_HELP, axis_unit, load_machine
from casing.cli.usage import UsageError
from casing.geometry import NEUTRAL_POSE, Geometry
from casing.kinematics import inverse_kinematics, jacobians
from casing.mechanism import Mechanism, platform_pose
from casing.mechanism import inverse_kinematics as machine_lengths
from casing.mechanism import jacobians as machine_jacobians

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
        "(default the neutral pose 0.8,0,0,0); for a machine file of another kind its task "
        "coordinates in order (m, degrees), default the level pose at mid-stroke",
    )


def parse_pose(text: str) -> NDArray[np.float64]:
    """``z,roll,pitch,yaw`` (m, degrees) as a pose in metres and radians."""
    return parse_coordinates(text, ("z", "roll", "pitch", "yaw"))


def tidy(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """``a`` rounded to the printed decimals, with no negative zeros."""
    out: NDArray[np.float64] = np.round(a, PRECISION) + 0.0
    return out


def within_stroke(geo: Geometry, lengths: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Each actuator's length within its stroke (inclusive)."""
    ok: NDArray[np.bool_] = (lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1])
    return ok


def parse_task_pose(text: str, machine: Mechanism) -> NDArray[np.float64]:
    """The task coordinates of ``--pose`` (m, degrees) in m and rad."""
    return parse_coordinates(text, machine.coordinates)


def parse_coordinates(text: str, names: Sequence[str]) -> NDArray[np.float64]:
    """``--pose``: one number per coordinate of ``names``, in their order
    (m, degrees for an angle), in m and rad; a UsageError naming them."""
    parts = text.split(",")
    want = ",".join(n.upper() for n in names)
    if len(parts) != len(names):
        raise UsageError(f"--pose: expected {want} ({len(names)} numbers), got {text!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise UsageError(f"--pose: expected {len(names)} numbers, got {text!r}") from None
    if not all(np.isfinite(values)):
        raise UsageError(f"--pose: the numbers must be finite, got {text!r}")
    return np.array(
        [np.deg2rad(v) if axis_unit(n) == "deg" else v for n, v in zip(names, values, strict=True)]
    )


def print_reach_and_jv(
    names: Sequence[str], inside: NDArray[np.bool_], singular: bool, jv: NDArray[Any], head: str
) -> None:
    """The legs outside their strokes (if any), then ``J_v`` under ``head``
    or that it is singular."""
    outside = [n for n, ok in zip(names, inside, strict=True) if not ok]
    if outside:
        print(
            f"unreachable: {', '.join(outside)} outside the stroke limits "
            f"(a pose only the model, not the machine, takes)"
        )
    if singular:
        print("J_v: singular at this pose (J_omega is not invertible)")
    else:
        print(head)
        print(tidy(jv))


#: The task velocity of each kind (docs/model.md): the hexapod's twist of
#: the platform origin, the casing line's (ż, ω), the 3-RPS's coordinates' rates.
TASK_RATES = {
    "stewart": "vx, vy, vz, ωx, ωy, ωz",
    "casing-oscillator": "ż, ωx, ωy, ωz",
    "rps3": "ż, roll̇, pitcḣ",
}

#: Bisection steps of the level pose's height.
LEVEL_STEPS = 80


def level_pose(machine: Mechanism) -> NDArray[np.float64] | None:
    """0 on every task coordinate but z, and z (> 0) where the legs' mean
    length is their mean mid-stroke (bisection); None if there is none."""
    target = float(np.mean(machine.stroke.mean(axis=1)))
    k = machine.coordinates.index("z")

    def mean_length(z: float) -> float:
        pose = np.zeros(machine.legs)
        pose[k] = z
        try:
            return float(np.mean(machine_lengths(machine, pose)))
        except ValueError:
            return float("nan")

    lo, hi = 1e-6, 2.0 * float(machine.stroke.max()) + float(np.abs(machine.base).max())
    if not (mean_length(lo) < target < mean_length(hi)):
        return None
    for _ in range(LEVEL_STEPS):
        mid = 0.5 * (lo + hi)
        if mean_length(mid) < target:
            lo = mid
        else:
            hi = mid
    pose = np.zeros(machine.legs)
    pose[k] = 0.5 * (lo + hi)
    return pose


def _shown(machine: Mechanism, pose: NDArray[np.float64]) -> str:
    return ", ".join(
        f"{n} = {float(np.rad2deg(v)) if axis_unit(n) == 'deg' else float(v):.6g}"
        f"{' deg' if axis_unit(n) == 'deg' else ' m'}"
        for n, v in zip(machine.coordinates, pose, strict=True)
    )


def run_mechanism(args: argparse.Namespace, machine: Mechanism) -> int:
    """``casing info`` of a machine file of another kind (module docs)."""
    if args.pose is None:
        found = level_pose(machine)
        if found is None:
            raise UsageError(
                f"--pose: this {machine.kind} machine has no level pose at mid-stroke; give "
                f"{','.join(n.upper() for n in machine.coordinates)}"
            )
        pose = found
    else:
        pose = parse_task_pose(args.pose, machine)
    try:
        lengths = machine_lengths(machine, pose)
        jac = machine_jacobians(machine, pose)
        full = platform_pose(machine, pose)
    except ValueError as exc:
        raise UsageError(f"--pose: {exc}") from None
    name = "level pose at mid-stroke" if args.pose is None else "pose"
    with np.printoptions(precision=PRECISION, suppress=True):
        print(f"a {machine.kind} machine ({machine.legs} legs); {name} {_shown(machine, pose)}")
        if not bool(jac.solved):
            print("the task cannot place the platform at this pose (no solution found)")
            return 0
        angles = tuple(float(x) for x in tidy(np.rad2deg(full[3:])))
        print(
            f"platform pose (x, y, z) = {tuple(float(x) for x in tidy(full[:3]))} m, "
            f"(roll, pitch, yaw) = {angles} deg"
        )
        print(f"leg lengths {', '.join(machine.names)} (m): {tidy(lengths)}")
        inside = (lengths >= machine.stroke[:, 0]) & (lengths <= machine.stroke[:, 1])
        rates = TASK_RATES.get(machine.kind, "the task rates")
        head = f"J_v (E = J_v · L̇, E = [{rates}], m/s and rad/s):"
        print_reach_and_jv(machine.names, inside, bool(jac.singular), jac.J_v, head)
    return 0


def run(args: argparse.Namespace) -> int:
    """Runs ``casing info``."""
    machine = load_machine(args.geometry)
    if isinstance(machine, Mechanism):
        return run_mechanism(args, machine)
    geo = machine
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
        head = "J_v (E = J_v · L̇, E = [ż, ωx, ωy, ωz]):"
        inside = within_stroke(geo, lengths)
        print_reach_and_jv(geo.names, inside, bool(jac.singular), jac.J_v, head)
    return 0
