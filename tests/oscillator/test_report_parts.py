"""The pieces of ``casing report``: flags, progress bar, slices, summary, figures."""

from __future__ import annotations

import dataclasses
import io

import numpy as np
import pytest

import casing
from casing.cli.argv import attach_negative_values
from casing.report.files import MAPS
from casing.report.progress import ProgressBar
from casing.report.slices import choose_slices, nearest
from casing.report.summary import extreme, gci
from casing.report.workspace import AxisSpec, Workspace, parse_axis

# ------------------------------------------------------------------ workspace flags


def test_default_workspace_is_casing_default_axes():
    axes = Workspace.default().axes()
    for name, values in casing.default_axes().items():
        assert np.array_equal(axes[name], values), name


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("-10:10:41", "deg", AxisSpec(-10.0, 10.0, 41, "deg")),
        ("0", "deg", AxisSpec(0.0, 0.0, 1, "deg")),
        ("0.8", "m", AxisSpec(0.8, 0.8, 1, "m")),
        ("1:1:1", "m", AxisSpec(1.0, 1.0, 1, "m")),
        ("10:-10:3", "deg", AxisSpec(10.0, -10.0, 3, "deg")),
        (" 1e-1 : 2 : 2 ", "m", AxisSpec(0.1, 2.0, 2, "m")),
    ],
)
def test_parse_axis(text, unit, expected):
    assert parse_axis(text, unit) == expected


def test_axis_values_are_si():
    assert np.array_equal(parse_axis("-10:10:5", "deg").values(), np.deg2rad([-10, -5, 0, 5, 10]))
    assert np.array_equal(parse_axis("0.6:1.0:3", "m").values(), np.linspace(0.6, 1.0, 3))
    assert parse_axis("5", "deg").values().shape == (1,)


@pytest.mark.parametrize("text", ["", "1:2", "1:2:3:4", "x", "1:2:0", "1:2:-3", "1:inf:3", "1:2:1"])
def test_parse_axis_rejects(text):
    with pytest.raises(ValueError):
        parse_axis(text, "deg")


def test_workspace_flags_read_back():
    ws = Workspace.parse(z="0.65:0.95:7", roll="-3.5:2:4", pitch="0", yaw="-15:15:31")
    again = Workspace.parse(**dict(f.removeprefix("--").split("=") for f in ws.flags().split()))
    assert again == ws
    assert ws.shape == (7, 4, 1, 31)


def test_attach_negative_values():
    argv = ["report", "--roll", "-10:10:41", "--yaw=-5", "--pitch", "-.5", "-q", "--z", "0.8"]
    assert attach_negative_values(argv) == [
        "report",
        "--roll=-10:10:41",
        "--yaw=-5",
        "--pitch=-.5",
        "-q",
        "--z",
        "0.8",
    ]
    assert attach_negative_values(["--", "-1:2:3"]) == ["--", "-1:2:3"]


# ------------------------------------------------------------------ progress bar


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_progress_bar_is_silent_for_a_fast_grid():
    stream, clock = io.StringIO(), Clock()
    bar = ProgressBar(stream, clock=clock, redraw=True)
    clock.t = 0.2
    bar(500_000, 1_000_000)  # projected 0.4 s
    clock.t = 0.4
    bar(1_000_000, 1_000_000)
    bar.close()
    assert stream.getvalue() == ""


def test_progress_bar_shows_for_a_slow_grid():
    stream, clock = io.StringIO(), Clock()
    bar = ProgressBar(stream, label="grid", width=10, clock=clock, redraw=True)
    clock.t = 0.5
    bar(1_000_000, 4_000_000)  # projected 2 s: shown at once
    assert stream.getvalue() == "\rgrid [##........]  25% 1,000,000/4,000,000 poses 0.5 s"
    clock.t = 2.0
    bar(4_000_000, 4_000_000)
    bar.close()  # already closed by the last call
    lines = stream.getvalue().split("\r")
    assert lines[-1] == "grid [##########] 100% 4,000,000/4,000,000 poses 2.0 s\n"


def test_progress_bar_writes_one_line_off_a_terminal():
    stream, clock = io.StringIO(), Clock()
    bar = ProgressBar(stream, width=4, clock=clock)  # StringIO is not a tty
    for k in range(1, 5):
        clock.t = 0.6 * k
        bar(k, 4)
    assert stream.getvalue() == "grid [####] 100% 4/4 poses 2.4 s\n"


def test_progress_bar_close_ends_an_interrupted_line():
    stream, clock = io.StringIO(), Clock()
    bar = ProgressBar(stream, width=4, clock=clock, redraw=True)
    clock.t = 3.0
    bar(1, 4)
    bar.close()
    bar.close()
    assert stream.getvalue().endswith("1/4 poses 3.0 s\n")
    assert stream.getvalue().count("\n") == 1


