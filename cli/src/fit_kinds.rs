//! The flags of the individual kinds of `pamkit fit KIND`, mapped onto
//! [`pamkit::fit::FitOptions`] (each kind reads its own).

use clap::Args;
use pamkit::error::Error;
use pamkit::fit::FitOptions;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Options of the individual kinds (each kind reads its own); the fields' documentation is
/// [`FitOptions`]'s.
#[derive(Args, Debug)]
pub(crate) struct KindArgs {
    /// force/volume: the pressure column is `gauge` or `absolute` (rig logs: absolute bar).
    #[arg(long, default_value = "absolute", value_name = "gauge|absolute")]
    pub(crate) pressure_reference: String,
    /// force/volume: the contraction column is relative (shortening / nominal length);
    /// multiply by this nominal length, m (needed when the column's unit is not `_m`).
    #[arg(long, value_name = "M")]
    pub(crate) nominal_length_m: Option<f64>,
    /// force: `separable` (seed 001 eq. 4) or `double-sum` (seed 003 eq. 4); volume: `product`
    /// (seed 001 eq. 2) or `bivariate`.
    #[arg(long)]
    pub(crate) form: Option<String>,
    /// force separable: degree of F1.
    #[arg(long, default_value_t = 3)]
    pub(crate) f1_degree: u32,
    /// force separable: degree of F2.
    #[arg(long, default_value_t = 5)]
    pub(crate) f2_degree: u32,
    /// force double-sum: highest pressure power; volume: degree in p.
    #[arg(long)]
    pub(crate) p_degree: Option<u32>,
    /// force double-sum: highest contraction power; volume: degree in dl.
    #[arg(long)]
    pub(crate) dl_degree: Option<u32>,
    /// hysteresis: number of plays (default 10); aspi, dynamic-hysteresis: (default 4).
    #[arg(long)]
    pub(crate) operators: Option<usize>,
    /// hysteresis/aspi: explicit play thresholds, comma separated (input units).
    #[arg(long, value_delimiter = ',')]
    pub(crate) thresholds: Option<Vec<f64>>,
    /// hysteresis/aspi: operator weights of either sign (plain least squares) instead of >= 0.
    #[arg(long)]
    pub(crate) free_weights: bool,
    /// dynamic-hysteresis: initial relaxation time constants, s, comma separated (0.3,5).
    #[arg(long, value_delimiter = ',')]
    pub(crate) time_constants_s: Option<Vec<f64>>,
    /// dynamic-hysteresis: sample time, s, for a log without time column.
    #[arg(long, value_name = "S")]
    pub(crate) sample_time_s: Option<f64>,
    /// hysteresis: no constant offset.
    #[arg(long)]
    pub(crate) no_offset: bool,
    /// aspi: shift factors, comma separated (default 0.5,0.7,0.9).
    #[arg(long, value_delimiter = ',')]
    pub(crate) shift_factors: Option<Vec<f64>>,
    /// aspi: no shift operators (with `--operators 0`: the static polynomial g alone).
    #[arg(long, conflicts_with = "shift_factors")]
    pub(crate) no_shifts: bool,
    /// aspi, dynamic-hysteresis: degree of g(z) (default 3).
    #[arg(long)]
    pub(crate) g_degree: Option<usize>,
    /// dynamic-hysteresis: knots of the static curve's hinges (default 6; 0: the plain cubic).
    #[arg(long)]
    pub(crate) knots: Option<usize>,
    /// dynamic-hysteresis: a force lag F(k) = a F(k-1) + (1 - a) H(k) with this initial time
    /// constant, s (default: none).
    #[arg(long, value_name = "S")]
    pub(crate) force_time_constant_s: Option<f64>,
    /// dynamic-hysteresis: time windows left out of the fit and scored in free run, s from
    /// the start of each log, comma separated (`14.3:19.1,28.6:33.4`).
    #[arg(long, value_delimiter = ',', value_name = "T0:T1")]
    pub(crate) hold_out_s: Option<Vec<String>>,
    /// pma: known driven mass, kg (default: estimated).
    #[arg(long)]
    pub(crate) mass_kg: Option<f64>,
    /// pma: leave out samples slower than this, m/s (default 0.005).
    #[arg(long)]
    pub(crate) min_speed_mps: Option<f64>,
    /// pma/pressure: Savitzky-Golay half window, samples (default 10).
    #[arg(long)]
    pub(crate) half_window: Option<usize>,
    /// pressure: rig whose muscle volume and gas temperature the pressure log belongs to.
    #[arg(long, default_value = "linear-axis")]
    pub(crate) rig: String,
    /// pressure: that rig's parameter file (default: embedded).
    #[arg(long, value_name = "FILE")]
    pub(crate) rig_file: Option<PathBuf>,
}

impl KindArgs {
    /// The options these flags and the `--column ROLE=NAME` renames `columns` give.
    pub(crate) fn options(&self, columns: &[String]) -> Result<FitOptions, Error> {
        let mut renames = BTreeMap::new();
        for r in columns {
            let (role, name) = r
                .split_once('=')
                .ok_or_else(|| Error::invalid("--column", format!("`{r}` is not ROLE=NAME")))?;
            renames.insert(role.to_string(), name.to_string());
        }
        Ok(FitOptions {
            columns: renames,
            pressure_reference: self.pressure_reference.parse()?,
            nominal_length_m: self.nominal_length_m,
            form: self.form.clone(),
            f1_degree: self.f1_degree,
            f2_degree: self.f2_degree,
            p_degree: self.p_degree,
            dl_degree: self.dl_degree,
            operators: self.operators,
            thresholds: self.thresholds.clone(),
            free_weights: self.free_weights,
            time_constants_s: self.time_constants_s.clone(),
            sample_time_s: self.sample_time_s,
            no_offset: self.no_offset,
            shift_factors: self.shift_factors.clone(),
            no_shifts: self.no_shifts,
            g_degree: self.g_degree,
            knots: self.knots,
            force_time_constant_s: self.force_time_constant_s,
            hold_out_s: self
                .hold_out_s
                .as_ref()
                .map(|w| w.iter().map(|t| window(t)).collect::<Result<_, _>>())
                .transpose()?,
            mass_kg: self.mass_kg,
            min_speed_mps: self.min_speed_mps,
            half_window: self.half_window,
            rig: self.rig.parse()?,
            rig_file: self.rig_file.clone(),
        })
    }
}

/// `T0:T1` of `--hold-out-s` as `[t0, t1]`.
fn window(text: &str) -> Result<[f64; 2], Error> {
    let bad = || Error::invalid("--hold-out-s", format!("`{text}` is not T0:T1 (seconds)"));
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let t0: f64 = a.trim().parse().map_err(|_| bad())?;
    let t1: f64 = b.trim().parse().map_err(|_| bad())?;
    Ok([t0, t1])
}
