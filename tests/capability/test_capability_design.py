"""What the machine delivers over a workspace grid, and as constraints of
the optimiser (against a dense sweep)."""

from __future__ import annotations

import numpy as np
import pytest
from reference import capability as cref
from reference import design as dref
from reference import oscillator as ref

import casing
from casing.design import Family, optimize_geometry

AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians([-10.0, 0.0, 10.0]),
    "pitch": np.radians([-10.0, 0.0, 10.0]),
    "yaw": np.radians([-15.0, 0.0, 15.0]),
}


def machine() -> casing.Geometry:
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    return casing.Geometry(
        *g.arrays(),
        l5=g.l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
    )


def reference_torque(geo, pose):
    """The torque held in both senses, from the virtual-work force map."""
    a, _ = cref.force_map(geo.base, geo.platform, pose)
    n = ref.rotation(*pose[1:])[:, 2]
    push, pull = geo.max_force[:, 0], geo.max_force[:, 1]
    best = np.inf
    for sense in (1.0, -1.0):
        c = np.linalg.solve(a, np.concatenate([[0.0], sense * n]))
        with np.errstate(divide="ignore"):
            ratio = np.where(c > 0, push / c, np.where(c < 0, pull / -c, np.inf))
        best = min(best, ratio.min())
    return best


def test_summary_against_the_reference():
    geo = machine()
    s = casing.capability_summary(geo, **AXES)
    assert set(s) == set(casing.CAPABILITY_REDUCTIONS)
    mesh = np.meshgrid(*AXES.values(), indexing="ij")
    poses = np.stack(mesh, axis=-1).reshape(-1, 4)
    lengths = ref.inverse_kinematics(geo.base, geo.platform, poses)
    ok = np.all((lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1]), axis=1)
    assert s["feasible_fraction"] == pytest.approx(ok.mean(), abs=0)
    want = min(reference_torque(geo, p) for p in poses[ok])
    assert s["min_torque"] == pytest.approx(want, rel=1e-9)
    assert s["min_push"] > 0 and s["rot.min_stiffness"] > 0
    plain = casing.capability_summary(casing.Geometry.default(), **AXES)
    assert np.isnan(plain["min_torque"]) and plain["feasible_fraction"] == s["feasible_fraction"]


def test_family_keeps_the_actuator_data():
    geo = machine()
    fam = Family(geo, ["E.x"])
    d = fam.geometry([1.6])
    assert d.max_force is not None and np.array_equal(d.max_force, geo.max_force)
    assert d.stiffness is not None


def reference_min_torque(geo: casing.Geometry) -> float:
    """The smallest torque held in both senses over the reachable poses of
    AXES, from the reference's force map and inverse kinematics: at each
    pose the largest scale of the unit pure torque about the platform's
    normal that every actuator's push (or pull) limit allows."""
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


def test_optimiser_meets_a_torque_requirement():
    """Maximise the GCI of J'_R over E.x with min_torque >= the bound: the
    optimum meets it, and no design of a dense sweep that meets it does
    better by more than the sweep's resolution allows."""
    geo = machine()
    fam = Family(geo, ["E.x"])
    xs = np.linspace(1.3, 1.8, 26)
    # the dense sweep by the NumPy references (not design_sweep or
    # capability_summary, which the optimiser calls)
    designs = [fam.geometry([x]) for x in xs]
    torque = np.array([reference_min_torque(d) for d in designs])
    bound = float(np.median(torque))
    gci = np.array(
        [
            dref.grid_reductions(d.base, d.platform, d.stroke, d.max_rate, AXES)["rot.gci"]
            for d in designs
        ]
    )
    ok = torque >= bound
    best = optimize_geometry(
        fam,
        [(1.3, 1.8)],
        objective="rot.gci",
        constraints={"min_torque": bound},
        seed=1,
        popsize=6,
        maxiter=6,
        **AXES,
    )
    assert best.feasible
    assert best.reductions["min_torque"] >= bound
    again = casing.capability_summary(best.geometry, **AXES)["min_torque"]
    assert again == best.reductions["min_torque"]
    # the optimum is at least the best feasible design of the dense sweep
    # less the GCI's change over one step of it
    step = np.max(np.abs(np.diff(gci)))
    assert best.objective >= gci[ok].max() - step


def test_optimiser_refuses_unknown_names():
    with pytest.raises(ValueError, match="min_torque"):
        optimize_geometry(Family(machine(), ["E.x"]), [(1.3, 1.8)], constraints={"torque": 1.0})


def test_grid_fields_are_the_per_pose_calls():
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    geo = casing.Geometry(
        *g.arrays(),
        l5=g.l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
        joint_limits=0.9,
        leg_diameter=0.3,
    )
    grid = casing.capability_grid(geo, **AXES)
    assert grid.torque is not None and grid.torque.shape == (3, 3, 3, 3)
    mesh = np.meshgrid(*AXES.values(), indexing="ij")
    poses = np.stack(mesh, axis=-1)
    torque = casing.force_capability(geo, poses, "torque")
    np.testing.assert_array_equal(grid.torque, torque.capability)
    np.testing.assert_array_equal(grid.torque_binding, torque.binding)
    np.testing.assert_array_equal(grid.rot_stiffness, casing.stiffness(geo, poses).rot)
    np.testing.assert_array_equal(grid.feasible, casing.feasible(geo, poses))
    m = casing.manipulability_grid(geo, **AXES)
    np.testing.assert_array_equal(grid.reachable, m.reachable)
    ds = grid.to_xarray()
    assert ds["torque"].attrs["units"] == "N m" and ds["push"].dims == ("z", "roll", "pitch", "yaw")
    s = casing.capability_summary(geo, **AXES)
    assert grid.feasible is not None
    assert s["min_torque"] == grid.torque[grid.feasible].min()
    assert s["feasible_fraction"] == grid.feasible.mean()
    plain = casing.capability_grid(casing.Geometry.default(), **AXES)
    assert plain.torque is None and plain.feasible is None
