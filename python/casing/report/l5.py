"""The paper's claim about l5, tested: pitching motion and M_R over l5's stroke.

The paper fixes the fifth actuator l5 at mid-stroke, saying that this gives
the largest pitching motion. ``l5_study`` computes, for each l5 of a list:

- the **reachable pitch range** through the report's slice (its z, roll
  and yaw; by default the neutral pose's, roll = yaw = 0): the interval of
  pitch around the slice's pitch over which every length (l5's included)
  stays within its stroke, l5 held fixed. Pitch is sampled every
  ``PITCH_STEP`` outward from the slice's pitch to ±``PITCH_LIMIT``; each
  end is then refined by bisection to 1e-12 rad. An end that reaches ±89°
  is reported there. NaN where the slice's pose itself is out of reach.
  This is how far the machine can pitch, so it is the one quantity of the
  report that looks past the workspace's pitch axis (the slice's z, roll
  and yaw are the workspace's);
- over the workspace at that height (the report's roll, pitch and yaw
  axes), the grid with l5 as a fifth axis (``casing.manipulability_grid(...,
  l5=...)``): the rotational **GCI** (mean σ3/σ1 of ``J'_R`` over the
  reachable poses, singular ones counting 0), the **mean M_R** over the
  reachable poses (normalised over the whole grid, every l5 together, so the
  values compare across l5) and the **reachable fraction**.

The same is computed at mid-stroke itself, whether or not it is one of the
values, and ``mid_maximises_pitch_range`` says whether no value of the list
has a larger pitch range than mid-stroke (within 1e-9 rad).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.geometry import NEUTRAL_POSE, Geometry
from casing.grid import manipulability_grid
from casing.kinematics import Constraint, inverse_kinematics

#: Pitch sampling step of the pitch range (rad): 0.05°.
PITCH_STEP = np.deg2rad(0.05)
#: Largest |pitch| searched (rad): 89°.
PITCH_LIMIT = np.deg2rad(89.0)
#: Bisection steps refining each end of the pitch range (from 0.05° to below 1e-12 rad).
BISECTIONS = 40


def _within(
    geo: Geometry,
    pitch: NDArray[np.float64],
    l5: NDArray[np.float64],
    z: float,
    roll: float = 0.0,
    yaw: float = 0.0,
) -> Any:
    """Every length within its stroke at ``(z, roll, pitch, yaw)`` with l5 at ``l5``."""
    poses = np.zeros(np.broadcast_shapes(np.shape(pitch), l5.shape) + (4,))
    poses[..., 0] = z
    poses[..., 1] = roll
    poses[..., 2] = pitch
    poses[..., 3] = yaw
    lengths = inverse_kinematics(geo, poses, np.broadcast_to(l5, poses.shape[:-1]))
    lo, hi = geo.stroke[:, 0], geo.stroke[:, 1]
    ok = np.all((lo <= lengths) & (lengths <= hi), axis=-1)
    assert geo.l5 is not None
    return ok & (geo.l5.stroke[0] <= l5) & (l5 <= geo.l5.stroke[1])


def pitch_ends(
    inside: Callable[[NDArray[np.float64]], NDArray[np.bool_]], pitch: float, n: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The reachable pitch interval ``(min, max)`` (rad) around ``pitch`` of
    ``n`` settings at once (the l5 values here, a guide's position in a
    mechanism report): ``inside(p)``, for pitches ``p`` of a shape that
    broadcasts to ``(..., n)``, says which are within reach, as an array
    of that shape. Sampled every ``PITCH_STEP`` outward to
    ±``PITCH_LIMIT``, each end refined by ``BISECTIONS`` bisection steps
    (module docs); NaN where ``pitch`` itself is out of reach."""
    neutral = inside(np.full(n, pitch))
    if not neutral.any():
        return np.full(n, np.nan), np.full(n, np.nan)
    ends = []
    for sign in (-1.0, 1.0):
        reach = max(PITCH_LIMIT - sign * pitch, 0.0)  # from pitch to ±PITCH_LIMIT
        count = max(1, int(np.ceil(reach / PITCH_STEP)))
        steps = np.minimum(np.arange(1, count + 1) * PITCH_STEP, reach)
        within = np.broadcast_to(inside(pitch + sign * steps[:, None]), (len(steps), n))
        # the first sample out of reach, going outward; len(steps) if none
        first_out = np.where(within.all(axis=0), len(steps), np.argmin(within, axis=0))
        good = np.where(first_out > 0, steps[np.maximum(first_out - 1, 0)], 0.0)
        bad = steps[np.minimum(first_out, len(steps) - 1)]
        capped = first_out == len(steps)
        for _ in range(BISECTIONS):
            mid = 0.5 * (good + bad)
            ok = inside(pitch + sign * mid)
            good, bad = np.where(ok, mid, good), np.where(ok, bad, mid)
        end = np.where(capped, reach, good)
        ends.append(np.where(neutral, pitch + sign * end, np.nan))
    return ends[0], ends[1]


