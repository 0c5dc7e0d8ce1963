//! Distortion measures against known answers: the identity, affine maps with known singular
//! values and Beltrami coefficients, reflections, and area shares.

mod disk_support;

use disk_support::*;
use koebe_conformal::distortion::{planar_distortion, spatial_distortion, Outward};
use koebe_mesh::TriMesh;

#[test]
fn identity_map_is_undistorted() {
    let (p, t) = ring_disk(5, wobble);
    let mesh = planar(&p, &t);
    let d = planar_distortion(&mesh, &p).unwrap();
    let r = &d.report;
    assert_eq!(r.flipped_faces, 0);
    assert_eq!(r.faces, t.len());
    assert!((r.qc_distortion.max - 1.0).abs() < 1e-12);
    assert!(r.beltrami_abs.max < 1e-12);
    assert!(r.angle_error_deg.max < 1e-10);
    assert!(r.log_area_ratio.max < 1e-12);
    // The same in space, on a curved surface mapped to itself.
    let positions: Vec<[f64; 3]> = p.iter().map(|z| [z[0], z[1], z[0] * z[1]]).collect();
    let mesh = TriMesh::new(positions.clone(), t.clone()).unwrap();
    let d = spatial_distortion(&mesh, &positions, Outward::SourceNormal).unwrap();
    assert_eq!(d.report.flipped_faces, 0);
    assert!((d.report.qc_distortion.max - 1.0).abs() < 1e-12);
    assert!(d.report.angle_error_deg.max < 1e-10);
}

#[test]
fn affine_map_has_its_singular_value_ratio_and_beltrami_coefficient() {
    // f(z) = A z with A = R(0.4) diag(3, 1) R(-1.1): singular values 3 and 1, so
    // sigma_max / sigma_min = 3 and |mu| = (3 - 1) / (3 + 1) = 1/2; angles change, area shares do
    // not.
    let rot = |t: f64, p: [f64; 2]| {
        [
            t.cos() * p[0] - t.sin() * p[1],
            t.sin() * p[0] + t.cos() * p[1],
        ]
    };
    let f = |p: [f64; 2]| {
        let q = rot(-1.1, p);
        rot(0.4, [3.0 * q[0], q[1]])
    };
    let (p, t) = ring_disk(4, wobble);
    let mesh = planar(&p, &t);
    let uv: Vec<[f64; 2]> = p.iter().map(|&z| f(z)).collect();
    let d = planar_distortion(&mesh, &uv).unwrap();
    for (q, m) in d
        .per_face
        .qc_distortion
        .iter()
        .zip(&d.per_face.beltrami_abs)
    {
        assert!((q - 3.0).abs() < 1e-12, "{q}");
        assert!((m - 0.5).abs() < 1e-12, "{m}");
    }
    assert!((d.report.qc_distortion.mean - 3.0).abs() < 1e-12);
    assert!((d.report.qc_distortion.p95 - 3.0).abs() < 1e-12);
    assert!(d.report.log_area_ratio.max < 1e-12);
    assert!(d.report.angle_error_deg.max > 1.0);
    assert_eq!(d.report.flipped_faces, 0);
}

#[test]
fn single_triangle_stretch_and_angles() {
    // Right isosceles triangle stretched by 2 along x: angles 90, 45, 45 become
    // 90, atan(1/2), atan(2) in degrees.
    let mesh =
        TriMesh::from_planar(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], vec![[0, 1, 2]]).unwrap();
    let uv = [[0.0, 0.0], [2.0, 0.0], [0.0, 1.0]];
    let d = planar_distortion(&mesh, &uv).unwrap();
    assert!((d.per_face.qc_distortion[0] - 2.0).abs() < 1e-15);
    assert!((d.per_face.beltrami_abs[0] - 1.0 / 3.0).abs() < 1e-15);
    let e = d.per_face.angle_error_deg[0];
    assert!(e[0].abs() < 1e-12);
    assert!((e[1] - (45.0 - 0.5f64.atan().to_degrees())).abs() < 1e-12);
    assert!((e[2] - (2.0f64.atan().to_degrees() - 45.0)).abs() < 1e-12);
    // One face: its area share is 1 before and after.
    assert!(d.per_face.log_area_ratio[0].abs() < 1e-15);
}

