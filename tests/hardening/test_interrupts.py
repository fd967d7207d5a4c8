"""Ctrl-C during ``casing report``: a real SIGINT at each stage.

Each case runs ``casing report`` in a subprocess over a folder that holds an
earlier report and a file of the user's, waits until the process is inside
one stage (the grid, the drawing, the NetCDF writer, the final moves) and
sends SIGINT. The command must exit 130 within seconds, and the folder must
hold either the earlier report, untouched, or the new one, whole (only when
the signal came during the final moves), never a mix, and no staging folder.

Where a stage is reached is shown by wrapping one function in the subprocess
(it prints a marker and pauses, so that the signal lands inside the stage);
in the NetCDF case the pause is inside xarray's file lock, where a
``KeyboardInterrupt`` used to hang the process.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from casing.cli import main
from casing.report.files import FILES, SUMMARY_JSON

pytest.importorskip("xarray")
pytest.importorskip("matplotlib")

OLD = ["--z", "0.8", "--roll", "-5:5:3", "--pitch", "0", "--yaw", "0"]
NEW = ["--z", "0.8", "--roll", "0", "--pitch", "-5:5:3", "--yaw", "0"]
USER_FILE = "my-notes.txt"

#: Per stage: code run in the subprocess before the command, wrapping one
#: function so that it prints MARK and pauses inside the stage.
HOOKS = {
    "grid": """
import casing.report as r
real = r.manipulability_grid
def grid(*a, progress=None, **k):
    def slab(done, total):
        mark()
    return real(*a, progress=slab, **k)
r.manipulability_grid = grid
""",
    "drawing": """
import matplotlib.figure as f
real = f.Figure.savefig
saved = []
def savefig(self, *a, **k):
    saved.append(1)
    if len(saved) == 3:  # two pictures are written
        mark()
    return real(self, *a, **k)
f.Figure.savefig = savefig
""",
    "netcdf": """
import traceback
from xarray.backends import locks
real = locks.CombinedLock.acquire
def acquire(self, *a, **k):
    got = real(self, *a, **k)
    # with the lock held, once the store is open and the data is going in
    if any(f.name == "dump_to_store" for f in traceback.extract_stack()):
        mark()
    return got
locks.CombinedLock.acquire = acquire
""",
    "commit": """
import os
real = os.replace
def replace(src, dst, *a, **k):
    if ".partial-" in str(src):
        mark()
    return real(src, dst, *a, **k)
os.replace = replace
""",
}

#: Every script starts with SIGINT raising KeyboardInterrupt, as in a
#: terminal: a test run started in the background (``nohup ... &``) hands its
#: children an ignored SIGINT, which Python would keep.
PRELUDE = """
import signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
marked = []
def mark():
    if not marked:
        marked.append(1)
        print("MARK", file=sys.stderr, flush=True)
        time.sleep(1.0)  # the signal comes 0.1 s after MARK: a margin for a busy machine
"""

COMMAND = """
from casing.cli import main
sys.exit(main(sys.argv[1:]))
"""

LIBRARY = """
from casing.report import write_report
from casing.report.workspace import Workspace
ws = Workspace.parse(z="0.8", roll="0", pitch="-5:5:3", yaw="0")
try:
    write_report(sys.argv[1], workspace=ws)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
"""


@pytest.fixture(scope="module")
def old_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("old") / "report"
    assert main(["report", *OLD, "--out", str(out), "--quiet"]) == 0
    (out / USER_FILE).write_text("mine\n")
    return out


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Name -> (inode, mtime_ns) of every entry."""
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in folder.iterdir()}


