//! `koebe rectangle MESH (--corners a,b,c,d | --tube) -o OUT`: conformal map of a disk with four corners, or of a tube cut along a seam, onto a rectangle.
//! The options are those of the job (`koebe_job::options::Rectangle`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Rectangle>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Rectangle)
}
