//! Default muscle characteristics from the reference data embedded in the binary.
//!
//! **Force.** The static force of a Festo DMSP-20 muscle, digitised from the manufacturer's
//! datasheet (`data/festo-dmsp20-datasheet-force.csv`: gauge pressure in kPa, relative
//! contraction, force in N), is fitted by plain least squares with the structure of seed 001
//! eq. 4, `F = F1(dl) p - F2(dl)`, after scaling the relative contraction by the muscle's
//! nominal length (`dl = kappa L0`); the fit is the same for every length, since the
//! datasheet's force depends on the relative contraction only. `F1` is cubic and `F2` quintic
//! (10 coefficients), fitted on the 46 datasheet points with `F > 0` (seed 001 eq. 4 defines the
//! polynomial where the muscle pulls; the slack row `0,0,0` is left out): NRMSE 0.0042, fit 98.3 %
//! (largest error 18 N). Lower degrees of `F2` cannot follow the steep pre-stretch force at low
//! pressure (cubic: NRMSE 0.020), and a quartic `F2` (seed 003 eq. 4's degrees) bends the force
//! back up beyond 20 % contraction at 6 bar, outside the data; the quintic falls monotonically
//! to zero there, as a muscle at its contraction limit does.
//!
//! **Volume.** An ideal braided (McKibben) muscle with braid length `b` and `N` turns has, at
//! length `L = L0 - dl`, the volume `V = L (b^2 - L^2) / (4 pi N^2)`: a cubic in `dl`
//! (seed 001 eq. 2 with `a_0..a_3`, `b_0 = 1`, `b_1 = 0`). The braid is fixed by the nominal
//! inner diameter `D0` at rest and the rest braid angle `theta0`; the braid reaches its
//! maximum-volume angle `arccos(1/sqrt 3) = 54.7 deg`, where the ideal muscle's force vanishes,
//! at the maximum contraction `kappa_max`: `cos theta0 = cos(54.7 deg) / (1 - kappa_max)`.
//!
//! **Pressure dependence** ([`dmsp20_muscle_compliant`], the `linear-axis` default; seed 001
//! eq. 2's `b_1`). The ideal braid is inextensible; a real one stretches under the pressure's
//! tension, and at fixed length a longer braid encloses more volume:
//! `dV/V = 2 b^2 / (b^2 - L^2) * eps` for a braid strain `eps` (differentiate
//! `V = L (b^2 - L^2) / (4 pi N^2)` in `b` at fixed `L` and `N`). No datasheet gives the
//! DMSP's braid strain, so it is an engineering estimate with its numbers: the DMSP's fibres
//! are aramid (Festo's product description), whose strain at break is about 3.5 % (aramid
//! yarn datasheets), and a braid at its rated 6 bar works at about a third of its breaking
//! load (the usual safety factor of textile reinforcements): `eps = 1.2 %` at 6 bar gauge,
//! proportional to the pressure. At the middle of the linear axis's stroke (10.3 %
//! contraction) this is a volume change of 4.6 % between 0 and 6 bar, `b_1 = 7.6e-8 1/Pa`
//! (0.76 % per bar); the product form of eq. 2 applies the same relative change at every
//! contraction. The figure is a documented guess to be identified on a rig with
//! `pamkit fit volume`, which recovers it from data (`tests`).
//!
//! The embedded datasheet is split by hand rather than read with the `csv` crate (which reads
//! the user's files, `crate::table`): it is a constant compiled into the binary, numbers only,
//! that the tests parse in full, so a reader's error handling would guard against input that
//! cannot occur.

use crate::error::Error;
use crate::plant::muscle::MuscleParams;
use pamkit_identification::force::{fit_force, ForceForm};
use pamkit_identification::{FitMetrics, LsSettings};
use pamkit_poly::Poly;

/// The embedded datasheet table.
pub const FESTO_DMSP20_FORCE_CSV: &str =
    include_str!("../../data/festo-dmsp20-datasheet-force.csv");

/// Nominal inner diameter of a DMSP-20 muscle at rest, m (the "20" of the type name).
pub const DMSP20_DIAMETER_M: f64 = 0.020;

