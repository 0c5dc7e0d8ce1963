//! Mesh and per-vertex overlay readers and writers.
//!
//! Formats: OBJ (through `tobj`), OFF, PLY (ASCII and binary), STL (ASCII and binary), GIfTI surfaces
//! and data arrays, FreeSurfer binary surfaces and curv overlays, and plain-text overlays. A trailing
//! `.gz` on any name means the content is gzip-compressed (read and written transparently).
//!
//! Every reader keeps the file's vertex order and indices: vertex `i` of the file is vertex `i` of the
//! [`TriMesh`] (STL, which has no shared vertices, is the exception: its corners are welded in order of
//! first appearance). Polygons are fan-triangulated and counted. Malformed input gives an [`IoError`]
//! naming the file and the line (text formats) or byte offset (binary formats) at fault; no input makes
//! a reader panic, and no header count makes it allocate more than the data could hold. Content,
//! vertex and face counts beyond [`ReadLimits`] (a file of many gigabytes, a `.gz` that inflates to
//! them, a header that declares 10^12 vertices) stop the reader with an error naming the limit.
//!
//! Writers write to a temporary file beside the target ([`temporary_path`]) and rename it into
//! place, so a failed write leaves no half-written file.

mod freesurfer;
mod gifti;
mod limits;
mod obj;
mod off;
mod ply;
mod stl;
mod temporary;
mod text;
mod vertex_files;

pub use vertex_files::{
    data_lines, encode_uv_csv, parse_angle, read_cone_file, read_csv_rows, read_curvature_file,
    read_indexed_pairs, read_landmark_file, read_vertex_rows, VertexFileError,
};

pub use limits::ReadLimits;
pub use temporary::{temporary_path, temporary_target};

use crate::error::MeshError;
use crate::trimesh::TriMesh;
use limits::decompress_if_gzip;
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A mesh file format, as chosen by [`detect_format`] or named by the caller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// Object File Format (`.off`).
    Off,
    /// Stanford polygon file (`.ply`), ASCII or binary.
    Ply,
    /// Stereolithography (`.stl`), ASCII or binary.
    Stl,
    /// GIfTI surface (`.surf.gii`, `.gii`).
    Gifti,
    /// FreeSurfer binary triangle surface (`lh.pial`, `rh.white`, ...).
    FreeSurfer,
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MeshFormat::Obj => "OBJ",
            MeshFormat::Off => "OFF",
            MeshFormat::Ply => "PLY",
            MeshFormat::Stl => "STL",
            MeshFormat::Gifti => "GIfTI",
            MeshFormat::FreeSurfer => "FreeSurfer surface",
        })
    }
}

/// A per-vertex overlay format, as chosen by [`detect_overlay_format`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OverlayFormat {
    /// FreeSurfer "new" curv format (magic `0xFFFFFF`, big-endian float32 values).
    FreeSurferCurv,
    /// GIfTI data array (`.shape.gii`, `.func.gii`, `.gii`).
    Gifti,
    /// Plain text, one value a line (`#` starts a comment).
    Text,
}

/// Where in a file a problem was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// 1-based line of a text file.
    Line(usize),
    /// 0-based byte offset into the (decompressed) content of a binary file.
    Byte(usize),
    /// The file as a whole.
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}: "),
            Location::Byte(b) => write!(f, "byte {b}: "),
            Location::File => Ok(()),
        }
    }
}

