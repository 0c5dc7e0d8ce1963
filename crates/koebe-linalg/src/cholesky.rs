//! Sparse Cholesky factorization `A = L L^T` with a symbolic part that is kept and shared.

use crate::{Complex64, LinalgError, SparseMatrix};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::triangular_solve;
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};
use std::sync::Arc;

/// Fill-reducing ordering used by the symbolic Cholesky factorization.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum CholeskyOrdering {
    /// Approximate minimum degree (faer's AMD), the default.
    #[default]
    Amd,
    /// No reordering (the matrix's own order).
    Identity,
    /// A given permutation: `perm[k]` is the original index eliminated `k`-th.
    Custom(Vec<usize>),
}

/// The symbolic Cholesky factorization (fill-reducing ordering, elimination tree, pattern of `L`,
/// simplicial or supernodal layout as faer picks) of a symmetric sparsity pattern.
///
/// Cheap to clone (reference counted): build it once and share it between numeric factorizations
/// of matrices with the same pattern ([`Cholesky::with_symbolic`], [`Cholesky::refactor`]).
/// Only the lower triangle (with the diagonal) of the matrix is read; that part of the pattern
/// is what later matrices must match.
#[derive(Clone, Debug)]
pub struct SymbolicCholesky {
    inner: Arc<faer::sparse::linalg::cholesky::SymbolicCholesky<usize>>,
    pattern: Arc<LowerPattern>,
}

/// Lower-triangular sparsity pattern (column pointers and row indices) of the analysed matrix.
#[derive(Debug, PartialEq)]
struct LowerPattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl LowerPattern {
    fn of(a: SymbolicSparseColMatRef<'_, usize>) -> Self {
        let n = a.ncols();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        for j in 0..n {
            row_idx.extend(lower_rows(a, j));
            col_ptr.push(row_idx.len());
        }
        Self {
            n,
            col_ptr,
            row_idx,
        }
    }

    fn matches(&self, a: SymbolicSparseColMatRef<'_, usize>) -> bool {
        a.nrows() == self.n
            && a.ncols() == self.n
            && (0..self.n).all(|j| {
                let stored = &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]];
                lower_rows(a, j).eq(stored.iter().copied())
            })
    }
}

/// Row indices `>= j` stored in column `j`.
fn lower_rows(a: SymbolicSparseColMatRef<'_, usize>, j: usize) -> impl Iterator<Item = usize> + '_ {
    let range = a.col_range(j);
    a.row_idx()[range].iter().copied().filter(move |&r| r >= j)
}

impl SymbolicCholesky {
    /// Symbolic factorization of the square matrix `a` (real or complex: only its pattern is
    /// read) with the AMD ordering.
    ///
    /// Fails with [`LinalgError::Dimension`] if `a` is not square.
    pub fn new<T>(a: &SparseColMat<usize, T>) -> Result<Self, LinalgError> {
        Self::with_ordering(a, &CholeskyOrdering::Amd)
    }

    /// Symbolic factorization of the square matrix `a` (real or complex: only its pattern is
    /// read) with the given fill-reducing ordering.
    ///
    /// Fails with [`LinalgError::Dimension`] if `a` is not square or a custom permutation has the
    /// wrong length, and with [`LinalgError::InvalidPermutation`] if it is not a permutation.
    pub fn with_ordering<T>(
        a: &SparseColMat<usize, T>,
        ordering: &CholeskyOrdering,
    ) -> Result<Self, LinalgError> {
        let n = check_square(a)?;
        // faer's `SymmetricOrdering::Identity` analyses the matrix as if its upper triangle were
        // given, while we hand it the lower one; an explicit identity permutation takes the
        // permuting path, which handles either side.
        let identity: Vec<usize>;
        let (perm, inverse) = match ordering {
            CholeskyOrdering::Amd => (None, Vec::new()),
            CholeskyOrdering::Identity => {
                identity = (0..n).collect();
                (Some(identity.as_slice()), identity.clone())
            }
            CholeskyOrdering::Custom(perm) => {
                (Some(perm.as_slice()), inverse_permutation(perm, n)?)
            }
        };
        let ord = match perm {
            None => SymmetricOrdering::Amd,
            Some(perm) => SymmetricOrdering::Custom(PermRef::new_checked(perm, &inverse, n)),
        };
        let inner = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            ord,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| LinalgError::Other(format!("symbolic Cholesky failed: {e:?}")))?;
        Ok(Self {
            inner: Arc::new(inner),
            pattern: Arc::new(LowerPattern::of(a.symbolic())),
        })
    }

    /// Dimension of the analysed matrix.
    pub fn dim(&self) -> usize {
        self.pattern.n
    }

    /// Number of stored values of the factor `L` (its fill, a measure of the ordering's quality).
    pub fn factor_len(&self) -> usize {
        self.inner.len_val()
    }

    /// Whether faer chose its supernodal (blocked) layout rather than the simplicial one.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.inner.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Whether `self` and `other` are the same analysis (one computed once and shared), not merely
    /// equal ones.
    pub fn same_analysis(&self, other: &SymbolicCholesky) -> bool {
        Arc::ptr_eq(&self.inner, &other.inner)
    }

    /// Whether `a` has the (lower-triangular) sparsity pattern this factorization was built for.
    pub fn matches_pattern<T>(&self, a: &SparseColMat<usize, T>) -> bool {
        self.pattern.matches(a.symbolic())
    }
}

