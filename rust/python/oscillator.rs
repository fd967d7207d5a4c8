//! Python entry points for the casing oscillator (docs/model.md): the
//! geometry check, rotation, inverse kinematics, Jacobians, measures,
//! ellipsoids and the manipulability grid, and the oscillator's defaults.

use std::ops::ControlFlow;

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, fixed, give, rows, shape_str, values, vector, with_tail};
use super::errors::{ArgShape, Locate};
use super::options::{threads, Chunk, FieldNames, Opt, Threads};
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::oscillator::batched::{
    inverse_kinematics_batch, jacobians_batch, JacobianBuffers,
};
use crate::core::oscillator::fields::{Fields, NormalizeOver, PartGrid};
use crate::core::oscillator::geometry::{DEFAULT_AXES, NEUTRAL_POSE};
use crate::core::oscillator::grid::{evaluate_grid, GridAxes, GridOptions};
use crate::core::oscillator::jacobian::SINGULAR_RCOND;
use crate::core::oscillator::kinematics::{rotation_of, ZERO_LENGTH};
use crate::core::oscillator::measures::{ellipsoid as ellipsoid_at, Part};
use crate::core::oscillator::sweep::{sweep, MeasureBuffers, PartBuffers, PoseList};
use crate::core::oscillator::{Constraint, Geometry, Pose};
use crate::core::{Error, Result};

/// The four geometry arrays `(base (4, 3), platform (4, 3), stroke (4, 2),
/// max_rate (4,))`.
pub type GeometryArrays<'py> = (
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
);

/// Builds a core [`Geometry`]; errors name the field and the actuator.
fn geometry(g: &GeometryArrays<'_>) -> PyResult<Geometry> {
    let base = fixed::<4, 3>("base", &g.0)?;
    let platform = fixed::<4, 3>("platform", &g.1)?;
    let stroke = fixed::<4, 2>("stroke", &g.2)?;
    let max_rate = vector::<4>("max_rate", &g.3)?;
    let shape = |name, shape, row| ArgShape { name, shape, row };
    Geometry::new(base, platform, stroke, max_rate).at(&[
        shape("base", &[4, 3], 3),
        shape("platform", &[4, 3], 3),
        shape("stroke", &[4, 2], 2),
        shape("max_rate", &[4], 1),
    ])
}

/// Error locations for `poses` of leading shape `lead`.
fn pose_shapes(lead: &[usize]) -> Vec<usize> {
    with_tail(lead, &[4])
}

fn at_poses<T>(r: Result<T>, lead: &[usize]) -> PyResult<T> {
    let full = pose_shapes(lead);
    r.at(&[ArgShape {
        name: "poses",
        shape: &full,
        row: 4,
    }])
}

/// Reads `poses` `(..., 4)`, runs `f` on its rows with the GIL released, on
/// a pool of `threads`, and returns the leading shape and `f`'s result;
/// errors are located against `poses`.
fn over_poses<T: Send>(
    py: Python<'_>,
    poses: &PyReadonlyArrayDyn<'_, f64>,
    threads: Option<Threads>,
    f: impl FnOnce(&[[f64; 4]]) -> Result<T> + Send,
) -> PyResult<(Vec<usize>, T)> {
    let threads = self::threads(threads);
    let (lead, p) = rows::<[f64; 4]>("poses", poses, threads)?;
    let result = py.detach(move || {
        let r = with_threads(threads, || f(&p));
        give(p);
        r.and_then(|r| r)
    });
    let out = at_poses(result, &lead)?;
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

/// Actuator lengths `(..., 4)` for poses `(..., 4)`.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, threads=None))]
fn inverse_kinematics<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let geo = geometry(&geometry_arrays)?;
    let (lead, lengths) = over_poses(py, &poses, threads, |p| {
        let mut lengths = zeroed("the lengths", 4 * p.len())?;
        inverse_kinematics_batch(&geo, p, &mut lengths, DEFAULT_CHUNK).map(|()| lengths)
    })?;
    array(py, lengths, &with_tail(&lead, &[4]))
}

/// The outputs of [`jacobians`], in the order of [`JacobianBuffers`].
type JacobianArrays = (
    [Vec<f64>; 8], // J_b, G, J_omega, J_v, J_T, J_R, lengths, rcond
    Vec<bool>,     // singular
);

/// Values per pose of each float output of [`jacobians`], with its name
/// and trailing shape.
const JACOBIAN_FIELDS: [(&str, &[usize]); 8] = [
    ("J_b", &[4, 6]),
    ("G", &[6, 4]),
    ("J_omega", &[4, 4]),
    ("J_v", &[4, 4]),
    ("J_T", &[3, 4]),
    ("J_R", &[3, 4]),
    ("lengths", &[4]),
    ("rcond", &[]),
];

/// Every Jacobian for poses `(..., 4)`, as a dict of arrays.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, constraint=Opt(Constraint::Exact), threads=None))]
fn jacobians<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    constraint: Opt<Constraint>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let (lead, (f, singular)) = over_poses(py, &poses, threads, |p| -> Result<JacobianArrays> {
        let n = p.len();
        let mut f: [Vec<f64>; 8] = Default::default();
        for (buf, (_, tail)) in f.iter_mut().zip(JACOBIAN_FIELDS) {
            *buf = zeroed("the Jacobians", n * tail.iter().product::<usize>())?;
        }
        let mut singular = zeroed("the singular flags", n)?;
        let [j_b, g, j_omega, j_v, j_t, j_r, lengths, rcond] = &mut f;
        let out = JacobianBuffers {
            j_b,
            g,
            j_omega,
            j_v,
            j_t,
            j_r,
            lengths,
            rcond,
            singular: &mut singular,
        };
        jacobians_batch(&geo, p, constraint.0, out, DEFAULT_CHUNK)?;
        Ok((f, singular))
    })?;
    let d = PyDict::new(py);
    for (v, (name, tail)) in f.into_iter().zip(JACOBIAN_FIELDS) {
        d.set_item(name, array(py, v, &with_tail(&lead, tail))?)?;
    }
    d.set_item("singular", array(py, singular, &lead)?)?;
    Ok(d)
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

