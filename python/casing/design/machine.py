"""The design parameters of a :class:`casing.Mechanism` (docs/model.md,
"Design parameters of a mechanism").

One naming scheme for every machine; ``i`` is a leg, 1 … N, ``j`` a guide,
named ``l<N+j>`` (the input it drives: the oscillator's guide is ``l5``),
the axis ``x``, ``y`` or ``z`` (base frame for ``B`` and a guide's anchor,
platform frame for ``b``):

==========================================  ======================================
name                                        scalar(s)
==========================================  ======================================
``B<i>.<axis>``, ``b<i>.<axis>``            a base or platform joint (m)
``l<i>.stroke.min``, ``l<i>.stroke.max``    a leg's stroke (m)
``l<i>.max_rate``                           a leg's largest rate (m/s)
``legs.stroke.min``, ``legs.stroke.max``,   the same scalar of every leg
``legs.max_rate``
``l<N+j>.anchor.<axis>``                    guide j's anchor A (m)
``l<N+j>.stroke.min``, ``.stroke.max``      its stroke (m)
``l<N+j>.max_rate``                         its largest rate (m/s)
``l<N+j>.position``                         where it is held (m; default mid-stroke)
==========================================  ======================================

Linked parameters, by kind:

- a hexapod whose joints lie as ``casing.machines.stewart_radial`` lays
  them (recognised from the joints, to 1e-9 of the radii): ``base_radius``,
  ``platform_radius`` (m), ``base_gap``, ``platform_gap`` (rad); the joints
  are laid again from the four values (those not parameters: the base's),
  their ``z`` kept, so a radius or gap clashes with ``B<i>.x``/``.y`` (or
  ``b<i>``);
- a 3-RPS laid as ``casing.machines.rps3`` lays it: ``base_radius`` and
  ``platform_radius`` (the revolute axes stay tangent);
- a casing oscillator: ``E.<axis>``, the shared base joint of l1 and l4
  (both ``B1`` and ``B4`` without a guide; with a guide carrying l1 and l4,
  the joint at the guide's held position, moved by moving the anchor, so
  that ``E.z`` and ``l5.anchor.z`` clash), and the pairs mirrored in the
  x–z plane ``B23``, ``b14``, ``b23``, ``l14.<…>``, ``l23.<…>`` (the first
  leg takes the value, the second the same value, negated for ``y``), as
  for a ``Geometry``.

A leg carried by a guide has no base joint of its own (the guide's
``A + s·u`` is): its ``B<i>.*`` is refused. A parameter's value is the
scalar's value, not an offset. Two parameters that set one scalar are
refused.
"""

from __future__ import annotations

import inspect
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.machines import rps3, stewart_radial
from casing.mechanism import Mechanism

AXES = ("x", "y", "z")
_FIELDS = ("stroke.min", "stroke.max", "max_rate")
_PAIRS = {"14": (0, 3), "23": (1, 2)}
_RADIAL = ("base_radius", "platform_radius", "base_gap", "platform_gap")
#: A layout is recognised when the joints lie within this fraction of the
#: largest radius of the constructor's joints.
LAYOUT_TOLERANCE = 1e-9

#: A scalar of a mechanism: ``(what, index, component)``.
Slot = tuple[str, int, int]


@dataclass(frozen=True)
class Param:
    """One named parameter: the scalars it sets, each to ``sign × value``."""

    name: str
    moves: tuple[tuple[Slot, float], ...]


def _clash(s: Slot, t: Slot) -> bool:
    """Slots that cannot both be set: one scalar, the joint and the anchor
    of a guide along one axis, or a layout and a joint's x or y it lays."""
    if {s[0], t[0]} == {"joint", "anchor"}:
        return s[1:] == t[1:]
    for lay, point in ((s, t), (t, s)):
        if lay[0] == "layout" and point[0] in ("base", "platform"):
            return point[0] == ("base", "platform")[lay[1]] and point[2] in (0, 1)
    return s == t