#[test]
fn reflected_triangle_is_flipped() {
    let (p, t) = ring_disk(3, |_, _| 0.0);
    let mesh = planar(&p, &t);
    // Reflect one interior vertex's star through... simply mirror the whole map: all flipped.
    let mirrored: Vec<[f64; 2]> = p.iter().map(|z| [z[0], -z[1]]).collect();
    let d = planar_distortion(&mesh, &mirrored).unwrap();
    assert_eq!(d.report.flipped_faces, t.len());
    // A reflection is anticonformal: sigma ratio 1, but f_z = 0, so |mu| is infinite (> 1).
    assert!(d.per_face.beltrami_abs.iter().all(|m| *m > 1.0));
    // Push one boundary vertex across the center: the faces at it turn over.
    let mut folded = p.clone();
    let v = 1 + 6 + 12; // first vertex of ring 3, at angle 0
    folded[v] = [-0.2, 0.0];
    let d = planar_distortion(&mesh, &folded).unwrap();
    assert!(d.report.flipped_faces > 0);
    let flipped: Vec<usize> = (0..t.len()).filter(|&f| d.per_face.flipped[f]).collect();
    assert!(flipped.iter().all(|&f| t[f].contains(&(v as u32))));
    // In space: the unit sphere's octahedron with one face turned inside out.
    let (octa, faces) = koebe_testdata::octahedron();
    let mesh = TriMesh::new(octa.clone(), faces).unwrap();
    let d = spatial_distortion(&mesh, &octa, Outward::FromCenter([0.0; 3])).unwrap();
    assert_eq!(d.report.flipped_faces, 0);
    let mut pushed = octa.clone();
    pushed[4] = [0.0, 0.0, -0.5]; // the north pole pushed through the center
    let d = spatial_distortion(&mesh, &pushed, Outward::FromCenter([0.0; 3])).unwrap();
    assert_eq!(d.report.flipped_faces, 4);
    assert!(d.per_face.beltrami_abs[..4].iter().all(|m| *m > 1.0));
}

#[test]
fn log_area_ratio_uses_area_shares() {
    // Two right triangles of area 1/2; the map triples one's area and keeps the other: shares
    // 3/4 and 1/4 against 1/2 and 1/2.
    let mesh = TriMesh::from_planar(
        &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let uv = [[0.0, 0.0], [2.0, -1.0], [1.0, 1.0], [0.0, 1.0]];
    let d = planar_distortion(&mesh, &uv).unwrap();
    let l = &d.per_face.log_area_ratio;
    assert!((l[0] - 1.5f64.ln()).abs() < 1e-12, "{l:?}");
    assert!((l[1] - 0.5f64.ln()).abs() < 1e-12, "{l:?}");
}

#[test]
fn bad_input_is_named() {
    let mesh =
        TriMesh::from_planar(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], vec![[0, 1, 2]]).unwrap();
    let err = planar_distortion(&mesh, &[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]).unwrap_err();
    assert!(err.to_string().contains("vertex 1"), "{err}");
    let err = planar_distortion(&mesh, &[[0.0, 0.0]]).unwrap_err();
    assert!(err.to_string().contains("expected 3"), "{err}");
    let flat =
        TriMesh::from_planar(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], vec![[0, 1, 2]]).unwrap();
    // A face of zero area has no distortion: it is counted apart and left out of the summaries.
    let d = planar_distortion(&flat, &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
    assert_eq!(d.report.zero_area_source_faces, 1);
    assert_eq!(d.report.flipped_faces, 0);
    assert!(d.report.qc_distortion.max.is_nan());
    assert!(d.per_face.qc_distortion[0].is_nan());
}
