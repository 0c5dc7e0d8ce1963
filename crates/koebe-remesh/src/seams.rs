//! Seams: the chart boundaries, sampled once for every chart that holds them, so that the
//! remeshed charts weld into one watertight mesh.
//!
//! The seam graph is the set of input edges on some chart's boundary (the input's own boundary
//! and the cuts between charts or within one). Its nodes are the vertices whose degree in it is
//! not 2 (where three or more sides meet, or a cut ends); it falls into chains: edge paths from
//! node to node, and loops without a node. Each chain is sampled by arc length on the surface in
//! units of the local target size, once; a chart's constraint loop walks its boundary and takes
//! the samples of the chains it passes, in either direction. A sample's surface point is computed
//! from the chain alone, so both sides of a seam hold bit-identical points under one
//! [`SeamKey`], which the weld merges.

use koebe_discrete::locate::PointLocation;
use koebe_mesh::geometry::{norm, sub};
use std::collections::{HashMap, HashSet};

/// The identity of a constraint vertex on a seam, shared by every chart holding it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum SeamKey {
    /// A node of the seam graph: an input vertex, kept.
    Node(u32),
    /// Sample `index` of chain `chain`.
    Sample { chain: u32, index: u32 },
}

/// An edge path of the seam graph: input vertices `v_0 .. v_m` (for a loop, `v_m = v_0`).
struct Chain {
    vertices: Vec<u32>,
    closed: bool,
}

/// The chains of the seam graph and, for each directed seam edge, its chain, its index along the
/// chain and whether it runs along the chain's direction.
pub(crate) struct SeamGraph {
    chains: Vec<Chain>,
    edge: HashMap<(u32, u32), (u32, u32, bool)>,
}

/// Where the samples of one chain fall: the chain parameter of each chain vertex (`params`, in
/// units of the local target size) and of each sample (`samples`, from 0 to the total, both
/// ends included), with the samples' surface points.
pub(crate) struct ChainSamples {
    params: Vec<f64>,
    samples: Vec<f64>,
    points: Vec<[f64; 3]>,
}

/// One sample of a chain: on input edge `edge` at share `t` of the way from its first vertex,
/// with its surface point and key.
pub(crate) struct ChainPoint {
    pub edge: (u32, u32),
    pub t: f64,
    pub position: [f64; 3],
    pub key: SeamKey,
}

/// One vertex of a chart's constraint loop.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LoopPoint {
    /// In the chart's parameter domain.
    pub uv: [f64; 2],
    /// On the surface (the same for every chart holding the sample).
    pub position: [f64; 3],
    /// In the chart's mesh: the face along the boundary edge and the weights.
    pub location: PointLocation,
    pub key: SeamKey,
}

impl SeamGraph {
    /// The seam graph of the chart boundaries `loops` (each a loop of input vertices), with the
    /// input vertices `nodes` made nodes too where they lie on a seam (kept as samples, so that
    /// feature lines can end at them).
    pub fn new(loops: &[Vec<u32>], nodes: &HashSet<u32>) -> Self {
        let mut adjacent: HashMap<u32, Vec<u32>> = HashMap::new();
        for lp in loops {
            for k in 0..lp.len() {
                let (a, b) = (lp[k], lp[(k + 1) % lp.len()]);
                adjacent.entry(a).or_default().push(b);
                adjacent.entry(b).or_default().push(a);
            }
        }
        for n in adjacent.values_mut() {
            n.sort_unstable();
            n.dedup();
        }
        let is_node = |v: u32| adjacent[&v].len() != 2 || nodes.contains(&v);
        let mut vertices: Vec<u32> = adjacent.keys().copied().collect();
        vertices.sort_unstable();
        let mut graph = SeamGraph {
            chains: Vec::new(),
            edge: HashMap::new(),
        };
        // Chains from each node, then the loops left (started at their smallest vertex).
        let starts = vertices
            .iter()
            .filter(|&&v| is_node(v))
            .chain(vertices.iter().filter(|&&v| !is_node(v)));
        for &start in starts {
            for &first in &adjacent[&start] {
                if graph.edge.contains_key(&(start, first)) {
                    continue;
                }
                let mut path = vec![start, first];
                let (mut previous, mut current) = (start, first);
                while !is_node(current) && current != start {
                    let next = adjacent[&current]
                        .iter()
                        .copied()
                        .find(|&w| w != previous)
                        .unwrap_or(previous);
                    path.push(next);
                    (previous, current) = (current, next);
                }
                let closed = !is_node(start);
                let c = graph.chains.len() as u32;
                for j in 0..path.len() - 1 {
                    graph
                        .edge
                        .insert((path[j], path[j + 1]), (c, j as u32, true));
                    graph
                        .edge
                        .insert((path[j + 1], path[j]), (c, j as u32, false));
                }
                graph.chains.push(Chain {
                    vertices: path,
                    closed,
                });
            }
        }
        graph
    }

