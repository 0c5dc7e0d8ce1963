//! Radio graphs: unit-disk (UDG) and quasi-unit-disk (quasi-UDG) connectivity of nodes in the
//! plane, built with a uniform grid of cells of the radio range so that each node looks at its
//! 3 by 3 block of cells only (linear time for a bounded density).

use crate::error::RouteError;
use rayon::prelude::*;
use serde::Serialize;

/// Which pairs of nodes can talk.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum RadioModel {
    /// Unit-disk graph: a link exactly when the distance is at most the range `R`.
    UnitDisk,
    /// Quasi-unit-disk graph (Kuhn, Wattenhofer, Zollinger 2003): a link of length at most
    /// `alpha R` always, one of length in `(alpha R, R]` with probability `p` (decided per pair
    /// from the seed, independent of the order the pairs are looked at), none beyond `R`.
    QuasiUnitDisk {
        /// The always-connected fraction of the range, in `(0, 1]`.
        alpha: f64,
        /// The probability of a link between `alpha R` and `R`, in `[0, 1]`.
        probability: f64,
    },
}

impl RadioModel {
    /// Parses `udg` or `quasi:ALPHA:P`. Fails with [`RouteError::InvalidArgument`] naming the
    /// text or the value outside its range.
    pub fn parse(text: &str) -> Result<Self, RouteError> {
        if text == "udg" {
            return Ok(Self::UnitDisk);
        }
        let parts: Vec<&str> = text.split(':').collect();
        let bad = || {
            RouteError::InvalidArgument(format!(
                "radio model '{text}': expected 'udg' or 'quasi:ALPHA:P' (ALPHA in (0, 1], P in [0, 1])"
            ))
        };
        match parts.as_slice() {
            ["quasi", a, p] => {
                let alpha: f64 = a.parse().map_err(|_| bad())?;
                let probability: f64 = p.parse().map_err(|_| bad())?;
                let model = Self::QuasiUnitDisk { alpha, probability };
                model.check()?;
                Ok(model)
            }
            _ => Err(bad()),
        }
    }

    fn check(&self) -> Result<(), RouteError> {
        if let Self::QuasiUnitDisk { alpha, probability } = *self {
            if !(alpha > 0.0 && alpha <= 1.0 && (0.0..=1.0).contains(&probability)) {
                return Err(RouteError::InvalidArgument(format!(
                    "quasi-unit-disk model needs ALPHA in (0, 1] and P in [0, 1], not {alpha} and {probability}"
                )));
            }
        }
        Ok(())
    }

    /// The name as written on the command line.
    pub fn name(&self) -> String {
        match self {
            Self::UnitDisk => "udg".to_string(),
            Self::QuasiUnitDisk { alpha, probability } => format!("quasi:{alpha}:{probability}"),
        }
    }
}

/// An undirected graph on nodes `0..n`, as sorted adjacency lists in one array (compressed
/// rows): the neighbours of `v` are `neighbors[offsets[v]..offsets[v + 1]]`, increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    offsets: Vec<u32>,
    neighbors: Vec<u32>,
}

impl Graph {
    /// The graph with the undirected `edges` on `n` nodes (duplicates and both orientations
    /// merged, self loops dropped). Fails with [`RouteError::NodeOutOfRange`] for an edge end
    /// `>= n`.
    pub fn from_edges(n: usize, edges: &[[u32; 2]]) -> Result<Self, RouteError> {
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        for &[a, b] in edges {
            for v in [a, b] {
                if v as usize >= n {
                    return Err(RouteError::NodeOutOfRange {
                        node: v as usize,
                        nodes: n,
                    });
                }
            }
            if a != b {
                lists[a as usize].push(b);
                lists[b as usize].push(a);
            }
        }
        Ok(Self::from_lists(lists))
    }

