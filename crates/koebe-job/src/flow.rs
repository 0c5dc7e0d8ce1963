//! `flatten` and what the curvature flow jobs share: a laid-out metric ([`FlowLayout`]), a
//! finished flow ([`FlowRun`]), its distortion ([`flow_distortion`]), outputs ([`write_flow`]) and
//! report ([`flow_report`]).

use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::measure_flow;
use crate::options;
use crate::options::FlattenMethod;
use crate::pictures;
use crate::report::distortion_fields;
use crate::Stage;
use koebe_conformal::distortion::Distortion;
use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::flow::seam_gap;
use koebe_conformal::flow::{
    bff_cone_flatten, cetm, cone_flatten, unflipped_edges, CetmOptions, CetmResult, CetmTarget,
    ConeFlattening, ConeOptions, ConePlacement, FlowError,
};
use koebe_conformal::seam_repair::repair_seamed_folds;
use koebe_conformal::{planar_distortion, DistortionReport, Summary};
use koebe_discrete::homology::copies_of;
use koebe_discrete::intrinsic::{CutTriangulation, IntrinsicTriangulation};
use koebe_mesh::io::{read_cone_file, WriteOptions};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use serde_json::{json, Map, Value};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;
use std::time::Instant;

/// A metric laid out in the plane or the Poincare disk: the mesh it is drawn on and one position
/// per vertex of it.
#[derive(Clone, Debug)]
pub struct FlowLayout {
    /// The laid-out mesh: the input's faces on copies of its vertices (the input cut open where
    /// the layout is cut), each copy at the 3D position of the input vertex it copies.
    pub mesh: TriMesh,
    /// Position of every vertex of `mesh`.
    pub uv: Vec<[f64; 2]>,
    /// For each vertex of `mesh`, the input vertex it copies.
    pub original_vertex: Vec<u32>,
    /// How far the layout is from seamless: for `flatten`, measured on this layout itself
    /// ([`FlowLayout::measure_seam`]); for the other flows, the largest distance between two
    /// corners of one vertex of the final triangulation in its own layout. `None` for layouts
    /// placed vertex by vertex.
    pub seam_gap: Option<f64>,
    /// Input faces that flips removed from the final triangulation, placed by the nearest
    /// copies of their vertices (see [`FlowLayout::from_cut`]).
    pub placed_by_nearest_copy: usize,
}

impl FlowLayout {
    /// The layout `uv` of `cut` (a cut of an intrinsic triangulation whose vertices are those of
    /// `input`, flipped or not) carried to the faces of `input`. An input face that is still a
    /// face of the triangulation takes the cut vertices of that face (exact). A face that flips
    /// removed takes, of the copies of its vertices, the three closest together in the layout
    /// (the vertex with the fewest copies tried at each of its copies, the others at their
    /// nearest copy, the smallest perimeter winning): right unless a flipped cut edge crosses
    /// the face, which then shows as a distorted or flipped face.
    pub(crate) fn from_cut(
        input: &TriMesh,
        cut: &CutTriangulation,
        uv: Vec<[f64; 2]>,
        seam_gap: f64,
    ) -> Result<Self, JobError> {
        let n = input.vertex_count();
        let copies = copies_of(&cut.original_vertex, n).map_err(|(_, v)| {
            FlowError::InvalidArgument(format!("the cut refers to vertex {v}, beyond the input"))
        })?;
        if let Some(v) = copies.iter().position(|c| c.is_empty()) {
            return Err(FlowError::InvalidArgument(format!(
                "vertex {v} of the input is not in the layout"
            ))
            .into());
        }
        // The faces of the final triangulation by their (sorted) original vertices.
        let mut kept = std::collections::HashMap::new();
        for t in &cut.triangles {
            let mut key = t.map(|c| cut.original_vertex[c as usize]);
            key.sort_unstable();
            kept.entry(key).or_insert(*t);
        }
        let distance = |a: u32, b: u32| {
            let (p, q) = (uv[a as usize], uv[b as usize]);
            (p[0] - q[0]).hypot(p[1] - q[1])
        };
        let nearest = |options: &[u32], to: u32| {
            options
                .iter()
                .copied()
                .min_by(|&a, &b| distance(a, to).total_cmp(&distance(b, to)))
                .unwrap_or(to)
        };
        let mut placed_by_nearest_copy = 0;
        let mut triangles = Vec::with_capacity(input.face_count());
        for t in input.triangles() {
            let mut key = *t;
            key.sort_unstable();
            if let Some(face) = kept.get(&key) {
                let copy_of = |v: u32| {
                    face.iter()
                        .copied()
                        .find(|&c| cut.original_vertex[c as usize] == v)
                        .unwrap_or(v)
                };
                triangles.push(t.map(copy_of));
                continue;
            }
            placed_by_nearest_copy += 1;
            let options = t.map(|v| copies[v as usize].as_slice());
            let anchor = (0..3).min_by_key(|&c| options[c].len()).unwrap_or(0);
            let mut best = (*t, f64::INFINITY);
            for &a in options[anchor] {
                let mut face = [a; 3];
                for c in 0..3 {
                    if c != anchor {
                        face[c] = nearest(options[c], a);
                    }
                }
                let perimeter = distance(face[0], face[1])
                    + distance(face[1], face[2])
                    + distance(face[2], face[0]);
                if perimeter < best.1 {
                    best = (face, perimeter);
                }
            }
            triangles.push(best.0);
        }
        let mut layout = Self::on_copies(input, cut, triangles, uv)?;
        layout.seam_gap = Some(seam_gap);
        layout.placed_by_nearest_copy = placed_by_nearest_copy;
        Ok(layout)
    }