/// Sparse Cholesky factorization `A = L L^T` of a symmetric positive definite matrix that keeps its
/// symbolic factorization (ordering and elimination tree) for later numeric refactorizations of
/// matrices with the same sparsity pattern (Newton steps, Koebe iterations).
///
/// Only the lower triangle (with the diagonal) of the matrix is read: pass the full symmetric
/// matrix, its upper triangle is ignored.
#[derive(Clone, Debug)]
pub struct Cholesky {
    symbolic: SymbolicCholesky,
    values: Vec<f64>,
}

impl Cholesky {
    /// Symbolic and numeric factorization of the full symmetric matrix `a` (AMD ordering).
    ///
    /// Fails with [`LinalgError::NotPositiveDefinite`] if a pivot is not positive,
    /// [`LinalgError::NonFinite`] if an entry of the lower triangle is NaN or infinite, and
    /// [`LinalgError::Dimension`] if `a` is not square.
    pub fn new(a: &SparseMatrix) -> Result<Self, LinalgError> {
        Self::with_symbolic(&SymbolicCholesky::new(a)?, a)
    }

    /// Factorization of `a` with the given fill-reducing ordering; fails as [`Cholesky::new`] and
    /// [`SymbolicCholesky::with_ordering`].
    pub fn with_ordering(
        a: &SparseMatrix,
        ordering: &CholeskyOrdering,
    ) -> Result<Self, LinalgError> {
        Self::with_symbolic(&SymbolicCholesky::with_ordering(a, ordering)?, a)
    }

    /// Numeric factorization of `a` reusing a symbolic factorization built for its pattern.
    ///
    /// Fails with [`LinalgError::PatternMismatch`] if the lower triangle of `a` has a different
    /// pattern, otherwise as [`Cholesky::new`].
    pub fn with_symbolic(
        symbolic: &SymbolicCholesky,
        a: &SparseMatrix,
    ) -> Result<Self, LinalgError> {
        let values = factorize_numeric(symbolic, a)?;
        Ok(Self {
            symbolic: symbolic.clone(),
            values,
        })
    }

    /// Numeric refactorization of `a`, which must have the sparsity pattern of the matrix this
    /// factorization was built for; the symbolic factorization is reused.
    ///
    /// Fails with [`LinalgError::PatternMismatch`] if the pattern differs, otherwise as
    /// [`Cholesky::new`]; on failure `self` keeps its previous factorization.
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<(), LinalgError> {
        self.values = factorize_numeric(&self.symbolic, a)?;
        Ok(())
    }

