//! Connectivity and topology of meshes large enough to be split among several tasks: the same
//! twins, edges, loops, components and errors whatever the number of threads, and the known
//! counts.

#[path = "topology_shapes.rs"]
mod shapes;

use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::{MeshError, TriMesh};
use shapes::{check_halfedges, grid, torus, with_extra};

/// A 200 by 200 grid (80,000 faces, a disk) followed by a 60 by 40 torus (4,800 faces) on
/// vertices numbered after the grid's, and three vertices that no face uses.
fn disk_and_torus() -> TriMesh {
    let disk = grid(200);
    let ring = torus(60, 40);
    let offset = disk.vertex_count() as u32;
    let mut positions = ring.positions().to_vec();
    positions.extend([[9.0; 3]; 3]);
    let triangles: Vec<[u32; 3]> = ring
        .triangles()
        .iter()
        .map(|t| t.map(|v| v + offset))
        .collect();
    with_extra(&disk, &positions, &triangles)
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn several_tasks_give_the_known_topology_and_the_same_bits() {
    let mesh = disk_and_torus();
    let (v, f) = (201 * 201 + 2400 + 3, 80_000 + 4800);
    // Grid: V - E + F = 1; torus: E = 3 V.
    let e = (201 * 201 + 80_000 - 1) + 3 * 2400;
    let run = |threads: usize| {
        in_pool(threads, || {
            let he = HalfedgeMesh::new(&mesh).unwrap();
            let edges = (
                he.face_edges().to_vec(),
                he.edge_halfedge_array().to_vec(),
                he.edge_vertices().to_vec(),
            );
            (he.clone(), edges, Topology::from_halfedges(&he))
        })
    };
    let (he1, edges1, t1) = run(1);
    assert_eq!((t1.vertices, t1.faces, t1.edges), (v, f, e));
    assert_eq!(he1.edge_count(), e);
    assert_eq!(t1.components, 2);
    assert_eq!(t1.isolated_vertices, 3);
    assert_eq!(t1.boundary_loops.len(), 1);
    assert_eq!(t1.boundary_loops[0].len(), 800);
    assert_eq!(
        t1.boundary_loops[0][0], 0,
        "the loop starts at its lowest edge"
    );
    // A disk (1) and a torus (0); the three isolated vertices are not part of the surface.
    assert_eq!(t1.euler_characteristic, 1);
    assert_eq!(t1.genus, None, "two components have no single genus");
    assert_eq!(t1.total_genus, Some(1));
    let genera: Vec<_> = t1.component_topology.iter().map(|c| c.genus).collect();
    assert_eq!(genera, [Some(0), Some(1)]);
    assert!(t1.face_component[..80_000].iter().all(|&c| c == 0));
    assert!(t1.face_component[80_000..].iter().all(|&c| c == 1));
    for threads in [2, 3, 5] {
        let (he, edges, t) = run(threads);
        assert!(he == he1, "connectivity differs with {threads} threads");
        assert!(
            edges == edges1,
            "edge numbering differs with {threads} threads"
        );
        assert!(t == t1, "topology differs with {threads} threads");
    }
    let checked = in_pool(3, || check_halfedges(&mesh));
    assert!(checked == he1);
    assert_eq!(in_pool(2, || Topology::new(&mesh).unwrap()), t1);
}

#[test]
fn several_tasks_name_the_same_faulty_vertex() {
    let base = disk_and_torus();
    let n = base.vertex_count() as u32;
    // A triangle hung on the grid's last corner (vertex 201^2 - 1) by one vertex: two fans there;
    // and a face that runs a torus edge the same way as its face does.
    let corner = 201 * 201 - 1;
    let hung = with_extra(
        &base,
        &[[2.0, 2.0, 0.0], [2.0, 3.0, 0.0]],
        &[[corner, n, n + 1]],
    );
    let t = base.triangles()[80_010];
    let twisted = with_extra(&base, &[[5.0; 3]], &[[t[0], t[1], n]]);
    for threads in [1, 2, 3] {
        let err = in_pool(threads, || HalfedgeMesh::new(&hung).unwrap_err());
        assert_eq!(
            err,
            MeshError::NonManifoldVertex {
                vertex: corner as usize,
                fans: 2
            }
        );
        let topology = in_pool(threads, || Topology::new(&hung).unwrap());
        assert!(!topology.manifold);
        assert_eq!(topology.non_manifold_vertices, 1);
        assert_eq!(
            topology.components, 2,
            "the hung face shares a vertex with the grid"
        );
        let err = in_pool(threads, || HalfedgeMesh::new(&twisted).unwrap_err());
        let (a, b) = (t[0].min(t[1]) as usize, t[0].max(t[1]) as usize);
        match err {
            MeshError::NonManifoldEdge { a: x, b: y, faces } => {
                assert_eq!((x, y, faces), (a, b, 3));
            }
            other => panic!("expected the non-manifold edge ({a}, {b}), got {other:?}"),
        }
    }
}
