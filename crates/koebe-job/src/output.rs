//! Where a job's results go, and how they get there: every output is written under a temporary
//! name beside its final path and renamed into place only when the whole job has succeeded, so an
//! error or a cancellation leaves no file, half-written or not; no output may name an input.

use crate::error::JobError;
use crate::unused::Expansion;
use crate::RunContext;
use koebe_mesh::io::{temporary_path, write_mesh, write_overlay, WriteOptions};
use koebe_mesh::TriMesh;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The output files of a job, by the long names of the command-line flags (`map` is `-o`).
/// A missing entry is not written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Outputs {
    /// The map: OBJ (the surface with one `vt` per vertex), PLY (with `u`, `v`) or CSV
    /// (`vertex,u,v`) for planar maps; GIfTI, OBJ or PLY surfaces for sphere maps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<PathBuf>,
    /// The picture of the map's domain.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub png: Option<PathBuf>,
    /// The shaded picture of the surface with the domain's texture pulled back.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub render: Option<PathBuf>,
    /// The JSON report.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub report: Option<PathBuf>,
    /// Sphere maps only: base name of the per-vertex distortion overlays
    /// (`<stem>.angle_error.<ext>`, `<stem>.log_area_ratio.<ext>`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overlay_out: Option<PathBuf>,
}

impl Outputs {
    /// Every path named.
    pub fn paths(&self) -> impl Iterator<Item = &PathBuf> {
        [
            &self.map,
            &self.png,
            &self.render,
            &self.report,
            &self.overlay_out,
        ]
        .into_iter()
        .flatten()
    }
}

/// Fails with [`JobError::OverwritesInput`] if an output names one of `inputs` (the same file,
/// also through links).
pub fn ensure_not_input<'a>(
    outputs: impl IntoIterator<Item = &'a Path>,
    inputs: &[&Path],
) -> Result<(), JobError> {
    for output in outputs {
        for input in inputs {
            let same = match (output.canonicalize(), input.canonicalize()) {
                (Ok(a), Ok(b)) => a == b,
                _ => output == *input,
            };
            if same {
                return Err(JobError::OverwritesInput {
                    output: output.to_path_buf(),
                });
            }
        }
    }
    Ok(())
}

/// The files of one job while it runs: each written under a temporary name in its final
/// directory; [`Staging::commit`] renames them all into place, dropping removes them.
pub(crate) struct Staging<'c> {
    /// (temporary, final) paths, in the order written.
    files: Vec<(PathBuf, PathBuf)>,
    context: &'c RunContext,
    /// The input's numbering, when the job maps a mesh without the input's unused vertices:
    /// per-vertex outputs on that mesh are written back in it.
    pub(crate) expansion: Option<Expansion>,
}

impl<'c> Staging<'c> {
    pub(crate) fn new(context: &'c RunContext) -> Self {
        Self {
            files: Vec::new(),
            context,
            expansion: None,
        }
    }

    /// A temporary path for `target` in its directory (created), named by Koebe's one temporary
    /// scheme ([`temporary_path`]: it ends in `target`'s file name, so writers that choose the
    /// format by extension see the same one). Checks for cancellation.
    fn temporary(&mut self, target: &Path) -> Result<PathBuf, JobError> {
        self.context
            .checkpoint(crate::Stage::Writing, &target.display().to_string())?;
        if let Some(parent) = target.parent() {
            if !parent.as_os_str().is_empty() {
                std::fs::create_dir_all(parent).map_err(|source| JobError::Os {
                    action: "create directory",
                    path: parent.to_path_buf(),
                    source,
                })?;
            }
        }
        let temp = temporary_path(target);
        self.files.push((temp.clone(), target.to_path_buf()));
        Ok(temp)
    }

    /// Stages a mesh (format by the extension of `target`).
    pub(crate) fn mesh(
        &mut self,
        target: &Path,
        mesh: &TriMesh,
        options: &WriteOptions<'_>,
    ) -> Result<(), JobError> {
        self.stage_mesh(target, mesh, options, false)
    }

    /// [`Staging::mesh`]; `on_input` says that `mesh` is the job's input surface itself, so
    /// that with unused vertices the input is written, every vertex at its own position.
    fn stage_mesh(
        &mut self,
        target: &Path,
        mesh: &TriMesh,
        options: &WriteOptions<'_>,
        on_input: bool,
    ) -> Result<(), JobError> {
        let temp = self.temporary(target)?;
        match &self.expansion {
            Some(e) if e.applies_to(mesh.vertex_count()) => {
                let uv = options.uv.map(|uv| e.rows(uv, [f64::NAN; 2]));
                let options = WriteOptions {
                    uv: uv.as_deref(),
                    ..*options
                };
                if on_input {
                    write_mesh(&temp, e.input(), &options)?;
                } else {
                    write_mesh(&temp, &e.mesh(mesh), &options)?;
                }
            }
            _ => write_mesh(&temp, mesh, options)?,
        }
        Ok(())
    }

