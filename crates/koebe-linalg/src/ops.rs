//! Products, restrictions, transposes and sums of sparse matrices.

use crate::assembly::compress;
use crate::{Complex64, LinalgError, SparseMatrix};

/// Restriction of `a` to the given rows and columns (in the given order), e.g. the interior block of
/// a Laplacian. The result is `rows.len() x cols.len()`; an index listed twice gives two copies of
/// that row or column.
///
/// Panics if an index is out of range (use [`try_submatrix`] for a `Result`).
pub fn submatrix(a: &SparseMatrix, rows: &[usize], cols: &[usize]) -> SparseMatrix {
    match try_submatrix(a, rows, cols) {
        Ok(m) => m,
        Err(e) => panic!("submatrix: {e}"),
    }
}

/// [`submatrix`] that reports an out-of-range row or column index as
/// [`LinalgError::OutOfBounds`] (the entry named is `(row, 0)` or `(0, col)` of `a`).
pub fn try_submatrix(
    a: &SparseMatrix,
    rows: &[usize],
    cols: &[usize],
) -> Result<SparseMatrix, LinalgError> {
    let (m, n) = (a.nrows(), a.ncols());
    let out_of_bounds = |row, col| LinalgError::OutOfBounds {
        row,
        col,
        nrows: m,
        ncols: n,
    };
    if let Some(&r) = rows.iter().find(|&&r| r >= m) {
        return Err(out_of_bounds(r, 0));
    }
    if let Some(&c) = cols.iter().find(|&&c| c >= n) {
        return Err(out_of_bounds(0, c));
    }
    // For each original row, the new positions it goes to (a linked list, as rows may repeat).
    let mut first = vec![usize::MAX; m];
    let mut next = vec![usize::MAX; rows.len()];
    for (p, &r) in rows.iter().enumerate().rev() {
        next[p] = first[r];
        first[r] = p;
    }
    crate::assembly::assemble_columns(rows.len(), cols.len(), |k, out| {
        let (ri, vi) = column(a, cols[k]);
        for (&r, &v) in ri.iter().zip(vi) {
            let mut p = first[r];
            while p != usize::MAX {
                out.push((p, v));
                p = next[p];
            }
        }
    })
}

/// Sparse matrix times vector, `a x`.
///
/// Panics if `x.len() != a.ncols()`.
pub fn mul_vec(a: &SparseMatrix, x: &[f64]) -> Vec<f64> {
    assert_eq!(
        x.len(),
        a.ncols(),
        "mul_vec: vector of length {} for a matrix with {} columns",
        x.len(),
        a.ncols()
    );
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        let (ri, vi) = column(a, j);
        for (&r, &v) in ri.iter().zip(vi) {
            y[r] += v * xj;
        }
    }
    y
}

/// Sparse real matrix times complex vector, `a z`.
///
/// Panics if `z.len() != a.ncols()`.
pub fn mul_vec_complex(a: &SparseMatrix, z: &[Complex64]) -> Vec<Complex64> {
    assert_eq!(
        z.len(),
        a.ncols(),
        "mul_vec_complex: vector of length {} for a matrix with {} columns",
        z.len(),
        a.ncols()
    );
    let mut y = vec![Complex64::new(0.0, 0.0); a.nrows()];
    for (j, &zj) in z.iter().enumerate() {
        let (ri, vi) = column(a, j);
        for (&r, &v) in ri.iter().zip(vi) {
            y[r] += zj * v;
        }
    }
    y
}

/// Transpose times vector, `a^T x`.
///
/// Panics if `x.len() != a.nrows()`.
pub fn mul_transpose_vec(a: &SparseMatrix, x: &[f64]) -> Vec<f64> {
    assert_eq!(
        x.len(),
        a.nrows(),
        "mul_transpose_vec: vector of length {} for a matrix with {} rows",
        x.len(),
        a.nrows()
    );
    (0..a.ncols())
        .map(|j| {
            let (ri, vi) = column(a, j);
            ri.iter().zip(vi).map(|(&r, &v)| v * x[r]).sum()
        })
        .collect()
}

/// The quadratic form `x^T a x`.
///
/// Panics if `a` is not square of size `x.len()`.
pub fn quadratic_form(a: &SparseMatrix, x: &[f64]) -> f64 {
    assert_eq!(a.nrows(), x.len(), "quadratic_form: shape mismatch");
    mul_transpose_vec(a, x)
        .iter()
        .zip(x)
        .map(|(p, q)| p * q)
        .sum()
}

