//! The flat-system trait: states, their rates and the inputs from the flat outputs and their
//! time derivatives (the inverse dynamics of seed 001 eq. 46-47 and 16, seed 003 eq. 13-15,
//! 20-22 and 26-31, seed 000 eq. 1). Rigs implement it; this crate knows none of them.

use crate::move_list::Jet;

/// A point of a trajectory in state space, from the inverse dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatPoint<const N: usize, const M: usize> {
    /// The state.
    pub state: [f64; N],
    /// Its time derivative along the trajectory.
    pub state_rate: [f64; N],
    /// The input that produces `state_rate` at `state`.
    pub input: [f64; M],
}

/// A reference the system cannot follow: which quantity, the value it would need, the limit.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("{quantity} would be {value:.6e}, beyond its limit {limit:.6e}")]
pub struct Infeasible {
    /// Name of the quantity, with its unit (`p_l_pa`, `valve_opening_r`, `x_m`, ...).
    pub quantity: &'static str,
    /// The value the reference requires.
    pub value: f64,
    /// The limit it exceeds.
    pub limit: f64,
}

/// A differentially flat system with `P` flat outputs, `N` states and `M` inputs.
pub trait FlatSystem<const P: usize, const N: usize, const M: usize> {
    /// Names of the flat outputs, with units (`x_m`, `p_mean_pa`).
    fn output_names(&self) -> [&'static str; P];

    /// States, rates and inputs for the flat outputs' jets `y` (value first). Reports what the
    /// system cannot do instead of clipping it. Allocates nothing.
    fn inverse(&self, y: &[Jet; P]) -> Result<FlatPoint<N, M>, Infeasible>;

    /// The forward output map `y = h(x, u)` (a flat output may be an input, as the mean
    /// pressure is for the carriage mechanics).
    fn outputs(&self, state: &[f64; N], input: &[f64; M]) -> [f64; P];

    /// Advances internal memory (hysteresis) to `point`, the last point evaluated along the
    /// trajectory. Memoryless systems keep the default, which does nothing.
    fn commit(&mut self, _point: &FlatPoint<N, M>) {}
}

/// Walks the trajectory `reference(t, y)` through `system` at `times` (committing each point)
/// and returns the first time and quantity it cannot follow.
pub fn first_infeasible<S, const P: usize, const N: usize, const M: usize>(
    system: &mut S,
    mut reference: impl FnMut(f64, &mut [Jet; P]),
    times: impl IntoIterator<Item = f64>,
) -> Option<(f64, Infeasible)>
where
    S: FlatSystem<P, N, M>,
{
    let mut y = [[0.0; crate::JET_LEN]; P];
    for t in times {
        reference(t, &mut y);
        match system.inverse(&y) {
            Ok(point) => system.commit(&point),
            Err(e) => return Some((t, e)),
        }
    }
    None
}
