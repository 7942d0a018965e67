//! Several robots in one scenario: a two-robot run against an independent
//! scalar rk4 of the formulas of `dynamics/fleet.rs`, rk4 against dopri5,
//! a robot–robot collision located in time, and per-robot outcomes.

use super::scenarios::compiled;
use navsim::model::{Scenario, Vec2};
use navsim::solver::{
    simulate, EventKind, ObstacleKind, ObstacleRef, Outcome, Part, Recorder, Summary,
};

/// Two robots nearly head-on (b is 0.2 off a's line), radius 0.3 each.
pub(super) fn head_on(solver: &str) -> Scenario {
    compiled(&format!(
        r#"scenario "head_on" {{
          d_max = 1
          robot point_mass "a" {{ start = (0, 0)  radius = 0.3  target {{ center = (10, 0) }} }}
          robot point_mass "b" {{ start = (10, 0.2)  radius = 0.3  speed = 0.8  target {{ center = (0, 0.2) }} }}
          {solver}
        }}"#
    ))
}

/// The velocity of robot `i` of the two by the paper's formulas, written
/// out on scalars: `R = d²/ρ² − 1`, `D = d²/(ρ + d_max)²`, `β` from
/// `f = (x_i − x_j) × (e_i − x_i)`, `S = (1 − D) β / R` inside the zone,
/// `u = k [(g_x − g_y S), (g_y + g_x S)] / √(1 + S²)`.
fn scalar_velocity(x: [f64; 2], other: [f64; 2], e: [f64; 2], k: f64) -> [f64; 2] {
    let (rho, d_max) = (0.6, 1.0);
    let (dx, dy) = (x[0] - other[0], x[1] - other[1]);
    let (gx, gy) = (e[0] - x[0], e[1] - x[1]);
    let d2 = dx * dx + dy * dy;
    let zone = d2 / ((rho + d_max) * (rho + d_max));
    let s = if zone < 1.0 {
        let r = d2 / (rho * rho) - 1.0;
        let f = dx * gy - dy * gx;
        let beta = if f <= 0.0 { 1.0 } else { -1.0 };
        (1.0 - zone) * beta / r
    } else {
        0.0
    };
    let scale = k / (1.0 + s * s).sqrt();
    [scale * (gx - gy * s), scale * (gy + gx * s)]
}

/// The two robots by the classical rk4 on a flat `[xa, ya, xb, yb]`.
fn scalar_rk4(steps: usize, dt: f64) -> Vec<[f64; 4]> {
    let (ea, eb) = ([10.0, 0.0], [0.0, 0.2]);
    let ka = 1.0 / 10.0;
    let kb = 0.8 / 10.0;
    let f = |y: [f64; 4]| {
        let a = scalar_velocity([y[0], y[1]], [y[2], y[3]], ea, ka);
        let b = scalar_velocity([y[2], y[3]], [y[0], y[1]], eb, kb);
        [a[0], a[1], b[0], b[1]]
    };
    classical_rk4([0.0, 0.0, 10.0, 0.2], steps, dt, f)
}

/// The classical rk4 of `ẏ = f(y)` from `y` on a flat state, every step.
pub(super) fn classical_rk4(
    mut y: [f64; 4],
    steps: usize,
    dt: f64,
    f: impl Fn([f64; 4]) -> [f64; 4],
) -> Vec<[f64; 4]> {
    let add = |y: [f64; 4], k: [f64; 4], h: f64| std::array::from_fn(|n| y[n] + h * k[n]);
    let mut path = vec![y];
    for _ in 0..steps {
        let k1 = f(y);
        let k2 = f(add(y, k1, dt / 2.0));
        let k3 = f(add(y, k2, dt / 2.0));
        let k4 = f(add(y, k3, dt));
        y = std::array::from_fn(|n| y[n] + dt / 6.0 * (k1[n] + 2.0 * k2[n] + 2.0 * k3[n] + k4[n]));
        path.push(y);
    }
    path
}

/// Each robot's samples at the accepted steps, in time order.
pub(super) fn positions_of(recorder: &Recorder, robot: usize) -> Vec<(f64, Vec2)> {
    let mut seen: Vec<(f64, Vec2)> = recorder
        .samples
        .iter()
        .filter(|s| s.robot == Some(robot))
        .map(|s| (s.t, s.position))
        .collect();
    seen.dedup_by(|a, b| a.0 == b.0);
    seen
}

