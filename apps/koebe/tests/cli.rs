//! End-to-end tests of the `koebe` program: exit codes, the JSON shape of `info`, errors for wrong
//! topology and bad files, refusal to overwrite inputs, and the extended inventory check.

mod common;

use common::{
    assert_keys, assert_summaries, fail_with, koebe, path_str, run_map, run_map_to, scratch,
};

use koebe_testdata::{bundled, extended, extended_dir};
use std::path::Path;

fn info_json(path: &Path) -> serde_json::Value {
    let out = koebe(&["info", "--json", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "koebe info {} failed: {}",
        path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("info --json prints one JSON object")
}

/// `koebe info --json` of an OBJ file with `text`, written to a fresh scratch folder `name`.
fn info_json_of_obj(name: &str, text: &str) -> serde_json::Value {
    let path = scratch(name).join("mesh.obj");
    std::fs::write(&path, text).unwrap();
    info_json(&path)
}

/// The `kind` of every problem `koebe info --json` listed, in order.
fn problem_kinds(info: &serde_json::Value) -> Vec<&str> {
    info["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["kind"].as_str().unwrap())
        .collect()
}

#[test]
fn info_json_has_exactly_the_documented_keys() {
    let v = info_json(&bundled("meshes/gc_cat_head.obj"));
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "boundary_loops",
            "components",
            "edges",
            "euler_characteristic",
            "faces",
            "genus",
            "manifold",
            "orientable",
            "problems",
            "vertices"
        ]
    );
    assert_eq!(v["vertices"], 131);
    assert_eq!(v["faces"], 248);
    assert_eq!(v["edges"], 378);
    assert_eq!(v["boundary_loops"], 1);
    assert_eq!(v["euler_characteristic"], 1);
    assert_eq!(v["genus"], 0);
    assert_eq!(v["problems"], serde_json::json!([]));
}

#[test]
fn info_counts_the_surface_without_unused_vertices_and_each_component() {
    // A tetrahedron (a sphere) and a single triangle (a disk), with unused vertices 5 and 9.
    let v = info_json_of_obj(
        "components",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\nv 3 0 0\nv 4 0 0\nv 3 1 0\nv 6 6 6\n\
         f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 6 7 8\n",
    );
    assert_eq!(v["vertices"], 9);
    assert_eq!(v["components"], 2);
    // chi: sphere 2 plus disk 1; the unused vertices are problems, not points of the surface.
    assert_eq!(v["euler_characteristic"], 3);
    assert_eq!(v["genus"], 0);
    assert_eq!(
        v["component_topology"],
        serde_json::json!([
            {"vertices": 4, "faces": 4, "boundary_loops": 0, "euler_characteristic": 2, "genus": 0},
            {"vertices": 3, "faces": 1, "boundary_loops": 1, "euler_characteristic": 1, "genus": 0},
        ])
    );
    assert_eq!(
        problem_kinds(&v),
        ["unreferenced_vertex", "unreferenced_vertex"]
    );
}

#[test]
fn info_lists_problems_and_still_exits_zero() {
    // Three triangles on the edge (0, 1) and an unreferenced vertex 5.
    let v = info_json_of_obj(
        "problems",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 9 9 9\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
    );
    assert_eq!(v["manifold"], false);
    assert_eq!(v["genus"], serde_json::Value::Null);
    let kinds = problem_kinds(&v);
    assert!(kinds.contains(&"non_manifold_edge"), "{kinds:?}");
    assert!(kinds.contains(&"unreferenced_vertex"), "{kinds:?}");
    let message = v["problems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["kind"] == "non_manifold_edge")
        .unwrap()["message"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        message.contains("(0, 1)") && message.contains("line 7"),
        "{message}"
    );
}

#[test]
fn unreadable_file_exits_one_with_a_one_line_error() {
    let dir = scratch("unreadable");
    let path = dir.join("truncated.off");
    std::fs::write(&path, "OFF\n4 2 0\n0 0 0\n1 0 0\n").unwrap();
    fail_with(&["info", path_str(&path)], &["truncated.off"]);
    let missing = koebe(&["info", dir.join("nope.obj").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(1));
}

#[test]
fn a_mesh_beyond_the_reading_limits_is_refused_until_they_are_raised() {
    let dir = scratch("limits");
    let path = dir.join("square.off");
    std::fs::write(
        &path,
        "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let run = |variable: &str, value: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_koebe"))
            .args(["info", "--json", path.to_str().unwrap()])
            .env(variable, value)
            .output()
            .unwrap()
    };
    for (variable, value) in [
        ("KOEBE_READ_MAX_BYTES", "40"),
        ("KOEBE_READ_MAX_VERTICES", "3"),
    ] {
        let out = run(variable, value);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(variable) && err.contains("square.off"),
            "{err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    assert!(run("KOEBE_READ_MAX_BYTES", "1000").status.success());
    assert_eq!(run("KOEBE_READ_MAX_FACES", "many").status.code(), Some(1));
}

#[test]
fn usage_errors_exit_two() {
    assert_eq!(koebe(&["info"]).status.code(), Some(2));
    assert_eq!(koebe(&["no-such-command"]).status.code(), Some(2));
    let cat = bundled("meshes/gc_cat_head.obj");
    let out = koebe(&["disk", path_str(&cat), "--method", "magic", "-o", "x.obj"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn disk_map_of_a_torus_says_what_it_needs() {
    let dir = scratch("torus");
    let torus = bundled("meshes/odedstein_torus.obj");
    let out = dir.join("t.obj");
    let args = ["disk", path_str(&torus), "-o", path_str(&out)];
    fail_with(&args, &["genus 0", "genus 1"]);
    assert!(!out.exists());
}

#[test]
fn disk_map_writes_uv_and_a_report() {
    let dir = scratch("disk");
    let face = bundled("face/cfwen_face.off");
    let args = ["disk", path_str(&face), "--method", "bff"];
    let run = run_map(&dir, "face", &args, false);
    let (out_obj, r) = (run.out, run.report);
    let text = std::fs::read_to_string(&out_obj).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("vt ")).count(), 1180);
    assert_keys(
        &r,
        &["method", "vertices", "faces", "seconds", "flipped_faces"],
    );
    assert_summaries(&r, &["qc_distortion", "angle_error_deg", "log_area_ratio"]);
    assert_eq!(r["flipped_faces"], 0);
    assert_eq!(r["bijective"], true, "{r}");
    assert_eq!(r["degenerate_faces"], 0);
    assert_eq!(r["boundary_intersections"], 0);
    assert!(r["qc_distortion"]["mean"].as_f64().unwrap() < 1.05);
}

#[test]
fn outputs_never_overwrite_the_input() {
    let dir = scratch("overwrite");
    let input = dir.join("cat.obj");
    std::fs::copy(bundled("meshes/gc_cat_head.obj"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    for args in [
        vec!["convert", input.to_str().unwrap(), input.to_str().unwrap()],
        vec!["repair", input.to_str().unwrap(), input.to_str().unwrap()],
        vec!["disk", path_str(&input), "-o", path_str(&input)],
    ] {
        let out = koebe(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("input"));
    }
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn convert_round_trips_through_gifti() {
    let dir = scratch("convert");
    let gii = dir.join("cat.surf.gii");
    let src = bundled("meshes/gc_cat_head.obj");
    assert!(
        koebe(&["convert", src.to_str().unwrap(), gii.to_str().unwrap()])
            .status
            .success()
    );
    let a = info_json(&src);
    let b = info_json(&gii);
    assert_eq!(a, b);
}

/// `koebe info` agrees with the data set's inventory on every mesh there.
#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn info_agrees_with_the_inventory() {
    let inventory = std::fs::read_to_string(extended("INVENTORY.tsv")).unwrap();
    let mut lines = inventory.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut checked = 0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        let path = extended_dir().join(f[col("file")]);
        let v = info_json(&path);
        let int = |name: &str| f[col(name)].parse::<i64>().unwrap();
        let ctx = f[col("file")];
        assert_eq!(v["vertices"], int("vertices"), "{ctx}");
        assert_eq!(v["faces"], int("faces"), "{ctx}");
        assert_eq!(v["edges"], int("edges"), "{ctx}");
        assert_eq!(v["boundary_loops"], int("boundary_loops"), "{ctx}");
        assert_eq!(
            v["euler_characteristic"],
            int("euler_characteristic"),
            "{ctx}"
        );
        assert_eq!(v["genus"], int("genus"), "{ctx}");
        assert_eq!(v["components"], int("components"), "{ctx}");
        assert_eq!(v["manifold"], f[col("manifold")] == "yes", "{ctx}");
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} meshes in the inventory");
}

/// The sphere of the fsaverage5 pial surface, written as GIfTI, loads back with the input's vertex
/// order and faces, lies on the unit sphere, and has no flipped faces.
#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn sphere_gifti_output_keeps_vertex_order_and_faces() {
    let dir = scratch("sphere");
    let pial = extended("brain/fsaverage5/pial_left.gii.gz");
    let args = ["sphere", path_str(&pial)];
    let run = run_map_to(&dir, "lh", "conformal.surf.gii", &args, false);
    let (out, r) = (run.out, run.report);
    let input = koebe_mesh::io::read_mesh(&pial).unwrap().mesh;
    let sphere = koebe_mesh::io::read_mesh(&out).unwrap().mesh;
    assert_eq!(sphere.triangles(), input.triangles());
    for p in sphere.positions() {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 1.0).abs() < 1e-6, "{r}"); // float32 in the file
    }
    assert_eq!(r["flipped_faces"], 0);
    assert_eq!(r["bijective"], true, "{r}");
    assert!(r["centroid_norm"].as_f64().unwrap() < 1e-9);
    assert!(r["angle_error_deg"]["mean"].as_f64().unwrap() < 2.10);
}
