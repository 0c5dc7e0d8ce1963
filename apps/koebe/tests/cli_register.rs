//! End-to-end tests of `koebe register`, `koebe beltrami` and `koebe qc`: a face registered onto a
//! deformed copy of itself (the identity is the truth), the correspondence in CSV and as a mesh,
//! overlay resampling, the Beltrami coefficient of known maps and the map recovered from it, and
//! the errors for bad landmark files naming the file and line.

mod common;

use common::{assert_keys, fail, path_str, read_json, scratch, succeed, write_planar_obj};

use koebe_mesh::io::{read_mesh, write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use std::path::{Path, PathBuf};

/// The bundled face with its lower part pulled down and the mouth's sides lifted: a smooth
/// displacement of a few percent of its height (the face looks along z, y up).
fn deformed_face(dir: &Path) -> (PathBuf, PathBuf, TriMesh) {
    let source_path = koebe_testdata::bundled("face/cfwen_face.off");
    let source = read_mesh(&source_path).unwrap().mesh;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in source.positions() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let h = hi[1] - lo[1];
    let mouth = lo[1] + 0.3 * h;
    let moved: Vec<[f64; 3]> = source
        .positions()
        .iter()
        .map(|p| {
            let below = ((mouth + 0.15 * h - p[1]) / (0.4 * h)).clamp(0.0, 1.0);
            let jaw = -0.05 * h * below * below * (3.0 - 2.0 * below);
            let near = (-((p[1] - mouth) / (0.12 * h)).powi(2)).exp();
            [p[0], p[1] + jaw, p[2] - 0.02 * h * near]
        })
        .collect();
    let target = source.with_positions(moved).unwrap();
    let target_path = dir.join("deformed.obj");
    write_mesh(&target_path, &target, &WriteOptions::default()).unwrap();
    (source_path, target_path, target)
}

/// Landmark vertex ids inside the bundled face (away from its boundary), one per line.
const FACE_LANDMARKS: [u32; 8] = [100, 250, 400, 520, 640, 760, 880, 1000];

fn write_lines(path: &Path, lines: &[String]) {
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

fn landmark_file(dir: &Path, name: &str, ids: &[u32]) -> PathBuf {
    let path = dir.join(name);
    write_lines(&path, &ids.iter().map(u32::to_string).collect::<Vec<_>>());
    path
}

fn distance(p: [f64; 3], q: [f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

#[test]
fn face_registered_onto_its_deformed_copy() {
    let dir = scratch("register-face");
    let (source, target_path, target) = deformed_face(&dir);
    // The source's file numbers its landmarks, the target's lists them in another order:
    // they are matched by number.
    let src = dir.join("src.txt");
    write_lines(
        &src,
        &FACE_LANDMARKS
            .iter()
            .enumerate()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>(),
    );
    let tgt = dir.join("tgt.txt");
    write_lines(
        &tgt,
        &FACE_LANDMARKS
            .iter()
            .enumerate()
            .rev()
            .map(|(k, v)| format!("{k} {v}  # reversed"))
            .collect::<Vec<_>>(),
    );
    let overlay = dir.join("x.txt");
    let x: Vec<String> = target
        .positions()
        .iter()
        .map(|p| p[0].to_string())
        .collect();
    write_lines(&overlay, &x);
    let (csv, obj, resampled, png, report) = (
        dir.join("corr.csv"),
        dir.join("corr.obj"),
        dir.join("x_on_source.txt"),
        dir.join("reg.png"),
        dir.join("reg.json"),
    );
    let landmarks = format!("{}:{}", path_str(&src), path_str(&tgt));
    let resample = format!("{}:{}", path_str(&overlay), path_str(&resampled));
    let common = [
        "register",
        path_str(&source),
        path_str(&target_path),
        "--landmarks",
        &landmarks,
        "--identity-truth",
    ];
    let mut args = common.to_vec();
    args.extend(["-o", path_str(&csv), "--resample", &resample]);
    args.extend(["--png", path_str(&png), "--report", path_str(&report)]);
    succeed(&args);

    let r = read_json(&report);
    let keys = [
        "folds",
        "mu_mean",
        "mu_max",
        "k",
        "teichmuller_distance",
        "landmark_error_max",
        "landmark_error_mean",
        "baseline_error_mean",
        "iterations",
        "seconds",
    ];
    assert_keys(&r, &keys);
    assert_eq!(r["folds"], 0, "{r}");
    assert_eq!(r["homeomorphism"], true, "{r}");
    assert_eq!(r["landmarks"], FACE_LANDMARKS.len(), "{r}");
    assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9, "{r}");
    let error = r["vertex_error_mean"].as_f64().unwrap();
    let baseline = r["baseline_error_mean"].as_f64().unwrap();
    assert!(error < baseline, "{r}");
    let k = r["k"].as_f64().unwrap();
    let d = r["teichmuller_distance"].as_f64().unwrap();
    assert!(
        (d - 0.5 * ((1.0 + k) / (1.0 - k)).ln()).abs() < 1e-12,
        "{r}"
    );

    // The CSV: one row per source vertex, the point inside its target face.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("source_vertex,target_face,b0,b1,b2,x,y,z")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), target.vertex_count());
    for (v, row) in rows.iter().enumerate() {
        assert_eq!(row[0], v as f64);
        let face = target.triangles()[row[1] as usize];
        let b = [row[2], row[3], row[4]];
        assert!(b.iter().all(|&w| w > -1e-9) && (b.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        let mut p = [0.0; 3];
        for (w, c) in b.iter().zip(face) {
            let q = target.position(c as usize);
            for k in 0..3 {
                p[k] += w * q[k];
            }
        }
        assert!(distance(p, [row[5], row[6], row[7]]) < 1e-9, "row {v}");
    }
    for &l in &FACE_LANDMARKS {
        let row = &rows[l as usize];
        assert!(distance([row[5], row[6], row[7]], target.position(l as usize)) < 1e-9);
    }
    // The resampled x coordinate of the target is the x of each mapped point.
    let values: Vec<f64> = std::fs::read_to_string(&resampled)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(values.len(), rows.len());
    for (value, row) in values.iter().zip(&rows) {
        assert!((value - row[5]).abs() < 1e-9);
    }
    let picture = std::fs::read(&png).unwrap();
    assert_eq!(&picture[1..4], b"PNG");

    // As a mesh: the source's faces with the mapped positions.
    let mut args = common.to_vec();
    args.extend(["-o", path_str(&obj)]);
    succeed(&args);
    let moved = read_mesh(&obj).unwrap().mesh;
    let source_mesh = read_mesh(&source).unwrap().mesh;
    assert_eq!(moved.triangles(), source_mesh.triangles());
    for (p, row) in moved.positions().iter().zip(&rows) {
        assert!(distance(*p, [row[5], row[6], row[7]]) < 1e-5);
    }
}

#[test]
fn bad_landmark_files_are_refused_naming_file_and_line() {
    let dir = scratch("register-bad");
    let (source, target, _) = deformed_face(&dir);
    let good = landmark_file(&dir, "good.txt", &FACE_LANDMARKS);
    let out = dir.join("corr.csv");
    let run = |src: &Path, tgt: &Path| {
        let landmarks = format!("{}:{}", path_str(src), path_str(tgt));
        fail(&[
            "register",
            path_str(&source),
            path_str(&target),
            "--landmarks",
            &landmarks,
            "-o",
            path_str(&out),
        ])
    };
    let outside = dir.join("outside.txt");
    write_lines(
        &outside,
        &["# ids".into(), "100".into(), "250".into(), "99999".into()],
    );
    let err = run(&outside, &good);
    assert!(
        err.contains(&format!("{}:4", outside.display())) && err.contains("out of range"),
        "{err}"
    );
    let twice = landmark_file(&dir, "twice.txt", &[100, 250, 400, 250]);
    let err = run(&good, &twice);
    assert!(
        err.contains(&format!("{}:4", twice.display())) && err.contains("line 2"),
        "{err}"
    );
    let short = landmark_file(&dir, "short.txt", &FACE_LANDMARKS[..5]);
    let err = run(&good, &short);
    assert!(
        err.contains(path_str(&good))
            && err.contains(path_str(&short))
            && err.contains("same size"),
        "{err}"
    );
    let word = dir.join("word.txt");
    write_lines(&word, &["100".into(), "nose".into()]);
    let err = run(&word, &good);
    assert!(err.contains(&format!("{}:2", word.display())), "{err}");
    // Vertex 0 of the bundled face is on its boundary, which the disk keeps fixed.
    let mut ids = FACE_LANDMARKS.to_vec();
    ids[2] = 0;
    let rim = landmark_file(&dir, "rim.txt", &ids);
    let err = run(&rim, &good);
    assert!(
        err.contains(&format!("{}:3", rim.display())) && err.contains("boundary"),
        "{err}"
    );
    assert!(!out.exists());
}

/// The unit disk, its vertices on the rim exactly on the circle.
fn disk(dir: &Path) -> (PathBuf, Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let (points, triangles) = koebe_testdata::planar_disk_with_holes(0.08, &[]);
    let path = dir.join("disk.obj");
    write_planar_obj(&path, &points, &triangles);
    (path, points, triangles)
}

fn write_map(path: &Path, uv: &[[f64; 2]]) {
    let mut text = String::from("vertex,u,v\n");
    for (i, p) in uv.iter().enumerate() {
        text.push_str(&format!("{i},{:.17e},{:.17e}\n", p[0], p[1]));
    }
    std::fs::write(path, text).unwrap();
}

fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect()
}

/// `koebe beltrami MESH MAP -o MU`.
fn beltrami(mesh: &Path, map: &Path, mu: &Path) {
    succeed(&[
        "beltrami",
        path_str(mesh),
        path_str(map),
        "-o",
        path_str(mu),
    ]);
}

#[test]
fn beltrami_of_an_affine_map_is_its_constant() {
    let dir = scratch("beltrami-affine");
    let (mesh, points, triangles) = disk(&dir);
    // f(z) = z + a conj(z), a = 0.3 - 0.2i.
    let (ar, ai) = (0.3, -0.2);
    let uv: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [p[0] + ar * p[0] + ai * p[1], p[1] + ai * p[0] - ar * p[1]])
        .collect();
    let map = dir.join("affine.csv");
    write_map(&map, &uv);
    let mu = dir.join("mu.csv");
    beltrami(&mesh, &map, &mu);
    let rows = read_csv(&mu);
    assert_eq!(rows.len(), triangles.len());
    let k: f64 = (ar * ar + ai * ai).sqrt();
    for (f, row) in rows.iter().enumerate() {
        assert_eq!(row[0], f as f64);
        assert!(
            (row[1] - ar).abs() < 1e-12 && (row[2] - ai).abs() < 1e-12,
            "{row:?}"
        );
        assert!((row[3] - k).abs() < 1e-12);
        assert!((row[4] - (1.0 + k) / (1.0 - k)).abs() < 1e-10);
    }
}

#[test]
fn qc_recovers_a_map_from_its_own_beltrami_coefficient() {
    let dir = scratch("qc-roundtrip");
    let (mesh, points, _) = disk(&dir);
    // f(z) = z + 0.2 (1 - |z|^2): the identity on the unit circle, |mu| <= 0.25 inside.
    let uv: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [p[0] + 0.2 * (1.0 - p[0] * p[0] - p[1] * p[1]), p[1]])
        .collect();
    let map = dir.join("bump.csv");
    write_map(&map, &uv);
    let (mu, out) = (dir.join("mu.csv"), dir.join("recovered.csv"));
    beltrami(&mesh, &map, &mu);
    let text = succeed(&[
        "qc",
        path_str(&mesh),
        "--mu",
        path_str(&mu),
        "-o",
        path_str(&out),
    ]);
    assert!(text.contains("folds 0"), "{text}");
    let rows = read_csv(&out);
    assert_eq!(rows.len(), uv.len());
    for (row, p) in rows.iter().zip(&uv) {
        assert!(
            (row[1] - p[0]).abs() < 1e-9 && (row[2] - p[1]).abs() < 1e-9,
            "{row:?} against {p:?}"
        );
    }
    // A coefficient file of the wrong length names the file.
    let short = dir.join("short.csv");
    std::fs::write(&short, "face,mu_re,mu_im\n0,0.1,0\n").unwrap();
    let err = fail(&[
        "qc",
        path_str(&mesh),
        "--mu",
        path_str(&short),
        "-o",
        path_str(&out),
    ]);
    assert!(err.contains(path_str(&short)), "{err}");
    // |mu| >= 1 is refused.
    let mut text = String::from("face,mu_re,mu_im\n");
    for f in 0..read_csv(&mu).len() {
        text.push_str(&format!("{f},{},0\n", if f == 3 { 1.5 } else { 0.0 }));
    }
    let big = dir.join("big.csv");
    std::fs::write(&big, text).unwrap();
    let err = fail(&[
        "qc",
        path_str(&mesh),
        "--mu",
        path_str(&big),
        "-o",
        path_str(&out),
    ]);
    assert!(err.contains("face 3"), "{err}");
}

fn write_obj(path: &Path, positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) {
    let mesh = TriMesh::new(positions, triangles).unwrap();
    write_mesh(path, &mesh, &WriteOptions::default()).unwrap();
}

/// `koebe register SOURCE TARGET --domain sphere --landmarks LANDMARKS -o CSV`, to extend.
fn sphere_register<'a>(
    source: &'a Path,
    target: &'a Path,
    landmarks: &'a str,
    csv: &'a Path,
) -> Vec<&'a str> {
    vec![
        "register",
        path_str(source),
        path_str(target),
        "--domain",
        "sphere",
        "--landmarks",
        landmarks,
        "-o",
        path_str(csv),
    ]
}

