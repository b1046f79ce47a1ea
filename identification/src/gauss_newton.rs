//! Gauss-Newton with step halving as an [`argmin`] solver, for the nonlinear least-squares fits
//! (the product-form volume of seed 001 eq. 2, [`crate::volume`]):
//!
//! ```text
//!   minimise S(theta) = ||r(theta)||^2,  r = y - f(theta),  J = df/dtheta
//!   du     = argmin ||J du - r||          (least squares by QR, [`least_squares`])
//!   theta <- theta + alpha du,  alpha = 1, 1/2, 1/4, ... (30 trials) until S does not rise
//!   stop:   max_i |alpha du_i| / |theta_i| < tol  or  S = 0          (converged)
//!           no trial keeps S from rising                             (stalled)
//! ```
//!
//! argmin's own `GaussNewton` forms `(J^T J)^-1` (squaring the condition number of a design
//! whose columns differ by ten orders of magnitude here) and needs an inverse that argmin-math's
//! plain-vector backend does not have; its nalgebra and faer backends lag the workspace's
//! versions. So the step is pamkit's column-scaled QR solve, and the rest is argmin's: the
//! [`Executor`] runs the iterations and reports the termination reason, and the step halving is
//! argmin's [`BacktrackingLineSearch`] (contraction 1/2) with the acceptance `S(trial) <= S`
//! ([`NoIncrease`]).

use crate::error::FitError;
use crate::least_squares::{least_squares, LsSettings};
use argmin::core::{
    CostFunction, Error, Executor, Gradient, IterState, LineSearch, Problem, Solver, State,
    TerminationReason, TerminationStatus, KV,
};
use argmin::solver::linesearch::condition::LineSearchCondition;
use argmin::solver::linesearch::BacktrackingLineSearch;
use faer::Mat;

/// Step-halving trials per iteration: 30 (a step of `2^-29` of the Gauss-Newton step is below
/// rounding of any parameter the fits have).
const HALVINGS: u64 = 30;

/// A nonlinear least-squares model `f(theta)` fitted to data `y`.
pub trait Residuals {
    /// `r = y - f(theta)`, one entry per sample.
    fn residuals(&self, theta: &[f64]) -> Vec<f64>;
    /// `J = df/dtheta`, samples by parameters.
    fn jacobian(&self, theta: &[f64]) -> Mat<f64>;
}

/// A [`Residuals`] model as an argmin problem: cost `S = ||r||^2`, gradient `-2 J^T r`.
pub struct SumOfSquares<'a, R>(pub &'a R);

impl<R: Residuals> CostFunction for SumOfSquares<'_, R> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, theta: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.0.residuals(theta).iter().map(|r| r * r).sum())
    }
}

impl<R: Residuals> Gradient for SumOfSquares<'_, R> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, theta: &Vec<f64>) -> Result<Vec<f64>, Error> {
        let (r, j) = (self.0.residuals(theta), self.0.jacobian(theta));
        Ok((0..j.ncols())
            .map(|c| -2.0 * (0..j.nrows()).map(|i| j[(i, c)] * r[i]).sum::<f64>())
            .collect())
    }
}

/// The step-halving acceptance: the trial's cost does not exceed the start's (no sufficient
/// decrease required: near the solution the decrease is at rounding level).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoIncrease;

impl LineSearchCondition<Vec<f64>, Vec<f64>, f64> for NoIncrease {
    fn evaluate_condition(
        &self,
        current_cost: f64,
        _current_gradient: Option<&Vec<f64>>,
        initial_cost: f64,
        _initial_gradient: &Vec<f64>,
        _search_direction: &Vec<f64>,
        _step_length: f64,
    ) -> bool {
        current_cost <= initial_cost
    }

    fn requires_current_gradient(&self) -> bool {
        false
    }
}

/// The termination reason of a fit that stopped because no halving helped.
pub const STALLED: &str = "no step halving kept the residual from rising";

/// Gauss-Newton with a QR step and argmin's step halving (module docs).
#[derive(Clone, Debug)]
pub struct GaussNewtonQr {
    /// Relative step below which the iteration has converged.
    pub tolerance: f64,
    /// The relative step of the last accepted iteration.
    last_relative_step: f64,
}

impl GaussNewtonQr {
    /// A solver stopping at relative steps below `tolerance`.
    pub fn new(tolerance: f64) -> GaussNewtonQr {
        GaussNewtonQr {
            tolerance,
            last_relative_step: f64::INFINITY,
        }
    }
}

type GnState = IterState<Vec<f64>, (), (), (), (), f64>;

