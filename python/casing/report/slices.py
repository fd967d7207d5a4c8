"""Which grid poses and 2-D slices the report shows.

The paper's Fig. 2 shows the maps at the neutral height with pitch 0 (roll × yaw)
and roll 0 (pitch × yaw). The report takes, on each axis, the grid value
nearest to the neutral pose ``(0.8 m, 0, 0, 0)``; on a tie, the first one
along the axis. When the value taken differs from the neutral one by more
than ``TOLERANCE`` (1 nm or 1 nrad), the summary says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from casing.geometry import NEUTRAL_POSE
from casing.grid import ManipulabilityGrid
from casing.report.workspace import AXES, UNITS

#: Largest difference from the neutral value that is not mentioned (m or rad).
TOLERANCE = 1e-9

GridIndex = tuple[int, int, int, int]


def nearest(axis: NDArray[np.float64], value: float) -> int:
    """Index of the value of ``axis`` nearest to ``value`` (the first on a tie)."""
    return int(np.argmin(np.abs(np.asarray(axis) - value)))


@dataclass(frozen=True)
class Slices:
    """The grid pose nearest to the neutral pose, and notes on how near it is.

    Attributes
    ----------
    neutral : (int, int, int, int)
        Grid index ``(iz, iroll, ipitch, iyaw)`` of the pose nearest to
        ``NEUTRAL_POSE``. The roll × yaw maps are at ``z[iz]``,
        ``pitch[ipitch]``; the pitch × yaw maps at ``z[iz]``, ``roll[iroll]``.
    notes : tuple of str
        One sentence per axis whose value is not the neutral one.
    """

    neutral: GridIndex
    notes: tuple[str, ...]

    @property
    def iz(self) -> int:
        """Index of the maps' height."""
        return self.neutral[0]


def choose_slices(grid: ManipulabilityGrid) -> Slices:
    """The neutral grid pose and the maps' slices of ``grid`` (see the module docs)."""
    index = []
    notes = []
    for name, want in zip(AXES, NEUTRAL_POSE, strict=True):
        axis: NDArray[np.float64] = getattr(grid, name)
        i = nearest(axis, want)
        index.append(i)
        got = float(axis[i])
        if abs(got - want) > TOLERANCE:
            unit = UNITS[name]
            shown, wanted = (got, want) if unit == "m" else (np.rad2deg(got), np.rad2deg(want))
            notes.append(
                f"{name} {wanted:g} {unit} is not on the grid; the report uses the nearest "
                f"grid value, {name} = {shown:.6g} {unit}."
            )
    iz, ir, ip, iy = index
    return Slices(neutral=(iz, ir, ip, iy), notes=tuple(notes))
