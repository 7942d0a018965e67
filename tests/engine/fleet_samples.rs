//! A fleet's samples at uniform times (`Sampling::Uniform`, `--every-t`):
//! equal to the rk4 steps they fall on, along a fine rk4 under dopri5, in
//! time order with the events, stopped robots held at their located
//! convergence or contact; the audit of each law's own potential; a robot
//! leaving the navigation law's world disk.

use super::fleet::{head_on, positions_of, under_a_falling_circle};
use super::scenarios::compiled;
use navsim::dynamics::Potential;
use navsim::model::{Scenario, Vec2};
use navsim::solver::{
    simulate, Event, EventKind, Observer, ObstacleKind, Outcome, Recorder, Sample, Sampling,
    Summary,
};

/// Everything a run sends, in order, asking for samples every `interval`.
struct Uniform {
    interval: f64,
    samples: Vec<Sample>,
    /// `(robot, t, is_event)` in the order sent.
    stream: Vec<(usize, f64, bool)>,
    events: Vec<Event>,
}

impl Observer for Uniform {
    fn sampling(&self) -> Sampling {
        Sampling::Uniform(self.interval)
    }
    fn step(&mut self, sample: &Sample) {
        self.samples.push(*sample);
        self.stream
            .push((sample.robot.expect("a robot"), sample.t, false));
    }
    fn event(&mut self, event: &Event) {
        self.stream
            .push((event.sample.robot.expect("a robot"), event.t(), true));
        self.events.push(event.clone());
    }
}

/// `scenario` sampled every `interval`, and the same run at its steps.
fn sampled(scenario: &Scenario, interval: f64) -> (Summary, Uniform, Summary, Recorder) {
    let mut uniform = Uniform {
        interval,
        samples: Vec::new(),
        stream: Vec::new(),
        events: Vec::new(),
    };
    let summary = simulate(scenario, &mut uniform);
    let mut steps = Recorder::default();
    let plain = simulate(scenario, &mut steps);
    (summary, uniform, plain, steps)
}

/// Robot `i`'s uniform samples.
fn samples_of(uniform: &Uniform, i: usize) -> Vec<&Sample> {
    uniform
        .samples
        .iter()
        .filter(|s| s.robot == Some(i))
        .collect()
}

/// What sampling must not change, and what every uniform stream keeps:
/// each robot's samples and events in time order, none after the run's
/// end, its samples at `k · interval` up to the run's end, then the final
/// state once (unless it fell on the grid), last, and after its outcome
/// its samples held where it stopped.
fn check_stream(summary: &Summary, uniform: &Uniform, plain: &Summary) {
    assert_eq!(
        summary.stats, plain.stats,
        "sampling is not counted as work"
    );
    assert_eq!(summary.result.outcome, plain.result.outcome);
    for (i, robot) in summary.robots.iter().enumerate() {
        let times: Vec<f64> = uniform
            .stream
            .iter()
            .filter(|(r, ..)| *r == i)
            .map(|&(_, t, _)| t)
            .collect();
        assert!(
            times.windows(2).all(|w| w[0] <= w[1]),
            "robot {i} goes back in time: {times:?}"
        );
        let samples = samples_of(uniform, i);
        let (last, grid) = samples.split_last().expect("samples");
        for (k, sample) in grid.iter().enumerate() {
            assert_eq!(
                sample.t,
                uniform.interval * k as f64,
                "robot {i}, sample {k}"
            );
        }
        let last_event = uniform.events.iter().map(Event::t).fold(0.0, f64::max);
        assert!(last_event <= summary.final_time, "an event after the end");
        let on_grid = (summary.final_time / uniform.interval).floor() as usize + 1;
        let final_sent = uniform.interval * (on_grid - 1) as f64 != summary.final_time;
        assert_eq!(
            samples.len(),
            on_grid + usize::from(final_sent),
            "robot {i}"
        );
        assert_eq!(
            last.t, summary.final_time,
            "robot {i}: the final state last"
        );
        for sample in samples.iter().filter(|s| s.t > robot.result.outcome.t()) {
            assert_eq!(
                sample.position, robot.result.final_position,
                "robot {i} holds"
            );
            assert_eq!(sample.speed, 0.0, "robot {i} holds");
        }
    }
}