    /// The faces `triangles` on the vertices of `cut` at `uv`, each vertex at the 3D position
    /// of the `input` vertex it copies (no seam gap measured, no face placed by nearest copy).
    fn on_copies(
        input: &TriMesh,
        cut: &CutTriangulation,
        triangles: Vec<[u32; 3]>,
        uv: Vec<[f64; 2]>,
    ) -> Result<Self, JobError> {
        let positions = input.positions();
        let cut_positions: Vec<[f64; 3]> = cut
            .original_vertex
            .iter()
            .map(|&v| positions[v as usize])
            .collect();
        Ok(Self {
            mesh: TriMesh::new(cut_positions, triangles)?,
            uv,
            original_vertex: cut.original_vertex.clone(),
            seam_gap: None,
            placed_by_nearest_copy: 0,
        })
    }

    /// The layout `uv` of `cut`, a cut of the final triangulation of the CETM `flow` that
    /// started from `tri` (the triangulation of `input`), carried to the faces of `input`. When
    /// the cut runs along edges the flow's flips left alone, every input face lies in the chart
    /// of the cut and takes the copies of its wedges
    /// ([`CutTriangulation::input_face_copies`]), so the layout is as seamless as the cut's;
    /// otherwise as [`FlowLayout::from_cut`]. `seam_gap` is measured on the layout written
    /// ([`FlowLayout::measure_seam`], the cones given by `cones`).
    pub(crate) fn of_flat_cut(
        input: &TriMesh,
        tri: &IntrinsicTriangulation,
        flow: &CetmResult,
        cut: &CutTriangulation,
        uv: Vec<[f64; 2]>,
        cones: &[(usize, f64)],
    ) -> Result<Self, JobError> {
        let unflipped = unflipped_edges(tri, flow);
        let mut layout = match cut.input_face_copies(tri, &flow.triangulation, &unflipped) {
            Some(triangles) => Self::on_copies(input, cut, triangles, uv)?,
            None => Self::from_cut(input, cut, uv, f64::NAN)?,
        };
        layout.measure_seam(input.vertex_count(), cones);
        Ok(layout)
    }

    /// Sets `seam_gap` to the gap of this layout's own seam: across every pair of copies of a
    /// cut vertex other than a cone (`cones`, of the `surface_vertices` input vertices), how far
    /// the rigid motions carrying the copies of its cut edges onto their twins disagree
    /// ([`koebe_conformal::flow::seam_gap`]).
    pub(crate) fn measure_seam(&mut self, surface_vertices: usize, cones: &[(usize, f64)]) {
        let mut is_cone = vec![false; surface_vertices];
        for &(c, _) in cones {
            if let Some(flag) = is_cone.get_mut(c) {
                *flag = true;
            }
        }
        self.seam_gap = Some(seam_gap(
            &self.mesh,
            &self.uv,
            &self.original_vertex,
            &is_cone,
        ));
    }

