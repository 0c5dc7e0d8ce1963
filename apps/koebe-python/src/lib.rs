//! The native half of the `koebe` Python package: numpy arrays in, the library's maps, plain
//! dictionaries out. The Python half (`python/koebe`) converts arrays to the dtypes and memory
//! order this module takes (once), wraps results in picklable objects and documents the API.
//!
//! Every function here validates its arrays before building a mesh, releases the GIL while the
//! library works, and turns every failure (and any panic) into `koebe.KoebeError` or one of its
//! subclasses, carrying the library's own message.

mod arrays;
mod bench;
mod bff;
mod errors;
mod maps;
mod mesh;
mod meshio;
mod progress;
mod register;
mod remesh;
mod reports;
mod route;

use pyo3::prelude::*;

/// The extension module `koebe._native`.
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("KoebeError", py.get_type::<errors::KoebeError>())?;
    m.add("BadInputError", py.get_type::<errors::BadInputError>())?;
    m.add("TopologyError", py.get_type::<errors::TopologyError>())?;
    meshio::register(m)?;
    maps::register(m)?;
    register::register_functions(m)?;
    remesh::register(m)?;
    route::register(m)?;
    m.add_class::<bff::Bff>()?;
    m.add_class::<mesh::Mesh>()?;
    bench::register(m)?;
    Ok(())
}
