mod common;

use common::*;
use faer::{Mat, Side};
use koebe_linalg::*;
use std::f64::consts::PI;

/// Tridiagonal (-1, 2, -1): the 1D Dirichlet Laplacian, eigenvalues 2 - 2 cos(k pi / (n + 1)).
fn dirichlet_1d(n: usize) -> SparseMatrix {
    let mut t = TripletBuilder::new(n, n);
    for i in 0..n {
        t.push(i, i, 2.0);
        if i + 1 < n {
            t.extend([(i, i + 1, -1.0), (i + 1, i, -1.0)]);
        }
    }
    t.build().unwrap()
}

/// Graph Laplacian of an m x m grid (PSD, constants in its kernel), and its boundary nodes in order
/// around the square.
fn grid_laplacian(m: usize) -> (SparseMatrix, Vec<usize>) {
    let id = |i: usize, j: usize| j * m + i;
    let mut t = TripletBuilder::new(m * m, m * m);
    let mut edge =
        |a: usize, b: usize, w: f64| t.extend([(a, a, w), (b, b, w), (a, b, -w), (b, a, -w)]);
    for j in 0..m {
        for i in 0..m {
            // Unequal weights so that no eigenvalue is repeated by symmetry.
            if i + 1 < m {
                edge(
                    id(i, j),
                    id(i + 1, j),
                    1.0 + 0.1 * (i as f64) + 0.05 * (j as f64),
                );
            }
            if j + 1 < m {
                edge(id(i, j), id(i, j + 1), 1.3 - 0.02 * (i as f64));
            }
        }
    }
    let mut boundary = Vec::new();
    boundary.extend((0..m - 1).map(|i| id(i, 0)));
    boundary.extend((0..m - 1).map(|j| id(m - 1, j)));
    boundary.extend((0..m - 1).map(|i| id(m - 1 - i, m - 1)));
    boundary.extend((0..m - 1).map(|j| id(0, m - 1 - j)));
    (t.build().unwrap(), boundary)
}

/// Boundary mass along the closed node sequence `boundary` with edge lengths `lengths`, lumped or
/// Galerkin, as an n x n matrix with only boundary rows nonzero.
fn boundary_mass(n: usize, boundary: &[usize], lengths: &[f64], galerkin: bool) -> SparseMatrix {
    let mut t = TripletBuilder::new(n, n);
    for k in 0..boundary.len() {
        let (a, b, l) = (boundary[k], boundary[(k + 1) % boundary.len()], lengths[k]);
        if galerkin {
            t.extend([
                (a, a, l / 3.0),
                (b, b, l / 3.0),
                (a, b, l / 6.0),
                (b, a, l / 6.0),
            ]);
        } else {
            t.extend([(a, a, l / 2.0), (b, b, l / 2.0)]);
        }
    }
    t.build().unwrap()
}

/// Sorted eigenvalues of the symmetric dense matrix `c`.
fn dense_eigenvalues(c: &Dense) -> Vec<f64> {
    let n = c.len();
    let m = Mat::from_fn(n, n, |i, j| 0.5 * (c[i][j] + c[j][i]));
    let mut v = m.self_adjoint_eigenvalues(Side::Lower).unwrap();
    v.sort_by(f64::total_cmp);
    v
}