#[test]
fn two_robots_follow_the_formulas_to_1e_6() {
    let scenario = head_on("solver rk4 { dt = 0.01  t_max = 60 }");
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    let reference = scalar_rk4(6000, 0.01);
    let (a, b) = (positions_of(&recorder, 0), positions_of(&recorder, 1));
    assert!(a.len() > 1000, "{} samples", a.len());
    let mut worst: f64 = 0.0;
    let mut closest = f64::INFINITY;
    for (n, ((t, pa), (_, pb))) in a.iter().zip(&b).enumerate() {
        // Converged robots park: compare while both still move.
        if summary.robots.iter().any(|r| r.result.outcome.t() < *t) {
            break;
        }
        let y = reference[n];
        assert!((t - n as f64 * 0.01).abs() < 1e-9);
        worst = worst.max((pa - Vec2::new(y[0], y[1])).norm());
        worst = worst.max((pb - Vec2::new(y[2], y[3])).norm());
        closest = closest.min((pa - pb).norm());
    }
    assert!(worst < 1e-6, "the fleet is {worst} from the scalar rk4");
    // The robots did meet: their sensing zones overlapped on the way.
    assert!(closest < 1.6, "closest approach {closest}");
    assert!(closest > 0.6, "the disks touched: {closest}");
}

fn arrival_times(summary: &Summary) -> Vec<f64> {
    summary
        .robots
        .iter()
        .map(|r| r.result.outcome.t())
        .collect()
}

/// The run of `scenario(solver)` with rk4 (dt 0.005) and with dopri5
/// (rtol 1e-10), each with its recorded events, up to `t_max`.
fn under_both_integrators(
    scenario: impl Fn(&str) -> Scenario,
    t_max: f64,
) -> ((Summary, Recorder), (Summary, Recorder)) {
    let run = |solver: String| {
        let mut events = Recorder::default();
        let summary = simulate(&scenario(&solver), &mut events);
        (summary, events)
    };
    (
        run(format!("solver rk4 {{ dt = 0.005  t_max = {t_max} }}")),
        run(format!(
            "solver dopri5 {{ rtol = 1e-10  atol = 1e-12  t_max = {t_max} }}"
        )),
    )
}

#[test]
fn rk4_and_dopri5_agree_on_the_fleet_to_1e_5() {
    let ((rk4, rk4_events), (dopri5, dopri5_events)) = under_both_integrators(head_on, 200.0);
    // Each robot enters the other's sensing zone at one located instant.
    let zone_entries = |recorder: &Recorder| -> Vec<(Option<usize>, f64)> {
        recorder
            .events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::EnteredSensingZone { .. }))
            .map(|e| (e.sample.robot, e.t()))
            .collect()
    };
    let (a, b) = (zone_entries(&rk4_events), zone_entries(&dopri5_events));
    assert_eq!(a.len(), 2, "{a:?}");
    for ((robot_a, ta), (robot_b, tb)) in a.iter().zip(&b) {
        assert_eq!(robot_a, robot_b);
        assert!((ta - tb).abs() < 1e-5, "zone entered at {ta} and {tb}");
    }
    assert!(rk4.result.outcome.is_converged(), "{}", rk4.result.outcome);
    assert!(
        dopri5.result.outcome.is_converged(),
        "{}",
        dopri5.result.outcome
    );
    for (a, b) in arrival_times(&rk4).iter().zip(arrival_times(&dopri5)) {
        assert!((a - b).abs() < 1e-5, "converged at {a} and {b}");
    }
    for (a, b) in rk4.robots.iter().zip(&dopri5.robots) {
        let (ta, tb) = (
            a.result.time_to_target.expect("a"),
            b.result.time_to_target.expect("b"),
        );
        assert!((ta - tb).abs() < 1e-5, "{ta} vs {tb}");
    }
}

#[test]
fn four_robots_swapping_corners_collide_pairwise_located_in_time() {
    let source = std::fs::read_to_string("examples/robots/swap4.nav").expect("the example");
    let scenario = compiled(&source);
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert_eq!(summary.robots.len(), 4);
    assert!(!summary.result.outcome.is_converged());
    for i in 0..4 {
        let (obstacle, t, position) = collision_of(&summary, &recorder, i);
        assert_eq!(obstacle.kind, ObstacleKind::Robot);
        let j = obstacle.index.expect("an index");
        // The pair hit each other at one located instant: the last one at
        // which the state and every rk4 stage after it are free (the
        // engine's collision rule), so the disks are apart by less than a
        // half step at the two robots' relative speed (≤ 2 |v0| = 2).
        let (_, other_t, other) = collision_of(&summary, &recorder, j);
        assert_eq!(t, other_t);
        let gap = (position - other).norm() - 0.8;
        assert!(
            gap > 0.0 && gap < 2.0 * 0.01 / 2.0,
            "robots {i} and {j} are {gap} apart at contact"
        );
    }
}

