//! From connectivity with positions to a triangulated surface: the Delaunay triangles of the
//! nodes whose three sides are radio links and which lie in the field, made a manifold, checked
//! to be a disk with holes, with its boundary cycles: the outer one and the holes.

use crate::error::RouteError;
use crate::field::Field;
use crate::planar::delaunay_triangles;
use crate::radio::Graph;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::collections::HashMap;

mod cycles;
mod landmarks;
mod peel;
pub use landmarks::{LandmarkOptions, Landmarks};
use peel::peel_encroached;

/// Marks a node that is not a vertex of the surface.
pub const OFF_SURFACE: u32 = u32::MAX;

/// Options of [`NetworkSurface::build`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SurfaceOptions {
    /// Coverage holes (a gap among the nodes, not a hole of the field) whose boundary cycle has
    /// at most this many nodes are filled with the Delaunay triangles of the nodes inside the
    /// cycle (nodes the surface had left out in the gap join it), so that the surface keeps
    /// only the holes that matter for routing and stays a subset of one Delaunay
    /// triangulation, whose cotan weights are never negative inside (default 12; 0 keeps every
    /// hole). A cycle around a vertex of a field hole is never filled, nor one whose fill would
    /// leave the field.
    pub fill_cycles_up_to: usize,
    /// With a field, take every Delaunay triangle of the nodes that lies in the field
    /// ([`Field::contains_triangle`]), its sides radio links or not: the planar subgraph
    /// completed to a triangulation of the field, whose holes are the field's holes and
    /// whose coverage gaps are triangulated over (their sides are carried by relay paths,
    /// [`crate::links::SurfaceLinks`]). A gap left as a hole can run beside a field hole or
    /// another gap in a corridor one triangle wide, which the conformal map squeezes
    /// exponentially and lays out folded; a gap that reaches a field hole merges with it. When
    /// false (the default), and always without a field, only the triangles whose three sides
    /// are links are taken and the gaps of up to `fill_cycles_up_to` nodes filled.
    pub complete_to_field: bool,
    /// Where triangles meet at a node in two or more separate fans (a boundary cycle that
    /// touches itself), keep the largest fan and drop the others' triangles, repeatedly
    /// (default true). When false such a node is an error ([`RouteError::Surface`] naming it).
    pub repair: bool,
}

impl Default for SurfaceOptions {
    fn default() -> Self {
        Self {
            fill_cycles_up_to: 12,
            complete_to_field: false,
            repair: true,
        }
    }
}

/// The network's triangulated surface: a connected, oriented, manifold disk with holes whose
/// vertices are nodes of the network.
#[derive(Clone, Debug)]
pub struct NetworkSurface {
    /// The surface, vertices at the nodes' positions (z = 0), triangles counter-clockwise.
    pub mesh: TriMesh,
    /// For each vertex of `mesh`, its node.
    pub node_of_vertex: Vec<u32>,
    /// For each node, its vertex in `mesh`, or [`OFF_SURFACE`].
    pub vertex_of_node: Vec<u32>,
    /// The outer boundary cycle (mesh vertices, surface on its left: counter-clockwise).
    pub outer: Vec<u32>,
    /// The holes' boundary cycles (mesh vertices, surface on the left: clockwise), in the order
    /// of `koebe_mesh::topology::Topology::boundary_loops`.
    pub holes: Vec<Vec<u32>>,
    /// Triangles dropped to make the surface a manifold, plus those of smaller components.
    pub dropped_triangles: usize,
    /// Coverage holes (cycles of the triangles with three links) filled with the Delaunay
    /// triangles inside them ([`SurfaceOptions::fill_cycles_up_to`]). With
    /// [`SurfaceOptions::complete_to_field`] the gaps are part of the surface from the start,
    /// so they leave no cycle to fill and this is usually 0: count the triangles over them in
    /// `fill_triangles`.
    pub filled_holes: usize,
    /// Triangles of the surface that need not have radio links for sides (such sides are
    /// crossed by relay paths, [`crate::links::SurfaceLinks`]). Without
    /// [`SurfaceOptions::complete_to_field`]: the triangles added by the fills of
    /// `filled_holes`. With it: every triangle of the surface with a side that is not a link,
    /// whether over a coverage gap or beside one.
    pub fill_triangles: usize,
}

