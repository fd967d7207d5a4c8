"""casing.plot: figures as a library (grid maps, stroke limits, ellipsoids)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import casing
from casing.plot import fitted_limits, grid_map, plot_ellipsoid, stroke_map

GEO = casing.Geometry.default()


@pytest.fixture(scope="module")
def grid():
    return casing.manipulability_grid(
        GEO,
        z=np.linspace(0.6, 1.0, 5),
        roll=np.deg2rad(np.linspace(-10, 10, 7)),
        pitch=np.deg2rad(np.linspace(-10, 10, 5)),
        yaw=np.deg2rad(np.linspace(-15, 15, 9)),
    )


def test_import_casing_plot_needs_no_matplotlib():
    code = "import sys, casing, casing.plot; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_map_values_are_the_grid_slice(grid):
    m = grid_map(grid, "rot.index", x="yaw", y="roll")
    iz, ip = 2, 2  # z = 0.8, pitch = 0: the neutral slice
    np.testing.assert_array_equal(m.values, grid.rot.index[iz, :, ip, :])
    assert m.held == {"z": 0.8, "pitch": 0.0}
    assert m.figure is m.axes.figure and m.colorbar is not None


def test_any_two_axes_at_chosen_values_and_transposed(grid):
    m = grid_map(grid, "trans.volume", x="pitch", y="z", at={"roll": 0.1, "yaw": -0.2})
    ir = int(np.argmin(np.abs(grid.roll - 0.1)))
    iy = int(np.argmin(np.abs(grid.yaw + 0.2)))
    np.testing.assert_array_equal(m.values, grid.trans.volume[:, ir, :, iy])
    # x before y in the grid's order: rows along y all the same
    m2 = grid_map(grid, "trans.volume", x="z", y="pitch", at={"roll": 0.1, "yaw": -0.2})
    np.testing.assert_array_equal(m2.values, m.values.T)


def test_dataset_gives_the_same_map(grid):
    a = grid_map(grid, "rot.isotropy", x="yaw", y="pitch")
    b = grid_map(grid.to_xarray(), "rot_isotropy", x="yaw", y="pitch")
    np.testing.assert_array_equal(a.values, b.values)
    assert (a.unreachable, a.singular) == (b.unreachable, b.singular)


def test_colour_scale_options(grid):
    full = grid.rot.index
    g = grid_map(grid, "rot.index", scale="grid")
    assert g.mesh.get_clim() == (np.nanmin(full), np.nanmax(full))
    s = grid_map(grid, "rot.index", scale="slice")
    assert s.mesh.get_clim() == (np.nanmin(s.values), np.nanmax(s.values))
    assert s.mesh.get_clim() != g.mesh.get_clim()
    f = grid_map(grid, "rot.index", scale=(0.1, 0.2))
    assert f.mesh.get_clim() == (0.1, 0.2)
    with pytest.raises(ValueError, match="scale must be"):
        grid_map(grid, "rot.index", scale=(0.2, 0.1))


def test_contours_are_drawn_on_request(grid):
    from matplotlib.contour import ContourSet

    plain = grid_map(grid, "rot.index")
    with_lines = grid_map(grid, "rot.index", contours=4)
    assert not any(isinstance(c, ContourSet) for c in plain.axes.get_children())
    assert any(isinstance(c, ContourSet) for c in with_lines.axes.get_children())


def test_draws_on_a_given_axes(grid):
    from matplotlib.figure import Figure

    fig = Figure()
    ax1, ax2 = fig.subplots(1, 2)
    m = grid_map(grid, "rot.index", ax=ax2)
    assert m.axes is ax2 and m.figure is fig
    assert len(ax1.collections) == 0 and len(ax2.collections) > 0


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"field": "nope"}, "not a scalar field"),
        ({"field": "lengths"}, "not a scalar field"),
        ({"x": "yaw", "y": "yaw"}, "two different axes"),
        ({"x": "l5"}, "not an axis"),
        ({"at": {"tilt": 0.0}}, "not an axis"),
    ],
)
def test_bad_arguments(grid, kw, match):
    with pytest.raises(ValueError, match=match):
        grid_map(grid, **kw)


def test_stroke_map_colours_the_binding_actuator(grid):
    m = stroke_map(grid, y="pitch")
    limits = grid.stroke_limits()
    np.testing.assert_array_equal(m.values, limits.binding[2, 3, :, :])
    ticks = [t.get_text() for t in m.colorbar.ax.get_yticklabels()]
    assert ticks == list(GEO.names)


def test_ellipsoid_plot_fits_its_axes():
    e = casing.ellipsoid(GEO, [0.7, 0.1, -0.05, 0.2], "rot")
    p = e.plot()
    box = np.sqrt(((e.directions * e.semi_axes) ** 2).sum(axis=1))
    # the axes hold the ellipsoid, with a small margin, along every coordinate
    for lim, half in zip(
        (p.axes.get_xlim(), p.axes.get_ylim(), p.axes.get_zlim()), box, strict=True
    ):
        assert lim[1] == pytest.approx(-lim[0])
        assert half <= lim[1] <= 1.1 * half
    assert "rad/s" in p.axes.get_xlabel()
    # the surface reaches the limits: it is not small in empty axes
    x, y, z = e.surface(64)
    assert np.abs(x).max() >= 0.95 * box[0]


def test_shared_limits_hold_every_ellipsoid():
    es = [casing.ellipsoid(GEO, p) for p in ([0.8, 0, 0, 0], [0.6, 0.1, 0.1, 0.2])]
    lim = fitted_limits(es)
    for e in es:
        p = plot_ellipsoid(e, limits=lim)
        np.testing.assert_array_equal(p.limits, lim)
        box = np.sqrt(((e.directions * e.semi_axes) ** 2).sum(axis=1))
        assert np.all(box <= lim)


def test_singular_ellipsoid_draws_no_surface():
    import dataclasses

    e = casing.ellipsoid(GEO, [0.8, 0, 0, 0])
    nan = dataclasses.replace(e, semi_axes=np.full(3, np.nan), singular=True)
    p = nan.plot()
    assert "singular" in p.axes.get_title()
    assert np.array_equal(p.limits, np.ones(3))


def test_a_batch_of_ellipsoids_is_plotted_one_at_a_time():
    batch = casing.ellipsoid(GEO, np.array([[0.8, 0, 0, 0], [0.7, 0.1, 0, 0]]))
    with pytest.raises(ValueError, match="one ellipsoid"):
        plot_ellipsoid(batch)
    with pytest.raises(ValueError, match="one ellipsoid"):
        fitted_limits([batch])
    assert batch[1].plot().axes is not None
