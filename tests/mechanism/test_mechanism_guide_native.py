"""The native best guide search of any Mechanism equals, bit for bit, the
search run in Python over the public batch functions (the reference
``reference.guide_search``, the package's former Python search), each
evaluation a machine with the guide held at one position."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference import guide_search as ref

import casing
from casing.mechanism import Guide
from casing.mechanism.guide import best_guide

GEO = casing.Geometry.default()
RADIAL = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
HEXAPOD = casing.Mechanism(
    "stewart",
    RADIAL.base,
    RADIAL.platform,
    RADIAL.stroke,
    RADIAL.max_rate,
    guides=[Guide((1.0, 0.0, -0.2), (0.0, 0.0, 2.0), (0.0, 0.4), 0.05, (0,))],
)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
RPS3 = casing.Mechanism(
    "rps3", TRIPOD.base, TRIPOD.platform, TRIPOD.stroke, TRIPOD.max_rate, axes=TRIPOD.axes,
    guides=[Guide((0.6, 0.0, -0.1), (0.0, 0.0, 1.0), (0.0, 0.2), 0.05, (0,))],
)  # fmt: skip
B2 = tuple(np.asarray(GEO.base[1]) - [0.0, 0.0, 0.05])
OSCILLATOR = casing.Mechanism(
    "casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate,
    guides=[
        Guide(tuple(GEO.l5.anchor), tuple(GEO.l5.direction), tuple(GEO.l5.stroke),
              GEO.l5.max_rate, (0, 3)),
        Guide(B2, (0.0, 0.0, 1.0), (0.0, 0.1), 0.05, (1,)),
    ],
)  # fmt: skip


def _poses(machine: casing.Mechanism, n: int) -> np.ndarray:
    rng = np.random.default_rng(3)
    if machine.kind == "stewart":
        p = rng.uniform(-0.12, 0.12, (n, 6))
        p[:, 2] = rng.uniform(0.8, 1.4, n)
    elif machine.kind == "rps3":
        p = np.column_stack([rng.uniform(0.6, 1.2, n), rng.uniform(-0.2, 0.2, (n, 2))])
    else:
        p = np.column_stack([rng.uniform(0.7, 0.9, n), rng.uniform(-0.25, 0.25, (n, 3))])
    return p


def _objective(machine: casing.Mechanism, poses: np.ndarray, objective: str, k: int):
    """``f(rows, s)`` of the reference through the public functions."""
    g_lo, g_hi = machine.guides[k].stroke
    lo, hi = machine.stroke[:, 0], machine.stroke[:, 1]

    def f(rows: np.ndarray, s: float) -> np.ndarray:
        guides = list(machine.guides)
        guides[k] = dataclasses.replace(guides[k], position=s)
        m = casing.Mechanism(
            machine.kind, machine.base, machine.platform, machine.stroke, machine.max_rate,
            axes=machine.axes, guides=guides,
        )  # fmt: skip
        p = poses[rows]
        with np.errstate(invalid="ignore"):
            if objective == "margin":
                lengths = casing.inverse_kinematics(m, p)
                v = np.minimum(
                    np.minimum(lengths - lo, hi - lengths).min(-1), min(s - g_lo, g_hi - s)
                )
                ok = ((lo <= lengths) & (lengths <= hi)).all(-1)
            else:
                part, measure = objective.split(".")
                mm = casing.manipulability(m, p)
                v, ok = getattr(getattr(mm, part), measure), mm.reachable
            return np.where(ok & np.isfinite(v), v, -np.inf)

    return f


CASES = [(HEXAPOD, 0, 12), (RPS3, 0, 10), (OSCILLATOR, 0, 12), (OSCILLATOR, 1, 8)]


@pytest.mark.parametrize("objective", casing.redundancy.OBJECTIVES)
@pytest.mark.parametrize(("machine", "k", "n"), CASES, ids=["stewart", "rps3", "osc-l5", "osc-g2"])
def test_the_native_search_is_the_python_search_bit_for_bit(machine, k, n, objective):
    poses = _poses(machine, n)
    got = best_guide(machine, poses, objective, guide=k, samples=7)
    lo, hi = machine.guides[k].stroke
    want = ref.best_position(_objective(machine, poses, objective, k), n, lo, hi, 7)
    assert want["reachable"].sum() >= 2  # the cases reach some poses
    for f in ("l5", "objective", "reachable"):
        np.testing.assert_array_equal(got[f], want[f], err_msg=f)
