//! Remeshing a surface on the conformal parameter domains of its charts.
//!
//! 1. The surface is cut into disk charts ([`crate::chart`]); each is mapped conformally onto the
//!    unit disk (BFF, Sawhney and Crane 2017), whose image, a convex polygon inscribed in the
//!    circle, is its parameter domain. Convexity matters: every chord between two boundary
//!    samples stays inside the map (a resampled boundary never leaves the surface), and no two
//!    constraint edges meet at a small angle, so refinement reaches its angle limit up to the
//!    boundary. The map of minimal area distortion (free boundary) has neither property on a scan
//!    with a ragged boundary.
//! 2. The chart boundaries become constraint loops sampled once per seam (module `seams`): the
//!    input boundary vertices ([`BoundaryMode::Keep`]) or points resampled along the input edges
//!    at the target spacing ([`BoundaryMode::Resample`]); either way every output vertex on a
//!    boundary or seam lies on the input's edges there, and the loops are never split.
//! 3. Delaunay refinement with an angle limit, then rounds of splitting and refining again
//!    (module `domain`): every face whose surface area (the larger of its flat lifted area and its
//!    domain area times the input's area ratio `e^{2 lambda}` under its centroid, which sees a
//!    protrusion or a crease the corners miss) exceeds its local target, every face turned
//!    against the surface, and with [`RemeshOptions::max_deviation`] every face whose plane
//!    strays too far from the surface. A 3D target edge length `h` thereby becomes a domain
//!    length `h e^-lambda` face by face. With [`TargetSize::Vertices`] the length is
//!    calibrated until the vertex count is within 2% of the target.
//! 4. Each vertex is lifted by point location in its chart's map and barycentric interpolation of
//!    the input positions; the locations are returned so that any per-vertex data can be carried
//!    over ([`Remeshed::transfer`]).
//! 5. A 3D quality pass per chart ([`crate::improve`]) so that the angle bound holds on the
//!    surface; seam vertices stay, and the charts are welded at their shared seam samples.

use crate::chart::{charts, is_disk, ChartLayout};
use crate::domain::{ChartDomain, ImprovedDomain, SizedDomain};
use crate::error::RemeshError;
use crate::features::{boundary_corners, feature_edges};
use crate::improve::ImproveReport;
use crate::seams::{ChainPoint, ChainSamples, LoopPoint, SeamGraph, SeamKey};
use crate::sizing::{boundary_spacing_caps, curvature_size_factors};
use crate::transport::transport_size_factors;
use koebe_discrete::delaunay::DelaunayError;
use koebe_discrete::locate::{interpolate, PointLocation};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use serde::Serialize;
use std::collections::{HashMap, HashSet};

/// How large the output triangles should be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TargetSize {
    /// About this many output vertices (within 2% before the quality pass, whose collapses remove a
    /// few where the map crushes the surface).
    Vertices(usize),
    /// This edge length on the surface, in the input's units (the length at zero curvature in
    /// adaptive mode).
    EdgeLength(f64),
}

/// How [`RemeshOptions::adaptive`] grades the size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AdaptiveSampling {
    /// Target lengths from the total curvature, reached by splitting ([`crate::sizing`]).
    Sizing,
    /// Sampled uniformly on the curvature-sensitive map of each chart, the optimal transport of
    /// `e^{2 lambda} + C |K|` to the uniform measure on the disk: target lengths from the map's
    /// area ratio, so that the vertex density on the surface follows `1 + C |K| A / K_tot`
    /// ([`crate::transport`]); `C = 0` samples uniformly on the area-preserving map.
    Transport,
}

/// Which points make the output boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BoundaryMode {
    /// The input boundary vertices, all of them.
    Keep,
    /// Points on the input boundary spaced at the target length (by arc length on the surface).
    Resample,
}

