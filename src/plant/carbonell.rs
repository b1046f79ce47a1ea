//! The `carbonell-pma` rig of seed 000: one pneumatic muscle driving a mass,
//!
//! ```text
//!   x1' = x2
//!   x2' = (u - K(x1, delta) x1 - B(x2, delta) x2 + d) / M          (seed 000 eq. 1-3)
//!   K(x1, delta) = sum_j (a_j^- delta + a_j^+) x1^j,  a_j^+- = (a_ji +- a_jd) / 2   (eq. 18)
//!   B(x2, delta) = sum_j (b_j^- delta + b_j^+) x2^j
//! ```
//!
//! with `x1` the contraction (m), `u` the pressure-times-area force (N), `d` a disturbance
//! (N) and the smooth mode blend `delta(x2) = tanh(x2 / v_b)` between inflation
//! (`x2 > 0`, `delta -> 1`) and deflation (`delta -> -1`).
//!
//! The seed takes its coefficients from an earlier report and does not list them. The
//! defaults come from the published three-element model of the same family (Serres et al.
//! 2009, `data/pma-three-element-serres2009.csv`), contraction standing for inflation and
//! relaxation for deflation:
//! - `K(x1)`: Serres give `K(P)` and `F_ce(P)`; along the static equilibrium `K x = F_ce`
//!   every pressure 150-550 kPa gives a pair `(x = F_ce/K, K)`, 17-61 mm of contraction; a
//!   least-squares quadratic in `x` through 41 such pairs is `K(x1)` for both modes (Serres'
//!   spring does not depend on the direction of motion); it reproduces `F_ce` along the
//!   equilibrium within 3.5 % (largest at the kink of Serres' two-piece `K(P)` at 314 kPa);
//! - `B`: constant 2.90 N s/mm in contraction, 1.57 N s/mm in relaxation (Serres' branch
//!   below 372 kPa), as the constant coefficients of the quadratics;
//! - `M = 10 lb = 4.536 kg` and the disturbance `0.1 sin(2 pi 10 t)`: seed 000 section 6;
//! - `v_b = 1 mm/s`: an engineering choice, well below the tracking velocities, so the blend
//!   is a smoothed sign;
//! - initial state: 40 mm contraction at rest, with the input that holds it (`u = K x`).
//!
//! The embedded Serres table is split by hand rather than read with the `csv` crate (which
//! reads the user's files, `crate::table`): it is a constant compiled into the binary, with
//! no quotes or missing cells, that the tests parse in full, so a reader's error handling
//! would guard against input that cannot occur.

use crate::error::{require_finite, require_positive, Error};
use crate::plant::disturbance::DisturbanceParams;
use crate::plant::model::ContinuousModel;
use nalgebra::{SMatrix, SVector};
use pamkit_identification::{fit_polynomial, LsSettings};
use pamkit_poly::Scalar;
use serde::{Deserialize, Serialize};

/// The embedded Serres et al. (2009) table.
pub const SERRES_2009_CSV: &str = include_str!("../../data/pma-three-element-serres2009.csv");

/// Parameters of the single-muscle rig.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarbonellParams {
    /// Driven mass `M`, kg.
    pub mass_kg: f64,
    /// `K` coefficients `a_0, a_1, a_2` in inflation (N/m, N/m^2, N/m^3).
    pub spring_inflation: [f64; 3],
    /// `K` coefficients in deflation.
    pub spring_deflation: [f64; 3],
    /// `B` coefficients `b_0, b_1, b_2` in inflation (N s/m, N s^2/m^2, N s^3/m^3).
    pub damping_inflation: [f64; 3],
    /// `B` coefficients in deflation.
    pub damping_deflation: [f64; 3],
    /// Blend velocity `v_b` of `delta = tanh(x2 / v_b)`, m/s.
    pub blend_velocity_mps: f64,
    /// Disturbance `d(t)`, N.
    pub disturbance: DisturbanceParams,
    /// Initial contraction, m (at rest).
    pub initial_contraction_m: f64,
}

/// One pound, kg (exact, by definition).
pub const POUND_KG: f64 = 0.453_592_37;

/// One row of the Serres table: `quantity = intercept + slope * p` on `[p_min, p_max]` kPa.
#[derive(Clone, Debug, PartialEq)]
pub struct SerresRow {
    /// `spring_k` (N/mm), `damping_b_contraction`, `damping_b_relaxation` (N s/mm) or
    /// `contractile_force_fce` (N).
    pub quantity: String,
    /// Constant part.
    pub intercept: f64,
    /// Coefficient of the pressure in kPa.
    pub slope: f64,
    /// Lower end of the validity range, kPa.
    pub p_min_kpa: f64,
    /// Upper end of the validity range, kPa.
    pub p_max_kpa: f64,
}

