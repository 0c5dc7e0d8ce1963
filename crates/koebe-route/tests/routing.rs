//! End-to-end routing studies on fields with concave holes: greedy forwarding on the virtual
//! coordinates delivers every packet where greedy on the true positions visibly fails, the holes
//! are round in the virtual coordinates, GPSR delivers on the Gabriel graph, and reflections
//! through the hole circles lower the maximum load; bad inputs are refused by name.

use koebe_route::*;

/// A 30 x 20 field with a concave L/C-shaped building and a concave lake.
fn two_holes() -> Field {
    Field::rectangle(
        [0.0, 0.0],
        [30.0, 20.0],
        vec![
            vec![
                [8.0, 5.0],
                [14.0, 5.0],
                [14.0, 15.0],
                [12.0, 15.0],
                [12.0, 7.0],
                [8.0, 7.0],
            ],
            vec![[19.0, 8.0], [25.0, 6.0], [24.0, 14.0], [22.0, 10.0]],
        ],
    )
    .unwrap()
}

/// A 30 x 20 field with one large concave lake in the middle.
fn central_lake() -> Field {
    Field::rectangle(
        [0.0, 0.0],
        [30.0, 20.0],
        vec![vec![
            [9.0, 6.0],
            [21.0, 6.0],
            [21.0, 14.0],
            [15.0, 10.0],
            [9.0, 14.0],
        ]],
    )
    .unwrap()
}

fn options(nodes: usize, model: RadioModel, seed: u64) -> StudyOptions {
    StudyOptions {
        nodes,
        radius: 1.0,
        model,
        deployment: Deployment::PerturbedGrid { jitter: 0.4 },
        seed,
        pairs: 600,
        ..StudyOptions::default()
    }
}

fn stats<'a>(study: &'a Study, name: &str) -> &'a routing::MethodStats {
    &study.method(name).unwrap().stats
}

/// Checks the claims of the method on one study; returns (virtual, reflected) max loads.
fn check_study(study: &Study, label: &str, unit_disk: bool) -> (u64, u64) {
    let field_holes = study.surface.holes.len();
    assert!(field_holes >= 1, "{label}: no hole in the surface");
    assert!(
        study.coordinates.max_circularity < 1e-6,
        "{label}: holes deviate from circles by {:e}",
        study.coordinates.max_circularity
    );
    assert_eq!(study.coordinates.flipped_faces, 0, "{label}");
    let virt = stats(study, "greedy_virtual");
    assert_eq!(
        virt.delivery_rate, 1.0,
        "{label}: greedy on virtual coordinates"
    );
    let truth = stats(study, "greedy_true");
    assert!(
        truth.delivery_rate < 0.9,
        "{label}: greedy on true positions delivers {}",
        truth.delivery_rate
    );
    if unit_disk {
        assert_eq!(stats(study, "gpsr").delivery_rate, 1.0, "{label}: GPSR");
    }
    assert_eq!(
        stats(study, "greedy_reflected").delivery_rate,
        1.0,
        "{label}: reflected"
    );
    // Every delivered walk follows radio links from its source to its target.
    for m in &study.methods {
        for (r, p) in m.routes.iter().zip(&study.packets) {
            assert_eq!(r.path[0], p.source);
            assert_eq!(r.delivered, *r.path.last().unwrap() == p.target);
            for w in r.path.windows(2) {
                assert!(study.graph.has_edge(w[0] as usize, w[1] as usize));
            }
        }
    }
    for (k, r) in study
        .method("greedy_virtual")
        .unwrap()
        .routes
        .iter()
        .enumerate()
    {
        assert!(
            r.hops() as u32 >= study.shortest[k],
            "{label}: shorter than BFS"
        );
    }
    (virt.load_max, stats(study, "greedy_reflected").load_max)
}

/// A 36 x 24 field with three square and rectangular buildings.
fn three_holes() -> Field {
    Field::rectangle(
        [0.0, 0.0],
        [36.0, 24.0],
        vec![
            vec![[6.0, 6.0], [12.0, 6.0], [12.0, 12.0], [6.0, 12.0]],
            vec![[16.0, 10.0], [22.0, 10.0], [22.0, 18.0], [16.0, 18.0]],
            vec![[26.0, 5.0], [31.0, 5.0], [31.0, 11.0], [26.0, 11.0]],
        ],
    )
    .unwrap()
}

#[test]
fn virtual_greedy_delivers_on_unit_disk_graphs_and_reflections_spread_the_load() {
    // Two levels through the two holes' circles and the outer one (ten copies): the most
    // loaded node carries 37 packets instead of 104; the mean load rises from 3.0 to 4.7 and
    // the mean stretch from 1.08 to 1.74, the price of the detours through the copies.
    let study = simulate(&two_holes(), &options(4000, RadioModel::UnitDisk, 1)).unwrap();
    let (plain, reflected) = check_study(&study, "two holes, UDG", true);
    assert!(
        2 * reflected < plain,
        "max load {reflected} with reflections, {plain} without"
    );
}

