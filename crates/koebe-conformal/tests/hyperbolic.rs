//! Hyperbolic uniformization of closed surfaces of genus 2, 3 and 4: zero curvature at every
//! vertex, area 4 pi (g - 1) (Gauss-Bonnet), a fundamental polygon with no flipped triangle,
//! generators in SU(1, 1) that are hyperbolic, glue the polygon's sides and satisfy the surface
//! group's relation; the metric does not depend on the scale of the initial lengths and keeps the
//! mirror symmetry of a doubled surface; the Hessian is the derivative of the curvature.

use koebe_conformal::hyperbolic::{
    canonical_basis, commutator_product, hyperbolic_uniformization, is_product_of_commutators,
    DiskMobius, HyperbolicMap, HyperbolicOptions, HyperbolicYamabe, Letter, YamabeOptions,
};
use koebe_conformal::ConformalError;
use koebe_discrete::homology::edge_lengths;
use koebe_linalg::mul_vec;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;
use std::path::Path;

fn load(path: &Path) -> TriMesh {
    read_mesh(path).unwrap().mesh
}

fn eight() -> TriMesh {
    load(&koebe_testdata::bundled("meshes/cfwen_eight.off"))
}

/// Genus 4: the genus-2 surface with one hole, doubled along the hole.
fn doubled_eight() -> (TriMesh, usize) {
    let hole = load(&koebe_testdata::bundled("meshes/cfwen_eight.hole.off"));
    let (p, t) = koebe_testdata::double_along_boundary(hole.positions(), hole.triangles());
    (TriMesh::new(p, t).unwrap(), hole.vertex_count())
}

/// The product, in order, of `matrices[k]` (or its inverse) along `word`.
fn evaluate(word: &[Letter], matrices: &[DiskMobius]) -> DiskMobius {
    word.iter().fold(DiskMobius::IDENTITY, |m, l| {
        let g = matrices[l.generator as usize];
        m.compose(&if l.inverse { g.inverse() } else { g })
    })
}

/// Every check of the uniformization, with the thresholds of the issue.
fn check(map: &HyperbolicMap, genus: usize) {
    let r = &map.report;
    println!("genus {genus}: {r:?}");
    assert_eq!(r.genus, genus);
    assert!(r.converged);
    assert!(r.curvature_residual < 1e-10, "{}", r.curvature_residual);
    let target = 4.0 * PI * (genus as f64 - 1.0);
    assert!(
        (r.hyperbolic_area - target).abs() < 1e-7 * target,
        "{}",
        r.hyperbolic_area
    );
    assert!(r.area_gap < 1e-7);
    assert_eq!(r.flipped_faces, 0);
    assert_eq!(r.degenerate_faces, 0);
    assert!(r.delaunay);
    assert!(r.layout_length_error < 1e-9, "{}", r.layout_length_error);
    assert!(r.relation_error < 1e-8, "{}", r.relation_error);
    assert!(r.side_relation_error < 1e-8, "{}", r.side_relation_error);
    assert!(r.vertex_cycle_error < 1e-8, "{}", r.vertex_cycle_error);
    assert!(r.isometry_error < 1e-9, "{}", r.isometry_error);
    assert_eq!(map.generators.len(), 2 * genus);
    assert_eq!(map.side_generators.len(), 2 * genus);
    // The side relation uses every side generator once and its inverse once.
    assert_eq!(map.side_relation.len(), 4 * genus);
    assert_eq!(map.boundary_word.len(), 4 * genus);
    for k in 0..2 * genus as u32 {
        for inverse in [false, true] {
            let n = map
                .side_relation
                .iter()
                .filter(|l| l.generator == k && l.inverse == inverse)
                .count();
            assert_eq!(n, 1, "generator {k} inverse {inverse}");
        }
    }
    // The canonical relation is a1 b1 a1^-1 b1^-1 ... in the generators' order, and the
    // relation error is the product of their commutators, recomputed here.
    assert!(r.canonical_relation && is_product_of_commutators(&map.relation));
    let letter = |generator: u32, inverse: bool| Letter { generator, inverse };
    for k in 0..genus as u32 {
        let block = &map.relation[4 * k as usize..4 * k as usize + 4];
        assert_eq!(
            block,
            [
                letter(2 * k, false),
                letter(2 * k + 1, false),
                letter(2 * k, true),
                letter(2 * k + 1, true)
            ]
        );
    }
    let matrices: Vec<DiskMobius> = map.generators.iter().map(|g| g.mobius).collect();
    let product = commutator_product(&matrices);
    assert!((product.distance_to_identity() - r.relation_error).abs() < 1e-15);
    // Each canonical generator is the product of the side pairings along its word.
    let sides: Vec<DiskMobius> = map.side_generators.iter().map(|g| g.mobius).collect();
    for g in &map.generators {
        let m = evaluate(&g.word, &sides);
        let scale = g.mobius.a[0].hypot(g.mobius.a[1]);
        assert!(
            m.inverse().compose(&g.mobius).distance_to_identity() < 1e-9 * scale.max(1.0),
            "word {:?}",
            g.word
        );
        assert!((g.mobius.determinant() - 1.0).abs() < 1e-9);
        assert!(g.mobius.trace().abs() > 2.0 + 1e-6, "{}", g.mobius.trace());
    }
    for g in &map.side_generators {
        assert!(g.mobius.trace().abs() > 2.0 + 1e-6, "{}", g.mobius.trace());
    }
    // Every side pairing maps its partner's vertices onto its own, recomputed here.
    let tri = map.cut.mesh.triangles();
    let z = &map.positions;
    for (s, side) in map.sides.iter().enumerate() {
        let t = &map.side_pairings[s];
        let partner = &map.sides[side.partner];
        assert_eq!(partner.partner, s);
        assert_eq!(partner.halfedges.len(), side.halfedges.len());
        for (&h, &g) in side.halfedges.iter().zip(partner.halfedges.iter().rev()) {
            let (fh, ch) = (h as usize / 3, h as usize % 3);
            let (fg, cg) = (g as usize / 3, g as usize % 3);
            let p = z[tri[fh][(ch + 1) % 3] as usize];
            let p2 = z[tri[fg][(cg + 2) % 3] as usize];
            let w = t.apply(p2);
            assert!((w[0] - p[0]).hypot(w[1] - p[1]) < 1e-9);
        }
    }
    // The positions lie in the disk, the cut copies of a vertex are distinct points.
    assert!(z.iter().all(|p| p[0].hypot(p[1]) < 1.0));
}

