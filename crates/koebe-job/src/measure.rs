//! The measuring step of every map command: the map's distortion against the surface (DESIGN
//! section 5), taken on the mesh its coordinates are on and certified as the map's image needs,
//! and the command's report built from it. The jobs call these right after the map; so does any
//! caller that runs a map itself on a mesh in memory (the Python package), so that the two
//! measure, certify and report every map alike.
//!
//! Each function takes the [`ReportHead`] of the run (the mesh mapped, its name, the map's
//! seconds) and the library's result, and returns a [`Measured`].

use crate::closed::{hyperbolic_report, torus_report};
use crate::error::JobError;
use crate::flow::{flow_distortion, flow_report, FlowRun};
use crate::options::{Method, Refine, TorusDomain};
use crate::planar::{
    annulus_report, area_preserving_report, circle_domain_report, circular_slit_report,
    disk_report, parallel_slit_report, quadrilateral_report, tube_report, SidedDiskMap,
    TubeRectangle,
};
use crate::report::ReportHead;
use crate::sphere::sphere_report;
use koebe_conformal::annulus::AnnulusMap;
use koebe_conformal::circle_domain::CircleDomainMap;
use koebe_conformal::distortion::{spatial_distortion, Distortion, Outward};
use koebe_conformal::hyperbolic::HyperbolicMap;
use koebe_conformal::quadrilateral::QuadrilateralMap;
use koebe_conformal::slit::{CircularSlitMap, ParallelSlitMap};
use koebe_conformal::sphere::SphereMap;
use koebe_conformal::torus::TorusMap;
use koebe_conformal::transport::AreaPreservingMap;
use koebe_conformal::DistortionReport;
use koebe_conformal::{planar_distortion, slit_distortion};
use koebe_mesh::TriMesh;
use serde_json::{json, Value};

/// A map measured: its distortion, summary and per face, and the command's report, which
/// carries the summary.
#[derive(Clone, Debug)]
pub struct Measured {
    /// The distortion of the map (DESIGN section 5), with its bijectivity certificate.
    pub distortion: Distortion,
    /// The report the command writes with `--report`.
    pub report: Value,
}

impl Measured {
    /// `distortion` with the report `report` builds from its summary.
    fn new(distortion: Distortion, report: impl FnOnce(&DistortionReport) -> Value) -> Self {
        let report = report(&distortion.report);
        Self { distortion, report }
    }
}

/// `koebe disk --method METHOD`: the disk map `sided` of the mesh of `head` by `method`,
/// measured on the mesh it is on ([`SidedDiskMap::mesh`]); onto a polygon, the report counts the
/// edges split (`split_edges`).
pub fn measure_disk(
    head: &ReportHead<'_>,
    method: Method,
    sided: &SidedDiskMap,
) -> Result<Measured, JobError> {
    let on = sided.mesh(head.mesh);
    let distortion = planar_distortion(on, &sided.map.uv)?;
    let mut measured = Measured::new(distortion, |d| disk_report(head, method, &sided.map, d));
    if let (true, Value::Object(fields)) = (sided.polygon, &mut measured.report) {
        let added = on.vertex_count() - head.mesh.vertex_count();
        fields.insert("split_edges".into(), json!(added));
    }
    Ok(measured)
}

/// `koebe disk --method area-preserving`: the map `map` with curvature weight `curvature`,
/// measured on the mesh of `head`.
pub fn measure_area_preserving(
    head: &ReportHead<'_>,
    map: &AreaPreservingMap,
    curvature: f64,
) -> Result<Measured, JobError> {
    let distortion = planar_distortion(head.mesh, &map.uv)?;
    Ok(Measured::new(distortion, |d| {
        area_preserving_report(head, map, curvature, d)
    }))
}

/// `koebe annulus`: the map `map`, measured on the mesh of `head`.
pub fn measure_annulus(head: &ReportHead<'_>, map: &AnnulusMap) -> Result<Measured, JobError> {
    let distortion = planar_distortion(head.mesh, &map.uv)?;
    Ok(Measured::new(distortion, |d| annulus_report(head, map, d)))
}

/// `koebe rectangle --corners`: the map `map`, measured on the mesh it is on
/// ([`quadrilateral_mesh`]).
pub fn measure_quadrilateral(
    head: &ReportHead<'_>,
    map: &QuadrilateralMap,
) -> Result<Measured, JobError> {
    let distortion = planar_distortion(quadrilateral_mesh(head, map), &map.uv)?;
    Ok(Measured::new(distortion, |d| {
        quadrilateral_report(head, map, d)
    }))
}

