//! The figures of a seed 001 cascade run: the signals of seed 001 Fig. 4 (position and its
//! error, mean pressure and its error, muscle pressures, valve inputs) plus the disturbance
//! estimate, and the outer solver's per-solve times for the histogram against the budget.

use crate::cascade::linear_axis_cascade::NO_SOLVE;
use crate::error::Error;
use crate::log::Log;

/// Log columns of the Fig. 4 panels, as `(new name, log column, factor)`; the unit suffix of
/// the new name picks the panel.
const FIG4: [(&str, &str, f64); 11] = [
    ("x_m", "x_m", 1.0),
    ("x_ref_m", "x_ref_m", 1.0),
    ("e_x_mm", "e_x_m", 1e3),
    ("p_mean_bar", "p_mean_bar", 1.0),
    ("p_mean_ref_bar", "p_mean_ref_bar", 1.0),
    ("p_l_bar", "p_l_bar", 1.0),
    ("p_r_bar", "p_r_bar", 1.0),
    ("e_p_mean_mbar", "e_p_mean_bar", 1e3),
    ("u_l_v", "u_l_v", 1.0),
    ("u_r_v", "u_r_v", 1.0),
    ("d_hat_n", "d_hat_n", 1.0),
];

/// The Fig. 4 signals of a linear-axis cascade log (columns of
/// `crate::cascade::linear_axis_loop`), for the command line's `plot_log`.
pub fn fig4_log(log: &Log) -> Result<Log, Error> {
    let column = |name: &str| {
        log.column(name)
            .ok_or_else(|| Error::invalid("log", format!("no column {name} in the cascade log")))
    };
    let t = column("t_s")?;
    let series = FIG4
        .iter()
        .map(|(_, c, f)| column(c).map(|v| v.into_iter().map(|x| x * f).collect::<Vec<_>>()))
        .collect::<Result<Vec<_>, _>>()?;
    let mut names = vec!["t_s".to_string()];
    names.extend(FIG4.iter().map(|(n, _, _)| n.to_string()));
    let mut out = Log::new(names);
    out.reserve_rows(t.len());
    let mut row = vec![0.0; 1 + FIG4.len()];
    for (k, tk) in t.iter().enumerate() {
        row[0] = *tk;
        for (slot, s) in row[1..].iter_mut().zip(&series) {
            *slot = s[k];
        }
        out.push_row(&row);
    }
    Ok(out)
}

/// The outer solver's wall time of every solve (us): the `outer_solve_us` of the samples
/// whose `outer_status` records a solve.
pub fn outer_solve_times(log: &Log) -> Vec<f64> {
    let (times, status) = (
        log.column("outer_solve_us").unwrap_or_default(),
        log.column("outer_status").unwrap_or_default(),
    );
    times
        .iter()
        .zip(&status)
        .filter(|(_, s)| **s != NO_SOLVE)
        .map(|(t, _)| *t)
        .collect()
}
