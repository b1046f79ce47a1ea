//! What the robust controllers of seed 000 know about the single muscle: the mode-averaged
//! ("nominal") polynomials and bounds on what they leave out.
//!
//! Eq. 18 writes each coefficient as `a_j^- delta + a_j^+` with `a_j^+- = (a_ji +- a_jd) / 2`
//! and the mode blend `delta in [-1, 1]`; the controllers use `a_j^+` (the nominal
//! coefficient) and bound the unknown mode part by `|a_j^- delta| <= |a_j^-|` (Assumption 1 on
//! the part that is not compensated). The disturbance is bounded by `D = |d_0| + A`
//! (Assumption 2); the mass is the nominal `M` (seed 000 section 6: M = 10 lb). With zero
//! nominal coefficients the laws below reduce to the seed's uncompensated eq. 13 and 16.

use crate::plant::carbonell::CarbonellParams;

/// The nominal model and the bounds of its error.
#[derive(Clone, Debug, PartialEq)]
pub struct PmaBounds {
    /// Mass `M`, kg.
    pub mass_kg: f64,
    /// Nominal spring coefficients `a_j^+`, j = 0..2.
    pub spring: [f64; 3],
    /// Bounds `|a_j^-|` of the spring's unmodelled mode part.
    pub spring_bound: [f64; 3],
    /// Nominal damping coefficients `b_j^+`.
    pub damping: [f64; 3],
    /// Bounds `|b_j^-|`.
    pub damping_bound: [f64; 3],
    /// Disturbance bound `D` (Assumption 2), N.
    pub disturbance_bound_n: f64,
}

fn half(a: &[f64; 3], b: &[f64; 3], sign: f64) -> [f64; 3] {
    std::array::from_fn(|j| 0.5 * (a[j] + sign * b[j]))
}

impl PmaBounds {
    /// The knowledge a controller has of the rig `params` (see the module docs).
    pub fn of(params: &CarbonellParams) -> PmaBounds {
        let (ki, kd) = (&params.spring_inflation, &params.spring_deflation);
        let (bi, bd) = (&params.damping_inflation, &params.damping_deflation);
        PmaBounds {
            mass_kg: params.mass_kg,
            spring: half(ki, kd, 1.0),
            spring_bound: half(ki, kd, -1.0).map(f64::abs),
            damping: half(bi, bd, 1.0),
            damping_bound: half(bi, bd, -1.0).map(f64::abs),
            disturbance_bound_n: params.disturbance.constant.abs()
                + params.disturbance.amplitude.abs(),
        }
    }

    /// The nominal force `K^+(x1) x1 + B^+(x2) x2`, N.
    #[inline]
    pub fn nominal_force(&self, x1: f64, x2: f64) -> f64 {
        poly(&self.spring, x1) * x1 + poly(&self.damping, x2) * x2
    }

    /// The nominal stiffness `K^+(x1)` and its slope `dK^+/dx1`.
    #[inline]
    pub fn nominal_stiffness(&self, x1: f64) -> (f64, f64) {
        let a = &self.spring;
        (poly(a, x1), a[1] + 2.0 * a[2] * x1)
    }

    /// The bound of the unmodelled force, `sum_j |a_j^-| |x1|^(j+1) + |b_j^-| |x2|^(j+1) + D`.
    #[inline]
    pub fn force_error_bound(&self, x1: f64, x2: f64) -> f64 {
        let (a1, a2) = (x1.abs(), x2.abs());
        poly(&self.spring_bound, a1) * a1
            + poly(&self.damping_bound, a2) * a2
            + self.disturbance_bound_n
    }

    /// `phi(x) = sum over the non-zero bounds of x1^(2(j+1))` and `x2^(2(j+1))`: the weights of
    /// Young's inequality `|z a x^(j+1)| <= gamma z^2 x^(2(j+1)) + a^2 / (4 gamma)` (eq. 13).
    #[inline]
    pub fn young_weight(&self, x1: f64, x2: f64) -> f64 {
        let mut phi = 0.0;
        let (s1, s2) = (x1 * x1, x2 * x2);
        let (mut p1, mut p2) = (s1, s2);
        for j in 0..3 {
            if self.spring_bound[j] != 0.0 {
                phi += p1;
            }
            if self.damping_bound[j] != 0.0 {
                phi += p2;
            }
            p1 *= s1;
            p2 *= s2;
        }
        phi
    }

    /// `sum_j (|a_j^-|^2 + |b_j^-|^2)`: the numerator of Young's remainder.
    pub fn squared_bounds(&self) -> f64 {
        self.spring_bound
            .iter()
            .chain(&self.damping_bound)
            .map(|v| v * v)
            .sum()
    }
}

/// `c_0 + c_1 z + c_2 z^2`.
#[inline]
fn poly(c: &[f64; 3], z: f64) -> f64 {
    c[0] + z * (c[1] + z * c[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::carbonell::CarbonellPma;
    use crate::plant::model::ContinuousModel;

    #[test]
    fn nominal_plus_bound_covers_the_plant_in_both_modes() {
        let params = CarbonellParams::default();
        let plant = CarbonellPma::new(params.clone()).unwrap();
        let bounds = PmaBounds::of(&params);
        for &(x1, x2) in &[(0.02, 0.05), (0.06, -0.05), (0.04, 0.2), (0.03, -0.3)] {
            let m = params.mass_kg;
            let accel = plant.rhs::<f64>(&[x1, x2], &[0.0], 0.0)[1];
            let force = -accel * m;
            let miss = (force - bounds.nominal_force(x1, x2)).abs();
            let bound = bounds.force_error_bound(x1, x2) - bounds.disturbance_bound_n;
            assert!(miss <= bound * (1.0 + 1e-12), "{miss} > {bound}");
            assert!(miss > 0.5 * bound, "the bound is tight away from x2 = 0");
        }
    }
}
