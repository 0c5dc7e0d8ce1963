//! Topology of any triangle mesh: edges, boundary loops, connected components, Euler
//! characteristic, orientability, manifoldness and genus, plus the checks that maps use to refuse
//! a surface of the wrong kind.
//!
//! Everything here is counted on the undirected edges (sorted vertex pairs, found per vertex from
//! its star), not on the halfedge structure, so it works on non-manifold and non-orientable input
//! too (where the boundary loops lose their meaning, see [`Topology::boundary_loops`]).
//!
//! Counting conventions (they match the test data inventory):
//! - [`Topology::vertices`] counts every vertex, referenced or not; `E` counts distinct unordered
//!   vertex pairs; `F` counts triangles. The Euler characteristic is that of the surface the faces
//!   make: `chi = V_referenced - E + F`. Vertices that no face uses (kept by atlases so that
//!   per-vertex overlays keep their indexing) are not part of the surface; they are counted in
//!   [`Topology::isolated_vertices`] and reported as problems by the validation.
//! - Components are the connected components of the faces, two faces being connected when they
//!   share a vertex; isolated vertices are not components.
//! - Every component has its own counts and genus, `chi_c = 2 - 2 g_c - b_c`
//!   ([`Topology::component_topology`]); [`Topology::genus`] is given for a connected, orientable,
//!   manifold surface and [`Topology::total_genus`] sums the components' genera.

mod components;
mod edge_map;
pub(crate) mod pairing;
mod scan;

pub use components::ComponentTopology;
pub(crate) use edge_map::{
    check_face_count, check_indices, find, has_repeated_vertex, head, join, prefix_sum, tail,
    vertex_fan_counts, VertexStars,
};
pub use edge_map::{EdgeMap, MAX_FACES};
pub(crate) use scan::fan_count;

use crate::connectivity::{HalfedgeMesh, NONE};
use crate::error::MeshError;
use crate::trimesh::TriMesh;
use rayon::prelude::*;
use std::collections::VecDeque;

/// The topological summary of a mesh. Plain data; see the module documentation for how each
/// number is counted.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    /// Number of vertices, #V, referenced or not.
    pub vertices: usize,
    /// Number of triangles, #F.
    pub faces: usize,
    /// Number of distinct undirected edges, #E.
    pub edges: usize,
    /// Boundary loops as vertex sequences, each closed (the last vertex connects to the first) and
    /// oriented with the surface on its left: it follows the face sides that have no partner
    /// (the halfedges without twin). Sorted by their first boundary edge. On a non-orientable
    /// surface a loop may run against some of its faces; on a non-manifold mesh (a vertex with
    /// two boundary fans) the split into loops is one of several possible and only the set of
    /// boundary vertices is meaningful.
    pub boundary_loops: Vec<Vec<u32>>,
    /// Number of connected components of the faces (isolated vertices not included).
    pub components: usize,
    /// Number of vertices that no face uses.
    pub isolated_vertices: usize,
    /// `V - E + F` over the vertices that faces use (see the module documentation).
    pub euler_characteristic: i64,
    /// Genus `g` from `chi = 2 - 2 g - b`, only for a connected orientable manifold.
    pub genus: Option<i64>,
    /// Sum of the components' genera ([`ComponentTopology::genus`]), given when each component
    /// of a manifold mesh has one (every component orientable); equal to [`Topology::genus`] for a
    /// connected surface.
    pub total_genus: Option<i64>,
    /// Vertices, edges, faces, boundary loops, Euler characteristic and genus of every component,
    /// indexed by component label (as in [`Topology::face_component`]); the components' Euler
    /// characteristics sum to [`Topology::euler_characteristic`].
    pub component_topology: Vec<ComponentTopology>,
    /// Whether the faces can be oriented so that every edge shared by exactly two faces is
    /// traversed once in each direction (edges with more faces impose no condition).
    pub orientable: bool,
    /// Whether they already are: no edge with two faces traversed twice in the same direction.
    pub consistently_oriented: bool,
    /// No edge has more than two faces, no vertex has more than one fan of faces, and no face
    /// repeats a vertex.
    pub manifold: bool,
    /// Number of edges with more than two face sides.
    pub non_manifold_edges: usize,
    /// Number of vertices whose faces form more than one fan.
    pub non_manifold_vertices: usize,
    /// Component label of every face, #F, numbered `0..components` in the order of each
    /// component's lowest face index.
    pub face_component: Vec<u32>,
    /// For each component that is not orientable, its label.
    pub non_orientable_components: Vec<u32>,
}

