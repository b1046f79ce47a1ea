//! Sign-constrained least squares: KKT conditions on random problems with active bounds, and
//! agreement with a brute-force active-set enumeration.

mod common;

use common::Noise;
use faer::Mat;
use pamkit_identification::{least_squares, nnls, LsSettings, NnlsSettings};

fn sse(phi: &Mat<f64>, y: &[f64], theta: &[f64]) -> f64 {
    (0..phi.nrows())
        .map(|i| {
            (y[i]
                - (0..phi.ncols())
                    .map(|j| phi[(i, j)] * theta[j])
                    .sum::<f64>())
            .powi(2)
        })
        .sum()
}

/// The best feasible unconstrained solution over every subset of free coefficients.
fn brute_force(phi: &Mat<f64>, y: &[f64], mask: &[bool]) -> f64 {
    let p = phi.ncols();
    let mut best = f64::INFINITY;
    for subset in 0..(1u32 << p) {
        let keep: Vec<usize> = (0..p)
            .filter(|&j| !mask[j] || subset & (1 << j) != 0)
            .collect();
        if keep.is_empty() {
            continue;
        }
        let sub = Mat::from_fn(phi.nrows(), keep.len(), |i, c| phi[(i, keep[c])]);
        let Ok(ls) = least_squares(sub.as_ref(), y, None, &LsSettings::default()) else {
            continue;
        };
        if keep
            .iter()
            .zip(&ls.theta)
            .any(|(&j, t)| mask[j] && *t < 0.0)
        {
            continue;
        }
        let mut theta = vec![0.0; p];
        for (c, &j) in keep.iter().enumerate() {
            theta[j] = ls.theta[c];
        }
        best = best.min(sse(phi, y, &theta));
    }
    best
}

#[test]
fn random_problems_satisfy_kkt_and_match_brute_force() {
    let mut noise = Noise::new(11);
    for case in 0..20 {
        let (n, p) = (60, 6);
        // Badly scaled columns (1e-3 .. 1e3) to exercise the scaling.
        let phi = Mat::from_fn(n, p, |_, j| 10f64.powi(j as i32 - 3) * noise.normal());
        let truth: Vec<f64> = (0..p)
            .map(|j| if j % 2 == 0 { -1.0 } else { 1.0 } * 10f64.powi(3 - j as i32))
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| (0..p).map(|j| phi[(i, j)] * truth[j]).sum::<f64>() + 0.1 * noise.normal())
            .collect();
        let mask: Vec<bool> = (0..p).map(|j| j != 5).collect();
        let sol = nnls(phi.as_ref(), &y, &mask, &NnlsSettings::default()).unwrap();
        assert!(sol.kkt.satisfied(1e-8), "case {case}: {:?}", sol.kkt);
        assert!(
            sol.at_bound.iter().any(|&b| b),
            "case {case}: negative truths must hit bounds"
        );
        // The KKT conditions from first principles, not through the crate's `kkt`: with
        // g = Phi^T (y - Phi theta), a free or unconstrained coefficient has g_j = 0, one held
        // at its bound theta_j = 0 has g_j <= 0 (raising it would not lower the cost), and no
        // sign-constrained coefficient is negative; g_j to 1e-8 of |phi_j| |y|.
        let ynorm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        for j in 0..p {
            let g: f64 = (0..n)
                .map(|i| {
                    let fitted: f64 = (0..p).map(|c| phi[(i, c)] * sol.theta[c]).sum();
                    phi[(i, j)] * (y[i] - fitted)
                })
                .sum();
            let tol = 1e-8 * phi.col(j).norm_l2() * ynorm;
            let held = mask[j] && sol.theta[j] == 0.0;
            assert!(
                !mask[j] || sol.theta[j] >= 0.0,
                "case {case}: theta_{j} < 0"
            );
            if held {
                assert!(g <= tol, "case {case}: held theta_{j} has g = {g} > 0");
            } else {
                assert!(g.abs() <= tol, "case {case}: free theta_{j} has g = {g}");
            }
        }
        let best = brute_force(&phi, &y, &mask);
        let got = sse(&phi, &y, &sol.theta);
        assert!(
            (got - best).abs() <= 1e-9 * best.max(1e-12),
            "case {case}: {got} vs {best}"
        );
    }
}

#[test]
fn a_feasible_unconstrained_solution_is_returned_unchanged() {
    let phi = Mat::from_fn(5, 2, |i, j| (i as f64).powi(j as i32));
    let y = [1.0, 3.0, 5.0, 7.0, 9.0];
    let sol = nnls(phi.as_ref(), &y, &[true, true], &NnlsSettings::default()).unwrap();
    assert!((sol.theta[0] - 1.0).abs() < 1e-12 && (sol.theta[1] - 2.0).abs() < 1e-12);
    assert!(sol.kkt.satisfied(1e-12));
}