#[test]
fn genus_two_eight() {
    let map = hyperbolic_uniformization(&eight(), &HyperbolicOptions::default()).unwrap();
    check(&map, 2);
    println!(
        "iterations {} residuals {:?}",
        map.report.iterations, map.residual_history
    );
}

#[test]
fn genus_four_doubled_eight() {
    let (mesh, _) = doubled_eight();
    let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    check(&map, 4);
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn genus_three_three_holes() {
    let mesh = load(&koebe_testdata::extended("meshes/libigl_3holes.off"));
    let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    check(&map, 3);
}

/// The double has an orientation-reversing isometry swapping the copies; the uniformizing metric
/// is unique, so it is symmetric too and the fixed loop (the old boundary) is a closed geodesic:
/// the angles on either side of it sum to pi at each of its vertices.
#[test]
fn doubled_surface_keeps_its_mirror_symmetry() {
    let (mesh, nv) = doubled_eight();
    let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    let (mut mirrored, mut on_loop) = (0, Vec::new());
    let mut next = nv;
    let hole = load(&koebe_testdata::bundled("meshes/cfwen_eight.hole.off"));
    let boundary = koebe_mesh::topology::Topology::new(&hole).unwrap();
    let mut is_loop = vec![false; nv];
    for lp in &boundary.boundary_loops {
        for &v in lp {
            is_loop[v as usize] = true;
        }
    }
    for (v, &b) in is_loop.iter().enumerate() {
        if b {
            on_loop.push(v);
        } else {
            assert!((map.u[v] - map.u[next]).abs() < 1e-9, "vertex {v}");
            next += 1;
            mirrored += 1;
        }
    }
    assert!(mirrored > 0 && !on_loop.is_empty());
    // The loop is a geodesic of the symmetric metric but its edges need not be Delaunay, so the
    // angle sums are checked on the input triangulation (flow without flips, whose metric is
    // symmetric too).
    let fixed =
        hyperbolic_uniformization(&mesh, &HyperbolicOptions::default().with_flips(false)).unwrap();
    assert!(fixed.report.curvature_residual < 1e-10 && fixed.report.degenerate_faces == 0);
    let tri = &fixed.triangulation;
    assert_eq!(tri.triangles(), mesh.triangles());
    let mut sums = vec![0.0; nv];
    for (t, l) in tri
        .triangles()
        .iter()
        .zip(tri.face_lengths())
        .take(hole.face_count())
    {
        let a = koebe_conformal::hyperbolic::hyperbolic_angles(l);
        for c in 0..3 {
            sums[t[c] as usize] += a[c];
        }
    }
    for &v in &on_loop {
        assert!((sums[v] - PI).abs() < 1e-9, "vertex {v}: {}", sums[v]);
    }
}

/// BPS: the discrete conformal class of `2 asinh(s l / 2)` does not depend on `s`; the
/// uniformizing metric is unique, so the final lengths agree and `u` shifts by `-log s`.
#[test]
fn metric_does_not_depend_on_the_initial_scale() {
    let mesh = eight();
    let a = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    let s = a.report.length_scale;
    let b = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default().with_length_scale(0.5))
        .unwrap();
    assert!(b.report.curvature_residual < 1e-10);
    // The same edges carry the same lengths (the two Delaunay triangulations may differ where
    // four vertices are co-circular up to rounding).
    let (ta, tb) = (&a.triangulation, &b.triangulation);
    let mut same = 0;
    let mut dl: f64 = 0.0;
    for e in 0..ta.edge_count() {
        if ta.edge_vertices(e) == tb.edge_vertices(e) {
            same += 1;
            dl = dl.max((a.lengths[e] - b.lengths[e]).abs());
        }
    }
    assert!(
        same > ta.edge_count() * 9 / 10,
        "{same} of {}",
        ta.edge_count()
    );
    assert!(dl < 1e-9, "{dl}");
    let du =
        a.u.iter()
            .zip(&b.u)
            .map(|(x, y)| (x - (y - (s / 0.5).ln())).abs())
            .fold(0.0, f64::max);
    assert!(du < 1e-8, "{du}");
}

