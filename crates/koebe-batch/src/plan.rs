//! `koebe batch plan`: a manifest from a folder of meshes.

use crate::files::AtomicFile;
use crate::BatchError;
use serde_json::{json, Map, Value};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// What [`plan`] puts in each job.
#[derive(Clone, Debug)]
pub struct PlanOptions {
    /// The command of every job (`disk`, `sphere`, ...).
    pub command: String,
    /// Glob patterns (`*`, `?`, `[...]`; `*` also crosses folders) matched against each file's path
    /// relative to the folder; a file is taken when one matches. Empty: every file whose name
    /// Koebe reads as a mesh (`.obj`, `.off`, `.ply`, `.stl`, `.gii`, FreeSurfer names, `.gz`).
    pub patterns: Vec<String>,
    /// The command's options, by long name with `-` written as `_`.
    pub options: Map<String, Value>,
    /// The outputs of every job: `map`, `png`, `render`, `report`.
    pub outputs: Vec<String>,
    /// The extension of the map output (`obj`, `ply` or `csv`).
    pub map_extension: String,
}

impl PlanOptions {
    /// Jobs of `command` with the CLI's default options, writing the map (OBJ), its picture and
    /// its report.
    pub fn new(command: &str) -> Self {
        PlanOptions {
            command: command.to_string(),
            patterns: Vec::new(),
            options: Map::new(),
            outputs: vec!["map".into(), "png".into(), "report".into()],
            map_extension: "obj".into(),
        }
    }
}

