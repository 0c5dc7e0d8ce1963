//! Smallest eigenpairs of the symmetric generalized problem `A x = lambda B x` by shifted inverse
//! (subspace) iteration with one factorization of `A - shift B`.
//!
//! This is the solver behind the spectral conformal parameterization (Mullen, Tong, Alliez,
//! Desbrun, "Spectral Conformal Parameterization", SGP 2008, section 4): the smallest nontrivial
//! generalized eigenvector of the conformal energy against the boundary mass matrix, which is
//! singular (only boundary rows are nonzero).

use crate::cholesky::check_square;
use crate::ops::mul_vec;
use crate::{Cholesky, LinalgError, Lu, SparseMatrix};
use faer::{Mat, Side};

/// Options of [`smallest_generalized_eigenpairs`]; `Default` gives one eigenpair, an automatic
/// shift, backward error `1e-10`, at most 1000 iterations, two guard vectors and no deflation.
#[derive(Clone, Debug, PartialEq)]
pub struct EigenOptions {
    /// Number of eigenpairs wanted (those nearest the shift; the smallest for the default shift).
    pub count: usize,
    /// Shift `sigma` of the factored operator `A - sigma B`. `None` picks
    /// `-1e-8 max_i A_ii / max_i B_ii`, just below the spectrum of a positive semidefinite `A`
    /// (so `A - sigma B` is positive definite even when `A` has a kernel, e.g. constants). A shift
    /// inside the spectrum is allowed: the operator is then factored by LU and the eigenvalues
    /// nearest the shift are returned.
    pub shift: Option<f64>,
    /// Convergence threshold on each normwise backward error
    /// `|A x - lambda B x| / ((|A|_1 + |lambda| |B|_1) |x|)` (2-norms of vectors, largest column
    /// sums of matrices); well defined at `lambda = 0`.
    pub tolerance: f64,
    /// Iteration limit; the result says whether it converged before it.
    pub max_iterations: usize,
    /// Extra block vectors beyond `count`; they speed up convergence when eigenvalues cluster
    /// (the rate of pair `i` is `|lambda_i - sigma| / |lambda_(count+guard+1) - sigma|`).
    pub guard_vectors: usize,
    /// Vectors (each of length `n`) to deflate: every iterate is kept `B`-orthogonal to them, e.g.
    /// the constant vector, a known kernel of `A`, so the result is the smallest *nontrivial*
    /// eigenpair. They need not be normalized or mutually orthogonal.
    pub deflation: Vec<Vec<f64>>,
    /// Seed of the deterministic pseudo-random starting block.
    pub seed: u64,
}

impl Default for EigenOptions {
    fn default() -> Self {
        Self {
            count: 1,
            shift: None,
            tolerance: 1e-10,
            max_iterations: 1000,
            guard_vectors: 2,
            deflation: Vec::new(),
            seed: 0x006b_6f65_6265,
        }
    }
}

impl EigenOptions {
    /// Default options asking for `count` eigenpairs.
    pub fn with_count(count: usize) -> Self {
        Self {
            count,
            ..Self::default()
        }
    }

    /// These options with the given deflation vectors.
    pub fn with_deflation(mut self, deflation: Vec<Vec<f64>>) -> Self {
        self.deflation = deflation;
        self
    }

    /// These options with a fixed shift.
    pub fn with_shift(mut self, shift: f64) -> Self {
        self.shift = Some(shift);
        self
    }

    /// These options with the given tolerance.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
}

/// Eigenpairs and how the iteration ended.
#[derive(Clone, Debug, PartialEq)]
pub struct EigenResult {
    /// Eigenvalues (Rayleigh quotients), ordered by distance to the shift (ascending for the
    /// default shift).
    pub eigenvalues: Vec<f64>,
    /// Eigenvectors, `count` vectors of length `n`, `B`-orthonormal (`x_i^T B x_j = delta_ij`),
    /// each with its largest-magnitude entry positive.
    pub eigenvectors: Vec<Vec<f64>>,
    /// Normwise backward errors `|A x - lambda B x| / ((|A|_1 + |lambda| |B|_1) |x|)` of each pair.
    pub residuals: Vec<f64>,
    /// Iterations done (one block solve each).
    pub iterations: usize,
    /// Whether every residual met the tolerance.
    pub converged: bool,
    /// The shift actually used.
    pub shift: f64,
}

