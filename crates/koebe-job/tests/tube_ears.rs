//! The tube rectangle on a tube with ears on its loops: each loop becomes a straight side, so
//! the ears' edges are split before the map.

use koebe_conformal::annulus::{annulus_map, AnnulusOptions};
use koebe_conformal::planar_distortion;
use koebe_job::reports::tube_rectangle;
use koebe_mesh::TriMesh;

#[test]
fn ears_on_the_loops_of_a_tube_are_split_before_its_rectangle_map() {
    let outer = 2 * 40;
    let (p, t) = koebe_testdata::planar_annulus_with_ears(
        40,
        &[0.4, 0.6, 1.0],
        &[[3, 4], [outer, outer + 1], [outer + 20, outer + 21]],
    );
    let mesh = TriMesh::from_planar(&p, t).unwrap();
    // Without the split the logarithm of the annulus map lays each ear flat on its side.
    let annulus = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let raw = planar_distortion(&annulus.cut.mesh, &annulus.log_polar)
        .unwrap()
        .report;
    assert!(raw.degenerate_faces >= 3, "{raw:?}");
    let tube = tube_rectangle(&mesh).unwrap();
    assert_eq!(tube.split_edges, 3);
    let d = planar_distortion(&tube.mesh, &tube.uv).unwrap().report;
    println!("tube: {d:?}");
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective);
}
