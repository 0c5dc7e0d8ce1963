//! Planar layout of a flat circle packing metric on a topological disk: circle centres at the
//! vertices, developed triangle by triangle by the intrinsic layout of `koebe-discrete`.

use super::pattern::{check_count, CirclePattern};
use crate::error::ConformalError;
use koebe_discrete::intrinsic::{layout_flat, IntrinsicError, IntrinsicTriangulation};
use serde::Serialize;

/// A circle packing drawn in the plane: circle `i` has centre `centers[i]` (the image of vertex
/// `i`) and radius `radii[i]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PackingLayout {
    /// Circle centres (vertex positions), #V.
    pub centers: Vec<[f64; 2]>,
    /// Circle radii, #V.
    pub radii: Vec<f64>,
    /// Faces with signed area `<= 0` in the layout (0 for a valid packing).
    pub flipped_faces: usize,
}

impl PackingLayout {
    /// The circles as `(centre, radius)` pairs, #V, for drawing the packing.
    pub fn circles(&self) -> Vec<([f64; 2], f64)> {
        self.centers
            .iter()
            .copied()
            .zip(self.radii.iter().copied())
            .collect()
    }

    /// Signed area of every face in the layout, #F (positive: counter-clockwise).
    pub fn signed_areas(&self, triangles: &[[u32; 3]]) -> Vec<f64> {
        triangles
            .iter()
            .map(|t| signed_area(t.map(|v| self.centers[v as usize])))
            .collect()
    }
}

/// Lays the flat metric `face_lengths` (#F by 3, `[f][c]` opposite corner `c`) of `pattern` out
/// in the plane with [`koebe_discrete::intrinsic::layout_flat`]: the first face with its corner 0
/// at the origin and its edge to corner 1 along the positive x axis, then every face reached
/// across an edge by breadth-first search, its third corner placed from the shared edge by its
/// corner angle; each vertex takes the position of its first corner in face order.
///
/// Exact for a flat metric (every interior vertex with angle sum `2 pi`) on a simply connected
/// surface; elsewhere the corners of a vertex disagree and the result depends on the tree. Fails
/// with [`ConformalError::CountMismatch`] if `face_lengths` is not #F long or `radii` not #V long,
/// and with [`ConformalError::DegenerateFace`] for a face whose lengths violate the triangle
/// inequality (or [`ConformalError::Intrinsic`] with the layout's failure).
pub fn planar_layout(
    pattern: &CirclePattern,
    face_lengths: &[[f64; 3]],
    radii: &[f64],
) -> Result<PackingLayout, ConformalError> {
    let n = pattern.vertex_count;
    check_count(
        "face lengths (one triple per face)",
        pattern.triangles.len(),
        face_lengths.len(),
    )?;
    check_count("radii (one per vertex)", n, radii.len())?;
    let intrinsic = |e: IntrinsicError| match e {
        IntrinsicError::TriangleInequality { face, .. } => ConformalError::DegenerateFace { face },
        other => ConformalError::Intrinsic(other),
    };
    let tri = IntrinsicTriangulation::from_face_lengths(n, &pattern.triangles, face_lengths)
        .map_err(intrinsic)?;
    let layout = layout_flat(&tri, None).map_err(intrinsic)?;
    let mut centers = vec![[f64::NAN; 2]; n];
    let mut placed = vec![false; n];
    for (t, corners) in pattern.triangles.iter().zip(&layout.corners) {
        for c in 0..3 {
            let v = t[c] as usize;
            if !placed[v] {
                placed[v] = true;
                centers[v] = corners[c];
            }
        }
    }
    let flipped_faces = pattern
        .triangles
        .iter()
        .filter(|t| {
            signed_area(t.map(|v| centers[v as usize])).partial_cmp(&0.0)
                != Some(std::cmp::Ordering::Greater)
        })
        .count();
    Ok(PackingLayout {
        centers,
        radii: radii.to_vec(),
        flipped_faces,
    })
}

fn signed_area(p: [[f64; 2]; 3]) -> f64 {
    0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]))
}
