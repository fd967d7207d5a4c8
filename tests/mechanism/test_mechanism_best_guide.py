"""The best guide position of any machine with a guide (``casing.best_l5``
over a Mechanism): the same search as the oscillator's native one (checked
bit for bit by running it on the oscillator as a Mechanism), beaten by no
position of a dense sweep of the guide through the kernel, and the measures
at the answer checked against the NumPy reference; out= and clear errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import mechanism as ref

import casing
from casing.mechanism import Guide
from casing.mechanism.guide import best_guide

GEO = casing.Geometry.default()
RADIAL = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
#: Leg 1's base joint rides on a vertical guide through (1, 0, -0.2).
GUIDE = Guide((1.0, 0.0, -0.2), (0.0, 0.0, 2.0), (0.0, 0.4), 0.05, (0,))
HEXAPOD = casing.Mechanism(
    "stewart", RADIAL.base, RADIAL.platform, RADIAL.stroke, RADIAL.max_rate, guides=[GUIDE]
)
HEX_POSES = np.array(
    [
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.1, -0.05, 1.1, 0.1, 0.0, 0.05],
        [-0.05, 0.1, 0.95, 0.0, -0.1, 0.2],
        [0.0, 0.0, 3.0, 0.0, 0.0, 0.0],  # out of every stroke
    ]
)


def oscillator(legs=(0, 3)) -> casing.Mechanism:
    j = GEO.l5
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, legs)
    return casing.Mechanism(
        "casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, guides=[guide]
    )


def held(machine: casing.Mechanism, s: float, k: int = 0) -> casing.Mechanism:
    guides = list(machine.guides)
    guides[k] = dataclasses.replace(guides[k], position=s)
    return casing.Mechanism(
        machine.kind,
        machine.base,
        machine.platform,
        machine.stroke,
        machine.max_rate,
        axes=machine.axes,
        guides=guides,
    )


@pytest.mark.parametrize("objective", casing.redundancy.OBJECTIVES)
def test_the_search_is_the_oscillators_step_for_step(objective):
    """Run on the oscillator as a Mechanism (whose kernel is the Geometry's
    bit for bit), the Python search gives the native search's answers
    exactly: the same samples, brackets and golden-section steps."""
    rng = np.random.default_rng(7)
    poses = np.column_stack([rng.uniform(0.7, 0.9, 40), rng.uniform(-0.25, 0.25, (40, 3))])
    want = casing.best_l5(GEO, poses, objective, "exact", samples=9)
    got = best_guide(oscillator(), poses, objective, "exact", samples=9)
    assert want.reachable.sum() >= 30
    for f in ("l5", "objective", "reachable"):
        np.testing.assert_array_equal(got[f], getattr(want, f), err_msg=f)


def _sweep(machine, poses, objective, positions, k=0):
    """The objective of ``machine`` with the guide held at each position
    (the kernel), −∞ where infeasible: (positions, poses)."""
    rows = []
    for s in positions:
        m = held(machine, float(s), k)
        if objective == "margin":
            lengths = casing.inverse_kinematics(m, poses)
            lo, hi = m.stroke[:, 0], m.stroke[:, 1]
            g = m.guides[k].stroke
            v = np.minimum(np.minimum(lengths - lo, hi - lengths).min(-1), min(s - g[0], g[1] - s))
            ok = ((lo <= lengths) & (lengths <= hi)).all(-1)
        else:
            part, measure = objective.split(".")
            mm = casing.manipulability(m, poses)
            v, ok = getattr(getattr(mm, part), measure), mm.reachable
        rows.append(np.where(ok & np.isfinite(v), v, -np.inf))
    return np.array(rows)


@pytest.mark.parametrize("objective", ["margin", "rot.isotropy", "trans.volume"])
def test_a_hexapods_best_guide_beats_a_dense_sweep(objective):
    best = casing.best_l5(HEXAPOD, HEX_POSES, objective)
    assert isinstance(best, casing.BestL5)
    ok = best.reachable
    np.testing.assert_array_equal(ok, [True, True, True, False])
    positions = np.linspace(*GUIDE.stroke, 301)
    sweep = _sweep(HEXAPOD, HEX_POSES, objective, positions)
    assert (sweep.max(axis=0)[ok] <= best.objective[ok] + 1e-12 * np.abs(best.objective[ok])).all()
    # and the answer is near the sweep's best (no far-away better bracket missed)
    assert (best.objective[ok] - sweep.max(axis=0)[ok] <= 1e-3 * np.abs(best.objective[ok])).all()
    assert (sweep[:, ~ok] == -np.inf).all()
    assert np.isnan(best.l5[~ok]).all() and np.isnan(best.objective[~ok]).all()
    lo, hi = GUIDE.stroke
    assert ((lo <= best.l5[ok]) & (best.l5[ok] <= hi)).all()


def test_the_measures_at_the_best_position_are_the_references():
    """The isotropy reported is the NumPy reference's of the hexapod with leg
    1's base joint at A + s·u (u the unit direction)."""
    best = casing.best_l5(HEXAPOD, HEX_POSES[:3], "rot.isotropy")
    u = np.array(GUIDE.direction) / np.linalg.norm(GUIDE.direction)
    for q, s, iso in zip(HEX_POSES[:3], best.l5, best.objective, strict=True):
        base = np.array(RADIAL.base, copy=True)
        base[0] = np.array(GUIDE.anchor) + s * u
        r, p = ref.stewart_pose(q)
        j = ref.jacobians(base, RADIAL.platform, r, p, np.eye(6))  # the twist is the task rate
        want = ref.measures(j["J_R"], RADIAL.max_rate)["isotropy"]
        np.testing.assert_allclose(iso, want, rtol=1e-9)


