//! End-to-end tests of `koebe route`: a study in a field with a concave lake (greedy on virtual
//! coordinates delivers every packet, greedy on true positions does not, GPSR does), the report
//! fields, the picture, the embedding of a network from CSV by the circle-domain map and by
//! circle packing, and the refusals of bad inputs by name.

mod common;

use common::{fail, read_json, scratch, succeed};
use serde_json::Value;
use std::path::Path;

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn number(report: &Value, key: &str) -> f64 {
    report[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {report}"))
}

/// A 24 x 16 field (text format) with a concave C-shaped lake in the middle.
const LAKE_FIELD: &str = "# a field with a lake\nouter\n0 0\n24 0\n24 16\n0 16\nhole\n7 4\n17 4\n17 6\n10 6\n10 10\n17 10\n17 12\n7 12\n";

#[test]
fn simulate_reports_every_method_and_draws_the_study() {
    let dir = scratch("simulate");
    let field = dir.join("lake.txt");
    std::fs::write(&field, LAKE_FIELD).unwrap();
    let report = dir.join("study.json");
    let png = dir.join("study.png");
    let out = succeed(&[
        "route",
        "simulate",
        path_str(&field),
        "--nodes",
        "2500",
        "--radius",
        "1",
        "--deployment",
        "grid:0.4",
        "--seed",
        "3",
        "--pairs",
        "400",
        "--reflections",
        "1",
        "--report",
        path_str(&report),
        "--png",
        path_str(&png),
    ]);
    assert!(out.contains("greedy_virtual"), "{out}");
    let r = read_json(&report);
    assert_eq!(number(&r, "nodes"), 2500.0);
    assert!(number(&r, "edges") > 2500.0);
    assert!(number(&r, "holes") >= 1.0);
    assert_eq!(number(&r, "pairs"), 400.0);
    for stage in [
        "deployment",
        "radio_graph",
        "triangulation",
        "flow",
        "routing",
    ] {
        assert!(r["seconds"][stage].as_f64().unwrap() >= 0.0, "{stage}");
    }
    assert!(number(&r, "circularity_max") < 1e-6);
    for method in ["greedy_true", "gpsr", "greedy_virtual", "greedy_reflected"] {
        let m = &r["methods"][method];
        for key in [
            "delivery_rate",
            "stretch_mean",
            "stretch_max",
            "load_max",
            "load_mean",
        ] {
            assert!(m[key].as_f64().is_some(), "{method}.{key}: {m}");
        }
    }
    let rate = |m: &str| number(&r["methods"][m], "delivery_rate");
    assert_eq!(rate("greedy_virtual"), 1.0);
    assert_eq!(rate("greedy_reflected"), 1.0);
    assert_eq!(rate("gpsr"), 1.0);
    assert!(rate("greedy_true") < 0.95, "{}", rate("greedy_true"));
    assert!(number(&r["methods"]["greedy_virtual"], "stretch_mean") >= 1.0);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

/// A network CSV: nodes on a 15 x 11 grid of spacing 1 less a 5 x 3 block in the middle (a
/// hole), each node linked to its neighbours at distance at most 1.5 (axis and diagonal).
fn grid_network_with_hole() -> String {
    let mut nodes = Vec::new();
    for j in 0..11 {
        for i in 0..15 {
            let hole = (5..=9).contains(&i) && (4..=6).contains(&j);
            if !hole {
                nodes.push((format!("s{i}_{j}"), i as f64, j as f64));
            }
        }
    }
    let mut text = String::from("id,x,y\n");
    for (name, x, y) in &nodes {
        text.push_str(&format!("{name},{x},{y}\n"));
    }
    for a in 0..nodes.len() {
        for b in a + 1..nodes.len() {
            let d = (nodes[a].1 - nodes[b].1).hypot(nodes[a].2 - nodes[b].2);
            if d <= 1.5 {
                text.push_str(&format!("{},{}\n", nodes[a].0, nodes[b].0));
            }
        }
    }
    text
}

fn read_rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// Runs `koebe route embed NETWORK -o OUT --report REPORT` with the `extra` options; returns
/// its standard output.
fn embed(network: &Path, out: &Path, report: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "route",
        "embed",
        path_str(network),
        "-o",
        path_str(out),
        "--report",
        path_str(report),
    ];
    args.extend_from_slice(extra);
    succeed(&args)
}

#[test]
fn embed_writes_virtual_coordinates_and_circle_packings() {
    let dir = scratch("embed");
    let network = dir.join("grid.csv");
    std::fs::write(&network, grid_network_with_hole()).unwrap();
    let coords = dir.join("coords.csv");
    let report = dir.join("embed.json");
    embed(&network, &coords, &report, &[]);
    let r = read_json(&report);
    assert_eq!(number(&r, "holes"), 1.0);
    assert!(number(&r, "circularity_max") < 1e-6);
    let rows = read_rows(&coords);
    assert_eq!(rows.len(), 15 * 11 - 15);
    // Every virtual position is in the unit disk, outside the hole circle.
    let circle = &r["hole_circles"][0];
    let (cx, cy) = (
        circle["center"][0].as_f64().unwrap(),
        circle["center"][1].as_f64().unwrap(),
    );
    let radius = circle["radius"].as_f64().unwrap();
    for row in &rows {
        let (x, y): (f64, f64) = (row[1].parse().unwrap(), row[2].parse().unwrap());
        assert!(x.hypot(y) <= 1.0 + 1e-9, "{row:?}");
        assert!((x - cx).hypot(y - cy) >= radius * (1.0 - 1e-6), "{row:?}");
    }

    let packed = dir.join("packing.csv");
    let report = dir.join("packing.json");
    embed(&network, &packed, &report, &["--packing", "maximal"]);
    let r = read_json(&report);
    assert_eq!(r["embedding"], "maximal_packing");
    assert!(number(&r, "tangency_residual") < 1e-10);
    assert!(number(&r, "boundary_residual") < 1e-10);
    // Linked nodes' circles touch, read back from the file.
    let rows = read_rows(&packed);
    let circle = |name: &str| -> [f64; 3] {
        let row = rows.iter().find(|r| r[0] == name).unwrap();
        [1, 2, 3].map(|c| row[c].parse().unwrap())
    };
    for (a, b) in [("s0_0", "s1_0"), ("s4_4", "s4_5"), ("s10_3", "s11_4")] {
        let (p, q) = (circle(a), circle(b));
        let d = (p[0] - q[0]).hypot(p[1] - q[1]);
        assert!((d - p[2] - q[2]).abs() < 1e-9 * (p[2] + q[2]), "{a} {b}");
    }
    // The outer circles touch the unit circle.
    let (x, y, r) = {
        let c = circle("s0_5");
        (c[0], c[1], c[2])
    };
    assert!((1.0 - x.hypot(y) - r).abs() < 1e-9 * r);

    let sphere = dir.join("sphere.csv");
    embed(&network, &sphere, &report, &["--packing", "sphere"]);
    let r = read_json(&report);
    assert_eq!(r["embedding"], "sphere_packing");
    assert!(number(&r, "tangency_residual") < 1e-10);
    assert!(number(&r, "centroid_norm") < 1e-12);
    let rows = read_rows(&sphere);
    assert_eq!(rows[0].len(), 5);
    for row in &rows {
        let c: Vec<f64> = row[1..4].iter().map(|v| v.parse().unwrap()).collect();
        assert!(
            (c[0].hypot(c[1]).hypot(c[2]) - 1.0).abs() < 1e-12,
            "{row:?}"
        );
    }
}

/// An edge list without positions: nodes on a 36 x 24 grid of spacing 1 less a 12 x 8 block in
/// the middle (a hole), each linked to its eight neighbours (axis and diagonal).
fn grid_edges_with_hole() -> String {
    let inside = |i: i32, j: i32| {
        (0..36).contains(&i)
            && (0..24).contains(&j)
            && !((12..24).contains(&i) && (8..16).contains(&j))
    };
    let mut text = String::from("source,target\n");
    for j in 0..24 {
        for i in 0..36 {
            for (di, dj) in [(1, 0), (0, 1), (1, 1), (1, -1)] {
                if inside(i, j) && inside(i + di, j + dj) {
                    text.push_str(&format!("s{i}_{j},s{}_{}\n", i + di, j + dj));
                }
            }
        }
    }
    text
}

#[test]
fn embed_triangulates_an_edge_list_by_landmarks() {
    let dir = scratch("embed_edges");
    let network = dir.join("edges.csv");
    std::fs::write(&network, grid_edges_with_hole()).unwrap();
    let coords = dir.join("coords.csv");
    let report = dir.join("embed.json");
    let out = embed(&network, &coords, &report, &[]);
    assert!(out.contains("landmarks 3 hops apart"), "{out}");
    let r = read_json(&report);
    assert_eq!(number(&r, "holes"), 1.0);
    assert!(number(&r, "circularity_max") < 1e-6);
    assert_eq!(number(&r, "flipped_faces"), 0.0);
    let landmarks = number(&r["landmarks"], "count");
    assert_eq!(number(&r, "surface_nodes"), landmarks);
    let rows = read_rows(&coords);
    assert_eq!(rows.len() as f64, landmarks);
    for row in &rows {
        let (x, y): (f64, f64) = (row[1].parse().unwrap(), row[2].parse().unwrap());
        assert!(x.hypot(y) <= 1.0 + 1e-9, "{row:?}");
    }
    let packed = dir.join("packing.csv");
    let report = dir.join("packing.json");
    embed(
        &network,
        &packed,
        &report,
        &["--packing", "--landmark-spacing", "4"],
    );
    let r = read_json(&report);
    assert!(number(&r, "tangency_residual") < 1e-10);
    assert_eq!(number(&r, "cones"), 1.0);
    assert!(number(&r["landmarks"], "count") < landmarks);
}

#[test]
fn bad_inputs_are_refused_by_name() {
    let dir = scratch("bad");
    let report = dir.join("r.json");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let simulate = |field: &Path| {
        fail(&[
            "route",
            "simulate",
            path_str(field),
            "--nodes",
            "100",
            "--report",
            path_str(&report),
        ])
    };
    let bow = write("bow.txt", "outer\n0 0\n4 4\n4 0\n0 4\n");
    let e = simulate(&bow);
    assert!(e.contains("outer boundary: intersects itself"), "{e}");
    let outside = write(
        "outside.txt",
        "outer\n0 0\n4 0\n4 4\n0 4\nhole\n9 9\n10 9\n10 10\n",
    );
    let e = simulate(&outside);
    assert!(
        e.contains("hole 1: is not inside the outer boundary"),
        "{e}"
    );
    let coords = dir.join("c.csv");
    let embed =
        |network: &Path| fail(&["route", "embed", path_str(network), "-o", path_str(&coords)]);
    let missing = write("missing.csv", "a,0,0\nb,1,0\nc,0,1\na,b\nb,c\nc,zed\n");
    let e = embed(&missing);
    assert!(e.contains("line 6") && e.contains("'zed'"), "{e}");
    let mut two = String::new();
    for (k, (x, y)) in [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (20.0, 0.0),
        (21.0, 0.0),
        (20.0, 1.0),
    ]
    .into_iter()
    .enumerate()
    {
        two.push_str(&format!("n{k},{x},{y}\n"));
    }
    two.push_str("n0,n1\nn1,n2\nn2,n0\nn3,n4\nn4,n5\nn5,n3\n");
    let e = embed(&write("two.csv", &two));
    assert!(
        e.contains("disconnected") && e.contains("2 components"),
        "{e}"
    );
    let e = embed(&write("edges.csv", "source,target\n1,2\n2,3\n3,1\n"));
    assert!(
        e.contains("edges.csv (an edge list without positions")
            && e.contains("no node sees three landmark cells"),
        "{e}"
    );
    let e = fail(&[
        "route",
        "simulate",
        path_str(&write("ok.txt", "outer\n0 0\n4 0\n4 4\n0 4\n")),
        "--model",
        "quasi:2:0.5",
    ]);
    assert!(e.contains("ALPHA"), "{e}");
}
