"""out= for a Mechanism's batch calls (inverse_kinematics, jacobians,
manipulability, manipulability_grid): the values written into
garbage-filled arrays are the NumPy reference's and the same bits as new
arrays; a previous result is reused as it is; bad arrays are the
oscillator's errors, naming ``out`` and the field, before anything is
computed."""

from __future__ import annotations

import numpy as np
import pytest
from reference import mechanism as ref

import casing
from casing.mechanism import GRID_FIELDS, JACOBIAN_FIELDS, MEASURE_FIELDS, field_shapes

HEXAPOD = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
POSES = np.array(
    [
        [[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.1, -0.05, 1.1, 0.1, 0.0, 0.05]],
        [[-0.05, 0.1, 0.95, 0.0, -0.1, 0.2], [0.0, 0.0, 2.5, 0.0, 0.0, 0.0]],
        [[0.02, 0.03, 1.2, -0.1, 0.1, 0.0], [0.0, 0.1, 1.0, 0.2, 0.1, -0.1]],
    ]
)  # (3, 2, 6)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return (
        a.dtype == b.dtype
        and a.shape == b.shape
        and np.array_equal(a.view(np.uint8), b.view(np.uint8))
    )


def garbage(shapes, dtypes):
    return {
        n: np.full(shapes[n], True) if dtypes[n] is np.bool_ else np.full(shapes[n], -1e300)
        for n in shapes
    }


def test_inverse_kinematics_out_is_the_reference():
    out = np.full(POSES.shape, -1e300)
    got = casing.inverse_kinematics(HEXAPOD, POSES, out=out)
    assert got is out
    for i in np.ndindex(POSES.shape[:-1]):
        r, p = ref.stewart_pose(POSES[i])
        np.testing.assert_allclose(out[i], ref.lengths(HEXAPOD.base, HEXAPOD.platform, r, p))
    assert same_bits(out, casing.inverse_kinematics(HEXAPOD, POSES))
    with pytest.raises(ValueError, match=r"^out has shape \(3, 2, 4\), expected \(3, 2, 6\)$"):
        casing.inverse_kinematics(HEXAPOD, POSES, out=np.zeros((3, 2, 4)))
    with pytest.raises(ValueError, match="^out shares memory with poses$"):
        p = np.array(POSES)
        casing.inverse_kinematics(HEXAPOD, p, out=p)
    with pytest.raises(ValueError, match="^out has dtype float32, expected float64$"):
        casing.inverse_kinematics(HEXAPOD, POSES, out=np.zeros(POSES.shape, np.float32))
    with pytest.raises(TypeError, match="^out must be a NumPy array, got list$"):
        casing.inverse_kinematics(HEXAPOD, POSES, out=[0.0])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="l5: only for a casing.Geometry"):
        casing.inverse_kinematics(HEXAPOD, POSES, l5=0.3)


@pytest.mark.parametrize("inputs", ["legs", "with-guides"])
def test_jacobians_out_is_the_reference_and_new_arrays_bits(inputs):
    guided = casing.Mechanism(
        "stewart",
        HEXAPOD.base,
        HEXAPOD.platform,
        HEXAPOD.stroke,
        HEXAPOD.max_rate,
        guides=[casing.mechanism.Guide((1.0, 0.0, -0.2), (0, 0, 1), (0.0, 0.4), 0.05, (0,))],
    )
    shapes = field_shapes(guided, "jacobians", (3, 2), inputs)
    assert shapes["J_v"] == (3, 2, 6, 7 if inputs == "with-guides" else 6)
    out = garbage(shapes, JACOBIAN_FIELDS)
    got = casing.jacobians(guided, POSES, inputs=inputs, out=out)
    fresh = casing.jacobians(guided, POSES, inputs=inputs)
    for name in JACOBIAN_FIELDS:
        assert getattr(got, name) is out[name], name
        assert same_bits(out[name], getattr(fresh, name)), name
    # J_T of the legs against the reference (the guide held at mid-stroke)
    if inputs == "legs":
        base = np.array(HEXAPOD.base)
        base[0] = [1.0, 0.0, 0.0]
        r, p = ref.stewart_pose(POSES[0, 1])
        want = ref.jacobians(base, HEXAPOD.platform, r, p, np.eye(6))
        np.testing.assert_allclose(got.J_T[0, 1], want["J_T"], rtol=1e-9, atol=1e-12)
    again = casing.jacobians(guided, POSES[::-1], inputs=inputs, out=got)
    assert again.J_v is out["J_v"]
    assert same_bits(again.J_v, casing.jacobians(guided, POSES[::-1], inputs=inputs).J_v)


