//! One chart's parameter domain triangulated for a target size: the constraint loop, Delaunay
//! refinement with an angle limit, and rounds of splitting faces whose lifted (3D) area exceeds
//! the local target, since spade has no sizing function.

use crate::chart::Chart;
use crate::error::RemeshError;
use crate::improve::{improve, ImproveReport};
use crate::lift::Lift;
use crate::seams::{ChainPoint, LoopPoint, SeamKey};
use koebe_conformal::{disk_map, DiskBoundary, DiskOptions};
use koebe_discrete::delaunay::{
    ConstrainedDelaunay, DelaunayError, DelaunayTriangulation, RefinementOptions,
};
use koebe_discrete::locate::{interpolate_scalar, PointLocation};
use koebe_mesh::geometry::{cross, dot, norm, sub};
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};

/// Largest ratio of a face's lifted area to its target area `sqrt(3)/4 h^2` that is left unsplit.
/// Splitting stops with faces between about a third and all of this, so the mean edge comes out
/// near `h` (calibrated on a plane).
const SPLIT_RATIO: f64 = 1.6;
/// Faces under this share of their target area are not split for being inverted on the surface.
const MIN_INVERTED_SPLIT_AREA: f64 = 1.0 / 64.0;
/// Faces under this share of their target area are not split for their deviation from the
/// surface.
const MIN_DEVIATION_SPLIT_AREA: f64 = 1.0 / 64.0;
/// Rounds of splitting and refinement in one sizing.
const MAX_SPLIT_ROUNDS: usize = 40;

/// A chart with its conformal map onto the unit disk (BFF, Sawhney and Crane 2017), ready to be
/// triangulated.
pub(crate) struct ChartDomain<'a> {
    pub chart: &'a Chart,
    pub lift: Lift<'a>,
    /// The chart's boundary loop (chart vertices, surface on the left).
    pub boundary: Vec<u32>,
    /// The chart map, one point per chart vertex.
    pub uv: Vec<[f64; 2]>,
    /// Relative target size per chart vertex.
    pub factors: Vec<f64>,
    /// Per chart face, its surface area over its domain area (`e^{2 lambda}`, the conformal
    /// factor squared).
    area_ratio: Vec<f64>,
    /// Feature edges inside the chart, as input edges (smaller vertex first;
    /// [`crate::features`]).
    features: HashSet<[u32; 2]>,
    /// Input vertex -> chart vertex, for the input vertices with one chart copy.
    chart_vertex: HashMap<u32, u32>,
    /// Directed chart edge -> (chart face, corner where the edge starts).
    edge_faces: HashMap<(u32, u32), (u32, usize)>,
}

/// A sized triangulation of one chart's domain with its lift. Vertex `i < loop_len` is
/// constraint loop vertex `i`.
pub(crate) struct SizedDomain {
    pub triangulation: DelaunayTriangulation,
    /// In the chart's mesh.
    pub locations: Vec<PointLocation>,
    pub positions: Vec<[f64; 3]>,
    /// The feature edges kept, in the triangulation's input numbering (loop vertices, then the
    /// feature samples inside the chart).
    feature_edges: Vec<[u32; 2]>,
}