/// Maximum relative contraction of a DMSP muscle: 0.25 (Festo rates 25 % of the nominal
/// length; the datasheet curves reach near-zero force at 0.24 for 400 kPa, row `400,0.24,13`).
pub const DMSP_MAX_CONTRACTION: f64 = 0.25;

/// One row of the datasheet: gauge pressure (Pa), relative contraction, force (N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DatasheetPoint {
    /// Gauge pressure, Pa.
    pub p_gauge_pa: f64,
    /// Relative contraction (shortening / nominal length).
    pub contraction: f64,
    /// Force, N.
    pub force_n: f64,
}

/// Parses the embedded datasheet.
pub fn datasheet_points() -> Vec<DatasheetPoint> {
    FESTO_DMSP20_FORCE_CSV
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|c| c.trim().parse().expect("embedded datasheet is numeric"))
                .collect();
            DatasheetPoint {
                p_gauge_pa: v[0] * 1000.0,
                contraction: v[1],
                force_n: v[2],
            }
        })
        .collect()
}

/// The least-squares force characteristic for a muscle of nominal length `l0_m`, with its
/// metrics on the datasheet points.
pub fn fit_datasheet_force(l0_m: f64) -> Result<(Poly, FitMetrics), Error> {
    let points = datasheet_points();
    let dl: Vec<f64> = points.iter().map(|p| p.contraction * l0_m).collect();
    let p: Vec<f64> = points.iter().map(|p| p.p_gauge_pa).collect();
    let f: Vec<f64> = points.iter().map(|p| p.force_n).collect();
    // F1(dl) p - F2(dl), cubic F1 and quintic F2 (the module docs say why).
    let form = ForceForm::Separable {
        f1_degree: 3,
        f2_degree: 5,
    };
    let fit = fit_force(&dl, &p, &f, form, &LsSettings::default())?;
    Ok((fit.poly, fit.metrics))
}

/// Volume polynomial `V(dl, p)` of an ideal braided muscle (see the module docs).
pub fn braided_volume(l0_m: f64, d0_m: f64, max_contraction: f64) -> Result<Poly, Error> {
    let cos_max = (1.0f64 / 3.0).sqrt();
    let cos0 = cos_max / (1.0 - max_contraction);
    if !(cos0 > 0.0 && cos0 < 1.0) {
        return Err(Error::invalid(
            "max_contraction",
            format!("{max_contraction} gives no valid rest braid angle"),
        ));
    }
    let sin0 = (1.0 - cos0 * cos0).sqrt();
    let b = l0_m / cos0;
    let turns = b * sin0 / (std::f64::consts::PI * d0_m);
    let k = 1.0 / (4.0 * std::f64::consts::PI * turns * turns);
    // (L0 - dl)(b^2 - (L0 - dl)^2) expanded in dl.
    let l = l0_m;
    let terms = vec![
        (vec![0, 0], k * (b * b * l - l * l * l)),
        (vec![1, 0], k * (3.0 * l * l - b * b)),
        (vec![2, 0], k * (-3.0 * l)),
        (vec![3, 0], k),
    ];
    Ok(Poly::from_terms(2, terms)?)
}

/// Braid strain at the rated pressure: 1.2 %, about a third of aramid's 3.5 % strain at break
/// (see the module docs).
pub const BRAID_STRAIN_AT_RATED: f64 = 0.012;

/// The DMSP's rated (maximum) gauge pressure, Pa: 6 bar (Festo datasheet).
pub const DMSP_RATED_GAUGE_PA: f64 = 6e5;

/// `b_1` (1/Pa) of a braid of rest angle `theta0` (from `max_contraction`) strained
/// `strain` at gauge pressure `p_gauge_pa`, taken at the relative contraction `contraction`
/// (see the module docs).
pub fn braid_compliance_per_pa(
    max_contraction: f64,
    contraction: f64,
    strain: f64,
    p_gauge_pa: f64,
) -> f64 {
    let cos0 = (1.0f64 / 3.0).sqrt() / (1.0 - max_contraction);
    // In units of the nominal length: b = 1 / cos(theta0), L = 1 - contraction.
    let b2 = 1.0 / (cos0 * cos0);
    let l = 1.0 - contraction;
    2.0 * b2 / (b2 - l * l) * strain / p_gauge_pa
}

