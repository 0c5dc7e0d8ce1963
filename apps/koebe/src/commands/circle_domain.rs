//! `koebe circle-domain MESH -o OUT`: conformal map of a genus-0 surface with several boundary loops onto a circle domain.
//! The options are those of the job (`koebe_job::options::CircleDomain`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::CircleDomain>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::CircleDomain)
}
