//! Newton's method for the discrete Ricci energy of a circle pattern: radii with prescribed
//! curvature.

use super::angle_sums::compensated_sum;
use super::layout::{planar_layout, PackingLayout};
use super::pattern::{check_count, CirclePattern, FaceState};
use super::Background;
use crate::error::ConformalError;
use crate::newton::{newton, Direction, Factorizations, NewtonOptions, NewtonProblem, NewtonStop};
use koebe_linalg::{Cholesky, SparseMatrix, SymbolicCholesky, TripletBuilder};
use serde::Serialize;
use std::f64::consts::{PI, TAU};
use std::time::Instant;

/// Accepted steps shorter than this (relative to the Newton step) end the iteration as stalled.
const MIN_STEP: f64 = 1e-10;

/// Steps over which the residual must at least halve; if it does not, the iteration has stalled.
const STALL_STEPS: usize = 3;

/// How a circle packing flow ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Termination {
    /// The residual fell below the tolerance.
    Converged,
    /// The residual is within a hundred times [`CirclePackingReport::roundoff_floor`] and did
    /// not halve over three steps (or no step decreased it): the flow has reached what the
    /// floating-point evaluation of the curvatures resolves, above the tolerance.
    Stalled,
    /// The line search accepted only a step below `1e-10` of the Newton step (radii running
    /// off to zero: a target outside the reachable curvatures).
    ShortStep,
    /// No step along the Newton direction decreased the residual.
    NoDecrease,
    /// [`CirclePackingOptions::max_iterations`] steps were taken.
    IterationLimit,
}

/// What happens at the boundary vertices of a surface with boundary.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum BoundaryCondition {
    /// Boundary vertices get their target curvature (geodesic curvature `pi - angle sum`) like
    /// every other vertex.
    #[default]
    PrescribedCurvature,
    /// Boundary vertices keep their initial radii (a Dirichlet condition); their target
    /// curvatures are ignored.
    FixedRadii,
}

/// Options of [`circle_packing_flow`].
#[derive(Clone, Debug, PartialEq)]
pub struct CirclePackingOptions {
    /// Target curvature per vertex (#V, radians). `None`: `0` at interior vertices; at boundary
    /// vertices `2 pi chi / n_b` each in the Euclidean background (for a disk `2 pi / n_b`, the
    /// boundary of a convex polygon turning evenly) and `0` in the hyperbolic one.
    pub target_curvature: Option<Vec<f64>>,
    /// The boundary condition, default [`BoundaryCondition::PrescribedCurvature`].
    pub boundary: BoundaryCondition,
    /// The vertex whose radius is kept when nothing else fixes the scale (a Euclidean metric
    /// with every vertex's curvature prescribed is determined up to scale), default 0.
    pub pinned_vertex: usize,
    /// Stop when `max |K_i - K~_i|` over the vertices with a target is below this, default
    /// `1e-10`.
    pub tolerance: f64,
    /// Largest number of Newton steps, default 100.
    pub max_iterations: usize,
    /// Largest number of step halvings of one line search, default 60.
    pub max_halvings: usize,
    /// Largest change of a conformal variable in one step, default 2 (a radius changes by at
    /// most a factor `e^2`): a longer Newton step is shortened to this before the line search,
    /// which keeps the far-from-solution steps from running off to degenerate radii.
    pub max_step: f64,
}

impl Default for CirclePackingOptions {
    fn default() -> Self {
        Self {
            target_curvature: None,
            boundary: BoundaryCondition::PrescribedCurvature,
            pinned_vertex: 0,
            tolerance: 1e-10,
            max_iterations: 100,
            max_halvings: 60,
            max_step: 2.0,
        }
    }
}

