//! The engine's adapters of the plants whose measurement is their whole state: the single
//! muscle (seed 000) and the nonlinear Ikerlan arm (seed 002, on one valve or two).

use crate::cascade::engine::Rig;
use crate::cascade::ode::{drive_row, Ode};
use crate::control::pma_inverse::PmaInverse;
use crate::error::Error;
use crate::plant::carbonell::CarbonellPma;
use crate::plant::model::ContinuousModel;
use pamkit_flatness::{FlatSystem, Jet};

/// The rig's log row at `t_s` from the plant, the reference jets (none open loop) and the
/// input.
pub type RowFn<R, const N: usize, const M: usize> =
    dyn Fn(&Ode<R, N, M>, f64, &[Jet], &[f64], &mut [f64]);

/// A plant measured by its state, with its log columns and row.
pub struct StateRig<R, const N: usize, const M: usize> {
    ode: Ode<R, N, M>,
    columns: Vec<String>,
    row: Box<RowFn<R, N, M>>,
}

impl<R, const N: usize, const M: usize> StateRig<R, N, M> {
    /// `ode` logged with `columns` by `row`.
    pub fn new(ode: Ode<R, N, M>, columns: Vec<String>, row: Box<RowFn<R, N, M>>) -> Self {
        StateRig { ode, columns, row }
    }

    /// The plant (to restart it).
    pub fn ode_mut(&mut self) -> &mut Ode<R, N, M> {
        &mut self.ode
    }

    /// The plant.
    pub fn ode(&self) -> &Ode<R, N, M> {
        &self.ode
    }
}

impl<R: ContinuousModel<N, M>, const N: usize, const M: usize> Rig for StateRig<R, N, M> {
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }
    fn sizes(&self) -> (usize, usize) {
        (N, M)
    }
    fn measure(&self, m: &mut [f64]) {
        m.copy_from_slice(self.ode.x.as_slice());
    }
    fn row(&self, t: f64, r: &[Jet], _m: &[f64], u: &[f64], out: &mut [f64]) {
        (self.row)(&self.ode, t, r, u, out)
    }
    fn advance(&mut self, t_s: f64, u: &[f64]) -> Result<(), Error> {
        self.ode.advance(t_s, u)
    }
}

/// The single muscle: log `t_s, x_m, v_mps, u_n, d_n, x_ref_m, e_x_m, u_ff_n` (`u_ff_n`: the
/// exact inverse dynamics along the reference, `d = 0`, against which the feedback's share
/// of the input shows).
pub fn pma_rig(ode: Ode<CarbonellPma, 2, 1>) -> StateRig<CarbonellPma, 2, 1> {
    let inverse = PmaInverse::new(ode.model.clone());
    StateRig {
        ode,
        columns: [
            "t_s", "x_m", "v_mps", "u_n", "d_n", "x_ref_m", "e_x_m", "u_ff_n",
        ]
        .map(String::from)
        .to_vec(),
        row: Box::new(move |ode, t, r, u, out| {
            let (x, r) = (&ode.x, &r[0]);
            let u_ff = inverse.inverse(&[*r]).map_or(f64::NAN, |p| p.input[0]);
            let d = ode.disturbance.at(t);
            out.copy_from_slice(&[t, x[0], x[1], u[0], d, r[0], r[0] - x[0], u_ff]);
        }),
    }
}

/// The nonlinear arm on `M` valve inputs (`u_1_v, u_2_v`, or `du_v` on one valve): log
/// `t_s, theta_rad, omega_radps, p_1_bar, p_2_bar`, the inputs, `theta_ref_rad, e_theta_rad`.
pub fn arm_rig<R: ContinuousModel<4, M>, const M: usize>(ode: Ode<R, 4, M>) -> StateRig<R, 4, M> {
    let inputs: &[&str] = if M == 2 {
        &["u_1_v", "u_2_v"]
    } else {
        &["du_v"]
    };
    StateRig {
        ode,
        columns: ["t_s", "theta_rad", "omega_radps", "p_1_bar", "p_2_bar"]
            .iter()
            .chain(inputs)
            .chain(&["theta_ref_rad", "e_theta_rad"])
            .map(|c| c.to_string())
            .collect(),
        row: Box::new(|ode, t, r, u, out| {
            let x = &ode.x;
            out[..5].copy_from_slice(&drive_row(t, x));
            out[5..5 + M].copy_from_slice(u);
            out[5 + M..].copy_from_slice(&[r[0][0], r[0][0] - x[0]]);
        }),
    }
}
