//! Topology, connectivity, validation and repair on hand-made meshes with known answers.

#[path = "topology_shapes.rs"]
mod shapes;

use koebe_mesh::connectivity::{Halfedge, HalfedgeMesh};
use koebe_mesh::geometry::gauss_bonnet_check;
use koebe_mesh::repair::{repair, RepairOptions, Weld};
use koebe_mesh::topology::{require, Topology, TopologyRequirement};
use koebe_mesh::validate::{topology_and_problems, validate, ProblemKind};
use koebe_mesh::{MeshError, TriMesh};
use shapes::*;

fn signed_volume(mesh: &TriMesh) -> f64 {
    mesh.triangles()
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.position(v as usize));
            koebe_mesh::geometry::dot(a, koebe_mesh::geometry::cross(b, c)) / 6.0
        })
        .sum()
}

#[test]
fn closed_genus_zero_meshes() {
    for (name, mesh) in [
        ("tetrahedron", tetrahedron()),
        ("cube", cube()),
        ("icosphere", icosphere(3)),
    ] {
        let t = Topology::new(&mesh).unwrap();
        assert_eq!(t.euler_characteristic, 2, "{name}");
        assert_eq!(t.genus, Some(0), "{name}");
        assert!(
            t.boundary_loops.is_empty() && t.manifold && t.orientable,
            "{name}"
        );
        assert!(t.consistently_oriented, "{name}");
        assert_eq!(t.components, 1, "{name}");
        assert_eq!(t.edges, 3 * mesh.face_count() / 2, "{name}");
        assert!(signed_volume(&mesh) > 0.0, "{name} faces outward");
        let gb = gauss_bonnet_check(&mesh, &t);
        assert!(gb.abs() < 1e-11, "{name}: Gauss-Bonnet residual {gb:e}");
        assert!(validate(&mesh, None).is_empty(), "{name}");
        check_halfedges(&mesh);
        assert_eq!(t.describe(), "genus 0, 0 boundary loops, 1 component");
        require(&t, &TopologyRequirement::sphere(), "sphere map").unwrap();
    }
    let ico = icosphere(3);
    assert_eq!((ico.vertex_count(), ico.face_count()), (642, 1280));
}

#[test]
fn torus_has_genus_one() {
    let mesh = torus(24, 12);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!((t.vertices, t.edges, t.faces), (288, 864, 576));
    assert_eq!(t.euler_characteristic, 0);
    assert_eq!(t.genus, Some(1));
    assert!(t.is_closed());
    assert!(signed_volume(&mesh) > 0.0);
    let gb = gauss_bonnet_check(&mesh, &t);
    assert!(gb.abs() < 1e-11, "Gauss-Bonnet residual {gb:e}");
    check_halfedges(&mesh);
    assert_eq!(t.describe(), "genus 1, 0 boundary loops, 1 component");
    let err = require(&t, &TopologyRequirement::disk(), "disk map").unwrap_err();
    assert_eq!(
        err.to_string(),
        "disk map needs a connected orientable manifold of genus 0 with one boundary loop; \
         this mesh has genus 1, 0 boundary loops, 1 component"
    );
    require(&t, &TopologyRequirement::torus(), "flat torus").unwrap();
}