/// How the Newton iteration went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CirclePackingReport {
    /// Whether the curvature residual fell below the tolerance.
    pub converged: bool,
    /// Why the iteration stopped.
    pub termination: Termination,
    /// Estimated round-off of the residual at the final metric, radians: when one radius is
    /// pinned, the computed `|sum_i (K_i - K~_i)|` (zero in exact arithmetic once the target's
    /// Gauss-Bonnet defect is spread, so what is left is the accumulated round-off of the
    /// curvatures, which Newton's method moves onto the pinned vertex), plus `8 eps 2 pi` for
    /// one vertex's angle sum. A residual far above it is not round-off.
    pub roundoff_floor: f64,
    /// The vertex where `|K_i - K~_i|` is largest at the end.
    pub worst_vertex: Option<usize>,
    /// Newton steps taken.
    pub iterations: usize,
    /// Final `max |K_i - K~_i|` over the vertices with a target, radians.
    pub curvature_residual: f64,
    /// The residual before each step and after the last one (`iterations + 1` values).
    pub residual_history: Vec<f64>,
    /// Step lengths accepted by the line search (1 is a full Newton step), one per step.
    pub step_lengths: Vec<f64>,
    /// Symbolic Cholesky factorizations (at most 1: the pattern is kept across steps).
    pub symbolic_factorizations: usize,
    /// Numeric Cholesky factorizations (one per step).
    pub numeric_factorizations: usize,
    /// Wall-clock seconds of the whole flow.
    pub seconds: f64,
}

/// The circle packing metric a flow ended with.
#[derive(Clone, Debug, PartialEq)]
pub struct CirclePacking {
    /// The background geometry.
    pub background: Background,
    /// Conformal variables, #V (`log r` or `log tanh(r / 2)`).
    pub u: Vec<f64>,
    /// Radii, #V (hyperbolic radii in the hyperbolic background).
    pub radii: Vec<f64>,
    /// Edge lengths, #E, in the order of [`CirclePattern::edge_vertices`].
    pub edge_lengths: Vec<f64>,
    /// Edge lengths per face, #F by 3, `[f][c]` opposite corner `c` (an intrinsic metric for
    /// layouts and other algorithms).
    pub face_lengths: Vec<[f64; 3]>,
    /// Curvature per vertex, #V.
    pub curvature: Vec<f64>,
    /// The target each vertex had (#V; for vertices with fixed radii, their final curvature).
    pub target_curvature: Vec<f64>,
    /// The planar layout (circle centres and radii) when the metric is Euclidean, the surface a
    /// topological disk and the flow converged; `None` otherwise.
    pub layout: Option<PackingLayout>,
    /// How the iteration went.
    pub report: CirclePackingReport,
}

