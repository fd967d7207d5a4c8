//! Python entry points for the casing oscillator (docs/model.md): the
//! geometry check, rotation, inverse kinematics, measures, ellipsoids and
//! the manipulability grid, and the oscillator's defaults (the batch
//! Jacobians are in `jacobians.rs`, forward kinematics in `forward.rs`, the
//! best l5 in `redundancy.rs`).

use numpy::{
    PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, fixed, give, rows, shape_error, shape_str, values, vector, with_tail};
use super::errors::{ArgShape, Locate};
use super::grid_out::OutArrays;
use super::options::{threads, Chunk, FieldNames, Opt, Samples, Threads};
use super::progress::with_progress;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::oscillator::batched::{inverse_kinematics_batch, PerPose};
use crate::core::oscillator::fields::{Fields, NormalizeOver, PartGrid};
use crate::core::oscillator::forward::{DEFAULT_MAX_ITER, DEFAULT_TOL};
use crate::core::oscillator::geometry::{DEFAULT_AXES, NEUTRAL_POSE};
use crate::core::oscillator::grid::{
    evaluate_grid, evaluate_grid_into, GridAxes, GridL5, GridOptions,
};
use crate::core::oscillator::grid_out::MEASURES;
use crate::core::oscillator::jacobian::SINGULAR_RCOND;
use crate::core::oscillator::kinematics::{rotation_of, ZERO_LENGTH};
use crate::core::oscillator::measures::{ellipsoid_at, Inputs, Part};
use crate::core::oscillator::normalize::PartRanges;
use crate::core::oscillator::redundancy::{Objective, DEFAULT_SAMPLES, TOLERANCE as L5_TOLERANCE};
use crate::core::oscillator::sweep::{sweep_inputs, MeasureBuffers, PartBuffers, PoseList, WithL5};
use crate::core::oscillator::{Constraint, Geometry, Pose, L5};
use crate::core::{Error, Result};

/// l5's arrays `(anchor (3,), direction (3,), stroke (2,), max_rate)`.
pub type L5Arrays<'py> = (
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    f64,
);

/// The geometry arrays `(base (4, 3), platform (4, 3), stroke (4, 2),
/// max_rate (4,), l5)`, l5 `None` or its arrays.
pub type GeometryArrays<'py> = (
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    Option<L5Arrays<'py>>,
);

/// Builds a core [`Geometry`]; errors name the field and the actuator.
pub(super) fn geometry(g: &GeometryArrays<'_>) -> PyResult<Geometry> {
    let base = fixed::<4, 3>("base", &g.0)?;
    let platform = fixed::<4, 3>("platform", &g.1)?;
    let stroke = fixed::<4, 2>("stroke", &g.2)?;
    let max_rate = vector::<4>("max_rate", &g.3)?;
    let shape = |name, shape, row| ArgShape { name, shape, row };
    let shapes = [
        shape("base", &[4, 3], 3),
        shape("platform", &[4, 3], 3),
        shape("stroke", &[4, 2], 2),
        shape("max_rate", &[4], 1),
    ];
    let geo = Geometry::new(base, platform, stroke, max_rate).at(&shapes)?;
    match &g.4 {
        None => Ok(geo),
        Some(a) => geo.with_l5(l5_of(a)?).at(&shapes),
    }
}

/// Builds a core [`L5`]; errors name the field (`l5.stroke`, …).
fn l5_of(a: &L5Arrays<'_>) -> PyResult<L5> {
    Ok(L5::new(
        vector::<3>("l5.anchor", &a.0)?,
        vector::<3>("l5.direction", &a.1)?,
        vector::<2>("l5.stroke", &a.2)?,
        a.3,
    )?)
}

/// Checks an l5 on its own; raises `ValueError` naming the field.
#[pyfunction]
fn validate_l5(l5_arrays: L5Arrays<'_>) -> PyResult<()> {
    l5_of(&l5_arrays).map(|_| ())
}

/// One l5 per pose of leading shape `lead`, or `None`.
pub(super) fn per_pose(
    l5: Option<&PyReadonlyArrayDyn<'_, f64>>,
    lead: &[usize],
) -> PyResult<Option<Vec<f64>>> {
    let Some(a) = l5 else { return Ok(None) };
    let (shape, v) = values(a)?;
    if shape != lead {
        return Err(PyValueError::new_err(format!(
            "l5 must have the leading shape of the poses, {}, got {} (broadcast it first)",
            shape_str(lead),
            shape_str(&shape)
        )));
    }
    Ok(Some(v))
}

