//! The edges of the virtual layout's constrained Delaunay triangulation that are not radio
//! links, each carried by a shortest relay path of radio links.
//!
//! Greedy forwarding never gets stuck on a Delaunay triangulation (Bose and Morin, "Online
//! routing in triangulations", 1999): the neighbour across the triangle that the segment to the
//! target leaves through is closer. The surface laid out in the circle domain is a
//! triangulation of it but not a Delaunay one: where the map compresses a corridor, a thin
//! triangle can hide a target from a node a hundredth of the domain away. Its constrained
//! Delaunay triangulation (the hole and outer cycles kept as constraints, the holes left out)
//! joins such nodes; so do the fills of small coverage holes
//! ([`crate::SurfaceOptions::fill_cycles_up_to`]), whose sides need not be links either. A
//! packet handed across one of these edges goes by its relay path, every hop of which is a
//! radio link, and the relays count in its hops and in the load.

use crate::radio::Graph;
use crate::surface::NetworkSurface;
use koebe_discrete::delaunay::constrained_delaunay;
use std::collections::{HashMap, VecDeque};

/// Per node, its surface neighbours that are not radio neighbours, with the relay nodes
/// between (compressed rows).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SurfaceLinks {
    offsets: Vec<u32>,
    /// `(neighbour, first relay, end of relays)` into `relays`.
    entries: Vec<(u32, u32, u32)>,
    relays: Vec<u32>,
    /// Whether the edges are those of the layout's constrained Delaunay triangulation (else
    /// of the surface).
    delaunay: bool,
}

