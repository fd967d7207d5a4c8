"""The interactive pages without a browser: the 16-bit packing, the size
bound and budgets, the refusal of a page too large, explore()'s arguments.

The pages in a browser: tests/browser/.
"""

from __future__ import annotations

import dataclasses
import html

import numpy as np
import pytest

import casing
from casing.cli import main
from casing.plot import Explorer, PageTooLarge, explore
from casing.plot.explore_data import NAN_CODE, dequantise, flags, quantise
from casing.plot.explore_view import page_fields
from casing.plot.page import MAX_PAGE_BYTES, SCRIPT_BYTES, page_bytes
from casing.report.workspace import Workspace

pytest.importorskip("bokeh")

SMALL = {
    "z": np.array([0.7, 0.8]),
    "roll": np.deg2rad(np.linspace(-10, 10, 5)),
    "pitch": np.array([0.0]),
    "yaw": np.deg2rad(np.linspace(-15, 15, 7)),
}


@pytest.fixture(scope="module")
def small():
    return casing.manipulability_grid(casing.Geometry.default(), **SMALL)


def test_quantised_values_are_within_half_a_step():
    rng = np.random.default_rng(1)
    x = rng.normal(3.0, 2.0, 10_000)
    x[::17] = np.nan
    q = quantise(x)
    back = dequantise(q)
    assert np.array_equal(np.isnan(back), np.isnan(x))
    finite = ~np.isnan(x)
    half = (np.nanmax(x) - np.nanmin(x)) / 65534 / 2
    assert np.abs(back[finite] - x[finite]).max() <= half * (1 + 1e-9)
    assert (
        q.codes.dtype == np.uint16 and q.codes[finite].max() == 65534 and q.codes[finite].min() == 0
    )
    assert (q.codes[~finite] == NAN_CODE).all()


def test_integers_and_degenerate_fields_are_exact():
    b = np.array([0, 3, -1, 4, 1, 2], dtype=np.int8)
    back = dequantise(quantise(b))
    assert np.array_equal(back[b >= 0], b[b >= 0]) and np.isnan(back[b < 0]).all()
    assert np.array_equal(dequantise(quantise(np.full(4, 2.5))), np.full(4, 2.5))
    assert np.isnan(dequantise(quantise(np.full(3, np.nan)))).all()


def test_flags_pack_reachable_and_singular(small):
    sing = np.zeros(small.shape, bool)
    sing[0, 1, 0, 2] = True
    f = flags(dataclasses.replace(small, singular=sing))
    assert np.array_equal(f & 1, small.reachable.ravel().astype(np.uint8))
    assert np.array_equal((f >> 1) & 1, sing.ravel().astype(np.uint8))


def test_the_bound_holds_for_values_gzip_cannot_shrink():
    # every field noise: the worst case for Bokeh's gzip
    axes = {
        "z": np.linspace(0.6, 1.0, 9),
        "roll": np.deg2rad(np.linspace(-10, 10, 21)),
        "pitch": np.deg2rad(np.linspace(-10, 10, 11)),
        "yaw": np.deg2rad(np.linspace(-15, 15, 25)),
    }
    g = casing.manipulability_grid(casing.Geometry.default(), **axes)
    rng = np.random.default_rng(2)

    def noise(a):
        return rng.random(a.shape)

    parts = {
        p: dataclasses.replace(
            getattr(g, p),
            **{f: noise(getattr(getattr(g, p), f)) for f in ("index", "volume", "isotropy")},
            singular_values=noise(getattr(g, p).singular_values),
        )
        for p in ("trans", "rot")
    }
    lo, hi = g.geometry.stroke[:, 0], g.geometry.stroke[:, 1]
    lengths = lo + (hi - lo) * rng.random(g.lengths.shape) * 1.2 - 0.1 * (hi - lo)
    noisy = dataclasses.replace(g, lengths=lengths, **parts)
    page = explore(noisy, max_bytes=None)
    poses = int(np.prod(g.shape))
    fields = len(page_fields([noisy], None))
    assert fields == 10  # every field but best_l5
    assert page.nbytes <= page_bytes(poses, fields)
    # and the bound is not loose: the data is most of what it allows for
    one = casing.manipulability_grid(casing.Geometry.default(), z=0.8, roll=0, pitch=0, yaw=0)
    empty = explore(one).nbytes  # Bokeh's JavaScript and the page around the data
    assert empty <= SCRIPT_BYTES
    assert page.nbytes - empty >= 0.7 * (page_bytes(poses, fields) - SCRIPT_BYTES)


