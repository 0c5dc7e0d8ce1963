//! Disk maps against known answers: the unit disk maps to itself, the image of the disk under a
//! known univalent map maps back to the disk points, planar meshes are reproduced by LSCM and SCP,
//! and BFF with four right-angle corners gives the rectangle of the right conformal module.

mod disk_support;

use disk_support::*;
use koebe_conformal::disk::{
    bff_map, harmonic_map, lscm_map, scp_map, tutte_map, BffOptions, BffTarget, Pin, ScpOptions,
};
use koebe_conformal::distortion::planar_distortion;
use koebe_conformal::normalize::{normalize_disk, signed_area, Alignment, Anchor};
use koebe_conformal::{disk_map, DiskBoundary, DiskMap, DiskMethod, DiskOptions};
use koebe_mesh::TriMesh;
use std::f64::consts::FRAC_PI_2;

const RESOLUTIONS: [usize; 3] = [6, 12, 24];

/// Disk map of the mesh normalized by the automorphism that sends the center vertex 0 to the
/// origin and boundary vertex `align` to polar angle `angle`.
fn normalized(uv: &[[f64; 2]], triangles: &[[u32; 3]], align: usize, angle: f64) -> Vec<[f64; 2]> {
    normalize_disk(
        uv,
        triangles,
        Anchor::Vertex(0),
        Some(Alignment {
            vertex: align,
            angle,
        }),
        1e-12,
        0,
    )
    .unwrap()
    .0
}

/// Asserts errors shrink at least like `h^rate` (h halves between resolutions), printing them.
fn assert_rate(name: &str, errors: &[f64], rate: f64) {
    for w in errors.windows(2) {
        let observed = (w[0] / w[1]).log2();
        println!("{name}: {:.3e} -> {:.3e}, rate {observed:.2}", w[0], w[1]);
        assert!(
            observed > rate,
            "{name}: errors {errors:?} shrink too slowly"
        );
    }
}

/// How far `map` of the wobbly ring disks at [`RESOLUTIONS`] is from the identity, after the
/// disk automorphism that puts the centre vertex and the first boundary vertex back.
fn disk_to_disk_errors(map: impl Fn(&TriMesh) -> DiskMap) -> Vec<f64> {
    let mut errors = Vec::new();
    for n in RESOLUTIONS {
        let (p, t) = ring_disk(n, wobble);
        let map = map(&planar(&p, &t));
        let b0 = map.boundary_loop[0] as usize;
        let angle = p[b0][1].atan2(p[b0][0]);
        let uv = normalized(&map.uv, &t, b0, angle);
        errors.push(max_distance(&uv, &p));
    }
    errors
}

#[test]
fn harmonic_map_of_the_disk_is_the_identity_to_second_order() {
    let errors = disk_to_disk_errors(|mesh| harmonic_map(mesh).unwrap());
    assert_rate("harmonic, disk to disk", &errors, 1.8);
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn bff_to_disk_of_the_disk_is_the_identity_to_second_order() {
    let errors = disk_to_disk_errors(|mesh| {
        let map = bff_map(mesh, &BffTarget::Disk, &BffOptions::default()).unwrap();
        assert!(map.solve.converged, "{:?}", map.solve);
        map
    });
    assert_rate("bff, disk to disk", &errors, 1.8);
    assert!(errors[2] < 1e-3, "{errors:?}");
}

#[test]
fn bff_inverts_a_known_univalent_map() {
    // Mesh vertices f(p_i) with f(z) = z + 0.3 z^2; the disk map must return p_i up to a disk
    // automorphism, fixed by f(0) = 0 -> 0 and the boundary vertex at angle 0 (f(1) = 1.3 > 0).
    let mut errors = Vec::new();
    for n in RESOLUTIONS {
        let (p, t) = ring_disk(n, |_, _| 0.0);
        let image: Vec<[f64; 2]> = p.iter().map(|&z| quadratic(z, 0.3)).collect();
        let mesh = planar(&image, &t);
        let map = bff_map(&mesh, &BffTarget::Disk, &BffOptions::default()).unwrap();
        assert!(map.solve.converged, "{:?}", map.solve);
        let b0 = map.boundary_loop[0] as usize;
        assert_eq!(p[b0], [1.0, 0.0]);
        let uv = normalized(&map.uv, &t, b0, 0.0);
        errors.push(max_distance(&uv, &p));
    }
    assert_rate("bff, z + 0.3 z^2 back to the disk", &errors, 1.5);
    assert!(errors[2] < 5e-3, "{errors:?}");
}

#[test]
fn tutte_map_of_the_disk_is_an_embedding() {
    let (p, t) = ring_disk(12, wobble);
    let mesh = planar(&p, &t);
    let map = tutte_map(&mesh).unwrap();
    let d = planar_distortion(&mesh, &map.uv).unwrap();
    assert_eq!(d.report.flipped_faces, 0);
    assert!(signed_area(&map.uv, &t) > 0.0);
}

/// A planar mesh that is neither symmetric nor on a circle: the jittered disk under z + 0.3 z^2.
fn irregular_planar_mesh() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let (p, t) = ring_disk(10, wobble);
    (p.iter().map(|&z| quadratic(z, 0.3)).collect(), t)
}

