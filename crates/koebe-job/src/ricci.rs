//! `ricci`: a discrete curvature flow to a prescribed curvature, laid out.
//!
//! - `yamabe` (default): vertex scaling (CETM, Springborn, Schroder, Pinkall 2008) with
//!   intrinsic Delaunay Ptolemy flips; in hyperbolic background for `--target hyperbolic`
//!   (Bobenko, Pinkall, Springborn 2015).
//! - `packing`: circle packing Ricci flow on the fixed triangulation (Chow and Luo 2003) with a
//!   tangency, Thurston or inversive distance pattern, Euclidean or hyperbolic background.

use crate::error::{Context, JobError};
use crate::flow::{cetm_run, flat_torus, write_flow, Domain, FlowLayout, FlowRun};
use crate::job::Run;
use crate::options::{self, Flow, Scheme};
use crate::Stage;
use koebe_conformal::circle_packing::{
    circle_packing_flow, Background, BoundaryCondition, CirclePacking, CirclePackingOptions,
    CirclePattern, InitialRadii,
};
use koebe_conformal::flow::{cetm, spherical_cetm, CetmOptions, CetmTarget};
use koebe_conformal::hyperbolic::{hyperbolic_uniformization, layout_cut_mesh, HyperbolicOptions};
use koebe_discrete::homology::cut_to_disk;
use koebe_discrete::intrinsic::{Geometry, IntrinsicTriangulation};
use koebe_mesh::geometry::{face_areas, face_edge_lengths};
use koebe_mesh::io::read_curvature_file;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use serde_json::{json, Map};
use std::f64::consts::{PI, SQRT_2};
use std::path::Path;
use std::time::Instant;

/// A target curvature (`koebe ricci --target`).
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Flat: a disk with its boundary scale fixed, or a torus.
    Flat,
    /// The round unit sphere.
    Sphere,
    /// Curvature -1 in every triangle, 0 at every vertex.
    Hyperbolic,
    /// One target curvature per vertex.
    Curvatures(Vec<f64>),
}

impl Target {
    /// Parses `flat`, `sphere`, `hyperbolic` or a file name (reading the file).
    pub fn parse(spec: &str, vertex_count: usize) -> Result<Self, JobError> {
        Ok(match spec {
            "flat" => Self::Flat,
            "sphere" => Self::Sphere,
            "hyperbolic" => Self::Hyperbolic,
            file => Self::Curvatures(read_curvature_file(Path::new(file), vertex_count)?),
        })
    }

    /// The name in the report.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Flat => "flat",
            Self::Sphere => "sphere",
            Self::Hyperbolic => "hyperbolic",
            Self::Curvatures(_) => "file",
        }
    }
}

/// The shape of a surface, as the targets need it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Disk,
    Sphere,
    Torus,
    Hyperbolic,
    Other,
}

fn shape_of(t: &Topology) -> Shape {
    if !t.manifold || !t.orientable || t.components != 1 || t.isolated_vertices > 0 {
        return Shape::Other;
    }
    match (t.genus, t.boundary_loops.len()) {
        (Some(0), 1) => Shape::Disk,
        (Some(0), 0) => Shape::Sphere,
        (Some(1), 0) => Shape::Torus,
        (Some(g), 0) if g >= 2 => Shape::Hyperbolic,
        _ => Shape::Other,
    }
}

/// Runs the flow `options.flow` to `options.target` (circle pattern `options.scheme` for
/// packings), lays the result out and stages the outputs. Fails naming the topology when the
/// target does not fit it.
pub(crate) fn ricci(
    run: &mut Run<'_>,
    options: &options::Ricci,
) -> Result<serde_json::Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    run.stage(Stage::Reading)?;
    let target = Target::parse(&options.target, mesh.vertex_count())?;
    run.stage(Stage::Mapping)?;
    let flow = ricci_flow(mesh, label, &target, options.flow, options.scheme)?;
    run.warnings.extend(flow.warnings.iter().cloned());
    write_flow(run, flow)
}

