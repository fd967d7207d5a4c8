"""Manipulability measures and ellipsoids of the casing oscillator (docs/model.md).

The weighted Jacobians are ``J'_T = J_T W`` and ``J'_R = J_R W`` with
``W = diag(max_rate)``, so the unit ball of normalised inputs ``q'`` is the
set of actuator rates within each actuator's limit. Their singular values
``σ1 ≥ σ2 ≥ σ3`` are the semi-axes of the manipulability ellipsoid
``{J' q' : |q'| ≤ 1}``; its volume is ``Mev = (4π/3) σ1 σ2 σ3`` and its
isotropy ``σ3 / σ1``. Beside them, as properties of the results, the
measures of the literature: Yoshikawa's manipulability
``w = √det(J' J'ᵀ) = σ1 σ2 σ3`` (so ``Mev = (4π/3) w``: the paper's volume
``C_k ∏σ`` is Yoshikawa's measure times the volume ``C_3 = 4π/3`` of the
unit ball) and the condition number ``κ = σ1 / σ3 = 1 / isotropy``.

References
----------
T. Yoshikawa, "Manipulability of robotic mechanisms", Int. J. Robot. Res. 4(2), 1985.
C. A. Klein and B. E. Blaho, "Dexterity measures for the design and control of
kinematically redundant manipulators", Int. J. Robot. Res. 6(2), 1987.
Nam, Lee and Park, "Manipulability Analysis of the Casing Oscillator".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, cast, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing import mechanism as _mechanism_module
from casing._arrays import as_real, broadcast_rows, check_pose_units, short_repr
from casing._display import ShortRepr
from casing._out import checked_out, every_field, fill_out, out_arrays
from casing.geometry import Geometry, check_geometry
from casing.kinematics import Constraint, poses_and_l5
from casing.mechanism import MEASURE_FIELDS as MECHANISM_MEASURE_FIELDS
from casing.mechanism import Mechanism, MechanismManipulability, field_shapes, with_buffers

#: Which weighted Jacobian: translational ``J'_T`` (m/s) or rotational ``J'_R`` (rad/s).
Part = Literal["trans", "rot"]
PARTS: tuple[str, ...] = tuple(_casing.PARTS)

#: The measures' inputs: ``"fixed-l5"`` (l1..l4, l5 held fixed: ``J' = J W``,
#: 3×4, the paper's machine) or ``"with-l5"`` (l5's rate as a fifth input:
#: ``J'5 = J5 W5``, 3×5, ``W5 = diag(w_1..w_4, w5)``; needs an l5).
Inputs = Literal["fixed-l5", "with-l5"]
INPUTS: tuple[str, ...] = tuple(_casing.INPUTS)


@dataclass(frozen=True, repr=False)
class PartMeasures(ShortRepr):
    """Measures of one weighted Jacobian over poses of leading shape ``...``.

    NaN where the pose is singular.

    Attributes
    ----------
    singular_values : ndarray, shape (..., 3)
        ``σ1 ≥ σ2 ≥ σ3`` of ``J'`` (m/s for ``trans``, rad/s for ``rot``, per
        unit normalised input).
    volume : ndarray, shape (...)
        Ellipsoid volume ``Mev = (4π/3) σ1 σ2 σ3``.
    isotropy : ndarray, shape (...)
        ``σ3 / σ1`` in [0, 1] (the paper's ``σ_kl``).
    """

    singular_values: NDArray[np.float64]
    volume: NDArray[np.float64]
    isotropy: NDArray[np.float64]

    _repr_nested = True

    @property
    def yoshikawa(self) -> NDArray[np.float64]:
        """Yoshikawa's manipulability ``w = √det(J' J'ᵀ) = σ1 σ2 σ3``, shape (...).

        For these 3-row Jacobians ``Mev = (4π/3) w``: the paper's volume is
        Yoshikawa's measure times the volume of the unit ball.
        """
        return yoshikawa(self.singular_values)

    @property
    def condition(self) -> NDArray[np.float64]:
        """The condition number ``κ = σ1 / σ3`` of ``J'`` (≥ 1; inf where
        σ3 = 0), the reciprocal of the isotropy, shape (...)."""
        return condition(self.singular_values)


def yoshikawa(singular_values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``σ1 σ2 σ3`` over the last axis: Yoshikawa's ``√det(J' J'ᵀ)``."""
    out: NDArray[np.float64] = np.prod(singular_values, axis=-1)
    return out


