"""The manipulability grid: reference, normalisation, invariances, errors."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest
from helpers import SMALL_GRID, call, coincident_actuators, well_conditioned
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference import oscillator as ref
from strategies import geometries

import casing

GEO = casing.Geometry.default()
SMALL = SMALL_GRID
PART_FIELDS = ("singular_values", "volume", "isotropy", "volume_norm", "isotropy_norm", "index")


def grid_poses(axes):
    return ref.grid_poses(axes["z"], axes["roll"], axes["pitch"], axes["yaw"])


@settings(max_examples=40)
@given(
    geometries(),
    st.sampled_from(["exact", "paper"]),
    st.sampled_from(["reachable", "all"]),
)
def test_grid_matches_reference(geo, constraint, over):
    # Compare only where the reference is well conditioned (see test_measures);
    # the normalised values depend on min and max over the whole grid, so the
    # whole grid must qualify.
    assume(well_conditioned(geo, grid_poses(SMALL), constraint))
    g = casing.manipulability_grid(geo, **SMALL, constraint=constraint, normalize_over=over)
    want = ref.manipulability_grid(
        geo.base,
        geo.platform,
        geo.stroke,
        geo.max_rate,
        **SMALL,
        constraint=constraint,
        normalize_over=over,
    )
    np.testing.assert_array_equal(g.reachable, want["reachable"])
    np.testing.assert_array_equal(g.singular, want["singular"])
    for part in ("trans", "rot"):
        gp, wp = getattr(g, part), want[part]
        s1 = wp["singular_values"][..., :1]
        assert np.all(np.abs(gp.singular_values - wp["singular_values"]) <= 1e-9 * s1)
        np.testing.assert_allclose(gp.isotropy, wp["isotropy"], rtol=0, atol=2e-9)
        # Normalised values: errors of 1e-9-ish in the inputs, divided by the
        # spread max - min of the grid.
        for key, src in (("volume_norm", "volume"), ("isotropy_norm", "isotropy")):
            got = getattr(gp, key)
            np.testing.assert_array_equal(np.isnan(got), np.isnan(wp[key]), err_msg=key)
            ok = np.isfinite(wp[key])
            if not ok.any():
                continue
            v = wp[src][ok]
            spread = v.max() - v.min()
            if spread == 0:
                np.testing.assert_array_equal(got[ok], 1.0)
                continue
            # each value and the min and max carry a relative error of at most
            # 3e-9 σ1/σ3 (volume) or an absolute 2e-9 (isotropy): bound the
            # error of (x - min) / (max - min) by three times that over the spread
            if src == "volume":
                sv = wp["singular_values"][ok]
                err = 3 * (3e-9 * np.max(sv[:, 0] / sv[:, 2])) * np.max(np.abs(v))
            else:
                err = 3 * 2e-9
            assert np.all(np.abs(got[ok] - wp[key][ok]) <= err / spread), key


def test_normalisation_properties():
    g = casing.manipulability_grid(GEO, **SMALL)
    for part in (g.trans, g.rot):
        for key in ("volume_norm", "isotropy_norm", "index"):
            v = getattr(part, key)
            fin = v[np.isfinite(v)]
            assert fin.size and np.all((0 <= fin) & (fin <= 1)), key
        # min -> 0 and max -> 1 over the normalisation set
        assert np.nanmin(part.volume_norm) == 0.0 and np.nanmax(part.volume_norm) == 1.0
        assert np.nanmin(part.isotropy_norm) == 0.0 and np.nanmax(part.isotropy_norm) == 1.0
        # NaN exactly outside the normalisation set (reachable, non-singular)
        inside = g.reachable & ~g.singular
        np.testing.assert_array_equal(np.isfinite(part.volume_norm), inside)
        np.testing.assert_array_equal(np.isfinite(part.index), inside)
        # the range is taken over reachable poses only
        lo, hi = part.volume_range
        assert lo == part.volume[inside].min() and hi == part.volume[inside].max()
        np.testing.assert_array_equal(part.index, part.volume_norm * part.isotropy_norm)


def test_unreachable_poses_exist_and_change_the_normalisation():
    g_r = casing.manipulability_grid(GEO, **SMALL, normalize_over="reachable")
    g_a = casing.manipulability_grid(GEO, **SMALL, normalize_over="all")
    assert 0 < g_r.reachable.mean() < 1
    assert np.isfinite(g_a.trans.index).all()
    lo, hi = g_a.trans.volume_range
    assert lo == np.nanmin(g_a.trans.volume) and hi == np.nanmax(g_a.trans.volume)
    assert g_a.trans.volume_range != g_r.trans.volume_range


def test_constant_measure_normalises_to_one():
    # A single pose: max == min, so every normalised value is 1.
    g = casing.manipulability_grid(GEO, z=0.8, roll=0.0, pitch=0.0, yaw=0.0)
    assert g.shape == (1, 1, 1, 1)
    for part in (g.trans, g.rot):
        assert part.volume_norm.item() == 1.0 and part.index.item() == 1.0


def test_no_reachable_pose_gives_nan_and_no_range():
    g = casing.manipulability_grid(GEO, z=[2.5, 2.6], roll=0.0, pitch=0.0, yaw=0.0)
    assert not g.reachable.any()
    assert np.isnan(g.trans.index).all() and g.trans.volume_range is None
    assert np.isfinite(g.trans.volume).all()


def test_grid_equals_manipulability_on_the_same_poses():
    axes = {**SMALL, "yaw": np.linspace(-0.3, 0.3, 13)}
    for constraint in ("exact", "paper"):
        g = casing.manipulability_grid(GEO, **axes, constraint=constraint)
        m = casing.manipulability(GEO, grid_poses(axes), constraint)
        np.testing.assert_array_equal(g.lengths, m.lengths)
        np.testing.assert_array_equal(g.reachable, m.reachable)
        np.testing.assert_array_equal(g.singular, m.singular)
        for part in ("trans", "rot"):
            for key in ("singular_values", "volume", "isotropy"):
                np.testing.assert_array_equal(
                    getattr(getattr(g, part), key), getattr(getattr(m, part), key)
                )


def all_arrays(g):
    out = {"lengths": g.lengths, "reachable": g.reachable, "singular": g.singular}
    for part in ("trans", "rot"):
        for key in PART_FIELDS:
            out[f"{part}.{key}"] = getattr(getattr(g, part), key)
    return out


def test_results_do_not_depend_on_threads_or_chunks():
    axes = {**SMALL, "yaw": np.linspace(-0.26, 0.26, 37)}
    base = all_arrays(casing.manipulability_grid(GEO, **axes, threads=1, chunk=4096))
    for threads, chunk in ((2, 1), (2, 7), (1, 13), (2, 100), (3, 64)):
        other = all_arrays(casing.manipulability_grid(GEO, **axes, threads=threads, chunk=chunk))
        for key, v in base.items():
            np.testing.assert_array_equal(other[key], v, err_msg=f"{key} {threads} {chunk}")


def test_singular_grid_is_nan_never_inf():
    g = casing.manipulability_grid(coincident_actuators(), **SMALL)
    assert g.singular.all()
    for key, v in all_arrays(g).items():
        if v.dtype == np.float64 and key != "lengths":
            assert np.isnan(v).all() and not np.isinf(v).any(), key
    assert g.trans.volume_range is None


def test_fields_select_outputs():
    g = casing.manipulability_grid(GEO, **SMALL, fields=["trans.index", "singular"])
    assert g.trans.index is not None and g.singular is not None
    assert g.trans.volume is None and g.rot.index is None and g.lengths is None
    full = casing.manipulability_grid(GEO, **SMALL)
    np.testing.assert_array_equal(g.trans.index, full.trans.index)
    assert casing.grid_bytes_per_pose() == 162
    assert casing.grid_bytes_per_pose(["trans.volume"]) == 8
    assert casing.grid_bytes_per_pose(["trans.index"], "all") == 24


def test_memory_limit_is_checked_before_allocating():
    # 10^12 poses: refused at once, nothing allocated.
    axis = np.linspace(-0.1, 0.1, 1000)
    with pytest.raises(MemoryError, match=r"the grid needs [0-9.]+ GB"):
        casing.manipulability_grid(GEO, z=axis + 0.8, roll=axis, pitch=axis, yaw=[0.0])
    with pytest.raises(MemoryError, match="limit of 100 bytes"):
        casing.manipulability_grid(GEO, **SMALL, max_bytes=100)
    casing.manipulability_grid(GEO, **SMALL, max_bytes=None)


def test_progress_reports_and_can_stop():
    calls = []
    casing.manipulability_grid(GEO, **SMALL, progress=lambda d, t: calls.append((d, t)))
    n = 3 * 5 * 4 * 7
    assert calls == [(n, n)]

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop

    with pytest.raises(Stop):
        casing.manipulability_grid(GEO, **SMALL, progress=stop)


def test_ctrl_c_interrupts_a_long_grid():
    script = textwrap.dedent(
        """
        import signal, sys, numpy as np, casing
        # as in a terminal, even under a test run started with nohup ... &
        signal.signal(signal.SIGINT, signal.default_int_handler)
        ax = np.linspace(-0.17, 0.17, 400)
        try:
            print("start", flush=True)
            casing.manipulability_grid(casing.Geometry.default(), z=np.linspace(0.6, 1, 400),
                                       roll=ax, pitch=ax, yaw=[0.0], fields=["singular"],
                                       threads=1)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
        print("finished", flush=True)
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "start"
    import signal
    import time

    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, (out, err)
    assert "interrupted" in out


