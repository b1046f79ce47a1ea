//! The NMPC's chain-rule Jacobian `d e / d u` of the prediction (seed 001 eq. 34-37) on every
//! rig model, Euler- and Heun-discretised, against two independent references: a dual-number
//! rollout through the rig's generic right-hand side (num-dual, relative 1e-8) and central
//! finite differences of `f64` rollouts (relative 1e-5).

use nalgebra::SVector;
use num_dual::Dual64;
use pamkit::control::linear_axis_nmpc::LinearAxisMechanics;
use pamkit::control::plant_dynamics::PlantDynamics;
use pamkit::plant::carbonell::{CarbonellParams, CarbonellPma};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::ikerlan_arm::IkerlanArmParams;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::ContinuousModel;
use pamkit_nmpc::{DiscreteModel, Euler, Heun, InitialGuess, Nmpc, NmpcSettings, Target};

/// One discretisation step on any scalar type, written independently of the solver's
/// `DiscreteModel` implementations.
fn step<const N: usize, const M: usize, R: ContinuousModel<N, M>, T: pamkit_poly::Scalar>(
    model: &R,
    heun: bool,
    h: f64,
    x: [T; N],
    u: &[T; M],
    d: f64,
) -> [T; N] {
    let dd = T::from(d);
    let f0 = model.rhs(&x, u, dd);
    let x1: [T; N] = std::array::from_fn(|i| x[i] + f0[i] * h);
    if !heun {
        return x1;
    }
    let f1 = model.rhs(&x1, u, dd);
    std::array::from_fn(|i| x[i] + (f0[i] + f1[i]) * (0.5 * h))
}

/// A varying input sequence around `u0` (so that every Jacobian block differs).
struct Wiggle<const M: usize>(SVector<f64, M>, f64);

impl<const M: usize> InitialGuess<M> for Wiggle<M> {
    fn fill(&self, _t: f64, _dt: f64, out: &mut [SVector<f64, M>]) {
        for (k, u) in out.iter_mut().enumerate() {
            *u = self.0.map(|v| v + self.1 * ((k as f64) * 0.9 + v).sin());
        }
    }
}

fn check<const N: usize, const M: usize, R: ContinuousModel<N, M> + Clone>(
    name: &str,
    model: R,
    x0: SVector<f64, N>,
    u0: SVector<f64, M>,
    wiggle: f64,
    h: f64,
) {
    let horizon = 10;
    let d = 0.5;
    for heun in [false, true] {
        let dynamics = PlantDynamics {
            model: model.clone(),
            disturbance: d,
        };
        let weights: [f64; N] = std::array::from_fn(|i| 1.0 + i as f64);
        let mut settings = NmpcSettings::new(weights, [-1e9; M], [1e9; M]);
        settings.horizon = horizon;
        let lin = if heun {
            let mut n = Nmpc::new(
                Heun {
                    dynamics,
                    step_s: h,
                },
                settings,
                u0,
            )
            .unwrap();
            n.warm_start(&Wiggle(u0, wiggle), 0.0, h);
            n.linearisation(&x0, &target(&x0)).unwrap()
        } else {
            let mut n = Nmpc::new(
                Euler {
                    dynamics,
                    step_s: h,
                },
                settings,
                u0,
            )
            .unwrap();
            n.warm_start(&Wiggle(u0, wiggle), 0.0, h);
            n.linearisation(&x0, &target(&x0)).unwrap()
        };
        let mut seq = vec![u0; horizon];
        Wiggle(u0, wiggle).fill(0.0, h, &mut seq);
        let rollout_f64 = |seq: &[SVector<f64, M>]| {
            let mut x: [f64; N] = x0.into();
            for u in seq {
                x = step(&model, heun, h, x, &(*u).into(), d);
            }
            x
        };
        for k in 0..horizon {
            for j in 0..M {
                // num-dual: seed input component (k, j).
                let mut x: [Dual64; N] = std::array::from_fn(|i| Dual64::from(x0[i]));
                for (i, u) in seq.iter().enumerate() {
                    let mut ud: [Dual64; M] = std::array::from_fn(|c| Dual64::from(u[c]));
                    if i == k {
                        ud[j] = ud[j].derivative();
                    }
                    x = step(&model, heun, h, x, &ud, d);
                }
                // Central finite differences.
                let hfd = 1e-6 * u0[j].abs().max(1.0);
                let (mut up, mut um) = (seq.clone(), seq.clone());
                up[k][j] += hfd;
                um[k][j] -= hfd;
                let (xp, xm) = (rollout_f64(&up), rollout_f64(&um));
                let col = k * M + j;
                for r in 0..N {
                    // The floor is per row: rows in metres and in pascals differ by orders of
                    // magnitude, and one floor over all rows would excuse any error in the
                    // small ones.
                    let row_scale = lin.jacobian[r * lin.cols..(r + 1) * lin.cols]
                        .iter()
                        .fold(0.0f64, |m, v| m.max(v.abs()));
                    let ours = lin.jacobian[r * lin.cols + col];
                    let dual = weights[r] * x[r].eps;
                    let fd = weights[r] * (xp[r] - xm[r]) / (2.0 * hfd);
                    let floor = 1e-10 * row_scale;
                    assert!(
                        (ours - dual).abs() <= 1e-8 * dual.abs() + floor,
                        "{name} heun={heun} row {r} col {col}: {ours} vs num-dual {dual}"
                    );
                    // Central differences carry a rounding error of about
                    // eps |x| / h on top of their truncation error.
                    let rounding =
                        weights[r].abs() * 4.0 * f64::EPSILON * xp[r].abs().max(xm[r].abs()) / hfd;
                    assert!(
                        (ours - fd).abs() <= 1e-5 * fd.abs() + floor + rounding,
                        "{name} heun={heun} row {r} col {col}: {ours} vs finite differences {fd}"
                    );
                }
            }
        }
    }
}

