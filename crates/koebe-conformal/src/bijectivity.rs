//! A certificate that a map is bijective onto its image, for the distortion reports.
//!
//! A planar piecewise-linear map of a disk-like mesh is a homeomorphism onto the region its
//! boundary bounds when every face keeps its orientation with nonzero area, every interior vertex's
//! star winds once around its image (signed angle sum `2 pi`), and the image of the boundary is a
//! simple curve (the piecewise-linear case of the Darboux-Picard theorem; see also Lipman 2014,
//! "Bijective mappings of meshes with boundary and the degree in mesh processing", Theorem 1).
//! Several boundary loops must be simple and pairwise disjoint. A map of a closed surface onto the
//! unit sphere is bijective when every face keeps its outward orientation with nonzero area and the
//! spherical triangles cover the sphere once (their solid angles sum to `4 pi`).
//!
//! The boundary test is a segment intersection search over a uniform grid of about as many cells
//! as boundary edges: linear in the boundary length for boundaries of evenly sized edges.

use koebe_mesh::geometry::{cross, dot, norm, sub};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Largest `|sin|` of a corner angle at which a triangle counts as degenerate: a few rounding
/// errors of the cross product relative to its edge lengths, so its orientation is not known.
const DEGENERATE_SINE: f64 = 8.0 * f64::EPSILON;

/// What the certificate found (the counts behind [`crate::DistortionReport::bijective`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Certificate {
    /// Faces whose image is degenerate: `|e1 x e2| <= 8 eps |e1| |e2|` for its edge vectors from
    /// the first corner, so its orientation is not determined in double precision.
    pub degenerate_faces: usize,
    /// Pairs of boundary edges whose images cross, touch or overlap (edges that share a vertex
    /// count only when they fold back onto each other). 0 for a closed surface.
    pub boundary_intersections: usize,
    /// Interior vertices around which the image of the star does not wind exactly once (its
    /// signed angle sum is not `2 pi`); planar maps only.
    pub wound_vertices: usize,
    /// Whether the sphere image covers the sphere exactly once (solid angles sum to `4 pi`); `true`
    /// for planar maps, where it does not apply.
    pub covers_once: bool,
    /// Whether the map was certified at all: `false` for a mesh that is not an orientable
    /// manifold, and for a map into space other than onto a closed sphere.
    pub applicable: bool,
}

impl Certificate {
    /// Whether the map is certified bijective, given its number of flipped faces.
    pub fn bijective(&self, flipped_faces: usize) -> bool {
        self.applicable
            && flipped_faces == 0
            && self.degenerate_faces == 0
            && self.boundary_intersections == 0
            && self.wound_vertices == 0
            && self.covers_once
    }
}

/// Whether the triangle with edge vectors `e1`, `e2` (from its first corner) and cross product
/// magnitude `area2` is degenerate (see [`Certificate::degenerate_faces`]).
pub(crate) fn is_degenerate(area2: f64, l1: f64, l2: f64) -> bool {
    // Not strictly greater, so a NaN area or length counts as degenerate.
    !matches!(
        area2.partial_cmp(&(DEGENERATE_SINE * l1 * l2)),
        Some(std::cmp::Ordering::Greater)
    )
}

/// The certificate of the planar map `uv` (#V by 2) of `mesh`.
pub fn planar_certificate(mesh: &TriMesh, uv: &[[f64; 2]]) -> Certificate {
    let triangles = mesh.triangles();
    let degenerate_faces = triangles
        .par_iter()
        .with_min_len(1 << 12)
        .filter(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            let area2 = (e1[0] * e2[1] - e1[1] * e2[0]).abs();
            is_degenerate(area2, e1[0].hypot(e1[1]), e2[0].hypot(e2[1]))
        })
        .count();
    let Some(topology) = Topology::new(mesh)
        .ok()
        .filter(|t| t.manifold && t.orientable)
    else {
        return Certificate {
            degenerate_faces,
            ..Certificate::default()
        };
    };
    let boundary = topology.is_boundary_vertex();
    Certificate {
        degenerate_faces,
        boundary_intersections: boundary_intersections(&topology.boundary_loops, uv),
        wound_vertices: wound_vertices(triangles, uv, &boundary),
        covers_once: true,
        applicable: true,
    }
}

