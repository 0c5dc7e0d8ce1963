//! Developing an intrinsic metric into the plane, the Poincare disk or the unit sphere.
//!
//! The faces are visited breadth-first from face 0 (and from the lowest unvisited face of every
//! further component), crossing only interior edges that are not cut; each face reached across
//! an edge gets the two positions of that edge from its parent and its third vertex from the
//! two placed ones, its two lengths and its corner angle (from the lengths, in the layout's
//! geometry). Positions are kept per corner, so a surface that is not cut to a disk (or a cone
//! metric) still lays out: where two copies of a vertex disagree, the seam between them is a
//! rigid motion of the model space ([`PlanarLayout::seam_motions`]).
//!
//! Formulas, with complex numbers for the plane and the disk:
//! - Flat: the root face has `z_0 = 0`, `z_1 = l_01`, `z_2 = l_02 e^{i alpha_0}`; a new vertex
//!   `r` left of the placed edge `p -> q` is `p + l_pr e^{i theta} (q - p) / |q - p|`, `theta`
//!   the angle at `p`.
//! - Hyperbolic (Poincare disk, curvature -1, `|dz| 2 / (1 - |z|^2)`): a point at distance `d`
//!   from the origin has modulus `tanh(d / 2)`. The root face is placed as in the flat case with
//!   moduli `tanh(l / 2)`. For a new vertex, the isometry `M(z) = e^{-i phi} (z - p) / (1 -
//!   conj(p) z)` takes `p` to `0` and `q` to the positive real axis (`phi = arg` of the image of
//!   `q` under the first factor); the vertex is `M^{-1}(tanh(l_pr / 2) e^{i theta})` with
//!   `M^{-1}(w) = (w' + p) / (1 + conj(p) w')`, `w' = e^{i phi} w` (Beardon, The Geometry of
//!   Discrete Groups, sections 7.2 and 7.4).
//! - Spherical (unit vectors): the root's first vertex is the north pole; a new vertex is
//!   `cos(l_pr) p + sin(l_pr) (cos theta t + sin theta p x t)`, `t` the unit tangent at `p`
//!   towards `q`.

use super::triangle::Geometry;
use super::{IntrinsicError, IntrinsicTriangulation};
use crate::mobius::{
    complex, disk_automorphism, disk_automorphism_inverse, point, Complex64, Mobius,
};
use std::collections::VecDeque;

/// A layout in the plane or the Poincare disk: positions per face corner.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarLayout {
    /// The geometry it was developed in ([`Geometry::Euclidean`] or [`Geometry::Hyperbolic`]).
    pub geometry: Geometry,
    /// Position of every face corner, #F by 3 (`[f][c]` is the corner of vertex
    /// `triangles[f][c]`), as `[x, y]` (complex numbers; in the unit disk for hyperbolic).
    pub corners: Vec<[[f64; 2]; 3]>,
    /// Per edge, #E: whether the layout crossed it (an edge of the spanning tree of faces).
    pub tree_edge: Vec<bool>,
    /// The faces in the order they were placed, #F.
    pub face_order: Vec<u32>,
    /// Number of connected pieces the cut left (each laid out from its own root).
    pub pieces: usize,
}

/// A layout on the unit sphere: positions per face corner.
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalLayout {
    /// Position of every face corner, #F by 3 unit vectors.
    pub corners: Vec<[[f64; 3]; 3]>,
    /// Per edge, #E: whether the layout crossed it.
    pub tree_edge: Vec<bool>,
    /// The faces in the order they were placed.
    pub face_order: Vec<u32>,
    /// Number of connected pieces.
    pub pieces: usize,
}

/// The rigid motion across one seam edge of a planar layout: the Mobius map
/// `z -> (a z + b) / (c z + d)` that takes the positions on the side of the edge's first
/// halfedge to those on its twin's side. Flat seams have `c = 0`, `d = 1` (a rotation `a`,
/// `|a| = 1`, and a translation `b`); hyperbolic seams are in `PSU(1, 1)`, normalized so that
/// `a d - b c = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeamMotion {
    /// The edge.
    pub edge: usize,
    /// The motion `z -> (a z + b) / (c z + d)`.
    pub motion: Mobius,
}

impl SeamMotion {
    /// Applies the motion to the point `z`.
    pub fn apply(&self, z: [f64; 2]) -> [f64; 2] {
        point(self.motion.apply(complex(z)))
    }
}

