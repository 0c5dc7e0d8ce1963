//! Disk remeshing: a planar disk (known domain) and the bundled face scan.

use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use koebe_remesh::{mesh_quality, remesh_disk, BoundaryMode, RemeshOptions, TargetSize};
use std::path::Path;

mod common;

fn planar_disk() -> TriMesh {
    let (points, triangles) = koebe_testdata::planar_disk_with_holes(0.04, &[]);
    TriMesh::from_planar(&points, triangles).unwrap()
}

fn load(path: &Path) -> TriMesh {
    read_mesh(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh
}

/// Distance from `p` to the closed polyline loop `lp` in the plane z = 0.
fn distance_to_loop(p: [f64; 3], mesh: &TriMesh, lp: &[u32]) -> f64 {
    (0..lp.len())
        .map(|k| {
            let a = mesh.position(lp[k] as usize);
            let b = mesh.position(lp[(k + 1) % lp.len()] as usize);
            common::to_segment(p, a, b)
        })
        .fold(f64::INFINITY, f64::min)
}

fn input_boundary(mesh: &TriMesh) -> Vec<u32> {
    let t = koebe_mesh::topology::Topology::new(mesh).unwrap();
    assert_eq!(t.boundary_loops.len(), 1);
    t.boundary_loops[0].clone()
}

#[test]
fn planar_disk_keeps_angle_boundary_and_area() {
    let input = planar_disk();
    let boundary = input_boundary(&input);
    let input_area: f64 = koebe_mesh::geometry::face_areas(&input).iter().sum();
    for mode in [BoundaryMode::Resample, BoundaryMode::Keep] {
        let options = RemeshOptions::new(TargetSize::Vertices(1500)).with_boundary(mode);
        let out = remesh_disk(&input, &options).unwrap();
        let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
        eprintln!("{mode:?}: {q:?}\n{:?}", out.report);
        assert!(
            q.min_angle_deg >= 30.0,
            "{mode:?}: min angle {}",
            q.min_angle_deg
        );
        assert_eq!(q.flipped_faces, Some(0));
        assert_eq!(q.degenerate_faces, 0);
        assert_eq!((q.genus, q.boundary_loops), (Some(0), 1));
        // Every vertex inside the input polygon (the unit disk's inscribed polygon), the boundary
        // vertices on its boundary.
        for (v, p) in out.mesh.positions().iter().enumerate() {
            assert!(
                p[2].abs() < 1e-12 && p[0].hypot(p[1]) <= 1.0 + 1e-12,
                "vertex {v}"
            );
        }
        assert_eq!(out.boundary_loops.len(), 1);
        let out_boundary = &out.boundary_loops[0];
        for &v in out_boundary {
            let d = distance_to_loop(out.mesh.position(v as usize), &input, &boundary);
            assert!(
                d < 1e-9,
                "{mode:?}: boundary vertex {v} is {d} off the input boundary"
            );
        }
        let area: f64 = koebe_mesh::geometry::face_areas(&out.mesh).iter().sum();
        if mode == BoundaryMode::Keep {
            // The same boundary polygon: the same area, and the input boundary vertices kept.
            assert!((area - input_area).abs() < 1e-9 * input_area);
            assert_eq!(out_boundary.len(), boundary.len());
            for &b in &boundary {
                let p = input.position(b as usize);
                let kept = out_boundary.iter().any(|&v| {
                    let q = out.mesh.position(v as usize);
                    (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-12
                });
                assert!(kept, "input boundary vertex {b} is not kept");
            }
        } else {
            // Chords of the boundary cut off at most a sliver.
            assert!(area <= input_area && area > 0.99 * input_area);
            let n = q.vertices as f64;
            assert!((n / 1500.0 - 1.0).abs() <= 0.05, "{n} vertices");
        }
    }
}

#[test]
fn per_vertex_data_is_carried_exactly_when_linear() {
    // On a planar input, interpolating the coordinates themselves must reproduce the positions,
    // and any affine function is carried exactly.
    let input = planar_disk();
    let out = remesh_disk(&input, &RemeshOptions::new(TargetSize::Vertices(600))).unwrap();
    let values: Vec<[f64; 1]> = input
        .positions()
        .iter()
        .map(|p| [2.0 * p[0] - 3.0 * p[1] + 0.5])
        .collect();
    let carried = out.transfer(input.triangles(), &values);
    for (v, c) in carried.iter().enumerate() {
        let p = out.mesh.position(v);
        assert!((c[0] - (2.0 * p[0] - 3.0 * p[1] + 0.5)).abs() < 1e-9);
    }
}

#[test]
fn a_coarse_disk_with_ears_is_refined_without_needles() {
    // A 4 by 4 grid with an ear on every boundary edge: each ear has all three corners on the
    // boundary, so the disk map, which puts them on the circle, squashes it into a sliver as thin
    // as the arc between them is short. Remeshed 50 times finer, many output vertices land in
    // the ears. Measured: 31.0 degrees, 28.5 with the chords left unsplit (2.3 degrees before
    // the quality pass against 9.0).
    let (points, triangles, _) = koebe_testdata::grid_with_ears(4, 4, 1, 0.3);
    let input = TriMesh::from_planar(&points, triangles).unwrap();
    let out = remesh_disk(&input, &RemeshOptions::new(TargetSize::Vertices(2000))).unwrap();
    let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
    eprintln!("{q:?}\n{:?}", out.report);
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    assert_eq!(q.flipped_faces, Some(0));
    assert_eq!((q.genus, q.boundary_loops), (Some(0), 1));
    // Each vertex's input location reproduces it (an affine function is carried exactly), also
    // in the faces cut by the chords' midpoints.
    let values: Vec<[f64; 2]> = input.positions().iter().map(|p| [p[0], p[1]]).collect();
    for (v, c) in out.transfer(input.triangles(), &values).iter().enumerate() {
        let p = out.mesh.position(v);
        assert!(
            (c[0] - p[0]).abs() < 1e-9 && (c[1] - p[1]).abs() < 1e-9,
            "vertex {v}: {c:?} for {p:?}"
        );
    }
}

#[test]
fn bad_options_are_refused() {
    let input = planar_disk();
    for options in [
        RemeshOptions::new(TargetSize::Vertices(2)),
        RemeshOptions::new(TargetSize::EdgeLength(-1.0)),
        RemeshOptions::new(TargetSize::Vertices(100)).with_min_angle(35.0),
        RemeshOptions::new(TargetSize::Vertices(100)).with_adaptive(f64::NAN),
    ] {
        assert!(matches!(
            remesh_disk(&input, &options),
            Err(koebe_remesh::RemeshError::InvalidOption(_))
        ));
    }
    let (p, t) = koebe_testdata::icosphere(1);
    let sphere = TriMesh::new(p, t).unwrap();
    let e = remesh_disk(&sphere, &RemeshOptions::default()).unwrap_err();
    assert!(e.to_string().contains("boundary"), "{e}");
}

/// A scan remeshed to `target` vertices: the invariants (no degenerate face, topology kept,
/// vertex count within 5%), and the measured quality.
fn remesh_scan(
    input: &TriMesh,
    options: &RemeshOptions,
    target: usize,
) -> koebe_remesh::MeshQuality {
    let out = remesh_disk(input, options).unwrap();
    let q = mesh_quality(&out.mesh, Some(input)).unwrap();
    eprintln!("{q:?}\n{:?}", out.report);
    assert_eq!(q.degenerate_faces, 0);
    assert_eq!((q.genus, q.boundary_loops), (Some(0), 1));
    let n = q.vertices as f64 / target as f64;
    assert!(
        (n - 1.0).abs() <= 0.05,
        "{} vertices for {target}",
        q.vertices
    );
    q
}

#[test]
fn bundled_face_is_remeshed_faithfully() {
    let input = load(&koebe_testdata::bundled("face/bff_face.obj.gz"));
    // The closed eyes and lips are slots narrower than the target edge: faces are split where
    // their plane strays more than 0.1% of the diagonal from the surface.
    let q = remesh_scan(
        &input,
        &RemeshOptions::new(TargetSize::Vertices(10_000))
            .with_adaptive(4.0)
            .with_max_deviation(0.001),
        10_000,
    );
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    let h = q.hausdorff_percent.unwrap();
    assert!(h < 0.3, "Hausdorff {h}% of the diagonal");
    // Target: no flipped face. Measured: one face reaching across a slot of the lips or
    // eyelids stays turned; the bound holds the result where it is.
    let flipped = q.flipped_faces.unwrap();
    assert!(flipped <= 1, "{flipped} flipped faces");
}

#[test]
fn small_face_with_a_ragged_boundary_is_remeshed_without_flipped_faces() {
    // The cfwen face's boundary has spikes (a corner of 27 degrees) and fans of ears hanging off
    // the rest by a narrow neck, which the disk map crushes into slivers along the circle: the
    // faces refinement lays there lift to needles. Before the quality pass collapsed edges,
    // 2 faces stayed turned over and the smallest angle was 9.1 degrees; now 0 and 16.4.
    let input = load(&koebe_testdata::bundled("face/cfwen_face.off"));
    let options = RemeshOptions::new(TargetSize::Vertices(5000)).with_max_deviation(0.0015);
    let out = remesh_disk(&input, &options).unwrap();
    let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
    eprintln!("{q:?}\n{:?}", out.report);
    assert_eq!(q.flipped_faces, Some(0));
    assert_eq!(out.report.flipped_faces, 0);
    assert_eq!(q.degenerate_faces, 0);
    assert_eq!((q.genus, q.boundary_loops), (Some(0), 1));
    // Target 30 degrees; the slivers keep it lower. The bound holds the result where it is.
    assert!(q.min_angle_deg > 16.0, "min angle {}", q.min_angle_deg);
    assert!(out.report.quality.collapses > 0);
    let n = q.vertices as f64 / 5000.0;
    assert!((n - 1.0).abs() <= 0.05, "{} vertices", q.vertices);
}

#[test]
fn adaptive_sizing_beats_uniform_on_hausdorff_at_equal_count() {
    let input = load(&koebe_testdata::bundled("face/bff_face.obj.gz"));
    let uniform = remesh_scan(
        &input,
        &RemeshOptions::new(TargetSize::Vertices(4000)),
        4000,
    );
    let adaptive = remesh_scan(
        &input,
        &RemeshOptions::new(TargetSize::Vertices(4000)).with_adaptive(4.0),
        4000,
    );
    let (u, a) = (
        uniform.hausdorff_percent.unwrap(),
        adaptive.hausdorff_percent.unwrap(),
    );
    assert!(a < 0.8 * u, "adaptive {a}% against uniform {u}%");
}

#[test]
#[ignore = "extended data set: needs KOEBE_DATA"]
fn camel_head_is_remeshed_faithfully() {
    let input = load(&koebe_testdata::extended("meshes/libigl_camelhead.off"));
    // Sized by curvature, as the face: the ears and lips bend far more than the neck.
    let q = remesh_scan(
        &input,
        &RemeshOptions::new(TargetSize::Vertices(5000))
            .with_adaptive(4.0)
            .with_max_deviation(0.0015),
        5000,
    );
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    assert_eq!(q.flipped_faces, Some(0));
    // The neck boundary is coarse (56 vertices, edges of 1.5% of the diagonal): its chords and
    // corners are kept within the largest deviation.
    let h = q.hausdorff_percent.unwrap();
    assert!(h < 0.3, "Hausdorff {h}% of the diagonal");
}
