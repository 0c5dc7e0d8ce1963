//! Harmonic maps of a disk onto the unit disk with the boundary fixed on the unit circle by arc
//! length: Tutte's embedding (uniform weights) and the cotan-weight harmonic map (DESIGN section 4).
//!
//! The boundary loop is placed on the unit circle at polar angles proportional to its arc length
//! (3D edge lengths), its first vertex at angle 0, counter-clockwise; each interior coordinate then
//! solves `L_II x_I = -L_IB x_B` (one Cholesky of the interior block, both coordinates solved as
//! one complex right-hand side). With uniform weights and a convex boundary the map is a bijection
//! (Tutte 1963, Floater 2003); cotan weights can flip faces where angles exceed `pi / 2`.

use super::{
    check_result, circle_by_arc_length, extend_harmonically, DiskDomain, DiskMap, DiskMethod,
    InteriorDirichlet, SolveInfo,
};
use crate::error::ConformalError;
use koebe_discrete::uniform_laplacian;
use koebe_mesh::AsSurface;

/// The edge weights of a harmonic map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HarmonicWeights {
    /// Weight 1 on every edge (graph Laplacian): Tutte's embedding.
    Uniform,
    /// Cotan weights `(cot a_ij + cot b_ij) / 2` (discrete Dirichlet energy).
    Cotan,
}

/// Tutte's embedding of a disk-like `mesh`: the uniform-weight harmonic map with the boundary on
/// the unit circle by arc length. Bijective onto the disk (no flipped face).
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a disk, with
/// [`ConformalError::NonFiniteVertex`] / [`ConformalError::DegenerateFace`] for bad geometry, and
/// with [`ConformalError::Linalg`] if the interior block cannot be factored.
pub fn tutte_map(input: &impl AsSurface) -> Result<DiskMap, ConformalError> {
    harmonic_disk_map(input, HarmonicWeights::Uniform)
}

/// The cotan-weight harmonic map of a disk-like `mesh` with the boundary on the unit circle by
/// arc length. Fails like [`tutte_map`].
pub fn harmonic_map(input: &impl AsSurface) -> Result<DiskMap, ConformalError> {
    harmonic_disk_map(input, HarmonicWeights::Cotan)
}

/// The harmonic map of a disk-like `mesh` with the given `weights` and the boundary on the unit
/// circle by arc length. Fails like [`tutte_map`].
pub fn harmonic_disk_map(
    input: &impl AsSurface,
    weights: HarmonicWeights,
) -> Result<DiskMap, ConformalError> {
    let surface = input.as_surface()?;
    let mesh = surface.mesh();
    let domain = DiskDomain::new(&surface)?;
    let laplacian = match weights {
        HarmonicWeights::Uniform => uniform_laplacian(mesh),
        HarmonicWeights::Cotan => domain.laplacian(mesh),
    };
    let dirichlet = InteriorDirichlet::new(&laplacian, &domain)?;
    let circle = circle_by_arc_length(&domain.boundary_edge_lengths(mesh));
    let uv = extend_harmonically(&dirichlet, &domain, &circle);
    let method = match weights {
        HarmonicWeights::Uniform => DiskMethod::Tutte,
        HarmonicWeights::Cotan => DiskMethod::Harmonic,
    };
    check_result(
        &uv,
        if method == DiskMethod::Tutte {
            "tutte"
        } else {
            "harmonic"
        },
    )?;
    Ok(domain.map(uv, method, SolveInfo::direct(1)))
}
