"""out=: caller-given arrays, written in place, for manipulability_grid and
the batch manipulability (the kinematics' out= is in test_out_kinematics.py).

The values written must be those of the reference (checked here for the
volumes and isotropies written into garbage-filled buffers) and the same bits
as a grid with fresh arrays, for any subset of fields (the normalisation then
allocates what it needs and was not given); bad buffers are clear errors
naming ``out``.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import BATCH_POSES, SMALL_GRID
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import oscillator as ref

import casing

GEO = casing.Geometry.default()
SMALL = SMALL_GRID
SHAPE = (3, 5, 4, 7)


def garbage(shape: tuple[int, ...], name: str) -> np.ndarray:
    """An array of the field's shape and dtype whose values are all wrong."""
    tail = {"lengths": (4,)}.get(name, (3,) if name.endswith("singular_values") else ())
    if name in ("reachable", "singular"):
        return (
            np.ones(shape + tail, dtype=bool)
            if name == "singular"
            else np.zeros(shape + tail, dtype=bool)
        )
    return np.full(shape + tail, -1e300)


def assert_same_grid(got: casing.ManipulabilityGrid, want: casing.ManipulabilityGrid) -> None:
    g, w = got.buffers(), want.buffers()
    assert sorted(g) == sorted(w)
    for name, a in w.items():
        b = g[name]
        assert b.shape == a.shape and b.dtype == a.dtype, name
        # bitwise, NaN where NaN
        assert np.array_equal(a.view(np.uint8), b.view(np.uint8)), name
    for part in ("trans", "rot"):
        for r in ("volume_range", "isotropy_range"):
            assert getattr(getattr(got, part), r) == getattr(getattr(want, part), r)


def test_written_values_are_the_references_and_the_arrays_are_the_callers():
    out = {n: garbage(SHAPE, n) for n in casing.FIELDS}
    g = casing.manipulability_grid(GEO, **SMALL, out=out)
    for name, a in g.buffers().items():
        assert a is out[name], name
    want = ref.manipulability_grid(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, **SMALL)
    np.testing.assert_array_equal(out["reachable"], want["reachable"])
    np.testing.assert_array_equal(out["singular"], want["singular"])
    for part in ("trans", "rot"):
        sv = want[part]["singular_values"]
        s1 = sv[..., :1]
        assert np.all(np.abs(out[f"{part}.singular_values"] - sv) <= 1e-9 * s1)
        np.testing.assert_allclose(out[f"{part}.isotropy"], want[part]["isotropy"], atol=2e-9)
        np.testing.assert_allclose(out[f"{part}.volume"], want[part]["volume"], rtol=1e-8)
    assert_same_grid(g, casing.manipulability_grid(GEO, **SMALL))


FIELD_SETS = st.lists(st.sampled_from(casing.FIELDS), min_size=1, max_size=6, unique=True)


@settings(max_examples=30, deadline=None)
@given(
    FIELD_SETS,
    st.sampled_from(["reachable", "all"]),
    st.sampled_from([None, "axis", "best"]),
    st.sampled_from([1, 2]),
    st.sampled_from([1, 7, 4096]),
)
def test_out_gives_the_bits_of_fresh_arrays(fields, over, l5, threads, chunk):
    kw: dict[str, object] = {"normalize_over": over, "threads": threads, "chunk": chunk}
    shape: tuple[int, ...] = SHAPE
    if l5 == "axis":
        kw["l5"] = np.linspace(*GEO.l5.stroke, 3)
        shape = SHAPE + (3,)
    elif l5 == "best":
        kw["l5"] = "best"
        kw["samples"] = 5
    want = casing.manipulability_grid(GEO, **SMALL, fields=fields, **kw)
    out = {n: garbage(shape, n) for n in fields}
    got = casing.manipulability_grid(GEO, **SMALL, out=out, **kw)
    assert_same_grid(got, want)
    if l5 == "best":
        np.testing.assert_array_equal(got.best_l5, want.best_l5)


def test_a_previous_grid_is_reused_for_another_geometry():
    first = casing.manipulability_grid(GEO, **SMALL, fields=["trans.index", "rot.isotropy"])
    arrays = first.buffers()
    geo2 = casing.Geometry(
        base=GEO.base * 1.05, platform=GEO.platform, stroke=GEO.stroke, max_rate=GEO.max_rate
    )
    second = casing.manipulability_grid(geo2, **SMALL, out=first)
    for name, a in second.buffers().items():
        assert a is arrays[name]
    assert_same_grid(second, casing.manipulability_grid(geo2, **SMALL, fields=list(arrays)))


