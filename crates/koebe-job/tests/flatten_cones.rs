//! Cone flattening with automatic cones on closed surfaces: the written layout is seamless (its
//! two sides of the cut measured on the map file itself), the faces it flips are laid out again
//! with the seam held, and the report says what the repair did.

use koebe_conformal::flow::seam_gap;
use koebe_job::{Job, RunContext};
use koebe_mesh::io::{read_mesh, write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Runs `koebe flatten --cones auto:8 --method METHOD` on `input` as a job writing the map to
/// `map` (an OBJ, which keeps every digit) and the report.
fn flatten_auto8(input: &Path, method: &str, map: &Path) -> Value {
    let job: Job = serde_json::from_value(json!({
        "command": "flatten",
        "input": input,
        "options": {"cones": "auto:8", "method": method},
        "outputs": {"map": map, "report": null, "png": null},
    }))
    .unwrap();
    job.run(&RunContext::new())
        .unwrap_or_else(|e| panic!("{}: {e}", input.display()))
        .report
}

/// The seam of the map written to `map`, read back from the file alone: its vertices grouped by
/// their 3D position into the copies of one surface vertex, then over the layout edges copying
/// one surface edge at two different pairs of copies (the two sides of the cut), the largest
/// difference of their lengths and the seam gap of the pairs of copies (the rigid motions across
/// the cut disagreeing, `koebe_conformal::flow::seam_gap`, the report's cones
/// excepted).
fn written_seam(map: &Path, report: &Value) -> (f64, f64) {
    let loaded = read_mesh(map).unwrap();
    let uv = loaded.uv.clone().expect("the map has texture coordinates");
    let mesh = loaded.mesh;
    let mut surface_vertex: HashMap<[u64; 3], u32> = HashMap::new();
    let original: Vec<u32> = mesh
        .positions()
        .iter()
        .map(|p| {
            let next = surface_vertex.len() as u32;
            *surface_vertex.entry(p.map(f64::to_bits)).or_insert(next)
        })
        .collect();
    let n = surface_vertex.len();
    let mut is_cone = vec![false; n];
    for cone in report["cones"].as_array().unwrap() {
        let v = cone["vertex"].as_u64().unwrap() as usize;
        // The input vertex `v` is the copy `v` of the layout (copies keep the input's order).
        is_cone[original[v] as usize] = true;
    }
    let mut sides: HashMap<(u32, u32), Vec<(u32, u32)>> = HashMap::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (c, d) = (t[k], t[(k + 1) % 3]);
            let (v, w) = (original[c as usize], original[d as usize]);
            let (key, pair) = if v < w {
                ((v, w), (c, d))
            } else {
                ((w, v), (d, c))
            };
            sides.entry(key).or_default().push(pair);
        }
    }
    let length = |(c, d): (u32, u32)| {
        let (p, q) = (uv[c as usize], uv[d as usize]);
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    let mismatch = sides
        .values()
        .filter_map(|pairs| match pairs.as_slice() {
            [a, b] if a != b => Some((length(*a) - length(*b)).abs()),
            _ => None,
        })
        .fold(0.0, f64::max);
    (mismatch, seam_gap(&mesh, &uv, &original, &is_cone))
}

/// The faces flipped by the layout of `input` before and after the repair and the flow's
/// Ptolemy flips, checking that the two sides of the cut match in the written map, that the
/// repair never made things worse and that the report says what the map shows.
fn check(input: &Path, method: &str) -> (u64, u64, u64) {
    let stem = input
        .file_name()
        .unwrap()
        .to_string_lossy()
        .replace('.', "_");
    let map = std::env::temp_dir().join(format!(
        "koebe-flatten-cones-{}-{stem}-{method}.obj",
        std::process::id()
    ));
    let r = flatten_auto8(input, method, &map);
    let name = input.display();
    let repair = &r["fold_repair"];
    let before = repair["bad_faces_before"].as_u64().unwrap();
    let after = repair["bad_faces_after"].as_u64().unwrap();
    assert!(after <= before, "{name}: {repair}");
    let flipped = r["flipped_faces"].as_u64().unwrap() + r["degenerate_faces"].as_u64().unwrap();
    assert_eq!(flipped, after, "{name}: {repair}");
    let (mismatch, written) = written_seam(&map, &r);
    std::fs::remove_file(&map).ok();
    let gap = r["seam_gap"].as_f64().unwrap();
    // Round-off for 100 mm brains; the report's gap is the written map's.
    assert!(
        mismatch < 1e-8 && written < 1e-8,
        "{name} ({method}): the two sides of the cut differ in the written map: edge lengths by {mismatch:e}, motions by {written:e}"
    );
    assert!(
        (gap - written).abs() < 1e-12,
        "{name}: reported {gap}, written {written}"
    );
    println!(
        "{name} ({method}): {} vertices, {before} faces flipped before the repair, {after} after, {} vertices moved, seam gap {gap:.1e} (edge lengths {mismatch:.1e}), {} Ptolemy flips, {} faces placed by the nearest copy",
        r["vertices"], repair["moved_vertices"], r["flips"], r["faces_off_final_triangulation"]
    );
    (before, after, r["flips"].as_u64().unwrap())
}

