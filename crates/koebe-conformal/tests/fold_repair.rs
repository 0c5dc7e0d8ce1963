//! Fold repair: the faces a disk map flips on meshes with slivers are laid out again by a convex
//! combination map of the region around them, the rest untouched.

mod disk_support;

use disk_support::*;
use koebe_conformal::fold_repair::{bad_faces, repair_folds};
use koebe_conformal::{disk_map, planar_distortion, DiskBoundary, DiskMethod, DiskOptions};
use koebe_mesh::TriMesh;

/// A grid disk of `n` cells a side on a bumpy height field, with every `every`-th interior vertex
/// pushed most of the way (`fraction`) onto the midpoint of the opposite edge of one of its
/// faces: a sliver with an angle near pi, whose cotangent weight is large and negative.
fn sliver_grid(n: usize, every: usize, fraction: f64) -> TriMesh {
    let (mut points, triangles) = unit_square_grid(n);
    let boundary = |p: [f64; 2]| p[0] == 0.0 || p[1] == 0.0 || p[0] == 1.0 || p[1] == 1.0;
    for v in (0..points.len()).step_by(every) {
        if boundary(points[v]) {
            continue;
        }
        let t = triangles.iter().find(|t| t.contains(&(v as u32))).unwrap();
        let others: Vec<usize> = t.iter().map(|&w| w as usize).filter(|&w| w != v).collect();
        let (a, b) = (points[others[0]], points[others[1]]);
        let target = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let p = points[v];
        points[v] = [
            p[0] + fraction * (target[0] - p[0]),
            p[1] + fraction * (target[1] - p[1]),
        ];
    }
    let positions = points
        .iter()
        .map(|p| [p[0], p[1], 0.35 * (5.0 * p[0]).sin() * (4.0 * p[1]).cos()])
        .collect();
    TriMesh::new(positions, triangles).unwrap()
}

#[test]
fn harmonic_maps_with_slivers_are_repaired_to_zero_flips() {
    let mesh = sliver_grid(24, 5, 0.995);
    for opts in [
        DiskOptions::new(DiskMethod::Harmonic),
        DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Disk),
    ] {
        let raw = disk_map(&mesh, &opts.clone().with_fold_repair(false)).unwrap();
        let before = planar_distortion(&mesh, &raw.uv).unwrap().report;
        assert!(
            before.flipped_faces > 0,
            "{:?}: the test needs folds",
            opts.method
        );
        assert!(!before.bijective);
        let map = disk_map(&mesh, &opts).unwrap();
        let after = planar_distortion(&mesh, &map.uv).unwrap().report;
        let r = map.fold_repair;
        assert_eq!(after.flipped_faces, 0, "{:?} {r:?}", opts.method);
        assert!(after.bijective, "{:?} {after:?}", opts.method);
        assert_eq!(r.bad_faces_after, 0);
        assert_eq!(r.bad_faces_before, bad_faces(&mesh, &raw.uv).len());
        assert!(r.bad_faces_before >= before.flipped_faces);
        // A region around the folds, not the whole interior.
        assert!(!r.whole_interior, "{r:?}");
        assert!(
            r.moved_vertices > 0 && r.moved_vertices < mesh.vertex_count(),
            "{r:?}"
        );
        // Only the region moved: every other vertex is where the method put it, bit for bit.
        let unmoved = (0..mesh.vertex_count())
            .filter(|&v| raw.uv[v] == map.uv[v])
            .count();
        assert_eq!(unmoved, mesh.vertex_count() - r.moved_vertices);
    }
}

#[test]
fn a_map_without_folds_is_left_alone() {
    let mesh = sliver_grid(12, 1000, 0.0);
    let map = disk_map(&mesh, &DiskOptions::new(DiskMethod::Harmonic)).unwrap();
    assert_eq!(map.fold_repair, Default::default());
    let mut uv = map.uv.clone();
    let r = repair_folds(&mesh, &mut uv).unwrap();
    assert_eq!((r.bad_faces_before, r.moved_vertices), (0, 0));
    assert_eq!(uv, map.uv);
}

#[test]
fn a_fold_made_by_hand_is_undone_inside_a_fixed_boundary() {
    // The identity map of a planar grid with two interior vertices thrown across their stars:
    // the repair puts them back inside, and the boundary does not move.
    let n = 10;
    let (points, triangles) = unit_square_grid(n);
    let mesh = planar(&points, &triangles);
    let mut uv = points.clone();
    let id = |i: usize, j: usize| j * (n + 1) + i;
    uv[id(3, 3)] = [0.62, 0.55];
    uv[id(7, 6)] = [0.2, 0.9];
    let bad = bad_faces(&mesh, &uv).len();
    assert!(bad > 0);
    let r = repair_folds(&mesh, &mut uv).unwrap();
    assert_eq!(r.bad_faces_before, bad);
    assert_eq!(r.bad_faces_after, 0, "{r:?}");
    let d = planar_distortion(&mesh, &uv).unwrap().report;
    assert!(d.bijective, "{d:?}");
    for v in 0..points.len() {
        let p = points[v];
        if p[0] == 0.0 || p[1] == 0.0 || p[0] == 1.0 || p[1] == 1.0 {
            assert_eq!(uv[v], p);
        }
    }
}