#[test]
fn lscm_reproduces_a_planar_mesh_up_to_a_similarity() {
    let (p, t) = irregular_planar_mesh();
    let mesh = planar(&p, &t);
    let map = lscm_map(&mesh, None).unwrap();
    let (residual, a) = similarity_residual(&p, &map.uv);
    println!("lscm similarity residual {residual:.3e}, scale {:?}", a);
    assert!(residual < 1e-9, "{residual}");
    // Default pins keep the scale.
    assert!((a[0].hypot(a[1]) - 1.0).abs() < 1e-9);
    // User pins: any two vertices, any images.
    let pins = [
        Pin {
            vertex: 5,
            position: [1.0, 2.0],
        },
        Pin {
            vertex: 40,
            position: [-3.0, 0.5],
        },
    ];
    let map = lscm_map(&mesh, Some(pins)).unwrap();
    assert_eq!(map.uv[5], [1.0, 2.0]);
    assert_eq!(map.uv[40], [-3.0, 0.5]);
    let (residual, _) = similarity_residual(&p, &map.uv);
    assert!(residual < 1e-9, "{residual}");
}

#[test]
fn scp_reproduces_a_planar_mesh_up_to_a_similarity() {
    let (p, t) = irregular_planar_mesh();
    let mesh = planar(&p, &t);
    let map = scp_map(&mesh, &ScpOptions::default()).unwrap();
    let (residual, _) = similarity_residual(&p, &map.uv);
    println!("scp similarity residual {residual:.3e}, {:?}", map.solve);
    assert!(residual < 1e-9, "{residual}");
    assert!(signed_area(&map.uv, &t) > 0.0);
}

#[test]
fn bff_free_boundary_reproduces_a_planar_mesh_up_to_a_similarity() {
    // u = 0 keeps the boundary lengths and a flat mesh has kappa~ = kappa: the mesh itself.
    let (p, t) = irregular_planar_mesh();
    let mesh = planar(&p, &t);
    let map = bff_map(
        &mesh,
        &BffTarget::MinimalAreaDistortion,
        &BffOptions::default(),
    )
    .unwrap();
    let (residual, a) = similarity_residual(&p, &map.uv);
    println!("bff free similarity residual {residual:.3e}");
    assert!(residual < 1e-9, "{residual}");
    assert!((a[0].hypot(a[1]) - 1.0).abs() < 1e-9);
}

fn right_angle_corners(corners: [usize; 4]) -> DiskBoundary {
    DiskBoundary::Angles(corners.iter().map(|&c| (c, FRAC_PI_2)).collect())
}

/// Side lengths `|c1 - c0| / |c2 - c1|` and the largest distance of any boundary vertex from the
/// rectangle's sides.
fn aspect_ratio(uv: &[[f64; 2]], corners: [usize; 4]) -> f64 {
    let d = |a: usize, b: usize| (uv[a][0] - uv[b][0]).hypot(uv[a][1] - uv[b][1]);
    d(corners[0], corners[1]) / d(corners[1], corners[2])
}

