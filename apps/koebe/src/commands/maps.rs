//! What the map commands share: the input and output flags, and the run of their job.

use crate::output::read_limits;
use anyhow::Result;
use koebe_job::{Job, JobError, JobOutcome, MapCommand, Outputs, RunContext};
use std::path::PathBuf;

/// The input mesh and the outputs of a map command (`#[command(flatten)]` into its arguments).
#[derive(clap::Args)]
pub struct MapArgs {
    /// The input mesh (OBJ, OFF, PLY, STL, GIfTI, FreeSurfer; `.gz` allowed), of the kind of
    /// surface the command maps.
    pub mesh: PathBuf,
    /// Output: the map. A planar map as OBJ (the surface with one `vt` per vertex), PLY (with
    /// `u`, `v`) or CSV (`vertex,u,v`); a sphere map as GIfTI (`.surf.gii`, same vertex order as
    /// the input), OBJ or PLY.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Picture of the map's domain (the layout coloured by distortion or textured with the
    /// domain's own grid; the sphere from two opposite sides).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Shaded picture of the surface with the domain's texture pulled back through the map.
    #[arg(long)]
    pub render: Option<PathBuf>,
    /// JSON report of the map, its conformal invariants and its distortion.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

impl MapArgs {
    /// The job's outputs.
    pub fn outputs(&self) -> Outputs {
        Outputs {
            map: Some(self.output.clone()),
            png: self.png.clone(),
            render: self.render.clone(),
            report: self.report.clone(),
            overlay_out: None,
        }
    }
}

/// Runs `command` on the mesh of `args`, writing the outputs of `args`.
pub fn run(command: MapCommand, args: &MapArgs) -> Result<()> {
    run_job(&Job::new(command, &args.mesh, args.outputs())).map(|_| ())
}

/// Runs `job` within the reading limits of the environment, prints its warnings (to standard
/// error), its summary and the files written.
pub fn run_job(job: &Job) -> Result<JobOutcome> {
    let context = RunContext::new().with_read_limits(read_limits()?);
    let outcome = job.run(&context).map_err(with_limit_hint)?;
    for warning in &outcome.warnings {
        eprintln!("koebe: warning: {warning}");
    }
    for line in koebe_job::summary(&job.command, &outcome) {
        println!("{line}");
    }
    for path in &outcome.written {
        println!("  wrote {}", path.display());
    }
    Ok(outcome)
}

/// A mesh beyond a reading limit: the error says which environment variable raises it.
pub(crate) fn with_limit_hint(err: JobError) -> anyhow::Error {
    let hint = match &err {
        JobError::ReadMesh { source, .. } => crate::output::limit_variable(&source.to_string()),
        _ => None,
    };
    let err = anyhow::Error::new(err);
    match hint {
        Some(variable) => err.context(format!("set {variable} to raise the limit")),
        None => err,
    }
}

/// The arguments of a map command: the mesh and the outputs, then the options of the command's
/// job.
#[derive(clap::Args)]
pub struct CommandArgs<O: clap::Args> {
    #[command(flatten)]
    pub map: MapArgs,
    #[command(flatten)]
    pub options: O,
}

impl<O: clap::Args + Clone> CommandArgs<O> {
    /// Runs the job `command(options)` on the mesh, writing the outputs.
    pub fn run(&self, command: fn(O) -> MapCommand) -> Result<()> {
        run(command(self.options.clone()), &self.map)
    }
}