impl<R: Residuals> Solver<SumOfSquares<'_, R>, GnState> for GaussNewtonQr {
    fn name(&self) -> &str {
        "Gauss-Newton (QR step, step halving)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<SumOfSquares<'_, R>>,
        state: GnState,
    ) -> Result<(GnState, Option<KV>), Error> {
        let theta = state
            .get_param()
            .cloned()
            .ok_or_else(|| Error::msg("Gauss-Newton needs a start: configure the state's param"))?;
        let cost = problem.cost(&theta)?;
        Ok((state.cost(cost), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<SumOfSquares<'_, R>>,
        state: GnState,
    ) -> Result<(GnState, Option<KV>), Error> {
        let (theta, current) = (state.get_param().cloned().unwrap_or_default(), state.cost);
        let model = problem
            .problem
            .as_ref()
            .ok_or_else(|| Error::msg("no problem"))?
            .0;
        let r = model.residuals(&theta);
        let step = least_squares(
            model.jacobian(&theta).as_ref(),
            &r,
            None,
            &LsSettings::default(),
        )?
        .theta;
        let mut halving = BacktrackingLineSearch::new(NoIncrease).rho(0.5)?;
        halving.search_direction(step.clone());
        let search = Executor::new(SumOfSquares(model), halving)
            .configure(|s| s.param(theta.clone()).cost(current).max_iters(HALVINGS - 1))
            .run()?;
        let ls = search.state();
        if ls.get_termination_reason() != Some(&TerminationReason::SolverConverged) {
            let reason = TerminationReason::SolverExit(STALLED.into());
            return Ok((state.terminate_with(reason), None));
        }
        // Trial k of the halving is alpha = 2^-k.
        let alpha = 0.5f64.powi(ls.get_iter() as i32);
        let trial = ls.get_param().cloned().unwrap_or_default();
        self.last_relative_step = step
            .iter()
            .zip(&theta)
            .map(|(d, t)| (alpha * d).abs() / t.abs().max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max);
        Ok((state.param(trial).cost(ls.cost), None))
    }

    fn terminate(&mut self, state: &GnState) -> TerminationStatus {
        if self.last_relative_step < self.tolerance || state.cost == 0.0 {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}

/// The outcome of [`gauss_newton`].
#[derive(Clone, Debug, PartialEq)]
pub struct GaussNewtonRun {
    /// The last accepted parameters.
    pub theta: Vec<f64>,
    /// Iterations taken (a stalled one included).
    pub iterations: usize,
    /// argmin's termination reason.
    pub termination: TerminationReason,
}

/// Runs [`GaussNewtonQr`] on `model` from `theta0` for at most `max_iterations`.
pub fn gauss_newton<R: Residuals>(
    model: &R,
    theta0: Vec<f64>,
    max_iterations: u64,
    tolerance: f64,
) -> Result<GaussNewtonRun, FitError> {
    let run = Executor::new(SumOfSquares(model), GaussNewtonQr::new(tolerance))
        .configure(|s| s.param(theta0).max_iters(max_iterations))
        .run()
        .map_err(argmin_failure("gauss_newton"))?;
    let state = run.state();
    Ok(GaussNewtonRun {
        theta: state.get_param().cloned().unwrap_or_default(),
        iterations: state.get_iter() as usize,
        termination: state.get_termination_reason().cloned().unwrap_or_default(),
    })
}

/// Maps an argmin error back to the [`FitError`] raised inside the cost (a least-squares
/// failure), otherwise to an invalid setting of `what`.
pub(crate) fn argmin_failure(what: &'static str) -> impl Fn(Error) -> FitError {
    move |e| match e.downcast::<FitError>() {
        Ok(fit) => fit,
        Err(e) => FitError::InvalidSetting {
            field: what,
            reason: e.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = a exp(b x)`: r and J in closed form.
    struct Exponential {
        x: Vec<f64>,
        y: Vec<f64>,
    }

    impl Residuals for Exponential {
        fn residuals(&self, t: &[f64]) -> Vec<f64> {
            self.x
                .iter()
                .zip(&self.y)
                .map(|(x, y)| y - t[0] * (t[1] * x).exp())
                .collect()
        }
        fn jacobian(&self, t: &[f64]) -> Mat<f64> {
            Mat::from_fn(self.x.len(), 2, |i, j| {
                let e = (t[1] * self.x[i]).exp();
                if j == 0 {
                    e
                } else {
                    t[0] * self.x[i] * e
                }
            })
        }
    }

    fn data(noise: f64) -> Exponential {
        let x: Vec<f64> = (0..30).map(|i| 0.1 * i as f64).collect();
        let y = x
            .iter()
            .enumerate()
            .map(|(i, x)| 2.0 * (-0.8 * x).exp() + noise * ((i * 7) % 5) as f64)
            .collect();
        Exponential { x, y }
    }

    #[test]
    fn exact_data_converge_to_the_parameters() {
        let run = gauss_newton(&data(0.0), vec![1.0, -0.3], 100, 1e-12).unwrap();
        assert_eq!(run.termination, TerminationReason::SolverConverged);
        assert!((run.theta[0] - 2.0).abs() < 1e-12, "{:?}", run.theta);
        assert!((run.theta[1] + 0.8).abs() < 1e-12);
    }

    #[test]
    fn the_minimum_makes_the_gradient_vanish_and_limits_are_reported() {
        // Noisy data: at the minimum J^T r = 0 (checked against the finite-difference slope
        // of S, independent of the solver's QR step).
        let model = data(0.01);
        let run = gauss_newton(&model, vec![1.0, -0.3], 100, 1e-12).unwrap();
        let s = |t: &[f64]| -> f64 { model.residuals(t).iter().map(|r| r * r).sum() };
        for k in 0..2 {
            let h = 1e-6 * run.theta[k].abs();
            let (mut up, mut down) = (run.theta.clone(), run.theta.clone());
            up[k] += h;
            down[k] -= h;
            let slope = (s(&up) - s(&down)) / (2.0 * h);
            assert!(slope.abs() < 1e-6, "dS/dtheta_{k} = {slope}");
        }
        let capped = gauss_newton(&model, vec![1.0, -0.3], 1, 1e-12).unwrap();
        assert_eq!(capped.termination, TerminationReason::MaxItersReached);
        assert_eq!(capped.iterations, 1);
    }
}
