"""The best guide position of the casing oscillator as a Mechanism: the
Geometry's answers bit for bit, checked on a dense sweep of the guide
position through the mechanism kernel; machines whose guides are not l5
refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import casing
from casing.mechanism import Guide
from casing.redundancy import geometry_of

GEO = casing.Geometry.default()
POSES = np.array(
    [[0.8, 0.0, 0.0, 0.0], [0.75, 0.1, -0.15, 0.2], [0.9, -0.2, 0.1, -0.1], [0.7, 0.05, 0.2, 0.3]]
)


def oscillator(direction=None) -> casing.Mechanism:
    j = GEO.l5
    u = tuple(j.direction) if direction is None else direction
    guide = Guide(tuple(j.anchor), u, tuple(j.stroke), j.max_rate, (0, 3))
    return casing.Mechanism(
        "casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, guides=[guide]
    )


def test_the_geometry_of_the_mechanism_is_the_geometry():
    assert geometry_of(oscillator()) == GEO
    # A guide direction of any length is the unit one.
    assert geometry_of(oscillator((0.0, 0.0, 2.5))) == GEO
    assert (
        geometry_of(
            casing.Mechanism("casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate)
        )
        == GEO.without_l5()
    )


@pytest.mark.parametrize("objective", casing.redundancy.OBJECTIVES)
@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_the_mechanism_gives_the_geometrys_answers(objective, constraint):
    want = casing.best_l5(GEO, POSES, objective, constraint)
    got = casing.best_l5(oscillator(), POSES, objective, constraint)
    assert isinstance(got, casing.BestL5)
    for f in ("l5", "objective", "reachable"):
        np.testing.assert_array_equal(getattr(got, f), getattr(want, f), err_msg=f)
    out = casing.best_l5(oscillator(), POSES, objective, constraint, out=got)
    assert out.l5 is got.l5


@pytest.mark.parametrize("objective", ["rot.isotropy", "trans.volume"])
def test_the_best_position_beats_a_dense_sweep_of_the_guide(objective):
    """The mechanism kernel with the guide held at each of 400 positions:
    none beats the answer by more than the refinement's tolerance allows,
    the objective reported is the kernel's at the answer, and a pose it
    finds unreachable is unreachable at every position of the sweep."""
    m = oscillator()
    best = casing.best_l5(m, POSES, objective)
    ok = best.reachable
    assert ok.sum() >= 3
    part, measure = objective.split(".")
    g = m.guides[0]

    def at(s: float, poses: np.ndarray) -> np.ndarray:
        held = casing.Mechanism(
            m.kind,
            m.base,
            m.platform,
            m.stroke,
            m.max_rate,
            guides=[dataclasses.replace(g, position=s)],
        )
        mm = casing.manipulability(held, poses)
        v = getattr(getattr(mm, part), measure)
        return np.where(mm.reachable, v, -np.inf)

    sweep = np.stack([at(s, POSES) for s in np.linspace(*g.stroke, 400)])
    assert (sweep.max(axis=0)[ok] <= best.objective[ok] * (1 + 1e-9)).all()
    # Where no guide position reaches the pose, none of the sweep's does.
    assert (sweep[:, ~ok] == -np.inf).all()
    for k in np.flatnonzero(ok):
        s = best.l5[k]
        np.testing.assert_allclose(at(float(s), POSES[k : k + 1])[0], best.objective[k], rtol=1e-12)


def test_machines_whose_guides_are_not_l5_take_the_general_search():
    """A machine without a guide is refused; a guide that is not l5 is
    placed by the general search (tests/mechanism/test_mechanism_best_guide.py)."""
    hexapod = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
    with pytest.raises(ValueError, match="this stewart machine has no guides"):
        casing.best_l5(hexapod, np.zeros((1, 6)))
    j = GEO.l5
    other = casing.Mechanism(
        "casing-oscillator",
        GEO.base,
        GEO.platform,
        GEO.stroke,
        GEO.max_rate,
        guides=[Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (1, 2))],
    )
    with pytest.raises(ValueError, match="guides are not l5"):
        geometry_of(other)
    assert casing.best_l5(other, POSES, samples=3).l5.shape == (4,)
    bare = casing.Mechanism("casing-oscillator", GEO.base, GEO.platform, GEO.stroke, GEO.max_rate)
    with pytest.raises(ValueError, match="no guides"):
        casing.best_l5(bare, POSES)
