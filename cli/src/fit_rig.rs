//! `pamkit fit rig`: the whole-rig fit of `pamkit::identify::rig_fit` from dynamic logs and a
//! static log: the identified rig file, the report (each parameter with its standard error,
//! what was kept and why, the free-run validation) and a plot of the free run.

use crate::fit_log::sources;
use crate::plot::{check_distinct_outputs, check_plot_path, plot_xy};
use clap::Args;
use pamkit::error::Error;
use pamkit::figure::{XySeries, XyStyle};
use pamkit::identify::{fit_linear_axis, DynamicLog, RigFitSettings, StaticLog};
use pamkit::plant::{RigName, RigParams};
use pamkit::table::{write_atomically, LogSource};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct FitRigArgs {
    /// The rig (linear-axis).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// The base parameters: what the logs cannot determine is kept from them (default: the
    /// embedded rig).
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// A dynamic log (columns t_s, x_m, p_l_bar, p_r_bar, u_l_v, u_r_v; CSV or MAT-file with
    /// --variable); repeat for several.
    #[arg(long, value_name = "FILE", required = true)]
    log: Vec<PathBuf>,
    /// MAT-file dynamic logs: the variable (once for every --log, or once per --log).
    #[arg(long, value_name = "NAME")]
    variable: Vec<String>,
    /// The static log (columns dl_m, p_bar [gauge], force_n, volume_m3): the muscle force and
    /// volume. Without it, give --mass-kg.
    #[arg(long = "static", value_name = "FILE")]
    static_log: Option<PathBuf>,
    /// MAT-file static log: the variable.
    #[arg(long, value_name = "NAME", requires = "static_log")]
    static_variable: Option<String>,
    /// The carriage's weighed mass, kg (then not fitted).
    #[arg(long, value_name = "KG")]
    mass_kg: Option<f64>,
    /// Share of each dynamic log held out (its end) for the free-run validation.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.25)]
    validation_fraction: f64,
    /// Write the rig even when a parameter's standard error exceeds 20 % of its value (each
    /// is named in a warning); by default the fit stops there.
    #[arg(long)]
    allow_uncertain: bool,
    /// The identified rig file to write (`pamkit rig show` format, for --rig-file).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The report to write (JSON).
    #[arg(long, value_name = "FILE")]
    report: PathBuf,
    /// Plot of the free-run validation: position measured and simulated over the first 5 s of
    /// the held-out part (.png or .svg).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub(crate) fn run(args: FitRigArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    // Every output checked before anything is fitted or written.
    let mut outputs = vec![
        ("--out", args.out.as_path()),
        ("--report", args.report.as_path()),
    ];
    if let Some(plot) = &args.plot {
        check_plot_path(plot)?;
        if args.validation_fraction == 0.0 {
            return Err(Error::invalid(
                "--plot",
                "draws the free-run validation, and --validation-fraction 0 holds none out",
            ));
        }
        outputs.push(("--plot", plot.as_path()));
    }
    check_distinct_outputs(&outputs)?;
    let base = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let RigParams::LinearAxis(base) = base else {
        return Err(Error::invalid(
            "--rig",
            format!(
                "the whole-rig fit is the linear axis's (seed 001); for {} fit its models one \
                 by one (pamkit fit KIND, then pamkit fit merge)",
                rig.as_str()
            ),
        ));
    };
    let dynamic = sources(&args.log, &args.variable, &[])?
        .iter()
        .map(DynamicLog::read)
        .collect::<Result<Vec<_>, Error>>()?;
    let static_log = args
        .static_log
        .as_ref()
        .map(|path| {
            StaticLog::read(&LogSource {
                path: path.clone(),
                variable: args.static_variable.clone(),
                columns: None,
            })
        })
        .transpose()?;
    let settings = RigFitSettings {
        mass_kg: args.mass_kg,
        validation_fraction: args.validation_fraction,
        allow_uncertain: args.allow_uncertain,
        ..RigFitSettings::default()
    };
    let fit = fit_linear_axis(&base, &dynamic, static_log.as_ref(), &settings)?;
    let report = &fit.report;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    let rig_json = RigParams::LinearAxis(fit.params.clone()).to_json();
    let report_json = serde_json::to_string_pretty(report).expect("the report serialises");
    write_atomically(&args.out, |w| {
        w.write_all(rig_json.as_bytes())?;
        w.write_all(b"\n")
    })?;
    write_atomically(&args.report, |w| {
        w.write_all(report_json.as_bytes())?;
        w.write_all(b"\n")
    })?;
    say!("| parameter | value | standard error | unit |");
    say!("|---|---|---|---|");
    for p in report
        .parameters
        .iter()
        .filter(|p| !p.name.starts_with("muscle."))
    {
        // Six significant digits whatever the magnitude (a conductance is about 3e-8).
        let value = if p.value != 0.0 && p.value.abs() < 1e-3 {
            format!("{:.5e}", p.value)
        } else {
            format!("{:.6}", p.value)
        };
        say!(
            "| {} | {value} | {:.2e} | {} |",
            p.name,
            p.std_error,
            p.unit
        );
    }
    if let Some((force, volume)) = report.static_rmse {
        say!(
            "static: force RMS residual {force:.2} N, volume {:.3} ml ({} polynomial \
             coefficients in the report)",
            volume * 1e6,
            report
                .parameters
                .iter()
                .filter(|p| p.name.starts_with("muscle."))
                .count()
        );
    }
    for v in &report.validation {
        say!(
            "free run on the last {:.1} s of {}: fit x {:.2} %, p_l {:.2} %, p_r {:.2} % \
             (RMS {:.3} mm, {:.2} kPa)",
            v.duration_s,
            v.log,
            v.x_fit_percent,
            v.p_l_fit_percent,
            v.p_r_fit_percent,
            v.x_rmse_m * 1e3,
            v.p_rmse_pa * 1e-3
        );
    }
    say!("wrote {} and {}", args.out.display(), args.report.display());
    if let Some(plot) = &args.plot {
        let Some(v) = report.validation.first() else {
            return Err(Error::invalid(
                "--plot",
                "the fit made no free-run validation",
            ));
        };
        let log = &dynamic[v.log_index];
        // The first 5 s of the held-out part: long enough for a few excitation steps,
        // short enough that the two curves can be told apart.
        let cut = v.first_sample;
        let shown = v.samples.min((5.0 / log.dt).round() as usize);
        let t0 = cut as f64 * log.dt;
        let series = |label: &str, x: &[f64], style| XySeries {
            label: label.into(),
            points: x[..shown]
                .iter()
                .enumerate()
                .map(|(k, x)| (t0 + k as f64 * log.dt, x * 1e3))
                .collect(),
            style,
        };
        plot_xy(
            &[
                series("measured (encoder)", &log.x_m[cut..], XyStyle::Line),
                series("identified rig, free run", &v.x_sim_m, XyStyle::Line),
            ],
            plot,
            &format!(
                "free run on held-out data: fit {:.1} % over {:.0} s (first {:.0} s shown)",
                v.x_fit_percent,
                v.duration_s,
                shown as f64 * log.dt
            ),
            "t, s",
            "x_s, mm",
        )?;
        say!("wrote {}", plot.display());
    }
    Ok(())
}
