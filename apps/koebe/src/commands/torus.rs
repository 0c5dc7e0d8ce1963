//! `koebe torus MESH -o OUT`: conformal map of a closed genus-1 surface onto a flat torus `C / (Z + tau Z)`.
//! The options are those of the job (`koebe_job::options::Torus`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Torus>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Torus)
}
