//! Conformal map of a closed genus-1 surface onto a flat torus `C / (Z + tau Z)` (Gu and Yau
//! 2003; DESIGN section 4).
//!
//! 1. Tree-cotree homology basis `(a, b)` and the closed 1-forms dual to it.
//! 2. Their harmonic projections `omega_1, omega_2` (one Cholesky of the pinned cotan Laplacian,
//!    two solves) and the conjugate `*omega_1` from the 2 x 2 wedge-product system.
//! 3. The holomorphic form `phi = omega_1 + i *omega_1`, divided by its period along the first
//!    cycle; `tau` is then its period along the second, oriented so that `Im tau > 0`.
//! 4. `tau` reduced by SL(2, Z) to the standard fundamental region `|Re tau| <= 1/2`,
//!    `|tau| >= 1`, changing the cycles (and renormalizing the form) along with it.
//! 5. The map: the normalized form integrated over the torus cut open to a disk. Its image is a
//!    fundamental domain of the lattice `Z + tau Z`; the two sides of every cut edge differ by a
//!    deck transformation `z -> z + m + n tau`.
//! 6. Optionally ([`TorusMap::parallelogram`]), the surface re-cut along the two straight lattice
//!    lines through a vertex, so that its image is exactly the parallelogram spanned by 1 and
//!    `tau`: every face of the fundamental domain is translated by the deck group and clipped to
//!    the parallelogram ([`recut_to_parallelogram`]).

use crate::error::ConformalError;
use crate::topology_check::gate;
use koebe_discrete::forms::integrate_on_cut;
use koebe_discrete::forms::{holomorphic_basis, HarmonicProjector};
use koebe_discrete::homology::{cut_along, cut_graph, homology_basis_of, CutMesh, EdgeLoop};
use koebe_discrete::mobius::{complex, point, Complex64};
use koebe_mesh::topology::TopologyRequirement;
use koebe_mesh::AsSurface;
use koebe_mesh::TriMesh;
use rayon::prelude::*;

/// A conformal map of a genus-1 surface onto a flat torus.
#[derive(Clone, Debug, PartialEq)]
pub struct TorusMap {
    /// The surface cut open to a topological disk along its cut graph.
    pub cut: CutMesh,
    /// Image of every vertex of `cut.mesh`, #V(cut) by 2: a fundamental domain of the lattice.
    pub uv: Vec<[f64; 2]>,
    /// The conformal modulus `tau` (real, imaginary), reduced to the standard fundamental
    /// region: `|Re tau| <= 1/2`, `|tau| >= 1`, `Im tau > 0`.
    pub tau: [f64; 2],
    /// `tau` before the SL(2, Z) reduction: the period along the second tree-cotree generator
    /// over the period along the first (second generator reversed if needed for `Im > 0`).
    pub tau_unreduced: [f64; 2],
    /// The two cycles of the reduced basis as integer combinations of the tree-cotree
    /// generators: cycle `k` is `cycles[k][0] * generators[0] + cycles[k][1] * generators[1]`;
    /// the normalized form has period 1 along cycle 0 and `tau` along cycle 1.
    pub cycles: [[i64; 2]; 2],
    /// The tree-cotree homology generators.
    pub generators: Vec<EdgeLoop>,
    /// The largest relative closedness / co-closedness residual of the harmonic forms.
    pub harmonic_residual: f64,
    /// Sparse Cholesky factorizations computed (one).
    pub factorizations: usize,
}

impl TorusMap {
    /// The generators of the deck group as translations: `z -> z + 1` and `z -> z + tau`.
    pub fn deck_transformations(&self) -> [[f64; 2]; 2] {
        [[1.0, 0.0], self.tau]
    }