/// Reads `poses` `(..., 4)` and one l5 per pose (or none), runs `f` on them
/// with the GIL released, on a pool of `threads`, and returns the leading
/// shape and `f`'s result; errors are located against `poses` and `l5`.
pub(super) fn over_poses<T: Send>(
    py: Python<'_>,
    poses: &PyReadonlyArrayDyn<'_, f64>,
    l5: Option<&PyReadonlyArrayDyn<'_, f64>>,
    threads: Option<Threads>,
    f: impl FnOnce(&[[f64; 4]], PerPose<'_>) -> Result<T> + Send,
) -> PyResult<(Vec<usize>, T)> {
    let threads = self::threads(threads);
    let (lead, p) = rows::<[f64; 4]>("poses", poses, threads)?;
    let l5 = per_pose(l5, &lead)?;
    let result = py.detach(move || {
        let r = with_threads(threads, || f(&p, PerPose(l5.as_deref())));
        give(p);
        r.and_then(|r| r)
    });
    let full = with_tail(&lead, &[4]);
    let out = result.at(&[
        ArgShape {
            name: "poses",
            shape: &full,
            row: 4,
        },
        ArgShape {
            name: "l5",
            shape: &lead,
            row: 1,
        },
    ])?;
    Ok((lead, out))
}

/// Checks a geometry; raises `ValueError` naming the field and actuator.
#[pyfunction]
fn validate_geometry(geometry_arrays: GeometryArrays<'_>) -> PyResult<()> {
    geometry(&geometry_arrays).map(|_| ())
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` for arrays of one shape `S`: `S + (3, 3)`.
#[pyfunction]
fn rotation<'py>(
    py: Python<'py>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (shape, r) = values(&roll)?;
    let (shape_p, p) = values(&pitch)?;
    let (shape_y, y) = values(&yaw)?;
    if shape_p != shape || shape_y != shape {
        return Err(PyValueError::new_err(
            "roll, pitch and yaw must have the same shape (broadcast them first)",
        ));
    }
    for (name, v) in [("roll", &r), ("pitch", &p), ("yaw", &y)] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            let e = Error::NonFinite {
                argument: name,
                index,
                value: v[index],
            };
            return Err(e).at(&[ArgShape {
                name,
                shape: &shape,
                row: 1,
            }]);
        }
    }
    let out = py.detach(move || -> Result<Vec<f64>> {
        // On the default pool: `zeroed` writes its zeros from the workers.
        let mut out = with_threads(None, || zeroed("the rotation matrices", 9 * r.len()))??;
        for (((m, &roll), &pitch), &yaw) in out.chunks_exact_mut(9).zip(&r).zip(&p).zip(&y) {
            let rot = rotation_of(&Pose::new(0.0, roll, pitch, yaw).trig());
            m.copy_from_slice(rot.as_flattened());
        }
        Ok(out)
    })?;
    array(py, out, &with_tail(&shape, &[3, 3]))
}

/// Actuator lengths `(..., 4)` for poses `(..., 4)` (with l5 `(...)`, or at
/// mid-stroke), into `out` when given (float64, the poses' shape, C order,
/// writeable, sharing no memory with an input), which is then returned.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, l5=None, threads=None, out=None))]
fn inverse_kinematics<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let geo = geometry(&geometry_arrays)?;
    let Some(given) = out else {
        let (lead, lengths) = over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
            let mut lengths = zeroed("the lengths", 4 * p.len())?;
            inverse_kinematics_batch(&geo, p, l5, &mut lengths, DEFAULT_CHUNK).map(|()| lengths)
        })?;
        return Ok(array(py, lengths, &with_tail(&lead, &[4]))?.into_any());
    };
    if poses.shape().last() != Some(&4) {
        return Err(shape_error("poses", "(..., 4)", poses.shape()));
    }
    let mut buffer = lengths_out(&given, poses.shape())?;
    let lengths = buffer.as_slice_mut().map_err(|_| not_c_order())?;
    over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
        inverse_kinematics_batch(&geo, p, l5, lengths, DEFAULT_CHUNK)
    })?;
    drop(buffer);
    Ok(given)
}

/// `out` of [`inverse_kinematics`], borrowed for writing: float64, of the
/// poses' shape (`(..., 4)`, as the lengths), in C order.
fn lengths_out<'py>(
    out: &Bound<'py, PyAny>,
    shape: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    let a = out
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err("out must be a NumPy array of dtype float64"))?;
    if a.shape() != shape {
        return Err(PyValueError::new_err(format!(
            "out has shape {}, expected {} (the poses' shape)",
            shape_str(a.shape()),
            shape_str(shape)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(not_c_order());
    }
    a.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "out cannot be written: {e} (it must be writeable and share no memory with an input)"
        ))
    })
}

fn not_c_order() -> PyErr {
    PyValueError::new_err("out must be C-contiguous")
}

/// One part's measures for `n` poses: singular values, volume, isotropy.
type PartArrays = (Vec<f64>, Vec<f64>, Vec<f64>);

fn part_arrays(n: usize) -> Result<PartArrays> {
    Ok((
        zeroed("the singular values", 3 * n)?,
        zeroed("the volumes", n)?,
        zeroed("the isotropies", n)?,
    ))
}

/// Lengths, flags and both parts' measures for poses `(..., 4)` (with l5
/// `(...)`, or at mid-stroke), as a dict.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, poses, l5=None, constraint=Opt(Constraint::Exact),
    inputs=Opt(Inputs::FixedL5), threads=None, out=None
))]
#[allow(clippy::too_many_arguments)]
fn manipulability<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    constraint: Opt<Constraint>,
    inputs: Opt<Inputs>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let inputs = inputs.0.check(&geo)?;
    // Caller-given arrays of the poses' leading shape (a `poses` that is not
    // `(..., 4)` is reported by `over_poses` first).
    let mut arrays = match (&out, poses.shape().split_last()) {
        (Some(d), Some((&4, lead))) => Some(OutArrays::new(d, lead)?),
        _ => None,
    };
    let given = arrays.as_mut().map(OutArrays::grid_out).transpose()?;
    let (lead, owned) = over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
        let n = p.len();
        let l5 = l5.check(&geo, n)?;
        let run = |out: MeasureBuffers<'_>| -> Result<()> {
            let c = constraint.0;
            match l5.0 {
                Some(l5) => {
                    let src = WithL5 {
                        src: &PoseList(p),
                        l5,
                        strict: true,
                    };
                    sweep_inputs(&geo, &src, c, inputs, 0, n, out, DEFAULT_CHUNK)
                }
                None => sweep_inputs(&geo, &PoseList(p), c, inputs, 0, n, out, DEFAULT_CHUNK),
            }
        };
        if let Some(g) = given {
            g.check(MEASURES, n)?;
            run(g.into_measures())?;
            return Ok(None);
        }
        let mut lengths = zeroed("the lengths", 4 * n)?;
        let mut reachable = zeroed("the reachable flags", n)?;
        let mut singular = zeroed("the singular flags", n)?;
        let mut parts = [part_arrays(n)?, part_arrays(n)?];
        let [(ts, tv, ti), (rs, rv, ri)] = &mut parts;
        run(MeasureBuffers {
            lengths: Some(&mut lengths),
            reachable: Some(&mut reachable),
            singular: Some(&mut singular),
            trans: PartBuffers {
                singular_values: Some(ts),
                volume: Some(tv),
                isotropy: Some(ti),
            },
            rot: PartBuffers {
                singular_values: Some(rs),
                volume: Some(rv),
                isotropy: Some(ri),
            },
            ranges: None,
        })?;
        Ok(Some((lengths, reachable, singular, parts)))
    })?;
    let Some((lengths, reachable, singular, parts)) = owned else {
        return match arrays {
            Some(a) => a.into_measures(py),
            None => Err(PyValueError::new_err("internal error: no output arrays")),
        };
    };
    let d = PyDict::new(py);
    d.set_item("lengths", array(py, lengths, &with_tail(&lead, &[4]))?)?;
    d.set_item("reachable", array(py, reachable, &lead)?)?;
    d.set_item("singular", array(py, singular, &lead)?)?;
    for (name, (sv, vol, iso)) in ["trans", "rot"].into_iter().zip(parts) {
        let p = PyDict::new(py);
        p.set_item("singular_values", array(py, sv, &with_tail(&lead, &[3]))?)?;
        p.set_item("volume", array(py, vol, &lead)?)?;
        p.set_item("isotropy", array(py, iso, &lead)?)?;
        d.set_item(name, p)?;
    }
    Ok(d)
}

/// The manipulability ellipsoid of `part` at one pose `(4,)` (l5 at `l5`,
/// or mid-stroke), as a dict.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, pose, l5=None, part=Opt(Part::Trans), constraint=Opt(Constraint::Exact),
    inputs=Opt(Inputs::FixedL5)
))]
fn ellipsoid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    pose: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<f64>,
    part: Opt<Part>,
    constraint: Opt<Constraint>,
    inputs: Opt<Inputs>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let p = vector::<4>("pose", &pose)?;
    if l5.is_some() && geo.l5().is_none() {
        return Err(crate::core::oscillator::batched::no_l5().into());
    }
    let at = l5.unwrap_or(geo.default_l5());
    let e = ellipsoid_at(
        &geo,
        &Pose::from_array(p),
        at,
        part.0,
        constraint.0,
        inputs.0,
    )
    .at(&[ArgShape {
        name: "pose",
        shape: &[4],
        row: 4,
    }])?;
    let d = PyDict::new(py);
    d.set_item("centre", array(py, e.centre.as_slice().to_vec(), &[3])?)?;
    d.set_item(
        "semi_axes",
        array(py, e.semi_axes.as_slice().to_vec(), &[3])?,
    )?;
    let dirs: Vec<f64> = (0..9).map(|k| e.directions[(k / 3, k % 3)]).collect();
    d.set_item("directions", array(py, dirs, &[3, 3])?)?;
    d.set_item("singular", e.singular)?;
    Ok(d)
}

/// Bytes per pose the grid needs for `fields` (temporaries included; 8
/// more with the best l5 of every pose).
#[pyfunction]
#[pyo3(signature = (fields, normalize_over=Opt(NormalizeOver::Reachable), best_l5=false))]
fn grid_bytes_per_pose(
    fields: FieldNames,
    normalize_over: Opt<NormalizeOver>,
    best_l5: bool,
) -> usize {
    let mut opts = GridOptions::new(fields.0);
    opts.normalize_over = normalize_over.0;
    opts.best_l5 = best_l5.then_some(Objective::Margin);
    opts.bytes_per_pose()
}

fn axis(name: &'static str, a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<f64>> {
    let (shape, v) = values(a)?;
    if shape.len() > 1 {
        return Err(PyValueError::new_err(format!(
            "{name} must be a scalar or a 1-D array, got shape {}",
            shape_str(&shape)
        )));
    }
    Ok(v)
}

fn part_dict<'py>(py: Python<'py>, g: PartGrid, shape: &[usize]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let fields = [
        ("volume", g.volume),
        ("isotropy", g.isotropy),
        ("volume_norm", g.volume_norm),
        ("isotropy_norm", g.isotropy_norm),
        ("index", g.index),
    ];
    for (name, v) in fields {
        if let Some(v) = v {
            d.set_item(name, array(py, v, shape)?)?;
        }
    }
    if let Some(v) = g.singular_values {
        d.set_item("singular_values", array(py, v, &with_tail(shape, &[3]))?)?;
    }
    d.set_item("volume_range", g.volume_range)?;
    d.set_item("isotropy_range", g.isotropy_range)?;
    Ok(d)
}

/// Fixed normalisation ranges as given: `(Mev_min, Mev_max, iso_min,
/// iso_max)` of trans, then of rot.
pub(super) type GivenRanges = ([f64; 4], [f64; 4]);

/// Checks fixed ranges (finite, min <= max); the error names the part.
pub(super) fn ranges_of(r: GivenRanges) -> Result<[PartRanges; 2]> {
    let part = |name, [a, b, c, d]: [f64; 4]| PartRanges::new(name, (a, b), (c, d));
    Ok([part("trans", r.0)?, part("rot", r.1)?])
}

/// The grid axes of `manipulability_grid` and `design_sweep`: four 1-D
/// axes and l5 (`None` mid-stroke, 0-d fixed, 1-D a fifth axis).
pub(super) fn grid_axes(
    z: &PyReadonlyArrayDyn<'_, f64>,
    roll: &PyReadonlyArrayDyn<'_, f64>,
    pitch: &PyReadonlyArrayDyn<'_, f64>,
    yaw: &PyReadonlyArrayDyn<'_, f64>,
    l5: Option<&PyReadonlyArrayDyn<'_, f64>>,
) -> PyResult<GridAxes> {
    let axes_v = [
        axis("z", z)?,
        axis("roll", roll)?,
        axis("pitch", pitch)?,
        axis("yaw", yaw)?,
    ];
    let shapes: Vec<[usize; 1]> = axes_v.iter().map(|a| [a.len()]).collect();
    let names = ["z", "roll", "pitch", "yaw"];
    let arg: Vec<ArgShape<'_>> = names
        .iter()
        .zip(&shapes)
        .map(|(name, s)| ArgShape {
            name,
            shape: s,
            row: 1,
        })
        .collect();
    let axes = GridAxes::new(&axes_v[0], &axes_v[1], &axes_v[2], &axes_v[3]).at(&arg)?;
    let grid_l5 = match l5 {
        None => GridL5::Mid,
        Some(a) => {
            let (s, v) = values(a)?;
            match (s.len(), v.as_slice()) {
                (0, &[x]) => GridL5::Fixed(x),
                (1, _) => GridL5::Axis(v),
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "l5 must be a scalar or a 1-D array, got shape {}",
                        shape_str(&s)
                    )))
                }
            }
        }
    };
    let l5_len = [match &grid_l5 {
        GridL5::Axis(v) => v.len(),
        _ => 1,
    }];
    axes.at_l5(grid_l5).at(&[ArgShape {
        name: "l5",
        shape: &l5_len,
        row: 1,
    }])
}