/// The chords between robot `i`'s samples at the steps, which end at its
/// final state.
fn chords_of(recorder: &Recorder, i: usize) -> f64 {
    let rows = positions_of(recorder, i);
    rows.windows(2).map(|w| (w[1].1 - w[0].1).norm()).sum()
}

#[test]
fn a_collided_robots_path_runs_to_its_contact() {
    let source = std::fs::read_to_string("examples/robots/swap4.nav").expect("the example");
    let swap4 = compiled(&source);
    let falling = under_a_falling_circle("solver rk4 { dt = 0.01  t_max = 60 }");
    for scenario in [swap4, falling] {
        let mut recorder = Recorder::default();
        let summary = simulate(&scenario, &mut recorder);
        for (i, robot) in summary.robots.iter().enumerate() {
            let Outcome::Collision { position, .. } = robot.result.outcome else {
                panic!("robot {i}: {}", robot.result.outcome);
            };
            // The last step's stretch up to the located contact counts,
            // as the single robot's: the length is the chords' between
            // the accepted steps, and the contact.
            let chords = chords_of(&recorder, i);
            let length = robot.result.path_length;
            assert!(
                (length - chords).abs() < 1e-12 * chords,
                "robot {i}: {length} vs {chords}"
            );
            let last_step = positions_of(&recorder, i)
                .into_iter()
                .rev()
                .find(|(_, p)| *p != position)
                .expect("a step before the contact");
            assert!(
                (position - last_step.1).norm() > 1e-6,
                "robot {i}: no last stretch"
            );
        }
    }
}

/// Robot `i`'s collision: what it hit, when and where; its collision event
/// comes at that very instant.
fn collision_of(summary: &Summary, recorder: &Recorder, i: usize) -> (ObstacleRef, f64, Vec2) {
    let Outcome::Collision {
        obstacle,
        t,
        position,
        part: Part::Tip,
    } = &summary.robots[i].result.outcome
    else {
        panic!("robot {i}: {}", summary.robots[i].result.outcome);
    };
    let event = recorder
        .events
        .iter()
        .find(|e| e.sample.robot == Some(i) && matches!(e.kind, EventKind::Collision { .. }))
        .expect("a collision event");
    assert_eq!(event.t(), *t);
    (obstacle.clone(), *t, *position)
}

#[test]
fn each_robot_has_its_own_outcome_and_the_run_converges_only_if_all_do() {
    let scenario = compiled(
        r#"scenario "apart" {
          d_max = 1
          robot point_mass "near" { start = (0, 0)  radius = 0.3  target { center = (2, 0) } }
          robot point_mass "far" { start = (0, 5)  radius = 0.3  speed = 0.01  target { center = (40, 5) } }
          solver rk4 { dt = 0.01  t_max = 30 }
        }"#,
    );
    let summary = simulate(&scenario, &mut ());
    let labels: Vec<&str> = summary.robots.iter().map(|r| r.label.as_str()).collect();
    assert_eq!(labels, ["near", "far"]);
    assert!(
        summary.robots[0].result.outcome.is_converged(),
        "{}",
        summary.robots[0].result.outcome
    );
    assert!(matches!(
        summary.robots[1].result.outcome,
        Outcome::Timeout { .. }
    ));
    assert_eq!(summary.result.outcome, summary.robots[1].result.outcome);
    // A converged robot is parked: it stops adding to its path.
    let near = &summary.robots[0];
    assert!((near.result.final_position - Vec2::new(2.0, 0.0)).norm() <= 1e-3);
    assert!(
        near.result.path_length < 2.0 + 1e-3,
        "{}",
        near.result.path_length
    );
    let json = serde_json::to_value(&summary).expect("serialises");
    assert_eq!(json["robots"][1]["outcome"]["kind"], "timeout");
    assert_eq!(json["robots"][0]["label"], "near");
}

#[test]
fn a_single_robot_summary_has_no_robots_field() {
    let summary = simulate(
        &compiled(
            r#"scenario "one" { d_max = 1  robot point_mass { start = (0, 0) }  target { center = (3, 0) } }"#,
        ),
        &mut (),
    );
    let json = serde_json::to_value(&summary).expect("serialises");
    assert!(json.get("robots").is_none());
}