/// Why a mesh or overlay could not be read or written.
#[derive(Debug, Error)]
pub enum IoError {
    /// The operating system refused to open, read, write or rename the file.
    #[error("{}: {source}", path.display())]
    Os {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The name does not say which format the file has, and its content does not either.
    #[error("{}: cannot tell the format: {reason}", path.display())]
    UnknownFormat {
        /// The file concerned.
        path: PathBuf,
        /// What was looked at.
        reason: String,
    },
    /// The content does not follow the format: `message` says what was expected.
    #[error("{file}: {format}: {location}{message}")]
    Parse {
        /// The file concerned (`<bytes>` for in-memory input).
        file: String,
        /// The format being read.
        format: &'static str,
        /// The line or byte offset of the problem.
        location: Location,
        /// What was found and what was expected.
        message: String,
    },
    /// The content parsed but does not make a mesh (a face refers to a missing vertex, ...).
    #[error("{file}: {location}{source}")]
    Mesh {
        /// The file concerned.
        file: String,
        /// The line or byte offset of the face at fault, where known.
        location: Location,
        /// The mesh construction error.
        source: MeshError,
    },
    /// The data handed to a writer cannot be written in the requested format.
    #[error("{}: cannot write: {reason}", path.display())]
    Unwritable {
        /// The target file.
        path: PathBuf,
        /// What is wrong with the data.
        reason: String,
    },
}

/// A parse failure before the file name is attached: what the format readers return.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ParseError {
    pub location: Location,
    pub message: String,
}

impl ParseError {
    pub(crate) fn line(line: usize, message: impl Into<String>) -> Self {
        Self {
            location: Location::Line(line),
            message: message.into(),
        }
    }
    pub(crate) fn byte(offset: usize, message: impl Into<String>) -> Self {
        Self {
            location: Location::Byte(offset),
            message: message.into(),
        }
    }
    pub(crate) fn file(message: impl Into<String>) -> Self {
        Self {
            location: Location::File,
            message: message.into(),
        }
    }
}

/// What a format reader produces before the mesh is checked.
#[derive(Debug, Default)]
pub(crate) struct RawMesh {
    pub positions: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    pub polygons_triangulated: usize,
    /// Faces (polygons) in the file, for formats that may hold polygons; `None` means one per triangle.
    pub source_faces: Option<usize>,
    pub welded_vertices: usize,
    pub face_lines: Option<Vec<u32>>,
    pub uv: Option<Vec<[f64; 2]>>,
}

/// A mesh as read from a file, with what the reader did to it and where each face came from.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMesh {
    /// The mesh, vertex order and indices as in the file.
    pub mesh: TriMesh,
    /// The format it was read as.
    pub format: MeshFormat,
    /// How many polygons with more than three corners were fan-triangulated.
    pub polygons_triangulated: usize,
    /// How many faces (polygons of any size) the file holds; equals the triangle count unless
    /// polygons were fan-triangulated.
    pub source_faces: usize,
    /// How many corners were merged into an earlier vertex at the same position (STL only; 0 otherwise).
    pub welded_vertices: usize,
    /// For text formats, the 1-based source line of each triangle (#F entries; the triangles of one
    /// fan-triangulated polygon share its line). `None` for binary formats.
    pub face_lines: Option<Vec<u32>>,
    /// Per-vertex texture coordinates (#V by 2), where the file has them per vertex (OBJ `vt` used
    /// consistently by every corner of a vertex, PLY `u`/`v`, `s`/`t` or `texture_u`/`texture_v`).
    pub uv: Option<Vec<[f64; 2]>>,
}

