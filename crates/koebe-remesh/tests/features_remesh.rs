//! Feature edges kept: a roof (a square sheet folded along its middle line) remeshed with and
//! without its crease as a constraint.

use koebe_mesh::TriMesh;
use koebe_remesh::features::feature_edges;
use koebe_remesh::{mesh_quality, remesh_disk, RemeshOptions, TargetSize};

mod common;
use common::to_segment;

/// The square `[-1, 1]^2` in `2n` by `2n` cells, lifted to `z = s (1 - |x|)`: a ridge along
/// `x = 0` where the faces' normals differ by `2 atan(s)`.
fn roof(n: usize, s: f64) -> TriMesh {
    let m = 2 * n + 1;
    let mut positions = Vec::with_capacity(m * m);
    for j in 0..m {
        for i in 0..m {
            let (x, y) = (i as f64 / n as f64 - 1.0, j as f64 / n as f64 - 1.0);
            positions.push([x, y, s * (1.0 - x.abs())]);
        }
    }
    let triangles = koebe_testdata::grid_triangles(m - 1, m - 1, koebe_testdata::Diagonals::Same);
    TriMesh::new(positions, triangles).unwrap()
}

/// Largest distance from points along the ridge (`x = 0`, `y` from -1 to 1, `z = s`) to the
/// output mesh's nearest point on its edges.
fn ridge_gap(mesh: &TriMesh, s: f64) -> f64 {
    (0..=200)
        .map(|k| {
            let p = [0.0, -1.0 + k as f64 / 100.0, s];
            mesh.triangles()
                .iter()
                .flat_map(|t| (0..3).map(move |c| (t[c], t[(c + 1) % 3])))
                .map(|(a, b)| to_segment(p, mesh.position(a as usize), mesh.position(b as usize)))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn feature_edges_are_the_sharp_ones() {
    let input = roof(10, 0.4);
    // 2 atan(0.4) = 43.6 degrees at the ridge, none elsewhere.
    let ridge = feature_edges(&input, 30.0);
    assert_eq!(ridge.len(), 20);
    for [a, b] in ridge {
        assert_eq!(input.position(a as usize)[0], 0.0);
        assert_eq!(input.position(b as usize)[0], 0.0);
    }
    assert!(feature_edges(&input, 50.0).is_empty());
}

#[test]
fn the_crease_survives_as_a_polyline() {
    let s = 0.4;
    let input = roof(20, s);
    let options = RemeshOptions::new(TargetSize::Vertices(600));
    let with = remesh_disk(&input, &options.clone().with_features(30.0)).unwrap();
    let without = remesh_disk(&input, &options).unwrap();
    let q = mesh_quality(&with.mesh, Some(&input)).unwrap();
    eprintln!("{q:?}\n{:?}", with.report);
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    assert_eq!(q.flipped_faces, Some(0));
    assert_eq!((q.genus, q.boundary_loops), (Some(0), 1));
    // Piecewise planar with its crease and corners kept: the output lies on the input.
    let h = q.hausdorff_percent.unwrap();
    assert!(h < 1e-9, "Hausdorff {h}% of the diagonal");
    // Every kept feature edge lies on the ridge, and together they run its whole length.
    assert!(!with.feature_edges.is_empty());
    for e in &with.feature_edges {
        for &v in e {
            let p = with.mesh.position(v as usize);
            assert!(p[0].abs() < 1e-12 && (p[2] - s).abs() < 1e-12, "{p:?}");
        }
    }
    let length: f64 = with
        .feature_edges
        .iter()
        .map(|e| {
            let (a, b) = (
                with.mesh.position(e[0] as usize),
                with.mesh.position(e[1] as usize),
            );
            (b[1] - a[1]).abs()
        })
        .sum();
    assert!((length - 2.0).abs() < 1e-9, "crease length {length}");
    // The crease's distance to the output: none with features, the fold cut off without.
    let (kept, cut) = (ridge_gap(&with.mesh, s), ridge_gap(&without.mesh, s));
    eprintln!("ridge gap with features {kept:e}, without {cut:e}");
    assert!(kept < 1e-12, "ridge gap {kept}");
    assert!(cut > 1e-3, "ridge gap without features {cut}");
}
