//! The two inner pressure loops of the linear axis online (seed 001 section 3, eq. 16, and
//! section 5.2): for each muscle `i` the valve receives the mass flow
//!
//! ```text
//!   R T mdot_i = u_FF,i(p_id, p_id') + u_FB,i(p_i) - u_FB,i(p_id)               (eq. 16)
//! ```
//!
//! - `u_FF,i`: the pressure dynamics (eq. 3) solved for the mass flow that gives `p_id'` at
//!   `p = p_id`, evaluated with the measured carriage position and velocity (the seed's
//!   "gain-scheduled adaptation of the feedforward control law");
//! - `u_FB,i`: the H2-optimal power-series law of the muscle, looked up in its synthesised
//!   table ([`PressureLoopTable::feedback_w`]) at the measured position and velocity;
//! - the valve command is the inverse valve characteristic at the commanded mass flow and the
//!   *measured* pressure (section 5.2), [`crate::plant::valve::Valve::command_for`].
//!
//! Without feedforward ([`InnerPressureLoops::command`] with `feedforward = false`) only the
//! feedback difference `u_FB,i(p_i) - u_FB,i(p_id)` remains: the loop then lags a moving
//! reference and must also reject the volume change of the moving muscle as a disturbance.

use crate::control::pressure_loop::{
    MuscleSide, PressureLoop, PressureLoopSettings, PressureLoopTable,
};
use crate::error::Error;
use crate::plant::drive::AntagonisticDrive;
use crate::plant::linear_axis::LinearAxisParams;
use crate::plant::pressure::{pressure_rate, pressure_rate_partials};

/// Grid of the synthesised tables: the `pamkit synth pressure-table` default (101 positions x
/// 51 velocities: 2.7 mm and 16 mm/s spacing over the default ranges, fine against the
/// laws' variation, synthesised in about 0.05 s per muscle).
pub const DEFAULT_TABLE_GRID: [usize; 2] = [101, 51];

/// The inner loops of both muscles (see the module docs).
#[derive(Clone, Debug)]
pub struct InnerPressureLoops {
    drive: AntagonisticDrive,
    tables: [PressureLoopTable; 2],
}

/// What one evaluation commanded, per muscle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InnerCommand {
    /// Valve commands, V.
    pub valve_v: [f64; 2],
    /// Feedforward part `u_FF`, W (`R T mdot`).
    pub feedforward_w: [f64; 2],
    /// Feedback part `u_FB(p) - u_FB(p_d)`, W.
    pub feedback_w: [f64; 2],
}

impl InnerPressureLoops {
    /// Synthesises both muscles' tables for the nominal rig `params` with `settings` (its
    /// `side` is overridden per muscle) on a `grid` of positions x velocities.
    pub fn synthesise(
        params: &LinearAxisParams,
        settings: &PressureLoopSettings,
        grid: [usize; 2],
    ) -> Result<InnerPressureLoops, Error> {
        let table = |side| {
            let s = PressureLoopSettings {
                side,
                ..settings.clone()
            };
            PressureLoop::new(params, s)?.synthesise_table(grid, &|| {})
        };
        let tables = [table(MuscleSide::Left)?, table(MuscleSide::Right)?];
        InnerPressureLoops::with_tables(params, tables)
    }

    /// Uses already synthesised tables `[left, right]` (e.g. read from files).
    pub fn with_tables(
        params: &LinearAxisParams,
        tables: [PressureLoopTable; 2],
    ) -> Result<InnerPressureLoops, Error> {
        for (table, side) in tables.iter().zip([MuscleSide::Left, MuscleSide::Right]) {
            if table.meta.settings.side != side {
                return Err(Error::invalid(
                    "side",
                    format!("the {side:?} muscle's table was synthesised for another muscle"),
                ));
            }
        }
        Ok(InnerPressureLoops {
            drive: params.build()?,
            tables,
        })
    }

    /// The tables `[left, right]`.
    pub fn tables(&self) -> &[PressureLoopTable; 2] {
        &self.tables
    }

    /// The feedback degree of the tables.
    pub fn degree(&self) -> u32 {
        self.tables[0].meta.settings.degree
    }