/// The grid over the Cartesian product of four 1-D axes (and l5's, when
/// `l5` is 1-D), as a dict of arrays of shape `(len(z), len(roll),
/// len(pitch), len(yaw)[, len(l5)])`. A 0-d `l5` puts every pose there;
/// `best_l5` evaluates every pose at its best l5 for that objective.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, z, roll, pitch, yaw, l5=None, constraint=Opt(Constraint::Exact),
    normalize_over=Opt(NormalizeOver::Reachable), inputs=Opt(Inputs::FixedL5), best_l5=None,
    samples=None, fields=None, threads=None, chunk=None, max_bytes=None, progress=None,
    ranges=None, out=None
))]
#[allow(clippy::too_many_arguments)]
fn manipulability_grid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    z: PyReadonlyArrayDyn<'py, f64>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    constraint: Opt<Constraint>,
    normalize_over: Opt<NormalizeOver>,
    inputs: Opt<Inputs>,
    best_l5: Option<Opt<Objective>>,
    samples: Option<Samples>,
    fields: Option<FieldNames>,
    threads: Option<Threads>,
    chunk: Option<Chunk>,
    max_bytes: Option<u128>,
    progress: Option<Py<PyAny>>,
    ranges: Option<GivenRanges>,
    out: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let axes = grid_axes(&z, &roll, &pitch, &yaw, l5.as_ref())?;
    let shape = axes.shape();
    let opts = GridOptions {
        constraint: constraint.0,
        normalize_over: normalize_over.0,
        fields: fields.map_or(Fields::ALL, |f| f.0),
        chunk: chunk.map_or(DEFAULT_CHUNK, |c| c.0),
        max_bytes,
        threads: self::threads(threads),
        inputs: inputs.0,
        best_l5: best_l5.map(|o| o.0),
        samples: samples.map_or(DEFAULT_SAMPLES, |s| s.0),
        ranges: ranges.map(ranges_of).transpose()?,
    };
    let at = [ArgShape {
        name: "grid",
        shape: &shape,
        row: 1,
    }];
    if let Some(out) = out {
        let mut arrays = OutArrays::new(&out, &shape)?;
        let buffers = arrays.grid_out()?;
        let result = with_progress(py, progress.as_ref(), |on_slab| {
            evaluate_grid_into(&geo, &axes, &opts, buffers, on_slab)
        })?;
        let rest = result.at(&at)?;
        return arrays.into_result(py, rest, &shape);
    }
    let result = with_progress(py, progress.as_ref(), |on_slab| {
        evaluate_grid(&geo, &axes, &opts, on_slab)
    })?;
    let grid = result.at(&at)?;
    let d = PyDict::new(py);
    if let Some(v) = grid.lengths {
        d.set_item("lengths", array(py, v, &with_tail(&shape, &[4]))?)?;
    }
    if let Some(v) = grid.reachable {
        d.set_item("reachable", array(py, v, &shape)?)?;
    }
    if let Some(v) = grid.singular {
        d.set_item("singular", array(py, v, &shape)?)?;
    }
    if let Some(v) = grid.best_l5 {
        d.set_item("best_l5", array(py, v, &shape)?)?;
    }
    d.set_item("trans", part_dict(py, grid.trans, &shape)?)?;
    d.set_item("rot", part_dict(py, grid.rot, &shape)?)?;
    Ok(d)
}

