//! The exception hierarchy and the translation of the library's errors into it.
//!
//! `KoebeError` (a `ValueError`) is raised for every failure; `BadInputError` for arrays, options
//! and geometry the call cannot use, `TopologyError` for a mesh whose topology does not fit the map.
//! The message is the library error's own text, so it names the vertex, face, file or line at
//! fault exactly as the command line does.

use crate::progress::Raised;
use koebe_conformal::flow::FlowError;
use koebe_conformal::ConformalError;
use koebe_job::JobError;
use koebe_mesh::io::IoError;
use koebe_mesh::MeshError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

pyo3::create_exception!(
    koebe,
    KoebeError,
    PyValueError,
    "A Koebe call failed; the message says why (the library's own text, naming the element at fault)."
);
pyo3::create_exception!(
    koebe,
    BadInputError,
    KoebeError,
    "An array, option or geometry that the call cannot use (wrong shape, index out of range, NaN, \
     zero-area face, unknown option value, ...)."
);
pyo3::create_exception!(
    koebe,
    TopologyError,
    KoebeError,
    "A mesh whose topology does not fit the map (for example a disk map asked of a torus)."
);

/// A failure of a call, classified for the exception it becomes.
#[derive(Debug)]
pub enum Failure {
    /// Bad arrays, options or geometry: `BadInputError`.
    BadInput(String),
    /// The mesh's topology does not fit: `TopologyError`.
    Topology(String),
    /// Anything else (a solve that failed, a file that cannot be written): `KoebeError`.
    Other(String),
    /// A Python exception raised by a callback, passed on unchanged.
    Python(PyErr),
}

impl Failure {
    /// A bad-input failure with this message.
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self::BadInput(message.into())
    }

    /// The same kind of failure told by `message` (an outer error's text, naming the step, around
    /// the inner error this failure was made from); a callback's exception stays as it is.
    pub fn retold(self, message: String) -> Self {
        match self {
            Self::BadInput(_) => Self::BadInput(message),
            Self::Topology(_) => Self::Topology(message),
            Self::Other(_) => Self::Other(message),
            Self::Python(e) => Self::Python(e),
        }
    }

    /// The same failure with its message after `context: ` (as the command line says which step
    /// failed).
    pub fn with_context(self, context: &str) -> Self {
        match self {
            Self::BadInput(m) => Self::BadInput(format!("{context}: {m}")),
            Self::Topology(m) => Self::Topology(format!("{context}: {m}")),
            Self::Other(m) => Self::Other(format!("{context}: {m}")),
            Self::Python(e) => Self::Python(e),
        }
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        match f {
            Failure::BadInput(m) => BadInputError::new_err(m),
            Failure::Topology(m) => TopologyError::new_err(m),
            Failure::Other(m) => KoebeError::new_err(m),
            Failure::Python(e) => e,
        }
    }
}

impl From<PyErr> for Failure {
    fn from(e: PyErr) -> Self {
        Self::Python(e)
    }
}

impl From<MeshError> for Failure {
    fn from(e: MeshError) -> Self {
        let message = e.to_string();
        match e {
            MeshError::NonManifoldEdge { .. }
            | MeshError::NonManifoldVertex { .. }
            | MeshError::InconsistentOrientation { .. }
            | MeshError::Topology(_) => Self::Topology(message),
            _ => Self::BadInput(message),
        }
    }
}

impl From<ConformalError> for Failure {
    fn from(e: ConformalError) -> Self {
        let message = e.to_string();
        match e {
            ConformalError::Topology { .. } => Self::Topology(message),
            ConformalError::Mesh(inner) => Self::from(inner).retold(message),
            ConformalError::NonFiniteVertex { .. }
            | ConformalError::DegenerateFace { .. }
            | ConformalError::CountMismatch { .. }
            | ConformalError::InvalidVertex { .. }
            | ConformalError::InvalidArgument(_)
            | ConformalError::UnfillableHole { .. }
            | ConformalError::SingularTransportHessian { .. }
            | ConformalError::Form(_)
            | ConformalError::Intrinsic(_)
            | ConformalError::GaussBonnet { .. }
            | ConformalError::GaussBonnetTarget { .. } => Self::BadInput(message),
            ConformalError::NonFiniteResult { .. }
            | ConformalError::Linalg(_)
            | ConformalError::Discrete(_) => Self::Other(message),
        }
    }
}

impl From<IoError> for Failure {
    fn from(e: IoError) -> Self {
        match e {
            IoError::Os { .. } => Self::Other(e.to_string()),
            _ => Self::BadInput(e.to_string()),
        }
    }
}

impl From<JobError> for Failure {
    /// The command line's one-line message (the error and its causes, each once), classified by
    /// the innermost error that says what was wrong.
    fn from(e: JobError) -> Self {
        let message = one_line(&e);
        classify(e).retold(message)
    }
}

/// The failure kind of a job error (its message is replaced by the caller).
fn classify(e: JobError) -> Failure {
    match e {
        JobError::Context { source, .. } => classify(*source),
        JobError::Topology { .. } => Failure::Topology(String::new()),
        JobError::InvalidOption { .. }
        | JobError::Options { .. }
        | JobError::VertexFile(_)
        | JobError::ReadMesh { .. } => Failure::BadInput(String::new()),
        JobError::Io(io) => Failure::from(io),
        JobError::Mesh(mesh) => Failure::from(mesh),
        JobError::Conformal(conformal) => Failure::from(conformal),
        JobError::Flow(flow) => match flow {
            FlowError::GaussBonnet { .. }
            | FlowError::InvalidTarget { .. }
            | FlowError::CountMismatch { .. }
            | FlowError::InvalidArgument(_) => Failure::BadInput(String::new()),
            FlowError::Mesh(mesh) => Failure::from(mesh),
            FlowError::Conformal(conformal) => Failure::from(conformal),
            _ => Failure::Other(String::new()),
        },
        _ => Failure::Other(String::new()),
    }
}

/// An error and its causes in one line, each cause once (as the `koebe` program prints them).
fn one_line(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let text = c.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
        cause = c.source();
    }
    message
}

/// Runs `work`, turning a panic into a `KoebeError` (never an abort of the interpreter, never
/// pyo3's `PanicException`, which is not an `Exception`), and the unwinding of a progress
/// callable that raised ([`Raised`]) into its exception.
pub fn guarded<T>(work: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(work)) {
        Ok(result) => result,
        Err(payload) => {
            let payload = match payload.downcast::<Raised>() {
                Ok(raised) => return Err(Failure::Python(raised.0)),
                Err(other) => other,
            };
            let text = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown cause".to_string());
            Err(Failure::Other(format!(
                "internal error (please report): {text}"
            )))
        }
    }
}