    fn from_lists(mut lists: Vec<Vec<u32>>) -> Self {
        lists.par_iter_mut().for_each(|l| {
            l.sort_unstable();
            l.dedup();
        });
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        offsets.push(0u32);
        let mut total = 0u32;
        for l in &lists {
            total += l.len() as u32;
            offsets.push(total);
        }
        Self {
            offsets,
            neighbors: lists.concat(),
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.neighbors.len() / 2
    }

    /// The neighbours of `v`, increasing.
    pub fn neighbors(&self, v: usize) -> &[u32] {
        &self.neighbors[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// Whether `a` and `b` are linked (binary search in `a`'s list).
    pub fn has_edge(&self, a: usize, b: usize) -> bool {
        self.neighbors(a).binary_search(&(b as u32)).is_ok()
    }

    /// The edges `[a, b]` with `a < b`, in increasing order.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        (0..self.node_count())
            .flat_map(|a| {
                self.neighbors(a)
                    .iter()
                    .filter(move |&&b| b as usize > a)
                    .map(move |&b| [a as u32, b])
            })
            .collect()
    }

    /// The mean number of neighbours.
    pub fn mean_degree(&self) -> f64 {
        self.neighbors.len() as f64 / self.node_count().max(1) as f64
    }

    /// The subgraph on the same nodes keeping the edges for which `keep(a, b)` holds (called
    /// once per edge with `a < b`).
    pub fn filter(&self, keep: impl Fn(usize, usize) -> bool + Sync) -> Self {
        let lists: Vec<Vec<u32>> = (0..self.node_count())
            .into_par_iter()
            .map(|a| {
                self.neighbors(a)
                    .iter()
                    .copied()
                    .filter(|&b| {
                        let b = b as usize;
                        if a < b {
                            keep(a, b)
                        } else {
                            keep(b, a)
                        }
                    })
                    .collect()
            })
            .collect();
        Self::from_lists(lists)
    }

    /// Connected components: a label per node, numbered in order of each component's lowest
    /// node, and the size of each component.
    pub fn components(&self) -> (Vec<u32>, Vec<usize>) {
        let n = self.node_count();
        let mut label = vec![u32::MAX; n];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for root in 0..n {
            if label[root] != u32::MAX {
                continue;
            }
            let c = sizes.len() as u32;
            label[root] = c;
            stack.push(root as u32);
            let mut size = 0;
            while let Some(v) = stack.pop() {
                size += 1;
                for &w in self.neighbors(v as usize) {
                    if label[w as usize] == u32::MAX {
                        label[w as usize] = c;
                        stack.push(w);
                    }
                }
            }
            sizes.push(size);
        }
        (label, sizes)
    }

    /// Checks that the graph is connected; fails with [`RouteError::Disconnected`] naming a node
    /// outside the largest component and one inside it.
    pub fn require_connected(&self) -> Result<(), RouteError> {
        let (label, sizes) = self.components();
        if sizes.len() <= 1 {
            return Ok(());
        }
        let largest = (0..sizes.len())
            .max_by_key(|&c| (sizes[c], usize::MAX - c))
            .unwrap_or(0);
        let reference = label
            .iter()
            .position(|&l| l as usize == largest)
            .unwrap_or(0);
        let isolated = label
            .iter()
            .position(|&l| l as usize != largest)
            .unwrap_or(0);
        Err(RouteError::Disconnected {
            components: sizes.len(),
            isolated,
            size: sizes[label[isolated] as usize],
            reference,
            largest: sizes[largest],
        })
    }

    /// Hop distances from `source` by breadth-first search, `u32::MAX` where unreachable.
    pub fn hop_distances(&self, source: usize) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.node_count()];
        let mut queue = std::collections::VecDeque::new();
        dist[source] = 0;
        queue.push_back(source as u32);
        while let Some(v) = queue.pop_front() {
            let d = dist[v as usize] + 1;
            for &w in self.neighbors(v as usize) {
                if dist[w as usize] == u32::MAX {
                    dist[w as usize] = d;
                    queue.push_back(w);
                }
            }
        }
        dist
    }
}

/// The radio graph of nodes at `positions` (#N by 2) with range `radius` under `model`; `seed`
/// decides the random links of the quasi-unit-disk model (the same seed, the same graph).
///
/// Cost: nodes are bucketed in square cells of side `radius`; each node compares itself with
/// the nodes of the 3 by 3 cells around its own, in parallel.
///
/// Fails with [`RouteError::InvalidArgument`] for a radius that is not positive and finite, a
/// model outside its range, or a non-finite position (naming the node).
pub fn radio_graph(
    positions: &[[f64; 2]],
    radius: f64,
    model: RadioModel,
    seed: u64,
) -> Result<Graph, RouteError> {
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(RouteError::InvalidArgument(format!(
            "the radio range must be positive and finite, not {radius}"
        )));
    }
    model.check()?;
    if let Some(v) = positions
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(RouteError::InvalidArgument(format!(
            "node {v} has a non-finite position"
        )));
    }
    let grid = CellGrid::new(positions, radius);
    let r2 = radius * radius;
    let (inner2, probability) = match model {
        RadioModel::UnitDisk => (r2, 0.0),
        RadioModel::QuasiUnitDisk { alpha, probability } => (alpha * alpha * r2, probability),
    };
    let lists: Vec<Vec<u32>> = (0..positions.len())
        .into_par_iter()
        .map(|i| {
            let p = positions[i];
            let mut out = Vec::new();
            grid.for_each_near(p, |j| {
                if j == i {
                    return;
                }
                let q = positions[j];
                let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                let linked = d2 <= inner2
                    || (d2 <= r2 && pair_uniform(seed, i.min(j), i.max(j)) < probability);
                if linked {
                    out.push(j as u32);
                }
            });
            out
        })
        .collect();
    Ok(Graph::from_lists(lists))
}

