//! Errors of the discrete operators, naming the element at fault.

use koebe_linalg::LinalgError;
use thiserror::Error;

/// What is wrong with the input of an operator.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DiscreteError {
    /// A face with zero area (collinear corners, or edge lengths that violate or only just meet the
    /// triangle inequality): its cotangents, gradient and any per-area quantity are infinite.
    #[error("face {face} is degenerate (area {area:e}): its cotangent weights are infinite")]
    DegenerateFace { face: usize, area: f64 },
    /// A face whose positions or edge lengths are NaN, infinite or (for lengths) negative.
    #[error("face {face} has a non-finite or negative position or edge length")]
    NonFiniteFace { face: usize },
    /// A triangle refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but there are only {vertex_count} vertices")]
    VertexOutOfRange {
        face: usize,
        vertex: usize,
        vertex_count: usize,
    },
    /// A boundary loop refers to a vertex that does not exist.
    #[error("boundary loop {boundary_loop} refers to vertex {vertex}, but there are only {vertex_count} vertices")]
    LoopVertexOutOfRange {
        boundary_loop: usize,
        vertex: usize,
        vertex_count: usize,
    },
    /// An array has the wrong length.
    #[error("expected {expected} {what}, found {found}")]
    CountMismatch {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// The sparse assembly failed (cannot happen for in-range indices; kept for completeness).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
}
