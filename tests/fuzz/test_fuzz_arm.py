"""Fuzz: the parallel-drive arms' constructors and methods, with hostile input.

An accepted input gives results of the documented shapes; anything else is a
ValueError, TypeError or MemoryError (a broadcast view too large to copy);
every other outcome fails (see ``hostile.exercise``). The arms' warning that
a link is not a rigid body is recorded, not raised.
"""

from __future__ import annotations

import warnings

import numpy as np
from helpers import random_arm
from hostile import examples, exercise, fixed_arrays, hostile, lead_shape, python_values, weighted
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import seeds

import casing
from casing.parallel_drive import COLUMNS, NonPhysicalInertiaWarning

ARMS = {"ParallelDriveArm": casing.ParallelDriveArm, "SixAxisArm": casing.SixAxisArm}
arm_types = st.sampled_from(list(ARMS))

scalars = weighted(
    (4, st.floats(0.0, 20.0)),
    (1, st.sampled_from([-1.0, float("nan"), float("inf"), 1e308, 5e-324, 10**400, np.int64(3)])),
    (1, python_values),
)
thread_counts = weighted((4, st.none()), (2, st.integers(-1, 4)), (1, python_values))


@st.composite
def arm_arguments(draw: st.DrawFn) -> tuple[str, dict[str, object]]:
    """A random physical arm's parameters with some of them hostile."""
    name = draw(arm_types)
    cls = ARMS[name]
    _, table, i1a = random_arm(draw(seeds), cls)
    kwargs: dict[str, object] = {c: table[:, k] for k, c in enumerate(COLUMNS)}
    kwargs |= {"I1a": i1a, "g": 9.81}
    plausible = st.floats(0.0, 5.0)
    for key in draw(st.lists(st.sampled_from([*COLUMNS, "I1a", "g"]), max_size=3, unique=True)):
        kwargs[key] = draw(
            scalars if key in ("I1a", "g") else fixed_arrays((cls.LINKS,), plausible)
        )
    return name, kwargs


def make(name: str, kwargs: dict[str, object]) -> casing.ParallelDriveArm | casing.SixAxisArm:
    return ARMS[name](**kwargs)  # type: ignore[arg-type]


@settings(max_examples=examples(300))
@given(arm_arguments())
def test_constructors(args):
    name, kwargs = args
    arm = exercise(name, lambda: make(name, kwargs))
    if arm is not None:
        assert arm.table().shape == (arm.LINKS, 6)


@st.composite
def tables(draw: st.DrawFn) -> tuple[str, object]:
    name = draw(arm_types)
    links = ARMS[name].LINKS
    plausible = st.floats(0.0, 5.0)
    table = weighted((3, fixed_arrays((links, 6), plausible)), (1, hostile(6, plausible)))
    return name, draw(table)


@settings(max_examples=examples(100))
@given(tables(), scalars, scalars)
def test_from_table(given_table, i1a, g):
    name, table = given_table
    exercise(f"{name}.from_table", lambda: ARMS[name].from_table(table, I1a=i1a, g=g))


@settings(max_examples=examples(50))
@given(scalars, scalars)
def test_table1(i1a, g):
    exercise("ParallelDriveArm.table1", lambda: casing.ParallelDriveArm.table1(I1a=i1a, g=g))


def arm_of(seed: int, name: str) -> casing.ParallelDriveArm | casing.SixAxisArm:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        return random_arm(seed, ARMS[name])[0]


joint_values = st.floats(-4.0, 4.0)


@st.composite
def joint_arrays(draw: st.DrawFn, dof: int, n: int) -> list[object]:
    """``n`` joint arrays for an arm of ``dof`` joints: mostly of one shape,
    some hostile."""
    shape = draw(st.lists(st.integers(0, 3), max_size=2).map(tuple))
    out = []
    for _ in range(n):
        same = fixed_arrays((*shape, dof), joint_values)
        out.append(draw(weighted((3, same), (1, hostile(dof, joint_values)))))
    return out


METHODS = {
    "mass_matrix": 1,
    "coriolis": 2,
    "gravity": 1,
    "potential_energy": 1,
    "inverse_dynamics": 3,
}
TAILS = {
    "mass_matrix": 2,
    "coriolis": 2,
    "gravity": 1,
    "potential_energy": 0,
    "inverse_dynamics": 1,
}


@st.composite
def method_calls(draw: st.DrawFn) -> tuple[str, str, int, list[object], object]:
    name = draw(arm_types)
    method = draw(st.sampled_from(list(METHODS)))
    dof = ARMS[name].DOF
    return name, method, draw(seeds), draw(joint_arrays(dof, METHODS[method])), draw(thread_counts)