/// Lays out the Euclidean metric of `tri` in the plane (see the module documentation),
/// crossing no edge flagged in `is_cut_edge` (#E; `None` crosses every interior edge).
///
/// Fails with [`IntrinsicError::CountMismatch`] for a wrong-sized `is_cut_edge`,
/// [`IntrinsicError::TriangleInequality`] naming a face whose lengths are not a triangle and
/// [`IntrinsicError::Layout`] if a position is not finite.
pub fn layout_flat(
    tri: &IntrinsicTriangulation,
    is_cut_edge: Option<&[bool]>,
) -> Result<PlanarLayout, IntrinsicError> {
    planar(tri, is_cut_edge, Geometry::Euclidean)
}

/// Lays out the hyperbolic metric of `tri` (lengths are hyperbolic distances) in the Poincare
/// disk by hyperbolic isometries (see the module documentation); cuts and failures as
/// [`layout_flat`], and [`IntrinsicError::Layout`] if a vertex falls outside the unit disk in
/// floating point (lengths too long for double precision, about 36).
pub fn layout_hyperbolic(
    tri: &IntrinsicTriangulation,
    is_cut_edge: Option<&[bool]>,
) -> Result<PlanarLayout, IntrinsicError> {
    planar(tri, is_cut_edge, Geometry::Hyperbolic)
}

/// Lays out the spherical metric of `tri` (lengths are great-circle distances on the unit
/// sphere) on the unit sphere; cuts and failures as [`layout_flat`].
pub fn layout_spherical(
    tri: &IntrinsicTriangulation,
    is_cut_edge: Option<&[bool]>,
) -> Result<SphericalLayout, IntrinsicError> {
    let angles = tri.corner_angles(Geometry::Spherical)?;
    let north = [0.0, 0.0, 1.0];
    let place = |p: [f64; 3], q: [f64; 3], d: f64, theta: f64| -> [f64; 3] {
        let pq = dot3(p, q);
        let t = normalize3(sub3(q, scale3(p, pq)));
        let b = cross3(p, t);
        let dir = add3(scale3(t, theta.cos()), scale3(b, theta.sin()));
        normalize3(add3(scale3(p, d.cos()), scale3(dir, d.sin())))
    };
    let (corners, tree_edge, face_order, pieces) = develop(
        tri,
        is_cut_edge,
        &angles,
        |l01, l02, a0| {
            let p1 = [l01.sin(), 0.0, l01.cos()];
            [north, p1, place(north, p1, l02, a0)]
        },
        place,
        |p: [f64; 3]| p.iter().all(|x| x.is_finite()),
    )?;
    Ok(SphericalLayout {
        corners,
        tree_edge,
        face_order,
        pieces,
    })
}

fn planar(
    tri: &IntrinsicTriangulation,
    is_cut_edge: Option<&[bool]>,
    geometry: Geometry,
) -> Result<PlanarLayout, IntrinsicError> {
    let angles = tri.corner_angles(geometry)?;
    let hyperbolic = geometry == Geometry::Hyperbolic;
    let radius = |d: f64| if hyperbolic { (0.5 * d).tanh() } else { d };
    let place = |p: [f64; 2], q: [f64; 2], d: f64, theta: f64| -> [f64; 2] {
        let (p, q) = (complex(p), complex(q));
        let step = Complex64::from_polar(radius(d), theta);
        point(if hyperbolic {
            // M(z) = rot * (z - p) / (1 - conj(p) z); rot = conj(w) / |w|, w = T_p(q).
            let w = disk_automorphism(p, q);
            disk_automorphism_inverse(p, w / w.norm() * step)
        } else {
            let dir = q - p;
            p + dir / dir.norm() * step
        })
    };
    let inside = |z: [f64; 2]| {
        z[0].is_finite() && z[1].is_finite() && (!hyperbolic || complex(z).norm() < 1.0)
    };
    let (corners, tree_edge, face_order, pieces) = develop(
        tri,
        is_cut_edge,
        &angles,
        |l01, l02, a0| {
            let (r1, r2) = (radius(l01), radius(l02));
            [[0.0, 0.0], [r1, 0.0], [r2 * a0.cos(), r2 * a0.sin()]]
        },
        place,
        inside,
    )?;
    Ok(PlanarLayout {
        geometry,
        corners,
        tree_edge,
        face_order,
        pieces,
    })
}

type Developed<P> = (Vec<[P; 3]>, Vec<bool>, Vec<u32>, usize);

