//! Topology of meshes of several components and of meshes with vertices that no face uses: the
//! Euler characteristic counts only the referenced vertices, every component has its own counts
//! with `chi_c = 2 - 2 g_c - b_c`, and the genera add up.

#[path = "topology_shapes.rs"]
mod shapes;

use koebe_mesh::geometry::gauss_bonnet_check;
use koebe_mesh::io::read_mesh;
use koebe_mesh::topology::{ComponentTopology, Topology};
use koebe_mesh::validate::{validate, ProblemKind};
use koebe_mesh::TriMesh;
use shapes::*;

/// The disjoint union of `parts` with `unused` vertices that no face uses put before each part,
/// and every vertex id then permuted by `v -> (v * stride) mod n` (with `stride` prime to `n`)
/// so that the components' and the unused vertices' ids interleave.
fn union_with_unused(parts: &[TriMesh], unused: usize, stride: usize) -> TriMesh {
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for part in parts {
        for k in 0..unused {
            p.push([100.0 + k as f64, 0.0, 0.0]);
        }
        let base = p.len() as u32;
        p.extend_from_slice(part.positions());
        t.extend(part.triangles().iter().map(|f| f.map(|v| v + base)));
    }
    let n = p.len();
    let image = |v: usize| (v * stride) % n;
    let mut q = vec![[0.0; 3]; n];
    for (v, x) in p.iter().enumerate() {
        q[image(v)] = *x;
    }
    let t = t
        .iter()
        .map(|f| f.map(|v| image(v as usize) as u32))
        .collect();
    TriMesh::new(q, t).unwrap()
}

fn component(
    vertices: usize,
    edges: usize,
    faces: usize,
    boundary_loops: usize,
    genus: Option<i64>,
) -> ComponentTopology {
    ComponentTopology {
        vertices,
        edges,
        faces,
        boundary_loops,
        euler_characteristic: vertices as i64 - edges as i64 + faces as i64,
        genus,
    }
}

#[test]
fn components_of_known_genus_with_unused_vertices() {
    let eight = read_mesh(&koebe_testdata::bundled("meshes/cfwen_eight.off"))
        .unwrap()
        .mesh;
    let parts = [icosphere(1), torus(12, 6), grid(3), annulus(2, 8), eight];
    let (unused, stride) = (3, 7919);
    let mesh = union_with_unused(&parts, unused, stride);
    assert_ne!(mesh.vertex_count() % stride, 0);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!(t.components, 5);
    assert_eq!(t.isolated_vertices, 5 * unused);
    // chi: sphere 2, torus 0, disk 1, annulus 0, genus-2 surface -2.
    assert_eq!(t.euler_characteristic, 1, "unused vertices are not counted");
    assert_eq!(t.genus, None, "no single genus for several components");
    assert_eq!(t.total_genus, Some(3));
    assert_eq!(t.boundary_loops.len(), 3);
    // Components are numbered by their lowest face, so in the order of the parts.
    let want = [
        component(42, 120, 80, 0, Some(0)),
        component(72, 216, 144, 0, Some(1)),
        component(16, 33, 18, 1, Some(0)),
        component(24, 56, 32, 2, Some(0)),
        component(766, 2304, 1536, 0, Some(2)),
    ];
    assert_eq!(t.component_topology, want);
    for c in &t.component_topology {
        let g = c.genus.unwrap();
        assert_eq!(c.euler_characteristic, 2 - 2 * g - c.boundary_loops as i64);
    }
    let sum: i64 = t
        .component_topology
        .iter()
        .map(|c| c.euler_characteristic)
        .sum();
    assert_eq!(sum, t.euler_characteristic);
    assert_eq!(
        t.describe(),
        "total genus 3, 3 boundary loops, 5 components, 15 isolated vertices"
    );
    // The unused vertices are still problems to report, and Gauss-Bonnet still closes.
    let problems = validate(&mesh, None);
    let unreferenced = problems
        .iter()
        .filter(|p| p.kind == ProblemKind::UnreferencedVertex)
        .count();
    assert_eq!(unreferenced, 5 * unused, "{problems:?}");
    let gb = gauss_bonnet_check(&mesh, &t);
    assert!(gb.abs() < 1e-9, "Gauss-Bonnet residual {gb:e}");
}

#[test]
fn a_flat_patch_with_unused_vertices_is_a_disk() {
    // A disk whose vertex array keeps 705 vertices that no face uses, as flat atlas patches do.
    let mesh = union_with_unused(&[grid(20)], 705, 13);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!((t.isolated_vertices, t.components), (705, 1));
    assert_eq!(t.euler_characteristic, 1);
    assert_eq!((t.genus, t.total_genus), (Some(0), Some(0)));
    assert_eq!(
        t.component_topology,
        [component(441, 1240, 800, 1, Some(0))]
    );
}

#[test]
fn fifty_six_spheres_have_total_genus_zero() {
    let parts = vec![tetrahedron(); 56];
    let mesh = union_with_unused(&parts, 0, 1);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!(t.components, 56);
    assert_eq!(t.euler_characteristic, 112);
    assert_eq!((t.genus, t.total_genus), (None, Some(0)));
    assert!(t
        .component_topology
        .iter()
        .all(|c| *c == component(4, 6, 4, 0, Some(0))));
}

#[test]
fn components_that_are_not_orientable_or_not_manifold_have_no_genus() {
    // A Mobius strip beside a torus: the strip has no genus, the torus keeps its own.
    let mesh = union_with_unused(&[mobius(9), torus(8, 5)], 2, 5);
    let t = Topology::new(&mesh).unwrap();
    assert!(!t.orientable && t.manifold);
    assert_eq!(t.total_genus, None);
    assert_eq!(
        t.component_topology,
        [
            component(18, 36, 18, 1, None),
            component(40, 120, 80, 0, Some(1))
        ]
    );
    // Three fins on one edge beside a disk: a non-manifold mesh gives no genus, but every
    // component's counts (edges as distinct vertex pairs).
    let mesh = union_with_unused(&[three_fins(), grid(2)], 1, 3);
    let t = Topology::new(&mesh).unwrap();
    assert!(!t.manifold);
    assert_eq!(t.euler_characteristic, 1 + 1);
    assert_eq!(
        t.component_topology,
        [component(5, 7, 3, 3, None), component(9, 16, 8, 1, None)]
    );
}
