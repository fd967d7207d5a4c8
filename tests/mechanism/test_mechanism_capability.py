"""What a hexapod and a 3-RPS deliver (casing.force_capability,
load_factor, stiffness, limits on a Mechanism) against the independent
references: linear programmes over the force box, the compliance of the
reference Jacobians, joint angles from the joints and sampled leg
distances; and the actuator data on Mechanism, in constructors and files."""

from __future__ import annotations

import numpy as np
import pytest
from reference import capability as cref
from reference import mechanism as mref
from reference import mechanism_capability as mcref

import casing
from casing import capability_mechanism as cm

DEG = np.pi / 180
PUSH, PULL = 2.0e5, 1.2e5


def hexapod(**extra):
    data = {"max_force": (PUSH, PULL), "stiffness": 1.5e8, "joint_limits": (0.7, 0.6)}
    data.update(extra)
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15, leg_diameter=0.08, **data
    )


def tripod():
    return casing.machines.rps3(
        0.6,
        0.35,
        stroke=(0.4, 1.4),
        max_rate=0.1,
        max_force=[(1e4, 6e3), (1.2e4, 6e3), (1e4, 8e3)],
        stiffness=5e7,
        joint_limits=(1.2, 1.0),
        leg_diameter=0.05,
    )


HEX_POSES = np.array(
    [
        [0.0, 0.0, 1.2, 0.0, 0.0, 0.0],
        [0.05, -0.03, 1.1, 3 * DEG, -2 * DEG, 8 * DEG],
        [-0.08, 0.06, 1.35, -5 * DEG, 4 * DEG, -12 * DEG],
    ]
)
TRI_POSES = np.array([[0.8, 0.0, 0.0], [0.7, 0.1, -0.12], [0.95, -0.15, 0.1]])


def hex_map(m, q):
    return mcref.stewart_map(m.base, m.platform, q)


def tri_map(m, e):
    return mcref.rps3_map(m.base, m.platform, m.axes, e)


@pytest.mark.parametrize("name", ["push", "pull", "torque+", "torque-", "torque"])
def test_hexapod_capability_is_the_linear_programme(name):
    m = hexapod()
    fc = casing.force_capability(m, HEX_POSES, name)
    assert fc.capability.shape == (3,) and fc.names == m.names
    for k, q in enumerate(HEX_POSES):
        a = hex_map(m, q)
        r, _ = mref.stewart_pose(q)
        up = np.zeros(6)
        senses = []
        if name in ("push", "pull"):
            up[2] = -1.0 if name == "push" else 1.0
            senses = [up]
        else:
            axis = np.concatenate([np.zeros(3), r[:, 2]])
            senses = {"torque+": [axis], "torque-": [-axis], "torque": [axis, -axis]}[name]
        want = min(mcref.lp_capability(a, [PUSH] * 6, [PULL] * 6, d) for d in senses)
        assert fc.capability[k] == pytest.approx(want, rel=1e-7)
        if len(senses) == 1:
            np.testing.assert_allclose(fc.direction[k], senses[0], atol=1e-15)
        assert 0 <= fc.binding[k] < 6


def test_hexapod_vector_directions_and_load_factor_are_the_linear_programmes():
    m = hexapod()
    rng = np.random.default_rng(3)
    d = rng.normal(size=(3, 6))
    fc = casing.force_capability(m, HEX_POSES, d)
    w = np.array([1e3, -2e3, 5e4, 3e3, -1e3, 2e3])
    lf = casing.load_factor(m, HEX_POSES, w)
    for k, q in enumerate(HEX_POSES):
        a = hex_map(m, q)
        assert fc.capability[k] == pytest.approx(
            mcref.lp_capability(a, [PUSH] * 6, [PULL] * 6, d[k]), rel=1e-7
        )
        assert lf.factor[k] == pytest.approx(
            mcref.lp_load_factor(a, [PUSH] * 6, [PULL] * 6, w), rel=1e-7
        )
        np.testing.assert_allclose(a @ lf.forces[k], w, rtol=1e-9, atol=1e-6)