def condition(singular_values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``σ1 / σ3`` over the last axis (inf where σ3 = 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        out: NDArray[np.float64] = singular_values[..., 0] / singular_values[..., -1]
    return out


@dataclass(frozen=True, repr=False)
class Manipulability(ShortRepr):
    """Measures at a batch of poses (leading shape ``...``).

    Attributes
    ----------
    trans, rot : PartMeasures
        Translational (``J'_T``) and rotational (``J'_R``) measures.
    lengths : ndarray, shape (..., 4)
        Actuator lengths (m).
    reachable : ndarray of bool, shape (...)
        Every length within its stroke limits (inclusive).
    singular : ndarray of bool, shape (...)
        ``J_omega`` singular (see ``casing.SINGULAR_RCOND``); measures are NaN.
    """

    trans: PartMeasures
    rot: PartMeasures
    lengths: NDArray[np.float64]
    reachable: NDArray[np.bool_]
    singular: NDArray[np.bool_]

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``MEASURE_FIELDS``), as
        ``manipulability(out=...)`` takes them: the arrays themselves."""
        found: dict[str, NDArray[Any]] = {
            "lengths": self.lengths,
            "reachable": self.reachable,
            "singular": self.singular,
        }
        for name in ("trans", "rot"):
            part: PartMeasures = getattr(self, name)
            for f in ("singular_values", "volume", "isotropy"):
                found[f"{name}.{f}"] = getattr(part, f)
        return found


#: The fields of ``manipulability``, by the names ``out=`` uses.
MEASURE_FIELDS: tuple[str, ...] = (
    "lengths",
    "reachable",
    "singular",
    *(f"{p}.{f}" for p in ("trans", "rot") for f in ("singular_values", "volume", "isotropy")),
)


@overload
def manipulability(
    geometry: Geometry,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    l5: ArrayLike | None = None,
    inputs: Inputs = "fixed-l5",
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | Manipulability | None = None,
) -> Manipulability: ...
@overload
def manipulability(
    geometry: Mechanism,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    inputs: str = "legs",
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | MechanismManipulability | None = None,
) -> MechanismManipulability: ...
def manipulability(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    l5: ArrayLike | None = None,
    inputs: str = "fixed-l5",
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | Manipulability | MechanismManipulability | None = None,
) -> Manipulability | MechanismManipulability:
    """Manipulability measures at every pose (docs/model.md).

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism``, ``poses`` are rows of its task coordinates and
        the result a ``casing.mechanism.MechanismManipulability`` (the same
        fields, and ``solved``); ``inputs`` is ``"legs"`` (default; also
        ``"fixed-l5"``) or ``"with-guides"`` (also ``"with-l5"``: its one
        guide's rate as an input). ``l5`` is the oscillator's; ``out``
        holds every one of ``casing.mechanism.MEASURE_FIELDS`` (``solved``
        too), checked as below, the results copied in (no memory saved
        there yet).
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    constraint : {"exact", "paper"}
        The casing constraint model (see ``casing.jacobians``).
    l5 : array_like, optional
        l5 (m), broadcast against the leading shape of ``poses`` (default
        mid-stroke; only for a geometry with an l5). A pose is reachable only
        with l5 inside its stroke too.
    inputs : {"fixed-l5", "with-l5"}
        The four-input measures of ``J'_T``, ``J'_R`` with l5 held fixed
        (default), or the five-input ones of ``J'_T5``, ``J'_R5`` with l5's
        rate weighted by its maximum rate ``w5`` (needs an l5).
    threads : int, optional
        Worker threads (default: all cores).
    out : mapping of field name to ndarray, or Manipulability, optional
        Arrays to write into, as NumPy's ``out=``: one for each of
        ``MEASURE_FIELDS``, of the (broadcast) leading shape of ``poses``
        (``+ (4,)`` for lengths, ``+ (3,)`` for singular values), float64
        (bool for ``reachable`` and ``singular``), C-contiguous, writeable
        and sharing no memory with another; or a previous result of that
        shape. Every value is overwritten and the result holds these
        arrays; on an error they are left partly written. The worker
        threads write them with the GIL released: do not touch them from
        another thread until the call returns.

    Returns
    -------
    Manipulability
        Arrays with the (broadcast) leading shape of ``poses``; bitwise equal
        to the corresponding entries of ``manipulability_grid`` on the same
        poses.

    Raises
    ------
    ValueError
        Bad poses or l5, or an ``out`` array missing, of the wrong shape or
        dtype, not C-contiguous, read-only or sharing memory with another.
    TypeError
        ``out`` is not a mapping of arrays.
    """
    if isinstance(geometry, Mechanism):
        if l5 is not None:
            raise ValueError("l5: only for a casing.Geometry, not a Mechanism")
        if out is None:
            return _mechanism_module.manipulability(
                geometry, poses, constraint, inputs=mechanism_inputs(inputs), threads=threads
            )
        p = as_real("poses", poses)
        shapes = None
        if p.ndim >= 1 and p.shape[-1] == geometry.legs:
            shapes = field_shapes(geometry, "measures", p.shape[:-1])
        arrays = checked_out(
            out,
            MECHANISM_MEASURE_FIELDS,
            MechanismManipulability,
            "the measures",
            {"poses": p},
            shapes,
        )
        result = _mechanism_module.manipulability(
            geometry, p, constraint, inputs=mechanism_inputs(inputs), threads=threads
        )
        found = result.buffers()
        fill_out(arrays, found)
        return cast(MechanismManipulability, with_buffers(result, found))
    geo = check_geometry(geometry)
    buffers = None if out is None else out_arrays(out, MEASURE_FIELDS, Manipulability)
    if buffers is not None:
        every_field(buffers, MEASURE_FIELDS, "the measures")
    p, at = poses_and_l5(poses, l5)
    d = _casing.manipulability(
        geo.native(), p, at, constraint, cast(Inputs, inputs), threads, buffers
    )
    return Manipulability(
        trans=PartMeasures(**d["trans"]),
        rot=PartMeasures(**d["rot"]),
        lengths=d["lengths"],
        reachable=d["reachable"],
        singular=d["singular"],
    )


#: The most points per direction :meth:`Ellipsoid.surface` draws.
MAX_SURFACE_POINTS = 1000


@dataclass(frozen=True, repr=False)
class Ellipsoid(ShortRepr):
    """Manipulability ellipsoids ``{J' q' : |q'| ≤ 1}`` at poses of leading shape ``...``.

    One pose (``shape == ()``) or a batch; ``e[i]`` is the ellipsoid at
    pose ``i`` (any NumPy index into the leading shape).

    Attributes
    ----------
    centre : ndarray, shape (..., 3)
        Where to draw it: the centre C of the upper plate (m, base frame).
    semi_axes : ndarray, shape (..., 3)
        ``σ1 ≥ σ2 ≥ σ3`` (m/s for ``trans``, rad/s for ``rot``).
    directions : ndarray, shape (..., 3, 3)
        Unit directions of the semi-axes as columns (left singular vectors of ``J'``).
    singular : bool or ndarray of bool, shape (...)
        The pose is singular; semi-axes and directions are NaN.
    part : {"trans", "rot"}
        Which weighted Jacobian (sets the plot's labels and units).
    """

    centre: NDArray[np.float64]
    semi_axes: NDArray[np.float64]
    directions: NDArray[np.float64]
    singular: bool | NDArray[np.bool_]
    part: str = "trans"

    @property
    def shape(self) -> tuple[int, ...]:
        """The leading shape: ``()`` for one pose."""
        return tuple(self.centre.shape[:-1])

    def _repr_shape(self) -> tuple[int, ...] | None:
        return self.shape

    def __getitem__(self, index: Any) -> Ellipsoid:
        if self.shape == ():
            raise IndexError("an ellipsoid at one pose cannot be indexed")
        # the flags have the leading shape only: an index that reaches past it fails here
        singular = np.asarray(self.singular)[index]
        return Ellipsoid(
            centre=self.centre[index],
            semi_axes=self.semi_axes[index],
            directions=self.directions[index],
            singular=bool(singular) if singular.ndim == 0 else singular,
            part=self.part,
        )

    def _one(self, what: str) -> None:
        if self.shape != ():
            raise ValueError(
                f"{what} draws one ellipsoid; this holds {self.shape}: take one first, e.g. e[0]"
            )

    def plot(self, ax: Any = None, **options: Any) -> Any:
        """Draws the ellipsoid on a 3-D matplotlib axes, fitted to it.

        ``ax`` is an ``Axes3D`` (default: a new figure, made without pyplot);
        ``options`` are those of ``casing.plot.plot_ellipsoid`` (``limits``,
        ``colour``, ``alpha``, ``principal_axes``, ``n``, ``title``).
        Returns its ``EllipsoidPlot`` (``figure``, ``axes``, ``limits``).
        Needs matplotlib.
        """
        from casing.plot.ellipsoid import plot_ellipsoid

        self._one("plot()")
        return plot_ellipsoid(self, ax, **options)

    def surface(self, n: int = 24) -> tuple[NDArray[np.float64], ...]:
        """Points ``(x, y, z)``, each of shape ``(n, n)``, on the ellipsoid's
        surface around the origin (add ``centre`` to place it).

        Raises
        ------
        ValueError
            ``n`` is not from 2 to :data:`MAX_SURFACE_POINTS`.
        TypeError
            ``n`` is not an integer.
        """
        self._one("surface()")
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"n must be an integer, got {type(n).__name__}")
        if not 2 <= n <= MAX_SURFACE_POINTS:
            raise ValueError(f"n must be from 2 to {MAX_SURFACE_POINTS}, got {short_repr(n)}")
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n))
        sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
        pts = np.einsum("ij,j,jkl->ikl", self.directions, self.semi_axes, sphere)
        return pts[0], pts[1], pts[2]


def ellipsoid(
    geometry: Geometry | Mechanism,
    pose: ArrayLike,
    part: Part = "trans",
    constraint: Constraint = "exact",
    *,
    l5: ArrayLike | None = None,
    inputs: str = "fixed-l5",
) -> Ellipsoid:
    """The manipulability ellipsoids of ``part`` at one pose or a batch.

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism``, ``pose`` is one row or rows of its task
        coordinates ``(..., N)``; the ellipsoid is of ``J'_T`` (the velocity
        of the platform origin, its ``centre``) or ``J'_R``, its semi-axes
        the measures' singular values (``casing.mechanism.ellipsoid_arrays``);
        ``inputs`` is ``"legs"`` (also ``"fixed-l5"``) or ``"with-guides"``
        (also ``"with-l5"``); ``l5`` is the oscillator's only.
    pose : array_like, shape (4,) or (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    part : {"trans", "rot"}
        ``J'_T`` (velocity of C) or ``J'_R`` (angular velocity).
    constraint : {"exact", "paper"}
    l5 : array_like, optional
        l5 (m), broadcast against the leading shape of ``pose``; default
        mid-stroke (only for a geometry with an l5).
    inputs : {"fixed-l5", "with-l5"}
        As for ``manipulability``.

    Returns
    -------
    Ellipsoid
        Arrays of the (broadcast) leading shape; for a batch, each pose is
        the native single-pose ellipsoid (the same numbers as one call per
        pose), so a batch costs a few microseconds per pose.
    """
    if isinstance(geometry, Mechanism):
        if l5 is not None:
            raise ValueError("l5: only for a casing.Geometry, not a Mechanism")
        arrays = _mechanism_module.ellipsoid_arrays(
            geometry, pose, part, constraint, inputs=mechanism_inputs(inputs)
        )
        flags = arrays["singular"]
        return Ellipsoid(
            arrays["centre"],
            arrays["semi_axes"],
            arrays["directions"],
            bool(flags) if flags.ndim == 0 else flags,
            part=part,
        )
    geo = check_geometry(geometry)
    p, other = broadcast_rows("pose", pose, {"l5": l5})
    check_pose_units("pose", p)
    if p.ndim > 1 and p.shape[-1] != 4:
        raise ValueError(f"pose must have shape (4,) or (..., 4), got {p.shape}")
    at = other["l5"]
    if p.ndim <= 1:
        one = None if at is None else float(at)
        d: dict[str, Any] = _casing.ellipsoid(
            geo.native(), p, one, part, constraint, cast(Inputs, inputs)
        )
        return Ellipsoid(**d, part=part)
    lead = p.shape[:-1]
    centre = np.empty(lead + (3,))
    semi_axes = np.empty(lead + (3,))
    directions = np.empty(lead + (3, 3))
    singular = np.empty(lead, dtype=np.bool_)
    for i in np.ndindex(*lead):
        try:
            d = _casing.ellipsoid(
                geo.native(),
                np.ascontiguousarray(p[i]),
                None if at is None else float(at[i]),
                part,
                constraint,
                cast(Inputs, inputs),
            )
        except ValueError as exc:
            raise ValueError(f"pose{list(i)}: {exc}") from None
        centre[i], semi_axes[i], directions[i], singular[i] = (
            d["centre"],
            d["semi_axes"],
            d["directions"],
            d["singular"],
        )
    return Ellipsoid(centre, semi_axes, directions, singular, part=part)


def mechanism_inputs(inputs: str) -> str:
    """A Mechanism's inputs for the oscillator's names (``"fixed-l5"`` is
    ``"legs"``, ``"with-l5"`` is ``"with-guides"``); others as given."""
    return {"fixed-l5": "legs", "with-l5": "with-guides"}.get(inputs, inputs)
