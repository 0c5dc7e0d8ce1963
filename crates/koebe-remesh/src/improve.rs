//! The 3D quality pass: a domain triangulation is Delaunay-refined in the plane, but its lift
//! bends angles (the map is conformal only up to discretization, and the conformal factor varies
//! across a face). Sweeps of two local moves raise the smallest lifted angle:
//!
//! - edge flips: an interior edge is flipped when the two new faces have a larger smallest 3D
//!   angle than the two old ones and stay counter-clockwise in the domain;
//! - tangential smoothing in the domain: an interior vertex moves toward the centroid of its
//!   neighbours' domain positions (full, half or quarter step) or to the best point of a compass
//!   search around it, lifted again onto the surface, when that raises the smallest 3D angle of
//!   its star and no face of the star flips in the domain.
//!
//! Both moves only ever raise the smallest angle of the faces they touch, so the pass never makes
//! the worst angle worse, the domain triangulation stays embedded (every face counter-clockwise),
//! and vertices stay on the input surface (a move inside the domain is tangential on the surface).
//! Vertices flagged fixed (the boundary) never move.

use crate::lift::Lift;
use crate::quality::corner_angles_deg;
use koebe_discrete::locate::PointLocation;
use serde::Serialize;
use std::collections::HashMap;

/// What the quality pass did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ImproveReport {
    /// Sweeps run.
    pub sweeps: usize,
    /// Edges flipped.
    pub flips: usize,
    /// Vertex moves accepted.
    pub moves: usize,
}

/// Faces whose smallest lifted angle is below the limit plus this many degrees take part.
const MARGIN_DEG: f64 = 4.0;
/// Directions of the compass search of a smoothing move.
const COMPASS_DIRECTIONS: usize = 8;

/// Runs up to `sweeps` sweeps of flips and smoothing on the domain triangulation `uv`,
/// `triangles` (counter-clockwise) whose vertices lift to `positions` at `locations` in the input,
/// aiming at a smallest 3D angle of `limit_deg`. Vertices with `fixed[v]` stay. Updates all four
/// arrays in place.
#[allow(clippy::too_many_arguments)]
pub fn improve(
    uv: &mut [[f64; 2]],
    triangles: &mut [[u32; 3]],
    locations: &mut [PointLocation],
    positions: &mut [[f64; 3]],
    fixed: &[bool],
    lift: &Lift,
    limit_deg: f64,
    sweeps: usize,
) -> ImproveReport {
    let mut report = ImproveReport::default();
    let threshold = limit_deg + MARGIN_DEG;
    for _ in 0..sweeps {
        let flips = flip_sweep(uv, triangles, positions, threshold);
        let moves = smooth_sweep(uv, triangles, locations, positions, fixed, lift, threshold);
        report.sweeps += 1;
        report.flips += flips;
        report.moves += moves;
        if flips + moves == 0 {
            break;
        }
    }
    report
}

fn face_min_angle(positions: &[[f64; 3]], t: [u32; 3]) -> f64 {
    let a = corner_angles_deg(t.map(|v| positions[v as usize]));
    a[0].min(a[1]).min(a[2])
}

