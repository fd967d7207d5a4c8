"""casing: kinematics, manipulability and dynamics of parallel-mechanism machines.

The casing oscillator (Nam, Lee and Park) and the parallel-drive arm (Choi,
Lee and Jeong, 1989), computed in a Rust core. SI units throughout: metres,
radians, seconds, kilograms.
"""

from __future__ import annotations

from casing import parallel_drive
from casing.geometry import NEUTRAL_POSE, Geometry
from casing.kinematics import (
    SINGULAR_RCOND,
    Constraint,
    Jacobians,
    inverse_kinematics,
    jacobians,
    rotation,
)
from casing.parallel_drive import ParallelDriveArm, SixAxisArm

__all__ = [
    "NEUTRAL_POSE",
    "ParallelDriveArm",
    "SINGULAR_RCOND",
    "SixAxisArm",
    "Constraint",
    "Geometry",
    "Jacobians",
    "inverse_kinematics",
    "jacobians",
    "parallel_drive",
    "rotation",
]

__version__ = "0.1.0"
