//! End-to-end tests of `koebe disk --method area-preserving [--curvature C]`.

mod common;

use common::{fail_with, path_str, run_map, scratch};
use koebe_testdata::bundled;

/// The hemisphere has equal-area maps onto the disk: the area-preserving map's area distortion
/// must be a small fraction of BFF's onto the disk, flip-free, with the transport converged.
#[test]
fn the_area_preserving_map_of_the_hemisphere_nearly_preserves_area() {
    let dir = scratch("area-preserving");
    let input = bundled("meshes/bff_hemisphere.obj");
    let run = |method: &str, name: &str| {
        let args = [
            "disk",
            path_str(&input),
            "--method",
            method,
            "--boundary",
            "disk",
        ];
        run_map(&dir, name, &args, false).report
    };
    let ap = run("area-preserving", "ap");
    let bff = run("bff", "bff");
    assert_eq!(ap["method"], "area-preserving");
    assert_eq!(ap["flipped_faces"], 0);
    assert_eq!(ap["transport"]["converged"], true);
    let residual = ap["transport"]["residual"].as_f64().unwrap();
    assert!(residual <= 1e-10, "{residual}");
    let (a, b) = (
        ap["log_area_ratio"]["mean"].as_f64().unwrap(),
        bff["log_area_ratio"]["mean"].as_f64().unwrap(),
    );
    assert!(a < 0.01 && a < 0.05 * b, "area-preserving {a}, bff {b}");
}

#[test]
fn curvature_is_refused_outside_the_area_preserving_method_and_when_negative() {
    let dir = scratch("area-preserving-bad");
    let input = bundled("meshes/bff_hemisphere.obj");
    let out = dir.join("out.obj");
    let (input, o) = (path_str(&input), path_str(&out));
    let refused: [(&[&str], &str); 3] = [
        (&["--method", "bff", "--curvature", "0.2"], "curvature"),
        (
            &["--method", "area-preserving", "--curvature=-1"],
            "curvature weight",
        ),
        (
            &["--method", "area-preserving", "--boundary", "free"],
            "boundary",
        ),
    ];
    for (args, needle) in refused {
        fail_with(&[&["disk", input], args, &["-o", o]].concat(), &[needle]);
    }
    assert!(!out.exists());
}
