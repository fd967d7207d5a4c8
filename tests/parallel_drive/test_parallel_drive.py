"""The 3-DOF parallel-drive arm (docs/parallel_drive.md) against the
independent reference in ``reference/parallel_drive.py`` and the paper's equations.

Expected values come from the reference, from finite differences, or from
the paper's formulas transcribed here, never from the package itself.
Tolerances: the package and the reference evaluate the same smooth functions
by different formulas of O(100) flops in double precision, so they agree to
~1e-14 of the largest term; 1e-12 of it leaves room without hiding any
modelling error (those are O(1) relative).
"""

from __future__ import annotations

import warnings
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
    TABLE1_I1A,
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    SixAxisArm,
)

G = STANDARD_GRAVITY


def table1() -> ParallelDriveArm:
    with pytest.warns(NonPhysicalInertiaWarning, match="link 4"):
        return ParallelDriveArm.table1()


ARMS = {3: ParallelDriveArm, 6: SixAxisArm}
both_arms = pytest.mark.parametrize("dof", [3, 6])


# ------------------------------------------------------------ both arms against the reference


@both_arms
@settings(max_examples=40)
@given(seeds)
def test_dynamics_match_the_reference(dof: int, seed: int) -> None:
    arm, table, i1a = random_arm(seed, ARMS[dof])
    q, qd, qdd = states(seed, dof=dof)
    d_ref = ref.mass_matrix(table, i1a, q)
    scale = np.abs(d_ref).max()
    np.testing.assert_allclose(arm.mass_matrix(q), d_ref, rtol=0, atol=1e-12 * scale)
    c_ref = ref.coriolis(table, i1a, q, qd)
    np.testing.assert_allclose(arm.coriolis(q, qd), c_ref, rtol=0, atol=1e-12 * scale * dof)
    g_ref = ref.gravity(table, G, q)
    g_scale = np.abs(g_ref).max() + 1.0
    np.testing.assert_allclose(arm.gravity(q), g_ref, rtol=0, atol=1e-12 * g_scale)
    p_ref = ref.potential_energy(table, G, q)
    np.testing.assert_allclose(arm.potential_energy(q), p_ref, rtol=0, atol=1e-12 * g_scale)
    tau_ref = ref.inverse_dynamics(table, i1a, G, q, qd, qdd)
    tau_scale = scale * (10.0 + dof * 9.0) + g_scale
    np.testing.assert_allclose(
        arm.inverse_dynamics(q, qd, qdd), tau_ref, rtol=0, atol=1e-12 * tau_scale
    )


@both_arms
@settings(max_examples=40)
@given(seeds)
def test_mass_matrix_is_symmetric_positive_definite(dof: int, seed: int) -> None:
    arm, _, _ = random_arm(seed, ARMS[dof])
    d = arm.mass_matrix(states(seed, dof=dof)[0])
    np.testing.assert_array_equal(d, np.swapaxes(d, -1, -2))
    assert np.linalg.eigvalsh(d).min() > 0


@both_arms
@settings(max_examples=40)
@given(seeds)
def test_mdot_minus_2c_is_skew_symmetric(dof: int, seed: int) -> None:
    # Ḋ by central differences along q̇ with step h = 1e-6: truncation
    # ~h²|D'''||q̇|³ ≈ 1e-11·|D|, rounding ~ε|D|/h ≈ 2e-10·|D|.
    arm, _, _ = random_arm(seed, ARMS[dof])
    q, qd, _ = states(seed, dof=dof)
    h = 1e-6
    ddot = (arm.mass_matrix(q + h * qd) - arm.mass_matrix(q - h * qd)) / (2 * h)
    n = ddot - 2 * arm.coriolis(q, qd)
    scale = np.abs(arm.mass_matrix(q)).max() * dof * 3.0
    np.testing.assert_allclose(n + np.swapaxes(n, -1, -2), 0.0, atol=1e-8 * scale)