impl Topology {
    /// Computes the topology of `mesh` (any mesh: non-manifold, non-orientable, with isolated
    /// vertices or repeated-vertex faces). Cost: linear in the mesh size. A manifold, consistently
    /// oriented mesh is recognised by pairing its sides into twins (for each range of vertices,
    /// in parallel, a counting sort of its leaving sides and a pass over its vertex stars, as
    /// [`HalfedgeMesh::new`] does without copying the triangles), and its topology then follows
    /// from the twins as in [`Topology::from_halfedges`]. Any other mesh is counted on its undirected
    /// edges: a second pass over the vertex stars, a concurrent union-find for the components,
    /// and a search over the faces only when some edge is traversed twice the same way.
    ///
    /// Fails only with [`MeshError::TooManyFaces`] beyond [`MAX_FACES`] faces.
    pub fn new(mesh: &TriMesh) -> Result<Self, MeshError> {
        check_face_count(mesh.face_count())?;
        let triangles = mesh.triangles();
        // Most meshes are manifold and consistently oriented: then the twins tell everything.
        if let Ok(p) = pairing::pair(mesh.vertex_count(), triangles) {
            return Ok(Self::from_pairing(
                mesh.vertex_count(),
                triangles,
                &p.twins,
                &p.vertex_halfedges,
                p.components,
            ));
        }
        Ok(Self::counted(mesh))
    }

    /// [`Topology::new`] by counting on the undirected edges, for any mesh.
    pub(crate) fn counted(mesh: &TriMesh) -> Self {
        let triangles = mesh.triangles();
        let stars = VertexStars::new(mesh.vertex_count(), triangles);
        let found = scan::scan(&stars, triangles.len());
        let (face_component, components) = scan::face_components(mesh.vertex_count(), triangles);
        // Orientability needs a search only when some edge is traversed twice the same way.
        let mut non_orientable: Vec<u32> = if found.consistent {
            Vec::new()
        } else {
            non_orientable_seeds(triangles, &found.partner)
                .into_iter()
                .map(|f| face_component[f as usize])
                .collect()
        };
        non_orientable.sort_unstable();
        non_orientable.dedup();
        let boundary_loops = chain_boundary(mesh.vertex_count(), triangles, &found.boundary_sides);
        let manifold = found.non_manifold_edges == 0
            && found.non_manifold_vertices == 0
            && !found.repeated_faces;
        Self::assemble(
            mesh.vertex_count(),
            triangles,
            found.edges,
            boundary_loops,
            Parts {
                face_component,
                components,
                non_orientable,
                consistently_oriented: found.consistent,
                isolated_vertices: found.isolated_vertices,
                manifold,
                non_manifold_edges: found.non_manifold_edges,
                non_manifold_vertices: found.non_manifold_vertices,
            },
        )
    }

    /// The topology of a mesh whose halfedge connectivity is already built (so it is a manifold,
    /// consistently oriented): the same result as [`Topology::new`] on its mesh, cheaper: the
    /// components follow the twins and the boundary loops the vertices' boundary sides.
    pub fn from_halfedges(mesh: &HalfedgeMesh) -> Self {
        Self::from_pairing(
            mesh.vertex_count(),
            mesh.triangles(),
            mesh.twins(),
            mesh.vertex_halfedge_array(),
            mesh.component_count(),
        )
    }