/// The curvature flow `flow` (`koebe ricci`) of `mesh` (named `label` in errors and warnings)
/// to `target`, with the circle pattern `scheme` for packings, laid out. Fails naming the
/// topology when the target does not fit it, and when a circle packing flow does not converge.
pub fn ricci_flow(
    mesh: &TriMesh,
    label: &str,
    target: &Target,
    flow: Flow,
    scheme: Scheme,
) -> Result<FlowRun, JobError> {
    let topology = Topology::new(mesh)?;
    let shape = shape_of(&topology);
    let fits = match target {
        Target::Flat => matches!(shape, Shape::Disk | Shape::Torus),
        Target::Sphere => shape == Shape::Sphere,
        Target::Hyperbolic => shape == Shape::Hyperbolic,
        Target::Curvatures(_) => shape != Shape::Other,
    };
    if !fits {
        let (needs, hint) = match target {
            Target::Flat => (
                "a disk (genus 0, one boundary loop) or a closed torus (genus 1, no boundary)",
                match shape {
                    Shape::Sphere => "; a closed genus-0 surface has no flat metric: use --target sphere, or koebe flatten with cones",
                    Shape::Hyperbolic => "; use --target hyperbolic",
                    _ => "",
                },
            ),
            Target::Sphere => ("a closed genus-0 surface", ""),
            Target::Hyperbolic => (
                "a closed surface of genus 2 or more",
                match shape {
                    Shape::Disk | Shape::Torus => "; use --target flat",
                    Shape::Sphere => "; use --target sphere",
                    _ => "",
                },
            ),
            Target::Curvatures(_) => (
                "a connected orientable manifold that is a disk or closed",
                "",
            ),
        };
        return Err(JobError::Topology {
            needs: format!("--target {} needs {needs}", target.name()),
            input: label.to_string(),
            found: topology.describe(),
            hint: hint.to_string(),
        });
    }
    let start = Instant::now();
    let flow_kind = flow;
    let mut flow = match flow_kind {
        Flow::Yamabe => yamabe(mesh, label, target, shape, start)?,
        Flow::Packing => packing(mesh, label, target, shape, scheme, start)?,
    };
    if let Target::Curvatures(k) = target {
        let tri = IntrinsicTriangulation::from_mesh(mesh)?;
        let boundary = tri.boundary_vertex_flags();
        flow.cones = k
            .iter()
            .enumerate()
            .filter(|&(v, &kv)| !boundary[v] && kv.abs() > 1e-12)
            .map(|(v, &kv)| (v, kv))
            .collect();
        if shape == Shape::Disk && !flow.cones.is_empty() {
            flow.warnings.push(format!(
                "{} interior vertices of the disk {label} have a nonzero target; the layout is not cut through them and does not close around them (seam gap {:.3e}); koebe flatten --cones FILE cuts through cones",
                flow.cones.len(),
                flow.layout.seam_gap.unwrap_or(f64::NAN)
            ));
        }
    }
    flow.head.insert("target".into(), json!(target.name()));
    flow.head.insert("flow".into(), json!(flow_kind.name()));
    Ok(flow)
}