@both_arms
@settings(max_examples=40)
@given(seeds)
def test_inverse_dynamics_is_euler_lagrange_of_the_energies(dof: int, seed: int) -> None:
    # Finite differences of T and P (reference.parallel_drive.euler_lagrange): errors
    # ~1e-10 of the torque scale (truncation) and ~1e-11 (rounding).
    arm, table, i1a = random_arm(seed, ARMS[dof])
    q, qd, qdd = states(seed, n=12, dof=dof)
    tau_fd = ref.euler_lagrange(table, i1a, G, q, qd, qdd)
    scale = np.abs(ref.mass_matrix(table, i1a, q)).max() * (10.0 + dof * 9.0) + 1.0
    np.testing.assert_allclose(arm.inverse_dynamics(q, qd, qdd), tau_fd, atol=1e-7 * scale)


# ------------------------------------------------------------ the paper's equations


def paper_d11(table: np.ndarray, i1a: float, q2: np.ndarray, theta3: np.ndarray) -> np.ndarray:
    """Eq. (10) as printed, in the paper's θ3."""
    (i2a, _, i2t2, _, _, a2), (i3a, _, i3t2, _, _, a3) = table[0], table[1]
    (i4a, _, i4t2, m4, rho4, _), (i5a, _, i5t2, m5, rho5, _) = table[2], table[3]
    s2, c3 = np.sin(q2), np.cos(theta3)
    return (
        i1a
        + i2a
        + i3a
        + i4a
        + i5a
        + (i2t2 + i4t2 + m4 * rho4**2 + m5 * a2**2 - i2a - i4a) * s2**2
        + (i3t2 + i5t2 + m4 * a3**2 + m5 * rho5**2 - i3a - i5a) * c3**2
        + 2 * (m5 * a2 * rho5 - m4 * a3 * rho4) * s2 * c3
    )


@settings(max_examples=40)
@given(seeds)
def test_eq10_eq7_and_d23_hold_with_the_papers_theta3(seed: int) -> None:
    # The paper's θ3 is π − q3. Under it (10) and (7) hold as
    # printed, and (8)'s D23 = A S_{2-3} in θ3 is A sin(q2 + q3) in q3
    # (dθ3/dq3 = −1 flips the sign of the off-diagonal).
    arm, table, i1a = random_arm(seed)
    q, _, _ = states(seed)
    theta3 = np.pi - q[:, 2]
    d = arm.mass_matrix(q)
    scale = np.abs(d).max()
    np.testing.assert_allclose(
        d[:, 0, 0], paper_d11(table, i1a, q[:, 1], theta3), atol=1e-12 * scale
    )
    a = table[3, 3] * table[0, 5] * table[3, 4] - table[2, 3] * table[1, 5] * table[2, 4]
    np.testing.assert_allclose(d[:, 1, 2], -a * np.sin(q[:, 1] - theta3), atol=1e-12 * scale)
    np.testing.assert_allclose(d[:, 1, 2], a * np.sin(q[:, 1] + q[:, 2]), atol=1e-12 * scale)
    np.testing.assert_array_equal(d[:, 0, 1:], 0.0)
    p = paper_eq7(table, G, q[:, 1], theta3)
    np.testing.assert_allclose(arm.potential_energy(q), p, atol=1e-12 * (np.abs(p).max() + 1))


def test_d22_has_i4t1_not_the_printed_i4t2() -> None:
    # (8) prints D22 = I2t1 + I4t2 + m4 ρ4² + m5 a2² + …; link 4 turns with
    # q̇2 about its joint axis, so its moment there is I4t1.
    arm, table, _ = random_arm(11)
    assert abs(table[2, 1] - table[2, 2]) > 0.01
    m4, rho4, m5, a2 = table[2, 3], table[2, 4], table[3, 3], table[0, 5]
    d22 = arm.mass_matrix(np.zeros(3))[1, 1]
    assert d22 == pytest.approx(table[0, 1] + table[2, 1] + m4 * rho4**2 + m5 * a2**2, abs=1e-12)
    assert abs(d22 - (table[0, 1] + table[2, 2] + m4 * rho4**2 + m5 * a2**2)) > 0.01


# ------------------------------------------------------------ Table 1


