"""out=: caller-given arrays, written in place, for inverse_kinematics,
jacobians, forward_kinematics and best_l5.

The values written into garbage-filled arrays must be the NumPy reference's
and the same bits as new arrays; a previous result is reused as it is; bad
arrays are clear errors naming ``out`` and the field, in Python and again in
the binding.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import BATCH_POSES, coincident_actuators
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import oscillator as ref

import casing

GEO = casing.Geometry.default()
POSES = BATCH_POSES


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal dtype, shape and bytes (NaN where NaN)."""
    return (
        a.dtype == b.dtype
        and a.shape == b.shape
        and np.array_equal(a.view(np.uint8), b.view(np.uint8))
    )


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
        # whole messages (^...$): the words are part of the contract
        (
            np.zeros(POSES.shape, np.float32),
            ValueError,
            "^out has dtype float32, expected float64$",
        ),
        (np.zeros((6, 4)), ValueError, r"^out has shape \(6, 4\), expected \(6, 5, 4\)$"),
        (np.zeros((6, 5, 8))[..., ::2], ValueError, "^out must be C-contiguous$"),
        (np.asfortranarray(ok), ValueError, "^out must be C-contiguous$"),
        (read_only, ValueError, "^out is read-only$"),
        (ok.tolist(), TypeError, "^out must be a NumPy array, got list$"),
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
        assert same_bits(a, got.buffers()[name]), name
    # a previous result is reused as it is, for other poses
    again = casing.jacobians(geo, POSES[::-1], **kw, out=got)
    fresh = casing.jacobians(geo, POSES[::-1], **kw).buffers()
    for name, a in again.buffers().items():
        assert a is got.buffers()[name]
        assert same_bits(a, fresh[name]), name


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
        assert same_bits(a, got.buffers()[name]), name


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


# ---------------------------------------------------------------- forward kinematics

L5S = np.random.default_rng(8).uniform(*GEO.l5.stroke, size=(6, 5))
LENGTHS = casing.inverse_kinematics(GEO, POSES, L5S)


def forward_garbage(lead: tuple[int, ...]) -> dict[str, np.ndarray]:
    """Arrays of every field's shape and dtype, all values wrong."""
    return {
        "poses": np.full(lead + (4,), -1e300),
        "converged": np.zeros(lead, bool),
        "iterations": np.full(lead, -7, np.int64),
        "residual": np.full(lead, -1.0),
        "within_stroke": np.zeros(lead, bool),
    }


def test_forward_kinematics_written_values_are_the_references():
    out = forward_garbage((6, 5))
    assert sorted(out) == sorted(casing.FK_FIELDS)
    f = casing.forward_kinematics(GEO, LENGTHS, L5S, out=out)
    for name, a in f.buffers().items():
        assert a is out[name], name
    bases = ref.bases_at(GEO.base, GEO.l5.anchor, GEO.l5.direction, L5S.reshape(-1))
    flat = LENGTHS.reshape(-1, 4)
    want, ok, _, _ = ref.forward_kinematics(bases, GEO.platform, flat, casing.NEUTRAL_POSE)
    assert ok.all() and out["converged"].all()
    np.testing.assert_allclose(out["poses"], want.reshape(6, 5, 4), rtol=0, atol=1e-14)
    np.testing.assert_allclose(out["poses"], POSES, rtol=0, atol=1e-14)
    assert (out["residual"] <= 1e-12).all() and (out["residual"] >= 0).all()
    assert (out["iterations"] >= 1).all()
    inside = np.all((LENGTHS >= GEO.stroke[:, 0]) & (LENGTHS <= GEO.stroke[:, 1]), axis=-1)
    np.testing.assert_array_equal(out["within_stroke"], inside)


@settings(max_examples=20, deadline=None)
@given(
    st.sampled_from([None, "per pose"]),
    st.sampled_from([None, "near"]),
    st.sampled_from([1, 2]),
    st.sampled_from([1, 3, 50]),
)
def test_forward_kinematics_out_gives_the_bits_of_fresh_arrays(l5, initial, threads, max_iter):
    at = None if l5 is None else L5S
    lengths = LENGTHS if l5 is not None else casing.inverse_kinematics(GEO, POSES)
    start = None if initial is None else POSES + 0.01
    kw = {"l5": at, "initial": start, "max_iter": max_iter, "threads": threads}
    want = casing.forward_kinematics(GEO, lengths, **kw)
    got = casing.forward_kinematics(GEO, lengths, **kw, out=forward_garbage((6, 5)))
    for name, a in want.buffers().items():
        assert same_bits(a, got.buffers()[name]), name
    # a previous result is reused as it is, for other lengths
    again = casing.forward_kinematics(GEO, lengths[::-1], **kw, out=got)
    fresh = casing.forward_kinematics(GEO, lengths[::-1], **kw).buffers()
    for name, a in again.buffers().items():
        assert a is got.buffers()[name]
        assert same_bits(a, fresh[name]), name