/// Writes a manifest to `manifest` (TOML when its name ends in `.toml`, JSON Lines otherwise) with
/// one job per matching file under `folder` (recursively, in sorted order, hidden files and
/// folders left out) and returns the number of jobs.
///
/// Each job's input is the folder joined with the file's relative path; its outputs are bare
/// names (placed under the run's output folder) made from that relative path without its mesh
/// extension, followed by the command and the `method` option if there is one:
/// `sub/face.obj.gz` with `disk --method bff` gives `sub/face.disk-bff.obj`, `.png`, `.json`
/// (and `.render.png`). Two files with the same name but for the extension get the extension in
/// the second name (`face_ply.disk-bff.obj`).
///
/// Fails when a pattern is not a valid glob, an output name is unknown, the folder cannot be
/// read, a path is not UTF-8, or the manifest cannot be written.
pub fn plan(folder: &Path, options: &PlanOptions, manifest: &Path) -> Result<usize, BatchError> {
    let patterns = options
        .patterns
        .iter()
        .map(|p| {
            glob::Pattern::new(p).map_err(|e| BatchError::Options(format!("pattern '{p}': {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(unknown) = options
        .outputs
        .iter()
        .find(|o| !["map", "png", "render", "report"].contains(&o.as_str()))
    {
        return Err(BatchError::Options(format!(
            "unknown output '{unknown}': plan writes map, png, render and report"
        )));
    }
    let mut files = Vec::new();
    walk(folder, Path::new(""), &mut files)?;
    let toml = manifest
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let mut out = AtomicFile::create(manifest)?;
    let mut tag = options.command.clone();
    if let Some(method) = options.options.get("method") {
        tag.push('-');
        tag.push_str(
            &method
                .as_str()
                .map_or_else(|| method.to_string(), str::to_string),
        );
    }
    let mut bases = HashSet::new();
    let mut count = 0;
    for relative in files {
        let text = utf8(&relative)?;
        let taken = if patterns.is_empty() {
            koebe_mesh::io::detect_format(&relative).is_ok()
        } else {
            patterns.iter().any(|p| p.matches(text))
        };
        if !taken {
            continue;
        }
        let (stem, extension) = split_mesh_name(text);
        let mut base = format!("{stem}.{tag}");
        if !bases.insert(base.clone()) {
            base = format!("{stem}_{extension}.{tag}");
            bases.insert(base.clone());
        }
        let mut outputs = Map::new();
        for name in &options.outputs {
            let file = match name.as_str() {
                "map" => format!("{base}.{}", options.map_extension),
                "png" => format!("{base}.png"),
                "render" => format!("{base}.render.png"),
                _ => format!("{base}.json"),
            };
            outputs.insert(name.clone(), Value::String(file));
        }
        let job = json!({
            "command": options.command,
            "input": utf8(&folder.join(&relative))?,
            "options": options.options,
            "outputs": outputs,
        });
        out.write(&if toml {
            let table = toml::Value::try_from(json!({ "job": [job] }))
                .map_err(|e| BatchError::Options(format!("cannot write TOML: {e}")))?;
            toml::to_string(&table)
                .map_err(|e| BatchError::Options(format!("cannot write TOML: {e}")))?
                + "\n"
        } else {
            job.to_string() + "\n"
        })?;
        count += 1;
    }
    out.commit()?;
    Ok(count)
}

/// Appends the files under `folder/relative` to `files` (relative to `folder`), depth first in
/// sorted order, leaving out names that start with a dot.
fn walk(folder: &Path, relative: &Path, files: &mut Vec<PathBuf>) -> Result<(), BatchError> {
    let here = folder.join(relative);
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&here).map_err(|e| BatchError::io(&here, e))? {
        let entry = entry.map_err(|e| BatchError::io(&here, e))?;
        names.push(entry.file_name());
    }
    names.sort();
    for name in names {
        if name.to_string_lossy().starts_with('.') {
            continue;
        }
        let path = relative.join(&name);
        let full = folder.join(&path);
        if full.is_dir() {
            walk(folder, &path, files)?;
        } else if full.is_file() {
            files.push(path);
        }
    }
    Ok(())
}

/// The path as text, or an error naming it.
fn utf8(path: &Path) -> Result<&str, BatchError> {
    path.to_str().ok_or_else(|| {
        BatchError::Options(format!("the path {} is not valid UTF-8", path.display()))
    })
}

/// Splits `sub/face.obj.gz` into (`sub/face`, `obj`): the name without `.gz` and its extension.
fn split_mesh_name(name: &str) -> (&str, &str) {
    let name = name.strip_suffix(".gz").unwrap_or(name);
    match name.rsplit_once('.') {
        Some((stem, extension)) if !stem.is_empty() && !extension.contains('/') => {
            (stem, extension)
        }
        _ => (name, ""),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{Manifest, ManifestItem};

    #[test]
    fn plan_a_folder_as_json_lines_and_toml() {
        let dir = std::env::temp_dir().join(format!("koebe-batch-plan-{}", std::process::id()));
        let data = dir.join("data");
        std::fs::create_dir_all(data.join("sub")).unwrap();
        std::fs::create_dir_all(data.join(".hidden")).unwrap();
        for name in [
            "b.obj",
            "b.ply",
            "sub/a.off.gz",
            "notes.txt",
            ".hidden/c.obj",
            "sub/d.stl",
        ] {
            std::fs::write(data.join(name), "x").unwrap();
        }
        let mut options = PlanOptions::new("disk");
        options.options.insert("method".into(), json!("bff"));
        let jsonl = dir.join("jobs.jsonl");
        assert_eq!(plan(&data, &options, &jsonl).unwrap(), 4);
        let text = std::fs::read_to_string(&jsonl).unwrap();
        let jobs: Vec<Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        let inputs: Vec<&str> = jobs.iter().map(|j| j["input"].as_str().unwrap()).collect();
        let root = data.to_str().unwrap();
        assert_eq!(
            inputs,
            [
                format!("{root}/b.obj"),
                format!("{root}/b.ply"),
                format!("{root}/sub/a.off.gz"),
                format!("{root}/sub/d.stl")
            ]
        );
        assert_eq!(
            jobs[0]["outputs"],
            json!({"map": "b.disk-bff.obj", "png": "b.disk-bff.png", "report": "b.disk-bff.json"})
        );
        assert_eq!(jobs[1]["outputs"]["map"], "b_ply.disk-bff.obj");
        assert_eq!(jobs[2]["outputs"]["report"], "sub/a.disk-bff.json");
        assert_eq!(jobs[2]["options"], json!({"method": "bff"}));

        // The same plan in TOML reads back as the same jobs.
        let toml_path = dir.join("jobs.toml");
        options.patterns = vec!["sub/*".into()];
        options.outputs = vec!["map".into(), "render".into()];
        assert_eq!(plan(&data, &options, &toml_path).unwrap(), 2);
        let manifest = Manifest::open(&toml_path).unwrap();
        let read: Vec<ManifestItem> = manifest
            .items(Path::new(""))
            .unwrap()
            .map(Result::unwrap)
            .collect();
        let ManifestItem::Job(first) = &read[0] else {
            panic!("{:?}", read[0])
        };
        assert_eq!(first.inputs(), [format!("{root}/sub/a.off.gz")]);
        assert_eq!(
            first.outputs(),
            [
                ("map", "sub/a.disk-bff.obj"),
                ("render", "sub/a.disk-bff.render.png")
            ]
        );

        options.outputs = vec!["mesh".into()];
        let err = plan(&data, &options, &toml_path).unwrap_err().to_string();
        assert!(err.contains("unknown output 'mesh'"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
