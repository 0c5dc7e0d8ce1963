//! Sparse LU factorization with partial pivoting for non-symmetric systems.

use crate::cholesky::check_square;
use crate::{Complex64, LinalgError, SparseMatrix};
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Lu as FaerLu, SymbolicLu};
use faer::sparse::linalg::LuError;
use faer::{Conj, MatMut};

/// Sparse LU factorization `P A Q = L U` (faer's, COLAMD column ordering and partial row
/// pivoting) of a square non-symmetric matrix, for systems such as constrained Beltrami solves.
/// The symbolic part is kept: [`Lu::refactor`] redoes only the numeric work.
#[derive(Clone, Debug)]
pub struct Lu {
    symbolic: SymbolicLu<usize>,
    numeric: FaerLu<usize, f64>,
    n: usize,
}

impl Lu {
    /// Factors the square matrix `a`.
    ///
    /// Fails with [`LinalgError::Singular`] if `a` is structurally or numerically singular (a
    /// zero pivot, detected by a non-finite trial solve), [`LinalgError::NonFinite`] if an entry
    /// is NaN or infinite, and [`LinalgError::Dimension`] if `a` is not square.
    pub fn new(a: &SparseMatrix) -> Result<Self, LinalgError> {
        check_square(a)?;
        let symbolic = SymbolicLu::try_new(a.symbolic())
            .map_err(|e| LinalgError::Other(format!("symbolic LU failed: {e:?}")))?;
        let numeric = factor(&symbolic, a)?;
        Ok(Self {
            symbolic,
            numeric,
            n: a.nrows(),
        })
    }

    /// Numeric refactorization of `a`, which must have the same sparsity pattern as the matrix
    /// this factorization was built for (not checked beyond the shape: a different pattern gives a
    /// wrong factorization, so only pass matrices assembled the same way). Fails as [`Lu::new`];
    /// on failure `self` keeps its previous factorization.
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<(), LinalgError> {
        if a.nrows() != self.n || a.ncols() != self.n {
            return Err(LinalgError::PatternMismatch);
        }
        self.numeric = factor(&self.symbolic, a)?;
        Ok(())
    }

    /// Solves `A x = b`.
    ///
    /// Panics if `b.len() != self.dim()`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x, 1);
        x
    }

    /// Solves `A x = b` for a complex right-hand side.
    ///
    /// Panics if `b.len() != self.dim()`.
    pub fn solve_complex(&self, b: &[Complex64]) -> Vec<Complex64> {
        crate::ops::solve_complex_as_two_columns("Lu", self.n, b, |x| self.solve_in_place(x, 2))
    }

    /// Solves in place for `ncols` right-hand sides stored column-major in `x`.
    ///
    /// Panics if `x.len() != self.dim() * ncols`.
    pub fn solve_in_place(&self, x: &mut [f64], ncols: usize) {
        let n = self.n;
        assert_eq!(
            x.len(),
            n * ncols,
            "Lu::solve_in_place: {} values for {ncols} columns of dimension {n}",
            x.len()
        );
        if n == 0 || ncols == 0 {
            return;
        }
        self.numeric
            .solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(x, n, ncols));
    }

    /// Solves the transposed system `A^T x = b`.
    ///
    /// Panics if `b.len() != self.dim()`.
    pub fn solve_transpose(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        assert_eq!(
            b.len(),
            n,
            "Lu::solve_transpose: right-hand side of length {} for dimension {n}",
            b.len()
        );
        let mut x = b.to_vec();
        if n > 0 {
            self.numeric.solve_transpose_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x, n, 1),
            );
        }
        x
    }

    /// Dimension of the factored matrix.
    pub fn dim(&self) -> usize {
        self.n
    }
}

/// Numeric LU of `a` on `symbolic`, rejecting non-finite input and singular results.
fn factor(
    symbolic: &SymbolicLu<usize>,
    a: &SparseMatrix,
) -> Result<FaerLu<usize, f64>, LinalgError> {
    if let Some((row, col, _)) = crate::ops::triplets(a).find(|e| !e.2.is_finite()) {
        return Err(LinalgError::NonFinite { row, col });
    }
    let numeric = match FaerLu::try_new_with_symbolic(symbolic.clone(), a.as_ref()) {
        Ok(lu) => lu,
        Err(LuError::SymbolicSingular { .. }) => return Err(LinalgError::Singular),
        Err(LuError::Generic(e)) => return Err(LinalgError::Other(format!("LU failed: {e:?}"))),
    };
    // A zero pivot does not stop faer's numeric phase; it shows as a non-finite solution. The
    // trial right-hand side has no special structure, so it cannot miss a zero pivot by luck.
    let n = a.nrows();
    let mut trial: Vec<f64> = (0..n)
        .map(|i| 1.0 + (i as f64 * 0.618_033_988_749_895).fract())
        .collect();
    if n > 0 {
        numeric.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut trial, n, 1),
        );
    }
    if trial.iter().any(|v| !v.is_finite()) {
        return Err(LinalgError::Singular);
    }
    Ok(numeric)
}
