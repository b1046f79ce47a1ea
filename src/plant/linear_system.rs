//! Linear time-invariant SISO plant models: transfer functions, state-space
//! realisations and zero-order-hold discretisation.
//!
//! # Maths
//!
//! A [`TransferFunction`] stores coefficients in **descending** powers of `s`,
//! as printed in papers: `G(s) = (b_m s^m + … + b_0) / (a_n s^n + … + a_0)`.
//!
//! [`StateSpace::from_transfer_function`] builds the controllable canonical
//! form. After dividing by `a_n` and splitting off the feedthrough
//! `d = b_n / a_n` (non-zero only for biproper `G`), the strictly proper rest
//! `(β_{n-1} s^{n-1} + … + β_0) / (s^n + α_{n-1} s^{n-1} + … + α_0)` becomes
//!
//! ```text
//!     ⎡-α_{n-1} -α_{n-2} … -α_0⎤        ⎡1⎤
//! A = ⎢   1        0     …   0 ⎥,   B = ⎢0⎥,   C = [β_{n-1} … β_0],   D = [d]
//!     ⎢           ⋱            ⎥        ⎢⋮⎥
//!     ⎣   0     …     1      0 ⎦        ⎣0⎦
//! ```
//!
//! i.e. the state is `x = [ξ^{(n-1)}, …, ξ', ξ]` with `ξ` the output of
//! `1/den(s)`; this is the ordering of the appendix of seed 002.
//!
//! The frequency response is `G(jω) = C (jωI − A)^{-1} B + D` and the DC gain
//! `G(0) = D − C A^{-1} B`.
//!
//! [`StateSpace::discretize_zoh`] holds the input constant over each sample
//! period `T`: `x_{k+1} = A_d x_k + B_d u_k` with `A_d = e^{AT}` and
//! `B_d = ∫_0^T e^{Aτ} dτ B`, both read off one matrix exponential
//!
//! ```text
//! exp( ⎡A  B⎤ T ) = ⎡A_d  B_d⎤
//!      ⎣0  0⎦       ⎣ 0    I ⎦
//! ```
//!
//! The discrete DC gain is `D + C (I − A_d)^{-1} B_d`.

use nalgebra::{Complex, DMatrix, DVector};

mod discrete;
mod transfer_function;

pub use discrete::DiscreteStateSpace;
pub use transfer_function::TransferFunction;

/// Errors from building or analysing linear models; each message names the
/// offending field or coefficient.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearSystemError {
    /// Coefficient vector `.0` (`"num"` or `"den"`) is empty.
    #[error("{0} must have at least one coefficient")]
    EmptyCoefficients(&'static str),
    /// Coefficient `.0[.1] = .2` (descending powers) is NaN or infinite.
    #[error("{0}[{1}] = {2} is not finite")]
    NonFiniteCoefficient(&'static str, usize, f64),
    /// The leading denominator coefficient `den[0]` is zero.
    #[error("den[0] (leading denominator coefficient) must be nonzero")]
    ZeroLeadingDenominator,
    /// Improper TF: numerator degree `.0` exceeds denominator degree `.1`.
    #[error("improper transfer function: num has degree {0} but den has degree {1} (need deg num <= deg den)")]
    Improper(usize, usize),
    /// DC gain undefined: the denominator's constant term `den[.0]` is 0.
    #[error("dc gain undefined: den[{0}] (constant term) is 0, so G has a pole at s = 0")]
    PoleAtOrigin(usize),
    /// Matrix `.0` (e.g. `"a"`, `"I - ad"`) is singular; `.1` says why it
    /// had to be inverted.
    #[error("{0} is singular: {1}")]
    Singular(&'static str, &'static str),
    /// Matrix field `.0` has shape `.1` (rows, cols) instead of `.2`.
    #[error("{0} is {r}x{c}, expected {er}x{ec}", r = .1.0, c = .1.1, er = .2.0, ec = .2.1)]
    DimensionMismatch(&'static str, (usize, usize), (usize, usize)),
    /// Matrix `.0` has a NaN or infinite entry.
    #[error("{0} contains a non-finite entry")]
    NonFiniteMatrix(&'static str),
    /// The sample time `ts_s` (seconds) is not finite and positive.
    #[error("ts_s = {0} must be finite and > 0")]
    InvalidSampleTime(f64),
    /// Unknown Ikerlan model name `.0`.
    #[error("unknown Ikerlan linear model {0:?}; valid names are g0, g3n, g6 (case-insensitive)")]
    UnknownModel(String),
}

fn check_finite(field: &'static str, v: &[f64]) -> Result<(), LinearSystemError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(LinearSystemError::NonFiniteCoefficient(field, i, v[i])),
        None => Ok(()),
    }
}

fn all_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}

/// `C[0, :] · x` without allocating.
fn siso_output(c: &DMatrix<f64>, x: &DVector<f64>) -> f64 {
    (0..x.len()).map(|j| c[(0, j)] * x[j]).sum()
}

/// Solves `m x = rhs[:, 0]`; `err` if `m` is singular or the result not finite.
fn solve_finite(
    m: DMatrix<f64>,
    rhs: &DMatrix<f64>,
    err: LinearSystemError,
) -> Result<DVector<f64>, LinearSystemError> {
    if m.nrows() == 0 {
        return Ok(DVector::zeros(0));
    }
    let x = m.lu().solve(&rhs.column(0).into_owned());
    x.filter(|x| x.iter().all(|v| v.is_finite())).ok_or(err)
}

/// Continuous-time state-space model `x' = A x + B u`, `y = C x + D u`.
///
/// Fields are public for controller design; [`StateSpace::new`] validates
/// them. The methods use the first input and first output (SISO channel) and
/// panic if the fields were later mutated into inconsistent shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix, `n × n`.
    pub a: DMatrix<f64>,
    /// Input matrix, `n × m`.
    pub b: DMatrix<f64>,
    /// Output matrix, `p × n`.
    pub c: DMatrix<f64>,
    /// Feedthrough matrix, `p × m`.
    pub d: DMatrix<f64>,
}

