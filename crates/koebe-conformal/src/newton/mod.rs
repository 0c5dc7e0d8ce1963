//! One damped Newton driver for the curvature flows: CETM and its spherical polish, the
//! hyperbolic Yamabe flow and circle packing (Nocedal and Wright, *Numerical Optimization*,
//! 2nd ed., 2006, Algorithm 3.1 with Newton directions).
//!
//! A flow says what its unknowns mean through [`NewtonProblem`]: how to evaluate a point, the
//! residual it stops on, the Newton direction there and its sufficient-decrease test (Armijo on a
//! convex energy, or a decrease of a residual norm). [`newton`] runs the loop they share: stop at
//! the tolerance or the iteration limit (or when the problem says it has stalled), compute the
//! direction, back-track from the first step by halving until the test holds (a point the
//! problem cannot evaluate counts as a failed trial), take the step, record it and report
//! progress. Every flow gets the same [`NewtonReport`]: why it stopped, the residual and energy
//! histories, the accepted step lengths and the factorizations.
//!
//! A convex energy with a Hessian (CETM, the hyperbolic Yamabe flow) implements the smaller
//! [`EnergyProblem`] instead: [`EnergyNewton`] supplies its direction (the Hessian's factorization
//! kept across steps), its energy record and its Armijo test.

mod energy;

pub(crate) use energy::energy_state;
pub use energy::{EnergyNewton, EnergyProblem, EnergyState};

use crate::progress;
use koebe_linalg::{Cholesky, LinalgError, SparseMatrix};
use serde::Serialize;

/// Why a Newton iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum NewtonStop {
    /// The residual fell below the tolerance.
    Converged,
    /// The problem found the iteration stalled ([`NewtonProblem::stalled`]): the residual no
    /// longer decreases, above the tolerance.
    Stalled,
    /// The line search accepted only a step below [`NewtonOptions::min_step`] that does not
    /// reach the tolerance; the step was not taken.
    ShortStep,
    /// No step along the Newton direction passed the sufficient-decrease test.
    NoDecrease,
    /// [`NewtonOptions::max_iterations`] steps were taken.
    IterationLimit,
}

/// Options of [`newton`].
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Stop when [`NewtonProblem::residual`] is below this.
    pub tolerance: f64,
    /// Newton steps at most.
    pub max_iterations: usize,
    /// Halvings of the step at most in one line search (`max_halvings + 1` trials).
    pub max_halvings: usize,
    /// An accepted step shorter than this (relative to the Newton step) that does not reach the
    /// tolerance ends the iteration with [`NewtonStop::ShortStep`] instead of being taken (0:
    /// every accepted step is taken).
    pub min_step: f64,
    /// Once the residual is below the tolerance, try one more full step and keep it if it
    /// lowers the residual (Newton's quadratic convergence then reaches the rounding level).
    pub polish: bool,
    /// The stage named in the progress reports after every step (`None`: no reports).
    pub stage: Option<&'static str>,
}

impl NewtonOptions {
    /// `tolerance` and `max_iterations` with `max_halvings` halvings, no minimum step, no
    /// polishing step and no progress reports.
    pub fn new(tolerance: f64, max_iterations: usize, max_halvings: usize) -> Self {
        Self {
            tolerance,
            max_iterations,
            max_halvings,
            min_step: 0.0,
            polish: false,
            stage: None,
        }
    }

    /// These options with progress reports under `stage`.
    pub fn reporting(mut self, stage: &'static str) -> Self {
        self.stage = Some(stage);
        self
    }
}

/// How a Newton iteration went: the one convergence report of the flows.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct NewtonReport {
    /// Why it stopped (`None` only before the first check).
    pub stop: Option<NewtonStop>,
    /// Steps taken (accepted by the line search).
    pub iterations: usize,
    /// The residual at the start and after every step (`iterations + 1` values).
    pub residual_history: Vec<f64>,
    /// The energy at the start and after every step, for a problem with an energy
    /// ([`NewtonProblem::energy`]); empty otherwise.
    pub energy_history: Vec<f64>,
    /// The accepted step lengths (1 is a full Newton step), one per step.
    pub step_lengths: Vec<f64>,
    /// The factorizations the directions needed.
    pub factorizations: Factorizations,
}

