//! Homology bases by tree-cotree decomposition, cut graphs, and cutting a surface open to a
//! topological disk (Eppstein 2003, "Dynamic generators of topologically embedded graphs";
//! Erickson and Whittlesey 2005 for the shortest-path primal tree).
//!
//! Tree-cotree: a primal spanning tree `T` of the vertices (shortest paths by edge length from a
//! root), a dual spanning tree `C` of the faces through edges not in `T`, and the leftover edges,
//! in neither. Each leftover edge `e = (u, v)` closes a loop `e` + (path from `v` to `u` in `T`).
//! On a closed surface of genus `g` there are `2 g` leftover edges and their loops are a basis of
//! the first homology `H_1`. On a surface with `b > 0` boundary loops the dual tree gets one extra
//! node, the "outside", joined to each face across each of its boundary edges; then there are
//! `2 g + b - 1` leftover edges and their loops are a basis of `H_1` of the surface with boundary
//! (each boundary loop but one is homologous to a combination of them).
//!
//! Cut graph: the edges whose dual is not in a spanning tree of the faces (through interior
//! edges only), with dangling branches pruned. Cutting along it (boundary edges are already open)
//! leaves one topological disk: the faces glued along a tree.
//!
//! Edges are those of [`HalfedgeMesh`]; an edge is oriented along its first halfedge
//! (`edge_halfedge_array()[e][0]`), from that halfedge's tail to its head.

use koebe_mesh::connectivity::{Halfedge, HalfedgeMesh, NONE};
use koebe_mesh::geometry::{norm, sub};
use koebe_mesh::{MeshError, TriMesh};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

/// An edge traversed in a given direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SignedEdge {
    /// Index of the edge in the [`HalfedgeMesh`] numbering.
    pub edge: u32,
    /// `true` when traversed along the edge's orientation (its first halfedge), `false` against.
    pub forward: bool,
}

impl SignedEdge {
    /// `+1.0` for a forward traversal, `-1.0` for a backward one.
    pub fn sign(self) -> f64 {
        if self.forward {
            1.0
        } else {
            -1.0
        }
    }
}

/// A closed edge path: `vertices[k]` to `vertices[k + 1]` (cyclically) runs along `edges[k]`.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeLoop {
    /// The vertices in order; the loop returns from the last to the first.
    pub vertices: Vec<u32>,
    /// The signed edges, one per step, `edges.len() == vertices.len()`.
    pub edges: Vec<SignedEdge>,
}

impl EdgeLoop {
    /// The integral of a 1-form along the loop: `sum_k sign_k form[edge_k]`, where `form` holds
    /// one value per edge (#E) in the orientation of the edge. Returns `None` if an edge index is
    /// outside `form`.
    pub fn integrate(&self, form: &[f64]) -> Option<f64> {
        self.edges
            .iter()
            .map(|s| form.get(s.edge as usize).map(|&x| s.sign() * x))
            .sum()
    }
}

/// How an edge takes part in a tree-cotree decomposition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeRole {
    /// In the primal spanning tree of the vertices.
    Tree,
    /// In the dual spanning tree of the faces (crossed by it).
    Cotree,
    /// In neither: it closes one homology generator.
    Generator,
}

/// A tree-cotree decomposition and the homology basis it gives (Eppstein 2003).
#[derive(Clone, Debug, PartialEq)]
pub struct HomologyBasis {
    /// The generators: one closed loop per leftover edge, `2 g` on a closed surface of genus `g`,
    /// `2 g + b - 1` with `b > 0` boundary loops. Loop `k` runs along `generator_edges[k]` forward
    /// first.
    pub generators: Vec<EdgeLoop>,
    /// The leftover edge of each generator.
    pub generator_edges: Vec<u32>,
    /// Role of every edge, #E.
    pub edge_role: Vec<EdgeRole>,
    /// The root vertex of the primal tree.
    pub root_vertex: u32,
    /// Per vertex, the tree edge to its parent (`NONE` at the root and at vertices no face uses).
    pub vertex_parent_edge: Vec<u32>,
    /// Faces in the order the dual tree reached them (root first when it is a face).
    pub dual_order: Vec<u32>,
    /// Per face, the cotree edge to its parent in the dual tree: `NONE` only for the root face of
    /// a closed surface; with boundary the root is the outside node and every face has a parent.
    pub face_parent_edge: Vec<u32>,
}

