//! The rigs' flat inverse dynamics against their forward models: the inverse's state, rate and
//! input put back into the plant's right-hand side reproduce the rate, the output map returns
//! the flat outputs, and the pressure rates equal finite differences along a trajectory.

use nalgebra::SVector;
use pamkit::control::drive_inverse::{DriveInverse, SecondFlatOutput};
use pamkit::control::pma_inverse::PmaInverse;
use pamkit::plant::carbonell::{CarbonellParams, CarbonellPma};
use pamkit::plant::high_speed_axis::HighSpeedAxisParams;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::ContinuousModel;
use pamkit_flatness::{FlatSystem, Jet, Move, MoveList, MoveShape, RestToRest, JET_LEN};

/// A seeded uniform generator on [0, 1) (64-bit LCG, Knuth's constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn in_range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn jet(values: &[f64]) -> Jet {
    let mut j = [0.0; JET_LEN];
    j[..values.len()].copy_from_slice(values);
    j
}

/// `rhs(state, input) = state_rate` and `h(state) = y`, to rounding.
fn assert_round_trip(inv: &DriveInverse, y: &[Jet; 2]) -> Result<(), pamkit_flatness::Infeasible> {
    let point = inv.inverse(y)?;
    let x = SVector::from(point.state);
    let rate = inv.drive().derivative(&x, &SVector::from(point.input), 0.0);
    for k in 0..4 {
        let scale = point.state_rate[k].abs().max(if k < 2 { 1.0 } else { 1e3 });
        assert!(
            (rate[k] - point.state_rate[k]).abs() <= 1e-9 * scale,
            "rate {k}: forward {} vs inverse {} at y = {y:?}",
            rate[k],
            point.state_rate[k]
        );
    }
    let h = inv.outputs(&point.state, &point.input);
    for j in 0..2 {
        assert!(
            (h[j] - y[j][0]).abs() <= 1e-9 * y[j][0].abs().max(1.0),
            "output {j}"
        );
    }
    Ok(())
}

#[test]
fn linear_axis_inverse_reproduces_the_forward_model() {
    let inv = DriveInverse::linear_axis(&LinearAxisParams::default()).unwrap();
    let mut rng = Lcg(1);
    let mut checked = 0;
    for _ in 0..500 {
        let y = [
            jet(&[
                rng.in_range(0.03, 0.28),
                rng.in_range(-0.3, 0.3),
                rng.in_range(-2.0, 2.0),
                rng.in_range(-50.0, 50.0),
            ]),
            jet(&[rng.in_range(3.5e5, 5.0e5), rng.in_range(-2e5, 2e5)]),
        ];
        if assert_round_trip(&inv, &y).is_ok() {
            checked += 1;
        }
    }
    assert!(checked > 400, "only {checked} of 500 points were feasible");
}

#[test]
fn high_speed_axis_inverse_reproduces_the_forward_model_in_both_modes() {
    let params = HighSpeedAxisParams::default();
    let pressure_mode =
        DriveInverse::high_speed_axis(&params, SecondFlatOutput::MeanPressure).unwrap();
    for second in [SecondFlatOutput::MeanPressure, SecondFlatOutput::MeanForce] {
        let mut inv = DriveInverse::high_speed_axis(&params, second).unwrap();
        let mut rng = Lcg(2);
        let mut checked = 0;
        for _ in 0..300 {
            let second_jet = match second {
                SecondFlatOutput::MeanPressure => {
                    jet(&[rng.in_range(3.5e5, 5e5), rng.in_range(-2e5, 2e5)])
                }
                SecondFlatOutput::MeanForce => {
                    // Mean forces the rig produces at 3.5-5 bar (from the pressure mode).
                    let z = [
                        jet(&[rng.in_range(-0.3, 0.35)]),
                        jet(&[rng.in_range(3.5e5, 5e5)]),
                    ];
                    let f = pressure_mode
                        .evaluate(&z)
                        .map(|ff| ff.forces_n)
                        .unwrap_or([0.0; 2]);
                    jet(&[0.5 * (f[0] + f[1]), rng.in_range(-500.0, 500.0)])
                }
            };
            let y = [
                jet(&[
                    rng.in_range(-0.3, 0.35),
                    rng.in_range(-1.3, 1.3),
                    rng.in_range(-10.0, 10.0),
                    rng.in_range(-200.0, 200.0),
                ]),
                second_jet,
            ];
            if let Ok(point) = inv.inverse(&y) {
                assert_round_trip(&inv, &y).unwrap();
                // Move the hysteresis memory along, as a trajectory would.
                inv.commit(&point);
                checked += 1;
            }
        }
        assert!(checked > 150, "{second:?}: only {checked} of 300 feasible");
    }
}

