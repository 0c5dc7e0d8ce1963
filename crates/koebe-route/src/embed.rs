//! Virtual coordinates: the network's surface flattened by circle packing Ricci flow onto a
//! circle domain, a convex outer boundary with round holes (Sarkar, Yin, Gao, Luo, Gu 2009,
//! section 4; Jin, Kim, Luo, Gu, "Discrete surface Ricci flow", 2008).
//!
//! Target curvature (DESIGN section 4, "Routing"): `K~ = 0` at interior vertices; on the outer
//! cycle of `n` vertices `2 pi / n` at each (an equiangular convex polygon, total `2 pi`); on a
//! hole the total is `-2 pi`, spread so that the hole's polygon is inscribed in a circle: with
//! the current lengths `l_k` of its edges, the radius `R` solves `sum_k 2 asin(l_k / 2R) = 2 pi`,
//! edge `k` subtends the central angle `phi_k = 2 asin(l_k / 2R)`, and a vertex between edges
//! `k - 1` and `k` turns by `-(phi_{k-1} + phi_k) / 2`. Since the lengths depend on the flow,
//! the flow is run again from its last radii with the targets of its last lengths until the
//! targets stop changing; at that fixed point every hole is a cyclic polygon whose vertices lie
//! on one circle. Gauss-Bonnet holds for every choice: `2 pi - 2 pi h = 2 pi chi`.
//!
//! The flow is `koebe_conformal`'s circle packing Ricci flow on the inversive distance pattern
//! that reproduces the true edge lengths ([`CirclePattern::from_mesh_lengths`]); the flat metric
//! is laid out triangle by triangle (`koebe_discrete::intrinsic::layout_flat`): the holes
//! closing up makes the layout single valued, which [`VirtualCoordinates::seam_gap`] measures.

use crate::error::RouteError;
use crate::surface::NetworkSurface;
use koebe_conformal::circle_packing::{
    circle_packing_flow, Background, CirclePackingOptions, CirclePattern, InitialRadii,
};
use koebe_discrete::intrinsic::{layout_flat, IntrinsicTriangulation};
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::TAU;

/// Options of [`virtual_coordinates`].
#[derive(Clone, Debug, PartialEq)]
pub struct VirtualOptions {
    /// Curvature residual of each flow, radians (default `1e-10`).
    pub flow_tolerance: f64,
    /// Stop the target updates when no hole target changes by more than this, radians (default
    /// `1e-11`).
    pub target_tolerance: f64,
    /// Largest number of flows (target updates plus one; default 60).
    pub max_rounds: usize,
}

impl Default for VirtualOptions {
    fn default() -> Self {
        Self {
            flow_tolerance: 1e-10,
            target_tolerance: 1e-11,
            max_rounds: 60,
        }
    }
}

/// A circle in the plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Circle {
    /// Centre `[x, y]`.
    pub center: [f64; 2],
    /// Radius.
    pub radius: f64,
}

impl Circle {
    /// The inversion through this circle: `c + r^2 (z - c) / |z - c|^2` (the reflection of the
    /// plane that fixes the circle).
    pub fn invert(&self, z: [f64; 2]) -> [f64; 2] {
        let d = [z[0] - self.center[0], z[1] - self.center[1]];
        let s = self.radius * self.radius / (d[0] * d[0] + d[1] * d[1]);
        [self.center[0] + s * d[0], self.center[1] + s * d[1]]
    }

    /// The least-squares circle of `points` (the algebraic fit of Kasa: minimizes
    /// `sum (|p - c|^2 - r^2)^2`, exact for points on a circle), or `None` for fewer than three
    /// points or collinear points.
    pub fn fit(points: &[[f64; 2]]) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        let n = points.len() as f64;
        let mean = points
            .iter()
            .fold([0.0; 2], |s, p| [s[0] + p[0] / n, s[1] + p[1] / n]);
        // Normal equations of |q|^2 = 2 c . q + k in centred coordinates q = p - mean.
        let (mut sxx, mut sxy, mut syy, mut sxz, mut syz, mut sz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for p in points {
            let (x, y) = (p[0] - mean[0], p[1] - mean[1]);
            let z = x * x + y * y;
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
            sxz += x * z;
            syz += y * z;
            sz += z;
        }
        let det = sxx * syy - sxy * sxy;
        if !(det.abs() > 1e-300) {
            return None;
        }
        let cx = 0.5 * (sxz * syy - syz * sxy) / det;
        let cy = 0.5 * (syz * sxx - sxz * sxy) / det;
        let radius = (cx * cx + cy * cy + sz / n).sqrt();
        radius.is_finite().then_some(Self {
            center: [mean[0] + cx, mean[1] + cy],
            radius,
        })
    }

