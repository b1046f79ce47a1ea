//! The gain-scheduled inner pressure loops of the linear axis (seed 001 section 3.1,
//! eq. 13-16): nonlinear H2-optimal feedback of one muscle's pressure from Lukes' power
//! series ([`pamkit_hjb`]), tabulated over the carriage position and velocity.
//!
//! With `u = R T mdot` as input, the pressure dynamics of eq. 3 (module
//! [`crate::plant::pressure`]) of the muscle with contraction `dl(x_s)` and contraction rate
//! `dl'(x_s')` is
//!
//! ```text
//!   p' = n (u - p V_dl(dl, p) dl') / (V(dl, p) + n p V_p(dl, p))          (eq. 13)
//! ```
//!
//! (for the seed's volume, linear in `p`, this is `n (u - k1 p - k2 p²)/(k3 + k4 p)`). It is
//! expanded about the expansion pressure `p0` to degree 5 in `p - p0` (eq. 14), in the
//! scaled variables `ξ = (p - p0) / 1 bar` and `ν = (u - u0) / u_s`, where `u0 = p0 V_dl dl'`
//! holds `p0` (so the origin is an equilibrium) and `u_s = R T mdot_max` is the valve's full
//! flow. The cost is `J = 1/2 ∫ (q ξ² + ν²) dt` (eq. 15 in scaled units, `q = q_p (1 bar)²`,
//! `r_p u_s² = 1`), synthesised to degree 3 (`u_FB = Σ_{j=1..3} u⁽ʲ⁾`) at every point of a
//! `(x_s, x_s')` grid: the coefficients `k1..k4` of eq. 13 depend on them.
//!
//! Online (eq. 16), the valve receives `R T mdot = u_FF(p_d, p_d') + u_FB(p) - u_FB(p_d)`,
//! with [`PressureLoopTable::feedback_w`] giving `u_FB` in watts (`R T mdot`, J/s).
//!
//! Defaults ([`PressureLoopSettings::default`]) and where they come from:
//! - left muscle: seed 001 Fig. 2 shows the left muscle's law;
//! - expansion pressure 4 bar absolute: the mean pressure of seed 001's experiment
//!   (section 6), the middle of the 1-7 bar range of section 2.1;
//! - Taylor degree 5 and synthesis degree 3: seed 001 eq. 14 and section 3.1;
//! - pressure tolerance 0.1 bar (Bryson's rule `q = (1 bar / 0.1 bar)²` against the full
//!   valve flow as the input unit): the seed reports about 0.12 bar pressure tracking error,
//!   so 0.1 bar is the resolution the loop must care about;
//! - positions 0.02-0.29 m: the stroke of seed 001's experiment; velocities -0.4..0.4 m/s:
//!   its fastest move (0.27 m in 2 s, rest-to-rest) peaks near 0.3 m/s, plus margin.

use crate::error::{require_positive, Error};
use crate::plant::drive::Side;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::muscle::P_ATM_PA;
use crate::plant::pressure::GasParams;
use nalgebra::dmatrix;
use pamkit_hjb::{GridAxis, HjbError, PolySystem, ScheduledTable};
use pamkit_poly::Poly;
use serde::{Deserialize, Serialize};

/// One bar in pascals: the unit of the scaled pressure deviation `ξ`.
pub const BAR_PA: f64 = 1e5;

/// Which muscle of the linear axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MuscleSide {
    /// The left muscle, contraction `dl = x_s`.
    Left,
    /// The right muscle, contraction `dl = dl_max - x_s`.
    Right,
}

/// Settings of the pressure-loop synthesis (defaults: see the module docs and each field). As
/// JSON (`pamkit synth pressure-table --settings`, a table's metadata), a field left out takes
/// its default and an unknown one is an error naming it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PressureLoopSettings {
    /// The muscle: left (seed 001 Fig. 2).
    pub side: MuscleSide,
    /// Expansion pressure `p0`, bar absolute: 4 (seed 001 section 6 mean pressure).
    pub expansion_pressure_bar: f64,
    /// Degree of the Taylor expansion in pressure: 5 (seed 001 eq. 14).
    pub taylor_degree: u32,
    /// Degree of the feedback: 3 (seed 001 section 3.1).
    pub degree: u32,
    /// Pressure error worth a fully open valve in the cost, bar: 0.1 (Bryson's rule; seed 001
    /// reports about 0.12 bar of pressure tracking error).
    pub pressure_tolerance_bar: f64,
    /// Carriage position range of the grid, m: 0.02-0.29 (seed 001 section 6 stroke).
    pub position_m: [f64; 2],
    /// Carriage velocity range of the grid, m/s: -0.4..0.4 (seed 001's fastest move peaks
    /// near 0.3 m/s).
    pub velocity_mps: [f64; 2],
}

