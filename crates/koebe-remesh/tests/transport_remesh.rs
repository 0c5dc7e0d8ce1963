//! Adaptive sampling on the curvature-sensitive map: on an analytic bump the output's vertex
//! density follows the measure `1 / A + C |K| / K_tot` per unit of surface area.

use koebe_mesh::TriMesh;
use koebe_remesh::{mesh_quality, remesh_disk, RemeshOptions, TargetSize};
use std::f64::consts::TAU;

/// Height and width of the bump `z = a exp(-r^2 / s^2)` over the unit disk.
const A: f64 = 0.3;
const S: f64 = 0.3;

/// `f'(r)` and `f''(r)` of the bump's profile.
fn profile(r: f64) -> (f64, f64) {
    let e = (-r * r / (S * S)).exp();
    (
        -2.0 * A * r / (S * S) * e,
        (-2.0 * A / (S * S) + 4.0 * A * r * r / (S * S * S * S)) * e,
    )
}

/// Surface area and integral of `|K|` of the part of the bump over `r0 <= r <= r1`, by the
/// midpoint rule: `dA = sqrt(1 + f'^2) r dr dtheta`, `K = f' f'' / (r (1 + f'^2)^2)`.
fn area_and_curvature(r0: f64, r1: f64) -> (f64, f64) {
    let steps = 20_000;
    let dr = (r1 - r0) / steps as f64;
    let (mut area, mut curvature) = (0.0, 0.0);
    for k in 0..steps {
        let r = r0 + (k as f64 + 0.5) * dr;
        let (d1, d2) = profile(r);
        let da = (1.0 + d1 * d1).sqrt() * r * dr * TAU;
        area += da;
        curvature += (d1 * d2 / (r * (1.0 + d1 * d1).powi(2))).abs() * da;
    }
    (area, curvature)
}

fn bump() -> TriMesh {
    let (points, triangles) = koebe_testdata::planar_disk_with_holes(0.02, &[]);
    let positions = points
        .iter()
        .map(|p| {
            [
                p[0],
                p[1],
                A * (-(p[0] * p[0] + p[1] * p[1]) / (S * S)).exp(),
            ]
        })
        .collect();
    TriMesh::new(positions, triangles).unwrap()
}

/// Output vertices per unit of surface area over the cap `r < 0.2` against the flat ring
/// `0.6 < r < 0.9`, measured and as the measure predicts at curvature weight `c`.
fn cap_over_ring(mesh: &TriMesh, c: f64) -> (f64, f64) {
    let count = |r0: f64, r1: f64| {
        mesh.positions()
            .iter()
            .filter(|p| (r0..r1).contains(&p[0].hypot(p[1])))
            .count() as f64
    };
    let (total_area, total_curvature) = area_and_curvature(0.0, 1.0);
    let density = |r0: f64, r1: f64| {
        let (area, curvature) = area_and_curvature(r0, r1);
        (area / total_area + c * curvature / total_curvature) / area
    };
    let (cap, _) = area_and_curvature(0.0, 0.2);
    let (ring, _) = area_and_curvature(0.6, 0.9);
    let measured = (count(0.0, 0.2) / cap) / (count(0.6, 0.9) / ring);
    (measured, density(0.0, 0.2) / density(0.6, 0.9))
}

#[test]
fn vertex_density_on_a_bump_follows_the_curvature_measure() {
    // Measured: 1.01 for 1 at c = 0 and 11.1 for 11.4 at c = 1 (at c = 3, with point-sampled
    // transport sites, 28.3 for 31.6: the steeper the target, the more splitting lags behind it). The curvature sizing at C = 0,
    // uniform, gives 1.12: the test tells them apart.
    let input = bump();
    for c in [0.0, 1.0] {
        let options = RemeshOptions::new(TargetSize::Vertices(4000)).with_transport_sampling(c);
        let out = remesh_disk(&input, &options).unwrap();
        let q = mesh_quality(&out.mesh, Some(&input)).unwrap();
        eprintln!("c = {c}: {q:?}\n{:?}", out.report);
        let (measured, predicted) = cap_over_ring(&out.mesh, c);
        eprintln!("c = {c}: density ratio {measured:.3}, predicted {predicted:.3}");
        assert!(
            (measured / predicted - 1.0).abs() < 0.1,
            "c = {c}: cap over ring density {measured} against {predicted}"
        );
        assert!(q.min_angle_deg >= 30.0, "min angle {}", q.min_angle_deg);
        assert_eq!(q.flipped_faces, Some(0));
        let n = q.vertices as f64 / 4000.0;
        assert!((n - 1.0).abs() <= 0.05, "{} vertices", q.vertices);
    }
}
