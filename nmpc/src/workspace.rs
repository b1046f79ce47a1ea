//! The NMPC's workspace: every buffer the per-sample path uses, allocated once at setup
//! (OpEn's cache pattern), and the three computations on it: the prediction by repeated
//! substitution (seed 001 eq. 19), the weighted error vector (eq. 20, 38-40) and its Jacobian
//! with respect to the scaled input sequence by the chain rule (eq. 34-37).
//!
//! Error rows, in order: end-point state error (`N`), intermediate-point state errors (`N`
//! each), input outputs (one per output and output step), active input penalties (one per
//! input component outside its bounds). The Jacobian of a state at step `p` with respect to
//! input `u_i` (`i < p`) is `A_{p-1} ... A_{i+1} B_i`, accumulated backwards from `p` in
//! `O(p N^2 (N + M))`; within one point's chain every product is formed once (each
//! intermediate point has its own chain).

use crate::dynamics::DiscreteModel;
use crate::settings::NmpcSettings;
use crate::target::Target;
use nalgebra::{SMatrix, SVector};

/// Buffers for a fixed horizon.
#[derive(Clone, Debug)]
pub(crate) struct Workspace<const N: usize, const M: usize> {
    pub horizon: usize,
    /// Predicted states `x_0 .. x_H`.
    pub states: Vec<SVector<f64, N>>,
    /// `A_i`, `B_i` along the prediction.
    pub a: Vec<SMatrix<f64, N, N>>,
    pub b: Vec<SMatrix<f64, N, M>>,
    /// Weighted error, `rows` entries used.
    pub err: Vec<f64>,
    /// Jacobian of the weighted error w.r.t. the scaled inputs, row-major, `rows x cols`.
    pub jac: Vec<f64>,
    /// `S = J J^T + mu I` and its factor, row-major with leading dimension `max_rows`.
    pub s: Vec<f64>,
    /// `S^-1 e`.
    pub lambda: Vec<f64>,
    /// Newton step in scaled inputs.
    pub step: Vec<f64>,
    /// Active penalties `(step, input, bound)` of the last error evaluation.
    pub penalties: Vec<(usize, usize, f64)>,
    pub rows: usize,
    pub max_rows: usize,
}

/// The prediction produced a non-finite state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NonFinitePrediction;

impl<const N: usize, const M: usize> Workspace<N, M> {
    pub fn new(settings: &NmpcSettings<N, M>) -> Workspace<N, M> {
        let h = settings.horizon;
        let max_rows = settings.base_error_rows() + h * M;
        let cols = h * M;
        Workspace {
            horizon: h,
            states: vec![SVector::zeros(); h + 1],
            a: vec![SMatrix::zeros(); h],
            b: vec![SMatrix::zeros(); h],
            err: vec![0.0; max_rows],
            jac: vec![0.0; max_rows * cols],
            s: vec![0.0; max_rows * max_rows],
            lambda: vec![0.0; max_rows],
            step: vec![0.0; cols],
            penalties: Vec::with_capacity(cols),
            rows: 0,
            max_rows,
        }
    }

    pub fn cols(&self) -> usize {
        self.horizon * M
    }

