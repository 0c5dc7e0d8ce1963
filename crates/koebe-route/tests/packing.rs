//! The maximal packing and the packing on the sphere of networks' surfaces: neighbours tangent
//! to round-off, the outer circles touching the unit circle, the sphere packing centred.

use koebe_route::*;

/// The routing benchmark's network of `n` nodes (perturbed grid around a lake and a building,
/// unit disks of 2.5: about 20 links per node).
fn network(n: usize) -> (Field, Vec<[f64; 2]>, Graph) {
    let field = Field::lake_and_building((n as f64 / 1.1 / 0.85).sqrt()).unwrap();
    let positions = deploy(&field, n, Deployment::PerturbedGrid { jitter: 0.4 }, 1).unwrap();
    let graph = radio_graph(&positions, 2.5, RadioModel::UnitDisk, 1).unwrap();
    (field, positions, graph)
}

#[test]
fn a_network_surface_packs_maximally_and_on_the_sphere() {
    let (field, positions, graph) = network(3000);
    let surface = NetworkSurface::build(
        &graph,
        &positions,
        Some(&field),
        &StudyOptions::default().surface,
    )
    .unwrap();
    assert_eq!(surface.holes.len(), 2);
    let p = maximal_packing_embedding(&surface).unwrap();
    assert!(
        p.tangency_residual < 1e-10,
        "{:e} {:e} {} {:?}",
        p.tangency_residual,
        p.curvature_residual,
        p.iterations,
        p.boundary_residual
    );
    assert!(p.boundary_residual.unwrap() < 1e-10);
    assert_eq!(p.flipped_faces, 0);
    assert_eq!(p.cones, 2);
    for (c, r) in p.centers.iter().zip(&p.radii) {
        assert!(c[0].hypot(c[1]) + r <= 1.0 + 1e-12);
    }
    for &v in &surface.outer {
        let (c, r) = (p.centers[v as usize], p.radii[v as usize]);
        assert!((1.0 - c[0].hypot(c[1]) - r).abs() < 1e-10 * r);
    }
    let s = sphere_packing_embedding(&surface).unwrap();
    assert!(s.tangency_residual < 1e-10, "{:e}", s.tangency_residual);
    assert!(s.centroid_norm < 1e-12);
    assert_eq!(s.centers.len(), surface.vertex_count());
    // Spread over the sphere: circles in every octant.
    for octant in 0..8 {
        let sign = |k: usize| if octant >> k & 1 == 1 { 1.0 } else { -1.0 };
        assert!(s
            .centers
            .iter()
            .any(|c| (0..3).all(|k| sign(k) * c[k] > 0.0)));
    }
}

#[test]
fn an_edge_list_is_packed_maximally_and_on_the_sphere() {
    let (_, _, graph) = network(2000);
    let mut text = String::new();
    for [a, b] in graph.edges() {
        text.push_str(&format!("{a},{b}\n"));
    }
    let net = Network::parse_csv(&text, "edges.csv").unwrap();
    let e = embed_network(&net, "edges.csv", EmbedMethod::MaximalPacking).unwrap();
    let p = e.packing.as_ref().unwrap();
    assert!(p.tangency_residual < 1e-10 && p.boundary_residual.unwrap() < 1e-10);
    let report = e.report(&net, "edges.csv");
    assert_eq!(report["embedding"], "maximal_packing");
    let e = embed_network(&net, "edges.csv", EmbedMethod::SpherePacking).unwrap();
    let s = e.sphere.as_ref().unwrap();
    assert!(s.tangency_residual < 1e-10);
    assert_eq!(e.csv(&net).lines().next(), Some("node,x,y,z,radius"));
}
