"""Tests for the survivors of the fourth mutation-testing pass
(docs/testing.md, "Fourth pass"): each pins a behaviour that a one-line
mutant changed without any test noticing."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.cli import main

DEG = np.pi / 180


def hexapod():
    return casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * DEG,
        15 * DEG,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        leg_diameter=0.08,
        max_force=(2.0e5, 1.2e5),
        stiffness=1.5e8,
        joint_limits=(0.7, 0.6),
    )


def test_a_mechanism_grid_with_capability_fields_computes_them():
    # capability_mechanism.mechanism_grid mutant 28: the fields' options not
    # passed to the native grid (no test asked a Mechanism's grid for them).
    m = hexapod()
    axes = {"x": [-0.05, 0.04], "y": 0.02, "z": [1.1, 1.3], "roll": 0.0, "pitch": 0.03, "yaw": 0.1}
    g = casing.manipulability_grid(m, fields=["push", "feasible"], **axes)
    mesh = np.meshgrid(*(np.atleast_1d(axes[c]) for c in m.coordinates), indexing="ij")
    poses = np.stack(mesh, axis=-1)
    assert g.capability is not None and sorted(g.capability) == ["feasible", "push"]
    np.testing.assert_array_equal(
        g.capability["push"], casing.force_capability(m, poses, "push").capability
    )
    np.testing.assert_array_equal(g.capability["feasible"], casing.limits(m, poses).feasible)


def test_info_of_a_machine_file_says_which_legs_are_outside_their_strokes(tmp_path, capsys):
    # cli.info.run_mechanism mutant 73 (a leg inside only at its upper stroke
    # limit): the level pose at mid-stroke has every leg inside, and at
    # z = 2.5 m every leg is at least 2.5 m long, past the 1.5 m limit.
    m = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=0.1)
    path = tmp_path / "hex.toml"
    path.write_text(m.to_toml())
    assert main(["info", "--geometry", str(path)]) == 0
    assert "unreachable" not in capsys.readouterr().out
    assert main(["info", "--geometry", str(path), "--pose", "0,0,2.5,0,0,0"]) == 0
    out = capsys.readouterr().out
    assert f"unreachable: {', '.join(m.names)} outside the stroke limits" in out


def test_a_non_numeric_l5_of_a_capability_grid_is_named():
    # grid._with_capability mutant 36 (the name given to the l5 check made
    # "XXl5XX"): the message names the argument, whole.
    with pytest.raises(TypeError, match=r"^l5 must be a real numeric array, got dtype <U3$"):
        casing.manipulability_grid(
            casing.Geometry.default(), fields=["push"], l5="abc", z=[0.8], roll=0.0, pitch=0.0
        )


def test_a_two_dimensional_axis_of_a_mechanism_sweep_is_named_whole():
    # design.machine_sweep.task_axes mutant 35 (the message made None).
    from casing.design import Family, design_sweep

    family = Family(hexapod(), ["platform_radius"])
    axes = {"x": 0.0, "y": 0.0, "z": [[1.1, 1.2]], "roll": 0.0, "pitch": 0.0, "yaw": 0.0}
    with pytest.raises(
        ValueError, match=r"^z must be a scalar or a non-empty 1-D array, got \(1, 2\)$"
    ):
        design_sweep(family, [[0.6]], **axes)


def test_a_leg_exactly_at_its_stroke_end_is_reachable():
    # capability.limits mutant 289 (`stroke.margin > 0` for `>= 0`): the
    # stroke limits are inclusive. l2's upper limit set to exactly its
    # length at the pose (the same inverse kinematics): margin 0, reachable;
    # one double shorter, not.
    g = casing.Geometry.default()
    b, p, s, w = g.arrays()
    pose = np.array([0.8, 0.02, -0.03, 0.01])
    length = casing.inverse_kinematics(g, pose)[1]
    for top, reachable in [(length, True), (np.nextafter(length, 0.0), False)]:
        s2 = s.copy()
        s2[1, 1] = top
        geo = casing.Geometry(b, p, s2, w, l5=g.l5, joint_limits=0.9, leg_diameter=0.05)
        lim = casing.limits(geo, pose)
        assert bool(lim.reachable) is reachable
        assert bool(lim.stroke_margin == 0.0) is reachable
