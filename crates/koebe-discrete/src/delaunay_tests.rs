use super::*;

fn square(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    vec![
        [c[0] - r, c[1] - r],
        [c[0] + r, c[1] - r],
        [c[0] + r, c[1] + r],
        [c[0] - r, c[1] + r],
    ]
}

fn regular_polygon(n: usize, r: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            [r * t.cos(), r * t.sin()]
        })
        .collect()
}

fn signed_area(t: &DelaunayTriangulation, f: usize) -> f64 {
    let [a, b, c] = t.triangles[f].map(|v| t.points[v as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

fn min_angle_deg(t: &DelaunayTriangulation, f: usize) -> f64 {
    let p = t.triangles[f].map(|v| t.points[v as usize]);
    (0..3)
        .map(|c| {
            let (o, u, v) = (p[c], p[(c + 1) % 3], p[(c + 2) % 3]);
            let (ux, uy, vx, vy) = (u[0] - o[0], u[1] - o[1], v[0] - o[0], v[1] - o[1]);
            (ux * vy - uy * vx)
                .atan2(ux * vx + uy * vy)
                .abs()
                .to_degrees()
        })
        .fold(f64::INFINITY, f64::min)
}

fn total_area(t: &DelaunayTriangulation) -> f64 {
    (0..t.triangles.len()).map(|f| signed_area(t, f)).sum()
}

fn inside_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

#[test]
fn square_with_hole_is_triangulated_exactly() {
    let outer = square([0.0, 0.0], 1.0);
    let mut hole = square([0.0, 0.0], 0.5);
    hole.reverse();
    let t = constrained_delaunay(&[outer, hole], &[], None).unwrap();
    // A polygon with n vertices and h holes has n + 2h - 2 triangles.
    assert_eq!(t.triangles.len(), 8);
    assert_eq!(t.points.len(), 8);
    assert!((total_area(&t) - 3.0).abs() < 1e-12);
    for f in 0..t.triangles.len() {
        assert!(
            signed_area(&t, f) > 0.0,
            "face {f} is not counter-clockwise"
        );
    }
    for (k, s) in t.source.iter().enumerate() {
        assert_eq!(*s, Some(k as u32));
    }
}

#[test]
fn whole_hull_when_outer_faces_are_kept() {
    let outer = square([0.0, 0.0], 1.0);
    let hole = square([0.0, 0.0], 0.5);
    let options = RefinementOptions::new()
        .with_angle_limit(0.0)
        .exclude_outer_faces(false)
        .keep_constraint_edges(true);
    let t = constrained_delaunay(&[outer, hole], &[], Some(&options)).unwrap();
    assert!((total_area(&t) - 4.0).abs() < 1e-12);
}

#[test]
fn refinement_meets_the_angle_limit_and_area_bound() {
    let outer = regular_polygon(24, 1.0);
    let max_area = 0.01;
    let options = RefinementOptions::new()
        .with_angle_limit(30.0)
        .with_max_area(max_area);
    let t = constrained_delaunay(std::slice::from_ref(&outer), &[], Some(&options)).unwrap();
    assert!(t.refinement_complete);
    let polygon_area = 0.5 * 24.0 * (std::f64::consts::TAU / 24.0).sin();
    assert!((total_area(&t) - polygon_area).abs() < 1e-12);
    let mut worst: f64 = 90.0;
    for f in 0..t.triangles.len() {
        assert!(signed_area(&t, f) > 0.0);
        assert!(signed_area(&t, f) <= max_area * (1.0 + 1e-12));
        worst = worst.min(min_angle_deg(&t, f));
    }
    assert!(worst >= 30.0 - 1e-9, "smallest angle {worst}");
    assert!(t.triangles.len() as f64 >= polygon_area / max_area);
    // The input vertices come first and keep their positions; Steiner points lie in the polygon.
    for (k, s) in t.source.iter().enumerate() {
        match s {
            Some(i) => assert_eq!(t.points[k], outer[*i as usize]),
            None => {
                let p = t.points[k];
                assert!(p[0].hypot(p[1]) <= 1.0 + 1e-12);
            }
        }
    }
    assert_eq!(t.source.iter().filter(|s| s.is_some()).count(), 24);
}

#[test]
fn kept_constraint_edges_keep_the_loop_vertices() {
    let outer = regular_polygon(12, 1.0);
    let options = RefinementOptions::new()
        .with_max_area(0.02)
        .keep_constraint_edges(true);
    let t = constrained_delaunay(std::slice::from_ref(&outer), &[], Some(&options)).unwrap();
    // No Steiner point on the boundary: every point off the loop is strictly inside it.
    let shrunk: Vec<[f64; 2]> = outer.iter().map(|p| [p[0] * 0.999, p[1] * 0.999]).collect();
    for (k, s) in t.source.iter().enumerate() {
        if s.is_none() {
            assert!(inside_polygon(t.points[k], &shrunk), "{:?}", t.points[k]);
        }
    }
}

#[test]
fn holes_stay_empty_after_refinement() {
    let outer = regular_polygon(20, 2.0);
    let hole = regular_polygon(10, 0.7);
    let t = constrained_delaunay(
        &[outer.clone(), hole.clone()],
        &[],
        Some(&RefinementOptions::new().with_max_area(0.05)),
    )
    .unwrap();
    for f in 0..t.triangles.len() {
        let [a, b, c] = t.triangles[f].map(|v| t.points[v as usize]);
        let g = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
        assert!(!inside_polygon(g, &hole), "face {f} lies in the hole");
        assert!(inside_polygon(g, &outer));
    }
    let area = |n: f64, r: f64| 0.5 * n * r * r * (std::f64::consts::TAU / n).sin();
    assert!((total_area(&t) - (area(20.0, 2.0) - area(10.0, 0.7))).abs() < 1e-12);
}

#[test]
fn loose_points_give_a_delaunay_triangulation() {
    let outer = square([0.5, 0.5], 0.5);
    // A deterministic scatter inside the square.
    let points: Vec<[f64; 2]> = (0..60)
        .map(|k| {
            let x = (k as f64 * 0.618_033_988_75).fract();
            let y = (k as f64 * 0.414_213_562_37 + 0.1).fract();
            [0.05 + 0.9 * x, 0.05 + 0.9 * y]
        })
        .collect();
    let t = constrained_delaunay(&[outer], &points, None).unwrap();
    assert_eq!(t.points.len(), 64);
    assert!((total_area(&t) - 1.0).abs() < 1e-12);
    // Empty circumcircles: the constraints are the hull edges, so the result is Delaunay.
    for tri in &t.triangles {
        let [a, b, c] = tri.map(|v| t.points[v as usize]);
        for (k, d) in t.points.iter().enumerate() {
            if tri.contains(&(k as u32)) {
                continue;
            }
            let m = [
                [a[0] - d[0], a[1] - d[1]],
                [b[0] - d[0], b[1] - d[1]],
                [c[0] - d[0], c[1] - d[1]],
            ];
            let n2 = m.map(|r| r[0] * r[0] + r[1] * r[1]);
            let det = m[0][0] * (m[1][1] * n2[2] - n2[1] * m[2][1])
                - m[0][1] * (m[1][0] * n2[2] - n2[1] * m[2][0])
                + n2[0] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            assert!(
                det <= 1e-12,
                "point {k} lies in the circumcircle of {tri:?}"
            );
        }
    }
}

#[test]
fn inserted_points_join_the_triangulation() {
    let outer = regular_polygon(8, 1.0);
    let mut cdt = ConstrainedDelaunay::new(&[outer], &[]).unwrap();
    cdt.insert([0.1, 0.2]).unwrap();
    assert_eq!(cdt.vertex_count(), 9);
    assert!(matches!(
        cdt.insert([0.1, 0.2]),
        Err(DelaunayError::BadInsertion { .. })
    ));
    assert!(matches!(
        cdt.insert([3.0, 0.0]),
        Err(DelaunayError::BadInsertion { .. })
    ));
    let t = cdt.triangulation(true);
    assert_eq!(t.points.len(), 9);
    assert_eq!(t.points[8], [0.1, 0.2]);
    assert_eq!(t.source[8], None);
    assert!(cdt
        .refine(&RefinementOptions::new().with_max_area(0.05))
        .unwrap());
    assert!(cdt.triangulation(true).points.len() > 9);
}

#[test]
fn bad_input_is_named() {
    let bowtie = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    assert!(matches!(
        constrained_delaunay(&[bowtie], &[], None),
        Err(DelaunayError::SelfIntersectingLoop {
            constraint_loop: 0,
            ..
        })
    ));
    let outer = square([0.0, 0.0], 1.0);
    let crossing = square([1.0, 0.0], 0.5);
    assert!(matches!(
        constrained_delaunay(&[outer.clone(), crossing], &[], None),
        Err(DelaunayError::SelfIntersectingLoop {
            constraint_loop: 1,
            ..
        })
    ));
    // A loop edge through a loose point inserted before it.
    let through = vec![[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    assert!(matches!(
        ConstrainedDelaunay::new(&[through], &[[0.0, 0.0]]),
        Err(DelaunayError::SelfIntersectingLoop { edge: 0, .. })
    ));
    assert_eq!(
        constrained_delaunay(std::slice::from_ref(&outer), &[[1.0, 1.0]], None).err(),
        Some(DelaunayError::DuplicatePoint {
            first: 2,
            second: 4
        })
    );
    assert_eq!(
        constrained_delaunay(&[vec![[0.0, 0.0], [1.0, 0.0]]], &[], None).err(),
        Some(DelaunayError::ShortLoop {
            constraint_loop: 0,
            vertices: 2
        })
    );
    assert!(matches!(
        constrained_delaunay(&[outer], &[[f64::NAN, 0.0]], None),
        Err(DelaunayError::BadCoordinate { vertex: 4, .. })
    ));
}

#[test]
fn interior_constraints_are_kept_and_bound_nothing() {
    // A square with a hole, crossed by a zigzag feature line from the outer loop's corner to
    // the hole's corner; after refinement the region's area is unchanged (no face dropped or
    // added by the feature line) and the line's edges are edges of the triangulation.
    let outer = square([0.0, 0.0], 2.0);
    let hole = square([0.0, 0.0], 0.5);
    let line = [[-1.2, -1.6], [-0.8, -0.9]];
    let mut cdt = ConstrainedDelaunay::new(&[outer.clone(), hole.clone()], &line).unwrap();
    // Vertices: outer 0..4, hole 4..8, the line's points 8 and 9.
    for (a, b) in [(0, 8), (8, 9), (9, 4)] {
        cdt.add_interior_constraint(a, b).unwrap();
    }
    let options = RefinementOptions::new()
        .with_max_area(0.05)
        .keep_constraint_edges(true);
    assert!(cdt.refine(&options).unwrap());
    let t = cdt.triangulation(true);
    assert!((total_area(&t) - (16.0 - 1.0)).abs() < 1e-12);
    let index = |i: u32| t.source.iter().position(|s| *s == Some(i)).unwrap() as u32;
    for (a, b) in [(0, 8), (8, 9), (9, 4)] {
        let (a, b) = (index(a), index(b));
        let present = t
            .triangles
            .iter()
            .any(|f| (0..3).any(|c| (f[c], f[(c + 1) % 3]) == (a, b)));
        let reverse = t
            .triangles
            .iter()
            .any(|f| (0..3).any(|c| (f[c], f[(c + 1) % 3]) == (b, a)));
        assert!(present && reverse, "edge {a}-{b} is not an interior edge");
    }
    for f in 0..t.triangles.len() {
        let [a, b, c] = t.triangles[f].map(|v| t.points[v as usize]);
        let g = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
        assert!(!inside_polygon(g, &hole) && inside_polygon(g, &outer));
    }
    // A second line crossing the first, a missing vertex, and a loop edge's twin are refused or
    // accepted as they should be.
    let mut cdt = ConstrainedDelaunay::new(&[outer], &[[-1.0, 0.0], [1.0, 0.0]]).unwrap();
    cdt.add_interior_constraint(4, 5).unwrap();
    assert!(matches!(
        cdt.add_interior_constraint(0, 2),
        Err(DelaunayError::BadConstraintEdge { from: 0, to: 2 })
    ));
    assert!(cdt.add_interior_constraint(4, 9).is_err());
    assert!(cdt.add_interior_constraint(0, 1).is_ok());
}

#[test]
fn a_panic_inside_spade_is_caught_without_a_message() {
    // The panic hook is process-wide, so the check runs in a child process of this test binary:
    // a panic inside the guard is an error and prints nothing, one outside it still prints.
    const CHILD: &str = "KOEBE_DELAUNAY_GUARD_CHILD";
    if std::env::var_os(CHILD).is_some() {
        let e = guarded(|| -> usize { panic!("spade lost a point") }).unwrap_err();
        assert_eq!(
            e,
            DelaunayError::Internal {
                reason: "spade lost a point".to_string()
            }
        );
        assert!(std::panic::catch_unwind(|| panic!("a panic elsewhere")).is_err());
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "--exact",
            "delaunay::tests::a_panic_inside_spade_is_caught_without_a_message",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("1 passed"), "{stdout}");
    assert!(!stderr.contains("spade lost a point"), "{stderr}");
    assert!(stderr.contains("a panic elsewhere"), "{stderr}");
}
