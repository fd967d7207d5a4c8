"""Machine files: every kind through ``casing.load`` and
``Mechanism.from_toml``, today's oscillator files unchanged, errors naming
the key; and the casing oscillator as a mechanism giving the Geometry's
numbers."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing.mechanism import Guide

HEXAPOD = """
kind = "stewart"
{legs}
"""

RPS3 = """
kind = "rps3"
[[leg]]
base = [0.6, 0.0, 0.0]
platform = [0.35, 0.0, 0.0]
axis = [0.0, 1.0, 0.0]
stroke = [0.4, 1.4]
max_rate = 0.1
[[leg]]
base = [-0.3, 0.5196152422706632, 0.0]
platform = [-0.175, 0.30310889132455354, 0.0]
axis = [-0.8660254037844386, -0.5, 0.0]
stroke = [0.4, 1.4]
max_rate = 0.1
[[leg]]
base = [-0.3, -0.5196152422706632, 0.0]
platform = [-0.175, -0.30310889132455354, 0.0]
axis = [0.8660254037844386, -0.5, 0.0]
stroke = [0.4, 1.4]
max_rate = 0.1
"""


def hexapod_text(m: casing.Mechanism) -> str:
    legs = []
    for b, p, s, w in zip(m.base, m.platform, m.stroke, m.max_rate, strict=True):
        legs.append(
            f"[[leg]]\nbase = {b.tolist()}\nplatform = {p.tolist()}\n"
            f"stroke = {s.tolist()}\nmax_rate = {w}\n"
        )
    return HEXAPOD.format(legs="\n".join(legs))


def oscillator_mechanism(geo: casing.Geometry) -> casing.Mechanism:
    guides = []
    if geo.l5 is not None:
        j = geo.l5
        guides.append(
            Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
        )
    return casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=guides
    )


def test_every_kind_reads_from_a_file(tmp_path):
    hexapod = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
    (tmp_path / "hex.toml").write_text(hexapod_text(hexapod))
    assert casing.load(tmp_path / "hex.toml") == hexapod
    (tmp_path / "tri.toml").write_text(RPS3)
    tri = casing.load(tmp_path / "tri.toml")
    assert tri == casing.Mechanism.from_toml(RPS3)
    pose = [0.8, 0.1, -0.1]
    np.testing.assert_allclose(
        casing.platform_pose(tri, pose),
        casing.platform_pose(
            casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1), pose
        ),
        atol=1e-14,
    )
    assert "rps3" in repr(tri) and "z [m]" in repr(tri)


def test_todays_oscillator_files_read_as_a_geometry(tmp_path):
    geo = casing.Geometry.default()
    path = tmp_path / "osc.toml"
    geo.to_file(path)
    assert casing.load(path) == geo
    path.write_text('kind = "casing-oscillator"\n' + path.read_text())
    assert casing.load(path) == geo


def test_an_oscillator_of_legs_and_a_guide_is_the_geometry(tmp_path):
    text = """
