"""Fuzz: every public function and class of the oscillator, with hostile input.

An accepted input gives results of the documented shapes; anything else is a
ValueError, TypeError or MemoryError (a broadcast view too large to copy);
every other outcome fails (see ``hostile.exercise``).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from hostile import (
    arrays,
    examples,
    exercise,
    fixed_arrays,
    hostile,
    lead_shape,
    mixed,
    python_values,
    toml_documents,
    weighted,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import geometries as valid_geometries

import casing

GEO = casing.Geometry.default()

z = st.floats(0.3, 1.5)
tilt = st.floats(-1.5, 1.5)
yaw = st.floats(-4.0, 4.0)
#: Values that make plausible poses in any column (angles within ±86°).
pose_values = st.one_of(z, tilt)

#: Poses: (..., 4) arrays of plausible and hostile values, or anything.
poses = hostile(4, pose_values)
geometries = weighted((5, st.just(GEO)), (1, python_values))


def option(*names: str) -> st.SearchStrategy[object]:
    """Mostly one of ``names``; else another option's name, a near miss or anything."""
    others = st.sampled_from(["exact", "paper", "trans", "rot", "reachable", "all", "Exact", ""])
    return weighted((6, st.sampled_from(names)), (1, others), (1, python_values))


constraints = option("exact", "paper")
parts = option("trans", "rot")
normalize_over = option("reachable", "all")
thread_counts = weighted((4, st.none()), (2, st.integers(-2, 4)), (1, python_values))


def kwargs_of(**strategies: st.SearchStrategy[object]) -> st.SearchStrategy[dict[str, object]]:
    """Keyword arguments, each left out half the time."""
    return st.fixed_dictionaries({}, optional=strategies)


@settings(max_examples=examples(300))
@given(geometries, poses, thread_counts)
def test_inverse_kinematics(geo, p, threads):
    out = exercise("inverse_kinematics", lambda: casing.inverse_kinematics(geo, p, threads=threads))
    if out is not None:
        assert out.shape == (*lead_shape(p, 4), 4) and out.dtype == np.float64


@st.composite
def lengths_out(draw: st.DrawFn) -> object:
    """Mostly a float64 array of 2 × 3 × 4 lengths (sometimes a view, of
    another dtype, read-only or shaped wrong), sometimes anything hostile."""
    good = np.zeros((2, 3, 4))
    read_only = np.zeros((2, 3, 4))
    read_only.flags.writeable = False
    return draw(
        weighted(
            (4, st.just(good)),
            (1, st.just(np.zeros((2, 3, 8))[..., ::2])),
            (1, st.just(good.astype(np.float32))),
            (1, st.just(read_only)),
            (1, st.just(good[:1])),
            (1, hostile(None)),
        )
    )


@settings(max_examples=examples(200))
@given(lengths_out(), thread_counts)
def test_inverse_kinematics_out(out, threads):
    p = np.tile([0.8, 0.01, -0.02, 0.1], (2, 3, 1))

    def run():
        return casing.inverse_kinematics(GEO, p, threads=threads, out=out)

    got = exercise("inverse_kinematics(out=)", run)
    if got is not None:
        assert got is out


@settings(max_examples=examples(300))
@given(geometries, poses, constraints, thread_counts)
def test_jacobians(geo, p, constraint, threads):
    jac = exercise("jacobians", lambda: casing.jacobians(geo, p, constraint, threads=threads))
    if jac is not None:
        lead = lead_shape(p, 4)
        assert jac.J_v.shape == (*lead, 4, 4) and jac.J_T.shape == (*lead, 3, 4)
        assert jac.singular.shape == lead and jac.singular.dtype == bool
        assert np.isnan(jac.J_v[jac.singular]).all()


@st.composite
def every_field_outs(draw: st.DrawFn, one: dict[str, np.ndarray]) -> object:
    """Mostly an array for every field of a result ``one`` (of one pose), for
    2 × 3 poses, each of them sometimes wrong (hostile, of the wrong shape or
    layout), a field sometimes missing or unknown; sometimes anything
    hostile."""
    out: dict[object, object] = {}
    for name, field in one.items():
        good = np.zeros((2, 3, *field.shape), dtype=field.dtype)
        if draw(st.integers(0, 30)) > 0:
            out[name] = draw(
                weighted(
                    (12, st.just(good)),
                    (1, hostile(None)),
                    (1, st.just(good[:1])),
                    (1, st.just(np.asfortranarray(good))),
                )
            )
    if draw(st.integers(0, 15)) == 0:
        out[draw(weighted((1, st.text(max_size=8)), (1, python_values)))] = np.zeros((2, 3))
    return draw(weighted((8, st.just(out)), (1, python_values)))


ONE_POSE = np.array([0.8, 0.01, -0.02, 0.1])


