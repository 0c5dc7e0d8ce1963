//! Packet routing on a network: greedy forwarding on any coordinates (true positions, virtual
//! coordinates), GPSR face routing on a planar subgraph, and the per-method statistics (delivery,
//! hop stretch against breadth-first shortest paths, per-node load).

use crate::links::SurfaceLinks;
use crate::radio::Graph;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;

/// One packet: from `source` to `target` (node indices).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Packet {
    /// The node that sends.
    pub source: u32,
    /// The node it is for.
    pub target: u32,
}

/// The walk of one packet: the nodes visited, the source first; delivered when the last is the
/// target.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Route {
    /// Whether the packet reached its target.
    pub delivered: bool,
    /// The nodes visited in order, the source first.
    pub path: Vec<u32>,
}

impl Route {
    /// Hops taken (`path.len() - 1`).
    pub fn hops(&self) -> usize {
        self.path.len().saturating_sub(1)
    }

    /// The Euclidean length of the path at `positions`.
    pub fn length(&self, positions: &[[f64; 2]]) -> f64 {
        self.path
            .windows(2)
            .map(|w| distance(positions[w[0] as usize], positions[w[1] as usize]))
            .sum()
    }
}

/// `count` packets between distinct nodes drawn uniformly (with replacement) from `eligible`
/// (node indices, at least two), by a ChaCha8 generator seeded with `seed`.
pub fn sample_packets(eligible: &[u32], count: usize, seed: u64) -> Vec<Packet> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if eligible.len() < 2 {
        return Vec::new();
    }
    (0..count)
        .map(|_| {
            let s = rng.random_range(0..eligible.len());
            let mut t = rng.random_range(0..eligible.len() - 1);
            if t >= s {
                t += 1;
            }
            Packet {
                source: eligible[s],
                target: eligible[t],
            }
        })
        .collect()
}

/// Euclidean distance.
pub(crate) fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Greedy forwarding (Finn 1987): each node hands the packet to its neighbour closest to the
/// target in `coords` (#N), among the neighbours with `usable[w]` (all when `None`), if that one
/// is strictly closer than itself; otherwise the packet is stuck. Ties go to the lower index.
/// For many packets on the same coordinates, [`GreedyRouter`] is faster.
pub fn greedy_route(
    graph: &Graph,
    coords: &[[f64; 2]],
    usable: Option<&[bool]>,
    packet: Packet,
) -> Route {
    greedy_walk(
        packet,
        coords[packet.source as usize],
        coords[packet.target as usize],
        |v| {
            graph
                .neighbors(v)
                .iter()
                .filter(move |&&w| usable.is_none_or(|u| u[w as usize]))
                .map(|&w| (w, coords[w as usize], DIRECT))
        },
        |_| &[],
    )
}

/// The relay tag of a direct radio link in [`GreedyRouter`].
const DIRECT: u32 = u32::MAX;

/// Greedy forwarding ([`greedy_route`]) on fixed coordinates, with each node's usable
/// neighbours and their coordinates side by side in one array (compressed rows), so that a hop
/// reads one contiguous run of memory. With [`GreedyRouter::with_links`] the surface's edges
/// that are not radio links are neighbours too, crossed by their relay paths.
#[derive(Clone, Debug)]
pub struct GreedyRouter {
    offsets: Vec<u32>,
    /// `(neighbour, its point, DIRECT or the index of its relay run in relay_runs)`.
    neighbors: Vec<(u32, [f64; 2], u32)>,
    relay_runs: Vec<(u32, u32)>,
    relays: Vec<u32>,
    coords: Vec<[f64; 2]>,
}

impl GreedyRouter {
    /// The router of `graph` at `coords` (#N), keeping the neighbours with `usable[w]` (all
    /// when `None`).
    pub fn new(graph: &Graph, coords: &[[f64; 2]], usable: Option<&[bool]>) -> Self {
        Self::build(graph, coords, usable, None)
    }

    /// [`GreedyRouter::new`] with the linked surface neighbours of `links` as candidates too
    /// (among the usable ones): a packet handed to one goes through its relays, which count as
    /// hops.
    pub fn with_links(
        graph: &Graph,
        coords: &[[f64; 2]],
        usable: Option<&[bool]>,
        links: &SurfaceLinks,
    ) -> Self {
        Self::build(graph, coords, usable, Some(links))
    }

