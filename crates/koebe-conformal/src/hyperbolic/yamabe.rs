//! Discrete Yamabe problem in hyperbolic background geometry: the vertex scale factors `u` that
//! make a closed triangulated surface of genus `g >= 2` flat in the hyperbolic sense (angle sum
//! `2 pi` at every vertex), after Bobenko, Pinkall and Springborn 2015, "Discrete conformal maps
//! and ideal hyperbolic polyhedra" (section 6, hyperbolic case) and Gu, Luo, Sun and Wu 2018,
//! "A discrete uniformization theorem for polyhedral surfaces II".
//!
//! - Metric (BPS eq. 6.1): `sinh(l~_ij / 2) = e^{(u_i + u_j) / 2} sinh(l_ij / 2)`; each face is a
//!   hyperbolic triangle with those side lengths.
//! - Angles by the half-angle form of the hyperbolic law of cosines, with `s` the half perimeter:
//!   `tan(theta_a / 2)^2 = sinh(s - b) sinh(s - c) / (sinh s sinh(s - a))`; free of the
//!   cancellation that `cosh b cosh c - cosh a` suffers on small triangles. A triangle whose
//!   lengths violate the triangle inequality gets the angles `(pi, 0, 0)`, `pi` opposite the
//!   too-long side: the continuous extension of BPS section 4, which keeps the energy convex and
//!   `C^1` on all of `R^V`.
//! - Energy (BPS section 6, checked against the angles by the tests): with the Penner
//!   coordinates `lambda~_ij = 2 log sinh(l~_ij / 2) = lambda_ij + u_i + u_j`,
//!   `E(u) = sum_i (2 pi - K~_i) u_i - sum_t F_t(lambda~)`, where for a triangle with angles
//!   `theta_c` and `beta_c = (theta_{c+1} + theta_{c+2} - theta_c) / 2` (the angle at either end
//!   of side `c` of the isosceles triangle over it from the circumcentre),
//!   `F = sum_c beta_c lambda~_c - sum_c L(theta_c) - sum_c L(pi/2 - beta_c) - L(A / 2)`, `L`
//!   Milnor's Lobachevsky function and `A = pi - sum theta` the area. `dF / d lambda~_c =
//!   beta_c`, so `dF / du_i = theta_i` and `dE / du_i = K_i - K~_i` with
//!   `K_i = 2 pi - sum of angles at i` (target `K~ = 0`). On an inscribed diamond the two
//!   triangulations give the same `sum_t F_t` (the `beta` of the diagonal cancel between its
//!   two triangles, the outer ones are the same, and the Lobachevsky terms are the volume of
//!   the same ideal polyhedron), so `E` is one function across Delaunay flips, with no edge
//!   term (unlike the Euclidean energy).
//! - Hessian `H_ij = dK_i / du_j = - sum_faces d theta_i / du_j`, by the chain rule through the
//!   lengths: `d l_ij / d u_i = tanh(l_ij / 2)` (from differentiating eq. 6.1), and the
//!   hyperbolic angle derivatives `d theta_a / d l_a = sinh a / (2 Q)`,
//!   `d theta_a / d l_b = -(d theta_a / d l_a) cos theta_c`, with
//!   `2 Q = sinh b sinh c sin theta_a = 2 sqrt(sinh s sinh(s-a) sinh(s-b) sinh(s-c))` symmetric in
//!   the corners (hyperbolic law of sines). `H` is a cotan-like Laplacian (off-diagonal weights
//!   `-d theta_i / d u_j`, which tend to half the cotangent weights on small triangles) plus a
//!   positive diagonal: uniform growth of all `u` shrinks every hyperbolic angle
//!   (`sum_j H_ij > 0`), where in Euclidean geometry it changes nothing. So `H` is symmetric
//!   positive definite (BPS: the hyperbolic energy is strictly convex) and Newton needs no pinned
//!   vertex.
//! - Flips: before every evaluation the triangulation is flipped to Delaunay for the scaled
//!   metric by hyperbolic Ptolemy flips, `sinh(l_kl / 2) sinh(l_ij / 2) = sinh(l_ki / 2)
//!   sinh(l_lj / 2) + sinh(l_il / 2) sinh(l_jk / 2)`, acting on the unscaled lengths (they
//!   commute with the scaling of eq. 6.1), with the Delaunay test on the chords
//!   `sinh(l / 2)` (`koebe_discrete::intrinsic::triangle::delaunay_defect`), which has the sign
//!   of the angle test of BPS section 6 and is defined for every positive length. The flipped
//!   triangulation's chords satisfy the triangle inequality, so every face is a hyperbolic
//!   triangle: the flow never meets the degenerate extension, and the gradient and energy are
//!   continuous across flips (the flips happen on inscribed diamonds). After the last step
//!   the metric lives on the flipped triangulation ([`YamabeSolution::triangulation`]).
//! - Newton's method with a backtracking (Armijo) line search on `E` (the Newton direction
//!   `-H^{-1} (K - K~)` is a descent direction); the symbolic Cholesky factorization of `H` is
//!   kept while flips leave its pattern alone, each iteration refactors numerically.

