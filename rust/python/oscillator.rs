//! Python entry points for the oscillator's kinematics (SPEC 1.1–1.4).

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, geometry, rows, values, with_tail, GeometryArrays};
use super::errors::{to_py, ArgShape};
use crate::core::batch::{inverse_kinematics_batch, jacobians_batch, JacobianBuffers};
use crate::core::kinematics::{rotation_of, M3};
use crate::core::parallel::{with_threads, DEFAULT_CHUNK};
use crate::core::pose::Pose;
use crate::core::{Constraint, Error};

fn pose_shapes(lead: &[usize]) -> (Vec<usize>, &'static str) {
    (with_tail(lead, &[4]), "poses")
}

/// A core error about `poses` of leading shape `lead`, as a Python exception.
pub(super) fn map_pose_error(e: Error, lead: &[usize]) -> PyErr {
    let (full, name) = pose_shapes(lead);
    to_py(
        e,
        &[ArgShape {
            name,
            shape: &full,
            row: 4,
        }],
    )
}

/// Checks a geometry; raises `ValueError` naming the field and actuator.
#[pyfunction]
pub fn validate_geometry(geometry_arrays: GeometryArrays<'_>) -> PyResult<()> {
    geometry(&geometry_arrays).map(|_| ())
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` for arrays of one shape `S`: `S + (3, 3)`.
#[pyfunction]
pub fn rotation<'py>(
    py: Python<'py>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (shape, r) = values(&roll);
    let (shape_p, p) = values(&pitch);
    let (shape_y, y) = values(&yaw);
    if shape_p != shape || shape_y != shape {
        return Err(pyo3::exceptions::PyValueError::new_err(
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
            return Err(to_py(
                e,
                &[ArgShape {
                    name,
                    shape: &shape,
                    row: 1,
                }],
            ));
        }
    }
    let out = py.detach(move || {
        let mut out = Vec::with_capacity(9 * r.len());
        for ((&roll, &pitch), &yaw) in r.iter().zip(&p).zip(&y) {
            let m: M3<f64> = rotation_of(&Pose::new(0.0, roll, pitch, yaw).trig());
            out.extend(m.iter().flatten());
        }
        out
    });
    array(py, out, &with_tail(&shape, &[3, 3]))
}

/// Actuator lengths `(..., 4)` for poses `(..., 4)`.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, threads=None))]
pub fn inverse_kinematics<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let geo = geometry(&geometry_arrays)?;
    let (lead, p) = rows::<4>("poses", &poses)?;
    let result = py.detach(move || {
        let mut lengths = vec![0.0; 4 * p.len()];
        with_threads(threads, || {
            inverse_kinematics_batch(&geo, &p, &mut lengths, DEFAULT_CHUNK)
        })
        .and_then(|r| r)
        .map(|()| lengths)
    });
    let lengths = result.map_err(|e| map_pose_error(e, &lead))?;
    array(py, lengths, &with_tail(&lead, &[4]))
}

/// Every Jacobian of SPEC 1.4 for poses `(..., 4)`, as a dict of arrays.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, constraint="exact", threads=None))]
pub fn jacobians<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    constraint: &str,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let constraint = Constraint::parse(constraint).map_err(|e| to_py(e, &[]))?;
    let (lead, p) = rows::<4>("poses", &poses)?;
    let n = p.len();
    let result = py.detach(move || {
        let mut j_b = vec![0.0; 24 * n];
        let mut g = vec![0.0; 24 * n];
        let mut j_omega = vec![0.0; 16 * n];
        let mut j_v = vec![0.0; 16 * n];
        let mut j_t = vec![0.0; 12 * n];
        let mut j_r = vec![0.0; 12 * n];
        let mut lengths = vec![0.0; 4 * n];
        let mut rcond = vec![0.0; n];
        let mut singular = vec![false; n];
        let out = JacobianBuffers {
            j_b: &mut j_b,
            g: &mut g,
            j_omega: &mut j_omega,
            j_v: &mut j_v,
            j_t: &mut j_t,
            j_r: &mut j_r,
            lengths: &mut lengths,
            rcond: &mut rcond,
            singular: &mut singular,
        };
        with_threads(threads, || {
            jacobians_batch(&geo, &p, constraint, out, DEFAULT_CHUNK)
        })
        .and_then(|r| r)
        .map(|()| (j_b, g, j_omega, j_v, j_t, j_r, lengths, rcond, singular))
    });
    let (j_b, g, j_omega, j_v, j_t, j_r, lengths, rcond, singular) =
        result.map_err(|e| map_pose_error(e, &lead))?;
    let d = PyDict::new(py);
    d.set_item("J_b", array(py, j_b, &with_tail(&lead, &[4, 6]))?)?;
    d.set_item("G", array(py, g, &with_tail(&lead, &[6, 4]))?)?;
    d.set_item("J_omega", array(py, j_omega, &with_tail(&lead, &[4, 4]))?)?;
    d.set_item("J_v", array(py, j_v, &with_tail(&lead, &[4, 4]))?)?;
    d.set_item("J_T", array(py, j_t, &with_tail(&lead, &[3, 4]))?)?;
    d.set_item("J_R", array(py, j_r, &with_tail(&lead, &[3, 4]))?)?;
    d.set_item("lengths", array(py, lengths, &with_tail(&lead, &[4]))?)?;
    d.set_item("rcond", array(py, rcond, &lead)?)?;
    d.set_item("singular", array(py, singular, &lead)?)?;
    Ok(d)
}