    /// The planar layout of a flat metric found by CETM on `input` (from `tri`), without cones.
    pub(crate) fn of_cetm(
        input: &TriMesh,
        tri: &IntrinsicTriangulation,
        flow: &CetmResult,
    ) -> Result<Self, JobError> {
        let layout = flow.flat_layout()?;
        Self::of_flat_cut(input, tri, flow, &layout.cut, layout.uv, &[])
    }
}

/// How a curvature flow went, with its layout: everything the report of `koebe flatten` or
/// `koebe ricci` says (see [`flow_report`]).
#[derive(Clone, Debug)]
pub struct FlowRun {
    /// The method, as in the report.
    pub method: String,
    /// Wall-clock seconds of the flow and layout.
    pub seconds: f64,
    /// Newton iterations (of the last flow).
    pub iterations: usize,
    /// `max |K - K~|` over the vertices with a curvature target, radians.
    pub curvature_residual: f64,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
    /// Ptolemy flips.
    pub flips: usize,
    /// Cone vertices (input indices) with their curvature.
    pub cones: Vec<(usize, f64)>,
    /// The layout.
    pub layout: FlowLayout,
    /// Where the layout lies.
    pub domain: Domain,
    /// Fields of the report specific to the run.
    pub extra: Map<String, Value>,
    /// The command's own report fields (`cone_placement`; `target` and `flow`).
    pub head: Map<String, Value>,
    /// The log area ratio of the same surface flattened without cones, where it is measured
    /// (cone flattenings of disks and tori).
    pub without_cones: Option<Summary>,
    /// Things the user should know that did not stop the flow, one sentence each.
    pub warnings: Vec<String>,
}

/// Where a flow's layout lies.
#[derive(Clone, Debug)]
pub enum Domain {
    /// The plane (`FlowLayout::uv`).
    Plane,
    /// The Poincare disk (`FlowLayout::uv`, hyperbolic metrics).
    Poincare,
    /// The unit sphere: one unit vector per vertex of `FlowLayout::mesh` (`uv` is unused).
    Sphere(Vec<[f64; 3]>),
}

/// The distortion of `flow`'s layout against the surface (`label` names it in errors): planar
/// in the plane and the Poincare disk, spatial on the sphere (DESIGN section 5).
pub fn flow_distortion(flow: &FlowRun, label: &str) -> Result<Distortion, JobError> {
    let layout = &flow.layout;
    match &flow.domain {
        Domain::Sphere(sphere) => {
            spatial_distortion(&layout.mesh, sphere, Outward::FromCenter([0.0; 3]))
                .context(|| format!("distortion of the sphere of {label}"))
        }
        _ => planar_distortion(&layout.mesh, &layout.uv)
            .context(|| format!("distortion of the layout of {label}")),
    }
}

/// Measures `flow`'s layout against the surface, stages what the outputs ask for and returns the
/// report.
pub(crate) fn write_flow(run: &mut Run<'_>, flow: FlowRun) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    run.stage(Stage::Measuring)?;
    if matches!(flow.domain, Domain::Sphere(_)) && run.outputs.render.is_some() {
        return Err(JobError::UnsupportedOutput {
            command: "ricci",
            output: "render",
            reason: "--render pulls a planar checkerboard back onto the surface; a map onto the sphere has none (--png draws the sphere)",
        });
    }
    let measured = measure_flow(Some(label), mesh, label, &flow)?;
    let distortion = &measured.distortion;
    let layout = &flow.layout;
    let cone_points: Vec<[f64; 2]> = layout
        .original_vertex
        .iter()
        .zip(&layout.uv)
        .filter(|(v, _)| flow.cones.iter().any(|&(c, _)| c == **v as usize))
        .map(|(_, &p)| p)
        .collect();
    let title = match flow.cones.len() {
        0 => flow.method.clone(),
        1 => format!("{}, 1 cone", flow.method),
        n => format!("{}, {n} cones", flow.method),
    };
    let qc = &distortion.per_face.qc_distortion;
    match &flow.domain {
        Domain::Sphere(sphere) => {
            if let Some(path) = run.outputs.map.as_deref() {
                let on_sphere = TriMesh::new(sphere.clone(), layout.mesh.triangles().to_vec())?;
                run.files.mesh(path, &on_sphere, &WriteOptions::default())?;
            }
            run.png(|| pictures::sphere_faces(&layout.mesh, sphere, qc))?;
        }
        domain => {
            run.planar_map(&layout.mesh, &layout.uv)?;
            let triangles = layout.mesh.triangles();
            if matches!(domain, Domain::Poincare) {
                run.png(|| pictures::poincare_checkerboard(triangles, &layout.uv, &title))?;
            } else {
                run.png(|| pictures::cone_layout(triangles, &layout.uv, &cone_points, &title))?;
            }
            run.render(|| pictures::surface_checkerboard(&layout.mesh, &layout.uv))?;
        }
    }
    Ok(run.measured(measured))
}