use crate::error::ConformalError;
use crate::flow::lobachevsky;
use crate::newton::energy_state;
use crate::newton::{max_abs, newton, EnergyNewton, EnergyProblem, NewtonOptions};
use koebe_discrete::assemble_face_blocks;
use koebe_discrete::intrinsic::triangle::{corner_angles, triangle_area};
use koebe_discrete::intrinsic::{FlipKind, Geometry, IntrinsicTriangulation};
use koebe_linalg::SparseMatrix;
use koebe_mesh::connectivity::HalfedgeMesh;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Corner angles `[theta_0, theta_1, theta_2]` of the hyperbolic triangle (curvature -1) with
/// side lengths `l`, where `l[c]` is the side opposite corner `c` (the convention of
/// `koebe_mesh::geometry`), radians: the half-angle formulas of
/// [`koebe_discrete::intrinsic::triangle::corner_angles`], extended to lengths that violate the
/// triangle inequality by the degenerate angles of BPS section 4: `pi` at the corner opposite the
/// longest side, `0` at the others. NaN lengths give NaN angles.
pub fn hyperbolic_angles(l: [f64; 3]) -> [f64; 3] {
    match corner_angles(l, Geometry::Hyperbolic) {
        Ok(a) => a,
        Err(_) if l.iter().any(|x| x.is_nan()) => [f64::NAN; 3],
        Err(_) => degenerate_angles(l),
    }
}

/// Area of the hyperbolic triangle with side lengths `l` (Gauss-Bonnet: `pi` minus the angle
/// sum, [`koebe_discrete::intrinsic::triangle::triangle_area`]); `0` for lengths that violate
/// the triangle inequality.
pub fn hyperbolic_triangle_area(l: [f64; 3]) -> f64 {
    triangle_area(l, Geometry::Hyperbolic).unwrap_or(0.0)
}

/// `Q = sqrt(sinh(s) sinh(s - a) sinh(s - b) sinh(s - c))` of a triangle that satisfies the
/// strict triangle inequality (`2 Q = sinh b sinh c sin theta_a`, the same for every corner),
/// else `None`.
fn sine_product(l: [f64; 3]) -> Option<f64> {
    let [a, b, c] = l;
    // s - a etc. from the lengths directly, not from s, to keep their relative accuracy.
    let d = [(b + c - a) / 2.0, (c + a - b) / 2.0, (a + b - c) / 2.0];
    if !(d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) {
        return None;
    }
    let q = (((a + b + c) / 2.0).sinh() * d[0].sinh() * d[1].sinh() * d[2].sinh()).sqrt();
    (q > 0.0 && q.is_finite()).then_some(q)
}

fn degenerate_angles(l: [f64; 3]) -> [f64; 3] {
    let mut k = 0;
    for c in 1..3 {
        if l[c] > l[k] {
            k = c;
        }
    }
    let mut out = [0.0; 3];
    out[k] = PI;
    out
}

