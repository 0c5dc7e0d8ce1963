mod common;

use common::*;
use koebe_linalg::*;

/// A random Hermitian positive definite `n x n` matrix `S + i K` (`S` symmetric, `K`
/// antisymmetric, sparse) and its real `2n x 2n` form `[[S, -K], [K, S]]`.
fn random_hermitian(rng: &mut Rng, n: usize) -> (ComplexSparseMatrix, SparseMatrix) {
    let mut s = random_spd(rng, n);
    let mut k = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..i {
            // Only where S has an entry, so the pattern stays that of S.
            if s[i][j] != 0.0 {
                let v = rng.next() - 0.5;
                k[i][j] = v;
                k[j][i] = -v;
            }
        }
    }
    // Adding the row sums of |K| to the diagonal keeps S + i K definite (Gershgorin on the real
    // form).
    for i in 0..n {
        s[i][i] += k[i].iter().map(|v| v.abs()).sum::<f64>();
    }
    let h = complex_from_parts(&to_sparse(&s), &to_sparse(&k)).unwrap();
    let mut real = vec![vec![0.0; 2 * n]; 2 * n];
    for i in 0..n {
        for j in 0..n {
            real[i][j] = s[i][j];
            real[n + i][n + j] = s[i][j];
            real[i][n + j] = -k[i][j];
            real[n + i][j] = k[i][j];
        }
    }
    (h, to_sparse(&real))
}

/// The real matrix `f(h_ij)` on the pattern of `h`.
fn entrywise(h: &ComplexSparseMatrix, f: impl Fn(Complex64) -> f64) -> SparseMatrix {
    let n = h.ncols();
    let mut t = TripletBuilder::new(h.nrows(), n);
    for j in 0..n {
        let range = h.symbolic().col_range(j);
        for (&i, &z) in h.symbolic().row_idx()[range.clone()]
            .iter()
            .zip(&h.val()[range])
        {
            t.push(i, j, f(z));
        }
    }
    t.build().unwrap()
}

#[test]
fn hermitian_solve_equals_the_real_block_form() {
    let mut rng = Rng(11);
    for &n in &[1usize, 7, 60, 150] {
        let (h, q) = random_hermitian(&mut rng, n);
        let b: Vec<Complex64> = (0..n)
            .map(|_| Complex64::new(rng.next() - 0.5, rng.next() - 0.5))
            .collect();
        let real_rhs: Vec<f64> = b
            .iter()
            .map(|z| z.re)
            .chain(b.iter().map(|z| z.im))
            .collect();
        let reference = dense_solve(&to_dense(&q), &real_rhs);
        for ordering in [CholeskyOrdering::Amd, CholeskyOrdering::Identity] {
            let chol = HermitianCholesky::with_ordering(&h, &ordering).unwrap();
            let z = chol.solve(&b);
            let x: Vec<f64> = z
                .iter()
                .map(|z| z.re)
                .chain(z.iter().map(|z| z.im))
                .collect();
            let err = max_abs_diff(&x, &reference) / max_abs(&reference);
            assert!(err < 1e-12, "n = {n}, {ordering:?}: relative error {err:e}");
            // The residual in complex arithmetic, too.
            let r = complex_mul_vec(&h, &z);
            let res = max_complex_diff(&r, &b);
            assert!(res < 1e-12, "n = {n}: residual {res:e}");
        }
    }
}

#[test]
fn real_symbolic_factorization_serves_the_complex_one() {
    let mut rng = Rng(12);
    let n = 90;
    let (h, _) = random_hermitian(&mut rng, n);
    // The real part alone has the same pattern (K only lives where S does).
    let re = entrywise(&h, |z| z.re);
    let symbolic = SymbolicCholesky::new(&re).unwrap();
    assert!(symbolic.matches_pattern(&h));
    let shared = HermitianCholesky::with_symbolic(&symbolic, &h).unwrap();
    let fresh = HermitianCholesky::new(&h).unwrap();
    let b: Vec<Complex64> = (0..n).map(|i| Complex64::new(i as f64, 1.0)).collect();
    let (x, y) = (shared.solve(&b), fresh.solve(&b));
    let diff = max_complex_diff(&x, &y);
    assert!(diff < 1e-10, "shared vs fresh symbolic: {diff:e}");
    // Refactoring with scaled values gives the scaled-down solution.
    let mut refactored = shared.clone();
    let doubled = complex_from_parts(&scaled(&re, 2.0), &entrywise(&h, |z| 2.0 * z.im)).unwrap();
    refactored.refactor(&doubled).unwrap();
    let half = refactored.solve(&b);
    let diff = half
        .iter()
        .zip(&x)
        .map(|(p, q)| (2.0 * p - q).norm())
        .fold(0.0, f64::max);
    assert!(diff < 1e-10, "refactor: {diff:e}");
}