/// Tree-cotree homology basis of `mesh` (see the module documentation); the primal tree holds
/// the shortest paths (by 3D edge length) from the first vertex of face 0.
///
/// Fails with the [`HalfedgeMesh::new`] errors for a non-manifold or inconsistently oriented
/// mesh, and with [`MeshError::Topology`] for a mesh with no face or with several components.
pub fn homology_basis(mesh: &TriMesh) -> Result<HomologyBasis, MeshError> {
    let he = HalfedgeMesh::new(mesh)?;
    homology_basis_of(mesh, &he)
}

/// [`homology_basis`] on already built connectivity `he` of `mesh`.
pub fn homology_basis_of(mesh: &TriMesh, he: &HalfedgeMesh) -> Result<HomologyBasis, MeshError> {
    if he.face_count() == 0 {
        return Err(MeshError::Topology(
            "a homology basis needs a mesh with at least one face".into(),
        ));
    }
    let lengths = edge_lengths(mesh, he);
    let root = he.triangles()[0][0];
    let (vertex_parent_edge, reached) = shortest_path_tree(he, &lengths, root as usize);
    if let Some(v) =
        (0..he.vertex_count()).find(|&v| he.vertex_halfedge(v).is_some() && !reached[v])
    {
        return Err(MeshError::Topology(format!(
            "a homology basis needs a connected mesh; vertex {v} is not connected to vertex {root}"
        )));
    }
    let ne = he.edge_count();
    let mut in_tree = vec![false; ne];
    for &e in vertex_parent_edge.iter().filter(|&&e| e != NONE) {
        in_tree[e as usize] = true;
    }
    // Dual BFS through edges not in the tree; with boundary the outside node is the root.
    let nf = he.face_count();
    let has_boundary = he.twins().contains(&NONE);
    let mut face_parent_edge = vec![NONE; nf];
    let mut seen = vec![false; nf];
    let mut in_cotree = vec![false; ne];
    let mut queue = VecDeque::new();
    let mut dual_order = Vec::with_capacity(nf);
    if has_boundary {
        for (h, &t) in he.twins().iter().enumerate() {
            let f = h / 3;
            let e = he.edge(Halfedge(h as u32)).index();
            if t == NONE && !in_tree[e] && !seen[f] {
                seen[f] = true;
                in_cotree[e] = true;
                face_parent_edge[f] = e as u32;
                queue.push_back(f);
                dual_order.push(f as u32);
            }
        }
    } else {
        seen[0] = true;
        queue.push_back(0);
        dual_order.push(0);
    }
    while let Some(f) = queue.pop_front() {
        for c in 0..3 {
            let h = he.face_halfedge(f, c);
            let Some(g) = he.twin(h) else { continue };
            let e = he.edge(h).index();
            let nb = g.face();
            if in_tree[e] || seen[nb] {
                continue;
            }
            seen[nb] = true;
            in_cotree[e] = true;
            face_parent_edge[nb] = e as u32;
            queue.push_back(nb);
            dual_order.push(nb as u32);
        }
    }
    if let Some(f) = seen.iter().position(|&s| !s) {
        return Err(MeshError::Topology(format!(
            "the dual tree of the homology basis does not reach face {f}: the mesh is not connected \
             through its edges"
        )));
    }
    let mut edge_role = vec![EdgeRole::Generator; ne];
    let mut generator_edges = Vec::new();
    for e in 0..ne {
        if in_tree[e] {
            edge_role[e] = EdgeRole::Tree;
        } else if in_cotree[e] {
            edge_role[e] = EdgeRole::Cotree;
        } else {
            generator_edges.push(e as u32);
        }
    }
    let depth = tree_depths(he, &vertex_parent_edge, root as usize);
    let generators = generator_edges
        .iter()
        .map(|&e| tree_loop(he, &vertex_parent_edge, &depth, e))
        .collect();
    Ok(HomologyBasis {
        generators,
        generator_edges,
        edge_role,
        root_vertex: root,
        vertex_parent_edge,
        dual_order: dual_order.into_iter().collect(),
        face_parent_edge,
    })
}