def test_forward_kinematics_fills_slices_of_a_record():
    # Lengths streamed in batches, solved into slices of arrays for the whole
    # record, are the record solved at once.
    record = LENGTHS.reshape(-1, 4)
    whole = casing.forward_kinematics(GEO, record, L5S.reshape(-1))
    out = forward_garbage((30,))
    for first in range(0, 30, 7):
        part = slice(first, first + 7)
        casing.forward_kinematics(
            GEO, record[part], L5S.reshape(-1)[part], out={k: a[part] for k, a in out.items()}
        )
    for name, a in whole.buffers().items():
        assert same_bits(a, out[name]), name


def test_forward_kinematics_unsolved_poses_overwrite_garbage():
    # Lengths no pose has, and lengths too far for one step: NaN, not
    # converged, written over arrays that held numbers and the opposite flags.
    lengths = np.array([[0.5, 5.0, 5.0, 0.5], [2.0, 2.0, 2.0, 2.0]])
    want = casing.forward_kinematics(GEO, lengths, max_iter=1)
    assert not want.converged.any() and np.isnan(want.poses).all()
    out = forward_garbage((2,))
    out["converged"][:] = True
    out["within_stroke"][:] = True
    got = casing.forward_kinematics(GEO, lengths, max_iter=1, out=out)
    for name, a in want.buffers().items():
        assert same_bits(a, got.buffers()[name]), name


