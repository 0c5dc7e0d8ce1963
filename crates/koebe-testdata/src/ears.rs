//! Meshes whose boundary has ears: boundary triangles with two boundary edges, as scans and
//! faces cut out of larger meshes have them.

use crate::{grid_triangles, Diagonals};

/// Glues an ear outside the boundary edge `edge` of the planar mesh `(points, triangles)`: a new
/// vertex at the edge's midpoint, pushed away from the face on the edge by `depth` times the
/// edge's length, and the triangle from the edge to it, oriented as that face. The edge becomes
/// an interior edge with both ends on one boundary loop. Returns the new vertex, or `None` (and
/// changes nothing) when no face has the edge.
pub fn glue_ear(
    points: &mut Vec<[f64; 2]>,
    triangles: &mut Vec<[u32; 3]>,
    edge: [u32; 2],
    depth: f64,
) -> Option<u32> {
    let [a, b] = edge;
    // The face on the edge, and the edge in that face's direction.
    let (from, to, apex) = triangles.iter().find_map(|t| {
        (0..3).find_map(|c| {
            let (p, q, r) = (t[c], t[(c + 1) % 3], t[(c + 2) % 3]);
            ((p, q) == (a, b) || (p, q) == (b, a)).then_some((p, q, r))
        })
    })?;
    let (p, q, r) = (
        points[from as usize],
        points[to as usize],
        points[apex as usize],
    );
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    // The normal on the side away from the face's third vertex.
    let mut normal = [dy, -dx];
    if normal[0] * (r[0] - p[0]) + normal[1] * (r[1] - p[1]) > 0.0 {
        normal = [-dy, dx];
    }
    let v = points.len() as u32;
    points.push([
        0.5 * (p[0] + q[0]) + depth * normal[0],
        0.5 * (p[1] + q[1]) + depth * normal[1],
    ]);
    triangles.push([to, from, v]);
    Some(v)
}

/// The grid of `nx` by `ny` square cells on `[0, nx] x [0, ny]` (cells cut along alternating
/// diagonals, vertex `(i, j)` at index `j (nx + 1) + i`) with an ear ([`glue_ear`], `depth`)
/// outside every `every`-th boundary edge of each side (`every >= 1`). The ears' vertices follow
/// the grid's, side by side (bottom, right, top, left). Each ear turns its edge into an interior
/// edge with both ends on one side of the rectangle.
///
/// Returns (points, counter-clockwise triangles, the grid's corners in the boundary loop's order
/// starting at the origin).
pub fn grid_with_ears(
    nx: usize,
    ny: usize,
    every: usize,
    depth: f64,
) -> (Vec<[f64; 2]>, Vec<[u32; 3]>, [u32; 4]) {
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut points = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            points.push([i as f64, j as f64]);
        }
    }
    let mut triangles = grid_triangles(nx, ny, Diagonals::Alternating);
    // The boundary loop counter-clockwise, side by side.
    let sides: [Vec<u32>; 4] = [
        (0..=nx).map(|i| id(i, 0)).collect(),
        (0..=ny).map(|j| id(nx, j)).collect(),
        (0..=nx).rev().map(|i| id(i, ny)).collect(),
        (0..=ny).rev().map(|j| id(0, j)).collect(),
    ];
    for side in &sides {
        for w in side.windows(2).step_by(every.max(1)) {
            glue_ear(&mut points, &mut triangles, [w[0], w[1]], depth);
        }
    }
    let corners = [id(0, 0), id(nx, 0), id(nx, ny), id(0, ny)];
    (points, triangles, corners)
}

/// [`crate::planar_annulus`]`(n, radii)` with an ear ([`glue_ear`], depth 0.3) on each of the
/// boundary edges `ears` (vertex `i` of ring `k` is `k n + i`; the first and last rings are the
/// loops). The ears' vertices follow the rings', in the order of `ears`.
pub fn planar_annulus_with_ears(
    n: usize,
    radii: &[f64],
    ears: &[[u32; 2]],
) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let (mut points, mut triangles) = crate::planar_annulus(n, radii);
    for &edge in ears {
        glue_ear(&mut points, &mut triangles, edge, 0.3);
    }
    (points, triangles)
}
