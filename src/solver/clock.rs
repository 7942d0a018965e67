//! When a run's samples between its accepted steps fall, one rule for both
//! drivers: the uniform times `k · dt` of [`Sampling::Uniform`], or the `n`
//! instants evenly spaced inside each step of [`Sampling::StepsAndWithin`].
//! A driver asks for the instants due by each event of a step before it
//! sends the event, and for the rest at the step's end, so that samples
//! and events reach the observer in time order; the clock remembers the
//! latest instant sent, so none is sent twice (a fleet's step taken again
//! after a collision sends none before the contact).

use super::observer::Sampling;

/// Where the uniform samples of [`Sampling::Uniform`] stand.
#[derive(Debug, Clone, Copy)]
struct UniformClock {
    interval: f64,
    /// The index `k` of the next sample time `k · interval`.
    next: u64,
}

impl UniformClock {
    /// The next sample time if it is due by `until`, counted as sent.
    fn take_due(&mut self, until: f64) -> Option<f64> {
        let t = self.next as f64 * self.interval;
        (t <= until).then(|| {
            self.next += 1;
            t
        })
    }
}

/// The samples a run sends besides those at its accepted steps, and the
/// latest instant it sent.
#[derive(Debug, Clone, Copy)]
pub(super) struct SampleClock {
    /// `None` when samples follow the accepted steps.
    uniform: Option<UniformClock>,
    /// Interpolated samples inside each accepted step
    /// ([`Sampling::StepsAndWithin`]).
    within_step: usize,
    sent_until: Option<f64>,
}

impl SampleClock {
    /// The clock of an observer that asks for `sampling`: no samples
    /// between the steps unless it `wants_steps`. `t = 0` is sent before
    /// the first step.
    pub(super) fn new(sampling: Sampling, wants_steps: bool) -> Self {
        let uniform = match sampling {
            Sampling::Uniform(interval) if interval > 0.0 && wants_steps => {
                Some(UniformClock { interval, next: 1 })
            }
            Sampling::Uniform(_) | Sampling::Steps | Sampling::StepsAndWithin(_) => None,
        };
        let within_step = match sampling {
            Sampling::StepsAndWithin(count) if wants_steps => count,
            Sampling::StepsAndWithin(_) | Sampling::Uniform(_) | Sampling::Steps => 0,
        };
        SampleClock {
            uniform,
            within_step,
            sent_until: None,
        }
    }

    /// Whether a sample follows every accepted step (rather than the
    /// uniform times).
    #[inline(always)]
    pub(super) fn follows_steps(&self) -> bool {
        self.uniform.is_none()
    }

    /// Whether `t` is later than every instant sent.
    #[inline(always)]
    pub(super) fn is_unsent(&self, t: f64) -> bool {
        self.sent_until.is_none_or(|sent| t > sent)
    }

    /// Notes that the samples at `t` were sent.
    #[inline(always)]
    pub(super) fn sent(&mut self, t: f64) {
        self.sent_until = Some(t);
    }

    /// The next instant to sample in the current step (from `t`, of size
    /// `h`) that is due by `until` and later than every instant sent: a
    /// uniform time, or one of the evenly spaced instants inside the step.
    /// It counts as sent.
    pub(super) fn next_due(&mut self, (t, h): (f64, f64), until: f64) -> Option<f64> {
        let due = match &mut self.uniform {
            Some(clock) => clock.take_due(until),
            None => self.next_within((t, h)).filter(|&s| s <= until),
        }?;
        self.sent(due);
        Some(due)
    }

    /// The first of the evenly spaced instants inside the step from `t` of
    /// size `h` not yet sent.
    fn next_within(&self, (t, h): (f64, f64)) -> Option<f64> {
        let count = self.within_step;
        (1..=count)
            .map(|k| t + h * k as f64 / (count + 1) as f64)
            .find(|&s| self.is_unsent(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all_due(clock: &mut SampleClock, step: (f64, f64), until: f64) -> Vec<f64> {
        std::iter::from_fn(|| clock.next_due(step, until)).collect()
    }

    #[test]
    fn the_instants_inside_a_step_come_in_order_up_to_each_event_and_once() {
        let mut clock = SampleClock::new(Sampling::StepsAndWithin(3), true);
        clock.sent(1.0);
        assert_eq!(all_due(&mut clock, (1.0, 2.0), 1.9), vec![1.5]);
        assert_eq!(all_due(&mut clock, (1.0, 2.0), 2.0), vec![2.0]);
        assert_eq!(all_due(&mut clock, (1.0, 2.0), 3.0), vec![2.5]);
        assert_eq!(all_due(&mut clock, (1.0, 2.0), 3.0), Vec::<f64>::new());
        assert!(clock.is_unsent(3.0) && !clock.is_unsent(2.5));
    }

    #[test]
    fn uniform_times_are_due_by_their_instant_and_an_observer_without_steps_gets_none() {
        let mut clock = SampleClock::new(Sampling::Uniform(0.5), true);
        assert!(!clock.follows_steps());
        assert_eq!(all_due(&mut clock, (0.0, 1.2), 1.2), vec![0.5, 1.0]);
        assert_eq!(all_due(&mut clock, (1.2, 1.0), 2.2), vec![1.5, 2.0]);
        for sampling in [Sampling::Uniform(0.5), Sampling::StepsAndWithin(3)] {
            let mut quiet = SampleClock::new(sampling, false);
            assert!(quiet.follows_steps());
            assert_eq!(quiet.next_due((0.0, 1.0), 1.0), None);
        }
    }
}