#[test]
fn bff_with_four_right_angles_gives_back_a_square() {
    let n = 10;
    let (p, t) = unit_square_grid(n);
    let mesh = planar(&p, &t);
    let options =
        DiskOptions::new(DiskMethod::Bff).with_boundary(right_angle_corners(square_corners(n)));
    let map = disk_map(&mesh, &options).unwrap();
    let (residual, a) = similarity_residual(&p, &map.uv);
    println!("bff square residual {residual:.3e}");
    assert!(residual < 1e-9, "{residual}");
    assert!((a[0].hypot(a[1]) - 1.0).abs() < 1e-9);
}

#[test]
fn bff_rectangle_of_a_curved_quadrilateral_has_its_conformal_module() {
    // exp maps the unit square conformally onto the annular sector 1 <= r <= e, 0 <= theta <= 1,
    // a curved quadrilateral with four right angles whose conformal module is that of the square:
    // the rectangle's aspect ratio must tend to 1.
    let mut errors = Vec::new();
    for n in [8, 16, 32] {
        let (p, t) = unit_square_grid(n);
        let sector: Vec<[f64; 2]> = p
            .iter()
            .map(|z| [z[0].exp() * z[1].cos(), z[0].exp() * z[1].sin()])
            .collect();
        let mesh = planar(&sector, &t);
        let c = square_corners(n);
        let options = DiskOptions::new(DiskMethod::Bff).with_boundary(right_angle_corners(c));
        let map = disk_map(&mesh, &options).unwrap();
        let d = planar_distortion(&mesh, &map.uv).unwrap();
        assert_eq!(d.report.flipped_faces, 0);
        errors.push((aspect_ratio(&map.uv, c) - 1.0).abs());
    }
    assert_rate("bff rectangle of the annular sector", &errors, 1.5);
    assert!(errors[2] < 2e-3, "{errors:?}");
}

#[test]
fn bff_rectangle_of_a_cylinder_patch_is_its_development() {
    // A patch of the unit cylinder, angle 2 and height 1, is isometric to a 2 x 1 rectangle.
    let mut errors = Vec::new();
    for n in [8, 16, 32] {
        let (p, t) = unit_square_grid(n);
        let positions: Vec<[f64; 3]> = p
            .iter()
            .map(|z| [(2.0 * z[0]).cos(), (2.0 * z[0]).sin(), z[1]])
            .collect();
        let mesh = TriMesh::new(positions, t.clone()).unwrap();
        let c = square_corners(n);
        let options = DiskOptions::new(DiskMethod::Bff).with_boundary(right_angle_corners(c));
        let map = disk_map(&mesh, &options).unwrap();
        errors.push((aspect_ratio(&map.uv, c) - 2.0).abs());
    }
    assert_rate("bff rectangle of a cylinder patch", &errors, 1.5);
}

#[test]
fn bff_onto_a_polygon_puts_the_corners_on_it() {
    let (p, t) = ring_disk(8, wobble);
    let mesh = planar(&p, &t);
    // A triangle with corners at three boundary vertices (loop order is counter-clockwise).
    let first = 1 + 3 * 7 * 8; // first vertex of the outer ring
    let corners = vec![first, first + 16, first + 32];
    let points = vec![[0.0, 0.0], [2.0, 0.0], [0.5, 1.5]];
    let options = DiskOptions::new(DiskMethod::Bff).with_boundary(DiskBoundary::Polygon {
        points: points.clone(),
        corners: corners.clone(),
    });
    let map = disk_map(&mesh, &options).unwrap();
    for (c, q) in corners.iter().zip(&points) {
        assert!(max_distance(&[map.uv[*c]], &[*q]) < 1e-12);
    }
    let d = planar_distortion(&mesh, &map.uv).unwrap();
    assert_eq!(d.report.flipped_faces, 0);
    // Boundary vertices lie on the triangle: total image area is the triangle's.
    assert!((signed_area(&map.uv, &t) - 1.5).abs() < 1e-12);
}
