//! Halfedge connectivity of a manifold, consistently oriented triangle mesh, possibly with boundary.
//!
//! Halfedges are the face sides, numbered `h = 3 f + c` for the side of face `f` opposite corner
//! `c` (from corner `c + 1` to corner `c + 2`), so per-corner arrays such as the edge lengths of
//! [`crate::geometry::face_edge_lengths`] are also per-halfedge arrays. A side on the boundary has
//! no twin; there are no face-less boundary halfedges. Construction is a counting sort of the
//! halfedges by tail vertex followed by a twin search in each vertex's own faces (both in
//! parallel over ranges of vertices, see `topology::pairing`), with no hashing; the result does
//! not depend on the number of threads. The edge numbering (and every per-edge array) is built on
//! first use, so a caller that only walks halfedges never pays for it.

use crate::error::MeshError;
use crate::topology::pairing::{pair, Failure};
use crate::topology::{check_face_count, check_indices};
use crate::trimesh::TriMesh;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::OnceLock;

/// The "no element" value in the plain `u32` arrays of [`HalfedgeMesh`] (a boundary side's twin,
/// a boundary edge's second halfedge, an isolated vertex's halfedge).
pub const NONE: u32 = u32::MAX;

/// A halfedge handle: the side of face `index() / 3` opposite corner `index() % 3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Halfedge(pub u32);

/// An undirected edge handle, numbering each edge of a [`HalfedgeMesh`] once.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Edge(pub u32);

impl Halfedge {
    /// The index into per-halfedge (per-corner, `3 #F`) arrays.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The face this halfedge belongs to.
    #[inline]
    pub fn face(self) -> usize {
        (self.0 / 3) as usize
    }

    /// The corner of its face that this halfedge is opposite to (0, 1 or 2).
    #[inline]
    pub fn corner(self) -> usize {
        (self.0 % 3) as usize
    }

    /// The next halfedge in the same face (counter-clockwise).
    #[inline]
    pub fn next(self) -> Halfedge {
        let c = self.0 % 3;
        Halfedge(self.0 - c + (c + 1) % 3)
    }

    /// The previous halfedge in the same face.
    #[inline]
    pub fn prev(self) -> Halfedge {
        let c = self.0 % 3;
        Halfedge(self.0 - c + (c + 2) % 3)
    }
}

impl Edge {
    /// The index into per-edge (#E) arrays.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Halfedge connectivity: twins, edges and a starting halfedge per vertex, over a copy of the
/// triangles. Built only for manifold, consistently oriented meshes (see [`HalfedgeMesh::new`]).
///
/// Two values are equal when their triangles, twins and starting halfedges are; the per-edge
/// arrays follow from those and are built on first use.
#[derive(Clone, Debug, Default)]
pub struct HalfedgeMesh {
    triangles: Vec<[u32; 3]>,
    twins: Vec<u32>,
    vertex_halfedges: Vec<u32>,
    edge_count: usize,
    /// Connected components of the faces, counted while pairing.
    components: usize,
    edges: OnceLock<Edges>,
    edge_vertices: OnceLock<Vec<[u32; 2]>>,
}

/// The edge numbering: the edge of every face side and the sides of every edge.
#[derive(Clone, Debug, Default)]
struct Edges {
    face_edges: Vec<[u32; 3]>,
    edge_halfedges: Vec<[u32; 2]>,
}

impl PartialEq for HalfedgeMesh {
    fn eq(&self, other: &Self) -> bool {
        self.triangles == other.triangles
            && self.twins == other.twins
            && self.vertex_halfedges == other.vertex_halfedges
    }
}

impl HalfedgeMesh {
    /// Builds the connectivity of `mesh`.
    ///
    /// Fails with [`MeshError::RepeatedVertex`] for a face naming a vertex twice,
    /// [`MeshError::NonManifoldEdge`] for an edge with more than two faces,
    /// [`MeshError::InconsistentOrientation`] for two faces traversing an edge the same way,
    /// [`MeshError::NonManifoldVertex`] for a vertex whose faces form several fans (the lowest
    /// offending element is named), and [`MeshError::TooManyFaces`]. Unreferenced vertices are
    /// allowed (they have no halfedge).
    pub fn new(mesh: &TriMesh) -> Result<Self, MeshError> {
        Self::from_triangles(mesh.vertex_count(), mesh.triangles())
    }

