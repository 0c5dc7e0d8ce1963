//! Cone flattening: greedy cones on a disk lower the area distortion; given cones on a sphere
//! give a seamless layout whose seam rotations are the cone holonomies.

use koebe_conformal::flow::{cone_flatten, ConeOptions, ConePlacement};
use koebe_discrete::intrinsic::IntrinsicTriangulation;
use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

/// Options placing `count` greedy cones, the rest default.
fn greedy(count: usize) -> ConeOptions {
    ConeOptions {
        placement: ConePlacement::Greedy { count },
        ..ConeOptions::default()
    }
}

#[test]
fn greedy_cones_reduce_area_distortion_of_a_hemisphere() {
    let mesh = read_mesh(&koebe_testdata::bundled("meshes/bff_hemisphere.obj"))
        .unwrap()
        .mesh;
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let options = greedy(4);
    let r = cone_flatten(&tri, &options).unwrap();
    let without = r.distortion_without_cones.unwrap();
    println!(
        "hemisphere ({} vertices): cones {:?}; |log area ratio| with cones {:?}, without {:?}; residual {:.1e}, {} flips, seam gap {:.1e}",
        tri.vertex_count(),
        r.cones,
        r.distortion,
        without,
        r.flow.curvature_residual,
        r.flow.flips,
        r.seam_gap
    );
    assert_eq!(r.cones.len(), 4);
    assert!(r.flow.converged && r.flow.curvature_residual < 1e-10);
    assert!(r.seam_gap < 1e-9);
    assert!(r.distortion.max < without.max);
    assert!(r.distortion.mean < without.mean);
}

#[test]
fn sphere_with_twelve_cones_lays_out_seamlessly() {
    let (p, t) = koebe_testdata::icosphere(2);
    let mesh = TriMesh::new(p, t).unwrap();
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    // The twelve icosahedron vertices, each with curvature 4 pi / 12.
    let cones: Vec<(usize, f64)> = (0..12).map(|v| (v, PI / 3.0)).collect();
    let options = ConeOptions {
        placement: ConePlacement::Given(cones),
        ..ConeOptions::default()
    };
    let r = cone_flatten(&tri, &options).unwrap();
    println!(
        "icosphere: residual {:.1e}, {} iterations, {} flips, seam gap {:.1e}, {} seams, distortion {:?}",
        r.flow.curvature_residual,
        r.flow.iterations,
        r.flow.flips,
        r.seam_gap,
        r.seams.len(),
        r.distortion
    );
    assert!(r.flow.converged && r.flow.curvature_residual < 1e-10);
    assert!(r.seam_gap < 1e-9);
    // Every seam rotation is a product of cone holonomies: a multiple of pi / 3.
    for m in &r.seams {
        let angle = m.motion.m[0].arg();
        let k = angle / (PI / 3.0);
        assert!(
            (k - k.round()).abs() < 1e-8,
            "seam {} turns by {angle}",
            m.edge
        );
    }
    // Cones summing to anything but 4 pi are refused.
    let bad = ConeOptions {
        placement: ConePlacement::Given((0..12).map(|v| (v, 0.3)).collect()),
        ..ConeOptions::default()
    };
    assert!(cone_flatten(&tri, &bad).is_err());
}

/// Greedy cones on a closed genus-0 surface: seeds by farthest-point sampling, then the vertex
/// of largest `|u|`; the curvatures sum to `4 pi`, each below `2 pi`, and the layout closes up.
/// Rounded to multiples of `pi / 2`, the sum stays `4 pi` exactly. Fewer than 3 cones cannot
/// carry `4 pi` and are refused.
#[test]
fn greedy_cones_on_a_sphere_carry_four_pi() {
    let (p, t) = koebe_testdata::cube_sphere(8);
    let mesh = TriMesh::new(p, t).unwrap();
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    for (count, quantum) in [(6, None), (8, Some(PI / 2.0))] {
        let options = ConeOptions {
            placement: ConePlacement::Greedy { count },
            quantum,
            ..ConeOptions::default()
        };
        let r = cone_flatten(&tri, &options).unwrap();
        let total: f64 = r.cones.iter().map(|c| c.1).sum();
        println!(
            "cube sphere ({} vertices), {count} greedy cones, quantum {quantum:?}: {:?}, sum - 4 pi = {:.1e}, residual {:.1e}, seam gap {:.1e}, distortion {:?}",
            tri.vertex_count(),
            r.cones,
            total - 4.0 * PI,
            r.flow.curvature_residual,
            r.seam_gap,
            r.distortion
        );
        assert_eq!(r.cones.len(), count);
        assert!((total - 4.0 * PI).abs() < 1e-9);
        assert!(r.cones.iter().all(|c| c.1 < 2.0 * PI));
        if let Some(q) = quantum {
            for c in &r.cones {
                assert!((c.1 / q - (c.1 / q).round()).abs() < 1e-12, "{c:?}");
            }
        }
        assert!(r.flow.converged && r.flow.curvature_residual < 1e-10);
        assert!(r.seam_gap < 1e-9);
        assert!(r.distortion_without_cones.is_none());
    }
    for count in [0, 2] {
        let options = greedy(count);
        let err = cone_flatten(&tri, &options).unwrap_err();
        println!("{count} cones: {err}");
        assert!(err.to_string().contains("at least 3 cones"), "{err}");
    }
}

/// A torus of revolution is flat without cones, but its flat metric stretches the outer ring
/// against the inner one; greedy cone pairs (curvatures summing to 0) lower that distortion.
/// A single greedy cone on a torus has curvature 0 and is no cone at all.
#[test]
fn greedy_cones_on_a_torus_lower_area_distortion_or_place_none() {
    let (p, t) = koebe_testdata::torus_of_revolution(40, 16, 2.0, 0.9);
    let mesh = TriMesh::new(p, t).unwrap();
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let options = greedy(4);
    let r = cone_flatten(&tri, &options).unwrap();
    let without = r.distortion_without_cones.unwrap();
    let total: f64 = r.cones.iter().map(|c| c.1).sum();
    println!(
        "torus ({} vertices): cones {:?} (sum {total:.1e}); distortion with {:?}, without {:?}; residual {:.1e}, seam gap {:.1e}",
        tri.vertex_count(),
        r.cones,
        r.distortion,
        without,
        r.flow.curvature_residual,
        r.seam_gap
    );
    assert!(!r.cones.is_empty());
    assert!(total.abs() < 1e-9);
    assert!(r.distortion.mean < without.mean);
    assert!(r.flow.converged && r.flow.curvature_residual < 1e-10);
    assert!(r.seam_gap < 1e-9);

    let one = greedy(1);
    let r = cone_flatten(&tri, &one).unwrap();
    println!(
        "one greedy cone: {:?}, distortion {:?}",
        r.cones, r.distortion
    );
    assert!(r.cones.is_empty());
    assert_eq!(Some(r.distortion), r.distortion_without_cones);
    assert!(r.seam_gap < 1e-9);
}
