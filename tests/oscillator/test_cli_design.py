"""``casing design``: files, numbers equal to the API, bad flags exit 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

import casing
from casing.cli import main
from casing.design import Family, design_sweep

WS = ["--z", "0.6:1:3", "--roll=-10:10:3", "--pitch=-10:10:5", "--yaw=-15:15:3"]
AXES = {
    "z": np.linspace(0.6, 1, 3),
    "roll": np.deg2rad(np.linspace(-10, 10, 3)),
    "pitch": np.deg2rad(np.linspace(-10, 10, 5)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 3)),
}


def test_a_sweep_writes_its_files_with_the_api_numbers(tmp_path, capsys):
    out = tmp_path / "d"
    argv = ["design", "--param", "E.x=1.4:1.7:4", "--param", "E.z=0.2:0.4:3", "-q"]
    argv += ["--constraint", "reachable_fraction>=0.5", "--out", str(out), *WS]
    assert main(argv) == 0
    names = {p.name for p in out.iterdir()}
    want = {"summary.json", "summary.md", "geometry.toml", "design.nc", "objective.png"}
    assert want | {"compare_maps.png"} <= names
    import matplotlib.image

    assert matplotlib.image.imread(out / "compare_maps.png").shape[2] in (3, 4)
    s = json.loads((out / "summary.json").read_text())
    x, z = np.meshgrid(np.linspace(1.4, 1.7, 4), np.linspace(0.2, 0.4, 3), indexing="ij")
    family = Family(casing.Geometry.default(), ["E.x", "E.z"])
    sweep = design_sweep(family, np.c_[x.ravel(), z.ravel()], **AXES)
    got = [d["reductions"]["rot.gci"] for d in s["designs"]]
    assert got == sweep["rot.gci"].tolist()
    ok = sweep["reachable_fraction"] >= 0.5
    best = int(np.argmax(np.where(ok, sweep["rot.gci"], -np.inf)))
    assert s["best"]["values"] == {"E.x": x.ravel()[best], "E.z": z.ravel()[best]}
    geo = casing.Geometry.from_file(out / "geometry.toml")
    assert geo == family.geometry(sweep.values[best])


def test_optimize_and_compare(tmp_path):
    out = tmp_path / "o"
    argv = ["design", "--param", "E.x=1.3:1.8", "--optimize", "--generations", "3", "-q"]
    assert main([*argv, "--out", str(out), *WS]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["mode"] == "optimize" and s["best"] is not None
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    geo = casing.Geometry.default()
    geo.to_file(a)
    Family(geo, ["E.x"]).geometry([1.6]).to_file(b)
    assert (
        main(
            [
                "design",
                "--geometry",
                str(a),
                "--geometry",
                str(b),
                "-q",
                "--out",
                str(tmp_path / "c"),
                *WS,
            ]
        )
        == 0
    )
    c = json.loads((tmp_path / "c" / "summary.json").read_text())
    assert [d["geometry"] for d in c["designs"]] == [str(a), str(b)]


@pytest.mark.parametrize(
    ("flags", "named"),
    [
        (["--param", "E.x"], "--param"),
        (["--param", "E.q=1:2"], "'E.q'"),
        (["--param", "E.x=2:1"], "--param E.x"),
        (["--param", "E.x=1.4:1.7:0"], "COUNT >= 1"),
        (["--param", "E.x=1.4:1.7:-2"], "COUNT >= 1"),
        (["--param", "E.x=1.4:1.7:2.5"], "NAME=LO:HI[:COUNT]"),
        (["--param", "E.x=1.4:nan:3"], "finite LO < HI"),
        (["--param", "E.x=1.4:1.4:3"], "finite LO < HI"),
        (["--constraint", "gci>=1"], "--constraint"),
        (["--objective", "speed"], "--objective"),
        (["--roll", "0:100:3"], "--roll"),
        (["--threads", "0"], "--threads"),
    ],
)
def test_bad_flags_exit_2_naming_the_flag(tmp_path, capsys, flags, named):
    assert main(["design", *flags, "--out", str(tmp_path / "x"), *WS[:2]]) == 2
    assert named in capsys.readouterr().err


def test_a_failure_while_writing_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    """Files go into a staging folder and are moved in with summary.json last."""
    import casing.cli.design as cli_design

    out = tmp_path / "d"
    argv = ["design", "--param", "E.x=1.4:1.7:2", "-q", "--out", str(out), *WS]
    assert main(argv) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert not [n for n in before if n.startswith(".partial")]

    def fails(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(cli_design, "_compare", fails)
    argv2 = ["design", "--param", "E.x=1.5:1.8:2", "-q", "--out", str(out), *WS]
    with pytest.raises(RuntimeError, match="disk full"):
        main(argv2)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    fresh = tmp_path / "new"
    with pytest.raises(RuntimeError):
        main(["design", "--param", "E.x=1.5:1.8:2", "-q", "--out", str(fresh), *WS])
    assert not fresh.exists()


def test_the_optimiser_reports_progress_per_generation(tmp_path, monkeypatch):
    import casing.cli.design as cli_design

    calls = []

    class Bar:
        def __init__(self, label, unit="poses"):
            pass

        def __call__(self, done, total):
            calls.append((done, total))

        def close(self):
            pass

    monkeypatch.setattr(cli_design, "ProgressBar", Bar)
    argv = ["design", "--param", "E.x=1.4:1.7", "--optimize", "--generations", "3"]
    argv += ["--population", "4", "--seed", "1", "--out", str(tmp_path / "o"), *WS]
    assert main(argv) == 0
    assert calls == [(1, 3), (2, 3), (3, 3)]
