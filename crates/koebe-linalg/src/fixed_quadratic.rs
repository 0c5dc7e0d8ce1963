//! Quadratic minimization with some unknowns held at given values (libigl's
//! `min_quad_with_fixed`): the minimizer of `1/2 x^T A x + b^T x` subject to `x_k = g` on a set
//! `K` of known indices, for a symmetric `A` whose free block `A_FF` is positive definite.
//!
//! Setting the gradient on the free set `F` to zero gives `A_FF x_F = -b_F - A_FK g` (A symmetric,
//! so `A_FK = A_KF^T`). [`FixedValueQuadratic`] splits `A` once into `A_FF` and `A_FK`, keeps the
//! scatter from `A`'s stored entries into both blocks and the symbolic factorization of `A_FF`;
//! [`FixedValueQuadratic::refactor`] takes a matrix with the same pattern and new values (the next
//! iteration of a Beltrami or Newton loop), scatters them and redoes only the numeric Cholesky.

use crate::{Cholesky, CholeskyOrdering, Complex64, LinalgError, SparseMatrix};
use faer::sparse::SymbolicSparseColMat;

/// Marks an entry of `A` that goes to neither block (a known-known entry).
const NOWHERE: usize = usize::MAX;

/// The fixed-value quadratic problem `min 1/2 x^T A x + b^T x` subject to `x_K = g`, with the
/// factorization of the free block kept for many right-hand sides, many known values and
/// numeric refactorizations (see the module documentation).
#[derive(Clone, Debug)]
pub struct FixedValueQuadratic {
    /// Number of unknowns, `A` is `n x n`.
    n: usize,
    /// The known indices, in the order their values are given.
    known: Vec<usize>,
    /// The free indices, ascending.
    free: Vec<usize>,
    /// Pattern of `A` (column pointers, row indices per column) the scatter maps were built for.
    pattern: (Vec<usize>, Vec<usize>),
    /// For each stored entry of `A` (in column order), its position among the values of `A_FF`
    /// or [`NOWHERE`].
    to_free: Vec<usize>,
    /// For each stored entry of `A`, its position among the values of `A_FK` or [`NOWHERE`].
    to_known: Vec<usize>,
    /// `A_FF`, rows and columns in the order of `free`.
    a_ff: SparseMatrix,
    /// `A_FK`, rows in the order of `free`, columns in the order of `known`.
    a_fk: SparseMatrix,
    /// Cholesky factorization of `A_FF`.
    cholesky: Cholesky,
    /// Numeric factorizations computed so far (the symbolic one is computed once).
    factorizations: usize,
}

impl FixedValueQuadratic {
    /// Splits the symmetric `n x n` matrix `a` (both triangles stored) by the known indices
    /// `known` (any order, no repeats) and factors the free block with the AMD ordering.
    ///
    /// Fails with [`LinalgError::Dimension`] if `a` is not square, with
    /// [`LinalgError::OutOfBounds`] for a known index `>= n`, with
    /// [`LinalgError::InvalidPermutation`] naming a repeated known index (`position` in `known`,
    /// `value` the index), and with [`LinalgError::NotPositiveDefinite`] or
    /// [`LinalgError::NonFinite`] if `A_FF` cannot be factored.
    pub fn new(a: &SparseMatrix, known: &[usize]) -> Result<Self, LinalgError> {
        Self::with_ordering(a, known, &CholeskyOrdering::Amd)
    }

    /// [`FixedValueQuadratic::new`] with a fill-reducing ordering of the free block (a
    /// [`CholeskyOrdering::Custom`] permutation is of `0..free.len()`, in the order of
    /// [`FixedValueQuadratic::free`]).
    pub fn with_ordering(
        a: &SparseMatrix,
        known: &[usize],
        ordering: &CholeskyOrdering,
    ) -> Result<Self, LinalgError> {
        let n = crate::cholesky::check_square(a)?;
        // slot[i]: position of i in `free` (< free count) or, offset by n, in `known`.
        let mut slot = vec![usize::MAX; n];
        for (p, &k) in known.iter().enumerate() {
            if k >= n {
                return Err(LinalgError::OutOfBounds {
                    row: k,
                    col: k,
                    nrows: n,
                    ncols: n,
                });
            }
            if slot[k] != usize::MAX {
                return Err(LinalgError::InvalidPermutation {
                    position: p,
                    value: k,
                });
            }
            slot[k] = n + p;
        }
        let mut free = Vec::with_capacity(n - known.len());
        for (i, s) in slot.iter_mut().enumerate() {
            if *s == usize::MAX {
                *s = free.len();
                free.push(i);
            }
        }
        let (pattern, to_free, to_known, a_ff, a_fk) = split(a, &slot, free.len(), known.len());
        let cholesky = Cholesky::with_ordering(&a_ff, ordering)?;
        Ok(Self {
            n,
            known: known.to_vec(),
            free,
            pattern,
            to_free,
            to_known,
            a_ff,
            a_fk,
            cholesky,
            factorizations: 1,
        })
    }

