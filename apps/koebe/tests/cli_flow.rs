//! End-to-end tests of the curvature flow commands `flatten` and `ricci`: the report keys, known
//! answers (a flat disk is laid out congruently, a torus of revolution has modulus
//! `i sqrt(R^2 - r^2) / r` after reduction, a genus-2 surface has hyperbolic area 4 pi, cones
//! reduce area distortion), and the refusals (Gauss-Bonnet, topology, unreadable files).

mod common;

use common::{
    assert_keys, assert_summaries, fail_with, obj_file, path_str, run_map, scratch,
    texture_coordinates, write_planar_obj, MapRun,
};

use koebe_testdata::bundled;
use serde_json::Value;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn bundled_str(relative: &str) -> String {
    bundled(relative).to_str().unwrap().to_string()
}

fn number(report: &Value, key: &str) -> f64 {
    report[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {report}"))
}

/// The keys every curvature flow report has (DESIGN section 5 and the flow's own).
fn assert_flow_keys(report: &Value) {
    let keys = [
        "method",
        "vertices",
        "faces",
        "seconds",
        "iterations",
        "curvature_residual",
        "flips",
        "cones",
        "flipped_faces",
        "qc_distortion",
        "angle_error_deg",
        "log_area_ratio",
    ];
    assert_keys(report, &keys);
    // Present, and `null` where the flow has no flat layout without cones to compare with.
    let without = "log_area_ratio_without_cones";
    assert!(
        report.get(without).is_some(),
        "report lacks {without}: {report}"
    );
    assert_summaries(
        report,
        &["qc_distortion", "angle_error_deg", "log_area_ratio"],
    );
}

/// `koebe ricci MESH --target TARGET ARGS` written into `dir` as `stem` (with its picture when
/// `png`): the report has the flow keys, names the target (`file` for a file of curvatures) and
/// meets its curvatures.
fn ricci(dir: &Path, stem: &str, mesh: &str, target: &str, args: &[&str], png: bool) -> MapRun {
    let all = [&["ricci", mesh, "--target", target], args].concat();
    let run = run_map(dir, stem, &all, png);
    let report = &run.report;
    assert_flow_keys(report);
    let named = ["flat", "sphere", "hyperbolic"].contains(&target);
    assert_eq!(report["target"], if named { target } else { "file" });
    assert!(number(report, "curvature_residual") < 1e-10, "{report}");
    run
}

/// The vertices of `mesh` farthest along +-x, +-y, +-z (six distinct vertices of a blob).
fn extreme_vertices(mesh: &Path) -> Vec<usize> {
    let loaded = koebe_mesh::io::read_mesh(mesh).unwrap();
    let p = loaded.mesh.positions();
    let mut picks = Vec::new();
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let v = (0..p.len())
                .max_by(|&a, &b| (sign * p[a][axis]).total_cmp(&(sign * p[b][axis])))
                .unwrap();
            picks.push(v);
        }
    }
    picks.dedup();
    picks
}

#[test]
fn flatten_disk_with_automatic_cones_reduces_area_distortion() {
    let dir = scratch("flatten-auto");
    let render = dir.join("hemi.surface.png");
    let mesh = bundled_str("meshes/bff_hemisphere.obj");
    // CETM (the discretely conformal metric) and the linear BFF flattening, the default.
    for (method, name) in [("cetm", "cetm-cones-auto"), ("auto", "bff-cones-auto")] {
        let MapRun { out, png, report } = run_map(
            &dir,
            "hemi",
            &[
                "flatten",
                &mesh,
                "--cones",
                "auto:4",
                "--method",
                method,
                "--render",
                path_str(&render),
            ],
            true,
        );
        assert!(png.exists() && render.exists());
        assert_flow_keys(&report);
        assert_eq!(report["method"], name);
        assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
        assert_eq!(report["flipped_faces"], 0, "{report}");
        assert_eq!(report["cones"].as_array().unwrap().len(), 4, "{report}");
        // The layout is seamless: the copies of a vertex of the final triangulation coincide.
        assert!(number(&report, "seam_gap") < 1e-9, "{report}");
        // Cones take up curvature the flat disk would spread as scale: less area distortion.
        let with = report["log_area_ratio"]["mean"].as_f64().unwrap();
        let without = report["log_area_ratio_without_cones"]["mean"]
            .as_f64()
            .unwrap();
        assert!(with < 0.6 * without, "{method}: {with} vs {without}");
        // One vt per vertex of the cut surface.
        let uv = texture_coordinates(&out);
        assert_eq!(uv.len() as u64, report["output_vertices"].as_u64().unwrap());
        assert!(uv.iter().all(|p| p[0].is_finite() && p[1].is_finite()));
    }
}

