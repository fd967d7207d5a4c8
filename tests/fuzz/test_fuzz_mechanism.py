"""Fuzz: the general machine model's entry points and every TOML kind,
with hostile input. An accepted input gives results of the documented
shapes; anything else is a ValueError, TypeError or MemoryError."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from hostile import TOML_VALUE, examples, exercise, hostile, lead_shape, python_values, weighted
from hypothesis import example, given, settings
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


GUIDED = casing.Mechanism(
    "stewart",
    HEXAPOD.base,
    HEXAPOD.platform,
    HEXAPOD.stroke,
    HEXAPOD.max_rate,
    guides=[casing.mechanism.Guide((1.0, 0.0, -0.2), (0.0, 0.0, 1.0), (0.0, 0.4), 0.05, (0,))],
)


@settings(max_examples=examples(30))
@given(
    st.sampled_from([GUIDED, HEXAPOD, OSCILLATOR]).flatmap(
        lambda m: st.tuples(st.just(m), hostile(m.legs, plausible))
    ),
    weighted((4, st.sampled_from(casing.redundancy.OBJECTIVES)), (1, python_values)),
    weighted((4, st.just(3)), (1, python_values)),
    weighted((4, st.none()), (1, python_values)),
)
def test_best_guide(machine_poses, objective, samples, guide):
    machine, poses = machine_poses
    if isinstance(poses, np.ndarray) and poses.ndim >= 2 and poses.size > 8 * machine.legs:
        poses = poses[(0,) * (poses.ndim - 2)][:8]  # the search costs about 1 ms per pose

    def call():
        return casing.best_l5(machine, poses, objective, samples=samples, guide=guide)

    result = exercise("mechanism best guide", call)
    if result is not None:
        assert result.l5.shape == result.reachable.shape == lead_shape(poses, machine.legs)
        assert np.isnan(result.l5[~result.reachable]).all()


@settings(max_examples=examples(30))
@given(
    st.sampled_from(["ik", "jac", "meas"]),
    hostile(6, plausible),
    st.integers(0, 2),
)
@example(what="jac", poses=np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]] * 2), damage=2)
def test_out(what, poses, damage):
    """Hostile poses with out= for them (damaged: a field missing or of
    another dtype): an accepted call returns out's own arrays."""
    from casing.mechanism import JACOBIAN_FIELDS, MEASURE_FIELDS, field_shapes

    shape = np.shape(poses) if isinstance(poses, np.ndarray) else ()
    lead = shape[:-1] if shape[-1:] == (6,) and math.prod(shape) <= 6000 else (2,)
    fields = {"jac": JACOBIAN_FIELDS, "meas": MEASURE_FIELDS}.get(what)
    out: Any
    if fields is None:
        out = np.empty(lead + ((6,) if damage == 0 else (5,)))
    else:
        shapes = field_shapes(HEXAPOD, "jacobians" if what == "jac" else "measures", lead)
        out = {n: np.zeros(shapes[n], dtype=fields[n]) for n in fields}
        first = next(iter(out))
        if damage == 1:
            del out[first]
        elif damage == 2:
            out[first] = out[first].astype(np.float32)

    def call():
        if what == "ik":
            return casing.inverse_kinematics(HEXAPOD, poses, out=out)
        if what == "jac":
            return casing.jacobians(HEXAPOD, poses, out=out)
        return casing.manipulability(HEXAPOD, poses, out=out)

    got = exercise(f"mechanism {what}(out=)", call)
    if got is not None:
        assert damage == 0
        if what == "ik":
            assert got is out
        else:
            assert all(a is out[n] for n, a in got.buffers().items())


@settings(max_examples=examples(30))
@given(
    machines.flatmap(lambda m: st.tuples(st.just(m), hostile(m.legs, plausible))),
    weighted((4, st.sampled_from(["trans", "rot"])), (1, python_values)),
    weighted((4, st.sampled_from(["legs", "fixed-l5"])), (1, python_values)),
)
def test_ellipsoid(machine_poses, part, inputs):
    machine, poses = machine_poses
    if isinstance(poses, np.ndarray) and poses.size > 600:
        poses = poses.flat[: machine.legs]  # the SVD runs per pose in NumPy

    def call():
        return casing.ellipsoid(machine, poses, part, inputs=inputs)

    e = exercise("mechanism ellipsoid", call)
    if e is not None:
        assert e.semi_axes.shape == e.shape + (3,) and e.directions.shape == e.shape + (3, 3)
        assert np.isnan(e.semi_axes[np.asarray(e.singular)]).all()
