//! Flattening with cone singularities: CETM to a target that is flat except at a few cones,
//! a cut through the cones, and a layout of the cut surface.
//!
//! Cones are given by the user or placed greedily on a disk, following the cone placement of
//! Springborn, Schroder and Pinkall 2008 (section 5.1; the same idea as Ben-Chen, Gotsman and
//! Bunin 2008, section 4): flatten with the boundary scale fixed to 0 and no cone, make the
//! interior vertex with the largest `|u|` a cone by fixing its scale factor to 0 as well (so
//! its curvature is whatever the flattening needs there), flatten again, and repeat. The
//! curvatures the cone vertices end up with are the cone curvatures (optionally rounded to a
//! multiple of a quantum such as `pi/2`), and a last CETM prescribes them. On a closed surface
//! the same greedy loop starts from a few seed cones spread by farthest-point sampling (a
//! sphere needs at least 3 cones, each below `2 pi`, summing to `4 pi`); a torus needs none, and
//! greedy cones that do not lower its area distortion are dropped.
//!
//! The cut is a tree of shortest edge paths (by the final intrinsic lengths) joining the cones
//! one at a time to what is already connected: for a disk everything starts from the boundary,
//! for a sphere from the first cone; a closed surface of positive genus is cut along the
//! complement of a spanning tree of its faces, which passes through every cone. The cut surface is a topological disk with a flat
//! metric, so it lays out without gaps; across the cut, the two sides differ by a rotation (the
//! holonomy of the cones) and a translation.
//!
//! Area distortion is reported per input face as the log of its area scale, estimated from the
//! conformal factor: the scaled metric multiplies areas by `e^{2u}` (SSP 2008, section 5), so
//! face `ijk` gets `2 (u_i + u_j + u_k) / 3`, minus its area-weighted mean (a global scale is
//! not distortion); the summary is of the absolute values.

use super::cetm::{
    cetm, edge_adjacency, vertex_spanning_tree, CetmOptions, CetmResult, CetmTarget, VertexTarget,
};
use super::FlowError;
use crate::distortion::{weighted_summary, Summary};
use koebe_discrete::homology::DijkstraEntry;
use koebe_discrete::intrinsic::{
    cut_triangulation, layout_flat, CutTriangulation, Geometry, IntrinsicTriangulation, SeamMotion,
};
use std::collections::BinaryHeap;

/// Where the cones go.
#[derive(Clone, Debug, PartialEq)]
pub enum ConePlacement {
    /// Cones given as `(vertex, target curvature K~)`; interior vertices only.
    Given(Vec<(usize, f64)>),
    /// `count` cones placed greedily (see the module documentation and [`cone_flatten`]).
    Greedy {
        /// How many cones.
        count: usize,
    },
}

/// Options of [`cone_flatten`].
#[derive(Clone, Debug, PartialEq)]
pub struct ConeOptions {
    /// The cones [`ConePlacement::Greedy`] with 4 cones].
    pub placement: ConePlacement,
    /// Round greedy cone curvatures to multiples of this angle (`Some(pi/2)` for cones that
    /// suit quadrangulations) [None].
    pub quantum: Option<f64>,
    /// The CETM options of every flattening [defaults].
    pub cetm: CetmOptions,
}

impl Default for ConeOptions {
    fn default() -> Self {
        Self {
            placement: ConePlacement::Greedy { count: 4 },
            quantum: None,
            cetm: CetmOptions::default(),
        }
    }
}

/// Area distortion of a flattening: statistics of `|log area ratio|` over the input faces,
/// weighted by their area.
pub type AreaDistortion = Summary;

/// A cone flattening: the flow, the cut and the layout.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeFlattening {
    /// The cones as `(vertex, curvature)`, the curvature prescribed in the last flow (empty when
    /// greedy cones on a torus did not lower the area distortion).
    pub cones: Vec<(usize, f64)>,
    /// The last CETM run (its triangulation carries the flat cone metric).
    pub flow: CetmResult,
    /// Per edge of `flow.triangulation`, #E: whether it is on the cut.
    pub cut_edges: Vec<bool>,
    /// The triangulation cut open along `cut_edges`.
    pub cut: CutTriangulation,
    /// Position of every vertex of `cut`, #V(cut) by 2.
    pub uv: Vec<[f64; 2]>,
    /// Largest distance between two corners of one cut vertex (round-off for a flat disk).
    pub seam_gap: f64,
    /// The motion across every cut edge (rotation by the enclosed cones' holonomy).
    pub seams: Vec<SeamMotion>,
    /// Per input face, #F: the log area ratio (see the module documentation).
    pub log_area_ratio: Vec<f64>,
    /// Its summary with the cones.
    pub distortion: AreaDistortion,
    /// The same summary for the flattening without cones (disks and tori, where one exists).
    pub distortion_without_cones: Option<AreaDistortion>,
}