impl SurfaceLinks {
    /// The links of `surface` over the network `graph` (connected, as
    /// [`NetworkSurface::build`] requires) with the surface's vertices at `uv` (the virtual
    /// layout, #V): for each edge `uw` of the constrained Delaunay triangulation of `uv` in
    /// the domain bounded by the surface's cycles that is not a radio link, a shortest path of
    /// radio links from `u` to `w` (breadth first, the lower index first among equally short
    /// ones), its inner nodes stored in both directions. Where the cycles cannot be
    /// constrained (they cross in `uv`) or `uv` has coincident points, the edges of the
    /// surface itself are taken instead.
    pub fn new(surface: &NetworkSurface, graph: &Graph, uv: &[[f64; 2]]) -> Self {
        let n = graph.node_count();
        let delaunay = layout_delaunay(surface, uv);
        let is_delaunay = delaunay.is_some();
        let triangles = delaunay.unwrap_or_else(|| surface.mesh.triangles().to_vec());
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for t in &triangles {
            for c in 0..3 {
                let (a, b) = (
                    surface.node_of_vertex[t[c] as usize],
                    surface.node_of_vertex[t[(c + 1) % 3] as usize],
                );
                let (a, b) = (a.min(b), a.max(b));
                if !graph.has_edge(a as usize, b as usize) {
                    pairs.push((a, b));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut per_node: Vec<Vec<(u32, Vec<u32>)>> = vec![Vec::new(); n];
        for &(a, b) in &pairs {
            let Some(path) = shortest_path(graph, a, b) else {
                continue;
            };
            let inner = path[1..path.len() - 1].to_vec();
            let mut back = inner.clone();
            back.reverse();
            per_node[a as usize].push((b, inner));
            per_node[b as usize].push((a, back));
        }
        let mut links = Self {
            offsets: Vec::with_capacity(n + 1),
            entries: Vec::with_capacity(2 * pairs.len()),
            relays: Vec::new(),
            delaunay: is_delaunay,
        };
        links.offsets.push(0);
        for mut list in per_node {
            list.sort_unstable_by_key(|(w, _)| *w);
            for (w, inner) in list {
                let start = links.relays.len() as u32;
                links.relays.extend(inner);
                links.entries.push((w, start, links.relays.len() as u32));
            }
            links.offsets.push(links.entries.len() as u32);
        }
        links
    }

    /// Whether the edges are those of the layout's constrained Delaunay triangulation; `false`
    /// when the surface's own edges were taken.
    pub fn is_delaunay(&self) -> bool {
        self.delaunay
    }

    /// Number of edges carried by relay paths.
    pub fn count(&self) -> usize {
        self.entries.len() / 2
    }

    /// The linked neighbours of node `v` by increasing index, each with its relay nodes from
    /// `v` to it (none for a node without such links or out of range).
    pub fn of(&self, v: usize) -> impl Iterator<Item = (u32, &[u32])> + '_ {
        let range = match (self.offsets.get(v), self.offsets.get(v + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        };
        self.entries[range]
            .iter()
            .map(|&(w, a, b)| (w, &self.relays[a as usize..b as usize]))
    }
}

/// The constrained Delaunay triangulation of the surface's vertices at `uv` in the domain
/// bounded by its outer cycle and its holes, as triangles of surface vertices; `None` if it
/// cannot be built or leaves a vertex out.
fn layout_delaunay(surface: &NetworkSurface, uv: &[[f64; 2]]) -> Option<Vec<[u32; 3]>> {
    let nv = surface.vertex_count();
    let mut on_cycle = vec![false; nv];
    let mut input: Vec<u32> = Vec::with_capacity(nv);
    let mut loops = Vec::with_capacity(1 + surface.holes.len());
    for cycle in std::iter::once(&surface.outer).chain(&surface.holes) {
        loops.push(cycle.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>());
        for &v in cycle {
            on_cycle[v as usize] = true;
            input.push(v);
        }
    }
    let inner: Vec<u32> = (0..nv as u32).filter(|&v| !on_cycle[v as usize]).collect();
    let points: Vec<[f64; 2]> = inner.iter().map(|&v| uv[v as usize]).collect();
    input.extend(inner);
    let cdt = constrained_delaunay(&loops, &points, None).ok()?;
    if cdt.points.len() != nv {
        return None;
    }
    let vertex: Vec<u32> = cdt
        .source
        .iter()
        .map(|s| s.map(|i| input[i as usize]))
        .collect::<Option<_>>()?;
    Some(
        cdt.triangles
            .iter()
            .map(|t| t.map(|v| vertex[v as usize]))
            .collect(),
    )
}

/// A shortest path of links from `a` to `b` in `graph` (both ends included), breadth first
/// with neighbours in increasing order; `None` if `b` cannot be reached.
fn shortest_path(graph: &Graph, a: u32, b: u32) -> Option<Vec<u32>> {
    let mut parent: HashMap<u32, u32> = HashMap::from([(a, a)]);
    let mut queue = VecDeque::from([a]);
    while let Some(v) = queue.pop_front() {
        if v == b {
            let mut path = vec![b];
            let mut x = b;
            while x != a {
                x = parent[&x];
                path.push(x);
            }
            path.reverse();
            return Some(path);
        }
        for &w in graph.neighbors(v as usize) {
            if let std::collections::hash_map::Entry::Vacant(e) = parent.entry(w) {
                e.insert(v);
                queue.push_back(w);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::SurfaceOptions;

    #[test]
    fn a_filled_gap_is_crossed_by_its_shortest_relay_path() {
        // A 4 x 4 grid (slightly perturbed) linked within 1.5 but for the two diagonals of the
        // centre cell: that cell is a coverage hole of four nodes, filled by two Delaunay
        // triangles whose shared side is not a link; it is carried by a two-hop path.
        let positions: Vec<[f64; 2]> = (0..16)
            .map(|i| {
                let (x, y) = ((i % 4) as f64, (i / 4) as f64);
                [
                    x + 0.01 * (i * i % 7) as f64,
                    y + 0.013 * (i * 3 % 5) as f64,
                ]
            })
            .collect();
        let centre = [[5, 10], [6, 9]];
        let mut edges = Vec::new();
        for a in 0..16u32 {
            for b in a + 1..16 {
                let (p, q) = (positions[a as usize], positions[b as usize]);
                if (p[0] - q[0]).hypot(p[1] - q[1]) <= 1.5 && !centre.contains(&[a, b]) {
                    edges.push([a, b]);
                }
            }
        }
        let graph = Graph::from_edges(16, &edges).unwrap();
        let surface =
            NetworkSurface::build(&graph, &positions, None, &SurfaceOptions::default()).unwrap();
        assert_eq!(surface.filled_holes, 1);
        assert!(surface.holes.is_empty());
        let links = SurfaceLinks::new(&surface, &graph, &surface.positions());
        assert_eq!(links.count(), 1);
        assert!(links.is_delaunay());
        let (from, to, relays) = (0..16)
            .find_map(|v| links.of(v).next().map(|(w, r)| (v, w as usize, r.to_vec())))
            .unwrap();
        assert!(centre.contains(&[from as u32, to as u32]), "{from} {to}");
        assert_eq!(relays.len(), 1);
        let r = relays[0] as usize;
        assert!(graph.has_edge(from, r) && graph.has_edge(r, to));
        // The way back has the same relay.
        let back: Vec<(u32, Vec<u32>)> = links.of(to).map(|(x, p)| (x, p.to_vec())).collect();
        assert_eq!(back, vec![(from as u32, vec![r as u32])]);
    }
}