#[test]
fn reflections_lower_the_maximum_load_around_three_buildings() {
    // Two levels through three hole circles and the outer one (17 copies): 44 packets at the
    // most loaded node instead of 79, the mean load 6.3 instead of 3.5.
    let study = simulate(&three_holes(), &options(4000, RadioModel::UnitDisk, 1)).unwrap();
    assert_eq!(study.surface.holes.len(), 3);
    let (plain, reflected) = check_study(&study, "three buildings", true);
    assert!(
        reflected < plain,
        "max load {reflected} with reflections, {plain} without"
    );
}

#[test]
fn virtual_greedy_delivers_on_quasi_unit_disk_graphs() {
    let model = RadioModel::parse("quasi:0.8:0.5").unwrap();
    let study = simulate(&two_holes(), &options(4500, model, 2)).unwrap();
    check_study(&study, "two holes, quasi-UDG", false);
}

#[test]
fn reflections_lower_the_maximum_load_around_a_central_lake() {
    // Two levels through the lake's circle and the outer one. Without the outer circle the
    // copy through the lake is bounded by the outer circle's image, routes in it crowd along
    // the field's edge, and the most loaded node had 82 packets against 73 without
    // reflections.
    let study = simulate(&central_lake(), &options(4000, RadioModel::UnitDisk, 3)).unwrap();
    let (plain, reflected) = check_study(&study, "central lake", true);
    // Drawn in the covering, the routes that go through a copy leave the domain: into the
    // lake's circle or out of the unit circle; the others stay at the virtual positions.
    let usable: Vec<bool> = study
        .virtual_positions
        .iter()
        .map(|p| p[0].is_finite())
        .collect();
    let lake = study.coordinates.hole_circles[0];
    let mut through_copies = 0;
    let routes = &study.method("greedy_reflected").unwrap().routes;
    for (k, &p) in study.packets.iter().enumerate() {
        let (route, points) =
            study
                .covering
                .route_in_copies(&study.graph, &study.virtual_positions, &usable, p);
        assert_eq!(route.path, routes[k].path);
        assert_eq!(points.len(), route.path.len());
        let outside = |q: [f64; 2]| {
            let d = (q[0] - lake.center[0]).hypot(q[1] - lake.center[1]);
            d < lake.radius * (1.0 - 1e-9) || q[0].hypot(q[1]) > 1.0 + 1e-9
        };
        if points.iter().any(|&q| outside(q)) {
            through_copies += 1;
        } else {
            for (&v, q) in route.path.iter().zip(&points) {
                let p = study.virtual_positions[v as usize];
                assert!(
                    (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9,
                    "{p:?} drawn at {q:?}"
                );
            }
        }
    }
    assert!(through_copies > 0);
    assert!(
        reflected < plain,
        "max load {reflected} with reflections, {plain} without"
    );
}

#[test]
fn bad_inputs_are_refused_by_name() {
    // A disconnected network: two clusters out of range of each other.
    let positions: Vec<[f64; 2]> = (0..20)
        .map(|i| {
            let (x, y) = ((i % 5) as f64 * 0.5, (i / 5 % 2) as f64 * 0.5);
            if i < 10 {
                [x, y]
            } else {
                [x + 50.0, y]
            }
        })
        .collect();
    let graph = radio_graph(&positions, 1.0, RadioModel::UnitDisk, 0).unwrap();
    let e = study_network(positions, graph, None, &StudyOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("disconnected") && e.contains("node 10"), "{e}");
    // A field polygon that intersects itself, and a hole outside the field.
    let e = Field::parse("outer\n0 0\n4 4\n4 0\n0 4\n", "bow.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("outer boundary: intersects itself"), "{e}");
    let e = Field::parse(
        "outer\n0 0\n4 0\n4 4\n0 4\nhole\n9 9\n10 9\n10 10\n",
        "h.txt",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("hole 1: is not inside the outer boundary"),
        "{e}"
    );
    // An edge list naming a node that the file does not define.
    let e = Network::parse_csv("a,0,0\nb,1,0\na,b\nb,zed\n", "net.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("net.csv, line 4") && e.contains("'zed'"), "{e}");
}

#[test]
fn a_pinched_boundary_is_repaired_or_named() {
    // Two triangles that share only a node: its boundary cycle cannot be closed.
    let positions = vec![[0.0, 0.0], [1.0, 0.0], [0.5, 0.8], [2.0, 0.0], [1.5, -0.8]];
    let graph = Graph::from_edges(5, &[[0, 1], [1, 2], [2, 0], [1, 3], [3, 4], [4, 1]]).unwrap();
    let strict = SurfaceOptions {
        repair: false,
        ..SurfaceOptions::default()
    };
    let e = NetworkSurface::build(&graph, &positions, None, &strict)
        .unwrap_err()
        .to_string();
    assert!(e.contains("node 1") && e.contains("2 separate fans"), "{e}");
    let repaired =
        NetworkSurface::build(&graph, &positions, None, &SurfaceOptions::default()).unwrap();
    assert_eq!(repaired.mesh.face_count(), 1);
    assert_eq!(repaired.dropped_triangles, 1);
}
