//! Circle domain map by Koebe's iteration: a planar circle domain maps to itself up to the disk
//! automorphism of the normalization, the circularity error falls geometrically, two loops give
//! the annulus map, wrong topologies are refused.

use koebe_conformal::annulus::{annulus_map, AnnulusOptions};
use koebe_conformal::circle_domain::{circle_domain_map, Circle, CircleDomainOptions};
use koebe_conformal::ConformalError;
use koebe_mesh::TriMesh;

type C = (f64, f64);

fn mul(a: C, b: C) -> C {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}
fn div(a: C, b: C) -> C {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}
fn sub(a: C, b: C) -> C {
    (a.0 - b.0, a.1 - b.1)
}
fn abs(a: C) -> f64 {
    a.0.hypot(a.1)
}

/// The disk automorphism `e^{i t} (z - a) / (1 - conj(a) z)`.
#[derive(Clone, Copy)]
struct Mobius {
    a: C,
    rot: C,
}

impl Mobius {
    fn apply(&self, z: C) -> C {
        mul(
            self.rot,
            div(
                sub(z, self.a),
                sub((1.0, 0.0), mul((self.a.0, -self.a.1), z)),
            ),
        )
    }

    /// Image of a circle: the circle through the images of three of its points.
    fn circle(&self, c: C, r: f64) -> (C, f64) {
        let p = [0.0f64, 2.1, 4.2].map(|t| self.apply((c.0 + r * t.cos(), c.1 + r * t.sin())));
        circumcircle(p)
    }
}

fn circumcircle(p: [C; 3]) -> (C, f64) {
    let (ax, ay) = p[0];
    let (bx, by) = p[1];
    let (cx, cy) = p[2];
    let d = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
    let ux = ((ax * ax + ay * ay) * (by - cy)
        + (bx * bx + by * by) * (cy - ay)
        + (cx * cx + cy * cy) * (ay - by))
        / d;
    let uy = ((ax * ax + ay * ay) * (cx - bx)
        + (bx * bx + by * by) * (ax - cx)
        + (cx * cx + cy * cy) * (bx - ax))
        / d;
    ((ux, uy), abs(sub((ux, uy), p[0])))
}

/// The normalization of the map, computed from the input circles: the automorphism that makes
/// hole `h` concentric, then the rotation that puts hole `next`'s centre on the positive axis.
fn expected_normalization(holes: &[(C, f64)], h: usize, next: usize) -> Mobius {
    let (c, r) = holes[h];
    let d = abs(c);
    let s = 1.0 + d * d - r * r;
    let t = 2.0 * d / (s + (s * s - 4.0 * d * d).sqrt());
    let a = (c.0 * t / d, c.1 * t / d);
    let m = Mobius { a, rot: (1.0, 0.0) };
    let (cn, _) = m.circle(holes[next].0, holes[next].1);
    Mobius {
        a,
        rot: (cn.0 / abs(cn), -cn.1 / abs(cn)),
    }
}

const HOLES: [([f64; 2], f64); 2] = [([0.35, 0.1], 0.22), ([-0.3, -0.25], 0.18)];
const HOLES3: [([f64; 2], f64); 3] = [
    ([0.4, 0.15], 0.18),
    ([-0.35, 0.3], 0.15),
    ([-0.05, -0.45], 0.2),
];

fn planar(spacing: f64, holes: &[([f64; 2], f64)]) -> TriMesh {
    let (p, t) = koebe_testdata::planar_disk_with_holes(spacing, holes);
    TriMesh::from_planar(&p, t).unwrap()
}

/// `max |m(p_i) - uv_i|`: how far a map is from the Mobius image `m` of its input points.
fn image_error(m: &Mobius, points: &[[f64; 2]], uv: &[[f64; 2]]) -> f64 {
    points
        .iter()
        .zip(uv)
        .map(|(p, q)| abs(sub(m.apply((p[0], p[1])), (q[0], q[1]))))
        .fold(0.0, f64::max)
}

/// The worst error of the centres and radii of the hole circles `circles[1..]` against the
/// images under `m` of the input holes.
fn hole_error(m: &Mobius, input: &[(C, f64)], circles: &[Circle]) -> f64 {
    let mut error = 0.0f64;
    for (k, &(c, r)) in input.iter().enumerate() {
        let (ec, er) = m.circle(c, r);
        let got = circles[k + 1];
        error = error
            .max(abs(sub(ec, (got.center[0], got.center[1]))))
            .max((er - got.radius).abs());
    }
    error
}

