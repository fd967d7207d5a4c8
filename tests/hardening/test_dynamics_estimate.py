"""``casing dynamics``'s memory estimate (``cli.size.check_dynamics``) at
exactly its documented parts, written out (found by mutation testing,
docs/testing.md; tests/hardening/test_study_sizes.py runs the command just
inside and outside the limit it gives)."""

from __future__ import annotations

from casing.cli.size import DYNAMICS_BYTES, check_dynamics


def test_the_dynamics_estimate_is_its_parts():
    runs, samples, joints, poses = 3, 2001, 3, 1000
    one = 8 * samples * joints  # one float64 array (samples, joints)
    # each run's result: angles, rates, torques, errors (float64) and the
    # saturation flags (one byte); the three desired trajectories
    trajectories = runs * (4 * one + one // 8) + 3 * one
    # simulate's: the three desired arrays copied first (none is given
    # C-contiguous here), then its own 3 + 3 + 1 + 1/8 + 3/8 arrays
    # (SIMULATE_COPIES)
    simulation = 3 * one + int(7.5 * one)
    want = trajectories + simulation + poses * 448
    assert DYNAMICS_BYTES["check pose"] == 448
    got = check_dynamics(
        runs=runs, samples=samples, joints=joints, check_poses=poses, plot=False, controllers=1
    )
    assert got == want
    with_figures = check_dynamics(
        runs=runs, samples=samples, joints=joints, check_poses=poses, plot=True, controllers=1
    )
    assert with_figures == want + (32 << 20)