impl Default for PressureLoopSettings {
    fn default() -> Self {
        PressureLoopSettings {
            side: MuscleSide::Left,
            expansion_pressure_bar: 4.0,
            taylor_degree: 5,
            degree: 3,
            pressure_tolerance_bar: 0.1,
            position_m: [0.02, 0.29],
            velocity_mps: [-0.4, 0.4],
        }
    }
}

/// The pressure-loop problem of one muscle of a linear-axis rig.
#[derive(Clone, Debug)]
pub struct PressureLoop {
    settings: PressureLoopSettings,
    volume: Poly,
    gas: GasParams,
    side: Side,
    input_scale_w: f64,
}

impl PressureLoop {
    /// Validates the rig and the settings.
    pub fn new(params: &LinearAxisParams, settings: PressureLoopSettings) -> Result<Self, Error> {
        let drive = params.build()?;
        require_positive("expansion_pressure_bar", settings.expansion_pressure_bar)?;
        require_positive("pressure_tolerance_bar", settings.pressure_tolerance_bar)?;
        // Both degrees size every grid point's polynomials (and `degree + 1` must not overflow).
        crate::limits::check(&pamkit_hjb::limits::DEGREE, "degree", settings.degree)?;
        crate::limits::check(
            &crate::limits::TAYLOR_DEGREE,
            "taylor_degree",
            settings.taylor_degree,
        )?;
        if settings.taylor_degree < settings.degree + 1 {
            return Err(Error::invalid(
                "taylor_degree",
                format!("must be at least degree + 1 = {}", settings.degree + 1),
            ));
        }
        for (field, r) in [
            ("position_m", settings.position_m),
            ("velocity_mps", settings.velocity_mps),
        ] {
            if !(r[0].is_finite() && r[1].is_finite() && r[1] > r[0]) {
                return Err(Error::invalid(field, "must be [min, max] with max > min"));
            }
        }
        let side = drive.sides[match settings.side {
            MuscleSide::Left => 0,
            MuscleSide::Right => 1,
        }];
        Ok(PressureLoop {
            volume: drive.muscle.params().volume_m3.clone(),
            gas: drive.gas,
            side,
            input_scale_w: drive.gas.rt() * drive.valve.max_flow_kgps(),
            settings,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &PressureLoopSettings {
        &self.settings
    }

    /// `u_s = R T mdot_max`, W: the unit of the scaled input `ν`.
    pub fn input_scale_w(&self) -> f64 {
        self.input_scale_w
    }

    /// The scaled problem `ξ' = F(ξ, ν)`, `J = 1/2 ∫ (q ξ² + ν²) dt` at carriage position
    /// `x_s_m` and velocity `v_mps` (polynomials in `(ξ, ν)`).
    ///
    /// # Errors
    /// [`HjbError::Invalid`] naming `volume_m3` if the chamber's effective volume
    /// `V + n p V_p` is not positive at the expansion pressure.
    pub fn problem(&self, x_s_m: f64, v_mps: f64) -> Result<PolySystem, HjbError> {
        let deg = self.settings.taylor_degree;
        let n = self.gas.polytropic_exponent;
        let p0 = self.settings.expansion_pressure_bar * BAR_PA;
        let dl = self.side.contraction(x_s_m);
        let dl_rate = self.side.contraction_gain * v_mps;
        let xi = Poly::variable(2, 0);
        let nu = Poly::variable(2, 1);
        // Volume polynomials are in (dl, gauge pressure); substitute p = p0 + 1 bar ξ.
        let subs = [
            Poly::constant(2, dl),
            &Poly::constant(2, p0 - P_ATM_PA) + &xi.scale(BAR_PA),
        ];
        let at = |p: &Poly| {
            p.compose_truncated(&subs, deg)
                .map_err(|e| HjbError::invalid("volume_m3", e.to_string()))
        };
        let v = at(&self.volume)?;
        let v_dl = at(&self.volume.derivative(0))?;
        let v_p = at(&self.volume.derivative(1))?;
        let p = &Poly::constant(2, p0) + &xi.scale(BAR_PA);
        let denominator = &v + &p.mul_truncated(&v_p, deg).scale(n);
        let effective_volume = denominator.constant_term();
        if effective_volume.is_nan() || effective_volume <= 0.0 {
            return Err(HjbError::invalid(
                "volume_m3",
                format!(
                    "V + n p dV/dp = {} m^3 at x_s = {x_s_m} m, p = {p0} Pa must be > 0",
                    denominator.constant_term()
                ),
            ));
        }
        let drift = p.mul_truncated(&v_dl, deg).scale(-dl_rate);
        let hold = -drift.constant_term();
        let numerator = &(&drift + &Poly::constant(2, hold)) + &nu.scale(self.input_scale_w);
        let reciprocal = denominator
            .reciprocal_truncated(deg)
            .map_err(|e| HjbError::invalid("volume_m3", e.to_string()))?;
        let rate = numerator.mul_truncated(&reciprocal, deg).scale(n / BAR_PA);
        let q = (1.0 / self.settings.pressure_tolerance_bar).powi(2);
        PolySystem::new(1, vec![rate], dmatrix![q], dmatrix![1.0], None, None)
    }

    /// Synthesises the table on a `points[0] × points[1]` grid over (position, velocity),
    /// in parallel, calling `progress` once per grid point.
    pub fn synthesise_table(
        &self,
        points: [usize; 2],
        progress: &(dyn Fn() + Sync),
    ) -> Result<PressureLoopTable, Error> {
        let s = &self.settings;
        let axes = [
            GridAxis {
                name: "x_s_m".into(),
                min: s.position_m[0],
                max: s.position_m[1],
                points: points[0],
            },
            GridAxis {
                name: "xdot_s_mps".into(),
                min: s.velocity_mps[0],
                max: s.velocity_mps[1],
                points: points[1],
            },
        ];
        let mut table =
            ScheduledTable::synthesise(axes, s.degree, |x, v| self.problem(x, v), progress)?;
        let meta = TableMetadata {
            rig: "linear-axis".into(),
            state: "xi = (p - expansion_pressure) / 1 bar".into(),
            input: "nu = R T mdot_FB / input_scale_w".into(),
            input_scale_w: self.input_scale_w,
            settings: s.clone(),
        };
        table.metadata =
            serde_json::to_value(&meta).map_err(|e| Error::invalid("metadata", e.to_string()))?;
        Ok(PressureLoopTable { table, meta })
    }
}

/// What a pressure table's `metadata` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableMetadata {
    /// The rig (`linear-axis`).
    pub rig: String,
    /// The table's state variable.
    pub state: String,
    /// The table's input variable.
    pub input: String,
    /// `u_s = R T mdot_max`, W.
    pub input_scale_w: f64,
    /// The settings it was synthesised with.
    pub settings: PressureLoopSettings,
}

/// A synthesised pressure-loop table with its physical scaling.
#[derive(Clone, Debug)]
pub struct PressureLoopTable {
    /// The scheduled law in the scaled variables `(ξ, ν)` over `(x_s, x_s')`.
    pub table: ScheduledTable,
    /// Its metadata.
    pub meta: TableMetadata,
}

impl PressureLoopTable {
    /// Reads a table written by `pamkit synth pressure-table` (JSON text).
    pub fn from_json(text: &str) -> Result<PressureLoopTable, Error> {
        let table = ScheduledTable::from_json(text)?;
        let meta: TableMetadata = serde_json::from_value(table.metadata.clone())
            .map_err(|e| Error::invalid("metadata", e.to_string()))?;
        if table.nstates != 1 || table.ninputs != 1 {
            return Err(Error::invalid("nstates", "a pressure table is scalar"));
        }
        Ok(PressureLoopTable { table, meta })
    }

    /// The feedback `u_FB = R T mdot_FB`, W, at carriage position `x_s_m`, velocity `v_mps`
    /// and absolute muscle pressure `p_pa` (bilinear in the scheduling variables, clamped to
    /// the grid). Allocates nothing.
    #[inline]
    pub fn feedback_w(&self, x_s_m: f64, v_mps: f64, p_pa: f64) -> f64 {
        let xi = (p_pa - self.meta.settings.expansion_pressure_bar * BAR_PA) / BAR_PA;
        let mut nu = [0.0];
        self.table.control(x_s_m, v_mps, &[xi], &mut nu);
        nu[0] * self.meta.input_scale_w
    }
}
