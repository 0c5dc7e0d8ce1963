//! Sphere maps of the fsaverage5 left pial surface (10,242 vertices), extended data set.
//!
//! Angle error is measured per corner between the input triangle and the chordal triangle of the
//! mapped vertices; the thresholds are on the plain mean over all corners. Reference figures for the
//! same measure: FreeSurfer's own sphere 17.5 degrees, the best public MATLAB code 2.11 degrees, and
//! a linear program puts the flip-free optimum near 1.56 degrees.

use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions, SphereRefine};
use koebe_mesh::TriMesh;
use std::time::Instant;

fn pial() -> TriMesh {
    let path = koebe_testdata::extended("brain/fsaverage5/fsaverage5_pial_left.obj");
    koebe_mesh::io::read_mesh(&path).unwrap().mesh
}

/// (corner mean, area-weighted mean, flipped faces) of the angle error in degrees; prints the
/// area-weighted 95th percentile and the largest error.
fn angle_error(mesh: &TriMesh, x: &[[f64; 3]]) -> (f64, f64, usize) {
    let d = spatial_distortion(mesh, x, Outward::FromCenter([0.0; 3])).unwrap();
    let mean = d.per_face.corner_mean_angle_error_deg();
    eprintln!(
        "  angle error p95 {:.3} deg, max {:.2} deg",
        d.report.angle_error_deg.p95, d.report.angle_error_deg.max
    );
    (mean, d.report.angle_error_deg.mean, d.report.flipped_faces)
}

/// (corner mean, area-weighted mean, flipped faces, iterations, converged).
fn run(refine: SphereRefine) -> (f64, f64, usize, usize, bool) {
    let mesh = pial();
    assert_eq!(mesh.vertex_count(), 10_242);
    let start = Instant::now();
    let m = spherical_conformal_map(&mesh, &SphereOptions::new().with_refine(refine)).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let (mean, weighted, flipped) = angle_error(&mesh, &m.positions);
    eprintln!(
        "pial {refine:?}: corner mean {mean:.4} deg, area-weighted mean {weighted:.4} deg, \
         {flipped} flipped, {} iterations, converged {}, energy {:.6} -> {:.6}, {seconds:.2} s",
        m.iterations, m.converged, m.initial_energy, m.final_energy
    );
    assert_eq!(m.flipped_faces, flipped);
    assert!(m.centroid_norm < 1e-9);
    (mean, weighted, flipped, m.iterations, m.converged)
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn pial_linear_map_has_no_flips() {
    let (_, _, flipped, _, _) = run(SphereRefine::None);
    assert_eq!(flipped, 0);
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn pial_conformal_refinement_reaches_2_10_degrees() {
    let (mean, _, flipped, _, converged) = run(SphereRefine::Conformal);
    assert_eq!(flipped, 0);
    assert!(converged);
    assert!(mean <= 2.10, "corner mean angle error {mean} deg");
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn pial_angle_refinement_converges_to_1_85_degrees() {
    let (mean, _, flipped, iterations, converged) = run(SphereRefine::Angles);
    assert_eq!(flipped, 0);
    // The stopping rule is met well within the cap of 500 (187 iterations when written).
    assert!(converged && iterations < 300, "{iterations} iterations");
    assert!(mean <= 1.85, "corner mean angle error {mean} deg");
}
