//! From connectivity alone to a triangulated surface: the landmark-based combinatorial Delaunay
//! complex (Fang, Gao, Guibas, de Silva, Zhang, "GLIDER: gradient landmark-based distributed
//! routing for sensor networks", INFOCOM 2005), as Sarkar, Yin, Gao, Luo and Gu ("Greedy
//! routing with guaranteed delivery using Ricci flows", IPSN 2009, section 4) triangulate a
//! network whose nodes have no positions.
//!
//! Landmarks are picked greedily, every node at fewer than [`LandmarkOptions::spacing`] hops
//! from one and any two at least that far apart. Each node belongs to the cell of its nearest
//! landmark by hops (the landmark Voronoi complex). Two landmarks are joined when a link joins
//! their cells, and three span a triangle when one node sees all three cells among itself and
//! its neighbours (a vertex of the landmark Voronoi complex) and the three are pairwise joined:
//! the combinatorial Delaunay complex, the nerve of the cells. Where four or more cells meet
//! the complex holds more triangles than a surface can; the surface is grown from the best
//! witnessed triangle (most witnesses) across its boundary sides, each side taking its best
//! witnessed triangle that keeps the surface an oriented manifold, so that a junction of four
//! cells is covered once. Where no node sees three cells the cells ring a hole of the network:
//! a cycle of the surface that stays open. The surface is then closed up as the positioned one
//! is (pinched fans repaired, chords of the holes dropped); boundary cycles of a few landmarks,
//! where cells meet without a witness, are filled; the outer cycle is the longest. Its
//! vertices are the landmarks, laid out by a circle packing of the surface with each hole
//! closed by a cone (connectivity only), and its sides, which are not links, are crossed by
//! relay paths ([`crate::links::SurfaceLinks`]).

use super::{close_up, cycles, Disk, NetworkSurface, SurfaceOptions};
use crate::error::RouteError;
use crate::packing::{circle_packing, close_by_cones};
use crate::radio::Graph;
use std::collections::{HashMap, VecDeque};

/// Options of [`NetworkSurface::from_connectivity`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LandmarkOptions {
    /// Least number of hops between two landmarks (at least 2, default 3): every node is within
    /// `spacing - 1` hops of a landmark. A larger spacing makes fewer, larger cells, which
    /// close over holes and corridors narrower than a few cells.
    pub spacing: u32,
    /// Boundary cycles of at most this many landmarks, other than the outer one, are filled
    /// with triangles (default 4): cells that ring a point where no node sees three of them.
    /// A hole of the network must be ringed by more cells to be kept.
    pub fill_cycles_up_to: usize,
}

impl Default for LandmarkOptions {
    fn default() -> Self {
        Self {
            spacing: 3,
            fill_cycles_up_to: 4,
        }
    }
}

/// The landmarks of a network and its cells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Landmarks {
    /// The landmark nodes, in the order they were picked.
    pub nodes: Vec<u32>,
    /// Per node of the network, the index in `nodes` of the landmark of its cell.
    pub cell: Vec<u32>,
    /// Per node of the network, its hops to that landmark.
    pub hops: Vec<u32>,
    /// Pairs of landmarks whose cells a link joins (edges of the combinatorial Delaunay graph).
    pub delaunay_edges: usize,
    /// Triples of landmarks witnessed by a node that sees their three cells.
    pub witnessed_triangles: usize,
    /// Witnessed triangles the grown surface took.
    pub grown_triangles: usize,
}

impl Landmarks {
    /// Picks the landmarks of `graph` (connected) and its cells, `spacing` hops apart.
    pub fn pick(graph: &Graph, spacing: u32) -> Self {
        let n = graph.node_count();
        // Candidates in breadth-first order from node 0, so that the landmarks sweep outwards.
        let order = breadth_first_order(graph, 0);
        let mut near = vec![u32::MAX; n];
        let mut nodes = Vec::new();
        let mut queue = VecDeque::new();
        for v in order {
            if near[v as usize] < spacing {
                continue;
            }
            nodes.push(v);
            near[v as usize] = 0;
            queue.push_back(v);
            while let Some(u) = queue.pop_front() {
                let d = near[u as usize] + 1;
                if d >= spacing {
                    continue;
                }
                for &w in graph.neighbors(u as usize) {
                    if near[w as usize] > d {
                        near[w as usize] = d;
                        queue.push_back(w);
                    }
                }
            }
        }
        // The cells: breadth first from all landmarks at once, the lower landmark first.
        let mut cell = vec![u32::MAX; n];
        let mut hops = vec![u32::MAX; n];
        let mut queue: VecDeque<u32> = VecDeque::with_capacity(n);
        for (k, &v) in nodes.iter().enumerate() {
            cell[v as usize] = k as u32;
            hops[v as usize] = 0;
            queue.push_back(v);
        }
        while let Some(u) = queue.pop_front() {
            for &w in graph.neighbors(u as usize) {
                if cell[w as usize] == u32::MAX {
                    cell[w as usize] = cell[u as usize];
                    hops[w as usize] = hops[u as usize] + 1;
                    queue.push_back(w);
                }
            }
        }
        Self {
            nodes,
            cell,
            hops,
            delaunay_edges: 0,
            witnessed_triangles: 0,
            grown_triangles: 0,
        }
    }

