//! A single robot's stream of samples and events, as the observer gets it:
//! in time order with the samples inside the steps
//! (`Sampling::StepsAndWithin`, what `plot` asks for) and at uniform times
//! (`Sampling::Uniform`, `--every-t`), nothing lost against the run
//! sampled at its steps.

use navsim::model::Scenario;
use navsim::solver::{simulate, Event, EventKind, Observer, Recorder, Sample, Sampling, Summary};

use super::scenarios::*;

/// One entry of the stream: a sample, or an event.
#[derive(Debug, Clone, PartialEq)]
enum Sent {
    Sample(Sample),
    Event(Event),
}

impl Sent {
    fn t(&self) -> f64 {
        match self {
            Sent::Sample(sample) => sample.t,
            Sent::Event(event) => event.t(),
        }
    }
}

/// Everything a run sends, in order, under `sampling`.
struct Stream {
    sampling: Sampling,
    sent: Vec<Sent>,
}

impl Observer for Stream {
    fn sampling(&self) -> Sampling {
        self.sampling
    }
    fn step(&mut self, sample: &Sample) {
        self.sent.push(Sent::Sample(*sample));
    }
    fn event(&mut self, event: &Event) {
        self.sent.push(Sent::Event(event.clone()));
    }
}

impl Stream {
    fn samples(&self) -> Vec<&Sample> {
        let samples = self.sent.iter().filter_map(|sent| match sent {
            Sent::Sample(sample) => Some(sample),
            Sent::Event(_) => None,
        });
        samples.collect()
    }

    fn events(&self) -> Vec<&Event> {
        let events = self.sent.iter().filter_map(|sent| match sent {
            Sent::Event(event) => Some(event),
            Sent::Sample(_) => None,
        });
        events.collect()
    }
}

/// `scenario` under `sampling`, and the same run sampled at its steps;
/// checks what every stream keeps: its times never fall, and sampling
/// changes neither the run nor its events.
fn streamed(scenario: &Scenario, sampling: Sampling) -> (Stream, Recorder, Summary) {
    let mut stream = Stream {
        sampling,
        sent: Vec::new(),
    };
    let summary = simulate(scenario, &mut stream);
    let mut steps = Recorder::default();
    let plain = simulate(scenario, &mut steps);
    assert_eq!(
        summary.stats, plain.stats,
        "sampling is not counted as work"
    );
    assert_eq!(summary.result.outcome, plain.result.outcome);
    for pair in stream.sent.windows(2) {
        assert!(
            pair[0].t() <= pair[1].t(),
            "sent out of order:\n{:?}\nthen\n{:?}",
            pair[0],
            pair[1]
        );
    }
    let events: Vec<&Event> = steps.events.iter().collect();
    assert_eq!(stream.events(), events, "the same events");
    (stream, steps, summary)
}

/// Under `StepsAndWithin(n)`: every accepted step's end, and `n` samples
/// evenly spaced strictly inside each step (the last one's up to the
/// located convergence); returns how many events fell between two samples
/// inside one step.
fn check_within(stream: &Stream, steps: &Recorder, n: usize) -> usize {
    let samples = stream.samples();
    let mut rest = samples.as_slice();
    let mut split_by_events = 0;
    let step_ends = &steps.samples;
    assert_eq!(rest[0], &step_ends[0]);
    for (k, step) in step_ends.windows(2).enumerate() {
        let (t0, t1) = (step[0].t, step[1].t);
        let inside = rest[1..].partition_point(|s| s.t < t1);
        let last = k + 2 == step_ends.len();
        match last {
            false => assert_eq!(inside, n, "step {k} from t = {t0}"),
            true => assert!(inside <= n, "{inside} in the last step"),
        }
        let within = &rest[1..=inside];
        if inside == n {
            let h = (within[1].t - within[0].t) * (n + 1) as f64;
            for (i, sample) in within.iter().enumerate() {
                let expected = t0 + h * (i + 1) as f64 / (n + 1) as f64;
                assert!((sample.t - expected).abs() < 1e-9 * h.max(1.0));
            }
        }
        assert!(within.iter().all(|s| t0 < s.t && s.t < t1));
        assert_eq!(rest[inside + 1], &step[1], "step {k} ends where it did");
        split_by_events += stream
            .events()
            .iter()
            .filter(|e| within.first().is_some_and(|s| s.t < e.t()))
            .filter(|e| within.last().is_some_and(|s| e.t() < s.t))
            .count();
        rest = &rest[inside + 1..];
    }
    assert_eq!(rest.len(), 1, "nothing after the final state");
    split_by_events
}

