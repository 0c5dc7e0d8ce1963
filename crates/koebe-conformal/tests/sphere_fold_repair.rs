//! Fold repair of sphere maps: inward faces laid out again in a gnomonic chart.

use koebe_conformal::sphere::{
    bad_sphere_faces, flipped_faces, repair_sphere_folds, spherical_conformal_map, SphereOptions,
    SphereRefine,
};
use koebe_mesh::TriMesh;

/// A bumpy sphere made like a decimated model ([`koebe_testdata::sliver_sphere`]).
fn sliver_sphere(level: u32, flips: f64, pulls: f64, seed: u64) -> TriMesh {
    let (positions, triangles) = koebe_testdata::sliver_sphere(level, flips, pulls, seed);
    TriMesh::new(positions, triangles).unwrap()
}

fn norm(p: [f64; 3]) -> f64 {
    (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
}

/// Bad faces of the sphere map before and after its repair, and the moved vertex count, for
/// one refinement of the map of `mesh`; checks the repaired map.
fn repaired(mesh: &TriMesh, refine: SphereRefine) -> (usize, usize) {
    let map = spherical_conformal_map(mesh, &SphereOptions::new().with_refine(refine)).unwrap();
    println!("{refine:?}: {:?}", map.fold_repair);
    assert!(bad_sphere_faces(mesh, &map.positions).is_empty());
    assert_eq!(map.flipped_faces, 0);
    assert_eq!(flipped_faces(mesh.triangles(), &map.positions), 0);
    assert!(map.positions.iter().all(|&p| (norm(p) - 1.0).abs() < 1e-12));
    let r = &map.fold_repair;
    assert_eq!(r.moved_vertices, r.moved_vertex_ids.len());
    (r.bad_faces_before, r.bad_faces_after)
}

/// A sphere made like a decimated model (flipped edges: slivers; pulled vertices: tiny
/// triangles) maps with inward faces, 27 of 10242 without refinement and 6 after the conformal
/// one; the repair leaves none.
#[test]
fn a_sliver_sphere_maps_without_inward_faces() {
    let mesh = sliver_sphere(4, 0.3, 0.2, 3);
    for refine in [
        SphereRefine::None,
        SphereRefine::Conformal,
        SphereRefine::Angles,
    ] {
        let (before, after) = repaired(&mesh, refine);
        assert!(before > 0, "{refine:?}: the case no longer folds");
        assert_eq!(after, 0);
    }
}

/// Folds made by hand (vertices pushed past a neighbour) are undone, and only the vertices the
/// repair names move.
#[test]
fn the_repair_moves_only_the_vertices_it_names() {
    let (mut positions, triangles) = koebe_testdata::icosphere(3);
    let mesh = TriMesh::new(positions.clone(), triangles.clone()).unwrap();
    // Push two vertices on opposite sides past a neighbour.
    for (v, w) in [
        (triangles[7][0], triangles[7][1]),
        (triangles[500][0], triangles[500][2]),
    ] {
        let (p, q) = (positions[v as usize], positions[w as usize]);
        let y = [0, 1, 2].map(|k| q[k] + 0.6 * (q[k] - p[k]));
        positions[v as usize] = y.map(|x| x / norm(y));
    }
    let folded = positions.clone();
    let before = bad_sphere_faces(&mesh, &folded).len();
    assert!(before >= 2, "{before}");
    let report = repair_sphere_folds(&mesh, &mut positions).unwrap();
    println!("{report:?}");
    assert_eq!(report.bad_faces_before, before);
    assert_eq!(report.bad_faces_after, 0);
    assert!(bad_sphere_faces(&mesh, &positions).is_empty());
    assert!(!report.moved_vertex_ids.is_empty());
    for v in 0..positions.len() {
        let moved = report.moved_vertex_ids.contains(&(v as u32));
        assert_eq!(moved, positions[v] != folded[v], "vertex {v}");
        assert!((norm(positions[v]) - 1.0).abs() < 1e-12);
    }
    // A map without bad faces is left alone.
    let again = repair_sphere_folds(&mesh, &mut positions).unwrap();
    assert_eq!((again.bad_faces_before, again.moved_vertices), (0, 0));
}