/// Parses an affine expression in `p` such as `32.7 - 0.0321*p` or `2.91*p + 44.6`.
fn parse_affine(expr: &str) -> Option<(f64, f64)> {
    let compact: String = expr.chars().filter(|c| !c.is_whitespace()).collect();
    let (mut intercept, mut slope) = (0.0, 0.0);
    let mut rest = compact.as_str();
    while !rest.is_empty() {
        let sign = if rest.starts_with('-') { -1.0 } else { 1.0 };
        rest = rest.trim_start_matches(['+', '-']);
        let end = rest.find(['+', '-']).unwrap_or(rest.len());
        let (term, tail) = rest.split_at(end);
        match term.strip_suffix("*p") {
            Some(c) => slope += sign * c.parse::<f64>().ok()?,
            None => intercept += sign * term.parse::<f64>().ok()?,
        }
        rest = tail;
    }
    Some((intercept, slope))
}

/// The embedded Serres table, parsed.
pub fn serres_table() -> Vec<SerresRow> {
    SERRES_2009_CSV
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let (intercept, slope) = parse_affine(f[2]).expect("embedded table is affine in p");
            SerresRow {
                quantity: f[0].to_string(),
                intercept,
                slope,
                p_min_kpa: f[3].parse().expect("numeric"),
                p_max_kpa: f[4].parse().expect("numeric"),
            }
        })
        .collect()
}

/// Evaluates `quantity` of the Serres table at pressure `p_kpa` (first row whose range holds it).
fn serres(table: &[SerresRow], quantity: &str, p_kpa: f64) -> f64 {
    table
        .iter()
        .find(|r| r.quantity == quantity && (r.p_min_kpa..=r.p_max_kpa).contains(&p_kpa))
        .map(|r| r.intercept + r.slope * p_kpa)
        .expect("pressure inside the embedded table's range")
}

/// The quadratic `K(x1)` fitted along Serres' static equilibrium (see the module docs),
/// coefficients in N/m, N/m^2, N/m^3.
pub fn serres_spring_polynomial() -> Result<[f64; 3], Error> {
    let table = serres_table();
    let (xs, ks): (Vec<f64>, Vec<f64>) = (0..=40)
        .map(|i| {
            let p = 150.0 + 10.0 * i as f64;
            let k = serres(&table, "spring_k", p);
            let f_ce = serres(&table, "contractile_force_fce", p);
            (f_ce / k * 1e-3, k * 1e3)
        })
        .unzip();
    let basis = [vec![0], vec![1], vec![2]];
    let fit = fit_polynomial(&[&xs], &ks, &basis, &LsSettings::default())?;
    let c = fit.coefficients();
    Ok([c[0], c[1], c[2]])
}

/// Serres' damping in contraction and relaxation at low pressure (150 kPa), N s/m.
pub fn serres_damping() -> (f64, f64) {
    let table = serres_table();
    (
        serres(&table, "damping_b_contraction", 150.0) * 1e3,
        serres(&table, "damping_b_relaxation", 150.0) * 1e3,
    )
}

impl Default for CarbonellParams {
    fn default() -> Self {
        let k = serres_spring_polynomial().expect("the Serres curve is well posed");
        let (b_contraction, b_relaxation) = serres_damping();
        CarbonellParams {
            mass_kg: 10.0 * POUND_KG,
            spring_inflation: k,
            spring_deflation: k,
            damping_inflation: [b_contraction, 0.0, 0.0],
            damping_deflation: [b_relaxation, 0.0, 0.0],
            blend_velocity_mps: 1e-3,
            disturbance: DisturbanceParams {
                constant: 0.0,
                amplitude: 0.1,
                frequency_hz: 10.0,
            },
            initial_contraction_m: 0.04,
        }
    }
}

/// The validated single-muscle model.
#[derive(Clone, Debug)]
pub struct CarbonellPma {
    params: CarbonellParams,
    k_plus: [f64; 3],
    k_minus: [f64; 3],
    b_plus: [f64; 3],
    b_minus: [f64; 3],
}

fn split(inflation: &[f64; 3], deflation: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
    (
        std::array::from_fn(|j| 0.5 * (inflation[j] + deflation[j])),
        std::array::from_fn(|j| 0.5 * (inflation[j] - deflation[j])),
    )
}