/// The cut graph of `mesh`: which edges to cut so that the surface becomes one topological disk
/// (a closed surface of genus `g` is cut along `2 g` loops through a common tree; a genus-0
/// surface with `b` boundary loops along paths joining them). Returned as a flag per edge (#E);
/// boundary edges are never flagged (they are already open).
///
/// The faces are joined by a spanning tree through interior edges, preferring edges off the
/// primal shortest-path tree of [`homology_basis_of`] so that on a closed surface the cut graph
/// is the tree-cotree cut graph (tree plus generator edges, pruned). Fails like
/// [`homology_basis_of`].
pub fn cut_graph(he: &HalfedgeMesh, basis: &HomologyBasis) -> Result<Vec<bool>, MeshError> {
    let ne = he.edge_count();
    let nf = he.face_count();
    let mut parent: Vec<u32> = (0..nf as u32).collect();
    let mut in_dual = vec![false; ne];
    let eh = he.edge_halfedge_array();
    for pass in 0..2 {
        for e in 0..ne {
            let [h0, h1] = eh[e];
            if h1 == NONE || in_dual[e] || (basis.edge_role[e] == EdgeRole::Tree) != (pass == 1) {
                continue;
            }
            let (a, b) = (
                union_find_root(&mut parent, h0 / 3),
                union_find_root(&mut parent, h1 / 3),
            );
            if a != b {
                parent[a.max(b) as usize] = a.min(b);
                in_dual[e] = true;
            }
        }
    }
    let root = union_find_root(&mut parent, 0);
    if let Some(f) = (0..nf as u32).find(|&f| union_find_root(&mut parent, f) != root) {
        return Err(MeshError::Topology(format!(
            "cut graph: face {f} is not connected to face 0 through interior edges"
        )));
    }
    // Candidate cut edges: interior edges off the dual tree. Prune dangling ones, counting
    // boundary edges in the degree (the disk's rim).
    let ev = he.edge_vertices();
    let mut cut: Vec<bool> = (0..ne).map(|e| eh[e][1] != NONE && !in_dual[e]).collect();
    let mut degree = vec![0u32; he.vertex_count()];
    let mut incident: Vec<Vec<u32>> = vec![Vec::new(); he.vertex_count()];
    for e in 0..ne {
        if cut[e] || eh[e][1] == NONE {
            for &v in &ev[e] {
                degree[v as usize] += 1;
                if cut[e] {
                    incident[v as usize].push(e as u32);
                }
            }
        }
    }
    let mut stack: Vec<usize> = (0..he.vertex_count()).filter(|&v| degree[v] == 1).collect();
    while let Some(v) = stack.pop() {
        if degree[v] != 1 {
            continue;
        }
        let Some(&e) = incident[v].iter().find(|&&e| cut[e as usize]) else {
            continue;
        };
        cut[e as usize] = false;
        for &w in &ev[e as usize] {
            degree[w as usize] -= 1;
            if degree[w as usize] == 1 {
                stack.push(w as usize);
            }
        }
    }
    Ok(cut)
}

/// The copies of each of `n` vertices in a layout whose vertex `c` copies vertex
/// `original_vertex[c]` (as [`CutMesh::original_vertex`]), in layout order. Fails with the
/// first `(c, v)` whose `v` is not below `n`.
pub fn copies_of(original_vertex: &[u32], n: usize) -> Result<Vec<Vec<u32>>, (usize, u32)> {
    let mut copies: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (c, &v) in original_vertex.iter().enumerate() {
        copies.get_mut(v as usize).ok_or((c, v))?.push(c as u32);
    }
    Ok(copies)
}

/// A surface cut open along a set of edges: the vertices on the cut are duplicated, one copy per
/// side, and the faces keep their indices and corner order.
#[derive(Clone, Debug, PartialEq)]
pub struct CutMesh {
    /// The cut mesh: vertices `0..#V` are the original vertices (one copy of each), the extra
    /// copies of cut vertices follow; face `f` is face `f` of the original mesh.
    pub mesh: TriMesh,
    /// For each vertex of the cut mesh, the original vertex it is a copy of.
    pub original_vertex: Vec<u32>,
    /// Per original edge (#E), whether it was cut.
    pub is_cut_edge: Vec<bool>,
}