    /// The surface re-cut along the lattice lines through the centroid of face 0 of the cut mesh,
    /// mapped onto the closed parallelogram `{s + t tau : 0 <= s, t <= 1}` (that centroid at the
    /// corner 0). A face centroid, not a vertex, so that the lines through it do not run along the
    /// rows of vertices of a regular mesh (the pieces then meet in manifold fans). The re-cut mesh is a topological disk whose faces are pieces of the input's faces, its area
    /// in the plane is `Im tau`; see [`recut_to_parallelogram`].
    ///
    /// Fails like [`recut_to_parallelogram`] (only for a map whose fundamental domain is folded
    /// so badly that a face spans more than [`MAX_PERIODS_PER_FACE`] periods).
    pub fn parallelogram(&self) -> Result<ParallelogramMesh, ConformalError> {
        let origin = match self.cut.mesh.triangles().first() {
            Some(t) => {
                let p = t.map(|v| self.uv[v as usize]);
                [
                    (p[0][0] + p[1][0] + p[2][0]) / 3.0,
                    (p[0][1] + p[1][1] + p[2][1]) / 3.0,
                ]
            }
            None => [0.0; 2],
        };
        recut_to_parallelogram(
            &self.cut.mesh,
            &self.uv,
            origin,
            self.deck_transformations(),
        )
    }
}

/// A planar map re-cut to one parallelogram of its period lattice (see
/// [`recut_to_parallelogram`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ParallelogramMesh {
    /// The re-cut surface: each vertex is a point of a face of the input (its position the
    /// barycentric interpolation there), each triangle a piece of one input face.
    pub mesh: TriMesh,
    /// Image of every vertex of `mesh`, #V by 2, in the closed parallelogram
    /// `{s p1 + t p2 : 0 <= s, t <= 1}` spanned by the two periods.
    pub uv: Vec<[f64; 2]>,
    /// For every triangle of `mesh`, the face of the input it lies in.
    pub source_face: Vec<u32>,
}

/// The largest number of lattice cells a single face may span along either period in
/// [`recut_to_parallelogram`].
pub const MAX_PERIODS_PER_FACE: i64 = 64;

