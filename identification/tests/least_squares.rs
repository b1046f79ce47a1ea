//! Least squares against independent references: QR equals SVD on ill-conditioned bases where
//! the normal equations visibly fail, and the reported standard errors agree with the scatter
//! of the estimates over repeated seeded noisy draws.

mod common;

use common::Noise;
use faer::Mat;
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::{least_squares, Factorization, LsSettings};

/// A degree-`d` monomial basis on unscaled x in [0, 10]: columns from 1 to 1e`d`.
fn vandermonde(n: usize, d: usize) -> Mat<f64> {
    Mat::from_fn(n, d + 1, |i, j| {
        (10.0 * i as f64 / (n - 1) as f64).powi(j as i32)
    })
}

/// Normal equations by a Cholesky of Phi^T Phi (nalgebra), the method not to use.
fn normal_equations(phi: &Mat<f64>, y: &[f64]) -> Option<Vec<f64>> {
    let (n, p) = (phi.nrows(), phi.ncols());
    let a = nalgebra::DMatrix::from_fn(n, p, |i, j| phi[(i, j)]);
    let b = nalgebra::DVector::from_column_slice(y);
    let chol = (a.transpose() * &a).cholesky()?;
    Some(chol.solve(&(a.transpose() * b)).iter().copied().collect())
}

#[test]
fn qr_equals_svd_on_ill_conditioned_bases_where_normal_equations_fail() {
    qr_against_svd_and_normal_equations(200, 1e-10);
}

#[test]
fn streaming_qr_over_several_row_blocks_matches_exact_coefficients_and_svd() {
    // 5000 rows: the QR folds three blocks of at most 2048 rows into R. Here faer's thin SVD
    // is the less accurate of the two (coefficient 6: QR 1.2e-9 from the exact 1/7, SVD
    // 8.8e-9), so QR and SVD are held to 1e-9 of |y| and QR to 1e-10 of |y| against the exact
    // coefficients.
    qr_against_svd_and_normal_equations(5000, 1e-9);
}

/// QR against SVD (to `svd_tolerance` of |y|) and against the exact coefficients (to 1e-10 of
/// |y|), in scaled coordinates, on a degree-9 Vandermonde basis of `n` rows.
fn qr_against_svd_and_normal_equations(n: usize, svd_tolerance: f64) {
    let d = 9;
    let phi = vandermonde(n, d);
    // Exact data from known coefficients, so every correct solver must return them.
    let truth: Vec<f64> = (0..=d)
        .map(|j| (-1.0f64).powi(j as i32) / (j as f64 + 1.0))
        .collect();
    let y: Vec<f64> = (0..n)
        .map(|i| (0..=d).map(|j| phi[(i, j)] * truth[j]).sum())
        .collect();
    let solve = |factorization| {
        let s = LsSettings {
            factorization,
            ..LsSettings::default()
        };
        least_squares(phi.as_ref(), &y, None, &s).unwrap()
    };
    let qr = solve(Factorization::Qr);
    let svd = solve(Factorization::Svd);
    // The unscaled design has a condition number above 1e10 (squared by the normal equations: beyond 1/eps); scaled it is far smaller.
    let raw_condition = {
        let s = phi.as_ref().singular_values().unwrap();
        s[0] / s[s.len() - 1]
    };
    assert!(raw_condition > 1e10, "raw condition {raw_condition:e}");
    let y_norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
    for (j, exact) in truth.iter().enumerate() {
        let scale = phi.col(j).norm_l2();
        // Agreement in the scaled coordinates (each column's contribution to the fit).
        assert!(
            ((qr.theta[j] - svd.theta[j]) * scale).abs() < svd_tolerance * y_norm,
            "coefficient {j}: qr {} svd {}",
            qr.theta[j],
            svd.theta[j]
        );
        assert!(
            ((qr.theta[j] - exact) * scale).abs() < 1e-10 * y_norm,
            "coefficient {j}: qr {} exact {exact}",
            qr.theta[j]
        );
    }
    let qr_worst = qr
        .theta
        .iter()
        .zip(&truth)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(qr_worst < 1e-3, "QR coefficient error {qr_worst:e}");
    let qr_err = qr.residuals.iter().map(|r| r.abs()).fold(0.0, f64::max);
    let ymax = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(qr_err < 1e-12 * ymax, "QR residual {qr_err:e} of {ymax:e}");
    // The normal equations square the condition number (1e26 > 1/eps): Cholesky fails or the
    // solution is far off.
    match normal_equations(&phi, &y) {
        None => {}
        Some(theta) => {
            let worst = theta
                .iter()
                .zip(&truth)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst > 100.0 * qr_worst,
                "normal equations {worst:e} vs QR {qr_worst:e}"
            );
        }
    }
}

#[test]
fn force_round_trip_is_within_three_standard_errors_and_errors_match_the_scatter() {
    // A seed 001 eq. 4 characteristic F = (a0 + a1 dl) p - (b0 + b1 dl), noise 5 N.
    let truth = [2.0e-3, -6.0e-3, -50.0, 2.0e3];
    let form = ForceForm::Separable {
        f1_degree: 1,
        f2_degree: 1,
    };
    let sigma = 5.0;
    let draws = 200;
    let mut noise = Noise::new(7);
    let mut estimates = vec![Vec::new(); 4];
    let mut reported = [0.0; 4];
    let mut outside = 0;
    for _ in 0..draws {
        let (mut dl, mut p, mut f) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..300 {
            let d = noise.uniform(0.0, 0.05);
            let q = noise.uniform(1e5, 6e5);
            let clean = (truth[0] + truth[1] * d) * q + truth[2] + truth[3] * d;
            dl.push(d);
            p.push(q);
            f.push(clean + sigma * noise.normal());
        }
        let fit = fit_force(&dl, &p, &f, form, &LsSettings::default()).unwrap();
        for j in 0..4 {
            estimates[j].push(fit.coefficients()[j]);
            reported[j] += fit.std_errors()[j] / draws as f64;
            if (fit.coefficients()[j] - truth[j]).abs() > 3.0 * fit.std_errors()[j] {
                outside += 1;
            }
        }
    }
    // 3 sigma: 0.27 % of 800 coefficient draws, about 2; allow 8.
    assert!(
        outside <= 8,
        "{outside} estimates outside 3 standard errors"
    );
    for j in 0..4 {
        let mean = estimates[j].iter().sum::<f64>() / draws as f64;
        let sd = (estimates[j].iter().map(|e| (e - mean).powi(2)).sum::<f64>()
            / (draws - 1) as f64)
            .sqrt();
        // The sample sd of 200 draws is within about 10 % of the truth (2 sigma: 2/sqrt(400)).
        let ratio = reported[j] / sd;
        assert!(
            (0.85..1.15).contains(&ratio),
            "coefficient {j}: reported {} vs scatter {sd} ({ratio})",
            reported[j]
        );
        assert!(
            (mean - truth[j]).abs() < 4.0 * sd / (draws as f64).sqrt(),
            "coefficient {j} biased"
        );
    }
}