def test_the_budgets():
    # whatever the values: the default workspace under 10 MB, a million poses under 40 MB
    assert page_bytes(Workspace.default().poses) < 10_000_000
    assert page_bytes(1_000_000) < 40_000_000
    assert MAX_PAGE_BYTES >= page_bytes(1_000_000)


def test_the_default_workspace_report_page(tmp_path):
    from casing.report.html import write_report_html
    from casing.report.slices import choose_slices
    from casing.report.summary import summarize

    ws = Workspace.default()
    grid = casing.manipulability_grid(casing.Geometry.default(), **ws.axes())
    summary = summarize(
        grid,
        casing.Geometry.default(),
        geometry_source="default",
        workspace=ws,
        slices=choose_slices(grid),
        files=[],
        seconds={},
    )
    # the ellipsoid pictures' size, in their place
    for name in ("ellipsoids_trans.png", "ellipsoids_rot.png"):
        (tmp_path / name).write_bytes(b"\x89PNG" + bytes(250_000))
    path = tmp_path / "report.html"
    write_report_html(path, grid, summary, tmp_path)
    size = path.stat().st_size
    assert size < 10_000_000
    assert size <= page_bytes(ws.poses) + 2 * 340_000


def test_a_page_too_large_is_refused_before_the_grid(tmp_path, capsys):
    out = tmp_path / "r"
    # 9 × 21 × 21 × 757 = 3.0 M poses: fits in memory, not in a page
    status = main(["report", "--yaw", "-15:15:757", "--out", str(out), "--quiet"])
    assert status == 2
    err = capsys.readouterr().err
    assert "--yaw (757)" in err and "--no-html" in err and "MB" in err
    assert not out.exists()
    with pytest.raises(PageTooLarge, match="fewer poses"):
        explore(casing.manipulability_grid(casing.Geometry.default(), **SMALL), max_bytes=1000)


def test_design_refuses_a_page_too_large_before_the_sweep(tmp_path, capsys):
    out = tmp_path / "d"
    flags = ["--yaw", "-15:15:400", "--param", "E.x=1.4:1.6:2", "--out", str(out), "-q"]
    assert main(["design", *flags]) == 2
    err = capsys.readouterr().err
    assert "--yaw" in err and "--no-html" in err
    assert not out.exists()


def test_no_html(tmp_path):
    out = tmp_path / "r"
    flags = ["--z", "0.8", "--roll", "0", "--pitch", "0", "--yaw", "-15:15:3"]
    assert main(["report", *flags, "--no-html", "--out", str(out), "--quiet"]) == 0
    assert not (out / "report.html").exists() and (out / "summary.json").exists()


def test_explorer_saves_and_shows_in_jupyter(small, tmp_path):
    page = explore(small, title="a <small> grid")
    assert isinstance(page, Explorer)
    path = page.save(tmp_path / "p.html")
    assert path.read_text(encoding="utf-8") == page.html
    assert page.nbytes == path.stat().st_size
    shown = page._repr_html_()
    assert shown.startswith("<iframe srcdoc=")
    assert html.unescape(shown.split('srcdoc="', 1)[1].split('" style=', 1)[0]) == page.html
    assert "<title>a &lt;small&gt; grid</title>" in page.html
    assert "a <small> grid" in repr(page)


def test_explore_refuses_bad_arguments(small):
    with pytest.raises(TypeError, match="ManipulabilityGrid"):
        explore(np.zeros(3))
    with pytest.raises(ValueError, match="two different axes"):
        explore(small, x="yaw", y="yaw")
    with pytest.raises(ValueError, match="'l5' is not an axis"):
        explore(small, x="l5")
    with pytest.raises(ValueError, match="unknown field 'nope'"):
        explore(small, fields=["nope"])
    with pytest.raises(ValueError, match="scale"):
        explore(small, scale="log")
    with pytest.raises(ValueError, match="same axes"):
        other = casing.manipulability_grid(casing.Geometry.default(), **{**SMALL, "z": [0.8]})
        explore({"a": small, "b": other})
    with pytest.raises(TypeError, match="panel 'b'"):
        explore({"a": small, "b": 3})


