"""``MechanismGrid.summary()``: a general mechanism's grid reduced in memory
to a ``GridSummary``, against a NumPy computation of each reduction over the
grid's full fields (tests/reference/design.py, and the capability reductions
written out here), for a hexapod and a 3-RPS; the same numbers as
``design_sweep`` of the one design and as separate grids per z; its errors
and repr."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference import design as dref

import casing
from casing.design import Family, design_sweep
from casing.mechanism import MechanismGrid

DEG = np.pi / 180
PUSH, PULL = 2.0e5, 1.2e5
#: 2 · 1 · 3 · 2 · 2 · 2 = 48 poses, some outside the strokes.
HEX_AXES = {
    "x": [-0.05, 0.1],
    "y": 0.0,
    "z": [0.9, 1.1, 1.3],
    "roll": [-0.1, 0.15],
    "pitch": [0.0, 0.1],
    "yaw": [-0.2, 0.3],
}
#: 4 · 5 · 3 = 60 poses, some outside the strokes.
TRI_AXES = {"z": [0.5, 0.8, 1.1, 1.4], "roll": np.linspace(-0.5, 0.5, 5), "pitch": [-0.3, 0, 0.4]}
#: Capability data: an axis where the joint limits bind (some poses infeasible).
CAP_AXES = {
    "x": [0.0, 0.1],
    "y": 0.0,
    "z": [1.0, 1.2],
    "roll": [-0.1, 0.1],
    "pitch": 0.05,
    "yaw": [0, 0.2],
}


def hexapod(**extra) -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.5), max_rate=[0.1, 0.11, 0.12, 0.1, 0.09, 0.1], **extra
    )


def loaded_hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * DEG,
        15 * DEG,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        max_force=(PUSH, PULL),
        stiffness=1.5e8,
        joint_limits=(0.7, 0.75),
        leg_diameter=0.08,
    )


def tripod() -> casing.Mechanism:
    return casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=[0.1, 0.12, 0.09])


def grid_parts(g: MechanismGrid) -> dict[str, dict[str, np.ndarray]]:
    return {
        name: {
            f: getattr(getattr(g, name), f)
            for f in ("singular_values", "volume", "isotropy", "index")
        }
        for name in ("trans", "rot")
    }


def normalised_index(g: MechanismGrid, part: str) -> np.ndarray:
    """M = Π·Ω recomputed from the volume and isotropy, min-max over the
    reachable, non-singular poses (``normalize_over="reachable"``)."""
    p = getattr(g, part)
    ok = g.reachable & ~g.singular
    out = np.ones(g.shape)
    for x in (p.volume, p.isotropy):
        lo, hi = x[ok].min(), x[ok].max()
        out = out * (np.ones_like(x) if hi == lo else (x - lo) / (hi - lo))
    return np.where(g.reachable, out, np.nan)


def assert_reductions(got: casing.GridSummary, want: dict[str, float], rtol: float = 1e-12) -> None:
    for name in casing.REDUCTIONS:
        if np.isnan(want[name]):
            assert np.isnan(got[name]), name
        else:
            np.testing.assert_allclose(got[name], want[name], rtol=rtol, atol=0, err_msg=name)


@pytest.mark.parametrize(
    ("make", "axes"), [(hexapod, HEX_AXES), (tripod, TRI_AXES)], ids=["stewart", "rps3"]
)
def test_the_summary_is_the_numpy_reduction_of_the_grids_fields(make, axes):
    g = casing.manipulability_grid(make(), **axes)
    s = g.summary()
    assert isinstance(s, casing.GridSummary)
    assert list(s.reductions) == list(casing.REDUCTIONS) == list(dref.NAMES)
    assert 0 < g.reachable.mean() < 1  # the stroke binds somewhere: a real test
    assert s.poses == g.reachable.size == int(np.prod([np.size(a) for a in axes.values()]))
    assert s.reachable_count == int(g.reachable.sum())
    assert s.reachable_singular_count == int((g.reachable & g.singular).sum())
    assert s.by_z is None
    want = dref.reductions(g.reachable, g.singular, grid_parts(g))
    assert s["reachable_fraction"] == want["reachable_fraction"]
    assert_reductions(s, want)
    # the grid's own index is the normalisation over the reachable poses
    for part in ("trans", "rot"):
        m = normalised_index(g, part)
        np.testing.assert_allclose(getattr(g, part).index, m, rtol=1e-12, atol=1e-15)
        ok = g.reachable & ~g.singular
        np.testing.assert_allclose(s[f"{part}.mean_index"], m[ok].mean(), rtol=1e-12)
    # the same bits on one thread or two
    one = g.summary(threads=1)
    assert [one[n] for n in casing.REDUCTIONS] == [
        g.summary(threads=2)[n] for n in casing.REDUCTIONS
    ]


def test_a_reachable_singular_pose_counts_zero_and_empty_sets_give_nan():
    g = casing.manipulability_grid(hexapod(), **HEX_AXES)
    reach = np.flatnonzero(g.reachable.ravel())
    singular = g.singular.copy()
    singular.ravel()[reach[:3]] = True  # three reachable poses made singular, their fields NaN

    def nan_at(a: np.ndarray) -> np.ndarray:
        out = a.copy()
        out.reshape(-1, *a.shape[len(g.shape) :])[reach[:3]] = np.nan
        return out

    parts = {
        name: dataclasses.replace(
            getattr(g, name),
            **{
                f: nan_at(getattr(getattr(g, name), f))
                for f in ("singular_values", "volume", "isotropy", "index")
            },
        )
        for name in ("trans", "rot")
    }
    h = dataclasses.replace(g, singular=singular, **parts)
    s = h.summary()
    assert s.reachable_singular_count == 3
    want = dref.reductions(h.reachable, h.singular, grid_parts(h))
    assert_reductions(s, want)
    iso = np.where(singular, 0.0, g.trans.isotropy)[g.reachable]
    assert s["trans.gci"] == pytest.approx(iso.mean(), rel=1e-12)
    assert s["trans.worst_isotropy"] == 0.0
    # nothing reachable: the fraction 0, every other reduction NaN
    none = dataclasses.replace(g, reachable=np.zeros_like(g.reachable)).summary()
    assert none["reachable_fraction"] == 0.0 and none.reachable_count == 0
    assert all(np.isnan(none[n]) for n in casing.REDUCTIONS if n != "reachable_fraction")


def capability_reference(g: MechanismGrid) -> dict[str, float]:
    """Feasible fraction and the smallest of each capability field over the
    feasible poses (the reachable ones without ``feasible``), NaN counted 0."""
    cap = g.capability
    assert cap is not None
    ok = cap.get("feasible", g.reachable)
    out = {}
    if "feasible" in cap:
        out["feasible_fraction"] = float(np.count_nonzero(ok)) / ok.size
    for name, field in (
        ("min_torque", "torque"),
        ("min_push", "push"),
        ("min_pull", "pull"),
        ("trans.min_stiffness", "trans_stiffness"),
        ("rot.min_stiffness", "rot_stiffness"),
    ):
        if field in cap:
            out[name] = float(np.nan_to_num(cap[field][ok], nan=0.0).min())
    return out


def test_the_capability_reductions_over_the_feasible_poses():
    m = loaded_hexapod()
    g = casing.manipulability_grid(m, fields=list(casing.CAPABILITY_FIELDS), **CAP_AXES)
    assert g.capability is not None
    feasible = g.capability["feasible"]
    assert 0 < feasible.sum() < g.reachable.sum()  # the limits bind: F is not W
    s = g.summary()
    want = capability_reference(g)
    assert set(s.reductions) == set(casing.REDUCTIONS) | set(casing.CAPABILITY_REDUCTIONS)
    for name, value in want.items():
        assert s[name] == pytest.approx(value, rel=1e-14), name
    assert s["min_torque"] > 0 and s["feasible_fraction"] == feasible.mean()
    # the measures' reductions are those of the grid without the fields
    plain = casing.manipulability_grid(m, **CAP_AXES).summary()
    assert [s[n] for n in casing.REDUCTIONS] == [plain[n] for n in casing.REDUCTIONS]
    # and the capability ones those of casing.capability_summary
    cs = casing.capability_summary(m, **CAP_AXES)
    assert {n: s[n] for n in casing.CAPABILITY_REDUCTIONS} == cs
    # only the fields computed: push without limits, over the reachable poses
    some = casing.manipulability_grid(m, fields=["push", "rot_stiffness"], **CAP_AXES)
    t = some.summary()
    assert set(t.reductions) - set(casing.REDUCTIONS) == {"min_push", "rot.min_stiffness"}
    ref = capability_reference(some)
    assert t["min_push"] == ref["min_push"] and t["rot.min_stiffness"] == ref["rot.min_stiffness"]
    assert t["min_push"] < s["min_push"]  # the reachable poses include infeasible, weaker ones


def test_the_summary_is_the_design_sweep_of_the_one_design():
    m = loaded_hexapod()
    f = Family(m, ["base_gap"])
    sweep = design_sweep(f, [f.base_values], capability=True, by_z=True, **CAP_AXES)
    g = casing.manipulability_grid(
        f.geometry(f.base_values), fields=list(casing.CAPABILITY_FIELDS), **CAP_AXES
    )
    s = g.summary(by_z=True)
    assert s.by_z is not None and sweep.by_z is not None
    for k, name in enumerate(casing.REDUCTIONS):
        if name.endswith("mean_index"):  # a sweep has no per-design scale without ranges
            assert np.isnan(sweep.reductions[0, k]) and np.isfinite(s[name])
            continue
        assert sweep.reductions[0, k] == s[name], name
        np.testing.assert_array_equal(sweep.by_z[0, :, k], s.by_z[:, k], err_msg=name)
    assert sweep.capability is not None
    for k, name in enumerate(casing.CAPABILITY_REDUCTIONS):
        assert sweep.capability[0, k] == s[name], name
    # on fixed ranges equal to the grid's own scale, the sweep's mean index is the summary's
    ok = g.reachable & ~g.singular
    ranges = tuple(
        (p.volume[ok].min(), p.volume[ok].max(), p.isotropy[ok].min(), p.isotropy[ok].max())
        for p in (g.trans, g.rot)
    )
    fixed = design_sweep(f, [f.base_values], ranges=ranges, **CAP_AXES)
    for part in ("trans", "rot"):
        np.testing.assert_allclose(
            fixed[f"{part}.mean_index"][0], s[f"{part}.mean_index"], rtol=1e-12
        )


@pytest.mark.parametrize(
    ("make", "axes"), [(hexapod, HEX_AXES), (tripod, TRI_AXES)], ids=["stewart", "rps3"]
)
def test_by_z_is_the_summary_of_each_z_slice(make, axes):
    m = make()
    g = casing.manipulability_grid(m, **axes)
    s = g.summary(by_z=True)
    assert s.by_z is not None and s.by_z.shape == (len(axes["z"]), len(casing.REDUCTIONS))
    whole = g.summary()
    assert whole.by_z is None  # by_z adds the rows, the totals the same bits
    np.testing.assert_array_equal(
        [s[n] for n in casing.REDUCTIONS], [whole[n] for n in casing.REDUCTIONS]
    )
    k = list(g.axes).index("z")
    for iz, z in enumerate(axes["z"]):
        one = casing.manipulability_grid(m, **{**axes, "z": z})
        alone, row = one.summary(), one.summary(by_z=True).by_z
        assert row is not None
        # the slice's own index is on the slice's scale; the rest is the slice's grid
        # (the same bits as its own by_z row; its totals to rounding, as the oscillator's)
        want = dref.reductions(
            np.take(g.reachable, iz, k),
            np.take(g.singular, iz, k),
            {
                name: {f: np.take(a, iz, k) for f, a in d.items()}
                for name, d in grid_parts(g).items()
            },
        )
        for c, name in enumerate(casing.REDUCTIONS):
            got = s.by_z[iz, c]
            if name.endswith("mean_index"):
                np.testing.assert_allclose(got, want[name], rtol=1e-12, err_msg=name)
                continue
            np.testing.assert_array_equal(got, row[0, c], err_msg=name)
            np.testing.assert_allclose(got, alone[name], rtol=1e-14, atol=0, err_msg=name)
            np.testing.assert_allclose(got, want[name], rtol=1e-12, atol=0, err_msg=name)
    assert np.isfinite(s.by_z).any(axis=1).all()


def test_bad_options_are_named():
    g = casing.manipulability_grid(hexapod(), **HEX_AXES)
    renamed = dataclasses.replace(g, axes={("h" if n == "z" else n): a for n, a in g.axes.items()})
    assert renamed.summary().by_z is None  # without by_z a grid needs no z
    with pytest.raises(ValueError, match=r"by_z: .*\(x, y, h, roll, pitch, yaw\) have no z"):
        renamed.summary(by_z=True)
    with pytest.raises(KeyError, match=r"unknown reduction 'gci'; expected one of"):
        g.summary()["gci"]
    with pytest.raises(ValueError, match="threads"):
        g.summary(threads=0)
    with pytest.raises(TypeError):
        g.summary(True)  # type: ignore[misc]  # keywords only
    for bad in ("yes", 1, None):
        with pytest.raises(TypeError, match="by_z must be True or False"):
            g.summary(by_z=bad)
    assert g.summary(by_z=np.bool_(True)).by_z is not None


def test_the_repr_names_the_counts_and_the_units():
    g = casing.manipulability_grid(loaded_hexapod(), fields=["push", "feasible"], **CAP_AXES)
    s = g.summary(by_z=True)
    text = repr(s)
    first = text.splitlines()[0]
    n, r = g.reachable.size, g.reachable.sum()
    assert first == f"<GridSummary of {n} poses ({r} reachable, 0 of them singular)>"
    assert "trans.min_sigma3" in text and " m/s" in text and " rad3/s3" in text
    assert "min_push" in text and "feasible_fraction" in text and "by_z" in text
    assert "min_torque" not in text  # not computed: not shown
    assert "GridSummary" in s._repr_html_()


def test_the_dask_reduction_of_the_dataset_is_the_same():
    pytest.importorskip("dask")
    pytest.importorskip("xarray")
    import casing.dask as cd

    grids = [
        casing.manipulability_grid(tripod(), **TRI_AXES),
        casing.manipulability_grid(
            loaded_hexapod(), fields=list(casing.CAPABILITY_FIELDS), **CAP_AXES
        ),
    ]
    for g in grids:
        s, d = g.summary(), cd.summary(g.to_xarray())
        assert set(s.reductions) == set(d.reductions)
        for name, value in s.reductions.items():
            np.testing.assert_array_equal(value, d[name], err_msg=name)
