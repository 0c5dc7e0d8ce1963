//! `koebe ricci MESH --target TARGET -o OUT`: a curvature flow to a prescribed curvature (Yamabe or circle packing), laid out.
//! The options are those of the job (`koebe_job::options::Ricci`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Ricci>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Ricci)
}
