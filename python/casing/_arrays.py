"""Input coercion shared by the public functions: real dtype, float64.

Named options, thread counts and grid field names are checked once, by the
native module, with one message each.
"""

from __future__ import annotations

import reprlib
import tomllib
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def as_real(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float64 array, or an error that names ``name``.

    Integer, boolean and float32 input is converted; strides and read-only
    flags are kept (the native layer reads any layout). Complex, string and
    object input raises ``TypeError``; ragged sequences raise ``ValueError``.
    A dask collection (or an xarray object backed by one) raises
    ``TypeError`` instead of being computed into memory behind the caller's
    back (see ``refuse_lazy``).
    """
    refuse_lazy(name, value)
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{name} is not a rectangular numeric array: {exc}") from None
    kind = arr.dtype.kind
    if kind == "c":
        raise TypeError(f"{name} must be real, got complex dtype {arr.dtype}")
    if kind not in "biuf":
        raise TypeError(f"{name} must be a real numeric array, got dtype {arr.dtype}")
    return arr.astype(np.float64, copy=False)


def is_lazy(value: object) -> bool:
    """True for a dask collection, or an xarray object backed by one (the
    dask protocol, without importing dask)."""
    graph = getattr(value, "__dask_graph__", None)
    try:
        return callable(graph) and graph() is not None
    except Exception:  # pragma: no cover - a broken collection is not ours to judge
        return False


def refuse_lazy(name: str, value: object) -> None:
    """``TypeError`` naming ``name`` when ``value`` is lazy (``is_lazy``)."""
    if is_lazy(value):
        raise TypeError(
            f"{name} is a dask array (or backed by one); casing computes in memory and does "
            f"not compute it silently: pass {name}.compute() (it must fit in memory), or use "
            "casing.dask (lazy grids, batches on a cluster)"
        )


_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 80


def short_repr(value: object) -> str:
    """``repr(value)`` cut to a few dozen characters, for error messages.

    Never raises: an integer too long to print (``sys.get_int_max_str_digits``)
    shows as its size in bits, any other unprintable value as its type.
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"<an int of {value.bit_length()} bits>"
    try:
        return _REPR.repr(value)
    except Exception:
        return f"<{type(value).__name__}>"


def broadcast_rows(
    rows_name: str,
    rows: ArrayLike,
    per_row: dict[str, ArrayLike | None],
    like_rows: dict[str, ArrayLike | None] | None = None,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64] | None]]:
    """``rows`` (..., K) and other arrays broadcast to one leading shape.

    ``per_row`` holds arrays of one value per row (an l5 per pose),
    ``like_rows`` arrays of rows like ``rows`` (starting poses); a None
    stays None. The result is read-only views (the native layer reads any
    strides). ``rows`` without a last axis of its own is returned as is,
    for the native layer to report its shape.
    """
    r = as_real(rows_name, rows)
    like = like_rows or {}
    out: dict[str, NDArray[np.float64] | None] = dict.fromkeys([*per_row, *like])
    values = {n: as_real(n, v) for n, v in per_row.items() if v is not None}
    alike = {n: as_real(n, v) for n, v in like.items() if v is not None}
    if r.ndim == 0 or not (values or alike):
        out.update(values)
        out.update(alike)
        return r, out
    k = r.shape[-1]
    for name, a in alike.items():
        if a.ndim == 0 or a.shape[-1] != k:
            raise ValueError(f"{name} must have shape (..., {k}), got {a.shape}")
    leads = {rows_name: r.shape[:-1]}
    leads.update({n: a.shape for n, a in values.items()})
    leads.update({n: a.shape[:-1] for n, a in alike.items()})
    try:
        lead = np.broadcast_shapes(*leads.values())
    except ValueError:
        shapes = ", ".join(f"{n} {s}" for n, s in leads.items())
        raise ValueError(f"the leading shapes do not broadcast: {shapes}") from None
    for name, a in values.items():
        out[name] = np.broadcast_to(a, lead)
    for name, a in alike.items():
        out[name] = np.broadcast_to(a, lead + (k,))
    return np.broadcast_to(r, lead + (k,)), out


