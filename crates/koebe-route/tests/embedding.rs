//! The virtual layout is an embedding where the discrete circle-domain map alone is not: at a
//! sharp spike of a lake the map put a hole node past its neighbour on the circle (greedy on
//! the virtual coordinates then left packets stuck there), and an ear of a hole (a node with a
//! single triangle on the hole's cycle) always folds once the hole is round.

mod common;

use koebe_route::*;

/// The benchmark's network of `n` nodes (perturbed grid, radio `model` of range `range`: unit
/// disks of 2.5 give about 20 links per node, of 1.65 about 7) with `seed`.
fn network(n: usize, range: f64, model: &str, seed: u64) -> (Field, Vec<[f64; 2]>, Graph) {
    let field = Field::lake_and_building((n as f64 / 1.1 / 0.85).sqrt()).unwrap();
    let positions = deploy(&field, n, Deployment::PerturbedGrid { jitter: 0.4 }, seed).unwrap();
    let model = RadioModel::parse(model).unwrap();
    let graph = radio_graph(&positions, range, model, seed).unwrap();
    (field, positions, graph)
}

/// A study's surface options with the coverage gaps of more than
/// [`STUDY_FILL_CYCLES`] nodes kept as holes (the surface not completed to the field), as for
/// a network given without its field: the cases of the conformal map's own repairs.
fn gaps_kept() -> SurfaceOptions {
    SurfaceOptions {
        complete_to_field: false,
        ..StudyOptions::default().surface
    }
}

/// The network's surface with `options`.
fn surface_with(
    field: &Field,
    positions: &[[f64; 2]],
    graph: &Graph,
    options: &SurfaceOptions,
) -> NetworkSurface {
    NetworkSurface::build(graph, positions, Some(field), options).unwrap()
}

/// With a study's surface options: every cycle of the surface goes around its circle in order and every triangle is positive;
/// with `deliver`, greedy on the virtual coordinates (with the relay links of the layout's
/// Delaunay edges) delivers all of 4000 packets, each hop a radio link.
fn check_embedding(
    n: usize,
    range: f64,
    model: &str,
    seed: u64,
    deliver: bool,
) -> VirtualCoordinates {
    let (field, positions, graph) = network(n, range, model, seed);
    check_network(&field, &positions, &graph, &gaps_kept(), deliver)
}

/// [`check_embedding`] on a given network with surface `options`.
fn check_network(
    field: &Field,
    positions: &[[f64; 2]],
    graph: &Graph,
    options: &SurfaceOptions,
    deliver: bool,
) -> VirtualCoordinates {
    let surface = surface_with(field, positions, graph, options);
    assert!(surface.holes.len() >= 2, "the lake and the building");
    let coords = common::round_virtual_coordinates(&surface);
    for (h, hole) in surface.holes.iter().enumerate() {
        let c = coords.hole_circles[h].center;
        let m = hole.len();
        for k in 0..m {
            let (a, b) = (
                coords.uv[hole[k] as usize],
                coords.uv[hole[(k + 1) % m] as usize],
            );
            let cross = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
            assert!(
                cross < 0.0,
                "hole {h}: vertices {k} and {} out of order",
                k + 1
            );
        }
    }
    if !deliver {
        return coords;
    }
    common::assert_greedy_delivers(&surface, graph, &coords.uv, 4000, 7);
    coords
}

#[test]
fn a_hole_node_put_past_its_neighbour_is_put_back_and_greedy_delivers() {
    // Without the reordering a lake node overtook its cycle neighbour on the circle and 1.4%
    // of the packets were stuck.
    let coords = check_embedding(4000, 2.5, "udg", 3, true);
    assert!(coords.reordered_vertices > 0);
}

#[test]
#[ignore = "8000 and 30000 nodes: about 20 s in a debug build"]
fn the_benchmark_networks_are_embedded_and_greedy_delivers() {
    // 8000 nodes, seed 1: an ear on the lake's cycle folded; 30000 nodes, seed 1: greedy on
    // the virtual coordinates delivered 99.44% of the benchmark's packets.
    check_embedding(8000, 2.5, "udg", 1, true);
    check_embedding(30000, 2.5, "udg", 1, true);
}

#[test]
fn a_sparse_network_with_coverage_holes_is_embedded_and_greedy_delivers() {
    // About 7 links per node: four holes (the lake, the building and two coverage holes) and
    // 91 small coverage holes filled. The Koebe iteration put a hole node past its neighbour
    // during a step, the fill re-placed in that hole folded and the next Laplacian block was
    // not positive definite. Greedy used to strand 20 of the 4000 packets on the cycles of
    // filled coverage holes, whose fill triangles' sides are not radio links.
    let coords = check_embedding(2000, 1.65, "udg", 3, true);
    assert!(coords.reordered_vertices > 0);
}

