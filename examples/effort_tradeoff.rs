//! The trade-off of the noise-robust seed 001 cascade on `seed001-mismatch`: valve-command
//! high-frequency RMS against the largest position error while moving, over a sweep of the
//! inner-loop weight (the pressure tolerance of the HJB laws' cost) and the pressure
//! estimator's bandwidth (or the raw measurements), with the default and seed 001's own
//! tuning (`nmpc-hjb-stiff`) marked.
//!
//! `cargo run --release --example effort_tradeoff [-- --out DIR] [--duration S]`
//!
//! Writes `DIR/effort-tradeoff.csv` (one row per run) and `DIR/effort-tradeoff.png`
//! (default `DIR`: `pamkit-out`).

use indicatif::ProgressBar;
use pamkit::cascade::closed_loop::run_closed_loop;
use pamkit::cascade::linear_axis_cascade::{
    cascade_settings, CascadeSettings, LinearAxisCascade, DEFAULT_INNER_TOLERANCE_BAR,
};
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::control::pressure_estimator::DEFAULT_ESTIMATOR_BANDWIDTH_RADPS;
use pamkit::figure::{XySeries, XyStyle};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;
use pamkit_cli::plot::plot_xy_scaled;
use std::path::PathBuf;

/// Inner-loop tolerances swept, bar: seed 001's Bryson 0.1 bar to seven times it (at 1 bar the
/// loop lags the moves: above 1.5 mm while moving in every variant).
const TOLERANCES_BAR: [f64; 6] = [0.1, 0.15, 0.2, 0.3, 0.5, 0.7];
/// Estimator bandwidths swept, rad/s (`None`: the measured pressures).
const BANDWIDTHS_RADPS: [Option<f64>; 5] = [None, Some(20.0), Some(40.0), Some(80.0), Some(160.0)];

/// One run's figures: moving max error (mm), steady-state error (mm), worst HF RMS (V).
struct Figures {
    moving_mm: f64,
    steady_mm: f64,
    hf_rms_v: f64,
    rate_vps: f64,
}

fn run(
    params: &LinearAxisParams,
    scenario: &Scenario,
    options: &SimOptions,
    settings: CascadeSettings,
) -> Result<Figures, pamkit::Error> {
    let mut cascade = LinearAxisCascade::new(
        "nmpc-hjb",
        params,
        settings,
        &scenario.reference,
        options.sample_time_s,
    )?;
    cascade.reserve(options.steps());
    let rig = RigParams::LinearAxis(params.clone());
    let done = run_closed_loop(&rig, scenario, &mut cascade, options, &mut |_, _| {})?;
    let phases = done.summary.phases.expect("linear-axis runs have phases");
    let effort = done
        .summary
        .effort
        .expect("linear-axis runs have inputs")
        .worst;
    Ok(Figures {
        moving_mm: phases.max_error_moving_m * 1e3,
        steady_mm: phases.steady_state_error_m * 1e3,
        hf_rms_v: effort.input_hf_rms,
        rate_vps: effort.input_mean_abs_rate,
    })
}

fn main() -> Result<(), pamkit::Error> {
    let mut out = PathBuf::from("pamkit-out");
    let mut duration = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--out", Some(v)) => out = PathBuf::from(v),
            ("--duration", Some(v)) => duration = v.parse::<f64>().ok(),
            _ => {
                eprintln!("usage: effort_tradeoff [--out DIR] [--duration S]");
                std::process::exit(2);
            }
        }
    }
    std::fs::create_dir_all(&out).map_err(|e| pamkit::Error::io(&out, e))?;
    let scenario = Scenario::builtin(ScenarioName::Seed001Mismatch);
    let params = LinearAxisParams::default();
    let rig = RigParams::LinearAxis(params.clone());
    let dt = 1e-3;
    let options = SimOptions {
        duration_s: duration.unwrap_or(scenario.duration_s),
        sample_time_s: dt,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: rig.simulator()?.default_substeps(dt),
        },
    };
    let full = cascade_settings("nmpc-hjb").expect("the default cascade");
    let bar = ProgressBar::new((TOLERANCES_BAR.len() * BANDWIDTHS_RADPS.len() + 1) as u64);
    let mut csv = String::from(
        "pressure_tolerance_bar,estimator_bandwidth_radps,moving_max_mm,steady_state_mm,input_hf_rms_v,input_mean_abs_rate_vps\n",
    );
    let mut series = Vec::new();
    let mut default_point = None;
    for w in BANDWIDTHS_RADPS {
        let mut points = Vec::new();
        for tol in TOLERANCES_BAR {
            let settings = CascadeSettings {
                pressure_tolerance_bar: tol,
                pressure_estimator_bandwidth_radps: w,
                ..full.clone()
            };
            let f = run(&params, &scenario, &options, settings)?;
            csv += &format!(
                "{tol},{},{:.6},{:.6},{:.6},{:.3}\n",
                w.map_or("raw".into(), |w| w.to_string()),
                f.moving_mm,
                f.steady_mm,
                f.hf_rms_v,
                f.rate_vps
            );
            points.push((f.moving_mm, f.hf_rms_v));
            if w == Some(DEFAULT_ESTIMATOR_BANDWIDTH_RADPS) && tol == DEFAULT_INNER_TOLERANCE_BAR {
                default_point = Some((f.moving_mm, f.hf_rms_v));
            }
            bar.inc(1);
        }
        series.push(XySeries {
            label: match w {
                None => "measured pressures".into(),
                Some(w) => format!("estimator {w} rad/s"),
            },
            points,
            style: XyStyle::Line,
        });
    }
    let stiff = run(
        &params,
        &scenario,
        &options,
        cascade_settings("nmpc-hjb-stiff").expect("the seed's tuning"),
    )?;
    bar.finish_and_clear();
    csv += &format!(
        "0.1,seed (nmpc-hjb-stiff),{:.6},{:.6},{:.6},{:.3}\n",
        stiff.moving_mm, stiff.steady_mm, stiff.hf_rms_v, stiff.rate_vps
    );
    series.push(XySeries {
        label: "seed 001 tuning (nmpc-hjb-stiff)".into(),
        points: vec![(stiff.moving_mm, stiff.hf_rms_v)],
        style: XyStyle::Points,
    });
    if let Some(p) = default_point {
        series.push(XySeries {
            label: format!(
                "default: {DEFAULT_INNER_TOLERANCE_BAR} bar, {DEFAULT_ESTIMATOR_BANDWIDTH_RADPS} rad/s"
            ),
            points: vec![p],
            style: XyStyle::Points,
        });
    }
    let csv_path = out.join("effort-tradeoff.csv");
    std::fs::write(&csv_path, &csv).map_err(|e| pamkit::Error::io(&csv_path, e))?;
    let png = out.join("effort-tradeoff.png");
    plot_xy_scaled(
        &series,
        &png,
        "seed001-mismatch: valve HF RMS vs tracking (inner tolerance 0.1-0.7 bar along each line)",
        (
            "max position error while moving (mm)",
            "worst valve command HF RMS (V, log)",
        ),
        true,
    )?;
    print!("{csv}");
    eprintln!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}
