"""Hypothesis strategies: oscillator geometries and poses, floats, and seeds for the arms."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import casing

# Seeds for numpy's default_rng: the arm tests draw their link tables and joint
# states from them (helpers.random_arm, helpers.states).
seeds = st.integers(0, 2**32 - 1)


def floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def geometries(draw: st.DrawFn) -> casing.Geometry:
    """Random valid geometries of roughly the oscillator's proportions.

    Base points lie around the lower plate, platform points around the upper
    plate; strokes are random but valid; rates between 0.02 and 0.5 m/s.
    """
    base = draw(hnp.arrays(np.float64, (4, 3), elements=floats(-1.8, 1.8)))
    base[:, 2] = draw(hnp.arrays(np.float64, (4,), elements=floats(-0.2, 0.4)))
    platform = draw(hnp.arrays(np.float64, (4, 3), elements=floats(-1.5, 1.5)))
    platform[:, 2] = draw(hnp.arrays(np.float64, (4,), elements=floats(-0.2, 0.2)))
    lo = draw(hnp.arrays(np.float64, (4,), elements=floats(0.0, 1.0)))
    span = draw(hnp.arrays(np.float64, (4,), elements=floats(0.05, 1.5)))
    rate = draw(hnp.arrays(np.float64, (4,), elements=floats(0.02, 0.5)))
    return casing.Geometry(base, platform, np.stack([lo, lo + span], axis=1), rate)


@st.composite
def poses(draw: st.DrawFn, n: int = 8) -> np.ndarray:
    """``n`` poses: z in [0.4, 1.4] m, roll and pitch within ±0.4 rad, any yaw."""
    z = draw(hnp.arrays(np.float64, (n,), elements=floats(0.4, 1.4)))
    tilt = draw(hnp.arrays(np.float64, (n, 2), elements=floats(-0.4, 0.4)))
    yaw = draw(hnp.arrays(np.float64, (n,), elements=floats(-3.1, 3.1)))
    return np.column_stack([z, tilt, yaw])


@st.composite
def l5_geometries(draw: st.DrawFn) -> casing.Geometry:
    """Random valid geometries with an l5: a random guide (anchor A around the
    lower plate's edge, a unit direction within 60° of vertical, a stroke)
    and l1, l4 based on its joint at mid-stroke."""
    geo = draw(geometries())
    anchor = draw(hnp.arrays(np.float64, (3,), elements=floats(-1.8, 1.8)))
    anchor[2] = draw(floats(-0.2, 0.2))
    tilt = draw(floats(0.0, 1.0))
    heading = draw(floats(-np.pi, np.pi))
    direction = np.array(
        [np.sin(tilt) * np.cos(heading), np.sin(tilt) * np.sin(heading), np.cos(tilt)]
    )
    lo = draw(floats(-0.2, 0.3))
    span = draw(floats(0.05, 0.6))
    l5 = casing.L5(anchor, direction, [lo, lo + span], draw(floats(0.01, 0.3)))
    base = geo.base.copy()
    base[0] = base[3] = l5.joint(l5.mid)
    return casing.Geometry(base, geo.platform, geo.stroke, geo.max_rate, l5=l5)
