//! Errors of the picture functions.

/// What can go wrong when drawing a picture. Each variant names the element at fault.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// The requested image is empty or too large.
    #[error("image size {width} x {height} is not drawable (each side must be 1..={max} pixels)")]
    ImageSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Largest allowed side.
        max: u32,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {face} refers to vertex {vertex}, but there are only {vertex_count} vertices"
    )]
    VertexIndex {
        /// Index of the triangle.
        face: usize,
        /// The out-of-range vertex index.
        vertex: u32,
        /// Number of vertices given.
        vertex_count: usize,
    },
    /// A per-face or per-vertex array has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    Length {
        /// Which array.
        what: &'static str,
        /// Expected number of entries.
        expected: usize,
        /// Number given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("{what} {index} is not finite")]
    NonFinite {
        /// Which kind of element (vertex, uv, circle, polygon point).
        what: &'static str,
        /// Its index.
        index: usize,
    },
    /// An option has a value that cannot be drawn.
    #[error("option {name}: {reason}")]
    InvalidOption {
        /// The option's name.
        name: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// The view direction and the up vector are parallel (or zero), so no image plane is defined.
    #[error("view direction {direction:?} and up vector {up:?} do not span an image plane")]
    DegenerateView {
        /// View direction given.
        direction: [f64; 3],
        /// Up vector given.
        up: [f64; 3],
    },
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// Writing the PNG file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file that could not be written.
        path: String,
        /// The underlying I/O error.
        source: std::io::Error,
    },
}
