"""Type stubs for the native module ``casing._casing`` (the Rust core's binding).

The public API is in the ``casing`` package; these functions take plain
float64 arrays and are called by it. Named options (``constraint``,
``part``, ``normalize_over``, ``inputs``, ``objective``, ``quantity``),
thread counts, chunk sizes, sample and iteration counts and grid field
names are checked here, once, with one message each.
"""

from collections.abc import Callable, Sequence
from typing import Any, Literal, final

import numpy as np
from numpy.typing import NDArray

_F64 = NDArray[np.float64]
_L5Arrays = tuple[_F64, _F64, _F64, float]
_GeometryArrays = tuple[_F64, _F64, _F64, _F64, _L5Arrays | None]
_Constraint = Literal["exact", "paper"]
_Part = Literal["trans", "rot"]
_NormalizeOver = Literal["reachable", "all"]
_Inputs = Literal["fixed-l5", "with-l5"]
_Objective = Literal["margin", "trans.isotropy", "rot.isotropy", "trans.volume", "rot.volume"]
_Quantity = Literal[
    "mass_matrix", "coriolis", "gravity", "potential_energy", "inverse_dynamics", "forward_dynamics"
]
_Controller = Literal["pd+ff", "pd", "computed_torque"]
_Bool = NDArray[np.bool_]
_Range4 = tuple[float, float, float, float]
_Ranges = tuple[_Range4, _Range4]
_PartArrays = tuple[_F64, _F64, _F64, _F64 | None]

__all__ = [
    "__version__",
    "CAPABILITY_MAX_DIM",
    "force_capability",
    "leg_limits",
    "load_factor",
    "task_stiffness",
    "CONSTRAINTS",
    "DEFAULT_AXES",
    "DEFAULT_GEOMETRY",
    "FIELDS",
    "FK_MAX_ITER",
    "FK_TOL",
    "INPUTS",
    "L5_SAMPLES",
    "L5_TOLERANCE",
    "MAX_THREADS",
    "ISA",
    "ISA_SUPPORTED",
    "NEUTRAL_POSE",
    "NORMALIZE_OVER",
    "OBJECTIVES",
    "PARTS",
    "SINGULAR_RCOND",
    "ZERO_LENGTH",
    "best_l5",
    "ellipsoid",
    "forward_kinematics",
    "grid_bytes_per_pose",
    "inverse_kinematics",
    "jacobians",
    "manipulability",
    "manipulability_grid",
    "rotation",
    "validate_geometry",
    "svd3_values",
    "validate_l5",
    "ON_INVALID",
    "REDUCTIONS",
    "design_family",
    "design_geometry",
    "design_parameters",
    "design_sweep",
    "grid_summary",
    "COLUMNS",
    "CONTROLLERS",
    "GRID_RTOL",
    "PD_RTOL",
    "QUANTITIES",
    "RESIDUAL_UNITS",
    "STANDARD_GRAVITY",
    "TABLE1",
    "TABLE1_I1A",
    "TABLE1_REALISABLE",
    "TRIANGLES",
    "arm_balance",
    "arm_check",
    "arm_design_constraints",
    "arm_design_residuals",
    "arm_dynamics",
    "arm_linearized_inertias",
    "arm_physical_violations",
    "arm_simulate",
    "MECHANISM_KINDS",
    "MECHANISM_SINGULAR_RCOND",
    "MECHANISM_ZERO_LENGTH",
    "Machine",
    "RPS3_NEWTON_STEPS",
    "RPS3_TOLERANCE",
    "mechanism_batch",
    "mechanism_best_guide",
    "mechanism_forward",
    "mechanism_grid",
    "mechanism_capability",
    "mechanism_capability_grid",
]

__version__: str
MAX_THREADS: int
ISA: str
ISA_SUPPORTED: list[str]

# --- casing oscillator (rust/python/oscillator.rs) ----------------------------

SINGULAR_RCOND: float
ZERO_LENGTH: float
DEFAULT_GEOMETRY: dict[str, Any]
DEFAULT_AXES: list[tuple[str, float, float, int, str]]
NEUTRAL_POSE: tuple[float, float, float, float]
FIELDS: list[str]
CONSTRAINTS: list[str]
PARTS: list[str]
NORMALIZE_OVER: list[str]
INPUTS: list[str]
OBJECTIVES: list[str]
L5_SAMPLES: int
L5_TOLERANCE: float
FK_TOL: float
FK_MAX_ITER: int
REDUCTIONS: list[str]
ON_INVALID: list[str]