#[test]
fn flatten_of_a_flat_disk_is_congruent_to_it() {
    let dir = scratch("flatten-flat");
    let (points, triangles) = koebe_testdata::unit_square_grid(12);
    let mesh = dir.join("grid.obj");
    write_planar_obj(&mesh, &points, &triangles);
    let MapRun { out, report, .. } = run_map(&dir, "grid", &["flatten", path_str(&mesh)], false);
    assert_flow_keys(&report);
    assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
    assert_eq!(report["flipped_faces"], 0);
    // Flat already, boundary scale fixed to 0: the solution is u = 0, a rigid motion.
    assert!(report["qc_distortion"]["max"].as_f64().unwrap() < 1.0 + 1e-9);
    assert!(report["angle_error_deg"]["max"].as_f64().unwrap() < 1e-6);
    assert!(report["log_area_ratio"]["max"].as_f64().unwrap() < 1e-9);
    let uv = texture_coordinates(&out);
    for (i, j) in [(0usize, 1usize), (0, 13), (5, 100), (37, 168)] {
        let d_uv = (uv[i][0] - uv[j][0]).hypot(uv[i][1] - uv[j][1]);
        let d = (points[i][0] - points[j][0]).hypot(points[i][1] - points[j][1]);
        assert!((d_uv - d).abs() < 1e-9, "{i} {j}: {d_uv} vs {d}");
    }
}

#[test]
fn flatten_torus_of_revolution_finds_its_modulus() {
    let dir = scratch("flatten-torus");
    let (positions, triangles) = koebe_testdata::torus_of_revolution(48, 24, 2.0, 1.0);
    let mesh = obj_file(&dir, "torus.obj", &positions, &triangles);
    let MapRun { report, .. } = run_map(&dir, "torus", &["flatten", path_str(&mesh)], true);
    assert_flow_keys(&report);
    assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
    assert_eq!(report["flipped_faces"], 0, "{report}");
    // tau = i / sqrt(3), reduced to |tau| >= 1: i sqrt(3).
    let tau = report["tau"].as_array().unwrap();
    let (re, im) = (tau[0].as_f64().unwrap(), tau[1].as_f64().unwrap());
    assert!(re.abs() < 1e-6, "{report}");
    assert!(
        (im - 3f64.sqrt()).abs() < 5e-3 * 3f64.sqrt(),
        "tau = {re} + {im} i"
    );
}

#[test]
fn flatten_sphere_with_cones_from_a_file() {
    let dir = scratch("flatten-sphere");
    let mesh = bundled("meshes/potpourri3d_bunny_small.ply");
    let cones = extreme_vertices(&mesh);
    assert_eq!(cones.len(), 6);
    // Six cones of 2 pi / 3 each: 4 pi in total (Gauss-Bonnet, chi = 2).
    let text: String = std::iter::once("# vertex curvature\n".to_string())
        .chain(cones.iter().map(|v| format!("{v} 2/3pi\n")))
        .collect();
    let file = dir.join("cones.txt");
    std::fs::write(&file, text).unwrap();
    // CETM (the discretely conformal metric) and the linear BFF flattening, the default.
    for (method, name) in [("cetm", "cetm-cones"), ("auto", "bff-cones")] {
        let MapRun { report, .. } = run_map(
            &dir,
            "bunny",
            &[
                "flatten",
                path_str(&mesh),
                "--cones",
                path_str(&file),
                "--method",
                method,
            ],
            true,
        );
        assert_flow_keys(&report);
        assert_eq!(report["method"], name);
        assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
        assert!(number(&report, "seam_gap") < 1e-9, "{report}");
        assert_eq!(report["flipped_faces"], 0, "{report}");
        let listed = report["cones"].as_array().unwrap();
        assert_eq!(listed.len(), 6);
        let total: f64 = listed
            .iter()
            .map(|c| c["curvature"].as_f64().unwrap())
            .sum();
        assert!((total - 4.0 * PI).abs() < 1e-12, "{total}");
        assert!(report["log_area_ratio_without_cones"].is_null());
    }
}

#[test]
fn flatten_refuses_surfaces_that_need_cones() {
    let dir = scratch("flatten-refuse");
    let out = dir.join("out.obj");
    let refused = [
        (
            "meshes/potpourri3d_bunny_small.ply",
            ["closed genus-0", "cones are needed"],
        ),
        ("meshes/cfwen_eight.off", ["genus 2", "cones"]),
    ];
    for (mesh, needles) in refused {
        fail_with(
            &["flatten", &bundled_str(mesh), "-o", path_str(&out)],
            &needles,
        );
    }
}