def test_to_xarray():
    pytest.importorskip("xarray")
    g = casing.manipulability_grid(GEO, **SMALL)
    ds = g.to_xarray()
    assert tuple(ds["trans_index"].dims) == ("z", "roll", "pitch", "yaw")
    np.testing.assert_array_equal(ds["rot_volume"].values, g.rot.volume)
    np.testing.assert_array_equal(ds["lengths"].values, g.lengths)
    np.testing.assert_array_equal(ds.coords["yaw"].values, SMALL["yaw"])
    assert ds.attrs["constraint"] == "exact"


def test_to_xarray_without_xarray(monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)
    g = casing.manipulability_grid(GEO, z=0.8, roll=0.0, pitch=0.0, yaw=0.0)
    with pytest.raises(ImportError, match=r"pip install 'casing\[xarray\]'"):
        g.to_xarray()


def test_axes_are_kept_and_default():
    g = casing.manipulability_grid(GEO, z=0.8, yaw=[0.0, 0.1])
    assert g.z.shape == (1,) and g.yaw.shape == (2,)
    np.testing.assert_array_equal(g.roll, casing.default_axes()["roll"])
    assert g.trans.index.shape == (1, 21, 21, 2)
    np.testing.assert_array_equal(g.pose((0, 3, 4, 1)), [0.8, g.roll[3], g.pitch[4], 0.1])