def test_tripod_push_pull_and_load_are_the_linear_programmes():
    m = tripod()
    push, pull = m.max_force[:, 0], m.max_force[:, 1]
    lf = casing.load_factor(m, TRI_POSES, [2e3, 50.0, -80.0])
    for name, sign in (("push", -1.0), ("pull", 1.0)):
        fc = casing.force_capability(m, TRI_POSES, name)
        for k, e in enumerate(TRI_POSES):
            a = tri_map(m, e)
            want = mcref.lp_capability(a, push, pull, [sign, 0.0, 0.0])
            # the reference's G is a central difference (h = 1e-6)
            assert fc.capability[k] == pytest.approx(want, rel=1e-6)
    for k, e in enumerate(TRI_POSES):
        a = tri_map(m, e)
        assert lf.factor[k] == pytest.approx(
            mcref.lp_load_factor(a, push, pull, [2e3, 50.0, -80.0]), rel=1e-6
        )
    with pytest.raises(ValueError, match="'push', 'pull' for a rps3"):
        casing.force_capability(m, TRI_POSES, "torque")


def test_hexapod_stiffness_is_the_reference_compliance():
    m = hexapod(stiffness=[1e8, 1.2e8, 1.4e8, 1e8, 1.1e8, 1.3e8])
    s = casing.stiffness(m, HEX_POSES)
    for k, q in enumerate(HEX_POSES):
        r, p = mref.stewart_pose(q)
        jv = mref.jacobians(m.base, m.platform, r, p, np.eye(6))["J_v"]
        c = jv @ np.diag(1 / m.stiffness) @ jv.T
        np.testing.assert_allclose(s.compliance[k], c, rtol=1e-9, atol=1e-20)
        assert s.trans[k] == pytest.approx(1 / np.linalg.eigvalsh(c[:3, :3]).max(), rel=1e-9)
        assert s.rot[k] == pytest.approx(1 / np.linalg.eigvalsh(c[3:, 3:]).max(), rel=1e-9)


def test_hexapod_limits_against_the_joints_and_sampled_segments():
    m = hexapod()
    lim = casing.limits(m, HEX_POSES)
    assert lim.labels[0] == "l1 stroke" and lim.labels[-1] == "clearance"
    for k, q in enumerate(HEX_POSES):
        r, p = mref.stewart_pose(q)
        up = np.tile([0.0, 0.0, 1.0], (6, 1))
        want = mcref.joint_angles(m.base, m.platform, r, p, up, up)
        np.testing.assert_allclose(lim.joint_angles[k], want, atol=1e-12)
        assert lim.joint_margin[k] == pytest.approx((m.joint_limits - want).min(), abs=1e-12)
        tops = p + m.platform @ r.T
        best = np.inf
        for i in range(6):
            for j in range(i + 1, 6):
                d, err = cref.sampled_distance(m.base[i], tops[i], m.base[j], tops[j])
                best = min(best, d - 0.08)
        assert lim.clearance[k] <= best + 1e-12
        assert lim.clearance[k] >= best - 0.01
    np.testing.assert_array_equal(
        lim.feasible, lim.reachable & (lim.joint_margin >= 0) & (lim.clearance >= 0)
    )
    np.testing.assert_array_equal(casing.feasible(m, HEX_POSES), lim.feasible)


