"""Batches of work on the workers of a ``dask.distributed`` cluster.

``map_batches`` cuts the leading axis of its input into batches, submits
one task per batch and gathers the results in order. A worker that dies
mid-sweep loses only its running tasks: the scheduler runs them again on
another worker (a task is given up only after it has been on
``distributed.scheduler.allowed-failures`` dying workers, default 3), and a
task that raises is retried ``retries`` times. The functions run are
deterministic, so a re-run gives the same bits and the gathered result is
the local one's.

``geometry_study`` is the worked case: many designs, each built in the
worker from a row of parameters, evaluated over one set of poses.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from casing._arrays import as_real, is_lazy
from casing.geometry import Geometry
from casing.kinematics import Constraint
from casing.manipulability import Inputs, manipulability


def _concatenate(results: Sequence[Any]) -> Any:
    """Arrays joined along axis 0; mappings of arrays joined key by key;
    anything else left as the list."""
    if results and all(isinstance(r, np.ndarray) for r in results):
        return np.concatenate(results, axis=0)
    if results and all(isinstance(r, Mapping) for r in results):
        keys = list(results[0])
        return {k: _concatenate([r[k] for r in results]) for k in keys}
    return list(results)


@dataclass(frozen=True)
class _Call:
    """``fn(batch, *args, **kwargs)``: what one task runs (it pickles)."""

    fn: Callable[..., Any]
    args: tuple[Any, ...]
    kwargs: Mapping[str, Any]

    def __call__(self, batch: Any) -> Any:
        return self.fn(batch, *self.args, **self.kwargs)


def _batches(n: int, batch: int) -> list[slice]:
    if not isinstance(batch, (int, np.integer)) or isinstance(batch, bool) or batch < 1:
        raise ValueError(f"batch must be a positive int, got {batch!r}")
    return [slice(i, min(i + int(batch), n)) for i in range(0, n, int(batch))]


def map_batches(
    client: Any,
    fn: Callable[..., Any],
    items: Any,
    *,
    batch: int,
    args: Sequence[Any] = (),
    kwargs: Mapping[str, Any] | None = None,
    retries: int = 2,
    combine: Callable[[list[Any]], Any] | None = None,
) -> Any:
    """``fn(items[i:i + batch], *args, **kwargs)`` for every batch, on the
    cluster's workers, results in the order of ``items``.

    Parameters
    ----------
    client : distributed.Client or None
        The cluster (``distributed.Client(address)``); None runs the batches
        here, one after the other, through the same code path.
    fn : callable
        Run once per batch; it and its arguments must pickle
        (cloudpickle: closures and lambdas do).
    items : ndarray or sequence, length D
        Sliced along its first axis (a NumPy array or a list).
    batch : int
        Items per task. Each task should last long enough (≳ 0.1 s) to
        amortise the scheduling (a few milliseconds per task).
    args, kwargs
        Passed to every call (sent with every task: give a large array once
        with ``client.scatter(x, broadcast=True)`` and pass the future).
    retries : int
        Times a task that raises is run again before the error propagates.
    combine : callable(list) -> object, optional
        Joins the per-batch results (in order). Default: arrays
        concatenated along axis 0, mappings of arrays key by key, else the
        list.

    Returns
    -------
    object
        ``combine`` of the results.

    Raises
    ------
    TypeError
        ``items`` is a dask collection (pass a NumPy array or a list), or
        ``fn`` is not callable.
    ValueError
        ``batch`` is not a positive int.
    """
    if is_lazy(items):
        raise TypeError(
            "items is a dask collection; map_batches sends slices of a NumPy array or a "
            "list to the workers: pass items.compute() or build the inputs in fn"
        )
    if not callable(fn):
        raise TypeError(f"fn must be callable, got {type(fn).__name__}")
    call = _Call(fn, tuple(args), dict(kwargs or {}))
    cuts = _batches(len(items), batch)
    if client is None:
        results = [call(items[s]) for s in cuts]
    else:
        token = uuid.uuid4().hex
        name = getattr(fn, "__name__", "fn")
        futures = [
            client.submit(
                call,
                items[s],
                key=f"casing-{name}-{token}-{k}",
                retries=retries,
                pure=False,
            )
            for k, s in enumerate(cuts)
        ]
        results = client.gather(futures)
    return (combine or _concatenate)(results)


@dataclass(frozen=True)
class _Each:
    """``[fn(x) for x in batch]``: a batch of single evaluations."""

    fn: Callable[[Any], Any]

    def __call__(self, batch: Sequence[Any]) -> list[Any]:
        return [self.fn(x) for x in batch]


def _flatten(results: list[list[Any]]) -> list[Any]:
    return [x for r in results for x in r]


class ClientMap:
    """A map-like callable over a cluster: ``ClientMap(client, batch)(fn,
    iterable)`` is ``list(map(fn, iterable))`` computed in batches on the
    workers (``map_batches``), in order.

    It is what optimisers that evaluate a population at once take as their
    parallel map, e.g. ``scipy.optimize.differential_evolution(...,
    workers=ClientMap(client, 4), updating="deferred")``.
    """

    def __init__(self, client: Any, batch: int = 1, retries: int = 2) -> None:
        self.client, self.batch, self.retries = client, batch, retries

    def __call__(self, fn: Callable[[Any], Any], iterable: Any) -> list[Any]:
        items = list(iterable)
        if not items:
            return []
        out: list[Any] = map_batches(
            self.client,
            _Each(fn),
            items,
            batch=self.batch,
            retries=self.retries,
            combine=_flatten,
        )
        return out


def _evaluate_designs(
    params: NDArray[np.float64],
    build: Callable[[NDArray[np.float64]], Geometry],
    poses: NDArray[np.float64],
    constraint: Constraint,
    inputs: Inputs,
    threads: int | None,
) -> dict[str, NDArray[Any]]:
    """The measures of each design of a batch (one row of ``params`` each)
    over ``poses``: arrays of shape ``(len(params),) + poses.shape[:-1]``."""
    out: dict[str, list[NDArray[Any]]] = {}
    for row in params:
        m = manipulability(build(row), poses, constraint=constraint, inputs=inputs, threads=threads)
        values = {"reachable": m.reachable, "singular": m.singular}
        for part in ("trans", "rot"):
            pm = getattr(m, part)
            values[f"{part}_volume"] = pm.volume
            values[f"{part}_isotropy"] = pm.isotropy
        for k, v in values.items():
            out.setdefault(k, []).append(np.asarray(v))
    return {k: np.stack(v) for k, v in out.items()}


def geometry_study(
    client: Any,
    build: Callable[[NDArray[np.float64]], Geometry],
    params: ArrayLike,
    poses: ArrayLike,
    *,
    batch: int = 16,
    constraint: Constraint = "exact",
    inputs: Inputs = "fixed-l5",
    threads: int | None = None,
    retries: int = 2,
) -> xr.Dataset:
    """The manipulability of many designs over one set of poses, batches of
    designs on the workers.

    Parameters
    ----------
    client : distributed.Client or None
        None evaluates here (the local path; the results are bitwise the same).
    build : callable(row) -> Geometry
        Builds a design from one row of ``params``, in the worker.
    params : array_like, shape (D, k)
        One row of design parameters per design.
    poses : array_like, shape (n, 4)
        ``(z, roll, pitch, yaw)`` (m, rad), the same for every design.
    batch : int
        Designs per task.
    constraint, inputs, threads
        As in ``casing.manipulability`` (``threads``: the native pool of each
        worker, see docs/architecture.md).
    retries : int
        As in ``map_batches``.

    Returns
    -------
    xarray.Dataset
        Dims ``("design", "pose")``: ``reachable``, ``singular``,
        ``<part>_volume`` and ``<part>_isotropy``; the parameters as the
        variable ``params`` (``("design", "param")``), the poses as
        ``poses`` (``("pose", "coordinate")``).
    """
    p = np.array(as_real("params", params), dtype=np.float64)
    if p.ndim != 2 or len(p) == 0:
        raise ValueError(f"params must have shape (D, k) with D >= 1, got {p.shape}")
    q = np.array(as_real("poses", poses), dtype=np.float64)
    if q.ndim != 2 or q.shape[-1] != 4:
        raise ValueError(f"poses must have shape (n, 4), got {q.shape}")
    if not callable(build):
        raise TypeError(f"build must be callable as build(row) -> Geometry, got {build!r}")
    d = map_batches(
        client,
        _evaluate_designs,
        p,
        batch=batch,
        args=(build, q, constraint, inputs, threads),
        retries=retries,
    )
    data: dict[str, Any] = {k: (("design", "pose"), v) for k, v in d.items()}
    data["params"] = (("design", "param"), p)
    data["poses"] = (("pose", "coordinate"), q)
    coords = {"coordinate": ["z", "roll", "pitch", "yaw"]}
    return xr.Dataset(data, coords=coords, attrs={"source": "casing.dask.geometry_study"})
