"""Geometry TOML files: round trip and errors that name the key."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from strategies import geometries

import casing


@given(geometries())
def test_round_trip_is_exact(tmp_path_factory, geo):
    path = tmp_path_factory.mktemp("geo") / "g.toml"
    geo.to_file(path)
    back = casing.Geometry.from_file(path)
    assert back == geo
    for a, b in zip(back.arrays(), geo.arrays(), strict=True):
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64))  # bitwise


def test_default_file_reads_back(tmp_path):
    path = tmp_path / "default.toml"
    casing.Geometry.default().to_file(path)
    text = path.read_text()
    assert text.count("[[actuator]]") == 4
    assert casing.Geometry.from_file(path) == casing.Geometry.default()


def edit(text, old, new):
    assert old in text
    return text.replace(old, new, 1)


DEFAULT = casing.Geometry.default().to_toml()

BAD = {
    "not toml": ("[[actuator]\nbase = 1", r"not valid TOML"),
    "three actuators": (DEFAULT.rsplit("[[actuator]]", 1)[0], r"actuator: expected 4"),
    "missing key": (edit(DEFAULT, "max_rate = 0.1\n", ""), r"actuator\[0\]\.max_rate: missing"),
    "short list": (
        edit(DEFAULT, "stroke = [0.65, 1.45]", "stroke = [0.65]"),
        r"actuator\[0\]\.stroke: expected a list of 2",
    ),
    "string": (
        edit(DEFAULT, "base = [0.0, 1.1, 0.0]", 'base = [0.0, "x", 0.0]'),
        r"actuator\[1\]\.base: expected a number",
    ),
    "unknown key": (
        edit(DEFAULT, 'name = "l3"', 'name = "l3"\ncolour = "red"'),
        r"actuator\[2\]\.colour: unknown key",
    ),
    "top-level key": ("units = 'mm'\n" + DEFAULT, r"unknown key 'units'"),
    "min >= max": (
        edit(DEFAULT, "stroke = [0.45, 1.15]", "stroke = [1.2, 1.15]"),
        r"actuator\[1\]\.stroke: min_length 1.2",
    ),
    "zero rate": (
        edit(DEFAULT, "max_rate = 0.1", "max_rate = 0.0"),
        r"actuator\[0\]\.max_rate: 0 must be positive",
    ),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_files_name_the_key(tmp_path, case):
    text, match = BAD[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        casing.Geometry.from_file(path)