/// A chart's triangulation after the 3D quality pass.
pub(crate) struct ImprovedDomain {
    pub uv: Vec<[f64; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub locations: Vec<PointLocation>,
    pub positions: Vec<[f64; 3]>,
    /// Per vertex, its constraint loop index, or past the loop the index of a feature vertex
    /// inside the chart (`None` for a Steiner point).
    pub source: Vec<Option<u32>>,
    /// The feature edges kept (vertices of this triangulation).
    pub feature_edges: Vec<[u32; 2]>,
    /// Whether every Delaunay refinement finished within its vertex cap.
    pub refinement_complete: bool,
    /// Smallest angle in the plane and on the surface before the quality pass, degrees.
    pub domain_min_angle_deg: f64,
    pub lifted_min_angle_deg: f64,
    pub report: ImproveReport,
    /// Faces still inverted on the surface ([`Lift::inverted`]).
    pub inverted: usize,
}

impl<'a> ChartDomain<'a> {
    /// Maps the chart conformally onto the unit disk, or with `free` onto the domain of least
    /// area distortion (BFF with zero scale factor on the boundary, so boundary lengths are kept);
    /// `input_factors` are the relative sizes per input vertex, `input_features` the input's
    /// feature edges (smaller vertex first).
    pub fn new(
        chart: &'a Chart,
        input_factors: &[f64],
        free: bool,
        input_features: &HashSet<[u32; 2]>,
    ) -> Result<Self, RemeshError> {
        let boundary = if free {
            DiskBoundary::Free
        } else {
            DiskBoundary::Disk
        };
        let map = disk_map(&chart.mesh, &DiskOptions::default().with_boundary(boundary))?;
        let lift = Lift::new(&chart.mesh, &map.uv)?;
        // Interior chart edges (both directions present) whose input edge is a feature.
        let origin = &chart.vertex_origin;
        let mut edge_faces = HashMap::new();
        for (f, t) in chart.mesh.triangles().iter().enumerate() {
            for c in 0..3 {
                edge_faces.insert((t[c], t[(c + 1) % 3]), (f as u32, c));
            }
        }
        // Edges at a chord's midpoint are no input edges.
        let copied = |v: u32| (v as usize) < origin.len();
        let features: HashSet<[u32; 2]> = edge_faces
            .keys()
            .filter(|&&(a, b)| a < b && copied(a) && copied(b) && edge_faces.contains_key(&(b, a)))
            .map(|&(a, b)| {
                let (i, j) = (origin[a as usize], origin[b as usize]);
                [i.min(j), i.max(j)]
            })
            .filter(|e| input_features.contains(e))
            .collect();
        let mut copies: HashMap<u32, Option<u32>> = HashMap::new();
        for (v, &o) in origin.iter().enumerate() {
            copies
                .entry(o)
                .and_modify(|c| *c = None)
                .or_insert(Some(v as u32));
        }
        let chart_vertex = copies
            .into_iter()
            .filter_map(|(o, c)| Some((o, c?)))
            .collect();
        let surface_areas = koebe_mesh::geometry::face_areas(&chart.mesh);
        let area_ratio = chart
            .mesh
            .triangles()
            .iter()
            .zip(&surface_areas)
            .map(|(t, a)| {
                let domain = 0.5 * orient2(t.map(|v| map.uv[v as usize]));
                if domain > 0.0 {
                    a / domain
                } else {
                    0.0
                }
            })
            .collect();
        Ok(Self {
            chart,
            area_ratio,
            lift,
            boundary: map.boundary_loop,
            factors: chart.vertex_values(input_factors),
            uv: map.uv,
            features,
            chart_vertex,
            edge_faces,
        })
    }

    /// The chart face holding directed boundary edge `(a, b)` and the corner of `a` in it.
    pub fn boundary_face(&self, a: u32, b: u32) -> (u32, usize) {
        self.edge_faces[&(a, b)]
    }

    /// The feature samples inside the chart (numbered after the loop's vertices) and the feature
    /// edges between consecutive samples of each feature chain ([`crate::seams`] samples feature
    /// lines like seams) that runs inside the chart, in that numbering. A chain ends at a loop
    /// vertex where it meets the chart boundary (a seam node); a chain whose end the loop lacks
    /// is left out.
    fn feature_constraints(
        &self,
        constraint: &[LoopPoint],
        chains: &[Vec<ChainPoint>],
    ) -> (Vec<LoopPoint>, Vec<[u32; 2]>) {
        let on_loop: HashMap<u32, u32> = constraint
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match p.key {
                SeamKey::Node(v) => Some((v, i as u32)),
                SeamKey::Sample { .. } => None,
            })
            .collect();
        let mut is_boundary = vec![false; self.uv.len()];
        for &v in &self.boundary {
            is_boundary[v as usize] = true;
        }
        let mut points: Vec<LoopPoint> = Vec::new();
        let mut number: HashMap<SeamKey, u32> = HashMap::new();
        let mut edges = Vec::new();
        for chain in chains {
            let inside = chain.iter().all(|p| {
                let (a, b) = p.edge;
                self.features.contains(&[a.min(b), a.max(b)])
            });
            if !inside {
                continue;
            }
            // Each sample: a loop vertex, or a point on its chart edge.
            let resolved: Option<Vec<Result<u32, LoopPoint>>> = chain
                .iter()
                .map(|p| {
                    if let SeamKey::Node(v) = p.key {
                        if let Some(&i) = on_loop.get(&v) {
                            return Some(Ok(i));
                        }
                    }
                    let a = *self.chart_vertex.get(&p.edge.0)?;
                    let b = *self.chart_vertex.get(&p.edge.1)?;
                    let at_end = (p.t <= 0.0 && is_boundary[a as usize])
                        || (p.t >= 1.0 && is_boundary[b as usize]);
                    if at_end {
                        return None;
                    }
                    let (face, corner) = *self.edge_faces.get(&(a, b))?;
                    let mut barycentric = [0.0; 3];
                    barycentric[corner] = 1.0 - p.t;
                    barycentric[(corner + 1) % 3] = p.t;
                    let (pa, pb) = (self.uv[a as usize], self.uv[b as usize]);
                    Some(Err(LoopPoint {
                        uv: [pa[0] + p.t * (pb[0] - pa[0]), pa[1] + p.t * (pb[1] - pa[1])],
                        position: p.position,
                        location: PointLocation { face, barycentric },
                        key: p.key,
                    }))
                })
                .collect();
            let Some(resolved) = resolved else {
                continue;
            };
            let index: Vec<u32> = resolved
                .into_iter()
                .map(|r| match r {
                    Ok(i) => i,
                    Err(point) => *number.entry(point.key).or_insert_with(|| {
                        points.push(point);
                        (constraint.len() + points.len() - 1) as u32
                    }),
                })
                .collect();
            edges.extend(
                index
                    .windows(2)
                    .filter(|w| w[0] != w[1])
                    .map(|w| [w[0], w[1]]),
            );
        }
        (points, edges)
    }

