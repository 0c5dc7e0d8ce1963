//! Polygonal boundaries (BFF onto a rectangle) on disks with ears along the sides: the faces an
//! ear's dividing edge cuts off need the edge split before the map.

use koebe_conformal::sides::{split_circle_ears, split_polygon_sides};
use koebe_conformal::{disk_map, planar_distortion, DiskBoundary, DiskMethod, DiskOptions};
use koebe_mesh::TriMesh;
use std::f64::consts::FRAC_PI_2;

#[test]
fn bff_onto_a_rectangle_gives_the_ears_room_once_their_edges_are_split() {
    let (points, triangles, corners) = koebe_testdata::grid_with_ears(12, 7, 2, 0.3);
    let mesh = TriMesh::from_planar(&points, triangles).unwrap();
    let boundary = DiskBoundary::Angles(corners.iter().map(|&v| (v as usize, FRAC_PI_2)).collect());
    let options = DiskOptions::new(DiskMethod::Bff).with_boundary(boundary.clone());
    // On the input each ear is laid flat on its side: bad faces the repair cannot reach.
    let raw = disk_map(&mesh, &options).unwrap();
    let d = planar_distortion(&mesh, &raw.uv).unwrap().report;
    println!(
        "input: {} flipped, {} degenerate",
        d.flipped_faces, d.degenerate_faces
    );
    assert!(d.flipped_faces + d.degenerate_faces > 0);
    assert!(!d.bijective);
    let split = split_polygon_sides(&mesh, &boundary).unwrap().unwrap();
    // One split per ear: 6 + 4 + 6 + 4 of them.
    assert_eq!(split.vertex_count(), mesh.vertex_count() + 20);
    assert_eq!(&split.positions()[..mesh.vertex_count()], mesh.positions());
    let map = disk_map(&split, &options).unwrap();
    let d = planar_distortion(&split, &map.uv).unwrap().report;
    println!("split: {d:?}");
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective);
    // A free boundary has no sides to split.
    assert!(split_polygon_sides(&mesh, &DiskBoundary::Free)
        .unwrap()
        .is_none());
}

/// BFF onto the unit disk opens a square's corners to straight angles: a corner that is an ear
/// (one face) collapses with it, unless the ear's third edge is split first, after which its
/// two faces share the corner's angle and stay well shaped (qc max reported).
#[test]
fn bff_onto_the_disk_keeps_the_ears_at_a_squares_corners_well_shaped() {
    // Every cell cut along the same diagonal: the corners (1, 0) and (0, 1) are ears.
    let (points, _) = koebe_testdata::unit_square_grid(24);
    let triangles = koebe_testdata::grid_triangles(24, 24, koebe_testdata::Diagonals::Same);
    let mesh = TriMesh::from_planar(&points, triangles).unwrap();
    let options = DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Disk);
    let raw = disk_map(&mesh, &options).unwrap();
    let before = planar_distortion(&mesh, &raw.uv).unwrap().report;
    let split = split_circle_ears(&mesh).unwrap().unwrap();
    assert_eq!(split.vertex_count(), mesh.vertex_count() + 2);
    assert_eq!(&split.positions()[..mesh.vertex_count()], mesh.positions());
    let map = disk_map(&split, &options).unwrap();
    let after = planar_distortion(&split, &map.uv).unwrap().report;
    println!(
        "qc max {} -> {}, mean {} -> {}",
        before.qc_distortion.max,
        after.qc_distortion.max,
        before.qc_distortion.mean,
        after.qc_distortion.mean
    );
    assert!(before.qc_distortion.max > 20.0, "{before:?}");
    assert!(after.qc_distortion.max < 3.0, "{after:?}");
    assert!(after.bijective);
    // Every boundary vertex on the unit circle.
    let topology = koebe_mesh::topology::Topology::new(&split).unwrap();
    for &v in &topology.boundary_loops[0] {
        let p = map.uv[v as usize];
        assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-9, "{v}: {p:?}");
    }
}