#[test]
fn planar_grid_is_a_disk_with_a_counter_clockwise_boundary() {
    let n = 10;
    let mesh = grid(n);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!(t.euler_characteristic, 1);
    assert_eq!(t.genus, Some(0));
    assert_eq!(t.boundary_loops.len(), 1);
    let lp = &t.boundary_loops[0];
    assert_eq!(lp.len(), 4 * n as usize);
    // Surface on the left of a loop of a counter-clockwise planar mesh: the loop runs
    // counter-clockwise, enclosing the unit square with positive area.
    assert!((signed_area(&mesh, lp) - 1.0).abs() < 1e-14);
    let lengths = t.boundary_loop_lengths(mesh.positions()).unwrap();
    assert!((lengths[0] - 4.0).abs() < 1e-13);
    let flags = t.is_boundary_vertex();
    assert_eq!(flags.iter().filter(|&&b| b).count(), 4 * n as usize);
    let gb = gauss_bonnet_check(&mesh, &t);
    assert!(gb.abs() < 1e-12, "Gauss-Bonnet residual {gb:e}");
    let he = check_halfedges(&mesh);
    // Corner vertex 0 has a single face; its ring runs counter-clockwise from (1,0) to (0,1).
    assert_eq!(he.vertex_neighbors(0), vec![1, n + 2, n + 1]);
    // An interior vertex has six neighbours in counter-clockwise order.
    let v = (n + 1) + 1;
    let ring = he.vertex_neighbors(v as usize);
    assert_eq!(ring.len(), 6);
    let p = mesh.positions();
    let angle = |w: u32| {
        let (a, b) = (p[w as usize], p[v as usize]);
        (a[1] - b[1]).atan2(a[0] - b[0])
    };
    let turns: f64 = (0..6)
        .map(|i| {
            let d = angle(ring[(i + 1) % 6]) - angle(ring[i]);
            d.rem_euclid(2.0 * std::f64::consts::PI)
        })
        .sum();
    assert!((turns - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    assert_eq!(t.describe(), "genus 0, 1 boundary loop, 1 component");
    require(&t, &TopologyRequirement::disk(), "disk map").unwrap();
}

#[test]
fn annulus_has_two_loops() {
    let mesh = annulus(4, 32);
    assert!(koebe_mesh::geometry::face_normals(&mesh)
        .iter()
        .all(|n| (n[2] - 1.0).abs() < 1e-12));
    let t = Topology::new(&mesh).unwrap();
    assert_eq!(t.euler_characteristic, 0);
    assert_eq!(t.genus, Some(0));
    assert_eq!(t.boundary_loops.len(), 2);
    // Outer loop counter-clockwise (area 4 pi r^2 of the polygon), inner clockwise.
    let mut areas: Vec<f64> = t
        .boundary_loops
        .iter()
        .map(|lp| signed_area(&mesh, lp))
        .collect();
    areas.sort_by(f64::total_cmp);
    let polygon = |r: f64| 0.5 * 32.0 * r * r * (2.0 * std::f64::consts::PI / 32.0).sin();
    assert!((areas[0] + polygon(1.0)).abs() < 1e-12, "{areas:?}");
    assert!((areas[1] - polygon(2.0)).abs() < 1e-12);
    let gb = gauss_bonnet_check(&mesh, &t);
    assert!(gb.abs() < 1e-12, "Gauss-Bonnet residual {gb:e}");
    check_halfedges(&mesh);
    require(&t, &TopologyRequirement::annulus(), "annulus map").unwrap();
    let err = require(&t, &TopologyRequirement::disk(), "disk map").unwrap_err();
    assert!(err
        .to_string()
        .ends_with("this mesh has genus 0, 2 boundary loops, 1 component"));
}

#[test]
fn mobius_strip_is_not_orientable() {
    let mesh = mobius(12);
    let t = Topology::new(&mesh).unwrap();
    assert!(!t.orientable);
    assert!(!t.consistently_oriented);
    assert!(t.manifold);
    assert_eq!(t.genus, None);
    assert_eq!(t.euler_characteristic, 0);
    assert_eq!(t.boundary_loops.len(), 1);
    assert_eq!(t.boundary_loops[0].len(), 24);
    assert_eq!(
        t.describe(),
        "non-orientable, chi 0, 1 boundary loop, 1 component"
    );
    assert!(matches!(
        HalfedgeMesh::new(&mesh),
        Err(MeshError::InconsistentOrientation { .. })
    ));
    let problems = validate(&mesh, None);
    assert!(problems
        .iter()
        .any(|p| p.kind == ProblemKind::NonOrientable));
    // Repair cannot orient it and says so.
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.report.non_orientable_components, 1);
    assert_eq!(r.report.flipped_faces, 0);
    assert_eq!(r.mesh, mesh);
    assert!(require(&t, &TopologyRequirement::disk(), "disk map").is_err());
}

#[test]
fn non_manifold_edge_is_named() {
    let mesh = three_fins();
    let t = Topology::new(&mesh).unwrap();
    assert!(!t.manifold);
    assert_eq!(t.non_manifold_edges, 1);
    assert_eq!(t.genus, None);
    assert_eq!(t.components, 1);
    assert_eq!(
        HalfedgeMesh::new(&mesh).unwrap_err(),
        MeshError::NonManifoldEdge {
            a: 0,
            b: 1,
            faces: 3
        }
    );
    let lines = [10, 11, 12];
    let problems = validate(&mesh, Some(&lines));
    let p: Vec<_> = problems
        .iter()
        .filter(|p| p.kind == ProblemKind::NonManifoldEdge)
        .collect();
    assert_eq!(p.len(), 1);
    assert_eq!(
        p[0].message,
        "edge (0, 1) is shared by 3 faces: face 0 (line 10), face 1 (line 11), face 2 (line 12)"
    );
    assert_eq!(ProblemKind::NonManifoldEdge.as_str(), "non_manifold_edge");
}

#[test]
fn bowtie_vertex_is_named() {
    let mesh = bowtie();
    let t = Topology::new(&mesh).unwrap();
    assert!(!t.manifold);
    assert_eq!(t.non_manifold_vertices, 1);
    assert_eq!(t.non_manifold_edges, 0);
    assert_eq!(
        t.components, 1,
        "faces meeting at a vertex are one component"
    );
    assert_eq!(t.euler_characteristic, 1);
    assert_eq!(
        HalfedgeMesh::new(&mesh).unwrap_err(),
        MeshError::NonManifoldVertex { vertex: 0, fans: 2 }
    );
    let problems = validate(&mesh, None);
    assert_eq!(problems.len(), 1);
    assert_eq!(problems[0].kind, ProblemKind::NonManifoldVertex);
    assert_eq!(
        problems[0].message,
        "vertex 0 joins 2 separate fans of faces"
    );
    assert!(t
        .describe()
        .starts_with("non-manifold (1 non-manifold vertex)"));
}

#[test]
fn flipped_face_is_found_and_repaired() {
    let base = grid(4);
    let mesh = flipped(&base, 13);
    let t = Topology::new(&mesh).unwrap();
    assert!(t.orientable && !t.consistently_oriented);
    assert_eq!(t.genus, Some(0));
    assert!(matches!(
        HalfedgeMesh::new(&mesh),
        Err(MeshError::InconsistentOrientation { .. })
    ));
    let problems = validate(&mesh, None);
    assert_eq!(problems.len(), 3, "{problems:?}");
    assert!(problems
        .iter()
        .all(|p| p.kind == ProblemKind::InconsistentOrientation && p.message.contains("face 13")));
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.report.flipped_faces, 1);
    assert_eq!(r.mesh, base, "the majority orientation wins");
    assert_eq!(
        r.report.lines,
        vec!["flipped 1 face to orient every component consistently"]
    );
    assert!(validate(&r.mesh, None).is_empty());
    // The input is untouched.
    assert_eq!(mesh.triangles()[13], flipped(&base, 13).triangles()[13]);
}

