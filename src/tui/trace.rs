//! The recorded run the UI plays back: samples, events and the final
//! outcome, as the simulation thread produced them.
//!
//! The UI never integrates anything itself. It receives [`Feed`] messages
//! (from the engine adapter in [`super::feed`], or from a test) and keeps them
//! in a [`Trace`], which answers "what had happened by simulated time `t`?".
//! Samples are the engine's own; events and the outcome arrive phrased for
//! the screen.

use crate::solver::Sample;

/// How much attention an engine event deserves in the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// Routine: sensing zones, β switches.
    Info,
    /// Good news: the target was reached.
    Success,
    /// Collisions, leaving the workspace, numerical trouble.
    Problem,
}

/// One engine event, already phrased for the log.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceEvent {
    pub t: f64,
    pub text: String,
    pub severity: Severity,
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceEnd {
    /// `converged`, `collision`, … as the engine names its outcomes.
    pub outcome: String,
    pub severity: Severity,
    pub final_time: f64,
}

/// One message from the simulation thread.
#[derive(Debug, Clone, PartialEq)]
pub enum Feed {
    Point(Sample),
    Event(TraceEvent),
    Finished(TraceEnd),
}

/// Everything received so far for one scenario. For a fleet, `points` is
/// robot 0's (what the `L(t)` panel, the log's rows and playback follow)
/// and the other robots' samples are kept apart, for the workspace.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    points: Vec<Sample>,
    /// Robot `i + 1`'s samples of a fleet, at `others[i]`.
    others: Vec<Vec<Sample>>,
    events: Vec<TraceEvent>,
    end: Option<TraceEnd>,
}

impl Trace {
    /// A trace of a finished run, for tests and previews.
    pub fn from_feed(feed: impl IntoIterator<Item = Feed>) -> Self {
        let mut trace = Trace::default();
        feed.into_iter().for_each(|message| trace.push(message));
        trace
    }

    pub fn push(&mut self, message: Feed) {
        match message {
            // Samples arrive in time order; a non-finite time would break the
            // binary searches below, so such a sample is not kept.
            Feed::Point(point) if point.t.is_finite() => match point.robot {
                None | Some(0) => self.points.push(point),
                Some(robot) => {
                    if self.others.len() < robot {
                        self.others.resize(robot, Vec::new());
                    }
                    self.others[robot - 1].push(point);
                }
            },
            Feed::Point(_) => {}
            Feed::Event(event) => self.events.push(event),
            Feed::Finished(end) => self.end = Some(end),
        }
    }

    pub fn points(&self) -> &[Sample] {
        &self.points
    }

    pub fn end(&self) -> Option<&TraceEnd> {
        self.end.as_ref()
    }

    pub fn is_finished(&self) -> bool {
        self.end.is_some()
    }

    /// The latest simulated time received (the run's end once finished).
    pub fn latest_time(&self) -> f64 {
        let last_sample = self.points.last().map_or(0.0, |p| p.t);
        match &self.end {
            Some(end) if end.final_time.is_finite() => end.final_time.max(last_sample),
            _ => last_sample,
        }
    }

    /// The samples with `t ≤ time`.
    pub fn points_until(&self, time: f64) -> &[Sample] {
        &self.points[..self.points.partition_point(|p| p.t <= time)]
    }

    /// How many robots the trace holds samples of (1 for a single robot).
    pub fn robot_count(&self) -> usize {
        1 + self.others.len()
    }

    /// Robot `robot`'s samples with `t ≤ time` (robot 0's are [`points_until`](Self::points_until)).
    pub fn robot_until(&self, robot: usize, time: f64) -> &[Sample] {
        match robot.checked_sub(1).and_then(|i| self.others.get(i)) {
            Some(points) => &points[..points.partition_point(|p| p.t <= time)],
            None => self.points_until(time),
        }
    }

    /// The sample shown at `time`: the last one not after it.
    pub fn point_at(&self, time: f64) -> Option<&Sample> {
        self.points_until(time)
            .last()
            .or_else(|| self.points.first())
    }

    /// The events with `t ≤ time`.
    pub fn events_until(&self, time: f64) -> &[TraceEvent] {
        &self.events[..self.events.partition_point(|e| e.t <= time)]
    }
}
