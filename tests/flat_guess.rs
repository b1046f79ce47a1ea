//! The inverse-model warm start of the NMPC (seed 001 modification 2, eq. 41-43,
//! `pamkit::control::flat_guess`) along the seed 001 experiment: the guessed pressures
//! produce the reference's acceleration and mean pressure, and the Euler prediction with them
//! lands on the reference within Euler's error bound.

use nalgebra::SVector;
use pamkit::cascade::setpoints::Schedule;
use pamkit::control::flat_guess::{FlatGuess, MechanicsInverse};
use pamkit::control::linear_axis_nmpc::LinearAxisMechanics;
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit::plant::ContinuousModel;
use pamkit_flatness::FlatSystem;
use pamkit_nmpc::InitialGuess;

#[test]
fn the_guess_produces_the_reference_acceleration_and_mean_pressure() {
    let params = LinearAxisParams::default();
    let schedule = Schedule::seed001_experiment();
    let guess: FlatGuess<_, 2, 2> = FlatGuess {
        system: MechanicsInverse::new(&params).unwrap(),
        reference: schedule.move_list(),
    };
    let mechanics = LinearAxisMechanics::new(&params).unwrap();
    let mut seq = [SVector::<f64, 2>::zeros(); 15];
    let t0 = 2.4;
    guess.fill(t0, 5e-3, &mut seq);
    for (j, u) in seq.iter().enumerate() {
        let r = schedule.at(t0 + j as f64 * 5e-3);
        let rate = mechanics.derivative(&SVector::from([r.x_m, r.v_mps]), u, 0.0);
        assert!(
            (rate[1] - r.a_mps2).abs() < 1e-9,
            "step {j}: {} vs {}",
            rate[1],
            r.a_mps2
        );
        let y = guess.system.outputs(&[r.x_m, r.v_mps], &[u[0], u[1]]);
        assert!((y[0] - r.x_m).abs() < 1e-15 && (y[1] - r.p_mean_pa).abs() < 1e-6);
    }
}

#[test]
fn the_guessed_sequence_lands_on_the_reference_within_the_euler_error() {
    // Euler prediction (eq. 45) from the reference state with the guess ends within
    // Euler's global error bound t_s T max|a| of the reference at the end of the horizon
    // T = M t_s (the continuous-time inverse is exact only as t_s -> 0).
    let params = LinearAxisParams::default();
    let schedule = Schedule::seed001_experiment();
    let mechanics = LinearAxisMechanics::new(&params).unwrap();
    let guess: FlatGuess<_, 2, 2> = FlatGuess {
        system: MechanicsInverse::new(&params).unwrap(),
        reference: schedule.move_list(),
    };
    let (ts, m) = (5e-3, 15);
    let a_max = (0..16_000)
        .map(|k| schedule.at(k as f64 * ts).a_mps2.abs())
        .fold(0.0, f64::max);
    let euler_bound = ts * m as f64 * ts * a_max;
    for t0 in [2.3, 2.8, 7.5, 22.1] {
        let mut seq = vec![SVector::<f64, 2>::zeros(); m];
        guess.fill(t0, ts, &mut seq);
        let r = schedule.at(t0);
        let mut x = SVector::from([r.x_m, r.v_mps]);
        for u in &seq {
            x += mechanics.derivative(&x, u, 0.0) * ts;
        }
        let error = (x[0] - schedule.at(t0 + m as f64 * ts).x_m).abs();
        assert!(
            error < euler_bound,
            "t0 = {t0}: {error} m >= {euler_bound} m"
        );
    }
}
