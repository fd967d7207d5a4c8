"""Two lazy grids or reductions computed together keep their own values.

Dask names each task by its key, and tasks of one key are one task: a
block function given a fixed ``name=`` made every grid's blocks the same
keys, so two grids of different machines computed in one ``dask.compute``
(or one persisted on a cluster while another is computed) got one grid's
values for both. Found in the fifth mutation-testing pass
(docs/testing.md): the mutant dropping the name of a block was better
than the code. The keys now carry a hash of their inputs (``token=``).
"""

from __future__ import annotations

import dask
import numpy as np
import pytest
from helpers import one_singular_pose
from reference import design as design_ref

import casing
import casing.dask as cd

DEG = np.pi / 180
HEX_AXES = {"x": [-0.05, 0.04], "y": 0.02, "z": [1.1, 1.3], "roll": 0.0, "pitch": 0.03, "yaw": 0.1}


def bits(a):
    a = np.asarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


def hexapods() -> tuple[casing.Mechanism, casing.Mechanism]:
    return tuple(  # type: ignore[return-value]
        casing.machines.stewart_radial(r, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15)
        for r in (1.0, 1.2)
    )


def two_geometries():
    geo, axes = one_singular_pose()
    return (casing.Geometry.default().without_l5(), geo), axes


def test_two_mechanism_grids_computed_together_are_each_their_own():
    machines = hexapods()
    lazy = [cd.manipulability_grid(m, chunks={"z": 1}, **HEX_AXES) for m in machines]
    computed = dask.compute(*lazy)
    for m, ds in zip(machines, computed, strict=True):
        want = casing.manipulability_grid(m, **HEX_AXES).to_xarray()
        for name in ("lengths", "reachable", "trans_volume", "rot_index"):
            np.testing.assert_array_equal(bits(ds[name]), bits(want[name]), err_msg=name)
    assert not np.array_equal(computed[0]["lengths"], computed[1]["lengths"])


def test_two_oscillator_grids_computed_together_are_each_their_own():
    geos, axes = two_geometries()
    lazy = [cd.manipulability_grid(g, chunks={"yaw": 2}, **axes) for g in geos]
    computed = dask.compute(*lazy)
    for g, ds in zip(geos, computed, strict=True):
        want = casing.manipulability_grid(g, **axes).to_xarray()
        for name in ("lengths", "reachable", "singular", "trans_volume", "rot_index"):
            np.testing.assert_array_equal(bits(ds[name]), bits(want[name]), err_msg=name)


@pytest.mark.parametrize("part", ["trans", "rot"])
def test_two_lazy_gcis_computed_together_are_each_their_own(part):
    # Against the NumPy reference of each design over its full grid.
    geos, axes = two_geometries()
    lazy = [cd.manipulability_grid(g, chunks={"yaw": 2}, **axes) for g in geos]
    values = dask.compute(*(cd.gci(ds, part) for ds in lazy))
    for g, value in zip(geos, values, strict=True):
        want = design_ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, axes)
        assert float(value) == pytest.approx(want[f"{part}.gci"], rel=1e-12)
    assert float(values[0]) != pytest.approx(float(values[1]), rel=1e-6)


def test_the_reductions_of_an_in_memory_dataset_are_the_references():
    # dask.reductions._stats mutant 19 (the in-memory path reduced without
    # the isotropies): a Dataset of NumPy arrays, not dask ones.
    geo, axes = one_singular_pose()
    ds = casing.manipulability_grid(geo, **axes).to_xarray()
    want = design_ref.grid_reductions(geo.base, geo.platform, geo.stroke, geo.max_rate, axes)
    assert float(cd.reachable_fraction(ds)) == pytest.approx(117 / 135, rel=1e-15)
    for part in ("trans", "rot"):
        assert float(cd.gci(ds, part)) == pytest.approx(want[f"{part}.gci"], rel=1e-12)
        assert float(cd.worst_isotropy(ds, part)) == pytest.approx(
            want[f"{part}.worst_isotropy"], rel=1e-12
        )
