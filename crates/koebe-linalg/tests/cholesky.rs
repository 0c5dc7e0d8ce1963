mod common;

use common::*;
use koebe_linalg::*;

fn relative_error(x: &[f64], reference: &[f64]) -> f64 {
    max_abs_diff(x, reference) / max_abs(reference)
}

#[test]
fn cholesky_agrees_with_dense_elimination() {
    let mut rng = Rng(1);
    for &n in &[1usize, 5, 40, 120] {
        let d = random_spd(&mut rng, n);
        let a = to_sparse(&d);
        let b = rng.vec(n);
        let reference = dense_solve(&d, &b);
        for ordering in [
            CholeskyOrdering::Amd,
            CholeskyOrdering::Identity,
            CholeskyOrdering::Custom((0..n).rev().collect()),
        ] {
            let chol = Cholesky::with_ordering(&a, &ordering).unwrap();
            assert_eq!(chol.dim(), n);
            let x = chol.solve(&b);
            let err = relative_error(&x, &reference);
            assert!(err < 1e-12, "n = {n}, {ordering:?}: relative error {err:e}");
        }
    }
}

#[test]
fn refactor_reuses_symbolic_and_matches_fresh_factorization() {
    let mut rng = Rng(2);
    let n = 80;
    let d = random_spd(&mut rng, n);
    let a = to_sparse(&d);
    let mut chol = Cholesky::new(&a).unwrap();
    // Same pattern, new values: scale the off-diagonal part and add to the diagonal.
    let mut a2 = a.clone();
    {
        let cols: Vec<usize> = (0..n)
            .flat_map(|j| std::iter::repeat_n(j, a.symbolic().col_range(j).len()))
            .collect();
        let rows = a.symbolic().row_idx().to_vec();
        for (k, v) in a2.val_mut().iter_mut().enumerate() {
            *v = if rows[k] == cols[k] {
                *v + 1.5
            } else {
                0.7 * *v
            };
        }
    }
    chol.refactor(&a2).unwrap();
    let fresh = Cholesky::new(&a2).unwrap();
    let b = rng.vec(n);
    let x = chol.solve(&b);
    let y = fresh.solve(&b);
    assert_eq!(x, y, "refactor and fresh factorization differ");
    let reference = dense_solve(&to_dense(&a2), &b);
    assert!(relative_error(&x, &reference) < 1e-12);

    // A shared symbolic factorization.
    let shared = chol.symbolic().clone();
    assert!(shared.matches_pattern(&a));
    assert!(shared.factor_len() >= n);
    let other = Cholesky::with_symbolic(&shared, &a).unwrap();
    let reference = dense_solve(&d, &b);
    assert!(relative_error(&other.solve(&b), &reference) < 1e-12);

    // A different pattern is refused and leaves the factorization intact.
    let extra = add_scaled(&a2, 1e-3, &{
        let mut t = TripletBuilder::new(n, n);
        for i in 0..n - 1 {
            t.push(i + 1, i, 1.0);
            t.push(i, i + 1, 1.0);
            t.push(i, i, 4.0);
        }
        t.push(n - 1, n - 1, 4.0);
        t.build().unwrap()
    })
    .unwrap();
    if !shared.matches_pattern(&extra) {
        assert_eq!(chol.refactor(&extra), Err(LinalgError::PatternMismatch));
    }
    let smaller = submatrix(
        &a2,
        &(0..n - 1).collect::<Vec<_>>(),
        &(0..n - 1).collect::<Vec<_>>(),
    );
    assert_eq!(chol.refactor(&smaller), Err(LinalgError::PatternMismatch));
    // An indefinite matrix of the same pattern fails and keeps the previous factor.
    let negated = scaled(&a2, -1.0);
    assert_eq!(
        chol.refactor(&negated),
        Err(LinalgError::NotPositiveDefinite)
    );
    assert_eq!(chol.solve(&b), y);
}

#[test]
fn complex_and_many_right_hand_sides() {
    let mut rng = Rng(3);
    let n = 60;
    let a = to_sparse(&random_spd(&mut rng, n));
    let chol = Cholesky::new(&a).unwrap();
    let re = rng.vec(n);
    let im = rng.vec(n);
    let z: Vec<Complex64> = re
        .iter()
        .zip(&im)
        .map(|(&r, &i)| Complex64::new(r, i))
        .collect();
    let w = chol.solve_complex(&z);
    let xr = chol.solve(&re);
    let xi = chol.solve(&im);
    for k in 0..n {
        assert!((w[k].re - xr[k]).abs() <= 1e-14 * max_abs(&xr));
        assert!((w[k].im - xi[k]).abs() <= 1e-14 * max_abs(&xi));
    }
    let many = chol.solve_many(&[re.clone(), im.clone(), re.clone()]);
    assert_eq!(many.len(), 3);
    assert!(max_abs_diff(&many[0], &xr) <= 1e-14 * max_abs(&xr));
    assert!(max_abs_diff(&many[1], &xi) <= 1e-14 * max_abs(&xi));
    assert!(max_abs_diff(&many[2], &xr) <= 1e-14 * max_abs(&xr));
    assert!(chol.solve_many(&[]).is_empty());
}

