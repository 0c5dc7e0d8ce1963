//! Linear cone flattening (boundary first flattening with cones) of disks, spheres and tori:
//! the layout's angles are the given cone angles, `2 pi` elsewhere inside, Gauss-Bonnet holds on
//! the layout, the cut's sides are related by rigid motions on the written layout, and no face
//! is flipped.

use koebe_conformal::disk::{bff_map, BffOptions, BffTarget};
use koebe_conformal::flow::{bff_cone_flatten, BffConeFlattening, ConePlacement, FlowError};
use koebe_conformal::fold_repair::bad_faces;
use koebe_mesh::TriMesh;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn mesh_of((p, t): (Vec<[f64; 3]>, Vec<[u32; 3]>)) -> TriMesh {
    TriMesh::new(p, t).unwrap()
}

/// The flat `n` by `n` grid of the unit square.
fn flat_grid(n: usize) -> TriMesh {
    let (p, t) = koebe_testdata::unit_square_grid(n);
    TriMesh::new(p.iter().map(|q| [q[0], q[1], 0.0]).collect(), t).unwrap()
}

/// The faces of an icosphere with every vertex above height `z`: a spherical cap (a disk).
fn spherical_cap(levels: u32, z: f64) -> TriMesh {
    let (p, t) = koebe_testdata::icosphere(levels);
    let kept: Vec<[u32; 3]> = t
        .into_iter()
        .filter(|f| f.iter().all(|&v| p[v as usize][2] > z))
        .collect();
    let mut index = vec![u32::MAX; p.len()];
    let mut positions = Vec::new();
    for f in &kept {
        for &v in f {
            if index[v as usize] == u32::MAX {
                index[v as usize] = positions.len() as u32;
                positions.push(p[v as usize]);
            }
        }
    }
    let triangles = kept.iter().map(|f| f.map(|v| index[v as usize])).collect();
    TriMesh::new(positions, triangles).unwrap()
}

/// The angle of the layout at every copy of surface vertex `v`, summed.
fn layout_angle(flat: &BffConeFlattening, v: usize) -> f64 {
    let mut total = 0.0;
    for t in flat.cut.mesh.triangles() {
        for k in 0..3 {
            if flat.cut.original_vertex[t[k] as usize] as usize != v {
                continue;
            }
            let p = flat.uv[t[k] as usize];
            let (a, b) = (
                flat.uv[t[(k + 1) % 3] as usize],
                flat.uv[t[(k + 2) % 3] as usize],
            );
            let (e, f) = ([a[0] - p[0], a[1] - p[1]], [b[0] - p[0], b[1] - p[1]]);
            total += (e[0] * f[1] - e[1] * f[0]).atan2(e[0] * f[0] + e[1] * f[1]);
        }
    }
    total
}

/// Asserts the layout of `mesh` is seamless and unfolded, with angle `2 pi - K~` at every cone
/// and `2 pi` at every other interior vertex; returns the layout's boundary turning
/// `sum (pi - angle)` over the surface's own boundary vertices.
fn check_layout(mesh: &TriMesh, flat: &BffConeFlattening, what: &str) -> f64 {
    assert!(flat.residual < 1e-10, "{what}: residual {}", flat.residual);
    assert!(flat.seam_gap < 1e-10, "{what}: seam gap {}", flat.seam_gap);
    assert!(bad_faces(&flat.cut.mesh, &flat.uv).is_empty(), "{what}");
    let measured = koebe_conformal::flow::seam_gap(
        &flat.cut.mesh,
        &flat.uv,
        &flat.cut.original_vertex,
        &cone_flags(mesh, flat),
    );
    assert_eq!(measured, flat.seam_gap, "{what}: the gap is the layout's");
    let boundary = koebe_mesh::topology::Topology::new(mesh)
        .unwrap()
        .is_boundary_vertex();
    let mut turning = 0.0;
    for (v, &on_boundary) in boundary.iter().enumerate() {
        let got = layout_angle(flat, v);
        if on_boundary {
            turning += PI - got;
            continue;
        }
        let want = flat
            .cones
            .iter()
            .find(|c| c.0 == v)
            .map_or(TAU, |&(_, k)| TAU - k);
        assert!(
            (got - want).abs() < 1e-9,
            "{what}: vertex {v}: angle {got}, {want} wanted"
        );
    }
    turning
}

