//! Python entry points for the measures (SPEC 1.5) and the grid (Part 3).

use std::ops::ControlFlow;

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, geometry, rows, values, with_tail, GeometryArrays};
use super::errors::{to_py, ArgShape};
use super::oscillator::map_pose_error;
use crate::core::grid::{evaluate_grid, Fields, GridAxes, GridOptions, NormalizeOver, PartGrid};
use crate::core::measures::{ellipsoid as ellipsoid_at, Part};
use crate::core::parallel::{with_threads, DEFAULT_CHUNK};
use crate::core::sweep::{sweep, MeasureBuffers, PartBuffers, PoseList};
use crate::core::{Constraint, Error, Pose};

fn option_error(e: Error) -> PyErr {
    to_py(e, &[])
}

/// Lengths, flags and both parts' measures for poses `(..., 4)`, as a dict.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, constraint="exact", threads=None))]
pub fn manipulability<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    constraint: &str,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let constraint = Constraint::parse(constraint).map_err(option_error)?;
    let (lead, p) = rows::<4>("poses", &poses)?;
    let n = p.len();
    let result = py.detach(move || {
        let mut lengths = vec![0.0; 4 * n];
        let mut reachable = vec![false; n];
        let mut singular = vec![false; n];
        let mut parts = [(); 2].map(|()| (vec![0.0; 3 * n], vec![0.0; n], vec![0.0; n]));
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
        with_threads(threads, || {
            sweep(&geo, &PoseList(&p), constraint, 0, n, out, DEFAULT_CHUNK)
        })
        .and_then(|r| r)
        .map(|()| (lengths, reachable, singular, parts))
    });
    let (lengths, reachable, singular, parts) = result.map_err(|e| map_pose_error(e, &lead))?;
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
#[pyo3(signature = (geometry_arrays, pose, part="trans", constraint="exact"))]
pub fn ellipsoid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    pose: PyReadonlyArrayDyn<'py, f64>,
    part: &str,
    constraint: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let part = Part::parse(part).map_err(option_error)?;
    let constraint = Constraint::parse(constraint).map_err(option_error)?;
    let (shape, p) = values(&pose);
    let p: [f64; 4] = match (shape.as_slice(), p.try_into()) {
        ([4], Ok(p)) => p,
        _ => {
            return Err(PyValueError::new_err(format!(
                "pose must have shape (4,), got {}",
                super::convert::shape_str(&shape)
            )))
        }
    };
    let e = ellipsoid_at(&geo, &Pose::from_array(p), part, constraint).map_err(|e| {
        to_py(
            e,
            &[ArgShape {
                name: "pose",
                shape: &[4],
                row: 4,
            }],
        )
    })?;
    let d = PyDict::new(py);
    d.set_item(
        "centre",
        array(py, e.centre.iter().copied().collect(), &[3])?,
    )?;
    d.set_item(
        "semi_axes",
        array(py, e.semi_axes.iter().copied().collect(), &[3])?,
    )?;
    let dirs: Vec<f64> = (0..9).map(|k| e.directions[(k / 3, k % 3)]).collect();
    d.set_item("directions", array(py, dirs, &[3, 3])?)?;
    d.set_item("singular", e.singular)?;
    Ok(d)
}

fn unknown_part(part: &str, name: &str) -> PyErr {
    PyValueError::new_err(format!(
        "fields: unknown part {part:?} in {name:?}; expected \"trans\" or \"rot\""
    ))
}

/// Parses field names such as `"lengths"`, `"trans.index"`.
fn parse_fields(names: &[String]) -> PyResult<Fields> {
    let mut f = Fields::default();
    for name in names {
        let flag = match name.split_once('.') {
            None => match name.as_str() {
                "lengths" => Some(&mut f.lengths),
                "reachable" => Some(&mut f.reachable),
                "singular" => Some(&mut f.singular),
                _ => None,
            },
            Some((part, field)) => {
                let p = match part {
                    "trans" => &mut f.trans,
                    "rot" => &mut f.rot,
                    other => return Err(unknown_part(other, name)),
                };
                match field {
                    "singular_values" => Some(&mut p.singular_values),
                    "volume" => Some(&mut p.volume),
                    "isotropy" => Some(&mut p.isotropy),
                    "volume_norm" => Some(&mut p.volume_norm),
                    "isotropy_norm" => Some(&mut p.isotropy_norm),
                    "index" => Some(&mut p.index),
                    _ => None,
                }
            }
        };
        match flag {
            Some(on) => *on = true,
            None => {
                return Err(PyValueError::new_err(format!(
                    "fields: unknown field {name:?}"
                )))
            }
        }
    }
    Ok(f)
}

/// Bytes per pose the grid needs for `fields` (temporaries included).
#[pyfunction]
#[pyo3(signature = (fields, normalize_over="reachable"))]
pub fn grid_bytes_per_pose(fields: Vec<String>, normalize_over: &str) -> PyResult<usize> {
    let over = NormalizeOver::parse(normalize_over).map_err(option_error)?;
    Ok(parse_fields(&fields)?.bytes_per_pose(over))
}

fn axis(name: &'static str, a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<f64>> {
    let (shape, v) = values(a);
    if shape.len() > 1 {
        return Err(PyValueError::new_err(format!(
            "{name} must be a scalar or a 1-D array, got shape {}",
            super::convert::shape_str(&shape)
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
    geometry_arrays, z, roll, pitch, yaw, constraint="exact", normalize_over="reachable",
    fields=None, threads=None, chunk=None, max_bytes=None, progress=None
))]
#[allow(clippy::too_many_arguments)]
pub fn manipulability_grid<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    z: PyReadonlyArrayDyn<'py, f64>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
    constraint: &str,
    normalize_over: &str,
    fields: Option<Vec<String>>,
    threads: Option<usize>,
    chunk: Option<usize>,
    max_bytes: Option<u128>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let constraint = Constraint::parse(constraint).map_err(option_error)?;
    let normalize_over = NormalizeOver::parse(normalize_over).map_err(option_error)?;
    let fields = match fields {
        Some(names) => parse_fields(&names)?,
        None => Fields::ALL,
    };
    if chunk == Some(0) {
        return Err(PyValueError::new_err(
            "chunk must be a positive number of poses",
        ));
    }
    let axes_v = [
        axis("z", &z)?,
        axis("roll", &roll)?,
        axis("pitch", &pitch)?,
        axis("yaw", &yaw)?,
    ];
    let axes = GridAxes::new(&axes_v[0], &axes_v[1], &axes_v[2], &axes_v[3]).map_err(|e| {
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
        to_py(e, &arg)
    })?;
    let shape = axes.shape();
    let opts = GridOptions {
        constraint,
        normalize_over,
        fields,
        chunk: chunk.unwrap_or(DEFAULT_CHUNK),
        max_bytes,
        threads,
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
        (r, _) => r.map_err(|e| {
            to_py(
                e,
                &[ArgShape {
                    name: "grid",
                    shape: &shape,
                    row: 1,
                }],
            )
        })?,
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
