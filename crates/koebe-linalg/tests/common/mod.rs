//! Dense references and random matrices shared by the tests.
#![allow(dead_code, clippy::needless_range_loop)]

use koebe_linalg::{SparseMatrix, TripletBuilder};

pub use koebe_testdata::Rng;

pub type Dense = Vec<Vec<f64>>;

pub fn to_sparse(d: &Dense) -> SparseMatrix {
    let mut t = TripletBuilder::new(d.len(), d.first().map_or(0, Vec::len));
    for (i, row) in d.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 {
                t.push(i, j, v);
            }
        }
    }
    t.build().unwrap()
}

pub fn to_dense(a: &SparseMatrix) -> Dense {
    let mut d = vec![vec![0.0; a.ncols()]; a.nrows()];
    for (r, c, v) in koebe_linalg::triplets(a) {
        d[r][c] += v;
    }
    d
}

pub fn dense_mul(d: &Dense, x: &[f64]) -> Vec<f64> {
    d.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// Gaussian elimination with partial pivoting.
pub fn dense_solve(d: &Dense, b: &[f64]) -> Vec<f64> {
    let n = d.len();
    let mut m: Dense = d.clone();
    let mut x = b.to_vec();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap();
        m.swap(k, p);
        x.swap(k, p);
        for i in k + 1..n {
            let f = m[i][k] / m[k][k];
            if f != 0.0 {
                for j in k..n {
                    m[i][j] -= f * m[k][j];
                }
                x[i] -= f * x[k];
            }
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * x[j]).sum();
        x[k] = (x[k] - s) / m[k][k];
    }
    x
}

/// Random sparse n x n matrix with about `per_col` entries per column plus a diagonal.
pub fn random_sparse(rng: &mut Rng, n: usize, per_col: usize) -> Dense {
    let mut d = vec![vec![0.0; n]; n];
    for j in 0..n {
        d[j][j] = rng.next() - 0.5;
        for _ in 0..per_col {
            let i = ((rng.next() * n as f64) as usize).min(n - 1);
            d[i][j] = rng.next() - 0.5;
        }
    }
    d
}

/// Random sparse SPD matrix R^T R + 0.1 I.
pub fn random_spd(rng: &mut Rng, n: usize) -> Dense {
    let r = random_sparse(rng, n, 2);
    let mut a = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = (0..n).map(|k| r[k][i] * r[k][j]).sum();
        }
        a[i][i] += 0.1;
    }
    a
}

pub fn max_abs_diff(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len());
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// `max_i |x_i - y_i|` of two complex vectors of the same length.
pub fn max_complex_diff(x: &[koebe_linalg::Complex64], y: &[koebe_linalg::Complex64]) -> f64 {
    assert_eq!(x.len(), y.len());
    x.iter()
        .zip(y)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().map(|a| a.abs()).fold(0.0, f64::max)
}
