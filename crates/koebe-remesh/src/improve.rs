//! The 3D quality pass: a domain triangulation is Delaunay-refined in the plane, but its lift
//! bends angles (the map is conformal only up to discretization, and the conformal factor varies
//! across a face) and, where the surface folds into a slot narrower than a face (closed eyes and
//! lips of a scan), can turn a face against the surface. Sweeps of two local moves improve the
//! faces they touch, judged first by how many of them are inverted on the surface and then by
//! their smallest 3D angle:
//!
//! - edge flips: an interior edge is flipped when the two new faces score better than the two old
//!   ones and stay counter-clockwise in the domain;
//! - tangential smoothing in the domain: an interior vertex moves toward the centroid of its
//!   neighbours' domain positions (full, half or quarter step) or to the best point of a compass
//!   search around it, lifted again onto the surface, when that improves the score of its star and
//!   no face of the star flips in the domain;
//! - edge collapses: an edge of a face that is inverted or has an angle under half the limit has
//!   a free end merged into its other end when the faces around score better. Where the conformal
//!   map crushes a piece of the surface (a fan of ears hanging off the rest by one edge, mapped
//!   into a sliver along the circle), refinement in the domain fills its image with more vertices
//!   than its area on the surface holds, and the faces they make, lifted, are needles, some turned
//!   over, that no flip or move untangles: on the cfwen face at 5,000 vertices, 2 inverted faces and
//!   an angle of 9.1 degrees before collapses.
//!
//! A face is inverted when its lifted normal points away from the input's normal at two or more
//! of its four samples ([`Lift::inverted`]; the quality measure's flipped faces,
//! [`crate::quality`], count three of four against nearest points, so this test is the
//! stricter). A move never adds an inverted face, and
//! never lowers the smallest angle of the faces it touches below the limit or below where it was,
//! so the domain triangulation stays embedded (every face counter-clockwise) and vertices stay on
//! the input surface (a move inside the domain is tangential on the surface). Vertices flagged
//! fixed (the boundary) never move and are never collapsed away.

use crate::lift::Lift;
use crate::quality::corner_angles_deg;
use koebe_discrete::locate::PointLocation;
use serde::Serialize;
use std::collections::{HashMap, HashSet};

/// What the quality pass did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ImproveReport {
    /// Sweeps run.
    pub sweeps: usize,
    /// Edges flipped.
    pub flips: usize,
    /// Vertex moves accepted.
    pub moves: usize,
    /// Edges collapsed to remove inverted faces (each removes one vertex and two faces).
    pub collapses: usize,
}

/// Faces whose smallest lifted angle is below the limit plus this many degrees take part.
const MARGIN_DEG: f64 = 4.0;
/// Faces whose smallest lifted angle is below this share of the limit, or inverted, have their
/// edges tried for collapses.
const COLLAPSE_BELOW: f64 = 0.5;
/// Directions of the compass search of a smoothing move.
const COMPASS_DIRECTIONS: usize = 8;

/// The state the pass works on: the domain triangulation and the lift of its vertices.
struct State<'a, 'm> {
    uv: &'a mut [[f64; 2]],
    triangles: &'a mut Vec<[u32; 3]>,
    locations: &'a mut [PointLocation],
    positions: &'a mut [[f64; 3]],
    lift: &'a Lift<'m>,
    limit: f64,
}

/// How good a set of faces is: inverted faces (fewer is better), then the smallest angle.
#[derive(Clone, Copy, Debug)]
struct Score {
    inverted: usize,
    min_angle: f64,
}

impl Score {
    fn of(a: Score, b: Score) -> Score {
        Score {
            inverted: a.inverted + b.inverted,
            min_angle: a.min_angle.min(b.min_angle),
        }
    }

    /// Whether `self` has fewer inverted faces than `other`, or as many and a larger smallest
    /// angle.
    fn ranks_above(self, other: Score) -> bool {
        self.inverted < other.inverted
            || (self.inverted == other.inverted && self.min_angle > other.min_angle)
    }

    /// Whether `self` improves on `old` under the angle limit `limit`: fewer inverted faces with
    /// the smallest angle kept at least at the limit (or where it was), or as many with a larger
    /// smallest angle.
    fn better_than(self, old: Score, limit: f64) -> bool {
        if self.inverted < old.inverted {
            self.min_angle >= old.min_angle.min(limit)
        } else {
            self.inverted == old.inverted && self.min_angle > old.min_angle + 1e-9
        }
    }
}

