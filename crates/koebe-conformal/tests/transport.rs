//! Semi-discrete optimal transport on the unit disk (Gu, Luo, Sun, Yau 2016) and the
//! area-preserving map: cell areas against their targets, recovered weights, the analytic radial
//! map, the identity, the energy's gradient, and the bundled face scans.

use koebe_conformal::planar_distortion;
use koebe_conformal::transport::{
    area_preserving_map, disk_transport, transport_energy, AreaPreservingOptions, TransportOptions,
    TransportSites, DEFAULT_LATTICE_SITES,
};
use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;

/// Vertices of a triangulated unit disk of spacing `h` and each vertex's area (a third of its
/// faces').
fn disk_sites(h: f64) -> (Vec<[f64; 2]>, Vec<f64>) {
    let (points, triangles) = koebe_testdata::planar_disk_with_holes(h, &[]);
    let mut area = vec![0.0; points.len()];
    for t in &triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let double = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs();
        for &v in t {
            area[v as usize] += double / 6.0;
        }
    }
    (points, area)
}

fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

#[test]
fn newton_meets_random_targets_to_1e_9() {
    let (sites, area) = disk_sites(0.05);
    let noise = pseudo_random(sites.len(), 3);
    let masses: Vec<f64> = area
        .iter()
        .zip(&noise)
        .map(|(a, r)| a * (0.5 + r))
        .collect();
    let t = disk_transport(&sites, &masses, &TransportOptions::default()).unwrap();
    assert!(t.converged, "residual {}", t.residual);
    let worst = t
        .areas
        .iter()
        .zip(&t.targets)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "largest cell area error {worst}");
    let total: f64 = t.targets.iter().sum();
    assert!((total - std::f64::consts::PI).abs() < 1e-12);
    assert!(t.iterations < 30, "{} Newton steps", t.iterations);
}

#[test]
fn the_weights_of_a_power_diagram_are_recovered_from_its_areas() {
    let (sites, _) = disk_sites(0.06);
    let n = sites.len();
    let truth: Vec<f64> = pseudo_random(n, 9)
        .iter()
        .map(|r| 4e-4 * (r - 0.5))
        .collect();
    let uniform = vec![1.0; n];
    let (_, gradient) = transport_energy(&sites, &uniform, &truth).unwrap();
    let areas: Vec<f64> = gradient
        .iter()
        .map(|g| g + std::f64::consts::PI / n as f64)
        .collect();
    assert!(areas.iter().all(|a| *a > 0.0));
    let t = disk_transport(&sites, &areas, &TransportOptions::default()).unwrap();
    assert!(t.converged);
    // The weights are unique up to a constant; the solver holds the first at 0.
    let worst = (0..n)
        .map(|i| ((t.weights[i] - t.weights[0]) - (truth[i] - truth[0])).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "largest weight error {worst}");
}

/// The transport of the uniform measure onto the density `1 + a r^2` is radial: the site at
/// radius `r` goes to the centroid at radius `R(r)` with `R^2 = (r^2 + a r^4 / 2) / (1 + a / 2)`
/// (equal cumulative mass). Returns the largest distance of a centroid from its analytic image.
fn radial_error(h: f64, a: f64) -> f64 {
    let (sites, area) = disk_sites(h);
    let masses: Vec<f64> = sites
        .iter()
        .zip(&area)
        .map(|(p, w)| w * (1.0 + a * (p[0] * p[0] + p[1] * p[1])))
        .collect();
    let t = disk_transport(&sites, &masses, &TransportOptions::default()).unwrap();
    assert!(t.converged);
    sites
        .iter()
        .zip(&t.centroids)
        .map(|(p, c)| {
            let r = p[0].hypot(p[1]);
            let big_r = ((r * r + 0.5 * a * r.powi(4)) / (1.0 + 0.5 * a)).sqrt();
            let s = if r > 0.0 { big_r / r } else { 0.0 };
            (c[0] - s * p[0]).hypot(c[1] - s * p[1])
        })
        .fold(0.0, f64::max)
}

