//! Whole runs: accuracy of the integrators, events, outcomes.

use navsim::model::Vec2;
use navsim::solver::{simulate, EventKind, Outcome, Recorder};

use super::scenarios::*;

/// The position at exactly time `t` (a grid time of the run).
fn position_at(recorder: &Recorder, t: f64) -> Vec2 {
    recorder
        .samples
        .iter()
        .find(|s| s.t == t)
        .map(|s| s.position)
        .unwrap_or_else(|| panic!("no sample at t = {t}"))
}

/// A robot that starts inside an obstacle's sensing zone, where the law is
/// smooth. (Across a zone boundary `α_l = 1 − D_l` has a kink, and where
/// `β_l` switches the field jumps: there no fixed-step scheme keeps its
/// order, see docs/engine.md.)
fn inside_a_zone(solver: navsim::model::SolverSettings) -> navsim::model::Scenario {
    let mut obstacle = ellipse(v(10.0, 10.0), 3.0, 3.0);
    obstacle.d_max = Some(2.0);
    point_mass(v(6.0, 12.0), v(25.0, 25.0), vec![obstacle], solver)
}

#[test]
fn rk4_is_fourth_order_with_obstacles() {
    // Binary step sizes, so t = 1 is on every grid exactly.
    let at = 1.0;
    let positions: Vec<Vec2> = [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0]
        .iter()
        .map(|&dt| {
            let mut recorder = Recorder::default();
            simulate(&inside_a_zone(rk4(dt, at, 1e-3)), &mut recorder);
            assert!(recorder.events.is_empty(), "{:?}", recorder.events);
            assert!(recorder.samples.iter().all(|s| s.epsilon.abs() > 0.05));
            position_at(&recorder, at)
        })
        .collect();
    let coarse = (positions[0] - positions[1]).norm();
    let fine = (positions[1] - positions[2]).norm();
    let ratio = coarse / fine;
    assert!(
        (14.0..18.5).contains(&ratio),
        "error ratio {ratio} ({coarse:e} / {fine:e})"
    );
}

#[test]
fn dopri5_and_rk4_agree_on_a_field_of_obstacles() {
    let fine = simulate(&fig1_like(rk4(0.01, 400.0, 1e-3)), &mut ());
    let adaptive = simulate(&fig1_like(dopri5(1e-10, 1e-12, 400.0, 1e-3)), &mut ());
    assert!(fine.result.outcome.is_converged() && adaptive.result.outcome.is_converged());
    let gap = (fine.result.final_position - adaptive.result.final_position).norm();
    assert!(gap < 1e-5, "{gap:e}");
    assert!(
        adaptive.stats.steps * 20 < fine.stats.steps,
        "{:?}",
        adaptive.stats
    );
}

/// A wall between the robot and a target just behind it: going round means
/// first moving away from the target, which `dL/dt ≤ 0` forbids.
fn trap(start: Vec2, solver: navsim::model::SolverSettings) -> navsim::model::Scenario {
    point_mass(
        start,
        v(0.0, 3.0),
        vec![ellipse(v(0.0, 0.0), 10.0, 1.0)],
        solver,
    )
}

#[test]
fn a_trap_ends_at_the_wall_never_converged() {
    for solver in [rk4(0.01, 400.0, 1e-3), dopri5(1e-8, 1e-10, 400.0, 1e-3)] {
        for start in [v(0.0, -3.0), v(0.5, -3.0), v(-2.0, -3.0)] {
            let mut recorder = Recorder::default();
            let summary = simulate(&trap(start, solver.clone()), &mut recorder);
            let position = match summary.result.outcome {
                Outcome::Collision { position, .. } | Outcome::Stalled { position, .. } => position,
                other => panic!("{start}: {other:?}"),
            };
            // The place reported is on the wall's near face, within the
            // reach of a robot that never moved away from the target.
            assert!((position.y + 1.0).abs() < 0.05, "{position}");
            assert!((position - v(0.0, 3.0)).norm() <= (start - v(0.0, 3.0)).norm());
            assert!(
                summary
                    .result
                    .clearance
                    .as_ref()
                    .is_some_and(|c| c.min_r < 1e-6),
                "{:?}",
                summary.result.clearance
            );
            let last = recorder.events.last().map(|e| e.kind);
            assert!(
                matches!(last, Some(EventKind::Collision { .. })),
                "{last:?}"
            );
            assert!(summary.result.audit.monotonic);
        }
    }
}

#[test]
fn rk4_and_dopri5_locate_the_trap_collision_alike() {
    let times: Vec<f64> = [rk4(0.01, 100.0, 1e-3), dopri5(1e-10, 1e-12, 100.0, 1e-3)]
        .into_iter()
        .map(|solver| {
            match simulate(&trap(v(0.5, -3.0), solver), &mut ())
                .result
                .outcome
            {
                Outcome::Collision { t, .. } => t,
                other => panic!("{other:?}"),
            }
        })
        .collect();
    assert!((times[0] - times[1]).abs() < 1e-6, "{times:?}");
}