/// The `options.count` eigenpairs of `A x = lambda B x` nearest the shift (the smallest, for the
/// default shift), `A` symmetric (positive semidefinite for the default shift), `B` symmetric
/// positive semidefinite, both `n x n`.
///
/// Method: subspace iteration with the operator `(A - sigma B)^(-1) B`, factored once (Cholesky,
/// or LU if the shifted matrix is indefinite), `B`-orthonormalization of the block, `B`-orthogonal
/// deflation against `options.deflation`, and a Rayleigh-Ritz step on `A` each iteration.
/// A singular `B` is fine: its kernel carries the infinite eigenvalues, which the operator maps to
/// zero, so they never appear.
///
/// Fails with [`LinalgError::Dimension`] for shapes that do not fit (including
/// `count + deflation.len() > n`), [`LinalgError::DegenerateDeflation`] when a deflation vector
/// has zero `B`-norm after orthogonalization against the earlier ones, and with the
/// factorization's error when `A - sigma B` is singular.
pub fn smallest_generalized_eigenpairs(
    a: &SparseMatrix,
    b: &SparseMatrix,
    options: &EigenOptions,
) -> Result<EigenResult, LinalgError> {
    let n = check_square(a)?;
    if check_square(b)? != n {
        return Err(LinalgError::Dimension(format!(
            "A is {n} x {n} but B is {} x {}",
            b.nrows(),
            b.ncols()
        )));
    }
    if let Some((k, v)) = options
        .deflation
        .iter()
        .enumerate()
        .find(|(_, v)| v.len() != n)
    {
        return Err(LinalgError::Dimension(format!(
            "deflation vector {k} has length {}, expected {n}",
            v.len()
        )));
    }
    let k = options.count;
    let nd = options.deflation.len();
    if k + nd > n {
        return Err(LinalgError::Dimension(format!(
            "{k} eigenpairs and {nd} deflation vectors do not fit dimension {n}"
        )));
    }
    let shift = match options.shift {
        Some(s) => s,
        None => automatic_shift(a, b)?,
    };
    if k == 0 {
        return Ok(EigenResult {
            eigenvalues: Vec::new(),
            eigenvectors: Vec::new(),
            residuals: Vec::new(),
            iterations: 0,
            converged: true,
            shift,
        });
    }

    let deflation = BOrthonormal::new(b, &options.deflation)?;
    let shifted = crate::ops::add_scaled(a, -shift, b)?;
    let solver = match Cholesky::new(&shifted) {
        Ok(c) => ShiftedSolver::Cholesky(c),
        Err(LinalgError::NotPositiveDefinite) => ShiftedSolver::Lu(Box::new(Lu::new(&shifted)?)),
        Err(e) => return Err(e),
    };

    let (norm_a, norm_b) = (one_norm(a), one_norm(b));
    let p = (k + options.guard_vectors).min(n - nd);
    let mut rng = SplitMix(options.seed);
    let mut block: Vec<Vec<f64>> = (0..p)
        .map(|_| (0..n).map(|_| rng.next_f64() - 0.5).collect())
        .collect();

    let mut iterations = 0;
    let mut eigenvalues = vec![0.0; p];
    let mut residuals = vec![f64::INFINITY; k];
    let mut converged = false;
    while iterations < options.max_iterations {
        iterations += 1;
        let rhs: Vec<Vec<f64>> = block.iter().map(|x| mul_vec(b, x)).collect();
        let mut y = solver.solve_many(&rhs);
        let mut by: Vec<Vec<f64>> = y.iter().map(|v| mul_vec(b, v)).collect();
        b_orthonormalize(b, &deflation, &mut y, &mut by, &mut rng);

        // Rayleigh-Ritz on span(y), which is B-orthonormal: the projected pencil is (Y^T A Y, I).
        let ay: Vec<Vec<f64>> = y.iter().map(|v| mul_vec(a, v)).collect();
        let h = Mat::from_fn(p, p, |i, j| 0.5 * (dot(&y[i], &ay[j]) + dot(&y[j], &ay[i])));
        let evd = h
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| LinalgError::Other(format!("Rayleigh-Ritz eigensolver failed: {e:?}")))?;
        let theta: Vec<f64> = (0..p).map(|i| evd.S().column_vector()[i]).collect();
        let q = evd.U();
        let mut order: Vec<usize> = (0..p).collect();
        order.sort_by(|&i, &j| {
            (theta[i] - shift)
                .abs()
                .total_cmp(&(theta[j] - shift).abs())
        });

        let combine = |vs: &[Vec<f64>], col: usize| -> Vec<f64> {
            let mut out = vec![0.0; n];
            for (r, v) in vs.iter().enumerate() {
                let c = q[(r, col)];
                for (o, x) in out.iter_mut().zip(v) {
                    *o += c * x;
                }
            }
            out
        };
        let mut next = Vec::with_capacity(p);
        for (slot, &col) in order.iter().enumerate() {
            let x = combine(&y, col);
            eigenvalues[slot] = theta[col];
            if slot < k {
                let ax = combine(&ay, col);
                let bx = combine(&by, col);
                residuals[slot] = backward_error(&ax, &bx, &x, theta[col], norm_a, norm_b);
            }
            next.push(x);
        }
        block = next;
        if residuals.iter().all(|&r| r <= options.tolerance) {
            converged = true;
            break;
        }
    }

    block.truncate(k);
    for x in &mut block {
        let big = x
            .iter()
            .copied()
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        if big < 0.0 {
            x.iter_mut().for_each(|v| *v = -*v);
        }
    }
    eigenvalues.truncate(k);
    Ok(EigenResult {
        eigenvalues,
        eigenvectors: block,
        residuals,
        iterations,
        converged,
        shift,
    })
}

