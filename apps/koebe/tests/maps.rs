//! End-to-end tests of the annulus, rectangle and torus commands: known moduli of planar domains
//! (an annulus between two circles, a 2 x 1 rectangle), the report keys, the images lying in the
//! domain they should, and the wrong-topology errors.

mod common;

use common::{
    assert_keys, assert_summaries, fail_with, koebe, run_map, scratch, texture_coordinates,
    write_planar_obj, MapRun,
};

use koebe_testdata::bundled;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

fn assert_distortion_keys(r: &serde_json::Value) {
    assert_keys(
        r,
        &[
            "vertices",
            "faces",
            "seconds",
            "flipped_faces",
            "input",
            "map",
        ],
    );
    let summaries = [
        "qc_distortion",
        "angle_error_deg",
        "log_area_ratio",
        "beltrami_abs",
    ];
    assert_summaries(r, &summaries);
}

fn planar_annulus_file(dir: &Path, inner: f64) -> PathBuf {
    let radii: Vec<f64> = (0..=16)
        .map(|k| inner * (1.0 / inner).powf(k as f64 / 16.0))
        .collect();
    let (points, triangles) = koebe_testdata::planar_annulus(96, &radii);
    let path = dir.join("annulus.obj");
    write_planar_obj(&path, &points, &triangles);
    path
}