    /// Triangulates the domain inside `constraint`, with the feature lines `feature_chains`
    /// (sampled) kept as edges, for target length `h` (at relative size 1),
    /// adding at most about `expected_vertices` Steiner points times four; faces farther than
    /// `max_deviation` from the surface are split too.
    pub fn triangulate(
        &self,
        constraint: &[LoopPoint],
        feature_chains: &[Vec<ChainPoint>],
        h: f64,
        min_angle_deg: f64,
        expected_vertices: usize,
        max_deviation: Option<f64>,
    ) -> Result<SizedDomain, RemeshError> {
        let points: Vec<[f64; 2]> = constraint.iter().map(|p| p.uv).collect();
        let (feature_points, wanted) = self.feature_constraints(constraint, feature_chains);
        let loose: Vec<[f64; 2]> = feature_points.iter().map(|p| p.uv).collect();
        let mut cdt = ConstrainedDelaunay::new(std::slice::from_ref(&points), &loose)?;
        // A feature edge the resampled boundary's chords cut (its inner end lies in the sliver
        // between a chord and the input boundary) is left out.
        let feature_edges: Vec<[u32; 2]> = wanted
            .into_iter()
            .filter(|e| {
                cdt.add_interior_constraint(e[0] as usize, e[1] as usize)
                    .is_ok()
            })
            .collect();
        let refinement = RefinementOptions::new()
            .with_angle_limit(min_angle_deg)
            .keep_constraint_edges(true)
            .with_max_added_vertices(4 * expected_vertices + 1000);
        let mut complete = cdt.refine(&refinement)?;
        let target_area = |len: f64| SPLIT_RATIO * 3f64.sqrt() / 4.0 * len * len;
        let triangles = self.chart.mesh.triangles();
        let mut round = 0;
        // Across the rounds, the Steiner points' lifts and the faces found not to need a split:
        // a face whose corners are unchanged is judged the same way again.
        let mut lifted = HashMap::new();
        let mut settled: HashSet<[u64; 6]> = HashSet::new();
        loop {
            let (t, locations, positions) =
                self.lift_triangulation(&cdt, constraint, &feature_points, &mut lifted);
            if round == MAX_SPLIT_ROUNDS || !complete {
                return Ok(SizedDomain {
                    triangulation: t,
                    locations,
                    positions,
                    feature_edges,
                });
            }
            let size: Vec<f64> = locations
                .par_iter()
                .map(|l| h * interpolate_scalar(triangles, &self.factors, l))
                .collect();
            // Whether a face is split, and where: too large on the surface, inverted on it, or
            // (with a largest deviation) too far off it.
            let judge = |tri: &[u32; 3]| -> Option<[f64; 2]> {
                let p = tri.map(|v| positions[v as usize]);
                let area = 0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
                let len = tri.iter().map(|&v| size[v as usize]).sum::<f64>() / 3.0;
                let q = tri.map(|v| t.points[v as usize]);
                let centroid = [
                    (q[0][0] + q[1][0] + q[2][0]) / 3.0,
                    (q[0][1] + q[1][1] + q[2][1]) / 3.0,
                ];
                let at = self.lift.locate(centroid);
                // The surface area over the face by the conformal factor at its centroid:
                // over a protrusion or into a crease it exceeds the flat lifted area.
                let domain_area = 0.5 * orient2(q);
                let surface_area = area.max(domain_area * self.area_ratio[at.face as usize]);
                let target = target_area(len);
                if surface_area > target {
                    return Some(centroid);
                }
                // Faces much smaller than their target are left alone: next to an
                // unsplittable boundary chord, or in a fold narrower than any face, splitting
                // would never end.
                let corner_faces = tri.map(|v| locations[v as usize].face);
                if surface_area >= target * MIN_INVERTED_SPLIT_AREA
                    && self.lift.inverted(p, corner_faces, centroid)
                {
                    return Some(centroid);
                }
                // The surface point over the domain centroid against the face's plane.
                let limit = max_deviation?;
                if surface_area < target * MIN_DEVIATION_SPLIT_AREA {
                    return None;
                }
                let on_surface = self.lift.position(&at);
                let flat = [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0);
                let normal = cross(sub(p[1], p[0]), sub(p[2], p[0]));
                let off_plane = dot(sub(on_surface, flat), normal).abs() / norm(normal);
                (off_plane > limit).then_some(centroid)
            };
            let judged: Vec<([u64; 6], Option<[f64; 2]>)> = t
                .triangles
                .par_iter()
                .filter_map(|tri| {
                    let key = face_key(tri.map(|v| t.points[v as usize]));
                    (!settled.contains(&key)).then(|| (key, judge(tri)))
                })
                .collect();
            let mut split = Vec::new();
            for (key, at) in judged {
                match at {
                    Some(p) => split.push(p),
                    None => {
                        settled.insert(key);
                    }
                }
            }
            if split.is_empty() {
                return Ok(SizedDomain {
                    triangulation: t,
                    locations,
                    positions,
                    feature_edges,
                });
            }
            for p in split {
                // A centroid on top of a vertex cannot happen in a face of positive area; any
                // refusal is skipped, but not a failure inside spade.
                if let Err(e @ DelaunayError::Internal { .. }) = cdt.insert(p) {
                    return Err(e.into());
                }
            }
            complete = cdt.refine(&refinement)?;
            round += 1;
        }
    }

