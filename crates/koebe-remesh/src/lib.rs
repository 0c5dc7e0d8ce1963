//! Remeshing on conformal parameter domains for Koebe (layer 3), and mesh quality measures
//! (DESIGN section 4, Remeshing).
//!
//! A conformal map turns remeshing a surface into meshing planar domains: the surface is cut into
//! disk charts ([`chart`]), each chart's domain is triangulated by constrained Delaunay
//! refinement (`koebe_discrete::delaunay`, on `spade`), sized so that the lifted faces have the
//! target size on the surface ([`sizing`], `domain`), lifted back by point location and
//! barycentric interpolation in the chart's map ([`lift`]), improved against the angles on the
//! surface ([`improve`]) and welded along seams sampled once for both sides (`seams`).
//! [`quality`] measures any mesh on the surface and compares it with a reference.
//!
//! - [`remesh_surface`]: any connected orientable surface (disks, closed genus 0 through the
//!   sphere map, higher genus and several boundary loops through a cut graph), watertight, with
//!   the input's genus and boundary loops.
//! - [`remesh_disk`]: the same, for disk-like surfaces only.
//! - [`AdaptiveSampling::Transport`]: sampled uniformly on each chart's curvature-sensitive
//!   (optimal transport) map, so that the vertex density follows `1 + C |K| A / K_tot` on the
//!   surface.
//! - [`features::feature_edges`]: the creases kept with [`RemeshOptions::features`].
//! - [`mesh_quality`]: smallest angle, share under 30 degrees, shape quality, valence, genus,
//!   boundary loops; with a reference, Hausdorff distance and normal deviation.

pub mod chart;
mod domain;
pub mod error;
pub mod features;
pub mod improve;
pub mod lift;
pub mod quality;
pub mod remesh;
mod seams;
pub mod sizing;
mod transport;

pub use chart::ChartLayout;
pub use error::RemeshError;
pub use quality::{compare, mesh_quality, Comparison, MeshQuality};
pub use remesh::{
    remesh_disk, remesh_surface, AdaptiveSampling, BoundaryMode, RemeshOptions, RemeshReport,
    Remeshed, TargetSize,
};