def eq18(table: np.ndarray, i1a: float) -> np.ndarray:
    """Eq. (18)'s constants from a link table, transcribed."""
    ia, it1, it2 = table[:, 0], table[:, 1], table[:, 2]
    return np.array(
        [
            i1a + ia.sum(),
            it1[0] + it1[2] + ia[0] + ia[2] - it2[0] - it2[2],
            it1[1] + it1[3] + ia[1] + ia[3] - it2[1] - it2[3],
        ]
    )


def test_table1_is_the_papers_table() -> None:
    arm = table1()
    np.testing.assert_array_equal(arm.table(), ref.TABLE1)
    assert arm.I1a == TABLE1_I1A == 1.8
    assert arm.g == G


def test_table1_warns_that_links_2_3_and_4_are_not_rigid_bodies() -> None:
    # Link 4: I_a = 2.45 > I_t1 + I_t2 = 1.00. Links 2 and 3, moved
    # from O to the centre of mass: link 2's I_t2 − m ρ² = 2.62 − 2.88 < 0;
    # link 3's I_a = 0.82 > (0.61 − 0.294) + (0.75 − 0.294) = 0.772.
    with pytest.warns(NonPhysicalInertiaWarning) as record:
        ParallelDriveArm.table1()
    assert len(record) == 1
    messages = str(record[0].message).split("; ")
    assert [m[:6] for m in messages] == ["link 2", "link 3", "link 4"]
    assert "I_t2 = -0.2600 < 0" in messages[0]
    assert "I_a = 0.8200 > I_t1 + I_t2 = 0.7720" in messages[1]
    assert "I_a = 2.4500 > I_t1 + I_t2 = 1.0000" in messages[2]
    assert issubclass(NonPhysicalInertiaWarning, UserWarning)


def test_table1_is_linear_to_its_rounding() -> None:
    # Table 1 prints moments to 0.01 kg·m²; its residuals of (11), (12) are
    # 0.005 kg·m² each and of (14) 0.1 kg·m, so D is constant and diagonal
    # to 0.01 kg·m² (issue 5; D11 moves by 0.005 (s2² + c3²)) and
    # |g| <= 0.1 kg·m · g = 0.98 N·m. The 1e-12 covers rounding of the sums.
    arm = table1()
    rng = np.random.default_rng(5)
    q = rng.uniform(-np.pi, np.pi, (10_000, 3))
    d = arm.mass_matrix(q)
    off = d - np.einsum("sii->si", d)[:, :, None] * np.eye(3)
    assert np.abs(off).max() <= 0.01
    diag = np.einsum("sii->si", d)
    assert (diag.max(axis=0) - diag.min(axis=0)).max() <= 0.01 + 1e-12
    assert np.abs(arm.gravity(q)).max() <= 0.1 * G + 1e-12 < 1.0
    constants = eq18(ref.TABLE1, TABLE1_I1A)
    assert np.abs(diag - constants).max() <= 0.01 + 1e-12
    np.testing.assert_allclose(arm.linearized_inertias(), constants, rtol=0, atol=1e-12)


def test_table1_residuals() -> None:
    r = table1().design_residuals()
    assert list(r) == ["eq9", "eq11", "eq12", "eq14", "eq15"]
    assert set(r) <= set(RESIDUAL_UNITS)
    want = {"eq9": 0.0, "eq11": 0.005, "eq12": 0.005, "eq14": 0.1, "eq15": 0.0}
    for name, value in want.items():
        assert r[name] == pytest.approx(value, abs=1e-12), name


# ------------------------------------------------------------ balance


