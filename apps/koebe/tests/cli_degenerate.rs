//! End-to-end: a disk with zero-area faces (two vertices at one point) maps with every disk method,
//! its report certifying a bijective map and giving the amount of mollification.

mod common;

use common::{fail, read_json, scratch, succeed, write_obj};

#[test]
fn a_disk_with_coincident_vertices_maps_bijectively_and_reports_the_mollification() {
    let dir = scratch("degenerate-disk");
    let n = 12;
    let (mut points, triangles) = koebe_testdata::unit_square_grid(n);
    // Two interior vertices moved onto their right neighbours: four zero-area faces.
    for (i, j) in [(3, 4), (8, 7)] {
        points[j * (n + 1) + i] = points[j * (n + 1) + i + 1];
    }
    // The grid's faces are counter-clockwise; written as they are (the zero-area ones have no
    // orientation of their own).
    let mut text = String::new();
    for p in &points {
        text.push_str(&format!("v {} {} 0\n", p[0], p[1]));
    }
    for t in &triangles {
        text.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    let mesh = dir.join("collapsed.obj");
    std::fs::write(&mesh, text).unwrap();
    for method in ["tutte", "harmonic", "lscm", "scp", "bff"] {
        let out = dir.join(format!("{method}.obj"));
        let report = dir.join(format!("{method}.json"));
        succeed(&[
            "disk",
            mesh.to_str().unwrap(),
            "--method",
            method,
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ]);
        let r = read_json(&report);
        assert_eq!(r["bijective"], true, "{method}: {r}");
        assert_eq!(r["flipped_faces"], 0, "{method}: {r}");
        assert_eq!(r["zero_area_faces"], 4, "{method}: {r}");
        assert_eq!(r["mollified_faces"], 4, "{method}: {r}");
        let delta = r["mollification"].as_f64().unwrap();
        // About 1e-5 of the mean edge length 1 / 12.
        assert!(delta > 0.0 && delta < 2e-5 / n as f64, "{method}: {r}");
        assert!(
            r["qc_distortion"]["max"].as_f64().unwrap().is_finite(),
            "{r}"
        );
    }
}

#[test]
fn a_disk_without_area_is_refused_naming_the_face_and_the_repair() {
    // Three corners at one point, and three corners on a line: no map is written, no NaN
    // distortion reported.
    let dir = scratch("degenerate-no-area");
    let point = [[0.25, 0.5, 1.0]; 3];
    let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 2.0, 0.0]];
    for (name, positions) in [("point", point), ("line", line)] {
        let mesh = dir.join(format!("{name}.obj"));
        write_obj(&mesh, &positions, &[[0, 1, 2]]);
        for method in ["tutte", "harmonic", "lscm", "scp", "bff"] {
            let out = dir.join(format!("{name}-{method}.obj"));
            let (input, output) = (mesh.to_str().unwrap(), out.to_str().unwrap());
            let message = fail(&["disk", input, "--method", method, "-o", output]);
            assert!(
                message.contains("face 0 has zero area (`koebe repair`"),
                "{name} {method}: {message}"
            );
            assert!(!out.exists(), "{name} {method}");
        }
    }
}