/// The `options.count` smallest eigenpairs of the standard symmetric problem `A x = lambda x`
/// (the generalized problem with `B = I`); see [`smallest_generalized_eigenpairs`].
pub fn smallest_eigenpairs(
    a: &SparseMatrix,
    options: &EigenOptions,
) -> Result<EigenResult, LinalgError> {
    let n = check_square(a)?;
    smallest_generalized_eigenpairs(a, &crate::ops::identity(n), options)
}

/// `-1e-8 max A_ii / max B_ii`: below the spectrum of a positive semidefinite pencil, far enough
/// from zero that `A - sigma B` factors when `A` has a kernel.
fn automatic_shift(a: &SparseMatrix, b: &SparseMatrix) -> Result<f64, LinalgError> {
    let max_diag = |m: &SparseMatrix| {
        crate::ops::diagonal_of(m)
            .iter()
            .fold(0.0f64, |s, v| s.max(v.abs()))
    };
    let (da, db) = (max_diag(a), max_diag(b));
    if db <= 0.0 || !db.is_finite() {
        return Err(LinalgError::Dimension(
            "B has no positive diagonal entry, the generalized problem has no finite eigenvalue"
                .into(),
        ));
    }
    let scale = if da > 0.0 { da / db } else { 1.0 };
    Ok(-1e-8 * scale)
}

/// The factored `A - sigma B`.
enum ShiftedSolver {
    Cholesky(Cholesky),
    Lu(Box<Lu>),
}

impl ShiftedSolver {
    fn solve_many(&self, columns: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let n = columns.first().map_or(0, Vec::len);
        let mut x: Vec<f64> = columns.iter().flatten().copied().collect();
        match self {
            ShiftedSolver::Cholesky(c) => c.solve_in_place(&mut x, columns.len()),
            ShiftedSolver::Lu(l) => l.solve_in_place(&mut x, columns.len()),
        }
        x.chunks(n.max(1))
            .take(columns.len())
            .map(<[f64]>::to_vec)
            .collect()
    }
}

/// A B-orthonormal basis of the deflation space, with `B v` kept for projections.
struct BOrthonormal {
    vectors: Vec<Vec<f64>>,
    b_vectors: Vec<Vec<f64>>,
}

