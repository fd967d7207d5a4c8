"""Extreme accepted magnitudes (docs/model.md, "Range of magnitudes"): results
are the scaled results, and lengths beyond the range are a ValueError naming
the argument."""

from __future__ import annotations

import numpy as np
import pytest

import casing

GEO = casing.Geometry.default()
POSES = np.array([[0.8, 0.0, 0.0, 0.0], [0.75, 0.04, -0.06, 0.2], [0.9, -0.1, 0.08, -0.5]])


def with_rates(factor: float) -> casing.Geometry:
    return casing.Geometry(GEO.base, GEO.platform, GEO.stroke, np.asarray(GEO.max_rate) * factor)


@pytest.mark.parametrize("k", [-1000, -300, 300, 1000])
def test_rates_scaled_by_powers_of_two_scale_sigma_exactly(k):
    f = 2.0**k
    a = casing.manipulability(with_rates(1.0), POSES)
    b = casing.manipulability(with_rates(f), POSES)
    for x, y in [(a.trans, b.trans), (a.rot, b.rot)]:
        np.testing.assert_array_equal(x.isotropy, y.isotropy)
        np.testing.assert_array_equal(x.singular_values * f, y.singular_values)
        assert np.all(y.singular_values > 0) and np.all(np.isfinite(y.singular_values))


@pytest.mark.parametrize("k", [-170, 100, 300])
def test_rates_scaled_by_powers_of_ten_keep_the_isotropy(k):
    a = casing.manipulability(with_rates(1.0), POSES)
    b = casing.manipulability(with_rates(10.0**k), POSES)
    for x, y in [(a.trans, b.trans), (a.rot, b.rot)]:
        np.testing.assert_allclose(y.isotropy, x.isotropy, rtol=1e-14)
        np.testing.assert_allclose(y.singular_values, x.singular_values * 10.0**k, rtol=1e-14)
    grid = casing.manipulability_grid(
        with_rates(10.0**k), z=[0.8], roll=[0.0, 0.05], pitch=[0.0], yaw=[0.1]
    )
    ref = casing.manipulability_grid(
        with_rates(1.0), z=[0.8], roll=[0.0, 0.05], pitch=[0.0], yaw=[0.1]
    )
    np.testing.assert_allclose(grid.trans.isotropy, ref.trans.isotropy, rtol=1e-14)


@pytest.mark.filterwarnings("ignore::casing.UnitWarning")  # lengths of 1e30 m
def test_lengths_beyond_the_range_name_the_argument():
    with pytest.raises(ValueError, match=r"poses\[1, 0\] is 1e200 m"):
        casing.inverse_kinematics(GEO, [[0.8, 0, 0, 0], [1e200, 0, 0, 0]])
    with pytest.raises(ValueError, match="poses"):
        casing.manipulability(GEO, [[-1e31, 0, 0, 0]])
    with pytest.raises(ValueError, match="base"):
        casing.Geometry(np.asarray(GEO.base) * 1e40, GEO.platform, GEO.stroke, GEO.max_rate)
    lengths = casing.inverse_kinematics(GEO, [[1e30, 0, 0, 0]])
    assert np.all(np.isfinite(lengths))