impl NetworkSurface {
    /// Triangulates the network of `graph` with nodes at `positions` (#N) in `field` (or the
    /// whole plane when `None`): the Delaunay triangles whose three sides are links of `graph`
    /// and whose centroid lies in the field, made a manifold (see [`SurfaceOptions::repair`]),
    /// the largest edge-connected component kept.
    ///
    /// Fails with [`RouteError::Disconnected`] if `graph` is not connected,
    /// [`RouteError::DuplicatePosition`] for two nodes at one place, [`RouteError::Surface`] if
    /// no triangle is left, if repair is off and a node has two fans (naming it: its boundary
    /// cycle cannot be closed into a simple loop), or if the result is not a disk with holes
    /// (as `koebe_mesh` topology describes it).
    pub fn build(
        graph: &Graph,
        positions: &[[f64; 2]],
        field: Option<&Field>,
        options: &SurfaceOptions,
    ) -> Result<Self, RouteError> {
        let n = graph.node_count();
        if positions.len() != n {
            return Err(RouteError::InvalidArgument(format!(
                "{} positions for a network of {n} nodes",
                positions.len()
            )));
        }
        graph.require_connected()?;
        let delaunay = delaunay_triangles(positions)?;
        let edges = DelaunayEdges::new(&delaunay);
        let complete = options.complete_to_field && field.is_some();
        let mut triangles: Vec<[u32; 3]> = delaunay
            .iter()
            .copied()
            .filter(|t| {
                let p = t.map(|v| positions[v as usize]);
                match field {
                    Some(f) if complete => f.contains_triangle(p),
                    _ => {
                        (0..3).all(|c| graph.has_edge(t[c] as usize, t[(c + 1) % 3] as usize))
                            && field.is_none_or(|f| {
                                f.contains([
                                    (p[0][0] + p[1][0] + p[2][0]) / 3.0,
                                    (p[0][1] + p[1][1] + p[2][1]) / 3.0,
                                ])
                            })
                    }
                }
            })
            .collect();
        if complete {
            triangles = peel_encroached(triangles, positions);
        }
        let before = triangles.len();
        if triangles.is_empty() {
            return Err(RouteError::Surface(
                "no triangle of the nodes has three radio links inside the field (the network is too sparse for its range)".into(),
            ));
        }
        let surface = Self::assemble(n, triangles, positions, field, &edges, options)?;
        Ok(surface.finish(before, graph, complete))
    }

    /// The counts of a surface assembled from `before` triangles: those dropped, and with
    /// `complete` ([`SurfaceOptions::complete_to_field`]) every triangle with a side that is not
    /// a link of `graph` counted as filled.
    fn finish(mut self, before: usize, graph: &Graph, complete: bool) -> Self {
        self.dropped_triangles = before - (self.mesh.face_count() - self.fill_triangles);
        if complete {
            let nodes = &self.node_of_vertex;
            self.fill_triangles = self
                .mesh
                .triangles()
                .iter()
                .filter(|t| {
                    (0..3).any(|c| {
                        !graph.has_edge(
                            nodes[t[c] as usize] as usize,
                            nodes[t[(c + 1) % 3] as usize] as usize,
                        )
                    })
                })
                .count();
        }
        self
    }

    /// [`NetworkSurface::build`] on the given triangles (node indices): [`close_up`] with the
    /// outer cycle of largest signed area at `positions` and the small coverage holes filled
    /// with the Delaunay triangles of the nodes inside them (`delaunay`); the mesh is assembled
    /// and checked once, at the end.
    fn assemble(
        n: usize,
        triangles: Vec<[u32; 3]>,
        positions: &[[f64; 2]],
        field: Option<&Field>,
        delaunay: &DelaunayEdges,
        options: &SurfaceOptions,
    ) -> Result<Self, RouteError> {
        let closed = close_up(
            n,
            triangles,
            options,
            |cycles| cycles::outer_cycle(cycles, positions),
            |holes, on_surface, _| {
                fill_coverage_holes(holes, on_surface, positions, field, delaunay, options)
            },
        )?;
        let surface = Disk::new(n, &closed.triangles, positions)?;
        Ok(surface.into_surface(&closed))
    }

