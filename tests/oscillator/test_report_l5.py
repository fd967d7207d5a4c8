"""``casing report --l5``: the pitch range over l5 against a brute-force
reference, the report's files and summary, the paper's claim, the flag's errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from reference import oscillator as ref

import casing
from casing.cli import main
from casing.report.files import L5_FILES, L5_PNG
from casing.report.l5 import l5_study, pitch_range
from casing.report.summary import L5_KEYS

mpimg = pytest.importorskip("matplotlib.image")

GEO = casing.Geometry.default()
L5 = GEO.l5
FLAGS = ["--z", "0.7:0.9:3", "--roll", "-10:10:5", "--pitch", "-10:10:5", "--yaw", "-15:15:5"]


def brute_pitch_range(l5, step_deg=0.002, z=0.8):
    """The reachable pitch interval around 0, by the reference IK on a dense
    pitch grid (no refinement): within one step of the truth."""
    pitch = np.deg2rad(np.arange(-89.0, 89.0 + step_deg / 2, step_deg))
    poses = np.zeros((len(pitch), 4))
    poses[:, 0], poses[:, 2] = z, pitch
    lengths = ref.inverse_kinematics_l5(
        GEO.base, GEO.platform, L5.anchor, L5.direction, poses, np.full(len(pitch), l5)
    )
    ok = np.all((GEO.stroke[:, 0] <= lengths) & (lengths <= GEO.stroke[:, 1]), axis=1)
    i0 = int(np.argmin(np.abs(pitch)))
    assert ok[i0]
    lo = i0
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    hi = i0
    while hi < len(pitch) - 1 and ok[hi + 1]:
        hi += 1
    return pitch[lo], pitch[hi]


@pytest.mark.parametrize("l5", [0.15, 0.21, 0.3, 0.43, 0.45])
def test_pitch_range_against_brute_force(l5):
    lo, hi = pitch_range(GEO, np.array([l5]))
    want_lo, want_hi = brute_pitch_range(l5)
    step = np.deg2rad(0.002)
    assert want_lo - step <= lo[0] <= want_lo + 1e-12
    assert want_hi - 1e-12 <= hi[0] <= want_hi + step
    # at each end some actuator is at a stroke limit (to the refinement's 1e-12 rad)
    for end in (lo[0], hi[0]):
        lengths = casing.inverse_kinematics(GEO, [0.8, 0.0, end, 0.0], l5)
        gap = np.min(np.abs(lengths[:, None] - GEO.stroke), axis=1).min()
        assert gap < 1e-10, (end, lengths)


def test_the_papers_claim_for_the_default_machine():
    """docs/model.md: at z = 0.8 m, roll = yaw = 0, mid-stroke does not give
    the largest pitch range; the top of the stroke does, by about 18°; the
    smallest is near l5 = 0.21 m. Checked by brute force, independently of
    casing.report.l5."""
    ranges = {x: np.subtract(*brute_pitch_range(x)[::-1]) for x in (0.15, 0.21, 0.3, 0.45)}
    deg = {x: np.rad2deg(r) for x, r in ranges.items()}
    assert deg[0.45] - deg[0.3] > 15
    assert deg[0.21] < deg[0.15] < deg[0.3] < deg[0.45]
    study = l5_study(GEO, np.linspace(0.15, 0.45, 31), casing.default_axes())
    assert not study.mid_maximises_pitch_range
    assert study.l5[np.argmax(study.pitch_range)] == 0.45
    assert abs(np.rad2deg(study.mid_pitch_range) - deg[0.3]) < 0.01


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "out"
    assert main(["report", *FLAGS, "--l5", "0.15:0.45:7", "--out", str(out), "--quiet"]) == 0
    return out, json.loads((out / "summary.json").read_text(encoding="utf-8"))


def test_report_writes_the_l5_figure_and_section(report):
    out, s = report
    assert L5_PNG in s["files"] and (out / L5_PNG).exists()
    img = mpimg.imread(out / L5_PNG)
    assert img.shape[0] >= 300 and img.std() > 0.01
    assert set(s["l5"]) == set(L5_KEYS)
    r = s["l5"]
    assert r["l5_m"] == list(np.linspace(0.15, 0.45, 7))
    assert r["mid_stroke_m"] == 0.3 and r["z_m"] == 0.8
    lo, hi = pitch_range(GEO, np.array(r["l5_m"]))
    np.testing.assert_allclose(r["pitch_min_deg"], np.rad2deg(lo), rtol=1e-15)
    np.testing.assert_allclose(r["pitch_max_deg"], np.rad2deg(hi), rtol=1e-15)
    assert r["mid_maximises_pitch_range"] is False
    assert r["largest_pitch_range"]["l5_m"] == 0.45
    # GCI of J'_R over the report's workspace at z = 0.8, one l5 at a time
    axes = {"roll": np.deg2rad(np.linspace(-10, 10, 5)), "yaw": np.deg2rad(np.linspace(-15, 15, 5))}
    axes["pitch"] = axes["roll"]
    for x, gci in zip(r["l5_m"], r["gci_rot"], strict=True):
        g = casing.manipulability_grid(GEO, z=0.8, **axes, l5=x)
        want = np.mean(np.where(np.isfinite(g.rot.isotropy), g.rot.isotropy, 0)[g.reachable])
        assert gci == pytest.approx(want, rel=1e-12)
    md = (out / "summary.md").read_text(encoding="utf-8")
    assert "## l5: pitching motion over its stroke" in md
    assert "Mid-stroke does **not** give the largest pitch range" in md
    assert f"]({L5_PNG})" in md and L5_FILES[L5_PNG] in md


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--l5", "0.1:0.45:7"], "--l5: values must lie within l5's stroke [0.15, 0.45] m"),
        (["--l5", "0.2:x:3"], "--l5: not a number"),
    ],
)
def test_bad_l5_flags_are_usage_errors(tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    assert main(["report", *FLAGS, *extra, "--out", str(out), "--quiet"]) == 2
    assert message in capsys.readouterr().err


def test_l5_flag_needs_a_geometry_with_an_l5(tmp_path, capsys):
    path = tmp_path / "fixed.toml"
    GEO.without_l5().to_file(path)
    args = ["report", *FLAGS, "--geometry", str(path), "--l5", "stroke", "--out", str(tmp_path)]
    assert main(args) == 2
    assert "--l5: the geometry has no l5 actuator" in capsys.readouterr().err
