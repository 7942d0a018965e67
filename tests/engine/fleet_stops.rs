//! A fleet robot whose step is cut short inside it — by its contact, or by
//! its convergence before a contact — ends that step as the single robot
//! does: its events up to there come first, and its books (clearance,
//! audit) record the point where it stopped.

use super::scenarios::compiled;
use navsim::dynamics::ObstacleId;
use navsim::model::Scenario;
use navsim::solver::{simulate, Event, EventKind, Outcome, Recorder, Summary};

/// Robot "a" alone (`fleet = false`) or beside a robot "b" that never
/// comes near it, with `rest` (obstacles, solver) in the scenario.
fn alone_or_beside_b(fleet: bool, a: &str, rest: &str) -> Scenario {
    let robots = match fleet {
        true => format!(
            r#"robot point_mass "a" {{ {a} }}
               robot point_mass "b" {{ start = (0, 40)  radius = 0.3  target {{ center = (10, 40) }} }}"#
        ),
        false => {
            let (robot, target) = a.split_once("target").expect("a target");
            format!("robot point_mass {{ {robot} }}  target {target}")
        }
    };
    compiled(&format!(r#"scenario "cut" {{ {robots} {rest} }}"#))
}

fn run(scenario: &Scenario) -> (Summary, Recorder) {
    let mut recorder = Recorder::default();
    let summary = simulate(scenario, &mut recorder);
    (summary, recorder)
}

/// Robot `robot`'s events (`None`: the single robot's).
fn events_of(recorder: &Recorder, robot: Option<usize>) -> Vec<&Event> {
    let mine = |e: &&Event| e.sample.robot == robot;
    recorder.events.iter().filter(mine).collect()
}

/// `(kind, t)` of each event, the times rounded to 1e-9.
fn timeline(events: &[&Event]) -> Vec<(EventKind, i64)> {
    let rounded = |t: f64| (t * 1e9).round() as i64;
    events.iter().map(|e| (e.kind, rounded(e.t()))).collect()
}

/// One rk4 step of 3 from x = 2.59 (outside the post's sensing zone, which
/// begins at 3.2) runs into the post (inflated edge at 3.7): the zone is
/// entered and the post hit inside that one step.
const INTO_THE_POST: (&str, &str) = (
    "start = (0, 0)  radius = 0.3  target { center = (10, 0) }",
    r#"d_max = 0.5  circle "post" { center = (5, 0.3)  radius = 1 }  solver rk4 { dt = 3  t_max = 100 }"#,
);

#[test]
fn a_fleet_robot_entering_a_zone_and_colliding_in_one_step_reports_both_in_order() {
    let (a, rest) = INTO_THE_POST;
    let (fleet, fleet_events) = run(&alone_or_beside_b(true, a, rest));
    let (single, single_events) = run(&alone_or_beside_b(false, a, rest));
    let a_events = events_of(&fleet_events, Some(0));
    let kinds: Vec<EventKind> = a_events.iter().map(|e| e.kind).collect();
    let post = ObstacleId::Ellipse(0);
    assert!(
        matches!(
            kinds[..],
            [
                EventKind::EnteredSensingZone { obstacle: o },
                EventKind::Collision { obstacle: p, .. }
            ] if o == post && p == post
        ),
        "{kinds:?}"
    );
    assert!(a_events[0].t() < a_events[1].t());
    // Both inside the run's second step, (3, 6].
    assert!(a_events[0].t() > 3.0 && a_events[1].t() < 6.0, "{kinds:?}");
    // The single robot's driver, which ends its last step at the last free
    // point, reports the same events at the same times.
    let single_timeline = timeline(&events_of(&single_events, None));
    assert_eq!(timeline(&a_events), single_timeline);
    let robot_a = &fleet.robots[0].result;
    assert!(matches!(robot_a.outcome, Outcome::Collision { .. }));
    assert_eq!(robot_a.outcome.t(), single.result.outcome.t());
    // The clearance is the contact's (the last free point, where a stage of
    // the step, not the state, is inside): R ≥ 0 there, as for one robot.
    let clearance = robot_a.clearance.as_ref().expect("a clearance");
    let expected = single.result.clearance.as_ref().expect("a clearance");
    assert_eq!(clearance.t, robot_a.outcome.t());
    assert_eq!(clearance.obstacle.name, "post");
    assert!(clearance.min_r >= 0.0, "{clearance:?}");
    assert!(
        (clearance.min_r - expected.min_r).abs() < 1e-12,
        "{clearance:?} vs {expected:?}"
    );
    let (gap, expected_gap) = (clearance.gap.expect("a gap"), expected.gap.expect("a gap"));
    assert!(
        (gap - expected_gap).abs() < 1e-12,
        "{gap} vs {expected_gap}"
    );
    assert!((robot_a.path_length - single.result.path_length).abs() < 1e-12);
    assert_eq!(robot_a.audit.max_rate, single.result.audit.max_rate);
    // "b" never entered a zone: the fleet's clearance is "a"'s.
    assert_eq!(fleet.result.clearance, robot_a.clearance);
}

#[test]
fn two_robots_entering_each_others_zones_and_colliding_in_one_step_report_both_in_order() {
    let scenario = compiled(
        r#"scenario "pair" {
          d_max = 1
          robot point_mass "a" { start = (0, 0)  radius = 0.3  target { center = (10, 0) } }
          robot point_mass "b" { start = (10, 0.2)  radius = 0.3  target { center = (0, 0.2) } }
          solver rk4 { dt = 4.5  t_max = 100 }
        }"#,
    );
    let (summary, recorder) = run(&scenario);
    for (i, other) in [(0, 1), (1, 0)] {
        let events = events_of(&recorder, Some(i));
        let kinds: Vec<EventKind> = events.iter().map(|e| e.kind).collect();
        let robot = ObstacleId::Robot(other);
        assert!(
            matches!(
                kinds[..],
                [
                    EventKind::EnteredSensingZone { obstacle: o },
                    EventKind::Collision { obstacle: p, .. }
                ] if o == robot && p == robot
            ),
            "robot {i}: {kinds:?}"
        );
        // Both in the second step, (4.5, 9].
        assert!(events[0].t() > 4.5 && events[0].t() < events[1].t() && events[1].t() < 9.0);
        let result = &summary.robots[i].result;
        let clearance = result.clearance.as_ref().expect("a clearance");
        assert_eq!(clearance.t, events[1].t(), "robot {i}");
        assert_eq!(clearance.obstacle.index, Some(other));
        // At the contact the disks (radii 0.3) are apart by the gap.
        let Outcome::Collision { position, .. } = result.outcome else {
            panic!("robot {i}: {}", result.outcome);
        };
        let Outcome::Collision {
            position: theirs, ..
        } = summary.robots[other].result.outcome
        else {
            panic!("robot {other}");
        };
        let gap = clearance.gap.expect("a gap");
        assert!(
            ((position - theirs).norm() - 0.6 - gap).abs() < 1e-12,
            "robot {i}: {gap}"
        );
        assert!(clearance.min_r >= 0.0 && gap >= 0.0);
    }
}

/// From 1 short of the target, the rk4 step of 3.2 (`k h = 3.2`) sends a
/// stage into the post beyond the target; the bisection's last free point
/// is 0.28 from the target, within the tolerance 0.5, which the robot
/// reached first, at t ≈ 0.70.
const PAST_THE_TARGET: (&str, &str) = (
    "start = (9, 0)  radius = 0.3  target { center = (10, 0) }",
    r#"d_max = 0.05  circle "post" { center = (12.6, 0)  radius = 1.7 }
       solver rk4 { dt = 3.2  t_max = 100  tolerance = 0.5 }"#,
);

#[test]
fn a_fleet_robot_converging_before_its_contact_in_a_step_converges() {
    let (a, rest) = PAST_THE_TARGET;
    let (fleet, fleet_events) = run(&alone_or_beside_b(true, a, rest));
    let (single, single_events) = run(&alone_or_beside_b(false, a, rest));
    assert!(
        single.result.outcome.is_converged(),
        "{}",
        single.result.outcome
    );
    let robot_a = &fleet.robots[0].result;
    assert_eq!(robot_a.outcome, single.result.outcome);
    assert!(robot_a.outcome.t() < 3.2);
    let a_events = events_of(&fleet_events, Some(0));
    assert_eq!(
        timeline(&a_events),
        timeline(&events_of(&single_events, None))
    );
    assert_eq!(a_events.last().map(|e| e.kind), Some(EventKind::Converged));
    assert_eq!(robot_a.final_position, single.result.final_position);
    // Its books end at its convergence, as the single robot's.
    assert_eq!(robot_a.audit.max_rate, single.result.audit.max_rate);
    // "b" runs on: its own way is clear.
    assert!(fleet.robots[1].result.outcome.is_converged());
}

/// "a" passes a large circle (inflated radius 10.3) about 11 from its
/// centre, a small `R` at a gap near 0.7; "b" passes a small one (0.8)
/// about 1.2 from its centre, a larger `R` at a smaller gap.
#[test]
fn a_fleets_clearance_is_the_smallest_r_any_robot_saw_with_the_gap_there() {
    let scenario = compiled(
        r#"scenario "two passes" {
          d_max = 1
          robot point_mass "a" { start = (0, 0)  radius = 0.3  target { center = (30, 0) } }
          robot point_mass "b" { start = (0, 40)  radius = 0.3  target { center = (30, 40) } }
          circle "large" { center = (15, 11)  radius = 10 }
          circle "small" { center = (15, 41.2)  radius = 0.5 }
          solver rk4 { dt = 0.01  t_max = 200 }
        }"#,
    );
    let summary = simulate(&scenario, &mut ());
    let clearance = |i: usize| {
        summary.robots[i]
            .result
            .clearance
            .clone()
            .expect("a clearance")
    };
    let (a, b) = (clearance(0), clearance(1));
    assert_eq!(
        (a.obstacle.name.as_str(), b.obstacle.name.as_str()),
        ("large", "small")
    );
    // The single robot's definition over both robots: the smallest R, and
    // the gap where it was seen — here not the smallest gap.
    assert!(a.min_r < b.min_r, "{a:?} {b:?}");
    let (gap_a, gap_b) = (a.gap.expect("a gap"), b.gap.expect("a gap"));
    assert!(gap_a > gap_b, "{a:?} {b:?}");
    assert_eq!(summary.result.clearance, Some(a));
}