/// Chooses the mesh format from a file name: `.obj`, `.off`, `.ply`, `.stl`, `.gii` (including
/// `.surf.gii`), and FreeSurfer surfaces by the `lh.`/`rh.` name prefix or a `.pial`, `.white`,
/// `.sphere`, `.inflated`, `.orig`, `.smoothwm` suffix; a trailing `.gz` is looked through.
///
/// Fails with [`IoError::UnknownFormat`] for any other name ([`read_mesh`] then also tries the
/// FreeSurfer magic bytes).
pub fn detect_format(path: &Path) -> Result<MeshFormat, IoError> {
    let name = file_name_lower(path);
    let stem = name.strip_suffix(".gz").unwrap_or(&name);
    let ext = stem.rsplit_once('.').map(|(_, e)| e).unwrap_or("");
    let format = match ext {
        "obj" => Some(MeshFormat::Obj),
        "off" => Some(MeshFormat::Off),
        "ply" => Some(MeshFormat::Ply),
        "stl" => Some(MeshFormat::Stl),
        "gii" => Some(MeshFormat::Gifti),
        "pial" | "white" | "sphere" | "inflated" | "orig" | "smoothwm" | "midthickness" => {
            Some(MeshFormat::FreeSurfer)
        }
        _ if stem.starts_with("lh.") || stem.starts_with("rh.") => Some(MeshFormat::FreeSurfer),
        _ => None,
    };
    format.ok_or_else(|| IoError::UnknownFormat {
        path: path.to_path_buf(),
        reason: format!(
            "the name {name:?} has no known mesh extension (.obj, .off, .ply, .stl, .gii, optionally .gz) \
             and no lh./rh. prefix"
        ),
    })
}

/// Chooses the overlay format of a file: FreeSurfer curv by its magic bytes, GIfTI by a `.gii`
/// extension, plain text otherwise (`content` is the decompressed file content).
pub fn detect_overlay_format(path: &Path, content: &[u8]) -> OverlayFormat {
    let name = file_name_lower(path);
    let stem = name.strip_suffix(".gz").unwrap_or(&name);
    if content.starts_with(&freesurfer::CURV_MAGIC) {
        OverlayFormat::FreeSurferCurv
    } else if stem.ends_with(".gii") {
        OverlayFormat::Gifti
    } else {
        OverlayFormat::Text
    }
}

/// Reads a mesh file, choosing the format with [`detect_format`] (falling back to the FreeSurfer
/// magic bytes), decompressing a `.gz` file (or any content starting with the gzip magic), within
/// the default [`ReadLimits`].
///
/// Fails with [`IoError::Os`] if the file cannot be read, [`IoError::UnknownFormat`] if the format
/// cannot be told, [`IoError::Parse`] naming the line or byte offset of malformed content (also for
/// an empty file, for one that holds no faces, and for one beyond the limits), and [`IoError::Mesh`]
/// if a face refers to a vertex that does not exist. NaN coordinates are read as they are: they are
/// a validation finding.
pub fn read_mesh(path: &Path) -> Result<LoadedMesh, IoError> {
    read_mesh_with_limits(path, &ReadLimits::default())
}

/// [`read_mesh`] within `limits` (raise them to read files larger than the defaults allow).
pub fn read_mesh_with_limits(path: &Path, limits: &ReadLimits) -> Result<LoadedMesh, IoError> {
    let bytes = read_file(path, limits)?;
    let file = path.display().to_string();
    let content = decompress_if_gzip(&bytes, &file, limits)?;
    let format = match detect_format(path) {
        Ok(f) => f,
        Err(e) => {
            if content.starts_with(&freesurfer::SURFACE_MAGIC) {
                MeshFormat::FreeSurfer
            } else {
                return Err(e);
            }
        }
    };
    read_decompressed(&content, format, &file, limits)
}

/// Reads a mesh of a known format from bytes in memory (gzip-compressed content is decompressed
/// first) within the default [`ReadLimits`]. Errors name the file `<bytes>`; see [`read_mesh`] for
/// the failures.
pub fn read_mesh_from_bytes(bytes: &[u8], format: MeshFormat) -> Result<LoadedMesh, IoError> {
    read_mesh_from_bytes_with_limits(bytes, format, &ReadLimits::default())
}

/// [`read_mesh_from_bytes`] within `limits`.
pub fn read_mesh_from_bytes_with_limits(
    bytes: &[u8],
    format: MeshFormat,
    limits: &ReadLimits,
) -> Result<LoadedMesh, IoError> {
    let file = "<bytes>";
    let content = decompress_if_gzip(bytes, file, limits)?;
    read_decompressed(&content, format, file, limits)
}