    /// `u_FF,i = R T mdot` (W) that gives the pressure rate `p_rate` at pressure `p_pa` of
    /// muscle `i` at carriage position `x_m` and velocity `v_mps` (eq. 3 solved for `mdot`).
    #[inline]
    pub fn feedforward_w(&self, i: usize, x_m: f64, v_mps: f64, p_pa: f64, p_rate: f64) -> f64 {
        let d = &self.drive;
        let side = &d.sides[i];
        let (dl, dl_rate) = (side.contraction(x_m), side.contraction_gain * v_mps);
        let free: f64 = pressure_rate(&d.gas, &d.muscle, side.muscles, dl, dl_rate, p_pa, 0.0);
        let gain =
            pressure_rate_partials(&d.gas, &d.muscle, side.muscles, dl, dl_rate, p_pa, 0.0).d_mdot;
        d.gas.rt() * (p_rate - free) / gain
    }

    /// The valve commands for the measured carriage state `(x_m, v_mps)` and pressures
    /// `p_pa`, desired pressures `p_d_pa` and their rates `p_d_rate` (eq. 16 and the inverse
    /// valve characteristic). Allocates nothing.
    #[inline]
    pub fn command(
        &self,
        x_m: f64,
        v_mps: f64,
        p_pa: [f64; 2],
        p_d_pa: [f64; 2],
        p_d_rate: [f64; 2],
        feedforward: bool,
    ) -> InnerCommand {
        let mut out = InnerCommand::default();
        for i in 0..2 {
            let table = &self.tables[i];
            let fb =
                table.feedback_w(x_m, v_mps, p_pa[i]) - table.feedback_w(x_m, v_mps, p_d_pa[i]);
            let ff = if feedforward {
                self.feedforward_w(i, x_m, v_mps, p_d_pa[i], p_d_rate[i])
            } else {
                0.0
            };
            let mdot = (ff + fb) / self.drive.gas.rt();
            out.valve_v[i] = self.drive.valve.command_for(mdot, p_pa[i]);
            out.feedforward_w[i] = ff;
            out.feedback_w[i] = fb;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::model::ContinuousModel;
    use nalgebra::SVector;

    fn loops(degree: u32) -> (LinearAxisParams, InnerPressureLoops) {
        let params = LinearAxisParams::default();
        let settings = PressureLoopSettings {
            degree,
            ..PressureLoopSettings::default()
        };
        let l = InnerPressureLoops::synthesise(&params, &settings, [28, 17]).unwrap();
        (params, l)
    }

    #[test]
    fn feedforward_reproduces_the_desired_pressure_rate_through_the_plant() {
        // At p = p_d the feedback difference vanishes, so the commanded flow is the
        // feedforward's; the plant's own pressure rate must then be p_d' (where the valve is
        // not saturated).
        let (params, l) = loops(3);
        let drive = params.build().unwrap();
        for (x, v, p, rate) in [
            (0.1, 0.2, 4.3e5, 1.5e5),
            (0.2, -0.1, 3.5e5, -2e5),
            (0.155, 0.0, 5e5, 0.0),
        ] {
            let c = l.command(x, v, [p, p], [p, p], [rate, -rate], true);
            assert_eq!(c.feedback_w, [0.0, 0.0]);
            let state = SVector::from([x, v, p, p]);
            let u = SVector::from(c.valve_v);
            let pdot = drive.derivative(&state, &u, 0.0);
            assert!((pdot[2] - rate).abs() < 1e-6 * 2e5, "{} vs {rate}", pdot[2]);
            assert!(
                (pdot[3] + rate).abs() < 1e-6 * 2e5,
                "{} vs {}",
                pdot[3],
                -rate
            );
        }
    }

    #[test]
    fn feedback_pushes_the_pressure_towards_its_reference() {
        for degree in [1, 3] {
            let (_, l) = loops(degree);
            let c = l.command(0.155, 0.0, [3.9e5, 4.1e5], [4e5, 4e5], [0.0; 2], true);
            assert!(c.valve_v[0] > 5.0 && c.valve_v[1] < 5.0, "{:?}", c.valve_v);
        }
    }

    #[test]
    fn tables_for_the_wrong_muscle_are_refused() {
        let params = LinearAxisParams::default();
        let left = PressureLoop::new(&params, PressureLoopSettings::default())
            .unwrap()
            .synthesise_table([5, 5], &|| {})
            .unwrap();
        assert!(InnerPressureLoops::with_tables(&params, [left.clone(), left]).is_err());
    }
}
