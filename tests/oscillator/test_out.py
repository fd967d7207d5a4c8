"""out=: caller-given arrays, written in place, for manipulability_grid, the
batch manipulability, inverse_kinematics and jacobians.

The values written must be those of the reference (checked here for the
volumes and isotropies written into garbage-filled buffers) and the same bits
as a grid with fresh arrays, for any subset of fields (the normalisation then
allocates what it needs and was not given); bad buffers are clear errors
naming ``out``.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import SMALL_GRID, coincident_actuators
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
            r"out\['trans.volume'\] must be a NumPy array",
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

POSES = np.random.default_rng(7).uniform(
    [0.6, -0.15, -0.15, -0.25], [1.0, 0.15, 0.15, 0.25], size=(6, 5, 4)
)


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
    with pytest.raises(ValueError, match="out: unknown field 'trans.index'"):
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


# ---------------------------------------------------------------- inverse kinematics


def test_inverse_kinematics_writes_the_references_into_out():
    lo, hi = GEO.l5.stroke
    for l5 in (None, 0.5 * (lo + hi), np.linspace(lo, hi, 5)):
        at = 0.5 * (lo + hi) if l5 is None else l5
        want = ref.inverse_kinematics_l5(
            GEO.base, GEO.platform, GEO.l5.anchor, GEO.l5.direction, POSES, at
        )
        out = np.full(POSES.shape, -1e300)
        got = casing.inverse_kinematics(GEO, POSES, l5, out=out)
        assert got is out
        np.testing.assert_allclose(out, want, rtol=1e-12)
        fresh = casing.inverse_kinematics(GEO, POSES, l5)
        assert np.array_equal(out.view(np.uint8), fresh.view(np.uint8))
    # the same array again, for other poses, threads 1 and 2
    for threads in (1, 2):
        again = casing.inverse_kinematics(GEO, POSES[::-1], out=out, threads=threads)
        assert again is out
        assert np.array_equal(out, casing.inverse_kinematics(GEO, POSES[::-1]))
    # one pose: out of shape (4,)
    one = np.empty(4)
    casing.inverse_kinematics(GEO, POSES[0, 0], out=one)
    assert np.array_equal(one, casing.inverse_kinematics(GEO, POSES[0, 0]))


def test_inverse_kinematics_bad_out_is_an_error_naming_out():
    ok = np.zeros(POSES.shape)
    read_only = np.zeros(POSES.shape)
    read_only.flags.writeable = False
    cases = [
        (np.zeros(POSES.shape, np.float32), ValueError, "out has dtype float32, expected float64"),
        (np.zeros((6, 4)), ValueError, r"out has shape \(6, 4\), expected \(6, 5, 4\)"),
        (np.zeros((6, 5, 8))[..., ::2], ValueError, "out must be C-contiguous"),
        (np.asfortranarray(ok), ValueError, "out must be C-contiguous"),
        (read_only, ValueError, "out is read-only"),
        (ok.tolist(), TypeError, "out must be a NumPy array, got list"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            casing.inverse_kinematics(GEO, POSES, out=out)  # type: ignore[arg-type]
    poses = POSES.copy()
    with pytest.raises(ValueError, match="out shares memory with poses"):
        casing.inverse_kinematics(GEO, poses, out=poses)
    # the poses' own errors come first, and keep their words
    with pytest.raises(ValueError, match="poses"):
        casing.inverse_kinematics(GEO, POSES[..., :3], out=ok)
    bad = POSES.copy()
    bad[2, 3, 1] = np.inf
    with pytest.raises(ValueError, match=r"poses\[2, 3, 1\]"):
        casing.inverse_kinematics(GEO, bad, out=ok)


def test_inverse_kinematics_binding_checks_out_itself():
    """The native layer does not trust its caller: the same checks again."""
    from casing import _casing

    geo = GEO.native()
    read_only = np.zeros(POSES.shape)
    read_only.flags.writeable = False
    poses = POSES.copy()
    cases = [
        ([0.0] * 4, TypeError, "out must be a NumPy array of dtype float64"),
        (np.zeros(POSES.shape, np.float32), TypeError, "dtype float64"),
        (np.zeros((6, 4)), ValueError, r"out has shape \(6, 4\), expected \(6, 5, 4\)"),
        (np.zeros((6, 5, 8))[..., ::2], ValueError, "out must be C-contiguous"),
        (read_only, ValueError, "out cannot be written"),
        (poses, ValueError, "out cannot be written"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            _casing.inverse_kinematics(geo, poses, None, None, out)
    assert np.array_equal(poses, POSES)


# ---------------------------------------------------------------- Jacobians


def jacobian_garbage(geo: casing.Geometry, lead: tuple[int, ...]) -> dict[str, np.ndarray]:
    """Arrays of every Jacobian field's shape and dtype, all values wrong."""
    one = casing.jacobians(geo, POSES[0, 0]).buffers()  # each field's own tail
    return {
        name: np.ones(lead + a.shape, bool) if a.dtype == bool else np.full(lead + a.shape, -1e300)
        for name, a in one.items()
    }


