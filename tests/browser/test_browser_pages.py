"""report.html and design.html in a real browser (headless Chromium).

The pages load from ``file://`` with no console warning or error and no
network request; the sliders, the field and the axes redraw the maps with
the grid's values at the pose (checked against the grid's arrays, within
the 16-bit quantisation's half step); the readout follows; the summary's
numbers are those of summary.json; screenshots go to the artifacts folder.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re

import numpy as np
import pytest
from browser_pages import (
    DEEP,
    artifacts,
    map_data,
    model,
    open_page,
    problems,
    readout,
    set_model,
    wait,
)

from casing import Geometry, manipulability_grid
from casing.cli import main
from casing.plot import explore
from casing.report import write_report
from casing.report.workspace import Workspace

#: A small workspace with poses outside the strokes (at z = 0.6 m).
WS = {"z": "0.6:1.0:5", "roll": "-10:10:9", "pitch": "-10:10:9", "yaw": "-15:15:13"}
NAMES = ("z", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("page") / "report"
    return write_report(out, workspace=Workspace.parse(**WS), map_scale="slice")


@pytest.fixture
def page(browser, report):
    """The browser on report.html (opened again only when another test left it)."""
    path = report.out / "report.html"
    if browser.current_url != path.resolve().as_uri():
        open_page(browser, path)
    return browser


def grid_field(grid, key):
    """The grid's array of a page field, in the page's display unit."""
    if key == "stroke_margin":
        return grid.stroke_limits().margin * 1000.0
    part, name = key.split(".")
    pg = getattr(grid, part)
    return pg.singular_values[..., 2] if name == "sigma3" else getattr(pg, name)


def expected(values, x, y, held):
    """The map's cells in the page's order (rows along y, then x)."""
    where = tuple(slice(None) if n in (x, y) else held[n] for n in NAMES)
    plane = values[where]
    if NAMES.index(x) < NAMES.index(y):
        plane = plane.T
    return plane.ravel()


def half_step(values):
    """Half the 16-bit quantisation step of a field (its finite range / 65534 / 2)."""
    finite = values[np.isfinite(values)]
    return (finite.max() - finite.min()) / 65534 / 2 * (1 + 1e-9) + 1e-300


def check_map(driver, grid, key, x, y, held, panel=0):
    values = grid_field(grid, key)
    want = expected(values, x, y, held)
    got = np.array([np.nan if v is None else v for v in map_data(driver, panel)["v"]])
    assert got.shape == want.shape
    assert np.array_equal(np.isnan(got), np.isnan(want))
    ok = ~np.isnan(want)
    assert np.abs(got[ok] - want[ok]).max() <= half_step(values)


def held_now(driver):
    return {n: model(driver, f"casing-slider-{n}", "value") for n in NAMES}


def state(driver, field="rot.index", x="yaw", y="roll", **held):
    set_model(driver, "casing-field", "value", field)
    set_model(driver, "casing-x", "value", x)
    set_model(driver, "casing-y", "value", y)
    for name, i in held.items():
        set_model(driver, f"casing-slider-{name}", "value", i)


def test_the_page_loads_offline_without_errors(page, report):
    text = (report.out / "report.html").read_text(encoding="utf-8")
    # every script and picture is inline: no script has a src, and outside
    # the scripts nothing refers to anything but data
    assert not re.search(r"<script\b[^>]*\bsrc=", text)
    markup = re.sub(r"<script\b.*?</script>", "", text, flags=re.S)
    assert not re.search(r'<(link|img|iframe)\b[^>]*\b(src|href)="(?!data:)', markup)
    assert markup.count("<img ") == 2
    logs, requests = problems(page)
    assert logs == []
    assert requests == []
    shot = artifacts() / "report-page.png"
    page.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000


def test_a_slider_moves_the_map_and_the_readout(page, report):
    grid = report.grid
    state(page, z=2, roll=4, pitch=4, yaw=6)
    before = held_now(page)
    # the pitch slider, moved from the keyboard on its handle
    handles = page.execute_script(DEEP + 'return deep(document, ".noUi-handle", []);')
    assert len(handles) == 4
    handles[2].click()
    handles[2].send_keys("\ue014")  # ArrowRight
    wait(page, "return Bokeh.documents[0].get_model_by_name('casing-slider-pitch').value === 5")
    held = held_now(page)
    assert held == {**before, "pitch": 5}
    check_map(page, grid, "rot.index", "yaw", "roll", held)
    r = readout(page)
    assert r["index"] == [held[n] for n in NAMES]
    want = grid.rot.index[tuple(r["index"])]
    assert abs(float(r["values"][0]) - want) <= half_step(grid.rot.index)
    assert "pitch = 2.5°" in r["pose"] and "z = 0.8 m" in r["pose"]
    assert re.search(r"M_R = Π·Ω \(rotational index\) = [0-9.]+ \(reachable\)", r["texts"][0])
    # and the z slider, to a height with poses outside the strokes
    set_model(page, "casing-slider-z", "value", 0)
    held = held_now(page)
    check_map(page, grid, "rot.index", "yaw", "roll", held)
    cells = map_data(page)
    reach = expected(grid.reachable, "yaw", "roll", held)
    assert not reach.all()  # the test shows some
    assert cells["hatch"] == ["/" if not r else " " for r in reach]
    hatched = map_data(page, source="hatch")
    pairs = sorted(zip(hatched["x"], hatched["y"], strict=True))
    assert pairs == sorted(
        (x, y) for x, y, r in zip(cells["x"], cells["y"], reach, strict=True) if not r
    )
    counts = page.find_element("id", "casing-counts").text
    assert f"outside a stroke limit (hatched) {int((~reach).sum())}," in counts


def test_the_field_and_the_axes_switch(page, report):
    grid = report.grid
    state(page, "trans.sigma3", "pitch", "z", roll=3, yaw=9)
    held = held_now(page)
    check_map(page, grid, "trans.sigma3", "pitch", "z", held)
    assert model(page, "casing-slider-z", "disabled") and model(
        page, "casing-slider-pitch", "disabled"
    )
    assert not model(page, "casing-slider-roll", "disabled")
    cells = map_data(page)
    assert cells["vtext"][0].endswith(" m/s")
    assert "roll = -2.5°" in cells["pose"][0] and "z = 0.6 m" in cells["pose"][0]
    assert page.execute_script(
        "const d = Bokeh.documents[0]; const f = d.get_model_by_name('casing-figure-0');"
        "return [f.x_range.start, f.x_range.end, f.below[0].axis_label, f.left[0].axis_label];"
    ) == [pytest.approx(-11.25), pytest.approx(11.25), "pitch (°)", "z (m)"]
    # the vertical axis set to the horizontal one: they swap
    set_model(page, "casing-y", "value", "pitch")
    assert model(page, "casing-x", "value") == "z"
    check_map(page, grid, "trans.sigma3", "z", "pitch", held)
    # the stroke margin in mm, and the binding actuator by name
    state(page, "stroke_margin", "yaw", "roll", z=1, pitch=4)
    check_map(page, grid, "stroke_margin", "yaw", "roll", held_now(page))
    set_model(page, "casing-field", "value", "stroke_binding")
    names = grid.stroke_limits().names
    binding = expected(grid.stroke_limits().binding, "yaw", "roll", held_now(page))
    got = [t.split(" = ")[1] for t in map_data(page)["vtext"]]
    assert got == [names[b] for b in binding]


def test_the_colour_scale_follows_the_choice(page, report):
    grid = report.grid
    state(page, "rot.index", "yaw", "roll", z=2, pitch=4)
    assert model(page, "casing-scale", "value") == "slice"  # the report's --map-scale
    plane = expected(grid.rot.index, "yaw", "roll", held_now(page))
    low_high = page.execute_script(
        "const b = Bokeh.documents[0].get_model_by_name('casing-figure-0').right[0];"
        "return [b.color_mapper.low, b.color_mapper.high];"
    )
    tol = half_step(grid.rot.index)
    assert low_high == [
        pytest.approx(np.nanmin(plane), abs=tol),
        pytest.approx(np.nanmax(plane), abs=tol),
    ]
    set_model(page, "casing-scale", "value", "grid")
    low_high = page.execute_script(
        "const b = Bokeh.documents[0].get_model_by_name('casing-figure-0').right[0];"
        "return [b.color_mapper.low, b.color_mapper.high];"
    )
    assert low_high == [
        pytest.approx(np.nanmin(grid.rot.index)),
        pytest.approx(np.nanmax(grid.rot.index)),
    ]


def lookup(summary, key):
    """``summary`` at a dotted path (list items by number; keys may hold dots)."""
    node, parts = summary, key.split(".")
    while parts:
        if isinstance(node, list):
            node = node[int(parts.pop(0))]
            continue
        for n in range(len(parts), 0, -1):
            name = ".".join(parts[:n])
            if name in node:
                node, parts = node[name], parts[n:]
                break
        else:
            raise KeyError(key)
    return node


def test_the_summary_numbers_are_those_of_summary_json(page, report):
    summary = json.loads((report.out / "summary.json").read_text(encoding="utf-8"))
    cells = page.execute_script(
        "return Array.from(document.querySelectorAll('[data-key]'),"
        " (e) => [e.dataset.key, e.dataset.value === undefined ? null : e.dataset.value,"
        " e.textContent]);"
    )
    keys = {k for k, _, _ in cells}
    for must in ("reachable_fraction", "rot.gci", "trans.gci", "rot.best.index", "poses"):
        assert must in keys
    assert any(k.startswith("geometry.actuators.3.platform") for k in keys)
    for key, value, text in cells:
        want = lookup(summary, key)
        if want is None:
            assert (value, text) == ("null", "n/a")
        elif isinstance(want, bool) or isinstance(want, str):
            continue
        elif isinstance(want, int):
            assert int(value) == want and text == f"{want:,}"
        else:
            assert float(value) == want, key
            assert text == f"{want:.4g}", key
    images = page.execute_script(
        "return Array.from(document.querySelectorAll('img'), (e) => e.naturalWidth);"
    )
    assert len(images) == 2 and min(images) > 100  # the two ellipsoid pictures, decoded


def test_singular_poses_are_red(browser, report, tmp_path):
    grid = report.grid
    sing = np.zeros(grid.shape, bool)
    sing[2, ::2, 4, ::3] = True
    marked = dataclasses.replace(grid, singular=sing)
    path = explore(marked, at={"pitch": 0.0}).save(tmp_path / "explore.html")
    open_page(browser, path)
    cells = map_data(browser)
    want = expected(sing, "yaw", "roll", {"z": 2, "pitch": 4})
    assert cells["sing"] == [1.0 if s else 0.0 for s in want]
    assert sum(cells["sing"]) == want.sum() > 0
    red = map_data(browser, source="singular")
    assert sorted(zip(red["x"], red["y"], strict=True)) == sorted(
        (x, y) for x, y, s in zip(cells["x"], cells["y"], want, strict=True) if s
    )
    assert problems(browser) == ([], [])
    # the grid's own summary on a page of explore()
    gci = browser.find_element("css selector", 'td[data-key="rot.gci"]').get_attribute("data-value")
    assert float(gci) == marked.summary()["rot.gci"]


def test_design_page(browser, tmp_path):
    out = tmp_path / "design"
    flags = ["--z", "0.8", "--roll", "-10:10:5", "--pitch", "0", "--yaw", "-15:15:7"]
    params = ["--param", "E.x=1.3:1.7:3", "--param", "B23.y=0.9:1.3:3"]
    status = main(
        ["design", *params, "--constraint", "trans.gci>=0.55", *flags, "--out", str(out), "-q"]
    )
    assert status == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    open_page(browser, out / "design.html")
    assert problems(browser) == ([], [])
    browser.save_screenshot(str(artifacts() / "design-page.png"))
    # the best design, as in summary.json
    best = summary["best"]
    for name, v in best["reductions"].items():
        cell = browser.find_element("css selector", f'td[data-key="best.reductions.{name}"]')
        got = cell.get_attribute("data-value")
        assert (v is None and got == "null") or float(got) == v
    # the table sorts by a column: click rot.gci's header, the lowest comes first
    headers = browser.execute_script(DEEP + 'return deep(document, ".slick-header-column", []);')
    gci = [h for h in headers if h.text.strip() == "rot.gci"]
    assert len(gci) == 1
    gci[0].click()
    first = wait(
        browser,
        DEEP + "const rows = deep(document, '.slick-row', []);"
        "rows.sort((a, b) => parseFloat(a.style.top) - parseFloat(b.style.top));"
        "return rows.length ? rows[0].querySelector('.slick-cell').textContent : null;",
    )
    values = [d["reductions"]["rot.gci"] for d in summary["designs"]]
    assert int(first) == int(np.argmin(values))
    # the maps: base and best, the best on the base's ranges
    axes = Workspace.parse(z="0.8", roll="-10:10:5", pitch="0", yaw="-15:15:7").axes()
    base = manipulability_grid(Geometry.default(), **axes)
    best_grid = manipulability_grid(
        Geometry.from_file(out / "geometry.toml"), ranges=base.ranges, **axes
    )
    held = {"z": 0, "pitch": 0}
    for panel, g in enumerate((base, best_grid)):
        got = np.array([math.nan if v is None else v for v in map_data(browser, panel)["v"]])
        want = expected(g.rot.index, "yaw", "roll", held)
        ok = ~np.isnan(want)
        assert np.array_equal(np.isnan(got), ~ok)
        assert np.abs(got[ok] - want[ok]).max() <= half_step(g.rot.index)


def test_hovering_a_cell_moves_the_readout_there(page, report):
    from selenium.webdriver.common.action_chains import ActionChains

    grid = report.grid
    state(page, "rot.volume", "yaw", "roll", z=2, pitch=4)
    canvases = page.execute_script(DEEP + 'return deep(document, "canvas", []);')
    canvas = max(canvases, key=lambda c: c.size["width"] * c.size["height"])
    before = readout(page)["index"]
    # left of and above the map's centre: the cell differs from the sliders' pose
    ActionChains(page).move_to_element_with_offset(canvas, -120, -100).perform()
    wait(
        page,
        "return document.getElementById('casing-readout').dataset.index !== arguments[0];",
        json.dumps(before, separators=(",", ":")),
        timeout=10,
    )
    r = readout(page)
    assert r["index"] != before
    assert [r["index"][0], r["index"][2]] == [2, 4]  # the held axes stay
    want = grid.rot.volume[tuple(r["index"])]
    assert abs(float(r["values"][0]) - want) <= half_step(grid.rot.volume)
    assert "rad³/s³" in r["texts"][0]
    assert r["index"][1] > 4 and r["index"][3] < 6  # up is larger roll, left smaller yaw
