//! CETM (discrete Yamabe flow with Ptolemy flips): known conformal factors recovered, every run
//! to a curvature residual below 1e-10, Gauss-Bonnet refusals, slivers that need flips, the flat
//! torus modulus against the holomorphic-form torus map, finite-difference derivatives.

use koebe_conformal::flow::{cetm, CetmOptions, CetmProblem, CetmResult, CetmTarget, FlowError};
use koebe_conformal::torus::torus_map;
use koebe_discrete::intrinsic::{Geometry, IntrinsicTriangulation};
use koebe_linalg::mul_vec;
use koebe_mesh::geometry::face_edge_lengths;
use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// A smooth, non-harmonic conformal factor on the unit square.
fn known_u(p: [f64; 3]) -> f64 {
    0.5 * p[0] * p[0] - 0.3 * p[0] * p[1] + 0.4 * (2.0 * p[1]).sin()
}

fn planar(n: usize, shear: f64) -> TriMesh {
    let (p, t) = koebe_testdata::sheared_grid(n, shear);
    TriMesh::from_planar(&p, t).unwrap()
}

/// The planar mesh's lengths scaled by `exp((u*_i + u*_j)/2)`.
fn scaled_triangulation(mesh: &TriMesh, u: &[f64]) -> IntrinsicTriangulation {
    let lengths: Vec<[f64; 3]> = face_edge_lengths(mesh)
        .iter()
        .zip(mesh.triangles())
        .map(|(l, t)| {
            [0, 1, 2].map(|c| {
                let (a, b) = (t[(c + 1) % 3] as usize, t[(c + 2) % 3] as usize);
                l[c] * (0.5 * (u[a] + u[b])).exp()
            })
        })
        .collect();
    IntrinsicTriangulation::from_face_lengths(mesh.vertex_count(), mesh.triangles(), &lengths)
        .unwrap()
}

/// Largest distance between `uv` and the planar positions after the best similarity
/// `z -> a w + b` (complex least squares).
fn similarity_error(mesh: &TriMesh, uv: &[[f64; 2]]) -> f64 {
    let n = uv.len() as f64;
    let mw = uv
        .iter()
        .fold([0.0; 2], |m, w| [m[0] + w[0] / n, m[1] + w[1] / n]);
    let mz = mesh
        .positions()
        .iter()
        .fold([0.0; 2], |m, z| [m[0] + z[0] / n, m[1] + z[1] / n]);
    // a = sum conj(w') z' / sum |w'|^2.
    let (mut num, mut den) = ([0.0; 2], 0.0);
    for (w, z) in uv.iter().zip(mesh.positions()) {
        let (w, z) = ([w[0] - mw[0], w[1] - mw[1]], [z[0] - mz[0], z[1] - mz[1]]);
        num[0] += w[0] * z[0] + w[1] * z[1];
        num[1] += w[0] * z[1] - w[1] * z[0];
        den += w[0] * w[0] + w[1] * w[1];
    }
    let a = [num[0] / den, num[1] / den];
    uv.iter()
        .zip(mesh.positions())
        .map(|(w, z)| {
            let w = [w[0] - mw[0], w[1] - mw[1]];
            let q = [
                a[0] * w[0] - a[1] * w[1] + mz[0],
                a[0] * w[1] + a[1] * w[0] + mz[1],
            ];
            (q[0] - z[0]).hypot(q[1] - z[1])
        })
        .fold(0.0, f64::max)
}