@settings(max_examples=40)
@given(seeds, st.floats(-0.4, 0.4), st.booleans())
def test_balance_removes_coupling_and_gravity(seed: int, rho: float, keep_rho4: bool) -> None:
    arm, _, _ = random_arm(seed)
    with warnings.catch_warnings():
        # Moving ρ2, ρ3 changes the moments of links 2, 3 about their centres
        # of mass, which may then break the triangle inequality: fine here.
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        b = arm.balance(rho4=rho) if keep_rho4 else arm.balance(rho5=rho)
    assert (b.rho[2] if keep_rho4 else b.rho[3]) == rho
    np.testing.assert_array_equal(b.m, arm.m)
    np.testing.assert_array_equal(b.I_a, arm.I_a)
    r = b.design_residuals()
    for name in ("eq9", "eq14", "eq15"):
        assert abs(r[name]) <= 1e-9, (name, r[name])
    q, qd, qdd = states(seed)
    assert np.abs(b.gravity(q)).max() <= 1e-9
    d = b.mass_matrix(q)
    assert np.abs(d[:, 1, 2]).max() <= 1e-9
    # The paper's formulas for ρ2, ρ3, ρ4, transcribed.
    m2, m3, m4, m5 = arm.m
    a2, a3 = arm.a[0], arm.a[1]
    rho4, rho5 = b.rho[2], b.rho[3]
    assert rho4 == pytest.approx(m5 * a2 * rho5 / (m4 * a3), abs=1e-12)
    assert b.rho[0] == pytest.approx(-(m4 * rho4 + m5 * a2) / m2, abs=1e-12)
    assert b.rho[1] == pytest.approx((m5 * rho5 - m4 * a3) / m3, abs=1e-12)


def test_balance_of_table1_keeps_its_centres_of_mass() -> None:
    arm = table1()
    with pytest.warns(NonPhysicalInertiaWarning):
        b = arm.balance()
    # ρ5 = 0 gives ρ4 = 0, ρ3 = −m4 a3/m3 = −0.14, ρ2 = −m5 a2/m2 = −0.242.
    np.testing.assert_allclose(b.rho, [-0.242, -0.14, 0.0, 0.0], atol=1e-15)
    assert abs(b.design_residuals()["eq14"]) <= 1e-12
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (1000, 3))
    assert np.abs(b.gravity(q)).max() <= 1e-9


def test_unbalanced_arm_shows_the_coupling_and_a_varying_d11() -> None:
    arm, table, i1a = random_arm(3)
    a = table[3, 3] * table[0, 5] * table[3, 4] - table[2, 3] * table[1, 5] * table[2, 4]
    assert abs(a) > 0.05
    q, _, _ = states(3, n=2000)
    d = arm.mass_matrix(q)
    np.testing.assert_allclose(d[:, 1, 2], a * np.sin(q[:, 1] + q[:, 2]), atol=1e-12)
    # D11 = const + c2 s2² + c3 c3² − 2A s2 c3 (eq. (10) in q3):
    # fit the four shapes and compare the coefficients with (11), (12), (9).
    s2, c3 = np.sin(q[:, 1]), np.cos(q[:, 2])
    basis = np.stack([np.ones_like(s2), s2**2, c3**2, s2 * c3], axis=1)
    coef, *_ = np.linalg.lstsq(basis, d[:, 0, 0], rcond=None)
    ia, it2, m, rho = table[:, 0], table[:, 2], table[:, 3], table[:, 4]
    a2, a3 = table[0, 5], table[1, 5]
    want = [
        i1a + ia.sum(),
        it2[0] + it2[2] + m[2] * rho[2] ** 2 + m[3] * a2**2 - ia[0] - ia[2],
        it2[1] + it2[3] + m[2] * a3**2 + m[3] * rho[3] ** 2 - ia[1] - ia[3],
        -2 * a,
    ]
    np.testing.assert_allclose(coef, want, atol=1e-10)
    assert np.ptp(d[:, 0, 0]) > 0.1


# ------------------------------------------------------------ inputs


def test_shapes_are_kept() -> None:
    arm, _, _ = random_arm(1)
    assert arm.mass_matrix(np.zeros(3)).shape == (3, 3)
    assert arm.mass_matrix(np.zeros((1, 3))).shape == (1, 3, 3)
    assert arm.mass_matrix(np.zeros((2, 0, 3))).shape == (2, 0, 3, 3)
    assert arm.gravity(np.zeros((4, 5, 3))).shape == (4, 5, 3)
    assert arm.potential_energy(np.zeros((1, 3))).shape == (1,)
    assert arm.potential_energy(np.zeros(3)).shape == ()
    # Broadcasting: one state against many accelerations.
    qdd = np.random.default_rng(0).normal(size=(7, 3))
    tau = arm.inverse_dynamics([0.1, 0.2, 0.3], [0.0, 1.0, 0.0], qdd)
    assert tau.shape == (7, 3)
    np.testing.assert_array_equal(
        tau[3], arm.inverse_dynamics([0.1, 0.2, 0.3], [0.0, 1.0, 0.0], qdd[3])
    )
    assert arm.coriolis(np.zeros(3), np.ones((2, 3))).shape == (2, 3, 3)


