//! Sparse linear algebra for Koebe (layer 0), on `faer`. Knows nothing of meshes.
//!
//! - Assembly: [`TripletBuilder`] (duplicates summed in push order), [`assemble_par`] (local
//!   blocks computed in parallel, one build) and [`assemble_columns`] (columns enumerated in
//!   parallel); all thread-count independent.
//! - Operations: [`mul_vec`], [`submatrix`], [`transpose`], [`add_scaled`] (`A + s B` with any
//!   two patterns) and small helpers.
//! - Symmetric positive definite solves: [`Cholesky`] keeps its [`SymbolicCholesky`] (ordering
//!   and elimination tree), so [`Cholesky::refactor`] redoes only the numeric work (DESIGN
//!   section 3: factor once, solve many). With an elimination order that puts a set of unknowns
//!   last, one factor also solves the leading principal block
//!   ([`Cholesky::solve_leading_in_place`]) and the Schur complement on that set
//!   ([`Cholesky::solve_schur_complement_in_place`]).
//! - Complex Hermitian positive definite solves: [`HermitianCholesky`] (`A = L L^H`, on the same
//!   [`SymbolicCholesky`]), the `n x n` form of real `2n x 2n` systems `[[S, -K], [K, S]]`.
//! - Orderings: [`nested_dissection_ordering`] from coordinates of the unknowns (mesh vertices),
//!   for [`CholeskyOrdering::Custom`].
//! - Quadratic minimization with fixed values: [`FixedValueQuadratic`] (libigl's
//!   `min_quad_with_fixed`), the free block factored once and refactored numerically when the
//!   matrix's values change (Beltrami and Newton iterations); real and complex right-hand sides.
//! - Non-symmetric solves: [`Lu`].
//! - Eigenpairs: [`smallest_generalized_eigenpairs`] for `A x = lambda B x` by shifted inverse
//!   iteration with one factorization (spectral conformal parameterization).

mod assembly;
mod cholesky;
mod cholesky_complex;
mod eigen;
mod fixed_quadratic;
mod lu;
mod ops;
mod ordering;

use thiserror::Error;

pub use assembly::{assemble_columns, assemble_par, TripletBuilder};
pub use cholesky::{Cholesky, CholeskyOrdering, SymbolicCholesky};
pub use cholesky_complex::{
    complex_from_parts, complex_mul_vec, ComplexSparseMatrix, HermitianCholesky,
};
pub use eigen::{
    smallest_eigenpairs, smallest_generalized_eigenpairs, EigenOptions, EigenResult, SplitMix,
};
pub use fixed_quadratic::FixedValueQuadratic;
pub use lu::Lu;
pub use ops::{
    add_scaled, diagonal, diagonal_of, identity, mul_transpose_vec, mul_vec, mul_vec_complex,
    quadratic_form, scaled, submatrix, symmetry_error, transpose, triplets, try_submatrix,
};
pub use ordering::{minimum_degree_ordering, nested_dissection_ordering, restrict_ordering};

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
    /// A diagonal entry of a matrix handed to the Hermitian factorization is not real.
    #[error("diagonal entry ({index}, {index}) is not real: the matrix is not Hermitian")]
    NotHermitian { index: usize },
    /// A matrix entry handed to a factorization is NaN or infinite.
    #[error("entry ({row}, {col}) is not finite")]
    NonFinite { row: usize, col: usize },
    /// A custom ordering that is not a permutation of `0..n`.
    #[error("ordering is not a permutation: position {position} holds {value}, out of range or repeated")]
    InvalidPermutation { position: usize, value: usize },
    /// A deflation vector of the eigensolver has zero `B`-norm once the earlier ones are removed.
    #[error("deflation vector {index} has zero B-norm after removing the earlier ones")]
    DegenerateDeflation { index: usize },
    /// Anything else faer reports.
    #[error("{0}")]
    Other(String),
}
