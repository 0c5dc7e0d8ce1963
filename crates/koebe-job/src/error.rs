//! The one error type of a job: every failure below keeps its own type as the source.

use koebe_conformal::flow::FlowError;
use koebe_conformal::ConformalError;
use koebe_discrete::intrinsic::IntrinsicError;
use koebe_discrete::DiscreteError;
use koebe_mesh::io::{IoError, VertexFileError};
use koebe_mesh::MeshError;
use koebe_viz::VizError;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a job could not be done. Library errors keep their type (reach them with
/// [`std::error::Error::source`] or by matching); the job's own checks name the option, file or
/// line at fault.
#[derive(Debug, Error)]
pub enum JobError {
    /// The `command` of a serialized job is not a map command.
    #[error("unknown command '{0}': expected one of {commands}", commands = crate::COMMANDS.join(", "))]
    UnknownCommand(String),
    /// The options of a serialized job do not fit its command (an unknown option, a value of
    /// the wrong kind).
    #[error("options of {command}: {source}")]
    Options {
        /// The command.
        command: &'static str,
        /// What serde found wrong.
        source: serde_json::Error,
    },
    /// The job names the wrong number of inputs for its command.
    #[error("{command} takes {expected} input file(s), the job names {found}")]
    InputCount {
        /// The command.
        command: &'static str,
        /// How many inputs it takes.
        expected: usize,
        /// How many the job names.
        found: usize,
    },
    /// An option has a value the command cannot use (`option` by its long name).
    #[error("--{option}: {reason}")]
    InvalidOption {
        /// The option, as on the command line (`corners`, `cones`).
        option: &'static str,
        /// What is wrong with the value.
        reason: String,
    },
    /// The job asks for an output its command does not make.
    #[error("{command} does not write {output}: {reason}")]
    UnsupportedOutput {
        /// The command.
        command: &'static str,
        /// The output, by its long name.
        output: &'static str,
        /// Why not.
        reason: &'static str,
    },
    /// An output path names one of the job's inputs.
    #[error("output {} is the input file; choose another output path (Koebe never overwrites its input)", output.display())]
    OverwritesInput {
        /// The output path.
        output: PathBuf,
    },
    /// The input mesh could not be read.
    #[error("{}", read_message(path, source))]
    ReadMesh {
        /// The mesh file.
        path: PathBuf,
        /// The reader's error (it names the file and line).
        source: IoError,
    },
    /// The surface does not have the topology the command needs.
    #[error("{needs}; {input} has {found}{hint}")]
    Topology {
        /// What the command needs (a sentence naming the command).
        needs: String,
        /// The input's name.
        input: String,
        /// What the surface is.
        found: String,
        /// Which command or option fits it instead (empty, or starting with `; ` or ` (`).
        hint: String,
    },
    /// The map did not reach its goal (a flow that did not converge, or a map whose scales
    /// double precision cannot hold).
    #[error("{0}")]
    NotConverged(String),
    /// A step of the job failed; `context` says which (for example `annulus map of face.obj`).
    #[error("{context}")]
    Context {
        /// The step and the input it ran on.
        context: String,
        /// What went wrong in it.
        source: Box<JobError>,
    },
    /// The cancellation flag of the run was raised; no output was left behind.
    #[error("cancelled")]
    Cancelled,
    /// A file system operation failed on `path`.
    #[error("cannot {action} {}: {source}", path.display())]
    Os {
        /// What was being done (`write`, `create directory`, `rename`).
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Reading or writing a mesh or overlay failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A file of vertex data (cones, curvatures, landmarks, boundary rows) is malformed.
    #[error(transparent)]
    VertexFile(#[from] VertexFileError),
    /// The mesh is not valid for the map.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A conformal map failed.
    #[error(transparent)]
    Conformal(#[from] ConformalError),
    /// A curvature flow failed.
    #[error(transparent)]
    Flow(#[from] FlowError),
    /// A discrete operator failed.
    #[error(transparent)]
    Discrete(#[from] DiscreteError),
    /// An intrinsic triangulation could not be built.
    #[error(transparent)]
    Intrinsic(#[from] IntrinsicError),
    /// A registration failed (a landmark refused, a surface of the wrong topology).
    #[error(transparent)]
    Qc(#[from] koebe_qc::QcError),
    /// A picture could not be drawn or encoded.
    #[error(transparent)]
    Viz(#[from] VizError),
    /// A job or report could not be (de)serialized.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// The reader's errors name the file (and line): say "the mesh" then, else name the file.
fn read_message(path: &Path, source: &IoError) -> String {
    let shown = path.display().to_string();
    if source.to_string().contains(&shown) {
        "cannot read the mesh".to_string()
    } else {
        format!("cannot read {shown}")
    }
}

/// Adds a step to an error: `result.context(|| format!("annulus map of {label}"))`.
pub(crate) trait Context<T> {
    /// Wraps the error in [`JobError::Context`] with the message `context()`.
    fn context(self, context: impl FnOnce() -> String) -> Result<T, JobError>;
}

impl<T, E: Into<JobError>> Context<T> for Result<T, E> {
    fn context(self, context: impl FnOnce() -> String) -> Result<T, JobError> {
        self.map_err(|e| JobError::Context {
            context: context(),
            source: Box::new(e.into()),
        })
    }
}
