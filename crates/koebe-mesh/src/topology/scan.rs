//! One parallel pass over the vertex stars that counts what [`super::Topology`] needs: edges,
//! boundary sides, non-manifold edges and vertices, the partner side of every interior edge, and
//! whether the orientation is already consistent; and the connected components by a concurrent
//! union-find. Works on any triangle list.

use super::edge_map::VertexStars;
use crate::connectivity::NONE;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};

/// What the pass found.
pub(crate) struct Scan {
    /// For each side `3 f + c` on an edge with exactly two sides, the other side; `NONE` else.
    pub partner: Vec<u32>,
    pub edges: usize,
    /// Sides alone on their edge, in lexicographic edge order.
    pub boundary_sides: Vec<u32>,
    pub non_manifold_edges: usize,
    pub non_manifold_vertices: usize,
    pub isolated_vertices: usize,
    pub repeated_faces: bool,
    /// No edge with two sides has them running the same way.
    pub consistent: bool,
}

#[derive(Default)]
struct Local {
    edges: usize,
    boundary_sides: Vec<u32>,
    non_manifold_edges: usize,
    non_manifold_vertices: usize,
    isolated_vertices: usize,
    repeated_faces: bool,
    consistent: bool,
    /// Scratch: (other endpoint, side, leaves v).
    sides: Vec<(u32, u32, bool)>,
    nodes: Vec<u32>,
    parent: Vec<u32>,
}

impl Local {
    fn new() -> Self {
        Self {
            consistent: true,
            ..Self::default()
        }
    }

    fn merge(mut self, other: Self) -> Self {
        self.edges += other.edges;
        self.boundary_sides.extend(other.boundary_sides);
        self.non_manifold_edges += other.non_manifold_edges;
        self.non_manifold_vertices += other.non_manifold_vertices;
        self.isolated_vertices += other.isolated_vertices;
        self.repeated_faces |= other.repeated_faces;
        self.consistent &= other.consistent;
        self
    }
}

/// Runs the pass over `stars` (built on `triangles`, which must be index-checked).
pub(crate) fn scan(stars: &VertexStars, face_count: usize) -> Scan {
    let vertex_count = stars.vertex_count();
    let partner: Vec<AtomicU32> = (0..3 * face_count)
        .into_par_iter()
        .map(|_| AtomicU32::new(NONE))
        .collect();
    let local = (0..vertex_count)
        .into_par_iter()
        .with_min_len(1024)
        .fold(Local::new, |mut acc, v| {
            let star = stars.of(v);
            if star.is_empty() {
                acc.isolated_vertices += 1;
                return acc;
            }
            let v32 = v as u32;
            // The sides whose smaller endpoint is v: each leaving side v -> w with w >= v, and
            // the side b -> v arriving in the same face when b > v (a loop side v -> v, from a
            // face that repeats v, is counted once, as leaving).
            acc.sides.clear();
            let mut repeated = false;
            for &[w, b, h] in star {
                repeated |= w == v32 || b == v32 || w == b;
                if w >= v32 {
                    acc.sides.push((w, h, true));
                }
                if b > v32 {
                    acc.sides.push((b, h - h % 3 + (h % 3 + 2) % 3, false));
                }
            }
            acc.sides.sort_unstable();
            let mut i = 0;
            while i < acc.sides.len() {
                let x = acc.sides[i].0;
                let mut j = i + 1;
                while j < acc.sides.len() && acc.sides[j].0 == x {
                    j += 1;
                }
                acc.edges += 1;
                match j - i {
                    1 => acc.boundary_sides.push(acc.sides[i].1),
                    2 => {
                        let (a, b) = (acc.sides[i], acc.sides[i + 1]);
                        partner[a.1 as usize].store(b.1, Ordering::Relaxed);
                        partner[b.1 as usize].store(a.1, Ordering::Relaxed);
                        if a.2 == b.2 {
                            acc.consistent = false;
                        }
                    }
                    _ => acc.non_manifold_edges += 1,
                }
                i = j;
            }
            if fan_count(v32, star, &mut acc.nodes, &mut acc.parent) > 1 {
                acc.non_manifold_vertices += 1;
            }
            acc.repeated_faces |= repeated;
            acc
        })
        .reduce(Local::new, Local::merge);
    // A sequential map between types of one layout reuses the allocation.
    let partner = partner.into_iter().map(AtomicU32::into_inner).collect();
    Scan {
        partner,
        edges: local.edges,
        boundary_sides: local.boundary_sides,
        non_manifold_edges: local.non_manifold_edges,
        non_manifold_vertices: local.non_manifold_vertices,
        isolated_vertices: local.isolated_vertices,
        repeated_faces: local.repeated_faces,
        consistent: local.consistent,
    }
}