/// Options of [`remesh_surface`] and [`remesh_disk`]; `Default`: 10 000 vertices, uniform, 30 degrees, resampled
/// boundary, 12 quality sweeps, faces split by size alone.
#[derive(Clone, Debug, PartialEq)]
pub struct RemeshOptions {
    /// Output size.
    pub size: TargetSize,
    /// Curvature adaptivity `C >= 0` of [`crate::sizing`] (0: uniform), or with
    /// [`AdaptiveSampling::Transport`] the weight of the curvature measure.
    pub adaptive: f64,
    /// How `adaptive` grades the size.
    pub sampling: AdaptiveSampling,
    /// Smallest angle to reach on the surface, degrees (at most 30: Delaunay refinement above it
    /// may not end).
    pub min_angle_deg: f64,
    /// Which points make the boundary.
    pub boundary: BoundaryMode,
    /// Most sweeps of the 3D quality pass (edge flips and domain smoothing).
    pub quality_sweeps: usize,
    /// Faces whose plane lies farther than this from the surface point over their domain
    /// centroid (a share of the input's bounding-box diagonal) are split down to a sixteenth of
    /// their target area, so that deep narrow creases (closed eyes, lips) and sharp tips that the
    /// target size would bridge get triangles of their own, and the boundary is sampled densely
    /// enough that its chords stay this close where it bends, its corners that no chord between
    /// samples could follow being kept ([`crate::sizing::boundary_spacing_caps`]); `None` (the
    /// default) sizes by the target alone.
    pub max_deviation: Option<f64>,
    /// Feature edges: input edges whose faces' normals differ by more than this many degrees are
    /// kept as output edges ([`crate::features`]); `None` (the default) keeps none.
    pub features: Option<f64>,
}

impl Default for RemeshOptions {
    fn default() -> Self {
        Self {
            size: TargetSize::Vertices(10_000),
            adaptive: 0.0,
            sampling: AdaptiveSampling::Sizing,
            min_angle_deg: 30.0,
            boundary: BoundaryMode::Resample,
            quality_sweeps: 12,
            max_deviation: None,
            features: None,
        }
    }
}

impl RemeshOptions {
    /// Default options with the given size.
    pub fn new(size: TargetSize) -> Self {
        Self {
            size,
            ..Self::default()
        }
    }

    /// These options with curvature adaptivity `c`.
    pub fn with_adaptive(mut self, c: f64) -> Self {
        self.adaptive = c;
        self
    }

    /// These options sampled uniformly on the curvature-sensitive map of weight `c`
    /// ([`AdaptiveSampling::Transport`]).
    pub fn with_transport_sampling(mut self, c: f64) -> Self {
        self.adaptive = c;
        self.sampling = AdaptiveSampling::Transport;
        self
    }

    /// These options with the angle bound, degrees.
    pub fn with_min_angle(mut self, degrees: f64) -> Self {
        self.min_angle_deg = degrees;
        self
    }

    /// These options with faces split where they stray more than `share` of the bounding-box
    /// diagonal from the surface.
    pub fn with_max_deviation(mut self, share: f64) -> Self {
        self.max_deviation = Some(share);
        self
    }

    /// These options with the input edges sharper than `degrees` kept as feature edges.
    pub fn with_features(mut self, degrees: f64) -> Self {
        self.features = Some(degrees);
        self
    }

    /// These options with the boundary mode.
    pub fn with_boundary(mut self, boundary: BoundaryMode) -> Self {
        self.boundary = boundary;
        self
    }
}

/// How a remeshing went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RemeshReport {
    /// How the surface was cut into charts.
    pub layout: ChartLayout,
    /// Number of charts.
    pub charts: usize,
    /// How the size was graded ([`RemeshOptions::sampling`]).
    pub sampling: AdaptiveSampling,
    /// The surface edge length the last sizing round aimed at (at zero curvature).
    pub target_edge_length: f64,
    /// Sizing rounds (each a full triangulation of every chart) the vertex-count calibration ran.
    pub calibration_rounds: usize,
    /// Whether the last Delaunay refinement of every chart finished within its vertex cap.
    pub refinement_complete: bool,
    /// Smallest angle in the plane (the chart domains) before the 3D quality pass, degrees.
    pub domain_min_angle_deg: f64,
    /// Smallest angle on the surface before the quality pass, degrees.
    pub lifted_min_angle_deg: f64,
    /// What the quality pass did (summed over the charts).
    pub quality: ImproveReport,
    /// Output faces turned against the input surface where they lie (their normal points away
    /// from the input's at two of the input faces under their domain centroid and their corners,
    /// [`crate::lift::Lift::inverted`]).
    pub flipped_faces: usize,
    /// Output edges kept on the input's feature lines (with [`RemeshOptions::features`]).
    pub feature_edges: usize,
}

