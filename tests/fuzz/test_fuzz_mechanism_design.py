"""Fuzz: design families of a Mechanism, their designs and sweeps, with
hostile names, values and axes. An accepted input gives a Mechanism or a
sweep of the documented shapes; anything else is a ValueError, TypeError or
MemoryError."""

from __future__ import annotations

import numpy as np
from hostile import examples, exercise, hostile, python_values, weighted
from hypothesis import given, settings
from hypothesis import strategies as st

import casing
from casing.design import Family, design_sweep, parameter_names
from casing.mechanism import Guide

HEXAPOD = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
_GEO = casing.Geometry.default()
_J = _GEO.l5
assert _J is not None
OSCILLATOR = casing.Mechanism(
    "casing-oscillator",
    _GEO.base,
    _GEO.platform,
    _GEO.stroke,
    _GEO.max_rate,
    guides=[Guide(tuple(_J.anchor), tuple(_J.direction), tuple(_J.stroke), _J.max_rate, (0, 3))],
)
MACHINES = [HEXAPOD, TRIPOD, OSCILLATOR]

#: Pieces of names: mostly real ones, some near misses.
_TOKENS = st.sampled_from(
    ["B", "b", "l", "E", "legs", "0", "1", "3", "5", "7", "14", "23", "01", "x", "y", "z", "w"]
    + ["stroke", "min", "max", "max_rate", "anchor", "position", "base_radius", "base_gap", ""]
)
_NAMES = weighted(
    (4, st.sampled_from(MACHINES).flatmap(lambda m: st.sampled_from(parameter_names(m)))),
    (3, st.lists(_TOKENS, min_size=1, max_size=4).map(".".join)),
    (1, st.text(max_size=12)),
)
_VALUES = weighted(
    (5, st.floats(-2.0, 2.0)),
    (1, st.sampled_from([0.0, -0.0, 1e-300, 1e300, np.inf, -np.inf, np.nan])),
)


@settings(max_examples=examples(80))
@given(
    st.sampled_from(MACHINES),
    weighted((6, st.lists(_NAMES, max_size=4)), (1, python_values)),
    st.lists(_VALUES, min_size=0, max_size=5),
)
def test_families_and_their_designs(machine, names, values):
    family = exercise("mechanism Family", lambda: Family(machine, names))
    if family is None:
        return
    assert len(family.base_values) == len(family.params)
    design = exercise("mechanism Family.geometry", lambda: family.geometry(values))
    if design is not None:
        assert isinstance(design, casing.Mechanism) and design.kind == machine.kind
        assert len(values) == len(family.params)


@settings(max_examples=examples(30))
@given(
    st.sampled_from([HEXAPOD, TRIPOD]),
    st.dictionaries(
        st.sampled_from(["x", "y", "z", "roll", "pitch", "yaw", "l5", "w"]),
        hostile(None, st.floats(-0.2, 1.2)),
        max_size=7,
    ),
    weighted(
        (4, st.lists(st.lists(_VALUES, min_size=1, max_size=1), max_size=3)), (1, python_values)
    ),
    st.booleans(),
)
def test_sweeps(machine, axes, values, by_z):
    # small axes only: the first three values of each (a broadcast view stays a view)
    axes = {
        k: (v.flat[:3] if isinstance(v, np.ndarray) and v.size > 3 else v) for k, v in axes.items()
    }
    full = {c: axes.get(c, 0.9 if c == "z" else 0.0) for c in machine.coordinates}
    full.update({k: v for k, v in axes.items() if k not in full})
    family = Family(machine, ["platform_radius"])
    sweep = exercise(
        "mechanism design_sweep",
        lambda: design_sweep(family, values, invalid="nan", by_z=by_z, **full),
    )
    if sweep is not None:
        assert sweep.reductions.shape == (len(sweep.values), 11)
        assert sweep.valid.shape == (len(sweep.values),)
