//! Files written so that they are either absent or complete: under a temporary name in the same
//! folder, renamed into place when done.

use crate::BatchError;
use koebe_mesh::io::{temporary_path, temporary_target};
use std::collections::{HashMap, HashSet};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name; [`AtomicFile::commit`] renames it into place, and
/// dropping it uncommitted removes it.
pub(crate) struct AtomicFile {
    path: PathBuf,
    temporary: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path` (under Koebe's temporary name for it, [`temporary_path`]), creating
    /// its folder.
    pub(crate) fn create(path: &Path) -> Result<Self, BatchError> {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| BatchError::io(parent, e))?;
        }
        let temporary = temporary_path(path);
        let file = File::create(&temporary).map_err(|e| BatchError::io(&temporary, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            temporary,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// Appends text.
    pub(crate) fn write(&mut self, text: &str) -> Result<(), BatchError> {
        match &mut self.writer {
            Some(w) => w
                .write_all(text.as_bytes())
                .map_err(|e| BatchError::io(&self.temporary, e)),
            None => Ok(()),
        }
    }

    /// Flushes the file and renames it into place.
    pub(crate) fn commit(mut self) -> Result<(), BatchError> {
        if let Some(writer) = self.writer.take() {
            if let Err(e) = writer.into_inner() {
                let _ = std::fs::remove_file(&self.temporary);
                return Err(BatchError::io(&self.temporary, e.into_error()));
            }
        }
        std::fs::rename(&self.temporary, &self.path).map_err(|e| {
            let _ = std::fs::remove_file(&self.temporary);
            BatchError::io(&self.path, e)
        })
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.writer = None;
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// Writes `text` to `path` atomically (see [`AtomicFile`]).
pub(crate) fn write_atomically(path: &Path, text: &str) -> Result<(), BatchError> {
    let mut file = AtomicFile::create(path)?;
    file.write(text)?;
    file.commit()
}

/// Removes, in each folder of `targets`, the temporary files left for the names listed with it
/// (by a run that was killed while writing them), and returns how many it removed. Files that
/// cannot be listed or removed are left alone.
pub(crate) fn sweep(targets: &HashMap<PathBuf, HashSet<String>>) -> usize {
    let mut removed = 0;
    for (folder, names) in targets {
        let Ok(listing) = std::fs::read_dir(if folder.as_os_str().is_empty() {
            Path::new(".")
        } else {
            folder
        }) else {
            continue;
        };
        for entry in listing.flatten() {
            let name = entry.file_name();
            let Some(target) = name.to_str().and_then(temporary_target) else {
                continue;
            };
            if names.contains(target) && std::fs::remove_file(entry.path()).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeping_removes_only_the_listed_targets_temporaries() {
        let dir = std::env::temp_dir().join(format!("koebe-batch-sweep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in [
            ".koebe-9-0.a.obj",
            ".koebe-9-2..koebe-9-1.a.obj",
            ".koebe-9-1.b.obj",
            "a.obj",
        ] {
            std::fs::write(dir.join(name), "x").unwrap();
        }
        let targets = HashMap::from([(dir.clone(), HashSet::from(["a.obj".to_string()]))]);
        assert_eq!(sweep(&targets), 2);
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, [".koebe-9-1.b.obj", "a.obj"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
