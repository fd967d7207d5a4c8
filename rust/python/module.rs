//! The `casing._casing` extension module.

use pyo3::prelude::*;

use super::{design, oscillator, parallel_drive};

#[pymodule]
fn _casing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_THREADS", crate::core::batch::pool::MAX_THREADS)?;
    oscillator::register(m)?;
    design::register(m)?;
    parallel_drive::register(m)?;
    Ok(())
}