    /// The combinatorial Delaunay complex of the cells: its edges (pairs of landmark indices,
    /// the lower first, with the number of links between the two cells) and its witnessed
    /// triangles (sorted landmark index triples, with the number of witnesses).
    fn complex(&self, graph: &Graph) -> (HashMap<[u32; 2], u32>, HashMap<[u32; 3], u32>) {
        let mut edges: HashMap<[u32; 2], u32> = HashMap::new();
        for [a, b] in graph.edges() {
            let (p, q) = (self.cell[a as usize], self.cell[b as usize]);
            if p != q {
                *edges.entry([p.min(q), p.max(q)]).or_default() += 1;
            }
        }
        let mut triangles: HashMap<[u32; 3], u32> = HashMap::new();
        let mut seen: Vec<u32> = Vec::new();
        for v in 0..graph.node_count() {
            seen.clear();
            seen.push(self.cell[v]);
            seen.extend(graph.neighbors(v).iter().map(|&w| self.cell[w as usize]));
            seen.sort_unstable();
            seen.dedup();
            let m = seen.len();
            if m < 3 {
                continue;
            }
            for i in 0..m {
                for j in i + 1..m {
                    if !edges.contains_key(&[seen[i], seen[j]]) {
                        continue;
                    }
                    for k in j + 1..m {
                        if edges.contains_key(&[seen[i], seen[k]])
                            && edges.contains_key(&[seen[j], seen[k]])
                        {
                            *triangles.entry([seen[i], seen[j], seen[k]]).or_default() += 1;
                        }
                    }
                }
            }
        }
        (edges, triangles)
    }
}

/// The witnessed `triangles` with every junction of four cells covered once: where the four
/// triangles of four landmarks are all witnessed (a tetrahedron, which no surface holds), the
/// two of its three pairs of opposite edges joined by the fewest links (`edges`) are taken as
/// the quadrilateral's two diagonals, and the two triangles on the weaker diagonal are
/// removed, so that the cells are joined across their longer shared border. Tetrahedra are
/// resolved in order of their landmarks; one that lost a face to an earlier one is left.
fn resolve_junctions(edges: &HashMap<[u32; 2], u32>, triangles: &mut HashMap<[u32; 3], u32>) {
    let key = |a: u32, b: u32| [a.min(b), a.max(b)];
    let mut by_side: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    for t in triangles.keys() {
        for c in 0..3 {
            let (a, b, o) = (t[c], t[(c + 1) % 3], t[(c + 2) % 3]);
            by_side.entry(key(a, b)).or_default().push(o);
        }
    }
    let mut tetrahedra: Vec<[u32; 4]> = Vec::new();
    for (side, opposite) in &by_side {
        for (i, &c) in opposite.iter().enumerate() {
            for &d in &opposite[i + 1..] {
                let mut q = [side[0], side[1], c, d];
                q.sort_unstable();
                let sorted = |a: u32, b: u32, c: u32| {
                    let mut t = [a, b, c];
                    t.sort_unstable();
                    t
                };
                // Counted once, from its least side.
                if [side[0], side[1]] == [q[0], q[1]]
                    && triangles.contains_key(&sorted(side[0], c, d))
                    && triangles.contains_key(&sorted(side[1], c, d))
                {
                    tetrahedra.push(q);
                }
            }
        }
    }
    tetrahedra.sort_unstable();
    let weight = |a: u32, b: u32| edges.get(&key(a, b)).copied().unwrap_or(0);
    for q in tetrahedra {
        let faces = [
            [q[0], q[1], q[2]],
            [q[0], q[1], q[3]],
            [q[0], q[2], q[3]],
            [q[1], q[2], q[3]],
        ];
        if !faces.iter().all(|t| triangles.contains_key(t)) {
            continue;
        }
        // The three pairs of opposite edges, by their links.
        let pairs = [
            ([q[0], q[1]], [q[2], q[3]]),
            ([q[0], q[2]], [q[1], q[3]]),
            ([q[0], q[3]], [q[1], q[2]]),
        ];
        let (_, diagonals) = pairs
            .iter()
            .map(|&(e, f)| (weight(e[0], e[1]) + weight(f[0], f[1]), (e, f)))
            .min_by_key(|&(w, _)| w)
            .unwrap_or((0, pairs[0]));
        let (strong, weak) =
            if weight(diagonals.0[0], diagonals.0[1]) >= weight(diagonals.1[0], diagonals.1[1]) {
                diagonals
            } else {
                (diagonals.1, diagonals.0)
            };
        for t in faces {
            if t.contains(&weak[0]) && t.contains(&weak[1]) {
                debug_assert!(!(t.contains(&strong[0]) && t.contains(&strong[1])));
                triangles.remove(&t);
            }
        }
    }
}