/// A boundary loop whose image is a slit (an arc or segment traced there and back), for
/// [`slit_certificate`].
#[derive(Clone, Debug, PartialEq)]
pub struct SlitLoop {
    /// The loop's vertices in loop order.
    pub vertices: Vec<u32>,
    /// A coordinate along the slit at each of them (an angle for an arc of a circle, the
    /// ordinate for a vertical segment).
    pub parameter: Vec<f64>,
}

/// The certificate of the planar map `uv` of `mesh` onto a slit domain: as
/// [`planar_certificate`], except on the loops of `slits`. A slit's image overlaps itself by
/// design, so its own edge pairs are not counted; instead its parameter must run from one tip to
/// the other and back without stalling (exactly two turns around the loop), and each extra pair
/// of turns, and each edge along which it stalls, counts as a boundary intersection. Crossings
/// between different loops count as in [`boundary_intersections`].
pub fn slit_certificate(mesh: &TriMesh, uv: &[[f64; 2]], slits: &[SlitLoop]) -> Certificate {
    let mut certificate = planar_certificate(mesh, uv);
    if !certificate.applicable {
        return certificate;
    }
    let mut count = certificate.boundary_intersections;
    for slit in slits {
        count = count.saturating_sub(boundary_intersections(
            std::slice::from_ref(&slit.vertices),
            uv,
        ));
        count += turn_defects(&slit.parameter);
    }
    certificate.boundary_intersections = count;
    certificate
}

/// Stalls and extra turns of the cyclic sequence `t` (see [`slit_certificate`]).
fn turn_defects(t: &[f64]) -> usize {
    let n = t.len();
    let steps: Vec<f64> = (0..n).map(|i| t[(i + 1) % n] - t[i]).collect();
    // A NaN step counts as a stall.
    let stalls = steps
        .iter()
        .filter(|d| d.abs().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater))
        .count();
    let moving: Vec<bool> = steps
        .iter()
        .filter(|d| d.abs() > 0.0)
        .map(|&d| d > 0.0)
        .collect();
    let turns = (0..moving.len())
        .filter(|&i| moving[i] != moving[(i + 1) % moving.len()])
        .count();
    stalls + turns.saturating_sub(2) / 2
}

/// The certificate of a map of `mesh` onto the sphere centered at `center`: `mapped` (#V by 3)
/// are the images of the vertices. Applicable only to a closed orientable manifold.
pub fn sphere_certificate(mesh: &TriMesh, mapped: &[[f64; 3]], center: [f64; 3]) -> Certificate {
    let triangles = mesh.triangles();
    let (degenerate_faces, solid_angle) = triangles
        .par_iter()
        .with_min_len(1 << 12)
        .map(|t| {
            let [a, b, c] = t.map(|v| sub(mapped[v as usize], center));
            let (e1, e2) = (sub(b, a), sub(c, a));
            let degenerate = is_degenerate(norm(cross(e1, e2)), norm(e1), norm(e2));
            (usize::from(degenerate), solid_angle(a, b, c))
        })
        .reduce(|| (0, 0.0), |x, y| (x.0 + y.0, x.1 + y.1));
    let closed = Topology::new(mesh)
        .map(|t| t.manifold && t.orientable && t.is_closed())
        .unwrap_or(false);
    Certificate {
        degenerate_faces,
        boundary_intersections: 0,
        wound_vertices: 0,
        // The solid angles sum to 4 pi times the degree; any other value is a fold or a tear.
        covers_once: (solid_angle - 4.0 * PI).abs() < PI,
        applicable: closed,
    }
}

/// Signed solid angle of the triangle `a, b, c` seen from the origin (Van Oosterom and Strackee
/// 1983): positive when the corners run counter-clockwise seen from outside.
fn solid_angle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (la, lb, lc) = (norm(a), norm(b), norm(c));
    let numerator = dot(a, cross(b, c));
    let denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    2.0 * numerator.atan2(denominator)
}

/// Interior vertices (not flagged in `boundary`) whose image star has a signed angle sum other
/// than `2 pi`: the star's image winds around it zero or several times.
fn wound_vertices(triangles: &[[u32; 3]], uv: &[[f64; 2]], boundary: &[bool]) -> usize {
    let mut sums = vec![0.0f64; uv.len()];
    let mut used = vec![false; uv.len()];
    for t in triangles {
        for c in 0..3 {
            let (v, p, q) = (
                t[c] as usize,
                t[(c + 1) % 3] as usize,
                t[(c + 2) % 3] as usize,
            );
            let (e1, e2) = (
                [uv[p][0] - uv[v][0], uv[p][1] - uv[v][1]],
                [uv[q][0] - uv[v][0], uv[q][1] - uv[v][1]],
            );
            // The angle from e1 to e2, negative in a flipped face.
            sums[v] += (e1[0] * e2[1] - e1[1] * e2[0]).atan2(e1[0] * e2[0] + e1[1] * e2[1]);
            used[v] = true;
        }
    }
    (0..uv.len())
        .filter(|&v| used[v] && !boundary[v] && (sums[v] - 2.0 * PI).abs() > PI)
        .count()
}