fn read_decompressed(
    content: &[u8],
    format: MeshFormat,
    file: &str,
    limits: &ReadLimits,
) -> Result<LoadedMesh, IoError> {
    if content.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(parse_error(
            file,
            format_name(format),
            ParseError::file("the file is empty"),
        ));
    }
    let parsed = match format {
        MeshFormat::Obj => obj::read(content),
        MeshFormat::Off => off::read(content, limits),
        MeshFormat::Ply => ply::read(content, limits),
        MeshFormat::Stl => stl::read(content, limits),
        MeshFormat::Gifti => gifti::read_surface(content, limits),
        MeshFormat::FreeSurfer => freesurfer::read_surface(content, limits),
    };
    // Formats without a header count (OBJ, ASCII STL) and fan triangulation are checked here.
    let raw = parsed
        .and_then(|raw| {
            limits.check_vertices(raw.positions.len(), Location::File)?;
            limits.check_faces(raw.triangles.len(), Location::File)?;
            Ok(raw)
        })
        .map_err(|e| parse_error(file, format_name(format), e))?;
    if raw.triangles.is_empty() {
        return Err(parse_error(
            file,
            format_name(format),
            ParseError::file(format!(
                "the file holds no faces ({} vertices): expected a triangle mesh",
                raw.positions.len()
            )),
        ));
    }
    let source_faces = raw.source_faces.unwrap_or(raw.triangles.len());
    let RawMesh {
        positions,
        triangles,
        polygons_triangulated,
        source_faces: _,
        welded_vertices,
        face_lines,
        uv,
    } = raw;
    let mesh = TriMesh::new(positions, triangles).map_err(|source| {
        let location = match &source {
            MeshError::IndexOutOfRange { face, .. } => {
                if let Some(line) = face_lines.as_ref().and_then(|l| l.get(*face)) {
                    Location::Line(*line as usize)
                } else {
                    Location::File
                }
            }
            _ => Location::File,
        };
        IoError::Mesh {
            file: file.to_string(),
            location,
            source,
        }
    })?;
    Ok(LoadedMesh {
        mesh,
        format,
        polygons_triangulated,
        source_faces,
        welded_vertices,
        face_lines,
        uv,
    })
}

/// Reads a per-vertex overlay (#V values): FreeSurfer curv (`lh.sulc`, `lh.curv`, ...), a GIfTI
/// data array (`.shape.gii`, `.func.gii`, optionally `.gz`; the first array that is neither a
/// point set nor a triangle list), or plain text with one value a line (`#` comments and blank lines
/// skipped; `nan` is a value, an unparsable number an error), within the default [`ReadLimits`]
/// (at most [`ReadLimits::max_vertices`] values).
///
/// Fails like [`read_mesh`], naming the line or byte offset at fault.
pub fn read_overlay(path: &Path) -> Result<Vec<f64>, IoError> {
    read_overlay_with_limits(path, &ReadLimits::default())
}

/// [`read_overlay`] within `limits`.
pub fn read_overlay_with_limits(path: &Path, limits: &ReadLimits) -> Result<Vec<f64>, IoError> {
    let bytes = read_file(path, limits)?;
    let file = path.display().to_string();
    let content = decompress_if_gzip(&bytes, &file, limits)?;
    let format = detect_overlay_format(path, &content);
    read_overlay_decompressed(&content, format, &file, limits)
}

/// Reads a per-vertex overlay of a known format from bytes in memory (gzip content decompressed
/// first) within the default [`ReadLimits`]; see [`read_overlay`].
pub fn read_overlay_from_bytes(bytes: &[u8], format: OverlayFormat) -> Result<Vec<f64>, IoError> {
    read_overlay_from_bytes_with_limits(bytes, format, &ReadLimits::default())
}