fn orient(uv: &[[f64; 2]], t: [u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| uv[v as usize]);
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// A flip to make: the gain in smallest angle, the face across and the two new faces.
type Flip = (f64, usize, [u32; 3], [u32; 3]);

/// One sweep of improving flips; returns how many were made. Each face takes part in at most one
/// flip per sweep, and edges are visited in face order (deterministic).
fn flip_sweep(
    uv: &[[f64; 2]],
    triangles: &mut [[u32; 3]],
    positions: &[[f64; 3]],
    threshold: f64,
) -> usize {
    // Directed edge (a, b) -> (face, corner opposite).
    let mut sides: HashMap<(u32, u32), (usize, usize)> =
        HashMap::with_capacity(3 * triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for c in 0..3 {
            sides.insert((t[(c + 1) % 3], t[(c + 2) % 3]), (f, c));
        }
    }
    let mut touched = vec![false; triangles.len()];
    let mut flips = 0;
    for f in 0..triangles.len() {
        if touched[f] || face_min_angle(positions, triangles[f]) >= threshold {
            continue;
        }
        let mut best: Option<Flip> = None;
        for c in 0..3 {
            let t = triangles[f];
            let (a, b, p) = (t[(c + 1) % 3], t[(c + 2) % 3], t[c]);
            let Some(&(g, d)) = sides.get(&(b, a)) else {
                continue;
            };
            if touched[g] {
                continue;
            }
            let q = triangles[g][d];
            // The flipped edge must not exist already (that would make a double edge).
            if sides.contains_key(&(p, q)) || sides.contains_key(&(q, p)) {
                continue;
            }
            let old = face_min_angle(positions, t).min(face_min_angle(positions, triangles[g]));
            let (n1, n2) = ([p, a, q], [q, b, p]);
            if orient(uv, n1) <= 0.0 || orient(uv, n2) <= 0.0 {
                continue;
            }
            let new = face_min_angle(positions, n1).min(face_min_angle(positions, n2));
            if new > old + 1e-9 && best.is_none_or(|(gain, ..)| new - old > gain) {
                best = Some((new - old, g, n1, n2));
            }
        }
        if let Some((_, g, n1, n2)) = best {
            for (face, t) in [(f, triangles[f]), (g, triangles[g])] {
                for c in 0..3 {
                    sides.remove(&(t[(c + 1) % 3], t[(c + 2) % 3]));
                }
                touched[face] = true;
            }
            triangles[f] = n1;
            triangles[g] = n2;
            for (face, t) in [(f, n1), (g, n2)] {
                for c in 0..3 {
                    sides.insert((t[(c + 1) % 3], t[(c + 2) % 3]), (face, c));
                }
            }
            flips += 1;
        }
    }
    flips
}

/// One Gauss-Seidel sweep of smoothing moves over the vertices of faces below the threshold;
/// returns how many moves were accepted.
fn smooth_sweep(
    uv: &mut [[f64; 2]],
    triangles: &[[u32; 3]],
    locations: &mut [PointLocation],
    positions: &mut [[f64; 3]],
    fixed: &[bool],
    lift: &Lift,
    threshold: f64,
) -> usize {
    let n = uv.len();
    let mut star: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            star[v as usize].push(f as u32);
        }
    }
    let mut candidates = vec![false; n];
    for t in triangles.iter() {
        if face_min_angle(positions, *t) < threshold {
            for &v in t {
                candidates[v as usize] = !fixed[v as usize];
            }
        }
    }
    let star_min = |positions: &[[f64; 3]], faces: &[u32]| {
        faces
            .iter()
            .map(|&f| face_min_angle(positions, triangles[f as usize]))
            .fold(f64::INFINITY, f64::min)
    };
    let mut moves = 0;
    for v in 0..n {
        if !candidates[v] || star[v].is_empty() {
            continue;
        }
        let faces = &star[v];
        // Centroid of the neighbours in the domain (each neighbour counted once per face side).
        let mut centroid = [0.0; 2];
        let mut count = 0.0;
        for &f in faces {
            for &w in &triangles[f as usize] {
                if w as usize != v {
                    centroid[0] += uv[w as usize][0];
                    centroid[1] += uv[w as usize][1];
                    count += 1.0;
                }
            }
        }
        centroid = [centroid[0] / count, centroid[1] / count];
        let current = star_min(positions, faces);
        let (old_uv, old_position, old_location) = (uv[v], positions[v], locations[v]);
        // Candidates: steps toward the centroid, then a compass search around the vertex at a
        // quarter and an eighth of the mean distance to its neighbours in the domain.
        let reach = faces
            .iter()
            .flat_map(|&f| triangles[f as usize])
            .filter(|&w| w as usize != v)
            .map(|w| (uv[w as usize][0] - old_uv[0]).hypot(uv[w as usize][1] - old_uv[1]))
            .sum::<f64>()
            / count;
        let toward = [1.0, 0.5, 0.25].map(|step| {
            [
                old_uv[0] + step * (centroid[0] - old_uv[0]),
                old_uv[1] + step * (centroid[1] - old_uv[1]),
            ]
        });
        let compass = (0..2 * COMPASS_DIRECTIONS).map(|k| {
            let r = reach * if k < COMPASS_DIRECTIONS { 0.25 } else { 0.125 };
            let a =
                std::f64::consts::TAU * (k % COMPASS_DIRECTIONS) as f64 / COMPASS_DIRECTIONS as f64;
            [old_uv[0] + r * a.cos(), old_uv[1] + r * a.sin()]
        });
        let mut best: Option<(f64, [f64; 2], [f64; 3], PointLocation)> = None;
        for p in toward.into_iter().chain(compass) {
            if !lift.contains(p) {
                continue;
            }
            uv[v] = p;
            if faces
                .iter()
                .any(|&f| orient(uv, triangles[f as usize]) <= 0.0)
            {
                continue;
            }
            let location = lift.locate(p);
            positions[v] = lift.position(&location);
            let q = star_min(positions, faces);
            if q > current + 1e-9 && best.is_none_or(|(b, ..)| q > b) {
                best = Some((q, p, positions[v], location));
            }
        }
        match best {
            Some((_, p, x, l)) => {
                uv[v] = p;
                positions[v] = x;
                locations[v] = l;
                moves += 1;
            }
            None => {
                uv[v] = old_uv;
                positions[v] = old_position;
                locations[v] = old_location;
            }
        }
    }
    moves
}