/// `d theta_c / d u_d` for the corners `c` (columns) and the vertices at corners `d` (rows) of a
/// triangle with lengths `l` under the metric of BPS eq. 6.1; zero for a degenerate triangle
/// (its extended angles are constant). Symmetric (it is minus a Hessian block).
fn angle_derivatives(l: [f64; 3]) -> [[f64; 3]; 3] {
    let (Some(q), Ok(angles)) = (sine_product(l), corner_angles(l, Geometry::Hyperbolic)) else {
        return [[0.0; 3]; 3];
    };
    let cos = angles.map(f64::cos);
    let tanh_half = [
        (l[0] / 2.0).tanh(),
        (l[1] / 2.0).tanh(),
        (l[2] / 2.0).tanh(),
    ];
    // dl[c][e] = d theta_c / d l_e.
    let mut dl = [[0.0; 3]; 3];
    for c in 0..3 {
        let own = l[c].sinh() / (2.0 * q);
        for e in 0..3 {
            dl[c][e] = if e == c { own } else { -own * cos[3 - c - e] };
        }
    }
    // The vertex at corner d lies on the two sides not opposite it.
    let raw: [[f64; 3]; 3] = std::array::from_fn(|d| {
        std::array::from_fn(|c| {
            (0..3)
                .filter(|&e| e != d)
                .map(|e| dl[c][e] * tanh_half[e])
                .sum()
        })
    });
    // Symmetric in exact arithmetic; averaged so that the Hessian is symmetric to the last bit.
    std::array::from_fn(|d| std::array::from_fn(|c| 0.5 * (raw[d][c] + raw[c][d])))
}

/// Hyperbolic edge lengths in the same discrete conformal class as Euclidean lengths `l_e`
/// (one per edge): `l_h = 2 asinh(scale * l_e / 2)`, i.e. `sinh(l_h / 2) = scale * l_e / 2`.
///
/// The length cross ratios `sinh(l/2)` of BPS section 6 then equal the Euclidean ones
/// `scale * l_e / 2`, which is what makes the two metrics discretely conformally equivalent
/// (both come from the same ideal hyperbolic polyhedron, BPS section 5); `scale` only shifts
/// the conformal factors uniformly (`u += log scale`), so the uniformizing metric does not depend
/// on it. `x -> 2 asinh(x / 2)` is concave and vanishes at 0, so triangles stay triangles.
pub fn hyperbolic_lengths_from_euclidean(euclidean: &[f64], scale: f64) -> Vec<f64> {
    euclidean
        .iter()
        .map(|&l| 2.0 * (scale * l / 2.0).asinh())
        .collect()
}

/// Options of [`HyperbolicYamabe::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct YamabeOptions {
    /// Stop when `max_i |K_i - K~_i|` (radians) is below this; default `1e-10`.
    pub tolerance: f64,
    /// The largest number of Newton iterations; default 100.
    pub max_iterations: usize,
    /// Keep the triangulation Delaunay in the hyperbolic sense by hyperbolic Ptolemy flips at
    /// every evaluation (module documentation); default `true`. Without flips the triangulation
    /// is the input's, and a triangle whose lengths break the triangle inequality gets the
    /// degenerate angles `(pi, 0, 0)`.
    pub flips: bool,
}

impl Default for YamabeOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 100,
            flips: true,
        }
    }
}

/// How [`HyperbolicYamabe::solve`] ended, with the conformal factors it found.
#[derive(Clone, Debug, PartialEq)]
pub struct YamabeSolution {
    /// Conformal factor per vertex, #V.
    pub u: Vec<f64>,
    /// The final triangulation (flipped to hyperbolic Delaunay for the final metric when flips
    /// are on; the input's otherwise) carrying the final hyperbolic lengths.
    pub triangulation: IntrinsicTriangulation,
    /// Final hyperbolic edge lengths, #E, per edge of `triangulation` (edges keep their index
    /// through flips, but a flipped edge joins other vertices).
    pub lengths: Vec<f64>,
    /// `max_i |K_i - K~_i|` at the end, radians.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Whether the residual fell below the tolerance.
    pub converged: bool,
    /// Numeric Cholesky factorizations (one per iteration).
    pub factorizations: usize,
    /// Symbolic Cholesky factorizations (one per change of the Hessian's pattern by flips).
    pub symbolic_factorizations: usize,
    /// Hyperbolic Ptolemy flips done in total (line-search trials included).
    pub flips: usize,
    /// Faces of the final metric that break or just meet the triangle inequality: 0 for a valid
    /// hyperbolic metric on `triangulation`.
    pub degenerate_faces: usize,
    /// Whether every edge of `triangulation` is Delaunay for the final metric (chord test of
    /// `koebe_discrete::intrinsic::triangle::delaunay_defect` `<= 1e-10`).
    pub delaunay: bool,
    /// Total hyperbolic area of the final metric, `4 pi (g - 1)` at a solution.
    pub area: f64,
    /// Residual after each iteration, the initial one first.
    pub history: Vec<f64>,
    /// Energy after each iteration, the initial one first.
    pub energy_history: Vec<f64>,
}