/// Number of pairs of edges of the closed polygons `loops` (vertex indices into `points`) whose
/// images cross, touch or overlap; edges sharing a vertex count only when they overlap along a
/// segment. Zero exactly when the loops are simple and pairwise disjoint (up to the rounding of the
/// orientation tests).
pub fn boundary_intersections(loops: &[Vec<u32>], points: &[[f64; 2]]) -> usize {
    let segments: Vec<[u32; 2]> = loops
        .iter()
        .flat_map(|lp| (0..lp.len()).map(move |i| [lp[i], lp[(i + 1) % lp.len()]]))
        .filter(|s| s[0] != s[1])
        .collect();
    if segments.len() < 2 {
        return 0;
    }
    let grid = Grid::new(&segments, points);
    let cells = grid.bin(&segments, points);
    cells
        .par_iter()
        .enumerate()
        .map(|(cell, members)| {
            let mut count = 0;
            for (k, &i) in members.iter().enumerate() {
                for &j in &members[k + 1..] {
                    let (s, t) = (segments[i as usize], segments[j as usize]);
                    // Test each pair once: in the first cell both segments' boxes share.
                    if grid.first_shared_cell(s, t, points) == cell && segments_meet(s, t, points) {
                        count += 1;
                    }
                }
            }
            count
        })
        .sum()
}

/// A uniform grid over the bounding box of the segments, with about one cell per segment.
struct Grid {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
}

impl Grid {
    fn new(segments: &[[u32; 2]], points: &[[f64; 2]]) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &v in segments.iter().flatten() {
            let p = points[v as usize];
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let (w, h) = ((hi[0] - lo[0]).max(0.0), (hi[1] - lo[1]).max(0.0));
        let n = segments.len() as f64;
        let cell = ((w * h / n).sqrt())
            .max(w.max(h) / n)
            .max(f64::MIN_POSITIVE);
        let count = |extent: f64| ((extent / cell) as usize + 1).min(segments.len());
        Self {
            origin: lo,
            cell,
            nx: count(w),
            ny: count(h),
        }
    }

    /// The cell range `[x0, x1] x [y0, y1]` of the bounding box of segment `s`.
    fn range(&self, s: [u32; 2], points: &[[f64; 2]]) -> [usize; 4] {
        let (p, q) = (points[s[0] as usize], points[s[1] as usize]);
        let index = |x: f64, o: f64, n: usize| (((x - o) / self.cell) as usize).min(n - 1);
        let (ix, iy) = (
            |x: f64| index(x, self.origin[0], self.nx),
            |y: f64| index(y, self.origin[1], self.ny),
        );
        [
            ix(p[0].min(q[0])),
            ix(p[0].max(q[0])),
            iy(p[1].min(q[1])),
            iy(p[1].max(q[1])),
        ]
    }

    /// The segments (indices) in every cell their bounding box overlaps.
    fn bin(&self, segments: &[[u32; 2]], points: &[[f64; 2]]) -> Vec<Vec<u32>> {
        let mut cells = vec![Vec::new(); self.nx * self.ny];
        for (i, &s) in segments.iter().enumerate() {
            let [x0, x1, y0, y1] = self.range(s, points);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    cells[y * self.nx + x].push(i as u32);
                }
            }
        }
        cells
    }

    /// The lowest cell both segments' boxes cover (they share one when they are in one cell).
    fn first_shared_cell(&self, s: [u32; 2], t: [u32; 2], points: &[[f64; 2]]) -> usize {
        let (a, b) = (self.range(s, points), self.range(t, points));
        a[2].max(b[2]) * self.nx + a[0].max(b[0])
    }
}

