//! `koebe convert IN OUT`: format conversion by extension.

use crate::output::{ensure_not_input, load, print_wrote, write_mesh_file};
use anyhow::Result;
use koebe_mesh::io::WriteOptions;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Input mesh.
    input: PathBuf,
    /// Output mesh; the format follows the extension (`.obj`, `.off`, `.ply`, `.gii`, `.surf.gii`, `.gz`).
    output: PathBuf,
    /// Write PLY as ASCII instead of binary.
    #[arg(long)]
    ascii: bool,
}

pub fn run(args: &Args) -> Result<()> {
    ensure_not_input(&args.output, &[&args.input])?;
    let loaded = load(&args.input)?;
    let options = WriteOptions {
        uv: loaded.uv.as_deref(),
        ply_ascii: args.ascii,
        ..Default::default()
    };
    write_mesh_file(&args.output, &loaded.mesh, &options)?;
    print_wrote(&args.output, &loaded.mesh);
    Ok(())
}
