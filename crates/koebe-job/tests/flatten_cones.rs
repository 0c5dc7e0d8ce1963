//! Cone flattening with automatic cones on closed surfaces: the faces the flat cone metric's
//! layout flips are laid out again with the seam held, the seam stays as tight as the flow left
//! it, and the report says what the repair did.

use koebe_job::{Job, RunContext};
use koebe_mesh::io::{write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Runs `koebe flatten --cones auto:8 --method METHOD` on `input` as a job with a report only.
fn flatten_auto8(input: &Path, method: &str) -> Value {
    let job: Job = serde_json::from_value(json!({
        "command": "flatten",
        "input": input,
        "options": {"cones": "auto:8", "method": method},
        "outputs": {"map": null, "report": null, "png": null},
    }))
    .unwrap();
    job.run(&RunContext::new())
        .unwrap_or_else(|e| panic!("{}: {e}", input.display()))
        .report
}

/// The faces flipped by the layout of `input` before and after the repair, checking that the
/// repair kept the seam, never made things worse and reported what the map shows.
fn check(input: &Path, method: &str) -> (u64, u64) {
    let r = flatten_auto8(input, method);
    let name = input.display();
    let repair = &r["fold_repair"];
    let before = repair["bad_faces_before"].as_u64().unwrap();
    let after = repair["bad_faces_after"].as_u64().unwrap();
    assert!(after <= before, "{name}: {repair}");
    let flipped = r["flipped_faces"].as_u64().unwrap() + r["degenerate_faces"].as_u64().unwrap();
    assert_eq!(flipped, after, "{name}: {repair}");
    let gap = r["seam_gap"].as_f64().unwrap();
    // CETM: the flow's own gap (round-off for 100 mm brains); BFF: the layout's, measured on
    // the pairs of copies of the cut edges after the repair.
    assert!(gap < 1e-8, "{name}: seam gap {gap}");
    println!(
        "{name} ({method}): {} vertices, {before} faces flipped before the repair, {after} after, {} vertices moved, seam gap {gap:.1e}, {} Ptolemy flips, {} faces placed by the nearest copy",
        r["vertices"], repair["moved_vertices"], r["flips"], r["faces_off_final_triangulation"]
    );
    (before, after)
}

#[test]
fn auto_cones_on_bundled_closed_surfaces_flip_no_face_and_keep_the_seam() {
    for m in [
        "meshes/potpourri3d_bunny_small.ply",
        "meshes/gc_bob_small.ply",
    ] {
        for method in ["bff", "cetm"] {
            assert_eq!(
                check(&koebe_testdata::bundled(m), method),
                (0, 0),
                "{m} {method}"
            );
        }
    }
}

/// The closed surfaces of the extended data set where CETM's layout flips faces (25 on the bunny,
/// 10 on the decimated knight; the fsaverage5 hemispheres need no edge flip and have none). The
/// repair moves the copies of a cut vertex together, so the bunny's folds on the cut are mended;
/// one of the knight's is not (its vertices' stars hold faces the flips carried across the cut),
/// so the test asserts zero on the bunny and fewer after than before overall for CETM. The
/// linear BFF flattening (the default) lays out the input cut along input edges: its layout
/// folds 5 of the knight's faces, which the repair mends, and it must end with none anywhere.
#[test]
#[ignore = "extended: needs KOEBE_DATA (closed scans and brains, up to 10k vertices)"]
fn auto_cones_on_closed_scans_and_brains_flip_no_face_and_keep_the_seam() {
    let meshes: Vec<PathBuf> = [
        "meshes/libigl_bunny.off",
        "meshes/libigl_decimated-knight.off",
        "brain/fsaverage5/pial_left.gii.gz",
        "brain/fsaverage5/white_left.gii.gz",
    ]
    .iter()
    .map(|m| koebe_testdata::extended(m))
    .collect();
    for m in &meshes {
        let (_, after) = check(m, "bff");
        assert_eq!(after, 0, "{}", m.display());
    }
    let counts: Vec<(u64, u64)> = meshes.iter().map(|m| check(m, "cetm")).collect();
    assert_eq!(counts[0].1, 0, "the bunny: {:?}", counts[0]);
    let (before, after) = counts.iter().fold((0, 0), |(a, b), (c, d)| (a + c, b + d));
    println!("{before} faces flipped before the repair, {after} after");
    assert!(
        after < before,
        "the repair mended no fold ({before} before)"
    );
}

/// Spheres made like decimated models (slivers beside tiny triangles): CETM flips many edges, its
/// layout on the input faces folds faces at the cut (8 and 16), and the repair, moving every copy
/// of a cut vertex by the seam's motion, mends them all; the BFF flattening ends with none too.
#[test]
fn auto_cones_on_sliver_spheres_flip_no_face() {
    let dir = std::env::temp_dir().join(format!("koebe-flatten-slivers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for seed in [1, 2] {
        let (positions, triangles) = koebe_testdata::sliver_sphere(3, 0.3, 0.2, seed);
        let path = dir.join(format!("sliver_sphere_{seed}.obj"));
        let mesh = TriMesh::new(positions, triangles).unwrap();
        write_mesh(&path, &mesh, &WriteOptions::default()).unwrap();
        let (before, after) = check(&path, "cetm");
        assert!(before > 0, "seed {seed}: the case no longer folds");
        assert_eq!(after, 0, "seed {seed}");
        assert_eq!(check(&path, "bff").1, 0, "seed {seed}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