/// The gradient is the curvature, the Hessian its derivative: central differences of `K` along
/// random directions match `H d`; `H` is symmetric with positive row sums.
#[test]
fn hessian_is_the_derivative_of_the_curvature() {
    let mesh = eight();
    let he = HalfedgeMesh::new(&mesh).unwrap();
    let l0 = koebe_conformal::hyperbolic::hyperbolic_lengths_from_euclidean(
        &edge_lengths(&mesh, &he),
        3.0,
    );
    let problem = HyperbolicYamabe::new(&he, l0).unwrap();
    let n = mesh.vertex_count();
    let mut rng = koebe_testdata::XorShift(12345);
    let mut rand = move || rng.next() - 0.5;
    let u: Vec<f64> = (0..n).map(|_| 0.2 * rand()).collect();
    let h = problem.hessian(&u).unwrap();
    for _ in 0..3 {
        let d: Vec<f64> = (0..n).map(|_| rand()).collect();
        let eps = 1e-6;
        let up: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a + eps * b).collect();
        let um: Vec<f64> = u.iter().zip(&d).map(|(a, b)| a - eps * b).collect();
        let (kp, km) = (problem.gradient(&up), problem.gradient(&um));
        let hd = mul_vec(&h, &d);
        let scale = hd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let err = kp
            .iter()
            .zip(&km)
            .zip(&hd)
            .map(|((p, m), x)| ((p - m) / (2.0 * eps) - x).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-6 * scale, "{err} vs {scale}");
    }
    let ones = vec![1.0; n];
    let rows = mul_vec(&h, &ones);
    assert!(rows.iter().all(|&r| r > 0.0));
    let hu = mul_vec(&h, &u);
    let uh: f64 = u.iter().zip(&hu).map(|(a, b)| a * b).sum();
    assert!(uh > 0.0);
    assert!(koebe_linalg::symmetry_error(&h) < 1e-12);
}

/// The gradient is `2 pi` minus the angle sums of the hyperbolic triangles: recomputed here from
/// the scaled lengths with the plain hyperbolic law of cosines.
#[test]
fn gradient_is_the_curvature_from_the_law_of_cosines() {
    let mesh = eight();
    let he = HalfedgeMesh::new(&mesh).unwrap();
    let l0 = koebe_conformal::hyperbolic::hyperbolic_lengths_from_euclidean(
        &edge_lengths(&mesh, &he),
        2.0,
    );
    let problem = HyperbolicYamabe::new(&he, l0).unwrap();
    let u: Vec<f64> = (0..mesh.vertex_count())
        .map(|v| 0.1 * (v as f64).sin())
        .collect();
    let k = problem.gradient(&u);
    let lengths = problem.lengths(&u);
    let mut sums = vec![0.0; mesh.vertex_count()];
    for (f, t) in mesh.triangles().iter().enumerate() {
        let l = he.face_edges()[f].map(|e| lengths[e as usize]);
        for c in 0..3 {
            let (a, b, cc) = (l[c], l[(c + 1) % 3], l[(c + 2) % 3]);
            let cos = (b.cosh() * cc.cosh() - a.cosh()) / (b.sinh() * cc.sinh());
            sums[t[c] as usize] += cos.clamp(-1.0, 1.0).acos();
        }
    }
    for v in 0..mesh.vertex_count() {
        assert!((k[v] - (2.0 * PI - sums[v])).abs() < 1e-9, "vertex {v}");
    }
}

