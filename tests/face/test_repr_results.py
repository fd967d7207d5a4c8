"""The study results, the arm and a map: short reprs (never their arrays),
a Jupyter ``_repr_html_``; a simulation as labelled data."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.design import Family, design_sweep, optimize_geometry
from casing.parallel_drive import ParallelDriveArm

GEO = casing.Geometry.default()
AXES = {"z": [0.7, 0.9], "roll": np.deg2rad([-5, 5]), "pitch": 0.0, "yaw": np.deg2rad([-5, 5])}


@pytest.fixture(scope="module")
def sweep():
    family = Family(GEO, ["E.x", "E.z"])
    x = np.linspace(1.3, 1.8, 40)  # more designs than a repr shows
    return design_sweep(family, np.c_[x, np.full(40, 0.3)], **AXES)


@pytest.fixture(scope="module")
def optimum():
    pytest.importorskip("scipy")
    family = Family(GEO, ["E.x"])
    return optimize_geometry(family, [(1.3, 1.8)], seed=0, popsize=3, maxiter=2, **AXES)


def check(obj, title):
    text = repr(obj)
    assert text.startswith(f"<{title}"), text
    assert "array(" not in text and "\n       " not in text, text
    assert len(text) < 2500
    html = obj._repr_html_()
    assert html.startswith("<div>") and "<table>" in html and title in html
    return text


def test_grid_summary(sweep):
    grid = casing.manipulability_grid(GEO, **AXES)
    summary = grid.summary()
    text = check(summary, "GridSummary")
    assert f"{summary['rot.gci']:.4g}" in text
    assert "m/s" in text and "rad/s" in text


def test_design_sweep(sweep):
    text = check(sweep, "DesignSweep")
    assert "40 designs" in text and "E.x" in text
    gci = sweep["rot.gci"]
    line = next(x for x in text.splitlines() if x.strip().startswith("rot.gci"))
    assert f"[{np.nanmin(gci):.4g}, {np.nanmax(gci):.4g}]" in line


def test_optimum(optimum):
    text = check(optimum, "Optimum")
    assert f"{optimum.objective:.4g}" in text and "feasible" in text


def test_arm_html():
    arm = ParallelDriveArm.realisable()
    html = arm._repr_html_()
    assert html.startswith("<div>") and "ParallelDriveArm" in html
    assert html.count("<tr>") == 1 + len(arm.m)  # header and one row per link
    assert "11.5" in html  # link 2's I_t1 (kg·m²)


def test_map_plot_repr_does_not_print_values():
    pytest.importorskip("matplotlib")
    from casing.plot import grid_map

    grid = casing.manipulability_grid(GEO, z=0.8, roll=np.deg2rad(np.linspace(-10, 10, 21)))
    plot = grid_map(grid)
    text = repr(plot)
    assert text.startswith("<MapPlot") and "array(" not in text and len(text) < 600
    assert "(21, 31)" in text


def test_simulation_to_xarray():
    xr = pytest.importorskip("xarray")
    arm = ParallelDriveArm.realisable()
    t = np.linspace(0.0, 0.1, 11)
    q = np.zeros((2, 11, 3))
    sim = arm.simulate(t, q, q, q, kp=100.0, kd=20.0, dt=0.01)
    ds = sim.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert ds["q"].dims == ("trajectory", "t", "joint")
    assert ds["failed"].dims == ("trajectory",)
    np.testing.assert_array_equal(ds["q"].values, sim.q)
    np.testing.assert_array_equal(ds["tau"].values, sim.tau)
    np.testing.assert_array_equal(ds["failed"].values, sim.failed)
    np.testing.assert_array_equal(ds["t"].values, t)
    assert ds["q"].attrs["units"] == "rad" and ds["tau"].attrs["units"] == "N m"
    assert ds.attrs["controller"] == sim.controller and ds.attrs["dt"] == sim.dt


def test_design_and_grid_datasets_spell_units_alike(sweep):
    pytest.importorskip("xarray")
    design = sweep.to_xarray()
    grid = casing.manipulability_grid(GEO, **AXES).to_xarray()
    for part in ("trans", "rot"):
        assert design[f"{part}_mean_volume"].attrs["units"] == grid[f"{part}_volume"].attrs["units"]
        sigma = grid[f"{part}_singular_values"].attrs["units"]
        assert design[f"{part}_min_sigma3"].attrs["units"] == sigma
    assert design["trans_mean_volume"].attrs["units"] == "m3/s3"
