"""NumPy reference of the design-study reductions (docs/model.md, "Design
studies") over the arrays of one grid. Imports nothing of casing."""

from __future__ import annotations

import numpy as np

#: The reductions, in the package's order.
NAMES = (
    "reachable_fraction",
    "trans.gci",
    "trans.worst_isotropy",
    "trans.min_sigma3",
    "trans.mean_volume",
    "trans.mean_index",
    "rot.gci",
    "rot.worst_isotropy",
    "rot.min_sigma3",
    "rot.mean_volume",
    "rot.mean_index",
)


def _mean(v):
    return float(np.mean(v)) if v.size else float("nan")


def _min(v):
    return float(np.min(v)) if v.size else float("nan")


def reductions(reachable, singular, parts):
    """The reductions of one set of poses as a dict.

    ``parts`` maps ``"trans"`` and ``"rot"`` to dicts with
    ``singular_values`` (..., 3), ``volume``, ``isotropy`` and ``index``
    (or None): over the reachable poses W, the GCI (mean isotropy, singular
    poses as 0) and its minimum; over the non-singular poses of W the
    smallest sigma_3, the mean volume and the mean of the finite index.
    """
    reach = np.asarray(reachable, bool)
    sing = np.asarray(singular, bool)
    out = {"reachable_fraction": float(reach.mean()) if reach.size else float("nan")}
    ok = reach & ~sing
    for name, p in parts.items():
        iso = np.where(sing, 0.0, p["isotropy"])[reach]
        out[f"{name}.gci"] = _mean(iso)
        out[f"{name}.worst_isotropy"] = _min(iso)
        out[f"{name}.min_sigma3"] = _min(np.asarray(p["singular_values"])[..., 2][ok])
        out[f"{name}.mean_volume"] = _mean(np.asarray(p["volume"])[ok])
        idx = p.get("index")
        if idx is None:
            out[f"{name}.mean_index"] = float("nan")
        else:
            m = np.asarray(idx)[ok]
            out[f"{name}.mean_index"] = _mean(m[np.isfinite(m)])
    return out


def index_on_ranges(volume, isotropy, ranges):
    """M = Pi * Omega on fixed ``(vmin, vmax, imin, imax)`` (1 where max == min), unclipped."""
    vmin, vmax, imin, imax = ranges

    def norm(x, lo, hi):
        return np.ones_like(x) if hi == lo else (x - lo) / (hi - lo)

    return norm(np.asarray(volume), vmin, vmax) * norm(np.asarray(isotropy), imin, imax)


def grid_reductions(base, platform, stroke, max_rate, axes, constraint="exact", ranges=None):
    """The reductions of one design over the full grid ``axes`` (a dict of
    z, roll, pitch, yaw), every field by the NumPy reference of the model;
    ``ranges`` the fixed ``((vmin, vmax, imin, imax),) * 2`` of ``mean_index``
    (trans, rot), or None (``mean_index`` NaN)."""
    from reference import oscillator

    poses = oscillator.grid_poses(axes["z"], axes["roll"], axes["pitch"], axes["yaw"])
    m = oscillator.manipulability(base, platform, stroke, max_rate, poses, constraint)
    parts = {}
    for k, part in enumerate(("trans", "rot")):
        p = dict(m[part])
        p["index"] = (
            None if ranges is None else index_on_ranges(p["volume"], p["isotropy"], ranges[k])
        )
        parts[part] = p
    return reductions(m["reachable"], m["singular"], parts)
