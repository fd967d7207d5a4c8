"""Hypothesis strategies for geometries and poses, and comparison helpers."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import casing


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


def geometry_arrays(geo: casing.Geometry) -> tuple[np.ndarray, ...]:
    return geo.base, geo.platform, geo.stroke, geo.max_rate


def assert_close_normwise(actual, desired, rtol, what=""):
    """max|actual - desired| <= rtol * max|desired| for each trailing matrix.

    An elementwise relative tolerance is meaningless for entries that vanish
    by symmetry (about 1e-17 in one implementation and exactly 0 in the
    other), so each matrix is compared against its own largest entry.
    """
    actual = np.asarray(actual)
    desired = np.asarray(desired)
    assert actual.shape == desired.shape, (what, actual.shape, desired.shape)
    scale = np.max(np.abs(desired), axis=(-2, -1))
    err = np.max(np.abs(actual - desired), axis=(-2, -1))
    worst = float(np.max(err / scale)) if err.size else 0.0
    assert np.all(err <= rtol * scale), f"{what}: relative error {worst:.3e} > {rtol}"
