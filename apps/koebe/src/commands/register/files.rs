//! The data files of `koebe register`: landmark points, landmark curves and overlays, every
//! malformed entry refused with its file and line.

use anyhow::{anyhow, bail, Result};
use koebe_job::JobError;
use koebe_mesh::io::data_lines;
use koebe_qc::QcError;
use std::path::{Path, PathBuf};

/// `A:B` split at its last colon into two paths.
pub fn split_pair(text: &str, flag: &str) -> Result<(PathBuf, PathBuf)> {
    match text.rsplit_once(':') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.into(), b.into())),
        _ => bail!("{flag} takes two paths as A:B, got {text:?}"),
    }
}

/// Refuses two landmark files that list different numbers of landmarks, naming both.
pub fn check_same_size((a, a_len): (&Path, usize), (b, b_len): (&Path, usize)) -> Result<()> {
    if a_len != b_len {
        bail!(
            "{} lists {a_len} landmarks but {} lists {b_len}: the sets must have the same size",
            a.display(),
            b.display()
        );
    }
    Ok(())
}

/// A registration's error with a refused landmark named by its file and line: when `err` refuses
/// landmark `index` of the first (source, moving) or second set, and the landmarks came from
/// `files` with `lines[index]` the entries of the two files, the error is `describe(file, entry,
/// reason)`; any other error keeps its own message under `context`.
pub fn name_refused_landmark<T: Copy>(
    err: JobError,
    files: &Option<(PathBuf, PathBuf)>,
    lines: &[(T, T)],
    describe: impl Fn(&Path, T, &str) -> String,
    context: String,
) -> anyhow::Error {
    let refused = match &err {
        JobError::Qc(QcError::InvalidLandmark {
            index,
            mesh,
            reason,
            ..
        }) => Some((*index, *mesh == "source", reason)),
        JobError::Qc(QcError::InvalidImageLandmark {
            index,
            image,
            reason,
        }) => Some((*index, *image == "moving", reason)),
        _ => None,
    };
    match (refused, files) {
        (Some((index, first, reason)), Some((a, b))) if index < lines.len() => {
            let (path, entry) = if first {
                (a, lines[index].0)
            } else {
                (b, lines[index].1)
            };
            anyhow!(describe(path, entry, reason))
        }
        _ => anyhow::Error::new(err).context(context),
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
    let mut out: Vec<Landmark> = Vec::new();
    for (line, content) in data_lines(path)? {
        let content = content.as_str();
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
    check_same_size((source_path, source.len()), (target_path, target.len()))?;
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
    let mut out = Vec::new();
    for (line, content) in data_lines(path)? {
        let x: f64 = content
            .parse()
            .map_err(|_| anyhow!("{}:{line}: {content:?} is not a number", path.display()))?;
        out.push(x);
    }
    Ok(out)
}

/// Landmark curves: one polyline of at least two vertex ids per line (`#` comments), each id
/// below `vertex_count`; errors name the file and line.
pub fn read_curves(path: &Path, vertex_count: usize) -> Result<Vec<Vec<u32>>> {
    let mut curves = Vec::new();
    for (line, content) in data_lines(path)? {
        let at = format!("{}:{line}", path.display());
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
