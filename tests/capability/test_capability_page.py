"""The capability fields on the interactive page (casing.plot.explore): in
the menu when the grid has them, packed within half a step of the grid's
values, in kN·m and kN, the binding actuator and limit by name; absent
(and not counted in the page's size bound) otherwise."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.plot.explore_data import (
    CAPABILITY_FIELDS,
    MEASURE_FIELDS,
    Quantised,
    dequantise,
    page_field_count,
)

pytest.importorskip("bokeh")
from casing.plot.explore_view import packed  # noqa: E402

AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians(np.linspace(-10, 10, 5)),
    "pitch": np.radians([-8.0, 0.0, 3.0]),
    "yaw": np.radians(np.linspace(-15, 15, 7)),
}


def machine():
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    return casing.Geometry(
        *g.arrays(), l5=g.l5, max_force=c.max_force, joint_limits=1.2, leg_diameter=0.1
    )


def test_the_page_packs_the_capability_fields():
    fields = ["reachable", "singular", "lengths", "rot.index", "torque", "torque_binding"]
    fields += ["push", "limit_binding", "limit_margin"]
    grid = casing.manipulability_grid(machine(), fields=fields, **AXES)
    _, specs, columns, metas = packed({"grid": grid})
    keys = [f.key for f in specs]
    assert keys == ["rot.index", "stroke_margin", "stroke_binding", "torque", "push"] + [
        "torque_binding",
        "limit_margin",
        "limit_binding",
    ]
    meta = {m["key"]: m for m in metas}
    torque = grid.capability["torque"]
    codes = columns[0]["torque"]
    back = dequantise(Quantised(codes, meta["torque"]["lo"][0], meta["torque"]["step"][0]))
    finite = torque[np.isfinite(torque)]
    half = (finite.max() - finite.min()) / 65534 / 2 * (1 + 1e-9)
    assert np.abs(back - torque.ravel()).max() <= half
    assert meta["torque"]["factor"] == 1e-3 and meta["torque"]["unit"] == "kN·m"
    assert meta["torque"]["glo"] == pytest.approx(finite.min() * 1e-3)
    assert meta["torque_binding"]["categories"] == list(grid.geometry.names)
    limits = meta["limit_binding"]["categories"]
    assert limits[0] == "l1 stroke" and limits[-1] == "clearance" and len(limits) == 13
    np.testing.assert_array_equal(
        columns[0]["torque_binding"], grid.capability["torque_binding"].ravel().astype(np.uint16)
    )


def test_without_actuator_data_the_page_is_the_measures():
    grid = casing.manipulability_grid(casing.Geometry.default(), **AXES)
    _, specs, _, _ = packed({"grid": grid})
    assert not {f.key for f in specs} & {f.key for f in CAPABILITY_FIELDS}
    assert page_field_count(False) == len(MEASURE_FIELDS)
    assert page_field_count(True) == len(MEASURE_FIELDS) + len(CAPABILITY_FIELDS)
    assert "torque held in both senses" not in casing.plot.explore(grid).html
    with_torque = casing.manipulability_grid(machine(), fields=[*casing.FIELDS, "torque"], **AXES)
    assert "torque held in both senses" in casing.plot.explore(with_torque).html


def test_the_design_page_takes_the_capability_reductions(tmp_path):
    from casing.cli import main
    from casing.design import Family, design_sweep
    from casing.plot.explore_design import design_page

    geo = machine()
    axes = {"z": 0.8, "roll": np.radians([-5.0, 5.0]), "pitch": 0.0, "yaw": np.radians([-5, 5])}
    sweep = design_sweep(Family(geo, ["E.x"]), [[1.4], [1.6]], capability=True, **axes)
    bound = float(np.min(sweep["min_torque"]))
    page = design_page(sweep, objective="min_push", constraints={"min_torque": bound})
    best = int(np.argmax(sweep["min_push"]))
    want = repr(float(sweep["min_push"][best]))
    assert f'data-key="best.reductions.min_push" data-value="{want}"' in page.html
    with pytest.raises(ValueError, match="unknown reduction 'min_torque'"):
        design_page(design_sweep(Family(geo, ["E.x"]), [[1.4]], **axes), objective="min_torque")
    # casing design with a capability constraint writes its page
    path = tmp_path / "g.toml"
    geo.to_file(path)
    out = tmp_path / "d"
    flags = ["--z", "0.8", "--roll", "-5:5:2", "--pitch", "0", "--yaw", "-5:5:2"]
    args = ["design", "--geometry", str(path), "--param", "E.x=1.4:1.6:2"]
    args += ["--constraint", f"min_torque>={bound!r}", "--out", str(out), "-q", *flags]
    assert main(args) == 0
    assert "best.reductions.min_torque" in (out / "design.html").read_text(encoding="utf-8")
