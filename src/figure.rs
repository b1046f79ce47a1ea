//! The data of an x-y figure (fits against measurements, hysteresis loops, trade-off curves):
//! what a fit or a sweep hands to a front end to draw. The library draws nothing; the command
//! line draws these with plotters (`pamkit fit ... --plot`).

/// How an [`XySeries`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum XyStyle {
    /// A polyline through the points in order (a hysteresis loop, a time series).
    Line,
    /// Small dots (measured against predicted).
    Points,
}

/// One series of an x-y chart.
#[derive(Clone, Debug)]
pub struct XySeries {
    /// Legend label.
    pub label: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line or dots.
    pub style: XyStyle,
}