/// The nodes of `graph` in breadth-first order from `root`, neighbours in stored order.
fn breadth_first_order(graph: &Graph, root: u32) -> Vec<u32> {
    let mut seen = vec![false; graph.node_count()];
    let mut order = vec![root];
    seen[root as usize] = true;
    let mut next = 0;
    while next < order.len() {
        let u = order[next];
        next += 1;
        for &w in graph.neighbors(u as usize) {
            if !seen[w as usize] {
                seen[w as usize] = true;
                order.push(w);
            }
        }
    }
    order
}

/// How a triangle would join the grown surface across one of its boundary sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Join {
    /// Its third corner is new.
    New,
    /// Its third corner is a boundary neighbour of a corner of the side: it closes a corner.
    Ear,
    /// Its third corner is on the boundary elsewhere: the boundary is pinched there.
    Pinch,
}

/// The surface grown from witnessed triangles, oriented by its directed sides.
struct Growth {
    /// Directed side `(a, b)` to its triangle.
    sides: HashMap<(u32, u32), u32>,
    triangles: Vec<[u32; 3]>,
    on_surface: Vec<bool>,
    /// Per landmark, its directed boundary sides leaving it.
    boundary_out: Vec<u32>,
    /// Directed boundary sides in all.
    boundary: usize,
}

impl Growth {
    fn new(landmarks: usize) -> Self {
        Self {
            sides: HashMap::new(),
            triangles: Vec::new(),
            on_surface: vec![false; landmarks],
            boundary_out: vec![0; landmarks],
            boundary: 0,
        }
    }

    fn is_boundary(&self, a: u32, b: u32) -> bool {
        self.sides.contains_key(&(a, b)) && !self.sides.contains_key(&(b, a))
    }

    /// How the triangle `[b, a, c]` would join across the boundary side from `a` to `b`, or
    /// `None` if it would break the oriented manifold (a side used twice in one direction, a
    /// corner inside the surface, or the last boundary closed).
    fn join(&self, a: u32, b: u32, c: u32) -> Option<Join> {
        if [(b, a), (a, c), (c, b)]
            .iter()
            .any(|s| self.sides.contains_key(s))
        {
            return None;
        }
        if !self.on_surface[c as usize] {
            return Some(Join::New);
        }
        if self.boundary_out[c as usize] == 0 {
            return None;
        }
        let ear_a = self.sides.contains_key(&(c, a));
        let ear_b = self.sides.contains_key(&(b, c));
        match (ear_a, ear_b) {
            (true, true) if self.boundary == 3 => None,
            (false, false) => Some(Join::Pinch),
            _ => Some(Join::Ear),
        }
    }

    /// Adds the triangle `t` (counter-clockwise as the surface is oriented).
    fn add(&mut self, t: [u32; 3]) {
        let f = self.triangles.len() as u32;
        for c in 0..3 {
            let (x, y) = (t[c], t[(c + 1) % 3]);
            if self.sides.contains_key(&(y, x)) {
                self.boundary_out[y as usize] -= 1;
                self.boundary -= 1;
            } else {
                self.boundary_out[x as usize] += 1;
                self.boundary += 1;
            }
            self.sides.insert((x, y), f);
            self.on_surface[x as usize] = true;
        }
        self.triangles.push(t);
    }
}

