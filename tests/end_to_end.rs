//! Workspace-wide end-to-end tests through the `koebe` facade: file -> validated mesh -> topology ->
//! map -> distortion, as a library user would chain them.

use koebe::conformal::sphere::{spherical_conformal_map, SphereOptions};
use koebe::conformal::{disk_map, planar_distortion, DiskMethod, DiskOptions};
use koebe::mesh::io::read_mesh;
use koebe::mesh::topology::Topology;
use koebe::mesh::validate::validate;
use koebe_testdata::bundled;

#[test]
fn every_disk_method_maps_the_bundled_face_without_flips() {
    let loaded = read_mesh(&bundled("face/cfwen_face.off")).unwrap();
    let mesh = &loaded.mesh;
    assert!(validate(mesh, loaded.face_lines.as_deref()).is_empty());
    let topology = Topology::new(mesh).unwrap();
    assert_eq!(
        (topology.genus, topology.boundary_loop_count()),
        (Some(0), 1)
    );
    for method in DiskMethod::ALL {
        let map = disk_map(mesh, &DiskOptions::new(method)).unwrap();
        let d = planar_distortion(mesh, &map.uv).unwrap().report;
        assert_eq!(d.flipped_faces, 0, "{method:?}");
        // Free-boundary methods are near conformal on this smooth face scan; the fixed circle
        // boundary of the harmonic maps costs distortion.
        if matches!(method, DiskMethod::Lscm | DiskMethod::Scp | DiskMethod::Bff) {
            assert!(
                d.qc_distortion.mean < 1.04,
                "{method:?}: {}",
                d.qc_distortion.mean
            );
        }
    }
}

#[test]
fn the_bundled_bunny_maps_to_the_sphere_without_flips() {
    let mesh = read_mesh(&bundled("meshes/potpourri3d_bunny_small.ply"))
        .unwrap()
        .mesh;
    let map = spherical_conformal_map(&mesh, &SphereOptions::default()).unwrap();
    assert_eq!(map.flipped_faces, 0);
    assert!(map.centroid_norm < 1e-9, "{}", map.centroid_norm);
    for p in &map.positions {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 1.0).abs() < 1e-12);
    }
}

#[test]
fn wrong_topology_is_refused_with_what_the_map_needs() {
    let torus = read_mesh(&bundled("meshes/odedstein_torus.obj"))
        .unwrap()
        .mesh;
    let err = disk_map(&torus, &DiskOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("genus 0") && err.contains("genus 1"), "{err}");
    let disk = read_mesh(&bundled("meshes/gc_cat_head.obj")).unwrap().mesh;
    let err = spherical_conformal_map(&disk, &SphereOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("closed genus-0"), "{err}");
}