#[test]
fn failures_are_reported_not_panicked() {
    // Indefinite: eigenvalues 3 and -1.
    let indefinite = to_sparse(&vec![vec![1.0, 2.0], vec![2.0, 1.0]]);
    assert_eq!(
        Cholesky::new(&indefinite).unwrap_err(),
        LinalgError::NotPositiveDefinite
    );
    // Positive semidefinite (singular) 1D Neumann Laplacian.
    let mut t = TripletBuilder::new(4, 4);
    for i in 0..3 {
        t.extend([
            (i, i, 1.0),
            (i + 1, i + 1, 1.0),
            (i, i + 1, -1.0),
            (i + 1, i, -1.0),
        ]);
    }
    let singular = t.build().unwrap();
    assert_eq!(
        Cholesky::new(&singular).unwrap_err(),
        LinalgError::NotPositiveDefinite
    );
    let nan = to_sparse(&vec![vec![2.0, 0.0], vec![f64::NAN, 2.0]]);
    assert_eq!(
        Cholesky::new(&nan).unwrap_err(),
        LinalgError::NonFinite { row: 1, col: 0 }
    );
    let rect = TripletBuilder::new(2, 3).build().unwrap();
    assert!(matches!(
        Cholesky::new(&rect),
        Err(LinalgError::Dimension(_))
    ));
    let a = identity(3);
    assert_eq!(
        Cholesky::with_ordering(&a, &CholeskyOrdering::Custom(vec![0, 2, 2])).unwrap_err(),
        LinalgError::InvalidPermutation {
            position: 2,
            value: 2
        }
    );
    let empty = Cholesky::new(&identity(0)).unwrap();
    assert!(empty.solve(&[]).is_empty());
}

#[test]
fn lu_agrees_with_dense_elimination() {
    let mut rng = Rng(4);
    for &n in &[1usize, 7, 50, 150] {
        let mut d = random_sparse(&mut rng, n, 3);
        for (i, row) in d.iter_mut().enumerate() {
            row[i] += 2.0; // keep it comfortably nonsingular
        }
        let a = to_sparse(&d);
        let lu = Lu::new(&a).unwrap();
        assert_eq!(lu.dim(), n);
        let b = rng.vec(n);
        let reference = dense_solve(&d, &b);
        let err = relative_error(&lu.solve(&b), &reference);
        assert!(err < 1e-12, "n = {n}: relative error {err:e}");
        let transposed: Dense = (0..n).map(|i| (0..n).map(|j| d[j][i]).collect()).collect();
        let err = relative_error(&lu.solve_transpose(&b), &dense_solve(&transposed, &b));
        assert!(err < 1e-12, "n = {n}: transpose relative error {err:e}");
        let im = rng.vec(n);
        let z: Vec<Complex64> = b
            .iter()
            .zip(&im)
            .map(|(&r, &i)| Complex64::new(r, i))
            .collect();
        let w = lu.solve_complex(&z);
        let xi = lu.solve(&im);
        assert!(w
            .iter()
            .zip(&xi)
            .all(|(w, x)| (w.im - x).abs() <= 1e-13 * max_abs(&xi)));
    }
}

#[test]
fn lu_refactor_and_singular_matrices() {
    let mut rng = Rng(5);
    let n = 30;
    let mut d = random_sparse(&mut rng, n, 2);
    for (i, row) in d.iter_mut().enumerate() {
        row[i] += 3.0;
    }
    let a = to_sparse(&d);
    let mut lu = Lu::new(&a).unwrap();
    let a2 = scaled(&a, 2.0);
    lu.refactor(&a2).unwrap();
    let b = rng.vec(n);
    let x = lu.solve(&b);
    let reference: Vec<f64> = dense_solve(&d, &b).iter().map(|v| v / 2.0).collect();
    assert!(relative_error(&x, &reference) < 1e-12);

    // Numerically singular: two equal rows.
    let s = to_sparse(&vec![
        vec![1.0, 2.0, 0.0],
        vec![1.0, 2.0, 0.0],
        vec![0.0, 1.0, 1.0],
    ]);
    assert_eq!(Lu::new(&s).unwrap_err(), LinalgError::Singular);
    // Structurally singular: an empty column.
    let s = to_sparse(&vec![vec![1.0, 0.0], vec![1.0, 0.0]]);
    assert_eq!(Lu::new(&s).unwrap_err(), LinalgError::Singular);
}
