//! Conformal map jobs for Koebe (layer 4): a [`Job`] names a map command, its options, its input
//! and its outputs, and [`Job::run`] does the whole of it: read the mesh (through
//! `koebe_mesh::io`), map it, measure the distortion, draw the pictures, and write every output
//! under a temporary name that is renamed into place only when the job has succeeded. It returns
//! the report, the JSON object the `koebe` program writes with `--report`, and the paths written.
//!
//! The same jobs serve the `koebe` subcommands, the demo table, batch manifests and the Python
//! package, so each map is called in one place. A job serializes to one JSON object:
//!
//! ```
//! use koebe_job::{Job, MapCommand};
//!
//! let job: Job = serde_json::from_str(
//!     r#"{"command": "disk", "input": "face.obj",
//!         "options": {"method": "lscm"},
//!         "outputs": {"map": "out/face.obj", "report": "out/face.json"}}"#,
//! )?;
//! let MapCommand::Disk(options) = &job.command else { unreachable!() };
//! assert_eq!(options.method, koebe_job::options::Method::Lscm);
//! assert_eq!(options.boundary, None); // omitted: the command line's default
//! # Ok::<(), serde_json::Error>(())
//! ```
//!
//! Option names are the command line's long flags with `-` written `_`, values as the command line
//! parses them; output names are the output flags (`map` is `-o`). A [`RunContext`] carries a
//! progress callback and a cancellation flag: raising the flag stops the job at its next step, and
//! nothing it was writing is left behind. [`summary`] gives the lines the `koebe` program prints
//! from a report, [`invariant`] the map's conformal invariant in a phrase (the demo table's column).
//! [`reports`] builds each map's report from the library's result, for callers that run the map
//! themselves (the Python package), so that their reports are the command line's by construction.

mod closed;
mod error;
mod flow;
mod job;
mod measure;
pub mod options;
mod output;
mod pictures;
mod planar;
mod precision;
pub mod register;
pub mod register_images;
mod report;
pub mod reports;
mod ricci;
mod sphere;
mod summary;
mod unused;

pub use error::JobError;
pub use job::{Job, MapCommand, COMMANDS};
pub use output::{ensure_not_input, tagged_path, Outputs};
pub use register::{
    register_meshes, RegisterDomain, RegisterInput, RegisterOptions, RegisterPair, Registered,
};
pub use register_images::{
    register_image_pair, RegisterImagesInput, RegisterImagesOptions, RegisterImagesOutcome,
};
pub use summary::{invariant, summary};

use koebe_mesh::io::ReadLimits;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The step a job is at, for progress displays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Reading the input mesh and its data files.
    Reading,
    /// Computing the map.
    Mapping,
    /// Measuring the distortion and drawing pictures.
    Measuring,
    /// Writing an output.
    Writing,
}

/// One progress event: the stage and what it is working on (the input or the output path).
#[derive(Clone, Copy, Debug)]
pub struct Progress<'a> {
    /// The stage.
    pub stage: Stage,
    /// What the stage works on.
    pub detail: &'a str,
}

/// A progress callback.
pub type ProgressFn = dyn Fn(Progress<'_>) + Send + Sync;

/// What a run may be watched and stopped by: a progress callback (called at every step; must be
/// cheap) and a cancellation flag (checked at every step; when raised the job stops with
/// [`JobError::Cancelled`] and removes what it had staged); and the limits the mesh is read
/// within.
#[derive(Clone, Default)]
pub struct RunContext {
    progress: Option<Arc<ProgressFn>>,
    cancel: Arc<AtomicBool>,
    read_limits: ReadLimits,
}

impl RunContext {
    /// A context with no progress callback and a flag nobody raises.
    pub fn new() -> Self {
        Self::default()
    }

    /// The same context reporting progress to `callback`.
    pub fn with_progress(mut self, callback: Arc<ProgressFn>) -> Self {
        self.progress = Some(callback);
        self
    }

    /// The same context stopped by `flag` (shared with, say, a Ctrl-C handler).
    pub fn with_cancel_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = flag;
        self
    }

    /// The same context reading meshes within `limits` (default: [`ReadLimits::default`]).
    pub fn with_read_limits(mut self, limits: ReadLimits) -> Self {
        self.read_limits = limits;
        self
    }

    /// The limits the input mesh is read within.
    pub fn read_limits(&self) -> &ReadLimits {
        &self.read_limits
    }

    /// The cancellation flag.
    pub fn cancel_flag(&self) -> &Arc<AtomicBool> {
        &self.cancel
    }

    /// Whether the cancellation flag is raised.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Reports `stage` and fails with [`JobError::Cancelled`] if the flag is raised.
    pub(crate) fn checkpoint(&self, stage: Stage, detail: &str) -> Result<(), JobError> {
        if self.is_cancelled() {
            return Err(JobError::Cancelled);
        }
        if let Some(progress) = &self.progress {
            progress(Progress { stage, detail });
        }
        Ok(())
    }
}

/// What a finished job produced.
#[derive(Clone, Debug, PartialEq)]
pub struct JobOutcome {
    /// The report: exactly the JSON the `koebe` program writes with `--report` (also when the job
    /// writes no report file).
    pub report: serde_json::Value,
    /// The files written, in the order written.
    pub written: Vec<PathBuf>,
    /// Things the user should know that did not stop the job (cones of curvature 0, a layout that
    /// does not close), one sentence each.
    pub warnings: Vec<String>,
    /// The distortion of the map as measured: the numbers of the report's distortion fields, also
    /// where JSON cannot hold them (the infinite distortion of a degenerate image face is `null`
    /// in the report).
    pub distortion: Option<koebe_conformal::DistortionReport>,
}