    /// Stages a planar map of `mesh`: CSV (`vertex,u,v`) for a `.csv` name, else the mesh with
    /// one texture coordinate per vertex.
    pub(crate) fn planar_map(
        &mut self,
        target: &Path,
        mesh: &TriMesh,
        uv: &[[f64; 2]],
    ) -> Result<(), JobError> {
        if target.to_string_lossy().to_lowercase().ends_with(".csv") {
            let bytes = match &self.expansion {
                Some(e) if e.applies_to(uv.len()) => {
                    koebe_mesh::io::encode_uv_csv(&e.rows(uv, [f64::NAN; 2]))
                }
                _ => koebe_mesh::io::encode_uv_csv(uv),
            };
            return self.bytes(target, &bytes);
        }
        let options = WriteOptions {
            uv: Some(uv),
            ..WriteOptions::default()
        };
        self.stage_mesh(target, mesh, &options, true)
    }

    /// Stages a per-vertex overlay (GIfTI for `.gii` names, text otherwise).
    pub(crate) fn overlay(&mut self, target: &Path, values: &[f64]) -> Result<(), JobError> {
        let temp = self.temporary(target)?;
        match &self.expansion {
            Some(e) if e.applies_to(values.len()) => {
                write_overlay(&temp, &e.rows(values, f64::NAN))?
            }
            _ => write_overlay(&temp, values)?,
        }
        Ok(())
    }

    /// Stages a picture as PNG.
    pub(crate) fn picture(
        &mut self,
        target: &Path,
        picture: &koebe_viz::Picture,
    ) -> Result<(), JobError> {
        let bytes = picture.to_png_bytes()?;
        self.bytes(target, &bytes)
    }

    /// Stages a JSON value, pretty-printed with a final newline.
    pub(crate) fn json(
        &mut self,
        target: &Path,
        value: &serde_json::Value,
    ) -> Result<(), JobError> {
        let text = serde_json::to_string_pretty(value)? + "\n";
        self.bytes(target, text.as_bytes())
    }

    fn bytes(&mut self, target: &Path, bytes: &[u8]) -> Result<(), JobError> {
        let temp = self.temporary(target)?;
        std::fs::write(&temp, bytes).map_err(|source| JobError::Os {
            action: "write",
            path: target.to_path_buf(),
            source,
        })
    }

    /// Renames every staged file into place, in the order written; returns the final paths.
    pub(crate) fn commit(mut self) -> Result<Vec<PathBuf>, JobError> {
        self.context.checkpoint(crate::Stage::Writing, "")?;
        let files = std::mem::take(&mut self.files);
        let mut written = Vec::with_capacity(files.len());
        let mut pending = files.into_iter();
        while let Some((temp, target)) = pending.next() {
            if let Err(source) = std::fs::rename(&temp, &target) {
                let _ = std::fs::remove_file(&temp);
                for (rest, _) in pending {
                    let _ = std::fs::remove_file(rest);
                }
                return Err(JobError::Os {
                    action: "rename into",
                    path: target,
                    source,
                });
            }
            written.push(target);
        }
        Ok(written)
    }
}

impl Drop for Staging<'_> {
    fn drop(&mut self) {
        for (temp, _) in &self.files {
            let _ = std::fs::remove_file(temp);
        }
    }
}

/// `dir/name.ext...` with `.tag` inserted before the extensions: `lh.sphere.shape.gii` keeps its
/// known double extensions (`.shape.gii`, `.func.gii`, `.surf.gii`, `.gii.gz`).
pub fn tagged_path(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let lower = name.to_lowercase();
    let ext_len = [
        ".shape.gii",
        ".func.gii",
        ".surf.gii",
        ".gii.gz",
        ".gii",
        ".txt",
        ".png",
        ".curv",
    ]
    .iter()
    .find(|e| lower.ends_with(*e))
    .map_or_else(
        || name.rfind('.').map_or(0, |i| name.len() - i),
        |e| e.len(),
    );
    let (stem, ext) = name.split_at(name.len() - ext_len);
    path.with_file_name(format!("{stem}.{tag}{ext}"))
}

#[cfg(test)]
mod tests {
    use super::tagged_path;
    use std::path::{Path, PathBuf};

    #[test]
    fn tags_go_before_known_extensions() {
        assert_eq!(
            tagged_path(Path::new("out/lh.sphere.shape.gii"), "angle_error"),
            PathBuf::from("out/lh.sphere.angle_error.shape.gii")
        );
        assert_eq!(
            tagged_path(Path::new("a.txt"), "log_area_ratio"),
            PathBuf::from("a.log_area_ratio.txt")
        );
        assert_eq!(
            tagged_path(Path::new("s.png"), "overlay"),
            PathBuf::from("s.overlay.png")
        );
    }
}
