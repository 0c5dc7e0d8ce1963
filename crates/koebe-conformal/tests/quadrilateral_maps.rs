//! Quadrilateral maps: a planar a x b rectangle with its corners marked maps onto itself up to
//! scale (module b / a to machine precision); a curved quadrilateral (a quarter annulus, module
//! known analytically) converges; wrong corners are refused.

use koebe_conformal::planar_distortion;
use koebe_conformal::quadrilateral::quadrilateral_map;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// Grid of the rectangle [0, a] x [0, b] with `n x m` cells, each split along an alternating
/// diagonal; returns the mesh and its corners (0,0), (a,0), (a,b), (0,b).
fn rectangle(a: f64, b: f64, n: usize, m: usize) -> (TriMesh, [u32; 4]) {
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            p.push([a * i as f64 / n as f64, b * j as f64 / m as f64]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut t = Vec::new();
    for j in 0..m {
        for i in 0..n {
            if (i + j) % 2 == 0 {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                t.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                t.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    let corners = [id(0, 0), id(n, 0), id(n, m), id(0, m)];
    (TriMesh::from_planar(&p, t).unwrap(), corners)
}

#[test]
fn rectangle_maps_to_itself_up_to_scale() {
    for (a, b, n, m) in [(2.0, 1.0, 12, 7), (1.0, 3.0, 5, 14), (1.5, 1.5, 9, 9)] {
        let (mesh, corners) = rectangle(a, b, n, m);
        let map = quadrilateral_map(&mesh, corners).unwrap();
        println!("{a} x {b}: module {:.15} (exact {:.15})", map.module, b / a);
        assert!((map.module - b / a).abs() < 1e-12 * (b / a));
        for (q, z) in mesh.positions().iter().zip(&map.uv) {
            assert!((z[0] - q[0] / a).abs() < 1e-12 && (z[1] - q[1] / a).abs() < 1e-12);
        }
        assert_eq!(
            planar_distortion(&mesh, &map.uv)
                .unwrap()
                .report
                .flipped_faces,
            0
        );
    }
}

/// Quarter annulus 1 < |z| < R, 0 < arg z < pi/2, corners at angle 0 and pi/2: log maps it onto
/// the rectangle [0, log R] x [0, pi/2]; with side (a, b) the radial segment on the real axis,
/// the module is (pi / 2) / log R.
#[test]
fn quarter_annulus_module_converges() {
    let big: f64 = 3.0;
    let exact = (PI / 2.0) / big.ln();
    let mut errors = Vec::new();
    for n in [8usize, 16, 32] {
        let (grid, corners) =
            rectangle(big.ln(), PI / 2.0, n, ((n as f64) * exact).round() as usize);
        let pos: Vec<[f64; 3]> = grid
            .positions()
            .iter()
            .map(|p| {
                let r = p[0].exp();
                [r * p[1].cos(), r * p[1].sin(), 0.0]
            })
            .collect();
        let mesh = grid.with_positions(pos).unwrap();
        let map = quadrilateral_map(&mesh, corners).unwrap();
        let err = (map.module - exact).abs();
        println!(
            "n {n}: module {:.8} exact {exact:.8} error {err:.2e} (first {:.8}, second {:.8})",
            map.module, map.module_from_first, map.module_from_second
        );
        assert_eq!(
            planar_distortion(&mesh, &map.uv)
                .unwrap()
                .report
                .flipped_faces,
            0
        );
        errors.push(err);
    }
    for w in errors.windows(2) {
        assert!(w[0] / w[1] > 3.0, "errors {errors:?}");
    }
}

#[test]
fn corners_must_be_boundary_vertices_in_order() {
    let (mesh, [a, b, c, d]) = rectangle(1.0, 1.0, 4, 4);
    let interior = 6;
    let err = quadrilateral_map(&mesh, [a, b, c, interior])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("vertex 6") && err.contains("boundary"),
        "{err}"
    );
    let err = quadrilateral_map(&mesh, [a, c, b, d])
        .unwrap_err()
        .to_string();
    assert!(err.contains("order"), "{err}");
    assert!(quadrilateral_map(&mesh, [a, b, b, d]).is_err());
}

#[test]
fn equal_arc_corners_split_the_boundary_in_quarters() {
    use koebe_conformal::quadrilateral::equal_arc_corners;
    use koebe_mesh::topology::Topology;
    // An 8 x 8 square of side 1: boundary length 4, each quarter exactly 8 boundary edges, so
    // the corners are 8 loop steps apart (wherever the loop starts) and the map is a square.
    let (mesh, _) = rectangle(1.0, 1.0, 8, 8);
    let corners = equal_arc_corners(&mesh).unwrap();
    let topology = Topology::new(&mesh).unwrap();
    let boundary = &topology.boundary_loops[0];
    assert_eq!(corners[0], boundary[0]);
    let at: Vec<usize> = corners
        .iter()
        .map(|c| boundary.iter().position(|v| v == c).unwrap())
        .collect();
    assert_eq!(at, vec![0, 8, 16, 24]);
    let map = quadrilateral_map(&mesh, corners).unwrap();
    assert!((map.module - 1.0).abs() < 1e-9, "{}", map.module);
    // A closed surface has no boundary to put corners on.
    let closed = TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    )
    .unwrap();
    let err = equal_arc_corners(&closed).unwrap_err().to_string();
    assert!(err.contains("one boundary loop"), "{err}");
}

/// Ears along the sides (boundary triangles with two boundary edges, as scans and cut-out
/// faces have them) put a triangle's three corners on one straight side: the ear degenerates,
/// and no repair that holds the boundary can fix it. The map splits each ear's dividing edge
/// first; the result has no bad face, and the input's vertices keep their ids.
#[test]
fn ears_on_the_sides_are_split_before_the_map() {
    let (grid, corners) = rectangle(2.0, 1.0, 12, 7);
    let mut p: Vec<[f64; 2]> = grid.positions().iter().map(|q| [q[0], q[1]]).collect();
    let mut t = grid.triangles().to_vec();
    // An ear below bottom edges 2-3 and 7-8, and above top edges (3, 7)-(4, 7).
    let n = 12;
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    for (a, b, y) in [(id(2, 0), id(3, 0), -0.03), (id(7, 0), id(8, 0), -0.05)] {
        let x = 0.5 * (p[a as usize][0] + p[b as usize][0]);
        t.push([a, p.len() as u32, b]);
        p.push([x, y]);
    }
    let (a, b) = (id(4, 7), id(3, 7));
    t.push([a, p.len() as u32, b]);
    p.push([0.5 * (p[a as usize][0] + p[b as usize][0]), 1.04]);
    let mesh = TriMesh::from_planar(&p, t).unwrap();
    let map = quadrilateral_map(&mesh, corners).unwrap();
    let split = map.split.as_ref().expect("the dividing edges are split");
    assert_eq!(split.vertex_count(), mesh.vertex_count() + 3);
    assert_eq!(&split.positions()[..mesh.vertex_count()], mesh.positions());
    assert_eq!(map.uv.len(), split.vertex_count());
    let d = planar_distortion(split, &map.uv).unwrap().report;
    println!("{:?} {:?}", map.fold_repair, map.boundary);
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective);
    // The grid itself has no dividing edge.
    assert!(quadrilateral_map(&grid, corners).unwrap().split.is_none());
}

/// The cfwen face scan has 123 ears on its boundary (each degenerated on a side before the
/// split) and conformal side positions that negative cotan weights put out of order: the map
/// puts them in order and is bijective.
#[test]
#[ignore = "extended data: needs KOEBE_DATA (face/cfwen_face.off)"]
fn the_cfwen_face_maps_onto_a_rectangle_bijectively() {
    let mesh = koebe_mesh::io::read_mesh(&koebe_testdata::extended("face/cfwen_face.off"))
        .unwrap()
        .mesh;
    let corners = koebe_conformal::quadrilateral::equal_arc_corners(&mesh).unwrap();
    let map = quadrilateral_map(&mesh, corners).unwrap();
    let split = map.split.as_ref().unwrap();
    assert_eq!(split.vertex_count() - mesh.vertex_count(), 123);
    let d = planar_distortion(split, &map.uv).unwrap().report;
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective);
}