/// Flattens the metric of `tri` with cones (see the module documentation): a disk with
/// boundary scale factor 0, or a closed surface of any genus.
///
/// Closed surfaces: the cone curvatures must sum to `2 pi chi` (`4 pi` on a sphere, `0` on a
/// torus). Greedy placement on a closed surface starts from seeds spread by farthest-point
/// sampling over the intrinsic edge lengths (3 on a sphere, the fewest cones below `2 pi`
/// each that sum to `4 pi`, or 4 when at least 4 are asked for; 1 elsewhere) with their scale
/// factors fixed to 0, then adds the vertex of largest `|u|` as on a disk. On a surface of
/// genus at least 1 the flat metric needs no cone: a greedy set that does not lower the mean
/// area distortion of the cone-free flattening is dropped ([`ConeFlattening::cones`] empty).
/// The cut of a sphere joins the cones by shortest paths; the cut of a surface of positive
/// genus is the complement of a spanning tree of the faces (Eppstein 2003), which contains
/// every vertex and so every cone.
///
/// Fails with [`FlowError::InvalidTarget`] for a cone on the boundary, out of range or with a
/// non-finite curvature; [`FlowError::InvalidArgument`] for a surface with boundary that is not
/// a disk, for too few greedy cones on a sphere (fewer than 3) or on a surface of genus at least
/// 2 (none), and when a greedy flattening with fixed cone scale factors does not converge (the
/// seeds cannot carry the curvature); [`FlowError::GaussBonnet`] for cones on a closed surface
/// that do not sum to `2 pi chi`; and like [`cetm`].
pub fn cone_flatten(
    tri: &IntrinsicTriangulation,
    options: &ConeOptions,
) -> Result<ConeFlattening, FlowError> {
    let n = tri.vertex_count();
    let chi = tri.euler_characteristic();
    let disk = tri.has_boundary();
    if disk && chi != 1 {
        return Err(FlowError::InvalidArgument(format!(
            "cone flattening of a surface with boundary needs a disk (Euler characteristic 1); this one has Euler characteristic {chi}"
        )));
    }
    let boundary = tri.boundary_vertex_flags().to_vec();
    let areas: Vec<f64> = tri
        .face_lengths()
        .iter()
        .map(|&l| koebe_mesh::geometry::area_from_lengths(l))
        .collect();
    // Disk: boundary scale 0, flat inside. Closed: flat everywhere (one scale factor pinned
    // by the flow when nothing is fixed).
    let base_target = |cones: &[(usize, VertexTarget)]| -> CetmTarget {
        let mut v: Vec<VertexTarget> = (0..n)
            .map(|i| {
                if boundary[i] {
                    VertexTarget::ScaleFactor(0.0)
                } else {
                    VertexTarget::Curvature(0.0)
                }
            })
            .collect();
        for &(c, t) in cones {
            v[c] = t;
        }
        CetmTarget { vertices: v }
    };
    // The cone-free flattening exists on a disk and on a closed surface of genus 1.
    let cone_free = disk || chi == 0;
    let cone_free_flow = if cone_free {
        Some(cetm(tri, &base_target(&[]), &options.cetm)?)
    } else {
        None
    };
    let without = cone_free_flow
        .as_ref()
        .map(|f| area_summary(tri, &f.u, &areas).1);
    let cones: Vec<(usize, f64)> = match &options.placement {
        ConePlacement::Given(list) => {
            for &(v, k) in list {
                if v >= n || boundary[v] || !k.is_finite() {
                    return Err(FlowError::InvalidTarget {
                        vertex: v,
                        reason: "a cone must be an interior vertex with a finite curvature"
                            .to_string(),
                    });
                }
            }
            list.clone()
        }
        ConePlacement::Greedy { count } => {
            let count = *count;
            if !disk && chi == 2 && count < 3 {
                return Err(FlowError::InvalidArgument(format!(
                    "a closed genus-0 surface needs at least 3 cones (each below 2 pi, summing to 4 pi); {count} asked for"
                )));
            }
            if !disk && chi < 0 && count == 0 {
                return Err(FlowError::InvalidArgument(format!(
                    "a closed surface of Euler characteristic {chi} needs cones summing to {chi} * 2 pi; 0 asked for"
                )));
            }
            let mut fixed: Vec<usize> = Vec::new();
            let mut flow = cone_free_flow.clone();
            if !disk {
                let seeds = match chi {
                    2 if count >= 4 => 4,
                    2 => 3,
                    _ => 1,
                };
                fixed = farthest_points(tri, seeds.min(count));
            }
            let fixed_target = |fixed: &[usize]| {
                let t: Vec<(usize, VertexTarget)> = fixed
                    .iter()
                    .map(|&c| (c, VertexTarget::ScaleFactor(0.0)))
                    .collect();
                base_target(&t)
            };
            let run = |fixed: &[usize]| -> Result<CetmResult, FlowError> {
                let f = cetm(tri, &fixed_target(fixed), &options.cetm)?;
                if !f.converged {
                    return Err(FlowError::InvalidArgument(format!(
                        "the flattening with the scale factors of the cones {fixed:?} fixed did not converge (residual {:e}): these cones cannot carry the curvature",
                        f.curvature_residual
                    )));
                }
                Ok(f)
            };
            if !fixed.is_empty() {
                flow = Some(run(&fixed)?);
            }
            while fixed.len() < count {
                let Some(f) = flow.as_ref() else { break };
                let next = (0..n)
                    .filter(|&v| !boundary[v] && !fixed.contains(&v))
                    .max_by(|&a, &b| f.u[a].abs().total_cmp(&f.u[b].abs()));
                let Some(v) = next else { break };
                fixed.push(v);
                flow = Some(run(&fixed)?);
            }
            let Some(f) = flow.as_ref() else {
                return Err(FlowError::InvalidArgument(
                    "no cone could be placed".to_string(),
                ));
            };
            let defects = f.triangulation.angle_defects(Geometry::Euclidean)?;
            let raw: Vec<(usize, f64)> = fixed.iter().map(|&c| (c, defects[c])).collect();
            let rounded = match options.quantum {
                Some(q) if q > 0.0 => round_cones(&raw, q, (!disk).then_some(chi)),
                _ => raw,
            };
            // On a closed surface a cone of curvature 0 is no cone.
            rounded
                .into_iter()
                .filter(|&(_, k)| disk || k.abs() > 1e-9)
                .collect()
        }
    };
    let cone_targets: Vec<(usize, VertexTarget)> = cones
        .iter()
        .map(|&(c, k)| (c, VertexTarget::Curvature(k)))
        .collect();
    let target = if disk {
        base_target(&cone_targets)
    } else {
        let mut k = vec![0.0; n];
        for &(c, kc) in &cones {
            k[c] = kc;
        }
        CetmTarget::curvatures(&k)
    };
    let mut cones = cones;
    let flow = match cone_free_flow {
        Some(f) if cones.is_empty() => f,
        ref other => {
            let with = cetm(tri, &target, &options.cetm)?;
            // Greedy cones on a closed surface that needs none: kept only if they help.
            let greedy = matches!(options.placement, ConePlacement::Greedy { .. });
            match (other, without) {
                (Some(f), Some(w))
                    if greedy && !disk && area_summary(tri, &with.u, &areas).1.mean >= w.mean =>
                {
                    cones.clear();
                    f.clone()
                }
                _ => with,
            }
        }
    };
    let (log_area_ratio, distortion) = area_summary(tri, &flow.u, &areas);
    let final_tri = &flow.triangulation;
    let cone_vertices: Vec<usize> = cones.iter().map(|&(c, _)| c).collect();
    let cut_edges = if disk || chi == 2 {
        // Along edges the flips left alone if they reach every cone: such a cut crosses no
        // input face, so the input faces lay out seamlessly across it.
        let unflipped = unflipped_edges(tri, &flow);
        cone_cut(final_tri, &cone_vertices, disk, Some(&unflipped))
            .or_else(|| cone_cut(final_tri, &cone_vertices, disk, None))
            .unwrap_or_else(|| vec![false; final_tri.edge_count()])
    } else {
        // The complement of a spanning tree of the faces that crosses no edge of a vertex
        // spanning tree: a cut graph through every vertex.
        let tree = vertex_spanning_tree(final_tri);
        let layout = layout_flat(final_tri, Some(&tree))?;
        (0..final_tri.edge_count())
            .map(|e| !layout.tree_edge[e])
            .collect()
    };
    let layout = layout_flat(final_tri, Some(&cut_edges))?;
    let cut = cut_triangulation(final_tri, &cut_edges)?;
    let (uv, seam_gap) = layout.vertex_positions(&cut)?;
    let seams = layout
        .seam_motions(final_tri)
        .into_iter()
        .filter(|m| cut_edges[m.edge])
        .collect();
    Ok(ConeFlattening {
        cones,
        flow,
        cut_edges,
        cut,
        uv,
        seam_gap,
        seams,
        log_area_ratio,
        distortion,
        distortion_without_cones: without,
    })
}

