"""Fuzz: the capability functions (force, load factor, stiffness, limits,
cylinder, the actuator data of a geometry) with hostile input."""

from __future__ import annotations

import numpy as np
from hostile import arrays, examples, exercise, hostile, lead_shape, mixed, python_values, weighted
from hypothesis import given, settings
from hypothesis import strategies as st

import casing

BASE = casing.Geometry.default()
assert BASE.l5 is not None
GEO = casing.Geometry(
    *BASE.arrays(),
    l5=casing.L5(*BASE.l5.arrays(), max_force=[2e6, 1e6], stiffness=6e8),
    max_force=[1.5e6, 0.9e6],
    stiffness=4e8,
    joint_limits=[0.8, 0.8],
    leg_diameter=0.25,
)
geometries = weighted((6, st.just(GEO)), (1, st.just(BASE)), (1, python_values))
poses = hostile(4, st.one_of(st.floats(0.3, 1.5), st.floats(-1.5, 1.5)))
directions = weighted(
    (3, st.sampled_from(["push", "pull", "torque", "torque+", "torque-"])),
    (2, hostile(4, mixed(st.floats(-1e6, 1e6)))),
    (1, python_values),
)
inputs = weighted((4, st.sampled_from(["fixed-l5", "with-l5"])), (1, python_values))
threads = weighted((4, st.none()), (1, st.integers(-1, 3)))


@settings(max_examples=examples(40))
@given(geometries, poses, directions, inputs, threads)
def test_force_capability(geo, p, d, inp, t):
    got = exercise(
        "force_capability",
        lambda: casing.force_capability(geo, p, d, inputs=inp, threads=t),
    )
    if got is not None:
        assert got.capability.shape == got.binding.shape
        finite = np.isfinite(got.capability)
        assert np.all(got.capability[finite] >= 0)
        assert np.all(got.binding[~finite] == -1)


@settings(max_examples=examples(40))
@given(geometries, poses, hostile(4, mixed(st.floats(-1e7, 1e7))), inputs)
def test_load_factor(geo, p, w, inp):
    got = exercise("load_factor", lambda: casing.load_factor(geo, p, w, inputs=inp))
    if got is not None:
        assert got.forces.shape[:-1] == got.factor.shape
        assert np.all(got.factor[np.isfinite(got.factor)] >= 0)


@settings(max_examples=examples(30))
@given(geometries, poses, weighted((2, st.none()), (1, directions)), inputs)
def test_stiffness(geo, p, d, inp):
    got = exercise("stiffness", lambda: casing.stiffness(geo, p, d, inputs=inp))
    if got is not None:
        assert got.compliance.shape == (*got.trans.shape, 4, 4)


@settings(max_examples=examples(30))
@given(geometries, poses, weighted((3, st.none()), (1, arrays(None, st.floats(0.1, 0.5)))))
def test_limits(geo, p, l5):
    got = exercise("limits", lambda: casing.limits(geo, p, l5=l5))
    if got is not None:
        assert got.joint_angles.shape == (*got.feasible.shape, 4, 2)
        if l5 is None:
            assert got.feasible.shape == lead_shape(p, 4)


values = weighted((3, st.floats(0.01, 1.0)), (1, arrays(None)), (1, python_values))


@settings(max_examples=examples(30))
@given(values, values, weighted((3, st.floats(1e5, 5e7)), (1, python_values)), values)
def test_cylinder(bore, rod, pressure, column):
    got = exercise(
        "cylinder",
        lambda: casing.cylinder(bore=bore, rod=rod, pressure=pressure, oil_column=column),
    )
    if got is not None:
        # Pull acts on the annulus, push on the bore: smaller, or equal once
        # the rod's area is below the bore's rounding (a 1 m rod, a 1.3e8 m bore).
        assert np.all(got.pull <= got.push)
        with np.errstate(over="ignore", invalid="ignore"):
            b, r = np.asarray(bore, dtype=float), np.asarray(rod, dtype=float)
            visible = r**2 > 1e-12 * b**2
        assert np.all((got.pull < got.push) | ~visible)


@settings(max_examples=examples(30))
@given(
    weighted((2, arrays(None, st.floats(0, 3e6))), (1, python_values)),
    weighted((2, arrays(None, st.floats(-1, 1e9))), (1, python_values)),
    weighted((2, arrays(None, st.floats(-1, 4))), (1, python_values)),
)
def test_geometry_actuator_data(force, k, cone):
    got = exercise(
        "Geometry(max_force=...)",
        lambda: casing.Geometry(*BASE.arrays(), max_force=force, stiffness=k, joint_limits=cone),
    )
    if got is not None:
        assert force is None or (got.max_force is not None and got.max_force.shape == (4, 2))
        assert casing.Geometry.from_toml(got.to_toml()) == got


