"""The best design of a family: ``scipy.optimize.differential_evolution``
over parameter bounds, one native design sweep per generation
(docs/model.md, "Design studies"). Needs scipy (``pip install "casing[design]"``).

The objective is one reduction (``REDUCTIONS``), maximised; constraints are
lower bounds on others (``{"reachable_fraction": 0.95}``). A design that
violates a constraint, is not a valid geometry or has a NaN objective ranks
below every feasible one (a penalty of ``1e10`` plus the total violation,
so that among infeasible designs the least violating ranks first).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing._display import ShortRepr, describe_array, describe_values, number
from casing._memory import check_fits
from casing.capability import CAPABILITY_REDUCTIONS, capability_summary
from casing.design.family import Family
from casing.design.sweep import axis_counts, design_sweep, sweep_advice, sweep_bytes
from casing.geometry import Geometry, geometry_name
from casing.grid import REDUCTIONS, Ranges, reduction_rows
from casing.kinematics import Constraint
from casing.manipulability import Inputs
from casing.mechanism import Mechanism

#: What an infeasible design scores above any feasible one.
PENALTY = 1e10

#: Bytes the optimiser holds per member of its population, and per member
#: and parameter (scipy's population, trials and energies; measured about
#: 450 and 30), besides the sweep of the generation; and per generation (the
#: history).
OPTIMIZER_BYTES: dict[str, int] = {"member": 1024, "parameter": 128, "generation": 64}


@dataclass(frozen=True, repr=False)
class Optimum(ShortRepr):
    """The result of ``optimize_geometry``.

    Attributes
    ----------
    geometry : Geometry or Mechanism
        The best design found (of the family's base's type).
    values : ndarray, shape (len(family.params),)
        Its parameter values.
    objective : float
        Its objective (the reduction maximised).
    reductions : dict of str to float
        Every reduction of it.
    feasible : bool
        True when it meets every constraint.
    history : ndarray, shape (generations + 1,)
        The best feasible objective after the initial population and after
        each generation (NaN while none is feasible).
    evaluations : int
        Designs evaluated.
    message : str
        scipy's message.
    """

    geometry: Geometry | Mechanism
    values: NDArray[np.float64]
    objective: float
    reductions: dict[str, float]
    feasible: bool
    history: NDArray[np.float64]
    evaluations: int
    message: str

    def _repr_title(self) -> str:
        state = "feasible" if self.feasible else "not feasible"
        return f"Optimum ({state}, objective {number(self.objective)}, {self.evaluations} designs)"

    def _repr_rows(self) -> list[tuple[str, str]]:
        out = [
            (
                "geometry",
                geometry_name(self.geometry)
                if isinstance(self.geometry, Geometry)
                else f"{self.geometry.kind}, {self.geometry.legs} legs",
            ),
            ("values", describe_values(self.values)),
            ("objective", number(self.objective)),
            ("feasible", str(self.feasible)),
            *reduction_rows(self.reductions),
            ("history", describe_array(self.history)),
            ("evaluations", str(self.evaluations)),
            ("message", self.message),
        ]
        return out


#: Every name ``objective`` and ``constraints`` take: the design sweep's
#: reductions, then what the machine delivers (``casing.capability_summary``).
ALL_REDUCTIONS: tuple[str, ...] = REDUCTIONS + CAPABILITY_REDUCTIONS


def _check_reduction(argument: str, name: object) -> str:
    if not isinstance(name, str) or name not in ALL_REDUCTIONS:
        raise ValueError(
            f"{argument}: unknown reduction {name!r}; expected one of {ALL_REDUCTIONS}"
        )
    return name


#: The actuator data each capability reduction needs.
_NEEDS = {"min_torque": "max_force", "min_push": "max_force", "min_pull": "max_force"}
_NEEDS.update({"trans.min_stiffness": "stiffness", "rot.min_stiffness": "stiffness"})


def _check_capability_data(base: Geometry | Mechanism, names: list[str]) -> None:
    """ValueError naming a capability reduction whose data the family's
    base lacks (every design keeps the base's actuator data), or a torque of
    a machine that has none (a 3-RPS): it would be NaN for every design."""
    for name in names:
        need = _NEEDS.get(name)
        if need is not None and getattr(base, need) is None:
            raise ValueError(
                f"objective, constraints: {name!r} needs the family's base machine's {need}, "
                "which it does not have (give it to the Geometry or Mechanism)"
            )
        if name == "min_torque" and isinstance(base, Mechanism) and base.kind == "rps3":
            raise ValueError(
                "objective, constraints: 'min_torque': a rps3 machine has no rotation about the "
                "platform's z axis to twist"
            )


def _capability_rows(
    family: Family[Any],
    designs: NDArray[np.float64],
    valid: NDArray[np.bool_],
    grid: dict[str, Any],
) -> NDArray[np.float64]:
    """``capability_summary`` of each valid design (NaN rows elsewhere)."""
    out = np.full((len(designs), len(CAPABILITY_REDUCTIONS)), np.nan)
    l5 = grid["l5"]
    at = None if l5 is None else float(l5)
    options = ("l5", "constraint", "inputs", "ranges", "threads", "client")
    axes = {k: grid[k] for k in ("z", "roll", "pitch", "yaw")}
    if isinstance(family.base, Mechanism):  # its task axes, as given (l5 is refused)
        axes = {k: v for k, v in grid.items() if k not in options and v is not None}
    for k in np.flatnonzero(valid):
        try:
            geo = family.geometry(designs[k])
        except ValueError:
            continue
        summary = capability_summary(
            geo,
            **axes,
            l5=at,
            inputs=grid["inputs"],
            constraint=grid["constraint"],
            threads=grid["threads"],
        )
        out[k] = [summary[name] for name in CAPABILITY_REDUCTIONS]
    return out


def _bounds(family: Family[Any], bounds: object) -> list[tuple[float, float]]:
    p = len(family.params)
    try:
        b = np.asarray(bounds, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("bounds must be one (low, high) pair per parameter") from None
    if b.shape != (p, 2):
        raise ValueError(
            f"bounds must have shape ({p}, 2), one (low, high) per parameter "
            f"({', '.join(family.params)}), got {b.shape}"
        )
    for k, (lo, hi) in enumerate(b):
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise ValueError(
                f"bounds[{k}] ({family.params[k]}) must be finite with low < high, got {lo}, {hi}"
            )
    return [(float(lo), float(hi)) for lo, hi in b]


def optimize_geometry(
    family: Family[Any],
    bounds: Sequence[tuple[float, float]] | ArrayLike,
    *,
    objective: str = "rot.gci",
    constraints: Mapping[str, float] | None = None,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: ArrayLike | None = None,
    constraint: Constraint = "exact",
    inputs: Inputs | Literal["legs", "with-guides"] = "fixed-l5",
    ranges: Ranges | None = None,
    seed: int | None = None,
    popsize: int = 15,
    maxiter: int = 50,
    tol: float = 0.0,
    threads: int | None = None,
    callback: Callable[[int, float], object] | None = None,
    client: Any = None,
    **task_axes: ArrayLike,
) -> Optimum:
    """Maximises one reduction over ``bounds``, subject to lower bounds on others.

    Parameters
    ----------
    family : Family
    bounds : sequence of (low, high), one per parameter
    objective : str
        The reduction to maximise (``REDUCTIONS``), e.g. ``"rot.gci"``;
        ``"<part>.mean_index"`` needs ``ranges``. Also one of
        ``CAPABILITY_REDUCTIONS`` (``"min_torque"``, ...: what the machine
        delivers over the feasible poses of the grid, see
        ``casing.capability_summary``; the family's base geometry then
        carries the actuators' data, which every design keeps).
    constraints : mapping of str to float, optional
        ``{reduction: lower bound}``, e.g. ``{"reachable_fraction": 0.95}``
        or ``{"min_torque": 1.5e6, "min_push": 8e5}`` (N·m, N). The
        capability reductions are evaluated in Python, design by design
        (a few milliseconds per design on a grid of a thousand poses, some
        seconds on the default workspace's 123,000): give a small grid.
    z, roll, pitch, yaw, l5, constraint, inputs, ranges
        The workspace grid and options, as in ``design_sweep``.
    seed : int, optional
        Seeds the optimiser: the same seed gives the same run.
    popsize : int
        Population size per parameter (scipy's multiplier: ``popsize ×
        len(params)`` designs per generation).
    maxiter : int
        Generations at most.
    tol : float
        scipy's relative convergence tolerance (0: run every generation).
    threads : int, optional
        Worker threads of each sweep.
    callback : callable(generation, best), optional
        Called after each generation with the best feasible objective so far.
    client : distributed.Client, optional
        Evaluates each generation on a Dask cluster (``design_sweep``'s
        ``client``); the run is bitwise the local one.
    **task_axes : array_like
        For a family of a ``Mechanism``: the grid's axes named by its task
        coordinates, as in ``design_sweep`` (every one required); the
        objective and constraints are then the sweep's ``REDUCTIONS``.

    Returns
    -------
    Optimum

    Raises
    ------
    ValueError
        Unknown reductions, bad bounds, axes or options, or ``popsize`` or
        ``maxiter`` not a positive integer.
    MemoryError
        A generation (``popsize × len(params)`` designs, at least 5) would
        not fit in the memory available (computed before anything is
        allocated; see ``casing.design.sweep.sweep_bytes``): the message gives the
        GB needed and what to reduce.
    ImportError
        scipy is not installed.
    """
    if not isinstance(family, Family):
        raise TypeError(f"family must be a casing.design.Family, got {type(family).__name__}")
    b = _bounds(family, bounds)
    target = ALL_REDUCTIONS.index(_check_reduction("objective", objective))
    lower: list[tuple[int, float]] = []
    for name, bound in (constraints or {}).items():
        k = ALL_REDUCTIONS.index(_check_reduction("constraints", name))
        if not isinstance(bound, (int, float)) or not np.isfinite(bound):
            raise ValueError(f"constraints[{name!r}] must be a finite number, got {bound!r}")
        lower.append((k, float(bound)))
    for name, count in (("popsize", popsize), ("maxiter", maxiter)):
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
            raise ValueError(f"{name} must be a positive integer, got {count!r}")
    members = max(5, int(popsize) * len(b))  # scipy's population
    machine = isinstance(family.base, Mechanism)
    if machine:
        named = {"z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
        task_axes = {**{k: v for k, v in named.items() if v is not None}, **task_axes}
        z = roll = pitch = yaw = None
        counts = axis_counts(dict(task_axes))
    elif task_axes:
        raise TypeError(
            f"optimize_geometry() got an unexpected keyword argument {next(iter(task_axes))!r} "
            "(a task axis of a Mechanism family)"
        )
    else:
        counts = axis_counts({"z": z, "roll": roll, "pitch": pitch, "yaw": yaw, "l5": l5})
    parts = sweep_bytes(members, len(b), counts, client=client is not None)
    parts["population"] = members * (
        OPTIMIZER_BYTES["member"] + len(b) * OPTIMIZER_BYTES["parameter"]
    )
    parts["history"] = (int(maxiter) + 1) * OPTIMIZER_BYTES["generation"]
    advice = sweep_advice(members, counts)
    advice["designs"] = advice["population"] = (
        f"give a smaller popsize ({int(popsize):,} × {len(b)} "
        f"parameter{'' if len(b) == 1 else 's'} = {members:,} designs per generation)"
    )
    advice["history"] = f"give a smaller maxiter ({int(maxiter):,})"
    check_fits(f"the optimisation of {members:,} designs per generation", parts, advice)
    try:
        from scipy.optimize import differential_evolution  # type: ignore[import-untyped]
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError(
            "optimize_geometry needs scipy: pip install 'casing[design]' (or pip install scipy)"
        ) from None
    grid: dict[str, Any] = {
        "z": z,
        "roll": roll,
        "pitch": pitch,
        "yaw": yaw,
        "l5": l5,
        "constraint": constraint,
        "inputs": inputs,
        "ranges": ranges,
        "threads": threads,
        "client": client,
        **task_axes,
    }
    uses_capability = max([target] + [k for k, _ in lower]) >= len(REDUCTIONS)
    if uses_capability:
        _check_capability_data(family.base, [ALL_REDUCTIONS[k] for k in [target, *dict(lower)]])
    if uses_capability and not (l5 is None or np.ndim(l5) == 0):
        raise ValueError("l5: the capability reductions take l5 as None or one number")
    names = ALL_REDUCTIONS if uses_capability else REDUCTIONS
    best: dict[str, Any] = {"score": np.inf, "values": None, "reductions": None}
    history: list[float] = []
    evaluations = 0

    def scores(x: NDArray[np.float64]) -> NDArray[np.float64]:
        nonlocal evaluations
        designs = np.atleast_2d(x.T) if x.ndim == 2 else x.reshape(1, -1)
        sweep = design_sweep(family, designs, invalid="nan", **grid)
        evaluations += len(designs)
        r = sweep.reductions
        if uses_capability:
            r = np.hstack([r, _capability_rows(family, designs, sweep.valid, grid)])
        obj = r[:, target]
        violation = np.zeros(len(designs))
        for k, bound in lower:
            violation += np.where(np.isnan(r[:, k]), np.inf, np.maximum(bound - r[:, k], 0.0))
        feasible = sweep.valid & np.isfinite(obj) & (violation == 0.0)
        s = np.where(feasible, -obj, PENALTY + np.minimum(violation, PENALTY))
        s = np.where(sweep.valid, s, 2 * PENALTY)
        k = int(np.argmin(s))
        if s[k] < best["score"]:
            best.update(score=float(s[k]), values=designs[k].copy(), reductions=r[k].copy())
        history.append(-best["score"] if best["score"] < PENALTY else float("nan"))
        return s

    def on_generation(*_: object) -> bool:
        if callback is not None:
            callback(len(history) - 1, history[-1])
        return False

    result = differential_evolution(
        scores,
        b,
        seed=seed,
        popsize=popsize,
        maxiter=maxiter,
        tol=tol,
        polish=False,
        vectorized=True,
        updating="deferred",
        init="latinhypercube",
        callback=on_generation,
    )
    if best["values"] is None:  # pragma: no cover - scipy always evaluates
        raise RuntimeError("the optimiser evaluated no design")
    values = np.asarray(best["values"], dtype=np.float64)
    reductions = dict(zip(names, (float(v) for v in best["reductions"]), strict=True))
    return Optimum(
        geometry=family.geometry(values),
        values=values,
        objective=reductions[ALL_REDUCTIONS[target]],
        reductions=reductions,
        feasible=bool(best["score"] < PENALTY),
        history=np.array(history),
        evaluations=evaluations,
        message=str(result.message),
    )
