//! The page of `koebe demo`: its maps as the rows of a batch summary, so that the demo leaves the
//! same `summary.json`, `summary.csv` and `index.html` as `koebe batch`.

use anyhow::{Context, Result};
use koebe_batch::{write_summary_files, JobId, Row, Status, Totals};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Writes the summaries and the page of the demo's results in `out`, one row per map.
///
/// The demo names every output of one map `FOLDER/MESH.TAG.*` beside its report
/// `FOLDER/MESH.TAG.json` (a sphere map `FOLDER/MESH.*`); each report found below `out` is one
/// row: the command is the folder and the tag, the outputs are the files that share the report's
/// stem, the seconds are the report's.
pub fn write_demo_page(out: &Path) -> Result<Totals> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(out).with_context(|| format!("cannot list {}", out.display()))? {
        let folder = entry?.path();
        if folder.is_dir() && !is_hidden(&folder) {
            let mut names: Vec<PathBuf> = std::fs::read_dir(&folder)
                .with_context(|| format!("cannot list {}", folder.display()))?
                .map(|e| e.map(|e| e.path()))
                .collect::<Result<_, _>>()?;
            names.retain(|p| p.is_file() && !is_hidden(p));
            files.extend(names);
        }
    }
    files.sort();
    let mut rows = Vec::new();
    for report_path in files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
    {
        let text = std::fs::read_to_string(report_path)
            .with_context(|| format!("cannot read {}", report_path.display()))?;
        let report: Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", report_path.display()))?;
        let stem = file_name(report_path).trim_end_matches(".json").to_string();
        let prefix = format!("{stem}.");
        let folder = report_path.parent().unwrap_or(out);
        let mut outputs = BTreeMap::new();
        for sibling in files.iter().filter(|p| p.parent() == Some(folder)) {
            let name = file_name(sibling);
            if let Some(rest) = name.strip_prefix(&prefix) {
                let key = match rest {
                    "json" => "report".to_string(),
                    "obj" | "surf.gii" => "map".to_string(),
                    other => other.trim_end_matches(".png").to_string(),
                };
                outputs.insert(key, sibling.display().to_string());
            }
        }
        let (mesh, tag) = stem.split_once('.').unwrap_or((stem.as_str(), ""));
        let folder_name = file_name(folder);
        let command = if tag.is_empty() || tag == folder_name {
            folder_name.to_string()
        } else {
            format!("{folder_name} {tag}")
        };
        let input = report["input"].as_str().unwrap_or(mesh).to_string();
        rows.push(Row {
            id: JobId::of_text(&format!("{command} {input}")).to_string(),
            position: rows.len(),
            input,
            command,
            status: Status::Ok,
            seconds: report["seconds"].as_f64().unwrap_or(0.0),
            error: None,
            outputs,
            report,
        });
    }
    write_summary_files(out, "koebe demo", rows)
        .with_context(|| format!("cannot write the demo's summaries in {}", out.display()))
}

fn file_name(path: &Path) -> &str {
    path.file_name().and_then(|n| n.to_str()).unwrap_or("")
}

fn is_hidden(path: &Path) -> bool {
    file_name(path).starts_with('.')
}
