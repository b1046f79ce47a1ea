//! `pamkit study NAME`: the seeds' design studies of `pamkit::study`, each writing a JSON of
//! figures, a Markdown table with the verdict and plots into `--out`.

use crate::plot::plot_xy_scaled;
use crate::sim::progress_bar;
use clap::Args;
use pamkit::error::Error;
use pamkit::figure::{XySeries, XyStyle};
use pamkit::study::horizon::{horizon_study, markdown, HorizonStudy, DEFAULT_HORIZONS};
use pamkit::study::seed002_bode::{bode_study, markdown as bode_markdown, BodePoint};
use pamkit::study::StudyName;
use pamkit::table::write_atomically;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub(crate) struct StudyArgs {
    /// The study to run (`--list` names them).
    #[arg(required_unless_present = "list")]
    name: Option<String>,
    /// List the studies and exit.
    #[arg(long)]
    list: bool,
    /// Folder for the figures (JSON), the table with the verdict (Markdown) and the plots.
    #[arg(long, value_name = "DIR", default_value = "pamkit-study")]
    out: PathBuf,
    /// horizon: the horizons M to run, comma separated (must include the seed's 15).
    #[arg(long, value_delimiter = ',', value_name = "M,M,...")]
    horizons: Vec<usize>,
    /// Simulated time of each run, s (default: the scenario's 80 s).
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
}

pub(crate) fn run(args: StudyArgs) -> Result<(), Error> {
    if args.list {
        say!("| study | what it reproduces |");
        say!("|---|---|");
        for s in StudyName::ALL {
            say!("| {} | {} |", s.as_str(), s.description());
        }
        return Ok(());
    }
    let name: StudyName = args.name.as_deref().unwrap_or_default().parse()?;
    match name {
        StudyName::Horizon => horizon(&args),
        StudyName::Seed002Bode => bode(&args),
    }
}

fn bode(args: &StudyArgs) -> Result<(), Error> {
    if !args.horizons.is_empty() || args.duration.is_some() {
        return Err(Error::invalid(
            "--horizons",
            "--horizons and --duration belong to the horizon study",
        ));
    }
    let loads = bode_study()?;
    let table = bode_markdown(&loads);
    let out = &args.out;
    write_text(&out.join("seed002-bode.md"), &table)?;
    let json = serde_json::to_string_pretty(&loads).expect("the study serialises");
    write_text(&out.join("seed002-bode.json"), &json)?;
    let series = |value: &dyn Fn(&BodePoint) -> (f64, f64)| {
        loads
            .iter()
            .flat_map(|l| {
                let line = |label: String, pick: &dyn Fn(&BodePoint) -> f64| XySeries {
                    label,
                    points: l
                        .points
                        .iter()
                        .map(|p| (p.omega_rad_s.log10(), pick(p)))
                        .collect(),
                    style: XyStyle::Line,
                };
                [
                    line(l.model.clone(), &|p| value(p).0),
                    line(format!("arm linearised, {} kg", l.tip_mass_kg), &|p| {
                        value(p).1
                    }),
                ]
            })
            .collect::<Vec<_>>()
    };
    plot_xy_scaled(
        &series(&|p| (p.seed_db, p.arm_db)),
        &out.join("seed002-bode-magnitude.png"),
        "seed 002 Fig. 3: G0, G3N, G6 and the arm linearised at their loads",
        ("log10 omega, rad/s", "|G|, dB (deg per V)"),
        false,
    )?;
    plot_xy_scaled(
        &series(&|p| (p.seed_phase_deg, p.arm_phase_deg)),
        &out.join("seed002-bode-phase.png"),
        "seed 002 Fig. 3: phase",
        ("log10 omega, rad/s", "phase, deg"),
        false,
    )?;
    say!("{table}");
    say!(
        "wrote {}/seed002-bode.md, seed002-bode.json, seed002-bode-magnitude.png, seed002-bode-phase.png",
        out.display()
    );
    Ok(())
}

fn horizon(args: &StudyArgs) -> Result<(), Error> {
    let horizons = if args.horizons.is_empty() {
        DEFAULT_HORIZONS.to_vec()
    } else {
        args.horizons.clone()
    };
    for &m in &horizons {
        if !(1..=200).contains(&m) {
            return Err(Error::invalid(
                "--horizons",
                format!("{m}: a horizon lies in 1-200 outer samples (the tunable's range)"),
            ));
        }
    }
    crate::signals::install()?;
    let bar = progress_bar(0);
    let study = horizon_study(&horizons, args.duration, &mut |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    let study = study?;
    let table = markdown(&study);
    let out = &args.out;
    write_text(&out.join("horizon.md"), &table)?;
    let json = serde_json::to_string_pretty(&study).expect("the study serialises");
    write_text(&out.join("horizon.json"), &json)?;
    plots(&study, out)?;
    say!("{table}");
    say!(
        "wrote {}/horizon.md, horizon.json, horizon-error.png, horizon-solve-time.png",
        out.display()
    );
    Ok(())
}

fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    write_atomically(path, |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })
}

/// The moving error and the solve time against M, one line per scenario (runs that stopped
/// left out).
fn plots(study: &HorizonStudy, out: &Path) -> Result<(), Error> {
    let mut scenarios: Vec<&str> = study.rows.iter().map(|r| r.scenario.as_str()).collect();
    scenarios.dedup();
    let series = |value: &dyn Fn(&pamkit::study::horizon::HorizonRow) -> f64, what: &str| {
        scenarios
            .iter()
            .map(|s| XySeries {
                label: format!("{s}{what}"),
                points: study
                    .rows
                    .iter()
                    .filter(|r| r.scenario == *s && value(r).is_finite() && value(r) > 0.0)
                    .map(|r| (r.horizon as f64, value(r)))
                    .collect(),
                style: XyStyle::Line,
            })
            .collect::<Vec<_>>()
    };
    let mut errors = series(&|r| r.max_error_moving_m * 1e3, ", moving");
    errors.extend(series(&|r| r.error_hf_rms_m * 1e3, ", error HF RMS"));
    plot_xy_scaled(
        &errors,
        &out.join("horizon-error.png"),
        "seed 001 cascade against the NMPC horizon (t_s = 5 ms)",
        ("horizon M, outer samples", "position error, mm (log)"),
        true,
    )?;
    plot_xy_scaled(
        &series(&|r| r.solve_median_us, ", median"),
        &out.join("horizon-solve-time.png"),
        "outer NMPC solve time against the horizon",
        ("horizon M, outer samples", "solve time, us (log)"),
        true,
    )
}
