"""Numbers the README states, computed."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import numpy as np

import casing
from casing.design import Family, design_sweep
from casing.parallel_drive import ParallelDriveArm

README = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")


def test_readme_gives_the_geometry_file_format():
    block = re.search(r"```toml\n(.*?)```", README, re.S)
    assert block is not None
    doc = tomllib.loads(block.group(1))
    assert set(doc["actuator"][0]) == {"name", "base", "platform", "stroke", "max_rate"}
    assert set(doc["l5"]) == {"anchor", "direction", "stroke", "max_rate"}
    # the keys are the ones the reader takes: the default geometry's file has them
    written = tomllib.loads(casing.Geometry.default().to_toml())
    assert set(written["actuator"][0]) == set(doc["actuator"][0])
    assert set(written["l5"]) == set(doc["l5"])


def test_readme_says_what_realisable_changes(recwarn):
    table1, real = ParallelDriveArm.table1(), ParallelDriveArm.realisable()
    np.testing.assert_array_equal(real.m, table1.m)
    np.testing.assert_array_equal(real.a, table1.a)
    d1, d2 = table1.mass_matrix(np.zeros(3)), real.mass_matrix(np.zeros(3))
    assert f"`D22` is {d2[1, 1]:.3f} kg·m² against Table 1's {d1[1, 1]:.3f}" in README
    assert f"from {table1.I_t1[0]:.2f} to {real.I_t1[0]:.2f} kg·m²" in README


def test_trans_min_sigma3_of_the_readme_study_is_the_level_pose_at_the_lowest_z():
    geo = casing.Geometry.default()
    x = np.linspace(1.3, 1.8, 6)
    sweep = design_sweep(Family(geo, ["E.x", "E.z"]), np.c_[x, np.full(6, 0.3)])
    s3 = sweep["trans.min_sigma3"]
    np.testing.assert_allclose(s3, s3[0], rtol=1e-13)
    assert f"({s3[0]:.3g} m/s, to the last few bits)" in README
    level = casing.manipulability(geo, [casing.default_axes()["z"][0], 0.0, 0.0, 0.0])
    np.testing.assert_allclose(level.trans.singular_values[2], s3, rtol=1e-13)