    /// The topology of a manifold, consistently oriented triangle list from the twin of every
    /// halfedge (`3 #F`, `NONE` on the boundary) and every vertex's starting halfedge (#V, its
    /// boundary side on the boundary, `NONE` when unreferenced) and the number of connected
    /// components the pairing counted (the faces are labelled by component only when there are
    /// several).
    pub(crate) fn from_pairing(
        vertex_count: usize,
        triangles: &[[u32; 3]],
        twins: &[u32],
        vertex_halfedges: &[u32],
        components: usize,
    ) -> Self {
        // A boundary side is the only one leaving its tail, which starts there.
        let boundary: Vec<u32> = vertex_halfedges
            .par_iter()
            .with_min_len(1 << 14)
            .filter(|&&h| h != NONE && twins.get(h as usize) == Some(&NONE))
            .copied()
            .collect();
        // Every edge has two sides but a boundary edge, which has one.
        let edges = (twins.len() + boundary.len()) / 2;
        let (face_component, components) = if components <= 1 {
            (vec![0; triangles.len()], components)
        } else {
            twin_components(twins)
        };
        let boundary_loops =
            chain_boundary_sides(vertex_count, triangles, vertex_halfedges, &boundary);
        let isolated_vertices = vertex_halfedges.par_iter().filter(|&&h| h == NONE).count();
        Self::assemble(
            vertex_count,
            triangles,
            edges,
            boundary_loops,
            Parts {
                face_component,
                components,
                non_orientable: Vec::new(),
                consistently_oriented: true,
                isolated_vertices,
                manifold: true,
                non_manifold_edges: 0,
                non_manifold_vertices: 0,
            },
        )
    }

    fn assemble(
        vertices: usize,
        triangles: &[[u32; 3]],
        edges: usize,
        boundary_loops: Vec<Vec<u32>>,
        parts: Parts,
    ) -> Self {
        let referenced = vertices - parts.isolated_vertices;
        let euler_characteristic = referenced as i64 - edges as i64 + triangles.len() as i64;
        let orientable = parts.non_orientable.is_empty();
        let component_topology =
            components::component_topology(vertices, triangles, &boundary_loops, edges, &parts);
        let total_genus = if parts.components == 0 {
            None
        } else {
            component_topology
                .iter()
                .map(|c| c.genus)
                .sum::<Option<i64>>()
        };
        let genus = if parts.components == 1 {
            total_genus
        } else {
            None
        };
        Self {
            vertices,
            faces: triangles.len(),
            edges,
            boundary_loops,
            components: parts.components,
            isolated_vertices: parts.isolated_vertices,
            euler_characteristic,
            genus,
            total_genus,
            component_topology,
            orientable,
            consistently_oriented: parts.consistently_oriented,
            manifold: parts.manifold,
            non_manifold_edges: parts.non_manifold_edges,
            non_manifold_vertices: parts.non_manifold_vertices,
            face_component: parts.face_component,
            non_orientable_components: parts.non_orientable,
        }
    }

    /// Number of boundary loops, b.
    pub fn boundary_loop_count(&self) -> usize {
        self.boundary_loops.len()
    }

    /// Whether the mesh has no boundary.
    pub fn is_closed(&self) -> bool {
        self.boundary_loops.is_empty()
    }

    /// Per vertex, #V: whether it lies on a boundary loop (on an edge with a single face side).
    pub fn is_boundary_vertex(&self) -> Vec<bool> {
        let mut flags = vec![false; self.vertices];
        for &v in self.boundary_loops.iter().flatten() {
            flags[v as usize] = true;
        }
        flags
    }

    /// Length of every boundary loop (sum of its Euclidean edge lengths, closing edge included),
    /// in the units of `positions` (#V by 3, the mesh's positions or any other embedding).
    ///
    /// Fails with [`MeshError::CountMismatch`] if `positions` is not #V long.
    pub fn boundary_loop_lengths(&self, positions: &[[f64; 3]]) -> Result<Vec<f64>, MeshError> {
        if positions.len() != self.vertices {
            return Err(MeshError::CountMismatch {
                what: "positions",
                expected: self.vertices,
                found: positions.len(),
            });
        }
        Ok(self
            .boundary_loops
            .iter()
            .map(|lp| {
                (0..lp.len())
                    .map(|i| {
                        let (a, b) = (lp[i] as usize, lp[(i + 1) % lp.len()] as usize);
                        crate::geometry::norm(crate::geometry::sub(positions[a], positions[b]))
                    })
                    .sum()
            })
            .collect())
    }

    /// Number of faces in each component, indexed by component label.
    pub fn component_face_counts(&self) -> Vec<usize> {
        let mut counts = vec![0; self.components];
        for &c in &self.face_component {
            counts[c as usize] += 1;
        }
        counts
    }