def exercise_out(label: str, run: Callable[[], Any], out: object) -> None:
    """``exercise(label, run)``; a result computed into a dict ``out`` holds
    the caller's arrays themselves."""
    got = exercise(label, run)
    if got is not None and out is not None:
        assert isinstance(out, dict)
        for name, a in got.buffers().items():
            assert a is out[name], name


@settings(max_examples=examples(200))
@given(every_field_outs(casing.jacobians(GEO, ONE_POSE).buffers()), thread_counts)
def test_jacobians_out(out, threads):
    p = np.tile(ONE_POSE, (2, 3, 1))

    def run():
        return casing.jacobians(GEO, p, threads=threads, out=out)

    exercise_out("jacobians(out=)", run, out)


@settings(max_examples=examples(200))
@given(
    every_field_outs(
        casing.forward_kinematics(GEO, casing.inverse_kinematics(GEO, ONE_POSE)).buffers()
    ),
    thread_counts,
)
def test_forward_kinematics_out(out, threads):
    lengths = np.tile(casing.inverse_kinematics(GEO, ONE_POSE), (2, 3, 1))

    def run():
        return casing.forward_kinematics(GEO, lengths, threads=threads, out=out)

    exercise_out("forward_kinematics(out=)", run, out)


@settings(max_examples=examples(100))
@given(every_field_outs(casing.best_l5(GEO, ONE_POSE).buffers()), thread_counts)
def test_best_l5_out(out, threads):
    p = np.tile(ONE_POSE, (2, 3, 1))

    def run():
        return casing.best_l5(GEO, p, samples=3, threads=threads, out=out)

    exercise_out("best_l5(out=)", run, out)


@settings(max_examples=examples(300))
@given(geometries, poses, constraints, thread_counts)
def test_manipulability(geo, p, constraint, threads):
    m = exercise(
        "manipulability", lambda: casing.manipulability(geo, p, constraint, threads=threads)
    )
    if m is not None:
        lead = lead_shape(p, 4)
        assert m.trans.singular_values.shape == (*lead, 3) and m.rot.volume.shape == lead
        assert m.reachable.shape == lead == m.singular.shape


@settings(max_examples=examples(200))
@given(geometries, fixed_arrays((4,), pose_values), parts, constraints)
def test_ellipsoid(geo, pose, part, constraint):
    e = exercise("ellipsoid", lambda: casing.ellipsoid(geo, pose, part, constraint))
    if e is not None:
        lead = lead_shape(pose, 4)  # one pose, or a batch
        assert e.centre.shape == e.semi_axes.shape == (*lead, 3)
        assert e.directions.shape == (*lead, 3, 3) and e.shape == lead


@settings(max_examples=examples(100))
@given(weighted((4, st.integers(-3, 40)), (1, python_values)))
def test_ellipsoid_surface(n):
    e = casing.ellipsoid(GEO, casing.NEUTRAL_POSE)
    pts = exercise("Ellipsoid.surface", lambda: e.surface(n))
    if pts is not None:
        assert len(pts) == 3 and pts[0].shape == (n, n)


@settings(max_examples=examples(200))
@given(hostile(None, tilt), hostile(None, tilt), hostile(None, yaw))
def test_rotation(r, p, y):
    out = exercise("rotation", lambda: casing.rotation(r, p, y))
    if out is not None:
        assert out.shape[-2:] == (3, 3)


def axes_values(plausible: st.SearchStrategy[float]) -> st.SearchStrategy[object]:
    small = st.lists(mixed(plausible), max_size=4)
    return weighted((1, st.none()), (1, plausible), (3, small), (1, arrays(None, plausible)))


field_lists = weighted(
    (1, st.none()),
    (3, st.lists(st.sampled_from(casing.FIELDS), max_size=4)),
    (
        1,
        st.lists(
            weighted((3, st.sampled_from(casing.FIELDS)), (1, st.text(max_size=6))), max_size=3
        ),
    ),
    (1, python_values),
)


def progress_callbacks() -> st.SearchStrategy[object]:
    def raises(done, total):
        raise ValueError("stop")

    return weighted(
        (3, st.none()), (1, st.just(lambda d, t: None)), (1, st.just(raises)), (1, python_values)
    )


grid_kwargs = kwargs_of(
    constraint=constraints,
    normalize_over=normalize_over,
    fields=field_lists,
    threads=thread_counts,
    chunk=weighted((3, st.integers(-1, 5)), (1, python_values)),
    max_bytes=weighted((2, st.just("available")), (2, st.integers(-1, 10**6)), (1, python_values)),
    progress=progress_callbacks(),
)