/// The hyperbolic discrete Yamabe problem on a closed triangulation: connectivity, initial
/// hyperbolic lengths and target curvatures (module documentation for the mathematics).
#[derive(Clone, Debug)]
pub struct HyperbolicYamabe {
    tri: IntrinsicTriangulation,
    target: Vec<f64>,
}

/// Energy, gradient and what the Hessian needs at one `u` on one triangulation.
struct Evaluation {
    energy: f64,
    gradient: Vec<f64>,
    face_lengths: Vec<[f64; 3]>,
    degenerate_faces: usize,
    roundoff: f64,
}

impl HyperbolicYamabe {
    /// The problem on the connectivity `he` with initial hyperbolic lengths `initial_lengths`
    /// (one per edge of `he`, positive) and target curvature 0 at every vertex.
    ///
    /// Fails with [`ConformalError::CountMismatch`] if there is not one length per edge, and with
    /// [`ConformalError::InvalidArgument`] naming the first edge whose length is not positive
    /// and finite.
    pub fn new(he: &HalfedgeMesh, initial_lengths: Vec<f64>) -> Result<Self, ConformalError> {
        if initial_lengths.len() != he.edge_count() {
            return Err(ConformalError::CountMismatch {
                what: "edge lengths",
                expected: he.edge_count(),
                found: initial_lengths.len(),
            });
        }
        if let Some(e) = initial_lengths
            .iter()
            .position(|&l| !(l > 0.0 && l.is_finite()))
        {
            return Err(ConformalError::InvalidArgument(format!(
                "edge {e} has hyperbolic length {}; lengths must be positive and finite",
                initial_lengths[e]
            )));
        }
        let tri = IntrinsicTriangulation::from_edge_lengths(he, &initial_lengths)?;
        Ok(Self {
            target: vec![0.0; he.vertex_count()],
            tri,
        })
    }

    /// Number of vertices (unknowns).
    pub fn vertex_count(&self) -> usize {
        self.target.len()
    }

    /// The initial hyperbolic lengths, #E (edge numbering of the connectivity given to
    /// [`HyperbolicYamabe::new`]).
    pub fn initial_lengths(&self) -> &[f64] {
        self.tri.edge_lengths()
    }

    /// Lengths of the metric with conformal factors `u` (#V) on the input triangulation, BPS
    /// eq. 6.1: `l~_ij = 2 asinh(e^{(u_i + u_j) / 2} sinh(l_ij / 2))`, #E.
    ///
    /// Panics if `u.len()` is not #V (an internal contract; public callers pass
    /// [`HyperbolicYamabe::vertex_count`] values).
    pub fn lengths(&self, u: &[f64]) -> Vec<f64> {
        (0..self.tri.edge_count())
            .into_par_iter()
            .map(|e| self.tri.scaled_length(e, u, Geometry::Hyperbolic))
            .collect()
    }

    /// Corner angles of every face of the input triangulation under edge lengths `lengths`
    /// (#E), #F by 3 ([`hyperbolic_angles`]).
    pub fn corner_angles(&self, lengths: &[f64]) -> Vec<[f64; 3]> {
        (0..self.tri.face_count())
            .into_par_iter()
            .map(|f| hyperbolic_angles([0, 1, 2].map(|c| lengths[self.tri.edge(3 * f + c)])))
            .collect()
    }

    /// The gradient of the energy on the input triangulation, `K_i(u) - K~_i` per vertex (#V),
    /// radians: `K_i` is `2 pi` minus the hyperbolic angle sum at `i` in the metric with
    /// conformal factors `u`.
    pub fn gradient(&self, u: &[f64]) -> Vec<f64> {
        evaluate(&self.tri, u, &self.target).gradient
    }

    /// The energy of the module documentation at `u` (#V) on the input triangulation:
    /// `E(u) = sum_i (2 pi - K~_i) u_i - sum_t F_t(lambda~_t)`; convex, with gradient
    /// [`HyperbolicYamabe::gradient`].
    pub fn energy(&self, u: &[f64]) -> f64 {
        evaluate(&self.tri, u, &self.target).energy
    }

    /// The Hessian of the energy at `u` on the input triangulation, #V by #V, symmetric
    /// positive definite: per face the block `-d theta_c / d u_d` (module documentation). Its
    /// pattern is the vertex adjacency (with the diagonal) whatever `u` is.
    ///
    /// Fails with [`ConformalError::Discrete`] if a triangle refers to a vertex out of range.
    pub fn hessian(&self, u: &[f64]) -> Result<SparseMatrix, ConformalError> {
        hessian_of(&self.tri, &evaluate(&self.tri, u, &self.target))
    }

