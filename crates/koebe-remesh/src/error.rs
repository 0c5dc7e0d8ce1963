//! Errors of remeshing and of the quality measures, naming the element at fault.

use koebe_conformal::ConformalError;
use koebe_discrete::delaunay::DelaunayError;
use koebe_discrete::DiscreteError;
use koebe_mesh::MeshError;
use thiserror::Error;

/// Why a remeshing or a quality measure failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RemeshError {
    /// The conformal map of the input failed (wrong topology, degenerate faces, ...).
    #[error(transparent)]
    Conformal(#[from] ConformalError),
    /// The triangulation of the parameter domain failed (its boundary folds over itself).
    #[error("the parameter domain cannot be triangulated: {0}")]
    Delaunay(#[from] DelaunayError),
    /// Point location or transfer failed.
    #[error(transparent)]
    Discrete(#[from] DiscreteError),
    /// The mesh is invalid.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// An option is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The surface's topology does not fit (not a connected orientable manifold, or not a disk
    /// where one is needed).
    #[error("{0}")]
    Topology(String),
    /// A mesh has no faces.
    #[error("the {0} mesh has no faces")]
    Empty(&'static str),
}
