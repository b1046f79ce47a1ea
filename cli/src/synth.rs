//! `pamkit synth hjb`, `pamkit synth pressure-table` and `pamkit eval`: Lukes power-series
//! synthesis from a polynomial-system file, the linear axis's scheduled pressure-loop table,
//! and evaluating a law file.

use crate::plot::{plot_xy, XySeries, XyStyle};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use pamkit::control::pressure_loop::{
    PressureLoop, PressureLoopSettings, PressureLoopTable, BAR_PA,
};
use pamkit::error::Error;
use pamkit::plant::{RigName, RigParams};
use pamkit::table::write_atomically;
use pamkit_hjb::{residual_check, synthesise, HjbError, Law, SystemFile};
use std::path::{Path, PathBuf};

#[derive(Subcommand, Debug)]
pub(crate) enum SynthAction {
    /// Power-series HJB synthesis of a polynomial system (JSON contract in DESIGN.md).
    Hjb(HjbArgs),
    /// The gain-scheduled inner pressure-loop table of a rig (seed 001 section 3.1).
    PressureTable(TableArgs),
}

#[derive(Args, Debug)]
pub(crate) struct HjbArgs {
    /// System file: {"n", "m", "f", "g", "q", "r"} (optional "cross", "l").
    #[arg(long, value_name = "FILE")]
    system: PathBuf,
    /// Degree k of the feedback (the value function gets degree k + 1).
    #[arg(long, default_value_t = 3)]
    degree: u32,
    /// Output law file: {"degree", "feedback", "value"}.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

#[derive(Args, Debug)]
pub(crate) struct TableArgs {
    /// Rig (only `linear-axis` has HJB pressure loops).
    #[arg(long, default_value = "linear-axis")]
    rig: String,
    /// Rig parameter file (JSON, as printed by `pamkit rig show NAME`); default: embedded.
    #[arg(long, value_name = "FILE")]
    rig_file: Option<PathBuf>,
    /// Pressure-loop settings file (JSON, as printed by --print-settings; each field optional,
    /// a field left out takes the default --print-settings prints).
    #[arg(long, value_name = "FILE")]
    settings: Option<PathBuf>,
    /// Print the default pressure-loop settings as JSON and exit.
    #[arg(long)]
    print_settings: bool,
    /// Degree of the feedback (overrides the settings' `degree`).
    #[arg(long)]
    degree: Option<u32>,
    /// Grid size POSITIONSxVELOCITIES.
    #[arg(long, default_value = "101x51")]
    grid: String,
    /// Output table file (JSON).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot of the law over pressure (p0 ± 1 bar) for five positions at 0.1 m/s (seed 001
    /// Fig. 2), .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub(crate) struct EvalArgs {
    /// Law file written by `pamkit synth hjb`.
    law: PathBuf,
    /// The state, comma separated.
    #[arg(long, value_name = "X0,X1,...", allow_hyphen_values = true)]
    x: String,
}

/// Runs `pamkit synth ...`.
pub(crate) fn run(action: SynthAction) -> Result<(), Error> {
    match action {
        SynthAction::Hjb(args) => run_hjb(args),
        SynthAction::PressureTable(args) => run_table(args),
    }
}

/// An HJB error from a file, with the file named.
fn in_file(path: &Path, e: HjbError) -> Error {
    match e {
        HjbError::Invalid { field, reason } => {
            Error::invalid(format!("{}: {field}", path.display()), reason)
        }
        other => Error::invalid(path.display().to_string(), other.to_string()),
    }
}

fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

fn run_hjb(args: HjbArgs) -> Result<(), Error> {
    let text = read(&args.system)?;
    let file: SystemFile =
        serde_json::from_str(&text).map_err(|e| Error::json(&args.system, &e))?;
    let system = file.into_system().map_err(|e| in_file(&args.system, e))?;
    let syn = synthesise(&system, args.degree).map_err(|e| in_file(&args.system, e))?;
    let check = residual_check(&system, &syn.law, &[0.1, 0.05], 32, 1);
    let json = syn.law.to_json()?;
    write_atomically(&args.out, |w| writeln!(w, "{json}"))?;
    say!(
        "n = {}, m = {}, degree {}: Riccati residual {:.1e}, closed-loop spectral abscissa {:.4}",
        system.nstates(),
        system.ninputs(),
        args.degree,
        syn.riccati.residual,
        syn.closed_loop_spectral_abscissa
    );
    say!(
        "HJB residual max |H| = {:.2e} at |x| = 0.1, {:.2e} at 0.05: order {:.2} (expected >= {})",
        check.max_abs_residual[0],
        check.max_abs_residual[1],
        check.observed_order,
        args.degree + 2
    );
    say!("wrote {}", args.out.display());
    Ok(())
}

/// Runs `pamkit eval LAW --x ...`.
pub(crate) fn run_eval(args: EvalArgs) -> Result<(), Error> {
    let text = read(&args.law)?;
    let law = Law::from_json(&text).map_err(|e| in_file(&args.law, e))?;
    let x: Vec<f64> = args
        .x
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| Error::invalid("x", format!("`{}`: {e}", args.x)))?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid("x", "entries must be finite"));
    }
    let mut u = vec![0.0; law.ninputs()];
    law.control(&x, &mut u)?;
    let v = law.value_at(&x)?;
    let list: Vec<String> = u.iter().map(|v| v.to_string()).collect();
    say!("u = [{}]", list.join(", "));
    say!("V = {v}");
    Ok(())
}

