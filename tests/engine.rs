//! The simulation engine: control law, integrators, events, outcomes, audit.

#[path = "engine/scenarios.rs"]
mod scenarios;

use navsim::solver::{simulate, EventKind, Outcome, Recorder};
use scenarios::*;

/// `x(t) = e + (x0 − e) exp(−|v0| t / ‖x0 − e‖)`, the obstacle-free solution.
fn free_space_error(
    recorder: &Recorder,
    start: navsim::model::Vec2,
    target: navsim::model::Vec2,
) -> f64 {
    let d0 = (start - target).norm();
    recorder
        .samples
        .iter()
        .map(|s| {
            let exact = target + (start - target) * (-s.t / d0).exp();
            (s.position - exact).norm()
        })
        .fold(0.0, f64::max)
}

#[test]
fn rk4_matches_the_exact_obstacle_free_solution() {
    let (start, target) = (v(1.0, -2.0), v(4.0, 2.0));
    let scenario = point_mass(start, target, vec![], rk4(0.01, 100.0, 1e-6));
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(
        summary.result.outcome.is_converged(),
        "{:?}",
        summary.result.outcome
    );
    assert!(recorder.samples.len() > 1000);
    let error = free_space_error(&recorder, start, target);
    assert!(error < 1e-8, "max error {error:e}");
}

#[test]
fn dopri5_matches_the_exact_obstacle_free_solution() {
    let (start, target) = (v(1.0, -2.0), v(4.0, 2.0));
    let scenario = point_mass(start, target, vec![], dopri5(1e-10, 1e-12, 100.0, 1e-6));
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(
        summary.result.outcome.is_converged(),
        "{:?}",
        summary.result.outcome
    );
    let error = free_space_error(&recorder, start, target);
    assert!(error < 1e-8, "max error {error:e}");
}

#[test]
fn convergence_is_located_within_the_step() {
    let scenario = fig1_like(rk4(0.01, 400.0, 1e-3));
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    let Outcome::Converged { t } = summary.result.outcome else {
        panic!("{:?}", summary.result.outcome);
    };
    // The crossing is located to 1e-9 in time, and the speed there is
    // about 1e-3 / 28, so the distance matches the tolerance closely.
    assert!(
        (summary.result.final_distance - 1e-3).abs() < 1e-11,
        "{}",
        summary.result.final_distance
    );
    assert_eq!(summary.final_time, t);
    assert!((t / 0.01).fract() > 1e-6, "t = {t} fell on the grid");
    let converged: Vec<_> = recorder
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Converged)
        .collect();
    assert_eq!(converged.len(), 1);
    assert!(summary.result.clearance.is_some());
    assert!(summary.result.audit.monotonic, "{:?}", summary.result.audit);
}

#[test]
fn arm_joint_space_follows_the_cartesian_law_without_its_link_obstacle() {
    use navsim::dynamics::{PointMassSystem, RpArmSystem};
    use navsim::model::Robot;
    use navsim::solver::{simulate_system, Limits};
    let (start, target) = (v(4.3, 8.4), v(-9.3, -1.9));
    let arm_scenario = rp_arm(start, target, 2.0, rk4(0.01, 80.0, 1e-3));
    let Robot::RpArm(arm) = &arm_scenario.robot else {
        unreachable!()
    };
    let arm = RpArmSystem::new(arm, &arm_scenario).without_link_obstacle();
    let mut joint_run = Recorder::default();
    simulate_system(&arm, &arm_scenario, &Limits::default(), &mut joint_run);
    let cartesian_scenario = point_mass(start, target, vec![], rk4(0.01, 80.0, 1e-3));
    let Robot::PointMass(robot) = &cartesian_scenario.robot else {
        unreachable!()
    };
    let point = PointMassSystem::new(robot, &cartesian_scenario);
    let mut cartesian_run = Recorder::default();
    simulate_system(
        &point,
        &cartesian_scenario,
        &Limits::default(),
        &mut cartesian_run,
    );
    assert_eq!(joint_run.samples.len(), cartesian_run.samples.len());
    for (a, b) in joint_run.samples.iter().zip(&cartesian_run.samples) {
        assert_eq!(a.t, b.t);
        assert!(
            (a.position - b.position).norm() < 1e-8,
            "t = {}: {} vs {}",
            a.t,
            a.position,
            b.position
        );
    }
}

#[path = "engine/law.rs"]
mod law;

#[path = "engine/laws.rs"]
mod laws;

#[path = "engine/cbf.rs"]
mod cbf;

#[path = "engine/runs.rs"]
mod runs;

#[path = "engine/examples.rs"]
mod examples;

#[path = "engine/cli.rs"]
mod cli;

#[path = "engine/shortest_path.rs"]
mod shortest_path;

#[path = "engine/shortest_path_walls.rs"]
mod shortest_path_walls;

#[path = "engine/walls.rs"]
mod walls;

#[path = "engine/arm_moving.rs"]
mod arm_moving;

#[path = "engine/arm_walls.rs"]
mod arm_walls;
#[path = "engine/fleet.rs"]
mod fleet;

#[path = "engine/fleet_laws.rs"]
mod fleet_laws;

#[path = "engine/fleet_stops.rs"]
mod fleet_stops;

#[path = "engine/fleet_samples.rs"]
mod fleet_samples;

#[path = "engine/moving.rs"]
mod moving;

#[path = "engine/moving_rate.rs"]
mod moving_rate;

#[path = "engine/stream.rs"]
mod stream;
