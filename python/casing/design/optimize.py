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
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing._display import ShortRepr, describe_array, describe_values, number
from casing.design.family import Family
from casing.design.sweep import design_sweep
from casing.geometry import Geometry, geometry_name
from casing.grid import REDUCTIONS, Ranges, reduction_rows
from casing.kinematics import Constraint
from casing.manipulability import Inputs

#: What an infeasible design scores above any feasible one.
PENALTY = 1e10


@dataclass(frozen=True, repr=False)
class Optimum(ShortRepr):
    """The result of ``optimize_geometry``.

    Attributes
    ----------
    geometry : Geometry
        The best design found.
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

    geometry: Geometry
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
            ("geometry", geometry_name(self.geometry)),
            ("values", describe_values(self.values)),
            ("objective", number(self.objective)),
            ("feasible", str(self.feasible)),
            *reduction_rows(self.reductions),
            ("history", describe_array(self.history)),
            ("evaluations", str(self.evaluations)),
            ("message", self.message),
        ]
        return out


def _check_reduction(argument: str, name: object) -> str:
    if not isinstance(name, str) or name not in REDUCTIONS:
        raise ValueError(f"{argument}: unknown reduction {name!r}; expected one of {REDUCTIONS}")
    return name


def _bounds(family: Family, bounds: object) -> list[tuple[float, float]]:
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
    family: Family,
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
    inputs: Inputs = "fixed-l5",
    ranges: Ranges | None = None,
    seed: int | None = None,
    popsize: int = 15,
    maxiter: int = 50,
    tol: float = 0.0,
    threads: int | None = None,
    callback: Callable[[int, float], object] | None = None,
    client: Any = None,
) -> Optimum:
    """Maximises one reduction over ``bounds``, subject to lower bounds on others.

    Parameters
    ----------
    family : Family
    bounds : sequence of (low, high), one per parameter
    objective : str
        The reduction to maximise (``REDUCTIONS``), e.g. ``"rot.gci"``;
        ``"<part>.mean_index"`` needs ``ranges``.
    constraints : mapping of str to float, optional
        ``{reduction: lower bound}``, e.g. ``{"reachable_fraction": 0.95}``.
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

    Returns
    -------
    Optimum

    Raises
    ------
    ValueError
        Unknown reductions, bad bounds, axes or options.
    ImportError
        scipy is not installed.
    """
    try:
        from scipy.optimize import differential_evolution  # type: ignore[import-untyped]
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError(
            "optimize_geometry needs scipy: pip install 'casing[design]' (or pip install scipy)"
        ) from None
    if not isinstance(family, Family):
        raise TypeError(f"family must be a casing.design.Family, got {type(family).__name__}")
    b = _bounds(family, bounds)
    target = REDUCTIONS.index(_check_reduction("objective", objective))
    lower: list[tuple[int, float]] = []
    for name, bound in (constraints or {}).items():
        k = REDUCTIONS.index(_check_reduction("constraints", name))
        if not isinstance(bound, (int, float)) or not np.isfinite(bound):
            raise ValueError(f"constraints[{name!r}] must be a finite number, got {bound!r}")
        lower.append((k, float(bound)))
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
    }
    best: dict[str, Any] = {"score": np.inf, "values": None, "reductions": None}
    history: list[float] = []
    evaluations = 0

    def scores(x: NDArray[np.float64]) -> NDArray[np.float64]:
        nonlocal evaluations
        designs = np.atleast_2d(x.T) if x.ndim == 2 else x.reshape(1, -1)
        sweep = design_sweep(family, designs, invalid="nan", **grid)
        evaluations += len(designs)
        r = sweep.reductions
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
    reductions = dict(zip(REDUCTIONS, (float(v) for v in best["reductions"]), strict=True))
    return Optimum(
        geometry=family.geometry(values),
        values=values,
        objective=reductions[REDUCTIONS[target]],
        reductions=reductions,
        feasible=bool(best["score"] < PENALTY),
        history=np.array(history),
        evaluations=evaluations,
        message=str(result.message),
    )