#[test]
fn sphere_registration_of_a_sphere_onto_an_ellipsoid() {
    let dir = scratch("register-sphere");
    let (source, target) = (dir.join("sphere.obj"), dir.join("ellipsoid.obj"));
    let (p, t) = koebe_testdata::icosphere(3);
    let count = p.len();
    write_obj(&source, p, t);
    let (p, t) = koebe_testdata::ellipsoid_icosphere(3, [1.0, 1.5, 2.5]);
    write_obj(&target, p, t);
    let points = landmark_file(&dir, "points.txt", &[0, 1, 2, 5]);
    let curves = dir.join("curves.txt");
    write_lines(&curves, &["# one curve".into(), "20 21 22".into()]);
    let (csv, report) = (dir.join("corr.csv"), dir.join("reg.json"));
    let landmarks = format!("{}:{}", path_str(&points), path_str(&points));
    let curve_pair = format!("{}:{}", path_str(&curves), path_str(&curves));
    let base = sphere_register(&source, &target, &landmarks, &csv);
    let mut args = base.clone();
    args.extend(["--curves", &curve_pair, "--identity-truth"]);
    args.extend(["--report", path_str(&report)]);
    succeed(&args);
    let r = read_json(&report);
    assert_eq!(r["folds"], 0, "{r}");
    assert_eq!(r["domain"], "sphere", "{r}");
    assert_eq!(r["constrained"], 7, "{r}");
    assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9, "{r}");
    assert_eq!(read_csv(&csv).len(), count);
    // A curve line with a vertex outside the mesh is named by file and line.
    let bad = dir.join("bad.txt");
    let err = fails_with_pair(&base, "--curves", &bad, &["20 21", "3 999999"], &curves);
    assert!(
        err.contains(&format!("{}:2", bad.display())) && err.contains("out of range"),
        "{err}"
    );
}

