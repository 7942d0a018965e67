//! Observers consume the stream of samples and events of a run.
//!
//! The integrators push to one observer, generic so the calls inline; a
//! tuple `(A, B)` forwards to both, so the CSV writer, the TUI feed and a
//! recorder can watch the same run. Every hook defaults to doing nothing.

use super::outcome::{Event, Sample};
use super::summary::Summary;
use crate::model::Scenario;

pub trait Observer {
    /// False when [`step`](Self::step) ignores its samples: the solver then
    /// skips building them (the summary is computed either way).
    fn wants_steps(&self) -> bool {
        true
    }
    /// How many extra samples [`step`](Self::step) gets inside each
    /// accepted step, evenly spaced in time and interpolated (dopri5's dense
    /// output, rk4 re-stepped from the step's start), so a drawing of long
    /// dopri5 steps follows the curve instead of their chords. Default 0.
    fn samples_within_step(&self) -> usize {
        0
    }
    fn start(&mut self, _scenario: &Scenario) {}
    /// After every accepted step (and the samples within it), and once at
    /// `t = 0` and at the end.
    fn step(&mut self, _sample: &Sample) {}
    /// Each located event, in time order, before the sample of its step.
    fn event(&mut self, _event: &Event) {}
    fn finish(&mut self, _summary: &Summary) {}
}

/// Watching nothing: only the summary.
impl Observer for () {
    fn wants_steps(&self) -> bool {
        false
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn wants_steps(&self) -> bool {
        (**self).wants_steps()
    }
    fn samples_within_step(&self) -> usize {
        (**self).samples_within_step()
    }
    fn start(&mut self, scenario: &Scenario) {
        (**self).start(scenario)
    }
    fn step(&mut self, sample: &Sample) {
        (**self).step(sample)
    }
    fn event(&mut self, event: &Event) {
        (**self).event(event)
    }
    fn finish(&mut self, summary: &Summary) {
        (**self).finish(summary)
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn wants_steps(&self) -> bool {
        self.0.wants_steps() || self.1.wants_steps()
    }
    fn samples_within_step(&self) -> usize {
        self.0
            .samples_within_step()
            .max(self.1.samples_within_step())
    }
    fn start(&mut self, scenario: &Scenario) {
        self.0.start(scenario);
        self.1.start(scenario);
    }
    fn step(&mut self, sample: &Sample) {
        self.0.step(sample);
        self.1.step(sample);
    }
    fn event(&mut self, event: &Event) {
        self.0.event(event);
        self.1.event(event);
    }
    fn finish(&mut self, summary: &Summary) {
        self.0.finish(summary);
        self.1.finish(summary);
    }
}

/// Keeps the whole run in memory: for plots, the TUI and tests.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    pub samples: Vec<Sample>,
    pub events: Vec<Event>,
    pub summary: Option<Summary>,
}

impl Observer for Recorder {
    fn step(&mut self, sample: &Sample) {
        self.samples.push(*sample);
    }
    fn event(&mut self, event: &Event) {
        self.events.push(event.clone());
    }
    fn finish(&mut self, summary: &Summary) {
        self.summary = Some(summary.clone());
    }
}