#[test]
fn zone_events_come_in_pairs_in_time_order() {
    let mut recorder = Recorder::default();
    simulate(&fig1_like(rk4(0.01, 400.0, 1e-3)), &mut recorder);
    let times: Vec<f64> = recorder.events.iter().map(|e| e.t()).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
    let entries = recorder
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::EnteredSensingZone { .. }))
        .count();
    let exits = recorder
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::LeftSensingZone { .. }))
        .count();
    assert_eq!(entries, 3);
    assert_eq!(exits, 3);
    // Each zone event lies on its zone's boundary: D_l = 1 to the located precision.
    let scenario = fig1_like(rk4(0.01, 400.0, 1e-3));
    let field = navsim::dynamics::ObstacleField::new(&scenario.obstacles, 0.0, scenario.d_max);
    for event in &recorder.events {
        if let EventKind::EnteredSensingZone {
            obstacle: navsim::dynamics::ObstacleId::Ellipse(l),
        }
        | EventKind::LeftSensingZone {
            obstacle: navsim::dynamics::ObstacleId::Ellipse(l),
        } = event.kind
        {
            let probe = field.probe(l, event.position(), scenario.target.center);
            assert!(
                probe.zone.abs() < 1e-8,
                "{:?}: D − 1 = {}",
                event.kind,
                probe.zone
            );
        }
    }
}

#[test]
fn the_stall_watch_reports_the_place_and_the_obstacle_holding_the_robot() {
    use navsim::solver::{simulate_with, Limits};
    // Demanding 99 % progress per free-space time constant (free space gives
    // 63 %) flags the first window that ends inside a sensing zone.
    let strict = Limits {
        stall_progress: 0.99,
        ..Limits::default()
    };
    // The target lies in the sensing zone of an obstacle next to it.
    let mut obstacle = ellipse(v(25.0, 22.0), 1.0, 1.0);
    obstacle.d_max = Some(2.5);
    let scenario = point_mass(
        v(5.0, 5.0),
        v(25.0, 25.0),
        vec![obstacle],
        rk4(0.01, 400.0, 1e-3),
    );
    let summary = simulate_with(&scenario, &strict, &mut ());
    let Outcome::Stalled {
        position,
        obstacle,
        t,
    } = summary.result.outcome
    else {
        panic!("{:?}", summary.result.outcome);
    };
    let obstacle = obstacle.expect("held by the ellipse");
    assert_eq!((obstacle.index, obstacle.name.as_str()), (Some(0), "#0"));
    let probe = navsim::dynamics::ObstacleField::new(&scenario.obstacles, 0.0, scenario.d_max)
        .probe(0, position, scenario.target.center);
    assert!(probe.zone < 0.0, "stalled outside the zone at {position}");
    // Windows are one time constant ‖x(0) − e‖/|v0| long; the first two end
    // before the robot reaches the zone.
    let time_constant = (v(5.0, 5.0) - v(25.0, 25.0)).norm();
    assert!(
        t >= 2.0 * time_constant && t < 3.0 * time_constant + 0.05,
        "t = {t}"
    );
    // With the default limits the same scenario converges.
    assert!(simulate(&scenario, &mut ()).result.outcome.is_converged());
}

#[test]
fn a_step_limit_says_what_to_change_and_a_timeout_suggests_t_max() {
    use navsim::solver::{simulate_with, Limits, NumericalIssue};
    let few_steps = Limits {
        max_steps: 1000,
        ..Limits::default()
    };
    let scenario = point_mass(v(5.0, 5.0), v(25.0, 25.0), vec![], rk4(0.001, 400.0, 1e-3));
    let summary = simulate_with(&scenario, &few_steps, &mut ());
    assert!(
        matches!(
            summary.result.outcome,
            Outcome::NumericalError {
                reason: NumericalIssue::StepLimit,
                ..
            }
        ),
        "{:?}",
        summary.result.outcome
    );
    let note = summary.note().expect("a note");
    assert_eq!(
        note,
        "rk4 needs t_max / dt = 400000 steps: raise `dt` or lower `t_max`"
    );
    assert!(summary
        .to_string()
        .contains(&format!("note            {note}")));
    let short = point_mass(v(5.0, 5.0), v(25.0, 25.0), vec![], rk4(0.01, 2.0, 1e-3));
    let summary = simulate(&short, &mut ());
    assert!(
        matches!(summary.result.outcome, Outcome::Timeout { .. }),
        "{:?}",
        summary.result.outcome
    );
    assert_eq!(
        summary.note().as_deref(),
        Some("raise `t_max` (now 2) to let the run go on")
    );
    assert!(summary
        .result
        .outcome
        .to_string()
        .starts_with("timeout at t = 2 (t_max), "));
}

#[test]
fn uniform_sampling_changes_what_observers_see_not_the_run() {
    use navsim::solver::{Observer, Sample, Sampling};
    /// Records sample times, asking for uniform ones.
    struct Every(f64, Vec<f64>);
    impl Observer for Every {
        fn sampling(&self) -> Sampling {
            Sampling::Uniform(self.0)
        }
        fn step(&mut self, sample: &Sample) {
            self.1.push(sample.t);
        }
    }
    for solver in [rk4(0.01, 400.0, 1e-3), dopri5(1e-8, 1e-10, 400.0, 1e-3)] {
        let scenario = point_mass(
            v(5.0, 5.0),
            v(25.0, 25.0),
            vec![ellipse(v(15.0, 15.0), 3.5, 2.0)],
            solver,
        );
        let mut every = Every(0.25, Vec::new());
        let sampled = simulate(&scenario, &mut every);
        let plain = simulate(&scenario, &mut Recorder::default());
        assert_eq!(
            sampled.stats, plain.stats,
            "sampling is not counted as work"
        );
        assert_eq!(sampled.result.outcome, plain.result.outcome);
        let (last, grid) = every.1.split_last().expect("samples");
        for (k, t) in grid.iter().enumerate() {
            assert_eq!(*t, 0.25 * k as f64, "sample {k}");
        }
        assert_eq!(*last, plain.final_time, "the final state ends the samples");
    }
}
