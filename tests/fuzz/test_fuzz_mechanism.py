"""Fuzz: the general machine model's entry points and every TOML kind,
with hostile input. An accepted input gives results of the documented
shapes; anything else is a ValueError, TypeError or MemoryError."""

from __future__ import annotations

import numpy as np
from hostile import TOML_VALUE, examples, exercise, hostile, lead_shape, python_values, weighted
from hypothesis import given, settings
from hypothesis import strategies as st

import casing

HEXAPOD = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
MACHINES = {6: HEXAPOD, 3: TRIPOD}

plausible = st.one_of(st.floats(-0.3, 0.3), st.floats(0.5, 1.5))
machines = st.sampled_from([HEXAPOD, TRIPOD])
options = weighted((5, st.sampled_from(["legs", "exact"])), (1, python_values))


@settings(max_examples=examples(60))
@given(
    machines.flatmap(lambda m: st.tuples(st.just(m), hostile(m.legs, plausible))),
    st.sampled_from(["ik", "pose", "jac", "meas"]),
)
def test_batches(machine_poses, what):
    machine, poses = machine_poses
    n = machine.legs

    def call():
        if what == "ik":
            return casing.inverse_kinematics(machine, poses)
        if what == "pose":
            return casing.platform_pose(machine, poses)
        if what == "jac":
            return casing.jacobians(machine, poses).J_v
        return casing.manipulability(machine, poses).trans.volume

    result = exercise(f"mechanism {what}", call)
    if result is not None:
        lead = lead_shape(poses, n)
        tail = {"ik": (n,), "pose": (6,), "jac": (n, n), "meas": ()}[what]
        assert result.shape == lead + tail


@settings(max_examples=examples(40))
@given(
    machines,
    st.dictionaries(
        st.sampled_from(["x", "y", "z", "roll", "pitch", "yaw", "w"]),
        hostile(None, plausible),
        max_size=7,
    ),
    options,
)
def test_grids(machine, axes, normalize_over):
    # Small axes (a broadcast view of 10^11 values stays a view: its first three).
    axes = {
        k: (v.flat[:3] if isinstance(v, np.ndarray) and v.size > 64 else v) for k, v in axes.items()
    }
    kwargs = {"normalize_over": normalize_over} if normalize_over != "legs" else {}
    result = exercise(
        "mechanism grid", lambda: casing.manipulability_grid(machine, **kwargs, **axes)
    )
    if result is not None:
        assert result.trans.index.shape == result.shape


@settings(max_examples=examples(40))
@given(
    st.sampled_from(["stewart", "rps3", "casing-oscillator"]),
    hostile(3, plausible),
    hostile(3, plausible),
    weighted((3, st.just((0.5, 1.5))), (1, hostile(2, plausible))),
    weighted((3, st.just(0.1)), (1, hostile(None, plausible))),
)
def test_constructors(kind, base, platform, stroke, rate):
    def build():
        if kind == "stewart":
            return casing.machines.stewart(base, platform, stroke=stroke, max_rate=rate)
        if kind == "rps3":
            return casing.machines.rps3(
                np.ravel(base)[0] if np.size(base) else base, 0.3, stroke=stroke, max_rate=rate
            )
        return casing.Mechanism(kind, base, platform, stroke, rate)

    m = exercise(f"mechanism {kind}", build)
    if m is not None:
        assert isinstance(m, casing.Mechanism) and m.kind == kind


@st.composite
def mechanism_files(draw: st.DrawFn) -> str:
    kind = draw(st.sampled_from(["stewart", "rps3", "casing-oscillator", "x"]))
    n = {"stewart": 6, "rps3": 3, "casing-oscillator": 4}.get(kind, 2)
    lines = [f'kind = "{kind}"']
    for i in range(draw(st.integers(n - 1, n + 1))):
        lines.append("[[leg]]")
        for key, value in (
            ("base", f"[{np.cos(i):.3f}, {np.sin(i):.3f}, 0.0]"),
            ("platform", f"[{0.5 * np.cos(i + 0.3):.3f}, {0.5 * np.sin(i + 0.3):.3f}, 0.0]"),
            ("axis", f"[{-np.sin(i):.3f}, {np.cos(i):.3f}, 0.0]"),
            ("stroke", "[0.5, 1.8]"),
            ("max_rate", "0.1"),
        ):
            if key == "axis" and kind != "rps3":
                continue
            lines.append(f"{key} = {draw(st.sampled_from([value] * 6 + [draw(TOML_VALUE)]))}")
    if draw(st.booleans()):
        lines += ["[[guide]]", "anchor = [1.5, 0.0, 0.0]", "direction = [0, 0, 1]"]
        lines += ["stroke = [0.1, 0.5]", "max_rate = 0.05", f"legs = {draw(TOML_VALUE)}"]
    return "\n".join(lines)


@settings(max_examples=examples(60))
@given(mechanism_files())
def test_files(text):
    m = exercise("mechanism file", lambda: casing.Mechanism.from_toml(text))
    if m is not None:
        assert m.legs == len(m.coordinates)


@settings(max_examples=examples(30))
@given(
    machines.flatmap(
        lambda m: st.tuples(
            st.just(m),
            hostile(m.legs, st.floats(0.3, 2.0)),
            weighted((3, st.none()), (1, hostile(m.legs, plausible))),
        )
    ),
    weighted((4, st.just(1e-12)), (1, python_values)),
    weighted((4, st.just(8)), (1, python_values)),
)
def test_forward_kinematics(machine_inputs, tol, max_iter):
    machine, lengths, initial = machine_inputs

    def call():
        return casing.forward_kinematics(machine, lengths, None, initial, tol, max_iter)

    result = exercise("mechanism forward kinematics", call)
    if result is not None:
        lead = result.converged.shape
        assert result.poses.shape == lead + (machine.legs,)
        assert np.isnan(result.poses[~result.converged]).all()
        assert (result.residual[result.converged] <= tol).all()


def _oscillator() -> casing.Mechanism:
    geo = casing.Geometry.default()
    j = geo.l5
    guide = casing.mechanism.Guide(
        tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3)
    )
    return casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )


OSCILLATOR = _oscillator()


@settings(max_examples=examples(30))
@given(
    hostile(4, st.floats(0.4, 1.5)),
    weighted((2, st.none()), (2, hostile(None, st.floats(0.1, 0.5)))),
    weighted((2, st.none()), (1, hostile(1, st.floats(0.1, 0.5)))),
    weighted((3, st.none()), (1, hostile(4, plausible))),
)
def test_forward_kinematics_with_guides(lengths, l5, guides, initial):
    def call():
        return casing.forward_kinematics(
            OSCILLATOR, lengths, l5, initial, max_iter=8, guides=guides
        )

    result = exercise("mechanism forward kinematics, guides", call)
    if result is not None:
        assert result.poses.shape == result.converged.shape + (4,)
        assert np.isnan(result.poses[~result.converged]).all()