    /// Builds the connectivity of `triangles` (#F by 3) on `vertex_count` vertices; fails as
    /// [`HalfedgeMesh::new`] does, and with [`MeshError::IndexOutOfRange`] for a bad index.
    pub fn from_triangles(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Self, MeshError> {
        check_face_count(triangles.len())?;
        let pairing = match pair(vertex_count, triangles) {
            Ok(p) => p,
            Err(failure) => return Err(pairing_error(vertex_count, triangles, failure)),
        };
        // The pairing's scratch space, already paged in, takes the copy of the triangles.
        let mut copy = pairing.spare;
        copy.par_chunks_mut(1 << 14)
            .zip(triangles.par_chunks(1 << 14))
            .for_each(|(to, from)| to.copy_from_slice(from));
        Ok(Self {
            triangles: copy,
            // Every edge has two sides but a boundary edge, which has one.
            edge_count: (pairing.twins.len() + pairing.boundary_halfedges) / 2,
            components: pairing.components,
            twins: pairing.twins,
            vertex_halfedges: pairing.vertex_halfedges,
            edges: OnceLock::new(),
            edge_vertices: OnceLock::new(),
        })
    }

    /// The edge numbering, built on first use.
    fn numbering(&self) -> &Edges {
        self.edges
            .get_or_init(|| number_edges(&self.twins, self.edge_count))
    }

    /// Number of vertices, #V.
    pub fn vertex_count(&self) -> usize {
        self.vertex_halfedges.len()
    }

    /// Number of faces, #F.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }

    /// Number of halfedges (face sides), `3 #F`.
    pub fn halfedge_count(&self) -> usize {
        self.twins.len()
    }

    /// Number of connected components of the faces (faces joined across edges; unreferenced
    /// vertices are not counted).
    pub fn component_count(&self) -> usize {
        self.components
    }

    /// Number of undirected edges, #E.
    pub fn edge_count(&self) -> usize {
        self.edge_count
    }

    /// The triangles this connectivity was built on, #F by 3.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Every halfedge, in index order.
    pub fn halfedges(&self) -> impl ExactSizeIterator<Item = Halfedge> + '_ {
        (0..self.twins.len() as u32).map(Halfedge)
    }

    /// Every edge, in index order.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = Edge> + '_ {
        (0..self.edge_count as u32).map(Edge)
    }

    /// The halfedge of face `f` opposite its corner `c` (`f < #F`, `c < 3`).
    #[inline]
    pub fn face_halfedge(&self, f: usize, c: usize) -> Halfedge {
        Halfedge((3 * f + c) as u32)
    }

    /// The next halfedge in the same face.
    #[inline]
    pub fn next(&self, h: Halfedge) -> Halfedge {
        h.next()
    }

    /// The previous halfedge in the same face.
    #[inline]
    pub fn prev(&self, h: Halfedge) -> Halfedge {
        h.prev()
    }

    /// The opposite side of the same edge, or `None` on the boundary.
    #[inline]
    pub fn twin(&self, h: Halfedge) -> Option<Halfedge> {
        let g = self.twins[h.index()];
        (g != NONE).then_some(Halfedge(g))
    }

    /// The vertex halfedge `h` leaves (its tail).
    #[inline]
    pub fn vertex(&self, h: Halfedge) -> u32 {
        self.triangles[h.face()][(h.corner() + 1) % 3]
    }

    /// The vertex halfedge `h` points to (its head).
    #[inline]
    pub fn head(&self, h: Halfedge) -> u32 {
        self.triangles[h.face()][(h.corner() + 2) % 3]
    }