def test_manipulability_out_is_the_reference():
    shapes = field_shapes(HEXAPOD, "measures", (3, 2))
    out = garbage(shapes, MEASURE_FIELDS)
    got = casing.manipulability(HEXAPOD, POSES, out=out)
    assert got.trans.volume is out["trans.volume"] and got.solved is out["solved"]
    fresh = casing.manipulability(HEXAPOD, POSES)
    for name, a in fresh.buffers().items():
        assert same_bits(out[name], a), name
    r, p = ref.stewart_pose(POSES[1, 0])
    j = ref.jacobians(HEXAPOD.base, HEXAPOD.platform, r, p, np.eye(6))
    want = ref.measures(j["J_R"], HEXAPOD.max_rate)
    np.testing.assert_allclose(out["rot.singular_values"][1, 0], want["singular_values"])
    again = casing.manipulability(HEXAPOD, POSES, out=got)
    assert again.rot.isotropy is out["rot.isotropy"]


def test_grid_out_is_the_new_grids_bits():
    axes = {"z": [0.9, 1.0, 1.1], "roll": 0.0, "pitch": [-0.1, 0.0, 0.1, 0.2]}
    grid = casing.manipulability_grid(TRIPOD, **axes)
    shapes = field_shapes(TRIPOD, "grid", grid.shape)
    assert shapes["lengths"] == (3, 1, 4, 3) and shapes["rot.singular_values"] == (3, 1, 4, 3)
    out = garbage(shapes, GRID_FIELDS)
    got = casing.manipulability_grid(TRIPOD, **axes, out=out)
    for name, a in grid.buffers().items():
        assert same_bits(out[name], a), name
    assert got.rot.index is out["rot.index"] and got.reachable is out["reachable"]
    assert got.axes.keys() == grid.axes.keys()
    again = casing.manipulability_grid(TRIPOD, **axes, out=got)
    assert again.trans.index is out["trans.index"]
    assert again.to_xarray().trans_index.dims == ("z", "roll", "pitch")


def test_bad_out_is_the_oscillators_error():
    shapes = field_shapes(HEXAPOD, "measures", (3, 2))
    ok = garbage(shapes, MEASURE_FIELDS)
    read_only = np.zeros((3, 2))
    read_only.flags.writeable = False
    mapping = "^out must be a mapping of field name to array, or a MechanismManipulability"
    cases = [
        (
            {**ok, "trans.volume": np.zeros((3, 3))},
            ValueError,
            r"^out\['trans.volume'\] has shape \(3, 3\), expected \(3, 2\)$",
        ),
        (
            {**ok, "solved": np.zeros((3, 2))},
            ValueError,
            r"^out\['solved'\] has dtype float64, expected bool$",
        ),
        (
            {**ok, "rot.volume": np.zeros((3, 4))[:, ::2]},
            ValueError,
            r"^out\['rot.volume'\] must be C-contiguous$",
        ),
        ({**ok, "rot.volume": read_only}, ValueError, r"^out\['rot.volume'\] is read-only$"),
        ({**ok, "rot.volume": ok["trans.volume"]}, ValueError, "share memory"),
        (
            {k: v for k, v in ok.items() if k != "solved"},
            ValueError,
            r"^out must hold every field of the measures; missing \['solved'\]$",
        ),
        ({**ok, "speed": np.zeros((3, 2))}, ValueError, r"^out: unknown field 'speed'"),
        ([1], TypeError, mapping + ", got list$"),
    ]
    for out, error, message in cases:
        with pytest.raises(error, match=message):
            casing.manipulability(HEXAPOD, POSES, out=out)
    # nothing is written when a shape is wrong (checked before the call)
    bad = {**ok, "trans.volume": np.zeros((3, 3))}
    with pytest.raises(ValueError):
        casing.manipulability(HEXAPOD, POSES, out=bad)
    assert (ok["rot.volume"] == -1e300).all()
    grid_out = garbage(field_shapes(TRIPOD, "grid", (2, 1, 1)), GRID_FIELDS)
    with pytest.raises(ValueError, match=r"^out\['lengths'\] has shape \(2, 1, 1, 3\), expected"):
        casing.manipulability_grid(TRIPOD, z=[0.9, 1.0, 1.1], roll=0.0, pitch=0.0, out=grid_out)
    p = np.zeros((3, 2, 6))
    jac = garbage(field_shapes(HEXAPOD, "jacobians", (3, 2)), JACOBIAN_FIELDS)
    with pytest.raises(ValueError, match=r"^out\['lengths'\] shares memory with poses$"):
        casing.jacobians(HEXAPOD, p, out={**jac, "lengths": p})
    oscillators = casing.manipulability_grid(casing.Geometry.default(), z=0.8, roll=0.0)
    with pytest.raises(TypeError, match="MechanismGrid or a mapping"):
        casing.manipulability_grid(TRIPOD, z=1.0, roll=0.0, pitch=0.0, out=oscillators)
