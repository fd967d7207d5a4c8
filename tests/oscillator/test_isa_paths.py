"""Every instruction-set path this CPU has (forced with CASING_ISA) gives
bitwise the same grid, measures, forward kinematics and best l5, and the
same singular values of arbitrary 3×6 matrices."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

SCRIPT = r"""
import sys
import numpy as np
import casing

geo = casing.Geometry.default()
rng = np.random.default_rng(7)
poses = np.column_stack([
    rng.uniform(0.6, 1.0, 203), rng.uniform(-0.15, 0.15, (203, 3))
])
g = casing.manipulability_grid(
    geo, z=np.linspace(0.6, 1.0, 3), roll=np.linspace(-0.2, 0.2, 5),
    pitch=np.linspace(-0.2, 0.2, 7), yaw=np.linspace(-0.3, 0.3, 6), threads=2,
)
m = casing.manipulability(geo, poses)
m5 = casing.manipulability(geo, poses, inputs="with-l5")
fk = casing.forward_kinematics(geo, casing.inverse_kinematics(geo, poses))
# The SVD alone on rows graded at random: Gram and Jacobi lanes mixed.
mats = rng.standard_normal((203, 3, 6)) * 10.0 ** -rng.integers(0, 3, (203, 3, 1))
svd = casing._casing.svd3_values(mats)
out = [g.trans.isotropy, g.rot.volume, g.trans.singular_values, m.trans.singular_values,
       m.rot.isotropy, m5.rot.singular_values, m5.trans.volume, fk.poses, svd]
np.save(sys.argv[1], np.concatenate([np.ravel(a) for a in out]))
"""


def run(isa: str, path: str) -> np.ndarray:
    env = {**os.environ, "CASING_ISA": isa}
    subprocess.run([sys.executable, "-c", SCRIPT, path], env=env, check=True)
    return np.load(path)


def test_every_path_gives_the_same_bits(tmp_path):
    paths = ("avx512", "avx2", "portable")
    results = {isa: run(isa, str(tmp_path / f"{isa}.npy")) for isa in paths}
    want = results["portable"].view(np.uint64)
    assert np.isfinite(results["portable"]).mean() > 0.9
    for isa, got in results.items():
        np.testing.assert_array_equal(got.view(np.uint64), want, err_msg=isa)


@pytest.mark.parametrize("value", ["bogus", ""])
def test_unknown_values_fall_back_to_the_detected_path(tmp_path, value):
    got = run(value, str(tmp_path / "x.npy"))
    want = run("portable", str(tmp_path / "p.npy"))
    np.testing.assert_array_equal(got.view(np.uint64), want.view(np.uint64))


def isa_of(value: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "CASING_ISA": value}
    code = "import casing; print(casing.ISA)"
    return subprocess.run(
        [sys.executable, "-W", "always", "-c", code],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )


def test_the_forced_path_is_reported_and_a_bad_value_warns():
    detected = isa_of("").stdout.strip()
    assert detected in ("avx512", "avx2", "portable")
    forced = isa_of("portable")
    assert forced.stdout.strip() == "portable" and "CASING_ISA" not in forced.stderr
    bad = isa_of("avx-512")
    assert bad.stdout.strip() == detected
    assert "RuntimeWarning: CASING_ISA='avx-512' is not a path this CPU runs" in bad.stderr
