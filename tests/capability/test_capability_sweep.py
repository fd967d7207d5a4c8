"""What the machine delivers as reductions: the grid's summary, the design
sweep's capability columns (against a dense sweep of the NumPy reference's
virtual-work force map) and ``casing design`` constraints on them."""

from __future__ import annotations

import json

import numpy as np
import pytest
from reference import capability as cref
from reference import oscillator as ref

import casing
from casing.design import Family, design_sweep

AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians([-10.0, 0.0, 10.0]),
    "pitch": np.radians([-10.0, 10.0]),
    "yaw": np.radians([-15.0, 0.0, 15.0]),
}


def machine() -> casing.Geometry:
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    return casing.Geometry(*g.arrays(), l5=g.l5, max_force=c.max_force, stiffness=c.stiffness)


def reference_min_torque(geo: casing.Geometry) -> float:
    """The smallest torque held in both senses over the reachable poses,
    from the reference's force map and inverse kinematics."""
    mesh = np.meshgrid(*AXES.values(), indexing="ij")
    poses = np.stack(mesh, axis=-1).reshape(-1, 4)
    lengths = ref.inverse_kinematics(geo.base, geo.platform, poses)
    ok = np.all((lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1]), axis=1)
    push, pull = geo.max_force[:, 0], geo.max_force[:, 1]
    best = np.inf
    for pose in poses[ok]:
        a, _ = cref.force_map(geo.base, geo.platform, pose)
        n = ref.rotation(*pose[1:])[:, 2]
        for sense in (1.0, -1.0):
            c = np.linalg.solve(a, np.concatenate([[0.0], sense * n]))
            with np.errstate(divide="ignore"):
                ratio = np.where(c > 0, push / c, np.where(c < 0, pull / -c, np.inf))
            best = min(best, ratio.min())
    return float(best)


def test_grid_summary_adds_what_the_machine_delivers():
    geo = machine()
    fields = [*casing.FIELDS, "torque", "push", "pull", "rot_stiffness"]
    s = casing.manipulability_grid(geo, fields=fields, **AXES).summary()
    want = casing.capability_summary(geo, **AXES)
    for name in ("min_torque", "min_push", "min_pull", "rot.min_stiffness"):
        assert s[name] == want[name]
    assert "feasible_fraction" not in s.reductions  # no feasible field asked for
    assert s["min_torque"] == pytest.approx(reference_min_torque(geo), rel=1e-9)
    assert "min_torque" in repr(s) and "N m" in repr(s)


def test_design_sweep_capability_columns_against_the_reference():
    geo = machine()
    fam = Family(geo, ["E.x"])
    xs = np.linspace(1.35, 1.75, 5)
    sweep = design_sweep(fam, xs[:, None], capability=True, **AXES)
    assert sweep.capability is not None and sweep.capability.shape == (5, 6)
    for k, x in enumerate(xs):
        d = fam.geometry([x])
        assert sweep["min_torque"][k] == casing.capability_summary(d, **AXES)["min_torque"]
        assert sweep["min_torque"][k] == pytest.approx(reference_min_torque(d), rel=1e-9)
    ds = sweep.to_xarray()
    assert ds["min_torque"].attrs["units"] == "N m"
    plain = design_sweep(fam, xs[:, None], **AXES)
    np.testing.assert_array_equal(plain.reductions, sweep.reductions)
    with pytest.raises(KeyError):
        plain["min_torque"]


def test_casing_design_takes_capability_constraints(tmp_path):
    geo = machine()
    path = tmp_path / "g.toml"
    geo.to_file(path)
    out = tmp_path / "d"
    ws = ["--z", "0.6:1:3", "--roll=-10:10:3", "--pitch=-10:10:2", "--yaw=-15:15:3"]
    argv = ["design", "--geometry", str(path), "--param", "E.x=1.4:1.7:3", "-q"]
    argv += ["--out", str(out), "--constraint", "min_torque>=1.0e6", "--no-html", *ws]
    from casing.cli import main

    assert main(argv) in (0, 1)
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    first = summary["designs"][0]
    assert "min_torque" in first["reductions"]
    for d in summary["designs"]:
        assert d["feasible"] == (d["valid"] and d["reductions"]["min_torque"] >= 1.0e6)
