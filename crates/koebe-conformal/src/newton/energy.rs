//! Newton's method on a convex energy with a Hessian: an [`EnergyProblem`] runs on [`newton`]
//! through [`EnergyNewton`], which supplies the direction, the energy record and the Armijo test
//! the energy flows share.

use super::{armijo, energy_direction, Direction, Factorizations, KeptCholesky, NewtonProblem};
use koebe_linalg::{LinalgError, SparseMatrix};

/// An evaluation of a convex energy, as [`EnergyNewton`] needs it.
pub trait EnergyState {
    /// The energy.
    fn energy(&self) -> f64;
    /// Its gradient, one value per unknown (fixed ones included).
    fn gradient(&self) -> &[f64];
    /// A bound on the round-off of [`EnergyState::energy`].
    fn roundoff(&self) -> f64;
}

/// Implements [`EnergyState`] for an evaluation struct with fields `energy: f64`,
/// `gradient: Vec<f64>` and `roundoff: f64`.
macro_rules! energy_state {
    ($state:ty) => {
        impl $crate::newton::EnergyState for $state {
            fn energy(&self) -> f64 {
                self.energy
            }

            fn gradient(&self) -> &[f64] {
                &self.gradient
            }

            fn roundoff(&self) -> f64 {
                self.roundoff
            }
        }
    };
}
pub(crate) use energy_state;

/// A convex energy with a Hessian (CETM, the hyperbolic Yamabe flow; Springborn, Schroder and
/// Pinkall 2008, section 4): what [`EnergyNewton`] needs to run [`newton`] on it.
pub trait EnergyProblem {
    /// An evaluation.
    type State: EnergyState;
    /// The flow's error.
    type Error: From<LinalgError>;

    /// Evaluates the point `x` (all unknowns); every point has an energy.
    fn evaluate(&mut self, x: &[f64]) -> Result<Self::State, Self::Error>;

    /// The residual the iteration stops on.
    fn residual(&self, state: &Self::State) -> f64;

    /// The Hessian at `state` on the free unknowns, rows and columns in the order of the `free`
    /// list given to [`newton`].
    fn free_hessian(&self, state: &Self::State) -> Result<SparseMatrix, Self::Error>;
}

impl<P: EnergyProblem> EnergyProblem for &mut P {
    type State = P::State;
    type Error = P::Error;

    fn evaluate(&mut self, x: &[f64]) -> Result<P::State, P::Error> {
        (**self).evaluate(x)
    }

    fn residual(&self, state: &P::State) -> f64 {
        (**self).residual(state)
    }

    fn free_hessian(&self, state: &P::State) -> Result<SparseMatrix, P::Error> {
        (**self).free_hessian(state)
    }
}

/// An [`EnergyProblem`] as a [`NewtonProblem`]: the energy recorded, the direction
/// [`energy_direction`] with the Hessian's factorization kept across steps, and the [`armijo`]
/// test with constant `armijo` and the round-off of both energies as slack.
pub struct EnergyNewton<'a, P> {
    /// The energy.
    pub problem: P,
    free: &'a [usize],
    armijo: f64,
    cholesky: KeptCholesky,
}

impl<'a, P: EnergyProblem> EnergyNewton<'a, P> {
    /// Newton's method on `problem` moving the unknowns `free` (the list given to [`newton`]),
    /// Armijo constant `armijo`.
    pub fn new(problem: P, free: &'a [usize], armijo: f64) -> Self {
        Self {
            problem,
            free,
            armijo,
            cholesky: KeptCholesky::new(),
        }
    }
}

impl<P: EnergyProblem> NewtonProblem for EnergyNewton<'_, P> {
    type State = P::State;
    type Error = P::Error;

    fn evaluate(&mut self, x: &[f64]) -> Result<Option<P::State>, P::Error> {
        self.problem.evaluate(x).map(Some)
    }

    fn residual(&self, state: &P::State) -> f64 {
        self.problem.residual(state)
    }

    fn energy(&self, state: &P::State) -> Option<f64> {
        Some(state.energy())
    }

    fn direction(
        &mut self,
        _x: &[f64],
        state: &P::State,
        factorizations: &mut Factorizations,
    ) -> Result<Direction, P::Error> {
        let h = self.problem.free_hessian(state)?;
        let gradient = state.gradient();
        Ok(energy_direction(
            &h,
            gradient,
            self.free,
            &mut self.cholesky,
            factorizations,
        )?)
    }

    fn sufficient_decrease(&self, state: &P::State, trial: &P::State, t: f64, slope: f64) -> bool {
        let roundoff = state.roundoff().max(trial.roundoff());
        armijo(
            state.energy(),
            trial.energy(),
            roundoff,
            self.armijo,
            t,
            slope,
        )
    }
}