#[test]
fn bad_cone_files_name_the_file_and_line() {
    let dir = scratch("cone-file");
    let out = dir.join("out.obj");
    let mesh = bundled_str("meshes/bff_hemisphere.obj");
    let file = dir.join("cones.txt");
    let flatten_with = |cones: &Path, needles: &[&str]| {
        let args = [
            "flatten",
            &mesh,
            "--cones",
            path_str(cones),
            "-o",
            path_str(&out),
        ];
        fail_with(&args, needles);
    };
    std::fs::write(&file, "# cones\n100 0.5pi\n200 quarter\n").unwrap();
    flatten_with(&file, &["cones.txt:3", "quarter"]);
    std::fs::write(&file, "100 0.5pi\n99999 0.5pi\n").unwrap();
    flatten_with(&file, &["cones.txt:2", "99999"]);
    let missing: PathBuf = dir.join("missing.txt");
    flatten_with(&missing, &["cannot read", "missing.txt"]);
}

#[test]
fn ricci_flat_disk_by_yamabe_and_by_inversive_packing_keep_a_flat_disk() {
    let dir = scratch("ricci-flat");
    let (points, triangles) = koebe_testdata::unit_square_grid(10);
    let mesh = dir.join("grid.obj");
    write_planar_obj(&mesh, &points, &triangles);
    for flow in [["--flow", "yamabe"], ["--flow", "packing"]] {
        let args = [flow[0], flow[1], "--scheme", "inversive"];
        let report = ricci(&dir, "grid", path_str(&mesh), "flat", &args, false).report;
        assert_eq!(report["flow"], flow[1]);
        assert_eq!(report["flipped_faces"], 0);
        // The inversive distance pattern reproduces the mesh, which is flat with its boundary
        // radii kept: nothing moves. CETM with the boundary scale fixed: u = 0.
        assert!(
            report["qc_distortion"]["max"].as_f64().unwrap() < 1.0 + 1e-9,
            "{report}"
        );
        assert!(report["log_area_ratio"]["max"].as_f64().unwrap() < 1e-9);
    }
}

#[test]
fn ricci_tangency_packing_of_a_disk_and_a_torus() {
    let dir = scratch("ricci-packing");
    for (mesh, tau) in [
        ("meshes/gc_cat_head.obj", false),
        ("meshes/odedstein_torus.obj", true),
    ] {
        let mesh = bundled_str(mesh);
        let report = ricci(&dir, "p", &mesh, "flat", &["--flow", "packing"], true).report;
        assert_eq!(report["method"], "packing-tangency");
        assert_eq!(report["flipped_faces"], 0, "{mesh}: {report}");
        assert_eq!(report.get("tau").is_some(), tau, "{report}");
    }
}

#[test]
fn ricci_hyperbolic_genus_two_by_yamabe_and_packing() {
    let dir = scratch("ricci-hyperbolic");
    let mesh = bundled_str("meshes/cfwen_eight.off");
    for flow in ["yamabe", "packing"] {
        let run = ricci(&dir, "eight", &mesh, "hyperbolic", &["--flow", flow], true);
        let MapRun { out, png, report } = run;
        assert!(png.exists());
        assert_eq!(report["flipped_faces"], 0, "{flow}: {report}");
        if flow == "yamabe" {
            assert!((number(&report, "hyperbolic_area") - 4.0 * PI).abs() < 1e-8);
        }
        // Every vertex lies in the Poincare disk.
        let uv = texture_coordinates(&out);
        assert!(uv.iter().all(|p| p[0].hypot(p[1]) < 1.0), "{flow}");
    }
}

#[test]
fn ricci_sphere_by_the_spherical_yamabe_flow() {
    let dir = scratch("ricci-sphere");
    let bunny = bundled_str("meshes/potpourri3d_bunny_small.ply");
    let MapRun { out, png, report } = ricci(&dir, "bunny", &bunny, "sphere", &[], true);
    assert!(png.exists());
    assert_eq!(report["flipped_faces"], 0, "{report}");
    // Gauss-Bonnet: the spherical metric with K = 0 at every vertex has area 4 pi.
    assert!(
        (number(&report, "spherical_area") - 4.0 * PI).abs() < 1e-8,
        "{report}"
    );
    // Every output vertex is on the unit sphere.
    let sphere = koebe_mesh::io::read_mesh(&out).unwrap().mesh;
    for p in sphere.positions() {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 1.0).abs() < 1e-9, "{r}");
    }
}

