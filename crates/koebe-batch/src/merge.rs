//! Joining the summaries of a manifest's shards into the summary of the whole manifest.

use crate::identity::Shard;
use crate::summary::{write_summaries, RowIndex, SummaryHead, Totals};
use crate::BatchError;
use std::path::{Path, PathBuf};

/// Merges the shard summaries found in `dirs` into `out/summary.json`, `summary.csv` and
/// `index.html`, rows in manifest order, and returns the counts.
///
/// Each of `dirs` is a run's output folder (its shards are read from `DIR/shards/*/summary.json`),
/// one shard's summary folder, or a `summary.json` file. Together they must hold every shard
/// `0/N` to `N-1/N` of one manifest exactly once (or a single unsharded summary). Paths in the
/// rows are as the runs wrote them (relative to the folder the runs started in), so run the merge
/// from there too.
///
/// Fails, naming the file, when a summary cannot be read, when the shards are of different
/// manifests or counts, when a shard is missing or given twice, or when the output cannot be
/// written.
pub fn merge_summaries(dirs: &[PathBuf], out: &Path) -> Result<Totals, BatchError> {
    let mut files = Vec::new();
    for dir in dirs {
        files.extend(summary_files(dir)?);
    }
    let mut index = RowIndex::new();
    let mut heads: Vec<(PathBuf, SummaryHead)> = Vec::new();
    for file in files {
        let head = index.add_summary(&file)?;
        heads.push((file, head));
    }
    let manifest = check_shards(&heads)?;
    let repeated = index.sort();
    if let Some(position) = repeated.first() {
        return Err(BatchError::Summary {
            path: heads[0].0.clone(),
            message: format!("the job at manifest position {position} is in more than one summary"),
        });
    }
    std::fs::create_dir_all(out).map_err(|e| BatchError::io(out, e))?;
    write_summaries(out, &index, &manifest, None, out)
}

/// The summary files `dir` stands for (see [`merge_summaries`]).
fn summary_files(dir: &Path) -> Result<Vec<PathBuf>, BatchError> {
    if dir.is_file() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let shards = dir.join("shards");
    if shards.is_dir() {
        let mut found = Vec::new();
        let listing = std::fs::read_dir(&shards).map_err(|e| BatchError::io(&shards, e))?;
        for entry in listing {
            let entry = entry.map_err(|e| BatchError::io(&shards, e))?;
            let file = entry.path().join("summary.json");
            if file.is_file() {
                found.push(file);
            }
        }
        found.sort();
        if !found.is_empty() {
            return Ok(found);
        }
    }
    let file = dir.join("summary.json");
    if file.is_file() {
        return Ok(vec![file]);
    }
    Err(BatchError::Summary {
        path: dir.to_path_buf(),
        message: "no summary.json here, nor in shards/*/".into(),
    })
}

/// Checks that the summaries are the shards `0/N` to `N-1/N` of one manifest, each once (or one
/// unsharded summary), and returns the manifest's name.
fn check_shards(heads: &[(PathBuf, SummaryHead)]) -> Result<String, BatchError> {
    let Some((first_path, first)) = heads.first() else {
        return Err(BatchError::Options("no summaries to merge".into()));
    };
    let bad = |path: &Path, message: String| BatchError::Summary {
        path: path.to_path_buf(),
        message,
    };
    let mut shards = Vec::new();
    for (path, head) in heads {
        if head.manifest != first.manifest {
            return Err(bad(
                path,
                format!(
                    "a shard of manifest {} among shards of {} ({})",
                    head.manifest,
                    first.manifest,
                    first_path.display()
                ),
            ));
        }
        match &head.shard {
            None if heads.len() == 1 => return Ok(head.manifest.clone()),
            None => {
                return Err(bad(
                    path,
                    "the summary of a whole manifest cannot be merged with others".into(),
                ))
            }
            Some(text) => shards.push((path, text.parse::<Shard>()?)),
        }
    }
    let count = shards[0].1.count;
    let mut seen: Vec<Option<&Path>> = vec![None; count as usize];
    for (path, shard) in &shards {
        if shard.count != count {
            return Err(bad(path, format!("shard {shard} among shards of {count}")));
        }
        if let Some(other) = seen[shard.index as usize] {
            return Err(bad(
                path,
                format!("shard {shard} is also in {}", other.display()),
            ));
        }
        seen[shard.index as usize] = Some(path.as_path());
    }
    if let Some(missing) = seen.iter().position(Option::is_none) {
        return Err(BatchError::Summary {
            path: first_path.clone(),
            message: format!("shard {missing}/{count} is missing"),
        });
    }
    Ok(first.manifest.clone())
}