/// Finite eigenvalues of the pencil (A, B) with B nonzero only on the `support` rows and columns:
/// those of (S, B_SS) with S the Schur complement of A on the support (the Dirichlet-to-Neumann
/// map), computed densely.
fn reference_pencil_eigenvalues(a: &SparseMatrix, b: &SparseMatrix, support: &[usize]) -> Vec<f64> {
    let n = a.nrows();
    let ad = to_dense(a);
    let bd = to_dense(b);
    let mut on = vec![false; n];
    support.iter().for_each(|&s| on[s] = true);
    let interior: Vec<usize> = (0..n).filter(|&i| !on[i]).collect();
    let aii: Dense = interior
        .iter()
        .map(|&i| interior.iter().map(|&j| ad[i][j]).collect())
        .collect();
    let ns = support.len();
    let mut s = vec![vec![0.0; ns]; ns];
    for (q, &sq) in support.iter().enumerate() {
        let rhs: Vec<f64> = interior.iter().map(|&i| ad[i][sq]).collect();
        let y = dense_solve(&aii, &rhs); // A_II^{-1} A_I,sq
        for (p, &sp) in support.iter().enumerate() {
            let coupling: f64 = interior.iter().zip(&y).map(|(&i, yi)| ad[sp][i] * yi).sum();
            s[p][q] = ad[sp][sq] - coupling;
        }
    }
    // B_SS^{-1/2} from its eigendecomposition.
    let bss = Mat::from_fn(ns, ns, |p, q| bd[support[p]][support[q]]);
    let evd = bss.self_adjoint_eigen(Side::Lower).unwrap();
    let (u, d) = (evd.U(), evd.S().column_vector());
    let inv_sqrt = Mat::from_fn(ns, ns, |p, q| {
        (0..ns)
            .map(|k| u[(p, k)] * u[(q, k)] / d[k].sqrt())
            .sum::<f64>()
    });
    let sm = Mat::from_fn(ns, ns, |p, q| s[p][q]);
    let c = &inv_sqrt * &sm * &inv_sqrt;
    dense_eigenvalues(
        &(0..ns)
            .map(|p| (0..ns).map(|q| c[(p, q)]).collect())
            .collect(),
    )
}

#[test]
fn dirichlet_laplacian_eigenpairs_match_the_analytic_ones() {
    let n = 60;
    let a = dirichlet_1d(n);
    let result = smallest_eigenpairs(&a, &EigenOptions::with_count(4)).unwrap();
    assert!(result.converged, "{result:?}");
    assert!(result.shift < 0.0);
    for k in 0..4 {
        let exact = 2.0 - 2.0 * ((k + 1) as f64 * PI / (n + 1) as f64).cos();
        let got = result.eigenvalues[k];
        assert!(
            (got - exact).abs() <= 1e-12 * exact,
            "k = {k}: {got} vs {exact}"
        );
        assert!(result.residuals[k] <= 1e-10);
        // Eigenvector: sin(k pi i / (n + 1)), unit norm, largest entry positive.
        let mut s: Vec<f64> = (0..n)
            .map(|i| ((k + 1) as f64 * PI * (i + 1) as f64 / (n + 1) as f64).sin())
            .collect();
        let norm = dot_(&s, &s).sqrt();
        let big = s
            .iter()
            .copied()
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        s.iter_mut().for_each(|v| *v *= big.signum() / norm);
        let err = max_abs_diff(&result.eigenvectors[k], &s);
        assert!(err < 1e-8, "k = {k}: eigenvector error {err:e}");
    }
    // Deterministic: the same call gives the same bits.
    assert_eq!(
        smallest_eigenpairs(&a, &EigenOptions::with_count(4)).unwrap(),
        result
    );
}

#[test]
fn diagonal_pencil() {
    let a_diag = [3.0, 1.0, 8.0, 0.5, 2.0, 6.0];
    let b_diag = [1.0, 4.0, 2.0, 0.25, 0.5, 1.0];
    let result = smallest_generalized_eigenpairs(
        &diagonal(&a_diag),
        &diagonal(&b_diag),
        &EigenOptions::with_count(3),
    )
    .unwrap();
    assert!(result.converged);
    // Ratios: 3, 0.25, 4, 2, 4, 6 -> smallest three 0.25, 2, 3.
    for (got, exact) in result.eigenvalues.iter().zip([0.25, 2.0, 3.0]) {
        assert!((got - exact).abs() < 1e-13, "{got} vs {exact}");
    }
    // B-normalized: x^T B x = 1, the eigenvector of 0.25 is e_1 / sqrt(4).
    assert!((result.eigenvectors[0][1] - 0.5).abs() < 1e-10);
}

