//! What every hardening test checks about a run.

use navsim::solver::{Event, Observer, Sample, Summary};

/// Counts samples and fails on the first NaN in a sample or an event.
#[derive(Debug, Default)]
pub(crate) struct NoNan {
    pub samples: u64,
}

fn assert_no_nan(sample: &Sample, what: &str) {
    let values = sample.values();
    assert!(
        !values.iter().any(|v| v.is_nan()),
        "NaN in {what}: {sample:?}"
    );
    if let Some((r, theta)) = sample.joints {
        assert!(
            !r.is_nan() && !theta.is_nan(),
            "NaN joints in {what}: {sample:?}"
        );
    }
}

impl Observer for NoNan {
    fn step(&mut self, sample: &Sample) {
        self.samples += 1;
        assert_no_nan(sample, "a sample");
    }
    fn event(&mut self, event: &Event) {
        assert_no_nan(&event.sample, "an event");
    }
}

/// The summary's numbers are all defined (±∞ only where documented).
pub(crate) fn assert_summary_defined(summary: &Summary) {
    let numbers = [
        summary.final_time,
        summary.result.final_position.x,
        summary.result.final_position.y,
        summary.result.final_distance,
        summary.result.path_length,
    ];
    assert!(
        numbers.iter().all(|v| v.is_finite()),
        "non-finite summary of {}: {summary:?}",
        summary.scenario
    );
    let json = serde_json::to_string(summary).expect("a summary serialises");
    assert!(!json.contains("NaN"), "NaN in {json}");
}
