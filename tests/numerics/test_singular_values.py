"""The kernels' singular values (σ1 ≥ σ2 ≥ σ3 of the weighted 3×C
Jacobians) against an independent 50-digit reference (mpmath's SVD of the
same float64 matrix, read exactly): every value within 100 ε σ1 absolute
(docs/model.md), over random matrices with condition numbers 1 to 1e12,
clustered and repeated singular values, rank-deficient ones and the range of
magnitudes the SVD scales (2^±1000); bitwise the same in any order and
batch size; and the grid's GCI, worst isotropy and index of the default
workspace as before the Gram values (to 1e-13 relative)."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import casing
from casing import _casing

EPS = np.finfo(np.float64).eps
BOUND = 100.0  # in units of ε σ1


def reference(a: np.ndarray) -> np.ndarray:
    """σ of the float64 matrix `a` (3×C), descending, to 50 digits."""
    with mpmath.workdps(50):
        m = mpmath.matrix([[mpmath.mpf(float(x)) for x in row] for row in a])
        s = mpmath.svd_r(m, compute_uv=False)
        return np.array(sorted((float(x) for x in s), reverse=True))


def orthogonal(n: int, rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((n, n)))
    return q * np.sign(np.diag(r))


def with_values(s: np.ndarray, c: int, rng: np.random.Generator) -> np.ndarray:
    return (orthogonal(3, rng) * s) @ orthogonal(c, rng)[:3]


def spectra(rng: np.random.Generator) -> list[tuple[float, float, float]]:
    fixed = [
        (1.0, 1.0, 1.0),
        (1.0, 1.0, 0.0),
        (1.0, 0.0, 0.0),
        (1.0, 1.0, 1e-12),
        (1.0, 1e-8, 1e-8),
        (1.0, 1 - 1e-9, 1 - 2e-9),
        (1.0, 1 - 1e-15, 0.3),
        (1.0, 0.3, 0.3 * (1 - 1e-14)),
        (1.0, 0.26, 0.0),
        (1.0, 0.24, 0.1),
    ]
    graded = []
    for kappa in np.logspace(0, 12, 40):
        s2 = rng.uniform(1 / kappa, 1.0)
        graded.append((1.0, s2, 1 / kappa))
        s2 = 1 / rng.uniform(1.0, 5.0)
        graded.append((1.0, s2, s2 * rng.uniform(0.5, 1.0) / kappa))
    return fixed + graded


@pytest.mark.parametrize("c", [3, 4, 5, 6])
def test_every_singular_value_within_100_eps_sigma1(c):
    rng = np.random.default_rng(100 + c)
    mats = np.array([with_values(np.array(s), c, rng) for s in spectra(rng)])
    # Magnitudes: as built, and scaled by powers of two across the range
    # where the SVD scales first (exact, so the reference is the scaled one).
    got = _casing.svd3_values(mats)
    assert got.shape == (len(mats), 3)
    worst = 0.0
    for a, s in zip(mats, got, strict=True):
        want = reference(a)
        err = np.abs(s - want) / (EPS * want[0])
        assert err.max() <= BOUND, (a, s, want)
        worst = max(worst, err.max())
        assert s[0] >= s[1] >= s[2] >= 0.0
    for k in (-1000, -300, 300, 1000):
        scaled = _casing.svd3_values(np.ldexp(mats, k))
        np.testing.assert_array_equal(scaled, np.ldexp(got, k))
    assert worst < 30.0  # the bound is far from what is reached


def test_batches_give_the_same_bits_in_any_order_and_size():
    rng = np.random.default_rng(5)
    mats = np.array([with_values(np.array(s), 4, rng) for s in spectra(rng)])
    whole = _casing.svd3_values(mats)
    order = rng.permutation(len(mats))
    np.testing.assert_array_equal(_casing.svd3_values(mats[order]), whole[order])
    for size in (1, 3, 5):
        parts = [_casing.svd3_values(mats[i : i + size]) for i in range(0, len(mats), size)]
        np.testing.assert_array_equal(np.concatenate(parts), whole)
    # NaN stays NaN; a zero matrix zero; shapes are checked.
    odd = _casing.svd3_values(np.stack([np.full((3, 4), np.nan), np.zeros((3, 4))]))
    assert np.isnan(odd[0]).all() and (odd[1] == 0).all()
    for bad in (np.zeros((2, 4)), np.zeros((2, 3, 2)), np.zeros((1, 4, 4)), np.zeros((1, 3, 7))):
        with pytest.raises(ValueError, match="matrices must have shape"):
            _casing.svd3_values(bad)


def test_the_measures_are_the_singular_values_of_the_weighted_jacobians():
    """The grid's singular values at random poses are within the bound of
    the reference SVD of the weighted Jacobian `J W` (`W = diag(w)`,
    formed here from `casing.jacobians`, whose J_T, J_R already hold L), so
    to a few ε per entry)."""
    geo = casing.Geometry.default()
    rng = np.random.default_rng(3)
    poses = np.column_stack([rng.uniform(0.6, 1.0, 40), rng.uniform(-0.17, 0.17, (40, 3))])
    m = casing.manipulability(geo, poses)
    jac = casing.jacobians(geo, poses)
    w = np.broadcast_to(np.asarray(geo.max_rate), (len(poses), 4))
    for part, name in (("trans", "J_T"), ("rot", "J_R")):
        got = getattr(m, part).singular_values
        for i in range(len(poses)):
            want = reference(getattr(jac, name)[i] * w[i])
            assert np.abs(got[i] - want).max() <= BOUND * EPS * want[0]


# The default workspace's reductions as computed by the Jacobi SVD alone
# (the build before the Gram values), and the mean of the index M.
BEFORE = {
    "trans.gci": 0.5474751668643398,
    "trans.worst_isotropy": 0.3954012556967714,
    "trans.mean_index": 0.2770644213570159,
    "rot.gci": 0.6719432278645535,
    "rot.worst_isotropy": 0.3331908683639932,
    "rot.mean_index": 0.16260562379615107,
}


def test_default_workspace_reductions_are_unchanged():
    g = casing.manipulability_grid(casing.Geometry.default())
    s = g.summary()
    for name, want in BEFORE.items():
        assert s[name] == pytest.approx(want, rel=1e-13, abs=0), name