/// Breadth-first development shared by the three geometries: `root(l01, l02, alpha0)` places a
/// root face, `place(p, q, l_pr, theta)` a vertex left of `p -> q`.
fn develop<P: Copy + Default>(
    tri: &IntrinsicTriangulation,
    is_cut_edge: Option<&[bool]>,
    angles: &[[f64; 3]],
    root: impl Fn(f64, f64, f64) -> [P; 3],
    place: impl Fn(P, P, f64, f64) -> P,
    valid: impl Fn(P) -> bool,
) -> Result<Developed<P>, IntrinsicError> {
    let (nf, ne) = (tri.face_count(), tri.edge_count());
    if let Some(cut) = is_cut_edge {
        if cut.len() != ne {
            return Err(IntrinsicError::CountMismatch {
                what: "edge cut flags",
                expected: ne,
                found: cut.len(),
            });
        }
    }
    let cut = |e: usize| is_cut_edge.is_some_and(|c| c[e]);
    let mut corners = vec![[P::default(); 3]; nf];
    let mut placed = vec![false; nf];
    let mut tree_edge = vec![false; ne];
    let mut order = Vec::with_capacity(nf);
    let mut pieces = 0;
    let check = |face: usize, c: usize, p: P| -> Result<P, IntrinsicError> {
        if valid(p) {
            Ok(p)
        } else {
            Err(IntrinsicError::Layout {
                face,
                vertex: tri.triangles()[face][c] as usize,
                reason: "its position is not finite or leaves the model space",
            })
        }
    };
    for start in 0..nf {
        if placed[start] {
            continue;
        }
        pieces += 1;
        // Corner 0 at the root position, corner 1 along the first axis.
        let l01 = tri.halfedge_length(3 * start + 2);
        let l02 = tri.halfedge_length(3 * start + 1);
        let r = root(l01, l02, angles[start][0]);
        for (c, &p) in r.iter().enumerate() {
            corners[start][c] = check(start, c, p)?;
        }
        placed[start] = true;
        order.push(start as u32);
        let mut queue = VecDeque::from([start]);
        while let Some(f) = queue.pop_front() {
            for c in 0..3 {
                let h = 3 * f + c;
                let Some(g) = tri.twin(h) else { continue };
                let (f2, c2) = (g / 3, g % 3);
                let e = tri.edge(h);
                if placed[f2] || cut(e) {
                    continue;
                }
                // g runs from head(h) to tail(h).
                let p = corners[f][(c + 2) % 3];
                let q = corners[f][(c + 1) % 3];
                corners[f2][(c2 + 1) % 3] = p;
                corners[f2][(c2 + 2) % 3] = q;
                let d = tri.halfedge_length(3 * f2 + (c2 + 2) % 3);
                let theta = angles[f2][(c2 + 1) % 3];
                corners[f2][c2] = check(f2, c2, place(p, q, d, theta))?;
                placed[f2] = true;
                tree_edge[e] = true;
                order.push(f2 as u32);
                queue.push_back(f2);
            }
        }
    }
    Ok((corners, tree_edge, order, pieces))
}

impl PlanarLayout {
    /// One position per vertex of `cut` (its first corner, in face order), and the largest
    /// distance (Euclidean, in layout coordinates) between that position and any other corner of
    /// the same cut vertex: round-off for a flat disk, the mismatch across uncut seams
    /// otherwise. Fails with [`IntrinsicError::CountMismatch`] if `cut` does not have this
    /// layout's faces.
    pub fn vertex_positions(
        &self,
        cut: &CutTriangulation,
    ) -> Result<(Vec<[f64; 2]>, f64), IntrinsicError> {
        gather_corners(cut, &self.corners, |a, b| (complex(a) - complex(b)).norm())
    }

    /// The motion across every interior edge that the layout did not cross (see
    /// [`SeamMotion`]), in edge order. For a flat torus the translations are lattice vectors
    /// and the rotations 1; for a cone metric the rotation is the holonomy around the cones the
    /// seam separates.
    pub fn seam_motions(&self, tri: &IntrinsicTriangulation) -> Vec<SeamMotion> {
        let mut out = Vec::new();
        for e in 0..tri.edge_count() {
            if self.tree_edge[e] {
                continue;
            }
            let (h, Some(g)) = tri.edge_halfedges(e) else {
                continue;
            };
            let (f, c) = (h / 3, h % 3);
            let (f2, c2) = (g / 3, g % 3);
            // Same vertices on both sides: tail(h) = head(g), head(h) = tail(g).
            let (p1, q1) = (self.corners[f][(c + 1) % 3], self.corners[f][(c + 2) % 3]);
            let (p2, q2) = (
                self.corners[f2][(c2 + 2) % 3],
                self.corners[f2][(c2 + 1) % 3],
            );
            let [p1, q1, p2, q2] = [p1, q1, p2, q2].map(complex);
            let motion = match self.geometry {
                Geometry::Hyperbolic => {
                    // M_k = frame taking (p_k, q_k) to (0, positive axis); motion = M_2^{-1} M_1.
                    let m1 = frame(p1, q1);
                    let m2 = frame(p2, q2);
                    m2.inverse().compose(&m1).normalized()
                }
                _ => {
                    let a = (q2 - p2) / (q1 - p1);
                    let a = a / a.norm();
                    Mobius::affine(a, p2 - a * p1)
                }
            };
            out.push(SeamMotion { edge: e, motion });
        }
        out
    }
}

