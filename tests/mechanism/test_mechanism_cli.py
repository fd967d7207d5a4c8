"""The command line for a machine file of any kind: ``casing info``,
``casing report`` and ``casing design`` on a small hexapod (and 3-RPS)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from reference import design as dref

import casing
from casing.cli import main
from casing.design import Family, design_sweep

pytest.importorskip("matplotlib")
xr = pytest.importorskip("xarray")
pytest.importorskip("netCDF4")

#: The flags of a small workspace (45 poses) and its axes in m and rad.
FLAGS = ["--z", "1.0:1.4:3", "--x", "-0.2:0.2:5", "--yaw", "-10:10:3"]
AXES = {
    "x": np.linspace(-0.2, 0.2, 5),
    "y": 0.0,
    "z": np.linspace(1.0, 1.4, 3),
    "roll": 0.0,
    "pitch": 0.0,
    "yaw": np.deg2rad([-10.0, 0.0, 10.0]),
}


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)


@pytest.fixture
def hex_file(tmp_path):
    path = tmp_path / "hex.toml"
    path.write_text(hexapod().to_toml())
    return path


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+\.\d*(?:e[-+]?\d+)?", text)]


def grid_reductions(grid) -> dict[str, float]:
    parts = {
        p: {
            "singular_values": getattr(grid, p).singular_values,
            "volume": getattr(grid, p).volume,
            "isotropy": getattr(grid, p).isotropy,
            "index": None,
        }
        for p in ("trans", "rot")
    }
    return dref.reductions(grid.reachable, grid.singular, parts)


def test_report_of_a_hexapod(hex_file, tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["report", "--geometry", str(hex_file), *FLAGS, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "a stewart machine, 45 poses (5 × 1 × 3 × 1 × 1 × 3)" in text
    assert "not shown for this machine" in text and "has no guide" in text
    names = {p.name for p in out.iterdir()}
    assert {"map_rot.png", "map_trans.png", "stroke_limits.png", "grid.nc", "machine.toml"} <= names
    assert {"ellipsoids_trans.png", "ellipsoids_rot.png", "report.html"} <= names
    assert not any(n.startswith(".partial") for n in names)
    summary = json.loads((out / "summary.json").read_text())
    grid = casing.manipulability_grid(hexapod(), **AXES)
    want = grid_reductions(grid)
    for name, value in summary["reductions"].items():
        np.testing.assert_allclose(value, want[name], rtol=1e-12, err_msg=name)
    assert 0 < summary["reachable_fraction"] < 1
    # the two axes of most values, x (5) and z (3, first of the task's order on a tie with yaw)
    assert summary["workspace"]["maps_over"] == ["z", "x"]
    best = summary["rot"]["best"]
    assert best["index"] == pytest.approx(float(np.nanmax(grid.rot.index)), rel=1e-15)
    with xr.open_dataset(out / "grid.nc") as ds:
        np.testing.assert_array_equal(ds.rot_index.values, grid.rot.index)
        assert ds.yaw.attrs["units"] == "rad" and ds.attrs["kind"] == "stewart"
        np.testing.assert_array_equal(ds.reachable.values, grid.reachable)
    assert casing.load(out / "machine.toml") == hexapod()
    worst = summary["rot"]["worst"]
    assert worst["index"] == pytest.approx(float(np.nanmin(grid.rot.index)), rel=1e-15)
    md = (out / "summary.md").read_text()
    assert "Not shown for this machine" in md
    # the reachable fraction in per cent, the reference's
    assert f"- reachable: {100 * want['reachable_fraction']:.1f} %; singular poses: " in md


def test_report_flags_are_the_tasks(hex_file, tmp_path, capsys):
    out = str(tmp_path / "r")
    assert main(["report", "--geometry", str(hex_file), "--x", "0", "--out", out]) == 2
    assert "--z: give the heights" in capsys.readouterr().err
    assert main(["report", "--geometry", str(hex_file), *FLAGS, "--l5", "stroke"]) == 2
    assert "--l5: this stewart machine has no guide" in capsys.readouterr().err
    assert main(["report", "--x", "0", "--out", out]) == 2
    assert "oscillator's task has no x axis" in capsys.readouterr().err
    tri = tmp_path / "tri.toml"
    tri.write_text(casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1).to_toml())
    assert main(["report", "--geometry", str(tri), "--z", "0.9", "--yaw", "0", "--out", out]) == 2
    assert "(z, roll, pitch) has no yaw axis" in capsys.readouterr().err
    assert main(["report", "--geometry", str(hex_file), *FLAGS, "--at", "x=0.5", "--out", out]) == 2
    assert "--at: x = 0.5 lies outside its axis [-0.2, 0.2]" in capsys.readouterr().err
    assert main(["report", "--geometry", str(hex_file), *FLAGS, "--at", "w=0", "--out", out]) == 2
    assert "AXIS one of x, y, z, roll, pitch, yaw" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text(hexapod().to_toml().replace("max_rate = 0.1\n", "", 1))
    assert main(["report", "--geometry", str(bad), *FLAGS, "--out", out]) == 2
    assert "leg[0].max_rate: missing" in capsys.readouterr().err


def test_report_of_a_3rps_over_one_axis_says_it_draws_no_map(tmp_path, capsys):
    tri = tmp_path / "tri.toml"
    tri.write_text(casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1).to_toml())
    out = tmp_path / "r"
    flags = ["--z", "0.8:1.0:3", "--at", "z=0.96"]
    assert main(["report", "--geometry", str(tri), *flags, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["workspace"]["slice"] == {"z": 1.0, "roll": 0.0, "pitch": 0.0}  # the nearest
    assert summary["workspace"]["maps_over"] is None
    assert summary["not_shown"][0].startswith("the maps")
    assert not (out / "map_rot.png").exists()
    capsys.readouterr()


def test_info_of_a_hexapod(hex_file, capsys):
    assert main(["info", "--geometry", str(hex_file)]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("leg lengths"))
    np.testing.assert_allclose(numbers(line.split(":")[1]), 1.1, atol=1e-6)  # mid-stroke
    assert main(["info", "--geometry", str(hex_file), "--pose", "0.1,0,1.1,5,0,10"]) == 0
    out = capsys.readouterr().out
    pose = np.array([0.1, 0.0, 1.1, np.deg2rad(5.0), 0.0, np.deg2rad(10.0)])
    jv = casing.jacobians(hexapod(), pose).J_v
    matrix = out.split("m/s and rad/s):")[1]
    np.testing.assert_allclose(np.reshape(numbers(matrix), (6, 6)), jv, atol=1e-6)
    assert "vx, vy, vz, ωx, ωy, ωz" in out
    assert main(["info", "--geometry", str(hex_file), "--pose", "1,2,3"]) == 2
    assert "X,Y,Z,ROLL,PITCH,YAW (6 numbers)" in capsys.readouterr().err


def test_design_sweep_of_a_hexapod(hex_file, tmp_path, capsys):
    out = tmp_path / "d"
    args = ["design", "--geometry", str(hex_file), "--param", "platform_radius=0.4:0.8:3"]
    args += ["--param", "legs.stroke.max=1.4:1.6:2", "--constraint", "reachable_fraction>=0.5"]
    assert main([*args, *FLAGS, "--out", str(out), "-q"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    # The swept ranges as given (mutation pass 4: a key of them renamed).
    assert summary["params"] == [
        {"name": "platform_radius", "low": 0.4, "high": 0.8, "count": 3},
        {"name": "legs.stroke.max", "low": 1.4, "high": 1.6, "count": 2},
    ]
    family = Family(hexapod(), ["platform_radius", "legs.stroke.max"])
    values = [
        [d["values"]["platform_radius"], d["values"]["legs.stroke.max"]] for d in summary["designs"]
    ]
    assert len(values) == 6
    sweep = design_sweep(family, values, **AXES)
    for d, rec in enumerate(summary["designs"]):
        got = np.array([np.nan if v is None else v for v in rec["reductions"].values()])
        np.testing.assert_array_equal(got, sweep.reductions[d])
    best = summary["best"]
    feasible = [d for d in summary["designs"] if d["feasible"]]
    assert best["reductions"]["rot.gci"] == max(d["reductions"]["rot.gci"] for d in feasible)
    chosen = casing.load(out / "machine.toml")
    assert chosen == family.geometry(list(best["values"].values()))
    assert {"objective.png", "design.nc", "summary.md"} <= {p.name for p in out.iterdir()}
    assert "platform_radius (m)" in (out / "summary.md").read_text()


def test_design_compares_machine_files_and_refuses_a_mix(hex_file, tmp_path, capsys):
    other = tmp_path / "other.toml"
    other.write_text(
        casing.machines.stewart_radial(
            1.0, 0.5, 0.2, 0.3, stroke=(0.7, 1.5), max_rate=0.1
        ).to_toml()
    )
    out = tmp_path / "c"
    geos = ["--geometry", str(hex_file), "--geometry", str(other)]
    assert main(["design", *geos, *FLAGS, "--out", str(out)]) == 0
    assert "a stewart machine, 2 designs" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["mode"] == "compare" and len(summary["designs"]) == 2
    osc = tmp_path / "osc.toml"
    casing.Geometry.default().to_file(osc)
    assert main(["design", "--geometry", str(hex_file), "--geometry", str(osc), *FLAGS]) == 2
    assert "one kind" in capsys.readouterr().err
    assert main(["design", "--geometry", str(hex_file), "--param", "E.x=1:2", *FLAGS]) == 2
    assert "unknown parameter" in capsys.readouterr().err


def test_info_of_a_3rps_prints_its_parasitic_motion(tmp_path, capsys):
    tri = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    path = tmp_path / "tri.toml"
    path.write_text(tri.to_toml())
    assert main(["info", "--geometry", str(path), "--pose", "0.9,5,-3"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("platform pose"))
    full = casing.platform_pose(tri, [0.9, np.deg2rad(5.0), np.deg2rad(-3.0)])
    got = numbers(line)
    np.testing.assert_allclose(got[:3], full[:3], atol=1e-6)
    np.testing.assert_allclose(got[3:], np.rad2deg(full[3:]), atol=1e-6)
    assert abs(full[0]) > 1e-4 and "ż, roll̇, pitcḣ" in out