def interrupt(
    script: str, args: list[str], cwd: Path, signum: int = signal.SIGINT
) -> tuple[int, str, str, float]:
    """Runs ``script`` with ``args``, sends ``signum`` once it prints MARK;
    returns the exit status, stdout, stderr and the seconds from the signal
    to the exit."""
    proc = subprocess.Popen(
        [sys.executable, "-c", script, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
    )
    assert proc.stderr is not None
    err = []
    for line in proc.stderr:
        err.append(line)
        if line.strip() == "MARK":
            break
    else:
        proc.wait()
        pytest.fail(f"the stage was never reached: {''.join(err)}")
    time.sleep(0.1)
    proc.send_signal(signum)
    sent = time.monotonic()
    try:
        out, rest = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("casing report hung after SIGINT")
    return proc.returncode, out, "".join(err) + rest, time.monotonic() - sent


def no_staging_left(folder: Path) -> None:
    parent = folder.parent
    left = [p for p in parent.rglob("*") if ".partial-" in p.name]
    assert not left, left


@pytest.mark.parametrize(
    ("stage", "signum", "message"),
    [
        ("grid", signal.SIGINT, "interrupted"),
        ("drawing", signal.SIGINT, "interrupted"),
        ("netcdf", signal.SIGINT, "interrupted"),
        ("drawing", signal.SIGTERM, "terminated"),  # handled like Ctrl-C, status 143
    ],
)
def test_a_signal_before_the_commit_leaves_the_old_report(
    stage, signum, message, old_report, tmp_path
):
    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    before = snapshot(out)
    script = PRELUDE + HOOKS[stage] + COMMAND
    args = ["report", *NEW, "--out", str(out)]
    status, _, err, seconds = interrupt(script, args, tmp_path, signum)
    assert status == 128 + signum, err
    assert f"casing report: {message}" in err
    assert seconds < 5, f"{seconds:.1f} s from the signal to the exit"
    assert snapshot(out) == before  # the old report, untouched
    no_staging_left(out)


def test_ctrl_c_into_a_new_folder_leaves_no_folder(tmp_path):
    out = tmp_path / "report"
    script = PRELUDE + HOOKS["netcdf"] + COMMAND
    status, _, err, _ = interrupt(script, ["report", *NEW, "--out", str(out)], tmp_path)
    assert status == 130, err
    assert not out.exists()


def test_ctrl_c_during_the_commit_completes_it(old_report, tmp_path):
    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    before = snapshot(out)
    script = PRELUDE + HOOKS["commit"] + COMMAND
    status, _, err, seconds = interrupt(script, ["report", *NEW, "--out", str(out)], tmp_path)
    assert status == 130, err
    assert seconds < 5
    after = snapshot(out)
    assert sorted(after) == sorted([*FILES, USER_FILE])
    assert after[USER_FILE] == before[USER_FILE]
    for name in FILES:  # every report file is the new one
        assert after[name][0] != before[name][0], name
    summary = json.loads((out / SUMMARY_JSON).read_text(encoding="utf-8"))
    assert summary["workspace"]["shape"] == [1, 1, 3, 1]
    no_staging_left(out)


def test_ctrl_c_in_the_netcdf_writer_of_write_report_raises_after_it(old_report, tmp_path):
    # Without casing report's handler, write_report holds a Ctrl-C that would
    # raise inside xarray's writer and raises KeyboardInterrupt once it is done.
    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    before = snapshot(out)
    script = PRELUDE + HOOKS["netcdf"] + LIBRARY
    status, stdout, err, seconds = interrupt(script, [str(out)], tmp_path)
    assert status == 0, err
    assert stdout.strip() == "KeyboardInterrupt"
    assert seconds < 10
    assert snapshot(out) == before
    no_staging_left(out)


def test_an_error_before_the_commit_leaves_the_old_report(old_report, tmp_path, monkeypatch):
    import casing.report as report

    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    before = snapshot(out)

    def broken(ds, path):
        Path(path).write_bytes(b"half a file")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(report, "write_netcdf", broken)
    assert main(["report", *NEW, "--out", str(out), "--quiet"]) == 2
    assert snapshot(out) == before
    no_staging_left(out)


def test_a_folder_in_the_way_of_a_file_moves_nothing(old_report, tmp_path, capsys):
    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    (out / "grid.nc").unlink()
    (out / "grid.nc").mkdir()
    before = snapshot(out)
    assert main(["report", *NEW, "--out", str(out), "--quiet"]) == 2
    assert "grid.nc" in capsys.readouterr().err
    assert snapshot(out) == before
    no_staging_left(out)


def test_the_command_is_whole_when_not_interrupted(old_report, tmp_path):
    out = tmp_path / "report"
    shutil.copytree(old_report, out)
    before = snapshot(out)
    assert main(["report", *NEW, "--out", str(out), "--quiet"]) == 0
    after = snapshot(out)
    assert sorted(after) == sorted([*FILES, USER_FILE])
    assert after[USER_FILE] == before[USER_FILE]
    assert all(after[n][0] != before[n][0] for n in FILES)
    no_staging_left(out)
    assert os.access(out, os.W_OK)


def test_commits_into_one_folder_take_turns(tmp_path):
    # The commit holds an flock on the folder: a second commit waits for it.
    import fcntl
    import threading

    from casing.report.atomic import Staging

    out = tmp_path / "report"
    with Staging(out) as stage:
        (stage.path / "a.txt").write_text("a")
        (stage.path / SUMMARY_JSON).write_text("{}")
        fd = os.open(out, os.O_RDONLY)
        fcntl.flock(fd, fcntl.LOCK_EX)
        done = threading.Event()
        worker = threading.Thread(
            target=lambda: (stage.commit(["a.txt", SUMMARY_JSON], SUMMARY_JSON), done.set())
        )
        worker.start()
        assert not done.wait(0.3)  # waiting for the lock
        assert not (out / SUMMARY_JSON).exists()
        os.close(fd)
        worker.join(10)
    assert done.is_set()
    assert sorted(p.name for p in out.iterdir()) == ["a.txt", SUMMARY_JSON]
