"""One model for linear-actuator parallel machines (docs/model.md).

A :class:`Mechanism` is legs (base joint, platform joint, stroke, rate),
guides (base joints riding on a line) and a task: the machine's
coordinates, their units, and the map to the platform's pose. The same
native kernel gives every kind its Jacobians and measures; the functions
``casing.inverse_kinematics``, ``casing.jacobians``,
``casing.manipulability``, ``casing.manipulability_grid``,
``casing.ellipsoid``, ``casing.best_l5`` (the best guide position,
``casing.mechanism.guide``) and ``casing.forward_kinematics`` (from
:func:`neutral_pose`) take a mechanism as they take a ``Geometry``, with
``out=`` where the oscillator's take it. Build one with ``casing.machines``
or read one with ``casing.load``.
"""

from __future__ import annotations

from casing.mechanism.compute import (
    GRID_FIELDS,
    JACOBIAN_FIELDS,
    MEASURE_FIELDS,
    MechanismGrid,
    MechanismJacobians,
    MechanismManipulability,
    MechanismPart,
    MechanismPartGrid,
    ellipsoid_arrays,
    field_shapes,
    inverse_kinematics,
    jacobians,
    manipulability,
    manipulability_grid,
    platform_pose,
    with_buffers,
)
from casing.mechanism.forward import neutral_pose
from casing.mechanism.model import KINDS, Guide, Mechanism

__all__ = [
    "GRID_FIELDS",
    "JACOBIAN_FIELDS",
    "KINDS",
    "MEASURE_FIELDS",
    "Guide",
    "Mechanism",
    "MechanismGrid",
    "MechanismJacobians",
    "MechanismManipulability",
    "MechanismPart",
    "MechanismPartGrid",
    "ellipsoid_arrays",
    "field_shapes",
    "inverse_kinematics",
    "jacobians",
    "manipulability",
    "manipulability_grid",
    "neutral_pose",
    "platform_pose",
    "with_buffers",
]
