//! A tree-cotree cut for a compact fundamental polygon in the uniformizing metric.
//!
//! The side pairings of the non-tree cut edges are the deck transformations of the dual loops
//! "dual tree path from the root face, across the edge, back through the dual tree" (see
//! [`super::fuchsian`]). Their translation lengths, and the size of the entries of their SU(1, 1)
//! matrices (`|a| = cosh(d / 2)` for an isometry moving the origin by `d`), grow with those dual
//! loops, and products of the generators lose digits in proportion. So the cut is chosen in the
//! final hyperbolic metric, as Erickson and Whittlesey 2005 ("Greedy optimal homotopy and
//! homology generators") do for primal loops, here on the dual graph:
//!
//! 1. the dual tree `C`: shortest paths between face centres from a root face in the middle of
//!    the dual graph (dual edge weight: the mean of the two faces' perimeters over 3);
//! 2. the primal tree `T`: a maximum spanning tree of the vertices through the edges off `C`,
//!    weighted by the length of the dual loop each edge closes;
//! 3. the `2 g` edges in neither are the generators: the greedy shortest system of dual loops
//!    through the root face.
//!
//! The cut graph is `T` plus the generator edges with dangling tree branches pruned
//! (`koebe_discrete::homology::cut_graph` with `C` as its dual tree), cut open by
//! `koebe_discrete::homology::cut_along`. The shortest-path tree of `cut_to_disk` (3D lengths
//! from the first vertex) gives valid but longer polygons: on the genus-4 double of the bundled
//! eight its relation product is off by 5e-6, against 1e-9 here.

use super::polygon::middle_face;
use crate::error::ConformalError;
use koebe_discrete::homology::{
    cut_along, cut_graph, union_find_root, CutMesh, DijkstraEntry, EdgeRole, HomologyBasis,
};
use koebe_mesh::connectivity::{HalfedgeMesh, NONE};
use koebe_mesh::TriMesh;
use std::collections::BinaryHeap;

/// A cut to a disk with the roles of the tree-cotree decomposition behind it.
pub(crate) struct GreedyCut {
    pub cut: CutMesh,
    /// Tree (`T`), Cotree (`C`) or Generator, per edge.
    pub roles: Vec<EdgeRole>,
    /// The root of the dual tree.
    pub root_face: usize,
}

/// The cut of the module documentation for the closed `mesh` with connectivity `he` and
/// hyperbolic edge lengths `lengths` (#E).
pub(crate) fn greedy_cut(
    mesh: &TriMesh,
    he: &HalfedgeMesh,
    lengths: &[f64],
) -> Result<GreedyCut, ConformalError> {
    let nf = he.face_count();
    let ne = he.edge_count();
    let eh = he.edge_halfedge_array();
    let fe = he.face_edges();
    let perimeter: Vec<f64> = fe
        .iter()
        .map(|e| e.iter().map(|&k| lengths[k as usize]).sum())
        .collect();
    let neighbours = |f: usize| {
        (0..3).filter_map(move |k| {
            let h = he.face_halfedge(f, k);
            he.twin(h).map(|g| (h, g))
        })
    };
    let root_face = middle_face(nf, &neighbours);
    let weight = |e: usize| {
        let [h0, h1] = eh[e];
        (perimeter[h0 as usize / 3] + perimeter[h1 as usize / 3]) / 6.0
    };
    // 1. Dijkstra over the faces.
    let mut dist = vec![f64::INFINITY; nf];
    let mut parent_edge = vec![NONE; nf];
    let mut done = vec![false; nf];
    let mut heap = BinaryHeap::from([DijkstraEntry(0.0, root_face as u32)]);
    dist[root_face] = 0.0;
    while let Some(DijkstraEntry(d, f)) = heap.pop() {
        let f = f as usize;
        if done[f] {
            continue;
        }
        done[f] = true;
        for (h, g) in neighbours(f) {
            let f2 = g.face();
            let e = he.edge(h).index();
            let nd = d + weight(e);
            if !done[f2] && nd < dist[f2] {
                dist[f2] = nd;
                parent_edge[f2] = e as u32;
                heap.push(DijkstraEntry(nd, f2 as u32));
            }
        }
    }
    if let Some(f) = done.iter().position(|&d| !d) {
        return Err(ConformalError::internal_topology(
            "hyperbolic uniformization",
            "faces connected through their edges",
            format!("face {f} not reached from face {root_face}"),
        ));
    }
    let mut roles = vec![EdgeRole::Generator; ne];
    for &e in parent_edge.iter().filter(|&&e| e != NONE) {
        roles[e as usize] = EdgeRole::Cotree;
    }
    // 2. Kruskal, longest dual loop first.
    let mut candidates: Vec<(f64, usize)> = (0..ne)
        .filter(|&e| roles[e] != EdgeRole::Cotree)
        .map(|e| {
            let [h0, h1] = eh[e];
            let loop_length = if h1 == NONE {
                f64::INFINITY
            } else {
                dist[h0 as usize / 3] + weight(e) + dist[h1 as usize / 3]
            };
            (loop_length, e)
        })
        .collect();
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut parent: Vec<u32> = (0..he.vertex_count() as u32).collect();
    let ev = he.edge_vertices();
    for &(_, e) in &candidates {
        let [a, b] = ev[e];
        let (ra, rb) = (
            union_find_root(&mut parent, a),
            union_find_root(&mut parent, b),
        );
        if ra != rb {
            parent[ra.max(rb) as usize] = ra.min(rb);
            roles[e] = EdgeRole::Tree;
        }
    }
    // 3. The cut graph with C as the dual tree: every edge but C's counts as "tree" for it.
    let dual_only = HomologyBasis {
        generators: Vec::new(),
        generator_edges: Vec::new(),
        edge_role: roles
            .iter()
            .map(|&r| {
                if r == EdgeRole::Cotree {
                    EdgeRole::Cotree
                } else {
                    EdgeRole::Tree
                }
            })
            .collect(),
        root_vertex: 0,
        vertex_parent_edge: Vec::new(),
        dual_order: Vec::new(),
        face_parent_edge: parent_edge,
    };
    let is_cut = cut_graph(he, &dual_only)?;
    let cut = cut_along(mesh, he, &is_cut)?;
    Ok(GreedyCut {
        cut,
        roles,
        root_face,
    })
}
