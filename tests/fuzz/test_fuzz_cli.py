"""Fuzz: the command line (``casing.cli.main``) and ``casing.report``, with hostile input.

``main`` must return 0 or 2 (or argparse's ``SystemExit`` 0 or 2), never
raise anything else; a report that succeeded is whole, one that failed left
no folder behind it did not find, and no staging folder is ever left.
``write_report`` may raise only its documented exceptions.
"""

from __future__ import annotations

import contextlib
import io
import itertools
from pathlib import Path

import pytest
from hostile import examples, exercise, python_values, toml_documents, weighted
from hypothesis import given, settings
from hypothesis import strategies as st

import casing
from casing.cli import main
from casing.cli.app import SUBCOMMANDS
from casing.report import write_report
from casing.report.files import FILES, SUMMARY_JSON
from casing.report.workspace import AxisSpec, Workspace, parse_axis

pytest.importorskip("xarray")
pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("fuzz-cli")
    (d / "a-file").write_text("not a folder\n")
    (d / "a-folder").mkdir()
    return d


_names = itertools.count()


def number_text(lo: float, hi: float) -> st.SearchStrategy[str]:
    return weighted(
        (4, st.floats(lo, hi).map(lambda x: f"{x:.3g}")),
        (1, st.sampled_from(["nan", "inf", "-1e400", "1e400", "0x10", "1_0", "", " ", "1e", "٣"])),
    )


def axis_texts(lo: float, hi: float) -> st.SearchStrategy[str]:
    """Flag values of an axis: START:STOP:COUNT with few values, single values, and junk."""
    count = weighted(
        (6, st.integers(1, 2).map(str)),
        (1, st.sampled_from(["0", "-1", "2.5", "1e3", "9" * 30, "1000000000", "x", ""])),
    )
    triple = st.tuples(number_text(lo, hi), number_text(lo, hi), count).map(":".join)
    return weighted(
        (3, number_text(lo, hi)),
        (3, triple),
        (1, st.sampled_from([":", "::", "1:2", "1:2:3:4", "-90:90:3", "1:2:1"])),
        (1, st.text(max_size=10)),
    )


AXIS_FLAGS = {
    "--z": (0.4, 1.2),
    "--roll": (-12.0, 12.0),
    "--pitch": (-12.0, 12.0),
    "--yaw": (-20.0, 20.0),
}
words = weighted(
    (4, st.text(max_size=8)), (1, st.sampled_from(["--", "-", "--help", "-h", "--bogus"]))
)


@st.composite
def paths(draw: st.DrawFn, workdir: Path, kind: str) -> str:
    """A path under ``workdir``: a new one, an existing file or folder, one
    under a file, or a geometry file with generated (mostly bad) TOML."""
    choice = draw(st.sampled_from(["new", "new", "file", "folder", "under a file", "weird"]))
    if kind == "geometry" and draw(st.booleans()):
        path = workdir / f"g{next(_names)}.toml"
        path.write_text(draw(toml_documents()), encoding="utf-8")
        return str(path)
    if choice == "file":
        return str(workdir / "a-file")
    if choice == "folder":
        return str(workdir / "a-folder")
    if choice == "under a file":
        return str(workdir / "a-file" / "sub")
    if choice == "weird":
        return str(workdir / ("new " + draw(st.text("ab -é\n", max_size=5))))
    return str(workdir / f"out{next(_names)}" / "nested")


@st.composite
def argvs(draw: st.DrawFn, workdir: Path) -> list[str]:
    command = draw(st.sampled_from(["report", "report", "report", "info", "dynamics", "junk"]))
    if command == "junk":
        return draw(st.lists(words, max_size=4))
    argv = [command]
    if command in ("info", "report") and draw(st.booleans()):
        argv += ["--geometry", draw(paths(workdir, "geometry"))]
    if command == "report":
        for flag, (lo, hi) in AXIS_FLAGS.items():
            # Every axis given (small), or the default (123,039 poses) now and then.
            if draw(weighted((9, st.just(True)), (1, st.just(False)))):
                argv += [flag, draw(axis_texts(lo, hi))]
        for flag, values in (
            ("--constraint", ["exact", "paper", "loose"]),
            ("--normalize-over", ["reachable", "all", "none"]),
            ("--threads", ["1", "2", "0", "-3", "1025", "9" * 25, "two"]),
        ):
            if draw(st.booleans()):
                argv += [flag, draw(st.sampled_from(values))]
        argv += ["--out", draw(paths(workdir, "out")), "--quiet"]
    if command == "dynamics":
        if draw(st.booleans()):
            argv += ["--i1a", draw(number_text(0.0, 5.0))]
        argv += ["--out", draw(paths(workdir, "out")), "--quiet", "--no-plot"]
    if draw(weighted((5, st.just(False)), (1, st.just(True)))):
        argv.insert(draw(st.integers(0, len(argv))), draw(words))
    return argv