fn cone_flags(mesh: &TriMesh, flat: &BffConeFlattening) -> Vec<bool> {
    let mut flags = vec![false; mesh.vertex_count()];
    for &(c, _) in &flat.cones {
        flags[c] = true;
    }
    flags
}

/// Six cones of `2 pi / 3` at the extreme vertices of an ellipsoid: the layout has exactly
/// those cone angles (`2 pi - K~` summed over a cone's copies) and `2 pi` at every other
/// vertex, no flipped face, and the cut's sides related by one rigid motion per path.
#[test]
fn given_cones_on_an_ellipsoid_give_a_seamless_layout_with_their_angles() {
    let mesh = mesh_of(koebe_testdata::ellipsoid_icosphere(3, [1.0, 0.7, 0.5]));
    let extreme: Vec<usize> = (0..3)
        .flat_map(|axis| {
            let key = |v: &usize| mesh.position(*v)[axis];
            let all = 0..mesh.vertex_count();
            let lo = all
                .clone()
                .min_by(|a, b| key(a).total_cmp(&key(b)))
                .unwrap();
            let hi = all.max_by(|a, b| key(a).total_cmp(&key(b))).unwrap();
            [lo, hi]
        })
        .collect();
    let cones: Vec<(usize, f64)> = extreme.iter().map(|&v| (v, 2.0 * TAU / 6.0)).collect();
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(cones.clone()), None).unwrap();
    assert_eq!(flat.cones, cones);
    assert_eq!(flat.fold_repair.bad_faces_before, 0);
    check_layout(&mesh, &flat, "ellipsoid");
}

/// Greedy cones on spheres made like decimated models: the curvatures sum to `4 pi`, the
/// layout flips no face and stays seamless.
#[test]
fn greedy_cones_on_sliver_spheres_flip_no_face() {
    for seed in [1, 2, 3] {
        let mesh = mesh_of(koebe_testdata::sliver_sphere(3, 0.3, 0.2, seed));
        let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 8 }, None).unwrap();
        assert_eq!(flat.cones.len(), 8);
        let total: f64 = flat.cones.iter().map(|c| c.1).sum();
        assert!((total - 2.0 * TAU).abs() < 1e-9, "seed {seed}: {total}");
        check_layout(&mesh, &flat, &format!("sliver sphere {seed}"));
        assert_eq!(flat.fold_repair.bad_faces_after, 0);
        assert_eq!(flat.factorizations, 2);
    }
}

/// Quarter-turn rounding keeps the sum and puts every cone on a multiple of `pi / 2`.
#[test]
fn rounded_greedy_cones_are_quarter_turns() {
    let mesh = mesh_of(koebe_testdata::bumpy_icosphere(3));
    let q = TAU / 4.0;
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 8 }, Some(q)).unwrap();
    let total: f64 = flat.cones.iter().map(|c| c.1).sum();
    assert!((total - 2.0 * TAU).abs() < 1e-9, "{total}");
    for &(c, k) in &flat.cones {
        assert!(((k / q) - (k / q).round()).abs() < 1e-12, "cone {c}: {k}");
    }
    check_layout(&mesh, &flat, "bumpy sphere");
}

/// Two given cones on a flat square: the layout reaches their angles, is flat elsewhere, and
/// its boundary turns by `2 pi` minus the cones' curvature (Gauss-Bonnet on the layout).
#[test]
fn given_cones_on_a_flat_disk_reach_their_angles_and_gauss_bonnet() {
    let n = 16;
    let mesh = flat_grid(n);
    let at = |i: usize, j: usize| j * (n + 1) + i;
    let cones = vec![(at(5, 5), FRAC_PI_2), (at(11, 9), -PI / 3.0)];
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(cones.clone()), None).unwrap();
    assert_eq!(flat.cones, cones);
    let turning = check_layout(&mesh, &flat, "flat square");
    let curvature: f64 = cones.iter().map(|c| c.1).sum();
    assert!(
        (turning + curvature - TAU).abs() < 1e-9,
        "boundary turning {turning}, cones {curvature}"
    );
    // Two cut paths from the boundary, each vertex on them copied once more.
    assert!(flat.cut.mesh.vertex_count() > mesh.vertex_count());
}

