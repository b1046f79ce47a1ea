//! Issue 11 item 5: on random Schur-stable linear models (and the marginally stable discrete
//! double integrator) with horizons 1 to 30 and random weights, bounds, targets and starting
//! states, the Newton NMPC never panics, always returns a finite input, and reports one of the
//! statuses the Newton iteration documents (never a QP-only one). A NaN in the state gives the
//! documented `NonFinite` with the previous, finite sequence applied. Seeded: the same 64
//! cases on every run.

use nalgebra::{SMatrix, SVector};
use pamkit_nmpc::{DiscreteModel, LineSearch, Nmpc, NmpcSettings, Regularisation, Status, Target};
use proptest::prelude::*;

mod common;
use common::seeded_runner;

/// `x_{k+1} = A x_k + B u_k`.
#[derive(Clone, Debug)]
struct Linear {
    a: SMatrix<f64, 2, 2>,
    b: SMatrix<f64, 2, 2>,
}

impl DiscreteModel<2, 2> for Linear {
    fn next(&self, x: &SVector<f64, 2>, u: &SVector<f64, 2>) -> SVector<f64, 2> {
        self.a * x + self.b * u
    }
    fn next_with_jacobians(
        &self,
        x: &SVector<f64, 2>,
        u: &SVector<f64, 2>,
    ) -> (SVector<f64, 2>, SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>) {
        (self.next(x, u), self.a, self.b)
    }
}

/// The statuses the Newton iteration (`Nmpc::solve`) documents.
fn newton_status(s: Status) -> bool {
    matches!(
        s,
        Status::Converged
            | Status::IterationLimit
            | Status::TimeLimit
            | Status::LineSearchFailed
            | Status::FactorizationFailed
            | Status::NonFinite
    )
}

/// A random 2x2 matrix scaled to spectral radius `radius` (< 1: Schur stable), or the
/// discrete double integrator `[[1, h], [0, 1]]` (radius 1, the marginal case).
fn model() -> impl Strategy<Value = Linear> {
    let entries = prop::array::uniform4(-2.0..2.0f64);
    let b = prop::array::uniform4(-1.0..1.0f64);
    (entries, 0.05..0.99f64, b, any::<bool>(), 1e-3..0.1f64).prop_map(
        |(e, radius, b, integrator, h)| {
            let a = if integrator {
                SMatrix::<f64, 2, 2>::new(1.0, h, 0.0, 1.0)
            } else {
                let a = SMatrix::<f64, 2, 2>::new(e[0], e[1], e[2], e[3]);
                let rho = a
                    .complex_eigenvalues()
                    .iter()
                    .map(|l| l.norm())
                    .fold(0.0, f64::max);
                if rho > 1e-9 {
                    a * (radius / rho)
                } else {
                    a
                }
            };
            Linear {
                a,
                b: SMatrix::<f64, 2, 2>::new(b[0], b[1], b[2], b[3]),
            }
        },
    )
}

/// Settings: horizon 1 to 30, 1 to 3 iterations, random weights, bounds, penalty and
/// regularisation, line search on or off.
fn settings() -> impl Strategy<Value = NmpcSettings<2, 2>> {
    (
        1usize..=30,
        1u32..=3,
        prop::array::uniform2(0.0..100.0f64),
        prop::array::uniform2(0.1..50.0f64),
        0.0..10.0f64,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(
            |(horizon, iterations, w, bound, penalty, adaptive, search)| {
                let mut s = NmpcSettings::new(w, [-bound[0], -bound[1]], bound);
                s.horizon = horizon;
                s.iterations = iterations;
                s.penalty_weight = penalty;
                if adaptive {
                    s.regularisation = Regularisation::Adaptive {
                        initial: 1e-6,
                        min: 1e-12,
                        max: 1e3,
                        decrease: 0.3,
                        increase: 10.0,
                    };
                }
                s.line_search = LineSearch {
                    enabled: search,
                    ..LineSearch::default()
                };
                s
            },
        )
}

#[test]
fn random_stable_models_and_horizons_never_give_a_non_finite_input() {
    let states = prop::collection::vec(prop::array::uniform4(-10.0..10.0f64), 1..8);
    seeded_runner(64, 11)
        .run(&(model(), settings(), states), |(model, s, samples)| {
            let mut nmpc = Nmpc::new(model.clone(), s, SVector::zeros()).unwrap();
            let mut x = SVector::from([samples[0][0], samples[0][1]]);
            for sample in &samples {
                let target = Target {
                    end_state: SVector::from([sample[2], sample[3]]),
                    intermediate_states: &[],
                    outputs: &[],
                    tail_input: SVector::zeros(),
                };
                let (u, info) = nmpc.solve(&x, &target).unwrap();
                prop_assert!(newton_status(info.status), "{:?}", info.status);
                prop_assert!(info.status != Status::NonFinite, "finite data: {info:?}");
                prop_assert!(u.iter().all(|v| v.is_finite()), "{u:?} {info:?}");
                x = model.next(&x, &u);
                prop_assert!(x.iter().all(|v| v.is_finite()));
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn a_nan_state_gives_non_finite_and_applies_the_previous_finite_sequence() {
    seeded_runner(64, 11)
        .run(&(model(), settings(), 0usize..2), |(model, s, which)| {
            let mut nmpc = Nmpc::new(model, s, SVector::from([0.25, -0.5])).unwrap();
            let target = Target {
                end_state: SVector::from([1.0, 0.0]),
                intermediate_states: &[],
                outputs: &[],
                tail_input: SVector::zeros(),
            };
            let mut x = SVector::from([0.5, 0.0]);
            x[which] = f64::NAN;
            let (u, info) = nmpc.solve(&x, &target).unwrap();
            prop_assert_eq!(info.status, Status::NonFinite);
            prop_assert_eq!(u, SVector::from([0.25, -0.5]));
            prop_assert!(info.status.is_fallback());
            Ok(())
        })
        .unwrap();
}