/// Runs Newton's method on the discrete Ricci energy of `pattern` from the conformal variables
/// `initial_u` (#V) until the curvature reaches its target (Chow and Luo 2003; Jin,
/// Kim, Luo, Gu 2008; Zhang, Guo, Zeng, Luo, Yau, Gu 2014).
///
/// Signs: the energy `E(u) = integral of sum_i (K_i - K~_i) du_i` has gradient `K - K~` and Hessian
/// `dK/du` ([`CirclePattern::curvature_jacobian`]), positive semidefinite with the constants as
/// kernel in the Euclidean background and positive definite in the hyperbolic one (Chow and Luo
/// 2003 for Thurston patterns; Guo 2011 for inversive distances). The Ricci flow
/// `du/dt = K~ - K` is its gradient descent; a Newton step solves `(dK/du) delta = K~ - K` on the
/// free vertices (vertices with a target, less the pinned vertex when the scale is free). A step
/// longer than [`CirclePackingOptions::max_step`] is shortened to it; the line search then halves
/// the step until every triangle satisfies the triangle inequality (and every
/// hyperbolic radius is finite) and `|K - K~|_2` decreases by the Armijo factor `1 - 1e-4 t`,
/// which the Newton direction guarantees for small steps since `dK/du` is the Jacobian of the
/// residual. The symbolic Cholesky factorization is made once and every step refactors
/// numerically.
///
/// Fails with [`ConformalError::CountMismatch`] for arrays of the wrong length, with
/// [`ConformalError::InvalidVertex`] naming a vertex with a non-finite target (or one of
/// `2 pi` or more inside, `pi` or more on the boundary) or a pinned vertex out of range, with
/// [`ConformalError::GaussBonnetTarget`] when every vertex has a target and they sum to other than
/// `2 pi chi` (Euclidean, within `1e-9 (1 + sum |K~|)`) or to at most `2 pi chi` (hyperbolic),
/// with [`ConformalError::DegenerateFace`] naming a face whose initial lengths violate the
/// triangle inequality, and with [`ConformalError::Linalg`] if a Hessian is not positive definite
/// (possible for inversive distances far from the initial metric). A flow that stops without
/// reaching the tolerance (step limit, or no decrease along the Newton direction) is not an
/// error: see [`CirclePackingReport::converged`] and [`CirclePackingReport::termination`]. The
/// iteration also stops, unconverged, when the line search accepts only a step below `1e-10` of
/// the Newton step: the signature of a target outside the reachable curvatures (Thurston's and
/// Marden-Rodin's conditions), where some radii run off to zero; and, as
/// [`Termination::Stalled`], when the residual is within a hundred times the round-off floor
/// the data show ([`CirclePackingReport::roundoff_floor`]) and stops decreasing.
///
/// Round-off: when a radius is pinned, Newton's method drives every other vertex's computed
/// curvature to its target, so the pinned vertex gets, by Gauss-Bonnet, the sum of all their
/// rounding errors. Each triangle's angles are therefore closed to a sum of `pi` and the angle
/// sums are accumulated with compensation; on a 500k-vertex lattice this lowers what reaches
/// the pinned vertex from about `1e-10` to the round-off of a few angle sums.
pub fn circle_packing_flow(
    pattern: &CirclePattern,
    initial_u: &[f64],
    options: &CirclePackingOptions,
) -> Result<CirclePacking, ConformalError> {
    let start = Instant::now();
    let n = pattern.vertex_count;
    check_count("conformal variables (one per vertex)", n, initial_u.len())?;
    let target = targets(pattern, options)?;
    let has_target: Vec<bool> = (0..n)
        .map(|v| !(pattern.boundary[v] && options.boundary == BoundaryCondition::FixedRadii))
        .collect();
    check_gauss_bonnet(pattern, &target, &has_target)?;
    let pin = scale_pin(pattern, &has_target, options.pinned_vertex)?;
    // With a pinned radius the reduced system only sees the targets of the other vertices;
    // their Gauss-Bonnet defect (at most 1e-9 relative, allowed by the check) is spread evenly
    // so that it does not all land on the pinned vertex. Residuals are against the targets as
    // given.
    let mut solve_target = target.clone();
    if pin.is_some() && n > 0 {
        let defect =
            compensated_sum(target.iter().copied()) - TAU * pattern.euler_characteristic as f64;
        solve_target
            .iter_mut()
            .for_each(|t| *t -= defect / n as f64);
    }
    let free: Vec<bool> = (0..n).map(|v| has_target[v] && Some(v) != pin).collect();
    let system = NewtonSystem::new(pattern, &free)?;
    let u = initial_u.to_vec();
    if let Some(v) = u.iter().position(|x| !x.is_finite()) {
        return Err(ConformalError::InvalidVertex {
            vertex: v,
            role: "a circle centre",
            reason: format!("its conformal variable {} is not finite", u[v]),
        });
    }
    let mut flow = PackingNewton {
        pattern,
        target: &target,
        has_target: &has_target,
        solve_target: &solve_target,
        pinned: pin.is_some(),
        tolerance: options.tolerance,
        max_step: options.max_step,
        system,
    };
    let radii = pattern.radii(&u);
    let face = pattern
        .face_state(&radii)
        .map_err(|face| ConformalError::DegenerateFace { face })?;
    let start_state = flow.state(radii, face);
    let mut newton_options = NewtonOptions::new(
        options.tolerance,
        options.max_iterations,
        options.max_halvings,
    );
    newton_options.min_step = MIN_STEP;
    let free_vertices = flow.system.free_vertices.clone();
    let run = newton(&mut flow, u, start_state, &free_vertices, &newton_options)?;
    let (u, newton_report) = (run.x, run.report);
    let PackState {
        radii,
        face: state,
        curvature,
        norms: residual,
    } = run.state;
    // No decrease along the Newton direction, or only by a negligible step: the target is out
    // of reach (radii running off to zero or infinity) or rounding dominates. At the round-off
    // floor no step can decrease the residual reliably: a stall there, not a failure of the
    // direction.
    let at_floor = residual.max < 100.0 * flow.floor(&curvature);
    let termination = match newton_report.stop {
        Some(NewtonStop::Converged) => Termination::Converged,
        Some(NewtonStop::Stalled) => Termination::Stalled,
        Some(NewtonStop::NoDecrease | NewtonStop::ShortStep) if at_floor => Termination::Stalled,
        Some(NewtonStop::NoDecrease) => Termination::NoDecrease,
        Some(NewtonStop::ShortStep) => Termination::ShortStep,
        Some(NewtonStop::IterationLimit) | None => Termination::IterationLimit,
    };
    let worst_vertex = (0..n).filter(|&v| has_target[v]).max_by(|&a, &b| {
        (curvature[a] - target[a])
            .abs()
            .total_cmp(&(curvature[b] - target[b]).abs())
    });
    let mut report = CirclePackingReport {
        converged: residual.max < options.tolerance,
        termination,
        roundoff_floor: flow.floor(&curvature),
        worst_vertex,
        iterations: newton_report.iterations,
        curvature_residual: residual.max,
        residual_history: newton_report.residual_history,
        step_lengths: newton_report.step_lengths,
        symbolic_factorizations: newton_report.factorizations.symbolic,
        numeric_factorizations: newton_report.factorizations.numeric,
        seconds: 0.0,
    };
    let edge_lengths = pattern.lengths_of_radii(&radii);
    let target_curvature = (0..n)
        .map(|v| {
            if has_target[v] {
                target[v]
            } else {
                curvature[v]
            }
        })
        .collect();
    let topology = &pattern.topology;
    let layout = if pattern.background == Background::Euclidean
        && report.converged
        && topology.genus == Some(0)
        && topology.boundary_loops.len() == 1
    {
        Some(planar_layout(pattern, &state.lengths, &radii)?)
    } else {
        None
    };
    report.seconds = start.elapsed().as_secs_f64();
    Ok(CirclePacking {
        background: pattern.background,
        u,
        radii,
        edge_lengths,
        face_lengths: state.lengths,
        curvature,
        target_curvature,
        layout,
        report,
    })
}