/// The radial errors at spacings 0.1, 0.05 and 0.025 must fall at least by 0.7 a halving (first
/// order: a centroid is a cell size from the site) and end below 0.02.
fn assert_radial_convergence(a: f64) {
    let errors: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&h| radial_error(h, a))
        .collect();
    eprintln!("density 1 + {a} r^2: errors at h = 0.1, 0.05, 0.025: {errors:?}");
    assert!(errors[1] < 0.7 * errors[0], "{errors:?}");
    assert!(errors[2] < 0.7 * errors[1], "{errors:?}");
    assert!(errors[2] < 0.02, "{errors:?}");
}

#[test]
fn a_radial_density_gives_the_analytic_radial_map_with_shrinking_error() {
    assert_radial_convergence(2.0);
}

#[test]
fn the_uniform_density_gives_the_identity_with_shrinking_error() {
    assert_radial_convergence(0.0);
}

#[test]
fn the_gradient_matches_finite_differences_of_the_energy() {
    let (sites, area) = disk_sites(0.1);
    let n = sites.len();
    let weights: Vec<f64> = pseudo_random(n, 21)
        .iter()
        .map(|r| 2e-3 * (r - 0.5))
        .collect();
    let (_, gradient) = transport_energy(&sites, &area, &weights).unwrap();
    let eps = 1e-6;
    for k in [0, 1, n / 3, n / 2, n - 1] {
        let mut plus = weights.clone();
        plus[k] += eps;
        let mut minus = weights.clone();
        minus[k] -= eps;
        let (ep, _) = transport_energy(&sites, &area, &plus).unwrap();
        let (em, _) = transport_energy(&sites, &area, &minus).unwrap();
        let fd = (ep - em) / (2.0 * eps);
        assert!(
            (fd - gradient[k]).abs() < 1e-8,
            "site {k}: finite difference {fd}, gradient {}",
            gradient[k]
        );
    }
}

#[test]
fn bad_input_is_named() {
    let sites = [[0.0, 0.0], [0.5, 0.0], [2.0, 0.0]];
    let err = disk_transport(&sites, &[1.0; 3], &TransportOptions::default()).unwrap_err();
    assert!(err.to_string().contains("site 2"), "{err}");
    let sites = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.5]];
    let err = disk_transport(&sites, &[1.0, 0.0, 1.0], &TransportOptions::default()).unwrap_err();
    assert!(err.to_string().contains("mass of site 1"), "{err}");
    let err = disk_transport(&sites, &[1.0; 2], &TransportOptions::default()).unwrap_err();
    assert!(err.to_string().contains("masses"), "{err}");
    let sites = [[0.0, 0.0], [0.5, 0.0], [0.5, 0.0]];
    let err = disk_transport(&sites, &[1.0; 3], &TransportOptions::default()).unwrap_err();
    assert!(err.to_string().contains("share the position"), "{err}");
}

