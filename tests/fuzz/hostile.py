"""Hostile inputs for the fuzz suite, and the record of what each call did.

Strategies draw what a hostile or careless caller passes: arrays of every
dtype (complex, strings, objects, datetimes included), shapes with the right
or a wrong last axis, NaN, infinities, huge and tiny magnitudes, broadcast
views (some of 10^11 rows), read-only, reversed, strided and Fortran-ordered
arrays, ragged nested lists, and plain Python values of every kind.

:func:`exercise` runs one call and records its outcome ("ok" or the
exception's type) under the entry point's name; an exception outside the
documented ones fails the test. ``conftest.py`` prints the counts at the end
of the run.
"""

from __future__ import annotations

import warnings
from collections import Counter, defaultdict
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import casing

T = TypeVar("T")

#: entry point -> outcome -> count, over the whole run.
OUTCOMES: defaultdict[str, Counter[str]] = defaultdict(Counter)

#: The documented exceptions of the public functions.
DOCUMENTED = (ValueError, TypeError, MemoryError)


def examples(ci: int) -> int:
    """Examples for a fuzz test: ``ci`` under the "ci" profile, scaled by the
    loaded profile's ``max_examples`` / 100 (``fuzz-long``: 50 times as many)."""
    return max(1, ci * settings.default.max_examples // 100)


def exercise(
    entry: str,
    fn: Callable[[], T],
    allowed: tuple[type[BaseException], ...] = DOCUMENTED,
    label: Callable[[T], str] = lambda result: "ok",
) -> T | None:
    """Calls ``fn()``; records the outcome under ``entry``.

    Returns the result, or None when ``fn`` raised one of ``allowed``. Any
    other exception (a PanicException, OverflowError, RecursionError,
    AttributeError, IndexError, ...) fails the test. Warnings are recorded,
    not raised. A result is recorded as ``label(result)``.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = fn()
        except KeyboardInterrupt:
            raise
        except allowed as exc:
            OUTCOMES[entry][type(exc).__name__] += 1
            return None
        except BaseException as exc:
            OUTCOMES[entry][type(exc).__name__] += 1
            raise AssertionError(f"{entry} raised {type(exc).__name__}: {exc}") from exc
    OUTCOMES[entry][label(result)] += 1
    for w in caught:
        OUTCOMES[entry][f"warned {w.category.__name__}"] += 1
    return result


# ------------------------------------------------------------------ numbers

#: Any float64, NaN and infinities included.
any_float = st.floats(allow_nan=True, allow_infinity=True)

#: Magnitudes at the edges of float64: subnormals, huge, signed zeros.
edge_float = st.sampled_from(
    [0.0, -0.0, 5e-324, -5e-324, 1e-300, 1e-12, 1e12, 1e300, -1e300, 1.7976931348623157e308]
)


def weighted(*choices: tuple[int, st.SearchStrategy[T]]) -> st.SearchStrategy[T]:
    """One of the strategies, each drawn about in proportion to its weight.

    (``st.one_of`` flattens nested ``one_of``s into one list of branches, so
    a branch that is itself a ``one_of`` of ten would count ten times.)
    """
    branches = [s for weight, s in choices for _ in range(weight)]
    return st.sampled_from(branches).flatmap(lambda s: s)


def mixed(plausible: st.SearchStrategy[float]) -> st.SearchStrategy[float]:
    """Mostly ``plausible`` values (so that calls get past validation), some
    of any value or at the edges of float64."""
    return weighted((3, plausible), (1, any_float), (1, edge_float))


#: Python values of every kind, for any argument.
python_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.sampled_from([2**63, 2**64, -(2**64), 2**128, 10**400, -(10**400)]),
    any_float,
    st.complex_numbers(),
    st.text(max_size=8),
    st.binary(max_size=8),
    st.sampled_from([object(), print, {"a": 1}, {1, 2}, (), [], [[]], Ellipsis, range(3)]),
)

# ------------------------------------------------------------------ arrays

NUMERIC = [
    np.float64,
    np.float32,
    np.float16,
    np.longdouble,
    np.int8,
    np.int64,
    np.uint8,
    np.uint64,
    np.bool_,
]
NON_NUMERIC = [np.complex128, np.dtype("U3"), np.dtype("S3"), np.dtype("M8[s]"), np.dtype("m8[s]")]


def shapes(k: int | None) -> st.SearchStrategy[tuple[int, ...]]:
    """Shapes ``(..., k)`` with up to 3 leading axes of up to 4, mostly with
    the last axis ``k`` (any last axis if ``k`` is None, or 1 time in 5)."""
    lead = st.lists(st.integers(0, 4), max_size=3).map(tuple)
    last = st.integers(0, 7) if k is None else weighted((4, st.just(k)), (1, st.integers(0, 7)))
    shaped = st.tuples(lead, last).map(lambda t: (*t[0], t[1]))
    return weighted((9, shaped), (1, st.just(())))  # or a scalar


def _layout(draw: st.DrawFn, a: np.ndarray) -> Any:
    """``a`` as one of the layouts a caller may hand over."""
    kind = draw(
        st.sampled_from(
            [
                *["plain"] * 8,
                "fortran",
                "reversed",
                "strided",
                "readonly",
                "broadcast",
                "huge broadcast",
                "list",
                "ragged",
                "masked",
            ]
        )
    )
    if kind == "fortran":
        return np.asfortranarray(a)
    if kind == "reversed" and a.ndim:
        return a[::-1]
    if kind == "strided" and a.ndim:
        wide = np.repeat(a, 2, axis=-1)
        return wide[..., ::2]
    if kind == "readonly":
        a = a.copy()
        a.setflags(write=False)
        return a
    if kind == "broadcast" and a.ndim:
        return np.broadcast_to(a, (3, *a.shape))
    if kind == "huge broadcast" and a.ndim and a.size:
        # 10^11 rows: TBs to copy, nothing to store.
        return np.broadcast_to(a.reshape(-1, a.shape[-1])[:1], (10**11, a.shape[-1]))
    if kind == "list" and a.dtype.kind in "biuf":
        return a.tolist()
    if kind == "ragged" and a.ndim:
        rows = a.reshape(-1, a.shape[-1]).tolist() if a.size else []
        return [*rows, [1.0]]
    if kind == "masked" and a.dtype.kind in "biuf":
        return np.ma.masked_invalid(a) if a.dtype.kind == "f" else np.ma.masked_array(a)
    return a


@st.composite
def arrays(draw: st.DrawFn, k: int | None, plausible: st.SearchStrategy[float] = any_float) -> Any:
    """An array-like of shape ``(..., k)`` (mostly), of any dtype and layout."""
    dtype = draw(
        weighted(
            (6, st.just(np.dtype(np.float64))),
            (3, st.sampled_from(NUMERIC)),
            (1, st.sampled_from(NON_NUMERIC)),
        )
    )
    shape = draw(shapes(k))
    if np.dtype(dtype) == np.float64:
        a = draw(hnp.arrays(np.float64, shape, elements=mixed(plausible)))
    elif np.dtype(dtype).kind == "f":
        a = draw(hnp.arrays(np.float64, shape, elements=mixed(plausible)))
        with np.errstate(over="ignore"):
            a = a.astype(dtype)
    else:
        a = draw(hnp.arrays(dtype, shape))
    return _layout(draw, a)


def hostile(
    k: int | None, plausible: st.SearchStrategy[float] = any_float
) -> st.SearchStrategy[Any]:
    """Mostly arrays of shape ``(..., k)``, some plain Python values."""
    return weighted((6, arrays(k, plausible)), (1, python_values))


def fixed_arrays(
    shape: tuple[int, ...], plausible: st.SearchStrategy[float]
) -> st.SearchStrategy[Any]:
    """Arrays of ``shape`` with mostly plausible values, or anything hostile."""
    exact = hnp.arrays(np.float64, shape, elements=mixed(plausible))
    return weighted((3, exact), (1, hostile(shape[-1] if shape else None, plausible)))


# ------------------------------------------------------------------ sizes of results


def lead_shape(value: Any, k: int) -> tuple[int, ...]:
    """The leading shape of an accepted ``(..., k)`` input."""
    return np.shape(np.asarray(value))[:-1]


# ------------------------------------------------------------------ geometry files (TOML)


def toml_value(depth: int = 2) -> st.SearchStrategy[str]:
    """A TOML value as text: numbers (huge ones too), strings, booleans,
    dates, arrays and inline tables, nested."""
    scalars = st.one_of(
        st.integers().map(str),
        st.sampled_from(["9" * 400, "-" + "9" * 30, "0x7f", "1_000", "inf", "nan", "-inf"]),
        st.floats(allow_nan=False, allow_infinity=False).map(repr),
        st.booleans().map(lambda b: "true" if b else "false"),
        st.text("ab\\\"'é\n\t", max_size=6).map(
            lambda s: '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
        ),
        st.just("1979-05-27T07:32:00Z"),
    )
    if depth == 0:
        return scalars
    inner = toml_value(depth - 1)
    return st.one_of(
        scalars,
        st.lists(inner, max_size=4).map(lambda v: "[" + ", ".join(v) + "]"),
        st.dictionaries(st.sampled_from(["a", "b", "base"]), inner, max_size=2).map(
            lambda d: "{" + ", ".join(f"{k} = {v}" for k, v in d.items()) + "}"
        ),
    )


TOML_VALUE = toml_value()
keys = st.sampled_from(["name", "base", "platform", "stroke", "max_rate", "colour"])


@st.composite
def toml_documents(draw: st.DrawFn) -> str:
    """Geometry files: mutations of a valid one, made-up [[actuator]]
    tables, and garbage."""
    kind = draw(st.sampled_from(["mutated", "mutated", "tables", "garbage", "deep"]))
    text = casing.Geometry.default().to_toml()
    if kind == "mutated":
        for _ in range(draw(st.integers(1, 3))):
            lines = text.splitlines()
            i = draw(st.integers(0, len(lines) - 1))
            key = draw(keys)
            lines[i] = draw(
                st.sampled_from([f"{key} = {draw(TOML_VALUE)}", "", "[[actuator]]", "[x]"])
            )
            text = "\n".join(lines)
        return text
    if kind == "tables":
        out = []
        for _ in range(draw(st.integers(0, 5))):
            out.append("[[actuator]]")
            for key in draw(st.lists(keys, max_size=5, unique=True)):
                out.append(f"{key} = {draw(TOML_VALUE)}")
        return "\n".join(out)
    if kind == "deep":
        n = draw(st.integers(10, 4000))
        return "x = " + "[" * n + "]" * n
    return draw(st.text(max_size=60))
