//! Checks shared by the integration tests of virtual coordinates.

use koebe_route::routing::sample_packets;
use koebe_route::*;

/// The circle-domain virtual coordinates of `surface`, checked to be a circle domain (every
/// hole round to 1e-6) without a turned-over triangle.
pub fn round_virtual_coordinates(surface: &NetworkSurface) -> VirtualCoordinates {
    let coords = virtual_coordinates(surface, &VirtualOptions::default()).unwrap();
    assert!(
        coords.max_circularity < 1e-6,
        "{:e}",
        coords.max_circularity
    );
    assert_eq!(coords.flipped_faces, 0);
    coords
}

/// Sends `packets` packets (sampled with `seed` between the surface's nodes) by greedy
/// forwarding on the virtual coordinates `uv` of `surface`, and checks that each travels along
/// links of `graph` and is delivered.
pub fn assert_greedy_delivers(
    surface: &NetworkSurface,
    graph: &Graph,
    uv: &[[f64; 2]],
    packets: usize,
    seed: u64,
) {
    let (virt, usable) = surface.per_node(uv);
    let links = SurfaceLinks::new(surface, graph, uv);
    let router = GreedyRouter::with_links(graph, &virt, Some(&usable), &links);
    for p in sample_packets(&surface.surface_nodes(), packets, seed) {
        let r = router.route(p);
        for w in r.path.windows(2) {
            assert!(graph.has_edge(w[0] as usize, w[1] as usize));
        }
        assert!(
            r.delivered,
            "{p:?} stuck at node {}",
            r.path.last().unwrap()
        );
    }
}
