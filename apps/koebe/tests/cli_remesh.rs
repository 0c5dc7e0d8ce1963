//! End-to-end tests of `koebe remesh` and `koebe quality`.

mod common;

use common::{fail, read_json, scratch, succeed};
use koebe_testdata::bundled;
use std::path::Path;

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn remesh_writes_mesh_report_and_picture_and_quality_reads_them_back() {
    let dir = scratch("remesh");
    let input = bundled("meshes/gc_cat_head.obj");
    let (out, report, png) = (
        dir.join("cat.obj"),
        dir.join("cat.json"),
        dir.join("cat.png"),
    );
    succeed(&[
        "remesh",
        path_str(&input),
        "--target-vertices",
        "800",
        "-o",
        path_str(&out),
        "--report",
        path_str(&report),
        "--png",
        path_str(&png),
    ]);
    let r = read_json(&report);
    for key in [
        "vertices",
        "faces",
        "min_angle_deg",
        "share_below_30",
        "q_min",
        "q_mean",
        "valence6_share",
        "hausdorff_percent",
        "normal_deviation_deg",
        "flipped_faces",
        "genus",
        "boundary_loops",
        "seconds",
    ] {
        assert!(r.get(key).is_some(), "report lacks {key}: {r}");
    }
    let n = r["vertices"].as_f64().unwrap();
    assert!((n / 800.0 - 1.0).abs() <= 0.05, "{n} vertices");
    assert_eq!(r["genus"], 0);
    assert_eq!(r["boundary_loops"], 1);
    assert_eq!(r["flipped_faces"], 0);
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    // `koebe quality` measures the written mesh alike.
    let text = succeed(&[
        "quality",
        path_str(&out),
        "--compare",
        path_str(&input),
        "--json",
    ]);
    let q: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(q["vertices"], r["vertices"]);
    let (a, b) = (
        q["min_angle_deg"].as_f64().unwrap(),
        r["min_angle_deg"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-3, "{a} against {b}");
}

#[test]
fn remesh_refuses_bad_sizes_and_surfaces() {
    let dir = scratch("remesh-bad");
    let cat = bundled("meshes/gc_cat_head.obj");
    let out = dir.join("out.obj");
    let e = fail(&[
        "remesh",
        path_str(&cat),
        "--edge-length=-1",
        "-o",
        path_str(&out),
    ]);
    assert!(e.contains("edge length"), "{e}");
    let e = fail(&[
        "remesh",
        path_str(&cat),
        "--target-vertices",
        "500",
        "--min-angle",
        "40",
        "-o",
        path_str(&out),
    ]);
    assert!(e.contains("minimum angle"), "{e}");
    assert!(!out.exists());
}

#[test]
fn remesh_samples_on_the_curvature_sensitive_map() {
    let dir = scratch("remesh-transport");
    let input = bundled("meshes/gc_cat_head.obj");
    let (out, report) = (dir.join("cat.obj"), dir.join("cat.json"));
    succeed(&[
        "remesh",
        path_str(&input),
        "--target-vertices",
        "800",
        "--adaptive",
        "1",
        "--sampling",
        "transport",
        "-o",
        path_str(&out),
        "--report",
        path_str(&report),
    ]);
    let r = read_json(&report);
    assert_eq!(r["remesh"]["sampling"], "transport", "{r}");
    let n = r["vertices"].as_f64().unwrap();
    assert!((n / 800.0 - 1.0).abs() <= 0.05, "{n} vertices");
    assert_eq!(r["flipped_faces"], 0);
    assert!(r["min_angle_deg"].as_f64().unwrap() >= 30.0, "{r}");
    // An unknown sampling is a usage error naming the option.
    let bad = common::koebe(&[
        "remesh",
        path_str(&input),
        "--target-vertices",
        "800",
        "--sampling",
        "optimal",
        "-o",
        path_str(&dir.join("bad.obj")),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let e = String::from_utf8_lossy(&bad.stderr);
    assert!(e.contains("--sampling"), "{e}");
}
