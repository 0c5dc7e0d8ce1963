//! Tests of the surface's completion to the field.

use super::*;
use crate::deploy::{deploy, Deployment};
use crate::radio::{radio_graph, RadioModel};

/// Whether a corner opposite a boundary side of `surface` is obtuse.
fn encroached_sides(surface: &NetworkSurface) -> usize {
    let p = surface.positions();
    let mut count: HashMap<[u32; 2], usize> = HashMap::new();
    for t in surface.mesh.triangles() {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            *count.entry([a.min(b), a.max(b)]).or_default() += 1;
        }
    }
    surface
        .mesh
        .triangles()
        .iter()
        .flat_map(|t| (0..3).map(move |c| (t[c], t[(c + 1) % 3], t[(c + 2) % 3])))
        .filter(|&(a, b, o)| {
            let [u, v, w] = [a, b, o].map(|x| p[x as usize]);
            count[&[a.min(b), a.max(b)]] == 1
                && (u[0] - w[0]) * (v[0] - w[0]) + (u[1] - w[1]) * (v[1] - w[1]) < 0.0
        })
        .count()
}

#[test]
fn a_surface_completed_to_the_field_keeps_only_the_fields_holes_and_gabriel_sides() {
    // A uniform deployment: its Delaunay triangulation's hull sides span many nodes and
    // bound slivers; sparse links leave coverage gaps.
    let field = Field::lake_and_building(30.0).unwrap();
    let positions = deploy(&field, 800, Deployment::Uniform, 4).unwrap();
    let graph = radio_graph(&positions, 2.2, RadioModel::UnitDisk, 4).unwrap();
    let complete = SurfaceOptions {
        complete_to_field: true,
        ..SurfaceOptions::default()
    };
    let surface = NetworkSurface::build(&graph, &positions, Some(&field), &complete).unwrap();
    assert_eq!(surface.holes.len(), 2);
    assert_eq!(encroached_sides(&surface), 0);
    assert!(surface.fill_triangles > 0);
    // The triangles over the gaps are Delaunay triangles of the nodes in the field.
    let delaunay: std::collections::HashSet<[u32; 3]> = delaunay_triangles(&positions)
        .unwrap()
        .into_iter()
        .map(|mut t| {
            t.sort_unstable();
            t
        })
        .collect();
    for t in surface.mesh.triangles() {
        let mut nodes = t.map(|v| surface.node_of_vertex[v as usize]);
        let p = nodes.map(|v| positions[v as usize]);
        assert!(field.contains_triangle(p));
        nodes.sort_unstable();
        assert!(delaunay.contains(&nodes));
    }
    // Without the completion the gaps stay holes, and the hull's slivers stay unless
    // peeled.
    let kept = NetworkSurface::build(&graph, &positions, Some(&field), &SurfaceOptions::default())
        .unwrap();
    assert!(kept.holes.len() > 2, "{}", kept.holes.len());
    let unpeeled = NetworkSurface::assemble(
        positions.len(),
        delaunay_triangles(&positions)
            .unwrap()
            .into_iter()
            .filter(|t| field.contains_triangle(t.map(|v| positions[v as usize])))
            .collect(),
        &positions,
        Some(&field),
        &DelaunayEdges::new(&delaunay_triangles(&positions).unwrap()),
        &complete,
    )
    .unwrap();
    assert!(encroached_sides(&unpeeled) > 0);
}

#[test]
fn a_triangle_across_a_hole_is_not_in_the_field() {
    let field = Field::rectangle(
        [0.0, 0.0],
        [10.0, 10.0],
        vec![vec![[4.0, 4.0], [6.0, 4.0], [5.0, 6.0]]],
    )
    .unwrap();
    assert!(field.contains_triangle([[1.0, 1.0], [3.0, 1.0], [2.0, 3.0]]));
    // Centroid outside the hole, a side through it.
    assert!(!field.contains_triangle([[3.0, 5.0], [7.0, 5.0], [5.0, 9.0]]));
    // The whole hole inside the triangle.
    assert!(!field.contains_triangle([[0.5, 0.5], [9.5, 0.5], [5.0, 9.5]]));
    // Across a bay of the outer boundary.
    let bay = Field::new(
        vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 10.0],
            [5.0, 2.0],
            [0.0, 10.0],
        ],
        vec![],
    )
    .unwrap();
    assert!(!bay.contains_triangle([[2.0, 6.0], [8.0, 6.0], [5.0, 1.0]]));
}
