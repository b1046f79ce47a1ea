//! The exported configuration against `pamkit sim`'s own loop, and its validation: a loop over
//! the exported controller and plant reproduces `run_closed_loop` sample by sample (seed001
//! and seed001-mismatch, the first 3 s: the rest and the start of the first move), and a
//! damaged file is an error naming the field.

use pamkit::cascade::closed_loop::run_closed_loop;
use pamkit::cascade::controllers::controller_for_scenario;
use pamkit::cascade::scenario::{Scenario, ScenarioName};
use pamkit::export::{ControllerFile, ExportStatus, ExportedController, ExportedPlant};
use pamkit::plant::integrate::FixedMethod;
use pamkit::plant::simulate::{Integrator, SimOptions};
use pamkit::plant::RigParams;
use serde_json::Value;
use std::sync::OnceLock;

fn options(duration_s: f64) -> SimOptions {
    let params = RigParams::default_for(pamkit::plant::RigName::LinearAxis);
    SimOptions {
        duration_s,
        sample_time_s: 1e-3,
        integrator: Integrator::Fixed {
            method: FixedMethod::Rk4,
            substeps: params.simulator().unwrap().default_substeps(1e-3),
        },
    }
}

fn export(name: ScenarioName) -> String {
    let RigParams::LinearAxis(p) = RigParams::default_for(pamkit::plant::RigName::LinearAxis)
    else {
        unreachable!()
    };
    let scenario = Scenario::builtin(name);
    ControllerFile::export(&p, &scenario, "nmpc-hjb", &options(3.0))
        .unwrap()
        .to_json()
        .unwrap()
}

fn seed001() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| export(ScenarioName::Seed001))
}

/// The position error of every sample of the exported loop (as `closed_loop.c` runs it).
fn exported_errors(text: &str) -> Vec<f64> {
    let mut c = ExportedController::from_json(text).unwrap();
    let mut plant = ExportedPlant::from_json(text).unwrap();
    let steps = (c.duration_s() / c.sample_time_s()).round() as u64;
    c.reset(0.0, &plant.state());
    let mut errors = Vec::new();
    let mut u = [0.0; 2];
    for k in 0..=steps {
        let t = k as f64 * c.sample_time_s();
        let status = c.step(t, &plant.measure(), &mut u);
        assert_ne!(status, ExportStatus::InvalidMeasurement);
        errors.push(c.reference(t)[0] - plant.state()[0]);
        if k < steps {
            plant.step(&u).unwrap();
        }
    }
    errors
}

fn sim_errors(name: ScenarioName) -> Vec<f64> {
    let params = RigParams::default_for(pamkit::plant::RigName::LinearAxis);
    let scenario = Scenario::builtin(name);
    let options = options(3.0);
    let mut c = controller_for_scenario("nmpc-hjb", &params, &scenario, &options, None).unwrap();
    let run = run_closed_loop(&params, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
    run.log.column("e_x_m").unwrap()
}

#[test]
fn the_exported_loop_is_pamkit_sims_loop_sample_by_sample() {
    assert_eq!(
        exported_errors(seed001()),
        sim_errors(ScenarioName::Seed001)
    );
}

#[test]
fn the_exported_mismatch_loop_is_pamkit_sims_loop_sample_by_sample() {
    let text = export(ScenarioName::Seed001Mismatch);
    assert!(text.contains("\"plant\": \"seed001-mismatch\""));
    assert_eq!(
        exported_errors(&text),
        sim_errors(ScenarioName::Seed001Mismatch)
    );
}

/// A damage to the exported JSON.
type Edit = Box<dyn FnOnce(&mut Value)>;

/// The error of loading the seed001 export after `edit`.
fn error_after(edit: impl FnOnce(&mut Value)) -> String {
    let mut v: Value = serde_json::from_str(seed001()).unwrap();
    edit(&mut v);
    let text = serde_json::to_string(&v).unwrap();
    match ExportedController::from_json(&text) {
        Ok(_) => panic!("the damaged file loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_damaged_file_is_an_error_naming_the_field() {
    let cases: Vec<(&str, Edit)> = vec![
        ("`version`", Box::new(|v| v["version"] = 7.into())),
        ("`format`", Box::new(|v| v["format"] = "x".into())),
        ("unknown field `extra`", Box::new(|v| v["extra"] = 1.into())),
        (
            "missing field `tables`",
            Box::new(|v| {
                v.as_object_mut().unwrap().remove("tables");
            }),
        ),
        ("`controller`", Box::new(|v| v["controller"] = "pid".into())),
        (
            "`integrator.sample_time_s`",
            Box::new(|v| v["sample_time_s"] = 0.0.into()),
        ),
        (
            "`tables[1]`: invalid `feedback_coefficients`",
            Box::new(|v| {
                v["tables"][1]["feedback_coefficients"]
                    .as_array_mut()
                    .unwrap()
                    .pop();
            }),
        ),
        (
            "`tables[0].metadata.settings`",
            Box::new(|v| {
                let right = v["tables"][1].clone();
                v["tables"][0] = right;
            }),
        ),
        (
            "`tables[0].metadata.input_scale_w`",
            Box::new(|v| {
                v["tables"][0]["metadata"]["input_scale_w"] = 1.0.into();
            }),
        ),
        ("`nmpc`", Box::new(|v| v["cascade"]["horizon"] = 10.into())),
        (
            "`velocity_filter_gain`",
            Box::new(|v| v["velocity_filter_gain"] = 1.0.into()),
        ),
        (
            "`reference.moves`",
            Box::new(|v| {
                v["reference"]["moves"][0]["t_s"] = 99.0.into();
            }),
        ),
        (
            "`rig_params.carriage_mass_kg`",
            Box::new(|v| {
                v["rig_params"]["carriage_mass_kg"] = (-1.0).into();
            }),
        ),
    ];
    for (field, edit) in cases {
        let e = error_after(edit);
        assert!(e.contains(field), "expected {field} in: {e}");
    }
}

/// A file with `plant_params` (`pamkit export --plant-file`) simulates that plant under the
/// controller of `rig_params`: sample by sample the loop of `pamkit sim --plant-file`
/// (issue 29); without it the file is unchanged.
#[test]
fn an_exported_plant_apart_from_the_model_is_pamkit_sims_plant_file_loop() {
    let RigParams::LinearAxis(p) = RigParams::default_for(pamkit::plant::RigName::LinearAxis)
    else {
        unreachable!()
    };
    let mut heavy = p.clone();
    heavy.carriage_mass_kg *= 1.2;
    let scenario = Scenario::builtin(ScenarioName::Seed001);
    let options = options(3.0);
    let mut file = ControllerFile::export(&p, &scenario, "nmpc-hjb", &options).unwrap();
    assert!(!file.to_json().unwrap().contains("plant_params"));
    file.plant_params = Some(heavy.clone());
    let text = file.to_json().unwrap();
    let model = RigParams::LinearAxis(p);
    let plant = RigParams::LinearAxis(heavy);
    let mut c = controller_for_scenario("nmpc-hjb", &model, &scenario, &options, None).unwrap();
    let run = run_closed_loop(&plant, &scenario, c.as_mut(), &options, &mut |_, _| {}).unwrap();
    let sim = run.log.column("e_x_m").unwrap();
    assert_eq!(exported_errors(&text), sim);
    assert_ne!(sim, sim_errors(ScenarioName::Seed001));
}
