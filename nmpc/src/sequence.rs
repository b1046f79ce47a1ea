//! The input sequence an NMPC keeps from sample to sample, shared by [`crate::Nmpc`] and
//! [`crate::QpNmpc`]: its upkeep is the same for both, only the projection differs (none for
//! the penalty form of seed 001 eq. 38-39, the input bounds for the QP form).
//!
//! ```text
//!   reset:       u_{k+i} = P(u)                     for every i
//!   warm start:  u_{k+i} = P(g(t_k + i T))           inverse-model guess (modification 2,
//!                                                    eq. 41-43), refused if not finite
//!   trial:       v_{k+i} = P(u_{k+i} + eta s du_i)   the line search's candidate (eq. 30)
//!   after solve: apply u_k (eq. 33), shift u_{k+1..} forward and append P(u_tail)
//!                (eq. 31-32; the previous last input if the tail is not finite)
//! ```
//!
//! Fallback: a solve whose [`Status::is_fallback`] keeps the previous sequence (it changes
//! only by accepted steps) and is counted; with a reset threshold (the QP form's
//! `failures_before_reset`), that many fallbacks in a row reset the sequence to the tail
//! input. After a failure that follows an accepted step the improved iterate is applied and
//! the status is [`Status::IterationLimit`] ([`after_failure`]).

use crate::guess::InitialGuess;
use crate::status::Status;
use crate::target::Target;
use nalgebra::SVector;

fn finite<const M: usize>(u: &SVector<f64, M>) -> bool {
    u.iter().all(|v| v.is_finite())
}

/// The status of a failed iteration: `failed` if no step was accepted in this solve,
/// otherwise [`Status::IterationLimit`] (the improved iterate is applied).
pub(crate) fn after_failure(improved: bool, failed: Status) -> Status {
    if improved {
        Status::IterationLimit
    } else {
        failed
    }
}

/// What [`InputSequence::finish`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Finished<const M: usize> {
    /// The input to apply now (the first of the sequence before the shift).
    pub(crate) applied: SVector<f64, M>,
    /// Whether repeated fallbacks reset the sequence (the caller forgets its warm starts).
    pub(crate) reset: bool,
}

/// The current input sequence, the line search's trial sequence and the fallback counters.
#[derive(Clone, Debug)]
pub(crate) struct InputSequence<const M: usize> {
    /// The current sequence: the best iterate during a solve, the shifted warm start between
    /// solves.
    pub(crate) current: Vec<SVector<f64, M>>,
    /// Scratch of the line search (and of refused warm starts).
    pub(crate) trial: Vec<SVector<f64, M>>,
    fallbacks: u64,
    consecutive_fallbacks: u32,
    resets: u64,
}

impl<const M: usize> InputSequence<M> {
    /// `horizon` copies of `u0` (validated finite by the caller).
    pub(crate) fn new(u0: SVector<f64, M>, horizon: usize) -> InputSequence<M> {
        InputSequence {
            current: vec![u0; horizon],
            trial: vec![u0; horizon],
            fallbacks: 0,
            consecutive_fallbacks: 0,
            resets: 0,
        }
    }

    /// Solves that fell back to the previous sequence so far.
    pub(crate) fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// Resets after repeated fallbacks so far.
    pub(crate) fn resets(&self) -> u64 {
        self.resets
    }

