"""The hexapod against the NumPy reference: Jacobians, measures, inverse
kinematics; the reference checked on finite differences of its own inverse
kinematics; invariance under relabelling the legs."""

from __future__ import annotations

import numpy as np
import pytest
from reference import mechanism as ref

import casing

STROKE = (0.7, 1.7)


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 0.3, 0.25, stroke=STROKE, max_rate=[0.1, 0.11, 0.12, 0.1, 0.09, 0.1]
    )


POSES = np.array(
    [
        [0.0, 0.0, 1.2, 0.0, 0.0, 0.0],
        [0.05, -0.03, 1.1, 0.08, -0.05, 0.12],
        [-0.1, 0.07, 1.3, -0.1, 0.1, -0.2],
    ]
)


def test_radial_joints_are_the_references():
    m = hexapod()
    base, plat = ref.radial_joints(1.0, 0.6, 0.3, 0.25)
    np.testing.assert_allclose(m.base, base, atol=1e-15)
    np.testing.assert_allclose(m.platform, plat, atol=1e-15)
    assert m.coordinates == ("x", "y", "z", "roll", "pitch", "yaw")
    assert m.units == ("m", "m", "m", "rad", "rad", "rad")


def test_reference_jacobians_move_one_leg_at_a_time():
    """The reference's own check: moving the pose along column c of T
    (v, then ω as Euler rates) changes leg c alone, at unit rate."""
    m = hexapod()
    q = POSES[1]
    r, p = ref.stewart_pose(q)
    j = ref.jacobians(m.base, m.platform, r, p, np.eye(6))
    h = 1e-6
    for c in range(6):
        v, w = j["J_T"][:, c], j["J_R"][:, c]
        sp, cp, sy, cy = np.sin(q[4]), np.cos(q[4]), np.sin(q[5]), np.cos(q[5])
        e = np.array([[cy * cp, -sy, 0], [sy * cp, cy, 0], [-sp, 0, 1]])
        step = np.concatenate([v, np.linalg.solve(e, w)])
        lp = ref.lengths(m.base, m.platform, *ref.stewart_pose(q + h * step)[::1])
        lm = ref.lengths(m.base, m.platform, *ref.stewart_pose(q - h * step)[::1])
        np.testing.assert_allclose((lp - lm) / (2 * h), np.eye(6)[c], atol=1e-7)


def test_jacobians_and_measures_match_the_reference():
    m = hexapod()
    j = casing.jacobians(m, POSES)
    mm = casing.manipulability(m, POSES)
    assert isinstance(j, casing.mechanism.MechanismJacobians)
    assert j.J_v.shape == (3, 6, 6) and j.J_T.shape == (3, 3, 6) and j.G.shape == (3, 6, 6)
    for k, q in enumerate(POSES):
        want = ref.jacobians(m.base, m.platform, *ref.stewart_pose(q), np.eye(6))
        for f in ("J_b", "J_omega", "J_v", "J_T", "J_R", "lengths"):
            np.testing.assert_allclose(getattr(j, f)[k], want[f], rtol=1e-12, atol=1e-13, err_msg=f)
        np.testing.assert_allclose(j.rcond[k], want["rcond"], rtol=1e-10)
        for part, jac in (("trans", want["J_T"]), ("rot", want["J_R"])):
            w = ref.measures(jac, m.max_rate)
            got = getattr(mm, part)
            np.testing.assert_allclose(got.singular_values[k], w["singular_values"], rtol=1e-12)
            np.testing.assert_allclose(got.volume[k], w["volume"], rtol=1e-12)
            np.testing.assert_allclose(got.isotropy[k], w["isotropy"], rtol=1e-12)
    np.testing.assert_allclose(
        casing.inverse_kinematics(m, POSES),
        [ref.lengths(m.base, m.platform, *ref.stewart_pose(q)) for q in POSES],
        rtol=1e-14,
    )
    assert not j.singular.any() and j.solved.all()
    np.testing.assert_array_equal(casing.platform_pose(m, POSES), POSES)


def test_measures_do_not_depend_on_the_legs_order():
    m = hexapod()
    order = [3, 0, 5, 1, 4, 2]
    p = casing.machines.stewart(
        m.base[order], m.platform[order], stroke=STROKE, max_rate=m.max_rate[order]
    )
    a, b = casing.manipulability(m, POSES), casing.manipulability(p, POSES)
    for part in ("trans", "rot"):
        for f in ("singular_values", "volume", "isotropy"):
            np.testing.assert_allclose(
                getattr(getattr(a, part), f), getattr(getattr(b, part), f), rtol=1e-12
            )
    np.testing.assert_allclose(
        casing.inverse_kinematics(p, POSES), casing.inverse_kinematics(m, POSES)[:, order], rtol=0
    )


