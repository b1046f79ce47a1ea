//! Lyapunov equation against closed forms and an independently built Kronecker system.

mod common;

use common::{rel_err, Lcg};
use nalgebra::{dmatrix, DMatrix, DVector};
use pamkit_hjb::{lyapunov, RiccatiError};

#[test]
fn diagonal_closed_form() {
    // For A = diag(a1, a2): X_ij = -Q_ij / (a_i + a_j).
    let a = dmatrix![-1.0, 0.0; 0.0, -3.0];
    let q = dmatrix![2.0, 1.0; 1.0, 4.0];
    let x = lyapunov(&a, &q).unwrap();
    let expected = dmatrix![1.0, 0.25; 0.25, 4.0 / 6.0];
    assert!(rel_err(&x, &expected) <= 1e-14, "{x}");
}

#[test]
fn two_by_two_closed_form() {
    // A = [[0, 1], [-k, -c]] (damped oscillator), Q = I. Solving the three scalar equations by
    // hand: x12 = 1/(2k), x22 = (1 + 1/k)/(2c), x11 = (c^2 + k + k^2)/(2ck).
    let (k, c) = (2.0, 0.5);
    let a = dmatrix![0.0, 1.0; -k, -c];
    let q = DMatrix::identity(2, 2);
    let x = lyapunov(&a, &q).unwrap();
    let x12 = 1.0 / (2.0 * k);
    let x22 = (1.0 + 1.0 / k) / (2.0 * c);
    let x11 = (c * c + k + k * k) / (2.0 * c * k);
    let expected = dmatrix![x11, x12; x12, x22];
    assert!(rel_err(&x, &expected) <= 1e-13, "{x} vs {expected}");
}

#[test]
fn random_against_kronecker_by_loops() {
    let mut rng = Lcg::new(99);
    for n in 1..=6 {
        let a0 = rng.matrix(n, n);
        // Shift to make A Hurwitz: Gershgorin bound on the row sums.
        let shift = (0..n)
            .map(|i| (0..n).map(|j| a0[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
            + 0.5;
        let a = &a0 - DMatrix::identity(n, n) * shift;
        let s = rng.matrix(n, n);
        let q = &s + s.transpose();
        // Build the n^2 x n^2 system entrywise: sum_k A_ki X_kj + X_ik A_kj = -Q_ij,
        // unknown X_ij at index i + n j (column-major).
        let mut m = DMatrix::<f64>::zeros(n * n, n * n);
        let mut rhs = DVector::<f64>::zeros(n * n);
        for i in 0..n {
            for j in 0..n {
                let row = i + n * j;
                rhs[row] = -q[(i, j)];
                for k in 0..n {
                    m[(row, k + n * j)] += a[(k, i)];
                    m[(row, i + n * k)] += a[(k, j)];
                }
            }
        }
        let v = m.lu().solve(&rhs).unwrap();
        let expected = DMatrix::from_column_slice(n, n, v.as_slice());
        let x = lyapunov(&a, &q).unwrap();
        assert!(rel_err(&x, &expected) <= 1e-12, "n = {n}");
        let res = a.transpose() * &x + &x * &a + &q;
        assert!(res.norm() <= 1e-12 * q.norm().max(1.0));
    }
}

#[test]
fn lyapunov_errors() {
    let q = DMatrix::identity(2, 2);
    assert!(matches!(
        lyapunov(&dmatrix![1.0, 0.0; 0.0, -1.0], &q),
        Err(RiccatiError::NotStabilisable)
    ));
    let err = lyapunov(&DMatrix::identity(2, 2), &DMatrix::identity(3, 3)).unwrap_err();
    assert!(matches!(err, RiccatiError::DimensionMismatch { .. }));
    assert!(err.to_string().contains("q"));
    assert!(matches!(
        lyapunov(&(-DMatrix::identity(2, 2)), &dmatrix![1.0, 2.0; 0.0, 1.0]),
        Err(RiccatiError::NotSymmetric { which: "q" })
    ));
}