    /// Whether a solve can start: the state, the target and the current sequence are finite.
    pub(crate) fn can_start<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        target: &Target<'_, N, M>,
    ) -> bool {
        finite(x) && target.is_finite() && self.current.iter().all(finite)
    }

    /// Sets every element to `project(u)`; refused (`false`, sequence kept) if `u` is not
    /// finite.
    pub(crate) fn reset(
        &mut self,
        u: SVector<f64, M>,
        project: impl Fn(SVector<f64, M>) -> SVector<f64, M>,
    ) -> bool {
        if !finite(&u) {
            return false;
        }
        let u = project(u);
        self.current.iter_mut().for_each(|s| *s = u);
        true
    }

    /// Replaces the sequence by `project` of the guess for the samples from `t_s` (entries the
    /// guess leaves alone keep their current value); a guess with a non-finite entry is
    /// refused (`false`, sequence kept).
    pub(crate) fn warm_start(
        &mut self,
        guess: &dyn InitialGuess<M>,
        t_s: f64,
        sample_time_s: f64,
        project: impl Fn(SVector<f64, M>) -> SVector<f64, M>,
    ) -> bool {
        self.trial.copy_from_slice(&self.current);
        guess.fill(t_s, sample_time_s, &mut self.trial);
        if !self.trial.iter().all(finite) {
            return false;
        }
        for (s, u) in self.current.iter_mut().zip(&self.trial) {
            *s = project(*u);
        }
        true
    }

    /// Replaces the sequence by `project` of `sequence`; refused (`false`, sequence kept) if
    /// its length differs or an entry is not finite.
    pub(crate) fn replace(
        &mut self,
        sequence: &[SVector<f64, M>],
        project: impl Fn(SVector<f64, M>) -> SVector<f64, M>,
    ) -> bool {
        if sequence.len() != self.current.len() || !sequence.iter().all(finite) {
            return false;
        }
        for (s, u) in self.current.iter_mut().zip(sequence) {
            *s = project(*u);
        }
        true
    }

    /// The line search's candidate `trial_i = project(current_i + eta scale du_i)` of the
    /// flat scaled step `du` (input-major, `horizon * M` entries).
    pub(crate) fn set_trial(
        &mut self,
        eta: f64,
        scale: &[f64; M],
        du: &[f64],
        project: impl Fn(SVector<f64, M>) -> SVector<f64, M>,
    ) {
        for (i, (t, u)) in self.trial.iter_mut().zip(&self.current).enumerate() {
            for j in 0..M {
                t[j] = u[j] + eta * scale[j] * du[i * M + j];
            }
            *t = project(*t);
        }
    }

    /// Makes the trial sequence the current one (an accepted step).
    pub(crate) fn accept_trial(&mut self) {
        std::mem::swap(&mut self.current, &mut self.trial);
    }

    /// Ends a sample solved with `status`: counts a fallback and, after `reset_after`
    /// fallbacks in a row (`None`: never), resets the sequence to `tail`; then takes the
    /// input to apply and shifts the sequence with `project(tail)` at its end.
    pub(crate) fn finish(
        &mut self,
        status: Status,
        tail: SVector<f64, M>,
        reset_after: Option<u32>,
        project: impl Fn(SVector<f64, M>) -> SVector<f64, M>,
    ) -> Finished<M> {
        let mut reset = false;
        if status.is_fallback() {
            self.fallbacks += 1;
            self.consecutive_fallbacks = self.consecutive_fallbacks.saturating_add(1);
            if reset_after.is_some_and(|n| self.consecutive_fallbacks >= n)
                && self.reset(tail, &project)
            {
                self.resets += 1;
                self.consecutive_fallbacks = 0;
                reset = true;
            }
        } else {
            self.consecutive_fallbacks = 0;
        }
        let applied = self.current[0];
        shift_sequence(&mut self.current, project(tail));
        Finished { applied, reset }
    }
}

