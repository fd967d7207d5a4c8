"""Redundancy resolution for the oscillator's fifth actuator l5 (docs/model.md).

With an l5 the inverse kinematics is redundant: every pose can be reached
with a range of values of l5. ``best_l5`` picks, for each pose, the l5
within its stroke, with every length within its stroke, that maximises an
objective of the machine with l5 held there:

- ``"margin"``: the smallest stroke margin of the five actuators (m), the
  distance of the nearest length (l5's included) to one of its limits;
- ``"trans.isotropy"``, ``"rot.isotropy"``: ``σ3/σ1`` of ``J'_T`` or ``J'_R``;
- ``"trans.volume"``, ``"rot.volume"``: the ellipsoid volumes.

The search is deterministic and runs in the Rust core: the objective at
``samples`` evenly spaced values of l5 (both ends of the stroke included),
then a golden-section search of the two sample spacings around the best
sample down to a bracket of ``L5_TOLERANCE`` = 1e-9 m. The result is the
best l5 evaluated, so it is always feasible. A pose whose feasible values of
l5 all lie between two samples can be missed (reported unreachable); so can
an objective with several maxima put the refinement on the best sampled one,
not the global one.

Any ``Mechanism`` with a guide has the same question: where to hold the
guide. ``best_l5`` answers it for every machine with the same search
(``casing.mechanism.guide``), the guide's position in place of l5; the
casing oscillator as a ``Mechanism`` with its l5 guide takes the
``Geometry``'s native search, the same numbers bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, check_pose_units
from casing._display import ShortRepr
from casing._out import apart_from_inputs, every_field, fill_out, out_arrays
from casing.geometry import L5, Geometry, check_geometry
from casing.kinematics import Constraint
from casing.mechanism import Mechanism
from casing.mechanism.guide import best_guide, chosen_guide

#: What ``best_l5`` maximises (see the module docs).
Objective = Literal["margin", "trans.isotropy", "rot.isotropy", "trans.volume", "rot.volume"]
OBJECTIVES: tuple[str, ...] = tuple(_casing.OBJECTIVES)
#: Samples of l5's stroke before the refinement (default of ``samples=``).
L5_SAMPLES: int = _casing.L5_SAMPLES
#: Width of the refinement's final bracket (m).
L5_TOLERANCE: float = _casing.L5_TOLERANCE


@dataclass(frozen=True, repr=False)
class BestL5(ShortRepr):
    """The best l5 at a batch of poses (leading shape ``...``).

    Attributes
    ----------
    l5 : ndarray, shape (...)
        The best l5 (m); NaN where no l5 reaches the pose.
    objective : ndarray, shape (...)
        The objective at that l5 (m for ``"margin"``, dimensionless for an
        isotropy, m³/s³ or rad³/s³ for a volume); NaN where unreachable.
    reachable : ndarray of bool, shape (...)
        Some l5 within its stroke puts every length within its stroke (and,
        for the measures, the pose is not singular there).
    """

    l5: NDArray[np.float64]
    objective: NDArray[np.float64]
    reachable: NDArray[np.bool_]

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``BEST_L5_FIELDS``), as
        ``best_l5(out=...)`` takes them: the arrays themselves."""
        return {name: getattr(self, name) for name in BEST_L5_FIELDS}


#: The fields of ``best_l5``, by the names ``out=`` uses, with their dtypes
#: (read-only).
BEST_L5_FIELDS: Mapping[str, type[np.generic]] = MappingProxyType(
    {
        "l5": np.float64,
        "objective": np.float64,
        "reachable": np.bool_,
    }
)


def geometry_of(machine: Mechanism) -> Geometry:
    """The oscillator ``Geometry`` of a casing-oscillator ``Mechanism`` whose
    one guide carries legs 1 and 4 (l5), or of one without guides: the same
    joints, strokes and rates, the guide as l5 (its direction normalised, as
    the mechanism uses it; the guided legs' base joints at its mid-stroke).

    Raises
    ------
    ValueError
        Another kind, or guides that are not l5 (the message says which).
    """
    if machine.kind != "casing-oscillator":
        raise ValueError(
            f"geometry: a {machine.kind} Mechanism is not a casing oscillator; "
            "the best guide position is the casing oscillator's (l5)"
        )
    if len(machine.guides) > 1 or (machine.guides and sorted(machine.guides[0].legs) != [0, 3]):
        raise ValueError(
            "geometry: the Mechanism's guides are not l5 (one guide carrying legs 1 and 4)"
        )
    base = np.array(machine.base, copy=True)
    l5 = None
    if machine.guides:
        g = machine.guides[0]
        u = np.asarray(g.direction, dtype=np.float64)
        l5 = L5(g.anchor, u / np.linalg.norm(u), g.stroke, g.max_rate)
        base[[0, 3]] = l5.joint(l5.mid)
    return Geometry(
        base, machine.platform, machine.stroke, machine.max_rate, l5=l5, names=machine.names
    )