    /// Total hyperbolic area of the metric with conformal factors `u` on the input
    /// triangulation: the sum over faces of `pi` minus the angle sum. At a solution it is
    /// `-2 pi chi = 4 pi (g - 1)` (Gauss-Bonnet).
    pub fn area(&self, u: &[f64]) -> f64 {
        area_of(&evaluate(&self.tri, u, &self.target).face_lengths)
    }

    /// Newton's method from `u0` (#V) to the conformal factors with `K = K~` (module
    /// documentation), with hyperbolic Ptolemy flips to Delaunay before every evaluation when
    /// `options.flips` is set. Each step is the Newton direction with a backtracking
    /// (Armijo) line search on the convex energy. Once the residual is below
    /// `options.tolerance` it takes one more full Newton step if that lowers the residual
    /// further (to rounding level, typically 1e-15); it stops after `options.max_iterations`,
    /// or when the line search can no longer reduce the energy (reported as not converged if
    /// the tolerance was not reached).
    ///
    /// Fails with [`ConformalError::CountMismatch`] if `u0` is not #V long, with
    /// [`ConformalError::Linalg`] if the Hessian cannot be factored (non-finite lengths) and
    /// with [`ConformalError::InvalidArgument`] if a flip fails.
    pub fn solve(
        &self,
        u0: &[f64],
        options: &YamabeOptions,
    ) -> Result<YamabeSolution, ConformalError> {
        let n = self.vertex_count();
        if u0.len() != n {
            return Err(ConformalError::CountMismatch {
                what: "conformal factors",
                expected: n,
                found: u0.len(),
            });
        }
        let all: Vec<usize> = (0..n).collect();
        let mut flow = EnergyNewton::new(
            YamabeEnergy {
                tri: self.tri.clone(),
                target: &self.target,
                flips: options.flips,
                flip_count: 0,
            },
            &all,
            1e-4,
        );
        let ev = flow.problem.evaluate(u0)?;
        // The line search halves from 1 while the step is at least 1e-10 (34 trials); one step
        // past the tolerance takes the residual to the rounding level, which the layout's
        // closing error and the generators' accuracy follow.
        let mut newton_options = NewtonOptions::new(options.tolerance, options.max_iterations, 33)
            .reporting("hyperbolic newton");
        newton_options.polish = true;
        let run = newton(&mut flow, u0.to_vec(), ev, &all, &newton_options)?;
        let (u, report) = (run.x, run.report);
        let iterations = report.directions();
        let (history, energy_history) = (report.residual_history, report.energy_history);
        let (factorizations, symbolic) = (
            report.factorizations.numeric,
            report.factorizations.symbolic,
        );
        if let Some(v) = u.iter().position(|x| !x.is_finite()) {
            return Err(ConformalError::NonFiniteResult {
                method: "hyperbolic Yamabe flow",
                vertex: v,
            });
        }
        // A rejected trial may have left the triangulation flipped for another point.
        let ev = flow.problem.evaluate(&u)?;
        let (mut tri, flips) = (flow.problem.tri, flow.problem.flip_count);
        let residual = max_abs(&ev.gradient);
        let scaled = tri.scaled_lengths(&u, Geometry::Hyperbolic)?;
        tri.set_edge_lengths(&scaled)?;
        let delaunay = tri
            .is_delaunay(Geometry::Hyperbolic, 1e-10)
            .unwrap_or(false);
        Ok(YamabeSolution {
            lengths: scaled,
            triangulation: tri,
            u,
            residual,
            iterations,
            converged: residual < options.tolerance,
            factorizations,
            symbolic_factorizations: symbolic,
            flips,
            degenerate_faces: ev.degenerate_faces,
            delaunay,
            area: area_of(&ev.face_lengths),
            history,
            energy_history,
        })
    }
}

/// [`HyperbolicYamabe::solve`]'s energy for its Newton iteration ([`EnergyNewton`], Armijo
/// constant `1e-4`): flips before every evaluation, every conformal factor an unknown.
struct YamabeEnergy<'a> {
    tri: IntrinsicTriangulation,
    target: &'a [f64],
    flips: bool,
    flip_count: usize,
}

