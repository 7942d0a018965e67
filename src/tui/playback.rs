//! The playback clock of one scenario: simulated time shown, speed, pacing.

use crate::model::Scenario;

use super::trace::Trace;

/// Frames drawn per wall-clock second.
pub const FRAMES_PER_SECOND: u32 = 30;

/// Playback speeds offered by `+`/`-`, in simulated seconds per wall second.
pub const SPEEDS: [f64; 15] = [
    0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1e3, 2e3, 5e3,
];

/// How long, in wall seconds, a whole run should take at the default speed.
const TARGET_PLAYBACK_SECONDS: f64 = 15.0;

/// Which part of a scenario's run is on screen, and how fast it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Playback {
    /// The simulated time shown.
    pub clock: f64,
    pub speed_index: usize,
    /// Simulated seconds between two cadence lines of the log.
    pub log_interval: f64,
}

impl Playback {
    /// Paced from a rough length of the run, so that it plays in about
    /// `TARGET_PLAYBACK_SECONDS` and the log gets about a hundred lines.
    pub fn for_scenario(scenario: &Scenario) -> Playback {
        let duration = expected_duration(scenario);
        Playback {
            clock: 0.0,
            speed_index: nearest_speed(duration / TARGET_PLAYBACK_SECONDS),
            log_interval: super::scale::nice_step(duration / 100.0),
        }
    }

    pub fn speed(&self) -> f64 {
        SPEEDS[self.speed_index]
    }

    pub fn faster(&mut self) {
        self.speed_index = (self.speed_index + 1).min(SPEEDS.len() - 1);
    }

    pub fn slower(&mut self) {
        self.speed_index = self.speed_index.saturating_sub(1);
    }

    /// Moves the clock by `wall_seconds` of playback, never past what has
    /// been computed. Returns true when it reached the end of a finished run.
    pub fn advance(&mut self, wall_seconds: f64, trace: &Trace) -> bool {
        self.clock = (self.clock + wall_seconds * self.speed()).min(trace.latest_time());
        self.at_end(trace)
    }

    pub fn at_end(&self, trace: &Trace) -> bool {
        trace.is_finished() && self.clock >= trace.latest_time()
    }

    /// One frame forward at the current speed, and at least to the next sample.
    pub fn step_forward(&mut self, trace: &Trace) {
        let frame = self.clock + self.frame_length();
        let next_sample = trace
            .points()
            .get(trace.points_until(self.clock).len())
            .map_or(frame, |p| p.t);
        self.clock = frame.max(next_sample).min(trace.latest_time());
    }

    /// One frame back at the current speed, and at least to the previous sample.
    pub fn step_back(&mut self, trace: &Trace) {
        let frame = self.clock - self.frame_length();
        let shown = trace.points_until(self.clock).len();
        let previous_sample = match shown {
            0 | 1 => 0.0,
            n => trace.points()[n - 2].t,
        };
        self.clock = frame.min(previous_sample).max(0.0);
    }

    fn frame_length(&self) -> f64 {
        self.speed() / f64::from(FRAMES_PER_SECOND)
    }
}

/// A rough length of the run, for pacing only: the obstacle-free solution of
/// eq. (3) decays as `‖x − e‖ = d₀·exp(−|v₀| t / d₀)`, so it reaches the
/// tolerance after `d₀/|v₀| · ln(d₀/tol)`; capped by `t_max`.
fn expected_duration(scenario: &Scenario) -> f64 {
    let distance = (scenario.robot.start() - scenario.target.center).norm();
    let tolerance = scenario.solver.tolerance();
    let time_constant = distance / scenario.robot.speed();
    let duration = time_constant * (distance / tolerance).ln().max(1.0);
    if duration.is_finite() && duration > 0.0 {
        duration.min(scenario.solver.t_max())
    } else {
        scenario.solver.t_max()
    }
}

/// The index of the offered speed closest to `wanted` on a log scale.
fn nearest_speed(wanted: f64) -> usize {
    let distance = |s: f64| (s.ln() - wanted.ln()).abs();
    (0..SPEEDS.len())
        .min_by(|&a, &b| distance(SPEEDS[a]).total_cmp(&distance(SPEEDS[b])))
        .unwrap_or(0)
}