def best_l5(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    objective: Objective = "margin",
    constraint: Constraint = "exact",
    *,
    samples: int | None = None,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | BestL5 | None = None,
    guide: int | None = None,
) -> BestL5:
    """The l5 that maximises ``objective`` at each pose (module docs).

    Parameters
    ----------
    geometry : Geometry or Mechanism
        A geometry with an l5, or any ``Mechanism`` with a guide: the
        guide's position is what is chosen (m along its unit direction, the
        result's ``l5``). The casing oscillator as a ``Mechanism`` whose one
        guide carries legs 1 and 4 (its l5) gives its ``Geometry``'s answers
        bit for bit (``geometry_of``); any other machine is searched the
        same way over its own kernel, natively (``casing.mechanism.guide``:
        some 50–100 µs per pose measured, within 1.5× of the oscillator's
        own search).
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians; for a
        ``Mechanism``, rows of its task coordinates ``(..., N)``.
    objective : {"margin", "trans.isotropy", "rot.isotropy", "trans.volume", "rot.volume"}
        What to maximise, of the machine with l5 held fixed.
    constraint : {"exact", "paper"}
        The casing constraint model of the measures.
    samples : int, optional
        Samples of l5's stroke, at least 2 (default ``L5_SAMPLES`` = 33).
    threads : int, optional
        Worker threads (default: all cores). Results do not depend on it.
    out : mapping of field name to ndarray, or BestL5, optional
        Arrays to write into, as NumPy's ``out=``: one for each of
        ``BEST_L5_FIELDS``, of the leading shape of ``poses`` and the dtype
        ``BEST_L5_FIELDS`` gives, C-contiguous, writeable and sharing no
        memory with another or with ``poses``; or a previous result of that
        shape (for filling slices of a study's arrays batch by batch; the
        search over l5 costs far more than new arrays). Every value is
        overwritten and the result holds these arrays. The workers write
        them with the GIL released: do not touch them from another thread
        until the call returns. After an error their contents are
        unspecified.

    guide : int, optional
        A ``Mechanism``'s guide to place (0-based), the others held where
        the machine holds them; default its only guide (required with
        several).

    Returns
    -------
    BestL5
        Arrays with the leading shape of ``poses``; ``out``'s arrays when
        given.

    Raises
    ------
    ValueError
        A geometry without an l5, a Mechanism without guides (or with
        several and no ``guide``, or a ``guide`` it does not have; ``guide``
        for a Geometry), bad poses (as ``inverse_kinematics``), an
        unknown objective, fewer than 2 samples; an ``out`` array missing,
        unknown, of the wrong dtype or shape, not C-contiguous, read-only or
        sharing memory with another or with ``poses`` (the message names
        ``out`` and the field).
    TypeError
        ``out`` not a mapping of arrays or a ``BestL5``.
    """
    if isinstance(geometry, Mechanism) and not carries_l5(geometry, guide):
        return _best_guide(geometry, poses, objective, constraint, guide, samples, threads, out)
    geo = geometry_of(geometry) if isinstance(geometry, Mechanism) else check_geometry(geometry)
    if guide is not None and not isinstance(geometry, Mechanism):
        raise ValueError("guide: only for a Mechanism (a Geometry's one guide is its l5)")
    p = as_real("poses", poses)
    check_pose_units("poses", p)
    buffers = None
    if out is not None:
        buffers = out_arrays(out, list(BEST_L5_FIELDS), BestL5, BEST_L5_FIELDS)
        every_field(buffers, list(BEST_L5_FIELDS), "the best l5")
        apart_from_inputs(buffers, {"poses": p})
    d = _casing.best_l5(geo.native(), p, objective, constraint, samples, threads, buffers)
    return BestL5(**d)


def carries_l5(machine: Mechanism, guide: int | None = None) -> bool:
    """Whether ``machine`` is the casing oscillator with its l5: a
    casing-oscillator whose one guide carries legs 1 and 4 (``guide`` None
    or 0), whose best guide position is its ``Geometry``'s (bit for bit)."""
    return (
        machine.kind == "casing-oscillator"
        and len(machine.guides) == 1
        and sorted(machine.guides[0].legs) == [0, 3]
        and (guide is None or (not isinstance(guide, bool) and guide == 0))
    )


def _best_guide(
    machine: Mechanism,
    poses: ArrayLike,
    objective: str,
    constraint: str,
    guide: int | None,
    samples: int | None,
    threads: int | None,
    out: Mapping[str, NDArray[Any]] | BestL5 | None,
) -> BestL5:
    """The best guide position of a machine other than the oscillator's l5
    (``casing.mechanism.guide``), into ``out``'s arrays when given (checked
    as the oscillator's)."""
    k = chosen_guide(machine, guide)
    p = as_real("poses", poses)
    buffers = None
    if out is not None:
        buffers = out_arrays(out, list(BEST_L5_FIELDS), BestL5, BEST_L5_FIELDS)
        every_field(buffers, list(BEST_L5_FIELDS), "the best l5")
        apart_from_inputs(buffers, {"poses": p})
    d = best_guide(
        machine,
        p,
        objective,
        "exact" if constraint is None else constraint,
        guide=k,
        samples=samples,
        threads=threads,
    )
    if buffers is not None:
        fill_out(buffers, d)
    return BestL5(**d)
