//! `koebe convert IN OUT`: format conversion by extension.

use crate::output::{create_parent, ensure_not_input, load};
use anyhow::{Context, Result};
use koebe_mesh::io::{write_mesh, WriteOptions};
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
    create_parent(&args.output)?;
    let options = WriteOptions {
        uv: loaded.uv.as_deref(),
        ply_ascii: args.ascii,
        ..Default::default()
    };
    write_mesh(&args.output, &loaded.mesh, &options)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "wrote {} ({} vertices, {} faces)",
        args.output.display(),
        loaded.mesh.vertex_count(),
        loaded.mesh.face_count()
    );
    Ok(())
}