/// Two robots below a circle that falls at speed 2 across both their ways.
pub(super) fn under_a_falling_circle(solver: &str) -> Scenario {
    compiled(&format!(
        r#"scenario "hit" {{
          d_max = 0.5
          robot point_mass "a" {{ start = (0, 0)  radius = 0.3  target {{ center = (10, 0) }} }}
          robot point_mass "b" {{ start = (0, -6)  radius = 0.3  target {{ center = (10, -6) }} }}
          circle "falling" {{ center = (4, 9 - 2*t)  radius = 1 }}
          {solver}
        }}"#
    ))
}

#[test]
fn a_moving_obstacle_hits_each_robot_at_a_located_instant() {
    let mut recorder = Recorder::default();
    let summary = simulate(
        &under_a_falling_circle("solver rk4 { dt = 0.01  t_max = 60 }"),
        &mut recorder,
    );
    for i in 0..2 {
        let (obstacle, t, position) = collision_of(&summary, &recorder, i);
        assert_eq!(obstacle.kind, ObstacleKind::Circle);
        // Where the circle is at that instant: the disks are apart by less
        // than a half step at the relative speed (≤ 2 + 1).
        let center = Vec2::new(4.0, 9.0 - 2.0 * t);
        let gap = (position - center).norm() - 1.3;
        assert!(gap > 0.0 && gap < 3.0 * 0.01 / 2.0, "robot {i}: gap {gap}");
    }
    // The circle reaches the lower robot's way later.
    assert!(summary.robots[0].result.outcome.t() + 1.0 < summary.robots[1].result.outcome.t());
}

#[test]
fn rk4_and_dopri5_agree_on_a_fleet_among_moving_obstacles_to_1e_5() {
    let scenario = |solver: &str| {
        compiled(&format!(
            r#"scenario "fleet_moving" {{
              d_max = 1
              robot point_mass "a" {{ start = (1, 5)  radius = 0.3  target {{ center = (9, 5) }} }}
              robot point_mass "b" {{ start = (9, 1)  radius = 0.3  target {{ center = (1, 1) }} }}
              circle "drifter" {{ center = (5, 8 - 0.2*t)  radius = 1 }}
              {solver}
            }}"#
        ))
    };
    let ((rk4, rk4_events), (dopri5, dopri5_events)) = under_both_integrators(scenario, 100.0);
    assert!(rk4.result.outcome.is_converged(), "{}", rk4.result.outcome);
    assert!(
        dopri5.result.outcome.is_converged(),
        "{}",
        dopri5.result.outcome
    );
    // The drifter's sensing zone, entered and left by robot a as it passes.
    let drifter_events = |recorder: &Recorder| -> Vec<(Option<usize>, f64)> {
        recorder
            .events
            .iter()
            .filter(|e| match e.kind {
                EventKind::EnteredSensingZone { obstacle }
                | EventKind::LeftSensingZone { obstacle } => {
                    obstacle == navsim::dynamics::ObstacleId::Ellipse(0)
                }
                _ => false,
            })
            .map(|e| (e.sample.robot, e.t()))
            .collect()
    };
    let (a, b) = (drifter_events(&rk4_events), drifter_events(&dopri5_events));
    assert!(a.len() >= 2, "{a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for ((robot_a, ta), (robot_b, tb)) in a.iter().zip(&b) {
        assert_eq!(robot_a, robot_b);
        assert!((ta - tb).abs() < 1e-5, "drifter's zone at {ta} and {tb}");
    }
    for (a, b) in arrival_times(&rk4).iter().zip(arrival_times(&dopri5)) {
        assert!((a - b).abs() < 1e-5, "converged at {a} and {b}");
    }
    // The drifter's clearance is measured where it was at that instant.
    let clearance = rk4.robots[0]
        .result
        .clearance
        .as_ref()
        .expect("a clearance");
    let center = Vec2::new(5.0, 8.0 - 0.2 * clearance.t);
    let gap = (clearance.position - center).norm() - 1.3;
    assert!((clearance.gap.expect("a gap") - gap).abs() < 1e-9);
}

#[test]
fn each_robot_notes_its_own_workspace_exit() {
    let scenario = compiled(
        r#"scenario "out" {
          workspace { min = (-1, -1)  max = (11, 3) }
          d_max = 1
          robot point_mass "inside" { start = (0, 0)  radius = 0.2  target { center = (10, 0) } }
          robot point_mass "outside" { start = (0, 2)  radius = 0.2  target { center = (10, 2) } }
          circle { center = (5, 2)  radius = 0.5 }
          solver rk4 { dt = 0.01  t_max = 100 }
        }"#,
    );
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(summary.robots[0].result.left_workspace.is_none());
    let exit = summary.robots[1]
        .result
        .left_workspace
        .expect("robot 1 left");
    assert!((exit.position.y - 3.0).abs() < 1e-6, "{exit:?}");
    assert_eq!(summary.result.left_workspace, Some(exit));
    let event = recorder
        .events
        .iter()
        .find(|e| e.kind == EventKind::LeftWorkspace)
        .expect("the event");
    assert_eq!((event.sample.robot, event.t()), (Some(1), exit.t));
}