    /// Repeated substitution from `x0` (eq. 19), with `A_i`, `B_i` if `jacobians`. Checks the
    /// end state only: callers keep the inputs finite (a non-finite input can vanish inside a
    /// model, e.g. a force clamped at zero).
    pub fn predict<D: DiscreteModel<N, M>>(
        &mut self,
        model: &D,
        x0: &SVector<f64, N>,
        u: &[SVector<f64, M>],
        jacobians: bool,
    ) -> Result<(), NonFinitePrediction> {
        self.states[0] = *x0;
        // A non-finite input can vanish inside a model (a force clamped at zero), so inputs
        // are checked as well as the end state.
        if u.iter()
            .take(self.horizon)
            .any(|ui| ui.iter().any(|v| !v.is_finite()))
        {
            return Err(NonFinitePrediction);
        }
        for (i, ui) in u.iter().enumerate().take(self.horizon) {
            let next = if jacobians {
                let (x, a, b) = model.next_with_jacobians(&self.states[i], ui);
                self.a[i] = a;
                self.b[i] = b;
                x
            } else {
                model.next(&self.states[i], ui)
            };
            self.states[i + 1] = next;
        }
        if self.states[self.horizon].iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(NonFinitePrediction)
        }
    }

    /// Fills the weighted error of the predicted states and `u`; returns `1/2 ||e||^2`.
    pub fn error(
        &mut self,
        settings: &NmpcSettings<N, M>,
        target: &Target<'_, N, M>,
        u: &[SVector<f64, M>],
    ) -> f64 {
        let mut row = 0;
        let h = self.horizon;
        for r in 0..N {
            self.err[row] = settings.state_weights[r] * (self.states[h][r] - target.end_state[r]);
            row += 1;
        }
        for (k, &p) in settings.intermediate_points.iter().enumerate() {
            for r in 0..N {
                let desired = target.intermediate_states[k][r];
                self.err[row] = settings.state_weights[r] * (self.states[p][r] - desired);
                row += 1;
            }
        }
        for (o, out) in settings.input_outputs.iter().enumerate() {
            for &s in &settings.output_steps {
                let y = out
                    .coefficients
                    .iter()
                    .zip(u[s].iter())
                    .map(|(c, v)| c * v)
                    .sum::<f64>();
                self.err[row] = out.weight * (y - target.outputs[o]);
                row += 1;
            }
        }
        self.penalties.clear();
        if settings.penalty_weight > 0.0 {
            for (i, ui) in u.iter().enumerate().take(h) {
                for j in 0..M {
                    let (lo, hi) = (settings.input_lower[j], settings.input_upper[j]);
                    let bound = if ui[j] > hi {
                        hi
                    } else if ui[j] < lo {
                        lo
                    } else {
                        continue;
                    };
                    self.err[row] = settings.penalty_weight * (ui[j] - bound);
                    self.penalties.push((i, j, bound));
                    row += 1;
                }
            }
        }
        self.rows = row;
        0.5 * self.err[..row].iter().map(|e| e * e).sum::<f64>()
    }

    /// Fills the Jacobian of the error rows of the last [`Workspace::error`] with respect to
    /// the scaled inputs (needs the `A_i`, `B_i` of a `predict(.., true)`).
    pub fn jacobian(&mut self, settings: &NmpcSettings<N, M>) {
        let cols = self.cols();
        let rows = self.rows;
        self.jac[..rows * cols].iter_mut().for_each(|v| *v = 0.0);
        let scale = settings.input_scale;
        let mut row = 0;
        let chain = |jac: &mut [f64], row: usize, p: usize| {
            // P = A_{p-1} ... A_{i+1}; block_i = P B_i.
            let mut prod = SMatrix::<f64, N, N>::identity();
            for i in (0..p).rev() {
                let block = prod * self.b[i];
                for r in 0..N {
                    let w = settings.state_weights[r];
                    let base = (row + r) * cols + i * M;
                    for j in 0..M {
                        jac[base + j] = w * block[(r, j)] * scale[j];
                    }
                }
                if i > 0 {
                    prod *= self.a[i];
                }
            }
        };
        chain(&mut self.jac, row, self.horizon);
        row += N;
        for &p in &settings.intermediate_points {
            chain(&mut self.jac, row, p);
            row += N;
        }
        for out in &settings.input_outputs {
            for &s in &settings.output_steps {
                let base = row * cols + s * M;
                for (j, (c, sc)) in out.coefficients.iter().zip(&scale).enumerate() {
                    self.jac[base + j] = out.weight * c * sc;
                }
                row += 1;
            }
        }
        for &(i, j, _) in &self.penalties {
            self.jac[row * cols + i * M + j] = settings.penalty_weight * scale[j];
            row += 1;
        }
        debug_assert_eq!(row, rows);
    }

    /// `S = J J^T` (lower triangle) and its largest diagonal entry.
    pub fn gram(&mut self) -> f64 {
        let (rows, cols, ld) = (self.rows, self.cols(), self.max_rows);
        let mut max_diag: f64 = 0.0;
        for a in 0..rows {
            let ra = &self.jac[a * cols..(a + 1) * cols];
            for b in 0..=a {
                let rb = &self.jac[b * cols..(b + 1) * cols];
                let dot: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
                self.s[a * ld + b] = dot;
            }
            max_diag = max_diag.max(self.s[a * ld + a]);
        }
        max_diag
    }

    /// `J^T v` into `out` for a row vector `v` (length `rows`).
    pub fn transpose_times(&self, v: &[f64], out: &mut [f64]) {
        let cols = self.cols();
        out[..cols].iter_mut().for_each(|o| *o = 0.0);
        for (a, &va) in v.iter().enumerate().take(self.rows) {
            let ra = &self.jac[a * cols..(a + 1) * cols];
            for (o, &x) in out.iter_mut().zip(ra) {
                *o += va * x;
            }
        }
    }
}