    /// A short description for messages, for example "genus 1, 2 boundary loops, 1 component";
    /// several components give the sum of their genera ("total genus 0, 3 boundary loops, 2
    /// components"); non-orientable or non-manifold meshes say so and give `chi` instead of a
    /// genus ("non-orientable, chi 0, 1 boundary loop, 1 component").
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if !self.manifold {
            let mut what = Vec::new();
            if self.non_manifold_edges > 0 {
                what.push(plural(self.non_manifold_edges, "non-manifold edge"));
            }
            if self.non_manifold_vertices > 0 {
                what.push(plural(self.non_manifold_vertices, "non-manifold vertex"));
            }
            if what.is_empty() {
                what.push("faces with a repeated vertex".to_string());
            }
            parts.push(format!("non-manifold ({})", what.join(", ")));
        }
        if !self.orientable {
            parts.push("non-orientable".to_string());
        }
        match (self.genus, self.total_genus) {
            (Some(g), _) => parts.push(format!("genus {g}")),
            (None, Some(g)) => parts.push(format!("total genus {g}")),
            (None, None) => parts.push(format!("chi {}", self.euler_characteristic)),
        }
        parts.push(plural(self.boundary_loops.len(), "boundary loop"));
        parts.push(plural(self.components, "component"));
        if self.isolated_vertices > 0 {
            parts.push(plural(self.isolated_vertices, "isolated vertex"));
        }
        parts.join(", ")
    }
}

/// Depth-first search over the faces across the sides with a partner (`partner`, `3 #F`, `NONE`
/// where there is none): a face reached across a side that runs the same way as its partner is
/// flipped relative to its parent, and a component where some pair then still disagrees cannot
/// be oriented. Returns the lowest face of each such (edge-connected) component.
fn non_orientable_seeds(triangles: &[[u32; 3]], partner: &[u32]) -> Vec<u32> {
    let n = triangles.len();
    let mut seen = vec![false; n];
    let mut flip = vec![false; n];
    let mut seeds = Vec::new();
    let mut stack = Vec::new();
    for seed in 0..n {
        if seen[seed] {
            continue;
        }
        let mut orientable = true;
        seen[seed] = true;
        stack.push(seed as u32);
        while let Some(f) = stack.pop() {
            let f = f as usize;
            for c in 0..3 {
                let h = (3 * f + c) as u32;
                let g = partner[h as usize];
                if g == NONE {
                    continue;
                }
                let fg = (g / 3) as usize;
                let want = flip[f] ^ (tail(triangles, g) == tail(triangles, h));
                if !seen[fg] {
                    seen[fg] = true;
                    flip[fg] = want;
                    stack.push(fg as u32);
                } else if flip[fg] != want {
                    orientable = false;
                }
            }
        }
        if !orientable {
            seeds.push(seed as u32);
        }
    }
    seeds
}

