"""Geometry: scalars broadcast, actuator names kept (TOML, reprs)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import casing

GEO = casing.Geometry.default()


def test_scalar_rate_and_one_stroke_broadcast():
    g = casing.Geometry(GEO.base, GEO.platform, [0.5, 1.5], 0.1)
    np.testing.assert_array_equal(g.max_rate, np.full(4, 0.1))
    np.testing.assert_array_equal(g.stroke, np.tile([0.5, 1.5], (4, 1)))
    assert g == casing.Geometry(GEO.base, GEO.platform, np.tile([0.5, 1.5], (4, 1)), [0.1] * 4)
    assert not g.max_rate.flags.writeable and not g.stroke.flags.writeable


@pytest.mark.parametrize(
    ("stroke", "rate", "match"),
    [
        ([0.5, 1.5, 2.0], 0.1, r"stroke must have shape \(4, 2\) \(or one that broadcasts"),
        (GEO.stroke, [0.1, 0.2], r"max_rate must have shape \(4,\)"),
        (GEO.stroke, -0.1, r"max_rate"),
    ],
)
def test_shapes_that_do_not_broadcast_name_the_field(stroke, rate, match):
    with pytest.raises(ValueError, match=match):
        casing.Geometry(GEO.base, GEO.platform, stroke, rate)


def test_base_and_platform_do_not_broadcast():
    with pytest.raises(ValueError, match=r"base must have shape \(4, 3\), got \(3,\)"):
        casing.Geometry([0.0, 0.0, 0.0], GEO.platform, GEO.stroke, GEO.max_rate)


def test_names_default_and_validation():
    assert GEO.names == ("l1", "l2", "l3", "l4")
    with pytest.raises(ValueError, match="names must be a sequence of 4"):
        casing.Geometry(*GEO.arrays(), names=["a", "b"])
    with pytest.raises(ValueError, match="names must be a sequence of 4"):
        casing.Geometry(*GEO.arrays(), names="abcd")
    with pytest.raises(TypeError, match=r"names\[2\] must be a str"):
        casing.Geometry(*GEO.arrays(), names=["a", "b", 3, "d"])


@given(st.lists(st.text(max_size=12), min_size=4, max_size=4))
def test_names_round_trip_through_toml(names):
    g = casing.Geometry(*GEO.arrays(), l5=GEO.l5, names=names)
    back = casing.Geometry.from_toml(g.to_toml())
    assert back.names == tuple(names)
    assert back == g
    for a, b in zip(back.arrays(), g.arrays(), strict=True):
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64))


def test_names_kept_by_without_l5_and_shown():
    g = casing.Geometry(*GEO.arrays(), l5=GEO.l5, names=["N", "E", "S", "W"])
    assert g.without_l5().names == ("N", "E", "S", "W")
    assert "N: B=" in repr(g) and "<td>W</td>" in g._repr_html_()
    assert g == GEO  # names are labels, not part of the machine


def test_file_without_names_reads_the_defaults():
    text = "\n".join(x for x in GEO.to_toml().splitlines() if not x.startswith("name ="))
    assert casing.Geometry.from_toml(text).names == ("l1", "l2", "l3", "l4")