def layout(machine: Mechanism) -> dict[str, float] | None:
    """The constructor's values of ``machine``'s joints: ``base_radius``,
    ``platform_radius`` (and ``base_gap``, ``platform_gap`` for a hexapod)
    when they lie as ``stewart_radial`` or ``rps3`` lays them; None
    otherwise."""
    base, plat = machine.base, machine.platform
    if machine.kind not in ("stewart", "rps3"):
        return None
    rb = float(np.hypot(base[0, 0], base[0, 1]))
    rp = float(np.hypot(plat[0, 0], plat[0, 1]))
    if not (rb > 0 and rp > 0):
        return None
    found: dict[str, float] = {"base_radius": rb, "platform_radius": rp}
    try:
        if machine.kind == "stewart":
            gb = float(
                np.mod(
                    np.arctan2(base[1, 1], base[1, 0]) - np.arctan2(base[0, 1], base[0, 0]),
                    2 * np.pi,
                )
            )
            gp = float(
                2 * np.pi / 3
                - np.mod(
                    np.arctan2(plat[1, 1], plat[1, 0]) - np.arctan2(plat[0, 1], plat[0, 0]),
                    2 * np.pi,
                )
            )
            # a gap of 0 (the 3-3 hexapod) may come back as -1e-17 or 2π - 1e-16
            gb, gp = (0.0 if min(abs(g), abs(2 * np.pi - g)) < 1e-12 else g for g in (gb, gp))
            found.update(base_gap=gb, platform_gap=gp)
        laid = _lay(machine, found)
    except ValueError:
        return None
    scale = LAYOUT_TOLERANCE * max(rb, rp)
    same = np.allclose(laid[0], base, rtol=0, atol=scale) and np.allclose(
        laid[1], plat, rtol=0, atol=scale
    )
    if machine.kind == "rps3" and machine.axes is not None:
        same = same and np.allclose(laid[2], machine.axes, rtol=0, atol=1e-9)
    return found if same else None


def _lay(machine: Mechanism, values: dict[str, float]) -> tuple[NDArray[np.float64], ...]:
    """Joints (and 3-RPS axes) laid by the constructor from ``values``."""
    if machine.kind == "stewart":
        m = stewart_radial(*(values[k] for k in _RADIAL), stroke=(1.0, 2.0), max_rate=1.0)
    else:
        m = rps3(values["base_radius"], values["platform_radius"], stroke=(1.0, 2.0), max_rate=1.0)
    axes = np.zeros((0, 3)) if m.axes is None else m.axes
    return m.base, m.platform, axes


def _carrier(machine: Mechanism, leg: int) -> int | None:
    for j, g in enumerate(machine.guides):
        if leg in g.legs:
            return j
    return None


def _unknown(name: str, machine: Mechanism) -> ValueError:
    return ValueError(
        f"params: {name!r}: unknown parameter of this {machine.kind} machine; expected one of "
        f"{', '.join(parameter_names(machine)[:12])}, ... (casing.design.parameter_names)"
    )


def _index(digits: str, count: int) -> int | None:
    """The 0-based index of a 1-based number written plainly, or None."""
    if not digits.isdigit() or digits != str(int(digits)):
        return None
    k = int(digits)
    return k - 1 if 1 <= k <= count else None


