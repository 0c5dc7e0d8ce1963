//! `koebe hyperbolic MESH -o OUT`: conformal map of a closed surface of genus at least 2 onto its fundamental polygon in the Poincare disk.
//! The options are those of the job (`koebe_job::options::Hyperbolic`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Hyperbolic>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Hyperbolic)
}
