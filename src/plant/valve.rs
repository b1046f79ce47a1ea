//! Proportional 5/3 flow-control valve: a static nonlinear characteristic from command voltage
//! and chamber pressure to mass flow, and its inverse (seed 001 section 5.2: "the inverse valve
//! characteristic depends both on the commanded mass flow and on the measured internal
//! pressure").
//!
//! The spool opening is `s = clamp((u - u0) / u_fs, -1, 1)`; `s > 0` connects the muscle to
//! the supply, `s < 0` to the exhaust. Flow through the open orifice follows ISO 6358:
//!
//! ```text
//!   q(p1 -> p2) = C p1 psi(p2 / p1),  psi(r) = 1                            r <= b (choked)
//!                                     psi(r) = sqrt(1 - ((r - b)/(1 - b))^2)  b < r < r_l
//!                                     psi(r) linear to 0 at r = 1              r_l <= r <= 1
//! ```
//!
//! and `mdot = s q(p_supply -> p)` for `s >= 0`, `mdot = s q(p -> p_exhaust)` for `s < 0`,
//! with flow reversing sign when the pressure drop does. The short linear ("laminar") stretch
//! near `r = 1` (ISO 6358-3) keeps the derivative finite at equal pressures. Spool dynamics are
//! neglected (the valve's bandwidth is far above the muscles').

use crate::error::{require_positive, Error};
use crate::plant::model::lift;
use pamkit_poly::Scalar;
use serde::{Deserialize, Serialize};

/// Density of air at ANR standard conditions (20 C, 1 atm), kg/m^3, used by ISO 6358 to
/// convert a standard volume flow into mass flow.
pub const ANR_DENSITY_KG_PER_M3: f64 = 1.185;

/// Valve parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveParams {
    /// Command voltage of the closed mid position, V: 5 V (Festo MPYE-5, the servo valve named
    /// in seed 002, section II; 0-10 V command range).
    pub neutral_v: f64,
    /// Voltage offset from neutral that opens the valve fully, V: 5 V (MPYE-5 range).
    pub full_scale_v: f64,
    /// Standard nominal flow, l/min (ANR), at 6 bar gauge inlet and 1 bar drop: 700 l/min
    /// (Festo MPYE-5-1/8-HF datasheet).
    pub nominal_flow_l_per_min: f64,
    /// Critical pressure ratio `b` of ISO 6358: 0.3, a typical value for spool valves (no
    /// datasheet value is published for the MPYE).
    pub critical_pressure_ratio: f64,
    /// Pressure ratio where the linear stretch to zero flow starts: 0.999 (keeps the flow
    /// derivative finite; affects only the last 0.1 % of pressure drop).
    pub laminar_pressure_ratio: f64,
    /// Supply pressure, absolute Pa: 7 bar (seed 001 section 2.1, maximum muscle pressure).
    pub supply_pa: f64,
    /// Exhaust pressure, absolute Pa: 1 bar (seed 001 section 1, atmosphere).
    pub exhaust_pa: f64,
}

impl Default for ValveParams {
    fn default() -> Self {
        ValveParams {
            neutral_v: 5.0,
            full_scale_v: 5.0,
            nominal_flow_l_per_min: 700.0,
            critical_pressure_ratio: 0.3,
            laminar_pressure_ratio: 0.999,
            supply_pa: 7.0e5,
            exhaust_pa: 1.0e5,
        }
    }
}

impl ValveParams {
    /// Validates the parameters.
    pub fn validate(&self) -> Result<(), Error> {
        require_positive("full_scale_v", self.full_scale_v)?;
        require_positive("nominal_flow_l_per_min", self.nominal_flow_l_per_min)?;
        require_positive("supply_pa", self.supply_pa)?;
        require_positive("exhaust_pa", self.exhaust_pa)?;
        if !self.neutral_v.is_finite() {
            return Err(Error::invalid("neutral_v", "must be finite"));
        }
        let b = self.critical_pressure_ratio;
        if !(b > 0.0 && b < 1.0) {
            return Err(Error::invalid(
                "critical_pressure_ratio",
                format!("must lie in (0, 1), got {b}"),
            ));
        }
        let rl = self.laminar_pressure_ratio;
        if !(rl > b && rl < 1.0) {
            return Err(Error::invalid(
                "laminar_pressure_ratio",
                format!("must lie in (critical_pressure_ratio, 1), got {rl}"),
            ));
        }
        if self.supply_pa <= self.exhaust_pa {
            return Err(Error::invalid(
                "supply_pa",
                format!("must exceed exhaust_pa ({} Pa)", self.exhaust_pa),
            ));
        }
        Ok(())
    }

