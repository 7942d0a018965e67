//! The adapter from the engine to the UI: an [`Observer`] that phrases the
//! run as [`Feed`] messages and sends them to the UI thread.

use std::sync::mpsc::{self, Receiver, Sender};
use std::thread;

use crate::model::Scenario;
use crate::number::Sig;
use crate::solver::{
    simulate, Event, EventKind, Observer, ObstacleNames, Outcome, Sample, Summary,
};

use super::app::Launcher;
use super::trace::{Feed, Severity, TraceEnd, TraceEvent};

/// At most this many samples are kept per run: plenty for a screen a few
/// hundred dots wide, and a bounded memory whatever `dt` and `t_max`.
const MAX_SAMPLES: f64 = 100_000.0;

/// The length of a sample bucket: the smallest power of ten that keeps at
/// most [`MAX_SAMPLES`] up to `t_max`. A power of ten divides the round
/// times the log promises (its cadence is 1, 2 or 5 × 10^k), so the samples
/// at those times are kept; `t_max / MAX_SAMPLES` itself (0.06 for
/// `t_max = 3000`) put the log's rows at 7.98 and 9.96 instead of 8 and 10.
fn bucket_length(t_max: f64) -> f64 {
    let exponent = (t_max / MAX_SAMPLES).log10().ceil() as i32;
    // `1 / 10^k` is the double nearest to 10^-k; `powi(-k)` may not be.
    if exponent < 0 {
        1.0 / 10f64.powi(-exponent)
    } else {
        10f64.powi(exponent)
    }
}

/// Each scenario simulated on a thread of its own, streamed to the UI.
pub fn engine_launcher() -> Launcher {
    Box::new(|scenario: &Scenario| {
        let (sender, receiver) = mpsc::channel();
        let scenario = scenario.clone();
        // Detached: the run cannot be cancelled, and when the UI quits the
        // process ends it; sends to a closed channel are ignored meanwhile.
        thread::spawn(move || {
            let mut feed = EngineFeed::new(&scenario, sender);
            simulate(&scenario, &mut feed);
        });
        receiver
    })
}

/// The whole run of `scenario`, computed on this thread: for tests and
/// captures that need the same frames every time.
pub fn simulate_to_feed(scenario: &Scenario) -> Receiver<Feed> {
    let (sender, receiver) = mpsc::channel();
    simulate(scenario, &mut EngineFeed::new(scenario, sender));
    receiver
}

/// Sends a thinned stream of samples, every event, and the outcome.
pub struct EngineFeed<'a> {
    sender: Sender<Feed>,
    names: ObstacleNames<'a>,
    /// Samples are kept one per time bucket of this length, per robot.
    bucket: f64,
    last_bucket: Vec<Option<i64>>,
    /// Per robot, the latest sample not sent, so the run's last state is
    /// never lost.
    pending: Vec<Option<Sample>>,
    /// A fleet's robot labels, which the log names; empty for one robot.
    labels: Vec<String>,
}

impl<'a> EngineFeed<'a> {
    pub fn new(scenario: &'a Scenario, sender: Sender<Feed>) -> EngineFeed<'a> {
        EngineFeed {
            sender,
            names: ObstacleNames::new(scenario),
            bucket: bucket_length(scenario.solver.t_max()),
            last_bucket: vec![None; scenario.fleet.len().max(1)],
            pending: vec![None; scenario.fleet.len().max(1)],
            labels: scenario.fleet.iter().map(|r| r.label.clone()).collect(),
        }
    }

    fn send(&mut self, message: Feed) {
        // A closed channel means the UI has quit; the run just finishes.
        let _ = self.sender.send(message);
    }

    /// The bucket of time `t`; buckets start at multiples of the length, so
    /// kept samples fall on round times (the slack absorbs step sums such as
    /// 1.9999999 for 2).
    fn bucket_of(&self, t: f64) -> i64 {
        (t / self.bucket + 1e-6).floor() as i64
    }

    fn send_sample(&mut self, sample: &Sample) {
        let robot = sample.robot.unwrap_or(0);
        self.last_bucket[robot] = Some(self.bucket_of(sample.t));
        self.pending[robot] = None;
        self.send(Feed::Point(*sample));
    }

    fn flush_pending(&mut self) {
        for robot in 0..self.pending.len() {
            if let Some(sample) = self.pending[robot].take() {
                self.send_sample(&sample);
            }
        }
    }

    fn describe(&self, kind: &EventKind) -> (String, Severity) {
        match *kind {
            EventKind::EnteredTarget => ("entered the target disk".into(), Severity::Success),
            EventKind::Converged => ("converged".into(), Severity::Success),
            EventKind::EnteredSensingZone { obstacle } => (
                format!("entered the sensing zone of {}", self.names.get(obstacle)),
                Severity::Info,
            ),
            EventKind::LeftSensingZone { obstacle } => (
                format!("left the sensing zone of {}", self.names.get(obstacle)),
                Severity::Info,
            ),
            EventKind::BetaSwitched { obstacle, beta } => {
                let turn = if beta > 0 { "left" } else { "right" };
                (
                    format!(
                        "β of {} switched to {beta:+} (turns {turn})",
                        self.names.get(obstacle)
                    ),
                    Severity::Info,
                )
            }
            EventKind::Collision { obstacle, part, .. } => (
                format!(
                    "collision {} {}",
                    part.preposition(),
                    self.names.get(obstacle)
                ),
                Severity::Problem,
            ),
            EventKind::LeftWorkspace => ("left the workspace".into(), Severity::Problem),
        }
    }
}

impl Observer for EngineFeed<'_> {
    fn step(&mut self, sample: &Sample) {
        let robot = sample.robot.unwrap_or(0);
        let due = self.last_bucket[robot].is_none_or(|last| self.bucket_of(sample.t) > last);
        if due {
            self.send_sample(sample);
        } else {
            self.pending[robot] = Some(*sample);
        }
    }