/// [`read_overlay_from_bytes`] within `limits`.
pub fn read_overlay_from_bytes_with_limits(
    bytes: &[u8],
    format: OverlayFormat,
    limits: &ReadLimits,
) -> Result<Vec<f64>, IoError> {
    let file = "<bytes>";
    let content = decompress_if_gzip(bytes, file, limits)?;
    read_overlay_decompressed(&content, format, file, limits)
}

fn read_overlay_decompressed(
    content: &[u8],
    format: OverlayFormat,
    file: &str,
    limits: &ReadLimits,
) -> Result<Vec<f64>, IoError> {
    let (name, parsed) = match format {
        OverlayFormat::FreeSurferCurv => {
            ("FreeSurfer curv", freesurfer::read_curv(content, limits))
        }
        OverlayFormat::Gifti => ("GIfTI", gifti::read_overlay(content, limits)),
        OverlayFormat::Text => ("text overlay", text::read_overlay(content)),
    };
    parsed
        .and_then(|values| {
            limits.check_vertices(values.len(), Location::File)?;
            Ok(values)
        })
        .map_err(|e| parse_error(file, name, e))
}

/// How [`write_mesh`] writes.
#[derive(Clone, Copy, Debug)]
pub struct WriteOptions<'a> {
    /// Per-vertex texture coordinates (#V by 2) to write: OBJ `vt` lines (one per vertex, faces
    /// `f a/a b/b c/c`) and PLY `u`, `v` float properties. Ignored by OFF and GIfTI.
    pub uv: Option<&'a [[f64; 2]]>,
    /// PLY only: write `format ascii 1.0` instead of `binary_little_endian` (default `false`).
    pub ply_ascii: bool,
    /// GIfTI only: how the data arrays are encoded (default [`GiftiEncoding::GzipBase64`]).
    pub gifti_encoding: GiftiEncoding,
}

impl Default for WriteOptions<'_> {
    fn default() -> Self {
        Self {
            uv: None,
            ply_ascii: false,
            gifti_encoding: GiftiEncoding::GzipBase64,
        }
    }
}

/// The encoding of GIfTI data arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GiftiEncoding {
    /// Whitespace-separated decimal numbers.
    Ascii,
    /// Little-endian binary, base64-encoded.
    Base64,
    /// Little-endian binary, zlib-deflated, then base64-encoded (the usual choice).
    GzipBase64,
}

/// Writes a mesh; the format is chosen by [`detect_format`] from `path` (OBJ, OFF, PLY or GIfTI;
/// STL and FreeSurfer surfaces are read-only), and a trailing `.gz` compresses the output.
///
/// OBJ and ASCII PLY write the shortest decimal that reads back to the same `f64`, binary PLY writes
/// `double` coordinates, GIfTI writes float32 coordinates and int32 triangles (its usual types).
/// The file is written to a temporary name beside `path` and renamed into place.
///
/// Fails with [`IoError::Unwritable`] if `options.uv` has a length other than #V, with
/// [`IoError::UnknownFormat`] for an unsupported name, and with [`IoError::Os`] if writing fails.
pub fn write_mesh(path: &Path, mesh: &TriMesh, options: &WriteOptions<'_>) -> Result<(), IoError> {
    if let Some(uv) = options.uv {
        if uv.len() != mesh.vertex_count() {
            return Err(IoError::Unwritable {
                path: path.to_path_buf(),
                reason: format!(
                    "{} texture coordinates for {} vertices",
                    uv.len(),
                    mesh.vertex_count()
                ),
            });
        }
    }
    let format = detect_format(path)?;
    let bytes = encode_mesh(mesh, format, options).map_err(|reason| IoError::Unwritable {
        path: path.to_path_buf(),
        reason,
    })?;
    write_file_atomically(path, &bytes)
}