    /// The symbolic factorization, to share with other numeric factorizations.
    pub fn symbolic(&self) -> &SymbolicCholesky {
        &self.symbolic
    }

    /// Solves `A x = b`.
    ///
    /// Panics if `b.len() != self.dim()`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x, 1);
        x
    }

    /// Solves `A x = b` for a complex right-hand side (real and imaginary parts at once).
    ///
    /// Panics if `b.len() != self.dim()`.
    pub fn solve_complex(&self, b: &[Complex64]) -> Vec<Complex64> {
        crate::ops::solve_complex_as_two_columns("Cholesky", self.dim(), b, |x| {
            self.solve_in_place(x, 2)
        })
    }

    /// Solves `A X = B` for several right-hand sides at once (one column each).
    ///
    /// Panics if a column's length is not `self.dim()`.
    pub fn solve_many(&self, columns: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let n = self.dim();
        let mut x = Vec::with_capacity(n * columns.len());
        for (k, c) in columns.iter().enumerate() {
            assert_eq!(
                c.len(),
                n,
                "Cholesky::solve_many: column {k} has length {} for dimension {n}",
                c.len()
            );
            x.extend_from_slice(c);
        }
        self.solve_in_place(&mut x, columns.len());
        x.chunks(n.max(1))
            .take(columns.len())
            .map(<[f64]>::to_vec)
            .collect()
    }

    /// Solves in place for `ncols` right-hand sides stored column-major in `x` (`dim * ncols`
    /// values).
    ///
    /// Panics if `x.len() != self.dim() * ncols`.
    pub fn solve_in_place(&self, x: &mut [f64], ncols: usize) {
        let n = self.dim();
        assert_eq!(
            x.len(),
            n * ncols,
            "Cholesky::solve_in_place: {} values for {ncols} columns of dimension {n}",
            x.len()
        );
        solve_in_place_generic(&self.symbolic, &self.values, x, ncols);
    }

    /// Dimension of the factored matrix.
    pub fn dim(&self) -> usize {
        self.symbolic.dim()
    }

    /// For a factorization whose elimination order ([`CholeskyOrdering::Custom`]) eliminates the
    /// unknowns `K = perm[..leading]` first: solves the principal block system `A_KK x_K = b_K` in
    /// place for `ncols` right-hand sides stored column-major in `x` (`dim * ncols` values, in the
    /// matrix's own indexing). The entries of `x` outside `K` are ignored on input and set to 0.
    ///
    /// The leading block of the factor of `A` is the factor of `A_KK`, so one factorization of `A`
    /// serves both systems (a Laplacian with the boundary eliminated last: Neumann problems on
    /// all of it, Dirichlet problems on its interior block).
    ///
    /// Panics if `x.len() != self.dim() * ncols` or `leading > self.dim()`.
    pub fn solve_leading_in_place(&self, x: &mut [f64], ncols: usize, leading: usize) {
        self.partial_solve(x, ncols, leading, Part::Leading);
    }

    /// For a factorization whose elimination order eliminates `K = perm[..leading]` first and
    /// `T = perm[leading..]` last: solves `S x_T = b_T` with the Schur complement
    /// `S = A_TT - A_TK A_KK^{-1} A_KT` (whose factor is the trailing block of `A`'s), in place,
    /// like [`Cholesky::solve_leading_in_place`]; the entries outside `T` are ignored on input and
    /// set to 0. For a Laplacian with its boundary last, `S` is the discrete Dirichlet-to-Neumann
    /// operator.
    ///
    /// Panics if `x.len() != self.dim() * ncols` or `leading > self.dim()`.
    pub fn solve_schur_complement_in_place(&self, x: &mut [f64], ncols: usize, leading: usize) {
        self.partial_solve(x, ncols, leading, Part::Trailing);
    }

    /// Checks the sizes (panicking like the public solves) and runs [`partial_solve_generic`].
    fn partial_solve(&self, x: &mut [f64], ncols: usize, leading: usize, part: Part) {
        let (len, n) = (x.len(), self.dim());
        assert_eq!(
            len,
            n * ncols,
            "Cholesky: {len} values for {ncols} columns of dimension {n}"
        );
        assert!(
            leading <= n,
            "Cholesky: leading block of {leading} unknowns in dimension {n}"
        );
        partial_solve_generic(&self.symbolic, &self.values, x, ncols, leading, part);
    }
}

