//! A bounded, evenly downsampled record of a run, for drawing.

use crate::model::{Scenario, SolverSettings, Vec2};
use crate::solver::{Observer, Sample, Sampling};

/// One kept instant of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracePoint {
    pub t: f64,
    pub position: Vec2,
    /// `(r, θ)` for the RP arm.
    pub joints: Option<(f64, f64)>,
    /// `L = ½‖x − e‖²`.
    pub lyapunov: f64,
}

/// Keeps every `stride`-th sample; whenever `capacity` is reached it drops
/// every other kept sample and doubles the stride. So a run of any length
/// is held in at most `capacity` points spread evenly over its steps, and
/// the last sample is always kept so the figure ends where the run did.
#[derive(Debug, Clone)]
pub struct Trace {
    points: Vec<TracePoint>,
    capacity: usize,
    stride: usize,
    seen: usize,
    last: Option<TracePoint>,
    /// Interpolated samples asked for inside each solver step.
    within_step: usize,
}

impl Trace {
    /// Default capacity: far more points than a figure's pixels can show,
    /// even with [`Trace::DOPRI5_SAMPLES_WITHIN_STEP`] per step.
    pub const DEFAULT_CAPACITY: usize = 32_768;
    /// dopri5's steps are long where the path bends gently, and its chords
    /// show as kinks: its dense output fills each step with this many points.
    pub const DOPRI5_SAMPLES_WITHIN_STEP: usize = 8;

    /// The trace a figure of `scenario` needs: rk4's steps are short enough
    /// to draw as they are, dopri5's are filled from its dense output.
    pub fn for_scenario(scenario: &Scenario) -> Trace {
        let within_step = match scenario.solver {
            SolverSettings::Rk4 { .. } => 0,
            SolverSettings::Dopri5 { .. } => Trace::DOPRI5_SAMPLES_WITHIN_STEP,
        };
        Trace {
            within_step,
            ..Trace::default()
        }
    }

    pub fn with_capacity(capacity: usize) -> Trace {
        Trace {
            points: Vec::with_capacity(capacity),
            capacity: capacity.max(2),
            stride: 1,
            seen: 0,
            last: None,
            within_step: 0,
        }
    }

    pub fn push(&mut self, point: TracePoint) {
        if self.seen.is_multiple_of(self.stride) {
            if self.points.len() == self.capacity {
                self.halve();
            }
            if self.seen.is_multiple_of(self.stride) {
                self.points.push(point);
            }
        }
        self.seen += 1;
        self.last = Some(point);
    }

    /// The kept points in time order, ending with the last sample pushed.
    pub fn points(&self) -> Vec<TracePoint> {
        let mut points = self.points.clone();
        if let Some(last) = self.last {
            if points.last() != Some(&last) {
                points.push(last);
            }
        }
        points
    }

    fn halve(&mut self) {
        let mut index = 0;
        self.points.retain(|_| {
            index += 1;
            index % 2 == 1
        });
        self.stride *= 2;
    }
}

/// The engine streams every accepted step (the first and last included),
/// and the samples asked for within it, into the trace.
impl Observer for Trace {
    fn sampling(&self) -> Sampling {
        match self.within_step {
            0 => Sampling::Steps,
            count => Sampling::StepsAndWithin(count),
        }
    }
    fn step(&mut self, sample: &Sample) {
        self.push(TracePoint {
            t: sample.t,
            position: sample.position,
            joints: sample.joints,
            lyapunov: sample.lyapunov,
        });
    }
}

impl Default for Trace {
    fn default() -> Self {
        Trace::with_capacity(Trace::DEFAULT_CAPACITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(t: f64) -> TracePoint {
        TracePoint {
            t,
            position: Vec2::new(t, 0.0),
            joints: None,
            lyapunov: 1.0,
        }
    }

    #[test]
    fn a_long_run_is_kept_evenly_within_capacity_and_ends_with_its_last_sample() {
        let mut trace = Trace::with_capacity(64);
        (0..10_000).for_each(|i| trace.push(point(i as f64)));
        let points = trace.points();
        assert!(points.len() <= 65, "{}", points.len());
        assert!(points.len() >= 32, "{}", points.len());
        assert_eq!(points.first().map(|p| p.t), Some(0.0));
        assert_eq!(points.last().map(|p| p.t), Some(9999.0));
        let gaps: Vec<f64> = points.windows(2).map(|w| w[1].t - w[0].t).collect();
        let stride = gaps[0];
        assert!(
            gaps[..gaps.len() - 1].iter().all(|&gap| gap == stride),
            "{gaps:?}"
        );
    }

    #[test]
    fn a_short_run_is_kept_whole() {
        let mut trace = Trace::with_capacity(64);
        (0..10).for_each(|i| trace.push(point(i as f64)));
        assert_eq!(trace.points().len(), 10);
    }
}