/// Re-cuts a periodic planar map along the lines of its lattice, so that its image is one
/// parallelogram cell.
///
/// - `mesh`: the surface cut open to a disk (#V vertices, #F faces), `uv` its map (#V by 2), whose
///   image is a fundamental domain of the translation group generated by `periods` (a flat torus
///   cut along any cut graph; a tube cut along a seam, with the second period across the tube
///   and the first its width).
/// - `origin`: a point of the plane that becomes the corner 0 of the parallelogram.
/// - `periods`: `[p1, p2]`, positively oriented (`p1 x p2 > 0`).
///
/// Every face is written in lattice coordinates `(s, t)` (`uv = origin + s p1 + t p2`); each of
/// its translates by `-(m, n)` that meets the unit square is clipped to it (Sutherland-Hodgman
/// against four half-planes), points within `1e-9` (in lattice units) are welded, and each clipped
/// polygon becomes its triangle or, with more corners, a star of triangles around its centroid
/// (never a zero-area fan triangle at collinear corners). Pieces narrower than the weld tolerance
/// vanish, and so do the vertices no piece uses. When the input map has no flipped face, the
/// pieces tile the parallelogram: their areas sum to `p1 x p2`, and the re-cut mesh is one piece
/// with one boundary loop and Euler characteristic 1, cut along the two lattice lines. Where a
/// lattice line passes within the weld tolerance of a vertex of the input, that vertex may join
/// two fans of pieces (a non-manifold vertex of an otherwise manifold disk).
///
/// Fails with [`ConformalError::CountMismatch`] if `uv` does not have #V entries, with
/// [`ConformalError::NonFiniteResult`] naming a vertex whose `uv` is not finite, with
/// [`ConformalError::InvalidArgument`] for periods that are not finite and positively oriented
/// or a face that spans more than [`MAX_PERIODS_PER_FACE`] cells, and with
/// [`ConformalError::Mesh`] if the pieces overflow `u32` indices.
pub fn recut_to_parallelogram(
    mesh: &TriMesh,
    uv: &[[f64; 2]],
    origin: [f64; 2],
    periods: [[f64; 2]; 2],
) -> Result<ParallelogramMesh, ConformalError> {
    if uv.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "map coordinates",
            expected: mesh.vertex_count(),
            found: uv.len(),
        });
    }
    let [p1, p2] = periods;
    let det = p1[0] * p2[1] - p1[1] * p2[0];
    if !(det.is_finite() && det > 0.0) {
        return Err(ConformalError::InvalidArgument(format!(
            "lattice periods {p1:?} and {p2:?} are not finite and positively oriented"
        )));
    }
    let mut lattice = Vec::with_capacity(uv.len());
    for (v, p) in uv.iter().enumerate() {
        let d = [p[0] - origin[0], p[1] - origin[1]];
        let st = [
            (d[0] * p2[1] - d[1] * p2[0]) / det,
            (p1[0] * d[1] - p1[1] * d[0]) / det,
        ];
        if !(st[0].is_finite() && st[1].is_finite()) {
            return Err(ConformalError::NonFiniteResult {
                method: "parallelogram re-cut",
                vertex: v,
            });
        }
        lattice.push(st);
    }
    let pieces: Vec<Vec<Polygon>> = (0..mesh.face_count())
        .into_par_iter()
        .map(|f| face_pieces(f, mesh.triangles()[f], &lattice))
        .collect::<Result<_, _>>()?;

    let mut welder = Welder::default();
    let mut corners_bary: Vec<(u32, [f64; 3])> = Vec::new();
    let mut triangles = Vec::new();
    let mut source_face = Vec::new();
    for (f, polygons) in pieces.iter().enumerate() {
        for polygon in polygons {
            let mut ids: Vec<u32> = Vec::with_capacity(polygon.len());
            for &(st, bary) in polygon {
                let (id, new) = welder.insert(st);
                if new {
                    corners_bary.push((f as u32, bary));
                }
                if ids.last() != Some(&id) {
                    ids.push(id);
                }
            }
            while ids.len() > 1 && ids.first() == ids.last() {
                ids.pop();
            }
            if ids.len() < 3 {
                continue;
            }
            if ids.len() == 3 {
                triangles.push([ids[0], ids[1], ids[2]]);
                source_face.push(f as u32);
                continue;
            }
            // A star around the centroid: no triangle degenerates at collinear corners.
            let k = polygon.len() as f64;
            let centre = polygon.iter().fold(([0.0; 2], [0.0; 3]), |(s, b), (p, q)| {
                (
                    [s[0] + p[0] / k, s[1] + p[1] / k],
                    [b[0] + q[0] / k, b[1] + q[1] / k, b[2] + q[2] / k],
                )
            });
            let c = welder.push(centre.0);
            corners_bary.push((f as u32, centre.1));
            for i in 0..ids.len() {
                triangles.push([c, ids[i], ids[(i + 1) % ids.len()]]);
                source_face.push(f as u32);
            }
        }
    }
    // Drop the triangles that welding flattened (a sliver along a lattice line) and the
    // vertices no triangle uses.
    let keep: Vec<bool> = triangles
        .iter()
        .map(|t: &[u32; 3]| {
            let [a, b, c] = t.map(|v| welder.points[v as usize]);
            ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs() > WELD * WELD
        })
        .collect();
    let mut kept = Vec::with_capacity(triangles.len());
    let mut kept_faces = Vec::with_capacity(triangles.len());
    for ((t, f), k) in triangles.iter().zip(&source_face).zip(&keep) {
        if *k {
            kept.push(*t);
            kept_faces.push(*f);
        }
    }
    let mut new_index = vec![u32::MAX; welder.points.len()];
    let mut next = 0u32;
    for t in &mut kept {
        for v in t.iter_mut() {
            if new_index[*v as usize] == u32::MAX {
                new_index[*v as usize] = next;
                next += 1;
            }
            *v = new_index[*v as usize];
        }
    }
    let mut order = vec![0usize; next as usize];
    for (old, &new) in new_index.iter().enumerate() {
        if new != u32::MAX {
            order[new as usize] = old;
        }
    }
    let triangles = kept;
    let source_face = kept_faces;
    let points: Vec<[f64; 2]> = order.iter().map(|&v| welder.points[v]).collect();
    let corners_bary: Vec<(u32, [f64; 3])> = order.iter().map(|&v| corners_bary[v]).collect();
    let positions: Vec<[f64; 3]> = corners_bary
        .iter()
        .map(|&(f, b)| {
            let [x, y, z] = mesh.triangle_positions(f as usize);
            [
                b[0] * x[0] + b[1] * y[0] + b[2] * z[0],
                b[0] * x[1] + b[1] * y[1] + b[2] * z[1],
                b[0] * x[2] + b[1] * y[2] + b[2] * z[2],
            ]
        })
        .collect();
    let uv_out = points
        .iter()
        .map(|st| [st[0] * p1[0] + st[1] * p2[0], st[0] * p1[1] + st[1] * p2[1]])
        .collect();
    Ok(ParallelogramMesh {
        mesh: TriMesh::new(positions, triangles)?,
        uv: uv_out,
        source_face,
    })
}