def test_a_3rps_with_a_guide_and_the_oscillator_on_other_legs():
    tripod = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    g = Guide((0.6, 0.0, -0.1), (0.0, 0.0, 1.0), (0.0, 0.2), 0.05, (0,))
    m = casing.Mechanism(
        "rps3", tripod.base, tripod.platform, tripod.stroke, tripod.max_rate,
        axes=tripod.axes, guides=[g],
    )  # fmt: skip
    poses = np.array([[0.8, 0.0, 0.0], [0.9, 0.1, -0.1]])
    best = casing.best_l5(m, poses, "trans.isotropy", samples=5)
    assert best.reachable.all()
    sweep = _sweep(m, poses, "trans.isotropy", np.linspace(0.0, 0.2, 81))
    assert (sweep.max(axis=0) <= best.objective * (1 + 1e-12)).all()
    # The oscillator with a vertical guide under leg 2 (not its l5), at its
    # base joint at mid-stroke: searched over the mechanism kernel, the same way.
    b2 = tuple(np.asarray(GEO.base[1]) - [0.0, 0.0, 0.05])
    other = casing.Mechanism(
        "casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate,
        guides=[oscillator().guides[0], Guide(b2, (0.0, 0.0, 1.0), (0.0, 0.1), 0.05, (1,))],
    )  # fmt: skip
    poses4 = np.array([[0.8, 0.0, 0.0, 0.0], [0.75, 0.1, -0.1, 0.1]])
    best = casing.best_l5(other, poses4, "margin", guide=1, samples=5)
    sweep = _sweep(other, poses4, "margin", np.linspace(0.0, 0.1, 81), k=1)
    ok = best.reachable
    assert ok.any()
    assert (sweep.max(axis=0)[ok] <= best.objective[ok] + 1e-12).all()


def test_out_fills_the_callers_arrays():
    want = casing.best_l5(HEXAPOD, HEX_POSES, "margin", samples=5)
    out = {
        "l5": np.full(4, 7.0),
        "objective": np.full(4, 7.0),
        "reachable": np.zeros(4, dtype=bool),
    }
    got = casing.best_l5(HEXAPOD, HEX_POSES, "margin", samples=5, out=out)
    assert got.l5 is out["l5"] and got.reachable is out["reachable"]
    for f in ("l5", "objective", "reachable"):
        np.testing.assert_array_equal(getattr(got, f), getattr(want, f))
    again = casing.best_l5(HEXAPOD, HEX_POSES, "margin", samples=5, out=got)
    assert again.objective is out["objective"]
    with pytest.raises(ValueError, match=r"out\['l5'\] has shape \(3,\), expected \(4,\)"):
        casing.best_l5(HEXAPOD, HEX_POSES, samples=5, out={**out, "l5": np.zeros(3)})
    with pytest.raises(ValueError, match="missing"):
        casing.best_l5(HEXAPOD, HEX_POSES, samples=5, out={"l5": out["l5"]})
    with pytest.raises(ValueError, match="dtype"):
        casing.best_l5(HEXAPOD, HEX_POSES, samples=5, out={**out, "reachable": np.zeros(4)})
    with pytest.raises(ValueError, match="C-contiguous"):
        casing.best_l5(HEXAPOD, HEX_POSES, samples=5, out={**out, "l5": np.zeros(8)[::2]})


