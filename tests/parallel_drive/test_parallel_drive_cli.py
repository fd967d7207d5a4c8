"""``casing dynamics``: the Table 1 check and the torque plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casing.cli import main
from casing.cli.dynamics import DURATION, point_to_point, trajectory


def test_dynamics_prints_the_table1_check_and_writes_the_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "figs"
    assert main(["dynamics", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "I1a = 1.8 kg*m^2" in text
    for line in ("( 9)  +0.000000 kg*m^2", "(11)  +0.005000 kg*m^2", "(14)  +0.100000 kg*m"):
        assert line in text
    # eq. (18) from Table 1: 1.8 + 13.38, 12.30, 6.03.
    assert "eq. (18): tau = (15.1800 qdd1, 12.3000 qdd2, 6.0300 qdd3) N*m" in text
    assert "note: Table 1's link 4" in text
    png = out / "torques.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"torque plot: {png}" in text
    tracking = out / "tracking.png"
    assert tracking.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"tracking plot: {tracking}" in text
    assert "tracking along the sine trajectory" in text


def tracking_rows(text: str) -> dict[tuple[str, str], list[float]]:
    """``(arm, controller) -> [max |e| q1..q3, RMS q1..q3]`` (deg) from the table."""
    rows = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 8 and parts[1] in ("pd", "pd+ff", "computed_torque"):
            rows[parts[0], parts[1]] = [float(x) for x in parts[2:]]
        elif len(parts) == 9 and parts[2] in ("pd", "pd+ff", "computed_torque"):
            rows[" ".join(parts[:2]), parts[2]] = [float(x) for x in parts[3:]]
    return rows


def test_the_tracking_comparison_shows_the_linearised_arm(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["dynamics", "--no-plot"]) == 0
    rows = tracking_rows(capsys.readouterr().out)
    arms = ("Table 1", "realisable", "unbalanced")
    assert set(rows) == {(a, c) for a in arms for c in ("pd", "pd+ff", "computed_torque")}
    worst = {k: max(v[:3]) for k, v in rows.items()}
    # PD plus feedforward: the realisable arm tracks to RK4's truncation,
    # Table 1 (residuals up to 0.1) to hundredths of a degree, the
    # unbalanced arm by degrees; computed torque tracks every arm.
    assert worst["realisable", "pd+ff"] < 1e-6
    assert 1e-4 < worst["Table 1", "pd+ff"] < 0.05
    assert worst["unbalanced", "pd+ff"] > 1.0
    assert all(worst[a, "computed_torque"] < 1e-6 for a in arms)
    assert all(worst[a, "pd"] > 0.5 for a in arms)
    for values in rows.values():
        assert all(rms <= m for rms, m in zip(values[3:], values[:3], strict=True))


def test_trajectory_controller_and_gain_flags(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["dynamics", "--no-plot", "--trajectory", "point-to-point", "--controller", "pd"]
    assert main([*argv, "--controller", "pd", "--omega", "30", "--zeta", "0.8"]) == 0
    text = capsys.readouterr().out
    assert "point-to-point trajectory" in text and "omega = 30 rad/s, zeta = 0.8" in text
    assert {c for _, c in tracking_rows(text)} == {"pd"}


def test_quiet_and_no_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dynamics", "--quiet", "--no-plot", "--out", str(tmp_path / "x")]) == 0
    assert capsys.readouterr().out == ""
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["dynamics", "--bogus"], "unrecognized arguments: --bogus"),
        (["dynamics", "--i1a", "heavy"], "invalid float value"),
        (["dynamics", "--controller", "lqr"], "invalid choice: 'lqr'"),
        (["dynamics", "--trajectory", "circle"], "invalid choice: 'circle'"),
    ],
)
def test_bad_flags_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_bad_values_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dynamics", "--i1a", "-1", "--no-plot"]) == 2
    assert "--i1a must be a finite non-negative inertia" in capsys.readouterr().err
    assert main(["dynamics", "--i1a", "nan", "--no-plot"]) == 2
    capsys.readouterr()
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["dynamics", "--quiet", "--out", str(blocker)]) == 2
    assert "--out: cannot create" in capsys.readouterr().err
    assert main(["dynamics", "--no-plot", "--omega", "0"]) == 2
    assert "--omega must be a positive natural frequency" in capsys.readouterr().err
    assert main(["dynamics", "--no-plot", "--zeta", "-1"]) == 2
    assert "--zeta must be a non-negative damping ratio" in capsys.readouterr().err


@pytest.mark.parametrize("desired", [trajectory, point_to_point])
def test_trajectory_derivatives_are_consistent(desired) -> None:
    # q̇ and q̈ against central differences of q (step 1e-5 s: error ~1e-9),
    # away from the point-to-point trajectory's turn at DURATION / 2.
    t = np.linspace(0.0, DURATION, 50)
    h = 1e-5
    q, qd, qdd = desired(t)
    qp, qdp, _ = desired(t + h)
    qm, qdm, _ = desired(t - h)
    np.testing.assert_allclose(qd, (qp - qm) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(qdd, (qdp - qdm) / (2 * h), atol=1e-6)
    assert q.shape == (50, 3)


def test_point_to_point_rests_at_its_ends() -> None:
    t = np.array([0.0, DURATION / 2, DURATION])
    q, qd, qdd = point_to_point(t)
    np.testing.assert_allclose(q[0], q[2], atol=1e-15)
    np.testing.assert_allclose(np.degrees(q[1]), [90.0, 60.0, -30.0], atol=1e-12)
    np.testing.assert_allclose(qd, 0.0, atol=1e-15)
    np.testing.assert_allclose(qdd, 0.0, atol=1e-12)
