//! Sparse linear algebra for Koebe (layer 0), on `faer`. Knows nothing of meshes.
//!
//! API skeleton: signatures are fixed, bodies are being filled in.

use thiserror::Error;

/// Complex scalar used for complex right-hand sides (planar maps as complex numbers).
pub use faer::c64 as Complex64;

/// Compressed sparse column matrix of `f64` (faer's `SparseColMat<usize, f64>`).
pub type SparseMatrix = faer::sparse::SparseColMat<usize, f64>;

/// Errors of assembly, factorization and iteration.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum LinalgError {
    /// A triplet outside the matrix shape.
    #[error("entry ({row}, {col}) is outside a {nrows} x {ncols} matrix")]
    OutOfBounds {
        row: usize,
        col: usize,
        nrows: usize,
        ncols: usize,
    },
    /// Cholesky met a non-positive pivot: the matrix is not symmetric positive definite.
    #[error("matrix is not positive definite (Cholesky failed)")]
    NotPositiveDefinite,
    /// LU met a zero pivot.
    #[error("matrix is singular (LU failed)")]
    Singular,
    /// Shapes that do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// The numeric refactorization was given a matrix whose sparsity pattern differs from the symbolic one.
    #[error("sparsity pattern differs from the one the symbolic factorization was built for")]
    PatternMismatch,
    /// Anything else faer reports.
    #[error("{0}")]
    Other(String),
}

/// Builds a sparse matrix from (row, column, value) triplets; duplicates are summed.
#[derive(Clone, Debug)]
pub struct TripletBuilder {
    nrows: usize,
    ncols: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl TripletBuilder {
    /// An empty `nrows x ncols` builder.
    pub fn new(nrows: usize, ncols: usize) -> Self {
        Self {
            nrows,
            ncols,
            entries: Vec::new(),
        }
    }
    /// Adds `value` at `(row, col)`.
    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        self.entries.push((row, col, value));
    }
    /// The matrix, duplicates summed.
    pub fn build(self) -> Result<SparseMatrix, LinalgError> {
        let _ = (self.nrows, self.ncols);
        todo!()
    }
}

/// Sparse Cholesky factorization `A = L L^T` of a symmetric positive definite matrix that keeps its
/// symbolic factorization (ordering and elimination tree) for later numeric refactorizations of
/// matrices with the same sparsity pattern (Newton steps, Koebe iterations).
pub struct Cholesky {
    _private: (),
}

impl Cholesky {
    /// Symbolic and numeric factorization of the full symmetric matrix `a`.
    pub fn new(a: &SparseMatrix) -> Result<Self, LinalgError> {
        let _ = a;
        todo!()
    }
    /// Numeric refactorization of `a`, which must have the sparsity pattern of the matrix this
    /// factorization was built for; the symbolic factorization is reused.
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<(), LinalgError> {
        let _ = a;
        todo!()
    }
    /// Solves `A x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let _ = b;
        todo!()
    }
    /// Solves `A x = b` for a complex right-hand side (real and imaginary parts at once).
    pub fn solve_complex(&self, b: &[Complex64]) -> Vec<Complex64> {
        let _ = b;
        todo!()
    }
    /// Dimension of the factored matrix.
    pub fn dim(&self) -> usize {
        todo!()
    }
}

/// Restriction of `a` to the given rows and columns (in the given order), e.g. the interior block of
/// a Laplacian.
pub fn submatrix(a: &SparseMatrix, rows: &[usize], cols: &[usize]) -> SparseMatrix {
    let _ = (a, rows, cols);
    todo!()
}

/// Sparse matrix times vector, `a x`.
pub fn mul_vec(a: &SparseMatrix, x: &[f64]) -> Vec<f64> {
    let _ = (a, x);
    todo!()
}
