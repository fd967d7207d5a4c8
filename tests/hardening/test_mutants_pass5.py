"""Tests for the survivors of the fifth mutation-testing pass
(docs/testing.md, "Fifth pass"): each pins a behaviour that a one-line
mutant changed without any test of the module's selection noticing. The
expected values come from the NumPy references (tests/reference/), from
the documentation, or are messages written out whole."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from helpers import one_singular_pose
from reference import design as design_ref
from reference import oscillator as ref

import casing

DEG = np.pi / 180


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15
    )


HEX_AXES = {"x": [-0.05, 0.04], "y": 0.02, "z": [1.1, 1.3], "roll": 0.0, "pitch": 0.03, "yaw": 0.1}


# ------------------------------------------------------------------ grid.py


def _reference_grid(geo: casing.Geometry, axes: dict[str, np.ndarray]) -> dict:
    z, roll, pitch, yaw = (axes[k] for k in ("z", "roll", "pitch", "yaw"))
    return ref.manipulability_grid(
        geo.base, geo.platform, geo.stroke, geo.max_rate, z, roll, pitch, yaw
    )


def test_a_grid_summary_per_z_value_is_the_reference_of_each_z_slice():
    # ManipulabilityGrid.summary mutants 1 (by_z on by default) and 74 (the
    # per-z reductions taken along roll, axis 1): the grid of exactly one
    # reachable singular pose, reduced per z by the NumPy reference.
    geo, axes = one_singular_pose()
    g = casing.manipulability_grid(geo, **axes)
    assert g.summary().by_z is None
    by_z = g.summary(by_z=True).by_z
    assert by_z is not None and by_z.shape == (3, len(design_ref.NAMES))
    m = _reference_grid(geo, axes)
    for iz in range(3):
        parts = {p: {k: np.asarray(v)[iz] for k, v in m[p].items()} for p in ("trans", "rot")}
        want = design_ref.reductions(m["reachable"][iz], m["singular"][iz], parts)
        np.testing.assert_allclose(
            by_z[iz], [want[n] for n in design_ref.NAMES], rtol=1e-12, atol=1e-15, err_msg=iz
        )


def test_a_capability_grid_keeps_the_singular_flags_asked_for():
    # grid._with_capability mutant 161 (the singular flags asked for dropped):
    # one singular pose, at index (0, 1, 1, 2), as the reference says.
    geo, axes = one_singular_pose()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    loaded = casing.Geometry(
        geo.base, geo.platform, geo.stroke, geo.max_rate, max_force=c.max_force
    )
    g = casing.manipulability_grid(loaded, fields=["singular", "reachable", "push"], **axes)
    m = _reference_grid(geo, axes)
    assert g.singular is not None and g.reachable is not None
    np.testing.assert_array_equal(g.singular, m["singular"])
    np.testing.assert_array_equal(np.argwhere(g.singular), [[0, 1, 1, 2]])
    np.testing.assert_array_equal(g.reachable, m["reachable"])


def test_a_grid_dataset_names_its_actuators():
    # ManipulabilityGrid.to_xarray mutant 262 (the actuator coordinate stored
    # under another name).
    pytest.importorskip("xarray")
    geo, axes = one_singular_pose()
    ds = casing.manipulability_grid(geo, **axes).to_xarray()
    assert ds["lengths"].dims == ("z", "roll", "pitch", "yaw", "actuator")
    assert list(ds.coords["actuator"].values) == ["l1", "l2", "l3", "l4"]


@pytest.mark.parametrize("name", ["l5", "samples", "chunk", "progress", "ranges"])
def test_an_oscillator_only_argument_of_a_mechanism_grid_is_named(name):
    # manipulability_grid mutants 13 and 19 (the names "l5", "progress" of the
    # check made "L5", "PROGRESS": the message then names another argument).
    value = {"l5": 0.3, "samples": 5, "chunk": 4, "progress": True, "ranges": ((0, 1, 0, 1),) * 2}
    with pytest.raises(ValueError, match=f"^{name}: only for a casing.Geometry, not a Mechanism$"):
        casing.manipulability_grid(hexapod(), **{name: value[name]}, **HEX_AXES)


def test_a_mechanism_grid_refuses_an_oscillator_grid_as_out():
    # manipulability_grid mutant 57 (the message upper-cased).
    geo, axes = one_singular_pose()
    osc = casing.manipulability_grid(geo, **axes)
    want = "out: a Mechanism's grid takes a MechanismGrid or a mapping of arrays"
    with pytest.raises(TypeError, match=f"^{re.escape(want)}$"):
        casing.manipulability_grid(hexapod(), out=osc, **HEX_AXES)


def test_an_incomplete_out_of_a_mechanism_grid_is_named_the_grids():
    # grid._mechanism_grid mutant 14 (the "the grid" of the message made None).
    m = hexapod()
    full = casing.manipulability_grid(m, **HEX_AXES).buffers()
    out = {k: np.empty_like(v) for k, v in full.items() if k != "lengths"}
    want = "out must hold every field of the grid; missing ['lengths']"
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        casing.manipulability_grid(m, out=out, **HEX_AXES)


def test_a_yaw_past_a_full_turn_warns_naming_yaw():
    # grid.workspace_axes mutant 33 (the name "yaw" of the unit check made
    # "YAW"): 400 degrees given as radians is past a full turn (2π rad).
    geo, axes = one_singular_pose()
    with pytest.warns(casing.UnitWarning, match=r"^yaw reaches 400 rad \(2.292e\+04 degrees\)"):
        casing.manipulability_grid(geo, z=axes["z"], roll=0.0, pitch=0.0, yaw=[0.0, 400.0])


# ------------------------------------------------------------------ dask/


def test_an_empty_axis_of_a_lazy_grid_is_refused_by_name():
    # Found while checking dask.reductions._summary_blocks mutant 72: an axis
    # without values made a ZeroDivisionError in the block sizes.
    cd = pytest.importorskip("casing.dask")
    geo = casing.Geometry.default()
    want = "yaw: the lazy grid needs at least one value on each axis, got none"
    for chunks in (None, {"z": 1}):
        with pytest.raises(ValueError, match=f"^{want}$"):
            cd.manipulability_grid(geo, z=[0.6, 0.8], roll=0.0, pitch=0.0, yaw=[], chunks=chunks)


def test_the_lazy_summary_of_a_grid_without_poses_is_nan():
    # dask.reductions._summary_blocks mutant 72 (the block sizes of a z slice
    # without poses given one entry, not none): an in-memory grid with an
    # empty yaw axis has 0 poses, and every reduction of an empty set is NaN.
    cd = pytest.importorskip("casing.dask")
    g = casing.manipulability_grid(
        casing.Geometry.default(), z=[0.6, 0.8], roll=0.0, pitch=0.0, yaw=np.array([])
    )
    s = cd.summary(g.to_xarray())
    assert (s.poses, s.reachable_count, s.reachable_singular_count) == (0, 0, 0)
    assert sorted(s.reductions) == sorted(design_ref.NAMES)
    assert all(np.isnan(v) for v in s.reductions.values())


@pytest.mark.parametrize("name", ["l5", "samples", "objective"])
def test_an_oscillator_only_argument_of_a_lazy_mechanism_grid_is_named(name):
    # dask.grid.manipulability_grid mutant 10 (the name "l5" of the check
    # made "L5").
    cd = pytest.importorskip("casing.dask")
    value = {"l5": 0.3, "samples": 5, "objective": "rot.isotropy"}[name]
    with pytest.raises(ValueError, match=f"^{name}: only for a casing.Geometry, not a Mechanism$"):
        cd.manipulability_grid(hexapod(), **{name: value}, **HEX_AXES)


@pytest.mark.parametrize("size", [2.5, True, 0, "2"])
def test_a_block_size_that_is_not_a_positive_int_is_refused(size):
    # dask.chunks.chunk_sizes mutant 29 (`or` made `and` in the type check: a
    # float or a bool block size accepted).
    cd = pytest.importorskip("casing.dask")
    want = f"chunks['z'] must be a positive int, got {size!r}"
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        cd.manipulability_grid(
            casing.Geometry.default(),
            z=[0.6, 0.8],
            roll=0.0,
            pitch=0.0,
            yaw=0.0,
            chunks={"z": size},
        )


# ------------------------------------------------------------------ cli/

CLI_FLAGS = ["--z", "1.0:1.4:3", "--x", "-0.2:0.2:5", "--yaw", "-10:10:3"]


def test_info_of_a_machine_file_names_its_legs_and_their_mid_stroke_lengths(tmp_path, capsys):
    # cli.info.run_mechanism mutant 68 (the legs' names joined by "XX, XX"):
    # the level pose at mid-stroke has every leg at (0.7 + 1.5) / 2 = 1.1 m.
    from casing.cli import main

    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    path = tmp_path / "hex.toml"
    path.write_text(m.to_toml())
    assert main(["info", "--geometry", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "leg lengths l1, l2, l3, l4, l5, l6 (m): [1.1 1.1 1.1 1.1 1.1 1.1]" in lines


def test_design_of_a_machine_whose_base_design_is_invalid_records_it(tmp_path):
    # cli.design.run_mechanism mutant 168 (the base design swept with
    # invalid="raise"): legs.stroke.min's base value is leg 1's, 0.9 m, above
    # the other legs' upper limits (0.85 m), so the base design is invalid;
    # the swept designs (0.5, 0.6 m) are valid.
    from casing.cli import main

    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    stroke = np.array(m.stroke)
    stroke[0], stroke[1:] = (0.9, 1.6), (0.6, 0.85)
    path = tmp_path / "hex.toml"
    path.write_text(casing.Mechanism(m.kind, m.base, m.platform, stroke, m.max_rate).to_toml())
    out = tmp_path / "d"
    args = ["design", "--geometry", str(path), "--param", "legs.stroke.min=0.5:0.6:2"]
    assert main([*args, *CLI_FLAGS, "--out", str(out), "-q"]) == 0
    rows = [r for r in (out / "summary.md").read_text().splitlines() if r.startswith("| base ")]
    assert rows == ["| base | 0.9 | False | n/a |"]


def test_design_compares_machine_files_by_what_they_deliver(tmp_path):
    # cli.design.run_mechanism mutant 84 (the compared machines' capability
    # reductions dropped): --objective min_push over two machine files, each
    # design's min_push the machine's own capability summary.
    from casing.cli import main

    machines = [
        casing.machines.stewart_radial(
            1.0, r, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15, max_force=(2e5, 1.2e5)
        )
        for r in (0.5, 0.6)
    ]
    paths = []
    for k, m in enumerate(machines):
        paths.append(tmp_path / f"m{k}.toml")
        paths[-1].write_text(m.to_toml())
    out = tmp_path / "c"
    flags = ["--x", "0", "--y", "0", "--z", "1.0:1.2:2", "--roll", "-5:5:2", "--pitch", "3"]
    args = ["design", "--geometry", str(paths[0]), "--geometry", str(paths[1])]
    args += ["--objective", "min_push", *flags, "--yaw", "0:10:2"]
    assert main([*args, "--out", str(out), "-q"]) == 0
    designs = json.loads((out / "summary.json").read_text())["designs"]
    axes = {"x": 0.0, "y": 0.0, "z": [1.0, 1.2], "roll": np.deg2rad([-5.0, 5.0])}
    for m, d in zip(machines, designs, strict=True):
        want = casing.capability_summary(
            m, pitch=np.deg2rad(3.0), yaw=np.deg2rad([0.0, 10.0]), **axes
        )["min_push"]
        assert want > 0
        assert d["reductions"]["min_push"] == pytest.approx(want, rel=1e-12)


def test_dynamics_states_its_duration_and_step(capsys):
    # cli.dynamics.run mutant 54 (the RK4 step printed as STEP / 1e3 ms): 2 s
    # at a 1 ms step (the module's DURATION and STEP, 1e-3 s).
    from casing.cli import main

    argv = ["dynamics", "--no-plot", "--trajectory", "point-to-point", "--controller", "pd"]
    assert main(argv) == 0
    assert "trajectory (2 s, RK4 step 1 ms; gains from omega" in capsys.readouterr().out


def test_one_arms_tracking_panel_says_nothing_of_coinciding_curves():
    # cli.dynamics.tracking_figure mutant 82 (`and` made `or`: a panel of one
    # arm's curve said "the 1 arms' curves coincide").
    from casing.cli import dynamics

    arm = casing.ParallelDriveArm.realisable(I1a=0.5)
    for arms, said in (({"realisable": arm}, False), ({"a": arm, "b": arm}, True)):
        runs = dynamics.tracking(arms, ["pd"], dynamics.TRAJECTORIES["point-to-point"], 20.0, 1.0)
        fig = dynamics.tracking_figure(runs, ["pd"], "title")
        texts = [t.get_text() for ax in fig.axes for t in ax.texts]
        assert any("curves coincide" in t for t in texts) is said, arms


# ------------------------------------------------------------------ report/


def test_the_machine_pages_tables_are_named_for_what_they_hold():
    # report.machine_html.summary_html mutant 66 (the reductions table's id
    # made "XXcasing-redXX"): each table's id, the reductions by their keys.
    from casing.report.machine_html import summary_html

    summary = {
        "machine": {
            "kind": "stewart",
            "legs": ["l1", "l2"],
            "guides": 0,
            "source": "m.toml",
            "coordinates": ["z", "roll"],
            "units": ["m", "rad"],
        },
        "workspace": {"flags": "--z=1", "slice": {"z_m": 1.0}},
        "poses": 3,
        "reachable_fraction": 0.5,
        "singular_count": 0,
        "unsolved_count": 0,
        "reductions": {"rot.gci": 0.25},
        "trans": {"best": None, "worst": None},
        "rot": {"best": None, "worst": None},
        "not_shown": [],
    }
    page = summary_html(summary)
    ids = re.findall(r'<table class="casing" id="([^"]+)">', page)
    assert ids == [
        "casing-summary",
        "casing-red",
        "casing-summary-trans",
        "casing-summary-rot",
        "casing-slice",
    ]
    red = page.split('id="casing-red">')[1].split("</table>")[0]
    assert 'data-key="reductions.rot.gci" data-value="0.25"' in red


def test_the_ellipsoid_panels_of_a_grid_without_a_reachable_pose_keep_their_titles():
    # report.machine_ellipsoids.mechanism_panels mutant 11 (a panel without a
    # pose given no title): at z = 2.5 m every leg is past its 1.5 m limit,
    # so there is no best or worst pose.
    from casing.report.machine_ellipsoids import mechanism_panels

    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    axes = {"x": 0.0, "y": 0.0, "z": [2.5, 2.6], "roll": 0.0, "pitch": 0.0, "yaw": 0.0}
    grid = casing.manipulability_grid(m, **axes)
    assert not np.any(grid.reachable)
    held = {"x": 0.0, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0}
    panels = mechanism_panels(grid, "trans", held)
    assert [p.title for p in panels] == [
        "slice pose (outside a stroke limit)",
        "best $M_T$",
        "worst $M_T$",
    ]
    assert panels[1].pose is None and panels[2].pose is None


def test_the_objective_figure_marks_the_best_design_red_and_the_base_black():
    # cli.design.objective_figure mutants 175 (the best design's colour
    # dropped from the map) and 189 (the legend's base-design marker given no
    # colour): the colours the legend names.
    pytest.importorskip("matplotlib")
    from casing.cli.design import objective_figure
    from casing.design import Family, design_sweep

    axes = {"z": [0.8], "roll": [0.0], "pitch": [0.0], "yaw": [0.0]}
    family = Family(casing.Geometry.default(), ["E.x", "E.z"])
    grids = [np.linspace(1.4, 1.7, 3), np.linspace(0.2, 0.4, 3)]
    x, z = np.meshgrid(*grids, indexing="ij")
    two = objective_figure(
        design_sweep(family, np.c_[x.ravel(), z.ravel()], **axes), grids, "rot.gci", {}, best=4
    )
    one = objective_figure(
        design_sweep(Family(casing.Geometry.default(), ["E.x"]), [[1.4], [1.6]], **axes),
        [np.array([1.4, 1.6])],
        "rot.gci",
        {},
        best=1,
    )
    for fig in (one, two):
        ax = fig.axes[0]
        stars = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
        assert len(stars) == 1 and stars[0].get_color() == "tab:red"
    legend = {h.get_label(): h for h in two.axes[0].get_legend().legend_handles}
    assert legend["base design"].get_color() == "k"
    assert legend["best feasible design"].get_color() == "tab:red"


class _Asked(Exception):
    pass


@pytest.mark.parametrize("scale", ["grid", "slice"])
def test_a_machine_reports_maps_use_the_scale_asked_for(tmp_path, monkeypatch, scale):
    # report.machine.write_mechanism_report mutant 189 (map_scale compared
    # with "SLICE": every map on the grid's scale): the scale handed to the
    # maps (a spy around grid_map, which stops the report there).
    pytest.importorskip("matplotlib")
    from casing.report import machine as report_machine
    from casing.report.workspace import AxisSpec

    asked = []

    def spy(*args, **kwargs):
        asked.append(kwargs["scale"])
        raise _Asked

    monkeypatch.setattr(report_machine, "grid_map", spy)
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
    axes = {
        "x": AxisSpec(0.0, 0.0, 1, "m"),
        "y": AxisSpec(0.0, 0.0, 1, "m"),
        "z": AxisSpec(1.0, 1.2, 3, "m"),
        "roll": AxisSpec(-10.0, 10.0, 3, "deg"),
        "pitch": AxisSpec(0.0, 0.0, 1, "deg"),
        "yaw": AxisSpec(0.0, 0.0, 1, "deg"),
    }
    with pytest.raises(_Asked):
        report_machine.write_mechanism_report(
            tmp_path / "r", m, axes, source="m.toml", map_scale=scale, html=False
        )
    assert asked == [scale]


def _workspace():
    from casing.report.workspace import AxisSpec, Workspace

    return Workspace(
        z=AxisSpec(0.6, 1.0, 3, "m"),
        roll=AxisSpec(-10.0, 10.0, 5, "deg"),
        pitch=AxisSpec(-5.0, 5.0, 2, "deg"),
        yaw=AxisSpec(0.0, 0.0, 1, "deg"),
    )


def test_the_optimisation_estimate_counts_each_member_of_a_generation():
    # cli.size.check_design mutant 67 (the population's bytes divided, not
    # multiplied, by the designs): a generation of max(5, 7 x 2) = 14 designs
    # of 2 parameters, each 1024 + 2 x 128 bytes (OPTIMIZER_BYTES, written
    # out), one record, 3 + 1 generations of history at 64 bytes.
    from casing.cli.size import check_design
    from casing.design.sweep import sweep_bytes

    ws = _workspace()
    params = [("E.x", 1.4, 1.7, 3), ("E.z", 0.2, 0.4, 3)]
    got = check_design(
        ws, params, optimize=True, population=7, generations=3, geometries=1, figures=False
    )
    counts = {"z": 3, "roll": 5, "pitch": 2, "yaw": 1}
    sweep = sum(sweep_bytes(14, 2, counts).values())
    want = sweep + 11 * 128 + (4096 + 2 * 272) + 14 * (1024 + 2 * 128) + 4 * 64
    assert got == want


def test_a_too_large_optimisation_says_what_is_too_large(monkeypatch):
    # cli.size.check_design mutant 18 (the optimisation's name in the message
    # made None).
    from casing import _memory
    from casing.cli.size import check_design
    from casing.cli.usage import UsageError

    monkeypatch.setattr(_memory, "available_memory", lambda: 1000)
    with pytest.raises(
        UsageError, match=r"^too large: the optimisation of 14 designs per generation needs"
    ):
        check_design(
            _workspace(),
            [("E.x", 1.4, 1.7, 3), ("E.z", 0.2, 0.4, 3)],
            optimize=True,
            population=7,
            generations=3,
            geometries=1,
            figures=False,
        )


def test_the_comparison_maps_label_their_axes_in_degrees():
    # cli.design.compare_figure mutant 174 (the roll label dropped).
    pytest.importorskip("matplotlib")
    from casing.cli.design import compare_figure

    geo = casing.Geometry.default()
    axes = {
        "z": np.array([0.8]),
        "roll": np.deg2rad([-5.0, 0.0, 5.0]),
        "pitch": np.array([0.0]),
        "yaw": np.deg2rad([-5.0, 0.0, 5.0]),
    }
    fig = compare_figure(geo, geo, axes)
    maps = [ax for ax in fig.axes if ax.get_title().startswith("M_")]
    assert len(maps) == 6
    assert {(ax.get_xlabel(), ax.get_ylabel()) for ax in maps} == {("yaw (deg)", "roll (deg)")}


def test_one_generation_of_one_member_is_a_valid_optimisation():
    # cli.design._check_run_options mutant 14 (--generations 1 refused): the
    # smallest positive counts pass, 0 of either is refused.
    import argparse

    from casing.cli.design import _check_run_options
    from casing.cli.usage import UsageError

    def args(generations, population):
        return argparse.Namespace(
            threads=None, objective="rot.gci", generations=generations, population=population
        )

    _check_run_options(args(1, 1))
    for bad in ((0, 1), (1, 0)):
        with pytest.raises(UsageError, match="^--generations and --population must be positive$"):
            _check_run_options(args(*bad))


def test_the_l5_figure_draws_the_pitch_limits_thin_and_dashed(tmp_path, monkeypatch):
    # report.l5.plot_l5 mutant 60 (the upper pitch limit's line width
    # dropped): both limits dashed at 1 point, thinner than the range's
    # line (matplotlib's default, 1.5).
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from casing.report.l5 import l5_study, plot_l5

    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: saved.append(self))
    axes = {"z": np.array([0.8]), "roll": np.array([0.0]), "pitch": np.deg2rad([-10.0, 0.0, 10.0])}
    axes["yaw"] = np.array([0.0])
    plot_l5(
        l5_study(casing.Geometry.default(), np.linspace(0.15, 0.45, 4), axes), tmp_path / "l5.png"
    )
    (fig,) = saved
    top = fig.axes[0]
    dashed = [ln for ln in top.get_lines() if ln.get_linestyle() == "--"]
    assert [ln.get_linewidth() for ln in dashed] == [1.0, 1.0]


def test_the_reports_markdown_rows_name_and_order_what_they_show():
    # report.markdown._range mutant 6 (a range written "max – max") and
    # to_markdown mutant 86 (the row "worst M" renamed "worst m"): the
    # summary of a small grid, its normalisation ranges set by hand.
    from casing.report.markdown import to_markdown
    from casing.report.slices import slice_of_axes
    from casing.report.summary import summarize
    from casing.report.workspace import AxisSpec, Workspace

    ws = Workspace(
        z=AxisSpec(0.6, 1.0, 2, "m"),
        roll=AxisSpec(-5.0, 5.0, 3, "deg"),
        pitch=AxisSpec(-5.0, 5.0, 3, "deg"),
        yaw=AxisSpec(0.0, 10.0, 2, "deg"),
    )
    axes = {n: getattr(ws, n).values() for n in ("z", "roll", "pitch", "yaw")}
    geo = casing.Geometry.default()
    summary = summarize(
        casing.manipulability_grid(geo, **axes),
        geo,
        geometry_source="default",
        workspace=ws,
        slices=slice_of_axes(axes),
        files=[],
        seconds={"grid": 0.0, "total": 0.0},
    )
    summary["trans"]["volume_range"] = [0.25, 0.5]
    summary["rot"]["isotropy_range"] = [0.125, 0.75]
    rows = {
        r.split(" | ")[0].removeprefix("| "): r
        for r in to_markdown(summary).splitlines()
        if r.startswith("| ")
    }
    assert rows["σ3/σ1 range (normalisation)"].endswith(" | 0.125 – 0.75 |")
    assert "| 0.25 – 0.5 m³/s³ |" in rows["Mev range (normalisation)"]
    assert {"best M", "worst M"} <= set(rows)


def test_a_slice_value_that_is_not_a_number_is_named():
    # cli.report.parse_at mutant 18 (the message made None).
    from casing.cli.report import parse_at
    from casing.cli.usage import UsageError

    with pytest.raises(UsageError, match=r"^--at: z='abc' is not a number$"):
        parse_at("roll=5,z=abc")
    assert parse_at("z=1.2,pitch=90") == {"z": 1.2, "pitch": pytest.approx(np.pi / 2, rel=1e-15)}


def test_the_pages_number_tables_have_a_row_per_number():
    # report.html._table mutant 1 (the rows dropped).
    from casing.report.html import _table

    page = _table([("poses", "poses", 3), ("GCI", "rot.gci", 0.5)], "t")
    assert page.startswith('<table class="casing" id="t"><tr><th>poses</th>')
    assert page.count("<tr>") == 2 and "<tr><th>GCI</th>" in page


def test_the_ellipsoid_pictures_are_one_figure_a_line(tmp_path):
    # report.html.ellipsoids_html mutant 20 (the lines joined by "XX\nXX").
    from casing.report import files
    from casing.report.html import ellipsoids_html

    for name in files.ELLIPSOIDS.values():
        (tmp_path / name).write_bytes(b"png")
    lines = ellipsoids_html(tmp_path).split("\n")
    assert lines[0] == "<h2>Ellipsoids</h2>"
    assert len(lines) == 1 + len(files.ELLIPSOIDS)
    assert all(ln.startswith("<figure><img ") and ln.endswith("</figure>") for ln in lines[1:])


@pytest.mark.parametrize(("over", "named"), [("reachable", "reachable"), ("all", "non-singular")])
def test_a_reports_map_names_the_poses_it_is_normalised_over(tmp_path, monkeypatch, over, named):
    # report.maps.plot_map mutant 17 (the label of a grid normalised over
    # its non-singular poses made "XXnon-singularXX").
    from casing.report import maps
    from casing.report.slices import slice_of_axes

    labels = []

    def spy(*args, **kwargs):
        labels.append(kwargs["label"])
        raise _Asked

    monkeypatch.setattr(maps, "grid_map", spy)
    axes = {
        "z": np.array([0.8]),
        "roll": np.deg2rad([-5.0, 5.0]),
        "pitch": np.deg2rad([-5.0, 5.0]),
        "yaw": np.deg2rad([0.0, 10.0]),
    }
    grid = casing.manipulability_grid(casing.Geometry.default(), normalize_over=over, **axes)
    with pytest.raises(_Asked):
        maps.plot_map(grid, maps.MAPS[0], slice_of_axes(axes), tmp_path / "m.png")
    assert labels[0].endswith(f"(normalised over the grid's {named} poses)")


def test_the_ellipsoid_panels_share_one_set_of_limits(tmp_path, monkeypatch):
    # report.ellipsoids.draw_panels mutant 89 (a pose's ellipsoid drawn on
    # its own limits, not the limits fitted to every ellipsoid, so that
    # sizes no longer compare): two poses' ellipsoids of different sizes.
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from casing.report.ellipsoids import Panel, draw_panels

    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: saved.append(self))
    geo = casing.Geometry.default()
    poses = [np.array([0.6, 0.0, 0.0, 0.0]), np.array([1.0, 0.1, 0.1, 0.2])]
    ells = [casing.ellipsoid(geo, p, "trans") for p in poses]
    assert not np.allclose(ells[0].semi_axes, ells[1].semi_axes, rtol=0.05)
    panels = [Panel(f"pose {k}", p, 0.5) for k, p in enumerate(poses)]
    draw_panels("trans", panels, ells, lambda p: "pose", tmp_path / "e.png")
    (fig,) = saved
    lims = [(ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()) for ax in fig.axes]
    assert len(lims) == 2 and np.allclose(lims[0], lims[1], rtol=1e-12, atol=0.0)


def test_dynamics_help_names_the_controller_flags_value(capsys):
    # cli.dynamics.add_parser mutant 101 (the controller's metavar "NAME"
    # made "XXNAMEXX").
    from casing.cli import main

    with pytest.raises(SystemExit):
        main(["dynamics", "--help"])
    out = capsys.readouterr().out
    assert "[--controller NAME]" in out
    assert re.search(r"\n  --controller NAME\s+a controller to compare", out)


# ---------------------------------------------- the mechanism modules


def test_non_numeric_leg_lengths_of_a_mechanism_are_named():
    # mechanism.forward.forward_kinematics mutant 8 (the name "lengths"
    # given to the input check made None).
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    with pytest.raises(TypeError, match="^lengths must be a real numeric array, got dtype <U1$"):
        casing.forward_kinematics(m, [["a"] * 6])


def test_the_capability_reductions_over_no_pose_are_nan():
    # mechanism.summary.reduce_fields mutant 13 (the fraction of an empty set
    # float("XXnanXX"), a ValueError): every reduction of an empty set is NaN.
    from casing.mechanism.summary import DELIVERED, reduce_fields

    out = reduce_fields({"push": np.array([1.0]), "feasible": np.array([True])}, np.zeros(0, bool))
    assert sorted(out) == sorted(name for name, _, _ in DELIVERED)
    assert all(np.isnan(v) for v in out.values())


def _guided_hexapod() -> casing.Mechanism:
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    guide = casing.mechanism.Guide((1.0, 0.0, -0.2), (0.0, 0.0, 1.0), (0.0, 0.4), 0.05, (0,))
    return casing.Mechanism("stewart", m.base, m.platform, m.stroke, m.max_rate, guides=[guide])


def test_a_guides_position_parameter_moves_where_it_is_held():
    # design.machine.design mutant 62 ("position" made "XXpositionXX": the
    # parameter l7.position no longer set): held at the value given, its
    # base value mid-stroke (0 to 0.4 m).
    from casing.design import Family

    family = Family(_guided_hexapod(), ["l7.position"])
    assert family.base_values.tolist() == [0.2]
    moved = family.geometry([0.1]).guides[0]
    assert moved.position == 0.1 and moved.held() == 0.1


def test_a_too_large_sweep_of_one_design_says_one_design(monkeypatch):
    # design.machine_sweep.sweep mutant 61 (the plural always: "the sweep of
    # 1 designs"). The memory available is one byte more than the designs'
    # own (checked first, before the task axes are known), so that the
    # refusal is the whole sweep's, grids included.
    from casing import _memory
    from casing.design import Family, design_sweep
    from casing.design.sweep import sweep_bytes

    family = Family(_guided_hexapod(), ["l7.position"])
    for values, what in (([[0.1]], "1 design"), ([[0.1], [0.2]], "2 designs")):
        own = sum(sweep_bytes(len(values), 1, {}, by_z=False).values())
        monkeypatch.setattr(_memory, "available_memory", lambda own=own: own + 1)
        with pytest.raises(MemoryError, match=f"^the sweep of {what} needs about ") as e:
            design_sweep(family, values, **HEX_AXES)
        assert "workspace axes" in str(e.value) or "grid" in str(e.value)


def test_the_best_guide_of_a_machine_without_guides_says_how_to_add_one():
    # mechanism.guide.chosen_guide mutant 6 (the message's end upper-cased).
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    want = (
        "machine: this stewart machine has no guides, so no guide position to choose "
        "(add a [[guide]] table)"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        casing.best_l5(m, np.zeros((1, 6)))


# ------------------------------------------------------------------ parallel_drive/


def test_an_arms_html_table_gives_every_columns_unit():
    # parallel_drive.arms._Arm._repr_html_ mutant 18 (the key of the mass's
    # unit made "M": the column shown without its unit).
    arm = casing.ParallelDriveArm.realisable(I1a=0.5)
    heads = re.findall(r"<th[^>]*>([^<]*)</th>", arm._repr_html_())
    assert heads == [
        "link",
        "I_a (kg m²)",
        "I_t1 (kg m²)",
        "I_t2 (kg m²)",
        "m (kg)",
        "rho (m)",
        "a (m)",
    ]


@pytest.mark.parametrize("shape", [(3,), (5, 2), (2, 5, 4)])
def test_desired_joint_angles_of_the_wrong_shape_are_named(shape):
    # parallel_drive.motion.simulate mutant 75 (`or` made `and` in the shape
    # check: a 1-D q_desired an IndexError, a wrong last axis passed on).
    arm = casing.ParallelDriveArm.realisable()
    t = np.linspace(0.0, 0.1, shape[-2] if len(shape) > 1 else 3)
    want = f"q_desired must have shape (..., T, 3) with T >= 2, got {shape}"
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        arm.simulate(t, np.zeros(shape), 0.0, 0.0, kp=1.0, kd=1.0)


def test_a_non_numeric_link_table_is_named():
    # parallel_drive.arms._Arm.from_table mutants 6 and 7 (the name "table"
    # given to the input check made "XXtableXX", "TABLE").
    with pytest.raises(TypeError, match="^table must be a real numeric array, got dtype <U1$"):
        casing.ParallelDriveArm.from_table([["a"] * 6] * 4, I1a=0.5)


def test_the_oscillator_as_a_mechanism_keeps_its_actuators_names():
    # capability_mechanism.oscillator_mechanism mutant 44 (the names dropped:
    # the default l1 ... l4 in their place).
    from casing import capability_mechanism as cm

    g = casing.Geometry.default()
    named = casing.Geometry(*g.arrays(), l5=g.l5, names=("a", "b", "c", "d"))
    assert cm.oscillator_mechanism(named).names == ("a", "b", "c", "d")


def test_an_unknown_field_of_a_guide_parameter_is_named():
    # design.machine._guide_slot mutant 36 (the machine not given to the
    # message's builder: an AttributeError in place of the ValueError).
    from casing.design import Family

    with pytest.raises(
        ValueError, match=r"^params: 'l7.bogus': unknown parameter of this stewart machine; "
    ):
        Family(_guided_hexapod(), ["l7.bogus"])


def test_forward_kinematics_of_a_guided_machine_from_its_neutral_pose():
    # mechanism.forward._neutral_rows mutants 17 (the base joints not
    # repeated per pose: a TypeError) and 32 (the guide's direction
    # multiplied by its norm, not divided): a guide of direction (0, 0, 2),
    # the lengths of a chosen pose, solved from the default start.
    # The guide's positions given (guides=), the machine's own held elsewhere.
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)

    def guided(position):
        guide = casing.mechanism.Guide(
            (1.0, 0.0, -0.2), (0.0, 0.0, 2.0), (0.0, 0.4), 0.05, (0,), position=position
        )
        return casing.Mechanism("stewart", m.base, m.platform, m.stroke, m.max_rate, guides=[guide])

    pose = np.array([0.01, -0.02, 0.9, 0.02, -0.01, 0.03])
    lengths = casing.inverse_kinematics(guided(0.3), pose)
    fk = casing.forward_kinematics(guided(0.1), lengths, guides=[0.3])
    assert bool(fk.converged)
    np.testing.assert_allclose(fk.poses, pose, rtol=0, atol=1e-9)
