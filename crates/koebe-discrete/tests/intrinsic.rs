//! Intrinsic triangulations: flips keep what they promise (the metric, or the conformal class),
//! Delaunay flipping ends with non-negative cotan weights, layouts reproduce known geometry in
//! the plane, the Poincare disk and the sphere.

use koebe_discrete::intrinsic::triangle::{delaunay_defect, flipped_length};
use koebe_discrete::intrinsic::{
    cut_triangulation, layout_flat, layout_hyperbolic, layout_spherical, poincare_distance,
    Diamond, FlipKind, Geometry, IntrinsicError, IntrinsicTriangulation,
};
use koebe_mesh::TriMesh;

fn sheared(n: usize, shear: f64) -> TriMesh {
    let (p, t) = koebe_testdata::sheared_grid(n, shear);
    TriMesh::from_planar(&p, t).unwrap()
}

fn max_angle(tri: &IntrinsicTriangulation) -> f64 {
    tri.corner_angles(Geometry::Euclidean)
        .unwrap()
        .iter()
        .flatten()
        .fold(0.0f64, |m, &a| m.max(a))
}

#[test]
fn euclidean_flips_to_delaunay_keep_the_metric() {
    let mesh = sheared(12, 3.0);
    let mut tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let before = tri.vertex_angle_sums(Geometry::Euclidean).unwrap();
    let chi = tri.euler_characteristic();
    let worst = max_angle(&tri);
    assert!(worst > 160f64.to_radians(), "{}", worst.to_degrees());
    assert!(!tri.is_delaunay(Geometry::Euclidean, 0.0).unwrap());
    let flips = tri.flip_to_delaunay(FlipKind::Euclidean).unwrap();
    let after = tri.vertex_angle_sums(Geometry::Euclidean).unwrap();
    let drift = before
        .iter()
        .zip(&after)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "sheared 12x12: {flips} flips, max angle {:.1} -> {:.1} deg, angle sums drift {drift:.1e}",
        worst.to_degrees(),
        max_angle(&tri).to_degrees()
    );
    assert!(flips > 100);
    assert!(drift < 1e-11);
    assert_eq!(tri.euler_characteristic(), chi);
    assert!(tri.is_delaunay(Geometry::Euclidean, 1e-12).unwrap());
    // Delaunay: every interior edge has a non-negative cotan weight (boundary edges have one
    // angle, which may be obtuse), so the Laplacian of the intrinsic metric has no negative
    // weight inside.
    let angles = tri.corner_angles(Geometry::Euclidean).unwrap();
    let mut worst_weight = f64::INFINITY;
    for e in 0..tri.edge_count() {
        if let (h, Some(g)) = tri.edge_halfedges(e) {
            let w = 1.0 / angles[h / 3][h % 3].tan() + 1.0 / angles[g / 3][g % 3].tan();
            worst_weight = worst_weight.min(w);
        }
    }
    assert!(
        worst_weight >= -1e-12,
        "negative interior weight {worst_weight}"
    );
    assert!(tri.cotan_laplacian().is_ok());
    // A second pass finds nothing to do; boundary edges were never touched.
    assert_eq!(tri.flip_to_delaunay(FlipKind::Euclidean).unwrap(), 0);
    let (flipped, lengths) = tri.to_trimesh(mesh.positions()).unwrap();
    assert_eq!(flipped.vertex_count(), mesh.vertex_count());
    assert_eq!(flipped.face_count(), mesh.face_count());
    // The result is again a flat planar triangulation: the lengths are the distances of the
    // same planar points (flips of a planar mesh stay straight).
    for (f, t) in flipped.triangles().iter().enumerate() {
        for c in 0..3 {
            let a = mesh.position(t[(c + 1) % 3] as usize);
            let b = mesh.position(t[(c + 2) % 3] as usize);
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            assert!((d - lengths[f][c]).abs() < 1e-12 * (1.0 + d), "face {f}");
        }
    }
}