#[test]
fn pressure_rates_equal_finite_differences_along_a_trajectory() {
    let inv = DriveInverse::linear_axis(&LinearAxisParams::default()).unwrap();
    let list = MoveList::new(
        vec![0.155, 4e5],
        vec![Move {
            t_s: 0.0,
            duration_s: 1.5,
            targets: vec![0.29, 4.5e5],
        }],
        MoveShape::Polynomial(RestToRest::new(3).unwrap()),
    )
    .unwrap();
    let at = |t: f64| {
        let mut y = [[0.0; JET_LEN]; 2];
        list.sample(t, &mut y);
        inv.evaluate(&y).unwrap()
    };
    let h = 1e-6;
    for &t in &[0.13, 0.42, 0.77, 1.21] {
        let (a, b, c) = (at(t - h), at(t), at(t + h));
        for i in 0..2 {
            let fd = (c.pressures_pa[i] - a.pressures_pa[i]) / (2.0 * h);
            let exact = b.pressure_rates_pa_per_s[i];
            assert!(
                (fd - exact).abs() <= 1e-5 * exact.abs().max(1e3),
                "t = {t}, side {i}: {fd} vs {exact}"
            );
        }
    }
}

#[test]
fn references_beyond_the_rig_are_reported_not_clipped() {
    let inv = DriveInverse::linear_axis(&LinearAxisParams::default()).unwrap();
    let beyond_stroke = [jet(&[0.4]), jet(&[4e5])];
    let e = inv.inverse(&beyond_stroke).unwrap_err();
    assert_eq!((e.quantity, e.limit), ("x_m", 0.31));
    // 30 m/s^2 on 30 kg needs 900 N more than a 4 bar mean pressure can split.
    let too_hard = [jet(&[0.155, 0.0, 30.0]), jet(&[4e5])];
    let e = inv.inverse(&too_hard).unwrap_err();
    assert!(e.quantity.starts_with("p_"), "{e}");
    // A pressure ramp of 50 bar/s is more than the valve can fill.
    let too_fast = [jet(&[0.155]), jet(&[4e5, 50e5])];
    let e = inv.inverse(&too_fast).unwrap_err();
    assert!(e.quantity.starts_with("valve_opening"), "{e}");
    assert!(e.to_string().contains("beyond its limit"));
}

#[test]
fn single_muscle_inverse_reproduces_the_forward_model() {
    let model = CarbonellPma::new(CarbonellParams::default()).unwrap();
    let inv = PmaInverse::new(model.clone());
    let mut rng = Lcg(3);
    for _ in 0..100 {
        let y = [jet(&[
            rng.in_range(0.0, 0.08),
            rng.in_range(-0.2, 0.2),
            rng.in_range(-1.0, 1.0),
        ])];
        let p = inv.inverse(&y).unwrap();
        let rate = model.derivative(&SVector::from(p.state), &SVector::from(p.input), 0.0);
        assert!((rate[1] - y[0][2]).abs() <= 1e-9 * y[0][2].abs().max(1.0));
        assert_eq!(inv.outputs(&p.state, &p.input), [y[0][0]]);
    }
}
