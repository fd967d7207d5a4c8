"""Realisable designs: the nearest link table that the paper's conditions
linearise and whose links are rigid bodies (docs/parallel_drive.md).

:func:`design_arm` needs SciPy (``pip install casing[design]``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real
from casing._display import ShortRepr
from casing.parallel_drive.arms import COLUMNS, ParallelDriveArm, SixAxisArm

_F64 = NDArray[np.float64]

Arm = TypeVar("Arm", ParallelDriveArm, SixAxisArm)

#: Columns that cannot be negative (moments, masses, lengths): all but ``rho``.
_NON_NEGATIVE = ("I_a", "I_t1", "I_t2", "m", "a")

#: Central differences of the constraints use steps of this fraction of
#: each entry's scale. The constraints are polynomials of degree at most two
#: in any one entry, so the differences are exact up to rounding (about
#: ε·|f|/step) whatever the step; a large one keeps that rounding small.
_STEP = 1e-3

#: Equality residuals and active triangle margins are polished to this,
#: relative to the table's largest entry: rounding.
_POLISH_RTOL = 1e-15

#: Restarts of SLSQP from where it stopped short.
_RESTARTS = 2


@dataclass(frozen=True, eq=False, repr=False)
class Design(Generic[Arm], ShortRepr):
    """The result of :func:`design_arm`.

    Attributes
    ----------
    arm : ParallelDriveArm or SixAxisArm
        The designed arm (the same ``I1a`` and ``g``).
    table, initial : ndarray, shape (L, 6)
        The designed and the original link tables (rows links 2, 3, …,
        columns :data:`~casing.parallel_drive.COLUMNS`).
    change : ndarray, shape (L, 6)
        ``table − initial``.
    scale : ndarray, shape (L, 6)
        What each change is measured against: ``|initial|``, or for an entry
        below a thousandth of the mean magnitude of its column's non-zero
        entries (a zero, say) that mean.
    relative_change : ndarray, shape (L, 6)
        ``change / scale``.
    cost : float
        ``Σ weights · relative_change²``, the minimised distance.
    residuals : dict
        The design residuals of the result (see ``design_residuals``).
    violations : dict
        The triangle inequalities the result breaks (see
        ``physical_violations``): empty on success.
    success : bool
        Whether the optimiser converged and every condition holds (the
        residuals to 1e-12 of the table's scale, the triangle inequalities
        to ``margin``).
    message : str
        The optimiser's message.
    iterations : int
        Its iterations (over its restarts: SLSQP's tolerance is on the
        cost, and a design far from the table is restarted from where it
        stopped, with the cost rescaled, up to twice).
    """

    arm: Arm
    table: _F64
    initial: _F64
    change: _F64
    scale: _F64
    relative_change: _F64
    cost: float
    residuals: dict[str, float]
    violations: dict[str, float]
    success: bool
    message: str
    iterations: int


def _constraints(tables: _F64) -> tuple[_F64, _F64]:
    """Residuals ``(K, R)`` and triangle margins ``(K, 3 L)`` of tables ``(K, L, 6)``."""
    residuals, margins = _casing.arm_design_constraints(np.ascontiguousarray(tables))
    k = tables.shape[0]
    return np.reshape(residuals, (k, -1)), np.reshape(margins, (k, -1))


class _Problem:
    """The table as a function of the free entries, with the constraints and
    their exact (central-difference) Jacobians, evaluated once per point."""

    def __init__(self, initial: _F64, free: NDArray[np.bool_], scale: _F64) -> None:
        self.initial = initial
        self.free = free
        self.steps = _STEP * scale[free]
        self._at: _F64 | None = None
        self._values: tuple[_F64, _F64, _F64, _F64] | None = None
        #: Which residuals and margins the free entries move (at the last
        #: point evaluated); the others are constants that must already hold.
        self.moving: NDArray[np.bool_] = np.ones(0, dtype=bool)
        self.moving_margins: NDArray[np.bool_] = np.ones(0, dtype=bool)

    def table(self, x: _F64) -> _F64:
        t = self.initial.copy()
        t[self.free] = x
        t[2, 5] = t[0, 5]  # a4 = a2: links 2 and 4 are a parallelogram's sides
        return t

    def evaluate(self, x: _F64) -> tuple[_F64, _F64, _F64, _F64]:
        """Residuals, margins and their Jacobians at ``x``."""
        if self._values is not None and self._at is not None and np.array_equal(x, self._at):
            return self._values
        n = x.size
        points = np.repeat(x[None, :], 2 * n + 1, axis=0)
        points[1 : n + 1] += np.diag(self.steps)
        points[n + 1 :] -= np.diag(self.steps)
        res, mar = _constraints(np.stack([self.table(p) for p in points]))
        self.moving = (res[1:] != res[0]).reshape(2, n, -1).any(axis=(0, 1))
        self.moving_margins = (mar[1:] != mar[0]).reshape(2, n, -1).any(axis=(0, 1))
        two_h = 2 * self.steps
        jr = ((res[1 : n + 1] - res[n + 1 :]) / two_h[:, None]).T
        jm = ((mar[1 : n + 1] - mar[n + 1 :]) / two_h[:, None]).T
        self._at, self._values = x.copy(), (res[0], mar[0], jr, jm)
        return self._values


def _column_scale(initial: _F64) -> _F64:
    """``|initial|``, or for entries below a thousandth of the mean magnitude
    of their column's non-zero entries (zeros among them) that mean: a
    relative change of an entry that is zero, or nearly, means nothing."""
    scale = np.abs(initial)
    for c in range(initial.shape[1]):
        col = scale[:, c]
        typical = col[col > 0].mean() if col.any() else 1.0
        scale[:, c] = np.where(col >= 1e-3 * typical, col, typical)
    return scale


def _held(keep: Iterable[str] | ArrayLike, shape: tuple[int, ...]) -> NDArray[np.bool_]:
    """The entries ``keep`` holds: whole columns by name, or a boolean mask."""
    if isinstance(keep, np.ndarray) and keep.dtype == np.bool_:
        if keep.shape != shape:
            raise ValueError(f"keep: a mask must have shape {shape}, got {keep.shape}")
        return keep.copy()
    names = [keep] if isinstance(keep, str) else list(keep)  # type: ignore[arg-type]
    held = np.zeros(shape, dtype=bool)
    for name in names:
        if not isinstance(name, str) or name not in COLUMNS:
            raise ValueError(f"keep: unknown column {name!r}; the columns are {COLUMNS}")
        held[:, COLUMNS.index(name)] = True
    return held


def _bounds(
    initial: _F64, bounds: Mapping[str, tuple[ArrayLike | None, ArrayLike | None]] | None
) -> tuple[_F64, _F64]:
    links = initial.shape[0]
    lower = np.full(initial.shape, -np.inf)
    upper = np.full(initial.shape, np.inf)
    for name in _NON_NEGATIVE:
        lower[:, COLUMNS.index(name)] = 0.0
    for name, (lo, hi) in (bounds or {}).items():
        if name not in COLUMNS:
            raise ValueError(f"bounds: unknown column {name!r}; the columns are {COLUMNS}")
        c = COLUMNS.index(name)
        for side, value, out in (("lower", lo, lower), ("upper", hi, upper)):
            if value is None:
                continue
            arr = as_real(f"bounds[{name!r}]", value)
            try:
                out[:, c] = np.broadcast_to(arr, (links,))
            except ValueError:
                raise ValueError(
                    f"bounds[{name!r}]: the {side} bound must be a scalar or have shape "
                    f"({links},), got {arr.shape}"
                ) from None
        if np.any(np.isnan(lower[:, c]) | np.isnan(upper[:, c])):
            raise ValueError(f"bounds[{name!r}] must not be NaN")
        bad = np.flatnonzero(lower[:, c] > upper[:, c])
        if bad.size:
            k = int(bad[0])
            raise ValueError(
                f"bounds[{name!r}]: element {k} (link {k + 2}) has lower bound "
                f"{lower[k, c]} > upper bound {upper[k, c]}"
            )
    return lower, upper


def design_arm(
    arm: Arm,
    *,
    keep: Iterable[str] | ArrayLike = ("m", "a"),
    bounds: Mapping[str, tuple[ArrayLike | None, ArrayLike | None]] | None = None,
    weights: ArrayLike | None = None,
    margin: float = 0.0,
    maxiter: int = 500,
) -> Design[Arm]:
    """The nearest link table that the paper linearises, with rigid-body links.

    Minimises ``Σ w ((x − x0) / s)²`` over the link table's entries x
    (x0 the arm's, s their :attr:`Design.scale`, w ``weights``) subject to

    - the linearising conditions: (9), (11), (12), (14), (15) for the 3-DOF
      arm; (19)–(28) and ``I8t1 = I8t2`` for the six-axis arm (without the
      last, D depends on q6; docs/parallel_drive.md);
    - every link's triangle inequalities about its centre of mass (see
      ``physical_violations``), each at least ``margin``;
    - ``a4 = a2``, non-negative moments, masses and lengths, and ``bounds``;

    by SciPy's SLSQP with exact constraint Jacobians, then polishes the
    equalities by Gauss–Newton steps to rounding. The problem is not convex
    (``m ρ²`` terms), so this is the nearest design from the arm's own
    table, a local optimum.

    Parameters
    ----------
    arm : ParallelDriveArm or SixAxisArm
        The starting design; its ``I1a`` and ``g`` are kept (no condition
        involves them).
    keep : iterable of str, or array_like of bool, shape (L, 6), optional
        Columns held at the arm's values (default: masses and lengths, the
        arm's mass budget and geometry; ``()`` frees every entry), or a mask
        of the entries held.
    bounds : mapping, optional
        ``{column: (lower, upper)}``: absolute bounds, each a scalar, an
        ``(L,)`` array or None (no bound); they narrow the default
        non-negativity.
    weights : array_like, broadcastable to (L, 6), optional
        Non-negative weights of the squared relative changes (default 1).
    margin : float, optional
        The least slack of each triangle inequality (kg·m², default 0).
    maxiter : int, optional
        SLSQP's iteration limit.

    Returns
    -------
    Design
        The designed arm, its table, the changes, and whether every
        condition holds (``success``).

    Raises
    ------
    ImportError
        Without SciPy.
    ValueError
        For an unknown column in ``keep`` or ``bounds``, a mask of the wrong
        shape, bounds that cross,
        negative or non-finite weights, a negative ``margin``, or nothing
        left free.
    """
    try:
        from scipy.optimize import minimize  # type: ignore[import-untyped]
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("design_arm needs SciPy: pip install 'casing[design]'") from exc
    initial = arm.table()
    held = _held(keep, initial.shape)
    margin = float(margin)
    if not (np.isfinite(margin) and margin >= 0):
        raise ValueError(f"margin must be a finite non-negative inertia, got {margin}")
    free = ~held
    free[2, 5] = False  # a4 follows a2
    if not free.any():
        raise ValueError("nothing is free to change: keep holds every column")
    w = np.broadcast_to(as_real("weights", 1.0 if weights is None else weights), initial.shape)
    if not np.all(np.isfinite(w) & (w >= 0)):
        raise ValueError("weights must be finite and non-negative")
    lower, upper = _bounds(initial, bounds)
    scale = _column_scale(initial)
    problem = _Problem(initial, free, scale)
    x0 = np.clip(initial[free], lower[free], upper[free])
    inv = w[free] / scale[free] ** 2

    def cost(x: _F64) -> tuple[float, _F64]:
        d = x - initial[free]
        return float(np.sum(inv * d * d)), 2 * inv * d

    def scaled(norm: float) -> Callable[[_F64], tuple[float, _F64]]:
        def f(x: _F64) -> tuple[float, _F64]:
            value, gradient = cost(x)
            return value / norm, gradient / norm

        return f

    # Only the conditions that the free entries move go to SLSQP (it refuses
    # more equalities than variables, and a constant inequality that misses
    # by a rounding error stalls it); the rest must already hold.
    problem.evaluate(x0)
    moving, moving_margins = problem.moving.copy(), problem.moving_margins.copy()
    constraints: list[dict[str, Any]] = [
        {
            "type": "eq",
            "fun": lambda x: problem.evaluate(x)[0][moving],
            "jac": lambda x: problem.evaluate(x)[2][moving],
        },
        {
            "type": "ineq",
            "fun": lambda x: problem.evaluate(x)[1][moving_margins] - margin,
            "jac": lambda x: problem.evaluate(x)[3][moving_margins],
        },
    ]
    # SLSQP's tolerance is absolute on the cost. A design far from the
    # table (cost ≫ 1) stops short with "positive directional derivative
    # for linesearch"; it is restarted from there with the cost divided by
    # the cost reached, so that the tolerance becomes a relative one.
    iterations = 0
    norm = 1.0
    for _ in range(_RESTARTS + 1):
        result = minimize(
            scaled(norm),
            x0,
            jac=True,
            method="SLSQP",
            bounds=list(zip(lower[free], upper[free], strict=True)),
            constraints=constraints,
            options={"ftol": 1e-12, "maxiter": int(maxiter)},
        )
        iterations += int(result.nit)
        if result.success:
            break
        x0 = np.clip(result.x, lower[free], upper[free])
        norm = max(norm, cost(x0)[0])
    x = _polish(
        problem, np.clip(result.x, lower[free], upper[free]), lower[free], upper[free], margin
    )
    table = problem.table(x)
    designed = arm.from_table(table, I1a=arm.I1a, g=arm.g)
    residuals = designed.design_residuals()
    violations = designed.physical_violations()
    res, mar, _, _ = problem.evaluate(x)
    size = max(float(np.abs(initial).max()), float(np.abs(table).max()))
    holds = bool(
        np.abs(res).max() <= 1e-12 * size
        and mar.min() >= margin - 1e-12 * size
        and not violations
        and np.all(x >= lower[free])
        and np.all(x <= upper[free])
    )
    change = table - initial
    return Design(
        arm=designed,
        table=table,
        initial=initial,
        change=change,
        scale=scale,
        relative_change=change / scale,
        cost=cost(x)[0],
        residuals=residuals,
        violations=violations,
        success=bool(result.success) and holds,
        message=str(result.message),
        iterations=iterations,
    )


def _polish(problem: _Problem, x: _F64, lower: _F64, upper: _F64, margin: float) -> _F64:
    """Least-norm Gauss–Newton steps that drive the equality residuals, and
    the triangle margins that are active (within 1e-9 of ``margin``), to
    rounding, moving only the entries that are not at a bound."""
    size = float(np.abs(problem.initial).max())
    res, mar, _, _ = problem.evaluate(x)
    active = mar - margin <= 1e-9 * size
    best, best_gap = x, np.inf
    for _ in range(8):
        res, mar, jr, jm = problem.evaluate(x)
        gap = np.concatenate([res, (mar - margin)[active]])
        worst = float(np.abs(gap).max(initial=0.0))
        if worst < best_gap:
            best, best_gap = x, worst
        if worst <= _POLISH_RTOL * size:
            break
        jac = np.vstack([jr, jm[active]])
        inside = (x > lower + 1e-12 * size) & (x < upper - 1e-12 * size)
        step = np.zeros_like(x)
        step[inside], *_ = np.linalg.lstsq(jac[:, inside], gap, rcond=None)
        x = np.clip(x - step, lower, upper)
    return best
