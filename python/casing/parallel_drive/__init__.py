"""Dynamics of the parallel-drive arm and its linearising design (docs/parallel_drive.md).

Two arms, both computed in the Rust core from their link kinematics:

- :class:`ParallelDriveArm`, the 3-DOF arm of the paper's Fig. 1: joint 1
  turns about the vertical, links 2 and 3 pivot at the shoulder O and are
  driven independently, link 4 is parallel to link 2 (hinged at P, the end
  of link 3) and link 5 parallel to link 3 (hinged at Q, the end of link 2).
- :class:`SixAxisArm`, the paper's Fig. 4: the same plus wrist links 6, 7
  and 8 (see ``docs/parallel_drive.md`` for the wrist's convention).

Joint angles follow docs/parallel_drive.md: in the arm plane, with coordinates
(radial, height), ``u2 = (sin q2, cos q2)`` and ``u3 = (cos q3, sin q3)``.
The paper's θ3 is ``π − q3``; that one substitution turns its energies
(6), (7), (A1), (A2) into this convention, and flips the sign of the terms
odd in θ3 (its ``S_{2−3}`` becomes ``−sin(q2 + q3)``).

Every dynamics method is vectorised: joint arrays have shape ``(..., n)``
with n = 3 or 6 and results keep the leading shape. SI units throughout.
Besides D, C, g and τ, the arms have forward dynamics and a closed-loop
simulation under independent-joint control (:mod:`.motion`), and
:func:`design_arm` finds the nearest realisable linearised design
(:mod:`.design`, with SciPy).

References
----------
C. T. Choi, B. R. Lee and K. W. Jeong, "A Design of Linearized and
Simplified Arm Dynamics for the Manipulator with a Parallel Drive
Mechanism", Trans. KSME, 1989; docs/parallel_drive.md lists the corrections
to its printed equations.
"""

from __future__ import annotations

from casing.parallel_drive.arms import (
    COLUMNS,
    RESIDUAL_UNITS,
    STANDARD_GRAVITY,
    TABLE1_I1A,
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    SixAxisArm,
)
from casing.parallel_drive.design import Design, design_arm
from casing.parallel_drive.motion import (
    CONTROLLERS,
    GRID_RTOL,
    PD_RTOL,
    Controller,
    ForwardDynamics,
    Simulation,
)

__all__ = [
    "COLUMNS",
    "CONTROLLERS",
    "GRID_RTOL",
    "PD_RTOL",
    "RESIDUAL_UNITS",
    "STANDARD_GRAVITY",
    "TABLE1_I1A",
    "Controller",
    "Design",
    "ForwardDynamics",
    "NonPhysicalInertiaWarning",
    "ParallelDriveArm",
    "Simulation",
    "SixAxisArm",
    "design_arm",
]
