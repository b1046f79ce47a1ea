//! Sizes and counts over their whole range (issue 22): the NMPC and QP settings, the HJB
//! system, law and table loaders read documents whose size fields (horizon, iterations, list
//! lengths, n, m, degree, nstates, ninputs, grid points) are drawn from the fuzzer's bytes as
//! any `u64`, so a wrong bound shows as an allocation past libFuzzer's `-rss_limit_mb` (an
//! abort) or a timeout. Accepted NMPC settings build the solver; accepted small HJB systems
//! synthesise.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamkit::control::linear_axis_nmpc::{
    linear_axis_nmpc, linear_axis_qp_nmpc, outer_loop_qp_settings, outer_loop_settings,
};
use pamkit::plant::linear_axis::LinearAxisParams;
use pamkit_hjb::{synthesise, Law, ScheduledTable, SystemFile};
use pamkit_nmpc::{NmpcSettings, QpBackendKind, QpSettings};
use serde_json::{json, Value};

/// The fuzzer's bytes as a stream of sizes: each is small, near a power of two, or any `u64`.
struct Sizes<'a>(&'a [u8]);

impl Sizes<'_> {
    fn next(&mut self) -> u64 {
        let Some((&tag, rest)) = self.0.split_first() else {
            return 1;
        };
        self.0 = rest;
        let mut raw = [0u8; 8];
        let n = self.0.len().min(8);
        raw[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        let v = u64::from_le_bytes(raw);
        match tag % 4 {
            0 => v % 8,
            1 => (1u64 << (v % 64)).wrapping_add(v % 3).wrapping_sub(1),
            2 => v % 5000,
            _ => v,
        }
    }

    /// A list of `len` copies of `item`, `len` bounded so the JSON text stays small (the
    /// loaders' list bounds are exercised by the counts the lists multiply with).
    fn list(&mut self, item: Value) -> Value {
        Value::Array(vec![item; (self.next() % 300) as usize])
    }
}

fn nmpc(s: &mut Sizes) {
    let params = LinearAxisParams::default();
    let mut v = serde_json::to_value(outer_loop_settings(&params, 15)).unwrap();
    v["horizon"] = json!(s.next());
    v["iterations"] = json!(s.next() % (1 << 32));
    v["line_search"]["max_backtracks"] = json!(s.next() % (1 << 32));
    let (point, step) = (json!(s.next()), json!(s.next()));
    v["intermediate_points"] = s.list(point);
    v["output_steps"] = s.list(step);
    v["input_outputs"] = s.list(json!({"coefficients": [0.5, 0.5], "weight": 1.0}));
    let Ok(settings) = serde_json::from_value::<NmpcSettings<2, 2>>(v) else {
        return;
    };
    let mut q = serde_json::to_value(outer_loop_qp_settings(QpBackendKind::Clarabel)).unwrap();
    q["box_max_iterations"] = json!(s.next() % (1 << 32));
    q["clarabel"]["max_iter"] = json!(s.next() % (1 << 32));
    let bound = json!({"state": s.next() % 3, "lower": -1.0, "upper": 1.0});
    q["state_bounds"] = s.list(bound);
    let equality = json!(s.next() % 3);
    q["terminal_equalities"] = s.list(equality);
    let qp = serde_json::from_value::<QpSettings>(q).ok();
    if settings.validate().is_err() {
        assert!(linear_axis_nmpc(&params, settings, 0.1, 4e5).is_err());
        return;
    }
    let _ = linear_axis_nmpc(&params, settings.clone(), 0.1, 4e5);
    if let Some(q) = qp.filter(|q| q.validate(2, 2).is_ok()) {
        let _ = linear_axis_qp_nmpc(&params, settings, q, 0.1, 4e5);
    }
}

fn poly(nvars: u64) -> Value {
    json!({"nvars": nvars, "terms": []})
}

fn system(s: &mut Sizes) {
    let (n, m) = (s.next(), s.next());
    // The shapes follow the declared sizes only while they are small.
    let (rows, cols) = ((n % 4) as usize, (m % 4) as usize);
    let text = json!({
        "n": n, "m": m,
        "f": vec![poly(n); rows],
        "g": vec![vec![poly(n); cols]; rows],
        "q": vec![vec![1.0; rows]; rows],
        "r": vec![vec![1.0; cols]; cols],
    })
    .to_string();
    let degree = s.next() % (1 << 32);
    let Ok(Ok(sys)) = SystemFile::from_json(&text).map(SystemFile::into_system) else {
        return;
    };
    if degree <= 6 {
        let _ = synthesise(&sys, degree as u32);
    } else if degree > pamkit_hjb::limits::DEGREE.max {
        // Past the bound only the check may answer: an error, before any work.
        assert!(synthesise(&sys, degree as u32).is_err());
    }
}

fn law(s: &mut Sizes) {
    let nvars = s.next();
    let text = json!({
        "degree": s.next() % (1 << 32),
        "feedback": s.list(poly(nvars)),
        "value": poly(nvars),
    })
    .to_string();
    let _ = Law::from_json(&text);
}

fn table(s: &mut Sizes) {
    let axis = |points: u64| json!({"name": "s", "min": 0.0, "max": 1.0, "points": points});
    let text = json!({
        "axes": [axis(s.next()), axis(s.next())],
        "nstates": s.next(), "ninputs": s.next(), "degree": s.next() % (1 << 32),
        "feedback_exponents": [[1]], "value_exponents": [[2]],
        "feedback_coefficients": s.list(json!(0.0)),
        "value_coefficients": s.list(json!(0.0)),
    })
    .to_string();
    let _ = ScheduledTable::from_json(&text);
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let mut sizes = Sizes(rest);
    match which % 4 {
        0 => nmpc(&mut sizes),
        1 => system(&mut sizes),
        2 => law(&mut sizes),
        _ => table(&mut sizes),
    }
});
