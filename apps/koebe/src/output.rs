//! Reading inputs and writing outputs safely: nothing the user gave is overwritten.

use anyhow::{bail, Context, Result};
use koebe_mesh::io::{read_mesh_with_limits, LoadedMesh, ReadLimits};
use std::path::{Path, PathBuf};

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
        match LIMIT_VARIABLES
            .iter()
            .find(|(field, _)| text.contains(field))
        {
            Some((_, variable)) => err.context(format!("set {variable} to raise the limit")),
            None => err,
        }
    })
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
    for input in inputs {
        let same = match (output.canonicalize(), input.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => output == *input,
        };
        if same {
            bail!(
                "output {} is the input file; choose another output path (Koebe never overwrites its input)",
                output.display()
            );
        }
    }
    Ok(())
}

/// Writes a JSON value to a file (pretty-printed), creating parent directories.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    create_parent(path)?;
    let text = serde_json::to_string_pretty(value)?;
    std::fs::write(path, text + "\n").with_context(|| format!("cannot write {}", path.display()))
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

/// Writes a planar map of `mesh`: OBJ (the surface with one `vt` per vertex), PLY (with `u`, `v`) or
/// CSV (`vertex,u,v`), by the extension of `path`.
pub fn write_planar_map(
    path: &std::path::Path,
    mesh: &koebe_mesh::TriMesh,
    uv: &[[f64; 2]],
) -> Result<()> {
    create_parent(path)?;
    let name = path.to_string_lossy().to_lowercase();
    if name.ends_with(".csv") {
        let mut text = String::from("vertex,u,v\n");
        for (i, p) in uv.iter().enumerate() {
            text.push_str(&format!("{i},{:.17e},{:.17e}\n", p[0], p[1]));
        }
        return std::fs::write(path, text)
            .with_context(|| format!("cannot write {}", path.display()));
    }
    let options = koebe_mesh::io::WriteOptions {
        uv: Some(uv),
        ..Default::default()
    };
    koebe_mesh::io::write_mesh(path, mesh, &options)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Where a planar map's results go: the map itself and the optional pictures and report.
pub struct MapOutputs {
    /// The map (OBJ with `vt`, PLY with `u`, `v`, or CSV).
    pub map: PathBuf,
    /// The picture of the parameter domain.
    pub png: Option<PathBuf>,
    /// The shaded picture of the surface with the texture pulled back.
    pub render: Option<PathBuf>,
    /// The JSON report.
    pub report: Option<PathBuf>,
}

impl MapOutputs {
    /// Every path that will be written.
    pub fn paths(&self) -> impl Iterator<Item = &PathBuf> {
        std::iter::once(&self.map)
            .chain(self.png.iter())
            .chain(self.render.iter())
            .chain(self.report.iter())
    }
}
