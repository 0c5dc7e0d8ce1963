//! Per-face and per-corner intrinsic and extrinsic geometry.
//!
//! Conventions used across Koebe: in face `f = [i, j, k]`, corner 0 is at `i`, corner 1 at `j`,
//! corner 2 at `k`, and `lengths[f][c]` is the length of the edge *opposite* corner `c`
//! (so `lengths[f][0] = |x_j - x_k|`). Angles are in radians.

use crate::trimesh::TriMesh;
use rayon::prelude::*;
use std::borrow::Borrow;
use std::f64::consts::PI;

/// Difference `a - b` of two 3-vectors.
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Cross product `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Dot product `a . b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean norm `|a|`.
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The axis-aligned bounding box `(lo, hi)` of `points`, in any dimension: per coordinate the
/// least and the greatest value (a NaN coordinate is passed over). Without points `lo` is
/// `+inf` and `hi` is `-inf` in every coordinate.
pub fn bounding_box<const N: usize, P: Borrow<[f64; N]>>(
    points: impl IntoIterator<Item = P>,
) -> ([f64; N], [f64; N]) {
    let (mut lo, mut hi) = ([f64::INFINITY; N], [f64::NEG_INFINITY; N]);
    for p in points {
        let p = p.borrow();
        for k in 0..N {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Edge lengths of every face, #F by 3, `lengths[f][c]` opposite corner `c`.
pub fn face_edge_lengths(mesh: &TriMesh) -> Vec<[f64; 3]> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| {
            let [a, b, c] = mesh.triangle_positions(f);
            [norm(sub(b, c)), norm(sub(c, a)), norm(sub(a, b))]
        })
        .collect()
}

/// Area of a triangle from its three edge lengths, by Kahan's stable form of Heron's formula
/// (Kahan, "Miscalculating Area and Angles of a Needle-like Triangle", 2014). Returns 0 for lengths
/// that violate the triangle inequality.
pub fn area_from_lengths(l: [f64; 3]) -> f64 {
    let mut s = l;
    s.sort_by(|x, y| y.total_cmp(x)); // a >= b >= c
    let [a, b, c] = s;
    let p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if p.is_nan() || p <= 0.0 {
        0.0
    } else {
        0.25 * p.sqrt()
    }
}

/// Corner angle opposite the edge of length `a` in a triangle with edge lengths `a, b, c`, from the
/// law of cosines, clamped to `[0, pi]` (degenerate triangles give 0 or pi rather than NaN).
pub fn angle_from_lengths(a: f64, b: f64, c: f64) -> f64 {
    let denom = 2.0 * b * c;
    if denom <= 0.0 {
        return 0.0;
    }
    ((b * b + c * c - a * a) / denom).clamp(-1.0, 1.0).acos()
}

/// The three corner angles of a triangle given its lengths (`l[c]` opposite corner `c`).
pub fn corner_angles_from_lengths(l: [f64; 3]) -> [f64; 3] {
    [
        angle_from_lengths(l[0], l[1], l[2]),
        angle_from_lengths(l[1], l[2], l[0]),
        angle_from_lengths(l[2], l[0], l[1]),
    ]
}

/// Corner angles of every face, #F by 3 (radians), `angles[f][c]` at corner `c`.
pub fn corner_angles(mesh: &TriMesh) -> Vec<[f64; 3]> {
    face_edge_lengths(mesh)
        .into_par_iter()
        .map(corner_angles_from_lengths)
        .collect()
}

/// Area of every face, #F.
pub fn face_areas(mesh: &TriMesh) -> Vec<f64> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| {
            let [a, b, c] = mesh.triangle_positions(f);
            0.5 * norm(cross(sub(b, a), sub(c, a)))
        })
        .collect()
}

/// Unit normal of every face, #F by 3 (right-hand rule on the corner order); `[0, 0, 0]` for a
/// zero-area face.
pub fn face_normals(mesh: &TriMesh) -> Vec<[f64; 3]> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| {
            let [a, b, c] = mesh.triangle_positions(f);
            let n = cross(sub(b, a), sub(c, a));
            let len = norm(n);
            if len > 0.0 {
                [n[0] / len, n[1] / len, n[2] / len]
            } else {
                [0.0; 3]
            }
        })
        .collect()
}

