"""The command line refuses what it cannot do, from the flags, before allocating."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

import casing
from casing.cli import main
from casing.report import REPORT_BYTES_PER_POSE, check_size
from casing.report.workspace import MAX_COUNT, Workspace

ROOT = Path(__file__).resolve().parents[2]


def casing_under_limit(
    args: list[str], limit_mb: int, cwd: Path
) -> subprocess.CompletedProcess[str]:
    """``python -m casing ARGS`` with ``RLIMIT_AS`` at ``limit_mb`` MB."""
    code = (
        "import resource, runpy, sys\n"
        f"resource.setrlimit(resource.RLIMIT_AS, ({limit_mb} << 20, {limit_mb} << 20))\n"
        f"sys.argv = ['casing', *{args!r}]\n"
        "runpy.run_module('casing', run_name='__main__')\n"
    )
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=cwd
    )


def test_a_huge_axis_exits_2_quickly_without_allocating(tmp_path):
    # Before: the axis was built (and copied) before the grid's size was
    # checked; 10^9 values grew the process to 22 GB.
    t0 = time.monotonic()
    out = tmp_path / "r"
    proc = casing_under_limit(
        ["report", "--z", "0.8:0.9:1000000000", "--out", str(out)], limit_mb=1500, cwd=tmp_path
    )
    assert proc.returncode == 2, proc.stderr
    assert time.monotonic() - t0 < 30
    err = proc.stderr
    assert err.startswith("casing report: error: workspace too large: ")
    assert "--z (1,000,000,000)" in err and "poses" in err
    assert not out.exists()


def test_the_size_check_names_the_largest_axes_first():
    ws = Workspace.parse(z="0.6:1:3", roll="-10:10:2000", pitch="0", yaw="-15:15:4000")
    with pytest.raises(MemoryError) as exc:
        check_size(ws, limit=10**9)
    msg = str(exc.value)
    assert f"{3 * 2000 * 4000:,} poses" in msg
    assert msg.endswith("give fewer values to --yaw (4,000), --roll (2,000), --z (3)")
    check_size(ws, limit=ws.poses * REPORT_BYTES_PER_POSE)  # exactly enough
    check_size(ws, limit=None)  # memory unknown


def test_the_report_estimate_covers_the_grid():
    assert REPORT_BYTES_PER_POSE > casing.grid_bytes_per_pose()


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--z", f"0.8:0.9:{MAX_COUNT + 1}"], f"--z: count must be at most {MAX_COUNT:,}"),
        (["--yaw", "0:1:" + "9" * 5000], "--yaw: count must be a positive integer"),
        (["--roll", "0:1:-" + "9" * 400], "--roll: count must be a positive integer"),
        (
            ["--threads", "1000000"],
            f"--threads: must be a positive integer of at most {casing.MAX_THREADS}",
        ),
        (["--threads", "9" * 30], "--threads: must be a positive integer"),
    ],
)
def test_bad_counts_exit_2_naming_the_flag(tmp_path, capsys, flags, message):
    out = tmp_path / "r"
    assert main(["report", *flags, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert len(err) < 400  # the value is cut, not printed whole
    assert not out.exists()


BAD_TOML = {
    "400-digit integer": ("max_rate = 0.1", "max_rate = " + "9" * 400, "actuator[0].max_rate"),
    "deep nesting": (
        "max_rate = 0.1",
        "max_rate = " + "[" * 5000 + "]" * 5000,
        "nested too deeply",
    ),
    "actuator integers": (
        None,
        "actuator = [1, 2, 3, 4]\n",
        "actuator[0]: expected an [[actuator]] table",
    ),
    "long integer": ("max_rate = 0.1", "max_rate = " + "9" * 5000, "not valid TOML"),
    "name not a string": ('name = "l1"', "name = 1", "actuator[0].name"),
}


@pytest.mark.parametrize("case", BAD_TOML)
@pytest.mark.parametrize("command", ["info", "report"])
def test_bad_geometry_files_exit_2_naming_the_key(tmp_path, capsys, case, command):
    old, new, message = BAD_TOML[case]
    text = casing.Geometry.default().to_toml()
    text = new if old is None else text.replace(old, new, 1)
    path = tmp_path / "g.toml"
    path.write_text(text)
    args = [command, "--geometry", str(path)]
    if command == "report":
        args += ["--out", str(tmp_path / "r"), "--quiet"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"casing {command}: error: --geometry: {path}" in err and message in err
    assert "Traceback" not in err


def test_geometry_files_are_read_up_to_a_megabyte(tmp_path, capsys):
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (1 << 20) + "\n")
    assert main(["info", "--geometry", str(big)]) == 2
    assert "larger than 1048576 bytes" in capsys.readouterr().err
    # /dev/zero never ends; the read stops at the cap.
    assert main(["info", "--geometry", "/dev/zero"]) == 2
    assert "larger than" in capsys.readouterr().err


def test_a_binary_geometry_file_exits_2(tmp_path, capsys):
    path = tmp_path / "g.toml"
    path.write_bytes(b"\xff\xfe\x00")
    assert main(["info", "--geometry", str(path)]) == 2
    assert "not UTF-8" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("param", "message"),
    [
        ("E.x=1:2:0", "--param E.x: need finite LO < HI and COUNT >= 1, got '1:2:0'"),
        ("E.x=1:2:-3", "--param E.x: need finite LO < HI and COUNT >= 1, got '1:2:-3'"),
        ("E.x=2:1:3", "--param E.x: need finite LO < HI and COUNT >= 1, got '2:1:3'"),
        ("E.x=1:2:1.5", "--param: expected NAME=LO:HI[:COUNT], got 'E.x=1:2:1.5'"),
        ("E.x=1:2:" + "9" * 5000, "--param: expected NAME=LO:HI[:COUNT], got 'E.x=1:2:999"),
        ("x" * 500 + "=1:2:0", "--param xxx"),
        ("E.x=1:2:1" + "0" * 1000, "too large: the sweep of about 10^1000 designs"),
    ],
)
def test_bad_design_counts_exit_2_naming_the_flag(tmp_path, capsys, param, message):
    out = tmp_path / "d"
    assert main(["design", "--param", param, "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("casing design: error: ") and message in err, err
    assert len(err) < 400  # the value is cut, not printed whole
    assert not out.exists()
