//! One NMPC sample of the linear axis's outer loop (`pamkit::control::linear_axis_nmpc`,
//! Newton-Raphson of seed 001) from an arbitrary state, target and settings (horizon,
//! iterations, weights, bounds, regularisation, line search). Settings that validate must build
//! the solver; a sample must never panic and always return an input: finite when its status is
//! not a fallback, and with NaN in the state or target the documented `Status::NonFinite`.
#![no_main]

use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use nalgebra::SVector;
use pamkit::control::linear_axis_nmpc::{linear_axis_nmpc, outer_loop_settings};
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit_nmpc::status::Status;
use pamkit_nmpc::target::Target;
use pamkit_nmpc::{NmpcSettings, Regularisation};

/// Any f64, NaN and infinities included.
fn any(u: &mut Unstructured) -> Result<f64> {
    u.arbitrary()
}

fn settings(u: &mut Unstructured, base: NmpcSettings<2, 2>) -> Result<NmpcSettings<2, 2>> {
    let mut s = base;
    s.horizon = u.int_in_range(0..=40)?;
    s.iterations = u.int_in_range(0..=5)?;
    if u.arbitrary()? {
        s.state_weights = [any(u)?, any(u)?];
        s.input_lower = [any(u)?, any(u)?];
        s.input_upper = [any(u)?, any(u)?];
        s.penalty_weight = any(u)?;
        s.input_scale = [any(u)?, any(u)?];
        s.tolerance = any(u)?;
    }
    s.regularisation = match u.int_in_range(0..=2)? {
        0 => s.regularisation,
        1 => Regularisation::Fixed {
            relative: any(u)?,
            absolute: any(u)?,
        },
        _ => Regularisation::Adaptive {
            initial: any(u)?,
            min: any(u)?,
            max: any(u)?,
            decrease: any(u)?,
            increase: any(u)?,
        },
    };
    if u.arbitrary()? {
        s.line_search.enabled = u.arbitrary()?;
        s.line_search.sufficient_decrease = any(u)?;
        s.line_search.backtrack = any(u)?;
        s.line_search.max_backtracks = u.int_in_range(0..=30)?;
    }
    if u.arbitrary()? {
        let p: usize = u.int_in_range(0..=40)?;
        s.intermediate_points = vec![p];
    }
    Ok(s)
}

fn run(data: &[u8]) -> Result<()> {
    let mut u = Unstructured::new(data);
    let params = LinearAxisParams::default();
    let s = settings(&mut u, outer_loop_settings(&params, 15))?;
    let (x0, p0) = (any(&mut u)?, any(&mut u)?);
    let nmpc = linear_axis_nmpc(&params, s.clone(), x0, p0);
    let Ok(mut nmpc) = nmpc else {
        return Ok(());
    };
    assert!(
        s.validate().is_ok(),
        "an NMPC was built from invalid settings"
    );
    let intermediate: Vec<SVector<f64, 2>> = s
        .intermediate_points
        .iter()
        .map(|_| Ok(SVector::from([any(&mut u)?, any(&mut u)?])))
        .collect::<Result<_>>()?;
    let outputs: Vec<f64> = s
        .input_outputs
        .iter()
        .map(|_| any(&mut u))
        .collect::<Result<_>>()?;
    for _ in 0..u.int_in_range(1..=4)? {
        let x = SVector::from([any(&mut u)?, any(&mut u)?]);
        let target = Target {
            end_state: SVector::from([any(&mut u)?, any(&mut u)?]),
            intermediate_states: &intermediate,
            outputs: &outputs,
            tail_input: SVector::from([any(&mut u)?, any(&mut u)?]),
        };
        let (applied, info) = nmpc
            .solve(&x, &target)
            .expect("the target matches the settings");
        let nan_in = x.iter().any(|v| v.is_nan()) || !target.is_finite();
        if nan_in {
            assert_eq!(info.status, Status::NonFinite, "{x:?} {target:?}");
        }
        if !info.status.is_fallback() {
            assert!(applied.iter().all(|v| v.is_finite()), "{info:?}");
        }
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(data);
});
