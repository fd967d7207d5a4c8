"""Input coercion shared by the public functions: real dtype, float64."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def as_real(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float64 array, or an error that names ``name``.

    Integer, boolean and float32 input is converted; strides and read-only
    flags are kept (the native layer reads any layout). Complex, string and
    object input raises ``TypeError``; ragged sequences raise ``ValueError``.
    """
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


def check_option(name: str, value: object, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``, else a ``ValueError`` naming ``name``."""
    if not isinstance(value, str) or value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise ValueError(f"{name} must be one of {choices}, got {value!r}")
    return value


def check_threads(threads: int | None) -> int | None:
    """A positive thread count or ``None`` (all cores)."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None, got {threads!r}")
    return int(threads)