    /// The face of halfedge `h`.
    #[inline]
    pub fn face(&self, h: Halfedge) -> usize {
        h.face()
    }

    /// The edge halfedge `h` lies on.
    #[inline]
    pub fn edge(&self, h: Halfedge) -> Edge {
        Edge(self.numbering().face_edges[h.face()][h.corner()])
    }

    /// The halfedges of edge `e`: the lower-numbered one, and its twin unless `e` is a boundary edge.
    #[inline]
    pub fn edge_halfedges(&self, e: Edge) -> (Halfedge, Option<Halfedge>) {
        let [a, b] = self.numbering().edge_halfedges[e.index()];
        (Halfedge(a), (b != NONE).then_some(Halfedge(b)))
    }

    /// Whether halfedge `h` has no twin (the surface is on its left and nothing on its right).
    #[inline]
    pub fn is_boundary_halfedge(&self, h: Halfedge) -> bool {
        self.twins[h.index()] == NONE
    }

    /// Whether edge `e` has a single face.
    #[inline]
    pub fn is_boundary_edge(&self, e: Edge) -> bool {
        self.numbering().edge_halfedges[e.index()][1] == NONE
    }

    /// One halfedge leaving vertex `v`: the boundary side leaving `v` if `v` is on the boundary
    /// (so that [`HalfedgeMesh::outgoing`] sweeps the whole fan), `None` for an unreferenced vertex.
    #[inline]
    pub fn vertex_halfedge(&self, v: usize) -> Option<Halfedge> {
        let h = self.vertex_halfedges[v];
        (h != NONE).then_some(Halfedge(h))
    }

    /// Whether vertex `v` lies on the boundary.
    #[inline]
    pub fn is_boundary_vertex(&self, v: usize) -> bool {
        let h = self.vertex_halfedges[v];
        h != NONE && self.twins[h as usize] == NONE
    }

    /// Per vertex, #V: whether it lies on the boundary.
    pub fn boundary_vertex_flags(&self) -> Vec<bool> {
        (0..self.vertex_count())
            .map(|v| self.is_boundary_vertex(v))
            .collect()
    }

    /// The halfedges leaving `v`, counter-clockwise around `v` (seen from outside), starting at
    /// [`HalfedgeMesh::vertex_halfedge`]; each step goes to `twin(prev(h))`. On the boundary the
    /// sweep runs from the boundary side leaving `v` to the last face before the boundary again.
    pub fn outgoing(&self, v: usize) -> Outgoing<'_> {
        let start = self.vertex_halfedges[v];
        Outgoing {
            mesh: self,
            start,
            current: start,
        }
    }

    /// The neighbours of `v` in counter-clockwise order: the heads of [`HalfedgeMesh::outgoing`],
    /// and for a boundary vertex also the last neighbour across the final face (so a boundary
    /// vertex of `k` faces has `k + 1` neighbours, the first and last on the boundary).
    pub fn vertex_neighbors(&self, v: usize) -> Vec<u32> {
        let mut out: Vec<u32> = self.outgoing(v).map(|h| self.head(h)).collect();
        if self.is_boundary_vertex(v) {
            if let Some(last) = self.outgoing(v).last() {
                out.push(self.vertex(last.prev()));
            }
        }
        out
    }

    /// The faces around `v`, counter-clockwise, starting with the face of `vertex_halfedge(v)`.
    pub fn vertex_faces(&self, v: usize) -> impl Iterator<Item = usize> + '_ {
        self.outgoing(v).map(|h| h.face())
    }

    /// Boundary loops as halfedge sequences, each oriented with the surface on its left; loops
    /// are listed in the order of their lowest halfedge, each starting there.
    pub fn boundary_loops(&self) -> Vec<Vec<Halfedge>> {
        // A boundary side is the only one leaving its tail, so marking tails marks sides.
        let mut seen = vec![false; self.vertex_count()];
        let mut loops = Vec::new();
        for (h, &g) in self.twins.iter().enumerate() {
            if g != NONE || seen[self.vertex(Halfedge(h as u32)) as usize] {
                continue;
            }
            let mut lp = Vec::new();
            let mut cur = h as u32;
            while !seen[self.vertex(Halfedge(cur)) as usize] {
                seen[self.vertex(Halfedge(cur)) as usize] = true;
                lp.push(Halfedge(cur));
                cur = self.vertex_halfedges[self.head(Halfedge(cur)) as usize];
            }
            loops.push(lp);
        }
        loops
    }

    /// Twin of every halfedge, `3 #F` (`NONE` on the boundary).
    pub fn twins(&self) -> &[u32] {
        &self.twins
    }

    /// Per face, the edge opposite each corner, #F by 3 (built on first use).
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.numbering().face_edges
    }

    /// Endpoints of every edge, #E by 2: tail and head of its lower halfedge (built on first use).
    pub fn edge_vertices(&self) -> &[[u32; 2]] {
        self.edge_vertices.get_or_init(|| {
            self.numbering()
                .edge_halfedges
                .par_iter()
                .with_min_len(1 << 12)
                .map(|&[h, _]| [self.vertex(Halfedge(h)), self.head(Halfedge(h))])
                .collect()
        })
    }

    /// The two halfedges of every edge, #E by 2 (second `NONE` on the boundary; built on first
    /// use).
    pub fn edge_halfedge_array(&self) -> &[[u32; 2]] {
        &self.numbering().edge_halfedges
    }

    /// Starting halfedge of every vertex, #V (`NONE` for an unreferenced vertex).
    pub fn vertex_halfedge_array(&self) -> &[u32] {
        &self.vertex_halfedges
    }
}

