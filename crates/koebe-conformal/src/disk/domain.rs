//! The vertices of a disk-like mesh split into its boundary loop and its interior, with the
//! metric its maps use: the mesh's own edge lengths, or their intrinsic mollification when a face
//! has zero area (Sharp and Crane 2020, see [`koebe_discrete::mollify`]).

use super::{DiskMap, DiskMethod, SolveInfo};
use crate::error::ConformalError;
use crate::fold_repair::FoldRepair;
use crate::topology_check::{check_finite_positions, require_surface};
use koebe_discrete::mollify::{angle_defects_from_lengths, mollify_if_degenerate, Mollified};
use koebe_discrete::{cotan_laplacian, cotan_laplacian_from_lengths};
use koebe_linalg::SparseMatrix;
use koebe_mesh::geometry::{area_from_lengths, face_areas, norm, sub};
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::{Surface, TriMesh};

/// The vertices of a disk-like mesh split into its boundary loop and its interior.
pub(crate) struct DiskDomain {
    /// Boundary loop, surface on the left; boundary edge `k` runs from `boundary[k]` to
    /// `boundary[k + 1]` (cyclically).
    pub boundary: Vec<usize>,
    /// Interior vertices, ascending.
    pub interior: Vec<usize>,
    /// Per vertex: its position in `boundary` (if on the boundary) or in `interior`.
    pub slot: Vec<Slot>,
    /// The mollified metric, when the mesh has a zero-area face (its own lengths otherwise).
    pub metric: Option<Mollified>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    Boundary(usize),
    Interior(usize),
}

impl DiskDomain {
    /// [`DiskDomain::new`] and the cotan Laplacian of `mesh` (in the mollified metric if there is
    /// one), side by side (they are independent); the Laplacian is only returned for a mesh that
    /// passed the checks.
    pub fn with_laplacian(surface: &Surface<'_>) -> Result<(Self, SparseMatrix), ConformalError> {
        let (domain, laplacian) =
            rayon::join(|| Self::new(surface), || cotan_laplacian(surface.mesh()));
        let domain = domain?;
        let laplacian = match domain.metric {
            Some(_) => domain.laplacian(surface.mesh()),
            None => laplacian,
        };
        Ok((domain, laplacian))
    }

    /// Checks that `mesh` is a disk with finite coordinates, finds its boundary loop and, if a
    /// face has zero area, mollifies the edge lengths ([`DiskDomain::metric`]).
    ///
    /// Fails with [`ConformalError::DegenerateFace`] for a mesh that no mollification makes a
    /// surface ([`check_mollified`]).
    pub fn new(surface: &Surface<'_>) -> Result<Self, ConformalError> {
        let mesh = surface.mesh();
        check_finite_positions(mesh)?;
        let metric = mollify_if_degenerate(mesh);
        let boundary = disk_boundary_loop(surface)?;
        if let Some(m) = &metric {
            check_mollified(mesh, m)?;
        }
        let n = mesh.vertex_count();
        let mut slot = vec![Slot::Interior(0); n];
        for (k, &v) in boundary.iter().enumerate() {
            slot[v] = Slot::Boundary(k);
        }
        let mut interior = Vec::with_capacity(n - boundary.len());
        for (v, s) in slot.iter_mut().enumerate() {
            if let Slot::Interior(_) = s {
                *s = Slot::Interior(interior.len());
                interior.push(v);
            }
        }
        Ok(Self {
            boundary,
            interior,
            slot,
            metric,
        })
    }

    /// The amount added to every edge length by mollification and the faces that needed it
    /// (`(0, 0)` without).
    pub fn mollification(&self) -> (f64, usize) {
        self.metric
            .as_ref()
            .map_or((0.0, 0), |m| (m.delta, m.thin_faces))
    }

    /// The map of this domain with coordinates `uv` by `method`, solved as `solve` says: the
    /// boundary loop and the mollification recorded, no fold repair, no fallback.
    pub fn map(&self, uv: Vec<[f64; 2]>, method: DiskMethod, solve: SolveInfo) -> DiskMap {
        DiskMap {
            uv,
            method,
            boundary_loop: self.boundary_u32(),
            mollification: self.mollification().0,
            mollified_faces: self.mollification().1,
            fold_repair: FoldRepair::default(),
            fallback_from: None,
            solve,
        }
    }