#[test]
fn rk4_uniform_samples_of_a_fleet_are_its_steps_and_stop_at_the_located_convergence() {
    let scenario = head_on("solver rk4 { dt = 0.01  t_max = 200 }");
    let (summary, uniform, plain, steps) = sampled(&scenario, 0.05);
    check_stream(&summary, &uniform, &plain);
    // The run ends at the last located convergence, as one robot's does,
    // not at the end of its step.
    assert_eq!(summary.final_time, summary.result.outcome.t());
    assert!(
        (summary.final_time / 0.01).fract() > 1e-6,
        "t = {}",
        summary.final_time
    );
    for (i, robot) in summary.robots.iter().enumerate() {
        assert!(
            robot.result.outcome.is_converged(),
            "robot {i}: {}",
            robot.result.outcome
        );
        let rows = positions_of(&steps, i);
        for sample in samples_of(&uniform, i) {
            let n = (sample.t / 0.01).round() as usize;
            let (t, position) = rows[n.min(rows.len() - 1)];
            if (t - sample.t).abs() > 1e-9 {
                // Only the final state may fall off the grid of steps.
                assert_eq!(sample.t, summary.final_time, "robot {i}");
                continue;
            }
            let off = (sample.position - position).norm();
            assert!(off <= 1e-12, "robot {i} at t = {t}: {off} from the step");
        }
        // Parked at its located convergence: the event's point, within
        // the tolerance of its target, not where its step ended.
        let converged = uniform
            .events
            .iter()
            .find(|e| e.sample.robot == Some(i) && e.kind == EventKind::Converged)
            .expect("a convergence event");
        assert_eq!(converged.t(), robot.result.outcome.t());
        assert_eq!(
            converged.sample.position, robot.result.final_position,
            "robot {i}"
        );
        let target = [Vec2::new(10.0, 0.0), Vec2::new(0.0, 0.2)][i];
        let distance = (robot.result.final_position - target).norm();
        assert!((distance - 1e-3).abs() < 1e-9, "robot {i}: {distance}");
        // The step rows hold the same point after it (the last robot's
        // row at its convergence is the run's end).
        let after = rows.iter().filter(|(t, _)| *t >= robot.result.outcome.t());
        assert!(
            after.clone().count() > 0,
            "robot {i}: no row after its stop"
        );
        assert!(after
            .into_iter()
            .all(|(_, p)| *p == robot.result.final_position));
    }
}

#[test]
fn dopri5_uniform_samples_of_a_fleet_follow_a_fine_rk4_to_1e_6() {
    let dopri5 = head_on("solver dopri5 { rtol = 1e-10  atol = 1e-12  t_max = 30 }");
    let (summary, uniform, plain, _) = sampled(&dopri5, 0.5);
    check_stream(&summary, &uniform, &plain);
    let mut fine = Recorder::default();
    simulate(&head_on("solver rk4 { dt = 0.005  t_max = 30 }"), &mut fine);
    for i in 0..2 {
        let (rows, samples) = (positions_of(&fine, i), samples_of(&uniform, i));
        // t = 0, 0.5, …, 30: the final time is on the grid, sent once.
        assert_eq!(samples.len(), 61, "robot {i}");
        for sample in samples {
            let (t, position) = rows[(sample.t / 0.005).round() as usize];
            assert!((t - sample.t).abs() < 1e-9);
            let off = (sample.position - position).norm();
            assert!(off < 1e-6, "robot {i} at t = {t}: {off} from the fine rk4");
        }
    }
    // The robots met on the way: the samples are not free-space ones.
    let met = uniform
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::EnteredSensingZone { .. }));
    assert!(met);
}

#[test]
fn collided_robots_hold_their_contact_in_later_uniform_samples() {
    let scenario = under_a_falling_circle("solver rk4 { dt = 0.01  t_max = 60 }");
    let (summary, uniform, plain, steps) = sampled(&scenario, 0.25);
    check_stream(&summary, &uniform, &plain);
    for (i, robot) in summary.robots.iter().enumerate() {
        // At the steps too, the final state is the last sample.
        let last = positions_of(&steps, i).pop().expect("samples");
        assert_eq!(last, (summary.final_time, robot.result.final_position));
        let Outcome::Collision { position, .. } = robot.result.outcome else {
            panic!("robot {i}: {}", robot.result.outcome);
        };
        assert_eq!(robot.result.final_position, position, "robot {i}");
    }
    // The run ends where the last robot's collision was located, inside
    // its rk4 step, and that robot's final state comes after the event.
    let last_hit = summary.robots[1].result.outcome.t();
    assert_eq!(summary.final_time, last_hit);
    assert!((last_hit / 0.01).fract() > 1e-6, "t = {last_hit}");
    let b: Vec<_> = uniform.stream.iter().filter(|s| s.0 == 1).collect();
    assert_eq!(
        b[b.len() - 2..],
        [&(1, last_hit, true), &(1, last_hit, false)]
    );
    // Robot a is hit first; its samples while b runs on hold its contact
    // (`check_stream`), and there are some.
    let later = samples_of(&uniform, 0)
        .into_iter()
        .filter(|s| s.t > summary.robots[0].result.outcome.t())
        .count();
    assert!(later > 4, "{later} samples after robot a's collision");
}