    /// `max_i | |p_i - c| - r | / r`: how far `points` are from this circle, relative.
    pub fn deviation(&self, points: &[[f64; 2]]) -> f64 {
        points
            .iter()
            .map(|p| ((p[0] - self.center[0]).hypot(p[1] - self.center[1]) - self.radius).abs())
            .fold(0.0, f64::max)
            / self.radius
    }
}

/// Virtual coordinates of a network's surface and how the flows went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VirtualCoordinates {
    /// Position of every surface vertex (`NetworkSurface` vertex order), #V by 2, scaled so that
    /// the outer boundary's farthest vertex is at distance 1 from its vertices' centroid, which
    /// is at the origin.
    pub uv: Vec<[f64; 2]>,
    /// The fitted circle of every hole, in `NetworkSurface::holes` order.
    pub hole_circles: Vec<Circle>,
    /// Per hole, the relative deviation of its vertices from its circle ([`Circle::deviation`]).
    pub circularity: Vec<f64>,
    /// The largest entry of `circularity` (0 without holes).
    pub max_circularity: f64,
    /// Flows run (the first included).
    pub rounds: usize,
    /// Newton steps over all flows.
    pub newton_steps: usize,
    /// Curvature residual of the last flow, radians.
    pub curvature_residual: f64,
    /// The last change of a hole target, radians.
    pub target_change: f64,
    /// Largest distance between two layout corners of one vertex, in the units of `uv`.
    pub seam_gap: f64,
    /// Triangles with signed area `<= 0` in the layout.
    pub flipped_faces: usize,
}

/// Virtual coordinates of `surface` by circle packing Ricci flow to a circle domain (see the
/// module documentation).
///
/// Fails with [`RouteError::Conformal`] if the pattern cannot be built or a flow fails, and with
/// [`RouteError::Surface`] if a flow does not converge (naming its residual and termination)
/// or a hole's layout is degenerate.
pub fn virtual_coordinates(
    surface: &NetworkSurface,
    options: &VirtualOptions,
) -> Result<VirtualCoordinates, RouteError> {
    let mesh = &surface.mesh;
    let n = mesh.vertex_count();
    let (pattern, mut u) = CirclePattern::from_mesh_lengths(
        mesh,
        Background::Euclidean,
        &InitialRadii::ThirdOfShortestEdge,
    )?;
    let mut target = vec![0.0; n];
    let outer_turn = TAU / surface.outer.len() as f64;
    for &v in &surface.outer {
        target[v as usize] = outer_turn;
    }
    // Lengths of the boundary edges of the current metric, looked up per face corner.
    let boundary_edges: HashMap<[u32; 2], (usize, usize)> = boundary_edge_slots(surface);
    let mut face_lengths = mesh_face_lengths(surface);
    let mut rounds = 0;
    let mut newton_steps = 0;
    let mut target_change = f64::INFINITY;
    let mut residual;
    loop {
        let mut change: f64 = 0.0;
        for hole in &surface.holes {
            let lengths: Vec<f64> = (0..hole.len())
                .map(|k| {
                    let (f, c) = boundary_edges[&[hole[k], hole[(k + 1) % hole.len()]]];
                    face_lengths[f][c]
                })
                .collect();
            let turns = cyclic_turns(&lengths);
            for (k, &v) in hole.iter().enumerate() {
                let t = -turns[k];
                change = change.max((t - target[v as usize]).abs());
                target[v as usize] = t;
            }
        }
        if rounds > 0 {
            target_change = change;
        }
        if rounds > 0 && (change < options.target_tolerance || rounds >= options.max_rounds) {
            break;
        }
        let flow_options = CirclePackingOptions {
            target_curvature: Some(target.clone()),
            tolerance: options.flow_tolerance,
            ..CirclePackingOptions::default()
        };
        let packed = circle_packing_flow(&pattern, &u, &flow_options)?;
        rounds += 1;
        newton_steps += packed.report.iterations;
        residual = packed.report.curvature_residual;
        if !packed.report.converged {
            return Err(RouteError::Surface(format!(
                "the Ricci flow did not converge in round {rounds}: curvature residual {residual:.3e} at vertex {:?} ({:?})",
                packed.report.worst_vertex.map(|v| surface.node_of_vertex[v]),
                packed.report.termination
            )));
        }
        u = packed.u;
        face_lengths = packed.face_lengths;
        if surface.holes.is_empty() {
            target_change = 0.0;
            break;
        }
    }
    residual = 0.0f64.max(residual_of(&pattern, &u, &target)?);
    let (mut uv, seam_gap) = lay_out(n, mesh.triangles(), &face_lengths)?;
    let scale = normalize(&mut uv, &surface.outer);
    let mut hole_circles = Vec::with_capacity(surface.holes.len());
    let mut circularity = Vec::with_capacity(surface.holes.len());
    for (h, hole) in surface.holes.iter().enumerate() {
        let points: Vec<[f64; 2]> = hole.iter().map(|&v| uv[v as usize]).collect();
        let circle = Circle::fit(&points).ok_or_else(|| {
            RouteError::Surface(format!("hole {} is degenerate in the layout", h + 1))
        })?;
        circularity.push(circle.deviation(&points));
        hole_circles.push(circle);
    }
    let flipped_faces = mesh
        .triangles()
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        })
        .count();
    Ok(VirtualCoordinates {
        uv,
        max_circularity: circularity.iter().copied().fold(0.0, f64::max),
        hole_circles,
        circularity,
        rounds,
        newton_steps,
        curvature_residual: residual,
        target_change,
        seam_gap: seam_gap * scale,
        flipped_faces,
    })
}

