"""The report's slice belongs to the workspace: by default the middle of each
axis, chosen with ``at=`` (``--at z=1.2,pitch=5``); every output uses it and
says which, and nothing is evaluated outside the given axes."""

from __future__ import annotations

import json

import numpy as np
import pytest

import casing
from casing.cli import main
from casing.report import Workspace, parse_axis, write_report
from casing.report.slices import choose_slices

pytest.importorskip("matplotlib")
pytest.importorskip("xarray")


def workspace(z: str = "0.9:1.5:5") -> Workspace:
    return Workspace(
        z=parse_axis(z, "m"),
        roll=parse_axis("-5:5:3", "deg"),
        pitch=parse_axis("-10:10:5", "deg"),
        yaw=parse_axis("-5:5:3", "deg"),
    )


def test_default_slice_is_the_middle_of_each_axis():
    ws = workspace()
    grid = casing.manipulability_grid(casing.Geometry.default(), **ws.axes())
    s = choose_slices(grid)
    assert float(grid.z[s.iz]) == pytest.approx(1.2)
    assert s.neutral == (2, 1, 2, 1)
    # the default workspace's middle is the neutral pose, as before
    default = casing.manipulability_grid(casing.Geometry.default(), z=casing.default_axes()["z"],
                                         roll=0.0, pitch=0.0, yaw=0.0)  # fmt: skip
    assert float(default.z[choose_slices(default).iz]) == pytest.approx(0.8)


def test_at_chooses_the_slice_and_refuses_values_outside_the_axes():
    grid = casing.manipulability_grid(casing.Geometry.default(), **workspace().axes())
    s = choose_slices(grid, at={"z": 1.05, "pitch": np.deg2rad(5.0)})
    assert float(grid.z[s.iz]) == pytest.approx(1.05)
    assert float(np.rad2deg(grid.pitch[s.neutral[2]])) == pytest.approx(5.0)
    s = choose_slices(grid, at={"z": 1.0})  # between 0.9 and 1.05: the nearest, said
    assert float(grid.z[s.iz]) == pytest.approx(1.05)
    assert any("1.05" in n for n in s.notes)
    with pytest.raises(ValueError, match="outside"):
        choose_slices(grid, at={"z": 0.8})
    with pytest.raises(ValueError, match="not an axis"):
        choose_slices(grid, at={"height": 1.0})


def test_every_output_uses_the_slice_and_says_which(tmp_path):
    ws = workspace()
    rep = write_report(tmp_path / "r", workspace=ws, l5=parse_axis("0.2:0.4:3", "m"))
    s = rep.summary
    assert s["maps"]["z_m"] == pytest.approx(1.2)
    assert s["neutral"]["z_m"] == pytest.approx(1.2)
    assert s["l5"]["z_m"] == pytest.approx(1.2)  # not the default machine's 0.8 m
    md = (tmp_path / "r" / "summary.md").read_text(encoding="utf-8")
    assert "At z = 0.8 m" not in md and "At z = 1.2 m" in md
    assert "slice" in md
    saved = json.loads((tmp_path / "r" / "summary.json").read_text(encoding="utf-8"))
    assert saved["maps"]["z_m"] == pytest.approx(1.2)


def test_stroke_limit_titles_give_z_and_the_held_angle():
    from casing.report.maps import stroke_limits_figure

    grid = casing.manipulability_grid(casing.Geometry.default(), **workspace().axes())
    fig = stroke_limits_figure(grid, choose_slices(grid))
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert len(titles) == 2
    assert all("z = 1.2 m" in t for t in titles)
    assert "pitch = 0°" in titles[0] and "roll = 0°" in titles[1]


def test_cli_at_flag(tmp_path, capsys):
    out = tmp_path / "r"
    args = ["report", "--z", "0.9:1.5:5", "--roll", "-5:5:3", "--pitch", "-10:10:5",
            "--yaw", "-5:5:3", "--out", str(out), "-q"]  # fmt: skip
    assert main([*args, "--at", "z=1.35,pitch=5"]) == 0
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert s["maps"]["z_m"] == pytest.approx(1.35)
    assert s["maps"]["roll_yaw_at_pitch_deg"] == pytest.approx(5.0)
    assert main([*args, "--at", "z=2"]) == 2
    assert "--at" in capsys.readouterr().err
    assert main([*args, "--at", "z"]) == 2


def test_summary_gives_units_and_the_slowest_speed(tmp_path):
    ws = workspace("0.7:0.9:3")
    rep = write_report(tmp_path / "r", workspace=ws)
    s = rep.summary
    reduced = rep.grid.summary()
    assert s["trans"]["min_sigma3"] == reduced["trans.min_sigma3"]
    assert s["rot"]["min_sigma3"] == reduced["rot.min_sigma3"]
    md = (tmp_path / "r" / "summary.md").read_text(encoding="utf-8")
    line = next(x for x in md.splitlines() if x.startswith("| slowest"))
    assert "m/s" in line and "rad/s" in line
    assert f"{reduced['trans.min_sigma3']:.4g}" in line
    mev = next(x for x in md.splitlines() if x.startswith("| Mev range"))
    assert "m³/s³" in mev and "rad³/s³" in mev
