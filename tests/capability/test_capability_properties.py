"""Hypothesis: capability and load factor equal the linear programmes for
any force limits, pose and direction of the workspace."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import capability as cref

import casing

limits = st.lists(st.floats(1e4, 5e6), min_size=8, max_size=8).map(lambda v: np.reshape(v, (4, 2)))
poses = st.tuples(
    st.floats(0.6, 1.0), st.floats(-0.17, 0.17), st.floats(-0.17, 0.17), st.floats(-0.26, 0.26)
).map(np.array)
vectors = (
    st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)
    .map(np.array)
    .filter(lambda v: np.abs(v).max() > 1e-3)
)


@settings(max_examples=25)
@given(limits, poses, vectors)
def test_capability_and_load_factor_are_the_programmes(force, pose, d):
    g = casing.Geometry.default()
    geo = casing.Geometry(*g.arrays(), max_force=force)
    a, _ = cref.force_map(geo.base, geo.platform, pose)
    got = casing.force_capability(geo, pose, d)
    want, _ = cref.lp_capability(a, force[:, 0], force[:, 1], d)
    assert got.capability == pytest.approx(want, rel=1e-7)
    w = 1e5 * d
    lf = casing.load_factor(geo, pose, w)
    factor, _ = cref.lp_load_factor(a, force[:, 0], force[:, 1], w)
    assert lf.factor == pytest.approx(factor, rel=1e-7)
    # a load along d at the capability takes exactly every bit of the binding limit
    assert casing.load_factor(geo, pose, got.capability * d).factor == pytest.approx(1.0, rel=1e-12)
