"""``casing --version``, bare ``casing``, ``casing info --pose`` and no ``-0.``."""

from __future__ import annotations

import re

import numpy as np
import pytest

import casing
from casing.cli import main


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"casing {casing.__version__}"


def test_bare_casing_prints_help(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: casing")
    for command in ("info", "report", "dynamics"):
        assert command in out


def test_no_command_after_other_words_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--"])
    assert exc.value.code == 2
    assert "required: COMMAND" in capsys.readouterr().err


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+\.\d*(?:e[-+]?\d+)?", text)]


def test_info_pose_matches_the_library(capsys):
    assert main(["info", "--pose", "0.75,2,-3,5"]) == 0
    out = capsys.readouterr().out
    pose = np.array([0.75, *np.deg2rad([2.0, -3.0, 5.0])])
    geo = casing.Geometry.default()
    lengths = casing.inverse_kinematics(geo, pose)
    jv = casing.jacobians(geo, pose).J_v
    line = next(x for x in out.splitlines() if x.startswith("actuator lengths"))
    np.testing.assert_allclose(numbers(line.split(":")[1]), lengths, atol=1e-6)
    matrix = out.split("ωz]):")[1]
    np.testing.assert_allclose(np.reshape(numbers(matrix), (4, 4)), jv, atol=1e-6)
    assert "(2.0, -3.0, 5.0) deg" in out


def test_info_prints_no_negative_zero(capsys):
    # the neutral pose's J_v has entries that are -0.0 or tiny negatives
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert not re.search(r"-0\.0*(?=[\s\],)]|$)", out), out


@pytest.mark.parametrize(
    ("pose", "needle"),
    [
        ("1,2,3", "4 numbers"),
        ("a,0,0,0", "4 numbers"),
        ("nan,0,0,0", "finite"),
        ("0.8,100,0,0", "90"),
    ],
)
def test_info_bad_pose_is_a_usage_error(capsys, pose, needle):
    assert main(["info", "--pose", pose]) == 2
    err = capsys.readouterr().err
    assert err.startswith("casing info: error: --pose:")
    assert needle in err