/// Edge-connected components of the faces of a manifold from the twins (`3 #F`): the label of
/// every face, numbered in the order of each component's lowest face, and the count.
///
/// A union-find in which every face points to a lower one (so each root is the lowest face of its
/// set): each block of faces first joins the faces it holds, in parallel, then the few sides that
/// cross into an earlier block are joined in block order. A label is the number of roots below
/// the face's root.
fn twin_components(twins: &[u32]) -> (Vec<u32>, usize) {
    let n = twins.len() / 3;
    let blocks = if n < 1 << 16 {
        1
    } else {
        rayon::current_num_threads().clamp(1, 8)
    };
    let per = n.div_ceil(blocks).max(1);
    let mut parent = vec![0u32; n];
    let crossing: Vec<Vec<[u32; 2]>> = parent
        .par_chunks_mut(per)
        .enumerate()
        .map(|(b, part)| {
            let base = b * per;
            let sides = &twins[3 * base..3 * (base + part.len())];
            let mut crossing = Vec::new();
            for (i, sides) in sides.chunks_exact(3).enumerate() {
                // No face above i has been linked yet, so i starts as its own root.
                part[i] = i as u32;
                let mut root = i as u32;
                for &g in sides {
                    let other = (g / 3) as usize;
                    if g == NONE || other >= base + i {
                        continue; // joined from the higher face
                    }
                    if other < base {
                        crossing.push([(base + i) as u32, other as u32]);
                        continue;
                    }
                    let other = find(part, (other - base) as u32);
                    if other < root {
                        part[root as usize] = other;
                        root = other;
                    } else if other > root {
                        part[other as usize] = root;
                    }
                }
            }
            for p in part.iter_mut() {
                *p += base as u32;
            }
            crossing
        })
        .collect();
    for [f, g] in crossing.into_iter().flatten() {
        join(&mut parent, f, g);
    }
    // One component, the common case, needs no search for roots: every face has label 0.
    let root_count = parent
        .par_iter()
        .with_min_len(1 << 14)
        .enumerate()
        .filter(|&(i, &p)| p as usize == i)
        .count();
    if root_count == 1 {
        return (vec![0; n], 1);
    }
    // The root of every face: its parent is lower, so within a block it is already known.
    let mut roots = vec![0u32; n];
    let counts: Vec<u32> = roots
        .par_chunks_mut(per)
        .enumerate()
        .map(|(b, part)| {
            let base = b * per;
            let mut count = 0;
            for i in 0..part.len() {
                let p = parent[base + i] as usize;
                part[i] = if p == base + i {
                    count += 1;
                    p as u32
                } else if p >= base {
                    part[p - base]
                } else {
                    let mut r = p;
                    while parent[r] as usize != r {
                        r = parent[r] as usize;
                    }
                    r as u32
                };
            }
            count
        })
        .collect();
    // The parent array, no longer needed, takes every root's label.
    let mut first = Vec::with_capacity(counts.len());
    let mut total = 0u32;
    for c in counts {
        first.push(total);
        total += c;
    }
    parent
        .par_chunks_mut(per)
        .zip(first)
        .enumerate()
        .for_each(|(b, (part, mut next))| {
            for (i, label) in part.iter_mut().enumerate() {
                if *label as usize == b * per + i {
                    *label = next;
                    next += 1;
                }
            }
        });
    roots
        .par_iter_mut()
        .with_min_len(1 << 14)
        .for_each(|r| *r = parent[*r as usize]);
    (roots, total as usize)
}

/// Boundary loops of a manifold, consistently oriented triangle list (see
/// [`Topology::boundary_loops`]) from its boundary sides `boundary` (in any order) and the starting
/// halfedge of every vertex (its boundary side on the boundary): each loop starts at the tail of
/// its lexicographically smallest edge, loops sorted by that edge, as [`chain_boundary`] gives them.
fn chain_boundary_sides(
    vertex_count: usize,
    triangles: &[[u32; 3]],
    vertex_halfedges: &[u32],
    boundary: &[u32],
) -> Vec<Vec<u32>> {
    let mut seen = vec![false; if boundary.is_empty() { 0 } else { vertex_count }];
    let mut keyed: Vec<([u32; 2], Vec<u32>)> = Vec::new();
    for &first in boundary {
        if seen[tail(triangles, first) as usize] {
            continue;
        }
        let mut lp = Vec::new();
        let mut key = [u32::MAX; 2];
        let mut start = 0;
        let mut h = first;
        loop {
            let (a, b) = (tail(triangles, h), head(triangles, h));
            if seen[a as usize] {
                break;
            }
            seen[a as usize] = true;
            let k = [a.min(b), a.max(b)];
            if k < key {
                key = k;
                start = lp.len();
            }
            lp.push(a);
            match vertex_halfedges.get(b as usize) {
                Some(&g) if g != NONE => h = g,
                _ => break,
            }
        }
        lp.rotate_left(start);
        keyed.push((key, lp));
    }
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, lp)| lp).collect()
}

/// "1 boundary loop", "2 boundary loops", "3 non-manifold vertices".
fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("{n} {word}")
    } else if let Some(stem) = word.strip_suffix("ex") {
        format!("{n} {stem}ices")
    } else {
        format!("{n} {word}s")
    }
}

struct Parts {
    face_component: Vec<u32>,
    components: usize,
    non_orientable: Vec<u32>,
    consistently_oriented: bool,
    isolated_vertices: usize,
    manifold: bool,
    non_manifold_edges: usize,
    non_manifold_vertices: usize,
}