BAD = {
    "nan axis": ({"roll": [0.0, np.nan]}, ValueError, r"roll\[1\] is NaN"),
    "2-D axis": ({"z": np.ones((2, 2))}, ValueError, "z must be a scalar or a 1-D array"),
    "tilted axis": ({"pitch": [0.0, 1.6]}, ValueError, r"pitch\[1\] tilts"),
    "complex axis": ({"yaw": [1j]}, TypeError, "yaw must be real"),
    "zero length": (
        {"z": [0.0], "roll": 0.0, "pitch": 0.0, "yaw": 0.0},
        ValueError,
        r"grid\[0, 0, 0, 0\]: actuator l2 has zero length",
    ),
    "field": ({"fields": ["trans.mass"]}, ValueError, "unknown field 'trans.mass'"),
    "fields str": ({"fields": "trans.index"}, TypeError, "sequence of field names"),
    "constraint": ({"constraint": "loose"}, ValueError, "constraint must be one of"),
    "normalize": ({"normalize_over": "some"}, ValueError, "normalize_over must be one of"),
    "chunk": ({"chunk": 0}, ValueError, "chunk must be a positive integer"),
    "threads": ({"threads": 0}, ValueError, "threads must be a positive integer"),
    "max_bytes": ({"max_bytes": -1}, ValueError, "max_bytes must be"),
    "progress": ({"progress": 3}, TypeError, "progress must be callable"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_grid_input(case):
    kwargs, exc, match = BAD[case]
    args = {**SMALL, **kwargs}
    with pytest.raises(exc, match=match):
        call(casing.manipulability_grid, GEO, **args)  # a Rust panic fails the test