kind = "casing-oscillator"
[[leg]]
base = [0.0, 0.0, 0.0]
platform = [0.9, 0.6, 0.0]
stroke = [0.65, 1.45]
max_rate = 0.1
[[leg]]
base = [0.0, 1.1, 0.0]
platform = [0.0, 1.1, 0.0]
stroke = [0.45, 1.15]
max_rate = 0.1
[[leg]]
base = [0.0, -1.1, 0.0]
platform = [0.0, -1.1, 0.0]
stroke = [0.45, 1.15]
max_rate = 0.1
[[leg]]
base = [0.0, 0.0, 0.0]
platform = [0.9, -0.6, 0.0]
stroke = [0.65, 1.45]
max_rate = 0.1
[[guide]]
anchor = [1.5, 0.0, 0.0]
direction = [0.0, 0.0, 1.0]
stroke = [0.15, 0.45]
max_rate = 0.05
legs = [1, 4]
"""
    (tmp_path / "m.toml").write_text(text)
    m = casing.load(tmp_path / "m.toml")
    assert isinstance(m, casing.Mechanism) and m.kind == "casing-oscillator"
    # The guide sets the base joints of legs 1 and 4 (their own are unused).
    geo = casing.Geometry.default()
    poses = [[0.8, 0.05, -0.1, 0.2], [0.7, 0.0, 0.1, 0.0]]
    np.testing.assert_array_equal(
        casing.inverse_kinematics(m, poses), casing.inverse_kinematics(geo, poses)
    )
    np.testing.assert_array_equal(
        casing.manipulability(m, poses).rot.volume, casing.manipulability(geo, poses).rot.volume
    )


@pytest.mark.parametrize("geo", [casing.Geometry.default(), casing.Geometry.default().without_l5()])
@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_the_casing_oscillator_as_a_mechanism_gives_the_geometrys_numbers(geo, constraint):
    """Same operations in the same order: equal values (bits up to the sign
    of a zero), every ISA path's own kernels."""
    m = oscillator_mechanism(geo)
    poses = np.array([[0.8, 0.0, 0.0, 0.0], [0.7, 0.1, -0.12, 0.2], [0.95, -0.15, 0.1, -0.25]])
    a, b = (
        casing.manipulability(geo, poses, constraint),
        casing.manipulability(m, poses, constraint),
    )
    for part in ("trans", "rot"):
        for f in ("singular_values", "volume", "isotropy"):
            np.testing.assert_array_equal(
                getattr(getattr(a, part), f), getattr(getattr(b, part), f)
            )
    np.testing.assert_array_equal(a.reachable, b.reachable)
    ja, jb = casing.jacobians(geo, poses, constraint), casing.jacobians(m, poses, constraint)
    for f in ("J_b", "G", "J_omega", "J_v", "J_T", "J_R", "lengths", "rcond"):
        np.testing.assert_array_equal(getattr(ja, f), getattr(jb, f), err_msg=f)
    np.testing.assert_array_equal(
        casing.inverse_kinematics(geo, poses), casing.inverse_kinematics(m, poses)
    )
    if geo.l5 is not None:
        a5 = casing.manipulability(geo, poses, constraint, inputs="with-l5")
        b5 = casing.manipulability(m, poses, constraint, inputs="with-l5")
        np.testing.assert_array_equal(a5.rot.volume, b5.rot.volume)
        jb5 = casing.jacobians(m, poses, constraint, inputs="with-guides")
        np.testing.assert_array_equal(ja.J_v5, jb5.J_v)
    g = casing.manipulability_grid(geo, z=[0.7, 0.9], roll=0.05, pitch=[-0.1, 0.1], yaw=0.0)
    h = casing.manipulability_grid(m, z=[0.7, 0.9], roll=0.05, pitch=[-0.1, 0.1], yaw=0.0)
    np.testing.assert_array_equal(g.trans.index, h.trans.index)
    np.testing.assert_array_equal(g.rot.volume_norm, h.rot.volume_norm)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('kind = "hexapod"\n', "kind: expected one of"),
        ('kind = "rps3"\n', "leg: a rps3 machine has 3"),
        (RPS3.replace("axis = [0.0, 1.0, 0.0]\n", ""), r"leg\[0\].axis: missing"),
        (
            RPS3.replace("max_rate = 0.1", 'max_rate = "fast"', 1),
            r"leg\[0\].max_rate: expected a number",
        ),
        (RPS3.replace("stroke = [0.4, 1.4]", "stroke = [1.4, 0.4]", 1), r"leg.stroke\[0\]"),
        ("colour = 1\n" + RPS3, "unknown key 'colour'"),
        (RPS3.replace("axis =", "spin = 1\naxis =", 1), r"leg\[0\].spin: unknown key"),
        (
            RPS3
            + "[[guide]]\nanchor=[0,0,0]\ndirection=[0,0,1]\nstroke=[0,1]\nmax_rate=1\nlegs=[4]\n",
            r"guide\[0\].legs: leg numbers run from 1 to 3",
        ),
        (RPS3 + "[[guide]]\nanchor=[0,0,0]\n", r"guide\[0\].direction: missing"),
        ("kind = [", "not valid TOML"),
    ],
)
def test_bad_files_name_the_key(text, message):
    with pytest.raises(ValueError, match=message):
        casing.Mechanism.from_toml(text, source="f.toml")


def test_from_toml_needs_text():
    with pytest.raises(TypeError, match="text must be a str"):
        casing.Mechanism.from_toml(b"kind = 'rps3'")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path must be"):
        casing.load(3)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "machine",
    [
        casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1),
        casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=[0.1, 0.2, 0.3]),
        casing.Mechanism(
            "casing-oscillator",
            casing.Geometry.default().base,
            casing.Geometry.default().platform,
            casing.Geometry.default().stroke,
            casing.Geometry.default().max_rate,
            guides=[Guide((1.5, 0.0, 0.0), (0.0, 0.0, 1.0), (0.15, 0.45), 0.05, (0, 3), 0.2)],
            names=["a", 'b "q"', "c\\d", "é\n"],
        ),
    ],
)
def test_to_toml_reads_back_equal(machine, tmp_path):
    text = machine.to_toml()
    back = casing.Mechanism.from_toml(text)
    assert back == machine and back.names == machine.names
    (tmp_path / "m.toml").write_text(text, encoding="utf-8")
    assert casing.load(tmp_path / "m.toml") == machine