/// `max |K - K~|` of the metric `u`.
fn residual_of(pattern: &CirclePattern, u: &[f64], target: &[f64]) -> Result<f64, RouteError> {
    let k = pattern.curvatures(u)?;
    Ok(k.iter()
        .zip(target)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max))
}

/// The turning angle at each vertex of a polygon with edge lengths `lengths` (edge `k` from
/// vertex `k` to `k + 1`) inscribed in a circle: `(phi_{k-1} + phi_k) / 2` with the central
/// angles `phi_k = 2 asin(l_k / 2R)` summing to `2 pi` (see the module documentation). When one
/// edge is so long that no circle has the others on the same side of its centre, the turning
/// is proportional to the half lengths of the two edges at the vertex instead.
pub fn cyclic_turns(lengths: &[f64]) -> Vec<f64> {
    let m = lengths.len();
    let total: f64 = lengths.iter().sum();
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    let sum_at = |r: f64| -> f64 {
        lengths
            .iter()
            .map(|&l| 2.0 * (l / (2.0 * r)).min(1.0).asin())
            .sum()
    };
    let phi: Vec<f64> = if sum_at(0.5 * longest) >= TAU {
        let (mut lo, mut hi) = (0.5 * longest, total);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if sum_at(mid) > TAU {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-16 * hi {
                break;
            }
        }
        let r = 0.5 * (lo + hi);
        let raw: Vec<f64> = lengths
            .iter()
            .map(|&l| 2.0 * (l / (2.0 * r)).min(1.0).asin())
            .collect();
        // Close the sum to 2 pi exactly (the bisection leaves round-off).
        let s: f64 = raw.iter().sum();
        raw.iter().map(|p| p * TAU / s).collect()
    } else {
        lengths.iter().map(|l| TAU * l / total).collect()
    };
    (0..m)
        .map(|k| 0.5 * (phi[(k + m - 1) % m] + phi[k]))
        .collect()
}

/// For each directed boundary edge `[a, b]` (the surface on its left, as the cycles run), the
/// face and corner opposite it.
fn boundary_edge_slots(surface: &NetworkSurface) -> HashMap<[u32; 2], (usize, usize)> {
    let mut on_boundary = vec![false; surface.vertex_count()];
    for &v in surface.outer.iter().chain(surface.holes.iter().flatten()) {
        on_boundary[v as usize] = true;
    }
    let mut slots = HashMap::new();
    for (f, t) in surface.mesh.triangles().iter().enumerate() {
        for c in 0..3 {
            let (a, b) = (t[(c + 1) % 3], t[(c + 2) % 3]);
            if on_boundary[a as usize] && on_boundary[b as usize] {
                slots.insert([a, b], (f, c));
            }
        }
    }
    slots
}

