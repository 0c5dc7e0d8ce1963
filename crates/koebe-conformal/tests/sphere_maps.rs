//! Sphere maps on generated closed surfaces: icospheres (known answer: the identity up to a
//! rotation), ellipsoids and bumpy spheres (angle error under refinement, no flips), Mobius centering
//! and landmark alignment, topology errors.

use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::sphere::{
    center_by_area, fit_mobius_to_landmarks, flipped_faces, linear_sphere_map,
    spherical_conformal_map, vertex_areas, weighted_centroid, SphereMobius, SphereOptions,
    SphereRefine,
};
use koebe_linalg::Complex64;
use koebe_mesh::TriMesh;

/// Icosahedron subdivided `level` times (edge midpoints pushed to the unit sphere), faces
/// counter-clockwise seen from outside.
fn icosphere(level: usize) -> TriMesh {
    let (positions, faces) = koebe_testdata::icosphere(level as u32);
    TriMesh::new(positions, faces).unwrap()
}

fn unit(p: [f64; 3]) -> [f64; 3] {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    p.map(|c| c / n)
}

fn ellipsoid(level: usize) -> TriMesh {
    let s = icosphere(level);
    let p = s
        .positions()
        .iter()
        .map(|p| [p[0], 1.5 * p[1], 2.5 * p[2]])
        .collect();
    s.with_positions(p).unwrap()
}

/// Radius `1 + 0.15 * x y z * 4` plus a band of bumps: a star-shaped sphere with concave parts.
fn bumpy(level: usize) -> TriMesh {
    let s = icosphere(level);
    let p = s
        .positions()
        .iter()
        .map(|p| {
            let r = 1.0 + 0.6 * p[0] * p[1] * p[2] + 0.1 * (4.0 * p[2]).sin() * (3.0 * p[0]).cos();
            p.map(|c| r * c)
        })
        .collect();
    s.with_positions(p).unwrap()
}

/// Mean corner angle error in degrees: plain mean over corners, area-weighted mean.
fn angle_errors(mesh: &TriMesh, x: &[[f64; 3]]) -> (f64, f64, usize) {
    let d = spatial_distortion(mesh, x, Outward::FromCenter([0.0; 3])).unwrap();
    let mean = d.per_face.corner_mean_angle_error_deg();
    (mean, d.report.angle_error_deg.mean, d.report.flipped_faces)
}

