//! The accessors [`crate::Nmpc`] and [`crate::QpNmpc`] share: both keep a model, a
//! workspace and an [`crate::sequence::InputSequence`] under the same field names, so these
//! are written once.

/// Inherent accessors of an NMPC type with fields `model`, `settings` and `inputs` and an
/// associated `fn project(&NmpcSettings, u) -> u` (its projection of inputs: none, or into the
/// hard bounds).
macro_rules! shared_accessors {
    () => {
        /// Replaces the sequence by an inverse-model guess (seed 001 modification 2), projected
        /// as the type's inputs are (clamped into the bounds by the QP form); a guess with a
        /// non-finite entry is refused (the sequence is kept) and `false` returned.
        pub fn warm_start(
            &mut self,
            guess: &dyn InitialGuess<M>,
            t_s: f64,
            sample_time_s: f64,
        ) -> bool {
            let settings = &self.settings;
            self.inputs
                .warm_start(guess, t_s, sample_time_s, |u| Self::project(settings, u))
        }

        /// The model.
        pub fn model(&self) -> &D {
            &self.model
        }

        /// The model, mutable (for example to update a disturbance estimate it carries).
        pub fn model_mut(&mut self) -> &mut D {
            &mut self.model
        }

        /// The current (already shifted) input sequence: the warm start of the next solve.
        pub fn sequence(&self) -> &[SVector<f64, M>] {
            &self.inputs.current
        }

        /// Samples that fell back to the previous sequence so far.
        pub fn fallbacks(&self) -> u64 {
            self.inputs.fallbacks()
        }
    };
}

pub(crate) use shared_accessors;
