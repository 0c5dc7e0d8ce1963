mod common;

use common::*;
use koebe_discrete::*;
use koebe_linalg::{add_scaled, mul_vec, quadratic_form, transpose, SparseMatrix};
use koebe_mesh::geometry::{face_areas, face_edge_lengths, face_normals};

fn sum_all(m: &SparseMatrix) -> f64 {
    m.val().iter().sum()
}

#[test]
fn mass_matrices_integrate_exactly() {
    let (mesh, boundary) = jittered_grid(16, 0.3, 21);
    let n = mesh.vertex_count();
    // The unit square: area 1, integral of x is 1/2, of x^2 is 1/3 (exact for linear x with the
    // Galerkin mass), perimeter 4.
    let lumped = lumped_mass(&mesh);
    assert!((lumped.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    let galerkin = galerkin_mass(&mesh);
    assert!((sum_all(&galerkin) - 1.0).abs() < 1e-14);
    let x: Vec<f64> = mesh.positions().iter().map(|p| p[0]).collect();
    let ones = vec![1.0; n];
    assert!((dot(&ones, &mul_vec(&galerkin, &x)) - 0.5).abs() < 1e-14);
    assert!((quadratic_form(&galerkin, &x) - 1.0 / 3.0).abs() < 1e-14);
    assert!((dot(&lumped, &x) - 0.5).abs() < 1e-14); // lumped integrates linear functions exactly
    assert!(koebe_linalg::symmetry_error(&galerkin) == 0.0);

    let lengths = face_edge_lengths(&mesh);
    let lumped_l = lumped_mass_from_lengths(n, mesh.triangles(), &lengths).unwrap();
    assert!(lumped_l
        .iter()
        .zip(&lumped)
        .all(|(a, b)| (a - b).abs() < 1e-15));
    let galerkin_l = galerkin_mass_from_lengths(n, mesh.triangles(), &lengths).unwrap();
    assert!(add_scaled(&galerkin, -1.0, &galerkin_l)
        .unwrap()
        .val()
        .iter()
        .all(|v| v.abs() < 1e-15));
    assert!(matches!(
        lumped_mass_from_lengths(n, mesh.triangles(), &lengths[1..]),
        Err(DiscreteError::CountMismatch { .. })
    ));

    // Boundary mass: total length 4; Galerkin integral of x^2 along the boundary:
    // bottom and top 1/3 each, right side (x = 1) 1, left side 0.
    for kind in [MassKind::Lumped, MassKind::Galerkin] {
        let b = boundary_mass(&mesh, std::slice::from_ref(&boundary), kind).unwrap();
        // 256 summed entries: a rounding error of a few 1e-15 relative.
        assert!(
            (sum_all(&b) - 4.0).abs() < 4e-14,
            "{kind:?}: {}",
            sum_all(&b)
        );
        assert!(
            (dot(&ones, &mul_vec(&b, &x)) - 2.0).abs() < 1e-14,
            "{kind:?}"
        ); // integral of x
        let interior = (0..n).find(|v| !boundary.contains(&(*v as u32))).unwrap();
        assert_eq!(mul_vec(&b, &ones)[interior], 0.0);
    }
    let b = boundary_mass(&mesh, std::slice::from_ref(&boundary), MassKind::Galerkin).unwrap();
    assert!((quadratic_form(&b, &x) - 5.0 / 3.0).abs() < 1e-14);
    assert_eq!(
        boundary_mass(&mesh, &[vec![0, 1, n as u32]], MassKind::Lumped).unwrap_err(),
        DiscreteError::LoopVertexOutOfRange {
            boundary_loop: 0,
            vertex: n,
            vertex_count: n
        }
    );
    assert!(matches!(
        boundary_mass_from_lengths(n, &[vec![0, 1, 2]], &[vec![1.0, 1.0]], MassKind::Lumped),
        Err(DiscreteError::CountMismatch { .. })
    ));
}

#[test]
fn closed_surface_masses_sum_to_the_area() {
    let t = torus(24, 12, 3.0, 1.0);
    let area: f64 = face_areas(&t).iter().sum();
    assert!((lumped_mass(&t).iter().sum::<f64>() - area).abs() < 1e-12 * area);
    assert!((sum_all(&galerkin_mass(&t)) - area).abs() < 1e-12 * area);
    // The polyhedral torus approaches 4 pi^2 R r from below.
    let smooth = 4.0 * std::f64::consts::PI.powi(2) * 3.0;
    assert!(area < smooth && area > 0.95 * smooth, "{area} vs {smooth}");
}

#[test]
fn gradient_of_a_linear_function_is_exact_per_face() {
    let g = [0.3, -1.7, 0.9];
    let linear = |p: &[f64; 3]| g[0] * p[0] + g[1] * p[1] + g[2] * p[2] + 0.25;
    // Planar mesh: the in-plane part of g exactly.
    let (grid, _) = jittered_grid(12, 0.3, 4);
    let u: Vec<f64> = grid.positions().iter().map(linear).collect();
    for grad in face_gradients(&grid, &u).unwrap() {
        assert!(
            (grad[0] - g[0]).abs() < 1e-13
                && (grad[1] - g[1]).abs() < 1e-13
                && grad[2].abs() < 1e-15
        );
    }
    // Curved surface: the projection of g onto each face plane.
    let t = torus(20, 11, 2.0, 0.8);
    let u: Vec<f64> = t.positions().iter().map(linear).collect();
    let grads = face_gradients(&t, &u).unwrap();
    for (grad, nrm) in grads.iter().zip(face_normals(&t)) {
        let gn: f64 = (0..3).map(|d| g[d] * nrm[d]).sum();
        for d in 0..3 {
            assert!((grad[d] - (g[d] - gn * nrm[d])).abs() < 1e-13, "{grad:?}");
        }
    }
    // The operator gives the same numbers, row 3 f + d.
    let op = gradient_operator(&t).unwrap();
    assert_eq!(
        (op.nrows(), op.ncols()),
        (3 * t.face_count(), t.vertex_count())
    );
    let stacked = mul_vec(&op, &u);
    for (f, grad) in grads.iter().enumerate() {
        for d in 0..3 {
            assert!((stacked[3 * f + d] - grad[d]).abs() < 1e-14);
        }
    }
}

#[test]
fn laplacian_is_the_divergence_of_the_gradient() {
    let t = torus(16, 9, 2.0, 0.6);
    let l = cotan_laplacian(&t);
    let scale = l.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // L = G^T diag(A) G.
    let g = gradient_operator(&t).unwrap();
    let areas = face_areas(&t);
    let weighted =
        koebe_linalg::diagonal(&areas.iter().flat_map(|&a| [a, a, a]).collect::<Vec<_>>());
    let gt = transpose(&g);
    let mut rng = Rng(17);
    let u = rng.vec(t.vertex_count());
    let lu = mul_vec(&l, &u);
    let via_gradient = mul_vec(&gt, &mul_vec(&weighted, &mul_vec(&g, &u)));
    assert!(lu
        .iter()
        .zip(&via_gradient)
        .all(|(a, b)| (a - b).abs() < 1e-12 * scale));
    // divergence(grad u) = -L u, as a function and as an operator.
    let div = divergence(&t, &face_gradients(&t, &u).unwrap()).unwrap();
    assert!(lu
        .iter()
        .zip(&div)
        .all(|(a, b)| (a + b).abs() < 1e-12 * scale));
    let d_op = divergence_operator(&t).unwrap();
    let div2 = mul_vec(&d_op, &mul_vec(&g, &u));
    assert!(lu
        .iter()
        .zip(&div2)
        .all(|(a, b)| (a + b).abs() < 1e-12 * scale));
    assert!(matches!(
        divergence(&t, &[[0.0; 3]]),
        Err(DiscreteError::CountMismatch { .. })
    ));
    assert!(matches!(
        face_gradients(&t, &[0.0]),
        Err(DiscreteError::CountMismatch { .. })
    ));
}

#[test]
fn degenerate_face_has_no_gradient() {
    let mesh = koebe_mesh::TriMesh::from_planar(
        &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [2.0, 0.0]],
        vec![[0, 1, 2], [0, 3, 1]],
    )
    .unwrap();
    assert!(matches!(
        gradient_operator(&mesh),
        Err(DiscreteError::DegenerateFace { face: 1, .. })
    ));
}
