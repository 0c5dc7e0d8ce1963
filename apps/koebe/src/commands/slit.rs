//! `koebe slit MESH --kind KIND -o OUT`: conformal map of a genus-0 surface with several boundary loops onto a circular or parallel slit domain.
//! The options are those of the job (`koebe_job::options::Slit`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Slit>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Slit)
}