#[test]
fn sparse_networks_whose_hole_fills_turn_over_are_embedded_and_greedy_delivers() {
    // About 7 links per node, seed 1: a step bent a round hole's boundary inward under fill
    // triangles with three boundary corners; they turned over and the next Laplacian block was
    // not positive definite. Once embedded, greedy on the surface's own edges stranded 15 of
    // the 4000 packets where the map compresses a corridor: a thin triangle hid the target
    // from a node a few thousandths away (the layout's Delaunay edges join them).
    check_embedding(2000, 1.65, "udg", 1, true);
}

#[test]
fn a_quasi_unit_disk_network_whose_first_layout_put_a_hole_node_back_is_embedded() {
    // Links up to 0.7 of the range always, beyond it half of them: the first layout (the
    // annulus map with the other hole closed) put a node of the open hole past its neighbour,
    // and the hole's fill could not be laid out ("intersects itself").
    check_embedding(2000, 2.5, "quasi:0.7:0.5", 1, true);
}

#[test]
fn sparse_and_quasi_unit_disk_networks_with_many_coverage_holes_are_embedded() {
    // With coverage holes of up to 12 nodes filled, these kept 11 and 8 holes with corridors
    // one triangle wide: the layout of seed 2 (about 7 links per node) did not wind once
    // around a hole, and the quasi-unit-disk network (ALPHA 0.6) stopped at the step limit
    // with holes round to 0.3 and 376 triangles turned over. Filled up to 30 nodes, the lake
    // and the building are left and greedy delivers.
    check_embedding(2000, 1.65, "udg", 2, true);
    check_embedding(2000, 2.5, "quasi:0.6:0.5", 1, true);
}

#[test]
fn a_network_too_sparse_for_the_map_is_refused_not_laid_out_folded() {
    // About 6 links per node: the Koebe iteration stops at its step limit with triangles
    // turned over; greedy on such a layout strands most packets.
    // Kept as holes, coverage gaps run beside the field's holes in corridors one triangle
    // wide.
    let (field, positions, graph) = network(1000, 1.5, "udg", 1);
    let surface = surface_with(&field, &positions, &graph, &gaps_kept());
    let e = virtual_coordinates(&surface, &VirtualOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("did not converge") && e.contains("turned over"),
        "{e}"
    );
}

#[test]
fn sparse_networks_triangulated_over_their_gaps_are_embedded_and_greedy_delivers() {
    // About 6 links per node (refused above with the gaps kept as holes) and 7: triangulated
    // over the gaps, the surface's holes are the lake and the building.
    let options = StudyOptions::default().surface;
    assert!(options.complete_to_field);
    for (n, range, seed) in [(1000, 1.5, 1), (1000, 1.5, 2), (2000, 1.65, 1)] {
        let (field, positions, graph) = network(n, range, "udg", seed);
        let coords = check_network(&field, &positions, &graph, &options, true);
        assert_eq!(coords.hole_circles.len(), 2, "{n} nodes, seed {seed}");
    }
}

#[test]
fn a_uniform_quasi_unit_disk_network_is_embedded_and_greedy_delivers() {
    // 4000 nodes placed uniformly, links up to 0.7 of the range 1.8 always, beyond it half of
    // them. With the gaps kept as holes, all three holes of the field merged with the outer
    // boundary through coverage gaps and 904 triangles turned over; triangulated over the
    // gaps but with the slivers of the convex hull kept, 3233 turned over.
    let field = Field::parse(
        "outer\n0 0\n60 0\n60 40\n0 40\n\
         hole\n8 8\n20 6\n24 14\n17 12\n12 20\n6 16\n\
         hole\n34 22\n46 20\n50 30\n44 26\n38 33\n\
         hole\n30 4\n40 4\n40 8\n34 8\n34 14\n30 14\n",
        "two lakes and a building",
    )
    .unwrap();
    let positions = deploy(&field, 4000, Deployment::Uniform, 2).unwrap();
    let model = RadioModel::parse("quasi:0.7:0.5").unwrap();
    let graph = radio_graph(&positions, 1.8, model, 2).unwrap();
    let options = StudyOptions::default().surface;
    let coords = check_network(&field, &positions, &graph, &options, true);
    assert_eq!(coords.hole_circles.len(), 3);
    let kept = surface_with(&field, &positions, &graph, &gaps_kept());
    assert!(virtual_coordinates(&kept, &VirtualOptions::default()).is_err());
}