class UnitWarning(UserWarning):
    """A value casing uses as given but that is plausible only in another
    unit: an angle beyond 90° read as radians (degrees given?), a length of
    more than ``MM_SUSPECT`` metres (millimetres given?), or a held value
    off a grid's axis. The number is never changed; filter the warning with
    ``warnings.filterwarnings("ignore", category=casing.UnitWarning)``."""

    __module__ = "casing"


#: Roll and pitch beyond this (rad) tilt the casing by 90° or more: in
#: radians such a value is rarely meant, in degrees it is a small tilt.
TILT_SUSPECT = float(np.pi / 2)
#: Yaw beyond this (rad) is more than a full turn.
TURN_SUSPECT = float(2 * np.pi)
#: Lengths beyond this (m) are far larger than any casing oscillator; in
#: millimetres they are an ordinary one.
MM_SUSPECT = 100.0

_POSE_COLUMNS = (
    ("z", None),
    ("roll", TILT_SUSPECT),
    ("pitch", TILT_SUSPECT),
    ("yaw", TURN_SUSPECT),
)


def _stacklevel() -> int:
    """The stack level of the first frame outside the casing package (the
    user's call), for ``warnings.warn``."""
    import sys

    frame = sys._getframe(1)
    level = 1
    while frame is not None and frame.f_globals.get("__name__", "").split(".")[0] == "casing":
        frame = frame.f_back  # type: ignore[assignment]
        level += 1
    return level


def _largest(a: NDArray[np.float64]) -> float | None:
    """The largest finite magnitude of ``a`` (None if none)."""
    if a.size == 0:
        return None
    with np.errstate(invalid="ignore"):
        m = np.abs(a)
        finite = m[np.isfinite(m)]
    return float(finite.max()) if finite.size else None


def warn_unit(message: str) -> None:
    """Warns ``message`` as a ``UnitWarning`` at the user's call."""
    import warnings

    warnings.warn(message, UnitWarning, stacklevel=_stacklevel())


def check_angle(name: str, values: NDArray[np.float64], limit: float = TILT_SUSPECT) -> None:
    """A ``UnitWarning`` when the magnitude of angle ``name`` exceeds ``limit`` (rad)."""
    big = _largest(values)
    if big is not None and big > limit:
        warn_unit(
            f"{name} reaches {big:.4g} rad ({np.rad2deg(big):.4g} degrees): angles are in "
            f"radians; were degrees given? (numpy.deg2rad converts)"
        )


def check_length(name: str, values: NDArray[np.float64]) -> None:
    """A ``UnitWarning`` when length ``name`` exceeds ``MM_SUSPECT`` metres."""
    big = _largest(values)
    if big is not None and big > MM_SUSPECT:
        warn_unit(
            f"{name} reaches {big:.4g} m: lengths are in metres; were millimetres given? "
            f"(divide by 1000)"
        )


def check_pose_units(name: str, poses: NDArray[np.float64]) -> None:
    """``UnitWarning`` for the columns of poses ``(..., 4)`` that look like
    millimetres (z) or degrees (the angles). Other shapes are left for the
    native layer to report."""
    if poses.ndim == 0 or poses.shape[-1] != 4 or poses.size == 0:
        return
    with np.errstate(invalid="ignore"):
        tilted = np.any(np.cos(poses[..., 1]) * np.cos(poses[..., 2]) <= 0)
    for k, (column, limit) in enumerate(_POSE_COLUMNS):
        if tilted and column in ("roll", "pitch"):
            continue  # the call is refused with its own message
        label = f"{name}[..., {k}] ({column})"
        if limit is None:
            check_length(label, poses[..., k])
        else:
            check_angle(label, poses[..., k], limit)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """The table of a machine file's TOML ``text``; a ``ValueError`` naming
    ``source`` where it is not valid TOML (also when nested too deeply, or an
    integer too long to read)."""
    try:
        return tomllib.loads(text)
    except RecursionError:
        raise ValueError(f"{source}: not valid TOML: nested too deeply") from None
    except ValueError as exc:  # TOMLDecodeError, or an integer too long to read
        raise ValueError(f"{source}: not valid TOML: {exc}") from None
