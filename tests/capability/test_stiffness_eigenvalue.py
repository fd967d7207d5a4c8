"""The smallest stiffness per part, ``1 / λ_max`` of its compliance block,
against ``numpy.linalg.eigvalsh`` over random, clustered, rank-deficient
and scaled blocks (the native kernel: order 1 the entry, order 2 a closed
form, order 3 cyclic Jacobi; within 20 ε λ_max)."""

from __future__ import annotations

import numpy as np
import pytest

from casing import _casing

EPS = np.finfo(float).eps


def blocks(seed: int, n: int) -> np.ndarray:
    """``(n, 3, 3)`` factors ``J`` with ``J Jᵀ = Q diag(λ) Qᵀ``: random,
    clustered, rank-deficient spectra, at scales from 1e-150 to 1e150."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, 3, 3))
    for i in range(n):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        r = rng.uniform(size=3)
        lam = [
            r,
            [1.0, 1.0 + 1e-12 * r[0], r[1]],
            [1.0, 1.0, 1.0],
            [r[0], 0.0, 0.0],
            [1e-9 * r[0], 1.0, 1e-9 * r[1]],
            [1.0, 1.0 - 1e-8 * r[0], 1.0 - 2e-8 * r[1]],
        ][i % 6]
        scale = [1.0, 1e-9, 1e-150, 1e150, 3e-5][i // 6 % 5]
        out[i] = q * np.sqrt(np.asarray(lam) * scale)
    return out


@pytest.mark.parametrize("part", [[0], [1, 2], [0, 1, 2]])
def test_smallest_stiffness_is_one_over_the_largest_eigenvalue(part):
    j = blocks(3, 300)
    got = _casing.task_stiffness(j, np.ones(3), [part])["smallest"][:, 0]
    c = j @ np.swapaxes(j, 1, 2)
    want = np.linalg.eigvalsh(c[:, part][:, :, part]).max(axis=1)
    assert np.all(np.abs(1.0 / got - want) <= 20 * EPS * want)
