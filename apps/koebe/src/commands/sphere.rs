//! `koebe sphere MESH -o OUT`: conformal map of a closed genus-0 surface onto the unit sphere.
//! The options are those of the job (`koebe_job::options::Sphere`).

use crate::commands::maps::{run_job, MapArgs};
use anyhow::Result;
use koebe_job::{options, Job, MapCommand};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    map: MapArgs,
    #[command(flatten)]
    options: options::Sphere,
    /// Per-vertex distortion overlays: writes `<stem>.angle_error.<ext>` and
    /// `<stem>.log_area_ratio.<ext>` (GIfTI `.shape.gii`/`.gii` or text `.txt`).
    #[arg(long)]
    overlay_out: Option<PathBuf>,
}

/// Runs the job.
pub fn run(args: &Args) -> Result<()> {
    let mut outputs = args.map.outputs();
    outputs.overlay_out = args.overlay_out.clone();
    let command = MapCommand::Sphere(args.options.clone());
    run_job(&Job::new(command, &args.map.mesh, outputs)).map(|_| ())
}