def test_clear_errors():
    with pytest.raises(ValueError, match="has no guides"):
        casing.best_l5(RADIAL, np.zeros((1, 6)))
    bare = casing.Mechanism("casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate)
    with pytest.raises(ValueError, match="has no guides"):
        casing.best_l5(bare, np.zeros((1, 4)))
    two = casing.Mechanism(
        "stewart",
        RADIAL.base,
        RADIAL.platform,
        RADIAL.stroke,
        RADIAL.max_rate,
        guides=[GUIDE, dataclasses.replace(GUIDE, legs=(3,))],
    )
    with pytest.raises(ValueError, match="has 2 guides; choose one with guide=0 to 1"):
        casing.best_l5(two, HEX_POSES)
    with pytest.raises(ValueError, match="guide must be from 0 to 1"):
        casing.best_l5(two, HEX_POSES, guide=2)
    with pytest.raises(TypeError, match="guide must be an integer"):
        casing.best_l5(two, HEX_POSES, guide=1.0)
    assert casing.best_l5(two, HEX_POSES[:1], guide=1, samples=3).reachable.shape == (1,)
    with pytest.raises(ValueError, match=r"poses must have shape \(\.\.\., 6\)"):
        casing.best_l5(HEXAPOD, np.zeros((2, 4)))
    with pytest.raises(ValueError, match="finite"):
        casing.best_l5(HEXAPOD, np.full((1, 6), np.nan))
    with pytest.raises(ValueError, match="objective"):
        casing.best_l5(HEXAPOD, HEX_POSES, "speed")
    with pytest.raises(ValueError, match="samples: must be at least 2"):
        casing.best_l5(HEXAPOD, HEX_POSES, samples=1)
    with pytest.raises(ValueError, match="guide: only for a Mechanism"):
        casing.best_l5(GEO, np.zeros((1, 4)) + [0.8, 0, 0, 0], guide=0)


def test_shapes_are_kept():
    poses = np.broadcast_to(HEX_POSES[:2], (3, 2, 6))
    best = casing.best_l5(HEXAPOD, poses, samples=3)
    assert best.l5.shape == best.objective.shape == best.reachable.shape == (3, 2)
    one = casing.best_l5(HEXAPOD, HEX_POSES[0], samples=3)
    assert one.l5.shape == ()
    empty = casing.best_l5(HEXAPOD, np.zeros((0, 6)))
    assert empty.l5.shape == (0,)


@settings(max_examples=15)
@given(
    st.lists(st.floats(-0.15, 0.15), min_size=6, max_size=6),
    st.floats(0.8, 1.3),
    st.integers(2, 6),
    st.sampled_from(casing.redundancy.OBJECTIVES),
)
def test_fuzz_the_answer_is_feasible_and_no_sample_beats_it(offsets, z, samples, objective):
    pose = np.array(offsets)
    pose[2] = z
    best = casing.best_l5(HEXAPOD, pose[None], objective, samples=samples)
    positions = np.linspace(*GUIDE.stroke, samples)
    sweep = _sweep(HEXAPOD, pose[None], objective, positions)
    if best.reachable[0]:
        assert sweep.max() <= best.objective[0] + 1e-12 * abs(best.objective[0])
        # feasible where it says so
        at = _sweep(HEXAPOD, pose[None], objective, [float(best.l5[0])])
        assert np.isfinite(at[0, 0])
    else:
        assert (sweep == -np.inf).all()