/// The report of `koebe flatten` and `koebe ricci`: the flow `flow` of the mesh of `head`
/// with the distortion `d` of its layout ([`flow_distortion`]).
pub fn flow_report(
    input: Option<&str>,
    mesh: &TriMesh,
    flow: &FlowRun,
    d: &DistortionReport,
) -> Value {
    let layout = &flow.layout;
    let mut fields = flow.head.clone();
    fields.insert("method".into(), json!(flow.method));
    fields.insert("input".into(), json!(input));
    fields.insert("vertices".into(), json!(mesh.vertex_count()));
    fields.insert("faces".into(), json!(mesh.face_count()));
    fields.insert("seconds".into(), json!(flow.seconds));
    fields.insert("iterations".into(), json!(flow.iterations));
    fields.insert("converged".into(), json!(flow.converged));
    fields.insert("curvature_residual".into(), json!(flow.curvature_residual));
    fields.insert("flips".into(), json!(flow.flips));
    let cones: Vec<Value> = flow
        .cones
        .iter()
        .map(|&(vertex, curvature)| {
            json!({
                "vertex": vertex,
                "curvature": curvature,
                "cone_angle": 2.0 * PI - curvature,
                "quarter_turns": curvature / FRAC_PI_2,
            })
        })
        .collect();
    fields.insert("cones".into(), Value::Array(cones));
    fields.insert("output_vertices".into(), json!(layout.mesh.vertex_count()));
    fields.insert("output_faces".into(), json!(layout.mesh.face_count()));
    fields.insert("seam_gap".into(), json!(layout.seam_gap));
    fields.insert(
        "faces_off_final_triangulation".into(),
        json!(layout.placed_by_nearest_copy),
    );
    fields.extend(flow.extra.clone());
    fields.extend(distortion_fields(d));
    fields.insert(
        "log_area_ratio_without_cones".into(),
        json!(flow.without_cones.as_ref()),
    );
    Value::Object(fields)
}

/// Where the cones of a flattening come from (`koebe flatten --cones`).
#[derive(Clone, Debug, PartialEq)]
pub enum Cones {
    /// No cones.
    None,
    /// This many cones placed greedily.
    Auto(usize),
    /// Cones `(vertex, curvature)` read from a file.
    Given(Vec<(usize, f64)>),
}

impl Cones {
    /// Parses `none`, `auto:N` or a file name (reading the file; `vertex_count` checks the
    /// indices).
    pub fn parse(spec: &str, vertex_count: usize) -> Result<Self, JobError> {
        if spec == "none" {
            return Ok(Self::None);
        }
        if let Some(n) = spec.strip_prefix("auto:") {
            let count: usize =
                n.parse()
                    .ok()
                    .filter(|&c| c > 0)
                    .ok_or_else(|| JobError::InvalidOption {
                        option: "cones",
                        reason: format!("{spec}: expected auto:N with N >= 1"),
                    })?;
            return Ok(Self::Auto(count));
        }
        Ok(Self::Given(read_cone_file(Path::new(spec), vertex_count)?))
    }
}

/// The shape of surface a flattening is asked of.
enum Shape {
    Disk,
    Sphere,
    Torus,
}

/// `flatten`: CETM to a flat metric with the cones `options.cones`, laid out on the input faces.
pub(crate) fn flatten(run: &mut Run<'_>, options: &options::Flatten) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    run.stage(Stage::Reading)?;
    let cones = Cones::parse(&options.cones, mesh.vertex_count())?;
    run.stage(Stage::Mapping)?;
    let flow = flatten_surface_with(mesh, label, cones, options.quarter_turns, options.method)?;
    run.warnings.extend(flow.warnings.iter().cloned());
    write_flow(run, flow)
}