/// Encodes a mesh in `format` into bytes (uncompressed); see [`write_mesh`]. Fails (with a reason)
/// for STL and FreeSurfer, which have no writer.
pub fn encode_mesh(
    mesh: &TriMesh,
    format: MeshFormat,
    options: &WriteOptions<'_>,
) -> Result<Vec<u8>, String> {
    let uv = options.uv.filter(|uv| uv.len() == mesh.vertex_count());
    match format {
        MeshFormat::Obj => Ok(obj::write(mesh, uv)),
        MeshFormat::Off => Ok(off::write(mesh)),
        MeshFormat::Ply => Ok(ply::write(mesh, uv, options.ply_ascii)),
        MeshFormat::Gifti => Ok(gifti::write_surface(mesh, options.gifti_encoding)),
        MeshFormat::Stl | MeshFormat::FreeSurfer => {
            Err(format!("writing {format} files is not supported"))
        }
    }
}

/// Writes a per-vertex overlay: a GIfTI data array (NIFTI_INTENT_SHAPE, float32, gzip-base64) if
/// the name ends in `.gii` (e.g. `lh.sulc.shape.gii`), plain text with one value a line otherwise
/// (shortest decimal that reads back to the same `f64`); a trailing `.gz` compresses the output.
/// Written atomically like [`write_mesh`]; fails with [`IoError::Os`] if writing fails.
pub fn write_overlay(path: &Path, values: &[f64]) -> Result<(), IoError> {
    let name = file_name_lower(path);
    let stem = name.strip_suffix(".gz").unwrap_or(&name);
    let bytes = if stem.ends_with(".gii") {
        gifti::write_overlay(values, GiftiEncoding::GzipBase64)
    } else {
        text::write_overlay(values)
    };
    write_file_atomically(path, &bytes)
}

/// Encodes a FreeSurfer binary triangle surface (magic `0xFFFFFE`, big-endian float32 coordinates and
/// int32 indices), as read by [`read_mesh`] for names like `lh.pial`.
pub fn encode_freesurfer_surface(mesh: &TriMesh) -> Vec<u8> {
    freesurfer::write_surface(mesh)
}

/// Encodes a FreeSurfer "new" curv overlay (magic `0xFFFFFF`, #V big-endian float32 values) for a
/// surface of `face_count` faces, as read by [`read_overlay`] for names like `lh.sulc`.
pub fn encode_freesurfer_curv(values: &[f64], face_count: usize) -> Vec<u8> {
    freesurfer::write_curv(values, face_count)
}

// ---------------------------------------------------------------------------------------------
// Helpers shared by the format modules.

fn format_name(format: MeshFormat) -> &'static str {
    match format {
        MeshFormat::Obj => "OBJ",
        MeshFormat::Off => "OFF",
        MeshFormat::Ply => "PLY",
        MeshFormat::Stl => "STL",
        MeshFormat::Gifti => "GIfTI",
        MeshFormat::FreeSurfer => "FreeSurfer surface",
    }
}

/// The error of `file`; line breaks inside the message (a quoted piece of the content) are
/// written as `\n`, so that every message is one line.
fn parse_error(file: &str, format: &'static str, e: ParseError) -> IoError {
    IoError::Parse {
        file: file.to_string(),
        format,
        location: e.location,
        message: e.message.replace('\r', "\\r").replace('\n', "\\n"),
    }
}

fn file_name_lower(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default()
}

