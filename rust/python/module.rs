//! The `casing._casing` extension module.

use pyo3::prelude::*;

use super::{capability, mechanism, numerics, oscillator, parallel_drive};

#[pymodule]
fn _casing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_THREADS", crate::core::batch::pool::MAX_THREADS)?;
    // The instruction-set path the batched kernels run (fixed for the
    // process, CASING_ISA read here), and every path this CPU supports.
    let isa = crate::core::numerics::dispatch::Isa::active();
    m.add("ISA", isa.name())?;
    let supported: Vec<&str> = crate::core::numerics::dispatch::Isa::ALL
        .into_iter()
        .filter(|i| i.supported())
        .map(|i| i.name())
        .collect();
    m.add("ISA_SUPPORTED", supported)?;
    oscillator::register(m)?;
    capability::register(m)?;
    parallel_drive::register(m)?;
    mechanism::register(m)?;
    numerics::register(m)?;
    Ok(())
}
