//! Generated meshes of the kinds on which the maps were seen to fold: a curved scan with 11
//! holes, four of them tiny (radius 0.02 of the outer circle); a plane with 27 holes; a coarse
//! mask whose closed eyes and lips are strips of long thin triangles. Every map that promises a
//! homeomorphism ends with no flipped face and certifies itself bijective: the circle domain
//! and both slit maps on the two with holes, every disk map on the mask.

use koebe_conformal::circle_domain::{circle_domain_map, CircleDomainOptions};
use koebe_conformal::distortion::DistortionReport;
use koebe_conformal::slit::{circular_slit_map, parallel_slit_map, SlitOptions};
use koebe_conformal::{
    disk_map, planar_distortion, slit_distortion, DiskBoundary, DiskMethod, DiskOptions,
};
use koebe_mesh::TriMesh;

/// Eleven holes of radii from 0.02 to 0.15.
const SCAN_HOLES: [([f64; 2], f64); 11] = [
    ([0.0, 0.0], 0.15),
    ([0.5, 0.1], 0.1),
    ([-0.5, 0.15], 0.12),
    ([0.1, 0.55], 0.08),
    ([-0.2, -0.55], 0.1),
    ([0.45, -0.45], 0.06),
    ([0.3, 0.3], 0.02),
    ([-0.3, 0.45], 0.02),
    ([0.75, -0.1], 0.02),
    ([-0.75, -0.2], 0.02),
    ([0.05, -0.3], 0.02),
];

/// The disk with [`SCAN_HOLES`] lifted onto a dome with ripples, like a face scan.
fn scan_with_tiny_holes() -> TriMesh {
    let (p, t) = koebe_testdata::planar_disk_with_holes(0.03, &SCAN_HOLES);
    TriMesh::new(koebe_testdata::lift_onto_dome(&p), t).unwrap()
}

/// A plane with 27 holes: centres on a grid of step 0.3 inside the disk, radii from 0.04 to
/// 0.11.
fn plane_with_27_holes() -> TriMesh {
    let c = [-0.45, -0.15, 0.15, 0.45];
    let radii = [0.05, 0.08, 0.11, 0.065];
    let mut holes = Vec::new();
    for (i, &x) in c.iter().enumerate() {
        for (j, &y) in c.iter().enumerate() {
            holes.push(([x, y], radii[(i + 2 * j) % 4]));
        }
    }
    for &y in &[-0.15, 0.15] {
        holes.push(([0.75, y], 0.08));
        holes.push(([-0.75, y], 0.06));
        holes.push(([y, 0.75], 0.07));
        holes.push(([y, -0.75], 0.09));
    }
    holes.extend([
        ([0.75, 0.45], 0.04),
        ([-0.45, 0.75], 0.04),
        ([0.45, -0.75], 0.04),
    ]);
    assert_eq!(holes.len(), 27);
    let (p, t) = koebe_testdata::planar_disk_with_holes(0.03, &holes);
    TriMesh::from_planar(&p, t).unwrap()
}

/// A coarse mask (about 470 vertices) lifted onto a dome, its eyes and lips strips of
/// triangles about ten times longer than wide.
fn mask() -> TriMesh {
    let (p, t) =
        koebe_testdata::mask_with_sliver_strips(0.095, &koebe_testdata::MASK_STRIPS, 0.004);
    TriMesh::new(koebe_testdata::lift_onto_dome(&p), t).unwrap()
}

fn check(name: &str, map: &str, r: &DistortionReport) {
    println!(
        "{name}: {map}: {} faces, {} flipped, {} degenerate, qc mean {:.4} max {:.3e}, bijective {}",
        r.faces,
        r.flipped_faces,
        r.degenerate_faces,
        r.qc_distortion.mean,
        r.qc_distortion.max,
        r.bijective
    );
    assert_eq!(
        (r.flipped_faces, r.degenerate_faces),
        (0, 0),
        "{name}: {map}"
    );
    assert!(r.bijective, "{name}: {map}: {r:?}");
}

/// The circle domain map of `mesh`.
fn circle_domain(name: &str, mesh: &TriMesh) {
    let circles = circle_domain_map(mesh, &CircleDomainOptions::default()).unwrap();
    assert!(
        circles.converged,
        "{name}: {:?}",
        circles.max_circularity_error
    );
    check(
        name,
        "circle domain",
        &planar_distortion(mesh, &circles.uv).unwrap().report,
    );
}

/// Both slit maps of `mesh`: every slit tip of two faces is moved back along its slit (its
/// neighbour further out becomes the tip) before the fold repair, which must then leave nothing
/// folded.
fn slit_maps(name: &str, mesh: &TriMesh) {
    let circular = circular_slit_map(mesh, &SlitOptions::default()).unwrap();
    let loops = circular.slit_loops(mesh).unwrap();
    println!("{name}: circular slits: repair {:?}", circular.fold_repair);
    check(
        name,
        "circular slits",
        &slit_distortion(mesh, &circular.uv, &loops).unwrap().report,
    );
    let parallel = parallel_slit_map(mesh, &SlitOptions::default()).unwrap();
    let loops = parallel.slit_loops().unwrap();
    println!("{name}: parallel slits: repair {:?}", parallel.fold_repair);
    check(
        name,
        "parallel slits",
        &slit_distortion(&parallel.cut.mesh, &parallel.uv, &loops)
            .unwrap()
            .report,
    );
}

#[test]
fn a_scan_with_tiny_holes_maps_onto_slit_domains_without_folds() {
    slit_maps("scan with 11 holes", &scan_with_tiny_holes());
}

#[test]
fn a_plane_with_27_holes_maps_onto_slit_domains_without_folds() {
    slit_maps("plane with 27 holes", &plane_with_27_holes());
}

#[test]
fn a_scan_with_tiny_holes_maps_onto_a_circle_domain_without_folds() {
    let mesh = scan_with_tiny_holes();
    println!("scan: {} vertices", mesh.vertex_count());
    circle_domain("scan with 11 holes", &mesh);
}

#[test]
fn a_plane_with_27_holes_maps_onto_a_circle_domain_without_folds() {
    let mesh = plane_with_27_holes();
    println!("plane: {} vertices", mesh.vertex_count());
    circle_domain("plane with 27 holes", &mesh);
}

#[test]
fn a_coarse_mask_with_sliver_strips_maps_without_folds() {
    let mesh = mask();
    println!("mask: {} vertices", mesh.vertex_count());
    let methods = [
        (DiskMethod::Bff, None),
        (DiskMethod::Bff, Some(DiskBoundary::Disk)),
        (DiskMethod::Lscm, None),
        (DiskMethod::Scp, None),
        (DiskMethod::Harmonic, None),
        (DiskMethod::Tutte, None),
    ];
    for (method, boundary) in methods {
        let mut options = DiskOptions::new(method);
        options.boundary = boundary.clone();
        let map = disk_map(&mesh, &options).unwrap();
        println!(
            "mask: {method:?} {boundary:?}: repair {:?}",
            map.fold_repair
        );
        let r = planar_distortion(&mesh, &map.uv).unwrap().report;
        check("mask", &format!("{method:?} {boundary:?}"), &r);
    }
}