    fn event(&mut self, event: &Event) {
        // The state up to the event goes first, so the trace stays in time
        // order, then the state at the event itself.
        self.flush_pending();
        self.send_sample(&event.sample);
        let (text, severity) = self.describe(&event.kind);
        // A collision's contact point: for the arm's body, not the
        // end-effector the trace shows.
        let at = event.position();
        let who = match event.sample.robot.and_then(|i| self.labels.get(i)) {
            Some(label) => format!("robot \"{label}\" "),
            None => String::new(),
        };
        self.send(Feed::Event(TraceEvent {
            t: event.t(),
            text: format!("{who}{text} at ({:.3}, {:.3})", at.x, at.y),
            severity,
        }));
    }

    fn finish(&mut self, summary: &Summary) {
        self.flush_pending();
        // Events already announce convergence and collisions; the other
        // endings get their line in the log here, in the engine's words.
        if matches!(
            summary.result.outcome,
            Outcome::Stalled { .. } | Outcome::Timeout { .. } | Outcome::NumericalError { .. }
        ) {
            self.send(Feed::Event(TraceEvent {
                t: summary.final_time,
                text: summary.result.outcome.to_string(),
                severity: Severity::Problem,
            }));
        }
        self.send(Feed::Finished(ending(summary)));
    }
}

/// The status bar's account of how the run ended: the outcome's headline
/// (the time is on the bar already), and the warning about leaving a
/// written workspace, which makes even a convergence a problem to look at.
fn ending(summary: &Summary) -> TraceEnd {
    let mut headline = summary.result.outcome.headline().to_string();
    if !summary.robots.is_empty() {
        let arrived = summary
            .robots
            .iter()
            .filter(|r| r.result.outcome.is_converged());
        headline = format!(
            "{} of {} robots converged",
            arrived.count(),
            summary.robots.len()
        );
    }
    // The place is in the log's `left the workspace` line; the status bar
    // keeps to the time, so it fits beside the rest.
    let (outcome, severity) = match summary.result.left_workspace {
        Some(exit) => (
            format!("{headline}; left the workspace at t = {}", Sig(exit.t)),
            Severity::Problem,
        ),
        None if summary.result.outcome.is_converged() => (headline, Severity::Success),
        None => (headline, Severity::Problem),
    };
    TraceEnd {
        outcome,
        severity,
        final_time: summary.final_time,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ending_of(source: &str) -> TraceEnd {
        let compiled = crate::model::compile("test.nav", source.as_bytes()).expect("compiles");
        let feed: Vec<Feed> = simulate_to_feed(&compiled.file.scenarios[0])
            .iter()
            .collect();
        match feed.last() {
            Some(Feed::Finished(end)) => end.clone(),
            other => panic!("the feed ends with {other:?}"),
        }
    }

    #[test]
    fn leaving_a_written_workspace_shows_in_the_status_as_a_problem() {
        let end = ending_of(include_str!(
            "../../tests/fixtures/runs/leaves_workspace.nav"
        ));
        assert_eq!(end.outcome, "converged; left the workspace at t = 6.09896");
        assert_eq!(end.severity, Severity::Problem);
    }

    #[test]
    fn the_status_shows_the_outcome_headline_in_the_engine_words() {
        let end = ending_of(include_str!("../../examples/trap.nav"));
        assert_eq!(end.outcome, "collision with \"wall\"");
        assert_eq!(end.severity, Severity::Problem);
        let end = ending_of(include_str!("../../examples/fig1.nav"));
        assert_eq!(
            (end.outcome.as_str(), end.severity),
            ("converged", Severity::Success)
        );
    }
}