/// A geometry as a dict of nested lists (`l5` a dict of its own), the
/// keyword arguments of the Python `Geometry`.
pub(super) fn geometry_dict<'py>(py: Python<'py>, g: &Geometry) -> PyResult<Bound<'py, PyDict>> {
    let points = |p: &[nalgebra::Vector3<f64>; 4]| p.map(|v| [v.x, v.y, v.z]);
    let d = PyDict::new(py);
    d.set_item("base", points(g.base()))?;
    d.set_item("platform", points(g.platform()))?;
    d.set_item("stroke", *g.stroke())?;
    d.set_item("max_rate", *g.max_rate())?;
    if let Some(j) = g.l5() {
        let l5 = PyDict::new(py);
        let v = |x: &nalgebra::Vector3<f64>| [x.x, x.y, x.z];
        l5.set_item("anchor", v(j.anchor()))?;
        l5.set_item("direction", v(j.direction()))?;
        l5.set_item("stroke", j.stroke())?;
        l5.set_item("max_rate", j.max_rate())?;
        d.set_item("l5", l5)?;
    }
    Ok(d)
}

/// Adds the oscillator's functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("ZERO_LENGTH", ZERO_LENGTH)?;
    m.add(
        "DEFAULT_GEOMETRY",
        geometry_dict(py, &Geometry::default_oscillator())?,
    )?;
    let axes: Vec<(&str, f64, f64, usize, &str)> = DEFAULT_AXES
        .iter()
        .map(|a| (a.name, a.start, a.stop, a.count, a.unit))
        .collect();
    m.add("DEFAULT_AXES", axes)?;
    let [z, roll, pitch, yaw] = NEUTRAL_POSE;
    m.add("NEUTRAL_POSE", (z, roll, pitch, yaw))?;
    m.add("FIELDS", Fields::names())?;
    m.add("CONSTRAINTS", Constraint::names())?;
    m.add("PARTS", Part::names())?;
    m.add("NORMALIZE_OVER", NormalizeOver::names())?;
    m.add("INPUTS", Inputs::names())?;
    m.add("OBJECTIVES", Objective::names())?;
    m.add("L5_SAMPLES", DEFAULT_SAMPLES)?;
    m.add("L5_TOLERANCE", L5_TOLERANCE)?;
    m.add("FK_TOL", DEFAULT_TOL)?;
    m.add("FK_MAX_ITER", DEFAULT_MAX_ITER)?;
    m.add_function(wrap_pyfunction!(validate_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(validate_l5, m)?)?;
    m.add_function(wrap_pyfunction!(rotation, m)?)?;
    m.add_function(wrap_pyfunction!(inverse_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(super::jacobians::jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability, m)?)?;
    m.add_function(wrap_pyfunction!(ellipsoid, m)?)?;
    m.add_function(wrap_pyfunction!(grid_bytes_per_pose, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability_grid, m)?)?;
    m.add_function(wrap_pyfunction!(super::redundancy::best_l5, m)?)?;
    m.add_function(wrap_pyfunction!(super::forward::forward_kinematics, m)?)?;
    Ok(())
}
