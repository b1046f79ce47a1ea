//! Carriage mass and friction from a dynamic log: seed 001 eq. 5 with the friction of
//! `crate::plant::friction` and a constant force `c_0` (a level error of the force model or a
//! constant load; written as the rig's constant disturbance `-c_0`),
//!
//! ```text
//!   m a + d_v v + F_c tanh(v / v_s) + c_0 = F(x, p_l) - F(dl_max - x, p_r)
//! ```
//!
//! linear in `(m, d_v, F_c, c_0)` with the force characteristic `F` known (from the static
//! log), solved by least squares (the identification crate's QR of the column-scaled design).
//! With the mass given (the carriage weighed), `m a` moves to the right and `(d_v, F_c, c_0)`
//! remain. Without a static log the force is the base rig's times an unknown scale `s_F`, and
//! the mass must be given: `s_F F_base - d_v v - F_c tanh(v / v_s) - c_0 = m a`.
//!
//! Position, velocity, acceleration and the pressures are Savitzky-Golay estimates (degree 3,
//! the window of [`MotionSignals::new`]); one row is kept per window, so that neighbouring
//! rows share no samples and the residuals are close to independent, which the standard
//! errors assume. The smoothing velocity `v_s` is not fitted: it shapes the friction within a
//! few mm/s of rest, below what a 10 um encoder's differentiated counts resolve; it is kept
//! from the base rig.

use crate::error::Error;
use crate::identify::rig_logs::DynamicLog;
use crate::plant::friction::FrictionParams;
use crate::plant::muscle::Muscle;
use faer::Mat;
use pamkit_identification::savgol::{SavGol, SavGolSettings};
use pamkit_identification::{least_squares, LsSettings};

/// The smallest peak acceleration that identifies the mass, m/s^2: 0.1 (against the 10 um
/// encoder's differentiated noise of about 0.01 m/s^2 after the 41-sample filter).
pub const MIN_ACCELERATION_MPS2: f64 = 0.1;
/// The smallest peak speed that identifies the friction, m/s: 0.02 (4 times the default
/// smoothing velocity, where the Coulomb part has reached its level).
pub const MIN_SPEED_MPS: f64 = 0.02;

/// Fewest rows per unknown: 10 (with fewer the residual's variance, and so every standard
/// error, rests on a handful of degrees of freedom).
pub const MIN_ROWS_PER_UNKNOWN: usize = 10;

/// Smoothed motion and pressures of one log.
#[derive(Clone, Debug)]
pub struct MotionSignals {
    /// Position, m.
    pub x: Vec<f64>,
    /// Velocity, m/s.
    pub v: Vec<f64>,
    /// Acceleration, m/s^2.
    pub a: Vec<f64>,
    /// Pressures, absolute Pa.
    pub p: [Vec<f64>; 2],
    /// Filter half window, samples.
    pub half_window: usize,
}

impl MotionSignals {
    /// Savitzky-Golay estimates over `2 half_window + 1` samples (degree 3).
    pub fn new(log: &DynamicLog, half_window: usize) -> Result<MotionSignals, Error> {
        let settings = SavGolSettings {
            half_window,
            degree: 3,
        };
        let filter = |order: u32, y: &[f64]| -> Result<Vec<f64>, Error> {
            SavGol::new(settings, order)
                .and_then(|f| f.apply(y, log.dt))
                .map_err(|e| Error::invalid(&log.label, e.to_string()))
        };
        Ok(MotionSignals {
            x: filter(0, &log.x_m)?,
            v: filter(1, &log.x_m)?,
            a: filter(2, &log.x_m)?,
            p: [filter(0, &log.p_pa[0])?, filter(0, &log.p_pa[1])?],
            half_window,
        })
    }

    /// The rows kept: one per window, away from the ends.
    fn rows(&self) -> impl Iterator<Item = usize> + '_ {
        let m = self.half_window;
        (m..self.x.len().saturating_sub(m)).step_by(2 * m + 1)
    }
}