def test_only_temporaries_count_against_max_bytes():
    out = {n: garbage(SHAPE, n) for n in casing.FIELDS}
    casing.manipulability_grid(GEO, **SMALL, out=out, max_bytes=0)
    # the index alone needs volumes, isotropies and reachable flags meanwhile
    # 420 poses of 17 bytes: 8 volume + 8 isotropy + 1 reachable flag
    with pytest.raises(MemoryError, match=r"\(420 poses x 17 bytes\)"):
        casing.manipulability_grid(
            GEO, **SMALL, out={"trans.index": garbage(SHAPE, "trans.index")}, max_bytes=0
        )
    casing.manipulability_grid(
        GEO, **SMALL, out={"trans.index": garbage(SHAPE, "trans.index")}, max_bytes=17 * 420
    )


def _bad_outs() -> dict[str, tuple[object, type[Exception], str]]:
    f = np.zeros(SHAPE)
    base = np.zeros((2,) + SHAPE)
    read_only = np.zeros(SHAPE)
    read_only.flags.writeable = False
    return {
        "not a mapping": ([f], TypeError, "out must be a mapping"),
        "not an array": (
            {"trans.volume": f.tolist()},
            TypeError,
            r"^out\['trans.volume'\] must be a NumPy array, got list$",
        ),
        "unknown field": ({"trans.vol": f}, ValueError, "out: unknown field 'trans.vol'"),
        "wrong dtype": (
            {"trans.volume": f.astype(np.float32)},
            ValueError,
            r"out\['trans.volume'\] has dtype float32",
        ),
        "bool as float": (
            {"reachable": f},
            ValueError,
            r"out\['reachable'\] has dtype float64, expected bool",
        ),
        "wrong shape": (
            {"trans.volume": np.zeros((3, 5, 4, 6))},
            ValueError,
            r"out\['trans.volume'\] has shape \(3, 5, 4, 6\), expected \(3, 5, 4, 7\)",
        ),
        "missing tail": (
            {"lengths": f},
            ValueError,
            r"out\['lengths'\] has shape \(3, 5, 4, 7\), expected \(3, 5, 4, 7, 4\)",
        ),
        "fortran order": (
            {"trans.volume": np.asfortranarray(f)},
            ValueError,
            r"out\['trans.volume'\] must be C-contiguous",
        ),
        "strided": ({"trans.volume": np.zeros(SHAPE + (2,))[..., 0]}, ValueError, "C-contiguous"),
        "read-only": (
            {"trans.volume": read_only},
            ValueError,
            r"out\['trans.volume'\] is read-only",
        ),
        "overlap": (
            {
                "trans.volume": base[0],
                "rot.volume": base.reshape(-1)[1 : 1 + f.size].reshape(SHAPE),
            },
            ValueError,
            "share memory",
        ),
        "same array twice": ({"trans.volume": f, "rot.volume": f}, ValueError, "share memory"),
    }


@pytest.mark.parametrize("case", list(_bad_outs()))
def test_bad_buffers_are_errors_naming_out(case):
    out, exc, match = _bad_outs()[case]
    with pytest.raises(exc, match=match):
        casing.manipulability_grid(GEO, **SMALL, out=out)  # type: ignore[arg-type]


def test_out_and_fields_must_agree():
    out = {"trans.volume": np.zeros(SHAPE)}
    casing.manipulability_grid(GEO, **SMALL, out=out, fields=["trans.volume"])
    with pytest.raises(ValueError, match="out must hold exactly the fields computed"):
        casing.manipulability_grid(GEO, **SMALL, out=out, fields=["trans.volume", "rot.volume"])
    # fields that are not a sequence of names get the usual error
    with pytest.raises(TypeError, match="fields must be a sequence of field names, not a string"):
        casing.manipulability_grid(GEO, **SMALL, out=out, fields="trans.volume")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="fields must be a sequence of field names, got 5"):
        casing.manipulability_grid(GEO, **SMALL, out=out, fields=5)  # type: ignore[arg-type]