/// `sum_j (c^- delta + c^+) z^j` and its partials in `z` and `delta`.
#[inline]
fn blended<T: Scalar>(plus: &[f64; 3], minus: &[f64; 3], z: T, delta: T) -> T {
    let c = |j: usize| delta * minus[j] + plus[j];
    c(0) + z * c(1) + z * z * c(2)
}

impl CarbonellPma {
    /// Validates the parameters.
    pub fn new(params: CarbonellParams) -> Result<CarbonellPma, Error> {
        require_positive("mass_kg", params.mass_kg)?;
        require_positive("blend_velocity_mps", params.blend_velocity_mps)?;
        require_finite("initial_contraction_m", params.initial_contraction_m)?;
        for (name, c) in [
            ("spring_inflation", &params.spring_inflation),
            ("spring_deflation", &params.spring_deflation),
            ("damping_inflation", &params.damping_inflation),
            ("damping_deflation", &params.damping_deflation),
        ] {
            for (j, v) in c.iter().enumerate() {
                require_finite(&format!("{name}[{j}]"), *v)?;
            }
        }
        params
            .disturbance
            .validate()
            .map_err(|e| e.within("disturbance"))?;
        let (k_plus, k_minus) = split(&params.spring_inflation, &params.spring_deflation);
        let (b_plus, b_minus) = split(&params.damping_inflation, &params.damping_deflation);
        Ok(CarbonellPma {
            params,
            k_plus,
            k_minus,
            b_plus,
            b_minus,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &CarbonellParams {
        &self.params
    }

    /// Spring stiffness `K(x1, delta(x2))`, N/m.
    pub fn stiffness(&self, x1: f64, x2: f64) -> f64 {
        let delta = (x2 / self.params.blend_velocity_mps).tanh();
        blended(&self.k_plus, &self.k_minus, x1, delta)
    }

    /// The input that holds contraction `x1` at rest: `u = K(x1) x1` (deflation and inflation
    /// blend equally at `x2 = 0`).
    pub fn holding_input(&self, x1: f64) -> f64 {
        self.stiffness(x1, 0.0) * x1
    }

    /// The initial state `(x1, x2)`.
    pub fn initial_state(&self) -> SVector<f64, 2> {
        SVector::from([self.params.initial_contraction_m, 0.0])
    }
}

impl ContinuousModel<2, 1> for CarbonellPma {
    fn rhs<T: Scalar>(&self, x: &[T; 2], u: &[T; 1], d: T) -> [T; 2] {
        let (x1, x2) = (x[0], x[1]);
        let delta = (x2 / self.params.blend_velocity_mps).tanh();
        let k = blended(&self.k_plus, &self.k_minus, x1, delta);
        let b = blended(&self.b_plus, &self.b_minus, x2, delta);
        [x2, (u[0] - k * x1 - b * x2 + d) / self.params.mass_kg]
    }

    fn jacobians(
        &self,
        x: &SVector<f64, 2>,
        _u: &SVector<f64, 1>,
        _d: f64,
    ) -> (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 1>) {
        let (x1, x2) = (x[0], x[1]);
        let vb = self.params.blend_velocity_mps;
        let delta = (x2 / vb).tanh();
        let ddelta = (1.0 - delta * delta) / vb;
        let coef = |plus: &[f64; 3], minus: &[f64; 3], j: usize| minus[j] * delta + plus[j];
        let (kp, km, bp, bm) = (&self.k_plus, &self.k_minus, &self.b_plus, &self.b_minus);
        let k = coef(kp, km, 0) + x1 * coef(kp, km, 1) + x1 * x1 * coef(kp, km, 2);
        let dk_dx1 = coef(kp, km, 1) + 2.0 * x1 * coef(kp, km, 2);
        let dk_ddelta = km[0] + x1 * km[1] + x1 * x1 * km[2];
        let b = coef(bp, bm, 0) + x2 * coef(bp, bm, 1) + x2 * x2 * coef(bp, bm, 2);
        let db_dx2 = coef(bp, bm, 1) + 2.0 * x2 * coef(bp, bm, 2);
        let db_ddelta = bm[0] + x2 * bm[1] + x2 * x2 * bm[2];
        let m = self.params.mass_kg;
        let a = SMatrix::<f64, 2, 2>::new(
            0.0,
            1.0,
            -(k + x1 * dk_dx1) / m,
            -(x1 * dk_ddelta * ddelta + b + x2 * db_dx2 + x2 * db_ddelta * ddelta) / m,
        );
        (a, SMatrix::<f64, 2, 1>::new(0.0, 1.0 / m))
    }
}