#[test]
fn closed_mesh_is_oriented_outward() {
    let base = icosphere(1);
    let (p, t) = base.clone().into_parts();
    let inside_out: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let mesh = TriMesh::new(p, inside_out).unwrap();
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.report.flipped_faces, mesh.face_count());
    assert_eq!(r.mesh, base);
}

#[test]
fn duplicate_face_is_found_and_repaired() {
    let base = grid(3);
    let dup = base.triangles()[4];
    let mesh = with_extra(&base, &[], &[[dup[1], dup[2], dup[0]]]);
    let problems = validate(&mesh, None);
    let kinds: Vec<_> = problems.iter().map(|p| p.kind).collect();
    assert!(kinds.contains(&ProblemKind::DuplicateFace));
    let d = problems
        .iter()
        .find(|p| p.kind == ProblemKind::DuplicateFace)
        .unwrap();
    assert!(
        d.message.starts_with("face 18 duplicates face 4"),
        "{}",
        d.message
    );
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.report.dropped_duplicate_faces, 1);
    assert_eq!(r.mesh, base);
    assert_eq!(r.face_map[18], None);
    assert_eq!(r.face_map[4], Some(4));
    assert!(validate(&r.mesh, None).is_empty());
}

#[test]
fn unreferenced_vertex_is_found_and_removed() {
    let base = grid(2);
    // Put an unused vertex first so that every index shifts.
    let (p, t) = base.clone().into_parts();
    let mut p2 = vec![[5.0, 5.0, 5.0]];
    p2.extend(p);
    let t2 = t.iter().map(|t| t.map(|v| v + 1)).collect();
    let mesh = TriMesh::new(p2, t2).unwrap();
    let topo = Topology::new(&mesh).unwrap();
    assert_eq!(topo.isolated_vertices, 1);
    assert_eq!(
        topo.euler_characteristic, 1,
        "the isolated vertex is not part of the surface"
    );
    assert_eq!(
        topo.genus,
        Some(0),
        "the isolated vertex does not change the genus"
    );
    assert_eq!(topo.components, 1);
    let gb = gauss_bonnet_check(&mesh, &topo);
    assert!(gb.abs() < 1e-12);
    let problems = validate(&mesh, None);
    assert_eq!(problems.len(), 1);
    assert_eq!(problems[0].message, "vertex 0 is used by no face");
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.mesh, base);
    assert_eq!(r.vertex_map[0], None);
    assert!((1..10).all(|v| r.vertex_map[v] == Some(v as u32 - 1)));
    assert_eq!(r.report.lines, vec!["removed 1 unreferenced vertex"]);
}