    /// Samples every chain. `spacing(a, b)` is the target spacing along input edge `(a, b)`;
    /// with `keep`, the samples are the chain's own vertices; otherwise each chain gets
    /// `density` times the number of spacings that fit (at least 1, or 3 on a loop), evenly in
    /// the chain parameter.
    pub fn sample(
        &self,
        positions: &[[f64; 3]],
        spacing: impl Fn(u32, u32) -> f64,
        keep: bool,
        density: usize,
    ) -> Vec<ChainSamples> {
        self.chains
            .iter()
            .map(|chain| {
                let v = &chain.vertices;
                let mut params = vec![0.0];
                for j in 0..v.len() - 1 {
                    let (a, b) = (v[j], v[j + 1]);
                    let len = norm(sub(positions[b as usize], positions[a as usize]));
                    params.push(params[j] + len / spacing(a, b));
                }
                let total = params[v.len() - 1];
                let samples = if keep {
                    params.clone()
                } else {
                    let least = if chain.closed { 3 } else { 1 };
                    let n = ((total * density as f64).round() as usize).max(least);
                    let mut s: Vec<f64> = (0..n).map(|i| total * i as f64 / n as f64).collect();
                    s.push(total);
                    s
                };
                let points = samples
                    .iter()
                    .map(|&s| {
                        let (j, t) = segment(&params, s);
                        let (a, b) = (positions[v[j] as usize], positions[v[j + 1] as usize]);
                        lerp3(a, b, t)
                    })
                    .collect();
                ChainSamples {
                    params,
                    samples,
                    points,
                }
            })
            .collect()
    }

    /// The samples of every chain in order along it, each on its input edge.
    pub fn chain_points(&self, samples: &[ChainSamples]) -> Vec<Vec<ChainPoint>> {
        self.chains
            .iter()
            .zip(samples)
            .enumerate()
            .map(|(c, (chain, s))| {
                let v = &chain.vertices;
                (0..s.samples.len())
                    .map(|i| {
                        let (j, t) = segment(&s.params, s.samples[i]);
                        ChainPoint {
                            edge: (v[j], v[j + 1]),
                            t,
                            position: s.points[i],
                            key: key(chain, c, i, s.samples.len()),
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// The constraint loop of a chart: its boundary `boundary` (chart vertices, surface on the
    /// left), whose input vertices are `origin[b]`, with the chart map `uv`; `face_of` gives the
    /// chart face with a directed boundary edge and the corner where the edge starts.
    pub fn chart_loop(
        &self,
        samples: &[ChainSamples],
        boundary: &[u32],
        origin: &[u32],
        uv: &[[f64; 2]],
        face_of: impl Fn(u32, u32) -> (u32, usize),
    ) -> Vec<LoopPoint> {
        let mut out = Vec::new();
        let m = boundary.len();
        for k in 0..m {
            let (p, q) = (boundary[k], boundary[(k + 1) % m]);
            let (a, b) = (origin[p as usize], origin[q as usize]);
            let (c, j, forward) = self.edge[&(a, b)];
            let (c, j) = (c as usize, j as usize);
            let chain = &self.chains[c];
            let s = &samples[c];
            let (lo, hi) = (s.params[j], s.params[j + 1]);
            let mut picked: Vec<usize> = (0..s.samples.len())
                .filter(|&i| {
                    let x = s.samples[i];
                    if forward {
                        x >= lo && x < hi
                    } else {
                        x > lo && x <= hi
                    }
                })
                .collect();
            if !forward {
                picked.reverse();
            }
            let (face, corner) = face_of(p, q);
            for i in picked {
                // Along the edge from p to q.
                let t = if forward {
                    (s.samples[i] - lo) / (hi - lo)
                } else {
                    (hi - s.samples[i]) / (hi - lo)
                };
                let t = if t.is_finite() {
                    t.clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let mut barycentric = [0.0; 3];
                barycentric[corner] = 1.0 - t;
                barycentric[(corner + 1) % 3] = t;
                out.push(LoopPoint {
                    uv: lerp2(uv[p as usize], uv[q as usize], t),
                    position: s.points[i],
                    location: PointLocation { face, barycentric },
                    key: key(chain, c, i, s.samples.len()),
                });
            }
        }
        out
    }
}

fn key(chain: &Chain, c: usize, i: usize, count: usize) -> SeamKey {
    let last = count - 1;
    if chain.closed {
        let i = if i == last { 0 } else { i };
        SeamKey::Sample {
            chain: c as u32,
            index: i as u32,
        }
    } else if i == 0 {
        SeamKey::Node(chain.vertices[0])
    } else if i == last {
        SeamKey::Node(chain.vertices[chain.vertices.len() - 1])
    } else {
        SeamKey::Sample {
            chain: c as u32,
            index: i as u32,
        }
    }
}

/// The segment `j` with `params[j] <= s < params[j + 1]` and the share `t` of the way along it
/// (the last segment's end for `s` at the total).
fn segment(params: &[f64], s: f64) -> (usize, f64) {
    let last = params.len() - 2;
    let j = params[1..].partition_point(|&p| p <= s).min(last);
    let span = params[j + 1] - params[j];
    let t = if span > 0.0 {
        (s - params[j]) / span
    } else {
        0.0
    };
    (j, t.clamp(0.0, 1.0))
}

/// `a + t (b - a)`, exactly `a` at 0 and `b` at 1.
fn lerp3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    if t >= 1.0 {
        return b;
    }
    [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]))
}

fn lerp2(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    if t >= 1.0 {
        return b;
    }
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}