/// A remeshed surface: plain data.
#[derive(Clone, Debug)]
pub struct Remeshed {
    /// The new mesh on the surface.
    pub mesh: TriMesh,
    /// Each new vertex's position in its chart's parameter domain (for a vertex on a seam, in the
    /// first chart holding it), #V by 2.
    pub uv: Vec<[f64; 2]>,
    /// Each new vertex's input face and barycentric weights in it, #V.
    pub locations: Vec<PointLocation>,
    /// The output's boundary loops.
    pub boundary_loops: Vec<Vec<u32>>,
    /// The output edges that are input feature edges (with [`RemeshOptions::features`]), each
    /// as its two vertices: the creases as polylines.
    pub feature_edges: Vec<[u32; 2]>,
    /// How it went.
    pub report: RemeshReport,
}

impl Remeshed {
    /// Carries per-vertex data of the input (`values[v]` for input vertex `v`, `D` components:
    /// texture coordinates, overlays, labels as numbers) to the new vertices by barycentric
    /// interpolation at their locations. `input_triangles` are the input's faces.
    pub fn transfer<const D: usize>(
        &self,
        input_triangles: &[[u32; 3]],
        values: &[[f64; D]],
    ) -> Vec<[f64; D]> {
        self.locations
            .iter()
            .map(|l| interpolate(input_triangles, values, l))
            .collect()
    }
}

/// Boundary samples are spaced at this share of the target length: about the mean edge length
/// that splitting leaves inside, so that faces along the (unsplittable) boundary are not skinny.
const BOUNDARY_SPACING: f64 = 0.8;
/// Rounds of vertex-count calibration.
const MAX_CALIBRATION_ROUNDS: usize = 8;
/// Most doublings of the seam sampling density when a chart's resampled loop crosses itself.
const MAX_DENSITY: usize = 16;

/// Remeshes a disk-like surface (genus 0, one boundary loop) on its conformal parameter domain
/// (see the module documentation for the steps).
///
/// Fails with [`RemeshError::Topology`] for any other surface (see [`remesh_surface`]), and like
/// [`remesh_surface`].
pub fn remesh_disk(mesh: &TriMesh, options: &RemeshOptions) -> Result<Remeshed, RemeshError> {
    if !is_disk(mesh) {
        let what = Topology::new(mesh)?.describe();
        return Err(RemeshError::Topology(format!(
            "disk remeshing needs genus 0 and one boundary loop; this mesh is {what}"
        )));
    }
    remesh_surface(mesh, options)
}