#[test]
fn degenerate_and_repeated_vertex_faces_are_found_and_dropped() {
    // A unit square split at the midpoint 4 of its bottom side, plus a zero-area face (0, 1, 4)
    // along that side and a face that repeats vertex 2.
    let mesh = TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 0.0, 0.0],
        ],
        vec![[0, 4, 3], [4, 1, 2], [4, 2, 3], [0, 1, 4], [2, 2, 3]],
    )
    .unwrap();
    let lines = [7, 8, 9, 10, 11];
    let problems = validate(&mesh, Some(&lines));
    let find = |k: ProblemKind| problems.iter().find(|p| p.kind == k).unwrap();
    assert_eq!(
        find(ProblemKind::DegenerateFace).message,
        "face 3 (line 10) is degenerate: zero area (longest edge 1.000e0)"
    );
    assert_eq!(
        find(ProblemKind::RepeatedVertex).message,
        "face 4 (line 11) repeats a vertex: [2, 2, 3]"
    );
    assert!(matches!(
        HalfedgeMesh::new(&mesh),
        Err(MeshError::RepeatedVertex { face: 4, vertex: 2 })
    ));
    let r = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(r.report.dropped_degenerate_faces, 1);
    assert_eq!(r.report.dropped_repeated_vertex_faces, 1);
    assert_eq!(r.mesh.triangles(), &mesh.triangles()[..3]);
    assert_eq!(r.face_map, vec![Some(0), Some(1), Some(2), None, None]);
    let t = Topology::new(&r.mesh).unwrap();
    assert_eq!((t.genus, t.boundary_loops.len()), (Some(0), 1));
    assert_eq!(t.boundary_loops[0].len(), 5);
    assert!(validate(&r.mesh, None).is_empty());
    // Nearly degenerate up to round-off counts too, a thin but real sliver does not.
    let sliver = |h: f64| {
        TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.3, h, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap()
    };
    assert!(koebe_mesh::validate::is_degenerate(
        &sliver(1e-17),
        &[0, 1, 2]
    ));
    assert!(!koebe_mesh::validate::is_degenerate(
        &sliver(1e-9),
        &[0, 1, 2]
    ));
}

#[test]
fn non_finite_coordinates_are_named() {
    let (mut p, t) = grid(1).into_parts();
    p[2][1] = f64::NAN;
    p[3][0] = f64::INFINITY;
    let mesh = TriMesh::new(p, t).unwrap();
    let problems = validate(&mesh, None);
    let names: Vec<&str> = problems
        .iter()
        .filter(|p| p.kind == ProblemKind::NonFiniteCoordinate)
        .map(|p| p.message.as_str())
        .collect();
    assert_eq!(
        names,
        vec![
            "vertex 2 has a non-finite coordinate [0.0, NaN, 0.0]",
            "vertex 3 has a non-finite coordinate [inf, 1.0, 0.0]"
        ]
    );
}

#[test]
fn many_problems_are_summarized() {
    let n = 1000;
    let mesh = TriMesh::new(vec![[0.0; 3]; 2], vec![[0, 0, 1]; n]).unwrap();
    let problems = validate(&mesh, None);
    let repeated: Vec<_> = problems
        .iter()
        .filter(|p| p.kind == ProblemKind::RepeatedVertex)
        .collect();
    assert_eq!(repeated.len(), 21);
    assert_eq!(repeated.iter().map(|p| p.count).sum::<usize>(), n);
    assert_eq!(
        repeated[20].message,
        "... and 980 more faces that repeat a vertex (1000 in total)"
    );
}

#[test]
fn welding_joins_split_seams_and_maps_vertices() {
    // The grid with its left column of squares detached: the seam vertices are doubled.
    let base = grid(2);
    let (mut p, mut t) = base.clone().into_parts();
    let seam = [1u32, 4, 7];
    let mut copy = Vec::new();
    for &v in &seam {
        copy.push(p.len() as u32);
        p.push(p[v as usize]);
    }
    for tri in t
        .iter_mut()
        .filter(|tri| tri.contains(&0) || tri.contains(&3))
    {
        for v in tri.iter_mut() {
            if let Some(i) = seam.iter().position(|s| s == v) {
                *v = copy[i];
            }
        }
    }
    let split = TriMesh::new(p, t).unwrap();
    let ts = Topology::new(&split).unwrap();
    assert_eq!(ts.components, 2);
    for weld in [Weld::Exact, Weld::Relative(1e-9)] {
        let r = repair(&split, &RepairOptions::default().with_weld(weld)).unwrap();
        assert_eq!(r.report.welded_vertices, 3);
        assert_eq!(r.report.removed_unreferenced_vertices, 0);
        assert_eq!(r.mesh, base, "{weld:?}");
        assert_eq!(r.vertex_map[9..], [Some(1), Some(4), Some(7)]);
        assert!((0..9).all(|v| r.vertex_map[v] == Some(v as u32)));
    }
    // A tolerance wider than the spacing welds neighbours too; zero tolerance is exact.
    let r = repair(
        &split,
        &RepairOptions::default().with_weld(Weld::Relative(0.0)),
    )
    .unwrap();
    assert_eq!(r.mesh, base);
}