/// The discrete Yamabe flow (CETM with Ptolemy flips; hyperbolic uniformization for the
/// hyperbolic target).
fn yamabe(
    mesh: &TriMesh,
    label: &str,
    target: &Target,
    shape: Shape,
    start: Instant,
) -> Result<FlowRun, JobError> {
    let options = CetmOptions::default();
    let tri = IntrinsicTriangulation::from_mesh(mesh)
        .context(|| format!("the triangulation of {label}"))?;
    let cetm_target = match target {
        Target::Sphere => return spherical(mesh, label, start),
        Target::Hyperbolic => return hyperbolic_yamabe(mesh, label, start),
        Target::Flat if shape == Shape::Disk => {
            CetmTarget::flat_with_boundary_scale(&tri, &vec![0.0; tri.vertex_count()])?
        }
        Target::Flat => {
            let flow = flat_torus(&tri, &options)
                .context(|| format!("Yamabe flow (CETM) of the torus {label}"))?;
            let flat = flow.flat_layout()?;
            let layout = FlowLayout::from_cut(mesh, &flat.cut, flat.uv, flat.seam_gap)?;
            let mut run = cetm_run("yamabe-cetm", start, &flow, Vec::new(), layout);
            run.extra.insert("tau".into(), json!(flat.tau));
            return Ok(run);
        }
        Target::Curvatures(k) => CetmTarget::curvatures(k),
    };
    let flow =
        cetm(&tri, &cetm_target, &options).context(|| format!("Yamabe flow (CETM) of {label}"))?;
    let flat = flow.flat_layout()?;
    let layout = FlowLayout::from_cut(mesh, &flat.cut, flat.uv, flat.seam_gap)?;
    let mut run = cetm_run("yamabe-cetm", start, &flow, Vec::new(), layout);
    if let Some(tau) = flat.tau {
        run.extra.insert("tau".into(), json!(tau));
    }
    Ok(run)
}

/// The spherical Yamabe flow (CETM in spherical background with Ptolemy flips) onto the unit
/// sphere, one position per input vertex.
fn spherical(mesh: &TriMesh, label: &str, start: Instant) -> Result<FlowRun, JobError> {
    let map = spherical_cetm(mesh, &CetmOptions::default())
        .context(|| format!("spherical Yamabe flow of {label}"))?;
    let mut extra = Map::new();
    extra.insert("spherical_area".into(), json!(map.area));
    extra.insert("chord_error".into(), json!(map.chord_error));
    extra.insert("centroid_norm".into(), json!(map.centroid_norm));
    extra.insert("delaunay".into(), json!(map.delaunay));
    Ok(FlowRun {
        method: "yamabe-spherical".to_string(),
        seconds: start.elapsed().as_secs_f64(),
        iterations: map.iterations,
        curvature_residual: map.curvature_residual,
        converged: map.converged,
        flips: map.flips,
        cones: Vec::new(),
        layout: FlowLayout {
            mesh: mesh.clone(),
            uv: Vec::new(),
            original_vertex: (0..mesh.vertex_count() as u32).collect(),
            seam_gap: None,
            placed_by_nearest_copy: 0,
        },
        domain: Domain::Sphere(map.positions),
        extra,
        head: Map::new(),
        without_cones: None,
        warnings: Vec::new(),
    })
}

/// Hyperbolic uniformization (Yamabe flow in hyperbolic background) laid out in the Poincare
/// disk.
fn hyperbolic_yamabe(mesh: &TriMesh, label: &str, start: Instant) -> Result<FlowRun, JobError> {
    let map = hyperbolic_uniformization(mesh, &HyperbolicOptions::default())
        .context(|| format!("hyperbolic Yamabe flow of {label}"))?;
    let report = &map.report;
    let mut extra = Map::new();
    extra.insert("genus".into(), json!(report.genus));
    extra.insert("hyperbolic_area".into(), json!(report.hyperbolic_area));
    extra.insert("relation_error".into(), json!(report.relation_error));
    extra.insert("isometry_error".into(), json!(report.isometry_error));
    Ok(FlowRun {
        method: "yamabe-hyperbolic".to_string(),
        seconds: start.elapsed().as_secs_f64(),
        iterations: report.iterations,
        curvature_residual: report.curvature_residual,
        converged: report.converged,
        flips: report.flips,
        cones: Vec::new(),
        layout: FlowLayout {
            mesh: map.cut.mesh.clone(),
            uv: map.positions.clone(),
            original_vertex: map.cut.original_vertex.clone(),
            seam_gap: None,
            placed_by_nearest_copy: 0,
        },
        domain: Domain::Poincare,
        extra,
        head: Map::new(),
        without_cones: None,
        warnings: Vec::new(),
    })
}

