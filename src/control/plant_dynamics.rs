//! Any rig model as NMPC dynamics: [`PlantDynamics`] wraps a
//! [`ContinuousModel`] with a disturbance estimate and
//! implements [`pamkit_nmpc::ContinuousDynamics`] with the rig's analytic Jacobians. (The
//! solver crate knows nothing of rigs; the rigs implement its trait here.)

use crate::plant::ContinuousModel;
use nalgebra::{SMatrix, SVector};
use pamkit_nmpc::ContinuousDynamics;

/// A rig model with a disturbance estimate `d` as NMPC dynamics.
#[derive(Clone, Debug)]
pub struct PlantDynamics<R> {
    /// The rig model.
    pub model: R,
    /// Disturbance estimate in the rig's generalised force unit.
    pub disturbance: f64,
}

impl<const N: usize, const M: usize, R: ContinuousModel<N, M>> ContinuousDynamics<N, M>
    for PlantDynamics<R>
{
    #[inline]
    fn f(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.model.derivative(x, u, self.disturbance)
    }

    #[inline]
    fn f_with_jacobians(
        &self,
        x: &SVector<f64, N>,
        u: &SVector<f64, M>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, M>) {
        self.model.derivative_and_jacobians(x, u, self.disturbance)
    }
}
