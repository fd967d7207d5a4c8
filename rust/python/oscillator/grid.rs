//! The oscillator's manipulability grid: its axes (four 1-D axes and l5's),
//! fixed normalisation ranges, the memory it needs per pose, and the grid
//! itself into new arrays or `out=`, with progress and Ctrl-C.

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::fields::FieldNames;
use super::geometry::{geometry, GeometryArrays};
use super::grid_out::OutArrays;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::fields::{Fields, NormalizeOver, PartGrid};
use crate::core::oscillator::grid::{
    evaluate_grid, evaluate_grid_into, GridAxes, GridL5, GridOptions,
};
use crate::core::oscillator::measures::Inputs;
use crate::core::oscillator::normalize::PartRanges;
use crate::core::oscillator::redundancy::{Objective, DEFAULT_SAMPLES};
use crate::core::oscillator::Constraint;
use crate::core::Result;
use crate::python::convert::{array, shape_str, values, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Chunk, Opt, Samples, Threads};
use crate::python::progress::with_progress;

/// Bytes per pose the grid needs for `fields` (temporaries included; 8
/// more with the best l5 of every pose).
#[pyfunction]
#[pyo3(signature = (fields, normalize_over=Opt(NormalizeOver::Reachable), best_l5=false))]
pub(super) fn grid_bytes_per_pose(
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
pub(super) fn manipulability_grid<'py>(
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