/// Remeshes any connected orientable surface: a disk on its own domain, a closed genus-0 surface
/// as two hemispheres of its sphere map, any other through its cut graph (see [`crate::chart`]),
/// welded watertight along the seams, with the input's genus and boundary loops.
///
/// Fails with [`RemeshError::Topology`] for a surface that is not one connected orientable
/// manifold, [`RemeshError::Conformal`] for a chart the disk map refuses (degenerate faces),
/// [`RemeshError::InvalidOption`] for a size or angle out of range, and
/// [`RemeshError::Delaunay`] when a chart's domain boundary folds over itself.
pub fn remesh_surface(mesh: &TriMesh, options: &RemeshOptions) -> Result<Remeshed, RemeshError> {
    check_options(options)?;
    let (charts, layout) = charts(mesh)?;
    let topology = Topology::new(mesh)?;
    let factors = match options.sampling {
        AdaptiveSampling::Sizing => {
            curvature_size_factors(mesh, &topology.is_boundary_vertex(), options.adaptive)
        }
        AdaptiveSampling::Transport => {
            transport_size_factors(&charts, mesh.vertex_count(), options.adaptive)?
        }
    };
    let features: HashSet<[u32; 2]> = options
        .features
        .map(|degrees| feature_edges(mesh, degrees))
        .unwrap_or_default()
        .into_iter()
        .collect();
    let mut feature_vertices: HashSet<u32> = features.iter().flatten().copied().collect();
    if let Some(degrees) = options.features {
        feature_vertices.extend(boundary_corners(
            mesh.positions(),
            &topology.boundary_loops,
            degrees,
        ));
    }
    let domains = charts
        .iter()
        .map(|c| ChartDomain::new(c, &factors, layout == ChartLayout::CutGraph, &features))
        .collect::<Result<Vec<_>, RemeshError>>()?;
    let loops: Vec<Vec<u32>> = domains
        .iter()
        .map(|d| {
            d.boundary
                .iter()
                .map(|&v| d.chart.vertex_origin[v as usize])
                .collect()
        })
        .collect();
    let diagonal = crate::quality::bounding_box_diagonal(mesh.positions());
    // With a largest deviation, the boundary is sampled so that its chords stay that close, and
    // its corners that no chord can cut are kept as seam nodes.
    let (spacing_caps, corners) = match options.max_deviation {
        Some(d) => boundary_spacing_caps(mesh.positions(), &topology.boundary_loops, d * diagonal),
        None => (vec![f64::INFINITY; mesh.vertex_count()], Vec::new()),
    };
    let mut seam_nodes = feature_vertices.clone();
    seam_nodes.extend(corners);
    let run = Run {
        mesh,
        domains: &domains,
        seams: SeamGraph::new(&loops, &seam_nodes),
        features: SeamGraph::new(
            &features.iter().map(|e| e.to_vec()).collect::<Vec<_>>(),
            &loops
                .iter()
                .flatten()
                .copied()
                .filter(|v| feature_vertices.contains(v))
                .collect(),
        ),
        factors: &factors,
        options,
        diagonal,
        weighted_area: weighted_area(mesh, &factors),
        spacing_caps,
    };
    let (h, rounds, sized) = run.calibrate()?;
    run.finish(sized, h, rounds, layout)
}

/// One remeshing: the input, its charts, seams and sizes.
struct Run<'a> {
    mesh: &'a TriMesh,
    domains: &'a [ChartDomain<'a>],
    seams: SeamGraph,
    /// The feature lines, as chains sampled like seams.
    features: SeamGraph,
    factors: &'a [f64],
    options: &'a RemeshOptions,
    diagonal: f64,
    weighted_area: f64,
    /// Per input vertex, the longest boundary sample spacing there ([`boundary_spacing_caps`]).
    spacing_caps: Vec<f64>,
}

/// Every chart triangulated for one target length, with its constraint loop.
struct Sized {
    charts: Vec<(Vec<LoopPoint>, SizedDomain)>,
}

impl Sized {
    /// Vertices after the weld: each seam key once.
    fn vertex_count(&self) -> usize {
        let mut keys = std::collections::HashSet::new();
        let mut inner = 0;
        for (constraint, d) in &self.charts {
            inner += d.triangulation.points.len() - constraint.len();
            keys.extend(constraint.iter().map(|p| p.key));
        }
        inner + keys.len()
    }
}

