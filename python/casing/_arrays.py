"""Input coercion shared by the public functions: real dtype, float64.

Named options, thread counts and grid field names are checked once, by the
native module, with one message each.
"""

from __future__ import annotations

import reprlib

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
