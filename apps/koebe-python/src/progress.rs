//! The `progress=` callback: a Python callable `progress(stage, fraction)` told where a call is.
//!
//! The library itself has no progress reports yet, so the stages are those of a call: `"map"`
//! (0.0) before the map starts, `"measure"` (a fraction when the map is done) before the distortion
//! pass, and `"done"` (1.0). The callable runs with the GIL held; if it raises, the call stops at
//! that point and the exception propagates (cancellation).

use crate::errors::Failure;
use pyo3::prelude::*;

/// An optional progress callable, usable from the thread that released the GIL.
pub struct Progress(Option<Py<PyAny>>);

impl Progress {
    /// Wraps the `progress=` argument (`None`: no reports).
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        Self(callback)
    }

    /// Tells the callable that the call reached `stage` at `fraction` of its work.
    pub fn report(&self, stage: &str, fraction: f64) -> Result<(), Failure> {
        let Some(callback) = &self.0 else {
            return Ok(());
        };
        Python::attach(|py| callback.call1(py, (stage, fraction)).map(|_| ()))
            .map_err(Failure::Python)
    }
}
