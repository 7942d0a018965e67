//! The RP arm beside walls (issue 14): a run against an independent scalar
//! rk4 of the arm's equations (6)–(7) with a wall's circle term, both turn
//! rules, rk4 against dopri5 on the example, and the arm's body (from the
//! base to the end-effector) running into a wall and into a moving circle,
//! collisions located in time by both integrators.

use super::arm_moving::{assert_zone_visited, beta, fig4_scalar_rate, scalar_rk4, worst_against};
use super::moving::{assert_integrators_agree, assert_part_rammed_by};
use super::scenarios::compiled;
use navsim::dynamics::ObstacleId;
use navsim::model::{Scenario, Vec2};
use navsim::solver::{simulate, EventKind, ObstacleKind, Outcome, Part, Recorder};

/// The arm of Fig. 4 and the wall "shelf", the segment (−5.5, 3.5)–(−3.5,
/// 5.5) of width 0.25 across the end-effector's way, under `law`.
fn shelf(law: &str, solver: &str) -> Scenario {
    compiled(&format!(
        r#"scenario "arm_shelf" {{
          robot rp_arm {{ link = 5  start = (4.3, 8.4)  speed = 1 }}
          target {{ center = (-9.3, -1.9)  radius = 0.5 }}
          d_max = 1.5
          segment "shelf" {{ from = (-5.5, 3.5)  to = (-3.5, 5.5)  width = 0.25 }}
          {law}
          {solver}
        }}"#
    ))
}

/// The shelf's term at `x` (goal offset `g`): its nearest point `c` on the
/// segment `a`–`b` (the projection clamped to it), `d = x − c`,
/// `R = ‖d‖²/w² − 1`, `D = ‖d‖²/(w + d_max)²`, `β` from `f = d × g`, term
/// `(1 − D) β / R` for `D < 1`.
fn shelf_term(x: [f64; 2], g: [f64; 2]) -> f64 {
    let (d_max, width) = (1.5, 0.25);
    let (a, b) = ([-5.5, 3.5], [-3.5, 5.5]);
    let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
    let along = (((x[0] - a[0]) * vx + (x[1] - a[1]) * vy) / (vx * vx + vy * vy)).clamp(0.0, 1.0);
    let (dx, dy) = (x[0] - (a[0] + along * vx), x[1] - (a[1] + along * vy));
    let d2 = dx * dx + dy * dy;
    let zone = d2 / ((width + d_max) * (width + d_max));
    match zone < 1.0 {
        true => (1.0 - zone) * beta(dx * g[1] - dy * g[0]) / (d2 / (width * width) - 1.0),
        false => 0.0,
    }
}

/// Both turn rules: for a wall `∇R_w = 2d/w²` points along `d`, so they
/// choose the same `β_w`, and the link's `β0` is the paper's `f0` either way.
#[test]
fn an_arm_beside_a_wall_follows_the_formulas_to_1e_6_under_both_turn_rules() {
    let dt = 0.01;
    let reference = scalar_rk4(3000, dt, |_, y| fig4_scalar_rate(y, shelf_term));
    for law in ["", r#"law paper { turn = "gradient" }"#] {
        let scenario = shelf(law, "solver rk4 { dt = 0.01  t_max = 30 }");
        let mut recorder = Recorder::default();
        simulate(&scenario, &mut recorder);
        let (worst, compared) = worst_against(&recorder, &reference, dt);
        assert!(compared > 2900, "{law}: {compared} steps compared");
        assert!(
            worst < 1e-6,
            "{law}: the arm is {worst} from the scalar rk4"
        );
        // The wall did matter: its zone was entered and left on the way.
        assert_zone_visited(&recorder, ObstacleId::Wall(0));
    }
}

#[test]
fn the_arm_walls_example_agrees_between_rk4_and_dopri5() {
    let scenarios = example_scenarios();
    assert_eq!(scenarios.len(), 2);
    for scenario in &scenarios {
        assert_integrators_agree(&scenario.name, scenario);
    }
}

/// The scenarios of `examples/walls/arm.nav`.
fn example_scenarios() -> Vec<Scenario> {
    let path = format!("{}/examples/walls/arm.nav", env!("CARGO_MANIFEST_DIR"));
    let source = std::fs::read_to_string(path).expect("the example exists");
    let file = navsim::model::compile("arm.nav", source.as_bytes()).expect("it compiles");
    file.file.scenarios
}

