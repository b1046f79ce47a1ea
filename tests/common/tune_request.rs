//! A tune request with the defaults of `pamkit tune` on one scenario and one plant.

use pamkit::api::tune::TuneRequest;
use pamkit::cascade::scenario::Scenario;
use pamkit::plant::RigParams;
use pamkit::tune::search::TuneSettings;

/// `controller` tuned on `scenario` with `params`, the bounds `bounds` and `settings`.
pub fn request<'a>(
    params: &'a RigParams,
    scenario: &'a Scenario,
    controller: &'a str,
    bounds: &'a [String],
    settings: TuneSettings,
) -> TuneRequest<'a> {
    TuneRequest {
        params,
        scenarios: std::slice::from_ref(scenario),
        controller,
        duration_s: None,
        sample_time_s: None,
        outer_sample_time_s: None,
        faults: &[],
        samples: 1,
        spreads: &[],
        objective: "",
        bounds,
        settings,
    }
}