    /// Numeric refactorization for a new matrix `a` with the same sparsity pattern (same stored
    /// entries) as the one this problem was built for: its values are scattered into the blocks
    /// and `A_FF` is refactored on the kept symbolic factorization.
    ///
    /// Fails with [`LinalgError::PatternMismatch`] if the pattern differs, and as
    /// [`FixedValueQuadratic::new`]; on failure `self` keeps its previous factorization.
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<(), LinalgError> {
        let (col_ptr, row_idx) = &self.pattern;
        let same = a.nrows() == self.n
            && a.ncols() == self.n
            && (0..self.n).all(|j| {
                let range = a.symbolic().col_range(j);
                a.symbolic().row_idx()[range] == row_idx[col_ptr[j]..col_ptr[j + 1]]
            });
        if !same {
            return Err(LinalgError::PatternMismatch);
        }
        let mut ff = vec![0.0; self.a_ff.val().len()];
        let mut fk = vec![0.0; self.a_fk.val().len()];
        let mut e = 0;
        for j in 0..self.n {
            for &v in &a.val()[a.symbolic().col_range(j)] {
                if self.to_free[e] != NOWHERE {
                    ff[self.to_free[e]] += v;
                } else if self.to_known[e] != NOWHERE {
                    fk[self.to_known[e]] += v;
                }
                e += 1;
            }
        }
        let mut a_ff = self.a_ff.clone();
        a_ff.val_mut().copy_from_slice(&ff);
        self.cholesky.refactor(&a_ff)?;
        self.a_ff = a_ff;
        self.a_fk.val_mut().copy_from_slice(&fk);
        self.factorizations += 1;
        Ok(())
    }

    /// The minimizer `x` (length `n`) of `1/2 x^T A x + b^T x` with `x[known[p]] = values[p]`.
    /// `b` is the linear term (length `n`; its known entries do not matter), `values` the known
    /// values in the order of `known`.
    ///
    /// Fails with [`LinalgError::Dimension`] if a length is wrong.
    pub fn solve(&self, b: &[f64], values: &[f64]) -> Result<Vec<f64>, LinalgError> {
        self.check_lengths(b.len(), values.len())?;
        let mut rhs: Vec<f64> = self.free.iter().map(|&i| -b[i]).collect();
        self.subtract_known(&mut rhs, values);
        self.cholesky.solve_in_place(&mut rhs, 1);
        Ok(self.scatter(&rhs, values))
    }

    /// [`FixedValueQuadratic::solve`] for complex `b` and `values`: minimizes
    /// `1/2 x^H A x + Re(b^H x)` for the real `A`, i.e. the real problem on the real and the
    /// imaginary parts at once (two right-hand sides of one factorization; a planar map as
    /// complex coordinates).
    ///
    /// Fails with [`LinalgError::Dimension`] if a length is wrong.
    pub fn solve_complex(
        &self,
        b: &[Complex64],
        values: &[Complex64],
    ) -> Result<Vec<Complex64>, LinalgError> {
        self.check_lengths(b.len(), values.len())?;
        let mut rhs: Vec<Complex64> = self.free.iter().map(|&i| -b[i]).collect();
        self.subtract_known(&mut rhs, values);
        let rhs = self.cholesky.solve_complex(&rhs);
        Ok(self.scatter(&rhs, values))
    }

    /// The known indices, in the order their values are given.
    pub fn known(&self) -> &[usize] {
        &self.known
    }

    /// The free indices, ascending (the order of the free block's rows and columns).
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// Number of unknowns `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Numeric factorizations of the free block computed so far (1 after construction, one more
    /// per [`FixedValueQuadratic::refactor`]); the symbolic factorization is computed once.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// The Cholesky factorization of the free block `A_FF` (its symbolic part is shared by every
    /// refactorization).
    pub fn cholesky(&self) -> &Cholesky {
        &self.cholesky
    }

    fn check_lengths(&self, b: usize, values: usize) -> Result<(), LinalgError> {
        if b != self.n || values != self.known.len() {
            return Err(LinalgError::Dimension(format!(
                "fixed-value quadratic with {} unknowns and {} known values was given a linear \
                 term of length {b} and {values} values",
                self.n,
                self.known.len()
            )));
        }
        Ok(())
    }

    /// `rhs -= A_FK values`.
    fn subtract_known<T>(&self, rhs: &mut [T], values: &[T])
    where
        T: Copy + std::ops::SubAssign + std::ops::Mul<f64, Output = T>,
    {
        let s = self.a_fk.symbolic();
        for (p, &g) in values.iter().enumerate() {
            let range = s.col_range(p);
            for (&r, &v) in s.row_idx()[range.clone()]
                .iter()
                .zip(&self.a_fk.val()[range])
            {
                rhs[r] -= g * v;
            }
        }
    }

