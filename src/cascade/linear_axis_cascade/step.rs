//! The cascade's [`Controller`] implementation: one inner sample (measurement checks, pressure
//! estimate, velocity filter, observer, the outer solve every `ratio` samples, eq. 16's inner
//! loops) and its reset.

use super::{LinearAxisCascade, Outer, OuterRecord, CASCADE_SIGNALS};
use crate::control::controller::{Controller, StepStatus};
use crate::control::disturbance_observer::pressure_compensation;
use nalgebra::SVector;
use pamkit_flatness::Jet;
use pamkit_nmpc::Status;

/// The `outer_status` logged in inner samples without an outer solve.
pub const NO_SOLVE: f64 = -1.0;

/// A numeric code of a status for the log (its position in the documented list).
fn status_code(status: Status) -> f64 {
    Status::ALL
        .iter()
        .position(|s| *s == status)
        .map_or(f64::NAN, |i| i as f64)
}

impl Controller for LinearAxisCascade {
    fn name(&self) -> &str {
        self.name
    }

    fn reset(&mut self, _t_s: f64, measurement: &[f64]) {
        self.samples = 0;
        let capacity = self.record.solve_us.capacity();
        self.record = OuterRecord {
            solve_us: Vec::with_capacity(capacity),
            ..OuterRecord::default()
        };
        self.reference.sample_si(0.0, &mut self.preview);
        let (x0, p0) = (self.preview[0][0], self.preview[1][0]);
        let dynamics = &self.nmpc.model().dynamics.model;
        let u0 = dynamics.inverse_pressures(x0, 0.0, 0.0, p0, 0.0, self.bounds);
        self.nmpc.reset(u0);
        if let Outer::Qp(q) = &mut self.outer {
            q.reset(u0);
        }
        self.p_nmpc = [u0[0], u0[1]];
        self.p_ff_at_outer = [p0; 2];
        self.last_ff = ([p0; 2], [0.0; 2]);
        let v0 = measurement.get(1).copied().unwrap_or(0.0);
        if let (Some(e), [_, _, p_l, p_r, ..]) = (&mut self.pressures, measurement) {
            e.reset([*p_l, *p_r]);
        }
        self.observer.reset(0.0, v0);
        self.velocity.reset(v0);
    }

    fn step(&mut self, t_s: f64, reference: &[Jet], m: &[f64], u: &mut [f64]) -> StepStatus {
        let neutral = self.inverse.drive().valve.params().neutral_v;
        if m.len() < 4 || !m[..4].iter().all(|v| v.is_finite()) {
            // The sample still counts, so the outer loop stays on its 5 ms grid; the log shows
            // no solve for it.
            self.samples += 1;
            self.record.bad_measurements += 1;
            self.signals[8] = 0.0;
            self.signals[9] = NO_SOLVE;
            u[..2].fill(neutral);
            return StepStatus::Failed;
        }
        let (x, v_measured) = (m[0], m[1]);
        let p = match &mut self.pressures {
            Some(e) => e.correct([m[2], m[3]]),
            None => [m[2], m[3]],
        };
        // The observer works on the measured velocity (the seed's reduced-order design) or,
        // noise-robust, on the filtered one, corrected first.
        let v_filtered = self.velocity.correct(v_measured);
        let v_observer = if self.settings.observer_on_filtered_velocity {
            v_filtered
        } else {
            v_measured
        };
        let estimate = if self.settings.observer {
            self.observer
                .update(x, v_observer, p[0], p[1])
                .unwrap_or(0.0)
        } else {
            0.0
        };
        let mechanics = self.observer.mechanics();
        self.velocity.predict(mechanics, x, p, estimate);
        let v = v_filtered;
        let (p_ff, p_ff_rate) = self.feedforward(reference);
        let mut status = StepStatus::Ok;
        if self.samples.is_multiple_of(self.ratio) {
            let (outcome, replaced) = self.outer_step(t_s, &SVector::from([x, v]), reference[1][0]);
            if outcome.is_fallback() {
                status = StepStatus::Failed;
            }
            self.signals[9] = status_code(outcome);
            if replaced {
                // Anchored at the sample's start: the desired pressure leads the NMPC's held
                // input by half the interval's feedforward change, which makes up for the
                // inner loops' lag (anchored at the middle instead, seed001-mismatch's moving
                // error rose from 0.338 to 0.360 mm and seed001's from 0.218 to 0.240 mm).
                self.p_ff_at_outer = p_ff;
            }
        } else {
            // No solve in this inner sample: no time, no status.
            self.signals[8] = 0.0;
            self.signals[9] = NO_SOLVE;
        }
        self.samples += 1;
        let (mut p_d, rate) = if self.settings.feedforward {
            (
                [0, 1].map(|i| self.p_nmpc[i] + p_ff[i] - self.p_ff_at_outer[i]),
                p_ff_rate,
            )
        } else {
            (self.p_nmpc, [0.0; 2])
        };
        let dp = pressure_compensation(self.observer.mechanics(), estimate, x, p_d);
        p_d[0] = (p_d[0] + dp).clamp(self.bounds.0, self.bounds.1);
        p_d[1] = (p_d[1] - dp).clamp(self.bounds.0, self.bounds.1);
        let c = self
            .inner
            .command(x, v, p, p_d, rate, self.settings.feedforward);
        u[..2].copy_from_slice(&c.valve_v);
        if let Some(e) = &mut self.pressures {
            e.predict(x, v, c.valve_v);
        }
        let s = &mut self.signals;
        s[0] = p_d[0] * 1e-5;
        s[1] = p_d[1] * 1e-5;
        s[2] = self.p_nmpc[0] * 1e-5;
        s[3] = self.p_nmpc[1] * 1e-5;
        s[4] = estimate;
        s[5] = dp * 1e-5;
        s[6] = c.feedforward_w[0];
        s[7] = c.feedforward_w[1];
        s[10] = v;
        s[11] = c.feedback_w[0];
        s[12] = c.feedback_w[1];
        s[13] = p[0] * 1e-5;
        s[14] = p[1] * 1e-5;
        status
    }

    fn signal_names(&self) -> &[&'static str] {
        &CASCADE_SIGNALS
    }

    fn signals(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.signals);
    }

    fn force_outer_failure(&mut self, on: bool) {
        self.forced_failure = on;
    }

    fn force_outer_overrun(&mut self, on: bool) {
        self.forced_overrun = on;
    }

    fn outer_solves(&self) -> Option<(&[f64], f64, u64)> {
        Some((
            &self.record.solve_us,
            self.settings.outer_sample_time_s * 1e6,
            self.record.failures,
        ))
    }
}
