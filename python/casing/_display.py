"""Short reprs and Jupyter HTML for the result objects.

A result object is a frozen dataclass of arrays; its repr is one line of
title (class, leading shape, options) and one line per field: shape, dtype
and range (finite min and max, with the count of NaN) or, for flags, how
many are set. It never prints the arrays themselves, so a grid of a million
poses shows in a dozen lines. ``_repr_html_`` is the same as a table.
"""

from __future__ import annotations

import dataclasses
import html
from typing import Any

import numpy as np

#: 1-D float arrays of at most this many values are shown in full.
SMALL = 6


def _number(x: float) -> str:
    return f"{x:.4g}" if x != 0 else "0"


def describe_array(a: np.ndarray[Any, Any]) -> str:
    """``shape dtype`` and the range, for one array (never its values)."""
    head = f"{a.shape} {a.dtype}"
    if a.size == 0:
        return f"{head} (empty)"
    if a.dtype.kind == "b":
        n = int(np.count_nonzero(a))
        return f"{head} {n} of {a.size} set ({100.0 * n / a.size:.3g}%)"
    if a.dtype.kind in "iu":
        return f"{head} [{int(a.min())}, {int(a.max())}]"
    if a.dtype.kind != "f":
        return head
    finite = np.isfinite(a)
    nf = int(np.count_nonzero(finite))
    if nf == 0:
        return f"{head} all non-finite"
    vals = a[finite]
    out = f"{head} [{_number(float(vals.min()))}, {_number(float(vals.max()))}]"
    nan = a.size - nf
    return out + (f" ({nan} non-finite)" if nan else "")


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        if value.ndim == 0:
            return repr(value.item())
        if value.ndim == 1 and value.size <= SMALL and value.dtype.kind == "f":
            return "[" + ", ".join(_number(float(x)) for x in value) + "]"
        return describe_array(value)
    if isinstance(value, float):
        return _number(value)
    if isinstance(value, tuple) and all(isinstance(x, float) for x in value):
        return "(" + ", ".join(_number(x) for x in value) + ")"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def rows(obj: object, prefix: str = "") -> list[tuple[str, str]]:
    """``(name, description)`` per field of a dataclass, nested ones flattened
    as ``part.field``; fields that are None are left out."""
    out: list[tuple[str, str]] = []
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        if not f.repr:
            continue
        value = getattr(obj, f.name)
        if value is None:
            continue
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            if getattr(value, "_repr_nested", False):
                out += rows(value, f"{name}.")
                continue
            title = getattr(value, "_repr_title", None)
            out.append((name, title() if callable(title) else value.__class__.__name__))
            continue
        out.append((name, _describe(value)))
    return out


def text(title: str, lines: list[tuple[str, str]]) -> str:
    """The repr: the title, then one aligned line per row."""
    if not lines:
        return f"<{title}>"
    width = max(len(n) for n, _ in lines)
    body = "\n".join(f"  {n.ljust(width)}  {d}" for n, d in lines)
    return f"<{title}>\n{body}"


def table(title: str, lines: list[tuple[str, str]]) -> str:
    """The same as an HTML table, for Jupyter."""
    cells = "".join(
        f"<tr><td style='text-align:left'><code>{html.escape(n)}</code></td>"
        f"<td style='text-align:left'>{html.escape(d)}</td></tr>"
        for n, d in lines
    )
    return f"<div><strong>{html.escape(title)}</strong><table>{cells}</table></div>"


class ShortRepr:
    """Mixin for the result dataclasses: a short repr and ``_repr_html_``.

    A class may override ``_repr_title`` (the first line) and set
    ``_repr_nested = True`` to have its fields shown inside its parent's.
    """

    _repr_nested = False

    def _repr_title(self) -> str:
        shape = self._repr_shape()
        if shape is None:
            return type(self).__name__
        return type(self).__name__ + (" (one pose)" if shape == () else f" over {shape}")

    def _repr_shape(self) -> tuple[int, ...] | None:
        """The leading shape: that of the first flag array (None if none)."""
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray) and value.dtype.kind == "b":
                return tuple(value.shape)
        return None

    def _repr_rows(self) -> list[tuple[str, str]]:
        return rows(self)

    def __repr__(self) -> str:
        return text(self._repr_title(), self._repr_rows())

    def _repr_html_(self) -> str:
        return table(self._repr_title(), self._repr_rows())


def number(x: float) -> str:
    """``x`` to four significant digits (``nan`` as is)."""
    return _number(x)


def link_table(title: str, header: list[str], body: list[list[str]]) -> str:
    """An HTML table with a header row and one row per entry, for Jupyter."""

    def cells(tag: str, values: list[str]) -> str:
        return "".join(f"<{tag} style='text-align:right'>{html.escape(v)}</{tag}>" for v in values)

    rows_html = f"<tr>{cells('th', header)}</tr>" + "".join(
        f"<tr>{cells('td', r)}</tr>" for r in body
    )
    return f"<div><strong>{html.escape(title)}</strong><table>{rows_html}</table></div>"


def describe_values(value: np.ndarray[Any, Any]) -> str:
    """A small 1-D array in full, a larger one by its range."""
    return _describe(value)
