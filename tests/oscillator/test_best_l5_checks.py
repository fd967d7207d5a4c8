"""best_l5's inputs named whole in its messages and warnings: the geometry,
the poses (their dtype, shape and units) and out= (found by mutation
testing, docs/testing.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from reference import oscillator as ref

import casing

GEO = casing.Geometry.default()


def whole(text):
    return "^" + re.escape(text) + "$"


def test_the_inputs_are_named_whole():
    with pytest.raises(TypeError, match=whole("geometry must be a casing.Geometry, got int")):
        casing.best_l5(3, casing.NEUTRAL_POSE)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=whole("poses must be a real numeric array, got dtype <U1")):
        casing.best_l5(GEO, "x")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=whole("poses must have shape (..., 4), got (1, 3)")):
        casing.best_l5(GEO, [[0.8, 0.0, 0.0]])
    with pytest.raises(
        TypeError,
        match=whole("out must be a mapping of field name to array, or a BestL5, got list"),
    ):
        casing.best_l5(GEO, casing.NEUTRAL_POSE, out=[1])  # type: ignore[arg-type]


def test_poses_in_degrees_or_millimetres_warn_naming_the_column():
    with pytest.warns(casing.UnitWarning, match=re.escape("poses[..., 1] (roll) reaches 30 rad")):
        casing.best_l5(GEO, [[0.8, 30.0, 0.0, 0.0]])
    with pytest.warns(casing.UnitWarning, match=re.escape("poses[..., 0] (z)")):
        casing.best_l5(GEO, [[800.0, 0.0, 0.0, 0.0]])


def test_the_samples_and_objective_reach_the_search():
    # A 2-sample search (the ends of the stroke, then the refinement) and the
    # default 33 samples agree on a smooth objective at the neutral pose, but
    # the objective named is the one maximised: margin and isotropy differ.
    pose = np.array([0.8, 0.05, -0.03, 0.1])
    margin = casing.best_l5(GEO, pose, "margin")
    iso = casing.best_l5(GEO, pose, "rot.isotropy")
    assert margin.l5 != iso.l5
    assert GEO.l5 is not None and GEO.l5.stroke[0] <= margin.l5 <= GEO.l5.stroke[1]
    # The margin: the nearest of the five lengths to a limit, at its best l5
    # (the legs by the NumPy reference).
    assert GEO.l5 is not None and margin.reachable
    legs = ref.inverse_kinematics_l5(
        GEO.base, GEO.platform, GEO.l5.anchor, GEO.l5.direction, pose, float(margin.l5)
    )
    lengths = np.append(legs, margin.l5)
    lows = np.append(GEO.stroke[:, 0], GEO.l5.stroke[0])
    highs = np.append(GEO.stroke[:, 1], GEO.l5.stroke[1])
    want = np.min(np.minimum(lengths - lows, highs - lengths))
    assert margin.objective == pytest.approx(want, rel=1e-9) and want > 0
    with pytest.raises(ValueError, match="samples must be at least 2"):
        casing.best_l5(GEO, pose, samples=1)
    assert casing.best_l5(GEO, pose, "margin", samples=2).reachable