@settings(max_examples=examples(200))
@given(
    geometries,
    axes_values(z),
    axes_values(tilt),
    axes_values(tilt),
    axes_values(yaw),
    grid_kwargs,
)
def test_manipulability_grid(geo, zs, roll, pitch, yw, kwargs):
    def run():
        # Axes left None are the default workspace's (123,039 poses): keep
        # the example small by giving every axis.
        axes = {"z": 0.8 if zs is None else zs}
        for name, v in (("roll", roll), ("pitch", pitch), ("yaw", yw)):
            axes[name] = 0.0 if v is None else v
        return casing.manipulability_grid(geo, **axes, **kwargs)

    g = exercise("manipulability_grid", run)
    if g is not None:
        shape = g.shape
        for name in ("reachable", "singular"):
            v = getattr(g, name)
            assert v is None or v.shape == shape
        assert g.lengths is None or g.lengths.shape == (*shape, 4)
        for part in (g.trans, g.rot):
            assert part.index is None or part.index.shape == shape
        idx = tuple(0 for _ in shape)
        if all(shape):
            assert g.pose(idx).shape == (4,)


OUT_SHAPE = (2, 1, 2, 1)


@st.composite
def out_buffer(draw: st.DrawFn, name: str) -> object:
    """For field ``name`` of an ``OUT_SHAPE`` grid: mostly the right array
    (of its dtype, in any layout), sometimes anything hostile."""
    tail = (4,) if name == "lengths" else (3,) if name.endswith("singular_values") else ()
    dtype = np.bool_ if name in ("reachable", "singular") else np.float64
    good = np.zeros(OUT_SHAPE + tail, dtype=dtype)
    return draw(weighted((3, st.just(good)), (1, hostile(None)), (1, st.just(good[..., :1]))))


@st.composite
def out_mappings(draw: st.DrawFn) -> object:
    names = draw(
        st.lists(
            weighted((6, st.sampled_from(casing.FIELDS)), (1, st.text(max_size=8))),
            max_size=4,
            unique=True,
        )
    )
    out = {name: draw(out_buffer(name)) for name in names}
    if out and draw(st.booleans()):
        first = next(iter(out))
        # one buffer under two names (with a single name, the second is unknown)
        out[f"{first}x" if len(out) == 1 else list(out)[-1]] = out[first]
    return draw(weighted((6, st.just(out)), (1, python_values)))


@settings(max_examples=examples(200))
@given(out_mappings(), weighted((3, st.none()), (1, field_lists)))
def test_manipulability_grid_out(out, fields):
    def run():
        return casing.manipulability_grid(
            GEO, z=[0.7, 0.8], roll=0.0, pitch=[0.0, 0.1], yaw=0.0, fields=fields, out=out
        )

    g = exercise("manipulability_grid(out=)", run)
    if g is not None and out is not None:
        assert isinstance(out, dict)
        for name, a in g.buffers().items():
            assert a is out[name], name


@settings(max_examples=examples(200))
@given(field_lists, normalize_over)
def test_grid_bytes_per_pose(fields, over):
    n = exercise("grid_bytes_per_pose", lambda: casing.grid_bytes_per_pose(fields, over))
    if n is not None:
        assert isinstance(n, int) and 0 <= n <= casing.grid_bytes_per_pose()


@settings(max_examples=examples(30))
@given(weighted((4, st.tuples(*[st.integers(-3, 3)] * 4)), (1, python_values)))
def test_grid_pose(index):
    g = casing.manipulability_grid(
        GEO, z=[0.7, 0.8], roll=0.0, pitch=0.0, yaw=[0.0, 0.1], fields=[]
    )
    # pose() indexes the axes: an index outside them is an IndexError, as in NumPy.
    exercise(
        "ManipulabilityGrid.pose",
        lambda: g.pose(index),
        allowed=(ValueError, TypeError, IndexError),
    )


coordinate = st.floats(-2.0, 2.0)


FIELD_VALUES = {
    "base": fixed_arrays((4, 3), coordinate),
    "platform": fixed_arrays((4, 3), coordinate),
    "stroke": fixed_arrays((4, 2), st.floats(0.0, 2.0)),
    "max_rate": fixed_arrays((4,), st.floats(0.01, 1.0)),
}


@st.composite
def geometry_arrays(draw: st.DrawFn) -> dict[str, object]:
    """A valid geometry's arrays with some fields hostile (or all, or none)."""
    arrays = draw(valid_geometries()).arrays()
    out: dict[str, object] = dict(zip(FIELD_VALUES, arrays, strict=True))
    for name in draw(st.lists(st.sampled_from(list(FIELD_VALUES)), max_size=4, unique=True)):
        out[name] = draw(FIELD_VALUES[name])
    return out


@settings(max_examples=examples(300))
@given(geometry_arrays())
def test_geometry(fields):
    geo = exercise("Geometry", lambda: casing.Geometry(**fields))
    if geo is not None:
        assert geo.base.shape == (4, 3) and not geo.base.flags.writeable
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", casing.UnitWarning)  # warned once already
            assert casing.Geometry.from_toml(geo.to_toml()) == geo