    /// Per node of the network, its point in `uv` (one per surface vertex, such as
    /// [`crate::VirtualCoordinates::uv`]), NaN off the surface; and whether it is on the
    /// surface.
    pub fn per_node(&self, uv: &[[f64; 2]]) -> (Vec<[f64; 2]>, Vec<bool>) {
        let n = self.vertex_of_node.len();
        let mut points = vec![[f64::NAN; 2]; n];
        let mut on = vec![false; n];
        for (&node, &p) in self.node_of_vertex.iter().zip(uv) {
            points[node as usize] = p;
            on[node as usize] = true;
        }
        (points, on)
    }

    /// The nodes on the surface, in increasing order.
    pub fn surface_nodes(&self) -> Vec<u32> {
        let mut nodes = self.node_of_vertex.clone();
        nodes.sort_unstable();
        nodes
    }

    /// Number of nodes on the surface.
    pub fn vertex_count(&self) -> usize {
        self.node_of_vertex.len()
    }

    /// The planar positions of the surface's vertices.
    pub fn positions(&self) -> Vec<[f64; 2]> {
        self.mesh.positions().iter().map(|p| [p[0], p[1]]).collect()
    }
}

/// Triangles closed up into a surface by [`close_up`], with what it did.
struct Closed {
    /// The triangles of the surface (node indices, counter-clockwise).
    triangles: Vec<[u32; 3]>,
    /// Triangles dropped to make it a manifold, plus those of smaller components.
    dropped_triangles: usize,
    /// Holes filled.
    filled_holes: usize,
    /// Triangles added by the fills.
    fill_triangles: usize,
}

/// `triangles` (node indices below `n`, counter-clockwise) made a manifold, the largest
/// component kept, then, until no hole has a chord, the boundary cycles found on the nodes
/// (the outer one chosen by `outer_of` among them), small holes filled by `fill` (given the
/// holes, which nodes are on the surface and the sides of the triangles; it returns the
/// triangles of the fills and the holes left open) and the triangles cut off by chords of the
/// holes dropped ([`cycles::hole_chord_regions`]). A drop leaves the surface a connected
/// manifold (every node of a cut-off side but the chord's two ends goes with it, and the ends
/// keep one fan each), so the repair is not repeated.
fn close_up(
    n: usize,
    triangles: Vec<[u32; 3]>,
    options: &SurfaceOptions,
    outer_of: impl Fn(&[Vec<u32>]) -> usize,
    mut fill: impl FnMut(&[Vec<u32>], &[bool], &cycles::Sides) -> (Vec<[u32; 3]>, Vec<Vec<u32>>),
) -> Result<Closed, RouteError> {
    let before = triangles.len();
    let mut triangles = manifold_part(n, triangles, options)?;
    let dropped_triangles = before - triangles.len();
    // Each round drops at least one triangle, so this ends.
    let (all, filled_holes, fill_triangles) = loop {
        let sides = cycles::Sides::new(n, &triangles);
        let mut holes = cycles::boundary_cycles(n, &triangles, &sides);
        if holes.is_empty() {
            break (triangles, 0, 0);
        }
        let outer = holes.remove(outer_of(&holes));
        let mut on_surface = vec![false; n];
        for t in &triangles {
            for &v in t {
                on_surface[v as usize] = true;
            }
        }
        let (fills, kept_holes) = fill(&holes, &on_surface, &sides);
        let filled = holes.len() - kept_holes.len();
        let count = fills.len();
        let mut all = triangles.clone();
        all.extend(fills);
        let all_sides = if count == 0 {
            sides
        } else {
            cycles::Sides::new(n, &all)
        };
        let chords = cycles::hole_chord_regions(&all, &all_sides, &kept_holes, &outer, n);
        if chords.is_empty() {
            break (all, filled, count);
        }
        if !options.repair {
            let [a, b, _] = all[chords[0]];
            return Err(RouteError::Surface(format!(
                "a hole's boundary cycle is joined to itself across the surface near nodes {a} and {b}: the hole cannot be made round"
            )));
        }
        let kept = triangles.len();
        let mut drop = vec![false; kept];
        for &f in chords.iter().filter(|&&f| f < kept) {
            drop[f] = true;
        }
        if !drop.contains(&true) {
            break (all, filled, count);
        }
        triangles = triangles
            .into_iter()
            .zip(drop)
            .filter(|&(_, d)| !d)
            .map(|(t, _)| t)
            .collect();
    };
    Ok(Closed {
        triangles: all,
        dropped_triangles,
        filled_holes,
        fill_triangles,
    })
}

