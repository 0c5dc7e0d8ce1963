//! End-to-end: vertices that no face uses (kept by atlas surfaces for their overlays' indexing)
//! go through the maps with their ids: the map is that of the mesh without them, every output
//! keeps the input's numbering, and the unused vertices carry no map coordinates.

mod common;

use common::{obj_file, obj_rows, path_str, run_map_to, scratch, succeed};
use std::path::Path;

/// Positions, triangles and, per vertex, its index in the mesh it came from (`None`: inserted).
type Inserted = (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<Option<usize>>);

/// The mesh with unused vertices inserted at the input ids `at` (sorted), and, per vertex of the
/// result, its index in the original mesh (`None` for an inserted one).
fn with_unused(positions: &[[f64; 3]], triangles: &[[u32; 3]], at: &[usize]) -> Inserted {
    let mut out = Vec::new();
    let mut origin = Vec::new();
    let mut new_id = vec![0u32; positions.len()];
    let mut next = 0;
    while out.len() < positions.len() + at.len() {
        if at.contains(&out.len()) {
            out.push([40.0 + out.len() as f64, -3.0, 2.5]);
            origin.push(None);
        } else {
            new_id[next] = out.len() as u32;
            out.push(positions[next]);
            origin.push(Some(next));
            next += 1;
        }
    }
    let tris = triangles
        .iter()
        .map(|t| t.map(|v| new_id[v as usize]))
        .collect();
    (out, tris, origin)
}

/// `(vertex, u, v)` rows of a CSV map, `None` for empty fields.
fn csv_rows(path: &Path) -> Vec<Option<[f64; 2]>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            (!f[1].is_empty()).then(|| [f[1].parse().unwrap(), f[2].parse().unwrap()])
        })
        .collect()
}

/// The `v` lines of an OBJ file.
fn obj_positions(path: &Path) -> Vec<[f64; 3]> {
    obj_rows(path, "v")
}

#[test]
fn a_disk_with_unused_vertices_keeps_every_id() {
    let dir = scratch("unused-disk");
    let n = 10;
    let (points, triangles) = koebe_testdata::unit_square_grid(n);
    let positions: Vec<[f64; 3]> = points
        .iter()
        .map(|p| [p[0], p[1], 0.3 * (3.0 * p[0]).sin() * p[1]])
        .collect();
    let clean = obj_file(&dir, "clean.obj", &positions, &triangles);
    let total = positions.len() + 3;
    let (with, tris, origin) = with_unused(&positions, &triangles, &[0, 57, total - 1]);
    let atlas = obj_file(&dir, "atlas.obj", &with, &tris);
    let a = dir.join("a.csv");
    succeed(&["disk", path_str(&clean), "-o", path_str(&a)]);
    let run = run_map_to(&dir, "b", "csv", &["disk", path_str(&atlas)], false);
    let (a, b) = (csv_rows(&a), csv_rows(&run.out));
    assert_eq!(b.len(), total);
    for (v, row) in b.iter().enumerate() {
        match origin[v] {
            None => assert!(row.is_none(), "vertex {v}"),
            // The same map, to the bit.
            Some(k) => assert_eq!(*row, a[k], "vertex {v}"),
        }
    }
    let report = run.report;
    assert_eq!(report["vertices"], total);
    assert_eq!(report["unreferenced_vertices"], 3);
    assert_eq!(report["bijective"], true);
    // As OBJ, the surface keeps every input position; the unused vertices' `vt` are NaN.
    let obj = dir.join("b.obj");
    succeed(&["disk", atlas.to_str().unwrap(), "-o", obj.to_str().unwrap()]);
    assert_eq!(obj_positions(&obj), with);
    let text = std::fs::read_to_string(&obj).unwrap();
    let vt: Vec<&str> = text.lines().filter(|l| l.starts_with("vt ")).collect();
    assert_eq!(vt.len(), total);
    for (v, line) in vt.iter().enumerate() {
        assert_eq!(line.contains("NaN"), origin[v].is_none(), "{line}");
    }
}

#[test]
fn a_sphere_with_unused_vertices_keeps_every_id() {
    let dir = scratch("unused-sphere");
    let (positions, triangles) = koebe_testdata::bumpy_icosphere(2);
    let clean = obj_file(&dir, "clean.obj", &positions, &triangles);
    let (with, tris, origin) = with_unused(&positions, &triangles, &[5, 6]);
    let atlas = obj_file(&dir, "atlas.obj", &with, &tris);
    let (a, b) = (dir.join("a.obj"), dir.join("b.obj"));
    succeed(&["sphere", clean.to_str().unwrap(), "-o", a.to_str().unwrap()]);
    succeed(&["sphere", atlas.to_str().unwrap(), "-o", b.to_str().unwrap()]);
    let (a, b) = (obj_positions(&a), obj_positions(&b));
    assert_eq!(b.len(), with.len());
    for (v, p) in b.iter().enumerate() {
        match origin[v] {
            None => assert!(p.iter().all(|x| x.is_nan()), "vertex {v}: {p:?}"),
            Some(k) => {
                assert_eq!(*p, a[k], "vertex {v}");
                let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                assert!((r - 1.0).abs() < 1e-9, "vertex {v}: radius {r}");
            }
        }
    }
}