impl EnergyProblem for YamabeEnergy<'_> {
    type State = Evaluation;
    type Error = ConformalError;

    /// Flips to Delaunay for `u` when flips are on, then evaluates `u` (every point has an
    /// energy: a triangle that breaks the triangle inequality gets degenerate angles).
    fn evaluate(&mut self, u: &[f64]) -> Result<Evaluation, ConformalError> {
        if self.flips {
            self.flip_count += self
                .tri
                .flip_to_delaunay_conformal(FlipKind::HyperbolicPtolemy, u)?;
        }
        Ok(evaluate(&self.tri, u, self.target))
    }

    fn residual(&self, ev: &Evaluation) -> f64 {
        max_abs(&ev.gradient)
    }

    fn free_hessian(&self, ev: &Evaluation) -> Result<SparseMatrix, ConformalError> {
        hessian_of(&self.tri, ev)
    }
}

energy_state!(Evaluation);

/// Per face: scaled lengths, angles, energy term, the magnitude of its terms, degenerate.
type FaceTerms = ([f64; 3], [f64; 3], f64, f64, bool);

/// Energy and gradient at `u` on `tri` (unscaled lengths), face by face in parallel and summed
/// in face order (module documentation for the energy `F_t`).
fn evaluate(tri: &IntrinsicTriangulation, u: &[f64], target: &[f64]) -> Evaluation {
    let faces: Vec<FaceTerms> = (0..tri.face_count())
        .into_par_iter()
        .map(|f| {
            let t = tri.triangles()[f];
            let us = t.map(|v| u[v as usize]);
            let mut ls = [0.0; 3];
            let mut lambda = [0.0; 3];
            for c in 0..3 {
                let half = 0.5 * tri.halfedge_length(3 * f + c);
                let w = us[(c + 1) % 3] + us[(c + 2) % 3];
                // lambda~ = 2 log sinh(l / 2) + u_i + u_j, the Penner coordinate (BPS eq. 6.1).
                lambda[c] = 2.0 * half.sinh().ln() + w;
                ls[c] = 2.0 * ((0.5 * w).exp() * half.sinh()).asinh();
            }
            let theta = hyperbolic_angles(ls);
            let degenerate = theta.iter().any(|&x| !(x > 0.0 && x < PI));
            let (term, size) = face_energy(theta, lambda);
            (ls, theta, term, size, degenerate)
        })
        .collect();
    let n = u.len();
    let mut energy = 0.0;
    let mut size = 0.0;
    let mut gradient: Vec<f64> = target.iter().map(|&k| 2.0 * PI - k).collect();
    for (v, &x) in u.iter().enumerate() {
        let term = gradient[v] * x;
        energy += term;
        size += term.abs();
    }
    for (t, f) in tri.triangles().iter().zip(&faces) {
        energy -= f.2;
        size += f.3;
        for c in 0..3 {
            gradient[t[c] as usize] -= f.1[c];
        }
    }
    debug_assert_eq!(gradient.len(), n);
    let count = faces.len() as f64;
    Evaluation {
        energy,
        gradient,
        degenerate_faces: faces.iter().filter(|f| f.4).count(),
        face_lengths: faces.iter().map(|f| f.0).collect(),
        roundoff: 8.0 * f64::EPSILON * size * (1.0 + count.sqrt()),
    }
}

/// `F(lambda) = sum_c beta_c lambda_c - sum_c L(theta_c) - sum_c L(pi/2 - beta_c) - L(A / 2)`
/// for a triangle with angles `theta` and Penner coordinates `lambda` (`[c]` opposite corner
/// `c`), with `beta_c = (theta_{c+1} + theta_{c+2} - theta_c) / 2`, `A = pi - sum theta` and `L`
/// Milnor's Lobachevsky function (BPS section 6, the volume of the ideal prism over the
/// triangle); `dF / d lambda_c = beta_c`. Returns `F` and the sum of the magnitudes of its terms
/// (for the round-off bound).
fn face_energy(theta: [f64; 3], lambda: [f64; 3]) -> (f64, f64) {
    let mut value = 0.0;
    let mut size = 0.0;
    for c in 0..3 {
        let beta = 0.5 * (theta[(c + 1) % 3] + theta[(c + 2) % 3] - theta[c]);
        for x in [
            beta * lambda[c],
            -lobachevsky(theta[c]),
            -lobachevsky(0.5 * PI - beta),
        ] {
            value += x;
            size += x.abs();
        }
    }
    let x = -lobachevsky(0.5 * (PI - theta.iter().sum::<f64>()));
    (value + x, size + x.abs())
}

