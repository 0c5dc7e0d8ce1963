//! `koebe flatten MESH --cones CONES -o OUT`: a flat metric with few cone singularities, cut through the cones and laid out.
//! The options are those of the job (`koebe_job::options::Flatten`).

use crate::commands::maps::CommandArgs;
use koebe_job::{options, MapCommand};

/// The mesh, the outputs and the options.
pub type Args = CommandArgs<options::Flatten>;

/// Runs the job.
pub fn run(args: &Args) -> anyhow::Result<()> {
    args.run(MapCommand::Flatten)
}
