"""The optimiser's arguments, memory estimate, result and repr, each pinned
whole: the messages naming the argument, the population scipy evaluates,
the refusal at exactly the bytes it says it needs, the callback's values.
Small grids and populations (found by mutation testing, docs/testing.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest

import casing
import casing._memory
from casing.design import Family, design_sweep, optimize_geometry
from casing.design.optimize import OPTIMIZER_BYTES
from casing.design.sweep import SWEEP_BYTES

pytest.importorskip("scipy")

DEG = np.pi / 180
TINY = {"z": [0.7, 0.9], "roll": [-5 * DEG, 5 * DEG], "pitch": 0.0, "yaw": [-5 * DEG, 5 * DEG]}


@pytest.fixture(scope="module")
def fixed():
    return casing.Geometry.default().without_l5()


@pytest.fixture(scope="module")
def family(fixed):
    return Family(fixed, ["E.x"])


def whole(text):
    return "^" + re.escape(text) + "$"


def test_bounds_are_checked_with_whole_messages(fixed, family):
    with pytest.raises(TypeError, match=whole("bounds must be one (low, high) pair per parameter")):
        optimize_geometry(family, [("low", "high")], **TINY)
    with pytest.raises(
        ValueError,
        match=whole(
            "bounds must have shape (1, 2), one (low, high) per parameter (E.x), got (1, 3)"
        ),
    ):
        optimize_geometry(family, [(1.2, 1.5, 1.8)], **TINY)
    two = Family(fixed, ["E.x", "E.z"])
    with pytest.raises(ValueError, match=re.escape("per parameter (E.x, E.z), got (2,)")):
        optimize_geometry(two, [1.2, 1.8], **TINY)
    for bad, shown in (((0.3, 0.3), "0.3, 0.3"), ((0.2, np.inf), "0.2, inf")):
        with pytest.raises(
            ValueError,
            match=whole(f"bounds[1] (E.z) must be finite with low < high, got {shown}"),
        ):
            optimize_geometry(two, [(1.2, 1.8), bad], **TINY)


def test_the_other_arguments_are_checked_with_whole_messages(fixed, family):
    with pytest.raises(
        TypeError, match=whole("family must be a casing.design.Family, got Geometry")
    ):
        optimize_geometry(fixed, [(1.2, 1.8)], **TINY)  # type: ignore[arg-type]
    for bound in ("0.5", np.inf, None):
        with pytest.raises(
            ValueError,
            match=whole(
                f"constraints['reachable_fraction'] must be a finite number, got {bound!r}"
            ),
        ):
            optimize_geometry(
                family, [(1.2, 1.8)], constraints={"reachable_fraction": bound}, **TINY
            )
    with pytest.raises(ValueError, match="^constraints: unknown reduction 'gci'"):
        optimize_geometry(family, [(1.2, 1.8)], constraints={"gci": 0.5}, **TINY)
    for name in ("popsize", "maxiter"):
        for count in (0, -1, True, 2.0, "3"):
            with pytest.raises(
                ValueError, match=whole(f"{name} must be a positive integer, got {count!r}")
            ):
                optimize_geometry(family, [(1.2, 1.8)], **{name: count}, **TINY)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("params", "popsize", "members"), [(["E.x"], 1, 5), (["E.x", "E.z"], 3, 6)]
)
def test_each_generation_evaluates_scipys_population(fixed, params, popsize, members):
    # scipy's population: popsize x parameters designs, at least 5; the
    # initial population and `maxiter` generations (tol=0, no polishing).
    # A NumPy integer is a count too.
    f = Family(fixed, params)
    bounds = [(1.3, 1.8), (0.2, 0.4)][: len(params)]
    seen = []
    best = optimize_geometry(
        f,
        bounds,
        seed=7,
        popsize=np.int64(popsize),  # type: ignore[arg-type]
        maxiter=np.int32(3),  # type: ignore[arg-type]
        callback=lambda gen, value: seen.append((gen, value)),
        **TINY,
    )
    assert best.evaluations == members * 4
    assert best.history.shape == (4,)
    # The callback after each generation: its number and the best so far.
    assert [g for g, _ in seen] == [1, 2, 3]
    assert [v for _, v in seen] == list(best.history[1:])
    assert np.all(np.diff(best.history) >= 0) and best.history[-1] == best.objective
    assert best.feasible and best.objective == best.reductions["rot.gci"]
    assert all(lo <= v <= hi for v, (lo, hi) in zip(best.values, bounds, strict=True))


def test_of_tied_designs_the_first_evaluated_is_kept(fixed, monkeypatch):
    # l1's stroke.max above every length of TINY: every design reaches every
    # pose with the same Jacobians, so every design scores the same. The
    # optimum is then the first design evaluated (as DesignSweep.best takes
    # the first of a tie), not a later one.
    import casing.design.optimize as opt

    seen = []

    def spy(family, designs, **kwargs):
        seen.append(np.array(designs))
        return design_sweep(family, designs, **kwargs)

    monkeypatch.setattr(opt, "design_sweep", spy)
    f = Family(fixed, ["l1.stroke.max"])
    best = optimize_geometry(f, [(1.5, 1.9)], seed=3, popsize=5, maxiter=2, **TINY)
    assert len(seen) >= 2  # scipy stops once every energy is equal
    gci = [design_sweep(f, d, **TINY)["rot.gci"] for d in seen]
    assert all(np.all(g == gci[0][0]) for g in gci)  # a tie indeed
    assert best.values.tolist() == seen[0][0].tolist()
    assert not np.array_equal(seen[-1][0], seen[0][0])


def need(members, params, maxiter, axes):
    """The optimiser's own estimate, by the documented constants: the sweep
    of one generation (its designs and the axes' values), the population
    (per member and per member and parameter) and the history."""
    sweep = members * (SWEEP_BYTES["design"] + params * SWEEP_BYTES["parameter"])
    sweep += sum(axes) * SWEEP_BYTES["axis value"]
    population = members * (OPTIMIZER_BYTES["member"] + params * OPTIMIZER_BYTES["parameter"])
    return sweep + population + (maxiter + 1) * OPTIMIZER_BYTES["generation"]


def test_the_memory_check_refuses_at_exactly_the_estimate(fixed, monkeypatch):
    # 2 parameters, popsize 4: 8 designs per generation; TINY has 2, 2, 1, 2
    # values. With exactly the bytes needed the run goes; one byte less and
    # it is refused, the message naming what to reduce.
    f = Family(fixed, ["E.x", "E.z"])
    bytes_needed = need(8, 2, 2, [2, 2, 1, 2])
    run = {"seed": 1, "popsize": 4, "maxiter": 2, **TINY}
    monkeypatch.setattr(casing._memory, "available_memory", lambda: bytes_needed)
    assert optimize_geometry(f, [(1.3, 1.8), (0.2, 0.4)], **run).evaluations == 8 * 3
    monkeypatch.setattr(casing._memory, "available_memory", lambda: bytes_needed - 1)
    with pytest.raises(MemoryError) as err:
        optimize_geometry(f, [(1.3, 1.8), (0.2, 0.4)], **run)
    text = str(err.value)
    assert text.startswith("the optimisation of 8 designs per generation needs about "), text
    assert "give a smaller popsize (4 × 2 parameters = 8 designs per generation)" in text, text
    # The history is what a huge maxiter makes large (64 bytes a generation).
    monkeypatch.setattr(casing._memory, "available_memory", lambda: 10**9)
    with pytest.raises(MemoryError, match=re.escape("give a smaller maxiter (100,000,000)") + "$"):
        optimize_geometry(f, [(1.3, 1.8), (0.2, 0.4)], seed=1, popsize=4, maxiter=10**8, **TINY)
    one = Family(fixed, ["E.x"])
    with pytest.raises(
        MemoryError,
        match=re.escape(
            "give a smaller popsize (100,000,000 × 1 parameter = "
            "100,000,000 designs per generation)"
        ),
    ):
        optimize_geometry(one, [(1.3, 1.8)], popsize=10**8, **TINY)


class InProcessClient:
    """What the optimiser's sweeps use of a ``distributed.Client``: the
    workers the scheduler knows, ``submit`` (run at once here) and ``gather``."""

    def scheduler_info(self):
        return {"workers": {"tcp://w0": {}}}

    def submit(self, fn, items, *, key, retries, pure):
        return fn(items)

    def gather(self, futures):
        return list(futures)


def test_the_memory_estimate_counts_default_axes_and_a_client(fixed, monkeypatch):
    # roll left out: the default workspace's roll axis counts. With a client
    # the caller holds less per design (512 bytes, not 2,560).
    f = Family(fixed, ["E.x"])
    axes = {"z": TINY["z"], "pitch": TINY["pitch"], "yaw": TINY["yaw"]}
    rolls = next(n for name, _, _, n, _ in casing.grid.DEFAULT_AXES if name == "roll")
    counts = [2, rolls, 1, 2]
    for client in (None, InProcessClient()):
        bytes_needed = need(5, 1, 1, counts)
        if client is not None:
            bytes_needed -= 5 * (SWEEP_BYTES["design"] - SWEEP_BYTES["client design"])
        run = {"seed": 1, "popsize": 5, "maxiter": 1, "client": client, **axes}
        monkeypatch.setattr(casing._memory, "available_memory", lambda n=bytes_needed: n - 1)
        with pytest.raises(MemoryError, match="^the optimisation of 5 designs per generation"):
            optimize_geometry(f, [(1.3, 1.8)], **run)
        monkeypatch.setattr(casing._memory, "available_memory", lambda n=bytes_needed: n)
        best = optimize_geometry(f, [(1.3, 1.8)], **run)
        assert best.evaluations == 10


def test_without_scipy_the_message_says_what_to_install(family, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "scipy.optimize", None)
    with pytest.raises(
        ImportError,
        match=whole(
            "optimize_geometry needs scipy: pip install 'casing[design]' (or pip install scipy)"
        ),
    ):
        optimize_geometry(family, [(1.3, 1.8)], **TINY)


def test_the_repr_shows_the_result_whole(family):
    best = optimize_geometry(family, [(1.3, 1.8)], seed=0, popsize=3, maxiter=2, **TINY)
    lines = repr(best).splitlines()
    state = "feasible" if best.feasible else "not feasible"
    assert lines[0] == f"<Optimum ({state}, objective {best.objective:.4g}, 15 designs)>"
    rows = [line.split(None, 1) for line in lines[1:]]
    names = [r[0] for r in rows]
    assert names == [
        "geometry",
        "values",
        "objective",
        "feasible",
        *casing.REDUCTIONS,
        "history",
        "evaluations",
        "message",
    ]
    shown = dict((r[0], r[1]) for r in rows)
    assert shown["geometry"] == "custom (no l5)"
    assert shown["values"] == f"[{best.values[0]:.4g}]"
    assert shown["objective"] == f"{best.objective:.4g}"
    assert shown["feasible"] == "True"
    assert shown["rot.gci"] == f"{best.reductions['rot.gci']:.4g}"
    assert shown["rot.min_sigma3"] == f"{best.reductions['rot.min_sigma3']:.4g} rad/s"
    h = best.history
    assert shown["history"] == f"(3,) float64 [{h.min():.4g}, {h.max():.4g}]"
    assert shown["evaluations"] == "15"
    assert shown["message"] == best.message and best.message
    infeasible = optimize_geometry(
        family,
        [(1.3, 1.8)],
        constraints={"reachable_fraction": 2.0},
        seed=0,
        popsize=3,
        maxiter=2,
        **TINY,
    )
    head = repr(infeasible).splitlines()[0]
    assert head.startswith("<Optimum (not feasible, objective "), head