def test_data_missing_or_bad_is_refused_clearly():
    bare = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.6, 1.6), max_rate=0.1)
    with pytest.raises(ValueError, match="force_capability needs the machine's max_force"):
        casing.force_capability(bare, HEX_POSES, "push")
    with pytest.raises(ValueError, match="stiffness needs the machine's stiffness"):
        casing.stiffness(bare, HEX_POSES)
    with pytest.raises(ValueError, match="limits needs the machine's joint_limits"):
        casing.limits(bare, HEX_POSES)
    with pytest.raises(ValueError, match=r"max_force\[0, 1\] is -1.0 N"):
        hexapod(max_force=(1.0, -1.0))
    with pytest.raises(ValueError, match=r"joint_limits must have shape \(6, 2\)"):
        hexapod(joint_limits=[0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="poses must have shape"):
        casing.force_capability(hexapod(), np.zeros((2, 4)), "push")
    with pytest.raises(ValueError, match="l5: only for a casing.Geometry"):
        casing.force_capability(hexapod(), HEX_POSES, "push", l5=0.3)
    with pytest.raises(ValueError, match="direction must be one of"):
        casing.force_capability(hexapod(), HEX_POSES, "lift")


def test_actuator_data_round_trips_through_files(tmp_path):
    m = hexapod(base_axes=(0.0, 0.1, 1.0))
    text = m.to_toml()
    assert "max_force = [200000.0, 120000.0]" in text and "base_axis = " in text
    again = casing.Mechanism.from_toml(text)
    assert again == m and again.stiffness is not None
    assert again != hexapod(stiffness=2e8)
    t = tripod()
    assert casing.Mechanism.from_toml(t.to_toml()) == t
    cut = text.replace("stiffness = 150000000.0\n", "", 1)
    with pytest.raises(ValueError, match=r"leg\[0\].stiffness: missing \(give it for every leg"):
        casing.Mechanism.from_toml(cut)
    with pytest.raises(ValueError, match=r"leg\[0\].leg_diameter: expected a number"):
        casing.Mechanism.from_toml(text.replace("leg_diameter = 0.08", 'leg_diameter = "x"', 1))


def test_named_directions_per_kind():
    assert cm.DIRECTIONS["rps3"] == ("push", "pull")
    assert "torque" in cm.DIRECTIONS["stewart"]
    assert cm.parts(hexapod()) == {"trans": (0, 1, 2), "rot": (3, 4, 5)}
    assert cm.parts(tripod()) == {"trans": (0,), "rot": (1, 2)}


def test_the_grid_of_a_hexapod_and_a_tripod_is_the_per_pose_calls_bit_for_bit():
    m = hexapod()
    axes = {
        "x": [-0.05, 0.04],
        "y": 0.02,
        "z": [1.1, 1.3],
        "roll": [-0.05, 0.05],
        "pitch": 0.03,
        "yaw": [-0.1, 0.0, 0.12],
    }
    w = [1e3, 0.0, 4e4, 0.0, 2e3, -1e3]
    g = casing.mechanism_capability_grid(m, wrench=w, **axes)
    mesh = np.meshgrid(*(np.atleast_1d(axes[c]) for c in m.coordinates), indexing="ij")
    p = np.stack(mesh, axis=-1)
    for name in ("torque", "push", "pull"):
        fc = casing.force_capability(m, p, name)
        np.testing.assert_array_equal(g.fields[name], fc.capability, err_msg=name)
        np.testing.assert_array_equal(g.fields[f"{name}_binding"], fc.binding, err_msg=name)
    lf = casing.load_factor(m, p, w)
    np.testing.assert_array_equal(g.fields["load_factor"], lf.factor)
    np.testing.assert_array_equal(g.fields["load_binding"], lf.binding)
    s = casing.stiffness(m, p)
    np.testing.assert_array_equal(g.fields["trans_stiffness"], s.trans)
    np.testing.assert_array_equal(g.fields["rot_stiffness"], s.rot)
    lim = casing.limits(m, p)
    np.testing.assert_array_equal(g.fields["feasible"], lim.feasible)
    np.testing.assert_array_equal(g.fields["limit_binding"], lim.binding)
    ds = g.to_xarray()
    assert ds["torque"].attrs["units"] == "N m" and ds["torque"].dims == m.coordinates
    t = tripod()
    gt = casing.mechanism_capability_grid(t, z=[0.7, 0.9], roll=[-0.1, 0.1], pitch=0.05)
    assert "torque" not in gt.fields
    pt = np.stack(np.meshgrid([0.7, 0.9], [-0.1, 0.1], [0.05], indexing="ij"), axis=-1)
    np.testing.assert_array_equal(
        gt.fields["push"], casing.force_capability(t, pt, "push").capability
    )
    with pytest.raises(ValueError, match="missing axis 'pitch'"):
        casing.mechanism_capability_grid(t, z=0.8, roll=0.0)
