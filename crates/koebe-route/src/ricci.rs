//! Virtual coordinates by the discrete Ricci flow of Sarkar, Yin, Gao, Luo and Gu ("Greedy
//! routing with guaranteed delivery using Ricci flows", IPSN 2009, section 4), beside the
//! circle-domain map of [`crate::embed`] as a cross-check.
//!
//! The flow is the circle packing Ricci flow of `koebe_conformal` (Newton's method on the
//! discrete Ricci energy; Chow and Luo 2003) on the inversive distance pattern that reproduces
//! the surface's own edge lengths (Bowers and Stephenson 2004), with the paper's target
//! curvatures: 0 at interior nodes, `2 pi / n` at each of the `n` nodes of the outer cycle (the
//! outer boundary turns evenly) and `-2 pi / m` at each of the `m` nodes of a hole's cycle
//! (Gauss-Bonnet: the targets sum to `2 pi (1 - holes)`). The flat metric is developed into
//! the plane face by face ([`koebe_discrete::intrinsic::layout_flat`]).
//!
//! The paper's targets fix each hole's turning per node, not its curvature per length, so the
//! holes come out as polygons that turn evenly, round only where their edges are equal, and a
//! flat metric on a domain with holes need not close up around them: the copies of a node
//! reached around a hole differ by a translation. [`RicciTargets::Circles`] (the default) gives
//! every boundary cycle the turning of the polygon inscribed in a circle with the cycle's own
//! side lengths instead: a side of length `l` subtends `theta = 2 asin(l / 2 R)` of that circle,
//! `R` chosen so that the angles of the cycle add up to `2 pi`, and a node turns by half the
//! angles of its two sides (`+` on the outer cycle, `-` on a hole's). The targets depend on the
//! lengths the flow produces, so the flow is repeated, each time from the last metric, towards
//! the targets of its lengths, with the step towards them halved until the gap between the
//! curvatures and the targets of the resulting lengths shrinks (a damped fixed-point iteration).
//! At the fixed point each developed boundary cycle is its inscribed polygon, which closes, so
//! the layout closes around every hole and the cycles lie on circles: a circle domain. Both
//! defects are measured ([`RicciCoordinates`]).

use crate::embed::Circle;
use crate::error::RouteError;
use crate::surface::NetworkSurface;
use koebe_conformal::circle_packing::{
    circle_packing_flow, Background, CirclePacking, CirclePackingOptions, CirclePattern,
    InitialRadii,
};
use koebe_conformal::fold_repair::bad_faces;
use koebe_discrete::intrinsic::{layout_flat, IntrinsicTriangulation};
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The boundary curvatures a Ricci flow is given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum RicciTargets {
    /// The paper's: every node of a cycle turns by the same angle ([`paper_targets`]).
    Paper,
    /// Every cycle turns as the polygon inscribed in a circle with its side lengths (module
    /// documentation), found by the damped iteration: the layout is a circle domain.
    #[default]
    Circles,
}

/// The Ricci-flow layout of a network's surface and how far it is from a circle domain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RicciCoordinates {
    /// Position of every surface vertex (`NetworkSurface` vertex order), the first copy the
    /// layout placed, moved and scaled so that the circle fitted to the outer cycle is the unit
    /// circle.
    pub uv: Vec<[f64; 2]>,
    /// Whether the flow reached its tolerance (`1e-10` radians).
    pub converged: bool,
    /// The flow's final largest curvature error, radians.
    pub curvature_residual: f64,
    /// Newton steps of the flow (summed over the rounds of [`RicciTargets::Circles`]).
    pub iterations: usize,
    /// Flows run towards new targets after the first ([`RicciTargets::Circles`]; 0 for the
    /// paper's targets), including those whose step was halved.
    pub target_rounds: usize,
    /// The largest difference between a boundary node's curvature and the turning the
    /// inscribed polygon of its cycle's final side lengths asks there, radians: what is left of
    /// the fixed-point iteration (for the paper's targets, how far they are from circles).
    pub circle_gap: f64,
    /// The largest distance between two copies of one node in the layout, in the scale of
    /// `uv`: 0 when the metric closes up around every hole.
    pub closing_error: f64,
    /// The circle fitted to each hole's cycle in `uv`, in `NetworkSurface::holes` order.
    pub hole_circles: Vec<Circle>,
    /// The largest relative deviation of a hole's nodes from its circle
    /// ([`Circle::deviation`]); 0 without holes.
    pub max_circularity: f64,
    /// Triangles flipped (signed area `<= 0`) or degenerate in `uv`.
    pub flipped_faces: usize,
}