/// Without cones a disk's linear flattening is BFF's map of least area distortion (`u = 0` on
/// the boundary, the Dirichlet extension): the same layout to round-off.
#[test]
fn a_disk_without_cones_is_the_map_of_least_area_distortion() {
    let mesh = spherical_cap(3, -0.3);
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(Vec::new()), None).unwrap();
    assert_eq!(flat.cut.mesh.vertex_count(), mesh.vertex_count());
    let bff = bff_map(
        &mesh,
        &BffTarget::MinimalAreaDistortion,
        &BffOptions::default(),
    )
    .unwrap();
    let gap = flat
        .uv
        .iter()
        .zip(&bff.uv)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max);
    assert!(gap < 1e-12, "{gap}");
}

/// Greedy cones on a spherical cap (a disk with much curvature): interior cones, an unfolded
/// seamless layout with their angles, and a conformal factor of smaller range than without
/// cones (the cones take up the curvature the flat disk spreads as scale).
#[test]
fn greedy_cones_on_a_spherical_cap_flip_no_face_and_shrink_the_scale() {
    let mesh = spherical_cap(3, -0.5);
    let plain = bff_cone_flatten(&mesh, &ConePlacement::Given(Vec::new()), None).unwrap();
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 4 }, None).unwrap();
    assert_eq!(flat.cones.len(), 4);
    check_layout(&mesh, &flat, "spherical cap");
    let range = |u: &[f64]| u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        range(&flat.u) < 0.5 * range(&plain.u),
        "{} against {}",
        range(&flat.u),
        range(&plain.u)
    );
}

/// A torus of revolution with two given cones (`pi / 2` and `-pi / 2`, summing to 0) and with
/// six greedy ones: their angles reached, flat elsewhere, seamless, unfolded.
#[test]
fn cones_on_a_torus_reach_their_angles() {
    let (n, m) = (48, 24);
    let mesh = mesh_of(koebe_testdata::torus_of_revolution(n, m, 2.0, 1.0));
    // Vertex (i, j) is i m + j: j = 0 on the outer equator, j = m / 2 on the inner one.
    let cones = vec![(0, FRAC_PI_2), (20 * m + m / 2, -FRAC_PI_2)];
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(cones.clone()), None).unwrap();
    assert_eq!(flat.cones, cones);
    check_layout(&mesh, &flat, "torus, given cones");
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Greedy { count: 6 }, None).unwrap();
    assert_eq!(flat.cones.len(), 6);
    let total: f64 = flat.cones.iter().map(|c| c.1).sum();
    assert!(total.abs() < 1e-9, "{total}");
    check_layout(&mesh, &flat, "torus, greedy cones");
}

/// A torus with one cone of curvature 0 is its flat torus: the motions across the cut are
/// translations of a lattice whose reduced basis is perpendicular with ratio `sqrt(3)`
/// (`tau = i sqrt(3)` for radii 2 and 1). The cut's sides are related by translations alone,
/// so the length closure has nothing to correct (before it was inverted on round-off, the
/// lattice came out with area 0.14 instead of 205).
#[test]
fn a_torus_with_one_flat_cone_is_its_flat_torus() {
    let mesh = mesh_of(koebe_testdata::torus_of_revolution(96, 48, 2.0, 1.0));
    let flat = bff_cone_flatten(&mesh, &ConePlacement::Given(vec![(0, 0.0)]), None).unwrap();
    check_layout(&mesh, &flat, "flat torus");
    // The translations between copies of one vertex.
    let mut copies: Vec<Vec<usize>> = vec![Vec::new(); mesh.vertex_count()];
    for (c, &v) in flat.cut.original_vertex.iter().enumerate() {
        copies[v as usize].push(c);
    }
    let mut shifts: Vec<[f64; 2]> = Vec::new();
    for list in copies.iter().filter(|l| l.len() > 1) {
        for &a in list {
            for &b in list {
                let d = [flat.uv[b][0] - flat.uv[a][0], flat.uv[b][1] - flat.uv[a][1]];
                if d[0].hypot(d[1]) > 1e-6 {
                    shifts.push(d);
                }
            }
        }
    }
    let len = |d: &[f64; 2]| d[0].hypot(d[1]);
    let mut w1 = *shifts
        .iter()
        .min_by(|a, b| len(a).total_cmp(&len(b)))
        .unwrap();
    let off_line = |d: &&[f64; 2]| (w1[0] * d[1] - w1[1] * d[0]).abs() > 1e-3 * len(&w1) * len(d);
    let mut w2 = *shifts
        .iter()
        .filter(off_line)
        .min_by(|a, b| len(a).total_cmp(&len(b)))
        .unwrap();
    // Gauss's reduction of the lattice basis (the cut's loops need not be the shortest).
    loop {
        if len(&w2) < len(&w1) {
            std::mem::swap(&mut w1, &mut w2);
        }
        let k = ((w1[0] * w2[0] + w1[1] * w2[1]) / (w1[0] * w1[0] + w1[1] * w1[1])).round();
        if k == 0.0 {
            break;
        }
        w2 = [w2[0] - k * w1[0], w2[1] - k * w1[1]];
    }
    let ratio = len(&w2) / len(&w1);
    let cosine = (w1[0] * w2[0] + w1[1] * w2[1]) / (len(&w1) * len(&w2));
    assert!(
        (ratio - 3f64.sqrt()).abs() < 2e-3 * 3f64.sqrt(),
        "ratio {ratio}"
    );
    assert!(cosine.abs() < 1e-3, "cosine {cosine}");
}

