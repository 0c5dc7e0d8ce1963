//! Mesh quality on the surface, for a remeshing's output or any mesh, and its comparison with a
//! reference mesh of the same surface.
//!
//! Per face: the smallest corner angle and the shape quality `Q = (6 / sqrt 3) A / (s h_max)`
//! (Frey and Borouchaki 1999; `A` area, `s` half perimeter, `h_max` longest edge; 1 for an
//! equilateral triangle, 0 for a degenerate one). Per mesh: the share of faces with an angle under
//! 30 degrees, the share of interior vertices of valence 6, genus and boundary loops. Against a
//! reference: the symmetric Hausdorff distance sampled at the vertices and face centroids of each
//! mesh, measured to the other mesh's triangles (point-to-triangle through parry's bounding volume
//! hierarchy), as a percentage of the reference's bounding-box diagonal; and the angle between each
//! face normal and the reference's face normal at the nearest point (area-weighted mean and max).
//! A face is flipped (inside out) when its normal is more than 90 degrees from the reference's at
//! the nearest points of at least three of its four samples, the centroid and the three corners:
//! on a scan whose surface folds into slots narrower than a face (closed eyes and lips), the
//! point nearest a face's centroid may lie on the slot's opposite wall, while its corners, on the
//! surface, find their own.

use crate::error::RemeshError;
use koebe_mesh::geometry::{bounding_box, cross, dot, norm, sub};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQueryWithLocation;
use rayon::prelude::*;
use serde::Serialize;

/// Quality measures of one mesh (and, with a reference, how close it is to it).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshQuality {
    /// Vertex count.
    pub vertices: usize,
    /// Face count.
    pub faces: usize,
    /// Smallest corner angle over all faces, degrees.
    pub min_angle_deg: f64,
    /// Share of faces (0 to 1) whose smallest angle is below 30 degrees.
    pub share_below_30: f64,
    /// Smallest shape quality `Q`.
    pub q_min: f64,
    /// Mean shape quality `Q`.
    pub q_mean: f64,
    /// Share of interior vertices (0 to 1) with six neighbours.
    pub valence6_share: f64,
    /// Faces of zero area (or with a non-finite corner).
    pub degenerate_faces: usize,
    /// Genus, when the mesh is a connected orientable manifold.
    pub genus: Option<i64>,
    /// Boundary loops.
    pub boundary_loops: usize,
    /// Symmetric sampled Hausdorff distance to the reference, percent of its bounding-box
    /// diagonal.
    pub hausdorff_percent: Option<f64>,
    /// Area-weighted mean angle between face normals and the reference's, degrees.
    pub normal_deviation_deg: Option<f64>,
    /// Largest such angle, degrees.
    pub normal_deviation_max_deg: Option<f64>,
    /// Faces turned inside out against the reference (see the module documentation).
    pub flipped_faces: Option<usize>,
}

/// The three corner angles of a triangle in space, degrees (NaN for a degenerate one).
pub fn corner_angles_deg(p: [[f64; 3]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let u = sub(p[(c + 1) % 3], p[c]);
        let v = sub(p[(c + 2) % 3], p[c]);
        *o = norm(cross(u, v)).atan2(dot(u, v)).to_degrees();
    }
    out
}

/// Smallest corner angle over `triangles`, degrees (90 for no faces).
pub fn min_angle_deg(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .par_iter()
        .map(|t| {
            let a = corner_angles_deg(t.map(|v| positions[v as usize]));
            a[0].min(a[1]).min(a[2])
        })
        .reduce(|| 90.0, f64::min)
}

/// The shape quality `Q = (6 / sqrt 3) A / (s h_max)` of a triangle (0 when degenerate).
pub fn shape_quality(p: [[f64; 3]; 3]) -> f64 {
    let l = [
        norm(sub(p[1], p[2])),
        norm(sub(p[2], p[0])),
        norm(sub(p[0], p[1])),
    ];
    let area = 0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    let s = 0.5 * (l[0] + l[1] + l[2]);
    let h = l[0].max(l[1]).max(l[2]);
    if s > 0.0 && h > 0.0 && area.is_finite() {
        6.0 / 3f64.sqrt() * area / (s * h)
    } else {
        0.0
    }
}

/// The measures of `mesh` alone, and against `reference` when given (see the module
/// documentation).
///
/// Fails with [`RemeshError::Empty`] for a mesh without faces and [`RemeshError::Mesh`] when the
/// topology cannot be counted.
pub fn mesh_quality(
    mesh: &TriMesh,
    reference: Option<&TriMesh>,
) -> Result<MeshQuality, RemeshError> {
    if mesh.face_count() == 0 {
        return Err(RemeshError::Empty("measured"));
    }
    let positions = mesh.positions();
    let per_face: Vec<(f64, f64)> = mesh
        .triangles()
        .par_iter()
        .map(|t| {
            let p = t.map(|v| positions[v as usize]);
            let a = corner_angles_deg(p);
            let min = a[0].min(a[1]).min(a[2]);
            (if min.is_finite() { min } else { 0.0 }, shape_quality(p))
        })
        .collect();
    let faces = per_face.len();
    let min_angle = per_face.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
    let below = per_face.iter().filter(|f| f.0 < 30.0).count();
    let q_min = per_face.iter().map(|f| f.1).fold(f64::INFINITY, f64::min);
    let q_mean = per_face.iter().map(|f| f.1).sum::<f64>() / faces as f64;
    let degenerate = per_face.iter().filter(|f| f.1 <= 0.0).count();
    let topology = Topology::new(mesh)?;
    let is_boundary = topology.is_boundary_vertex();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); mesh.vertex_count()];
    for t in mesh.triangles() {
        for c in 0..3 {
            neighbours[t[c] as usize].push(t[(c + 1) % 3]);
            neighbours[t[c] as usize].push(t[(c + 2) % 3]);
        }
    }
    let (mut interior, mut six) = (0usize, 0usize);
    for (v, n) in neighbours.iter_mut().enumerate() {
        if n.is_empty() || is_boundary[v] {
            continue;
        }
        n.sort_unstable();
        n.dedup();
        interior += 1;
        six += usize::from(n.len() == 6);
    }
    let mut quality = MeshQuality {
        vertices: mesh.vertex_count(),
        faces,
        min_angle_deg: min_angle,
        share_below_30: below as f64 / faces as f64,
        q_min,
        q_mean,
        valence6_share: if interior > 0 {
            six as f64 / interior as f64
        } else {
            0.0
        },
        degenerate_faces: degenerate,
        genus: topology.genus,
        boundary_loops: topology.boundary_loop_count(),
        hausdorff_percent: None,
        normal_deviation_deg: None,
        normal_deviation_max_deg: None,
        flipped_faces: None,
    };
    if let Some(reference) = reference {
        let c = compare(mesh, reference)?;
        quality.hausdorff_percent = Some(c.hausdorff_percent);
        quality.normal_deviation_deg = Some(c.normal_deviation_deg);
        quality.normal_deviation_max_deg = Some(c.normal_deviation_max_deg);
        quality.flipped_faces = Some(c.flipped_faces);
    }
    Ok(quality)
}