#[test]
fn hermitian_errors_name_the_fault() {
    let d = diagonal(&[1.0, 2.0, 3.0]);
    let im_diag = diagonal(&[0.0, 0.5, 0.0]);
    let h = complex_from_parts(&d, &im_diag).unwrap();
    assert_eq!(
        HermitianCholesky::new(&h).unwrap_err(),
        LinalgError::NotHermitian { index: 1 }
    );
    let negative = complex_from_parts(&diagonal(&[1.0, -2.0, 3.0]), &scaled(&d, 0.0)).unwrap();
    assert_eq!(
        HermitianCholesky::new(&negative).unwrap_err(),
        LinalgError::NotPositiveDefinite
    );
    let nan = complex_from_parts(&diagonal(&[1.0, f64::NAN, 3.0]), &scaled(&d, 0.0)).unwrap();
    assert_eq!(
        HermitianCholesky::new(&nan).unwrap_err(),
        LinalgError::NonFinite { row: 1, col: 1 }
    );
    let other = complex_from_parts(&identity(4), &identity(4)).map(|_| ());
    assert!(other.is_ok());
    let mismatch = complex_from_parts(&identity(3), &identity(4)).unwrap_err();
    assert!(
        matches!(mismatch, LinalgError::Dimension(_)),
        "{mismatch:?}"
    );
    let symbolic = SymbolicCholesky::new(&identity(3)).unwrap();
    let full =
        complex_from_parts(&to_sparse(&vec![vec![2.0, 1.0, 0.0]; 3]), &scaled(&d, 0.0)).unwrap();
    assert_eq!(
        HermitianCholesky::with_symbolic(&symbolic, &full).unwrap_err(),
        LinalgError::PatternMismatch
    );
}

/// Graph Laplacian plus identity of an `m x m` grid, and its node coordinates.
fn grid(m: usize) -> (SparseMatrix, Vec<[f64; 3]>) {
    let n = m * m;
    let mut t = TripletBuilder::new(n, n);
    for j in 0..m {
        for i in 0..m {
            let v = j * m + i;
            t.push(v, v, 1.0);
            for (di, dj) in [(1usize, 0usize), (0, 1)] {
                if i + di < m && j + dj < m {
                    let w = (j + dj) * m + i + di;
                    t.push(v, v, 1.0);
                    t.push(w, w, 1.0);
                    t.push(v, w, -1.0);
                    t.push(w, v, -1.0);
                }
            }
        }
    }
    let points = (0..n)
        .map(|v| [(v % m) as f64, (v / m) as f64, 0.0])
        .collect();
    (t.build().unwrap(), points)
}

#[test]
fn nested_dissection_is_a_permutation_and_beats_the_natural_order() {
    let (a, points) = grid(60);
    let n = a.nrows();
    let perm = nested_dissection_ordering(&a, &points).unwrap();
    let mut seen = vec![false; n];
    for &p in &perm {
        assert!(!seen[p], "{p} twice");
        seen[p] = true;
    }
    assert!(seen.iter().all(|&s| s));
    let nd = SymbolicCholesky::with_ordering(&a, &CholeskyOrdering::Custom(perm.clone())).unwrap();
    let natural = SymbolicCholesky::with_ordering(&a, &CholeskyOrdering::Identity).unwrap();
    // The natural order of a 60 x 60 grid is a band of width 60: about 60 n values.
    println!(
        "fill: nested dissection {}, natural {}",
        nd.factor_len(),
        natural.factor_len()
    );
    assert!(
        2 * nd.factor_len() < natural.factor_len(),
        "nested dissection fill {} vs natural {}",
        nd.factor_len(),
        natural.factor_len()
    );
    let chol = Cholesky::with_ordering(&a, &CholeskyOrdering::Custom(perm)).unwrap();
    let b: Vec<f64> = (0..n).map(|i| (i % 7) as f64 - 3.0).collect();
    let x = chol.solve(&b);
    let r = mul_vec(&a, &x);
    assert!(max_abs_diff(&r, &b) < 1e-9 * max_abs(&b));
    // Deterministic, and the errors.
    assert_eq!(
        nested_dissection_ordering(&a, &points).unwrap(),
        nested_dissection_ordering(&a, &points).unwrap()
    );
    assert!(matches!(
        nested_dissection_ordering(&a, &points[1..]),
        Err(LinalgError::Dimension(_))
    ));
    let mut bad = points.clone();
    bad[5][1] = f64::NAN;
    assert_eq!(
        nested_dissection_ordering(&a, &bad).unwrap_err(),
        LinalgError::NonFinite { row: 5, col: 5 }
    );
}