/// The bytes of the file at `path`, refusing before reading one larger than `limits.max_bytes`.
fn read_file(path: &Path, limits: &ReadLimits) -> Result<Vec<u8>, IoError> {
    let os = |source| IoError::Os {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(os)?.len();
    limits
        .check_bytes(size, "the file", Location::File)
        .map_err(|e| parse_error(&path.display().to_string(), "file", e))?;
    std::fs::read(path).map_err(os)
}

fn write_file_atomically(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let name = file_name_lower(path);
    let compressed;
    let data: &[u8] = if name.ends_with(".gz") {
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        let done = enc.write_all(bytes).and_then(|_| enc.finish());
        compressed = done.map_err(|source| IoError::Os {
            path: path.to_path_buf(),
            source,
        })?;
        &compressed
    } else {
        bytes
    };
    let temp = temporary_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&temp)?;
        f.write_all(data)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&temp, path)
    })();
    result.map_err(|source| {
        let _ = std::fs::remove_file(&temp);
        IoError::Os {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Capacity to reserve for `count` items of at least `min_item_bytes` bytes each in a buffer of
/// `available` bytes: a lying header count cannot make a reader allocate more than the data holds.
pub(crate) fn capped_capacity(count: usize, min_item_bytes: usize, available: usize) -> usize {
    count.min(available / min_item_bytes.max(1))
}

/// Fan-triangulates a polygon (corners `poly`, at least three) into `out`: (p0, p1, p2),
/// (p0, p2, p3), ... Returns the number of triangles added.
pub(crate) fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) -> usize {
    let Some((&first, rest)) = poly.split_first() else {
        return 0;
    };
    let mut n = 0;
    for w in rest.windows(2) {
        out.push([first, w[0], w[1]]);
        n += 1;
    }
    n
}

/// Parses a decimal number; Rust's parser accepts `nan`, `inf` and exponents. Used by every text
/// reader so they agree on what a number is.
pub(crate) fn parse_f64(token: &str) -> Option<f64> {
    token.parse::<f64>().ok()
}

/// Writes `x` as the shortest decimal that parses back to the same `f64`.
pub(crate) fn push_f64(out: &mut Vec<u8>, x: f64) {
    let _ = write!(out, "{x}");
}

/// Writes `values` with [`push_f64`], separated by single spaces (no line end).
pub(crate) fn push_f64s(out: &mut Vec<u8>, values: &[f64]) {
    for (k, &x) in values.iter().enumerate() {
        if k > 0 {
            out.push(b' ');
        }
        push_f64(out, x);
    }
}

/// The lines of a text file with their 1-based numbers, `#` comments and surrounding whitespace
/// removed, blank lines skipped. Fails on content that is not UTF-8, naming the line.
pub(crate) fn content_lines(
    content: &[u8],
) -> impl Iterator<Item = Result<(usize, &str), ParseError>> {
    content
        .split(|&b| b == b'\n')
        .enumerate()
        .filter_map(|(i, raw)| {
            let line = i + 1;
            let text = match std::str::from_utf8(raw) {
                Ok(t) => t,
                Err(_) => return Some(Err(ParseError::line(line, "the line is not UTF-8 text"))),
            };
            let text = text.split('#').next().unwrap_or("").trim();
            if text.is_empty() {
                None
            } else {
                Some(Ok((line, text)))
            }
        })
}

/// A cursor over binary content that reports the byte offset of what it could not read.
pub(crate) struct ByteCursor<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> ByteCursor<'a> {
    pub(crate) fn new(data: &'a [u8], pos: usize) -> Self {
        Self { data, pos }
    }
    pub(crate) fn pos(&self) -> usize {
        self.pos
    }
    pub(crate) fn remaining(&self) -> usize {
        self.data.len().saturating_sub(self.pos)
    }
    /// Takes `n` bytes, or fails naming `what` was expected and where the data ended.
    pub(crate) fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], ParseError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.data.len());
        match end {
            Some(end) => {
                let s = &self.data[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(ParseError::byte(
                self.pos,
                format!(
                    "expected {n} bytes of {what}, but the data ends after {} bytes",
                    self.remaining()
                ),
            )),
        }
    }
    pub(crate) fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], ParseError> {
        let s = self.take(N, what)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }
    pub(crate) fn i32_be(&mut self, what: &str) -> Result<i32, ParseError> {
        Ok(i32::from_be_bytes(self.array(what)?))
    }
    pub(crate) fn f32_be(&mut self, what: &str) -> Result<f32, ParseError> {
        Ok(f32::from_be_bytes(self.array(what)?))
    }
}
