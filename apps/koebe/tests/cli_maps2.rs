//! End-to-end tests of the circle domain, slit and hyperbolic commands: the report keys and
//! numbers with known answers (a planar circle domain keeps round holes, a genus-2 surface has
//! hyperbolic area 4 pi), and the wrong-topology errors.

mod common;

use common::{assert_keys, fail_with, path_str, run_map, scratch, write_planar_obj, MapRun};

use koebe_testdata::bundled;
use std::path::{Path, PathBuf};

/// The unit disk minus two round holes, written as OBJ into `dir`.
fn disk_with_two_holes(dir: &Path) -> PathBuf {
    let (points, triangles) =
        koebe_testdata::planar_disk_with_holes(0.08, &[([-0.4, 0.1], 0.2), ([0.35, -0.2], 0.15)]);
    let path = dir.join("holes.obj");
    write_planar_obj(&path, &points, &triangles);
    path
}

fn assert_distortion_keys(report: &serde_json::Value) {
    let keys = [
        "flipped_faces",
        "qc_distortion",
        "beltrami_abs",
        "angle_error_deg",
        "log_area_ratio",
        "bijective",
        "degenerate_faces",
        "boundary_intersections",
        "wound_vertices",
    ];
    assert_keys(report, &keys);
    assert_eq!(report["flipped_faces"], 0, "{report}");
}

/// `koebe COMMAND MESH ARGS -o DIR/map.obj` fails naming each of `needles`.
fn refuses(dir: &Path, command: &str, mesh: &str, args: &[&str], needles: &[&str]) {
    let out = dir.join("map.obj");
    fail_with(
        &[&[command, mesh], args, &["-o", path_str(&out)]].concat(),
        needles,
    );
}