/// How a mesh compares with a reference mesh of the same surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Symmetric sampled Hausdorff distance, percent of the reference's bounding-box diagonal.
    pub hausdorff_percent: f64,
    /// Area-weighted mean normal deviation, degrees.
    pub normal_deviation_deg: f64,
    /// Largest normal deviation, degrees.
    pub normal_deviation_max_deg: f64,
    /// Faces turned inside out: more than 90 degrees from the reference at three of the
    /// centroid and the corners.
    pub flipped_faces: usize,
}

/// Compares `mesh` with `reference` (see the module documentation).
///
/// Fails with [`RemeshError::Empty`] when either has no faces.
pub fn compare(mesh: &TriMesh, reference: &TriMesh) -> Result<Comparison, RemeshError> {
    let a = Bvh::new(mesh, "measured")?;
    let b = Bvh::new(reference, "reference")?;
    let samples = |m: &TriMesh| -> Vec<[f64; 3]> {
        let mut s = m.positions().to_vec();
        s.extend(
            m.triangles()
                .iter()
                .map(|t| centroid(t.map(|v| m.position(v as usize)))),
        );
        s
    };
    let (sa, sb) = (samples(mesh), samples(reference));
    let to_b = sa
        .par_iter()
        .map(|&p| b.nearest(p).0)
        .reduce(|| 0.0, f64::max);
    let to_a = sb
        .par_iter()
        .map(|&p| a.nearest(p).0)
        .reduce(|| 0.0, f64::max);
    let diagonal = bounding_box_diagonal(reference.positions());
    let reference_normals = koebe_mesh::geometry::face_normals(reference);
    let deviations: Vec<(f64, f64, bool)> = mesh
        .triangles()
        .par_iter()
        .map(|t| {
            let p = t.map(|v| mesh.position(v as usize));
            let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let area2 = norm(n);
            if area2 <= 0.0 {
                return (0.0, 0.0, false);
            }
            let (_, face) = b.nearest(centroid(p));
            let r = reference_normals[face];
            let cos = (dot(n, r) / area2).clamp(-1.0, 1.0);
            // The corners' nearest reference faces: a face lying on one sheet of a narrow fold
            // has its centroid nearer the opposite sheet, but its corners on its own.
            let against = usize::from(cos < 0.0)
                + p.iter()
                    .filter(|&&corner| dot(n, reference_normals[b.nearest(corner).1]) < 0.0)
                    .count();
            (0.5 * area2, cos.acos().to_degrees(), against >= 3)
        })
        .collect();
    let total: f64 = deviations.iter().map(|d| d.0).sum();
    Ok(Comparison {
        hausdorff_percent: 100.0 * to_a.max(to_b) / diagonal,
        normal_deviation_deg: deviations.iter().map(|d| d.0 * d.1).sum::<f64>()
            / total.max(f64::MIN_POSITIVE),
        normal_deviation_max_deg: deviations.iter().map(|d| d.1).fold(0.0, f64::max),
        flipped_faces: deviations.iter().filter(|d| d.2).count(),
    })
}

/// Parry's triangle mesh with its bounding volume hierarchy.
struct Bvh(parry3d_f64::shape::TriMesh);

impl Bvh {
    fn new(mesh: &TriMesh, which: &'static str) -> Result<Self, RemeshError> {
        let vertices = mesh
            .positions()
            .iter()
            .map(|p| Vector::new(p[0], p[1], p[2]))
            .collect();
        parry3d_f64::shape::TriMesh::new(vertices, mesh.triangles().to_vec())
            .map(Self)
            .map_err(|_| RemeshError::Empty(which))
    }

    /// Distance from `p` to the mesh and the face that attains it.
    fn nearest(&self, p: [f64; 3]) -> (f64, usize) {
        let q = Vector::new(p[0], p[1], p[2]);
        let (projection, (face, _)) = self.0.project_local_point_and_get_location(q, false);
        ((projection.point - q).length(), face as usize)
    }
}

fn centroid(p: [[f64; 3]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0)
}

/// Length of the diagonal of the axis-aligned bounding box of `positions`.
pub fn bounding_box_diagonal(positions: &[[f64; 3]]) -> f64 {
    let (lo, hi) = bounding_box(positions);
    norm(sub(hi, lo))
}