/// The arm at `(0, 8)` (link 5, `r = 3`) crawling at 1e-6 while its body,
/// the segment from the origin to `(0, 8)`, is driven into: contact where
/// the obstacle first meets the line `x = 0` between `y = 0` and `y = 8`.
const CRAWLING_ARM: &str = "robot rp_arm { link = 5  start = (0, 8)  speed = 1e-6 }
     target { center = (0, 9)  radius = 0.1 }
     d_max = 0.5";

/// A circle of radius 1 sweeping along `y = 4` at speed 2 into the body:
/// `c(t) = (−6 + 2t, 4)` meets `x = 0` at `t = 2.5`, at the body's point
/// `(0, 4)`; the end-effector, 4 above, is never within 3 of it.
#[test]
fn a_moving_circle_running_into_the_arms_body_is_a_located_collision() {
    assert_part_rammed_by(
        &format!("{CRAWLING_ARM} circle \"ram\" {{ center = (-6 + 2*t, 4)  radius = 1 }}"),
        (ObstacleKind::Circle, "ram"),
        2.5,
        (Part::Body, Vec2::new(0.0, 4.0)),
    );
}

/// A slanted segment of width 0.5 sweeping right, its lower end at
/// `(−4 + t, 2)` nearest the body: its inflated body meets the arm's at
/// `x = −0.5`, `t = 3.5`, at the body's point `(0, 2)`; the end-effector
/// is 6 above.
#[test]
fn a_wall_driven_into_the_arms_body_is_a_located_collision() {
    assert_part_rammed_by(
        &format!(
            "{CRAWLING_ARM} segment \"sweeper\" {{ from = (-4 + t, 2)  to = (-4.5 + t, 3)  width = 0.5 }}"
        ),
        (ObstacleKind::Segment, "sweeper"),
        3.5,
        (Part::Body, Vec2::new(0.0, 2.0)),
    );
}

/// The example's `arm_post`: the end-effector passes outside the post and
/// the body sweeps into its near end (−5.5, 1.5): at the collision the
/// end-effector is clear of the post, and the outcome names the body and
/// its point nearest that end, on the segment from the origin to the
/// end-effector, `w = 0.25` from the end to the location's precision; the
/// clearance is that contact, not the end-effector's closest approach.
#[test]
fn a_link_driven_into_a_fixed_wall_is_a_collision_of_the_body() {
    let scenarios = example_scenarios();
    let post = scenarios.iter().find(|s| s.name == "arm_post");
    let mut recorder = Recorder::default();
    let summary = simulate(post.expect("arm_post"), &mut recorder);
    let Outcome::Collision {
        obstacle,
        position: contact,
        part: Part::Body,
        t,
    } = &summary.result.outcome
    else {
        panic!("{:?}", summary.result.outcome);
    };
    assert_eq!(obstacle.label.as_deref(), Some("post"));
    let end_effector = summary.result.final_position;
    let (a, b) = (Vec2::new(-7.0, 1.0), Vec2::new(-5.5, 1.5));
    let along = ((end_effector - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
    let end_effector_gap = (end_effector - (a + (b - a) * along)).norm() - 0.25;
    assert!(
        end_effector_gap > 0.2,
        "the end-effector touched: {end_effector_gap}"
    );
    let direction = end_effector / end_effector.norm();
    let off_the_body = (contact - direction * contact.dot(&direction)).norm();
    assert!(off_the_body < 1e-9, "the contact {contact} is off the body");
    let shorter = contact.norm() < end_effector.norm() - 0.1;
    assert!(
        shorter,
        "the contact {contact} is not short of the end-effector"
    );
    assert!(
        ((contact - b).norm() - 0.25).abs() < 1e-6,
        "the contact {contact} is not 0.25 from the post's end"
    );
    let clearance = summary.result.clearance.as_ref().expect("a clearance");
    assert_eq!((clearance.t, clearance.position), (*t, *contact));
    // The event carries the contact too; its sample (a trajectory row)
    // stays the end-effector's state.
    let event = recorder.events.last().expect("the collision event");
    let EventKind::Collision {
        part: Part::Body,
        contact: event_contact,
        ..
    } = event.kind
    else {
        panic!("{:?}", event.kind);
    };
    assert_eq!(
        (event.t(), event_contact, event.position()),
        (*t, *contact, *contact)
    );
    assert_eq!(event.sample.position, end_effector);
    let gap = clearance.gap.expect("a wall's gap");
    assert!((0.0..1e-6).contains(&gap), "clearance gap {gap}");
}