#[test]
fn circle_domain_of_a_disk_with_two_holes() {
    let dir = scratch("circle-domain");
    let mesh = disk_with_two_holes(&dir);
    let MapRun { out, png, report } =
        run_map(&dir, "map", &["circle-domain", path_str(&mesh)], true);
    assert!(out.exists() && png.exists());
    assert_distortion_keys(&report);
    let circles = report["circles"].as_array().unwrap();
    assert_eq!(circles.len(), 3, "{report}");
    // The outer loop goes to the unit circle, the first hole is made concentric.
    assert!((circles[0]["radius"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    let centre = circles[1]["center"].as_array().unwrap();
    assert!(
        centre.iter().all(|x| x.as_f64().unwrap().abs() < 1e-6),
        "{report}"
    );
    for c in circles {
        let r = c["radius"].as_f64().unwrap();
        assert!(r > 0.0 && r <= 1.0 + 1e-9, "{report}");
    }
    let iterations = report["iterations"].as_u64().unwrap() as usize;
    assert!(iterations >= 1);
    assert_eq!(
        report["circularity_error_per_step"]
            .as_array()
            .unwrap()
            .len(),
        iterations
    );
    assert!(
        report["max_circularity_error"].as_f64().unwrap() < 1e-6,
        "{report}"
    );
}

#[test]
fn circle_domain_refuses_a_disk() {
    let dir = scratch("circle-domain-disk");
    let cat = bundled("meshes/gc_cat_head.obj");
    refuses(
        &dir,
        "circle-domain",
        path_str(&cat),
        &[],
        &["boundary loops"],
    );
}

#[test]
fn slit_maps_of_a_disk_with_two_holes_agree() {
    let dir = scratch("slit");
    let mesh = disk_with_two_holes(&dir);
    let slit = |kind: &str, png: bool| {
        run_map(&dir, kind, &["slit", path_str(&mesh), "--kind", kind], png)
    };
    let (circular, parallel) = (slit("circular", false), slit("parallel", true));
    let (circ, par, par_png) = (&circular.out, &parallel.out, &parallel.png);
    assert!(circ.exists() && par.exists() && par_png.exists());
    let (c, p) = (circular.report, parallel.report);
    assert_distortion_keys(&c);
    assert_distortion_keys(&p);
    let r = c["inner_radius"].as_f64().unwrap();
    assert!(r > 0.0 && r < 1.0, "{c}");
    // One hole is the inner circle, the other a slit, in both maps.
    let cs = c["slits"].as_array().unwrap();
    let ps = p["slits"].as_array().unwrap();
    assert_eq!((cs.len(), ps.len()), (1, 1));
    let slit_radius = cs[0]["radius"].as_f64().unwrap();
    assert!(r < slit_radius && slit_radius < 1.0, "{c}");
    // The parallel map is the logarithm of the circular one.
    let width = p["width"].as_f64().unwrap();
    assert!((width - (1.0 / r).ln()).abs() < 1e-9 * width, "{p}");
    assert!(
        (p["height"].as_f64().unwrap() - std::f64::consts::TAU).abs() < 1e-8,
        "{p}"
    );
    let abscissa = ps[0]["abscissa"].as_f64().unwrap();
    assert!((abscissa - slit_radius.ln()).abs() < 1e-9, "{p} {c}");
}

#[test]
fn slit_refuses_a_disk() {
    let dir = scratch("slit-disk");
    let cat = bundled("meshes/gc_cat_head.obj");
    let args = ["--kind", "parallel"];
    refuses(&dir, "slit", path_str(&cat), &args, &["boundary loops"]);
}

#[test]
fn hyperbolic_uniformization_of_the_double_torus() {
    let dir = scratch("hyperbolic");
    let eight = bundled("meshes/cfwen_eight.off");
    let MapRun { out, png, report } =
        run_map(&dir, "eight", &["hyperbolic", path_str(&eight)], true);
    assert!(out.exists() && png.exists());
    assert_distortion_keys(&report);
    assert_eq!(report["genus"], 2, "{report}");
    // Gauss-Bonnet: area 4 pi (g - 1) for curvature -1.
    let area = report["hyperbolic_area"].as_f64().unwrap();
    let expected = 4.0 * std::f64::consts::PI;
    assert!((area - expected).abs() < 1e-7 * expected, "{report}");
    assert!(
        report["relation_error"].as_f64().unwrap() < 1e-8,
        "{report}"
    );
    assert!(
        report["curvature_residual"].as_f64().unwrap() < 1e-9,
        "{report}"
    );
    assert!(report["iterations"].as_u64().unwrap() >= 1);
    assert!(report["flips"].as_u64().is_some());
    // Four generators, each an SU(1, 1) matrix [[a, b], [conj b, conj a]], |a|^2 - |b|^2 = 1.
    let generators = report["generators"].as_array().unwrap();
    assert_eq!(generators.len(), 4, "{report}");
    for g in generators {
        let entry = |i: usize, j: usize| -> [f64; 2] {
            let e = &g[i][j];
            [e[0].as_f64().unwrap(), e[1].as_f64().unwrap()]
        };
        let (a, b, c, d) = (entry(0, 0), entry(0, 1), entry(1, 0), entry(1, 1));
        assert!(
            (c[0] - b[0]).abs() < 1e-12 && (c[1] + b[1]).abs() < 1e-12,
            "{g}"
        );
        assert!(
            (d[0] - a[0]).abs() < 1e-12 && (d[1] + a[1]).abs() < 1e-12,
            "{g}"
        );
        let det = a[0] * a[0] + a[1] * a[1] - b[0] * b[0] - b[1] * b[1];
        assert!((det - 1.0).abs() < 1e-9, "{g}");
    }
    // The map output holds the cut mesh with its positions inside the unit disk.
    let text = std::fs::read_to_string(&out).unwrap();
    let mut uv_count = 0;
    for line in text.lines().filter(|l| l.starts_with("vt ")) {
        let v: Vec<f64> = line[3..]
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(v[0] * v[0] + v[1] * v[1] < 1.0, "{line}");
        uv_count += 1;
    }
    assert_eq!(
        uv_count,
        report["output_vertices"].as_u64().unwrap() as usize
    );
}

#[test]
fn hyperbolic_refuses_a_torus() {
    let dir = scratch("hyperbolic-torus");
    let torus = bundled("meshes/odedstein_torus.obj");
    let needles = ["genus at least 2", "genus 1"];
    refuses(&dir, "hyperbolic", path_str(&torus), &[], &needles);
}