/// The paper's target curvatures on `surface`: 0 inside, `2 pi / n` on the `n` nodes of the
/// outer cycle, `-2 pi / m` on the `m` nodes of each hole's cycle.
pub fn paper_targets(surface: &NetworkSurface) -> Vec<f64> {
    let mut target = vec![0.0; surface.vertex_count()];
    for &v in &surface.outer {
        target[v as usize] = 2.0 * PI / surface.outer.len() as f64;
    }
    for hole in &surface.holes {
        for &v in hole {
            target[v as usize] = -2.0 * PI / hole.len() as f64;
        }
    }
    target
}

/// The largest gap ([`RicciCoordinates::circle_gap`]) at which the iteration of
/// [`RicciTargets::Circles`] stops, radians.
pub const CIRCLE_GAP_TOLERANCE: f64 = 1e-9;

/// Flows run towards new targets at most, in [`RicciTargets::Circles`].
const MAX_TARGET_ROUNDS: usize = 60;

/// Halvings of the step towards the targets at most, in one round.
const MAX_HALVINGS: usize = 20;

/// The Ricci-flow layout of `surface` with the circle targets ([`RicciTargets::Circles`]).
///
/// Fails as [`ricci_coordinates_with`].
pub fn ricci_coordinates(surface: &NetworkSurface) -> Result<RicciCoordinates, RouteError> {
    ricci_coordinates_with(surface, RicciTargets::Circles)
}

