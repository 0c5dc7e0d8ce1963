//! `koebe repair IN OUT`: opt-in mesh repair that says what it changed.

use crate::output::{ensure_not_input, load, print_wrote, write_mesh_file};
use anyhow::{Context, Result};
use koebe_mesh::io::WriteOptions;
use koebe_mesh::repair::{repair, RepairOptions, Weld};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Input mesh.
    input: PathBuf,
    /// Output mesh (format by extension).
    output: PathBuf,
    /// Weld vertices closer than this fraction of the bounding-box diagonal (default: only vertices
    /// at exactly the same position are welded).
    #[arg(long)]
    weld_tolerance: Option<f64>,
    /// Do not weld at all (welding can join surfaces that only touch).
    #[arg(long, conflicts_with = "weld_tolerance")]
    no_weld: bool,
    /// Keep only the largest connected component.
    #[arg(long)]
    largest_component: bool,
    /// Write the map from input to output vertex indices (one line per input vertex, -1 if removed).
    #[arg(long)]
    vertex_map: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    let loaded = load(&args.input)?;
    let weld = match (args.no_weld, args.weld_tolerance) {
        (true, _) => Weld::Off,
        (false, Some(tol)) => Weld::Relative(tol),
        (false, None) => Weld::Exact,
    };
    let options = RepairOptions::default()
        .with_weld(weld)
        .with_keep_largest_component(args.largest_component);
    let repaired = repair(&loaded.mesh, &options)?;
    write_mesh_file(&args.output, &repaired.mesh, &WriteOptions::default())?;
    if repaired.report.lines.is_empty() {
        println!("nothing to repair");
    } else {
        for line in &repaired.report.lines {
            println!("{line}");
        }
    }
    if let Some(path) = &args.vertex_map {
        ensure_not_input(path, &[&args.input])?;
        let text: String = repaired
            .vertex_map
            .iter()
            .map(|m| match m {
                Some(i) => format!("{i}\n"),
                None => "-1\n".to_string(),
            })
            .collect();
        std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))?;
    }
    print_wrote(&args.output, &repaired.mesh);
    Ok(())
}
