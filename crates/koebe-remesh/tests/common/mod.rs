//! Geometry shared by the remeshing tests.

/// Distance from `p` to the segment `a b`.
pub fn to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let e = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let w = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    let t = ((w[0] * e[0] + w[1] * e[1] + w[2] * e[2]) / len2).clamp(0.0, 1.0);
    let d = [w[0] - t * e[0], w[1] - t * e[1], w[2] - t * e[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}
