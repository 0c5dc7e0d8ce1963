//! Registration of a bundled face scan onto a smooth deformation of itself (jaw opening and a
//! smile): the same vertices, so the identity is the ground truth.

use koebe_mesh::io::read_mesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use koebe_qc::synthetic::jaw_opening_and_smile;
use koebe_qc::{register_disk, resample_overlay, RegistrationOptions};

/// Bounding box (min, max) of the positions.
fn bounds(mesh: &TriMesh) -> ([f64; 3], [f64; 3]) {
    koebe_mesh::geometry::bounding_box(mesh.positions())
}

/// `count` interior vertices spread over the face by farthest point sampling (deterministic).
fn spread_landmarks(mesh: &TriMesh, count: usize) -> Vec<u32> {
    let topology = Topology::new(mesh).unwrap();
    let mut on_boundary = vec![false; mesh.vertex_count()];
    for l in &topology.boundary_loops {
        for &v in l {
            on_boundary[v as usize] = true;
        }
    }
    // Keep one ring of distance from the boundary: no landmark on a boundary neighbour either.
    let mut near = on_boundary.clone();
    for t in mesh.triangles() {
        if t.iter().any(|&v| on_boundary[v as usize]) {
            for &v in t {
                near[v as usize] = true;
            }
        }
    }
    let dist = |a: usize, b: usize| {
        let (p, q) = (mesh.position(a), mesh.position(b));
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    let candidates: Vec<usize> = (0..mesh.vertex_count()).filter(|&v| !near[v]).collect();
    let mut chosen = vec![candidates[candidates.len() / 2]];
    while chosen.len() < count {
        let next = *candidates
            .iter()
            .max_by(|&&a, &&b| {
                let da = chosen
                    .iter()
                    .map(|&c| dist(a, c))
                    .fold(f64::INFINITY, f64::min);
                let db = chosen
                    .iter()
                    .map(|&c| dist(b, c))
                    .fold(f64::INFINITY, f64::min);
                da.total_cmp(&db)
            })
            .unwrap();
        chosen.push(next);
    }
    chosen.into_iter().map(|v| v as u32).collect()
}

#[test]
fn face_registered_onto_its_jaw_opening_and_smile() {
    let path = koebe_testdata::bundled("face/cfwen_face.off");
    let source = read_mesh(&path).unwrap().mesh;
    let target = jaw_opening_and_smile(&source).unwrap();
    let landmarks: Vec<(u32, u32)> = spread_landmarks(&source, 16)
        .into_iter()
        .map(|v| (v, v))
        .collect();
    let options = RegistrationOptions {
        identity_truth: true,
        ..RegistrationOptions::default()
    };
    let reg = register_disk(&source, &target, &landmarks, &options, |_| true).unwrap();
    let r = &reg.report;
    let (lo, hi) = bounds(&target);
    let size = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt();
    let error = r.vertex_error_mean.unwrap();
    let baseline = r.baseline_error_mean.unwrap();
    eprintln!(
        "face: size {size:.4}, vertex error {error:.3e} ({:.3}%), baseline {baseline:.3e}, \
         k {:.4}, std {:.4}, iterations {}, folds {}, baseline folds {}, landmark error {:.1e}",
        100.0 * error / size,
        r.measures.k,
        r.measures.mu_std,
        r.iterations,
        r.measures.folds,
        r.baseline_folds,
        r.landmark_error_max
    );
    assert!(
        r.landmark_error_max < 1e-9,
        "landmark error {}",
        r.landmark_error_max
    );
    assert_eq!(r.measures.folds, 0);
    assert!(r.measures.homeomorphism);
    assert!(
        error < 0.01 * size,
        "mean vertex error {error} of size {size}"
    );
    assert!(
        error < baseline,
        "Koebe {error} against the spline's {baseline}"
    );
    // Resampling the target's own x coordinate gives the mapped points' x coordinates.
    let x: Vec<f64> = target.positions().iter().map(|p| p[0]).collect();
    let resampled = resample_overlay(&target, &x, &reg.correspondence).unwrap();
    for (a, p) in resampled.iter().zip(&reg.points) {
        assert!((a - p[0]).abs() < 1e-12);
    }
}

/// The 68 Multi-PIE landmarks of the bundled ICT face (lines `NUMBER VERTEX`).
fn ict_landmarks() -> Vec<u32> {
    let path = koebe_testdata::bundled("face/landmarks_multipie68.txt");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn ict_face_with_open_eyes_and_mouth_registered_with_its_68_landmarks() {
    let path = koebe_testdata::bundled("face/face_area_generic_neutral_mesh.obj.gz");
    let source = read_mesh(&path).unwrap().mesh;
    let target = jaw_opening_and_smile(&source).unwrap();
    let landmarks: Vec<(u32, u32)> = ict_landmarks().into_iter().map(|v| (v, v)).collect();
    assert_eq!(landmarks.len(), 68);
    let options = RegistrationOptions {
        identity_truth: true,
        ..RegistrationOptions::default()
    };
    let reg = register_disk(&source, &target, &landmarks, &options, |_| true).unwrap();
    let r = &reg.report;
    // Two eyes and the mouth on each side.
    assert_eq!(r.holes_filled, [3, 3]);
    assert_eq!(reg.points.len(), source.vertex_count());
    assert_eq!(reg.mu.len(), source.face_count());
    let (lo, hi) = bounds(&target);
    let size = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt();
    let error = r.vertex_error_mean.unwrap();
    let baseline = r.baseline_error_mean.unwrap();
    eprintln!(
        "ICT face: size {size:.3}, vertex error {error:.4e} ({:.3}%), baseline {baseline:.4e}, \
         k {:.4}, folds {}, baseline folds {}",
        100.0 * error / size,
        r.measures.k,
        r.measures.folds,
        r.baseline_folds
    );
    assert!(r.landmark_error_max < 1e-9, "{}", r.landmark_error_max);
    assert_eq!(r.measures.folds, 0);
    assert!(error < 0.01 * size);
    assert!(
        error < baseline,
        "Koebe {error} against the spline's {baseline}"
    );
    // Every source vertex lands in a face of the target's own (none in a filled hole).
    assert!(reg
        .correspondence
        .iter()
        .all(|at| (at.face as usize) < target.face_count()));
}
