"""Checks of ``out=`` (NumPy's convention for caller-given output arrays).

``manipulability``, ``manipulability_grid``, ``jacobians``,
``forward_kinematics`` and ``best_l5`` take a mapping of field names to
arrays (names, types, dtypes, writeability and shared memory are checked
here; shapes and C order in the binding, which knows the shapes and checks
everything again); ``inverse_kinematics`` takes one array, checked whole
here and again in the binding. For a ``Mechanism`` the native kernel
returns new arrays: the same checks are made here (``check_shapes``, before
anything is computed where the shapes are known) and the results copied in
(``fill_out``), so that ``out=`` works the same for every machine (it saves
no memory there yet)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import DTypeLike, NDArray

#: The fields whose arrays are bool, unless a function says otherwise;
#: every other is float64.
FLAGS = ("reachable", "singular")


class Buffered(Protocol):
    """A result whose arrays ``out=`` can reuse."""

    def buffers(self) -> dict[str, NDArray[Any]]: ...


def out_arrays(
    out: object,
    names: Sequence[str],
    result: type[Buffered],
    dtypes: Mapping[str, DTypeLike] | None = None,
) -> dict[str, NDArray[Any]]:
    """The arrays of ``out=`` by field name, checked: ``out`` is a mapping of
    some of ``names`` to arrays, or a ``result`` (whose ``buffers()`` are
    used). Each array's dtype is ``dtypes[name]``, or without ``dtypes``
    bool for ``FLAGS`` and float64 for the rest."""
    if isinstance(out, result):
        out = out.buffers()
    if not isinstance(out, Mapping):
        raise TypeError(
            f"out must be a mapping of field name to array, or a {result.__name__}, "
            f"got {type(out).__name__}"
        )
    arrays: dict[str, NDArray[Any]] = {}
    for name, a in out.items():
        if not isinstance(name, str) or name not in names:
            raise ValueError(f"out: unknown field {name!r}; expected some of {', '.join(names)}")
        if not isinstance(a, np.ndarray):
            raise TypeError(f"out[{name!r}] must be a NumPy array, got {type(a).__name__}")
        if dtypes is not None:
            dtype = np.dtype(dtypes[name])
        else:
            dtype = np.dtype(np.bool_ if name in FLAGS else np.float64)
        if a.dtype != dtype:
            raise ValueError(f"out[{name!r}] has dtype {a.dtype}, expected {dtype}")
        if not a.flags.writeable:
            raise ValueError(f"out[{name!r}] is read-only")
        arrays[name] = a
    keys = list(arrays)
    for i, first in enumerate(keys):
        for second in keys[i + 1 :]:
            if np.may_share_memory(arrays[first], arrays[second]):
                raise ValueError(f"out[{first!r}] and out[{second!r}] share memory")
    return arrays


def every_field(arrays: Mapping[str, object], fields: Sequence[str], what: str) -> None:
    """Checks that ``arrays`` holds every one of ``fields`` (of ``what``,
    for the message)."""
    missing = [f for f in fields if f not in arrays]
    if missing:
        raise ValueError(f"out must hold every field of {what}; missing {missing}")


def apart_from_inputs(
    arrays: Mapping[str, NDArray[Any]], inputs: Mapping[str, NDArray[Any] | None]
) -> None:
    """Checks that no array of ``out=`` shares memory with an input."""
    for name, a in arrays.items():
        for arg, v in inputs.items():
            if v is not None and np.may_share_memory(a, v):
                raise ValueError(f"out[{name!r}] shares memory with {arg}")


def check_array_out(
    out: object, shape: tuple[int, ...], inputs: dict[str, NDArray[np.float64] | None]
) -> None:
    """Checks a single float64 ``out=`` array of ``shape`` against the
    (broadcast) ``inputs`` it must not overlap."""
    if not isinstance(out, np.ndarray):
        raise TypeError(f"out must be a NumPy array, got {type(out).__name__}")
    if out.dtype != np.float64:
        raise ValueError(f"out has dtype {out.dtype}, expected float64")
    if out.shape != shape:
        raise ValueError(f"out has shape {out.shape}, expected {shape}")
    if not out.flags.c_contiguous:
        raise ValueError("out must be C-contiguous")
    if not out.flags.writeable:
        raise ValueError("out is read-only")
    for name, a in inputs.items():
        if a is not None and np.may_share_memory(out, a):
            raise ValueError(f"out shares memory with {name}")


def check_shapes(arrays: Mapping[str, NDArray[Any]], shapes: Mapping[str, tuple[int, ...]]) -> None:
    """Checks that each array of ``out=`` has the shape ``shapes`` gives its
    field and is C-contiguous (the binding's messages)."""
    for name, a in arrays.items():
        want = tuple(shapes[name])
        if a.shape != want:
            raise ValueError(f"out[{name!r}] has shape {a.shape}, expected {want}")
        if not a.flags.c_contiguous:
            raise ValueError(f"out[{name!r}] must be C-contiguous")


def fill_out(arrays: Mapping[str, NDArray[Any]], results: dict[str, Any]) -> None:
    """Copies ``results[name]`` into ``arrays[name]`` for every array of
    ``out=`` (shapes checked first, nothing written on a mismatch) and puts
    the array in its place in ``results``."""
    check_shapes(arrays, {name: np.shape(results[name]) for name in arrays})
    for name, a in arrays.items():
        a[...] = results[name]
        results[name] = a


def checked_out(
    out: object,
    fields: Mapping[str, DTypeLike],
    result: type[Buffered],
    what: str,
    inputs: Mapping[str, NDArray[Any] | None],
    shapes: Mapping[str, tuple[int, ...]] | None,
) -> dict[str, NDArray[Any]]:
    """The arrays of ``out=`` for a call whose results are copied in
    (``fill_out``): every one of ``fields`` (of ``what``, for the message),
    of its dtype, writeable, apart from each other and from ``inputs``, and
    of ``shapes`` when they are known before the call."""
    arrays = out_arrays(out, list(fields), result, fields)
    every_field(arrays, list(fields), what)
    apart_from_inputs(arrays, inputs)
    if shapes is not None:
        check_shapes(arrays, shapes)
    return arrays