/// The result of orienting the faces by breadth-first search across edges.
#[derive(Clone, Debug, Default)]
pub struct FaceOrientation {
    /// Per face, #F: whether to reverse it so that its component is consistently oriented
    /// (relative to the component's lowest face, which is never flipped). Meaningless inside a
    /// non-orientable component.
    pub flip: Vec<bool>,
    /// Edge-connected component of every face, #F (faces connected through shared edges only),
    /// numbered in the order of each component's lowest face.
    pub component: Vec<u32>,
    /// Number of edge-connected components.
    pub component_count: usize,
    /// Labels of the components that cannot be oriented (for example a Mobius strip).
    pub non_orientable: Vec<u32>,
    /// Whether no edge with two faces is already traversed twice in the same direction.
    pub consistent: bool,
}

/// Orients the faces of every edge-connected component by breadth-first search: a face reached
/// across an edge that both faces traverse in the same direction gets the opposite flip of its
/// parent. A component where some edge then still disagrees is non-orientable. Only edges shared
/// by exactly two face sides constrain the orientation; edges with more faces only connect.
pub fn orient_faces(triangles: &[[u32; 3]], edge_map: &EdgeMap) -> FaceOrientation {
    let n = triangles.len();
    let mut component = vec![u32::MAX; n];
    let mut flip = vec![false; n];
    let mut non_orientable = Vec::new();
    let mut consistent = true;
    let mut queue = VecDeque::new();
    let mut count = 0u32;
    let face_edges = edge_map.face_edges();
    for seed in 0..n {
        if component[seed] != u32::MAX {
            continue;
        }
        let label = count;
        count += 1;
        let mut ok = true;
        component[seed] = label;
        queue.push_back(seed);
        while let Some(f) = queue.pop_front() {
            for (c, &e) in face_edges[f].iter().enumerate() {
                let h = (3 * f + c) as u32;
                let sides = edge_map.halfedges(e as usize);
                for &g in sides {
                    let fg = (g / 3) as usize;
                    if g == h {
                        continue;
                    }
                    let same = sides.len() == 2 && tail(triangles, g) == tail(triangles, h);
                    if sides.len() == 2 && same {
                        consistent = false;
                    }
                    if component[fg] == u32::MAX {
                        component[fg] = label;
                        flip[fg] = flip[f] ^ same;
                        queue.push_back(fg);
                    } else if sides.len() == 2 && flip[fg] != flip[f] ^ same {
                        ok = false;
                    }
                }
            }
        }
        if !ok {
            non_orientable.push(label);
        }
    }
    FaceOrientation {
        flip,
        component,
        component_count: count as usize,
        non_orientable,
        consistent,
    }
}

/// Chains the sides that are alone on their edge into boundary loops (see
/// [`Topology::boundary_loops`]); `boundary` lists them in lexicographic edge order.
fn chain_boundary(vertex_count: usize, triangles: &[[u32; 3]], boundary: &[u32]) -> Vec<Vec<u32>> {
    let sides: Vec<[u32; 2]> = boundary
        .iter()
        .map(|&h| [tail(triangles, h), head(triangles, h)])
        .filter(|s| s[0] != s[1])
        .collect();
    if sides.is_empty() {
        return Vec::new();
    }
    // Boundary sides at each vertex (both endpoints), ascending side index.
    let nv = vertex_count;
    let mut start = vec![0u32; nv + 1];
    for s in &sides {
        start[s[0] as usize + 1] += 1;
        start[s[1] as usize + 1] += 1;
    }
    prefix_sum(&mut start);
    let mut at = vec![0u32; 2 * sides.len()];
    let mut cursor = start.clone();
    for (i, s) in sides.iter().enumerate() {
        for &v in s {
            at[cursor[v as usize] as usize] = i as u32;
            cursor[v as usize] += 1;
        }
    }
    let mut used = vec![false; sides.len()];
    let mut loops = Vec::new();
    for first in 0..sides.len() {
        if used[first] {
            continue;
        }
        let origin = sides[first][0];
        let mut lp = vec![origin];
        used[first] = true;
        let mut v = sides[first][1];
        while v != origin {
            lp.push(v);
            let here = &at[start[v as usize] as usize..start[v as usize + 1] as usize];
            // Prefer the side that leaves v along its face's direction; on a non-orientable
            // surface fall back to one that arrives at v and walk it backwards.
            let next = here
                .iter()
                .copied()
                .find(|&s| !used[s as usize] && sides[s as usize][0] == v)
                .or_else(|| here.iter().copied().find(|&s| !used[s as usize]));
            match next {
                Some(s) => {
                    used[s as usize] = true;
                    let [a, b] = sides[s as usize];
                    v = if a == v { b } else { a };
                }
                None => break,
            }
        }
        loops.push(lp);
    }
    loops
}