/// The Hessian at the point of `ev` on the triangulation `ev` was evaluated on.
fn hessian_of(
    tri: &IntrinsicTriangulation,
    ev: &Evaluation,
) -> Result<SparseMatrix, ConformalError> {
    Ok(assemble_face_blocks(
        tri.vertex_count(),
        tri.triangles(),
        |f| {
            let d = angle_derivatives(ev.face_lengths[f]);
            std::array::from_fn(|r| std::array::from_fn(|c| -d[r][c]))
        },
    )?)
}

fn area_of(face_lengths: &[[f64; 3]]) -> f64 {
    face_lengths
        .iter()
        .map(|&l| hyperbolic_triangle_area(l))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilateral_angles_match_the_closed_form() {
        for l in [1e-3, 0.3, 1.0, 3.0] {
            let a = hyperbolic_angles([l, l, l]);
            // (cosh^2 l - cosh l) / sinh^2 l simplifies to cosh l / (1 + cosh l): no cancellation.
            let c = l.cosh();
            let expected = (c / (1.0 + c)).acos();
            for x in a {
                assert!((x - expected).abs() < 1e-12, "{x} vs {expected}");
            }
        }
    }

    #[test]
    fn degenerate_triangle_has_a_straight_angle() {
        assert_eq!(hyperbolic_angles([1.0, 0.2, 0.3]), [PI, 0.0, 0.0]);
        assert_eq!(hyperbolic_triangle_area([1.0, 0.2, 0.3]), 0.0);
    }

    #[test]
    fn angle_length_derivatives_match_finite_differences() {
        let l = [0.7, 0.9, 1.1];
        let (Some(q), angles) = (sine_product(l), hyperbolic_angles(l)) else {
            panic!("the test triangle is not degenerate");
        };
        let h = 1e-6;
        for e in 0..3 {
            let mut lp = l;
            let mut lm = l;
            lp[e] += h;
            lm[e] -= h;
            let (ap, am) = (hyperbolic_angles(lp), hyperbolic_angles(lm));
            for c in 0..3 {
                let fd = (ap[c] - am[c]) / (2.0 * h);
                let own = l[c].sinh() / (2.0 * q);
                let exact = if e == c {
                    own
                } else {
                    -own * angles[3 - c - e].cos()
                };
                assert!(
                    (fd - exact).abs() < 1e-8,
                    "d theta_{c}/d l_{e}: {fd} vs {exact}"
                );
            }
        }
    }

    /// On four points of one hyperbolic circle the two triangulations of the quadrilateral have
    /// the same energy: no edge term is needed for continuity across Delaunay flips.
    #[test]
    fn energy_is_the_same_on_both_diagonals_of_an_inscribed_quadrilateral() {
        let dist = koebe_discrete::intrinsic::poincare_distance;
        for (radius, t) in [(0.5, [0.1, 1.9, 3.0, 4.4]), (0.9, [0.3, 1.2, 3.9, 5.0])] {
            let p = t.map(|a: f64| [0.05 + radius * a.cos(), -0.02 + radius * a.sin()]);
            let (k, i, l, j) = (p[0], p[1], p[2], p[3]);
            let sum = |faces: [[[f64; 2]; 3]; 2]| -> f64 {
                faces
                    .iter()
                    .map(|f| {
                        let l = [0, 1, 2].map(|c| dist(f[(c + 1) % 3], f[(c + 2) % 3]));
                        let lambda = l.map(|x| 2.0 * (0.5 * x).sinh().ln());
                        face_energy(hyperbolic_angles(l), lambda).0
                    })
                    .sum()
            };
            let before = sum([[k, i, j], [i, l, j]]);
            let after = sum([[k, i, l], [l, j, k]]);
            assert!((before - after).abs() < 1e-13, "{before} vs {after}");
            // Off the circle they differ.
            let q = [
                0.05 + 0.6 * radius * 3.0f64.cos(),
                -0.02 + 0.6 * radius * 3.0f64.sin(),
            ];
            let (b, a) = (sum([[k, i, j], [i, q, j]]), sum([[k, i, q], [q, j, k]]));
            assert!((b - a).abs() > 1e-4);
        }
    }
}
