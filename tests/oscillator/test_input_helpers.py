"""The input helpers every public function uses (casing._arrays), each
pinned directly and whole: the dtype conversion and what it keeps, lazy
arrays refused, short reprs, the broadcasting of rows, the unit warnings at
their limits and at the caller's line, and the TOML reader's messages.
No native call (found by mutation testing, docs/testing.md)."""

from __future__ import annotations

import os
import re
import warnings

import numpy as np
import pytest

import casing
from casing import _arrays as ar


def whole(text):
    return "^" + re.escape(text) + "$"


# ------------------------------------------------------------------ as_real


def test_as_real_converts_to_float64_and_keeps_views():
    for value in ([1, 2], np.array([True, False]), np.arange(3, dtype=np.float32)):
        out = ar.as_real("x", value)
        assert out.dtype == np.float64
        np.testing.assert_array_equal(out, np.asarray(value, dtype=np.float64))
    base = np.arange(12.0).reshape(3, 4)
    view = base[:, ::2]
    view.flags.writeable = False
    out = ar.as_real("x", view)
    assert out is view  # float64 already: neither copied nor made writeable
    assert out.strides == view.strides and not out.flags.writeable
    assert ar.as_real("x", 2).shape == ()


def test_as_real_names_the_argument_whole():
    with pytest.raises(TypeError, match=whole("x must be real, got complex dtype complex128")):
        ar.as_real("x", [1 + 2j])
    with pytest.raises(TypeError, match=whole("x must be a real numeric array, got dtype <U1")):
        ar.as_real("x", ["a"])
    with pytest.raises(TypeError, match=whole("x must be a real numeric array, got dtype object")):
        ar.as_real("x", np.array([None]))
    with pytest.raises(ValueError, match=r"^x is not a rectangular numeric array: \S"):
        ar.as_real("x", [[1.0, 2.0], [3.0]])


class Lazy:
    """The dask protocol's one method, as a dask collection has it."""

    def __init__(self, graph):
        self.graph = graph

    def __dask_graph__(self):
        return self.graph


def test_lazy_values_are_refused_naming_the_argument():
    assert ar.is_lazy(Lazy({"a": 1}))
    assert not ar.is_lazy(Lazy(None))  # an xarray object without dask
    assert not ar.is_lazy(np.zeros(2))

    class NotCallable:
        __dask_graph__ = {"a": 1}

    assert not ar.is_lazy(NotCallable())
    text = (
        "poses is a dask array (or backed by one); casing computes in memory and does "
        "not compute it silently: pass poses.compute() (it must fit in memory), or use "
        "casing.dask (lazy grids, batches on a cluster)"
    )
    with pytest.raises(TypeError, match=whole(text)):
        ar.refuse_lazy("poses", Lazy({"a": 1}))
    with pytest.raises(TypeError, match=whole(text)):
        ar.as_real("poses", Lazy({"a": 1}))
    ar.refuse_lazy("poses", Lazy(None))


# --------------------------------------------------------------- short_repr


def test_short_repr():
    assert ar.short_repr(2**127) == repr(2**127)  # 128 bits: printed
    assert ar.short_repr(2**128) == "<an int of 129 bits>"
    assert ar.short_repr(-(2**300)) == "<an int of 301 bits>"
    assert ar.short_repr(True) == "True"
    text = ar.short_repr("a" * 500)
    assert 60 <= len(text) <= 82 and text.startswith("'aaa") and "..." in text
    assert ar.short_repr("a" * 78) == repr("a" * 78)
    assert len(ar.short_repr(list(range(1000)))) < 100

    # reprlib shows an object whose repr raises by its type and address, but
    # raises itself for an integer too long to print inside a container.
    assert ar.short_repr([10**5000]) == "<list>"


# ----------------------------------------------------------- broadcast_rows


def test_broadcast_rows_against_numpy():
    rows = np.zeros((3, 1, 4))
    l5 = np.array([0.1, 0.2])
    start = np.ones(4)
    r, out = ar.broadcast_rows("poses", rows, {"l5": l5, "other": None}, {"start": start})
    assert r.shape == (3, 2, 4) and out["l5"].shape == (3, 2) and out["start"].shape == (3, 2, 4)
    np.testing.assert_array_equal(out["l5"], np.broadcast_to(l5, (3, 2)))
    np.testing.assert_array_equal(out["start"], np.broadcast_to(start, (3, 2, 4)))
    assert out["other"] is None and list(out) == ["l5", "other", "start"]
    assert not r.flags.writeable and not out["l5"].flags.writeable
    # Nothing to broadcast, or rows without an axis of their own: as given.
    r, out = ar.broadcast_rows("poses", rows, {"l5": None})
    assert r.shape == (3, 1, 4) and out == {"l5": None}
    r, out = ar.broadcast_rows("poses", 0.5, {"l5": l5})
    assert r.shape == () and out["l5"] is not None and out["l5"].shape == (2,)
    r, out = ar.broadcast_rows("poses", 0.5, {}, {"start": start})
    assert out["start"] is not None and out["start"].shape == (4,)


