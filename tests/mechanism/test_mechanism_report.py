"""``casing report`` of a machine file of any kind: the sections the
oscillator's report has, over the machine's own task: the ellipsoid
pictures (at the summary's slice, best and worst poses), the guide study
of a machine with a guide (against a dense NumPy sweep of the pitch and
the reductions' reference; the oscillator as a Mechanism gives its l5
study exactly), report.html (the task's axes and units, every number of
the summary), and a note where a section does not apply (no guide)."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from reference import design as dref
from reference import mechanism as ref

import casing
from casing.cli import main
from casing.mechanism import Guide
from casing.report.machine import NO_GUIDE, write_mechanism_report
from casing.report.machine_guide import guide_study, held_at, pitch_range
from casing.report.workspace import AxisSpec

pytest.importorskip("matplotlib")
pytest.importorskip("xarray")
pytest.importorskip("netCDF4")
pytest.importorskip("bokeh")

RADIAL = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
#: Leg 1's base joint rides on a vertical guide: (1, 0, -0.2) + s (0, 0, 1).
GUIDE = Guide((1.0, 0.0, -0.2), (0.0, 0.0, 1.0), (0.0, 0.4), 0.05, (0,))
GUIDED = casing.Mechanism(
    "stewart", RADIAL.base, RADIAL.platform, RADIAL.stroke, RADIAL.max_rate, guides=[GUIDE]
)
AXES = {
    "x": AxisSpec(0.0, 0.0, 1, "m"),
    "y": AxisSpec(0.0, 0.0, 1, "m"),
    "z": AxisSpec(1.0, 1.2, 3, "m"),
    "roll": AxisSpec(-10.0, 10.0, 3, "deg"),
    "pitch": AxisSpec(0.0, 0.0, 1, "deg"),
    "yaw": AxisSpec(-15.0, 15.0, 3, "deg"),
}
POSITIONS = AxisSpec(0.0, 0.4, 3, "m")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep")
    return write_mechanism_report(out, GUIDED, AXES, source="guided.toml", l5=POSITIONS)


def test_the_files_and_the_notes(report):
    names = set(report.files)
    assert {"ellipsoids_trans.png", "ellipsoids_rot.png", "guide_pitch.png", "report.html"} <= names
    assert names == {p.name for p in report.out.iterdir()}
    s = json.loads((report.out / "summary.json").read_text())
    assert s["guide"]["guide"] == 1 and s["guide"]["positions_m"] == [0.0, 0.2, 0.4]
    assert not any("guide" in n or "ellipsoid" in n or "html" in n for n in s["not_shown"])
    assert "Guide 1 study (3 positions)" in (report.out / "summary.md").read_text()


def test_the_ellipsoids_are_at_the_summarys_poses(report):
    """The best M_R pose the summary names is the grid's, and the ellipsoid
    drawn there has the grid's singular values."""
    from casing.report.machine_ellipsoids import mechanism_panels

    g = report.grid
    held = {n: report.summary["workspace"]["slice"][n] for n in g.axes}
    slice_panel, best, worst = mechanism_panels(g, "rot", held)
    k = np.unravel_index(np.nanargmax(g.rot.index), g.shape)
    np.testing.assert_array_equal(
        best.pose, [a[i] for a, i in zip(g.axes.values(), k, strict=True)]
    )
    rec = report.summary["rot"]["best"]
    assert rec["z_m"] == best.pose[2] and math.isclose(rec["yaw_deg"], np.rad2deg(best.pose[5]))
    assert best.index == rec["index"]
    e = casing.ellipsoid(GUIDED, best.pose, "rot")
    np.testing.assert_array_equal(e.semi_axes, g.rot.singular_values[k])
    np.testing.assert_array_equal(slice_panel.pose, [0.0, 0.0, 1.1, 0.0, 0.0, 0.0])
    assert worst.index == report.summary["rot"]["worst"]["index"]