def out_of(argv: list[str]) -> Path | None:
    return Path(argv[argv.index("--out") + 1]) if "--out" in argv[:-1] else None


@settings(max_examples=examples(25))
@given(st.data())
def test_main(workdir, data):
    argv = data.draw(argvs(workdir))
    out = out_of(argv)
    existed = out is not None and out.exists()
    stdout, stderr = io.StringIO(), io.StringIO()

    def run() -> int:
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                return main(argv)
            except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
                assert exc.code in (0, 2), exc.code
                return int(exc.code or 0)

    entry = f"casing {argv[0]}" if argv and argv[0] in SUBCOMMANDS else "casing (no subcommand)"
    status = exercise(entry, run, allowed=(), label=lambda status: f"exit {status}")
    assert status in (0, 2), (status, stderr.getvalue())
    if status == 2:
        assert "error" in stderr.getvalue() or "usage" in stderr.getvalue()
    helped = "--help" in argv or "-h" in argv  # prints the usage, does nothing
    if argv[:1] == ["report"] and out is not None and not helped:
        if status == 0:
            assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
        elif not existed:
            assert not out.exists(), f"a failed report left {out}"
    assert not [p for p in workdir.rglob("*") if ".partial-" in p.name]


spec_values = weighted((4, st.floats(-5.0, 5.0)), (1, python_values))
units = weighted((4, st.sampled_from(["m", "deg"])), (1, python_values))
counts = weighted((4, st.integers(1, 3)), (1, st.integers()), (1, python_values))


@st.composite
def workspaces(draw: st.DrawFn) -> object:
    """Workspaces of up to a few poses, built from possibly bad AxisSpecs, or
    anything; None when an AxisSpec or the Workspace was refused."""
    if draw(weighted((1, st.just(True)), (4, st.just(False)))):
        return draw(python_values)
    specs = {}
    for name, unit in (("z", "m"), ("roll", "deg"), ("pitch", "deg"), ("yaw", "deg")):
        lo, hi = (0.5, 1.0) if name == "z" else (-5.0, 5.0)
        start = draw(weighted((5, st.floats(lo, hi)), (1, spec_values)))
        count = draw(weighted((5, st.integers(1, 2)), (1, counts)))
        same = count == 1 and draw(st.booleans())
        stop = start if same else draw(weighted((5, st.floats(lo, hi)), (1, spec_values)))
        unit = draw(weighted((6, st.just(unit)), (1, units)))
        spec = exercise("AxisSpec", lambda: AxisSpec(start, stop, count, unit))  # noqa: B023
        if spec is None:
            return None
        specs[name] = spec
    return exercise("Workspace", lambda: Workspace(**specs))


@settings(max_examples=examples(15))
@given(st.data())
def test_write_report(workdir, data):
    ws = data.draw(workspaces())
    out = Path(data.draw(paths(workdir, "out")))
    existed = out.exists()
    kwargs = data.draw(
        st.fixed_dictionaries(
            {},
            optional={
                "geometry": weighted((4, st.just(casing.Geometry.default())), (1, python_values)),
                "geometry_source": weighted((2, st.text(max_size=8)), (1, python_values)),
                "constraint": weighted(
                    (4, st.sampled_from(["exact", "paper"])), (1, python_values)
                ),
                "normalize_over": weighted(
                    (4, st.sampled_from(["reachable", "all"])), (1, python_values)
                ),
                "threads": weighted((4, st.sampled_from([None, 1, 2])), (1, python_values)),
                "progress": weighted((4, st.none()), (1, python_values)),
            },
        )
    )
    if ws is None:  # a bad AxisSpec or Workspace, recorded above
        return
    report = exercise(
        "write_report",
        lambda: write_report(out, workspace=ws, **kwargs),
        allowed=(ValueError, TypeError, MemoryError, OSError),
    )
    if report is not None:
        assert (out / SUMMARY_JSON).exists() and sorted(report.files) == sorted(FILES)
    elif not existed:
        assert not out.exists()
    assert not [p for p in workdir.rglob("*") if ".partial-" in p.name]


@settings(max_examples=examples(300))
@given(weighted((4, axis_texts(-100.0, 100.0)), (1, python_values)), units)
def test_parse_axis(text, unit):
    spec = exercise("parse_axis", lambda: parse_axis(text, unit))
    if spec is not None:
        if spec.count <= 1000:  # counts up to MAX_COUNT are accepted: do not build those
            assert spec.values().shape == (spec.count,)
        assert parse_axis(spec.text(), unit) == spec