/// Cone flattening (`koebe flatten`) of `mesh` (named `label` in errors and warnings) with the
/// cones `cones` (their curvatures rounded to multiples of pi/2 with `quarter_turns`): a disk, a
/// closed genus-0 surface or a torus with cones by linear boundary first flattening (Sawhney and
/// Crane 2017), cut through the cones and laid out; a disk without cones by CETM (Springborn,
/// Schroder and Pinkall 2008) with its boundary free (minimal area distortion), a torus onto its
/// flat torus; a closed genus-0 surface needs cones.
pub fn flatten_surface(
    mesh: &TriMesh,
    label: &str,
    cones: Cones,
    quarter_turns: bool,
) -> Result<FlowRun, JobError> {
    flatten_surface_with(mesh, label, cones, quarter_turns, FlattenMethod::Auto)
}

/// [`flatten_surface`] with the method of a surface with cones: linear boundary first flattening
/// ([`bff_flatten`]) unless `method` is [`FlattenMethod::Cetm`] (CETM's discretely conformal
/// flat cone metric, laid out on the input faces).
pub fn flatten_surface_with(
    mesh: &TriMesh,
    label: &str,
    cones: Cones,
    quarter_turns: bool,
    method: FlattenMethod,
) -> Result<FlowRun, JobError> {
    let mut warnings = Vec::new();
    let topology = Topology::new(mesh)?;
    let loops = topology.boundary_loops.len();
    let shape = match (topology.genus, loops) {
        _ if !topology.manifold || !topology.orientable || topology.components != 1 => None,
        (Some(0), 1) => Some(Shape::Disk),
        (Some(0), 0) => Some(Shape::Sphere),
        (Some(1), 0) => Some(Shape::Torus),
        _ => None,
    };
    let Some(shape) = shape else {
        return Err(JobError::Topology {
            needs: "flatten needs a disk, a closed genus-0 surface with cones or a closed torus"
                .into(),
            input: label.to_string(),
            found: topology.describe(),
            hint: if loops == 0 && topology.genus.is_some_and(|g| g >= 2) {
                " (a closed surface of genus 2 or more has no flat metric without cones, and cone flattening handles disks, spheres and tori only; see koebe ricci --target hyperbolic)".into()
            } else {
                String::new()
            },
        });
    };
    let tri = IntrinsicTriangulation::from_mesh(mesh)
        .context(|| format!("the triangulation of {label}"))?;
    let cetm_options = CetmOptions::default();
    let start = Instant::now();
    let flat_disk = |tri: &IntrinsicTriangulation| -> Result<CetmResult, JobError> {
        let zero = vec![0.0; tri.vertex_count()];
        let target = CetmTarget::flat_with_boundary_scale(tri, &zero)?;
        cetm(tri, &target, &cetm_options).context(|| format!("flattening {label}"))
    };
    let mut head = Map::new();
    head.insert(
        "cone_placement".into(),
        json!(match &cones {
            Cones::None => "none".to_string(),
            Cones::Auto(n) => format!("auto:{n}"),
            Cones::Given(_) => "file".to_string(),
        }),
    );
    let placement = match cones {
        Cones::None => None,
        Cones::Auto(count) => Some(ConePlacement::Greedy { count }),
        Cones::Given(list) => Some(ConePlacement::Given(list)),
    };
    // Linear boundary first flattening for every surface with cones unless CETM is asked for. On
    // a torus whose cones carry little curvature the cut's sides are related almost by
    // translations, which the linear closure cannot honour: CETM then, with a warning.
    let mut linear = None;
    if let (Some(p), true) = (&placement, method != FlattenMethod::Cetm) {
        match bff_flatten(mesh, label, p, quarter_turns.then_some(FRAC_PI_2)) {
            Ok(flow) => linear = Some(flow),
            Err(e) if matches!(shape, Shape::Torus) && method == FlattenMethod::Auto => {
                let mut why: &dyn std::error::Error = &e;
                while let Some(cause) = why.source() {
                    why = cause;
                }
                warnings.push(format!(
                    "linear cone flattening of {label}: {why}; flattened by CETM instead"
                ))
            }
            Err(e) => return Err(e),
        }
    }
    let (flow, without) = match (shape, placement) {
        (Shape::Disk, None) => {
            let flow = flat_disk(&tri)?;
            let layout = FlowLayout::of_cetm(mesh, &tri, &flow)?;
            (cetm_run("cetm", start, &flow, Vec::new(), layout), None)
        }
        (Shape::Torus, None) => {
            let flow = flat_torus(&tri, &cetm_options)
                .context(|| format!("flat metric of the torus {label}"))?;
            let flat = flow.flat_layout()?;
            let layout = FlowLayout::of_flat_cut(mesh, &tri, &flow, &flat.cut, flat.uv, &[])?;
            let mut torus = cetm_run("cetm-flat-torus", start, &flow, Vec::new(), layout);
            torus.extra.insert("tau".into(), json!(flat.tau));
            (torus, None)
        }
        (Shape::Sphere, None) => {
            return Err(JobError::InvalidOption {
                option: "cones",
                reason: format!("{label} is a closed genus-0 surface: it has no flat metric, so cones are needed: --cones auto:N (N >= 3) or --cones FILE (curvatures summing to 4 pi, e.g. eight vertices with 0.5pi each)"),
            })
        }
        (shape, Some(_)) if linear.is_some() => {
            let mut flow = linear.take().expect("the linear flattening is there");
            // The same measure of the linear flattening without cones: a disk's map of least
            // area distortion (a torus's linear flat torus needs the translations the linear
            // closure cannot honour, see above).
            let without = match shape {
                Shape::Disk => {
                    let plain = ConePlacement::Given(Vec::new());
                    let plain = bff_flatten(mesh, label, &plain, None)?.layout;
                    Some(
                        planar_distortion(&plain.mesh, &plain.uv)?
                            .report
                            .log_area_ratio,
                    )
                }
                Shape::Torus | Shape::Sphere => None,
            };
            flow.seconds = start.elapsed().as_secs_f64();
            (flow, without)
        }
        (shape, Some(placement)) => {
            let method = match placement {
                ConePlacement::Greedy { .. } => "cetm-cones-auto",
                ConePlacement::Given(_) => "cetm-cones",
            };
            let cone_options = ConeOptions {
                placement,
                quantum: quarter_turns.then_some(FRAC_PI_2),
                cetm: cetm_options.clone(),
            };
            let flat = cone_flatten_on_input_faces(&tri, &cone_options)
                .context(|| format!("cone flattening of {label}"))?;
            let mut layout = FlowLayout::of_flat_cut(
                mesh,
                &tri,
                &flat.flow,
                &flat.cut,
                flat.uv.clone(),
                &flat.cones,
            )?;
            // Faces the layout flips are laid out again, each vertex on the cut moving with all
            // its copies, so the two sides of the cut stay congruent
            // (koebe_conformal::seam_repair); the cones and the surface's boundary are held.
            let mut held = topology.is_boundary_vertex();
            for &(c, _) in &flat.cones {
                held[c] = true;
            }
            let fold_repair = repair_seamed_folds(
                &layout.mesh,
                &mut layout.uv,
                &layout.original_vertex,
                &held,
            )
            .context(|| format!("fold repair of the cone flattening of {label}"))?;
            layout.measure_seam(mesh.vertex_count(), &flat.cones);
            let mut flow = cetm_run(method, start, &flat.flow, flat.cones.clone(), layout);
            flow.extra
                .insert("fold_repair".into(), json!(fold_repair));
            flow.extra.insert(
                "conformal_factor_area".into(),
                json!({
                    "with_cones": flat.distortion,
                    "without_cones": flat.distortion_without_cones,
                }),
            );
            flow.extra.insert(
                "cut_edges".into(),
                json!(flat.cut_edges.iter().filter(|&&c| c).count()),
            );
            // The same measure of the flattening without cones, on its own layout.
            let plain = match shape {
                Shape::Disk => Some(FlowLayout::of_cetm(mesh, &tri, &flat_disk(&tri)?)?),
                Shape::Torus => {
                    let plain = flat_torus(&tri, &cetm_options)
                        .context(|| format!("flat metric of the torus {label}"))?;
                    let flat = plain.flat_layout()?;
                    Some(FlowLayout::of_flat_cut(
                        mesh, &tri, &plain, &flat.cut, flat.uv, &[],
                    )?)
                }
                Shape::Sphere => None,
            };
            let without = match plain {
                Some(plain) => Some(
                    planar_distortion(&plain.mesh, &plain.uv)?
                        .report
                        .log_area_ratio,
                ),
                None => None,
            };
            (flow, without)
        }
    };
    let mut flow = flow;
    let flat_cones = flow.cones.iter().filter(|&&(_, k)| k == 0.0).count();
    if flat_cones > 0 {
        warnings.push(format!(
            "{flat_cones} of the {} cones of {label} have curvature 0 (rounded to quarter turns, they are no cones); place more cones, or do not round",
            flow.cones.len()
        ));
    }
    flow.head = head;
    flow.without_cones = without;
    flow.warnings = warnings;
    Ok(flow)
}