/// What a map needs of its input surface, checked by [`require`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TopologyRequirement {
    /// The genus the surface must have, or `None` for any.
    pub genus: Option<i64>,
    /// The smallest number of boundary loops allowed.
    pub min_boundary_loops: usize,
    /// The largest number of boundary loops allowed, or `None` for no limit.
    pub max_boundary_loops: Option<usize>,
}

impl TopologyRequirement {
    /// A topological disk: genus 0, one boundary loop.
    pub fn disk() -> Self {
        Self::exactly(0, 1)
    }

    /// A topological sphere: genus 0, closed.
    pub fn sphere() -> Self {
        Self::exactly(0, 0)
    }

    /// A topological annulus: genus 0, two boundary loops.
    pub fn annulus() -> Self {
        Self::exactly(0, 2)
    }

    /// A closed torus: genus 1, no boundary.
    pub fn torus() -> Self {
        Self::exactly(1, 0)
    }

    /// A multiply connected planar domain: genus 0 with at least `min_loops` boundary loops.
    pub fn planar_domain(min_loops: usize) -> Self {
        Self {
            genus: Some(0),
            min_boundary_loops: min_loops,
            max_boundary_loops: None,
        }
    }

    /// Exactly genus `genus` with exactly `loops` boundary loops.
    pub fn exactly(genus: i64, loops: usize) -> Self {
        Self {
            genus: Some(genus),
            min_boundary_loops: loops,
            max_boundary_loops: Some(loops),
        }
    }

    /// "genus 0 with one boundary loop", "genus 0 with at least 2 boundary loops", "genus 1 and
    /// no boundary".
    pub fn describe(&self) -> String {
        let genus = match self.genus {
            Some(g) => format!("genus {g}"),
            None => "any genus".to_string(),
        };
        let loops = match (self.min_boundary_loops, self.max_boundary_loops) {
            (0, Some(0)) => "and no boundary".to_string(),
            (1, Some(1)) => "with one boundary loop".to_string(),
            (a, Some(b)) if a == b => format!("with {a} boundary loops"),
            (0, None) => "with or without boundary".to_string(),
            (a, None) => format!("with at least {}", plural(a, "boundary loop")),
            (a, Some(b)) => format!("with {a} to {b} boundary loops"),
        };
        format!("{genus} {loops}")
    }
}

