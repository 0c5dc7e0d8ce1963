//! Geometry of the unit sphere for registration: stereographic charts, rotations, and point
//! location on a triangulated sphere through two charts.

use crate::error::QcError;
use koebe_discrete::locate::{PlanarLocator, PointLocation};
use rayon::prelude::*;

/// Point location on a triangulated sphere through two stereographic charts of a turned frame:
/// the southern half in the chart from the north pole, the northern in the chart from the south.
pub(crate) struct SphereLocator<'a> {
    sphere: &'a [[f64; 3]],
    triangles: &'a [[u32; 3]],
    turn: &'a Rotation,
    charts: [(PlanarLocator, Vec<u32>); 2],
}

impl<'a> SphereLocator<'a> {
    pub(crate) fn new(
        sphere: &'a [[f64; 3]],
        triangles: &'a [[u32; 3]],
        turn: &'a Rotation,
    ) -> Result<Self, QcError> {
        let turned: Vec<[f64; 3]> = sphere.iter().map(|&x| turn.apply(x)).collect();
        let chart = |sign: f64| -> Result<(PlanarLocator, Vec<u32>), QcError> {
            let faces: Vec<u32> = (0..triangles.len() as u32)
                .filter(|&f| {
                    triangles[f as usize]
                        .iter()
                        .all(|&v| sign * turned[v as usize][2] < 0.6)
                })
                .collect();
            let plane: Vec<[f64; 2]> = turned
                .iter()
                .map(|x| stereo([x[0], x[1], sign * x[2]]))
                .collect();
            let tris: Vec<[u32; 3]> = faces.iter().map(|&f| triangles[f as usize]).collect();
            Ok((PlanarLocator::new(&plane, &tris)?, faces))
        };
        Ok(Self {
            sphere,
            triangles,
            turn,
            charts: [chart(1.0)?, chart(-1.0)?],
        })
    }

    pub(crate) fn locate_all(&self, points: &[[f64; 3]]) -> Vec<PointLocation> {
        points
            .par_iter()
            .map(|&x| {
                let y = self.turn.apply(x);
                let (k, sign) = if y[2] <= 0.0 { (0, 1.0) } else { (1, -1.0) };
                let (locator, faces) = &self.charts[k];
                let found = locator.locate_nearest(stereo([y[0], y[1], sign * y[2]]));
                let face = faces[found.face as usize];
                let [a, b, c] = self.triangles[face as usize].map(|v| self.sphere[v as usize]);
                PointLocation {
                    face,
                    barycentric: ray_weights(x, a, b, c).unwrap_or(found.barycentric),
                }
            })
            .collect()
    }
}

/// Barycentric weights of the point where the ray from the origin through `x` meets the plane of
/// the triangle `(a, b, c)`; `None` if it is parallel or the triangle degenerate.
pub(crate) fn ray_weights(x: [f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<[f64; 3]> {
    // x = s (w_a a + w_b b + w_c c): solve [a b c] y = x, then w = y / sum(y).
    let det = dot(a, cross(b, c));
    if det.abs() < 1e-300 {
        return None;
    }
    let y = [
        dot(x, cross(b, c)) / det,
        dot(a, cross(x, c)) / det,
        dot(a, cross(b, x)) / det,
    ];
    let s = y[0] + y[1] + y[2];
    (s.abs() > 1e-300 && s.is_finite()).then(|| y.map(|w| w / s))
}

/// A rotation of space as an orthonormal matrix (rows).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rotation([[f64; 3]; 3]);

impl Rotation {
    /// A rotation taking the unit vector `p` to the north pole `(0, 0, 1)`.
    pub(crate) fn to_north(p: [f64; 3]) -> Self {
        let z = unit(p);
        let helper = if z[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let x = unit(cross(helper, z));
        let y = cross(z, x);
        Rotation([x, y, z])
    }

    pub(crate) fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        self.0.map(|row| dot(row, p))
    }

    pub(crate) fn invert(&self, p: [f64; 3]) -> [f64; 3] {
        let m = &self.0;
        [0, 1, 2].map(|k| m[0][k] * p[0] + m[1][k] * p[1] + m[2][k] * p[2])
    }
}

/// Stereographic projection from the north pole, conjugated so that counter-clockwise faces seen
/// from outside stay counter-clockwise: `(x - i y) / (1 - z)`.
pub(crate) fn stereo(p: [f64; 3]) -> [f64; 2] {
    let d = 1.0 - p[2];
    [p[0] / d, -p[1] / d]
}

/// The inverse of [`stereo`].
pub(crate) fn inverse_stereo(w: [f64; 2]) -> [f64; 3] {
    let r2 = w[0] * w[0] + w[1] * w[1];
    let s = 1.0 + r2;
    [2.0 * w[0] / s, -2.0 * w[1] / s, (r2 - 1.0) / s]
}

pub(crate) use koebe_mesh::geometry::{cross, dot};

pub(crate) fn unit(p: [f64; 3]) -> [f64; 3] {
    let n = dot(p, p).sqrt();
    p.map(|c| c / n)
}

/// Angle in radians between two nonzero vectors.
pub(crate) fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = cross(a, b);
    dot(c, c).sqrt().atan2(dot(a, b))
}

pub(crate) fn distance(p: [f64; 3], q: [f64; 3]) -> f64 {
    let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    dot(d, d).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stereographic_chart_round_trip_and_orientation() {
        let p = unit([0.3, -0.5, -0.4]);
        let q = inverse_stereo(stereo(p));
        assert!(distance(p, q) < 1e-14);
        // A small counter-clockwise triangle around the south pole seen from outside (below).
        let s = [[0.1, 0.0, -1.0], [0.0, -0.1, -1.0], [-0.1, 0.0, -1.0]].map(unit);
        let [a, b, c] = s.map(stereo);
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        // Outward normal of (s0, s1, s2) points down:
        let n = cross(
            [s[1][0] - s[0][0], s[1][1] - s[0][1], s[1][2] - s[0][2]],
            [s[2][0] - s[0][0], s[2][1] - s[0][1], s[2][2] - s[0][2]],
        );
        assert!(n[2] < 0.0 && area > 0.0);
        let r = Rotation::to_north(unit([0.2, -0.7, 0.4]));
        let north = r.apply(unit([0.2, -0.7, 0.4]));
        assert!(distance(north, [0.0, 0.0, 1.0]) < 1e-14);
        assert!(distance(r.invert(north), unit([0.2, -0.7, 0.4])) < 1e-14);
    }

    #[test]
    fn ray_weights_of_a_vertex_and_a_centre() {
        let (a, b, c) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        let w = ray_weights(unit([1.0, 1.0, 1.0]), a, b, c).unwrap();
        assert!(w.iter().all(|x| (x - 1.0 / 3.0).abs() < 1e-14));
        let w = ray_weights(b, a, b, c).unwrap();
        assert!((w[1] - 1.0).abs() < 1e-14 && w[0].abs() < 1e-14);
    }
}