def _reachable_pitch(s: float, pitches: np.ndarray, at: dict[str, float]) -> np.ndarray:
    """Every leg within its stroke at the slice with pitch varied: the NumPy
    reference, leg 1's base joint at A + s u."""
    base = np.array(RADIAL.base)
    base[0] = np.array(GUIDE.anchor) + s * np.array(GUIDE.direction)
    out = []
    for p in pitches:
        q = [at["x"], at["y"], at["z"], at["roll"], p, at["yaw"]]
        r, o = ref.stewart_pose(q)
        lengths = ref.lengths(base, RADIAL.platform, r, o)
        out.append(((RADIAL.stroke[:, 0] <= lengths) & (lengths <= RADIAL.stroke[:, 1])).all())
    return np.array(out)


def test_the_pitch_range_is_a_dense_sweeps(report):
    g = report.summary["guide"]
    at = {n: float(v) for n, v in report.summary["workspace"]["slice"].items()}
    pitches = np.deg2rad(np.arange(-89.0, 89.0001, 0.02))
    for s, lo, hi in zip(g["positions_m"], g["pitch_min_deg"], g["pitch_max_deg"], strict=True):
        inside = _reachable_pitch(s, pitches, at)
        # the interval around the slice's pitch (0)
        zero = int(np.argmin(np.abs(pitches)))
        assert inside[zero]
        left = zero
        while left > 0 and inside[left - 1]:
            left -= 1
        right = zero
        while right < len(pitches) - 1 and inside[right + 1]:
            right += 1
        step = 0.02
        assert np.rad2deg(pitches[left]) - step <= lo <= np.rad2deg(pitches[left]) + 1e-9
        assert np.rad2deg(pitches[right]) - 1e-9 <= hi <= np.rad2deg(pitches[right]) + step


def test_the_gci_and_mean_index_are_the_references(report):
    """Per position: the grid at the slice's height with the guide held
    there, reduced by the NumPy reference; the mean M_R on ranges over
    every position's grid."""
    g = report.summary["guide"]
    height = report.summary["workspace"]["slice"]["z"]
    axes = {n: a for n, a in report.grid.axes.items()}
    axes["z"] = np.array([height])
    grids = [casing.manipulability_grid(held_at(GUIDED, s), **axes) for s in g["positions_m"]]
    vols = np.concatenate([x.rot.volume[x.reachable] for x in grids])
    isos = np.concatenate([x.rot.isotropy[x.reachable] for x in grids])
    ranges = (vols.min(), vols.max(), isos.min(), isos.max())
    for k, x in enumerate(grids):
        parts = {
            "rot": {
                "singular_values": x.rot.singular_values,
                "volume": x.rot.volume,
                "isotropy": x.rot.isotropy,
                "index": dref.index_on_ranges(x.rot.volume, x.rot.isotropy, ranges),
            }
        }
        want = dref.reductions(x.reachable, x.singular, parts)
        np.testing.assert_allclose(g["gci_rot"][k], want["rot.gci"], rtol=1e-12)
        np.testing.assert_allclose(g["mean_rot_index"][k], want["rot.mean_index"], rtol=1e-12)
        assert g["reachable_fraction"][k] == want["reachable_fraction"]


def test_the_oscillator_as_a_mechanism_gives_its_l5_study():
    from casing.report.l5 import l5_study

    geo = casing.Geometry.default()
    j = geo.l5
    m = casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate,
        guides=[Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))],
    )  # fmt: skip
    values = np.linspace(*j.stroke, 3)
    angles = np.deg2rad(np.linspace(-20.0, 20.0, 3))
    axes = {"roll": angles, "pitch": angles, "yaw": angles}
    want = l5_study(geo, values, axes, z=0.8)
    got = guide_study(
        m, values, {"z": np.array([0.8]), **axes}, {"z": 0.8, **dict.fromkeys(axes, 0.0)}
    )
    for f in ("pitch_min", "pitch_max", "gci_rot", "mean_rot_index", "reachable_fraction"):
        np.testing.assert_array_equal(getattr(got, f), getattr(want, f), err_msg=f)
    assert got.mid_pitch_range == want.mid_pitch_range
    assert got.mid_maximises_pitch_range == want.mid_maximises_pitch_range


