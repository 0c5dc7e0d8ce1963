//! Intrinsic mollification of edge lengths (Sharp and Crane 2020, "A Laplacian for Nonmanifold
//! Triangle Meshes", section 4.5): one constant `delta >= 0` added to the length of every edge so
//! that every triangle inequality holds with a margin `epsilon`,
//! `l_ij + l_jk - l_ki >= epsilon` for every corner of every face, where
//! `delta = max(0, max over faces and corners of (epsilon - (l_ij + l_jk - l_ki)))`.
//!
//! The mollified lengths are a metric in which every triangle has positive area, so cotangent
//! weights, angles and areas are finite on meshes with zero-area faces (two vertices at one point,
//! three collinear vertices). Adding the same amount to every edge changes the metric by at most
//! `delta` per edge, far below the mesh's own resolution for the margins used here.

use koebe_mesh::geometry::{area_from_lengths, cross, dot, face_edge_lengths, norm, sub};
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Default margin `epsilon` as a fraction of the mean edge length (the value Sharp and Crane use).
pub const DEFAULT_MOLLIFY_FACTOR: f64 = 1e-5;

/// Edge lengths with every triangle inequality made strict by a margin (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Mollified {
    /// Per face, the mollified length of the edge opposite each corner (`lengths[f][c]`).
    pub lengths: Vec<[f64; 3]>,
    /// The amount `delta` added to every edge length (mesh units); 0 when no inequality needed it.
    pub delta: f64,
    /// The margin `epsilon` every triangle inequality holds with after mollification.
    pub epsilon: f64,
    /// Faces whose triangle inequality margin was below `epsilon` before mollification.
    pub thin_faces: usize,
}

/// The smallest margin `l_b + l_c - l_a` of the triangle inequalities of one face (negative or NaN
/// for lengths that are no triangle's).
fn margin(l: [f64; 3]) -> f64 {
    let [a, b, c] = l;
    (b + c - a).min(c + a - b).min(a + b - c)
}

/// Mollifies `lengths` (per face, the edge opposite each corner) with margin
/// `epsilon = factor * (mean of all the lengths given)`. Non-finite lengths are left to the caller
/// (they make `delta` NaN).
pub fn mollify_lengths(lengths: &[[f64; 3]], factor: f64) -> Mollified {
    let count = 3 * lengths.len();
    let mean = if count == 0 {
        0.0
    } else {
        lengths.par_iter().map(|l| l[0] + l[1] + l[2]).sum::<f64>() / count as f64
    };
    let epsilon = factor * mean;
    let (delta, thin_faces) = lengths
        .par_iter()
        .map(|&l| {
            let short = epsilon - margin(l);
            (short, usize::from(short > 0.0 || short.is_nan()))
        })
        .reduce(|| (0.0, 0), |x, y| (x.0.max(y.0), x.1 + y.1));
    let delta = delta.max(0.0);
    let lengths = if delta > 0.0 {
        lengths.iter().map(|l| l.map(|x| x + delta)).collect()
    } else {
        lengths.to_vec()
    };
    Mollified {
        lengths,
        delta,
        epsilon,
        thin_faces,
    }
}

/// Whether `mesh` has a face of zero area: a face whose cross product of edge vectors vanishes, or
/// whose edge lengths fail a triangle inequality (margin `<= 0`). These are the faces whose
/// cotangent weights are not finite.
pub fn has_zero_area_face(mesh: &TriMesh) -> bool {
    (0..mesh.face_count()).into_par_iter().any(|f| {
        let [a, b, c] = mesh.triangle_positions(f);
        let n = cross(sub(b, a), sub(c, a));
        let l = [norm(sub(c, b)), norm(sub(a, c)), norm(sub(b, a))];
        let (area2, m) = (dot(n, n), margin(l));
        area2.is_nan() || area2 <= 0.0 || m.is_nan() || m <= 0.0
    })
}

/// The mollified edge lengths of `mesh` when it has a zero-area face ([`has_zero_area_face`]),
/// with margin [`DEFAULT_MOLLIFY_FACTOR`] times the mean edge length; `None` for a mesh without
/// one, whose own lengths are used unchanged.
pub fn mollify_if_degenerate(mesh: &TriMesh) -> Option<Mollified> {
    has_zero_area_face(mesh)
        .then(|| mollify_lengths(&face_edge_lengths(mesh), DEFAULT_MOLLIFY_FACTOR))
}

/// The corner angles of a triangle with lengths `l` (`l[c]` opposite corner `c`) as
/// `atan2(4 A, b^2 + c^2 - a^2)` with `A` from Kahan's area formula (and `c^2 - a^2` as
/// `(c - a)(c + a)` for the `c` closest to `a`): accurate also for the tiny and
/// the nearly straight angles of needles and caps, where the law of cosines loses half the digits.
pub fn stable_corner_angles(l: [f64; 3]) -> [f64; 3] {
    let four_area = 4.0 * area_from_lengths(l);
    [0, 1, 2].map(|c| {
        let (a, b, d) = (l[c], l[(c + 1) % 3], l[(c + 2) % 3]);
        // b^2 + d^2 - a^2 with the difference of squares taken with the length closest to a.
        let (near, far) = if (b - a).abs() < (d - a).abs() {
            (b, d)
        } else {
            (d, b)
        };
        four_area.atan2(far * far + (near - a) * (near + a))
    })
}

