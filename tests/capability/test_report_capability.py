"""``casing report`` for a geometry with max_force: capability.png and the
summary's smallest torque and push, equal to capability_summary's."""

from __future__ import annotations

import json

import numpy as np
import pytest

import casing
from casing.cli import main

pytest.importorskip("matplotlib")

FLAGS = ["--z", "0.6:1.0:3", "--roll", "-10:10:3", "--pitch", "-10:10:3", "--yaw", "-15:15:5"]
AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.deg2rad(np.linspace(-10, 10, 3)),
    "pitch": np.deg2rad(np.linspace(-10, 10, 3)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 5)),
}


def test_report_draws_the_capability_maps(tmp_path):
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6)
    geo = casing.Geometry(*g.arrays(), l5=g.l5, max_force=c.max_force)
    path = tmp_path / "g.toml"
    geo.to_file(path)
    out = tmp_path / "r"
    argv = ["report", "--geometry", str(path), *FLAGS, "--out", str(out), "--quiet", "--no-html"]
    assert main(argv) == 0
    png = out / "capability.png"
    assert png.read_bytes().startswith(b"\x89PNG")
    assert (out / "ellipsoids_torque.png").read_bytes().startswith(b"\x89PNG")
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    want = casing.capability_summary(geo, **AXES)
    assert summary["capability"]["min_torque"] == want["min_torque"]
    assert summary["capability"]["min_push"] == want["min_push"]
    md = (out / "summary.md").read_text(encoding="utf-8")
    assert "## What the machine delivers" in md and "capability.png" in md
    plain = tmp_path / "p"
    assert main(["report", *FLAGS, "--out", str(plain), "--quiet", "--no-html"]) == 0
    assert not (plain / "capability.png").exists()


def test_the_torque_ellipsoids_are_at_the_least_and_largest_torque():
    from casing.report import capability as rc
    from casing.report.slices import choose_slices

    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6)
    geo = casing.Geometry(*g.arrays(), l5=g.l5, max_force=c.max_force)
    grid = casing.manipulability_grid(geo, **AXES)
    cap = casing.capability_grid(geo, **AXES)
    shown = rc.torque_panels(cap, grid, choose_slices(grid, None, geo.neutral))
    assert [t for t, _ in shown] == ["slice pose", "least torque", "largest torque"]
    t = casing.force_capability(geo, shown[1][1], "torque").capability
    assert t == np.nanmin(np.where(cap.reachable, cap.torque, np.nan))
    t = casing.force_capability(geo, shown[2][1], "torque").capability
    assert t == np.nanmax(np.where(cap.reachable, cap.torque, np.nan))
