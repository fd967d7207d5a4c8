"""``casing dynamics``'s figures say what they show: the trajectory's
constants in the torque plot's title; curves that coincide are said so."""

from __future__ import annotations

import numpy as np
import pytest

from casing.parallel_drive import ParallelDriveArm
from casing.parallel_drive.motion import Simulation

pytest.importorskip("matplotlib")


def test_torque_title_gives_c_a_and_omega(recwarn):
    from casing.cli.dynamics import torques_figure

    arm = ParallelDriveArm.realisable()
    fig = torques_figure(arm, arm)
    title = fig.axes[0].get_title()
    assert "c = (0, 20, 10)°" in title and "A = (90, 40, 50)°" in title
    assert "ω = (3.14, 3.14, 6.28) rad/s" in title


def fake(error: np.ndarray, controller: str) -> Simulation:
    t = np.linspace(0.0, 1.0, len(error))
    z = np.zeros_like(error)
    return Simulation(t, z, z, z, error, z.astype(bool), np.array(False), controller, 0.01)


def test_coinciding_tracking_curves_are_annotated():
    from casing.cli.dynamics import tracking_figure

    base = 1e-3 * np.outer(np.linspace(1, 2, 11), [1.0, 2.0, 3.0])
    runs = {}
    for k, arm in enumerate(("Table 1", "realisable", "unbalanced")):
        runs[arm, "pd"] = fake(base * (1 + 10 * k), "pd")
        runs[arm, "computed-torque"] = fake(base * (1 + 1e-6 * k), "computed-torque")
    fig = tracking_figure(runs, ["pd", "computed-torque"], "sine")
    texts = {col: [t.get_text() for t in fig.axes[col].texts] for col in range(len(fig.axes))}
    # axes are row-major (3 rows x 2 columns): column 1 is computed torque
    said = [t for col, ts in texts.items() if col % 2 == 1 for t in ts]
    assert said and all("coincide" in t for t in said)
    assert not [t for col, ts in texts.items() if col % 2 == 0 for t in ts]
    styles = {line.get_linestyle() for line in fig.axes[1].get_lines()}
    assert len(styles) == 3  # one line style per arm, so that overlaps show
