//! Diagnostics of the Newton-Raphson NMPC: the weighted error and its Jacobian at the current
//! sequence, and the merit `1/2 ||e_w||^2` with its gradient `J^T e_w` of any sequence (seed 001
//! eq. 20, 34-37), for tests and for peer solvers that minimise the same cost.

use super::Nmpc;
use crate::dynamics::DiscreteModel;
use crate::target::Target;
use nalgebra::SVector;

/// A copy of the weighted error and its Jacobian (see [`Nmpc::linearisation`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Linearisation {
    /// Weighted error rows.
    pub error: Vec<f64>,
    /// Row-major Jacobian with respect to the scaled input sequence.
    pub jacobian: Vec<f64>,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns (`horizon * M`).
    pub cols: usize,
}

impl<const N: usize, const M: usize, D: DiscreteModel<N, M>> Nmpc<N, M, D> {
    /// The weighted error `e` and its Jacobian `J` (row-major, `rows x cols`, with respect to
    /// the scaled input sequence) at the current sequence, without changing it: diagnostics
    /// and tests (allocates the returned copies). `None` if the prediction is not finite.
    pub fn linearisation(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
    ) -> Option<Linearisation> {
        self.check_target(target).ok()?;
        let w = &mut self.work;
        let u = &self.inputs.current;
        w.predict(&self.model, x, u, true).ok()?;
        w.error(&self.settings, target, u);
        w.jacobian(&self.settings);
        let (rows, cols) = (w.rows, w.cols());
        Some(Linearisation {
            error: w.err[..rows].to_vec(),
            jacobian: w.jac[..rows * cols].to_vec(),
            rows,
            cols,
        })
    }

    /// The merit `1/2 ||e_w||^2` of the flat scaled sequence `u_scaled` (input-major,
    /// `horizon * M` entries) and, if `gradient` is given, its gradient `J^T e_w` with respect
    /// to it: for peer solvers that minimise the same cost. Allocates nothing; `None` if the
    /// prediction is not finite or a length does not match.
    pub fn merit(
        &mut self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
        u_scaled: &[f64],
        gradient: Option<&mut [f64]>,
    ) -> Option<f64> {
        self.check_target(target).ok()?;
        let cols = self.work.cols();
        if u_scaled.len() != cols
            || gradient.as_ref().is_some_and(|g| g.len() != cols)
            || u_scaled.iter().any(|v| !v.is_finite())
        {
            return None;
        }
        let scale = self.settings.input_scale;
        let trial = &mut self.inputs.trial;
        for (i, t) in trial.iter_mut().enumerate() {
            for j in 0..M {
                t[j] = u_scaled[i * M + j] * scale[j];
            }
        }
        let w = &mut self.work;
        w.predict(&self.model, x, trial, gradient.is_some()).ok()?;
        let merit = w.error(&self.settings, target, trial);
        if let Some(g) = gradient {
            w.jacobian(&self.settings);
            let err = std::mem::take(&mut w.err);
            w.transpose_times(&err, g);
            w.err = err;
        }
        Some(merit)
    }
}