/// Weld tolerance of [`recut_to_parallelogram`] in lattice units.
const WELD: f64 = 1e-9;

/// A clipped polygon: lattice coordinates and barycentric coordinates in its face per corner.
type Polygon = Vec<([f64; 2], [f64; 3])>;

/// The pieces of face `f` (corners `t`) in the unit square, one per lattice translate meeting it.
fn face_pieces(
    f: usize,
    t: [u32; 3],
    lattice: &[[f64; 2]],
) -> Result<Vec<Polygon>, ConformalError> {
    let corners = t.map(|v| lattice[v as usize]);
    let range = |k: usize| -> Result<(i64, i64), ConformalError> {
        let lo = corners.iter().map(|c| c[k]).fold(f64::INFINITY, f64::min);
        let hi = corners
            .iter()
            .map(|c| c[k])
            .fold(f64::NEG_INFINITY, f64::max);
        let (a, b) = (lo.floor(), hi.ceil() - 1.0);
        if b - a >= MAX_PERIODS_PER_FACE as f64 {
            return Err(ConformalError::InvalidArgument(format!(
                "face {f} spans {} lattice cells; the map is not a fundamental domain",
                b - a + 1.0
            )));
        }
        Ok((a as i64, (b as i64).max(a as i64)))
    };
    let (m0, m1) = range(0)?;
    let (n0, n1) = range(1)?;
    let mut out = Vec::new();
    for m in m0..=m1 {
        for n in n0..=n1 {
            let mut poly: Polygon = (0..3)
                .map(|i| {
                    let mut b = [0.0; 3];
                    b[i] = 1.0;
                    ([corners[i][0] - m as f64, corners[i][1] - n as f64], b)
                })
                .collect();
            for (axis, bound, keep_above) in [
                (0, 0.0, true),
                (0, 1.0, false),
                (1, 0.0, true),
                (1, 1.0, false),
            ] {
                poly = clip(&poly, axis, bound, keep_above);
                if poly.len() < 3 {
                    break;
                }
            }
            if poly.len() >= 3 && polygon_area(&poly).abs() > WELD * WELD {
                out.push(poly);
            }
        }
    }
    Ok(out)
}

