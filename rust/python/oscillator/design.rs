//! Python entry points for design studies (docs/model.md, "Design
//! studies"): family parameters, designs as geometries, a batch of designs
//! over a grid, and the same reductions of one computed grid.

use std::borrow::Cow;

use numpy::{Element, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::geometry::{geometry, geometry_dict, GeometryArrays};
use super::grid::{grid_axes, ranges_of, GivenRanges};
use crate::core::batch::pool::with_threads;
use crate::core::choice::Choice;
use crate::core::oscillator::design::family::{Family, OnInvalid};
use crate::core::oscillator::design::summary::{
    summarize_grid, DesignSummary, Index, PartView, REDUCTIONS,
};
use crate::core::oscillator::design::sweep::{sweep_designs, DesignOptions};
use crate::core::oscillator::measures::Inputs;
use crate::core::oscillator::Constraint;
use crate::core::Error;
use crate::python::convert::{array, values};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Opt, Threads};
use crate::python::progress::with_progress;

fn family(g: &GeometryArrays<'_>, params: &[String]) -> PyResult<Family> {
    Ok(Family::new(geometry(g)?, params)?)
}

/// Every parameter name the geometry accepts.
#[pyfunction]
fn design_parameters(geometry_arrays: GeometryArrays<'_>) -> PyResult<Vec<String>> {
    Ok(Family::names(&geometry(&geometry_arrays)?))
}

/// Checks the parameter names; returns the base geometry's values.
#[pyfunction]
fn design_family(geometry_arrays: GeometryArrays<'_>, params: Vec<String>) -> PyResult<Vec<f64>> {
    Ok(family(&geometry_arrays, &params)?.base_values())
}

/// The design `values` (one per parameter) as geometry keyword arguments.
#[pyfunction]
fn design_geometry<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    params: Vec<String>,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = family(&geometry_arrays, &params)?.geometry(&values)?;
    geometry_dict(py, &g)
}

/// The `(D, P)` designs: their values, row by row, checked finite.
fn designs(a: &PyReadonlyArrayDyn<'_, f64>, p: usize) -> PyResult<(usize, Vec<f64>)> {
    let (shape, v) = values(a)?;
    let d = match shape.as_slice() {
        [d, q] if *q == p => *d,
        _ => {
            return Err(PyValueError::new_err(format!(
                "values must have shape (designs, {p}), one column per parameter, got {shape:?}"
            )))
        }
    };
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "values[{}, {}] is {}; it must be finite",
            k / p,
            k % p,
            v[k]
        )));
    }
    Ok((d, v))
}

/// The reductions of every design `values (D, P)` over the grid, as a dict
/// of `values (D, K)`, `by_z (D, nz, K)` when asked, `valid (D,)` and
/// `errors` (one message or None per design).
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, params, values, z, roll, pitch, yaw, l5=None,
    constraint=Opt(Constraint::Exact), inputs=Opt(Inputs::FixedL5), ranges=None, by_z=false,
    invalid=Opt(OnInvalid::Raise), threads=None, progress=None
))]
#[allow(clippy::too_many_arguments)]
fn design_sweep<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    params: Vec<String>,
    values: PyReadonlyArrayDyn<'py, f64>,
    z: PyReadonlyArrayDyn<'py, f64>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    constraint: Opt<Constraint>,
    inputs: Opt<Inputs>,
    ranges: Option<GivenRanges>,
    by_z: bool,
    invalid: Opt<OnInvalid>,
    threads: Option<Threads>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let fam = family(&geometry_arrays, &params)?;
    let p = fam.len();
    let (n_designs, v) = designs(&values, p)?;
    let axes = grid_axes(&z, &roll, &pitch, &yaw, l5.as_ref())?;
    let nz = axes.shape()[0];
    let opts = DesignOptions {
        constraint: constraint.0,
        inputs: inputs.0,
        ranges: ranges.map(ranges_of).transpose()?,
        threads: self::threads(threads),
        by_z,
    };
    let row = |d: usize| &v[d * p..(d + 1) * p];
    let built: Vec<Result<_, Error>> = (0..n_designs).map(|d| fam.geometry(row(d))).collect();
    let raise = |d: usize, e: &Error| PyValueError::new_err(format!("values[{d}]: {e}"));
    if invalid.0 == OnInvalid::Raise {
        if let Some((d, Err(e))) = built.iter().enumerate().find(|(_, g)| g.is_err()) {
            return Err(raise(d, e));
        }
    }
    let valid: Vec<usize> = (0..n_designs).filter(|&d| built[d].is_ok()).collect();
    let geos: Vec<_> = built
        .iter()
        .filter_map(|g| g.as_ref().ok().cloned())
        .collect();
    let shape = axes.shape();
    let out = with_progress(py, progress.as_ref(), |on_group| {
        sweep_designs(&geos, &axes, &opts, on_group)
    })?
    .at(&[ArgShape {
        name: "grid",
        shape: &shape,
        row: 1,
    }])?;
    let k = REDUCTIONS.len();
    let mut results: Vec<Option<Result<DesignSummary, Error>>> =
        built.into_iter().map(|g| g.err().map(Err)).collect();
    for (d, r) in valid.into_iter().zip(out) {
        results[d] = Some(r);
    }
    let mut flat = vec![f64::NAN; n_designs * k];
    let mut per_z = vec![f64::NAN; if by_z { n_designs * nz * k } else { 0 }];
    let mut ok = vec![false; n_designs];
    let mut errors: Vec<Option<String>> = vec![None; n_designs];
    for (d, r) in results.into_iter().enumerate() {
        match r {
            Some(Ok(s)) => {
                ok[d] = true;
                flat[d * k..(d + 1) * k].copy_from_slice(&s.total.values());
                for (iz, zs) in s.by_z.iter().enumerate() {
                    let at = (d * nz + iz) * k;
                    per_z[at..at + k].copy_from_slice(&zs.values());
                }
            }
            Some(Err(e)) if invalid.0 == OnInvalid::Raise => return Err(raise(d, &e)),
            Some(Err(e)) => errors[d] = Some(e.to_string()),
            None => {}
        }
    }
    let dict = PyDict::new(py);
    dict.set_item("values", array(py, flat, &[n_designs, k])?)?;
    if by_z {
        dict.set_item("by_z", array(py, per_z, &[n_designs, nz, k])?)?;
    }
    dict.set_item("valid", array(py, ok, &[n_designs])?)?;
    dict.set_item("errors", errors)?;
    Ok(dict)
}

