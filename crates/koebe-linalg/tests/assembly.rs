mod common;

use common::*;
use koebe_linalg::*;

#[test]
fn duplicates_are_summed_and_rows_sorted() {
    let mut t = TripletBuilder::new(3, 2);
    t.push(2, 0, 1.0);
    t.push(0, 0, 2.0);
    t.push(2, 0, 0.5);
    t.push(1, 1, -1.0);
    t.push(1, 1, 1.0); // sums to an explicit zero, kept in the pattern
    let a = t.build().unwrap();
    assert_eq!(a.nrows(), 3);
    assert_eq!(a.ncols(), 2);
    let entries: Vec<_> = triplets(&a).collect();
    assert_eq!(entries, vec![(0, 0, 2.0), (2, 0, 1.5), (1, 1, 0.0)]);
}

#[test]
fn out_of_bounds_triplet_is_named() {
    let mut t = TripletBuilder::new(2, 3);
    t.push(0, 0, 1.0);
    t.push(1, 3, 1.0);
    let err = t.build().unwrap_err();
    assert_eq!(
        err,
        LinalgError::OutOfBounds {
            row: 1,
            col: 3,
            nrows: 2,
            ncols: 3
        }
    );
    assert!(err.to_string().contains("(1, 3)"));
}

#[test]
fn parallel_assembly_equals_serial_bit_for_bit() {
    let mut rng = Rng(7);
    let n = 500;
    let items: Vec<[usize; 3]> = (0..3000)
        .map(|_| [0, 1, 2].map(|_| ((rng.next() * n as f64) as usize).min(n - 1)))
        .collect();
    let vals: Vec<f64> = (0..items.len() * 9).map(|_| rng.next()).collect();
    let local = |f: usize| {
        let mut out = [(0, 0, 0.0); 9];
        for a in 0..3 {
            for b in 0..3 {
                out[3 * a + b] = (items[f][a], items[f][b], vals[9 * f + 3 * a + b]);
            }
        }
        out
    };
    let par = assemble_par(n, n, items.len(), local).unwrap();
    let mut t = TripletBuilder::new(n, n);
    for f in 0..items.len() {
        t.extend(local(f));
    }
    let ser = t.build().unwrap();
    assert_eq!(par.symbolic().col_ptr(), ser.symbolic().col_ptr());
    assert_eq!(par.symbolic().row_idx(), ser.symbolic().row_idx());
    assert_eq!(par.val(), ser.val());
    // And against a dense accumulation.
    let mut d = vec![vec![0.0; n]; n];
    for f in 0..items.len() {
        for (r, c, v) in local(f) {
            d[r][c] += v;
        }
    }
    let x = rng.vec(n);
    assert!(max_abs_diff(&mul_vec(&par, &x), &dense_mul(&d, &x)) < 1e-12);
}

#[test]
fn submatrix_mul_transpose_and_sums_match_dense() {
    let mut rng = Rng(11);
    let d = random_sparse(&mut rng, 30, 3);
    let a = to_sparse(&d);
    let rows = [5, 0, 29, 5, 13];
    let cols = [2, 7, 7, 28];
    let s = submatrix(&a, &rows, &cols);
    let sd = to_dense(&s);
    for (p, &r) in rows.iter().enumerate() {
        for (q, &c) in cols.iter().enumerate() {
            assert_eq!(sd[p][q], d[r][c]);
        }
    }
    assert!(matches!(
        try_submatrix(&a, &[30], &[0]),
        Err(LinalgError::OutOfBounds { row: 30, .. })
    ));

    let x = rng.vec(30);
    assert!(max_abs_diff(&mul_vec(&a, &x), &dense_mul(&d, &x)) < 1e-14);
    let t = transpose(&a);
    let td = to_dense(&t);
    for i in 0..30 {
        for j in 0..30 {
            assert_eq!(td[i][j], d[j][i]);
        }
    }
    assert!(max_abs_diff(&mul_transpose_vec(&a, &x), &mul_vec(&t, &x)) < 1e-14);

    let e = random_sparse(&mut rng, 30, 3);
    let sum = to_dense(&add_scaled(&a, -2.5, &to_sparse(&e)).unwrap());
    for i in 0..30 {
        for j in 0..30 {
            assert!((sum[i][j] - (d[i][j] - 2.5 * e[i][j])).abs() < 1e-15);
        }
    }
    assert!(matches!(
        add_scaled(&a, 1.0, &identity(29)),
        Err(LinalgError::Dimension(_))
    ));
    let sym = add_scaled(&a, 1.0, &t).unwrap();
    assert_eq!(symmetry_error(&sym), 0.0);
    assert!(symmetry_error(&a) > 0.0);
    let z: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, -2.0 * v)).collect();
    let az = mul_vec_complex(&a, &z);
    let ax = mul_vec(&a, &x);
    for i in 0..30 {
        assert!((az[i].re - ax[i]).abs() < 1e-15 && (az[i].im + 2.0 * ax[i]).abs() < 1e-14);
    }
    assert_eq!(
        diagonal_of(&diagonal(&[1.0, 2.0, 3.0])),
        vec![1.0, 2.0, 3.0]
    );
}

#[test]
fn column_assembly_equals_triplet_assembly() {
    // About 9 entries per column (merged by search) and about 43 (merged by sorting), with
    // repeated rows: the sums must be the same to the bit, taken in the same order.
    for count in [600, 3000] {
        column_assembly_matches(count);
    }
}

fn column_assembly_matches(count: usize) {
    let mut rng = Rng(13);
    let (m, n) = (40, 70);
    let entries: Vec<(usize, usize, f64)> = (0..count)
        .map(|_| {
            (
                ((rng.next() * m as f64) as usize).min(m - 1),
                ((rng.next() * n as f64) as usize).min(n - 1),
                rng.next(),
            )
        })
        .collect();
    let mut t = TripletBuilder::new(m, n);
    t.extend(entries.iter().copied());
    let reference = t.build().unwrap();
    let by_columns = assemble_columns(m, n, |j, out| {
        out.extend(entries.iter().filter(|e| e.1 == j).map(|e| (e.0, e.2)));
    })
    .unwrap();
    assert_eq!(
        by_columns.symbolic().col_ptr(),
        reference.symbolic().col_ptr()
    );
    assert_eq!(
        by_columns.symbolic().row_idx(),
        reference.symbolic().row_idx()
    );
    assert_eq!(by_columns.val(), reference.val());
    let err = assemble_columns(3, 4, |j, out| {
        if j == 2 {
            out.push((3, 1.0));
        }
    })
    .unwrap_err();
    assert_eq!(
        err,
        LinalgError::OutOfBounds {
            row: 3,
            col: 2,
            nrows: 3,
            ncols: 4
        }
    );
}