/// The flat metric of a torus by CETM. Its layout is cut through every vertex, so a cut edge
/// that flips made crosses input faces, which the layout on the input faces cannot show: the
/// flow runs on the input triangulation first, and with Ptolemy flips only if that one does not
/// converge to a valid metric.
pub(crate) fn flat_torus(
    tri: &IntrinsicTriangulation,
    options: &CetmOptions,
) -> Result<CetmResult, FlowError> {
    let target = CetmTarget::flat_closed(tri);
    let fixed = cetm(tri, &target, &options.clone().with_flips(false));
    match fixed {
        Ok(flow) if flow.converged && flow.degenerate_faces == 0 => Ok(flow),
        _ => cetm(tri, &target, options),
    }
}

/// Cone flattening laid out on the input faces: as for [`flat_torus`], the flow runs on the
/// input triangulation first, and with Ptolemy flips only if that one does not converge to a
/// valid metric (a face cut by an edge that flips made cannot be drawn on the input faces).
fn cone_flatten_on_input_faces(
    tri: &IntrinsicTriangulation,
    options: &ConeOptions,
) -> Result<ConeFlattening, FlowError> {
    let fixed_options = ConeOptions {
        cetm: options.cetm.clone().with_flips(false),
        ..options.clone()
    };
    match cone_flatten(tri, &fixed_options) {
        Ok(flat) if flat.flow.converged && flat.flow.degenerate_faces == 0 => Ok(flat),
        _ => cone_flatten(tri, options),
    }
}