def test_the_native_checks_stand_on_their_own():
    # The binding is called directly by nothing but casing, but it must not
    # trust its caller: overlap and writeability are checked there too.
    from casing import _casing

    axes = casing.grid.workspace_axes(**SMALL)
    f = np.zeros(SHAPE)
    args = (GEO.native(), axes["z"], axes["roll"], axes["pitch"], axes["yaw"])
    kw = {"fields": ["trans.volume", "rot.volume"]}
    with pytest.raises(ValueError, match=r"out\['rot.volume'\] cannot be written"):
        _casing.manipulability_grid(*args, **kw, out={"trans.volume": f, "rot.volume": f})
    read_only = np.zeros(SHAPE)
    read_only.flags.writeable = False
    with pytest.raises(ValueError, match=r"cannot be written"):
        _casing.manipulability_grid(*args, fields=["trans.volume"], out={"trans.volume": read_only})
    with pytest.raises(ValueError, match="no buffer for the requested field 'rot.volume'"):
        _casing.manipulability_grid(*args, **kw, out={"trans.volume": f})
    with pytest.raises(ValueError, match=r"must be a NumPy array of dtype float64"):
        _casing.manipulability_grid(
            *args, fields=["trans.volume"], out={"trans.volume": f.astype(np.float32)}
        )


# ---------------------------------------------------------------- the batch measures

POSES = BATCH_POSES


def batch_garbage(lead: tuple[int, ...]) -> dict[str, np.ndarray]:
    return {n: garbage(lead, n) for n in casing.MEASURE_FIELDS}


def test_batch_written_values_are_the_references():
    out = batch_garbage((6, 5))
    m = casing.manipulability(GEO, POSES, out=out)
    for name, a in m.buffers().items():
        assert a is out[name], name
    want = ref.manipulability(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, POSES)
    np.testing.assert_array_equal(out["reachable"], want["reachable"])
    np.testing.assert_array_equal(out["singular"], want["singular"])
    np.testing.assert_allclose(out["lengths"], want["lengths"], rtol=1e-12)
    for part in ("trans", "rot"):
        sv = want[part]["singular_values"]
        assert np.all(np.abs(out[f"{part}.singular_values"] - sv) <= 1e-9 * sv[..., :1])
        np.testing.assert_allclose(out[f"{part}.volume"], want[part]["volume"], rtol=1e-8)


@settings(max_examples=20, deadline=None)
@given(
    st.sampled_from(["fixed-l5", "with-l5"]),
    st.sampled_from([None, "scalar", "per pose"]),
    st.sampled_from([1, 2]),
)
def test_batch_out_gives_the_bits_of_fresh_arrays(inputs, l5, threads):
    at = {
        None: None,
        "scalar": float(np.mean(GEO.l5.stroke)),
        "per pose": np.linspace(*GEO.l5.stroke, 5),
    }[l5]
    want = casing.manipulability(GEO, POSES, l5=at, inputs=inputs, threads=threads)
    got = casing.manipulability(
        GEO, POSES, l5=at, inputs=inputs, threads=threads, out=batch_garbage((6, 5))
    )
    for name, a in want.buffers().items():
        assert np.array_equal(a.view(np.uint8), got.buffers()[name].view(np.uint8)), name
    # a previous result is reused as it is
    again = casing.manipulability(GEO, POSES[::-1], l5=at, inputs=inputs, out=got)
    fresh = casing.manipulability(GEO, POSES[::-1], l5=at, inputs=inputs).buffers()
    for name, a in again.buffers().items():
        assert a is got.buffers()[name]
        assert np.array_equal(a.view(np.uint8), fresh[name].view(np.uint8)), name


def test_batch_bad_buffers_are_errors_naming_out():
    out = batch_garbage((6, 5))
    del out["rot.isotropy"]
    with pytest.raises(ValueError, match=r"missing \['rot.isotropy'\]"):
        casing.manipulability(GEO, POSES, out=out)
    with pytest.raises(
        ValueError, match=r"out\['lengths'\] has shape \(6, 5, 4\), expected \(5, 4\)"
    ):
        casing.manipulability(GEO, POSES[0], out=batch_garbage((6, 5)))
    fields = (
        "lengths, reachable, singular, trans.singular_values, trans.volume, trans.isotropy, "
        "rot.singular_values, rot.volume, rot.isotropy"
    )
    with pytest.raises(
        ValueError, match=f"^out: unknown field 'trans.index'; expected some of {fields}$"
    ):
        casing.manipulability(
            GEO, POSES, out={**batch_garbage((6, 5)), "trans.index": np.zeros((6, 5))}
        )
    grid = casing.manipulability_grid(GEO, **SMALL)
    with pytest.raises(TypeError, match="or a Manipulability, got ManipulabilityGrid"):
        casing.manipulability(GEO, POSES, out=grid)  # type: ignore[arg-type]
    # a bad pose is still reported as the pose's error
    bad = POSES.copy()
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match=r"poses\[1, 2, 0\]"):
        casing.manipulability(GEO, bad, out=batch_garbage((6, 5)))
