"""Bad arguments are ValueError or TypeError naming the argument or key.

Each case here once escaped as another exception type (OverflowError,
RecursionError, AttributeError, "'int' object is not iterable").
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from helpers import call

import casing

GEO = casing.Geometry.default()
TOML = GEO.to_toml()


def table1(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", casing.parallel_drive.NonPhysicalInertiaWarning)
        return casing.ParallelDriveArm.table1(**kwargs)


def grid(**kwargs):
    return casing.manipulability_grid(GEO, z=0.8, roll=0.0, pitch=0.0, yaw=0.0, **kwargs)


CASES = {
    # name: (call, exception, message)
    "max_bytes 2**128": (lambda: grid(max_bytes=2**128), None, None),
    "max_bytes 2**4000": (lambda: grid(max_bytes=2**4000), None, None),
    "max_bytes -2**4000": (
        lambda: grid(max_bytes=-(2**4000)),
        ValueError,
        r"max_bytes must be .*an int of",
    ),
    "max_bytes True": (lambda: grid(max_bytes=True), ValueError, "max_bytes must be"),
    "max_bytes array": (lambda: grid(max_bytes=np.array([1, 2])), ValueError, "max_bytes must be"),
    "max_bytes float": (lambda: grid(max_bytes=1e9), ValueError, "max_bytes must be"),
    "fields 5": (
        lambda: grid(fields=5),
        TypeError,
        "fields must be a sequence of field names, got 5",
    ),
    "fields endless": (
        lambda: grid(fields=itertools.repeat("lengths")),
        ValueError,
        "fields must hold at most 1024 names",
    ),
    "constraint huge int": (
        lambda: grid(constraint=2**20000),
        ValueError,
        "constraint must be one of .* got <int>",
    ),
    "I1a 10**400": (lambda: table1(I1a=10**400), ValueError, "I1a is too large for a float"),
    "g 10**400": (lambda: table1(g=-(10**400)), ValueError, "g is too large for a float"),
    "rho5 10**400": (lambda: table1().balance(rho5=10**400), ValueError, "rho5 is too large"),
    "TOML 400 digits": (
        lambda: casing.Geometry.from_toml(
            TOML.replace("max_rate = 0.1", "max_rate = " + "9" * 400, 1)
        ),
        ValueError,
        r"actuator\[0\]\.max_rate: <an int of \d+ bits> is too large for a float",
    ),
    "TOML nested": (
        lambda: casing.Geometry.from_toml("x = " + "[" * 100_000),
        ValueError,
        "<string>: not valid TOML",
    ),
    "TOML nested tables": (
        lambda: casing.Geometry.from_toml("x = " + "{a = " * 5000 + "1" + "}" * 5000),
        ValueError,
        "nested too deeply",
    ),
    "TOML None": (lambda: casing.Geometry.from_toml(None), TypeError, "text must be a str"),
    "TOML bytes": (
        lambda: casing.Geometry.from_toml(TOML.encode()),
        TypeError,
        "text must be a str",
    ),
    "TOML actuator ints": (
        lambda: casing.Geometry.from_toml("actuator = [1, 2, 3, 4]"),
        ValueError,
        r"actuator\[0\]: expected an \[\[actuator\]\] table, got 1",
    ),
    "TOML actuator table": (
        lambda: casing.Geometry.from_toml("[actuator]\nbase = 1"),
        ValueError,
        r"expected 4 \[\[actuator\]\] tables, got one \[actuator\] table",
    ),
    "TOML long list": (
        lambda: casing.Geometry.from_toml(
            TOML.replace("max_rate = 0.1", "max_rate = [" + "1, " * 10**5 + "]", 1)
        ),
        ValueError,
        r"max_rate: expected a number, got \[1, 1, 1, 1, 1, 1, \.\.\.\]",
    ),
    "from_file None": (lambda: casing.Geometry.from_file(None), TypeError, "path must be a str"),
}


@pytest.mark.parametrize("case", CASES)
def test_named_errors(case):
    fn, exc, match = CASES[case]
    if exc is None:
        call(fn)  # accepted: a limit past what the native module takes is no limit
        return
    with pytest.raises(exc, match=match):
        call(fn)