def test_jacobians_written_values_are_the_references():
    out = jacobian_garbage(GEO, (6, 5))
    assert sorted(out) == sorted(casing.JACOBIAN_FIELDS + casing.JACOBIAN5_FIELDS)
    j = casing.jacobians(GEO, POSES, out=out)
    for name, a in j.buffers().items():
        assert a is out[name], name
    want = ref.jacobians(GEO.base, GEO.platform, POSES)
    want5 = ref.jacobians_l5(
        GEO.base, GEO.platform, GEO.l5.anchor, GEO.l5.direction, POSES, GEO.l5.mid
    )
    assert not out["singular"].any()
    for name in ("J_b", "G", "J_omega", "J_v", "J_T", "J_R", "lengths", "rcond"):
        np.testing.assert_allclose(out[name], want[name], rtol=1e-9, atol=1e-12, err_msg=name)
    for name in casing.JACOBIAN5_FIELDS:
        np.testing.assert_allclose(out[name], want5[name], rtol=1e-9, atol=1e-12, err_msg=name)


@settings(max_examples=20, deadline=None)
@given(
    st.sampled_from(["with an l5", "without"]),
    st.sampled_from([None, "scalar", "per pose"]),
    st.sampled_from(["exact", "paper"]),
    st.sampled_from([1, 2]),
)
def test_jacobians_out_gives_the_bits_of_fresh_arrays(which, l5, constraint, threads):
    geo = GEO if which == "with an l5" else GEO.without_l5()
    at = {
        None: None,
        "scalar": float(np.mean(GEO.l5.stroke)),
        "per pose": np.linspace(*GEO.l5.stroke, 5),
    }[l5 if geo.l5 is not None else None]
    kw = {"l5": at, "constraint": constraint, "threads": threads}
    want = casing.jacobians(geo, POSES, **kw)
    got = casing.jacobians(geo, POSES, **kw, out=jacobian_garbage(geo, (6, 5)))
    assert sorted(got.buffers()) == sorted(want.buffers())
    for name, a in want.buffers().items():
        assert np.array_equal(a.view(np.uint8), got.buffers()[name].view(np.uint8)), name
    # a previous result is reused as it is, for other poses
    again = casing.jacobians(geo, POSES[::-1], **kw, out=got)
    fresh = casing.jacobians(geo, POSES[::-1], **kw).buffers()
    for name, a in again.buffers().items():
        assert a is got.buffers()[name]
        assert np.array_equal(a.view(np.uint8), fresh[name].view(np.uint8)), name


def test_jacobians_singular_poses_overwrite_garbage():
    # Singular poses (two actuators on one another): NaN Jacobians and the
    # flag, written over arrays that held numbers and the opposite flag.
    geo = coincident_actuators()
    poses = np.array([[0.8, 0.0, 0.0, 0.0], [0.9, 0.05, 0.02, 0.1]])
    want = casing.jacobians(geo, poses)
    assert want.singular.all() and np.isnan(want.J_v).all()
    out = jacobian_garbage(geo, (2,))
    out["singular"][:] = False
    got = casing.jacobians(geo, poses, out=out)
    for name, a in want.buffers().items():
        assert np.array_equal(a.view(np.uint8), got.buffers()[name].view(np.uint8)), name


