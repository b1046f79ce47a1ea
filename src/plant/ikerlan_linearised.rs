//! The Ikerlan arm on its single 5/3 valve linearised at rest at the centre of its range: the
//! small-signal model from the valve's command deviation `du` (V) to the arm angle (deg) that
//! seed 002's identified models G0, G3N and G6 (section III) describe at 0, 3 and 6 kg.
//!
//! The state is `(theta, theta', p_1, p_2)` at rest at `theta = 0` with the muscles balanced
//! (`IkerlanArmParams::rest_state`); `(A, B)` are the analytic Jacobians of
//! `crate::plant::ikerlan_arm_circuit::SingleValveArm` at `du = 0`. The Coulomb friction is
//! left out: its smoothed `tanh(v / v_s)` has the slope `F_c / v_s` at rest, a damping that
//! only holds while the arm sticks, not in the small motions a frequency response describes
//! (the moving-arm friction, as `tests/ikerlan_arm_single_valve.rs` checks against G3N).

use crate::error::Error;
use crate::plant::ikerlan_arm::IkerlanArmParams;
use crate::plant::ikerlan_arm_circuit::SingleValveArm;
use crate::plant::linear_system::StateSpace;
use crate::plant::model::ContinuousModel;
use nalgebra::{DMatrix, SVector};

/// The linearised single-valve arm of `params` (module docs).
pub fn linearised_single_valve(params: &IkerlanArmParams) -> Result<StateSpace, Error> {
    let mut p = params.clone();
    p.friction.coulomb = 0.0;
    let arm = SingleValveArm(p.build_profiled(true)?);
    let x = p.rest_state(0.0)?;
    let (a, b) = arm.jacobians(&x, &SVector::from([0.0]), 0.0);
    StateSpace::new(
        DMatrix::from_fn(4, 4, |i, j| a[(i, j)]),
        DMatrix::from_fn(4, 1, |i, _| b[(i, 0)]),
        DMatrix::from_fn(1, 4, |_, j| {
            if j == 0 {
                180.0 / std::f64::consts::PI
            } else {
                0.0
            }
        }),
        DMatrix::zeros(1, 1),
    )
    .map_err(|e| Error::invalid("ikerlan-arm", format!("linearisation: {e}")))
}
