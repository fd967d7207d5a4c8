"""casing.plot.capability_map: the capability fields of a grid as maps in
kN·m, kN, MN/m (the values the references' linear programmes give, scaled),
the binding actuator with its names, infeasible poses hatched; the same map
from the Dataset; a hexapod's over x × y."""

from __future__ import annotations

import numpy as np
import pytest
from reference import capability as cref
from reference import mechanism as mref
from reference import mechanism_capability as mcref

import casing
from casing.plot import capability_map

pytest.importorskip("matplotlib")

DEG = np.pi / 180
AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians(np.linspace(-10, 10, 5)),
    "pitch": np.radians([-8.0, 0.0, 3.0]),
    "yaw": np.radians(np.linspace(-15, 15, 7)),
}


@pytest.fixture(scope="module")
def grid():
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    geo = casing.Geometry(
        *g.arrays(),
        l5=g.l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
        joint_limits=1.2,
        leg_diameter=0.1,
    )
    fields = ["reachable", "singular", "lengths", *casing.CAPABILITY_FIELDS]
    return casing.manipulability_grid(geo, fields=fields, **AXES)


def test_torque_map_is_the_linear_programme_in_kn_m(grid):
    m = capability_map(grid, "torque", x="yaw", y="roll")
    assert m.values.shape == (5, 7)  # rows along roll
    iz, ip = 1, 1  # the neutral z and pitch = 0
    np.testing.assert_array_equal(m.values, grid.capability["torque"][iz, :, ip, :] * 1e-3)
    geo = grid.geometry
    push, pull = geo.max_force[:, 0], geo.max_force[:, 1]
    for ir, iy in [(0, 0), (2, 3), (4, 6)]:
        pose = grid.pose((iz, ir, ip, iy))
        a, _ = cref.force_map(geo.base, geo.platform, pose)
        n = mref.rotation(*pose[1:])[:, 2]
        want = min(
            cref.lp_capability(a, push, pull, np.concatenate([[0.0], s * n]))[0] for s in (1, -1)
        )
        assert m.values[ir, iy] == pytest.approx(want * 1e-3, rel=1e-8)
    assert m.colorbar.ax.get_ylabel() == "torque held in both senses (kN·m)"
    feasible = grid.capability["feasible"][iz, :, ip, :]
    assert m.unreachable == int((~feasible).sum()) > 0
    legend = m.figure.legends[0].get_texts()[0].get_text()
    assert legend.startswith("outside a limit (not feasible)")


def test_push_and_stiffness_units(grid):
    push = capability_map(grid, "push", y="pitch", at={"roll": 0.0})
    np.testing.assert_array_equal(push.values, grid.capability["push"][1, 2, :, :] * 1e-3)
    k = capability_map(grid, "rot_stiffness", scale="slice", contours=False)
    np.testing.assert_array_equal(k.values, grid.capability["rot_stiffness"][1, :, 1, :] * 1e-6)
    assert k.colorbar.ax.get_ylabel().endswith("(MN·m/rad)")


def test_binding_map_names_the_actuators(grid):
    m = capability_map(grid, "torque_binding")
    b = grid.capability["torque_binding"][1, :, 1, :]
    np.testing.assert_array_equal(m.values, np.where(b >= 0, b, np.nan))
    ticks = [t.get_text() for t in m.colorbar.ax.get_yticklabels()]
    assert ticks == list(grid.geometry.names)
    limits = capability_map(grid, "limit_binding", x="pitch", y="z")
    ticks = [t.get_text() for t in limits.colorbar.ax.get_yticklabels()]
    assert ticks[0] == "l1 stroke" and ticks[-1] == "clearance" and len(ticks) == 13


def test_the_dataset_gives_the_same_map(grid):
    ds = grid.to_xarray()
    for field in ("torque", "pull", "push_binding"):
        a = capability_map(grid, field)
        b = capability_map(ds, field)
        np.testing.assert_array_equal(a.values, b.values)
        assert a.unreachable == b.unreachable


def test_a_hexapods_map_over_x_and_y():
    m = casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * DEG,
        15 * DEG,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        max_force=(2.0e5, 1.2e5),
    )
    axes = {"x": [-0.05, 0.0, 0.05], "y": [-0.04, 0.04], "z": 1.2, "roll": 0.0, "pitch": 0.0}
    g = casing.manipulability_grid(m, fields=["push", "torque_binding"], **axes, yaw=0.0)
    plot = capability_map(g, "push", x="x", y="y")
    q = np.array([0.05, -0.04, 1.2, 0.0, 0.0, 0.0])
    d = np.array([0, 0, -1.0, 0, 0, 0])
    want = mcref.lp_capability(mcref.stewart_map(m.base, m.platform, q), *m.max_force.T, d)
    assert plot.values[0, 2] == pytest.approx(want * 1e-3, rel=1e-7)
    assert plot.figure.legends[0].get_texts()[0].get_text().startswith("outside a stroke limit")
    names = capability_map(g, "torque_binding", x="x", y="y").colorbar.ax.get_yticklabels()
    assert [t.get_text() for t in names] == list(m.names)


def test_bad_fields_are_refused(grid):
    with pytest.raises(ValueError, match="field must be one of 'torque'"):
        capability_map(grid, "rot.index")
    bare = casing.manipulability_grid(casing.Geometry.default(), fields=["reachable"], **AXES)
    with pytest.raises(ValueError, match=r"compute it with manipulability_grid\(\.\.\., fields"):
        capability_map(bare, "torque")
