"""MemoryError messages give sizes in GB (MB, bytes for small ones) and say
which arguments or flags make the work smaller."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing._memory import format_size as format_gb

GEO = casing.Geometry.default()


def test_format_gb():
    assert format_gb(24_268_664_832) == "24.27 GB"
    assert format_gb(150_000_000) == "0.15 GB"
    assert format_gb(2_500_000) == "2.5 MB"
    assert format_gb(100) == "100 bytes"


def test_a_grid_too_large_for_max_bytes_says_gb_and_what_to_reduce():
    axis = np.linspace(-0.1, 0.1, 1000)
    with pytest.raises(MemoryError) as info:
        # 9 x 1000 x 1000 x 31 poses: hundreds of GB, refused before allocating
        casing.manipulability_grid(GEO, roll=axis, pitch=axis, max_bytes=10**9)
    msg = str(info.value)
    assert " GB of output" in msg and "limit of 1.00 GB" in msg
    assert "fields=" in msg and "max_bytes" in msg
    assert not any(len(w) > 9 and w.isdigit() for w in msg.replace("(", " ").split())


def test_a_small_limit_is_given_in_bytes():
    with pytest.raises(MemoryError, match="limit of 100 bytes"):
        casing.manipulability_grid(GEO, z=0.8, max_bytes=100)