/// Cuts `mesh` open to a topological disk along its [`cut_graph`] (for a mesh that already is a
/// disk nothing is cut). Returns the cut mesh, its connectivity source `he` and the homology
/// basis that was used, so later steps (1-forms, integration) share them.
///
/// Fails like [`homology_basis`].
pub fn cut_to_disk(mesh: &TriMesh) -> Result<(CutMesh, HalfedgeMesh, HomologyBasis), MeshError> {
    let he = HalfedgeMesh::new(mesh)?;
    let basis = homology_basis_of(mesh, &he)?;
    let cut = cut_graph(&he, &basis)?;
    let cut_mesh = cut_along(mesh, &he, &cut)?;
    Ok((cut_mesh, he, basis))
}

/// Cuts `mesh` (with connectivity `he`) along the edges flagged in `is_cut_edge` (#E): the
/// corners of a vertex stay together across every uncut interior edge, and each class of corners
/// becomes one vertex of the cut mesh. The first class of each vertex (in corner order) keeps
/// the vertex's index.
///
/// Fails with [`MeshError::CountMismatch`] if `is_cut_edge` does not have one flag per edge.
pub fn cut_along(
    mesh: &TriMesh,
    he: &HalfedgeMesh,
    is_cut_edge: &[bool],
) -> Result<CutMesh, MeshError> {
    if is_cut_edge.len() != he.edge_count() {
        return Err(MeshError::CountMismatch {
            what: "edge cut flags",
            expected: he.edge_count(),
            found: is_cut_edge.len(),
        });
    }
    let nh = he.halfedge_count();
    let mut parent: Vec<u32> = (0..nh as u32).collect();
    // Corner index 3 f + k is the corner at vertex triangles[f][k].
    for h in 0..nh {
        let h = Halfedge(h as u32);
        let Some(g) = he.twin(h) else { continue };
        if h > g || is_cut_edge[he.edge(h).index()] {
            continue;
        }
        let (f, c) = (h.face() as u32, h.corner() as u32);
        let (fg, cg) = (g.face() as u32, g.corner() as u32);
        // h runs from corner c+1 to corner c+2 of f; g runs the other way in its face.
        for (a, b) in [
            (3 * f + (c + 1) % 3, 3 * fg + (cg + 2) % 3),
            (3 * f + (c + 2) % 3, 3 * fg + (cg + 1) % 3),
        ] {
            let (ra, rb) = (
                union_find_root(&mut parent, a),
                union_find_root(&mut parent, b),
            );
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    let nv = mesh.vertex_count();
    let mut class_vertex = vec![NONE; nh];
    let mut used = vec![false; nv];
    let mut positions = mesh.positions().to_vec();
    let mut original_vertex: Vec<u32> = (0..nv as u32).collect();
    let mut triangles = mesh.triangles().to_vec();
    for corner in 0..nh {
        let r = union_find_root(&mut parent, corner as u32) as usize;
        let v = mesh.triangles()[corner / 3][corner % 3];
        if class_vertex[r] == NONE {
            class_vertex[r] = if used[v as usize] {
                positions.push(mesh.position(v as usize));
                original_vertex.push(v);
                (positions.len() - 1) as u32
            } else {
                used[v as usize] = true;
                v
            };
        }
        triangles[corner / 3][corner % 3] = class_vertex[r];
    }
    Ok(CutMesh {
        mesh: TriMesh::new(positions, triangles)?,
        original_vertex,
        is_cut_edge: is_cut_edge.to_vec(),
    })
}

/// The shortest edge path (by 3D length) from any vertex of `from` to any vertex of `to`, as
/// cut flags per edge (#E): cutting a genus-0 surface with two boundary loops along the path from
/// one loop to the other leaves a topological disk (the "seam" of a tube). The path leaves
/// `from` at its last vertex there and stops at the first vertex of `to`, so every edge on it is
/// an interior edge.
///
/// Fails with [`MeshError::Topology`] if `to` cannot be reached from `from` or a vertex index is
/// out of range.
pub fn shortest_seam(
    mesh: &TriMesh,
    he: &HalfedgeMesh,
    from: &[u32],
    to: &[u32],
) -> Result<Vec<bool>, MeshError> {
    let nv = he.vertex_count();
    if let Some(&v) = from.iter().chain(to).find(|&&v| v as usize >= nv) {
        return Err(MeshError::Topology(format!(
            "seam endpoint vertex {v} does not exist ({nv} vertices)"
        )));
    }
    let lengths = edge_lengths(mesh, he);
    let ev = he.edge_vertices();
    let mut target = vec![false; nv];
    for &v in to {
        target[v as usize] = true;
    }
    let tree = dijkstra(he, &lengths, from, |v| target[v]);
    let parent = tree.parent;
    let reached = tree.stopped_at;
    let Some(mut v) = reached else {
        return Err(MeshError::Topology(
            "no edge path joins the two vertex sets of the seam".into(),
        ));
    };
    let mut cut = vec![false; he.edge_count()];
    while parent[v] != NONE {
        let e = parent[v];
        cut[e as usize] = true;
        v = other_end(ev, e, v);
    }
    Ok(cut)
}

/// 3D length of every edge, #E.
pub fn edge_lengths(mesh: &TriMesh, he: &HalfedgeMesh) -> Vec<f64> {
    he.edge_vertices()
        .iter()
        .map(|&[a, b]| norm(sub(mesh.position(a as usize), mesh.position(b as usize))))
        .collect()
}

/// Whether halfedge `h` runs along the orientation of its edge (is the edge's first halfedge).
pub fn is_forward(he: &HalfedgeMesh, h: Halfedge) -> bool {
    he.edge_halfedge_array()[he.edge(h).index()][0] == h.0
}

/// Dijkstra from `root` over the edges; returns the parent edge of each vertex and which were
/// reached. Ties break by vertex index, so the tree is deterministic.
fn shortest_path_tree(he: &HalfedgeMesh, lengths: &[f64], root: usize) -> (Vec<u32>, Vec<bool>) {
    let tree = dijkstra(he, lengths, &[root as u32], |_| false);
    (tree.parent, tree.done)
}

/// What [`dijkstra`] found.
struct PathTree {
    /// The edge to each vertex's parent, `NONE` at the sources and where not reached.
    parent: Vec<u32>,
    /// Whether each vertex was settled.
    done: Vec<bool>,
    /// The first settled vertex for which `stop` held.
    stopped_at: Option<usize>,
}

/// Dijkstra over the edges with `lengths` from all of `sources` at once, until every vertex is
/// settled or `stop` holds at a settled vertex. A non-finite length counts as `f64::MAX`, which
/// makes the edge unusable rather than poisoning the tree; ties break by vertex index, so the
/// tree is deterministic.
fn dijkstra(
    he: &HalfedgeMesh,
    lengths: &[f64],
    sources: &[u32],
    stop: impl Fn(usize) -> bool,
) -> PathTree {
    let nv = he.vertex_count();
    let adjacency = vertex_edges(he);
    let ev = he.edge_vertices();
    let mut dist = vec![f64::INFINITY; nv];
    let mut parent = vec![NONE; nv];
    let mut done = vec![false; nv];
    let mut heap = BinaryHeap::new();
    for &v in sources {
        dist[v as usize] = 0.0;
        heap.push(DijkstraEntry(0.0, v));
    }
    let mut stopped_at = None;
    while let Some(DijkstraEntry(d, v)) = heap.pop() {
        let v = v as usize;
        if done[v] {
            continue;
        }
        done[v] = true;
        if stop(v) {
            stopped_at = Some(v);
            break;
        }
        for &e in &adjacency[v] {
            let w = other_end(ev, e, v);
            let l = lengths[e as usize];
            let nd = d + if l.is_finite() { l } else { f64::MAX };
            if !done[w] && nd < dist[w] {
                dist[w] = nd;
                parent[w] = e;
                heap.push(DijkstraEntry(nd, w as u32));
            }
        }
    }
    PathTree {
        parent,
        done,
        stopped_at,
    }
}

/// Edges at each vertex, in edge order.
fn vertex_edges(he: &HalfedgeMesh) -> Vec<Vec<u32>> {
    let mut adjacency = vec![Vec::new(); he.vertex_count()];
    for (e, &[a, b]) in he.edge_vertices().iter().enumerate() {
        adjacency[a as usize].push(e as u32);
        adjacency[b as usize].push(e as u32);
    }
    adjacency
}

/// Depth of every vertex in the primal tree (`u32::MAX` where unreached).
fn tree_depths(he: &HalfedgeMesh, parent_edge: &[u32], root: usize) -> Vec<u32> {
    let nv = he.vertex_count();
    let ev = he.edge_vertices();
    let mut depth = vec![u32::MAX; nv];
    depth[root] = 0;
    for v in 0..nv {
        // Walk up to a vertex of known depth, then fill the path.
        let mut path = Vec::new();
        let mut w = v;
        while depth[w] == u32::MAX && parent_edge[w] != NONE {
            path.push(w);
            w = other_end(ev, parent_edge[w], w);
        }
        if depth[w] == u32::MAX {
            continue;
        }
        let mut d = depth[w];
        for &p in path.iter().rev() {
            d += 1;
            depth[p] = d;
        }
    }
    depth
}

fn other_end(ev: &[[u32; 2]], e: u32, v: usize) -> usize {
    let [a, b] = ev[e as usize];
    if a as usize == v {
        b as usize
    } else {
        a as usize
    }
}

/// The loop closed by edge `e`: along `e` from its tail `u` to its head `v`, then through the
/// tree from `v` back to `u`.
fn tree_loop(he: &HalfedgeMesh, parent_edge: &[u32], depth: &[u32], e: u32) -> EdgeLoop {
    let ev = he.edge_vertices();
    let first = Halfedge(he.edge_halfedge_array()[e as usize][0]);
    let (u, v) = (he.vertex(first) as usize, he.head(first) as usize);
    let step = |w: usize| -> (usize, SignedEdge) {
        let pe = parent_edge[w];
        let up = other_end(ev, pe, w);
        let h = Halfedge(he.edge_halfedge_array()[pe as usize][0]);
        (
            up,
            SignedEdge {
                edge: pe,
                forward: he.vertex(h) as usize == w,
            },
        )
    };
    // Climb from v (forward steps) and from u (to be reversed) until they meet.
    let (mut a, mut b) = (v, u);
    let mut from_v: Vec<(usize, SignedEdge)> = Vec::new();
    let mut from_u: Vec<(usize, SignedEdge)> = Vec::new();
    while a != b {
        if depth[a] >= depth[b] {
            let (up, s) = step(a);
            from_v.push((a, s));
            a = up;
        } else {
            let (up, s) = step(b);
            from_u.push((b, s));
            b = up;
        }
    }
    // u, v = a_0, ..., a_{k-1}, lca, b_{m-1}, ..., b_1 (and back to u = b_0).
    let mut vertices = vec![u as u32];
    let mut edges = vec![SignedEdge {
        edge: e,
        forward: true,
    }];
    for &(w, s) in &from_v {
        vertices.push(w as u32);
        edges.push(s);
    }
    if !from_u.is_empty() {
        vertices.push(a as u32);
        vertices.extend(from_u.iter().skip(1).rev().map(|&(w, _)| w as u32));
    }
    edges.extend(from_u.iter().rev().map(|&(_, s)| SignedEdge {
        edge: s.edge,
        forward: !s.forward,
    }));
    EdgeLoop { vertices, edges }
}

/// Root of `x` in the union-find forest `parent` (a root is its own parent), halving the path on
/// the way. Used for spanning trees and cuts here and by the maps that build their own cut graphs.
pub fn union_find_root(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

/// Entry of a Dijkstra heap (`std::collections::BinaryHeap` is a max-heap): the smaller distance
/// `.0` pops first, ties broken by the smaller index `.1` (a vertex or a face), so shortest-path
/// trees do not depend on insertion order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DijkstraEntry(pub f64, pub u32);

impl Eq for DijkstraEntry {}

impl PartialOrd for DijkstraEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for DijkstraEntry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .0
            .total_cmp(&self.0)
            .then_with(|| other.1.cmp(&self.1))
    }
}

#[cfg(test)]
mod copies_tests {
    use super::copies_of;

    #[test]
    fn copies_are_grouped_by_vertex_in_layout_order() {
        // Layout vertices 0..5 copying vertices 0, 1, 2, 1, 0.
        let copies = copies_of(&[0, 1, 2, 1, 0], 3).unwrap();
        assert_eq!(copies, vec![vec![0, 4], vec![1, 3], vec![2]]);
        assert_eq!(copies_of(&[0, 3, 1], 3), Err((1, 3)));
    }
}