#[test]
fn annulus_between_two_circles_has_the_analytic_modulus() {
    let dir = scratch("annulus");
    let input = planar_annulus_file(&dir, 0.4);
    let MapRun {
        out,
        png,
        report: r,
    } = run_map(&dir, "annulus", &["annulus", input.to_str().unwrap()], true);
    assert_distortion_keys(&r);
    let exact = (1.0f64 / 0.4).ln() / TAU;
    let modulus = r["modulus"].as_f64().unwrap();
    let inner = r["inner_radius"].as_f64().unwrap();
    println!("modulus {modulus:.8} (exact {exact:.8}), inner radius {inner:.8}");
    assert!(
        (modulus - exact).abs() < 2e-3 * exact,
        "{modulus} vs {exact}"
    );
    assert!((inner - (-TAU * modulus).exp()).abs() < 1e-12);
    assert_eq!(r["flipped_faces"], 0);
    // The image of a round annulus is the round annulus, scaled: |z| between r and 1.
    let uv = texture_coordinates(&out);
    assert_eq!(uv.len(), 96 * 17);
    for p in &uv {
        let m = p[0].hypot(p[1]);
        assert!(m >= inner - 1e-9 && m <= 1.0 + 1e-9, "{m}");
    }
    assert!(r["qc_distortion"]["mean"].as_f64().unwrap() < 1.01);
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn tube_rectangle_is_the_annulus_unrolled() {
    let dir = scratch("tube");
    let input = planar_annulus_file(&dir, 0.4);
    let run = run_map(
        &dir,
        "rect",
        &["rectangle", input.to_str().unwrap(), "--tube"],
        false,
    );
    let (out, r) = (run.out, run.report);
    assert_distortion_keys(&r);
    let module = r["module"].as_f64().unwrap();
    let modulus = r["annulus_modulus"].as_f64().unwrap();
    let exact = TAU / (1.0f64 / 0.4).ln();
    println!("module {module:.8} (exact {exact:.8})");
    assert!((module - exact).abs() < 2e-3 * exact, "{module} vs {exact}");
    assert!((module * modulus - 1.0).abs() < 1e-12);
    // The re-cut tube lies in the closed rectangle [0, 1] x [0, module] and covers it.
    let uv = texture_coordinates(&out);
    assert_eq!(uv.len() as u64, r["output_vertices"].as_u64().unwrap());
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &uv {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    println!("image [{:?}, {:?}]", lo, hi);
    for (value, want) in [(lo[0], 0.0), (lo[1], 0.0), (hi[0], 1.0), (hi[1], module)] {
        assert!((value - want).abs() < 1e-9, "{value} vs {want}");
    }
}

#[test]
fn two_by_one_rectangle_has_module_one_half() {
    let dir = scratch("rectangle");
    let (points, triangles) = koebe_testdata::unit_square_grid(12);
    let points: Vec<[f64; 2]> = points.iter().map(|p| [2.0 * p[0], p[1]]).collect();
    let input = dir.join("rect.obj");
    write_planar_obj(&input, &points, &triangles);
    // Corners (0, 0), (2, 0), (2, 1), (0, 1): counter-clockwise, the bottom side has length 2.
    let corner = |i: usize, j: usize| (j * 13 + i).to_string();
    let corners = [corner(0, 0), corner(12, 0), corner(12, 12), corner(0, 12)].join(",");
    let run = run_map(
        &dir,
        "rect",
        &["rectangle", input.to_str().unwrap(), "--corners", &corners],
        true,
    );
    let (out, r) = (run.out, run.report);
    assert_distortion_keys(&r);
    let module = r["module"].as_f64().unwrap();
    assert!((module - 0.5).abs() < 1e-9, "{module}");
    assert_eq!(r["flipped_faces"], 0);
    assert!(r["qc_distortion"]["max"].as_f64().unwrap() < 1.0 + 1e-9);
    // The map is the similarity (x, y) -> (x, y) / 2.
    let uv = texture_coordinates(&out);
    for (p, q) in points.iter().zip(&uv) {
        assert!((q[0] - p[0] / 2.0).abs() < 1e-9 && (q[1] - p[1] / 2.0).abs() < 1e-9);
    }
    // Automatic corners at quarter points of the boundary of the unit square (a square: module 1).
    let (square, triangles) = koebe_testdata::unit_square_grid(8);
    let input = dir.join("square.obj");
    write_planar_obj(&input, &square, &triangles);
    let args = ["rectangle", input.to_str().unwrap(), "--corners", "auto"];
    let r = run_map(&dir, "square", &args, false).report;
    let module = r["module"].as_f64().unwrap();
    assert!((module - 1.0).abs() < 1e-9, "{module}");
}

#[test]
fn torus_report_and_parallelogram_output() {
    let dir = scratch("torus");
    let torus = bundled("meshes/odedstein_torus.obj");
    let args = [
        "torus",
        torus.to_str().unwrap(),
        "--domain",
        "parallelogram",
    ];
    let run = run_map(&dir, "flat", &args, true);
    let (out, r) = (run.out, run.report);
    assert_distortion_keys(&r);
    let tau = [r["tau"][0].as_f64().unwrap(), r["tau"][1].as_f64().unwrap()];
    assert!(tau[1] > 0.0 && tau[0].abs() <= 0.5 + 1e-9 && tau[0].hypot(tau[1]) >= 1.0 - 1e-9);
    assert_eq!(r["flipped_faces"], 0);
    assert_eq!(r["domain"], "parallelogram");
    // Every texture coordinate s + t tau has s, t in [0, 1], and the corners are reached.
    let uv = texture_coordinates(&out);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &uv {
        let t = p[1] / tau[1];
        let s = p[0] - t * tau[0];
        for (k, x) in [s, t].into_iter().enumerate() {
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    println!("tau {tau:?}: lattice coordinates in [{lo:?}, {hi:?}]");
    for k in 0..2 {
        assert!(
            lo[k].abs() < 1e-9 && (hi[k] - 1.0).abs() < 1e-9,
            "{lo:?} {hi:?}"
        );
    }
    // The cut domain keeps the input's vertices first: at least as many vertices as the input.
    let r = run_map(&dir, "cut", &["torus", torus.to_str().unwrap()], false).report;
    assert_eq!(r["domain"], "cut");
    assert!(r["output_vertices"].as_u64().unwrap() > r["vertices"].as_u64().unwrap());
    let again = [r["tau"][0].as_f64().unwrap(), r["tau"][1].as_f64().unwrap()];
    assert_eq!(again, tau);
}

#[test]
fn wrong_topology_says_what_the_map_needs() {
    let dir = scratch("topology");
    let disk = bundled("meshes/gc_cat_head.obj");
    let torus = bundled("meshes/odedstein_torus.obj");
    let (d, t) = (disk.to_str().unwrap(), torus.to_str().unwrap());
    let out = dir.join("x.obj");
    let o = out.to_str().unwrap();
    let needs: [(&[&str], &[&str]); 6] = [
        (
            &["annulus", d],
            &["annulus map needs", "2 boundary loops", "genus 0"],
        ),
        (&["torus", d], &["torus map needs", "genus 1"]),
        (
            &["rectangle", t, "--corners", "0,1,2,3"],
            &["quadrilateral map needs"],
        ),
        (&["rectangle", d, "--tube"], &["annulus map needs"]),
        (
            &["rectangle", d, "--corners", "0,1,2"],
            &["four vertex indices"],
        ),
        (&["rectangle", d, "--corners", "0,1,2,3"], &["boundary"]),
    ];
    for (args, needles) in needs {
        fail_with(&[args, &["-o", o]].concat(), needles);
    }
    assert!(!out.exists());
    // Usage errors: neither corners nor tube, or both.
    for args in [
        vec!["rectangle", d],
        vec!["rectangle", d, "--tube", "--corners", "auto"],
    ] {
        let usage = koebe(&[&args[..], &["-o", o]].concat());
        assert_eq!(usage.status.code(), Some(2), "{args:?}");
    }
    // Never the input.
    fail_with(&["torus", t, "-o", t], &["input"]);
}

/// The bundled maze's rectangle maps need scales some fifty orders of magnitude apart: they are
/// refused in words that say so and name the maps that hold the maze, and the one named first
/// does map it bijectively.
#[test]
fn the_maze_rectangles_are_refused_as_beyond_double_precision() {
    let dir = scratch("maze");
    let maze = bundled("meshes/bff_maze.obj.gz");
    let maze = maze.to_str().unwrap();
    let out = dir.join("maze.obj");
    let out = out.to_str().unwrap();
    for args in [
        vec!["rectangle", maze, "--corners", "auto"],
        vec!["disk", maze, "--method", "bff", "--boundary", "rectangle"],
    ] {
        let needles = [
            "cannot be held in double precision",
            "orders of magnitude",
            "`koebe disk --method bff`",
        ];
        fail_with(&[&args[..], &["-o", out]].concat(), &needles);
        assert!(!Path::new(out).exists());
    }
    let args = ["disk", maze, "--method", "bff"];
    let r = run_map(&dir, "free", &args, false).report;
    assert_eq!(r["bijective"], true, "{r}");
}