/// Which block system [`partial_solve_generic`] solves.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// The leading principal block (the unknowns eliminated first).
    Leading,
    /// The Schur complement on the unknowns eliminated last.
    Trailing,
}

impl Part {
    /// Whether position `k` of the elimination order belongs to this part.
    fn keeps(self, k: usize, leading: usize) -> bool {
        (k < leading) == (self == Part::Leading)
    }
}

/// Which triangle of the factor [`factor_triangular_solve`] applies the inverse of.
#[derive(Clone, Copy)]
enum Triangle {
    /// `L` (forward substitution).
    Lower,
    /// `L^H` (backward substitution).
    Upper,
}

/// `rhs <- L^{-1} rhs` or `rhs <- L^{-H} rhs` (in the factor's permuted order) with the factor
/// `values` of `inner`, simplicial or supernodal, on the calling thread.
fn factor_triangular_solve<T: faer::traits::ComplexField>(
    inner: &faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
    values: &[T],
    rhs: MatMut<'_, T>,
    triangle: Triangle,
    stack: &mut MemStack,
) {
    let par = faer::Par::Seq;
    match (inner.raw(), triangle) {
        (SymbolicCholeskyRaw::Simplicial(s), Triangle::Lower) => {
            let l = SparseColMatRef::<usize, T>::new(s.factor(), values);
            triangular_solve::solve_lower_triangular_in_place(l, Conj::No, rhs, par);
        }
        (SymbolicCholeskyRaw::Simplicial(s), Triangle::Upper) => {
            let l = SparseColMatRef::<usize, T>::new(s.factor(), values);
            triangular_solve::solve_lower_triangular_transpose_in_place(l, Conj::Yes, rhs, par);
        }
        (SymbolicCholeskyRaw::Supernodal(s), Triangle::Lower) => {
            SupernodalLltRef::<usize, T>::new(s, values).l_solve_with_conj(
                Conj::No,
                rhs,
                par,
                stack,
            );
        }
        (SymbolicCholeskyRaw::Supernodal(s), Triangle::Upper) => {
            SupernodalLltRef::<usize, T>::new(s, values).l_transpose_solve_with_conj(
                Conj::Yes,
                rhs,
                par,
                stack,
            );
        }
    }
}