/// Sutherland-Hodgman: the part of `poly` with coordinate `axis` `>= bound` (`keep_above`) or
/// `<= bound`; points on the line get the coordinate `bound` exactly.
fn clip(poly: &Polygon, axis: usize, bound: f64, keep_above: bool) -> Polygon {
    let inside = |p: &[f64; 2]| {
        if keep_above {
            p[axis] >= bound
        } else {
            p[axis] <= bound
        }
    };
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, bp) = poly[i];
        let (q, bq) = poly[(i + 1) % poly.len()];
        let (pin, qin) = (inside(&p), inside(&q));
        if pin != qin {
            let s = (bound - p[axis]) / (q[axis] - p[axis]);
            let mut x = [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])];
            x[axis] = bound;
            let b = [
                bp[0] + s * (bq[0] - bp[0]),
                bp[1] + s * (bq[1] - bp[1]),
                bp[2] + s * (bq[2] - bp[2]),
            ];
            out.push((x, b));
        }
        if qin {
            out.push((q, bq));
        }
    }
    out
}

/// Signed area of a polygon in lattice coordinates (shoelace).
fn polygon_area(poly: &Polygon) -> f64 {
    let mut a = 0.0;
    for i in 0..poly.len() {
        let (p, _) = poly[i];
        let (q, _) = poly[(i + 1) % poly.len()];
        a += p[0] * q[1] - p[1] * q[0];
    }
    0.5 * a
}

/// Points of the unit square welded within [`WELD`], snapped onto its sides.
#[derive(Default)]
struct Welder {
    points: Vec<[f64; 2]>,
    cells: std::collections::HashMap<(i64, i64), Vec<u32>>,
}

impl Welder {
    /// The id of the point within the tolerance of `p`, or a new one (`true`).
    fn insert(&mut self, p: [f64; 2]) -> (u32, bool) {
        let p = p.map(|x| {
            if x.abs() <= WELD {
                0.0
            } else if (x - 1.0).abs() <= WELD {
                1.0
            } else {
                x.clamp(0.0, 1.0)
            }
        });
        let cell = |x: f64| (x / WELD).floor() as i64;
        let (ci, cj) = (cell(p[0]), cell(p[1]));
        for di in -1..=1 {
            for dj in -1..=1 {
                if let Some(ids) = self.cells.get(&(ci + di, cj + dj)) {
                    for &id in ids {
                        let q = self.points[id as usize];
                        if (q[0] - p[0]).abs() <= WELD && (q[1] - p[1]).abs() <= WELD {
                            return (id, false);
                        }
                    }
                }
            }
        }
        let id = self.push(p);
        self.cells.entry((ci, cj)).or_default().push(id);
        (id, true)
    }

    /// A new point that nothing welds to (a polygon's centre).
    fn push(&mut self, p: [f64; 2]) -> u32 {
        self.points.push(p);
        (self.points.len() - 1) as u32
    }
}