def test_jacobians_bad_out_is_an_error_naming_out():
    def bad(**change: object) -> dict[str, object]:
        return {**jacobian_garbage(GEO, (6, 5)), **change}

    read_only = np.zeros((6, 5, 4, 4))
    read_only.flags.writeable = False
    missing = jacobian_garbage(GEO, (6, 5))
    del missing["J_R5"]
    shared = np.zeros((6, 5, 4, 4))
    cases = [
        ([np.zeros(3)], TypeError, "out must be a mapping of field name to array, or a Jacobians"),
        (missing, ValueError, r"missing \['J_R5'\]"),
        (bad(J_x=np.zeros(3)), ValueError, "out: unknown field 'J_x'"),
        (bad(J_v=np.zeros((6, 5, 4, 4), np.float32)), ValueError, "dtype float32"),
        (bad(singular=np.zeros((6, 5))), ValueError, r"out\['singular'\] has dtype float64"),
        (
            bad(J_v=np.zeros((6, 5, 4, 5))),
            ValueError,
            r"out\['J_v'\] has shape \(6, 5, 4, 5\), expected \(6, 5, 4, 4\)",
        ),
        (bad(J_v=np.zeros((6, 5, 4, 8))[..., ::2]), ValueError, r"out\['J_v'\] must be C-contig"),
        (bad(J_v=read_only), ValueError, r"out\['J_v'\] is read-only"),
        (bad(J_v=shared, J_omega=shared), ValueError, "share memory"),
        (bad(J_v=[[0.0]]), TypeError, r"out\['J_v'\] must be a NumPy array"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            casing.jacobians(GEO, POSES, out=out)  # type: ignore[arg-type]
    # the l5 Jacobians only where there is an l5
    with pytest.raises(ValueError, match=r"\['J_v5', 'J_T5', 'J_R5'\] only for a geometry"):
        casing.jacobians(GEO.without_l5(), POSES, out=jacobian_garbage(GEO, (6, 5)))
    with pytest.raises(TypeError, match="or a Jacobians, got Manipulability"):
        casing.jacobians(GEO, POSES, out=casing.manipulability(GEO, POSES))  # type: ignore[arg-type]
    # an out array that is the poses' own memory
    poses = np.zeros((6, 5, 4)) + POSES
    with pytest.raises(ValueError, match=r"out\['lengths'\] shares memory with poses"):
        casing.jacobians(GEO, poses, out=bad(lengths=poses))
    # the poses' own errors keep their words
    wrong = POSES.copy()
    wrong[2, 3, 1] = np.inf
    with pytest.raises(ValueError, match=r"poses\[2, 3, 1\]"):
        casing.jacobians(GEO, wrong, out=jacobian_garbage(GEO, (6, 5)))
    with pytest.raises(ValueError, match="poses"):
        casing.jacobians(GEO, POSES[..., :3], out=jacobian_garbage(GEO, (6, 5)))


def test_jacobians_binding_checks_out_itself():
    """The native layer does not trust its caller: the same checks again."""
    from casing import _casing

    def call(geo: casing.Geometry, out: dict[str, object], poses: np.ndarray = POSES) -> None:
        _casing.jacobians(geo.native(), poses, None, "exact", None, out)

    read_only = np.zeros((6, 5, 4, 4))
    read_only.flags.writeable = False
    missing = jacobian_garbage(GEO, (6, 5))
    del missing["rcond"]
    same = np.zeros((6, 5, 4, 4))
    poses = POSES.copy()
    cases = [
        (GEO, missing, ValueError, "out must hold every field of the Jacobians; missing 'rcond'"),
        (GEO.without_l5(), jacobian_garbage(GEO, (6, 5)), ValueError, "the geometry has no l5"),
        (GEO, {**missing, 3: np.zeros(3)}, TypeError, "out's keys must be field names"),
        (GEO, {**jacobian_garbage(GEO, (6, 5)), "J_v": read_only}, ValueError, "cannot be written"),
        (
            GEO,
            {**jacobian_garbage(GEO, (6, 5)), "J_v": same, "J_omega": same},
            ValueError,
            "cannot be written",
        ),
        (
            GEO,
            {**jacobian_garbage(GEO, (6, 5)), "G": np.zeros((6, 5, 4, 6))},
            ValueError,
            r"out\['G'\] has shape \(6, 5, 4, 6\), expected \(6, 5, 6, 4\)",
        ),
        (
            GEO,
            {**jacobian_garbage(GEO, (6, 5)), "singular": np.zeros((6, 5))},
            ValueError,
            r"out\['singular'\] must be a NumPy array of dtype bool",
        ),
    ]
    for geo, out, error, message in cases:
        with pytest.raises(error, match=message):
            call(geo, out)
    with pytest.raises(ValueError, match=r"out\['lengths'\] cannot be written"):
        call(GEO, {**jacobian_garbage(GEO, (6, 5)), "lengths": poses}, poses)
    assert np.array_equal(poses, POSES)
