"""The guide study of a mechanism report: the oscillator's l5 study
(``casing.report.l5``) for any machine with a guide, over its own task.

For each position ``s`` of a list (m along the guide's unit direction,
within its stroke), the machine with that guide held at ``s`` (its other
guides where the machine holds them):

- the **reachable range of pitch** through the report's slice (the task's
  ``pitch`` coordinate; every other coordinate at the slice's value): the
  interval around the slice's pitch over which the task places the platform
  and every leg length stays within its stroke, sampled every
  ``PITCH_STEP`` outward to ±``PITCH_LIMIT`` and each end refined by
  ``BISECTIONS`` bisection steps (the oscillator's search,
  ``casing.report.l5.pitch_ends``); NaN where the
  slice's pose itself is out of reach;
- over the report's workspace at the slice's height (``z`` held at its
  slice value when the task has ``z``; every other axis whole): the
  rotational **GCI** (mean σ3/σ1 of ``J'_R`` over the reachable poses,
  singular ones counting 0), the **mean M_R** over the reachable poses on
  ranges fixed over every position of the list together (min and max of
  the volume and isotropy of ``J'_R`` over the reachable, non-singular
  poses of all of them, so the values compare) and the **reachable fraction** (the
  native reductions, ``casing.design.machine_sweep.summarize``).

The same is computed at the guide's mid-stroke, and
``mid_maximises_pitch_range`` says whether no position of the list has a
larger pitch range than mid-stroke (within 1e-9 rad). A machine without a
guide has no such study: the report says so.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.design.machine_sweep import summarize
from casing.grid import REDUCTIONS
from casing.mechanism import Mechanism, MechanismGrid
from casing.mechanism import inverse_kinematics as mechanism_lengths
from casing.mechanism import manipulability_grid as mechanism_grid
from casing.report.l5 import PitchRange, pitch_ends

GUIDE_PNG = "guide_pitch.png"

_grid: Any = mechanism_grid  # its axes are keywords


def guide_positions(machine: Mechanism, values: NDArray[np.float64], guide: int = 0) -> Any:
    """``values`` if the machine has guide ``guide`` and they lie within its
    stroke, else a ``ValueError`` that says so."""
    if not machine.guides:
        raise ValueError(
            f"l5: this {machine.kind} machine has no guide, so no guide study (add a [[guide]])"
        )
    lo, hi = machine.guides[guide].stroke
    v = np.asarray(values, dtype=np.float64)
    if v.ndim != 1 or v.size == 0 or not np.all((lo <= v) & (v <= hi)):
        raise ValueError(
            f"l5: values must lie within guide {guide + 1}'s stroke [{lo:g}, {hi:g}] m"
        )
    return v


def held_at(machine: Mechanism, s: float, guide: int = 0) -> Mechanism:
    """``machine`` with guide ``guide`` held at ``s`` (m)."""
    guides = list(machine.guides)
    guides[guide] = dataclasses.replace(guides[guide], position=float(s))
    return Mechanism(
        machine.kind,
        machine.base,
        machine.platform,
        machine.stroke,
        machine.max_rate,
        axes=machine.axes,
        guides=guides,
        names=machine.names,
    )


@dataclass(frozen=True)
class GuideStudy(PitchRange):
    """``guide_study``'s results (module docs); angles in radians, lengths in metres.

    Attributes
    ----------
    guide : int
        The guide studied (0-based).
    positions : ndarray, shape (n,)
    pitch_min, pitch_max : ndarray, shape (n,)
        The reachable pitch interval through the slice.
    gci_rot, mean_rot_index, reachable_fraction : ndarray, shape (n,)
        Over the workspace at the slice's height (NaN where no pose is
        reachable).
    mid : float
        The guide's mid-stroke.
    mid_pitch_min, mid_pitch_max, mid_gci_rot : float
    slice : dict of str to float
        The slice (m, rad), one value per task coordinate.
    units : dict of str to str
    """

    guide: int
    positions: NDArray[np.float64]
    pitch_min: NDArray[np.float64]
    pitch_max: NDArray[np.float64]
    gci_rot: NDArray[np.float64]
    mean_rot_index: NDArray[np.float64]
    reachable_fraction: NDArray[np.float64]
    mid: float
    mid_pitch_min: float
    mid_pitch_max: float
    mid_gci_rot: float
    slice: dict[str, float]
    units: dict[str, str]


def _within(m: Mechanism, poses: NDArray[np.float64], threads: int | None) -> Any:
    """The task places the platform with every length within its stroke."""
    lengths = mechanism_lengths(m, poses, threads=threads)
    lo, hi = m.stroke[:, 0], m.stroke[:, 1]
    return np.all((lo <= lengths) & (lengths <= hi), axis=-1)


def pitch_range(
    m: Mechanism, at: Mapping[str, float], threads: int | None = None
) -> tuple[float, float]:
    """The reachable pitch interval ``(min, max)`` (rad) of ``m`` through the
    pose ``at`` (module docs); NaN where ``at`` is out of reach."""
    names = list(m.coordinates)
    k = names.index("pitch")
    pose = np.array([float(at[n]) for n in names])
    pitch = float(pose[k])

    def poses(p: NDArray[np.float64]) -> NDArray[np.float64]:
        rows = np.repeat(pose[None], len(p), axis=0)
        rows[:, k] = p
        return rows

    def inside(p: NDArray[np.float64]) -> Any:
        return _within(m, poses(np.ravel(p)), threads).reshape(np.shape(p))

    lo, hi = pitch_ends(inside, pitch, 1)
    return float(lo[0]), float(hi[0])


def _ranges(grids: list[MechanismGrid]) -> Any:
    """``((Mev_min, Mev_max, iso_min, iso_max)`` of trans, of rot) over the
    reachable, non-singular poses of every grid; None where there is none."""
    out = []
    for part in ("trans", "rot"):
        values = []
        for g in grids:
            p = getattr(g, part)
            ok = g.reachable & np.isfinite(p.volume) & np.isfinite(p.isotropy)
            values.append((p.volume[ok], p.isotropy[ok]))
        v = np.concatenate([a for a, _ in values])
        i = np.concatenate([b for _, b in values])
        if v.size == 0:
            return None
        out.append((float(v.min()), float(v.max()), float(i.min()), float(i.max())))
    return (out[0], out[1])


def guide_study(
    machine: Mechanism,
    positions: NDArray[np.float64],
    axes: Mapping[str, NDArray[np.float64]],
    slice_at: Mapping[str, float],
    *,
    guide: int = 0,
    constraint: str | None = None,
    threads: int | None = None,
) -> GuideStudy:
    """The pitch range, GCI and mean M_R over the guide's ``positions``
    (module docs).

    Parameters
    ----------
    machine : Mechanism
        A machine with a guide, whose task has ``pitch``.
    positions : ndarray, shape (n,)
        Guide positions (m), within its stroke.
    axes : dict
        The report's axes, one per task coordinate (m, rad).
    slice_at : dict
        The report's slice, one value per task coordinate (m, rad).
    guide : int
        The guide studied (0-based).
    constraint : {"exact", "paper"}, optional
        A casing-oscillator's velocity model.
    threads : int, optional

    Raises
    ------
    ValueError
        No guide, positions outside its stroke, a task without pitch.
    """
    values = guide_positions(machine, positions, guide)
    if "pitch" not in machine.coordinates:
        raise ValueError(f"l5: a {machine.kind} task has no pitch for the guide study")
    lo, hi = machine.guides[guide].stroke
    mid = 0.5 * (lo + hi)
    at_height = {
        n: (np.array([slice_at[n]]) if n == "z" else np.asarray(a)) for n, a in axes.items()
    }
    machines = [held_at(machine, s, guide) for s in [*values, mid]]
    grids = [
        _grid(m, constraint=constraint, threads=threads, **at_height)  # reachable-normalised
        for m in machines
    ]
    ranges = _ranges(grids[: len(values)])  # the positions' own (mid-stroke's not)
    gci, mean, frac = [], [], []
    for g in grids:
        red = dict(zip(REDUCTIONS, summarize(g, ranges, False, threads)["values"], strict=True))
        gci.append(float(red["rot.gci"]))
        mean.append(float(red["rot.mean_index"]) if ranges is not None else float("nan"))
        frac.append(float(red["reachable_fraction"]))
    pitch = [pitch_range(m, slice_at, threads) for m in machines]
    n = len(values)
    return GuideStudy(
        guide=guide,
        positions=values,
        pitch_min=np.array([p[0] for p in pitch[:n]]),
        pitch_max=np.array([p[1] for p in pitch[:n]]),
        gci_rot=np.array(gci[:n]),
        mean_rot_index=np.array(mean[:n]),
        reachable_fraction=np.array(frac[:n]),
        mid=mid,
        mid_pitch_min=pitch[n][0],
        mid_pitch_max=pitch[n][1],
        mid_gci_rot=gci[n],
        slice={k: float(v) for k, v in slice_at.items()},
        units=dict(zip(machine.coordinates, machine.units, strict=True)),
    )


def _floats(a: Any, scale: float = 1.0) -> list[float | None]:
    return [None if not np.isfinite(x) else float(x * scale) for x in np.atleast_1d(a)]


def guide_record(study: GuideStudy) -> dict[str, Any]:
    """The study as JSON (``summary["guide"]``): degrees for angles, metres
    for lengths."""
    deg = 180.0 / np.pi
    r = study.pitch_range
    best = int(np.nanargmax(r)) if np.isfinite(r).any() else None
    at = {
        (f"{n}_deg" if study.units[n] == "rad" else f"{n}_m"): (
            v * deg if study.units[n] == "rad" else v
        )
        for n, v in study.slice.items()
    }
    return {
        "guide": study.guide + 1,
        "slice": at,
        "mid_stroke_m": study.mid,
        "positions_m": [float(x) for x in study.positions],
        "pitch_min_deg": _floats(study.pitch_min, deg),
        "pitch_max_deg": _floats(study.pitch_max, deg),
        "pitch_range_deg": _floats(r, deg),
        "gci_rot": _floats(study.gci_rot),
        "mean_rot_index": _floats(study.mean_rot_index),
        "reachable_fraction": _floats(study.reachable_fraction),
        "at_mid_stroke": {
            "pitch_min_deg": _floats(study.mid_pitch_min, deg)[0],
            "pitch_max_deg": _floats(study.mid_pitch_max, deg)[0],
            "pitch_range_deg": _floats(study.mid_pitch_range, deg)[0],
            "gci_rot": _floats(study.mid_gci_rot)[0],
        },
        "largest_pitch_range": None
        if best is None
        else {"position_m": float(study.positions[best]), "pitch_range_deg": float(r[best] * deg)},
        "mid_maximises_pitch_range": study.mid_maximises_pitch_range,
    }


def plot_guide(study: GuideStudy, path: Path) -> None:
    """Pitch range (top) and GCI, mean M_R, reachable fraction (bottom) over
    the guide's position, mid-stroke marked, as a PNG."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    deg = 180.0 / np.pi
    fig = Figure(figsize=(7.0, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, sharex=True)
    x = study.positions
    top.fill_between(x, study.pitch_min * deg, study.pitch_max * deg, alpha=0.25, label="reachable")
    top.plot(x, study.pitch_range * deg, "k-", label="range (max − min)")
    for ax in (top, bottom):
        ax.axvline(study.mid, color="tab:red", ls=":", lw=1.5)
    top.plot(
        [study.mid],
        [study.mid_pitch_range * deg],
        "o",
        color="tab:red",
        label=f"mid-stroke, {study.mid:.3g} m: {study.mid_pitch_range * deg:.3g}°",
    )
    held = ", ".join(
        f"{n} = {v * deg:.4g}°" if study.units[n] == "rad" else f"{n} = {v:.4g} m"
        for n, v in study.slice.items()
        if n != "pitch"
    )
    top.set_ylabel("pitch (°)")
    top.set_title(f"Reachable pitch at {held}, guide {study.guide + 1} held", fontsize=9)
    top.legend(loc="center left", fontsize=8)
    top.grid(alpha=0.3)
    bottom.plot(x, study.gci_rot, "C1-", label="GCI of $J'_R$")
    bottom.plot(x, study.mean_rot_index, "C2-", label="mean $M_R$ (ranges over all positions)")
    bottom.plot(x, study.reachable_fraction, "C7-", label="reachable fraction")
    bottom.set_xlabel(f"guide {study.guide + 1} position (m)")
    bottom.set_ylim(0.0, 1.05)
    bottom.set_title("Over the workspace at the slice's height", fontsize=9)
    bottom.legend(loc="best", fontsize=8)
    bottom.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