/// The circle packing Ricci flow with the pattern `scheme`, laid out in the plane (Euclidean)
/// or the Poincare disk (hyperbolic).
fn packing(
    mesh: &TriMesh,
    label: &str,
    target: &Target,
    shape: Shape,
    scheme: Scheme,
    start: Instant,
) -> Result<FlowRun, JobError> {
    let background = match target {
        Target::Sphere => {
            return Err(JobError::InvalidOption {
                option: "target",
                reason: "--target sphere: the circle packing flow has Euclidean and hyperbolic backgrounds only; use --flow yamabe".into(),
            })
        }
        Target::Hyperbolic => Background::Hyperbolic,
        _ => Background::Euclidean,
    };
    // In the hyperbolic background lengths are absolute: scale the mesh to the area 4 pi (g - 1)
    // of the result, so that the initial radii are of the right size.
    let scaled;
    let fitted = if background == Background::Hyperbolic {
        let genus = (2 - Topology::new(mesh)?.euler_characteristic) / 2;
        let area: f64 = face_areas(mesh).iter().sum();
        let s = (4.0 * PI * (genus as f64 - 1.0) / area).sqrt();
        scaled = TriMesh::new(
            mesh.positions().iter().map(|p| p.map(|x| s * x)).collect(),
            mesh.triangles().to_vec(),
        )?;
        &scaled
    } else {
        mesh
    };
    let (pattern, u0) = circle_pattern(fitted, background, scheme)
        .context(|| format!("the circle pattern of {label}"))?;
    let options = CirclePackingOptions {
        target_curvature: match target {
            Target::Curvatures(k) => Some(k.clone()),
            _ => None,
        },
        boundary: if *target == Target::Flat && shape == Shape::Disk {
            BoundaryCondition::FixedRadii
        } else {
            BoundaryCondition::PrescribedCurvature
        },
        ..CirclePackingOptions::default()
    };
    let packed = circle_packing_flow(&pattern, &u0, &options)
        .context(|| format!("circle packing flow of {label}"))?;
    let report = &packed.report;
    if !report.converged {
        return Err(JobError::NotConverged(format!(
            "circle packing flow of {label} did not converge: curvature residual {:.3e} after {} iterations (the target may be out of reach of the {} pattern; try --flow yamabe)",
            report.curvature_residual,
            report.iterations,
            scheme.name()
        )));
    }
    let mut extra = Map::new();
    extra.insert("scheme".into(), json!(scheme.name()));
    extra.insert("background".into(), json!(background));
    let (layout, domain) = match background {
        Background::Euclidean => {
            let (layout, tau) = flat_layout_of(mesh, &packed)?;
            if let Some(tau) = tau {
                extra.insert("tau".into(), json!(tau));
            }
            (layout, Domain::Plane)
        }
        Background::Hyperbolic => (poincare_layout_of(mesh, &packed)?, Domain::Poincare),
    };
    let radii = &packed.radii;
    extra.insert(
        "radius_range".into(),
        json!([
            radii.iter().copied().fold(f64::INFINITY, f64::min),
            radii.iter().copied().fold(0.0, f64::max)
        ]),
    );
    Ok(FlowRun {
        method: format!("packing-{}", scheme.name()),
        seconds: start.elapsed().as_secs_f64(),
        iterations: report.iterations,
        curvature_residual: report.curvature_residual,
        converged: report.converged,
        flips: 0,
        cones: Vec::new(),
        layout,
        domain,
        extra,
        head: Map::new(),
        without_cones: None,
        warnings: Vec::new(),
    })
}