/// One position per vertex of `cut` (its first corner in face order) from per-face corner
/// positions, and the largest `distance` between that position and another corner of the same
/// vertex. Shared by the planar and the spherical layouts.
fn gather_corners<const D: usize>(
    cut: &CutTriangulation,
    corners: &[[[f64; D]; 3]],
    distance: impl Fn([f64; D], [f64; D]) -> f64,
) -> Result<(Vec<[f64; D]>, f64), IntrinsicError> {
    if cut.triangles.len() != corners.len() {
        return Err(IntrinsicError::CountMismatch {
            what: "faces of the cut triangulation",
            expected: corners.len(),
            found: cut.triangles.len(),
        });
    }
    let n = cut.original_vertex.len();
    let mut pos = vec![[f64::NAN; D]; n];
    let mut seen = vec![false; n];
    let mut gap: f64 = 0.0;
    for (t, cs) in cut.triangles.iter().zip(corners) {
        for c in 0..3 {
            let v = t[c] as usize;
            if seen[v] {
                gap = gap.max(distance(pos[v], cs[c]));
            } else {
                seen[v] = true;
                pos[v] = cs[c];
            }
        }
    }
    Ok((pos, gap))
}

impl SphericalLayout {
    /// One position per vertex of `cut` and the largest chordal distance between copies of a
    /// vertex; see [`PlanarLayout::vertex_positions`].
    pub fn vertex_positions(
        &self,
        cut: &CutTriangulation,
    ) -> Result<(Vec<[f64; 3]>, f64), IntrinsicError> {
        gather_corners(cut, &self.corners, |a, b| norm3(sub3(a, b)))
    }
}

/// An intrinsic triangulation cut open along some edges: the corners of a vertex stay together
/// across every uncut interior edge, and each class of corners is one vertex of the cut.
#[derive(Clone, Debug, PartialEq)]
pub struct CutTriangulation {
    /// Triangles on the cut's vertices, #F by 3 (face `f` is face `f` of the triangulation).
    pub triangles: Vec<[u32; 3]>,
    /// For each cut vertex, the vertex it is a copy of; vertices `0..#V` keep their index (the
    /// first class of each vertex in corner order), extra copies follow.
    pub original_vertex: Vec<u32>,
    /// Per edge, #E: whether it was cut.
    pub is_cut_edge: Vec<bool>,
}