#[test]
fn sphere_registration_matches_a_feature_between_beltrami_projections() {
    let dir = scratch("register-feature");
    let (source, target) = (dir.join("sphere.obj"), dir.join("ellipsoid.obj"));
    let (p, t) = koebe_testdata::icosphere(4);
    // A smooth feature of the sphere's points, carried by the same vertex on both surfaces.
    let feature: Vec<String> = p
        .iter()
        .map(|x| format!("{}", (3.0 * x[0]).sin() + (2.0 * x[1]).cos() * x[2]))
        .collect();
    write_obj(&source, p, t);
    let (p, t) = koebe_testdata::ellipsoid_icosphere(4, [1.0, 1.3, 1.8]);
    write_obj(&target, p, t);
    let overlay = dir.join("feature.txt");
    write_lines(&overlay, &feature);
    let points = landmark_file(&dir, "points.txt", &[0, 1, 2, 5, 7]);
    let landmarks = format!("{}:{}", path_str(&points), path_str(&points));
    let features = format!("{}:{}", path_str(&overlay), path_str(&overlay));
    let (csv, plain, matched) = (
        dir.join("c.csv"),
        dir.join("plain.json"),
        dir.join("f.json"),
    );
    let mut base = sphere_register(&source, &target, &landmarks, &csv);
    base.push("--identity-truth");
    let mut args = base.clone();
    args.extend(["--report", path_str(&plain)]);
    succeed(&args);
    let mut args = base.clone();
    args.extend(["--feature", &features, "--report", path_str(&matched)]);
    succeed(&args);
    let (plain, r) = (read_json(&plain), read_json(&matched));
    assert_eq!(r["folds"], 0, "{r}");
    assert_eq!(r["features"], true, "{r}");
    assert!(r["landmark_error_max"].as_f64().unwrap() < 1e-9, "{r}");
    let (before, after) = (
        r["feature_error_before"].as_f64().unwrap(),
        r["feature_error_after"].as_f64().unwrap(),
    );
    assert!(after < 0.5 * before, "{before} -> {after}");
    let error = r["sphere_error_mean_degrees"].as_f64().unwrap();
    let without = plain["sphere_error_mean_degrees"].as_f64().unwrap();
    assert!(
        error < without,
        "{error} degrees against {without} without the feature"
    );
    // An overlay of the wrong length is refused, naming the file.
    let short = dir.join("short.txt");
    let err = fails_with_pair(&base, "--feature", &short, &["1.0", "2.0"], &overlay);
    assert!(
        err.contains("short.txt") && err.contains("one value per vertex"),
        "{err}"
    );
}

/// Writes `lines` to `first` and runs `base` with `flag FIRST:SECOND`, which must fail; returns
/// the error.
fn fails_with_pair(
    base: &[&str],
    flag: &str,
    first: &Path,
    lines: &[&str],
    second: &Path,
) -> String {
    write_lines(
        first,
        &lines.iter().map(|l| l.to_string()).collect::<Vec<_>>(),
    );
    let pair = format!("{}:{}", path_str(first), path_str(second));
    let mut args = base.to_vec();
    args.extend([flag, &pair]);
    fail(&args)
}