/// Shifts the sequence by one step with `tail` at its end (the previous last input repeated
/// if the tail is not finite) (seed 001 eq. 31-33).
pub(crate) fn shift_sequence<const M: usize>(
    sequence: &mut [SVector<f64, M>],
    tail: SVector<f64, M>,
) {
    let previous_last = sequence[sequence.len() - 1];
    sequence.rotate_left(1);
    if let Some(last) = sequence.last_mut() {
        *last = if finite(&tail) { tail } else { previous_last };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guess::ConstantInput;

    type U = SVector<f64, 2>;

    fn u(a: f64, b: f64) -> U {
        U::new(a, b)
    }

    /// Clamps into [0, 1] per component (the QP form's projection).
    fn unit_box(v: U) -> U {
        v.map(|x| x.clamp(0.0, 1.0))
    }

    fn ramp() -> InputSequence<2> {
        let mut s = InputSequence::new(u(0.0, 0.0), 3);
        for (i, v) in s.current.iter_mut().enumerate() {
            *v = u(0.25 * (i + 1) as f64, 0.2);
        }
        s
    }

    #[test]
    fn finish_applies_the_first_input_and_shifts_in_the_projected_tail() {
        let mut s = ramp();
        let done = s.finish(Status::Converged, u(2.0, -1.0), None, unit_box);
        assert_eq!(done.applied, u(0.25, 0.2));
        assert!(!done.reset);
        assert_eq!(s.current, vec![u(0.5, 0.2), u(0.75, 0.2), u(1.0, 0.0)]);
        // A non-finite tail repeats the previous last input.
        s.finish(Status::Converged, u(f64::NAN, 0.0), None, |v| v);
        assert_eq!(s.current, vec![u(0.75, 0.2), u(1.0, 0.0), u(1.0, 0.0)]);
        assert_eq!(s.fallbacks(), 0);
    }

    #[test]
    fn fallbacks_are_counted_and_reset_after_the_threshold_in_a_row() {
        let mut s = ramp();
        let tail = u(0.5, 0.5);
        assert!(!s.finish(Status::NonFinite, tail, Some(2), unit_box).reset);
        // A success in between restarts the count.
        assert!(
            !s.finish(Status::IterationLimit, tail, Some(2), unit_box)
                .reset
        );
        assert!(
            !s.finish(Status::LineSearchFailed, tail, Some(2), unit_box)
                .reset
        );
        let done = s.finish(Status::Infeasible, u(3.0, 0.5), Some(2), unit_box);
        assert!(done.reset);
        // The reset sequence is the projected tail; its first element is applied.
        assert_eq!(done.applied, u(1.0, 0.5));
        assert!(s.current.iter().all(|v| *v == u(1.0, 0.5)));
        assert_eq!((s.fallbacks(), s.resets()), (3, 1));
        // Without a threshold fallbacks never reset.
        let mut never = ramp();
        for _ in 0..100 {
            assert!(!never.finish(Status::NonFinite, tail, None, |v| v).reset);
        }
        assert_eq!((never.fallbacks(), never.resets()), (100, 0));
    }

    #[test]
    fn non_finite_resets_warm_starts_and_replacements_are_refused() {
        let mut s = ramp();
        let before = s.current.clone();
        assert!(!s.reset(u(f64::INFINITY, 0.0), |v| v));
        assert!(!s.warm_start(&ConstantInput(u(0.0, f64::NAN)), 0.0, 0.01, |v| v));
        assert!(!s.replace(&[u(0.0, 0.0); 2], |v| v));
        assert!(!s.replace(&[u(0.0, 0.0), u(f64::NAN, 0.0), u(0.0, 0.0)], |v| v));
        assert_eq!(s.current, before);
        assert!(s.warm_start(&ConstantInput(u(-1.0, 0.7)), 0.0, 0.01, unit_box));
        assert!(s.current.iter().all(|v| *v == u(0.0, 0.7)));
        assert!(s.reset(u(0.25, 4.0), unit_box));
        assert!(s.current.iter().all(|v| *v == u(0.25, 1.0)));
        assert!(s.replace(&before, |v| v));
        assert_eq!(s.current, before);
    }

    #[test]
    fn the_trial_is_the_projected_scaled_step_and_accepting_swaps_it_in() {
        let mut s = ramp();
        let du = [1.0, -1.0, 2.0, 0.0, 10.0, 1.0];
        s.set_trial(0.5, &[0.1, 1.0], &du, unit_box);
        // current_i + 0.5 * (0.1, 1) * du_i, then clamped into [0, 1].
        let expected = [u(0.3, 0.0), u(0.6, 0.2), u(1.0, 0.7)];
        for (t, e) in s.trial.iter().zip(&expected) {
            assert!((t - e).norm() < 1e-15, "{t} vs {e}");
        }
        assert_eq!(s.current[0], u(0.25, 0.2));
        s.accept_trial();
        assert!((s.current[2] - expected[2]).norm() < 1e-15);
        let x = SVector::<f64, 1>::new(0.0);
        let target = Target {
            end_state: SVector::<f64, 1>::new(0.0),
            intermediate_states: &[],
            outputs: &[],
            tail_input: u(0.0, 0.0),
        };
        assert!(s.can_start(&x, &target));
        s.current[1][0] = f64::NAN;
        assert!(!s.can_start(&x, &target));
    }
}