/// Best rotation R (Horn's quaternion method) minimizing sum |R a_i - b_i|^2; returns the largest
/// remaining distance max |R a_i - b_i|.
fn max_deviation_after_rotation(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let mut s = [[0.0; 3]; 3];
    for (p, q) in a.iter().zip(b) {
        for r in 0..3 {
            for c in 0..3 {
                s[r][c] += p[r] * q[c];
            }
        }
    }
    let (sxx, sxy, sxz) = (s[0][0], s[0][1], s[0][2]);
    let (syx, syy, syz) = (s[1][0], s[1][1], s[1][2]);
    let (szx, szy, szz) = (s[2][0], s[2][1], s[2][2]);
    let n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    // Largest eigenvector by shifted power iteration.
    let shift: f64 = n.iter().flatten().map(|v| v.abs()).sum();
    let mut q = [1.0, 0.1, 0.2, 0.3];
    for _ in 0..2000 {
        let mut next = [0.0; 4];
        for r in 0..4 {
            next[r] = shift * q[r] + (0..4).map(|c| n[r][c] * q[c]).sum::<f64>();
        }
        let len = next.iter().map(|v| v * v).sum::<f64>().sqrt();
        q = next.map(|v| v / len);
    }
    let [w, x, y, z] = q;
    let rot = [
        [
            w * w + x * x - y * y - z * z,
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            w * w - x * x + y * y - z * z,
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            w * w - x * x - y * y + z * z,
        ],
    ];
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            let rp: Vec<f64> = (0..3)
                .map(|r| (0..3).map(|c| rot[r][c] * p[c]).sum())
                .collect();
            ((rp[0] - q[0]).powi(2) + (rp[1] - q[1]).powi(2) + (rp[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn icosphere_maps_to_itself_up_to_rotation() {
    let mut linear = Vec::new();
    let mut conformal = Vec::new();
    let mut angles = Vec::new();
    for level in 1..=4 {
        let mesh = icosphere(level);
        let map = |refine| {
            let m =
                spherical_conformal_map(&mesh, &SphereOptions::new().with_refine(refine)).unwrap();
            assert_eq!(m.flipped_faces, 0);
            assert!(m.centroid_norm < 1e-9);
            max_deviation_after_rotation(&m.positions, mesh.positions())
        };
        linear.push(map(SphereRefine::None));
        conformal.push(map(SphereRefine::Conformal));
        angles.push(map(SphereRefine::Angles));
    }
    eprintln!("icosphere max deviation, levels 1-4: linear {linear:?}");
    eprintln!("  conformal {conformal:?}");
    eprintln!("  angles {angles:?}");
    // Level 1 keeps the full icosahedral symmetry, under which the harmonic map is the identity;
    // the convergence is measured from level 2 on.
    for w in linear.windows(2) {
        assert!(w[1] < 0.7 * w[0], "linear error does not shrink: {w:?}");
    }
    for w in conformal[1..].windows(2) {
        assert!(w[1] < 0.35 * w[0], "conformal error does not shrink: {w:?}");
    }
    // The linear map converges at first order (the puncture), the harmonic map at second order.
    assert!(linear[3] < 0.05 && conformal[3] < 1e-4);
    // The input is its own chordal triangulation: zero angle error is reachable exactly.
    for &a in &angles {
        assert!(a < 1e-5, "angles refinement left {a:e}");
    }
}

#[test]
fn ellipsoid_and_bumpy_sphere_angle_error_shrinks() {
    for (name, make) in [
        ("ellipsoid", ellipsoid as fn(usize) -> TriMesh),
        ("bumpy", bumpy),
    ] {
        let mut previous: Option<[f64; 3]> = None;
        for level in 2..=4 {
            let mesh = make(level);
            let mut errors = [0.0; 3];
            for (k, refine) in [
                SphereRefine::None,
                SphereRefine::Conformal,
                SphereRefine::Angles,
            ]
            .into_iter()
            .enumerate()
            {
                let m = spherical_conformal_map(&mesh, &SphereOptions::new().with_refine(refine))
                    .unwrap();
                let (mean, weighted, flipped) = angle_errors(&mesh, &m.positions);
                eprintln!(
                    "{name} level {level} {refine:?}: corner mean {mean:.4} deg, area-weighted \
                     {weighted:.4} deg, {} iterations, converged {}",
                    m.iterations, m.converged
                );
                assert_eq!(flipped, 0);
                assert_eq!(m.flipped_faces, 0);
                assert!(m.centroid_norm < 1e-9);
                errors[k] = mean;
            }
            // The angle refinement minimizes exactly this kind of error.
            assert!(errors[2] < errors[0] && errors[2] < errors[1]);
            if let Some(p) = previous {
                for k in 0..3 {
                    assert!(errors[k] < 0.75 * p[k], "{name}: {p:?} -> {errors:?}");
                }
            }
            previous = Some(errors);
        }
    }
}

#[test]
fn cube_sphere_maps_to_itself_up_to_rotation() {
    let mut deviation = Vec::new();
    for segments in [8, 16] {
        let (p, t) = koebe_testdata::cube_sphere(segments);
        let mesh = TriMesh::new(p, t).unwrap();
        assert_eq!(mesh.vertex_count(), 6 * segments * segments + 2);
        assert_eq!(mesh.face_count(), 12 * segments * segments);
        let m = spherical_conformal_map(&mesh, &SphereOptions::new()).unwrap();
        assert_eq!(m.flipped_faces, 0);
        assert!(m.converged);
        deviation.push(max_deviation_after_rotation(&m.positions, mesh.positions()));
    }
    eprintln!("cube sphere max deviation, 8 and 16 segments: {deviation:?}");
    // The harmonic map of an inscribed mesh converges to the identity; the eight cube corners
    // (valence 3) slow it below second order on coarse meshes (measured ratio 0.37; 4 segments are
    // not yet in the asymptotic range).
    assert!(
        deviation[1] < 0.5 * deviation[0],
        "conformal error does not shrink: {deviation:?}"
    );
}

#[test]
fn refinements_do_not_depend_on_the_thread_count() {
    let mesh = bumpy(4);
    let options = SphereOptions::new().with_refine(SphereRefine::Angles);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| spherical_conformal_map(&mesh, &options).unwrap())
    };
    let one = run(1);
    let three = run(3);
    assert!(one.iterations > 0);
    assert_eq!(one.iterations, three.iterations);
    assert_eq!(one.final_energy.to_bits(), three.final_energy.to_bits());
    assert!(one.positions == three.positions, "positions differ");
}

#[test]
fn centering_puts_area_centroid_at_origin() {
    let mesh = bumpy(3);
    let weights = vertex_areas(&mesh);
    let mut x = linear_sphere_map(&mesh).unwrap().positions;
    // Push the map far off centre first with a strong boost.
    for p in x.iter_mut() {
        *p = koebe_conformal::sphere::mobius::boost([0.5, -0.3, 0.6], *p);
    }
    let before = weighted_centroid(&x, &weights);
    let report = center_by_area(&mut x, &weights).unwrap();
    let after = weighted_centroid(&x, &weights);
    let len = (after[0].powi(2) + after[1].powi(2) + after[2].powi(2)).sqrt();
    eprintln!(
        "centroid {before:?} -> {after:?} in {} steps",
        report.iterations
    );
    assert!(report.initial_norm > 0.5);
    assert!(len < 1e-9);
    assert_eq!(flipped_faces(mesh.triangles(), &x), 0);
    // Centering is idempotent and a centered map is left as it is.
    let y = x.clone();
    let again = center_by_area(&mut x, &weights).unwrap();
    assert_eq!(again.iterations, 0);
    assert_eq!(x, y);
}

#[test]
fn landmarks_recover_a_known_mobius_transformation() {
    let sphere = icosphere(3);
    let known = SphereMobius::from_complex([
        Complex64::new(1.2, 0.3),
        Complex64::new(-0.4, 0.9),
        Complex64::new(0.25, -0.1),
        Complex64::new(0.8, 0.5),
    ]);
    let targets: Vec<[f64; 3]> = sphere.positions().iter().map(|&p| known.apply(p)).collect();
    for ids in [vec![0usize, 5, 17], vec![3, 40, 100, 200, 321, 600]] {
        let s: Vec<[f64; 3]> = ids.iter().map(|&i| sphere.positions()[i]).collect();
        let t: Vec<[f64; 3]> = ids.iter().map(|&i| targets[i]).collect();
        let fit = fit_mobius_to_landmarks(&s, &t).unwrap();
        let worst = sphere
            .positions()
            .iter()
            .zip(&targets)
            .map(|(p, q)| {
                let r = fit.mobius.apply(*p);
                ((r[0] - q[0]).powi(2) + (r[1] - q[1]).powi(2) + (r[2] - q[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        eprintln!(
            "{} landmarks: rms {:e}, worst vertex {worst:e}",
            ids.len(),
            fit.rms
        );
        assert!(fit.rms < 1e-12);
        assert!(worst < 1e-9);
    }
    // Noisy targets: more landmarks are fitted in the least squares sense, better than the start.
    let ids: Vec<usize> = (0..sphere.vertex_count()).step_by(37).collect();
    let s: Vec<[f64; 3]> = ids.iter().map(|&i| sphere.positions()[i]).collect();
    let t: Vec<[f64; 3]> = ids
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let q = targets[i];
            let e = 0.01 * ((k as f64) * 1.7).sin();
            unit([q[0] + e, q[1] - e, q[2] + 0.5 * e])
        })
        .collect();
    let fit = fit_mobius_to_landmarks(&s, &t).unwrap();
    let known_rms = (s
        .iter()
        .zip(&t)
        .map(|(p, q)| {
            let r = known.apply(*p);
            (r[0] - q[0]).powi(2) + (r[1] - q[1]).powi(2) + (r[2] - q[2]).powi(2)
        })
        .sum::<f64>()
        / s.len() as f64)
        .sqrt();
    eprintln!(
        "noisy: fitted rms {:e}, known map rms {known_rms:e}",
        fit.rms
    );
    assert!(fit.rms <= known_rms);
}

#[test]
fn landmark_option_moves_landmarks_to_targets() {
    let mesh = ellipsoid(2);
    let targets = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let landmarks = [0u32, 7, 30]
        .iter()
        .zip(targets)
        .map(|(&vertex, target)| koebe_conformal::sphere::SphereLandmark { vertex, target })
        .collect();
    let m = spherical_conformal_map(
        &mesh,
        &SphereOptions::new()
            .with_refine(SphereRefine::None)
            .with_landmarks(landmarks),
    )
    .unwrap();
    let rms = m.landmark_rms.unwrap();
    assert!(rms < 1e-10, "three landmarks are fitted exactly: {rms:e}");
    for (v, t) in [0usize, 7, 30].iter().zip(targets) {
        let p = m.positions[*v];
        assert!((p[0] - t[0]).abs() + (p[1] - t[1]).abs() + (p[2] - t[2]).abs() < 1e-9);
    }
    assert_eq!(m.flipped_faces, 0);
}

#[test]
fn wrong_topology_is_named() {
    // A torus of revolution.
    let (nu, nv) = (12usize, 8usize);
    let mut p = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (a, b) = (
                i as f64 * std::f64::consts::TAU / nu as f64,
                j as f64 * std::f64::consts::TAU / nv as f64,
            );
            let r = 2.0 + 0.7 * b.cos();
            p.push([r * a.cos(), r * a.sin(), 0.7 * b.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut f = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let torus = TriMesh::new(p, f).unwrap();
    let err = spherical_conformal_map(&torus, &SphereOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "sphere map needs a closed genus-0 surface; this mesh has genus 1, 0 boundary loops, 1 component: \
         it is a closed genus-1 surface, try `koebe torus` (or `koebe flatten`)"
    );
    // An icosphere with one face removed is a disk.
    let s = icosphere(1);
    let (pos, mut tri) = s.into_parts();
    tri.pop();
    let disk = TriMesh::new(pos, tri).unwrap();
    let err = spherical_conformal_map(&disk, &SphereOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "sphere map needs a closed genus-0 surface; this mesh has genus 0, 1 boundary loop, 1 component: \
         it is a topological disk, try `koebe disk` (or `koebe rectangle`)"
    );
    // Too few landmarks.
    let err = spherical_conformal_map(
        &icosphere(1),
        &SphereOptions::new().with_landmarks(vec![koebe_conformal::sphere::SphereLandmark {
            vertex: 0,
            target: [0.0, 0.0, 1.0],
        }]),
    )
    .unwrap_err();
    assert!(err.to_string().contains("at least 3 landmarks"), "{err}");
}
