//! Meshes whose boundary has ears: boundary triangles with two boundary edges, as scans and
//! faces cut out of larger meshes have them.

use crate::{grid_triangles, Diagonals};

/// The grid of `nx` by `ny` square cells on `[0, nx] x [0, ny]` (cells cut along alternating
/// diagonals, vertex `(i, j)` at index `j (nx + 1) + i`) with an ear glued outside every
/// `every`-th boundary edge of each side (`every >= 1`): a new vertex at the edge's midpoint,
/// pushed out by `depth` times the edge's length, and the triangle from the edge to it. The ears'
/// vertices follow the grid's, side by side (bottom, right, top, left). Each ear turns its edge
/// into an interior edge with both ends on one side of the rectangle.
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
    let mut sides: [Vec<u32>; 4] = Default::default();
    sides[0] = (0..=nx).map(|i| id(i, 0)).collect();
    sides[1] = (0..=ny).map(|j| id(nx, j)).collect();
    sides[2] = (0..=nx).rev().map(|i| id(i, ny)).collect();
    sides[3] = (0..=ny).rev().map(|j| id(0, j)).collect();
    for side in &sides {
        for (k, w) in side.windows(2).enumerate() {
            if k % every.max(1) != 0 {
                continue;
            }
            let (a, b) = (points[w[0] as usize], points[w[1] as usize]);
            // The outward normal of a counter-clockwise boundary edge points to its right.
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let c = [
                0.5 * (a[0] + b[0]) + depth * dy,
                0.5 * (a[1] + b[1]) - depth * dx,
            ];
            triangles.push([w[1], w[0], points.len() as u32]);
            points.push(c);
        }
    }
    let corners = [id(0, 0), id(nx, 0), id(nx, ny), id(0, ny)];
    (points, triangles, corners)
}
