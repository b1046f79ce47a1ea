//! Input validation and the no-stabilising-solution cases.

use nalgebra::{dmatrix, DMatrix};
use pamkit_hjb::{care, care_newton_kleinman, care_sign_function, RiccatiError};

fn di() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    (
        dmatrix![0.0, 1.0; 0.0, 0.0],
        dmatrix![0.0; 1.0],
        DMatrix::identity(2, 2),
        dmatrix![1.0],
    )
}

#[test]
fn mismatched_dimensions_name_the_matrices() {
    let (a, b, q, r) = di();
    let b3 = dmatrix![0.0; 1.0; 2.0];
    let err = care(&a, &b3, &q, &r, None).unwrap_err();
    assert!(matches!(err, RiccatiError::DimensionMismatch { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("b is 3x1") && msg.contains("rows as a"),
        "{msg}"
    );

    let err = care(&a, &b, &DMatrix::identity(3, 3), &r, None).unwrap_err();
    assert!(err.to_string().contains("q is 3x3"), "{err}");
    let err = care(&a, &b, &q, &DMatrix::identity(2, 2), None).unwrap_err();
    assert!(err.to_string().contains("r is 2x2"), "{err}");
    let err = care(&a, &b, &q, &r, Some(&dmatrix![1.0, 2.0])).unwrap_err();
    assert!(err.to_string().contains("n is 1x2"), "{err}");
    let err = care(&dmatrix![1.0, 2.0], &b, &q, &r, None).unwrap_err();
    assert!(err.to_string().contains("a is 1x2"), "{err}");
    let err = care_newton_kleinman(&a, &b, &q, &r, None, &dmatrix![1.0]).unwrap_err();
    assert!(err.to_string().contains("k0 is 1x1"), "{err}");
}

#[test]
fn non_positive_definite_r() {
    let (a, b, q, _) = di();
    for r in [dmatrix![0.0], dmatrix![-1.0]] {
        assert!(matches!(
            care(&a, &b, &q, &r, None),
            Err(RiccatiError::RNotPositiveDefinite)
        ));
    }
    let b2 = dmatrix![0.0, 1.0; 1.0, 0.0];
    let r_indef = dmatrix![1.0, 2.0; 2.0, 1.0];
    assert!(matches!(
        care_sign_function(&a, &b2, &q, &r_indef, None),
        Err(RiccatiError::RNotPositiveDefinite)
    ));
}

#[test]
fn asymmetric_q_and_r() {
    let (a, b, _, r) = di();
    let q = dmatrix![1.0, 0.5; 0.0, 1.0];
    assert!(matches!(
        care(&a, &b, &q, &r, None),
        Err(RiccatiError::NotSymmetric { which: "q" })
    ));
    let b2 = DMatrix::identity(2, 2);
    let r2 = dmatrix![1.0, 0.1; 0.0, 1.0];
    assert!(matches!(
        care(&a, &b2, &DMatrix::identity(2, 2), &r2, None),
        Err(RiccatiError::NotSymmetric { which: "r" })
    ));
    // Asymmetry at the rounding level is accepted (and symmetrised).
    let q_tiny = dmatrix![1.0, 1e-17; 0.0, 1.0];
    assert!(care(&a, &b, &q_tiny, &r, None).is_ok());
}

#[test]
fn unstabilisable_pair() {
    let a = dmatrix![1.0, 0.0; 0.0, -1.0];
    let b = dmatrix![0.0; 1.0];
    let q = DMatrix::identity(2, 2);
    let r = dmatrix![1.0];
    assert!(matches!(
        care(&a, &b, &q, &r, None),
        Err(RiccatiError::NotStabilisable)
    ));
    assert!(matches!(
        care_sign_function(&a, &b, &q, &r, None),
        Err(RiccatiError::NotStabilisable)
    ));
    // Any gain leaves the eigenvalue +1 in place.
    let k0 = dmatrix![0.0, 1.0];
    assert!(matches!(
        care_newton_kleinman(&a, &b, &q, &r, None, &k0),
        Err(RiccatiError::NotStabilisable)
    ));
}

#[test]
fn hamiltonian_on_imaginary_axis() {
    // Undamped oscillator, no input: Hamiltonian eigenvalues ±i.
    let a = dmatrix![0.0, 1.0; -1.0, 0.0];
    let b = dmatrix![0.0; 0.0];
    let q = DMatrix::identity(2, 2);
    let r = dmatrix![1.0];
    assert!(matches!(
        care(&a, &b, &q, &r, None),
        Err(RiccatiError::NotStabilisable)
    ));
}

#[test]
fn non_stabilising_initial_gain() {
    let (a, b, q, r) = di();
    let k0 = dmatrix![-1.0, 1.0];
    assert!(matches!(
        care_newton_kleinman(&a, &b, &q, &r, None, &k0),
        Err(RiccatiError::NotStabilisable)
    ));
}

#[test]
fn nan_entries_are_named() {
    let (a, b, q, r) = di();
    let mut a_nan = a.clone();
    a_nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        care(&a_nan, &b, &q, &r, None),
        Err(RiccatiError::NonFinite { which: "a" })
    ));
    let mut q_inf = q.clone();
    q_inf[(1, 1)] = f64::INFINITY;
    assert!(matches!(
        care(&a, &b, &q_inf, &r, None),
        Err(RiccatiError::NonFinite { which: "q" })
    ));
    let nan_n = dmatrix![f64::NAN; 0.0];
    assert!(matches!(
        care(&a, &b, &q, &r, Some(&nan_n)),
        Err(RiccatiError::NonFinite { which: "n" })
    ));
    let k0 = dmatrix![f64::NAN, 1.0];
    assert!(matches!(
        care_newton_kleinman(&a, &b, &q, &r, None, &k0),
        Err(RiccatiError::NonFinite { which: "k0" })
    ));
}