#[test]
fn boundary_scale_factors_recover_a_known_conformal_factor() {
    // A Delaunay planar mesh (right triangles), so that the Delaunay retriangulation of the
    // solution metric is the mesh itself and its positions come back.
    let mesh = planar(12, 0.0);
    let ustar: Vec<f64> = mesh.positions().iter().map(|&p| known_u(p)).collect();
    let tri = scaled_triangulation(&mesh, &ustar);
    let minus: Vec<f64> = ustar.iter().map(|x| -x).collect();
    let target = CetmTarget::flat_with_boundary_scale(&tri, &minus).unwrap();
    let r = cetm(&tri, &target, &CetmOptions::default()).unwrap();
    let err =
        r.u.iter()
            .zip(&ustar)
            .map(|(a, b)| (a + b).abs())
            .fold(0.0, f64::max);
    let layout = r.flat_layout().unwrap();
    let pos_err = similarity_error(&mesh, &layout.uv);
    println!(
        "dirichlet: {} iterations, {} flips, residual {:.1e}, u error {err:.1e}, positions {pos_err:.1e}, \
         symbolic {} numeric {}, energy {:?}",
        r.iterations,
        r.flips,
        r.curvature_residual,
        r.symbolic_factorizations,
        r.numeric_factorizations,
        r.energy_history
    );
    assert!(r.converged && r.curvature_residual < 1e-10);
    assert!(err < 1e-8);
    assert!(pos_err < 1e-8);
    assert!(layout.seam_gap < 1e-10);
    assert_eq!(r.degenerate_faces, 0);
    assert!(r.delaunay);
    // The energy decreases monotonically along the Newton steps.
    for w in r.energy_history.windows(2) {
        assert!(w[1] <= w[0] + 1e-9 * w[0].abs().max(1.0), "{w:?}");
    }
}

#[test]
fn boundary_curvature_recovers_the_factor_up_to_a_constant() {
    let mesh = planar(10, 0.0);
    let ustar: Vec<f64> = mesh.positions().iter().map(|&p| known_u(p)).collect();
    let tri = scaled_triangulation(&mesh, &ustar);
    let flat = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let kappa = flat.angle_defects(Geometry::Euclidean).unwrap();
    let target = CetmTarget::flat_with_boundary_curvature(&tri, &kappa).unwrap();
    let r = cetm(&tri, &target, &CetmOptions::default()).unwrap();
    // Vertex 0 is pinned to u = 0, so u = -u* + u*_0.
    let err =
        r.u.iter()
            .zip(&ustar)
            .map(|(a, b)| (a + b - ustar[0]).abs())
            .fold(0.0, f64::max);
    let layout = r.flat_layout().unwrap();
    let pos_err = similarity_error(&mesh, &layout.uv);
    println!(
        "neumann: {} iterations, {} flips, residual {:.1e}, u error {err:.1e}, positions {pos_err:.1e}",
        r.iterations, r.flips, r.curvature_residual
    );
    assert!(r.converged && r.curvature_residual < 1e-10);
    assert!(err < 1e-8);
    assert!(pos_err < 1e-8);

    // One boundary curvature off by 1e-3 breaks Gauss-Bonnet and is refused.
    let mut bad = kappa.clone();
    let b = (0..bad.len())
        .find(|&v| flat.boundary_vertex_flags()[v])
        .unwrap();
    bad[b] += 1e-3;
    let target = CetmTarget::flat_with_boundary_curvature(&tri, &bad).unwrap();
    match cetm(&tri, &target, &CetmOptions::default()) {
        Err(FlowError::GaussBonnet { sum, expected, .. }) => {
            assert!((sum - expected - 1e-3).abs() < 1e-9);
            assert!((expected - 2.0 * PI).abs() < 1e-12);
        }
        other => panic!("expected a Gauss-Bonnet error, got {other:?}"),
    }
}

