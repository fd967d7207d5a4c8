"""The six-axis parallel-drive arm  against the independent
reference in ``reference/parallel_drive.py`` and the paper's section 4 and appendix.

The paper's angles are θ = (q1, q2, π − q3, q4, q5, q6) (the substitution of
docs/parallel_drive.md). A quadratic form in θ̇ becomes one in
q̇ as ``S D S`` with ``S = diag(1, 1, −1, 1, 1, 1)``. Expected values are
transcribed from the paper (with the corrections each test names) or come
from the reference; tolerances as in test_parallel_drive.py (1e-12 of the
largest term between two exact evaluations).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from helpers import paper_eq7, random_arm, states
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import parallel_drive as ref
from strategies import seeds

import casing
from casing.parallel_drive import (
    RESIDUAL_UNITS,
    STANDARD_GRAVITY,
    ParallelDriveArm,
    SixAxisArm,
)

G = STANDARD_GRAVITY
SIGN = np.diag([1.0, 1.0, -1.0, 1.0, 1.0, 1.0])
# Designed arms need large axial moments; they need not be rigid bodies.
designed_ok = pytest.mark.filterwarnings("ignore::casing.parallel_drive.NonPhysicalInertiaWarning")


def designed_table(seed: int) -> tuple[np.ndarray, float]:
    """A table satisfying (19)–(28) as printed, and I8t1 = I8t2.

    Mass balance (23)–(28) solved for ρ2, ρ3, ρ4, ρ6, ρ7, ρ8 (ρ5 kept);
    (19) by splitting I7t2 + I8t2 between I7a and I8a; (20), (21), (22)
    solved for I6a, I2a (with I4a), I3a (with I5a).
    """
    rng = np.random.default_rng(seed)
    t = ref.random_table(rng, 7)
    t[6, 2] = t[6, 1]
    m2, m3, m4, m5, m6, m7, m8 = t[:, 3]
    a2, a3, _, a5, a6, a7, _ = t[:, 5]
    mw = m6 + m7 + m8
    rho5 = t[3, 4]
    rho4 = (m5 * a2 * rho5 + mw * a2 * a5) / (m4 * a3)  # (23)
    rho6 = -(m7 + m8) * a6 / m6  # (24)
    t[:, 4] = [
        -(m4 * rho4 + (m5 + mw) * a2) / m2,  # (27)
        (m5 * rho5 + mw * a5 - m4 * a3) / m3,  # (28)
        rho4,
        rho5,
        rho6,
        0.0,  # (25)
        -a7,  # (26)
    ]
    i_a, i_t1, i_t2 = t[:, 0], t[:, 1], t[:, 2]  # views
    s = i_t2[5] + i_t2[6]  # (19): I7a + I8a = I7t2 + I8t2
    i_a[5], i_a[6] = 0.4 * s, 0.6 * s
    k6 = i_t2[4] + i_t1[5] + i_t1[6] + m6 * rho6**2 + (m7 + m8) * a6**2
    i_t2[4] += max(0.0, s + 0.1 - k6)  # keep I6a > 0
    i_a[4] = i_t2[4] + i_t1[5] + i_t1[6] + m6 * rho6**2 + (m7 + m8) * a6**2 - s  # (20)
    k2 = i_t2[0] + i_t2[2] + m4 * rho4**2 + (m5 + mw) * a2**2
    i_a[0], i_a[2] = 0.5 * k2, 0.5 * k2  # (21)
    k3 = i_t2[1] + i_t2[3] + m4 * a3**2 + m5 * rho5**2 + mw * a5**2
    i_a[1], i_a[3] = 0.5 * k3, 0.5 * k3  # (22)
    return t, float(rng.uniform(0.1, 3.0))


def eq29(t: np.ndarray, i1a: float, q: np.ndarray, a8_for_a6: bool = False) -> np.ndarray:
    """Eq. (29) as a mass matrix in the paper's θ, corrected.

    Corrections: the term ``2 (I7t1 + I8t1) C_{4−3} θ̇1 θ̇5`` that (29) drops
    (A1's ``I7t1 (C_{4−3} θ̇1 + θ̇5)²`` and ``I8t1 (…)²`` contain it), and
    ``m8 a6²`` for the printed ``m8 a8²`` in the θ̇3 θ̇4 term (link 8's
    centre of mass is at ``a6`` along link 6 by (26)). ``a8_for_a6=True``
    keeps the printed ``m8 a8²``.
    """
    ia, it1, it2, m, rho, a = (t[:, k] for k in range(6))
    i2a, i3a, i4a, i5a, i6a, i7a, i8a = ia
    i2t1, i3t1, i4t1, i5t1, i6t1, i7t1, i8t1 = it1
    i2t2, i3t2, i4t2, i5t2, i6t2, i7t2, i8t2 = it2
    m6, m7, m8 = m[4:]
    a6, a8 = a[4], a[6]
    theta3 = np.pi - q[:, 2]
    s43, c43 = np.sin(q[:, 3] - theta3), np.cos(q[:, 3] - theta3)
    s5, c5 = np.sin(q[:, 4]), np.cos(q[:, 4])
    d = np.zeros((q.shape[0], 6, 6))
    d[:, 0, 0] = i1a + ia.sum()
    d[:, 1, 1] = i2t1 + i4t1 + i2a + i4a - i2t2 - i4t2
    d[:, 2, 2] = (
        i3a + i5a + i6a + 2 * i7a + 2 * i8a + i3t1 + i5t1 + i6t1 - i7t1 - i8t1 - i3t2 - i5t2 - i6t2
    )
    d[:, 3, 3] = i6a + 2 * i7a + 2 * i8a + i6t1 - i7t1 - i8t1 - i6t2
    d[:, 4, 4] = i7t1 + i8t1
    d[:, 5, 5] = i8a
    # 2 I8a (S43 C5 θ̇1 θ̇6 + S5 θ̇3 θ̇6 − S5 θ̇4 θ̇6)
    d[:, 0, 5] = d[:, 5, 0] = i8a * s43 * c5
    d[:, 2, 5] = d[:, 5, 2] = i8a * s5
    d[:, 3, 5] = d[:, 5, 3] = -i8a * s5
    # −2 (I6t1 + I7t2 + I8t2 + m6 ρ6² + m7 a6² + m8 a6²) θ̇3 θ̇4
    last = a8 if a8_for_a6 else a6
    d[:, 2, 3] = d[:, 3, 2] = -(i6t1 + i7t2 + i8t2 + m6 * rho[4] ** 2 + m7 * a6**2 + m8 * last**2)
    # The dropped term: 2 (I7t1 + I8t1) C43 θ̇1 θ̇5.
    d[:, 0, 4] = d[:, 4, 0] = (i7t1 + i8t1) * c43
    return d


# ------------------------------------------------------------ against the 3-DOF arm
# (the reference, SPD, skew-symmetry and Euler-Lagrange checks of both arms are
# in test_parallel_drive.py)


def test_a_massless_wrist_leaves_the_3dof_arm() -> None:
    rng = np.random.default_rng(21)
    table = ref.random_table(rng, 7)
    table[4:, :4] = 0.0
    six = SixAxisArm.from_table(table, I1a=1.3)
    arm = ParallelDriveArm.from_table(table[:4], I1a=1.3)
    q, qd, qdd = states(21, n=48, dof=6)
    scale = np.abs(arm.mass_matrix(q[:, :3])).max()
    np.testing.assert_allclose(
        six.mass_matrix(q)[:, :3, :3], arm.mass_matrix(q[:, :3]), atol=1e-13 * scale
    )
    np.testing.assert_allclose(six.mass_matrix(q)[:, 3:], 0.0, atol=0)
    tau = six.inverse_dynamics(q, qd, qdd * [1, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(
        tau[:, :3], arm.inverse_dynamics(q[:, :3], qd[:, :3], qdd[:, :3]), atol=1e-11 * scale
    )


# ------------------------------------------------------------ the paper's conditions


@designed_ok
@pytest.mark.parametrize("seed", range(6))
def test_designed_arm_has_a_constant_diagonal_and_no_gravity(seed: int) -> None:
    table, i1a = designed_table(seed)
    arm = SixAxisArm.from_table(table, I1a=i1a)
    for name, value in arm.design_residuals().items():
        assert abs(value) <= 1e-12 * (1 + np.abs(table).max()) ** 2, name
    q, _, _ = states(seed, n=2000, dof=6)
    d = arm.mass_matrix(q)
    scale = np.abs(d).max()
    diag = np.einsum("sii->si", d)
    assert np.ptp(diag, axis=0).max() <= 1e-12 * scale
    want = np.einsum("sii->si", eq29(table, i1a, q[:1]))[0]
    np.testing.assert_allclose(diag, np.broadcast_to(want, diag.shape), atol=1e-12 * scale)
    np.testing.assert_allclose(arm.linearized_inertias(), want, atol=1e-12 * scale)
    assert np.abs(arm.gravity(q)).max() <= 1e-9
    assert np.ptp(arm.potential_energy(q)) <= 1e-9


@designed_ok
@pytest.mark.parametrize("seed", range(6))
def test_remaining_coupling_is_eq29_with_its_dropped_term(seed: int) -> None:
    table, i1a = designed_table(seed)
    arm = SixAxisArm.from_table(table, I1a=i1a)
    q, _, _ = states(seed, n=500, dof=6)
    d = arm.mass_matrix(q)
    scale = np.abs(d).max()
    corrected = SIGN @ eq29(table, i1a, q) @ SIGN
    np.testing.assert_allclose(d, corrected, atol=1e-12 * scale)
    # As printed, (29) has no θ̇1 θ̇5 term; the arm has one of amplitude
    # I7t1 + I8t1, which no condition removes.
    i7t1, i8t1 = table[5, 1], table[6, 1]
    np.testing.assert_allclose(
        d[:, 0, 4], -(i7t1 + i8t1) * np.cos(q[:, 2] + q[:, 3]), atol=1e-12 * scale
    )
    assert np.abs(d[:, 0, 4]).max() > 0.5 * (i7t1 + i8t1)
    # ... and prints m8 a8² where the θ̇3 θ̇4 coupling has m8 a6².
    a6, a8, m8 = table[4, 5], table[6, 5], table[6, 3]
    printed = SIGN @ eq29(table, i1a, q[:1], a8_for_a6=True) @ SIGN
    assert printed[0, 2, 3] - d[0, 2, 3] == pytest.approx(m8 * (a8**2 - a6**2), abs=1e-12)
    assert abs(a8 - a6) > 1e-3


@designed_ok
def test_link8_must_be_axisymmetric() -> None:
    # Link 8 turns with q6 about its own axis, so its transverse principal
    # axes turn too: the rate about link 7's joint axis (q̇5 and
    # −cos(q3+q4) q̇1) meets I8t1 cos²q6 + I8t2 sin²q6. (19)–(28) still hold
    # below (I8a re-solved from (19)), yet D depends on q6.
    table, i1a = designed_table(7)
    table[6, 2] = 2.0 * table[6, 1]
    table[6, 0] = table[5, 2] + table[6, 2] - table[5, 0]  # (19)
    table[4, 0] = (
        table[4, 2]
        + table[5, 1]
        + table[6, 1]
        + table[4, 3] * table[4, 4] ** 2
        + (table[5, 3] + table[6, 3]) * table[4, 5] ** 2
        - table[5, 0]
        - table[6, 0]
    )  # (20)
    arm = SixAxisArm.from_table(table, I1a=i1a)
    r = arm.design_residuals()
    assert all(abs(v) <= 1e-12 for k, v in r.items() if k != "link8_axisymmetric")
    assert r["link8_axisymmetric"] == pytest.approx(table[6, 1] - table[6, 2], abs=1e-15)
    q = np.zeros((50, 6))
    q[:, 5] = np.linspace(-np.pi, np.pi, 50)
    d55 = arm.mass_matrix(q)[:, 4, 4]
    i7t1, i8t1, i8t2 = table[5, 1], table[6, 1], table[6, 2]
    np.testing.assert_allclose(
        d55, i7t1 + i8t1 * np.cos(q[:, 5]) ** 2 + i8t2 * np.sin(q[:, 5]) ** 2, atol=1e-12
    )


def paper_potential(t: np.ndarray, q: np.ndarray, a5_sin: bool = True) -> np.ndarray:
    """Eqs. (7) + (A2) in the paper's θ3 = π − q3.

    (A2) prints ``− a5 C3`` in each wrist term; the end of link 5 is at
    height ``a2 C2 − a5 S3`` (as (28)'s ``−(m6+m7+m8) a5`` on S3 says), so
    ``a5_sin=False`` keeps the printed C3.
    """
    m6, m7, m8 = t[4:, 3]
    rho6, rho7, rho8 = t[4:, 4]
    a2, _, _, a5, a6, a7, _ = t[:, 5]
    theta3 = np.pi - q[:, 2]
    c2, s3 = np.cos(q[:, 1]), np.sin(theta3)
    s43, c5 = np.sin(q[:, 3] - theta3), np.cos(q[:, 4])
    end5 = a2 * c2 - a5 * (s3 if a5_sin else np.cos(theta3))
    a2_ = (
        m6 * (end5 + rho6 * s43)
        + m7 * (end5 + a6 * s43 + rho7 * c5 * s43)
        + m8 * (end5 + a6 * s43 + a7 * c5 * s43 + rho8 * c5 * s43)
    )
    return paper_eq7(t, G, q[:, 1], theta3) + G * a2_


@settings(max_examples=25)
@given(seeds)
def test_potential_energy_is_eq7_plus_a2(seed: int) -> None:
    arm, table, _ = random_arm(seed, SixAxisArm)
    q, _, _ = states(seed, n=48, dof=6)
    p = arm.potential_energy(q)
    scale = np.abs(p).max() + 1.0
    np.testing.assert_allclose(p, paper_potential(table, q), atol=1e-12 * scale)
    # The printed −a5 C3 is a typo: it differs by g (m6+m7+m8) a5 (S3 − C3).
    printed = paper_potential(table, q, a5_sin=False)
    assert np.abs(printed - p).max() > 0.1 * G * table[4:, 3].sum() * table[3, 5]


# ------------------------------------------------------------ balance


@settings(max_examples=25)
@given(seeds, st.floats(-0.3, 0.3), st.booleans())
@designed_ok
def test_balance_solves_23_to_28(seed: int, rho: float, keep_rho4: bool) -> None:
    arm, _, _ = random_arm(seed, SixAxisArm)
    b = arm.balance(rho4=rho) if keep_rho4 else arm.balance(rho5=rho)
    r = b.design_residuals()
    for name in ("eq23", "eq24", "eq25", "eq26", "eq27", "eq28"):
        assert abs(r[name]) <= 1e-9, (name, r[name])
    q, _, _ = states(seed, n=48, dof=6)
    assert np.abs(b.gravity(q)).max() <= 1e-9
    assert (b.rho[2] if keep_rho4 else b.rho[3]) == rho
    m = arm.m
    assert b.rho[4] == pytest.approx(-(m[5] + m[6]) * arm.a[4] / m[4], abs=1e-12)
    assert b.rho[5] == 0.0
    assert b.rho[6] == -arm.a[5]
    np.testing.assert_array_equal(b.I_a, arm.I_a)


def test_residual_names_and_units() -> None:
    arm, _, _ = random_arm(3, SixAxisArm)
    r = arm.design_residuals()
    assert list(r) == [f"eq{k}" for k in range(19, 29)] + ["link8_axisymmetric"]
    assert set(r) <= set(RESIDUAL_UNITS)


# ------------------------------------------------------------ inputs


def test_shapes_are_kept() -> None:
    arm, _, _ = random_arm(4, SixAxisArm)
    assert arm.mass_matrix(np.zeros(6)).shape == (6, 6)
    assert arm.coriolis(np.zeros((1, 6)), np.zeros(6)).shape == (1, 6, 6)
    assert arm.inverse_dynamics(np.zeros((2, 3, 6)), 0, 0).shape == (2, 3, 6)
    assert arm.potential_energy(np.zeros((5, 6))).shape == (5,)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda a: a.mass_matrix(np.zeros(3)), r"q must have shape \(\.\.\., 6\), got \(3,\)"),
        (lambda a: a.gravity([[0, 0, 0, 0, np.nan, 0]]), r"q\[0, 4\] is NaN"),
        (lambda a: a.coriolis(np.zeros(6), [0, 0, 0, 0, 0, np.inf]), r"qd\[5\] is inf"),
        (lambda a: a.balance(rho5=1.0, rho4=1.0), "at most one"),
    ],
)
def test_bad_joint_input(call: Callable[[SixAxisArm], object], match: str) -> None:
    arm, _, _ = random_arm(5, SixAxisArm)
    with pytest.raises(ValueError, match=match):
        call(arm)


def test_bad_parameters() -> None:
    table = ref.random_table(np.random.default_rng(6), 7)
    bad = table.copy()
    bad[5, 3] = -2.0
    with pytest.raises(ValueError, match=r"m: element 5 \(link 7\) is -2"):
        SixAxisArm.from_table(bad, I1a=1.0)
    bad = table.copy()
    bad[6, 2] = np.nan
    with pytest.raises(ValueError, match=r"I_t2\[6\] is NaN"):
        SixAxisArm.from_table(bad, I1a=1.0)
    with pytest.raises(ValueError, match=r"table must have shape \(7, 6\)"):
        SixAxisArm.from_table(table[:4], I1a=1.0)
    bad = table.copy()
    bad[4, 3] = 0.0  # m6 = 0 but links 7, 8 have mass: (24) cannot fix ρ6
    with pytest.raises(ValueError, match="m6 is zero"):
        SixAxisArm.from_table(bad, I1a=1.0).balance()
    assert casing.SixAxisArm is SixAxisArm
