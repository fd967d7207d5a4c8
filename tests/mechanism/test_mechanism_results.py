"""The results of any machine keep their reprs, units and labels: the
task's coordinates and units in to_xarray(), maps over any two task axes."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.plot import grid_map

pytest.importorskip("matplotlib")
xr = pytest.importorskip("xarray")


def hexapod_grid() -> casing.mechanism.MechanismGrid:
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    return casing.manipulability_grid(
        m,
        x=np.linspace(-0.2, 0.2, 5),
        y=[-0.1, 0.0, 0.1],
        z=[1.0, 1.2, 1.4],
        roll=[-0.1, 0.0, 0.1],
        pitch=0.0,
        yaw=[-0.1, 0.0, 0.2],
    )


def test_to_xarray_names_and_units_the_task():
    g = hexapod_grid()
    ds = g.to_xarray()
    assert tuple(ds.rot_index.dims) == ("x", "y", "z", "roll", "pitch", "yaw")
    assert [ds[c].attrs["units"] for c in ("x", "y", "z", "roll", "pitch", "yaw")] == [
        "m",
        "m",
        "m",
        "rad",
        "rad",
        "rad",
    ]
    assert ds.trans_singular_values.attrs["units"] == "m/s"
    assert ds.rot_volume.attrs["units"] == "rad3/s3"
    assert ds.lengths.attrs["units"] == "m"
    assert list(ds.leg.values) == ["l1", "l2", "l3", "l4", "l5", "l6"]
    assert ds.attrs["kind"] == "stewart"
    assert casing.Mechanism.from_toml(ds.attrs["mechanism_toml"]) == g.machine
    np.testing.assert_array_equal(ds.rot_index.values, g.rot.index)
    tri = casing.manipulability_grid(
        casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1),
        z=[0.8, 1.0],
        roll=0.0,
        pitch=[0.0, 0.1],
    )
    assert tuple(tri.to_xarray().trans_index.dims) == ("z", "roll", "pitch")


def test_repr_names_the_axes_with_their_units():
    text = repr(hexapod_grid())
    assert text.startswith("<MechanismGrid x × y × z × roll × pitch × yaw (5, 3, 3, 3, 1, 3)")
    assert "stewart, 6 legs" in text
    assert "yaw                    (3,) float64 [-0.1, 0.2] rad" in text


def test_a_map_over_two_task_axes_is_the_grids_slice():
    g = hexapod_grid()
    p = grid_map(g, "rot.isotropy", x="x", y="y")
    # held: 0 on every axis but z, which is held at its middle
    assert p.held == {"z": 1.2, "roll": 0.0, "pitch": 0.0, "yaw": 0.0}
    want = g.rot.isotropy[:, :, 1, 1, 0, 1].T
    np.testing.assert_array_equal(p.values, want)
    assert p.axes.get_xlabel() == "x (m)" and p.axes.get_ylabel() == "y (m)"
    assert p.unreachable == int((~g.reachable[:, :, 1, 1, 0, 1]).sum())
    q = grid_map(g.to_xarray(), "rot.isotropy", x="yaw", y="roll", at={"z": 1.4, "x": 0.1})
    np.testing.assert_array_equal(q.values, g.rot.isotropy[3, 1, 2, :, 0, :])
    assert q.axes.get_xlabel() == "yaw (°)"


def test_the_stroke_margin_map_of_a_mechanism():
    g = hexapod_grid()
    p = grid_map(g, "stroke_margin", x="x", y="z")
    lengths = g.lengths[:, 1, :, 1, 0, 1, :]
    lo, hi = 0.7, 1.5
    want = np.min(np.minimum(lengths - lo, hi - lengths), axis=-1).T
    np.testing.assert_allclose(p.values, want, rtol=0, atol=1e-15)
    assert (want < 0).any() and (want > 0).any()
    with pytest.raises(ValueError, match="'l5' is not an axis|not an axis of the grid"):
        grid_map(g, "rot.index", x="l5", y="x")
    with pytest.raises(ValueError, match="not a scalar field"):
        grid_map(g, "lengths", x="x", y="y")


def test_the_stroke_map_of_a_mechanism_names_its_legs():
    from casing.plot import stroke_map

    g = hexapod_grid()
    p = stroke_map(g, x="x", y="z")
    lengths = g.lengths[:, 1, :, 1, 0, 1, :]
    margins = np.minimum(lengths - 0.7, 1.5 - lengths)
    np.testing.assert_array_equal(p.values, np.argmin(margins, axis=-1).T)
    assert [t.get_text() for t in p.colorbar.ax.get_yticklabels()] == list(g.machine.names)


def test_the_design_page_says_it_is_the_oscillators():
    pytest.importorskip("bokeh")
    from casing.design import Family, design_sweep
    from casing.plot import explore

    m = hexapod_grid().machine
    sweep = design_sweep(
        Family(m, ["b1.z"]), [[0.0]], x=0.0, y=0.0, z=1.2, roll=0.0, pitch=0.0, yaw=0.0
    )
    with pytest.raises(ValueError, match="oscillator's.*stewart machine"):
        explore(sweep)
