"""Capability fields of any Mechanism's grid (manipulability_grid(machine,
fields=[...])): against the independent linear programmes and compliance at
sampled poses, bit for bit the per-pose calls, the measures unchanged, the
units of to_xarray(), and what is refused."""

from __future__ import annotations

import numpy as np
import pytest
from reference import mechanism as mref
from reference import mechanism_capability as mcref

import casing

DEG = np.pi / 180
PUSH, PULL = 2.0e5, 1.2e5

HEX_AXES = {
    "x": [-0.05, 0.04],
    "y": 0.02,
    "z": [1.1, 1.3],
    "roll": [-0.05, 0.05],
    "pitch": 0.03,
    "yaw": [-0.1, 0.0, 0.12],
}
TRI_AXES = {"z": [0.7, 0.9], "roll": [-0.1, 0.1], "pitch": [0.0, 0.05]}


def hexapod(**extra):
    data = {"max_force": (PUSH, PULL), "stiffness": 1.5e8, "joint_limits": (0.7, 0.6)}
    data.update(extra)
    return casing.machines.stewart_radial(
        1.0, 0.6, 20 * DEG, 15 * DEG, stroke=(0.6, 1.6), max_rate=0.15, leg_diameter=0.08, **data
    )


def tripod(**extra):
    data = {"max_force": [(1e4, 6e3), (1.2e4, 6e3), (1e4, 8e3)], "stiffness": 5e7}
    data.update(extra)
    return casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, **data)


def mesh(m, axes):
    grid = np.meshgrid(*(np.atleast_1d(axes[c]) for c in m.coordinates), indexing="ij")
    return np.stack(grid, axis=-1)


def test_hexapod_fields_are_the_linear_programmes_and_the_compliance():
    m = hexapod()
    g = casing.manipulability_grid(m, fields=list(casing.CAPABILITY_FIELDS), **HEX_AXES)
    assert isinstance(g, casing.mechanism.MechanismGrid)
    cap = g.capability
    assert cap is not None and set(cap) == set(casing.CAPABILITY_FIELDS)
    p = mesh(m, HEX_AXES)
    for index in [(0, 0, 0, 0, 0, 0), (1, 0, 1, 1, 0, 2), (0, 0, 1, 0, 0, 1)]:
        q = p[index]
        a = mcref.stewart_map(m.base, m.platform, q)
        r, pos = mref.stewart_pose(q)
        axis = np.concatenate([np.zeros(3), r[:, 2]])
        torque = min(mcref.lp_capability(a, [PUSH] * 6, [PULL] * 6, d) for d in (axis, -axis))
        assert cap["torque"][index] == pytest.approx(torque, rel=1e-7)
        for name, fz in (("push", -1.0), ("pull", 1.0)):
            d = np.zeros(6)
            d[2] = fz
            want = mcref.lp_capability(a, [PUSH] * 6, [PULL] * 6, d)
            assert cap[name][index] == pytest.approx(want, rel=1e-7)
        jv = mref.jacobians(m.base, m.platform, r, pos, np.eye(6))["J_v"]
        c = jv @ jv.T / 1.5e8
        k_t = 1 / np.linalg.eigvalsh(c[:3, :3]).max()
        k_r = 1 / np.linalg.eigvalsh(c[3:, 3:]).max()
        assert cap["trans_stiffness"][index] == pytest.approx(k_t, rel=1e-9)
        assert cap["rot_stiffness"][index] == pytest.approx(k_r, rel=1e-9)
    assert cap["torque_binding"].dtype == np.int8 and cap["feasible"].dtype == np.bool_
    assert set(np.unique(cap["push_binding"])) <= set(range(6))


