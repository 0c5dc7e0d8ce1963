//! Hand-made meshes with known topology, shared by the topology tests.
#![allow(dead_code)]

use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// Regular tetrahedron, outward-facing.
pub fn tetrahedron() -> TriMesh {
    TriMesh::new(
        vec![
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ],
        vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
    )
    .unwrap()
}

/// Unit cube, two triangles per side, outward-facing.
pub fn cube() -> TriMesh {
    let p = (0..8)
        .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
        .collect();
    // Quads counter-clockwise seen from outside.
    let quads = [
        [0, 2, 3, 1], // z = 0
        [4, 5, 7, 6], // z = 1
        [0, 1, 5, 4], // y = 0
        [2, 6, 7, 3], // y = 1
        [0, 4, 6, 2], // x = 0
        [1, 3, 7, 5], // x = 1
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    TriMesh::new(p, t).unwrap()
}

/// Icosahedron subdivided `levels` times (each triangle into four), projected to the unit sphere.
pub fn icosphere(levels: usize) -> TriMesh {
    let (p, t) = koebe_testdata::icosphere(levels as u32);
    TriMesh::new(p, t).unwrap()
}

/// Torus of revolution (radii 2 and 1), `n` by `m` grid, outward-facing.
pub fn torus(n: u32, m: u32) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (
                2.0 * PI * i as f64 / n as f64,
                2.0 * PI * j as f64 / m as f64,
            );
            p.push([
                (2.0 + v.cos()) * u.cos(),
                (2.0 + v.cos()) * u.sin(),
                v.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (i % n) * m + (j % m);
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..m {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, t).unwrap()
}

/// Planar grid on `[0, 1]^2` with `n` by `n` squares, counter-clockwise seen from +z.
pub fn grid(n: u32) -> TriMesh {
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            p.push([i as f64 / n as f64, j as f64 / n as f64, 0.0]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, t).unwrap()
}

/// Planar annulus between radii 1 and 2, `rings` by `sectors` quads, counter-clockwise from +z.
pub fn annulus(rings: u32, sectors: u32) -> TriMesh {
    let mut p = Vec::new();
    for r in 0..=rings {
        for s in 0..sectors {
            let (rad, a) = (
                1.0 + r as f64 / rings as f64,
                2.0 * PI * s as f64 / sectors as f64,
            );
            p.push([rad * a.cos(), rad * a.sin(), 0.0]);
        }
    }
    let id = |r: u32, s: u32| r * sectors + s % sectors;
    let mut t = Vec::new();
    for r in 0..rings {
        for s in 0..sectors {
            t.push([id(r, s), id(r + 1, s + 1), id(r, s + 1)]);
            t.push([id(r, s), id(r + 1, s), id(r + 1, s + 1)]);
        }
    }
    TriMesh::new(p, t).unwrap()
}

/// Mobius strip of `n` quads (two triangles each), the last glued to the first with a half twist.
pub fn mobius(n: u32) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..n {
        let u = 2.0 * PI * i as f64 / n as f64;
        for w in [-0.3, 0.3] {
            let r = 1.0 + w * (u / 2.0).cos();
            p.push([r * u.cos(), r * u.sin(), w * (u / 2.0).sin()]);
        }
    }
    let mut t = Vec::new();
    for i in 0..n {
        let (a, b) = (2 * i, 2 * i + 1);
        // The half twist swaps the two rails when closing up.
        let (c, d) = if i + 1 < n {
            (2 * i + 2, 2 * i + 3)
        } else {
            (1, 0)
        };
        t.push([a, c, d]);
        t.push([a, d, b]);
    }
    TriMesh::new(p, t).unwrap()
}

/// Three triangles around the edge (0, 1): a non-manifold edge.
pub fn three_fins() -> TriMesh {
    TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [-0.5, 0.8, 0.0],
            [-0.5, -0.8, 0.0],
        ],
        vec![[0, 1, 2], [0, 1, 3], [1, 0, 4]],
    )
    .unwrap()
}

/// Two triangles that share only vertex 0.
pub fn bowtie() -> TriMesh {
    TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, -0.5, 0.0],
            [1.0, 0.5, 0.0],
            [-1.0, 0.5, 0.0],
            [-1.0, -0.5, 0.0],
        ],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap()
}

