"""``casing dynamics``: the Table 1 check and the torque plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casing.cli import main
from casing.cli.dynamics import DURATION, trajectory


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


def test_quiet_and_no_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dynamics", "--quiet", "--no-plot", "--out", str(tmp_path / "x")]) == 0
    assert capsys.readouterr().out == ""
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["dynamics", "--bogus"], "unrecognized arguments: --bogus"),
        (["dynamics", "--i1a", "heavy"], "invalid float value"),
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


def test_trajectory_derivatives_are_consistent() -> None:
    # q̇ and q̈ against central differences of q (step 1e-5 s: error ~1e-9).
    t = np.linspace(0.0, DURATION, 50)
    h = 1e-5
    q, qd, qdd = trajectory(t)
    qp, qdp, _ = trajectory(t + h)
    qm, qdm, _ = trajectory(t - h)
    np.testing.assert_allclose(qd, (qp - qm) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(qdd, (qdp - qdm) / (2 * h), atol=1e-6)
    assert q.shape == (50, 3)