impl NewtonReport {
    /// The residual at the end.
    pub fn residual(&self) -> f64 {
        self.residual_history.last().copied().unwrap_or(f64::NAN)
    }

    /// Steps taken, and the last direction too when its line search found no decrease (the
    /// count the hyperbolic and spherical flows report).
    pub fn directions(&self) -> usize {
        self.iterations + usize::from(self.stop == Some(NewtonStop::NoDecrease))
    }
}

/// Symbolic and numeric factorizations counted by the directions of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Factorizations {
    /// Symbolic analyses (one per change of the matrix's pattern).
    pub symbolic: usize,
    /// Numeric factorizations (one per direction).
    pub numeric: usize,
}

/// A Newton direction: the step for the free unknowns, and the directional derivative of the
/// merit function along it (`g . d`, for an Armijo test; 0 where the test does not use it).
#[derive(Clone, Debug, PartialEq)]
pub struct Direction {
    /// The step, one value per free unknown, in the order of the `free` list given to
    /// [`newton`].
    pub step: Vec<f64>,
    /// `g . d` at the current point.
    pub slope: f64,
}

/// What a flow tells [`newton`] about its unknowns.
pub trait NewtonProblem {
    /// What an evaluation keeps: values, gradient, what the direction needs.
    type State;
    /// The flow's error.
    type Error;

    /// Evaluates the point `x` (all unknowns); `Ok(None)` for a point outside the domain (a
    /// failed trial of the line search).
    fn evaluate(&mut self, x: &[f64]) -> Result<Option<Self::State>, Self::Error>;

    /// The residual the iteration stops on (compared with [`NewtonOptions::tolerance`]).
    fn residual(&self, state: &Self::State) -> f64;

    /// The energy at `state`, recorded in [`NewtonReport::energy_history`] (`None`: no energy).
    fn energy(&self, _state: &Self::State) -> Option<f64> {
        None
    }

    /// The Newton direction at `x` (evaluated to `state`), counting the factorizations it
    /// needs in `factorizations`.
    fn direction(
        &mut self,
        x: &[f64],
        state: &Self::State,
        factorizations: &mut Factorizations,
    ) -> Result<Direction, Self::Error>;

    /// Whether the trial `trial` at step length `t` along a direction of slope `slope` decreases
    /// the merit function enough from `current`.
    fn sufficient_decrease(
        &self,
        current: &Self::State,
        trial: &Self::State,
        t: f64,
        slope: f64,
    ) -> bool;

    /// The first step length of the line search along `step` (1: the full Newton step).
    fn first_step(&self, _step: &[f64]) -> f64 {
        1.0
    }

    /// Whether the iteration has stalled at `state`, given the residuals so far.
    fn stalled(&self, _state: &Self::State, _residual_history: &[f64]) -> bool {
        false
    }
}

/// Where [`newton`] ended: the unknowns, their evaluation and the report.
#[derive(Clone, Debug)]
pub struct NewtonRun<S> {
    /// All unknowns at the end.
    pub x: Vec<f64>,
    /// Their evaluation.
    pub state: S,
    /// How the iteration went.
    pub report: NewtonReport,
}