#[test]
fn slivers_converge_with_flips_and_break_without() {
    // A zigzag strip of 162-degree slivers, flattened with a strongly varying boundary scale.
    let mesh = planar(12, 3.0);
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let g: Vec<f64> = mesh
        .positions()
        .iter()
        .map(|p| 0.6 * (p[0] * p[0] - p[1] * p[1]) + 0.3 * p[1])
        .collect();
    let target = CetmTarget::flat_with_boundary_scale(&tri, &g).unwrap();
    let with = cetm(&tri, &target, &CetmOptions::default()).unwrap();
    println!(
        "slivers with flips: {} iterations, {} flips, residual {:.1e}, min angle {:.2} deg, symbolic {} numeric {}",
        with.iterations,
        with.flips,
        with.curvature_residual,
        with.min_angle.to_degrees(),
        with.symbolic_factorizations,
        with.numeric_factorizations
    );
    assert!(with.converged && with.curvature_residual < 1e-10);
    assert!(with.flips > 0);
    assert_eq!(with.degenerate_faces, 0);
    assert!(with.delaunay && with.min_angle > 0.0);
    let without = cetm(&tri, &target, &CetmOptions::default().with_flips(false));
    match &without {
        Ok(r) => {
            println!(
                "slivers without flips: converged {}, {} iterations, residual {:.1e}, degenerate faces {}, delaunay {}",
                r.converged, r.iterations, r.curvature_residual, r.degenerate_faces, r.delaunay
            );
            assert!(!r.converged || r.degenerate_faces > 0);
            assert!(!r.delaunay);
        }
        Err(e) => println!("slivers without flips: {e}"),
    }
}

#[test]
fn flat_torus_modulus_matches_the_torus_map() {
    let mesh = read_mesh(&koebe_testdata::bundled("meshes/odedstein_torus.obj"))
        .unwrap()
        .mesh;
    let r = flat_closed_cetm(&mesh);
    let layout = r.flat_layout().unwrap();
    let tau = layout.tau.unwrap();
    let reference = torus_map(&mesh).unwrap().tau;
    let diff = (tau[0] - reference[0]).hypot(tau[1] - reference[1]);
    println!(
        "odedstein torus: {} iterations, {} flips, residual {:.1e}, tau {tau:?}, torus map {reference:?}, difference {diff:.1e}",
        r.iterations, r.flips, r.curvature_residual
    );
    assert!(r.converged && r.curvature_residual < 1e-10);
    // The two discretizations (nonlinear discrete conformal metric on the Delaunay
    // retriangulation, linear cotan-harmonic forms on the mesh) agree to first order only; on
    // the tori of revolution below both converge to the analytic modulus at second order, and
    // their difference here is 5e-4 relative.
    assert!(diff < 1e-3 * reference[1]);
    // The seams of a flat torus are translations.
    for m in &layout.seams {
        assert!((m.motion.m[0].re - 1.0).abs() < 1e-8 && m.motion.m[0].im.abs() < 1e-8);
    }
}

#[test]
fn torus_of_revolution_modulus_converges_to_the_analytic_one() {
    let (big, small) = (2.0f64, 1.0f64);
    let t = small / (big * big - small * small).sqrt();
    let exact = if t >= 1.0 { t } else { 1.0 / t };
    let mut errors = Vec::new();
    for n in [16usize, 32] {
        let m = ((n as f64) * small / big).round().max(6.0) as usize;
        let (p, f) = koebe_testdata::torus_of_revolution(n, m, big, small);
        let mesh = TriMesh::new(p, f).unwrap();
        let r = flat_closed_cetm(&mesh);
        assert!(r.converged && r.curvature_residual < 1e-10);
        let tau = r.flat_layout().unwrap().tau.unwrap();
        let reference = torus_map(&mesh).unwrap().tau;
        let err = tau[0].hypot(tau[1] - exact);
        let diff = (tau[0] - reference[0]).hypot(tau[1] - reference[1]);
        println!(
            "torus {n}x{m}: {} iterations, {} flips, tau {tau:?} (exact i {exact:.6}), error {err:.2e}, vs torus map {diff:.2e}",
            r.iterations, r.flips
        );
        errors.push((err, diff));
    }
    // Refinement reduces the error and the distance to the torus map (second order: about four
    // times smaller per halving).
    assert!(errors[1].0 < 0.3 * errors[0].0, "{errors:?}");
    assert!(errors[1].1 < 0.3 * errors[0].1, "{errors:?}");
}