def test_a_singular_pose_is_nan_and_flagged():
    """A flat hexapod (platform in the base plane, z = 0) cannot resist a
    vertical force: J_omega is singular."""
    m = hexapod()
    j = casing.jacobians(m, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert j.singular and j.solved
    assert np.isnan(j.J_v).all() and np.isnan(j.J_T).all()
    mm = casing.manipulability(m, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert mm.singular and np.isnan(mm.trans.volume)


def test_grid_axes_in_the_task_order_and_scalars():
    m = hexapod()
    g = casing.manipulability_grid(
        m, yaw=[-0.1, 0.1], z=[1.1, 1.3], x=0.0, y=0.0, roll=[0.0, 0.05], pitch=0.0
    )
    assert isinstance(g, casing.mechanism.MechanismGrid)
    assert g.shape == (1, 1, 2, 2, 1, 2) and tuple(g.axes) == m.coordinates
    assert g.trans.volume.shape == g.shape and g.lengths.shape == (*g.shape, 6)
    np.testing.assert_array_equal(g.z, [1.1, 1.3])
    # Every grid point is the batch's value at that pose.
    poses = np.stack(np.meshgrid(*g.axes.values(), indexing="ij"), -1)
    mm = casing.manipulability(m, poses)
    np.testing.assert_array_equal(g.rot.volume, mm.rot.volume)
    np.testing.assert_array_equal(g.lengths, mm.lengths)
    pi = g.trans.volume_norm[g.reachable]
    assert pi.min() == 0.0 and pi.max() == 1.0
    np.testing.assert_allclose(g.trans.index, g.trans.volume_norm * g.trans.isotropy_norm)


def test_grid_to_xarray_names_the_task():
    pytest.importorskip("xarray")
    m = hexapod()
    g = casing.manipulability_grid(m, x=[0.0, 0.1], y=0, z=1.2, roll=0, pitch=0, yaw=[0, 0.1])
    ds = g.to_xarray()
    assert ds["trans_index"].dims == m.coordinates
    np.testing.assert_array_equal(ds["rot_volume"].values, g.rot.volume)
    assert ds["x"].attrs["units"] == "m" and ds["yaw"].attrs["units"] == "rad"


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda m: casing.manipulability_grid(m, x=0, y=0, z=1), "missing axis 'roll'"),
        (
            lambda m: casing.manipulability_grid(m, x=0, y=0, z=1, roll=0, pitch=0, yaw=0, w=1),
            "unknown axis 'w'",
        ),
        (lambda m: casing.jacobians(m, np.zeros((2, 4))), r"poses must have shape \(..., 6\)"),
        (lambda m: casing.jacobians(m, [0, 0, 1, np.nan, 0, 0]), r"poses\[3\] is NaN"),
        (lambda m: casing.manipulability(m, np.zeros(6), "paper"), "constraint"),
        (lambda m: casing.manipulability(m, np.zeros(6), inputs="with-l5"), "inputs"),
        (lambda m: casing.inverse_kinematics(m, np.zeros(6), l5=0.3), "l5: only for"),
        (lambda m: casing.jacobians(m, np.zeros(6), inputs="bogus"), "inputs must be one of"),
    ],
)
def test_bad_calls_name_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call(hexapod())


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"base": np.zeros((5, 3))}, r"base must have shape \(6, 3\)"),
        ({"stroke": (1.0, 0.5)}, r"leg.stroke\[0\]"),
        ({"max_rate": -1.0}, r"leg.max_rate\[0\]"),
        ({"platform": np.full((6, 3), np.inf)}, r"leg.platform\[0\]"),
        ({"stroke": [1, 2, 3]}, "stroke must have shape"),
    ],
)
def test_bad_machines_name_the_argument(kwargs, message):
    base, plat = ref.radial_joints(1.0, 0.6, 0.3, 0.25)
    args = {"base": base, "platform": plat, "stroke": STROKE, "max_rate": 0.1} | kwargs
    with pytest.raises(ValueError, match=message):
        casing.machines.stewart(
            args["base"], args["platform"], stroke=args["stroke"], max_rate=args["max_rate"]
        )


def test_radial_constructor_refuses_bad_radii_and_gaps():
    with pytest.raises(ValueError, match="base_radius must be positive"):
        casing.machines.stewart_radial(0.0, 0.5, 0.1, 0.1, stroke=STROKE, max_rate=0.1)
    with pytest.raises(ValueError, match="platform_gap"):
        casing.machines.stewart_radial(1.0, 0.5, 0.1, 3.0, stroke=STROKE, max_rate=0.1)
    with pytest.raises(ValueError, match="base_gap must be a scalar"):
        casing.machines.stewart_radial(1.0, 0.5, [0.1], 0.1, stroke=STROKE, max_rate=0.1)