    fn build(
        graph: &Graph,
        coords: &[[f64; 2]],
        usable: Option<&[bool]>,
        links: Option<&SurfaceLinks>,
    ) -> Self {
        let n = graph.node_count();
        let ok = |w: u32| usable.is_none_or(|u| u[w as usize]);
        let mut offsets = Vec::with_capacity(n + 1);
        let mut neighbors = Vec::with_capacity(2 * graph.edge_count());
        let mut relay_runs = Vec::new();
        let mut relays = Vec::new();
        offsets.push(0);
        for v in 0..n {
            let start = neighbors.len();
            neighbors.extend(
                graph
                    .neighbors(v)
                    .iter()
                    .filter(|&&w| ok(w))
                    .map(|&w| (w, coords[w as usize], DIRECT)),
            );
            if let Some(links) = links {
                for (w, path) in links.of(v).filter(|&(w, _)| ok(w)) {
                    let first = relays.len() as u32;
                    relays.extend_from_slice(path);
                    relay_runs.push((first, relays.len() as u32));
                    neighbors.push((w, coords[w as usize], relay_runs.len() as u32 - 1));
                }
                // By increasing index, so that ties go to the lower one as in greedy_route.
                neighbors[start..].sort_by_key(|e| e.0);
            }
            offsets.push(neighbors.len() as u32);
        }
        Self {
            offsets,
            neighbors,
            relay_runs,
            relays,
            coords: coords.to_vec(),
        }
    }

    /// The greedy walk of `packet`, as [`greedy_route`].
    pub fn route(&self, packet: Packet) -> Route {
        let goal = self.coords[packet.target as usize];
        greedy_walk(
            packet,
            self.coords[packet.source as usize],
            goal,
            |v| {
                self.neighbors[self.offsets[v] as usize..self.offsets[v + 1] as usize]
                    .iter()
                    .copied()
            },
            |run| {
                let (a, b) = self.relay_runs[run as usize];
                &self.relays[a as usize..b as usize]
            },
        )
    }
}

/// The greedy walk of `packet` from its source at `start` toward `goal`, the target's point,
/// with `candidates(v)` the neighbours of `v`, their points and relay tags, by increasing
/// index: squared distances compared, the first of equally close neighbours taken; a tag other
/// than `DIRECT` names the relay nodes `relays(tag)` walked through on the way.
fn greedy_walk<'r, I: Iterator<Item = (u32, [f64; 2], u32)>>(
    packet: Packet,
    start: [f64; 2],
    goal: [f64; 2],
    candidates: impl Fn(usize) -> I,
    relays: impl Fn(u32) -> &'r [u32],
) -> Route {
    let squared = |p: [f64; 2]| (p[0] - goal[0]).powi(2) + (p[1] - goal[1]).powi(2);
    let mut v = packet.source as usize;
    let mut path = vec![packet.source];
    let mut here = squared(start);
    while v != packet.target as usize {
        let mut best: Option<(f64, u32, u32)> = None;
        for (w, p, tag) in candidates(v) {
            let d = squared(p);
            if d < here && best.is_none_or(|(bd, _, _)| d < bd) {
                best = Some((d, w, tag));
            }
        }
        let Some((d, w, tag)) = best else {
            return Route {
                delivered: false,
                path,
            };
        };
        if tag != DIRECT {
            path.extend_from_slice(relays(tag));
        }
        here = d;
        v = w as usize;
        path.push(w);
    }
    Route {
        delivered: true,
        path,
    }
}

/// A planar graph with each node's neighbours sorted by angle (counter-clockwise from the
/// positive x axis), for face routing.
#[derive(Clone, Debug)]
pub struct PlanarRouter {
    /// Per node, its planar neighbours and their angles, counter-clockwise.
    rotation: Vec<Vec<(f64, u32)>>,
    edge_count: usize,
}

impl PlanarRouter {
    /// Sorts the neighbours of `planar` (a plane graph at `positions`) by angle.
    pub fn new(planar: &Graph, positions: &[[f64; 2]]) -> Self {
        let rotation = (0..planar.node_count())
            .into_par_iter()
            .map(|v| {
                let p = positions[v];
                let mut r: Vec<(f64, u32)> = planar
                    .neighbors(v)
                    .iter()
                    .map(|&w| {
                        let q = positions[w as usize];
                        ((q[1] - p[1]).atan2(q[0] - p[0]), w)
                    })
                    .collect();
                r.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                r
            })
            .collect();
        Self {
            rotation,
            edge_count: planar.edge_count(),
        }
    }

