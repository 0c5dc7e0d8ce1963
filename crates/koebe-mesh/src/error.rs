//! Errors of mesh construction and of the topology checks that maps rely on.

use thiserror::Error;

/// What is wrong with a mesh, naming the element at fault.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MeshError {
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "face {face} refers to vertex {vertex}, but the mesh has only {vertex_count} vertices"
    )]
    IndexOutOfRange {
        face: usize,
        vertex: usize,
        vertex_count: usize,
    },
    /// More vertices than `u32` indices can address.
    #[error("{count} vertices do not fit 32-bit indices")]
    TooManyVertices { count: usize },
    /// An array has the wrong length for this mesh.
    #[error("expected {expected} {what}, found {found}")]
    CountMismatch {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// An edge shared by more than two faces.
    #[error("non-manifold edge ({a}, {b}): shared by {faces} faces")]
    NonManifoldEdge { a: usize, b: usize, faces: usize },
    /// A vertex whose link is not a single fan.
    #[error("non-manifold vertex {vertex}: its faces form {fans} separate fans")]
    NonManifoldVertex { vertex: usize, fans: usize },
    /// Two faces that traverse a shared edge in the same direction.
    #[error("faces {f0} and {f1} are oriented inconsistently across edge ({a}, {b})")]
    InconsistentOrientation {
        f0: usize,
        f1: usize,
        a: usize,
        b: usize,
    },
    /// A triangle that names one vertex twice.
    #[error("face {face} repeats vertex {vertex}")]
    RepeatedVertex { face: usize, vertex: usize },
    /// More faces than the `u32` halfedge indices (`3 * face + corner`) can address.
    #[error("{count} faces do not fit 32-bit halfedge indices (at most {max})")]
    TooManyFaces { count: usize, max: usize },
    /// The topology does not fit what an algorithm needs.
    #[error("{0}")]
    Topology(String),
}