/// Max distance of the map from the expected Mobius image of the input, and the worst error of
/// the circles' centres and radii.
fn mobius_errors(spacing: f64, holes: &[([f64; 2], f64)]) -> (f64, f64, Vec<f64>) {
    let mesh = planar(spacing, holes);
    let map = circle_domain_map(&mesh, &CircleDomainOptions::default()).unwrap();
    assert!(map.converged, "{:?}", map.circularity_error_per_step);
    assert_eq!(map.flipped_faces, 0);
    let input: Vec<(C, f64)> = holes.iter().map(|&(c, r)| ((c[0], c[1]), r)).collect();
    let m = expected_normalization(&input, 0, 1);
    let points: Vec<[f64; 2]> = mesh.positions().iter().map(|p| [p[0], p[1]]).collect();
    let uv_error = image_error(&m, &points, &map.uv);
    assert_eq!(map.circles.len(), holes.len() + 1);
    let Circle { center, radius } = map.circles[0];
    let outer_error = abs((center[0], center[1])).max((radius - 1.0).abs());
    let circle_error = hole_error(&m, &input, &map.circles).max(outer_error);
    (uv_error, circle_error, map.circularity_error_per_step)
}

#[test]
fn planar_circle_domain_maps_to_its_mobius_image() {
    let (uv_coarse, circles_coarse, steps) = mobius_errors(0.08, &HOLES);
    let (uv_fine, circles_fine, steps_fine) = mobius_errors(0.04, &HOLES);
    println!("circularity per step (spacing 0.08) {steps:?}");
    println!("circularity per step (spacing 0.04) {steps_fine:?}");
    println!(
        "max |uv - T(p)| {uv_coarse:e} -> {uv_fine:e}, circles {circles_coarse:e} -> {circles_fine:e}"
    );
    // Measured: 4.0e-3 -> 2.2e-3 and 5.9e-4 -> 2.8e-4 (first order in the max norm).
    assert!(uv_fine < 0.6 * uv_coarse);
    assert!(circles_fine < 0.6 * circles_coarse);
    assert!(uv_fine < 4e-3 && circles_fine < 5e-4);
}

#[test]
fn stereographic_image_of_a_circle_domain_maps_to_the_same_circles() {
    // The inverse stereographic projection is conformal, so the spherical surface has the circle
    // domain map of its planar preimage.
    let (p, t) = koebe_testdata::planar_disk_with_holes(0.04, &HOLES);
    let lifted: Vec<[f64; 3]> = p
        .iter()
        .map(|&[x, y]| {
            let d = 1.0 + x * x + y * y;
            [2.0 * x / d, 2.0 * y / d, (x * x + y * y - 1.0) / d]
        })
        .collect();
    let mesh = TriMesh::new(lifted, t).unwrap();
    let map = circle_domain_map(&mesh, &CircleDomainOptions::default()).unwrap();
    let input: Vec<(C, f64)> = HOLES.iter().map(|&(c, r)| ((c[0], c[1]), r)).collect();
    let m = expected_normalization(&input, 0, 1);
    let uv_error = image_error(&m, &p, &map.uv);
    let circle_error = hole_error(&m, &input, &map.circles);
    println!(
        "sphere cap: max |uv - T(p)| {uv_error:e}, circles {circle_error:e}, steps {:?}",
        map.circularity_error_per_step
    );
    assert!(map.converged && map.flipped_faces == 0);
    // Measured: 1.7e-3 and 2.4e-4 (the planar mesh of the same spacing: 2.2e-3 and 2.8e-4).
    assert!(uv_error < 3e-3 && circle_error < 5e-4);
}

#[test]
fn circularity_error_falls_geometrically() {
    let mesh = planar(0.05, &HOLES3);
    let options = CircleDomainOptions {
        tolerance: 1e-12,
        ..Default::default()
    };
    let map = circle_domain_map(&mesh, &options).unwrap();
    let e = &map.circularity_error_per_step;
    let holes = HOLES3.len();
    // Steps 0..=holes are the first layout and the fresh first cycle; the corrections follow.
    let ratios: Vec<f64> = (holes + 1..e.len().saturating_sub(holes))
        .filter(|&s| e[s + holes] > 1e-13)
        .map(|s| e[s + holes] / e[s])
        .collect();
    let rate = ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64;
    println!("circularity per step {e:?}");
    println!(
        "per-cycle ratios {ratios:?}, geometric mean {:e}",
        rate.exp()
    );
    println!(
        "{} steps, {} numeric / {} symbolic factorizations, {} fill vertices",
        map.iterations, map.numeric_factorizations, map.symbolic_factorizations, map.fill_vertices
    );
    assert!(map.converged);
    assert!(!ratios.is_empty());
    assert!(ratios.iter().all(|&r| r < 0.7), "{ratios:?}");
    assert!(map.max_circularity_error < 1e-6);
    assert_eq!(map.flipped_faces, 0);
    // One symbolic factorization per configuration, however many steps: the first layout (2),
    // each fill's re-placement, each open hole's Dirichlet block and pinned Laplacian.
    assert_eq!(map.symbolic_factorizations, 2 + 3 * holes);
    assert_eq!(
        map.numeric_factorizations,
        map.symbolic_factorizations + map.iterations - 1 - holes
    );
    // Circles: outer first, then the holes in loop order, disjoint and inside the unit disk.
    assert_eq!(map.circles.len(), holes + 1);
    let c0 = map.circles[0];
    assert!(abs((c0.center[0], c0.center[1])) < 1e-12 && (c0.radius - 1.0).abs() < 1e-12);
    let c1 = map.circles[1];
    assert!(abs((c1.center[0], c1.center[1])) < 1e-10, "{c1:?}");
    let c2 = map.circles[2];
    assert!(c2.center[1].abs() < 1e-10 && c2.center[0] > 0.0, "{c2:?}");
    for (i, a) in map.circles.iter().enumerate().skip(1) {
        assert!(abs((a.center[0], a.center[1])) + a.radius < 1.0);
        for b in map.circles.iter().skip(i + 1) {
            let d = abs(sub((a.center[0], a.center[1]), (b.center[0], b.center[1])));
            assert!(d > a.radius + b.radius);
        }
    }
}