/// The target curvatures: given, or the defaults of [`CirclePackingOptions::target_curvature`].
fn targets(
    pattern: &CirclePattern,
    options: &CirclePackingOptions,
) -> Result<Vec<f64>, ConformalError> {
    let n = pattern.vertex_count;
    let target = match &options.target_curvature {
        Some(t) => {
            check_count("target curvatures (one per vertex)", n, t.len())?;
            t.clone()
        }
        None => {
            let boundary_count = pattern.boundary.iter().filter(|&&b| b).count();
            let per_boundary = match pattern.background {
                Background::Euclidean if boundary_count > 0 => {
                    TAU * pattern.euler_characteristic as f64 / boundary_count as f64
                }
                _ => 0.0,
            };
            pattern
                .boundary
                .iter()
                .map(|&b| if b { per_boundary } else { 0.0 })
                .collect()
        }
    };
    for (v, &k) in target.iter().enumerate() {
        let limit = if pattern.boundary[v] { PI } else { TAU };
        let ignored = pattern.boundary[v] && options.boundary == BoundaryCondition::FixedRadii;
        if !(ignored || k.is_finite() && k < limit) {
            return Err(ConformalError::InvalidVertex {
                vertex: v,
                role: "a vertex with a target curvature",
                reason: format!(
                    "its target {k} is not finite and below {} (the angle sum would not be positive)",
                    if pattern.boundary[v] { "pi" } else { "2 pi" }
                ),
            });
        }
    }
    Ok(target)
}

/// Gauss-Bonnet for targets on every vertex: Euclidean `sum K~ = 2 pi chi`, hyperbolic
/// `sum K~ - 2 pi chi` = area `> 0`.
fn check_gauss_bonnet(
    pattern: &CirclePattern,
    target: &[f64],
    has_target: &[bool],
) -> Result<(), ConformalError> {
    if has_target.iter().any(|&h| !h) {
        return Ok(());
    }
    let total: f64 = target.iter().sum();
    let expected = TAU * pattern.euler_characteristic as f64;
    match pattern.background {
        Background::Euclidean => {
            let scale: f64 = 1.0 + target.iter().map(|k| k.abs()).sum::<f64>();
            if (total - expected).abs() > 1e-9 * scale {
                return Err(ConformalError::GaussBonnetTarget {
                    total,
                    expected,
                    background: "a Euclidean metric",
                    relation: "exactly",
                });
            }
        }
        Background::Hyperbolic => {
            if total <= expected {
                return Err(ConformalError::GaussBonnetTarget {
                    total,
                    expected,
                    background: "a hyperbolic metric",
                    relation: "more than",
                });
            }
        }
    }
    Ok(())
}