#[test]
fn samples_inside_dopri5_steps_come_in_time_order_with_the_zone_target_and_convergence_events() {
    let scenario = fig1_like(dopri5(1e-6, 1e-8, 400.0, 1e-3));
    let (stream, steps, summary) = streamed(&scenario, Sampling::StepsAndWithin(8));
    assert!(summary.result.outcome.is_converged());
    let kinds: Vec<EventKind> = steps.events.iter().map(|e| e.kind).collect();
    assert!(kinds.contains(&EventKind::EnteredTarget), "{kinds:?}");
    assert!(
        kinds
            .iter()
            .any(|k| matches!(k, EventKind::EnteredSensingZone { .. })),
        "{kinds:?}"
    );
    let split = check_within(&stream, &steps, 8);
    assert!(
        split >= 3,
        "only {split} events fell inside a step's samples"
    );
    // The run ends at its located convergence: the event, then the state.
    let tail = &stream.sent[stream.sent.len() - 2..];
    assert!(matches!(&tail[0], Sent::Event(e) if e.kind == EventKind::Converged));
    assert!(matches!(&tail[1], Sent::Sample(s) if s.t == summary.final_time));
}

#[test]
fn samples_inside_rk4_steps_come_in_time_order_with_the_events() {
    let scenario = fig1_like(rk4(0.5, 400.0, 1e-3));
    let (stream, steps, _) = streamed(&scenario, Sampling::StepsAndWithin(3));
    let split = check_within(&stream, &steps, 3);
    assert!(
        split >= 3,
        "only {split} events fell inside a step's samples"
    );
}

#[test]
fn a_body_collision_ends_the_stream_after_the_samples_of_its_cut_short_step() {
    let scenario = compiled(
        r#"scenario "arm_post" {
          robot rp_arm { link = 5  start = (4.3, 8.4)  speed = 1 }
          target { center = (-9.3, -1.9)  radius = 0.5 }
          d_max = 1.5
          segment "post" { from = (-7, 1)  to = (-5.5, 1.5)  width = 0.25 }
          solver dopri5 { rtol = 1e-6  atol = 1e-8  t_max = 100 }
        }"#,
    );
    let (stream, steps, summary) = streamed(&scenario, Sampling::StepsAndWithin(8));
    check_within(&stream, &steps, 8);
    let last = stream.sent.last().expect("a stream");
    assert!(
        matches!(last, Sent::Event(e) if matches!(e.kind, EventKind::Collision { .. })),
        "{last:?}"
    );
    assert_eq!(last.t(), summary.final_time);
}

#[test]
fn uniform_samples_come_in_time_order_with_the_events_and_none_is_lost() {
    let interval = 0.25;
    for solver in [rk4(0.1, 400.0, 1e-3), dopri5(1e-6, 1e-8, 400.0, 1e-3)] {
        let scenario = fig1_like(solver);
        let (stream, steps, summary) = streamed(&scenario, Sampling::Uniform(interval));
        assert!(steps.events.len() >= 4, "{:?}", steps.events);
        let times: Vec<f64> = stream.samples().iter().map(|s| s.t).collect();
        let grid = (summary.final_time / interval).floor() as usize;
        let expected: Vec<f64> = (0..=grid).map(|k| k as f64 * interval).collect();
        assert_eq!(times[..=grid], expected[..]);
        assert_eq!(times[grid + 1..], [summary.final_time]);
    }
}
