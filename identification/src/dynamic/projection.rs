//! The variable-projection cost of the time constants (Golub-Pereyra), by orthogonal
//! projection.

use super::columns::{design, Columns, Structure};
use argmin::core::CostFunction;

/// The variable-projection cost `||y - Phi(theta) c(theta)||^2`, evaluated by projection: the
/// columns that do not depend on `theta` (`g`, plays) are orthonormalised once; per `theta`
/// only the relaxation (and start) columns are orthogonalised against them and each other
/// (with the force lag, every column is filtered by it and all are orthogonalised per `theta`)
/// (modified Gram-Schmidt, twice: "twice is enough", Giraud et al., Numer. Math. 101, 2005),
/// and the cost is `||y_perp||^2 - sum_i (q_i^T y_perp)^2`. The same minimum as the QR of the
/// whole design at a fraction of its cost; the final solution uses the QR ([`finish`]).
pub(super) struct Projected<'a> {
    runs: &'a [Columns],
    structure: Structure,
    dt: f64,
    log_bounds: Vec<(f64, f64)>,
    basis: Vec<Vec<f64>>,
    y_perp: Vec<f64>,
    pub(super) evaluations: std::cell::Cell<u64>,
}

/// Removes from `v` its components along the orthonormal `basis`, twice.
pub(super) fn project_out(v: &mut [f64], basis: &[Vec<f64>]) {
    for _ in 0..2 {
        for q in basis {
            let d: f64 = q.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(x, a)| *x -= d * a);
        }
    }
}

/// Appends to `basis` the orthonormalised `cols` that are not (numerically) in its span.
pub(super) fn extend_basis(basis: &mut Vec<Vec<f64>>, cols: Vec<Vec<f64>>) {
    for mut c in cols {
        let before = c.iter().map(|v| v * v).sum::<f64>().sqrt();
        project_out(&mut c, basis);
        let after = c.iter().map(|v| v * v).sum::<f64>().sqrt();
        if after > 1e-10 * before && after > 0.0 {
            c.iter_mut().for_each(|v| *v /= after);
            basis.push(c);
        }
    }
}

/// The stacked columns of all runs that depend on `theta`: relaxation states, then (with
/// `start`) one decay column per run; with the force lag every column (all are filtered).
pub(super) fn varying_columns(
    runs: &[Columns],
    dt: f64,
    theta: &[f64],
    structure: Structure,
) -> Vec<Vec<f64>> {
    let phi = design(runs, dt, theta, structure);
    let nfixed = if structure.force_lag {
        0
    } else {
        runs[0].fixed.len()
    };
    (nfixed..phi.ncols())
        .map(|j| (0..phi.nrows()).map(|k| phi[(k, j)]).collect())
        .collect()
}

impl<'a> Projected<'a> {
    pub(super) fn new(
        runs: &'a [Columns],
        y: &[f64],
        dt: f64,
        structure: Structure,
        log_bounds: Vec<(f64, f64)>,
    ) -> Self {
        // With the force lag no column is independent of `theta`: nothing to project once.
        let fixed_count = if structure.force_lag {
            0
        } else {
            runs[0].fixed.len()
        };
        let fixed: Vec<Vec<f64>> = (0..fixed_count)
            .map(|j| runs.iter().flat_map(|r| r.fitted(&r.fixed[j])).collect())
            .collect();
        let mut basis = Vec::new();
        extend_basis(&mut basis, fixed);
        let mut y_perp = y.to_vec();
        project_out(&mut y_perp, &basis);
        Projected {
            runs,
            structure,
            dt,
            log_bounds,
            basis,
            y_perp,
            evaluations: std::cell::Cell::new(0),
        }
    }
}

impl CostFunction for Projected<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, theta: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        // Outside the bounds: the cost at the nearest bound, raised with the distance, so the
        // simplex turns back.
        self.evaluations.set(self.evaluations.get() + 1);
        let clamped: Vec<f64> = theta
            .iter()
            .zip(&self.log_bounds)
            .map(|(t, (lo, hi))| t.clamp(*lo, *hi))
            .collect();
        let excess: f64 = theta.iter().zip(&clamped).map(|(t, c)| (t - c).abs()).sum();
        let mut basis = self.basis.clone();
        let n0 = basis.len();
        extend_basis(
            &mut basis,
            varying_columns(self.runs, self.dt, &clamped, self.structure),
        );
        let mut cost: f64 = self.y_perp.iter().map(|v| v * v).sum();
        for q in &basis[n0..] {
            let d: f64 = q.iter().zip(&self.y_perp).map(|(a, b)| a * b).sum();
            cost -= d * d;
        }
        Ok(cost.max(0.0) * (1.0 + 10.0 * excess))
    }
}
