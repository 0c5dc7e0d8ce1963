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
use koebe_mesh::geometry::{angle_defects, dot, norm, sub};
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

/// Most input vertices on either side of a boundary vertex that [`boundary_spacing_caps`] looks
/// at: a chord over more input edges than this is not considered.
const MAX_CHORD_REACH: usize = 256;

/// Per input vertex, the longest boundary chord centred on it that stays within `deviation` of
/// the input boundary (infinite off the boundary): with `loops` the input's boundary loops, for
/// vertex `v_i` the arc length of the longest `v_{i-k} .. v_{i+k}` whose chord passes within
/// `deviation` of every vertex between its ends (at most 256 vertices each way).
/// Boundary samples spaced at most this far apart cut off no more than about `deviation` of a
/// bent or ragged boundary, which is what a chord costs in Hausdorff distance.
///
/// Also returns the corners: the boundary vertices that even the chord between their two
/// neighbours misses by more than `deviation` (a spike or a sharp bend of a coarse boundary),
/// which samples between them would cut off however close they were; they are to be kept.
pub fn boundary_spacing_caps(
    positions: &[[f64; 3]],
    loops: &[Vec<u32>],
    deviation: f64,
) -> (Vec<f64>, Vec<u32>) {
    let mut caps = vec![f64::INFINITY; positions.len()];
    let mut corners = Vec::new();
    for lp in loops {
        let m = lp.len();
        if m < 3 {
            continue;
        }
        let at = |i: isize| positions[lp[i.rem_euclid(m as isize) as usize] as usize];
        let reach = MAX_CHORD_REACH.min((m - 1) / 2) as isize;
        for i in 0..m as isize {
            // Arc length of the chord v_{i-k} .. v_{i+k} that last passed.
            let mut arc = 0.0;
            let mut cap = f64::INFINITY;
            for k in 1..=reach {
                let (a, b) = (at(i - k), at(i + k));
                let grown = arc + norm(sub(at(i - k + 1), a)) + norm(sub(b, at(i + k - 1)));
                let within =
                    (i - k + 1..i + k).all(|j| distance_to_segment(at(j), a, b) <= deviation);
                if !within {
                    cap = arc;
                    if k == 1 {
                        corners.push(lp[i as usize]);
                    }
                    break;
                }
                arc = grown;
            }
            // A boundary that bends at every vertex still allows one input edge.
            let v = lp[i as usize] as usize;
            let shortest = norm(sub(at(i + 1), at(i))).min(norm(sub(at(i), at(i - 1))));
            caps[v] = cap.max(shortest);
        }
    }
    (caps, corners)
}

/// Distance from `p` to the segment `a b` in space.
fn distance_to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(
        p,
        [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius 1 sampled at `m` points.
    fn circle(m: usize) -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
        let p = (0..m)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / m as f64;
                [a.cos(), a.sin(), 0.0]
            })
            .collect();
        (p, vec![(0..m as u32).collect()])
    }

    #[test]
    fn chord_caps_on_a_circle_follow_the_sagitta() {
        // A chord of a unit circle over arc s stands 1 - cos(s / 2) off its middle, about
        // s^2 / 8: a deviation d allows arcs up to about sqrt(8 d).
        let (p, loops) = circle(2000);
        for d in [1e-4, 1e-3, 1e-2] {
            let (caps, corners) = boundary_spacing_caps(&p, &loops, d);
            assert!(corners.is_empty());
            let exact = 2.0 * (1.0 - d).acos();
            let step = std::f64::consts::TAU / 2000.0;
            for c in &caps {
                assert!(
                    *c <= exact + 1e-9 && *c > exact - 2.5 * step,
                    "{c} for {exact}"
                );
            }
        }
    }

    #[test]
    fn chord_caps_see_a_ragged_boundary_and_ignore_the_interior() {
        // A straight edge, every other vertex pushed out by 0.01: a chord longer than one
        // input edge misses the pushed vertices by about 0.01 or more.
        let mut p: Vec<[f64; 3]> = (0..200)
            .map(|k| [k as f64 * 0.05, if k % 2 == 1 { 0.01 } else { 0.0 }, 0.0])
            .collect();
        p.extend([[10.0, -3.0, 0.0], [5.0, -1.0, 0.0], [5.0, -0.5, 0.0]]);
        let loops = vec![(0..202).collect::<Vec<u32>>()];
        let (tight, corners) = boundary_spacing_caps(&p, &loops, 0.002);
        let (loose, none) = boundary_spacing_caps(&p, &loops, 0.02);
        // Every vertex of the ragged edge stands 0.01 off its neighbours' chord, and the ends of
        // the edge and the vertices closing the loop far more; at the loose deviation only the
        // loop's turns are corners.
        assert_eq!(corners, (0..202).collect::<Vec<u32>>());
        assert!(
            !none.is_empty() && none.iter().all(|&v| v == 0 || v >= 198),
            "{none:?}"
        );
        for v in 20..180 {
            assert!(tight[v] < 0.11, "vertex {v}: {}", tight[v]);
            assert!(loose[v] > 1.0, "vertex {v}: {}", loose[v]);
        }
        assert_eq!(tight[202], f64::INFINITY);
    }
}
