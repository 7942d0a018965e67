//! Observers consume the stream of samples and events of a run.
//!
//! The integrators push to one observer, generic so the calls inline; a
//! tuple `(A, B)` forwards to both, so the CSV writer, the TUI feed and a
//! recorder can watch the same run. Every hook defaults to doing nothing.

use super::outcome::{Event, Sample};
use super::summary::Summary;
use crate::model::Scenario;

/// When [`Observer::step`] is called.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Sampling {
    /// After every accepted step (the default): the integrator's own grid,
    /// uneven for dopri5.
    #[default]
    Steps,
    /// At `t = 0, dt, 2·dt, …` (`k·dt`, not a running sum), with states from
    /// the integrator's dense output (dopri5's interpolant, rk4's step of the
    /// shorter size), and at the end. Sampling does not count as work in
    /// [`super::Stats`].
    Uniform(f64),
    /// After every accepted step, and `n` more samples evenly spaced inside
    /// it, interpolated from the dense output (so a drawing of dopri5's long
    /// steps follows the curve, not their chords).
    StepsAndWithin(usize),
}

impl Sampling {
    /// What two observers watching one run get: uniform samples win over
    /// steps (an observer that wants uniform times must get them), and of
    /// two intervals the finer.
    fn either(self, other: Sampling) -> Sampling {
        match (self, other) {
            (Sampling::Uniform(a), Sampling::Uniform(b)) => Sampling::Uniform(a.min(b)),
            (Sampling::Uniform(dt), _) | (_, Sampling::Uniform(dt)) => Sampling::Uniform(dt),
            (Sampling::StepsAndWithin(a), Sampling::StepsAndWithin(b)) => {
                Sampling::StepsAndWithin(a.max(b))
            }
            (Sampling::StepsAndWithin(n), Sampling::Steps)
            | (Sampling::Steps, Sampling::StepsAndWithin(n)) => Sampling::StepsAndWithin(n),
            (Sampling::Steps, Sampling::Steps) => Sampling::Steps,
        }
    }
}

pub trait Observer {
    /// False when [`step`](Self::step) ignores its samples: the solver then
    /// skips building them (the summary is computed either way).
    fn wants_steps(&self) -> bool {
        true
    }
    /// When [`step`](Self::step) is called: see [`Sampling`].
    fn sampling(&self) -> Sampling {
        Sampling::Steps
    }
    fn start(&mut self, _scenario: &Scenario) {}
    /// Once at `t = 0`, then as [`sampling`](Self::sampling) says, and once
    /// at the end (never twice for one instant).
    fn step(&mut self, _sample: &Sample) {}
    /// Each located event, in time order with the samples: after the
    /// samples before it, before those after it.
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
    fn sampling(&self) -> Sampling {
        (**self).sampling()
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
    fn sampling(&self) -> Sampling {
        self.0.sampling().either(self.1.sampling())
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