/// `mesh` with extra triangles appended (and extra positions).
pub fn with_extra(mesh: &TriMesh, positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> TriMesh {
    let (mut p, mut t) = mesh.clone().into_parts();
    p.extend_from_slice(positions);
    t.extend_from_slice(triangles);
    TriMesh::new(p, t).unwrap()
}

/// `mesh` with face `f` reversed.
pub fn flipped(mesh: &TriMesh, f: usize) -> TriMesh {
    let (p, mut t) = mesh.clone().into_parts();
    t[f].swap(1, 2);
    TriMesh::new(p, t).unwrap()
}

/// Signed area of a closed planar polygon given by vertex indices (shoelace formula).
pub fn signed_area(mesh: &TriMesh, lp: &[u32]) -> f64 {
    let p = mesh.positions();
    (0..lp.len())
        .map(|i| {
            let (a, b) = (p[lp[i] as usize], p[lp[(i + 1) % lp.len()] as usize]);
            0.5 * (a[0] * b[1] - a[1] * b[0])
        })
        .sum()
}

/// Checks the halfedge invariants and that the connectivity agrees with the topology.
pub fn check_halfedges(mesh: &TriMesh) -> HalfedgeMesh {
    let he = HalfedgeMesh::new(mesh).unwrap();
    let topo = Topology::new(mesh).unwrap();
    assert_eq!(he.edge_count(), topo.edges);
    assert_eq!(he.halfedge_count(), 3 * mesh.face_count());
    for h in he.halfedges() {
        assert_eq!(h.next().next().next(), h);
        assert_eq!(h.prev().next(), h);
        assert_eq!(he.face(h.next()), he.face(h));
        assert_eq!(he.head(h), he.vertex(h.next()));
        match he.twin(h) {
            Some(g) => {
                assert_eq!(he.twin(g), Some(h));
                assert_ne!(g, h);
                assert_eq!(he.vertex(g), he.head(h));
                assert_eq!(he.head(g), he.vertex(h));
                assert_eq!(he.edge(g), he.edge(h));
            }
            None => assert!(he.is_boundary_edge(he.edge(h))),
        }
        let (a, b) = he.edge_halfedges(he.edge(h));
        assert!(a == h || b == Some(h));
    }
    for e in he.edges() {
        let (a, _) = he.edge_halfedges(e);
        let [x, y] = he.edge_vertices()[e.index()];
        assert_eq!((x, y), (he.vertex(a), he.head(a)));
    }
    // Every halfedge leaves exactly one vertex's sweep, once.
    let mut seen = vec![0u32; he.halfedge_count()];
    for v in 0..mesh.vertex_count() {
        for h in he.outgoing(v) {
            assert_eq!(he.vertex(h) as usize, v);
            seen[h.index()] += 1;
        }
        if let Some(h) = he.vertex_halfedge(v) {
            assert_eq!(he.is_boundary_vertex(v), he.twin(h).is_none());
        }
        let ring = he.vertex_neighbors(v);
        let faces = he.vertex_faces(v).count();
        assert_eq!(ring.len(), faces + usize::from(he.is_boundary_vertex(v)));
    }
    assert!(seen.iter().all(|&s| s == 1));
    // Boundary loops agree with the topology's, vertex for vertex up to the starting point.
    let loops = he.boundary_loops();
    assert_eq!(loops.len(), topo.boundary_loops.len());
    for (lp, tl) in loops.iter().zip(&topo.boundary_loops) {
        let verts: Vec<u32> = lp.iter().map(|&h| he.vertex(h)).collect();
        assert_eq!(verts.len(), tl.len());
        let shift = verts.iter().position(|&v| v == tl[0]).unwrap();
        let rotated: Vec<u32> = (0..verts.len())
            .map(|i| verts[(i + shift) % verts.len()])
            .collect();
        assert_eq!(&rotated, tl);
    }
    assert_eq!(he.boundary_vertex_flags(), topo.is_boundary_vertex());
    let fast = Topology::from_halfedges(&he);
    assert!(
        fast == topo,
        "from_halfedges differs: loops {:?} vs {:?}",
        fast.boundary_loops
            .iter()
            .map(|l| l.first())
            .collect::<Vec<_>>(),
        topo.boundary_loops
            .iter()
            .map(|l| l.first())
            .collect::<Vec<_>>()
    );
    he
}