fn target<const N: usize, const M: usize>(x0: &SVector<f64, N>) -> Target<'static, N, M> {
    Target {
        end_state: *x0,
        intermediate_states: &[],
        outputs: &[],
        tail_input: SVector::zeros(),
    }
}

#[test]
fn linear_axis_outer_loop_model() {
    let m = LinearAxisMechanics::new(&LinearAxisParams::default()).unwrap();
    check(
        "linear-axis mechanics",
        m,
        SVector::from([0.12, 0.05]),
        SVector::from([4.5e5, 3.5e5]),
        0.4e5,
        5e-3,
    );
}

#[test]
fn linear_axis_full_model() {
    let drive = LinearAxisParams::default().build().unwrap();
    check(
        "linear-axis",
        drive,
        SVector::from([0.12, 0.05, 4.2e5, 3.7e5]),
        SVector::from([5.4, 4.5]),
        0.3,
        1e-3,
    );
}

#[test]
fn high_speed_axis_model() {
    let drive = HighSpeedAxisParams::default().build().unwrap();
    check(
        "high-speed-axis",
        drive,
        SVector::from([0.05, 0.3, 4.2e5, 3.7e5]),
        SVector::from([5.6, 4.3]),
        0.3,
        1e-3,
    );
}

#[test]
fn ikerlan_arm_model() {
    let drive = IkerlanArmParams::default().build().unwrap();
    check(
        "ikerlan-arm",
        drive,
        SVector::from([0.1, 0.2, 4.2e5, 3.7e5]),
        SVector::from([5.4, 4.6]),
        0.2,
        1e-3,
    );
}

#[test]
fn carbonell_model() {
    let pma = CarbonellPma::new(CarbonellParams::default()).unwrap();
    check(
        "carbonell-pma",
        pma,
        SVector::from([0.04, 0.01]),
        SVector::from([900.0]),
        50.0,
        1e-3,
    );
}

#[test]
fn discretisations_step_as_written() {
    // The solver's Euler/Heun implementations agree with the independent `step` above.
    let m = LinearAxisMechanics::new(&LinearAxisParams::default()).unwrap();
    let dynamics = PlantDynamics {
        model: m.clone(),
        disturbance: 2.0,
    };
    let (x, u) = (SVector::from([0.1, 0.2]), SVector::from([4.1e5, 3.9e5]));
    let e = Euler {
        dynamics: dynamics.clone(),
        step_s: 5e-3,
    }
    .next(&x, &u);
    let h = Heun {
        dynamics,
        step_s: 5e-3,
    }
    .next(&x, &u);
    let e_ref = step(&m, false, 5e-3, x.into(), &u.into(), 2.0);
    let h_ref = step(&m, true, 5e-3, x.into(), &u.into(), 2.0);
    for i in 0..2 {
        assert!((e[i] - e_ref[i]).abs() <= 1e-15 * e_ref[i].abs().max(1.0));
        assert!((h[i] - h_ref[i]).abs() <= 1e-15 * h_ref[i].abs().max(1.0));
    }
}