#[test]
fn two_loops_give_the_annulus_map() {
    let (p, t) = koebe_testdata::planar_annulus(48, &[0.3, 0.4, 0.55, 0.75, 1.0]);
    let mesh = TriMesh::from_planar(&p, t).unwrap();
    let annulus = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let map = circle_domain_map(&mesh, &CircleDomainOptions::default()).unwrap();
    println!(
        "inner radius: annulus {} circle domain {}",
        annulus.inner_radius, map.circles[1].radius
    );
    assert!((map.circles[1].radius - annulus.inner_radius).abs() < 1e-12);
    assert_eq!(map.iterations, 1);
    assert!(map.converged && map.max_circularity_error < 1e-12);
    // The same map up to a rotation.
    let ratio = div(
        (map.uv[0][0], map.uv[0][1]),
        (annulus.uv[0][0], annulus.uv[0][1]),
    );
    for (a, b) in map.uv.iter().zip(&annulus.uv) {
        let expected = mul(ratio, (b[0], b[1]));
        assert!(abs(sub(expected, (a[0], a[1]))) < 1e-10);
    }
}

#[test]
fn wrong_topology_is_refused() {
    let (p, t) = koebe_testdata::unit_square_grid(6);
    let disk = TriMesh::from_planar(&p, t).unwrap();
    let (p, t) = koebe_testdata::torus_of_revolution(16, 8, 2.0, 0.5);
    let torus = TriMesh::new(p, t).unwrap();
    for (mesh, what) in [(disk, "genus 0, 1 boundary loop"), (torus, "genus 1")] {
        match circle_domain_map(&mesh, &CircleDomainOptions::default()) {
            Err(ConformalError::Topology {
                map, needs, found, ..
            }) => {
                assert_eq!(map, "circle domain map");
                assert!(needs.contains("at least 2 boundary loops"));
                println!("{found}");
                assert!(found.contains(what), "{found}");
            }
            other => panic!("expected a topology error, got {other:?}"),
        }
    }
}

#[test]
fn bad_options_are_refused() {
    let mesh = planar(0.1, &HOLES);
    for options in [
        CircleDomainOptions {
            outer_loop: Some(3),
            ..Default::default()
        },
        CircleDomainOptions {
            normalized_hole: Some(0),
            ..Default::default()
        },
        CircleDomainOptions {
            tolerance: 0.0,
            ..Default::default()
        },
    ] {
        let result = circle_domain_map(&mesh, &options);
        assert!(
            matches!(result, Err(ConformalError::InvalidArgument(_))),
            "{result:?}"
        );
    }
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn ict_face_with_open_eyes_and_mouth() {
    let path = koebe_testdata::extended("face/face_area_generic_neutral_mesh.obj");
    let mesh = koebe_mesh::io::read_mesh(&path).unwrap().mesh;
    let start = std::time::Instant::now();
    let map = circle_domain_map(&mesh, &CircleDomainOptions::default()).unwrap();
    println!(
        "{} vertices, {} steps in {:.2?}, circularity per step {:?}",
        mesh.vertex_count(),
        map.iterations,
        start.elapsed(),
        map.circularity_error_per_step
    );
    for (c, l) in map.circles.iter().zip(&map.circle_loops) {
        println!(
            "loop {l}: centre ({:.6}, {:.6}) radius {:.6}",
            c.center[0], c.center[1], c.radius
        );
    }
    println!(
        "flipped {}, {} numeric / {} symbolic factorizations",
        map.flipped_faces, map.numeric_factorizations, map.symbolic_factorizations
    );
    assert_eq!(map.circles.len(), 4);
    assert!(map.converged);
    assert!(map.max_circularity_error < 1e-6);
    assert_eq!(map.flipped_faces, 0);
}
