//! Reading inputs and writing outputs safely: nothing the user gave is overwritten.

use anyhow::{Context, Result};
use koebe_mesh::io::{read_mesh_with_limits, LoadedMesh, ReadLimits};
use std::path::Path;

/// Reads a mesh that lies in the xy plane (every z exactly 0), with its points; for a vertex off
/// the plane, an error naming the file, the vertex and its z, then `why` (what needs the plane).
pub fn load_planar(path: &Path, why: &str) -> Result<(koebe_mesh::TriMesh, Vec<[f64; 2]>)> {
    let mesh = load(path)?.mesh;
    if let Some(v) = mesh.positions().iter().position(|p| p[2] != 0.0) {
        anyhow::bail!(
            "{}: vertex {v} has z = {}; {why}",
            path.display(),
            mesh.position(v)[2]
        );
    }
    let points = mesh.positions().iter().map(|p| [p[0], p[1]]).collect();
    Ok((mesh, points))
}

/// Reads a mesh within [`read_limits`], with the file name in the error.
pub fn load(path: &Path) -> Result<LoadedMesh> {
    let limits = read_limits()?;
    read_mesh_with_limits(path, &limits).map_err(|err| {
        // The reader's errors name the file (and line); say it once.
        let shown = path.display().to_string();
        let text = err.to_string();
        let err = anyhow::Error::new(err);
        let err = if text.contains(&shown) {
            err.context("cannot read the mesh")
        } else {
            err.context(format!("cannot read {shown}"))
        };
        match limit_variable(&text) {
            Some(variable) => err.context(format!("set {variable} to raise the limit")),
            None => err,
        }
    })
}

/// The environment variable that raises the reading limit a reader's message `text` names.
pub fn limit_variable(text: &str) -> Option<&'static str> {
    LIMIT_VARIABLES
        .iter()
        .find(|(field, _)| text.contains(field))
        .map(|&(_, variable)| variable)
}

/// The reading limit each environment variable raises: the field of [`ReadLimits`] the reader's
/// message names, and the variable.
const LIMIT_VARIABLES: [(&str, &str); 3] = [
    ("max_bytes", "KOEBE_READ_MAX_BYTES"),
    ("max_vertices", "KOEBE_READ_MAX_VERTICES"),
    ("max_faces", "KOEBE_READ_MAX_FACES"),
];

/// The default [`ReadLimits`], each raised (or lowered) by its environment variable
/// (`KOEBE_READ_MAX_BYTES`, `KOEBE_READ_MAX_VERTICES`, `KOEBE_READ_MAX_FACES`, plain integers).
pub fn read_limits() -> Result<ReadLimits> {
    let mut limits = ReadLimits::default();
    for (field, variable) in LIMIT_VARIABLES {
        let Ok(text) = std::env::var(variable) else {
            continue;
        };
        let value: u64 = text
            .trim()
            .parse()
            .with_context(|| format!("{variable}={text:?} is not a non-negative integer"))?;
        let count = usize::try_from(value).unwrap_or(usize::MAX);
        match field {
            "max_bytes" => limits.max_bytes = value,
            "max_vertices" => limits.max_vertices = count,
            _ => limits.max_faces = count,
        }
    }
    Ok(limits)
}

/// Refuses an output path that names one of the inputs (the same file, also through links).
pub fn ensure_not_input(output: &Path, inputs: &[&Path]) -> Result<()> {
    Ok(koebe_job::ensure_not_input([output], inputs)?)
}

/// Creates the parent directory of `path` if it is missing.
pub fn create_parent(path: &Path) -> Result<()> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("cannot create directory {}", parent.display()))?;
        }
    }
    Ok(())
}

/// Reads a text file, naming it in the error.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Writes a text file, creating parent directories, naming it in the error.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    create_parent(path)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Writes a JSON value to a file (pretty-printed), creating parent directories.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    write_text(path, &(serde_json::to_string_pretty(value)? + "\n"))
}

/// Writes a planar map of `mesh`: OBJ (the surface with one `vt` per vertex), PLY (with `u`, `v`)
/// or CSV (`vertex,u,v`), by the extension of `path`.
pub fn write_planar_map(path: &Path, mesh: &koebe_mesh::TriMesh, uv: &[[f64; 2]]) -> Result<()> {
    create_parent(path)?;
    if path.to_string_lossy().to_lowercase().ends_with(".csv") {
        return std::fs::write(path, koebe_mesh::io::encode_uv_csv(uv))
            .with_context(|| format!("cannot write {}", path.display()));
    }
    let options = koebe_mesh::io::WriteOptions {
        uv: Some(uv),
        ..Default::default()
    };
    koebe_mesh::io::write_mesh(path, mesh, &options)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes `mesh` to `path` (format by extension), creating parent directories.
pub fn write_mesh_file(
    path: &Path,
    mesh: &koebe_mesh::TriMesh,
    options: &koebe_mesh::io::WriteOptions<'_>,
) -> Result<()> {
    create_parent(path)?;
    koebe_mesh::io::write_mesh(path, mesh, options)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Prints `wrote PATH (V vertices, F faces)`.
pub fn print_wrote(path: &Path, mesh: &koebe_mesh::TriMesh) {
    println!(
        "wrote {} ({} vertices, {} faces)",
        path.display(),
        mesh.vertex_count(),
        mesh.face_count()
    );
}
