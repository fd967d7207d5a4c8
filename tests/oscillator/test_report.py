"""``casing report`` end to end: files, figures, summary, NetCDF, exit status."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import casing
from casing.cli import main
from casing.report.files import FILES, MAPS
from casing.report.summary import PART_KEYS, POSE_KEYS, SUMMARY_KEYS

xr = pytest.importorskip("xarray")
mpimg = pytest.importorskip("matplotlib.image")

ROOT = Path(__file__).resolve().parents[2]  # the repository
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

# a small workspace: 3 × 5 × 5 × 7 poses; flags as typed, and the same axes in SI units
FLAGS = ["--z", "0.6:1.0:3", "--roll", "-10:10:5", "--pitch", "-10:10:5", "--yaw", "-15:15:7"]
AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.deg2rad(np.linspace(-10, 10, 5)),
    "pitch": np.deg2rad(np.linspace(-10, 10, 5)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 7)),
}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "out"
    assert main(["report", *FLAGS, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    return out, summary


@pytest.fixture(scope="module")
def grid():
    return casing.manipulability_grid(casing.Geometry.default(), **AXES)


def test_every_file_is_written(report):
    out, summary = report
    assert sorted(os.listdir(out)) == sorted(FILES)
    assert sorted(summary["files"]) == sorted(FILES)
    for name in FILES:
        assert (out / name).stat().st_size > 0, name


def test_pngs_decode(report):
    out, _ = report
    for name in [n for n in FILES if n.endswith(".png")]:
        data = (out / name).read_bytes()
        assert data.startswith(PNG_SIGNATURE), name
        img = mpimg.imread(out / name)
        assert img.ndim == 3 and img.shape[0] >= 300 and img.shape[1] >= 400, (name, img.shape)
        assert img.std() > 0.01, f"{name} is blank"  # something is drawn


def test_summary_has_the_documented_keys(report):
    _, s = report
    assert set(s) == set(SUMMARY_KEYS)
    for part in ("trans", "rot"):
        assert set(s[part]) == set(PART_KEYS)
        for which in ("best", "worst"):
            assert set(POSE_KEYS) <= set(s[part][which])
            assert {"index", "volume", "isotropy", "ties"} <= set(s[part][which])
    assert set(POSE_KEYS) <= set(s["neutral"])
    assert s["casing_version"] == casing.__version__
    assert s["options"] == {"constraint": "exact", "normalize_over": "reachable"}
    assert s["workspace"]["shape"] == [3, 5, 5, 7]
    assert s["workspace"]["axes"]["roll"] == {
        "start": -10.0,
        "stop": 10.0,
        "count": 5,
        "unit": "deg",
    }
    assert s["geometry"]["source"] == "default"
    assert s["poses"] == 3 * 5 * 5 * 7
    assert s["maps"] == {
        "z_m": 0.8,
        "roll_yaw_at_pitch_deg": 0.0,
        "pitch_yaw_at_roll_deg": 0.0,
        "notes": [],
        "sources": {"z": "middle", "roll": "middle", "pitch": "middle", "yaw": "middle"},
    }


def test_summary_json_is_strict(report):
    out, _ = report

    def no_constants(name):
        raise AssertionError(f"summary.json holds {name}")

    json.loads((out / "summary.json").read_text(encoding="utf-8"), parse_constant=no_constants)


def test_netcdf_equals_the_grid(report, grid):
    out, _ = report
    with xr.open_dataset(out / "grid.nc", engine="netcdf4") as ds:
        ds.load()
        xr.testing.assert_equal(ds, grid.to_xarray())  # values, dims and coords; attrs aside
        for name in ("reachable", "singular"):
            assert ds[name].dtype == bool, name
        assert casing.Geometry.from_toml(ds.attrs["geometry_toml"]) == casing.Geometry.default()
        assert ds.attrs["normalize_over"] == "reachable"
        assert ds.attrs["casing_version"] == casing.__version__


def test_best_and_worst_are_the_grid_argmax_and_argmin(report, grid):
    _, s = report
    for part in ("trans", "rot"):
        m = getattr(grid, part).index
        for which, pick in (("best", np.nanargmax), ("worst", np.nanargmin)):
            rec = s[part][which]
            expected = np.unravel_index(pick(m), m.shape)
            assert tuple(rec["grid_index"]) == tuple(int(i) for i in expected)
            assert rec["index"] == (np.nanmax(m) if which == "best" else np.nanmin(m))
            assert rec["ties"] == np.count_nonzero(m == rec["index"])
            pose = grid.pose(tuple(rec["grid_index"]))
            assert rec["z_m"] == pose[0]
            assert np.isclose(np.deg2rad(rec["roll_deg"]), pose[1], rtol=0, atol=1e-15)
            assert np.isclose(np.deg2rad(rec["yaw_deg"]), pose[3], rtol=0, atol=1e-15)


def test_means_and_counts(report, grid):
    _, s = report
    reach, sing = grid.reachable, grid.singular
    assert s["reachable_count"] == np.count_nonzero(reach)
    assert s["reachable_fraction"] == pytest.approx(reach.mean())
    assert s["singular_count"] == np.count_nonzero(sing) == 0
    for part in ("trans", "rot"):
        pg = getattr(grid, part)
        assert s[part]["mean_index"] == pytest.approx(np.mean(pg.index[reach & ~sing]))
        assert s[part]["gci"] == pytest.approx(np.mean(pg.isotropy[reach]))
        assert s[part]["normalized_count"] == np.count_nonzero(reach & ~sing)
        assert s[part]["volume_range"] == list(pg.volume_range)


def test_markdown_shows_the_numbers_and_the_figures(report):
    out, s = report
    md = (out / "summary.md").read_text(encoding="utf-8")
    assert md.startswith("# casing report")
    for spec in MAPS:
        assert f"]({spec.file})" in md
    assert f"{s['trans']['gci']:.4g}" in md
    assert f"{100 * s['reachable_fraction']:.1f} %" in md


def test_geometry_file_reads_back_and_names_the_source(tmp_path):
    geo = casing.Geometry.default()
    path = tmp_path / "mine.toml"
    geo.to_file(path)
    out = tmp_path / "out"
    args = ["report", "--geometry", str(path), "--out", str(out), "--quiet"]
    args += ["--z", "0.5:0.7:2", "--roll", "-2:2:2", "--pitch", "5", "--yaw", "-4:4:3"]
    args += ["--constraint", "paper", "--normalize-over", "all"]
    assert main(args) == 0
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert s["geometry"]["source"] == str(path)
    assert s["options"] == {"constraint": "paper", "normalize_over": "all"}
    assert casing.Geometry.from_file(out / "geometry.toml") == geo
    # the slice: the grid value nearest to the middle of each axis, the first
    # one on a tie (z 0.5 and 0.7 m, roll ±2°); no note, as nothing was asked
    assert s["maps"]["z_m"] == 0.5
    assert s["maps"]["roll_yaw_at_pitch_deg"] == 5.0
    assert s["maps"]["pitch_yaw_at_roll_deg"] == -2.0
    assert s["neutral"]["grid_index"] == [0, 0, 0, 1]
    assert s["maps"]["notes"] == []


def test_stdout_summary(tmp_path, capsys):
    out = tmp_path / "out"
    assert (
        main(
            ["report", "--z", "0.8", "--roll", "-2:2:3", "--pitch", "0", "--yaw", "0"]
            + ["--out", str(out)]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "casing report: 3 poses (1 × 3 × 1 × 1)" in text
    assert "M_T best" in text and "M_R best" in text
    assert f"wrote {len(FILES)} files to {out}" in text


def test_nothing_reachable_still_writes_a_report(tmp_path):
    out = tmp_path / "out"
    assert (
        main(
            ["report", "--z", "3", "--roll", "0", "--pitch", "0", "--yaw", "0"]
            + ["--out", str(out), "--quiet"]
        )
        == 0
    )
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert s["reachable_count"] == 0
    for part in ("trans", "rot"):
        assert s[part]["best"] is None and s[part]["worst"] is None and s[part]["gci"] is None
    assert sorted(os.listdir(out)) == sorted(FILES)


# ------------------------------------------------------------------ exit status 2

BAD_FLAGS = [
    (["--roll", "a:b:3"], "--roll: not a number: 'a'"),
    (["--roll", "-10:10:0"], "--roll: count must be a positive integer"),
    (["--yaw", "-15:15"], "--yaw: expected start:stop:count"),
    (["--z", "0.6:1.0:2.5"], "--z: count must be a positive integer"),
    (["--z", "nan"], "--z: not a finite number"),
    (["--pitch", "-90:10:3"], "--pitch: must lie strictly within ±90 degrees"),
    (["--pitch", "1:2:1"], "--pitch: count 1 needs start == stop"),
    (["--threads", "0"], "--threads: must be a positive integer"),
    (["--geometry", "no/such/file.toml"], "--geometry: "),
]


@pytest.mark.parametrize(
    ("flags", "message"), BAD_FLAGS, ids=[f[0][0] + f[0][1] for f in BAD_FLAGS]
)
def test_bad_flags_exit_2_naming_the_flag(tmp_path, capsys, flags, message):
    out = tmp_path / "out"
    assert main(["report", *flags, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("casing report: error: ")
    assert message in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--constraint", "loose"], "argument --constraint: invalid choice: 'loose'"),
        (["--normalize-over", "some"], "argument --normalize-over: invalid choice"),
        (["--threads", "two"], "argument --threads: invalid int value"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_bad_options_exit_2_from_argparse(capsys, flags, message):
    with pytest.raises(SystemExit) as exc:
        main(["report", *flags])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_bad_geometry_file_exits_2_naming_the_key(tmp_path, capsys):
    text = casing.Geometry.default().to_toml()
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("stroke = [0.45, 1.15]", "stroke = [1.2, 1.15]", 1))
    assert main(["report", "--geometry", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "--geometry:" in err and str(path) in err and "actuator[1].stroke" in err


def test_out_must_be_a_folder(tmp_path, capsys):
    path = tmp_path / "file"
    path.write_text("x")
    assert main(["report", "--out", str(path)]) == 2
    assert "--out:" in capsys.readouterr().err


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "casing", "report", *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )


def test_python_m_casing_report_bad_flag_exits_2():
    proc = _run("--yaw", "-15:15:x")
    assert proc.returncode == 2, proc.stderr
    assert "casing report: error: --yaw: count must be a positive integer" in proc.stderr
    assert proc.stdout == ""


def test_python_m_casing_report_quiet_runs_silently(tmp_path):
    proc = _run("--z", "0.8", "--roll", "-5:5:3", "--pitch", "-5:5:3", "--yaw", "0",
                "--out", str(tmp_path / "r"), "--quiet")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "" and proc.stderr == ""
    assert sorted(os.listdir(tmp_path / "r")) == sorted(FILES)


def test_import_casing_needs_no_plotting_library():
    code = (
        "import sys, casing, casing.cli, casing.report; casing.cli.build_parser(); "
        "print(sorted(m for m in ('matplotlib', 'xarray', 'netCDF4') if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"
