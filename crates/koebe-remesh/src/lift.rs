//! Lifting domain points back onto the input surface: point location in the input's planar map
//! and barycentric interpolation of the input's positions (DESIGN section 4, Remeshing).

use crate::error::RemeshError;
use koebe_discrete::locate::{interpolate, PlanarLocator, PointLocation};
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// The input surface with its planar map, ready to lift domain points.
pub struct Lift<'a> {
    mesh: &'a TriMesh,
    locator: PlanarLocator,
}

impl<'a> Lift<'a> {
    /// Indexes the map `uv` (one point per vertex of `mesh`) for point location.
    ///
    /// Fails with [`RemeshError::Discrete`] for a non-finite map.
    pub fn new(mesh: &'a TriMesh, uv: &[[f64; 2]]) -> Result<Self, RemeshError> {
        if mesh.face_count() == 0 {
            return Err(RemeshError::Empty("input"));
        }
        Ok(Self {
            mesh,
            locator: PlanarLocator::new(uv, mesh.triangles())?,
        })
    }

    /// The input face holding `p` (or the nearest, for points a round-off outside the map) and
    /// its barycentric weights.
    pub fn locate(&self, p: [f64; 2]) -> PointLocation {
        self.locator.locate_nearest(p)
    }

    /// Whether `p` lies in the map (within round-off).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        self.locator.locate(p).is_some()
    }

    /// The surface point at a location.
    pub fn position(&self, at: &PointLocation) -> [f64; 3] {
        interpolate(self.mesh.triangles(), self.mesh.positions(), at)
    }

    /// Locations and surface points of many domain points, in parallel (in the order given).
    pub fn lift_all(&self, points: &[[f64; 2]]) -> (Vec<PointLocation>, Vec<[f64; 3]>) {
        let located: Vec<PointLocation> = points.par_iter().map(|&p| self.locate(p)).collect();
        let positions = located.par_iter().map(|l| self.position(l)).collect();
        (located, positions)
    }

    /// The input mesh.
    pub fn mesh(&self) -> &TriMesh {
        self.mesh
    }
}