/// The Ricci-flow layout of `surface` with the boundary curvatures `targets` (module
/// documentation).
///
/// Fails with [`RouteError::Conformal`] if the pattern or the flow fails, and with
/// [`RouteError::Surface`] if the first flow does not converge, if a cycle has no inscribed
/// polygon with the centre inside (one side at least as long as all the others), if the
/// iteration of [`RicciTargets::Circles`] stops with a gap above [`CIRCLE_GAP_TOLERANCE`], or if
/// the metric cannot be laid out.
pub fn ricci_coordinates_with(
    surface: &NetworkSurface,
    targets: RicciTargets,
) -> Result<RicciCoordinates, RouteError> {
    let mesh = &surface.mesh;
    let (pattern, u0) = CirclePattern::from_mesh_lengths(
        mesh,
        Background::Euclidean,
        &InitialRadii::SmallestTangentLength,
    )?;
    let edge_of: HashMap<[u32; 2], usize> = pattern
        .edge_vertices()
        .iter()
        .enumerate()
        .map(|(e, &[a, b])| ([a.min(b), a.max(b)], e))
        .collect();
    let cycles: Vec<(&[u32], f64)> = std::iter::once((surface.outer.as_slice(), 1.0))
        .chain(surface.holes.iter().map(|h| (h.as_slice(), -1.0)))
        .collect();
    let circle_targets = |flow: &CirclePacking| -> Result<Vec<f64>, RouteError> {
        let mut target = flow.target_curvature.clone();
        for (h, &(cycle, sign)) in cycles.iter().enumerate() {
            let m = cycle.len();
            let lengths: Vec<f64> = (0..m)
                .map(|k| {
                    let (a, b) = (cycle[k], cycle[(k + 1) % m]);
                    flow.edge_lengths[edge_of[&[a.min(b), a.max(b)]]]
                })
                .collect();
            let turning = inscribed_turning(&lengths).ok_or_else(|| {
                RouteError::Surface(format!(
                    "the {} has no inscribed polygon with the centre inside in the Ricci flow metric (one side is as long as all the others)",
                    if h == 0 { "outer cycle".to_string() } else { format!("hole {h}") }
                ))
            })?;
            for (&v, t) in cycle.iter().zip(turning) {
                target[v as usize] = sign * t;
            }
        }
        Ok(target)
    };
    let gap = |flow: &CirclePacking, goal: &[f64]| {
        cycles
            .iter()
            .flat_map(|(c, _)| c.iter())
            .map(|&v| (goal[v as usize] - flow.curvature[v as usize]).abs())
            .fold(0.0, f64::max)
    };
    let run = |u: &[f64], target: Vec<f64>| {
        circle_packing_flow(
            &pattern,
            u,
            &CirclePackingOptions {
                target_curvature: Some(target),
                ..CirclePackingOptions::default()
            },
        )
    };
    let mut flow = run(&u0, paper_targets(surface))?;
    if !flow.report.converged {
        return Err(RouteError::Surface(format!(
            "the Ricci flow stopped ({:?}) at curvature error {:.3e} after {} steps",
            flow.report.termination, flow.report.curvature_residual, flow.report.iterations
        )));
    }
    let mut iterations = flow.report.iterations;
    let mut goal = circle_targets(&flow)?;
    let mut circle_gap = gap(&flow, &goal);
    let mut target_rounds = 0;
    if targets == RicciTargets::Circles {
        let mut step = 1.0f64;
        'rounds: while circle_gap > CIRCLE_GAP_TOLERANCE {
            for _ in 0..=MAX_HALVINGS {
                if target_rounds == MAX_TARGET_ROUNDS {
                    break 'rounds;
                }
                target_rounds += 1;
                let trial_target: Vec<f64> = flow
                    .target_curvature
                    .iter()
                    .zip(&goal)
                    .map(|(&t, &g)| t + step * (g - t))
                    .collect();
                // A flow that fails or stops short counts as a failed trial.
                if let Ok(trial) = run(&flow.u, trial_target) {
                    iterations += trial.report.iterations;
                    if trial.report.converged {
                        let trial_goal = circle_targets(&trial)?;
                        let trial_gap = gap(&trial, &trial_goal);
                        if trial_gap < (1.0 - 1e-4 * step) * circle_gap {
                            (flow, goal, circle_gap) = (trial, trial_goal, trial_gap);
                            step = (2.0 * step).min(1.0);
                            continue 'rounds;
                        }
                    }
                }
                step *= 0.5;
            }
            break;
        }
        if circle_gap > CIRCLE_GAP_TOLERANCE {
            return Err(RouteError::Surface(format!(
                "the Ricci flow towards round cycles stopped after {target_rounds} rounds with the curvatures {circle_gap:.3e} from those of the inscribed polygons"
            )));
        }
    }
    let unlaid = |e: koebe_discrete::intrinsic::IntrinsicError| {
        RouteError::Surface(format!("the Ricci flow metric cannot be laid out: {e}"))
    };
    let n = surface.vertex_count();
    let tri = IntrinsicTriangulation::from_face_lengths(n, pattern.triangles(), &flow.face_lengths)
        .map_err(unlaid)?;
    let layout = layout_flat(&tri, None).map_err(unlaid)?;
    let mut uv = vec![[f64::NAN; 2]; n];
    for &f in &layout.face_order {
        for (c, &v) in pattern.triangles()[f as usize].iter().enumerate() {
            if uv[v as usize][0].is_nan() {
                uv[v as usize] = layout.corners[f as usize][c];
            }
        }
    }
    let outer: Vec<[f64; 2]> = surface.outer.iter().map(|&v| uv[v as usize]).collect();
    let circle = Circle::fit(&outer).ok_or_else(|| {
        RouteError::Surface("the outer cycle is degenerate in the Ricci flow layout".into())
    })?;
    let s = 1.0 / circle.radius;
    let to_unit = |p: [f64; 2]| [(p[0] - circle.center[0]) * s, (p[1] - circle.center[1]) * s];
    for p in &mut uv {
        *p = to_unit(*p);
    }
    let mut closing_error = 0.0f64;
    for (f, t) in pattern.triangles().iter().enumerate() {
        for (c, &v) in t.iter().enumerate() {
            let q = to_unit(layout.corners[f][c]);
            let p = uv[v as usize];
            closing_error = closing_error.max((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    let mut hole_circles = Vec::with_capacity(surface.holes.len());
    let mut max_circularity = 0.0f64;
    for (h, hole) in surface.holes.iter().enumerate() {
        let points: Vec<[f64; 2]> = hole.iter().map(|&v| uv[v as usize]).collect();
        let circle = Circle::fit(&points).ok_or_else(|| {
            RouteError::Surface(format!(
                "hole {} is degenerate in the Ricci flow layout",
                h + 1
            ))
        })?;
        max_circularity = max_circularity.max(circle.deviation(&points));
        hole_circles.push(circle);
    }
    let flipped_faces = bad_faces(mesh, &uv).len();
    Ok(RicciCoordinates {
        uv,
        converged: flow.report.converged,
        curvature_residual: flow.report.curvature_residual,
        iterations,
        target_rounds,
        circle_gap,
        closing_error,
        hole_circles,
        max_circularity,
        flipped_faces,
    })
}

/// The turning at each corner of the polygon inscribed in a circle, with the circle's centre
/// inside, whose sides (side `k` from corner `k` to corner `k + 1`) have `lengths`: side `k`
/// subtends `theta_k = 2 asin(l_k / 2 R)` with `R` such that the `theta_k` add up to `2 pi`
/// (found by bisection; the sum falls as `R` grows), and corner `k` turns by
/// `(theta_{k-1} + theta_k) / 2`; the turnings add up to `2 pi`. `None` for fewer than three
/// sides, a side that is not positive and finite, or one so long that the centre lies outside
/// (the angles add up to less than `2 pi` already at `R = l_max / 2`).
pub fn inscribed_turning(lengths: &[f64]) -> Option<Vec<f64>> {
    let m = lengths.len();
    if m < 3 || lengths.iter().any(|&l| !(l > 0.0 && l.is_finite())) {
        return None;
    }
    let angles = |r: f64| -> f64 {
        lengths
            .iter()
            .map(|&l| 2.0 * (l / (2.0 * r)).min(1.0).asin())
            .sum()
    };
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    let (mut lo, mut hi) = (0.5 * longest, 0.5 * lengths.iter().sum::<f64>());
    if angles(lo) < 2.0 * PI {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if angles(mid) >= 2.0 * PI {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let theta: Vec<f64> = lengths
        .iter()
        .map(|&l| 2.0 * (l / (2.0 * lo)).min(1.0).asin())
        .collect();
    let scale = 2.0 * PI / theta.iter().sum::<f64>();
    Some(
        (0..m)
            .map(|k| 0.5 * scale * (theta[(k + m - 1) % m] + theta[k]))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_mesh::TriMesh;

    /// A rotationally symmetric annulus on a paraboloid: `rings` rings of `m` nodes, ring `k` at
    /// radius `1 + k`, height `0.3 k^2`, turned by half a step per ring; ring 0 is the hole.
    fn symmetric_annulus(rings: usize, m: usize) -> NetworkSurface {
        let mut points = Vec::new();
        for k in 0..rings {
            for j in 0..m {
                let t = 2.0 * PI * j as f64 / m as f64 + k as f64 * PI / m as f64;
                let r = 1.0 + k as f64;
                points.push([r * t.cos(), r * t.sin(), 0.3 * (k * k) as f64]);
            }
        }
        let id = |k: usize, j: usize| (k * m + j % m) as u32;
        let mut triangles = Vec::new();
        for k in 0..rings - 1 {
            for j in 0..m {
                triangles.push([id(k, j), id(k + 1, j), id(k, j + 1)]);
                triangles.push([id(k, j + 1), id(k + 1, j), id(k + 1, j + 1)]);
            }
        }
        let n = points.len();
        NetworkSurface {
            mesh: TriMesh::new(points, triangles).unwrap(),
            node_of_vertex: (0..n as u32).collect(),
            vertex_of_node: (0..n as u32).collect(),
            outer: (0..m).map(|j| id(rings - 1, j)).collect(),
            holes: vec![(0..m).rev().map(|j| id(0, j)).collect()],
            dropped_triangles: 0,
            filled_holes: 0,
            fill_triangles: 0,
        }
    }

    #[test]
    fn a_symmetric_annulus_flows_to_round_concentric_polygons_that_close() {
        // By symmetry the flat metric with the paper's targets is rotationally symmetric: both
        // cycles are regular polygons about one centre and the layout closes around the hole.
        // The paraboloid's curvature makes the flow move.
        let surface = symmetric_annulus(5, 16);
        let targets = paper_targets(&surface);
        assert!(targets.iter().sum::<f64>().abs() < 1e-12, "Gauss-Bonnet");
        let r = ricci_coordinates(&surface).unwrap();
        assert!(r.converged && r.curvature_residual < 1e-10);
        assert!(r.iterations > 1, "{}", r.iterations);
        assert!(r.closing_error < 1e-10, "{:e}", r.closing_error);
        assert!(r.max_circularity < 1e-10, "{:e}", r.max_circularity);
        let c = r.hole_circles[0];
        assert!(c.center[0].hypot(c.center[1]) < 1e-10 && c.radius < 1.0);
        assert_eq!(r.flipped_faces, 0);
        for &v in &surface.outer {
            let p = r.uv[v as usize];
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-10);
        }
    }
}

#[cfg(test)]
mod circle_tests {
    use super::*;
    use crate::deploy::{deploy, Deployment};
    use crate::field::Field;
    use crate::radio::{radio_graph, RadioModel};
    use crate::simulate::StudyOptions;

    #[test]
    fn inscribed_polygons_turn_as_known() {
        // Regular: 2 pi / m at every corner.
        let t = inscribed_turning(&[0.7; 9]).unwrap();
        assert!(t.iter().all(|&x| (x - 2.0 * PI / 9.0).abs() < 1e-14));
        // A 3 by 4 rectangle (in a circle of radius 5/2): a right angle at every corner.
        let t = inscribed_turning(&[3.0, 4.0, 3.0, 4.0]).unwrap();
        assert!(t.iter().all(|&x| (x - 0.5 * PI).abs() < 1e-14), "{t:?}");
        // A triangle turns by pi minus its angles; the angle of 4-4-6 opposite 6 is obtuse,
        // so its circumcentre is outside.
        let t = inscribed_turning(&[5.0, 5.0, 6.0]).unwrap();
        let apex = (1.0 - 2.0 * 0.6f64.powi(2)).acos(); // between the sides of 5, opposite 6
        assert!((t[1] - (PI - apex)).abs() < 1e-13, "{t:?}");
        assert!(inscribed_turning(&[4.0, 4.0, 6.0]).is_none());
        assert!(inscribed_turning(&[1.0, 1.0]).is_none());
    }

    /// The surface of 900 nodes on a perturbed grid in the benchmark's field (a spiked lake and
    /// a building), range 2.5.
    fn lake_surface() -> NetworkSurface {
        let field = Field::lake_and_building(32.0).unwrap();
        let positions = deploy(&field, 900, Deployment::PerturbedGrid { jitter: 0.4 }, 3).unwrap();
        let graph = radio_graph(&positions, 2.5, RadioModel::UnitDisk, 3).unwrap();
        NetworkSurface::build(
            &graph,
            &positions,
            Some(&field),
            &StudyOptions::default().surface,
        )
        .unwrap()
    }

    #[test]
    fn round_targets_close_the_layout_around_the_holes_on_circles() {
        let surface = lake_surface();
        assert_eq!(surface.holes.len(), 2);
        let paper = ricci_coordinates_with(&surface, RicciTargets::Paper).unwrap();
        // The paper's targets: the metric does not close, the holes are not round.
        assert!(paper.closing_error > 1e-3, "{:e}", paper.closing_error);
        assert!(paper.max_circularity > 1e-2, "{:e}", paper.max_circularity);
        assert!(paper.circle_gap > 1e-3, "{:e}", paper.circle_gap);
        let round = ricci_coordinates(&surface).unwrap();
        assert!(
            round.circle_gap <= CIRCLE_GAP_TOLERANCE,
            "{:e}",
            round.circle_gap
        );
        assert!(round.closing_error < 1e-6, "{:e}", round.closing_error);
        assert!(round.max_circularity < 1e-6, "{:e}", round.max_circularity);
        assert!(round.target_rounds > 0);
        for &v in &surface.outer {
            let p = round.uv[v as usize];
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-6);
        }
        assert_eq!(round.flipped_faces, 0);
    }
}