/// Runs up to `sweeps` sweeps of flips and smoothing on the domain triangulation `uv`,
/// `triangles` (counter-clockwise) whose vertices lift to `positions` at `locations` in the input,
/// aiming at a smallest 3D angle of `limit_deg` and no inverted face (see the module
/// documentation). Vertices with `fixed[v]` stay, and edges in `locked` (smaller vertex first;
/// feature edges) are never flipped. Updates all four arrays in place; a collapse leaves its
/// removed vertex in the arrays, used by no face.
#[allow(clippy::too_many_arguments)]
pub fn improve(
    uv: &mut [[f64; 2]],
    triangles: &mut Vec<[u32; 3]>,
    locations: &mut [PointLocation],
    positions: &mut [[f64; 3]],
    fixed: &[bool],
    locked: &HashSet<(u32, u32)>,
    lift: &Lift,
    limit_deg: f64,
    sweeps: usize,
) -> ImproveReport {
    let mut report = ImproveReport::default();
    let mut state = State {
        uv,
        triangles,
        locations,
        positions,
        lift,
        limit: limit_deg,
    };
    for _ in 0..sweeps {
        let flips = state.flip_sweep(locked);
        let moves = state.smooth_sweep(fixed);
        let collapses = state.collapse_sweep(fixed);
        report.sweeps += 1;
        report.flips += flips;
        report.moves += moves;
        report.collapses += collapses;
        if flips + moves + collapses == 0 {
            break;
        }
    }
    report
}

