//! Time-series plots of logs, PNG or SVG by the file extension, drawn with plotters and the
//! embedded DejaVu Sans font (no system fonts needed). Columns are grouped into one panel per
//! unit, read from the unit suffix of their names (`x_m`, `p_l_bar`, `u_l_v`, ...).

use pamkit::error::Error;
use pamkit::log::Log;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

mod xy;
pub use pamkit::figure::{XySeries, XyStyle};
use pamkit::units::unit_of;
pub use xy::{plot_xy, plot_xy_scaled};

const FONT: &str = "pamkit-sans";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is embedded; registration can only fail on a corrupt font file.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The series legend, in the same style on every chart.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT, 13).into_font())
        .draw()
        .map_err(|err| err.to_string())
}

/// A human-readable axis label for a unit suffix.
fn unit_label(unit: &str) -> String {
    match unit {
        "m" => "position, m".into(),
        "mps" => "velocity, m/s".into(),
        "mps2" => "acceleration, m/s^2".into(),
        "mps3" => "jerk, m/s^3".into(),
        "barps" => "pressure rate, bar/s".into(),
        "barps2" => "bar/s^2".into(),
        "barps3" => "bar/s^3".into(),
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

/// Something that draws itself on any plotters backend.
trait Figure {
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draws on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Checks that `path` names a plot pamkit can draw (.png or .svg), before anything is
/// computed or written.
pub fn check_plot_path(path: &Path) -> Result<(), Error> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png" | "svg") => Ok(()),
        _ => Err(Error::Plot {
            path: path.to_path_buf(),
            message: "the file name must end in .png or .svg".into(),
        }),
    }
}

/// Checks that the output files `outputs` (flag, path) are pairwise different, so that no
/// output overwrites another.
pub fn check_distinct_outputs(outputs: &[(&str, &Path)]) -> Result<(), Error> {
    for (i, (a, pa)) in outputs.iter().enumerate() {
        for (b, pb) in &outputs[i + 1..] {
            if pa == pb && !pamkit::table::is_device(pa) {
                return Err(Error::invalid(
                    *b,
                    format!(
                        "is the same file as {a} ({}): one would overwrite the other",
                        pa.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Renders `figure` into `path` (.png or .svg) through a temporary file renamed into place
/// when complete.
fn render(figure: &impl Figure, path: &Path) -> Result<(), Error> {
    register_font();
    check_plot_path(path)?;
    let plot_err = |message: String| Error::Plot {
        path: path.to_path_buf(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    let tmp = path.with_extension(format!("partial.{}", ext.as_deref().unwrap_or("")));
    let drawn = match ext.as_deref() {
        Some("png") => {
            let root = BitMapBackend::new(&tmp, figure.size()).into_drawing_area();
            figure
                .draw(&root)
                .and_then(|_| root.present().map_err(|e| e.to_string()))
        }
        Some("svg") => {
            let root = SVGBackend::new(&tmp, figure.size()).into_drawing_area();
            figure
                .draw(&root)
                .and_then(|_| root.present().map_err(|e| e.to_string()))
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

struct TimeSeries<'a> {
    log: &'a Log,
    panels: Vec<(String, Vec<usize>)>,
    title: &'a str,
}

impl Figure for TimeSeries<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 60 + 220 * self.panels.len() as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(root, self.log, &self.panels, self.title)
    }
}

/// Plots every column of `log` against its first column (time) into `path` (.png or .svg).
pub fn plot_log(log: &Log, path: &Path, title: &str) -> Result<(), Error> {
    if log.rows() < 2 {
        return Err(Error::Plot {
            path: path.to_path_buf(),
            message: "fewer than two samples to plot".into(),
        });
    }
    render(
        &TimeSeries {
            log,
            panels: panels(log),
            title,
        },
        path,
    )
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
        draw_legend(&mut chart)?;
    }
    Ok(())
}

/// Histogram of durations (microseconds, log-spaced bins), one colour per series, with the
/// sampling budget as a vertical line if given, into `path` (.png or .svg).
pub fn plot_histogram(
    series: &[(&str, Vec<f64>)],
    budget_us: Option<f64>,
    path: &Path,
    title: &str,
) -> Result<(), Error> {
    let all = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .chain(budget_us);
    let (lo, hi) = all.fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    if !(lo > 0.0 && hi.is_finite()) {
        return Err(Error::Plot {
            path: path.to_path_buf(),
            message: "no positive durations to plot".into(),
        });
    }
    let (l0, l1) = (
        lo.log10().floor(),
        hi.log10().ceil().max(lo.log10().floor() + 1.0),
    );
    let width = (l1 - l0) / HISTOGRAM_BINS as f64;
    let counts = series
        .iter()
        .map(|(name, v)| {
            let mut c = vec![0u32; HISTOGRAM_BINS];
            for &d in v {
                let b = (((d.log10() - l0) / width) as usize).min(HISTOGRAM_BINS - 1);
                c[b] += 1;
            }
            (name.to_string(), c)
        })
        .collect();
    render(
        &Histogram {
            counts,
            log_range: (l0, l1),
            budget_us,
            title,
        },
        path,
    )
}

const HISTOGRAM_BINS: usize = 60;

struct Histogram<'a> {
    counts: Vec<(String, Vec<u32>)>,
    log_range: (f64, f64),
    budget_us: Option<f64>,
    title: &'a str,
}

impl Figure for Histogram<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 500)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
        let (l0, l1) = self.log_range;
        let width = (l1 - l0) / HISTOGRAM_BINS as f64;
        let top = self
            .counts
            .iter()
            .flat_map(|(_, c)| c)
            .copied()
            .max()
            .unwrap_or(1) as f64
            * 1.1;
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, (FONT, 20).into_font())
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(l0..l1, 0.0..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("solve time, us")
            .y_desc("samples")
            .x_label_formatter(&|v| format!("{:.3}", 10f64.powf(*v)))
            .label_style((FONT, 13).into_font())
            .axis_desc_style((FONT, 14).into_font())
            .draw()
            .map_err(e)?;
        for (i, (name, c)) in self.counts.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(c.iter().enumerate().map(|(b, &n)| {
                    let x0 = l0 + b as f64 * width;
                    Rectangle::new(
                        [(x0, 0.0), (x0 + width, f64::from(n))],
                        color.mix(0.6).filled(),
                    )
                }))
                .map_err(e)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], color.filled())
                });
        }
        if let Some(b) = self.budget_us {
            let at = b.log10();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(at, 0.0), (at, top)],
                    RED.stroke_width(2),
                )))
                .map_err(e)?
                .label(format!("budget {b} us"))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], RED.stroke_width(2)));
        }
        draw_legend(&mut chart)?;
        Ok(())
    }
}