impl Run<'_> {
    /// About how many vertices target length `h` gives.
    fn expected_vertices(&self, h: f64) -> usize {
        (2.0 * self.weighted_area / (3f64.sqrt() * h * h)).ceil() as usize
    }

    /// Triangulates every chart for target length `h`; a resampled loop whose chords cross is
    /// resampled twice as finely, on every seam alike (up to [`MAX_DENSITY`] times).
    fn triangulate(&self, h: f64) -> Result<Sized, RemeshError> {
        let keep = self.options.boundary == BoundaryMode::Keep;
        let positions = self.mesh.positions();
        let spacing = |a: u32, b: u32| {
            let (a, b) = (a as usize, b as usize);
            let target = BOUNDARY_SPACING * h * 0.5 * (self.factors[a] + self.factors[b]);
            target.min(self.spacing_caps[a]).min(self.spacing_caps[b])
        };
        let feature_samples = self.features.sample(positions, spacing, false, 1);
        let feature_chains = self.features.chain_points(&feature_samples);
        let mut density = 1;
        loop {
            let samples = self.seams.sample(positions, spacing, keep, density);
            match self.triangulate_with(&samples, &feature_chains, h) {
                Err(RemeshError::Delaunay(DelaunayError::SelfIntersectingLoop { .. }))
                    if !keep && density < MAX_DENSITY =>
                {
                    density *= 2;
                }
                other => return other,
            }
        }
    }

    fn triangulate_with(
        &self,
        samples: &[ChainSamples],
        feature_chains: &[Vec<ChainPoint>],
        h: f64,
    ) -> Result<Sized, RemeshError> {
        let total = self.weighted_area.max(f64::MIN_POSITIVE);
        let max_deviation = self.options.max_deviation.map(|d| d * self.diagonal);
        let charts = self
            .domains
            .iter()
            .map(|d| {
                let constraint = self.seams.chart_loop(
                    samples,
                    &d.boundary,
                    &d.chart.vertex_origin,
                    &d.uv,
                    |a, b| d.boundary_face(a, b),
                );
                let share = weighted_area(&d.chart.mesh, &d.factors) / total;
                let expected = (share * self.expected_vertices(h) as f64).ceil() as usize;
                let sized = d.triangulate(
                    &constraint,
                    feature_chains,
                    h,
                    self.options.min_angle_deg,
                    expected,
                    max_deviation,
                )?;
                Ok((constraint, sized))
            })
            .collect::<Result<Vec<_>, RemeshError>>()?;
        Ok(Sized { charts })
    }

    /// The target length and its triangulations: the given length, or the one whose vertex
    /// count comes closest to the target. Secant steps on log(count) against log(h) (slope
    /// about -2) until the target is bracketed, then steps between the bracket's ends (the count
    /// is not a smooth function of `h` once faces are split for being inverted or off the
    /// surface, so the bracket keeps the search from bouncing). Returns the length, the rounds
    /// run and the triangulations.
    fn calibrate(&self) -> Result<(f64, usize, Sized), RemeshError> {
        let n = match self.options.size {
            TargetSize::EdgeLength(h) => return Ok((h, 1, self.triangulate(h)?)),
            TargetSize::Vertices(n) => n,
        };
        // n vertices of local size h f cover the area with about 2n faces of area
        // sqrt(3)/4 (h f)^2.
        let mut h = (2.0 * self.weighted_area / (3f64.sqrt() * n as f64)).sqrt();
        let target = (n as f64).ln();
        // (log h, log count) with too many vertices, and with too few.
        let mut dense: Option<(f64, f64)> = None;
        let mut sparse: Option<(f64, f64)> = None;
        let first = self.triangulate(h)?;
        let mut got = (first.vertex_count() as f64).ln();
        let mut best = ((got - target).abs(), h, first);
        let mut rounds = 1;
        while best.0 > 0.02 && rounds < MAX_CALIBRATION_ROUNDS {
            let here = (h.ln(), got);
            if got > target {
                dense = Some(here);
            } else {
                sparse = Some(here);
            }
            let next = match (dense, sparse) {
                (Some(a), Some(b)) => {
                    // Between the ends, by the secant through them, kept off the ends.
                    let slope = (b.1 - a.1) / (b.0 - a.0);
                    let t = if slope < 0.0 {
                        ((target - a.1) / slope / (b.0 - a.0)).clamp(0.2, 0.8)
                    } else {
                        0.5
                    };
                    a.0 + t * (b.0 - a.0)
                }
                _ => here.0 + (target - got) / -2.0,
            };
            h = next.exp();
            let sized = self.triangulate(h)?;
            rounds += 1;
            got = (sized.vertex_count() as f64).ln();
            let miss = (got - target).abs();
            if miss < best.0 {
                best = (miss, h, sized);
            }
        }
        let (_, h, sized) = best;
        Ok((h, rounds, sized))
    }

    /// The quality pass on every chart, the weld, and the report.
    fn finish(
        &self,
        sized: Sized,
        h: f64,
        rounds: usize,
        layout: ChartLayout,
    ) -> Result<Remeshed, RemeshError> {
        let mut report = RemeshReport {
            layout,
            charts: self.domains.len(),
            sampling: self.options.sampling,
            target_edge_length: h,
            calibration_rounds: rounds,
            refinement_complete: true,
            domain_min_angle_deg: 90.0,
            lifted_min_angle_deg: 90.0,
            quality: ImproveReport::default(),
            flipped_faces: 0,
            feature_edges: 0,
        };
        let mut weld: HashMap<SeamKey, u32> = HashMap::new();
        let (mut uv, mut locations, mut positions) = (Vec::new(), Vec::new(), Vec::new());
        let mut triangles = Vec::new();
        let mut features_out = Vec::new();
        for ((constraint, domain), d) in sized.charts.into_iter().zip(self.domains) {
            let improved = d.improve(
                domain,
                self.options.min_angle_deg,
                self.options.quality_sweeps,
            );
            report.refinement_complete &= improved.refinement_complete;
            report.domain_min_angle_deg = report
                .domain_min_angle_deg
                .min(improved.domain_min_angle_deg);
            report.lifted_min_angle_deg = report
                .lifted_min_angle_deg
                .min(improved.lifted_min_angle_deg);
            report.quality.sweeps = report.quality.sweeps.max(improved.report.sweeps);
            report.quality.flips += improved.report.flips;
            report.quality.moves += improved.report.moves;
            report.quality.collapses += improved.report.collapses;
            report.flipped_faces += improved.inverted;
            let ImprovedDomain {
                uv: local_uv,
                triangles: local_triangles,
                locations: local_locations,
                positions: local_positions,
                source,
                feature_edges: local_features,
                ..
            } = improved;
            // Chart vertex -> output vertex, seam vertices merged by key.
            let index: Vec<u32> = source
                .iter()
                .enumerate()
                .map(|(v, s)| {
                    let fresh = uv.len() as u32;
                    let id = match s {
                        Some(i) => match constraint.get(*i as usize) {
                            Some(p) => *weld.entry(p.key).or_insert(fresh),
                            None => fresh,
                        },
                        None => fresh,
                    };
                    if id == fresh {
                        uv.push(local_uv[v]);
                        positions.push(local_positions[v]);
                        locations.push(d.chart.input_location(&local_locations[v]));
                    }
                    id
                })
                .collect();
            features_out.extend(local_features.iter().map(|e| e.map(|v| index[v as usize])));
            triangles.extend(
                local_triangles
                    .iter()
                    .map(|tri| tri.map(|v| index[v as usize])),
            );
        }
        report.feature_edges = features_out.len();
        let mesh = TriMesh::new(positions, triangles)?;
        let boundary_loops = Topology::new(&mesh)?.boundary_loops;
        Ok(Remeshed {
            mesh,
            uv,
            locations,
            boundary_loops,
            feature_edges: features_out,
            report,
        })
    }
}