    /// The full vector from the free solution and the known values.
    fn scatter<T: Copy + Default>(&self, x_free: &[T], values: &[T]) -> Vec<T> {
        let mut x = vec![T::default(); self.n];
        for (&i, &v) in self.free.iter().zip(x_free) {
            x[i] = v;
        }
        for (&i, &v) in self.known.iter().zip(values) {
            x[i] = v;
        }
        x
    }
}

/// The pattern of `a`, the scatter maps of its stored entries into `A_FF` and `A_FK`, and both
/// blocks. `slot[i] < free_count` is `i`'s position among the free indices, `slot[i] - n` its
/// position among the known ones.
#[allow(clippy::type_complexity)]
fn split(
    a: &SparseMatrix,
    slot: &[usize],
    free_count: usize,
    known_count: usize,
) -> (
    (Vec<usize>, Vec<usize>),
    Vec<usize>,
    Vec<usize>,
    SparseMatrix,
    SparseMatrix,
) {
    let n = slot.len();
    let s = a.symbolic();
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0);
    let mut row_idx = Vec::new();
    // Entries of each block per block column: (block row, entry index in A's column order).
    let mut ff_cols: Vec<Vec<(usize, usize)>> = vec![Vec::new(); free_count];
    let mut fk_cols: Vec<Vec<(usize, usize)>> = vec![Vec::new(); known_count];
    let mut ordered = Vec::with_capacity(a.val().len());
    let mut e = 0;
    for j in 0..n {
        let range = s.col_range(j);
        for (&r, &v) in s.row_idx()[range.clone()].iter().zip(&a.val()[range]) {
            row_idx.push(r);
            ordered.push(v);
            if slot[r] < free_count {
                if slot[j] < free_count {
                    ff_cols[slot[j]].push((slot[r], e));
                } else {
                    fk_cols[slot[j] - n].push((slot[r], e));
                }
            }
            e += 1;
        }
        col_ptr.push(row_idx.len());
    }
    let (to_free, a_ff) = gather(&ordered, free_count, ff_cols);
    let (to_known, a_fk) = gather(&ordered, free_count, fk_cols);
    ((col_ptr, row_idx), to_free, to_known, a_ff, a_fk)
}