/// With `P A P^T = L L^H` and the first `leading` positions of `P` forming `K`: a forward solve
/// with `L`, the other part's entries set to zero, then a backward solve with `L^H`. For `K`:
/// `[[L11, 0], [L21, L22]]` forward gives `y_K = L11^{-1} b_K`, and with `y_T = 0` the backward
/// solve gives `x_T = 0`, `x_K = L11^{-H} y_K = A_KK^{-1} b_K`. For `T`, starting from `b_K = 0`:
/// `y_T = L22^{-1} b_T`, `x_T = L22^{-H} y_T = S^{-1} b_T` (`L22 L22^H = S`).
fn partial_solve_generic<T: faer::traits::ComplexField>(
    symbolic: &SymbolicCholesky,
    values: &[T],
    x: &mut [T],
    ncols: usize,
    leading: usize,
    part: Part,
) {
    let n = symbolic.dim();
    if n == 0 || ncols == 0 {
        return;
    }
    let inner = &symbolic.inner;
    let par = faer::Par::Seq;
    let identity: Vec<usize>;
    let (fwd, inv) = match inner.perm() {
        Some(p) => p.arrays(),
        None => {
            identity = (0..n).collect();
            (identity.as_slice(), identity.as_slice())
        }
    };
    let zero = T::zero_impl();
    let mut y: Vec<T> = Vec::with_capacity(n * ncols);
    for c in 0..ncols {
        let col = &x[c * n..(c + 1) * n];
        y.extend(fwd.iter().enumerate().map(|(k, &i)| {
            if part.keeps(k, leading) {
                col[i].clone()
            } else {
                zero.clone()
            }
        }));
    }
    let mut mem = MemBuffer::new(inner.solve_in_place_scratch::<T>(ncols, par));
    let stack = MemStack::new(&mut mem);
    let forward = MatMut::from_column_major_slice_mut(&mut y, n, ncols);
    factor_triangular_solve(inner, values, forward, Triangle::Lower, &mut *stack);
    for c in 0..ncols {
        let col = &mut y[c * n..(c + 1) * n];
        let dropped = match part {
            Part::Leading => &mut col[leading..],
            Part::Trailing => &mut col[..leading],
        };
        dropped.iter_mut().for_each(|v| *v = zero.clone());
    }
    let backward = MatMut::from_column_major_slice_mut(&mut y, n, ncols);
    factor_triangular_solve(inner, values, backward, Triangle::Upper, &mut *stack);
    for c in 0..ncols {
        let out = &mut x[c * n..(c + 1) * n];
        let col = &y[c * n..(c + 1) * n];
        for (i, &k) in inv.iter().enumerate() {
            out[i] = if part.keeps(k, leading) {
                col[k].clone()
            } else {
                zero.clone()
            };
        }
    }
    clear_upper_vector_state();
}

/// Solves `L L^H x = b` in place for `ncols` right-hand sides stored column-major in `x`
/// (`symbolic.dim() * ncols` values, checked by the caller) with the factor `values`.
pub(crate) fn solve_in_place_generic<T: faer::traits::ComplexField>(
    symbolic: &SymbolicCholesky,
    values: &[T],
    x: &mut [T],
    ncols: usize,
) {
    let n = symbolic.dim();
    if n == 0 || ncols == 0 {
        return;
    }
    // Triangular solves are memory-bound: splitting one across threads costs more in
    // synchronization than it gains (measured on a 500k-vertex Laplacian), so they run on the
    // calling thread; the factorization keeps faer's global parallelism.
    let par = faer::Par::Seq;
    let inner = &symbolic.inner;
    let mut mem = MemBuffer::new(inner.solve_in_place_scratch::<T>(ncols, par));
    LltRef::<usize, T>::new(inner, values).solve_in_place_with_conj(
        Conj::No,
        MatMut::from_column_major_slice_mut(x, n, ncols),
        par,
        MemStack::new(&mut mem),
    );
    clear_upper_vector_state();
}

/// Numeric LL^T of `a` on `symbolic`, checking pattern and finiteness first.
fn factorize_numeric(
    symbolic: &SymbolicCholesky,
    a: &SparseMatrix,
) -> Result<Vec<f64>, LinalgError> {
    factorize_numeric_generic(symbolic, a, |v: &f64| v.is_finite())
}