/// Khatib's `U` of robot `i` at `x` with the other robot at `other`, as
/// `fleet_laws.rs` writes its field (`η = 1`, `ρ0 = d_max = 1`, `ρ = 0.6`).
fn scalar_apf_potential(x: Vec2, other: Vec2, e: Vec2, k: f64) -> f64 {
    let gap = (x - other).norm() - 0.6;
    let attraction = 0.5 * k * (x - e).norm_squared();
    match gap < 1.0 {
        true => attraction + 0.5 * (1.0 / gap - 1.0).powi(2),
        false => attraction,
    }
}

#[test]
fn the_fleet_audit_watches_each_laws_own_potential() {
    let law = |law: &str| {
        head_on(&format!(
            "law {law}\n  solver rk4 {{ dt = 0.01  t_max = 60 }}"
        ))
    };
    let mut steps = Recorder::default();
    let apf = simulate(&law("apf {}"), &mut steps);
    assert_eq!(
        apf.result.audit.potential,
        Potential::ApfPotentialMovingObstacles
    );
    let (targets, gains) = ([Vec2::new(10.0, 0.0), Vec2::new(0.0, 0.2)], [0.1, 0.08]);
    let (a, b) = (positions_of(&steps, 0), positions_of(&steps, 1));
    for (i, robot) in apf.robots.iter().enumerate() {
        assert_eq!(
            robot.result.audit.potential,
            Potential::ApfPotentialMovingObstacles
        );
        let (own, other) = if i == 0 { (&a, &b) } else { (&b, &a) };
        let u: Vec<f64> = own
            .iter()
            .zip(other)
            .map(|((_, x), (_, y))| scalar_apf_potential(*x, *y, targets[i], gains[i]))
            .collect();
        let rises: Vec<f64> = u
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|&rise| rise > 1e-9)
            .collect();
        // U rises as the other robot closes in: information, not a promise
        // broken.
        assert!(!rises.is_empty(), "robot {i}: U never rose");
        assert_eq!(robot.result.audit.rises, rises.len() as u64, "robot {i}");
        let largest = rises.iter().copied().fold(0.0, f64::max);
        let reported = robot
            .result
            .audit
            .largest_rise
            .as_ref()
            .expect("a rise")
            .amount;
        assert!(
            (reported - largest).abs() < 1e-9 * largest,
            "robot {i}: {reported} vs {largest}"
        );
    }
    assert!(apf.to_string().contains("U rose on"), "{apf}");
    assert!(apf
        .to_string()
        .contains("allowed, the law does not promise it falls"));
    let navigation = simulate(&law("navigation {}"), &mut ());
    assert_eq!(
        navigation.result.audit.potential,
        Potential::NavigationFunctionMovingObstacles
    );
    assert!(navigation.to_string().contains("φ "), "{navigation}");
    for unpromised in ["paper {}", "cbf {}"] {
        let summary = simulate(&law(unpromised), &mut ());
        assert_eq!(
            summary.result.audit.potential,
            Potential::LyapunovUnpromised,
            "{unpromised}"
        );
    }
}