/// Sum of the corner angles at every vertex, #V (radians).
pub fn vertex_angle_sums(mesh: &TriMesh) -> Vec<f64> {
    let angles = corner_angles(mesh);
    let mut sums = vec![0.0; mesh.vertex_count()];
    for (tri, ang) in mesh.triangles().iter().zip(&angles) {
        for c in 0..3 {
            sums[tri[c] as usize] += ang[c];
        }
    }
    sums
}

/// Angle defect (discrete Gaussian curvature) of every vertex: `2 pi - angle sum` at interior vertices,
/// `pi - angle sum` (the discrete geodesic curvature) at the vertices flagged in `is_boundary`.
pub fn angle_defects(mesh: &TriMesh, is_boundary: &[bool]) -> Vec<f64> {
    vertex_angle_sums(mesh)
        .into_iter()
        .zip(is_boundary)
        .map(|(s, &b)| if b { PI - s } else { 2.0 * PI - s })
        .collect()
}

/// Discrete Gauss-Bonnet: the sum of all angle defects (interior curvature plus boundary geodesic
/// curvature) minus `2 pi chi`. Zero up to round-off for every mesh whose unreferenced vertices have
/// been removed (each isolated vertex adds `2 pi` to the defect sum and 1 to chi, so those cancel too).
pub fn gauss_bonnet_residual(defects: &[f64], euler_characteristic: i64) -> f64 {
    defects.iter().sum::<f64>() - 2.0 * PI * euler_characteristic as f64
}

/// Angle defect of every vertex, #V, with the boundary taken from `topology`: `2 pi - angle sum`
/// inside, `pi - angle sum` on its boundary loops (see [`angle_defects`]). An unreferenced vertex
/// has defect `2 pi` (see [`gauss_bonnet_check`]).
pub fn vertex_angle_defects(mesh: &TriMesh, topology: &crate::topology::Topology) -> Vec<f64> {
    angle_defects(mesh, &topology.is_boundary_vertex())
}

/// Discrete Gauss-Bonnet check of `mesh`: the sum of [`vertex_angle_defects`] minus
/// `2 pi (chi + isolated)`, `chi` the Euler characteristic of the faces' surface and `isolated` the
/// number of unreferenced vertices (each has defect `2 pi`). Zero up to round-off on every manifold
/// mesh (closed or with boundary); a value far from zero means the topology or the angles are wrong.
pub fn gauss_bonnet_check(mesh: &TriMesh, topology: &crate::topology::Topology) -> f64 {
    gauss_bonnet_residual(
        &vertex_angle_defects(mesh, topology),
        topology.euler_characteristic + topology.isolated_vertices as i64,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounding_boxes_in_two_and_three_dimensions() {
        let planar = [[1.0, -2.0], [-0.5, 3.0], [f64::NAN, 0.25]];
        assert_eq!(bounding_box(planar), ([-0.5, -2.0], [1.0, 3.0]));
        let (lo, hi) = bounding_box(vec![[0.0, 5.0, -1.0], [2.0, -5.0, 1.0]]);
        assert_eq!((lo, hi), ([0.0, -5.0, -1.0], [2.0, 5.0, 1.0]));
        let (lo, hi) = bounding_box::<2, [f64; 2]>([]);
        assert!(lo.iter().all(|&x| x == f64::INFINITY) && hi.iter().all(|&x| x == -f64::INFINITY));
    }

    #[test]
    fn right_triangle() {
        let mesh = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 4.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let l = face_edge_lengths(&mesh)[0];
        assert_eq!(l, [5.0, 4.0, 3.0]);
        let a = corner_angles(&mesh)[0];
        assert!((a[0] - PI / 2.0).abs() < 1e-15);
        assert!((a.iter().sum::<f64>() - PI).abs() < 1e-15);
        assert!((face_areas(&mesh)[0] - 6.0).abs() < 1e-15);
        assert!((area_from_lengths(l) - 6.0).abs() < 1e-14);
        assert_eq!(face_normals(&mesh)[0], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn needle_triangle_area_is_stable() {
        // Kahan's example: a = b = 1, c tiny; area = c/2 * sqrt(1 - c^2/4).
        let c = 1e-9;
        let area = area_from_lengths([1.0, 1.0, c]);
        let exact = 0.5 * c * (1.0 - c * c / 4.0).sqrt();
        assert!((area - exact).abs() / exact < 1e-12);
        assert_eq!(area_from_lengths([1.0, 1.0, 3.0]), 0.0);
    }
}
