"""The neutral pose in the geometry file (``[neutral]``, ``Geometry.neutral``):
the report's slice belongs to the geometry and the workspace. ``--at`` wins
over the file, the file over the middle of each axis; a neutral value outside
the workspace is not used (the summary says so); the l5 study's pitch range
goes through the slice's z, roll and yaw."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest
from reference import oscillator as ref

import casing
from casing.cli import main
from casing.report import Workspace, parse_axis, write_report

pytest.importorskip("matplotlib")
pytest.importorskip("xarray")

GEO = casing.Geometry.default()
NEUTRAL = "\n[neutral]\nz = 1.35\npitch = 0.08726646259971647\n"  # 5 degrees


def with_neutral(neutral):
    return casing.Geometry(*GEO.arrays(), l5=GEO.l5, names=GEO.names, neutral=neutral)


def workspace(z="0.9:1.5:5", roll="-5:5:3"):
    return Workspace(
        z=parse_axis(z, "m"),
        roll=parse_axis(roll, "deg"),
        pitch=parse_axis("-10:10:5", "deg"),
        yaw=parse_axis("-5:5:3", "deg"),
    )


def test_the_file_keeps_the_neutral_pose():
    geo = casing.Geometry.from_toml(GEO.to_toml() + NEUTRAL)
    assert geo.neutral == {"z": 1.35, "pitch": np.deg2rad(5.0)}
    assert list(geo.neutral) == ["z", "pitch"]  # axis order
    assert GEO.neutral is None
    assert geo != GEO and geo == with_neutral({"pitch": np.deg2rad(5.0), "z": 1.35})
    again = casing.Geometry.from_toml(geo.to_toml())
    assert again == geo and again.neutral == geo.neutral
    assert "[neutral]" in geo.to_toml() and "[neutral]" not in GEO.to_toml()
    assert pickle.loads(pickle.dumps(geo)) == geo  # Dask workers get it whole
    assert "neutral" in repr(geo) and "neutral" in geo._repr_html_()
    assert geo.without_l5().neutral == geo.neutral
    d = geo.neutral
    d["z"] = 0.0  # a copy: the geometry is immutable
    assert geo.neutral["z"] == 1.35


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ("[neutral]\nheight = 1.0\n", r"neutral\.height: unknown key"),
        ("[neutral]\nz = true\n", r"neutral\.z: expected a number"),
        ("[neutral]\nz = [1.0]\n", r"neutral\.z: expected a number"),
        ("[neutral]\nz = nan\n", r"neutral\.z is nan"),
        ("neutral = 1.0\n", r"neutral: expected a \[neutral\] table"),
    ],
)
def test_bad_neutral_tables_name_the_file_and_key(table, message):
    text = table + GEO.to_toml()  # first, so that a bare key is top-level
    with pytest.raises(ValueError, match=message) as info:
        casing.Geometry.from_toml(text, source="mine.toml")
    assert "mine.toml" in str(info.value)


def test_bad_neutral_arguments():
    with pytest.raises(ValueError, match="'height' is not a pose coordinate"):
        with_neutral({"height": 1.0})
    with pytest.raises(TypeError, match="neutral must be a mapping"):
        with_neutral([1.0, 0.0, 0.0, 0.0])
    with pytest.warns(casing.UnitWarning, match=r"neutral\.pitch.*degrees"):
        with_neutral({"pitch": 5.0})  # 5 rad: degrees meant?
    with pytest.warns(casing.UnitWarning, match=r"neutral\.z.*millimetres"):
        with_neutral({"z": 1200.0})


def test_the_report_slices_at_the_geometrys_neutral_pose(tmp_path):
    geo = with_neutral({"z": 1.35, "pitch": np.deg2rad(5.0)})
    s = write_report(tmp_path / "r", geo, workspace(), html=False).summary
    assert s["maps"]["z_m"] == pytest.approx(1.35)  # not the middle, 1.2 m
    assert s["maps"]["roll_yaw_at_pitch_deg"] == pytest.approx(5.0)
    assert s["maps"]["pitch_yaw_at_roll_deg"] == 0.0
    assert s["maps"]["sources"] == {
        "z": "geometry",
        "roll": "middle",
        "pitch": "geometry",
        "yaw": "middle",
    }
    assert s["neutral"]["z_m"] == pytest.approx(1.35)
    assert s["maps"]["notes"] == []
    md = (tmp_path / "r" / "summary.md").read_text(encoding="utf-8")
    assert "z, pitch from the geometry's neutral pose" in md
    assert casing.Geometry.from_file(tmp_path / "r" / "geometry.toml") == geo


def test_a_neutral_pose_outside_the_workspace_is_not_used_and_said(tmp_path):
    geo = with_neutral({"z": 0.8, "pitch": np.deg2rad(4.0)})
    s = write_report(tmp_path / "r", geo, workspace(), html=False).summary
    assert s["maps"]["z_m"] == pytest.approx(1.2)  # the middle: 0.8 m is outside 0.9-1.5
    assert s["maps"]["sources"]["z"] == "middle"
    # 4 degrees lies within the pitch axis but not on it: the nearest, said
    assert s["maps"]["roll_yaw_at_pitch_deg"] == pytest.approx(5.0)
    notes = " ".join(s["maps"]["notes"])
    assert "neutral z 0.8 m is outside" in notes and "z = 1.2 m" in notes
    assert "neutral pitch 4 deg is not on the grid" in notes
    md = (tmp_path / "r" / "summary.md").read_text(encoding="utf-8")
    assert "neutral z 0.8 m is outside" in md


def test_cli_reads_the_neutral_pose_and_at_overrides_it(tmp_path, capsys):
    path = tmp_path / "big.toml"
    path.write_text(GEO.to_toml() + NEUTRAL, encoding="utf-8")
    args = ["report", "--geometry", str(path), "--z", "0.9:1.5:5", "--roll", "-5:5:3",
            "--pitch", "-10:10:5", "--yaw", "-5:5:3", "--no-html", "-q"]  # fmt: skip
    # --at wins, axis by axis: pitch from the flag, z from the file
    assert main([*args, "--at", "pitch=-5", "--out", str(tmp_path / "a")]) == 0
    s = json.loads((tmp_path / "a" / "summary.json").read_text(encoding="utf-8"))
    assert s["maps"]["z_m"] == pytest.approx(1.35)
    assert s["maps"]["roll_yaw_at_pitch_deg"] == pytest.approx(-5.0)
    assert s["maps"]["sources"] == {
        "z": "geometry",
        "roll": "middle",
        "pitch": "at",
        "yaw": "middle",
    }


def brute_pitch_range(l5, z, roll, step_deg=0.002):
    """The reachable pitch interval around 0 at (z, roll, ·, 0), by the
    reference IK on a dense pitch grid: within one step of the truth."""
    pitch = np.deg2rad(np.arange(-89.0, 89.0 + step_deg / 2, step_deg))
    poses = np.zeros((len(pitch), 4))
    poses[:, 0], poses[:, 1], poses[:, 2] = z, roll, pitch
    lengths = ref.inverse_kinematics_l5(
        GEO.base, GEO.platform, GEO.l5.anchor, GEO.l5.direction, poses, np.full(len(pitch), l5)
    )
    ok = np.all((GEO.stroke[:, 0] <= lengths) & (lengths <= GEO.stroke[:, 1]), axis=1)
    i0 = int(np.argmin(np.abs(pitch)))
    assert ok[i0]
    lo = hi = i0
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < len(pitch) - 1 and ok[hi + 1]:
        hi += 1
    return pitch[lo], pitch[hi]


def test_the_l5_study_goes_through_the_slice(tmp_path):
    # a roll axis without 0: the pitch range is taken at the slice's roll (6°),
    # not at roll 0, outside the workspace
    ws = Workspace(
        z=parse_axis("0.7:0.9:3", "m"),
        roll=parse_axis("4:8:3", "deg"),
        pitch=parse_axis("-10:10:3", "deg"),
        yaw=parse_axis("-5:5:3", "deg"),
    )
    values = parse_axis("0.2:0.4:3", "m")
    s = write_report(tmp_path / "r", workspace=ws, l5=values, html=False).summary
    r = s["l5"]
    assert (r["z_m"], r["roll_deg"], r["pitch_deg"], r["yaw_deg"]) == pytest.approx(
        (0.8, 6.0, 0.0, 0.0)
    )
    step = np.deg2rad(0.002)
    for x, lo, hi in zip(r["l5_m"], r["pitch_min_deg"], r["pitch_max_deg"], strict=True):
        want_lo, want_hi = brute_pitch_range(x, 0.8, np.deg2rad(6.0))
        assert want_lo - step <= np.deg2rad(lo) <= want_lo + 1e-12
        assert want_hi - 1e-12 <= np.deg2rad(hi) <= want_hi + step
        # and not the range at roll 0 (it differs by more than the step here)
        at0 = brute_pitch_range(x, 0.8, 0.0)
        assert abs(np.deg2rad(hi - lo) - (at0[1] - at0[0])) > 10 * step
    md = (tmp_path / "r" / "summary.md").read_text(encoding="utf-8")
    assert "at roll 6°, yaw 0°" in md