/// The vertex whose variable is held to fix the scale: needed in the Euclidean background when
/// no vertex has a fixed radius.
fn scale_pin(
    pattern: &CirclePattern,
    has_target: &[bool],
    pinned: usize,
) -> Result<Option<usize>, ConformalError> {
    if pattern.background != Background::Euclidean || has_target.iter().any(|&h| !h) {
        return Ok(None);
    }
    if pinned >= pattern.vertex_count {
        return Err(ConformalError::InvalidVertex {
            vertex: pinned,
            role: "pinned vertex",
            reason: format!("the mesh has {} vertices", pattern.vertex_count),
        });
    }
    Ok(Some(pinned))
}

#[derive(Clone, Copy, Debug)]
struct Residual {
    max: f64,
    l2: f64,
}

fn residual_norms(curvature: &[f64], target: &[f64], has_target: &[bool]) -> Residual {
    let mut r = Residual { max: 0.0, l2: 0.0 };
    for ((&k, &t), &h) in curvature.iter().zip(target).zip(has_target) {
        if h {
            let d = k - t;
            r.max = r.max.max(d.abs());
            r.l2 += d * d;
        }
    }
    if r.max.is_nan() {
        r.max = f64::INFINITY;
    }
    r.l2 = r.l2.sqrt();
    r
}

/// One evaluation of a packing: radii, face state, curvatures and the residual norms.
struct PackState {
    radii: Vec<f64>,
    face: FaceState,
    curvature: Vec<f64>,
    norms: Residual,
}

/// [`circle_packing_flow`]'s Newton iteration: the residual's L2 norm decreasing by the Armijo
/// factor `1 - 1e-4 t` (or the tolerance reached), the step capped at
/// [`CirclePackingOptions::max_step`], stalled when the residual stops halving near the
/// round-off floor.
struct PackingNewton<'a> {
    pattern: &'a CirclePattern,
    /// The targets as given (for the residual).
    target: &'a [f64],
    has_target: &'a [bool],
    /// The targets the reduced system solves for (Gauss-Bonnet defect spread).
    solve_target: &'a [f64],
    /// Whether a radius is pinned.
    pinned: bool,
    tolerance: f64,
    max_step: f64,
    system: NewtonSystem,
}

impl PackingNewton<'_> {
    fn state(&self, radii: Vec<f64>, face: FaceState) -> PackState {
        let curvature = self.pattern.curvatures_of(&face);
        let norms = residual_norms(&curvature, self.target, self.has_target);
        PackState {
            radii,
            face,
            curvature,
            norms,
        }
    }

    /// [`CirclePackingReport::roundoff_floor`] at `curvature`.
    fn floor(&self, curvature: &[f64]) -> f64 {
        let one_vertex = 8.0 * f64::EPSILON * TAU;
        if self.pinned {
            let n = self.solve_target.len();
            let total = compensated_sum((0..n).map(|v| curvature[v] - self.solve_target[v]));
            total.abs() + one_vertex
        } else {
            one_vertex
        }
    }
}

impl NewtonProblem for PackingNewton<'_> {
    type State = PackState;
    type Error = ConformalError;

    fn evaluate(&mut self, u: &[f64]) -> Result<Option<PackState>, ConformalError> {
        let radii = self.pattern.radii(u);
        Ok(self
            .pattern
            .face_state(&radii)
            .ok()
            .map(|face| self.state(radii, face)))
    }

    fn residual(&self, state: &PackState) -> f64 {
        state.norms.max
    }

    fn direction(
        &mut self,
        _u: &[f64],
        state: &PackState,
        factorizations: &mut Factorizations,
    ) -> Result<Direction, ConformalError> {
        let rhs: Vec<f64> = self
            .system
            .free_vertices
            .iter()
            .map(|&v| self.solve_target[v] - state.curvature[v])
            .collect();
        let step = self.system.solve(
            self.pattern,
            &state.radii,
            &state.face,
            &rhs,
            factorizations,
        )?;
        Ok(Direction { step, slope: 0.0 })
    }

    fn sufficient_decrease(&self, current: &PackState, trial: &PackState, t: f64, _: f64) -> bool {
        trial.norms.max < self.tolerance || trial.norms.l2 <= (1.0 - 1e-4 * t) * current.norms.l2
    }

    fn first_step(&self, step: &[f64]) -> f64 {
        let longest = step.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        if longest > self.max_step {
            self.max_step / longest
        } else {
            1.0
        }
    }

    /// No halving of the residual over the last [`STALL_STEPS`] steps, at a residual within a
    /// hundred times the round-off the data show.
    fn stalled(&self, state: &PackState, h: &[f64]) -> bool {
        h.len() > STALL_STEPS
            && h[h.len() - 1] > 0.5 * h[h.len() - 1 - STALL_STEPS]
            && state.norms.max < 100.0 * self.floor(&state.curvature)
    }
}