/// Damped Newton iteration on `problem` from `x0` (evaluated to `state0`), moving the unknowns
/// listed in `free` (the others keep their values); see the module documentation.
///
/// A step `x + t d` updates the free unknowns only. The line search tries
/// [`NewtonProblem::first_step`] and then halves, at most [`NewtonOptions::max_halvings`]
/// times; the polishing step of [`NewtonOptions::polish`] is tried once, at full length, and
/// kept only if it lowers the residual. Stopping is not an error: [`NewtonReport::stop`] says
/// why. Fails only with the problem's own errors.
pub fn newton<P: NewtonProblem>(
    problem: &mut P,
    x0: Vec<f64>,
    state0: P::State,
    free: &[usize],
    options: &NewtonOptions,
) -> Result<NewtonRun<P::State>, P::Error> {
    let mut x = x0;
    let mut state = state0;
    let mut report = NewtonReport::default();
    let mut residual = problem.residual(&state);
    report.residual_history.push(residual);
    report.energy_history.extend(problem.energy(&state));
    let mut polished = false;
    loop {
        let polishing = residual < options.tolerance;
        if polishing && (!options.polish || polished) {
            report.stop = Some(NewtonStop::Converged);
            break;
        }
        if report.iterations >= options.max_iterations {
            report.stop = Some(NewtonStop::IterationLimit);
            break;
        }
        if problem.stalled(&state, &report.residual_history) {
            report.stop = Some(NewtonStop::Stalled);
            break;
        }
        polished |= polishing;
        let direction = problem.direction(&x, &state, &mut report.factorizations)?;
        let (mut t, halvings) = if polishing {
            (1.0, 0)
        } else {
            (problem.first_step(&direction.step), options.max_halvings)
        };
        let mut accepted = None;
        for _ in 0..=halvings {
            let mut trial = x.clone();
            for (&v, d) in free.iter().zip(&direction.step) {
                trial[v] += t * d;
            }
            if let Some(s) = problem.evaluate(&trial)? {
                let ok = if polishing {
                    problem.residual(&s) < residual
                } else {
                    problem.sufficient_decrease(&state, &s, t, direction.slope)
                };
                if ok {
                    accepted = Some((trial, s));
                    break;
                }
            }
            t *= 0.5;
        }
        let Some((next_x, next_state)) = accepted else {
            report.stop = Some(NewtonStop::NoDecrease);
            break;
        };
        let next_residual = problem.residual(&next_state);
        if t < options.min_step && next_residual >= options.tolerance {
            report.stop = Some(NewtonStop::ShortStep);
            break;
        }
        x = next_x;
        state = next_state;
        residual = next_residual;
        report.iterations += 1;
        report.step_lengths.push(t);
        report.residual_history.push(residual);
        report.energy_history.extend(problem.energy(&state));
        if let Some(stage) = options.stage {
            progress::report(
                stage,
                progress::convergence(report.residual_history[0], residual, options.tolerance),
            );
        }
    }
    Ok(NewtonRun { x, state, report })
}

/// The Newton direction `H d = -g` of an energy with gradient `gradient` (all unknowns) and
/// Hessian `hessian` on the unknowns `free` (`hessian` is the free block, in that order), with
/// its slope `g . d`; the factorization is kept in `kept`.
///
/// Fails with the [`LinalgError`] of a Hessian that is not positive definite.
pub fn energy_direction(
    hessian: &SparseMatrix,
    gradient: &[f64],
    free: &[usize],
    kept: &mut KeptCholesky,
    factorizations: &mut Factorizations,
) -> Result<Direction, LinalgError> {
    let rhs: Vec<f64> = free.iter().map(|&v| -gradient[v]).collect();
    let step = kept.solve(hessian, &rhs, factorizations)?;
    let slope = free.iter().zip(&step).map(|(&v, d)| gradient[v] * d).sum();
    Ok(Direction { step, slope })
}

/// Armijo's sufficient decrease of an energy evaluated with round-off `roundoff` (the larger of
/// the two evaluations' bounds): `E(x + t d) <= E(x) + c t (g . d) + roundoff`, so that a step
/// is not refused for a rise the evaluation cannot resolve.
pub fn armijo(energy: f64, trial_energy: f64, roundoff: f64, c: f64, t: f64, slope: f64) -> bool {
    trial_energy <= energy + c * t * slope + roundoff
}

