//! Closed surfaces remeshed through charts: a genus-0 mesh as two hemispheres of its sphere map,
//! a torus through its cut graph; watertight, with the input's genus.

use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use koebe_remesh::{mesh_quality, remesh_surface, ChartLayout, RemeshOptions, TargetSize};

fn load(name: &str) -> TriMesh {
    let path = koebe_testdata::bundled(name);
    read_mesh(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh
}

/// Remeshes `name` to `target` vertices and checks what holds on every closed surface: no
/// boundary, every edge shared by two faces, the genus kept, the count within 5%, no degenerate
/// face; returns the measures.
fn remesh_closed(
    name: &str,
    target: usize,
    genus: i64,
    layout: ChartLayout,
) -> koebe_remesh::MeshQuality {
    let input = load(name);
    let out = remesh_surface(&input, &RemeshOptions::new(TargetSize::Vertices(target))).unwrap();
    let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
    eprintln!("{name}: {q:?}\n{:?}", out.report);
    assert_eq!(out.report.layout, layout);
    let t = koebe_mesh::topology::Topology::new(&out.mesh).unwrap();
    assert!(t.manifold && t.is_closed(), "{name}: {}", t.describe());
    assert_eq!(t.components, 1);
    assert_eq!(q.genus, Some(genus));
    assert_eq!(q.boundary_loops, 0);
    assert_eq!(q.degenerate_faces, 0);
    let n = q.vertices as f64 / target as f64;
    assert!((n - 1.0).abs() <= 0.05, "{name}: {} vertices", q.vertices);
    q
}

#[test]
fn closed_genus_zero_mesh_is_remeshed_watertight() {
    let q = remesh_closed("meshes/c3d_spot.obj.gz", 3000, 0, ChartLayout::Hemispheres);
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    assert_eq!(q.flipped_faces, Some(0));
}

#[test]
fn torus_is_remeshed_watertight_with_its_genus() {
    let q = remesh_closed("meshes/odedstein_torus.obj", 2000, 1, ChartLayout::CutGraph);
    assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
    assert_eq!(q.flipped_faces, Some(0));
}

#[test]
#[ignore = "extended data set: needs KOEBE_DATA"]
fn a_failure_inside_spade_is_an_error_not_a_panic() {
    // The small bunny upsampled to 5,000 vertices: spade loses a point it is locating while
    // refining one hemisphere's domain. The remesh answers with a named error (or a mesh
    // without flipped faces), never a panic.
    let path = koebe_testdata::extended("meshes/potpourri3d_bunny_small.ply");
    let input = read_mesh(&path).unwrap().mesh;
    let options = RemeshOptions::new(TargetSize::Vertices(5000)).with_max_deviation(0.0015);
    match remesh_surface(&input, &options) {
        Ok(out) => {
            let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
            assert_eq!(q.flipped_faces, Some(0));
        }
        Err(e) => assert!(e.to_string().contains("inside spade"), "{e}"),
    }
}
