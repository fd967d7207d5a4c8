"""Type stubs for the native module ``casing._casing`` (the Rust core's binding).

The public API is in the ``casing`` package; these functions take plain
float64 arrays and are called by it.
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

_F64 = NDArray[np.float64]
_GeometryArrays = tuple[_F64, _F64, _F64, _F64]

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