#[test]
fn energy_gradient_and_hessian_agree_with_finite_differences() {
    let mesh = planar(4, 0.5);
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let n = tri.vertex_count();
    let k: Vec<f64> = (0..n).map(|v| 0.05 * (v as f64).sin()).collect();
    let bu: Vec<f64> = (0..n).map(|v| 0.1 * (0.7 * v as f64).cos()).collect();
    let target = CetmTarget::with_boundary_scale(&tri, &k, &bu).unwrap();
    let mut problem = CetmProblem::new(&tri, &target, false).unwrap();
    let mut u = problem.initial_u();
    for &v in problem.free_vertices().to_vec().iter() {
        u[v] = 0.2 * (1.3 * v as f64).sin();
    }
    let ev = problem.evaluate(&u).unwrap();
    let hessian = problem.hessian_of(&ev).unwrap();
    let h = 1e-5;
    let (mut grad_err, mut hess_err): (f64, f64) = (0.0, 0.0);
    for &v in problem.free_vertices().to_vec().iter() {
        let (mut up, mut dn) = (u.clone(), u.clone());
        up[v] += h;
        dn[v] -= h;
        let (ep, ed) = (
            problem.evaluate(&up).unwrap(),
            problem.evaluate(&dn).unwrap(),
        );
        let fd = (ep.energy - ed.energy) / (2.0 * h);
        grad_err = grad_err.max((fd - ev.gradient[v]).abs());
        // Hessian column v: d(grad)/du_v, against L e_v.
        let mut e = vec![0.0; n];
        e[v] = 1.0;
        let col = mul_vec(&hessian, &e);
        for &w in problem.free_vertices() {
            let fd = (ep.gradient[w] - ed.gradient[w]) / (2.0 * h);
            hess_err = hess_err.max((fd - col[w]).abs());
        }
    }
    println!("finite differences: gradient {grad_err:.1e}, Hessian {hess_err:.1e}");
    assert!(grad_err < 1e-7);
    assert!(hess_err < 1e-7);
}

#[test]
fn energy_is_continuous_across_ptolemy_flips() {
    // With flips on, the energy along a line through u is smooth although the triangulation
    // changes: second differences stay small compared with the Hessian scale.
    let mesh = planar(6, 2.0);
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let n = tri.vertex_count();
    let target = CetmTarget::flat_with_boundary_scale(&tri, &vec![0.0; n]).unwrap();
    let mut problem = CetmProblem::new(&tri, &target, true).unwrap();
    let dir: Vec<f64> = mesh
        .positions()
        .iter()
        .zip(tri.boundary_vertex_flags())
        .map(|(p, &b)| if b { 0.0 } else { 3.0 * (p[0] - p[1]) })
        .collect();
    let samples: Vec<f64> = (0..=40)
        .map(|s| {
            let t = s as f64 / 40.0;
            let u: Vec<f64> = dir.iter().map(|d| t * d).collect();
            problem.evaluate(&u).unwrap().energy
        })
        .collect();
    let flips = problem.flips();
    let worst_second = samples
        .windows(3)
        .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs())
        .fold(0.0, f64::max);
    let typical = (samples[0] - 2.0 * samples[20] + samples[40]).abs() / 400.0;
    println!("energy along a line: {flips} flips, max second difference {worst_second:.2e}, mean {typical:.2e}");
    assert!(flips > 0);
    // A jump of the energy at a flip would show up as a second difference of its size.
    assert!(worst_second < 3.0 * typical + 1e-12);
}

/// Smallest corner angle of `tri` overall and over the faces that touch the boundary, degrees.
fn min_angles(tri: &IntrinsicTriangulation) -> (f64, f64) {
    let angles = tri.corner_angles(Geometry::Euclidean).unwrap();
    let boundary = tri.boundary_vertex_flags();
    let (mut all, mut at_boundary) = (f64::INFINITY, f64::INFINITY);
    for (t, a) in tri.triangles().iter().zip(&angles) {
        let m = a.iter().fold(f64::INFINITY, |m, &x| m.min(x)).to_degrees();
        all = all.min(m);
        if t.iter().any(|&v| boundary[v as usize]) {
            at_boundary = at_boundary.min(m);
        }
    }
    (all, at_boundary)
}