/// Number of fans of faces around vertex `v` with star `star`: the connected components of its
/// link (faces that repeat a vertex left out). `nodes` and `parent` are scratch space.
pub(crate) fn fan_count(
    v: u32,
    star: &[[u32; 3]],
    nodes: &mut Vec<u32>,
    parent: &mut Vec<u32>,
) -> u32 {
    let proper = |w: u32, b: u32| w != v && b != v && w != b;
    nodes.clear();
    for &[w, b, _] in star {
        if proper(w, b) {
            nodes.push(w);
            nodes.push(b);
        }
    }
    nodes.sort_unstable();
    nodes.dedup();
    parent.clear();
    parent.extend(0..nodes.len() as u32);
    let mut components = nodes.len() as u32;
    for &[w, b, _] in star {
        if !proper(w, b) {
            continue;
        }
        let iw = nodes.binary_search(&w).unwrap_or(0) as u32;
        let ib = nodes.binary_search(&b).unwrap_or(0) as u32;
        let (ra, rb) = (
            super::edge_map::find(parent, iw),
            super::edge_map::find(parent, ib),
        );
        if ra != rb {
            parent[ra.max(rb) as usize] = ra.min(rb);
            components -= 1;
        }
    }
    components
}

/// Connected components of the faces, two faces being connected when they share a vertex: the
/// label of every face (#F), numbered in the order of each component's lowest face, and the
/// count. A concurrent union-find over the vertices (each root is the lowest vertex of its set,
/// so the partition and the labels do not depend on the thread count).
pub(crate) fn face_components(vertex_count: usize, triangles: &[[u32; 3]]) -> (Vec<u32>, usize) {
    let parent: Vec<AtomicU32> = (0..vertex_count as u32)
        .into_par_iter()
        .map(AtomicU32::new)
        .collect();
    triangles.par_iter().with_min_len(4096).for_each(|t| {
        unite(&parent, t[0], t[1]);
        unite(&parent, t[0], t[2]);
    });
    let root: Vec<u32> = (0..vertex_count as u32)
        .into_par_iter()
        .map(|v| find_shared(&parent, v))
        .collect();
    let mut label_of_root = vec![NONE; vertex_count];
    let mut count = 0u32;
    let labels = triangles
        .iter()
        .map(|t| {
            let r = root[t[0] as usize] as usize;
            if label_of_root[r] == NONE {
                label_of_root[r] = count;
                count += 1;
            }
            label_of_root[r]
        })
        .collect();
    (labels, count as usize)
}

/// Root of `x` in a shared union-find forest, halving paths as it goes.
fn find_shared(parent: &[AtomicU32], mut x: u32) -> u32 {
    loop {
        let p = parent[x as usize].load(Ordering::Relaxed);
        if p == x {
            return x;
        }
        let g = parent[p as usize].load(Ordering::Relaxed);
        if g != p {
            // Pointing x at its grandparent keeps every path leading to the same root.
            let _ = parent[x as usize].compare_exchange(p, g, Ordering::Relaxed, Ordering::Relaxed);
        }
        x = g;
    }
}

/// Joins the sets of `a` and `b`, hanging the larger root under the smaller.
fn unite(parent: &[AtomicU32], a: u32, b: u32) {
    let (mut a, mut b) = (a, b);
    loop {
        a = find_shared(parent, a);
        b = find_shared(parent, b);
        if a == b {
            return;
        }
        let (hi, lo) = if a > b { (a, b) } else { (b, a) };
        if parent[hi as usize]
            .compare_exchange(hi, lo, Ordering::AcqRel, Ordering::Relaxed)
            .is_ok()
        {
            return;
        }
    }
}
