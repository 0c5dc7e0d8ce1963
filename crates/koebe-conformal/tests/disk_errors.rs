//! Disk maps refuse what they cannot map, naming what is wrong.

mod disk_support;

use disk_support::*;
use koebe_conformal::disk::{lscm_map, Pin};
use koebe_conformal::{disk_map, ConformalError, DiskBoundary, DiskMethod, DiskOptions};
use koebe_mesh::TriMesh;
use std::f64::consts::FRAC_PI_2;

const METHODS: [DiskMethod; 5] = DiskMethod::ALL;

#[test]
fn wrong_topology_says_what_is_needed_and_found() {
    // A closed octahedron and an annulus (the ring disk without its center fan).
    let (p, t) = koebe_testdata::octahedron();
    let octahedron = TriMesh::new(p, t).unwrap();
    let (p, t) = ring_disk(3, |_, _| 0.0);
    let ring: Vec<[u32; 3]> = t.into_iter().filter(|f| !f.contains(&0)).collect();
    // Vertex 0 is then isolated; drop it by shifting the indices.
    let annulus =
        TriMesh::from_planar(&p[1..], ring.iter().map(|f| f.map(|v| v - 1)).collect()).unwrap();
    for method in METHODS {
        let err = disk_map(&octahedron, &DiskOptions::new(method)).unwrap_err();
        assert!(matches!(err, ConformalError::Topology { .. }), "{err}");
        let message = err.to_string();
        assert!(message.starts_with("disk map needs"), "{message}");
        assert!(message.contains("genus 0, 0 boundary loops"), "{message}");
        let message = disk_map(&annulus, &DiskOptions::new(method))
            .unwrap_err()
            .to_string();
        assert!(message.contains("2 boundary loops"), "{message}");
    }
}

#[test]
fn bad_geometry_is_named() {
    let (mut p, t) = ring_disk(3, |_, _| 0.0);
    p[7][1] = f64::NAN;
    let mesh = planar(&p, &t);
    for method in METHODS {
        let err = disk_map(&mesh, &DiskOptions::new(method)).unwrap_err();
        assert_eq!(err, ConformalError::NonFiniteVertex { vertex: 7 });
    }
}

#[test]
fn unsupported_boundaries_and_bad_boundary_data_are_refused() {
    let (p, t) = ring_disk(4, |_, _| 0.0);
    let mesh = planar(&p, &t);
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Tutte).with_boundary(DiskBoundary::Free),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("Tutte does not support a free"),
        "{err}"
    );
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Scp).with_boundary(DiskBoundary::Disk),
    )
    .unwrap_err();
    assert!(matches!(err, ConformalError::InvalidArgument(_)), "{err}");
    // Three right angles sum to 3 pi / 2, not 2 pi.
    let first = 1 + 6 * (1 + 2 + 3);
    let angles = DiskBoundary::Angles(vec![
        (first, FRAC_PI_2),
        (first + 6, FRAC_PI_2),
        (first + 12, FRAC_PI_2),
    ]);
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(angles),
    )
    .unwrap_err();
    assert!(matches!(err, ConformalError::GaussBonnet { .. }), "{err}");
    // An interior vertex cannot carry a boundary angle or a polygon corner.
    let angles = DiskBoundary::Angles(vec![(3, FRAC_PI_2)]);
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(angles),
    )
    .unwrap_err();
    assert!(err.to_string().contains("vertex 3"), "{err}");
    let polygon = DiskBoundary::Polygon {
        points: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        corners: vec![first, 3, first + 12],
    };
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(polygon),
    )
    .unwrap_err();
    assert!(err.to_string().contains("vertex 3"), "{err}");
    // Corners out of loop order, and a clockwise polygon.
    let polygon = DiskBoundary::Polygon {
        points: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        corners: vec![first, first + 12, first + 6],
    };
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(polygon),
    )
    .unwrap_err();
    assert!(err.to_string().contains("loop order"), "{err}");
    let polygon = DiskBoundary::Polygon {
        points: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]],
        corners: vec![first, first + 6, first + 12],
    };
    let err = disk_map(
        &mesh,
        &DiskOptions::new(DiskMethod::Bff).with_boundary(polygon),
    )
    .unwrap_err();
    assert!(err.to_string().contains("counter-clockwise"), "{err}");
}

#[test]
fn bad_pins_are_named() {
    let (p, t) = ring_disk(3, |_, _| 0.0);
    let mesh = planar(&p, &t);
    let pin = |vertex| Pin {
        vertex,
        position: [vertex as f64, 0.0],
    };
    let err = lscm_map(&mesh, Some([pin(2), pin(1000)])).unwrap_err();
    assert!(err.to_string().contains("vertex 1000"), "{err}");
    let err = lscm_map(
        &mesh,
        Some([
            pin(2),
            Pin {
                vertex: 2,
                position: [5.0, 0.0],
            },
        ]),
    )
    .unwrap_err();
    assert!(err.to_string().contains("vertex 2"), "{err}");
}