/// The `nrows x columns.len()` block whose column `c` holds the entries `columns[c]` (block row,
/// index into `values`, the stored entries of `A` in column order), rows sorted and repeated rows
/// summed, and for each entry of `values` its position in the block's values (or [`NOWHERE`]).
fn gather(
    values: &[f64],
    nrows: usize,
    columns: Vec<Vec<(usize, usize)>>,
) -> (Vec<usize>, SparseMatrix) {
    let mut dest = vec![NOWHERE; values.len()];
    let mut col_ptr = Vec::with_capacity(columns.len() + 1);
    col_ptr.push(0);
    let mut rows = Vec::new();
    let mut block = Vec::new();
    for mut column in columns {
        column.sort_by_key(|&(r, _)| r);
        for (r, e) in column {
            if rows.len() == *col_ptr.last().unwrap_or(&0) || rows.last() != Some(&r) {
                rows.push(r);
                block.push(0.0);
            }
            dest[e] = block.len() - 1;
        }
        col_ptr.push(rows.len());
    }
    let ncols = col_ptr.len() - 1;
    for (e, &d) in dest.iter().enumerate() {
        if d != NOWHERE {
            block[d] += values[e];
        }
    }
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, rows);
    (dest, SparseMatrix::new(symbolic, block))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{mul_vec, TripletBuilder};

    /// The `n x n` matrix of the path graph's Laplacian plus `shift` on the diagonal.
    fn path_laplacian(n: usize, shift: f64) -> SparseMatrix {
        let mut t = TripletBuilder::new(n, n);
        for i in 0..n - 1 {
            for (r, c, v) in [
                (i, i, 1.0),
                (i + 1, i + 1, 1.0),
                (i, i + 1, -1.0),
                (i + 1, i, -1.0),
            ] {
                t.push(r, c, v);
            }
        }
        for i in 0..n {
            t.push(i, i, shift);
        }
        t.build().unwrap()
    }

    #[test]
    fn path_with_fixed_ends_is_linear() {
        // Dirichlet energy of a path with x_0 = 1, x_{n-1} = 3: the minimizer is linear.
        let n = 11;
        let q = FixedValueQuadratic::new(&path_laplacian(n, 0.0), &[n - 1, 0]).unwrap();
        let x = q.solve(&vec![0.0; n], &[3.0, 1.0]).unwrap();
        for (i, xi) in x.iter().enumerate() {
            assert!((xi - (1.0 + 2.0 * i as f64 / (n - 1) as f64)).abs() < 1e-13);
        }
        assert_eq!(q.free(), (1..n - 1).collect::<Vec<_>>());
    }

    #[test]
    fn minimizer_has_zero_free_gradient_and_holds_the_known_values() {
        // A = path Laplacian + 0.5 I plus a few long-range couplings; the optimality conditions
        // (A x + b)_F = 0 and x_K = g are the known answer.
        let n = 40;
        let mut t = TripletBuilder::new(n, n);
        for (r, c, v) in crate::triplets(&path_laplacian(n, 0.5)) {
            t.push(r, c, v);
        }
        for i in 0..n / 2 {
            let j = (7 * i + 3) % n;
            if j != i {
                for (r, c, v) in [(i, i, 0.3), (j, j, 0.3), (i, j, -0.3), (j, i, -0.3)] {
                    t.push(r, c, v);
                }
            }
        }
        let a = t.build().unwrap();
        let known = [5, 17, 0, 33];
        let g = [1.0, -2.0, 0.5, 4.0];
        let b: Vec<f64> = (0..n).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
        let q = FixedValueQuadratic::new(&a, &known).unwrap();
        let x = q.solve(&b, &g).unwrap();
        let grad: Vec<f64> = mul_vec(&a, &x).iter().zip(&b).map(|(p, q)| p + q).collect();
        for &i in q.free() {
            assert!(grad[i].abs() < 1e-12, "gradient {} at free {i}", grad[i]);
        }
        for (&k, &v) in known.iter().zip(&g) {
            assert_eq!(x[k], v);
        }
        // Complex: the real and imaginary parts are two real problems.
        let bi: Vec<f64> = b.iter().map(|v| 0.5 - v).collect();
        let gi = [0.0, 1.0, 2.0, -1.0];
        let z = q
            .solve_complex(
                &b.iter()
                    .zip(&bi)
                    .map(|(&r, &i)| Complex64::new(r, i))
                    .collect::<Vec<_>>(),
                &g.iter()
                    .zip(&gi)
                    .map(|(&r, &i)| Complex64::new(r, i))
                    .collect::<Vec<_>>(),
            )
            .unwrap();
        let y = q.solve(&bi, &gi).unwrap();
        for i in 0..n {
            assert!((z[i].re - x[i]).abs() < 1e-13 && (z[i].im - y[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn refactor_reuses_the_symbolic_factorization() {
        let n = 30;
        let a = path_laplacian(n, 0.1);
        let known = [0, 29, 12];
        let mut q = FixedValueQuadratic::new(&a, &known).unwrap();
        let symbolic = q.cholesky().symbolic().clone();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let g = [1.0, 2.0, -1.0];
        let x = q.solve(&b, &g).unwrap();
        // 3 A with 3 b has the same minimizer; a refactor on the same analysis must give it.
        let a3 = crate::scaled(&a, 3.0);
        q.refactor(&a3).unwrap();
        assert_eq!(q.factorizations(), 2);
        assert!(q.cholesky().symbolic().same_analysis(&symbolic));
        let b3: Vec<f64> = b.iter().map(|v| 3.0 * v).collect();
        let x3 = q.solve(&b3, &g).unwrap();
        for i in 0..n {
            assert!((x[i] - x3[i]).abs() < 1e-12);
        }
        // And a fresh problem on 3 A agrees with the refactored one.
        let fresh = FixedValueQuadratic::new(&a3, &known).unwrap();
        assert!(!fresh.cholesky().symbolic().same_analysis(&symbolic));
        assert_eq!(fresh.solve(&b3, &g).unwrap(), x3);
    }

    #[test]
    fn bad_input_is_refused() {
        let a = path_laplacian(6, 0.0);
        assert_eq!(
            FixedValueQuadratic::new(&a, &[1, 4, 1]).unwrap_err(),
            LinalgError::InvalidPermutation {
                position: 2,
                value: 1
            }
        );
        assert!(matches!(
            FixedValueQuadratic::new(&a, &[6]),
            Err(LinalgError::OutOfBounds { row: 6, .. })
        ));
        // No known value: the singular Laplacian's free block is the whole matrix.
        assert!(FixedValueQuadratic::new(&a, &[]).is_err());
        let mut q = FixedValueQuadratic::new(&a, &[0]).unwrap();
        assert!(matches!(
            q.solve(&[0.0; 5], &[1.0]),
            Err(LinalgError::Dimension(_))
        ));
        assert!(matches!(
            q.solve(&[0.0; 6], &[]),
            Err(LinalgError::Dimension(_))
        ));
        assert_eq!(
            q.refactor(&crate::identity(6)).unwrap_err(),
            LinalgError::PatternMismatch
        );
        assert_eq!(q.factorizations(), 1);
    }
}
