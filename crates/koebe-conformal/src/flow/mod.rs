//! Discrete curvature flows by vertex scaling: CETM / discrete Yamabe, cone metrics (DESIGN section 4).
//!
//! - [`cetm`]: conformal equivalence of triangle meshes (Springborn, Schroder, Pinkall 2008),
//!   Newton's method on its convex energy, with intrinsic Delaunay Ptolemy flips after every
//!   step so that it cannot get stuck on a degenerate triangle (Gillespie, Springborn, Crane
//!   2021). Targets: curvature at interior vertices with fixed scale factors or prescribed
//!   geodesic curvature on the boundary, closed surfaces with one pinned scale factor.
//! - [`cones`]: flattening with cone singularities, given or placed greedily, cut through the
//!   cones and laid out, with the area distortion it saves.
//! - [`lobachevsky`]: Milnor's Lobachevsky function, the building block of the energy.

pub mod bff_cones;
mod bff_cut;
pub mod cetm;
pub mod cones;
pub mod lobachevsky;
pub mod spherical;

pub use bff_cones::{bff_cone_flatten, BffConeFlattening, ConeSurface};
pub use bff_cut::seam_gap;
pub use cetm::{
    cetm, cetm_mesh, CetmOptions, CetmProblem, CetmResult, CetmTarget, FlatLayout, VertexTarget,
};
pub use cones::{
    cone_flatten, unflipped_edges, AreaDistortion, ConeFlattening, ConeOptions, ConePlacement,
};
pub use lobachevsky::lobachevsky;
pub use spherical::{spherical_cetm, spherical_cetm_with_pole, SphericalCetm};

use crate::error::ConformalError;
use koebe_discrete::intrinsic::IntrinsicError;
use koebe_discrete::DiscreteError;
use koebe_linalg::LinalgError;
use koebe_mesh::MeshError;
use thiserror::Error;

/// What went wrong in a curvature flow, naming the element at fault.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FlowError {
    /// The target curvatures do not satisfy Gauss-Bonnet (needed when no scale factor is
    /// fixed): their sum must be `2 pi chi` within `1e-9`.
    #[error("target curvatures sum to {sum} rad, but Gauss-Bonnet needs 2 pi chi = {expected} (chi = {euler_characteristic})")]
    GaussBonnet {
        /// Sum of the prescribed curvatures (interior and boundary), radians.
        sum: f64,
        /// `2 pi chi`.
        expected: f64,
        /// The Euler characteristic of the surface.
        euler_characteristic: i64,
    },
    /// A per-vertex target that cannot be used.
    #[error("vertex {vertex}: {reason}")]
    InvalidTarget {
        /// The vertex.
        vertex: usize,
        /// Why.
        reason: String,
    },
    /// An array whose length does not fit the triangulation.
    #[error("expected {expected} {what}, found {found}")]
    CountMismatch {
        /// What the array holds.
        what: &'static str,
        /// The length needed.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// An option or argument outside its range.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// The line search found no step that decreases the energy.
    #[error("Newton iteration {iteration}: the line search found no decrease of the energy (residual {residual:e})")]
    LineSearch {
        /// The iteration.
        iteration: usize,
        /// The curvature residual there.
        residual: f64,
    },
    /// An intrinsic triangulation failure (flip, layout, invalid triangle).
    #[error("intrinsic triangulation: {0}")]
    Intrinsic(#[from] IntrinsicError),
    /// A linear algebra failure (Hessian not positive definite).
    #[error("linear algebra: {0}")]
    Linalg(#[from] LinalgError),
    /// An operator failure from `koebe-discrete`.
    #[error("operator: {0}")]
    Discrete(#[from] DiscreteError),
    /// A mesh failure from `koebe-mesh`.
    #[error("mesh: {0}")]
    Mesh(#[from] MeshError),
    /// A failure of another map used on the way (e.g. the topology check).
    #[error("{0}")]
    Conformal(#[from] ConformalError),
}
