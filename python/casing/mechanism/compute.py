"""Inverse kinematics, the platform's pose, Jacobians, measures and grids
of any :class:`~casing.mechanism.Mechanism` (docs/model.md).

Poses are rows of the machine's task coordinates, ``(..., N)`` in the
order of ``mechanism.coordinates``; results keep the leading shape.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real
from casing._display import ShortRepr, describe_array
from casing.mechanism.actuators import CAPABILITY_ATTRS
from casing.mechanism.model import Mechanism
from casing.mechanism.summary import PART_UNITS, GridSummary, check_by_z, summarize

if TYPE_CHECKING:
    import xarray


def check_mechanism(machine: object) -> Mechanism:
    """``machine`` itself, or a TypeError."""
    if not isinstance(machine, Mechanism):
        raise TypeError(f"machine must be a casing.Mechanism, got {type(machine).__name__}")
    return machine


def _poses(machine: Mechanism, poses: ArrayLike) -> NDArray[np.float64]:
    p = as_real("poses", poses)
    n = machine.legs
    if p.ndim == 0 or p.shape[-1] != n:
        names = ", ".join(machine.coordinates)
        raise ValueError(f"poses must have shape (..., {n}) as ({names}), got {p.shape}")
    return p


def _batch(
    machine: Mechanism,
    what: str,
    poses: ArrayLike,
    inputs: str,
    constraint: str | None,
    threads: int | None,
) -> dict[str, NDArray[Any]]:
    m = check_mechanism(machine)
    p = _poses(m, poses)
    d: dict[str, NDArray[Any]] = _casing.mechanism_batch(
        m.native(), what, p, inputs, "exact" if constraint is None else constraint, threads
    )
    return d


def inverse_kinematics(
    machine: Mechanism, poses: ArrayLike, *, threads: int | None = None
) -> NDArray[np.float64]:
    """Leg lengths ``L_i = |p + R b_i − B_i|`` at every pose.

    Parameters
    ----------
    machine : Mechanism
    poses : array_like, shape (..., N)
        Task coordinates in the order ``machine.coordinates`` (m, rad).
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    ndarray, shape (..., N)
        Lengths (m); NaN where the task cannot place the platform (a 3-RPS
        pose whose parasitic motion was not found).

    Raises
    ------
    ValueError
        A wrong last axis, a non-finite value (the message names ``poses``
        and the index), a casing-line tilt of 90° or more, a zero-length leg.
    TypeError
        ``machine`` not a Mechanism, or a non-numeric dtype.
    """
    return _batch(machine, "inverse_kinematics", poses, "legs", None, threads)["lengths"]


def platform_pose(
    machine: Mechanism, poses: ArrayLike, *, threads: int | None = None
) -> NDArray[np.float64]:
    """The platform's full pose ``(x, y, z, roll, pitch, yaw)`` at every pose
    of the task, parasitic components included (``R = Rz(yaw) Ry(pitch)
    Rx(roll)``, ``(x, y, z)`` the platform origin).

    Parameters
    ----------
    machine : Mechanism
    poses : array_like, shape (..., N)
        Task coordinates in the order ``machine.coordinates``.
    threads : int, optional

    Returns
    -------
    ndarray, shape (..., 6)
        m and rad; NaN rows where the task could not place the platform.
    """
    return _batch(machine, "platform_pose", poses, "legs", None, threads)["pose"]


@dataclass(frozen=True, repr=False)
class MechanismJacobians(ShortRepr):
    """The Jacobians of a mechanism for a batch of poses of leading shape ``...``.

    ``e`` is the task velocity (the twist ``(v, ω)`` for a hexapod, ``(ż, ω)``
    for the casing line, ``(ż, roll̇, pitcḣ)`` for a 3-RPS), ``L̇`` the input
    rates (the legs, then a guide's rate with ``inputs="with-guides"``).
    ``J_v``, ``J_T`` and ``J_R`` are NaN where ``singular`` or not ``solved``.

    Attributes
    ----------
    J_b : ndarray, shape (..., N, 6)
        Row i: ``[l_iᵀ, (R b_i × l_i)ᵀ]`` (m, m²).
    G : ndarray, shape (..., 6, N)
        The twist basis, ``(v, ω) = G e``.
    J_omega : ndarray, shape (..., N, N)
        ``J_b G``.
    J_v : ndarray, shape (..., N, C)
        ``J_omega⁻¹ J_a``: ``e = J_v L̇``.
    J_T : ndarray, shape (..., 3, C)
        ``(G J_v)[0:3]``: ``v = J_T L̇`` (dimensionless).
    J_R : ndarray, shape (..., 3, C)
        ``(G J_v)[3:6]``: ``ω = J_R L̇`` (rad/m).
    lengths : ndarray, shape (..., N)
    rcond : ndarray, shape (...)
        Reciprocal condition number of ``J_omega`` (1-norm).
    singular : ndarray of bool, shape (...)
        ``rcond < casing.SINGULAR_RCOND`` at a solved pose.
    solved : ndarray of bool, shape (...)
        The task placed the platform.
    """

    J_b: NDArray[np.float64]
    G: NDArray[np.float64]
    J_omega: NDArray[np.float64]
    J_v: NDArray[np.float64]
    J_T: NDArray[np.float64]
    J_R: NDArray[np.float64]
    lengths: NDArray[np.float64]
    rcond: NDArray[np.float64]
    singular: NDArray[np.bool_]
    solved: NDArray[np.bool_]

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``JACOBIAN_FIELDS``), as
        ``casing.jacobians(machine, ..., out=...)`` takes them: the arrays
        themselves."""
        return {name: getattr(self, name) for name in JACOBIAN_FIELDS}


#: The fields of a mechanism's Jacobians, by the names ``out=`` uses, with
#: their dtypes.
JACOBIAN_FIELDS: dict[str, type[np.generic]] = {
    "J_b": np.float64,
    "G": np.float64,
    "J_omega": np.float64,
    "J_v": np.float64,
    "J_T": np.float64,
    "J_R": np.float64,
    "lengths": np.float64,
    "rcond": np.float64,
    "singular": np.bool_,
    "solved": np.bool_,
}


def jacobians(
    machine: Mechanism,
    poses: ArrayLike,
    constraint: str | None = None,
    *,
    inputs: str = "legs",
    threads: int | None = None,
) -> MechanismJacobians:
    """The Jacobians (docs/model.md) at every pose.

    Parameters
    ----------
    machine : Mechanism
    poses : array_like, shape (..., N)
    constraint : {"exact", "paper"}, optional
        The casing line's velocity model (a casing-oscillator only; default
        ``"exact"``).
    inputs : {"legs", "with-guides"}
        The inputs ``C``: the legs (guides held), or the legs and the rate
        of the machine's one guide.
    threads : int, optional

    Returns
    -------
    MechanismJacobians
    """
    return MechanismJacobians(**_batch(machine, "jacobians", poses, inputs, constraint, threads))


@dataclass(frozen=True, repr=False)
class MechanismPart(ShortRepr):
    """The measures of one weighted Jacobian, ``J'_T`` or ``J'_R``.

    Attributes
    ----------
    singular_values : ndarray, shape (..., 3)
        ``σ_1 ≥ σ_2 ≥ σ_3`` (m/s or rad/s at the rated input speeds).
    volume : ndarray, shape (...)
        ``(4π/3) σ_1 σ_2 σ_3``.
    isotropy : ndarray, shape (...)
        ``σ_3 / σ_1``.
    """

    _repr_nested = True
    singular_values: NDArray[np.float64]
    volume: NDArray[np.float64]
    isotropy: NDArray[np.float64]


@dataclass(frozen=True, repr=False)
class MechanismManipulability(ShortRepr):
    """Measures at every pose of a mechanism (NaN where singular or
    unsolved).

    Attributes
    ----------
    trans, rot : MechanismPart
        Of ``J'_T = J_T W`` and ``J'_R = J_R W``, ``W`` the inputs' rates.
    lengths : ndarray, shape (..., N)
    reachable : ndarray of bool, shape (...)
        Solved with every length within its stroke.
    singular, solved : ndarray of bool, shape (...)
    """

    trans: MechanismPart
    rot: MechanismPart
    lengths: NDArray[np.float64]
    reachable: NDArray[np.bool_]
    singular: NDArray[np.bool_]
    solved: NDArray[np.bool_]

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``MEASURE_FIELDS``), as
        ``casing.manipulability(machine, ..., out=...)`` takes them: the
        arrays themselves."""
        return _flat(self, ("singular_values", "volume", "isotropy"))


#: The fields of a mechanism's measures, by the names ``out=`` uses, with
#: their dtypes.
MEASURE_FIELDS: dict[str, type[np.generic]] = {
    "lengths": np.float64,
    "reachable": np.bool_,
    "singular": np.bool_,
    "solved": np.bool_,
    **{
        f"{p}.{f}": np.float64
        for p in ("trans", "rot")
        for f in ("singular_values", "volume", "isotropy")
    },
}
#: The fields of a mechanism's grid, likewise.
GRID_FIELDS: dict[str, type[np.generic]] = {
    **{k: v for k, v in MEASURE_FIELDS.items() if "." not in k},
    **{
        f"{p}.{f}": np.float64
        for p in ("trans", "rot")
        for f in ("singular_values", "volume", "isotropy", "volume_norm", "isotropy_norm", "index")
    },
}


def _flat(result: Any, part_fields: tuple[str, ...]) -> dict[str, NDArray[Any]]:
    """A result's arrays by ``out=`` name: the flags and lengths, and
    ``<part>.<field>`` for each part field."""
    found: dict[str, NDArray[Any]] = {
        name: getattr(result, name) for name in ("lengths", "reachable", "singular", "solved")
    }
    for part in ("trans", "rot"):
        found.update({f"{part}.{f}": getattr(getattr(result, part), f) for f in part_fields})
    return found


def with_buffers(result: Any, arrays: Mapping[str, NDArray[Any]]) -> Any:
    """``result`` (a mechanism's Jacobians, measures or grid) holding
    ``arrays`` by ``out=`` field name in place of its own."""
    parts: dict[str, dict[str, NDArray[Any]]] = {}
    top: dict[str, NDArray[Any]] = {}
    for name, a in arrays.items():
        part, dot, field = name.partition(".")
        if dot:
            parts.setdefault(part, {})[field] = a
        else:
            top[name] = a
    for part, fields in parts.items():
        top[part] = dataclasses.replace(getattr(result, part), **fields)
    return dataclasses.replace(result, **top)


def field_shapes(
    machine: Mechanism, what: str, lead: tuple[int, ...], inputs: str = "legs"
) -> dict[str, tuple[int, ...]]:
    """The shape of every field of ``what`` (``"jacobians"``, ``"measures"``
    or ``"grid"``) for poses of leading shape ``lead`` (a grid's shape), as
    ``out=`` must give them.

    Raises
    ------
    ValueError
        An unknown ``inputs``.
    """
    n = machine.legs
    if what == "jacobians":
        c = int(machine.native().inputs(inputs))
        tails = {
            "J_b": (n, 6),
            "G": (6, n),
            "J_omega": (n, n),
            "J_v": (n, c),
            "J_T": (3, c),
            "J_R": (3, c),
            "lengths": (n,),
        }
        return {name: lead + tails.get(name, ()) for name in JACOBIAN_FIELDS}
    fields = MEASURE_FIELDS if what == "measures" else GRID_FIELDS
    return {
        name: lead + ((n,) if name == "lengths" else (3,) if "singular_values" in name else ())
        for name in fields
    }


def _part(d: Mapping[str, NDArray[Any]], part: str, cls: type[Any], extra: tuple[str, ...]) -> Any:
    names = ("singular_values", "volume", "isotropy", *extra)
    return cls(**{n: d[f"{part}.{n}"] for n in names})


def manipulability(
    machine: Mechanism,
    poses: ArrayLike,
    constraint: str | None = None,
    *,
    inputs: str = "legs",
    threads: int | None = None,
) -> MechanismManipulability:
    """The weighted measures (docs/model.md) at every pose.

    Parameters
    ----------
    machine : Mechanism
    poses : array_like, shape (..., N)
    constraint : {"exact", "paper"}, optional
        A casing-oscillator's velocity model (default ``"exact"``).
    inputs : {"legs", "with-guides"}
    threads : int, optional

    Returns
    -------
    MechanismManipulability
    """
    d = _batch(machine, "measures", poses, inputs, constraint, threads)
    return MechanismManipulability(
        trans=_part(d, "trans", MechanismPart, ()),
        rot=_part(d, "rot", MechanismPart, ()),
        lengths=d["lengths"],
        reachable=d["reachable"],
        singular=d["singular"],
        solved=d["solved"],
    )


def ellipsoid_arrays(
    machine: Mechanism,
    poses: ArrayLike,
    part: str = "trans",
    constraint: str | None = None,
    *,
    inputs: str = "legs",
    threads: int | None = None,
) -> dict[str, NDArray[Any]]:
    """The manipulability ellipsoid ``{J' q' : |q'| ≤ 1}`` of ``part`` at
    every pose, as the arrays of ``casing.Ellipsoid`` by field name
    (``casing.ellipsoid`` is the public face).

    ``J' = J W`` (``J_T`` or ``J_R``, ``W`` the inputs' rates: the legs'
    ``max_rate``, then the guide's with ``inputs="with-guides"``). The
    semi-axes are the kernel's singular values (the measures' own, bit for
    bit); the directions the left singular vectors of ``J'`` (NumPy's SVD),
    as columns; the centre the platform origin ``(x, y, z)`` (m). NaN where
    the pose is singular or the task could not place the platform (both
    ``singular`` then).

    Parameters
    ----------
    machine : Mechanism
    poses : array_like, shape (..., N)
    part : {"trans", "rot"}
    constraint : {"exact", "paper"}, optional
    inputs : {"legs", "with-guides"}
    threads : int, optional

    Returns
    -------
    dict
        ``centre (..., 3)``, ``semi_axes (..., 3)``, ``directions (..., 3,
        3)``, ``singular (...)`` (bool).
    """
    if part not in ("trans", "rot"):
        raise ValueError(f"part must be 'trans' or 'rot', got {part!r}")
    m = check_mechanism(machine)
    p = _poses(m, poses)
    jac = jacobians(m, p, constraint, inputs=inputs, threads=threads)
    meas = manipulability(m, p, constraint, inputs=inputs, threads=threads)
    rates = np.concatenate([m.max_rate, [g.max_rate for g in m.guides]])
    j = (jac.J_T if part == "trans" else jac.J_R) * rates[: jac.J_T.shape[-1]]
    bad = ~np.all(np.isfinite(j), axis=(-2, -1))
    u, _, _ = np.linalg.svd(np.where(bad[..., None, None], 0.0, j))
    singular = np.asarray(jac.singular | ~jac.solved | bad)
    sv = getattr(meas, part).singular_values
    return {
        "centre": platform_pose(m, p, threads=threads)[..., :3],
        "semi_axes": np.where(singular[..., None], np.nan, sv),
        "directions": np.where(singular[..., None, None], np.nan, u[..., :3]),
        "singular": singular,
    }


@dataclass(frozen=True, repr=False)
class MechanismPartGrid(ShortRepr):
    """One part's fields over a grid, of shape ``grid.shape``.

    Attributes
    ----------
    singular_values : ndarray, shape grid.shape + (3,)
    volume, isotropy : ndarray
    volume_norm, isotropy_norm : ndarray
        ``Π`` and ``Ω``: min-max normalised over the normalisation set.
    index : ndarray
        ``M = Π·Ω``.
    """

    _repr_nested = True
    singular_values: NDArray[np.float64]
    volume: NDArray[np.float64]
    isotropy: NDArray[np.float64]
    volume_norm: NDArray[np.float64]
    isotropy_norm: NDArray[np.float64]
    index: NDArray[np.float64]


@dataclass(frozen=True, repr=False)
class MechanismGrid(ShortRepr):
    """The measures over a grid of a mechanism's task coordinates.

    The grid's axes are ``axes[name]`` in the order of
    ``machine.coordinates`` (each also an attribute: ``grid.x``,
    ``grid.roll``); every field has shape ``shape`` (one axis each, in that
    order) plus its own tail.

    Attributes
    ----------
    axes : dict of str to ndarray
    units : dict of str to str
    trans, rot : MechanismPartGrid
    lengths : ndarray, shape shape + (N,)
    reachable, singular, solved : ndarray of bool
    normalize_over : str
    machine : Mechanism or None
        The machine the grid was computed for (None for a grid built by
        hand).
    capability : dict of str to ndarray, or None
        The capability fields asked for (``manipulability_grid(machine,
        fields=[...])``; ``casing.CAPABILITY_FIELDS``), each of shape
        ``shape``: ``torque``, ``push``, ``pull`` (N·m, N), their
        ``_binding`` (int8, the input at its limit, −1 if none),
        ``trans_stiffness`` (N/m), ``rot_stiffness`` (N·m/rad),
        ``feasible`` (bool), ``limit_margin`` (1) and ``limit_binding``
        (int8); None when none was.
    """

    axes: dict[str, NDArray[np.float64]]
    units: dict[str, str]
    trans: MechanismPartGrid
    rot: MechanismPartGrid
    lengths: NDArray[np.float64]
    reachable: NDArray[np.bool_]
    singular: NDArray[np.bool_]
    solved: NDArray[np.bool_]
    normalize_over: str
    machine: Mechanism | None = None
    capability: dict[str, NDArray[Any]] | None = None

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The grid's arrays by field name (``GRID_FIELDS``), as
        ``casing.manipulability_grid(machine, ..., out=...)`` takes them:
        the arrays themselves, not copies."""
        return _flat(
            self,
            ("singular_values", "volume", "isotropy", "volume_norm", "isotropy_norm", "index"),
        )

    def _repr_title(self) -> str:
        names = " × ".join(self.axes)
        n = int(np.prod(self.shape))
        return f"MechanismGrid {names} {self.shape} ({n:,} poses)"

    def _repr_rows(self) -> list[tuple[str, str]]:
        hidden = ("axes", "units", "machine", "capability")
        rows = [(n, d) for n, d in super()._repr_rows() if n not in hidden]
        rows += [(f"capability.{n}", describe_array(a)) for n, a in (self.capability or {}).items()]
        axes = [(n, f"{describe_array(a)} {self.units[n]}") for n, a in self.axes.items()]
        if self.machine is not None:
            axes.insert(0, ("machine", f"{self.machine.kind}, {self.machine.legs} legs"))
        return axes + rows

    def __getattr__(self, name: str) -> NDArray[np.float64]:
        axes = self.__dict__.get("axes", {})
        if name in axes:
            a: NDArray[np.float64] = axes[name]
            return a
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")

    @property
    def shape(self) -> tuple[int, ...]:
        """One length per task coordinate."""
        return tuple(len(a) for a in self.axes.values())

    def summary(self, *, by_z: bool = False, threads: int | None = None) -> GridSummary:
        """The grid's reductions, computed natively in memory: the same
        result, names and definitions as ``ManipulabilityGrid.summary()``
        (see :class:`~casing.mechanism.summary.GridSummary`).

        Over the reachable poses W, each pose weighted equally:
        ``reachable_fraction`` (1), and per part (``trans``, ``rot``)
        ``gci`` and ``worst_isotropy`` (the mean and the minimum of σ3/σ1
        over W, a singular pose counting 0; 1), ``min_sigma3`` (m/s for
        ``trans``, rad/s for ``rot``) and ``mean_volume`` (m³/s³, rad³/s³)
        over the non-singular poses of W, and ``mean_index``: the mean of
        the grid's own index ``M = Π·Ω`` (normalised over
        ``normalize_over``) over them. With capability fields
        (``manipulability_grid(machine, fields=[...])``) also what the
        machine delivers over its feasible poses (the reachable ones
        without ``feasible``), each where its field was computed:
        ``feasible_fraction``, ``min_torque`` (N·m), ``min_push``,
        ``min_pull`` (N), ``trans.min_stiffness`` (N/m) and
        ``rot.min_stiffness`` (N·m/rad), a singular pose counting 0.
        The numbers are the same bits for any ``threads``, and those of
        ``casing.dask.summary(grid.to_xarray())``.

        Parameters
        ----------
        by_z : bool
            Also the reductions per value of the task coordinate ``z``
            (``GridSummary.by_z``, shape ``(len(z), len(REDUCTIONS))``).
        threads : int, optional
            Worker threads; the result does not depend on it.

        Returns
        -------
        GridSummary

        Raises
        ------
        ValueError
            ``by_z=True`` for a task without a ``z`` coordinate, or a bad
            ``threads``.
        TypeError
            ``by_z`` is not a boolean.
        """
        names = list(self.axes)
        if check_by_z(by_z) and "z" not in names:
            raise ValueError(
                f"by_z: the grid's task coordinates ({', '.join(names)}) have no z coordinate"
            )
        parts = [(p.singular_values, p.volume, p.isotropy, p.index) for p in (self.trans, self.rot)]
        return summarize(
            self.reachable,
            self.singular,
            parts,
            self.capability,
            z_axis=names.index("z") if by_z else None,
            threads=threads,
        )

    def to_xarray(self) -> xarray.Dataset:
        """The fields as an ``xarray.Dataset`` with the task coordinates as
        dims, in the task's order (each with its ``units`` and a
        ``long_name``); variables ``<part>_<field>`` and ``lengths`` (over
        a ``leg`` dimension named by the machine's legs) with ``units`` and
        ``long_name``, the flags, and the capability fields computed (by
        name: ``torque``, ``push``, ...; ``units`` and ``long_name`` of
        ``casing.mechanism.actuators.CAPABILITY_ATTRS``). Global attributes: ``normalize_over``
        and, for a grid of ``manipulability_grid``, the machine's ``kind``
        and its file (``mechanism_toml``). Needs xarray."""
        import xarray

        dims = tuple(self.axes)
        coords: dict[str, Any] = {
            n: xarray.DataArray(
                a, dims=(n,), attrs={"units": self.units[n], "long_name": f"task coordinate {n}"}
            )
            for n, a in self.axes.items()
        }
        data: dict[str, Any] = {}
        for part in ("trans", "rot"):
            g = getattr(self, part)
            for f in ("volume", "isotropy", "volume_norm", "isotropy_norm", "index"):
                data[f"{part}_{f}"] = (dims, getattr(g, f), field_attrs(part, f))
            data[f"{part}_singular_values"] = (
                (*dims, "k"),
                g.singular_values,
                field_attrs(part, "singular_values"),
            )
        data["lengths"] = ((*dims, "leg"), self.lengths, {"units": "m", "long_name": "leg lengths"})
        for f, text in _FLAG_NAMES.items():
            data[f] = (dims, getattr(self, f), {"long_name": text})
        for f, a in (self.capability or {}).items():
            data[f] = (dims, a, dict(CAPABILITY_ATTRS[f]))
        attrs: dict[str, Any] = {"normalize_over": self.normalize_over}
        if self.machine is not None:
            coords["leg"] = ("leg", list(self.machine.names))
            attrs.update(kind=self.machine.kind, mechanism_toml=self.machine.to_toml())
        return xarray.Dataset(data, coords=coords, attrs=attrs)


_PART_TEXT = {
    "singular_values": "singular values σ1 ≥ σ2 ≥ σ3 of the weighted Jacobian",
    "volume": "ellipsoid volume Mev = (4π/3) σ1 σ2 σ3",
    "isotropy": "isotropy σ3/σ1",
    "volume_norm": "normalised volume Π",
    "isotropy_norm": "normalised isotropy Ω",
    "index": "combined index M = Π·Ω",
}
_FLAG_NAMES = {
    "reachable": "solved with every leg length within its stroke",
    "singular": "J_omega singular (the measures are NaN)",
    "solved": "the task placed the platform",
}


def field_attrs(part: str, field: str) -> dict[str, str]:
    """``units`` and ``long_name`` of grid field ``<part>.<field>``."""
    unit = {"singular_values": 0, "volume": 1}.get(field)
    name = {"trans": "translational (J'_T)", "rot": "rotational (J'_R)"}[part]
    return {
        "units": "1" if unit is None else PART_UNITS[part][unit],
        "long_name": f"{name} {_PART_TEXT[field]}",
    }


def _axis(name: str, value: ArrayLike) -> NDArray[np.float64]:
    a = as_real(name, value)
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a scalar or 1-D, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise ValueError(f"{name}[{bad[0]}] is {a[bad[0]]}; it must be finite")
    out = np.array(a, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


def grid_axes(machine: Mechanism, axes: Mapping[str, ArrayLike]) -> dict[str, NDArray[np.float64]]:
    """One checked axis per task coordinate, in the task's order: 1-D,
    non-empty, finite float64 (read-only); a scalar is an axis of one value.

    Raises
    ------
    ValueError
        A missing or unknown axis (the message lists the coordinates), an
        axis not 1-D, empty or not finite.
    """
    unknown = sorted(set(axes) - set(machine.coordinates))
    missing = [c for c in machine.coordinates if c not in axes]
    if unknown or missing:
        what = f"unknown axis {unknown[0]!r}" if unknown else f"missing axis {missing[0]!r}"
        raise ValueError(
            f"{what}: a {machine.kind} grid takes one axis per coordinate "
            f"({', '.join(machine.coordinates)})"
        )
    return {c: _axis(c, axes[c]) for c in machine.coordinates}


def manipulability_grid(
    machine: Mechanism,
    *,
    constraint: str | None = None,
    inputs: str = "legs",
    normalize_over: str = "reachable",
    threads: int | None = None,
    **axes: ArrayLike,
) -> MechanismGrid:
    """The measures over the grid of the given axes, one per task coordinate.

    Parameters
    ----------
    machine : Mechanism
    **axes : array_like
        One axis per task coordinate, named as ``machine.coordinates``
        (m, rad); a scalar is an axis of one value. The grid's axes are in
        the task's order whatever the keywords' order.
    constraint : {"exact", "paper"}, optional
        A casing-oscillator's velocity model.
    inputs : {"legs", "with-guides"}
    normalize_over : {"reachable", "all"}
        ``Π`` and ``Ω`` take their min and max over the reachable poses,
        or over every solved, non-singular pose.
    threads : int, optional

    Returns
    -------
    MechanismGrid

    Raises
    ------
    ValueError
        A missing or unknown axis (the message lists the coordinates), an
        axis not 1-D, empty or not finite, or a bad option.
    """
    m = check_mechanism(machine)
    given = grid_axes(m, axes)
    d: dict[str, NDArray[Any]] = _casing.mechanism_grid(
        m.native(),
        list(given.values()),
        inputs,
        "exact" if constraint is None else constraint,
        normalize_over,
        threads,
    )
    return grid_result(m, given, d, normalize_over)


def grid_result(
    machine: Mechanism,
    axes: Mapping[str, NDArray[np.float64]],
    d: Mapping[str, NDArray[Any]],
    normalize_over: str,
    capability: dict[str, NDArray[Any]] | None = None,
) -> MechanismGrid:
    """The :class:`MechanismGrid` of a native grid's arrays ``d`` (those of
    ``mechanism_grid``, or of ``mechanism_capability_grid``, which holds
    the same measures) over ``axes`` (checked, in the task's order)."""
    extra = ("volume_norm", "isotropy_norm", "index")
    return MechanismGrid(
        axes=dict(axes),
        units=dict(zip(machine.coordinates, machine.units, strict=True)),
        trans=_part(d, "trans", MechanismPartGrid, extra),
        rot=_part(d, "rot", MechanismPartGrid, extra),
        lengths=d["lengths"],
        reachable=d["reachable"],
        singular=d["singular"],
        solved=d["solved"],
        normalize_over=normalize_over,
        machine=machine,
        capability=capability,
    )