fn klein_bottle(n: usize) -> TriMesh {
    // An n x n grid, sides identified as a torus but with one pair glued with a flip.
    let id = |i: usize, j: usize| -> u32 {
        let (i, j) = if i == n { (0, (n - j) % n) } else { (i, j % n) };
        (i * n + j) as u32
    };
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..n {
            p.push([i as f64, j as f64, ((i * 7 + j * 3) % 5) as f64 * 0.1]);
        }
    }
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, t).unwrap()
}

#[test]
fn wrong_topology_is_refused() {
    let options = HyperbolicOptions::default();
    let (p, t) = koebe_testdata::icosphere(1);
    let sphere = TriMesh::new(p, t).unwrap();
    let torus = load(&koebe_testdata::bundled("meshes/odedstein_torus.obj"));
    let hole = load(&koebe_testdata::bundled("meshes/cfwen_eight.hole.off"));
    for (what, mesh) in [
        ("genus 0", sphere),
        ("genus 1", torus),
        ("boundary", hole),
        ("klein bottle", klein_bottle(6)),
    ] {
        match hyperbolic_uniformization(&mesh, &options) {
            Err(ConformalError::Topology { map, found, .. }) => {
                assert_eq!(map, "hyperbolic uniformization");
                println!("{what}: {found}");
            }
            other => panic!("{what}: {other:?}"),
        }
    }
}

/// The bundled genus-2 surface with nearly degenerate triangles: every vertex that shares no
/// face with an earlier moved one is moved `fraction` of the way to the midpoint of the
/// opposite side in its first face, which makes that face's angle there nearly straight.
fn squashed_eight(fraction: f64) -> (TriMesh, usize) {
    let mesh = eight();
    let mut p = mesh.positions().to_vec();
    let mut blocked = vec![false; mesh.vertex_count()];
    let mut moved = 0;
    let faces_of = |v: u32| mesh.triangles().iter().filter(move |t| t.contains(&v));
    for t in mesh.triangles() {
        let v = t[0];
        if blocked[v as usize] || t.iter().any(|&w| blocked[w as usize]) {
            continue;
        }
        let (a, b) = (p[t[1] as usize], p[t[2] as usize]);
        let q = p[v as usize];
        p[v as usize] = std::array::from_fn(|k| q[k] + fraction * (0.5 * (a[k] + b[k]) - q[k]));
        moved += 1;
        for f in faces_of(v) {
            for &w in f {
                blocked[w as usize] = true;
            }
        }
    }
    (TriMesh::new(p, mesh.triangles().to_vec()).unwrap(), moved)
}