/// The volume `V(dl) (1 + b_1 p)` of seed 001 eq. 2 from a pressure-free `volume` and `b_1`.
pub fn with_pressure_dependence(volume: &Poly, b1_per_pa: f64) -> Result<Poly, Error> {
    let terms: Vec<(Vec<u32>, f64)> = volume
        .terms()
        .flat_map(|(e, c)| [(vec![e[0], 0], c), (vec![e[0], 1], c * b1_per_pa)])
        .collect();
    Ok(Poly::from_terms(2, terms)?)
}

/// The default DMSP-20 muscle of nominal length `l0_m`: datasheet force fit and braided volume.
pub fn dmsp20_muscle(l0_m: f64) -> Result<MuscleParams, Error> {
    Ok(MuscleParams {
        nominal_length_m: l0_m,
        force_n: fit_datasheet_force(l0_m)?.0,
        volume_m3: braided_volume(l0_m, DMSP20_DIAMETER_M, DMSP_MAX_CONTRACTION)?,
    })
}

/// The DMSP-20 muscle of nominal length `l0_m` with the braid's compliance evaluated at the
/// relative contraction `contraction` (the `linear-axis` default; see the module docs).
pub fn dmsp20_muscle_compliant(l0_m: f64, contraction: f64) -> Result<MuscleParams, Error> {
    let mut muscle = dmsp20_muscle(l0_m)?;
    let b1 = braid_compliance_per_pa(
        DMSP_MAX_CONTRACTION,
        contraction,
        BRAID_STRAIN_AT_RATED,
        DMSP_RATED_GAUGE_PA,
    );
    muscle.volume_m3 = with_pressure_dependence(&muscle.volume_m3, b1)?;
    Ok(muscle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn datasheet_fit_is_accurate() {
        let (force, m) = fit_datasheet_force(1.0).unwrap();
        assert_eq!(m.samples, 46);
        // The figures in the module docs (NRMSE 0.0042, fit 98.3 %), checked independently
        // of the fit by re-scoring the polynomial on the raw table.
        let pts: Vec<DatasheetPoint> = datasheet_points()
            .into_iter()
            .filter(|p| p.force_n > 0.0)
            .collect();
        let predicted: Vec<f64> = pts
            .iter()
            .map(|p| force.eval(&[p.contraction, p.p_gauge_pa]))
            .collect();
        let measured: Vec<f64> = pts.iter().map(|p| p.force_n).collect();
        let rescored = FitMetrics::compute(&measured, &predicted).unwrap();
        assert_relative_eq!(rescored.nrmse, m.nrmse, max_relative = 1e-9);
        assert!(m.nrmse < 0.0045, "NRMSE {}", m.nrmse);
        assert!(m.fit_percent > 98.0, "fit {}", m.fit_percent);
        let worst = measured
            .iter()
            .zip(&predicted)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 20.0, "largest error {worst} N");
        // Spot check against a datasheet row: 400 kPa, contraction 0.04 -> 737 N.
        let f: f64 = force.eval(&[0.04, 4.0e5]);
        assert!((f - 737.0).abs() < 20.0, "{f}");
    }

    #[test]
    fn braided_volume_matches_the_cylinder_at_rest_and_peaks_at_max_contraction() {
        let (l0, d0) = (0.2, 0.02);
        let v = braided_volume(l0, d0, 0.25).unwrap();
        let cylinder = std::f64::consts::PI * d0 * d0 / 4.0 * l0;
        assert_relative_eq!(v.eval(&[0.0, 0.0]), cylinder, max_relative = 1e-12);
        // dV/ddl = 0 where the braid angle is 54.7 deg, i.e. at 25 % contraction.
        let dv = v.derivative(0);
        assert!(dv.eval(&[0.25 * l0, 0.0]).abs() < 1e-12 * cylinder / l0);
        assert!(dv.eval(&[0.1 * l0, 0.0]) > 0.0);
    }
}
