"""Tests for the survivors of the fifth mutation-testing pass
(docs/testing.md, "Fifth pass"): each pins a behaviour that a one-line
mutant changed without any test of the module's selection noticing. The
expected values come from the NumPy references (tests/reference/), from
the documentation, or are messages written out whole."""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers import one_singular_pose
from reference import design as design_ref
from reference import oscillator as ref

import casing

DEG = np.pi / 180


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15
    )


HEX_AXES = {"x": [-0.05, 0.04], "y": 0.02, "z": [1.1, 1.3], "roll": 0.0, "pitch": 0.03, "yaw": 0.1}


# ------------------------------------------------------------------ grid.py


def _reference_grid(geo: casing.Geometry, axes: dict[str, np.ndarray]) -> dict:
    z, roll, pitch, yaw = (axes[k] for k in ("z", "roll", "pitch", "yaw"))
    return ref.manipulability_grid(
        geo.base, geo.platform, geo.stroke, geo.max_rate, z, roll, pitch, yaw
    )


def test_a_grid_summary_per_z_value_is_the_reference_of_each_z_slice():
    # ManipulabilityGrid.summary mutants 1 (by_z on by default) and 74 (the
    # per-z reductions taken along roll, axis 1): the grid of exactly one
    # reachable singular pose, reduced per z by the NumPy reference.
    geo, axes = one_singular_pose()
    g = casing.manipulability_grid(geo, **axes)
    assert g.summary().by_z is None
    by_z = g.summary(by_z=True).by_z
    assert by_z is not None and by_z.shape == (3, len(design_ref.NAMES))
    m = _reference_grid(geo, axes)
    for iz in range(3):
        parts = {p: {k: np.asarray(v)[iz] for k, v in m[p].items()} for p in ("trans", "rot")}
        want = design_ref.reductions(m["reachable"][iz], m["singular"][iz], parts)
        np.testing.assert_allclose(
            by_z[iz], [want[n] for n in design_ref.NAMES], rtol=1e-12, atol=1e-15, err_msg=iz
        )


def test_a_capability_grid_keeps_the_singular_flags_asked_for():
    # grid._with_capability mutant 161 (the singular flags asked for dropped):
    # one singular pose, at index (0, 1, 1, 2), as the reference says.
    geo, axes = one_singular_pose()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    loaded = casing.Geometry(
        geo.base, geo.platform, geo.stroke, geo.max_rate, max_force=c.max_force
    )
    g = casing.manipulability_grid(loaded, fields=["singular", "reachable", "push"], **axes)
    m = _reference_grid(geo, axes)
    assert g.singular is not None and g.reachable is not None
    np.testing.assert_array_equal(g.singular, m["singular"])
    np.testing.assert_array_equal(np.argwhere(g.singular), [[0, 1, 1, 2]])
    np.testing.assert_array_equal(g.reachable, m["reachable"])


def test_a_grid_dataset_names_its_actuators():
    # ManipulabilityGrid.to_xarray mutant 262 (the actuator coordinate stored
    # under another name).
    pytest.importorskip("xarray")
    geo, axes = one_singular_pose()
    ds = casing.manipulability_grid(geo, **axes).to_xarray()
    assert ds["lengths"].dims == ("z", "roll", "pitch", "yaw", "actuator")
    assert list(ds.coords["actuator"].values) == ["l1", "l2", "l3", "l4"]


@pytest.mark.parametrize("name", ["l5", "samples", "chunk", "progress", "ranges"])
def test_an_oscillator_only_argument_of_a_mechanism_grid_is_named(name):
    # manipulability_grid mutants 13 and 19 (the names "l5", "progress" of the
    # check made "L5", "PROGRESS": the message then names another argument).
    value = {"l5": 0.3, "samples": 5, "chunk": 4, "progress": True, "ranges": ((0, 1, 0, 1),) * 2}
    with pytest.raises(ValueError, match=f"^{name}: only for a casing.Geometry, not a Mechanism$"):
        casing.manipulability_grid(hexapod(), **{name: value[name]}, **HEX_AXES)


