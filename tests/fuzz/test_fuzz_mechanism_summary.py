"""Fuzz: ``MechanismGrid.summary`` with hostile options, on small grids of
a hexapod and a 3-RPS. An accepted call gives every reduction (and per z
rows of the documented shape); anything else is a ValueError or TypeError."""

from __future__ import annotations

import numpy as np
from hostile import examples, exercise, python_values, weighted
from hypothesis import given, settings
from hypothesis import strategies as st

import casing

HEXAPOD = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
GRIDS = [
    casing.manipulability_grid(
        HEXAPOD, x=[0, 0.1], y=0.0, z=[0.9, 1.2, 1.5], roll=0.0, pitch=[0, 0.1], yaw=0.0
    ),
    casing.manipulability_grid(TRIPOD, z=[0.6, 0.9], roll=[-0.2, 0.3], pitch=0.1),
]


@settings(max_examples=examples(30))
@given(
    st.sampled_from(GRIDS),
    weighted((4, st.booleans()), (1, python_values)),
    weighted((4, st.sampled_from([None, 1, 2])), (1, python_values)),
)
def test_mechanism_grid_summary(grid, by_z, threads):
    got = exercise("mechanism grid summary", lambda: grid.summary(by_z=by_z, threads=threads))
    if got is not None:
        assert set(casing.REDUCTIONS) <= set(got.reductions)
        if got.by_z is not None:
            assert got.by_z.shape == (len(grid.axes["z"]), len(casing.REDUCTIONS))
        assert 0.0 <= got["reachable_fraction"] <= 1.0
        assert np.isfinite(got["trans.gci"]) or got.reachable_count == 0
