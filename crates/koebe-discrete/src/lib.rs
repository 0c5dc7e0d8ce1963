//! Discrete operators on triangle meshes for Koebe (layer 1), on `koebe-mesh` and `koebe-linalg`.
//!
//! - Laplacians: [`cotan_laplacian`] from positions, [`cotan_laplacian_from_lengths`] from an
//!   intrinsic metric, [`uniform_laplacian`] (graph, Tutte); positive semidefinite convention
//!   `L_ij = -(cot a_ij + cot b_ij) / 2`, `L_ii = -sum_j L_ij` (DESIGN section 4).
//! - Mass: [`lumped_mass`] (barycentric, `A/3` per corner), [`galerkin_mass`] (`A/6`, `A/12`),
//!   [`boundary_mass`] on boundary loops (the `B` of spectral conformal parameterization).
//! - Assembly of per-face 3 by 3 blocks: [`assemble_face_blocks`] (parallel, deterministic).
//! - Point location and transfer: [`locate::PlanarLocator`] (uniform-grid index over a planar
//!   triangulation), [`locate::interpolate`], [`locate::transfer`] (per-vertex data carried
//!   through a planar map: registration's composition, remeshing's lift).
//! - Constrained Delaunay triangulation of polygons with holes and Delaunay refinement on `spade`:
//!   [`delaunay::constrained_delaunay`], [`delaunay::ConstrainedDelaunay`].
//! - Complex numbers and Mobius transformations: [`mobius::Complex64`], [`mobius::disk_automorphism`],
//!   [`mobius::DiskMobius`] (isometries of the Poincare disk), [`mobius::Mobius`] (SL(2, C)).
//! - Gradients: [`face_gradients`], [`gradient_operator`], [`divergence`], [`divergence_operator`].
//!
//! Conventions of `koebe_mesh::geometry`: in face `[i, j, k]` corner 0 is at `i`, and
//! `lengths[f][c]` is the length of the edge opposite corner `c`.
//!
//! Degenerate faces (zero area) have infinite cotangents. The infallible Laplacians give such a
//! face explicit zero weights (pattern kept, matrix finite); the `try_` versions and every
//! gradient report it as [`DiscreteError::DegenerateFace`] naming the face.

mod assembly;
mod error;
mod gradient;
mod laplacian;
mod mass;

pub mod delaunay;
pub mod forms;
pub mod homology;
pub mod intrinsic;
pub mod locate;
pub mod mobius;
pub mod mollify;

pub use assembly::assemble_face_blocks;
pub use error::DiscreteError;
pub use gradient::{
    divergence, divergence_operator, face_gradients, gradient_basis, gradient_operator,
};
pub use laplacian::{
    cotan_laplacian, cotan_laplacian_from_lengths, face_cotangents, face_cotangents_from_lengths,
    face_cotangents_from_positions, try_cotan_laplacian, try_cotan_laplacian_from_lengths,
    uniform_laplacian, uniform_laplacian_from_triangles, FaceDefect,
};
pub use mass::{
    boundary_mass, boundary_mass_from_lengths, galerkin_mass, galerkin_mass_from_lengths,
    lumped_mass, lumped_mass_from_lengths, lumped_mass_matrix, MassKind,
};