/// `triangles` made a manifold: where a node's triangles form separate fans, those of all
/// fans but the largest dropped, repeatedly ([`SurfaceOptions::repair`]; without it such a node
/// is an error naming it), then the largest edge-connected component kept.
fn manifold_part(
    n: usize,
    mut triangles: Vec<[u32; 3]>,
    options: &SurfaceOptions,
) -> Result<Vec<[u32; 3]>, RouteError> {
    loop {
        let pinched = pinched_fans(n, &triangles);
        let Some(&(node, _)) = pinched.first() else {
            break;
        };
        if !options.repair {
            return Err(RouteError::Surface(format!(
                "the boundary cycle through node {node} cannot be closed into a simple loop: triangles meet there in {} separate fans",
                pinched_fan_count(n, &triangles, node)
            )));
        }
        let drop: std::collections::HashSet<usize> = pinched.iter().map(|&(_, f)| f).collect();
        triangles = triangles
            .into_iter()
            .enumerate()
            .filter(|(f, _)| !drop.contains(f))
            .map(|(_, t)| t)
            .collect();
    }
    let triangles = largest_component(triangles);
    if triangles.is_empty() {
        return Err(RouteError::Surface(
            "no triangle is left after the repair".into(),
        ));
    }
    Ok(triangles)
}

/// The Delaunay triangles (`delaunay`) that fill the coverage holes among `holes` (node
/// cycles, the surface on their left) of at most [`SurfaceOptions::fill_cycles_up_to`] nodes,
/// with the holes left open. A hole is filled with the triangles inside its cycle when they
/// are few (room for a few nodes the surface left out in the gap), their corners are the
/// cycle's nodes or nodes off the surface (`on_surface`), and their centroids lie in the
/// field; a cycle around a vertex of a field hole is never filled.
fn fill_coverage_holes(
    holes: &[Vec<u32>],
    on_surface: &[bool],
    positions: &[[f64; 2]],
    field: Option<&Field>,
    delaunay: &DelaunayEdges,
    options: &SurfaceOptions,
) -> (Vec<[u32; 3]>, Vec<Vec<u32>>) {
    let mut fills: Vec<[u32; 3]> = Vec::new();
    let mut open = Vec::new();
    for nodes in holes {
        let polygon: Vec<[f64; 2]> = nodes.iter().map(|&v| positions[v as usize]).collect();
        let around_field_hole = field.is_some_and(|f| {
            f.holes()
                .iter()
                .flatten()
                .any(|&p| inside_polygon(&polygon, p))
        });
        let inside = if around_field_hole || nodes.len() > options.fill_cycles_up_to {
            None
        } else {
            delaunay.inside(nodes, 4 * nodes.len() + 32)
        };
        let cycle_nodes: std::collections::HashSet<u32> = nodes.iter().copied().collect();
        let fits = |inside: &[[u32; 3]]| {
            inside.iter().all(|t| {
                let p = t.map(|v| positions[v as usize]);
                t.iter()
                    .all(|&v| cycle_nodes.contains(&v) || !on_surface[v as usize])
                    && field.is_none_or(|f| {
                        f.contains([
                            (p[0][0] + p[1][0] + p[2][0]) / 3.0,
                            (p[0][1] + p[1][1] + p[2][1]) / 3.0,
                        ])
                    })
            })
        };
        match inside {
            Some(inside) if fits(&inside) => fills.extend(inside),
            _ => open.push(nodes.clone()),
        }
    }
    (fills, open)
}