/// The reduced Newton matrix on the free vertices: its pattern, where each face's 3 by 3 block
/// lands in the value array, and the Cholesky factorization kept across steps.
struct NewtonSystem {
    free_vertices: Vec<usize>,
    matrix: SparseMatrix,
    /// Per face, the value slot of block entry `(a, b)`, `usize::MAX` if a corner is not free.
    slots: Vec<[usize; 9]>,
    /// The factorization of the last step; its symbolic part is made at the first step.
    factor: Option<Cholesky>,
}

impl NewtonSystem {
    fn new(pattern: &CirclePattern, free: &[bool]) -> Result<Self, ConformalError> {
        let free_vertices: Vec<usize> = (0..free.len()).filter(|&v| free[v]).collect();
        let mut index = vec![usize::MAX; free.len()];
        for (k, &v) in free_vertices.iter().enumerate() {
            index[v] = k;
        }
        let m = free_vertices.len();
        let mut builder = TripletBuilder::with_capacity(m, m, 9 * pattern.triangles.len());
        for t in &pattern.triangles {
            for a in t {
                for b in t {
                    let (i, j) = (index[*a as usize], index[*b as usize]);
                    if i != usize::MAX && j != usize::MAX {
                        builder.push(i, j, 0.0);
                    }
                }
            }
        }
        let matrix = builder.build()?;
        let col_ptr = matrix.symbolic().col_ptr();
        let row_idx = matrix.symbolic().row_idx();
        let slot = |i: usize, j: usize| -> usize {
            let rows = &row_idx[col_ptr[j]..col_ptr[j + 1]];
            match rows.binary_search(&i) {
                Ok(p) => col_ptr[j] + p,
                Err(_) => usize::MAX,
            }
        };
        let slots = pattern
            .triangles
            .iter()
            .map(|t| {
                let mut s = [usize::MAX; 9];
                for a in 0..3 {
                    for b in 0..3 {
                        let (i, j) = (index[t[a] as usize], index[t[b] as usize]);
                        if i != usize::MAX && j != usize::MAX {
                            s[3 * a + b] = slot(i, j);
                        }
                    }
                }
                s
            })
            .collect();
        Ok(Self {
            free_vertices,
            matrix,
            slots,
            factor: None,
        })
    }

    /// Assembles `dK/du` on the free vertices at the metric `state`, factors it (symbolic part
    /// once) and solves for `rhs`.
    fn solve(
        &mut self,
        pattern: &CirclePattern,
        radii: &[f64],
        state: &FaceState,
        rhs: &[f64],
        factorizations: &mut Factorizations,
    ) -> Result<Vec<f64>, ConformalError> {
        if self.free_vertices.is_empty() {
            return Ok(Vec::new());
        }
        let blocks = pattern.face_jacobians(radii, state);
        let values = self.matrix.val_mut();
        values.iter_mut().for_each(|v| *v = 0.0);
        for (s, b) in self.slots.iter().zip(&blocks) {
            for (k, &p) in s.iter().enumerate() {
                if p != usize::MAX {
                    values[p] += b[k / 3][k % 3];
                }
            }
        }
        let x = match &mut self.factor {
            Some(factor) => {
                factor.refactor(&self.matrix)?;
                factor.solve(rhs)
            }
            None => {
                let symbolic = SymbolicCholesky::new(&self.matrix)?;
                factorizations.symbolic += 1;
                let factor = Cholesky::with_symbolic(&symbolic, &self.matrix)?;
                let x = factor.solve(rhs);
                self.factor = Some(factor);
                x
            }
        };
        factorizations.numeric += 1;
        Ok(x)
    }
}