/// The true edge lengths per face (`[f][c]` opposite corner `c`).
fn mesh_face_lengths(surface: &NetworkSurface) -> Vec<[f64; 3]> {
    koebe_mesh::geometry::face_edge_lengths(&surface.mesh)
}

/// Lays the flat metric out; each vertex at its first corner in face order, with the largest
/// disagreement between corners of one vertex.
fn lay_out(
    n: usize,
    triangles: &[[u32; 3]],
    face_lengths: &[[f64; 3]],
) -> Result<(Vec<[f64; 2]>, f64), RouteError> {
    let tri = IntrinsicTriangulation::from_face_lengths(n, triangles, face_lengths)
        .map_err(|e| RouteError::Surface(format!("the flat metric: {e}")))?;
    let layout =
        layout_flat(&tri, None).map_err(|e| RouteError::Surface(format!("the layout: {e}")))?;
    let mut uv = vec![[f64::NAN; 2]; n];
    let mut placed = vec![false; n];
    let mut gap: f64 = 0.0;
    for (t, corners) in triangles.iter().zip(&layout.corners) {
        for c in 0..3 {
            let v = t[c] as usize;
            if placed[v] {
                gap = gap.max((uv[v][0] - corners[c][0]).hypot(uv[v][1] - corners[c][1]));
            } else {
                placed[v] = true;
                uv[v] = corners[c];
            }
        }
    }
    Ok((uv, gap))
}

/// Moves the centroid of the outer cycle's vertices to 0 and scales its farthest vertex to
/// distance 1; returns the scale.
fn normalize(uv: &mut [[f64; 2]], outer: &[u32]) -> f64 {
    let m = outer.len() as f64;
    let c = outer.iter().fold([0.0; 2], |s, &v| {
        [s[0] + uv[v as usize][0] / m, s[1] + uv[v as usize][1] / m]
    });
    let far = outer
        .iter()
        .map(|&v| (uv[v as usize][0] - c[0]).hypot(uv[v as usize][1] - c[1]))
        .fold(0.0, f64::max);
    let s = if far > 0.0 { 1.0 / far } else { 1.0 };
    for p in uv.iter_mut() {
        *p = [(p[0] - c[0]) * s, (p[1] - c[1]) * s];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclic_turns_of_a_cyclic_polygon_are_its_own() {
        // Vertices on the unit circle at uneven angles: the turning at each vertex is the mean
        // of the central angles of its two edges.
        let angles = [0.0, 0.7, 1.5, 2.9, 4.0, 5.1];
        let p: Vec<[f64; 2]> = angles.iter().map(|a: &f64| [a.cos(), a.sin()]).collect();
        let m = p.len();
        let lengths: Vec<f64> = (0..m)
            .map(|k| (p[k][0] - p[(k + 1) % m][0]).hypot(p[k][1] - p[(k + 1) % m][1]))
            .collect();
        let turns = cyclic_turns(&lengths);
        for k in 0..m {
            let next = if k + 1 < m { angles[k + 1] } else { TAU };
            let prev = if k > 0 {
                angles[k - 1]
            } else {
                angles[m - 1] - TAU
            };
            let expected = 0.5 * (next - prev);
            assert!(
                (turns[k] - expected).abs() < 1e-12,
                "{k}: {} vs {expected}",
                turns[k]
            );
        }
        assert!((turns.iter().sum::<f64>() - TAU).abs() < 1e-12);
    }

    #[test]
    fn circle_fit_and_inversion() {
        let c = Circle {
            center: [1.0, -2.0],
            radius: 0.5,
        };
        let pts: Vec<[f64; 2]> = (0..7)
            .map(|k| {
                let t = k as f64 * 0.9;
                [1.0 + 0.5 * t.cos(), -2.0 + 0.5 * t.sin()]
            })
            .collect();
        let fit = Circle::fit(&pts).unwrap();
        assert!((fit.center[0] - 1.0).abs() < 1e-12 && (fit.radius - 0.5).abs() < 1e-12);
        assert!(fit.deviation(&pts) < 1e-12);
        let z = [1.3, -1.8];
        let w = c.invert(c.invert(z));
        assert!((w[0] - z[0]).abs() < 1e-12 && (w[1] - z[1]).abs() < 1e-12);
        assert!(Circle::fit(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).is_none());
    }
}