@settings(max_examples=examples(400))
@given(method_calls())
def test_dynamics_methods(call):
    name, method, seed, inputs, threads = call
    arm = arm_of(seed, name)
    fn = getattr(arm, method)
    out = exercise(f"{name}.{method}", lambda: fn(*inputs, threads=threads))
    if out is not None:
        lead = lead_shape(np.broadcast_arrays(*[np.asarray(x) for x in inputs])[0], arm.DOF)
        assert out.shape == (*lead, *([arm.DOF] * TAILS[method])) and out.dtype == np.float64


@settings(max_examples=examples(100))
@given(
    arm_types, seeds, weighted((2, st.none()), (2, scalars)), weighted((3, st.none()), (1, scalars))
)
def test_balance_and_design(name, seed, rho5, rho4):
    arm = arm_of(seed, name)
    balanced = exercise(f"{name}.balance", lambda: arm.balance(rho5=rho5, rho4=rho4))
    if balanced is not None:
        assert balanced.rho.shape == arm.rho.shape
        residuals = exercise(f"{name}.design_residuals", balanced.design_residuals)
        assert residuals is not None and all(isinstance(v, float) for v in residuals.values())
        inertias = exercise(f"{name}.linearized_inertias", balanced.linearized_inertias)
        assert inertias is not None and inertias.shape == (arm.DOF,)


# ------------------------------------------------------------------ the arm in motion


@settings(max_examples=examples(200))
@given(arm_types, seeds, st.data(), thread_counts)
def test_forward_dynamics(name, seed, data, threads):
    arm = arm_of(seed, name)
    q, qd, tau = data.draw(joint_arrays(arm.DOF, 3))
    fd = exercise(
        f"{name}.forward_dynamics", lambda: arm.forward_dynamics(q, qd, tau, threads=threads)
    )
    if fd is not None:
        assert fd.qdd.shape == (*fd.singular.shape, arm.DOF)
        assert np.isnan(fd.qdd[fd.singular]).all()


gains = weighted(
    (4, st.floats(0.0, 50.0)), (1, fixed_arrays((3,), st.floats(0.0, 50.0))), (1, scalars)
)
times = weighted(
    (4, st.integers(2, 6).map(lambda n: np.linspace(0.0, 0.01 * (n - 1), n))),
    (1, hostile(None, st.floats(0.0, 1.0))),
)
controllers = weighted((4, st.sampled_from(["pd+ff", "pd", "computed_torque"])), (1, python_values))


@settings(max_examples=examples(150), deadline=None)
@given(seeds, times, st.data(), controllers, thread_counts)
def test_simulate(seed, t, data, controller, threads):
    """The 3-DOF arm (the six-axis arm shares the code path and is slower)."""
    arm = arm_of(seed, "ParallelDriveArm")
    n = len(t) if isinstance(t, np.ndarray) and t.ndim == 1 else 3
    batch = data.draw(st.lists(st.integers(0, 2), max_size=1).map(tuple))
    desired = [
        data.draw(
            weighted((4, fixed_arrays((*batch, n, 3), joint_values)), (1, hostile(3, joint_values)))
        )
        for _ in range(3)
    ]
    kw = data.draw(
        st.fixed_dictionaries(
            {"kp": gains, "kd": gains},
            optional={
                "q0": hostile(3, joint_values),
                "dt": weighted((2, st.just(0.005)), (1, scalars)),
                "tau_max": weighted((2, st.floats(0.1, 100.0)), (1, scalars)),
            },
        )
    )
    sim = exercise(
        "ParallelDriveArm.simulate",
        lambda: arm.simulate(t, *desired, controller=controller, threads=threads, **kw),
    )
    if sim is not None:
        assert sim.q.shape == sim.tau.shape == sim.error.shape and sim.q.shape[-1] == 3
        assert sim.failed.shape == sim.q.shape[:-2]


@settings(max_examples=examples(100))
@given(arm_types, seeds, gains, weighted((3, st.floats(0.0, 2.0)), (1, scalars)))
def test_gains_and_violations(name, seed, omega, zeta):
    arm = arm_of(seed, name)
    violations = exercise(f"{name}.physical_violations", arm.physical_violations)
    assert violations is not None and all(isinstance(v, float) for v in violations.values())
    out = exercise(f"{name}.pd_gains", lambda: arm.pd_gains(omega, zeta))
    if out is not None:
        assert out[0].shape == out[1].shape == (arm.DOF,)