# ------------------------------------------------------------------ TOML


@settings(max_examples=examples(500))
@given(toml_documents())
def test_geometry_from_toml(text):
    geo = exercise("Geometry.from_toml", lambda: casing.Geometry.from_toml(text))
    if geo is not None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", casing.UnitWarning)  # warned once already
            assert casing.Geometry.from_toml(geo.to_toml()) == geo


@settings(max_examples=examples(50))
@given(weighted((1, python_values), (1, st.text(max_size=30))))
def test_geometry_from_toml_and_file_argument_types(value):
    exercise("Geometry.from_toml", lambda: casing.Geometry.from_toml(value))
    # A path that does not exist (or is no path) is an OSError or a TypeError.
    exercise(
        "Geometry.from_file",
        lambda: casing.Geometry.from_file(value),
        allowed=(ValueError, TypeError, OSError),
    )


# ------------------------------------------------------------------ l5 and forward kinematics

#: The default geometry has an l5; its stroke is about [0, 0.4] m.
l5_values = weighted((3, st.none()), (3, hostile(None, st.floats(-0.1, 0.5))), (1, python_values))
lengths = hostile(4, st.floats(0.3, 1.5))
objectives = option("margin", "trans.isotropy", "rot.isotropy", "trans.volume", "rot.volume")
counts = weighted((3, st.none()), (2, st.integers(-2, 60)), (1, python_values))


@settings(max_examples=examples(200))
@given(geometries, poses, l5_values, thread_counts)
def test_inverse_kinematics_with_l5(geo, p, l5, threads):
    out = exercise(
        "inverse_kinematics(l5=)",
        lambda: casing.inverse_kinematics(geo, p, l5=l5, threads=threads),
    )
    if out is not None:
        assert out.shape[-1:] == (4,) and out.dtype == np.float64


@settings(max_examples=examples(200))
@given(
    geometries,
    lengths,
    l5_values,
    weighted((3, st.none()), (2, poses)),
    weighted((3, st.just(1e-12)), (1, st.floats()), (1, python_values)),
    counts,
    thread_counts,
)
def test_forward_kinematics(geo, length, l5, initial, tol, max_iter, threads):
    def run():
        kw = {} if max_iter is None else {"max_iter": max_iter}
        return casing.forward_kinematics(
            geo, length, l5=l5, initial=initial, tol=tol, threads=threads, **kw
        )

    fk = exercise("forward_kinematics", run)
    if fk is not None:
        lead = fk.converged.shape
        assert fk.poses.shape == (*lead, 4) and fk.residual.shape == lead
        assert np.isnan(fk.poses[~fk.converged]).all()


@settings(max_examples=examples(150))
@given(geometries, poses, objectives, constraints, counts, thread_counts)
def test_best_l5(geo, p, objective, constraint, samples, threads):
    best = exercise(
        "best_l5",
        lambda: casing.best_l5(geo, p, objective, constraint, samples=samples, threads=threads),
    )
    if best is not None:
        lead = lead_shape(p, 4)
        assert best.l5.shape == best.objective.shape == best.reachable.shape == lead


# ------------------------------------------------------------------ design studies

from casing.design import Family, design_sweep  # noqa: E402

param_names = weighted(
    (
        4,
        st.lists(
            st.sampled_from(
                [
                    "E.x",
                    "E.z",
                    "b23.y",
                    "l3.stroke.max",
                    "l4.max_rate",
                    "l5.stroke.min",
                    "B2.x",
                    "l14",
                ]
            ),
            min_size=1,
            max_size=3,
            unique=True,
        ),
    ),
    (1, st.lists(st.text(max_size=8), max_size=2)),
    (1, python_values),
)
small_axis = weighted((3, st.just([0.8])), (1, axes_values(z)))


@settings(max_examples=examples(150), deadline=None)
@given(
    geometries,
    param_names,
    hostile(None, st.floats(-0.5, 2.0)),
    small_axis,
    kwargs_of(invalid=option("raise", "nan"), by_z=st.booleans(), threads=thread_counts),
)
def test_design_sweep(geo, params, values, zs, kwargs):
    family = exercise("Family", lambda: Family(geo, params))
    if family is None:
        return
    sweep = exercise(
        "design_sweep",
        lambda: design_sweep(family, values, z=zs, roll=0.0, pitch=[0.0, 0.1], yaw=0.0, **kwargs),
    )
    if sweep is not None:
        assert sweep.reductions.shape == (len(sweep.values), len(casing.REDUCTIONS))
        assert sweep.valid.shape == (len(sweep.values),)
        assert np.isnan(sweep.reductions[~sweep.valid]).all()