#[test]
#[ignore = "extended data: needs KOEBE_DATA (bff_maze.obj)"]
fn the_maze_onto_the_disk_falls_back_to_the_nearest_bijective_map() {
    // BFF onto the disk: the maze's conformal factor spans so many orders of magnitude that its
    // boundary on the circle is not simple in double precision and no interior repair can undo
    // the folds; the map returned is the harmonic one with the boundary by arc length.
    let path = koebe_testdata::extended("meshes/bff_maze.obj");
    let mesh = koebe_mesh::io::read_mesh(&path).unwrap().mesh;
    let opts = DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Disk);
    let raw = disk_map(&mesh, &opts.clone().with_fold_repair(false)).unwrap();
    assert!(
        planar_distortion(&mesh, &raw.uv)
            .unwrap()
            .report
            .flipped_faces
            > 1000
    );
    let map = disk_map(&mesh, &opts).unwrap();
    assert_eq!(map.fallback_from, Some(DiskMethod::Bff));
    assert_eq!(map.method, DiskMethod::Harmonic);
    let d = planar_distortion(&mesh, &map.uv).unwrap().report;
    assert_eq!(d.flipped_faces, 0);
    assert!(d.bijective, "{d:?}");
}

/// A fold next to a re-entrant corner of the fixed boundary: an L-shaped grid (the unit square
/// minus its upper-right quarter) with the vertex at the inner corner's diagonal neighbour
/// thrown across the corner. A ring region there is bounded by a non-convex polygon; the kernel
/// step puts the star back in order.
#[test]
fn a_fold_at_a_reentrant_corner_is_untangled() {
    let n = 10;
    let (points, triangles) = unit_square_grid(n);
    let h = 1.0 / n as f64;
    let keep = |t: &[u32; 3]| {
        let c = [0, 1].map(|k| t.iter().map(|&v| points[v as usize][k]).sum::<f64>() / 3.0);
        !(c[0] > 0.5 && c[1] > 0.5)
    };
    let triangles: Vec<[u32; 3]> = triangles.into_iter().filter(keep).collect();
    let mesh = koebe_mesh::repair::remove_unreferenced_vertices(&planar(&points, &triangles)).0;
    let mut uv: Vec<[f64; 2]> = mesh.positions().iter().map(|p| [p[0], p[1]]).collect();
    let inner = uv
        .iter()
        .position(|p| (p[0] - (0.5 - h)).abs() < 1e-12 && (p[1] - (0.5 - h)).abs() < 1e-12)
        .unwrap();
    uv[inner] = [0.5 + 0.5 * h, 0.5 + 0.5 * h];
    let before = uv.clone();
    assert!(!bad_faces(&mesh, &uv).is_empty());
    let r = repair_folds(&mesh, &mut uv).unwrap();
    assert_eq!(r.bad_faces_after, 0, "{r:?}");
    assert!(planar_distortion(&mesh, &uv).unwrap().report.bijective);
    // Only the thrown vertex and its free neighbours may move; the rest stays.
    let star: Vec<usize> = mesh
        .triangles()
        .iter()
        .filter(|t| t.contains(&(inner as u32)))
        .flat_map(|t| t.iter().map(|&v| v as usize))
        .collect();
    assert!(
        r.moved_vertices >= 1 && r.moved_vertices <= star.len(),
        "{r:?}"
    );
    for v in (0..uv.len()).filter(|v| !star.contains(v)) {
        assert_eq!(uv[v], before[v]);
    }
}

/// A fold the repair cannot undo (a face whose three vertices are fixed on one line) is left as
/// it was: no other face is flipped by the attempt, and nothing moves.
#[test]
fn an_unrepairable_fold_leaves_the_map_as_it_was() {
    // A fan of four triangles around the origin, the outer ones on the boundary; the boundary
    // vertices 1, 2, 3 lie on one line, so face [1, 2, 3] (an ear) is degenerate whatever the
    // interior does.
    let points = vec![
        [0.0, 0.0],
        [1.0, -1.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [-1.0, 1.0],
        [-1.0, -1.0],
    ];
    let triangles = vec![[1, 2, 3], [0, 1, 3], [0, 3, 4], [0, 4, 5], [0, 5, 1]];
    let mesh = planar(&points, &triangles);
    let mut uv = points.clone();
    let bad = bad_faces(&mesh, &uv);
    assert_eq!(bad, vec![0]);
    let r = repair_folds(&mesh, &mut uv).unwrap();
    assert_eq!((r.bad_faces_before, r.bad_faces_after), (1, 1), "{r:?}");
    assert_eq!(bad_faces(&mesh, &uv), vec![0]);
    assert_eq!(uv[0], points[0]);
}