/// Iterator over the halfedges leaving a vertex, see [`HalfedgeMesh::outgoing`].
#[derive(Clone, Debug)]
pub struct Outgoing<'a> {
    mesh: &'a HalfedgeMesh,
    start: u32,
    current: u32,
}

impl Iterator for Outgoing<'_> {
    type Item = Halfedge;

    fn next(&mut self) -> Option<Halfedge> {
        if self.current == NONE {
            return None;
        }
        let h = Halfedge(self.current);
        let g = self.mesh.twins[h.prev().index()];
        self.current = if g == NONE || g == self.start {
            NONE
        } else {
            g
        };
        Some(h)
    }
}

/// Numbers each edge once, in the order of its lower halfedge: returns the edge of every face
/// side (#F by 3) and the halfedges of every edge (`edge_count` of them). In parallel over
/// fixed-size blocks of faces, each writing its own stretch of the edge array, so the numbering
/// does not depend on the thread count.
fn number_edges(twins: &[u32], edge_count: usize) -> Edges {
    const BLOCK: usize = 3 << 14; // halfedges per block, whole faces
    let is_first = |h: usize| {
        let g = twins[h];
        g == NONE || (h as u32) < g
    };
    let blocks = twins.len().div_ceil(BLOCK);
    let range = |b: usize| b * BLOCK..((b + 1) * BLOCK).min(twins.len());
    let counts: Vec<usize> = (0..blocks)
        .into_par_iter()
        .map(|b| range(b).filter(|&h| is_first(h)).count())
        .collect();
    // Zeroed allocations come as untouched pages: each block touches only its own stretch.
    let mut edge_halfedges = vec![[0u32; 2]; edge_count];
    let mut pieces = Vec::with_capacity(blocks);
    let mut rest: &mut [[u32; 2]] = &mut edge_halfedges;
    let mut first_id = 0u32;
    for (b, &n) in counts.iter().enumerate() {
        let here = n.min(rest.len());
        let (piece, tail) = std::mem::take(&mut rest).split_at_mut(here);
        pieces.push((b, first_id, piece));
        rest = tail;
        first_id += n as u32;
    }
    // Each edge's id is written by the block of its first halfedge, to both of its sides.
    let ids: Vec<[AtomicU32; 3]> = (0..twins.len() / 3)
        .into_par_iter()
        .with_min_len(1 << 12)
        .map(|_| [0, 0, 0].map(AtomicU32::new))
        .collect();
    let store = |h: usize, id: u32| ids[h / 3][h % 3].store(id, Ordering::Relaxed);
    pieces.into_par_iter().for_each(|(b, mut id, halfedges)| {
        let mut out = halfedges.iter_mut();
        for h in range(b) {
            let g = twins[h];
            if g != NONE && (g as usize) < h {
                continue; // numbered with its twin
            }
            store(h, id);
            if g != NONE {
                store(g as usize, id);
            }
            id += 1;
            if let Some(slot) = out.next() {
                *slot = [h as u32, g];
            }
        }
    });
    // In-place: a sequential map between types of one layout reuses the allocation.
    let face_edges = ids
        .into_iter()
        .map(|c| c.map(AtomicU32::into_inner))
        .collect();
    Edges {
        face_edges,
        edge_halfedges,
    }
}