/// Checks that `topology` is a connected orientable manifold surface with the genus and number of
/// boundary loops that `need` asks for; `what` names the algorithm ("disk map").
///
/// Fails with [`MeshError::Topology`] saying what is needed and what the mesh has, e.g.
/// "disk map needs a connected orientable manifold of genus 0 with one boundary loop; this mesh
/// has genus 1, 2 boundary loops, 1 component".
pub fn require(
    topology: &Topology,
    need: &TopologyRequirement,
    what: &str,
) -> Result<(), MeshError> {
    let loops = topology.boundary_loops.len();
    let fits = topology.manifold
        && topology.orientable
        && topology.components == 1
        && match (need.genus, topology.genus) {
            (None, _) => true,
            (Some(g), Some(h)) => g == h,
            (Some(_), None) => false,
        }
        && loops >= need.min_boundary_loops
        && need.max_boundary_loops.is_none_or(|m| loops <= m);
    if fits {
        Ok(())
    } else {
        Err(MeshError::Topology(format!(
            "{what} needs a connected orientable manifold of {}; this mesh has {}",
            need.describe(),
            topology.describe()
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of `n` quads in the plane, two triangles each, closed into an annulus when
    /// `closed`; `twisted` glues the ends with a half turn (a Mobius strip).
    fn strip(n: u32, closed: bool, twisted: bool) -> TriMesh {
        let columns = if closed { n } else { n + 1 };
        let positions = (0..2 * columns)
            .map(|i| [f64::from(i / 2), f64::from(i % 2), 0.0])
            .collect();
        let id = |i: u32, j: u32| {
            if closed && i == n {
                if twisted {
                    1 - j
                } else {
                    j
                }
            } else {
                2 * i + j
            }
        };
        let triangles = (0..n)
            .flat_map(|i| {
                [
                    [id(i, 0), id(i + 1, 0), id(i + 1, 1)],
                    [id(i, 0), id(i + 1, 1), id(i, 1)],
                ]
            })
            .collect();
        TriMesh::new(positions, triangles).unwrap()
    }

    /// Face components from the twins by a plain sequential search, labels in the order of each
    /// component's lowest face: the reference for [`twin_components`].
    fn components_by_search(twins: &[u32]) -> (Vec<u32>, usize) {
        let n = twins.len() / 3;
        let mut label = vec![NONE; n];
        let mut count = 0;
        for seed in 0..n {
            if label[seed] != NONE {
                continue;
            }
            let mut stack = vec![seed];
            label[seed] = count;
            while let Some(f) = stack.pop() {
                for &g in &twins[3 * f..3 * f + 3] {
                    if g != NONE && label[(g / 3) as usize] == NONE {
                        label[(g / 3) as usize] = count;
                        stack.push((g / 3) as usize);
                    }
                }
            }
            count += 1;
        }
        (label, count as usize)
    }

    #[test]
    fn twin_components_match_a_search_with_one_and_several_components() {
        // 80 000 faces: several blocks of the parallel union-find.
        let long = strip(40_000, false, false);
        // Several strips side by side, numbered so that a component's faces interleave with
        // another's: faces of strip k come in the order of the quads of all strips.
        let (strips, quads) = (5u32, 20_000u32);
        let triangles: Vec<[u32; 3]> = (0..quads)
            .flat_map(|i| {
                (0..strips).flat_map(move |k| {
                    let id = |i: u32, j: u32| k * 2 * (quads + 1) + 2 * i + j;
                    [
                        [id(i, 0), id(i + 1, 0), id(i + 1, 1)],
                        [id(i, 0), id(i + 1, 1), id(i, 1)],
                    ]
                })
            })
            .collect();
        let positions = vec![[0.0; 3]; (strips * 2 * (quads + 1)) as usize];
        let many = TriMesh::new(positions.clone(), triangles.clone()).unwrap();
        // The same strips with their vertices interleaved: every vertex range holds some of each.
        let spread = |v: u32| (v % (2 * (quads + 1))) * strips + v / (2 * (quads + 1));
        let interleaved =
            TriMesh::new(positions, triangles.iter().map(|t| t.map(spread)).collect()).unwrap();
        // Single triangles, each vertex of one far from the others in the numbering: every
        // component is joined only along boundary sides, some from their lower end.
        let singles = 40_000u32;
        let loose = TriMesh::new(
            vec![[0.0; 3]; 3 * singles as usize],
            (0..singles)
                .map(|i| [i, 2 * singles + i, singles + (i * 7919) % singles])
                .collect(),
        )
        .unwrap();
        for (mesh, want) in [
            (long, 1),
            (many, strips as usize),
            (interleaved, strips as usize),
            (loose, singles as usize),
        ] {
            let p = pairing::pair(mesh.vertex_count(), mesh.triangles()).unwrap();
            assert_eq!(p.components, want);
            let (labels, count) = twin_components(&p.twins);
            assert_eq!(count, want);
            assert_eq!((labels, count), components_by_search(&p.twins));
        }
    }

    #[test]
    fn the_pairing_path_agrees_with_counting_on_edges() {
        let pillow = TriMesh::new(vec![[0.0; 3]; 4], vec![[0, 1, 2], [0, 2, 1]]).unwrap();
        let two = TriMesh::new(vec![[0.0; 3]; 7], vec![[0, 1, 2], [4, 5, 6], [0, 2, 3]]).unwrap();
        for mesh in [strip(7, false, false), strip(7, true, false), pillow, two] {
            assert!(pairing::pair(mesh.vertex_count(), mesh.triangles()).is_ok());
            let (fast, counted) = (Topology::new(&mesh).unwrap(), Topology::counted(&mesh));
            assert_eq!(fast, counted);
        }
        // The Mobius strip cannot be paired; both ways agree that it is not orientable.
        let mobius = strip(7, true, true);
        assert!(pairing::pair(mobius.vertex_count(), mobius.triangles()).is_err());
        assert!(!Topology::new(&mobius).unwrap().orientable);
    }
}
