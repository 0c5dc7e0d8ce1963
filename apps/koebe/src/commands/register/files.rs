//! The data files of `koebe register`: landmark points, landmark curves and overlays, every
//! malformed entry refused with its file and line.

use anyhow::{anyhow, bail, Context, Result};
use std::path::{Path, PathBuf};

/// `A:B` split at its last colon into two paths.
pub fn split_pair(text: &str, flag: &str) -> Result<(PathBuf, PathBuf)> {
    match text.rsplit_once(':') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.into(), b.into())),
        _ => bail!("{flag} takes two paths as A:B, got {text:?}"),
    }
}

/// One landmark of a file: its number if the line gives one (`NUMBER VERTEX`), its vertex and
/// the 1-based line it is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Landmark {
    /// The landmark's number (the first of two columns), if the file numbers its landmarks.
    pub label: Option<u64>,
    /// The 0-based vertex id.
    pub vertex: u32,
    /// The line of the file.
    pub line: usize,
}

/// The landmarks of a file: one vertex id per line, or `NUMBER VERTEX` (as the bundled ICT face
/// landmarks are written), `#` starting a comment. Refuses a line that is neither, a mix of the
/// two forms, an id `>= vertex_count`, a vertex or a number listed twice, and an empty file.
pub fn read_landmarks(path: &Path, vertex_count: usize) -> Result<Vec<Landmark>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out: Vec<Landmark> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let at = || format!("{}:{line}", path.display());
        let fields: Vec<&str> = content.split_whitespace().collect();
        let integer = |f: &str| f.parse::<u64>().ok();
        let (label, id) = match fields[..] {
            [v] => (None, integer(v)),
            [n, v] => match integer(n) {
                Some(n) => (Some(n), integer(v)),
                None => (None, None),
            },
            _ => (None, None),
        };
        let Some(id) = id else {
            bail!(
                "{}: {content:?} is not a landmark (one vertex id, or a landmark number and a \
                 vertex id, per line)",
                at()
            );
        };
        if let Some(first) = out.first() {
            if first.label.is_some() != label.is_some() {
                bail!(
                    "{}: {content:?} mixes the forms of the file (line {} has {} columns)",
                    at(),
                    first.line,
                    if first.label.is_some() { 2 } else { 1 }
                );
            }
        }
        if id >= vertex_count as u64 {
            bail!(
                "{}: vertex {id} is out of range (the mesh has {vertex_count} vertices)",
                at()
            );
        }
        let vertex = id as u32;
        if let Some(other) = out.iter().find(|l| l.vertex == vertex) {
            bail!(
                "{}: vertex {id} is already a landmark (line {}); two landmarks cannot share a vertex",
                at(),
                other.line
            );
        }
        if let Some(other) = out.iter().find(|l| label.is_some() && l.label == label) {
            bail!(
                "{}: landmark number {} is already given (line {})",
                at(),
                label.unwrap_or_default(),
                other.line
            );
        }
        out.push(Landmark {
            label,
            vertex,
            line,
        });
    }
    if out.is_empty() {
        bail!("{} lists no landmark", path.display());
    }
    Ok(out)
}

/// The landmark pairs of two files: matched by number when both files number their landmarks,
/// else line by line. Refuses sets of different sizes and a number one file lacks.
pub fn pair_landmarks(
    (source_path, source): (&Path, &[Landmark]),
    (target_path, target): (&Path, &[Landmark]),
) -> Result<Vec<(Landmark, Landmark)>> {
    if source.len() != target.len() {
        bail!(
            "{} lists {} landmarks but {} lists {}: the sets must have the same size",
            source_path.display(),
            source.len(),
            target_path.display(),
            target.len()
        );
    }
    if source[0].label.is_none() || target[0].label.is_none() {
        return Ok(source.iter().copied().zip(target.iter().copied()).collect());
    }
    source
        .iter()
        .map(|s| match target.iter().find(|t| t.label == s.label) {
            Some(t) => Ok((*s, *t)),
            None => bail!(
                "{}:{}: landmark number {} has no match in {}",
                source_path.display(),
                s.line,
                s.label.unwrap_or_default(),
                target_path.display()
            ),
        })
        .collect()
}

/// One number per line (`#` comments), naming the file and line of a bad entry.
pub fn read_values(path: &Path) -> Result<Vec<f64>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let x: f64 = content.parse().map_err(|_| {
            anyhow::anyhow!("{}:{}: {content:?} is not a number", path.display(), k + 1)
        })?;
        out.push(x);
    }
    Ok(out)
}

/// Landmark curves: one polyline of at least two vertex ids per line (`#` comments), each id
/// below `vertex_count`; errors name the file and line.
pub fn read_curves(path: &Path, vertex_count: usize) -> Result<Vec<Vec<u32>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut curves = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let at = format!("{}:{}", path.display(), k + 1);
        let curve: Vec<u32> = content
            .split_whitespace()
            .map(|f| {
                let id: u64 = f
                    .parse()
                    .map_err(|_| anyhow!("{at}: {f:?} is not a vertex id"))?;
                if id >= vertex_count as u64 {
                    bail!(
                        "{at}: vertex {id} is out of range (the mesh has {vertex_count} vertices)"
                    );
                }
                Ok(id as u32)
            })
            .collect::<Result<_>>()?;
        if curve.len() < 2 {
            bail!("{at}: a curve needs at least two vertices");
        }
        curves.push(curve);
    }
    if curves.is_empty() {
        bail!("{} lists no curve", path.display());
    }
    Ok(curves)
}
