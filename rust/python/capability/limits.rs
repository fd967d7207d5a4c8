//! The legs' limits at every pose: joint angles at the base and the
//! platform and the least clearance between two legs, from the legs'
//! segments and joint axes.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;

use super::arrays::{detached, exactly};
use crate::core::capability::limits::{limits_batch, LimitBuffers};
use crate::python::convert::{array, shape_error, values, with_tail};
use crate::python::options::Threads;

/// Joint angles `(..., N, 2)` (base, platform; rad), the least clearance
/// `(...)` (m) and its pair of legs `(..., 2)` (−1 where none): `base`,
/// `platform`, `base_axes`, `platform_axes` `(..., N, 3)` in the base
/// frame, `leg_diameter (N,)`.
#[pyfunction]
#[pyo3(signature = (base, platform, base_axes, platform_axes, leg_diameter, threads=None))]
#[allow(clippy::type_complexity)]
pub(super) fn leg_limits<'py>(
    py: Python<'py>,
    base: PyReadonlyArrayDyn<'py, f64>,
    platform: PyReadonlyArrayDyn<'py, f64>,
    base_axes: PyReadonlyArrayDyn<'py, f64>,
    platform_axes: PyReadonlyArrayDyn<'py, f64>,
    leg_diameter: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
) -> PyResult<(
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<i32>>,
)> {
    let (shape, b) = values(&base)?;
    let (lead, n) = match shape.as_slice() {
        [lead @ .., n, 3] if *n >= 1 => (lead.to_vec(), *n),
        _ => return Err(shape_error("base", "(..., N, 3)", &shape)),
    };
    let p = exactly("platform", &platform, &shape)?;
    let ba = exactly("base_axes", &base_axes, &shape)?;
    let pa = exactly("platform_axes", &platform_axes, &shape)?;
    let dia = exactly("leg_diameter", &leg_diameter, &[n])?;
    let poses: usize = lead.iter().product();
    let (angles, clearance, pair) = detached(py, threads, move || {
        let (mut an, mut cl, mut pr) = (
            vec![0.0; poses * 2 * n],
            vec![0.0; poses],
            vec![0; 2 * poses],
        );
        let out = LimitBuffers {
            angles: &mut an,
            clearance: &mut cl,
            pair: &mut pr,
        };
        limits_batch(n, &b, &p, &ba, &pa, &dia, out).map(|()| (an, cl, pr))
    })?;
    Ok((
        array(py, angles, &with_tail(&lead, &[n, 2]))?,
        array(py, clearance, &lead)?,
        array(py, pair, &with_tail(&lead, &[2]))?,
    ))
}
