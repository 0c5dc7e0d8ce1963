//! Polygonal boundaries (BFF onto a rectangle) on disks with ears along the sides: the faces an
//! ear's dividing edge cuts off need the edge split before the map.

use koebe_conformal::sides::split_polygon_sides;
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