/// The pattern of `scheme` on `mesh` and its initial conformal variables (see [`Scheme`]).
fn circle_pattern(
    mesh: &TriMesh,
    background: Background,
    scheme: Scheme,
) -> Result<(CirclePattern, Vec<f64>), JobError> {
    let shortest = shortest_edges(mesh);
    Ok(match scheme {
        Scheme::Tangency => {
            let pattern = CirclePattern::tangency(mesh, background)?;
            let radii: Vec<f64> = shortest.iter().map(|l| 0.5 * l).collect();
            let u = pattern.conformal_variables(&radii);
            (pattern, u)
        }
        Scheme::Thurston => {
            // With r_i = (shortest edge at i) / sqrt 2, r_i^2 + r_j^2 <= l_ij^2: the fitted
            // inversive distance is at least 0 (an angle of at most pi/2); above 1 it is clamped to
            // tangency.
            let radii: Vec<f64> = shortest.iter().map(|l| l / SQRT_2).collect();
            let (fit, _) = CirclePattern::from_mesh_lengths(
                mesh,
                Background::Euclidean,
                &InitialRadii::Given(radii.clone()),
            )?;
            let angles: Vec<f64> = fit
                .inversive_distances()
                .iter()
                .map(|i| i.clamp(0.0, 1.0).acos())
                .collect();
            let pattern = CirclePattern::thurston(mesh, background, &angles)?;
            let u = pattern.conformal_variables(&radii);
            (pattern, u)
        }
        Scheme::Inversive => {
            CirclePattern::from_mesh_lengths(mesh, background, &InitialRadii::ThirdOfShortestEdge)?
        }
    })
}

/// The shortest edge at every vertex, #V.
fn shortest_edges(mesh: &TriMesh) -> Vec<f64> {
    let mut shortest = vec![f64::INFINITY; mesh.vertex_count()];
    for (t, l) in mesh.triangles().iter().zip(face_edge_lengths(mesh)) {
        for c in 0..3 {
            let v = t[c] as usize;
            shortest[v] = shortest[v].min(l[(c + 1) % 3]).min(l[(c + 2) % 3]);
        }
    }
    shortest
}

/// Lays out a flat packing metric: on a disk uncut, on a closed surface cut along the edges off
/// a spanning tree of its faces (through every vertex, so cones lie on the cut), by
/// [`koebe_conformal::flow::CetmResult::flat_layout`] of the metric taken as a CETM result with
/// no step. Also the modulus `tau` of a torus.
fn flat_layout_of(
    mesh: &TriMesh,
    packed: &CirclePacking,
) -> Result<(FlowLayout, Option<[f64; 2]>), JobError> {
    let tri = IntrinsicTriangulation::from_face_lengths(
        mesh.vertex_count(),
        mesh.triangles(),
        &packed.face_lengths,
    )?;
    let target = if tri.has_boundary() {
        CetmTarget::flat_with_boundary_scale(&tri, &vec![0.0; tri.vertex_count()])?
    } else {
        // The metric's own curvatures: Gauss-Bonnet holds to round-off.
        CetmTarget::curvatures(&tri.angle_defects(Geometry::Euclidean)?)
    };
    let options = CetmOptions {
        max_iterations: 0,
        flips: false,
        ..CetmOptions::default()
    };
    let same = cetm(&tri, &target, &options)?;
    let flat = same.flat_layout()?;
    let tau = flat.tau;
    Ok((
        FlowLayout::from_cut(mesh, &flat.cut, flat.uv, flat.seam_gap)?,
        tau,
    ))
}

/// Lays out a hyperbolic packing metric in the Poincare disk: the surface cut to a disk along
/// its tree-cotree cut graph, developed from its most central face.
fn poincare_layout_of(mesh: &TriMesh, packed: &CirclePacking) -> Result<FlowLayout, JobError> {
    let (cut, he, _) = cut_to_disk(mesh)?;
    let layout = layout_cut_mesh(&cut, &he, &packed.edge_lengths, None)?;
    Ok(FlowLayout {
        mesh: cut.mesh.clone(),
        uv: layout.positions,
        original_vertex: cut.original_vertex.clone(),
        seam_gap: None,
        placed_by_nearest_copy: 0,
    })
}