/// Whether `p` is inside the polygon `ring` (even-odd rule).
fn inside_polygon(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let m = ring.len();
    for k in 0..m {
        let (a, b) = (ring[k], ring[(k + 1) % m]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// For every node whose triangles form two or more fans, the triangles of all its fans but the
/// largest, as `(node, triangle)`, by node.
fn pinched_fans(n: usize, triangles: &[[u32; 3]]) -> Vec<(usize, usize)> {
    let stars = stars(n, triangles);
    let mut out = Vec::new();
    for (v, star) in stars.iter().enumerate() {
        let fans = fans_of(v as u32, star, triangles);
        if fans.len() > 1 {
            let largest = (0..fans.len()).max_by_key(|&k| fans[k].len()).unwrap_or(0);
            for (k, fan) in fans.iter().enumerate() {
                if k != largest {
                    out.extend(fan.iter().map(|&f| (v, f)));
                }
            }
        }
    }
    out
}

fn pinched_fan_count(n: usize, triangles: &[[u32; 3]], node: usize) -> usize {
    fans_of(node as u32, &stars(n, triangles)[node], triangles).len()
}

fn stars(n: usize, triangles: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let mut stars = vec![Vec::new(); n];
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            stars[v as usize].push(f);
        }
    }
    stars
}

/// The fans of `v`: its triangles grouped by chains of shared edges around `v` (each
/// counter-clockwise triangle `(v, a, b)` links `a` to `b`).
fn fans_of(v: u32, star: &[usize], triangles: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let link: Vec<(u32, u32, usize)> = star
        .iter()
        .map(|&f| {
            let t = triangles[f];
            let c = t.iter().position(|&w| w == v).unwrap_or(0);
            (t[(c + 1) % 3], t[(c + 2) % 3], f)
        })
        .collect();
    let next: HashMap<u32, usize> = link.iter().enumerate().map(|(k, l)| (l.0, k)).collect();
    let has_pred: std::collections::HashSet<u32> = link.iter().map(|l| l.1).collect();
    let mut used = vec![false; link.len()];
    let mut fans = Vec::new();
    // Open fans start where a link edge has no predecessor; what is left is one closed fan.
    let starts = (0..link.len()).filter(|&k| !has_pred.contains(&link[k].0));
    for start in starts.chain(0..link.len()) {
        if used[start] {
            continue;
        }
        let mut fan = Vec::new();
        let mut k = start;
        while !used[k] {
            used[k] = true;
            fan.push(link[k].2);
            match next.get(&link[k].1) {
                Some(&m) => k = m,
                None => break,
            }
        }
        fans.push(fan);
    }
    fans
}

/// The triangles of the largest component, two triangles connected when they share an edge.
fn largest_component(triangles: Vec<[u32; 3]>) -> Vec<[u32; 3]> {
    let mut by_edge: HashMap<[u32; 2], Vec<usize>> = HashMap::with_capacity(3 * triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            by_edge.entry([a.min(b), a.max(b)]).or_default().push(f);
        }
    }
    let mut label = vec![usize::MAX; triangles.len()];
    let mut sizes = Vec::new();
    for root in 0..triangles.len() {
        if label[root] != usize::MAX {
            continue;
        }
        let c = sizes.len();
        label[root] = c;
        let mut stack = vec![root];
        let mut size = 0;
        while let Some(f) = stack.pop() {
            size += 1;
            let t = triangles[f];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                for &g in &by_edge[&[a.min(b), a.max(b)]] {
                    if label[g] == usize::MAX {
                        label[g] = c;
                        stack.push(g);
                    }
                }
            }
        }
        sizes.push(size);
    }
    let best = (0..sizes.len())
        .max_by_key(|&c| (sizes[c], usize::MAX - c))
        .unwrap_or(0);
    triangles
        .into_iter()
        .zip(label)
        .filter(|&(_, l)| l == best)
        .map(|(t, _)| t)
        .collect()
}

/// A surface checked to be a disk with holes, its vertices numbered, its cycles found.
struct Disk {
    mesh: TriMesh,
    node_of_vertex: Vec<u32>,
    vertex_of_node: Vec<u32>,
    outer: Vec<u32>,
    holes: Vec<Vec<u32>>,
}