impl BOrthonormal {
    fn new(b: &SparseMatrix, given: &[Vec<f64>]) -> Result<Self, LinalgError> {
        let mut vectors: Vec<Vec<f64>> = Vec::with_capacity(given.len());
        let mut b_vectors: Vec<Vec<f64>> = Vec::with_capacity(given.len());
        for (index, v) in given.iter().enumerate() {
            let mut v = v.clone();
            let original = dot(&v, &mul_vec(b, &v)).max(0.0).sqrt();
            // Two passes of Gram-Schmidt keep the basis orthogonal to working precision.
            for _ in 0..2 {
                for (u, bu) in vectors.iter().zip(&b_vectors) {
                    let c = dot(bu, &v);
                    axpy(&mut v, -c, u);
                }
            }
            let bv = mul_vec(b, &v);
            let norm = dot(&v, &bv).max(0.0).sqrt();
            if norm.is_nan() || norm <= 1e-10 * original || norm == 0.0 {
                return Err(LinalgError::DegenerateDeflation { index });
            }
            vectors.push(v.iter().map(|x| x / norm).collect());
            b_vectors.push(bv.iter().map(|x| x / norm).collect());
        }
        Ok(Self { vectors, b_vectors })
    }

    /// Removes the deflation components of `y` (and of `by = B y`) in the B inner product.
    fn project(&self, y: &mut [f64], by: &mut [f64]) {
        for (u, bu) in self.vectors.iter().zip(&self.b_vectors) {
            let c = dot(bu, y);
            axpy(y, -c, u);
            axpy(by, -c, bu);
        }
    }
}

/// Deflates and B-orthonormalizes the block `y` (with `by = B y` kept in step), two passes of
/// modified Gram-Schmidt; a column that collapses is replaced by a fresh random one.
fn b_orthonormalize(
    b: &SparseMatrix,
    deflation: &BOrthonormal,
    y: &mut [Vec<f64>],
    by: &mut [Vec<f64>],
    rng: &mut SplitMix,
) {
    let n = y.first().map_or(0, Vec::len);
    for j in 0..y.len() {
        for attempt in 0..4 {
            let before = dot(&y[j], &by[j]).max(0.0).sqrt();
            for _ in 0..2 {
                deflation.project(&mut y[j], &mut by[j]);
                for i in 0..j {
                    let (done, rest) = y.split_at_mut(j);
                    let (bdone, brest) = by.split_at_mut(j);
                    let c = dot(&bdone[i], &rest[0]);
                    axpy(&mut rest[0], -c, &done[i]);
                    axpy(&mut brest[0], -c, &bdone[i]);
                }
            }
            let norm = dot(&y[j], &by[j]).max(0.0).sqrt();
            if norm > 1e-12 * before && norm > 0.0 && norm.is_finite() {
                y[j].iter_mut().for_each(|v| *v /= norm);
                by[j].iter_mut().for_each(|v| *v /= norm);
                break;
            }
            // Lost to round-off (the block is rank deficient): restart this column at random.
            if attempt < 3 {
                y[j] = (0..n).map(|_| rng.next_f64() - 0.5).collect();
                by[j] = mul_vec(b, &y[j]);
            }
        }
    }
}

/// `|A x - lambda B x| / ((|A|_1 + |lambda| |B|_1) |x|)`, or the absolute residual if the scale
/// is zero.
fn backward_error(ax: &[f64], bx: &[f64], x: &[f64], lambda: f64, norm_a: f64, norm_b: f64) -> f64 {
    let r: f64 = ax
        .iter()
        .zip(bx)
        .map(|(p, q)| (p - lambda * q).powi(2))
        .sum::<f64>()
        .sqrt();
    let scale = (norm_a + lambda.abs() * norm_b) * dot(x, x).sqrt();
    if scale > 0.0 {
        r / scale
    } else {
        r
    }
}

/// Largest column sum of absolute values, `|A|_1`.
fn one_norm(a: &SparseMatrix) -> f64 {
    (0..a.ncols())
        .map(|j| {
            let range = a.symbolic().col_range(j);
            a.val()[range].iter().map(|v| v.abs()).sum::<f64>()
        })
        .fold(0.0, f64::max)
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(p, q)| p * q).sum()
}

fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    y.iter_mut().zip(x).for_each(|(p, q)| *p += alpha * q);
}

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny deterministic generator, seeded by its state;
/// the starting vectors here, and seeded tests elsewhere.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next number, uniform in `[0, 1)` (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}
