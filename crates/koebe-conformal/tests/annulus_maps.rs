//! Annulus maps against analytic moduli: planar annuli `r0 < |z| < 1` (inner radius recovered
//! with O(h^2) error), cylinders of height h (inner radius exp(-h)), and no flipped faces.

use koebe_conformal::annulus::{annulus_map, AnnulusOptions};
use koebe_conformal::planar_distortion;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// Planar annulus r0 < |z| < 1 with `n` segments around and `m` rings of faces, radii in geometric
/// progression (so the triangles keep their shape from the inner to the outer circle).
fn planar_annulus(n: usize, m: usize, r0: f64) -> TriMesh {
    let radii: Vec<f64> = (0..=m)
        .map(|k| r0 * (1.0 / r0).powf(k as f64 / m as f64))
        .collect();
    let (p, t) = koebe_testdata::planar_annulus(n, &radii);
    TriMesh::from_planar(&p, t).unwrap()
}

/// Cylinder of radius 1 and height `h`: `n` segments around, `m` rows.
fn cylinder(n: usize, m: usize, h: f64) -> TriMesh {
    let mut p = Vec::new();
    for k in 0..=m {
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            p.push([a.cos(), a.sin(), h * k as f64 / m as f64]);
        }
    }
    let id = |k: usize, i: usize| (k * n + i % n) as u32;
    let mut t = Vec::new();
    for k in 0..m {
        for i in 0..n {
            t.push([id(k, i), id(k, i + 1), id(k + 1, i + 1)]);
            t.push([id(k, i), id(k + 1, i + 1), id(k + 1, i)]);
        }
    }
    TriMesh::new(p, t).unwrap()
}

#[test]
fn planar_annulus_inner_radius_converges_quadratically() {
    let r0: f64 = 0.3;
    let mut errors = Vec::new();
    for n in [24usize, 48, 96] {
        // Rings chosen so that triangles are roughly equilateral-shaped in log-polar terms.
        let m = ((n as f64) * (1.0 / r0).ln() / (2.0 * PI)).round() as usize;
        let mesh = planar_annulus(n, m, r0);
        let map = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
        let err = (map.inner_radius - r0).abs();
        let expected_modulus = (1.0 / r0).ln() / (2.0 * PI);
        println!(
            "n {n} m {m}: inner radius {:.8} (error {err:.3e}), modulus {:.8} (exact {:.8}), residual {:.1e}",
            map.inner_radius, map.modulus, expected_modulus, map.harmonic_residual
        );
        let d = planar_distortion(&mesh, &map.uv).unwrap();
        assert_eq!(d.report.flipped_faces, 0);
        // Boundary loops land on their circles.
        for &v in &map.outer_loop {
            let [x, y] = map.uv[v as usize];
            assert!(((x * x + y * y).sqrt() - 1.0).abs() < 1e-12);
        }
        for &v in &map.inner_loop {
            let [x, y] = map.uv[v as usize];
            assert!(((x * x + y * y).sqrt() - map.inner_radius).abs() < 1e-12);
        }
        errors.push(err);
    }
    for w in errors.windows(2) {
        let rate = (w[0] / w[1]).log2();
        println!("observed order {rate:.2}");
        assert!(rate > 1.8, "errors {errors:?}");
    }
    assert!(errors[2] < 2e-3, "errors {errors:?}");
}

#[test]
fn cylinder_gives_inner_radius_exp_minus_height() {
    let h = 1.3;
    let mut errors = Vec::new();
    for n in [16usize, 32, 64] {
        let m = (n as f64 * h / (2.0 * PI)).ceil() as usize;
        let map = annulus_map(&cylinder(n, m, h), &AnnulusOptions::default()).unwrap();
        let err = (map.inner_radius - (-h).exp()).abs();
        println!(
            "n {n}: inner radius {:.8} exact {:.8} error {err:.2e}",
            map.inner_radius,
            (-h).exp()
        );
        errors.push(err);
    }
    for w in errors.windows(2) {
        assert!(w[0] / w[1] > 3.5, "errors {errors:?}");
    }
    assert!(errors[2] < 1e-3);
}

#[test]
fn the_chosen_loop_becomes_the_unit_circle() {
    let mesh = planar_annulus(32, 8, 0.4);
    let a = annulus_map(
        &mesh,
        &AnnulusOptions {
            outer_loop: Some(0),
        },
    )
    .unwrap();
    let b = annulus_map(
        &mesh,
        &AnnulusOptions {
            outer_loop: Some(1),
        },
    )
    .unwrap();
    assert_eq!(a.outer_loop, b.inner_loop);
    // The modulus is a conformal invariant: both orientations give the same value.
    assert!((a.modulus - b.modulus).abs() < 1e-10 * a.modulus);
    assert!(annulus_map(
        &mesh,
        &AnnulusOptions {
            outer_loop: Some(2)
        }
    )
    .is_err());
}

