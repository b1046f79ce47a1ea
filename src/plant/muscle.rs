//! A pneumatic muscle: its static force characteristic `F(dl, p)` and volume characteristic
//! `V(dl, p)` as bivariate polynomials (seed 001 eq. 2 and 4; seed 003 eq. 4 and 12).
//!
//! Variables of both polynomials: contraction length `dl` in metres (shortening from the
//! nominal length, negative = pre-stretch) and **gauge** pressure in pascals. The rigs carry
//! absolute pressure in their states (the thermodynamics needs it); the conversion happens
//! here, with the atmosphere at [`P_ATM_PA`].
//!
//! The force is clamped at zero, `F = max(F_poly, 0)` (seed 001 eq. 4: a muscle cannot push).

use crate::error::{require_positive, Error};
use crate::plant::model::positive_part;
use pamkit_poly::{Bivariate, Poly, Scalar};
use serde::{Deserialize, Serialize};

/// Atmospheric pressure, Pa: seed 001 section 1 ("discharged at atmospheric pressure, i.e.
/// 1 bar").
pub const P_ATM_PA: f64 = 1.0e5;

/// The serialisable description of a muscle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleParams {
    /// Nominal (unpressurised, unstretched) length, m.
    pub nominal_length_m: f64,
    /// Static tension force `F(dl_m, p_gauge_pa)` in N, before clamping at zero.
    pub force_n: Poly,
    /// Volume `V(dl_m, p_gauge_pa)` in m^3.
    pub volume_m3: Poly,
}

/// Values and partial derivatives of a characteristic at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Partials {
    /// Value.
    pub value: f64,
    /// Derivative with respect to the contraction length, per m.
    pub d_dl: f64,
    /// Derivative with respect to pressure, per Pa.
    pub d_p: f64,
}

/// Volume, its first partials and the second partials the pressure Jacobian needs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VolumePartials {
    /// `V`, m^3.
    pub v: f64,
    /// `dV/ddl`, m^2.
    pub v_dl: f64,
    /// `dV/dp`, m^3/Pa.
    pub v_p: f64,
    /// `d2V/ddl2`.
    pub v_dl_dl: f64,
    /// `d2V/ddl dp`.
    pub v_dl_p: f64,
    /// `d2V/dp2`.
    pub v_p_p: f64,
}

/// A validated muscle with the characteristics in dense Horner form (and the volume's
/// partial derivatives precomputed) for the simulation hot path.
#[derive(Clone, Debug)]
pub struct Muscle {
    params: MuscleParams,
    force: Bivariate,
    volume: Bivariate,
    volume_dl: Bivariate,
    volume_p: Bivariate,
}

impl Muscle {
    /// Validates the parameters (two-variable polynomials, positive length and volume at rest).
    pub fn new(params: MuscleParams) -> Result<Muscle, Error> {
        require_positive("nominal_length_m", params.nominal_length_m)?;
        for (field, poly) in [
            ("force_n", &params.force_n),
            ("volume_m3", &params.volume_m3),
        ] {
            if poly.nvars() != 2 {
                return Err(Error::invalid(
                    field,
                    format!(
                        "must have nvars = 2 (dl_m, p_gauge_pa), got {}",
                        poly.nvars()
                    ),
                ));
            }
        }
        let v0: f64 = params.volume_m3.eval(&[0.0, 0.0]);
        if !(v0.is_finite() && v0 > 0.0) {
            return Err(Error::invalid(
                "volume_m3",
                format!("volume at rest (dl = 0, p = 0) must be > 0, got {v0} m^3"),
            ));
        }
        Ok(Muscle {
            force: Bivariate::new(&params.force_n)?,
            volume: Bivariate::new(&params.volume_m3)?,
            volume_dl: Bivariate::new(&params.volume_m3.derivative(0))?,
            volume_p: Bivariate::new(&params.volume_m3.derivative(1))?,
            params,
        })
    }

    /// The parameters this muscle was built from.
    pub fn params(&self) -> &MuscleParams {
        &self.params
    }

    /// Tension force, N, at contraction `dl_m` and absolute pressure `p_abs_pa`.
    #[inline]
    pub fn force<T: Scalar>(&self, dl_m: T, p_abs_pa: T) -> T {
        positive_part(self.force.eval(dl_m, p_abs_pa - T::from(P_ATM_PA)))
    }

    /// Force and its partials (zero where the force is clamped).
    #[inline]
    pub fn force_partials(&self, dl_m: f64, p_abs_pa: f64) -> Partials {
        let (f, d_dl, d_p) = self.force.eval_with_gradient(dl_m, p_abs_pa - P_ATM_PA);
        if f > 0.0 {
            Partials {
                value: f,
                d_dl,
                d_p,
            }
        } else {
            Partials::default()
        }
    }

    /// Volume, m^3.
    #[inline]
    pub fn volume<T: Scalar>(&self, dl_m: T, p_abs_pa: T) -> T {
        self.volume.eval(dl_m, p_abs_pa - T::from(P_ATM_PA))
    }

    /// `(V, dV/ddl, dV/dp)` generically, for the pressure dynamics.
    #[inline]
    pub fn volume_first<T: Scalar>(&self, dl_m: T, p_abs_pa: T) -> (T, T, T) {
        self.volume
            .eval_with_gradient(dl_m, p_abs_pa - T::from(P_ATM_PA))
    }

    /// Volume with first and second partials.
    #[inline]
    pub fn volume_partials(&self, dl_m: f64, p_abs_pa: f64) -> VolumePartials {
        let pg = p_abs_pa - P_ATM_PA;
        let (v_dl, v_dl_dl, v_dl_p) = self.volume_dl.eval_with_gradient(dl_m, pg);
        let (v_p, _, v_p_p) = self.volume_p.eval_with_gradient(dl_m, pg);
        VolumePartials {
            v: self.volume.eval(dl_m, pg),
            v_dl,
            v_p,
            v_dl_dl,
            v_dl_p,
            v_p_p,
        }
    }
}