impl Disk {
    /// The surface of `triangles` (node indices, counter-clockwise) with vertices at the nodes'
    /// `positions`; the outer cycle is the one of largest signed area. Fails with
    /// [`RouteError::Surface`] unless it is a connected oriented manifold disk with holes.
    fn new(n: usize, triangles: &[[u32; 3]], positions: &[[f64; 2]]) -> Result<Self, RouteError> {
        let mut vertex_of_node = vec![OFF_SURFACE; n];
        let mut node_of_vertex = Vec::new();
        for t in triangles {
            for &v in t {
                if vertex_of_node[v as usize] == OFF_SURFACE {
                    vertex_of_node[v as usize] = node_of_vertex.len() as u32;
                    node_of_vertex.push(v);
                }
            }
        }
        let points: Vec<[f64; 2]> = node_of_vertex
            .iter()
            .map(|&v| positions[v as usize])
            .collect();
        let local: Vec<[u32; 3]> = triangles
            .iter()
            .map(|t| t.map(|v| vertex_of_node[v as usize]))
            .collect();
        let mesh = TriMesh::from_planar(&points, local)?;
        let topology = Topology::new(&mesh)?;
        let disk_with_holes = topology.manifold
            && topology.consistently_oriented
            && topology.components == 1
            && topology.genus == Some(0)
            && !topology.boundary_loops.is_empty();
        if !disk_with_holes {
            return Err(RouteError::Surface(format!(
                "not a disk with holes: {}",
                topology.describe()
            )));
        }
        let mut holes = topology.boundary_loops;
        let outer = holes.remove(cycles::outer_cycle(&holes, &points));
        Ok(Self {
            mesh,
            node_of_vertex,
            vertex_of_node,
            outer,
            holes,
        })
    }
}

impl Disk {
    /// The network surface of this disk, closed up as `closed` says.
    fn into_surface(self, closed: &Closed) -> NetworkSurface {
        NetworkSurface {
            mesh: self.mesh,
            node_of_vertex: self.node_of_vertex,
            vertex_of_node: self.vertex_of_node,
            outer: self.outer,
            holes: self.holes,
            dropped_triangles: closed.dropped_triangles,
            filled_holes: closed.filled_holes,
            fill_triangles: closed.fill_triangles,
        }
    }
}

/// The counter-clockwise Delaunay triangles of the nodes, found by their directed edges.
pub(crate) struct DelaunayEdges<'a> {
    triangles: &'a [[u32; 3]],
    /// `(a, b)` to the triangle with the directed edge from `a` to `b`.
    by_edge: HashMap<(u32, u32), u32>,
}

impl<'a> DelaunayEdges<'a> {
    /// Indexes `triangles` (counter-clockwise, node indices).
    pub(crate) fn new(triangles: &'a [[u32; 3]]) -> Self {
        let mut by_edge = HashMap::with_capacity(3 * triangles.len());
        for (f, t) in triangles.iter().enumerate() {
            for c in 0..3 {
                by_edge.insert((t[c], t[(c + 1) % 3]), f as u32);
            }
        }
        Self { triangles, by_edge }
    }

    /// The triangles inside the closed cycle `cycle` of Delaunay edges (nodes, the region on
    /// its right): those reached from the cycle's edges without crossing it. `None` if more
    /// than `limit` are reached or the region is not bounded by the cycle (it reaches the
    /// convex hull).
    pub(crate) fn inside(&self, cycle: &[u32], limit: usize) -> Option<Vec<[u32; 3]>> {
        let m = cycle.len();
        let sides: std::collections::HashSet<(u32, u32)> = (0..m)
            .map(|k| {
                let (a, b) = (cycle[k], cycle[(k + 1) % m]);
                (a.min(b), a.max(b))
            })
            .collect();
        let mut found: Vec<u32> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for k in 0..m {
            let f = *self.by_edge.get(&(cycle[(k + 1) % m], cycle[k]))?;
            if seen.insert(f) {
                found.push(f);
            }
        }
        let mut next = 0;
        while next < found.len() {
            if found.len() > limit {
                return None;
            }
            let t = self.triangles[found[next] as usize];
            next += 1;
            for c in 0..3 {
                let (a, b) = (t[c], t[(c + 1) % 3]);
                if sides.contains(&(a.min(b), a.max(b))) {
                    continue;
                }
                let g = *self.by_edge.get(&(b, a))?;
                if seen.insert(g) {
                    found.push(g);
                }
            }
        }
        Some(found.iter().map(|&f| self.triangles[f as usize]).collect())
    }
}

#[cfg(test)]
mod tests;