    /// The cotan Laplacian of `mesh` in the domain's metric.
    pub fn laplacian(&self, mesh: &TriMesh) -> SparseMatrix {
        match &self.metric {
            Some(m) => {
                cotan_laplacian_from_lengths(mesh.vertex_count(), mesh.triangles(), &m.lengths)
            }
            None => cotan_laplacian(mesh),
        }
    }

    /// The angle defect of every vertex in the domain's metric: `pi - angle sum` on the boundary
    /// loop (the integrated geodesic curvature), `2 pi - angle sum` inside (the Gaussian
    /// curvature).
    pub fn angle_defects(&self, mesh: &TriMesh) -> Vec<f64> {
        let is_boundary: Vec<bool> = self
            .slot
            .iter()
            .map(|s| matches!(s, Slot::Boundary(_)))
            .collect();
        match &self.metric {
            Some(m) => angle_defects_from_lengths(
                mesh.vertex_count(),
                mesh.triangles(),
                &m.lengths,
                &is_boundary,
            ),
            None => koebe_mesh::geometry::angle_defects(mesh, &is_boundary),
        }
    }

    /// Lengths of the boundary edges in the domain's metric,
    /// `lengths[k] = |x(boundary[k+1]) - x(boundary[k])|` (plus the mollification).
    pub fn boundary_edge_lengths(&self, mesh: &TriMesh) -> Vec<f64> {
        let m = self.boundary.len();
        let delta = self.mollification().0;
        (0..m)
            .map(|k| {
                norm(sub(
                    mesh.position(self.boundary[(k + 1) % m]),
                    mesh.position(self.boundary[k]),
                )) + delta
            })
            .collect()
    }

    /// Boundary loop as stored `u32` indices.
    pub fn boundary_u32(&self) -> Vec<u32> {
        self.boundary.iter().map(|&v| v as u32).collect()
    }

    /// Puts interior and boundary values back into one per-vertex array.
    pub fn scatter<T: Copy>(&self, interior: &[T], boundary: &[T]) -> Vec<T> {
        self.slot
            .iter()
            .map(|s| match *s {
                Slot::Boundary(k) => boundary[k],
                Slot::Interior(k) => interior[k],
            })
            .collect()
    }
}

/// Fails with [`ConformalError::DegenerateFace`] naming a face that still has zero area in the
/// mollified metric `m` of `mesh` (every edge of length zero leaves a margin `epsilon` of zero,
/// Sharp and Crane 2020, section 4.5), or the first zero-area face of a mesh whose total area is
/// zero (all its vertices on one line): the mollified metric of such a mesh has area, but none of
/// it is the mesh's, and the distortion of a map, a ratio to the mesh's own areas, is undefined.
fn check_mollified(mesh: &TriMesh, m: &Mollified) -> Result<(), ConformalError> {
    let flat = |a: f64| a.is_nan() || a <= 0.0;
    if let Some(face) = m.lengths.iter().position(|&l| flat(area_from_lengths(l))) {
        return Err(ConformalError::DegenerateFace { face });
    }
    let areas = face_areas(mesh);
    if flat(areas.iter().sum()) {
        let face = areas.iter().position(|&a| flat(a)).unwrap_or(0);
        return Err(ConformalError::DegenerateFace { face });
    }
    Ok(())
}

/// The single boundary loop of a disk-like mesh, surface on the left, starting at its lowest
/// vertex index.
fn disk_boundary_loop(surface: &Surface<'_>) -> Result<Vec<usize>, ConformalError> {
    let needs = "a connected orientable manifold of genus 0 with one boundary loop";
    let topology = require_surface(surface, &TopologyRequirement::disk(), "disk map", needs)?;
    let lp = topology
        .boundary_loops
        .first()
        .ok_or_else(|| ConformalError::wrong_topology("disk map", needs, topology))?;
    let first = (0..lp.len()).min_by_key(|&k| lp[k]).unwrap_or(0);
    Ok((0..lp.len())
        .map(|k| lp[(first + k) % lp.len()] as usize)
        .collect())
}