#[test]
fn singular_boundary_mass_pencil_like_spectral_conformal_parameterization() {
    let m = 8;
    let (a, boundary) = grid_laplacian(m);
    let n = m * m;
    let lengths: Vec<f64> = (0..boundary.len())
        .map(|k| 0.5 + 0.1 * ((k * 7) % 5) as f64)
        .collect();
    for galerkin in [false, true] {
        let b = boundary_mass(n, &boundary, &lengths, galerkin);
        let reference = reference_pencil_eigenvalues(&a, &b, &boundary);
        assert!(
            reference[0].abs() < 1e-10,
            "the constant is in the kernel: {}",
            reference[0]
        );
        // Deflating the constants: the smallest nontrivial pairs.
        let options = EigenOptions::with_count(3).with_deflation(vec![vec![1.0; n]]);
        let result = smallest_generalized_eigenpairs(&a, &b, &options).unwrap();
        assert!(result.converged, "galerkin = {galerkin}: {result:?}");
        for k in 0..3 {
            let (got, exact) = (result.eigenvalues[k], reference[k + 1]);
            assert!(
                (got - exact).abs() <= 1e-10 * exact,
                "galerkin = {galerkin}, k = {k}: {got} vs {exact}"
            );
        }
        // B-orthonormal and B-orthogonal to the constants.
        let x = &result.eigenvectors[0];
        let bx = mul_vec(&b, x);
        assert!((dot_(x, &bx) - 1.0).abs() < 1e-12);
        assert!(dot_(&vec![1.0; n], &bx).abs() < 1e-10);
        // Without deflation the constant comes first.
        let plain = smallest_generalized_eigenpairs(&a, &b, &EigenOptions::with_count(2)).unwrap();
        assert!(plain.converged);
        assert!(
            plain.eigenvalues[0].abs() < 1e-10 * reference[1],
            "{}",
            plain.eigenvalues[0]
        );
        assert!((plain.eigenvalues[1] - reference[1]).abs() <= 1e-10 * reference[1]);
        let c = &plain.eigenvectors[0];
        let spread = c.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            - c.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        assert!(
            spread < 1e-6,
            "first eigenvector is not constant: spread {spread:e}"
        );
    }
}

#[test]
fn shift_inside_the_spectrum_finds_the_nearest_eigenvalues() {
    let n = 40;
    let a = dirichlet_1d(n);
    let exact = |k: usize| 2.0 - 2.0 * (k as f64 * PI / (n + 1) as f64).cos();
    let shift = 0.5 * (exact(10) + exact(11)) + 0.1 * (exact(11) - exact(10));
    let options = EigenOptions::with_count(2).with_shift(shift);
    let result = smallest_eigenpairs(&a, &options).unwrap();
    assert!(result.converged, "{result:?}");
    assert_eq!(result.shift, shift);
    assert!((result.eigenvalues[0] - exact(11)).abs() < 1e-12);
    assert!((result.eigenvalues[1] - exact(10)).abs() < 1e-12);
}

#[test]
fn bad_requests_are_errors() {
    let (a, boundary) = grid_laplacian(5);
    let n = 25;
    let b = boundary_mass(n, &boundary, &vec![1.0; boundary.len()], false);
    // A deflation vector supported on the interior only has zero B-norm.
    let mut interior = vec![0.0; n];
    interior[12] = 1.0;
    let options = EigenOptions::default().with_deflation(vec![vec![1.0; n], interior]);
    assert_eq!(
        smallest_generalized_eigenpairs(&a, &b, &options).unwrap_err(),
        LinalgError::DegenerateDeflation { index: 1 }
    );
    assert!(matches!(
        smallest_generalized_eigenpairs(&a, &identity(3), &EigenOptions::default()),
        Err(LinalgError::Dimension(_))
    ));
    assert!(matches!(
        smallest_eigenpairs(&identity(2), &EigenOptions::with_count(3)),
        Err(LinalgError::Dimension(_))
    ));
    assert!(matches!(
        smallest_generalized_eigenpairs(
            &a,
            &TripletBuilder::new(n, n).build().unwrap(),
            &EigenOptions::default()
        ),
        Err(LinalgError::Dimension(_))
    ));
    // Iteration limit: the result says it did not converge.
    let options = EigenOptions {
        max_iterations: 1,
        tolerance: 1e-15,
        ..EigenOptions::with_count(2)
    };
    let result = smallest_generalized_eigenpairs(&a, &b, &options).unwrap();
    assert_eq!(result.iterations, 1);
    assert!(!result.converged);
}

fn dot_(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}
