//! `koebe annulus MESH -o OUT`: conformal map of a topological annulus onto `{r < |z| < 1}`.
//! The options are those of the job (`koebe_job::options::Annulus`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Annulus>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Annulus)
}
