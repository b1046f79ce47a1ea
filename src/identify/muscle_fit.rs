//! The muscle characteristics of a whole-rig fit from the static log: the force
//! `F1(dl) p - F2(dl)` of seed 001 eq. 4 (cubic and quintic, the datasheet fit's degrees) and
//! the volume `V(dl)(1 + b_1 p)` of seed 001 eq. 2 (cubic in `dl`), both muscles' samples
//! pooled.

use crate::error::Error;
use crate::identify::rig_logs::StaticLog;
use crate::identify::rig_report::{param, FittedParameter};
use crate::plant::muscle::MuscleParams;
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::volume::fit_volume_product;
use pamkit_identification::LsSettings;

/// Force below which a static sample counts as a slack muscle, N: three times the load cell's
/// noise ([`crate::identify::instruments::LOAD_CELL_NOISE_N`]).
pub const SLACK_THRESHOLD_N: f64 = 3.0 * crate::identify::instruments::LOAD_CELL_NOISE_N;

/// The static fits.
pub(crate) struct StaticFit {
    /// The muscle with the fitted force and volume.
    pub(crate) muscle: MuscleParams,
    /// RMS residuals of force (N) and volume (m^3).
    pub(crate) rmse: (f64, f64),
    /// Their coefficients.
    pub(crate) parameters: Vec<FittedParameter>,
}

/// The static fits of `log`, on the base muscle's nominal length.
pub(crate) fn fit_static(base: &MuscleParams, log: &StaticLog) -> Result<StaticFit, Error> {
    let label = |e: pamkit_identification::FitError, what: &str| {
        Error::invalid(format!("{}: {what}", log.label), e.to_string())
    };
    let form = ForceForm::default();
    // A slack muscle reads the load cell's noise about zero; its samples say nothing about the
    // polynomial (which is negative there). They are left out below three noise deviations,
    // and then, of what is left, where the first fit's polynomial is not positive (a slack
    // sample's noise can exceed three deviations: 0.13 % of them do).
    let fit_on = |keep: &dyn Fn(usize) -> bool| {
        let rows: Vec<usize> = (0..log.force_n.len()).filter(|&i| keep(i)).collect();
        let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        fit_force(
            &pick(&log.dl_m),
            &pick(&log.p_gauge_pa),
            &pick(&log.force_n),
            form,
            &LsSettings::default(),
        )
        .map_err(|e| label(e, "muscle force"))
    };
    let pulling = |i: usize| log.force_n[i] > SLACK_THRESHOLD_N;
    let first = fit_on(&pulling)?;
    let force =
        fit_on(&|i| pulling(i) && first.poly.eval(&[log.dl_m[i], log.p_gauge_pa[i]]) > 0.0)?;
    let volume = fit_volume_product(&log.dl_m, &log.p_gauge_pa, &log.volume_m3, 3, 1)
        .map_err(|e| label(e, "muscle volume"))?;
    let from = format!("{} (static)", log.label);
    let mut parameters: Vec<FittedParameter> = form
        .names()
        .iter()
        .zip(force.ls.theta.iter().zip(&force.ls.std_errors))
        .map(|(n, (&v, &s))| param(&format!("muscle.force_n[{n}]"), (v, s), "N", &from))
        .collect();
    let vnames = ["a_0", "a_1", "a_2", "a_3", "b_1"];
    parameters.extend(
        vnames
            .iter()
            .zip(volume.ls.theta.iter().zip(&volume.ls.std_errors))
            .map(|(n, (&v, &s))| {
                param(
                    &format!("muscle.volume_m3[{n}]"),
                    (v, s),
                    "m^3, per m^j, per Pa",
                    &from,
                )
            }),
    );
    Ok(StaticFit {
        muscle: MuscleParams {
            nominal_length_m: base.nominal_length_m,
            force_n: force.poly,
            volume_m3: volume.poly,
        },
        rmse: (force.metrics.rmse, volume.metrics.rmse),
        parameters,
    })
}