    /// The neighbour of `v` next counter-clockwise after the direction `angle` (strictly), or
    /// `None` if `v` has no planar neighbour.
    fn next_ccw(&self, v: usize, angle: f64) -> Option<u32> {
        let r = &self.rotation[v];
        let k = r.partition_point(|&(a, _)| a <= angle);
        r.get(k).or(r.first()).map(|&(_, w)| w)
    }
}

/// GPSR (Karp and Kung 2000; GFG, Bose, Morin, Stojmenovic, Urrutia 2001): greedy forwarding on
/// the true positions over all links of `graph`; at a node with no closer neighbour, perimeter
/// mode on the planar subgraph of `planar` by the right-hand rule, changing face where an edge
/// crosses the segment from the point of entry to the target closer to the target, back to greedy
/// at a node closer than the point of entry. Delivers on a connected planar subgraph; a packet
/// that comes back to the first edge of a face, or exceeds `4 E + N` hops, is stuck.
pub fn gpsr_route(
    graph: &Graph,
    planar: &PlanarRouter,
    positions: &[[f64; 2]],
    packet: Packet,
) -> Route {
    let t = packet.target as usize;
    let goal = positions[t];
    let mut v = packet.source as usize;
    let mut path = vec![packet.source];
    let limit = 4 * planar.edge_count + graph.node_count();
    // Perimeter state: entry point Lp, the point Lf where the current face was entered, the
    // first edge of the current face, and the previous node.
    let mut perimeter: Option<Perimeter> = None;
    while v != t {
        if path.len() > limit {
            return Route {
                delivered: false,
                path,
            };
        }
        // A neighbour that is the target takes the packet, whatever the mode.
        if graph.has_edge(v, t) {
            path.push(packet.target);
            break;
        }
        let here = distance(positions[v], goal);
        if let Some((lp, _, _, _)) = perimeter {
            if here < distance(lp, goal) {
                perimeter = None;
            }
        }
        let next = match perimeter {
            None => {
                let mut best: Option<(f64, usize)> = None;
                for &w in graph.neighbors(v) {
                    let d = distance(positions[w as usize], goal);
                    if d < here && best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, w as usize));
                    }
                }
                match best {
                    Some((_, w)) => w,
                    None => {
                        // Enter perimeter mode: the first edge counter-clockwise from v -> D.
                        let p = positions[v];
                        let angle = (goal[1] - p[1]).atan2(goal[0] - p[0]);
                        let Some(w) = planar.next_ccw(v, angle) else {
                            return Route {
                                delivered: false,
                                path,
                            };
                        };
                        let mut lf = p;
                        let w = face_change(planar, positions, v, w as usize, p, goal, &mut lf);
                        perimeter = Some((p, lf, (v, w), v));
                        w
                    }
                }
            }
            Some((lp, mut lf, mut first, prev)) => {
                let p = positions[v];
                let q = positions[prev];
                let Some(w) = planar.next_ccw(v, (q[1] - p[1]).atan2(q[0] - p[0])) else {
                    return Route {
                        delivered: false,
                        path,
                    };
                };
                let before = lf;
                let w = face_change(planar, positions, v, w as usize, lp, goal, &mut lf);
                if lf != before {
                    first = (v, w);
                } else if (v, w) == first {
                    return Route {
                        delivered: false,
                        path,
                    };
                }
                perimeter = Some((lp, lf, first, prev));
                w
            }
        };
        if let Some(state) = perimeter.as_mut() {
            state.3 = v;
        }
        v = next;
        path.push(v as u32);
    }
    Route {
        delivered: true,
        path,
    }
}

/// GPSR's perimeter state: the entry point `Lp`, the point `Lf` where the current face was
/// entered, the first edge of the current face, and the previous node.
type Perimeter = ([f64; 2], [f64; 2], (usize, usize), usize);

