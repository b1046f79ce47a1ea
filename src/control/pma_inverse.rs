//! Flatness-based inverse dynamics of the single muscle of seed 000 (`carbonell-pma`): the
//! contraction `x` is the flat output of `M x'' = u - K(x, x') x - B(x, x') x' + d` (eq. 1-3),
//! so `u = M x_d'' + K x_d + B x_d' - d` along the reference.

use crate::plant::carbonell::CarbonellPma;
use crate::plant::model::ContinuousModel;
use nalgebra::SVector;
use pamkit_flatness::{FlatPoint, FlatSystem, Infeasible, Jet};

/// The inverse dynamics of the single muscle.
#[derive(Clone, Debug)]
pub struct PmaInverse {
    model: CarbonellPma,
    /// Known disturbance force, N (0: the nominal feedforward).
    pub disturbance_n: f64,
}

impl PmaInverse {
    /// The inverse of `model`.
    pub fn new(model: CarbonellPma) -> PmaInverse {
        PmaInverse {
            model,
            disturbance_n: 0.0,
        }
    }
}

impl FlatSystem<1, 2, 1> for PmaInverse {
    fn output_names(&self) -> [&'static str; 1] {
        ["x"]
    }

    fn inverse(&self, y: &[Jet; 1]) -> Result<FlatPoint<2, 1>, Infeasible> {
        let [x, v, a, ..] = y[0];
        // The model is affine in u: u = M a - (free acceleration) M.
        let state = SVector::from([x, v]);
        let free = self
            .model
            .derivative(&state, &SVector::from([0.0]), self.disturbance_n)[1];
        let u = self.model.params().mass_kg * (a - free);
        Ok(FlatPoint {
            state: [x, v],
            state_rate: [v, a],
            input: [u],
        })
    }

    fn outputs(&self, state: &[f64; 2], _input: &[f64; 1]) -> [f64; 1] {
        [state[0]]
    }
}
