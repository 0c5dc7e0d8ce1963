//! Networks without positions: generated with known positions, which are then withheld; the
//! landmark complex of their links alone must be a disk whose holes go around the field's
//! holes (checked on the withheld positions), and greedy forwarding on its virtual
//! coordinates must deliver every packet between landmarks.

mod common;

use koebe_mesh::topology::Topology;
use koebe_route::*;
use std::f64::consts::PI;

/// The winding number of the closed polygon `ring` around `p`.
fn winding(ring: &[[f64; 2]], p: [f64; 2]) -> i64 {
    let mut turn = 0.0;
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        let (u, v) = ([a[0] - p[0], a[1] - p[1]], [b[0] - p[0], b[1] - p[1]]);
        turn += (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1]);
    }
    (turn / (2.0 * PI)).round() as i64
}

/// A point inside the simple polygon `ring`: the midpoint of the first chord through the
/// centroid's height that lies inside.
fn inside_point(ring: &[[f64; 2]]) -> [f64; 2] {
    let m = ring.len() as f64;
    let y = ring.iter().map(|p| p[1]).sum::<f64>() / m + 1e-7;
    let mut xs: Vec<f64> = (0..ring.len())
        .filter_map(|k| {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            ((a[1] > y) != (b[1] > y)).then(|| a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
        })
        .collect();
    xs.sort_by(f64::total_cmp);
    [(xs[0] + xs[1]) / 2.0, y]
}

/// Builds the landmark surface of `graph` (positions withheld) and checks it: a connected
/// oriented manifold disk with one hole around each hole of `field` (winding once around a
/// point of it at the withheld `positions`, and around no other hole's point), virtual
/// coordinates with round holes and no triangle turned over, and greedy forwarding (with the
/// relay paths of the layout's Delaunay edges) delivering 4000 packets between landmarks, every
/// hop a radio link. Returns the surface and its landmarks.
fn check(
    field: &Field,
    positions: &[[f64; 2]],
    graph: &Graph,
    options: &LandmarkOptions,
) -> (NetworkSurface, Landmarks) {
    let (surface, landmarks) = NetworkSurface::from_connectivity(graph, options).unwrap();
    let topology = Topology::new(&surface.mesh).unwrap();
    assert!(topology.manifold && topology.consistently_oriented);
    assert_eq!(topology.components, 1);
    assert_eq!(topology.genus, Some(0));
    assert_eq!(
        surface.holes.len(),
        field.holes().len(),
        "holes of {} landmarks",
        landmarks.nodes.len()
    );
    let points: Vec<[f64; 2]> = field.holes().iter().map(|h| inside_point(h)).collect();
    let ring = |cycle: &[u32]| -> Vec<[f64; 2]> {
        cycle
            .iter()
            .map(|&v| positions[surface.node_of_vertex[v as usize] as usize])
            .collect()
    };
    for (h, cycle) in surface.holes.iter().enumerate() {
        let around: Vec<i64> = points.iter().map(|&p| winding(&ring(cycle), p)).collect();
        assert_eq!(
            around.iter().filter(|&&w| w != 0).count(),
            1,
            "hole {h} winds {around:?} around the field's holes"
        );
    }
    for &p in &points {
        assert_eq!(winding(&ring(&surface.outer), p).abs(), 1);
    }
    for &v in &surface.node_of_vertex {
        assert_eq!(landmarks.nodes[landmarks.cell[v as usize] as usize], v);
    }
    let coords = common::round_virtual_coordinates(&surface);
    common::assert_greedy_delivers(&surface, graph, &coords.uv, 4000, 11);
    (surface, landmarks)
}

/// `n` nodes of `deployment` in `field`, linked by unit disks of radius `range`.
fn network(
    field: &Field,
    n: usize,
    deployment: Deployment,
    range: f64,
    seed: u64,
) -> (Vec<[f64; 2]>, Graph) {
    let positions = deploy(field, n, deployment, seed).unwrap();
    let graph = radio_graph(&positions, range, RadioModel::UnitDisk, seed).unwrap();
    (positions, graph)
}

#[test]
fn a_lake_and_a_building_are_the_holes_of_the_landmark_surface() {
    // 2000 nodes on a perturbed grid, about 20 links per node.
    let field = Field::lake_and_building((2000.0f64 / 1.1 / 0.85).sqrt()).unwrap();
    let grid = Deployment::PerturbedGrid { jitter: 0.4 };
    for seed in [1, 2] {
        let (positions, graph) = network(&field, 2000, grid, 2.5, seed);
        let (surface, landmarks) = check(&field, &positions, &graph, &LandmarkOptions::default());
        assert!(landmarks.nodes.len() > 60, "{}", landmarks.nodes.len());
        // A landmark whose cell is met by no witnessed triangle the surface keeps is left out.
        let on = surface.vertex_count();
        assert!(on <= landmarks.nodes.len() && 10 * on >= 9 * landmarks.nodes.len());
    }
}

#[test]
fn a_uniform_network_around_a_large_central_hole_is_a_ring() {
    let field = Field::rectangle(
        [0.0, 0.0],
        [40.0, 40.0],
        vec![vec![[14.0, 14.0], [26.0, 14.0], [26.0, 26.0], [14.0, 26.0]]],
    )
    .unwrap();
    let (positions, graph) = network(&field, 2500, Deployment::Uniform, 2.0, 3);
    check(&field, &positions, &graph, &LandmarkOptions::default());
    // Wider cells (landmarks 4 hops apart) see the same hole in a denser network of shorter
    // links, whose ring around the hole is as many cells wide.
    let (positions, graph) = network(&field, 5000, Deployment::Uniform, 1.5, 3);
    let (_, landmarks) = check(
        &field,
        &positions,
        &graph,
        &LandmarkOptions {
            spacing: 4,
            ..LandmarkOptions::default()
        },
    );
    assert!(landmarks.nodes.len() > 40);
}

#[test]
fn an_edge_list_is_embedded_and_packed_from_its_links_alone() {
    // The CSV of an edge list: nodes named by the links, no positions.
    let field = Field::rectangle(
        [0.0, 0.0],
        [24.0, 24.0],
        vec![vec![[8.0, 8.0], [16.0, 8.0], [16.0, 16.0], [8.0, 16.0]]],
    )
    .unwrap();
    let (_, graph) = network(
        &field,
        900,
        Deployment::PerturbedGrid { jitter: 0.3 },
        2.5,
        5,
    );
    let mut text = String::from("source,target\n");
    for [a, b] in graph.edges() {
        text.push_str(&format!("n{a},n{b}\n"));
    }
    let net = Network::parse_csv(&text, "edges.csv").unwrap();
    assert!(net.positions.is_none());
    let embedding = embed_network(&net, "edges.csv", EmbedMethod::CircleDomain).unwrap();
    assert_eq!(embedding.surface.holes.len(), 1);
    let coords = embedding.coordinates.as_ref().unwrap();
    assert!(coords.max_circularity < 1e-6);
    let report = embedding.report(&net, "edges.csv");
    let count = embedding.landmarks.as_ref().unwrap().nodes.len();
    assert_eq!(report["landmarks"]["count"], count);
    assert_eq!(report["surface_nodes"], count);
    let rows = embedding.csv(&net);
    assert_eq!(rows.lines().count(), count + 1);
    let packed = embed_network(&net, "edges.csv", EmbedMethod::CirclePacking).unwrap();
    let p = packed.packing.as_ref().unwrap();
    assert!(p.tangency_residual < 1e-10, "{:e}", p.tangency_residual);
    assert_eq!(p.flipped_faces, 0);
    assert_eq!(p.cones, 1);
}

#[test]
fn networks_that_cannot_be_triangulated_by_landmarks_are_refused_by_name() {
    let triangle = Graph::from_edges(3, &[[0, 1], [1, 2], [2, 0]]).unwrap();
    let e = NetworkSurface::from_connectivity(&triangle, &LandmarkOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("no node sees three landmark cells"), "{e}");
    let e = NetworkSurface::from_connectivity(
        &triangle,
        &LandmarkOptions {
            spacing: 1,
            ..LandmarkOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, RouteError::InvalidArgument(_)), "{e}");
    let two = Graph::from_edges(6, &[[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3]]).unwrap();
    let e = NetworkSurface::from_connectivity(&two, &LandmarkOptions::default()).unwrap_err();
    assert!(matches!(e, RouteError::Disconnected { .. }), "{e}");
}
