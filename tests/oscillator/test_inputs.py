"""Bad and unusual input, in the style of NumPy's linalg tests.

Every accepted layout gives the float64 result; every bad input raises
ValueError or TypeError naming the argument; nothing raises PanicException.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import call

import casing

GEO = casing.Geometry.default()
POSES = np.array(
    [[0.8, 0.0, 0.0, 0.0], [0.7, 0.05, -0.03, 0.1], [0.9, -0.1, 0.08, -0.2], [0.65, 0, 0, 0.2]]
)


FUNCS = {
    "inverse_kinematics": lambda p: casing.inverse_kinematics(GEO, p),
    "jacobians": lambda p: casing.jacobians(GEO, p).J_v,
    "manipulability": lambda p: casing.manipulability(GEO, p).trans.singular_values,
}


def layouts():
    base = POSES.copy()
    ro = base.copy()
    ro.setflags(write=False)
    wide = np.zeros((4, 8))
    wide[:, ::2] = base
    return {
        "float32": (base.astype(np.float32), base.astype(np.float32).astype(np.float64)),
        "list": (base.tolist(), base),
        "fortran": (np.asfortranarray(base), base),
        "reversed": (base[::-1], base[::-1]),
        "strided": (wide[:, ::2], base),
        "readonly": (ro, base),
        "int": (
            np.array([[1, 0, 0, 0], [2, 0, 0, 1]]),
            np.array([[1.0, 0, 0, 0], [2.0, 0, 0, 1]]),
        ),
    }


@pytest.mark.parametrize("fn", FUNCS)
@pytest.mark.parametrize("layout", layouts())
def test_layouts_give_the_float64_result(fn, layout):
    given, same_as = layouts()[layout]
    np.testing.assert_array_equal(call(FUNCS[fn], given), call(FUNCS[fn], same_as))


@pytest.mark.parametrize("fn", FUNCS)
def test_empty_batches(fn):
    out = call(FUNCS[fn], np.zeros((0, 4)))
    assert out.shape[0] == 0
    out = call(FUNCS[fn], np.zeros((2, 0, 4)))
    assert out.shape[:2] == (2, 0)


BAD = {
    "wrong last axis": (np.zeros((3, 3)), ValueError, r"poses must have shape \(\.\.\., 4\)"),
    "scalar": (np.float64(0.8), ValueError, r"poses must have shape"),
    "nan": (np.array([[0.8, 0, 0, 0], [0.8, 0, np.nan, 0]]), ValueError, r"poses\[1, 2\]"),
    "inf": (np.array([[np.inf, 0, 0, 0]]), ValueError, r"poses\[0, 0\] is inf"),
    "tilted": (np.array([[[0.8, 0, 0, 0], [0.8, 0, 1.7, 0]]]), ValueError, r"poses\[0, 1\] tilts"),
    "complex": (POSES.astype(complex), TypeError, r"poses must be real"),
    "strings": (np.array([["a", "b", "c", "d"]]), TypeError, r"poses must be a real numeric"),
    "ragged": ([[0.8, 0, 0, 0], [0.8, 0]], ValueError, r"poses is not a rectangular"),
}


@pytest.mark.parametrize("fn", FUNCS)
@pytest.mark.parametrize("case", BAD)
def test_bad_poses_name_the_argument(fn, case):
    value, exc, match = BAD[case]
    with pytest.raises(exc, match=match):
        call(FUNCS[fn], value)


def test_zero_length_actuator_is_an_error():
    # l2 at the neutral pose is (0, 0, z): zero when z = 0.
    with pytest.raises(ValueError, match=r"poses\[1\]: actuator l2 has zero length"):
        call(casing.inverse_kinematics, GEO, [[0.8, 0, 0, 0], [0.0, 0, 0, 0]])


def test_unknown_constraint():
    with pytest.raises(ValueError, match="constraint must be one of 'exact', 'paper'"):
        call(casing.jacobians, GEO, POSES, constraint="exactly")


def test_bad_threads():
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="threads"):
            call(casing.jacobians, GEO, POSES, threads=bad)


def test_geometry_must_be_a_geometry():
    with pytest.raises(TypeError, match="geometry must be a casing.Geometry"):
        call(casing.inverse_kinematics, "default", POSES)


def good_geometry_arrays():
    return {
        "base": GEO.base.copy(),
        "platform": GEO.platform.copy(),
        "stroke": GEO.stroke.copy(),
        "max_rate": GEO.max_rate.copy(),
    }


def bad_geometries():
    cases = {}

    def case(name, field, mutate, exc, match):
        arrays = good_geometry_arrays()
        arrays[field] = mutate(arrays[field])
        cases[name] = (arrays, exc, match)

    def set_at(idx, value):
        def f(a):
            a = a.astype(float)
            a[idx] = value
            return a

        return f

    case("base shape", "base", lambda a: a[:3], ValueError, r"base must have shape \(4, 3\)")
    case("rate shape", "max_rate", lambda a: a[:, None], ValueError, r"max_rate must have shape")
    case("nan base", "base", set_at((2, 1), np.nan), ValueError, r"base\[2, 1\] is NaN")
    case("inf platform", "platform", set_at((0, 2), np.inf), ValueError, r"platform\[0, 2\] is inf")
    case("min >= max", "stroke", set_at((1, 0), 2.0), ValueError, r"stroke\[1\]: min_length 2")
    case("min = max", "stroke", set_at((3, 1), 0.65), ValueError, r"stroke\[3\]")
    case("negative min", "stroke", set_at((0, 0), -0.1), ValueError, r"stroke\[0\].*negative")
    case("zero rate", "max_rate", set_at(2, 0.0), ValueError, r"max_rate\[2\].*positive")
    case("negative rate", "max_rate", set_at(0, -1.0), ValueError, r"max_rate\[0\]")
    case("complex", "base", lambda a: a.astype(complex), TypeError, r"base must be real")
    return cases


@pytest.mark.parametrize("case", bad_geometries())
def test_bad_geometry_names_field_and_actuator(case):
    arrays, exc, match = bad_geometries()[case]
    with pytest.raises(exc, match=match):
        call(casing.Geometry, **arrays)


def test_geometry_is_immutable_and_copied():
    arrays = good_geometry_arrays()
    geo = casing.Geometry(**arrays)
    arrays["base"][0, 0] = 99.0
    assert geo.base[0, 0] == 1.5
    with pytest.raises(ValueError):
        geo.base[0, 0] = 2.0
    assert geo == casing.Geometry.default().without_l5() != casing.Geometry.default()
    assert geo != casing.Geometry(**{**good_geometry_arrays(), "max_rate": [0.2] * 4})


def test_rotation_bad_input():
    with pytest.raises(ValueError, match=r"pitch\[1\] is NaN"):
        call(casing.rotation, 0.0, [0.0, np.nan], 0.0)
    with pytest.raises(ValueError, match="do not broadcast"):
        call(casing.rotation, [0.0, 1.0], [0.0, 1.0, 2.0], 0.0)
    with pytest.raises(TypeError, match="yaw must be real"):
        call(casing.rotation, 0.0, 0.0, 1j)
    assert casing.rotation([], [], []).shape == (0, 3, 3)