#[test]
fn flip_keeps_connectivity_consistent() {
    let mesh = sheared(5, 1.5);
    let mut tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let interior: Vec<usize> = (0..tri.edge_count())
        .filter(|&e| !tri.is_boundary_edge(e))
        .collect();
    for &e in interior.iter().step_by(3) {
        let _ = tri.flip(e, FlipKind::Ptolemy);
    }
    for h in 0..3 * tri.face_count() {
        if let Some(g) = tri.twin(h) {
            assert_eq!(tri.twin(g), Some(h));
            assert_eq!(tri.tail(h), tri.head(g));
            assert_eq!(tri.edge(h), tri.edge(g));
        }
        let (a, b) = tri.edge_halfedges(tri.edge(h));
        assert!(a == h || b == Some(h));
    }
    let boundary = (0..tri.edge_count())
        .find(|&e| tri.is_boundary_edge(e))
        .unwrap();
    assert_eq!(
        tri.flip(boundary, FlipKind::Euclidean),
        Err(IntrinsicError::BoundaryFlip { edge: boundary })
    );
}

#[test]
fn ptolemy_flip_of_an_inscribed_quad_is_the_euclidean_flip() {
    // Four points on the unit circle at angles 0.3, 1.9, 3.4, 5.0 (counter-clockwise k, i, l, j).
    let p = |t: f64| [t.cos(), t.sin()];
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let (k, i, l, j) = (p(0.3), p(1.9), p(3.4), p(5.0));
    let quad = diamond(d, k, i, l, j);
    let exact = d(k, l);
    for kind in [FlipKind::Euclidean, FlipKind::Ptolemy] {
        let got = flipped_length(quad, kind).unwrap();
        assert!((got - exact).abs() < 1e-14, "{kind:?}: {got} vs {exact}");
    }
    assert!(delaunay_defect(quad, Geometry::Euclidean).unwrap().abs() < 1e-14);
}

#[test]
fn hyperbolic_ptolemy_and_delaunay_on_a_hyperbolic_circle() {
    // Four points on a circle in the Poincare disk (a Euclidean circle is a hyperbolic one).
    let p = |t: f64| [0.1 + 0.6 * t.cos(), -0.2 + 0.6 * t.sin()];
    let (k, i, l, j) = (p(0.2), p(2.0), p(3.1), p(4.9));
    let d = poincare_distance;
    let quad = diamond(d, k, i, l, j);
    let got = flipped_length(quad, FlipKind::HyperbolicPtolemy).unwrap();
    let exact = d(k, l);
    println!("hyperbolic Ptolemy: {got} vs {exact}");
    assert!((got - exact).abs() < 1e-13);
    let defect = delaunay_defect(quad, Geometry::Hyperbolic).unwrap();
    assert!(defect.abs() < 1e-13, "{defect}");
    // Pull l towards the centre of the circle: the edge ij stops being Delaunay; push it out:
    // Delaunay with margin.
    let inner = [0.1 + 0.3 * 3.1f64.cos(), -0.2 + 0.3 * 3.1f64.sin()];
    let outer = [0.1 + 0.75 * 3.1f64.cos(), -0.2 + 0.75 * 3.1f64.sin()];
    for (q, sign) in [(inner, 1.0), (outer, -1.0)] {
        let quad = Diamond {
            il: d(i, q),
            lj: d(q, j),
            ..quad
        };
        let defect = delaunay_defect(quad, Geometry::Hyperbolic).unwrap();
        assert!(defect * sign > 1e-3, "{defect}");
    }
}