fn check_matrix(
    matrix: &'static str,
    m: &DMatrix<f64>,
    (rows, cols): (usize, usize),
) -> Result<(), LinearSystemError> {
    if m.shape() != (rows, cols) {
        return Err(LinearSystemError::DimensionMismatch(
            matrix,
            m.shape(),
            (rows, cols),
        ));
    }
    if !all_finite(m) {
        return Err(LinearSystemError::NonFiniteMatrix(matrix));
    }
    Ok(())
}

impl StateSpace {
    /// Validates shapes (`a` n×n, `b` n×m, `c` p×n, `d` p×m, `m, p >= 1`) and
    /// finiteness.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, LinearSystemError> {
        let (n, (p, m)) = (a.nrows(), d.shape());
        check_matrix("d", &d, (p.max(1), m.max(1)))?;
        check_matrix("a", &a, (n, n))?;
        check_matrix("b", &b, (n, m))?;
        check_matrix("c", &c, (p, n))?;
        Ok(Self { a, b, c, d })
    }

    /// Controllable canonical realisation of `tf` (see the module docs).
    pub fn from_transfer_function(tf: &TransferFunction) -> Self {
        let n = tf.order();
        let lead = tf.den[0];
        let alpha: Vec<f64> = tf.den.iter().map(|c| c / lead).collect();
        let mut beta = vec![0.0; n + 1 - tf.num.len()];
        beta.extend(tf.num.iter().map(|c| c / lead));
        let d0 = beta[0];
        let a = DMatrix::from_fn(n, n, |i, j| match i {
            0 => -alpha[j + 1],
            _ if j + 1 == i => 1.0,
            _ => 0.0,
        });
        let b = DMatrix::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
        let c = DMatrix::from_fn(1, n, |_, j| beta[j + 1] - d0 * alpha[j + 1]);
        let d = DMatrix::from_element(1, 1, d0);
        Self { a, b, c, d }
    }

    /// Number of states `n`.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// `G(jω) = C (jωI − A)^{-1} B + D` by a complex LU solve (independent of
    /// any transfer-function evaluation). Non-finite when `jω` is an
    /// eigenvalue of `A`.
    pub fn frequency_response(&self, omega_rad_s: f64) -> Complex<f64> {
        let n = self.order();
        let d = Complex::new(self.d[(0, 0)], 0.0);
        if n == 0 {
            return d;
        }
        let jw = Complex::new(0.0, omega_rad_s);
        let m = DMatrix::from_fn(n, n, |i, j| {
            let diag = if i == j { jw } else { Complex::new(0.0, 0.0) };
            diag - self.a[(i, j)]
        });
        let rhs = DVector::from_fn(n, |i, _| Complex::new(self.b[(i, 0)], 0.0));
        match m.lu().solve(&rhs) {
            Some(x) => (0..n).map(|j| x[j] * self.c[(0, j)]).sum::<Complex<f64>>() + d,
            None => Complex::new(f64::NAN, f64::NAN),
        }
    }

    /// Static gain `D − C A^{-1} B`; error if `A` is singular.
    pub fn dc_gain(&self) -> Result<f64, LinearSystemError> {
        let why = "the dc gain D - C A^-1 B needs A invertible (pole at s = 0)";
        let x = solve_finite(
            self.a.clone(),
            &self.b,
            LinearSystemError::Singular("a", why),
        )?;
        Ok(self.d[(0, 0)] - siso_output(&self.c, &x))
    }

    /// Zero-order-hold discretisation with sample time `ts_s` (seconds) via
    /// `exp([[A, B], [0, 0]]·ts_s)`.
    pub fn discretize_zoh(&self, ts_s: f64) -> Result<DiscreteStateSpace, LinearSystemError> {
        if !(ts_s.is_finite() && ts_s > 0.0) {
            return Err(LinearSystemError::InvalidSampleTime(ts_s));
        }
        let (n, m) = (self.order(), self.b.ncols());
        let mut aug = DMatrix::zeros(n + m, n + m);
        aug.view_mut((0, 0), (n, n)).copy_from(&(&self.a * ts_s));
        aug.view_mut((0, n), (n, m)).copy_from(&(&self.b * ts_s));
        let e = Some(aug)
            .filter(all_finite)
            .map(|aug| aug.exp())
            .filter(all_finite)
            .ok_or(LinearSystemError::NonFiniteMatrix(
                "exp([[a, b], [0, 0]] * ts_s)",
            ))?;
        Ok(DiscreteStateSpace {
            ad: e.view((0, 0), (n, n)).into_owned(),
            bd: e.view((0, n), (n, m)).into_owned(),
            c: self.c.clone(),
            d: self.d.clone(),
            ts_s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
        TransferFunction::new(num.to_vec(), den.to_vec()).unwrap()
    }

    #[test]
    fn zoh_first_order_matches_closed_form() {
        let ss = StateSpace::from_transfer_function(&tf(&[1.0], &[1.0, 1.0]));
        for ts in [1e-3, 0.002, 0.1, 1.0, 5.0] {
            let dss = ss.discretize_zoh(ts).unwrap();
            assert_relative_eq!(dss.ad[(0, 0)], (-ts).exp(), max_relative = 1e-13);
            assert_relative_eq!(dss.bd[(0, 0)], -(-ts).exp_m1(), max_relative = 1e-12);
            assert_eq!(dss.ts_s, ts);
        }
    }

    #[test]
    fn zoh_double_integrator_matches_closed_form() {
        // 1/s^2 with x = [ξ', ξ]: x1' = u, x2' = x1, y = x2.
        let ss = StateSpace::from_transfer_function(&tf(&[1.0], &[1.0, 0.0, 0.0]));
        assert_eq!(ss.c, DMatrix::from_row_slice(1, 2, &[0.0, 1.0]));
        for ts in [0.002, 0.5, 3.0] {
            let dss = ss.discretize_zoh(ts).unwrap();
            let ad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, ts, 1.0]);
            let bd = DMatrix::from_column_slice(2, 1, &[ts, ts * ts / 2.0]);
            assert_relative_eq!(dss.ad, ad, epsilon = 1e-14, max_relative = 1e-13);
            assert_relative_eq!(dss.bd, bd, epsilon = 1e-14, max_relative = 1e-13);
        }
    }

    #[test]
    fn discrete_dc_gain_equals_continuous_for_stable_tf() {
        // Poles -1 ± 2j; G(0) = 3/5 and 1/5 by hand.
        for (num, g0) in [(vec![1.0, 3.0], 0.6), (vec![2.0, 3.0, 1.0], 0.2)] {
            let g = tf(&num, &[1.0, 2.0, 5.0]);
            let ss = StateSpace::from_transfer_function(&g);
            assert_relative_eq!(ss.dc_gain().unwrap(), g0, max_relative = 1e-12);
            for ts in [0.002, 0.05, 0.7] {
                let dc = ss.discretize_zoh(ts).unwrap().dc_gain().unwrap();
                assert_relative_eq!(dc, g0, max_relative = 1e-9);
            }
        }
    }

    #[test]
    fn biproper_tf_splits_off_feedthrough() {
        // (4s + 6)/(2s + 2) = 2 + 1/(s + 1).
        let g = tf(&[4.0, 6.0], &[2.0, 2.0]);
        let ss = StateSpace::from_transfer_function(&g);
        assert_eq!((ss.a[(0, 0)], ss.b[(0, 0)]), (-1.0, 1.0));
        assert_eq!((ss.c[(0, 0)], ss.d[(0, 0)]), (1.0, 2.0));
        let w = 1.0;
        let expected = 2.0 + 1.0 / Complex::new(1.0, w);
        assert_relative_eq!(
            (ss.frequency_response(w) - expected).norm(),
            0.0,
            epsilon = 1e-15
        );
        // A step at k = 0 appears at once through D: y_0 = 2.
        let y = ss.discretize_zoh(0.1).unwrap().simulate(&[1.0, 1.0]);
        assert_eq!(y[0], 2.0);
        assert_relative_eq!(y[1], 2.0 + 1.0 - (-0.1f64).exp(), max_relative = 1e-13);
    }

    #[test]
    fn static_gain_and_leading_num_zeros() {
        let g = tf(&[0.0, 0.0, 3.0], &[2.0]);
        assert_eq!((g.num(), g.order()), (&[3.0][..], 0));
        let ss = StateSpace::from_transfer_function(&g);
        assert_eq!(ss.frequency_response(10.0), Complex::new(1.5, 0.0));
        assert_eq!(ss.discretize_zoh(0.01).unwrap().simulate(&[2.0]), vec![3.0]);
        assert_eq!(ss.dc_gain(), Ok(1.5));
        assert_eq!(ss.discretize_zoh(0.01).unwrap().dc_gain(), Ok(1.5));
    }

    #[test]
    fn bad_transfer_functions_are_rejected_with_field_names() {
        let err = |n: &[f64], d: &[f64]| {
            TransferFunction::new(n.to_vec(), d.to_vec())
                .unwrap_err()
                .to_string()
        };
        let improper = err(&[1.0, 0.0, 0.0], &[1.0, 1.0]);
        assert!(improper.contains("improper") && improper.contains("num has degree 2"));
        assert!(err(&[1.0], &[0.0, 1.0, 1.0]).contains("den[0]"));
        assert!(err(&[1.0, f64::NAN], &[1.0, 1.0]).contains("num[1] = NaN"));
        assert!(err(&[1.0], &[1.0, f64::INFINITY]).contains("den[1] = inf"));
        assert!(err(&[], &[1.0]).contains("num"));
        assert!(err(&[1.0], &[]).contains("den"));
    }

    #[test]
    fn bad_sample_times_and_integrators_give_errors() {
        let ss = StateSpace::from_transfer_function(&tf(&[1.0], &[1.0, 1.0]));
        for ts in [0.0, -0.002, f64::NAN, f64::INFINITY] {
            assert!(ss
                .discretize_zoh(ts)
                .unwrap_err()
                .to_string()
                .contains("ts_s"));
        }
        // Absurd but finite ts: an error or a finite model, never a panic.
        match ss.discretize_zoh(1e300) {
            Ok(dss) => assert!(dss.ad.iter().chain(dss.bd.iter()).all(|v| v.is_finite())),
            Err(e) => assert!(e.to_string().contains("ts_s"), "{e}"),
        }
        let integ = tf(&[1.0], &[1.0, 0.0]);
        assert!(integ.dc_gain().unwrap_err().to_string().contains("den[1]"));
        let ss = StateSpace::from_transfer_function(&integ);
        assert!(ss
            .dc_gain()
            .unwrap_err()
            .to_string()
            .starts_with("a is singular"));
        let dss = ss.discretize_zoh(0.1).unwrap();
        assert!(dss.dc_gain().unwrap_err().to_string().contains("I - ad"));
    }

    #[test]
    fn state_space_new_checks_shapes() {
        let z = |r, c| DMatrix::<f64>::zeros(r, c);
        assert!(StateSpace::new(z(2, 2), z(2, 1), z(1, 2), z(1, 1)).is_ok());
        let e = StateSpace::new(z(2, 2), z(3, 1), z(1, 2), z(1, 1)).unwrap_err();
        assert_eq!(e.to_string(), "b is 3x1, expected 2x1");
        let e = StateSpace::new(z(2, 2), z(2, 1), z(1, 2), z(0, 0)).unwrap_err();
        assert_eq!(e.to_string(), "d is 0x0, expected 1x1");
        let mut a = z(2, 2);
        a[(1, 0)] = f64::NAN;
        let e = StateSpace::new(a, z(2, 1), z(1, 2), z(1, 1)).unwrap_err();
        assert_eq!(e.to_string(), "a contains a non-finite entry");
    }
}
