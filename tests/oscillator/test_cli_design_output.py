"""``casing design``'s summary table, messages and figures say what they show."""

from __future__ import annotations

import re

import numpy as np
import pytest

import casing
from casing.cli import main
from casing.design import Family

pytest.importorskip("matplotlib")

WS = ["--z", "0.6:1:3", "--roll=-10:10:3", "--pitch=-10:10:3", "--yaw=-15:15:3"]


def table(md: str) -> list[list[str]]:
    rows = [line for line in md.splitlines() if line.startswith("|")]
    return [[c.strip() for c in r.strip("|").split("|")] for r in rows]


def test_compare_mode_table_names_the_files_and_writes_compare_maps(tmp_path):
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    geo = casing.Geometry.default()
    geo.to_file(a)
    Family(geo, ["E.x"]).geometry([1.6]).to_file(b)
    out = tmp_path / "c"
    argv = ["design", "--geometry", str(a), "--geometry", str(b), "-q", "--out", str(out)]
    argv += ["--constraint", "reachable_fraction>=0.1", *WS]
    assert main(argv) == 0
    rows = table((out / "summary.md").read_text(encoding="utf-8"))
    assert len({len(r) for r in rows}) == 1, rows  # every row has the header's columns
    assert "a.toml" in rows[2][0] and "b.toml" in rows[3][0]
    assert any(c.startswith("reachable_fraction") for c in rows[0])
    assert (out / "compare_maps.png").exists()


def test_sweep_table_has_the_base_design_constrained_columns_and_short_numbers(tmp_path):
    out = tmp_path / "d"
    argv = ["design", "--param", "E.x=1.4:1.7:3", "-q", "--out", str(out), *WS]
    argv += ["--constraint", "trans.gci>=0.1"]
    assert main(argv) == 0
    md = (out / "summary.md").read_text(encoding="utf-8")
    rows = table(md)
    assert len({len(r) for r in rows}) == 1, rows
    header = rows[0]
    assert "rot.gci" in header and any(c.startswith("trans.gci") for c in header)
    assert any(r[0].startswith("base") for r in rows[2:])
    assert not re.search(r"\d\.\d{7,}", md), md  # no 16-digit numbers


def test_optimise_messages_count_designs_and_generations(tmp_path, capsys, monkeypatch):
    import casing.cli.design as cli_design
    from casing.report.progress import ProgressBar

    made = []

    def bar(**kwargs):
        made.append(kwargs)
        return ProgressBar(**kwargs)

    monkeypatch.setattr(cli_design, "ProgressBar", bar)
    out = tmp_path / "o"
    argv = ["design", "--param", "E.x=1.3:1.8", "--optimize", "--generations", "2"]
    argv += ["--population", "3", "--out", str(out), *WS]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "1 designs" not in text and "generations" in text
    assert made[0]["unit"] == "generations"
    assert "3/8 generations" in ProgressBar(unit="generations").line(3, 8, 1.0)


def test_objective_figure_marks_base_and_best_with_units(tmp_path):
    from casing.cli.design import objective_figure
    from casing.design import design_sweep

    family = Family(casing.Geometry.default(), ["E.x", "E.z"])
    grids = [np.linspace(1.4, 1.7, 3), np.linspace(0.2, 0.4, 3)]
    x, z = np.meshgrid(*grids, indexing="ij")
    axes = {"z": [0.8], "roll": [0.0], "pitch": [0.0], "yaw": [0.0]}
    sweep = design_sweep(family, np.c_[x.ravel(), z.ravel()], **axes)
    bound = float(np.median(sweep["trans.gci"]))
    fig = objective_figure(sweep, grids, "rot.gci", {"trans.gci": bound}, best=4)
    ax = fig.axes[0]
    assert "(m)" in ax.get_xlabel() and "(m)" in ax.get_ylabel()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("base" in t for t in labels) and any("best" in t for t in labels)
    assert any("trans.gci" in t and ">=" in t for t in labels)  # the constraint's contour
    one = objective_figure(
        design_sweep(Family(casing.Geometry.default(), ["l5.max_rate"]), [[0.1], [0.2]], **axes),
        [np.array([0.1, 0.2])],
        "rot.gci",
        {},
        best=1,
    )
    assert "(m/s)" in one.axes[0].get_xlabel()
