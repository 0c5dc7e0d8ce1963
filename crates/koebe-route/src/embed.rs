//! Virtual coordinates: the network's surface mapped conformally onto a circle domain, the unit
//! disk minus round holes, where greedy forwarding has no local minimum but the target (Sarkar,
//! Yin, Gao, Luo, Gu, "Greedy routing with guaranteed delivery using Ricci flows", IPSN 2009).
//!
//! The map is `koebe_conformal`'s circle-domain map by Koebe's iteration (Zeng, Yin, Zhang, Luo,
//! Gu 2009): the outer cycle goes to the unit circle and every hole to a circle, round to the
//! iteration's tolerance; a surface without holes goes to the unit disk by the harmonic (Tutte)
//! map. The hole circles are fitted to the images of the hole cycles and their circularity
//! reported.
//!
//! The curvature flow route of the paper (curvature 0 inside, `2 pi / n` at each of the `n`
//! outer vertices, `-2 pi` spread over each hole) leaves the holes polygons that turn evenly
//! per vertex, not circles, and its layout does not close around them unless the hole targets
//! are fitted to a cyclic polygon; the fixed-point iteration of those targets on the lengths of
//! the last flow was found to diverge on sensor networks, so the circle-domain map is used.

use crate::error::RouteError;
use crate::surface::NetworkSurface;
use koebe_conformal::circle_domain::{circle_domain_map, order_on_circle, CircleDomainOptions};
use koebe_conformal::fold_repair::{bad_faces, repair_folds};
use koebe_conformal::{disk_map, DiskMethod, DiskOptions};
use koebe_mesh::topology::Topology;
use serde::Serialize;

/// The roundness of the holes (relative deviation from their circles) below which a Koebe
/// iteration that stopped at its step limit is still taken as virtual coordinates (if no
/// triangle is turned over).
pub const ROUND_ENOUGH: f64 = 1e-6;

/// Options of [`virtual_coordinates`].
#[derive(Clone, Debug, PartialEq)]
pub struct VirtualOptions {
    /// Circularity error at which Koebe's iteration stops (default `1e-10`).
    pub tolerance: f64,
    /// Largest number of annulus steps of Koebe's iteration (default 200).
    pub max_iterations: usize,
}

impl Default for VirtualOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 200,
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
        if det.is_nan() || det.abs() <= 1e-300 {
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
    /// Position of every surface vertex (`NetworkSurface` vertex order), #V by 2, moved and
    /// scaled so that the outer boundary lies on the unit circle.
    pub uv: Vec<[f64; 2]>,
    /// The fitted circle of every hole, in `NetworkSurface::holes` order.
    pub hole_circles: Vec<Circle>,
    /// Per hole, the relative deviation of its vertices from its circle ([`Circle::deviation`]).
    pub circularity: Vec<f64>,
    /// The largest entry of `circularity` (0 without holes).
    pub max_circularity: f64,
    /// Annulus steps of Koebe's iteration (1 for a disk).
    pub iterations: usize,
    /// Numeric sparse Cholesky factorizations made.
    pub factorizations: usize,
    /// Triangles flipped (signed area `<= 0`) or degenerate in the layout
    /// (`koebe_conformal::fold_repair::bad_faces`).
    pub flipped_faces: usize,
    /// Boundary vertices put back in cycle order on their circle where the discrete map had
    /// moved one past its neighbour: during the Koebe iteration (summed over its steps) and in
    /// the final layout (after which the folds around them were repaired).
    pub reordered_vertices: usize,
}

