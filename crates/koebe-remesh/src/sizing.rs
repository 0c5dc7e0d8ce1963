//! Target edge lengths on the surface: uniform, or graded by curvature.
//!
//! The remesher measures sizes in 3D (a domain face is lifted and its surface area compared with
//! its target), so that the conformal factor `e^lambda` of the map, the ratio of surface to domain
//! lengths, turns a 3D target edge length `h` into the domain length `h e^-lambda` face by face.
//!
//! Adaptive sizing follows the interpolation error of a linear triangle, about `kappa h^2 / 8` for
//! principal curvatures of size `kappa`: the target length is
//! `h(x) = h0 / sqrt(1 + C kappa(x) / kappa_mean)`, with `kappa = sqrt(k1^2 + k2^2) =
//! sqrt(4 H^2 - 2 K)` from the cotan mean curvature normal `Delta x = 2 H n` and the angle defect
//! `K` (Meyer, Desbrun, Schroder, Barr 2003), and `kappa_mean` its area-weighted mean. `C = 0` is
//! uniform; for large `C` the length falls like `1 / sqrt(kappa)`, which evens out the error.

use koebe_discrete::{cotan_laplacian, lumped_mass};
use koebe_linalg::mul_vec;
use koebe_mesh::geometry::angle_defects;
use koebe_mesh::TriMesh;

/// Relative target edge length per input vertex (the factor `1 / sqrt(1 + C kappa / kappa_mean)`,
/// in `(0, 1]`), #V. `is_boundary` flags the boundary vertices, whose curvature is taken as the
/// mean of their interior neighbours' (a boundary vertex has no mean curvature normal of its own).
pub fn curvature_size_factors(mesh: &TriMesh, is_boundary: &[bool], c: f64) -> Vec<f64> {
    let n = mesh.vertex_count();
    if c <= 0.0 {
        return vec![1.0; n];
    }
    let kappa = total_curvature(mesh, is_boundary);
    let area = lumped_mass(mesh);
    let total_area: f64 = area.iter().sum();
    let mean = kappa.iter().zip(&area).map(|(k, a)| k * a).sum::<f64>()
        / total_area.max(f64::MIN_POSITIVE);
    if mean <= 0.0 {
        return vec![1.0; n];
    }
    kappa
        .iter()
        .map(|k| 1.0 / (1.0 + c * k / mean).sqrt())
        .collect()
}

/// `sqrt(k1^2 + k2^2)` per vertex from the cotan mean curvature normal and the angle defect,
/// smoothed once over the vertex stars (scans are noisy), boundary vertices taking their
/// neighbours' mean.
fn total_curvature(mesh: &TriMesh, is_boundary: &[bool]) -> Vec<f64> {
    let n = mesh.vertex_count();
    let laplacian = cotan_laplacian(mesh);
    let area = lumped_mass(mesh);
    let coords: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            let x: Vec<f64> = mesh.positions().iter().map(|p| p[k]).collect();
            mul_vec(&laplacian, &x)
        })
        .collect();
    let defects = angle_defects(mesh, is_boundary);
    let mut kappa = vec![0.0; n];
    for v in 0..n {
        if is_boundary[v] || area[v] <= 0.0 {
            continue;
        }
        // L x = A (-Delta x) = -2 H n A: |H| = |L x| / (2 A).
        let h = (coords[0][v].powi(2) + coords[1][v].powi(2) + coords[2][v].powi(2)).sqrt()
            / (2.0 * area[v]);
        let k = defects[v] / area[v];
        kappa[v] = (4.0 * h * h - 2.0 * k).max(0.0).sqrt();
    }
    // One pass of averaging over the neighbours (boundary vertices: interior neighbours only).
    let mut sum = vec![0.0; n];
    let mut count = vec![0.0; n];
    for t in mesh.triangles() {
        for c in 0..3 {
            let (i, j) = (t[c] as usize, t[(c + 1) % 3] as usize);
            for (a, b) in [(i, j), (j, i)] {
                if !is_boundary[b] {
                    sum[a] += kappa[b];
                    count[a] += 1.0;
                }
            }
        }
    }
    (0..n)
        .map(|v| {
            let (s, c) = if is_boundary[v] {
                (sum[v], count[v])
            } else {
                (sum[v] + 2.0 * kappa[v], count[v] + 2.0)
            };
            if c > 0.0 {
                s / c
            } else {
                0.0
            }
        })
        .collect()
}