#[test]
fn a_disk_is_refused_with_its_topology() {
    let mesh =
        TriMesh::from_planar(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], vec![[0, 1, 2]]).unwrap();
    let err = annulus_map(&mesh, &AnnulusOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("annulus map needs"), "{err}");
    assert!(
        err.contains("1 boundary loop") || err.contains("one boundary loop"),
        "{err}"
    );
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn head_neck_annulus_has_no_flipped_faces() {
    let path = koebe_testdata::extended("face/head_neck_annulus_generic_neutral_mesh.obj");
    let mesh = koebe_mesh::io::read_mesh(&path).unwrap().mesh;
    let start = std::time::Instant::now();
    let map = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let d = planar_distortion(&mesh, &map.uv).unwrap();
    println!(
        "head-neck annulus: {} vertices, modulus {:.6}, inner radius {:.6}, flipped {}, qc mean {:.4} max {:.3}, {:.2} s",
        mesh.vertex_count(),
        map.modulus,
        map.inner_radius,
        d.report.flipped_faces,
        d.report.qc_distortion.mean,
        d.report.qc_distortion.max,
        start.elapsed().as_secs_f64()
    );
    assert_eq!(d.report.flipped_faces, 0);
}

/// The tube cut open along its shortest seam maps onto the rectangle [log r, 0] x [0, 2 pi]
/// (log-polar coordinates): on a cylinder the seam is one straight column of edges, the two
/// copies of each seam vertex differ by exactly the period 2 pi, and no face flips.
#[test]
fn cylinder_cut_along_its_seam_maps_onto_a_rectangle() {
    let (n, m, h) = (32usize, 7usize, 1.0);
    let mesh = cylinder(n, m, h);
    let map = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let cut_count = map.cut.is_cut_edge.iter().filter(|&&c| c).count();
    assert_eq!(cut_count, m, "the seam has one edge per row");
    let copies = map.cut.mesh.vertex_count() - mesh.vertex_count();
    assert_eq!(copies, m + 1);
    let t = koebe_mesh::topology::Topology::new(&map.cut.mesh).unwrap();
    assert_eq!(
        (t.genus, t.boundary_loops.len()),
        (Some(0), 1),
        "{}",
        t.describe()
    );
    let d = planar_distortion(&map.cut.mesh, &map.log_polar).unwrap();
    assert_eq!(d.report.flipped_faces, 0);
    let log_r = map.inner_radius.ln();
    for (k, &v) in map.cut.original_vertex.iter().enumerate() {
        let [rho, _] = map.log_polar[k];
        assert!(rho >= log_r - 1e-12 && rho <= 1e-12);
        if k >= mesh.vertex_count() {
            let jump = map.log_polar[k][1] - map.log_polar[v as usize][1];
            assert!(
                (jump.abs() - 2.0 * PI).abs() < 1e-9,
                "vertex {v}: jump {jump}"
            );
        }
    }
    // The rectangle's aspect is the modulus: width log(1/r) over height 2 pi.
    assert!((-log_r / (2.0 * PI) - map.modulus).abs() < 1e-12);
}

/// Two vertices at one point (as scans have them) make two faces of zero area: the map runs in
/// the mollified metric and stays bijective, with the modulus of the mesh without the collapse
/// to within the collapse's own effect.
#[test]
fn a_zero_area_face_is_mollified_not_refused() {
    let good = planar_annulus(32, 8, 0.3);
    let mut p = good.positions().to_vec();
    // Vertex 3 of ring 4 onto vertex 4 of the same ring.
    let (a, b) = (4 * 32 + 3, 4 * 32 + 4);
    p[a] = p[b];
    let mesh = good.with_positions(p).unwrap();
    let map = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let exact = annulus_map(&good, &AnnulusOptions::default()).unwrap();
    println!(
        "mollification {:e} on {} faces; modulus {} against {}",
        map.mollification, map.mollified_faces, map.modulus, exact.modulus
    );
    assert!(map.mollification > 0.0);
    assert_eq!(map.mollified_faces, 2);
    assert_eq!(exact.mollification, 0.0);
    assert!((map.modulus - exact.modulus).abs() < 0.02 * exact.modulus);
    let d = planar_distortion(&mesh, &map.uv).unwrap().report;
    assert_eq!(d.zero_area_source_faces, 2);
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective);
}