/// A uniform number in `[0, 1)` determined by the seed and the unordered pair (SplitMix64
/// finalizer of a mix of the three).
fn pair_uniform(seed: u64, a: usize, b: usize) -> f64 {
    let mut z = seed
        ^ (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (b as u64)
            .wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
            .rotate_left(31);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Nodes bucketed in square cells (a counting sort by cell).
pub(crate) struct CellGrid {
    origin: [f64; 2],
    side: f64,
    columns: usize,
    rows: usize,
    starts: Vec<u32>,
    members: Vec<u32>,
}

impl CellGrid {
    /// Buckets `positions` in cells of side `side` over their bounding box.
    pub(crate) fn new(positions: &[[f64; 2]], side: f64) -> Self {
        let (mut lo, mut hi) = koebe_mesh::geometry::bounding_box(positions);
        if positions.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        // At most about 4 cells a node, however small the side.
        let cap = (4 * positions.len().max(1)) as f64;
        let area = ((hi[0] - lo[0]) / side + 1.0) * ((hi[1] - lo[1]) / side + 1.0);
        let side = if area > cap {
            side * (area / cap).sqrt()
        } else {
            side
        };
        let columns = ((hi[0] - lo[0]) / side) as usize + 1;
        let rows = ((hi[1] - lo[1]) / side) as usize + 1;
        let cell_of = |p: &[f64; 2]| {
            let c = (((p[0] - lo[0]) / side) as usize).min(columns - 1);
            let r = (((p[1] - lo[1]) / side) as usize).min(rows - 1);
            r * columns + c
        };
        let mut starts = vec![0u32; rows * columns + 1];
        for p in positions {
            starts[cell_of(p) + 1] += 1;
        }
        for k in 1..starts.len() {
            starts[k] += starts[k - 1];
        }
        let mut fill = starts.clone();
        let mut members = vec![0u32; positions.len()];
        for (i, p) in positions.iter().enumerate() {
            let c = cell_of(p);
            members[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Self {
            origin: lo,
            side,
            columns,
            rows,
            starts,
            members,
        }
    }

    /// Calls `visit(j)` for every node in the 3 by 3 cells around `p`'s cell (every node within
    /// one cell side of `p`, and some farther), in increasing cell order.
    pub(crate) fn for_each_near(&self, p: [f64; 2], mut visit: impl FnMut(usize)) {
        let c = ((p[0] - self.origin[0]) / self.side).floor() as isize;
        let r = ((p[1] - self.origin[1]) / self.side).floor() as isize;
        for rr in (r - 1).max(0)..=(r + 1).min(self.rows as isize - 1) {
            for cc in (c - 1).max(0)..=(c + 1).min(self.columns as isize - 1) {
                let cell = rr as usize * self.columns + cc as usize;
                for &j in &self.members[self.starts[cell] as usize..self.starts[cell + 1] as usize]
                {
                    visit(j as usize);
                }
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// All pairs within the range, by brute force.
    fn brute_force(p: &[[f64; 2]], r: f64) -> Vec<[u32; 2]> {
        let mut e = Vec::new();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                if (p[i][0] - p[j][0]).hypot(p[i][1] - p[j][1]) <= r {
                    e.push([i as u32, j as u32]);
                }
            }
        }
        e
    }

    /// `n` points spread over `[0, 10] x [0, 7]` by two irrational rotations.
    pub(crate) fn scattered(n: usize) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let t = i as f64;
                [
                    (t * 0.754_877_666).fract() * 10.0,
                    (t * 0.569_840_29).fract() * 7.0,
                ]
            })
            .collect()
    }

    #[test]
    fn unit_disk_graph_matches_brute_force() {
        let p = scattered(700);
        let g = radio_graph(&p, 0.8, RadioModel::UnitDisk, 0).unwrap();
        assert_eq!(g.edges(), brute_force(&p, 0.8));
        assert!(g.has_edge(g.edges()[0][0] as usize, g.edges()[0][1] as usize));
    }

    #[test]
    fn quasi_unit_disk_graph_keeps_short_links_and_some_long_ones() {
        let p = scattered(700);
        let model = RadioModel::parse("quasi:0.5:0.3").unwrap();
        let g = radio_graph(&p, 0.8, model, 3).unwrap();
        let all = brute_force(&p, 0.8);
        let short: Vec<_> = brute_force(&p, 0.4);
        let edges = g.edges();
        assert!(short.iter().all(|e| edges.binary_search(e).is_ok()));
        let long = all.len() - short.len();
        let kept = edges.len() - short.len();
        let rate = kept as f64 / long as f64;
        assert!((rate - 0.3).abs() < 0.03, "{rate}");
        assert_eq!(g, radio_graph(&p, 0.8, model, 3).unwrap());
        assert_ne!(g, radio_graph(&p, 0.8, model, 4).unwrap());
    }

    #[test]
    fn components_and_connectivity_errors() {
        let g = Graph::from_edges(5, &[[0, 1], [1, 2], [3, 4]]).unwrap();
        let (label, sizes) = g.components();
        assert_eq!(label, vec![0, 0, 0, 1, 1]);
        assert_eq!(sizes, vec![3, 2]);
        let e = g.require_connected().unwrap_err().to_string();
        assert!(e.contains("2 components") && e.contains("node 3"), "{e}");
        assert_eq!(g.hop_distances(0), vec![0, 1, 2, u32::MAX, u32::MAX]);
        assert!(Graph::from_edges(2, &[[0, 2]]).is_err());
        assert!(RadioModel::parse("quasi:2:0.5").is_err());
        assert!(RadioModel::parse("disk").is_err());
    }
}