/// A [`FlowRun`] of a CETM result laid out as `layout`, timed from `start`.
pub(crate) fn cetm_run(
    method: &str,
    start: Instant,
    flow: &CetmResult,
    cones: Vec<(usize, f64)>,
    layout: FlowLayout,
) -> FlowRun {
    FlowRun {
        method: method.to_string(),
        seconds: start.elapsed().as_secs_f64(),
        iterations: flow.iterations,
        curvature_residual: flow.curvature_residual,
        converged: flow.converged,
        flips: flow.flips,
        cones,
        layout,
        domain: Domain::Plane,
        extra: Map::new(),
        head: Map::new(),
        without_cones: None,
        warnings: Vec::new(),
    }
}

/// Linear cone flattening of the disk, closed genus-0 surface or torus `mesh` by boundary first
/// flattening ([`koebe_conformal::flow::bff_cone_flatten`]): cones, the cut through them, the
/// layout of the cut surface on the input faces and its fold repair, as a [`FlowRun`]
/// (`seconds` left 0).
fn bff_flatten(
    mesh: &TriMesh,
    label: &str,
    placement: &ConePlacement,
    quantum: Option<f64>,
) -> Result<FlowRun, JobError> {
    let flat = bff_cone_flatten(mesh, placement, quantum)
        .context(|| format!("cone flattening of {label}"))?;
    let method = match placement {
        ConePlacement::Greedy { .. } => "bff-cones-auto",
        ConePlacement::Given(_) => "bff-cones",
    };
    let layout = FlowLayout {
        mesh: flat.cut.mesh.clone(),
        uv: flat.uv.clone(),
        original_vertex: flat.cut.original_vertex.clone(),
        seam_gap: Some(flat.seam_gap),
        placed_by_nearest_copy: 0,
    };
    let mut extra = Map::new();
    extra.insert("fold_repair".into(), json!(flat.fold_repair));
    extra.insert(
        "cut_edges".into(),
        json!(flat.cut.is_cut_edge.iter().filter(|&&c| c).count()),
    );
    extra.insert("factorizations".into(), json!(flat.factorizations));
    Ok(FlowRun {
        method: method.to_string(),
        seconds: 0.0,
        iterations: 0,
        curvature_residual: flat.residual,
        converged: flat.residual < 1e-8,
        flips: 0,
        cones: flat.cones.clone(),
        layout,
        domain: Domain::Plane,
        extra,
        head: Map::new(),
        without_cones: None,
        warnings: Vec::new(),
    })
}