/// Maps the closed genus-1 `mesh` conformally onto a flat torus; see the module documentation.
///
/// Fails with [`ConformalError::Topology`] unless `mesh` is a connected orientable closed
/// manifold of genus 1, with [`ConformalError::Discrete`] naming a degenerate face, with
/// [`ConformalError::Linalg`] if the Laplacian cannot be factored, and with
/// [`ConformalError::InvalidArgument`] if the periods are degenerate (`Im tau = 0`).
pub fn torus_map(input: &impl AsSurface) -> Result<TorusMap, ConformalError> {
    let surface = gate(
        input,
        &TopologyRequirement::torus(),
        "torus map",
        "a connected orientable closed manifold of genus 1",
    )?;
    let mesh = surface.mesh();
    let he = surface.halfedges();
    crate::progress::report("torus map", 0.0);
    let basis = homology_basis_of(mesh, he)?;
    let projector = HarmonicProjector::new(mesh, he)?;
    crate::progress::report("torus map", 0.25);
    let holo = holomorphic_basis(he, &basis, &projector)?;
    crate::progress::report("torus map", 0.5);
    let (re, im) = match (holo.real.first(), holo.imaginary.first()) {
        (Some(r), Some(i)) if basis.generators.len() == 2 => (r, i),
        _ => {
            return Err(ConformalError::InvalidArgument(format!(
                "a torus needs 2 homology generators, found {}",
                basis.generators.len()
            )))
        }
    };
    let period = |k: usize| -> [f64; 2] {
        let lp = &basis.generators[k];
        [
            lp.integrate(re).unwrap_or(f64::NAN),
            lp.integrate(im).unwrap_or(f64::NAN),
        ]
    };
    let mut alpha = period(0);
    let mut beta = period(1);
    let mut cycles = [[1i64, 0], [0, 1]];
    let mut tau = point(complex(beta) / complex(alpha));
    if !(tau[1].is_finite() && tau[1].abs() > 1e-12 * (1.0 + tau[0].abs())) {
        return Err(ConformalError::InvalidArgument(format!(
            "degenerate periods of the holomorphic form: {alpha:?} and {beta:?}"
        )));
    }
    if tau[1] < 0.0 {
        beta = [-beta[0], -beta[1]];
        cycles[1] = [0, -1];
        tau = point(complex(beta) / complex(alpha));
    }
    let tau_unreduced = tau;
    // SL(2, Z): translate into |Re tau| <= 1/2, invert through the unit circle, repeat.
    for _ in 0..200 {
        let n = tau[0].round();
        if n != 0.0 {
            beta = [beta[0] - n * alpha[0], beta[1] - n * alpha[1]];
            let ni = n as i64;
            cycles[1] = [
                cycles[1][0] - ni * cycles[0][0],
                cycles[1][1] - ni * cycles[0][1],
            ];
            tau = point(complex(beta) / complex(alpha));
        }
        if tau[0] * tau[0] + tau[1] * tau[1] < 1.0 - 1e-12 {
            // (a, b) -> (b, -a): tau -> -1 / tau.
            let old_alpha = alpha;
            alpha = beta;
            beta = [-old_alpha[0], -old_alpha[1]];
            cycles = [cycles[1], [-cycles[0][0], -cycles[0][1]]];
            tau = point(complex(beta) / complex(alpha));
        } else {
            break;
        }
    }
    // The normalized form phi / alpha, edge by edge.
    let (nre, nim): (Vec<f64>, Vec<f64>) = re
        .iter()
        .zip(im)
        .map(|(&x, &y)| {
            let z = point(Complex64::new(x, y) / complex(alpha));
            (z[0], z[1])
        })
        .unzip();
    let cut_edges = cut_graph(he, &basis)?;
    let cut = cut_along(mesh, he, &cut_edges)?;
    crate::progress::report("torus map", 0.75);
    let u = integrate_on_cut(&cut, he, &nre)?;
    let v = integrate_on_cut(&cut, he, &nim)?;
    let uv: Vec<[f64; 2]> = u.into_iter().zip(v).map(|(a, b)| [a, b]).collect();
    if let Some(k) = uv
        .iter()
        .position(|p| !p[0].is_finite() || !p[1].is_finite())
    {
        return Err(ConformalError::NonFiniteResult {
            method: "torus map",
            vertex: k,
        });
    }
    crate::progress::report("torus map", 1.0);
    Ok(TorusMap {
        cut,
        uv,
        tau,
        tau_unreduced,
        cycles,
        generators: basis.generators,
        harmonic_residual: holo.residual,
        factorizations: 1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_mesh::topology::Topology;

    /// The closed parallelogram `s, t in [0, 1]`, exactly (no tolerance).
    fn lattice_coordinates(p: [f64; 2], periods: [[f64; 2]; 2]) -> [f64; 2] {
        let [a, b] = periods;
        let det = a[0] * b[1] - a[1] * b[0];
        [
            (p[0] * b[1] - p[1] * b[0]) / det,
            (a[0] * p[1] - a[1] * p[0]) / det,
        ]
    }

    fn uv_area(mesh: &TriMesh, uv: &[[f64; 2]]) -> f64 {
        mesh.triangles()
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| uv[v as usize]);
                0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
            })
            .sum()
    }

    /// Checks the re-cut: inside the closed cell, pieces tile it (area `det`), a disk whose
    /// boundary points on opposite sides pair up with the same position in space.
    ///
    /// `pair`, if given, bounds the mismatch of paired boundary points on opposite sides (space
    /// and lattice units).
    fn check_recut(cut: &ParallelogramMesh, periods: [[f64; 2]; 2], det: f64, pair: Option<f64>) {
        let mut extreme = [f64::INFINITY, f64::NEG_INFINITY];
        for &p in &cut.uv {
            let st = lattice_coordinates(p, periods);
            for x in st {
                extreme = [extreme[0].min(x), extreme[1].max(x)];
            }
        }
        println!("lattice coordinates span {extreme:?}");
        assert!(
            extreme[0] >= -1e-12 && extreme[1] <= 1.0 + 1e-12,
            "{extreme:?}"
        );
        let area = uv_area(&cut.mesh, &cut.uv);
        println!("area {area:.15} vs {det:.15}");
        assert!((area - det).abs() < 1e-9 * det, "{area} vs {det}");
        // Welded into one piece with one boundary loop and Euler characteristic 1, every edge
        // manifold. (A vertex may still join two fans where a lattice line passes within the
        // weld tolerance of it; the grid test, with no such vertex, is a manifold disk.)
        let topology = Topology::new(&cut.mesh).unwrap();
        println!("re-cut: {}", topology.describe());
        assert_eq!(topology.euler_characteristic, 1, "{}", topology.describe());
        assert_eq!(topology.boundary_loops.len(), 1, "{}", topology.describe());
        assert_eq!(topology.components, 1);
        assert_eq!(topology.non_manifold_edges, 0);
        assert_eq!(topology.isolated_vertices, 0);
        // Opposite sides: every boundary point with s = 0 has a partner at s = 1 (same t, same
        // point in space), and likewise for t.
        let lattice: Vec<[f64; 2]> = cut
            .uv
            .iter()
            .map(|&p| lattice_coordinates(p, periods))
            .collect();
        let Some(pair) = pair else { return };
        let boundary = &topology.boundary_loops[0];
        let mut worst = 0.0f64;
        for axis in 0..2 {
            let side = |value: f64| -> Vec<u32> {
                let mut v: Vec<u32> = boundary
                    .iter()
                    .copied()
                    .filter(|&v| (lattice[v as usize][axis] - value).abs() < 1e-12)
                    .collect();
                v.sort_by(|&a, &b| {
                    lattice[a as usize][1 - axis].total_cmp(&lattice[b as usize][1 - axis])
                });
                v
            };
            let (low, high) = (side(0.0), side(1.0));
            assert_eq!(low.len(), high.len(), "axis {axis}");
            assert!(low.len() >= 2);
            for (&a, &b) in low.iter().zip(&high) {
                let (pa, pb) = (
                    cut.mesh.positions()[a as usize],
                    cut.mesh.positions()[b as usize],
                );
                let gap = (0..3).map(|k| (pa[k] - pb[k]).abs()).fold(0.0, f64::max);
                let dt = (lattice[a as usize][1 - axis] - lattice[b as usize][1 - axis]).abs();
                worst = worst.max(gap).max(dt);
                assert!(gap < pair && dt < pair, "axis {axis}: {gap:e} {dt:e}");
            }
        }
        println!("paired boundary points differ by at most {worst:.1e}");
    }

    /// A grid of the unit square (a disk whose image is a fundamental domain of Z^2, but not the
    /// cell through the chosen origin) re-cut through an interior point.
    #[test]
    fn shifted_square_grid_recuts_onto_the_unit_cell() {
        let n = 9usize;
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
                // A bumpy surface over the square, so the positions carry information.
                positions.push([x, y, 0.1 * (3.0 * x).sin() * (2.0 * y).cos()]);
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let mesh = TriMesh::new(positions.clone(), triangles).unwrap();
        let uv: Vec<[f64; 2]> = positions.iter().map(|p| [p[0], p[1]]).collect();
        let periods = [[1.0, 0.0], [0.0, 1.0]];
        let cut = recut_to_parallelogram(&mesh, &uv, [0.37, 0.21], periods).unwrap();
        check_recut(&cut, periods, 1.0, Some(1e-12));
        let topology = Topology::new(&cut.mesh).unwrap();
        assert_eq!(topology.genus, Some(0), "{}", topology.describe());
        assert!(topology.manifold);
        // Each piece lies in its source face: the point at (s, t) of the cell is the input point
        // (0.37 + s, 0.21 + t) modulo 1, whose height is the bump there.
        for (v, p) in cut.mesh.positions().iter().enumerate() {
            let x = (cut.uv[v][0] + 0.37).rem_euclid(1.0);
            let y = (cut.uv[v][1] + 0.21).rem_euclid(1.0);
            assert!(
                (p[0] - x).abs() < 1e-9 || (p[0] - x).abs() > 1.0 - 1e-9,
                "{p:?} {x}"
            );
            assert!(
                (p[1] - y).abs() < 1e-9 || (p[1] - y).abs() > 1.0 - 1e-9,
                "{p:?} {y}"
            );
        }
        assert_eq!(cut.source_face.len(), cut.mesh.face_count());
    }

    #[test]
    fn bundled_torus_recuts_onto_the_parallelogram_of_tau() {
        let path = koebe_testdata::bundled("meshes/odedstein_torus.obj");
        let mesh = koebe_mesh::io::read_mesh(&path).unwrap().mesh;
        let map = torus_map(&mesh).unwrap();
        let cut = map.parallelogram().unwrap();
        println!(
            "tau {:?}: {} faces re-cut into {} pieces, {} vertices",
            map.tau,
            mesh.face_count(),
            cut.mesh.face_count(),
            cut.mesh.vertex_count()
        );
        println!("harmonic residual {:.1e}", map.harmonic_residual);
        check_recut(&cut, map.deck_transformations(), map.tau[1], Some(1e-9));
        let topology = Topology::new(&cut.mesh).unwrap();
        assert!(topology.manifold, "{}", topology.describe());
        // The corner 0 is the centroid of face 0 of the cut mesh.
        let corner = cut
            .uv
            .iter()
            .zip(cut.mesh.positions())
            .find(|(p, _)| p[0].abs() < 1e-12 && p[1].abs() < 1e-12)
            .map(|(_, q)| *q)
            .unwrap();
        let t = map.cut.mesh.triangles()[0].map(|v| map.cut.mesh.positions()[v as usize]);
        let centroid: Vec<f64> = (0..3)
            .map(|k| (t[0][k] + t[1][k] + t[2][k]) / 3.0)
            .collect();
        assert!((0..3).all(|k| (corner[k] - centroid[k]).abs() < 1e-9));
    }

    #[test]
    fn recut_rejects_bad_periods_and_counts() {
        let mesh = TriMesh::new(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let uv = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let flipped = [[0.0, 1.0], [1.0, 0.0]];
        let err = recut_to_parallelogram(&mesh, &uv, [0.0; 2], flipped).unwrap_err();
        assert!(err.to_string().contains("positively oriented"), "{err}");
        let err = recut_to_parallelogram(&mesh, &uv[..2], [0.0; 2], [[1.0, 0.0], [0.0, 1.0]])
            .unwrap_err();
        assert!(matches!(err, ConformalError::CountMismatch { .. }), "{err}");
        let tiny = [[1e-3, 0.0], [0.0, 1e-3]];
        let err = recut_to_parallelogram(&mesh, &uv, [0.0; 2], tiny).unwrap_err();
        assert!(err.to_string().contains("face 0 spans"), "{err}");
    }
}