#[test]
fn keep_largest_component() {
    let big = grid(3);
    let small = tetrahedron();
    let offset = big.vertex_count() as u32;
    let (sp, st) = small.into_parts();
    let shifted: Vec<[u32; 3]> = st.iter().map(|t| t.map(|v| v + offset)).collect();
    let mesh = with_extra(&big, &sp, &shifted);
    let t = Topology::new(&mesh).unwrap();
    assert_eq!(t.components, 2);
    assert_eq!(t.genus, None);
    assert_eq!(t.component_face_counts(), vec![18, 4]);
    assert_eq!(t.face_component[18..], [1, 1, 1, 1]);
    let r = repair(
        &mesh,
        &RepairOptions::default().with_keep_largest_component(true),
    )
    .unwrap();
    assert_eq!(r.mesh, big);
    assert_eq!(r.report.dropped_components, 1);
    assert_eq!(r.report.dropped_component_faces, 4);
    assert!(r.vertex_map[16..].iter().all(|m| m.is_none()));
    assert_eq!(
        r.report.lines,
        vec![
            "kept the largest of 2 components, dropping 4 faces",
            "removed 4 unreferenced vertices"
        ]
    );
}

#[test]
fn halfedge_handles_follow_the_corner_convention() {
    let mesh = grid(1); // faces [0, 1, 3] and [0, 3, 2]
    let he = HalfedgeMesh::new(&mesh).unwrap();
    let h = he.face_halfedge(0, 0);
    assert_eq!((he.vertex(h), he.head(h)), (1, 3));
    assert_eq!(h.next(), Halfedge(1));
    assert_eq!(he.twin(he.face_halfedge(0, 1)), Some(Halfedge(5)));
    assert_eq!(he.edge_count(), 5);
    assert_eq!(he.face_edges()[0][1], he.face_edges()[1][2]);
    assert!(!he.is_boundary_edge(he.edge(Halfedge(1))));
    assert!(he.is_boundary_vertex(0));
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    // Large enough that the vertex stars are sorted in several ranges.
    let mesh = flipped(&grid(100), 777);
    let fixed = shapes::flipped(&mesh, 777);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            (
                HalfedgeMesh::new(&fixed).unwrap(),
                Topology::new(&mesh).unwrap(),
                validate(&mesh, None),
                repair(&mesh, &RepairOptions::default()).unwrap(),
            )
        })
    };
    let (he1, t1, v1, r1) = run(1);
    let (he3, t3, v3, r3) = run(3);
    assert!(he1 == he3);
    assert!(t1 == t3);
    assert_eq!(v1, v3);
    assert!(r1 == r3);
    assert_eq!(r1.report.flipped_faces, 1);
    assert_eq!(t1.edges, 101 * 101 + 2 * 100 * 100 - 1);
}

#[test]
fn topology_and_problems_from_one_pairing_match_the_separate_calls() {
    let grid = grid(6);
    let meshes = [
        tetrahedron(),
        torus(8, 5),
        annulus(3, 10),
        flipped(&grid, 13),
        with_extra(&grid, &[[9.0, 9.0, 9.0]], &[[0, 1, 8]]),
        grid,
        mobius(9),
        three_fins(),
        bowtie(),
    ];
    let mut with_problems = 0;
    for (i, mesh) in meshes.iter().enumerate() {
        let lines: Vec<u32> = (0..mesh.face_count() as u32).map(|f| 100 + f).collect();
        let (t, problems) = topology_and_problems(mesh, Some(&lines)).unwrap();
        assert_eq!(t, Topology::new(mesh).unwrap(), "mesh {i}");
        assert_eq!(problems, validate(mesh, Some(&lines)), "mesh {i}");
        with_problems += usize::from(!problems.is_empty());
    }
    // Both paths are exercised: the flipped face, the extra face on an edge and a new vertex,
    // the strip and the two non-manifold shapes have findings; the others have none.
    assert_eq!(with_problems, 5);
}