/// The free-boundary flattening (boundary scale factor 0, the minimal area distortion of
/// Springborn, Schroder, Pinkall 2008) of a surface with boundary: converged, intrinsic
/// Delaunay, no degenerate face, and a flat layout of the flipped triangulation (cut open
/// unless it is a disk) in which every face keeps its orientation and the cut closes up to
/// round-off. Returns (smallest angle of the input, smallest angle of the result overall and
/// at the boundary, all in degrees).
fn check_free_boundary(name: &str, mesh: &TriMesh) -> (f64, f64, f64) {
    let tri = IntrinsicTriangulation::from_mesh(mesh).unwrap();
    let target =
        CetmTarget::flat_with_boundary_scale(&tri, &vec![0.0; tri.vertex_count()]).unwrap();
    let r = cetm(&tri, &target, &CetmOptions::default()).unwrap();
    let (input, _) = min_angles(&tri);
    let (all, at_boundary) = min_angles(&r.triangulation);
    let layout = r.flat_layout().unwrap();
    let flipped = layout
        .cut
        .triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| layout.uv[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        })
        .count();
    println!(
        "{name}: {} vertices, Euler characteristic {}, {} iterations, {} flips, residual {:.1e}; min angle input {input:.3} deg, result {all:.3} deg (boundary faces {at_boundary:.3} deg), {} degenerate, {flipped} flipped in the layout",
        tri.vertex_count(),
        tri.euler_characteristic(),
        r.iterations,
        r.flips,
        r.curvature_residual,
        r.degenerate_faces
    );
    assert!(r.converged && r.curvature_residual < 1e-10, "{name}");
    assert!(r.delaunay, "{name}: not intrinsic Delaunay");
    assert_eq!(r.degenerate_faces, 0, "{name}");
    assert!(r.min_angle > 0.0, "{name}");
    // One numeric factorization per step; a symbolic one only when flips changed the pattern.
    assert_eq!(r.numeric_factorizations, r.iterations, "{name}");
    assert!(
        (1..=r.numeric_factorizations).contains(&r.symbolic_factorizations),
        "{name}: {} symbolic factorizations",
        r.symbolic_factorizations
    );
    assert_eq!(flipped, 0, "{name}: flipped faces in the layout");
    assert!(
        layout.seam_gap < 1e-8,
        "{name}: seam gap {:e}",
        layout.seam_gap
    );
    (input, all, at_boundary)
}

#[test]
fn free_boundary_flattening_of_the_bundled_disks_keeps_every_triangle() {
    let mut disks = 0;
    for path in koebe_testdata::bundled_meshes() {
        let mesh = read_mesh(&path).unwrap().mesh;
        let Ok(tri) = IntrinsicTriangulation::from_mesh(&mesh) else {
            continue;
        };
        if !(tri.has_boundary() && tri.euler_characteristic() == 1) || mesh.vertex_count() > 20_000
        {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        check_free_boundary(&name, &mesh);
        disks += 1;
    }
    assert!(disks >= 2, "only {disks} bundled disks");
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn free_boundary_flattening_of_the_face_scans_keeps_every_triangle() {
    for name in [
        "face/bff_face.obj",
        "face/cfwen_face.off",
        "face/face_area_generic_neutral_mesh.obj",
    ] {
        let mesh = read_mesh(&koebe_testdata::extended(name)).unwrap().mesh;
        check_free_boundary(name, &mesh);
    }
}

/// CETM with default options to the flat metric of a closed mesh.
fn flat_closed_cetm(mesh: &TriMesh) -> CetmResult {
    let tri = IntrinsicTriangulation::from_mesh(mesh).unwrap();
    cetm(
        &tri,
        &CetmTarget::flat_closed(&tri),
        &CetmOptions::default(),
    )
    .unwrap()
}