/// The error for a failed pairing, naming the lowest face or vertex at fault.
fn pairing_error(vertex_count: usize, triangles: &[[u32; 3]], failure: Failure) -> MeshError {
    match failure {
        Failure::IndexOutOfRange(face) => check_indices(vertex_count, &triangles[face..=face])
            .err()
            .map(|e| match e {
                MeshError::IndexOutOfRange { vertex, .. } => MeshError::IndexOutOfRange {
                    face,
                    vertex,
                    vertex_count,
                },
                other => other,
            })
            .unwrap_or(MeshError::IndexOutOfRange {
                face,
                vertex: vertex_count,
                vertex_count,
            }),
        Failure::RepeatedVertex(face) => {
            let t = triangles[face];
            let vertex = if t[0] == t[1] || t[0] == t[2] {
                t[0]
            } else {
                t[1]
            };
            MeshError::RepeatedVertex {
                face,
                vertex: vertex as usize,
            }
        }
        Failure::Vertex(v) => vertex_fault(triangles, v),
    }
}

/// The error for vertex `v`, where the pairing of sides failed: an edge at `v` with more than two
/// sides, two faces running an edge the same way, or several fans. Only on failure, so it simply
/// scans the faces for the star of `v` (`[head, third, h]` in ascending `h`).
fn vertex_fault(triangles: &[[u32; 3]], v: usize) -> MeshError {
    let star: Vec<[u32; 3]> = triangles
        .iter()
        .enumerate()
        .flat_map(|(f, t)| (0..3).map(move |c| (f, c, *t)))
        .filter(|&(_, c, t)| t[(c + 1) % 3] as usize == v)
        .map(|(f, c, t)| [t[(c + 2) % 3], t[c], (3 * f + c) as u32])
        .collect();
    let star = &star[..];
    let mut neighbours: Vec<u32> = star.iter().flat_map(|e| [e[0], e[1]]).collect();
    neighbours.sort_unstable();
    neighbours.dedup();
    for &x in &neighbours {
        let leaving: Vec<u32> = star
            .iter()
            .filter(|e| e[0] == x)
            .map(|e| e[2] / 3)
            .collect();
        let arriving: Vec<u32> = star
            .iter()
            .filter(|e| e[1] == x)
            .map(|e| e[2] / 3)
            .collect();
        if leaving.len() + arriving.len() > 2 {
            return MeshError::NonManifoldEdge {
                a: v.min(x as usize),
                b: v.max(x as usize),
                faces: leaving.len() + arriving.len(),
            };
        }
        let (same, a, b) = if leaving.len() == 2 {
            (&leaving, v, x as usize)
        } else {
            (&arriving, x as usize, v)
        };
        if same.len() == 2 {
            return MeshError::InconsistentOrientation {
                f0: same[0] as usize,
                f1: same[1] as usize,
                a,
                b,
            };
        }
    }
    let (mut nodes, mut parent) = (Vec::new(), Vec::new());
    MeshError::NonManifoldVertex {
        vertex: v,
        fans: crate::topology::fan_count(v as u32, star, &mut nodes, &mut parent) as usize,
    }
}