/// Largest grid side: 10^4 x 10^4 = 10^8 syntheses is far beyond any scheduling need (the
/// seed's table is 101 x 51), and it keeps the product of the sides far from overflow.
const MAX_GRID_SIDE: usize = pamkit::limits::GRID_SIDE.max as usize;

fn parse_grid(text: &str) -> Result<[usize; 2], Error> {
    let bad = || {
        Error::invalid(
            "grid",
            format!(
                "`{text}` must be POSITIONSxVELOCITIES, e.g. 101x51, each 2 to {MAX_GRID_SIDE}"
            ),
        )
    };
    let (a, b) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = b.trim().parse().map_err(|_| bad())?;
    if !(2..=MAX_GRID_SIDE).contains(&a) || !(2..=MAX_GRID_SIDE).contains(&b) {
        return Err(bad());
    }
    Ok([a, b])
}

fn run_table(args: TableArgs) -> Result<(), Error> {
    let rig: RigName = args.rig.parse()?;
    let params = RigParams::from_file_or_default(rig, args.rig_file.as_deref())?;
    let RigParams::LinearAxis(params) = params else {
        return Err(Error::UnknownName {
            what: "rig with HJB pressure loops",
            name: args.rig.clone(),
            valid: "linear-axis".into(),
        });
    };
    let mut settings = match &args.settings {
        Some(path) => serde_json::from_str::<PressureLoopSettings>(&read(path)?)
            .map_err(|e| Error::json(path, &e))?,
        None => PressureLoopSettings::default(),
    };
    if args.print_settings {
        say!(
            "{}",
            serde_json::to_string_pretty(&settings).expect("settings serialise")
        );
        return Ok(());
    }
    if let Some(d) = args.degree {
        settings.degree = d;
    }
    let Some(out) = &args.out else {
        return Err(Error::invalid("out", "--out FILE is required"));
    };
    let grid = parse_grid(&args.grid)?;
    let pl = PressureLoop::new(&params, settings)?;
    let bar = ProgressBar::new((grid[0] * grid[1]) as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} synthesising [{bar:40}] {pos}/{len} grid points {eta}",
        )
        .expect("static template"),
    );
    let started = std::time::Instant::now();
    let table = pl.synthesise_table(grid, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let json = table.table.to_json()?;
    write_atomically(out, |w| writeln!(w, "{json}"))?;
    say!(
        "{}x{} grid, degree {}, {} muscle: {:.3} s; wrote {}",
        grid[0],
        grid[1],
        table.meta.settings.degree,
        serde_json::to_string(&table.meta.settings.side)
            .expect("side serialises")
            .trim_matches('"'),
        elapsed,
        out.display()
    );
    if let Some(path) = &args.plot {
        plot_law(&table, path)?;
        say!("wrote {}", path.display());
    }
    Ok(())
}

/// The law over pressure (expansion pressure ± 1 bar) for five positions at
/// `x_s' = 0.1 m/s` (seed 001 Fig. 2).
fn plot_law(table: &PressureLoopTable, path: &Path) -> Result<(), Error> {
    let s = &table.meta.settings;
    let velocity = 0.1;
    let curves: Vec<XySeries> = (0..5)
        .map(|k| {
            let x_s = s.position_m[0] + (s.position_m[1] - s.position_m[0]) * k as f64 / 4.0;
            let points = (0..=120)
                .map(|i| {
                    let p_bar = s.expansion_pressure_bar - 1.0 + 2.0 * i as f64 / 120.0;
                    (p_bar, table.feedback_w(x_s, velocity, p_bar * BAR_PA))
                })
                .collect();
            // The local gain at p0 tells curves apart that the plot draws on top of each other.
            let p0 = s.expansion_pressure_bar * BAR_PA;
            let slope = (table.feedback_w(x_s, velocity, p0 + 0.01 * BAR_PA)
                - table.feedback_w(x_s, velocity, p0 - 0.01 * BAR_PA))
                / 0.02;
            XySeries {
                label: format!("x_s = {x_s:.3} m, du/dp(p0) = {slope:.1} W/bar"),
                points,
                style: XyStyle::Line,
            }
        })
        .collect();
    plot_xy(
        &curves,
        path,
        &format!(
            "degree-{} H2-optimal pressure feedback, xdot_s = {velocity} m/s (p0 = {} bar)",
            s.degree, s.expansion_pressure_bar
        ),
        "muscle pressure, bar (abs)",
        "u_FB = R T mdot_FB, W",
    )
}
