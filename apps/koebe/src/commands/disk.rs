//! `koebe disk MESH [--method M] -o OUT`: conformal map of a topological disk to the plane (Tutte, harmonic, LSCM, SCP, BFF).
//! The options are those of the job (`koebe_job::options::Disk`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Disk>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Disk)
}