#[test]
fn auto_cones_on_bundled_closed_surfaces_flip_no_face_and_keep_the_seam() {
    for m in [
        "meshes/potpourri3d_bunny_small.ply",
        "meshes/gc_bob_small.ply",
    ] {
        for method in ["bff", "cetm"] {
            let (before, after, _) = check(&koebe_testdata::bundled(m), method);
            assert_eq!((before, after), (0, 0), "{m} {method}");
        }
    }
}

/// The closed surfaces of the extended data set where CETM flips many edges (1218 on the bunny,
/// 606 on the decimated knight; the fsaverage5 hemispheres need none). The cut runs along edges
/// the flips left alone and every input face takes the copies of its wedges, so the written
/// layout is seamless (before, faces carried across the cut by the flips matched the other side
/// on one end only, and 25 and 10 faces folded); the layout folds 1 and 2 faces, which the repair
/// mends. The linear BFF flattening (the default) lays out the input cut along input edges: its
/// layout folds 5 of the knight's faces, which the repair mends. Both must end with none.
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
        for method in ["bff", "cetm"] {
            let (_, after, _) = check(m, method);
            assert_eq!(after, 0, "{} {method}", m.display());
        }
    }
}

/// Spheres made like decimated models (slivers beside tiny triangles): CETM flips hundreds of
/// edges, so most input faces are not faces of its final triangulation. Placed by the nearest
/// copies of their vertices, faces carried across the cut folded (8 and 16) and the two sides of
/// the cut differed by a third of an edge; through the wedges of the cut the written layout is
/// seamless and flips no face. The BFF flattening ends with none too.
#[test]
fn auto_cones_on_sliver_spheres_flip_no_face() {
    let dir = std::env::temp_dir().join(format!("koebe-flatten-slivers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for seed in [1, 2] {
        let (positions, triangles) = koebe_testdata::sliver_sphere(3, 0.3, 0.2, seed);
        let path = dir.join(format!("sliver_sphere_{seed}.obj"));
        let mesh = TriMesh::new(positions, triangles).unwrap();
        write_mesh(&path, &mesh, &WriteOptions::default()).unwrap();
        let (_, after, flips) = check(&path, "cetm");
        assert!(
            flips > 100,
            "seed {seed}: the case no longer flips edges ({flips})"
        );
        assert_eq!(after, 0, "seed {seed}");
        assert_eq!(check(&path, "bff").1, 0, "seed {seed}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Disks and tori with automatic cones take the linear flattening by default: no face flipped
/// after the repair, the seam measured on the written layout, the cones' curvatures summing to
/// `2 pi chi` on a torus, and on a disk the area distortion without cones beside it.
#[test]
fn auto_cones_on_bundled_disks_and_tori_flip_no_face_and_keep_the_seam() {
    for (m, torus) in [
        ("meshes/gc_cat_head.obj", false),
        ("meshes/bff_hemisphere.obj", false),
        ("meshes/bff_spothead.obj.gz", false),
        ("face/cfwen_face.off", false),
        ("meshes/gc_bob_small.ply", true),
        ("meshes/odedstein_torus.obj", true),
        ("meshes/cfwen_knot.obj", true),
    ] {
        let path = koebe_testdata::bundled(m);
        let map = std::env::temp_dir().join(format!(
            "koebe-flatten-cones-{}-linear.obj",
            std::process::id()
        ));
        let r = flatten_auto8(&path, "auto", &map);
        std::fs::remove_file(&map).ok();
        assert_eq!(r["method"], "bff-cones-auto", "{m}");
        assert_eq!(check(&path, "auto").1, 0, "{m}");
        let cones = r["cones"].as_array().unwrap();
        assert_eq!(cones.len(), 8, "{m}");
        if torus {
            let total: f64 = cones.iter().map(|c| c["curvature"].as_f64().unwrap()).sum();
            assert!(total.abs() < 1e-9, "{m}: {total}");
        }
        let with = r["log_area_ratio"]["mean"].as_f64().unwrap();
        let without = &r["log_area_ratio_without_cones"]["mean"];
        // A disk's map of least area distortion is measured beside it; a torus's is not.
        assert_eq!(without.is_null(), torus, "{m}: {without}");
        println!("{m}: log area ratio {with:.4} with 8 cones, {without} without");
    }
}