/// `count` vertices spread by farthest-point sampling over the edge lengths of `tri`: first
/// the interior vertex of largest `|angle defect|` (the lowest index among equals), then each
/// time the vertex farthest from those chosen.
fn farthest_points(tri: &IntrinsicTriangulation, count: usize) -> Vec<usize> {
    let n = tri.vertex_count();
    let mut chosen = Vec::new();
    if n == 0 || count == 0 {
        return chosen;
    }
    let defects = tri
        .angle_defects(Geometry::Euclidean)
        .unwrap_or_else(|_| vec![0.0; n]);
    let first = (0..n).fold(0, |m, v| {
        if defects[v].abs() > defects[m].abs() {
            v
        } else {
            m
        }
    });
    chosen.push(first);
    while chosen.len() < count.min(n) {
        let dist = edge_distances(tri, &chosen);
        let next = (0..n).fold(0, |m, v| if dist[v] > dist[m] { v } else { m });
        if chosen.contains(&next) {
            break;
        }
        chosen.push(next);
    }
    chosen
}

/// Shortest edge-path distances (by the lengths of `tri`) from the vertices `sources`.
fn edge_distances(tri: &IntrinsicTriangulation, sources: &[usize]) -> Vec<f64> {
    shortest_edge_paths(tri, &edge_adjacency(tri), sources.iter().copied()).0
}