def test_broadcast_rows_messages_whole():
    with pytest.raises(ValueError, match=whole("start must have shape (..., 4), got (3,)")):
        ar.broadcast_rows("poses", np.zeros((2, 4)), {}, {"start": np.zeros(3)})
    with pytest.raises(ValueError, match=whole("start must have shape (..., 4), got ()")):
        ar.broadcast_rows("poses", np.zeros((2, 4)), {}, {"start": 1.0})
    with pytest.raises(
        ValueError,
        match=whole("the leading shapes do not broadcast: poses (2,), l5 (3,), start (5,)"),
    ):
        ar.broadcast_rows(
            "poses", np.zeros((2, 4)), {"l5": np.zeros(3)}, {"start": np.zeros((5, 4))}
        )
    with pytest.raises(TypeError, match="^l5 must be a real numeric array"):
        ar.broadcast_rows("poses", np.zeros((2, 4)), {"l5": ["a"]})
    with pytest.raises(TypeError, match="^start must be a real numeric array"):
        ar.broadcast_rows("poses", np.zeros((2, 4)), {}, {"start": ["a"] * 4})


# ------------------------------------------------------------ unit warnings


def caught(fn, *args):
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        fn(*args)
    return [w for w in record if issubclass(w.category, casing.UnitWarning)]


def test_angle_and_length_warnings_at_their_limits():
    limit = np.pi / 2
    assert caught(ar.check_angle, "roll", np.array([limit, -limit, np.nan, np.inf])) == []
    [w] = caught(ar.check_angle, "roll", np.array([0.1, -30.0, np.nan]))
    assert str(w.message) == (
        f"roll reaches 30 rad ({30 * 180 / np.pi:.4g} degrees): angles are in radians; "
        "were degrees given? (numpy.deg2rad converts)"
    )
    # At the caller's line, outside casing. (Not under mutation testing:
    # mutmut's trampolines put frames of its own module between casing's,
    # where the search for the first frame outside casing stops.)
    if "MUTANT_UNDER_TEST" not in os.environ:
        assert w.filename == __file__
    assert caught(ar.check_angle, "yaw", np.array([6.0]), 2 * np.pi) == []
    assert len(caught(ar.check_angle, "yaw", np.array([6.3]), 2 * np.pi)) == 1
    assert caught(ar.check_angle, "roll", np.array([])) == []
    assert caught(ar.check_length, "z", np.array([100.0, np.nan, -np.inf])) == []
    [w] = caught(ar.check_length, "z", np.array([0.5, -850.0]))
    assert str(w.message) == (
        "z reaches 850 m: lengths are in metres; were millimetres given? (divide by 1000)"
    )


def test_pose_units_by_column():
    def messages(poses):
        return [str(w.message) for w in caught(ar.check_pose_units, "p", np.asarray(poses))]

    assert messages([[0.8, 0.1, -0.1, 3.0]]) == []
    [m] = messages([[0.8, 0.1, 0.1, 7.0]])
    assert m.startswith("p[..., 3] (yaw) reaches 7 rad")
    # Both beyond 90 degrees: the casing is not tilted over (cos roll cos
    # pitch > 0), and both are warned of.
    [r, p] = messages([[0.8, -2.0, 2.5, 0.0], [0.8, 0.0, 0.0, 0.0]])
    assert r.startswith("p[..., 1] (roll) reaches 2 rad")
    assert p.startswith("p[..., 2] (pitch) reaches 2.5 rad")
    [m] = messages([[900.0, 0.0, 0.0, 0.0]])
    assert m.startswith("p[..., 0] (z) reaches 900 m")
    # Tilted by 90 degrees or more (cos roll cos pitch <= 0): the call is
    # refused with its own message, roll and pitch are not warned of; z and
    # yaw still are.
    assert messages([[0.8, np.pi, 0.0, 0.0]]) == [] == messages([[0.8, 0.0, np.pi / 2, 0.0]])
    assert [m[:14] for m in messages([[900.0, 3.0, 0.0, 9.0]])] == [
        "p[..., 0] (z) ",
        "p[..., 3] (yaw",
    ]
    # Not poses of four columns, or none: left to the native layer.
    assert messages([900.0, 3.0, 0.0]) == [] == messages(np.zeros((0, 4))) == messages(900.0)


# --------------------------------------------------------------------- TOML


def test_parse_toml_names_the_source():
    assert ar.parse_toml("a = 1\n[b]\nc = 'd'\n", "m.toml") == {"a": 1, "b": {"c": "d"}}
    with pytest.raises(ValueError, match=r"^m\.toml: not valid TOML: \S"):
        ar.parse_toml("a = = 1", "m.toml")
    with pytest.raises(ValueError, match=whole("deep.toml: not valid TOML: nested too deeply")):
        ar.parse_toml("a = " + "[" * 100_000 + "]" * 100_000, "deep.toml")