/// The transpose `a^T`, row indices sorted.
pub fn transpose(a: &SparseMatrix) -> SparseMatrix {
    let triplets: Vec<_> = triplets(a).map(|(r, c, v)| (c, r, v)).collect();
    match compress(a.ncols(), a.nrows(), &triplets) {
        Ok(t) => t,
        Err(e) => unreachable!("entries of a matrix lie inside its transpose's shape: {e}"),
    }
}

/// The scaled sum `a + s b` of two matrices of the same shape, their patterns may differ (the
/// result has the union pattern, e.g. `L - s B` with `B` a boundary mass matrix).
///
/// Fails with [`LinalgError::Dimension`] if the shapes differ.
pub fn add_scaled(a: &SparseMatrix, s: f64, b: &SparseMatrix) -> Result<SparseMatrix, LinalgError> {
    if a.nrows() != b.nrows() || a.ncols() != b.ncols() {
        return Err(LinalgError::Dimension(format!(
            "cannot add a {} x {} and a {} x {} matrix",
            a.nrows(),
            a.ncols(),
            b.nrows(),
            b.ncols()
        )));
    }
    let triplets: Vec<_> = triplets(a)
        .chain(triplets(b).map(|(r, c, v)| (r, c, s * v)))
        .collect();
    compress(a.nrows(), a.ncols(), &triplets)
}

/// `s a`, same pattern.
pub fn scaled(a: &SparseMatrix, s: f64) -> SparseMatrix {
    let mut out = a.clone();
    for v in out.val_mut() {
        *v *= s;
    }
    out
}

/// The `n x n` identity.
pub fn identity(n: usize) -> SparseMatrix {
    diagonal(&vec![1.0; n])
}

/// The square diagonal matrix with diagonal `d`.
pub fn diagonal(d: &[f64]) -> SparseMatrix {
    let triplets: Vec<_> = d.iter().enumerate().map(|(i, &v)| (i, i, v)).collect();
    match compress(d.len(), d.len(), &triplets) {
        Ok(m) => m,
        Err(e) => unreachable!("diagonal entries lie inside the shape: {e}"),
    }
}

/// The diagonal of `a` (length `min(nrows, ncols)`; entries not stored are 0).
pub fn diagonal_of(a: &SparseMatrix) -> Vec<f64> {
    (0..a.nrows().min(a.ncols()))
        .map(|j| {
            let (ri, vi) = column(a, j);
            ri.iter()
                .zip(vi)
                .filter(|(&r, _)| r == j)
                .map(|(_, &v)| v)
                .sum()
        })
        .collect()
}

/// Largest `|a_ij - a_ji|` over all stored entries (0 for an exactly symmetric matrix);
/// infinite if `a` is not square.
pub fn symmetry_error(a: &SparseMatrix) -> f64 {
    if a.nrows() != a.ncols() {
        return f64::INFINITY;
    }
    match add_scaled(a, -1.0, &transpose(a)) {
        Ok(d) => d.val().iter().fold(0.0, |m: f64, v| m.max(v.abs())),
        Err(_) => f64::INFINITY,
    }
}

/// Iterator over the stored `(row, col, value)` entries of `a`, column by column.
pub fn triplets(a: &SparseMatrix) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
    (0..a.ncols()).flat_map(move |j| {
        let (ri, vi) = column(a, j);
        ri.iter().zip(vi).map(move |(&r, &v)| (r, j, v))
    })
}

/// Row indices and values stored in column `j`.
pub(crate) fn column(a: &SparseMatrix, j: usize) -> (&[usize], &[f64]) {
    let range = a.symbolic().col_range(j);
    (&a.symbolic().row_idx()[range.clone()], &a.val()[range])
}

/// Solves `A x = b` for a complex `b` with a real solver of `A` (`solve` works in place on two
/// right-hand sides stored column-major: the real parts, then the imaginary parts).
///
/// Panics, naming `solver`, if `b.len() != n`.
pub(crate) fn solve_complex_as_two_columns(
    solver: &str,
    n: usize,
    b: &[Complex64],
    solve: impl FnOnce(&mut [f64]),
) -> Vec<Complex64> {
    assert_eq!(
        b.len(),
        n,
        "{solver}::solve_complex: right-hand side of length {} for dimension {n}",
        b.len()
    );
    let mut x: Vec<f64> = b
        .iter()
        .map(|z| z.re)
        .chain(b.iter().map(|z| z.im))
        .collect();
    solve(&mut x);
    (0..n).map(|i| Complex64::new(x[i], x[n + i])).collect()
}