/// The surface grown from the witnessed `triangles` (sorted landmark triples and their
/// witnesses) of landmarks below `count`: from the best witnessed triangle, each boundary side
/// takes its best witnessed triangle that joins as [`Join::New`] or [`Join::Ear`]; when no
/// side has one, the best that pinches the boundary is taken, and the growth goes on.
fn grow(count: usize, triangles: &HashMap<[u32; 3], u32>) -> Vec<[u32; 3]> {
    let mut ranked: Vec<([u32; 3], u32)> = triangles.iter().map(|(&t, &w)| (t, w)).collect();
    ranked.sort_unstable_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(&y.0)));
    let mut by_side: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    for (r, (t, _)) in ranked.iter().enumerate() {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            by_side
                .entry([a.min(b), a.max(b)])
                .or_default()
                .push(r as u32);
        }
    }
    let mut growth = Growth::new(count);
    let Some(&(seed, _)) = ranked.first() else {
        return Vec::new();
    };
    let mut taken = vec![false; ranked.len()];
    taken[0] = true;
    growth.add(seed);
    let mut queue: VecDeque<(u32, u32)> = (0..3).map(|c| (seed[c], seed[(c + 1) % 3])).collect();
    let mut deferred: Vec<(u32, u32)> = Vec::new();
    // The best untaken triangle across the boundary side `(a, b)` that joins as `allowed`.
    let best = |growth: &Growth, taken: &[bool], a: u32, b: u32, pinch: bool| {
        by_side.get(&[a.min(b), a.max(b)]).and_then(|list| {
            list.iter().find_map(|&r| {
                if taken[r as usize] {
                    return None;
                }
                let t = ranked[r as usize].0;
                let c = t[0] ^ t[1] ^ t[2] ^ a ^ b;
                match growth.join(a, b, c)? {
                    Join::Pinch if !pinch => None,
                    _ => Some((r, c)),
                }
            })
        })
    };
    loop {
        while let Some((a, b)) = queue.pop_front() {
            if !growth.is_boundary(a, b) {
                continue;
            }
            match best(&growth, &taken, a, b, false) {
                Some((r, c)) => {
                    taken[r as usize] = true;
                    growth.add([b, a, c]);
                    queue.extend([(a, c), (c, b)]);
                }
                None => deferred.push((a, b)),
            }
        }
        // No side grows without a pinch: take the best pinching triangle of any side.
        deferred.retain(|&(a, b)| growth.is_boundary(a, b));
        let pick = deferred
            .iter()
            .filter_map(|&(a, b)| best(&growth, &taken, a, b, true).map(|(r, c)| (r, a, b, c)))
            .min_by_key(|&(r, ..)| r);
        let Some((r, a, b, c)) = pick else {
            break;
        };
        taken[r as usize] = true;
        growth.add([b, a, c]);
        queue.extend([(a, c), (c, b)]);
        queue.extend(deferred.drain(..));
    }
    growth.triangles
}

/// The triangles filling the cycles among `holes` (landmarks, the surface on their left) of
/// at most `up_to` landmarks, as fans from one of their landmarks whose diagonals are not
/// sides of the surface (`sides`), with the holes left open.
fn fill_small_cycles(
    holes: &[Vec<u32>],
    sides: &cycles::Sides,
    up_to: usize,
) -> (Vec<[u32; 3]>, Vec<Vec<u32>>) {
    let mut fills = Vec::new();
    let mut open = Vec::new();
    for cycle in holes {
        let m = cycle.len();
        let apex = (m <= up_to)
            .then(|| {
                (0..m).find(|&s| {
                    (2..m.saturating_sub(1)).all(|k| {
                        let (a, b) = (cycle[s], cycle[(s + k) % m]);
                        sides.face(a, b).is_none() && sides.face(b, a).is_none()
                    })
                })
            })
            .flatten();
        match apex {
            Some(s) => {
                // The fill lies on the cycle's right, so its triangles run against it.
                for k in 1..m - 1 {
                    fills.push([cycle[s], cycle[(s + k + 1) % m], cycle[(s + k) % m]]);
                }
            }
            None => open.push(cycle.clone()),
        }
    }
    (fills, open)
}

