"""Design families: a base geometry and named scalar parameters (docs/model.md).

One naming scheme covers every scalar of a geometry (``i`` is 1 … 4, the
axis ``x``, ``y`` or ``z``; base frame for ``B``, upper-plate frame for ``b``):

=============================================  ===================================
name                                           scalar(s)
=============================================  ===================================
``B<i>.<axis>``, ``b<i>.<axis>``               a base or platform point (m)
``l<i>.stroke.min``, ``l<i>.stroke.max``       an actuator's stroke limits (m)
``l<i>.max_rate``                              an actuator's maximum rate (m/s)
``l5.anchor.<axis>``                           l5's fixed point A (m)
``l5.stroke.min``, ``l5.stroke.max``           l5's stroke (m)
``l5.max_rate``                                l5's maximum rate (m/s)
``E.<axis>``                                   the shared base joint of l1 and l4
``B23.<axis>``, ``b14.<axis>``, ``b23.<axis>``  a pair mirrored in the x–z plane
``l14.<…>``, ``l23.<…>``                       a pair's stroke or rate
=============================================  ===================================

A parameter's value is the scalar's value (not an offset). In a mirrored
pair the first actuator takes the value and the second the same value,
negated for ``y``: ``b23.y = 1.2`` puts b2 at y = 1.2 and b3 at y = −1.2.

The shared joint E: without an l5, ``E.x`` sets B1.x and B4.x together.
With an l5, B1 and B4 are the joint at mid-stroke, ``A + l5_mid·u``, so
``B1.*`` and ``B4.*`` are refused; ``E.<axis>`` then moves the guide (the
anchor A) so that the joint at mid-stroke is at the value, and after
``l5.anchor.*`` or ``l5.stroke.*`` B1 and B4 follow the joint. ``E.z`` and
``l5.anchor.z`` (one scalar) cannot both be parameters. The guide's
direction is not a parameter (a unit vector is not a free scalar); change
it in the base geometry.

A family of a :class:`casing.Mechanism` (a hexapod, a 3-RPS, a machine
file of any kind) names its parameters per leg and guide in the same way
(``B3.x``, ``b5.z``, ``l2.stroke.max``), with each machine's linked ones
(a radial hexapod's radii and gaps); see :mod:`casing.design.machine`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Generic, TypeVar, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real
from casing.design import machine as _machine
from casing.geometry import L5, Geometry, check_geometry
from casing.mechanism import Mechanism

#: A family's base: a Geometry or a Mechanism.
Base = TypeVar("Base", Geometry, Mechanism)


def parameter_names(geometry: Geometry | Mechanism) -> tuple[str, ...]:
    """Every parameter name ``geometry`` accepts (module docs, and
    :mod:`casing.design.machine` for a Mechanism), singles first."""
    if isinstance(geometry, Mechanism):
        return _machine.parameter_names(geometry)
    return tuple(_casing.design_parameters(check_geometry(geometry).native()))


class Family(Generic[Base]):
    """A base geometry and named scalar parameters (module docs). Immutable.

    Parameters
    ----------
    base : Geometry or Mechanism
        The base design: the oscillator's ``Geometry``, or a machine of any
        kind (its parameters: :mod:`casing.design.machine`).
    params : sequence of str
        Parameter names; none may set a scalar another sets.

    Attributes
    ----------
    base : Geometry or Mechanism
    params : tuple of str
    base_values : ndarray, shape (len(params),)
        The parameters' values in ``base``.

    Raises
    ------
    ValueError
        An unknown parameter, one the base geometry does not have (``l5.*``
        without an l5, ``B1.*`` with one) or two that set one scalar; the
        message names the parameter.
    TypeError
        ``params`` is a string or holds a non-string.
    """

    __slots__ = ("_parsed", "base", "base_values", "params")
    base: Base
    params: tuple[str, ...]
    base_values: NDArray[np.float64]
    _parsed: tuple[_machine.Param, ...]

    def __init__(self, base: Base, params: Sequence[str]) -> None:
        if isinstance(params, str) or not all(isinstance(p, str) for p in params):
            raise TypeError("params must be a sequence of parameter names (str)")
        names = tuple(params)
        if isinstance(base, Mechanism):
            parsed = _machine.parameters(base, names)
            values = _machine.base_values(base, parsed)
            object.__setattr__(self, "_parsed", parsed)
            geo: Any = base
        else:
            geo = check_geometry(base)
            values = np.array(_casing.design_family(geo.native(), list(names)), dtype=np.float64)
            object.__setattr__(self, "_parsed", ())
        values.setflags(write=False)
        object.__setattr__(self, "base", geo)
        object.__setattr__(self, "params", names)
        object.__setattr__(self, "base_values", values)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Family is immutable; cannot set {name!r}")

    def __repr__(self) -> str:
        pairs = ", ".join(f"{p}={v:g}" for p, v in zip(self.params, self.base_values, strict=True))
        return f"Family({pairs})"

    @overload
    def geometry(self: Family[Geometry], values: ArrayLike) -> Geometry: ...
    @overload
    def geometry(self: Family[Mechanism], values: ArrayLike) -> Mechanism: ...
    def geometry(self, values: ArrayLike) -> Geometry | Mechanism:
        """The design with these parameter values (one per parameter), the
        same geometry (or mechanism, for a family of one) a design sweep
        evaluates.

        Raises
        ------
        ValueError
            Wrong length, a non-finite value, or not a valid geometry (the
            message lists the parameters' values and the geometry's error).
        """
        v = as_real("values", values)
        if v.shape != (len(self.params),):
            raise ValueError(
                f"values must have shape ({len(self.params)},), one per parameter, got {v.shape}"
            )
        if not np.isfinite(v).all():
            k = int(np.argmin(np.isfinite(v)))
            raise ValueError(f"values[{k}] is {v[k]}; it must be finite")
        if isinstance(self.base, Mechanism):
            return _machine.design(self.base, self._parsed, v)
        d = dict(
            _casing.design_geometry(self.base.native(), list(self.params), [float(x) for x in v])
        )
        l5 = d.pop("l5", None)
        # the actuators' data (forces, stiffnesses, joints) are the base's
        held = self.base.l5
        l5_data: dict[str, Any] = (
            {} if held is None else {"max_force": held.max_force, "stiffness": held.stiffness}
        )
        return Geometry(
            **d,
            l5=None if l5 is None else L5(**l5, **l5_data),
            neutral=self.base.neutral,
            **self.base.actuator_data(),
        )
