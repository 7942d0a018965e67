//! The adapter from the engine to the UI: an [`Observer`] that phrases the
//! run as [`Feed`] messages and sends them to the UI thread.

use std::sync::mpsc::{self, Receiver, Sender};
use std::thread;

use crate::dynamics::ObstacleId;
use crate::model::Scenario;
use crate::solver::{simulate, Event, EventKind, Observer, Outcome, Sample, Summary};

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
pub struct EngineFeed {
    sender: Sender<Feed>,
    names: Vec<String>,
    /// Samples are kept one per time bucket of this length.
    bucket: f64,
    last_bucket: Option<i64>,
    /// The latest sample not sent, so the run's last state is never lost.
    pending: Option<Sample>,
}

impl EngineFeed {
    pub fn new(scenario: &Scenario, sender: Sender<Feed>) -> EngineFeed {
        EngineFeed {
            sender,
            names: scenario
                .obstacles
                .iter()
                .enumerate()
                .map(|(index, obstacle)| obstacle.display_name(index))
                .collect(),
            bucket: bucket_length(scenario.solver.t_max()),
            last_bucket: None,
            pending: None,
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
        self.last_bucket = Some(self.bucket_of(sample.t));
        self.pending = None;
        self.send(Feed::Point(*sample));
    }

    fn flush_pending(&mut self) {
        if let Some(sample) = self.pending.take() {
            self.send_sample(&sample);
        }
    }

    fn name(&self, obstacle: ObstacleId) -> String {
        match obstacle {
            ObstacleId::Ellipse(l) => self
                .names
                .get(l)
                .cloned()
                .unwrap_or_else(|| format!("#{l}")),
            ObstacleId::Link => "the arm's link".into(),
            ObstacleId::MaxExtension => "the arm's extension limit".into(),
        }
    }

    fn describe(&self, kind: &EventKind) -> (String, Severity) {
        match *kind {
            EventKind::EnteredTarget => ("entered the target disk".into(), Severity::Success),
            EventKind::Converged => ("converged".into(), Severity::Success),
            EventKind::EnteredSensingZone { obstacle } => (
                format!("entered the sensing zone of {}", self.name(obstacle)),
                Severity::Info,
            ),
            EventKind::LeftSensingZone { obstacle } => (
                format!("left the sensing zone of {}", self.name(obstacle)),
                Severity::Info,
            ),
            EventKind::BetaSwitched { obstacle, beta } => {
                let turn = if beta > 0 { "left" } else { "right" };
                (
                    format!(
                        "β of {} switched to {beta:+} (turns {turn})",
                        self.name(obstacle)
                    ),
                    Severity::Info,
                )
            }
            EventKind::Collision { obstacle } => (
                format!("collision with {}", self.name(obstacle)),
                Severity::Problem,
            ),
            EventKind::LeftWorkspace => ("left the workspace".into(), Severity::Problem),
        }
    }
}

impl Observer for EngineFeed {
    fn step(&mut self, sample: &Sample) {
        let due = self
            .last_bucket
            .is_none_or(|last| self.bucket_of(sample.t) > last);
        if due {
            self.send_sample(sample);
        } else {
            self.pending = Some(*sample);
        }
    }

    fn event(&mut self, event: &Event) {
        // The state up to the event goes first, so the trace stays in time
        // order, then the state at the event itself.
        self.flush_pending();
        self.send_sample(&event.sample);
        let (text, severity) = self.describe(&event.kind);
        let at = event.position();
        self.send(Feed::Event(TraceEvent {
            t: event.t(),
            text: format!("{text} at ({:.3}, {:.3})", at.x, at.y),
            severity,
        }));
    }

    fn finish(&mut self, summary: &Summary) {
        self.flush_pending();
        let (outcome, severity) = match &summary.outcome {
            Outcome::Converged { .. } => ("converged".to_string(), Severity::Success),
            Outcome::Collision { name, .. } => {
                (format!("collision with {name}"), Severity::Problem)
            }
            Outcome::Stalled { name, .. } => {
                (format!("stalled, held by {name}"), Severity::Problem)
            }
            Outcome::Timeout { .. } => ("timeout: t_max reached".to_string(), Severity::Problem),
            Outcome::NumericalError { reason, .. } => {
                (format!("numerical error ({reason:?})"), Severity::Problem)
            }
        };
        // Events already announce convergence and collisions; the other
        // endings get their line in the log here.
        if matches!(
            summary.outcome,
            Outcome::Stalled { .. } | Outcome::Timeout { .. } | Outcome::NumericalError { .. }
        ) {
            self.send(Feed::Event(TraceEvent {
                t: summary.final_time,
                text: outcome.clone(),
                severity,
            }));
        }
        self.send(Feed::Finished(TraceEnd {
            outcome,
            severity,
            final_time: summary.final_time,
        }));
    }
}