def test_a_pose_out_of_reach_has_no_pitch_range():
    lo, hi = pitch_range(GUIDED, {"x": 0, "y": 0, "z": 3.0, "roll": 0, "pitch": 0, "yaw": 0})
    assert math.isnan(lo) and math.isnan(hi)


def test_the_page_holds_the_tasks_axes_and_every_summary_number(report):
    from casing.plot.explore_view import axis_meta, packed

    page = (report.out / "report.html").read_text()
    axes, fields, columns, _ = packed({"grid": report.grid})
    meta = axis_meta(axes)
    assert [a["name"] for a in meta] == ["x", "y", "z", "roll", "pitch", "yaw"]
    assert [a["unit"] for a in meta] == ["m", "m", "m", "°", "°", "°"]
    np.testing.assert_allclose(meta[3]["values"], [-10.0, 0.0, 10.0])
    keys = [f.key for f in fields]
    assert "stroke_binding" in keys and "rot.index" in keys and "best_l5" not in keys
    # the binding leg's codes: the index of the leg of least margin, as the PNG's
    lengths = report.grid.lengths
    margins = np.minimum(lengths - RADIAL.stroke[:, 0], RADIAL.stroke[:, 1] - lengths)
    np.testing.assert_array_equal(columns[0]["stroke_binding"], margins.argmin(-1).ravel())
    for name in ("z", "roll", "yaw"):
        assert f"casing-slider-{name}" in page
    assert "casing-slider-x" not in page and "casing-slider-pitch" not in page
    s = report.summary
    cells = dict(re.findall(r'data-key="([^"]+)" data-value="([^"]+)"', page))
    assert float(cells["reductions.rot.gci"]) == s["reductions"]["rot.gci"]
    for k, v in enumerate(s["guide"]["pitch_range_deg"]):
        assert float(cells[f"guide.pitch_range_deg.{k}"]) == v
    assert float(cells["rot.best.index"]) == s["rot"]["best"]["index"]
    for key in ("ellipsoids-trans", "ellipsoids-rot", "guide-pitch", "map-rot"):
        assert f'id="casing-{key}"' in page


def test_a_machine_without_a_guide_says_so(tmp_path, capsys):
    out = tmp_path / "r"
    line = {**AXES, "roll": AxisSpec(0.0, 0.0, 1, "deg"), "yaw": AxisSpec(0.0, 0.0, 1, "deg")}
    r = write_mechanism_report(out, RADIAL, line, source="radial", html=False)  # no maps
    assert NO_GUIDE in r.summary["not_shown"] and r.summary["guide"] is None
    assert "report.html" not in r.files and not (out / "report.html").exists()
    assert "ellipsoids_rot.png" in r.files
    with pytest.raises(ValueError, match="^l5: this stewart machine has no guide"):
        write_mechanism_report(tmp_path / "s", RADIAL, AXES, source="radial", l5=POSITIONS)
    with pytest.raises(ValueError, match=r"^l5: values must lie within guide 1's stroke"):
        write_mechanism_report(
            tmp_path / "s", GUIDED, AXES, source="g", l5=AxisSpec(0.0, 0.5, 2, "m")
        )
    assert not (tmp_path / "s").exists()


def test_the_cli_runs_the_guide_study_and_refuses_a_large_page(tmp_path, capsys):
    path = tmp_path / "guided.toml"
    path.write_text(GUIDED.to_toml())
    out = tmp_path / "c"
    flags = ["--z", "1.1", "--yaw=-10:10:3", "--l5", "0:0.4:2", "--no-html"]
    assert main(["report", "--geometry", str(path), *flags, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "guide 1: pitch range at mid-stroke" in text
    assert (out / "guide_pitch.png").exists() and not (out / "report.html").exists()
    assert main(["report", "--geometry", str(path), "--z", "1.1", "--l5", "0:0.6:2"]) == 2
    assert "--l5: values must lie within guide 1's stroke [0, 0.4] m" in capsys.readouterr().err
    big = ["--z", "1.0:1.2:100", "--x=-0.1:0.1:100", "--y=-0.1:0.1:100", "--yaw=-5:5:100"]
    assert main(["report", "--geometry", str(path), *big, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "report.html" in err and "--no-html" in err