/// Dijkstra along the edges of `tri` (by its lengths) from all of `sources` at once: per vertex
/// the distance to the nearest source and the last edge of a shortest path (`usize::MAX` at a
/// source or an unreached vertex). Ties pop the lower vertex first.
fn shortest_edge_paths(
    tri: &IntrinsicTriangulation,
    adjacency: &[Vec<(usize, usize)>],
    sources: impl IntoIterator<Item = usize>,
) -> (Vec<f64>, Vec<usize>) {
    let nv = tri.vertex_count();
    let lengths = tri.edge_lengths();
    let mut dist = vec![f64::INFINITY; nv];
    let mut via = vec![usize::MAX; nv];
    let mut heap = BinaryHeap::new();
    for s in sources {
        dist[s] = 0.0;
        heap.push(DijkstraEntry(0.0, s as u32));
    }
    while let Some(DijkstraEntry(d, v)) = heap.pop() {
        let v = v as usize;
        if d > dist[v] {
            continue;
        }
        for &(w, e) in &adjacency[v] {
            let nd = d + lengths[e];
            if nd < dist[w] {
                dist[w] = nd;
                via[w] = e;
                heap.push(DijkstraEntry(nd, w as u32));
            }
        }
    }
    (dist, via)
}

/// Cone curvatures rounded to multiples of `q`. On a closed surface (`chi` given) the rounded
/// curvatures must still sum to `2 pi chi`: when `2 pi chi` is a multiple of `q`, the cones
/// whose rounding moved them most are moved by one quantum the other way until the sum fits;
/// otherwise the curvatures are kept unrounded.
pub(crate) fn round_cones(raw: &[(usize, f64)], q: f64, chi: Option<i64>) -> Vec<(usize, f64)> {
    let mut out: Vec<(usize, f64)> = raw.iter().map(|&(c, k)| (c, q * (k / q).round())).collect();
    let Some(chi) = chi else { return out };
    let total = 2.0 * std::f64::consts::PI * chi as f64;
    let quanta = total / q;
    if (quanta - quanta.round()).abs() > 1e-9 {
        return raw.to_vec();
    }
    let mut excess = ((out.iter().map(|c| c.1).sum::<f64>() - total) / q).round() as i64;
    // Order cones by how far rounding moved them in the direction of the excess.
    let mut order: Vec<usize> = (0..out.len()).collect();
    order.sort_by(|&a, &b| {
        let da = out[a].1 - raw[a].1;
        let db = out[b].1 - raw[b].1;
        if excess > 0 {
            db.total_cmp(&da)
        } else {
            da.total_cmp(&db)
        }
    });
    for &i in order.iter().cycle().take(excess.unsigned_abs() as usize) {
        if excess > 0 {
            out[i].1 -= q;
            excess -= 1;
        } else {
            out[i].1 += q;
            excess += 1;
        }
    }
    out
}