HEXAPOD = casing.machines.stewart_radial(
    1.0,
    0.6,
    0.3,
    0.25,
    stroke=(0.6, 1.6),
    max_rate=0.1,
    max_force=(2e5, 1e5),
    stiffness=1e8,
    joint_limits=(0.7, 0.7),
    leg_diameter=0.05,
)
hex_poses = hostile(6, st.one_of(st.floats(-0.2, 0.2), st.floats(0.9, 1.5)))
hex_directions = weighted(
    (3, st.sampled_from(["push", "pull", "torque", "torque+", "torque-", "lift"])),
    (2, hostile(6, mixed(st.floats(-1e6, 1e6)))),
    (1, python_values),
)


@settings(max_examples=examples(30))
@given(hex_poses, hex_directions, weighted((4, st.sampled_from(["legs"])), (1, python_values)))
def test_mechanism_capability(p, d, inp):
    got = exercise(
        "mechanism force_capability",
        lambda: casing.force_capability(HEXAPOD, p, d, inputs=inp),
    )
    if got is not None:
        assert got.capability.shape == got.binding.shape
        assert np.all(got.capability[np.isfinite(got.capability)] >= 0)
    lim = exercise("mechanism limits", lambda: casing.limits(HEXAPOD, p))
    if lim is not None:
        assert lim.joint_angles.shape == (*lim.feasible.shape, 6, 2)
    k = exercise("mechanism stiffness", lambda: casing.stiffness(HEXAPOD, p))
    if k is not None:
        assert k.compliance.shape == (*k.trans.shape, 6, 6)


grid_fields = st.lists(
    st.sampled_from([*casing.CAPABILITY_FIELDS, "trans.index", "reachable", "bogus"]),
    min_size=1,
    max_size=4,
)


@settings(max_examples=examples(15))
@given(grid_fields, weighted((3, st.just(GEO)), (1, st.just(BASE))), hostile(None))
def test_grid_capability_fields(fields, geo, z):
    got = exercise(
        "grid capability fields",
        lambda: casing.manipulability_grid(geo, fields=fields, z=z, roll=0.0, pitch=0.0, yaw=0.0),
    )
    if got is not None and got.capability is not None:
        for a in got.capability.values():
            assert a.shape == got.shape


TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, max_force=(1e4, 6e3))
mechanisms = weighted((3, st.just(HEXAPOD)), (2, st.just(TRIPOD)), (1, python_values))
mechanism_fields = weighted((5, grid_fields), (1, python_values), (1, st.text(max_size=8)))


@settings(max_examples=examples(15))
@given(mechanism_fields, mechanisms, hostile(None))
def test_mechanism_grid_capability_fields(fields, machine, z):
    def grid():
        names = getattr(machine, "coordinates", ("x", "y", "z"))
        axes = {n: (z if n == "z" else 0.0) for n in names}
        return casing.manipulability_grid(machine, fields=fields, **axes)

    got = exercise("mechanism grid capability fields", grid)
    if got is not None and got.capability is not None:
        for a in got.capability.values():
            assert a.shape == got.shape


@settings(max_examples=examples(20))
@given(
    mechanisms,
    st.one_of(hex_poses, hostile(3, st.floats(-0.3, 1.2)), hostile(None)),
    weighted((4, st.sampled_from(["torque", "force"])), (1, python_values)),
)
def test_mechanism_force_ellipsoid(machine, p, part):
    got = exercise(
        "mechanism force_ellipsoid", lambda: casing.force_ellipsoid(machine, p, part=part)
    )
    if got is not None:
        assert got.semi_axes.shape == (*got.shape, 3)
        ok = np.isfinite(got.semi_axes)
        assert np.all(got.semi_axes[ok] >= 0)


@settings(max_examples=examples(15))
@given(mechanisms, hostile(None), weighted((4, st.sampled_from(["legs"])), (1, python_values)))
def test_mechanism_capability_summary(machine, z, inp):
    def summary():
        names = getattr(machine, "coordinates", ("x", "y", "z"))
        axes = {n: (z if n == "z" else 0.0) for n in names}
        return casing.capability_summary(machine, inputs=inp, **axes)

    got = exercise("mechanism capability_summary", summary)
    if got is not None:
        assert set(got) == set(casing.CAPABILITY_REDUCTIONS)


MAP_GRID = casing.manipulability_grid(
    GEO, fields=["reachable", "torque", "torque_binding", "feasible"], z=[0.8, 0.9], roll=[0, 0.1]
)
map_fields = weighted(
    (4, st.sampled_from(["torque", "torque_binding", "push", "limit_binding", "rot.index"])),
    (1, python_values),
)
map_axes = weighted((4, st.sampled_from(["yaw", "roll", "z", "pitch"])), (1, python_values))


@settings(max_examples=examples(15), deadline=None)
@given(map_fields, map_axes, map_axes)
def test_capability_map(field, x, y):
    import pytest

    pytest.importorskip("matplotlib")
    from casing.plot import capability_map

    got = exercise("capability_map", lambda: capability_map(MAP_GRID, field, x=x, y=y))
    if got is not None:
        assert got.values.ndim == 2
