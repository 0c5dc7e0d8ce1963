//! Lifting domain points back onto the input surface: point location in the input's planar map
//! and barycentric interpolation of the input's positions (DESIGN section 4, Remeshing).

use crate::error::RemeshError;
use koebe_discrete::locate::{interpolate, PlanarLocator, PointLocation};
use koebe_mesh::geometry::{cross, dot, sub};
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

    /// The input face holding `p` and its barycentric weights, or `None` when `p` lies outside
    /// the map.
    pub fn locate_inside(&self, p: [f64; 2]) -> Option<PointLocation> {
        self.locator.locate(p)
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

    /// Whether a face lifted to `corners` (on the surface at input faces `corner_faces`, its
    /// domain centroid at `centroid`) is turned against the surface: its normal points away from
    /// the input's normal at two or more of its four samples, the input face under the domain
    /// centroid and the input faces holding the corners. Where the surface folds into a slot
    /// narrower than the face, a face reaching across has its corners on walls facing opposite
    /// ways, and this test sees it even when its centroid lands on the agreeing wall.
    pub fn inverted(
        &self,
        corners: [[f64; 3]; 3],
        corner_faces: [u32; 3],
        centroid: [f64; 2],
    ) -> bool {
        let normal = cross(sub(corners[1], corners[0]), sub(corners[2], corners[0]));
        let against = |face: u32| {
            let [a, b, c] = self.mesh.triangle_positions(face as usize);
            dot(normal, cross(sub(b, a), sub(c, a))) <= 0.0
        };
        let at_corners = corner_faces.iter().filter(|&&f| against(f)).count();
        at_corners + usize::from(against(self.locate(centroid).face)) >= 2
    }

    /// The input mesh.
    pub fn mesh(&self) -> &TriMesh {
        self.mesh
    }
}