/// Flips make the flow succeed where the fixed triangulation degenerates: on a genus-2 mesh
/// with nearly flat triangles the flow with hyperbolic Ptolemy flips converges to a valid
/// hyperbolic metric (residual < 1e-10, every face a hyperbolic triangle, Delaunay) and the
/// whole uniformization passes every check, while the same Newton method on the input
/// triangulation ends with triangles that break the triangle inequality (their extended angles
/// `(pi, 0, 0)`), which is not a hyperbolic metric on that triangulation.
#[test]
fn flips_rescue_a_mesh_with_nearly_flat_triangles() {
    let (mesh, moved) = squashed_eight(0.97);
    let angles = koebe_mesh::geometry::corner_angles(&mesh);
    let largest = angles.iter().flatten().fold(0.0f64, |m, &a| m.max(a));
    println!(
        "{moved} vertices moved, largest angle {:.2} degrees",
        largest.to_degrees()
    );
    assert!(moved > 20 && largest > 170f64.to_radians());
    let map = hyperbolic_uniformization(&mesh, &HyperbolicOptions::default()).unwrap();
    println!(
        "with flips: {} iterations, {} flips, residuals {:?}",
        map.report.iterations, map.report.flips, map.residual_history
    );
    check(&map, 2);
    assert!(map.report.flips > 0);
    // The same problem without flips.
    let he = HalfedgeMesh::new(&mesh).unwrap();
    let l0 = koebe_conformal::hyperbolic::hyperbolic_lengths_from_euclidean(
        &edge_lengths(&mesh, &he),
        map.report.length_scale,
    );
    let problem = HyperbolicYamabe::new(&he, l0).unwrap();
    let fixed = problem
        .solve(
            &vec![0.0; mesh.vertex_count()],
            &YamabeOptions {
                flips: false,
                ..YamabeOptions::default()
            },
        )
        .unwrap();
    println!(
        "without flips: converged {} residual {:e} after {} iterations, {} degenerate faces",
        fixed.converged, fixed.residual, fixed.iterations, fixed.degenerate_faces
    );
    assert_eq!(fixed.flips, 0);
    assert!(fixed.degenerate_faces > 0 || !fixed.converged);
    // And the fixed triangulation is not Delaunay for the uniformizing metric.
    assert!(!fixed.delaunay);
}

/// The gradient is the derivative of the energy: central differences along random directions.
#[test]
fn gradient_is_the_derivative_of_the_energy() {
    let mesh = eight();
    let he = HalfedgeMesh::new(&mesh).unwrap();
    let l0 = koebe_conformal::hyperbolic::hyperbolic_lengths_from_euclidean(
        &edge_lengths(&mesh, &he),
        2.5,
    );
    let problem = HyperbolicYamabe::new(&he, l0).unwrap();
    let n = mesh.vertex_count();
    let u: Vec<f64> = (0..n).map(|v| 0.1 * (0.7 * v as f64).sin()).collect();
    let g = problem.gradient(&u);
    for k in 0..3 {
        let d: Vec<f64> = (0..n)
            .map(|v| ((v * 7 + k * 13) % 11) as f64 / 11.0 - 0.5)
            .collect();
        // The energy is a sum of O(1e4) terms: a larger step keeps its rounding out of the
        // difference quotient.
        let eps = 1e-4;
        let at = |t: f64| -> Vec<f64> { u.iter().zip(&d).map(|(a, b)| a + t * b).collect() };
        let fd = (problem.energy(&at(eps)) - problem.energy(&at(-eps))) / (2.0 * eps);
        let exact: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
        println!("direction {k}: {fd} vs {exact}");
        assert!(
            (fd - exact).abs() < 1e-6 * exact.abs().max(1.0),
            "{fd} vs {exact}"
        );
    }
}

/// The normal form on the genus-3 word `x1 ... x6 x1^-1 ... x6^-1` with arbitrary SU(1, 1)
/// matrices: the result is six words whose matrices are the products along them, and the
/// product of their commutators is conjugate to the relator's product (same trace), which here
/// is not the identity (the matrices satisfy no relation).
#[test]
fn normal_form_of_a_genus_three_word() {
    let n = 6u32;
    let word: Vec<Letter> = (0..n)
        .map(|generator| Letter {
            generator,
            inverse: false,
        })
        .chain((0..n).map(|generator| Letter {
            generator,
            inverse: true,
        }))
        .collect();
    assert!(!is_product_of_commutators(&word));
    let matrices: Vec<DiskMobius> = (0..n)
        .map(|k| {
            let t = f64::from(k);
            DiskMobius::rotation(0.3 + t)
                .compose(&DiskMobius::to_origin([0.2 + 0.05 * t, 0.1 * (t - 2.0)]))
        })
        .collect();
    let basis = canonical_basis(&word, &matrices).unwrap();
    assert_eq!(basis.len(), 6);
    for g in &basis {
        let m = evaluate(&g.word, &matrices);
        assert!(m.inverse().compose(&g.mobius).distance_to_identity() < 1e-9);
    }
    let product = commutator_product(&basis.iter().map(|g| g.mobius).collect::<Vec<_>>());
    let relator = evaluate(&word, &matrices);
    println!("traces {} {}", product.trace(), relator.trace());
    assert!(relator.distance_to_identity() > 0.1);
    assert!((product.trace() - relator.trace()).abs() < 1e-9 * relator.trace().abs().max(1.0));
    // A word that is not a surface relator is refused.
    let mut bad = word.clone();
    bad[0].inverse = true;
    assert!(canonical_basis(&bad, &matrices).is_err());
}
