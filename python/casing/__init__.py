"""casing: kinematics, manipulability and dynamics of parallel-mechanism machines.

The casing oscillator (Nam, Lee and Park) and the parallel-drive arm (Choi,
Lee and Jeong, 1989), computed in a Rust core. SI units throughout: metres,
radians, seconds, kilograms. The models are in docs/model.md and
docs/parallel_drive.md.
"""

from __future__ import annotations

import os
import warnings

from casing import _casing, design, machines, mechanism, parallel_drive
from casing._arrays import UnitWarning
from casing._memory import available_memory
from casing.capability import (
    CAPABILITY_REDUCTIONS,
    CapabilityGrid,
    ForceCapability,
    Limits,
    LoadFactor,
    MechanismCapabilityGrid,
    Stiffness,
    capability_grid,
    capability_summary,
    feasible,
    force_capability,
    force_ellipsoid,
    limits,
    load_factor,
    mechanism_capability_grid,
    stiffness,
)
from casing.design import DesignSweep, Family, Optimum, design_sweep, optimize_geometry
from casing.forward import FK_FIELDS, ForwardKinematics, forward_kinematics
from casing.geometry import L5, NEUTRAL_POSE, Cylinder, Geometry, cylinder
from casing.grid import (
    CAPABILITY_FIELDS,
    FIELDS,
    REDUCTIONS,
    GridSummary,
    ManipulabilityGrid,
    PartGrid,
    default_axes,
    grid_bytes_per_pose,
    manipulability_grid,
)
from casing.kinematics import (
    JACOBIAN5_FIELDS,
    JACOBIAN_FIELDS,
    SINGULAR_RCOND,
    Constraint,
    Jacobians,
    inverse_kinematics,
    jacobians,
    rotation,
)
from casing.loading import load
from casing.manipulability import (
    MEASURE_FIELDS,
    Ellipsoid,
    Inputs,
    Manipulability,
    PartMeasures,
    ellipsoid,
    manipulability,
)
from casing.mechanism import Mechanism, platform_pose
from casing.parallel_drive import ParallelDriveArm, SixAxisArm
from casing.redundancy import BEST_L5_FIELDS, BestL5, Objective, best_l5

__all__ = [
    "BEST_L5_FIELDS",
    "CAPABILITY_FIELDS",
    "FIELDS",
    "FK_FIELDS",
    "JACOBIAN5_FIELDS",
    "JACOBIAN_FIELDS",
    "L5",
    "Mechanism",
    "MEASURE_FIELDS",
    "MechanismCapabilityGrid",
    "REDUCTIONS",
    "DesignSweep",
    "Family",
    "GridSummary",
    "Optimum",
    "design",
    "design_sweep",
    "optimize_geometry",
    "ISA",
    "MAX_THREADS",
    "NEUTRAL_POSE",
    "ParallelDriveArm",
    "SINGULAR_RCOND",
    "SixAxisArm",
    "BestL5",
    "CAPABILITY_REDUCTIONS",
    "Cylinder",
    "CapabilityGrid",
    "capability_grid",
    "capability_summary",
    "ForceCapability",
    "Limits",
    "LoadFactor",
    "Stiffness",
    "cylinder",
    "feasible",
    "force_capability",
    "force_ellipsoid",
    "limits",
    "load_factor",
    "mechanism_capability_grid",
    "stiffness",
    "Constraint",
    "Ellipsoid",
    "ForwardKinematics",
    "Geometry",
    "Inputs",
    "Jacobians",
    "Manipulability",
    "ManipulabilityGrid",
    "Objective",
    "UnitWarning",
    "PartGrid",
    "PartMeasures",
    "available_memory",
    "best_l5",
    "default_axes",
    "ellipsoid",
    "forward_kinematics",
    "grid_bytes_per_pose",
    "inverse_kinematics",
    "jacobians",
    "load",
    "machines",
    "mechanism",
    "platform_pose",
    "manipulability",
    "manipulability_grid",
    "parallel_drive",
    "rotation",
]

__version__: str = _casing.__version__

#: The most worker threads ``threads=`` may ask for (a larger count is a
#: ValueError naming ``threads``); pools of at most four sizes are kept
#: between calls (defined in the Rust core).
MAX_THREADS: int = _casing.MAX_THREADS

#: The instruction-set path of the batched kernels in this process
#: (``"avx512"``, ``"avx2"`` or ``"portable"``): the widest this CPU
#: supports, or the one the environment variable ``CASING_ISA`` names (read
#: once, at import). Results are bitwise the same on every path.
ISA: str = _casing.ISA

_FORCED = os.environ.get("CASING_ISA", "")
if _FORCED and _FORCED != ISA:
    warnings.warn(
        f"CASING_ISA={_FORCED!r} is not a path this CPU runs "
        f"(supported here: {', '.join(_casing.ISA_SUPPORTED)}); using {ISA!r}",
        RuntimeWarning,
        stacklevel=2,
    )