def parse(machine: Mechanism, name: str) -> Param:
    """The scalars parameter ``name`` sets (module docs); ValueError naming
    it otherwise."""
    n = machine.legs
    parts = name.split(".")
    oscillator = machine.kind == "casing-oscillator"
    moves: list[tuple[Slot, float]] = []

    def refuse(why: str) -> ValueError:
        return ValueError(f"params: {name!r}: {why}")

    lay = layout(machine)
    if name in _RADIAL:
        if lay is None or name not in lay:
            raise refuse(
                "a layout parameter of a machine laid by casing.machines.stewart_radial "
                "(or rps3, for the radii); this machine's joints are not"
            )
        k = _RADIAL.index(name)
        return Param(name, ((("layout", k % 2, k // 2), 1.0),))
    if oscillator and len(parts) == 2 and parts[0] == "E" and parts[1] in AXES:
        a = AXES.index(parts[1])
        c1, c4 = _carrier(machine, 0), _carrier(machine, 3)
        if c1 is None and c4 is None:
            return Param(name, ((("base", 0, a), 1.0), (("base", 3, a), 1.0)))
        if c1 is not None and c1 == c4:
            return Param(name, ((("joint", c1, a), 1.0),))
        raise refuse("l1 and l4 do not share a base joint here (one rides on a guide)")
    if len(parts) == 2 and parts[0][:1] in ("B", "b") and parts[1] in AXES:
        a = AXES.index(parts[1])
        digits = parts[0][1:]
        base = parts[0][0] == "B"
        legs: tuple[int, ...]
        if oscillator and digits in _PAIRS:
            legs = _PAIRS[digits]
            if base and digits == "14":
                raise refuse("l1 and l4 share the base joint E; vary E.<x|y|z>")
        else:
            i = _index(digits, n)
            if i is None:
                raise _unknown(name, machine)
            legs = (i,)
        if base:
            for i in legs:
                j = _carrier(machine, i)
                if j is not None:
                    raise refuse(
                        f"leg {i + 1} rides on guide l{n + j + 1}: its base joint is the "
                        f"guide's; vary l{n + j + 1}.anchor.<x|y|z>"
                        + (" or E.<x|y|z>" if oscillator else "")
                    )
        what = "base" if base else "platform"
        for k, i in enumerate(legs):
            sign = -1.0 if len(legs) == 2 and k == 1 and a == 1 else 1.0
            moves.append(((what, i, a), sign))
        return Param(name, tuple(moves))
    head, rest = parts[0], ".".join(parts[1:])
    if head[:1] == "l" or head == "legs":
        if head == "legs":
            legs = tuple(range(n))
        elif oscillator and head[1:] in _PAIRS:
            legs = _PAIRS[head[1:]]
        else:
            i = _index(head[1:], n + len(machine.guides))
            if i is None:
                raise _unknown(name, machine)
            if i >= n:
                return Param(name, (_guide_slot(machine, name, i - n, rest),))
            legs = (i,)
        if rest not in _FIELDS:
            raise _unknown(name, machine)
        what = {"stroke.min": "stroke", "stroke.max": "stroke", "max_rate": "rate"}[rest]
        comp = 1 if rest == "stroke.max" else 0
        return Param(name, tuple(((what, i, comp), 1.0) for i in legs))
    raise _unknown(name, machine)


def _guide_slot(machine: Mechanism, name: str, j: int, rest: str) -> tuple[Slot, float]:
    if rest.startswith("anchor.") and rest[7:] in AXES:
        return (("anchor", j, AXES.index(rest[7:])), 1.0)
    slots = {
        "stroke.min": ("gstroke", j, 0),
        "stroke.max": ("gstroke", j, 1),
        "max_rate": ("grate", j, 0),
        "position": ("position", j, 0),
    }
    if rest not in slots:
        raise _unknown(name, machine)
    return (slots[rest], 1.0)


def parameter_names(machine: Mechanism) -> tuple[str, ...]:
    """Every parameter name ``machine`` accepts (module docs), singles first."""
    n = machine.legs
    out: list[str] = []
    for i in range(n):
        if _carrier(machine, i) is None:
            out += [f"B{i + 1}.{a}" for a in AXES]
    for i in range(n):
        out += [f"b{i + 1}.{a}" for a in AXES]
    for i in range(n):
        out += [f"l{i + 1}.{f}" for f in _FIELDS]
    for j in range(len(machine.guides)):
        g = f"l{n + j + 1}"
        out += [f"{g}.anchor.{a}" for a in AXES]
        out += [f"{g}.{f}" for f in (*_FIELDS, "position")]
    out += [f"legs.{f}" for f in _FIELDS]
    lay = layout(machine)
    if lay is not None:
        out += list(lay)
    if machine.kind == "casing-oscillator":
        c1, c4 = _carrier(machine, 0), _carrier(machine, 3)
        if c1 == c4:
            out += [f"E.{a}" for a in AXES]
        for point in ("B23", "b14", "b23"):
            if point == "B23" and any(_carrier(machine, i) is not None for i in (1, 2)):
                continue
            out += [f"{point}.{a}" for a in AXES]
        out += [f"{pair}.{f}" for pair in ("l14", "l23") for f in _FIELDS]
    return tuple(out)


def parameters(machine: Mechanism, names: Sequence[str]) -> tuple[Param, ...]:
    """The parsed parameters; ValueError on an unknown one or a clash."""
    out: list[Param] = []
    for name in names:
        p = parse(machine, name)
        for q in out:
            if any(_clash(s, t) for s, _ in p.moves for t, _ in q.moves):
                raise ValueError(f"params: {p.name!r}: sets a scalar that {q.name!r} sets too")
        out.append(p)
    return tuple(out)


def _unit(v: tuple[float, float, float]) -> NDArray[np.float64]:
    u = np.asarray(v, dtype=np.float64)
    return u / np.linalg.norm(u)


def base_values(machine: Mechanism, params: Sequence[Param]) -> NDArray[np.float64]:
    """Each parameter's value in ``machine`` (the first scalar it sets)."""
    lay = layout(machine) or {}
    out = []
    for p in params:
        what, i, c = p.moves[0][0]
        if what == "layout":
            out.append(lay[_RADIAL[i + 2 * c]])
        elif what == "base":
            out.append(float(machine.base[i, c]))
        elif what == "platform":
            out.append(float(machine.platform[i, c]))
        elif what == "stroke":
            out.append(float(machine.stroke[i, c]))
        elif what == "rate":
            out.append(float(machine.max_rate[i]))
        else:
            g = machine.guides[i]
            if what == "anchor":
                value = g.anchor[c]
            elif what == "joint":
                value = g.anchor[c] + g.held() * float(_unit(g.direction)[c])
            elif what == "gstroke":
                value = g.stroke[c]
            elif what == "grate":
                value = g.max_rate
            else:
                value = g.held()
            out.append(float(value))
    return np.array(out, dtype=np.float64)


def rebuild(machine: Mechanism, **changes: Any) -> Mechanism:
    """A mechanism of ``machine``'s kind with ``changes`` to its constructor's
    arguments, every other argument (the actuators' data too) the base's."""
    kwargs: dict[str, Any] = {}
    for name, p in inspect.signature(Mechanism.__init__).parameters.items():
        if name == "self" or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        if name in changes:
            kwargs[name] = changes[name]
        elif hasattr(machine, name):
            kwargs[name] = getattr(machine, name)
    return Mechanism(**kwargs)


def design(machine: Mechanism, params: Sequence[Param], values: NDArray[np.float64]) -> Mechanism:
    """The design with these values (one per parameter), validated as any
    mechanism; ValueError naming the parameters' values otherwise."""
    base = np.array(machine.base)
    plat = np.array(machine.platform)
    stroke = np.array(machine.stroke)
    rate = np.array(machine.max_rate)
    guides = list(machine.guides)
    anchors = [list(g.anchor) for g in guides]
    gstroke = [list(g.stroke) for g in guides]
    grate = [g.max_rate for g in guides]
    position: list[float | None] = [g.position for g in guides]
    joints: dict[tuple[int, int], float] = {}
    lay: dict[str, float] = {}
    for p, v in zip(params, values, strict=True):
        for (what, i, c), sign in p.moves:
            x = sign * float(v)
            if what == "base":
                base[i, c] = x
            elif what == "platform":
                plat[i, c] = x
            elif what == "stroke":
                stroke[i, c] = x
            elif what == "rate":
                rate[i] = x
            elif what == "anchor":
                anchors[i][c] = x
            elif what == "joint":
                joints[(i, c)] = x
            elif what == "gstroke":
                gstroke[i][c] = x
            elif what == "grate":
                grate[i] = x
            elif what == "position":
                position[i] = x
            else:
                lay[_RADIAL[i + 2 * c]] = x
    listed = ", ".join(f"{p.name}={float(v)!r}" for p, v in zip(params, values, strict=True))
    try:
        if lay:
            given = {**(layout(machine) or {}), **lay}
            laid = _lay(machine, given)
            if any(k.startswith("base") for k in lay):
                base[:, :2] = laid[0][:, :2]
            if any(k.startswith("platform") for k in lay):
                plat[:, :2] = laid[1][:, :2]
        for j, g in enumerate(guides):
            held = g.position if position[j] is None else position[j]
            mid = 0.5 * (gstroke[j][0] + gstroke[j][1]) if held is None else held
            u = _unit(g.direction)
            for (jj, c), e in joints.items():
                if jj == j:
                    anchors[j][c] = e - mid * float(u[c])
            guides[j] = replace(
                g,
                anchor=(anchors[j][0], anchors[j][1], anchors[j][2]),
                stroke=(gstroke[j][0], gstroke[j][1]),
                max_rate=grate[j],
                position=position[j],
            )
        return rebuild(
            machine, base=base, platform=plat, stroke=stroke, max_rate=rate, guides=guides
        )
    except ValueError as exc:
        raise ValueError(f"values: the design {listed} is not a valid mechanism: {exc}") from None