/// Surfaces the linear flattening does not handle, cones that miss Gauss-Bonnet, repeated
/// cones and cones on a disk's boundary are refused by name.
#[test]
fn bad_surfaces_and_cones_are_refused() {
    let (p, t) = koebe_testdata::planar_annulus(12, &[1.0, 1.5, 2.0]);
    let annulus = TriMesh::new(p.iter().map(|q| [q[0], q[1], 0.0]).collect(), t).unwrap();
    let e = bff_cone_flatten(&annulus, &ConePlacement::Greedy { count: 4 }, None).unwrap_err();
    assert!(e.to_string().contains("a disk, a closed genus-0"), "{e}");
    let sphere = mesh_of(koebe_testdata::icosphere(2));
    let short = ConePlacement::Given(vec![(0, 1.0), (5, 1.0)]);
    let e = bff_cone_flatten(&sphere, &short, None).unwrap_err();
    assert!(matches!(e, FlowError::GaussBonnet { .. }), "{e}");
    let twice = ConePlacement::Given(vec![(3, TAU), (3, TAU)]);
    let e = bff_cone_flatten(&sphere, &twice, None).unwrap_err();
    assert!(e.to_string().contains("vertex 3: given twice"), "{e}");
    let e = bff_cone_flatten(&sphere, &ConePlacement::Greedy { count: 1 }, None).unwrap_err();
    assert!(e.to_string().contains("at least 2 cones"), "{e}");
    let torus = mesh_of(koebe_testdata::torus_of_revolution(24, 12, 2.0, 1.0));
    let e = bff_cone_flatten(&torus, &ConePlacement::Given(vec![(0, 1.0)]), None).unwrap_err();
    assert!(
        matches!(
            e,
            FlowError::GaussBonnet {
                euler_characteristic: 0,
                ..
            }
        ),
        "{e}"
    );
    let disk = flat_grid(4);
    let e = bff_cone_flatten(&disk, &ConePlacement::Given(vec![(0, 1.0)]), None).unwrap_err();
    assert!(e.to_string().contains("on the boundary"), "{e}");
}

/// A torus whose only cone carries no curvature, triangulated irregularly (the bundled knot):
/// the linear turning leaves the sides of its loops related by small rotations, which a small
/// change of lengths cannot close; the flattening says so instead of laying out thousands of
/// flipped faces.
#[test]
fn a_torus_without_curvature_at_its_cones_is_refused_when_its_curve_cannot_close() {
    let loaded =
        koebe_mesh::io::read_mesh(&koebe_testdata::bundled("meshes/cfwen_knot.obj")).unwrap();
    let e =
        bff_cone_flatten(&loaded.mesh, &ConePlacement::Given(vec![(0, 0.0)]), None).unwrap_err();
    assert!(e.to_string().contains("does not close"), "{e}");
    // Cones that carry curvature close it.
    let flat = bff_cone_flatten(&loaded.mesh, &ConePlacement::Greedy { count: 8 }, None).unwrap();
    check_layout(&loaded.mesh, &flat, "knot");
}