    /// The triangulation of `cdt` with the surface point and input location of each vertex
    /// (constraint vertices take theirs from `constraint`, shared with the other charts,
    /// and the feature samples from `features`). The Steiner points are lifted once: `lifted`
    /// keeps their lifts by position across the rounds of one sizing.
    fn lift_triangulation(
        &self,
        cdt: &ConstrainedDelaunay,
        constraint: &[LoopPoint],
        features: &[LoopPoint],
        lifted: &mut HashMap<[u64; 2], (PointLocation, [f64; 3])>,
    ) -> (DelaunayTriangulation, Vec<PointLocation>, Vec<[f64; 3]>) {
        let t = cdt.triangulation(true);
        let fresh: Vec<[f64; 2]> = t
            .points
            .iter()
            .zip(&t.source)
            .filter(|&(p, s)| s.is_none() && !lifted.contains_key(&point_key(*p)))
            .map(|(p, _)| *p)
            .collect();
        let (fresh_locations, fresh_positions) = self.lift.lift_all(&fresh);
        for ((p, l), x) in fresh.iter().zip(fresh_locations).zip(fresh_positions) {
            lifted.insert(point_key(*p), (l, x));
        }
        let (locations, positions) = t
            .points
            .iter()
            .zip(&t.source)
            .map(|(p, s)| {
                let given = s.and_then(|i| {
                    let i = i as usize;
                    constraint
                        .get(i)
                        .or_else(|| features.get(i - constraint.len()))
                });
                match given {
                    Some(q) => (q.location, q.position),
                    // Every Steiner point was lifted above.
                    None => lifted.get(&point_key(*p)).copied().unwrap_or_else(|| {
                        let l = self.lift.locate(*p);
                        (l, self.lift.position(&l))
                    }),
                }
            })
            .unzip();
        (t, locations, positions)
    }