def design_parameters(geometry_arrays: _GeometryArrays) -> list[str]: ...
def design_family(geometry_arrays: _GeometryArrays, params: Sequence[str]) -> list[float]: ...
def design_geometry(
    geometry_arrays: _GeometryArrays, params: Sequence[str], values: Sequence[float]
) -> dict[str, Any]: ...
def design_sweep(
    geometry_arrays: _GeometryArrays,
    params: Sequence[str],
    values: _F64,
    z: _F64,
    roll: _F64,
    pitch: _F64,
    yaw: _F64,
    l5: _F64 | None = None,
    constraint: _Constraint = ...,
    inputs: _Inputs = ...,
    ranges: _Ranges | None = None,
    by_z: bool = False,
    invalid: Literal["raise", "nan"] = ...,
    threads: int | None = None,
    progress: Callable[[int, int], object] | None = None,
) -> dict[str, Any]: ...
def grid_summary(
    reachable: _Bool,
    singular: _Bool,
    trans: _PartArrays,
    rot: _PartArrays,
    by_z: bool = False,
    threads: int | None = None,
) -> dict[str, Any]: ...
def validate_geometry(geometry_arrays: _GeometryArrays) -> None: ...

# The kernels' SVD on a batch of (..., 3, C) matrices, C in 3..6 (tests).
def svd3_values(matrices: _F64) -> _F64: ...
def validate_l5(l5_arrays: _L5Arrays) -> None: ...
def rotation(roll: _F64, pitch: _F64, yaw: _F64) -> _F64: ...
def inverse_kinematics(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    l5: _F64 | None = None,
    threads: int | None = None,
    out: _F64 | None = None,
) -> _F64: ...
def jacobians(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    l5: _F64 | None = None,
    constraint: _Constraint = ...,
    threads: int | None = None,
    out: dict[str, NDArray[Any]] | None = None,
) -> dict[str, Any]: ...
def manipulability(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    l5: _F64 | None = None,
    constraint: _Constraint = ...,
    inputs: _Inputs = ...,
    threads: int | None = None,
    out: dict[str, NDArray[Any]] | None = None,
) -> dict[str, Any]: ...
def ellipsoid(
    geometry_arrays: _GeometryArrays,
    pose: _F64,
    l5: float | None = None,
    part: _Part = ...,
    constraint: _Constraint = ...,
    inputs: _Inputs = ...,
) -> dict[str, Any]: ...
def grid_bytes_per_pose(
    fields: Sequence[str], normalize_over: _NormalizeOver = ..., best_l5: bool = False
) -> int: ...
def manipulability_grid(
    geometry_arrays: _GeometryArrays,
    z: _F64,
    roll: _F64,
    pitch: _F64,
    yaw: _F64,
    l5: _F64 | None = None,
    constraint: _Constraint = ...,
    normalize_over: _NormalizeOver = ...,
    inputs: _Inputs = ...,
    best_l5: _Objective | None = None,
    samples: int | None = None,
    fields: Sequence[str] | None = None,
    threads: int | None = None,
    chunk: int | None = None,
    max_bytes: int | None = None,
    progress: Callable[[int, int], object] | None = None,
    ranges: _Ranges | None = None,
    out: dict[str, NDArray[Any]] | None = None,
) -> dict[str, Any]: ...
def best_l5(
    geometry_arrays: _GeometryArrays,
    poses: _F64,
    objective: _Objective = ...,
    constraint: _Constraint = ...,
    samples: int | None = None,
    threads: int | None = None,
    out: dict[str, NDArray[Any]] | None = None,
) -> dict[str, Any]: ...
def forward_kinematics(
    geometry_arrays: _GeometryArrays,
    lengths: _F64,
    l5: _F64 | None = None,
    initial: _F64 | None = None,
    tol: float = ...,
    max_iter: int | None = None,
    threads: int | None = None,
    out: dict[str, NDArray[Any]] | None = None,
) -> dict[str, Any]: ...

# --- parallel-drive arm (rust/python/parallel_drive.rs) -----------------------
# `table` is (4, 6) for the 3-DOF arm (links 2-5) or (7, 6) for the six-axis
# arm (links 2-8), columns I_a, I_t1, I_t2, m, rho, a.

STANDARD_GRAVITY: float
TABLE1: list[list[float]]
TABLE1_I1A: float
TABLE1_REALISABLE: list[list[float]]
COLUMNS: list[str]
RESIDUAL_UNITS: list[tuple[str, str]]
QUANTITIES: list[str]
CONTROLLERS: list[str]
TRIANGLES: list[str]
PD_RTOL: float
GRID_RTOL: float

def arm_check(table: _F64, i1a: float, g: float) -> list[str]: ...
def arm_dynamics(
    table: _F64,
    i1a: float,
    g: float,
    quantity: _Quantity,
    q: _F64,
    qd: _F64 | None = None,
    qdd: _F64 | None = None,
    threads: int | None = None,
) -> _F64: ...
def arm_design_residuals(table: _F64, i1a: float, g: float) -> list[tuple[str, float, str]]: ...
def arm_balance(
    table: _F64, i1a: float, g: float, rho5: float | None = None, rho4: float | None = None
) -> list[float]: ...
def arm_linearized_inertias(table: _F64, i1a: float, g: float) -> list[float]: ...
def arm_physical_violations(table: _F64, i1a: float, g: float) -> list[tuple[int, str, float]]: ...
def arm_design_constraints(tables: _F64) -> tuple[list[float], list[float]]: ...
def arm_simulate(
    table: _F64,
    i1a: float,
    g: float,
    controller: _Controller,
    t: _F64,
    q_desired: _F64,
    qd_desired: _F64,
    qdd_desired: _F64,
    q0: _F64,
    qd0: _F64,
    kp: _F64,
    kd: _F64,
    tau_max: _F64,
    dt: float | None = None,
    threads: int | None = None,
) -> tuple[_F64, _F64, _F64, _Bool, _Bool, float]: ...