#[test]
fn triangle_inequality_violation_names_the_face() {
    let tri = IntrinsicTriangulation::from_face_lengths(
        4,
        &[[0, 1, 2], [0, 2, 3]],
        &[[1.0, 1.0, 1.0], [3.0, 1.0, 1.0]],
    )
    .unwrap();
    match tri.corner_angles(Geometry::Euclidean) {
        Err(IntrinsicError::TriangleInequality { face: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
    let err = IntrinsicTriangulation::from_face_lengths(
        4,
        &[[0, 1, 2], [0, 2, 3]],
        &[[1.0, 1.0, 1.0], [1.0, 1.0, 2.0]],
    )
    .unwrap_err();
    assert!(
        matches!(err, IntrinsicError::LengthMismatch { face: 1, .. }),
        "{err}"
    );
}

#[test]
fn flat_layout_reproduces_a_planar_mesh() {
    let mesh = sheared(10, 0.7);
    let tri = IntrinsicTriangulation::from_mesh(&mesh).unwrap();
    let layout = layout_flat(&tri, None).unwrap();
    let cut = cut_triangulation(&tri, &vec![false; tri.edge_count()]).unwrap();
    assert_eq!(cut.original_vertex.len(), mesh.vertex_count());
    let (uv, gap) = layout.vertex_positions(&cut).unwrap();
    assert!(gap < 1e-13, "{gap}");
    // Rigid motion from the first two vertices of face 0, then every vertex compared.
    let t = mesh.triangles()[0];
    let (a, b) = (t[0] as usize, t[1] as usize);
    let pa = mesh.position(a);
    let pb = mesh.position(b);
    let angle_src = (pb[1] - pa[1]).atan2(pb[0] - pa[0]);
    let angle_dst = (uv[b][1] - uv[a][1]).atan2(uv[b][0] - uv[a][0]);
    let (c, s) = ((angle_src - angle_dst).cos(), (angle_src - angle_dst).sin());
    let mut err: f64 = 0.0;
    for v in 0..mesh.vertex_count() {
        let x = uv[v][0] - uv[a][0];
        let y = uv[v][1] - uv[a][1];
        let q = [pa[0] + c * x - s * y, pa[1] + s * x + c * y];
        let p = mesh.position(v);
        err = err.max((q[0] - p[0]).hypot(q[1] - p[1]));
    }
    println!("flat layout: max error {err:.1e}");
    assert!(err < 1e-12);
}

#[test]
fn hyperbolic_layout_reproduces_distances() {
    // One triangle with known hyperbolic sides.
    let l = [1.1, 0.8, 1.5];
    let tri = IntrinsicTriangulation::from_face_lengths(3, &[[0, 1, 2]], &[l]).unwrap();
    let layout = layout_hyperbolic(&tri, None).unwrap();
    let z = layout.corners[0];
    for c in 0..3 {
        let d = poincare_distance(z[(c + 1) % 3], z[(c + 2) % 3]);
        assert!((d - l[c]).abs() < 1e-13, "{d} vs {}", l[c]);
    }
    // A triangulated patch of the disk: hyperbolic lengths of its edges, laid out again, give
    // the same distances between every pair of vertices (the layout is an isometry).
    let (p, t) = koebe_testdata::sheared_grid(6, 0.5);
    let pts: Vec<[f64; 2]> = p.iter().map(|q| [q[0] - 0.6, q[1] - 0.5]).collect();
    let lengths: Vec<[f64; 3]> = t
        .iter()
        .map(|f| {
            [0, 1, 2].map(|c| {
                poincare_distance(pts[f[(c + 1) % 3] as usize], pts[f[(c + 2) % 3] as usize])
            })
        })
        .collect();
    let tri = IntrinsicTriangulation::from_face_lengths(pts.len(), &t, &lengths).unwrap();
    let layout = layout_hyperbolic(&tri, None).unwrap();
    let cut = cut_triangulation(&tri, &vec![false; tri.edge_count()]).unwrap();
    let (z, gap) = layout.vertex_positions(&cut).unwrap();
    assert!(gap < 1e-12, "{gap}");
    let mut err: f64 = 0.0;
    for a in (0..pts.len()).step_by(3) {
        for b in (0..pts.len()).step_by(5) {
            err =
                err.max((poincare_distance(z[a], z[b]) - poincare_distance(pts[a], pts[b])).abs());
        }
    }
    println!("hyperbolic layout: max distance error {err:.1e}");
    assert!(err < 1e-11);
}

#[test]
fn spherical_layout_of_an_icosphere_is_rigid() {
    let (p, t) = koebe_testdata::icosphere(2);
    let arc = |a: [f64; 3], b: [f64; 3]| {
        let chord = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        2.0 * (0.5 * chord).asin()
    };
    let lengths: Vec<[f64; 3]> = t
        .iter()
        .map(|f| [0, 1, 2].map(|c| arc(p[f[(c + 1) % 3] as usize], p[f[(c + 2) % 3] as usize])))
        .collect();
    let tri = IntrinsicTriangulation::from_face_lengths(p.len(), &t, &lengths).unwrap();
    let defects = tri.angle_defects(Geometry::Spherical).unwrap();
    // Spherical triangles with geodesic sides: no curvature is left at the vertices.
    assert!(defects.iter().all(|d| d.abs() < 1e-12));
    let layout = layout_spherical(&tri, None).unwrap();
    let cut = cut_triangulation(&tri, &vec![false; tri.edge_count()]).unwrap();
    let (q, gap) = layout.vertex_positions(&cut).unwrap();
    assert!(gap < 1e-12, "{gap}");
    let mut err: f64 = 0.0;
    for a in 0..p.len() {
        for b in (0..p.len()).step_by(7) {
            // Chords, not arcs: the arc of a near-antipodal pair is ill-conditioned.
            let chord = |x: [f64; 3], y: [f64; 3]| {
                ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2)).sqrt()
            };
            err = err.max((chord(q[a], q[b]) - chord(p[a], p[b])).abs());
        }
    }
    let mut edge_err: f64 = 0.0;
    for (f, cs) in layout.corners.iter().enumerate() {
        for c in 0..3 {
            edge_err = edge_err.max((arc(cs[(c + 1) % 3], cs[(c + 2) % 3]) - lengths[f][c]).abs());
        }
    }
    println!("spherical layout: max distance error {err:.1e}, edge error {edge_err:.1e}");
    assert!(err < 1e-11);
    assert!((tri.euler_characteristic() - 2) == 0);
    let total: f64 = defects.iter().sum::<f64>();
    // Gauss-Bonnet of a spherical cone metric: sum of defects = 2 pi chi - area = 0 here.
    assert!(total.abs() < 1e-10);
}

#[test]
fn torus_layout_seams_are_translations() {
    // A flat torus: the unit square grid with opposite sides identified.
    let n = 6;
    let id = |i: usize, j: usize| ((j % n) * n + i % n) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let h = 1.0 / n as f64;
    let lengths = [[h, h * 2f64.sqrt(), h], [h, h, h * 2f64.sqrt()]];
    let lengths: Vec<[f64; 3]> = (0..t.len()).map(|f| lengths[f % 2]).collect();
    let tri = IntrinsicTriangulation::from_face_lengths(n * n, &t, &lengths).unwrap();
    assert_eq!(tri.euler_characteristic(), 0);
    let layout = layout_flat(&tri, None).unwrap();
    let motions = layout.seam_motions(&tri);
    assert!(!motions.is_empty());
    for m in &motions {
        let [a, b, _, _] = m.motion.m;
        assert!((a.re - 1.0).abs() < 1e-12 && a.im.abs() < 1e-12);
        // Every translation is a lattice vector of Z^2.
        for x in [b.re, b.im] {
            assert!((x - x.round()).abs() < 1e-12, "{b:?}");
        }
    }
    assert!(motions.iter().any(|m| m.motion.m[1].re.abs() > 0.5));
    assert!(motions.iter().any(|m| m.motion.m[1].im.abs() > 0.5));
}

/// The diamond `ijk`, `jil` of four points, its sides measured by `d`.
fn diamond(
    d: impl Fn([f64; 2], [f64; 2]) -> f64,
    k: [f64; 2],
    i: [f64; 2],
    l: [f64; 2],
    j: [f64; 2],
) -> Diamond {
    Diamond {
        ij: d(i, j),
        jk: d(j, k),
        ki: d(k, i),
        il: d(i, l),
        lj: d(l, j),
    }
}
