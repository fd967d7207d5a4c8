"""What a machine delivers in design studies of a Mechanism family:
capability_summary of a Mechanism against the references' linear
programmes over its feasible poses, design_sweep(capability=True) design by
design, and optimize_geometry with a push constraint against a dense sweep."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from reference import mechanism_capability as mcref

import casing
from casing.design import Family, design_sweep, optimize_geometry

DEG = np.pi / 180
PUSH, PULL = 2.0e5, 1.2e5
AXES = {"x": 0.0, "y": 0.0, "z": [1.0, 1.2], "roll": [-0.1, 0.1], "pitch": 0.05, "yaw": [0, 0.2]}


def hexapod(**extra):
    data = {"max_force": (PUSH, PULL), "stiffness": 1.5e8}
    data.update(extra)
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15, **data
    )


def poses(m, axes):
    values = [np.atleast_1d(np.asarray(axes[c], float)) for c in m.coordinates]
    return [np.array(q) for q in itertools.product(*values)]


def test_a_mechanisms_summary_is_the_linear_programmes_minimum():
    m = hexapod(joint_limits=(0.7, 0.75), leg_diameter=0.08)
    s = casing.capability_summary(m, **AXES)
    assert set(s) == set(casing.CAPABILITY_REDUCTIONS)
    lim = casing.limits(m, np.array(poses(m, AXES)))
    ok = lim.feasible
    assert 0 < ok.sum()
    push = [
        mcref.lp_capability(mcref.stewart_map(m.base, m.platform, q), [PUSH] * 6, [PULL] * 6, d)
        for q, d in zip(
            np.array(poses(m, AXES))[ok],
            itertools.repeat(np.array([0, 0, -1.0, 0, 0, 0])),
            strict=False,
        )
    ]
    assert s["min_push"] == pytest.approx(min(push), rel=1e-7)
    assert s["feasible_fraction"] == ok.mean()
    tri = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, max_force=(1e4, 6e3))
    t = casing.capability_summary(tri, z=[0.8, 0.9], roll=0.0, pitch=[0.0, 0.1])
    assert np.isnan(t["min_torque"]) and t["min_push"] > 0 and np.isnan(t["rot.min_stiffness"])
    with pytest.raises(ValueError, match="l5: only for a casing.Geometry"):
        casing.capability_summary(m, l5=0.3, **AXES)
    with pytest.raises(ValueError, match="missing axis 'yaw'"):
        casing.capability_summary(m, x=0, y=0, z=1.1, roll=0, pitch=0)


def test_a_sweep_with_capability_is_each_designs_summary():
    f = Family(hexapod(), ["base_gap"])
    values = [[0.2], [0.35], [0.5]]
    sweep = design_sweep(f, values, capability=True, **AXES)
    assert sweep.capability is not None and sweep.capability.shape == (3, 6)
    for k, v in enumerate(values):
        want = casing.capability_summary(f.geometry(v), **AXES)
        assert sweep["min_push"][k] == want["min_push"]
        assert sweep["rot.min_stiffness"][k] == want["rot.min_stiffness"]
    plain = design_sweep(f, values, **AXES)
    assert plain.capability is None
    np.testing.assert_array_equal(plain.reductions, sweep.reductions)


def test_the_optimiser_meets_a_push_constraint_as_a_dense_sweep():
    f = Family(hexapod(), ["base_gap"])
    dense = np.linspace(0.05, 0.9, 35)[:, None]
    sweep = design_sweep(f, dense, capability=True, **AXES)
    bound = float(np.quantile(sweep["min_push"], 0.5))
    ok = sweep["min_push"] >= bound
    best = float(np.max(sweep["rot.gci"][ok]))
    opt = optimize_geometry(
        f,
        [(0.05, 0.9)],
        objective="rot.gci",
        constraints={"min_push": bound},
        seed=2,
        popsize=6,
        maxiter=10,
        **AXES,
    )
    assert opt.feasible and opt.reductions["min_push"] >= bound
    assert opt.objective >= best - 5e-3
    again = casing.capability_summary(opt.geometry, **AXES)
    assert again["min_push"] == opt.reductions["min_push"]
    tri = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, max_force=(1e4, 6e3))
    with pytest.raises(ValueError, match="'min_torque': a rps3 machine has no rotation"):
        optimize_geometry(
            Family(tri, ["platform_radius"]),
            [(0.3, 0.4)],
            objective="min_torque",
            maxiter=1,
            z=0.8,
            roll=0.0,
            pitch=0.0,
        )


def test_casing_design_of_a_machine_file_with_a_push_constraint(tmp_path):
    from casing.cli import main

    pytest.importorskip("matplotlib")
    m = hexapod()
    path = tmp_path / "hex.toml"
    path.write_text(m.to_toml())
    flags = ["--z", "1.0:1.2:2", "--roll", "-5:5:2", "--yaw", "0:10:2"]
    axes = {"x": 0.0, "y": 0.0, "z": [1.0, 1.2], "roll": np.radians([-5, 5]), "pitch": 0.0}
    axes["yaw"] = np.radians([0.0, 10.0])
    family = Family(m, ["base_gap"])
    push = [casing.capability_summary(family.geometry([g]), **axes)["min_push"] for g in (0.2, 0.6)]
    bound = float(np.mean(push))
    out = tmp_path / "d"
    args = ["design", "--geometry", str(path), "--param", "base_gap=0.2:0.6:2"]
    args += ["--constraint", f"min_push>={bound!r}", "--out", str(out), "-q", *flags]
    assert main(args) == 0
    import json

    summary = json.loads((out / "summary.json").read_text())
    got = [d["reductions"]["min_push"] for d in summary["designs"]]
    assert got == push
    assert [d["feasible"] for d in summary["designs"]] == [p >= bound for p in push]
    assert summary["best"]["reductions"]["min_push"] >= bound


def test_the_report_of_a_machine_file_with_actuator_data(tmp_path):
    import json

    from casing.cli import main

    pytest.importorskip("matplotlib")
    m = hexapod(joint_limits=(0.7, 0.75), leg_diameter=0.08)
    path = tmp_path / "hex.toml"
    path.write_text(m.to_toml())
    out = tmp_path / "r"
    flags = ["--z", "1.0:1.2:2", "--x", "-0.1:0.1:3", "--yaw", "-10:10:3"]
    assert main(["report", "--geometry", str(path), *flags, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    axes = {"x": np.linspace(-0.1, 0.1, 3), "y": 0.0, "z": [1.0, 1.2], "roll": 0.0, "pitch": 0.0}
    want = casing.capability_summary(m, **axes, yaw=np.radians([-10.0, 0.0, 10.0]))
    assert summary["capability"] == pytest.approx(want, rel=1e-12)
    assert "capability.png" in summary["files"]
    assert (out / "capability.png").read_bytes().startswith(b"\x89PNG")
    assert "min_torque" in (out / "summary.md").read_text(encoding="utf-8")
    if (out / "report.html").exists():  # with bokeh: the capability fields among its maps
        assert "torque held in both senses" in (out / "report.html").read_text(encoding="utf-8")
    bare = tmp_path / "bare.toml"
    bare.write_text(hexapod(max_force=None, stiffness=None).to_toml())
    plain = tmp_path / "p"
    assert main(["report", "--geometry", str(bare), *flags, "--out", str(plain), "--quiet"]) == 0
    assert "capability" not in json.loads((plain / "summary.json").read_text(encoding="utf-8"))
    assert not (plain / "capability.png").exists()