def test_a_mechanism_grid_refuses_an_oscillator_grid_as_out():
    # manipulability_grid mutant 57 (the message upper-cased).
    geo, axes = one_singular_pose()
    osc = casing.manipulability_grid(geo, **axes)
    want = "out: a Mechanism's grid takes a MechanismGrid or a mapping of arrays"
    with pytest.raises(TypeError, match=f"^{re.escape(want)}$"):
        casing.manipulability_grid(hexapod(), out=osc, **HEX_AXES)


def test_an_incomplete_out_of_a_mechanism_grid_is_named_the_grids():
    # grid._mechanism_grid mutant 14 (the "the grid" of the message made None).
    m = hexapod()
    full = casing.manipulability_grid(m, **HEX_AXES).buffers()
    out = {k: np.empty_like(v) for k, v in full.items() if k != "lengths"}
    want = "out must hold every field of the grid; missing ['lengths']"
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        casing.manipulability_grid(m, out=out, **HEX_AXES)


def test_a_yaw_past_a_full_turn_warns_naming_yaw():
    # grid.workspace_axes mutant 33 (the name "yaw" of the unit check made
    # "YAW"): 400 degrees given as radians is past a full turn (2π rad).
    geo, axes = one_singular_pose()
    with pytest.warns(casing.UnitWarning, match=r"^yaw reaches 400 rad \(2.292e\+04 degrees\)"):
        casing.manipulability_grid(geo, z=axes["z"], roll=0.0, pitch=0.0, yaw=[0.0, 400.0])


# ------------------------------------------------------------------ dask/


def test_an_empty_axis_of_a_lazy_grid_is_refused_by_name():
    # Found while checking dask.reductions._summary_blocks mutant 72: an axis
    # without values made a ZeroDivisionError in the block sizes.
    cd = pytest.importorskip("casing.dask")
    geo = casing.Geometry.default()
    want = "yaw: the lazy grid needs at least one value on each axis, got none"
    for chunks in (None, {"z": 1}):
        with pytest.raises(ValueError, match=f"^{want}$"):
            cd.manipulability_grid(geo, z=[0.6, 0.8], roll=0.0, pitch=0.0, yaw=[], chunks=chunks)


def test_the_lazy_summary_of_a_grid_without_poses_is_nan():
    # dask.reductions._summary_blocks mutant 72 (the block sizes of a z slice
    # without poses given one entry, not none): an in-memory grid with an
    # empty yaw axis has 0 poses, and every reduction of an empty set is NaN.
    cd = pytest.importorskip("casing.dask")
    g = casing.manipulability_grid(
        casing.Geometry.default(), z=[0.6, 0.8], roll=0.0, pitch=0.0, yaw=np.array([])
    )
    s = cd.summary(g.to_xarray())
    assert (s.poses, s.reachable_count, s.reachable_singular_count) == (0, 0, 0)
    assert sorted(s.reductions) == sorted(design_ref.NAMES)
    assert all(np.isnan(v) for v in s.reductions.values())


@pytest.mark.parametrize("name", ["l5", "samples", "objective"])
def test_an_oscillator_only_argument_of_a_lazy_mechanism_grid_is_named(name):
    # dask.grid.manipulability_grid mutant 10 (the name "l5" of the check
    # made "L5").
    cd = pytest.importorskip("casing.dask")
    value = {"l5": 0.3, "samples": 5, "objective": "rot.isotropy"}[name]
    with pytest.raises(ValueError, match=f"^{name}: only for a casing.Geometry, not a Mechanism$"):
        cd.manipulability_grid(hexapod(), **{name: value}, **HEX_AXES)


@pytest.mark.parametrize("size", [2.5, True, 0, "2"])
def test_a_block_size_that_is_not_a_positive_int_is_refused(size):
    # dask.chunks.chunk_sizes mutant 29 (`or` made `and` in the type check: a
    # float or a bool block size accepted).
    cd = pytest.importorskip("casing.dask")
    want = f"chunks['z'] must be a positive int, got {size!r}"
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        cd.manipulability_grid(
            casing.Geometry.default(),
            z=[0.6, 0.8],
            roll=0.0,
            pitch=0.0,
            yaw=0.0,
            chunks={"z": size},
        )
