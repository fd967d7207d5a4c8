//! The oscillator's geometry as Python passes it (the arrays of a
//! `Geometry`, l5's among them), built into the core's and checked once,
//! errors naming the field and the actuator; and a core geometry back as
//! the keyword arguments of the Python `Geometry`.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::core::oscillator::{Geometry, L5};
use crate::python::convert::{fixed, vector};
use crate::python::errors::{ArgShape, Locate};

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
pub(super) fn validate_l5(l5_arrays: L5Arrays<'_>) -> PyResult<()> {
    l5_of(&l5_arrays).map(|_| ())
}

/// Checks a geometry; raises `ValueError` naming the field and actuator.
#[pyfunction]
pub(super) fn validate_geometry(geometry_arrays: GeometryArrays<'_>) -> PyResult<()> {
    geometry(&geometry_arrays).map(|_| ())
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
