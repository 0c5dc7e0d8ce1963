//! Disks with zero-area faces (vertices at one point, as in scans) map through intrinsic
//! mollification of the edge lengths, with zero flipped faces and the amount reported.

mod disk_support;

use disk_support::*;
use koebe_conformal::{
    disk_map, planar_distortion, ConformalError, DiskBoundary, DiskMethod, DiskOptions,
};
use koebe_mesh::TriMesh;

/// The grid disk of `n` cells a side lifted onto a smooth bump, with each vertex of `collapse`
/// moved onto the vertex right of it (column + 1): the two faces at that edge get zero area (one
/// face at a boundary edge).
fn collapsed_grid(n: usize, collapse: &[(usize, usize)]) -> (TriMesh, usize) {
    let (points, triangles) = unit_square_grid(n);
    let id = |i: usize, j: usize| j * (n + 1) + i;
    let mut positions: Vec<[f64; 3]> = points
        .iter()
        .map(|p| [p[0], p[1], 0.25 * (2.0 * p[0]).sin() * (3.0 * p[1]).cos()])
        .collect();
    for &(i, j) in collapse {
        positions[id(i, j)] = positions[id(i + 1, j)];
    }
    let mesh = TriMesh::new(positions, triangles).unwrap();
    let zero = koebe_mesh::geometry::face_areas(&mesh)
        .iter()
        .filter(|&&a| a == 0.0)
        .count();
    (mesh, zero)
}

fn options(method: DiskMethod) -> Vec<DiskOptions> {
    let base = DiskOptions::new(method);
    match method {
        DiskMethod::Bff => vec![base.clone(), base.with_boundary(DiskBoundary::Disk)],
        _ => vec![base],
    }
}

#[test]
fn a_disk_with_coincident_vertices_maps_without_flips_by_every_method() {
    // Three interior pairs and one boundary pair at one point: 2 + 2 + 2 + 1 zero-area faces.
    let (mesh, zero) = collapsed_grid(16, &[(4, 5), (9, 9), (11, 3), (7, 0)]);
    assert_eq!(zero, 7);
    let mean_edge = 1.0 / 16.0;
    for method in DiskMethod::ALL {
        for opts in options(method) {
            let map = disk_map(&mesh, &opts).unwrap_or_else(|e| panic!("{method:?}: {e}"));
            // The collapsed edges (length 0) are the shortest margins: delta = epsilon, about
            // 1e-5 of the mean edge length.
            assert!(map.mollification > 0.0, "{method:?}");
            assert!(
                map.mollification < 2e-5 * mean_edge,
                "{method:?}: {}",
                map.mollification
            );
            assert_eq!(map.mollified_faces, zero, "{method:?}");
            let d = planar_distortion(&mesh, &map.uv).unwrap().report;
            assert_eq!(d.zero_area_source_faces, zero);
            assert_eq!(d.flipped_faces, 0, "{method:?} {d:?}");
            assert!(d.bijective, "{method:?} {d:?}");
            assert!(d.qc_distortion.max.is_finite(), "{method:?} {d:?}");
            assert!(map.uv.iter().all(|p| p[0].is_finite() && p[1].is_finite()));
        }
    }
}

#[test]
fn the_mollified_map_is_close_to_the_map_of_the_mesh_before_the_collapse() {
    // Collapsing one short interior edge changes the harmonic map only near it: far from it the
    // images agree with those of the intact mesh to the size of the perturbation.
    let n = 16;
    let (intact, _) = collapsed_grid(n, &[]);
    let (collapsed, zero) = collapsed_grid(n, &[(8, 8)]);
    assert_eq!(zero, 2);
    let opts = DiskOptions::new(DiskMethod::Harmonic);
    let a = disk_map(&intact, &opts).unwrap();
    let b = disk_map(&collapsed, &opts).unwrap();
    assert_eq!(a.mollification, 0.0);
    assert_eq!(a.mollified_faces, 0);
    let far = max_distance(
        &a.uv[..(n + 1) * 3], // the bottom three rows, far from row 8
        &b.uv[..(n + 1) * 3],
    );
    assert!(far < 0.02, "{far}");
}

#[test]
fn a_mesh_without_zero_area_faces_is_not_mollified() {
    let (mesh, zero) = collapsed_grid(12, &[]);
    assert_eq!(zero, 0);
    for method in [DiskMethod::Harmonic, DiskMethod::Lscm, DiskMethod::Bff] {
        let map = disk_map(&mesh, &DiskOptions::new(method)).unwrap();
        assert_eq!(map.mollification, 0.0);
        assert_eq!(map.mollified_faces, 0);
    }
}

#[test]
fn a_disk_with_flat_caps_maps_without_flips_by_the_harmonic_maps() {
    // Interior vertices moved onto the midpoint of the opposite edge of one of their faces: that
    // face has three collinear vertices (a cap, angle pi); the grid is planar, so the midpoints
    // are exact.
    let n = 16;
    let (mut points, triangles) = unit_square_grid(n);
    let id = |i: usize, j: usize| j * (n + 1) + i;
    for (i, j) in [(5, 5), (10, 7), (7, 11)] {
        let v = id(i, j) as u32;
        let t = triangles.iter().find(|t| t.contains(&v)).unwrap();
        let [a, b] = [0, 1, 2]
            .map(|c| t[c])
            .into_iter()
            .filter(|&w| w != v)
            .collect::<Vec<_>>()[..]
        else {
            unreachable!()
        };
        let (pa, pb) = (points[a as usize], points[b as usize]);
        points[v as usize] = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
    }
    let mesh = planar(&points, &triangles);
    let zero = koebe_mesh::geometry::face_areas(&mesh)
        .iter()
        .filter(|&&a| a == 0.0)
        .count();
    // The face at each moved vertex, and where the vertex lands on a grid line also its
    // neighbour along that line.
    assert!(zero >= 3, "{zero}");
    for method in [
        DiskMethod::Tutte,
        DiskMethod::Harmonic,
        DiskMethod::Lscm,
        DiskMethod::Bff,
    ] {
        let map = disk_map(&mesh, &DiskOptions::new(method)).unwrap();
        assert!(map.mollification > 0.0);
        let d = planar_distortion(&mesh, &map.uv).unwrap().report;
        assert_eq!(d.zero_area_source_faces, zero);
        assert_eq!(d.flipped_faces, 0, "{method:?} {d:?}");
        assert!(d.bijective, "{method:?} {d:?}");
    }
}

#[test]
fn a_disk_that_mollification_cannot_give_area_is_refused_naming_a_face() {
    // A triangle with its three corners at one point (every length 0: no margin to mollify
    // with), a triangle on a line, and the grid disk squashed onto the x axis: the mollified
    // metric of the last two has area, their own embedding none.
    let point = TriMesh::new(vec![[0.5, 0.5, 0.5]; 3], vec![[0, 1, 2]]).unwrap();
    let line = TriMesh::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let (points, triangles) = unit_square_grid(6);
    let squashed: Vec<[f64; 2]> = points.iter().map(|p| [p[0] + 0.3 * p[1], 0.0]).collect();
    let squashed = planar(&squashed, &triangles);
    for (name, mesh) in [("point", &point), ("line", &line), ("squashed", &squashed)] {
        for method in DiskMethod::ALL {
            for opts in options(method) {
                let err = disk_map(mesh, &opts).unwrap_err();
                assert_eq!(
                    err,
                    ConformalError::DegenerateFace { face: 0 },
                    "{name} {method:?}: {err}"
                );
                assert!(err.to_string().contains("koebe repair"), "{err}");
            }
        }
    }
}