/// Virtual coordinates of `surface`: the conformal map onto a circle domain (see the module
/// documentation); a surface without holes goes to the unit disk by the harmonic (Tutte) map.
///
/// Fails with [`RouteError::Conformal`] if the map fails and with [`RouteError::Surface`] if a
/// hole's image is degenerate, if triangles of the layout are turned over, or if the Koebe
/// iteration stops at its step limit with holes round only to more than [`ROUND_ENOUGH`].
pub fn virtual_coordinates(
    surface: &NetworkSurface,
    options: &VirtualOptions,
) -> Result<VirtualCoordinates, RouteError> {
    let mesh = &surface.mesh;
    let (mut uv, iterations, factorizations, reordered_in_map, converged) = if surface
        .holes
        .is_empty()
    {
        let map = disk_map(
            mesh,
            &DiskOptions {
                method: DiskMethod::Tutte,
                ..DiskOptions::default()
            },
        )?;
        (map.uv, 1, 1, 0, true)
    } else {
        let loops = Topology::new(mesh)?.boundary_loops;
        let outer = loops
            .iter()
            .position(|l| l.contains(&surface.outer[0]))
            .ok_or_else(|| RouteError::Surface("the outer cycle is not a boundary loop".into()))?;
        let map = circle_domain_map(
            mesh,
            &CircleDomainOptions {
                tolerance: options.tolerance,
                max_iterations: options.max_iterations,
                outer_loop: Some(outer),
                normalized_hole: None,
            },
        )?;
        (
            map.uv,
            map.iterations,
            map.numeric_factorizations,
            map.reordered_vertices,
            map.converged,
        )
    };
    normalize(&mut uv, &surface.outer);
    let mut hole_circles = Vec::with_capacity(surface.holes.len());
    let mut circularity = Vec::with_capacity(surface.holes.len());
    let lengths_from = surface.positions();
    let unit = Circle {
        center: [0.0, 0.0],
        radius: 1.0,
    };
    let mut reordered_vertices = restore_cycle_order(&mut uv, &surface.outer, &unit, &lengths_from)
        .ok_or_else(|| {
            RouteError::Surface(
                "the outer cycle does not wind once around the unit circle in the layout".into(),
            )
        })?;
    for (h, hole) in surface.holes.iter().enumerate() {
        let points: Vec<[f64; 2]> = hole.iter().map(|&v| uv[v as usize]).collect();
        let circle = Circle::fit(&points).ok_or_else(|| {
            RouteError::Surface(format!("hole {} is degenerate in the layout", h + 1))
        })?;
        reordered_vertices += restore_cycle_order(&mut uv, hole, &circle, &lengths_from)
            .ok_or_else(|| {
                RouteError::Surface(format!(
                    "hole {} does not wind once around its circle in the layout",
                    h + 1
                ))
            })?;
        let points: Vec<[f64; 2]> = hole.iter().map(|&v| uv[v as usize]).collect();
        circularity.push(circle.deviation(&points));
        hole_circles.push(circle);
    }
    if reordered_vertices > 0 {
        repair_folds(mesh, &mut uv)?;
    }
    reordered_vertices += reordered_in_map;
    let flipped_faces = bad_faces(mesh, &uv).len();
    let max_circularity = circularity.iter().copied().fold(0.0, f64::max);
    if converged && flipped_faces > 0 {
        return Err(RouteError::Surface(format!(
            "the circle-domain map converged (holes round to {max_circularity:.1e}) but \
             {flipped_faces} triangles of its layout are turned over, so greedy forwarding \
             can get stuck (the network's surface has boundary sides that are not Gabriel \
             edges, or corridors too thin for the map)"
        )));
    }
    if !converged && (max_circularity > ROUND_ENOUGH || flipped_faces > 0) {
        return Err(RouteError::Surface(format!(
            "the circle-domain map did not converge: after {iterations} Koebe steps the holes \
             are round only to {max_circularity:.1e} and {flipped_faces} triangles are turned \
             over (the network's surface has corridors too thin for the map; triangulating over \
             the coverage gaps, filling larger ones or a longer range helps)"
        )));
    }
    Ok(VirtualCoordinates {
        uv,
        max_circularity,
        hole_circles,
        circularity,
        iterations,
        factorizations,
        flipped_faces,
        reordered_vertices,
    })
}

/// Puts the vertices of the cycle `cycle` back in cycle order on `circle`, their circle in
/// `uv` ([`order_on_circle`], spreading by the edge lengths at `lengths_from`, the true
/// positions), and returns how many were moved; `None` if the cycle does not wind once around
/// the circle's centre. The Koebe iteration does this after each of its steps; this is the
/// final check, after the normalization.
fn restore_cycle_order(
    uv: &mut [[f64; 2]],
    cycle: &[u32],
    circle: &Circle,
    lengths_from: &[[f64; 2]],
) -> Option<usize> {
    let m = cycle.len();
    let mut points: Vec<[f64; 2]> = cycle.iter().map(|&v| uv[v as usize]).collect();
    let lengths: Vec<f64> = (0..m)
        .map(|k| {
            let (p, q) = (
                lengths_from[cycle[k] as usize],
                lengths_from[cycle[(k + 1) % m] as usize],
            );
            (p[0] - q[0]).hypot(p[1] - q[1]).max(f64::MIN_POSITIVE)
        })
        .collect();
    let circle = koebe_conformal::circle_domain::Circle {
        center: circle.center,
        radius: circle.radius,
    };
    let moved = order_on_circle(&mut points, &lengths, &circle)?;
    for (&v, p) in cycle.iter().zip(points) {
        uv[v as usize] = p;
    }
    Some(moved)
}

/// Moves the circle fitted to the outer cycle's vertices ([`Circle::fit`]) onto the unit circle;
/// when no circle fits (fewer than three vertices, collinear ones), moves their centroid to 0
/// and their farthest to distance 1.
fn normalize(uv: &mut [[f64; 2]], outer: &[u32]) {
    let points: Vec<[f64; 2]> = outer.iter().map(|&v| uv[v as usize]).collect();
    let (c, far) = match Circle::fit(&points) {
        Some(circle) => (circle.center, circle.radius),
        None => {
            let m = points.len().max(1) as f64;
            let c = points
                .iter()
                .fold([0.0; 2], |s, p| [s[0] + p[0] / m, s[1] + p[1] / m]);
            let far = points
                .iter()
                .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
                .fold(0.0, f64::max);
            (c, far)
        }
    };
    let s = if far > 0.0 { 1.0 / far } else { 1.0 };
    for p in uv.iter_mut() {
        *p = [(p[0] - c[0]) * s, (p[1] - c[1]) * s];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