#[test]
fn ricci_prescribed_curvature_from_a_file() {
    let dir = scratch("ricci-file");
    let mesh = bundled("meshes/potpourri3d_bunny_small.ply");
    let n = koebe_mesh::io::read_mesh(&mesh)
        .unwrap()
        .mesh
        .vertex_count();
    let cones = extreme_vertices(&mesh);
    let mut values = vec!["0".to_string(); n];
    for &v in &cones {
        values[v] = "2/3pi".to_string();
    }
    let file = dir.join("target.txt");
    std::fs::write(&file, values.join("\n") + "\n").unwrap();
    let report = ricci(&dir, "bunny", path_str(&mesh), path_str(&file), &[], false).report;
    assert_eq!(report["cones"].as_array().unwrap().len(), 6, "{report}");
    // The layout of a closed surface is cut through every vertex: seamless.
    assert!(number(&report, "seam_gap") < 1e-9, "{report}");
}

#[test]
fn ricci_refuses_gauss_bonnet_breaking_targets_and_wrong_topology() {
    let dir = scratch("ricci-refuse");
    let out = dir.join("out.obj");
    let mesh = bundled("meshes/potpourri3d_bunny_small.ply");
    let n = koebe_mesh::io::read_mesh(&mesh)
        .unwrap()
        .mesh
        .vertex_count();
    // All zeros on a sphere: the sum is 0, Gauss-Bonnet needs 4 pi.
    let file = dir.join("zeros.txt");
    std::fs::write(&file, "0\n".repeat(n)).unwrap();
    let o = path_str(&out);
    let zeros = ["ricci", path_str(&mesh), "--target", path_str(&file)];
    for flow in ["yamabe", "packing"] {
        fail_with(
            &[&zeros[..], &["--flow", flow, "-o", o]].concat(),
            &["Gauss-Bonnet"],
        );
    }
    // One value short.
    std::fs::write(&file, "0\n".repeat(n - 1)).unwrap();
    let short = format!("{} curvature values", n - 1);
    fail_with(&[&zeros[..], &["-o", o]].concat(), &[&short]);
    let (cat, eight) = ("meshes/gc_cat_head.obj", "meshes/cfwen_eight.off");
    let refused: [(&str, &str, &[&str]); 3] = [
        (
            cat,
            "hyperbolic",
            &["genus 2 or more", "genus 0, 1 boundary loop"],
        ),
        (eight, "flat", &["genus 2", "torus"]),
        (cat, "sphere", &["closed genus-0"]),
    ];
    for (mesh, target, needles) in refused {
        let args = ["ricci", &bundled_str(mesh), "--target", target, "-o", o];
        fail_with(&args, needles);
    }
}

#[test]
fn flatten_places_cones_on_a_sphere_and_on_a_torus() {
    let dir = scratch("flatten-closed-auto");
    // A closed genus-0 surface: automatic cones carry the whole 4 pi and the layout is seamless.
    let (positions, triangles) = koebe_testdata::cube_sphere(8);
    let sphere = obj_file(&dir, "sphere.obj", &positions, &triangles);
    let MapRun { report, .. } = run_map(
        &dir,
        "sphere",
        &["flatten", path_str(&sphere), "--cones", "auto:6"],
        false,
    );
    assert_flow_keys(&report);
    assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
    assert_eq!(report["flipped_faces"], 0, "{report}");
    assert!(number(&report, "seam_gap") < 1e-9, "{report}");
    let cones = report["cones"].as_array().unwrap();
    assert_eq!(cones.len(), 6, "{report}");
    let total: f64 = cones.iter().map(|c| c["curvature"].as_f64().unwrap()).sum();
    assert!((total - 4.0 * PI).abs() < 1e-9, "{total}");

    // A torus: the cones sum to zero. CETM keeps cone pairs only where they lower the area
    // distortion of the flat torus; the linear flattening (the default) keeps all it places.
    let (positions, triangles) = koebe_testdata::torus_of_revolution(40, 20, 2.0, 0.9);
    let torus = obj_file(&dir, "torus.obj", &positions, &triangles);
    for method in ["cetm", "auto"] {
        let MapRun { report, .. } = run_map(
            &dir,
            "torus",
            &[
                "flatten",
                path_str(&torus),
                "--cones",
                "auto:4",
                "--method",
                method,
            ],
            false,
        );
        assert!(number(&report, "curvature_residual") < 1e-10, "{report}");
        assert!(number(&report, "seam_gap") < 1e-9, "{report}");
        assert_eq!(report["flipped_faces"], 0, "{report}");
        let cones = report["cones"].as_array().unwrap();
        let total: f64 = cones.iter().map(|c| c["curvature"].as_f64().unwrap()).sum();
        assert!(total.abs() < 1e-9, "{total}");
        let with = report["log_area_ratio"]["mean"].as_f64().unwrap();
        if method == "cetm" {
            let without = report["log_area_ratio_without_cones"]["mean"]
                .as_f64()
                .unwrap();
            assert!(with <= without + 1e-12, "{with} vs {without}");
        } else {
            assert_eq!(report["method"], "bff-cones-auto");
            assert_eq!(cones.len(), 4, "{report}");
        }
    }
}