/// `(q - p) x (r - p)`: positive when `p, q, r` turn counter-clockwise.
fn orient(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> f64 {
    (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
}

/// Whether `r`, known to be collinear with `p` and `q`, lies on the closed segment `p q`.
fn on_segment(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> bool {
    r[0] >= p[0].min(q[0])
        && r[0] <= p[0].max(q[0])
        && r[1] >= p[1].min(q[1])
        && r[1] <= p[1].max(q[1])
}

/// Whether the closed segments `s` and `t` meet; segments sharing an endpoint index meet only
/// when they overlap beyond it (the boundary folds back on itself).
fn segments_meet(s: [u32; 2], t: [u32; 2], points: &[[f64; 2]]) -> bool {
    let shared = s.iter().find(|v| t.contains(v)).copied();
    let at = |v: u32| points[v as usize];
    if let Some(c) = shared {
        let a = if s[0] == c { s[1] } else { s[0] };
        let b = if t[0] == c { t[1] } else { t[0] };
        if a == b {
            return true; // the same edge twice
        }
        let (pc, pa, pb) = (at(c), at(a), at(b));
        let (u, w) = (sub2(pa, pc), sub2(pb, pc));
        return orient(pc, pa, pb) == 0.0 && u[0] * w[0] + u[1] * w[1] > 0.0;
    }
    let (p1, p2, q1, q2) = (at(s[0]), at(s[1]), at(t[0]), at(t[1]));
    let (o1, o2) = (orient(p1, p2, q1), orient(p1, p2, q2));
    let (o3, o4) = (orient(q1, q2, p1), orient(q1, q2, p2));
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(p1, p2, q1))
        || (o2 == 0.0 && on_segment(p1, p2, q2))
        || (o3 == 0.0 && on_segment(q1, q2, p1))
        || (o4 == 0.0 && on_segment(q1, q2, p2))
}

fn sub2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slit_runs_there_and_back_once() {
        // There and back, from any starting vertex.
        assert_eq!(turn_defects(&[0.0, 1.0, 2.0, 3.0, 2.0, 1.0]), 0);
        assert_eq!(turn_defects(&[2.0, 3.0, 2.5, 1.0, 0.0, 1.5]), 0);
        // Back and forth twice, and a stall along an edge.
        assert_eq!(turn_defects(&[0.0, 1.0, 2.0, 1.0, 2.0, 1.0]), 1);
        assert_eq!(turn_defects(&[0.0, 1.0, 1.0, 2.0, 0.5]), 1);
    }

    #[test]
    fn crossing_touching_and_folding_polygons() {
        // A square, a bowtie (its diagonals cross), a square touching itself at a vertex and a
        // polygon folding back along an edge.
        let points = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [2.0, 0.0],
        ];
        assert_eq!(boundary_intersections(&[vec![0, 1, 2, 3]], &points), 0);
        assert_eq!(boundary_intersections(&[vec![0, 2, 1, 3]], &points), 1);
        // 0 -> 1 -> 2 -> 4 (on the edge 0 1) -> back: 4 touches edge (0, 1).
        assert!(boundary_intersections(&[vec![0, 1, 2, 4]], &points) > 0);
        // 0 -> 5 -> 4: the edge 5 -> 4 runs back along 0 -> 5.
        assert!(boundary_intersections(&[vec![0, 5, 4, 3]], &points) > 0);
        // Two disjoint loops, then two that cross.
        let mut more = points.to_vec();
        more.extend([[0.25, 0.25], [0.75, 0.25], [0.5, 0.75], [0.5, 1.5]]);
        assert_eq!(
            boundary_intersections(&[vec![0, 1, 2, 3], vec![6, 7, 8]], &more),
            0
        );
        assert_eq!(
            boundary_intersections(&[vec![0, 1, 2, 3], vec![6, 7, 9]], &more),
            2
        );
    }

    #[test]
    fn a_long_circle_and_a_figure_eight_by_the_grid() {
        // 10 000 edges on a circle: simple. The same points in the order of a figure eight
        // (the second half mirrored) cross once at the middle.
        let n = 10_000;
        let circle: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / n as f64;
                [t.cos(), t.sin()]
            })
            .collect();
        let lp: Vec<u32> = (0..n as u32).collect();
        assert_eq!(
            boundary_intersections(std::slice::from_ref(&lp), &circle),
            0
        );
        // Lemniscate of Gerono: x = sin t... crosses itself once at the origin.
        let eight: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let t = 2.0 * PI * (k as f64 + 0.5) / n as f64;
                [t.sin(), (2.0 * t).sin() / 2.0 + 1e-3 * t.cos()]
            })
            .collect();
        assert_eq!(boundary_intersections(&[lp], &eight), 1);
    }
}