# What a machine delivers (rust/core/capability): task Jacobians (..., M, C)
# or leg segments (..., N, 3) in, arrays out.
CAPABILITY_MAX_DIM: int

def force_capability(
    jacobian: _F64, max_force: _F64, direction: _F64, threads: int | None = None
) -> tuple[_F64, NDArray[np.int32]]: ...
def load_factor(
    jacobian: _F64, max_force: _F64, wrench: _F64, threads: int | None = None
) -> tuple[_F64, NDArray[np.int32], _F64]: ...
def task_stiffness(
    jacobian: _F64,
    stiffness: _F64,
    parts: Sequence[Sequence[int]],
    direction: _F64 | None = None,
    threads: int | None = None,
) -> dict[str, _F64]: ...
def leg_limits(
    base: _F64,
    platform: _F64,
    base_axes: _F64,
    platform_axes: _F64,
    leg_diameter: _F64,
    threads: int | None = None,
) -> tuple[_F64, _F64, NDArray[np.int32]]: ...

# The general machine model (rust/python/mechanism.rs).
MECHANISM_KINDS: list[str]
MECHANISM_SINGULAR_RCOND: float
MECHANISM_ZERO_LENGTH: float
RPS3_NEWTON_STEPS: int
RPS3_TOLERANCE: float

@final
class Machine:
    def __new__(
        cls,
        kind: str,
        base: _F64,
        platform: _F64,
        stroke: _F64,
        max_rate: _F64,
        axes: _F64 | None = None,
        guides: Sequence[
            tuple[
                tuple[float, float, float],
                tuple[float, float, float],
                tuple[float, float],
                float,
                Sequence[int],
                float,
            ]
        ] = ...,
    ) -> Machine: ...
    @property
    def kind(self) -> str: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def units(self) -> list[str]: ...
    def inputs(self, inputs: str) -> int: ...

def mechanism_batch(
    machine: Machine,
    what: str,
    poses: _F64,
    inputs: str = ...,
    constraint: str = ...,
    threads: int | None = None,
) -> dict[str, Any]: ...
def mechanism_best_guide(
    machine: Machine,
    poses: _F64,
    objective: str = ...,
    guide: int = 0,
    samples: int = ...,
    constraint: str = ...,
    threads: int | None = None,
) -> dict[str, Any]: ...
def mechanism_forward(
    machine: Machine,
    lengths: _F64,
    initial: _F64,
    guides: _F64 | None,
    tol: float,
    max_iter: int,
    threads: int | None = None,
) -> dict[str, Any]: ...
def mechanism_grid(
    machine: Machine,
    axes: Sequence[_F64],
    inputs: str = ...,
    constraint: str = ...,
    normalize_over: str = ...,
    threads: int | None = None,
) -> dict[str, Any]: ...

# What any machine delivers (rust/python/mechanism_capability.rs): a
# direction is (constant, (slot, axis) or None, both senses); limits are
# (joint_limits, leg_diameter, base_axes, platform_axes, detail).
_Direction = tuple[Sequence[float], tuple[int, Sequence[float]] | None, bool]
_LegLimits = tuple[
    Sequence[Sequence[float]],
    Sequence[float],
    Sequence[Sequence[float]],
    Sequence[Sequence[float]],
    bool,
]

def mechanism_capability(
    machine: Machine,
    poses: _F64,
    *,
    max_force: Sequence[Sequence[float]] | None = None,
    directions: Sequence[_Direction] = ...,
    wrench: Sequence[float] | None = None,
    stiffness: Sequence[float] | None = None,
    parts: Sequence[Sequence[int]] = ...,
    limits: _LegLimits | None = None,
    inputs: str = ...,
    constraint: str = ...,
    threads: int | None = None,
) -> dict[str, Any]: ...
def mechanism_capability_grid(
    machine: Machine,
    axes: Sequence[_F64],
    *,
    max_force: Sequence[Sequence[float]] | None = None,
    directions: Sequence[_Direction] = ...,
    wrench: Sequence[float] | None = None,
    stiffness: Sequence[float] | None = None,
    parts: Sequence[Sequence[int]] = ...,
    limits: _LegLimits | None = None,
    inputs: str = ...,
    constraint: str = ...,
    normalize_over: str = ...,
    threads: int | None = None,
) -> dict[str, Any]: ...