def test_layouts_and_dtypes_give_the_float64_result() -> None:
    arm, _, _ = random_arm(2)
    q = np.random.default_rng(3).uniform(-3, 3, (6, 3))
    want = arm.mass_matrix(q)
    fortran = np.asfortranarray(q)
    reversed_rows = q[::-1]
    readonly = q.copy()
    readonly.setflags(write=False)
    strided = np.repeat(q, 2, axis=1)[:, ::2]
    np.testing.assert_array_equal(arm.mass_matrix(fortran), want)
    np.testing.assert_array_equal(arm.mass_matrix(reversed_rows), want[::-1])
    np.testing.assert_array_equal(arm.mass_matrix(readonly), want)
    np.testing.assert_array_equal(arm.mass_matrix(strided), want)
    np.testing.assert_array_equal(arm.mass_matrix(q.tolist()), want)
    q32 = q.astype(np.float32)
    np.testing.assert_array_equal(arm.mass_matrix(q32), arm.mass_matrix(q32.astype(float)))
    np.testing.assert_array_equal(arm.gravity([[0, 1, 2]]), arm.gravity([[0.0, 1.0, 2.0]]))


def test_threads_do_not_change_results() -> None:
    arm, _, _ = random_arm(4)
    q, qd, qdd = states(4, n=20_000)
    one = arm.inverse_dynamics(q, qd, qdd, threads=1)
    np.testing.assert_array_equal(arm.inverse_dynamics(q, qd, qdd, threads=2), one)
    np.testing.assert_array_equal(arm.inverse_dynamics(q, qd, qdd), one)
    with pytest.raises(ValueError, match="threads"):
        arm.gravity(q, threads=0)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda arm: arm.mass_matrix(np.zeros(4)), r"q must have shape \(\.\.\., 3\), got \(4,\)"),
        (lambda arm: arm.mass_matrix(np.zeros((2, 6))), r"q must have shape"),
        (lambda arm: arm.gravity([[0.0, np.nan, 0.0]]), r"q\[0, 1\] is NaN"),
        (lambda arm: arm.potential_energy([[0, 0, 0], [0, 0, np.inf]]), r"q\[1, 2\] is inf"),
        (
            lambda arm: arm.inverse_dynamics(np.zeros((2, 3)), [[0, 0, 0], [0, -np.inf, 0]], 0.0),
            r"qd\[1, 1\] is -inf",
        ),
        (
            lambda arm: arm.inverse_dynamics(np.zeros((4, 3)), 0.0, np.full((4, 3), np.nan)),
            r"qdd\[0, 0\] is NaN",
        ),
        (lambda arm: arm.coriolis(np.zeros((2, 3)), np.zeros((3, 3))), "do not broadcast"),
        (lambda arm: arm.balance(rho5=0.1, rho4=0.1), "at most one"),
        (lambda arm: arm.balance(rho5=np.nan), "rho5 is NaN"),
    ],
)
def test_bad_joint_input_is_a_value_error(
    call: Callable[[ParallelDriveArm], object], match: str
) -> None:
    arm, _, _ = random_arm(5)
    with pytest.raises(ValueError, match=match):
        call(arm)


def test_non_numeric_input_is_a_type_error() -> None:
    arm, _, _ = random_arm(6)
    with pytest.raises(TypeError, match="q must be real"):
        arm.mass_matrix(np.zeros(3, dtype=complex))
    with pytest.raises(TypeError, match="q must be a real numeric array"):
        arm.gravity(["a", "b", "c"])
    with pytest.raises(TypeError, match="I1a must be a real number"):
        ParallelDriveArm.from_table(ref.random_table(np.random.default_rng(0), 4), I1a="1")  # type: ignore[arg-type]


