"""Type stubs for the native module ``casing._casing`` (the Rust core's binding).

The public API is in the ``casing`` package; these functions take plain
float64 arrays and are called by it.
"""

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

_F64 = NDArray[np.float64]
_GeometryArrays = tuple[_F64, _F64, _F64, _F64]

__all__ = [
    "SINGULAR_RCOND",
    "ZERO_LENGTH",
    "ellipsoid",
    "grid_bytes_per_pose",
    "inverse_kinematics",
    "jacobians",
    "manipulability",
    "manipulability_grid",
    "rotation",
    "validate_geometry",
]

SINGULAR_RCOND: float
ZERO_LENGTH: float

def validate_geometry(geometry_arrays: _GeometryArrays) -> None: ...
def rotation(roll: _F64, pitch: _F64, yaw: _F64) -> _F64: ...
def inverse_kinematics(
    geometry_arrays: _GeometryArrays, poses: _F64, threads: int | None = None
) -> _F64: ...
def jacobians(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    constraint: str = "exact",
    threads: int | None = None,
) -> dict[str, Any]: ...
def manipulability(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    constraint: str = "exact",
    threads: int | None = None,
) -> dict[str, Any]: ...
def ellipsoid(
    geometry_arrays: _GeometryArrays,
    pose: _F64,
    part: str = "trans",
    constraint: str = "exact",
) -> dict[str, Any]: ...
def grid_bytes_per_pose(fields: list[str], normalize_over: str = "reachable") -> int: ...
def manipulability_grid(
    geometry_arrays: _GeometryArrays,
    z: _F64,
    roll: _F64,
    pitch: _F64,
    yaw: _F64,
    constraint: str = "exact",
    normalize_over: str = "reachable",
    fields: list[str] | None = None,
    threads: int | None = None,
    chunk: int | None = None,
    max_bytes: int | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> dict[str, Any]: ...
