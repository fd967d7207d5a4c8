//! The oscillator's measures over a batch of poses (lengths, flags and
//! both parts' singular values, volume and isotropy, into new arrays or
//! `out=`) and the manipulability ellipsoid at one pose.

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::geometry::{geometry, GeometryArrays};
use super::grid_out::OutArrays;
use super::poses::over_poses;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::batched::no_l5;
use crate::core::oscillator::grid_out::MEASURES;
use crate::core::oscillator::measures::{ellipsoid_at, Inputs, Part};
use crate::core::oscillator::sweep::{sweep_inputs, MeasureBuffers, PartBuffers, PoseList, WithL5};
use crate::core::oscillator::{Constraint, Pose};
use crate::core::Result;
use crate::python::convert::{array, vector, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{Opt, Threads};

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
pub(super) fn manipulability<'py>(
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
pub(super) fn ellipsoid<'py>(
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
        return Err(no_l5().into());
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