def _with(column: int, row: int, value: float) -> np.ndarray:
    table = ref.random_table(np.random.default_rng(8), 4)
    table[row, column] = value
    return table


@pytest.mark.parametrize(
    ("table", "i1a", "match"),
    [
        (_with(3, 1, -15.0), 1.0, r"m: element 1 \(link 3\) is -15; a mass cannot be negative"),
        (_with(0, 2, -0.1), 1.0, r"I_a: element 2 \(link 4\) is -0.1; a principal moment"),
        (_with(1, 0, -1.0), 1.0, r"I_t1: element 0 \(link 2\)"),
        (_with(2, 3, -1.0), 1.0, r"I_t2: element 3 \(link 5\)"),
        (_with(5, 3, -0.8), 1.0, r"a: element 3 \(link 5\) is -0.8; a length"),
        (_with(4, 1, np.nan), 1.0, r"rho\[1\] is NaN; it must be finite"),
        (_with(0, 3, np.inf), 1.0, r"I_a\[3\] is inf"),
        (_with(5, 2, 0.123), 1.0, r"a4 = a2"),
        (_with(0, 0, 1.0), -1.0, r"I1a: must be >= 0 \(a moment of inertia\), got -1"),
        (_with(0, 0, 1.0), np.nan, r"I1a is NaN"),
    ],
)
def test_bad_parameters_are_value_errors_naming_field_and_link(
    table: np.ndarray, i1a: float, match: str
) -> None:
    with pytest.raises(ValueError, match=match):
        ParallelDriveArm.from_table(table, I1a=i1a)


def test_bad_parameter_shapes() -> None:
    table = ref.random_table(np.random.default_rng(9), 4)
    with pytest.raises(ValueError, match=r"m must have shape \(4,\)"):
        ParallelDriveArm(*table.T[:3], table[:3, 3], table[:, 4], table[:, 5], I1a=1.0)
    with pytest.raises(ValueError, match=r"table must have shape \(4, 6\)"):
        ParallelDriveArm.from_table(table[:, :5], I1a=1.0)
    with pytest.raises(ValueError, match="g is inf"):
        ParallelDriveArm.from_table(table, I1a=1.0, g=np.inf)


def test_balance_needs_non_zero_masses() -> None:
    table = ref.random_table(np.random.default_rng(10), 4)
    table[2, 3] = 0.0  # m4 = 0: (9) cannot fix ρ4
    arm = ParallelDriveArm.from_table(table, I1a=1.0)
    with pytest.raises(ValueError, match="m4\\*a3 is zero"):
        arm.balance(rho5=0.1)


def test_arms_are_immutable_and_exported() -> None:
    arm, _, _ = random_arm(12)
    with pytest.raises(AttributeError):
        arm.I1a = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        arm.m[0] = 1.0
    assert casing.ParallelDriveArm is ParallelDriveArm
    assert casing.parallel_drive.ParallelDriveArm is ParallelDriveArm


def test_recycled_input_buffers_never_leak_between_calls() -> None:
    # The binding reuses input buffers across calls; sizes, layouts and arms
    # change here between calls, and every result must be the fresh one.
    arm, table, i1a = random_arm(13)
    six, table6, i1a6 = random_arm(13, SixAxisArm)
    for n, dof in [(1000, 3), (10, 3), (1000, 6), (3, 3), (2000, 3), (5, 6)]:
        q, qd, qdd = states(n, n=n, dof=dof)
        model, t, i = (arm, table, i1a) if dof == 3 else (six, table6, i1a6)
        want = ref.inverse_dynamics(t, i, G, q, qd, qdd)
        scale = np.abs(want).max()
        got = model.inverse_dynamics(q, np.asfortranarray(qd), qdd[::-1][::-1])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)


def test_a_batch_too_large_to_allocate_is_a_memory_error() -> None:
    # 2**40 broadcast rows would need 26 TB of input copies: a MemoryError,
    # not an aborted interpreter.
    arm, _, _ = random_arm(14)
    huge = np.broadcast_to(np.zeros(3), (2**40, 3))
    with pytest.raises(MemoryError, match="cannot allocate an input copy"):
        arm.gravity(huge)