fn load(relative: &str) -> TriMesh {
    let path = koebe_testdata::bundled(relative);
    read_mesh(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh
}

#[test]
fn the_area_preserving_map_of_the_face_scans_is_flip_free_and_area_preserving() {
    for name in ["face/cfwen_face.off", "face/bff_face.obj.gz"] {
        let mesh = load(name);
        let map = area_preserving_map(&mesh, &AreaPreservingOptions::default()).unwrap();
        assert!(
            map.transport.converged,
            "{name}: {}",
            map.transport.residual
        );
        let conformal = planar_distortion(&mesh, &map.conformal_uv).unwrap().report;
        let d = planar_distortion(&mesh, &map.uv).unwrap().report;
        eprintln!(
            "{name}: {} vertices, {} Newton steps, residual {:.2e}; |log area ratio| mean {:.4} \
             p95 {:.3} max {:.3} (conformal {:.4}, {:.3}, {:.3}); flipped {} (repaired {} of {}, sites {:?})",
            mesh.vertex_count(),
            map.transport.iterations,
            map.transport.residual,
            d.log_area_ratio.mean,
            d.log_area_ratio.p95,
            d.log_area_ratio.max,
            conformal.log_area_ratio.mean,
            conformal.log_area_ratio.p95,
            conformal.log_area_ratio.max,
            d.flipped_faces,
            map.fold_repair.bad_faces_before - map.fold_repair.bad_faces_after,
            map.fold_repair.bad_faces_before,
            map.sites,
        );
        assert_eq!(d.flipped_faces, 0, "{name}");
        // Both go to the lattice, one site per vertex within the default's bounds.
        let (lo, hi) = DEFAULT_LATTICE_SITES;
        let sites = TransportSites::Lattice(mesh.vertex_count().clamp(lo, hi));
        assert_eq!(map.sites, sites, "{name}");
        // With the lattice sites at the mass centres of their cells' measure (point-sampled
        // sites, before: 34 folded faces on the bundled face and a mean of 0.139 there; the
        // small scan's vertices: 0.137).
        let (folds, mean) = match name {
            "face/bff_face.obj.gz" => (2, 0.09),
            _ => (0, 0.1),
        };
        assert!(
            map.fold_repair.bad_faces_before <= folds,
            "{name}: {} folded faces",
            map.fold_repair.bad_faces_before
        );
        assert!(
            d.log_area_ratio.mean < mean,
            "{name}: {}",
            d.log_area_ratio.mean
        );
        assert!(
            d.log_area_ratio.mean < 0.5 * conformal.log_area_ratio.mean,
            "{name}"
        );
        assert!(
            d.log_area_ratio.p95 < 0.5 * conformal.log_area_ratio.p95,
            "{name}"
        );
    }
}

/// A hemisphere has equal-area maps onto the disk (Lambert's azimuthal projection, by
/// Archimedes' theorem), so the area distortion must nearly vanish where the conformal map's is
/// large (a factor 4 between pole and rim).
#[test]
fn the_area_distortion_of_the_hemisphere_nearly_vanishes() {
    let mesh = load("meshes/bff_hemisphere.obj");
    let map = area_preserving_map(&mesh, &AreaPreservingOptions::default()).unwrap();
    let d = planar_distortion(&mesh, &map.uv).unwrap().report;
    let conformal = planar_distortion(&mesh, &map.conformal_uv).unwrap().report;
    eprintln!(
        "hemisphere: {} vertices, |log area ratio| mean {:.4} p95 {:.4} (conformal {:.4} {:.4}), flipped {}",
        mesh.vertex_count(),
        d.log_area_ratio.mean,
        d.log_area_ratio.p95,
        conformal.log_area_ratio.mean,
        conformal.log_area_ratio.p95,
        d.flipped_faces
    );
    assert_eq!(d.flipped_faces, 0);
    assert!(d.log_area_ratio.mean < 0.01, "{}", d.log_area_ratio.mean);
    assert!(d.log_area_ratio.p95 < 0.03, "{}", d.log_area_ratio.p95);
}

/// The camel head's centred lattice flips two needles that the local repair cannot mend (the
/// repair would lay out 11,325 of its 11,381 vertices again, the mean |log area ratio| rising to
/// 2.30); the point-sampled lattice's 15 folds are mended by moving 39 vertices.
#[test]
#[ignore = "extended data set: needs KOEBE_DATA"]
fn the_camel_heads_map_keeps_its_repair_local() {
    let path = koebe_testdata::extended("meshes/libigl_camelhead.off");
    let mesh = read_mesh(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh;
    let map = area_preserving_map(&mesh, &AreaPreservingOptions::default()).unwrap();
    let d = planar_distortion(&mesh, &map.uv).unwrap().report;
    eprintln!(
        "camel head: sites {:?}, repair {:?}, mean {:.4}",
        map.sites, map.fold_repair, d.log_area_ratio.mean
    );
    assert_eq!(d.flipped_faces, 0);
    assert!(
        map.fold_repair.moved_vertices < 100,
        "{} vertices moved",
        map.fold_repair.moved_vertices
    );
    assert!(d.log_area_ratio.mean < 0.4, "{}", d.log_area_ratio.mean);
}
