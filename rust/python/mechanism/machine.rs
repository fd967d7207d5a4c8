//! The `Machine` handle of the general machine model (`core::mechanism`):
//! a machine of any kind, built from per-leg arrays and guides and
//! validated once on construction, then passed to every call.

use std::sync::Arc;

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::core::choice::Choice;
use crate::core::mechanism::{Guide, Inputs, Kind, Leg, Machine};
use crate::python::convert::{shape_error, shape_str, values};
use crate::python::options::Opt;

/// A guide as Python gives it: `(anchor, direction, stroke, max_rate,
/// legs (0-based), position)`.
type GuideTuple = ([f64; 3], [f64; 3], [f64; 2], f64, Vec<usize>, f64);

/// A validated machine (`casing.Mechanism` holds one).
#[pyclass(module = "casing._casing", name = "Machine", frozen)]
pub struct PyMachine {
    pub(super) inner: Arc<Machine>,
}

/// An `(n, k)` array's rows, `name` in errors.
fn table_of<const K: usize>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    n: usize,
) -> PyResult<Vec<[f64; K]>> {
    if a.shape() != [n, K] {
        return Err(shape_error(name, &shape_str(&[n, K]), a.shape()));
    }
    let (_, v) = values(a)?;
    Ok(v.chunks_exact(K)
        .map(|c| {
            let mut r = [0.0; K];
            r.copy_from_slice(c);
            r
        })
        .collect())
}

#[pymethods]
impl PyMachine {
    /// A machine of `kind` from per-leg arrays `base (N, 3)`, `platform
    /// (N, 3)`, `stroke (N, 2)`, `max_rate (N,)`, `axes (N, 3)` (3-RPS
    /// only) and guides. Errors name the field and the 0-based leg.
    #[new]
    #[pyo3(signature = (kind, base, platform, stroke, max_rate, axes=None, guides=Vec::new()))]
    fn new(
        kind: Opt<Kind>,
        base: PyReadonlyArrayDyn<'_, f64>,
        platform: PyReadonlyArrayDyn<'_, f64>,
        stroke: PyReadonlyArrayDyn<'_, f64>,
        max_rate: PyReadonlyArrayDyn<'_, f64>,
        axes: Option<PyReadonlyArrayDyn<'_, f64>>,
        guides: Vec<GuideTuple>,
    ) -> PyResult<Self> {
        let kind = kind.0;
        let n = kind.legs();
        let base = table_of::<3>("base", &base, n)?;
        let platform = table_of::<3>("platform", &platform, n)?;
        let stroke = table_of::<2>("stroke", &stroke, n)?;
        if max_rate.shape() != [n] {
            return Err(shape_error("max_rate", &shape_str(&[n]), max_rate.shape()));
        }
        let (_, rate) = values(&max_rate)?;
        let legs = (0..n)
            .map(|i| Leg {
                base: base[i],
                platform: platform[i],
                stroke: stroke[i],
                max_rate: rate[i],
            })
            .collect();
        let axes = match axes {
            Some(a) => table_of::<3>("axes", &a, n)?,
            None => Vec::new(),
        };
        let guides = guides
            .into_iter()
            .map(
                |(anchor, direction, stroke, max_rate, legs, position)| Guide {
                    anchor,
                    direction,
                    stroke,
                    max_rate,
                    legs,
                    position,
                },
            )
            .collect();
        Ok(Self {
            inner: Arc::new(Machine::new(kind, legs, guides, axes)?),
        })
    }

    /// The kind's name.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }

    /// The task coordinates' names.
    #[getter]
    fn names(&self) -> Vec<&'static str> {
        self.inner.kind().names().to_vec()
    }

    /// Their units.
    #[getter]
    fn units(&self) -> Vec<&'static str> {
        self.inner.kind().units().to_vec()
    }

    /// The number of inputs for `inputs` (`"legs"` or `"with-guides"`).
    fn inputs(&self, inputs: Opt<Inputs>) -> usize {
        self.inner.inputs(inputs.0)
    }
}