# ------------------------------------------------------------------ slices and summary


def test_nearest_takes_the_first_on_a_tie():
    assert nearest(np.array([-1.0, 1.0]), 0.0) == 0
    assert nearest(np.array([1.0, -1.0]), 0.0) == 0
    assert nearest(np.array([0.5, 0.7, 0.9]), 0.8) in (1, 2)
    assert nearest(np.array([0.6, 0.8, 1.0]), 0.8) == 1


@pytest.fixture(scope="module")
def small():
    d = np.deg2rad
    return casing.manipulability_grid(
        casing.Geometry.default(),
        z=[0.6, 0.8],
        roll=d(np.linspace(-10, 10, 5)),
        pitch=d(np.linspace(-10, 10, 3)),
        yaw=d(np.linspace(-15, 15, 7)),
    )


def test_choose_slices_on_the_grid(small):
    s = choose_slices(small)
    assert s.neutral == (0, 2, 1, 3)  # the middle of each axis; z 0.6 and 0.8 tie: the first
    assert s.notes == ()
    s = choose_slices(small, at={"z": 0.8})
    assert s.neutral == (1, 2, 1, 3) and s.notes == ()


def _with_singular(grid, mask):
    """A copy of ``grid`` with the poses of ``mask`` marked singular (NaN measures)."""
    parts = {}
    for name in ("trans", "rot"):
        pg = getattr(grid, name)
        fields = {}
        for f in ("index", "isotropy", "volume"):
            a = getattr(pg, f).copy()
            a[mask] = np.nan
            fields[f] = a
        parts[name] = dataclasses.replace(pg, **fields)
    return dataclasses.replace(grid, singular=grid.singular | mask, **parts)


def test_extremes_skip_nan_and_take_the_first_tie(small):
    m = small.rot.index.copy()
    m[:] = 0.5
    m[0, 0, 0, 0] = np.nan
    m[1, 2, 0, 4] = 0.5
    m[0, 1, 0, 0] = 0.1
    m[1, 4, 2, 6] = 0.1
    g = dataclasses.replace(small, rot=dataclasses.replace(small.rot, index=m))
    assert extreme(g, "rot", "max") == (0, 0, 0, 1)
    assert extreme(g, "rot", "min") == (0, 1, 0, 0)
    m[:] = np.nan
    assert extreme(g, "rot", "max") is None


def test_gci_counts_reachable_singular_poses_as_zero(small):
    mask = np.zeros(small.shape, dtype=bool)
    reachable = np.argwhere(small.reachable)
    mask[tuple(reachable[0])] = True
    g = _with_singular(small, mask)
    iso = small.trans.isotropy[small.reachable]
    expected = (iso.sum() - iso[0]) / iso.size
    assert gci(g, "trans") == pytest.approx(expected)


# ------------------------------------------------------------------ figures


def test_map_with_singular_and_unreachable_cells(tmp_path, small):
    from casing.plot.maps import cell_edges
    from casing.report.maps import plot_map

    mask = np.zeros(small.shape, dtype=bool)
    mask[1, 1:3, 1, 2:5] = True
    g = _with_singular(small, mask)
    unreachable = dataclasses.replace(g, reachable=g.reachable.copy())
    unreachable.reachable[1, 0, :, :] = False
    for spec in MAPS:
        path = tmp_path / spec.file
        plot_map(unreachable, spec, choose_slices(unreachable), path)
        assert path.stat().st_size > 1000
    assert np.allclose(cell_edges(np.array([0.0, 1.0, 3.0])), [-0.5, 0.5, 2.0, 4.0])
    assert np.allclose(cell_edges(np.array([2.0])), [1.5, 2.5])


def test_ellipsoids_with_missing_and_singular_poses(tmp_path, monkeypatch):
    import casing.report.ellipsoids as ell

    geo = casing.Geometry.default()
    real = ell.ellipsoid

    def fake(geometry, pose, part, constraint):
        e = real(geometry, pose, part, constraint)
        if pose[0] > 0.85:  # pretend this one is singular
            nan = np.full(3, np.nan)
            return dataclasses.replace(e, semi_axes=nan, directions=np.full((3, 3), np.nan),
                                       singular=True)  # fmt: skip
        return e

    monkeypatch.setattr(ell, "ellipsoid", fake)
    panels = [
        ell.Panel("neutral pose", np.array(casing.NEUTRAL_POSE), 0.3),
        ell.Panel("best", np.array([0.9, 0.0, 0.0, 0.0]), None),
        ell.Panel("worst", None, None),
    ]
    path = tmp_path / "e.png"
    ell.plot_ellipsoids(geo, "rot", panels, path)
    assert path.read_bytes()[:4] == b"\x89PNG"