/// Numeric `L L^H` of the Hermitian (real symmetric or complex Hermitian) matrix `a`, lower
/// triangle read, on `symbolic`; `finite` tells whether an entry is finite.
pub(crate) fn factorize_numeric_generic<T: faer::traits::ComplexField + Copy>(
    symbolic: &SymbolicCholesky,
    a: &SparseColMat<usize, T>,
    finite: impl Fn(&T) -> bool,
) -> Result<Vec<T>, LinalgError> {
    check_square(a)?;
    if !symbolic.pattern.matches(a.symbolic()) {
        return Err(LinalgError::PatternMismatch);
    }
    for j in 0..a.ncols() {
        let range = a.symbolic().col_range(j);
        let rows = &a.symbolic().row_idx()[range.clone()];
        if let Some((&row, _)) = rows
            .iter()
            .zip(&a.val()[range])
            .find(|(&r, v)| r >= j && !finite(v))
        {
            return Err(LinalgError::NonFinite { row, col: j });
        }
    }
    let inner = &symbolic.inner;
    let mut values = Vec::new();
    values
        .try_reserve_exact(inner.len_val())
        .map_err(|_| LinalgError::Other("out of memory for the Cholesky factor".into()))?;
    values.resize(inner.len_val(), T::zero_impl());
    let par = numeric_parallelism(inner.len_val());
    let scratch = inner.factorize_numeric_llt_scratch::<T>(par, Default::default());
    let mut mem = MemBuffer::try_new(scratch)
        .map_err(|_| LinalgError::Other("out of memory for the Cholesky workspace".into()))?;
    let outcome = inner
        .factorize_numeric_llt::<T>(
            &mut values,
            a.as_ref(),
            Side::Lower,
            LltRegularization::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map(|_| ());
    clear_upper_vector_state();
    if matches!(par, faer::Par::Rayon(_)) {
        rayon::broadcast(|_| clear_upper_vector_state());
    }
    match outcome {
        Ok(()) => Ok(values),
        // The only numeric failure faer reports is a non-positive pivot.
        Err(_) => Err(LinalgError::NotPositiveDefinite),
    }
}

/// Parallelism of a numeric factorization with a factor of `factor_len` values: faer's global
/// setting.
fn numeric_parallelism(_factor_len: usize) -> faer::Par {
    faer::get_global_parallelism()
}

/// Clears the upper halves of the vector registers of the calling thread (`vzeroupper`).
///
/// faer's parallel factorization runs wide SIMD kernels on the rayon worker threads and can leave
/// them with the upper halves of the vector registers marked in use. Scalar floating-point code
/// compiled for the baseline x86-64 target (ours, and libm's `sinh`, `atan2`, ...) then runs on
/// those threads with a transition penalty on every instruction: measured on the per-face terms
/// of the hyperbolic Yamabe flow, 5 to 7 times slower than on a clean thread. Every parallel
/// numeric factorization is therefore followed by this on every worker, and every factorization
/// and triangular solve by this on the calling thread.
fn clear_upper_vector_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        #[target_feature(enable = "avx")]
        fn zero_upper() {
            std::arch::x86_64::_mm256_zeroupper();
        }
        // SAFETY: the CPU supports AVX (checked just above), the only requirement of the
        // target-feature function.
        unsafe { zero_upper() }
    }
}

/// `a.nrows()` if `a` is square, else a dimension error.
pub(crate) fn check_square<T>(a: &SparseColMat<usize, T>) -> Result<usize, LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::Dimension(format!(
            "expected a square matrix, got {} x {}",
            a.nrows(),
            a.ncols()
        )));
    }
    Ok(a.nrows())
}

/// Inverse of the permutation `perm` of `0..n`, or the error naming what is wrong with it.
pub(crate) fn inverse_permutation(perm: &[usize], n: usize) -> Result<Vec<usize>, LinalgError> {
    if perm.len() != n {
        return Err(LinalgError::Dimension(format!(
            "permutation of length {} for a {n} x {n} matrix",
            perm.len()
        )));
    }
    let mut inverse = vec![usize::MAX; n];
    for (k, &p) in perm.iter().enumerate() {
        if p >= n || inverse[p] != usize::MAX {
            return Err(LinalgError::InvalidPermutation {
                position: k,
                value: p,
            });
        }
        inverse[p] = k;
    }
    Ok(inverse)
}