fn check_options(options: &RemeshOptions) -> Result<(), RemeshError> {
    let bad = |s: String| Err(RemeshError::InvalidOption(s));
    match options.size {
        TargetSize::Vertices(n) if n < 4 => {
            return bad(format!("{n} target vertices (at least 4)"))
        }
        TargetSize::EdgeLength(h) if !(h.is_finite() && h > 0.0) => {
            return bad(format!("edge length {h} (must be positive)"))
        }
        _ => {}
    }
    if !(options.min_angle_deg >= 0.0 && options.min_angle_deg <= 30.0) {
        return bad(format!(
            "minimum angle {} degrees (0 to 30: Delaunay refinement above 30 may not end)",
            options.min_angle_deg
        ));
    }
    if let Some(d) = options.max_deviation {
        if !(d.is_finite() && d > 0.0) {
            return bad(format!("largest deviation {d} (must be positive)"));
        }
    }
    if let Some(f) = options.features {
        if !(f.is_finite() && f > 0.0 && f < 180.0) {
            return bad(format!(
                "feature angle {f} degrees (must lie between 0 and 180)"
            ));
        }
    }
    if !(options.adaptive.is_finite() && options.adaptive >= 0.0) {
        return bad(format!(
            "adaptivity {} (must be at least 0)",
            options.adaptive
        ));
    }
    Ok(())
}

/// `sum_f A_f / f^2` with `f` the face's mean size factor: the area in units of the local size.
fn weighted_area(mesh: &TriMesh, factors: &[f64]) -> f64 {
    let areas = koebe_mesh::geometry::face_areas(mesh);
    mesh.triangles()
        .iter()
        .zip(&areas)
        .map(|(t, a)| {
            let f = t.iter().map(|&v| factors[v as usize]).sum::<f64>() / 3.0;
            a / (f * f)
        })
        .sum()
}
