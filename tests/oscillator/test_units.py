"""Values plausible only in another unit: a ``casing.UnitWarning`` (never a
silent change of the number), and messages that say which unit is meant."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import casing
from casing.cli import main

GEO = casing.Geometry.default()


def no_warning(fn):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return fn()


def test_unit_warning_is_a_user_warning_users_can_filter():
    assert issubclass(casing.UnitWarning, UserWarning)
    assert "UnitWarning" in casing.__all__


@pytest.mark.parametrize(
    "call",
    [
        lambda p: casing.manipulability(GEO, p),
        lambda p: casing.jacobians(GEO, p),
        lambda p: casing.inverse_kinematics(GEO, p),
    ],
)
@pytest.mark.parametrize("column, value", [(1, 5.0), (2, -5.0), (3, 15.0)])
def test_angles_that_look_like_degrees_warn_and_are_kept(call, column, value):
    pose = np.array([0.8, 0.0, 0.0, 0.0])
    pose[column] = value
    with pytest.warns(casing.UnitWarning, match="degrees") as record:
        result = call(pose)
    assert "radians" in str(record[0].message)
    # The number is used as given: the same as with the warning filtered out.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", casing.UnitWarning)
        again = call(pose)
    first = result if isinstance(result, np.ndarray) else result.lengths
    second = again if isinstance(again, np.ndarray) else again.lengths
    np.testing.assert_array_equal(first, second)


def test_plausible_poses_do_not_warn():
    poses = np.array([[0.8, 0.3, -0.4, 3.0], [0.6, -1.2, 0.2, -3.1]])
    no_warning(lambda: casing.manipulability(GEO, poses))


def test_z_in_millimetres_warns():
    with pytest.warns(casing.UnitWarning, match="millimetres"):
        casing.inverse_kinematics(GEO, [800.0, 0, 0, 0])


def test_lengths_in_millimetres_warn_in_forward_kinematics():
    lengths = casing.inverse_kinematics(GEO, casing.NEUTRAL_POSE) * 1000
    with pytest.warns(casing.UnitWarning, match="millimetres"):
        casing.forward_kinematics(GEO, lengths)


def test_a_stroke_in_millimetres_warns():
    with pytest.warns(casing.UnitWarning, match="millimetres"):
        casing.Geometry(GEO.base, GEO.platform, GEO.stroke * 1000, GEO.max_rate)
    no_warning(lambda: casing.Geometry(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate))


def test_a_grid_axis_in_degrees_warns_and_its_error_names_the_unit():
    with pytest.warns(casing.UnitWarning, match="degrees"):
        casing.manipulability_grid(GEO, z=0.8, roll=[-5.0, 5.0], pitch=0.0, yaw=0.0)
    # Refused (tilted by 90 degrees or more), with a word about units and no warning.
    with pytest.raises(ValueError, match="radians.*degrees|degrees.*radians"):
        casing.manipulability_grid(GEO, z=0.8, roll=np.linspace(-10, 10, 5), pitch=0.0, yaw=0.0)


def test_a_roll_of_half_pi_is_singular_as_the_readme_says():
    # cos(pi/2) is 6e-17 in floating point, not 0: the pose is accepted, and
    # it is singular (the README's "Conventions and choices").
    m = casing.manipulability(GEO, [0.8, np.pi / 2, 0.0, 0.0])
    assert bool(m.singular)
    assert np.isnan(m.trans.volume)
    with pytest.raises(ValueError, match="tilts"):
        casing.inverse_kinematics(GEO, [0.8, np.pi / 2 + 1e-9, 0.0, 0.0])


def test_the_readme_states_what_a_roll_of_half_pi_gives():
    readme = (Path(__file__).parents[2] / "README.md").read_text(encoding="utf-8")
    assert "6.1e-17" in readme


def test_info_says_a_pose_is_unreachable(capsys):
    with pytest.warns(casing.UnitWarning, match="millimetres"):
        assert main(["info", "--pose", "800,0,0,0"]) == 0
    out = capsys.readouterr().out
    assert "unreachable" in out
    assert main(["info", "--pose", "0.8,0,0,0"]) == 0
    assert "unreachable" not in capsys.readouterr().out


def test_grid_map_warns_when_a_held_value_is_off_the_grid():
    pytest.importorskip("matplotlib")
    from casing.plot import grid_map

    grid = casing.manipulability_grid(
        GEO, z=[0.7, 0.8, 0.9], roll=np.deg2rad([-10, 0, 10]), pitch=0.0, yaw=np.deg2rad([-5, 5])
    )
    with pytest.warns(casing.UnitWarning, match="off the grid") as record:
        plot = grid_map(grid, x="yaw", y="roll", at={"z": 2.0})
    assert "0.9" in str(record[0].message)
    assert plot.held["z"] == 0.9
    with pytest.warns(casing.UnitWarning) as record:
        grid_map(grid, x="yaw", y="z", at={"roll": 5})
    assert any("degrees" in str(w.message) for w in record)
    # Within half a step: the nearest grid value, no warning.
    no_warning(lambda: grid_map(grid, x="yaw", y="roll", at={"z": 0.83}))