/// Per-face log area ratios from `u` on the input faces of `tri`, and their summary.
fn area_summary(tri: &IntrinsicTriangulation, u: &[f64], areas: &[f64]) -> (Vec<f64>, Summary) {
    let raw: Vec<f64> = tri
        .triangles()
        .iter()
        .map(|t| 2.0 * t.iter().map(|&v| u[v as usize]).sum::<f64>() / 3.0)
        .collect();
    let total: f64 = areas.iter().sum();
    let mean = raw.iter().zip(areas).map(|(r, a)| r * a).sum::<f64>() / total;
    let ratio: Vec<f64> = raw.iter().map(|r| r - mean).collect();
    let abs: Vec<f64> = ratio.iter().map(|r| r.abs()).collect();
    let summary = weighted_summary(&abs, areas);
    (ratio, summary)
}

/// Per edge of `flow`'s final triangulation, #E: whether it is still the edge of `tri` (the
/// triangulation the flow started from) that it began as, untouched by the flow's Ptolemy flips:
/// the same two ends, and as its final length exactly the scaled input length
/// `e^{(u_i + u_j) / 2} l_ij` (a flipped edge gets its length from the Ptolemy relation). Such an
/// edge is the same curve on the surface in both triangulations, so a cut along these edges
/// crosses no face of `tri`.
pub fn unflipped_edges(tri: &IntrinsicTriangulation, flow: &CetmResult) -> Vec<bool> {
    let last = &flow.triangulation;
    if last.edge_count() != tri.edge_count() || flow.u.len() != tri.vertex_count() {
        return vec![false; last.edge_count()];
    }
    let lengths = last.edge_lengths();
    (0..tri.edge_count())
        .map(|e| {
            let same_ends = {
                let ([a, b], [c, d]) = (tri.edge_vertices(e), last.edge_vertices(e));
                (a, b) == (c, d) || (a, b) == (d, c)
            };
            let scaled = tri.scaled_length(e, &flow.u, Geometry::Euclidean);
            same_ends && (lengths[e] - scaled).abs() <= 1e-12 * scaled
        })
        .collect()
}

/// The cut through the cones: shortest edge paths (by the current lengths), each joining the
/// nearest unconnected cone to the set already connected (the boundary for a disk, the first
/// cone for a closed surface). Flags per edge. With `allowed` (#E) the paths use only the
/// edges it flags, and `None` is returned if a cone cannot be reached that way.
fn cone_cut(
    tri: &IntrinsicTriangulation,
    cones: &[usize],
    disk: bool,
    allowed: Option<&[bool]>,
) -> Option<Vec<bool>> {
    let (nv, ne) = (tri.vertex_count(), tri.edge_count());
    let mut adjacency = edge_adjacency(tri);
    if let Some(allowed) = allowed {
        for list in &mut adjacency {
            list.retain(|&(_, e)| allowed[e]);
        }
    }
    let mut cut = vec![false; ne];
    let mut connected: Vec<bool> = if disk {
        tri.boundary_vertex_flags().to_vec()
    } else {
        vec![false; nv]
    };
    let mut remaining: Vec<usize> = cones.to_vec();
    if !disk {
        if let Some(&first) = remaining.first() {
            connected[first] = true;
            remaining.remove(0);
        }
    }
    while !remaining.is_empty() {
        let (dist, via) = shortest_edge_paths(tri, &adjacency, (0..nv).filter(|&v| connected[v]));
        let Some((pos, _)) = remaining
            .iter()
            .enumerate()
            .min_by(|a, b| dist[*a.1].total_cmp(&dist[*b.1]))
        else {
            break;
        };
        let cone = remaining.remove(pos);
        if allowed.is_some() && !dist[cone].is_finite() {
            return None;
        }
        let mut v = cone;
        while !connected[v] && via[v] != usize::MAX {
            let e = via[v];
            cut[e] = true;
            connected[v] = true;
            let [a, b] = tri.edge_vertices(e);
            v = if a == v { b } else { a };
        }
        connected[cone] = true;
    }
    Some(cut)
}
