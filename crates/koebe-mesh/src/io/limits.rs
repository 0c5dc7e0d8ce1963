//! Limits on what a reader accepts, so that a file cannot make it use unbounded memory: the size of
//! the content (a file on disk, or what a `.gz` file or a GIfTI array inflates to) and the numbers of
//! vertices and faces a header declares or a file holds.

use super::{IoError, Location, ParseError};
use std::borrow::Cow;
use std::io::Read;

/// Upper bounds for the readers ([`super::read_mesh_with_limits`], [`super::read_overlay_with_limits`]).
/// A file beyond one stops with an [`IoError::Parse`] naming the limit and the field to raise; no
/// header count makes a reader allocate more than the data holds, whatever the limits.
///
/// The defaults (4 GiB of content, 100 million vertices, 200 million faces) are well above the
/// largest surfaces in use (a 7-million-vertex scan is about 500 MB as binary PLY) and below what
/// would exhaust a workstation's memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadLimits {
    /// Largest content in bytes: the file itself, its decompressed content when it is
    /// gzip-compressed, and the inflated bytes of every compressed GIfTI data array.
    pub max_bytes: u64,
    /// Largest number of vertices (or per-vertex overlay values) a file may declare or hold.
    pub max_vertices: usize,
    /// Largest number of faces (after fan triangulation) a file may declare or hold.
    pub max_faces: usize,
}

impl Default for ReadLimits {
    fn default() -> Self {
        Self {
            max_bytes: 4 << 30,
            max_vertices: 100_000_000,
            max_faces: 200_000_000,
        }
    }
}

impl ReadLimits {
    /// Fails if `count` vertices (declared by a header, or read) exceed [`ReadLimits::max_vertices`];
    /// `at` says where the count was found.
    pub(crate) fn check_vertices(&self, count: usize, at: Location) -> Result<(), ParseError> {
        check(count, self.max_vertices, "vertices", "max_vertices", at)
    }

    /// Fails if `count` faces exceed [`ReadLimits::max_faces`].
    pub(crate) fn check_faces(&self, count: usize, at: Location) -> Result<(), ParseError> {
        check(count, self.max_faces, "faces", "max_faces", at)
    }

    /// Fails if `bytes` of content exceed [`ReadLimits::max_bytes`]; `what` names the content.
    pub(crate) fn check_bytes(
        &self,
        bytes: u64,
        what: &str,
        at: Location,
    ) -> Result<(), ParseError> {
        if bytes > self.max_bytes {
            return Err(ParseError {
                location: at,
                message: format!(
                    "{what} is more than {} bytes, the reading limit (raise ReadLimits::max_bytes \
                     to read it)",
                    self.max_bytes
                ),
            });
        }
        Ok(())
    }

    /// Inflates `reader` into a buffer, failing once more than [`ReadLimits::max_bytes`] come out
    /// (so a small compressed stream that inflates to gigabytes stops at the limit) or if the stream
    /// is corrupt. `what` names the stream in the messages, `at` where it is.
    pub(crate) fn inflate(
        &self,
        reader: impl Read,
        capacity: usize,
        what: &str,
        at: Location,
    ) -> Result<Vec<u8>, ParseError> {
        let mut out = Vec::with_capacity(capacity.min(self.max_bytes as usize));
        reader
            .take(self.max_bytes.saturating_add(1))
            .read_to_end(&mut out)
            .map_err(|e| ParseError {
                location: at,
                message: format!("cannot inflate {what}: {e}"),
            })?;
        self.check_bytes(out.len() as u64, what, at)?;
        Ok(out)
    }
}

fn check(
    count: usize,
    max: usize,
    what: &str,
    field: &str,
    at: Location,
) -> Result<(), ParseError> {
    if count > max {
        return Err(ParseError {
            location: at,
            message: format!(
                "{count} {what} are more than {max}, the reading limit (raise ReadLimits::{field} to \
                 read them)"
            ),
        });
    }
    Ok(())
}

const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// The content of `bytes`, decompressed if it starts with the gzip magic (several concatenated
/// members are read as one stream), within `limits.max_bytes`.
pub(crate) fn decompress_if_gzip<'a>(
    bytes: &'a [u8],
    file: &str,
    limits: &ReadLimits,
) -> Result<Cow<'a, [u8]>, IoError> {
    let fail = |e: ParseError| IoError::Parse {
        file: file.to_string(),
        format: "gzip",
        location: e.location,
        message: e.message,
    };
    if !bytes.starts_with(&GZIP_MAGIC) {
        limits
            .check_bytes(bytes.len() as u64, "the file", Location::File)
            .map_err(fail)?;
        return Ok(Cow::Borrowed(bytes));
    }
    let decoder = flate2::read::MultiGzDecoder::new(bytes);
    let capacity = bytes.len().saturating_mul(4);
    limits
        .inflate(
            decoder,
            capacity,
            "the decompressed content",
            Location::File,
        )
        .map(Cow::Owned)
        .map_err(fail)
}
