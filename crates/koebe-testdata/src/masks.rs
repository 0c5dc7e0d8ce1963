//! Coarse face masks: disks whose closed eyes and lips are strips of long thin triangles.

use std::f64::consts::TAU;

/// The eyes and the lips of [`mask_with_sliver_strips`]: segments `(start, end)` in the unit
/// disk.
pub const MASK_STRIPS: [([f64; 2], [f64; 2]); 3] = [
    ([-0.55, 0.25], [-0.2, 0.3]),
    ([0.2, 0.3], [0.55, 0.25]),
    ([-0.35, -0.45], [0.35, -0.45]),
];

/// The unit disk triangulated with vertex spacing about `spacing` like [`crate::planar_disk_with_holes`]
/// without holes, except along each segment of `strips`: there two rows of vertices `width`
/// apart, one on each side of the segment, spaced `spacing / 2` along it and staggered by half
/// of that, make a strip of long thin triangles (aspect about `spacing / (2 width)`), the way a
/// coarse mask closes its eyes and lips. The lattice keeps `0.7 spacing` away from the rim and
/// the strips. Vertex order: the rim's samples (counter-clockwise from angle 0), the strips'
/// rows, then the lattice. Faces counter-clockwise. Returns (points, triangles).
///
/// Panics unless `spacing` is in `(0, 0.5]`, `0 < width < spacing / 4` and every strip lies
/// inside the disk at distance `2 spacing` from the rim.
pub fn mask_with_sliver_strips(
    spacing: f64,
    strips: &[([f64; 2], [f64; 2])],
    width: f64,
) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let h = spacing;
    assert!(h > 0.0 && h <= 0.5, "spacing {h} outside (0, 0.5]");
    assert!(
        width > 0.0 && width < h / 4.0,
        "width {width} not in (0, spacing / 4)"
    );
    let norm = |p: [f64; 2]| p[0].hypot(p[1]);
    for (k, &(a, b)) in strips.iter().enumerate() {
        assert!(
            norm(a).max(norm(b)) < 1.0 - 2.0 * h,
            "strip {k} is not inside the disk"
        );
    }
    let n = ((TAU / h).ceil() as usize).max(12);
    let mut points: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            [t.cos(), t.sin()]
        })
        .collect();
    for &(a, b) in strips {
        let d = [b[0] - a[0], b[1] - a[1]];
        let length = norm(d);
        let normal = [-d[1] / length, d[0] / length];
        let steps = (2.0 * length / h).ceil().max(1.0) as usize;
        for (side, shift) in [(0.5, 0.0), (-0.5, 0.5)] {
            let count = if shift == 0.0 { steps + 1 } else { steps };
            for i in 0..count {
                let t = (i as f64 + shift) / steps as f64;
                points.push([
                    a[0] + t * d[0] + side * width * normal[0],
                    a[1] + t * d[1] + side * width * normal[1],
                ]);
            }
        }
    }
    let margin = 0.7 * h;
    let to_segment = |p: [f64; 2], (a, b): ([f64; 2], [f64; 2])| {
        let d = [b[0] - a[0], b[1] - a[1]];
        let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
            .clamp(0.0, 1.0);
        norm([p[0] - a[0] - t * d[0], p[1] - a[1] - t * d[1]])
    };
    points.extend(crate::jittered_lattice(h, |p| {
        norm(p) < 1.0 - margin && strips.iter().all(|&s| to_segment(p, s) > margin)
    }));
    let triangles = crate::delaunay(&points)
        .into_iter()
        .filter(|t| {
            let c = [0, 1].map(|k| t.iter().map(|&v| points[v as usize][k]).sum::<f64>() / 3.0);
            norm(c) < 1.0
        })
        .collect();
    (points, triangles)
}

/// Lifts planar points of the unit disk onto a curved surface like a face scan: the graph of
/// `z = 0.6 sqrt(1.4 - x^2 - 0.6 y^2) + 0.08 sin(5 x) cos(3 y)` (a dome with ripples).
pub fn lift_onto_dome(points: &[[f64; 2]]) -> Vec<[f64; 3]> {
    points
        .iter()
        .map(|&[x, y]| {
            let z =
                0.6 * (1.4 - x * x - 0.6 * y * y).sqrt() + 0.08 * (5.0 * x).sin() * (3.0 * y).cos();
            [x, y, z]
        })
        .collect()
}
