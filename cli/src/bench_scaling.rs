//! `pamkit bench nmpc-scaling`: the outer-loop NMPC of the linear axis in closed loop (the
//! loop of `pamkit bench nmpc`) for every solver and every horizon in one run: the median,
//! p99 and worst solve time and the deadline misses per solver and horizon, the slope of the
//! median in `log M` between the smallest and the largest horizon, and a log-log plot of the
//! median against `M`.

use crate::plot::{plot_xy, XySeries, XyStyle};
use clap::Args;
use pamkit::cascade::outer_loop::{OuterLoop, OuterSolver};
use pamkit::cascade::setpoints::Schedule;
use pamkit::control::linear_axis_nmpc::{outer_loop_qp_settings, OUTER_SAMPLE_TIME_S};
use pamkit::control::open_peer::OpenPeerSettings;
use pamkit::error::Error;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::table::write_atomically;
use pamkit_nmpc::{QpBackendKind, QpSettings, TimingStats};
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct ScalingArgs {
    /// Horizons M to time, samples of 5 ms, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "15,30,60,120")]
    horizons: Vec<usize>,
    /// Closed-loop samples per solver and horizon.
    #[arg(long, default_value_t = 2000)]
    steps: usize,
    /// Solvers (comma-separated): newton, qp-box, qp-clarabel, qp-riccati,
    /// qp-clarabel-sparse, open-panoc.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "newton,qp-box,qp-clarabel,qp-riccati,qp-clarabel-sparse,open-panoc"
    )]
    variants: Vec<String>,
    /// QP settings file (JSON, the fields of pamkit_nmpc::QpSettings, each optional: a field
    /// left out takes its default) for the qp variants,
    /// its `backend` overridden by each variant; variants whose back end cannot take its
    /// general rows (qp-box, qp-riccati with state bounds, say) are skipped.
    #[arg(long, value_name = "FILE")]
    qp_settings: Option<PathBuf>,
    /// Write the figures as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Log-log plot of the median solve time against M, .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// One solver of the sweep.
#[derive(Clone, Copy)]
enum Solver {
    Newton,
    Qp(QpBackendKind),
    Open,
}

fn solver(name: &str) -> Result<Solver, Error> {
    match name {
        "newton" => Ok(Solver::Newton),
        "open-panoc" => Ok(Solver::Open),
        other => QpBackendKind::ALL
            .into_iter()
            .find(|k| k.variant_name() == other)
            .map(Solver::Qp)
            .ok_or_else(|| Error::UnknownName {
                what: "variant",
                name: other.into(),
                valid: "newton, qp-box, qp-clarabel, qp-riccati, qp-clarabel-sparse, open-panoc"
                    .into(),
            }),
    }
}

pub(crate) fn scaling(args: ScalingArgs) -> Result<(), Error> {
    if args.steps == 0 {
        return Err(Error::invalid("steps", "must be at least 1"));
    }
    if let Some(&m) = args.horizons.iter().find(|&&m| m == 0) {
        return Err(Error::invalid(
            "horizons",
            format!("{m}: must be at least 1"),
        ));
    }
    let solvers = args
        .variants
        .iter()
        .map(|v| solver(v))
        .collect::<Result<Vec<_>, _>>()?;
    let base_qp = match &args.qp_settings {
        None => None,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
            let q: QpSettings = serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
            Some(q)
        }
    };
    let qp_settings = |kind: QpBackendKind| -> Result<Option<QpSettings>, Error> {
        let Some(base) = &base_qp else {
            return Ok(Some(outer_loop_qp_settings(kind)));
        };
        let q = QpSettings {
            backend: kind,
            ..base.clone()
        };
        if q.has_general_rows() && !kind.has_general_rows() {
            return Ok(None);
        }
        q.validate(2, 2).map_err(|e| {
            let path = args.qp_settings.as_ref().expect("a file was read");
            Error::invalid(format!("{}: {}", path.display(), e.field), e.reason)
        })?;
        Ok(Some(q))
    };
    let params = LinearAxisParams::default();
    let schedule = Schedule::seed001_experiment();
    let budget_us = OUTER_SAMPLE_TIME_S * 1e6;
    let mut rows = Vec::new();
    let mut series = Vec::new();
    say!("variant               M   median us    p99 us    max us  misses  failures");
    for (name, &s) in args.variants.iter().zip(&solvers) {
        let solver = match s {
            Solver::Newton => OuterSolver::Newton,
            Solver::Open => OuterSolver::Open(OpenPeerSettings::default()),
            Solver::Qp(kind) => match qp_settings(kind)? {
                Some(q) => OuterSolver::Qp(q),
                None => {
                    say!("{name:<20} skipped: its back end takes input bounds only");
                    continue;
                }
            },
        };
        let mut medians = Vec::new();
        for &m in &args.horizons {
            let outer = OuterLoop::new(&params, m, args.steps, solver.clone());
            let run = outer.run(&params, &schedule, &mut |_, _| {})?;
            let t = TimingStats::from_samples(&mut run.solve_us.clone())
                .ok_or_else(|| Error::invalid("steps", "must be at least 1"))?;
            let misses = run.solve_us.iter().filter(|&&d| d > budget_us).count();
            say!(
                "{name:<20} {m:>4} {:>11.2} {:>9.2} {:>9.1} {misses:>7} {:>9}",
                t.median_us,
                t.p99_us,
                t.max_us,
                run.failures
            );
            medians.push((m, t.median_us));
            rows.push(json!({
                "variant": name,
                "horizon": m,
                "samples": t.samples,
                "median_us": t.median_us,
                "p99_us": t.p99_us,
                "max_us": t.max_us,
                "deadline_misses": misses,
                "failures": run.failures,
            }));
        }
        series.push((name.clone(), medians));
    }
    let slopes: Vec<_> = series
        .iter()
        .filter_map(|(name, medians)| {
            let (first, last) = (medians.first()?, medians.last()?);
            (last.0 > first.0).then(|| {
                let slope = (last.1 / first.1).ln() / (last.0 as f64 / first.0 as f64).ln();
                say!(
                    "{name}: slope of the median in log M, M = {} .. {}: {slope:.2}",
                    first.0,
                    last.0
                );
                json!({"variant": name, "from": first.0, "to": last.0, "slope": slope})
            })
        })
        .collect();
    if let Some(path) = &args.json {
        let report = json!({
            "rig": "linear-axis",
            "steps": args.steps,
            "budget_us": budget_us,
            "runs": rows,
            "slopes": slopes,
        });
        let text = serde_json::to_string_pretty(&report).expect("report serialises");
        write_atomically(path, |w| writeln!(w, "{text}"))?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        let lines: Vec<XySeries> = series
            .iter()
            .map(|(name, medians)| XySeries {
                label: name.clone(),
                points: medians
                    .iter()
                    .map(|&(m, t)| ((m as f64).log10(), t.log10()))
                    .collect(),
                style: XyStyle::Line,
            })
            .collect();
        plot_xy(
            &lines,
            path,
            "NMPC median solve time against the horizon (linear axis, closed loop)",
            "log10 M (samples of 5 ms)",
            "log10 median solve time (us)",
        )?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