/// A Cholesky factorization kept across Newton steps: refactored in place while the matrix
/// keeps its sparsity pattern, analysed again when the pattern changes (after flips).
#[derive(Clone, Debug, Default)]
pub struct KeptCholesky {
    factor: Option<Cholesky>,
}

impl KeptCholesky {
    /// No factorization yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Factors `matrix` (reusing the symbolic analysis when the pattern is unchanged), counting
    /// in `factorizations`, and solves `matrix x = rhs`.
    ///
    /// Fails with the [`LinalgError`] of a matrix that is not positive definite.
    pub fn solve(
        &mut self,
        matrix: &SparseMatrix,
        rhs: &[f64],
        factorizations: &mut Factorizations,
    ) -> Result<Vec<f64>, LinalgError> {
        let factor = match self.factor.take() {
            Some(mut c) if c.symbolic().matches_pattern(matrix) => {
                c.refactor(matrix)?;
                c
            }
            _ => {
                factorizations.symbolic += 1;
                Cholesky::new(matrix)?
            }
        };
        factorizations.numeric += 1;
        let x = factor.solve(rhs);
        self.factor = Some(factor);
        Ok(x)
    }
}

/// `max_i |x_i|`, NaN from the first NaN entry on (a residual that must not pass for small).
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, &v| {
        if m.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            m.max(v.abs())
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use koebe_linalg::TripletBuilder;

    /// `E(x) = sum_i (e^{x_i} - a_i x_i)`: convex, gradient `e^x - a`, minimum at `x = ln a`;
    /// the direction is the diagonal Newton step. `accept` overrides the Armijo test.
    struct Exponential {
        a: Vec<f64>,
        accept: Option<bool>,
        stall_below: f64,
    }

    struct Point {
        energy: f64,
        gradient: Vec<f64>,
        hessian: Vec<f64>,
        roundoff: f64,
    }

    impl NewtonProblem for Exponential {
        type State = Point;
        type Error = ();

        fn evaluate(&mut self, x: &[f64]) -> Result<Option<Point>, ()> {
            let e: Vec<f64> = x.iter().map(|v| v.exp()).collect();
            Ok(Some(Point {
                energy: e
                    .iter()
                    .zip(&self.a)
                    .zip(x)
                    .map(|((e, a), x)| e - a * x)
                    .sum(),
                gradient: e.iter().zip(&self.a).map(|(e, a)| e - a).collect(),
                hessian: e,
                roundoff: 0.0,
            }))
        }

        fn residual(&self, p: &Point) -> f64 {
            max_abs(&p.gradient)
        }

        fn energy(&self, p: &Point) -> Option<f64> {
            Some(p.energy)
        }

        fn direction(
            &mut self,
            _x: &[f64],
            p: &Point,
            factorizations: &mut Factorizations,
        ) -> Result<Direction, ()> {
            factorizations.numeric += 1;
            let step: Vec<f64> = p
                .gradient
                .iter()
                .zip(&p.hessian)
                .map(|(g, h)| -g / h)
                .collect();
            let slope = p.gradient.iter().zip(&step).map(|(g, d)| g * d).sum();
            Ok(Direction { step, slope })
        }

        fn sufficient_decrease(&self, p: &Point, trial: &Point, t: f64, slope: f64) -> bool {
            self.accept
                .unwrap_or_else(|| armijo(p.energy, trial.energy, 0.0, 1e-4, t, slope))
        }

        fn stalled(&self, p: &Point, _history: &[f64]) -> bool {
            self.residual(p) < self.stall_below
        }
    }

    fn run(
        a: &[f64],
        accept: Option<bool>,
        free: &[usize],
        options: &NewtonOptions,
    ) -> NewtonRun<Point> {
        let mut problem = Exponential {
            a: a.to_vec(),
            accept,
            stall_below: 0.0,
        };
        let x0 = vec![0.0; a.len()];
        let p0 = problem.evaluate(&x0).unwrap().unwrap();
        newton(&mut problem, x0, p0, free, options).unwrap()
    }

    #[test]
    fn converges_quadratically_to_the_minimum_moving_only_the_free_unknowns() {
        let options = NewtonOptions::new(1e-12, 50, 30);
        let r = run(&[5.0, 0.2, 1.0], None, &[0, 1], &options);
        let h = &r.report.residual_history;
        assert_eq!(r.report.stop, Some(NewtonStop::Converged), "{h:?}");
        assert!(r.report.residual() < 1e-12, "{h:?}");
        assert!((r.x[0] - 5f64.ln()).abs() < 1e-11 && (r.x[1] - 0.2f64.ln()).abs() < 1e-10);
        assert_eq!(r.x[2], 0.0, "a fixed unknown keeps its value");
        assert_eq!(h.len(), r.report.iterations + 1);
        assert_eq!(r.report.step_lengths.len(), r.report.iterations);
        assert_eq!(r.report.factorizations.numeric, r.report.iterations);
        // The energy never increases, and the residual converges quadratically once
        // close (each at most a small multiple of the previous one squared).
        let e = &r.report.energy_history;
        assert!(e.windows(2).all(|w| w[1] <= w[0]), "{e:?}");
        for w in h.windows(2).filter(|w| w[0] < 1e-2 && w[0] > 1e-9) {
            assert!(w[1] < 10.0 * w[0] * w[0], "{h:?}");
        }
        // From x = 0 the full step to a = 5 overshoots; the line search shortens it.
        assert!(r.report.step_lengths.iter().any(|&t| t < 1.0));
    }

    #[test]
    fn stops_at_the_iteration_limit_and_on_a_failed_line_search() {
        let limited = run(&[5.0], None, &[0], &NewtonOptions::new(1e-12, 2, 30));
        assert_eq!(limited.report.stop, Some(NewtonStop::IterationLimit));
        assert_eq!(limited.report.iterations, 2);
        assert_eq!(limited.report.directions(), 2);
        let refused = run(&[5.0], Some(false), &[0], &NewtonOptions::new(1e-12, 50, 3));
        assert_eq!(refused.report.stop, Some(NewtonStop::NoDecrease));
        assert_eq!(refused.report.iterations, 0);
        assert_eq!(refused.report.directions(), 1);
        assert_eq!(refused.x, vec![0.0], "no step is taken");
    }

    #[test]
    fn a_short_step_is_refused_and_the_polishing_step_lowers_the_residual() {
        // Every trial accepted, but a first step below the minimum ends the iteration.
        let mut options = NewtonOptions::new(1e-12, 50, 30);
        options.min_step = 2.0;
        let short = run(&[5.0], Some(true), &[0], &options);
        assert_eq!(short.report.stop, Some(NewtonStop::ShortStep));
        assert_eq!((short.report.iterations, short.x[0]), (0, 0.0));
        // With a loose tolerance the polishing step goes on past it.
        let loose = NewtonOptions::new(1e-3, 50, 30);
        let plain = run(&[5.0], None, &[0], &loose);
        let mut polish = loose.clone();
        polish.polish = true;
        let polished = run(&[5.0], None, &[0], &polish);
        assert_eq!(polished.report.iterations, plain.report.iterations + 1);
        assert!(polished.report.residual() < plain.report.residual());
        assert_eq!(*polished.report.step_lengths.last().unwrap(), 1.0);
    }

    #[test]
    fn a_stalled_problem_stops_as_stalled() {
        let mut problem = Exponential {
            a: vec![5.0],
            accept: None,
            stall_below: 1e-3,
        };
        let p0 = problem.evaluate(&[0.0]).unwrap().unwrap();
        let r = newton(
            &mut problem,
            vec![0.0],
            p0,
            &[0],
            &NewtonOptions::new(1e-12, 50, 30),
        )
        .unwrap();
        assert_eq!(r.report.stop, Some(NewtonStop::Stalled));
        assert!(r.report.residual() < 1e-3 && r.report.residual() > 1e-12);
    }

    energy_state!(Point);

    /// The exponential energy with its Hessian on the free unknowns `free`.
    struct ExponentialEnergy {
        problem: Exponential,
        free: Vec<usize>,
    }

    impl EnergyProblem for ExponentialEnergy {
        type State = Point;
        type Error = LinalgError;

        fn evaluate(&mut self, x: &[f64]) -> Result<Point, LinalgError> {
            Ok(NewtonProblem::evaluate(&mut self.problem, x)
                .unwrap()
                .unwrap())
        }

        fn residual(&self, p: &Point) -> f64 {
            NewtonProblem::residual(&self.problem, p)
        }

        fn free_hessian(&self, p: &Point) -> Result<SparseMatrix, LinalgError> {
            let mut t = TripletBuilder::new(self.free.len(), self.free.len());
            for (k, &v) in self.free.iter().enumerate() {
                t.push(k, k, p.hessian[v]);
            }
            t.build()
        }
    }

    #[test]
    fn an_energy_problem_runs_with_a_kept_factorization_and_the_armijo_test() {
        let free = [0, 2];
        let mut energy = ExponentialEnergy {
            // The fixed unknown sits at its minimum (e^0 = 1), so the residual can vanish.
            problem: Exponential {
                a: vec![5.0, 1.0, 0.5],
                accept: None,
                stall_below: 0.0,
            },
            free: free.to_vec(),
        };
        let x0 = vec![0.0; 3];
        let p0 = EnergyProblem::evaluate(&mut energy, &x0).unwrap();
        let mut flow = EnergyNewton::new(&mut energy, &free, 1e-4);
        let r = newton(&mut flow, x0, p0, &free, &NewtonOptions::new(1e-12, 50, 30)).unwrap();
        assert_eq!(r.report.stop, Some(NewtonStop::Converged));
        assert!((r.x[0] - 5f64.ln()).abs() < 1e-11 && (r.x[2] - 0.5f64.ln()).abs() < 1e-11);
        assert_eq!(r.x[1], 0.0, "a fixed unknown keeps its value");
        let e = &r.report.energy_history;
        assert_eq!(e.len(), r.report.iterations + 1);
        assert!(e.windows(2).all(|w| w[1] <= w[0]), "{e:?}");
        // One pattern: one analysis, one numeric factorization per direction.
        let f = r.report.factorizations;
        assert_eq!((f.symbolic, f.numeric), (1, r.report.iterations));
        assert!(r.report.step_lengths.iter().any(|&t| t < 1.0));
    }

    #[test]
    fn kept_cholesky_analyses_a_pattern_once() {
        let matrix = |pattern: bool, scale: f64| {
            let mut t = TripletBuilder::new(2, 2);
            t.push(0, 0, 2.0 * scale);
            t.push(1, 1, 3.0 * scale);
            if pattern {
                t.push(0, 1, 0.5 * scale);
                t.push(1, 0, 0.5 * scale);
            }
            t.build().unwrap()
        };
        let mut kept = KeptCholesky::new();
        let mut f = Factorizations::default();
        let x = kept
            .solve(&matrix(false, 1.0), &[2.0, 3.0], &mut f)
            .unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
        let x = kept
            .solve(&matrix(false, 2.0), &[2.0, 3.0], &mut f)
            .unwrap();
        assert!((x[0] - 0.5).abs() < 1e-15 && (x[1] - 0.5).abs() < 1e-15);
        assert_eq!((f.symbolic, f.numeric), (1, 2));
        kept.solve(&matrix(true, 1.0), &[2.5, 3.5], &mut f).unwrap();
        assert_eq!((f.symbolic, f.numeric), (2, 3));
    }

    #[test]
    fn max_abs_keeps_a_nan() {
        assert_eq!(max_abs(&[1.0, -3.0, 2.0]), 3.0);
        assert!(max_abs(&[1.0, f64::NAN, 2.0]).is_nan());
        assert_eq!(max_abs(&[]), 0.0);
    }
}