    /// Mass conductance `C`, kg/(s Pa), from the nominal flow: ISO 6358 at p1 = 7 bar absolute,
    /// p2 = 6 bar absolute, `mdot_N = rho_ANR Q_N = C p1 psi(p2/p1)`.
    pub fn conductance(&self) -> f64 {
        let q_n_m3ps = self.nominal_flow_l_per_min / 1000.0 / 60.0;
        let (p1, p2) = (7.0e5, 6.0e5);
        ANR_DENSITY_KG_PER_M3 * q_n_m3ps / (p1 * self.psi(p2 / p1).0)
    }

    /// `psi(r)` and `dpsi/dr` for `0 <= r <= 1`.
    fn psi(&self, r: f64) -> (f64, f64) {
        let b = self.critical_pressure_ratio;
        let rl = self.laminar_pressure_ratio;
        if r <= b {
            (1.0, 0.0)
        } else if r < rl {
            let s = (r - b) / (1.0 - b);
            let root = (1.0 - s * s).sqrt();
            (root, -s / ((1.0 - b) * root))
        } else {
            let sl = (rl - b) / (1.0 - b);
            let psi_l = (1.0 - sl * sl).sqrt();
            (psi_l * (1.0 - r) / (1.0 - rl), -psi_l / (1.0 - rl))
        }
    }

    /// `psi(r)` and its derivative in the critical ratio, `dpsi/db`, for `0 <= r <= 1`.
    pub fn psi_db(&self, r: f64) -> (f64, f64) {
        let b = self.critical_pressure_ratio;
        let rl = self.laminar_pressure_ratio;
        // On the elliptic stretch: s = (r - b)/(1 - b), ds/db = (r - 1)/(1 - b)^2.
        let elliptic = |r: f64| {
            let s = (r - b) / (1.0 - b);
            let root = (1.0 - s * s).sqrt();
            (root, -s * (r - 1.0) / ((1.0 - b) * (1.0 - b) * root))
        };
        if r <= b {
            (1.0, 0.0)
        } else if r < rl {
            elliptic(r)
        } else {
            let (psi_l, dpsi_l) = elliptic(rl);
            let w = (1.0 - r) / (1.0 - rl);
            (psi_l * w, dpsi_l * w)
        }
    }

    /// The mass flow into a chamber at absolute pressure `p_pa` for command `u_v` per unit
    /// conductance, `G = mdot / C` (Pa), and `dG/db`: for a fixed critical ratio the flow is
    /// linear in `C`, which is how a log determines both (`crate::identify::pressure_fit`).
    pub fn unit_flow_db(&self, u_v: f64, p_pa: f64) -> (f64, f64) {
        let (scale, r) = self.flow_geometry(u_v, p_pa);
        let (psi, dpsi) = self.psi_db(r);
        (scale * psi, scale * dpsi)
    }

    /// What of the flow does not depend on the critical ratio: `G = scale psi(r)`, with the
    /// signed opening times the upstream pressure as `scale` (Pa) and the pressure ratio `r`
    /// across the orifice.
    pub fn flow_geometry(&self, u_v: f64, p_pa: f64) -> (f64, f64) {
        let s = ((u_v - self.neutral_v) / self.full_scale_v).clamp(-1.0, 1.0);
        let (p1, p2) = if s >= 0.0 {
            (self.supply_pa, p_pa)
        } else {
            (p_pa, self.exhaust_pa)
        };
        if p1 >= p2 {
            (s * p1, p2 / p1)
        } else {
            (-s * p2, p1 / p2)
        }
    }

    fn psi_generic<T: Scalar>(&self, r: T) -> T {
        let b = self.critical_pressure_ratio;
        let rl = self.laminar_pressure_ratio;
        if r.re() <= b {
            T::one()
        } else if r.re() < rl {
            let s = (r - b) / (1.0 - b);
            (T::one() - s * s).sqrt()
        } else {
            let sl = (rl - b) / (1.0 - b);
            (T::one() - r) * ((1.0 - sl * sl).sqrt() / (1.0 - rl))
        }
    }
}

/// A validated valve with its conductance precomputed.
#[derive(Clone, Copy, Debug)]
pub struct Valve {
    params: ValveParams,
    conductance: f64,
}

/// Mass flow and its partials.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlowPartials {
    /// Mass flow into the muscle, kg/s.
    pub mdot: f64,
    /// `dmdot/du`, kg/(s V).
    pub d_u: f64,
    /// `dmdot/dp`, kg/(s Pa).
    pub d_p: f64,
}