/// What is known of the force and the mass.
#[derive(Clone, Copy, Debug)]
pub enum MechanicsCase<'a> {
    /// Force characteristic known (static log); mass fitted.
    ForceKnown(&'a Muscle),
    /// Force characteristic known and mass given.
    BothKnown(&'a Muscle, f64),
    /// Mass given, force = `s_F` times this muscle's.
    MassKnown(&'a Muscle, f64),
}

impl<'a> MechanicsCase<'a> {
    fn muscle(self) -> &'a Muscle {
        match self {
            MechanicsCase::ForceKnown(m)
            | MechanicsCase::BothKnown(m, _)
            | MechanicsCase::MassKnown(m, _) => m,
        }
    }

    /// The coefficient fitted before the friction's, with its unit: the mass, the force scale
    /// or none.
    fn lead(self) -> Option<(&'static str, &'static str)> {
        match self {
            MechanicsCase::ForceKnown(_) => Some(("carriage_mass_kg", "kg")),
            MechanicsCase::BothKnown(..) => None,
            MechanicsCase::MassKnown(..) => Some(("muscle_force_scale", "1")),
        }
    }

    /// One row of the module docs' regression at acceleration `a` and net muscle force
    /// `net`: the lead column (if any), the sign of the friction and offset columns, and the
    /// left-hand side.
    fn row(self, a: f64, net: f64) -> (Option<f64>, f64, f64) {
        match self {
            MechanicsCase::ForceKnown(_) => (Some(a), 1.0, net),
            MechanicsCase::BothKnown(_, m) => (None, 1.0, net - m * a),
            MechanicsCase::MassKnown(_, m) => (Some(net), -1.0, m * a),
        }
    }
}

/// The fitted carriage.
#[derive(Clone, Debug)]
pub struct MechanicsFit {
    /// `(name, value, standard error, unit)` of each fitted coefficient.
    pub parameters: Vec<(&'static str, f64, f64, &'static str)>,
    /// Mass, kg (fitted or given).
    pub mass_kg: f64,
    /// Viscous and Coulomb friction (N s/m, N).
    pub friction: (f64, f64),
    /// Constant force `c_0`, N.
    pub offset_n: f64,
    /// Force scale `s_F` (1 unless fitted).
    pub force_scale: f64,
}

/// Fits the carriage of the module docs to `signals` (one per log), for stroke `dl_max` and
/// friction smoothing `friction.smoothing_velocity`.
pub fn fit_mechanics(
    signals: &[MotionSignals],
    dl_max: f64,
    friction: &FrictionParams,
    case: MechanicsCase<'_>,
) -> Result<MechanicsFit, Error> {
    let vs = friction.smoothing_velocity;
    let muscle = case.muscle();
    let q = 3 + usize::from(case.lead().is_some());
    let (mut phi, mut y): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let (mut peak_a, mut peak_v) = (0.0f64, 0.0f64);
    for s in signals {
        for k in s.rows() {
            let (x, v, a) = (s.x[k], s.v[k], s.a[k]);
            peak_a = peak_a.max(a.abs());
            peak_v = peak_v.max(v.abs());
            let net = muscle.force(x, s.p[0][k]) - muscle.force(dl_max - x, s.p[1][k]);
            let (lead, sign, lhs) = case.row(a, net);
            phi.extend(lead);
            phi.extend([v, (v / vs).tanh(), 1.0].map(|c| sign * c));
            y.push(lhs);
        }
    }
    let needs_acceleration = !matches!(case, MechanicsCase::BothKnown(..));
    if needs_acceleration && peak_a < MIN_ACCELERATION_MPS2 {
        let what = match case {
            MechanicsCase::MassKnown(..) => "muscle force scale",
            _ => "carriage mass",
        };
        return Err(Error::invalid(
            what,
            format!(
                "the log has no acceleration above {MIN_ACCELERATION_MPS2} m/s^2 (peak \
                 {peak_a:.3} m/s^2): excite the carriage (steps of differential pressure)"
            ),
        ));
    }
    if peak_v < MIN_SPEED_MPS {
        return Err(Error::invalid(
            "viscous and Coulomb friction",
            format!(
                "the log has no speed above {MIN_SPEED_MPS} m/s (peak {peak_v:.4} m/s): the \
                 carriage must move"
            ),
        ));
    }
    if y.len() < MIN_ROWS_PER_UNKNOWN * q {
        return Err(Error::invalid(
            "carriage mass and friction",
            format!(
                "the logs give {} rows of one filter window each for {q} unknowns; at least \
                 {} are needed (a longer log, or a faster sample rate)",
                y.len(),
                MIN_ROWS_PER_UNKNOWN * q
            ),
        ));
    }
    let design = Mat::<f64>::from_fn(y.len(), q, |i, j| phi[i * q + j]);
    let ls = least_squares(design.as_ref(), &y, None, &LsSettings::default())
        .map_err(|e| Error::invalid("carriage mass and friction", e.to_string()))?;
    let (th, se) = (&ls.theta, &ls.std_errors);
    // The friction and offset columns follow the lead one, if there is one.
    let k = q - 3;
    let mut parameters: Vec<_> = case
        .lead()
        .map(|(name, unit)| (name, th[0], se[0], unit))
        .into_iter()
        .collect();
    parameters.extend([
        ("friction.viscous", th[k], se[k], "N s/m"),
        ("friction.coulomb", th[k + 1], se[k + 1], "N"),
        ("force_offset_n", th[k + 2], se[k + 2], "N"),
    ]);
    let (mass_kg, force_scale) = match case {
        MechanicsCase::ForceKnown(_) => (th[0], 1.0),
        MechanicsCase::BothKnown(_, m) => (m, 1.0),
        MechanicsCase::MassKnown(_, m) => (m, th[0]),
    };
    Ok(MechanicsFit {
        parameters,
        mass_kg,
        friction: (th[k], th[k + 1]),
        offset_n: th[k + 2],
        force_scale,
    })
}
