"""``casing.dask.mechanism.manipulability_grid`` called directly, with its
defaults: bitwise the in-memory grid with the same defaults, as documented
(found by mutation testing, docs/testing.md; the values against the NumPy
reference are test_dask_mechanism.py's)."""

from __future__ import annotations

import numpy as np
import pytest

import casing

cdm = pytest.importorskip("casing.dask.mechanism")


def test_the_defaults_are_the_in_memory_grids():
    m = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    axes = {"z": np.linspace(0.6, 1.2, 4), "roll": [-0.2, 0.1], "pitch": [0.0, 0.3]}
    lazy = cdm.manipulability_grid(m, chunks={"z": 2}, **axes).compute()
    want = casing.manipulability_grid(m, **axes).to_xarray()
    assert sorted(lazy.data_vars) == sorted(want.data_vars)
    for name, var in want.data_vars.items():
        np.testing.assert_array_equal(lazy[name].values, var.values, err_msg=name)
