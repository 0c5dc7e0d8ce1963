//! Files written so that they are either absent or complete: under a temporary name in the same
//! folder, renamed into place when done.

use crate::BatchError;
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
    /// Starts writing `path` (as `.NAME.PID.part` beside it), creating its folder.
    pub(crate) fn create(path: &Path) -> Result<Self, BatchError> {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| BatchError::io(parent, e))?;
        }
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let temporary = path.with_file_name(format!(".{name}.{}.part", std::process::id()));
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
