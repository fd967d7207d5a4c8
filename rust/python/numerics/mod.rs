//! Python entry points for the shared numerics (`core::numerics`), for
//! tests and tools: the SVD over a batch ([`svd_batch`]).

mod svd_batch;

use pyo3::prelude::*;

/// Adds the shared numerics' functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(svd_batch::svd3_values, m)?)?;
    Ok(())
}