    /// The 3D quality pass ([`improve`]) on a sized triangulation, with the faces it leaves
    /// inverted on the surface counted. Constraint vertices stay.
    pub fn improve(&self, sized: SizedDomain, min_angle_deg: f64, sweeps: usize) -> ImprovedDomain {
        let SizedDomain {
            triangulation: t,
            locations,
            positions,
            feature_edges,
        } = sized;
        let mut local = HashMap::new();
        for (v, s) in t.source.iter().enumerate() {
            if let Some(i) = s {
                local.insert(*i, v as u32);
            }
        }
        let feature_edges: Vec<[u32; 2]> = feature_edges
            .iter()
            .filter_map(|e| Some([*local.get(&e[0])?, *local.get(&e[1])?]))
            .collect();
        let locked: HashSet<(u32, u32)> = feature_edges
            .iter()
            .map(|e| (e[0].min(e[1]), e[0].max(e[1])))
            .collect();
        let mut out = ImprovedDomain {
            refinement_complete: t.refinement_complete,
            domain_min_angle_deg: min_angle_planar(&t.points, &t.triangles),
            lifted_min_angle_deg: crate::quality::min_angle_deg(&positions, &t.triangles),
            uv: t.points,
            triangles: t.triangles,
            locations,
            positions,
            source: t.source,
            feature_edges,
            report: ImproveReport::default(),
            inverted: 0,
        };
        let fixed: Vec<bool> = out.source.iter().map(|s| s.is_some()).collect();
        out.report = improve(
            &mut out.uv,
            &mut out.triangles,
            &mut out.locations,
            &mut out.positions,
            &fixed,
            &locked,
            &self.lift,
            min_angle_deg,
            sweeps,
        );
        if out.report.collapses > 0 {
            out.drop_unused_vertices();
        }
        out.inverted = out
            .triangles
            .iter()
            .filter(|tri| {
                let q = tri.map(|v| out.uv[v as usize]);
                let centroid = [
                    (q[0][0] + q[1][0] + q[2][0]) / 3.0,
                    (q[0][1] + q[1][1] + q[2][1]) / 3.0,
                ];
                let corners = tri.map(|v| out.positions[v as usize]);
                let faces = tri.map(|v| out.locations[v as usize].face);
                self.lift.inverted(corners, faces, centroid)
            })
            .count();
        out
    }
}

impl ImprovedDomain {
    /// Removes the vertices no face uses (those the quality pass collapsed), keeping the order
    /// of the others.
    fn drop_unused_vertices(&mut self) {
        let mut used = vec![false; self.uv.len()];
        for &v in self.triangles.iter().flatten() {
            used[v as usize] = true;
        }
        let mut index = vec![u32::MAX; used.len()];
        for (kept, (i, _)) in index.iter_mut().zip(&used).filter(|(_, &u)| u).enumerate() {
            *i = kept as u32;
        }
        keep_where(&mut self.uv, &used);
        keep_where(&mut self.locations, &used);
        keep_where(&mut self.positions, &used);
        keep_where(&mut self.source, &used);
        for t in self.triangles.iter_mut() {
            *t = t.map(|v| index[v as usize]);
        }
        for e in self.feature_edges.iter_mut() {
            *e = e.map(|v| index[v as usize]);
        }
    }
}

/// Keeps the items whose flag in `keep` is set, in order.
fn keep_where<T: Copy>(items: &mut Vec<T>, keep: &[bool]) {
    *items = items
        .iter()
        .zip(keep)
        .filter(|(_, &k)| k)
        .map(|(x, _)| *x)
        .collect();
}

/// Smallest corner angle of a planar triangulation, degrees.
fn min_angle_planar(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> f64 {
    let lifted: Vec<[f64; 3]> = points.iter().map(|p| [p[0], p[1], 0.0]).collect();
    crate::quality::min_angle_deg(&lifted, triangles)
}

/// A domain point by its coordinates' bits (the points of a triangulation are distinct).
fn point_key(p: [f64; 2]) -> [u64; 2] {
    [p[0].to_bits(), p[1].to_bits()]
}

/// A domain triangle by its corners' bits, in a fixed order whatever the corners' order.
fn face_key(q: [[f64; 2]; 3]) -> [u64; 6] {
    let mut k = q.map(point_key);
    k.sort_unstable();
    [k[0][0], k[0][1], k[1][0], k[1][1], k[2][0], k[2][1]]
}

/// Twice the signed area of a planar triangle (positive counter-clockwise).
fn orient2(q: [[f64; 2]; 3]) -> f64 {
    (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0])
}