def pitch_range(
    geo: Geometry,
    l5: NDArray[np.float64],
    z: float = NEUTRAL_POSE[0],
    *,
    roll: float = 0.0,
    yaw: float = 0.0,
    pitch: float = 0.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The reachable pitch interval ``(min, max)`` (rad) around ``pitch`` at
    ``(z, roll, ·, yaw)`` for each l5 (module docs); NaN where ``(z, roll,
    pitch, yaw)`` is out of reach."""
    l5 = np.asarray(l5, dtype=np.float64)
    return pitch_ends(lambda p: _within(geo, p, l5, z=z, roll=roll, yaw=yaw), float(pitch), len(l5))


class PitchRange:
    """The pitch range and its mid-stroke comparison, from a study's
    ``pitch_min``, ``pitch_max``, ``mid_pitch_min`` and ``mid_pitch_max``
    (:class:`L5Study`, a mechanism report's ``GuideStudy``)."""

    pitch_min: NDArray[np.float64]
    pitch_max: NDArray[np.float64]
    mid_pitch_min: float
    mid_pitch_max: float

    @property
    def pitch_range(self) -> NDArray[np.float64]:
        """``pitch_max - pitch_min`` (rad)."""
        return self.pitch_max - self.pitch_min

    @property
    def mid_pitch_range(self) -> float:
        """The pitch range at mid-stroke (rad)."""
        return self.mid_pitch_max - self.mid_pitch_min

    @property
    def mid_maximises_pitch_range(self) -> bool:
        """No value studied has a larger pitch range than mid-stroke (to 1e-9 rad)."""
        return bool(np.all(~(self.pitch_range > self.mid_pitch_range + 1e-9)))


@dataclass(frozen=True)
class L5Study(PitchRange):
    """``l5_study``'s results (module docs); angles in radians, lengths in metres.

    Attributes
    ----------
    l5 : ndarray, shape (n,)
        The values of l5 studied.
    z : float
        The height of the study.
    pitch_min, pitch_max : ndarray, shape (n,)
        The reachable pitch interval at ``(z, roll, ·, yaw)`` around ``pitch``.
    gci_rot, mean_rot_index, reachable_fraction : ndarray, shape (n,)
        Over the workspace at height ``z`` (NaN where no pose is reachable).
    mid : float
        Mid-stroke.
    mid_pitch_min, mid_pitch_max, mid_gci_rot : float
        The same at mid-stroke.
    roll, pitch, yaw : float
        The slice the pitch range goes through (rad).
    """

    l5: NDArray[np.float64]
    z: float
    pitch_min: NDArray[np.float64]
    pitch_max: NDArray[np.float64]
    gci_rot: NDArray[np.float64]
    mean_rot_index: NDArray[np.float64]
    reachable_fraction: NDArray[np.float64]
    mid: float
    mid_pitch_min: float
    mid_pitch_max: float
    mid_gci_rot: float
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0


def _per_l5(
    geo: Geometry,
    l5: NDArray[np.float64],
    axes: dict[str, NDArray[np.float64]],
    z: float,
    constraint: Constraint,
    threads: int | None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """GCI of J'_R, mean M_R and reachable fraction per l5 over the workspace at z."""
    grid = manipulability_grid(
        geo,
        z=z,
        roll=axes["roll"],
        pitch=axes["pitch"],
        yaw=axes["yaw"],
        l5=l5,
        constraint=constraint,
        fields=["reachable", "rot.isotropy", "rot.index"],
        threads=threads,
    )
    assert grid.reachable is not None and grid.rot.isotropy is not None
    assert grid.rot.index is not None
    reach = grid.reachable.reshape(-1, len(l5))
    iso = np.where(np.isfinite(grid.rot.isotropy), grid.rot.isotropy, 0.0).reshape(reach.shape)
    index = grid.rot.index.reshape(reach.shape)
    count = reach.sum(axis=0)
    with np.errstate(invalid="ignore"):
        gci = np.where(count > 0, (iso * reach).sum(axis=0) / count, np.nan)
        finite = reach & np.isfinite(index)
        mean = np.where(
            finite.any(axis=0), np.where(finite, index, 0).sum(0) / finite.sum(0), np.nan
        )
    return gci, mean, count / reach.shape[0]


def l5_values(geo: Geometry, values: NDArray[np.float64]) -> NDArray[np.float64]:
    """``values`` if the geometry has an l5 and they lie within its stroke, else
    a ``ValueError`` that says so."""
    if geo.l5 is None:
        raise ValueError("the geometry has no l5 actuator")
    lo, hi = geo.l5.stroke
    v = np.asarray(values, dtype=np.float64)
    if v.ndim != 1 or v.size == 0 or not np.all((lo <= v) & (v <= hi)):
        raise ValueError(f"values must lie within l5's stroke [{lo:g}, {hi:g}] m")
    return v


def l5_study(
    geo: Geometry,
    l5: NDArray[np.float64],
    axes: dict[str, NDArray[np.float64]],
    *,
    z: float = NEUTRAL_POSE[0],
    roll: float = 0.0,
    pitch: float = 0.0,
    yaw: float = 0.0,
    constraint: Constraint = "exact",
    threads: int | None = None,
) -> L5Study:
    """The pitch range, GCI and mean M_R over ``l5`` (module docs).

    Parameters
    ----------
    geo : Geometry
        A geometry with an l5.
    l5 : ndarray, shape (n,)
        Values of l5 (m), within its stroke.
    axes : dict
        The workspace's ``roll``, ``pitch`` and ``yaw`` axes (rad).
    z : float
        The height (m), default the neutral one.
    roll, pitch, yaw : float
        The slice's other values (rad): the pitch range is measured at
        ``(z, roll, ·, yaw)`` around ``pitch``.
    constraint : {"exact", "paper"}
    threads : int, optional
    """
    values = l5_values(geo, l5)
    assert geo.l5 is not None
    line = {"roll": roll, "yaw": yaw, "pitch": pitch}
    lo_pitch, hi_pitch = pitch_range(geo, values, z, **line)
    gci, mean, frac = _per_l5(geo, values, axes, z, constraint, threads)
    mid = geo.l5.mid
    mid_lo, mid_hi = pitch_range(geo, np.array([mid]), z, **line)
    mid_gci = _per_l5(geo, np.array([mid]), axes, z, constraint, threads)[0]
    return L5Study(
        l5=values,
        z=float(z),
        pitch_min=lo_pitch,
        pitch_max=hi_pitch,
        gci_rot=gci,
        mean_rot_index=mean,
        reachable_fraction=frac,
        mid=mid,
        mid_pitch_min=float(mid_lo[0]),
        mid_pitch_max=float(mid_hi[0]),
        mid_gci_rot=float(mid_gci[0]),
        roll=float(roll),
        pitch=float(pitch),
        yaw=float(yaw),
    )


def _floats(a: NDArray[np.float64], scale: float = 1.0) -> list[float | None]:
    return [None if not np.isfinite(x) else float(x * scale) for x in a]


def l5_record(study: L5Study) -> dict[str, Any]:
    """The study as JSON (``summary["l5"]``): degrees for angles, metres for l5."""
    deg = 180.0 / np.pi
    r = study.pitch_range
    best = int(np.nanargmax(r)) if np.isfinite(r).any() else None
    return {
        "z_m": study.z,
        "roll_deg": float(study.roll * deg),
        "pitch_deg": float(study.pitch * deg),
        "yaw_deg": float(study.yaw * deg),
        "mid_stroke_m": study.mid,
        "l5_m": [float(x) for x in study.l5],
        "pitch_min_deg": _floats(study.pitch_min, deg),
        "pitch_max_deg": _floats(study.pitch_max, deg),
        "pitch_range_deg": _floats(r, deg),
        "gci_rot": _floats(study.gci_rot),
        "mean_rot_index": _floats(study.mean_rot_index),
        "reachable_fraction": _floats(study.reachable_fraction),
        "at_mid_stroke": {  # None where mid-stroke does not reach (JSON has no NaN)
            "pitch_min_deg": _floats(np.array([study.mid_pitch_min]), deg)[0],
            "pitch_max_deg": _floats(np.array([study.mid_pitch_max]), deg)[0],
            "pitch_range_deg": _floats(np.array([study.mid_pitch_range]), deg)[0],
            "gci_rot": _floats(np.array([study.mid_gci_rot]))[0],
        },
        "largest_pitch_range": None
        if best is None
        else {"l5_m": float(study.l5[best]), "pitch_range_deg": float(r[best] * deg)},
        "mid_maximises_pitch_range": study.mid_maximises_pitch_range,
    }


def plot_l5(study: L5Study, path: Path) -> None:
    """Pitch range (top) and GCI, mean M_R, reachable fraction (bottom) over l5,
    mid-stroke marked, as a PNG."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    deg = 180.0 / np.pi
    fig = Figure(figsize=(7.0, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, sharex=True)
    x = study.l5
    top.fill_between(x, study.pitch_min * deg, study.pitch_max * deg, alpha=0.25, label="reachable")
    top.plot(x, study.pitch_range * deg, "k-", label="range (max − min)")
    top.plot(x, study.pitch_max * deg, "C0--", lw=1)
    top.plot(x, study.pitch_min * deg, "C0--", lw=1)
    for ax in (top, bottom):
        ax.axvline(study.mid, color="tab:red", ls=":", lw=1.5)
    top.plot(
        [study.mid],
        [study.mid_pitch_range * deg],
        "o",
        color="tab:red",
        label=f"mid-stroke, {study.mid:.3g} m: {study.mid_pitch_range * deg:.3g}°",
    )
    top.set_ylabel("pitch (°)")
    line = f"z = {study.z:.4g} m, roll = {study.roll * deg:.4g}°, yaw = {study.yaw * deg:.4g}°"
    top.set_title(f"Reachable pitch at {line} (the report's slice), l5 held fixed")
    top.legend(loc="center left", fontsize=8)
    top.grid(alpha=0.3)
    bottom.plot(x, study.gci_rot, "C1-", label="GCI of $J'_R$")
    bottom.plot(x, study.mean_rot_index, "C2-", label="mean $M_R$ (normalised over all l5)")
    bottom.plot(x, study.reachable_fraction, "C7-", label="reachable fraction")
    bottom.set_xlabel("l5 (m)")
    bottom.set_ylim(0.0, 1.05)
    bottom.set_title(f"Over the workspace at z = {study.z:.4g} m")
    bottom.legend(loc="best", fontsize=8)
    bottom.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
