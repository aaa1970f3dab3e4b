//! The compiled module `caplan._core`: thin wrappers over the pure Rust functions.

mod convert;
mod detach;
mod dynamic;
mod errors;
mod navigation;
mod options;
mod plan;

use pyo3::prelude::*;

#[pymodule]
fn _core(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_class::<options::PyPlanOptions>()?;
    plan::register(module)?;
    dynamic::register(module)?;
    navigation::register(module)?;
    module.add("CaplanError", py.get_type::<errors::CaplanError>())?;
    module.add("InvalidMapError", py.get_type::<errors::InvalidMapError>())?;
    module.add("EndpointError", py.get_type::<errors::EndpointError>())?;
    module.add("ParameterError", py.get_type::<errors::ParameterError>())?;
    Ok(())
}
