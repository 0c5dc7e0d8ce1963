//! Normalization: a disk automorphism is undone by the area-centroid normalization, and a
//! similarity by the vertex-anchored one.

mod disk_support;

use disk_support::*;
use koebe_conformal::normalize::{
    area_centroid, normalize_disk, normalize_similarity, signed_area, Alignment, Anchor,
    DiskAutomorphism, Scale,
};

#[test]
fn area_centroid_normalization_undoes_a_disk_automorphism() {
    // The ring mesh is 6-fold symmetric, so its area centroid is the origin; move it by an
    // automorphism and normalize back.
    let (p, t) = ring_disk(8, |_, _| 0.0);
    let c = area_centroid(&p, &t);
    assert!(c[0].hypot(c[1]) < 1e-15);
    let m = DiskAutomorphism {
        a: [0.35, -0.2],
        rotation: 0.9,
    };
    let moved: Vec<[f64; 2]> = p.iter().map(|&z| m.apply(z)).collect();
    let b0 = 1 + 6 * (1..8).sum::<usize>();
    let align = Some(Alignment {
        vertex: b0,
        angle: 0.0,
    });
    let (back, info) = normalize_disk(&moved, &t, Anchor::AreaCentroid, align, 1e-13, 100).unwrap();
    assert!(info.converged, "{info:?}");
    assert!(info.residual < 1e-13);
    let err = max_distance(&back, &p);
    println!(
        "centroid normalization: {} iterations, error {err:.3e}",
        info.iterations
    );
    assert!(err < 1e-10, "{err}");
    assert!(signed_area(&back, &t) > 0.0);
    // A vertex anchor puts that vertex at the origin exactly.
    let (back, _) = normalize_disk(&moved, &t, Anchor::Vertex(0), align, 0.0, 0).unwrap();
    assert!(max_distance(&back, &p) < 1e-12);
}

#[test]
fn similarity_normalization_undoes_a_similarity() {
    let (p, t) = ring_disk(4, wobble);
    let moved: Vec<[f64; 2]> = p
        .iter()
        .map(|z| {
            [
                3.0 * (0.6 * z[0] - 0.8 * z[1]) + 5.0,
                3.0 * (0.8 * z[0] + 0.6 * z[1]) - 1.0,
            ]
        })
        .collect();
    let b0 = 1 + 6 * (1..4).sum::<usize>();
    let angle = p[b0][1].atan2(p[b0][0]);
    let back = normalize_similarity(
        &moved,
        &t,
        Anchor::Vertex(0),
        Some(Alignment { vertex: b0, angle }),
        Scale::UnitRadius,
    )
    .unwrap();
    assert!(max_distance(&back, &p) < 1e-12);
    let err = normalize_disk(&moved, &t, Anchor::Vertex(0), None, 0.0, 0).unwrap_err();
    assert!(err.to_string().contains("outside the unit disk"), "{err}");
}