/// Cuts `tri` along the edges flagged in `is_cut_edge` (#E); see [`CutTriangulation`]. With
/// the complement of a layout's [`PlanarLayout::tree_edge`] the result is the topological disk
/// that layout developed.
///
/// Fails with [`IntrinsicError::CountMismatch`] for a wrong-sized `is_cut_edge`.
pub fn cut_triangulation(
    tri: &IntrinsicTriangulation,
    is_cut_edge: &[bool],
) -> Result<CutTriangulation, IntrinsicError> {
    let (nf, ne, nv) = (tri.face_count(), tri.edge_count(), tri.vertex_count());
    if is_cut_edge.len() != ne {
        return Err(IntrinsicError::CountMismatch {
            what: "edge cut flags",
            expected: ne,
            found: is_cut_edge.len(),
        });
    }
    let nh = 3 * nf;
    let mut parent: Vec<u32> = (0..nh as u32).collect();
    for h in 0..nh {
        let Some(g) = tri.twin(h) else { continue };
        if h > g || is_cut_edge[tri.edge(h)] {
            continue;
        }
        let (f, c, f2, c2) = (h / 3, h % 3, g / 3, g % 3);
        for (a, b) in [
            (3 * f + (c + 1) % 3, 3 * f2 + (c2 + 2) % 3),
            (3 * f + (c + 2) % 3, 3 * f2 + (c2 + 1) % 3),
        ] {
            let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    let mut class_vertex = vec![u32::MAX; nh];
    let mut used = vec![false; nv];
    let mut original_vertex: Vec<u32> = (0..nv as u32).collect();
    let mut triangles = tri.triangles().to_vec();
    for corner in 0..nh {
        let r = find(&mut parent, corner as u32) as usize;
        let v = tri.triangles()[corner / 3][corner % 3];
        if class_vertex[r] == u32::MAX {
            class_vertex[r] = if used[v as usize] {
                original_vertex.push(v);
                (original_vertex.len() - 1) as u32
            } else {
                used[v as usize] = true;
                v
            };
        }
        triangles[corner / 3][corner % 3] = class_vertex[r];
    }
    Ok(CutTriangulation {
        triangles,
        original_vertex,
        is_cut_edge: is_cut_edge.to_vec(),
    })
}

impl CutTriangulation {
    /// The faces of `input` on the vertices of this cut, which cuts `last`: a triangulation of
    /// the same surface on the same vertices, reached from `input` by edge flips (edge and
    /// face indices as [`IntrinsicTriangulation`] keeps them through flips). `unflipped` (#E)
    /// flags the edges of `last` that are still the edges of `input` they began as (the same
    /// curve on the surface). When every cut edge is one of them, the cut crosses no face of
    /// `input`, and each corner of an input face belongs to one wedge of its vertex: the corners
    /// met turning about the vertex (across the sides that leave it) up to the first cut or
    /// boundary edge. That edge is a side of a face of `last` on the same side of it, and the
    /// corner of that face at the vertex names the copy. So the input faces, drawn on the
    /// positions of the cut's vertices, lie in the chart of the cut and meet across the cut as
    /// its faces do. Returns `None` if a cut edge is not flagged in `unflipped` (or the counts
    /// do not match).
    pub fn input_face_copies(
        &self,
        input: &IntrinsicTriangulation,
        last: &IntrinsicTriangulation,
        unflipped: &[bool],
    ) -> Option<Vec<[u32; 3]>> {
        let ne = input.edge_count();
        let counts_match = last.edge_count() == ne
            && unflipped.len() == ne
            && self.is_cut_edge.len() == ne
            && last.face_count() == input.face_count()
            && self.triangles.len() == input.face_count()
            && last.vertex_count() == input.vertex_count();
        if !counts_match || (0..ne).any(|e| self.is_cut_edge[e] && !unflipped[e]) {
            return None;
        }
        let mut faces = input.triangles().to_vec();
        for (f, face) in faces.iter_mut().enumerate() {
            for (c, slot) in face.iter_mut().enumerate() {
                let v = input.triangles()[f][c] as usize;
                // The side from the corner's vertex to the next corner.
                let start = 3 * f + (c + 2) % 3;
                let mut h = start;
                let anchor = loop {
                    let twin = input.twin(h);
                    if self.is_cut_edge[input.edge(h)] || twin.is_none() {
                        break Some(h);
                    }
                    let g = twin?;
                    // `g` ends at `v`, at corner `g % 3 + 2` of its face; leave `v` from there.
                    h = 3 * (g / 3) + (g % 3 + 1) % 3;
                    if h == start {
                        break None;
                    }
                };
                *slot = match anchor {
                    // No cut or boundary edge at `v`: one copy, which keeps its index.
                    None => v as u32,
                    Some(h) => {
                        let (x, y) = last.edge_halfedges(input.edge(h));
                        let side = [Some(x), y]
                            .into_iter()
                            .flatten()
                            .find(|&k| last.tail(k) == v && last.head(k) == input.head(h))?;
                        self.triangles[side / 3][(side % 3 + 1) % 3]
                    }
                };
            }
        }
        Some(faces)
    }
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

/// Hyperbolic distance between two points of the Poincare disk:
/// `2 atanh(|z - w| / |1 - conj(w) z|)` ([`crate::mobius::poincare_distance`] on points).
pub fn poincare_distance(z: [f64; 2], w: [f64; 2]) -> f64 {
    crate::mobius::poincare_distance(complex(z), complex(w))
}

/// The matrix of `z -> conj(w)/|w| (z - p) / (1 - conj(p) z)`, `w = T_p(q)` the
/// [`disk_automorphism`]: takes `p` to 0 and `q` to the positive real axis.
fn frame(p: Complex64, q: Complex64) -> Mobius {
    let w = disk_automorphism(p, q);
    let r = (w / w.norm()).conj();
    Mobius {
        m: [r, -(r * p), -p.conj(), Complex64::ONE],
    }
    .normalized()
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale3(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}
fn normalize3(a: [f64; 3]) -> [f64; 3] {
    scale3(a, 1.0 / norm3(a))
}