/// GPSR's face change: while the edge `(v, w)` crosses the segment `lp -> goal` at a point
/// closer to the goal than `lf`, move `lf` there and turn to the next edge counter-clockwise
/// about `v`. Returns the edge's far end.
fn face_change(
    planar: &PlanarRouter,
    positions: &[[f64; 2]],
    v: usize,
    mut w: usize,
    lp: [f64; 2],
    goal: [f64; 2],
    lf: &mut [f64; 2],
) -> usize {
    let p = positions[v];
    for _ in 0..planar.rotation[v].len() {
        let q = positions[w];
        match segment_intersection(p, q, lp, goal) {
            Some(i) if distance(i, goal) < distance(*lf, goal) && distance(i, p) > 0.0 => {
                *lf = i;
                let angle = (q[1] - p[1]).atan2(q[0] - p[0]);
                match planar.next_ccw(v, angle) {
                    Some(n) => w = n as usize,
                    None => break,
                }
            }
            _ => break,
        }
    }
    w
}

/// The crossing point of segments `ab` and `cd`, if they cross (endpoints included).
fn segment_intersection(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<[f64; 2]> {
    let r = [b[0] - a[0], b[1] - a[1]];
    let s = [d[0] - c[0], d[1] - c[1]];
    let den = r[0] * s[1] - r[1] * s[0];
    if den == 0.0 {
        return None;
    }
    let ac = [c[0] - a[0], c[1] - a[1]];
    let t = (ac[0] * s[1] - ac[1] * s[0]) / den;
    let u = (ac[0] * r[1] - ac[1] * r[0]) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u))
        .then(|| [a[0] + t * r[0], a[1] + t * r[1]])
}

/// Breadth-first hop distance of every packet (`u32::MAX` if unreachable), one search per
/// distinct source, the searches in parallel.
pub fn shortest_hops(graph: &Graph, packets: &[Packet]) -> Vec<u32> {
    let mut sources: Vec<u32> = packets.iter().map(|p| p.source).collect();
    sources.sort_unstable();
    sources.dedup();
    let index: HashMap<u32, usize> = sources.iter().enumerate().map(|(k, &s)| (s, k)).collect();
    let mut targets: Vec<Vec<(usize, u32)>> = vec![Vec::new(); sources.len()];
    for (k, p) in packets.iter().enumerate() {
        targets[index[&p.source]].push((k, p.target));
    }
    let found: Vec<Vec<(usize, u32)>> = sources
        .par_iter()
        .zip(&targets)
        .map(|(&s, ts)| {
            let d = graph.hop_distances(s as usize);
            ts.iter().map(|&(k, t)| (k, d[t as usize])).collect()
        })
        .collect();
    let mut hops = vec![u32::MAX; packets.len()];
    for (k, d) in found.into_iter().flatten() {
        hops[k] = d;
    }
    hops
}

/// What one routing method achieved on a set of packets.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodStats {
    /// Packets sent.
    pub packets: usize,
    /// Fraction delivered.
    pub delivery_rate: f64,
    /// Mean over delivered packets of hops / shortest hops.
    pub stretch_mean: f64,
    /// Largest hops / shortest hops of a delivered packet.
    pub stretch_max: f64,
    /// Mean hops of a delivered packet.
    pub hops_mean: f64,
    /// Mean Euclidean path length of a delivered packet (true positions).
    pub length_mean: f64,
    /// Most packets that passed through one node (every node of a walk counted, ends
    /// included; delivered and stuck packets alike).
    pub load_max: u64,
    /// Mean load over all nodes.
    pub load_mean: f64,
}