#[test]
fn each_robot_has_its_own_shortest_path_and_ratio() {
    let field = "d_max = 1  circle { center = (5, 0.2)  radius = 1 }  solver rk4 { dt = 0.01  t_max = 200 }";
    let robots = [
        ("thin", "(0, 0)", 0.1, "(10, 0)"),
        ("wide", "(0, 5)", 0.6, "(10, -1)"),
    ];
    let fleet: String = robots
        .iter()
        .map(|(label, start, radius, target)| {
            format!("robot point_mass \"{label}\" {{ start = {start}  radius = {radius}  target {{ center = {target} }} }}\n")
        })
        .collect();
    let summary = simulate(
        &compiled(&format!(r#"scenario "two" {{ {field} {fleet} }}"#)),
        &mut (),
    );
    for (i, (_, start, radius, target)) in robots.iter().enumerate() {
        let alone = format!(
            r#"scenario "one" {{ {field} robot point_mass {{ start = {start}  radius = {radius} }}  target {{ center = {target} }} }}"#
        );
        let alone = simulate(&compiled(&alone), &mut ());
        let member = &summary.robots[i];
        assert_eq!(
            member.result.shortest_path, alone.result.shortest_path,
            "robot {i}"
        );
        let shortest = member.result.shortest_path.expect("a shortest path");
        assert!(
            member.result.outcome.is_converged(),
            "{}",
            member.result.outcome
        );
        assert_eq!(
            member.result.path_ratio,
            Some(member.result.path_length / shortest)
        );
        assert!(member.result.path_ratio.expect("a ratio") >= 1.0);
    }
    assert_ne!(
        summary.robots[0].result.shortest_path,
        summary.robots[1].result.shortest_path
    );
    let json = serde_json::to_value(&summary).expect("serialises");
    assert!(json["robots"][1]["path_ratio"].is_number());
    // Among moving obstacles there is no fixed field to plan in.
    let moving = simulate(
        &under_a_falling_circle("solver rk4 { dt = 0.01  t_max = 60 }"),
        &mut (),
    );
    assert!(moving
        .robots
        .iter()
        .all(|r| r.result.shortest_path.is_none()));
    let why = moving.robots[0].result.shortest_path_missing.as_deref();
    assert!(
        why.is_some_and(|why| why.starts_with("not computed among moving obstacles")),
        "{why:?}"
    );
}

/// rk4 with `k h = 1` shrinks the distance to the target by 0.375 a step:
/// the step that crosses the tolerance (1e-3) also crosses the workspace's
/// edge 7e-4 before the target's centre. Robot 0 stops at its located
/// convergence, like a single robot, so it never leaves the workspace.
#[test]
fn a_robot_has_no_events_after_its_convergence_in_the_same_step() {
    let scenario = compiled(
        r#"scenario "past" {
          workspace { min = (-1, -1)  max = (9.9993, 3) }
          d_max = 0.5
          robot point_mass "a" { start = (0, 0)  radius = 0.2  target { center = (10, 0) } }
          robot point_mass "b" { start = (0, 2)  radius = 0.2  target { center = (9, 2) } }
          solver rk4 { dt = 10  t_max = 1000  tolerance = 1e-3 }
        }"#,
    );
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(
        summary.robots[0].result.outcome.is_converged(),
        "{summary:?}"
    );
    assert!(
        summary.robots[0].result.left_workspace.is_none(),
        "{summary:?}"
    );
    let kinds: Vec<EventKind> = recorder
        .events
        .iter()
        .filter(|e| e.sample.robot == Some(0))
        .map(|e| e.kind)
        .collect();
    assert_eq!(kinds.last(), Some(&EventKind::Converged), "{kinds:?}");
    // The same robot alone: the single robot's driver already stops there.
    let alone = compiled(
        r#"scenario "past" {
          workspace { min = (-1, -1)  max = (9.9993, 3) }
          d_max = 0.5
          robot point_mass { start = (0, 0)  speed = 1 }
          target { center = (10, 0) }
          solver rk4 { dt = 10  t_max = 1000  tolerance = 1e-3 }
        }"#,
    );
    assert!(simulate(&alone, &mut ()).result.left_workspace.is_none());
}
