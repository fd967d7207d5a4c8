"""Every result object has a short repr and a Jupyter ``_repr_html_``."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.parallel_drive import ParallelDriveArm, design_arm

GEO = casing.Geometry.default()
POSES = np.array([[0.8, 0.0, 0.0, 0.0], [0.7, 0.05, -0.02, 0.1]])


def results() -> dict[str, object]:
    arm = ParallelDriveArm.realisable()
    t = np.linspace(0.0, 0.1, 11)
    q = np.zeros((11, 3))
    return {
        "grid": casing.manipulability_grid(GEO),
        "grid5": casing.manipulability_grid(GEO, l5=np.linspace(0.2, 0.4, 3), z=0.8),
        "manipulability": casing.manipulability(GEO, POSES),
        "jacobians": casing.jacobians(GEO, POSES),
        "ellipsoid": casing.ellipsoid(GEO, POSES[0]),
        "forward": casing.forward_kinematics(GEO, casing.inverse_kinematics(GEO, POSES)),
        "best_l5": casing.best_l5(GEO, POSES),
        "forward_dynamics": arm.forward_dynamics(q[:2], q[:2], q[:2]),
        "simulation": arm.simulate(t, q, q, q, kp=100.0, kd=20.0, dt=0.01),
        "design": design_arm(arm),
    }


@pytest.fixture(scope="module")
def every_result() -> dict[str, object]:
    return results()


@pytest.mark.parametrize(
    "name",
    [
        "grid",
        "grid5",
        "manipulability",
        "jacobians",
        "ellipsoid",
        "forward",
        "best_l5",
        "forward_dynamics",
        "simulation",
        "design",
    ],
)
def test_repr_is_short_and_names_the_class(every_result, name):
    obj = every_result[name]
    text = repr(obj)
    assert len(text) < 2500, (name, len(text))
    assert type(obj).__name__ in text
    html = obj._repr_html_()
    assert html.startswith("<div>") and "<table>" in html
    assert type(obj).__name__ in html


def test_grid_repr_shows_shape_fields_ranges_and_geometry(every_result):
    grid = every_result["grid"]
    text = repr(grid)
    assert "(9, 21, 21, 31)" in text
    assert f"{9 * 21 * 21 * 31:,} poses" in text
    assert "default (with l5)" in text
    assert "constraint='exact'" in text
    # nested part fields, with their range
    lo = np.nanmin(grid.trans.index)
    hi = np.nanmax(grid.trans.index)
    line = next(x for x in text.splitlines() if x.strip().startswith("trans.index "))
    assert f"[{lo:.4g}, {hi:.4g}]" in line
    assert f"{np.count_nonzero(np.isnan(grid.trans.index))} non-finite" in line
    reach = next(x for x in text.splitlines() if x.strip().startswith("reachable "))
    assert f"{np.count_nonzero(grid.reachable)} of {grid.reachable.size} set" in reach
    # a field not asked for is not listed
    small = casing.manipulability_grid(GEO, z=0.8, fields=["trans.index"])
    assert "rot." not in repr(small) and "lengths" not in repr(small)


def test_html_escapes(every_result):
    html = every_result["grid"]._repr_html_()
    assert "constraint=&#x27;exact&#x27;" in html


def test_geometry_html():
    html = GEO._repr_html_()
    assert html.count("<tr>") == 6  # header, l1..l4, l5
    assert "l5" in html


def test_report_repr_is_short(tmp_path):
    from casing.report import Workspace, parse_axis, write_report

    ws = Workspace(z=parse_axis("0.8", "m"), roll=parse_axis("-5:5:3", "deg"),
                   pitch=parse_axis("0", "deg"), yaw=parse_axis("0", "deg"))  # fmt: skip
    report = write_report(tmp_path / "r", workspace=ws)
    text = repr(report)
    assert text.startswith("<Report>") and len(text) < 1500
    assert "ManipulabilityGrid (1, 3, 1, 1) (3 poses)" in text
