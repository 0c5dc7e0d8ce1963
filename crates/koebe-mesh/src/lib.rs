//! Triangle meshes for Koebe (layer 0): the [`TriMesh`] type, readers and writers, validation,
//! halfedge connectivity, topology (boundary loops, components, Euler characteristic, genus,
//! orientability), the [`Surface`] value that every map takes (mesh, halfedges and topology built
//! once, with one topology gate), per-face and per-corner geometry, and opt-in repair.
//!
//! This crate has no linear algebra dependency; see DESIGN section 1.

pub mod connectivity;
pub mod error;
pub mod geometry;
pub mod io;
pub mod repair;
pub mod surface;
pub mod topology;
pub mod trimesh;
pub mod validate;

pub use error::MeshError;
pub use surface::{AsSurface, Surface, SurfaceKind, TopologyMismatch};
pub use trimesh::TriMesh;
