//! Arbitrary bytes through the whole pipeline: compile, and for every
//! scenario that compiles, a short bounded simulation. A panic, an abort, a
//! hang (libFuzzer's -timeout) or NaN in a sample is a bug.

#![no_main]

use std::num::NonZeroUsize;

use libfuzzer_sys::fuzz_target;
use navsim::solver::{self, Limits, Observer, Sample};

/// Integrator steps each scenario may take, so a run costs milliseconds
/// whatever `t_max` the input asks for; the run then ends as
/// `numerical_error` (step limit), itself a defined outcome.
const MAX_STEPS: u64 = 3_000;

fuzz_target!(|bytes: &[u8]| {
    // The grammar is left-factored and nesting is bounded before parsing; the
    // call limit is a second guard against exponential backtracking.
    pest::set_call_limit(NonZeroUsize::new(10_000_000));
    let compiled = match navsim::model::compile("fuzz.nav", bytes) {
        Ok(compiled) => compiled,
        // Rendering is part of the pipeline: spans must fit the text.
        Err(diagnostics) => {
            navsim::model::render_plain(&diagnostics);
            return;
        }
    };
    navsim::model::render_plain(&compiled.warnings);
    let limits = Limits {
        max_steps: MAX_STEPS,
        ..Limits::default()
    };
    for scenario in compiled.file.scenarios.iter().take(4) {
        solver::simulate_with(scenario, &limits, &mut FiniteSamples);
    }
});

/// Fails the run on the first sample with NaN in it.
struct FiniteSamples;

impl Observer for FiniteSamples {
    fn step(&mut self, sample: &Sample) {
        let values = sample.values();
        assert!(!values.iter().any(|v| v.is_nan()), "NaN in {sample:?}");
    }
}
