//! Stage dimensions of the Riccati solver, at compile time or at run time.

use super::RiccatiQp;

/// The stage dimensions of a [`RiccatiQp`](super::RiccatiQp): states `nx`, inputs `nu`,
/// augmented state `na` (`nx`, or `nx + nu` with rate weights). [`FixedDims`] makes them
/// compile-time constants (the small loops of every stage unroll), [`DynDims`] carries them
/// at run time.
pub trait StageDims: Clone + std::fmt::Debug {
    /// States per stage.
    fn nx(&self) -> usize;
    /// Inputs per stage.
    fn nu(&self) -> usize;
    /// Augmented state size.
    fn na(&self) -> usize;

    /// Stage `i` of the backward sweep for the fixed inputs in `x` (the recursion stated in
    /// `nmpc/src/qp/riccati_qp.rs`, see [`RiccatiQp`]); `false` if the reduced Hessian
    /// `H_FF` is not positive definite. The default runs at run-time sizes; [`FixedDims`]
    /// runs the kernel of compile-time sizes.
    fn sweep_stage(solver: &mut RiccatiQp<Self>, i: usize, x: &[f64]) -> bool
    where
        Self: Sized,
    {
        solver.sweep_stage_any(i, x)
    }
}

/// `NX` states, `NU` inputs, no rate weights (`na = nx`), known at compile time.
#[derive(Clone, Copy, Debug, Default)]
pub struct FixedDims<const NX: usize, const NU: usize>;

impl<const NX: usize, const NU: usize> StageDims for FixedDims<NX, NU> {
    #[inline(always)]
    fn nx(&self) -> usize {
        NX
    }
    #[inline(always)]
    fn nu(&self) -> usize {
        NU
    }
    #[inline(always)]
    fn na(&self) -> usize {
        NX
    }
    #[inline(always)]
    fn sweep_stage(solver: &mut RiccatiQp<Self>, i: usize, x: &[f64]) -> bool {
        super::fixed_stage::sweep_stage(solver, i, x)
    }
}

/// Stage dimensions known at run time (any shape, rate weights allowed).
#[derive(Clone, Copy, Debug)]
pub struct DynDims {
    pub(super) nx: usize,
    pub(super) nu: usize,
    pub(super) na: usize,
}

impl StageDims for DynDims {
    fn nx(&self) -> usize {
        self.nx
    }
    fn nu(&self) -> usize {
        self.nu
    }
    fn na(&self) -> usize {
        self.na
    }
}