#[test]
fn a_fleet_robot_leaving_the_world_disk_collides_with_it_and_the_others_run_on() {
    // The world disk through the workspace's corners: centre (5, 2),
    // radius √29. Robot "out" heads for a target beyond it, with rk4
    // steps long enough to jump out.
    let scenario = compiled(
        r#"scenario "leaves_disk" {
          workspace { min = (0, 0)  max = (10, 4) }
          d_max = 0.5
          law navigation {}
          robot point_mass "out" { start = (5, 3)  radius = 0.2  speed = 3  target { center = (12, 6) } }
          robot point_mass "stay" { start = (1, 0.5)  radius = 0.2  target { center = (4, 0.5) } }
          solver rk4 { dt = 0.5  t_max = 100 }
        }"#,
    );
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    let Outcome::Collision {
        obstacle,
        t,
        position,
        part: navsim::solver::Part::Tip,
    } = &summary.robots[0].result.outcome
    else {
        panic!("{}", summary.robots[0].result.outcome);
    };
    assert_eq!(obstacle.kind, ObstacleKind::WorkspaceDisk);
    let event = recorder
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Collision { .. }))
        .expect("a collision event");
    assert_eq!((event.sample.robot, event.t()), (Some(0), *t));
    // Located within its step (not at a step's end), still inside the
    // disk: the last instant whose rk4 stages all lie inside it too.
    assert!((t / 0.5).fract() > 1e-6, "t = {t}");
    let inside = 29f64.sqrt() - (position - Vec2::new(5.0, 2.0)).norm();
    assert!(
        inside > 0.0 && inside < 0.5,
        "{inside} inside the disk's edge"
    );
    assert_eq!(summary.robots[0].result.final_position, *position);
    let stay = &summary.robots[1];
    assert!(
        stay.result.outcome.is_converged(),
        "{}",
        stay.result.outcome
    );
    assert!(stay.result.outcome.t() > *t + 10.0);
}

/// Samples at the steps and `n` inside each, as `plot` asks for dopri5.
#[derive(Default)]
struct Within {
    samples: Vec<Sample>,
}

impl Observer for Within {
    fn sampling(&self) -> Sampling {
        Sampling::StepsAndWithin(3)
    }
    fn step(&mut self, sample: &Sample) {
        self.samples.push(*sample);
    }
}

/// Robot `i`'s position at `t` on `rows` (a fine rk4), linear between
/// its steps.
fn on_rows(rows: &[(f64, Vec2)], t: f64) -> Vec2 {
    let n = rows
        .partition_point(|(s, _)| *s <= t)
        .clamp(1, rows.len() - 1);
    let ((t0, p0), (t1, p1)) = (rows[n - 1], rows[n]);
    p0 + (p1 - p0) * ((t - t0) / (t1 - t0))
}

#[test]
fn a_dopri5_fleet_sends_three_samples_inside_each_step_on_its_dense_output() {
    let scenario = head_on("solver dopri5 { rtol = 1e-8  atol = 1e-10  t_max = 30 }");
    let mut within = Within::default();
    let summary = simulate(&scenario, &mut within);
    let mut steps = Recorder::default();
    let plain = simulate(&scenario, &mut steps);
    assert_eq!(
        summary.stats, plain.stats,
        "sampling is not counted as work"
    );
    let mut fine = Recorder::default();
    simulate(&head_on("solver rk4 { dt = 0.001  t_max = 30 }"), &mut fine);
    let mut off_the_chord: f64 = 0.0;
    for i in 0..2 {
        let at_steps = positions_of(&steps, i);
        let samples: Vec<&Sample> = within
            .samples
            .iter()
            .filter(|s| s.robot == Some(i))
            .collect();
        // Every accepted step: its end, and three samples inside it.
        assert_eq!(at_steps.len() as u64, summary.stats.steps + 1, "robot {i}");
        assert_eq!(samples.len(), 4 * at_steps.len() - 3, "robot {i}");
        let fine_rows = positions_of(&fine, i);
        for (step, chunk) in at_steps.windows(2).zip(samples.chunks(4)) {
            let [(t0, p0), (t1, p1)] = [step[0], step[1]];
            assert_eq!(
                (chunk[0].t, chunk[0].position),
                (t0, p0),
                "robot {i}: the step"
            );
            for (k, sample) in chunk[1..].iter().enumerate() {
                let t = t0 + (t1 - t0) * (k + 1) as f64 / 4.0;
                assert_eq!(sample.t, t, "robot {i}: evenly spaced");
                let off = (sample.position - on_rows(&fine_rows, t)).norm();
                assert!(off < 1e-6, "robot {i} at t = {t}: {off} from the fine rk4");
                let chord = p0 + (p1 - p0) * ((t - t0) / (t1 - t0));
                off_the_chord = off_the_chord.max((sample.position - chord).norm());
            }
        }
        let last = samples.last().expect("samples");
        assert_eq!(
            last.t, summary.final_time,
            "robot {i}: the final state last"
        );
    }
    // The robots bent round each other: the chords would have missed.
    assert!(off_the_chord > 1e-4, "{off_the_chord} off the chords");
}
