//! Python entry points for the casing oscillator (docs/model.md), one file
//! per concern as in `core::oscillator`: the geometry arrays and their
//! checks ([`geometry`]), the poses of a batch call ([`poses`]), rotation
//! and inverse kinematics ([`kinematics`]), the batch Jacobians
//! ([`jacobians`]), measures and ellipsoids ([`measures`]), the
//! manipulability grid ([`grid`]) with its field names ([`fields`]) and
//! caller-given arrays ([`grid_out`]), forward kinematics ([`forward`]),
//! the best l5 ([`redundancy`]) and the design studies ([`design`]); this
//! file registers them and the oscillator's defaults. The files use each
//! other in that order, never this one.

mod design;
mod fields;
mod forward;
mod geometry;
mod grid;
mod grid_out;
mod jacobians;
mod kinematics;
mod measures;
mod poses;
mod redundancy;

use pyo3::prelude::*;

use crate::core::choice::Choice;
use crate::core::oscillator::fields::{Fields, NormalizeOver};
use crate::core::oscillator::forward::{DEFAULT_MAX_ITER, DEFAULT_TOL};
use crate::core::oscillator::geometry::{DEFAULT_AXES, NEUTRAL_POSE};
use crate::core::oscillator::jacobian::SINGULAR_RCOND;
use crate::core::oscillator::kinematics::ZERO_LENGTH;
use crate::core::oscillator::measures::{Inputs, Part};
use crate::core::oscillator::redundancy::{Objective, DEFAULT_SAMPLES, TOLERANCE as L5_TOLERANCE};
use crate::core::oscillator::{Constraint, Geometry};

/// Adds the oscillator's functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("ZERO_LENGTH", ZERO_LENGTH)?;
    m.add(
        "DEFAULT_GEOMETRY",
        geometry::geometry_dict(py, &Geometry::default_oscillator())?,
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
    m.add_function(wrap_pyfunction!(geometry::validate_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::validate_l5, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::rotation, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::inverse_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(jacobians::jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(measures::manipulability, m)?)?;
    m.add_function(wrap_pyfunction!(measures::ellipsoid, m)?)?;
    m.add_function(wrap_pyfunction!(grid::grid_bytes_per_pose, m)?)?;
    m.add_function(wrap_pyfunction!(grid::manipulability_grid, m)?)?;
    m.add_function(wrap_pyfunction!(redundancy::best_l5, m)?)?;
    m.add_function(wrap_pyfunction!(forward::forward_kinematics, m)?)?;
    design::register(m)?;
    Ok(())
}
