"""The capability reductions inside the optimiser: with l5 placed where the
caller says, the actuators' constraint and l5 driven (``inputs="with-l5"``),
the reductions reported for the optimum are those of the linear programme
over its force box (the reference), and a design that is not a geometry
gets none. A tiny grid and population (found by mutation testing,
docs/testing.md)."""

from __future__ import annotations

import numpy as np
import pytest
from reference import capability as cref
from reference import oscillator as ref

import casing
from casing.design import Family, optimize_geometry

pytest.importorskip("scipy")

PUSH = np.array([1.2e6, 1.0e6, 1.1e6, 1.3e6])
PULL = np.array([0.8e6, 0.7e6, 0.9e6, 0.6e6])
L5_FORCE = np.array([2.0e4, 1.5e4])  # small enough to bind
DEG = np.pi / 180
AXES = {"z": [0.75, 0.9], "roll": [-6 * DEG, 6 * DEG], "pitch": [4 * DEG], "yaw": [-8 * DEG, 0.0]}
L5_AT = 0.2  # not mid-stroke (0.3)


def machine() -> casing.Geometry:
    g = casing.Geometry.default()
    assert g.l5 is not None
    l5 = casing.L5(*g.l5.arrays(), max_force=L5_FORCE)
    return casing.Geometry(*g.arrays(), l5=l5, max_force=np.column_stack([PUSH, PULL]))


def reference_summary(geo, constraint):
    """feasible_fraction and min_torque over AXES, l5 at L5_AT and driven:
    the torque held in both senses by the linear programme with the guide."""
    assert geo.l5 is not None
    poses = ref.grid_poses(*AXES.values()).reshape(-1, 4)
    bases = ref.bases_at(geo.base, geo.l5.anchor, geo.l5.direction, L5_AT)
    rot = ref.rotation(poses[:, 1], poses[:, 2], poses[:, 3])
    legs, _, _ = ref.legs_from_rotation(bases, geo.platform, poses[:, 0], rot)
    lengths = np.linalg.norm(legs, axis=-1)
    ok = np.all((lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1]), axis=1)
    torque = np.inf
    for pose in poses[ok]:
        a, u = cref.force_map(bases, geo.platform, pose, constraint)
        n = ref.rotation(*pose[1:])[:, 2]
        guide = (u, geo.l5.direction, L5_FORCE[0], L5_FORCE[1])
        for sense in (1.0, -1.0):
            d = np.concatenate([[0.0], sense * n])
            alpha, _ = cref.lp_capability(a, PUSH, PULL, d, guide=guide)
            torque = min(torque, alpha)
    return ok.mean(), torque


@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_the_optimum_reports_the_reference_capability(constraint):
    fam = Family(machine(), ["E.x"])
    best = optimize_geometry(
        fam,
        [(1.35, 1.75)],
        objective="min_torque",
        constraints={"feasible_fraction": 0.5},
        l5=L5_AT,
        inputs="with-l5",
        constraint=constraint,
        seed=2,
        popsize=3,
        maxiter=1,
        **AXES,
    )
    fraction, torque = reference_summary(best.geometry, constraint)
    assert best.reductions["feasible_fraction"] == fraction
    assert best.feasible == (fraction >= 0.5)
    assert best.reductions["min_torque"] == pytest.approx(torque, rel=1e-8)
    assert best.objective == best.reductions["min_torque"]
    # Every reduction is reported: the design sweep's and the capability ones.
    assert list(best.reductions) == [*casing.REDUCTIONS, *casing.CAPABILITY_REDUCTIONS]


def test_the_two_constraints_and_l5_give_different_torques():
    # So that the test above tells them apart: the constraint, where l5 is
    # and whether it is driven each change the torque.
    geo = Family(machine(), ["E.x"]).geometry([1.5])
    exact = reference_summary(geo, "exact")[1]
    paper = reference_summary(geo, "paper")[1]
    assert abs(exact - paper) > 1e-3 * exact
    at = casing.capability_summary(geo, l5=L5_AT, inputs="with-l5", **AXES)["min_torque"]
    assert at == pytest.approx(exact, rel=1e-8)
    mid = casing.capability_summary(geo, l5=0.3, inputs="with-l5", **AXES)["min_torque"]
    held = casing.capability_summary(geo, l5=L5_AT, inputs="fixed-l5", **AXES)["min_torque"]
    assert abs(mid - exact) > 1e-3 * exact and abs(held - exact) > 1e-3 * exact


def test_a_design_that_is_not_a_geometry_has_no_capability():
    # l14.stroke.min above l14.stroke.max (1.45 m) is not a geometry: it is
    # never the optimum, and a valid design is.
    fam = Family(machine(), ["l14.stroke.min"])
    best = optimize_geometry(
        fam,
        [(0.3, 2.5)],
        objective="min_torque",
        l5=L5_AT,
        inputs="with-l5",
        seed=4,
        popsize=4,
        maxiter=2,
        **AXES,
    )
    assert best.feasible and best.values[0] < 1.45
    assert np.isfinite(best.reductions["min_torque"])
    with pytest.raises(ValueError, match="^l5: the capability reductions take l5 as None or one"):
        optimize_geometry(
            fam, [(0.3, 1.0)], objective="min_torque", l5=[0.2, 0.3], popsize=4, maxiter=1, **AXES
        )
