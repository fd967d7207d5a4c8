"""A batch of designs over one workspace grid, reduced natively (docs/model.md).

Each design is evaluated over the whole grid by the grid's own kernel, in
parallel, and reduced as it goes to the numbers of ``GridSummary``: memory
is proportional to the number of designs, never to designs × poses, and
each design's numbers are, bit for bit, those of
``manipulability_grid(family.geometry(values[d]), ...).summary()`` with the
same options.

A family of a ``Mechanism`` (any kind) is swept design by design: each
design's grid over the task's axes (named as its coordinates, ``x=``,
``yaw=``) is the native ``casing.manipulability_grid`` of that design,
reduced natively to the same numbers as soon as it is computed, so that
memory is one design's grid at a time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, refuse_lazy
from casing._display import ShortRepr, describe_array
from casing._memory import check_fits, fewer_values
from casing.capability import CAPABILITY_REDUCTIONS, capability_summary
from casing.design import machine_sweep
from casing.design.family import Family
from casing.geometry import Geometry
from casing.grid import (
    DEFAULT_AXES,
    REDUCTIONS,
    Ranges,
    check_ranges,
    reduction_unit,
    workspace_axes,
)
from casing.kinematics import Constraint
from casing.manipulability import Inputs, mechanism_inputs
from casing.mechanism import Mechanism

if TYPE_CHECKING:  # pragma: no cover
    import xarray

OnInvalid = Literal["raise", "nan"]


def _unit(name: str) -> str:
    return reduction_unit(name)


@dataclass(frozen=True, repr=False)
class DesignSweep(ShortRepr):
    """The reductions of a batch of designs (see ``GridSummary`` for each).

    Attributes
    ----------
    family : Family
    values : ndarray, shape (D, len(family.params))
        The designs' parameter values.
    reductions : ndarray, shape (D, len(REDUCTIONS))
        Column ``k`` is reduction ``REDUCTIONS[k]``; also ``sweep[name]``
        (shape ``(D,)``). NaN for an invalid design.
    valid : ndarray of bool, shape (D,)
        False for a design that is not a valid geometry (with
        ``invalid="nan"``).
    errors : tuple of (str or None)
        Why each invalid design is invalid.
    z, roll, pitch, yaw : ndarray
        The workspace grid's axes (m, rad); for a machine whose task lacks
        one of them (a 3-RPS's yaw), an empty array.
    by_z : ndarray or None, shape (D, len(z), len(REDUCTIONS))
        With ``by_z=True``: the reductions per z value.
    ranges : Ranges or None
        The fixed ranges of ``mean_index``.
    axes : dict of str to ndarray
        Every grid axis by name in the task's order (``z``, ``roll``,
        ``pitch``, ``yaw`` for a geometry; a mechanism's coordinates).
    units : dict of str to str
        Their units (``"m"``, ``"rad"``).
    capability : ndarray or None, shape (D, len(CAPABILITY_REDUCTIONS))
        With ``capability=True``: what each design delivers over the grid's
        feasible poses (``casing.capability_summary``); also ``sweep[name]``.
    """

    family: Family[Any]
    values: NDArray[np.float64]
    reductions: NDArray[np.float64]
    valid: NDArray[np.bool_]
    errors: tuple[str | None, ...]
    z: NDArray[np.float64]
    roll: NDArray[np.float64]
    pitch: NDArray[np.float64]
    yaw: NDArray[np.float64]
    by_z: NDArray[np.float64] | None = None
    ranges: Ranges | None = None
    axes: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.axes:
            four = {"z": self.z, "roll": self.roll, "pitch": self.pitch, "yaw": self.yaw}
            object.__setattr__(self, "axes", four)
        if not self.units:
            units = {n: "m" if n in ("x", "y", "z") else "rad" for n in self.axes}
            object.__setattr__(self, "units", units)

    capability: NDArray[np.float64] | None = None

    def _repr_title(self) -> str:
        shape = tuple(len(a) for a in self.axes.values())
        params = ", ".join(self.family.params)
        return f"DesignSweep of {len(self.values)} designs of ({params}) over a grid {shape}"

    def _repr_rows(self) -> list[tuple[str, str]]:
        out = [(p, describe_array(self.values[:, j])) for j, p in enumerate(self.family.params)]
        out.append(("valid", describe_array(self.valid)))
        for k, name in enumerate(REDUCTIONS):
            unit = reduction_unit(name)
            text = describe_array(self.reductions[:, k])
            out.append((name, text + ("" if unit == "1" else f" {unit}")))
        if self.capability is not None:
            for k, name in enumerate(CAPABILITY_REDUCTIONS):
                unit = reduction_unit(name)
                text = describe_array(self.capability[:, k])
                out.append((name, text + ("" if unit == "1" else f" {unit}")))
        if self.by_z is not None:
            out.append(("by_z", describe_array(self.by_z)))
        if self.ranges is not None:
            out.append(("ranges", "fixed (trans, rot)"))
        return out

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        """Reduction ``name`` of every design, shape ``(D,)`` (also the
        capability reductions of a sweep with ``capability=True``)."""
        if self.capability is not None and name in CAPABILITY_REDUCTIONS:
            found: NDArray[np.float64] = self.capability[:, CAPABILITY_REDUCTIONS.index(name)]
            return found
        if name not in REDUCTIONS:
            raise KeyError(f"unknown reduction {name!r}; expected one of {REDUCTIONS}")
        out: NDArray[np.float64] = self.reductions[:, REDUCTIONS.index(name)]
        return out

    def best(self, name: str) -> int:
        """Index of the design with the largest finite ``name`` (the first on a tie)."""
        v = self[name]
        if not np.isfinite(v).any():
            raise ValueError(f"no design has a finite {name}")
        return int(np.argmax(np.where(np.isfinite(v), v, -np.inf)))

    def to_xarray(self) -> xarray.Dataset:
        """The sweep as an ``xarray.Dataset`` with the dimension ``design``
        (and ``z`` for ``by_z``): one variable per reduction, named with
        ``_`` for ``.`` (``rot_gci``), the parameters as coordinates along
        ``design`` (named as given, ``E.x``), ``valid`` and the axes as
        attributes. Needs xarray (``pip install "casing[xarray]"``)."""
        try:
            import xarray as xr
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_xarray() needs xarray: pip install 'casing[xarray]' (or pip install xarray)"
            ) from None
        data: dict[str, Any] = {"valid": (("design",), self.valid)}
        for k, name in enumerate(REDUCTIONS):
            var = name.replace(".", "_")
            data[var] = (("design",), self.reductions[:, k], {"units": _unit(name)})
            if self.by_z is not None:
                data[f"{var}_by_z"] = (("design", "z"), self.by_z[:, :, k], {"units": _unit(name)})
        if self.capability is not None:
            for k, name in enumerate(CAPABILITY_REDUCTIONS):
                var = name.replace(".", "_")
                data[var] = (("design",), self.capability[:, k], {"units": reduction_unit(name)})
        coords: dict[str, Any] = {
            p: (("design",), self.values[:, j]) for j, p in enumerate(self.family.params)
        }
        coords["design"] = ("design", np.arange(len(self.values)))
        if self.by_z is not None:
            coords["z"] = ("z", self.z, {"units": "m"})
        attrs: dict[str, Any] = {
            "source": "casing.design_sweep",
            "params": list(self.family.params),
            "base_values": self.family.base_values.tolist(),
            **{name: a.tolist() for name, a in self.axes.items()},
        }
        if self.ranges is not None:
            attrs["trans_ranges"] = list(self.ranges[0])
            attrs["rot_ranges"] = list(self.ranges[1])
        return xr.Dataset(data, coords=coords, attrs=attrs)


def design_values(family: Family[Any], values: ArrayLike) -> NDArray[np.float64]:
    """``values`` as a ``(D, len(family.params))`` float64 array (a 1-D array
    is one design, or, for a one-parameter family, one value per design)."""
    return np.array(_values_view(family, values), dtype=np.float64)


def _values_view(family: Family[Any], values: ArrayLike) -> NDArray[np.float64]:
    """``values`` as ``design_values`` shapes it, without a copy of a float64 array."""
    v = as_real("values", values)
    p = len(family.params)
    if v.ndim == 1:
        v = v.reshape(-1, 1) if p == 1 else v.reshape(1, -1)
    if v.ndim != 2 or v.shape[1] != p:
        raise ValueError(
            f"values must have shape (designs, {p}), one column per parameter "
            f"({', '.join(family.params)}), got {np.shape(values)}"
        )
    return v


#: Bytes a sweep holds per design (measured: 1.8-1.9 kB on the caller's
#: machine, the geometry built and kept for the workers, its streamed
#: tallies, its reductions and its entry of the result), per design and
#: parameter (the copies of the values), per design and z value with
#: ``by_z``, per design on the caller with a Dask ``client`` (its reductions
#: only), and per axis value (the axes' copies, and each angle's sine and
#: cosine).
SWEEP_BYTES: dict[str, int] = {
    "design": 2560,
    "parameter": 32,
    "z value": 512,
    "client design": 512,
    "axis value": 64,
}


def sweep_bytes(
    designs: int,
    params: int,
    axes: dict[str, int],
    *,
    by_z: bool = False,
    client: bool = False,
) -> dict[str, int]:
    """The memory a design sweep holds, by part (bytes; see ``SWEEP_BYTES``).

    Parameters
    ----------
    designs, params : int
        Rows and columns of ``values``.
    axes : dict of str to int
        The number of values of each grid axis (``z``, ``roll``, ``pitch``,
        ``yaw`` and, if given, ``l5``).
    by_z, client : bool
        As given to ``design_sweep`` (``client``: one was given).

    Returns
    -------
    dict of str to int
        ``"designs"``, ``"per-z reductions"`` and ``"workspace axes"``.
    """
    per = SWEEP_BYTES["client design" if client else "design"]
    nz = axes.get("z", 1)
    return {
        "designs": designs * (per + params * SWEEP_BYTES["parameter"]),
        "per-z reductions": designs * nz * SWEEP_BYTES["z value"] if by_z else 0,
        "workspace axes": sum(axes.values()) * SWEEP_BYTES["axis value"],
    }


def _size(name: str, value: object) -> int:
    """Elements of an array_like, from its shape (never a copy); 0 for what
    is not an array (its conversion reports it)."""
    refuse_lazy(name, value)
    try:
        return int(np.size(value))  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return 0


def axis_counts(axes: dict[str, object]) -> dict[str, int]:
    """The number of values of each grid axis given (array_like, or None for
    the default workspace's; an ``l5`` of None is left out), from the shapes
    alone: a broadcast view is never copied."""
    defaults = {name: n for name, _, _, n, _ in DEFAULT_AXES}
    return {
        name: defaults[name] if value is None else _size(name, value)
        for name, value in axes.items()
        if value is not None or name in defaults
    }


def sweep_advice(designs: int, counts: dict[str, int]) -> dict[str, str]:
    """What to reduce for each part of ``sweep_bytes``."""
    return {
        "designs": f"give fewer designs (rows of values: {designs:,})",
        "per-z reductions": "give by_z=False or fewer z values",
        "workspace axes": fewer_values(counts.items()),
    }


def design_sweep(
    family: Family[Any],
    values: ArrayLike,
    *,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: ArrayLike | None = None,
    constraint: Constraint = "exact",
    inputs: Inputs | Literal["legs", "with-guides"] = "fixed-l5",
    ranges: Ranges | None = None,
    by_z: bool = False,
    invalid: OnInvalid = "raise",
    threads: int | None = None,
    progress: Callable[[int, int], object] | None = None,
    client: Any = None,
    batch: int | None = None,
    capability: bool = False,
    **task_axes: ArrayLike,
) -> DesignSweep:
    """The reductions of every design of ``values`` over a workspace grid.

    Parameters
    ----------
    family : Family
    values : array_like, shape (D, len(family.params))
        One design per row (see ``design_values`` for 1-D input).
    z, roll, pitch, yaw : array_like, scalar or 1-D, optional
        The workspace grid (m, rad), as in ``manipulability_grid``; an axis
        left out is the default workspace's.
    l5 : float or array_like (1-D), optional
        As in ``manipulability_grid`` (not ``"best"``).
    constraint, inputs : str
        As in ``manipulability_grid``.
    ranges : Ranges, optional
        Fixed normalisation ranges for ``mean_index`` (``grid_ref.ranges``);
        without them ``mean_index`` is NaN (a per-design normalisation would
        not compare designs).
    by_z : bool
        Also the reductions per z value.
    invalid : {"raise", "nan"}
        A design that is not a valid geometry (a stroke with min > max, say):
        raise ``ValueError`` naming its row, or give it NaN reductions and
        ``valid = False`` (what an optimiser wants).
    threads : int, optional
        Worker threads; results do not depend on it.
    progress : callable(done, total), optional
        Called with pose evaluations done about every million; Ctrl-C
        interrupts there (``KeyboardInterrupt``), an exception of
        ``progress`` stops the sweep and propagates. Not with ``client``.
    client : distributed.Client, optional
        Runs the designs on a Dask cluster (the ``dask`` extra), ``batch``
        designs per task, each task a native sweep on its worker using
        ``threads`` native threads there (docs/architecture.md, "Scale-out
        on Dask"); a task whose worker dies is run again elsewhere. The
        result is bitwise the local one: each design is reduced on its own,
        whatever the batch.
    batch : int, optional
        Designs per task with ``client`` (default: the designs split into
        about four tasks per worker).
    **task_axes : array_like
        For a family of a ``Mechanism``: the grid's axes named by its task
        coordinates (``x=``, ``y=``, ... for a hexapod; with ``z``, ``roll``,
        ``pitch`` and ``yaw`` above), every one required, a scalar an axis
        of one value (m, rad). Such a sweep runs design by design, each
        design's grid on the native mechanism kernel (``threads`` workers),
        reduced at once (``casing.design.machine_sweep``); ``inputs`` is
        ``"legs"`` (or ``"fixed-l5"``) or ``"with-guides"`` (``"with-l5"``),
        ``constraint`` applies to a casing-oscillator only, and ``l5``,
        ``client`` and ``batch`` are refused. ``by_z`` needs a ``z``
        coordinate.
    capability : bool
        Also what each design delivers (``casing.capability_summary``: the
        feasible fraction, the smallest torque, push and pull capability
        and stiffness per part over the feasible poses, from the family's
        actuator data), in ``DesignSweep.capability``; each design one
        native pass (the grid's capability fields; for a family of a
        ``Mechanism``, ``capability_summary`` of each design over its task
        axes, the torque NaN for a kind without one). Not with ``client`` or
        an l5 axis.

    Returns
    -------
    DesignSweep

    Raises
    ------
    ValueError
        Bad values (shape, non-finite, invalid design with
        ``invalid="raise"``), axes, ranges or options.
    TypeError
        ``family`` is not a ``Family``, or ``progress`` is not callable.
    MemoryError
        The sweep would not fit in the memory available
        (``casing.available_memory()``; computed from the shapes of
        ``values`` and the axes before anything is copied, see
        ``sweep_bytes``): the message gives the GB needed and what to reduce.
    """
    if not isinstance(family, Family):
        raise TypeError(f"family must be a casing.design.Family, got {type(family).__name__}")
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable as progress(done, total)")
    view = _values_view(family, values)
    n = len(view)
    if isinstance(family.base, Mechanism):
        machine_axes: dict[str, Any] = {
            **{
                k: v
                for k, v in (("z", z), ("roll", roll), ("pitch", pitch), ("yaw", yaw))
                if v is not None
            },
            **task_axes,
        }
        found = _mechanism_sweep(
            family,
            view,
            machine_axes,
            l5=l5,
            constraint=constraint,
            inputs=inputs,
            ranges=ranges,
            by_z=by_z,
            invalid=invalid,
            threads=threads,
            progress=progress,
            client=client,
            batch=batch,
        )
        if not capability:
            return found
        rows = np.full((n, len(CAPABILITY_REDUCTIONS)), np.nan)
        for k in np.flatnonzero(found.valid):
            s = capability_summary(
                family.geometry(found.values[k]),
                inputs=inputs,
                constraint=constraint,
                threads=threads,
                **machine_axes,
            )
            rows[k] = [s[name] for name in CAPABILITY_REDUCTIONS]
        return replace(found, capability=rows)
    if task_axes:
        raise TypeError(
            f"design_sweep() got an unexpected keyword argument {next(iter(task_axes))!r} "
            "(a task axis of a Mechanism family)"
        )
    counts = axis_counts({"z": z, "roll": roll, "pitch": pitch, "yaw": yaw, "l5": l5})
    check_fits(
        f"the sweep of {n:,} design{'' if n == 1 else 's'}",
        sweep_bytes(n, len(family.params), counts, by_z=by_z, client=client is not None),
        sweep_advice(n, counts),
    )
    v = np.array(view, dtype=np.float64)
    axes = workspace_axes(z, roll, pitch, yaw)
    l5_axis = None if l5 is None else np.array(as_real("l5", l5), dtype=np.float64)
    r = check_ranges(ranges)
    task = _Task(
        family.base, tuple(family.params), axes, l5_axis, constraint, cast(Inputs, inputs), r, by_z
    )
    if client is None:
        if batch is not None:
            raise ValueError("batch= is the designs per task of a client=: give a client")
        d = task(v, invalid, threads, progress)
    else:
        if progress is not None:
            raise ValueError("progress= is not called with client= (use the Dask dashboard)")
        d = _on_client(client, task, v, invalid, threads, batch)
    cap = None
    if capability:
        if client is not None or (l5_axis is not None and l5_axis.ndim != 0):
            raise ValueError("capability=True: not with client= or an l5 axis")
        at = None if l5_axis is None else float(l5_axis)
        cap = np.full((n, len(CAPABILITY_REDUCTIONS)), np.nan)
        for k in np.flatnonzero(d["valid"]):
            s = capability_summary(
                family.geometry(v[k]),
                **axes,
                l5=at,
                inputs=cast(Inputs, inputs),
                constraint=constraint,
                threads=threads,
            )
            cap[k] = [s[name] for name in CAPABILITY_REDUCTIONS]
    return DesignSweep(
        family=family,
        values=v,
        reductions=d["values"],
        valid=d["valid"],
        errors=tuple(d["errors"]),
        by_z=d.get("by_z"),
        ranges=r,
        z=axes["z"],
        roll=axes["roll"],
        pitch=axes["pitch"],
        yaw=axes["yaw"],
        capability=cap,
    )


def _mechanism_sweep(
    family: Family[Any],
    view: NDArray[np.float64],
    given: dict[str, ArrayLike],
    *,
    l5: ArrayLike | None,
    constraint: str,
    inputs: str,
    ranges: Ranges | None,
    by_z: bool,
    invalid: OnInvalid,
    threads: int | None,
    progress: Callable[[int, int], object] | None,
    client: Any,
    batch: int | None,
) -> DesignSweep:
    """``design_sweep`` of a family of a Mechanism (see its docs)."""
    refused = {"l5": l5, "client": client, "batch": batch}
    for name, value in refused.items():
        if value is not None:
            raise ValueError(f"{name}: only for a family of a casing.Geometry, not a Mechanism")
    machine: Mechanism = family.base
    if constraint not in _casing.CONSTRAINTS:
        raise ValueError(
            f"constraint must be one of {tuple(_casing.CONSTRAINTS)}, got {constraint!r}"
        )
    machine_inputs = mechanism_inputs(inputs)
    machine.native().inputs(machine_inputs)  # the option checked once, not per design
    r = check_ranges(ranges)
    # The designs' own memory checked before values is copied (a broadcast
    # view of many designs would otherwise fail in NumPy's allocator); the
    # whole sweep, grids included, is checked once the task axes are known.
    check_fits(
        f"the sweep of {len(view):,} design{'' if len(view) == 1 else 's'}",
        sweep_bytes(len(view), len(family.params), {}, by_z=False),
        sweep_advice(len(view), {}),
    )
    v = np.array(view, dtype=np.float64)
    bad = np.argwhere(~np.isfinite(v))
    if bad.size:
        row, col = (int(x) for x in bad[0])
        raise ValueError(f"values[{row}, {col}] is {v[row, col]}; it must be finite")
    d = machine_sweep.sweep(
        family,
        v,
        given,
        constraint=constraint,
        inputs=machine_inputs,
        ranges=r,
        by_z=by_z,
        invalid=invalid,
        threads=threads,
        progress=progress,
        design_bytes=lambda counts: sweep_bytes(len(v), len(family.params), counts, by_z=by_z),
    )
    axes = d["axes"]
    empty = np.zeros(0)
    return DesignSweep(
        family=family,
        values=v,
        reductions=d["values"],
        valid=d["valid"],
        errors=tuple(d["errors"]),
        by_z=d.get("by_z"),
        ranges=r,
        axes=axes,
        units=dict(zip(machine.coordinates, machine.units, strict=True)),
        z=axes.get("z", empty),
        roll=axes.get("roll", empty),
        pitch=axes.get("pitch", empty),
        yaw=axes.get("yaw", empty),
    )


@dataclass(frozen=True)
class _Task:
    """A native sweep of rows of designs (pickled to Dask workers)."""

    base: Geometry
    params: tuple[str, ...]
    axes: dict[str, NDArray[np.float64]]
    l5: NDArray[np.float64] | None
    constraint: Constraint
    inputs: Inputs
    ranges: Ranges | None
    by_z: bool

    def __call__(
        self,
        rows: NDArray[np.float64],
        invalid: OnInvalid,
        threads: int | None,
        progress: Callable[[int, int], object] | None = None,
    ) -> dict[str, Any]:
        d: dict[str, Any] = _casing.design_sweep(
            self.base.native(),
            list(self.params),
            rows,
            self.axes["z"],
            self.axes["roll"],
            self.axes["pitch"],
            self.axes["yaw"],
            self.l5,
            self.constraint,
            self.inputs,
            self.ranges,
            self.by_z,
            invalid,
            threads,
            progress,
        )
        return d


def _on_client(
    client: Any,
    task: _Task,
    v: NDArray[np.float64],
    invalid: OnInvalid,
    threads: int | None,
    batch: int | None,
) -> dict[str, Any]:
    """``task`` over the rows of ``v`` on a Dask cluster, in order."""
    # The dask extra is needed only here; casing.dask does not import casing.design.
    from casing.dask.batches import map_batches

    if batch is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        batch = max(1, -(-len(v) // (4 * workers)))
    parts = map_batches(
        client,
        _run_rows,
        v,
        batch=batch,
        args=(task, threads),
        combine=list,
    )
    d: dict[str, Any] = {
        "values": np.concatenate([p["values"] for p in parts]),
        "valid": np.concatenate([p["valid"] for p in parts]),
        "errors": [e for p in parts for e in p["errors"]],
    }
    if task.by_z:
        d["by_z"] = np.concatenate([p["by_z"] for p in parts])
    bad = np.flatnonzero(~d["valid"])
    if invalid == "raise" and bad.size:
        k = int(bad[0])
        raise ValueError(f"values[{k}]: {d['errors'][k]}")
    return d


def _run_rows(rows: NDArray[np.float64], task: _Task, threads: int | None) -> dict[str, Any]:
    """One batch on a worker: invalid designs are reported, not raised, so
    that the caller names the row of the whole batch."""
    return task(rows, "nan", threads)