/// Lengths, flags and both parts' measures for poses `(..., 4)`, as a dict.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, constraint=Opt(Constraint::Exact), threads=None))]
fn manipulability<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    constraint: Opt<Constraint>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let (lead, (lengths, reachable, singular, parts)) = over_poses(py, &poses, threads, |p| {
        let n = p.len();
        let mut lengths = zeroed("the lengths", 4 * n)?;
        let mut reachable = zeroed("the reachable flags", n)?;
        let mut singular = zeroed("the singular flags", n)?;
        let mut parts = [part_arrays(n)?, part_arrays(n)?];
        let [(ts, tv, ti), (rs, rv, ri)] = &mut parts;
        let out = MeasureBuffers {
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
        };
        sweep(&geo, &PoseList(p), constraint.0, 0, n, out, DEFAULT_CHUNK)?;
        Ok((lengths, reachable, singular, parts))
    })?;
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

/// The manipulability ellipsoid of `part` at one pose `(4,)`, as a dict.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, pose, part=Opt(Part::Trans), constraint=Opt(Constraint::Exact)))]
fn ellipsoid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    pose: PyReadonlyArrayDyn<'py, f64>,
    part: Opt<Part>,
    constraint: Opt<Constraint>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let p = vector::<4>("pose", &pose)?;
    let e = ellipsoid_at(&geo, &Pose::from_array(p), part.0, constraint.0).at(&[ArgShape {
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

/// Bytes per pose the grid needs for `fields` (temporaries included).
#[pyfunction]
#[pyo3(signature = (fields, normalize_over=Opt(NormalizeOver::Reachable)))]
fn grid_bytes_per_pose(fields: FieldNames, normalize_over: Opt<NormalizeOver>) -> usize {
    fields.0.bytes_per_pose(normalize_over.0)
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

/// The grid over the Cartesian product of four 1-D axes, as a dict of
/// arrays of shape `(len(z), len(roll), len(pitch), len(yaw))`.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, z, roll, pitch, yaw, constraint=Opt(Constraint::Exact),
    normalize_over=Opt(NormalizeOver::Reachable), fields=None, threads=None, chunk=None,
    max_bytes=None, progress=None
))]
#[allow(clippy::too_many_arguments)]
fn manipulability_grid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    z: PyReadonlyArrayDyn<'py, f64>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
    constraint: Opt<Constraint>,
    normalize_over: Opt<NormalizeOver>,
    fields: Option<FieldNames>,
    threads: Option<Threads>,
    chunk: Option<Chunk>,
    max_bytes: Option<u128>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let axes_v = [
        axis("z", &z)?,
        axis("roll", &roll)?,
        axis("pitch", &pitch)?,
        axis("yaw", &yaw)?,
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
    let shape = axes.shape();
    let opts = GridOptions {
        constraint: constraint.0,
        normalize_over: normalize_over.0,
        fields: fields.map_or(Fields::ALL, |f| f.0),
        chunk: chunk.map_or(DEFAULT_CHUNK, |c| c.0),
        max_bytes,
        threads: self::threads(threads),
    };
    let mut stashed: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut on_slab = |done: usize, total: usize| {
            Python::attach(|py| {
                let status = py.check_signals().and_then(|()| match &progress {
                    Some(cb) => cb.call1(py, (done, total)).map(|_| ()),
                    None => Ok(()),
                });
                match status {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        stashed = Some(e);
                        ControlFlow::Break(())
                    }
                }
            })
        };
        evaluate_grid(&geo, &axes, &opts, &mut on_slab)
    });
    let grid = match (result, stashed) {
        (Err(Error::Cancelled), Some(e)) => return Err(e),
        (r, _) => r.at(&[ArgShape {
            name: "grid",
            shape: &shape,
            row: 1,
        }])?,
    };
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
    d.set_item("trans", part_dict(py, grid.trans, &shape)?)?;
    d.set_item("rot", part_dict(py, grid.rot, &shape)?)?;
    Ok(d)
}

/// The default geometry as a dict of nested lists.
fn default_geometry(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let g = Geometry::default_oscillator();
    let points = |p: &[nalgebra::Vector3<f64>; 4]| p.map(|v| [v.x, v.y, v.z]);
    let d = PyDict::new(py);
    d.set_item("base", points(g.base()))?;
    d.set_item("platform", points(g.platform()))?;
    d.set_item("stroke", *g.stroke())?;
    d.set_item("max_rate", *g.max_rate())?;
    Ok(d)
}

/// Adds the oscillator's functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("ZERO_LENGTH", ZERO_LENGTH)?;
    m.add("DEFAULT_GEOMETRY", default_geometry(py)?)?;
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
    m.add_function(wrap_pyfunction!(validate_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(rotation, m)?)?;
    m.add_function(wrap_pyfunction!(inverse_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability, m)?)?;
    m.add_function(wrap_pyfunction!(ellipsoid, m)?)?;
    m.add_function(wrap_pyfunction!(grid_bytes_per_pose, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability_grid, m)?)?;
    Ok(())
}
