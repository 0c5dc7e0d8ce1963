//! The one naming scheme for files being written: every writer in Koebe (mesh and overlay writers,
//! a job's staged outputs, a batch's summaries) writes `NAME` first as `.koebe-PID-K.NAME` beside
//! it (PID the writing process, K a counter within it) and renames it into place when complete.
//! The name keeps `NAME`'s extensions, so a writer that picks the format by extension sees the
//! same one. A temporary file written through another temporary name nests:
//! `.koebe-P-1..koebe-P-0.NAME`. [`temporary_target`] reads any of these back, so a run that was
//! killed mid-write can find and remove what it left.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The prefix every temporary name starts with.
const PREFIX: &str = ".koebe-";

/// A fresh temporary path beside `target` for writing it: `.koebe-PID-K.NAME` in `target`'s
/// folder, distinct for every call in this process.
pub fn temporary_path(target: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    target.with_file_name(format!("{PREFIX}{}-{k}.{name}", std::process::id()))
}

/// The final file name a temporary file name stands for (see [`temporary_path`]), through any
/// nesting; `None` if `name` is not a temporary name.
pub fn temporary_target(name: &str) -> Option<&str> {
    let target = unwrap_once(name)?;
    Some(temporary_target(target).unwrap_or(target))
}

/// `NAME` of `.koebe-PID-K.NAME`.
fn unwrap_once(name: &str) -> Option<&str> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let rest = name.strip_prefix(PREFIX)?;
    let (pid, rest) = rest.split_once('-')?;
    let (k, target) = rest.split_once('.')?;
    (digits(pid) && digits(k) && !target.is_empty()).then_some(target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_paths_read_back_to_their_targets() {
        let target = Path::new("out/maps/face.obj.gz");
        let a = temporary_path(target);
        let b = temporary_path(target);
        assert_ne!(a, b);
        assert_eq!(a.parent(), target.parent());
        let name = a.file_name().unwrap().to_str().unwrap();
        assert!(name.ends_with(".face.obj.gz"), "{name}");
        assert_eq!(temporary_target(name), Some("face.obj.gz"));
        // A temporary file of a temporary file (a writer given a staged name).
        let nested = temporary_path(&a);
        let nested = nested.file_name().unwrap().to_str().unwrap();
        assert_eq!(temporary_target(nested), Some("face.obj.gz"));
    }

    #[test]
    fn other_names_are_not_temporary() {
        assert_eq!(temporary_target(".koebe-12-3.a.json"), Some("a.json"));
        assert_eq!(temporary_target(".koebe-x-0.face.obj"), None);
        assert_eq!(temporary_target(".koebe-1-y.face.obj"), None);
        assert_eq!(temporary_target(".koebe-12-3."), None);
        assert_eq!(temporary_target(".koebe-12.face.obj"), None);
        assert_eq!(temporary_target(".face.obj"), None);
        assert_eq!(temporary_target("face.obj"), None);
        assert_eq!(temporary_target(".koebe-batch"), None);
    }
}