def test_an_l5_axis_gets_a_slider():
    geo = casing.Geometry.default()
    l5 = np.linspace(*geo.l5.stroke, 3)
    g = casing.manipulability_grid(geo, **SMALL, l5=l5)
    page = explore(g).html
    assert "casing-slider-l5" in page and "casing-slider-pitch" not in page


def test_factorial_axes_and_the_constraint_boundary():
    from casing.plot.explore_design import boundary_segments, factorial_axes

    values = np.stack([m.ravel() for m in np.meshgrid([1, 2, 3], [10, 20], indexing="ij")], -1)
    axes = factorial_axes(values.astype(float))
    assert [a.tolist() for a in axes] == [[1, 2, 3], [10, 20]]
    assert factorial_axes(values[::-1].astype(float)) is None  # not in C order
    assert factorial_axes(values[:5].astype(float)) is None
    # feasible: the cell (0, 0) only; its right and top edges are the boundary
    ok = np.zeros((3, 2), bool)
    ok[0, 0] = True
    xs, ys = boundary_segments(ok, np.array([0.5, 1.5, 2.5, 3.5]), np.array([5.0, 15.0, 25.0]))
    assert sorted(zip(map(tuple, xs), map(tuple, ys), strict=True)) == [
        ((0.5, 1.5), (15.0, 15.0)),
        ((1.5, 1.5), (5.0, 15.0)),
    ]


def test_design_page_of_one_parameter_and_of_compared_geometries(tmp_path):
    fam = casing.Family(casing.Geometry.default(), ["E.x"])
    sweep = casing.design_sweep(fam, np.array([[1.3], [1.5], [1.7]]), **SMALL)
    page = explore(sweep, constraints={"trans.gci": float(np.sort(sweep["trans.gci"])[1])}).html
    assert '"type":"object","name":"Span"' in page.replace(" ", "")  # the boundary
    for name in ("casing-objective", "casing-designs", "casing-map-1"):
        assert f'"name":"{name}"' in page.replace(" ", "")
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    casing.Geometry.default().to_file(a)
    fam.geometry([1.6]).to_file(b)
    out = tmp_path / "cmp"
    flags = ["--z", "0.8", "--roll", "-10:10:3", "--pitch", "0", "--yaw", "-15:15:3"]
    argv = ["design", "--geometry", str(a), "--geometry", str(b), *flags, "--out", str(out), "-q"]
    assert main(argv) == 0
    text = (out / "design.html").read_text(encoding="utf-8")
    assert str(b) in text and '"name":"casing-map-1"' in text.replace(" ", "")


def test_explore_of_a_design_sweep():
    fam = casing.Family(casing.Geometry.default(), ["E.x", "B23.y"])
    values = np.stack(
        [m.ravel() for m in np.meshgrid([1.4, 1.6], [1.0, 1.2], indexing="ij")], axis=-1
    )
    sweep = casing.design_sweep(fam, values, **SMALL)
    page = explore(sweep, objective="rot.gci", constraints={"trans.gci": 0.5}).html
    for name in ("casing-objective", "casing-designs", "casing-map-0", "casing-map-1"):
        assert f'"name":"{name}"' in page.replace(" ", "")
    with pytest.raises(ValueError, match="objective"):
        explore(sweep, objective="nope")


def test_the_memory_check_counts_the_page(tmp_path, monkeypatch):
    import casing.report as report

    ws = Workspace.parse(z="0.8", roll="-5:5:3", pitch="0", yaw="-5:5:3")
    # enough memory for the report without its page, not with it
    enough = ws.poses * report.REPORT_BYTES_PER_POSE
    monkeypatch.setattr(report, "available_memory", lambda: enough)
    with pytest.raises(MemoryError, match="give fewer values"):
        report.write_report(tmp_path / "r", workspace=ws)
    assert not (tmp_path / "r").exists()
    report.check_size(ws, enough)  # without the page it fits
    with pytest.raises(MemoryError):
        per_pose = report.REPORT_BYTES_PER_POSE + report.HTML_BYTES_PER_POSE
        report.check_size(ws, enough, per_pose=per_pose)