def test_the_fields_are_the_per_pose_calls_and_the_measures_unchanged():
    m = hexapod()
    g = casing.manipulability_grid(
        m, fields=["torque", "push_binding", "rot_stiffness", "limit_margin"], **HEX_AXES
    )
    plain = casing.manipulability_grid(m, **HEX_AXES)
    for part in ("trans", "rot"):
        for f in ("singular_values", "volume", "isotropy", "volume_norm", "isotropy_norm", "index"):
            a, b = getattr(getattr(g, part), f), getattr(getattr(plain, part), f)
            np.testing.assert_array_equal(a, b, err_msg=f"{part}.{f}")
    for f in ("lengths", "reachable", "singular", "solved"):
        np.testing.assert_array_equal(getattr(g, f), getattr(plain, f), err_msg=f)
    assert plain.capability is None
    cap = g.capability
    assert cap is not None
    assert set(cap) == {"torque", "push_binding", "rot_stiffness", "limit_margin"}
    p = mesh(m, HEX_AXES)
    np.testing.assert_array_equal(cap["torque"], casing.force_capability(m, p, "torque").capability)
    np.testing.assert_array_equal(
        cap["push_binding"], casing.force_capability(m, p, "push").binding
    )
    np.testing.assert_array_equal(cap["rot_stiffness"], casing.stiffness(m, p).rot)
    np.testing.assert_array_equal(cap["limit_margin"], casing.limits(m, p).margin)
    assert "capability.torque" in repr(g)


def test_to_xarray_labels_the_fields_with_their_units():
    m = hexapod()
    ds = casing.manipulability_grid(
        m, fields=["torque", "pull", "trans_stiffness", "rot_stiffness", "feasible"], **HEX_AXES
    ).to_xarray()
    units = {n: ds[n].attrs.get("units") for n in ("torque", "pull", "trans_stiffness")}
    assert units == {"torque": "N m", "pull": "N", "trans_stiffness": "N m-1"}
    assert ds["rot_stiffness"].attrs["units"] == "N m rad-1"
    assert ds["torque"].dims == m.coordinates
    assert ds["feasible"].dtype == bool and "long_name" in ds["feasible"].attrs
    assert "rot_index" in ds and "lengths" in ds  # the measures are there too


def test_a_tripod_has_push_and_pull_but_no_torque():
    t = tripod()
    g = casing.manipulability_grid(t, fields=["push", "pull", "trans_stiffness"], **TRI_AXES)
    p = mesh(t, TRI_AXES)
    push, pull = t.max_force[:, 0], t.max_force[:, 1]
    for index in [(0, 0, 0), (1, 1, 1)]:
        a = mcref.rps3_map(t.base, t.platform, t.axes, p[index])
        want = mcref.lp_capability(a, push, pull, [-1.0, 0.0, 0.0])
        # the reference's twist basis is a central difference
        assert g.capability["push"][index] == pytest.approx(want, rel=1e-6)
    np.testing.assert_array_equal(
        g.capability["pull"], casing.force_capability(t, p, "pull").capability
    )
    with pytest.raises(ValueError, match="'torque': a rps3 machine has no rotation"):
        casing.manipulability_grid(t, fields=["torque"], **TRI_AXES)


def test_bad_fields_and_missing_data_are_refused():
    bare = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.6, 1.6), max_rate=0.1)
    with pytest.raises(ValueError, match="'push' needs the machine's max_force"):
        casing.manipulability_grid(bare, fields=["push"], **HEX_AXES)
    with pytest.raises(ValueError, match="'feasible' needs the machine's joint_limits"):
        casing.manipulability_grid(hexapod(joint_limits=None), fields=["feasible"], **HEX_AXES)
    with pytest.raises(ValueError, match="unknown field 'torq'"):
        casing.manipulability_grid(hexapod(), fields=["torq"], **HEX_AXES)
    with pytest.raises(TypeError, match="fields must be a sequence"):
        casing.manipulability_grid(hexapod(), fields="torque", **HEX_AXES)
    with pytest.raises(ValueError, match="missing axis 'yaw'"):
        casing.manipulability_grid(hexapod(), fields=["push"], x=0, y=0, z=1.2, roll=0, pitch=0)
    # measure names are accepted (the grid holds every measure anyway)
    g = casing.manipulability_grid(hexapod(), fields=["rot.index"], **HEX_AXES)
    assert g.capability is None and g.rot.index is not None


def test_a_pickled_machine_keeps_its_actuator_data():
    """Dask's worker processes get the machine pickled: its data with it."""
    import pickle

    m = hexapod(base_axes=(0.0, 0.1, 1.0))
    back = pickle.loads(pickle.dumps(m))
    assert back == m
    for name in ("max_force", "stiffness", "joint_limits", "leg_diameter", "base_axes"):
        np.testing.assert_array_equal(getattr(back, name), getattr(m, name), err_msg=name)
    assert back.platform_axes is None