/// Angle defect of every vertex in the metric `lengths` (per face, the edge opposite each
/// corner; angles by [`stable_corner_angles`]): `2 pi - angle sum` inside, `pi - angle sum` at the
/// vertices flagged in `is_boundary`.
pub fn angle_defects_from_lengths(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    lengths: &[[f64; 3]],
    is_boundary: &[bool],
) -> Vec<f64> {
    let mut sums = vec![0.0; vertex_count];
    for (t, &l) in triangles.iter().zip(lengths) {
        let angles = stable_corner_angles(l);
        for c in 0..3 {
            sums[t[c] as usize] += angles[c];
        }
    }
    sums.into_iter()
        .zip(is_boundary)
        .map(|(s, &b)| if b { PI - s } else { 2.0 * PI - s })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_mesh::geometry::area_from_lengths;

    #[test]
    fn a_collapsed_and_a_flat_triangle_get_the_margin() {
        // Two vertices at one point (0, 1, 1) and three collinear ones (1, 2, 3), next to a
        // unit equilateral triangle: mean length 11 / 9, so epsilon = 1e-5 * 11 / 9.
        let lengths = [[0.0, 1.0, 1.0], [1.0, 2.0, 3.0], [1.0, 1.0, 1.0]];
        let m = mollify_lengths(&lengths, 1e-5);
        assert!((m.epsilon - 1e-5 * 11.0 / 9.0).abs() < 1e-18);
        // The flat triangle is short by epsilon: 1 + 2 - 3 = 0.
        assert!((m.delta - m.epsilon).abs() < 1e-18, "{}", m.delta);
        assert_eq!(m.thin_faces, 2);
        for l in &m.lengths {
            assert!(margin(*l) >= m.epsilon * (1.0 - 1e-9), "{l:?}");
            assert!(area_from_lengths(*l) > 0.0);
        }
        assert_eq!(m.lengths[2], [1.0 + m.delta; 3]);
    }

    #[test]
    fn a_triangle_that_violates_the_inequality_is_lifted_by_its_deficit() {
        // 1 + 1 - 3 = -1: delta = epsilon + 1.
        let lengths = [[3.0, 1.0, 1.0], [5.0, 5.0, 5.0]];
        let m = mollify_lengths(&lengths, 1e-3);
        let epsilon = 1e-3 * 20.0 / 6.0;
        assert!((m.delta - (1.0 + epsilon)).abs() < 1e-12);
        assert!(margin(m.lengths[0]) >= epsilon - 1e-12);
    }

    #[test]
    fn stable_angles_of_a_needle_and_a_cap() {
        // Isosceles needle with apex angle t: base 2 sin(t / 2), legs 1.
        let t: f64 = 1e-7;
        let a = stable_corner_angles([2.0 * (0.5 * t).sin(), 1.0, 1.0]);
        assert!((a[0] - t).abs() < 1e-15 * t, "{a:?}");
        assert!((a[0] + a[1] + a[2] - PI).abs() < 1e-15);
        // Right triangle.
        let r = stable_corner_angles([3.0, 4.0, 5.0]);
        assert!((r[2] - 0.5 * PI).abs() < 1e-15);
        assert!((r[0] - (3.0f64 / 5.0).asin()).abs() < 1e-15);
    }

    #[test]
    fn good_triangles_are_left_alone() {
        let lengths = [[3.0, 4.0, 5.0], [1.0, 1.0, 1.5]];
        let m = mollify_lengths(&lengths, DEFAULT_MOLLIFY_FACTOR);
        assert_eq!(m.delta, 0.0);
        assert_eq!(m.thin_faces, 0);
        assert_eq!(m.lengths, lengths.to_vec());
    }

    #[test]
    fn only_meshes_with_a_zero_area_face_are_mollified() {
        let square = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let good = TriMesh::new(square.clone(), vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        assert!(mollify_if_degenerate(&good).is_none());
        // Vertex 3 moved onto vertex 0: face 1 has zero area.
        let mut collapsed = square;
        collapsed[3] = [0.0, 0.0, 0.0];
        let bad = TriMesh::new(collapsed, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        let m = mollify_if_degenerate(&bad).unwrap();
        assert!(m.delta > 0.0);
        assert_eq!(m.thin_faces, 1);
        let defects = angle_defects_from_lengths(4, bad.triangles(), &m.lengths, &[true; 4]);
        // Gauss-Bonnet on a disk: the geodesic curvatures sum to 2 pi in any metric.
        assert!((defects.iter().sum::<f64>() - 2.0 * PI).abs() < 1e-12);
    }
}
