"""report.html of a geometry with actuator data in a real browser: the
capability fields are among the page's maps, in kN·m, kN and MN·m/rad, with
the grid's values at the pose (within the 16-bit quantisation's half step),
the binding actuator by name, the summary's smallest torque; no console
error and no network request."""

from __future__ import annotations

import numpy as np
import pytest
from browser_pages import artifacts, map_data, model, open_page, problems, set_model

import casing
from casing.report import write_report
from casing.report.workspace import Workspace

WS = {"z": "0.6:1.0:3", "roll": "-10:10:5", "pitch": "-10:10:3", "yaw": "-15:15:7"}
NAMES = ("z", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    geo = casing.Geometry(
        *g.arrays(),
        l5=g.l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
        joint_limits=1.2,
        leg_diameter=0.1,
    )
    out = tmp_path_factory.mktemp("capability-page") / "report"
    return write_report(out, geometry=geo, workspace=Workspace.parse(**WS))


def plane(values, x, y, held):
    where = tuple(slice(None) if n in (x, y) else held[n] for n in NAMES)
    p = values[where]
    return (p.T if NAMES.index(x) < NAMES.index(y) else p).ravel()


def test_the_capability_maps_in_the_browser(browser, report):
    open_page(browser, report.out / "report.html")
    options = [k for k, _ in model(browser, "casing-field", "options")]
    for key in ("torque", "push", "pull", "torque_binding", "rot_stiffness"):
        assert key in options, key
    geo = report.grid.geometry
    cap = casing.capability_grid(
        geo, z=report.grid.z, roll=report.grid.roll, pitch=report.grid.pitch, yaw=report.grid.yaw
    )
    held = {n: model(browser, f"casing-slider-{n}", "value") for n in ("z", "pitch")}
    for key, values, factor, unit in (
        ("torque", cap.torque, 1e-3, " kN·m"),
        ("push", cap.push, 1e-3, " kN"),
        ("rot_stiffness", cap.rot_stiffness, 1e-6, " MN·m/rad"),
    ):
        set_model(browser, "casing-field", "value", key)
        cells = map_data(browser)
        got = np.array([np.nan if v is None else v for v in cells["v"]])
        want = plane(values * factor, "yaw", "roll", held)
        finite = values[np.isfinite(values)] * factor
        half = (finite.max() - finite.min()) / 65534 / 2 * (1 + 1e-9)
        assert np.abs(got - want).max() <= half, key
        assert cells["vtext"][0].endswith(unit), key
    set_model(browser, "casing-field", "value", "torque_binding")
    binding = plane(cap.torque_binding, "yaw", "roll", held)
    got = [t.split(" = ")[1] for t in map_data(browser)["vtext"]]
    assert got == [geo.names[b] for b in binding]
    shown = browser.execute_script(
        "return [...document.querySelectorAll('#casing-summary-capability td')]"
        ".map(td => [td.dataset.key, td.dataset.value]);"
    )
    values = dict(shown)
    assert float(values["capability.min_torque"]) == report.summary["capability"]["min_torque"]
    logs, requests = problems(browser)
    assert logs == [] and requests == []
    browser.save_screenshot(str(artifacts() / "report-page-capability.png"))
