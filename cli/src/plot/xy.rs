//! Scatter and line charts of paired columns (`plot_xy`, `plot_xy_scaled`): fits against
//! measurements, hysteresis loops, trade-off curves, on linear or logarithmic axes.

use super::{draw_legend, render, Figure, FONT};
use pamkit::error::Error;
use pamkit::figure::{XySeries, XyStyle};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

struct XyChart<'a> {
    series: &'a [XySeries],
    labels: (&'a str, &'a str),
    title: &'a str,
    log_y: bool,
}

/// The mesh, the series and the legend of an x-y chart on either kind of y axis.
fn draw_xy<'a, DB, X, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[XySeries],
    labels: (&str, &str),
    log_y: bool,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
    // Log axes' tick values carry rounding noise (0.6000000001): three decimals at most.
    let tidy = |v: &f64| format!("{}", (v * 1e3).round() / 1e3);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(labels.0)
        .y_desc(labels.1)
        .label_style((FONT, 13).into_font())
        .axis_desc_style((FONT, 14).into_font());
    if log_y {
        mesh.y_label_formatter(&tidy);
    }
    mesh.draw().map_err(e)?;
    for (i, s) in series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let anno = match s.style {
            XyStyle::Line => chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(e)?,
            XyStyle::Points => chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(e)?,
        };
        anno.label(s.label.as_str()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
        });
    }
    draw_legend(&mut chart)
}

impl Figure for XyChart<'_> {
    fn size(&self) -> (u32, u32) {
        (800, 560)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |err: DrawingAreaErrorKind<DB::ErrorType>| err.to_string();
        let all = self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in all {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        let pad = |lo: f64, hi: f64| {
            let d = if hi > lo {
                0.04 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1e-9)
            };
            (lo - d)..(hi + d)
        };
        root.fill(&WHITE).map_err(e)?;
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(self.title, (FONT, 20).into_font())
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70);
        if self.log_y {
            let chart = builder
                .build_cartesian_2d(pad(x0, x1), (0.8 * y0..1.25 * y1).log_scale())
                .map_err(e)?;
            draw_xy(chart, self.series, self.labels, self.log_y)
        } else {
            let chart = builder
                .build_cartesian_2d(pad(x0, x1), pad(y0, y1))
                .map_err(e)?;
            draw_xy(chart, self.series, self.labels, self.log_y)
        }
    }
}

/// An x-y chart of `series` into `path` (.png or .svg): measured against model, hysteresis
/// loops.
pub fn plot_xy(
    series: &[XySeries],
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
) -> Result<(), Error> {
    plot_xy_scaled(series, path, title, (x_label, y_label), false)
}

/// As [`plot_xy`], with a logarithmic y axis when `log_y` (all y must then be positive).
pub fn plot_xy_scaled(
    series: &[XySeries],
    path: &Path,
    title: &str,
    labels: (&str, &str),
    log_y: bool,
) -> Result<(), Error> {
    let all_positive = series.iter().flat_map(|s| &s.points).all(|p| p.1 > 0.0);
    if series.iter().all(|s| s.points.len() < 2) || (log_y && !all_positive) {
        return Err(Error::Plot {
            path: path.to_path_buf(),
            message: "fewer than two points to plot, or a value <= 0 on a log axis".into(),
        });
    }
    render(
        &XyChart {
            series,
            labels,
            title,
            log_y,
        },
        path,
    )
}