impl NetworkSurface {
    /// The triangulated surface of the network `graph` from its links alone (see the module
    /// documentation of `surface::landmarks`): the landmark complex grown into an oriented
    /// manifold, closed up, and laid out by a circle packing. Its vertices are the landmarks;
    /// `mesh` holds the packing's centres, `dropped_triangles` counts the witnessed triangles
    /// the surface did not keep, `filled_holes` and `fill_triangles` the small cycles filled.
    ///
    /// Fails with [`RouteError::InvalidArgument`] for a spacing below 2,
    /// [`RouteError::Disconnected`] if `graph` is not connected, [`RouteError::Surface`] if no
    /// three cells meet (a network too small or too thin for the spacing) or the result is not
    /// a disk with holes, and as [`circle_packing`] for the layout.
    pub fn from_connectivity(
        graph: &Graph,
        options: &LandmarkOptions,
    ) -> Result<(Self, Landmarks), RouteError> {
        if options.spacing < 2 {
            return Err(RouteError::InvalidArgument(format!(
                "landmark spacing {} is below 2 hops: landmarks must not be linked",
                options.spacing
            )));
        }
        graph.require_connected()?;
        let mut landmarks = Landmarks::pick(graph, options.spacing);
        let count = landmarks.nodes.len();
        let (edges, mut witnessed) = landmarks.complex(graph);
        landmarks.delaunay_edges = edges.len();
        landmarks.witnessed_triangles = witnessed.len();
        resolve_junctions(&edges, &mut witnessed);
        let grown = grow(count, &witnessed);
        landmarks.grown_triangles = grown.len();
        if grown.is_empty() {
            return Err(RouteError::Surface(format!(
                "no node sees three landmark cells ({count} landmarks {} hops apart): the network is too small or too thin for the landmark spacing",
                options.spacing
            )));
        }
        let repair = SurfaceOptions::default();
        let closed = close_up(count, grown, &repair, longest, |holes, _, sides| {
            fill_small_cycles(holes, sides, options.fill_cycles_up_to)
        })?;
        let sides = cycles::Sides::new(count, &closed.triangles);
        let mut holes = cycles::boundary_cycles(count, &closed.triangles, &sides);
        if !holes.is_empty() {
            holes.remove(longest(&holes));
        }
        let positions = packing_layout(count, &closed.triangles, &holes)?;
        let surface = Disk::new(count, &closed.triangles, &positions)?;
        let mut surface = surface.into_surface(&closed);
        surface.dropped_triangles =
            landmarks.witnessed_triangles - (closed.triangles.len() - closed.fill_triangles);
        // Vertices by landmark index to vertices by node.
        let n = graph.node_count();
        let mut vertex_of_node = vec![super::OFF_SURFACE; n];
        for (v, landmark) in surface.node_of_vertex.iter_mut().enumerate() {
            *landmark = landmarks.nodes[*landmark as usize];
            vertex_of_node[*landmark as usize] = v as u32;
        }
        surface.vertex_of_node = vertex_of_node;
        Ok((surface, landmarks))
    }
}

/// The index of the longest of `cycles` (the first of equals): the outer cycle of a surface
/// without positions, which goes around all the holes.
fn longest(cycles: &[Vec<u32>]) -> usize {
    (0..cycles.len())
        .max_by_key(|&k| (cycles[k].len(), usize::MAX - k))
        .unwrap_or(0)
}

/// Positions of the `count` landmarks (zero off the surface) at the centres of the circle
/// packing of `triangles` (a disk with holes), each of the `holes` (cycles of landmarks, the
/// surface on their left) closed by a cone for the packing.
fn packing_layout(
    count: usize,
    triangles: &[[u32; 3]],
    holes: &[Vec<u32>],
) -> Result<Vec<[f64; 2]>, RouteError> {
    let mut local = vec![u32::MAX; count];
    let mut landmark_of = Vec::new();
    for t in triangles {
        for &v in t {
            if local[v as usize] == u32::MAX {
                local[v as usize] = landmark_of.len() as u32;
                landmark_of.push(v);
            }
        }
    }
    let mut faces: Vec<[u32; 3]> = triangles
        .iter()
        .map(|t| t.map(|v| local[v as usize]))
        .collect();
    let holes: Vec<Vec<u32>> = holes
        .iter()
        .map(|h| h.iter().map(|&v| local[v as usize]).collect())
        .collect();
    let mut points = vec![[0.0; 2]; landmark_of.len()];
    close_by_cones(&mut points, &mut faces, &holes);
    let packing = circle_packing(&points, faces)?;
    let mut positions = vec![[0.0; 2]; count];
    for (k, &v) in landmark_of.iter().enumerate() {
        positions[v as usize] = packing.centers[k];
    }
    Ok(positions)
}
