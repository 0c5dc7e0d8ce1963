//! Generated meshes and helpers shared by the tests and the measurement example.
#![allow(dead_code)]

use koebe_mesh::TriMesh;

pub use koebe_testdata::Rng;

/// The unit square cut into `n x n` cells, each split into two counter-clockwise triangles
/// (alternating diagonals), interior vertices moved by up to `jitter` cell widths.
/// Returns the mesh and the boundary loop (counter-clockwise, surface on its left).
pub fn jittered_grid(n: usize, jitter: f64, seed: u64) -> (TriMesh, Vec<u32>) {
    let mut rng = Rng(seed);
    let h = 1.0 / n as f64;
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut points = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut y) = (i as f64 * h, j as f64 * h);
            if i > 0 && i < n && j > 0 && j < n {
                x += jitter * h * (2.0 * rng.next() - 1.0);
                y += jitter * h * (2.0 * rng.next() - 1.0);
            }
            points.push([x, y]);
        }
    }
    let triangles = koebe_testdata::grid_triangles(n, n, koebe_testdata::Diagonals::Alternating);
    let mut boundary = Vec::with_capacity(4 * n);
    boundary.extend((0..n).map(|i| id(i, 0)));
    boundary.extend((0..n).map(|j| id(n, j)));
    boundary.extend((0..n).map(|i| id(n - i, n)));
    boundary.extend((0..n).map(|j| id(0, n - j)));
    (TriMesh::from_planar(&points, triangles).unwrap(), boundary)
}

/// A torus of revolution (radii `big > small`), `m x n` grid of vertices, closed, genus 1.
pub fn torus(m: usize, n: usize, big: f64, small: f64) -> TriMesh {
    let (positions, triangles) = koebe_testdata::torus_of_revolution(m, n, big, small);
    TriMesh::new(positions, triangles).unwrap()
}

pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}