impl Valve {
    /// Validates the parameters.
    pub fn new(params: ValveParams) -> Result<Valve, Error> {
        params.validate()?;
        Ok(Valve {
            conductance: params.conductance(),
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ValveParams {
        &self.params
    }

    /// Largest mass flow the valve delivers (choked from the supply), kg/s.
    pub fn max_flow_kgps(&self) -> f64 {
        self.conductance * self.params.supply_pa
    }

    /// The largest `|dmdot/dp|` anywhere (fully open, in the linear stretch near equal
    /// pressures), kg/(s Pa): it sets the fastest pressure mode of a chamber.
    pub fn max_flow_sensitivity(&self) -> f64 {
        let rl = self.params.laminar_pressure_ratio;
        self.conductance * self.params.psi(rl).0 / (1.0 - rl)
    }

    /// Spool opening `s in [-1, 1]` and `ds/du`.
    fn opening(&self, u_v: f64) -> (f64, f64) {
        let s = (u_v - self.params.neutral_v) / self.params.full_scale_v;
        if s.abs() < 1.0 {
            (s, 1.0 / self.params.full_scale_v)
        } else {
            (s.signum(), 0.0)
        }
    }

    /// Signed orifice flow from `p1` to `p2` and its partials `(q, dq/dp1, dq/dp2)`.
    fn orifice(&self, p1: f64, p2: f64) -> (f64, f64, f64) {
        let c = self.conductance;
        if p1 >= p2 {
            let r = p2 / p1;
            let (psi, dpsi) = self.params.psi(r);
            (c * p1 * psi, c * (psi - r * dpsi), c * dpsi)
        } else {
            let (q, dq2, dq1) = self.orifice(p2, p1);
            (-q, -dq1, -dq2)
        }
    }

    fn orifice_generic<T: Scalar>(&self, p1: T, p2: T) -> T {
        if p1.re() >= p2.re() {
            p1 * self.params.psi_generic(p2 / p1) * self.conductance
        } else {
            -(p2 * self.params.psi_generic(p1 / p2) * self.conductance)
        }
    }

    /// Mass flow into a chamber at absolute pressure `p_pa` for command `u_v`.
    #[inline]
    pub fn mass_flow<T: Scalar>(&self, u_v: T, p_pa: T) -> T {
        let s_raw = (u_v - self.params.neutral_v) / self.params.full_scale_v;
        let s = if s_raw.re() > 1.0 {
            T::one()
        } else if s_raw.re() < -1.0 {
            -T::one()
        } else {
            s_raw
        };
        if s.re() >= 0.0 {
            s * self.orifice_generic(lift(self.params.supply_pa), p_pa)
        } else {
            s * self.orifice_generic(p_pa, lift(self.params.exhaust_pa))
        }
    }

    /// Mass flow with its analytic partials.
    #[inline]
    pub fn mass_flow_partials(&self, u_v: f64, p_pa: f64) -> FlowPartials {
        let (s, ds) = self.opening(u_v);
        let (q, dq_dp) = if s >= 0.0 {
            let (q, _, dq2) = self.orifice(self.params.supply_pa, p_pa);
            (q, dq2)
        } else {
            let (q, dq1, _) = self.orifice(p_pa, self.params.exhaust_pa);
            (q, dq1)
        };
        FlowPartials {
            mdot: s * q,
            d_u: ds * q,
            d_p: s * dq_dp,
        }
    }

    /// The inverse valve characteristic: the command that delivers `mdot_kgps` into a chamber
    /// at `p_pa`, saturated to the command range. Where the requested direction cannot flow
    /// (filling at or above supply, venting at or below exhaust) the valve is closed.
    pub fn command_for(&self, mdot_kgps: f64, p_pa: f64) -> f64 {
        let s = self.required_opening(mdot_kgps, p_pa);
        let s = if s.is_finite() {
            s.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        self.command_for_opening(s)
    }

    /// The unsaturated spool opening `s` (`|s| <= 1` is reachable) that delivers `mdot_kgps`
    /// into a chamber at `p_pa`; infinite where the direction cannot flow at all (filling at or
    /// above supply, venting at or below exhaust), 0 for zero flow.
    pub fn required_opening(&self, mdot_kgps: f64, p_pa: f64) -> f64 {
        let p = &self.params;
        if mdot_kgps == 0.0 {
            return 0.0;
        }
        let q = if mdot_kgps > 0.0 {
            self.orifice(p.supply_pa, p_pa).0
        } else {
            self.orifice(p_pa, p.exhaust_pa).0
        };
        if q > 0.0 {
            mdot_kgps / q
        } else {
            f64::INFINITY.copysign(mdot_kgps)
        }
    }

    /// The command voltage of spool opening `s`.
    pub fn command_for_opening(&self, s: f64) -> f64 {
        self.params.neutral_v + self.params.full_scale_v * s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use num_dual::Dual64;

    fn valve() -> Valve {
        Valve::new(ValveParams::default()).unwrap()
    }

    #[test]
    fn nominal_flow_is_reproduced_at_the_iso_test_point() {
        // Fully open from 7 bar abs into 6 bar abs must give the datasheet's 700 l/min (ANR).
        let v = valve();
        let mdot = v.mass_flow(10.0, 6.0e5);
        let q_l_per_min = mdot / ANR_DENSITY_KG_PER_M3 * 1000.0 * 60.0;
        assert_relative_eq!(q_l_per_min, 700.0, max_relative = 1e-12);
    }

    #[test]
    fn choked_flow_does_not_depend_on_downstream_pressure() {
        let v = valve();
        // p2/p1 = 1/7 and 2/7 are both below b = 0.3.
        assert_relative_eq!(v.mass_flow(10.0, 1.0e5), v.mass_flow(10.0, 2.0e5));
        assert_relative_eq!(v.mass_flow(10.0, 1.0e5), v.max_flow_kgps());
        // Venting is symmetric in construction: from 7 bar into 1 bar, half open.
        assert_relative_eq!(v.mass_flow(2.5, 7.0e5), -0.5 * v.max_flow_kgps());
        assert_eq!(v.mass_flow(5.0, 4.0e5), 0.0);
    }

    #[test]
    fn partials_match_dual_numbers() {
        let v = valve();
        for &(u, p) in &[
            (7.3, 3.2e5),
            (6.0, 6.5e5),
            (3.1, 4.4e5),
            (1.0, 1.5e5),
            (9.0, 1.2e5),
        ] {
            let fp = v.mass_flow_partials(u, p);
            let du = v.mass_flow(Dual64::from(u).derivative(), Dual64::from(p));
            let dp = v.mass_flow(Dual64::from(u), Dual64::from(p).derivative());
            assert_relative_eq!(fp.mdot, du.re, max_relative = 1e-14);
            assert_relative_eq!(fp.d_u, du.eps, max_relative = 1e-12);
            assert_relative_eq!(fp.d_p, dp.eps, max_relative = 1e-10, epsilon = 1e-16);
        }
    }

    #[test]
    fn unit_flow_is_the_flow_per_conductance_and_its_b_derivative_matches_differences() {
        let params = ValveParams::default();
        let v = valve();
        for &(u, p) in &[
            (7.3, 3.2e5),
            (6.0, 6.999e5),
            (3.1, 4.4e5),
            (1.0, 1.5e5),
            (9.0, 1.2e5),
        ] {
            let (g, dg) = params.unit_flow_db(u, p);
            assert_relative_eq!(
                g * params.conductance(),
                v.mass_flow(u, p),
                max_relative = 1e-12
            );
            let h = 1e-6;
            let at = |b: f64| {
                ValveParams {
                    critical_pressure_ratio: b,
                    ..params
                }
                .unit_flow_db(u, p)
                .0
            };
            let b = params.critical_pressure_ratio;
            let fd = (at(b + h) - at(b - h)) / (2.0 * h);
            assert_relative_eq!(dg, fd, max_relative = 1e-6, epsilon = 1e-3);
        }
    }

    #[test]
    fn inverse_characteristic_round_trips() {
        let v = valve();
        for &p in &[1.3e5, 3.0e5, 5.5e5, 6.8e5] {
            for &u in &[1.0, 3.7, 4.9, 5.0, 5.2, 8.8] {
                let mdot = v.mass_flow(u, p);
                assert_relative_eq!(v.command_for(mdot, p), u, epsilon = 1e-9);
            }
        }
        // Requests beyond the valve's capacity saturate.
        assert_relative_eq!(v.command_for(1.0, 3.0e5), 10.0);
        // Filling a chamber already at supply pressure is impossible: closed.
        assert_relative_eq!(v.command_for(1e-3, 7.0e5), 5.0);
    }

    #[test]
    fn invalid_parameters_name_the_field() {
        let p = ValveParams {
            critical_pressure_ratio: 1.2,
            ..ValveParams::default()
        };
        let e = Valve::new(p).unwrap_err().to_string();
        assert!(e.contains("critical_pressure_ratio"), "{e}");
        let p = ValveParams {
            supply_pa: f64::NAN,
            ..ValveParams::default()
        };
        assert!(Valve::new(p).unwrap_err().to_string().contains("supply_pa"));
    }
}