/// The mesh a rectangle map's coordinates are on: the mesh of `head`, or that mesh with its
/// dividing edges split (the same surface, its vertices first) where the map split them.
pub fn quadrilateral_mesh<'a>(head: &ReportHead<'a>, map: &'a QuadrilateralMap) -> &'a TriMesh {
    map.split.as_ref().unwrap_or(head.mesh)
}

/// `koebe rectangle --tube`: the map `tube`, measured as its log-polar map on the tube cut along
/// the seam (the re-cut pieces are pieces of its faces, mapped by the same affine maps).
pub fn measure_tube(head: &ReportHead<'_>, tube: &TubeRectangle) -> Result<Measured, JobError> {
    let distortion = planar_distortion(&tube.annulus.cut.mesh, &tube.annulus.log_polar)?;
    Ok(Measured::new(distortion, |d| tube_report(head, tube, d)))
}

/// `koebe circle-domain`: the map `map`, measured on the mesh of `head`.
pub fn measure_circle_domain(
    head: &ReportHead<'_>,
    map: &CircleDomainMap,
) -> Result<Measured, JobError> {
    let distortion = planar_distortion(head.mesh, &map.uv)?;
    Ok(Measured::new(distortion, |d| {
        circle_domain_report(head, map, d)
    }))
}

/// `koebe slit --kind circular`: the map `map`, measured on the mesh of `head` and certified with
/// its slits traced there and back.
pub fn measure_circular_slit(
    head: &ReportHead<'_>,
    map: &CircularSlitMap,
) -> Result<Measured, JobError> {
    let distortion = slit_distortion(head.mesh, &map.uv, &map.slit_loops(head.mesh)?)?;
    Ok(Measured::new(distortion, |d| {
        circular_slit_report(head, map, d)
    }))
}

/// `koebe slit --kind parallel`: the map `map`, measured on the mesh cut along its seam and
/// certified with its slits traced there and back.
pub fn measure_parallel_slit(
    head: &ReportHead<'_>,
    map: &ParallelSlitMap,
) -> Result<Measured, JobError> {
    let distortion = slit_distortion(&map.cut.mesh, &map.uv, &map.slit_loops()?)?;
    Ok(Measured::new(distortion, |d| {
        parallel_slit_report(head, map, d)
    }))
}

/// `koebe sphere --refine REFINE`: the map `map` onto the unit sphere, measured against the mesh
/// of `head` in space (faces facing away from the center are the unflipped ones).
pub fn measure_sphere(
    head: &ReportHead<'_>,
    refine: Refine,
    map: &SphereMap,
) -> Result<Measured, JobError> {
    let distortion = spatial_distortion(head.mesh, &map.positions, Outward::FromCenter([0.0; 3]))?;
    Ok(Measured::new(distortion, |d| {
        sphere_report(head, refine, map, d)
    }))
}

/// `koebe torus --domain DOMAIN`: the map `map`, measured on the cut mesh (the parallelogram's
/// pieces are pieces of its faces, mapped by the same affine maps), written on `domain` with
/// `output` (vertices, faces).
pub fn measure_torus(
    head: &ReportHead<'_>,
    map: &TorusMap,
    domain: TorusDomain,
    output: (usize, usize),
) -> Result<Measured, JobError> {
    let distortion = planar_distortion(&map.cut.mesh, &map.uv)?;
    Ok(Measured::new(distortion, |d| {
        torus_report(head, map, domain, output, d)
    }))
}

/// `koebe hyperbolic`: the layout of `map` in the Poincare disk, measured on the cut mesh.
pub fn measure_hyperbolic(
    head: &ReportHead<'_>,
    map: &HyperbolicMap,
) -> Result<Measured, JobError> {
    let distortion = planar_distortion(&map.cut.mesh, &map.positions)?;
    let report = hyperbolic_report(head, map, &distortion.report)?;
    Ok(Measured { distortion, report })
}

/// `koebe flatten` and `koebe ricci`: the layout of the flow `flow` of `mesh`
/// ([`flow_distortion`]; `label` names the surface in errors), reported with `input` (the mesh
/// file's name, or `None`) and the flow's own seconds.
pub fn measure_flow(
    input: Option<&str>,
    mesh: &TriMesh,
    label: &str,
    flow: &FlowRun,
) -> Result<Measured, JobError> {
    let distortion = flow_distortion(flow, label)?;
    Ok(Measured::new(distortion, |d| {
        flow_report(input, mesh, flow, d)
    }))
}
