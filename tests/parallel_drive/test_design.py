"""Realisable designs (docs/parallel_drive.md): the rigid-body triangle
inequalities, ``design_arm`` and the shipped realisable Table 1 arm, checked
with the independent formulas of ``reference/arm_motion.py`` and, for the
optimiser, against a dense sweep of a problem small enough to sweep.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from helpers import random_arm
from reference import arm_motion as motion_ref
from reference import parallel_drive as ref

from casing.parallel_drive import (
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    SixAxisArm,
    design_arm,
)


def table1() -> ParallelDriveArm:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        return ParallelDriveArm.table1()


def test_physical_violations_are_the_triangle_inequalities() -> None:
    v = table1().physical_violations()
    margins = motion_ref.triangle_margins(ref.TABLE1)
    # Table 1: links 2, 3 and 4 break I_a <= I_t1 + I_t2 (about the centre of mass).
    assert set(v) == {f"link {n}: I_a <= I_t1 + I_t2" for n in (2, 3, 4)}
    for n in (2, 3, 4):
        assert v[f"link {n}: I_a <= I_t1 + I_t2"] == pytest.approx(-margins[n - 2, 0], abs=1e-12)
    assert v["link 4: I_a <= I_t1 + I_t2"] == pytest.approx(2.45 - 0.61 - 0.39)
    for seed in range(5):
        arm, table, _ = random_arm(seed)
        assert arm.physical_violations() == {}
        assert motion_ref.triangle_margins(table).min() >= 0


def check_design(table: np.ndarray, size: float) -> None:
    """Every condition of the design holds to rounding, by the reference."""
    res = motion_ref.residuals(table)
    assert np.abs(res).max() <= 1e-12 * size, res
    assert motion_ref.triangle_margins(table).min() >= -1e-12 * size


def test_table1_made_realisable() -> None:
    arm = table1()
    d = design_arm(arm)
    assert d.success, d.message
    check_design(d.table, 50.0)
    assert d.violations == {}
    # The designed arm builds without a NonPhysicalInertiaWarning.
    with warnings.catch_warnings():
        warnings.simplefilter("error", NonPhysicalInertiaWarning)
        again = ParallelDriveArm.from_table(d.table, I1a=arm.I1a)
    # Masses and lengths kept (the default), a4 = a2.
    np.testing.assert_array_equal(d.table[:, 3], arm.m)
    np.testing.assert_array_equal(d.table[:, 5], arm.a)
    np.testing.assert_array_equal(d.change, d.table - arm.table())
    assert d.cost == pytest.approx(float(np.sum(d.relative_change**2)))
    # Linearised: D is diag(eq. 18) and gravity vanishes at every pose.
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (200, 3))
    lin = motion_ref.linearized_inertias(d.table, arm.I1a)
    np.testing.assert_allclose(
        ref.mass_matrix(d.table, arm.I1a, q), np.broadcast_to(np.diag(lin), (200, 3, 3)), atol=1e-12
    )
    assert np.abs(again.gravity(q)).max() < 1e-11


def test_the_shipped_realisable_arm_is_that_design() -> None:
    d = design_arm(table1())
    shipped = ParallelDriveArm.realisable()
    # Provenance: design_arm with its defaults still finds the frozen table.
    # SLSQP stops when the cost (~2) changes by less than 1e-12, which
    # leaves the point ~1e-6 from the optimum along its flattest direction.
    np.testing.assert_allclose(shipped.table(), d.table, rtol=1e-6, atol=1e-8)
    check_design(shipped.table(), 50.0)
    assert shipped.physical_violations() == {}
    assert shipped.I1a == table1().I1a


def test_six_axis_designs_satisfy_19_to_28_and_the_axisymmetric_wrist() -> None:
    arm, table, i1a = random_arm(3, SixAxisArm)
    d = design_arm(arm)
    assert d.success, d.message
    check_design(d.table, np.abs(table).max())
    assert np.abs(list(d.residuals.values())).max() < 1e-12 * np.abs(table).max()
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (50, 6))
    lin = motion_ref.linearized_inertias(d.table, i1a)
    dm = ref.mass_matrix(d.table, i1a, q)
    np.testing.assert_allclose(
        np.diagonal(dm, axis1=1, axis2=2), np.broadcast_to(lin, (50, 6)), atol=1e-11
    )
    assert np.abs(ref.gravity(d.table, arm.g, q)).max() < 1e-10


def test_the_optimum_beats_a_dense_sweep_of_a_small_problem() -> None:
    """Free only link 4's three moments of an arm whose other conditions
    hold: (11) fixes I4a − I4t2, which leaves a plane over (I4t1, I4t2), cut
    by link 4's triangle inequalities. A 601 × 601 sweep of the plane (the
    reference's formulas) finds the feasible minimum of the same cost; the
    optimiser must match it to the sweep's resolution and not be beaten."""
    base = ParallelDriveArm.realisable().table()
    start = base.copy()
    start[2, :3] = [2.45, 0.61, 0.39]  # Table 1's link 4
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        arm = ParallelDriveArm.from_table(start, I1a=1.8)
    held = np.ones((4, 6), dtype=bool)
    held[2, :3] = False
    d = design_arm(arm, keep=held)
    assert d.success, d.message
    np.testing.assert_allclose(np.delete(d.table, 2, axis=0), np.delete(start, 2, axis=0))
    # The sweeps, of the cost the same weights define, over the feasible set.
    c = motion_ref.residuals(start)[1] + start[2, 0] - start[2, 2]  # eq11 = c − (I4a − I4t2)
    scale = d.scale[2, :3]

    def cost_and_feasible(t1: np.ndarray, t2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ia = c + t2
        cost = (
            ((ia - 2.45) / scale[0]) ** 2
            + ((t1 - 0.61) / scale[1]) ** 2
            + ((t2 - 0.39) / scale[2]) ** 2
        )
        feasible = (ia <= t1 + t2) & (t1 <= ia + t2) & (t2 <= ia + t1) & (ia >= 0)
        return cost, feasible

    t1, t2 = np.meshgrid(np.linspace(0.0, 2.0, 601), np.linspace(0.0, 2.0, 601))
    cost, feasible = cost_and_feasible(t1, t2)
    assert d.cost <= cost[feasible].min() + 1e-12
    k = np.unravel_index(np.where(feasible, cost, np.inf).argmin(), cost.shape)
    spacing = 2.0 / 600
    assert abs(d.table[2, 1] - t1[k]) <= 2 * spacing and abs(d.table[2, 2] - t2[k]) <= 2 * spacing
    # And a fine sweep around the optimum (±0.01 kg*m^2, 401 × 401) finds
    # nothing feasible that is cheaper.
    t1, t2 = np.meshgrid(
        d.table[2, 1] + np.linspace(-0.01, 0.01, 401), d.table[2, 2] + np.linspace(-0.01, 0.01, 401)
    )
    cost, feasible = cost_and_feasible(t1, t2)
    assert feasible.any() and d.cost <= cost[feasible].min() + 1e-12
    assert d.table[2, 0] == pytest.approx(c + d.table[2, 2], abs=1e-14)


def test_bounds_and_weights_are_respected() -> None:
    arm = table1()
    d = design_arm(arm, bounds={"I_t1": (None, 9.0)})
    assert d.success and d.table[:, 1].max() <= 9.0 + 1e-12
    check_design(d.table, 50.0)
    heavy = design_arm(arm, weights=np.array([1, 100, 1, 1, 1, 1]))
    assert heavy.success
    assert np.abs(heavy.change[:, 1]).max() < np.abs(design_arm(arm).change[:, 1]).max()
    # Lengths free: a4 follows a2.
    free = design_arm(arm, keep=())
    assert free.success and free.table[2, 5] == free.table[0, 5]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"keep": ("mass",)}, "keep: unknown column 'mass'"),
        ({"bounds": {"I_b": (0, 1)}}, "bounds: unknown column 'I_b'"),
        ({"bounds": {"m": (10.0, 5.0)}}, r"bounds\['m'\]: element 0 \(link 2\) has lower bound"),
        ({"bounds": {"m": ([1.0, 2.0], None)}}, r"must be a scalar or have shape \(4,\)"),
        ({"weights": -1.0}, "weights must be finite and non-negative"),
        ({"margin": -0.1}, "margin must be a finite non-negative"),
        ({"keep": ("I_a", "I_t1", "I_t2", "m", "rho", "a")}, "nothing is free"),
        ({"keep": np.ones((3, 6), dtype=bool)}, r"a mask must have shape \(4, 6\)"),
    ],
)
def test_bad_design_arguments(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        design_arm(table1(), **kwargs)


def test_an_infeasible_design_says_so() -> None:
    # Only the axial moments free: Table 1's (14) (0.1 kg*m, in masses and
    # centres of mass) cannot be met, nor link 2's triangle inequality.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        d = design_arm(table1(), keep=("I_t1", "I_t2", "m", "rho", "a"))
    assert not d.success
    assert d.violations or abs(d.residuals["eq14"]) > 1e-3