def test_forward_kinematics_bad_out_is_an_error_naming_out():
    def bad(**change: object) -> dict[str, object]:
        return {**forward_garbage((6, 5)), **change}

    read_only = np.zeros((6, 5))
    read_only.flags.writeable = False
    missing = forward_garbage((6, 5))
    del missing["iterations"]
    cases = [
        ([np.zeros(3)], TypeError, "or a ForwardKinematics, got list"),
        (missing, ValueError, r"forward kinematics; missing \['iterations'\]"),
        (bad(steps=np.zeros((6, 5))), ValueError, "out: unknown field 'steps'"),
        (
            bad(iterations=np.zeros((6, 5))),
            ValueError,
            r"out\['iterations'\] has dtype float64, expected int64",
        ),
        (bad(converged=np.zeros((6, 5))), ValueError, "dtype float64, expected bool"),
        (bad(residual=read_only), ValueError, r"out\['residual'\] is read-only"),
        (bad(poses=np.zeros((6, 5))), ValueError, r"out\['poses'\] has shape \(6, 5\)"),
        (bad(residual=np.zeros((6, 10))[:, ::2]), ValueError, "C-contiguous"),
        (bad(residual=[0.0]), TypeError, r"out\['residual'\] must be a NumPy array"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            casing.forward_kinematics(GEO, LENGTHS, L5S, out=out)  # type: ignore[arg-type]
    shared = np.zeros((6, 5))
    with pytest.raises(ValueError, match="share memory"):
        casing.forward_kinematics(
            GEO, LENGTHS, out=bad(residual=shared, converged=shared.view(bool)[:, :5])
        )
    lengths = LENGTHS.copy()
    with pytest.raises(ValueError, match=r"out\['poses'\] shares memory with lengths"):
        casing.forward_kinematics(GEO, lengths, out=bad(poses=lengths))
    # the lengths' own errors keep their words
    wrong = LENGTHS.copy()
    wrong[1, 2, 3] = np.nan
    with pytest.raises(ValueError, match=r"lengths\[1, 2, 3\]"):
        casing.forward_kinematics(GEO, wrong, out=forward_garbage((6, 5)))


def test_forward_kinematics_binding_checks_out_itself():
    """The native layer does not trust its caller: the same checks again."""
    from casing import _casing

    lengths = LENGTHS.copy()

    def call(out: dict[object, object]) -> None:
        _casing.forward_kinematics(GEO.native(), lengths, None, None, 1e-12, None, None, out)

    missing = forward_garbage((6, 5))
    del missing["residual"]
    cases = [
        (missing, ValueError, "forward kinematics; missing 'residual'"),
        ({**forward_garbage((6, 5)), "x": 1}, ValueError, "out: unknown field 'x'"),
        ({**forward_garbage((6, 5)), 3: 1}, TypeError, "out's keys must be field names"),
        (
            {**forward_garbage((6, 5)), "iterations": np.zeros((6, 5))},
            ValueError,
            r"out\['iterations'\] must be a NumPy array of dtype int64",
        ),
        (
            {**forward_garbage((6, 5)), "poses": np.zeros((5, 6, 4))},
            ValueError,
            r"out\['poses'\] has shape \(5, 6, 4\), expected \(6, 5, 4\)",
        ),
        ({**forward_garbage((6, 5)), "poses": lengths}, ValueError, "cannot be written"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            call(out)
    assert np.array_equal(lengths, LENGTHS)


# ---------------------------------------------------------------- the best l5


def best_garbage(lead: tuple[int, ...]) -> dict[str, np.ndarray]:
    """Arrays of every field's shape and dtype, all values wrong."""
    return {
        "l5": np.full(lead, -1e300),
        "objective": np.full(lead, -1e300),
        "reachable": np.zeros(lead, bool),
    }


def test_best_l5_written_values_are_the_references():
    poses = POSES.copy()
    poses[0, 0] = [1.3, 0.0, 0.0, 0.0]  # too high for any l5
    out = best_garbage((6, 5))
    assert sorted(out) == sorted(casing.BEST_L5_FIELDS)
    b = casing.best_l5(GEO, poses, out=out)
    for name, a in b.buffers().items():
        assert a is out[name], name
    ok = out["reachable"]
    assert not ok[0, 0] and ok.sum() > 20
    assert np.isnan(out["l5"][~ok]).all() and np.isnan(out["objective"][~ok]).all()
    # the margin written is the reference's margin at the l5 written
    lengths = ref.inverse_kinematics_l5(
        GEO.base, GEO.platform, GEO.l5.anchor, GEO.l5.direction, poses[ok], out["l5"][ok]
    )
    want = ref.margin(GEO.stroke, GEO.l5.stroke, lengths, out["l5"][ok])
    np.testing.assert_allclose(out["objective"][ok], want, rtol=0, atol=1e-12)


@settings(max_examples=10, deadline=None)
@given(
    st.sampled_from(casing.redundancy.OBJECTIVES),
    st.sampled_from([1, 2]),
    st.sampled_from([None, 5]),
)
def test_best_l5_out_gives_the_bits_of_fresh_arrays(objective, threads, samples):
    kw = {"threads": threads, "samples": samples}
    want = casing.best_l5(GEO, POSES, objective, **kw)
    got = casing.best_l5(GEO, POSES, objective, **kw, out=best_garbage((6, 5)))
    for name, a in want.buffers().items():
        assert same_bits(a, got.buffers()[name]), name
    # a previous result is reused as it is, for other poses
    again = casing.best_l5(GEO, POSES[::-1], objective, **kw, out=got)
    fresh = casing.best_l5(GEO, POSES[::-1], objective, **kw).buffers()
    for name, a in again.buffers().items():
        assert a is got.buffers()[name]
        assert same_bits(a, fresh[name]), name


def test_best_l5_bad_out_is_an_error_naming_out():
    def bad(**change: object) -> dict[str, object]:
        return {**best_garbage((6, 5)), **change}

    read_only = np.zeros((6, 5))
    read_only.flags.writeable = False
    missing = best_garbage((6, 5))
    del missing["objective"]
    shared = np.zeros((6, 5))
    cases = [
        ((), TypeError, "or a BestL5, got tuple"),
        (missing, ValueError, r"best l5; missing \['objective'\]"),
        (bad(margin=np.zeros((6, 5))), ValueError, "out: unknown field 'margin'"),
        (bad(reachable=np.zeros((6, 5))), ValueError, "dtype float64, expected bool"),
        (bad(l5=read_only), ValueError, r"out\['l5'\] is read-only"),
        (bad(l5=np.zeros((5, 6))), ValueError, r"out\['l5'\] has shape \(5, 6\)"),
        (bad(l5=np.zeros((6, 10))[:, ::2]), ValueError, "C-contiguous"),
        (bad(l5=shared, objective=shared), ValueError, "share memory"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            casing.best_l5(GEO, POSES, out=out)  # type: ignore[arg-type]
    poses = POSES.copy()
    with pytest.raises(ValueError, match=r"out\['l5'\] shares memory with poses"):
        casing.best_l5(GEO, poses, out=bad(l5=poses[..., 0]))
    # the poses' and the geometry's own errors keep their words
    wrong = POSES.copy()
    wrong[4, 1, 2] = np.nan
    with pytest.raises(ValueError, match=r"poses\[4, 1, 2\]"):
        casing.best_l5(GEO, wrong, out=best_garbage((6, 5)))
    with pytest.raises(ValueError, match="l5"):
        casing.best_l5(GEO.without_l5(), POSES, out=best_garbage((6, 5)))


def test_best_l5_binding_checks_out_itself():
    """The native layer does not trust its caller: the same checks again."""
    from casing import _casing

    poses = POSES.copy()

    def call(out: dict[object, object]) -> None:
        _casing.best_l5(GEO.native(), poses, "margin", "exact", None, None, out)

    missing = best_garbage((6, 5))
    del missing["reachable"]
    cases = [
        (missing, ValueError, "best l5; missing 'reachable'"),
        ({**best_garbage((6, 5)), "x": 1}, ValueError, "out: unknown field 'x'"),
        (
            {**best_garbage((6, 5)), "reachable": np.zeros((6, 5))},
            ValueError,
            r"out\['reachable'\] must be a NumPy array of dtype bool",
        ),
        (
            {**best_garbage((6, 5)), "l5": np.zeros(30)},
            ValueError,
            r"out\['l5'\] has shape \(30,\), expected \(6, 5\)",
        ),
        ({**best_garbage((6, 5)), "l5": poses[..., 0]}, ValueError, "cannot be written"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            call(out)
    assert np.array_equal(poses, POSES)