/// Twice the signed domain area of `t` (positive counter-clockwise).
fn orient(uv: &[[f64; 2]], t: [u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| uv[v as usize]);
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The faces a collapse keeps, each as its index and its new corners.
type Collapsed = Vec<(u32, [u32; 3])>;

/// A flip to make: the new score, the face across and the two new faces.
type Flip = (Score, usize, [u32; 3], [u32; 3]);

impl State<'_, '_> {
    fn min_angle(&self, t: [u32; 3]) -> f64 {
        let a = corner_angles_deg(t.map(|v| self.positions[v as usize]));
        a[0].min(a[1]).min(a[2])
    }

    /// Whether face `t` is inverted on the surface ([`Lift::inverted`]).
    fn inverted(&self, t: [u32; 3]) -> bool {
        let q = t.map(|v| self.uv[v as usize]);
        let centroid = [
            (q[0][0] + q[1][0] + q[2][0]) / 3.0,
            (q[0][1] + q[1][1] + q[2][1]) / 3.0,
        ];
        self.lift.inverted(
            t.map(|v| self.positions[v as usize]),
            t.map(|v| self.locations[v as usize].face),
            centroid,
        )
    }

    fn score(&self, t: [u32; 3]) -> Score {
        Score {
            inverted: usize::from(self.inverted(t)),
            min_angle: self.min_angle(t),
        }
    }

    fn star_score(&self, faces: &[u32]) -> Score {
        faces.iter().fold(
            Score {
                inverted: 0,
                min_angle: f64::INFINITY,
            },
            |s, &f| Score::of(s, self.score(self.triangles[f as usize])),
        )
    }

    /// Whether face `t` takes part in a sweep: an angle near or below the limit, or inverted.
    fn wants_work(&self, t: [u32; 3]) -> bool {
        self.min_angle(t) < self.limit + MARGIN_DEG || self.inverted(t)
    }

    /// One sweep of improving flips; returns how many were made. Each face takes part in at most
    /// one flip per sweep, and edges are visited in face order (deterministic).
    fn flip_sweep(&mut self, locked: &HashSet<(u32, u32)>) -> usize {
        // Directed edge (a, b) -> (face, corner opposite).
        let mut sides: HashMap<(u32, u32), (usize, usize)> =
            HashMap::with_capacity(3 * self.triangles.len());
        for (f, t) in self.triangles.iter().enumerate() {
            for c in 0..3 {
                sides.insert((t[(c + 1) % 3], t[(c + 2) % 3]), (f, c));
            }
        }
        let mut touched = vec![false; self.triangles.len()];
        let mut flips = 0;
        for f in 0..self.triangles.len() {
            if touched[f] || !self.wants_work(self.triangles[f]) {
                continue;
            }
            let mut best: Option<Flip> = None;
            for c in 0..3 {
                let t = self.triangles[f];
                let (a, b, p) = (t[(c + 1) % 3], t[(c + 2) % 3], t[c]);
                let Some(&(g, d)) = sides.get(&(b, a)) else {
                    continue;
                };
                if touched[g] || locked.contains(&(a.min(b), a.max(b))) {
                    continue;
                }
                let q = self.triangles[g][d];
                // The flipped edge must not exist already (that would make a double edge).
                if sides.contains_key(&(p, q)) || sides.contains_key(&(q, p)) {
                    continue;
                }
                let (n1, n2) = ([p, a, q], [q, b, p]);
                if orient(self.uv, n1) <= 0.0 || orient(self.uv, n2) <= 0.0 {
                    continue;
                }
                let old = Score::of(self.score(t), self.score(self.triangles[g]));
                let new = Score::of(self.score(n1), self.score(n2));
                let beats_best = best.is_none_or(|(b, ..)| new.better_than(b, self.limit));
                if new.better_than(old, self.limit) && beats_best {
                    best = Some((new, g, n1, n2));
                }
            }
            if let Some((_, g, n1, n2)) = best {
                for (face, t) in [(f, self.triangles[f]), (g, self.triangles[g])] {
                    for c in 0..3 {
                        sides.remove(&(t[(c + 1) % 3], t[(c + 2) % 3]));
                    }
                    touched[face] = true;
                }
                self.triangles[f] = n1;
                self.triangles[g] = n2;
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

    /// One Gauss-Seidel sweep of smoothing moves over the free vertices of faces that want work;
    /// returns how many moves were accepted.
    fn smooth_sweep(&mut self, fixed: &[bool]) -> usize {
        let n = self.uv.len();
        let mut star: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (f, t) in self.triangles.iter().enumerate() {
            for &v in t {
                star[v as usize].push(f as u32);
            }
        }
        let mut candidates = vec![false; n];
        for t in self.triangles.iter() {
            if self.wants_work(*t) {
                for &v in t {
                    candidates[v as usize] = !fixed[v as usize];
                }
            }
        }
        let mut moves = 0;
        for v in 0..n {
            if candidates[v] && !star[v].is_empty() && self.move_vertex(v, &star[v]) {
                moves += 1;
            }
        }
        moves
    }

    /// One sweep of edge collapses on the inverted faces and those with an angle under half the
    /// limit; returns how many were made. Of the edges of such a face, a free end `v` is merged
    /// into the other end `w` (which stays where it is) when the faces of `v`'s star, with `w`
    /// for `v` and the two faces on the edge gone, stay counter-clockwise in the domain and have
    /// fewer inverted faces than the star had, or as many and a better score. Each face takes
    /// part in at most one collapse per sweep, in face order (deterministic).
    fn collapse_sweep(&mut self, fixed: &[bool]) -> usize {
        let mut star: Vec<Vec<u32>> = vec![Vec::new(); self.uv.len()];
        for (f, t) in self.triangles.iter().enumerate() {
            for &v in t {
                star[v as usize].push(f as u32);
            }
        }
        let mut touched = vec![false; self.triangles.len()];
        let mut gone = vec![false; self.triangles.len()];
        let mut collapses = 0;
        for f in 0..self.triangles.len() {
            let t = self.triangles[f];
            if touched[f] || !(self.min_angle(t) < COLLAPSE_BELOW * self.limit || self.inverted(t))
            {
                continue;
            }
            let mut best: Option<(Score, u32, Collapsed)> = None;
            for c in 0..3 {
                for (v, w) in [(t[c], t[(c + 1) % 3]), (t[(c + 1) % 3], t[c])] {
                    let (sv, sw) = (&star[v as usize], &star[w as usize]);
                    if fixed[v as usize] || sv.iter().chain(sw).any(|&g| touched[g as usize]) {
                        continue;
                    }
                    let Some(kept) = self.collapsed(v, w, sv, sw) else {
                        continue;
                    };
                    let new = kept.iter().fold(
                        Score {
                            inverted: 0,
                            min_angle: f64::INFINITY,
                        },
                        |s, &(_, t)| Score::of(s, self.score(t)),
                    );
                    let old = self.star_score(sv);
                    // Removing an inverted face is worth a smaller angle, which the next
                    // sweeps' flips and moves raise again.
                    let accept = new.inverted < old.inverted || new.better_than(old, self.limit);
                    if accept && best.as_ref().is_none_or(|(b, ..)| new.ranks_above(*b)) {
                        best = Some((new, v, kept));
                    }
                }
            }
            let Some((_, v, kept)) = best else {
                continue;
            };
            for &g in &star[v as usize] {
                touched[g as usize] = true;
                gone[g as usize] = true;
            }
            for (g, t) in kept {
                gone[g as usize] = false;
                self.triangles[g as usize] = t;
                for &u in &t {
                    for &h in &star[u as usize] {
                        touched[h as usize] = true;
                    }
                }
            }
            collapses += 1;
        }
        let mut faces = gone.iter();
        self.triangles.retain(|_| !faces.next().is_some_and(|&g| g));
        collapses
    }

    /// The faces of the star `faces` of interior vertex `v` with `v` merged into its neighbour
    /// `w` (whose star is `w_faces`): each face not on the edge `v w`, with `w` for `v` (as face
    /// index and new corners).
    /// `None` when the collapse would not leave a triangulated disk embedded in the domain: `v`
    /// not interior, the edge not on exactly two faces, `v` and `w` sharing a neighbour off those
    /// two faces (the link condition), or a kept face not counter-clockwise.
    fn collapsed(&self, v: u32, w: u32, faces: &[u32], w_faces: &[u32]) -> Option<Collapsed> {
        // v is interior when each neighbour is on exactly two faces of its star.
        let mut around: HashMap<u32, usize> = HashMap::new();
        for &f in faces {
            for u in self.triangles[f as usize] {
                if u != v {
                    *around.entry(u).or_default() += 1;
                }
            }
        }
        if around.values().any(|&k| k != 2) || !around.contains_key(&w) {
            return None;
        }
        let on_edge: Vec<[u32; 3]> = faces
            .iter()
            .map(|&f| self.triangles[f as usize])
            .filter(|t| t.contains(&w))
            .collect();
        if on_edge.len() != 2 {
            return None;
        }
        let apices: HashSet<u32> = on_edge
            .iter()
            .flat_map(|t| t.iter().copied())
            .filter(|&u| u != v && u != w)
            .collect();
        // Neighbours of w.
        let w_neighbours: HashSet<u32> = w_faces
            .iter()
            .flat_map(|&f| self.triangles[f as usize])
            .collect();
        if around
            .keys()
            .any(|u| *u != w && w_neighbours.contains(u) && !apices.contains(u))
        {
            return None;
        }
        let mut kept = Vec::with_capacity(faces.len());
        for &f in faces {
            let t = self.triangles[f as usize];
            if t.contains(&w) {
                continue;
            }
            let moved = t.map(|u| if u == v { w } else { u });
            if orient(self.uv, moved) <= 0.0 {
                return None;
            }
            kept.push((f, moved));
        }
        Some(kept)
    }

    /// Tries the smoothing candidates of vertex `v` with star `faces`; keeps the best one that
    /// improves the star's score and returns whether it moved.
    fn move_vertex(&mut self, v: usize, faces: &[u32]) -> bool {
        let neighbours: Vec<u32> = faces
            .iter()
            .flat_map(|&f| self.triangles[f as usize])
            .filter(|&w| w as usize != v)
            .collect();
        // Centroid of the neighbours in the domain (each counted once per face side).
        let count = neighbours.len() as f64;
        let old_uv = self.uv[v];
        let mut centroid = [0.0; 2];
        let mut reach = 0.0;
        for &w in &neighbours {
            let p = self.uv[w as usize];
            centroid[0] += p[0] / count;
            centroid[1] += p[1] / count;
            reach += (p[0] - old_uv[0]).hypot(p[1] - old_uv[1]) / count;
        }
        let current = self.star_score(faces);
        let (old_position, old_location) = (self.positions[v], self.locations[v]);
        // Candidates: steps toward the centroid, then a compass search around the vertex at a
        // quarter and an eighth of the mean distance to its neighbours in the domain.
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
        let mut best: Option<(Score, [f64; 2], [f64; 3], PointLocation)> = None;
        for p in toward.into_iter().chain(compass) {
            let Some(location) = self.lift.locate_inside(p) else {
                continue;
            };
            self.uv[v] = p;
            if faces
                .iter()
                .any(|&f| orient(self.uv, self.triangles[f as usize]) <= 0.0)
            {
                continue;
            }
            self.positions[v] = self.lift.position(&location);
            self.locations[v] = location;
            let score = self.star_score(faces);
            let beats_best = best.is_none_or(|(b, ..)| score.better_than(b, self.limit));
            if score.better_than(current, self.limit) && beats_best {
                best = Some((score, p, self.positions[v], location));
            }
        }
        let (p, x, l) = match best {
            Some((_, p, x, l)) => (p, x, l),
            None => (old_uv, old_position, old_location),
        };
        self.uv[v] = p;
        self.positions[v] = x;
        self.locations[v] = l;
        best.is_some()
    }
}