/// A contiguous view of an array, copied when it is not contiguous.
fn flat<'a, T: Element + Copy>(a: &'a PyReadonlyArrayDyn<'_, T>) -> Cow<'a, [T]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// One part's arrays of a grid: `(singular_values, volume, isotropy, index
/// or None)`.
type PartArrays<'py> = (
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    Option<PyReadonlyArrayDyn<'py, f64>>,
);

/// One part's arrays as slices.
struct Owned<'a> {
    singular_values: Cow<'a, [f64]>,
    volume: Cow<'a, [f64]>,
    isotropy: Cow<'a, [f64]>,
    index: Option<Cow<'a, [f64]>>,
}

impl<'a> Owned<'a> {
    fn of(a: &'a PartArrays<'_>) -> Self {
        Self {
            singular_values: flat(&a.0),
            volume: flat(&a.1),
            isotropy: flat(&a.2),
            index: a.3.as_ref().map(flat),
        }
    }

    fn view(&self) -> PartView<'_> {
        PartView {
            singular_values: &self.singular_values,
            volume: &self.volume,
            isotropy: &self.isotropy,
            index: self.index.as_deref().map_or(Index::None, Index::Stored),
        }
    }
}

/// The reductions of a computed grid (z its first axis) as a dict of
/// `values (K,)`, `by_z (nz, K)` when asked, and the counts `poses`,
/// `reachable`, `reachable_singular`.
#[pyfunction]
#[pyo3(signature = (reachable, singular, trans, rot, by_z=false, threads=None))]
fn grid_summary<'py>(
    py: Python<'py>,
    reachable: PyReadonlyArrayDyn<'py, bool>,
    singular: PyReadonlyArrayDyn<'py, bool>,
    trans: PartArrays<'py>,
    rot: PartArrays<'py>,
    by_z: bool,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let nz = reachable.as_array().shape().first().copied().unwrap_or(1);
    let (reach, sing) = (flat(&reachable), flat(&singular));
    let (t, r) = (Owned::of(&trans), Owned::of(&rot));
    let (tv, rv) = (t.view(), r.view());
    let s = py.detach(|| {
        with_threads(self::threads(threads), || {
            summarize_grid(&reach, &sing, [tv, rv], nz, by_z)
        })?
    })?;
    let d = PyDict::new(py);
    d.set_item("values", s.total.values().to_vec())?;
    if by_z {
        let v: Vec<f64> = s.by_z.iter().flat_map(|z| z.values()).collect();
        d.set_item("by_z", array(py, v, &[nz, REDUCTIONS.len()])?)?;
    }
    d.set_item("poses", s.total.poses)?;
    d.set_item("reachable", s.total.reachable)?;
    d.set_item("reachable_singular", s.total.reachable_singular)?;
    Ok(d)
}

/// Adds the design studies' functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("REDUCTIONS", REDUCTIONS.to_vec())?;
    m.add("ON_INVALID", OnInvalid::names())?;
    m.add_function(wrap_pyfunction!(design_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(design_family, m)?)?;
    m.add_function(wrap_pyfunction!(design_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(design_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(grid_summary, m)?)?;
    Ok(())
}