/// The statistics of `routes` (one per packet, shortest hop counts `shortest`) on a network of
/// `node_count` nodes at `positions`; also returns the per-node load.
pub fn method_stats(
    routes: &[Route],
    shortest: &[u32],
    positions: &[[f64; 2]],
    node_count: usize,
) -> (MethodStats, Vec<u64>) {
    let mut load = vec![0u64; node_count];
    for r in routes {
        for &v in &r.path {
            load[v as usize] += 1;
        }
    }
    let delivered: Vec<(usize, &Route)> = routes
        .iter()
        .enumerate()
        .filter(|(_, r)| r.delivered)
        .collect();
    let m = delivered.len().max(1) as f64;
    let stretch: Vec<f64> = delivered
        .iter()
        .filter(|(k, _)| shortest[*k] > 0 && shortest[*k] != u32::MAX)
        .map(|(k, r)| r.hops() as f64 / shortest[*k] as f64)
        .collect();
    let stats = MethodStats {
        packets: routes.len(),
        delivery_rate: delivered.len() as f64 / routes.len().max(1) as f64,
        stretch_mean: stretch.iter().sum::<f64>() / stretch.len().max(1) as f64,
        stretch_max: stretch.iter().copied().fold(0.0, f64::max),
        hops_mean: delivered.iter().map(|(_, r)| r.hops() as f64).sum::<f64>() / m,
        length_mean: delivered
            .iter()
            .map(|(_, r)| r.length(positions))
            .sum::<f64>()
            / m,
        load_max: load.iter().copied().max().unwrap_or(0),
        load_mean: load.iter().sum::<u64>() as f64 / node_count.max(1) as f64,
    };
    (stats, load)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{delaunay_triangles, planar_subgraph, Planarization};
    use crate::radio::{radio_graph, RadioModel};

    #[test]
    fn greedy_on_a_path_and_stuck_at_a_dead_end() {
        // 0 - 1 - 2 in a line and 3 reached from 2 only: greedy from 0 to 3 is stuck at 0, whose
        // only way to 3 leads away from it; GPSR walks the face.
        let coords = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [-0.5, 1.0]];
        let g = Graph::from_edges(4, &[[0, 1], [1, 2], [2, 3]]).unwrap();
        let r = greedy_route(
            &g,
            &coords,
            None,
            Packet {
                source: 0,
                target: 2,
            },
        );
        assert!(r.delivered && r.path == vec![0, 1, 2]);
        let r = greedy_route(
            &g,
            &coords,
            None,
            Packet {
                source: 0,
                target: 3,
            },
        );
        assert!(!r.delivered && r.path == vec![0]);
        let r = gpsr_route(
            &g,
            &PlanarRouter::new(&g, &coords),
            &coords,
            Packet {
                source: 0,
                target: 3,
            },
        );
        assert!(r.delivered && r.path == vec![0, 1, 2, 3], "{:?}", r.path);
    }

    #[test]
    fn gpsr_delivers_around_a_wall_where_greedy_fails() {
        // A grid with a missing vertical strip except at the top: greedy toward the far side
        // gets stuck at the wall, GPSR walks around it.
        let mut pts = Vec::new();
        for i in 0..15 {
            for j in 0..10 {
                if i == 7 && j < 8 {
                    continue;
                }
                pts.push([i as f64 + 0.01 * ((i * 7 + j * 3) % 5) as f64, j as f64]);
            }
        }
        let g = radio_graph(&pts, 1.2, RadioModel::UnitDisk, 0).unwrap();
        let t = delaunay_triangles(&pts).unwrap();
        let planar = planar_subgraph(&g, &pts, &t, Planarization::Gabriel);
        let router = PlanarRouter::new(&planar, &pts);
        let n = pts.len() as u32;
        let packets = sample_packets(&(0..n).collect::<Vec<_>>(), 400, 5);
        let mut greedy_fail = 0;
        // The router with contiguous neighbour arrays walks exactly as the plain rule, with
        // and without a mask of usable nodes.
        let mask: Vec<bool> = (0..pts.len()).map(|v| v % 7 != 3).collect();
        let router_all = GreedyRouter::new(&g, &pts, None);
        let router_masked = GreedyRouter::new(&g, &pts, Some(&mask));
        for &p in &packets {
            assert_eq!(router_all.route(p), greedy_route(&g, &pts, None, p));
            assert_eq!(
                router_masked.route(p),
                greedy_route(&g, &pts, Some(&mask), p)
            );
            assert!(gpsr_route(&g, &router, &pts, p).delivered, "{p:?}");
            greedy_fail += usize::from(!greedy_route(&g, &pts, None, p).delivered);
        }
        assert!(greedy_fail > 10, "{greedy_fail}");
        let hops = shortest_hops(&g, &packets);
        let routes: Vec<Route> = packets
            .iter()
            .map(|&p| gpsr_route(&g, &router, &pts, p))
            .collect();
        let (stats, load) = method_stats(&routes, &hops, &pts, pts.len());
        assert_eq!(stats.delivery_rate, 1.0);
        assert!(stats.stretch_mean >= 1.0 && stats.stretch_max >= stats.stretch_mean);
        assert_eq!(
            load.iter().sum::<u64>() as usize,
            routes.iter().map(|r| r.path.len()).sum::<usize>()
        );
    }
}
