//! Hyperbolic uniformization at high genus: the double of a planar disk with `g` holes is a
//! closed surface of genus `g`; its Fuchsian group must satisfy the surface relation to full
//! precision.

use koebe_conformal::hyperbolic::{hyperbolic_uniformization, HyperbolicOptions};
use koebe_mesh::TriMesh;

/// The double of the unit disk with `genus` round holes on a ring, spacing `h`.
fn doubled_disk_with_holes(genus: usize, h: f64) -> TriMesh {
    use std::f64::consts::TAU;
    let holes: Vec<([f64; 2], f64)> = (0..genus)
        .map(|k| {
            let a = TAU * k as f64 / genus as f64;
            ([0.6 * a.cos(), 0.6 * a.sin()], 0.1)
        })
        .collect();
    let (p, t) = koebe_testdata::planar_disk_with_holes(h, &holes);
    let p3: Vec<[f64; 3]> = p.iter().map(|q| [q[0], q[1], 0.0]).collect();
    let (p3, t) = koebe_testdata::midpoint_subdivide(&p3, &t);
    let (p, t) = koebe_testdata::double_along_boundary(&p3, &t);
    TriMesh::new(p, t).unwrap()
}

/// Genus 8 at 16k vertices. The side pairings are the holonomy of the metric (not fitted to
/// laid-out points near the rim); the generators are moved onto their relation (a relative
/// change near 1e-13, what the vertex curvatures of 4e-15 amount to around the polygon) and
/// rounded onto it. Fitted to laid-out points and only evaluated in double-double, the relation
/// error here was 7e-8 and the side relation error 8e-7.
#[test]
fn genus_eight_generators_are_unimodular_and_satisfy_the_relation() {
    let mesh = doubled_disk_with_holes(8, 0.04);
    let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    let r = &map.report;
    assert_eq!(r.genus, 8);
    assert_eq!(map.generators.len(), 16);
    assert!(r.canonical_relation);
    assert!(r.determinant_error < 1e-10, "{}", r.determinant_error);
    assert!(r.relation_error < 1e-9, "{}", r.relation_error);
    assert!(r.side_relation_error < 1e-9, "{}", r.side_relation_error);
    assert!(r.vertex_cycle_error < 1e-8, "{}", r.vertex_cycle_error);
    // The holonomy itself misses its relation by the metric's curvature, and the correction
    // that removes it is a relative change at rounding level.
    assert!(r.holonomy_relation_error > r.side_relation_error);
    assert!(r.group_correction < 1e-11, "{}", r.group_correction);
}

/// Genus 2 to 12 at 15k to 31k vertices: each converges to a flat-curvature metric with a
/// canonical, unimodular basis of 2 g hyperbolic generators whose relation holds to 1e-9
/// (measured: 3e-14 at genus 2, 3e-13 at genus 4, 7e-11 at genus 8, 2e-10 to 6e-10 at genus 12;
/// fitted to laid-out points, genus 12 gave 1e-3 to 1e-2).
#[test]
#[ignore = "extended: genus 2 to 12 at 15k to 31k vertices (about 40 s)"]
fn genus_two_to_twelve() {
    for (g, h) in [
        (2, 0.04),
        (4, 0.04),
        (8, 0.04),
        (12, 0.04),
        (12, 0.034),
        (12, 0.028),
    ] {
        let mesh = doubled_disk_with_holes(g, h);
        let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
        let r = &map.report;
        assert!(r.converged && r.curvature_residual < 1e-10, "{r:?}");
        assert_eq!(map.generators.len(), 2 * g);
        assert!(r.canonical_relation);
        assert!(r.determinant_error < 1e-9, "{}", r.determinant_error);
        assert!(r.min_abs_trace > 2.0, "{}", r.min_abs_trace);
        assert!(r.relation_error <= 1e-9, "genus {g}: {}", r.relation_error);
        assert!(
            r.side_relation_error <= 1e-9,
            "genus {g}: {}",
            r.side_relation_error
        );
        println!(
            "genus {g}, {} vertices: curvature {:.1e}, relation {:.2e}, side relation {:.2e}, \
             vertex cycles {:.2e}, determinant {:.2e}, largest |a| {:.1}, holonomy relation {:.2e}, \
             correction {:.1e}",
            mesh.vertex_count(),
            r.curvature_residual,
            r.relation_error,
            r.side_relation_error,
            r.vertex_cycle_error,
            r.determinant_error,
            map.generators
                .iter()
                .map(|g| g.mobius.a[0].hypot(g.mobius.a[1]))
                .fold(0.0, f64::max),
            r.holonomy_relation_error,
            r.group_correction,
        );
    }
}
