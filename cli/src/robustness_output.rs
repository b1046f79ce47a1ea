//! A sweep's files, each written atomically into the output folder: `robustness.json` (the
//! report), `samples.csv` (one row per sample: index, status, drawn parameters, figures,
//! reason), `moving-error.png` and `effort.png` (histograms of the moving max error and of
//! the worst input's high-frequency RMS, with the scenario's target), and `worst-fig4.png`
//! (the worst sample re-run: the Fig. 4 panels of a linear-axis cascade, else its log).

use crate::plot::{plot_log, plot_xy, XySeries, XyStyle};
use pamkit::cascade::seed001_figures::fig4_log;
use pamkit::error::Error;
use pamkit::robustness::plan::SweepPlan;
use pamkit::robustness::report::Report;
use pamkit::robustness::sweep::SweepLoop;
use pamkit::robustness::targets::targets_for;
use pamkit::table::write_atomically;
use std::collections::BTreeSet;
use std::path::Path;

/// Bins of the histograms: 20 bins over 200 samples keep about ten in a typical bin.
pub const HISTOGRAM_BINS: usize = 20;

/// Writes the report, the CSV and the histograms into `dir`; with the sweep that made the
/// report, also the worst sample's Fig. 4.
pub fn write_outputs(
    report: &Report,
    dir: &Path,
    rerun: Option<(&SweepLoop<'_>, &SweepPlan)>,
) -> Result<(), Error> {
    let json = report.to_json();
    let path = dir.join("robustness.json");
    write_atomically(&path, |w| writeln!(w, "{json}"))?;
    eprintln!("wrote {}", path.display());
    let path = dir.join("samples.csv");
    write_csv(report, &path)?;
    eprintln!("wrote {}", path.display());
    let histograms = [
        (
            "phases.max_error_moving_m",
            "moving max error, mm",
            1e3,
            "moving-error.png",
        ),
        (
            "effort.input_hf_rms",
            "valve HF RMS (worst input), V",
            1.0,
            "effort.png",
        ),
    ];
    for (figure, label, scale, file) in histograms {
        let values: Vec<f64> = report
            .rows
            .iter()
            .filter_map(|r| r.figures.get(figure))
            .map(|v| v * scale)
            .collect();
        if values.is_empty() {
            continue;
        }
        let limit = targets_for(&report.spec.scenario)
            .iter()
            .find(|t| t.figure == figure)
            .map(|t| t.limit * scale);
        let path = dir.join(file);
        let title = format!(
            "{}, {}: {} samples",
            report.spec.scenario,
            report.spec.controller,
            values.len()
        );
        histogram(&values, limit, &path, &title, label)?;
        eprintln!("wrote {}", path.display());
    }
    if let (Some((sweep, plan)), Some(worst)) = (rerun, &report.worst) {
        let (_, run) = sweep.run(plan, worst.index);
        if let Some(run) = run {
            let path = dir.join("worst-fig4.png");
            let title = format!(
                "{}, {}: worst sample {} of {}",
                report.spec.scenario, report.spec.controller, worst.index, report.spec.samples
            );
            let cascade = report.spec.rig == "linear-axis";
            let log = if cascade {
                fig4_log(&run.log)?
            } else {
                run.log
            };
            plot_log(&log, &path, &title)?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn write_csv(report: &Report, path: &Path) -> Result<(), Error> {
    let figures: BTreeSet<&String> = report.rows.iter().flat_map(|r| r.figures.keys()).collect();
    write_atomically(path, |w| {
        let mut csv = csv::Writer::from_writer(w);
        let header = ["index", "status"]
            .into_iter()
            .map(String::from)
            .chain(report.spec.parameter_names.iter().cloned())
            .chain(figures.iter().map(|f| f.to_string()))
            .chain(std::iter::once("reason".to_string()));
        csv.write_record(header)?;
        for r in &report.rows {
            let status = if r.failure.is_some() { "failed" } else { "ok" };
            let cells = [r.index.to_string(), status.to_string()]
                .into_iter()
                .chain(r.parameters.iter().map(|v| v.to_string()))
                .chain(
                    figures
                        .iter()
                        .map(|f| r.figures.get(*f).map_or(String::new(), |v| v.to_string())),
                )
                .chain(std::iter::once(r.failure.clone().unwrap_or_default()));
            csv.write_record(cells)?;
        }
        csv.flush()
    })
}

/// A histogram as the outline of its bars (counts per bin), with the target as a vertical
/// line.
fn histogram(
    values: &[f64],
    limit: Option<f64>,
    path: &Path,
    title: &str,
    x_label: &str,
) -> Result<(), Error> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = if hi > lo {
        (hi - lo) / HISTOGRAM_BINS as f64
    } else {
        lo.abs().max(1e-12) * 0.01
    };
    let mut counts = [0u32; HISTOGRAM_BINS];
    for v in values {
        counts[(((v - lo) / width) as usize).min(HISTOGRAM_BINS - 1)] += 1;
    }
    let mut outline = vec![(lo, 0.0)];
    for (b, &c) in counts.iter().enumerate() {
        let x0 = lo + b as f64 * width;
        outline.extend([(x0, f64::from(c)), (x0 + width, f64::from(c))]);
    }
    outline.push((lo + HISTOGRAM_BINS as f64 * width, 0.0));
    let top = f64::from(counts.iter().copied().max().unwrap_or(1));
    let mut series = vec![XySeries {
        label: "samples per bin".into(),
        points: outline,
        style: XyStyle::Line,
    }];
    if let Some(l) = limit {
        series.push(XySeries {
            label: format!("target {l}"),
            points: vec![(l, 0.0), (l, top)],
            style: XyStyle::Line,
        });
    }
    plot_xy(&series, path, title, x_label, "samples")
}
