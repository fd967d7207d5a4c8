"""report.html of a hexapod with a guide in a real browser (headless
Chromium): the page loads from ``file://`` with no console warning or error
and no network request; the sliders, field and axes over the task's six
coordinates redraw the maps with the grid's values (within the 16-bit
quantisation's half step); the readout names the pose in the task's units;
the binding leg is named; the pictures are inline."""

from __future__ import annotations

import re

import numpy as np
import pytest
from browser_pages import artifacts, map_data, model, open_page, problems, readout, set_model

import casing
from casing.mechanism import Guide
from casing.report.machine import write_mechanism_report
from casing.report.workspace import AxisSpec

RADIAL = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.45), max_rate=0.1)
GUIDED = casing.Mechanism(
    "stewart",
    RADIAL.base,
    RADIAL.platform,
    RADIAL.stroke,
    RADIAL.max_rate,
    guides=[Guide((1.0, 0.0, -0.2), (0.0, 0.0, 1.0), (0.0, 0.4), 0.05, (0,))],
)
AXES = {
    "x": AxisSpec(-0.1, 0.1, 5, "m"),
    "y": AxisSpec(0.0, 0.0, 1, "m"),
    "z": AxisSpec(1.0, 1.3, 4, "m"),
    "roll": AxisSpec(-10.0, 10.0, 5, "deg"),
    "pitch": AxisSpec(0.0, 0.0, 1, "deg"),
    "yaw": AxisSpec(-15.0, 15.0, 7, "deg"),
}
NAMES = ("x", "y", "z", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("mechanism-page") / "report"
    return write_mechanism_report(
        out, GUIDED, AXES, source="guided.toml", l5=AxisSpec(0.0, 0.4, 2, "m")
    )


@pytest.fixture
def page(browser, report):
    path = report.out / "report.html"
    if browser.current_url != path.resolve().as_uri():
        open_page(browser, path)
    return browser


def expected(values, x, y, held):
    where = tuple(slice(None) if n in (x, y) else held.get(n, 0) for n in NAMES)
    plane = values[where]
    if NAMES.index(x) < NAMES.index(y):
        plane = plane.T
    return plane.ravel()


def half_step(values):
    finite = values[np.isfinite(values)]
    return (finite.max() - finite.min()) / 65534 / 2 * (1 + 1e-9) + 1e-300


def held_now(driver):
    return {n: model(driver, f"casing-slider-{n}", "value") for n in ("x", "z", "roll", "yaw")}


def test_the_page_loads_offline_without_errors(page, report):
    text = (report.out / "report.html").read_text(encoding="utf-8")
    assert not re.search(r"<script\b[^>]*\bsrc=", text)
    markup = re.sub(r"<script\b.*?</script>", "", text, flags=re.S)
    assert not re.search(r'<(link|img|iframe)\b[^>]*\b(src|href)="(?!data:)', markup)
    # two ellipsoid pictures, the guide study, two maps and the stroke map
    assert markup.count("<img ") == 6
    logs, requests = problems(page)
    assert logs == [] and requests == []
    shot = artifacts() / "mechanism-report-page.png"
    page.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000


def test_the_maps_follow_the_sliders_over_the_tasks_axes(page, report):
    grid = report.grid
    # first shown over the PNG maps' axes (x and yaw have the most values)
    assert report.summary["workspace"]["maps_over"] == ["yaw", "x"]
    assert model(page, "casing-x", "value") == "yaw" and model(page, "casing-y", "value") == "x"
    set_model(page, "casing-field", "value", "rot.index")
    set_model(page, "casing-slider-z", "value", 1)
    set_model(page, "casing-slider-roll", "value", 1)
    held = held_now(page)
    assert held["z"] == 1 and held["roll"] == 1
    want = expected(grid.rot.index, "yaw", "x", held)
    got = np.array([np.nan if v is None else v for v in map_data(page)["v"]])
    assert np.array_equal(np.isnan(got), np.isnan(want))
    ok = ~np.isnan(want)
    assert np.abs(got[ok] - want[ok]).max() <= half_step(grid.rot.index)
    cells = map_data(page)
    reach = expected(grid.reachable, "yaw", "x", held)
    assert not reach.all() and reach.any()  # some cells outside a stroke limit
    assert cells["hatch"] == ["/" if not r else " " for r in reach]
    assert "roll = -5°" in cells["pose"][0] and "z = 1.1 m" in cells["pose"][0]
    assert "x = -0.1 m" in cells["pose"][0]
    r = readout(page)
    assert len(r["index"]) == 6
    # the axes switch to z over roll, x held at its slider
    set_model(page, "casing-x", "value", "roll")
    set_model(page, "casing-y", "value", "z")
    set_model(page, "casing-slider-x", "value", 4)
    held = held_now(page)
    want = expected(grid.trans.index, "roll", "z", held)
    set_model(page, "casing-field", "value", "trans.index")
    got = np.array([np.nan if v is None else v for v in map_data(page)["v"]])
    ok = ~np.isnan(want)
    assert ok.any() and np.array_equal(np.isnan(got), ~ok)
    assert np.abs(got[ok] - want[ok]).max() <= half_step(grid.trans.index)


def test_the_binding_leg_is_named(page, report):
    grid = report.grid
    set_model(page, "casing-x", "value", "yaw")
    set_model(page, "casing-y", "value", "x")
    set_model(page, "casing-field", "value", "stroke_binding")
    held = held_now(page)
    st = GUIDED.stroke
    margins = np.minimum(grid.lengths - st[:, 0], st[:, 1] - grid.lengths)
    binding = expected(margins.argmin(axis=-1), "yaw", "x", held)
    got = [t.split(" = ")[1] for t in map_data(page)["vtext"]]
    assert got == [GUIDED.names[b] for b in binding]
