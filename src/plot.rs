//! Time-series plots of logs, PNG or SVG by the file extension, drawn with plotters and the
//! embedded DejaVu Sans font (no system fonts needed). Columns are grouped into one panel per
//! unit, read from the unit suffix of their names (`x_m`, `p_l_bar`, `u_l_v`, ...).

use crate::error::Error;
use crate::log::Log;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

const FONT: &str = "pamkit-sans";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is embedded; registration can only fail on a corrupt font file.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The unit suffix of a column name (`p_l_bar` -> `bar`), or the whole name.
pub fn unit_of(column: &str) -> &str {
    column.rsplit_once('_').map_or(column, |(_, u)| u)
}

/// A human-readable axis label for a unit suffix.
fn unit_label(unit: &str) -> String {
    match unit {
        "m" => "position, m".into(),
        "mps" => "velocity, m/s".into(),
        "bar" => "pressure, bar (abs)".into(),
        "v" => "valve command, V".into(),
        "n" => "force, N".into(),
        "kgps" => "mass flow, kg/s".into(),
        "rad" => "angle, rad".into(),
        "radps" => "angular velocity, rad/s".into(),
        "deg" => "angle, deg".into(),
        other => other.to_string(),
    }
}

/// Panels: unit and the indices of its columns, in order of first appearance (time excluded).
fn panels(log: &Log) -> Vec<(String, Vec<usize>)> {
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for (j, c) in log.columns().iter().enumerate().skip(1) {
        let unit = unit_of(c).to_string();
        match out.iter_mut().find(|(u, _)| *u == unit) {
            Some((_, cols)) => cols.push(j),
            None => out.push((unit, vec![j])),
        }
    }
    out
}

/// Plots every column of `log` against its first column (time) into `path` (.png or .svg).
pub fn plot_log(log: &Log, path: &Path, title: &str) -> Result<(), Error> {
    register_font();
    let plot_err = |message: String| Error::Plot {
        path: path.to_path_buf(),
        message,
    };
    if log.rows() < 2 {
        return Err(plot_err("fewer than two samples to plot".into()));
    }
    let panels = panels(log);
    let height = 60 + 220 * panels.len() as u32;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    // Draw into a temporary file, renamed into place when complete.
    let tmp = path.with_extension(format!("partial.{}", ext.as_deref().unwrap_or("")));
    let drawn = match ext.as_deref() {
        Some("png") => {
            let root = BitMapBackend::new(&tmp, (1000, height)).into_drawing_area();
            draw(&root, log, &panels, title).and_then(|_| root.present().map_err(|e| e.to_string()))
        }
        Some("svg") => {
            let root = SVGBackend::new(&tmp, (1000, height)).into_drawing_area();
            draw(&root, log, &panels, title).and_then(|_| root.present().map_err(|e| e.to_string()))
        }
        _ => return Err(plot_err("the file name must end in .png or .svg".into())),
    };
    match drawn {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)),
        Err(message) => {
            let _ = std::fs::remove_file(&tmp);
            Err(plot_err(message))
        }
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    panels: &[(String, Vec<usize>)],
    title: &str,
) -> Result<(), String> {
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(title, (FONT, 22).into_font()).map_err(e)?;
    let areas = root.split_evenly((panels.len(), 1));
    let t: Vec<f64> = (0..log.rows()).map(|k| log.row(k)[0]).collect();
    let (t0, t1) = (t[0], t[t.len() - 1]);
    for (area, (unit, cols)) in areas.iter().zip(panels) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &j in cols {
            for k in 0..log.rows() {
                let v = log.row(k)[j];
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.5 * lo.abs().max(1e-9)
        };
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("t, s")
            .y_desc(unit_label(unit))
            .label_style((FONT, 13).into_font())
            .axis_desc_style((FONT, 14).into_font())
            .draw()
            .map_err(e)?;
        for (i, &j) in cols.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    (0..log.rows()).map(|k| (t[k], log.row(k)[j])),
                    color.stroke_width(2),
                ))
                .map_err(e)?
                .label(log.columns()[j].clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font((FONT, 13).into_font())
            .draw()
            .map_err(e)?;
    }
    Ok(())
}
